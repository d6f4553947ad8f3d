# SPDX-License-Identifier: BSD-3-Clause
"""Reading and writing trajectories in the layout of ``delayswarm simulate --output FILE.h5``
(H5MD 1.0) through h5py: ``open`` reads one (of the command line, the C library or ``write``),
``write`` writes frames from Python (``Swarm.run``'s) that the command line reads back
(``delayswarm view``, ``movie --from``).

    from delayswarm import h5md
    with h5md.open("out/fig1.h5") as tr:
        r = tr.positions[-1]              # the last frame, N x 2
        print(tr.parameters["sigma"], tr.summary["state"], tr.time[-1])

The layout (README.md, "HDF5 layout (H5MD 1.0)"): /particles/swarm/{position,velocity}/{value,step,time} (frames x N
x 2), /observables/<name>/{value,step,time} (center_of_mass, center_of_mass_velocity,
mean_distance, polarization, angular_momentum, mean_speed), /parameters (attributes: every row
of the parameter table, and the dataset delays, N x N) and /summary (attributes).
"""

from __future__ import annotations

import builtins
from typing import Any, Dict, Optional

import numpy as np
import numpy.typing as npt

__all__ = ["open", "write", "Trajectory"]


def _text(v: Any) -> Any:
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    if isinstance(v, np.generic):
        return v.item()
    return v


class Trajectory:
    """An open H5MD file. positions and velocities are h5py datasets (frames x N x 2, read on
    indexing: ``tr.positions[-1]``, ``tr.positions[:, 0, :]``); step and time are arrays."""

    def __init__(self, path: str) -> None:
        try:
            import h5py  # type: ignore[import]
        except ImportError as e:  # pragma: no cover - h5py is a Debian package here
            raise ImportError("delayswarm.h5md needs h5py (Debian: python3-h5py)") from e
        self._f = h5py.File(path, "r")
        try:
            f = self._f
            if "h5md" not in f or "particles/swarm/position" not in f:
                raise ValueError(f"{path}: not an H5MD trajectory of delayswarm")
            pos = f["particles/swarm/position"]
            self.positions = pos["value"]
            self.velocities = f["particles/swarm/velocity/value"]
            self.step: npt.NDArray[np.int64] = pos["step"][()]
            self.time: npt.NDArray[np.float64] = pos["time"][()]
            par = f["parameters"]
            #: the resolved parameters (attributes of /parameters)
            self.parameters: Dict[str, Any] = {k: _text(v) for k, v in par.attrs.items()}
            #: tau_ij, N x N
            self.delays: Optional[npt.NDArray[np.float64]] = par["delays"][()] if "delays" in par else None
            #: /summary attributes (state, mean_distance, stop_reason, final_time, ...)
            self.summary: Dict[str, Any] = (
                {k: _text(v) for k, v in f["summary"].attrs.items()} if "summary" in f else {}
            )
            self.n: int = int(self.parameters["n"])
            self.dt: float = float(self.parameters["dt"])
        except Exception:
            self._f.close()
            raise

    @property
    def frames(self) -> int:
        return int(self.positions.shape[0])

    @property
    def observables(self) -> Dict[str, npt.NDArray[np.float64]]:
        """Every /observables series by name (values only; they share step and time)."""
        g = self._f["observables"]
        return {name: g[name]["value"][()] for name in g}

    def initial(self, frame: int = -1) -> npt.NDArray[np.float64]:
        """Frame's state as an N x 4 array (x, y, vx, vy), for Swarm(initial=...)."""
        return np.concatenate([self.positions[frame], self.velocities[frame]], axis=1)

    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> "Trajectory":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<delayswarm.h5md.Trajectory n={self.n} frames={self.frames}>"


def open(path: str) -> Trajectory:  # noqa: A001 - the module's reader, like h5py.File
    """Opens an H5MD trajectory of ``delayswarm simulate --output`` (read-only)."""
    return Trajectory(builtins.str(path))


def _observables(
    r: npt.NDArray[np.float64], v: npt.NDArray[np.float64]
) -> Dict[str, npt.NDArray[np.float64]]:
    """The observables of each frame as ds_swarm_observe defines them (frames x N x 2 arrays)."""
    com, cv = r.mean(axis=1), v.mean(axis=1)
    d, u = r - com[:, None, :], v - cv[:, None, :]
    sp = np.hypot(v[..., 0], v[..., 1])
    safe = np.where(sp > 0, sp, 1.0)
    head = np.where((sp > 0)[..., None], v / safe[..., None], 0.0)
    return {
        "center_of_mass": com,
        "center_of_mass_velocity": cv,
        "mean_distance": np.hypot(d[..., 0], d[..., 1]).mean(axis=1),
        "polarization": np.hypot(head[..., 0].sum(axis=1), head[..., 1].sum(axis=1)) / r.shape[1],
        "angular_momentum": (d[..., 0] * u[..., 1] - d[..., 1] * u[..., 0]).mean(axis=1),
        "mean_speed": sp.mean(axis=1),
    }


def write(
    path: str,
    t: Any,
    positions: Any,
    velocities: Any,
    parameters: Optional[Dict[str, Any]] = None,
    delays: Any = None,
    summary: Optional[Dict[str, Any]] = None,
) -> None:
    """Writes frames (times t, F; positions and velocities, F x N x 2) as an H5MD trajectory in
    the command line's layout: /h5md, /particles/swarm/{position,velocity}/{step,time,value}
    (shuffle + gzip, time the dimension scale of the frames axis), /observables computed from
    the frames as the library defines them, /parameters (the given dict as attributes, with
    ``dt`` the steps are round(t / dt); ``delays`` N x N as a dataset) and /summary.
    ``write(path, *swarm.run(times), swarm.params, swarm.delays)`` stores a Python run.
    Written under path + ".tmp" and renamed when complete."""
    import os

    import h5py

    from . import version

    tt = np.ascontiguousarray(t, dtype=np.float64).ravel()
    r = np.ascontiguousarray(positions, dtype=np.float64)
    v = np.ascontiguousarray(velocities, dtype=np.float64)
    if r.ndim != 3 or r.shape[2] != 2 or v.shape != r.shape or tt.shape != (r.shape[0],):
        raise ValueError("positions and velocities: F x N x 2 each, t: F times")
    if tt.size > 1 and not np.all(np.diff(tt) > 0):
        raise ValueError("t: the times must increase")
    par = dict(parameters or {})
    dt = float(par["dt"]) if "dt" in par else None
    step = np.rint(tt / dt).astype(np.int64) if dt else np.arange(tt.size, dtype=np.int64)
    frames, n = r.shape[0], r.shape[1]
    chunk = (max(1, min(1024, (256 << 10) // max(1, n * 16))), n, 2)
    tmp = builtins.str(path) + ".tmp"
    try:
        with h5py.File(tmp, "w", libver=("earliest", "v108")) as f:
            h = f.create_group("h5md")
            h.attrs["version"] = np.array([1, 0], dtype=np.int32)
            h.create_group("author").attrs["name"] = os.environ.get("USER") or "delayswarm user"
            c = h.create_group("creator")
            c.attrs["name"], c.attrs["version"] = "delayswarm", version
            sw = f.create_group("particles/swarm")
            sw.create_group("box").attrs.update({"dimension": np.int32(2),
                                                  "boundary": ["none", "none"]})
            pos = sw.create_group("position")
            series = dict(maxshape=(None,), chunks=(64,), shuffle=True, compression="gzip",
                          compression_opts=1)
            pos.create_dataset("step", data=step, **series)
            time = pos.create_dataset("time", data=tt, **series)
            time.make_scale("time")
            values = []
            for name, data in (("position", r), ("velocity", v)):
                g = pos if name == "position" else sw.create_group("velocity")
                if name == "velocity":
                    g["step"], g["time"] = pos["step"], time
                values.append(g.create_dataset(
                    "value", data=data, maxshape=(None, n, 2), chunks=chunk, shuffle=True,
                    compression="gzip", compression_opts=1))
            obs = f.create_group("observables")
            for name, data in _observables(r, v).items():
                g = obs.create_group(name)
                g["step"], g["time"] = pos["step"], time
                shape = (None,) + data.shape[1:]
                values.append(g.create_dataset(
                    "value", data=data, maxshape=shape, chunks=(64,) + data.shape[1:],
                    shuffle=True, compression="gzip", compression_opts=1))
            labels = {1: ("frame",), 2: ("frame", "component"),
                      3: ("frame", "particle", "component")}
            for ds in values:
                ds.dims[0].attach_scale(time)
                for k, lab in enumerate(labels[ds.ndim]):
                    ds.dims[k].label = lab
            pg = f.create_group("parameters")
            for key, x in par.items():  # numbers and names; None and arrays are not parameters
                if isinstance(x, bool):
                    pg.attrs[key] = np.int32(x)
                elif isinstance(x, (int, float, builtins.str, np.generic)):
                    pg.attrs[key] = x
            pg.attrs["format_version"] = np.int32(1)
            pg.attrs["code_version"] = version
            if delays is not None:
                pg.create_dataset("delays", data=np.asarray(delays, dtype=np.float64))
            sm = f.create_group("summary")
            sm.attrs.update({"stop_reason": "finished", "final_time": float(tt[-1]) if frames
                             else 0.0, "steps": np.uint64(step[-1] if frames else 0),
                             "frames": np.uint64(frames)})
            for key, x in (summary or {}).items():
                sm.attrs[key] = x
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
