# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm.sweep: records, bit identity with Swarm, thread invariance, errors, Ctrl-C."""
import os
import signal
import threading

import numpy as np
import pytest

import delayswarm as ds


def test_records_follow_the_plan():
    r = ds.sweep(n=12, a=2.0, mu=2.0, sigma=[0.0, 0.2, 0.4], realizations=3, t_end=4, threads=1)
    assert r.shape == (9,) and list(r["run"]) == list(range(9))
    assert list(r["sigma"]) == [0.0] * 3 + [0.2] * 3 + [0.4] * 3  # sigma fastest, then R
    assert list(r["realization"]) == [0, 1, 2] * 3
    assert list(r["delay_seed"]) == [1, 2, 3] * 3
    assert set(r["stop_reason"]) == {ds.STOP_REASONS.index("finished")}
    assert all(0 <= s < len(ds.STATES) for s in r["state"])
    assert np.all(r["final_time"] == 4.0)


def test_run_is_the_swarm_of_the_same_parameters():
    r = ds.sweep(n=10, sigma=[0.1, 0.3], realizations=2, t_end=5, alpha=1.2)
    for rec in r:
        s = ds.Swarm(n=10, sigma=float(rec["sigma"]), delay_seed=int(rec["delay_seed"]),
                     alpha=1.2)
        s.integrate(5)
        sm = s.summary()
        assert rec["mean_distance"] == sm.mean_distance  # every bit
        assert rec["com_speed"] == sm.com_speed and ds.STATES[rec["state"]] == sm.state


def test_thread_count_does_not_change_the_results():
    kw = dict(n=15, sigma=[0.0, 0.15, 0.3], realizations=4, t_end=3)
    one, many = ds.sweep(threads=1, **kw), ds.sweep(threads=2, **kw)
    for f in one.dtype.names:
        if f != "wall_time":
            assert np.array_equal(one[f], many[f]), f


def test_extra_axis_and_model():
    r = ds.sweep(n=8, sigma=0.1, realizations=1, t_end=2, axes={"alpha": [0.5, 1.0]})
    assert r.shape == (2,) and list(r["point"]) == [0, 1]
    s = ds.Swarm(n=8, sigma=0.1, alpha=0.5)
    s.integrate(2)
    assert r["mean_distance"][0] == s.summary().mean_distance


@pytest.mark.parametrize(
    "kw,field",
    [
        (dict(sigma=-1.0), "sigma"),
        (dict(n=1), "n"),
        (dict(realizations=0), "realizations"),
        (dict(t_end=-1.0), "t_end"),
        (dict(dt=0.0), "dt"),
        (dict(beta=0.0), "beta"),
        (dict(axes={"nope": [1.0]}), "axes"),
    ],
)
def test_refusals_name_the_field(kw, field):
    with pytest.raises(ds.ParameterError) as e:
        ds.sweep(**{**dict(n=5, realizations=1, t_end=1), **kw})
    assert e.value.field == field and str(e.value).startswith(field)


def test_wrong_types():
    with pytest.raises(TypeError):
        ds.sweep(n=5, t_end=1, realizations=1, bogus=3)
    with pytest.raises(TypeError):
        ds.sweep(n="five", t_end=1, realizations=1)
    with pytest.raises(TypeError):
        ds.sweep(n=5, t_end=1, realizations=1, delays=np.zeros((5, 5)))


def test_as_frame():
    pd = pytest.importorskip("pandas")
    df = ds.sweep(n=5, sigma=[0.0, 0.1], realizations=1, t_end=1, as_frame=True)
    assert isinstance(df, pd.DataFrame) and len(df) == 2 and df["state"][0] in ds.STATES


def test_ctrl_c_stops_the_sweep():
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ds.sweep(n=200, sigma=[0.1, 0.2], realizations=20, t_end=300, threads=2)
    timer.join()


def test_empty_lists_and_negative_memory_refused():
    # issue 30: [] is no values (None is the model's own), not sigma = 0 or mu = 2; a negative
    # max_memory is refused, not wrapped round to "no limit".
    for kw in ("n", "a", "mu", "sigma"):
        with pytest.raises(ds.ParameterError) as e:
            ds.sweep(**{"n": 6, "t_end": 0.05, "realizations": 1, kw: []})
        assert e.value.field == kw
    with pytest.raises(ds.ParameterError) as e:
        ds.sweep(n=6, t_end=0.05, realizations=1, max_memory=-1)
    assert e.value.field == "max_memory"
