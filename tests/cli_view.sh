#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_view.sh - `delayswarm view`: one self-contained page per call (one or two runs), its size
# for N = 150 and 3001 frames, thinning with --max-frames, refusals (one line naming the option
# or the file, exit 2), and in headless Chromium: the page loads without console errors, plays
# (frames advance) and seeks (the slider's middle shows the middle frame), screenshots at
# desktop and phone sizes that are not blank. Under the sanitizers, runs to t = 100 (sized).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
BUILD=${DS_BUILD_DIR:-build}

# Two runs of Fig. 1 (delay seeds 1: rotating, 3: ring), N = 150 to t = 300, a frame every 0.1
# (3001 frames); to t = 100 (1001 frames) under the sanitizers (sized, cli_lib.bash): the same
# pages, a third of the simulation.
t_end=$(sized 300 100)
nf=$((t_end * 10 + 1))
"$CLI" simulate -N 150 --sigma 0.15 --t-end "$t_end" --every 10 --output "$tmp/rot.h5" --quiet &&
  "$CLI" simulate -N 150 --sigma 0.15 --delay-seed 3 --t-end "$t_end" --every 10 --output "$tmp/ring.h5" --quiet ||
  bad "simulate" "the runs could not be made"
"$CLI" view "$tmp/rot.h5" --output "$tmp/one.html" 2>"$tmp/err"
rc=$?
size=$(stat -c %s "$tmp/one.html" 2>/dev/null || echo 0)
frames=$(grep -o '"frames":[0-9]*' "$tmp/one.html" | head -1 | cut -d: -f2)
[ $rc -eq 0 ] && [ "$size" -gt 100000 ] && [ "$size" -lt 3000000 ] && [ "${frames:-0}" -eq "$nf" ] &&
  ok "one run, N = 150 x $nf frames: a page of $size bytes" || bad "one run" "rc=$rc size $size frames $frames $(cat "$tmp/err")"
"$CLI" view "$tmp/rot.h5" "$tmp/ring.h5" --output "$tmp/two.html" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && [ "$(grep -o '"name":"[a-z]*.h5"' "$tmp/two.html" | tr '\n' ' ')" = '"name":"rot.h5" "name":"ring.h5" ' ] &&
  ! grep -q 'https\?://' "$tmp/two.html" && ok "two runs side by side, no network reference" ||
  bad "two runs" "rc=$rc $(cat "$tmp/err")"
"$CLI" view "$tmp/rot.h5" --max-frames 100 --output "$tmp/thin.html" 2>"$tmp/err"
frames=$(grep -o '"frames":[0-9]*' "$tmp/thin.html" | cut -d: -f2)
# every k-th frame, k = ceil(frames / 100): every 31st of 3001 frames, 97 kept (11th of 1001, 91)
k=$(((nf + 99) / 100))
[ "${frames:-0}" -eq $(((nf - 1) / k + 1)) ] && ok "--max-frames 100: every ${k}th of $nf frames, $frames kept" ||
  bad "thin" "frames $frames"

# Refusals: exit 2, one line naming what is wrong; no page left behind.
refuse() { # name, expected text, args...
  local name=$1 want=$2
  shift 2
  "$CLI" view "$@" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$want" "$tmp/err" && [ ! -e "$tmp/bad.html" ] &&
    ok "refused: $name" || bad "refusal $name" "rc=$rc $(cat "$tmp/err")"
}
printf 'not hdf5\n' >"$tmp/junk.h5"
refuse "no --output" "--output" "$tmp/rot.h5"
refuse "no input" "one or two" --output "$tmp/bad.html"
refuse "three inputs" "one or two" "$tmp/rot.h5" "$tmp/rot.h5" "$tmp/rot.h5" --output "$tmp/bad.html"
refuse "not HDF5" "junk.h5: cannot be opened as HDF5" "$tmp/junk.h5" --output "$tmp/bad.html"
refuse "missing file" "nonexistent.h5" "$tmp/nonexistent.h5" --output "$tmp/bad.html"
refuse "--max-frames 1" "--max-frames" "$tmp/rot.h5" --max-frames 1 --output "$tmp/bad.html"
refuse "output not .html" "--output" "$tmp/rot.h5" --output "$tmp/bad.png"
"$CLI" sweep --sigma 0 -R 1 -N 4 --t-end 1 --output "$tmp/sw.h5" --quiet
refuse "a sweep's results file" "not an H5MD trajectory" "$tmp/sw.h5" --output "$tmp/bad.html"

# Headless Chromium: ?test plays and seeks and writes VIEW-OK; screenshots.
CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROME" ]; then
  bad "chromium" "not installed (./setup.sh test installs Debian's chromium)"
else
  flags=(--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking
    --disable-component-update --disable-sync --user-data-dir="$tmp/profile" --enable-logging=stderr --v=0)
  timeout 120 "$CHROME" "${flags[@]}" --virtual-time-budget=8000 --dump-dom "file://$tmp/two.html?test" \
    >"$tmp/dom" 2>"$tmp/chrome.err"
  grep -q '<p id="check">VIEW-OK frames [0-9]*,[0-9]*</p>' "$tmp/dom" &&
    ok "Chromium: $(grep -o '<p id="check">VIEW-OK[^<]*' "$tmp/dom" | sed 's/.*>//'): the page plays and seeks" ||
    bad "chromium play" "$(grep -o '<p id="check">[^<]*' "$tmp/dom") $(tail -3 "$tmp/chrome.err")"
  if grep -i 'CONSOLE' "$tmp/chrome.err" | grep -qi 'error\|uncaught'; then
    bad "console" "$(grep -i CONSOLE "$tmp/chrome.err" | head -3)"
  else
    ok "Chromium: no console errors"
  fi
  for size in 1280,900 390,844; do
    shot="$BUILD/view_${size%,*}.png"
    timeout 120 "$CHROME" "${flags[@]}" --hide-scrollbars --window-size=$size --virtual-time-budget=3000 \
      --screenshot="$shot" "file://$tmp/two.html" >/dev/null 2>&1
    var=$(ffmpeg -v error -i "$shot" -f rawvideo -pix_fmt gray - 2>/dev/null |
      /usr/bin/python3 -c 'import sys, numpy; a = numpy.frombuffer(sys.stdin.buffer.read(), numpy.uint8); print(int(a.astype(float).var()) if a.size else 0)')
    # the two swarms' dots and the plots: a blank or unstyled page is nearly white
    [ "${var:-0}" -gt 200 ] && ok "screenshot ${size/,/x}: $shot, grey-level variance $var" ||
      bad "screenshot $size" "variance ${var:-none}"
  done
fi
finish
