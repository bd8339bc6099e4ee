#!/bin/sh
# Interrupted runs (issue 14, docs/robustness.md): a signal that ends a tool
# while it writes an output - SIGINT, SIGTERM, SIGHUP sent to a long
# `dmm run`, SIGXFSZ when a write goes past the file size limit (ulimit
# -f) in every writer - leaves neither the output nor its temporary, and
# the tool dies of that signal (exit status 128 + its number).  Prints TAP.
# usage: test_hostile_signals.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
GEN="$1/dmmgen"
MK="$1/dmm-mkmuscle"
need perl

m=$(model m)
"$DMM" run "$m" -o "$TMP/r.csv" 2>/dev/null
long=$(model long)
printf 'dt = 0.001\nduration = 1000\n' >"$long/PARAMS.DAT" # minutes of steps

# clean LABEL RC WANT GLOB...: the tool ended with status WANT, and no path
# matches any GLOB (the output, its temporaries).
clean() {
    what=$1 rc=$2 want=$3
    shift 3
    why=""
    [ "$rc" -eq "$want" ] || why="exit status $rc, expected $want"
    for g in "$@"; do
        # shellcheck disable=SC2086
        left=$(ls -d $g 2>/dev/null | tr '\n' ' ')
        [ -n "$left" ] && why="$why; left behind: $left"
    done
    verdict "$what" "$why"
}

signum() { # the number of signal $1 (INT, XFSZ, ...) on this system
    perl -MConfig -e '@n = split " ", $Config{sig_name};
        for (0 .. $#n) { print $_ if $n[$_] eq $ARGV[0] }' "$1"
}

# A background job of a script ignores SIGINT and SIGQUIT (POSIX); the
# tool must see them as from a terminal: perl puts them back to default.
for sig in INT TERM HUP; do
    out="$TMP/long-$sig.csv"
    perl -e '$SIG{INT} = $SIG{QUIT} = "DEFAULT"; exec @ARGV or die "exec: $!"' \
        "$DMM" run "$long" -o "$out" 2>"$TMP/stderr" &
    pid=$!
    k=0
    while [ $k -lt 200 ] && ! ls "$out".tmp.* >/dev/null 2>&1; do
        sleep 0.05
        k=$((k + 1))
    done
    kill -"$sig" $pid
    wait $pid
    rc=$?
    clean "SIG$sig during dmm run -o FILE: no output, no temporary, dies of SIG$sig" \
        $rc $((128 + $(signum "$sig"))) "$out" "$out.tmp.*"
done

# SIGXFSZ (25 on Linux): the first write past `ulimit -f 1` (512 bytes).
xfsz=$(signum XFSZ)
limited() {
    (ulimit -f 1 && exec "$@") >/dev/null 2>&1
}
limited "$DMM" run "$m" -o "$TMP/x.csv"
clean "SIGXFSZ in dmm run -o FILE: no output, no temporary" $? $((128 + xfsz)) \
    "$TMP/x.csv" "$TMP/x.csv.tmp.*"
limited "$DMM" plot series "$TMP/r.csv" --node 3 -o "$TMP/s.svg"
clean "SIGXFSZ in dmm plot series: no figure, no temporary" $? $((128 + xfsz)) \
    "$TMP/s.svg" "$TMP/s.svg.tmp.*"
limited "$DMM" plot config "$m" "$TMP/r.csv" -o "$TMP/c.svg"
clean "SIGXFSZ in dmm plot config: no figure, no temporary" $? $((128 + xfsz)) \
    "$TMP/c.svg" "$TMP/c.svg.tmp.*"
mkdir -p "$TMP/gen"
limited "$GEN" "$m" --name x -o "$TMP/gen"
clean "SIGXFSZ in dmmgen: neither file, no temporary" $? $((128 + xfsz)) "$TMP/gen/x_model.*"
limited "$MK" --panels 40 --sheath-length 40 --fibre-length 12 --pennation 25 --depth 10 \
    -o "$TMP/mk"
clean "SIGXFSZ in dmm-mkmuscle: no model directory, no temporary directory" $? \
    $((128 + xfsz)) "$TMP/mk" "$TMP/mk.tmp.*"

finish
