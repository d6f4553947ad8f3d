#!/usr/bin/env bash
# cli_sweep.sh - `delayswarm sweep` and `merge`: runs equal the same runs made one by one with
# simulate; 1 thread, 2 threads, 2 MPI ranks and two merged shards give the same results; a sweep
# killed with SIGKILL resumes to the same results; bad input exits 2 with one line and
# overwrites nothing; aggregates against hand-computed values.
set -u
CLI=${DS_CLI:-build/delayswarm}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }
# The wall time is the last column: the only one allowed to differ.
strip() { cut -d, -f1-17 "$1"; }

S=(-N 8 --sigma 0,0.2,0.4 -R 3 --t-end 12 --dt 0.02 --quiet)

"$CLI" sweep "${S[@]}" --threads 1 --output "$tmp/t1.h5" --csv "$tmp/t1.csv" \
  --points-csv "$tmp/p1.csv" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/t1.h5" ] && [ "$(wc -l <"$tmp/t1.csv")" -eq 10 ] &&
  [ ! -e "$tmp/t1.h5.journal" ] && ok "sweep: 9 runs, results and CSV, journal removed" ||
  bad "sweep" "rc=$rc $(cat "$tmp/err")"
head -1 "$tmp/t1.csv" | grep -q "sigma.*mean_distance.*state" && ok "CSV header" || bad "CSV header" "$(head -1 "$tmp/t1.csv")"

# Each run equals the same run made with simulate (window default: last 20%).
all=1
while IFS=, read -r run point real N a mu sigma seed dseed md state rest; do
  [ "$run" = run ] && continue
  got=$("$CLI" simulate -N "$N" -a "$a" --mu "$mu" --sigma "$sigma" --seed "$seed" \
    --delay-seed "$dseed" --t-end 12 --dt 0.02 --json --quiet |
    sed 's/^{"mean_distance":\([^,]*\),.*/\1/')
  [ "$got" = "$md" ] || { all=0; echo "# run $run: sweep $md simulate $got"; }
done <"$tmp/t1.csv"
[ $all -eq 1 ] && ok "each sweep run equals simulate with its seeds (bit for bit)" || bad "sweep vs simulate" "differ"

"$CLI" sweep "${S[@]}" --threads 2 --output "$tmp/t2.h5" --csv "$tmp/t2.csv"
cmp -s <(strip "$tmp/t1.csv") <(strip "$tmp/t2.csv") && ok "1 and 2 threads: identical results" ||
  bad "threads" "differ"

"$CLI" sweep "${S[@]}" --shard 0/2 --output "$tmp/s0.h5"
"$CLI" sweep "${S[@]}" --shard 1/2 --output "$tmp/s1.h5"
"$CLI" merge "$tmp/s1.h5" "$tmp/s0.h5" --output "$tmp/m.h5" --csv "$tmp/m.csv" 2>"$tmp/err"
cmp -s <(strip "$tmp/t1.csv") <(strip "$tmp/m.csv") && ok "two shards merged: identical results" ||
  bad "shards" "$(cat "$tmp/err")"

if command -v mpirun >/dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  timeout 120 mpirun --oversubscribe -n 2 "$CLI" sweep "${S[@]}" --output "$tmp/mpi.h5" \
    --csv "$tmp/mpi.csv" >"$tmp/mpiout" 2>&1
  rc=$?
  cmp -s <(strip "$tmp/t1.csv") <(strip "$tmp/mpi.csv") && ok "2 MPI ranks: identical results" ||
    bad "mpi" "rc=$rc $(tail -5 "$tmp/mpiout")"
else
  bad "mpi" "mpirun not installed (openmpi-bin)"
fi

# Kill -9 part way, resume, compare.
# Long enough (30 runs of ~0.15 s) that the kill lands part way on a fast machine.
L=(-N 40 --sigma 0:0.3:6 -R 5 --t-end 150 --quiet --threads 2 --output "$tmp/k.h5" --csv "$tmp/k.csv")
"$CLI" sweep "${L[@]}" &
pid=$!
for _ in $(seq 1 100); do
  [ -s "$tmp/k.h5.journal" ] && [ "$(grep -vc '^#' "$tmp/k.h5.journal")" -ge 3 ] && break
  sleep 0.1
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
partial=$(grep -vc '^#' "$tmp/k.h5.journal" 2>/dev/null || echo 0)
[ ! -e "$tmp/k.h5" ] && [ "$partial" -ge 1 ] && ok "SIGKILL: no results file, $partial runs journaled" ||
  bad "kill" "partial=$partial $(ls "$tmp")"
"$CLI" sweep "${L[@]}" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- --resume "$tmp/err" && ok "restart without --resume refused" || bad "no resume" "$(cat "$tmp/err")"
"$CLI" sweep "${L[@]}" --resume 2>"$tmp/err"
rc=$?
"$CLI" sweep "${L[@]/$tmp\/k/$tmp/ku}" --output "$tmp/ku.h5" --csv "$tmp/ku.csv"
[ $rc -eq 0 ] && cmp -s <(strip "$tmp/k.csv") <(strip "$tmp/ku.csv") &&
  ok "resumed sweep equals the uninterrupted one" || bad "resume" "rc=$rc $(cat "$tmp/err")"

# Aggregates by hand: count rings per sigma in the CSV, Wilson interval via awk.
awk -F, 'NR > 1 { n[$7]++; if ($11 == "ring") k[$7]++ }
  END { z = 1.959963984540054; for (s in n) { p = k[s] / n[s]; c = (p + z*z/(2*n[s])) / (1 + z*z/n[s]);
    h = z * sqrt(p*(1-p)/n[s] + z*z/(4*n[s]*n[s])) / (1 + z*z/n[s]); lo = c - h; if (lo < 0 || k[s] == 0) lo = 0;
    printf "%.12f %.12f %.12f\n", s, p, lo } }' "$tmp/k.csv" | sort >"$tmp/hand"
"$CLI" sweep "${L[@]}" --resume --points-csv "$tmp/kp.csv" 2>/dev/null
awk -F, 'NR > 1 { printf "%.12f %.12f %.12f\n", $5, $12, $13 }' "$tmp/kp.csv" | sort >"$tmp/mine"
cmp -s "$tmp/hand" "$tmp/mine" && ok "per-point fraction and Wilson interval match hand computation" ||
  bad "aggregates" "$(paste "$tmp/hand" "$tmp/mine")"

# Bad input: exit 2, one line naming the option, nothing overwritten.
cp "$tmp/t1.h5" "$tmp/keep.h5"
expect_usage() {
  local name=$1 opt=$2
  shift 2
  "$CLI" sweep --quiet "$@" >/dev/null 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -q -- "$opt" "$tmp/err"; then ok "$name"; else
    bad "$name" "rc=$rc $(cat "$tmp/err")"; fi
}
expect_usage "empty range" --sigma --sigma 0.5:0.1:10 --output "$tmp/x.h5"
expect_usage "R < 1" --realizations -R 0 --output "$tmp/x.h5"
expect_usage "shard k >= K" --shard --shard 2/2 --output "$tmp/x.h5"
expect_usage "negative sigma in list" --sigma --sigma 0,-0.1 --output "$tmp/x.h5"
expect_usage "N < 2 in list" --agents -N 1,5 --output "$tmp/x.h5"
expect_usage "existing results without --force" --output "${S[@]}" --output "$tmp/keep.h5"
expect_usage "results of another sweep passed to --resume" --resume -N 9 --sigma 0 -R 2 --t-end 5 --resume --output "$tmp/keep.h5"
printf 'garbage\n' >"$tmp/g.h5.journal"
expect_usage "unreadable journal passed to --resume" --resume "${S[@]}" --resume --output "$tmp/g.h5"
cmp -s "$tmp/t1.h5" "$tmp/keep.h5" && ok "nothing overwritten by refused runs" || bad "overwrite" "changed"

# On a terminal the progress bar shows the count and the rate (script(1), from Debian's essential
# bsdutils, gives the sweep a pseudo-terminal).
script -qc "$CLI sweep -N 8 --sigma 0,0.2 -R 3 --t-end 12 --dt 0.02 --output $tmp/tty.h5" /dev/null \
  >"$tmp/tty" 2>&1 </dev/null
tr '\r' '\n' <"$tmp/tty" | grep -Eq '^sweep \[#+\] 100\.0%  6/6 runs, [0-9.]+ runs/s' &&
  ok "terminal progress bar: count and runs/s" || bad "terminal progress bar" "$(tr '\r' '\n' <"$tmp/tty" | head -3)"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
