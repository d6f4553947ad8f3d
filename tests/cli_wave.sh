#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_wave.sh - `delayswarm wave` and `simulate --history wave:FILE`: at sigma = 0 the collapsed
# wave of the closed form; a random-delay wave written, a run started on it with its past, and
# the wave found again from the run's end state; a continuation in sigma; the spectrum's keys;
# non-convergence exits 1 with the residual; bad input exits 2 naming the option.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# sigma = 0: w^2 = A (1 - cos w tau), beta w^2 rho^2 = alpha - A sin(w tau) / w, A = a (N-1)/N
# (docs/model.md), to Newton's 1e-10 residual over an O(1) Jacobian: 1e-8.
"$CLI" wave -N 20 --sigma 0 --roots 0 --json >"$tmp/w0.json" 2>"$tmp/err" &&
  python3 - "$tmp/w0.json" <<'PY' && ok "wave: sigma = 0 is the closed form" ||
import json, math, sys
n, a, tau = 20, 2.0, 2.0
A = a * (n - 1) / n
w = math.sqrt(2 * A)
for _ in range(200):  # Newton on w^2 - A (1 - cos w tau) from the upper bound
    f = w * w - A * (1 - math.cos(w * tau))
    w -= f / (2 * w - A * tau * math.sin(w * tau))
rho = math.sqrt((1 - A * math.sin(w * tau) / w) / (w * w))
d = json.load(open(sys.argv[1]))
assert abs(d["omega"] - w) < 1e-8 and abs(d["com_radius"] - rho) < 1e-8, (d, w, rho)
assert d["residual"] <= 1e-10 and len(d["history"]) == d["iterations"] + 1, d
PY
  bad "wave closed form" "$(cat "$tmp/err" "$tmp/w0.json")"

# A wave, a run of 50 time units started on it (--history wave:FILE), the wave again from the
# run's end: the same omega, direction kept, within Heun's O(dt^2) drift (1e-3 relative).
"$CLI" wave -N 20 --sigma 0.1 --roots 0 --output "$tmp/w.csv" --json >"$tmp/w.json" 2>"$tmp/err" &&
  "$CLI" simulate -N 20 --sigma 0.1 --history "wave:$tmp/w.csv" --t-end 50 --final "$tmp/f.csv" -q \
    2>>"$tmp/err" &&
  "$CLI" wave -N 20 --sigma 0.1 --roots 0 --state "$tmp/f.csv" --json >"$tmp/w2.json" 2>>"$tmp/err" &&
  python3 - "$tmp/w.json" "$tmp/w2.json" <<'PY' && ok "wave -> simulate --history wave -> wave --state" ||
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["omega"] > 0 and abs(b["omega"] - a["omega"]) < 1e-3 * a["omega"], (a["omega"], b["omega"])
assert abs(b["mean_distance"] - a["mean_distance"]) < 1e-3 * a["mean_distance"] + 1e-9, (a, b)
PY
  bad "wave round trip" "$(cat "$tmp/err")"

"$CLI" wave -N 10 --sigma 0 --roots 0 --continue sigma --to 0.3 --points 8 --csv "$tmp/c.csv" -q \
  2>"$tmp/err" && [ "$(wc -l <"$tmp/c.csv")" -ge 9 ] &&
  awk -F, 'NR > 1 { p = $1 } END { exit !(p == 0.3) }' "$tmp/c.csv" &&
  ok "wave --continue sigma: reaches --to" || bad "continue" "$(cat "$tmp/err" "$tmp/c.csv")"

"$CLI" wave -N 6 --sigma 0.2 --roots 4 --json >"$tmp/s.json" 2>"$tmp/err" &&
  python3 -c "import json,sys; d=json.load(open(sys.argv[1]))['spectrum']; assert isinstance(d['unstable'], int) and len(d['roots']) >= 4" "$tmp/s.json" &&
  ok "wave --roots: the spectrum in the JSON" || bad "spectrum" "$(cat "$tmp/err" "$tmp/s.json")"

"$CLI" wave -N 20 --sigma 0.4 --roots 0 --max-iter 1 >/dev/null 2>"$tmp/err"
r=$?
[ $r -eq 1 ] && grep -q "residual" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
  ok "wave: no convergence exits 1 with the residual" || bad "no convergence" "rc=$r $(cat "$tmp/err")"

# A finite signal speed: the wave and its certified spectrum; an agent as fast as the signal and a
# wave wider than --signal-range exit 1 with one line naming the cause.
"$CLI" wave -N 6 --sigma 0.2 --signal-speed 3 --roots 4 --json >"$tmp/sig.json" 2>"$tmp/err" &&
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['spectrum']['unstable'] == 0 and d['omega'] > 0" "$tmp/sig.json" &&
  ok "wave --signal-speed: the wave and its spectrum" || bad "signal speed" "$(cat "$tmp/err" "$tmp/sig.json")"
# A run of `simulate --signal-speed` started on the wave (--history wave:FILE) stays on it: the
# wave found again from its end state is the same (both Newton solutions of the same equations to
# a residual of 1e-10 over an O(1) Jacobian: omega within 1e-8; the run's O(dt^2) distance from
# the wave only moves Newton's start).
sig=(-N 6 --sigma 0.2 --signal-speed 3)
"$CLI" wave "${sig[@]}" --roots 0 --output "$tmp/sw.csv" -q 2>"$tmp/err" &&
  "$CLI" simulate "${sig[@]}" --history "wave:$tmp/sw.csv" --t-end 40 --final "$tmp/sf.csv" -q 2>>"$tmp/err" &&
  "$CLI" wave "${sig[@]}" --roots 0 --state "$tmp/sf.csv" --json >"$tmp/sf.json" 2>>"$tmp/err" &&
  "$CLI" wave "${sig[@]}" --roots 0 --json >"$tmp/s0.json" 2>>"$tmp/err" &&
  python3 -c "import json,sys; a,b=(json.load(open(f))['omega'] for f in sys.argv[1:]); assert abs(a-b) < 1e-8, (a, b)" "$tmp/sf.json" "$tmp/s0.json" &&
  ok "simulate --signal-speed on the wave: the same wave again" || bad "signal run" "$(cat "$tmp/err")"
for args in "--signal-speed 0.3" "--signal-speed 3 --signal-range 0.05"; do
  # shellcheck disable=SC2086
  "$CLI" wave -N 6 --sigma 0.2 $args >/dev/null 2>"$tmp/err"
  r=$?
  [ $r -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "signal" "$tmp/err" &&
    ok "wave $args: exit 1" || bad "wave $args" "rc=$r $(cat "$tmp/err")"
done

for args in "--noise 0.1" "--switch-rate 0.1" "--modulation 0.1:1" \
  "--continue sigma" "--to 1" "--start state" "--state /nonexistent.csv" "--start bogus" \
  "--points 1" "--max-iter 0" "--tol 0" "--repulsion 0.5" "--roots 999" "--agents 1"; do
  "$CLI" wave $args >/dev/null 2>"$tmp/err"
  r=$?
  opt=${args%% *}
  [ $r -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$opt" "$tmp/err" &&
    ok "wave bad input $args: exit 2" || bad "bad input $args" "rc=$r $(cat "$tmp/err")"
done
printf 'x,y,vx,vy,omega\n0,0,0,1,1\n1,0,0,1,2\n' >"$tmp/bad.csv"
for spec in "wave:/nonexistent.csv" "wave:$tmp/bad.csv" "wave:$tmp/w.csv -N 7"; do
  # shellcheck disable=SC2086
  "$CLI" simulate --history $spec --t-end 1 -q >/dev/null 2>"$tmp/err"
  r=$?
  [ $r -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--history" "$tmp/err" &&
    ok "simulate --history $spec: exit 2" || bad "history $spec" "rc=$r $(cat "$tmp/err")"
done

finish
