#!/bin/sh
# docs/validation.md's generated tables and docs/figures/*.svg are what
# `make figures` makes with the current code: it is run in a copy of the
# tree (docs, examples, tools/validation.sh and experiments.sh; the binaries of BUILD_DIR)
# and every file it writes must equal the committed one byte for byte.  A
# change to the core's rounding fails here until `make figures` has been
# run and its output committed.  Prints TAP.
# usage: test_figures_current.sh BUILD_DIR
set -u
BUILD=$(cd "$1" && pwd)
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

T="$TMP/tree"
mkdir -p "$T/tools" "$T/build"
cp -r "$ROOT/docs" "$ROOT/examples" "$T/"
cp "$ROOT/tools/validation.sh" "$ROOT/tools/experiments.sh" "$T/tools/"
# the doc lists its commands with the default build directory
ln -s "$BUILD/dmm" "$T/build/dmm"
ln -s "$BUILD/dmm-mkmuscle" "$T/build/dmm-mkmuscle"
(cd "$T" && sh tools/validation.sh build) >"$TMP/log" 2>&1
rc=$?
ok $rc "make figures' script runs in a copy of the tree"
[ $rc -eq 0 ] || { tail -20 "$TMP/log" | sed 's/^/# /'; finish; }
for f in docs/validation.md docs/figures/*.svg; do
    cmp -s "$ROOT/$f" "$T/$f"
    r=$?
    ok $r "$f is what make figures writes now"
    [ $r -eq 0 ] || diff "$ROOT/$f" "$T/$f" | head -6 | cut -c1-160 | sed 's/^/# /'
done
for f in "$T"/docs/figures/*.svg; do
    [ -e "$ROOT/docs/figures/$(basename "$f")" ] || ok 1 "docs/figures/$(basename "$f") is committed"
done
finish
