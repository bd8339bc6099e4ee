#!/bin/sh
# The host programs under valgrind memcheck on the examples: no invalid
# access, no uninitialised value used, no leak.  Prints TAP.
# usage: test_valgrind.sh BUILD_DIR
set -u
B="$1"
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
VG="valgrind --quiet --error-exitcode=99 --leak-check=full --show-leak-kinds=all \
    --errors-for-leak-kinds=all --track-origins=yes"

check() { # expected-exit-status description command...
    want=$1
    what=$2
    shift 2
    n=$((n + 1))
    # shellcheck disable=SC2086
    $VG "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    if [ $rc -eq "$want" ] && ! grep -q '==[0-9]*==' "$TMP/err"; then
        echo "ok $n - valgrind clean: $what"
    else
        echo "not ok $n - valgrind clean: $what (exit $rc)"
        sed 's/^/# /' "$TMP/err" | head -40
        fails=$((fails + 1))
    fi
}

check 0 "dmm run appendix-b" "$B/dmm" run "$ROOT/examples/appendix-b" -o "$TMP/a.csv"
check 0 "dmm run --format sto to stdout" "$B/dmm" run "$ROOT/examples/appendix-b" --format sto
check 0 "dmm run a 4-panel muscle with a tendon" "$B/dmm" run "$ROOT/examples/thesis-8.2-4panels" -o "$TMP/b.csv"
check 0 "dmm run an activation file, CRLF" "$B/dmm" run "$ROOT/tests/models/crlf-actfile" -o "$TMP/c.csv"
check 0 "dmm check" "$B/dmm" check "$ROOT/examples/thesis-8.3-gastrocnemius"
check 2 "dmm run refusing a bad model" "$B/dmm" run "$ROOT/examples/appendix-b" --set dt=-1 -o "$TMP/d.csv"
check 0 "dmm table" "$B/dmm" table "$TMP/a.csv" --node 3
check 0 "dmm plot series" "$B/dmm" plot series "$TMP/a.csv" --node 3 -o "$TMP/p.svg"
check 0 "dmm plot config" "$B/dmm" plot config "$ROOT/examples/appendix-b" "$TMP/a.csv" -o "$TMP/q.svg"
check 0 "dmmgen" "$B/dmmgen" "$ROOT/examples/appendix-b" --name appendix_b -o "$TMP"
check 0 "dmm-mkmuscle" "$B/dmm-mkmuscle" --panels 4 --sheath-length 40 --fibre-length 12 \
    --pennation 25 --depth 10 -o "$TMP/mk"
check 0 "dmm run --format sto --units si with max_isometric_force" "$B/dmm" run \
    "$ROOT/examples/thesis-8.2-4panels" --format sto --units si \
    --set max_isometric_force=100 -o "$TMP/si.sto"
if [ -x "$B/dmm-osim" ]; then
    check 0 "dmm-osim --dry-run (libexpat)" "$B/dmm-osim" "$ROOT/tests/osim/leg.osim" \
        --muscle gasmed_r -o "$TMP/osim" --dry-run
    check 2 "dmm-osim refusing path wrapping" "$B/dmm-osim" "$ROOT/tests/osim/leg.osim" \
        --muscle semiten_r -o "$TMP/osim"
    check 2 "dmm-osim refusing malformed XML" "$B/dmm-osim" "$ROOT/tests/osim/malformed.osim" \
        --muscle soleus_r -o "$TMP/osim"
fi

finish
