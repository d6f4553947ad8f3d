#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# clang-sanitize.sh - the clang sanitizer build of the library and the tests (build-clang), next
# to the GCC one of .ci/run: ASan + UBSan plus the two checks GCC does not have,
# float-cast-overflow (a double too large for the integer it is converted to, e.g. a step count
# from --t-end 1e308) and implicit-integer-truncation (an implicit conversion to a narrower
# integer type that changes the value). Runs every test but report_paper (its 3-minute budget
# cannot be met under the sanitizers), with DS_SANITIZED=1 (CMakeLists.txt: the smaller sizes).
#
#   scripts/clang-sanitize.sh            build, stop each test at its first finding (CI)
#   DS_CLANG_RECOVER=1 scripts/clang-sanitize.sh
#                                        report every UBSan finding and go on; the reports land
#                                        in build-clang/ubsan/ubsan.PID (a survey of all of them)
#   DS_CLANG_WERROR=OFF                  clang's warnings not as errors (they are, like GCC's, by
#                                        default: this step is also the project's clang build)
#   DS_CLANG_BUILD=dir                   another build directory (relative to the source tree)
#   DS_CLANG_OPT=-O0                     another optimisation level (default -O1, with Debug's -g
#                                        and assertions: about twice -O0's speed, every check in
#                                        place; docs/testing.md)
#
# Suppressions: scripts/clang-ubsan.supp (reviewed false positives only, each with its reason).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${DS_CLANG_BUILD:-build-clang}
checks=address,undefined,float-cast-overflow,implicit-integer-truncation
if [ "${DS_CLANG_RECOVER:-0}" = 1 ]; then
  # Recover from the UBSan checks (ASan cannot recover) so that one run lists them all.
  recover="-fsanitize-recover=undefined,float-cast-overflow,implicit-integer-truncation"
else
  recover="-fno-sanitize-recover=all"
fi
# -Wno-pass-failed: with the sanitizers' instrumentation above -O0, clang cannot vectorise the
# loops marked `#pragma omp simd` (signal_speed_kernel.h) and says so as a warning, which -Werror
# would make an error; it reports an optimisation hint not taken, not a fault of the code (the
# Release build, GCC, vectorises them; at -O0 clang does not try).
flags="-fsanitize=$checks $recover -fno-omit-frame-pointer -Wno-pass-failed"
# No Python package: an instrumented extension cannot be loaded by an ordinary interpreter.
CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-g ${DS_CLANG_OPT:--O1}" \
  -DDS_WERROR="${DS_CLANG_WERROR:-ON}" -DDS_PYTHON=OFF -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$checks" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=$checks" >/dev/null
cmake --build "$build" -j"$(nproc)"
build=$(cd "$build" && pwd)

ubsan="print_stacktrace=1:suppressions=$src/scripts/clang-ubsan.supp"
if [ "${DS_CLANG_RECOVER:-0}" = 1 ]; then
  rm -rf "$build/ubsan" && mkdir -p "$build/ubsan"
  ubsan="$ubsan:halt_on_error=0:log_path=$build/ubsan/ubsan"
fi
status=0
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=$ubsan LSAN_OPTIONS=suppressions=$src/scripts/lsan.supp:print_suppressions=0 \
  bash "$src/scripts/ctest-sanitized.sh" "$build" -E report_paper || status=$?
if [ "${DS_CLANG_RECOVER:-0}" = 1 ]; then
  n=$(cat "$build"/ubsan/ubsan.* 2>/dev/null | grep -c 'runtime error' || true)
  echo "clang-sanitize: $n UBSan reports in $build/ubsan/"
  [ "$n" -eq 0 ] || status=1
fi
exit "$status"
