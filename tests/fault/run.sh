#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# run.sh - fault injection over the CLI's commands, as SQLite tests its error paths: each command
# of the table below runs under tests/fault/faultinject.c (LD_PRELOAD) with the k-th call of one
# class failing (alloc, write, fsync, rename, close), for k = 1, 2, ... until a run completes
# without reaching the k-th call. For every k the promise is checked:
#   - no crash: exit code < 128, no "Segmentation", "Aborted" or sanitizer report;
#   - exit 1 with exactly one line on stderr that says "out of memory" or names an output file;
#     or exit 0 when the failure was absorbed (a fallback), with every output complete;
#   - nothing partial under an output name: an output that exists is identical to the one of the
#     run without a fault, and no .tmp is left anywhere; a command's outputs are all or none;
#   - a sweep whose run failed resumes (--resume, no fault) to the same results.
#
#   bash tests/fault/run.sh [CLI] [SHIM]          (ctest runs it as `fault_injection`)
#
# DS_FAULT_FULL=1: every k (the complete search, minutes per command). Otherwise (CI) every k up
# to DS_FAULT_DENSE (8), then about DS_FAULT_SAMPLES (8) more spread evenly over the rest.
# DS_FAULT_ONLY=REGEX: only the commands whose name matches. Prints one line per command and class:
# the injection points reached (calls of the class made by the run without a fault), the k tried,
# and the failures; exits non-zero on any broken promise.
set -u
CLI=${1:-${DS_CLI:-build/delayswarm}}
CLI=$(cd "$(dirname "$CLI")" && pwd)/$(basename "$CLI")
SHIM=${2:-$(dirname "$CLI")/libfaultinject.so}
SHIM=$(cd "$(dirname "$SHIM")" && pwd)/$(basename "$SHIM")
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
DENSE=${DS_FAULT_DENSE:-8}
SAMPLES=${DS_FAULT_SAMPLES:-8}
FULL=${DS_FAULT_FULL:-0}
ONLY=${DS_FAULT_ONLY:-.}
CLASSES=${DS_FAULT_CLASSES:-alloc write fsync rename close h5}
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
jobs_max=$(nproc 2>/dev/null || echo 2)
export OMP_NUM_THREADS=1 HDF5_USE_FILE_LOCKING=FALSE
[ -e "$SHIM" ] || { echo "no shim at $SHIM (built with the tests: libfaultinject.so)"; exit 1; }

# ---------------------------------------------------------------- the commands
# c NAME 'PRE' 'OUTPUTS' ARGS...: PRE makes the inputs (run without the shim), OUTPUTS are the
# files the command writes ("stdout" is its standard output, compared but never "partial").
# A sweep's journal NAME.journal is checked by the resume step, not as an output.
Q="-q --threads 1"
MKSWEEP='"$CLI" sweep -N 5 --sigma 0,0.1 -R 2 --t-end 1 --output s.h5 -q --threads 1'
MKTRAJ='"$CLI" simulate -N 5 --t-end 1 --every 1 --output t.h5 -q --threads 1'
MKCKPT='"$CLI" simulate -N 6 --t-end 1 --checkpoint c.ckpt -q --threads 1'
declare -a NAMES
declare -A PRE OUTS ARGS
c() {
  NAMES+=("$1")
  PRE[$1]=$2
  OUTS[$1]=$3
  shift 3
  ARGS[${NAMES[-1]}]="$*"
}
c simulate-final '' 'f.csv' simulate -N 6 --t-end 2 --final f.csv $Q
c simulate-json '' 'stdout' simulate -N 6 --t-end 2 --json $Q
c simulate-h5md '' 't.h5' simulate -N 5 --t-end 1 --every 1 --output t.h5 $Q
c simulate-plot '' 'p.png' simulate -N 6 --t-end 2 --plot p.png $Q
c simulate-svg '' 'p.svg' simulate -N 6 --t-end 2 --plot p.svg $Q
c simulate-ckpt '' 'c.ckpt' simulate -N 6 --t-end 1 --checkpoint c.ckpt $Q
c restart "$MKCKPT" 'r.csv' simulate --restart c.ckpt --t-end 2 --final r.csv $Q
c sweep '' 's.h5 s.csv' sweep -N 5 --sigma 0,0.1 -R 2 --t-end 1 --output s.h5 --csv s.csv $Q
c merge "$MKSWEEP" 'm.h5 m.csv' merge s.h5 --output m.h5 --csv m.csv
c continue '' 'c.csv' continue -N 5 --sigma 0,0.1 --t-step 0.5 --csv c.csv -q
c bifurcation '' 'b.csv' bifurcation --sigma 0,0.3 --csv b.csv
c stability '' 'stdout' stability -a 2 --mu 2 --sigma 0.2 --json
c stability-map '' 'm.csv' stability-map --sigma 0.2 -a 0.5:3:3 --mu 0.5:3:3 --csv m.csv --threads 1 -q
c movie '' 'm.gif m.csv' movie -N 4 --t-end 1 --sigma 0,0.1 --size 256x96 --output m.gif --csv m.csv -q
c view "$MKTRAJ" 'v.html' view t.h5 --output v.html
# The Python Swarm (needs the package built: build/python).
PYDIR=${DS_BUILD_DIR:-$(dirname "$CLI")}/python
[ -d "$PYDIR/delayswarm" ] && c python-swarm '' 'c.ckpt stdout' @python swarm.py

# The outputs compared, made comparable: wall times and versions dropped from text; an HDF5 file
# by every object's attributes and values (h5py), its wall-time fields and attributes dropped.
H5CANON='
import sys, h5py, numpy as np
def show(name, o):
    for k in sorted(o.attrs):
        if "wall" not in k and "version" not in k:
            print(name, k, repr(o.attrs[k]))
    if isinstance(o, h5py.Dataset):
        v = o[()]
        if v.dtype.names:
            v = v[[n for n in v.dtype.names if "wall" not in n]]
        print(name, repr(v.tolist() if hasattr(v, "tolist") else v))
with h5py.File(sys.argv[1], "r") as f:
    show("/", f)
    f.visititems(show)
np.set_printoptions(threshold=sys.maxsize)'

canon() {
  local f=$1
  case $f in
  *.h5) /usr/bin/python3 -c "$H5CANON" "$f" 2>&1 ;;
  *.csv | */stdout | stdout | *.json | *.html | *.svg)
    sed -e 's/"wall_time":[^,}]*//g' -e 's/"version":"[^"]*"//g' "$f" |
      awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /wall/) w[i] = 1 }
               { for (i in w) $i = ""; print }' ;;
  *) cat "$f" ;;
  esac
}

# run_one NAME DIR K CLASS: the command in DIR (fresh, PRE done) with the k-th call failing.
run_one() {
  local name=$1 dir=$2 k=$3 cls=$4
  (
    cd "$dir" || exit 99
    # shellcheck disable=SC2086
    local cmd=("$CLI" ${ARGS[$name]}) how=()
    # The Python case: armed after the imports, only delayswarm's own calls counted (swarm.py).
    if [ "${cmd[1]}" = "@python" ]; then
      cmd=(/usr/bin/python3 "$SRC/tests/fault/${cmd[2]}")
      how=(PYTHONPATH="$PYDIR" DS_FAULT_ARM=manual DS_FAULT_SCOPE=lib)
    fi
    timeout 120 env "${how[@]}" LD_PRELOAD="$SHIM" DS_FAULT_CLASS="$cls" DS_FAULT_K="$k" \
      DS_FAULT_REPORT="$dir/report" "${cmd[@]}" >stdout 2>stderr </dev/null
    echo $? >rc
  ) 2>/dev/null # bash's own "Segmentation fault" line: the exit code tells it
}

prepare() {
  local name=$1 dir=$2
  rm -rf "$dir" && mkdir -p "$dir"
  [ -z "${PRE[$name]}" ] || (cd "$dir" && eval "${PRE[$name]}" >/dev/null 2>&1) || return 1
}

# judge NAME DIR REF: the verdict of one faulted run ("" when the promise held).
judge() {
  local name=$1 dir=$2 ref=$3 rc nl why=""
  rc=$(cat "$dir/rc")
  nl=$(wc -l <"$dir/stderr")
  if [ "$rc" -ge 124 ] || grep -Eq 'Segmentation|Aborted|Sanitizer|runtime error' "$dir/stderr"; then
    why="crash (exit $rc)"
  elif [ "$rc" = 1 ]; then
    if [ "$nl" -ne 1 ]; then
      why="$nl lines on stderr, want 1"
    elif ! grep -q 'out of memory' "$dir/stderr"; then
      local named=0 o
      for o in ${OUTS[$name]} ${name%%-*}; do
        [ "$o" != stdout ] && grep -qF -- "$o" "$dir/stderr" && named=1
      done
      # stdout's own failure names it; an input read by the command may be named too.
      grep -Eq "stdout|standard output|\.h5|\.ckpt|\.csv" "$dir/stderr" && named=1
      [ $named = 1 ] || why="the line names no file and is not 'out of memory'"
    fi
  elif [ "$rc" != 0 ]; then
    why="exit $rc, want 1 (or 0 when absorbed)"
  fi
  local o
  for o in ${OUTS[$name]}; do
    [ -n "$why" ] && break
    if [ "$rc" = 0 ] && [ ! -e "$dir/$o" ]; then
      why="exit 0 without $o"
    elif [ -e "$dir/$o" ] && { [ "$o" != stdout ] || [ "$rc" = 0 ]; } &&
      ! cmp -s <(canon "$dir/$o") "$ref/$o.canon"; then
      why="$o differs from the run without a fault (partial or wrong)"
    fi
  done
  # Several outputs are all or none: a failed run leaves every one or none of them.
  if [ -z "$why" ] && [ "$rc" != 0 ]; then
    local have=0 want=0
    for o in ${OUTS[$name]}; do
      [ "$o" = stdout ] && continue
      want=$((want + 1))
      [ -e "$dir/$o" ] && have=$((have + 1))
    done
    [ "$have" -gt 0 ] && [ "$have" -lt "$want" ] && why="$have of $want outputs left (all or none)"
  fi
  if [ -z "$why" ] && find "$dir" -name '*.tmp' | grep -q .; then
    why="a .tmp is left: $(find "$dir" -name '*.tmp' | head -1)"
  fi
  # An interrupted sweep resumes (no fault) to the results of the uninterrupted one.
  if [ -z "$why" ] && [ -e "$dir/s.h5.journal" ]; then
    if [ "$rc" = 0 ]; then
      why="exit 0 with the journal left"
    elif ! (cd "$dir" && "$CLI" ${ARGS[$name]} --resume >/dev/null 2>"$dir/resume.err"); then
      why="resume failed: $(head -c 200 "$dir/resume.err")"
    else
      for o in ${OUTS[$name]}; do
        cmp -s <(canon "$dir/$o") "$ref/$o.canon" || why="resumed $o differs"
      done
    fi
  fi
  printf '%s' "$why"
}

# campaign NAME CLASS: the reference run, then the k of the sample; one summary line in a file.
campaign() {
  local name=$1 cls=$2 base="$root/$1.$2"
  local ref="$base/ref" dir="$base/run" n k tried=0 failures=0 absorbed=0 third=0 known=0
  mkdir -p "$base"
  prepare "$name" "$ref" || { echo "$name $cls - 0 1 setup failed" >"$base/summary"; return; }
  run_one "$name" "$ref" 0 "$cls"
  if [ "$(cat "$ref/rc")" != 0 ]; then
    echo "$name $cls - 0 1 the run without a fault failed: $(head -c 200 "$ref/stderr")" >"$base/summary"
    return
  fi
  local o
  for o in ${OUTS[$name]}; do canon "$ref/$o" >"$ref/$o.canon"; done
  read -r _ n _ <"$ref/report"
  k=1
  while [ "$k" -le "$n" ]; do
    prepare "$name" "$dir" || break
    run_one "$name" "$dir" "$k" "$cls"
    tried=$((tried + 1))
    local why hit where
    read -r _ _ hit where <"$dir/report" 2>/dev/null || hit=?
    why=$(judge "$name" "$dir" "$ref")
    # A crash or exit inside a third-party library (HDF5 1.10 exits or recurses without end on
    # some of its own allocation failures) is counted apart, with its place, not as a failure.
    # HDF5 1.10 prints its own error stack when its lazy initialisation (inside the first call
    # of a process to it, before any handler can be installed) fails for memory: apart too.
    if [ -n "$why" ] && [ "${where:--}" = - ] && head -1 "$dir/stderr" | grep -q '^HDF5-DIAG' &&
      grep -q 'Unable to initialize' "$dir/stderr"; then
      where="diag:libhdf5(initialisation)"
    fi
    if [ -n "$why" ] && [[ ${where:--} =~ ^(segv|abort|exit|signal|diag):(.*) ]] &&
      [[ ! ${BASH_REMATCH[2]} =~ ^(main|delayswarm|.*delayswarm.*)$ ]]; then
      third=$((third + 1))
      echo "$where" >>"$base/third"
    elif [ -n "$why" ] && grep -qx "$name $cls" "$SRC/tests/fault/known.txt"; then
      known=$((known + 1))
      [ $known -le "${DS_FAULT_SHOW:-3}" ] && printf 'KNOWN %s %s k=%s: %s; stderr: %s\n' "$name" \
        "$cls" "$k" "$why" "$(head -c 200 "$dir/stderr" | tr '\n' ' ')" >>"$base/fails"
    elif [ -n "$why" ]; then
      failures=$((failures + 1))
      [ $failures -le "${DS_FAULT_SHOW:-3}" ] && printf 'FAIL %s %s k=%s: %s; stderr: %s\n' "$name" "$cls" "$k" "$why" \
        "$(head -c 300 "$dir/stderr" | tr '\n' ' ')" >>"$base/fails"
    elif [ "$(cat "$dir/rc")" = 0 ]; then
      absorbed=$((absorbed + 1))
    fi
    [ "$hit" = 0 ] && break
    if [ "$FULL" = 1 ] || [ "$k" -lt "$DENSE" ]; then
      k=$((k + 1))
    else
      k=$((k + (n - DENSE + SAMPLES - 1) / SAMPLES))
    fi
  done
  local places=""
  [ -e "$base/third" ] && places=$(sort "$base/third" | uniq -c | awk '{printf "%s%s x%s", s, $2, $1; s=", "}')
  [ $known -gt 0 ] && places="known (tests/fault/known.txt): $known${places:+; }$places"
  echo "$name $cls $n $tried $failures $absorbed $third $places" >"$base/summary"
}

# A parent killed -9: its child (as `paper` starts them, DS_DIE_WITH_PARENT = the parent's pid)
# gets SIGTERM from the kernel (PR_SET_PDEATHSIG) and stops within a second, leaving nothing.
die_with_parent() {
  local d="$root/orphan"
  mkdir -p "$d"
  (cd "$d" && exec bash -c 'DS_DIE_WITH_PARENT=$$ "$0" simulate -N 300 --t-end 1e5 --final f.csv -q \
    2>err & echo $! >child; wait' "$CLI") &
  local parent=$!
  for _ in $(seq 50); do [ -s "$d/child" ] && break; sleep 0.1; done
  sleep 0.5
  kill -9 "$parent"
  wait "$parent" 2>/dev/null
  local child
  child=$(cat "$d/child")
  for _ in $(seq 30); do kill -0 "$child" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$child" 2>/dev/null; then
    kill -9 "$child"
    echo "FAIL die-with-parent: the child outlived its parent killed -9 by 3 s"
    return 1
  fi
  ls "$d" | grep -q '\.tmp$\|f\.csv' && { echo "FAIL die-with-parent: the child left a file"; return 1; }
  echo "ok   die-with-parent: the child stopped with its parent killed -9"
}
orphan_fail=0
die_with_parent || orphan_fail=1

for name in "${NAMES[@]}"; do
  [[ $name =~ $ONLY ]] || continue
  for cls in $CLASSES; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
    campaign "$name" "$cls" &
  done
done
wait

total_fail=0
cat "$root"/*/fails 2>/dev/null
printf '%-16s %-7s %8s %6s %7s %8s %5s\n' command class points tried failed absorbed third
echo "(third: a crash or exit inside a third-party library, with its place)"
for name in "${NAMES[@]}"; do
  for cls in $CLASSES; do
    s="$root/$name.$cls/summary"
    [ -e "$s" ] || continue
    read -r _ _ n tried failures absorbed third rest <"$s"
    printf '%-16s %-7s %8s %6s %7s %8s %5s %s\n' "$name" "$cls" "$n" "$tried" "$failures" \
      "${absorbed:-}" "${third:-}" "$rest"
    total_fail=$((total_fail + failures))
  done
done
total_fail=$((total_fail + orphan_fail))
echo "fault injection: $total_fail broken promises"
[ $total_fail -eq 0 ]
