#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_continue.sh - `delayswarm continue`: the prepared states are the closed-form ones, each
# step continues the previous one, the CSV feeds Fig. 2a of a sweep, bad input exits 2.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

"$CLI" continue --sigma 0,0.2 --t-step 40 --csv "$tmp/c.csv" --direction both --quiet 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ "$(wc -l <"$tmp/c.csv")" -eq 7 ] && ok "continue: 2 starts x (2 up + 1 down) steps" ||
  bad "continue" "rc=$rc $(cat "$tmp/err")"
# At sigma = 0 the ring branch sits on the finite-N ring: radius 0.72492 (docs/model.md; a = 2,
# tau = 2, N = 50); the 1% perturbation of the phases moves <dr> by O(1e-4).
awk -F, '$1 == "ring-up" && $4 == 0 { d = $5 - 0.72492; if (d < 0) d = -d; exit !(d < 2e-3 && $6 == "ring") }' "$tmp/c.csv" &&
  ok "ring branch at sigma=0: <dr> = closed-form radius" || bad "ring radius" "$(grep ring-up "$tmp/c.csv")"
awk -F, '$1 == "rotating-up" && $4 == 0 { exit !($5 < 1e-3 && $6 == "rotating") }' "$tmp/c.csv" &&
  ok "rotating branch at sigma=0: collapsed" || bad "rotating" "$(grep rotating-up "$tmp/c.csv")"
awk -F, '$1 == "rotating-down" { n++ } END { exit !(n == 1) }' "$tmp/c.csv" &&
  ok "down retraces from the last up step" || bad "down" "$(cat "$tmp/c.csv")"
"$CLI" sweep -N 50 --sigma 0,0.2 -R 1 --t-end 20 --output "$tmp/s.h5" --plot-dir "$tmp/plots" \
  --continuation "$tmp/c.csv" --quiet 2>"$tmp/err" && [ -s "$tmp/plots/fig2a.png" ] &&
  ok "continuation curves drawn in Fig. 2a" || bad "overlay" "$(cat "$tmp/err")"
for args in "--sigma 0,-1" "--start sideways" "--t-step 0" "--coupling 0" "--window-fraction 2" "--bogus" \
  "--agents 9223372036854775808 --sigma 0,0.1 --t-step 0.05" "--t-step 0.004" "--dt 0x1" \
  "--agents 1" "--mu 1e19"; do
  "$CLI" continue $args --quiet >/dev/null 2>"$tmp/err"
  r=$?
  opt=${args%% *}
  [ $r -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$opt" "$tmp/err" &&
    ok "bad input $args: exit 2" || bad "bad input $args" "rc=$r $(cat "$tmp/err")"
done
# The model options (issue 11): with alpha = 1.5, beta = 0.7 the prepared ring is the closed form
# beta w^2 rho^2 = alpha + (a/N) sin(w tau)/w, w^2 = (a/N)(N - 1 + cos w tau) (N = 20, a = 2,
# tau = 2), and at sigma = 0 the run stays on it: <dr> within the prepared state's 1% phase noise
# of rho (2% allowed).
"$CLI" continue -N 20 --sigma 0 --start ring --t-step 20 --alpha 1.5 --beta 0.7 --json -q \
  >"$tmp/ab.json" 2>"$tmp/err" &&
  python3 - "$tmp/ab.json" <<'PY' && ok "continue --alpha --beta: the ring of the closed form" ||
import json, math, sys
n, a, tau, al, be = 20, 2.0, 2.0, 1.5, 0.7
w = math.sqrt(a)
for _ in range(500):
    w = math.sqrt(a / n * (n - 1 + math.cos(w * tau)))
rho = math.sqrt((al + a / n * math.sin(w * tau) / w) / (be * w * w))
d = json.load(open(sys.argv[1]))["steps"][0]
assert d["state"] == "ring" and abs(d["mean_distance"] - rho) < 0.02 * rho, (d, rho)
PY
  bad "continue alpha beta" "$(cat "$tmp/err" "$tmp/ab.json")"
"$CLI" continue -N 20 --sigma 0,0.1 --delay-law empirical:file=/dev/null -q >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- --delay-law "$tmp/err" && ok "continue: an empirical law is refused, naming --delay-law" ||
  bad "continue empirical" "$(cat "$tmp/err")"

finish
