#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# wave_sigma_c.sh - issue 25's sigma_c distribution: the rotating wave of each of Fig. 2's
# realisations (delay seeds 1..R, N = 50) continued in sigma over [0, 0.5] with --full's settings
# (51 points, the certified spectrum of 20 roots at every 5th), and a summary: how many lose
# stability, where (param_c) and how (fold or Hopf), the Wilson interval of the fraction stable
# throughout. Resumable: one JSON per seed in DIR, kept; a seed's JSON appears only when its
# continuation finished. About 12 s of CPU per realisation (docs/analysis.md, "The realisations
# of Fig. 2"); JOBS at a time.
# Usage: bench/wave_sigma_c.sh [DIR [R [JOBS [build-dir]]]]   (default: sigma_c 100 2 build)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=${1:-sigma_c}
reps=${2:-100}
jobs=${3:-2}
cli=$(readlink -f "${4:-$here/../build}/delayswarm")
mkdir -p "$dir"
one() {
  [ -s "$dir/w_$1.json" ] && return 0
  OPENBLAS_NUM_THREADS=1 "$cli" wave -N 50 --delay-seed "$1" --sigma 0 --continue sigma --to 0.5 \
    --points 51 --stability-every 5 --roots 20 --json --quiet >"$dir/w_$1.tmp" &&
    mv "$dir/w_$1.tmp" "$dir/w_$1.json"
}
export -f one
export dir cli
seq 1 "$reps" | xargs -P "$jobs" -I{} bash -c 'one {}'
/usr/bin/python3 - "$dir" "$reps" <<'PY'
import json, math, sys
d, reps = sys.argv[1], int(sys.argv[2])
lost, stable, last = [], 0, []
for s in range(1, reps + 1):
    c = json.load(open(f"{d}/w_{s}.json"))["continuation"]
    if c["param_c"] is None:
        stable += 1
        last.append(max(p["param"] for p in c["points"] if p.get("unstable") is not None))
    else:
        lost.append((s, c["loss"], c["param_c"], len(c["folds"]), len(c["hopf"])))
n, z = reps, 1.96
p = stable / n
mid, hw = (p + z * z / (2 * n)), z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
den = 1 + z * z / n
print(f"{stable} of {n} stable throughout (fraction {p:.3f}, 95% Wilson {(mid - hw) / den:.3f} - "
      f"{(mid + hw) / den:.3f}), their last spectrum at sigma {min(last):.3f} - {max(last):.3f}")
for s, how, sc, nf, nh in lost:
    print(f"delay seed {s}: loses stability at sigma_c = {sc:.4f} ({how}; {nf} folds, {nh} Hopf)")
PY
