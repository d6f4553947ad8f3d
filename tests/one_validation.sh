#!/usr/bin/env bash
# one_validation.sh - one validation for every front end (issue 30): tests/one_validation.py
# gives each parameter id's bad values to the CLI and to Python, which must refuse alike, naming
# the same parameter. Skips (77) in a build without the Python package.
#
# SPDX-License-Identifier: BSD-3-Clause
set -u
build=${DS_BUILD_DIR:-.}
src=${DS_SOURCE_DIR:-$(dirname "$0")/..}
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if ! ls "$build"/python/delayswarm/_core*.so >/dev/null 2>&1; then
  echo "skip: no Python package in $build/python"
  exit 77
fi
PYTHONPATH="$build/python" exec "$py" "$src/tests/one_validation.py" "${DS_CLI:-$build/delayswarm}" "$src"
