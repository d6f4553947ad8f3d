#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# bench_mpi.sh - strong scaling of one run split across MPI ranks (`mpirun -n K delayswarm
# simulate`, issue 15): the same run in one process with 1 and 2 threads and under mpirun with
# 1 and 2 ranks of one thread; per line the integration's wall time (the JSON's wall_time, set-up
# excluded), ns per pair-step, the speed-up over one process with one thread, every rank's
# largest resident set (GNU time), and whether the final state is byte-identical to the
# one-process run's. The block exchanged per 16 steps is 2B x 8 bytes per agent (N x 256 B).
# Usage: bench/bench_mpi.sh [N] [T_END] [STENCILS] [build-dir]
#   default: 10000 agents, t_end 2 (200 steps), stored stencils, uniform delays on [1.5, 2.5].
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=${1:-10000}
t_end=${2:-2}
stencils=${3:-stored}
build=${4:-$here/../build}
cli=$(readlink -f "$build/delayswarm")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(simulate -N "$n" --delay-law uniform:lo=1.5,hi=2.5 --t-end "$t_end" --stencils "$stencils"
  --json --quiet)
pairsteps=$(awk -v n="$n" -v t="$t_end" 'BEGIN {printf "%.0f", n * (n - 1) / 2 * (t / 0.01)}')
echo "# load: $(uptime)"
echo "# N = $n, t_end = $t_end ($pairsteps pair-steps), --stencils $stencils, $(nproc) cores"
echo "# how                       wall_s   ns/ps  speedup  max RSS MB per rank  final"
base=""
run() {
  local label=$1
  shift
  rm -f "$tmp/final.csv" # every command refuses an output file that exists (no --force here)
  /usr/bin/env "$@" >"$tmp/j.json" 2>"$tmp/err" || {
    echo "$label: failed: $(tail -2 "$tmp/err")"
    return
  }
  local wall rss same
  wall=$(sed -n 's/.*"wall_time": *\([0-9.e+-]*\).*/\1/p' "$tmp/j.json")
  rss=$(grep -o '^RSS [0-9]*' "$tmp/err" | awk '{printf "%s%.0f", sep, $2 / 1024; sep = " / "}')
  [ -n "$base" ] || base=$wall
  same=identical
  cmp -s "$tmp/final.csv" "$tmp/ref.csv" 2>/dev/null || same=DIFFERENT
  [ -f "$tmp/ref.csv" ] || { cp "$tmp/final.csv" "$tmp/ref.csv" && same=reference; }
  awk -v l="$label" -v w="$wall" -v b="$base" -v ps="$pairsteps" -v r="$rss" -v s="$same" \
    'BEGIN {printf "%-26s %7.2f %7.3f %8.2f  %-20s %s\n", l, w, w / ps * 1e9, b / w, r, s}'
}
t=(/usr/bin/time -f "RSS %M")
run "1 process, 1 thread" "${t[@]}" "$cli" "${args[@]}" --threads 1 --final "$tmp/final.csv"
run "1 process, 2 threads" "${t[@]}" "$cli" "${args[@]}" --threads 2 --final "$tmp/final.csv"
run "mpirun -n 1, 1 thread" mpirun -n 1 "${t[@]}" "$cli" "${args[@]}" --threads 1 \
  --final "$tmp/final.csv"
run "mpirun -n 2, 1 thread each" mpirun -n 2 "${t[@]}" "$cli" "${args[@]}" --threads 1 \
  --final "$tmp/final.csv"
