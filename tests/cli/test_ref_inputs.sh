#!/bin/sh
# The double-precision reference (tools/ref/dmm_ref.py) on the inputs that
# change in time (SPEC.md 3, 6, 6a, 8 and the round's contract): every
# malformed motion, excitation or load file, SUPPORT.DAT drive and new
# PARAMS key is refused with exit status 2, a message naming the file and
# line, nothing on stdout and no output file; equivalent spellings of one
# input give the same CSV byte for byte; the golden files of the new models
# hold the physics their README rows claim; csvdiff matches columns by name.
# Runs only the reference (the C CLI does not read these inputs yet).
# Prints TAP.  usage: test_ref_inputs.sh [BUILD_DIR] (the build is not used)
set -u
ROOT="$(dirname "$0")/../.."
PY=/usr/bin/python3
REF="$ROOT/tools/ref/dmm_ref.py"
MODELS="$ROOT/tests/models"
GOLD="$ROOT/tests/golden"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# model NAME BASE: a fresh copy of tests/models/BASE in $TMP/NAME
model() {
    rm -rf "${TMP:?}/$1"
    cp -r "$MODELS/$2" "$TMP/$1"
}

# refuse NAME PATTERN [--set ...]: the reference must refuse $TMP/NAME with
# exit status 2, stderr matching the extended regex PATTERN, empty stdout
# and no output file (temporary included)
refuse() {
    name=$1
    pattern=$2
    shift 2
    out="$TMP/$name.out.csv"
    rm -f "$out"
    $PY "$REF" run "$TMP/$name" -o "$out" "$@" >"$TMP/stdout" 2>"$TMP/stderr"
    rc=$?
    [ -n "${VERBOSE:-}" ] && sed "s/^/# /" "$TMP/stderr"
    why=""
    [ $rc -eq 2 ] || why="exit status $rc, expected 2"
    grep -Eq -- "$pattern" "$TMP/stderr" || why="$why; stderr does not match /$pattern/"
    [ -s "$TMP/stdout" ] && why="$why; stdout not empty"
    [ -e "$out" ] && why="$why; output file written"
    ls "$TMP"/.dmm_ref.* >/dev/null 2>&1 && why="$why; temporary file left"
    [ -z "$why" ]
    ok $? "refuses $name${why:+: $why}"
    [ -z "$why" ] || sed 's/^/# stderr: /' "$TMP/stderr"
}

# --- motion_file -----------------------------------------------------------
model motion-columns trap3-drive-xy-newmark
printf '0 0\n0.1 0.2\n' >"$TMP/motion-columns/motion.csv"
refuse motion-columns 'motion\.csv:1: expected 3 columns \(t u9x u9y\), found 2'

model motion-times trap2-drive-bdf2-toe
printf '0 0\n0.1 0.2\n0.1 0.3\n' >"$TMP/motion-times/motion.txt"
refuse motion-times 'motion\.txt:3: times must increase strictly'

model motion-start trap2-drive-bdf2-toe
printf '# starts displaced\n0 0.01\n0.1 0.2\n' >"$TMP/motion-start/motion.txt"
refuse motion-start 'motion\.txt:2: motion u7x at start_time 0 is 0\.01 mm.*must be 0'

model motion-start-late trap2-drive-bdf2-toe
refuse motion-start-late 'motion\.txt:5: motion u7x at start_time 0\.1 is 0\.3 mm' --set start_time=0.1

model motion-nan trap2-drive-bdf2-toe
printf '0 0\n0.1 nan\n' >"$TMP/motion-nan/motion.txt"
refuse motion-nan 'motion\.txt:2: u7x: not finite'

model motion-empty-field trap3-drive-xy-newmark
printf '0, 0, 0\n0.1,, 0.2, 0\n' >"$TMP/motion-empty-field/motion.csv"
refuse motion-empty-field 'motion\.csv:2: empty field'

model motion-none trap2-drive-bdf2-toe
grep -v motion_file "$MODELS/trap2-drive-bdf2-toe/PARAMS.DAT" >"$TMP/motion-none/PARAMS.DAT"
refuse motion-none 'SUPPORT\.DAT:4: node 7 direction 1 is driven \(value 2\) but no motion_file'

model motion-undriven trap2-drive-bdf2-toe
sed 's/^7	1	2/7	1	0/' "$MODELS/trap2-drive-bdf2-toe/SUPPORT.DAT" >"$TMP/motion-undriven/SUPPORT.DAT"
refuse motion-undriven 'PARAMS\.DAT:8: motion_file given but SUPPORT\.DAT drives no DOF'

model motion-missing trap2-drive-bdf2-toe
rm "$TMP/motion-missing/motion.txt"
refuse motion-missing "PARAMS\.DAT:8: motion_file 'motion\.txt': no such file"

# --- SUPPORT.DAT and FORCE.DAT ---------------------------------------------
model support-twice trap2-drive-bdf2-toe
printf '7 1 0\n' >>"$TMP/support-twice/SUPPORT.DAT"
refuse support-twice 'SUPPORT\.DAT:6: node 7 direction 1 is listed twice \(first on line 4\)'

model support-value trap2-drive-bdf2-toe
printf '3 2 3\n' >>"$TMP/support-value/SUPPORT.DAT"
refuse support-value 'SUPPORT\.DAT:6: value must be 0 \(fixed\), 1 \(free\) or 2 \(driven\)'

model driven-loaded trap2-drive-bdf2-toe
printf '# a load on the driven DOF\n7 1 5\n' >"$TMP/driven-loaded/FORCE.DAT"
refuse driven-loaded 'FORCE\.DAT:2: node 7 direction 1 is driven \(.*SUPPORT\.DAT:4\) and cannot also carry a load'

# --- OpenSim storage files -------------------------------------------------
model sto-label trap2-mot-both-ends
sed 's/u1x/hip_x/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-label/motion.mot"
refuse sto-label "motion\.mot:11: no column labelled 'u1x', and 3 data columns where 2 are needed"

model sto-time trap2-mot-both-ends
sed 's/^time/t/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-time/motion.mot"
refuse sto-time 'motion\.mot:11: the first label after endheader must be .time.'

model sto-row trap2-mot-both-ends
printf '0.25\t30.0\t0.7\r\n' >>"$TMP/sto-row/motion.mot"
refuse sto-row 'motion\.mot:18: 3 columns, the label line has 4'

model sto-start trap2-mot-both-ends
sed 's/^0\.000	10\.0	0\.0	0\.0/0.000	10.0	0.0	0.5/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-start/motion.mot"
refuse sto-start 'motion\.mot:12: motion u1x at start_time 0 is 0\.5 mm'

# --- excitation_file and activation dynamics ------------------------------
model exc-range trap3-excitation-tension-only
printf '0 0\n0.1 1.2\n' >"$TMP/exc-range/excitation.txt"
refuse exc-range 'excitation\.txt:2: excitation 1\.2 outside \[0, 1\]'

model exc-negative trap3-excitation-tension-only
printf '0 0\n0.1 -0.1\n' >"$TMP/exc-negative/excitation.txt"
refuse exc-negative 'excitation\.txt:2: excitation -0\.1 outside \[0, 1\]'

model exc-columns trap3-excitation-tension-only
printf '0 0\n0.1 1 0\n' >"$TMP/exc-columns/excitation.txt"
refuse exc-columns 'excitation\.txt:2: expected 2 columns \(t excitation\), found 3'

model exc-times trap3-excitation-tension-only
printf '0 0\n0.1 1\n0.05 0\n' >"$TMP/exc-times/excitation.txt"
refuse exc-times 'excitation\.txt:3: times must increase strictly'

model exc-and-act trap3-excitation-tension-only
cp "$TMP/exc-and-act/excitation.txt" "$TMP/exc-and-act/act.txt"
refuse exc-and-act 'PARAMS\.DAT:4: excitation_file and activation_file \(--set activation_file=act\.txt\) both given' \
    --set activation_file=act.txt

model act-first-order trap3-tendon-wilson
printf '0 0\n0.1 1\n' >"$TMP/act-first-order/act.txt"
refuse act-first-order 'activation_file=act\.txt: activation_file gives the activation itself' \
    --set activation_dynamics=first_order --set activation_file=act.txt

model ramp-level trap3-tendon-wilson
refuse ramp-level '--set activation=1\.5: activation = 1\.5: with activation_dynamics' \
    --set activation_dynamics=first_order --set activation=1.5

# --- load_file -------------------------------------------------------------
model load-columns trap2-load-release-newmark
printf '0 0 1\n' >"$TMP/load-columns/load.txt"
refuse load-columns 'load\.txt:1: expected 2 columns \(t load1\), found 3'

model load-times trap2-load-release-newmark
printf '0 0\n0 1\n' >"$TMP/load-times/load.txt"
refuse load-times 'load\.txt:2: times must increase strictly'

model load-noforce trap2-load-release-newmark
rm "$TMP/load-noforce/FORCE.DAT"
refuse load-noforce 'PARAMS\.DAT:9: load_file given but there are no FORCE\.DAT lines'

model load-empty trap2-load-release-newmark
printf '# nothing\n' >"$TMP/load-empty/load.txt"
refuse load-empty 'load\.txt: no samples'

# --- PARAMS keys -----------------------------------------------------------
model keys trap3-excitation-tension-only
refuse keys '--set sheath_toe_strain=0: sheath_toe_strain = 0 out of range' --set sheath_toe_strain=0
refuse keys '--set tendon_toe_strain=1: tendon_toe_strain = 1 out of range' --set tendon_toe_strain=1
refuse keys '--set tau_act=0: tau_act = 0 out of range' --set tau_act=0
refuse keys '--set tau_deact=-1: tau_deact = -1 out of range' --set tau_deact=-1
refuse keys '--set passive=clipped: passive must be one of thesis/tension_only' --set passive=clipped
refuse keys '--set tendon_law=exp: tendon_law must be one of linear/toe' --set tendon_law=exp
refuse keys '--set activation_dynamics=on: activation_dynamics must be one of off/first_order' \
    --set activation_dynamics=on
refuse keys '--set integrator=bdf3: integrator must be one of wilson/newmark/bdf2/velocity/static' \
    --set integrator=bdf3

# --- equivalent spellings give the same CSV --------------------------------
run() { # out model [args]
    o=$1
    shift
    $PY "$REF" run "$@" -o "$o" 2>"$TMP/err"
}
# the .mot (labels in another order, an extra column, CRLF) as a plain file
# in SUPPORT.DAT order, and as a .sto matched by count (unknown labels, the
# right number of columns)
model mot-plain trap2-mot-both-ends
printf '0 0 0\n0.06 0 0\n0.12 0.3 0.45\n0.14 0.3 0.7\n0.17 0.3 0.7\n0.2 0.3 0.7\n' \
    >"$TMP/mot-plain/motion.mot"
model mot-count trap2-mot-both-ends
printf 'version=1\nendheader\ntime\tq1\tq2\n0 0 0\n0.06 0 0\n0.12 0.3 0.45\n0.14 0.3 0.7\n0.2 0.3 0.7\n' \
    >"$TMP/mot-count/motion.mot"
run "$TMP/e1.csv" "$TMP/mot-plain" && cmp -s "$TMP/e1.csv" "$GOLD/trap2-mot-both-ends.csv"
ok $? "the .mot motion and the same motion as a plain file give the same CSV"
run "$TMP/e2.csv" "$TMP/mot-count" && cmp -s "$TMP/e2.csv" "$GOLD/trap2-mot-both-ends.csv"
ok $? "a storage file with unknown labels but the right column count is taken in order"
model mot-spaced trap2-mot-both-ends
sed 's/knee_angle_r/knee angle r/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/mot-spaced/motion.mot"
run "$TMP/e3.csv" "$TMP/mot-spaced" && cmp -s "$TMP/e3.csv" "$GOLD/trap2-mot-both-ends.csv"
ok $? "a .mot whose tab-separated labels hold spaces ('knee angle r'): the columns found by label"

# excitation_file with activation_dynamics off acts as activation_file
model exc-off trap3-excitation-tension-only
grep -v activation_dynamics "$MODELS/trap3-excitation-tension-only/PARAMS.DAT" >"$TMP/exc-off/PARAMS.DAT"
model act-off trap3-excitation-tension-only
grep -v 'activation_dynamics\|excitation_file' "$MODELS/trap3-excitation-tension-only/PARAMS.DAT" \
    >"$TMP/act-off/PARAMS.DAT"
echo 'activation_file = excitation.txt' >>"$TMP/act-off/PARAMS.DAT"
run "$TMP/x1.csv" "$TMP/exc-off" --set duration=0.05 &&
    run "$TMP/x2.csv" "$TMP/act-off" --set duration=0.05 --all-columns &&
    cmp -s "$TMP/x1.csv" "$TMP/x2.csv"
ok $? "excitation_file with activation_dynamics = off acts exactly as activation_file"

# --- the golden files of the new models: the physics of their README rows ---
$PY - "$GOLD" >"$TMP/phys" 2>&1 <<'PYEOF'
import csv, sys
gold = sys.argv[1]
def rows(n):
    return list(csv.DictReader(open("%s/%s.csv" % (gold, n))))
def check(ok, what):
    print("%s %s" % ("ok" if ok else "FAIL", what))
for n, k in (("trap2-drive-bdf2-toe", 7), ("trap2-drive-velocity", 7),
             ("trap2-drive-wilson", 7), ("trap3-drive-xy-newmark", 9),
             ("appb-drive-bdf2", 4)):
    r = rows(n)
    check(all(float(x["reaction%dx" % k]) == float(x["muscle_force"]) for x in r),
          "%s: reaction%dx = muscle_force in every row" % (n, k))
for n in ("trap2-drive-bdf2-toe", "trap2-mot-both-ends", "appb-drive-bdf2"):
    r = rows(n)
    vols = [c for c in r[0] if c.startswith("volume")]
    check(max(abs(float(x[c]) - 1) for x in r for c in vols) < 1e-12,
          "%s: bdf2 keeps V/V0 = 1 at every committed state" % n)
r = rows("trap3-excitation-tension-only")
check(all(0 <= float(x["activation"]) <= 1 for x in r), "activation stays in [0, 1]")
check(all(0 <= float(x["excitation"]) <= 1 for x in r), "excitation stays in [0, 1]")
r = rows("trap2-load-release-newmark")
check(all(abs(float(x["muscle_force"]) - 40) < 1e-2 for x in r if 0.1 <= float(x["t"]) <= 0.2)
      and all(abs(float(x["muscle_force"]) - 15) < 1e-2 for x in r if float(x["t"]) >= 0.21),
      "the stepped load: muscle_force is the load less a small inertia")
r = rows("trap2-mot-both-ends")
check(max(abs(float(x["reaction1x"]) + float(x["reaction7x"])) for x in r) < 1e-2,
      "both ends driven: the two reactions balance to within inertia")
PYEOF
while read -r verdict what; do
    [ "$verdict" = ok ]
    ok $? "golden: $what"
done <"$TMP/phys"

# --- csvdiff matches columns by name, and the file under test may have more --
printf 't,a,b\n0,1,2\n1,3,4\n' >"$TMP/g.csv"
printf 'b,extra,t,a\n2,9,0,1\n4,9,1,3\n' >"$TMP/u.csv"
$PY "$ROOT/tools/ref/csvdiff.py" "$TMP/g.csv" "$TMP/u.csv" --tol 0 >/dev/null
ok $? "csvdiff: columns in another order and an extra column are accepted"
printf 't,a\n0,1\n1,3\n' >"$TMP/m.csv"
$PY "$ROOT/tools/ref/csvdiff.py" "$TMP/g.csv" "$TMP/m.csv" >"$TMP/out"
[ $? -eq 1 ] && grep -q 'missing.*: b' "$TMP/out"
ok $? "csvdiff: a golden column missing from the file under test fails"

finish
