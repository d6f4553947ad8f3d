#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# ctest-sanitized.sh BUILD [CTEST ARGS...] - ctest under the sanitizers (.ci/run's GCC step,
# scripts/clang-sanitize.sh), with one retry for LeakSanitizer's own crash and nothing else.
#
# At exit LeakSanitizer stops every thread from a "tracer" thread and scans their stacks and TLS.
# Rarely (once so far in this project's CI, in a run whose OpenMP threads were shutting down)
# that tracer itself takes a SIGSEGV and prints "Tracer caught signal 11 ... LeakSanitizer has
# encountered a fatal error": no leak was found and the program under test did nothing wrong,
# but the process exits non-zero (a known, unfixed race in the sanitizer runtime:
# google/sanitizers issues 1170 and 1353). So: when every failed test's output shows that crash,
# those tests run once more, and the step passes only if they pass then. A leak report ("ERROR:
# LeakSanitizer: detected memory leaks"), an ASan or UBSan finding or any other failure in a
# failed test means no retry: the step fails as ctest did.
set -uo pipefail
build=$1
shift
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" "$@" && exit 0
status=$?
log=$build/Testing/Temporary/LastTest.log
[ -f "$log" ] || exit "$status"
# Per failed test in LastTest.log (sections from "N/M Testing: NAME" to '"NAME" end time'): did
# its output show the tracer's crash, and no finding of the sanitizers?
verdict=$(awk '
  / Testing: / { name = $NF; tracer = 0; finding = 0 }
  /LeakSanitizer has encountered a fatal error/ { tracer = 1 }
  /ERROR: (LeakSanitizer|AddressSanitizer)|runtime error:/ { finding = 1 }
  /^Test Failed\.|^Test Passed\.|^Test not run/ { if ($0 ~ /Failed/) { nfail++; if (tracer && !finding) ntracer++ } }
  END { printf "%d %d\n", nfail, ntracer }' "$log")
read -r nfail ntracer <<<"$verdict"
if [ "$nfail" -eq 0 ] || [ "$ntracer" -ne "$nfail" ]; then
  exit "$status"
fi
echo "ctest-sanitized: $nfail failed test(s) showed only LeakSanitizer's tracer crash; running them once more"
ctest --test-dir "$build" --output-on-failure --rerun-failed "$@"
