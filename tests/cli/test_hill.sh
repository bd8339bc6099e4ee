#!/bin/sh
# dmm-mkmuscle from Hill parameters (issue 15): the muscle it writes, the
# isometric force it delivers through build/dmm, the same files from the
# same numbers, and the refusals.  Prints TAP.
# usage: test_hill.sh BUILD_DIR
set -u
B="$1"
MK="$B/dmm-mkmuscle"
DMM="$B/dmm"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# The last value of column NAME of a result CSV.
last() { # CSV NAME
    awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
        { v = $c } END { print v }' "$1"
}
# Whether |A / B - 1| <= TOL.
near() { # A B TOL
    awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { exit !(a / b - 1 <= tol && 1 - a / b <= tol) }'
}
# The value of KEY in MODEL/PARAMS.DAT.
param() { # MODEL KEY
    awk -v k="$2" '$1 == k && $2 == "=" { print $3 }' "$1/PARAMS.DAT"
}

HILL="--max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 20"
C20=0.93969262078590838 # cos 20 degrees

# ------------------------------------------ the force it delivers (issue 15)
# shellcheck disable=SC2086
"$MK" $HILL -o "$TMP/m" >"$TMP/out" 2>"$TMP/err"
ok $? "dmm-mkmuscle builds a muscle from F0 = 1200 N, l_opt 60 mm, tendon slack 250 mm, 20 deg"
"$DMM" run "$TMP/m" -o "$TMP/m.csv" 2>"$TMP/err"
ok $? "build/dmm runs it (its own PARAMS.DAT and MOTION.DAT: the isometric check)"
F=$(last "$TMP/m.csv" muscle_force)
near "$F" "$(awk -v c=$C20 'BEGIN { printf "%.9f", 1200 * c }')" 0.02
ok $? "it delivers 1200 cos(20 deg) = 1127.6 N +- 2 % isometric at full activation: $F N"
[ "$(last "$TMP/m.csv" activation)" = 1 ]
ok $? "at full activation at the end of the run"
grep -q "check: full activation.*= 1.0000 F0 cos(pennation)" "$TMP/out"
ok $? "it says what the check gave: $(sed -n 's/.*: force \([^;]*\);.*/\1/p' "$TMP/out")"
# The length of the check: tendon slack (1 + e*) + l_opt cos(alpha).
L=$(awk 'FNR == 1 { f++ } /^[ \t]*#/ || NF == 0 { next }
    f == 1 { x[$1] = $2; n = $1 } f == 2 { d = $2 } END { printf "%.6f", x[n] - x[1] + d }' \
    "$TMP/m/NODES.DAT" "$TMP/m/MOTION.DAT")
LREF=$(awk 'FNR == 1 { f++ } /^[ \t]*#/ || NF == 0 { next } f == 1 { x[$1] = $2; n = $1 }
    END { printf "%.6f", x[n] - x[1] }' "$TMP/m/NODES.DAT")
near "$LREF" "$(awk -v c=$C20 'BEGIN { printf "%.9f", 250 + 60 * c }')" 1e-6
ok $? "at rest the muscle-tendon length is the slack length + l_opt cos(alpha): $LREF mm"
grep -q "muscle-tendon length $(printf '%.6g' "$L") mm" "$TMP/out"
ok $? "the check's length, $L mm, is the one it prints"

# ------------------------------------------------------ what it writes
m="$TMP/m"
[ "$(param "$m" tendon_law)" = toe ] && [ "$(param "$m" sheath_law)" = toe ] &&
    [ "$(param "$m" passive)" = tension_only ] && [ "$(param "$m" vmax)" = 10 ] &&
    [ "$(param "$m" activation_dynamics)" = first_order ] &&
    [ "$(param "$m" tau_act)" = 0.01 ] && [ "$(param "$m" tau_deact)" = 0.04 ]
ok $? "PARAMS.DAT: toe tendon and sheaths, tension-only passive, vmax 10 l_opt/s, tau 0.01/0.04 s"
# The tendon (type 3) carries F0 at strain 0.049: E A (et c + e0 - et).
awk -v e0=0.049 -v E="$(param "$m" e_tendon)" -v et="$(param "$m" tendon_toe_strain)" '
    /^[ \t]*#/ || NF == 0 { next } $4 == 3 { A = $3 * $5 }
    END { c = (exp(3) - 1) / (3 * exp(3)); f = E * A * (et * c + e0 - et)
          exit !(f / 1200 - 1 < 1e-4 && 1 - f / 1200 < 1e-4) }' "$m/CONNECT.DAT"
ok $? "the toe tendon's strain at F0 is --tendon-strain-at-f0 (0.049)"
awk -v e0=0.049 -v et="$(param "$m" tendon_toe_strain)" 'BEGIN {
    c = (exp(3) - 1) / (3 * exp(3)); r = et * c / (et * c + e0 - et)
    exit !(r > 0.3333 && r < 0.3334) }'
ok $? "its toe ends at F0/3 (Thelen 2003's tendon: toe strain 0.609 e0, F_toe 0.33 F0)"
awk '/^[ \t]*#/ || NF == 0 { next } { n++ } $4 == 1 { f++; l = 1 } $4 == 2 { s++ } $4 == 3 { t++ }
     END { exit !(f == 9 && s == 16 && t == 1) }' "$m/CONNECT.DAT"
ok $? "8 panels by default: 9 fibre bundles, 16 sheath segments, 1 tendon"
# Fibre length and pennation at rest (NODES.DAT: fibre 1 from node 1 to 2,
# sheath from node 1 to 3).
awk '/^[ \t]*#/ || NF == 0 { next } { x[$1] = $2; y[$1] = $3 }
     END { fx = x[2] - x[1]; fy = y[2] - y[1]; sx = x[3] - x[1]; sy = y[3] - y[1]
           lf = sqrt(fx * fx + fy * fy); a = atan2(fx * sy - fy * sx, fx * sx + fy * sy)
           a = -a * 45 / atan2(1, 1)
           exit !(lf > 59.9999 && lf < 60.0001 && a > 19.999 && a < 20.001) }' "$m/NODES.DAT"
ok $? "the geometry is at optimal fibre length: fibres 60 mm at 20 deg to the sheaths"

# ------------------------------------------- the same numbers, the same files
# shellcheck disable=SC2086
"$MK" --pennation=20.00000000000001 --tendon-slack-length 0.25e3 --optimal-fibre-length 60.0 \
    --max-isometric-force 1200.0000000000002 --tendon-strain-at-f0 0.049 --vmax 10 \
    --panels 8 -o "$TMP/m2" >/dev/null 2>&1
diff -r "$TMP/m" "$TMP/m2" >/dev/null
ok $? "the same numbers in another order and spelling give byte-identical files"
# shellcheck disable=SC2086
"$MK" $HILL --tau-act 0.015 -o "$TMP/m3" >/dev/null 2>&1 && [ "$(param "$TMP/m3" tau_act)" = 0.015 ]
ok $? "--tau-act sets tau_act"

# ---------------------------------------------------------------- refusals
refuse() { # WHAT PATTERN ARGS...
    what=$1 pat=$2
    shift 2
    rm -rf "$TMP/bad"
    "$MK" "$@" -o "$TMP/bad" >/dev/null 2>"$TMP/err"
    rc=$?
    [ $rc -ne 0 ] && grep -q -- "$pat" "$TMP/err" && [ ! -e "$TMP/bad" ] &&
        [ -z "$(ls -d "$TMP"/bad.tmp.* 2>/dev/null)" ]
    ok $? "refused, nothing written: $what ($(head -1 "$TMP/err"))"
}
# shellcheck disable=SC2086
{
    refuse "a Hill parameter without F0" "is a Hill parameter" --optimal-fibre-length 60 \
        --sheath-length 40 --pennation 30 --fibre-length 12 --depth 5
    refuse "an architecture option with F0" "derives it" $HILL --depth 5
    refuse "--set vmax with F0" "comes from --vmax" $HILL --set vmax=8
    refuse "no tendon slack length" "tendon-slack-length must be given" \
        --max-isometric-force 1200 --optimal-fibre-length 60 --pennation 20
    refuse "pennation 0" "pennation must be given, between 0 and 90" \
        --max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 0
    refuse "a negative F0" "max-isometric-force must be > 0" --max-isometric-force -1 \
        --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 20
    refuse "a tendon strain of 0.6" "tendon-strain-at-f0 must be between" $HILL \
        --tendon-strain-at-f0 0.6
    refuse "a tendon too short for the fibres' slant" "too short for fibres" \
        --max-isometric-force 1200 --optimal-fibre-length 100 --tendon-slack-length 10 --pennation 30
    refuse "sheaths longer than the tendon" "leaves no free tendon" $HILL --sheath-length 300
    refuse "--calibrate maybe" "use off or on" $HILL --calibrate maybe
}

# ------------------------------------------------------------------ help
"$MK" --help >"$TMP/help"
for o in --max-isometric-force --optimal-fibre-length --tendon-slack-length --pennation \
    --tendon-strain-at-f0 --vmax --panels --tau-act --tau-deact; do
    grep -q -- "$o" "$TMP/help" || echo "# --help lacks $o"
done
grep -q -- "--tau-deact" "$TMP/help" && grep -q "units mm, N, s, degrees" "$TMP/help"
ok $? "--help lists the Hill options and says their units (mm, N, s, degrees)"
finish
