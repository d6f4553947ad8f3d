#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_wave_signal.sh - a SIGTERM (or SIGINT) 0.5 s into a long `wave --continue` (N = 40, 1000
# points, the spectrum at every one: minutes) ends it within 2 s with exit 1 and one line
# ("interrupted ... nothing was written"), and nothing under the output names (--csv, --output)
# nor on stdout (--json): the continuation, Newton and the spectrum poll the CLI's signal flag
# (ds_wave_cont_options.cancel, ds_wave_options.cancel, ds_wave_spectrum's cancel). The same for
# `wave --start run` interrupted during its run (ds_swarm_integrate's on_step).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# signal_in NAME SIGNAL ARGS...: SIGNAL 0.5 s in; exit 1 within 2 s, one line, nothing written.
signal_in() {
  local name=$1 sig=$2
  shift 2
  rm -f "$tmp/c.csv" "$tmp/w.csv" "$tmp/out"
  # Not ended 4 s after the signal: the signal is ignored.
  signal_run "$sig" 0.5 4 "$@"
  if [ "$rc" -eq 1 ] && [ "$ms" -le 2000 ] && grep -q "interrupted.*nothing was written" "$tmp/err" &&
    [ "$(wc -l <"$tmp/err")" -eq 1 ]; then
    ok "$name: exit 1 with one line after $ms ms"
  else
    bad "$name" "rc=$rc after $ms ms: $(head -c 300 "$tmp/err")"
  fi
  [ ! -e "$tmp/c.csv" ] && [ ! -e "$tmp/w.csv" ] && [ ! -s "$tmp/out" ] &&
    [ -z "$(ls -A "$tmp" | grep -v '^\(err\|out\)$')" ] && ok "$name: nothing written" ||
    bad "$name: nothing written" "$(ls -A "$tmp")"
}

long=(wave -N 40 --sigma 0 --continue sigma --to 0.5 --points 1000 --roots 20
  --csv "$tmp/c.csv" --json)
signal_in "wave --continue, SIGTERM" TERM "${long[@]}" --output "$tmp/w.csv"
signal_in "wave --continue --output .h5, SIGINT" INT "${long[@]}" --output "$tmp/w.h5"
# --start run: the run of 1e8 steps (N = 40, random delays: O(N^2) a step, about 45 s on a quiet
# core; 1e6 steps took only 0.45 s, so the signal came after the run) is interrupted before any
# wave is found.
signal_in "wave --start run, SIGTERM" TERM wave -N 40 --sigma 0.1 --start run --t-end 1000000 --roots 0 \
  --output "$tmp/w.csv" --json
finish
