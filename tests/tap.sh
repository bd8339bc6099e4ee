# tests/tap.sh - TAP output for the shell suites, sourced by them:
#   ok STATUS "what was checked"   prints "ok N - ..." or "not ok N - ..."
#   finish                         prints the plan "1..N" and exits
#                                  non-zero if any check failed
#   need TOOL...                   one failed check and finish when a tool
#                                  is missing
# (tests/run-suites.sh counts the ok and not ok lines.)
n=0
fails=0
ok() {
    n=$((n + 1))
    if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; fails=$((fails + 1)); fi
}
finish() {
    echo "1..$n"
    [ "$fails" -eq 0 ]
    exit
}
need() {
    for t in "$@"; do
        if ! command -v "$t" >/dev/null 2>&1; then
            ok 1 "missing tool: $t (make deps installs it)"
            finish
        fi
    done
}
