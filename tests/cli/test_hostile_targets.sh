#!/bin/sh
# Output targets (issue 14, docs/robustness.md): every file the tools write
# obeys one rule.  Only a regular file, a path that does not exist, or -
# (standard output) is a target: a FIFO, a symbolic link, a character
# device or a directory is refused and left as it was, and so is any file
# the run has read (a model file, the activation file, the result CSV a
# figure is drawn from), whatever path or hard link names it.  The result
# gets the mode a new file would get, or keeps the mode of the file it
# replaces.  Prints TAP.  usage: test_hostile_targets.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"
GEN="$1/dmmgen"
MK="$1/dmm-mkmuscle"

m=$(model m)
"$DMM" run "$m" -o "$TMP/r.csv" 2>/dev/null
mkdir -p "$TMP/gen"

# write KIND TARGET: the writer KIND asked to write TARGET (stdout and
# stderr in $TMP/stdout, $TMP/stderr).
write() {
    case $1 in
    run) "$DMM" run "$m" -o "$2" ;;
    series) "$DMM" plot series "$TMP/r.csv" --node 3 -o "$2" ;;
    config) "$DMM" plot config "$m" "$TMP/r.csv" -o "$2" ;;
    dmmgen) "$GEN" "$m" --name x -o "$(dirname "$2")" ;;
    esac >"$TMP/stdout" 2>"$TMP/stderr"
}

# target KIND WHAT PATTERN PATH: KIND refuses PATH (prepared by the caller)
# with PATTERN, and PATH is left as it was.
target() {
    before=$(snap "$4")
    write "$1" "$4"
    kept $? "$1 -o $2: refused, left as it was" "$3" "$4" "$before"
}

# ------------------------------------------------------ not regular files
for w in run series config dmmgen; do
    t="$TMP/gen/x_model.c"
    [ "$w" = dmmgen ] || t="$TMP/out-$w"
    rm -rf "$t"; mkfifo "$t"
    target $w "a FIFO" 'is a FIFO; an output replaces only a regular file' "$t"
    rm -rf "$t"; echo keep >"$TMP/pointee"; ln -s "$TMP/pointee" "$t"
    target $w "a symbolic link" 'is a symbolic link; an output replaces only a regular file' "$t"
    rm -rf "$t"; mkdir "$t"
    target $w "a directory" 'is a directory; an output replaces only a regular file' "$t"
    rm -rf "$t"
    if mknod "$t" c 1 3 2>/dev/null; then # a /dev/null of our own: never the real one
        target $w "a character device" 'is a character device; an output replaces only' "$t"
    else
        ok 0 "# SKIP $w -o a character device: mknod needs root"
    fi
    rm -rf "$t"
done

# ----------------------------------------------------------------- inputs
target run "a model file" "N2\.DAT: is an input of this run" "$m/N2.DAT"
ln "$m/CONNECT.DAT" "$TMP/hardlink.csv"
target run "a hard link to a model file" "hardlink\.csv: is an input of this run \(.*CONNECT\.DAT\)" "$TMP/hardlink.csv"
a=$(model act); printf 'activation_file = act.txt\n' >>"$a/PARAMS.DAT"; printf '0 0\n1 1\n' >"$a/act.txt"
before=$(snap "$a/act.txt")
"$DMM" run "$a" -o "$a/act.txt" >"$TMP/stdout" 2>"$TMP/stderr"
kept $? "run -o its own activation file: refused" 'act\.txt: is an input of this run' "$a/act.txt" "$before"
target series "its own result CSV" 'r\.csv: is an input of this run' "$TMP/r.csv"
target config "its own result CSV" 'r\.csv: is an input of this run' "$TMP/r.csv"
target config "a model file" 'PANEL\.DAT: is an input of this run' "$m/PANEL.DAT"
g=$(model gen-act); printf 'activation_file = x_model.c\n' >>"$g/PARAMS.DAT"; printf '0 0\n1 1\n' >"$g/x_model.c"
before=$(snap "$g/x_model.c")
"$GEN" "$g" --name x -o "$g" >"$TMP/stdout" 2>"$TMP/stderr"
kept $? "dmmgen -o the model's directory whose activation file is NAME_model.c: refused" \
    'x_model\.c: is an input of this run' "$g/x_model.c" "$before"
[ ! -e "$g/x_model.h" ]
ok $? "dmmgen refusing the .c writes no .h either"

# ------------------------------------------------------------ other names
rm -f "$TMP/-"
dmm_abs="$(cd "$(dirname "$DMM")" && pwd)/dmm"
(cd "$TMP" && "$dmm_abs" plot series r.csv --node 3 -o - >"$TMP/fig" 2>"$TMP/stderr")
rc=$?
[ $rc -eq 0 ] && grep -q '^<svg' "$TMP/fig" && [ ! -e "$TMP/-" ]
ok $? "plot -o - writes the figure on standard output (no file named '-')"
"$DMM" run "$m" -o '' >"$TMP/stdout" 2>"$TMP/stderr"
verdict "run -o '': refused as an empty file name" "$(refused $? "-o '': an empty file name")"
(cd "$TMP" && "$(dirname "$dmm_abs")/dmm-mkmuscle" --sheath-length 40 --fibre-length 12 \
    --pennation 25 --depth 10 -o - >"$TMP/stdout" 2>"$TMP/stderr")
rc=$?
why=$(refused $rc "-o '-': a model is a directory")
[ -e "$TMP/-" ] && why="$why; a directory '-' was made"
verdict "dmm-mkmuscle -o -: refused, a model is a directory" "$why"

# ------------------------------------------------------------------ modes
# mode WHAT WANT FILE: FILE's permission bits are WANT
mode() {
    got=$(stat -c '%a' "$3" 2>/dev/null)
    [ "$got" = "$2" ]
    ok $? "$1: mode $2 (got ${got:-no file})"
}
(umask 027 && "$DMM" run "$m" -o "$TMP/new.csv" 2>/dev/null)
mode "run -o a new file under umask 027" 640 "$TMP/new.csv"
chmod 604 "$TMP/new.csv"
(umask 077 && "$DMM" run "$m" -o "$TMP/new.csv" 2>/dev/null)
mode "run -o an existing file of mode 604 (kept, whatever the umask)" 604 "$TMP/new.csv"
(umask 027 && "$DMM" plot series "$TMP/r.csv" --node 3 -o "$TMP/new.svg" 2>/dev/null)
mode "plot -o a new file under umask 027" 640 "$TMP/new.svg"
chmod 664 "$TMP/new.svg"
(umask 077 && "$DMM" plot config "$m" "$TMP/r.csv" -o "$TMP/new.svg" 2>/dev/null)
mode "plot -o an existing file of mode 664 (kept)" 664 "$TMP/new.svg"
rm -rf "$TMP/gm" && mkdir "$TMP/gm"
(umask 027 && "$GEN" "$m" --name x -o "$TMP/gm" 2>/dev/null)
mode "dmmgen, a new .h under umask 027" 640 "$TMP/gm/x_model.h"
(umask 027 && "$MK" --sheath-length 40 --fibre-length 12 --pennation 25 --depth 10 \
    -o "$TMP/mk" >/dev/null 2>&1)
mode "dmm-mkmuscle -o a new directory under umask 027" 750 "$TMP/mk"
chmod 755 "$TMP/mk"
(umask 077 && "$MK" --sheath-length 40 --fibre-length 12 --pennation 25 --depth 10 \
    -o "$TMP/mk" >/dev/null 2>&1)
mode "dmm-mkmuscle -o an existing model directory of mode 755 (kept)" 755 "$TMP/mk"

finish
