#!/bin/sh
# The benchmarks' host half (tools/bench/bench_host) on the appendix-B
# panel and a tendon model: both solvers, ours and the thesis's (finite-
# difference Jacobian without the constraint Hessian, every DOF, dense LU),
# reach the converged trajectory within 1e-4 at some fixed count, ours
# (the exact Jacobian) with no more iterations than the thesis's, and one
# iteration is further from it than that count; on appendix B the default
# count is enough (docs/benchmarks.md).  Prints TAP.  usage: test_bench.sh BUILD_DIR
set -u
BH="$1/bench/bench_host"
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

kv() { awk -v k="$2" '$1 == k { print $2 }' "$1"; }
within() { awk -v x="$1" -v t="$2" 'BEGIN { exit !(x != "" && x + 0 <= t + 0) }'; }

for m in examples/appendix-b tests/models/trap3-tendon-wilson; do
    name=$(basename "$m")
    "$BH" "$ROOT/$m" --set duration=0.4 >"$TMP/$name" 2>"$TMP/$name.err"
    ok $? "bench_host runs on $m"
    kb=$(kv "$TMP/$name" k_base)
    ko=$(kv "$TMP/$name" k_ours)
    [ -n "$kb" ] && [ "$kb" -ge 1 ] && within "$(kv "$TMP/$name" "dev_base_$kb")" 1e-4
    ok $? "$name: the thesis's solver is within 1e-4 of the converged run at K = ${kb:-?}"
    [ -n "$ko" ] && [ "$ko" -ge 1 ] && [ -n "$kb" ] && [ "$ko" -le "$kb" ] &&
        within "$(kv "$TMP/$name" "dev_ours_$ko")" 1e-4
    ok $? "$name: ours is within 1e-4 at K = ${ko:-?}, no more than the thesis's ${kb:-?}"
    awk '$1 == "dev_ours_1" { d1 = $2 } $1 == "k_ours" { k = $2 } $1 == ("dev_ours_" k) { dk = $2 }
         END { exit !(k > 1 && d1 > dk) }' "$TMP/$name" "$TMP/$name"
    ok $? "$name: one iteration is further from the converged run than K = $ko"
done
within "$(kv "$TMP/appendix-b" dev_ours_default)" 1e-4
ok $? "appendix-b: ours is within 1e-4 at the default count ($(kv "$TMP/appendix-b" dev_ours_default))"
finish
