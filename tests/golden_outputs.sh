#!/usr/bin/env bash
# golden_outputs.sh - default-model outputs are bit-identical to those recorded before the
# restructuring (tests/golden/, made by tests/golden/record.sh with the earlier build): simulate
# --final with 1 and 2 threads, the JSON summary, sweep CSV columns and values, bifurcation
# curves, the mean field and continuation; the stability roots and map, which come from LAPACK,
# within a derived tolerance on any LAPACK build (tests/golden/compare.py).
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
# Bit for bit, but for what comes from LAPACK's eigen-solver (the roots of stability.json, the
# rightmost real parts of stability_map.csv): those within a derived tolerance, the roots as sets
# in the region where the rounds agree (tests/golden/compare.py says why and how). JSON: every
# recorded key holds the identical value (numbers compared as the doubles they denote, which
# %.17g round-trips); keys added since (new model parameters) are allowed.
for f in "$SRC"/tests/golden/*.csv "$SRC"/tests/golden/*.json; do
  name=$(basename "$f")
  if [ "$name" != stability_map.csv ] && [ "${name%.csv}" != "$name" ]; then
    cmp -s "$f" "$tmp/$name" && ok "$name identical" || bad "$name" "differs from the recording"
  elif why=$(python3 "$SRC/tests/golden/compare.py" "$f" "$tmp/$name"); then
    case $name in
    stability*) ok "$name: identical, the eigen-solver's roots within the derived tolerance" ;;
    *) ok "$name: every recorded value identical" ;;
    esac
  else
    bad "$name" "$why"
  fi
done
"$CLI" simulate -N 40 --sigma 0.15 --t-end 30 --final "$tmp/two.csv" --threads 2 -q &&
  cmp -s "$tmp/two.csv" "$SRC/tests/golden/simulate_final.csv" &&
  ok "simulate --final with 2 threads identical" || bad "2 threads" "differs"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
