#!/bin/sh
# Inputs that are not files (issue 14, docs/robustness.md): every file a
# tool reads - a model file, PARAMS.DAT, the activation file, a result CSV
# - must be a regular file.  A FIFO (which would block the tool for ever),
# a directory or a device is refused at once, before anything is read,
# with its path and what it is.  Each command runs under `timeout 10`.
# Prints TAP.  usage: test_hostile_inputs.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
GEN="$1/dmmgen"
need timeout

m=$(model good)
"$DMM" run "$m" -o "$TMP/r.csv" 2>/dev/null
mkdir -p "$TMP/gen"

# each MODEL FILE PATTERN: check, run, dmmgen and plot config refuse the
# model MODEL (whose FILE is not a regular file) with PATTERN.
each() {
    for cmd in check run dmmgen config; do
        rm -f "$TMP/out" "$TMP/gen/x_model.h"
        case $cmd in
        check) timeout 10 "$DMM" check "$1" ;;
        run) timeout 10 "$DMM" run "$1" -o "$TMP/out" ;;
        dmmgen) timeout 10 "$GEN" "$1" --name x -o "$TMP/gen" ;;
        config) timeout 10 "$DMM" plot config "$1" "$TMP/r.csv" -o "$TMP/out" ;;
        esac >"$TMP/stdout" 2>"$TMP/stderr"
        rc=$?
        out="$TMP/out"
        [ $cmd = dmmgen ] && out="$TMP/gen/x_model.h"
        judge $rc "$cmd refuses $2 as $(basename "$1")" "$3" "$out"
    done
}

m=$(model fifo-nodes); rm "$m/N2.DAT"; mkfifo "$m/N2.DAT"
each "$m" "a FIFO" 'N2\.DAT: is a FIFO, not a regular file'
m=$(model fifo-connect); rm "$m/CONNECT.DAT"; mkfifo "$m/CONNECT.DAT"
each "$m" "a FIFO" 'CONNECT\.DAT: is a FIFO, not a regular file'
m=$(model fifo-params); rm "$m/PARAMS.DAT"; mkfifo "$m/PARAMS.DAT"
each "$m" "a FIFO" 'PARAMS\.DAT: is a FIFO, not a regular file'
m=$(model fifo-act); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"; mkfifo "$m/act.txt"
each "$m" "a FIFO" 'act\.txt: is a FIFO, not a regular file'
m=$(model dir-support); rm "$m/SUPPORT.DAT"; mkdir "$m/SUPPORT.DAT"
each "$m" "a directory" 'SUPPORT\.DAT: is a directory, not a regular file'
m=$(model dev-act); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
ln -s /dev/zero "$m/act.txt"
each "$m" "a character device (a link to /dev/zero)" 'act\.txt: is a character device, not a regular file'

# result CSVs: dmm table, plot series, plot config
mkfifo "$TMP/fifo.csv"
mkdir "$TMP/dir.csv"
ln -s /dev/zero "$TMP/zero.csv"
for f in fifo.csv:FIFO dir.csv:directory zero.csv:'character device'; do
    file=${f%%:*}
    kind=${f#*:}
    for cmd in table series config; do
        rm -f "$TMP/fig.svg"
        case $cmd in
        table) timeout 10 "$DMM" table "$TMP/$file" ;;
        series) timeout 10 "$DMM" plot series "$TMP/$file" --node 3 -o "$TMP/fig.svg" ;;
        config) timeout 10 "$DMM" plot config "$BASE" "$TMP/$file" -o "$TMP/fig.svg" ;;
        esac >"$TMP/stdout" 2>"$TMP/stderr"
        judge $? "$cmd refuses a $kind as its result CSV" "$file: is an? $kind, not a regular file" \
            "$TMP/fig.svg"
    done
done

finish
