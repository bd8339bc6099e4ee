#!/bin/sh
# tools/bench/bench-doc.sh BENCH_DIR DOC - rewrites the generated blocks of
# docs/benchmarks.md (between "<!-- generated: NAME -->" and
# "<!-- end: NAME -->") from BENCH_DIR/results.csv and BENCH_DIR/runs/*.host;
# the prose around them is left alone.
set -eu
W=$1
DOC=$2
CSV="$W/results.csv"
BLK="$W/blocks"
mkdir -p "$BLK"

# ------------------------------------------------------------ results
awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { key = $c["model"]; if ($c["method"] == "ours") { o[key] = $0; order[++n] = key } else b[key] = $0 }
    function f(row, name,   x) { split(row, x, ","); return x[c[name]] }
    function th(v) { return sprintf("%\047d", v) }
    END {
        print "| model | unknowns | Jacobian (half-bandwidth) | K | deviation | M4F instructions per tick: min / median / max | spread | host ns per tick | RAM (bytes) | model tables in flash (bytes) |"
        print "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|"
        for (i = 1; i <= n; i++) {
            r = o[order[i]]
            printf "| %s | %s | %s (%s) | %s | %s | %s / %s / %s | %s %% | %s | %s | %s |\n",
                order[i], f(r, "unknowns"), f(r, "jacobian"), f(r, "half_bandwidth"),
                f(r, "iterations"), f(r, "deviation"), f(r, "instr_min"), f(r, "instr_median"),
                f(r, "instr_max"), f(r, "variation_pct"), f(r, "host_ns_median"),
                f(r, "ram_bytes"), f(r, "flash_table_bytes")
        }
    }' "$CSV" >"$BLK/results"

awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { key = $c["model"]; if ($c["method"] == "ours") { o[key] = $0; order[++n] = key } else b[key] = $0 }
    function f(row, name,   x) { split(row, x, ","); return x[c[name]] }
    END {
        print "| model | unknowns: ours / thesis | K needed: ours / thesis | K run: ours / thesis | deviation: ours / thesis | M4F instructions per tick (median): ours / thesis | thesis / ours | host ns per tick: ours / thesis | RAM: ours / thesis |"
        print "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
        for (i = 1; i <= n; i++) {
            r = o[order[i]]; s = b[order[i]]
            printf "| %s | %s / %s | %s / %s | %s / %s | %s / %s | %s / %s | %.1f | %s / %s | %s / %s |\n",
                order[i], f(r, "unknowns"), f(s, "unknowns"), f(r, "iterations_needed"),
                f(s, "iterations_needed"), f(r, "iterations"), f(s, "iterations"), f(r, "deviation"), f(s, "deviation"),
                f(r, "instr_median"), f(s, "instr_median"), f(r, "baseline_instr_over_ours"),
                f(r, "host_ns_median"), f(s, "host_ns_median"), f(r, "ram_bytes"),
                f(s, "ram_bytes")
        }
    }' "$CSV" >"$BLK/baseline"

# ------------------------------------------------------------ iterations
{
    echo "| model | K = 1 | K = 2 | K = 3 | K = 4 | K = 5 | smallest K within 1e-4 |"
    echo "|---|---:|---:|---:|---:|---:|---:|"
    for m in $(awk -F, 'NR > 1 && $2 == "ours" { print $1 }' "$CSV"); do
        f="$W/runs/$m.host"
        awk -v m="$m" '
            { v[$1] = $2 }
            END {
                line = "| " m
                for (k = 1; k <= 5; k++) line = line " | " (("dev_ours_" k) in v ? v["dev_ours_" k] : "")
                print line " | " v["k_ours"] " |"
            }' "$f"
    done
} >"$BLK/iterations"

# ------------------------------------------------------------ targets
awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["method"] != "ours" { next }
    { med[$c["model"]] = $c["instr_median"]; mx[$c["model"]] = $c["instr_max"]
      var = $c["variation_pct"] + 0; if (var > worst) { worst = var; wm = $c["model"] }
      kd = $c["iterations"] }
    function verdict(ok) { return ok ? "met" : "**not met**" }
    END {
        print "| target | measured | |"
        print "|---|---|---|"
        printf "| appendix-B: at most 10,000 instructions per tick at the default K | %s | %s |\n", "max " mx["appendix-b"], verdict(mx["appendix-b"] <= 10000)
        if ("pinnate-8" in mx)
            printf "| 8 panels with a tendon: at most 100,000 per tick | max %s | %s |\n", mx["pinnate-8"], verdict(mx["pinnate-8"] <= 100000)
        else
            print "| 8 panels with a tendon: at most 100,000 per tick | not measured (BENCH_PANELS) | |"
        if (("pinnate-8" in med) && ("pinnate-32" in med)) {
            g = med["pinnate-32"] / med["pinnate-8"]
            printf "| 8 to 32 panels: at most 4.5 times | %.2f times | %s |\n", g, verdict(g <= 4.5)
        } else
            print "| 8 to 32 panels: at most 4.5 times | not measured (BENCH_PANELS) | |"
        printf "| cheapest to dearest tick: at most 1 %% | worst %.3f %% (%s) | %s |\n", worst, wm, verdict(worst <= 1)
        printf "| default K = the smallest within 1e-4 on every model | K = %s | see below |\n", kd
    }' "$CSV" >"$BLK/targets"
kmax=$(cat "$W"/runs/*.host | awk '$1 == "k_ours" { if ($2 == 0) z = 1; if ($2 > k) k = $2 } END { print z ? "none" : k }')
kdef=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["method"] == "ours" { print $c["iterations"]; exit }' "$CSV")
echo >>"$BLK/targets"
if [ "$kmax" = "$kdef" ]; then
    echo "The smallest count within 1e-4 on every model is $kmax; the default (DMM_TICK_ITERATIONS) is $kdef: met." >>"$BLK/targets"
else
    echo "The smallest count within 1e-4 on every model is $kmax; the default (DMM_TICK_ITERATIONS) is $kdef: **not met**." >>"$BLK/targets"
fi

# ------------------------------------------------------------ machine
{
    echo "- made by: \`make bench\` ($(date -u +%Y-%m-%d))"
    echo "- host: $(uname -srm); $(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null || echo unknown CPU)"
    echo "- host compiler: $(gcc --version | head -1), -O2"
    echo "- target compiler: $(arm-none-eabi-gcc --version | head -1), ${FW_OPT:-?} -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
    echo "- QEMU: $(qemu-system-arm --version | head -1), machine mps2-an386 (Cortex-M4F)"
} >"$BLK/machine"

# ------------------------------------------------------------ splice
for b in results baseline iterations targets machine; do
    grep -q "^<!-- generated: $b -->$" "$DOC" || { echo "bench-doc: $DOC has no block '$b'" >&2; exit 1; }
done
awk -v dir="$BLK" '
    /^<!-- generated: [a-z]+ -->$/ {
        print; name = $3
        while ((getline line < (dir "/" name)) > 0) print line
        close(dir "/" name); skip = 1; next
    }
    /^<!-- end: [a-z]+ -->$/ { skip = 0 }
    !skip { print }' "$DOC" >"$DOC.tmp" && mv "$DOC.tmp" "$DOC"
