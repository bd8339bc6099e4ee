#!/bin/sh
# The inputs of a muscle in a limb (SPEC.md 3, 6, 6a, 8; docs/limb-decisions.md):
# every malformed motion, excitation or load file, SUPPORT.DAT drive and
# new PARAMS key must be refused by `dmm run`, `dmm check` and `dmmgen`
# (which read the model alike): exit status 2, a message on stderr naming
# the file, the line and the problem, nothing on stdout and no output file.
# The same cases as the reference's (tests/cli/test_ref_inputs.sh), and
# more; the messages are the C reader's own.  Then the good forms of each
# file are accepted and agree, and `dmm check` lists the inputs.
# Prints TAP.  usage: test_bad_limb_inputs.sh BUILD_DIR
set -u
DMM="$1/dmm"
GEN="$1/dmmgen"
ROOT="$(dirname "$0")/../.."
MODELS="$ROOT/tests/models"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# model NAME BASE: a fresh copy of tests/models/BASE in $TMP/NAME
model() {
    rm -rf "${TMP:?}/$1"
    cp -r "$MODELS/$2" "$TMP/$1"
}

# judge RC LABEL PATTERN OUT: a refusal (the command just run, which
# exited RC with its streams in $TMP/stdout and $TMP/stderr) must exit 2,
# say PATTERN (an extended regex) on stderr, print nothing on stdout, and
# leave OUT unwritten: a file (temporary included), or a directory that
# stays empty.
judge() {
    n=$((n + 1))
    why=""
    [ "$1" -eq 2 ] || why="exit status $1, expected 2"
    grep -Eq -- "$3" "$TMP/stderr" || why="$why; stderr does not match /$3/"
    [ -s "$TMP/stdout" ] && why="$why; stdout not empty"
    if [ -d "$4" ]; then
        [ -z "$(ls -A "$4")" ] || why="$why; files written in $4"
    else
        [ -e "$4" ] && why="$why; output file written"
        ls "$4".tmp* >/dev/null 2>&1 && why="$why; temporary file left"
    fi
    if [ -z "$why" ]; then
        echo "ok $n - $2"
    else
        echo "not ok $n - $2: $why"
        sed 's/^/# stderr: /' "$TMP/stderr"
        fails=$((fails + 1))
    fi
}

# refuse NAME PATTERN [--set key=value]...: the model in $TMP/NAME must be
# refused with a message matching the extended regex PATTERN by dmm run,
# dmm check and dmmgen.
refuse() {
    name=$1
    pattern=$2
    shift 2
    for cmd in run check dmmgen; do
        out="$TMP/$name.out.csv"
        rm -f "$out"
        case $cmd in
        run) "$DMM" run "$TMP/$name" -o "$out" "$@" >"$TMP/stdout" 2>"$TMP/stderr" ;;
        check) "$DMM" check "$TMP/$name" "$@" >"$TMP/stdout" 2>"$TMP/stderr" ;;
        dmmgen)
            out="$TMP/gen.out"
            rm -rf "$out"
            mkdir "$out"
            "$GEN" "$TMP/$name" --name bad -o "$out" "$@" >"$TMP/stdout" 2>"$TMP/stderr"
            ;;
        esac
        judge $? "$cmd refuses $name${*:+ ($*)}" "$pattern" "$out"
    done
}

# ------------------------------------------------------------ motion_file
model motion-columns trap3-drive-xy-newmark
printf '0 0\n0.1 0.2\n' >"$TMP/motion-columns/motion.csv"
refuse motion-columns 'motion\.csv:1: expected 3 fields \(time u9x u9y\), found 2'

model motion-columns-long trap2-drive-bdf2-toe
printf '0 0\n0.1 0.2 0.3\n' >"$TMP/motion-columns-long/motion.txt"
refuse motion-columns-long 'motion\.txt:2: expected 2 fields \(time u7x\), found 3'

model motion-times trap2-drive-bdf2-toe
printf '0 0\n0.1 0.2\n0.1 0.3\n' >"$TMP/motion-times/motion.txt"
refuse motion-times 'motion\.txt:3: time 0\.1 does not increase \(previous sample at 0\.1\)'

model motion-times-back trap3-drive-xy-newmark
printf '0, 0, 0\n0.1, 0.1, 0\n0.05, 0.2, 0\n' >"$TMP/motion-times-back/motion.csv"
refuse motion-times-back 'motion\.csv:3: time 0\.05 does not increase \(previous sample at 0\.1\)'

model motion-start trap2-drive-bdf2-toe
printf '# starts displaced\n0 0.01\n0.1 0.2\n' >"$TMP/motion-start/motion.txt"
refuse motion-start 'motion\.txt:2: motion u7x is 0\.01 mm at start_time = 0 s, not 0'

# at start_time 0.1 s the motion (0 at 0.07 s, 0.4 at 0.11 s) is 0.3 mm:
# the line named is the first sample at or after start_time
model motion-start-late trap2-drive-bdf2-toe
printf 'start_time = 0.1\n' >>"$TMP/motion-start-late/PARAMS.DAT"
refuse motion-start-late 'motion\.txt:5: motion u7x is 0\.3 mm at start_time = 0\.1 s, not 0'

model motion-nan trap2-drive-bdf2-toe
printf '0 0\n0.1 nan\n' >"$TMP/motion-nan/motion.txt"
refuse motion-nan "motion\.txt:2: motion 'nan' is not a finite number"

model motion-inf trap3-drive-xy-newmark
printf '0, 0, 0\n0.1, -inf, 0\n' >"$TMP/motion-inf/motion.csv"
refuse motion-inf "motion\.csv:2: motion u9x '-inf' is not a finite number"

model motion-word trap3-drive-xy-newmark
printf '0, 0, 0\n0.1, 0.2, 0.1mm\n' >"$TMP/motion-word/motion.csv"
refuse motion-word "motion\.csv:2: motion u9y '0\.1mm' is not a number"

model motion-time-word trap2-drive-bdf2-toe
printf '0 0\nt1 0.2\n' >"$TMP/motion-time-word/motion.txt"
refuse motion-time-word "motion\.txt:2: time 't1' is not a number"

# a missing value between two commas: closed up, the row would still have
# three fields and u9y's value would be read as u9x's
model motion-empty-field trap3-drive-xy-newmark
printf '0, 0, 0\n0.1,, 0.2, 0\n' >"$TMP/motion-empty-field/motion.csv"
refuse motion-empty-field 'motion\.csv:2: empty field'

model motion-trailing-comma trap2-drive-bdf2-toe
printf '0, 0,\n' >"$TMP/motion-trailing-comma/motion.txt"
refuse motion-trailing-comma 'motion\.txt:1: empty field'

model motion-huge trap2-drive-bdf2-toe
printf '0 0\n0.1 2e6\n' >"$TMP/motion-huge/motion.txt"
refuse motion-huge 'motion\.txt:2: motion 2e6 is outside \[-1e\+06, 1e\+06\]'

model motion-none trap2-drive-bdf2-toe
grep -v motion_file "$MODELS/trap2-drive-bdf2-toe/PARAMS.DAT" >"$TMP/motion-none/PARAMS.DAT"
refuse motion-none 'SUPPORT\.DAT:4: node 7 direction 1 is driven \(support value 2\) but PARAMS\.DAT names no motion_file'

model motion-undriven trap2-drive-bdf2-toe
sed 's/^7	1	2/7	1	0/' "$MODELS/trap2-drive-bdf2-toe/SUPPORT.DAT" >"$TMP/motion-undriven/SUPPORT.DAT"
refuse motion-undriven 'PARAMS\.DAT:8: motion_file = motion\.txt: no DOF is driven \(SUPPORT\.DAT value 2\)'

model motion-missing trap2-drive-bdf2-toe
rm "$TMP/motion-missing/motion.txt"
refuse motion-missing "PARAMS\.DAT:8: motion_file 'motion\.txt' is missing"

model motion-empty trap2-drive-bdf2-toe
: >"$TMP/motion-empty/motion.txt"
refuse motion-empty "motion\.txt: no samples \(lines 'time u7x'\)"

model motion-comments trap3-drive-xy-newmark
printf '# t, u9x, u9y\n\n  \n' >"$TMP/motion-comments/motion.csv"
refuse motion-comments "motion\.csv: no samples \(lines 'time u9x u9y'\)"

model motion-twice-key trap2-drive-bdf2-toe
printf 'motion_file = motion.txt\n' >>"$TMP/motion-twice-key/PARAMS.DAT"
refuse motion-twice-key 'PARAMS\.DAT:9: motion_file is already set on line 8'

# ------------------------------------------------ SUPPORT.DAT, FORCE.DAT
model support-twice trap2-drive-bdf2-toe
printf '7 1 0\n' >>"$TMP/support-twice/SUPPORT.DAT"
refuse support-twice 'SUPPORT\.DAT:6: node 7 direction 1 is listed twice \(first on line 4\): a driven DOF'

model support-driven-twice trap3-drive-xy-newmark
printf '9 2 2\n' >>"$TMP/support-driven-twice/SUPPORT.DAT"
refuse support-driven-twice 'SUPPORT\.DAT:6: node 9 direction 2 is listed twice \(first on line 5\)'

model support-fixed-then-driven trap2-drive-bdf2-toe
printf '1 1 0\n1 2 0\n7 2 0\n7 1 0\n7 1 2\n' >"$TMP/support-fixed-then-driven/SUPPORT.DAT"
refuse support-fixed-then-driven 'SUPPORT\.DAT:5: node 7 direction 1 is listed twice \(first on line 4\)'

model driven-loaded trap2-drive-bdf2-toe
printf '# a load on the driven DOF\n7 1 5\n' >"$TMP/driven-loaded/FORCE.DAT"
refuse driven-loaded 'FORCE\.DAT:2: node 7 direction 1 is driven \(.*SUPPORT\.DAT line 4\): a driven DOF cannot also carry a load'

model driven-loaded-zero trap3-drive-xy-newmark
printf '5 2 1\n9 2 0\n' >"$TMP/driven-loaded-zero/FORCE.DAT"
refuse driven-loaded-zero 'FORCE\.DAT:2: node 9 direction 2 is driven \(.*SUPPORT\.DAT line 5\)'

# ---------------------------------------------------- OpenSim storage files
model sto-label trap2-mot-both-ends
sed 's/u1x/hip_x/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-label/motion.mot"
refuse sto-label "motion\.mot:11: no column labelled 'u1x', and 3 data columns for 2 motion inputs"

model sto-count trap2-mot-both-ends
printf 'version=1\nendheader\ntime\tq1\n0\t0\n' >"$TMP/sto-count/motion.mot"
refuse sto-count "motion\.mot:3: no column labelled 'u1x', and 1 data columns for 2 motion inputs"

model sto-time trap2-mot-both-ends
sed 's/^time/t/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-time/motion.mot"
refuse sto-time "motion\.mot:11: the first column label is 't', not 'time'"

model sto-row trap2-mot-both-ends
printf '0.25\t30.0\t0.7\r\n' >>"$TMP/sto-row/motion.mot"
refuse sto-row 'motion\.mot:18: expected 4 fields, one per label on line 11, found 3'

# a label line with a tab is split at tabs only (OpenSim 4), so 'knee
# angle r' is one label, and a row still needs one field per label
model sto-spaced-row trap2-mot-both-ends
sed 's/knee_angle_r/knee angle r/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-spaced-row/motion.mot"
printf '0.25\t0.7\r\n' >>"$TMP/sto-spaced-row/motion.mot"
refuse sto-spaced-row 'motion\.mot:18: expected 4 fields, one per label on line 11, found 2'

model sto-start trap2-mot-both-ends
sed 's/^0\.000	10\.0	0\.0	0\.0/0.000	10.0	0.0	0.5/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-start/motion.mot"
refuse sto-start 'motion\.mot:12: motion u1x is 0\.5 mm at start_time = 0 s, not 0'

model sto-dup trap2-mot-both-ends
sed 's/knee_angle_r/U1X/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-dup/motion.mot"
refuse sto-dup "motion\.mot:11: columns 2 and 4 have the same label 'u1x'"

model sto-times trap2-mot-both-ends
sed 's/^0\.140/0.110/; s/^0\.170/0.110/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-times/motion.mot"
refuse sto-times 'motion\.mot:15: time 0\.110 does not increase'

model sto-nan trap2-mot-both-ends
sed 's/^0\.170	30\.0	0\.7/0.170	30.0	NaN/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-nan/motion.mot"
refuse sto-nan "motion\.mot:16: motion u7x 'NaN' is not a finite number"

model sto-no-endheader trap2-mot-both-ends
grep -v endheader "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-no-endheader/motion.mot"
refuse sto-no-endheader "motion\.mot: no 'endheader' line"

model sto-no-labels trap2-mot-both-ends
printf 'Coordinates\nversion=1\nendheader\n' >"$TMP/sto-no-labels/motion.mot"
refuse sto-no-labels "motion\.mot:3: 'endheader' is not followed by a line of column labels"

model sto-no-rows trap2-mot-both-ends
sed -n '1,11p' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/sto-no-rows/motion.mot"
refuse sto-no-rows 'motion\.mot: no samples \(rows after the labels on line 11\)'

model sto-empty trap2-mot-both-ends
: >"$TMP/sto-empty/motion.mot"
refuse sto-empty "motion\.mot: no 'endheader' line"

# ------------------------------------- excitation_file, activation dynamics
model exc-range trap3-excitation-tension-only
printf '0 0\n0.1 1.2\n' >"$TMP/exc-range/excitation.txt"
refuse exc-range 'excitation\.txt:2: excitation 1\.2 is outside \[0, 1\]'

model exc-negative trap3-excitation-tension-only
printf '0 0\n0.1 -0.1\n' >"$TMP/exc-negative/excitation.txt"
refuse exc-negative 'excitation\.txt:2: excitation -0\.1 is outside \[0, 1\]'

# with activation_dynamics off the excitation is the activation: the same
# range
model exc-range-off trap3-excitation-tension-only
grep -v activation_dynamics "$MODELS/trap3-excitation-tension-only/PARAMS.DAT" >"$TMP/exc-range-off/PARAMS.DAT"
printf '0 0\n0.1 1.01\n' >"$TMP/exc-range-off/excitation.txt"
refuse exc-range-off 'excitation\.txt:2: excitation 1\.01 is outside \[0, 1\]'

model exc-columns trap3-excitation-tension-only
printf '0 0\n0.1 1 0\n' >"$TMP/exc-columns/excitation.txt"
refuse exc-columns 'excitation\.txt:2: expected 2 fields \(time excitation\), found 3'

model exc-times trap3-excitation-tension-only
printf '0 0\n0.1 1\n0.05 0\n' >"$TMP/exc-times/excitation.txt"
refuse exc-times 'excitation\.txt:3: time 0\.05 does not increase'

model exc-nan trap3-excitation-tension-only
printf '0 0\n0.1 nan\n' >"$TMP/exc-nan/excitation.txt"
refuse exc-nan "excitation\.txt:2: excitation 'nan' is not a finite number"

model exc-word trap3-excitation-tension-only
printf '0 0\n0.1 on\n' >"$TMP/exc-word/excitation.txt"
refuse exc-word "excitation\.txt:2: excitation 'on' is not a number"

model exc-empty trap3-excitation-tension-only
: >"$TMP/exc-empty/excitation.txt"
refuse exc-empty "excitation\.txt: no samples \(lines 'time excitation'\)"

model exc-missing trap3-excitation-tension-only
rm "$TMP/exc-missing/excitation.txt"
refuse exc-missing "PARAMS\.DAT:4: excitation_file 'excitation\.txt' is missing"

model exc-sto-range trap3-excitation-tension-only
printf 'excitation\nendheader\ntime\temg\texcitation\n0\t3\t0\n0.1\t5\t1.5\n' >"$TMP/exc-sto-range/e.sto"
refuse exc-sto-range 'e\.sto:5: excitation 1\.5 is outside \[0, 1\]' --set excitation_file=e.sto

model exc-and-act trap3-excitation-tension-only
cp "$TMP/exc-and-act/excitation.txt" "$TMP/exc-and-act/act.txt"
refuse exc-and-act "PARAMS\.DAT:4: excitation_file = excitation\.txt: activation_file is given too \(--set 'activation_file=act\.txt'\)" \
    --set activation_file=act.txt

model exc-and-act-params trap3-excitation-tension-only
cp "$TMP/exc-and-act-params/excitation.txt" "$TMP/exc-and-act-params/act.txt"
printf 'activation_file = act.txt\n' >>"$TMP/exc-and-act-params/PARAMS.DAT"
refuse exc-and-act-params 'PARAMS\.DAT:4: excitation_file = excitation\.txt: activation_file is given too \(.*PARAMS\.DAT:9\)'

model act-first-order trap3-tendon-wilson
printf '0 0\n0.1 1\n' >"$TMP/act-first-order/act.txt"
printf 'activation_dynamics = first_order\nactivation_file = act.txt\n' >>"$TMP/act-first-order/PARAMS.DAT"
refuse act-first-order 'PARAMS\.DAT:9: activation_file = act\.txt: with activation_dynamics = first_order the file gives the excitation: name it excitation_file'

model ramp-level trap3-tendon-wilson
refuse ramp-level "--set 'activation=1\.5': activation = 1\.5: must be within \[0, 1\]" \
    --set activation_dynamics=first_order --set activation=1.5

# ------------------------------------------------------------- load_file
model load-columns trap2-load-release-newmark
printf '0 0 1\n' >"$TMP/load-columns/load.txt"
refuse load-columns 'load\.txt:1: expected 2 fields \(time load1\), found 3'

model load-times trap2-load-release-newmark
printf '0 0\n0 1\n' >"$TMP/load-times/load.txt"
refuse load-times 'load\.txt:2: time 0 does not increase'

model load-inf trap2-load-release-newmark
printf '0 0\n0.1 inf\n' >"$TMP/load-inf/load.txt"
refuse load-inf "load\.txt:2: load 'inf' is not a finite number"

model load-huge trap2-load-release-newmark
printf '0 0\n0.1 -2e9\n' >"$TMP/load-huge/load.txt"
refuse load-huge 'load\.txt:2: load -2e9 is outside \[-1e\+09, 1e\+09\]'

model load-noforce trap2-load-release-newmark
rm "$TMP/load-noforce/FORCE.DAT"
refuse load-noforce 'PARAMS\.DAT:9: load_file = load\.txt: the model has no loads \(no FORCE\.DAT lines\)'

model load-noforce-lines trap2-load-release-newmark
printf '# no loads\n\n' >"$TMP/load-noforce-lines/FORCE.DAT"
refuse load-noforce-lines 'PARAMS\.DAT:9: load_file = load\.txt: the model has no loads'

model load-empty trap2-load-release-newmark
printf '# nothing\n' >"$TMP/load-empty/load.txt"
refuse load-empty "load\.txt: no samples \(lines 'time load1'\)"

model load-missing trap2-load-release-newmark
refuse load-missing "--set 'load_file=steps\.txt': load_file 'steps\.txt' is missing" --set load_file=steps.txt

model load-sto-label trap2-load-release-newmark
printf 'loads\nendheader\ntime,load2,load3\n0,0,0\n' >"$TMP/load-sto-label/load.sto"
refuse load-sto-label "load\.sto:3: no column labelled 'load1', and 2 data columns for 1 load inputs" \
    --set load_file=load.sto

# ----------------------------------------------------------- PARAMS keys
# each on PARAMS.DAT line 8 of a model that sets none of them
key() { # NAME LINE: a copy of trap3-tendon-wilson with LINE appended
    model "$1" trap3-tendon-wilson
    printf '%s\n' "$2" >>"$TMP/$1/PARAMS.DAT"
}
key sheath-law 'sheath_law = exponential'
refuse sheath-law "PARAMS\.DAT:8: sheath_law 'exponential' is not one of: linear, toe"
key tendon-law 'tendon_law = hill'
refuse tendon-law "PARAMS\.DAT:8: tendon_law 'hill' is not one of: linear, toe"
key sheath-toe-zero 'sheath_toe_strain = 0'
refuse sheath-toe-zero 'PARAMS\.DAT:8: sheath_toe_strain = 0: must be > 0 and < 1'
key sheath-toe-one 'sheath_toe_strain = 1'
refuse sheath-toe-one 'PARAMS\.DAT:8: sheath_toe_strain = 1: must be > 0 and < 1'
key tendon-toe-neg 'tendon_toe_strain = -0.02'
refuse tendon-toe-neg 'PARAMS\.DAT:8: tendon_toe_strain = -0\.02: must be > 0 and < 1'
key tendon-toe-big 'tendon_toe_strain = 1.5'
refuse tendon-toe-big 'PARAMS\.DAT:8: tendon_toe_strain = 1\.5: must be > 0 and < 1'
key tendon-toe-nan 'tendon_toe_strain = nan'
refuse tendon-toe-nan "PARAMS\.DAT:8: tendon_toe_strain 'nan' is not a finite number"
key sheath-toe-word 'sheath_toe_strain = 2%'
refuse sheath-toe-word "PARAMS\.DAT:8: sheath_toe_strain '2%' is not a number"
key passive 'passive = clipped'
refuse passive "PARAMS\.DAT:8: passive 'clipped' is not one of: thesis, tension_only"
key act-dyn 'activation_dynamics = on'
refuse act-dyn "PARAMS\.DAT:8: activation_dynamics 'on' is not one of: off, first_order"
key tau-act-zero 'tau_act = 0'
refuse tau-act-zero 'PARAMS\.DAT:8: tau_act = 0: must be > 0'
key tau-deact-neg 'tau_deact = -0.04'
refuse tau-deact-neg 'PARAMS\.DAT:8: tau_deact = -0\.04: must be > 0'
key tau-act-inf 'tau_act = inf'
refuse tau-act-inf "PARAMS\.DAT:8: tau_act 'inf' is not a finite number"
key tau-deact-word 'tau_deact = 40ms'
refuse tau-deact-word "PARAMS\.DAT:8: tau_deact '40ms' is not a number"
model integrator trap3-tendon-wilson
sed 's/^integrator = wilson/integrator = bdf3/' "$MODELS/trap3-tendon-wilson/PARAMS.DAT" >"$TMP/integrator/PARAMS.DAT"
refuse integrator "PARAMS\.DAT:2: integrator 'bdf3' is not one of: wilson, newmark, velocity, static, bdf2"
key exc-novalue 'excitation_file ='
refuse exc-novalue 'PARAMS\.DAT:8: excitation_file has no value'
model set-tau trap3-excitation-tension-only
refuse set-tau "--set 'tau_act=0': tau_act = 0: must be > 0" --set tau_act=0

# ------------------------------------------------------- good forms agree
# run OUT MODEL [args]: dmm run, CSV to OUT
run() {
    o=$1
    shift
    "$DMM" run "$@" -o "$o" 2>"$TMP/err"
}
# a plain motion with commas (with and without blanks) and comments gives
# the CSV of the tab-separated file
model comma trap2-drive-bdf2-toe
printf '# t, u7x\n0,0\n0.07 , 0\n0.11,\t0.4  # stretched\n0.16 ,0.6\r\n0.2, 0.6\n' >"$TMP/comma/motion.txt"
run "$TMP/tab.csv" "$MODELS/trap2-drive-bdf2-toe" && run "$TMP/comma.csv" "$TMP/comma" &&
    cmp -s "$TMP/tab.csv" "$TMP/comma.csv"
ok $? "a plain motion_file with commas gives the CSV of the tab-separated one"

# the .mot of trap2-mot-both-ends (an extra column, labels in another order
# than SUPPORT.DAT's u1x, u7x, CRLF) and the same motion as a plain file
model mot trap2-mot-both-ends
printf '0 0 0\n0.06 0 0\n0.12 0.3 0.45\n0.14 0.3 0.7\n0.17 0.3 0.7\n0.2 0.3 0.7\n' >"$TMP/mot/motion.txt"
run "$TMP/mot.csv" "$MODELS/trap2-mot-both-ends" &&
    run "$TMP/plain.csv" "$TMP/mot" --set motion_file=motion.txt &&
    cmp -s "$TMP/mot.csv" "$TMP/plain.csv"
ok $? ".mot with an extra column and reordered labels gives the CSV of the plain file"

# labels split at tabs only when the label line has a tab (OpenSim 4's
# STOFileAdapter): a label may hold spaces.  By label: u7x and u1x are
# found beside 'knee angle r' (before, the line was split at its spaces
# into 6 labels and every row refused); in order: blanks around a label
# are dropped and a run of tabs is one separator.
sed 's/knee_angle_r/knee angle r/' "$MODELS/trap2-mot-both-ends/motion.mot" >"$TMP/mot/spaced.mot"
run "$TMP/spaced.csv" "$TMP/mot" --set motion_file=spaced.mot && cmp -s "$TMP/mot.csv" "$TMP/spaced.csv"
ok $? "a .mot whose tab-separated labels hold spaces: u7x and u1x found by label beside 'knee angle r'"
printf 'Coordinates\nendheader\ntime\t hip flexion r \t\tknee angle r\n0\t0\t0\n0.06\t0\t0\n0.12\t0.3\t0.45\n0.14\t0.3\t0.7\n0.2\t0.3\t0.7\n' \
    >"$TMP/mot/spaced-order.mot"
run "$TMP/spaced-order.csv" "$TMP/mot" --set motion_file=spaced-order.mot &&
    cmp -s "$TMP/mot.csv" "$TMP/spaced-order.csv"
ok $? "a .mot with two spaced labels (blanks around them, a double tab) is taken in order"

# a storage file whose labels are not u1x, u7x, with as many data columns
# as driven DOFs, is taken in order
printf 'version=1\nendheader\ntime\thip\tankle\n0 0 0\n0.06 0 0\n0.12 0.3 0.45\n0.14 0.3 0.7\n0.2 0.3 0.7\n' \
    >"$TMP/mot/count.sto"
run "$TMP/count.csv" "$TMP/mot" --set motion_file=count.sto && cmp -s "$TMP/mot.csv" "$TMP/count.csv"
ok $? "a .sto with other labels but the right column count is taken in order"

# the load and the excitation as storage files, found by label among others
model sto-inputs trap2-load-release-newmark
printf 'loads\nendheader\ntime\tload2\tload1\n0 9 0\n0.1 9 40\n0.2 9 40\n0.21 9 15\n0.4 9 15\n' \
    >"$TMP/sto-inputs/load.sto"
run "$TMP/load.csv" "$MODELS/trap2-load-release-newmark" &&
    run "$TMP/load-sto.csv" "$TMP/sto-inputs" --set load_file=load.sto &&
    cmp -s "$TMP/load.csv" "$TMP/load-sto.csv"
ok $? "a load_file as .sto (load1 found among other labels) gives the CSV of the plain file"
model sto-exc trap3-excitation-tension-only
printf 'endheader\nTime excitation activation\n0 0 9\n0.02 0 9\n0.025 1 9\n0.15 1 9\n0.155 0 9\n0.3 0 9\n' \
    >"$TMP/sto-exc/excitation.mot"
run "$TMP/exc.csv" "$MODELS/trap3-excitation-tension-only" --set duration=0.1 &&
    run "$TMP/exc-mot.csv" "$TMP/sto-exc" --set excitation_file=excitation.mot --set duration=0.1 &&
    cmp -s "$TMP/exc.csv" "$TMP/exc-mot.csv"
ok $? "an excitation_file as .mot (its 'excitation' column, not 'activation') gives the CSV of the plain file"

# with activation_dynamics off an excitation_file is an activation_file
model exc-off trap3-excitation-tension-only
grep -v activation_dynamics "$MODELS/trap3-excitation-tension-only/PARAMS.DAT" >"$TMP/exc-off/PARAMS.DAT"
model act-off trap3-excitation-tension-only
grep -v 'activation_dynamics\|excitation_file' "$MODELS/trap3-excitation-tension-only/PARAMS.DAT" \
    >"$TMP/act-off/PARAMS.DAT"
echo 'activation_file = excitation.txt' >>"$TMP/act-off/PARAMS.DAT"
run "$TMP/x1.csv" "$TMP/exc-off" --set duration=0.05 && run "$TMP/x2.csv" "$TMP/act-off" --set duration=0.05 &&
    cmp -s "$TMP/x1.csv" "$TMP/x2.csv"
ok $? "excitation_file with activation_dynamics = off acts exactly as activation_file"

# tau_act and tau_deact take any value > 0 (docs/limb-decisions.md)
"$DMM" check "$MODELS/trap3-excitation-tension-only" --set tau_act=1e-6 --set tau_deact=1000 \
    >"$TMP/out" 2>"$TMP/err" && grep -q 'tau_act 1e-06 s, tau_deact 1000 s' "$TMP/out"
ok $? "tau_act = 1e-6 s and tau_deact = 1000 s are accepted (> 0, as the contract)"

# dmmgen reads a model with every kind of input
"$GEN" "$MODELS/trap2-mot-both-ends" --name both -o "$TMP" 2>"$TMP/err" &&
    "$GEN" "$MODELS/trap2-load-release-newmark" --name rel -o "$TMP" 2>>"$TMP/err" &&
    "$GEN" "$MODELS/trap3-excitation-tension-only" --name exc -o "$TMP" 2>>"$TMP/err" &&
    [ -s "$TMP/both_model.c" ] && [ -s "$TMP/rel_model.c" ] && [ -s "$TMP/exc_model.c" ]
ok $? "dmmgen accepts the models with a .mot motion, a load_file and an excitation_file"

# ---------------------------------------------------- dmm check lists them
# has FILE LINE...: every LINE is a whole line of FILE
has() {
    f=$1
    shift
    for l in "$@"; do
        grep -qxF -- "$l" "$f" || { echo "# missing line: $l"; return 1; }
    done
}
m="$MODELS/trap2-mot-both-ends"
"$DMM" check "$m" --set duration=0.3 >"$TMP/check" 2>"$TMP/err"
has "$TMP/check" \
    'driven      2 DOFs, the motion_file columns in SUPPORT.DAT order:' \
    '  u1x       node 1 direction 1 (x), SUPPORT.DAT:2' \
    '  u7x       node 7 direction 1 (x), SUPPORT.DAT:4' \
    "motion_file $m/motion.mot: 6 samples, 0 to 0.2 s (last sample held to the end at 0.3 s), columns u1x u7x (mm)" \
    'laws        sheath linear, tendon linear, passive thesis' \
    'activation  ramp to 1 over 0.05 s; activation_dynamics off (the activation is the excitation)' \
    'run         bdf2, velocity dependence on, force-length parabola'
ok $? "dmm check lists the driven DOFs (node, direction, SUPPORT.DAT line), the motion_file, the laws, bdf2"

m="$MODELS/trap3-drive-xy-newmark"
"$DMM" check "$m" >"$TMP/check" 2>"$TMP/err"
has "$TMP/check" \
    '  u9x       node 9 direction 1 (x), SUPPORT.DAT:4' \
    '  u9y       node 9 direction 2 (y), SUPPORT.DAT:5' \
    "motion_file $m/motion.csv: 5 samples, 0 to 0.2 s, columns u9x u9y (mm)"
ok $? "dmm check lists a node driven in x and in y, the columns in SUPPORT.DAT order"

m="$MODELS/trap2-load-release-newmark"
cp -r "$m" "$TMP/loads"
printf '# loads\n7 1 40\n3 1 0\n1 2 5\n' >"$TMP/loads/FORCE.DAT"
printf '0 0 0 0\n0.1 40 1 5\n0.4 15 1 5\n' >"$TMP/loads/load.txt"
"$DMM" check "$TMP/loads" >"$TMP/check" 2>"$TMP/err"
has "$TMP/check" \
    'load list   3 loads, the load_file columns in FORCE.DAT order:' \
    '  load1     node 7 direction 1 (x), FORCE.DAT:2, in time from load_file' \
    '  load2     node 3 direction 1 (x), FORCE.DAT:3, in time from load_file' \
    '  load3     node 1 direction 2 (y), FORCE.DAT:4, in time from load_file (on a fixed DOF: carried by its support, not applied)' \
    "load_file   $TMP/loads/load.txt: 3 samples, 0 to 0.4 s, columns load1 load2 load3 (N)"
ok $? "dmm check lists the loads in FORCE.DAT order as the load_file columns, and the load_file"
"$DMM" check "$MODELS/trap2-quickrelease-newmark" >"$TMP/check" 2>"$TMP/err"
grep -q '^  load1     node 7 direction 1 (x), FORCE.DAT:[0-9]*, 30 N$' "$TMP/check"
ok $? "dmm check gives a constant load's FORCE.DAT magnitude"

m="$MODELS/trap3-excitation-tension-only"
"$DMM" check "$m" >"$TMP/check" 2>"$TMP/err"
has "$TMP/check" \
    'laws        sheath toe (toe strain 0.02), tendon linear, passive tension_only' \
    "activation  excitation_file $m/excitation.txt: 6 samples, 0 to 0.3 s; activation_dynamics first_order, tau_act 0.01 s, tau_deact 0.04 s"
ok $? "dmm check lists the excitation_file, the activation dynamics and its time constants, the toe and tension-only laws"
"$DMM" check "$MODELS/trap3-tendon-wilson" --set activation_dynamics=first_order --set tau_deact=0.05 \
    --set tendon_law=toe --set tendon_toe_strain=0.03 >"$TMP/check" 2>"$TMP/err"
has "$TMP/check" \
    'laws        sheath linear, tendon toe (toe strain 0.03), passive thesis' \
    'activation  excitation ramp to 0.7 over 0.4 s; activation_dynamics first_order, tau_act 0.01 s, tau_deact 0.05 s'
ok $? "dmm check: with first_order dynamics the ramp is the excitation's"

# docs/robustness.md counts the kinds refused here.
kinds=$(grep -c '^refuse ' "$0")
grep -q "| $kinds kinds × run, check and dmmgen |" "$ROOT/docs/robustness.md"
ok $? "docs/robustness.md says $kinds kinds of malformed limb input"

finish
