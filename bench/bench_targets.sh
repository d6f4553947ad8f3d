#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# bench_targets.sh - the whole-run targets of issue 15 (scale), each measured by the command a
# user types, with GNU time: the paper's 10,000-run experiment (target: 100 s on 2 cores) and
# one time unit of N = 100,000 agents at dt = 0.01 with checkpoints every 0.5 (target: 10
# minutes, 2 GB resident) for the fixed delay (the default model), uniform delays on [1.5, 2.5]
# and, only when asked (`gauss`: about 45 minutes before the own sampler, estimated 7 now), the
# paper's truncated Gaussian with issue 29's parameters (mu 2, sigma 0.15). Per line: wall time, the integration's wall time (the JSON's wall_time, for the single
# runs), user + system CPU seconds, the largest resident set, and the target's verdict. The
# kernels' own benchmarks (ns per pair-step) are bench_kernel, bench_regen, bench_corners,
# bench_step and bench_mpi.sh; docs/benchmarks.md tabulates them all.
# Issue 29 adds two: `draws`, ns per delay draw along a row for every law (bench_draws, one
# thread's CPU time; target <= 5 ns), and `setup`, the set-up of N = 10,000 with the truncated
# Gaussian (mu 2, sigma 0.15) on 1 and 2 threads and on 1 and 2 MPI ranks of one thread
# (target <= 1.5 s on 2 cores and >= 1.8x from 1 to 2): first the set-up alone, in one process
# (bench_setup: medians of 5 rounds, wall and busiest thread's CPU, the machine's ceiling from
# reference loops) and inside the ranks (bench_setup --mpi, MPI's start-up apart), then the whole
# command's wall time (`simulate --t-end 0.16`, process start and exit included) less the
# integration's wall_time, with every process's CPU seconds.
# `laws` (issue 29 item 6, only when asked: about 9 minutes): N = 100,000 for every other law of
# the draws (exponential, log-normal, gamma, the mixture, empirical), each with mean about 2 and
# standard deviation about 0.15 like the Gaussian's, run for a quarter of a time unit; the line
# gives the set-up (wall less the integration) plus 4 times the quarter's integration as the time
# of one unit, against the same 10-minute and 2 GB target.
# Usage: bench/bench_targets.sh [experiment|fixed|uniform|gauss|laws|draws|setup|all] [build-dir]
#   default: all but gauss.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
what=${1:-default}
build=${2:-$here/../build}
case $what in
experiment | fixed | uniform | gauss | laws | draws | setup | default | all) ;;
*)
  echo "usage: bench_targets.sh [experiment|fixed|uniform|gauss|laws|draws|setup|all] [build-dir]" >&2
  exit 2
  ;;
esac
cli=$(readlink -f "$build/delayswarm")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "# load: $(uptime)"
echo "# $(nproc) cores, $cli"
echo "# target                         wall_s  integration_s   cpu_s  max_RSS_MB  verdict"

# One measured command: label, wall limit (s), RSS limit (MB, 0: none), then the command.
measure() {
  local label=$1 wall_max=$2 rss_max=$3
  shift 3
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$@" >"$tmp/out.json" 2>"$tmp/err" || {
    echo "$label: failed: $(tail -2 "$tmp/err")"
    return
  }
  local integ
  integ=$(sed -n 's/.*"wall_time": *\([0-9.e+-]*\).*/\1/p' "$tmp/out.json" | head -1)
  awk -v l="$label" -v w="$wall_max" -v r="$rss_max" -v i="${integ:--}" '{
    rss = $4 / 1024; ok = $1 <= w && (r == 0 || rss <= r)
    if (i != "-") i = sprintf("%.1f", i)
    printf "%-30s %8.1f  %13s  %6.1f  %10.0f  %s (<= %d s%s)\n", l, $1, i, $2 + $3, rss,
           ok ? "met" : "NOT met", w, r ? sprintf(", <= %d MB", r) : ""
  }' "$tmp/time"
}

big() { # one time unit of N = 100,000 with the given delay options
  local label=$1
  shift
  rm -f "$tmp/big.ckpt"
  measure "$label" 600 2048 "$cli" simulate -N 100000 --t-end 1 --threads 2 "$@" \
    --checkpoint "$tmp/big.ckpt" --checkpoint-every 0.5 --json
}

# The set-up of N = 10,000 with the paper's Gaussian: label, threads, then the launcher (none or
# mpirun -n K). Every process is timed on its own (GNU time inside the launcher, appending a line
# each): the slowest one's wall time, less the integration's wall_time (the JSON's), is the
# set-up; each process's user + system CPU seconds follow (on a loaded machine a process that
# waits for the CPU shows a wall time above its CPU time: the ratio of walls is then weak).
setup() {
  local label=$1 threads=$2
  shift 2
  rm -f "$tmp/stime"
  "$@" /usr/bin/time -a -f "%e %U %S" -o "$tmp/stime" "$cli" simulate -N 10000 --sigma 0.15 \
    --t-end 0.16 --threads "$threads" --json --quiet >"$tmp/s.json" 2>"$tmp/err" || {
    echo "$label: failed: $(tail -2 "$tmp/err")"
    return
  }
  local integ
  integ=$(sed -n 's/.*"wall_time": *\([0-9.e+-]*\).*/\1/p' "$tmp/s.json" | head -1)
  awk -v l="$label" -v i="$integ" '{ if ($1 > w) w = $1; c = c sep sprintf("%.2f", $2 + $3); sep = " / " }
    END { printf "%-30s %8.2f  %13.2f  set-up %.2f s (total less integration), cpu_s per process %s\n", l, w, i, w - i, c }' "$tmp/stime"
}

# The set-up inside the ranks (bench_setup --mpi: from MPI_Init done to the set-up done, the
# largest over the ranks, then the median of 4 more rounds from a barrier), -n 1 vs -n 2, apart
# from MPI's start-up (mpirun's launch to the last rank's main, and MPI_Init) and from the whole
# mpirun's wall time (GNU time).
setup_ranks() {
  local k line
  for k in 1 2; do
    line=$(BENCH_T0=$(date +%s.%N) /usr/bin/time -f "%e" -o "$tmp/mtime" \
      mpirun -n $k "$build/bench_setup" --mpi 10000 5 2>"$tmp/err") || {
      echo "mpirun -n $k bench_setup --mpi: failed: $(tail -2 "$tmp/err")"
      return
    }
    echo "$line; whole mpirun $(cat "$tmp/mtime") s"
    echo "$line $(cat "$tmp/mtime")" >>"$tmp/ranks"
  done
  awk '{ match($0, /from MPI_Init done [0-9.]+/); f[NR] = substr($0, RSTART + 19, RLENGTH - 19)
         match($0, /from a barrier [0-9.]+/); b[NR] = substr($0, RSTART + 15, RLENGTH - 15)
         match($0, /busiest rank.s cpu [0-9.]+/); c[NR] = substr($0, RSTART + 19, RLENGTH - 19)
         w[NR] = $NF }
    END { if (NR == 2 && f[2] > 0 && b[2] > 0 && c[2] > 0)
      printf "ranks 1 -> 2: set-up inside the ranks %.2fx (first, from MPI_Init done), %.2fx (median, from a barrier), busiest rank cpu %.2fx; whole mpirun %.2fx (target: >= 1.8x)\n", f[1] / f[2], b[1] / b[2], c[1] / c[2], w[1] / w[2] }' "$tmp/ranks"
}

case $what in
draws | all)
  echo "# ns per delay draw along a row, one thread (target <= 5 ns):"
  "$build/bench_draws" 1000000 3
  ;;&
setup | default | all)
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  echo "# the set-up alone (ds_swarm_create) in one process, 1 vs 2 threads, 5 rounds alternating:"
  echo "# medians of the wall time (the issue's figure on a quiet machine) and of the busiest"
  echo "# thread's CPU (what 2 idle cores would give), and the machine's own ceiling (bench_setup)"
  "$build/bench_setup" 10000 2 5 || echo "bench_setup: failed"
  if command -v mpirun >/dev/null && "$build/bench_setup" --mpi 2 1 >/dev/null 2>&1; then
    setup_ranks
  fi
  echo "# the whole command (process start and exit included) less the integration:"
  setup "set-up N = 10^4 Gaussian, 1 thread" 1
  setup "set-up N = 10^4 Gaussian, 2 threads" 2
  if command -v mpirun >/dev/null; then
    setup "set-up N = 10^4 Gaussian, mpirun -n 1" 1 mpirun -n 1
    setup "set-up N = 10^4 Gaussian, mpirun -n 2" 1 mpirun -n 2
  fi
  ;;&
experiment | default | all)
  # Issue 29's target is 60 s (issue 15's, in the header, 100 s). Under load read cpu_s: half of
  # it is what 2 unshared cores would take at best.
  measure "10,000 runs (sweep, 2 cores)" 60 0 "$cli" sweep --sigma 0:0.5:100 -R 100 \
    --output "$tmp/fig2.h5" --csv "$tmp/fig2.csv" --force --quiet
  ;;&
fixed | default | all) big "N = 100,000, fixed delay" ;;&
uniform | default | all) big "N = 100,000, uniform delays" --delay-law uniform:lo=1.5,hi=2.5 ;;&
gauss | all) big "N = 100,000, Gaussian mu 2 sigma 0.15" --sigma 0.15 ;;&
laws | all)
  printf '%s\n' 1.70 1.82 1.88 1.93 1.97 2.00 2.00 2.03 2.07 2.12 2.18 2.30 \
    1.75 1.85 1.90 1.95 1.99 2.01 2.02 2.05 2.10 2.15 2.25 2.05 >"$tmp/emp.txt"
  for law in exponential:mean=0.15,shift=1.85 lognormal:m=0.69034,s=0.074896 \
    gamma:shape=177.78,scale=0.01125 mixture:w=0.5,mu1=1.9,sigma1=0.1,mu2=2.1,sigma2=0.1 \
    "empirical:file=$tmp/emp.txt"; do
    measure "N = 100,000, ${law%%:*}, T 0.25" 600 2048 "$cli" simulate -N 100000 --t-end 0.25 \
      --threads 2 --delay-law "$law" --json
    integ=$(sed -n 's/.*"wall_time": *\([0-9.e+-]*\).*/\1/p' "$tmp/out.json" | head -1)
    [ -n "$integ" ] && awk -v i="$integ" '{ printf "  one time unit: set-up %.1f s + 4 x %.1f s = %.1f s (target 600 s)\n", $1 - i, i, $1 - i + 4 * i }' "$tmp/time"
  done
  ;;
*) ;;
esac
