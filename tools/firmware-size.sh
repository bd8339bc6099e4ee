#!/bin/sh
# Memory figures of the Cortex-M4F firmware (`make size`).
# usage: firmware-size.sh FW_DIR
#   FW_DIR  $(BUILD)/firmware after `make firmware`: dmm-appendix-b.elf, its
#           .map and the objects' .ci files (-fcallgraph-info=su).
#
# Flash and RAM are counted per component from the linker map, i.e. what the
# linker kept after --gc-sections (dmm_build, the host-side builder, and
# everything else the tick never reaches is not in the image): core/ (from
# libdmm-core.a), the generated appendix-B model, the tick API, the CSV
# writer and the app, and the C library.  Flash = text + rodata (+ exidx
# and init arrays), RAM = data + bss; .data is counted in both, since a
# part with real flash keeps its initial values there.
# The muscle's own RAM is its static storage in main.c: fw_state, fw_work
# (APPENDIX_B_STATE_LEN, APPENDIX_B_WORK_LEN floats), fw_index
# (APPENDIX_B_INDEX_LEN uint16_t) and fw_tick (sizeof(dmm_tick)), read from
# the symbol table.
# The stack figure is tools/stack-depth.sh for one dmm_tick_step.
set -eu
fw=${1:?usage: firmware-size.sh FW_DIR}
elf=$fw/dmm-appendix-b.elf
map=$fw/dmm-appendix-b.map
NM=${NM:-arm-none-eabi-nm}
SIZE=${SIZE:-arm-none-eabi-size}
here=$(dirname "$0")

echo "Cortex-M4F firmware $elf (arm-none-eabi-gcc ${FW_OPT:-?}, --gc-sections)"
echo
awk '
    /^Linker script and memory map/ { inmap = 1; next }
    !inmap { next }
    # an output section: name at column 0
    /^[^ ]/ { out = $1; pend = ""; next }
    # an input section whose address, size and file follow on the next line
    /^ [^ ]+$/ { pend = $1; next }
    {
        if (pend != "" && NF == 3 && $1 ~ /^0x/ && $2 ~ /^0x/) {
            size = $2; file = $3
        } else if ($1 ~ /^[.A-Z]/ && NF == 4 && $2 ~ /^0x/ && $3 ~ /^0x/) {
            size = $3; file = $4
        } else {
            pend = ""
            next
        }
        pend = ""
        if (out == ".text" || out == ".vectors") kind = "text"
        else if (out == ".rodata" || out ~ /^\.ARM\.ex/ || out ~ /_array$/) kind = "rodata"
        else if (out == ".data") kind = "data"
        else if (out == ".bss") kind = "bss"
        else next
        if (file ~ /libdmm-core\.a\(/) comp = "core"
        else if (file ~ /models\/[a-z0-9_]*_model\.o$/) comp = "model"
        else if (file ~ /dmm_tick\.o$/) comp = "tick"
        else if (file ~ /dmm_csv\.o$/ || file ~ /cm4\/(main|startup)\.o$/) comp = "app"
        else comp = "libc"
        n = 0
        hex = tolower(substr(size, 3))
        for (i = 1; i <= length(hex); i++) {
            n = n * 16 + index("0123456789abcdef", substr(hex, i, 1)) - 1
        }
        sz[comp, kind] += n
        sz["all", kind] += n
    }
    function row(label, c) {
        printf "  %-34s %7d %7d %7d %7d   %7d %7d\n", label, sz[c, "text"], \
            sz[c, "rodata"], sz[c, "data"], sz[c, "bss"], \
            sz[c, "text"] + sz[c, "rodata"] + sz[c, "data"], sz[c, "data"] + sz[c, "bss"]
    }
    END {
        printf "  %-34s %7s %7s %7s %7s   %7s %7s\n", "bytes", "text", "rodata", "data", \
            "bss", "flash", "RAM"
        row("core/ (libdmm-core.a)", "core")
        row("appendix-B model (generated)", "model")
        for (k = 1; k <= 4; k++) {
            split("text rodata data bss", kinds, " ")
            sz["cm", kinds[k]] = sz["core", kinds[k]] + sz["model", kinds[k]]
        }
        row("= core + model", "cm")
        row("tick API (dmm_tick.c)", "tick")
        row("app: main, startup, CSV writer", "app")
        row("newlib (stdio, semihosting)", "libc")
    }' "$map"
# The whole image from its section headers: the rows above are input
# sections, which leave out alignment fill and count merged strings before
# merging, so they do not add up to it exactly.
"$SIZE" -A "$elf" | awk '
    $1 == ".vectors" || $1 == ".text" { t += $2 }
    $1 == ".rodata" || $1 ~ /^\.ARM\.ex/ || $1 ~ /_array$/ { r += $2 }
    $1 == ".data" { d += $2 }
    $1 == ".bss" { b += $2 }
    END {
        printf "  %-34s %7d %7d %7d %7d   %7d %7d\n", "whole image (size -A)", t, r, d, b, \
            t + r + d, d + b
    }'
echo

# Static storage of the muscle (nm -S: address size type name).
"$NM" -S "$elf" | awk '
    $4 == "fw_state" || $4 == "fw_work" || $4 == "fw_index" || $4 == "fw_tick" {
        n = 0; hex = tolower($2)
        for (i = 1; i <= length(hex); i++) n = n * 16 + index("0123456789abcdef", substr(hex, i, 1)) - 1
        s[$4] = n
    }
    END {
        if (!("fw_state" in s) || !("fw_work" in s) || !("fw_index" in s) || !("fw_tick" in s)) {
            print "firmware-size: fw_state, fw_work, fw_index or fw_tick missing from the symbol table" > "/dev/stderr"
            exit 1
        }
        printf "Instance + workspace (RAM, static in main.c): %d bytes\n", \
            s["fw_state"] + s["fw_work"] + s["fw_index"] + s["fw_tick"]
        printf "  fw_state APPENDIX_B_STATE_LEN * 4 = %d * 4 = %d\n", s["fw_state"] / 4, s["fw_state"]
        printf "  fw_work  APPENDIX_B_WORK_LEN * 4  = %d * 4 = %d\n", s["fw_work"] / 4, s["fw_work"]
        printf "  fw_index APPENDIX_B_INDEX_LEN * 2 = %d * 2 = %d\n", \
            s["fw_index"] / 2, s["fw_index"]
        printf "  fw_tick  sizeof(dmm_tick)         = %d\n", s["fw_tick"]
    }'
echo

echo "Worst-case stack of one dmm_tick_step (tools/stack-depth.sh, .su/.ci call graph):"
"$here/stack-depth.sh" dmm_tick_step "$elf" $(find "$fw/obj/core" "$fw/obj/port" -name '*.ci' | sort)
