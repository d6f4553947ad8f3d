# SPDX-License-Identifier: BSD-3-Clause
# cli_lib.bash - what the command line's shell tests (tests/cli_*.sh) share, sourced by each
# before its cases: set -u; CLI, the binary (DS_CLI, else build/delayswarm); tmp, a temporary
# directory removed on exit; the counters pass and fail with ok NAME and bad NAME WHY, one line
# each; check_usage, the bad-usage contract; sized, the sizes under the sanitizers; signal_run, a
# command signalled while it runs; finish, the summary line whose status, last in a script, is the script's exit code (0 when nothing failed,
# else 1).
# Named .bash, not .sh: CMakeLists.txt makes a test of every tests/*.sh.
# shellcheck shell=bash disable=SC2034 # CLI is the sourcing script's
set -u
CLI=${DS_CLI:-build/delayswarm}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }

# check_usage NAME OPTION-NAMED COMMAND ARGS...: the command exits 2 with exactly one stderr line,
# naming OPTION (its stdout and stderr left in $tmp/out and $tmp/err).
check_usage() {
  local name=$1 opt=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "$opt" "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc lines=$lines stderr: $(head -c 300 "$tmp/err")"
  fi
}

# sized FULL SMALL: FULL, or SMALL in the sanitizer builds (DS_SANITIZED=1, which CMakeLists.txt
# sets for their tests): a smaller N, fewer frames or a shorter --t-end through the same code
# paths, so that CI's two sanitizer passes fit its time (docs/testing.md, "Sizes under the
# sanitizers"; scripts/coverage-compare.sh shows the line coverage of src/ does not fall).
sized() {
  if [ "${DS_SANITIZED:-0}" = 1 ]; then echo "$2"; else echo "$1"; fi
}

# signal_run SIGNAL AFTER GRACE ARGS...: runs "$CLI" ARGS (stdout to $tmp/out, stderr to
# $tmp/err), sends SIGNAL AFTER seconds in, and waits; a command not ended GRACE seconds after the
# signal is killed (so a test of an ignored signal stays short). Sets rc, its exit status, and ms,
# the milliseconds from the signal to its end.
signal_run() {
  local sig=$1 after=$2 grace=$3
  shift 3
  "$CLI" "$@" >"$tmp/out" 2>"$tmp/err" &
  local pid=$!
  sleep "$after"
  kill "-$sig" "$pid"
  local t0
  t0=$(date +%s%N)
  (sleep "$grace" && kill -9 "$pid" 2>/dev/null) &
  local watchdog=$!
  wait "$pid"
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  kill "$watchdog" 2>/dev/null
  wait "$watchdog" 2>/dev/null
}

# finish: "P passed, F failed"; true when nothing failed.
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
