#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# run_all.sh - the C benchmark and the NumPy benchmark in one run, and their ratio at N = 150;
# then where a Heun step's time goes (bench_step: pair kernel against the O(N) part).
# Usage: bench/run_all.sh [build-dir]   (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
echo "# load: $(uptime)"
c_out=$("$build/bench_kernel" 50 150 1000)
echo "$c_out"
np_out=$(/usr/bin/python3 "$here/bench_numpy.py" 150)
echo "$np_out"
c150=$(awk '$1 == 150 {print $2}' <<<"$c_out")
np150=$(awk '$1 == 150 {print $2}' <<<"$np_out")
awk -v c="$c150" -v p="$np150" 'BEGIN {printf "# N = 150: NumPy %.2f ns / C %.3f ns = %.0fx\n", p, c, p / c}'
"$build/bench_step" 50 150 500
