#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# machine.sh - a fresh attack of issue 30's failure classes on the long commands, at random points
# rather than the fixed ones of cases.sh (not a ctest test: it measures stop times, and the
# suite has no timed assertion; docs/testing.md, "Failures of the machine", gives its counts):
#   signals  SIGINT or SIGTERM at a random time in [0.05, 2] s into simulate, sweep, stability
#            (an empirical law of 10^6 samples), wave --continue, attractors and paper --quick:
#            exit 1 with one line saying "interrupt", or exit 0 (done before the signal) with every
#            output, or 130/143 only for a signal before the CLI's handler is installed (item
#            15; /proc/PID/status's SigCgt read just before the signal tells), nothing written;
#            nothing partial under an output name, no .tmp; stopped within 1 s of the signal;
#   persist  the shim's write class with DS_FAULT_PERSIST=1 (a disk that stays full from the
#            k-th write on), k at random: exit 1, one line naming a file, nothing partial;
#   devfull  --json > /dev/full: exit 1, one line naming standard output;
#   ulimit   ulimit -v at random sizes (150 to 400 MB): exit 0 with every output, exit 1 with
#            "out of memory", or exit 2 naming --max-memory/--agents; never a crash.
#
#   bash tests/attack/machine.sh [CLI] [TRIALS] [SEED]      (TRIALS per command and class, 4)
set -u
CLI=${1:-${DS_CLI:-build/delayswarm}}
CLI=$(cd "$(dirname "$CLI")" && pwd)/$(basename "$CLI")
TRIALS=${2:-4}
RANDOM=${3:-1}
SHIM=$(dirname "$CLI")/libfaultinject.so
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
export OMP_NUM_THREADS=1 HDF5_USE_FILE_LOCKING=FALSE
declare -A tried promised failed
slowest=0
third=0
n=0

# /usr/bin/python3 writes the 10^6 samples of the empirical law once.
/usr/bin/python3 -c "
import numpy as np
np.savetxt('$root/emp.csv', 1.5 + np.random.default_rng(1).gamma(4.0, 0.1, 10**6), fmt='%.17g')"

# The commands: NAME|OUTPUTS|ARGS (OUTPUTS: files that must be all there or none; "-": none).
cmds=(
  "simulate|f.csv x.h5|simulate -N 300 --t-end 3000 --every 10 --final f.csv --output x.h5 -q"
  "sweep|s.h5 s.csv|sweep -N 40 --sigma 0:0.2:6 -R 3 --t-end 300 --output s.h5 --csv s.csv -q --threads 1"
  "stability|-|stability -a 2 --delay-law empirical:file=$root/emp.csv --json"
  "wave|w.csv|wave -N 20 --continue sigma --to 0.3 --csv w.csv -q"
  "attractors|-|attractors -N 150 --t-end 300 --json -q"
  "paper|out/index.html|paper --quick --out out --quiet"
)

# verdict CLASS NAME WHY: counts one trial ("" when the promise held).
verdict() {
  local cls=$1 name=$2 why=$3
  tried[$cls]=$((${tried[$cls]:-0} + 1))
  if [ -z "$why" ]; then
    promised[$cls]=$((${promised[$cls]:-0} + 1))
  else
    failed[$cls]=$((${failed[$cls]:-0} + 1))
    echo "FAIL [$cls] $name: $why"
  fi
}

# outputs_ok DIR RC OUTS: "" when the outputs are as the exit code promises.
outputs_ok() {
  local dir=$1 rc=$2 outs=$3 o have=0 want=0
  [ "$outs" = - ] && outs=""
  for o in $outs; do
    want=$((want + 1))
    [ -e "$dir/$o" ] && have=$((have + 1))
  done
  if [ "$rc" = 0 ] && [ "$have" -ne "$want" ]; then
    echo "exit 0 with $have of $want outputs"
  elif [ "$rc" != 0 ] && [ "$have" -ne 0 ]; then
    echo "exit $rc with $have of $want outputs left"
  elif find "$dir" -name '*.tmp' | grep -q .; then
    echo "a .tmp is left: $(find "$dir" -name '*.tmp' | head -1)"
  fi
}

# ---------------------------------------------------------------- signals at random times
for line in "${cmds[@]}"; do
  IFS='|' read -r name outs args <<<"$line"
  for ((i = 0; i < TRIALS; i++)); do
    n=$((n + 1))
    d="$root/sig$n"
    mkdir -p "$d"
    sig=$([ $((i % 2)) = 0 ] && echo INT || echo TERM)
    ms=$((50 + RANDOM % 1951))
    # A background job of a non-interactive shell starts with SIGINT ignored: put back to the
    # default (as in a terminal), else a SIGINT before the CLI's handler is installed is lost.
    # shellcheck disable=SC2086 # args: the command's words
    (cd "$d" && exec env --default-signal=INT "$CLI" $args >stdout 2>stderr) &
    pid=$!
    sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
    # Whether the CLI's handler was installed when the signal was sent (SigCgt of the process,
    # bit 1 for SIGINT (2), bit 14 for SIGTERM (15)): if not, 130/143 is item 15's start-up case.
    num=$([ "$sig" = INT ] && echo 2 || echo 15)
    cgt=$(awk '/^SigCgt/ { print $2 }' "/proc/$pid/status" 2>/dev/null)
    caught=$(((0x${cgt:-0} >> (num - 1)) & 1))
    t0=$(date +%s%N)
    kill -"$sig" "$pid" 2>/dev/null
    (sleep 30 && kill -9 "$pid" 2>/dev/null) &
    dog=$!
    wait "$pid"
    rc=$?
    stop=$((($(date +%s%N) - t0) / 1000000))
    kill "$dog" 2>/dev/null
    wait "$dog" 2>/dev/null
    [ "$stop" -gt "$slowest" ] && slowest=$stop
    # The empirical law's statistics line (stability prints it, no --quiet there) is not an error.
    nl=$(grep -vc ' delays, mean .*, sd ' "$d/stderr")
    why=""
    case $rc in
    0) ;;
    1) { [ "$nl" = 1 ] && grep -q interrupt "$d/stderr"; } ||
      why="exit 1, $nl lines: $(head -c 200 "$d/stderr" | tr '\n' ' ')" ;;
    130 | 143) [ "$caught" = 0 ] || why="killed by the signal (exit $rc) with its handler installed" ;;
    *) why="exit $rc: $(head -c 200 "$d/stderr" | tr '\n' ' ')" ;;
    esac
    [ -z "$why" ] && [ "$rc" != 0 ] && [ -s "$d/stdout" ] && [ "$name" != paper ] &&
      why="exit $rc with a standard output"
    [ -z "$why" ] && why=$(outputs_ok "$d" "$rc" "$outs")
    [ -z "$why" ] && [ "$stop" -gt 1000 ] && why="stopped $stop ms after the signal"
    echo "signals $name SIG$sig at ${ms} ms: exit $rc, stopped in $stop ms${why:+: $why}"
    verdict signals "$name SIG$sig at $ms ms" "$why"
  done
done

# ---------------------------------------------------------------- a disk that stays full
# The commands of the shim's campaign that write files; k among the writes the run makes.
pcmds=(
  "simulate-final|f.csv|simulate -N 6 --t-end 2 --final f.csv -q --threads 1"
  "simulate-h5md|t.h5|simulate -N 5 --t-end 1 --every 1 --output t.h5 -q --threads 1"
  "simulate-plot|p.png|simulate -N 6 --t-end 2 --plot p.png -q --threads 1"
  "sweep|s.h5 s.csv|sweep -N 5 --sigma 0,0.1 -R 2 --t-end 1 --output s.h5 --csv s.csv -q --threads 1"
  "continue|c.csv|continue -N 5 --sigma 0,0.1 --t-step 0.5 --csv c.csv -q"
  "stability-map|m.csv|stability-map --sigma 0.2 -a 0.5:3:3 --mu 0.5:3:3 --csv m.csv --threads 1 -q"
)
if [ -e "$SHIM" ]; then
  for line in "${pcmds[@]}"; do
    IFS='|' read -r name outs args <<<"$line"
    d="$root/count.$name"
    mkdir -p "$d"
    # shellcheck disable=SC2086
    (cd "$d" && LD_PRELOAD="$SHIM" DS_FAULT_CLASS=write DS_FAULT_REPORT="$d/report" \
      "$CLI" $args >/dev/null 2>&1)
    read -r _ calls _ <"$d/report"
    for ((i = 0; i < TRIALS; i++)); do
      n=$((n + 1))
      d="$root/p$n"
      mkdir -p "$d"
      k=$((1 + RANDOM % calls))
      # shellcheck disable=SC2086
      (cd "$d" && timeout 60 env LD_PRELOAD="$SHIM" DS_FAULT_CLASS=write DS_FAULT_K=$k \
        DS_FAULT_PERSIST=1 DS_FAULT_REPORT="$d/report" "$CLI" $args >stdout 2>stderr)
      rc=$?
      nl=$(wc -l <"$d/stderr")
      why=""
      hit=1
      [ -e "$d/report" ] && read -r _ _ hit _ <"$d/report"
      # Not reached (the count run's last call was an empty flush, not counted under
      # DS_FAULT_PERSIST): a run without a fault, exit 0 with every output.
      if [ "$rc" = 0 ] && [ "$hit" = 0 ]; then
        why=$(outputs_ok "$d" 0 "$outs")
      elif [ "$rc" != 1 ]; then
        why="exit $rc: $(head -c 200 "$d/stderr" | tr '\n' ' ')"
      elif [ "$nl" != 1 ] || ! grep -Eq "\.csv|\.h5|\.png|stdout|standard output|out of memory" "$d/stderr"; then
        why="$nl lines: $(head -c 200 "$d/stderr" | tr '\n' ' ')"
      fi
      [ -z "$why" ] && why=$(outputs_ok "$d" "$rc" "$outs")
      verdict persist "$name k=$k of $calls" "$why"
    done
  done
else
  echo "skip persist (no shim at $SHIM)"
fi

# ---------------------------------------------------------------- standard output on /dev/full
for args in "simulate -N 6 --t-end 2 --json -q" "stability -a 2 --mu 2 --sigma 0.2 --json" \
  "bifurcation --sigma 0,0.3 --json" "attractors -N 20 --t-end 20 --json -q" "simulate --help"; do
  n=$((n + 1))
  d="$root/f$n"
  mkdir -p "$d"
  # shellcheck disable=SC2086
  (cd "$d" && timeout 60 "$CLI" $args >/dev/full 2>stderr)
  rc=$?
  why=""
  { [ "$rc" = 1 ] && [ "$(wc -l <"$d/stderr")" = 1 ] && grep -Eq "stdout|standard output" "$d/stderr"; } ||
    why="exit $rc: $(head -c 200 "$d/stderr" | tr '\n' ' ')"
  verdict devfull "$args" "$why"
done

# ---------------------------------------------------------------- address space limits
for line in "${pcmds[@]}"; do
  IFS='|' read -r name outs args <<<"$line"
  for ((i = 0; i < TRIALS; i++)); do
    n=$((n + 1))
    d="$root/u$n"
    mkdir -p "$d"
    mb=$((150 + RANDOM % 251))
    # shellcheck disable=SC2086
    (cd "$d" && ulimit -v $((mb * 1024)) && exec timeout 60 "$CLI" $args >stdout 2>stderr)
    rc=$?
    why=""
    # GLib ends the process (SIGTRAP, exit 133) when it cannot start a thread (Pango's font
    # sorting under the plots' text): by design, counted apart as third-party.
    if [ "$rc" = 133 ] && grep -q "GLib-ERROR" "$d/stderr"; then
      third=$((third + 1))
      echo "third [ulimit] $name at $mb MB: $(head -c 160 "$d/stderr" | tr '\n' ' ')"
      continue
    fi
    case $rc in
    0) ;;
    1) grep -q "out of memory" "$d/stderr" || why="exit 1: $(head -c 200 "$d/stderr" | tr '\n' ' ')" ;;
    2) grep -Eq -- "--max-memory|--agents" "$d/stderr" || why="exit 2: $(head -c 200 "$d/stderr" | tr '\n' ' ')" ;;
    *) why="exit $rc: $(head -c 200 "$d/stderr" | tr '\n' ' ')" ;;
    esac
    [ -z "$why" ] && [ "$rc" -le 2 ] && [ "$(wc -l <"$d/stderr")" -gt 1 ] &&
      why="$(wc -l <"$d/stderr") lines on stderr"
    [ -z "$why" ] && why=$(outputs_ok "$d" "$rc" "$outs")
    verdict ulimit "$name at $mb MB (exit $rc)" "$why"
  done
done

total_fail=0
echo "class     tried promised failed"
for c in signals persist devfull ulimit; do
  printf '%-9s %5s %8s %6s\n' "$c" "${tried[$c]:-0}" "${promised[$c]:-0}" "${failed[$c]:-0}"
  total_fail=$((total_fail + ${failed[$c]:-0}))
done
echo "third-party ends (GLib, counted apart): $third"
echo "slowest stop after a signal: $slowest ms"
echo "machine attack: $total_fail failed"
[ "$total_fail" -eq 0 ]
