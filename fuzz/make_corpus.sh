#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# make_corpus.sh - rebuilds the seed corpus in fuzz/corpus/ with the project's own writers
# (the CLI given as DS_CLI, default build/delayswarm; an ASan build needs ASAN_OPTIONS=detect_leaks=0), plus a few broken files made from them.
# The corpus is committed; rerun this when a file format changes (docs/testing.md).
#
#   csv/         delay matrices, initial states, headers, CRLF, and refused shapes
#   checkpoint/  first byte = the harness's mode (00: the file as is, 01: checksum fixed by the
#                harness), then a checkpoint from `simulate --checkpoint`, or a broken one
#   options/     command lines, one word a line, the command first (fuzz_options.c)
#   results/     results files from `sweep --output` (named without .h5: .gitignore ignores
#                *.h5), one without /runs, a truncated one, a text file
set -euo pipefail
cli=${DS_CLI:-$(dirname "$0")/../build/delayswarm}
cli=$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rm -rf corpus && mkdir -p corpus/csv corpus/checkpoint corpus/results corpus/options

# --- CSV: written here (the readers' inputs are files users write), then a simulate --final
c=corpus/csv
printf '0,1.5,2\n1.5,0,2.25\n2,2.25,0\n' >$c/matrix3.csv
printf 'x,y,vx,vy\n0.1,0.2,0,0\n-1e-3,4.5e2,0.5,-0.5\n' >$c/header4.csv
printf '# delays\n 1 , 2 \n\t3,\t4\n\n' >$c/comment_spaces.csv
printf '1,2\r\n3,4\r\n' >$c/crlf.csv
printf '0x1p-3,+2.5,-0,1e-308\n' >$c/hex_signs.csv
printf '1,2\n3\n' >$c/ragged.csv
printf '1,2\n3,nan\n' >$c/nan_field.csv
printf 'NaN,1\n2,3\n' >$c/nan_header.csv
printf '1,2\r3,4\n' >$c/cr_inside.csv
printf '1;2\n' >$c/semicolon.csv
printf '1,2\n3,4' >$c/no_final_newline.csv
"$cli" simulate -N 4 --t-end 0.5 --dt 0.05 --quiet --final "$tmp/final.csv" >/dev/null
cp "$tmp/final.csv" $c/final4.csv

# --- checkpoints
k=corpus/checkpoint
ckpt() { # name, simulate options...
  local name=$1
  shift
  "$cli" simulate --quiet --t-end 0.3 --dt 0.05 --checkpoint "$tmp/$name.ckpt" "$@" >/dev/null
  { printf '\0'; cat "$tmp/$name.ckpt"; } >$k/$name
  { printf '\1'; cat "$tmp/$name.ckpt"; } >$k/$name.fixsum
}
ckpt n3 -N 3 --mu 0.2
ckpt n2_sigma -N 2 --mu 0.3 --sigma 0.1 --window 0.1:0.3 --history linear
printf '0,0.2,0.1\n0.2,0,0.15\n0.1,0.15,0\n' >"$tmp/d3.csv"
ckpt n3_matrix -N 3 --delays "$tmp/d3.csv"
head -c 101 $k/n3 >$k/n3_truncated
{ printf '\0'; head -c 8 "$tmp/n3.ckpt"; printf '\11\0\0\0'; tail -c +13 "$tmp/n3.ckpt"; } >$k/n3_version9
# n = 2^31 in the header, the checksum fixed: the allocation must be refused, not attempted
{ printf '\1'; head -c 16 "$tmp/n3.ckpt"; printf '\0\0\0\200\0\0\0\0'; tail -c +25 "$tmp/n3.ckpt"; } >$k/n_huge.fixsum

# --- results
r=corpus/results
"$cli" sweep -N 3 --mu 0.2 --sigma 0,0.1 -R 2 --t-end 0.5 --dt 0.05 --threads 1 --quiet \
  --output "$tmp/sweep.h5" >/dev/null
cp "$tmp/sweep.h5" $r/sweep4
"$cli" sweep -N 2 --mu 0.2 --sigma 0.05 -R 1 --t-end 0.2 --dt 0.05 --threads 1 --quiet \
  --shard 0/2 --output "$tmp/shard.h5" >/dev/null
cp "$tmp/shard.h5" $r/shard0of2
# the same file with the link "runs" in the root group's name heap renamed "rune" (still in
# B-tree order after "points"): an HDF5 file without /runs
python3 -c 'import sys; d = open(sys.argv[1], "rb").read(); k = b"runs\0\0\0\0points\0"
assert d.count(k) == 1; open(sys.argv[2], "wb").write(d.replace(k, b"rune" + k[4:]))' \
  $r/sweep4 $r/no_runs
head -c 1500 $r/sweep4 >$r/sweep4_truncated
printf 'not an HDF5 file\n' >$r/text
# --- command lines: the first word is the command; one option or value a line
o=corpus/options
w() { # name, words...
  local name=$1
  shift
  printf '%s\n' "$@" >$o/$name
}
w simulate simulate -N 20 -a 2.5 --mu 1 --sigma 0.1 --dt 0.05 --t-end 10 --window 5:10 --json -q
w simulate_files simulate --delays d.csv --initial i.csv --output o.h5 --final f.csv \
  --checkpoint c.ckpt --plot p.png --every 5
w simulate_limits simulate --threads 0 --max-memory 0.5 --ring-fraction 0.5 --speed-tol 0.05 \
  --alignment 0.9 --box 2 --history linear --seed 7 --delay-seed 9 --delay-min 0 --delay-max inf
w simulate_bad simulate -N 1e3 --dt 0x10 --t-end=+3 --mu " 2" --sigma nan --agents=
w simulate_collide simulate --output x.h5 --checkpoint x.h5
w simulate_help simulate -qh
w continue continue -N 10 --sigma 0:0.5:26 --start ring --direction both --t-step 50 \
  --window-fraction 0.2 --csv c.csv --json
w continue_values continue --sigma 0.1,0.2,0.3 --start rotating --direction down --sigma 1e-400
w attractors attractors -N 30 --sigma 0.15 --max-seeds 5 --delay-seed-start 3 --size 800x600 \
  --plot a.svg --threads 2 --json
w attractors_bad attractors --size 0x-1 --max-seeds 0 --plot a.gif -- extra
du -sb corpus corpus/* | sed 's/^/make_corpus: /'
