#!/bin/sh
# Generated text (issue 14, docs/robustness.md): what a tool pastes into
# generated C or into a header is sanitised.  A model directory whose name
# holds newlines and comment delimiters cannot end dmmgen's banner comment
# and put code into the firmware, nor add lines to the .sto header; and a
# --name that collides with the library (dmm, dmm_tick, dmm_...) or is a C
# keyword is refused.  Prints TAP.  usage: test_hostile_generated.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
GEN="$1/dmmgen"
ROOT="$(dirname "$0")/../.."

# A directory path that, pasted as it is, closes the comment after "ev*",
# declares `injected` and opens a comment the banner's own "*/" closes.
evil="$TMP/$(printf 'ev*/\nint injected = 1;\nendheader\n/*')"
mkdir -p "$evil"
cp "$BASE"/* "$evil/"
mkdir -p "$TMP/gen"
"$GEN" "$evil/" --name evil -o "$TMP/gen" 2>"$TMP/stderr"
rc=$?
gcc -std=c99 -Wall -Wextra -Werror -I"$ROOT/include" -I"$ROOT/port/baremetal" -I"$TMP/gen" \
    -c "$TMP/gen/evil_model.c" -o "$TMP/evil.o" 2>"$TMP/cc" &&
    ! nm "$TMP/evil.o" | grep -q injected
r2=$?
[ $rc -eq 0 ] && [ $r2 -eq 0 ]
ok $? "dmmgen on a directory named with '*/', newlines and C: the tables compile, nothing injected"
[ $r2 -eq 0 ] || sed 's/^/# /' "$TMP/cc" | head -5
sed -n '1,6p' "$TMP/gen/evil_model.h" | grep -c '\*/' | grep -qx 1 &&
    sed -n '3p' "$TMP/gen/evil_model.h" | grep -q "^ \* '.*ev\*__int injected = 1;_endheader_/_/' (input"
ok $? "dmmgen's banner: the name on one line, printable, with no comment delimiter"

"$DMM" run "$evil/" --format sto -o "$TMP/evil.sto" 2>"$TMP/stderr"
rc=$?
[ $rc -eq 0 ] && [ "$(sed -n '/^endheader$/=' "$TMP/evil.sto" | head -1)" = 8 ] &&
    [ "$(grep -c '^nRows=' "$TMP/evil.sto")" = 1 ] && ! grep -q '^int injected' "$TMP/evil.sto"
ok $? "dmm run --format sto on that directory: the header keeps its 8 lines, endheader once"

# gen_refuses NAME PATTERN LABEL: dmmgen refuses --name NAME with a
# message matching PATTERN, and writes nothing
gen_refuses() {
    rm -rf "$TMP/out" && mkdir "$TMP/out"
    "$GEN" "$BASE" --name "$1" -o "$TMP/out" >"$TMP/stdout" 2>"$TMP/stderr"
    why=$(refused $? "$2")
    [ -n "$(ls "$TMP/out")" ] && why="$why; wrote $(ls "$TMP/out" | tr '\n' ' ')"
    verdict "$3" "$why"
}
# name NAME WHY: a reserved name
name() {
    gen_refuses "$1" "--name '$1': reserved" "dmmgen refuses --name $1 ($2)"
}
name dmm "NAME_model would be the type dmm_model"
name dmm_tick "NAME_config would be the type dmm_tick_config"
# The SVG figures are XML: a model directory named in Latin-1 (0xE9, not
# UTF-8), and a title and a legend label with control bytes and broken
# UTF-8 were written as they were, and no XML reader would open the figure.
lat="$TMP/$(printf 'lat\351')"
mkdir -p "$lat"
cp "$BASE"/* "$lat/"
"$DMM" run "$lat" -o "$TMP/lat.csv" 2>"$TMP/stderr" &&
    "$DMM" plot config "$lat" "$TMP/lat.csv" -o "$TMP/lat.svg" 2>>"$TMP/stderr" &&
    "$DMM" plot series "$TMP/lat.csv=$(printf 'a\377\355\240\200 \303\274')" --column muscle_force \
        --title "$(printf 'x\033[2J\001 \342\202\254')" -o "$TMP/lat2.svg" 2>>"$TMP/stderr" &&
    python3 -c 'import sys, xml.dom.minidom
for f in sys.argv[1:]: xml.dom.minidom.parse(f)' "$TMP/lat.svg" "$TMP/lat2.svg" 2>>"$TMP/stderr" &&
    grep -q 'configuration: .*lat? (t = ' "$TMP/lat.svg" && grep -q ">a???? $(printf '\303\274')<" "$TMP/lat2.svg" &&
    grep -q "<title>x?\\[2J? $(printf '\342\202\254')</title>" "$TMP/lat2.svg"
ok $? "dmm plot: a Latin-1 model directory, control bytes and broken UTF-8 in a title and a label: well-formed XML, every byte of a bad sequence a '?', UTF-8 kept"
[ -s "$TMP/stderr" ] && sed 's/^/# /' "$TMP/stderr" | head -5

name dmm_x "the library's prefix; macros DMM_X_..."
name int "a C keyword"
name bool "a C23 keyword"
# badname NAME REASON: refused with what is wrong with NAME, not the usage alone
badname() {
    gen_refuses "$1" "^dmmgen: --name '.*': $2 \\(a C identifier in lower case\\)" \
        "dmmgen refuses --name '$1' saying why ($2)"
}
badname 1abc "it must begin with a lower-case letter"
badname Abc "it must begin with a lower-case letter"
badname a-b "only lower-case letters, digits and _"
badname '' "empty"

finish
