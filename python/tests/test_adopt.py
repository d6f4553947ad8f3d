# SPDX-License-Identifier: BSD-3-Clause
"""The package as a researcher adopts it (issue 26 item 3): Swarm.run(t_eval), progress in
integrate() and sweep(), did-you-mean for keywords, state names in sweep results, delayswarm.h5md
imported with the package (and its writer), dir() without the imported modules, and the stubs
under mypy --strict."""
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import delayswarm as ds


def test_run_t_eval_equals_integrate_to_each_time():
    times = [0.0, 0.5, 1.25, 3.0]
    fr = ds.Swarm(n=12, sigma=0.3).run(times)
    assert fr.positions.shape == (4, 12, 2) and fr.velocities.shape == (4, 12, 2)
    assert np.array_equal(fr.t, times)  # on the step grid of dt = 0.01 (within one step of each)
    for k, t in enumerate(times):
        s = ds.Swarm(n=12, sigma=0.3)
        if t > 0:
            s.integrate(t)
        assert np.array_equal(fr.positions[k], s.positions)
        assert np.array_equal(fr.velocities[k], s.velocities)


def test_run_refuses_times_that_go_back():
    s = ds.Swarm(n=5)
    with pytest.raises(ds.ParameterError, match="t_eval") as e:
        s.run([1.0, 0.5])
    assert e.value.field == "t_eval"
    s.integrate(2.0)
    with pytest.raises(ds.ParameterError):
        s.run([1.0])


def test_integrate_progress_keeps_the_bits():
    seen = []
    a = ds.Swarm(n=15, sigma=0.2)
    a.integrate(4.0, progress=lambda t, total: seen.append((t, total)))
    b = ds.Swarm(n=15, sigma=0.2)
    b.integrate(4.0)
    assert np.array_equal(a.positions, b.positions) and a.steps == b.steps
    assert len(seen) == 100 and seen[-1] == (4.0, 4.0)
    assert all(x[0] <= y[0] for x, y in zip(seen, seen[1:]))


def test_sweep_names_and_progress():
    calls = []
    r = ds.sweep(sigma=[0.1, 0.3], realizations=6, n=8, t_end=5,
                 progress=lambda done, total: calls.append((done, total)))
    assert list(r["state_name"]) == [ds.STATES[k] for k in r["state"]]
    assert list(r["stop_reason_name"]) == [ds.STOP_REASONS[k] for k in r["stop_reason"]]
    assert calls and calls[-1] == (12, 12)
    assert all(x[0] <= y[0] for x, y in zip(calls, calls[1:]))
    plain = ds.sweep(sigma=[0.1, 0.3], realizations=6, n=8, t_end=5)
    for f in plain.dtype.names:
        if f != "wall_time":
            assert np.array_equal(plain[f], r[f]), f


def test_sweep_progress_exception_stops_it():
    def stop(done, total):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        ds.sweep(sigma=[0.1, 0.2], realizations=40, n=20, t_end=50, progress=stop)


def test_did_you_mean():
    with pytest.raises(TypeError, match="did you mean 'sigma'"):
        ds.Swarm(n=5, sigam=0.1)
    with pytest.raises(TypeError, match="did you mean 'delay_seed'"):
        ds.Swarm(n=5, delay_sed=3)
    with pytest.raises(TypeError, match="did you mean 'realizations'"):
        ds.sweep(sigma=[0.1], realizations=2, n=5, t_end=1, relizations=3)
    with pytest.raises(TypeError) as e:
        ds.Swarm(n=5, qqqzzz=1)
    assert "did you mean" not in str(e.value)


def test_import_exposes_h5md_and_dir_is_the_api():
    assert ds.h5md.open is not None and ds.h5md.write is not None
    names = dir(ds)
    for gone in ("np", "math", "typing", "dataclasses", "Any", "Optional", "_core"):
        assert gone not in names
    for kept in ("Swarm", "sweep", "h5md", "Frames", "STATES", "ParameterError"):
        assert kept in names


def test_h5md_writer_round_trip(tmp_path):
    s = ds.Swarm(n=10, sigma=0.2)
    fr = s.run(np.arange(0.0, 3.01, 0.1))
    path = tmp_path / "py.h5"
    ds.h5md.write(str(path), *fr, s.params, s.delays)
    assert not (tmp_path / "py.h5.tmp").exists()
    with ds.h5md.open(str(path)) as tr:
        assert tr.frames == len(fr.t) and np.array_equal(tr.time, fr.t)
        assert np.array_equal(tr.positions[()], fr.positions)
        assert np.array_equal(tr.velocities[()], fr.velocities)
        assert np.array_equal(tr.step, np.rint(fr.t / 0.01))
        assert tr.parameters["sigma"] == 0.2 and tr.parameters["delay_kind"] == "truncated_gaussian"
        assert np.array_equal(tr.delays, s.delays)
        # The observables, by numpy, against the library's observe() at the last frame: the same
        # sums of N = 10 terms in another order, so within N * 2^-52 of their sizes (~1).
        last = {k: v[-1] for k, v in tr.observables.items()}
    ob = s.observe()
    tol = 10 * 2.0**-52 * 4
    assert np.allclose(last["center_of_mass"], ob.com, rtol=0, atol=tol)
    for k in ("mean_distance", "polarization", "angular_momentum", "mean_speed"):
        assert abs(last[k] - getattr(ob, k)) <= tol, k


def test_h5md_writer_read_by_the_command_line(tmp_path, cli):
    s = ds.Swarm(n=8, sigma=0.2)
    fr = s.run(np.arange(0.0, 2.01, 0.5))
    ds.h5md.write(str(tmp_path / "py.h5"), *fr, s.params, s.delays)
    cli("view", tmp_path / "py.h5", "--output", tmp_path / "py.html")
    assert (tmp_path / "py.html").stat().st_size > 1000


def test_stubs_pass_mypy_strict():
    mypy = shutil.which("mypy")
    if mypy is None:
        pytest.skip("mypy is not installed (Debian: apt-get install mypy; ./setup.sh does)")
    pkg = pathlib.Path(ds.__file__).resolve().parent
    src = pathlib.Path(__file__).resolve().parents[1] / "delayswarm"
    where = src if (src / "__init__.pyi").exists() else pkg
    r = subprocess.run([mypy, "--strict", "--no-incremental", "__init__.pyi", "h5md.py"],
                       cwd=where, capture_output=True, text=True,
                       env=dict(os.environ, MYPY_CACHE_DIR=str(pathlib.Path("/tmp") / "ds-mypy")))
    assert r.returncode == 0, r.stdout + r.stderr
