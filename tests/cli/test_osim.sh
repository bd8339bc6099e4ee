#!/bin/sh
# dmm-osim, the OpenSim model importer (docs/file-formats.md, "Importing an
# OpenSim muscle"), on the .osim files of tests/osim/ (written from
# OpenSim's model schema) and variants of them:
# - the numbers it reads, from where (the muscle, a 3.0 activation model, the
#   document's <defaults>, OpenSim's class defaults), and the dmm-mkmuscle
#   command they make (--dry-run);
# - that command is what runs: a stand-in dmm-mkmuscle beside a copy of
#   dmm-osim records its arguments and its status comes back;
# - refusals, each naming the file and the line: malformed XML, not a model,
#   units, no such muscle, two of one name, another type, path wrapping,
#   missing or bad values;
# - with the real dmm-mkmuscle (once it has the Hill options), the imported
#   model is byte for byte the one built by hand from the same numbers.
# Prints TAP.  usage: test_osim.sh BUILD_DIR
set -u
BUILD=$(cd "$1" && pwd)
OSIM="$BUILD/dmm-osim"
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
D="$ROOT/tests/osim"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$ROOT/tests/tap.sh"

# ------------------------------------------------------------------ build
if [ ! -x "$OSIM" ]; then
    ok 1 "dmm-osim is built (it needs libexpat1-dev: make deps installs it)"
    finish
fi
# The Makefile builds dmm-osim only where the compiler finds expat.h: a
# compiler that cannot leaves it out and still builds dmm and the others.
cat >"$TMP/cc-noexpat" <<'EOF'
#!/bin/sh
# gcc, except that the probe for expat.h fails
for a in "$@"; do [ "$a" = -E ] && exit 1; done
exec gcc "$@"
EOF
chmod +x "$TMP/cc-noexpat"
plan=$(cd "$ROOT" && make -n -B BUILD="$TMP/b" CC="$TMP/cc-noexpat" all 2>&1)
echo "$plan" | grep -q 'dmm-mkmuscle' && ! echo "$plan" | grep -q 'dmm-osim' &&
    echo "$plan" | grep -q -- "-o $TMP/b/dmm\$"
ok $? "without expat.h the Makefile leaves dmm-osim out and builds dmm and the other tools"
plan=$(cd "$ROOT" && make -n -B BUILD="$TMP/b" all 2>&1)
echo "$plan" | grep -q -- '-lexpat -o '"$TMP/b/dmm-osim"
ok $? "with expat.h it builds dmm-osim, linked with -lexpat"

# ------------------------------------------------------ what is imported
# imports FILE MUSCLE 'OPTIONS': --dry-run prints dmm-mkmuscle OPTIONS -o DIR
imports() {
    "$OSIM" "$D/$1" --muscle "$2" -o "$TMP/out" --dry-run >"$TMP/cmd" 2>"$TMP/err"
    rc=$?
    got=$(cut -d' ' -f2- "$TMP/cmd")
    first=$(cut -d' ' -f1 "$TMP/cmd")
    [ $rc -eq 0 ] && [ "$got" = "$3 -o $TMP/out" ] && [ "$first" = "$BUILD/dmm-mkmuscle" ]
    ok $? "$1 $2: dmm-mkmuscle $3"
    [ "$got" = "$3 -o $TMP/out" ] || { echo "# got: $first $got"; sed 's/^/# /' "$TMP/err"; }
}
# says TEXT WHAT: the last import's report on stderr has the line TEXT
says() {
    grep -qF -- "$1" "$TMP/err"
    ok $? "$2"
    grep -qF -- "$1" "$TMP/err" || sed 's/^/# /' "$TMP/err"
}
SET='--set activation_dynamics=first_order'
imports leg.osim soleus_r "--max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 10 --tendon-strain-at-f0 0.045 --vmax 8 --tau-act 0.012 --tau-deact 0.055 --set max_isometric_force=1200 $SET"
says "dmm-osim: $D/leg.osim:28: Thelen2003Muscle 'soleus_r':" "the report names the muscle's file, line and type"
says "  tendon strain at F0          0.045                  (line 72: FmaxTendonStrain)" \
    "Thelen2003Muscle: the tendon strain at F0 is FmaxTendonStrain, with its line"
imports leg.osim gasmed_r "--max-isometric-force 1600 --optimal-fibre-length 50 --tendon-slack-length 400 --pennation 17 --tendon-strain-at-f0 0.06 --vmax 12 --tau-act 0.011 --tau-deact 0.045 --set max_isometric_force=1600 $SET"
says "(line 152: TendonForceLengthCurve strain_at_one_norm_force)" \
    "Millard2012EquilibriumMuscle: the tendon curve's strain_at_one_norm_force, not the fibre curve's (0.7)"
imports leg.osim tibant_r "--max-isometric-force 900 --optimal-fibre-length 98 --tendon-slack-length 223 --pennation 5 --tendon-strain-at-f0 0.04 --vmax 10 --tau-act 0.02 --tau-deact 0.07 --set max_isometric_force=900 $SET"
says "(line 203: tendon_strain_at_one_norm_force)" \
    "DeGrooteFregly2016Muscle: tendon_strain_at_one_norm_force, not the passive fibre strain"
imports leg.osim vasint_r "--max-isometric-force 1365 --optimal-fibre-length 87 --tendon-slack-length 136 --pennation 3 --tendon-strain-at-f0 0.04 --vmax 10 --tau-act 0.015 --tau-deact 0.05 --set max_isometric_force=1365 $SET"
[ "$(grep -c "(absent: OpenSim's default" "$TMP/err")" -eq 6 ]
ok $? "Thelen2003Muscle without them: OpenSim's defaults (vmax 10, tau 0.015 / 0.050 s, FmaxTendonStrain 0.04), each said"
imports leg.osim gaslat_r "--max-isometric-force 683 --optimal-fibre-length 64 --tendon-slack-length 385 --pennation 8 --tendon-strain-at-f0 0.049 --vmax 10 --tau-act 0.01 --tau-deact 0.04 --set max_isometric_force=683 --set activation_dynamics=off"
says "dmm-osim: note: ignore_tendon_compliance is true, but DMM's tendon is compliant" \
    "ignore_tendon_compliance = true: a note that DMM's tendon is compliant"
says "dmm-osim: note: ignore_activation_dynamics is true: the model gets activation_dynamics = off" \
    "ignore_activation_dynamics = true: activation_dynamics = off, and a note"
imports millard30.osim muscle "--max-isometric-force 1000 --optimal-fibre-length 100 --tendon-slack-length 200 --pennation 30 --tendon-strain-at-f0 0.033 --vmax 10 --tau-act 0.025 --tau-deact 0.08 --set max_isometric_force=1000 $SET"
says "(line 51, in MuscleFirstOrderActivationDynamicModel)" \
    "an OpenSim 3.0 Millard muscle: the time constants of its MuscleFirstOrderActivationDynamicModel"
imports defaults.osim rf_r "--max-isometric-force 1169 --optimal-fibre-length 114 --tendon-slack-length 310 --pennation 5 --tendon-strain-at-f0 0.05 --vmax 7 --tau-act 0.02 --tau-deact 0.05 --set max_isometric_force=1169 $SET"
says "(line 13, the document's <defaults>)" "a value absent from the muscle is taken from the document's <defaults>"
imports defaults.osim vl_r "--max-isometric-force 1871 --optimal-fibre-length 84 --tendon-slack-length 157 --pennation 5 --tendon-strain-at-f0 0.033 --vmax 10 --tau-act 0.01 --tau-deact 0.05 --set max_isometric_force=1871 $SET"
"$OSIM" "$D/leg.osim" --muscle soleus_r -o "$TMP/out" --panels 4 --dry-run 2>/dev/null |
    grep -q -- ' --tau-deact 0.055 --panels 4 --set '
ok $? "--panels N is passed on"

# --------------------------------------- the command is what is run
# A stand-in dmm-mkmuscle beside a copy of dmm-osim: it records its
# arguments, one a line, and exits with the status in $TMP/status.
mkdir -p "$TMP/bin"
cp "$OSIM" "$TMP/bin/dmm-osim"
cat >"$TMP/bin/dmm-mkmuscle" <<EOF
#!/bin/sh
for a in "\$@"; do printf '%s\n' "\$a"; done >"$TMP/argv"
exit \$(cat "$TMP/status")
EOF
chmod +x "$TMP/bin/dmm-mkmuscle"
echo 0 >"$TMP/status"
"$TMP/bin/dmm-osim" "$D/leg.osim" --muscle soleus_r -o "$TMP/o u t" --dry-run >"$TMP/cmd" 2>/dev/null
"$TMP/bin/dmm-osim" "$D/leg.osim" --muscle soleus_r -o "$TMP/o u t" 2>"$TMP/err"
rc=$?
# the printed command, read back by the shell, is the argument list run
(eval "set -- $(cat "$TMP/cmd")"; [ "$1" = "$TMP/bin/dmm-mkmuscle" ] || exit 1; shift
 for a in "$@"; do printf '%s\n' "$a"; done) >"$TMP/want"
[ $rc -eq 0 ] && cmp -s "$TMP/want" "$TMP/argv" && [ "$(sed -n '$p' "$TMP/argv")" = "$TMP/o u t" ] &&
    [ "$(wc -l <"$TMP/argv")" -eq 22 ]
ok $? "dmm-osim runs the dmm-mkmuscle beside it with the arguments --dry-run prints (shell-quoted)"
[ $rc -eq 0 ] || sed 's/^/# /' "$TMP/err"
grep -q "^dmm-osim: running $TMP/bin/dmm-mkmuscle --max-isometric-force 1200 " "$TMP/err"
ok $? "it says what it runs"
echo 2 >"$TMP/status"
"$TMP/bin/dmm-osim" "$D/leg.osim" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 2 ] && grep -q "dmm-mkmuscle refused (status 2; its message above: the imported numbers or the output directory): nothing written" "$TMP/err"
ok $? "dmm-mkmuscle's refusal is dmm-osim's, with its status"
rm -f "$TMP/bin/dmm-mkmuscle"
"$TMP/bin/dmm-osim" "$D/leg.osim" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "cannot run $TMP/bin/dmm-mkmuscle" "$TMP/err"
ok $? "no dmm-mkmuscle beside it: refused, saying where it looked"

# ------------------------------------------------------------ refusals
# refuses FILE MUSCLE 'MESSAGE' WHAT: status 2, stderr "dmm-osim: MESSAGE"
refuses() {
    "$OSIM" "$1" --muscle "$2" -o "$TMP/out" --dry-run >"$TMP/cmd" 2>"$TMP/err"
    rc=$?
    [ $rc -eq 2 ] && [ ! -s "$TMP/cmd" ] && [ ! -e "$TMP/out" ] &&
        grep -qF -- "dmm-osim: $3" "$TMP/err"
    r=$?
    ok $r "$4"
    [ $r -eq 0 ] || { echo "# status $rc, want: dmm-osim: $3"; sed 's/^/# /' "$TMP/err"; }
}
L="$D/leg.osim"
refuses "$D/malformed.osim" soleus_r "$D/malformed.osim:9: malformed XML: mismatched tag" \
    "malformed XML: the file and line of the mismatched tag"
head -100 "$L" >"$TMP/cut.osim"
refuses "$TMP/cut.osim" soleus_r "$TMP/cut.osim:101: malformed XML: " \
    "a file cut short: malformed XML at its end"
printf '<?xml version="1.0"?>\n<OpenSimDocument>\n<Model>&undefined;</Model></OpenSimDocument>\n' \
    >"$TMP/entity.osim"
refuses "$TMP/entity.osim" x "$TMP/entity.osim:3: malformed XML: undefined entity" \
    "an undefined entity: malformed XML, with its line"
{
    printf '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n<!ENTITY lol0 "lol">\n'
    i=1
    while [ $i -le 9 ]; do
        printf '<!ENTITY lol%d "' $i
        j=0; while [ $j -lt 10 ]; do printf '&lol%d;' $((i - 1)); j=$((j + 1)); done
        printf '">\n'
        i=$((i + 1))
    done
    printf ']>\n<OpenSimDocument><Model><credits>&lol9;</credits></Model></OpenSimDocument>\n'
} >"$TMP/bomb.osim"
refuses "$TMP/bomb.osim" x "$TMP/bomb.osim:14: malformed XML: limit on input amplification factor" \
    "an entity expansion bomb: refused by expat's amplification limit, at once"
refuses "$D/not-a-model.osim" soleus_r \
    "$D/not-a-model.osim:3: not an OpenSim model: the root element is <svg>, not <OpenSimDocument>" \
    "another XML document: not an OpenSim model"
refuses "$L" nosuch "$L:26: no muscle named 'nosuch'; its forces: soleus_r, gasmed_r, tibant_r, vasint_r, gaslat_r, semiten_r, bifemsh_r, hip_flexion_r" \
    "no muscle of that name: the ForceSet's line and the forces it has (not the bodies)"
refuses "$L" femur_r "$L:26: no muscle named 'femur_r'" "a body's name is not a muscle's"
refuses "$L" semiten_r "$L:322: muscle 'semiten_r' wraps over an obstacle (PathWrap 'semiten_r-wrap'): DMM's muscle is straight from origin to insertion; path wrapping is not supported" \
    "path wrapping: refused at the PathWrap's line"
refuses "$L" bifemsh_r "$L:349: 'bifemsh_r' is a RigidTendonMuscle: dmm-osim imports Millard2012EquilibriumMuscle, Thelen2003Muscle and DeGrooteFregly2016Muscle" \
    "an unsupported muscle type (RigidTendonMuscle), at its line"
refuses "$L" hip_flexion_r "$L:389: 'hip_flexion_r' is a CoordinateActuator:" \
    "a force that is not a muscle (CoordinateActuator)"
refuses "$D/defaults.osim" default "$D/defaults.osim:27: no muscle named 'default'" \
    "a <defaults> object is not a muscle"

# variants of leg.osim: sed EXPR, the line it hits (the first with PATTERN)
# var NAME 'SED' PATTERN: writes $TMP/NAME.osim; $line is PATTERN's line
var() {
    line=$(grep -n -m1 -- "$3" "$L" | cut -d: -f1)
    sed "$2" "$L" >"$TMP/$1.osim"
}
f0=$(grep -n -m1 '<max_isometric_force>1200<' "$L" | cut -d: -f1)
var units 's|<length_units>meters<|<length_units>millimeters<|' '<length_units>'
refuses "$TMP/units.osim" soleus_r "$TMP/units.osim:$line: length_units 'millimeters': dmm-osim reads models in meters" \
    "length_units other than meters"
var funits 's|<force_units>N<|<force_units>kN<|' '<force_units>'
refuses "$TMP/funits.osim" soleus_r "$TMP/funits.osim:$line: force_units 'kN':" "force_units other than N"
var dup 's|name="gasmed_r"|name="soleus_r"|' 'name="gasmed_r"'
refuses "$TMP/dup.osim" soleus_r "$TMP/dup.osim:$line: two forces are named 'soleus_r' (the first on line 28)" \
    "two forces of one name: the second's line and the first's"
for p in max_isometric_force optimal_fiber_length tendon_slack_length; do
    var "no-$p" "29,82{/<$p>/d;}" '<Thelen2003Muscle name="soleus_r">'
    refuses "$TMP/no-$p.osim" soleus_r "$TMP/no-$p.osim:28: Thelen2003Muscle 'soleus_r' has no $p: it is required" \
        "$p missing: refused as required, at the muscle's line"
done
var no-pen '/name="vasint_r"/,/<\/Thelen2003Muscle>/{/<pennation_angle_at_optimal>/d;}' 'name="vasint_r"'
refuses "$TMP/no-pen.osim" vasint_r "$TMP/no-pen.osim:$line: Thelen2003Muscle 'vasint_r' has no pennation_angle_at_optimal, and OpenSim's default 0: must be > 0 and < pi/2 rad" \
    "pennation absent: OpenSim's default 0 is refused (no pennate panels)"
for v in abc '' ' ' nan inf 1e999 '1200 N' 0x; do
    var "f0-$v" "${f0}s|>1200<|>$v<|" '<max_isometric_force>1200<'
    refuses "$TMP/f0-$v.osim" soleus_r "$TMP/f0-$v.osim:$f0: max_isometric_force '$(echo "$v" | sed 's/^ *//')' is not a finite number" \
        "max_isometric_force '$v' is not a number: its line"
done
# a denormal is finite: it underflows (it was called not finite)
var f0-den "${f0}s|>1200<|>1e-320<|" '<max_isometric_force>1200<'
refuses "$TMP/f0-den.osim" soleus_r "$TMP/f0-den.osim:$f0: max_isometric_force '1e-320' is too small to be told from 0" \
    "max_isometric_force 1e-320: too small, its line"
# bad NAME LINE-PATTERN 'OLD' 'NEW' MUSCLE 'MESSAGE AFTER FILE:LINE: '
bad() {
    line=$(grep -n -m1 -- "$2" "$L" | cut -d: -f1)
    sed "${line}s|$3|$4|" "$L" >"$TMP/$1.osim"
    refuses "$TMP/$1.osim" "$5" "$TMP/$1.osim:$line: $6" "$1: $6"
}
bad f0-neg '<max_isometric_force>1200<' '>1200<' '>-5<' soleus_r 'max_isometric_force = -5: must be > 0 (N)'
bad f0-zero '<max_isometric_force>1200<' '>1200<' '>0<' soleus_r 'max_isometric_force = 0: must be > 0 (N)'
bad lopt-neg '<optimal_fiber_length>0.06<' '>0.06<' '>-0.06<' soleus_r 'optimal_fiber_length = -0.06: must be > 0 (m)'
bad lts-zero '<tendon_slack_length>0.25<' '>0.25<' '>0<' soleus_r 'tendon_slack_length = 0: must be > 0 (m)'
bad pen-zero '<pennation_angle_at_optimal>0.174' '>0.1745[0-9]*<' '>0<' soleus_r 'pennation_angle_at_optimal = 0: must be > 0 and < pi/2 rad'
bad pen-big '<pennation_angle_at_optimal>0.174' '>0.1745[0-9]*<' '>1.6<' soleus_r 'pennation_angle_at_optimal = 1.6: must be > 0 and < pi/2 rad'
bad vmax-zero '<max_contraction_velocity>8<' '>8<' '>0<' soleus_r 'max_contraction_velocity = 0: must be > 0'
bad tau-zero '<activation_time_constant>0.012<' '>0.012<' '>0<' soleus_r 'activation_time_constant = 0: must be > 0 (s)'
bad taud-neg '<deactivation_time_constant>0.055<' '>0.055<' '>-1<' soleus_r 'deactivation_time_constant = -1: must be > 0 (s)'
bad strain-big '<FmaxTendonStrain>' '>0.045<' '>1.5<' soleus_r 'FmaxTendonStrain = 1.5: must be > 0 and < 1'
bad curve-strain '<strain_at_one_norm_force>0.0599' '>0.0599[0-9]*<' '>0<' gasmed_r 'TendonForceLengthCurve strain_at_one_norm_force = 0: must be > 0 and < 1'
bad dg-strain '<tendon_strain_at_one_norm_force>' '>0.04[0-9]*<' '>abc<' tibant_r "tendon_strain_at_one_norm_force 'abc' is not a finite number"
bad bool '<ignore_tendon_compliance>false' '>false<' '>yes<' soleus_r "ignore_tendon_compliance 'yes': use true or false (in any case), or 1 or 0"
# OpenSim reads a boolean with SimTK::String::tryConvertToBool: true and
# false in any case, or 1 and 0 (Python scripts write True and False):
# each the same command as the lower-case word; yes and 2 stay refused
for v in True:true TRUE:true 1:true False:false 0:false; do
    line=$(grep -n -m1 -- '<ignore_activation_dynamics>false' "$L" | cut -d: -f1)
    sed "${line}s|>false<|>${v%%:*}<|" "$L" >"$TMP/bool-a.osim"
    sed "${line}s|>false<|>${v##*:}<|" "$L" >"$TMP/bool-b.osim"
    "$OSIM" "$TMP/bool-a.osim" --muscle soleus_r -o "$TMP/out" --dry-run >"$TMP/bool-a" 2>"$TMP/err" &&
        "$OSIM" "$TMP/bool-b.osim" --muscle soleus_r -o "$TMP/out" --dry-run >"$TMP/bool-b" 2>/dev/null &&
        cmp -s "$TMP/bool-a" "$TMP/bool-b" && [ -s "$TMP/bool-a" ]
    ok $? "ignore_activation_dynamics ${v%%:*}: read as OpenSim reads it, the command of ${v##*:}"
done
bad bool2 '<ignore_activation_dynamics>false' '>false<' '>2<' soleus_r "ignore_activation_dynamics '2': use true or false (in any case), or 1 or 0"
long=$(printf '%0300d' 1)
bad long '<max_isometric_force>1200<' '>1200<' ">$long<" soleus_r 'the value of <max_isometric_force> is longer than 255 characters'
sed "${f0}p" "$L" >"$TMP/twice.osim"
refuses "$TMP/twice.osim" soleus_r "$TMP/twice.osim:$((f0 + 1)): max_isometric_force is given twice (first on line $f0)" \
    "a property given twice: the second's line and the first's"
{ echo '<?xml version="1.0"?>'; echo '<OpenSimDocument>'
  i=0; while [ $i -lt 300 ]; do printf '<a>'; i=$((i + 1)); done; echo; } >"$TMP/deep.osim"
refuses "$TMP/deep.osim" x "$TMP/deep.osim:3: elements nested deeper than 256 levels" \
    "elements nested 300 deep: refused, not a stack overflow"

# the command line and the input file
"$OSIM" "$L" -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q 'give MODEL.osim, --muscle NAME and -o MODEL_DIR' "$TMP/err"
ok $? "no --muscle: refused with the usage"
"$OSIM" "$L" --muscle soleus_r 2>"$TMP/err"
[ $? -eq 2 ] && grep -q 'give MODEL.osim, --muscle NAME and -o MODEL_DIR' "$TMP/err"
ok $? "no -o: refused with the usage"
"$OSIM" "$L" --muscle '' -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "an empty name" "$TMP/err"
ok $? "an empty muscle name is refused"
for p in 0 -1 x 2.5 ''; do
    "$OSIM" "$L" --muscle soleus_r -o "$TMP/out" --panels "$p" --dry-run >/dev/null 2>"$TMP/err"
    [ $? -eq 2 ] && grep -q -- "--panels '$p': a whole number from 1" "$TMP/err"
    ok $? "--panels '$p' is refused"
done
# --pennation DEG: a parallel-fibred muscle (0) built at DEG instead
line=$(grep -n -m1 '<pennation_angle_at_optimal>0.174' "$L" | cut -d: -f1)
sed "${line}s|>0.1745[0-9]*<|>0<|" "$L" >"$TMP/pen0.osim"
"$OSIM" "$TMP/pen0.osim" --muscle soleus_r -o "$TMP/out" --dry-run 2>"$TMP/err" >/dev/null
grep -qF -- "$TMP/pen0.osim:$line: pennation_angle_at_optimal = 0: must be > 0 and < pi/2 rad: DMM's muscle is pennate panels between two sheaths, and fibres parallel to them (0) enclose no volume (--pennation DEG builds it at DEG degrees instead)" "$TMP/err"
ok $? "pennation 0 without --pennation: refused, and the refusal names the option"
"$OSIM" "$TMP/pen0.osim" --muscle soleus_r -o "$TMP/out" --pennation 8 --dry-run \
    >"$TMP/cmd" 2>"$TMP/err"
[ $? -eq 0 ] && [ "$(cut -d' ' -f2- "$TMP/cmd")" = "--max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 8 --tendon-strain-at-f0 0.045 --vmax 8 --tau-act 0.012 --tau-deact 0.055 --set max_isometric_force=1200 $SET -o $TMP/out" ] &&
    grep -qF -- "(--pennation 8; the file's 0, line $line)" "$TMP/err"
ok $? "--pennation 8 on a muscle at 0: built at 8 degrees, the report says the file's 0 and its line"
"$OSIM" "$L" --muscle soleus_r -o "$TMP/out" --pennation 20 --dry-run >"$TMP/cmd" 2>"$TMP/err"
[ $? -eq 0 ] && grep -q -- '--pennation 20 ' "$TMP/cmd" &&
    grep -qF -- "(--pennation 20; the file's 0.17453" "$TMP/err"
ok $? "--pennation replaces a pennate muscle's angle too, and says which it replaced"
sed "${line}s|>0.1745[0-9]*<|>abc<|" "$L" >"$TMP/pen-abc.osim"
"$OSIM" "$TMP/pen-abc.osim" --muscle soleus_r -o "$TMP/out" --pennation 8 --dry-run \
    >"$TMP/cmd" 2>"$TMP/err"
[ $? -eq 2 ] && [ ! -s "$TMP/cmd" ] &&
    grep -qF -- "$TMP/pen-abc.osim:$line: pennation_angle_at_optimal 'abc' is not a finite number" "$TMP/err"
ok $? "--pennation does not excuse a file whose pennation is not a number"
for p in 0 90 -5 x '' nan inf 1e999 '8 deg'; do
    "$OSIM" "$L" --muscle soleus_r -o "$TMP/out" --pennation "$p" --dry-run >"$TMP/cmd" 2>"$TMP/err"
    [ $? -eq 2 ] && [ ! -s "$TMP/cmd" ] &&
        grep -qF -- "--pennation '$p': degrees, more than 0 and less than 90" "$TMP/err"
    ok $? "--pennation '$p' is refused"
done
# --ignore-wrapping: the Hill parameters of a muscle whose path wraps
"$OSIM" "$L" --muscle semiten_r -o "$TMP/out" --ignore-wrapping --dry-run >"$TMP/cmd" 2>"$TMP/err"
[ $? -eq 0 ] && [ "$(cut -d' ' -f2- "$TMP/cmd")" = "--max-isometric-force 410 --optimal-fibre-length 201 --tendon-slack-length 256 --pennation 5 --tendon-strain-at-f0 0.049 --vmax 10 --tau-act 0.01 --tau-deact 0.04 --set max_isometric_force=410 $SET -o $TMP/out" ] &&
    grep -qF -- "dmm-osim: note: $L:322: the path wraps over 1 obstacle (PathWrap 'semiten_r-wrap'), ignored (--ignore-wrapping)" "$TMP/err"
ok $? "--ignore-wrapping: semiten_r imported, with a note naming the PathWrap's line"
"$OSIM" "$L" --muscle semiten_r -o "$TMP/out" --dry-run >"$TMP/cmd" 2>"$TMP/err"
[ $? -eq 2 ] && grep -qF -- "(--ignore-wrapping imports its Hill parameters all the same)" "$TMP/err"
ok $? "without it the refusal names --ignore-wrapping"
"$OSIM" "$L" --muscle soleus_r -o "$TMP/out" --ignore-wrapping --dry-run >/dev/null 2>"$TMP/err"
[ $? -eq 0 ] && ! grep -q "wraps" "$TMP/err"
ok $? "--ignore-wrapping on a muscle that does not wrap: no note"
"$OSIM" "$L" "$L" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "one MODEL.osim only" "$TMP/err"
ok $? "two model files are refused"
"$OSIM" "$TMP/none.osim" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "^dmm-osim: $TMP/none.osim: cannot open" "$TMP/err"
ok $? "a missing file: refused, named"
"$OSIM" "$D" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "^dmm-osim: $D: is a directory" "$TMP/err"
ok $? "a directory is not read ($(head -1 "$TMP/err"))"
mkfifo "$TMP/fifo.osim"
"$OSIM" "$TMP/fifo.osim" --muscle soleus_r -o "$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "FIFO" "$TMP/err"
ok $? "a FIFO is refused before it is opened (no wait)"
"$OSIM" --help | grep -q '^usage: dmm-osim MODEL.osim --muscle NAME -o MODEL_DIR'
ok $? "--help prints the usage"

# ---------------------- imported = built by hand (the real dmm-mkmuscle)
# Byte for byte: the model dmm-osim imports and the one dmm-mkmuscle builds
# from the numbers typed by hand.  Needs dmm-mkmuscle's Hill options (the
# Hill-parameter builder of issue 15); until they exist this part is
# skipped, and says so (no test is counted for it).
MK="$BUILD/dmm-mkmuscle"
if "$MK" --help 2>/dev/null | grep -q -- '--max-isometric-force'; then
    "$OSIM" "$L" --muscle soleus_r -o "$TMP/imported" >/dev/null 2>"$TMP/err"
    r1=$?
    "$MK" --max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 \
        --pennation 10 --tendon-strain-at-f0 0.045 --vmax 8 --tau-act 0.012 --tau-deact 0.055 \
        --set max_isometric_force=1200 --set activation_dynamics=first_order \
        -o "$TMP/by-hand" >/dev/null 2>>"$TMP/err"
    r2=$?
    [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && diff -r "$TMP/imported" "$TMP/by-hand" >"$TMP/diff"
    ok $? "soleus_r imported from leg.osim is byte for byte the model built by hand from its numbers"
    [ -s "$TMP/diff" ] && head -20 "$TMP/diff" | sed 's/^/# /'
    [ $r1 -eq 0 ] && [ $r2 -eq 0 ] || sed 's/^/# /' "$TMP/err"
    "$BUILD/dmm" run "$TMP/imported" --format sto --units si --name soleus_r -o "$TMP/s.sto" \
        2>"$TMP/err" && grep -q '	soleus_r|normalized_tendon_force' "$TMP/s.sto"
    ok $? "the imported muscle runs, and its SI .sto has soleus_r|normalized_tendon_force"
else
    echo "# SKIP imported = built by hand: $MK has no --max-isometric-force yet (the Hill-parameter builder of issue 15)"
fi

finish
