#!/bin/sh
# The survey of docs/robustness.md, "OpenSim's muscles": every
# Millard2012EquilibriumMuscle, Thelen2003Muscle and DeGrooteFregly2016Muscle
# of the given .osim files imported with dmm-osim (as written, else with
# --ignore-wrapping and --pennation 8 where those are what it refused), and
# each imported muscle given to dmmgen at 1 kHz with bdf2.  The files are
# not shipped: they are opensim-org/opensim-models' (Models/Arm26/arm26.osim,
# Models/Leg39/leg39.osim, Models/Gait2392_Simbody/gait2392_millard2012muscle.osim,
# Models/Rajagopal/Rajagopal2016.osim, Models/Hamner/FullBodyModel_Hamner2010_v2_0.osim).
# Prints one line a muscle:
#   FILE MUSCLE import=as-written|options|refused schedule=WORD fallback=0|1 refused=CLASSES
# (CLASSES: the proof's cases with refused ticks, "class/start:fixed(converged)"),
# then a summary.  About 5 s a muscle.
# usage: tools/bench/osim_survey.sh BUILD_DIR FILE.osim...
set -u
BUILD=$1
shift
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for f in "$@"; do
    grep -o '<\(Millard2012EquilibriumMuscle\|Thelen2003Muscle\|DeGrooteFregly2016Muscle\) name="[^"]*"' "$f" |
        sed 's/.*name="\([^"]*\)"/\1/' | grep -v '^default$' | while read -r n; do
        rm -rf "$TMP/m" "$TMP/g"
        mkdir -p "$TMP/g"
        # as written; then with the option each refusal names, at most twice
        how=refused opt="" try=0
        while [ $try -lt 3 ]; do
            # shellcheck disable=SC2086
            if "$BUILD/dmm-osim" "$f" --muscle "$n" -o "$TMP/m" $opt >/dev/null 2>"$TMP/err"; then
                how=$([ -z "$opt" ] && echo as-written || echo options)
                break
            fi
            if grep -q 'path wrapping is not supported' "$TMP/err"; then
                opt="$opt --ignore-wrapping"
            elif grep -q 'pennation_angle_at_optimal = 0\|default 0: must be' "$TMP/err"; then
                opt="$opt --pennation 8"
            else
                break
            fi
            try=$((try + 1))
        done
        if [ "$how" = refused ]; then
            echo "$(basename "$f") $n import=refused"
            continue
        fi
        "$BUILD/dmmgen" "$TMP/m" --name m -o "$TMP/g" --set dt=0.001 --set integrator=bdf2 \
            >/dev/null 2>"$TMP/gerr"
        word=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/g/m_model.h")
        fell=0
        grep -q 'no schedule refuses no tick' "$TMP/gerr" && fell=1
        cls=$(awk '$1 == "*" && ($3 == "rest" || $3 == "held") && $4 > 0 {
                       printf "%s%s/%s:%s%s", sep, $2, $3, $4, $5; sep = "," }' "$TMP/g/m_model.h")
        echo "$(basename "$f") $n import=$how schedule=$word fallback=$fell refused=${cls:--}"
    done
done | tee "$TMP/all"
awk '{ n++; split($3, a, "="); imp[a[2]]++; if ($5 == "fallback=1") f++
       split($4, s, "="); if (s[2] != "") sched[s[2]]++ }
     END { printf "%d muscles: %d as written, %d with options, %d refused; %d fallbacks;", n,
               imp["as-written"], imp["options"], imp["refused"], f
           for (w in sched) printf " %s %d", w, sched[w]; printf "\n" }' "$TMP/all"
