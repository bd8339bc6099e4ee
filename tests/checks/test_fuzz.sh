#!/bin/sh
# Bounded libFuzzer runs (tests/fuzz, built with ASan and UBSan), from the
# seed corpora, with no crash, hang, leak or sanitizer report: the model
# reader with all its files (RUNS executions), and for FUZZ_SECONDS each
# PARAMS.DAT alone, the activation file alone, the result CSVs read by
# dmm table and dmm plot, and the input files in time; then every saved regression input once.  Prints
# TAP.  usage: test_fuzz.sh BUILD_DIR [RUNS [FUZZ_SECONDS]]
set -u
RUNS=${2:-${FUZZ_RUNS:-30000}}
SECONDS_EACH=${3:-${FUZZ_SECONDS:-8}}
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# fuzz TARGET CORPUS BOUND WHAT: one bounded run of fuzz_TARGET from a copy
# of CORPUS (BOUND: -runs=N or -max_total_time=S).
fuzz() {
    rm -rf "$TMP/corpus" "$TMP/art"
    mkdir -p "$TMP/corpus" "$TMP/art"
    cp "$ROOT/tests/fuzz/$2"/* "$TMP/corpus/"
    "$1/fuzz/fuzz_$target" "$TMP/corpus" "$3" -max_len=8192 -timeout=10 -seed=1 \
        -close_fd_mask=3 -artifact_prefix="$TMP/art/" >"$TMP/log" 2>&1
    rc=$?
    done_line=$(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$TMP/log" | tail -1)
    [ $rc -eq 0 ] && [ -z "$(ls "$TMP/art")" ] && [ -n "$done_line" ]
    ok $? "fuzz_$target: $4 without a crash, hang, leak or sanitizer report ($done_line)"
    [ $rc -eq 0 ] || tail -30 "$TMP/log" | sed 's/^/# /'
    grep -E '^#[0-9]+ +DONE' "$TMP/log" | sed 's/^/# /'
}

target=reader fuzz "$1" corpus -runs="$RUNS" "$RUNS executions"
target=params fuzz "$1" corpus-params -max_total_time="$SECONDS_EACH" "$SECONDS_EACH s of PARAMS.DAT"
target=activation fuzz "$1" corpus-activation -max_total_time="$SECONDS_EACH" \
    "$SECONDS_EACH s of activation files"
target=result fuzz "$1" corpus-result -max_total_time="$SECONDS_EACH" \
    "$SECONDS_EACH s of result CSVs (dmm table, plot series, plot config)"
target=signal fuzz "$1" corpus-signal -max_total_time="$SECONDS_EACH" \
    "$SECONDS_EACH s of excitation, motion and load files (plain, .sto, .mot)"
for f in "$ROOT"/tests/fuzz/regressions/*; do
    case "$(basename "$f")" in README) continue ;; esac
    t=${f##*/}
    t=${t%%-*} # regressions/TARGET-NAME
    "$1/fuzz/fuzz_$t" "$f" >"$TMP/one" 2>&1
    ok $? "regression input $(basename "$f") runs clean in fuzz_$t"
done
finish
