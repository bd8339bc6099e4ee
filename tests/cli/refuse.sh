# tests/cli/refuse.sh - what the suites of refusals share, sourced by them
# after tests/tap.sh with BUILD_DIR as $1:
#   DMM, BASE (examples/appendix-b), TMP (removed at exit)
#   model NAME                    a fresh copy of BASE in $TMP/NAME, short run
#   judge RC LABEL PATTERN FILE   the command just run was refused properly
#   refuse NAME PATTERN [ARGS]    dmm run and dmm check refuse $TMP/NAME
#   snap PATH                     what PATH is (type, inode, size, time, mode)
#   kept RC LABEL PATTERN PATH SNAP  refused properly, PATH as it was
DMM="$1/dmm"
BASE="$(dirname "$0")/../../examples/appendix-b"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# fresh copy of the appendix-B model in $TMP/$1, without PARAMS.DAT's run
# length (short runs keep the suites fast)
model() {
    rm -rf "${TMP:?}/$1"
    mkdir -p "$TMP/$1"
    cp "$BASE"/* "$TMP/$1/"
    printf 'dt = 0.025\nduration = 0.1\n' >"$TMP/$1/PARAMS.DAT"
    echo "$TMP/$1"
}

# verdict LABEL WHY: one TAP line; WHY empty means ok.
verdict() {
    n=$((n + 1))
    if [ -z "$2" ]; then
        echo "ok $n - $1"
    else
        echo "not ok $n - $1: $2"
        sed 's/^/# stderr: /' "$TMP/stderr"
        fails=$((fails + 1))
    fi
}

# refused RC PATTERN: why the command just run (exit status RC, streams in
# $TMP/stdout and $TMP/stderr) is not a proper refusal: exit 2, PATTERN (an
# extended regex) on stderr, nothing on stdout.
refused() {
    why=""
    [ "$1" -eq 2 ] || why="exit status $1, expected 2"
    grep -Eq -- "$2" "$TMP/stderr" || why="$why; stderr does not match /$2/"
    [ -s "$TMP/stdout" ] && why="$why; stdout not empty"
    printf '%s' "$why"
}

# judge RC LABEL PATTERN FILE: a refusal that leaves FILE, the output it
# was asked for, unwritten, temporary included.
judge() {
    why=$(refused "$1" "$3")
    [ -e "$4" ] && why="$why; output file written"
    ls "$4".tmp* >/dev/null 2>&1 && why="$why; temporary file left"
    verdict "$2" "$why"
}

# refuse NAME PATTERN [extra dmm args...]: the model in $TMP/NAME must be
# refused with a message matching the extended regex PATTERN.
refuse() {
    name=$1
    pattern=$2
    shift 2
    for cmd in run check; do
        out="$TMP/$name.out.csv"
        rm -f "$out"
        if [ "$cmd" = run ]; then
            "$DMM" run "$TMP/$name" -o "$out" "$@" >"$TMP/stdout" 2>"$TMP/stderr"
        else
            "$DMM" check "$TMP/$name" "$@" >"$TMP/stdout" 2>"$TMP/stderr"
        fi
        judge $? "$cmd refuses $name" "$pattern" "$out"
    done
}

snap() {
    stat -c '%F %i %s %Y %a' "$1" 2>/dev/null
}

# kept RC LABEL PATTERN PATH SNAP: a refusal that left PATH as SNAP (taken
# before) says, with no temporary beside it.
kept() {
    why=$(refused "$1" "$3")
    [ "$(snap "$4")" = "$5" ] || why="$why; $4 changed ($5 -> $(snap "$4"))"
    ls "$4".tmp* >/dev/null 2>&1 && why="$why; temporary file left"
    verdict "$2" "$why"
}
