# SPDX-License-Identifier: BSD-3-Clause
# cases.sh - the cases of the attack (tests/attack/run.sh), by class. Each promise: exit 2 with one
# line naming the option or file for bad input; exit 1 with one line for run-time failures;
# nothing partial under an output name; no input overwritten.
# shellcheck shell=bash disable=SC2016,SC2034

Q="-q"
SMALL="-N 6 --t-end 2"
# A tiny sweep's results file, and a continuation CSV, as inputs of later cases.
MKSWEEP='"$CLI" sweep -N 5 --sigma 0,0.1 -R 2 --t-end 1 --output s.h5 -q'
MKCKPT='"$CLI" simulate -N 8 --t-end 2 --checkpoint c.ckpt -q'

# ---------------------------------------------------------------- memory safety
t memory 2 '--agents' '' '' continue -N 9223372036854775808 --sigma 0,0.1 --t-step 0.05 $Q
t memory 2 '--agents' '' '' simulate -N 18446744073709551615 $Q
t memory 2 '--agents' '' 's.h5.journal' sweep -N 4294967296 --sigma 0 -R 1 --output s.h5 $Q
t memory 2 '--realizations' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 18446744073709551615 --output s.h5 $Q
pre "$MKSWEEP"
t memory 2 's\.h5.*(twice|also in|same)' '' 'x.h5' merge s.h5 s.h5 --output x.h5
LONG=$(for i in 1 2 3 4 5 6 7 8 9 10 11 12; do printf 'q"x'"'"'$;y%s-%s/' "$i" "$(printf 'a%.0s' $(seq 200))"; done)
needs ffmpeg
pre 'mkdir -p "$LONG"'
t memory 0 '' "$LONG/m.gif" '' movie -N 4 --t-end 1 --sigma 0.1 --size 128x64 --output "$LONG/m.gif" $Q
needs tmpfs
pre 'mount_full'
t memory 1 '--output' '' 'full/x.h5' simulate -N 200 --t-end 50 --every 1 --output full/x.h5 $Q

# ---------------------------------------------------------------- silent wrong answers
t silent 2 '--t-end' '' '' simulate $SMALL --t-end 1e308 $Q
t silent 2 '--t-end' '' '' simulate $SMALL --dt 10 --t-end 1 $Q
t silent 2 '--t-end' '' '' simulate $SMALL --t-end 0x10 $Q
t silent 2 '--t-end' '' '' simulate $SMALL --t-end ' 5' $Q
t silent 2 '--t-end' '' '' simulate $SMALL --t-end '5 ' $Q
t silent 2 '--t-end' '' '' simulate $SMALL --t-end 1e-400 $Q
t silent 2 '--dt|--t-end' '' '' sweep -N 5 --sigma 0 -R 1 --dt 1e308 --t-end 1 --output s.h5 $Q
t silent 2 '--mu' '' '' stability -a 2 --mu 1e308 --sigma 0.2
t silent 2 '--mu' '' 'm.csv' stability-map --sigma 0.2 -a 1:2:2 --mu 1e300:1e301:2 --csv m.csv
t silent 2 '--coupling' '' '' meanfield -a -1 --t-end 5
pre 'printf "NaN,0\n0.5,0.5\n1,1\n" > i.csv'
t silent 2 '--initial' '' 'f.csv' simulate -N 3 --t-end 1 --initial i.csv --final f.csv $Q
pre 'printf "inf,0\n0.5,0.5\n1,1\n" > i.csv'
t silent 2 '--initial' '' 'f.csv' simulate -N 3 --t-end 1 --initial i.csv --final f.csv $Q
pre 'printf "0,0\r0.5,0.5\n1,1\n2,2\n" > i.csv'
t silent 2 '--initial' '' 'f.csv' simulate -N 3 --t-end 1 --initial i.csv --final f.csv $Q
pre 'printf "x,y\r\n0,0\r\n0.5,0.5\r\n1,1\r\n" > i.csv'
t silent 0 '' 'f.csv' '' simulate -N 3 --t-end 1 --initial i.csv --final f.csv $Q
# HDF5 results edited by h5py (Debian's python3): a field removed, a 2-D /runs.
DROPFIELD='/usr/bin/python3 -c "
import h5py, numpy.lib.recfunctions as rf
f = h5py.File(\"s.h5\", \"r+\"); r = f[\"runs\"][...]
del f[\"runs\"]; f[\"runs\"] = rf.repack_fields(r[[n for n in r.dtype.names if n != \"mean_distance\"]])"'
RESHAPE='/usr/bin/python3 -c "
import h5py
f = h5py.File(\"s.h5\", \"r+\"); r = f[\"runs\"][...]
del f[\"runs\"]; f[\"runs\"] = r.reshape(2, 2)"'
pre "$MKSWEEP && $DROPFIELD"
t silent 2 's\.h5.*mean_distance' '' 'x.h5' merge s.h5 --output x.h5
pre "$MKSWEEP && $RESHAPE"
t silent 2 's\.h5' '' 'x.h5' merge s.h5 --output x.h5

# ---------------------------------------------------------------- data loss and stuck states
t dataloss 2 '--checkpoint|--output' '' 'x.h5' simulate $SMALL --output x.h5 --checkpoint x.h5 $Q
t dataloss 2 '--final|--output' '' 'x.h5' simulate $SMALL --output x.h5 --final x.h5 $Q
pre 'printf "0,0\n1,0\n0,1\n" > i.csv'
t dataloss 2 '--final|--initial' 'i.csv' '' simulate -N 3 --t-end 1 --initial i.csv --final i.csv $Q
pre "$MKSWEEP"
t dataloss 2 '--csv' 's.h5' '' sweep -N 5 --sigma 0,0.1 -R 2 --t-end 1 --output s.h5 --csv s.h5 --force $Q
t dataloss 2 '--csv' '' 's.h5' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --csv s.h5.journal $Q
pre 'printf "sigma,branch,mean_distance\n0,ring,0.7\n" > c.csv'
t dataloss 2 '--csv|--continuation' 'c.csv' 's.h5' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --continuation c.csv --csv c.csv $Q
pre "$MKSWEEP"
t dataloss 2 '--output' 's.h5' '' merge s.h5 --output s.h5
pre ': > s.h5.journal'
t dataloss 0 '' 's.h5' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 $Q
pre ': > s.h5.journal'
t dataloss 0 '' 's.h5' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --resume $Q
pre "$MKCKPT"' && /usr/bin/python3 -c "
d = bytearray(open(\"c.ckpt\", \"rb\").read()); d[16:64] = b\"\\xff\" * 48
open(\"c.ckpt\", \"wb\").write(d)"'
t dataloss 2 '--restart' '' '' simulate --restart c.ckpt --t-end 4 $Q
pre "$MKCKPT"
t dataloss 2 '--max-memory' '' '' simulate --restart c.ckpt --t-end 4 --max-memory 0.000001 $Q
t dataloss 2 '--max-memory' '' '' simulate $SMALL --max-memory 1e-12 $Q
t dataloss 2 '--max-memory|--agents' '' 's.h5.journal' sweep -N 100000 --sigma 0 -R 1 --t-end 1 --max-memory 0.5 --output s.h5 $Q
t dataloss 2 '--max-memory|--agents' '' '' attractors -N 100000 --max-memory 0.5 --t-end 1 $Q

# ---------------------------------------------------------------- signals at fixed points
envs 'DS_TEST_SIGNAL_AT=setup'
t signals 1 'interrupt' '' 'x.h5 f.csv' simulate $SMALL --output x.h5 --final f.csv $Q
envs 'DS_TEST_SIGNAL_AT=step:50'
t signals 1 'interrupt' '' 'x.h5 f.csv' simulate $SMALL --output x.h5 --final f.csv $Q
envs 'DS_TEST_SIGNAL_AT=meanfield:run'
t signals 1 'interrupt' '' 'm.csv' meanfield -a 2 --sigma 0.2 --t-end 50 --csv m.csv
envs 'DS_TEST_SIGNAL_AT=bifurcation:curves'
t signals 1 'interrupt' '' 'b.csv' bifurcation --sigma 0,0.2 --csv b.csv
envs 'DS_TEST_SIGNAL_AT=stability-map:grid'
t signals 1 'interrupt' '' 'm.csv' stability-map --sigma 0.2 -a 0.5:3:6 --mu 0.5:3:5 --csv m.csv
envs 'DS_TEST_SIGNAL_AT=paper:fig1'
t signals 1 'interrupt' '' 'out/index.html' paper --quick --out out --quiet
envs 'DS_TEST_SIGNAL_AT=meanfield:staged'
t signals 1 'interrupt' '' 'm.csv m.h5' meanfield -a 2 --sigma 0.2 --t-end 20 --csv m.csv --output m.h5

# ---------------------------------------------------------------- messages and parsing rules
t messages 2 '--mu' '' '' simulate $SMALL --mu 1e19 $Q
t messages 2 '--dt' '' '' simulate $SMALL --dt 1e-12 $Q
t messages 2 '--ring-fraction' '' '' simulate $SMALL --ring-fraction -1 $Q
t messages 2 '--speed-tol' '' '' simulate $SMALL --speed-tol -1 $Q
t messages 2 '--alignment' '' '' simulate $SMALL --alignment 2 $Q
t messages 2 '--seed' '' '' simulate $SMALL --seed 1e3 $Q
t messages 2 '--threads' '' '' simulate $SMALL --threads 0x2 $Q
t messages 2 '--agents' '' '' simulate -N ' 6' --t-end 1 $Q
t messages 2 '--sigma' '' '' continue --sigma 0,-1 $Q
t messages 2 '--t-step' '' '' continue --t-step 0 $Q
t messages 2 '--coupling' '' '' continue --coupling -1 $Q
t messages 2 '--coupling' '' '' sweep -a -1 --sigma 0 -R 1 --output s.h5 $Q
t messages 2 '--coupling' '' '' stability -a -1 --mu 2 --sigma 0.2
t messages 2 '--noise' '' '' wave -N 6 --noise 0.1 $Q
t messages 2 '--continue' '' '' wave -N 6 --continue sigma $Q
t messages 2 '--state' '' '' wave -N 6 --state /nonexistent.csv $Q
t messages 2 '--history' '' '' simulate $SMALL --history wave:/nonexistent.csv $Q
t messages 2 'bogus' '' '' simulate --bogus
t messages 2 '--output' '' '' simulate $SMALL --output
needs ffmpeg
pre '"$CLI" simulate -N 4 --t-end 1 --output "a,b.h5" -q'
t messages 0 '' 'm.gif' '' movie --from 'a,b.h5' --size 128x128 --output m.gif $Q

# ---------------------------------------------------------------- delay laws (issue 11)
t silent 2 '--delay-law' '' '' simulate $SMALL --delay-law uniform:lo=1,hi=1e400 $Q
t silent 2 '--delay-law' '' '' simulate $SMALL --delay-law gamma:shape=1e-400 $Q
t silent 2 '--delay-law' '' '' simulate $SMALL --delay-law gamma:shape=0x10 $Q
t silent 2 '--delay-law' '' '' simulate $SMALL --delay-law 'uniform:lo= 1,hi=3' $Q
t silent 2 '--delay-law' '' '' simulate $SMALL --delay-law uniform:lo=1,lo=2,hi=inf $Q
t memory 2 '--delay-law' '' '' simulate $SMALL --delay-law lognormal:m=1000,s=1 $Q
t memory 2 '--delay-law' '' '' simulate $SMALL --delay-law uniform:lo=0,hi=1e15 $Q
t memory 2 '--delay-law' '' '' simulate $SMALL --delay-law exponential:mean=1e300 $Q
t messages 2 '--delay-law' '' '' simulate $SMALL --delay-law mixture:w=0.5,mu1=-5,sigma1=0 $Q
t messages 2 '--delay-law' '' '' simulate $SMALL --delay-law 'empirical:file=/dev/null' $Q
pre 'printf "2.5\n" > one.csv'
t messages 2 'one\.csv' '' '' simulate $SMALL --delay-law empirical:file=one.csv $Q
pre 'printf "2\n2\n2\n" > same.csv'
t messages 2 'same\.csv' '' '' simulate $SMALL --delay-law empirical:file=same.csv $Q
pre 'printf "1\n2\n3\n" > d.csv'
t dataloss 2 '--delay-law|--final' 'd.csv' '' simulate $SMALL --delay-law empirical:file=d.csv --final d.csv $Q
t messages 2 '--delay-law' '' '' simulate $SMALL --delay-law 'gauss:sigma=0.1,' $Q
t messages 2 '--delay-law' '' '' simulate $SMALL --delay-law ':lo=1' $Q
t messages 2 '--sigma' '' '' simulate $SMALL --delay-law uniform --mu 0.1 --sigma 1 $Q

# ---------------------------------------------------------------- graphs and time-varying delays
pre 'printf "0,nan\n1,0\n" > gnan.csv'
t silent 2 'gnan\.csv' '' '' simulate -N 2 --t-end 1 --graph file:gnan.csv $Q
pre 'printf "0,-1\n-1,0\n" > gneg.csv'
t silent 2 '--graph' '' '' simulate -N 2 --t-end 1 --graph file:gneg.csv $Q
t messages 2 '--graph' '' '' simulate $SMALL --graph regular:k=0 $Q
t messages 2 '--graph' '' '' simulate -N 5 --t-end 1 --graph regular:k=3 $Q
t messages 2 '--graph' '' '' simulate $SMALL --graph ws:k=-2 $Q
t memory 2 '--graph' '' '' simulate -N 5 --t-end 1 --graph regular:k=18446744073709551615 $Q
t silent 2 '--switch-rate' '' '' simulate $SMALL --switch-rate 1e300 $Q
t silent 2 '--modulation' '' '' simulate $SMALL --modulation 0.5:inf $Q
t silent 2 '--modulation' '' '' simulate $SMALL --modulation 0.5:1:2 $Q
t silent 2 '--noise' '' '' simulate $SMALL --noise nan $Q
t silent 2 '--noise' '' '' simulate $SMALL --noise inf $Q
t silent 2 '--signal-speed' '' '' simulate $SMALL --signal-speed -1 $Q
t silent 2 '--signal-range' '' '' simulate $SMALL --signal-speed 2 --signal-range inf $Q
t silent 2 '--signal-speed' '' '' simulate $SMALL --signal-speed 1e-300 $Q
t messages 2 '--axis' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --axis noise=-1 --output s.h5 $Q
t messages 2 '--axis' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --axis nosuch=1,2 --output s.h5 $Q
t messages 2 '--axis' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --axis alpha=-1 --output s.h5 $Q

# ---------------------------------------------------------------- regressions from the fuzzers
# A results file whose compound member lies past the end of the record (HDF5 1.10 read out of
# bounds); a checkpoint asking for 100,000 OpenMP threads (1.6 GB, then out of memory).
pre 'cp "$SRC/tests/attack/data/member_offset_past_end.h5res" r.h5'
t memory 2 'r\.h5' '' 'x.h5' merge r.h5 --output x.h5
# A results file whose symbol table's node lies past its end: malformed (exit 2), not the
# machine's I/O error (exit 1).
pre 'cp "$SRC/tests/attack/data/address_past_end.h5res" r.h5'
t memory 2 'r\.h5' '' 'x.h5' merge r.h5 --output x.h5
pre 'cp "$SRC/tests/attack/data/threads_100000.ckpt" c.ckpt'
t memory 2 '--restart' '' '' simulate --restart c.ckpt --t-end 4 $Q

# ---------------------------------------------------------------- every numeric option, bad numbers
# Every command's numeric options (one rule for all, cli/options.h): hex, spaces, nan, overflow,
# underflow, junk, an empty value and a negative count are refused with exit 2 and one line
# naming the option, before anything runs.
SCALAR_BAD=("0x10" " 1" "1 " "nan" "1e309" "1e-400" "1.5abc" "")
numeric_options() {
  case $1 in
  simulate) echo agents coupling mu sigma delay-min box seed delay-seed dt t-end threads max-memory \
    ring-fraction speed-tol alignment every snapshots snapshot-spacing lyapunov lyapunov-interval ;;
  sweep) echo realizations delay-min box seed delay-seed dt t-end max-memory ring-fraction \
    speed-tol alignment threads ;;
  continue) echo agents coupling mu seed delay-seed dt t-step window-fraction ;;
  meanfield) echo coupling mu sigma delay-min dt t-end swirl every ;;
  bifurcation) echo n-max a-max mu-max ;;
  stability) echo coupling mu sigma delay-min ;;
  stability-map) echo sigma delay-min threads ;;
  movie) echo agents coupling mu seed delay-seed dt t-end frame-every fps ;;
  attractors) echo agents coupling mu sigma seed dt t-end delay-seed-start max-seeds threads ;;
  wave) echo agents coupling mu sigma seed delay-seed to points tol max-iter roots ;;
  esac
}
LIST_BAD=("1,,2" "0x1,2" "1:2" "1:2:0" "nan,1" "2:1:3" "1e309")
list_options() {
  case $1 in
  sweep) echo agents coupling mu sigma ;;
  continue) echo sigma ;;
  movie) echo sigma ;;
  stability-map) echo coupling mu ;;
  esac
}
for cmd in simulate sweep continue meanfield bifurcation stability stability-map movie attractors wave; do
  for opt in $(numeric_options $cmd); do
    for v in "${SCALAR_BAD[@]}"; do
      t numbers 2 "--$opt" '' '' $cmd "--$opt" "$v"
    done
  done
  for opt in $(list_options $cmd); do
    for v in "${LIST_BAD[@]}"; do
      t numbers 2 "--$opt" '' '' $cmd "--$opt" "$v"
    done
  done
done

# ---------------------------------------------------------------- endless inputs (issue 30, item 11)
# Every text input stops at a line of 1 MiB and a file of a quarter of --max-memory (1 GiB for an
# empirical law's file); a pipe is counted as it is read.
t inputs 2 '--initial.*/dev/zero' '' '' simulate -N 3 --t-end 1 --initial /dev/zero $Q
t inputs 2 '--delays.*/dev/zero' '' '' simulate --t-end 1 --delays /dev/zero $Q
t inputs 2 '--graph.*/dev/zero' '' '' simulate -N 4 --t-end 1 --graph file:/dev/zero $Q
t inputs 2 '--delay-law.*/dev/zero' '' '' stability --delay-law empirical:file=/dev/zero
pre 'mkfifo z.fifo && (timeout 20 cat /dev/zero >z.fifo 2>/dev/null </dev/null &)'
t inputs 2 '--delay-law.*z\.fifo' '' '' stability --delay-law empirical:file=z.fifo
pre 'mkfifo r.fifo && (timeout 20 yes 0.5,0.5 >r.fifo 2>/dev/null </dev/null &)'
t inputs 2 '--initial.*r\.fifo.*more than' '' '' simulate -N 3 --t-end 1 --max-memory 0.01 --initial r.fifo $Q
# ---------------------------------------------------------------- failures of the machine (issue 30)
# A nearly full disk (8 KB left): every output larger than that fails with exit 1 and one line
# naming it, and nothing is left under its name.
for ext in png svg pdf; do
  needs tmpfs
  pre 'mount_nearly_full'
  t machine 1 "--plot.*full/p\\.$ext" '' "full/p.$ext full/p.$ext.tmp" simulate -N 6 --t-end 2 --plot full/p.$ext $Q
done
# CSV outputs larger than the stdio buffer: the error flagged while writing (exit 0, no file, before).
needs tmpfs
pre 'mount_nearly_full'
t machine 1 '--final.*full/f\.csv' '' 'full/f.csv full/f.csv.tmp' simulate -N 400 --t-end 0.5 --final full/f.csv $Q
needs tmpfs
pre 'mount_nearly_full'
t machine 1 '--csv.*full/c\.csv' '' 'full/c.csv full/c.csv.tmp' continue -N 5 --sigma 0:0.3:60 --t-step 0.5 --csv full/c.csv $Q
needs tmpfs
pre 'mount_nearly_full'
t machine 1 '--csv.*full/b\.csv' '' 'full/b.csv full/b.csv.tmp' bifurcation --sigma 0,0.3 --csv full/b.csv
needs tmpfs
pre 'mount_nearly_full'
t machine 1 '--csv.*full/m\.csv' '' 'full/m.csv full/m.csv.tmp' stability-map --sigma 0.2 -a 0.5:3:20 --mu 0.5:3:20 --csv full/m.csv $Q
# Standard output that cannot be written: exit 1, one line (exit 0 before).
outto /dev/full
t machine 1 'standard output' '' '' simulate $SMALL --json $Q
outto /dev/full
t machine 1 'standard output' '' '' stability -a 2 --mu 2 --sigma 0.2 --json
# A sweep's CSV on the full disk: exit 1 naming --csv, and no results file either (all or none);
# the journal stays for --resume.
needs tmpfs
pre 'mount_nearly_full'
t machine 1 '--csv.*full/s\.csv' '' 's.h5 full/s.csv' sweep -N 5 --sigma 0:0.3:40 -R 4 --t-end 1 --output s.h5 --csv full/s.csv $Q
# Paths that collide with --plot-dir: refused before any run, no journal left.
t machine 2 '--plot-dir|--output' '' 's.h5.journal' sweep -N 5 --sigma 0,0.1 -R 1 --t-end 1 --output s.h5 --plot-dir s.h5 $Q
t machine 2 '--plot-dir|--csv' '' 's.h5.journal' sweep -N 5 --sigma 0,0.1 -R 1 --t-end 1 --output s.h5 --csv p --plot-dir p $Q
t machine 2 '--plot-dir|--output' '' 's.h5.journal' sweep -N 5 --sigma 0,0.1 -R 1 --t-end 1 --output s.h5 --plot-dir s.h5.journal $Q
# --shard: digits only, within 64 bits.
t machine 2 '--shard' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --shard 1/99999999999999999999 $Q
t machine 2 '--shard' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --shard -1/2 $Q
t machine 2 '--shard' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --shard ' 0/2' $Q
# Smaller: a key given twice, a dangling symlink.
t machine 2 '--delay-law.*shape' '' '' simulate $SMALL --delay-law gamma:shape=2,shape=3 $Q
pre 'ln -s nowhere/f.csv f.csv'
t machine 2 '--final.*f\.csv' '' '' simulate $SMALL --final f.csv $Q

# ---------------------------------------------------------------- one validation (issue 30, item 9)
# A delay too long for the history is blamed on what makes it long: the spread, not the mean.
t params 2 '^delayswarm: --sigma: ' '' '' simulate -N 3 --t-end 1 --sigma 1e308 $Q

# ---------------------------------------------------------------- the input at fault (issue 30, item 8)
t params 2 '^delayswarm: --signal-range: ' '' '' simulate -N 5 --t-end 1 --signal-speed 0.01 --signal-range 0.001 $Q
t params 2 '^delayswarm: --ics: the records' '' '' sweep --sigma 0 --ics 100000000 --realizations 1 --t-end 1 --max-memory 1 --output s.h5 $Q

# ---------------------------------------------------------------- the last of issue 30
# merge's outputs all or none: the CSV on the full disk takes the results file with it (a
# complete m.h5 was left before, the message blaming --output).
needs tmpfs
pre '"$CLI" sweep -N 5 --sigma 0:0.3:40 -R 4 --t-end 1 --output s.h5 -q && mount_nearly_full'
t machine 1 '--csv.*full/m\.csv' 's.h5' 'm.h5 m.h5.tmp full/m.csv' merge s.h5 --output m.h5 --csv full/m.csv
# A sweep's journal that is a FIFO or a device (opening a FIFO waited for a writer; /dev/zero
# was read without end): refused before it is opened.
pre 'mkfifo s.h5.journal'
t inputs 2 '--output.*not a regular file' '' 's.h5' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 $Q
pre 'ln -s /dev/zero s.h5.journal'
t inputs 2 '--resume.*not a regular file' '' 's.h5' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --resume $Q
# The continuation curves of --plot-dir: /dev/zero refused at the line bound (grown before).
t inputs 2 '--continuation.*a line longer' '' 's.h5' sweep -N 5 --sigma 0,0.1 -R 1 --t-end 1 --output s.h5 --plot-dir p --continuation /dev/zero $Q
# movie --from with a coordinate of 1e308 (exit 1 "cannot render frame 0" before).
pre '"$CLI" simulate -N 5 --t-end 1 --every 10 --output t.h5 -q && /usr/bin/python3 -c "
import h5py
with h5py.File(\"t.h5\", \"r+\") as f:
    d = f[\"/particles/swarm/position/value\"]; a = d[()]; a[0, 0, 0] = 1e308; a[0, 1, 1] = -1e308; d[...] = a"'
t params 2 '^delayswarm: --from: .*too far out' '' 'm.gif' movie --from t.h5 --size 200x100 --output m.gif $Q
# The classification thresholds through the library's one check (also for NaN and infinity).
t params 2 '^delayswarm: --ring-fraction: ' '' '' simulate $SMALL --ring-fraction 0 $Q
t params 2 '^delayswarm: --alignment: must be in \[0, 1\]' '' 'f.csv' simulate $SMALL --alignment 1.5 --final f.csv $Q
t params 2 '^delayswarm: --speed-tol: ' '' 's.h5.journal' sweep -N 5 --sigma 0 -R 1 --t-end 1 --output s.h5 --speed-tol -1 $Q
# t_end not a multiple of dt: the run ends at the step nearest t_end (exit 0, a complete file).
t params 0 '' 'f.csv' '' simulate -N 5 --dt 0.6 --t-end 1 --final f.csv $Q
