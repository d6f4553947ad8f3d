#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# readme_runs.sh - every command block of README.md runs as written, in order, in a scratch
# directory on the built tree (tests/readme_runs.py has the rules; issue 26 item 5). Exit 77
# (skipped) in a build without the Python package or a sanitizer build, whose extension Debian's
# interpreter cannot load: the README's Python blocks need it, and the Release run covers the
# README's commands.
set -u
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
BUILD=${DS_BUILD_DIR:-build}
BUILD=$(cd "$BUILD" && pwd)
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
if [ "$(cache DS_PYTHON)" != ON ]; then
  echo "SKIP: $BUILD is configured without the Python package (DS_PYTHON is not ON)"
  exit 77
fi
if [ "$(cache DS_SANITIZE)" = ON ] || [[ "$(cache CMAKE_C_FLAGS) $(cache CMAKE_SHARED_LINKER_FLAGS)" == *-fsanitize* ]]; then
  echo "SKIP: $BUILD is a sanitizer build: its Python extension cannot be loaded by /usr/bin/python3"
  exit 77
fi
exec /usr/bin/python3 "$SRC/tests/readme_runs.py" "$SRC/README.md" "$BUILD"
