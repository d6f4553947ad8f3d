# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm.Swarm.lyapunov_start / lyapunov: the exponents of free agents at the free speed
(3N zeros, N copies of the speed's relaxation log(1 - 2 alpha dt + 2 alpha^2 dt^2) / dt, the
discrete -2 alpha; tests/test_lyapunov.c derives it), the refusals naming the keyword, bit
identity for 1 and 2 threads."""
import math

import numpy as np
import pytest

import delayswarm as ds


def free_agents(threads=1):
    init = np.array([[0.0, 0.0, 0.6, 0.8], [1.0, 0.0, -1.0, 0.0]])
    s = ds.Swarm(n=2, a=0.0, initial=init, threads=threads)
    s.lyapunov_start(8, interval=0.5)
    s.set_window(20.0, 60.0)
    assert s.integrate(60.0) == "finished"
    return s.lyapunov()


def test_free_agents():
    ly = free_agents()
    dt = 0.01
    want = math.log(1 - 2 * dt + 2 * dt * dt) / dt
    assert isinstance(ly, ds.Lyapunov)
    assert ly.exponents.shape == (8,) and ly.stderr.shape == (8,)
    assert ly.intervals == 80 and ly.batches == 10 and ly.interval == 0.5
    assert (ly.t1, ly.t2) == (20.0, 60.0)
    assert np.all(np.abs(ly.exponents[6:] - want) < 1e-9)
    # the shear's bound of tests/test_lyapunov.c: (log(t2/t1) + 2 log(1 + L dt)) / (t2 - t1)
    bound = (math.log(3.0) + 2 * math.log(1.0 + 2.19)) / 40.0
    assert np.all(np.abs(ly.exponents[:6]) < bound)
    assert abs(ly.exponents.sum() - 2 * want) < 1e-9


def test_threads_bit_identical():
    a, b = free_agents(1), free_agents(2)
    assert np.array_equal(a.exponents, b.exponents) and np.array_equal(a.stderr, b.stderr)


def test_refusals():
    s = ds.Swarm(n=3, repulsion=0.1)
    with pytest.raises(ds.ParameterError) as e:
        s.lyapunov_start(2)
    assert e.value.field == "repulsion"
    s = ds.Swarm(n=3)
    for bad in ({"k": 0}, {"k": 13}, {"k": 2, "interval": 0.0}, {"k": 2, "batches": 1}):
        with pytest.raises(ds.ParameterError) as e:
            s.lyapunov_start(**bad)
        assert e.value.field in ("k", "interval", "batches")
    with pytest.raises(RuntimeError):
        s.lyapunov()  # no tangents
    s.lyapunov_start(2)
    with pytest.raises(RuntimeError):
        s.lyapunov_start(2)  # twice
    with pytest.raises(RuntimeError):
        s.lyapunov()  # no interval yet
