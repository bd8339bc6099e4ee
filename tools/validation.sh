#!/bin/sh
# tools/validation.sh BUILD - thesis chapter 8 again (`make figures`):
# rebuilds the example models with dmm-mkmuscle, runs every experiment
# (and the standard experiments of a muscle in a limb, tools/experiments.sh),
# draws docs/figures/*.svg and rewrites the generated blocks of
# docs/validation.md (between "<!-- generated: NAME -->" and
# "<!-- end: NAME -->"; the prose around them is left alone).
# Runs from the top of the tree; results go to BUILD/figures.
set -eu
B=${1:-build}
DMM="$B/dmm"
MK="$B/dmm-mkmuscle"
W="$B/figures"
FIG=docs/figures
DOC=docs/validation.md
AB=examples/appendix-b
rm -rf "$W"
mkdir -p "$W/blocks" "$FIG"
: >"$W/commands.txt"

# Runs a command, and logs it for the doc's list of commands.
run() {
    for a in "$@"; do
        case $a in
        *[!A-Za-z0-9_./=:,+-]*) printf "'%s' " "$(printf '%s' "$a" | sed "s/'/'\\\\''/g")" ;;
        *) printf '%s ' "$a" ;;
        esac
    done | sed 's/ $//' >>"$W/commands.txt"
    echo >>"$W/commands.txt"
    "$@"
}

# Runs a shell command line given as one string, and logs it as it is:
# the copy and file-writing steps of the doc's list of commands.
shell() {
    printf '%s\n' "$1" >>"$W/commands.txt"
    sh -c "$1"
}

# The rows of column NAME of a CSV, or the last value ("last").
column() { # FILE NAME [last]
    awk -F, -v name="$2" -v last="${3:-}" '
        NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; if (!c) exit 1; next }
        { v = $c; if (last == "") print v }
        END { if (last != "") print v }' "$1"
}

# Length of bar BAR of MODEL at the reference and at the last row of CSV.
bar_lengths() { # MODEL CSV BAR
    awk -v bar="$3" '
        FNR == 1 { file++ }
        /^[ \t]*#/ || NF == 0 { next }
        file == 1 { x[$1] = $2; y[$1] = $3 }
        file == 2 { if (++nb == bar) { i = $1; j = $2 } }
        file == 3 && FNR == 1 { for (k = 1; k <= NF; k++) h[$k] = k; next }
        file == 3 { last = $0 }
        END {
            split(last, r, ",")
            dx = x[j] - x[i]; dy = y[j] - y[i]
            fx = dx + r[h["u" j "x"]] - r[h["u" i "x"]]
            fy = dy + r[h["u" j "y"]] - r[h["u" i "y"]]
            printf "%.4f %.4f\n", sqrt(dx * dx + dy * dy), sqrt(fx * fx + fy * fy)
        }' "$1/NODES.DAT" "$1/CONNECT.DAT" FS=, "$2"
}

# ------------------------------------------------------------ the models
MG="--sheath-length 40 --pennation 30 --depth 7.1 --plateau 0.6 --end-depth 2.5 \
--tendon-length 23.25 --tendon-thickness 0.75 --tendon-width 3 --bc junction"
# shellcheck disable=SC2086
for n in 4 8; do
    run "$MK" --panels $n --fibre-length 12.53 $MG -o examples/thesis-8.2-${n}panels >/dev/null
done
# shellcheck disable=SC2086
run "$MK" --panels 8 --muscle-length 50 $MG --set e_sheath=1200 \
    -o examples/thesis-8.3-gastrocnemius >/dev/null

# ------------------------------------------- 8.4: time scales of the panel
# Full-activation static deflection of node 3 in x.
run "$DMM" run $AB -o "$W/full.csv" --set integrator=static --set ramp_time=0 \
    --set dt=0.01 --set duration=0.01
U_FULL=$(column "$W/full.csv" u3x last)
RAMP_SLOW=$(awk -v u="$U_FULL" 'BEGIN { printf "%.6g", u / 8.5 }')
RAMP_FAST=$(awk -v u="$U_FULL" 'BEGIN { printf "%.6g", u / 50 }')
# Stiffness of the symmetric mode: +-0.1 N on nodes 3 and 2 in x, static.
shell "mkdir -p $W/appendix-b-probe && cp $AB/*.DAT $W/appendix-b-probe/"
shell "printf '2 1 -0.1\\n3 1 0.1\\n' >$W/appendix-b-probe/FORCE.DAT"
run "$DMM" run "$W/appendix-b-probe" -o "$W/probe.csv" --set integrator=static \
    --set ramp_time=0 --set dt=0.01 --set duration=0.01
U_PROBE=$(column "$W/probe.csv" u3x last)
MASS3=$("$DMM" check $AB | sed -n 's/.* 3:\([0-9.e+-]*\).*/\1/p' | head -1)
# T = 2 pi sqrt(m / k); dt_inertia: the largest 1-2-5 step <= T/16
eval "$(awk -v u0="$U_FULL" -v u1="$U_PROBE" -v m="$MASS3" 'BEGIN {
    k = 0.1 / (u1 - u0); T = 2 * 3.14159265358979 * sqrt(m / k)
    want = T / 16; p = 10 ^ int(log(want) / log(10) - (want < 1)); d = p
    if (2 * p <= want) d = 2 * p; if (5 * p <= want) d = 5 * p; if (10 * p <= want) d = 10 * p
    printf "K_SYM=%.6g; T_NAT=%.6g; DT_IN=%.6g; DT_DAMP=%.6g\n", k, T, d, 4 * d }')"

# Runs one case of 8.4: NAME SPEED DT integrator settings...
case84() {
    name=$1 speed=$2 dt=$3
    shift 3
    if [ "$speed" = slow ]; then ramp=$RAMP_SLOW; else ramp=$RAMP_FAST; fi
    run "$DMM" run $AB -o "$W/84-$speed-$name-$dt.csv" --set dt="$dt" --set ramp_time="$ramp" \
        --set duration=1 "$@" 2>"$W/84-$speed-$name-$dt.err"
}

# Compares run CSV with the static CSV of the same grid:
# u(1s), (u - us)/us at 1 s, overshoot above the full static deflection,
# largest lag, oscillation half-amplitude just after the ramp and in the
# last 0.1 s, and the time after which u stays within 1 % of static.
metrics() { # RUN STATIC RAMP
    paste -d, "$1" "$2" | awk -F, -v ramp="$3" -v uf="$U_FULL" '
        NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
        { t = $1; u = $c; s = $(n + c); d = u - s
          if (u - uf > over) over = u - uf
          if (s - u > lag) lag = s - u
          if (t >= ramp + 0.01 && t <= ramp + 0.11) { if (!e1 || d > ehi) ehi = d; if (!e1 || d < elo) elo = d; e1 = 1 }
          if (t >= 0.9) { if (!l1 || d > lhi) lhi = d; if (!l1 || d < llo) llo = d; l1 = 1 }
          if (d > 0.01 * uf || d < -0.01 * uf) settle = t
          last_u = u; last_s = s }
        END { printf "%.6f | %+.2e | %.2e | %.4f | %.2e | %.2e | %.3f\n", last_u, (last_u - last_s) / last_s,
              over / uf, lag, (ehi - elo) / 2, (lhi - llo) / 2, settle }'
}

# Period of the oscillation of RUN about STATIC after RAMP + 5 ms.
period() { # RUN STATIC RAMP
    paste -d, "$1" "$2" | awk -F, -v ramp="$3" '
        NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; next }
        $1 > ramp + 0.005 { d[++m] = $c - $(n + c); t[m] = $1; sum += d[m] }
        END { mean = sum / m
              for (k = 2; k <= m; k++) if ((d[k] - mean) * (d[k - 1] - mean) < 0) { z++; if (!t0) t0 = t[k]; t1 = t[k] }
              printf "%.4g", 2 * (t1 - t0) / (z - 1) }'
}

{
    echo "| speed | case | integrator | dt (s) | u3x at 1 s (mm) | vs static at 1 s | overshoot / static | largest lag (mm) | half-range of u − u_static, ramp+0.01..0.11 s (mm) | the same, last 0.1 s (mm) | last time more than 1 % from static (s) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
} >"$W/blocks/table-8.4.md"
: >"$W/failures.txt"
# The thesis program's ramp is always 40 steps (ramp_time = 40 dt, SPEC.md
# 6): its 8.4 ramps imply dt = ramp / 40.
DT40_SLOW=$(awk -v r="$RAMP_SLOW" 'BEGIN { printf "%.6g", r / 40 }')
DT40_FAST=$(awk -v r="$RAMP_FAST" 'BEGIN { printf "%.6g", r / 40 }')
for speed in slow fast; do
    if [ "$speed" = slow ]; then ramp=$RAMP_SLOW dt40=$DT40_SLOW; else ramp=$RAMP_FAST dt40=$DT40_FAST; fi
    case84 static $speed "$dt40" --set integrator=static
    case84 velocity $speed "$dt40" --set integrator=velocity
    case84 inertia-wilson $speed "$dt40" --set integrator=wilson --set velocity_dependence=off
    case84 both-wilson $speed "$dt40" --set integrator=wilson
    case84 static $speed "$DT_DAMP" --set integrator=static
    case84 static $speed "$DT_IN" --set integrator=static
    case84 static $speed 0.025 --set integrator=static
    case84 velocity $speed "$DT_DAMP" --set integrator=velocity
    case84 inertia $speed "$DT_IN" --set integrator=newmark --set velocity_dependence=off
    case84 inertia-wilson $speed "$DT_IN" --set integrator=wilson --set velocity_dependence=off
    case84 inertia-wilson $speed 0.025 --set integrator=wilson --set velocity_dependence=off
    case84 both-newmark $speed "$DT_DAMP" --set integrator=newmark
    case84 both-wilson $speed 0.025 --set integrator=wilson
    if case84 both-wilson $speed "$DT_DAMP" --set integrator=wilson; then
        shell "cp $W/84-$speed-both-wilson-$DT_DAMP.csv $W/84-$speed-both-$DT_DAMP.csv"
        both_int=wilson
    else
        printf '%s, wilson, dt = %s s: %s\n' "$speed" "$DT_DAMP" \
            "$(sed 's/^dmm run: [^:]*: //' "$W/84-$speed-both-wilson-$DT_DAMP.err")" >>"$W/failures.txt"
        shell "cp $W/84-$speed-both-newmark-$DT_DAMP.csv $W/84-$speed-both-$DT_DAMP.csv"
        both_int="newmark (wilson fails)"
    fi
    for row in "velocity|velocity|$DT_DAMP|velocity only (no inertia)" \
        "inertia|newmark, velocity_dependence=off|$DT_IN|inertia only" \
        "inertia-wilson|wilson, velocity_dependence=off|$DT_IN|inertia only" \
        "both|$both_int|$DT_DAMP|inertia and velocity" \
        "both-newmark|newmark|$DT_DAMP|inertia and velocity" \
        "velocity|velocity|$dt40|velocity only, the thesis program's schedule (ramp = 40 steps)" \
        "inertia-wilson|wilson, velocity_dependence=off|$dt40|inertia only, the thesis program's schedule" \
        "both-wilson|wilson|$dt40|inertia and velocity, the thesis program's schedule" \
        "inertia-wilson|wilson, velocity_dependence=off|0.025|inertia only, dt = 0.025 s (8.2's and 8.3's step)" \
        "both-wilson|wilson|0.025|inertia and velocity, dt = 0.025 s (8.2's and 8.3's step)"; do
        IFS='|' read -r name integ dt label <<EOF
$row
EOF
        m=$(metrics "$W/84-$speed-$name-$dt.csv" "$W/84-$speed-static-$dt.csv" "$ramp")
        echo "| $speed | $label | $integ | $dt | $m |"
    done >>"$W/blocks/table-8.4.md"
done
P_NM=$(period "$W/84-fast-inertia-$DT_IN.csv" "$W/84-fast-static-$DT_IN.csv" "$RAMP_FAST")
{
    printf '| quantity | value |\n|---|---|\n'
    printf '| static deflection of node 3 in x at full activation | %s mm |\n' "$U_FULL"
    printf '| ramp time, slow (8.5 mm/s) | %s s |\n| ramp time, fast (50 mm/s) | %s s |\n' "$RAMP_SLOW" "$RAMP_FAST"
    printf '| mass of node 3 (`dmm check`) | %s t |\n' "$MASS3"
    printf '| stiffness of the symmetric mode (0.1 N on nodes 2, 3 in x, static) | %s N/mm |\n' "$K_SYM"
    printf '| natural period 2 pi sqrt(m/k) | %s s |\n' "$T_NAT"
    printf '| period measured in the undamped Newmark run (fast) | %s s |\n' "$P_NM"
    printf '| dt with inertia only (largest 1-2-5 step <= T/16) | %s s |\n' "$DT_IN"
    printf '| dt of the damped runs (static, velocity, both) | %s s |\n' "$DT_DAMP"
} >"$W/blocks/scales-8.4.md"
if [ -s "$W/failures.txt" ]; then
    sed 's/^/- /' "$W/failures.txt" >"$W/blocks/failures-8.4.md"
else
    echo "- none: every case converged" >"$W/blocks/failures-8.4.md"
fi

# Table 8.2's geometry beside appendix B's data files, which the runs use.
awk 'FNR == 1 { f++ } /^[ \t]*#/ || NF == 0 { next }
    f == 1 { x[$1] = $2; y[$1] = $3 } f == 2 && $4 == 1 && !d { d = $3; h = $5 }
    f == 2 && $4 == 2 && !hs { hs = $5; ts = $3 }
    END { fx = x[2] - x[1]; fy = y[2] - y[1]; sx = x[3] - x[1]; sy = y[3] - y[1]
          lf = sqrt(fx * fx + fy * fy); ls = sqrt(sx * sx + sy * sy)
          a = atan2(fx * sy - fy * sx, fx * sx + fy * sy) * -45 / atan2(1, 1)
          print "| quantity | table 8.2 | appendix B (N2.DAT, CONNECT.DAT) |"
          print "|---|---|---|"
          printf "| length of tendon sheath | 20.0 mm | %.3f mm |\n", ls
          printf "| depth of tendon sheath | 14.2 mm | %.1f mm (thickness %.1f mm) |\n", hs, ts
          printf "| diameter of fibre bundle | 14.2 mm | %.1f mm |\n", d
          printf "| initial fibre length | 12.9 mm | %.3f mm |\n", lf
          printf "| initial angle of pinnation | 26 degrees | %.2f degrees |\n", a }' \
    $AB/N2.DAT $AB/CONNECT.DAT >"$W/blocks/geometry-8.4.md"

# ------------------------------------------------------------ 8.4 figures
{
    echo "| speed | dt (s) | largest (with − without inertia) | smallest | largest \|difference\| / static deflection |"
    echo "|---|---|---|---|---|"
} >"$W/blocks/difference-8.4.md"
f() { echo "$W/84-$1-$2-$3.csv=$4"; }
S=$DT_DAMP
run "$DMM" plot series "$(f slow velocity $S 'slow, velocity dependence')" \
    "$(f fast velocity $S 'fast, velocity dependence')" "$(f slow static $S 'slow, static')" \
    "$(f fast static $S 'fast, static')" --node 3 --ymax 2 -o $FIG/fig8_4.svg \
    --title "Fig. 8.4: slow and fast stimulation, no inertia, velocity dependence"
run "$DMM" plot series "$(f slow inertia "$DT_IN" 'slow, inertia (Newmark)')" \
    "$(f fast inertia "$DT_IN" 'fast, inertia (Newmark)')" "$(f slow static "$DT_IN" 'slow, static')" \
    "$(f fast static "$DT_IN" 'fast, static')" --node 3 --ymax 2 -o $FIG/fig8_5.svg \
    --title "Fig. 8.5: slow and fast stimulation, inertia, no velocity dependence"
Z0=$(awk -v r="$RAMP_FAST" 'BEGIN { printf "%.4f", r - 0.002 }')
Z1=$(awk -v r="$RAMP_FAST" 'BEGIN { printf "%.4f", r + 0.008 }')
# headroom for the legend above the curves in the window
ZTOP=$(awk -F, -v z0="$Z0" -v z1="$Z1" 'FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "u3x") c = i; next }
    $1 >= z0 && $1 <= z1 { u = $c; if (!n++) hi = lo = u; if (u > hi) hi = u; if (u < lo) lo = u }
    END { printf "%.4f", hi + 0.6 * (hi - lo) }' "$W/84-fast-inertia-$DT_IN.csv" \
    "$W/84-fast-inertia-wilson-$DT_IN.csv" "$W/84-fast-static-$DT_IN.csv")
run "$DMM" plot series "$(f fast inertia "$DT_IN" 'inertia, Newmark')" \
    "$(f fast inertia-wilson "$DT_IN" 'inertia, Wilson')" "$(f fast static "$DT_IN" 'static')" \
    --node 3 --xmin "$Z0" --xmax "$Z1" --ymax "$ZTOP" -o $FIG/fig8_5_zoom.svg \
    --title "Fig. 8.5, fast, at the end of the ramp: the undamped oscillation"
run "$DMM" plot series "$(f slow inertia-wilson "$DT40_SLOW" "slow, inertia, Wilson, dt $DT40_SLOW s")" \
    "$(f fast inertia-wilson "$DT40_FAST" "fast, inertia, Wilson, dt $DT40_FAST s")" \
    "$(f slow static "$DT40_SLOW" 'slow, static')" "$(f fast static "$DT40_FAST" 'fast, static')" \
    --node 3 --ymax 2 -o $FIG/fig8_5_thesis_dt.svg \
    --title "Fig. 8.5 on the thesis program's schedule: every ramp 40 steps (dt = ramp / 40)"
run "$DMM" plot series "$(f slow inertia-wilson 0.025 'slow, inertia, Wilson')" \
    "$(f fast inertia-wilson 0.025 'fast, inertia, Wilson')" "$(f slow static 0.025 'slow, static')" \
    "$(f fast static 0.025 'fast, static')" --node 3 --ymax 2.5 -o $FIG/fig8_5_dt0025.svg \
    --title "Fig. 8.5 with dt = 0.025 s, the step of 8.2 and 8.3 (about 30 natural periods)"
run "$DMM" plot series "$(f slow both $S 'slow, inertia and velocity')" \
    "$(f fast both $S 'fast, inertia and velocity')" "$(f slow static $S 'slow, static')" \
    "$(f fast static $S 'fast, static')" --node 3 --ymax 2 -o $FIG/fig8_6.svg \
    --title "Fig. 8.6: slow and fast stimulation, inertia and velocity dependence"
for speed in slow fast; do
    num=7
    [ $speed = fast ] && num=8
    run "$DMM" plot series "$(f $speed both $S 'with inertia')" "$(f $speed velocity $S 'without inertia')" \
        "$(f $speed static $S 'static')" --node 3 --ymax 2 -o $FIG/fig8_$num.svg \
        --title "Fig. 8.$num: $speed stimulation, velocity dependent, with and without inertia"
    # The two curves coincide: their difference, on the fine grid and on
    # the thesis program's schedule.
    if [ $speed = slow ]; then dt40=$DT40_SLOW; else dt40=$DT40_FAST; fi
    for g in "both:$S" "both-wilson:$dt40"; do
        paste -d, "$W/84-$speed-${g%%:*}-${g#*:}.csv" "$W/84-$speed-velocity-${g#*:}.csv" | awk -F, '
            NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) if ($i == "u3x") c = i; print "t,du3x"; next }
            { printf "%s,%.9g\n", $1, $c - $(n + c) }' >"$W/84-$speed-difference-${g#*:}.csv"
        awk -F, -v sp="$speed" -v dt="${g#*:}" -v uf="$U_FULL" '$1 != "t" {
                if ($2 > hi) { hi = $2; thi = $1 } if ($2 < lo) { lo = $2; tlo = $1 } }
            END { printf "| %s | %s | %+.4f mm at %.4f s | %+.4f mm at %.4f s | %.2f %% |\n", sp, dt, hi, thi, lo, tlo,
                  100 * (hi > -lo ? hi : -lo) / uf }' "$W/84-$speed-difference-${g#*:}.csv" >>"$W/blocks/difference-8.4.md"
    done
    # headroom above the curves for the legend
    ytop=$(cat "$W/84-$speed-difference-$S.csv" "$W/84-$speed-difference-$dt40.csv" | awk -F, '
        $1 != "t" { if ($2 > hi) hi = $2; if ($2 < lo) lo = $2 } END { printf "%.3g", hi + 0.5 * (hi - lo) }')
    run "$DMM" plot series "$W/84-$speed-difference-$S.csv=dt $S s (Wilson)" \
        "$W/84-$speed-difference-$dt40.csv=dt $dt40 s (Wilson; the thesis program's schedule)" \
        --column du3x --ymax "$ytop" --ylabel "u3x with inertia - u3x without (mm)" -o $FIG/fig8_${num}_difference.svg \
        --title "Fig. 8.$num, the difference of its two curves: $speed stimulation"
done

# -------------------------------------------------------- 8.2 consistency
{
    echo "| model | moduli (sheath/tendon, N/mm²) | fibre bundle 1 initial (mm) | final (mm) | tendon initial (mm) | final (mm) | muscle_force (N) |"
    echo "|---|---|---|---|---|---|---|"
} >"$W/blocks/table-8.2.md"
for mod in "600 1200" "1200 600"; do
    set -- $mod
    for n in 4 8; do
        m=examples/thesis-8.2-${n}panels
        out="$W/82-$n-$1-$2.csv"
        run "$DMM" run $m -o "$out" --set e_sheath=$1 --set e_tendon=$2
        nb=$(grep -cv '^[ 	]*#' $m/CONNECT.DAT)
        fl=$(bar_lengths $m "$out" 1)
        tl=$(bar_lengths $m "$out" "$nb")
        echo "$n $1 $2 $fl $tl $(column "$out" muscle_force last)" >>"$W/82.txt"
    done
done
awk '{ printf "| %d panels | %s / %s | %s | %s | %s | %s | %.2f |\n", $1, $2, $3, $4, $5, $6, $7, $8
       if ($1 == 4) { f4 = $5; t4 = $7 } else {
       printf "| (4 − 8) / 8 | | | %+.2f %% | | %+.2f %% | |\n", 100 * (f4 - $5) / $5, 100 * (t4 - $7) / $7 } }' \
    "$W/82.txt" >>"$W/blocks/table-8.2.md"
awk 'BEGIN { printf "| thesis, table 8.1: 4 / 8 panels | 1200 / 600 as printed in 8.1 (SPEC §9) | 12.53 | 6.64 / 6.55 (%+.2f %%) | 23.25 | 23.91 / 23.84 (%+.2f %%) | |\n",
             100 * (6.64 - 6.55) / 6.55, 100 * (23.91 - 23.84) / 23.84 }' >>"$W/blocks/table-8.2.md"
for n in 4 8; do
    run "$DMM" plot config examples/thesis-8.2-${n}panels "$W/82-$n-600-1200.csv" \
        -o $FIG/fig8_$((n / 4)).svg --title "Fig. 8.$((n / 4)): initial and final configuration, $n panels"
done

# ------------------------------------------- 8.3 cat medial gastrocnemius
m=examples/thesis-8.3-gastrocnemius
run "$DMM" run $m -o "$W/83.csv"
nb=$(grep -cv '^[ 	]*#' $m/CONNECT.DAT)
set -- $(bar_lengths $m "$W/83.csv" "$nb")
F83=$(column "$W/83.csv" muscle_force last)
set -- $(bar_lengths $m "$W/83.csv" 1) "$1" "$2"
awk -v f0="$1" -v f1="$2" -v l0="$3" -v l1="$4" -v F="$F83" 'BEGIN {
    E = 1200; A = 0.75 * 3; eps = (l1 - l0) / l0; c = cos(30 * 3.14159265358979 / 180)
    print "| quantity | DMM | thesis | experiment |"
    print "|---|---|---|---|"
    printf "| fibre bundle 1, initial -> final (mm) | %.3f -> %.3f | | |\n", f0, f1
    printf "| tendon, initial -> final (mm) | %.3f -> %.3f | | |\n", l0, l1
    printf "| tendon strain | %.4f | | |\n", eps
    printf "| E A (dl/l) cos(alpha0), the thesis formula (N) | %.1f | 106 | 93 |\n", E * A * eps * c
    printf "| E A (dl/l), the tendon force (N) | %.1f | | |\n", E * A * eps
    printf "| muscle_force at the tendon end (N) | %.1f | | |\n", F }' >"$W/blocks/table-8.3.md"
run "$DMM" plot config $m "$W/83.csv" -o $FIG/fig8_3.svg \
    --title "Fig. 8.3: cat medial gastrocnemius, initial and final configuration"

# ------------------------------------- the standard experiments (issue 18)
# shellcheck source=tools/experiments.sh
. tools/experiments.sh

# ------------------------------- a Hill-built human medial gastrocnemius
# Rajagopal et al. 2016's gasmed_r (opensim-models, Models/Rajagopal/
# Rajagopal2016.osim): F0 3115.51 N, l_opt 0.051 m, tendon slack length
# 0.398716 m, pennation 0.16568155 rad, OpenSim's defaults for the rest
# (vmax 10 l_opt/s, tendon strain 0.049 at F0, tau 0.01 / 0.04 s).
HM=examples/hill-medial-gastrocnemius
HILL="--max-isometric-force 3115.5147541 --optimal-fibre-length 51 \
--tendon-slack-length 398.716332626 --pennation 9.49285355819"
# shellcheck disable=SC2086
run "$MK" $HILL -o $HM >"$W/hill-build.txt"
sed "s#^$HM: #- #; s#^  #- #" "$W/hill-build.txt" >"$W/blocks/hill-model.md"
F0C=$(sed -n 's/.*cos(pennation) (\([0-9.]*\) N).*/\1/p' "$W/hill-build.txt")
run "$DMM" run $HM -o "$W/hill-check.csv"
run "$DMM" plot config $HM "$W/hill-check.csv" -o $FIG/hill_mg.svg \
    --title "Hill-built human medial gastrocnemius at the isometric check (full activation)"

# At the issue's length, tendon slack length + l_opt cos(a0) (the model at
# rest), and at the check's, beside a Hill model with Millard2012's f_L,
# OpenSim's constant-thickness pennation and this tendon (its force
# F0 f_L(l) cos(a) = E A toe(strain), solved for l by bisection).
shell "cp -r $HM $W/hill-slack && printf '0 0\\n' >$W/hill-slack/MOTION.DAT"
run "$DMM" run "$W/hill-slack" -o "$W/hill-slack.csv"
hill_model() { # MT_LENGTH: the force of the Hill model (N) and its fibre length / l_opt
    awk -F, -v L="$1" -v f0=3115.5147541 -v lo=51 -v lts=398.716332626 -v a0="$A0" \
        -v e0=0.049 'NR > 1 { x[++n] = $1; y[n] = $2 }
        function fl(l,  k) { for (k = 2; k <= n; k++) if (x[k] >= l) return y[k - 1] + (y[k] - y[k - 1]) * (l - x[k - 1]) / (x[k] - x[k - 1]) }
        function toe(e) { if (e <= 0) return 0; if (e <= et) return et * (exp(3 * e / et) - 1) / (3 * exp(3)); return et * c + e - et }
        function g(l,  s, ca) { s = sin(a0 * pi / 180) / l; ca = sqrt(1 - s * s)
            return ea * toe((L - l * lo * ca) / lts - 1) - f0 * fl(l) * ca }
        END { pi = 3.14159265358979; c = (exp(3) - 1) / (3 * exp(3)); et = e0 / (1 + 2 * c)
              ea = f0 / (et * c + e0 - et); a = 0.5; b = 1.5
              for (i = 0; i < 100; i++) { m = (a + b) / 2; if (g(m) > 0) a = m; else b = m }
              s = sin(a0 * pi / 180) / m; printf "%.1f %.4f\n", f0 * fl(m) * sqrt(1 - s * s), m }' "$W/ref-fl.csv"
}

# Isometric force-length: static equilibria along a slow sweep of the
# insertion (a static run has no velocity: every row is an isometric
# state), at full activation and nearly relaxed (activation 1e-4: the
# tension-only passive fibres carry nothing below their slack length, so
# a fully relaxed muscle is a mechanism there).
shell "cp -r $HM $W/hill-fl"
shell "printf '0 0\\n0.5 -16\\n2.5 36\\n' >$W/hill-fl/MOTION.DAT"
run "$DMM" run "$W/hill-fl" -o "$W/hill-fl-active.csv" --set activation_dynamics=off \
    --set duration=2.5 --set dt=0.01
shell "printf '0 0\\n2 40\\n' >$W/hill-fl/MOTION.DAT"
run "$DMM" run "$W/hill-fl" -o "$W/hill-fl-passive.csv" --set activation_dynamics=off \
    --set activation=0.0001 --set ramp_time=0 --set duration=2 --set dt=0.01
# The active force: total less the passive at the same mean fibre length.
# the fibres' normalised lengths: length<b> / l_opt for the fibre bars
awk '/^[ \t]*#/ || NF == 0 { next } { n++; if ($4 == 1) print n }' $HM/CONNECT.DAT >"$W/hill-fibres.txt"
fibre_lams() { # CSV TMIN: "lambda force alpha_mean lambda_min lambda_max"
    awk -F, -v tmin="$2" -v lopt=51 '
        FNR == NR { fb[$1] = 1; next }
        FNR == 1 { for (i = 1; i <= NF; i++) { h[$i] = i; if ($i ~ /^length[0-9]+$/ && fb[substr($i, 7)]) col[i] = 1
                   if ($i ~ /^alpha[0-9]+$/) al[i] = 1 }; nf = NF; next }
        $1 + 0 >= tmin { lo = 1e9; hi = 0; a = 0; na = 0
            for (i = 1; i <= nf; i++) { if (col[i]) { l = $i / lopt; if (l < lo) lo = l; if (l > hi) hi = l }
                                        if (al[i]) { a += $i; na++ } }
            printf "%.6f %.6f %.6f %.6f %.6f\n", $h["fibre_length_norm"], $h["muscle_force"], a / na, lo, hi }' \
        "$W/hill-fibres.txt" "$1"
}
fibre_lams "$W/hill-fl-active.csv" 0.5 >"$W/hill-fl-active.txt"
fibre_lams "$W/hill-fl-passive.csv" 0 | sort -n >"$W/hill-fl-passive.txt"
A0=9.49285355819
awk -v f0c="$F0C" 'FNR == NR { pl[++np] = $1; pf[np] = $2; next }
    function passive(l,  k) { if (l <= pl[1]) return 0
        for (k = 2; k <= np; k++) if (pl[k] >= l) return pf[k - 1] + (pf[k] - pf[k - 1]) * (l - pl[k - 1]) / (pl[k] - pl[k - 1])
        return pf[np] }
    { printf "%.6f %.6f %.6f %.6f %.6f %.6f\n", $1, ($2 - passive($1)) / f0c, $2 / f0c, $3, $4, $5 }' \
    "$W/hill-fl-passive.txt" "$W/hill-fl-active.txt" >"$W/hill-fl.txt"
{ echo "t,f"; awk '{ printf "%s,%s\n", $1, $2 }' "$W/hill-fl.txt"; } >"$W/hill-fl-dmm.csv"
{ echo "t,f"; awk '{ printf "%s,%s\n", $1, $3 }' "$W/hill-fl.txt"; } >"$W/hill-fl-dmm-total.csv"
run "$MK" --reference-curve force-length >"$W/ref-fl.csv"
run "$MK" --reference-curve force-velocity >"$W/ref-fv.csv"
L_SLACK=$(awk -v a0="$A0" 'BEGIN { printf "%.3f", 398.716332626 + 51 * cos(a0 * 3.14159265358979 / 180) }')
L_CHECK=$(sed -n 's/.*to muscle-tendon length \([0-9.]*\) mm.*/\1/p' "$W/hill-build.txt")
{
    echo "| muscle-tendon length | DMM, full activation | its fibres / l_opt | Hill model: Millard2012 f_L, this tendon | its fibre / l_opt |"
    echo "|---|---|---|---|---|"
    for row in "slack:$L_SLACK:tendon slack length + l_opt cos a0 = $L_SLACK mm (the muscle at rest)" \
        "check:$L_CHECK:the check's, slack length (1 + e*) + l_opt cos a0 = $L_CHECK mm"; do
        csv=$W/hill-slack.csv
        [ "${row%%:*}" = check ] && csv=$W/hill-check.csv
        rest=${row#*:}
        set -- $(hill_model "${rest%%:*}")
        awk -v lab="${rest#*:}" -v f="$(column "$csv" muscle_force last)" -v l="$(column "$csv" fibre_length_norm last)" \
            -v n="$F0C" -v hf="$1" -v hl="$2" 'BEGIN { printf "| %s | %.1f N = %.3f F0 cos a0 | %.3f | %.1f N = %.3f F0 cos a0 | %.3f |\n", lab, f, f / n, l, hf, hf / n, hl }'
    done
} >"$W/blocks/hill-lengths.md"
# Millard2012's muscle along its tendon: f_L cos(alpha) / cos(alpha0), the
# constant-thickness pennation of OpenSim (sin alpha = sin alpha0 / l).
awk -F, -v dir="$W" -v a0="$A0" 'NR == 1 { print "t,f" >dir "/ref-fl-millard.csv"
        print "t,f" >dir "/ref-fl-millard-tendon.csv"; print "t,f" >dir "/ref-fl-dmm-law.csv"; next }
    { s = sin(a0 * 3.14159265358979 / 180) / $1; c0 = cos(a0 * 3.14159265358979 / 180)
      print $1 "," $2 >dir "/ref-fl-millard.csv"
      if (s < 1) printf "%s,%.6f\n", $1, $2 * sqrt(1 - s * s) / c0 >dir "/ref-fl-millard-tendon.csv"
      print $1 "," $3 >dir "/ref-fl-dmm-law.csv" }' "$W/ref-fl.csv"
run "$DMM" plot series "$W/ref-fl-millard.csv=Millard2012 default f_L" \
    "$W/ref-fl-millard-tendon.csv=Millard2012 f_L cos(a)/cos(a0)" \
    "$W/ref-fl-dmm-law.csv=DMM fibre law (parabola)" "$W/hill-fl-dmm.csv=DMM muscle, active" \
    "$W/hill-fl-dmm-total.csv=DMM muscle, active + passive" --column f --ymax 1.6 \
    --xlabel "mean fibre length / optimal fibre length" --ylabel "force along the tendon / (F0 cos a0)" \
    -o $FIG/hill_force_length.svg \
    --title "Hill-built medial gastrocnemius: isometric force-length, static, driven lengths"
# The table at round fibre lengths (interpolated along the sweep).
{
    echo "| l / l_opt | Millard2012 f_L | f_L cos(a)/cos(a0) | DMM law f_L | DMM muscle, active | DMM muscle − f_L cos(a)/cos(a0) | pennation, Millard (deg) | pennation, DMM (deg) | DMM fibre lengths, min..max |"
    echo "|---|---|---|---|---|---|---|---|---|"
    for l in 0.70 0.80 0.90 1.00 1.10 1.20 1.30; do
        awk -v l="$l" -v a0="$A0" -F, 'FILENAME ~ /ref-fl.csv$/ { if ($1 == l) { mf = $2; df = $3 } next }
            { split($0, r, " "); if (np && (pl - l) * (r[1] - l) <= 0 && !done) {
                  w = (l - pl) / (r[1] - pl); act = pa + w * (r[2] - pa); al = pal + w * (r[4] - pal)
                  lo = plo + w * (r[5] - plo); hi = phi + w * (r[6] - phi); done = 1 }
              pl = r[1]; pa = r[2]; pal = r[4]; plo = r[5]; phi = r[6]; np++ }
            END { s = sin(a0 * 3.14159265358979 / 180) / l; mt = mf * sqrt(1 - s * s) / cos(a0 * 3.14159265358979 / 180)
                  printf "| %s | %.3f | %.3f | %.3f | %.3f | %+.3f | %.2f | %.2f | %.3f..%.3f |\n", l, mf, mt, df, act, act - mt,
                         atan2(s, sqrt(1 - s * s)) * 45 / atan2(1, 1), al, lo, hi }' \
            "$W/ref-fl.csv" FS=' ' "$W/hill-fl.txt"
    done
} >"$W/blocks/hill-fl.md"

# Force-velocity: isovelocity ramps of the insertion at full activation
# (velocity integrator: no inertia), through the length where the mean
# fibre length is l_opt; the force and the mean fibre velocity where the
# ramp crosses it, the force over the isometric one there.
# mean fibre length against the insertion's displacement, full activation
INS=$(awk '/^[ \t]*#/ || NF == 0 { next } { n = $1 } END { print n }' $HM/NODES.DAT)
awk -F, -v c="u${INS}x" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    $1 + 0 >= 0.5 { print $h["fibre_length_norm"], $h[c] }' "$W/hill-fl-active.csv" >"$W/hill-fl-lu.txt"
FISO=$(awk '{ if (np && (pl - 1) * ($1 - 1) <= 0 && !d) { printf "%.4f", pf + (1 - pl) / ($1 - pl) * ($2 - pf); d = 1 }
              pl = $1; pf = $2; np++ }' "$W/hill-fl-active.txt")
: >"$W/hill-fv.txt"
for v in -0.8 -0.6 -0.4 -0.2 -0.1 -0.05 0.05 0.1 0.2 0.4 0.6 0.8; do
    # from fibres at 1.3 l_opt (shortening) or 0.7 l_opt (lengthening) to
    # the other end, at v vmax l_opt cos(a0) (the fibres' speed if the
    # tendon held its length)
    eval "$(awk -v v="$v" -v a0="$A0" '{ if (np && (pl - 1.3) * ($1 - 1.3) <= 0) u13 = pu + (1.3 - pl) / ($1 - pl) * ($2 - pu)
            if (np && (pl - 0.7) * ($1 - 0.7) <= 0) u07 = pu + (0.7 - pl) / ($1 - pl) * ($2 - pu)
            pl = $1; pu = $2; np++ }
        END { V = v * 10 * 51 * cos(a0 * 3.14159265358979 / 180); s = v < 0 ? u13 : u07; e = v < 0 ? u07 : u13
              printf "FV_S=%.3f; FV_E=%.3f; FV_T=%.4f\n", s, e, 0.5 + (e - s) / V }' "$W/hill-fl-lu.txt")"
    shell "printf '0 0\\n0.2 $FV_S\\n0.5 $FV_S\\n$FV_T $FV_E\\n' >$W/hill-fl/MOTION.DAT"
    run "$DMM" run "$W/hill-fl" -o "$W/hill-fv-$v.csv" --set activation_dynamics=off \
        --set integrator=velocity --set ramp_time=0.2 --set duration="$FV_T" --set dt=0.0005
    awk -F, -v v="$v" -v fiso="$FISO" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
        $1 + 0 > 0.5 { l = $h["fibre_length_norm"]; f = $h["muscle_force"]; r = $h["fibre_velocity_norm"]
            if (n && (pl - 1) * (l - 1) <= 0 && !d) { w = (1 - pl) / (l - pl)
                printf "%s %.5f %.5f\n", v, pr + w * (r - pr), (pf + w * (f - pf)) / fiso; d = 1 }
            pl = l; pf = f; pr = r; n++ }' "$W/hill-fv-$v.csv" >>"$W/hill-fv.txt"
done
{ echo "t,f"; sort -g -k2 "$W/hill-fv.txt" | awk '{ printf "%s,%s\n", $2, $3 }'; } >"$W/hill-fv-dmm.csv"
awk -F, -v dir="$W" 'NR == 1 { print "t,f" >dir "/ref-fv-millard.csv"; print "t,f" >dir "/ref-fv-dmm-law.csv"; next }
    { print $1 "," $2 >dir "/ref-fv-millard.csv"; print $1 "," $3 >dir "/ref-fv-dmm-law.csv" }' "$W/ref-fv.csv"
run "$DMM" plot series "$W/ref-fv-millard.csv=Millard2012 default f_V" \
    "$W/ref-fv-dmm-law.csv=DMM fibre law (Hill, thesis)" "$W/hill-fv-dmm.csv=DMM muscle, isovelocity ramps" \
    --column f --ymax 2.5 --xlabel "mean fibre velocity / (vmax l_opt), lengthening positive" \
    --ylabel "force / isometric force at l_opt" -o $FIG/hill_force_velocity.svg \
    --title "Hill-built medial gastrocnemius: force-velocity at optimal fibre length"
{
    echo "| ramp speed / (vmax l_opt cos a0) | mean fibre velocity / (vmax l_opt) at l_opt | DMM muscle F / F_iso | DMM law f_V there | Millard2012 f_V there | DMM muscle − Millard |"
    echo "|---|---|---|---|---|---|"
    sort -g -k2 "$W/hill-fv.txt" | while read -r v r f; do
        printf '%s %s %s %s\n' "$v" "$r" "$f" "$("$MK" --reference-curve force-velocity | awk -F, -v r="$r" '
            NR > 1 { if (n && (px - r) * ($1 - r) <= 0 && !d) { w = (r - px) / ($1 - px)
                     printf "%.4f %.4f", pd + w * ($3 - pd), pm + w * ($2 - pm); d = 1 }
                     px = $1; pm = $2; pd = $3; n++ }')"
    done | awk '{ printf "| %+.2f | %+.4f | %.4f | %.4f | %.4f | %+.4f |\n", $1, $2, $3, $4, $5, $3 - $5 }'
} >"$W/blocks/hill-fv.md"

# ------------------------------------------------------------ sensitivity
# The delivered isometric force against the sheaths' thickness and
# modulus, the fibre area and the panel count.  The 8.3 muscle: its own
# run (Wilson, 1 s ramp; table 8.3) and the static equilibrium at the end.
# The Hill muscle: its own run (the isometric check), over F0 cos(a0).
last_force() { column "$1" muscle_force last; }
sens83() { # LABEL MODEL [--set ...]
    lab=$1 m=$2
    shift 2
    run "$DMM" run "$m" -o "$W/s83.csv" "$@"
    run "$DMM" run "$m" -o "$W/s83s.csv" --set integrator=static "$@"
    awk -v l="$lab" -v a="$(last_force "$W/s83.csv")" -v b="$(last_force "$W/s83s.csv")" -v n="$(siga "$m")" \
        'BEGIN { printf "| %s | %.1f N | %.1f N | %.2f |\n", l, a, b, b / n }' >>"$W/blocks/sensitivity-8.3.md"
}
M83=examples/thesis-8.3-gastrocnemius
siga() { # MODEL: sigma_max times the fibres' cross-sections (N)
    awk '/^[ \t]*#/ || NF == 0 { next } $4 == 1 { a += 3.14159265358979 * $3 * $3 / 4 } END { printf "%.4f", 0.4 * a }' "$1/CONNECT.DAT"
}
SIGA=$(siga $M83)
{
    echo "| variant | force, its own run (Wilson, 1 s ramp; table 8.3) | static equilibrium | static / its σ_max·ΣA |"
    echo "|---|---|---|---|"
} >"$W/blocks/sensitivity-8.3.md"
sens83 "as built: sheaths 0.1 mm, E 1200 N/mm², 8 panels (nominal σ·ΣA = $(printf '%.1f' "$SIGA") N)" $M83
for t in 0.3 1 3; do
    shell "cp -r $M83 $W/s83-t$t && awk -v t=$t 'BEGIN { OFS = \"\\t\" } /^#/ { print; next } \$4 == 2 { \$3 = t } { print }' $M83/CONNECT.DAT >$W/s83-t$t/CONNECT.DAT"
    sens83 "sheaths $t mm thick" "$W/s83-t$t"
done
for e in 600 2400 12000 120000; do
    sens83 "sheath modulus $e N/mm²" $M83 --set e_sheath=$e
done
shell "cp -r $M83 $W/s83-a2 && awk 'BEGIN { OFS = \"\\t\" } /^#/ { print; next } \$4 == 1 { \$3 = \$3 * sqrt(2); \$5 = \$3 } { print }' $M83/CONNECT.DAT >$W/s83-a2/CONNECT.DAT"
sens83 "fibre area doubled" "$W/s83-a2"
sens83 "fibre area doubled, sheath modulus 120000 N/mm²" "$W/s83-a2" --set e_sheath=120000
for n in 4 16; do
    # shellcheck disable=SC2086
    run "$MK" --panels $n --muscle-length 50 $MG --set e_sheath=1200 -o "$W/s83-p$n" >/dev/null
    sens83 "$n panels" "$W/s83-p$n"
done
sensh() { # LABEL MODEL [--set ...]
    lab=$1 m=$2
    shift 2
    run "$DMM" run "$m" -o "$W/sh.csv" "$@"
    awk -v l="$lab" -v b="$(last_force "$W/sh.csv")" -v n="$F0C" -v lam="$(column "$W/sh.csv" fibre_length_norm last)" \
        'BEGIN { printf "| %s | %.1f N | %.4f | %.3f |\n", l, b, b / n, lam }' >>"$W/blocks/sensitivity-hill.md"
}
{
    echo "| variant | force at the check's length (static) | / F0 cos a0 | mean fibre length / l_opt |"
    echo "|---|---|---|---|"
} >"$W/blocks/sensitivity-hill.md"
ST=$(awk '/^[ \t]*#/ || NF == 0 { next } $4 == 2 { print $3; exit }' $HM/CONNECT.DAT)
sensh "as built (calibrated): sheaths $ST mm thick, E 1200 N/mm², 8 panels" $HM
for t in 0.1 0.2 0.8 1.5 3; do
    shell "cp -r $HM $W/sh-t$t && awk -v t=$t 'BEGIN { OFS = \"\\t\" } /^#/ { print; next } \$4 == 2 { \$3 = t } { print }' $HM/CONNECT.DAT >$W/sh-t$t/CONNECT.DAT"
    sensh "sheaths $t mm thick" "$W/sh-t$t"
done
for e in 300 600 2400 12000; do
    sensh "sheath modulus $e N/mm²" $HM --set e_sheath=$e
done
for n in 2 4 8 16 32; do
    # shellcheck disable=SC2086
    run "$MK" $HILL --panels $n --calibrate off -o "$W/sh-p$n" >"$W/sh-p$n.txt"
    # shellcheck disable=SC2086
    run "$MK" $HILL --panels $n -o "$W/sh-pc$n" >"$W/sh-pc$n.txt"
    sensh "$n panels, fibre area F0/σ_max (k = 1; calibrated: k = $(sed -n 's/.* k = \([0-9.]*\) .*/\1/p' "$W/sh-pc$n.txt"))" "$W/sh-p$n"
done

# ------------------------------------------------------- the doc's blocks
sed 's#^#    #' "$W/commands.txt" >"$W/blocks/commands.md"
awk -v dir="$W/blocks" '
    /^<!-- generated: [a-z0-9.-]* -->$/ { print; name = $3; f = dir "/" name ".md"
        while ((getline line < f) > 0) print line; close(f); skip = 1; next }
    /^<!-- end: [a-z0-9.-]* -->$/ { skip = 0 }
    !skip { print }' $DOC >"$W/validation.md"
mv "$W/validation.md" $DOC
echo "figures: $(ls $FIG/*.svg | wc -l) figures in $FIG, tables in $DOC"
