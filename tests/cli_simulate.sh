#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_simulate.sh - the `delayswarm simulate` contract: every bad input gets exit 2 and one line
# on stderr naming the option; results, files and exit codes of good runs; interruption.
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1

# expect_usage NAME OPTION-NAMED ARGS...: exit 2, exactly one stderr line, naming OPTION.
expect_usage() {
  check_usage "$1" "$2" "$CLI" simulate --quiet "${@:3}"
}

printf '0,1\n1,0\n' >"$tmp/d2.csv"
printf '0,1,2\n1,0,3\n2,3,0\n' >"$tmp/d3.csv"
printf '0,1,2\n1,0,3\n2,4,0\n' >"$tmp/asym.csv"
printf '0,1,2\n1,0,-3\n2,-3,0\n' >"$tmp/neg.csv"
printf '0,1,2\n1,0\n2,3,0\n' >"$tmp/ragged.csv"
printf '0,1,x\n1,0,3\n2,3,0\n' >"$tmp/text.csv"
printf '0,1,2\n1,0,3\n' >"$tmp/rect.csv"
printf '0.1,0.2\n0.3,0.4\n' >"$tmp/init2.csv"

expect_usage "N < 2" --agents -N 1
expect_usage "N not a number" --agents -N abc
expect_usage "negative coupling" --coupling -a -1
expect_usage "non-finite coupling" --coupling -a nan
expect_usage "infinite mu" --mu --mu inf
expect_usage "negative sigma" --sigma --sigma -0.1
expect_usage "dt = 0" --dt --dt 0
expect_usage "dt < 0" --dt --dt -0.01
expect_usage "t-end < 0" --t-end --t-end -1
expect_usage "window beyond t-end" --window --t-end 10 --window 5:20
expect_usage "window reversed" --window --window 5:1
expect_usage "window negative" --window --window -1:5
expect_usage "empty truncation interval" --delay-max --delay-min 3 --delay-max 1 --sigma 0.2
expect_usage "fixed delay outside truncation" --mu --mu 2 --delay-min 3 --delay-max 4
expect_usage "negative delay-min" --delay-min --delay-min -1 --sigma 0.1
expect_usage "asymmetric delay matrix" --delays --delays "$tmp/asym.csv"
expect_usage "negative delay in matrix" --delays --delays "$tmp/neg.csv"
expect_usage "ragged delay matrix" --delays --delays "$tmp/ragged.csv"
expect_usage "non-numeric delay matrix" --delays --delays "$tmp/text.csv"
expect_usage "non-square delay matrix" --delays --delays "$tmp/rect.csv"
expect_usage "delay matrix of the wrong size" --delays -N 5 --delays "$tmp/d3.csv"
expect_usage "missing delay file" --delays --delays "$tmp/none.csv"
expect_usage "initial file of the wrong size" --initial -N 3 --initial "$tmp/init2.csv"
expect_usage "unknown option" --bogus --bogus
expect_usage "option without value" --dt --dt
expect_usage "unwritable output" --output --output /nonexistent/dir/x.h5 --t-end 1
expect_usage "unwritable final" --final --final /nonexistent/dir/x.csv --t-end 1
expect_usage "plot format" --plot --plot "$tmp/x.gif" --t-end 1
expect_usage "memory beyond the machine" --agents -N 100000000 --t-end 1 # (auto: regenerated stencils, still 700 GB of history)
expect_usage "memory beyond --max-memory" --max-memory -N 2000 --max-memory 0.001

# A good run: JSON keys, exit 0, files.
"$CLI" simulate -N 12 --sigma 0.2 --t-end 20 --json --quiet --output "$tmp/r.h5" \
  --final "$tmp/f.csv" --plot "$tmp/p.png" >"$tmp/j" 2>"$tmp/err"
rc=$?
keys_ok=1
for k in mean_distance state com_speed polarization final_time stop_reason; do
  grep -q "\"$k\"" "$tmp/j" || keys_ok=0
done
[ $rc -eq 0 ] && [ $keys_ok -eq 1 ] && ok "good run: exit 0 and JSON keys" || bad "good run" "rc=$rc $(cat "$tmp/j" "$tmp/err")"
[ -s "$tmp/r.h5" ] && [ -s "$tmp/p.png" ] && [ "$(wc -l <"$tmp/f.csv")" -eq 12 ] &&
  ! ls "$tmp"/*.tmp >/dev/null 2>&1 && ok "good run: output files complete, no temporaries" ||
  bad "good run files" "$(ls -la "$tmp")"
grep -q '"final_time":20' "$tmp/j" && grep -q '"stop_reason":"finished"' "$tmp/j" &&
  ok "good run: final time and stop reason" || bad "final time" "$(cat "$tmp/j")"

# The final state reads back as an initial state, bit for bit (%.17g round-trips).
"$CLI" simulate -N 12 --sigma 0.2 --t-end 0 --initial "$tmp/f.csv" --history linear \
  --final "$tmp/f2.csv" --quiet 2>"$tmp/err" && cmp -s "$tmp/f.csv" "$tmp/f2.csv" &&
  ok "final CSV round-trips through --initial" || bad "final round trip" "$(cat "$tmp/err")"

# Explicit matrices: symmetric accepted; asymmetric accepted only on request.
"$CLI" simulate --delays "$tmp/d3.csv" --t-end 5 --quiet 2>"$tmp/err" &&
  ok "symmetric delay matrix accepted (N from the file)" || bad "matrix" "$(cat "$tmp/err")"
"$CLI" simulate --delays "$tmp/asym.csv" --allow-asymmetric --t-end 5 --quiet 2>"$tmp/err" &&
  ok "asymmetric matrix with --allow-asymmetric" || bad "asym" "$(cat "$tmp/err")"

# Same seeds: identical results with 1 and 2 threads; a different seed differs.
"$CLI" simulate -N 400 --sigma 0.3 --t-end 0.5 --threads 1 --final "$tmp/t1.csv" --quiet
"$CLI" simulate -N 400 --sigma 0.3 --t-end 0.5 --threads 2 --final "$tmp/t2.csv" --quiet
"$CLI" simulate -N 400 --sigma 0.3 --t-end 0.5 --delay-seed 9 --final "$tmp/t3.csv" --quiet
cmp -s "$tmp/t1.csv" "$tmp/t2.csv" && ok "1 and 2 threads give identical files" || bad "threads" "differ"
cmp -s "$tmp/t1.csv" "$tmp/t3.csv" && bad "seeds" "a different delay seed gave the same run" || ok "different delay seed differs"

# Divergence: exit 1, stop reason diverged, the HDF5 file still complete and readable.
"$CLI" simulate -N 5 -a 1e8 --dt 0.5 --t-end 100 --json --quiet --output "$tmp/div.h5" >"$tmp/j" 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && grep -q '"stop_reason":"diverged"' "$tmp/j" && [ -s "$tmp/div.h5" ] &&
  h5dump -a /summary/stop_reason "$tmp/div.h5" 2>/dev/null | grep -q diverged &&
  ok "divergence: exit 1, stop reason, valid file" || bad "divergence" "rc=$rc $(cat "$tmp/j" "$tmp/err")"

# Interruption: SIGINT stops the run; no file appears under the output name.
"$CLI" simulate -N 300 --t-end 100000 --quiet --output "$tmp/int.h5" 2>"$tmp/err" &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 1 ] && [ ! -e "$tmp/int.h5" ] && ! ls "$tmp"/int.h5* >/dev/null 2>&1 &&
  grep -q interrupted "$tmp/err" && ok "SIGINT: exit 1, no output file" || bad "interrupt" "rc=$rc $(cat "$tmp/err"; ls "$tmp")"

# Checkpoint at t = 5, restart to t = 12: the same final state as one run to t = 12.
"$CLI" simulate -N 30 --sigma 0.3 --t-end 5 --checkpoint "$tmp/c.ckpt" --quiet &&
  "$CLI" simulate --restart "$tmp/c.ckpt" --t-end 12 --final "$tmp/r1.csv" --quiet &&
  "$CLI" simulate -N 30 --sigma 0.3 --t-end 12 --final "$tmp/r2.csv" --quiet &&
  cmp -s "$tmp/r1.csv" "$tmp/r2.csv" && ok "checkpoint + restart = one run, bit for bit" ||
  bad "checkpoint restart" "differ"
# The split run reports the one-piece summary (automatic window, and an explicit --window).
"$CLI" simulate --restart "$tmp/c.ckpt" --t-end 12 --json --quiet | sed 's/"wall_time".*//' >"$tmp/js1"
"$CLI" simulate -N 30 --sigma 0.3 --t-end 12 --json --quiet | sed 's/"wall_time".*//' >"$tmp/js2"
"$CLI" simulate --restart "$tmp/c.ckpt" --t-end 12 --window 6:12 --json --quiet | sed 's/"wall_time".*//' >"$tmp/js3"
"$CLI" simulate -N 30 --sigma 0.3 --t-end 12 --window 6:12 --json --quiet | sed 's/"wall_time".*//' >"$tmp/js4"
cmp -s "$tmp/js1" "$tmp/js2" && cmp -s "$tmp/js3" "$tmp/js4" && ! cmp -s "$tmp/js1" "$tmp/js3" &&
  ok "restart: the summary of one run, --window applied" || bad "restart summary" "$(cat "$tmp"/js?)"
expect_usage "restart window before the checkpoint" --window --restart "$tmp/c.ckpt" --t-end 12 --window 1:12
expect_usage "restart automatic window before the checkpoint" --window --restart "$tmp/c.ckpt" --t-end 6
expect_usage "restart beyond --max-memory" --max-memory --restart "$tmp/c.ckpt" --t-end 12 --max-memory 1e-6
printf 'not a checkpoint' >"$tmp/junk.ckpt"
expect_usage "unreadable checkpoint" --restart --restart "$tmp/junk.ckpt"
expect_usage "missing checkpoint" --restart --restart "$tmp/none.ckpt"
expect_usage "restart to a time before the checkpoint" --t-end --restart "$tmp/c.ckpt" --t-end 1

# Issue 16: numbers, zero-step runs, thresholds, limits, collisions (exit 2, one line, the option).
expect_usage "t-end beyond 2^52 steps" --t-end --t-end 1e308
expect_usage "dt longer than the run" --t-end --dt 5 --t-end 1
expect_usage "absurd delay blamed on mu" --mu --mu 1e19 --t-end 1
expect_usage "N beyond its range" --agents -N 9223372036854775808 --t-end 1
expect_usage "hex number" --coupling -a 0x10 --t-end 1
expect_usage "padded number" --agents -N " 3" --t-end 1
expect_usage "underflow" --dt --dt 1e-400 --t-end 1
expect_usage "ring-fraction 0" --ring-fraction --ring-fraction 0 --t-end 1
expect_usage "speed-tol < 0" --speed-tol --speed-tol -1 --t-end 1
expect_usage "alignment > 1" --alignment --alignment 1.5 --t-end 1
expect_usage "max-memory below one byte" --max-memory --max-memory 1e-12 --t-end 1
expect_usage "output = checkpoint" --output --output "$tmp/x.h5" --checkpoint "$tmp/x.h5" --t-end 1
expect_usage "output = final" --output --output "$tmp/x.h5" --final "$tmp/x.h5" --t-end 1
printf '0.1,0.2\n0.3,0.4\n' >"$tmp/in.csv"
expect_usage "final over initial" --initial --initial "$tmp/in.csv" --final "$tmp/in.csv" --t-end 1
cmp -s "$tmp/in.csv" <(printf '0.1,0.2\n0.3,0.4\n') && ok "the input is untouched" || bad "input" "overwritten"
"$CLI" simulate -N +3 --t-end 0.1 --quiet 2>"$tmp/err" && ok "'+3' accepted as 3" || bad "+3" "$(cat "$tmp/err")"

# --restart F --checkpoint F: allowed (read first, replaced atomically), and continues correctly.
"$CLI" simulate -N 10 --t-end 2 --checkpoint "$tmp/rc.ckpt" --quiet &&
  "$CLI" simulate --restart "$tmp/rc.ckpt" --checkpoint "$tmp/rc.ckpt" --t-end 4 --quiet &&
  "$CLI" simulate --restart "$tmp/rc.ckpt" --t-end 5 --final "$tmp/rc1.csv" --quiet &&
  "$CLI" simulate -N 10 --t-end 5 --final "$tmp/rc2.csv" --quiet && cmp -s "$tmp/rc1.csv" "$tmp/rc2.csv" &&
  ok "restart and checkpoint in one file" || bad "restart = checkpoint" "$(ls "$tmp")"

# Divergence with --every dividing the divergence step and with --plot: the divergence message,
# exit 1, the summary's final time is the divergence time.
"$CLI" simulate -N 5 -a 1e8 --dt 0.5 --t-end 100 --every 1 --json --quiet --output "$tmp/d1.h5" \
  --plot "$tmp/d1.png" >"$tmp/j" 2>"$tmp/err"
rc=$?
tdiv=$(sed -n 's/.*"final_time":\([^,]*\),.*/\1/p' "$tmp/j")
th5=$(h5dump -a /summary/final_time "$tmp/d1.h5" 2>/dev/null | sed -n 's/^ *(0): *//p')
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q diverged "$tmp/err" && [ ! -e "$tmp/d1.png" ] &&
  [ -n "$tdiv" ] && awk -v a="$tdiv" -v b="$th5" 'BEGIN { exit !(a == b) }' &&
  ok "divergence with --every 1 and --plot: message, exit 1, summary time $th5" ||
  bad "divergence summary" "rc=$rc json=$tdiv h5=$th5 $(cat "$tmp/err")"

# Signals at fixed points (DS_TEST_SIGNAL_AT): after set-up and at step 100; exit 1, one line,
# nothing under the output names, no temporary file.
for point in setup step:100; do
  rm -f "$tmp"/sig*
  DS_TEST_SIGNAL_AT=$point "$CLI" simulate -N 20 --t-end 50 --quiet --output "$tmp/sig.h5" \
    --final "$tmp/sig.csv" 2>"$tmp/err"
  rc=$?
  [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q interrupted "$tmp/err" &&
    ! ls "$tmp"/sig* >/dev/null 2>&1 && ok "SIGINT at $point: exit 1, no file" ||
    bad "signal at $point" "rc=$rc $(cat "$tmp/err"; ls "$tmp")"
done

# Delay laws, asymmetric draws, self-propulsion and repulsion (issue 11): the parser's refusals
# (a known law, its own keys, decimal numbers) and the library's (the values), each naming the
# option and, for a law's parameter, its key.
expect_usage "unknown delay law" "unknown delay law 'cauchy'" --delay-law cauchy
expect_usage "key of another law" "gamma has no key 'mean'" --delay-law gamma:mean=2
expect_usage "law value not a number" "--delay-law shape" --delay-law gamma:shape=two
expect_usage "law value nan" "--delay-law lo" --delay-law uniform:lo=nan,hi=3
expect_usage "key without value" "expected key=value" --delay-law uniform:lo
expect_usage "empty key list" "nothing after" --delay-law uniform:
expect_usage "empirical without file" "file=PATH" --delay-law empirical
expect_usage "empirical file missing" "--delay-law" --delay-law "empirical:file=$tmp/none.csv"
expect_usage "gamma shape < 0" "--delay-law: shape" --delay-law gamma:shape=-1
expect_usage "uniform lo > hi" "--delay-law: " --delay-law uniform:lo=3,hi=1
expect_usage "mixture weight > 1" "--delay-law: w" --delay-law mixture:w=1.5
# The library's name of the Gaussian (Python's delay_kind) is --delay-law gauss too: same bits.
"$CLI" simulate -N 8 --t-end 1 --sigma 0.3 --delay-law gauss --final "$tmp/g1.csv" -q &&
  "$CLI" simulate -N 8 --t-end 1 --sigma 0.3 --delay-law truncated_gaussian --final "$tmp/g2.csv" -q &&
  cmp -s "$tmp/g1.csv" "$tmp/g2.csv" &&
  ok "--delay-law truncated_gaussian is gauss" || bad "truncated_gaussian alias" "differs or refused"
expect_usage "a law's name misspelt" "unknown delay law" --delay-law truncated_gauss
expect_usage "law and matrix" "exclude each other" --delay-law uniform:lo=1,hi=2 --delays "$tmp/d3.csv"
expect_usage "negative alpha" --alpha --alpha -1
expect_usage "beta = 0" --beta --beta 0
expect_usage "negative repulsion" --repulsion --repulsion -0.5
expect_usage "repulsion length 0" --repulsion-length --repulsion-length 0
printf '1.5\n2.5\n2\n1.8\n2.2\n' >"$tmp/meas.csv"
printf '1.5\n-2\n' >"$tmp/measneg.csv"
expect_usage "negative measured delay" "measneg.csv" --delay-law "empirical:file=$tmp/measneg.csv"
"$CLI" simulate -N 6 --t-end 1 --delay-law "empirical:file=$tmp/meas.csv" >/dev/null 2>"$tmp/err"
grep -q "meas.csv: 5 delays, mean 2, sd 0.38" "$tmp/err" &&
  ok "empirical law: the file's statistics printed back" || bad "empirical stats" "$(cat "$tmp/err")"
"$CLI" simulate -N 6 --t-end 1 --delay-law "empirical:file=$tmp/meas.csv" --json -q >"$tmp/j" 2>"$tmp/err" &&
  grep -q '"delay_kind":"empirical"' "$tmp/j" && grep -q '"nsamples":5' "$tmp/j" &&
  ok "empirical law: kind and sample count in the JSON" || bad "empirical json" "$(cat "$tmp/err" "$tmp/j")"
"$CLI" simulate -N 20 --t-end 2 --delay-law uniform:lo=1,hi=3 --json -q >"$tmp/j" 2>"$tmp/err" &&
  python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["parameters"]
assert p["delay_kind"] == "uniform" and p["lo"] == 1 and p["hi"] == 3, p
assert 1 <= p["delay_mean_sample"] <= 3 and abs(p["delay_mean_expected"] - 2) < 1e-15, p
assert p["delay_law"] == "uniform:lo=1,hi=3", p["delay_law"]' "$tmp/j" &&
  ok "uniform law: parameters, exact mean and sample mean in the JSON" || bad "uniform json" "$(cat "$tmp/err" "$tmp/j")"
"$CLI" simulate -N 12 --t-end 2 --sigma 0.3 --asymmetric-draws --alpha 2 --beta 0.5 --repulsion 0.2 \
  --json -q >"$tmp/j" 2>"$tmp/err" &&
  grep -q '"asymmetric_draws":1' "$tmp/j" && grep -q '"alpha":2' "$tmp/j" && grep -q '"beta":0.5' "$tmp/j" &&
  grep -q '"repulsion":0.20000000000000001' "$tmp/j" &&
  ok "asymmetric draws, alpha, beta, repulsion: run and recorded" || bad "new options" "$(cat "$tmp/err" "$tmp/j")"
# --delay-draws pair|ordered|receiver (asymmetric_draws 0, 1, 2; --asymmetric-draws is ordered,
# the last one given wins) and --history zero: run, recorded in the JSON and the H5MD parameters,
# continued from a checkpoint bit for bit; the refusals name the option.
"$CLI" simulate -N 10 --t-end 2 --sigma 0.3 --delay-draws receiver --history zero --json -q \
  --output "$tmp/recv.h5" >"$tmp/j" 2>"$tmp/err" &&
  grep -q '"asymmetric_draws":2' "$tmp/j" && grep -q '"history":"zero"' "$tmp/j" &&
  /usr/bin/python3 - "$tmp/recv.h5" <<'PY' && ok "--delay-draws receiver, --history zero: run and recorded (JSON, H5MD)" ||
import sys, h5py
f = h5py.File(sys.argv[1], "r")
a = f["parameters"].attrs
assert int(a["asymmetric_draws"]) == 2, a["asymmetric_draws"]
assert a["history"] in (b"zero", "zero"), a["history"]
d = f["parameters/delays"][:]
for i in range(10):
    row = [d[i][j] for j in range(10) if j != i]
    assert min(row) == max(row) > 0, (i, row)
assert len({d[i][(i + 1) % 10] for i in range(10)}) == 10
PY
  bad "delay-draws receiver" "$(cat "$tmp/err" "$tmp/j")"
"$CLI" simulate -N 3 --t-end 0.5 --delay-draws receiver --asymmetric-draws --json -q >"$tmp/j1" &&
  "$CLI" simulate -N 3 --t-end 0.5 --asymmetric-draws --delay-draws receiver --json -q >"$tmp/j2" &&
  "$CLI" simulate -N 3 --t-end 0.5 --delay-draws pair --json -q >"$tmp/j3" &&
  grep -q '"asymmetric_draws":1' "$tmp/j1" && grep -q '"asymmetric_draws":2' "$tmp/j2" &&
  grep -q '"asymmetric_draws":0' "$tmp/j3" &&
  ok "--delay-draws and --asymmetric-draws: the last one given wins" || bad "draws order" "$(cat "$tmp"/j?)"
"$CLI" simulate -N 8 --sigma 0.3 --delay-draws receiver --history zero --t-end 3 --final "$tmp/rr1.csv" -q &&
  "$CLI" simulate -N 8 --sigma 0.3 --delay-draws receiver --history zero --t-end 1.3 \
    --checkpoint "$tmp/rr.ckpt" -q &&
  "$CLI" simulate --restart "$tmp/rr.ckpt" --t-end 3 --final "$tmp/rr2.csv" -q &&
  cmp -s "$tmp/rr1.csv" "$tmp/rr2.csv" &&
  ok "receiver draws, zero history: checkpoint + restart = one run, bit for bit" ||
  bad "receiver checkpoint" "differ"
"$CLI" simulate -N 8 --sigma 0.3 --history zero --t-end 3 --final "$tmp/z.csv" -q &&
  "$CLI" simulate -N 8 --sigma 0.3 --t-end 3 --final "$tmp/c.csv" -q && ! cmp -s "$tmp/z.csv" "$tmp/c.csv" &&
  ok "--history zero changes the run" || bad "history zero" "same as constant"
expect_usage "bad --delay-draws" --delay-draws --delay-draws sideways
expect_usage "bad --history" --history --history zeros
expect_usage "receiver draws with switching" "--switch-rate: .*receiver" --delay-draws receiver --switch-rate 0.5
expect_usage "receiver draws with modulation" "--modulation: .*receiver" --delay-draws receiver --modulation 0.2:1
expect_usage "receiver draws with a matrix" --delay-draws --delays "$tmp/d3.csv" -N 3 --delay-draws receiver
"$CLI" simulate -N 12 --t-end 2 --delay-law gamma:shape=3,scale=0.5 --output "$tmp/g.h5" -q 2>"$tmp/err" &&
  h5dump -a /parameters/delay_kind -a /parameters/shape "$tmp/g.h5" 2>/dev/null | grep -q '"gamma"' &&
  h5dump -a /parameters/shape "$tmp/g.h5" 2>/dev/null | grep -q '(0): 3$' &&
  ok "gamma law: kind and shape in the H5MD parameters" || bad "gamma h5" "$(cat "$tmp/err")"

# Communication graphs: the spec's refusals, the adjacency file, the resolved graph recorded, and
# a checkpoint of a graph run (the adjacency and the graph's parameters are stored) continued to
# the uninterrupted run's bits.
expect_usage "unknown graph" "unknown graph 'tree'" --graph tree
expect_usage "graph key of another kind" "er has no key 'k'" --graph er:k=3
expect_usage "ER p > 1" "--graph: p" --graph er:p=2
expect_usage "WS odd k" "--graph: k" -N 10 --graph ws:k=3
expect_usage "k not whole" "--graph k" --graph regular:k=2.5
expect_usage "file without path" "file:PATH" --graph file:
printf '0,1,0\n1,0,1\n0,1,0\n' >"$tmp/g3.csv"
printf '0,1,0\n0,0,1\n1,0,0\n' >"$tmp/g3asym.csv"
expect_usage "adjacency of another size" "3 x 3 adjacency for 4 agents" -N 4 --graph "file:$tmp/g3.csv"
expect_usage "asymmetric adjacency" "--graph" --graph "file:$tmp/g3asym.csv"
expect_usage "bad normalize" --normalize --normalize k
"$CLI" simulate --graph "file:$tmp/g3asym.csv" --allow-asymmetric --t-end 1 -q --json >"$tmp/j" 2>"$tmp/err" &&
  grep -q '"graph":"matrix"' "$tmp/j" && grep -q '"N":3' "$tmp/j" &&
  ok "asymmetric adjacency with --allow-asymmetric; N from the file" || bad "asym graph" "$(cat "$tmp/err")"
"$CLI" simulate -N 30 --graph ws:k=4,beta=0.2 --graph-seed 7 --normalize degree --t-end 2 --json -q \
  >"$tmp/j" 2>"$tmp/err" && grep -q '"graph":"ws"' "$tmp/j" && grep -q '"graph_k":4' "$tmp/j" &&
  grep -q '"graph_seed":7' "$tmp/j" && grep -q '"normalize":"degree"' "$tmp/j" &&
  ok "Watts-Strogatz graph, its seed and the normalisation in the JSON" || bad "ws json" "$(cat "$tmp/err")"
for g in "er:p=0.3" "file:$tmp/g3.csv"; do
  n=20
  [ "${g%%:*}" = file ] && n=3
  "$CLI" simulate -N $n --sigma 0.2 --graph "$g" --t-end 3 --checkpoint "$tmp/gc.ckpt" -q --force &&
    "$CLI" simulate --restart "$tmp/gc.ckpt" --t-end 6 --final "$tmp/gc1.csv" -q --force &&
    "$CLI" simulate -N $n --sigma 0.2 --graph "$g" --t-end 6 --final "$tmp/gc2.csv" -q --force &&
    cmp -s "$tmp/gc1.csv" "$tmp/gc2.csv" && ok "graph ${g%%:*}: checkpoint and restart equal one run" ||
    bad "graph restart ${g%%:*}" "differs"
done

# Time-varying delays: the options' refusals, the values recorded, and checkpoint + restart of a
# switching and of a modulated run equal to the uninterrupted run (the fields are stored).
expect_usage "negative switch rate" --switch-rate --switch-rate -1
expect_usage "modulation eps >= 1" "--modulation: eps" --modulation 1.5:2
expect_usage "modulation without omega" --modulation --modulation 0.5
expect_usage "switching and modulation together" --switch-rate --switch-rate 0.1 --modulation 0.1:1
expect_usage "switching with a delay matrix" --switch-rate --switch-rate 0.1 --delays "$tmp/d3.csv"
for tv in "--switch-rate 0.2" "--modulation 0.3:2"; do
  # shellcheck disable=SC2086
  "$CLI" simulate -N 20 --sigma 0.2 $tv --t-end 4 --checkpoint "$tmp/tv.ckpt" -q --force &&
    "$CLI" simulate --restart "$tmp/tv.ckpt" --t-end 8 --final "$tmp/tv1.csv" -q --force &&
    "$CLI" simulate -N 20 --sigma 0.2 $tv --t-end 8 --final "$tmp/tv2.csv" -q --force &&
    cmp -s "$tmp/tv1.csv" "$tmp/tv2.csv" && ok "$tv: checkpoint and restart equal one run" ||
    bad "restart $tv" "differs"
done
"$CLI" simulate -N 10 --modulation 0.3:2 --t-end 1 --json -q | grep -q '"modulation_eps":0.29999999999999999,"modulation_omega":2' &&
  ok "the modulation's eps and omega in the JSON" || bad "modulation json" "missing"

# Noise and the finite signal speed (issue 12): refusals naming the option, D = 0 the
# deterministic bits, the values in the JSON, a signal beyond --signal-range stopping with one
# line that names it, and checkpoint + restart equal to the uninterrupted run.
expect_usage "negative noise" --noise --noise -0.1
expect_usage "unknown noise kind" --noise-kind --noise 0.1 --noise-kind spin
expect_usage "signal speed 0" --signal-speed --signal-speed 0
expect_usage "signal range 0" --signal-range --signal-speed 3 --signal-range 0
expect_usage "signal speed with switching" --signal-speed --signal-speed 3 --switch-rate 0.1
"$CLI" simulate -N 12 --sigma 0.1 --t-end 5 --final "$tmp/nz0.csv" -q &&
  "$CLI" simulate -N 12 --sigma 0.1 --t-end 5 --noise 0 --noise-kind heading --noise-seed 9 --final "$tmp/nz1.csv" -q &&
  "$CLI" simulate -N 12 --sigma 0.1 --t-end 5 --signal-speed inf --final "$tmp/nz2.csv" -q &&
  cmp -s "$tmp/nz0.csv" "$tmp/nz1.csv" && cmp -s "$tmp/nz0.csv" "$tmp/nz2.csv" &&
  ok "--noise 0 and --signal-speed inf: the deterministic run's bits" || bad "noise 0" "differs"
"$CLI" simulate -N 10 --noise 0.02 --noise-kind heading --noise-seed 5 --signal-speed 4 --t-end 1 --json -q |
  grep -q '"noise":0.02,"noise_kind":"heading","noise_seed":5,"signal_speed":4,"signal_explicit":0,"signal_range":10' &&
  ok "noise and signal speed in the JSON" || bad "noise json" "missing"
"$CLI" simulate -N 10 --signal-speed 3 --signal-range 0.3 --t-end 1 -q 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--signal-range" "$tmp/err" &&
  ok "a start wider than --signal-range: exit 2 (the input at fault), one line naming it" || bad "signal range" "rc=$rc $(cat "$tmp/err")"
for m in "--noise 0.05" "--noise 0.05 --noise-kind heading" "--signal-speed 3" "--signal-speed 3 --signal-explicit"; do
  # shellcheck disable=SC2086
  "$CLI" simulate -N 12 --sigma 0.2 $m --t-end 3 --checkpoint "$tmp/nz.ckpt" -q --force &&
    "$CLI" simulate --restart "$tmp/nz.ckpt" --t-end 6 --final "$tmp/nz1.csv" -q --force &&
    "$CLI" simulate -N 12 --sigma 0.2 $m --t-end 6 --final "$tmp/nz2.csv" -q --force &&
    cmp -s "$tmp/nz1.csv" "$tmp/nz2.csv" && ok "$m: checkpoint and restart equal one run" ||
    bad "restart $m" "differs"
done

# --initial-velocity: the same positions as at rest; unit speeds with headings uniform (mean of
# cos and sin within 5 sd = 5 sqrt(1 / (2 N)) of 0), or components uniform in [-1, 1] (mean
# within 5 sqrt(1 / (3 N)), variance 1/3 within 5 sqrt(4/45 / N)).
for v in rest unit uniform; do
  "$CLI" simulate -N 2000 --t-end 0 --initial-velocity $v --final "$tmp/iv_$v.csv" -q || bad "initial-velocity $v" "failed"
done
/usr/bin/python3 - "$tmp" <<'PY' && ok "--initial-velocity rest, unit, uniform: positions kept, the laws of the velocities" ||
import math, sys
rows = {v: [list(map(float, l.split(","))) for l in open("%s/iv_%s.csv" % (sys.argv[1], v))]
        for v in ("rest", "unit", "uniform")}
n = len(rows["rest"])
assert n == 2000
for v in ("unit", "uniform"):
    assert all(a[:2] == b[:2] for a, b in zip(rows["rest"], rows[v])), v
assert all(r[2] == 0 and r[3] == 0 for r in rows["rest"])
assert all(abs(math.hypot(r[2], r[3]) - 1) < 4e-16 for r in rows["unit"])
for c in (2, 3):
    assert abs(sum(r[c] for r in rows["unit"]) / n) < 5 * math.sqrt(1 / (2 * n))
    m = sum(r[c] for r in rows["uniform"]) / n
    var = sum((r[c] - m) ** 2 for r in rows["uniform"]) / (n - 1)
    assert abs(m) < 5 * math.sqrt(1 / (3 * n)) and abs(var - 1 / 3) < 5 * math.sqrt(4 / 45 / n)
    assert all(-1 < r[c] < 1 for r in rows["uniform"])
PY
  bad "initial-velocity" "a check failed"
expect_usage "unknown initial velocity" --initial-velocity --initial-velocity fast

# The residence counts (docs/model.md "Residence times") against the same hysteresis applied here
# to the <dr>(t) series of the H5MD file (every step): a noisy ring that decays (D = 0.03, window
# from t = 20) has one exit from the ring and the times in each regime to rounding.
"$CLI" simulate -N 50 --sigma 0.05 --t-end 120 --noise 0.03 --window 20:120 --every 1 \
  --output "$tmp/res.h5" --json -q >"$tmp/res.json" &&
  /usr/bin/python3 - "$tmp/res.h5" "$tmp/res.json" <<'PY' && ok "residence counts = the hysteresis of the <dr>(t) series" ||
import json, math, sys, h5py
f = h5py.File(sys.argv[1], "r")
d = json.load(open(sys.argv[2]))
md = f["observables/mean_distance"]
t, x = md["time"][:], md["value"][:]
w1, w2 = d["window"]
R = 1.0 / math.sqrt(2.0)  # alpha = beta = 1, a = 2
regime, time, exits = None, {"ring": 0.0, "compact": 0.0}, {"ring": 0, "compact": 0}
for k in range(1, len(t)):
    lo, hi = max(t[k - 1], w1), min(t[k], w2)
    if t[k] < w1 or hi < lo or t[k - 1] >= w2:
        continue
    if regime is None:
        regime = "ring" if x[k] >= 0.5 * R else "compact"
    time[regime] += hi - lo
    if regime == "ring" and x[k] <= R / 3:
        exits["ring"] += 1
        regime = "compact"
    elif regime == "compact" and x[k] >= 2 * R / 3:
        exits["compact"] += 1
        regime = "ring"
assert exits["ring"] == d["ring_exits"] == 1 and exits["compact"] == d["compact_exits"] == 0, (exits, d)
for k in ("ring", "compact"):
    assert abs(time[k] - d[k + "_time"]) < 1e-9, (k, time[k], d[k + "_time"])
assert d["ring_time"] > 1 and d["compact_time"] > 1
PY
  bad "residence" "the counts differ from the series' hysteresis"

# The inputs behind the parameters in the H5MD file: an empirical law's sorted samples and an
# adjacency file's matrix, read back exactly.
"$CLI" simulate -N 3 --t-end 1 --delay-law "empirical:file=$tmp/meas.csv" --graph "file:$tmp/g3.csv" \
  --output "$tmp/inputs.h5" -q 2>"$tmp/err" &&
  /usr/bin/python3 - "$tmp/inputs.h5" <<'PY' && ok "H5MD: /parameters/delay_samples (sorted) and graph_matrix" ||
import sys, h5py
f = h5py.File(sys.argv[1], "r")
assert list(f["parameters/delay_samples"][:]) == [1.5, 1.8, 2.0, 2.2, 2.5]
assert f["parameters/graph_matrix"][:].tolist() == [[0, 1, 0], [1, 0, 1], [0, 1, 0]]
assert f["parameters"].attrs["graph"] == b"matrix" or f["parameters"].attrs["graph"] == "matrix"
PY
  bad "h5 inputs" "$(cat "$tmp/err")"

"$CLI" --help >/dev/null && "$CLI" simulate --help | grep -q -- --delay-seed && "$CLI" --version | grep -q delayswarm &&
  ok "--help, simulate --help, --version" || bad "help" "failed"
"$CLI" frobnicate >/dev/null 2>&1
[ $? -eq 2 ] && ok "unknown command: exit 2" || bad "unknown command" "wrong exit code"

# Endless inputs (issue 30, item 11): /dev/zero once grew memory without end (2 GB after 8 s);
# now every text input stops at a line of 1 MiB, and a pipe of endless rows at a quarter of
# --max-memory: exit 2, one line naming the option and the file, within 10 s (timeout's 124
# otherwise).
expect_usage "--initial /dev/zero: the line bound" "--initial: /dev/zero:1: a line longer" \
  -N 3 --t-end 1 --initial /dev/zero
expect_usage "--delays /dev/zero" "--delays: /dev/zero:1: a line longer" --t-end 1 --delays /dev/zero
expect_usage "--graph file:/dev/zero" "--graph: /dev/zero:1: a line longer" \
  -N 4 --t-end 1 --graph file:/dev/zero
check_usage "empirical:file=/dev/zero" "--delay-law: /dev/zero:1: a line longer" \
  timeout 10 "$CLI" stability --delay-law empirical:file=/dev/zero
mkfifo "$tmp/rows.fifo"
(timeout 20 yes 0.5,0.5 >"$tmp/rows.fifo" 2>/dev/null </dev/null &)
check_usage "--initial FIFO of endless rows: a quarter of --max-memory" \
  "--initial: $tmp/rows.fifo: more than 2684354 bytes" \
  timeout 10 "$CLI" simulate --quiet -N 3 --t-end 1 --max-memory 0.01 --initial "$tmp/rows.fifo"
truncate -s 3000000 "$tmp/big.csv"
expect_usage "--initial above a quarter of --max-memory: refused before reading" \
  "--initial: $tmp/big.csv: 3000000 bytes, more than the 2684354 allowed" \
  -N 3 --t-end 1 --max-memory 0.01 --initial "$tmp/big.csv"

finish
