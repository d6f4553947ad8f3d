#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# install.sh - `cmake --install` into a temporary prefix, then use only the installed tree: every
# program of examples/ compiled with `pkg-config --cflags --libs delayswarm` (one of them run),
# a small CMake project with find_package(delayswarm) and delayswarm::delayswarm (and
# delayswarm::static) built and run, the installed `delayswarm --version` and a small
# simulation, the SONAME, the man page (rendered by man or groff when present; else its header
# and every command's section) and the bash completion (sourced, `complete -p`, completing
# `delayswarm sim` gives simulate, `simulate --history ` its choices), and the Python package
# imported from the prefix (PYTHONPATH), from a moved copy of it and from Debian's directory
# under the prefix /usr (DESTDIR) when the build has it.
# The compiler and flags are the build's own (CMakeCache.txt), so that a sanitizer build links
# its sanitizer runtime into the programs too.
set -u
BUILD=${DS_BUILD_DIR:-build}
BUILD=$(cd "$BUILD" && pwd)
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }

cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
CC=$(cache CMAKE_C_COMPILER)
CC=${CC:-cc}
flags="$(cache CMAKE_C_FLAGS) $(cache CMAKE_EXE_LINKER_FLAGS)"
[ "$(cache DS_SANITIZE)" = ON ] && flags="$flags -fsanitize=address,undefined"
prefix=$tmp/prefix

if cmake --install "$BUILD" --prefix "$prefix" >"$tmp/install.log" 2>&1; then
  ok "cmake --install"
else
  bad "cmake --install" "$(tail -5 "$tmp/install.log")"
  echo "install: $pass passed, $fail failed"
  exit 1
fi

# The layout (GNUInstallDirs: lib, or lib/<multiarch> under /usr).
libdir=$(dirname "$(find "$prefix" -name libdelayswarm.so -print -quit)")
for f in bin/delayswarm include/delayswarm.h include/delayswarm_model.h include/delayswarm_analysis.h \
  include/delayswarm_io.h include/delayswarm_ensemble.h include/delayswarm_figures.h share/man/man1/delayswarm.1 \
  share/bash-completion/completions/delayswarm; do
  [ -e "$prefix/$f" ] || bad "installed $f" "missing"
done
for f in libdelayswarm.a libdelayswarm.so.0 pkgconfig/delayswarm.pc cmake/delayswarm/delayswarmConfig.cmake \
  cmake/delayswarm/delayswarmConfigVersion.cmake; do
  [ -e "$libdir/$f" ] || bad "installed lib/$f" "missing"
done
ok "installed layout checked ($(find "$prefix" -type f | wc -l) files)"
soname=$(objdump -p "$libdir/libdelayswarm.so" 2>/dev/null | awk '$1 == "SONAME" {print $2}')
[ "$soname" = libdelayswarm.so.0 ] && ok "SONAME libdelayswarm.so.0" || bad "SONAME" "got '$soname'"

# pkg-config: every example compiles against the installed tree alone.
export PKG_CONFIG_PATH=$libdir/pkgconfig
pc=$(pkg-config --cflags --libs delayswarm 2>&1)
if [ $? -eq 0 ] && [ "$(pkg-config --modversion delayswarm)" = "$(cache CMAKE_PROJECT_VERSION)" ]; then
  ok "pkg-config delayswarm: $pc"
else
  bad "pkg-config delayswarm" "$pc"
fi
case "$pc" in *"$SRC"* | *"$BUILD"*) bad "pkg-config flags" "point into the source or build tree" ;; esac
for ex in "$SRC"/examples/*.c; do
  name=$(basename "$ex" .c)
  # shellcheck disable=SC2086 # flags and pkg-config's output are lists
  if $CC -std=c11 -Wall -Werror $flags "$ex" -o "$tmp/$name" $pc -Wl,-rpath,"$libdir" 2>"$tmp/cc.err"; then
    ok "example $name compiles with pkg-config"
  else
    bad "example $name compiles with pkg-config" "$(head -5 "$tmp/cc.err")"
  fi
done
out=$(cd "$tmp" && ./custom_delays 2>&1)
if [ $? -eq 0 ] && [[ $out == *"state"* ]] && [ -s "$tmp/custom_delays.h5" ]; then
  ok "example custom_delays runs: $out"
else
  bad "example custom_delays runs" "$out"
fi
if ldd "$tmp/custom_delays" 2>/dev/null | grep -q "libdelayswarm.so.0 => $libdir"; then
  ok "the example uses the installed libdelayswarm.so.0"
else
  bad "the example uses the installed libdelayswarm.so.0" "$(ldd "$tmp/custom_delays" 2>&1 | grep delayswarm)"
fi

# A CMake project with find_package, both targets.
mkdir -p "$tmp/proj"
cat >"$tmp/proj/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.18)
project(uses_delayswarm C)
find_package(delayswarm 0.1 REQUIRED COMPONENTS static)
add_executable(x x.c)
target_link_libraries(x PRIVATE delayswarm::delayswarm)
add_executable(x_static x.c)
target_link_libraries(x_static PRIVATE delayswarm::static)
EOF
cat >"$tmp/proj/x.c" <<'EOF'
#include "delayswarm.h"

#include <stdio.h>

int main(void) {
    ds_params p = ds_params_default();
    p.n = 10;
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK)
        return 1;
    ds_stop_reason why;
    ds_swarm_integrate(s, 5.0, NULL, NULL, &why);
    printf("delayswarm %s: %s at t = %g\n", ds_version_string(), ds_stop_reason_name(why),
           ds_swarm_time(s));
    ds_swarm_free(s);
    return why == DS_STOP_FINISHED ? 0 : 1;
}
EOF
if cmake -S "$tmp/proj" -B "$tmp/proj/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$CC" \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$tmp/proj.log" 2>&1 &&
  cmake --build "$tmp/proj/build" >>"$tmp/proj.log" 2>&1; then
  ok "CMake project with find_package(delayswarm) builds"
else
  bad "CMake project with find_package(delayswarm) builds" "$(tail -15 "$tmp/proj.log")"
fi
for x in x x_static; do
  out=$("$tmp/proj/build/$x" 2>&1)
  [ $? -eq 0 ] && [[ $out == "delayswarm "*"finished at t = 5" ]] && ok "$x runs: $out" || bad "$x runs" "$out"
done
ldd "$tmp/proj/build/x" 2>/dev/null | grep -q "libdelayswarm.so.0 => $libdir" && ok "delayswarm::delayswarm is the shared library" ||
  bad "delayswarm::delayswarm is the shared library" "$(ldd "$tmp/proj/build/x" 2>&1 | grep delayswarm)"

# The installed command.
ver=$("$prefix/bin/delayswarm" --version 2>&1)
[[ $ver == "delayswarm $(cache CMAKE_PROJECT_VERSION) "* ]] && ok "installed --version: $ver" || bad "installed --version" "$ver"
out=$("$prefix/bin/delayswarm" simulate -N 10 --t-end 5 --json --quiet 2>&1)
[ $? -eq 0 ] && [[ $out == *'"final_time":5'* ]] && ok "installed simulate -N 10 --t-end 5" ||
  bad "installed simulate" "$(head -c 300 <<<"$out")"

# The Python package (a build with DS_PYTHON=ON): imported from the prefix alone
# (PYTHONPATH=PREFIX/lib/python3.X/dist-packages, docs/python.md), its extension on the installed
# libdelayswarm.so.0 through its $ORIGIN-relative RUNPATH; the same after moving the prefix; and
# under the prefix /usr (DESTDIR) in Debian's lib/python3/dist-packages, as in the .deb.
pycheck() { # pycheck NAME SITE LIBDIR
  local out state file core lib
  out=$(cd "$tmp" && env -u LD_LIBRARY_PATH PYTHONPATH="$2" PYTHONDONTWRITEBYTECODE=1 "$PY" -c \
    'import delayswarm; s = delayswarm.Swarm(n=10); s.integrate(5); print(s.summary().state, delayswarm.__file__, delayswarm._core.__file__)' 2>&1)
  read -r state file core <<<"$out"
  lib=$(ldd "$core" 2>/dev/null | awk '$1 == "libdelayswarm.so.0" {print $3}')
  if [[ $state =~ ^(ring|rotating|translating|stationary|unclassified)$ ]] && [ "$file" = "$2/delayswarm/__init__.py" ] &&
    [ "$(readlink -f "$lib")" = "$(readlink -f "$3/libdelayswarm.so.0")" ]; then
    ok "$1: import delayswarm from $2, Swarm(n=10).integrate(5): $state, libdelayswarm.so.0 from $3"
  else
    bad "$1" "$(head -c 400 <<<"$out") (libdelayswarm.so.0 => '$lib')"
  fi
}
# Not in a sanitizer build (scripts/clang-sanitize.sh: -fsanitize in the flags): Debian's
# uninstrumented interpreter cannot load its extension.
if [ "$(cache DS_PYTHON)" = ON ] && [[ $flags$(cache CMAKE_SHARED_LINKER_FLAGS) != *-fsanitize* ]]; then
  PY=$(cache Python3_EXECUTABLE)
  PY=${PY:-/usr/bin/python3}
  pyver=$("$PY" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
  pyrel=$(cache DS_PYTHON_INSTALL_DIR)
  pyrel=${pyrel:-lib/python$pyver/dist-packages}
  case "$pyrel" in /*) site=$pyrel ;; *) site=$prefix/$pyrel ;; esac
  if ls "$site"/delayswarm/_core.cpython-*.so >/dev/null 2>&1; then
    ok "Python package installed in ${site#"$prefix"/}"
    pycheck "Python package in the prefix" "$site" "$libdir"
    if [ -z "$(cache DS_PYTHON_INSTALL_DIR)" ]; then
      cp -a "$prefix" "$tmp/moved"
      pycheck "Python package in a moved prefix" "$tmp/moved/$pyrel" "$tmp/moved/${libdir#"$prefix"/}"
      rm -rf "$tmp/moved"
      if DESTDIR="$tmp/destdir" cmake --install "$BUILD" --prefix /usr >"$tmp/install-usr.log" 2>&1 &&
        ls "$tmp"/destdir/usr/lib/python3/dist-packages/delayswarm/_core.cpython-*.so >/dev/null 2>&1; then
        pycheck "prefix /usr (DESTDIR): Debian's lib/python3/dist-packages" "$tmp/destdir/usr/lib/python3/dist-packages" \
          "$tmp/destdir/usr/${libdir#"$prefix"/}"
      else
        bad "prefix /usr (DESTDIR): Debian's lib/python3/dist-packages" "$(grep -i python "$tmp/install-usr.log" | head -3)"
      fi
      rm -rf "$tmp/destdir"
    fi
  else
    bad "Python package installed in $site" "$(find "$prefix" -name '_core*.so')"
  fi
fi

# The man page: what it must hold, then rendered.
man1=$prefix/share/man/man1/delayswarm.1
head -5 "$man1" | grep -q '^\.TH DELAYSWARM 1 ' && ok "man page .TH header" || bad "man page .TH header" "$(head -3 "$man1")"
missing=""
mantext=$(<"$man1")
for c in $("$prefix/bin/delayswarm" --help | awk '/^commands:/ {on = 1; next} on && NF == 0 {on = 0} on {print $1}'); do
  [[ $mantext == *$'\n'".SS ${c//-/\\-}"$'\n'* ]] || missing="$missing $c"
  # every long option of the command's --help appears in the man page (hyphens escaped)
  for o in $("$prefix/bin/delayswarm" "$c" --help | grep -o -- '--[a-z0-9-]*' | sort -u); do
    [[ $mantext == *"${o//-/\\-}"* ]] || missing="$missing $c:$o"
  done
done
[ -z "$missing" ] && ok "man page: every command and option" || bad "man page: every command and option" "missing:$missing"
if command -v man >/dev/null; then
  render=$(MANWIDTH=100 LC_ALL=C.UTF-8 man -l "$man1" 2>"$tmp/man.err" | col -b 2>/dev/null)
  warn=$(grep -v '^$' "$tmp/man.err")
elif command -v groff >/dev/null; then
  render=$(LC_ALL=C.UTF-8 groff -man -Tutf8 -ww "$man1" 2>"$tmp/man.err")
  warn=$(grep -v '^$' "$tmp/man.err")
else
  render="" warn="(neither man nor groff: not rendered)"
fi
if [ -n "$render" ] && [ -z "$warn" ] && [[ $render == *"SYNOPSIS"* ]] && [[ $render == *"--agents N"* ]]; then
  ok "man page renders without warnings ($(wc -l <<<"$render") lines)"
elif [ -z "$render" ] && [[ $warn == "(neither"* ]]; then
  ok "man page not rendered $warn"
else
  bad "man page renders" "$(head -c 400 <<<"$warn")"
fi

# The bash completion script.
comp=$prefix/share/bash-completion/completions/delayswarm
res=$(bash -c '
  source "$1" || exit 1
  complete -p delayswarm || exit 1
  COMP_WORDS=(delayswarm sim); COMP_CWORD=1; _delayswarm; echo "1:${COMPREPLY[*]}"
  COMP_WORDS=(delayswarm simulate --hist); COMP_CWORD=2; _delayswarm; echo "2:${COMPREPLY[*]}"
  COMP_WORDS=(delayswarm simulate --history ""); COMP_CWORD=3; _delayswarm; echo "3:${COMPREPLY[*]}"
  COMP_WORDS=(delayswarm simulate -N ""); COMP_CWORD=3; _delayswarm; echo "4:${COMPREPLY[*]}"
  cd "$2" && touch run.h5 && COMP_WORDS=(delayswarm simulate --output ru); COMP_CWORD=3; _delayswarm; echo "5:${COMPREPLY[*]}"
' bash "$comp" "$tmp" 2>&1)
expect="complete -F _delayswarm delayswarm
1:simulate
2:--history
3:constant linear zero wave
4:
5:run.h5"
[ "$res" = "$expect" ] && ok "bash completion: sourced, complete -p, commands, options, choices, files" ||
  bad "bash completion" "got: $res"

echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
