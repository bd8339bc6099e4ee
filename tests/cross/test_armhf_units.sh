#!/bin/sh
# The numerical CMocka suites (tests/unit: those that need only core/ and
# dmm_test.c) built for a Cortex-A7 with hard float (armhf,
# -ffp-contract=off) and run under qemu-arm user mode.  Every test line is
# re-emitted as TAP, "armhf SUITE: NAME"; an xfail_* suite must fail each
# of its tests, as on the host.  A suite that crashes, times out or was not
# built is one "not ok".  usage: test_armhf_units.sh BUILD_DIR
# (built by `make cross-bins`; the list of expected suites is
# BUILD_DIR/cross/suites.list)
set -u
CROSS="$1/cross"
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

missing=""
for tool in qemu-arm arm-linux-gnueabihf-gcc; do
    command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
[ -e /usr/lib/arm-linux-gnueabihf/libcmocka.so.0 ] || missing="$missing libcmocka0:armhf"
if [ -n "$missing" ]; then
    ok 1 "armhf unit suites: missing tool:$missing (tools/install-deps.sh)"
    finish
fi
if [ ! -f "$CROSS/suites.list" ]; then
    ok 1 "armhf unit suites: $CROSS/suites.list not written (make cross-bins failed?)"
    finish
fi

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
while read -r name; do
    bin="$CROSS/tests/$name"
    if [ ! -x "$bin" ]; then
        ok 1 "armhf $name: not built (see the make output above)"
        continue
    fi
    CMOCKA_MESSAGE_OUTPUT=tap timeout 120 qemu-arm "$bin" >"$TMP/out" 2>&1
    rc=$?
    sed -n 's/^\(not ok\|ok\) [0-9]* - \(.*\)/\1 \2/p' "$TMP/out" >"$TMP/lines"
    seen=0
    suite_fails=0
    while read -r line; do
        seen=$((seen + 1))
        case "$line" in
        "not ok "*) res=1; test=${line#not ok } ;;
        *) res=0; test=${line#ok } ;;
        esac
        case "$name" in
        xfail_*)
            if [ "$res" -eq 1 ]; then ok 0 "armhf $name: $test fails, as it must"
            else ok 1 "armhf $name: $test passed but must fail"; fi ;;
        *)
            [ "$res" -eq 0 ] || suite_fails=1
            ok "$res" "armhf $name: $test" ;;
        esac
    done <"$TMP/lines"
    if [ "$seen" -eq 0 ]; then
        ok 1 "armhf $name: no test ran (status $rc)"
    elif [ "$rc" -ne 0 ] && [ "$suite_fails" -eq 0 ] && [ "${name#xfail_}" = "$name" ]; then
        ok 1 "armhf $name: exited with status $rc (crash or timeout)"
    fi
    if [ "$suite_fails" -ne 0 ] || { [ "$rc" -ne 0 ] && [ "${name#xfail_}" = "$name" ]; }; then
        sed -e '/^ok /d' -e 's/^/# /' "$TMP/out"
    fi
done <"$CROSS/suites.list"
[ "$n" -gt 0 ] || ok 1 "armhf unit suites: the list is empty"
finish
