#!/bin/sh
# Thesis chapter 8 from actual runs: dmm-mkmuscle writes the geometry it
# is asked for (expected values computed here, independently); the single
# panel of appendix B behaves as the physics says (velocity dependence
# lags without overshoot; inertia with velocity dependence is overdamped;
# inertia alone oscillates and Newmark keeps the amplitude); the 4- and
# 8-panel muscles of 8.2 agree; `dmm plot` writes well-formed SVG holding
# the series asked for.  Prints TAP.  usage: test_thesis.sh BUILD_DIR
set -u
B="$1"
DMM="$B/dmm"
MK="$B/dmm-mkmuscle"
AB="$(dirname "$0")/../../examples/appendix-b"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# Last value of a column of a CSV.
last() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
    { v = $c } END { print v }' "$1"; }

# Data lines of a model file (no comments).
data() { grep -v '^[ 	]*#' "$1"; }

# awk test: prints nothing and exits 0 when every check holds.
check() { awk "$@"; }

MG="--sheath-length 40 --pennation 30 --depth 7.1 --plateau 0.6 --end-depth 2.5 \
--tendon-length 23.25 --tendon-thickness 0.75 --tendon-width 3 --bc junction"

# ------------------------------------------------------------ dmm-mkmuscle
# shellcheck disable=SC2086
"$MK" --panels 4 --fibre-length 12.53 $MG -o "$TMP/m4" >/dev/null 2>"$TMP/err" &&
    "$MK" --panels 8 --fibre-length 12.53 $MG -o "$TMP/m8" >/dev/null 2>>"$TMP/err" &&
    "$DMM" check "$TMP/m4" >"$TMP/check4" 2>>"$TMP/err" && "$DMM" check "$TMP/m8" >"$TMP/check8" 2>>"$TMP/err"
ok $? "dmm-mkmuscle writes the 4- and 8-panel muscles of 8.2 and dmm check accepts them"
sed 's/^/# /' "$TMP/err"

# Geometry: 11 nodes; fibres 12.53 at 30 degrees to the sheaths; sheath
# segments 10 mm; the junction (node 10) on the x axis at |LS s + LF f|;
# tendon 23.25 mm along x; panel volumes LF (10 sin 30)^2 = 313.25.
data "$TMP/m4/NODES.DAT" | check -v lf=12.53 -v ls=40 '
    { x[$1] = $2; y[$1] = $3; m = $1 }
    function len(i, j) { return sqrt((x[j] - x[i]) ^ 2 + (y[j] - y[i]) ^ 2) }
    function bad(s) { print "# " s; e = 1 }
    END {
        if (m != 11) bad("nodes " m)
        for (i = 1; i <= 9; i += 2) {
            if (len(i, i + 1) - lf > 1e-5 || lf - len(i, i + 1) > 1e-5) bad("fibre at node " i)
            c = ((x[i + 1] - x[i]) * (x[i + 2] - x[i]) + (y[i + 1] - y[i]) * (y[i + 2] - y[i])) / (lf * 10)
            if (i < 9 && (c - cos(3.14159265358979 / 6) > 1e-6 || cos(3.14159265358979 / 6) - c > 1e-6)) bad("angle " i)
            if (i < 9 && (len(i, i + 2) - 10 > 1e-5 || 10 - len(i, i + 2) > 1e-5)) bad("sheath " i)
        }
        d = sqrt(ls ^ 2 + lf ^ 2 + 2 * ls * lf * cos(3.14159265358979 / 6))
        if (y[10] != 0 || x[10] - d > 1e-5 || d - x[10] > 1e-5) bad("junction " x[10] " " y[10])
        if (x[11] - x[10] != 23.25 || y[11] != 0) bad("tendon")
        exit e }'
ok $? "4 panels: fibre length, pennation, sheath segments, junction on the axis, tendon as asked"
grep -q '^panel volumes V0 (mm^3): 1:313.25 2:313.25 3:313.25 4:313.25$' "$TMP/check4" &&
    grep -q '^pennation angles (deg): 1:30.0000 2:30.0000 3:30.0000 4:30.0000$' "$TMP/check4"
ok $? "4 panels: dmm check reports V0 = LF (10 sin 30)^2 = 313.25 mm^3 and 30 degrees"

# Depths: the mean of the profile over each segment (plateau 7.1 from 8 to
# 32 mm, tapers to 2.5): 5.26, 7.1, 7.1, 5.26; fibre i: pi D^2/4 = the
# sheath area it serves (half of each adjacent segment); the tendon
# 0.75 x 3; supports: origin, junction in y, tendon end.
data "$TMP/m4/CONNECT.DAT" | check '
    function bad(s) { print "# " s; e = 1 }
    function near(a, b) { return a - b < 1e-4 && b - a < 1e-4 }
    BEGIN { h[1] = 5.26; h[2] = 7.1; h[3] = 7.1; h[4] = 5.26; pi = 3.14159265358979 }
    $4 == 2 { s++; if (!near($5, h[int((s + 1) / 2)]) || $3 != 0.1) bad("sheath " NR ": " $0) }
    $4 == 1 { k = ($1 + 1) / 2; a = 0; if (k > 1) a += 5 * h[k - 1]; if (k < 5) a += 5 * h[k]
              if (!near($3, sqrt(4 * a / pi))) bad("fibre " k ": " $3 " not " sqrt(4 * a / pi)) }
    $4 == 3 { t++; if ($1 != 10 || $2 != 11 || $3 != 0.75 || $5 != 3) bad("tendon " $0) }
    END { if (s != 8 || t != 1) bad("bars"); exit e }'
ok $? "4 panels: sheath depths are the profile's segment means; fibre areas are the sheath areas served; tendon 0.75 x 3"
[ "$(data "$TMP/m4/SUPPORT.DAT" | awk '{ printf "%s%s%s;", $1, $2, $3 }')" = "110;120;1020;1110;1120;" ]
ok $? "--bc junction: origin fixed, junction fixed in y only, tendon end fixed"

# The 4-panel depths are the averages of the 8-panel ones; the total
# fibre area is the same (the sheath area, 40 x mean depth = 247.2 mm^2).
{ data "$TMP/m4/CONNECT.DAT"; echo "--"; data "$TMP/m8/CONNECT.DAT"; } | check '
    $1 == "--" { part = 2; next }
    $4 == 2 && $1 % 2 == 1 { d[part + 0, ++n[part + 0]] = $5 }
    $4 == 1 { area[part + 0] += 3.14159265358979 * $3 * $3 / 4 }
    END { for (k = 1; k <= 4; k++) if ((d[0, k] - (d[2, 2 * k - 1] + d[2, 2 * k]) / 2) ^ 2 > 1e-10) { print "# segment " k; e = 1 }
          for (p = 0; p <= 2; p += 2) if ((area[p] - 247.2) ^ 2 > 1e-4) { print "# area " area[p]; e = 1 }
          exit e }'
ok $? "4 vs 8 panels: depths averaged pairwise, same total fibre area (247.2 mm^2)"

# --muscle-length: LF solves |LS s + LF f| = LM (8.3: 50, 40, 30 degrees).
# shellcheck disable=SC2086
"$MK" --panels 8 --muscle-length 50 $MG --set e_sheath=1200 -o "$TMP/mg" >/dev/null 2>"$TMP/err"
rc=$?
lf=$(data "$TMP/mg/NODES.DAT" | awk 'NR == 1 { x = $2; y = $3 } NR == 2 { printf "%.5f", sqrt(($2 - x) ^ 2 + ($3 - y) ^ 2) }')
want=$(awk 'BEGIN { c = cos(3.14159265358979 / 6); printf "%.5f", -40 * c + sqrt(1600 * c * c - 1600 + 2500) }')
jx=$(data "$TMP/mg/NODES.DAT" | awk '$1 == 18 { printf "%.5f %.5f", $2, $3 }')
[ $rc -eq 0 ] && [ "$lf" = "$want" ] && [ "$jx" = "50.00000 0.00000" ] &&
    grep -q '^e_sheath = 1200$' "$TMP/mg/PARAMS.DAT" && "$DMM" check "$TMP/mg" >/dev/null 2>&1
ok $? "--muscle-length 50: fibre length $lf mm (expected $want), junction at (50, 0), --set in PARAMS.DAT"

# Bad options: a clear message, exit 2, nothing written.
bad_case() { # WHAT ARGS...
    what=$1
    shift
    rm -rf "$TMP/bad"
    "$MK" "$@" -o "$TMP/bad" >/dev/null 2>"$TMP/err"
    rc=$?
    [ $rc -eq 2 ] && [ ! -e "$TMP/bad" ] && [ -s "$TMP/err" ] && ! ls -d "$TMP"/bad.tmp* >/dev/null 2>&1
    ok $? "dmm-mkmuscle refuses $what: $(head -1 "$TMP/err")"
}
bad_case "a pennation of 95 degrees" --sheath-length 20 --fibre-length 10 --pennation 95 --depth 5
bad_case "--bc junction without a tendon" --sheath-length 20 --fibre-length 10 --pennation 30 --depth 5 --bc junction
bad_case "--plateau without --end-depth" --sheath-length 20 --fibre-length 10 --pennation 30 --depth 5 --plateau 0.6
bad_case "an unknown PARAMS key" --sheath-length 20 --fibre-length 10 --pennation 30 --depth 5 --set stiffness=3
bad_case "a PARAMS value the reader refuses" --sheath-length 20 --fibre-length 10 --pennation 30 --depth 5 --set integrator=euler
bad_case "a number with trailing text" --sheath-length 20mm --fibre-length 10 --pennation 30 --depth 5
mkdir -p "$TMP/keep" && echo x >"$TMP/keep/notes.txt"
"$MK" --sheath-length 20 --fibre-length 10 --pennation 30 --depth 5 -o "$TMP/keep" >/dev/null 2>"$TMP/err"
[ $? -eq 2 ] && [ -f "$TMP/keep/notes.txt" ] && [ ! -e "$TMP/keep/NODES.DAT" ]
ok $? "dmm-mkmuscle does not replace a directory that is not a model"

# --------------------------------------------- 8.4: the appendix-B panel
# Fast stimulation: the ramp of 0.028 s (1.405 mm at 50 mm/s).
R=0.0281
"$DMM" run "$AB" -o "$TMP/st.csv" --set integrator=static --set dt=0.002 --set ramp_time=$R
"$DMM" run "$AB" -o "$TMP/vel.csv" --set integrator=velocity --set dt=0.002 --set ramp_time=$R
paste -d, "$TMP/vel.csv" "$TMP/st.csv" | check -F, '
    NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
    { u = $c; s = $(n + c); if (u < prev - 1e-6) { print "# not monotonic at t = " $1; e = 1 }
      if (NR > 2 && u >= s) { print "# no lag at t = " $1; e = 1 }
      if (s - u > lag) lag = s - u; prev = u; last = s }
    END { if (lag < 0.1) { print "# lag only " lag; e = 1 }
          if (prev > last * (1 + 1e-6) || (last - prev) / last > 1e-4) { print "# end " prev " vs " last; e = 1 }
          exit e }'
ok $? "velocity dependence, no inertia: lags the static response, rises monotonically, ends within 1e-4 without overshoot"

# Inertia and velocity dependence (Wilson): the fibres' damping is a few
# hundred times critical, so there is no overshoot to speak of (the
# thesis's "small overshoot" is not reproduced: docs/validation.md), and
# it is within 1 % of static by 1 s.
"$DMM" run "$AB" -o "$TMP/st5.csv" --set integrator=static --set dt=0.0005 --set ramp_time=$R
"$DMM" run "$AB" -o "$TMP/both.csv" --set integrator=wilson --set dt=0.0005 --set ramp_time=$R
paste -d, "$TMP/both.csv" "$TMP/st5.csv" | check -F, '
    NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
    { u = $c; s = $(n + c); if (u > max) max = u; last = s; lu = u }
    END { if (max > last * (1 + 1e-5)) { print "# overshoot " (max - last) / last; e = 1 }
          if ((lu - last) / last > 0.01 || (last - lu) / last > 0.01) { print "# at 1 s " lu " vs " last; e = 1 }
          exit e }'
ok $? "inertia and velocity dependence: overdamped (overshoot < 1e-5 of static) and within 1 % of static at 1 s"

# Inertia, no velocity dependence, dt = 5e-5 s (about T/17): the node
# oscillates about the static path with the period 2 pi sqrt(m/k), and
# Newmark's average acceleration keeps the amplitude.
mkdir -p "$TMP/probe" && cp "$AB"/*.DAT "$TMP/probe/"
printf '2 1 -0.1\n3 1 0.1\n' >"$TMP/probe/FORCE.DAT"
"$DMM" run "$AB" -o "$TMP/f0.csv" --set integrator=static --set ramp_time=0 --set dt=0.01 --set duration=0.01
"$DMM" run "$TMP/probe" -o "$TMP/f1.csv" --set integrator=static --set ramp_time=0 --set dt=0.01 --set duration=0.01
mass=$("$DMM" check "$AB" | sed -n 's/.* 3:\([0-9.e+-]*\).*/\1/p' | head -1)
T=$(awk -v a="$(last "$TMP/f0.csv" u3x)" -v b="$(last "$TMP/f1.csv" u3x)" -v m="$mass" \
    'BEGIN { printf "%.6g", 2 * 3.14159265358979 * sqrt(m * (b - a) / 0.1) }')
for ig in newmark wilson; do
    "$DMM" run "$AB" -o "$TMP/in-$ig.csv" --set integrator=$ig --set velocity_dependence=off \
        --set dt=0.00005 --set ramp_time=$R --set duration=0.1
done
"$DMM" run "$AB" -o "$TMP/st-in.csv" --set integrator=static --set dt=0.00005 --set ramp_time=$R --set duration=0.1
amp() { paste -d, "$1" "$TMP/st-in.csv" | awk -F, -v r=$R -v T="$T" '
    NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
    $1 > r + 0.005 { d = $c - $(n + c); t = $1
        if (t < 0.065) { a1 = d > a1 ? d : a1; b1 = d < b1 ? d : b1 } else { a2 = d > a2 ? d : a2; b2 = d < b2 ? d : b2 }
        if (p != "" && d * p < 0) { z++; if (!t0) t0 = t; t1 = t }; p = d }
    END { printf "%.4g %.4g %.4g %.4g\n", (a1 - b1) / 2, (a2 - b2) / 2, 2 * (t1 - t0) / (z - 1), T }'; }
set -- $(amp "$TMP/in-newmark.csv")
awk -v a1="$1" -v a2="$2" -v p="$3" -v T="$4" 'BEGIN {
    e = !(a1 > 1e-3 && (a2 - a1) / a1 < 0.05 && (a1 - a2) / a1 < 0.05 && (p - T) / T < 0.05 && (T - p) / T < 0.05)
    if (e) print "# amplitudes " a1 " " a2 ", period " p " vs " T; exit e }'
ok $? "inertia, no velocity dependence (Newmark, dt = 5e-5 s): oscillates, amplitude $1 then $2 mm, period $3 s vs 2 pi sqrt(m/k) = $4 s"
set -- $(amp "$TMP/in-wilson.csv")
awk -v a1="$1" -v a2="$2" 'BEGIN { e = !(a2 < 0.5 * a1); if (e) print "# " a1 " " a2; exit e }'
ok $? "the same with Wilson theta = 1.4: its numerical damping shrinks the amplitude ($1 -> $2 mm)"

# ------------------------------------------------------ 8.2 consistency
for m in 4 8; do
    "$DMM" run "$TMP/m$m" -o "$TMP/c$m.csv" --set integrator=static 2>"$TMP/err" || sed 's/^/# /' "$TMP/err"
done
lens() { # MODEL CSV BAR -> final length
    { data "$1/NODES.DAT"; echo "--"; data "$1/CONNECT.DAT"; } | awk -v bar="$3" -v csv="$2" '
        $1 == "--" { p = 1; next }
        !p { x[$1] = $2; y[$1] = $3; next }
        ++b == bar { i = $1; j = $2 }
        END { FS = ","; getline h < csv; nh = split(h, H, ","); for (k = 1; k <= nh; k++) c[H[k]] = k
              while ((getline l < csv) > 0) r = l; split(r, v, ",")
              printf "%.5f", sqrt((x[j] + v[c["u" j "x"]] - x[i] - v[c["u" i "x"]]) ^ 2 + (y[j] + v[c["u" j "y"]] - y[i] - v[c["u" i "y"]]) ^ 2) }'; }
f4=$(lens "$TMP/m4" "$TMP/c4.csv" 1)
f8=$(lens "$TMP/m8" "$TMP/c8.csv" 1)
t4=$(lens "$TMP/m4" "$TMP/c4.csv" 14)
t8=$(lens "$TMP/m8" "$TMP/c8.csv" 26)
awk -v a="$f4" -v b="$f8" 'BEGIN { exit !(a < 12.0 && b < 12.0 && (a - b) ^ 2 < (0.02 * b) ^ 2) }'
ok $? "8.2: fibre bundle 1 shortens from 12.53 to $f4 (4 panels) and $f8 mm (8 panels), within 2 %"
awk -v a="$t4" -v b="$t8" 'BEGIN { exit !(a > 23.3 && b > 23.3 && (a - b) ^ 2 < (0.005 * b) ^ 2) }'
ok $? "8.2: the tendon stretches from 23.25 to $t4 and $t8 mm, within 0.5 %"

# ------------------------------------------------------------- dmm plot
"$DMM" run "$AB" -o "$TMP/a.csv" --set integrator=static 2>/dev/null
"$DMM" plot series "$TMP/a.csv=static & <run>" "$TMP/st.csv=fast" --node 3 -o "$TMP/s.svg" \
    --title "node 3" 2>"$TMP/err"
rc=$?
rows_a=$(($(wc -l <"$TMP/a.csv") - 1))
rows_s=$(($(wc -l <"$TMP/st.csv") - 1))
svg_check() { # FILE PYTHON-ASSERTIONS (r: the root; q(tag): elements)
    "$PY" - "$1" "$2" <<'EOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
assert root.tag == ns + "svg", root.tag
def q(tag, cls=None):
    return [e for e in root.iter(ns + tag) if cls is None or cls in e.get("class", "").split()]
exec(sys.argv[2])
EOF
}
[ $rc -eq 0 ] && svg_check "$TMP/s.svg" "
p = q('polyline', 'series')
assert [len(e.get('points').split()) for e in p] == [$rows_a, $rows_s], [len(e.get('points').split()) for e in p]
assert [e.get('data-label') for e in p] == ['static & <run>', 'fast']
assert [e.text for e in q('text', 'legend')] == ['static & <run>', 'fast']
assert q('text', 'title')[0].text == 'node 3'
assert 'displacement of node 3 in x (mm)' in [e.text for e in q('text', 'ylabel')]
assert len(q('text', 'tick')) >= 8
"
ok $? "dmm plot series: well-formed SVG, one polyline per run with one point per row ($rows_a, $rows_s), legend labels escaped"

"$DMM" plot series "$TMP/st.csv" --column muscle_force --max-points 10 -o "$TMP/d.svg" 2>"$TMP/err" &&
    svg_check "$TMP/d.svg" "
assert [len(e.get('points').split()) for e in q('polyline', 'series')] == [10]
assert q('text', 'legend')[0].text == 'st.csv'
"
ok $? "dmm plot series --column --max-points 10: 10 points (bucket minima and maxima), the file name as label"

"$DMM" plot config "$TMP/m4" "$TMP/c4.csv" -o "$TMP/c.svg" 2>"$TMP/err" && svg_check "$TMP/c.svg" "
assert len(q('polygon', 'panel')) == 8 and len(q('polygon', 'final')) == 4
for kind, count in (('fibre', 5), ('sheath', 8), ('tendon', 1)):
    assert len(q('line', kind)) == 2 * count, kind
assert len(q('path', 'pin')) == 2 + 1 and len(q('path', 'roller-x')) == 1
legend = [e.text for e in q('text', 'legend')]
assert 'fibre bundle' in legend and 'tendon sheath' in legend and 'support' in legend
"
ok $? "dmm plot config: panels initial and final, bars by type, supports, legend"

"$DMM" plot series "$TMP/a.csv" --column nope -o "$TMP/x.svg" 2>"$TMP/err"
rc=$?
[ $rc -eq 2 ] && [ ! -e "$TMP/x.svg" ] && grep -q "a.csv: no column 'nope'" "$TMP/err" &&
    ! ls "$TMP"/x.svg.tmp* >/dev/null 2>&1
ok $? "dmm plot: a missing column is an error naming the file; no figure left behind"
"$DMM" plot config "$TMP/m8" "$TMP/c4.csv" -o "$TMP/x.svg" 2>"$TMP/err"
[ $? -eq 2 ] && [ ! -e "$TMP/x.svg" ] && grep -q "c4.csv: no column 'u12x'" "$TMP/err"
ok $? "dmm plot config: a result of another model is refused"

finish
