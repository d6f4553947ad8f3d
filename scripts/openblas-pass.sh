#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# openblas-pass.sh [BUILD] - the tests whose results come from LAPACK's eigen-solver (the
# stability roots and map, the figures and the mean field that use them, the golden outputs), run
# again with OpenBLAS as the BLAS and LAPACK (issue 26, item 6; docs/testing.md, "Bit-exact or
# within a tolerance"). CI's last lane (.ci/run) after the reference LAPACK's pass of ctest.
#
# OpenBLAS is selected for these processes only: LD_LIBRARY_PATH puts its directory (with its own
# liblapack.so.3 and libblas.so.3) before the system's alternatives, and ldd must show both
# resolved there, so nothing of the machine changes. The directory is DS_OPENBLAS_DIR, else
# that of Debian's libopenblas0-pthread (or libopenblas0-openmp, libopenblas0-serial):
# /usr/lib/x86_64-linux-gnu/openblas-pthread. Without OpenBLAS the script exits 1 saying so
# (`./setup.sh deps libopenblas0-pthread` installs it; without installing it:
# `apt-get download libopenblas0-pthread && dpkg-deb -x libopenblas0-pthread_*.deb DIR`, then
# DS_OPENBLAS_DIR=DIR/usr/lib/x86_64-linux-gnu/openblas-pthread).
#
#   scripts/openblas-pass.sh build          the pass (about 1 minute on 2 cores)
#   scripts/openblas-pass.sh --reference-alternatives
#                                           as root, after installing OpenBLAS: point the system's
#                                           liblapack.so.3 and libblas.so.3 alternatives back at
#                                           the reference LAPACK (installing OpenBLAS switches
#                                           them, in auto mode, to itself), so that every other
#                                           step of CI runs on the reference one
set -euo pipefail
cd "$(dirname "$0")/.."
multiarch=$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
libdir=/usr/lib/$multiarch

if [ "${1:-}" = --reference-alternatives ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  for pair in lapack/liblapack.so.3 blas/libblas.so.3; do
    lib=${pair#*/}
    name=$lib-$multiarch
    ref=$libdir/$pair # the reference implementation's, e.g. .../lapack/liblapack.so.3
    if [ -e "$ref" ] && update-alternatives --query "$name" >/dev/null 2>&1; then
      cur=$(readlink -f "$libdir/$lib")
      if [ "$cur" != "$(readlink -f "$ref")" ]; then
        $sudo update-alternatives --set "$name" "$ref" >/dev/null
        echo "openblas-pass: $name set back to the reference $ref (was $cur)"
      fi
    fi
  done
  exit 0
fi

build=$(cd "${1:-build}" && pwd)
dir=${DS_OPENBLAS_DIR:-}
if [ -z "$dir" ]; then
  for v in pthread openmp serial; do
    [ -e "$libdir/openblas-$v/liblapack.so.3" ] && dir=$libdir/openblas-$v && break
  done
fi
if [ -z "$dir" ] || [ ! -e "$dir/liblapack.so.3" ] || [ ! -e "$dir/libblas.so.3" ]; then
  echo "openblas-pass: no OpenBLAS found (./setup.sh deps libopenblas0-pthread, or DS_OPENBLAS_DIR)" >&2
  exit 1
fi
dir=$(cd "$dir" && pwd)
export LD_LIBRARY_PATH=$dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
# Both libraries must come from that directory, in the library and in the CLI.
for bin in "$build/test_stability" "$build/delayswarm"; do
  for lib in liblapack.so.3 libblas.so.3; do
    got=$(ldd "$bin" | awk -v l="$lib" '$1 == l {print $3}')
    [ "$(dirname "$(readlink -f "$got")")" = "$(readlink -f "$dir")" ] || {
      echo "openblas-pass: $(basename "$bin") resolves $lib to '$got', not $dir" >&2
      exit 1
    }
  done
done
echo "openblas-pass: LAPACK and BLAS from $dir ($(basename "$(readlink -f "$dir/libopenblas.so.0" 2>/dev/null || echo libopenblas)"))"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" \
  -R '^(test_stability|test_stability_map|test_meanfield|test_figures_analysis|cli_analysis|golden_outputs)$'
