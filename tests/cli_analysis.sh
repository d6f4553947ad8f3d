#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_analysis.sh - the analysis subcommands: bad input exits 2 with one line naming the option;
# the JSON keys the issue names are present; outputs appear all together or not at all. Prints one line per case and "N passed, M failed".
cli=${DS_CLI:?DS_CLI must name the delayswarm binary}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
bad() { # name option args...
    local name=$1 opt=$2; shift 2
    "$cli" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$opt" "$tmp/err"; then
        echo "ok   $name"; pass=$((pass+1))
    else echo "FAIL $name: rc $rc, stderr: $(cat "$tmp/err")"; fail=$((fail+1)); fi
}
keys() { # name keys... -- args...
    local name=$1; shift; local k=(); while [ "$1" != "--" ]; do k+=("$1"); shift; done; shift
    if "$cli" "$@" >"$tmp/out" 2>"$tmp/err"; then
        local miss=""; for key in "${k[@]}"; do grep -q "\"$key\":" "$tmp/out" || miss="$miss $key"; done
        if [ -z "$miss" ]; then echo "ok   $name"; pass=$((pass+1)); else echo "FAIL $name: missing$miss"; fail=$((fail+1)); fi
    else echo "FAIL $name: rc $?"; fail=$((fail+1)); fi
}
bad "stability: sigma < 0" --sigma stability --sigma -0.1
bad "stability: non-finite a" --coupling stability -a nan
bad "stability: unknown option" --bogus stability --bogus 1
bad "meanfield: dt <= 0" --dt meanfield --dt 0
bad "meanfield: non-finite mu" --mu meanfield --mu inf
bad "meanfield: too long for memory" --t-end meanfield --t-end 1e12
bad "bifurcation: sigma < 0" --sigma bifurcation --sigma 0.2,-1
bad "bifurcation: empty list" --sigma bifurcation --sigma ""
bad "bifurcation: n-max above 100" --n-max bifurcation --n-max 101
bad "bifurcation: a-max 0" --a-max bifurcation --a-max 0
bad "bifurcation: mu-max not a number" --mu-max bifurcation --mu-max 0x10
bad "bifurcation: --csv and --plot one file" --csv bifurcation --csv "$tmp/same.png" --plot "$tmp/same.png"
bad "bifurcation: --csv named like --plot's temporary" --csv bifurcation --plot "$tmp/t.png" --csv "$tmp/t.png.tmp"
bad "bifurcation: a stray argument" stray bifurcation stray
bad "bifurcation: --size not single, double or WxH" --size bifurcation --size huge --plot "$tmp/s.png"
bad "bifurcation: --size in inches refused" --size bifurcation --size 7x3 --plot "$tmp/s.png"
bad "stability-map: --size too small" --size stability-map --sigma 0 -a 1:2:2 --mu 1 --size 10x10 --plot "$tmp/s.png"
bad "meanfield: --size trailing text" --size meanfield --size 800x600px --plot "$tmp/s.png"
bad "stability-map: empty range" --coupling stability-map --sigma 0 -a 2:1:3 --mu 1:2:2
bad "stability-map: grid too large" --coupling stability-map --sigma 0 -a 0.1:5:10000 --mu 0.1:5:10000
bad "stability-map: missing --mu" --mu stability-map --sigma 0 -a 1:2:2
bad "stability-map: threads < 0" --threads stability-map --sigma 0 -a 1:2:2 --mu 1 --threads -1
# Cells are solved in parallel but written in grid order: the CSV must not depend on --threads.
if "$cli" stability-map --sigma 0.2 -a 0.2:4:5 --mu 0.2:3:4 --threads 1 --csv "$tmp/sm1.csv" &&
    "$cli" stability-map --sigma 0.2 -a 0.2:4:5 --mu 0.2:3:4 --threads 2 --csv "$tmp/sm2.csv" &&
    [ "$(wc -l <"$tmp/sm1.csv")" -eq 21 ] && cmp -s "$tmp/sm1.csv" "$tmp/sm2.csv"; then
    echo "ok   stability-map: same CSV with 1 and 2 threads"; pass=$((pass+1))
else echo "FAIL stability-map: CSV differs between 1 and 2 threads (or a run failed)"; fail=$((fail+1)); fi
keys "stability JSON" unstable_roots rightmost re im -- stability -a 2 --mu 2 --sigma 0.2 --json
keys "meanfield JSON" state speed radius frequency closed_form -- meanfield -a 2 --mu 2 --sigma 0.2 --t-end 100 --json
keys "bifurcation JSON" zfh approximate exact a mu -- bifurcation --sigma 0,0.6 --json
"$cli" bifurcation --sigma 0.4 --csv "$tmp/b.csv" >/dev/null 2>&1
if head -1 "$tmp/b.csv" | grep -qx "sigma,curve,n,omega,a,mu" && grep -q ",hopf_exact," "$tmp/b.csv" \
   && grep -q ",pitchfork," "$tmp/b.csv" && grep -q ",global," "$tmp/b.csv" && grep -q ",hopf," "$tmp/b.csv"; then
    echo "ok   bifurcation CSV columns and curves"; pass=$((pass+1))
else echo "FAIL bifurcation CSV"; fail=$((fail+1)); fi
# --plot: a PNG of the stated default size (width and height from the IHDR chunk), with no .tmp
png_wh() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }
plot() { # name file want_wh args...
    local name=$1 file=$2 want=$3; shift 3
    rm -f "$file"
    if "$cli" "$@" >"$tmp/out" 2>"$tmp/err" && [ -s "$file" ] && [ ! -e "$file.tmp" ] \
       && [ "$(head -c 8 "$file" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] && [ "$(png_wh "$file")" = "$want" ]; then
        echo "ok   $name"; pass=$((pass+1))
    else echo "FAIL $name: rc $?, size '$(png_wh "$file" 2>/dev/null)', stderr: $(head -c 300 "$tmp/err")"; fail=$((fail+1)); fi
}
plot "bifurcation --plot (4 panels side by side)" "$tmp/bif.png" "2720 640" bifurcation --n-max 1 --plot "$tmp/bif.png"
# One panel: 300 pixels more for the legend below it (ds_plot_bifurcation).
plot "bifurcation --plot (1 panel)" "$tmp/bif1.png" "680 940" bifurcation --sigma 0.3 --n-max 1 --plot "$tmp/bif1.png"
plot "stability-map --plot" "$tmp/map.png" "760 640" stability-map --sigma 0.2 -a 0.2:4:6 --mu 0.2:4:5 --plot "$tmp/map.png"
plot "meanfield --plot" "$tmp/mf.png" "1100 520" meanfield --t-end 50 --plot "$tmp/mf.png"
# --size: a journal's column at 300 dpi (3.4 in, 7 in wide), or W x H pixels.
# A single column's four panels in two rows of two, the height from that layout (1020 x 1185).
plot "bifurcation --size single" "$tmp/bs.png" "1020 1185" bifurcation --n-max 1 --size single --plot "$tmp/bs.png"
plot "stability-map --size double" "$tmp/ms.png" "2100 1785" stability-map --sigma 0.2 -a 0.2:4:6 --mu 0.2:4:5 --size double --plot "$tmp/ms.png"
plot "meanfield --size 1200x500" "$tmp/ms2.png" "1200 500" meanfield --t-end 50 --size 1200x500 --plot "$tmp/ms2.png"
# The PDF of --size single is the same 3.4 in wide: 245 points.
if "$cli" bifurcation --n-max 1 --size single --plot "$tmp/bs.pdf" 2>"$tmp/err" &&
    grep -aq "MediaBox \[ *0 0 245 285" "$tmp/bs.pdf"; then
    echo "ok   bifurcation --size single: PDF 245 x 285 points"; pass=$((pass+1))
else echo "FAIL bifurcation --size single PDF: $(grep -ao 'MediaBox[^]]*' "$tmp/bs.pdf" | head -1) $(cat "$tmp/err")"; fail=$((fail+1)); fi
bad "bifurcation: --plot with an unknown format" --plot bifurcation --plot "$tmp/x.gif"
# The CSV is renamed only once the figure is written: a figure that fails leaves neither.
mkdir -p "$tmp/bf/f.png.tmp" && touch "$tmp/bf/f.png.tmp/x"
"$cli" bifurcation --sigma 0.3 --n-max 1 --csv "$tmp/bf/b.csv" --plot "$tmp/bf/f.png" >/dev/null 2>"$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ "$(ls -A "$tmp/bf")" = f.png.tmp ]; then
    echo "ok   bifurcation: a figure that fails leaves no CSV"; pass=$((pass+1))
else echo "FAIL bifurcation: failed figure: rc $rc, left $(ls -A "$tmp/bf"), $(cat "$tmp/err")"; fail=$((fail+1)); fi
bad "stability-map: --plot needs ascending values" --coupling stability-map --sigma 0 -a 2,1 --mu 1 --plot "$tmp/x.png"
bad "meanfield: --output not .h5" --output meanfield --output "$tmp/x.csv"
bad "meanfield: --every 0" --every meanfield --every 0
if "$cli" meanfield --t-end 10 --every 10 --output "$tmp/mf.h5" >/dev/null 2>"$tmp/err" && [ ! -e "$tmp/mf.h5.tmp" ] \
   && h5dump -H "$tmp/mf.h5" >"$tmp/h5" 2>&1 && grep -q 'DATASET "position"' "$tmp/h5" && grep -q 'DATASET "velocity"' "$tmp/h5" \
   && grep -q 'DATASET "time"' "$tmp/h5" && grep -q 'ATTRIBUTE "code_version"' "$tmp/h5" \
   && grep -q 'DATASET "time"' "$tmp/h5" && h5dump -d /meanfield/time "$tmp/mf.h5" | grep -q "( 101 )"; then
    echo "ok   meanfield --output: /meanfield time[101], position, velocity, /parameters"; pass=$((pass+1))
else echo "FAIL meanfield --output: $(cat "$tmp/err")"; fail=$((fail+1)); fi
if "$cli" meanfield --t-end 10 --output /nonexistent/dir/mf.h5 >/dev/null 2>"$tmp/err"; then rc=0; else rc=$?; fi
if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- --output "$tmp/err"; then
    echo "ok   meanfield --output to a missing directory: refused up front, exit 2 naming --output"; pass=$((pass+1))
else echo "FAIL meanfield --output missing dir: rc $rc, stderr: $(cat "$tmp/err")"; fail=$((fail+1)); fi
keys "stability --verify JSON" verify argument_principle_count agrees -- stability -a 2 --mu 2 --sigma 0.2 --verify --json
if "$cli" stability -a 5 --mu 1 --sigma 0.3 --verify --json | grep -q '"argument_principle_count":2,"agrees":true'; then
    echo "ok   stability --verify agrees (a=5 mu=1 sigma=0.3: 2)"; pass=$((pass+1))
else echo "FAIL stability --verify"; fail=$((fail+1)); fi
# issue 16: out-of-domain inputs refused up front with one line naming the option, no output left
bad "stability: sigma 20 (bounded work)" --sigma stability --sigma 20 --json
bad "stability: mu 1e308" --mu stability --mu 1e308
bad "stability: a 1e308" --coupling stability -a 1e308
bad "stability: a < 0" --coupling stability -a -1
bad "meanfield: a < 0" --coupling meanfield -a -1
bad "meanfield: no step" --t-end meanfield --t-end 0.001
bad "meanfield: delay too long for memory" --mu meanfield --mu 1e300 --t-end 10
nofile() { # name file: the named file and its temporary must not exist
    if [ ! -e "$2" ] && [ ! -e "$2.tmp" ]; then echo "ok   $1: no output left"; pass=$((pass+1))
    else echo "FAIL $1: $2 left behind"; fail=$((fail+1)); fi
}
bad "stability-map: a cell outside the domain" --mu stability-map --sigma 0 -a 1,2 --mu 1,1e308 --csv "$tmp/dom.csv"
nofile "stability-map: a cell outside the domain" "$tmp/dom.csv"
# A cell that cannot be computed (roots never agree within 600 nodes): exit 1 naming the cell.
# a = 2, sigma = 12 fails so with the reference LAPACK and OpenBLAS (tests/test_stability.c says
# why); where another LAPACK build converges, the map's cell is `stability`'s result instead.
"$cli" stability-map --sigma 12 -a 2 --mu 2 --csv "$tmp/nan.csv" >/dev/null 2>"$tmp/err"; rc=$?
if "$cli" stability --sigma 12 -a 2 --mu 2 --json >"$tmp/alone.json" 2>/dev/null; then
    echo "note: a = 2, sigma = 12 converges with this LAPACK; the uncomputable-cell case is not met"
    re=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["rightmost"][0]["re"]))' "$tmp/alone.json")
    if [ $rc -eq 0 ] && python3 -c 'import csv,sys; r = list(csv.DictReader(open(sys.argv[1]))); sys.exit(len(r) != 1 or float(r[0]["max_re"]) != float(sys.argv[2]))' "$tmp/nan.csv" "$re"; then
        echo "ok   stability-map: the cell is stability's result"; pass=$((pass+1))
    else echo "FAIL stability-map converged cell: rc $rc, $(cat "$tmp/err")"; fail=$((fail+1)); fi
else
    if [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "cell a = 2, mu = 2" "$tmp/err"; then
        echo "ok   stability-map: an uncomputable cell is exit 1 naming it, not a NaN row"; pass=$((pass+1))
    else echo "FAIL stability-map uncomputable cell: rc $rc, $(cat "$tmp/err")"; fail=$((fail+1)); fi
    nofile "stability-map: uncomputable cell" "$tmp/nan.csv"
fi
# Signals at fixed points (DS_TEST_SIGNAL_AT raises SIGINT there): exit 1, one line, no output.
sig() { # name point file args...
    local name=$1 point=$2 file=$3; shift 3
    DS_TEST_SIGNAL_AT=$point "$cli" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
    if [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q interrupted "$tmp/err" \
       && [ ! -e "$file" ] && [ ! -e "$file.tmp" ] && [ ! -s "$tmp/out" ]; then
        echo "ok   $name: SIGINT -> exit 1, one line, no output"; pass=$((pass+1))
    else echo "FAIL $name: rc $rc, stderr: $(cat "$tmp/err")"; fail=$((fail+1)); fi
}
sig "stability-map" stability-map:grid "$tmp/sig.csv" stability-map --sigma 0.2 -a 0.5:3:4 --mu 0.5:3:3 --csv "$tmp/sig.csv"
sig "meanfield" meanfield:run "$tmp/sig.h5" meanfield --t-end 50 --output "$tmp/sig.h5" --json
sig "bifurcation" bifurcation:curves "$tmp/sigb.csv" bifurcation --sigma 0.2 --csv "$tmp/sigb.csv"
sig "meanfield (every output staged)" meanfield:staged "$tmp/sig2.csv" meanfield --t-end 20 \
    --csv "$tmp/sig2.csv" --output "$tmp/sig2.h5" --plot "$tmp/sig2.png"
# meanfield's outputs are all or nothing: when one fails after the others were written, none of
# them is left (nor any temporary), exit 1 with one line naming the one that failed.
allornone() { # name named-in-stderr dir blocker args...: dir holds nothing but blocker after
    local name=$1 what=$2 d=$3 blocker=$4; shift 4
    "$cli" meanfield --t-end 20 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
    local left; left=$(cd "$d" && ls -A | grep -vx -- "$blocker" | tr '\n' ' ')
    if [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF -- "$what" "$tmp/err" && [ -z "$left" ]; then
        echo "ok   meanfield: $name -> exit 1, one line, no output left"; pass=$((pass+1))
    else echo "FAIL meanfield $name: rc $rc, left '$left', stderr: $(cat "$tmp/err")"; fail=$((fail+1)); fi
}
# The figure fails last (a directory holds its temporary's name): the CSV and HDF5 file, already
# written, must not appear.
mkdir -p "$tmp/ao1/f.png.tmp" && touch "$tmp/ao1/f.png.tmp/x"
allornone "the figure fails after the CSV and HDF5" "f.png" "$tmp/ao1" f.png.tmp --csv "$tmp/ao1/r.csv" \
    --output "$tmp/ao1/r.h5" --plot "$tmp/ao1/f.png"
# The HDF5 file fails (a directory where its temporary is renamed) after the CSV was written.
mkdir -p "$tmp/ao2" "$tmp/ao2h/r.h5.tmp" && touch "$tmp/ao2h/r.h5.tmp/x"
allornone "the HDF5 file fails after the CSV" "r.h5" "$tmp/ao2" none --csv "$tmp/ao2/r.csv" \
    --output "$tmp/ao2h/r.h5" --plot "$tmp/ao2/f.png"
[ "$(ls -A "$tmp/ao2h")" = r.h5.tmp ] && [ -e "$tmp/ao2h/r.h5.tmp/x" ] &&
    { echo "ok   meanfield: nothing but the blocking directory in the HDF5 file's directory"; pass=$((pass+1)); } ||
    { echo "FAIL meanfield: HDF5 directory holds $(ls -A "$tmp/ao2h")"; fail=$((fail+1)); }
# Every output written, then a rename fails (--output names a directory): the CSV and the figure,
# already renamed, are removed again.
mkdir -p "$tmp/ao3/blocker.h5" && touch "$tmp/ao3/blocker.h5/x"
allornone "a rename fails after the others" "--output: cannot rename" "$tmp/ao3" blocker.h5 \
    --csv "$tmp/ao3/r.csv" --plot "$tmp/ao3/f.png" --output "$tmp/ao3/blocker.h5"
if "$cli" meanfield --t-end 20 --csv "$tmp/ao4.csv" --output "$tmp/ao4.h5" --plot "$tmp/ao4.png" \
    >/dev/null 2>"$tmp/err" && [ -s "$tmp/ao4.csv" ] && [ -s "$tmp/ao4.h5" ] && [ -s "$tmp/ao4.png" ] \
    && ! ls "$tmp"/ao4.*.tmp* >/dev/null 2>&1; then
    echo "ok   meanfield: every output renamed when all succeeded, no temporaries"; pass=$((pass+1))
else echo "FAIL meanfield: outputs $(ls "$tmp"/ao4.*) $(cat "$tmp/err")"; fail=$((fail+1)); fi
# --delay-law in the four analysis commands (docs/analysis.md, "Other delay laws").
ok_case() { # name condition-command...
    local name=$1; shift
    if "$@"; then echo "ok   $name"; pass=$((pass+1)); else echo "FAIL $name: $(head -c 300 "$tmp/err")"; fail=$((fail+1)); fi
}
json_num() { # key file: the first number after "key":
    grep -o "\"$1\":[-0-9.e+]*" "$2" | head -1 | cut -d: -f2
}
uni="uniform:lo=1.5,hi=2.5"
gam="gamma:shape=4,scale=0.25,shift=0.5"
law_stability() {
    "$cli" stability -a 2 --delay-law $uni --json --verify >"$tmp/out" 2>"$tmp/err" &&
        grep -q '"delay_law":"uniform:lo=1.5,hi=2.5"' "$tmp/out" && grep -q '"agrees":true' "$tmp/out" &&
        [ "$(json_num unstable_roots "$tmp/out")" = 2 ] && [ "$(json_num mu "$tmp/out")" = 2 ]
}
ok_case "stability --delay-law uniform: 2 unstable roots, the argument principle agrees, mu the mean" law_stability
bad "stability: a gamma law with shape -1" --delay-law stability --delay-law gamma:shape=-1
law_map() {
    "$cli" stability-map --delay-law $gam -a 0.3:3:4 --mu 1:3:3 --threads 1 --csv "$tmp/g1.csv" 2>"$tmp/err" &&
        "$cli" stability-map --delay-law $gam -a 0.3:3:4 --mu 1:3:3 --threads 2 --csv "$tmp/g2.csv" 2>>"$tmp/err" &&
        [ "$(wc -l <"$tmp/g1.csv")" -eq 13 ] && cmp -s "$tmp/g1.csv" "$tmp/g2.csv" &&
        [ "$(sed -n 2p "$tmp/g1.csv" | cut -d, -f1)" = 0.5 ]
}
ok_case "stability-map --delay-law gamma: same CSV with 1 and 2 threads, sigma the law's sd" law_map
bad "stability-map: the gamma law moved below its smallest mean" "negative delays" stability-map --delay-law $gam -a 1 --mu 0.9
bad "bifurcation: --sigma with a uniform law" --sigma bifurcation --delay-law $uni --sigma 0.2
law_bif() {
    "$cli" bifurcation --delay-law $uni --n-max 1 --csv "$tmp/bu.csv" --json >"$tmp/out" 2>"$tmp/err" &&
        grep -q ",hopf_exact,0," "$tmp/bu.csv" && grep -q ",hopf_exact,1," "$tmp/bu.csv" &&
        awk -F, 'NR > 1 && ($6 < 0.5 || $1 != 0.28867513459481287) { bad = 1 } END { exit bad }' "$tmp/bu.csv" &&
        grep -q '"exact":{"status":"ok","points":\[{"a":0.5108747069239' "$tmp/out"
}
ok_case "bifurcation --delay-law uniform: exact Hopf n = 0, 1, nothing below mean 0.5, the ZFH point" law_bif
law_mf() {
    "$cli" meanfield -a 2 --delay-law $uni --json >"$tmp/out" 2>"$tmp/err" && grep -q '"state":"rotating"' "$tmp/out" &&
        awk -v w="$(json_num frequency "$tmp/out")" 'BEGIN { d = w - 1.8572384; exit !(d < 1e-4 && d > -1e-4) }'
}
ok_case "meanfield --delay-law uniform: rotating at the closed-form W = 1.8572384" law_mf
printf '2.0\n1.5\n2.5\n1.8\n2.2\n' >"$tmp/delays.txt"
law_emp() {
    "$cli" stability -a 2 --delay-law "empirical:file=$tmp/delays.txt" --json >"$tmp/out" 2>"$tmp/err" &&
        grep -q '"unstable_roots"' "$tmp/out" && grep -q "5 delays" "$tmp/err" &&
        "$cli" meanfield -a 2 --t-end 20 --delay-law "empirical:file=$tmp/delays.txt" --json >"$tmp/out" 2>"$tmp/err" &&
        [ "$(json_num mean_delay "$tmp/out")" = 2 ]
}
ok_case "stability and meanfield with an empirical law: the file read, its statistics printed back" law_emp
# An empirical law of 10^6 samples (issue 30, item 10): once 2 minutes that ignored signals. A
# hard case (a = 10000: the largest discretisation) gets SIGTERM after 1 s and must be gone
# within 2 s: exit 1, "interrupted" on its last line, nothing on stdout.
awk 'BEGIN { for (k = 0; k < 1000000; k++) { u = (0.5 + k * 0.6180339887498949) % 1; printf "%.17g\n", 0.5 + u * u } }' >"$tmp/million.txt"
term_emp() {
    "$cli" stability -a 10000 --delay-law "empirical:file=$tmp/million.txt" --json >"$tmp/out" 2>"$tmp/err" &
    local pid=$! k=0; sleep 1; kill -TERM $pid 2>/dev/null
    while kill -0 $pid 2>/dev/null && [ $k -lt 20 ]; do sleep 0.1; k=$((k+1)); done
    if kill -0 $pid 2>/dev/null; then kill -KILL $pid; wait $pid; return 1; fi
    wait $pid; local rc=$?
    [ $rc -eq 1 ] && tail -n 1 "$tmp/err" | grep -q "stability: interrupted" && [ ! -s "$tmp/out" ]
}
ok_case "stability, 10^6 empirical samples: SIGTERM after 1 s, gone within 2 s, exit 1, nothing on stdout" term_emp
# --all-formats (stability-map, meanfield): the PNG of --plot and its SVG and PDF beside it, all
# of one size on paper (--size single: 1020 pixels at 300 dpi, 245 points); a sibling that exists
# is refused without --force, naming --all-formats, and takes the PNG this run drew with it.
png_w() { od -An -tu1 -j16 -N4 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4}'; }
all_formats() { # stem command args...
    local stem=$1; shift
    rm -f "$tmp/$stem".*
    "$cli" "$@" --size single --plot "$tmp/$stem.png" --all-formats >"$tmp/out" 2>"$tmp/err" || return 1
    [ "$(png_w "$tmp/$stem.png")" = 1020 ] && grep -q '<svg' "$tmp/$stem.svg" &&
        grep -aq 'MediaBox \[ 0 0 245 ' "$tmp/$stem.pdf" || return 1
    rm -f "$tmp/$stem.png"
    "$cli" "$@" --size single --plot "$tmp/$stem.png" --all-formats >"$tmp/out" 2>"$tmp/err"
    [ $? -eq 2 ] && grep -q -- "--all-formats" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        [ ! -e "$tmp/$stem.png" ] && [ -e "$tmp/$stem.svg" ] # all or none; the old siblings kept
}
ok_case "stability-map --all-formats: PNG, SVG, PDF at one size; an existing sibling refused" \
    all_formats map stability-map --sigma 0.2 -a 0.2:4:5 --mu 0.2:3:4 -q
ok_case "meanfield --all-formats: PNG, SVG, PDF at one size; an existing sibling refused" \
    all_formats mf meanfield -a 2 --sigma 0.2 --t-end 60
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
