#!/bin/sh
# docs/firmware-size.md's table is what `make size` reports for the
# firmware just built: every row's six numbers (text, rodata, data, bss,
# flash, RAM), the instance's RAM and the tick's stack bound.  A change to
# the core's code size fails here until the doc says so.  Prints TAP.
# usage: test_size_doc.sh BUILD_DIR
set -u
FW="$1/firmware"
ROOT="$(dirname "$0")/../.."
DOC="$ROOT/docs/firmware-size.md"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

need arm-none-eabi-nm arm-none-eabi-size
if [ ! -f "$FW/dmm-appendix-b.elf" ]; then
    ok 1 "size doc: $FW/dmm-appendix-b.elf not built (make firmware)"
    finish
fi
sh "$ROOT/tools/firmware-size.sh" "$FW" >"$TMP/size" 2>"$TMP/err"
ok $? "tools/firmware-size.sh reports on the firmware"

# report LABEL: the six numbers of the report's row starting with LABEL
report() { grep "^  $1" "$TMP/size" | head -1 | awk '{ print $(NF-5), $(NF-4), $(NF-3), $(NF-2), $(NF-1), $NF }'; }
# doc LABEL: the six numbers of the doc table's row whose first cell has LABEL
doc() { grep "^| [*]*$1" "$DOC" | head -1 | tr -d '*' | awk -F'|' '{ print $3, $4, $5, $6, $7, $8 }' | tr -s ' ' | sed 's/^ //; s/ $//'; }

# each pair: the report's label @ the doc's
for row in "core/@core/" "appendix-B model@appendix-B model" "= core + model@core + model" \
    "tick API@tick API" "app: main@app:" "newlib@newlib" "whole image@whole image"; do
    r=$(report "${row%%@*}")
    d=$(doc "${row#*@}")
    [ -n "$r" ] && [ "$r" = "$d" ]
    ok $? "firmware-size.md row '${row#*@}': $d (make size: $r)"
done
ram=$(sed -n 's/^Instance + workspace (RAM, static in main.c): \([0-9]*\) bytes$/\1/p' "$TMP/size")
[ -n "$ram" ] && grep -q "^| \*\*total\*\* | | \*\*$ram\*\* |" "$DOC"
ok $? "firmware-size.md: the instance's RAM, $ram bytes"
stack=$(sed -n 's/^stack-depth dmm_tick_step: \([0-9]*\) bytes$/\1/p' "$TMP/size")
[ -n "$stack" ] && grep -q "The worst-case depth of \`dmm_tick_step\` is \*\*$stack bytes\*\*" "$DOC"
ok $? "firmware-size.md: the tick's stack bound, $stack bytes"
finish
