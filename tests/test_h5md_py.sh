#!/usr/bin/env bash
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

print("%d failed" % len(failed))
sys.exit(1 if failed else 0)
EOF
