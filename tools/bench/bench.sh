#!/bin/sh
# tools/bench/bench.sh BUILD - the benchmarks (`make bench`, which builds
# what this needs and passes the firmware compiler and flags in FW_*).
#
# Models: the appendix-B panel at its own PARAMS (dt 0.025 s), and
# uni-pinnate muscles of 1, 2, 4, 8, 16 and 32 panels with a tendon
# (dmm-mkmuscle, the medial gastrocnemius geometry of examples/) at 1 kHz:
# activation ramped 0 -> 1 over 0.3 s, then held to 0.5 s.
# For each: bench_host (deviations, smallest iteration counts, host ns per
# tick), then QEMU instruction counts of every tick of the schedule for our
# solver at the default count, and of the first BENCH_BASE_TICKS ticks of
# the thesis's solver at the count it needs.  Writes BUILD/bench/results.csv
# and the generated blocks of docs/benchmarks.md.
set -eu
B=${1:-build}
W="$B/bench"
DOC=docs/benchmarks.md
QEMU="qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native"
BASE_TICKS=${BENCH_BASE_TICKS:-5}
PANELS=${BENCH_PANELS:-1 2 4 8 16 32}
MG="--fibre-length 12.53 --sheath-length 40 --pennation 30 --depth 7.1 --plateau 0.6 \
--end-depth 2.5 --tendon-length 23.25 --tendon-thickness 0.75 --tendon-width 3 --bc junction"
SCHED="--set dt=0.001 --set duration=0.5 --set ramp_time=0.3"

for t in qemu-system-arm "$FW_CC"; do
    command -v "$t" >/dev/null || { echo "bench: $t not found (make deps installs it)" >&2; exit 1; }
done
rm -rf "$W/models" "$W/gen" "$W/runs"
mkdir -p "$W/models" "$W/gen" "$W/runs"

# ------------------------------------------------------------- models
MODELS="appendix-b"
cp -r examples/appendix-b "$W/models/appendix-b"
for n in $PANELS; do
    # shellcheck disable=SC2086
    "$B/dmm-mkmuscle" --panels "$n" $MG $SCHED -o "$W/models/pinnate-$n" >/dev/null
    MODELS="$MODELS pinnate-$n"
done

# ------------------------------------------------------------- helpers
kv() { awk -v k="$2" '$1 == k { print $2 }' "$1"; }

# Builds the bench firmware for model NAME (generated tables in DIR) with
# extra flags; ELF to OUT.
build_fw() { # DIR OUT FLAGS...
    dir=$1 out=$2
    shift 2
    set -- "$@" -I"$dir" -Itools/bench
    # shellcheck disable=SC2086
    $FW_CC $FW_CPPFLAGS $FW_CFLAGS "$@" -c tools/bench/bench_fw.c -o "$out.o"
    # shellcheck disable=SC2086
    $FW_CC $FW_CPPFLAGS $FW_CFLAGS "$@" -c "$dir/bench_model.c" -o "$out.model.o"
    # shellcheck disable=SC2086
    $FW_CC $FW_CPPFLAGS $FW_CFLAGS "$@" -c tools/bench/dmm_baseline.c -o "$out.base.o"
    # shellcheck disable=SC2086
    $FW_CC $FW_ARCH --specs=rdimon.specs -T "$FW_LD_SCRIPT" -Wl,--gc-sections \
        "$out.o" "$out.model.o" "$out.base.o" "$B/firmware/obj/port/baremetal/dmm_tick.o" \
        "$B/firmware/obj/port/baremetal/cm4/startup.o" "$B/firmware/libdmm-core.a" -lm -o "$out"
}

# Per-tick instruction counts of ELF into COUNTS (one line per tick), the
# program's own output into LOG.  Exit status: the program's.
count() { # ELF COUNTS LOG
    fifo="$W/runs/trace.fifo"
    rm -f "$fifo"
    mkfifo "$fifo"
    awk -f tools/bench/count.awk "$fifo" >"$2" &
    apid=$!
    rc=0
    timeout 3000 $QEMU -kernel "$1" -d in_asm,nochain,exec -D "$fifo" </dev/null >"$3" 2>&1 || rc=$?
    wait "$apid" || rc=1
    rm -f "$fifo"
    return $rc
}

stats() { # COUNTS -> "min median max n"
    sort -n "$1" | awk '{ a[NR] = $1 } END { if (NR) print a[1], a[int((NR + 1) / 2)], a[NR], NR }'
}

# ------------------------------------------------------------- runs
CSV="$W/results.csv"
echo "model,method,panels,unknowns,jacobian,half_bandwidth,dt_s,steps,iterations,iterations_needed,deviation,instr_min,instr_median,instr_max,ticks_counted,variation_pct,host_ns_median,ram_bytes,flash_table_bytes,baseline_instr_over_ours" >"$CSV"
for m in $MODELS; do
    dir="$W/models/$m"
    kvf="$W/runs/$m.host"
    echo "bench: $m: host runs" >&2
    "$W/bench_host" "$dir" >"$kvf"
    k_base=$(kv "$kvf" k_base)
    [ "$k_base" -gt 0 ] || k_base=$(awk '$1 ~ /^dev_base_/ && $1 != "dev_base_default" { n++ } END { print n }' "$kvf")
    gen="$W/gen/$m"
    mkdir -p "$gen"
    "$B/dmmgen" "$dir" --name bench -o "$gen" >/dev/null
    panels=$(awk '$1 == "#define" && $2 == "BENCH_N_PANELS" { sub(/u$/, "", $3); print $3 }' "$gen/bench_model.h")
    k_def=$(awk '$1 == "#define" && $2 == "BENCH_ITERATIONS" { sub(/u$/, "", $3); print $3 }' "$gen/bench_model.h")
    build_fw "$gen" "$W/runs/$m.ours.elf"
    build_fw "$gen" "$W/runs/$m.base.elf" -DBENCH_BASELINE="$k_base" -DBENCH_TICKS="$BASE_TICKS"
    flash=$(arm-none-eabi-size -A "$W/runs/$m.ours.elf.model.o" |
        awk '$1 ~ /^\.rodata/ || $1 ~ /^\.data/ { s += $2 } END { print s + 0 }')
    echo "bench: $m: counting our ticks under QEMU" >&2
    count "$W/runs/$m.ours.elf" "$W/runs/$m.ours.counts" "$W/runs/$m.ours.log" ||
        { echo "bench: $m: our firmware failed" >&2; cat "$W/runs/$m.ours.log" >&2; exit 1; }
    echo "bench: $m: counting the baseline's first $BASE_TICKS ticks" >&2
    count "$W/runs/$m.base.elf" "$W/runs/$m.base.counts" "$W/runs/$m.base.log" ||
        echo "bench: $m: a baseline tick failed (counted anyway)" >&2
    set -- $(stats "$W/runs/$m.ours.counts")
    o_min=$1 o_med=$2 o_max=$3 o_n=$4
    set -- $(stats "$W/runs/$m.base.counts")
    b_min=$1 b_med=$2 b_max=$3 b_n=$4
    o_ram=$(kv "$W/runs/$m.ours.log" ram)
    b_ram=$(kv "$W/runs/$m.base.log" ram)
    awk -v m="$m" -v p="$panels" -v kd="$k_def" -v kb="$k_base" \
        -v omin="$o_min" -v omed="$o_med" -v omax="$o_max" -v on="$o_n" \
        -v bmin="$b_min" -v bmed="$b_med" -v bmax="$b_max" -v bn="$b_n" \
        -v oram="$o_ram" -v bram="$b_ram" -v fl="$flash" '
        { v[$1] = $2 }
        END {
            printf "%s,ours,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.3f,%s,%s,%s,%.4f\n", m, p,
                v["unknowns"], v["jacobian"], v["half_bandwidth"], v["dt"], v["steps"], kd,
                v["k_ours"], v["dev_ours_default"], omin, omed, omax, on, 100 * (omax - omin) / omin,
                v["ns_ours"], oram, fl, bmed / omed
            printf "%s,baseline,%s,%s,dense,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.3f,%s,%s,%s,1\n", m, p,
                v["baseline_unknowns"], v["baseline_unknowns"] - 1, v["dt"], v["steps"], kb,
                v["k_base"], v["dev_base_" kb], bmin, bmed, bmax, bn, 100 * (bmax - bmin) / bmin,
                v["ns_base"], bram, fl
        }' "$kvf" >>"$CSV"
done
echo "bench: wrote $CSV" >&2

# ------------------------------------------------------------- the doc
tools/bench/bench-doc.sh "$W" "$DOC"
echo "bench: updated $DOC" >&2
