#!/bin/sh
# The normalised force F/F0 (issue 15): the PARAMS key max_isometric_force
# adds one column, force_norm = muscle_force / F0, after all the others;
# without the key every output stays byte for byte what it was.  The key's
# range, dmm check's line, the .sto's column count, the reference's column.
# Prints TAP.  usage: test_force_norm.sh BUILD_DIR
set -u
DMM="$1/dmm"
ROOT="$(dirname "$0")/../.."
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
need "$PY"

B="$ROOT/examples/appendix-b"
T="$ROOT/tests/models/trap3-tendon-wilson"

for m in "$B" "$T"; do
    name=$(basename "$m")
    "$DMM" run "$m" -o "$TMP/$name.csv" 2>"$TMP/err" &&
        "$DMM" run "$m" --set max_isometric_force=250 -o "$TMP/$name-f0.csv" 2>>"$TMP/err"
    ok $? "$name runs without and with max_isometric_force"
    # every line of the new file is the old line plus one field
    "$PY" - "$TMP/$name.csv" "$TMP/$name-f0.csv" >"$TMP/cmp" 2>&1 <<'EOF'
import struct, sys
a = open(sys.argv[1]).read().split("\n")
b = open(sys.argv[2]).read().split("\n")
assert len(a) == len(b), "line counts differ"
assert a[-1] == b[-1] == "", "no final newline"
assert b[0] == a[0] + ",force_norm", "header: %r" % b[0][-40:]
f = lambda x: struct.unpack("f", struct.pack("f", x))[0]
head = a[0].split(",")
k = head.index("muscle_force")
for i in range(1, len(a) - 1):
    assert b[i].startswith(a[i] + ","), "row %d: the old fields changed" % i
    extra = b[i][len(a[i]) + 1:]
    assert "," not in extra, "row %d: more than one field added" % i
    mf = float(a[i].split(",")[k])
    want = f(f(mf) / f(250.0))
    assert f(float(extra)) == want, "row %d: force_norm %s, muscle_force / F0 = %r" % (i, extra, want)
print("ok")
EOF
    [ "$(cat "$TMP/cmp")" = ok ]
    ok $? "$name: force_norm is the last column, muscle_force / F0 in float; every other byte as without the key"
    [ "$(cat "$TMP/cmp")" = ok ] || sed 's/^/# /' "$TMP/cmp"
done

# the key in PARAMS.DAT, as a builder writes it
mkdir -p "$TMP/m" && cp "$B"/* "$TMP/m/"
printf 'max_isometric_force = 250\n' >>"$TMP/m/PARAMS.DAT"
"$DMM" run "$TMP/m" -o "$TMP/m.csv" 2>"$TMP/err" && cmp -s "$TMP/m.csv" "$TMP/appendix-b-f0.csv"
ok $? "max_isometric_force in PARAMS.DAT gives the same table as --set"

line=$("$DMM" check "$TMP/m" 2>&1 | grep '^F0 ')
[ "$line" = "F0          250 N (max_isometric_force): column force_norm = muscle_force / F0" ]
ok $? "dmm check shows F0 and what it is for ($line)"
"$DMM" check "$B" 2>&1 | grep -q '^F0 '
[ $? -ne 0 ]
ok $? "dmm check says nothing of F0 when it is not given"

# its range: > 0, finite, a number; the message names the file and line
ln=$(wc -l <"$TMP/m/PARAMS.DAT")
for v in 0 -5 nan inf 1e999 abc; do
    sed "s/^max_isometric_force = .*/max_isometric_force = $v/" "$TMP/m/PARAMS.DAT" >"$TMP/p" &&
        cp "$TMP/p" "$TMP/m/PARAMS.DAT"
    "$DMM" run "$TMP/m" -o "$TMP/bad.csv" 2>"$TMP/err"
    rc=$?
    [ $rc -eq 2 ] && [ ! -e "$TMP/bad.csv" ] && grep -q "PARAMS.DAT:$ln: max_isometric_force" "$TMP/err"
    ok $? "max_isometric_force = $v is refused at PARAMS.DAT:$ln ($(head -1 "$TMP/err"))"
done

# .sto: the column counts in nColumns; the file keeps to the grammar
"$DMM" run "$B" --set max_isometric_force=250 --format sto -o "$TMP/f0.sto" 2>"$TMP/err" &&
    grep -q '^nColumns=34$' "$TMP/f0.sto" &&
    "$PY" "$ROOT/tests/cli/sto_read.py" "$TMP/f0.sto" --strict 2>"$TMP/err" >/dev/null &&
    grep -q '	force_norm$' "$TMP/f0.sto"
ok $? "--format sto with the key: force_norm last, nColumns=34, within the storage grammar"
[ -s "$TMP/err" ] && sed 's/^/# /' "$TMP/err"

# the reference writes the same column
"$PY" "$ROOT/tools/ref/dmm_ref.py" run "$B" --set max_isometric_force=250 \
    -o "$TMP/ref.csv" 2>"$TMP/err" &&
    [ "$(head -1 "$TMP/ref.csv" | tr ',' '\n' | tail -1)" = force_norm ] &&
    "$PY" "$ROOT/tools/ref/csvdiff.py" "$TMP/ref.csv" "$TMP/appendix-b-f0.csv" >"$TMP/diff" 2>&1
ok $? "the reference accepts the key and its force_norm agrees ($(tail -1 "$TMP/diff" | cut -c1-60))"

finish
