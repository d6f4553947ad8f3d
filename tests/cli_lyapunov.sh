#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_lyapunov.sh - `delayswarm simulate --lyapunov K`: the refusals (exit 2, one line naming the
# option) and the exponents of free agents at the free speed in --json, the H5MD file's
# /lyapunov group and the line on stderr (tests/test_lyapunov.c checks the numbers in depth).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
PY=/usr/bin/python3

expect_usage() {
  check_usage "$1" "$2" "$CLI" simulate --quiet -N 5 --t-end 20 "${@:3}"
}

expect_usage "K = 0" --lyapunov --lyapunov 0
expect_usage "K > 4N" --lyapunov --lyapunov 21
expect_usage "interval 0" --lyapunov-interval --lyapunov 2 --lyapunov-interval 0
expect_usage "interval beyond the window" --lyapunov-interval --lyapunov 2 --lyapunov-interval 5
expect_usage "repulsion" --repulsion --lyapunov 2 --repulsion 0.1
expect_usage "switching" --switch-rate --lyapunov 2 --switch-rate 0.5
expect_usage "modulation" --modulation --lyapunov 2 --modulation 0.1:1
expect_usage "signal speed" --signal-speed --lyapunov 2 --signal-speed 10
expect_usage "checkpoint-every" --checkpoint-every --lyapunov 2 --checkpoint "$tmp/c.ckpt" \
  --checkpoint-every 5
# 40 copies of N = 200 (two rings of 200 x 4 L doubles each: about 0.2 GB) beyond 10 MB
check_usage "copies beyond --max-memory" --lyapunov "$CLI" simulate --quiet -N 200 --t-end 20 \
  --sigma 0.5 --max-memory 0.01 --lyapunov 40

# Two free agents (a = 0) at the free speed 1: 3N = 6 zeros and N = 2 exponents
# log(1 - 2 dt + 2 dt^2) / dt = -1.999865 at dt = 0.01 (the speed's relaxation, -2 alpha).
printf '0,0,0.6,0.8\n1,0,-1,0\n' >"$tmp/free.csv"
run=("$CLI" simulate --quiet --coupling 0 --initial "$tmp/free.csv" --t-end 60 --window 20:60
  --lyapunov 8 --lyapunov-interval 0.5)
if "${run[@]}" --json --output "$tmp/free.h5" >"$tmp/free.json" 2>"$tmp/err" &&
  $PY - "$tmp/free.json" "$tmp/free.h5" <<'PYEOF'; then
import json, math, sys
import h5py
d = json.load(open(sys.argv[1]))["lyapunov"]
e, se = d["exponents"], d["stderr"]
want = math.log(1 - 2 * 0.01 + 2 * 0.01 ** 2) / 0.01
assert len(e) == 8 and len(se) == 8, e
assert d["intervals"] == 80 and d["interval"] == 0.5 and d["window"] == [20, 60], d
assert all(abs(x - want) < 1e-9 for x in e[6:]), (e, want)
# the shear's bound (tests/test_lyapunov.c): (log(t2/t1) + 2 log(1 + L dt)) / (t2 - t1), L dt = 2.19 (mu = 2)
assert all(abs(x) < (math.log(3) + 2 * math.log(3.19)) / 40 for x in e[:6]), e
with h5py.File(sys.argv[2], "r") as f:
    g = f["lyapunov"]
    assert list(g["exponents"][:]) == e and list(g["stderr"][:]) == se
    assert g.attrs["intervals"] == 80 and g.attrs["window_t1"] == 20.0
PYEOF
  ok "free agents: --json and the H5MD group"
else
  bad "free agents: --json and the H5MD group" "$(head -c 300 "$tmp/err")"
fi
"$CLI" simulate --coupling 0 --initial "$tmp/free.csv" --t-end 60 --window 20:60 --lyapunov 8 \
  --lyapunov-interval 0.5 >"$tmp/out" 2>"$tmp/err"
if grep -q "^Lyapunov exponents over \[20, 60\] (QR every 0.5): .*-1.99986 +- " "$tmp/err"; then
  ok "free agents: the line on stderr"
else
  bad "free agents: the line on stderr" "$(tail -c 300 "$tmp/err")"
fi
finish
