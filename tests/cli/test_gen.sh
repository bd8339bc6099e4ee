#!/bin/sh
# The generator: the committed tables are up to date with their inputs,
# the same input gives byte-identical output, and bad input is refused
# with the reader's message and no file.  Prints TAP.
# usage: test_gen.sh BUILD_DIR
set -u
GEN="$1/dmmgen"
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

mkdir -p "$TMP/a" "$TMP/b"
"$GEN" "$ROOT/examples/appendix-b" --name appendix_b -o "$TMP/a"
ok $? "dmmgen runs on examples/appendix-b"
for f in appendix_b_model.h appendix_b_model.c; do
    cmp -s "$TMP/a/$f" "$ROOT/port/baremetal/models/$f"
    r=$?
    ok $r "port/baremetal/models/$f is up to date with examples/appendix-b (make gen)"
    [ $r -eq 0 ] || diff "$ROOT/port/baremetal/models/$f" "$TMP/a/$f" | head -20 | sed 's/^/# /'
done
mkdir -p "$TMP/elsewhere"
cp -r "$ROOT/examples/appendix-b" "$TMP/elsewhere/"
"$GEN" "$TMP/elsewhere/appendix-b" --name appendix_b -o "$TMP/b"
cmp -s "$TMP/a/appendix_b_model.c" "$TMP/b/appendix_b_model.c" &&
    cmp -s "$TMP/a/appendix_b_model.h" "$TMP/b/appendix_b_model.h"
ok $? "the same input files elsewhere give byte-identical output"
grep -q 'FNV-1a-64 [0-9a-f]\{16\}' "$TMP/a/appendix_b_model.h" && ! grep -qi 'generated on\|[0-9]\{4\}-[0-9]\{2\}-[0-9]\{2\}' "$TMP/a/appendix_b_model.h"
ok $? "banner has the input hash and no date"
printf '# changed\n' >>"$TMP/elsewhere/appendix-b/PARAMS.DAT"
"$GEN" "$TMP/elsewhere/appendix-b" --name appendix_b -o "$TMP/b"
! cmp -s "$TMP/a/appendix_b_model.h" "$TMP/b/appendix_b_model.h"
ok $? "a changed input changes the hash"

mkdir -p "$TMP/bad" "$TMP/out"
cp "$ROOT"/examples/appendix-b/* "$TMP/bad/"
printf '1 2 14.2 1 14.2\n1 3 .1 9 14.2\n' >"$TMP/bad/CONNECT.DAT"
"$GEN" "$TMP/bad" --name bad -o "$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -ne 0 ] && grep -q 'CONNECT.DAT:2: bar type 9 is unknown' "$TMP/err" && [ -z "$(ls "$TMP/out")" ]
ok $? "bad input: the reader's message, non-zero exit, no file"
"$GEN" "$ROOT/examples/appendix-b" --name 'Bad-Name' -o "$TMP/out" 2>/dev/null
[ $? -ne 0 ] && [ -z "$(ls "$TMP/out")" ]
ok $? "a name that is not a lower-case C identifier is refused"

# The generated source compiles warning-free with the project's flags.
gcc -std=c99 -Wall -Wextra -Wdouble-promotion -Wconversion -Wshadow -Werror \
    -I"$ROOT/include" -I"$ROOT/port/baremetal" -I"$TMP/a" -c "$TMP/a/appendix_b_model.c" -o "$TMP/m.o"
ok $? "generated tables compile with the project warning set and -Werror"

echo "1..$n"
[ "$fails" -eq 0 ]
