#!/bin/sh
# Every ```c block of docs/porting.md compiles for the Cortex-M4F with the
# project's warning set and -Werror (arm-none-eabi-gcc -fsyntax-only), so
# the integration examples keep up with the API.  Prints TAP.
# usage: test_porting_doc.sh BUILD_DIR
set -u
ROOT="$(dirname "$0")/../.."
DOC="$ROOT/docs/porting.md"
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    ok 1 "porting examples: missing tool arm-none-eabi-gcc (tools/install-deps.sh)"
    echo "1..$n"
    exit 1
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
awk -v dir="$TMP" '
    /^```c$/ { k++; f = sprintf("%s/block%d.c", dir, k); inblock = 1
               print NR + 1 > (dir "/block" k ".line"); next }
    /^```/ { inblock = 0; next }
    inblock { print > f }' "$DOC"
blocks=$(ls "$TMP"/block*.c 2>/dev/null | wc -l)
[ "$blocks" -ge 3 ]
ok $? "docs/porting.md has its C examples ($blocks blocks)"
for f in "$TMP"/block*.c; do
    [ -f "$f" ] || continue
    line=$(cat "${f%.c}.line")
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
        -ffp-contract=off -O2 -std=c99 -Wall -Wextra -Wdouble-promotion -Wconversion \
        -Wshadow -Wundef -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual \
        -Wno-unused-variable -Werror -fsyntax-only \
        -I"$ROOT/include" -I"$ROOT/port/baremetal/models" "$f" 2>"$TMP/err"
    r=$?
    ok $r "the C example at docs/porting.md line $line compiles for the M4F"
    [ $r -eq 0 ] || sed 's/^/# /' "$TMP/err"
done
echo "1..$n"
[ "$fails" -eq 0 ]
