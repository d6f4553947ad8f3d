#!/usr/bin/env bash
# check-exports.sh - fails if the shared library exports any symbol outside the ds_ prefix.
set -euo pipefail
lib=${1:-build/libdelayswarm.so}
bad=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^ds_' | grep -v '^_init$\|^_fini$' || true)
if [ -n "$bad" ]; then
  echo "check-exports: symbols outside ds_ exported from $lib:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "check-exports: $(nm -D --defined-only "$lib" | grep -c ' ds_') symbols, all ds_"
