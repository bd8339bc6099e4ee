#!/bin/sh
# The hostile-length measurement of docs/robustness.md and docs/model.md:
# twelve Hill-built muscles (dmm-mkmuscle, parameters below, drawn once
# at random over F0 200-3,200 N, l_opt 30-110 mm, tendon slack length
# 20-320 mm, pennation 5-30 degrees, 1-3 panels), each at the schedule
# dmmgen chooses for it at 1 kHz with bdf2, and the shipped and test
# muscles driven by their length, each under tools/bench/hostile.c's eight
# classes.  Prints every run and, last, one line: runs, refused ticks,
# runs with a refused tick, latched runs.
# usage: tools/bench/hostile.sh [BUILD_DIR]   (after make test-bins)
#        HOSTILE_INTEGRATOR=wilson tools/bench/hostile.sh   (Wilson-theta instead of bdf2)
#        HOSTILE_DT=0.005 tools/bench/hostile.sh   (another control period, s: dmmgen
#                                                   chooses the schedules at it)
set -eu
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$ROOT"
for t in "$BUILD/bench/hostile" "$BUILD/dmm-mkmuscle" "$BUILD/dmmgen"; do
    [ -x "$t" ] || { echo "hostile.sh: $t not built (make test-bins)" >&2; exit 2; }
done

# F0 (N), l_opt (mm), tendon slack length (mm), pennation (deg), panels
i=0
while read -r f0 lopt lts pen panels; do
    d="$TMP/hill$i"
    "$BUILD/dmm-mkmuscle" --max-isometric-force "$f0" --optimal-fibre-length "$lopt" \
        --tendon-slack-length "$lts" --pennation "$pen" --panels "$panels" -o "$d" >/dev/null
    "$BUILD/dmmgen" "$d" --name "hill$i" -o "$TMP" --set dt="${HOSTILE_DT:-0.001}" --set integrator=bdf2 \
        >/dev/null 2>&1
    sched=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/hill${i}_model.h")
    echo "$d $sched" >>"$TMP/list"
    i=$((i + 1))
done <<'EOF'
1270.1 74.1 206.3 7.0 2
855.7 107.4 148.0 27.6 2
1934.4 100.5 239.3 23.2 3
3002.0 53.5 29.3 18.6 1
2583.5 86.7 121.3 14.2 3
669.1 79.9 63.0 9.8 3
1730.3 32.6 302.1 5.1 1
1307.1 65.7 93.2 25.6 2
2376.9 58.8 183.5 8.6 3
446.2 91.5 273.3 29.0 3
3038.6 85.0 65.9 12.2 3
2598.8 77.6 305.1 20.1 1
EOF
for d in tests/unit/models/hill-3panels examples/ankle/soleus examples/ankle/gastrocnemius \
         examples/ankle/tibialis-anterior examples/appendix-b-driven examples/mtu-driven; do
    n=$(basename "$d" | tr -- - _)
    "$BUILD/dmmgen" "$d" --name "$n" -o "$TMP" --set dt="${HOSTILE_DT:-0.001}" --set integrator=bdf2 \
        >/dev/null 2>&1
    sched=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/${n}_model.h")
    echo "$d $sched" >>"$TMP/list"
done

while read -r d sched; do
    # shellcheck disable=SC2086
    "$BUILD/bench/hostile" "$d" "$sched" ${HOSTILE_INTEGRATOR:-} "${HOSTILE_DT:-0.001}" |
        sed "s|^|$(basename "$d") $sched |"
done <"$TMP/list" | tee "$TMP/runs"
awk '{ n++; r += $5; if ($5 > 0) c++; if ($9 == 1) l++ }
     END { printf "%d runs: %d refused ticks, %d runs with a refused tick, %d latched\n", n, r, c, l }' \
    "$TMP/runs"
