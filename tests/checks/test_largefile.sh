#!/bin/sh
# 32-bit hosts (issue 14, docs/robustness.md): the host code (port/host,
# tools) is built for armhf with the Makefile's own flags
# (HOST_CFLAGS), and must call the 64-bit file interfaces (readdir64,
# stat64, open64, ...): without large-file support, readdir fails with
# EOVERFLOW on a file system with 64-bit inode numbers and existing model
# files were reported missing.  Prints TAP.  usage: test_largefile.sh BUILD_DIR
set -u
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=tests/tap.sh
. "$ROOT/tests/tap.sh"
need arm-linux-gnueabihf-gcc arm-linux-gnueabihf-nm
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
OBJS=$(cd "$ROOT" && ls port/host/*.c tools/*.c | sed 's/\.c$/.o/')
targets=""
for o in $OBJS; do
    targets="$targets $TMP/b32/obj/$o"
done
# shellcheck disable=SC2086
env -u MAKEFLAGS -u MAKELEVEL make -C "$ROOT" --no-print-directory BUILD="$TMP/b32" \
    CC=arm-linux-gnueabihf-gcc $targets >"$TMP/log" 2>&1
rc=$?
bad=""
for o in $OBJS; do
    calls=$(arm-linux-gnueabihf-nm -u "$TMP/b32/obj/$o" 2>/dev/null | awk '{ print $2 }' |
        grep -Ex 'readdir|stat|fstat|lstat|open|fopen|mkstemp|tmpfile|fseeko|ftello|lseek' |
        tr '\n' ' ')
    [ -n "$calls" ] && bad="$bad $(basename "$o"): $calls;"
done
[ $rc -eq 0 ] && [ -z "$bad" ]
ok $? "port/host and tools, built for armhf with HOST_CFLAGS (-Werror), call no 32-bit file interface${bad:+ (they do:$bad)}"
[ $rc -eq 0 ] || sed 's/^/# /' "$TMP/log" | tail -20
arm-linux-gnueabihf-nm -u "$TMP/b32/obj/port/host/dmm_text.o" 2>/dev/null | grep -qw readdir64
ok $? "armhf dmm_text.o reads the model directory with readdir64"
finish
