#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_habits.sh - everyday habits of the command line (issue 26 item 7): did-you-mean for unknown
# commands and options, long options only in full (no silent prefix: `--sigm 0.1` used to run as
# --sigma), one overwrite rule for every output (refused unless --force), merge of an incomplete
# set of shards refused unless --allow-partial, stability-map's progress (a bar on a terminal,
# none with --quiet), and off a terminal one progress reporter per sweep (every line the same
# format; cli_progress's "NN% after" lines used to interleave with the sweep's own).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
CLI_ABS=$(realpath "$CLI")

# did_you_mean NAME SUGGESTION ARGS...: exit 2, one stderr line "unknown ...; did you mean X?".
did_you_mean() {
  local name=$1 want=$2
  shift 2
  "$CLI" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "unknown" "$tmp/err" &&
    grep -qF -- "did you mean $want?" "$tmp/err"; then
    ok "$name"
  else
    bad "$name" "rc=$rc $(cat "$tmp/err")"
  fi
}
did_you_mean "simulat -> simulate" simulate simulat
did_you_mean "--verison -> --version" --version --verison
did_you_mean "stabilty-map -> stability-map" stability-map stabilty-map
did_you_mean "simulate --tend -> --t-end" --t-end simulate --tend 3
did_you_mean "simulate --sigm 0.1: refused, did you mean --sigma" --sigma simulate --sigm 0.1 -N 5 --t-end 0 --final "$tmp/sigm.csv"
[ ! -e "$tmp/sigm.csv" ] && ok "--sigm 0.1 did not run" || bad "--sigm" "it ran"
did_you_mean "sweep --outptu -> --output" --output sweep --outptu "$tmp/x.h5"
did_you_mean "--sigm=0.1 (with =) refused too" --sigma simulate --sigm=0.1
check_usage "a word far from every option: no suggestion" "--zzzz-qqqq" "$CLI" simulate --zzzz-qqqq
grep -q "did you mean" "$tmp/err" && bad "far word" "suggested: $(cat "$tmp/err")" || ok "far word: no guess"
"$CLI" simulate -N 5 --t-end 0 --sigma=0.1 -q --final "$tmp/eq.csv" && ok "--sigma=0.1, full names, run" ||
  bad "full names" "refused"
# A value that looks like an option is a value, as getopt reads it: --final's value is "--x.csv".
(cd "$tmp" && "$CLI_ABS" simulate -N 5 --t-end 0 -q --final --x.csv) && [ -s "$tmp/--x.csv" ] &&
  ok "--final --x.csv: a value, not an option" || bad "option-like value" "refused"

# One overwrite rule: an existing output is refused (exit 2, one line naming its option, the file
# as it was), --force replaces it.
refused_then_forced() {
  local name=$1 opt=$2 file=$3
  shift 3
  echo keep >"$file"
  echo keep >"$tmp/keep"
  "$CLI" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF -- "$opt: '$file' exists; pass --force" "$tmp/err" &&
    cmp -s "$file" "$tmp/keep"; then
    ok "$name: an existing output refused, kept"
  else
    bad "$name refused" "rc=$rc $(cat "$tmp/err")"
  fi
  "$CLI" "$@" --force >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ $rc -eq 0 ] && ! cmp -s "$file" "$tmp/keep" && ok "$name --force: replaced" || bad "$name --force" "rc=$rc $(cat "$tmp/err")"
}
refused_then_forced "simulate --final" --final "$tmp/f.csv" simulate -N 5 --t-end 0 -q --final "$tmp/f.csv"
refused_then_forced "simulate --output" --output "$tmp/o.h5" simulate -N 5 --t-end 1 -q --output "$tmp/o.h5"
refused_then_forced "stability-map --csv" --csv "$tmp/m.csv" stability-map --sigma 0.1 -a 1:2:2 --mu 1:2:2 -q --csv "$tmp/m.csv"
refused_then_forced "view --output" --output "$tmp/v.html" view "$tmp/o.h5" --output "$tmp/v.html"
refused_then_forced "sweep --csv" --csv "$tmp/s.csv" sweep --sigma 0.1 -N 5 --t-end 1 -q --output "$tmp/s_$RANDOM.h5" --csv "$tmp/s.csv"
refused_then_forced "sweep --points-csv" --points-csv "$tmp/p.csv" sweep --sigma 0.1 -N 5 --t-end 1 -q --output "$tmp/p_$RANDOM.h5" --points-csv "$tmp/p.csv"
"$CLI" sweep --sigma 0.1 -N 5 --t-end 1 -q --output "$tmp/sw.h5" &&
  refused_then_forced "sweep --output" --output "$tmp/sw.h5" sweep --sigma 0.1 -N 5 --t-end 1 -q --output "$tmp/sw.h5"

# merge: two shards of four runs; one of them alone is refused unless --allow-partial.
for k in 0 1; do
  "$CLI" sweep --sigma 0.1,0.2 -R 2 -N 5 --t-end 1 -q --shard $k/2 --output "$tmp/sh$k.h5" || bad "shard $k" "failed"
done
"$CLI" merge "$tmp/sh0.h5" --output "$tmp/part.h5" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "only 2 of 4 runs are present" "$tmp/err" &&
  grep -q -- "--allow-partial" "$tmp/err" && [ ! -e "$tmp/part.h5" ] && [ ! -e "$tmp/part.h5.tmp" ] &&
  ok "merge of one shard of two: exit 2, one line, nothing written" || bad "partial merge" "rc=$rc $(cat "$tmp/err")"
"$CLI" merge "$tmp/sh0.h5" --output "$tmp/part.h5" --allow-partial 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/part.h5" ] && grep -q "2 of 4 runs present; the result is partial" "$tmp/err" &&
  ok "merge --allow-partial: the partial result, said so" || bad "merge --allow-partial" "rc=$rc $(cat "$tmp/err")"
"$CLI" merge "$tmp/sh0.h5" "$tmp/sh1.h5" --output "$tmp/all.h5" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && ok "merge of every shard: exit 0, silent" || bad "full merge" "rc=$rc $(cat "$tmp/err")"

# stability-map's progress: on a terminal (script(1) gives one) a bar that ends at all cells;
# --quiet: nothing. Off a terminal, a 9-cell map in well under 2 s prints nothing either.
if command -v script >/dev/null; then
  map="$CLI stability-map --sigma 0.1 -a 0.5:2:3 --mu 0.5:2:3 --csv $tmp/map.csv --force"
  script -qec "$map" /dev/null >"$tmp/tty" 2>&1
  grep -q "stability-map \[#*\] 100.0%  9/9 cells" "$tmp/tty" && ok "stability-map: a bar on a terminal, 9/9 cells" ||
    bad "stability-map bar" "$(tr '\r' '\n' <"$tmp/tty" | tail -3)"
  script -qec "$map --quiet" /dev/null >"$tmp/tty" 2>&1
  [ ! -s "$tmp/tty" ] && ok "stability-map --quiet: no progress" || bad "stability-map --quiet" "$(cat "$tmp/tty")"
else
  echo "skip stability-map on a terminal: no script(1)"
fi

# Off a terminal, one reporter: 150 runs over about 3 s (past the 2 s after which tenths are
# reported); every line is the sweep's "D/T runs" line or its closing line, the last count 150.
"$CLI" sweep --sigma 0.1:0.3:5 -R 30 -N 40 --t-end 40 --threads 1 --output "$tmp/one.h5" 2>"$tmp/err" >/dev/null
rc=$?
others=$(grep -cvE '^sweep: ([0-9]+/150 runs \(0 resumed\), [0-9.]+ runs/s, [0-9]+s left|150 runs in .*)$' "$tmp/err")
[ $rc -eq 0 ] && [ "$others" -eq 0 ] && grep -q "^sweep: 150/150 runs" "$tmp/err" &&
  ok "sweep off a terminal: one reporter ($(grep -c 'runs (' "$tmp/err") progress lines)" ||
  bad "sweep progress" "rc=$rc $(cat "$tmp/err")"
finish
