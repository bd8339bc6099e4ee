#!/bin/sh
# Installs the Debian packages the test suites need, when they are missing.
# A fresh Debian 12 machine has gcc and make; everything else comes from here.
# Runs apt-get as root (directly, or through sudo when not root).
set -eu

# libexpat1-dev: the XML parser of dmm-osim, the OpenSim importer (built only
# where expat.h is found, so `make` and `make demo` do not need it).
PKGS="libcmocka-dev libexpat1-dev python3 python3-numpy valgrind cppcheck clang clang-tidy cmake \
libclang-rt-14-dev qemu-user qemu-system-arm gcc-arm-none-eabi \
libnewlib-arm-none-eabi gcc-arm-linux-gnueabihf libc6-dev-armhf-cross"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
# Multiarch CMocka for the armhf cross tests (QEMU user mode).
armhf_cmocka=0
if ! dpkg-query -W -f='${Status}\n' libcmocka-dev:armhf 2>/dev/null | grep -q "install ok installed"; then
    armhf_cmocka=1
fi

if [ -z "$missing" ] && [ "$armhf_cmocka" = 0 ]; then
    exit 0
fi

if [ "$(id -u)" = 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
else
    echo "install-deps: missing packages:$missing; run as root to install them" >&2
    exit 1
fi

echo "install-deps: installing:$missing$( [ "$armhf_cmocka" = 1 ] && echo ' libcmocka-dev:armhf')" >&2
export DEBIAN_FRONTEND=noninteractive
if [ "$armhf_cmocka" = 1 ]; then
    $SUDO dpkg --add-architecture armhf
fi
$SUDO apt-get update -q >&2
# shellcheck disable=SC2086
$SUDO apt-get install -y -q --no-install-recommends $missing \
    $( [ "$armhf_cmocka" = 1 ] && echo libcmocka-dev:armhf libcmocka0:armhf ) >&2
