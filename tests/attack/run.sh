#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# run.sh - the hostile-user attack of issue 16, kept: every case of tests/attack/cases.sh runs the
# CLI in a fresh directory and checks the promise for its class: the exit code, exactly one line
# on stderr matching a pattern, the files that must exist afterwards and those that must not
# (nothing partial under an output name, no temporary left, no input overwritten).
#
#   bash tests/attack/run.sh [CLI]        (ctest runs it as `attack`)
#
# A case line (in cases.sh):  t CLASS EXIT 'STDERR-REGEX' 'MUST-EXIST...' 'MUST-NOT-EXIST...' ARGS...
# `pre 'shell'` before a case runs that shell code in the case's directory first (input files);
# `needs root` / `needs tmpfs` skip the following case with a message when that is not available;
# `outto PATH` sends the next case's standard output to PATH (/dev/full, a file in full/).
# At the end, one line per class (tried, promised, failed) and the closing "N passed, M failed".
set -u
CLI=${1:-${DS_CLI:-build/delayswarm}}
CLI=$(cd "$(dirname "$CLI")" && pwd)/$(basename "$CLI")
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
root=$(mktemp -d)
trap 'cleanup_mounts; rm -rf "$root"' EXIT
pass=0
fail=0
skip=0
declare -A tried promised failed
pre_cmd=""
need=""
jobs_max=$(nproc 2>/dev/null || echo 2)
ncase=0

# Mounts are made inside the case subshells: found again by their place under $root.
cleanup_mounts() {
  awk -v r="$root" '$2 ~ "^"r {print $2}' /proc/mounts | while read -r m; do umount "$m"; done
}

pre() { pre_cmd=$1; }
# Environment for the next case only: envs 'DS_TEST_SIGNAL_AT=setup'.
envs() { env_cmd=$1; }
env_cmd=""
needs() { need=$1; }
# Standard output of the next case into PATH instead of ./stdout: outto /dev/full.
outto() { out_cmd=$1; }
out_cmd=""

have() {
  case $1 in
  root) [ "$(id -u)" -eq 0 ] ;;
  tmpfs) [ "$(id -u)" -eq 0 ] && mkdir -p "$root/probe" && mount -t tmpfs -o size=64k tmpfs "$root/probe" 2>/dev/null &&
    umount "$root/probe" ;;
  *) command -v "$1" >/dev/null ;;
  esac
}

# A 1 MB tmpfs at ./full in the case directory (for disk-full cases); unmounted at exit.
mount_full() {
  mkdir -p full && mount -t tmpfs -o size=1m tmpfs full
}

# A 200 KB tmpfs at ./full with only 8 KB left (issue 30: outputs larger than the stdio buffer).
mount_nearly_full() {
  mkdir -p full && mount -t tmpfs -o size=200k tmpfs full &&
    { dd if=/dev/zero of=full/fill bs=4k 2>/dev/null || true; } && truncate -s -8k full/fill
}

t() {
  local class=$1 want=$2 re=$3 exist=$4 missing=$5
  shift 5
  ncase=$((ncase + 1))
  local dir="$root/c$ncase"
  mkdir -p "$dir"
  if [ -n "$need" ] && ! have "$need"; then
    echo "skip [$class] $* (needs $need)"
    skip=$((skip + 1))
    need=""
    pre_cmd=""
    env_cmd=""
    out_cmd=""
    return
  fi
  need=""
  # Cases run in parallel (as many at once as there are cores): each judges itself into
  # DIR/result, and the totals are added up at the end.
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
  run_case "$dir" "$class" "$want" "$re" "$exist" "$missing" "$pre_cmd" "$env_cmd" "$@" &
  pre_cmd=""
  env_cmd=""
  out_cmd=""
}

# run_case DIR CLASS EXIT REGEX EXIST MISSING PRE ENV ARGS...: runs one case, writes
# "CLASS ok" or "CLASS FAIL reason" to DIR/result.
run_case() {
  local dir=$1 class=$2 want=$3 re=$4 exist=$5 missing=$6 pre_c=$7 env_c=$8
  shift 8
  local why=""
  (
    cd "$dir" || exit 99
    if [ -n "$pre_c" ]; then eval "$pre_c" >/dev/null 2>&1 || exit 98; fi
    # shellcheck disable=SC2086
    env $env_c timeout 120 "$CLI" "$@" >"${out_cmd:-stdout}" 2>stderr </dev/null
    echo $? >rc
  )
  local rc nl
  rc=$(cat "$dir/rc" 2>/dev/null || echo setup-failed)
  nl=$(wc -l <"$dir/stderr" 2>/dev/null || echo 0)
  if [ "$rc" != "$want" ]; then
    why="exit $rc, want $want"
  elif [ "$want" != 0 ] && [ "$nl" -ne 1 ]; then
    why="$nl lines on stderr, want 1"
  elif [ -n "$re" ] && ! grep -Eq -- "$re" "$dir/stderr"; then
    why="stderr does not match /$re/"
  fi
  for f in $exist; do
    [ -z "$why" ] && [ ! -s "$dir/$f" ] && why="$f missing or empty"
  done
  for f in $missing; do
    [ -z "$why" ] && [ -e "$dir/$f" ] && why="$f exists"
  done
  # Nothing temporary is ever left behind.
  if [ -z "$why" ] && ls "$dir" | grep -q '\.tmp$'; then
    why="a .tmp file is left: $(ls "$dir" | grep '\.tmp$' | head -1)"
  fi
  if [ -z "$why" ]; then
    echo "$class ok" >"$dir/result"
  else
    printf '%s FAIL [%s] %s: %s; stderr: %s\n' "$class" "$class" "$*" "$why" \
      "$(head -c 300 "$dir/stderr" 2>/dev/null | tr '\n' ' ')" >"$dir/result"
  fi
}

# shellcheck source=cases.sh
source "$SRC/tests/attack/cases.sh"

wait
for r in "$root"/c*/result; do
  [ -e "$r" ] || continue
  read -r class verdict rest <"$r"
  tried[$class]=$((${tried[$class]:-0} + 1))
  if [ "$verdict" = ok ]; then
    pass=$((pass + 1))
    promised[$class]=$((${promised[$class]:-0} + 1))
  else
    fail=$((fail + 1))
    failed[$class]=$((${failed[$class]:-0} + 1))
    echo "FAIL $rest"
  fi
done

echo "class                tried promised failed"
for c in $(printf '%s\n' "${!tried[@]}" | sort); do
  printf '%-20s %5d %8d %6d\n' "$c" "${tried[$c]}" "${promised[$c]:-0}" "${failed[$c]:-0}"
done
[ $skip -gt 0 ] && echo "($skip cases skipped: not root or no tmpfs)"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
