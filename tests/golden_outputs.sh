#!/usr/bin/env bash
# golden_outputs.sh - default-model outputs are bit-identical to those recorded before the
# restructuring (tests/golden/, made by tests/golden/record.sh with the earlier build): simulate
# --final with 1 and 2 threads, the JSON summary, sweep CSV columns and values, stability roots,
# bifurcation curves, the mean field and continuation.
set -u
CLI=${DS_CLI:-build/delayswarm}
SRC=${DS_SOURCE_DIR:-.}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }

if bash "$SRC/tests/golden/record.sh" "$CLI" "$tmp" 2>"$tmp/err"; then
  ok "every recorded command runs"
else
  bad "record.sh" "$(cat "$tmp/err")"
fi
for f in "$SRC"/tests/golden/*.csv "$SRC"/tests/golden/*.json; do
  name=$(basename "$f")
  cmp -s "$f" "$tmp/$name" && ok "$name identical" || bad "$name" "differs from the recording"
done
"$CLI" simulate -N 40 --sigma 0.15 --t-end 30 --final "$tmp/two.csv" --threads 2 -q &&
  cmp -s "$tmp/two.csv" "$SRC/tests/golden/simulate_final.csv" &&
  ok "simulate --final with 2 threads identical" || bad "2 threads" "differs"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
