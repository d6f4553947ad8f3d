#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# check_sizes.sh - scripts/check-sizes.py: fails on a file of 701 lines and on a function of 100
# lines (a .c function with a multi-line signature, a static inline one of a header), passes one
# line short of each limit, skips structs, initialisers and files outside src/ and cli/; and this
# checkout's own sources are within the limits.
set -u
SRC=${DS_SOURCE_DIR:-.}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # check NAME EXPECTED-RC STDOUT-REGEX DIR
  out=$(python3 "$SRC/scripts/check-sizes.py" "$4" 2>&1)
  rc=$?
  if [ "$rc" -eq "$2" ] && printf '%s\n' "$out" | grep -Eq -- "$3"; then
    echo "ok   $1"
    pass=$((pass + 1))
  else
    echo "FAIL $1: rc=$rc (expected $2), output: $out"
    fail=$((fail + 1))
  fi
}
# body N: N lines of statements
body() { for _ in $(seq 1 "$1"); do echo "    x += 1;"; done; }
# A function of $1 lines in all: a two-line signature, the "{" on its second line, $1 - 3
# statements, the closing brace.
long_function() {
  printf 'static int %s(int x,\n               int y) {\n' "$2"
  body $(($1 - 3))
  echo "}"
}
# A static inline function of $1 lines in all, as in a header.
inline_function() {
  printf 'static inline int %s(int x) {\n' "$2"
  body $(($1 - 2))
  echo "}"
}

mk() { rm -rf "$tmp/$1" && mkdir -p "$tmp/$1/src/model" "$tmp/$1/cli" "$tmp/$1/tests"; }

mk short
{
  echo "typedef struct {"
  body 150 | sed 's/x += 1;/int x;/'
  echo "} big_struct;"
  echo "static const int table[] = {"
  for _ in $(seq 1 150); do echo "    1,"; done
  echo "};"
  echo "int declared(int x);"
  echo "void empty(void) {}"
  long_function 99 f99
} >"$tmp/short/src/model/a.c"
inline_function 98 g98 >"$tmp/short/cli/b.h"
long_function 200 outside >"$tmp/short/tests/c.c"
check "99- and 98-line functions, structs, initialisers, files outside src/ and cli/: passes" 0 \
  "2 files .*3 functions.*the longest: f99 \(src/model/a.c:[0-9]+\), 99 lines" "$tmp/short"

mk long_function
long_function 100 f100 >"$tmp/long_function/src/model/a.c"
check "a 100-line function with a two-line signature fails" 1 \
  "^check-sizes: src/model/a.c:1: function f100 has 100 lines" "$tmp/long_function"

mk long_inline
{
  echo "#pragma once"
  inline_function 10 small
  inline_function 100 g100
} >"$tmp/long_inline/cli/b.h"
check "a 100-line static inline function of a header fails" 1 \
  "^check-sizes: cli/b.h:12: function g100 has 100 lines" "$tmp/long_inline"

mk long_file
for i in $(seq 1 7); do long_function 99 "f$i"; echo; done >"$tmp/long_file/src/model/a.c"
echo "/* line 701 */" >>"$tmp/long_file/src/model/a.c"
check "a file of 701 lines fails (its 99-line functions do not)" 1 \
  "^check-sizes: src/model/a.c:1: 701 lines \(at most 700\)$" "$tmp/long_file"
sed -i '$d' "$tmp/long_file/src/model/a.c"
check "the same file of 700 lines passes" 0 "1 files .*7 functions" "$tmp/long_file"

check "this checkout's src/ and cli/ are within the limits" 0 "^check-sizes: [0-9]+ files" "$SRC"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
