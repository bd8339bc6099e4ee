#!/bin/sh
# dmm-mkmuscle from Hill parameters (issue 15): the muscle it writes, the
# isometric force it delivers through build/dmm, the same files from the
# same numbers, and the refusals.  Prints TAP.
# usage: test_hill.sh BUILD_DIR
set -u
B="$1"
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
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

# Long strap muscles at small pennation, from OpenSim's models: the
# gracilis of gait2392 (162 N, 352 mm, 126 mm, 3 degrees) and the
# sartorius of Rajagopal2016 (249.4 N, 403 mm, 124 mm, 1.5 degrees) were
# refused as mechanisms: in single precision their sheath nodes' sideways
# pivot (~3e-7 of the scaled rigidity) cannot be told from a mechanism's
# rounding; the probe's second look in double (port/host/dmm_diag.c)
# builds them, and their checks deliver F0 cos(pennation).
# builds F0 L_OPT L_TS PENNATION: dmm-mkmuscle builds it, and its check
# delivers F0 cos(pennation)
builds() {
    rm -rf "$TMP/built"
    "$MK" --max-isometric-force "$1" --optimal-fibre-length "$2" --tendon-slack-length "$3" \
        --pennation "$4" -o "$TMP/built" >"$TMP/out" 2>&1 &&
        grep -q "check: full activation.*= 1.0000 F0 cos(pennation)" "$TMP/out"
}
for m in "grac 162 352 126 3" "sart 249.4 403 124 1.5"; do
    set -- $m
    builds "$2" "$3" "$4" "$5"
    ok $? "the $1 of OpenSim's models ($2 N, $3 mm fibres at $5 degrees) builds, not a mechanism"
done

# Short fibres on a long tendon (20 N, 10 mm fibres, 400 mm tendon, 5
# degrees): the force grows as the fibre area to the power 4 to 6 there,
# and the area's tries cycled about the target for all 40 ("the fibre area
# did not converge"); the bracket of the area (mk_bracketed) reaches it.
"$MK" --max-isometric-force 20 --optimal-fibre-length 10 --tendon-slack-length 400 \
    --pennation 5 -o "$TMP/long-tendon" >"$TMP/out" 2>&1
FT=$(sed -n 's/.*: force \([0-9.]*\) N = [0-9.]* F0 cos(pennation) (\([0-9.]*\) N).*/\1 \2/p' "$TMP/out")
[ -n "$FT" ] && near $FT 1e-4
ok $? "20 N on 10 mm fibres with a 400 mm tendon: the area calibrated within 1e-4 ($FT)"

# Weak muscles with long fibres and tendons: their Jacobian's constraint
# gradients (mm^2) are a million times their softest stiffness (N/mm) at
# the check's first activation, and one pivot scale for the matrix called
# it singular ("static step 1 of 20 (activation 0.05): singular
# Jacobian"); the LU's second look in each block's units (core/dmm_lu.h)
# builds them.
for m in "20 250 400 30" "1 100 400 30" "50 250 400 45" "1 50 400 5"; do
    set -- $m
    builds "$1" "$2" "$3" "$4"
    ok $? "a weak muscle, $1 N on $2 mm fibres with a $3 mm tendon at $4 degrees, builds and delivers F0 cos(pennation)"
done

# A muscle whose force grows faster than its fibre area (8,000 N on
# fibres of 10 mm, a tendon of 300 mm, 3 panels: d ln F / d ln k = 1.9):
# the fixed point k F0 / F swung about the target and was 0.2 % off after
# 40 tries, and nothing was written; the secant that takes over reaches it.
"$MK" --max-isometric-force 8000 --optimal-fibre-length 10 --tendon-slack-length 300 \
    --pennation 25 --panels 3 -o "$TMP/stiff" >"$TMP/out" 2>"$TMP/err"
ok $? "dmm-mkmuscle calibrates 8,000 N on 10 mm fibres with a 300 mm tendon $(head -c 120 "$TMP/err")"
FT=$(sed -n 's/.*: force \([0-9.]*\) N = [0-9.]* F0 cos(pennation) (\([0-9.]*\) N).*/\1 \2/p' "$TMP/out")
[ -n "$FT" ] && near $FT 1e-4
ok $? "and its check delivers F0 cos(pennation) within the calibration's 1e-4: $FT N"

# ------------------------------------------------------ what it writes
m="$TMP/m"
[ "$(param "$m" tendon_law)" = toe ] && [ "$(param "$m" sheath_law)" = toe ] &&
    [ "$(param "$m" passive)" = tension_only ] && [ "$(param "$m" vmax)" = 10 ] &&
    [ "$(param "$m" activation_dynamics)" = first_order ] &&
    [ "$(param "$m" tau_act)" = 0.01 ] && [ "$(param "$m" tau_deact)" = 0.04 ] &&
    [ -z "$(param "$m" max_isometric_force)" ]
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

# ------------------------------------------------- the reference curves
# OpenSim's default Millard2012 curves at their defining points.
"$MK" --reference-curve force-length >"$TMP/fl.csv" &&
    "$MK" --reference-curve force-velocity >"$TMP/fv.csv"
ok $? "--reference-curve prints the force-length and force-velocity curves"
at() { # CSV X COLUMN: the value of column COLUMN (2, 3...) at X
    awk -F, -v x="$2" -v c="$3" 'NR > 1 && $1 + 0 == x + 0 { print $c }' "$1"
}
[ "$(at "$TMP/fl.csv" 1.00 2)" = 1.000000 ] && [ "$(at "$TMP/fl.csv" 0.44 2)" = 0.100000 ] &&
    [ "$(at "$TMP/fl.csv" 1.90 2)" = 0.100000 ] && [ "$(at "$TMP/fl.csv" 0.60 3)" = 0.000000 ] &&
    [ "$(at "$TMP/fl.csv" 0.70 3)" = 0.437500 ]
ok $? "Millard2012 f_L: 1 at l_opt, its minimum 0.1 below 0.4441 and above 1.8123; DMM's parabola 0 at 0.6, 0.4375 at 0.7"
[ "$(at "$TMP/fv.csv" 0.00 2)" = 1.000000 ] && [ "$(at "$TMP/fv.csv" -1.00 2)" = 0.000000 ] &&
    [ "$(at "$TMP/fv.csv" 1.00 2)" = 1.400000 ] &&
    awk -v a="$(at "$TMP/fv.csv" 0.01 2)" 'BEGIN { s = (a - 1) / 0.01; exit !(s > 4.8 && s < 5.0) }'
ok $? "Millard2012 f_V: 0 at -vmax, 1 isometric with slope 5, 1.4 at +vmax"

# ------------------------------------------ the Hill-built medial gastrocnemius
# docs/validation.md, "A muscle from Hill parameters": Rajagopal 2016's
# gasmed_r, and every claim of its sections from runs of this test's own.
HM="$ROOT/examples/hill-medial-gastrocnemius"
MG="--max-isometric-force 3115.5147541 --optimal-fibre-length 51 --tendon-slack-length 398.716332626 --pennation 9.49285355819"
# shellcheck disable=SC2086
"$MK" $MG -o "$TMP/mg" >"$TMP/mg.txt" 2>&1 && diff -r "$TMP/mg" "$HM" >/dev/null
ok $? "examples/hill-medial-gastrocnemius is what dmm-mkmuscle writes from Rajagopal 2016's gasmed_r"
F0C=$(awk 'BEGIN { printf "%.6f", 3115.5147541 * cos(9.49285355819 * 3.14159265358979 / 180) }')
"$DMM" run "$HM" -o "$TMP/mg.csv" 2>/dev/null && near "$(last "$TMP/mg.csv" muscle_force)" "$F0C" 0.001
ok $? "it delivers F0 cos(a0) = $F0C N within 0.1 % at its check: $(last "$TMP/mg.csv" muscle_force) N"
sed -n 's/.*tendon strain \([0-9.]*\), largest sheath strain \([0-9.]*\).*/\1 \2/p' "$TMP/mg.txt" |
    awk '{ exit !($1 > 0.048 && $1 < 0.049 && $2 > 0.04 && $2 < $1) }'
ok $? "its sheaths at their loaded ends strain nearly as the tendon (4.7 % and 4.9 %)"
grep -q "0\.384[0-9]* mm thick" "$TMP/mg.txt" && grep -q "k = 0.98" "$TMP/mg.txt"
ok $? "sheaths 0.384 mm thick, fibre area k = 0.987 of F0 / sigma_max"
# At the issue's length (the muscle at rest) it delivers less, and so
# would a Hill model with Millard2012's f_L and this tendon.
cp -r "$HM" "$TMP/slack" && printf '0 0\n' >"$TMP/slack/MOTION.DAT" &&
    "$DMM" run "$TMP/slack" -o "$TMP/slack.csv" 2>/dev/null
awk -v f="$(last "$TMP/slack.csv" muscle_force)" -v l="$(last "$TMP/slack.csv" fibre_length_norm)" -v n="$F0C" \
    'BEGIN { exit !(f / n > 0.5 && f / n < 0.65 && l < 0.8) }'
ok $? "at tendon slack length + l_opt cos(a0) it delivers 0.57 F0 cos(a0), its fibres short of 0.8 l_opt"
awk -F, -v L="$(awk -v a0=9.49285355819 'BEGIN { printf "%.6f", 398.716332626 + 51 * cos(a0 * 3.14159265358979 / 180) }')" \
    'NR > 1 { x[++n] = $1; y[n] = $2 }
    function fl(l,  k) { for (k = 2; k <= n; k++) if (x[k] >= l) return y[k - 1] + (y[k] - y[k - 1]) * (l - x[k - 1]) / (x[k] - x[k - 1]) }
    function toe(e) { if (e <= 0) return 0; if (e <= et) return et * (exp(3 * e / et) - 1) / (3 * exp(3)); return et * c + e - et }
    function g(l,  s, ca) { s = sin(a0) / l; ca = sqrt(1 - s * s); return ea * toe((L - l * 51 * ca) / 398.716332626 - 1) - f0 * fl(l) * ca }
    END { f0 = 3115.5147541; a0 = 9.49285355819 * 3.14159265358979 / 180; c = (exp(3) - 1) / (3 * exp(3))
          et = 0.049 / (1 + 2 * c); ea = f0 / (et * c + 0.049 - et); a = 0.5; b = 1.5
          for (i = 0; i < 100; i++) { m = (a + b) / 2; if (g(m) > 0) a = m; else b = m }
          s = sin(a0) / m; r = fl(m) * sqrt(1 - s * s) / cos(a0); exit !(r > 0.68 && r < 0.78 && m < 0.75) }' "$TMP/fl.csv"
ok $? "and a Hill model (Millard2012 f_L, this tendon) about 0.73 F0 cos(a0) there, its fibre at 0.69 l_opt"

# Isometric force-length: the static sweeps of docs/validation.md, coarser.
cp -r "$HM" "$TMP/fl" && printf '0 0\n0.5 -16\n2.5 36\n' >"$TMP/fl/MOTION.DAT" &&
    "$DMM" run "$TMP/fl" -o "$TMP/fla.csv" --set activation_dynamics=off --set duration=2.5 \
        --set dt=0.02 2>/dev/null &&
    printf '0 0\n2 40\n' >"$TMP/fl/MOTION.DAT" &&
    "$DMM" run "$TMP/fl" -o "$TMP/flp.csv" --set activation_dynamics=off --set activation=0.0001 \
        --set ramp_time=0 --set duration=2 --set dt=0.02 2>/dev/null
ok $? "the active and the nearly relaxed static sweeps run"
# "l active/(F0 cos a0) alpha1" at round mean fibre lengths
awk -F, -v n="$F0C" 'FNR == 1 { f++; for (i = 1; i <= NF; i++) h[$i] = i; next }
    f == 1 { pl[++np] = $h["fibre_length_norm"]; pf[np] = $h["muscle_force"]; next }
    function passive(l,  k) { if (l <= pl[1]) return 0
        for (k = 2; k <= np; k++) if (pl[k] >= l) return pf[k - 1] + (pf[k] - pf[k - 1]) * (l - pl[k - 1]) / (pl[k] - pl[k - 1])
        return pf[np] }
    $1 + 0 >= 0.5 { l = $h["fibre_length_norm"]; a = ($h["muscle_force"] - passive(l)) / n; al = $h["alpha1"]
        for (k = 7; k <= 13; k++) { x = k / 10; if (nr && (ql - x) * (l - x) <= 0 && !done[k]) {
            w = (x - ql) / (l - ql); printf "%.1f %.4f %.3f\n", x, qa + w * (a - qa), qal + w * (al - qal); done[k] = 1 } }
        ql = l; qa = a; qal = al; nr++ }' "$TMP/flp.csv" "$TMP/fla.csv" >"$TMP/fl.txt"
awk 'FNR == NR { if ($1 ~ /^0\.[0-9]0$|^1\.[0-9]0$/) { m[$1 + 0] = $2; d[$1 + 0] = $3 }; next }
    { x = $1 + 0; if (($2 - d[x]) > 0.012 || (d[x] - $2) > 0.012) bad++; k++ } END { exit !(k == 7 && !bad) }' \
    FS=, "$TMP/fl.csv" FS=' ' "$TMP/fl.txt"
ok $? "isometric: the muscle's active force follows its fibres' parabola within 0.012 from 0.7 to 1.3 l_opt"
awk 'FNR == NR { m[$1 + 0] = $2; next } { x = $1 + 0; s = sin(9.49285355819 * 3.14159265358979 / 180) / x
        mt[x] = m[x] * sqrt(1 - s * s) / cos(9.49285355819 * 3.14159265358979 / 180); dm[x] = $2 - mt[x] }
    END { exit !(dm[0.7] < -0.3 && dm[1.3] < -0.2 && dm[0.9] > -0.03 && dm[1.1] > -0.03 && dm[1] > -0.01) }' \
    FS=, "$TMP/fl.csv" FS=' ' "$TMP/fl.txt"
ok $? "against Millard2012's f_L cos(a)/cos(a0): within 0.03 from 0.9 to 1.1 l_opt, 0.3 and 0.2 below at 0.7 and 1.3"
awk '{ a[$1 + 0] = $3 } END { s = sin(9.49285355819 * 3.14159265358979 / 180)
        m07 = atan2(s / 0.7, sqrt(1 - s * s / 0.49)) * 45 / atan2(1, 1)
        exit !(a[0.7] > 9.49 && a[0.7] < m07 - 1 && a[1.3] > 7.5 && a[1] < 9.49) }' "$TMP/fl.txt"
ok $? "the DMM pennation changes less than at constant thickness (0.7 l_opt: below 13.6 deg), 9.2 deg at l_opt under load"

# Force-velocity: one shortening and one lengthening ramp through l_opt.
fv() { # V START END: "fibre velocity, F / F_iso" where the mean fibre length crosses 1
    t=$(awk -v v="$1" -v s="$2" -v e="$3" 'BEGIN { printf "%.4f", 0.5 + (e - s) / (v * 10 * 51 * cos(9.49285355819 * 3.14159265358979 / 180)) }')
    printf '0 0\n0.2 %s\n0.5 %s\n%s %s\n' "$2" "$2" "$t" "$3" >"$TMP/fl/MOTION.DAT"
    "$DMM" run "$TMP/fl" -o "$TMP/fv$1.csv" --set activation_dynamics=off --set integrator=velocity \
        --set ramp_time=0.2 --set duration="$t" --set dt=0.0005 2>/dev/null || return 1
    awk -F, -v fiso="$FISO" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
        $1 + 0 > 0.5 { l = $h["fibre_length_norm"]; f = $h["muscle_force"]; r = $h["fibre_velocity_norm"]
            if (n && (pl - 1) * (l - 1) <= 0 && !d) { w = (1 - pl) / (l - pl)
                printf "%.5f %.5f\n", pr + w * (r - pr), (pf + w * (f - pf)) / fiso; d = 1 }
            pl = l; pf = f; pr = r; n++ }' "$TMP/fv$1.csv"
}
FISO=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    $1 + 0 >= 0.5 { l = $h["fibre_length_norm"]; f = $h["muscle_force"]
        if (n && (pl - 1) * (l - 1) <= 0 && !d) { printf "%.4f", pf + (1 - pl) / (l - pl) * (f - pf); d = 1 }
        pl = l; pf = f; n++ }' "$TMP/fla.csv")
dmmfv() { awk -v r="$1" 'BEGIN { if (r <= 0) print (1 + r) / (1 - 4 * r); else print 2 - (1 - r) / (1 + 4 * r) }'; }
millfv() { awk -F, -v r="$1" 'NR > 1 { if (n && (px - r) * ($1 - r) <= 0 && !d) { print pm + (r - px) / ($1 - px) * ($2 - pm); d = 1 }
        px = $1; pm = $2; n++ }' "$TMP/fv.csv"; }
set -- $(fv -0.4 30.8 -3)
r=$1 f=$2
awk -v f="$f" -v d="$(dmmfv "$r")" -v m="$(millfv "$r")" -v r="$r" \
    'BEGIN { exit !(r < -0.3 && r > -0.4 && f - d < 0.005 && d - f < 0.005 && f - m < 0.02 && m - f < 0.02) }'
ok $? "shortening at the fibres' $r vmax: F/F_iso $f, DMM's law within 0.005, Millard2012's f_V within 0.02"
set -- $(fv 0.4 -3 30.8)
r=$1 f=$2
awk -v f="$f" -v d="$(dmmfv "$r")" -v m="$(millfv "$r")" -v r="$r" \
    'BEGIN { exit !(r > 0.3 && f - d < 0.005 && d - f < 0.005 && f - m > 0.35) }'
ok $? "lengthening at $r vmax: F/F_iso $f, DMM's law within 0.005, above Millard2012's f_V by more than 0.35"

# ------------------------------------------------------------ sensitivity
# The Hill-built muscle: sheaths 0.1 and 3 mm thick, and the panel count.
for t in 0.1 3; do
    cp -r "$HM" "$TMP/t$t" && awk -v t=$t 'BEGIN { OFS = "\t" } /^#/ { print; next } $4 == 2 { $3 = t } { print }' \
        "$HM/CONNECT.DAT" >"$TMP/t$t/CONNECT.DAT" && "$DMM" run "$TMP/t$t" -o "$TMP/t$t.csv" 2>/dev/null
done
awk -v a="$(last "$TMP/t0.1.csv" muscle_force)" -v b="$(last "$TMP/t3.csv" muscle_force)" -v n="$F0C" \
    -v la="$(last "$TMP/t0.1.csv" fibre_length_norm)" -v lb="$(last "$TMP/t3.csv" fibre_length_norm)" \
    'BEGIN { exit !(a / n > 0.85 && a / n < 0.93 && la < 0.9 && b / n > 0.93 && b / n < 0.98 && lb > 1.1) }'
ok $? "sheaths 0.1 mm: 0.89 F0 cos(a0), fibres short; 3 mm: 0.955, fibres long (the aponeurosis matters, +-11 %)"
for p in 2 32; do
    # shellcheck disable=SC2086
    "$MK" $MG --panels $p -o "$TMP/p$p" | sed -n 's/.* k = \([0-9.]*\) .*/\1/p' >"$TMP/k$p"
done
awk -v a="$(cat "$TMP/k2")" -v b="$(cat "$TMP/k32")" 'BEGIN { exit !(a / b - 1 < 0.003 && 1 - a / b < 0.003) }'
ok $? "the panel count hardly matters: k $(cat "$TMP/k2") with 2 panels, $(cat "$TMP/k32") with 32"

# ------------------------------------- chapter 8's page, corrected (issue 15)
AB="$ROOT/examples/appendix-b"
awk '/^[ \t]*#/ || NF == 0 { next } { x[$1] = $2; y[$1] = $3 }
     END { fx = x[2] - x[1]; fy = y[2] - y[1]; sx = x[3] - x[1]; sy = y[3] - y[1]
           lf = sqrt(fx * fx + fy * fy); a = -atan2(fx * sy - fy * sx, fx * sx + fy * sy) * 45 / atan2(1, 1)
           exit !(lf > 11.17 && lf < 11.19 && a > 26.5 && a < 26.6) }' "$AB/N2.DAT"
ok $? "appendix B's panel, which the 8.4 runs use: fibre 11.18 mm at 26.57 deg (table 8.2: 12.9 mm, 26 deg)"
for np in 4 8; do
    "$DMM" run "$ROOT/examples/thesis-8.2-${np}panels" --set integrator=static -o "$TMP/82-$np.csv" 2>/dev/null
done
nb=$(grep -cv '^[ 	]*#' "$ROOT/examples/thesis-8.2-4panels/CONNECT.DAT")
nb8=$(grep -cv '^[ 	]*#' "$ROOT/examples/thesis-8.2-8panels/CONNECT.DAT")
awk -v f4="$(last "$TMP/82-4.csv" length1)" -v f8="$(last "$TMP/82-8.csv" length1)" \
    -v t4="$(last "$TMP/82-4.csv" "length$nb")" -v t8="$(last "$TMP/82-8.csv" "length$nb8")" \
    'BEGIN { exit !(f4 < f8 && t4 > t8) }'
ok $? "8.2: the 4-panel fibre bundle 1 ends shorter than the 8-panel one (table 8.1: longer), its tendon longer (as 8.1)"
# 8.4 on the thesis program's schedule: every ramp 40 steps.
"$DMM" run "$AB" -o "$TMP/full.csv" --set integrator=static --set ramp_time=0 --set dt=0.01 \
    --set duration=0.01 2>/dev/null
U=$(last "$TMP/full.csv" u3x)
for sp in slow:8.5 fast:50; do
    r=$(awk -v u="$U" -v v="${sp#*:}" 'BEGIN { printf "%.6g", u / v }')
    dt=$(awk -v r="$r" 'BEGIN { printf "%.6g", r / 40 }')
    for c in "static:integrator=static" "inertia:velocity_dependence=off" "both:integrator=wilson" \
        "velocity:integrator=velocity"; do
        "$DMM" run "$AB" -o "$TMP/84-${sp%%:*}-${c%%:*}.csv" --set dt="$dt" --set ramp_time="$r" \
            --set duration=1 --set "${c#*:}" 2>/dev/null
    done
done
over() { # RUN: the largest u3x of RUN above the static deflection, over it
    awk -F, -v u="$U" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "u3x") c = i; next }
        { if ($c - u > o) o = $c - u } END { printf "%.6f", o / u }' "$1"
}
awk -v s="$(over "$TMP/84-slow-inertia.csv")" -v f="$(over "$TMP/84-fast-inertia.csv")" \
    'BEGIN { exit !(s > 0.005 && s < 0.02 && f > 0.005 && f < 0.02) }'
ok $? "8.4 on the thesis program's schedule (dt = ramp/40): inertia alone overshoots by $(over "$TMP/84-slow-inertia.csv") (slow), $(over "$TMP/84-fast-inertia.csv") (fast)"
awk -v s="$(over "$TMP/84-slow-both.csv")" -v f="$(over "$TMP/84-fast-both.csv")" 'BEGIN { exit !(s < 1e-5 && f < 1e-5) }'
ok $? "with velocity dependence, on that schedule too, no overshoot above 1e-5 of the static deflection"
for sp in slow fast; do
    paste -d, "$TMP/84-$sp-both.csv" "$TMP/84-$sp-velocity.csv" | awk -F, -v u="$U" '
        NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
        { d = $c - $(n + c); if (d < 0) d = -d; if (d > m) m = d } END { printf "%.5f\n", m / u }'
done >"$TMP/diff"
awk 'NR == 1 { s = $1 } NR == 2 { f = $1 } END { exit !(s < 0.015 && f < 0.01 && s > 0.001) }' "$TMP/diff"
ok $? "figs. 8.7, 8.8: with and without inertia differ by at most $(paste -sd/ "$TMP/diff") of the static deflection there"
# 8.3: the force is limited by the sheaths' compliance.
M83="$ROOT/examples/thesis-8.3-gastrocnemius"
cp -r "$M83" "$TMP/a2" && awk 'BEGIN { OFS = "\t" } /^#/ { print; next } $4 == 1 { $3 = $3 * sqrt(2); $5 = $3 } { print }' \
    "$M83/CONNECT.DAT" >"$TMP/a2/CONNECT.DAT"
"$DMM" run "$M83" -o "$TMP/83.csv" 2>/dev/null
"$DMM" run "$TMP/a2" -o "$TMP/83a2.csv" 2>/dev/null
"$DMM" run "$M83" -o "$TMP/83e.csv" --set e_sheath=120000 2>/dev/null
"$DMM" run "$TMP/a2" -o "$TMP/83a2e.csv" --set e_sheath=120000 2>/dev/null
awk -v b="$(last "$TMP/83.csv" muscle_force)" -v a="$(last "$TMP/83a2.csv" muscle_force)" \
    -v e="$(last "$TMP/83e.csv" muscle_force)" -v ae="$(last "$TMP/83a2e.csv" muscle_force)" \
    'BEGIN { exit !(b > 51.5 && b < 53.5 && a > 66 && a < 68.5 && e > 86 && e < 88 && ae / e > 1.7) }'
ok $? "8.3: $(last "$TMP/83.csv" muscle_force) N; fibre area doubled $(last "$TMP/83a2.csv" muscle_force) N, stiff sheaths $(last "$TMP/83e.csv" muscle_force) N, both $(last "$TMP/83a2e.csv" muscle_force) N"
# The figures: no curve under a legend; the list of commands has the copy steps.
bad=""
for f in "$ROOT"/docs/figures/fig8_[4-8]*.svg "$ROOT"/docs/figures/hill_force_*.svg; do
    awk '/class="legend-box"/ { match($0, /x="[0-9.]+"/); x = substr($0, RSTART + 3, RLENGTH - 4) + 0
            match($0, /y="[0-9.]+"/); y = substr($0, RSTART + 3, RLENGTH - 4) + 0
            match($0, /width="[0-9.]+"/); w = substr($0, RSTART + 7, RLENGTH - 8) + 0
            match($0, /height="[0-9.]+"/); h = substr($0, RSTART + 8, RLENGTH - 9) + 0 }
        /<polyline class="series"/ { match($0, /points="[^"]*"/); p[++np] = substr($0, RSTART + 8, RLENGTH - 9) }
        END { for (k = 1; k <= np; k++) { n = split(p[k], pts, " ")
                for (i = 1; i <= n; i++) { split(pts[i], c, ",")
                    if (c[1] >= x && c[1] <= x + w && c[2] >= y && c[2] <= y + h) inside++ } }
              exit inside > 0 }' "$f" || bad="$bad $(basename "$f")"
done
[ -z "$bad" ]
ok $? "no point of a curve lies under the legend in figs. 8.4-8.8 and the Hill figures${bad:+:$bad}"
grep -q "cp examples/appendix-b/\*.DAT build/figures/appendix-b-probe/" "$ROOT/docs/validation.md" &&
    grep -q "printf '2 1 -0.1.n3 1 0.1.n' >build/figures/appendix-b-probe/FORCE.DAT" "$ROOT/docs/validation.md" &&
    grep -q "cp build/figures/84-slow-both-wilson-0.0002.csv build/figures/84-slow-both-0.0002.csv" "$ROOT/docs/validation.md"
ok $? "docs/validation.md's list of commands has the copy steps"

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
    refuse "--set max_isometric_force other than F0" "it is that value" $HILL \
        --set max_isometric_force=1000
    refuse "no tendon slack length" "tendon-slack-length must be given" \
        --max-isometric-force 1200 --optimal-fibre-length 60 --pennation 20
    refuse "pennation 0" "pennation must be given, between 0 and 90" \
        --max-isometric-force 1200 --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 0
    refuse "a negative F0" "max-isometric-force must be between 1e-6 and 1e9 N" --max-isometric-force -1 \
        --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 20
    refuse "a tendon strain of 0.6" "tendon-strain-at-f0 must be between" $HILL \
        --tendon-strain-at-f0 0.6
    refuse "--panels in hex (strtod took 0x10 for 16)" "a whole number" $HILL --panels 0x10
    refuse "F0 of 1e-40 (was refused as a mechanism)" \
        "max-isometric-force must be between 1e-6 and 1e9 N" --max-isometric-force 1e-40 \
        --optimal-fibre-length 60 --tendon-slack-length 250 --pennation 20
    refuse "a tendon too short for the fibres' slant" "too short for fibres" \
        --max-isometric-force 1200 --optimal-fibre-length 100 --tendon-slack-length 10 --pennation 30
    refuse "a tendon exactly twice the fibres' slant (60 degrees, as long as the fibres): no sheath" \
        "half of it, and leaves the aponeuroses" \
        --max-isometric-force 20 --optimal-fibre-length 100 --tendon-slack-length 100 --pennation 60
    refuse "sheaths longer than the tendon" "leaves no free tendon" $HILL --sheath-length 300
    refuse "--calibrate maybe" "use off or on" $HILL --calibrate maybe
    # the check's own message names the file as it would be called, not the
    # temporary copy that is gone when it is read
    refuse "a pinnation of 89.9 degrees, the check's message naming bad/PANEL.DAT" \
        "^dmm: $TMP/bad/PANEL.DAT:9: panel 8: the reference configuration cannot be" \
        --max-isometric-force 1000 --optimal-fibre-length 50 --tendon-slack-length 100 \
        --pennation 89.9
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
