#!/bin/sh
# Deterministic timing on the Cortex-M4F: the appendix-B schedule through
# dmm_tick_step at the default iteration count, every tick's executed
# instructions counted exactly under QEMU (tools/bench/count.awk on the
# -d in_asm,nochain,exec trace; see docs/benchmarks.md).  Asserts:
#  - every tick was counted and none failed;
#  - the dearest tick costs at most 1 % more than the cheapest;
#  - a second run gives the same count for every tick;
#  - the input classes step 0 -> 1, relaxation 1 -> 0 and a random
#    activation every tick (tools/bench/bench_classes.h) on the appendix-B
#    tables at 1 kHz with bdf2 and the schedule dmmgen chooses there
#    (dmm-class-*.elf): no tick refused, and within each class the dearest
#    tick at most 1 % above the cheapest.
# Counting instructions is exact, so this is a test, not a timing.
# Prints TAP.  usage: test_tick_count.sh BUILD_DIR  (after make cross-bins)
set -u
BUILD=$1
FW="$BUILD/firmware"
ELF="$FW/dmm-count.elf"
ROOT="$(dirname "$0")/../.."
QEMU="qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

need qemu-system-arm arm-none-eabi-gcc
if [ ! -f "$ELF" ]; then
    ok 1 "$ELF not built (see the make output above)"
    finish
fi

# count RUN: per-tick counts into $TMP/RUN.counts, output into $TMP/RUN.out
count() { # RUN [ELF]
    rm -f "$TMP/fifo"
    mkfifo "$TMP/fifo"
    awk -f "$ROOT/tools/bench/count.awk" "$TMP/fifo" >"$TMP/$1.counts" &
    apid=$!
    timeout 300 $QEMU -kernel "${2:-$ELF}" -d in_asm,nochain,exec -D "$TMP/fifo" \
        </dev/null >"$TMP/$1.out" 2>&1
    rc=$?
    wait "$apid" || rc=1
    return $rc
}

count one
rc=$?
steps=$(awk '$1 == "#define" && $2 == "BENCH_STEPS" { sub(/u$/, "", $3); print $3 }' \
    "$FW/count/bench_model.h")
got=$(wc -l <"$TMP/one.counts" | tr -d ' ')
[ $rc -eq 0 ] && grep -q "failed 0 " "$TMP/one.out" && [ -n "$steps" ] && [ "$got" -eq "$steps" ]
ok $? "the appendix-B firmware runs its $steps ticks without a failure, each counted ($got counts)"
[ $rc -eq 0 ] || sed 's/^/# /' "$TMP/one.out" | head -5

set -- $(sort -n "$TMP/one.counts" | awk '{ a[NR] = $1 } END { print a[1], a[NR] }')
lo=${1:-0} hi=${2:-0}
awk -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(lo > 0 && (hi - lo) <= 0.01 * lo) }'
ok $? "cheapest tick $lo, dearest $hi instructions: within 1 % ($(awk -v lo="$lo" -v hi="$hi" 'BEGIN { if (lo > 0) printf "%.3f", 100 * (hi - lo) / lo }') %)"

count two
cmp -s "$TMP/one.counts" "$TMP/two.counts"
ok $? "a second run counts the same instructions for every tick"

for c in 1:step-up 2:step-down 7:random; do
    id=${c%%:*} name=${c#*:}
    elf="$FW/dmm-class-$id.elf"
    if [ ! -f "$elf" ]; then
        ok 1 "$elf not built (see the make output above)"
        continue
    fi
    count "$name" "$elf"
    rc=$?
    line=$(grep "^class $name rest" "$TMP/$name.out")
    set -- $line
    ticks=${5:-0} refused=${7:-x}
    got=$(wc -l <"$TMP/$name.counts" | tr -d ' ')
    [ $rc -eq 0 ] && [ "$refused" = 0 ] && [ "$ticks" -gt 0 ] && [ "$got" -eq "$ticks" ]
    ok $? "class $name (appendix B, 1 kHz, bdf2) from rest: $ticks ticks, ${refused} refused, each counted ($got)"
    set -- $(sort -n "$TMP/$name.counts" | awk '{ a[NR] = $1 } END { print a[1], a[NR] }')
    lo=${1:-0} hi=${2:-0}
    awk -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(lo > 0 && (hi - lo) <= 0.01 * lo) }'
    ok $? "class $name: cheapest tick $lo, dearest $hi instructions: within 1 % ($(awk -v lo="$lo" -v hi="$hi" 'BEGIN { if (lo > 0) printf "%.3f", 100 * (hi - lo) / lo }') %)"
done
finish
