#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# check-deb.sh [BUILD] - the Debian package: builds it with `cpack -G DEB` from BUILD (default
# build/; written to BUILD/package/), checks its control fields (Depends from dpkg-shlibdeps plus
# the cairo driver and ffmpeg, Maintainer and Homepage as configured (no Homepage by default),
# Description) and contents (the copyright file in Debian's machine-readable format, the upstream
# changelog, the man page gzip-compressed with the build's page inside); then, as root
# (CI), installs it with apt-get (which resolves the dependencies from the archive), runs
# /usr/bin/delayswarm --version and a small simulation, compiles and runs an example with
# `pkg-config --cflags --libs delayswarm` (and compiles every example so), builds and runs a tiny
# CMake project with find_package(delayswarm), checks the man page (`man delayswarm` renders the
# compressed page) and completion are found, imports
# the Python package with Debian's /usr/bin/python3 (no PYTHONPATH) from
# /usr/lib/python3/dist-packages and runs a small Swarm (when the build has the Python package,
# DS_PYTHON=ON; the package then also depends on python3 and python3-numpy), and removes it
# again with apt-get purge (also when a check fails), leaving dpkg and /usr as they were. A
# delayswarm package installed before is left alone: the script refuses to run over it.
# About 25 s on 2 cores (cpack about 15 s of it).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=$(cd "${1:-build}" && pwd)
out=$build/package
tmp=$(mktemp -d)
installed=0
cleanup() {
  if [ "$installed" = 1 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq delayswarm >/dev/null
    echo "check-deb: removed the package (apt-get purge)"
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "check-deb: FAIL $*" >&2
  exit 1
}

start=$(date +%s)
rm -rf "$out"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out" >"$tmp/cpack.log" 2>&1 || {
  cat "$tmp/cpack.log" >&2
  fail "cpack -G DEB"
}
deb=$(ls "$out"/delayswarm_*.deb)
echo "check-deb: built $deb ($(stat -c %s "$deb") bytes, installed size $(dpkg-deb -f "$deb" Installed-Size) KiB)"

# The control fields.
depends=$(dpkg-deb -f "$deb" Depends)
for p in libhdf5-103-1 libplplot17 plplot-driver-cairo libcerf1 liblapacke libgomp1 ffmpeg libc6; do
  [[ ", $depends," == *", $p"[\ ,]* ]] || fail "Depends lacks $p: $depends"
done
for field in Maintainer Description Version Architecture; do
  [ -n "$(dpkg-deb -f "$deb" "$field")" ] || fail "empty field $field"
done
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
# Maintainer and Homepage are what the build was configured with: by default the authors without
# an invented address, and no Homepage at all (cmake/install.cmake says why).
[ "$(dpkg-deb -f "$deb" Maintainer)" = "$(cache DS_PACKAGE_MAINTAINER)" ] ||
  fail "Maintainer '$(dpkg-deb -f "$deb" Maintainer)' is not DS_PACKAGE_MAINTAINER '$(cache DS_PACKAGE_MAINTAINER)'"
[ "$(dpkg-deb -f "$deb" Homepage)" = "$(cache DS_PACKAGE_HOMEPAGE)" ] ||
  fail "Homepage '$(dpkg-deb -f "$deb" Homepage)' is not DS_PACKAGE_HOMEPAGE '$(cache DS_PACKAGE_HOMEPAGE)'"
[ "$(dpkg-deb -f "$deb" Version)" = "$(sed -n 's/^CMAKE_PROJECT_VERSION:[A-Z]*=//p' "$build/CMakeCache.txt")" ] ||
  fail "Version is not the project's"
python=0
[ "$(sed -n 's/^DS_PYTHON:[A-Z]*=//p' "$build/CMakeCache.txt")" = ON ] && python=1
if [ "$python" = 1 ]; then
  for p in python3 python3-numpy; do
    [[ ", $depends," == *", $p"[\ ,]* ]] || fail "Depends lacks $p (the Python package): $depends"
  done
fi
dpkg-deb -c "$deb" | awk '{print $6}' >"$tmp/contents"
for f in ./usr/bin/delayswarm ./usr/include/delayswarm.h ./usr/share/man/man1/delayswarm.1.gz \
  ./usr/share/bash-completion/completions/delayswarm ./usr/share/doc/delayswarm/copyright \
  ./usr/share/doc/delayswarm/changelog.gz; do
  grep -qx -- "$f" "$tmp/contents" || fail "the package lacks $f"
done
for f in libdelayswarm.so.0 libdelayswarm.a pkgconfig/delayswarm.pc cmake/delayswarm/delayswarmConfig.cmake; do
  grep -q -- "^./usr/lib/.*$f\$" "$tmp/contents" || fail "the package lacks lib/$f"
done
if [ "$python" = 1 ]; then
  pydir=./usr/lib/python3/dist-packages/delayswarm
  for f in "$pydir/__init__.py" "$pydir/h5md.py" "$pydir/__init__.pyi" "$pydir/py.typed"; do
    grep -qx -- "$f" "$tmp/contents" || fail "the package lacks $f"
  done
  grep -q -- "^$pydir/_core\.cpython-.*\.so\$" "$tmp/contents" || fail "the package lacks $pydir/_core*.so"
fi
! grep -qx -- ./usr/share/man/man1/delayswarm.1 "$tmp/contents" || fail "the man page is also uncompressed"
# The man page: gzip (Debian Policy 12.1) holding the build's page; the copyright file in the
# machine-readable format with the licence; the changelog is this tree's CHANGELOG.md.
member() { dpkg-deb --fsys-tarfile "$deb" | tar -xO "$1"; }
member ./usr/share/man/man1/delayswarm.1.gz | gzip -dc >"$tmp/man1" || fail "the man page is not gzip"
cmp -s "$tmp/man1" "$build/delayswarm.1" || fail "the packaged man page differs from $build/delayswarm.1"
member ./usr/share/doc/delayswarm/changelog.gz | gzip -dc | cmp -s - "$src/CHANGELOG.md" ||
  fail "changelog.gz is not CHANGELOG.md"
member ./usr/share/doc/delayswarm/copyright >"$tmp/copyright"
[ "$(head -1 "$tmp/copyright")" = "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/" ] &&
  grep -qx "License: BSD-3-Clause" "$tmp/copyright" && grep -q "^Copyright: .*the delayswarm authors" "$tmp/copyright" ||
  fail "the copyright file: $(head -3 "$tmp/copyright")"
echo "check-deb: man page gzip-compressed, copyright (BSD-3-Clause) and changelog.gz in place"
echo "check-deb: Depends: $depends"

if [ "$(id -u)" -ne 0 ]; then
  echo "check-deb: not root: the package was built and inspected, not installed ($(($(date +%s) - start)) s)"
  exit 0
fi
if dpkg-query -W -f='${Status}' delayswarm 2>/dev/null | grep -q "install ok installed"; then
  fail "a delayswarm package is installed already; remove it first (apt-get remove delayswarm)"
fi

installed=1
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$deb" >"$tmp/apt.log" 2>&1 || {
  cat "$tmp/apt.log" >&2
  fail "apt-get install $deb"
}
echo "check-deb: installed with apt-get"
[ "$(command -v delayswarm)" = /usr/bin/delayswarm ] || fail "delayswarm on PATH is $(command -v delayswarm)"
ver=$(/usr/bin/delayswarm --version)
[[ $ver == "delayswarm $(dpkg-deb -f "$deb" Version) "* ]] || fail "--version: $ver"
echo "check-deb: $ver"
run=$(cd "$tmp" && /usr/bin/delayswarm simulate -N 10 --sigma 0.1 --t-end 5 --json --quiet --plot fig.png)
[[ $run == *'"final_time":5'* ]] && [ -s "$tmp/fig.png" ] || fail "simulate: $run"
echo "check-deb: simulate -N 10 --t-end 5 --plot fig.png: ok"
unset PKG_CONFIG_PATH
# shellcheck disable=SC2046 # pkg-config's output is a list of flags
cc -std=c11 -Wall -Werror "$src/examples/custom_delays.c" -o "$tmp/custom_delays" \
  $(pkg-config --cflags --libs delayswarm) || fail "an example with pkg-config"
(cd "$tmp" && ./custom_delays >/dev/null) || fail "the example runs"
lib=$(ldd "$tmp/custom_delays" | awk '$1 == "libdelayswarm.so.0" {print $3}')
[ "$(readlink -f "$lib")" = "$(readlink -f /usr/lib/libdelayswarm.so.0)" ] ||
  fail "the example uses '$lib', not the package's /usr/lib/libdelayswarm.so.0"
echo "check-deb: examples/custom_delays.c built with pkg-config ($(pkg-config --libs delayswarm)) and run"
for ex in "$src"/examples/*.c; do # every example compiles against the package
  # shellcheck disable=SC2046
  cc -std=c11 -Wall -Werror "$ex" -o "$tmp/ex" $(pkg-config --cflags --libs delayswarm) ||
    fail "$(basename "$ex") with pkg-config"
done
echo "check-deb: every example of examples/ compiles with pkg-config"
# A tiny CMake project finds the package in /usr (no prefix path given).
mkdir -p "$tmp/cmk"
cat >"$tmp/cmk/CMakeLists.txt" <<'CMK'
cmake_minimum_required(VERSION 3.16)
project(uses_delayswarm C)
find_package(delayswarm REQUIRED)
add_executable(uses main.c)
target_link_libraries(uses PRIVATE delayswarm::delayswarm)
CMK
cat >"$tmp/cmk/main.c" <<'CMK'
#include <delayswarm.h>
#include <stdio.h>
int main(void) {
    ds_params p = ds_params_default();
    p.n = 8;
    ds_swarm *s = NULL;
    if (ds_swarm_create(&p, &s) != DS_OK || ds_swarm_step(s) != DS_OK)
        return 1;
    printf("%s\n", ds_version_string());
    ds_swarm_free(s);
    return 0;
}
CMK
(cmake -S "$tmp/cmk" -B "$tmp/cmk/build" >"$tmp/cmk.log" 2>&1 && cmake --build "$tmp/cmk/build" >>"$tmp/cmk.log" 2>&1) ||
  fail "a CMake project with find_package(delayswarm): $(tail -5 "$tmp/cmk.log")"
ver=$("$tmp/cmk/build/uses") || fail "the CMake project's program"
lib=$(ldd "$tmp/cmk/build/uses" | awk '$1 == "libdelayswarm.so.0" {print $3}')
[ "$(readlink -f "$lib")" = "$(readlink -f /usr/lib/libdelayswarm.so.0)" ] ||
  fail "the CMake project uses '$lib', not the package's /usr/lib/libdelayswarm.so.0"
echo "check-deb: find_package(delayswarm) + delayswarm::delayswarm built and ran ($ver)"
if command -v man >/dev/null; then
  [ "$(man -w delayswarm)" = /usr/share/man/man1/delayswarm.1.gz ] || fail "man -w delayswarm: $(man -w delayswarm)"
  page=$(MANWIDTH=100 LC_ALL=C.UTF-8 MANPAGER=cat man delayswarm 2>&1 | col -b)
  [[ $page == *SYNOPSIS* && $page == *"delayswarm simulate"* ]] || fail "man delayswarm: $(head -c 300 <<<"$page")"
fi
bash -c 'source /usr/share/bash-completion/completions/delayswarm && complete -p delayswarm' >/dev/null ||
  fail "the completion script"
echo "check-deb: man page and completion in place"
if [ "$python" = 1 ]; then
  # Debian's interpreter (python3 on PATH may be another one), nothing from the environment, from
  # an empty folder: the package must come from /usr/lib/python3/dist-packages. Byte code is
  # written (as by any import as root), for the purge check at the end.
  py=$(cd "$tmp" && env -u PYTHONPATH -u PYTHONHOME -u PYTHONDONTWRITEBYTECODE /usr/bin/python3 -c 'import delayswarm; s = delayswarm.Swarm(n=10); s.integrate(5); print(s.summary().state, delayswarm.__file__, delayswarm._core.__file__)' 2>&1) ||
    fail "import delayswarm with /usr/bin/python3: $py"
  read -r state file core <<<"$py"
  [ "$file" = /usr/lib/python3/dist-packages/delayswarm/__init__.py ] || fail "delayswarm imported from $file"
  [[ $state =~ ^(ring|rotating|translating|stationary|unclassified)$ ]] || fail "Swarm(n=10).integrate(5): $py"
  lib=$(ldd "$core" | awk '$1 == "libdelayswarm.so.0" {print $3}')
  [ "$(readlink -f "$lib")" = "$(readlink -f /usr/lib/libdelayswarm.so.0)" ] ||
    fail "the extension uses '$lib', not the package's /usr/lib/libdelayswarm.so.0"
  echo "check-deb: /usr/bin/python3 -c 'import delayswarm; Swarm(n=10).integrate(5)': $state (from $file, $(basename "$core") on $lib)"
fi

# purge, not only remove: dpkg would otherwise keep a "config-files" record of the package.
DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq delayswarm >/dev/null || fail "apt-get purge delayswarm"
installed=0
[ ! -e /usr/bin/delayswarm ] && [ -z "$(dpkg-query -W -f='${Status}' delayswarm 2>/dev/null)" ] ||
  fail "the package is still known to dpkg after apt-get purge"
# The import above wrote __pycache__; the package's prerm removes it with the rest.
[ ! -e /usr/lib/python3/dist-packages/delayswarm ] ||
  fail "/usr/lib/python3/dist-packages/delayswarm is left after apt-get purge: $(ls -A /usr/lib/python3/dist-packages/delayswarm)"
echo "check-deb: removed; passed ($(($(date +%s) - start)) s)"
