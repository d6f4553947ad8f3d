#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# cli_movie.sh - `delayswarm movie` and `delayswarm attractors`: bad options exit 2 with one line
# naming the option; a missing ffmpeg exits 1 with one clear line; the MP4 has the stated frame
# count, duration, frame rate and size (ffprobe) and its first and last frames differ; the GIF is
# valid; a movie from H5MD files works; attractors finds both states with the default budget,
# reports them in JSON and draws a non-blank PNG of the stated size; the budget message; results
# independent of the thread count; the error paths: --from repeated, as arguments and with commas,
# diverged runs and files, a 3000-character hostile output name, an ffmpeg that dies or exits 0
# after a truncated write (fakes on PATH), a full disk (1 MB tmpfs, root only).
# shellcheck source=SCRIPTDIR/cli_lib.bash
. "$(dirname "$0")/cli_lib.bash" || exit 1
CLI=$(cd "$(dirname "$CLI")" && pwd)/$(basename "$CLI")

# expect_usage NAME OPTION-NAMED COMMAND ARGS...: exit 2, exactly one stderr line, naming OPTION.
expect_usage() {
  check_usage "$1" "$2" "$CLI" "${@:3}" --quiet
}

have_ffmpeg=1
command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || have_ffmpeg=0

expect_usage "movie: fps 0" --fps movie --fps 0 --output "$tmp/x.mp4"
expect_usage "movie: size not WxH" --size movie --size 100 --output "$tmp/x.mp4"
expect_usage "movie: odd size for MP4" --size movie --size 321x160 --output "$tmp/x.mp4"
expect_usage "movie: unknown format" --output movie --output "$tmp/x.avi"
expect_usage "movie: negative sigma" --sigma movie --sigma 0.1,-1 --output "$tmp/x.mp4"
expect_usage "movie: too many panels" --sigma movie --sigma 0,1,2,3,4,5,6,7,8 --output "$tmp/x.mp4"
expect_usage "movie: frame-every not a whole number of steps" --frame-every movie \
  --frame-every 0.015 --output "$tmp/x.mp4"
expect_usage "movie: N < 2" --agents movie -N 1 --output "$tmp/x.mp4"
expect_usage "movie: dt 0" --dt movie --dt 0 --output "$tmp/x.mp4"
expect_usage "movie: t-end 0" --t-end movie --t-end 0 --output "$tmp/x.mp4"
expect_usage "movie: --from with a model option" --sigma movie --from "$tmp/a.h5" --sigma 0.2 \
  --output "$tmp/x.mp4"
expect_usage "movie: --from a missing file" --from movie --from "$tmp/none.h5" --output "$tmp/x.mp4"
expect_usage "movie: --from with --dt" "--dt: cannot be combined with --from" movie --dt 0.02 \
  --from "$tmp/a.h5" --output "$tmp/x.mp4"
expect_usage "movie: the first model option given is named" "--agents: cannot be combined" movie \
  -N 5 --sigma 0.2 "$tmp/a.h5" --output "$tmp/x.mp4"
expect_usage "movie: negative coupling (simulate's rule)" --coupling movie -a -1 --output "$tmp/x.mp4"
expect_usage "movie: --csv named like the output's temporary" "--csv: .*--output's temporary" movie \
  --output "$tmp/x.gif" --csv "$tmp/x.gif.tmp"
"$CLI" movie --help >"$tmp/help" 2>&1
for o in sigma mu coupling agents seed delay-seed dt t-end from frame-every fps size output csv quiet; do
  grep -q -- "--$o " "$tmp/help" || echo "--$o" >>"$tmp/missing"
done
[ ! -e "$tmp/missing" ] && grep -q -- "--from FILE .*" "$tmp/help" && grep -q "(repeatable)" "$tmp/help" &&
  grep -q "never split" "$tmp/help" && ok "movie --help: generated, every option, --from repeatable" ||
  bad "movie --help" "missing $(cat "$tmp/missing" 2>/dev/null)"
expect_usage "movie: unwritable output" --output movie --output /nonexistent/dir/x.mp4
expect_usage "movie: unknown option" --bogus movie --bogus
expect_usage "movie: option without value" --fps movie --fps
expect_usage "attractors: max-seeds 0" --max-seeds attractors --max-seeds 0
expect_usage "attractors: plot format" --plot attractors --plot "$tmp/x.gif"
expect_usage "attractors: N < 2" --agents attractors -N 1
expect_usage "attractors: negative sigma" --sigma attractors --sigma -0.1
expect_usage "attractors: threads 0" --threads attractors --threads 0
expect_usage "attractors: unknown option" --bogus attractors --bogus

# ffmpeg missing: PATH holds only an empty directory.
mkdir -p "$tmp/empty"
PATH="$tmp/empty" "$CLI" movie -N 5 --t-end 1 --output "$tmp/nf.mp4" >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "ffmpeg not found" "$tmp/err" &&
  [ ! -e "$tmp/nf.mp4" ]; then
  ok "movie: ffmpeg missing -> exit 1, one clear line, no file"
else
  bad "movie: ffmpeg missing" "rc=$rc $(cat "$tmp/err")"
fi

probe() { ffprobe -v error -select_streams v:0 -show_entries "$2" -of default=nw=1:nk=1 "$1"; }

if [ $have_ffmpeg -eq 0 ]; then
  bad "movie: ffmpeg and ffprobe" "not installed; the encoding cases cannot run"
else
  # MP4: 2 panels, t = 0..3 every 0.1 -> 31 frames at 10 fps = 3.1 s, 320x160.
  "$CLI" movie -N 10 --sigma 0.1,0.3 --t-end 3 --frame-every 0.1 --fps 10 --size 320x160 \
    --output "$tmp/m.mp4" 2>"$tmp/err"
  rc=$?
  [ $rc -eq 0 ] && [ -s "$tmp/m.mp4" ] && ! ls "$tmp"/m.mp4.* >/dev/null 2>&1 &&
    ok "movie: MP4 written, no temporaries left" || bad "movie: MP4" "rc=$rc $(cat "$tmp/err")"
  grep -q "wrote .*31 frames at 10 fps (3.10 s), 320x160" "$tmp/err" &&
    ok "movie: summary line states frames, fps, duration, size" || bad "movie: summary" "$(cat "$tmp/err")"
  codec=$(probe "$tmp/m.mp4" stream=codec_name)
  pix=$(probe "$tmp/m.mp4" stream=pix_fmt)
  [ "$codec" = h264 ] && [ "$pix" = yuv420p ] && ok "movie: H.264 yuv420p" ||
    bad "movie: codec" "$codec $pix"
  w=$(probe "$tmp/m.mp4" stream=width)
  h=$(probe "$tmp/m.mp4" stream=height)
  [ "$w" = 320 ] && [ "$h" = 160 ] && ok "movie: stated size" || bad "movie: size" "${w}x$h"
  fr=$(probe "$tmp/m.mp4" stream=r_frame_rate)
  [ "$fr" = 10/1 ] && ok "movie: stated frame rate" || bad "movie: frame rate" "$fr"
  nf=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of default=nw=1:nk=1 "$tmp/m.mp4")
  [ "$nf" = 31 ] && ok "movie: 31 frames" || bad "movie: frames" "$nf"
  dur=$(ffprobe -v error -show_entries format=duration -of default=nw=1:nk=1 "$tmp/m.mp4")
  awk -v d="$dur" 'BEGIN { exit !(d > 3.05 && d < 3.15) }' && ok "movie: stated duration 3.1 s" ||
    bad "movie: duration" "$dur"
  ffmpeg -v error -i "$tmp/m.mp4" -vf 'select=eq(n\,0)' -frames:v 1 -f rawvideo -pix_fmt rgb24 \
    "$tmp/first.raw" && ffmpeg -v error -i "$tmp/m.mp4" -vf 'select=eq(n\,30)' -frames:v 1 \
    -f rawvideo -pix_fmt rgb24 "$tmp/last.raw"
  [ "$(stat -c %s "$tmp/first.raw" 2>/dev/null)" = 153600 ] &&
    [ "$(stat -c %s "$tmp/last.raw" 2>/dev/null)" = 153600 ] &&
    ! cmp -s "$tmp/first.raw" "$tmp/last.raw" && ok "movie: first and last frames differ" ||
    bad "movie: first/last frame" "$(ls -la "$tmp"/*.raw 2>&1)"

  # GIF.
  "$CLI" movie -N 8 --sigma 0.2 --t-end 1 --frame-every 0.1 --fps 10 --size 200x150 \
    --output "$tmp/m.gif" --quiet 2>"$tmp/err"
  rc=$?
  [ $rc -eq 0 ] && [ "$(head -c 6 "$tmp/m.gif")" = GIF89a ] &&
    [ "$(probe "$tmp/m.gif" stream=codec_name)" = gif ] &&
    [ "$(probe "$tmp/m.gif" stream=width),$(probe "$tmp/m.gif" stream=height)" = 200,150 ] &&
    ok "movie: GIF valid, stated size (odd sizes allowed)" || bad "movie: GIF" "rc=$rc $(cat "$tmp/err")"

  # From H5MD files: frames every stored frame (every 10 steps of 0.01 -> 0.1), 0..2 -> 21.
  "$CLI" simulate -N 8 --sigma 0.2 --t-end 2 --output "$tmp/a.h5" --quiet &&
    "$CLI" simulate -N 12 --sigma 0.4 --t-end 3 --output "$tmp/b.h5" --quiet
  "$CLI" movie --from "$tmp/a.h5,$tmp/b.h5" --size 320x160 --output "$tmp/f.mp4" 2>"$tmp/err"
  rc=$?
  nf=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of default=nw=1:nk=1 "$tmp/f.mp4" 2>/dev/null)
  [ $rc -eq 0 ] && [ "$nf" = 21 ] && grep -q "t = 0 to 2" "$tmp/err" &&
    ok "movie: from two H5MD files, their common span" || bad "movie: --from" "rc=$rc nf=$nf $(cat "$tmp/err")"
  "$CLI" movie --from "$tmp/a.h5" --frame-every 0.5 --size 320x160 --output "$tmp/g.mp4" \
    --quiet 2>"$tmp/err"
  nf=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of default=nw=1:nk=1 "$tmp/g.mp4" 2>/dev/null)
  [ "$nf" = 5 ] && ok "movie: from H5MD with --frame-every" || bad "movie: --from --frame-every" "nf=$nf"
  printf 'not hdf5\n' >"$tmp/junk.h5"
  expect_usage "movie: --from a file that is not HDF5" --from movie --from "$tmp/junk.h5" \
    --output "$tmp/x.mp4"

  # --from given several times, files as arguments, a comma in a file name, the comma form.
  nframes() { ffprobe -v error -count_packets -select_streams v:0 -show_entries \
    stream=nb_read_packets -of default=nw=1:nk=1 "$1" 2>/dev/null; }
  "$CLI" movie --from "$tmp/a.h5" --from "$tmp/b.h5" --size 320x160 --output "$tmp/r.gif" \
    --quiet 2>"$tmp/err" && [ "$(nframes "$tmp/r.gif")" = 21 ] &&
    ok "movie: --from twice, two panels" || bad "movie: --from twice" "$(cat "$tmp/err")"
  "$CLI" movie --size 320x160 --output "$tmp/p.gif" --quiet "$tmp/a.h5" "$tmp/b.h5" 2>"$tmp/err" &&
    [ "$(nframes "$tmp/p.gif")" = 21 ] && ok "movie: trajectory files as arguments" ||
    bad "movie: positional files" "$(cat "$tmp/err")"
  cp "$tmp/a.h5" "$tmp/c,d.h5"
  "$CLI" movie --from "$tmp/c,d.h5" --size 200x100 --output "$tmp/c.gif" --quiet 2>"$tmp/err" &&
    [ "$(nframes "$tmp/c.gif")" = 21 ] && ok "movie: a file name with a comma is not split" ||
    bad "movie: comma in a name" "$(cat "$tmp/err")"
  "$CLI" movie --size 200x100 --output "$tmp/c2.gif" --quiet "$tmp/c,d.h5" 2>"$tmp/err" &&
    ok "movie: a file argument with a comma" || bad "movie: comma argument" "$(cat "$tmp/err")"
  expect_usage "movie: --from A,B with B missing names B" "none.h5' exists" movie \
    --from "$tmp/a.h5,$tmp/none.h5" --output "$tmp/x.mp4"
  expect_usage "movie: --from with an empty part" --from movie --from "$tmp/a.h5,," --output "$tmp/x.mp4"
  expect_usage "movie: more than 8 files" --from movie --from "$tmp/a.h5" "$tmp/a.h5" "$tmp/a.h5" \
    "$tmp/a.h5" "$tmp/a.h5" "$tmp/a.h5" "$tmp/a.h5" "$tmp/a.h5" "$tmp/a.h5" --output "$tmp/x.mp4"
  expect_usage "movie: a model option with file arguments" --agents movie -N 5 "$tmp/a.h5" \
    --output "$tmp/x.mp4"
  expect_usage "movie: --csv with --from" --csv movie --from "$tmp/a.h5" --csv "$tmp/x.csv" \
    --output "$tmp/x.mp4"
  # Extreme coordinates (issue 30): +-1e308 overflow the drawing's span: exit 2 naming --from,
  # nothing written (before: exit 1, "cannot render frame 0"); 1e300 and -1e300 still draw.
  for far in "1e308 -1e308" "1e300 -1e300"; do
    cp "$tmp/a.h5" "$tmp/far.h5"
    /usr/bin/python3 -c 'import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:
    d = f["/particles/swarm/position/value"]
    a = d[()]
    a[0, 0, 0], a[0, 1, 1] = float(sys.argv[2]), float(sys.argv[3])
    d[...] = a' "$tmp/far.h5" $far
    if [ "$far" = "1e308 -1e308" ]; then
      expect_usage "movie: --from with a coordinate of 1e308" "--from: .*too far out to draw" movie \
        --from "$tmp/far.h5" --size 200x100 --output "$tmp/far.gif"
      [ ! -e "$tmp/far.gif" ] || bad "movie: 1e308 left a file" "$tmp/far.gif"
    else
      "$CLI" movie --from "$tmp/far.h5" --size 200x100 --output "$tmp/far.gif" --quiet 2>"$tmp/err" &&
        [ -s "$tmp/far.gif" ] && ok "movie: --from with coordinates of +-1e300 drawn" ||
        bad "movie: 1e300" "$(cat "$tmp/err")"
    fi
  done

  # Diverged trajectories. dt = 0.4 and a = 10 diverge at t = 14.4; the divergence frame may or
  # may not be stored (with --every 1 it is not: only the summary knows, see docs/paper.md), so
  # the file with a = 1e6 (diverges at t = 0.03, its frame 1 holds inf) is the case checked.
  "$CLI" simulate -N 10 -a 1e6 --t-end 5 --output "$tmp/div.h5" --quiet 2>/dev/null
  "$CLI" movie --from "$tmp/div.h5" --from "$tmp/a.h5" --size 320x160 --output "$tmp/div.gif" \
    --quiet 2>"$tmp/err"
  rc=$?
  [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
    grep -q "div.h5' diverged at t = 0.03; the movie stops at t = 0," "$tmp/err" &&
    [ "$(nframes "$tmp/div.gif")" = 1 ] &&
    ok "movie: --from a diverged file draws the frames before it, exit 1, one line" ||
    bad "movie: --from diverged" "rc=$rc $(cat "$tmp/err") frames $(nframes "$tmp/div.gif")"
  # A run that diverges: dt 0.4, a = 10 diverges at t = 19.6; frames every 0.4 up to 19.2 = 49.
  "$CLI" movie -N 10 -a 10 --dt 0.4 --frame-every 0.4 --t-end 40 --sigma 0.1,0.2 --size 240x120 \
    --output "$tmp/rd.gif" --csv "$tmp/rd.csv" --quiet 2>"$tmp/err"
  rc=$?
  [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
    grep -q "the run with sigma = 0.1 diverged at t = 19.6; the movie stops at t = 19.2" "$tmp/err" &&
    [ "$(nframes "$tmp/rd.gif")" = 49 ] && grep -q '^1,0.1.*,diverged,' "$tmp/rd.csv" &&
    ok "movie: a run that diverges: the frames before it, exit 1, one line" ||
    bad "movie: run diverges" "rc=$rc $(cat "$tmp/err") frames $(nframes "$tmp/rd.gif")"

  # --csv: one row per panel, the state over the last 20%.
  "$CLI" movie -N 10 --sigma 0.1,0.3 --t-end 3 --frame-every 0.1 --size 240x120 \
    --output "$tmp/s.gif" --csv "$tmp/s.csv" --quiet 2>"$tmp/err"
  [ "$(head -1 "$tmp/s.csv")" = "panel,sigma,mu,a,n,state,mean_distance,com_speed" ] &&
    [ "$(wc -l <"$tmp/s.csv")" -eq 3 ] && grep -q '^2,0.29999999999999999,2,2,10,' "$tmp/s.csv" &&
    ok "movie: --csv, one row per panel" || bad "movie: --csv" "$(cat "$tmp/s.csv" "$tmp/err")"

  # An output name of 3000 characters full of ' " $ ; in a deep directory: no shell, no buffer.
  deep="$tmp"
  part=$(printf "q'\"\$;%.0s" $(seq 1 38))
  while [ ${#deep} -lt 2960 ]; do deep="$deep/$part"; done
  mkdir -p "$deep"
  long="$deep/m'\"\$;x;\$(touch pwned)\`touch pwned\`.gif"
  (cd "$tmp" && "$CLI" movie -N 5 --sigma 0.1 --t-end 0.5 --frame-every 0.1 --size 120x80 --output "$long" \
    --quiet 2>"$tmp/err")
  rc=$?
  [ $rc -eq 0 ] && [ ${#long} -ge 3000 ] && [ "$(nframes "file:$long")" = 6 ] &&
    [ ! -e "$tmp/pwned" ] && ! ls "$deep" | grep -q 'tmp$\|log$' &&
    ok "movie: a ${#long}-character output name full of quotes and \$;" ||
    bad "movie: hostile name" "rc=$rc len ${#long} $(head -c 300 "$tmp/err")"
  # A last component too long for the temporary name: refused up front, one line.
  longname=$(printf 'x%.0s' $(seq 1 252)).gif
  expect_usage "movie: a name the OS refuses (NAME_MAX)" --output movie -N 5 --t-end 0.5 \
    --output "$tmp/$longname"

  # ffmpeg that dies early (SIGPIPE must not kill us) and ffmpeg that exits 0 after writing a
  # truncated file: exit 1, one line, nothing under the output name.
  mkdir -p "$tmp/fake"
  cat >"$tmp/fake/ffmpeg" <<'EOS'
#!/bin/bash
[ "$3" = -version ] && exit 0
last=${!#}
out=${last#file:}
case "$FAKE" in
short) exec "$REAL" "${@:1:$#-1}" -vf 'select=lt(n\,3)' "$last" ;;
die) echo "fake ffmpeg: cannot encode" >&2; exit 1 ;;
gif) printf 'GIF89a\001\000\001\000\000\000\000\000\054\000' >"$out"; cat >/dev/null; exit 0 ;;
mp4) printf '\000\000\000\020ftypisom\000\000\000\000\000\000\000\010mdat' >"$out"; cat >/dev/null; exit 0 ;;
esac
EOS
  chmod +x "$tmp/fake/ffmpeg"
  for kind in die:gif:"stopped reading frames (exit status 1): fake ffmpeg: cannot encode" \
    gif:gif:"incomplete (no GIF trailer: truncated)" mp4:mp4:"incomplete (no moov box in the MP4)" \
    short:mp4:"has 3 of 14 frames"; do
    IFS=: read -r fk ext msg <<<"$kind"
    REAL=$(command -v ffmpeg) FAKE=$fk PATH="$tmp/fake:$PATH" "$CLI" movie -N 10 --t-end 2 --size 320x160 \
      --output "$tmp/fake.$ext" --quiet 2>"$tmp/err"
    rc=$?
    [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF "$msg" "$tmp/err" &&
      [ ! -e "$tmp/fake.$ext" ] && [ ! -e "$tmp/fake.$ext.tmp" ] &&
      ok "movie: fake ffmpeg '$fk' -> exit 1, one line ($msg), nothing written" ||
      bad "movie: fake ffmpeg $fk" "rc=$rc $(cat "$tmp/err")"
  done

  # A GIF or MP4 on a full disk (a 1 MB tmpfs with 48 kB left, root only): ffmpeg exits 0 and
  # leaves a truncated file.
  if [ "$(id -u)" = 0 ] && mkdir -p "$tmp/full" && mount -t tmpfs -o size=1m tmpfs "$tmp/full" 2>/dev/null; then
    head -c $((976 * 1024)) /dev/zero >"$tmp/full/filler"
    for ext in gif mp4; do
      "$CLI" movie -N 20 --t-end 6 --frame-every 0.05 --size 320x320 --output "$tmp/full/m.$ext" \
        --quiet 2>"$tmp/err"
      rc=$?
      left=$(ls -A "$tmp/full")
      [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ "$left" = filler ] &&
        grep -q "incomplete (.*); is the disk full? Nothing was written" "$tmp/err" &&
        ok "movie: $ext on a full disk -> exit 1, one line, nothing left" ||
        bad "movie: $ext full disk" "rc=$rc left '$left' $(cat "$tmp/err")"
    done
    umount "$tmp/full"
  else
    echo "skip movie: full disk (needs root to mount a 1 MB tmpfs)"
  fi
fi

# gray_variance FILE W H: luminance variance of an image, via ffmpeg raw extraction.
gray_variance() {
  ffmpeg -v error -i "$1" -f rawvideo -pix_fmt gray - | od -An -tu1 -v |
    awk '{ for (i = 1; i <= NF; i++) { s += $i; s2 += $i * $i; n++ } }
         END { if (n == 0) print -1; else printf "%.3f\n", s2 / n - (s / n) ^ 2 }'
}

# Attractors with the defaults (Fig. 1, N = 150, t = 300: rotating at delay seed 1, ring at 3,
# 3 runs). Under the sanitizers (sized, cli_lib.bash) a search 18 times cheaper through the same
# code: N = 50 to t = 100 at sigma = 0.05 (ring at seed 1, rotating at 6: 6 runs of the 8 allowed).
if [ "$(sized full small)" = full ]; then
  aargs=() rot=1 ring=3 first=rotating last=ring nruns=3
else
  aargs=(-N 50 --t-end 100 --sigma 0.05 --max-seeds 8) rot=6 ring=1 first=ring last=rotating nruns=6
fi
"$CLI" attractors "${aargs[@]}" --json --plot "$tmp/fig1.png" --size 1000x500 >"$tmp/j" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && grep -q "\"rotating_seed\":$rot," "$tmp/j" && grep -q "\"ring_seed\":$ring," "$tmp/j" &&
  grep -q '"found_both":true' "$tmp/j" &&
  grep -qF "\"runs\":[{\"seed\":1,\"state\":\"$first\"" "$tmp/j" &&
  grep -qF "{\"seed\":$nruns,\"state\":\"$last\",\"mean_distance\"" "$tmp/j" &&
  ok "attractors: both states with the budget (rotating $rot, ring $ring)" ||
  bad "attractors: defaults" "rc=$rc $(cat "$tmp/j" "$tmp/err")"
# "seed": once per run and once in "parameters"
[ "$(grep -o '"seed":[0-9]*' "$tmp/j" | wc -l)" -eq $((nruns + 1)) ] &&
  ok "attractors: the runs stop at the seed that completes the pair" || bad "attractors: runs" "$(cat "$tmp/j")"
if [ $have_ffmpeg -eq 1 ]; then
  sz="$(probe "$tmp/fig1.png" stream=width)x$(probe "$tmp/fig1.png" stream=height)"
  var=$(gray_variance "$tmp/fig1.png")
  [ "$sz" = 1000x500 ] && awk -v v="$var" 'BEGIN { exit !(v > 10) }' &&
    ok "attractors: PNG of the stated size, not blank (variance $var)" ||
    bad "attractors: PNG" "size $sz variance $var"
fi

# Budget too small for both states: said plainly, figure still drawn.
"$CLI" attractors -N 20 --t-end 20 --max-seeds 2 --json --quiet --plot "$tmp/one.png" \
  >"$tmp/j" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] && grep -q '"found_both":false' "$tmp/j" && grep -q '"message":"only the' "$tmp/j" &&
  grep -q "only the .* state appeared in 2 runs" "$tmp/err" && [ -s "$tmp/one.png" ] &&
  ok "attractors: one state within the budget is said on stderr and in JSON" ||
  bad "attractors: budget" "rc=$rc $(cat "$tmp/j" "$tmp/err")"

# The same with standard output unwritable: exit 1 and one line, the error (the outcome note is
# said only once the outputs are written; issue 30's machine attack found both lines).
if [ -w /dev/full ]; then
  "$CLI" attractors -N 20 --t-end 20 --max-seeds 2 --json --quiet >/dev/full 2>"$tmp/err"
  rc=$?
  [ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "standard output" "$tmp/err" &&
    ok "attractors: --json to /dev/full is exit 1 with one line" ||
    bad "attractors: /dev/full" "rc=$rc $(cat "$tmp/err")"
fi

# The thread count does not change the result.
"$CLI" attractors -N 20 --t-end 20 --max-seeds 5 --threads 1 --json --quiet 2>/dev/null |
  sed 's/"wall_time":[^,]*,//' >"$tmp/t1"
"$CLI" attractors -N 20 --t-end 20 --max-seeds 5 --threads 3 --json --quiet 2>/dev/null |
  sed 's/"wall_time":[^,]*,//' >"$tmp/t3"
[ -s "$tmp/t1" ] && cmp -s "$tmp/t1" "$tmp/t3" && ok "attractors: same JSON with 1 and 3 threads" ||
  bad "attractors: threads" "$(diff "$tmp/t1" "$tmp/t3")"

"$CLI" movie --help >/dev/null && "$CLI" attractors --help >/dev/null && "$CLI" --help | grep -q movie &&
  ok "help texts" || bad "help" "missing"

# The model options (issue 11): a uniform law's panels at sd 0.1 and 0.3 (mean 2) on a sparse
# graph; the panel CSV has both, and the panel of sd 0.1 equals simulate's run of that law.
needs_ffmpeg_ok=1 # (--frame-every 0.25 divides --t-end 5: the last frame is the end of the run)
command -v ffmpeg >/dev/null || needs_ffmpeg_ok=0
if [ $needs_ffmpeg_ok = 1 ]; then
  "$CLI" movie --delay-law uniform --sigma 0.1,0.3 -N 20 --t-end 5 --frame-every 0.25 --graph er:p=0.5 \
    --normalize degree --output "$tmp/law.gif" --csv "$tmp/law.csv" -q 2>"$tmp/err" &&
    "$CLI" simulate -N 20 --t-end 5 --delay-law uniform --sigma 0.1 --graph er:p=0.5 \
      --normalize degree --window 4:5 --json -q >"$tmp/law.json" &&
    python3 - "$tmp/law.csv" "$tmp/law.json" <<'PY' && ok "movie with a law and a graph: panels = simulate" ||
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
j = json.load(open(sys.argv[2]))
assert len(rows) == 2 and float(rows[0]["sigma"]) == 0.1, rows
assert float(rows[0]["mean_distance"]) == j["mean_distance"], (rows[0], j["mean_distance"])
PY
    bad "movie law graph" "$(cat "$tmp/err")"
fi
"$CLI" movie --delay-law fixed --sigma 0.1 -N 5 --t-end 1 --output "$tmp/f.gif" -q 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- "--sigma" "$tmp/err" && ok "movie: a fixed law with a spread refused, naming --sigma" ||
  bad "movie fixed sigma" "$(cat "$tmp/err")"

finish
