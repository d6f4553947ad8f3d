#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# figures-gallery.sh [BUILD] - regenerates the images of docs/figures.md (docs/images/) from the
# same code and commands the page gives: every figure drawn at its journal column (--size single,
# 3.4 in, or double, 7 in; the report's figures from one `paper --quick` run, which draws them so),
# then scaled alike for the page: 157 pixels per inch (a double column 1100 pixels wide, a single
# one 534), with ffmpeg's Lanczos filter; the README's fig1_rotating.png and fig1_ring.png from
# its tour's commands at a single column. docs/paper.md's fig2b_full.png (a `paper --full` run,
# 17 minutes) is not made here. About 3 minutes on 2 busy cores (the paper run);
# DS_REPORT_DIR=DIR takes the figures of an earlier `paper --quick --out DIR` instead.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build}/delayswarm
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
PER_IN=157 # pixels per inch of the page's copies: 1100 for 7 in
scale() { # PNG at 300 dpi -> docs/images/NAME.png at PER_IN
  local src=$1 name=$2 w
  w=$(od -An -tu1 -j16 -N4 "$src" | awk '{print $1*16777216+$2*65536+$3*256+$4}')
  ffmpeg -v error -y -i "$src" -vf "scale=$((w * PER_IN / 300)):-1:flags=lanczos" "docs/images/$name.png"
}
report=${DS_REPORT_DIR:-$tmp/report}
[ -n "${DS_REPORT_DIR:-}" ] || "$CLI" paper --quick --out "$report" --quiet
for f in bifurcation fig1 fig2a fig2b basins/fig2c plane/fig2d beyond_laws; do
  scale "$report/$f.png" "$(basename "$f")"
done
"$CLI" stability-map --sigma 0.2 -a 0:5:60 --mu 0:8:60 --size single --plot "$tmp/map.png" --quiet
scale "$tmp/map.png" stability_map
"$CLI" meanfield -a 2 --sigma 0.2 --size double --plot "$tmp/mf.png" >/dev/null
scale "$tmp/mf.png" meanfield
"$CLI" simulate -N 50 --sigma 0.15 --t-end 100 --size single --plot "$tmp/snap.png" --quiet
scale "$tmp/snap.png" snapshots
# The README's tour: the rotating state and the ring (--delay-seed 3) of Fig. 1.
"$CLI" simulate -N 150 --sigma 0.15 --size single --plot "$tmp/rot.png" --quiet >/dev/null
scale "$tmp/rot.png" fig1_rotating
"$CLI" simulate -N 150 --sigma 0.15 --delay-seed 3 --size single --plot "$tmp/ring.png" --quiet >/dev/null
scale "$tmp/ring.png" fig1_ring
echo "docs/images: regenerated at $PER_IN pixels per inch"
