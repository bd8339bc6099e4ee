#!/bin/sh
# Totals the counts of every configuration run by `make check`.
set -u
pass=0
fail=0
for f in "$1"/*.counts; do
    [ -f "$f" ] || continue
    read -r p q <"$f"
    pass=$((pass + p))
    fail=$((fail + q))
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
