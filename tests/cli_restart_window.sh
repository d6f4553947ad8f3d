#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_restart_window.sh - a --checkpoint-every run killed (kill -9) in the last 20% of its run,
# inside its automatic averaging window, continues with --restart and the same --t-end to the
# uninterrupted run's bits (issue 30, item 12): the checkpoint holds the resolved window and the
# samples accumulated in it, which the restart keeps. A restart to another --t-end whose automatic
# window would start before the checkpoint's time is still refused, naming --window.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# N = 1000 makes the last 3 time units outlast the poll for the checkpoint; the sanitizers'
# ~20x slower steps do the same at N = 600 (sized, cli_lib.bash), which keeps the pairs in
# several chunks as at 1000 (4 against 12: src/model/pairs_layout.c; N = 300 has one, and
# scripts/coverage-compare.sh showed the chunked paths of src/model then unrun).
n=$(sized 1000 600)
args=(simulate --quiet -N "$n" --sigma 0.3 --t-end 20)
"$CLI" "${args[@]}" --final "$tmp/ref.csv" --json >"$tmp/ref.json" || bad "reference run" "failed"
# One periodic checkpoint, at t = 17 (inside the window [16, 20]); killed as soon as it appears.
"$CLI" "${args[@]}" --checkpoint-every 17 --checkpoint "$tmp/ck" --final "$tmp/x.csv" &
pid=$!
while [ ! -e "$tmp/ck" ] && kill -0 "$pid" 2>/dev/null; do sleep 0.005; done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[ -e "$tmp/ck" ] && ok "a periodic checkpoint was written" || bad "checkpoint" "none written"
[ -e "$tmp/x.csv" ] && echo "note: the run finished before the kill (its checkpoint is at t = 20)"
if "$CLI" "${args[@]}" --restart "$tmp/ck" --final "$tmp/b.csv" --json >"$tmp/b.json" 2>"$tmp/err" &&
  cmp -s "$tmp/ref.csv" "$tmp/b.csv" &&
  cmp -s <(sed 's/"wall[a-z_]*":[^,}]*//g' "$tmp/ref.json") <(sed 's/"wall[a-z_]*":[^,}]*//g' "$tmp/b.json"); then
  ok "restart with the same --t-end: the uninterrupted run's final state and JSON"
else
  bad "restart with the same --t-end" "$(head -c 300 "$tmp/err")"
fi
check_usage "restart to a --t-end whose automatic window starts before the checkpoint" --window \
  "$CLI" simulate --quiet -N "$n" --sigma 0.3 --t-end 20.5 --restart "$tmp/ck"
finish
