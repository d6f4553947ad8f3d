# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm.h5md.open on a trajectory of the command line, against Swarm and --final."""
import numpy as np
import pytest

import delayswarm as ds
from conftest import read_final

h5py = pytest.importorskip("h5py")
from delayswarm import h5md  # noqa: E402


def test_reads_the_cli_trajectory(cli, tmp_path):
    path, final = tmp_path / "run.h5", tmp_path / "final.csv"
    cli("simulate", "-N", 10, "--sigma", 0.2, "--t-end", 2, "--every", 20, "--output", path,
        "--final", final, "--quiet")
    s = ds.Swarm(n=10, sigma=0.2)
    with h5md.open(path) as tr:
        assert tr.n == 10 and tr.frames == 11 and tr.dt == 0.01
        assert list(tr.step) == list(range(0, 201, 20)) and tr.time[-1] == 2.0
        assert tr.parameters["sigma"] == 0.2 and tr.parameters["delay_kind"] == "truncated_gaussian"
        assert np.array_equal(tr.delays, s.delays)
        assert np.array_equal(tr.positions[0], s.positions)
        s.integrate(2)
        assert np.array_equal(tr.positions[-1], s.positions)  # every bit
        assert np.array_equal(tr.velocities[-1], s.velocities)
        assert np.array_equal(tr.initial(), np.array(read_final(final)))
        assert tr.summary["state"] == s.summary().state
        assert tr.summary["stop_reason"] == "finished"
        obs = tr.observables
        assert obs["mean_distance"].shape == (11,) and obs["center_of_mass"].shape == (11, 2)
        assert obs["mean_distance"][-1] == s.observe().mean_distance


def test_refuses_other_files(tmp_path):
    p = tmp_path / "other.h5"
    with h5py.File(p, "w") as f:
        f["x"] = 1
    with pytest.raises(ValueError, match="not an H5MD"):
        h5md.open(p)
    with pytest.raises(OSError):
        h5md.open(tmp_path / "missing.h5")
