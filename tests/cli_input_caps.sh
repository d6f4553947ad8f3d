#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_input_caps.sh - every text input is read within the run's memory budget (issue 30, Deliver
# 5): a file of more than ds_text_input_max(max_memory) bytes (a quarter of --max-memory) is
# refused before it is read, exit 2, one line naming the option and the limit; a file of exactly
# that size is not refused for its size; a sweep journal with a line beyond it is refused, exit 2,
# naming the journal; and /dev/zero as every text input ends with exit 2 and one line naming the
# option (a line cap, never an unbounded read).
# The oracle of the cap: --max-memory is in GB, 2^30 bytes each, truncated to bytes; a quarter of
# it, truncated (computed here with awk, independently of the library).
# Liveness only, no timed assertion: a run still going after 20 s is killed and counted as failed.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

GB=0.0001
cap=$(awk -v g=$GB 'BEGIN { b = int(g * 1073741824); printf "%d", int(b / 4) }')

# file_of SIZE PATH: a one-column CSV of exactly SIZE bytes ("1" lines, the last "1" padded with
# as many "2" as the size needs), SIZE >= 4.
file_of() {
  local size=$1 path=$2 n=$((($1 - 2) / 2)) pad
  pad=$(($1 - 2 * n - 2))
  { yes 1 | head -n "$n"; printf '1%s\n' "$(head -c "$pad" /dev/zero | tr '\0' 2)"; } >"$path"
  [ "$(wc -c <"$path")" -eq "$size" ] || echo "file_of: $path is not $size bytes" >&2
}

# over NAME OPTION ARGS...: the command exits 2 with one line naming OPTION, the cap and
# --max-memory.
over() {
  local name=$1 opt=$2
  shift 2
  timeout 20 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "^delayswarm: $opt: " "$tmp/err" &&
    grep -q -- "more than the $cap allowed" "$tmp/err" && grep -q -- "--max-memory" "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc lines=$lines stderr: $(head -c 300 "$tmp/err")"
  fi
}

# at NAME ARGS...: the file of exactly the cap is read: no refusal for its size.
at() {
  local name=$1
  shift
  timeout 20 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -lt 124 ] && ! grep -q "allowed (a text input" "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc stderr: $(head -c 300 "$tmp/err")"
  fi
}

file_of $((cap + 1)) "$tmp/big.csv"
file_of "$cap" "$tmp/cap.csv"
run=(simulate -N 5 --t-end 1 --max-memory "$GB" -q)
for o in --initial --delays; do
  over "simulate $o, a file of cap + 1 bytes" "$o" "$CLI" "${run[@]}" "$o" "$tmp/big.csv"
  at "simulate $o, a file of exactly the cap" "$CLI" "${run[@]}" "$o" "$tmp/cap.csv"
done
over "simulate --graph file:, cap + 1" --graph "$CLI" "${run[@]}" --graph "file:$tmp/big.csv"
at "simulate --graph file:, the cap" "$CLI" "${run[@]}" --graph "file:$tmp/cap.csv"
over "simulate --history wave:, cap + 1" --history "$CLI" "${run[@]}" --history "wave:$tmp/big.csv"
over "simulate empirical:file=, cap + 1" --delay-law "$CLI" "${run[@]}" \
  --delay-law "empirical:file=$tmp/big.csv"
at "simulate empirical:file=, the cap" "$CLI" "${run[@]}" --delay-law "empirical:file=$tmp/cap.csv"
over "sweep empirical:file=, cap + 1" --delay-law "$CLI" sweep -N 5 --sigma 0 -R 1 --t-end 1 \
  --max-memory $GB -q --output "$tmp/s.h5" --delay-law "empirical:file=$tmp/big.csv"
at "sweep empirical:file=, the cap" "$CLI" sweep -N 5 --sigma 0 -R 1 --t-end 1 \
  --max-memory $GB -q --output "$tmp/s2.h5" --delay-law "empirical:file=$tmp/cap.csv"

# A journal whose header has a line longer than the cap: refused naming it, the file kept.
{
  echo "# delayswarm sweep journal 3"
  printf '#%s\n' "$(head -c "$cap" /dev/zero | tr '\0' x)"
} >"$tmp/j.h5.journal"
cp "$tmp/j.h5.journal" "$tmp/j.keep"
for how in "" --resume; do
  # shellcheck disable=SC2086 # $how: no option or one
  check_usage "sweep $how: a journal line beyond the cap" "j.h5.journal' has a line of more than $cap" \
    "$CLI" sweep -N 5 --sigma 0 -R 1 --t-end 1 --max-memory $GB -q --output "$tmp/j.h5" $how
done
if cmp -s "$tmp/j.h5.journal" "$tmp/j.keep"; then
  ok "the refused journal is kept"
else
  bad "the refused journal is kept" "changed or removed"
fi

# /dev/zero as every text input: exit 2, one line naming the option.
zero() {
  local name=$1 opt=$2
  shift 2
  timeout 20 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "^delayswarm: $opt: " "$tmp/err" &&
    grep -q /dev/zero "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc lines=$lines stderr: $(head -c 300 "$tmp/err")"
  fi
}
sim=(simulate -N 5 --t-end 1 -q)
for o in --initial --delays; do zero "/dev/zero as $o" "$o" "$CLI" "${sim[@]}" "$o" /dev/zero; done
zero "/dev/zero as --graph file:" --graph "$CLI" "${sim[@]}" --graph file:/dev/zero
zero "/dev/zero as --history wave:" --history "$CLI" "${sim[@]}" --history wave:/dev/zero
for cmd in simulate stability bifurcation meanfield; do
  extra=()
  [ "$cmd" = simulate ] && extra=(-N 5 --t-end 1 -q)
  [ "$cmd" = stability ] && extra=(-a 2)
  zero "/dev/zero as $cmd's empirical:file=" --delay-law "$CLI" $cmd "${extra[@]}" \
    --delay-law empirical:file=/dev/zero
done
zero "/dev/zero as sweep's empirical:file=" --delay-law "$CLI" sweep -N 5 --sigma 0 -R 1 \
  --t-end 1 -q --output "$tmp/z.h5" --delay-law empirical:file=/dev/zero
zero "/dev/zero as sweep's --continuation" --continuation "$CLI" sweep -N 5 --sigma 0,0.1 -R 1 \
  --t-end 1 -q --output "$tmp/z2.h5" --plot-dir "$tmp/figs" --continuation /dev/zero
finish
