#!/bin/sh
# A bounded libFuzzer run of the model reader, PARAMS.DAT and the
# activation file, and of the core on whatever model gets through
# (tests/fuzz/fuzz_reader.c, built with ASan and UBSan), from the seed
# corpus; then every saved regression input once.  Prints TAP.
# usage: test_fuzz.sh BUILD_DIR [RUNS]
set -u
FUZZ="$1/fuzz/fuzz_reader"
RUNS=${2:-${FUZZ_RUNS:-30000}}
ROOT="$(dirname "$0")/../.."
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
mkdir -p "$TMP/corpus" "$TMP/art"
cp "$ROOT"/tests/fuzz/corpus/* "$TMP/corpus/"
"$FUZZ" "$TMP/corpus" -runs="$RUNS" -max_len=8192 -timeout=10 -seed=1 \
    -artifact_prefix="$TMP/art/" >"$TMP/log" 2>&1
rc=$?
done_line=$(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$TMP/log" | tail -1)
[ $rc -eq 0 ] && [ -z "$(ls "$TMP/art")" ] && [ -n "$done_line" ]
ok $? "fuzz_reader: $RUNS executions without a crash, hang, leak or sanitizer report ($done_line)"
[ $rc -eq 0 ] || tail -30 "$TMP/log" | sed 's/^/# /'
grep -E '^#[0-9]+ +DONE' "$TMP/log" | sed 's/^/# /'
for f in "$ROOT"/tests/fuzz/regressions/*; do
    case "$(basename "$f")" in README) continue ;; esac
    "$FUZZ" "$f" >"$TMP/one" 2>&1
    ok $? "regression input $(basename "$f") runs clean"
done
finish
