#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# setup.sh - the two commands of the README: install what is missing (Debian packages), build,
# then run the main job (`./setup.sh run`) or every test (`./setup.sh test`).
#
#   ./setup.sh run     install, build, run the main job (writes out/)
#   ./setup.sh test    install, build, run the whole test suite (ctest)
#   ./setup.sh build   install and build only
#   ./setup.sh deps [PKG...]  install the packages above plus extra ones (CI: clang-format valgrind)
set -euo pipefail
cd "$(dirname "$0")"

# Debian 12 packages the build, the tests and the figures need (dpkg-dev: dpkg-shlibdeps, with
# which `cpack -G DEB` computes the package's dependencies; groff-base: the man page test renders;
# jupyter-nbconvert python3-ipykernel: tests/notebook.sh executes examples/notebook.ipynb;
# poppler-utils: pdffonts, with which tests/test_figures_layout.c checks the PDF fonts are embedded;
# python3-venv python3-pip python3-setuptools python3-wheel: tests/pip_install.sh, pip's build;
# python3-sphinx python3-breathe doxygen python3-myst-parser: the documentation site, docs/site/;
# mypy: python/tests/test_adopt.py checks the package's stubs with mypy --strict).
PACKAGES=(build-essential cmake pkg-config dpkg-dev groff-base libhdf5-dev hdf5-tools librandom123-dev
  libplplot-dev plplot-driver-cairo libcerf-dev liblapacke-dev libopenmpi-dev openmpi-bin
  ffmpeg libpng-dev python3 python3-numpy python3-h5py python3-matplotlib python3-dev
  python3-pytest jupyter-nbconvert python3-ipykernel poppler-utils
  python3-venv python3-pip python3-setuptools python3-wheel
  python3-sphinx python3-breathe doxygen python3-myst-parser mypy)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$(nproc)"
}

case "${1:-run}" in
  run)
    install_missing
    build
    # The main job: the paper's results in one command, quick scale (at most ~3 minutes).
    ./build/delayswarm paper --quick --out out/
    echo "setup: open out/index.html (every figure, the movie, the paper's results next to ours)" >&2
    ;;
  test)
    # The report test opens the generated page in Debian's headless Chromium.
    install_missing chromium
    build
    ctest --test-dir build --output-on-failure -j"$(nproc)"
    ;;
  build)
    install_missing
    build
    ;;
  deps)
    # Extra packages for development and CI (e.g. clang-format valgrind), with the above.
    shift
    install_missing "$@"
    ;;
  *)
    echo "usage: ./setup.sh [run|test|build]" >&2
    exit 2
    ;;
esac
