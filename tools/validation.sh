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
mkdir -p "$W/appendix-b-probe"
cp $AB/*.DAT "$W/appendix-b-probe/"
printf '2 1 -0.1\n3 1 0.1\n' >"$W/appendix-b-probe/FORCE.DAT"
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
for speed in slow fast; do
    if [ "$speed" = slow ]; then ramp=$RAMP_SLOW; else ramp=$RAMP_FAST; fi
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
        cp "$W/84-$speed-both-wilson-$DT_DAMP.csv" "$W/84-$speed-both-$DT_DAMP.csv"
        both_int=wilson
    else
        printf '%s, wilson, dt = %s s: %s\n' "$speed" "$DT_DAMP" \
            "$(sed 's/^dmm run: [^:]*: //' "$W/84-$speed-both-wilson-$DT_DAMP.err")" >>"$W/failures.txt"
        cp "$W/84-$speed-both-newmark-$DT_DAMP.csv" "$W/84-$speed-both-$DT_DAMP.csv"
        both_int="newmark (wilson fails)"
    fi
    for row in "velocity|velocity|$DT_DAMP|velocity only (no inertia)" \
        "inertia|newmark, velocity_dependence=off|$DT_IN|inertia only" \
        "inertia-wilson|wilson, velocity_dependence=off|$DT_IN|inertia only" \
        "both|$both_int|$DT_DAMP|inertia and velocity" \
        "both-newmark|newmark|$DT_DAMP|inertia and velocity" \
        "inertia-wilson|wilson, velocity_dependence=off|0.025|inertia only, thesis dt" \
        "both-wilson|wilson|0.025|inertia and velocity, thesis dt"; do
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

# ------------------------------------------------------------ 8.4 figures
f() { echo "$W/84-$1-$2-$3.csv=$4"; }
S=$DT_DAMP
run "$DMM" plot series "$(f slow velocity $S 'slow, velocity dependence')" \
    "$(f fast velocity $S 'fast, velocity dependence')" "$(f slow static $S 'slow, static')" \
    "$(f fast static $S 'fast, static')" --node 3 -o $FIG/fig8_4.svg \
    --title "Fig. 8.4: slow and fast stimulation, no inertia, velocity dependence"
run "$DMM" plot series "$(f slow inertia "$DT_IN" 'slow, inertia (Newmark)')" \
    "$(f fast inertia "$DT_IN" 'fast, inertia (Newmark)')" "$(f slow static "$DT_IN" 'slow, static')" \
    "$(f fast static "$DT_IN" 'fast, static')" --node 3 -o $FIG/fig8_5.svg \
    --title "Fig. 8.5: slow and fast stimulation, inertia, no velocity dependence"
Z0=$(awk -v r="$RAMP_FAST" 'BEGIN { printf "%.4f", r - 0.002 }')
Z1=$(awk -v r="$RAMP_FAST" 'BEGIN { printf "%.4f", r + 0.008 }')
run "$DMM" plot series "$(f fast inertia "$DT_IN" 'inertia, Newmark')" \
    "$(f fast inertia-wilson "$DT_IN" 'inertia, Wilson')" "$(f fast static "$DT_IN" 'static')" \
    --node 3 --xmin "$Z0" --xmax "$Z1" -o $FIG/fig8_5_zoom.svg \
    --title "Fig. 8.5, fast, at the end of the ramp: the undamped oscillation"
run "$DMM" plot series "$(f slow inertia-wilson 0.025 'slow, inertia, Wilson')" \
    "$(f fast inertia-wilson 0.025 'fast, inertia, Wilson')" "$(f slow static 0.025 'slow, static')" \
    "$(f fast static 0.025 'fast, static')" --node 3 -o $FIG/fig8_5_thesis_dt.svg \
    --title "Fig. 8.5 with the thesis's dt = 0.025 s (about 30 natural periods)"
run "$DMM" plot series "$(f slow both $S 'slow, inertia and velocity')" \
    "$(f fast both $S 'fast, inertia and velocity')" "$(f slow static $S 'slow, static')" \
    "$(f fast static $S 'fast, static')" --node 3 -o $FIG/fig8_6.svg \
    --title "Fig. 8.6: slow and fast stimulation, inertia and velocity dependence"
for speed in slow fast; do
    num=7
    [ $speed = fast ] && num=8
    run "$DMM" plot series "$(f $speed both $S 'with inertia')" "$(f $speed velocity $S 'without inertia')" \
        "$(f $speed static $S 'static')" --node 3 -o $FIG/fig8_$num.svg \
        --title "Fig. 8.$num: $speed stimulation, velocity dependent, with and without inertia"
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
       printf "| difference, 4 vs 8 | | | %.2f %% | | %.2f %% | |\n", 100 * (f4 - $5) / $5, 100 * (t4 - $7) / $7 } }' \
    "$W/82.txt" >>"$W/blocks/table-8.2.md"
echo "| thesis, table 8.1: 4 / 8 panels | 1200 / 600 as printed in 8.1 (SPEC §9) | 12.53 | 6.64 / 6.55 (1.4 %) | 23.25 | 23.91 / 23.84 (0.29 %) | |" \
    >>"$W/blocks/table-8.2.md"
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

# ------------------------------------------------------- the doc's blocks
sed 's#^#    #' "$W/commands.txt" >"$W/blocks/commands.md"
awk -v dir="$W/blocks" '
    /^<!-- generated: [a-z0-9.-]* -->$/ { print; name = $3; f = dir "/" name ".md"
        while ((getline line < f) > 0) print line; close(f); skip = 1; next }
    /^<!-- end: [a-z0-9.-]* -->$/ { skip = 0 }
    !skip { print }' $DOC >"$W/validation.md"
mv "$W/validation.md" $DOC
echo "figures: $(ls $FIG/*.svg | wc -l) figures in $FIG, tables in $DOC"
