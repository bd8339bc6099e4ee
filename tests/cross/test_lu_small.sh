#!/bin/sh
# The unrolled LU chosen per model (dmm_model.lu_small, core/dmm_lu_small.c)
# on the Cortex-M4F: an image links the written-out code of the sizes its
# models' tables name, and nothing of it otherwise.
#  - dmm-appendix-b.elf (5 unknowns, APPENDIX_B_LU_SMALL 1) has the size-5
#    entry points and no other size's;
#  - dmm-trap2-drive.elf (12 unknowns: a large model alone) has none, in
#    its symbols or its map;
#  - dmm-nosmall.elf, appendix B generated with --set lu_small=0, has none,
#    is smaller than dmm-appendix-b.elf by at least the size-5 code (less
#    what the linker's fill between functions grows by: taking functions
#    out moves the others, and their alignment fill with them, by tens of
#    bytes), and its CSV is byte-identical to `dmm run --set lu_small=0`
#    on the host;
#  - the core compiled with -DDMM_LU_SMALL=0 (the image-wide override)
#    under the default tables links no entry point and gives that CSV too;
#  - an image with one small and one large model (appendix B and
#    trap2_drive) links the size-5 code only; with the lu_small=0 tables
#    and trap2_drive, none.
# Prints TAP.  usage: test_lu_small.sh BUILD_DIR  (after make cross-bins)
set -u
BUILD=$1
FW="$BUILD/firmware"
ROOT="$(dirname "$0")/../.."
QEMU="qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native"
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
need arm-none-eabi-gcc arm-none-eabi-nm arm-none-eabi-size qemu-system-arm timeout
for f in dmm-appendix-b.elf dmm-trap2-drive.elf dmm-nosmall.elf libdmm-core.a; do
    if [ ! -f "$FW/$f" ]; then
        ok 1 "lu_small: $FW/$f not built (make cross-bins)"
        finish
    fi
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# small ELF: the names of the written-out LU's symbols it links, one line
small() { arm-none-eabi-nm "$1" | awk '$3 ~ /^dmm_lu_small_/ { print $3 }' | sort | tr '\n' ' '; }
# the bytes of text of an ELF's symbols named dmm_lu_small_*
# fill ELF: the bytes of .text between one function's end and the next's
# start (alignment fill), from the symbols in address order
fill() {
    total=0
    end=0
    for a_s in $(arm-none-eabi-nm -S -n "$1" | awk 'NF == 4 && ($3 == "t" || $3 == "T") { print $1 ":" $2 }'); do
        a=$((0x${a_s%%:*}))
        if [ "$end" -gt 0 ] && [ "$a" -gt "$end" ]; then
            total=$((total + a - end))
        fi
        end=$((a + 0x${a_s#*:}))
    done
    echo "$total"
}
small_bytes() {
    total=0
    for sz in $(arm-none-eabi-nm -S "$1" | awk '$4 ~ /^dmm_lu_small_/ { print $2 }'); do
        total=$((total + 0x$sz))
    done
    echo "$total"
}

got=$(small "$FW/dmm-appendix-b.elf")
[ "$got" = "dmm_lu_small_5 dmm_lu_small_factor5 dmm_lu_small_solve5 " ]
ok $? "appendix B (5 unknowns) links the size-5 LU and no other size: $got"

got=$(small "$FW/dmm-trap2-drive.elf")
# the map's part after the discarded sections: what was linked
kept=$(sed -n '/^Linker script and memory map/,$p' "$FW/dmm-trap2-drive.map" | grep -c 'dmm_lu_small')
[ -z "$got" ] && [ "$kept" -eq 0 ] && [ -s "$FW/dmm-trap2-drive.map" ]
ok $? "trap2_drive (12 unknowns) alone links no unrolled LU (symbols: '${got}', map lines: $kept)"

got=$(small "$FW/dmm-nosmall.elf")
kept=$(sed -n '/^Linker script and memory map/,$p' "$FW/dmm-nosmall.map" | grep -c 'dmm_lu_small')
grep -q '^#define NOSMALL_LU_SMALL 0u$' "$FW/nosmall/nosmall_model.h" &&
    grep -q '^#define APPENDIX_B_LU_SMALL 1u$' "$ROOT/port/baremetal/models/appendix_b_model.h" &&
    [ -z "$got" ] && [ "$kept" -eq 0 ]
ok $? "appendix B generated with --set lu_small=0 links no unrolled LU (symbols: '${got}', map lines: $kept)"

code5=$(small_bytes "$FW/dmm-appendix-b.elf")
t_small=$(arm-none-eabi-size "$FW/dmm-appendix-b.elf" | awk 'NR == 2 { print $1 }')
t_none=$(arm-none-eabi-size "$FW/dmm-nosmall.elf" | awk 'NR == 2 { print $1 }')
f_small=$(fill "$FW/dmm-appendix-b.elf")
f_none=$(fill "$FW/dmm-nosmall.elf")
[ "$code5" -gt 1000 ] && [ $((t_small - t_none + f_none - f_small)) -ge "$code5" ]
ok $? "the lu_small=0 image is $((t_small - t_none)) bytes of text smaller (its fill between functions $((f_none - f_small)) bytes more), the size-5 LU being $code5"

timeout 120 $QEMU -kernel "$FW/dmm-nosmall.elf" >"$TMP/fw.csv" 2>"$TMP/fw.err" </dev/null
rc=$?
hdr="$FW/nosmall/nosmall_model.h"
iters=$(sed -n 's/^#define NOSMALL_ITERATIONS \([0-9]*\)u$/\1/p' "$hdr")
sched=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$hdr")
"$BUILD/dmm" run "$ROOT/examples/appendix-b" --set lu_small=0 --set "iterations=$iters" \
    --set "schedule=$sched" -o "$TMP/host.csv" 2>"$TMP/host.err"
[ $rc -eq 0 ] && [ -s "$TMP/fw.csv" ] && cmp -s "$TMP/host.csv" "$TMP/fw.csv"
ok $? "the lu_small=0 firmware (status $rc) gives dmm run --set lu_small=0's CSV byte for byte"
sed 's/^/# /' "$TMP/fw.err" | head -5

# The override: the core compiled with -DDMM_LU_SMALL=0 under the default
# tables, which name dmm_lu_small_5: no entry point linked (the object is
# there, without code), and the general loops' results, dmm run
# --set lu_small=0's.
ARCH="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
mkdir -p "$TMP/off"
r=0
for f in "$ROOT"/core/*.c "$ROOT/port/baremetal/dmm_tick.c" "$ROOT/port/common/dmm_csv.c" \
         "$ROOT/port/baremetal/cm4/startup.c" "$ROOT/port/baremetal/cm4/main.c" \
         "$ROOT/port/baremetal/models/appendix_b_model.c"; do
    # shellcheck disable=SC2086
    arm-none-eabi-gcc $ARCH -O2 -ffp-contract=off -std=c99 -Wall -Wextra -Werror \
        -ffunction-sections -fdata-sections -DDMM_LU_SMALL=0 -I"$ROOT/include" -I"$ROOT/core" \
        -I"$ROOT/port/baremetal/models" -I"$ROOT/port/baremetal/cm4" -c "$f" \
        -o "$TMP/off/$(basename "$f" .c).o" 2>>"$TMP/off.log" || r=1
done
# shellcheck disable=SC2086
[ $r -eq 0 ] && arm-none-eabi-gcc $ARCH --specs=rdimon.specs -T "$ROOT/port/baremetal/cm4/mps2_an386.ld" \
    -Wl,--gc-sections "$TMP"/off/*.o -lm -o "$TMP/off.elf" 2>>"$TMP/off.log"
r=$?
got=$(small "$TMP/off.elf" 2>/dev/null)
[ $r -eq 0 ] && [ "$got" = "dmm_lu_small_5 " ]
ok $? "-DDMM_LU_SMALL=0 links no unrolled LU under tables that name it (symbols: $got)"
[ $r -eq 0 ] || sed 's/^/# /' "$TMP/off.log" | head -5
timeout 120 $QEMU -kernel "$TMP/off.elf" >"$TMP/off.csv" 2>"$TMP/off.err" </dev/null
rc=$?
[ $rc -eq 0 ] && [ -s "$TMP/off.csv" ] && cmp -s "$TMP/host.csv" "$TMP/off.csv"
ok $? "-DDMM_LU_SMALL=0 (status $rc) gives dmm run --set lu_small=0's CSV byte for byte"

# Two models in one image: a program that steps each once.
cat >"$TMP/two.c" <<'EOF'
#include "@NAME@_model.h"
#include "trap2_drive_model.h"
static float s1[@UP@_STATE_LEN], w1[@UP@_WORK_LEN];
static uint16_t i1[@UP@_INDEX_LEN];
static float s2[TRAP2_DRIVE_STATE_LEN], w2[TRAP2_DRIVE_WORK_LEN];
static uint16_t i2[TRAP2_DRIVE_INDEX_LEN];
static const dmm_storage m1 = DMM_STORAGE(s1, w1, i1), m2 = DMM_STORAGE(s2, w2, i2);
static dmm_tick t1, t2;
int main(void);
int main(void)
{
    if (dmm_tick_init(&t1, &@NAME@_model, &@NAME@_config, &m1) != DMM_OK ||
        dmm_tick_init(&t2, &trap2_drive_model, &trap2_drive_config, &m2) != DMM_OK) {
        return 1;
    }
    return (int)dmm_tick_step(&t1, 0.5f) + (int)dmm_tick_step(&t2, 0.5f);
}
EOF
# two NAME DIR: links the program on NAME's tables (in DIR) and trap2_drive's
two() {
    up=$(echo "$1" | tr a-z A-Z)
    sed "s/@UP@/$up/g; s/@NAME@/$1/g" "$TMP/two.c" >"$TMP/two-$1.c"
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 \
        -ffp-contract=off -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
        -I"$ROOT/include" -I"$2" -I"$ROOT/port/baremetal/models" --specs=nosys.specs \
        -Wl,--gc-sections "$TMP/two-$1.c" "$2/$1_model.c" \
        "$ROOT/port/baremetal/models/trap2_drive_model.c" "$FW/obj/port/baremetal/dmm_tick.o" \
        "$FW/libdmm-core.a" -lm -o "$TMP/two-$1.elf" 2>"$TMP/two-$1.log"
}
two appendix_b "$ROOT/port/baremetal/models"
r=$?
got=$(small "$TMP/two-appendix_b.elf" 2>/dev/null)
[ $r -eq 0 ] && [ "$got" = "dmm_lu_small_5 dmm_lu_small_factor5 dmm_lu_small_solve5 " ]
ok $? "an image of appendix B and trap2_drive links the size-5 LU only: $got"
[ $r -eq 0 ] || sed 's/^/# /' "$TMP/two-appendix_b.log" | head -5
two nosmall "$FW/nosmall"
r=$?
got=$(small "$TMP/two-nosmall.elf" 2>/dev/null)
[ $r -eq 0 ] && [ -z "$got" ]
ok $? "an image of appendix B with lu_small=0 and trap2_drive links no unrolled LU ('$got')"
[ $r -eq 0 ] || sed 's/^/# /' "$TMP/two-nosmall.log" | head -5
finish
