#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_mpi.sh - `mpirun -n K delayswarm simulate`: one run split across K ranks writes the
# one-process run's outputs exactly (--final byte for byte, the JSON but its wall time, the
# trajectory's positions) for K = 1, 2, 3 and 4 (oversubscribed on this machine) and 5 (more
# ranks than the run's 4 chunks) with stored stencils, 2 and 3 with regenerated ones and
# ordered-pair draws; a signal reaching only rank 1 stops every rank at the same step, leaves the periodic
# checkpoint and no other output, and the checkpoint continued on 3 ranks gives the
# uninterrupted run's bits; a rank failing its set-up alone stops all; the models whose sums are
# not split are refused, once, naming the option; only rank 0 writes.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
CLI=$(readlink -f "$CLI") # the last check runs in another directory

if ! command -v mpirun >/dev/null; then
  echo "FAIL mpirun: not installed (openmpi-bin, from setup.sh)"
  echo "0 passed, 1 failed"
  exit 1
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# Under the sanitizers: no leak check in the ranks, whose OpenMPI leaves one-time allocations of
# its unloaded components (stack-less reports, unsuppressible) that would fail every run; memory
# errors are still caught, and test_split checks the split's own allocations for leaks.
mpi() {
  ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 timeout 300 mpirun --oversubscribe "$@"
}
# The JSON without its wall time.
nowall() { sed 's/"wall_time": *[^,}]*//' "$1"; }

# N = 600: 4 chunks of pair rows; tau uniform on [0, 2]: short pairs too (cheap draws: the
# sanitizer builds run this too).
same_as_one() {
  local name=$1 k=$2
  shift 2
  mkdir -p "$tmp/$k"
  if mpi -n "$k" "$CLI" simulate "$@" --final "$tmp/$k/f.csv" --output "$tmp/$k/t.h5" \
    --json >"$tmp/$k/j.json" 2>"$tmp/$k/err" &&
    cmp -s "$tmp/one/f.csv" "$tmp/$k/f.csv" &&
    cmp -s <(nowall "$tmp/one/j.json") <(nowall "$tmp/$k/j.json") &&
    cmp -s <(h5dump -m '%.17g' -d /particles/swarm/position/value "$tmp/one/t.h5" | tail -n +3) \
      <(h5dump -m '%.17g' -d /particles/swarm/position/value "$tmp/$k/t.h5" | tail -n +3); then
    ok "$name: $k ranks write the one-process outputs"
  else
    bad "$name: $k ranks" "outputs differ or the run failed: $(tail -3 "$tmp/$k/err")"
  fi
}

check_model() {
  local name=$1 ranks=$2
  shift 2
  mkdir -p "$tmp/one"
  "$CLI" simulate "$@" --final "$tmp/one/f.csv" --output "$tmp/one/t.h5" --json >"$tmp/one/j.json"
  for k in $ranks; do
    same_as_one "$name" "$k" "$@"
  done
  rm -rf "$tmp"/[0-9] "$tmp/one"
}

check_model "stored, symmetric" "1 2 3 4 5" -N 600 --delay-law uniform:lo=0,hi=2 --t-end 0.6 --quiet \
  --stencils stored
check_model "regenerated, ordered-pair draws" "2 3" -N 600 --delay-law uniform:lo=0,hi=2 \
  --t-end 0.5 --quiet --stencils regenerate --delay-draws ordered

# Only rank 1 is signalled (at its step 70, after the checkpoint of t = 0.5): every rank stops.
args=(-N 600 --delay-law uniform:lo=0,hi=2 --t-end 1 --window 0.5:1 --quiet)
"$CLI" simulate "${args[@]}" --final "$tmp/full.csv"
mpi -n 1 "$CLI" simulate "${args[@]}" --checkpoint "$tmp/ck" --checkpoint-every 0.5 \
  --final "$tmp/part.csv" : -n 1 env DS_TEST_SIGNAL_AT=step:70 "$CLI" simulate "${args[@]}" \
  --checkpoint "$tmp/ck" --checkpoint-every 0.5 --final "$tmp/part.csv" 2>"$tmp/err"
rc=$?
if [ $rc -ne 0 ] && [ -f "$tmp/ck" ] && [ ! -e "$tmp/part.csv" ] &&
  grep -q "interrupted at t = 0.7.*t = 0.5 " "$tmp/err"; then
  ok "a signal to rank 1 alone stops both ranks at its step; the checkpoint of t = 0.5 is kept"
else
  bad "signal to rank 1" "rc=$rc $(tail -3 "$tmp/err")"
fi
if mpi -n 3 "$CLI" simulate --quiet --restart "$tmp/ck" --t-end 1 --final "$tmp/cont.csv" \
  2>"$tmp/err" && cmp -s "$tmp/full.csv" "$tmp/cont.csv"; then
  ok "its checkpoint continued on 3 ranks: the uninterrupted run's bits"
else
  bad "continued on 3 ranks" "differs or failed: $(tail -3 "$tmp/err")"
fi

# Models whose sums are other kernels: refused once, exit 2, the option named.
refused() {
  local opt=$1
  shift
  mpi -n 2 "$CLI" simulate --quiet -N 40 --sigma 0.5 --t-end 1 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  # Ours only: mpirun adds its own notice of a rank's exit code.
  lines=$(grep -c "^delayswarm:" "$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "^delayswarm: $opt" "$tmp/err"; then
    ok "$opt refused under mpirun, one line"
  else
    bad "$opt refused" "rc=$rc lines=$lines: $(head -c 300 "$tmp/err")"
  fi
}
refused --repulsion --repulsion 0.5
refused --graph --graph er:p=0.5
refused --signal-speed --signal-speed 5
refused --switch-rate --switch-rate 0.1

# A rank that fails alone (here rank 1's own --max-memory, or a signal to it after the set-up)
# stops every rank, and rank 0 names it: no rank waits for it.
one=(simulate --quiet -N 600 --delay-law uniform:lo=0,hi=2 --t-end 0.5 --final "$tmp/lone.csv")
# lone NAME RC RANK1-PREFIX... -- RANK1-ARGS...: rank 1 runs "PREFIX $CLI one ARGS"; both stop
# with exit RC, rank 0 names rank 1, no output.
lone() {
  local name=$1 want=$2 pre=() rc
  shift 2
  while [ "$1" != -- ]; do
    pre+=("$1")
    shift
  done
  shift
  mpi -n 1 "$CLI" "${one[@]}" : -n 1 "${pre[@]}" "$CLI" "${one[@]}" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ $rc -eq "$want" ] && [ ! -e "$tmp/lone.csv" ] &&
    grep -q "^delayswarm: MPI rank 1 of 2 could not set up the run (exit $want)" "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc $(head -3 "$tmp/err")"
  fi
}
lone "rank 1 refusing its set-up alone: both stop, exit 2, rank 0 names it" 2 -- \
  --max-memory 0.001
lone "rank 1 interrupted before the first step: both stop, exit 1" 1 env \
  DS_TEST_SIGNAL_AT=setup --

# Only rank 0 writes: its directory only (the others would fail on an unwritable one).
mkdir -p "$tmp/w"
(cd "$tmp/w" && mpi -n 3 "$CLI" simulate --quiet -N 600 --sigma 0.5 --t-end 0.5 --final f.csv \
  --checkpoint c.ckpt --plot p.png >"$tmp/out" 2>"$tmp/err")
rc=$?
if [ $rc -eq 0 ] && [ "$(ls "$tmp/w" | wc -l)" -eq 3 ] && [ ! -s "$tmp/out" ]; then
  ok "rank 0 alone writes the three outputs; no other files, nothing on stdout"
else
  bad "rank 0 writes" "rc=$rc files: $(ls "$tmp/w") $(tail -3 "$tmp/err")"
fi

finish
