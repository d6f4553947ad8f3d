#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# fuzz.sh - builds the libFuzzer harnesses of fuzz/ with clang (build-fuzz, -DDS_FUZZ=ON: the
# library under ASan + UBSan with coverage) and runs each for a fixed number of inputs, from a
# fixed seed, on a scratch copy of its committed corpus (fuzz/corpus/HARNESS). Fails on any
# crash, sanitizer report, leak, broken contract (the harnesses' own checks), timeout or
# out-of-memory; the failing input is copied to fuzz/crashes/ (not committed). docs/testing.md.
#
#   scripts/fuzz.sh                   every harness, the CI budget (about 2-3 minutes, 2 cores)
#   scripts/fuzz.sh csv options       only these harnesses
#   DS_FUZZ_SCALE=10 scripts/fuzz.sh  ten times the inputs (a longer local campaign)
#   DS_FUZZ_RUNS=1000 scripts/fuzz.sh this many inputs for every harness (a smoke test)
#   DS_FUZZ_SEED=0 scripts/fuzz.sh    a random seed (libFuzzer's) instead of the fixed one
#   DS_FUZZ_BUILD=dir                 another build directory
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${DS_FUZZ_BUILD:-build-fuzz}
scale=${DS_FUZZ_SCALE:-1}
seed=${DS_FUZZ_SEED:-1}

# harness  inputs(x scale)  max_len  -- inputs chosen so that each takes 30-40 s of one core
# (measured: csv ~8000/s, options ~4000/s, checkpoint ~2000/s, results ~200/s: HDF5 opens).
declare -A RUNS=([csv]=250000 [options]=120000 [checkpoint]=60000 [results]=6000)
declare -A MAXLEN=([csv]=4096 [options]=1024 [checkpoint]=8192 [results]=8192)
# HDF5 (not ours, not instrumented) mallocs sizes read from a corrupt file (0x6161616161616161
# in H5C_protect); ASan would stop there, a real run gets NULL and HDF5 an error. So for the
# results reader only, an impossible allocation returns NULL; one that succeeds above
# -rss_limit_mb still fails the run. Our own readers keep ASan's default: a too-big request
# from delayswarm's code is a finding.
# HDF5's own out-of-bounds and use-after-free reads on corrupt files, seen through the memcpy
# interceptor, are suppressed for this harness too (scripts/fuzz-asan.supp says why).
declare -A ASAN_EXTRA=([results]=":allocator_may_return_null=1:suppressions=$src/scripts/fuzz-asan.supp")
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(csv options checkpoint results)

# Warnings not as errors here: clang's own warnings are scripts/clang-sanitize.sh's business.
CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_FUZZ=ON -DDS_WERROR=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do
  [ -f "fuzz/fuzz_$h.c" ] || { echo "fuzz: no harness fuzz/fuzz_$h.c" >&2; exit 2; }
  targets+=("fuzz_$h")
done
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
build=$(cd "$build" && pwd)

# Scratch on /dev/shm (memory) when there is one: the inputs, the harnesses' files, artifacts.
base=/tmp
[ -w /dev/shm ] && base=/dev/shm
scratch=$(mktemp -d "$base/ds-fuzz.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cat scripts/lsan.supp scripts/clang-lsan.supp scripts/fuzz-lsan.supp >"$scratch/lsan.supp"
mkdir -p fuzz/crashes

# hdf5_own LOG: the first stack of LOG's AddressSanitizer report runs from its fault through libc's memory copies
# and libhdf5 only, into our code at an HDF5 API call (H5A*, H5D*, H5F*, H5G*, H5L*, H5O*, ...).
hdf5_own() {
  awk -v src="$src" '
    /ERROR: AddressSanitizer/ { on = 1 }
    on && /^ *#[0-9]+ / && !done {
      if ($0 ~ /libhdf5/) { seen = 1; next }
      if ($0 ~ /memcpy|memmove|libc\.so/ && !seen) next
      if (index($0, src "/") && seen) { ok = 1 }
      done = 1
    }
    END { exit ok ? 0 : 1 }' "$1"
}

status=0
for h in "${harnesses[@]}"; do
  runs=${DS_FUZZ_RUNS:-$((RUNS[$h] * scale))}
  mkdir -p "$scratch/$h/corpus" "$scratch/$h/artifacts" "$scratch/$h/tmp"
  cp fuzz/corpus/"$h"/* "$scratch/$h/corpus/"
  log=$scratch/$h/log
  start=$(date +%s%N)
  rc=0
  # -close_fd_mask=1: the option parser's --help text on stdout is not wanted; stderr (the
  # sanitizers' reports) stays. -rss_limit_mb: a corrupt header must not drive a huge allocation.
  (cd "$scratch/$h" && TMPDIR="$scratch/$h/tmp" LSAN_OPTIONS="suppressions=$scratch/lsan.supp" \
    UBSAN_OPTIONS=print_stacktrace=1 ASAN_OPTIONS="detect_leaks=1${ASAN_EXTRA[$h]:-}" \
    "$build/fuzz_$h" -runs="$runs" -seed="$seed" -max_len="${MAXLEN[$h]}" -timeout=20 \
    -rss_limit_mb=1024 -close_fd_mask=1 -print_final_stats=1 \
    -artifact_prefix="$scratch/$h/artifacts/" "$scratch/$h/corpus" >"$log" 2>&1) || rc=$?
  ms=$((($(date +%s%N) - start) / 1000000))
  secs=$((ms / 1000)).$((ms % 1000 / 100))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  corpus=$(ls "$scratch/$h/corpus" | wc -l)
  if [ "$rc" -eq 0 ]; then
    printf 'fuzz: %-10s ok    %8s inputs in %5s s, corpus %d files\n' "$h" "${execs:-?}" "$secs" "$corpus"
    continue
  fi
  if [ "$h" = results ] && hdf5_own "$log"; then
    # A crash inside HDF5 itself on a corrupt file (every frame from the fault up to our first
    # one is libc's copy or libhdf5's, and ours is an H5* call): HDF5's bug, which delayswarm
    # cannot guard against short of not calling HDF5 (scripts/fuzz-asan.supp, docs/testing.md).
    # It is reported and its input kept; it does not fail the step, and our code stays checked.
    printf 'fuzz: %-10s HDF5  %8s inputs in %5s s: a crash inside libhdf5 (not ours)\n' "$h" "${execs:-?}" "$secs"
  else
    status=1
    printf 'fuzz: %-10s FAIL  %8s inputs in %5s s (exit %d)\n' "$h" "${execs:-?}" "$secs" "$rc"
  fi
  for a in "$scratch/$h/artifacts"/*; do
    [ -f "$a" ] || continue
    cp "$a" "fuzz/crashes/$h-$(basename "$a")"
    echo "fuzz: $h: input saved as fuzz/crashes/$h-$(basename "$a")" \
      "(reproduce: $build/fuzz_$h fuzz/crashes/$h-$(basename "$a"))"
  done
  cp "$log" "fuzz/crashes/$h.log"
  grep -E 'ERROR|SUMMARY|contract broken|^ *#[0-9]+ ' "$log" | head -40 | sed "s/^/fuzz: $h: /"
done
exit "$status"
