#!/bin/sh
# The library for other toolchains (port/lib.mk, docs/porting.md): make lib
# for the host and for the Cortex-M4F, make install into a temporary
# prefix, a CMake build of tests/cmake/example against DMM both ways
# (add_subdirectory and find_package of the installed package) whose
# force equals the CLI's, and the example's C++ unit linked for the M4F.
# Prints TAP.  usage: test_lib.sh BUILD_DIR
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$ROOT/tests/tap.sh"
cd "$ROOT" || exit 1
B="$TMP/build"

make -s --no-print-directory lib BUILD="$B" TARGET=host >"$TMP/lib-host.log" 2>&1 &&
    ar t "$B/lib/host/libdmm.a" | grep -q '^dmm_step.o$' &&
    ar t "$B/lib/host/libdmm.a" | grep -q '^dmm_tick.o$' &&
    ! ar t "$B/lib/host/libdmm.a" | grep -q 'dmm_build.o\|dmm_csv.o'
ok $? "make lib TARGET=host: libdmm.a holds the core and the tick API, not the builder or stdio code"
[ $? -eq 0 ] || sed 's/^/# /' "$TMP/lib-host.log" | tail -5

need arm-none-eabi-gcc
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    make -s --no-print-directory lib BUILD="$B" TARGET=cortex-m4f >"$TMP/lib-m4.log" 2>&1 &&
        arm-none-eabi-objdump -a "$B/lib/cortex-m4f/libdmm.a" | grep -q 'file format elf32-littlearm' &&
        arm-none-eabi-readelf -A "$B/lib/cortex-m4f/obj/core/dmm_step.o" | grep -q 'Tag_FP_arch: VFPv4-D16'
    ok $? "make lib TARGET=cortex-m4f: an Arm archive with hard-float FPv4 objects"
    [ $? -eq 0 ] || sed 's/^/# /' "$TMP/lib-m4.log" | tail -5
fi
make -s --no-print-directory lib BUILD="$B" TARGET=pdp11 >"$TMP/bad.log" 2>&1
[ $? -ne 0 ] && grep -q "TARGET=pdp11 is not one of" "$TMP/bad.log"
ok $? "make lib refuses an unknown TARGET by name"

P="$TMP/prefix"
make -s --no-print-directory install BUILD="$B" TARGET=host PREFIX="$P" >"$TMP/install.log" 2>&1 &&
    [ -f "$P/lib/libdmm.a" ] && [ -f "$P/lib/libdmmbuild.a" ] && [ -f "$P/include/dmm/dmm_tick.h" ] &&
    [ -f "$P/lib/cmake/dmm/dmmConfig.cmake" ] &&
    grep -q "^Cflags: -I\${includedir}$" "$P/lib/pkgconfig/dmm.pc" &&
    grep -q "^includedir=\${prefix}/include/dmm$" "$P/lib/pkgconfig/dmm.pc"
ok $? "make install PREFIX=...: headers, libraries, dmm.pc and the CMake package"
[ $? -eq 0 ] || sed 's/^/# /' "$TMP/install.log" | tail -5

# A program against the installed library by its pkg-config flags alone.
inc=$(sed -n 's/^includedir=\${prefix}/'"$(echo "$P" | sed 's/[\/&]/\\&/g')"'/p' "$P/lib/pkgconfig/dmm.pc")
gcc -std=c99 -I"$inc" -Iport/baremetal/models tests/cmake/example/main.c \
    port/baremetal/models/appendix_b_model.c -x c++ tests/cmake/example/muscle.cpp -x none \
    -L"$P/lib" -ldmm -lm -lstdc++ -o "$TMP/pc-example" 2>"$TMP/pc.log" && "$TMP/pc-example" >"$TMP/pc.out"
ok $? "a program built with dmm.pc's flags links and runs"

# The CLI's force at the same ticks, with the generated tables' fixed
# count and schedule (as tests/cross/test_firmware.sh): the reference value.
build=$1
hdr=port/baremetal/models/appendix_b_model.h
iters=$(sed -n 's/^#define APPENDIX_B_ITERATIONS \([0-9]*\)u$/\1/p' "$hdr")
sched=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$hdr")
"$build/dmm" run examples/appendix-b --set "iterations=$iters" --set "schedule=$sched" \
    -o "$TMP/cli.csv" 2>/dev/null
want=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "muscle_force") c = i }
    END { print $c }' "$TMP/cli.csv")
# same_float A B: the two decimal strings read as the same float32
same_float() {
    /usr/bin/python3 -c 'import struct, sys; f = lambda s: struct.pack("<f", float(s)); sys.exit(0 if f(sys.argv[1]) == f(sys.argv[2]) else 1)' "$1" "$2"
}

need cmake
if command -v cmake >/dev/null 2>&1; then
    for use in subdirectory package; do
        cmake -S tests/cmake/example -B "$TMP/cm-$use" -DDMM_SOURCE_DIR="$ROOT" -DDMM_USE=$use \
            -DCMAKE_PREFIX_PATH="$P" >"$TMP/cm-$use.log" 2>&1 &&
            cmake --build "$TMP/cm-$use" >>"$TMP/cm-$use.log" 2>&1 &&
            "$TMP/cm-$use/example" >"$TMP/cm-$use.out"
        rc=$?
        got=$(sed -n 's/^muscle_force //p' "$TMP/cm-$use.out" 2>/dev/null)
        [ $rc -eq 0 ] && [ -n "$want" ] && [ -n "$got" ] && same_float "$got" "$want"
        ok $? "CMake example by $use (C and C++ units): force $got N, the CLI's $want N (the same float)"
        [ $rc -eq 0 ] || sed 's/^/# /' "$TMP/cm-$use.log" | tail -8
    done
fi

if command -v arm-none-eabi-g++ >/dev/null 2>&1; then
    arm-none-eabi-g++ -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 \
        -fno-exceptions -fno-rtti -Iinclude -Iport/baremetal/models \
        -c tests/cmake/example/muscle.cpp -o "$TMP/muscle-m4.o" 2>"$TMP/cxx.log" &&
        arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 \
            -ffp-contract=off -Iinclude -Iport/baremetal/models --specs=nosys.specs \
            tests/cmake/example/main.c port/baremetal/models/appendix_b_model.c \
            "$TMP/muscle-m4.o" "$B/lib/cortex-m4f/libdmm.a" -lm -o "$TMP/example-m4.elf" \
            2>>"$TMP/cxx.log"
    ok $? "the C++ unit compiled by arm-none-eabi-g++ links with the M4F library"
    [ $? -eq 0 ] || sed 's/^/# /' "$TMP/cxx.log" | tail -5
fi
# The period check of docs/library.md: a 1 kHz firmware on the 25 ms tables fails to compile.
printf '%s\n' '#include "appendix_b_model.h"' '#if APPENDIX_B_DT_US != PERIOD_US' '#error period' \
    '#endif' 'int period_ok;' >"$TMP/period.c"
gcc -std=c99 -Iinclude -Iport/baremetal/models -DPERIOD_US=25000 -c "$TMP/period.c" -o "$TMP/p.o" 2>/dev/null &&
    ! gcc -std=c99 -Iinclude -Iport/baremetal/models -DPERIOD_US=1000 -c "$TMP/period.c" -o "$TMP/p.o" 2>/dev/null
ok $? "NAME_DT_US lets a firmware refuse tables made for another period (25 ms taken, 1 ms refused)"

if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    printf '%s\n' '#include "dmm_cycles.h"' '#include "dmm_tick.h"' \
        'uint32_t time_tick(dmm_tick *t, float a);' \
        'uint32_t time_tick(dmm_tick *t, float a)' \
        '{ uint32_t c0; (void)dmm_cycles_start(); c0 = dmm_cycles_now();' \
        '  (void)dmm_tick_step(t, a); return dmm_cycles_now() - c0; }' >"$TMP/cyc.c"
    for cpu in "cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16" "cortex-m7 -mfloat-abi=hard -mfpu=fpv5-sp-d16" \
               "cortex-m33 -mfloat-abi=hard -mfpu=fpv5-sp-d16" "cortex-m3"; do
        # shellcheck disable=SC2086
        arm-none-eabi-gcc -mcpu=$cpu -mthumb -std=c99 -Wall -Wextra -Wconversion -Werror \
            -Iinclude -Iport/baremetal -c "$TMP/cyc.c" -o "$TMP/cyc.o" 2>>"$TMP/cyc.log" || break
    done
    ok $? "port/baremetal/dmm_cycles.h (DWT cycle counter) compiles for Cortex-M3, M4F, M7, M33"
    [ $? -eq 0 ] || sed 's/^/# /' "$TMP/cyc.log" | tail -5
fi
finish
