#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# check-format.sh - fails if any tracked C file is off the project's clang-format style.
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.c' '*.h')
clang-format --dry-run --Werror $files
echo "check-format: $(echo "$files" | wc -w) files formatted"
