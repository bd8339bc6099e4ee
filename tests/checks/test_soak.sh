#!/bin/sh
# A million ticks of appendix B at 1 kHz under random bounded activation
# (tests/checks/soak.c): no fault, no NaN, volume bounded, back at rest.
# Prints TAP.  usage: test_soak.sh BUILD_DIR
exec "$1/checks/soak" 1000000
