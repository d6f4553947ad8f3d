#!/usr/bin/env bash
# record.sh - the reference outputs that tests/golden_outputs.sh compares against. Recorded with
# the build before the restructuring of issue 10 (2026-12-15) and never re-recorded for a change
# that must not alter results: `bash tests/golden/record.sh build/delayswarm tests/golden`.
# Each command is a default-model output whose bits must not change; wall times are dropped.
# Re-recorded once on 2026-12-24 for a change that alters results on purpose: the delay draws'
# AS 241 quantile (issue 29), which moves the Gaussian delays by a few ulps; only the outputs with
# drawn delays were replaced (simulate_final.csv, simulate.json, sweep_runs.csv,
# sweep_points.csv, continue.csv, attractors.json), in one commit that gives the largest change.
set -euo pipefail
CLI=${1:-build/delayswarm}
OUT=${2:-tests/golden}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# simulate --final, 1 and 2 threads (the two must be equal too), Gaussian delays
"$CLI" simulate -N 40 --sigma 0.15 --t-end 30 --final "$OUT/simulate_final.csv" --threads 1 -q
# a fixed delay, a linear history, short delays and a window
"$CLI" simulate -N 20 --mu 0.05 --t-end 10 --history linear --window 5:10 --seed 3 \
  --final "$OUT/simulate_short.csv" -q
# the JSON summary without the wall time
"$CLI" simulate -N 30 --sigma 0.2 --delay-seed 3 --t-end 40 --json -q |
  sed -e 's/"wall_time":[^,}]*,\{0,1\}//' -e 's/,"version":"[^"]*"//' >"$OUT/simulate.json"
# a sweep: CSV columns and values without the wall-time column, and the per-point CSV
"$CLI" sweep -N 12 -a 1.5,2 --sigma 0,0.1,0.3 -R 3 --t-end 15 --output "$tmp/s.h5" \
  --csv "$tmp/s.csv" --points-csv "$tmp/p.csv" --threads 2 -q
cut -d, -f1-17 "$tmp/s.csv" >"$OUT/sweep_runs.csv"
# the columns recorded then (later ones, the residence counts of issue 12, came after them)
cut -d, -f1-19 "$tmp/p.csv" >"$OUT/sweep_points.csv"
# stability roots, bifurcation curves, the mean field, continuation
"$CLI" stability -a 2 --mu 2 --sigma 0.2 --json | sed 's/"wall_time":[^,}]*,\{0,1\}//' \
  >"$OUT/stability.json"
"$CLI" bifurcation --sigma 0,0.3 --csv "$OUT/bifurcation.csv" >/dev/null
"$CLI" meanfield -a 2 --mu 2 --sigma 0.2 --t-end 30 --json | sed 's/"wall_time":[^,}]*,\{0,1\}//' \
  >"$OUT/meanfield.json"
"$CLI" continue -N 20 --sigma 0,0.1 --t-step 10 --csv "$OUT/continue.csv" -q
# the stability map's grid and the attractor search (seeds and states)
"$CLI" stability-map --sigma 0.2 -a 0.5:3:6 --mu 0.5:3:5 --csv "$OUT/stability_map.csv" --threads 2
"$CLI" attractors -N 30 --t-end 40 --max-seeds 4 --json -q | sed 's/"wall_time":[^,}]*,\{0,1\}//g' \
  >"$OUT/attractors.json"
