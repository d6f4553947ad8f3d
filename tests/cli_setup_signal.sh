#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_setup_signal.sh - a SIGTERM during the set-up's pass over the pairs (N = 60000: 1.8e9
# Gaussian delays drawn, many seconds; stored or regenerated stencils; attractors' runs) ends the
# command within 2 s with the interrupted exit (1,
# "interrupted before the run started"), and nothing written under the output names (issue 30,
# item 14: ds_swarm_create_cb polls the CLI's signal flag at every row of pairs).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# sigterm_in_setup NAME EXPECTED-MESSAGE ARGS...: SIGTERM 1 s in; exit 1 within 2 s, nothing written.
sigterm_in_setup() {
  local name=$1 want=$2
  shift 2
  rm -f "$tmp/f.csv" "$tmp/out"
  # Not ended 3 s after the signal: the set-up ignores it.
  signal_run TERM 1 3 "$@" --quiet
  if [ "$rc" -eq 1 ] && [ "$ms" -le 2000 ] && grep -q "$want" "$tmp/err"; then
    ok "$name: exit 1 after $ms ms"
  else
    bad "$name" "rc=$rc after $ms ms: $(head -c 300 "$tmp/err")"
  fi
  [ ! -e "$tmp/f.csv" ] && [ ! -s "$tmp/out" ] && ok "$name: nothing written" ||
    bad "$name: nothing written" "$(ls "$tmp")"
}

# Stored stencils allocate the whole stencil array (about 14 GB at N = 60000) before the pass
# that polls: with the sanitizers' allocator that allocation alone outlasts the 2 s (seen: killed
# by the watchdog after 3.1 s under ASan), so that case runs in the Release build only
# (./setup.sh test); the regenerated and attractors cases run everywhere.
build=$(dirname "$CLI")
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" 2>/dev/null | head -1; }
if [ "$(cache DS_SANITIZE)" = ON ] || [[ "$(cache CMAKE_C_FLAGS)" == *-fsanitize* ]]; then
  echo "skip simulate, stored stencils: a sanitizer build (tested in the Release build)"
else
  sigterm_in_setup "simulate, stored stencils" "interrupted before the run started" \
    simulate -N 60000 --sigma 0.15 --t-end 1 --stencils stored --final "$tmp/f.csv" --json
fi
sigterm_in_setup "simulate, regenerated stencils" "interrupted before the run started" \
  simulate -N 100000 --sigma 0.15 --t-end 1 --stencils regenerate --final "$tmp/f.csv" --json
sigterm_in_setup "attractors" "interrupted; nothing was written" \
  attractors -N 100000 --t-end 0.01 --json
finish
