#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# report_paper.sh - `delayswarm paper --quick` (its time printed, not asserted: a test has no timed
# assertion; the under-a-minute target is measured in docs/benchmarks.md), writes every
# figure (valid PNG/PDF of the stated size, not blank, each file through the library's layout
# checks), a movie, and an index.html whose table has
# every row filled, every table reflowing on a phone (cards, labelled cells); headless Chromium
# loads the page with every image and the video, no console errors, nothing wider than its box
# at 390 and 1280 px, and saves full-page screenshots (desktop and phone) next to the build;
# SIGTERM during the sweep
# (exit 1, one line, no index.html, the journal kept), the next paper resuming it with the same
# Fig. 2 numbers, an unresumable journal removed; bad usage.
set -u
CLI=${DS_CLI:-build/delayswarm}
BUILD=${DS_BUILD_DIR:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }
out="$tmp/out"

start=$(date +%s)
# Every figure file paper and its children write gets the library's layout checks (issue 27:
# DS_CHECK_LAYOUT, ds_figure_check_set), one line each in layout.txt.
DS_CHECK_LAYOUT="$tmp/layout.txt" "$CLI" paper --quick --out "$out" 2>"$tmp/err"
rc=$?
secs=$(($(date +%s) - start))
[ $rc -eq 0 ] && ok "paper --quick exits 0 ($secs s)" || bad "paper --quick" "rc=$rc $(tail -5 "$tmp/err")"
echo "# paper --quick took $secs s (a figure for docs/benchmarks.md, on a quiet machine)"

# The layout checks: every PNG, SVG and PDF under the output passed them (a figure unchecked or
# failed is named; tests/test_figures_layout.c shows each check failing on a broken figure).
find "$out" -name '*.png' -o -name '*.svg' -o -name '*.pdf' | sort >"$tmp/figs"
grep '^ok ' "$tmp/layout.txt" 2>/dev/null | cut -c4- | sort -u >"$tmp/passed"
nfig=$(wc -l <"$tmp/figs")
unchecked=$(comm -23 "$tmp/figs" "$tmp/passed")
[ "$nfig" -ge 60 ] && [ -z "$unchecked" ] && ! grep -q '^FAIL' "$tmp/layout.txt" &&
  ok "layout checks: all $nfig figure files passed" ||
  bad "layout checks" "$nfig files; $(grep '^FAIL' "$tmp/layout.txt" | head -3) not passed: $(echo "$unchecked" | head -3)"
# PNG: signature and IHDR size; not blank: grey-level variance through ffmpeg and numpy.
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }
check_png() {
  local f=$1 w=$2 h=$3
  [ -s "$f" ] || { bad "$(basename "$f")" "missing"; return; }
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { bad "$(basename "$f")" "not a PNG"; return; }
  local size var
  size=$(png_size "$f")
  var=$(ffmpeg -v error -i "$f" -f rawvideo -pix_fmt gray - 2>/dev/null |
    /usr/bin/python3 -c 'import sys, numpy; a = numpy.frombuffer(sys.stdin.buffer.read(), numpy.uint8); print(int(a.astype(float).var()))')
  # A white page has variance 0; one thin line across 800 px already gives ~80.
  if [ "$size" = "$w $h" ] && [ "${var:-0}" -gt 50 ]; then ok "$(basename "$f"): PNG ${w}x${h}, variance $var"; else
    bad "$(basename "$f")" "size $size (want $w $h), variance $var"; fi
}
# Every figure at a journal's column (issue 27): single 3.4 in (1020 px at 300 dpi, 245 pt),
# double 7 in (2100 px, 504 pt), each also as SVG and PDF of the same size on paper.
check_png "$out/fig1.png" 2100 1050
check_png "$out/fig2a.png" 1020 737
check_png "$out/fig2b.png" 1020 737
# Fig. 2c, the basins (issue 14): the figure, a sigma_1/2 per start read back, and the transition
# row's verdict about the starts
check_png "$out/basins/fig2c.png" 2100 910
[ "$(wc -l <"$out/basins_ics.csv")" -eq 11 ] && grep -q 'Over 10 starts (seeds 1 - 10) the crossing' "$out/index.html" &&
  grep '^<tr><td[^>]*>the transition over many starts' "$out/index.html" | grep -q 'over 10 starts.*finding: ' &&
  ok "basins: 10 starts, their spread on the page and as a finding in its own row" ||
  bad "basins" "$(grep '^<tr><td[^>]*>the transition over many starts' "$out/index.html" | head -c 400)"
# The transition row: seed 1's crossing with its bracket and the size of the difference; green
# only if the paper's 0.2 is within them (issue 27).
trow=$(grep '^<tr><td[^>]*>transition of Fig. 2b' "$out/index.html")
echo "$trow" | grep -q 'within \[[0-9.]*, [0-9.]*\]' && { echo "$trow" | grep -q 'class="bad">differs by [-+][0-9.]*' ||
  echo "$trow" | grep -q 'class="ok">agrees: [-+][0-9.]*'; } &&
  ok "transition row: bracket and size of the difference" || bad "transition row" "$(echo "$trow" | head -c 400)"
# Fig. 2d, Fig. 2e, Fig. 2 of the paper-like start, the conventions table (issue 14)
check_png "$out/plane/fig2d.png" 2100 910
check_png "$out/sizes/fig2e.png" 1020 737
check_png "$out/paperlike/fig2a.png" 1020 737
check_png "$out/paperlike/fig2b.png" 1020 737
sec() { sed -n "/<h2[^>]*>$1/,/<h2/p" "$out/index.html"; }
sec "Extension B" | grep -q 'a = 2: [0-9.]*;' && sec "Extension C" | grep -q 'N = 150: ' &&
  ok "Fig. 2d and 2e: their crossings per coupling and per N on the page" ||
  bad "fig2d/2e text" "$(sec "Extension B" | head -c 300)"
# the paper-like start is the one of basins_ics.csv closest to 0.2
like=$(/usr/bin/python3 -c '
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if math.isfinite(float(r["sigma_half"]))]
print(min(rows, key=lambda r: abs(float(r["sigma_half"]) - 0.2))["ic_seed"] if rows else 1)' "$out/basins_ics.csv")
sec "Fig. 2a\/2b for a paper-like" | grep -q "Seed $like, the start of extension A" &&
  grep -q -- "--seed $like --output" "$out/index.html" &&
  ok "paper-like start: seed $like, the closest to 0.2 of basins_ics.csv" ||
  bad "paper-like" "want seed $like: $(sec "Fig. 2a\/2b for a paper-like" | head -c 300)"
crows=$(sec "Conventions that move" | grep -c '^<tr><td[ >]')
[ "$crows" -eq 9 ] && sec "Conventions that move" | grep -- '--history zero' | grep -q '<b>moves</b>' &&
  [ "$(sec "Conventions that move" | grep -c 'in --full only')" -eq 2 ] &&
  [ "$(sec "Conventions that move" | grep -o 'delayswarm sweep' | wc -l)" -eq 7 ] &&
  ok "conventions: 9 rows, the zero history moves the transition, 7 commands (2 rows --full only)" ||
  bad "conventions" "rows $crows $(sec "Conventions that move" | grep -- '--history zero' | head -c 300)"
check_png "$out/bifurcation.png" "$(png_size "$out/bifurcation.png" | cut -d' ' -f1)" "$(png_size "$out/bifurcation.png" | cut -d' ' -f2)"
# "Beyond the paper": one figure per experiment, its section filled (no "Not run", a table row
# per swept value).
for e in laws graphs laws_sparse propulsion repulsion switching noise signal; do
  check_png "$out/beyond_$e.png" 1020 737
done
# The SVG and PDF beside each PNG shown, the PDF's MediaBox the PNG's inches in points.
for png in $(grep -o 'src="[^"]*\.png"' "$out/index.html" | sed 's/src="\(.*\)"/\1/'); do
  stem=${png%.png}
  read -r w h <<<"$(png_size "$out/$png")"
  pw=$(awk -v p="$w" 'BEGIN { printf "%d", p * 72 / 300 + 0.5 }')
  ph=$(awk -v p="$h" 'BEGIN { printf "%d", p * 72 / 300 + 0.5 }')
  grep -q '<svg' "$out/$stem.svg" 2>/dev/null && grep -aq "MediaBox \[ 0 0 $pw $ph \]" "$out/$stem.pdf" 2>/dev/null &&
    grep -q "href=\"$stem.pdf\"" "$out/index.html" || echo "$stem: svg/pdf of ${pw}x${ph} pt missing or not linked"
done >"$tmp/formats"
[ ! -s "$tmp/formats" ] && ok "every figure shown has its SVG and PDF at the PNG's size, linked" ||
  bad "formats" "$(head -5 "$tmp/formats")"
# Shown at their size on paper: a figure's CSS width is its PNG's width over 300 dpi.
grep -o '<img src="[^"]*" alt="[^"]*" style="width:[0-9.]*in">' "$out/index.html" |
  sed 's/<img src="\([^"]*\)".*width:\([0-9.]*\)in">/\1 \2/' | while read -r png win; do
  w=$(png_size "$out/$png" | cut -d' ' -f1)
  awk -v w="$w" -v i="$win" 'BEGIN { exit !(w / 300 - i < 0.01 && i - w / 300 < 0.01) }' || echo "$png $win in, $w px"
done >"$tmp/widths"
nimg=$(grep -c '<img ' "$out/index.html")
nsized=$(grep -c '<img [^>]*style="width:[0-9.]*in"' "$out/index.html")
[ ! -s "$tmp/widths" ] && [ "$nimg" -eq "$nsized" ] && ok "every figure ($nimg) shown at its size on paper" ||
  bad "figure widths" "$nsized of $nimg sized; $(head -3 "$tmp/widths")"
# The page's HTML is valid (tests/html_check.py; its self-test catches a broken page of each kind).
/usr/bin/python3 "$(dirname "$0")/html_check.py" --self-test >"$tmp/hself" 2>&1 &&
  /usr/bin/python3 "$(dirname "$0")/html_check.py" "$out/index.html" >"$tmp/html" 2>&1 &&
  ok "index.html: valid (html_check.py, and its broken pages caught)" ||
  bad "html" "$(cat "$tmp/hself" "$tmp/html" | head -5)"
# The ring radius's verdict gives its uncertainty: the batch-means standard error of Fig. 1b's
# ring run over its window (the last fifth), recomputed here from fig1_ring.h5 with h5py and
# numpy (10 batches of consecutive frames, the first n mod 10 frames dropped), relative to
# 1/sqrt(2) (a = 2), as the page prints it (two decimals of a percent).
want_se=$(/usr/bin/python3 -c '
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
t = f["particles/swarm/position/time"][:]
x = f["observables/mean_distance/value"][:]
w = x[t >= 0.8 * t[-1]]
b = len(w) // 10
m = w[len(w) - 10 * b:].reshape(10, b).mean(axis=1)
print("%.2f" % (100 * np.sqrt(2) * m.std(ddof=1) / np.sqrt(10)))' "$out/fig1_ring.h5" 2>&1)
grep '>ring radius</td>' "$out/index.html" | grep -q -- "&plusmn; $want_se% (the standard error" &&
  ok "ring radius: its uncertainty, $want_se%, the window's batch means (h5py)" ||
  bad "ring radius uncertainty" "want $want_se: $(grep '>ring radius</td>' "$out/index.html" | head -c 400)"
# On a phone every table reflows as cards (issue 27): each <table> of class "cards", each cell
# of one column named by its column (data-label, from report_html_reflow), no style that breaks
# a word anywhere (the commands' "word-break:break-all" broke "0:0.5:21" as "0:0.\n5:21"), and no
# inline code left to break at a hyphen ("--\nics").
ntab=$(grep -o '<table[^>]*>' "$out/index.html" | wc -l)
ncards=$(grep -o '<table class="\([a-z]* \)*cards">' "$out/index.html" | wc -l)
nunlabelled=$(grep -o '<td[^>]*>' "$out/index.html" | grep -v 'colspan=' | grep -vc ' data-label="[^"]')
ncode=$(grep -o '<code>[^<]*-[^<]*</code>' "$out/index.html" | wc -l)
[ "$ntab" -ge 12 ] && [ "$ntab" -eq "$ncards" ] && [ "$nunlabelled" -eq 0 ] && [ "$ncode" -eq 0 ] &&
  ! grep -q 'break-all' "$out/index.html" &&
  ok "phone: all $ntab tables reflow as cards, every cell labelled, no word broken anywhere" ||
  bad "phone layout" "$ncards of $ntab tables cards, $nunlabelled cells unlabelled, $ncode code to break, $(grep -o 'word-break:break-all' "$out/index.html" | head -1)"
# A table of contents with a link to every section; no doubled slash in the commands.
nh2=$(grep -c '<h2 id="s[0-9]*">' "$out/index.html")
ntoc=$(sed -n '/<nav class="toc">/,/<\/nav>/p' "$out/index.html" | grep -c '<li><a href="#s[0-9]*">')
[ "$nh2" -ge 10 ] && [ "$nh2" -eq "$ntoc" ] && ! grep -q '[^:]//' "$out/index.html" &&
  ok "contents: $ntoc sections linked; no // in paths" || bad "contents" "h2 $nh2 toc $ntoc $(grep -o '[^ ]*//[^ ]*' "$out/index.html" | head -3)"
# The extensions are named as ours, not as figures of the paper.
! grep -q '<h2[^>]*>Fig\. 2[cde]' "$out/index.html" && grep -q '<h2[^>]*>Extension A (ours' "$out/index.html" &&
  ok "extensions named as ours" || bad "extensions" "$(grep -o '<h2[^>]*>Fig. 2[cde][^<]*' "$out/index.html")"
nbeyond=$(sed -n '/<h2[^>]*>Beyond the paper<\/h2>/,/<h2[^>]*>Parameters/p' "$out/index.html" | grep -c '^<h3>')
notrun=$(sed -n '/<h2[^>]*>Beyond the paper<\/h2>/,/<h2[^>]*>Parameters/p' "$out/index.html" | grep -c 'Not run\|not run')
brows=$(sed -n '/<h2[^>]*>Beyond the paper<\/h2>/,/<h2[^>]*>Parameters/p' "$out/index.html" | grep -c '^<tr><td[ >]')
# 63 rows of issue 11's six sections (repulsion from C_r = 0), 7 noise strengths, 3 sigmas of
# the signal speed (--quick)
[ "$nbeyond" -eq 8 ] && [ "$notrun" -eq 0 ] && [ "$brows" -eq 73 ] &&
  ok "Beyond the paper: 8 experiments, $brows table rows, all run" ||
  bad "beyond" "sections $nbeyond, not run $notrun, rows $brows"
# the noise section's table gives the residence times (a number or infinity in every cell)
nres=$(sed -n '/<h3>Noise: P(ring)/,/<h3>A finite signal speed/p' "$out/index.html" |
  grep '^<tr><td[ >]' | grep -c '; [0-9.e+-]*\(&infin;\)\{0,1\} / ')
[ "$nres" -eq 7 ] && ok "noise: 7 rows with the mean residence times" || bad "residence" "$nres rows"
# Each experiment states its power, and in --quick which conclusions need --full; the repulsion
# starts from the rotating state (sigma = 0, 0.02) with a C_r = 0 row.
npow=$(grep -c '<p><b>Power:</b> 4 realisations per point.*needs <code[^>]*>--full</code>' "$out/index.html")
sed -n '/<h3>Short-range repulsion/,/<h3>Delays that switch/p' "$out/index.html" >"$tmp/rep"
# The repulsion's conclusion (issue 27; an independent sweep finds the rotating state in every
# run at C_r <= 0.003 and the ring in every run from 0.03 on): the rotating state does not persist.
[ "$npow" -eq 7 ] && grep -q '<tr><td[^>]*>0</td>' "$tmp/rep" && grep -q 'delay sd 0: P(ring)' "$tmp/rep" &&
  grep -q 'So the rotating state does not persist under repulsion: .* C<sub>r</sub> &asymp; 0\.\(00[3-9]\|0[12]\|03\)[0-9]* on they end in the ring' "$tmp/rep" &&
  ok "Beyond the paper: power stated in 7 sections; repulsion from C_r = 0 at the rotating sigmas, its conclusion" ||
  bad "power/repulsion" "power $npow; $(grep -c '<tr><td[^>]*>0</td>' "$tmp/rep") C_r = 0 rows"
for f in fig2a.pdf fig2b.pdf; do
  [ "$(head -c 4 "$out/$f")" = "%PDF" ] && ok "$f is a PDF" || bad "$f" "not a PDF"
done
dur=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$out/movie.mp4" 2>/dev/null)
awk -v d="${dur:-0}" 'BEGIN { exit !(d > 14 && d < 16) }' && ok "movie.mp4: $dur s" || bad "movie" "duration '$dur'"

# The table: one row per stated result, every cell filled.
rows=$(grep -c '^<tr><td[ >]' "$out/index.html")
empty=$(grep '^<tr><td[ >]' "$out/index.html" | grep -c '<td[^>]*></td>')
unmeasured=$(grep '^<tr><td[ >]' "$out/index.html" | grep -c 'not measured\|not run')
[ "$rows" -ge 11 ] && [ "$empty" -eq 0 ] && [ "$unmeasured" -eq 0 ] &&
  ok "table: $rows rows, all filled" || bad "table" "rows $rows empty $empty unmeasured $unmeasured"
grep -o 'src="[^"]*"\|href="[^"]*"' "$out/index.html" | sed 's/.*="\(.*\)"/\1/' | while read -r link; do
  case "$link" in \#*) grep -q "id=\"${link#\#}\"" "$out/index.html" || echo "no anchor $link" ;;
  http*|/*) echo "absolute $link" ;; *) [ -e "$out/$link" ] || echo "missing $link" ;; esac
done >"$tmp/links"
[ ! -s "$tmp/links" ] && ok "every link is relative and exists" || bad "links" "$(cat "$tmp/links")"

# Headless Chromium: every image and the video load, no console errors, the layout at 390 and
# 1280 px, full-page screenshots.
CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROME" ]; then
  bad "chromium" "not installed (./setup.sh test installs Debian's chromium)"
else
  flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
    --disable-background-networking --disable-component-update --disable-sync
    --user-data-dir="$tmp/profile" --enable-logging=stderr --v=0)
  timeout 120 "$CHROME" "${flags[@]}" --window-size=1280,900 --virtual-time-budget=10000 --dump-dom \
    "file://$out/index.html?check" >"$tmp/dom" 2>"$tmp/chrome.err"
  grep -q '<p id="check">REPORT-OK</p>' "$tmp/dom" && ok "Chromium: every image and the video load" ||
    bad "chromium load" "$(grep -o 'REPORT-[^<]*' "$tmp/dom" | head -3) $(tail -3 "$tmp/chrome.err")"
  if grep -i 'CONSOLE' "$tmp/chrome.err" | grep -qi 'error\|uncaught'; then
    bad "console" "$(grep -i CONSOLE "$tmp/chrome.err" | head -3)"
  else
    ok "Chromium: no console errors"
  fi
  # The layout at a phone's 390 CSS pixels (a frame that wide: headless Chromium's window is
  # at least 500) and at 1280 (the page's own ?check, report_html.c): the page no wider than the
  # window (it would scroll sideways), no table or command wider than its box, the movie within
  # the screen and at most its 7 in (672 CSS pixels and the border) on a desktop.
  printf '%s\n' '<!DOCTYPE html><html><body style="margin:0"><iframe src="index.html?check"' \
    'width="390" height="900" style="border:0"></iframe><p id="framed">none</p><script>' \
    "window.addEventListener('message', function (e) {" \
    "document.getElementById('framed').textContent = e.data; });</script></body></html>" >"$out/frame390.html"
  timeout 120 "$CHROME" "${flags[@]}" --window-size=800,900 --virtual-time-budget=15000 --dump-dom \
    "file://$out/frame390.html" 2>/dev/null | grep -o '<p id="framed">[^<]*' | sed 's/.*LAYOUT //' >"$tmp/l390"
  sed -n 's/.*<p id="layout">LAYOUT \([^<]*\)<.*/\1/p' "$tmp/dom" >"$tmp/l1280"
  rm -f "$out/frame390.html"
  layout_ok() { # "page W window V tables-wider T pre-wider P video X height H" and the video's limit
    awk -v lim="$2" '{ exit !($2 <= $4 && $6 == 0 && $8 == 0 && $10 > 0 && $10 <= $4 && $10 <= lim && $12 > 1000) }' "$1"
  }
  layout_ok "$tmp/l390" 390 && layout_ok "$tmp/l1280" 674 &&
    ok "layout at 390 px ($(cat "$tmp/l390")) and 1280 px ($(cat "$tmp/l1280")): nothing wider than its box" ||
    bad "layout" "390: '$(cat "$tmp/l390")'; 1280: '$(cat "$tmp/l1280")'"
  # Full-page screenshots, the height from the layout (to be looked at: docs/testing.md).
  h390=$(awk '{ print $12 + 20 }' "$tmp/l390")
  h1280=$(awk '{ print $12 + 20 }' "$tmp/l1280")
  timeout 120 "$CHROME" "${flags[@]}" --hide-scrollbars --window-size="1280,${h1280:-2400}" \
    --screenshot="$BUILD/report_desktop.png" "file://$out/index.html" >/dev/null 2>&1
  timeout 120 "$CHROME" "${flags[@]}" --hide-scrollbars --window-size="390,${h390:-1600}" \
    --screenshot="$BUILD/report_phone.png" "file://$out/index.html" >/dev/null 2>&1
  [ -s "$BUILD/report_desktop.png" ] && [ -s "$BUILD/report_phone.png" ] &&
    ok "full-page screenshots saved: $BUILD/report_desktop.png (1280 x $h1280), report_phone.png (390 x $h390)" ||
    bad "screenshots" "missing"
fi

# Interrupted during the sweep (the fixed point: the sweep's journal exists, so its set-up is
# done): SIGTERM reaches the child, paper exits 1 with one line, no index.html, the journal stays.
out2="$tmp/out2"
"$CLI" paper --quick --out "$out2" --quiet 2>"$tmp/err2" &
pid=$!
for _ in $(seq 1 1200); do [ -e "$out2/fig2.h5.journal" ] && break; sleep 0.05; done
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err2")" -eq 1 ] &&
  grep -q "paper: interrupted during 'sweep'; no index.html was written" "$tmp/err2" &&
  [ ! -e "$out2/index.html" ] && [ ! -e "$out2/index.html.tmp" ] && [ -e "$out2/fig2.h5.journal" ] &&
  ! pgrep -f "sweep --sigma 0:0.5:21 -R 10 --output $out2/fig2.h5" >/dev/null &&
  ok "paper: SIGTERM during the sweep -> exit 1, one line, no index.html, journal kept, no child left" ||
  bad "paper: interrupted" "rc=$rc $(cat "$tmp/err2") $(ls "$out2")"
# The next paper resumes that sweep: the same Fig. 2 numbers as the uninterrupted run.
"$CLI" paper --quick --out "$out2" 2>"$tmp/err3"
rc=$?
[ $rc -eq 0 ] && grep -q "resuming the interrupted sweep" "$tmp/err3" && [ -s "$out2/index.html" ] &&
  grep -q -- "--resume --quiet" "$out2/index.html" && [ ! -e "$out2/fig2.h5.journal" ] &&
  cmp -s "$out/fig2_points.csv" "$out2/fig2_points.csv" &&
  ok "paper: the next paper resumes the sweep, same fig2_points.csv" ||
  bad "paper: resume" "rc=$rc $(tail -3 "$tmp/err3")"
# A journal that cannot be resumed (not a journal at all) is removed and the sweep restarts.
printf 'garbage\n' >"$out2/fig2.h5.journal"
"$CLI" paper --quick --out "$out2" 2>"$tmp/err4"
rc=$?
[ $rc -eq 0 ] && grep -q "cannot be resumed; removed" "$tmp/err4" &&
  grep -q -- "--force --quiet" "$out2/index.html" && cmp -s "$out/fig2_points.csv" "$out2/fig2_points.csv" &&
  ok "paper: an unresumable journal is removed and the sweep restarts" ||
  bad "paper: bad journal" "rc=$rc $(tail -3 "$tmp/err4")"
# Bad usage: one line naming the option.
"$CLI" paper --quick --full --out "$tmp/o3" 2>"$tmp/err5"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err5")" -eq 1 ] && grep -q -- "--full" "$tmp/err5" &&
  ok "paper: --quick with --full -> exit 2, one line" || bad "paper: --quick --full" "rc=$rc $(cat "$tmp/err5")"
"$CLI" paper --out /nonexistent/dir/x 2>"$tmp/err5"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err5")" -eq 1 ] && grep -q -- "--out" "$tmp/err5" &&
  ok "paper: --out that cannot be created -> exit 2, one line" || bad "paper: --out" "rc=$rc $(cat "$tmp/err5")"
"$CLI" paper --help | grep -q -- "--full" && ok "paper: --help from the option table" || bad "paper help" ""
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
