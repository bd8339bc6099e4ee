#!/bin/sh
# Static analysis of core/ and port/ (and tools/): cppcheck and clang-tidy
# must both be clean.  Prints TAP.  usage: test_lint.sh BUILD_DIR
set -u
ROOT="$(dirname "$0")/../.."
cd "$ROOT" || exit 1
# shellcheck source=tests/tap.sh
. tests/tap.sh
INC="-Iinclude -Icore -Iport/common -Iport/baremetal -Iport/baremetal/models -Iport/host"
SRC_CORE="core/*.c port/baremetal/*.c port/baremetal/models/*.c port/common/*.c"
SRC_HOST="port/host/*.c tools/*.c"

out=$(cppcheck --enable=warning,style,performance,portability --std=c99 \
    --error-exitcode=1 --inline-suppr --quiet -D__GNUC__ $INC core port tools 2>&1)
rc=$?
ok $rc "cppcheck (warning, style, performance, portability) on core/, port/, tools/"
[ $rc -eq 0 ] || echo "$out" | sed 's/^/# /'

# The checks: bugs, CERT, the static analyser, misc, performance,
# portability.  Left out: easily-swappable-parameters (style),
# cert-err33-c (unchecked printf returns in host messages),
# misc-unused-parameters, and implicit-widening-of-multiplication-result
# (index products are bounded by the capacities, far below 2^32).
CHECKS='-*,bugprone-*,cert-*,clang-analyzer-*,misc-*,performance-*,portability-*,-bugprone-easily-swappable-parameters,-cert-err33-c,-misc-unused-parameters,-bugprone-implicit-widening-of-multiplication-result'
# shellcheck disable=SC2086
out=$(clang-tidy --quiet --warnings-as-errors='*' --checks="$CHECKS" $SRC_CORE -- -std=c99 $INC 2>&1)
rc=$?
ok $rc "clang-tidy on the core, the tick API and the shared CSV code"
[ $rc -eq 0 ] || echo "$out" | grep -E 'warning|error' | sed 's/^/# /'
# shellcheck disable=SC2086
out=$(clang-tidy --quiet --warnings-as-errors='*' --checks="$CHECKS" $SRC_HOST -- -std=c99 \
    -D_POSIX_C_SOURCE=200809L $INC 2>&1)
rc=$?
ok $rc "clang-tidy on the host CLI and tools"
[ $rc -eq 0 ] || echo "$out" | grep -E 'warning|error' | sed 's/^/# /'

finish
