"""Reading a trajectory of ``delayswarm simulate --output FILE.h5`` (H5MD 1.0) through h5py.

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
from typing import Any, Dict

import numpy as np

__all__ = ["open", "Trajectory"]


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
            import h5py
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
            self.step: np.ndarray = pos["step"][()]
            self.time: np.ndarray = pos["time"][()]
            par = f["parameters"]
            #: the resolved parameters (attributes of /parameters)
            self.parameters: Dict[str, Any] = {k: _text(v) for k, v in par.attrs.items()}
            #: tau_ij, N x N
            self.delays: np.ndarray = par["delays"][()] if "delays" in par else None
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
    def observables(self) -> Dict[str, np.ndarray]:
        """Every /observables series by name (values only; they share step and time)."""
        g = self._f["observables"]
        return {name: g[name]["value"][()] for name in g}

    def initial(self, frame: int = -1) -> np.ndarray:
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
