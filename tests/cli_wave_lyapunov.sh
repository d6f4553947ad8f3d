#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_wave_lyapunov.sh - the Lyapunov exponents of a rotating run with random delays against the
# spectrum of its rotating wave (issue 25, item 4). N = 6, sigma = 0.15: `wave` finds the wave and
# its rightmost roots; `simulate --history wave:FILE` starts on it (its past on the wave too) with
# `--lyapunov 7`. The relative equilibrium's lab-frame perturbations are R(omega t) x(t) with x
# the co-rotating DDE's solution, |R x| = |x|: the exponents are the roots' real parts. So the 7
# largest, sorted, are the 3 zeros of the symmetries (rotation 0, translation +-i omega) and the
# real parts of the two rightmost non-trivial pairs, each twice. Tolerance per exponent k:
#   4 se_k                       the batch-means standard error --lyapunov reports (4 sigma),
#   + |lambda_k|^3 dt^2 / 3       Heun's leading error in a decay rate, log|1 + z + z^2/2| / dt
#                                 - Re lambda = -Re(lambda^3) dt^2 / 6 + O(dt^3), doubled for the
#                                 history's quadratic interpolation (the same order),
#   + 1 / (t2 - t1)               the finite window's bias (the tangents' start not aligned with
#                                 the Oseledets subspaces: O(1) in log, spread over the window).
# The delay draws are not hard-coded: the first of a few delay seeds whose wave is certified
# stable is used (a wave that is not leaves the run, and is no test of the exponents).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
PY=/usr/bin/python3

model=(-N 6 --sigma 0.15)
found=
for seed in 1 2 3 4 5; do
  if "$CLI" wave "${model[@]}" --delay-seed "$seed" --roots 8 --output "$tmp/w.csv" --force \
    --json >"$tmp/w.json" 2>"$tmp/err" &&
    $PY -c "import json,sys; sys.exit(json.load(open(sys.argv[1]))['spectrum']['unstable'] != 0)" \
      "$tmp/w.json"; then
    found=$seed
    break
  fi
done
if [ -z "$found" ]; then
  bad "a stable wave at N = 6, sigma = 0.15 for delay seeds 1..5" "$(cat "$tmp/err")"
  finish
fi
"$CLI" simulate "${model[@]}" --delay-seed "$found" --history "wave:$tmp/w.csv" --t-end 1500 \
  --window 100:1500 --lyapunov 7 --json -q >"$tmp/l.json" 2>"$tmp/err" &&
  $PY - "$tmp/w.json" "$tmp/l.json" <<'PY' && ok "lyapunov of a rotating run = the wave's roots (delay seed $found)" ||
import json, sys
w, l = (json.load(open(p)) for p in sys.argv[1:3])
ly = l["lyapunov"]
t1, t2 = ly["window"]
dt = 0.01
roots = [complex(r["re"], r["im"]) for r in w["spectrum"]["roots"]]
kinds = [r["kind"] for r in w["spectrum"]["roots"]]
assert kinds.count("rotation") == 1 and kinds.count("translation") == 2, kinds
trivial = [z for z, k in zip(roots, kinds) if k != "nontrivial"]
nontrivial = sorted((z for z, k in zip(roots, kinds) if k == "nontrivial"), key=lambda z: -z.real)
want = sorted(trivial + nontrivial[:4], key=lambda z: -z.real)  # two pairs: conjugates included
order = sorted(range(7), key=lambda k: -ly["exponents"][k])
worst = []
for k, z in zip(order, want):
    e, se = ly["exponents"][k], ly["stderr"][k]
    tol = 4 * se + abs(z) ** 3 * dt ** 2 / 3 + 1 / (t2 - t1)
    worst.append((abs(e - z.real) / tol, e, z.real, tol))
assert max(x[0] for x in worst) <= 1, worst
PY
  bad "lyapunov vs spectrum" "$(cat "$tmp/err")"
finish
