#!/bin/sh
# The .sto files of `dmm run --format sto` against the header grammar of
# OpenSim's storage readers (tests/cli/sto_read.py implements it: Storage,
# DelimFileAdapter / STOFileAdapter), and round trips: written, read back
# with that grammar, compared with the CSV of the same run.  The grammar
# checker is itself checked on files it must refuse.  Prints TAP.
# usage: test_sto.sh BUILD_DIR
set -u
DMM="$(cd "$1" && pwd)/dmm"
ROOT="$(dirname "$0")/../.."
READ="$ROOT/tests/cli/sto_read.py"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
need "$PY"

# run NAME ARGS...: dmm run ARGS -o $TMP/NAME; its status
run() {
    out="$TMP/$1"
    shift
    "$DMM" run "$@" -o "$out" 2>"$TMP/err"
}

# grammar FILE WHAT: the strict grammar accepts FILE
grammar() {
    "$PY" "$READ" "$1" --strict >/dev/null 2>"$TMP/gerr"
    rc=$?
    ok $rc "$2"
    [ $rc -eq 0 ] || sed 's/^/# /' "$TMP/gerr"
}

# refused FILE PATTERN WHAT: the strict grammar refuses FILE, saying PATTERN
refused() {
    "$PY" "$READ" "$1" --strict >/dev/null 2>"$TMP/gerr"
    rc=$?
    [ $rc -ne 0 ] && grep -q -- "$2" "$TMP/gerr"
    r=$?
    ok $r "$3"
    [ $r -eq 0 ] || { echo "# status $rc"; sed 's/^/# /' "$TMP/gerr"; }
}

# ------------------------------------------------ the grammar checker itself
B="$ROOT/examples/appendix-b"
run ref.csv "$B" && run ref.sto "$B" --format sto
ok $? "dmm run writes the appendix-B model as CSV and as .sto"
# the last --format given wins, as every other option (sto then csv wrote .sto)
run last.csv "$B" --format sto --format csv && cmp -s "$TMP/last.csv" "$TMP/ref.csv"
ok $? "--format sto --format csv writes the CSV"
grammar "$TMP/ref.sto" "the default .sto keeps to the storage header grammar (strict)"

# the header of before this fix: a comment with '=' in it became a key
sed 's/volume is V/volume = V/' "$TMP/ref.sto" >"$TMP/eq.sto"
refused "$TMP/eq.sto" "stray key: '# lambda in N/mm^2, volume '" \
    "the checker: a comment with '=' is read as a header key (the old header's bug)"
sed '/^endheader$/d' "$TMP/ref.sto" >"$TMP/noend.sto"
refused "$TMP/noend.sto" "reads as data" "the checker: no endheader (a data row is met first)"
sed '1s/.*/2024 1/' "$TMP/ref.sto" >"$TMP/digits.sto"
refused "$TMP/digits.sto" "reads as data" "the checker: a name line of digits is read as a data row"
sed 's/^nRows=41$/nRows=40/' "$TMP/ref.sto" >"$TMP/nrows.sto"
refused "$TMP/nrows.sto" "nRows=40, 41 rows" "the checker: nRows must count the rows"
sed 's/^nColumns=33$/nColumns=32/' "$TMP/ref.sto" >"$TMP/ncols.sto"
refused "$TMP/ncols.sto" "nColumns=32, 33 labels" "the checker: nColumns must count the labels"
sed '1s/.*/version/' "$TMP/ref.sto" >"$TMP/key.sto"
refused "$TMP/key.sto" "no name line\|different lines\|Storage reads the name" \
    "the checker: a name line that Storage takes for a key"
sed 's/^time	/t	/' "$TMP/ref.sto" >"$TMP/t.sto"
refused "$TMP/t.sto" "not 'time'" "the checker: the first label must be time"
awk 'NR == 12 { print "" } { print }' "$TMP/ref.sto" >"$TMP/blank.sto"
refused "$TMP/blank.sto" "after a blank line" "the checker: a blank line ends OpenSim's table"
sed '1a\
DataType=Vec3' "$TMP/ref.sto" >"$TMP/dtype.sto"
refused "$TMP/dtype.sto" "DataType" "the checker: a DataType other than double"

# ------------------------------------------ the default .sto: a round trip
# Read back with the grammar, the table is the CSV's (labels and numbers).
"$PY" - "$READ" "$TMP/ref.sto" "$TMP/ref.csv" >"$TMP/rt" 2>&1 <<'EOF'
import csv, importlib.util, sys
spec = importlib.util.spec_from_file_location("sto_read", sys.argv[1])
m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)
t = m.read(sys.argv[2], True)
rows = list(csv.reader(open(sys.argv[3])))
assert t["labels"] == ["time"] + rows[0][1:], "labels differ"
assert len(t["rows"]) == len(rows) - 1, "row counts differ"
for a, b in zip(t["rows"], rows[1:]):
    assert a == [float(x) for x in b], "values differ at t = %s" % b[0]
assert t["meta"]["inDegrees"] == "yes"
print("ok")
EOF
ok $? "default .sto round trip: labels and every value equal the CSV's"
[ "$(cat "$TMP/rt")" = ok ] || sed 's/^/# /' "$TMP/rt"

# The name line is the model directory, made safe: no '=', and "dmm "
# before a name that a reader would take for a key, a row or the end.
mkdir -p "$TMP/m"
for pair in '2024:dmm 2024' '1.5-3:dmm 1.5-3' 'version:dmm version' 'nRows:dmm nRows' \
    'a=b:a_b' 'x endheader:x end_header' 'EndHeader:End_Header' '# c:dmm # c' 'Angles:dmm Angles' 'soleus:soleus'; do
    name=${pair%%:*}
    want=${pair#*:}
    mkdir -p "$TMP/m/$name" && cp "$B"/* "$TMP/m/$name/"
    (cd "$TMP/m" && "$DMM" run "$name" --format sto -o ../name.sto 2>"$TMP/err")
    rc=$?
    line=$(head -1 "$TMP/name.sto")
    "$PY" "$READ" "$TMP/name.sto" --strict >/dev/null 2>"$TMP/gerr"
    g=$?
    [ $rc -eq 0 ] && [ $g -eq 0 ] && [ "$line" = "$want" ]
    ok $? "a model directory named '$name': the name line is '$line' ('$want'), within the grammar"
    [ $g -eq 0 ] || sed 's/^/# /' "$TMP/gerr"
done

# ------------------------------------------------- the SI .sto: round trips
# --format sto --units si: the muscle's outputs under OpenSim's names, in
# m, N, s, m/s and radians; read back with the grammar and compared, value
# by value, with the CSV of the same run (tests/cli/sto_si_check.py).

# a truss of one tendon bar: no fibres, no panels
mkdir -p "$TMP/truss"
printf '1 0 0\n2 10 0\n' >"$TMP/truss/NODES.DAT"
printf '1 2 1 3 1\n' >"$TMP/truss/CONNECT.DAT"
printf '1 1 0\n1 2 0\n2 2 0\n' >"$TMP/truss/SUPPORT.DAT"
printf '2 1 10\n' >"$TMP/truss/FORCE.DAT"
printf 'integrator = static\nduration = 0.1\n' >"$TMP/truss/PARAMS.DAT"

# si MODEL NAME F0 [run options...]: the SI round trip of a model
si() {
    model=$1 name=$2 f0=$3
    shift 3
    sets=""
    [ "$f0" = 0 ] || sets="--set max_isometric_force=$f0"
    # shellcheck disable=SC2086
    "$DMM" run "$model" $sets -o "$TMP/si.csv" 2>"$TMP/err" &&
        "$DMM" run "$model" $sets --format sto --units si "$@" -o "$TMP/si.sto" 2>>"$TMP/err"
    rc=$?
    lm0=$("$DMM" check "$model" 2>/dev/null | sed -n 's/.*L_m0 = \([^ ]*\) mm.*/\1/p')
    "$PY" "$ROOT/tests/cli/sto_si_check.py" "$TMP/si.sto" "$TMP/si.csv" "$name" "${lm0:-0}" \
        "$f0" >"$TMP/rt" 2>&1
    [ $rc -eq 0 ] && [ "$(cat "$TMP/rt")" = ok ]
    ok $? "SI .sto of $(basename "$model")${1:+ ($*)}$([ "$f0" = 0 ] || echo " with F0 = $f0 N"): grammar, labels $name|..., every value the CSV's in SI"
    [ "$(cat "$TMP/rt")" = ok ] || { sed 's/^/# /' "$TMP/err"; tail -3 "$TMP/rt" | sed 's/^/# /'; }
}
si "$B" appendix-b 0
si "$B" appendix-b 1200
si "$ROOT/tests/models/trap3-tendon-wilson" trap3-tendon-wilson 0
si "$ROOT/tests/models/trap3-excitation-tension-only" soleus_r 800 --name soleus_r
si "$ROOT/tests/models/trap2-drive-bdf2-toe" trap2-drive-bdf2-toe 0
si "$TMP/truss" truss 0
si "$TMP/truss/" truss 10

# a bipennate muscle: two panels mirrored about a central aponeurosis,
# alpha1 = +26.57 and alpha2 = -26.57 degrees.  OpenSim's pennation is
# positive: the mean was of the signed angles, 0 rad with a cosine of 1
# (docs/file-formats.md, "In OpenSim's terms")
mkdir -p "$TMP/bipennate"
printf '1 0 0\n2 10 5\n3 30 5\n4 20 0\n5 10 -5\n6 30 -5\n' >"$TMP/bipennate/N2.DAT"
printf '1 2 5 1 10\n4 3 5 1 10\n1 4 .1 2 10\n2 3 .1 2 10\n1 5 5 1 10\n4 6 5 1 10\n5 6 .1 2 10\n' \
    >"$TMP/bipennate/CONNECT.DAT"
printf '1 1 2 4 3\n2 1 5 4 6\n' >"$TMP/bipennate/PANEL.DAT"
printf '2 1 0\n2 2 0\n3 1 0\n3 2 0\n5 1 0\n5 2 0\n6 1 0\n6 2 0\n4 1 0\n' >"$TMP/bipennate/SUPPORT.DAT"
printf 'origin_node = 3\ninsertion_node = 4\nintegrator = static\nduration = 0.1\n' \
    >"$TMP/bipennate/PARAMS.DAT"
si "$TMP/bipennate" bipennate 0
pen=$(awk -F'\t' '/^time/ {for (i = 1; i <= NF; i++) if ($i == "bipennate|pennation_angle") c = i; next} c && NF > 1 {v = $c} END {print v}' "$TMP/si.sto")
awk -v p="$pen" 'BEGIN {exit !(p > 0.46 && p < 0.47)}'
ok $? "SI .sto of a bipennate muscle: pennation_angle is the mean of the panels' angles taken positive (0.4636 rad at rest, got $pen)"

# the name: the directory's last component, sanitised; --name checked
mkdir -p "$TMP/m/my model+1" && cp "$B"/* "$TMP/m/my model+1/"
"$DMM" run "$TMP/m/my model+1" --format sto --units si -o "$TMP/n.sto" 2>"$TMP/err"
sed -n '/^endheader$/{n;p;}' "$TMP/n.sto" | cut -f2 | grep -qx 'my_model_1|excitation'
ok $? "the SI name of the directory 'my model+1' is my_model_1"
for bad in 'a|b' 'with space' '' "$(printf '%070d' 0)"; do
    "$DMM" run "$B" --format sto --units si --name "$bad" -o "$TMP/x.sto" 2>"$TMP/err"
    [ $? -eq 2 ] && [ ! -e "$TMP/x.sto" ] && grep -q -- "--name" "$TMP/err"
    ok $? "--name '$(printf '%.12s' "$bad")' is refused"
done
"$DMM" run "$B" --units si -o "$TMP/x.csv" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q 'goes with --format sto' "$TMP/err"
ok $? "--units si without --format sto is refused"
"$DMM" run "$B" --format sto --name x -o "$TMP/x.sto" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q 'goes with --format sto --units si' "$TMP/err"
ok $? "--name without --units si is refused"
"$DMM" run "$B" --format sto --units mm -o "$TMP/x.sto" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "use dmm" "$TMP/err"
ok $? "--units other than dmm or si is refused"
"$DMM" run "$B" --format sto --units dmm -o "$TMP/dmm.sto" 2>"$TMP/err" &&
    cmp -s "$TMP/dmm.sto" "$TMP/ref.sto"
ok $? "--units dmm is the default .sto, byte for byte"

finish
