#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# pip_install.sh - the pip path of docs/pip.md, as a user types it, in a fresh virtual environment:
#   /usr/bin/python3 -m venv --system-site-packages VENV      (NumPy from Debian)
#   VENV/bin/python -m pip install --no-build-isolation .     (offline: no index, no config)
# from a copy of the files the build reads (so that the test never writes into the source tree),
# then, from an empty folder: the package imports from the environment, a small Swarm runs (and
# gives the same bits as the CMake build's package when the build has one), the version and
# metadata (numpy required, the pandas and h5md extras) are the project's, the stubs and py.typed
# are installed; `pip uninstall -y delayswarm` then leaves nothing of it in site-packages.
# Exit 77 (skipped) in a sanitizer build: the pip build does not use the CMake build, so the
# Release build's run (./setup.sh test) covers it, and the sanitizer runs need not repeat it.
set -u
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
BUILD=${DS_BUILD_DIR:-$SRC/build}
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" 2>/dev/null | head -1; }
if [ "$(cache DS_SANITIZE)" = ON ] || [[ "$(cache CMAKE_C_FLAGS)" == *-fsanitize* ]]; then
  echo "SKIP: $BUILD is a sanitizer build; the pip install is tested in the Release build"
  exit 77
fi
# tmp, ok, bad and finish (the summary, whose status is the script's) as in the CLI tests.
# shellcheck source=tests/cli_lib.bash
source "$SRC/tests/cli_lib.bash"
# Debian's interpreter: its NumPy is built for it, not for a python3 earlier on PATH.
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)

mkdir -p "$tmp/tree/docs"
cp -r "$SRC"/{pyproject.toml,setup.py,setup.cfg,CMakeLists.txt,LICENSE,include,src,python} "$tmp/tree/"
cp "$SRC/docs/pip.md" "$tmp/tree/docs/"
rm -rf "$tmp/tree/build-pip"
version=$(sed -n 's/^project(delayswarm VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")

if "$py" -m venv --system-site-packages "$tmp/venv" >"$tmp/venv.log" 2>&1; then
  ok "venv --system-site-packages"
else
  bad "venv" "$(tail -3 "$tmp/venv.log")"
  finish
  exit
fi
vpy=$tmp/venv/bin/python
start=$(date +%s)
# Offline for certain: no package index and none of this machine's pip configuration.
if (cd "$tmp/tree" && PIP_NO_INDEX=1 PIP_CONFIG_FILE=/dev/null PIP_DISABLE_PIP_VERSION_CHECK=1 \
  "$vpy" -m pip install --no-build-isolation . >"$tmp/pip.log" 2>&1); then
  ok "pip install --no-build-isolation . ($(($(date +%s) - start)) s)"
else
  bad "pip install --no-build-isolation ." "$(tail -20 "$tmp/pip.log")"
  finish
  exit
fi
site=$("$vpy" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')

# From an empty folder, with nothing from the environment: the package must come from the venv.
mkdir "$tmp/empty"
check=$(
  cd "$tmp/empty" && env -u PYTHONPATH -u PYTHONHOME "$vpy" - "$site" <<'PY' 2>&1
import importlib.metadata as md, os, sys
import numpy as np
import delayswarm as ds
site = sys.argv[1]
assert ds.__file__ == os.path.join(site, "delayswarm", "__init__.py"), ds.__file__
s = ds.Swarm(n=10, sigma=0.1)
s.integrate(5)
state = s.summary().state
assert state in ds.STATES, state
meta = md.metadata("delayswarm")
req = sorted(meta.get_all("Requires-Dist"))
assert req == ["h5py ; extra == 'h5md'", "numpy", "pandas ; extra == 'pandas'"], req
assert sorted(meta.get_all("Provides-Extra")) == ["h5md", "pandas"], meta.get_all("Provides-Extra")
assert meta["License"] == "BSD-3-Clause", meta["License"]
files = {str(f) for f in md.files("delayswarm")}
for f in ("delayswarm/__init__.pyi", "delayswarm/py.typed", "delayswarm/h5md.py"):
    assert f in files, f
np.save("positions.npy", s.positions)
print(md.version("delayswarm"), ds.version, state)
PY
)
read -r mdver modver state <<<"$(tail -1 <<<"$check")"
if [ "$mdver" = "$version" ] && [ "$modver" = "$version" ]; then
  ok "import from the venv, Swarm(n=10).integrate(5): $state; importlib.metadata.version = $mdver; metadata, stubs, py.typed"
else
  bad "import and run" "$check"
fi

# The same bits as the CMake build's package (the same sources and floating-point flags).
if [ -d "$BUILD/python/delayswarm" ] && [ -s "$tmp/empty/positions.npy" ]; then
  same=$(cd "$tmp/empty" && PYTHONPATH=$BUILD/python "$py" -c '
import numpy as np, delayswarm as ds
s = ds.Swarm(n=10, sigma=0.1); s.integrate(5)
print(np.array_equal(np.load("positions.npy"), s.positions) and s.positions.tobytes() == np.load("positions.npy").tobytes())' 2>&1)
  [ "$same" = True ] && ok "positions bit-identical to the CMake build's package" || bad "bits against the CMake build" "$same"
fi

if PIP_CONFIG_FILE=/dev/null "$vpy" -m pip uninstall -y delayswarm >"$tmp/uninstall.log" 2>&1; then
  ok "pip uninstall -y delayswarm"
else
  bad "pip uninstall" "$(tail -5 "$tmp/uninstall.log")"
fi
left=$(find "$site" -iname '*delayswarm*' | sed "s|$site/||")
[ -z "$left" ] && ok "nothing of delayswarm left in site-packages" || bad "uninstall left files" "$left"
gone=$(cd "$tmp/empty" && "$vpy" -c 'import delayswarm' 2>&1)
[[ $gone == *ModuleNotFoundError* ]] && ok "import fails after the uninstall" || bad "import after uninstall" "$gone"
finish
