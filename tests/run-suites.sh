#!/bin/sh
# Runs test suites and records how many tests passed and failed.
# usage: run-suites.sh BUILD RESULTS_DIR suite...
#   a suite is a CMocka binary (run with TAP output), an xfail_* binary
#   (a test that must fail: it passes when it fails), or a tests/cli/*.sh
#   script that prints TAP and takes BUILD as its argument.
# Each suite's "ok" and "not ok" lines are counted; a suite that exits
# non-zero without a "not ok" line (a crash) counts as one failure.
set -u
build=$1
results=$2
shift 2
mkdir -p "$results"
tag=$(printf '%s' "$build" | tr '/' '_')
pass=0
fail=0
for s in "$@"; do
    name=$(basename "$s")
    case "$s" in
    *.sh) out=$(sh "$s" "$build" 2>&1) ;;
    *) out=$(CMOCKA_MESSAGE_OUTPUT=tap "$s" 2>&1) ;;
    esac
    rc=$?
    p=$(printf '%s\n' "$out" | grep -c '^ok ')
    f=$(printf '%s\n' "$out" | grep -c '^not ok ')
    case "$name" in
    xfail_*)
        # must fail: every test in it is expected to report "not ok"
        if [ "$rc" -ne 0 ] && [ "$f" -gt 0 ] && [ "$p" -eq 0 ]; then
            p=$f; f=0
        else
            printf '%s\n' "$out"
            p=0; f=1
        fi
        ;;
    *)
        if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
            f=1
        fi
        if [ "$f" -gt 0 ]; then
            printf '%s\n' "$out" | grep -v '^ok '
        fi
        ;;
    esac
    printf '%-28s %4d passed, %d failed  (%s)\n' "$name" "$p" "$f" "$build"
    pass=$((pass + p))
    fail=$((fail + f))
done
echo "$pass $fail" >"$results/$tag.counts"
