#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# check-exports.sh - fails if the shared library exports any symbol outside the public ds_ prefix:
# a name not starting with ds_, or an internal ds__ name (ds_ followed by a second underscore).
set -euo pipefail
lib=${1:-build/libdelayswarm.so}
bad=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^ds_[^_]' | grep -v '^_init$\|^_fini$' || true)
if [ -n "$bad" ]; then
  echo "check-exports: symbols outside ds_ (or internal ds__) exported from $lib:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "check-exports: $(nm -D --defined-only "$lib" | grep -c ' ds_') symbols, all ds_ and none ds__"
