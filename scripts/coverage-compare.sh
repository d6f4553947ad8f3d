#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# coverage-compare.sh [--all | REGEX] - the line coverage of src/ by the tests at their full sizes
# and at the smaller sizes the sanitizer builds give them (DS_SANITIZED=1, `sized` in
# tests/cli_lib.bash), per folder of src/, with Debian's gcc --coverage and gcov (its JSON
# output; no other tool). Shows that the sanitizer steps of CI, which run the smaller sizes, cover
# no fewer lines of src/ than the full sizes do: exits 1 when a line of src/ is run at the full
# sizes and not at the smaller ones, listing those lines. Not part of CI (minutes: every chosen
# test twice in a coverage build); docs/testing.md has its figures.
#
#   scripts/coverage-compare.sh          the tests whose sizes DS_SANITIZED changes (those that
#                                        call `sized`), run as one group at each size
#   scripts/coverage-compare.sh --all    the whole suite but report_paper (as CI's sanitizer
#                                        steps run it)
#   scripts/coverage-compare.sh REGEX    the tests ctest -R REGEX selects
#   DS_COV_BUILD=dir                     the coverage build (default build-cov)
#
# The group's coverage is the union over its tests, and the suite's coverage is the union of
# the group's and that of the tests whose sizes do not change; so a group covering every line at
# the smaller sizes that it covers at the full ones means the suite does too.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${DS_COV_BUILD:-build-cov}
if [ "${1:-}" = --all ]; then
  select=(-E report_paper)
elif [ -n "${1:-}" ]; then
  select=(-R "$1")
else
  names=$(grep -l '\$(sized ' tests/*.sh | xargs -n1 basename | sed 's/\.sh$//' | paste -sd'|')
  select=(-R "^($names)\$")
fi
echo "coverage-compare: tests ${select[*]}"

# -O1 (the comparison is between two runs of one build, so any level serves) and no Python
# package (its extension would need the coverage runtime in the interpreter).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-g -O1" -DDS_PYTHON=OFF \
  -DCMAKE_C_FLAGS=--coverage -DCMAKE_EXE_LINKER_FLAGS=--coverage \
  -DCMAKE_SHARED_LINKER_FLAGS=--coverage >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
build=$(cd "$build" && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# run NAME [ENV...]: the selected tests from zero counts, then gcov's JSON of every object of
# the library's layers (CMakeFiles/ds_LAYER.dir/src/...) into $out/NAME.json.
run() {
  local name=$1
  shift
  find "$build" -name '*.gcda' -delete
  local t0=$SECONDS
  env "$@" ctest --test-dir "$build" -j"$(nproc)" "${select[@]}" >"$out/$name.ctest" 2>&1 || {
    tail -30 "$out/$name.ctest"
    echo "coverage-compare: the tests failed at the $name sizes" >&2
    exit 1
  }
  echo "coverage-compare: $name sizes: $(grep -c ' Passed ' "$out/$name.ctest") tests passed in $((SECONDS - t0)) s"
  find "$build"/CMakeFiles/ds_*.dir/src -name '*.gcda' | sort | while read -r gcda; do
    (cd "$(dirname "$gcda")" && gcov --json-format --stdout "$gcda" 2>/dev/null)
  done >"$out/$name.json"
}
run full DS_SANITIZED=0
run small DS_SANITIZED=1

/usr/bin/python3 - "$src" "$out/full.json" "$out/small.json" <<'PY'
import json, os, sys
src, paths = sys.argv[1], sys.argv[2:]

def lines(path):
    """{(file, line): covered} over src/ (a line counts once, covered if any object ran it)."""
    cov = {}
    for text in open(path):
        if not text.strip():
            continue
        for f in json.loads(text)["files"]:
            name = os.path.relpath(os.path.realpath(f["file"]), src)
            if not name.startswith("src/"):
                continue
            for l in f["lines"]:
                key = (name, l["line_number"])
                cov[key] = cov.get(key, False) or l["count"] > 0
    return cov

full, small = (lines(p) for p in paths)
folders = sorted({os.path.dirname(k[0]) for k in full} | {os.path.dirname(k[0]) for k in small})
print("%-14s %10s %18s %18s" % ("folder", "lines", "full sizes", "sanitizer sizes"))
tot = [0, 0, 0]
for d in folders + ["src (all)"]:
    keys = [k for k in set(full) | set(small) if d == "src (all)" or os.path.dirname(k[0]) == d]
    n = len(keys)
    a = sum(full.get(k, False) for k in keys)
    b = sum(small.get(k, False) for k in keys)
    print("%-14s %10d %10d %6.2f%% %10d %6.2f%%" % (d, n, a, 100.0 * a / n, b, 100.0 * b / n))
lost = sorted(k for k, v in full.items() if v and not small.get(k, False))
gained = sum(1 for k, v in small.items() if v and not full.get(k, False))
print("lines run only at the full sizes: %d; only at the sanitizer sizes: %d" % (len(lost), gained))
for f, l in lost[:40]:
    print("  %s:%d" % (f, l))
sys.exit(1 if lost else 0)
PY
