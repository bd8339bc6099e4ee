#!/bin/sh
# Destructive tools (issue 14, docs/robustness.md): the tools that replace
# what is there keep it safe.  dmm-mkmuscle -o replaces only a real
# directory of regular *.DAT files - not a symbolic link (whose directory
# it would empty), not a directory holding anything else - and leaves no
# .old or temporary behind; dmmgen writes its .h and .c together or not at
# all: when one of them cannot be replaced, the other stays as it was.
# Prints TAP.  usage: test_hostile_tools.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
GEN="$1/dmmgen"
MK="$1/dmm-mkmuscle"

# tree DIR: every path below DIR with its type and content checksum
tree() {
    (cd "$1" && find . -exec sh -c 'printf "%s %s %s\n" "$1" "$(stat -c %F "$1")" \
        "$( [ -f "$1" ] && [ ! -L "$1" ] && cksum <"$1")"' sh {} \; | sort)
}

# mk WHAT PATTERN DIR: dmm-mkmuscle -o DIR refuses with PATTERN, and DIR
# (and what is beside it) is as it was.
mk() {
    before=$(tree "$TMP/mk")
    "$MK" --panels 2 --sheath-length 40 --fibre-length 12 --pennation 25 --depth 10 \
        -o "$3" >"$TMP/stdout" 2>"$TMP/stderr"
    why=$(refused $? "$2")
    [ "$(tree "$TMP/mk")" = "$before" ] || why="$why; something changed: $(tree "$TMP/mk" | tr '\n' ' ')"
    verdict "dmm-mkmuscle -o $1: refused, nothing changed, nothing left behind" "$why"
}

mkdir -p "$TMP/mk/real"
cp "$BASE"/* "$TMP/mk/real/"
ln -s real "$TMP/mk/link"
mk "a symbolic link to a model directory" 'link exists and is a symbolic link, not a model directory' \
    "$TMP/mk/link"
mkdir -p "$TMP/mk/withdir" "$TMP/mk/withdir/SUB.DAT"
cp "$BASE"/* "$TMP/mk/withdir/"
mk "a model directory holding a directory named *.DAT" \
    'withdir exists and is a directory with other entries' "$TMP/mk/withdir"
mkdir -p "$TMP/mk/withlink"
cp "$BASE"/* "$TMP/mk/withlink/"
ln -s ../real/N2.DAT "$TMP/mk/withlink/NODES.DAT"
mk "a model directory holding a symbolic link named *.DAT" \
    'withlink exists and is a directory with other entries' "$TMP/mk/withlink"

# dmmgen: an old pair, then a run whose .c cannot be replaced
mkdir -p "$TMP/gen"
"$GEN" "$BASE" --name x -o "$TMP/gen" 2>/dev/null
cp "$TMP/gen/x_model.h" "$TMP/old.h"
m=$(model changed) # another model: another .h
rm "$TMP/gen/x_model.c" && mkdir "$TMP/gen/x_model.c" && touch "$TMP/gen/x_model.c/keep"
"$GEN" "$m" --name x -o "$TMP/gen" >"$TMP/stdout" 2>"$TMP/stderr"
why=$(refused $? 'x_model\.c: is a directory')
cmp -s "$TMP/gen/x_model.h" "$TMP/old.h" || why="$why; the .h was replaced"
ls "$TMP/gen"/*.tmp.* >/dev/null 2>&1 && why="$why; temporaries left"
verdict "dmmgen whose .c cannot be replaced (a directory): refused, the old .h kept" "$why"
rm -rf "$TMP/gen/x_model.c" && ln -s "$TMP/old.h" "$TMP/gen/x_model.c"
"$GEN" "$m" --name x -o "$TMP/gen" >"$TMP/stdout" 2>"$TMP/stderr"
why=$(refused $? 'x_model\.c: is a symbolic link')
cmp -s "$TMP/gen/x_model.h" "$TMP/old.h" || why="$why; the .h was replaced"
[ -L "$TMP/gen/x_model.c" ] || why="$why; the link was replaced"
verdict "dmmgen whose .c is a symbolic link: refused, the old .h and the link kept" "$why"

finish
