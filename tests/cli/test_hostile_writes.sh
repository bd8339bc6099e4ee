#!/bin/sh
# Write errors (issue 14, docs/robustness.md): what a tool prints on
# standard output is checked like any output.  A full disk (/dev/full) or
# a closed standard output is an error - exit status 2 and a message
# naming standard output - not a success with the result lost.  Prints
# TAP.  usage: test_hostile_writes.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
MK="$1/dmm-mkmuscle"

m=$(model m)
"$DMM" run "$m" -o "$TMP/r.csv" 2>/dev/null

# failed LABEL RC PATTERN: the command just run (stderr in $TMP/stderr)
# exited 2 saying PATTERN.
failed() {
    why=""
    [ "$2" -eq 2 ] || why="exit status $2, expected 2"
    grep -Eq -- "$3" "$TMP/stderr" || why="$why; stderr does not match /$3/"
    verdict "$1" "$why"
}

full='standard output: cannot write: No space left on device'
"$DMM" table "$TMP/r.csv" >/dev/full 2>"$TMP/stderr"
failed "dmm table > /dev/full" $? "$full"
"$DMM" check "$m" >/dev/full 2>"$TMP/stderr"
failed "dmm check > /dev/full" $? "$full"
"$DMM" run "$m" >/dev/full 2>"$TMP/stderr" # a guard: it did fail before, as "stdout"
failed "dmm run (standard output) > /dev/full" $? "$full"
"$DMM" --help >/dev/full 2>"$TMP/stderr"
failed "dmm --help > /dev/full" $? "$full"
rm -rf "$TMP/mk"
"$MK" --sheath-length 40 --fibre-length 12 --pennation 25 --depth 10 -o "$TMP/mk" \
    >/dev/full 2>"$TMP/stderr"
failed "dmm-mkmuscle > /dev/full" $? "dmm-mkmuscle: $full"

closed='standard output: cannot write: Bad file descriptor'
"$DMM" run "$m" >&- 2>"$TMP/stderr"
failed "dmm run with standard output closed" $? "dmm run: $closed"
"$DMM" run "$m" --format sto -o - >&- 2>"$TMP/stderr"
failed "dmm run --format sto -o - with standard output closed" $? "dmm run: $closed"
# a guard: with -o FILE nothing goes to standard output, and no file the
# run creates may take its number: success, and the same file
"$DMM" run "$m" -o "$TMP/closed.csv" >&- 2>"$TMP/stderr"
rc=$?
[ $rc -eq 0 ] && cmp -s "$TMP/closed.csv" "$TMP/r.csv"
ok $? "dmm run -o FILE with standard output closed: exit 0, the same result as with it open"
"$DMM" table "$TMP/r.csv" >&- 2>"$TMP/stderr"
failed "dmm table with standard output closed" $? "dmm: $closed"
"$DMM" check "$m" >&- 2>"$TMP/stderr"
failed "dmm check with standard output closed" $? "dmm: $closed"

# A legal output name of 250 bytes: its temporary "NAME.tmp.XXXXXX" would
# pass the longest file name, and the run was refused; the temporary is
# then .dmm.tmp.XXXXXX beside it, and nothing else is left there.
long=$(printf '%0250d' 0 | tr 0 r).csv
mkdir -p "$TMP/long"
"$DMM" run "$m" -o "$TMP/long/$long" >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
[ $rc -eq 0 ] && cmp -s "$TMP/long/$long" "$TMP/r.csv" && [ "$(ls -A "$TMP/long" | wc -l)" -eq 1 ]
ok $? "a 254-byte output name is written (its temporary under a shorter name)"

finish
