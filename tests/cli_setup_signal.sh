#!/usr/bin/env bash
# cli_setup_signal.sh - a SIGTERM during the set-up's pass over the pairs (N = 60000: 1.8e9
# Gaussian delays drawn, many seconds) ends simulate within 2 s with the interrupted exit (1,
# "interrupted before the run started"), and nothing written under the output names (issue 30,
# item 14: ds_swarm_create_cb polls the CLI's signal flag at every row of pairs).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

"$CLI" simulate --quiet -N 60000 --sigma 0.15 --t-end 1 --final "$tmp/f.csv" --json \
  >"$tmp/out" 2>"$tmp/err" &
pid=$!
sleep 1
kill -TERM "$pid"
t0=$(date +%s%N)
# Not ended 3 s after the signal: the set-up ignores it (killed, so the test stays short).
(sleep 3 && kill -9 "$pid" 2>/dev/null) &
watchdog=$!
wait "$pid"
rc=$?
ms=$((($(date +%s%N) - t0) / 1000000))
kill "$watchdog" 2>/dev/null
wait "$watchdog" 2>/dev/null
if [ "$rc" -eq 1 ] && [ "$ms" -le 2000 ] && grep -q "interrupted before the run started" "$tmp/err"; then
  ok "SIGTERM in the set-up: exit 1 after $ms ms"
else
  bad "SIGTERM in the set-up" "rc=$rc after $ms ms: $(head -c 300 "$tmp/err")"
fi
[ ! -e "$tmp/f.csv" ] && [ ! -s "$tmp/out" ] && ok "nothing written" || bad "nothing written" "$(ls "$tmp")"
finish
