#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_sweep.sh - `delayswarm sweep` and `merge`: runs equal the same runs made one by one with
# simulate; 1 thread, 2 threads, 2 MPI ranks and two merged shards give the same results; a sweep
# killed with SIGKILL resumes to the same results; bad input exits 2 with one line and
# overwrites nothing; aggregates against hand-computed values; merge and --resume refuse another
# sweep naming the first differing parameter (one case per parameter, and the issue's case whose
# two sweeps shared a signature), another shard's journal and a duplicated run; colliding paths,
# oversized points and counts are refused before anything is written; a journal without a
# complete header blocks nothing.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
# The wall time is the last column: the only one allowed to differ.
strip() { cut -d, -f1-22 "$1"; }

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
# Long enough (30 runs of ~0.15 s) that the kill lands part way on a fast machine. Under the
# sanitizers (sized, cli_lib.bash), whose steps are ~20x slower, N = 20 to t = 60 (a tenth of
# the work) are as long.
kn=$(sized 40 20)
kt=$(sized 150 60)
L=(-N "$kn" --sigma 0:0.3:6 -R 5 --t-end "$kt" --quiet --threads 2 --output "$tmp/k.h5" --csv "$tmp/k.csv")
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


# The issue's case: 200 values of a; dt (and seed) differ. The signature used to hash a text cut
# at 2048 characters, so both shards had one signature and merged with exit 0.
B=(-N 10 -a 0.1:5:200 --sigma 0.1 -R 1 --t-end 1 --quiet)
"$CLI" sweep "${B[@]}" --dt 0.01 --shard 0/2 --output "$tmp/i1.h5"
"$CLI" sweep "${B[@]}" --dt 0.005 --seed 7 --shard 1/2 --output "$tmp/i2.h5"
cli_abs=$(realpath "$CLI")
(cd "$tmp" && "$cli_abs" merge i1.h5 i2.h5 --output im.h5 2>err)
[ $? -eq 2 ] && [ "$(cat "$tmp/err")" = "delayswarm: i2.h5: belongs to another sweep: dt is 0.005 there, 0.01 in i1.h5" ] &&
  [ ! -e "$tmp/im.h5" ] && ok "issue case: merge refused, dt named" || bad "issue case" "$(cat "$tmp/err")"

# One parameter differs per case: merge refuses naming it.
T=(-N 8 --sigma 0 -R 1 --t-end 1 --quiet)
"$CLI" sweep "${T[@]}" --shard 0/2 --output "$tmp/b0.h5"
while read -r name opts; do
  rm -f "$tmp/v.h5"
  # shellcheck disable=SC2086
  "$CLI" sweep -N 8 --sigma 0 -R 1 --t-end 1 --quiet $opts --shard 1/2 --output "$tmp/v.h5" 2>"$tmp/err" ||
    { bad "differs: $name" "sweep failed: $(cat "$tmp/err")"; continue; }
  "$CLI" merge "$tmp/b0.h5" "$tmp/v.h5" --output "$tmp/vm.h5" 2>"$tmp/err"
  rc=$?
  [ $rc -eq 2 ] && grep -q "belongs to another sweep: $name is " "$tmp/err" && ok "merge names a different $name" ||
    bad "differs: $name" "rc=$rc $(cat "$tmp/err")"
done <<'EOF2'
N -N 9
a -a 1.5
mu --mu 1.5
sigma --sigma 0.1
R -R 2
dt --dt 0.02
t_end --t-end 1.5 --window 0.8:1
window_t1 --window 0.5:1
box --box 2
delay_min --delay-min 0.5
delay_max --delay-max 5
seed --seed 2
delay_seed --delay-seed 2
initial_mode --initial-mode per-run
ring_fraction --ring-fraction 0.4
speed_tol --speed-tol 0.04
alignment --alignment 0.8
EOF2

# merge a.h5 a.h5: the duplicated run is named (the message used to show freed memory).
"$CLI" merge "$tmp/b0.h5" "$tmp/b0.h5" --output "$tmp/dup.h5" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -qx "delayswarm: $tmp/b0.h5: run 0 is also in '$tmp/b0.h5'" "$tmp/err" &&
  ok "merge a.h5 a.h5: run 0 named" || bad "merge twice" "rc=$rc $(cat "$tmp/err")"
cp "$tmp/b0.h5" "$tmp/b0copy.h5"
"$CLI" merge "$tmp/b0.h5" --output "$tmp/b0.h5" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -q -- "--output" "$tmp/err" && cmp -s "$tmp/b0.h5" "$tmp/b0copy.h5" &&
  ok "merge --output equal to an input refused" || bad "merge onto input" "rc=$rc $(cat "$tmp/err")"

# Paths that coincide: refused up front, nothing written.
printf 'sigma,branch,mean_distance\n0,ring,0.7\n' >"$tmp/cont.csv"
cp "$tmp/cont.csv" "$tmp/cont.keep"
expect_usage "--csv over the results file" --csv "${T[@]}" --output "$tmp/pc.h5" --csv "$tmp/pc.h5"
expect_usage "--csv over the journal" --csv "${T[@]}" --output "$tmp/pc.h5" --csv "$tmp/pc.h5.journal"
expect_usage "--points-csv over the results file" --points-csv "${T[@]}" --output "$tmp/pc.h5" --points-csv "$tmp/pc.h5"
expect_usage "--points-csv over --csv" --points-csv "${T[@]}" --output "$tmp/pc.h5" --csv "$tmp/c.csv" --points-csv "$tmp/c.csv"
expect_usage "--continuation C --csv C" --csv "${T[@]}" --output "$tmp/pc.h5" --continuation "$tmp/cont.csv" --csv "$tmp/cont.csv"
[ ! -e "$tmp/pc.h5" ] && [ ! -e "$tmp/pc.h5.journal" ] && cmp -s "$tmp/cont.csv" "$tmp/cont.keep" &&
  ok "colliding paths: nothing written, the input kept" || bad "collisions" "$(ls "$tmp")"

# A bad --continuation file is refused before any run (it was read only after the runs, for the
# figures: exit 2 after the whole sweep; issue 30's last round): nothing written.
printf 'sigma,branch\n0,ring\n' >"$tmp/badcont.csv"
expect_usage "--continuation: a bad file before any run" --continuation "${T[@]}" --output "$tmp/bc.h5" --plot-dir "$tmp/bcfig" --continuation "$tmp/badcont.csv"
[ ! -e "$tmp/bc.h5" ] && [ ! -e "$tmp/bc.h5.journal" ] &&
  ok "--continuation: a bad file leaves nothing" || bad "bad continuation" "$(ls "$tmp")"

# Oversized runs and counts that size allocations: refused before the journal exists.
expect_usage "--max-memory below a point's estimate" --max-memory -N 2000 --sigma 0 -R 1 --t-end 1 --max-memory 0.001 --output "$tmp/big.h5"
expect_usage "--max-memory below one byte" --max-memory -N 8 --sigma 0 -R 1 --t-end 1 --max-memory 1e-12 --output "$tmp/big.h5"
expect_usage "R = 2^64 - 1" --realizations -N 8 --sigma 0 -R 18446744073709551615 --output "$tmp/big.h5"
expect_usage "1e10 runs" --realizations -N 8 --sigma 0:1:1000000 -R 10000 --output "$tmp/big.h5"
[ ! -e "$tmp/big.h5.journal" ] && ok "no journal left by refused sizes" || bad "sizes" "journal left"

# A journal left behind (the points CSV cannot be written): another shard's --resume is refused,
# the right one finishes.
"$CLI" sweep -N 8 --sigma 0,0.2 -R 2 --t-end 2 --quiet --shard 0/2 --output "$tmp/sh.h5" \
  --points-csv "$tmp/nodir/p.csv" 2>/dev/null
# Created whole (no temporary name left); its header holds the resolved parameters and the shard.
[ -s "$tmp/sh.h5.journal" ] && [ ! -e "$tmp/sh.h5.journal.tmp" ] &&
  grep -qx "# param dt 0.01" "$tmp/sh.h5.journal" && grep -qx "# shard 0/2" "$tmp/sh.h5.journal" &&
  grep -qx "# param sigma 0,0.20000000000000001" "$tmp/sh.h5.journal" &&
  ok "journal header: parameters and shard" || bad "journal header" "$(head -30 "$tmp/sh.h5.journal")"
expect_usage "--resume of another shard's journal" "shard 0/2, this is shard 1/2" -N 8 --sigma 0,0.2 -R 2 --t-end 2 --shard 1/2 --output "$tmp/sh.h5" --resume
expect_usage "--resume with another dt names it" "dt is 0.01 there, 0.02 in this sweep" -N 8 --sigma 0,0.2 -R 2 --t-end 2 --dt 0.02 --shard 0/2 --output "$tmp/sh.h5" --resume
"$CLI" sweep -N 8 --sigma 0,0.2 -R 2 --t-end 2 --quiet --shard 0/2 --output "$tmp/sh.h5" --resume 2>"$tmp/err" &&
  [ ! -e "$tmp/sh.h5.journal" ] && ok "--resume of its own shard finishes" || bad "own shard" "$(cat "$tmp/err")"

# A journal without a complete header (killed while creating it; an older version's empty one)
# blocks neither a fresh run nor --resume.
for body in "" "# delayswarm swe"; do
  printf '%s' "$body" >"$tmp/hl.h5.journal"
  rm -f "$tmp/hl.h5"
  "$CLI" sweep "${T[@]}" --output "$tmp/hl.h5" 2>"$tmp/err" && [ -s "$tmp/hl.h5" ] &&
    ok "headerless journal '$body': fresh run proceeds" || bad "headerless '$body'" "$(cat "$tmp/err")"
  printf '%s' "$body" >"$tmp/hl.h5.journal"
  rm -f "$tmp/hl.h5"
  "$CLI" sweep "${T[@]}" --output "$tmp/hl.h5" --resume 2>"$tmp/err" && [ -s "$tmp/hl.h5" ] &&
    ok "headerless journal '$body': --resume proceeds" || bad "headerless resume '$body'" "$(cat "$tmp/err")"
done


# The option tables (cli/options.h): sweep's and merge's --help are generated from them, a value
# obeys the rule of its parameter everywhere (exact messages), an unwritable --csv is refused
# before anything runs, and merge takes its shards as arguments.
expect_msg() {
  local name=$1 want=$2
  shift 2
  "$CLI" "$@" >/dev/null 2>"$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] && [ "$(cat "$tmp/err")" = "$want" ] && ok "$name" || bad "$name" "rc=$rc $(cat "$tmp/err")"
}
"$CLI" sweep --help >"$tmp/help" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -qF -- "      --sigma LIST       tau_1, its scale (default 0:0.5:100)" "$tmp/help" &&
  grep -qF -- "  -R, --realizations R   delay realisations per point" "$tmp/help" &&
  grep -qF -- "(default 100)" "$tmp/help" && grep -qF -- "--shard k/K" "$tmp/help" &&
  grep -qF -- "  -h, --help" "$tmp/help" && grep -q "^exit codes" "$tmp/help" &&
  ok "sweep --help generated from the tables, with the defaults" || bad "sweep --help" "rc=$rc $(head -3 "$tmp/help")"
"$CLI" merge --help >"$tmp/help" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -qF -- "  -o, --output FILE.h5" "$tmp/help" && grep -qF -- "      --csv FILE" "$tmp/help" &&
  ok "merge --help generated from the tables" || bad "merge --help" "rc=$rc $(cat "$tmp/help")"
expect_msg "sweep --mu: the shared rule" "delayswarm: --mu: must be >= 0, got -1" sweep "${T[@]}" --mu 1,-1 --output "$tmp/r.h5"
expect_msg "sweep --threads: the shared range" "delayswarm: --threads: must be in [0, 1024], got 2000" sweep "${T[@]}" --threads 2000 --output "$tmp/r.h5"
expect_msg "sweep --initial-mode: the choices" "delayswarm: --initial-mode: expected fixed or per-run, got 'x'" sweep "${T[@]}" --initial-mode x --output "$tmp/r.h5"
expect_msg "sweep --alignment: in [0, 1]" "delayswarm: --alignment: must be in [0, 1], got 1.5" sweep "${T[@]}" --alignment 1.5 --output "$tmp/r.h5"
expect_msg "sweep --output: .h5" "delayswarm: --output: '$tmp/r.csv': the file name must end in .h5" sweep "${T[@]}" --output "$tmp/r.csv"
expect_msg "sweep --csv unwritable: refused before the runs" "delayswarm: --csv: cannot write '$tmp/nodir/r.csv': No such file or directory" sweep "${T[@]}" --output "$tmp/r.h5" --csv "$tmp/nodir/r.csv"
expect_msg "sweep --points-csv over --output's journal temporary" "delayswarm: --points-csv: '$tmp/r.h5.journal.tmp' is the same file as --output '$tmp/r.h5.journal.tmp' (two outputs in one file)" sweep "${T[@]}" --output "$tmp/r.h5" --points-csv "$tmp/r.h5.journal.tmp"
[ ! -e "$tmp/r.h5" ] && [ ! -e "$tmp/r.h5.journal" ] && ok "refused options: no results, no journal" || bad "refused options" "$(ls "$tmp")"
expect_msg "merge without --output" "delayswarm: --output: the merged results file is required" merge "$tmp/s0.h5"
expect_msg "merge without shards" "delayswarm: merge: no shard files given" merge --output "$tmp/m3.h5"
expect_msg "merge: an unknown option" "delayswarm: --bogus: unknown option (see delayswarm merge --help)" merge "$tmp/s0.h5" --output "$tmp/m3.h5" --bogus
"$CLI" merge "$tmp/s0.h5" -o "$tmp/m2.h5" "$tmp/s1.h5" --csv "$tmp/m2.csv" 2>"$tmp/err" &&
  cmp -s <(strip "$tmp/m.csv") <(strip "$tmp/m2.csv") && ok "merge -o, shards before and after the options" ||
  bad "merge -o" "$(cat "$tmp/err")"
if command -v mpirun >/dev/null; then
  # OpenMPI's own allocations outlive MPI_Finalize by design: under a sanitizer build, leak
  # reports of the ranks would change mpirun's exit status; memory errors are still caught.
  ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 \
    timeout 60 mpirun --oversubscribe -n 2 "$CLI" sweep --help >"$tmp/mpihelp" 2>&1
  rc=$?
  [ $rc -eq 0 ] && [ "$(grep -c '^usage: delayswarm sweep' "$tmp/mpihelp")" -eq 1 ] &&
    ok "2 MPI ranks: --help printed once (rank 0 only)" || bad "mpi help" "rc=$rc $(head -3 "$tmp/mpihelp")"
fi


# --ics K (issue 14): K initial conditions per point, each paired with every realisation; every
# run equals simulate with --seed SEED + ic and --delay-seed DELAY_SEED + r, bit for bit.
"$CLI" sweep -N 8 --sigma 0,0.3 -R 2 --ics 3 --seed 5 --t-end 4 --dt 0.02 --quiet \
  --output "$tmp/ic.h5" --csv "$tmp/ic.csv" 2>"$tmp/err"
rc=$?
all=$([ $rc -eq 0 ] && [ "$(wc -l <"$tmp/ic.csv")" -eq 13 ] && echo 1 || echo 0)
while IFS=, read -r run point real N a mu sigma seed dseed md rest; do
  [ "$run" = run ] && continue
  ic=$(echo "$rest" | cut -d, -f12)
  [ "$seed" = $((5 + ic)) ] && [ "$point" = $((run / 6)) ] && [ "$real" = $((run % 2)) ] &&
    [ "$ic" = $((run % 6 / 2)) ] || { all=0; echo "# run $run: point $point ic $ic seed $seed"; }
  got=$("$CLI" simulate -N "$N" --sigma "$sigma" --seed "$seed" --delay-seed "$dseed" --t-end 4 \
    --dt 0.02 --json --quiet | sed 's/^{"mean_distance":\([^,]*\),.*/\1/')
  [ "$got" = "$md" ] || { all=0; echo "# run $run: sweep $md simulate $got"; }
done <"$tmp/ic.csv"
[ "$all" -eq 1 ] && ok "--ics 3: the plan (point, ic, realisation, seeds) and every run = simulate" ||
  bad "ics" "rc=$rc $(cat "$tmp/err")"
# --per-ic-csv: one row per (point without sigma, initial condition), its runs and ring counts
# those of the runs CSV, its seed seed + ic, and its own crossing of P(ring | sigma).
"$CLI" sweep -N 8,10 --sigma 0,0.3 -R 2 --ics 3 --seed 5 --t-end 4 --dt 0.02 --quiet \
  --output "$tmp/icf.h5" --csv "$tmp/icf.csv" --per-ic-csv "$tmp/icf_ic.csv" 2>"$tmp/err" &&
  /usr/bin/python3 - "$tmp/icf.csv" "$tmp/icf_ic.csv" <<'PY' && ok "--per-ic-csv: 6 rows, counts and seeds those of the runs" ||
import csv, sys
runs = list(csv.DictReader(open(sys.argv[1])))
fits = list(csv.DictReader(open(sys.argv[2])))
assert list(fits[0].keys())[:11] == ["point", "N", "a", "mu", "ic", "ic_seed", "sigma_half",
                                     "sigma_half_se", "method", "runs", "ring"], fits[0].keys()
assert len(fits) == 6, len(fits)
for f in fits:
    mine = [r for r in runs if r["N"] == f["N"] and r["ic"] == f["ic"]]
    assert int(f["runs"]) == len(mine) == 4, (f, len(mine))
    assert int(f["ring"]) == sum(r["state"] == "ring" for r in mine), f
    assert int(f["ic_seed"]) == 5 + int(f["ic"]) and all(r["seed"] == f["ic_seed"] for r in mine)
    assert f["method"] in ("none", "logistic", "interpolated"), f
PY
  bad "per-ic-csv" "$(cat "$tmp/err")"
# --plot-dir with several starts: Fig. 2c beside Fig. 2a and 2b
"$CLI" sweep -N 8 --sigma 0:0.4:5 -R 2 --ics 3 --t-end 4 --dt 0.02 --quiet --output "$tmp/icp.h5" \
  --plot-dir "$tmp/icfig" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/icfig/fig2c.png" ] && [ "$(head -c 4 "$tmp/icfig/fig2c.pdf")" = "%PDF" ] &&
  [ -s "$tmp/icfig/fig2b.png" ] && ok "--ics 3 --plot-dir: fig2c.png and .pdf" ||
  bad "fig2c" "rc=$rc $(cat "$tmp/err")"

# Fig. 2d over (a, sigma), Fig. 2e over (N, sigma); two varied besides sigma draw nothing
rc=0
"$CLI" sweep -N 10 -a 1.5,2.5 --sigma 0,0.3 -R 1 --ics 2 --t-end 10 --quiet --output "$tmp/pl.h5" \
  --plot-dir "$tmp/plfig" 2>"$tmp/err" || rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/plfig/fig2d.png" ] && [ "$(head -c 4 "$tmp/plfig/fig2d.pdf")" = "%PDF" ] &&
  [ ! -e "$tmp/plfig/fig2a.png" ] && ok "-a and --sigma varied: --plot-dir draws Fig. 2d only" ||
  bad "fig2d" "rc=$rc $(cat "$tmp/err")"
rc=0
"$CLI" sweep -N 10,12 --sigma 0,0.3 -R 1 --ics 2 --t-end 10 --quiet --output "$tmp/sz.h5" \
  --plot-dir "$tmp/szfig" 2>"$tmp/err" || rc=$?
[ $rc -eq 0 ] && [ -s "$tmp/szfig/fig2e.png" ] && [ "$(head -c 4 "$tmp/szfig/fig2e.pdf")" = "%PDF" ] &&
  ok "-N and --sigma varied: --plot-dir draws Fig. 2e" || bad "fig2e" "rc=$rc $(cat "$tmp/err")"
# --size: the figures at a journal's column, the PNG at 300 dpi and the PDF in points for the
# same 3.4 in or 7 in (Fig. 2a's aspect 650/900; Fig. 2c's 650/1500, below 5 in its panels stacked:
# 1400/900); a bad --size refused before any run, naming the option.
png_wh() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }
pdf_wh() { grep -ao 'MediaBox \[ *0 0 [0-9]* [0-9]*' "$1" | head -1 | awk '{print $5, $6}'; }
# Without --size each at the column the page prints it at: Fig. 2a single, Fig. 2c double.
for want in "single 1020_737 245_177 1020_1587 245_381" "double 2100_1517 504_364 2100_910 504_218" \
  "none 1020_737 245_177 2100_910 504_218"; do
  set -- $want
  rc=0
  sz=(--size "$1")
  [ "$1" = none ] && sz=()
  "$CLI" sweep -N 8 --sigma 0:0.4:3 -R 1 --ics 2 --t-end 2 --dt 0.05 --quiet --output "$tmp/sz_$1.h5" \
    --plot-dir "$tmp/szf_$1" "${sz[@]}" 2>"$tmp/err" || rc=$?
  got="$(png_wh "$tmp/szf_$1/fig2a.png" | tr ' ' _) $(pdf_wh "$tmp/szf_$1/fig2a.pdf" | tr ' ' _)"
  got="$got $(png_wh "$tmp/szf_$1/fig2c.png" | tr ' ' _) $(pdf_wh "$tmp/szf_$1/fig2c.pdf" | tr ' ' _)"
  [ $rc -eq 0 ] && [ "$got" = "$2 $3 $4 $5" ] &&
    [ "$(png_wh "$tmp/szf_$1/fig2b.png")" = "$(png_wh "$tmp/szf_$1/fig2a.png")" ] &&
    ok "--size $1 --plot-dir: Fig. 2a-c PNG pixels and PDF points ($2 $3 $4 $5)" ||
    bad "--size $1" "rc=$rc got '$got', want '$2 $3 $4 $5' $(cat "$tmp/err")"
done
for size in huge 7x3 100x100; do
  rc=0
  "$CLI" sweep -N 8 --sigma 0 -R 1 --quiet --output "$tmp/badsize.h5" --plot-dir "$tmp/bsf" \
    --size "$size" 2>"$tmp/err" || rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--size" "$tmp/err" &&
    [ ! -e "$tmp/badsize.h5" ] && [ ! -e "$tmp/badsize.h5.journal" ] && [ ! -e "$tmp/bsf" ] &&
    ok "--size $size refused: exit 2, one line naming --size, nothing run" ||
    bad "--size $size" "rc=$rc $(cat "$tmp/err")"
done
rc=0
"$CLI" sweep -N 10,12 -a 1.5,2.5 --sigma 0,0.3 -R 1 --t-end 10 --quiet --output "$tmp/nf.h5" \
  --plot-dir "$tmp/nffig" 2>"$tmp/err" || rc=$?
[ $rc -eq 0 ] && [ ! -e "$tmp/nffig" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
  grep -q -- "--plot-dir: the figures need" "$tmp/err" &&
  ok "-N and -a varied: one line, no figures, the results kept" ||
  bad "no figures" "rc=$rc $(cat "$tmp/err")"
"$CLI" sweep -N 8 --sigma 0 -R 2 --ics 2 --initial-mode per-run --output "$tmp/icx.h5" --quiet 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- "--ics" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
  ok "--ics with --initial-mode per-run: refused naming --ics" || bad "ics per-run" "$(cat "$tmp/err")"

# The model options and --axis (issue 11): every run equals simulate with the same model and the
# axis values of its point (the CSV's last columns), bit for bit.
M=(-N 8 -R 2 --t-end 4 --dt 0.02 --quiet --delay-law uniform:lo=1,hi=2.5 --asymmetric-draws
  --beta 0.8 --repulsion-length 0.3)
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.2 --axis alpha=1,1.5 --threads 1 \
  --output "$tmp/ax1.h5" --csv "$tmp/ax1.csv" --points-csv "$tmp/axp.csv" 2>"$tmp/err"
rc=$?
head -1 "$tmp/ax1.csv" | grep -q ',compact_exits,ic,wall_time,repulsion,alpha$' &&
  head -1 "$tmp/axp.csv" | grep -q ',residence_compact,repulsion,alpha$' && [ "$(wc -l <"$tmp/ax1.csv")" -eq 9 ] &&
  ok "--axis: 8 runs, the axes' columns after today's in both CSVs" || bad "axis CSV" "rc=$rc $(cat "$tmp/err") $(head -1 "$tmp/ax1.csv")"
all=1
while IFS=, read -r run point real N a mu sigma seed dseed md state c1 c2 c3 c4 c5 c6 c7 c8 c9 c10 c11 c12 rep alpha; do
  [ "$run" = run ] && continue
  got=$("$CLI" simulate -N "$N" -a "$a" --seed "$seed" --delay-seed "$dseed" --t-end 4 --dt 0.02 \
    --delay-law uniform:lo=1,hi=2.5 --asymmetric-draws --beta 0.8 --repulsion-length 0.3 \
    --repulsion "$rep" --alpha "$alpha" --json --quiet | sed 's/^{"mean_distance":\([^,]*\),.*/\1/')
  [ "$got" = "$md" ] || { all=0; echo "# run $run: sweep $md simulate $got"; }
  [ "$mu" = 1.75 ] || { all=0; echo "# run $run: mu $mu is not the law's mean"; }
done <"$tmp/ax1.csv"
[ $all -eq 1 ] && ok "a non-default model and extra axes: each run equals simulate (bit for bit)" ||
  bad "axis vs simulate" "differ"
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.2 --axis alpha=1,1.5 --threads 2 --output "$tmp/ax2.h5" \
  --csv "$tmp/ax2.csv"
cmp -s <(cut -d, -f1-22,24- "$tmp/ax1.csv") <(cut -d, -f1-22,24- "$tmp/ax2.csv") &&
  ok "--axis: 1 and 2 threads identical" || bad "axis threads" "differ"
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.2 --axis alpha=1,1.5 --shard 0/2 --output "$tmp/axs0.h5"
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.2 --axis alpha=1,1.5 --shard 1/2 --output "$tmp/axs1.h5"
"$CLI" merge "$tmp/axs1.h5" "$tmp/axs0.h5" --output "$tmp/axm.h5" --csv "$tmp/axm.csv" 2>"$tmp/err"
cmp -s <(cut -d, -f1-22,24- "$tmp/ax1.csv") <(cut -d, -f1-22,24- "$tmp/axm.csv") &&
  ok "--axis: two shards merged identical, axis columns included" || bad "axis merge" "$(cat "$tmp/err")"
# Shards differing only in a model parameter or an axis value: merge names it.
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.2 --axis alpha=1,1.5 --beta 0.9 --shard 1/2 --output "$tmp/axb.h5"
"$CLI" sweep "${M[@]}" --axis repulsion=0,0.3 --axis alpha=1,1.5 --shard 1/2 --output "$tmp/axr.h5"
"$CLI" sweep "${M[@]}" --axis alpha=1,1.5 --axis repulsion=0,0.2 --shard 1/2 --output "$tmp/axo.h5"
(cd "$tmp" && "$cli_abs" merge axs0.h5 axb.h5 --output axx.h5 2>err1; "$cli_abs" merge axs0.h5 axr.h5 --output axx.h5 2>err2
  "$cli_abs" merge axs0.h5 axo.h5 --output axx.h5 2>err3)
[ "$(cat "$tmp/err1")" = "delayswarm: axb.h5: belongs to another sweep: beta is 0.9 there, 0.8 in axs0.h5" ] &&
  [ "$(cat "$tmp/err2")" = "delayswarm: axr.h5: belongs to another sweep: repulsion[1] is 0.3 there, 0.2 in axs0.h5" ] &&
  [ "$(cat "$tmp/err3")" = "delayswarm: axo.h5: belongs to another sweep: axis 0 is alpha there, repulsion in axs0.h5" ] &&
  [ ! -e "$tmp/axx.h5" ] && ok "merge names a model parameter, an axis value and the axes' order" ||
  bad "axis differs" "$(cat "$tmp/err1" "$tmp/err2" "$tmp/err3")"
# Resume after SIGKILL with extra axes.
K=(-N "$kn" --sigma 0:0.3:3 -R 3 --t-end "$kt" --quiet --threads 2 --axis repulsion=0,0.05 --beta 0.9)
"$CLI" sweep "${K[@]}" --output "$tmp/ak.h5" --csv "$tmp/ak.csv" &
pid=$!
for _ in $(seq 1 100); do
  [ -s "$tmp/ak.h5.journal" ] && [ "$(grep -vc '^#' "$tmp/ak.h5.journal")" -ge 3 ] && break
  sleep 0.1
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
grep -qx "# axis repulsion 0,0.050000000000000003" "$tmp/ak.h5.journal" && grep -qx "# param beta 0.90000000000000002" "$tmp/ak.h5.journal" &&
  ok "journal header: the extra axis and the model's rows" || bad "axis journal" "$(grep '^#' "$tmp/ak.h5.journal" | tail -30)"
"$CLI" sweep "${K[@]}" --output "$tmp/ak.h5" --csv "$tmp/ak.csv" --resume 2>"$tmp/err"
rc=$?
"$CLI" sweep "${K[@]}" --output "$tmp/aku.h5" --csv "$tmp/aku.csv"
[ $rc -eq 0 ] && cmp -s <(cut -d, -f1-22,24- "$tmp/ak.csv") <(cut -d, -f1-22,24- "$tmp/aku.csv") &&
  ok "--axis: resumed after SIGKILL equals the uninterrupted sweep" || bad "axis resume" "rc=$rc $(cat "$tmp/err")"
# Refusals name --axis and the parameter (exact messages); the help lists the names.
expect_msg "--axis: unknown name" "delayswarm: --axis: foo: not a parameter of the model" sweep "${T[@]}" --axis foo=1 --output "$tmp/r.h5"
expect_msg "--axis: N has its own axis" "delayswarm: --axis: n: has an axis of its own (N, a, mu, sigma)" sweep "${T[@]}" --axis n=8 --output "$tmp/r.h5"
expect_msg "--axis: twice" "delayswarm: --axis: alpha: given twice" sweep "${T[@]}" --axis alpha=1 --axis alpha=2 --output "$tmp/r.h5"
expect_msg "--axis: another law's parameter" "delayswarm: --axis: shape: not a parameter of the truncated_gaussian law" sweep "${T[@]}" --axis shape=1,2 --output "$tmp/r.h5"
expect_msg "--axis: the option's rule" "delayswarm: --axis alpha: must be >= 0, got -1" sweep "${T[@]}" --axis alpha=-1,1 --output "$tmp/r.h5"
expect_msg "--axis: the option's rule, spelled as the option" "delayswarm: --axis repulsion_length: must be > 0, got 0" sweep "${T[@]}" --axis repulsion-length=0,1 --output "$tmp/r.h5"
expect_msg "--axis: a point the law refuses" "delayswarm: --axis: lo = 3.5: hi: must be finite and > lo = 3.5, got 3" sweep -N 8 -R 1 --t-end 1 --quiet --delay-law uniform:lo=1,hi=3 --axis lo=0.5,3.5 --output "$tmp/r.h5"
expect_msg "--axis: no NAME=LIST" "delayswarm: --axis: expected NAME=LIST (e.g. repulsion=0,0.1,0.5), got 'alpha'" sweep "${T[@]}" --axis alpha --output "$tmp/r.h5"
"$CLI" sweep --help | grep -q "repulsion_delayed" && "$CLI" sweep --help | grep -q -- "--repulsion C_R" &&
  "$CLI" sweep --help | grep -q -- "--delay-law SPEC" && ok "sweep --help: the model options and the axis names" || bad "axis help" "missing"

# A full disk (a file-size limit: writes beyond it fail with EFBIG): one line, exit 1, nothing
# under the output names, no message of HDF5's own and no crash in its exit handler.
(trap '' XFSZ; ulimit -f 6; exec "$CLI" sweep "${S[@]}" --output "$tmp/full.h5") 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "cannot write '$tmp/full.h5'" "$tmp/err" &&
  [ ! -e "$tmp/full.h5" ] && [ ! -e "$tmp/full.h5.tmp" ] && ok "sweep on a full disk: one line, exit 1" ||
  bad "sweep full disk" "rc=$rc $(cat "$tmp/err")"
(trap '' XFSZ; ulimit -f 4; exec "$CLI" merge "$tmp/s0.h5" "$tmp/s1.h5" --output "$tmp/fullm.h5") 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ ! -e "$tmp/fullm.h5" ] && [ ! -e "$tmp/fullm.h5.tmp" ] &&
  ok "merge on a full disk: one line, exit 1" || bad "merge full disk" "rc=$rc $(cat "$tmp/err")"

# On a terminal the progress bar shows the count and the rate (script(1), from Debian's essential
# bsdutils, gives the sweep a pseudo-terminal).
script -qc "$CLI sweep -N 8 --sigma 0,0.2 -R 3 --t-end 12 --dt 0.02 --output $tmp/tty.h5" /dev/null \
  >"$tmp/tty" 2>&1 </dev/null
tr '\r' '\n' <"$tmp/tty" | grep -Eq '^sweep \[#+\] 100\.0%  6/6 runs, [0-9.]+ runs/s' &&
  ok "terminal progress bar: count and runs/s" || bad "terminal progress bar" "$(tr '\r' '\n' <"$tmp/tty" | head -3)"

# Communication graphs in a sweep: a random graph and a graph axis (ER's p) give simulate's runs
# bit for bit; an adjacency file (one N) is refused naming --graph.
G=(-N 12 -R 2 --t-end 4 --dt 0.02 --sigma 0,0.2 --quiet --graph er:p=0.4 --graph-seed 5 --normalize degree)
"$CLI" sweep "${G[@]}" --axis graph_p=0.4,0.8 --output "$tmp/gr.h5" --csv "$tmp/gr.csv" 2>"$tmp/err"
all=1
while IFS=, read -r run point real N a mu sigma seed dseed md state c1 c2 c3 c4 c5 c6 c7 c8 c9 c10 c11 c12 gp; do
  [ "$run" = run ] && continue
  got=$("$CLI" simulate -N "$N" -a "$a" --mu "$mu" --sigma "$sigma" --seed "$seed" --delay-seed "$dseed" \
    --t-end 4 --dt 0.02 --graph "er:p=$gp" --graph-seed 5 --normalize degree --json --quiet |
    sed 's/^{"mean_distance":\([^,]*\),.*/\1/')
  [ "$got" = "$md" ] || { all=0; echo "# run $run: sweep $md simulate $got"; }
done <"$tmp/gr.csv"
[ $all -eq 1 ] && [ "$(wc -l <"$tmp/gr.csv")" -eq 9 ] &&
  ok "graphs: a random graph with a p axis, each run equals simulate (bit for bit)" ||
  bad "graph sweep" "$(cat "$tmp/err")"
printf '0,1\n1,0\n' >"$tmp/adj.csv"
"$CLI" sweep -N 2 -R 1 --t-end 1 --graph "file:$tmp/adj.csv" --output "$tmp/ga.h5" -q 2>"$tmp/err"
[ $? -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--graph" "$tmp/err" &&
  ok "graphs: an adjacency file refused in a sweep, naming --graph" || bad "graph file sweep" "$(cat "$tmp/err")"

finish
