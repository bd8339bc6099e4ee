#!/bin/sh
# dmm run against golden results from the independent double-precision
# reference (tools/ref/dmm_ref.py, docs/reference.md): every model of
# tests/models and the appendix-B example, every column within 1e-4 of that
# column's largest magnitude (the single-precision results are typically
# within 1e-5; SPEC asks 1e-3).  Then the reference itself must still make
# the committed golden files byte for byte.  Prints TAP.
# usage: test_golden.sh BUILD_DIR
set -u
DMM="$1/dmm"
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

compare() { # name model_dir [dmm args...]
    name=$1
    dir=$2
    shift 2
    "$DMM" run "$dir" -o "$TMP/$name.csv" "$@" 2>"$TMP/err"
    rc=$?
    out=$(/usr/bin/python3 "$ROOT/tools/ref/csvdiff.py" "$ROOT/tests/golden/$(basename "$dir").csv" \
        "$TMP/$name.csv" --tol 1e-4 2>&1)
    r2=$?
    [ $rc -eq 0 ] && [ $r2 -eq 0 ]
    ok $? "$name agrees with the double-precision reference to 1e-4"
    echo "$out" | sed 's/^/# /'
    [ $rc -eq 0 ] || sed 's/^/# /' "$TMP/err"
}

for d in "$ROOT"/tests/models/*/; do
    compare "$(basename "$d")" "${d%/}"
done
compare appendix-b "$ROOT/examples/appendix-b"
compare appendix-b-device "$ROOT/examples/appendix-b" --set iterations=3

for d in "$ROOT"/tests/models/*/ "$ROOT"/examples/appendix-b/; do
    name=$(basename "$d")
    /usr/bin/python3 "$ROOT/tools/ref/dmm_ref.py" run "${d%/}" -o "$TMP/ref-$name.csv" 2>"$TMP/err"
    rc=$?
    cmp -s "$TMP/ref-$name.csv" "$ROOT/tests/golden/$name.csv"
    r2=$?
    [ $rc -eq 0 ] && [ $r2 -eq 0 ]
    ok $? "the reference still makes tests/golden/$name.csv"
    [ $rc -eq 0 ] || sed 's/^/# /' "$TMP/err"
done

echo "1..$n"
[ "$fails" -eq 0 ]
