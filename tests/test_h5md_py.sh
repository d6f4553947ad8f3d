#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# test_h5md_py.sh - reads a file of the H5MD writer with h5py, an independent reader, and checks
# its layout, shapes and a few values. The file comes from test_h5md (DS_H5MD_KEEP), so that the
# check does not depend on the command line. Skips (exit 0) only when h5py cannot be imported.
set -euo pipefail

# Debian's h5py is built for the system interpreter, not for any python3 earlier on PATH.
PY=/usr/bin/python3
if ! "$PY" -c 'import h5py' 2>/dev/null; then
    echo "SKIP: h5py is not importable by $PY"
    exit 0
fi

build="${DS_BUILD_DIR:-}"
if [ -z "$build" ] && [ -n "${DS_CLI:-}" ]; then
    build="$(dirname "$DS_CLI")"
fi
build="${build:-.}"
bin="$build/test_h5md"
if [ ! -x "$bin" ]; then
    echo "FAIL: $bin not found (build the test_h5md target first)"
    exit 1
fi

dir="$(mktemp -d /tmp/test_h5md_py.XXXXXX)"
trap 'rm -rf "$dir"' EXIT
file="$dir/run.h5"

if ! DS_H5MD_KEEP="$file" "$bin" >"$dir/c.log" 2>&1; then
    cat "$dir/c.log"
    echo "FAIL: test_h5md failed while writing $file"
    exit 1
fi

"$PY" - "$file" <<'EOF'
import math
import sys

import h5py
import numpy as np

path = sys.argv[1]
failed = []


def check(name, cond):
    print(("ok   " if cond else "FAIL ") + name)
    if not cond:
        failed.append(name)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


with h5py.File(path, "r") as f:
    h5md = f["h5md"]
    check("h5md version [1, 0]", list(h5md.attrs["version"]) == [1, 0])
    check("author name present", len(text(h5md["author"].attrs["name"])) > 0)
    check("creator name delayswarm", text(h5md["creator"].attrs["name"]) == "delayswarm")
    check("creator version present", len(text(h5md["creator"].attrs["version"])) > 0)

    box = f["particles/swarm/box"]
    check("box dimension 2", int(box.attrs["dimension"]) == 2)
    check("box boundary none none", [text(b) for b in box.attrs["boundary"]] == ["none", "none"])

    pos = f["particles/swarm/position"]
    n = int(f["parameters"].attrs["n"])
    frames = pos["value"].shape[0]
    check("at least two frames", frames >= 2)
    for el in ("particles/swarm/position", "particles/swarm/velocity"):
        g = f[el]
        check(el + " value shape", g["value"].shape == (frames, n, 2))
        check(el + " value float64", g["value"].dtype == np.float64)
        check(el + " step int64", g["step"].dtype == np.int64 and g["step"].shape == (frames,))
        check(el + " time float64", g["time"].dtype == np.float64 and g["time"].shape == (frames,))
        check(el + " extendible", g["value"].maxshape[0] is None)
    steps = pos["step"][()]
    times = pos["time"][()]
    check("steps increase", bool(np.all(np.diff(steps) > 0)))
    dt = float(f["parameters"].attrs["dt"])
    check("time = step * dt", bool(np.allclose(times, steps * dt, rtol=1e-12, atol=1e-12)))

    shapes = {"center_of_mass": (frames, 2), "center_of_mass_velocity": (frames, 2),
              "mean_distance": (frames,), "polarization": (frames,),
              "angular_momentum": (frames,), "mean_speed": (frames,)}
    for name, shape in shapes.items():
        g = f["observables"][name]
        check("observable %s shape" % name, g["value"].shape == shape)
        check("observable %s step shared" % name, np.array_equal(g["step"][()], steps))

    r = pos["value"][()]
    v = f["particles/swarm/velocity/value"][()]
    com = r.mean(axis=1)
    md = np.linalg.norm(r - com[:, None, :], axis=2).mean(axis=1)
    check("center_of_mass from positions",
          bool(np.allclose(f["observables/center_of_mass/value"][()], com, rtol=1e-12, atol=1e-12)))
    check("mean_distance from positions",
          bool(np.allclose(f["observables/mean_distance/value"][()], md, rtol=1e-12, atol=1e-12)))
    speed = np.linalg.norm(v, axis=2).mean(axis=1)
    check("mean_speed from velocities",
          bool(np.allclose(f["observables/mean_speed/value"][()], speed, rtol=1e-12, atol=1e-12)))

    par = f["parameters"]
    d = par["delays"][()]
    check("delays shape", d.shape == (n, n))
    check("delays symmetric", bool(np.array_equal(d, d.T)))
    check("delays zero diagonal", bool(np.all(np.diag(d) == 0)))
    off = d[~np.eye(n, dtype=bool)]
    check("delay_mean_sample", math.isclose(float(par.attrs["delay_mean_sample"]), off.mean(),
                                            rel_tol=1e-12))
    for key in ("a", "delay_kind", "mu", "sigma", "delay_min", "delay_max", "seed",
                "delay_seed", "box", "history", "window_t1", "window_t2", "threads",
                "format_version", "code_version"):
        check("parameter " + key, key in par.attrs)
    check("seed uint64", par.attrs["seed"].dtype == np.uint64)

    sm = f["summary"].attrs
    check("summary stop_reason", text(sm["stop_reason"]) == "finished")
    check("summary final_time", float(sm["final_time"]) == float(times[-1]))
    check("summary steps", int(sm["steps"]) == int(steps[-1]))

    # Issue 26 item 8: what standard tools need. h5py returns str for every string (it returns
    # bytes for fixed-length ones); the window as used, not -1; compressed chunks of many frames;
    # the time axis as a dimension scale of every value (h5py's dims read HDF5's DS attributes).
    strs = [h5md["creator"].attrs["name"], par.attrs["delay_kind"], par.attrs["code_version"],
            sm["stop_reason"], sm["state"]] + list(box.attrs["boundary"])
    check("strings are str", all(isinstance(x, str) for x in strs))
    check("window in parameters as the summary's",
          float(par.attrs["window_t1"]) == float(sm["window_t1"]) >= 0 and
          float(par.attrs["window_t2"]) == float(sm["window_t2"]) > float(sm["window_t1"]))
    for el in ("particles/swarm/position/value", "particles/swarm/velocity/value",
               "observables/polarization/value"):
        ds = f[el]
        check(el + " shuffle and gzip", ds.compression == "gzip" and ds.shuffle)
        check(el + " time as its dimension scale",
              h5py.h5ds.is_scale(pos["time"].id) and len(ds.dims[0]) == 1 and
              ds.dims[0][0] == pos["time"] and ds.dims[0].label == "frame")
    check("position chunks of many frames", pos["value"].chunks[0] > 1)
    check("position dims labelled", [d.label for d in pos["value"].dims] ==
          ["frame", "particle", "component"])

print("%d failed" % len(failed))
sys.exit(1 if failed else 0)
EOF

# Readers of files written before issue 26 keep working: the same file turned back into the old
# form (no filters, one-frame chunks, h5repack; fixed-length ASCII strings and no scales, h5py)
# is read by the command line's reader (view) and by delayswarm.h5md, whose strings are str.
if command -v h5repack >/dev/null; then
  h5repack -f NONE -l /particles/swarm/position/value,/particles/swarm/velocity/value:CHUNK=1x5x2 \
    "$file" "$dir/old.h5"
  "$PY" - "$dir/old.h5" <<'PYOLD'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    def fix(name, obj):
        for k in list(obj.attrs):
            v = obj.attrs[k]
            if k in ("DIMENSION_LIST", "REFERENCE_LIST", "DIMENSION_LABELS", "CLASS", "NAME"):
                del obj.attrs[k]
            elif isinstance(v, str):
                obj.attrs.create(k, np.bytes_(v.encode()))
            elif isinstance(v, np.ndarray) and v.dtype == object:
                obj.attrs.create(k, np.array([x.encode() for x in v], dtype="S%d" % max(len(x) for x in v)))
    f.visititems(fix)
    fix("/", f)
    assert isinstance(f["parameters"].attrs["delay_kind"], np.bytes_)
    assert f["particles/swarm/position/value"].chunks[0] == 1
    assert f["particles/swarm/position/value"].compression is None
PYOLD
  cli="${DS_CLI:-$build/delayswarm}"
  "$cli" view "$dir/old.h5" --output "$dir/old.html" 2>"$dir/err" &&
    [ -s "$dir/old.html" ] && echo "ok   an old-form file: view reads it" ||
    { echo "FAIL an old-form file: view: $(cat "$dir/err")"; exit 1; }
  if PYTHONPATH="$build/python" "$PY" -c 'import delayswarm' 2>/dev/null; then
    PYTHONPATH="$build/python" "$PY" - "$dir/old.h5" "$file" <<'PYREAD' || exit 1
import sys
import numpy as np
from delayswarm import h5md
old, new = h5md.open(sys.argv[1]), h5md.open(sys.argv[2])
ok = (old.parameters["delay_kind"] == new.parameters["delay_kind"] == "truncated_gaussian"
      and isinstance(old.summary["state"], str) and old.summary["state"] == new.summary["state"]
      and np.array_equal(old.positions[()], new.positions[()]))
print(("ok   " if ok else "FAIL ") + "an old-form file: delayswarm.h5md reads the same values and str")
sys.exit(0 if ok else 1)
PYREAD
  fi
else
  echo "skip the old-form file: no h5repack (Debian: hdf5-tools)"
fi
