#!/bin/sh
# The hostile muscle-tendon lengths of docs/robustness.md
# (tools/bench/hostile.sh: twelve random Hill muscles and the six shipped
# and test muscles driven by their length, each at the schedule dmmgen
# chooses for it, through eight harsh length classes, 2,000 ticks each):
# every run is there, no run latches, and no run refuses more than one
# tick in fifty (the worst today: 27 of 2,000, lengths jumping by up to
# 5 % every tick).  Before the retry halved the refused step's own move
# two runs latched; before dmmgen's proof took in a harsh gait, runs
# refused up to 267 ticks; before a refused step's retry took its drive
# part of the way, appendix B stepped by 0.4 of its length in one tick
# latched (steps-20%).  Prints TAP.  usage: test_hostile_runs.sh BUILD_DIR
set -u
BUILD=$1
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

sh "$ROOT/tools/bench/hostile.sh" "$BUILD" >"$TMP/runs" 2>"$TMP/err"
ok $? "tools/bench/hostile.sh runs ($(tail -1 "$TMP/runs"))"
# a run's line: MUSCLE SCHEDULE CLASS refused R first K latched 0|1 ...
awk '$2 != "runs:" && $4 == "refused" && $8 == "latched"' "$TMP/runs" >"$TMP/lines"
runs=$(wc -l <"$TMP/lines")
[ "$runs" -eq 144 ]
ok $? "144 runs (18 muscles x 8 classes): $runs"
latched=$(awk '$9 == 1 { printf "%s %s; ", $1, $3 }' "$TMP/lines")
[ -z "$latched" ]
ok $? "no run latches${latched:+: $latched}"
worst=$(awk '$5 > w { w = $5; r = $1 " " $3 } END { print w + 0, r }' "$TMP/lines")
[ "${worst%% *}" -le 40 ]
ok $? "no run refuses more than 40 of its 2,000 ticks (the most: $worst)"
finish
