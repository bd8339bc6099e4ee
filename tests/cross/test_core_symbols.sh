#!/bin/sh
# The core built for the Cortex-M4F (BUILD_DIR/firmware/libdmm-core.a) is
# freestanding and single precision: the only symbols it needs from
# outside are sqrtf, expf, memset and memcpy; it calls no __aeabi double
# helper (on FPv4-SP every double operation would be one); and it has no
# mutable global or static data (.data/.bss).  Prints TAP.
# usage: test_core_symbols.sh BUILD_DIR
set -u
LIB="$1/firmware/libdmm-core.a"
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

need arm-none-eabi-nm arm-none-eabi-size
if [ ! -f "$LIB" ]; then
    ok 1 "core symbols: $LIB not built (make firmware)"
    finish
fi

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# Undefined in some member and defined in none: what the core imports.
arm-none-eabi-nm -u "$LIB" | awk 'NF == 2 && $1 == "U" { print $2 }' | sort -u >"$TMP/undef"
arm-none-eabi-nm --defined-only "$LIB" | awk 'NF == 3 { print $3 }' | sort -u >"$TMP/def"
comm -23 "$TMP/undef" "$TMP/def" >"$TMP/imports"
printf '%s\n' expf memcpy memset sqrtf >"$TMP/allowed"
extra=$(comm -23 "$TMP/imports" "$TMP/allowed" | tr '\n' ' ')
[ -z "$extra" ]
ok $? "core imports only sqrtf, expf, memset, memcpy (imports: $(tr '\n' ' ' <"$TMP/imports"))"
[ -z "$extra" ] || echo "# not allowed: $extra"

# __aeabi_dadd, __aeabi_dmul, ... and the conversions __aeabi_f2d, __aeabi_i2d, ...
dbl=$(grep -E '^__aeabi_(d|[a-z0-9]+2d$)' "$TMP/undef" | tr '\n' ' ')
[ -z "$dbl" ]
ok $? "core calls no double-precision helper (__aeabi_d*, __aeabi_*2d)"
[ -z "$dbl" ] || echo "# double helpers: $dbl"

arm-none-eabi-size -t "$LIB" | awk '$NF == "(TOTALS)" { exit !($2 == 0 && $3 == 0) }'
r=$?
ok $r "core has no .data or .bss (no mutable global state)"
[ $r -eq 0 ] || arm-none-eabi-size "$LIB" | sed 's/^/# /'
finish
