#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# notebook.sh - executes examples/notebook.ipynb (a copy, in a temporary folder) with
# `jupyter nbconvert --to notebook --execute` against the build tree's Python package
# (PYTHONPATH=BUILD/python), then checks the executed notebook and what it wrote: every code cell
# ran, no cell has an error output, the printed states are "rotating" for delay seed 1 and "ring"
# for delay seed 3 (Fig. 1), the P(ring | sigma) table is there (Fig. 2), and fig1.png and
# fig2.png exist in DS_NOTEBOOK_OUT, are PNGs of nonzero size, not blank (grey-level variance
# > 50) and are the images shown inline. About 10 s on 2 cores.
# DS_NOTEBOOK=FILE checks another notebook (used to see the test fail on a broken one).
# Exit 77 (ctest: skipped) when the build has no Python package (-DDS_PYTHON=OFF) or is a
# sanitizer build; a missing jupyter is a failure.
set -u
BUILD=${DS_BUILD_DIR:-build}
BUILD=$(cd "$BUILD" && pwd)
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
NB=${DS_NOTEBOOK:-$SRC/examples/notebook.ipynb}
# Debian's NumPy, matplotlib and ipykernel are built for the system interpreter.
PY=/usr/bin/python3

cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
if [ "$(cache DS_PYTHON)" != ON ]; then
  echo "SKIP: $BUILD is configured without the Python package (DS_PYTHON is not ON)"
  exit 77
fi
# An instrumented extension cannot be loaded into Debian's uninstrumented interpreter
# (scripts/clang-sanitize.sh sets -fsanitize in the flags without DS_SANITIZE).
if [ "$(cache DS_SANITIZE)" = ON ] || [[ "$(cache CMAKE_C_FLAGS) $(cache CMAKE_SHARED_LINKER_FLAGS)" == *-fsanitize* ]]; then
  echo "SKIP: $BUILD is a sanitizer build: its Python extension cannot be loaded by $PY"
  exit 77
fi
if ! ls "$BUILD"/python/delayswarm/_core*.so >/dev/null 2>&1; then
  echo "FAIL: $BUILD/python/delayswarm has no _core extension (build the project first)"
  exit 1
fi
if ! command -v jupyter >/dev/null || ! jupyter nbconvert --version >/dev/null 2>&1 ||
  ! "$PY" -c 'import ipykernel, matplotlib' 2>/dev/null; then
  echo "FAIL: jupyter nbconvert with Python's ipykernel and matplotlib is needed" \
    "(Debian: jupyter-nbconvert python3-ipykernel python3-matplotlib; ./setup.sh test installs it)"
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$NB" "$tmp/notebook.ipynb"
start=$(date +%s)
# PYDEVD_DISABLE_FILE_VALIDATION: ipykernel's debugger would warn about frozen modules on stderr;
# no MPLBACKEND from outside: the kernel's inline backend shows the figures.
if ! (cd "$tmp" && env -u MPLBACKEND PYTHONPATH="$BUILD/python" PYTHONDONTWRITEBYTECODE=1 \
  DS_NOTEBOOK_OUT="$tmp/figs" PYDEVD_DISABLE_FILE_VALIDATION=1 jupyter nbconvert --to notebook --execute \
  --ExecutePreprocessor.timeout=300 --ExecutePreprocessor.kernel_name=python3 \
  --output executed.ipynb notebook.ipynb) >"$tmp/nbconvert.log" 2>&1; then
  tail -40 "$tmp/nbconvert.log"
  echo "FAIL: jupyter nbconvert --execute $NB"
  exit 1
fi
echo "ok   jupyter nbconvert --execute ($(($(date +%s) - start)) s)"

"$PY" - "$tmp/executed.ipynb" "$tmp/figs" <<'EOF'
import base64
import io
import json
import os
import re
import sys

import matplotlib.image as mpimg
import numpy as np

path, figs = sys.argv[1], sys.argv[2]
fails = []


def check(cond, what, why=""):
    print(("ok   " if cond else "FAIL ") + what + ("" if cond else ": " + why))
    if not cond:
        fails.append(what)


with open(path, encoding="utf-8") as f:
    nb = json.load(f)
check(nb.get("nbformat") == 4, "nbformat 4", str(nb.get("nbformat")))
code = [c for c in nb["cells"] if c["cell_type"] == "code"]
unrun = [i for i, c in enumerate(code) if c.get("execution_count") is None]
check(code and not unrun, f"every code cell ran ({len(code)})", f"cells not run: {unrun}")
errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
check(not errors, "no error outputs",
      "; ".join(f"{o.get('ename')}: {o.get('evalue')}" for o in errors))
stderr = "".join("".join(o.get("text", "")) for c in code for o in c.get("outputs", [])
                 if o.get("output_type") == "stream" and o.get("name") == "stderr")
check("Traceback" not in stderr, "no traceback on stderr", stderr[-300:])
text = "".join("".join(o.get("text", "")) for c in code for o in c.get("outputs", [])
               if o.get("output_type") == "stream" and o.get("name") == "stdout")

states = dict(re.findall(r"^delay seed (\d+): state (\w+)", text, re.M))
check(states.get("1") == "rotating", "Fig. 1: delay seed 1 ends rotating", f"printed {states}")
check(states.get("3") == "ring", "Fig. 1: delay seed 3 ends in the ring", f"printed {states}")
rows = re.findall(r"^ *(\d\.\d{3}) +(\d+)/(\d+) +(\d\.\d\d) +\[(\d\.\d\d), (\d\.\d\d)\]", text, re.M)
ok_rows = len(rows) >= 7 and all(float(lo) <= float(p) <= float(hi) for _, _, _, p, lo, hi in rows)
check(ok_rows, f"Fig. 2: a P(ring | sigma) row with its Wilson interval per sigma ({len(rows)})",
      text[-600:])
if rows:
    first, last = rows[0], rows[-1]
    check(first[0] == "0.000" and last[0] == "0.300" and float(first[3]) < float(last[3]),
          f"Fig. 2: sigma from 0 to 0.3, P(ring) {first[3]} -> {last[3]}", f"{first} {last}")

inline = [o["data"]["image/png"] for c in code for o in c.get("outputs", [])
          if o.get("output_type") == "display_data" and "image/png" in o.get("data", {})]
check(len(inline) == 2, "two figures shown inline", f"{len(inline)}")
for name in ("fig1.png", "fig2.png"):
    f = os.path.join(figs, name)
    if not os.path.isfile(f):
        check(False, name, f"not written into {figs}")
        continue
    data = open(f, "rb").read()
    if not (len(data) > 0 and data[:8] == b"\x89PNG\r\n\x1a\n"):
        check(False, name, f"not a PNG ({len(data)} bytes)")
        continue
    img = mpimg.imread(io.BytesIO(data), format="png")
    rgb = img[..., :3] if img.ndim == 3 else img[..., None]
    grey = 255.0 * (rgb.mean(axis=2) if rgb.shape[2] > 1 else rgb[..., 0])
    var = float(np.var(grey))
    check(var > 50, f"{name}: PNG {img.shape[1]}x{img.shape[0]}, {len(data)} bytes, "
          f"grey-level variance {var:.0f}", f"variance {var:.1f} (blank?)")
print(f"notebook: {len(fails)} failed")
sys.exit(1 if fails else 0)
EOF
