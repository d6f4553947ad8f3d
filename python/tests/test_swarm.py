# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm.Swarm: parameters, errors, stepping, observables, bit identity with the CLI,
checkpoints, Ctrl-C, threads."""
import json
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import delayswarm as ds
from conftest import read_final


def test_defaults_are_the_librarys():
    s = ds.Swarm()
    p = s.params
    assert s.n == 50 and p["n"] == 50 and p["a"] == 2.0 and p["mu"] == 2.0
    assert p["sigma"] == 0.0 and p["dt"] == 0.01 and p["delay_kind"] == "truncated_gaussian"
    assert s.t == 0.0 and s.steps == 0 and s.stop_reason == "none"
    names = {q.name for q in ds.parameters()}
    assert {"n", "a", "mu", "sigma", "seed", "delay_seed", "noise", "graph"} <= names
    assert [q.default for q in ds.parameters() if q.name == "n"] == [50]


def test_delay_kind_takes_the_command_lines_name_too():
    """delay_kind="gauss" (--delay-law gauss) is the truncated Gaussian, the same delays."""
    a = ds.Swarm(n=6, sigma=0.3, delay_kind="gauss")
    b = ds.Swarm(n=6, sigma=0.3, delay_kind="truncated_gaussian")
    assert a.params["delay_kind"] == "truncated_gaussian"
    assert np.array_equal(a.delays, b.delays)
    with pytest.raises(ValueError, match="delay_kind"):
        ds.Swarm(n=6, delay_kind="gaussian")


def test_arrays_are_copies_of_the_right_shape():
    s = ds.Swarm(n=7, sigma=0.2)
    r, v, tau = s.positions, s.velocities, s.delays
    assert r.shape == (7, 2) and v.shape == (7, 2) and tau.shape == (7, 7)
    assert r.dtype == np.float64 and np.all(v == 0.0)  # at rest
    assert np.all(np.diag(tau) == 0.0) and np.array_equal(tau, tau.T)
    assert np.all((r >= 0) & (r <= 1))  # uniform in the unit box
    r[:] = 5.0
    assert not np.array_equal(r, s.positions)


def test_step_and_time():
    s = ds.Swarm(n=5)
    s.step()
    s.step(9)
    assert s.steps == 10 and s.t == 10 * 0.01
    s.step(0)
    assert s.steps == 10
    a = ds.Swarm(n=5)
    a.integrate(0.1)
    assert np.array_equal(a.positions, s.positions)


def test_observe_and_summary():
    s = ds.Swarm(n=20, sigma=0.1)
    with pytest.raises(RuntimeError, match="window"):
        s.summary()  # no window yet: stepping by hand
    assert s.integrate(2) == "finished"
    o = s.observe()
    assert isinstance(o, ds.Observables) and o.time == 2.0 and o.n_ccw + o.n_cw <= 20
    r = s.positions
    assert math.isclose(o.com[0], r[:, 0].mean(), rel_tol=1e-12)
    sm = s.summary()
    assert isinstance(sm, ds.Summary) and (sm.t1, sm.t2) == (1.6, 2.0) and sm.samples > 0
    assert sm.state in ds.STATES
    assert s.summary(ring_fraction=1e9).state != "ring"


@pytest.mark.parametrize(
    "kw,err,field",
    [
        (dict(n=1), ValueError, "n"),
        (dict(n=-3), ValueError, "n"),
        (dict(sigma=-1.0), ValueError, "sigma"),
        (dict(dt=0.0), ValueError, "dt"),
        (dict(a=math.nan), ValueError, "a"),
        (dict(delay_min=-1.0), ValueError, "delay_min"),
        (dict(delay_kind="nope"), ValueError, "delay_kind"),
        (dict(delay_kind="gamma", shape=-1.0), ValueError, "delay_law"),
        (dict(beta=0.0), ValueError, "beta"),
        (dict(graph="er", graph_p=2.0), ValueError, "graph"),
        (dict(threads=5000), ValueError, "threads"),
        (dict(n=3, delays=np.zeros((2, 2))), ValueError, "delays"),
        (dict(n=3, initial=np.zeros((3, 2))), ValueError, "initial"),
    ],
)
def test_refused_parameters_name_the_field(kw, err, field):
    with pytest.raises(err) as e:
        ds.Swarm(**kw)
    assert isinstance(e.value, ds.ParameterError)
    assert e.value.field == field and str(e.value).startswith(field + ":")


def test_mu_sigma_are_another_laws_mean_and_sd():
    # ds_delay_dist_apply_moments, as the command line and the sweep apply it: the gamma law
    # moved to mean 3 and sd 0.5 (shape (M/sd)^2 = 36, scale sd^2/M = 1/12, no shift).
    p = ds.Swarm(n=4, delay_kind="gamma", mu=3.0, sigma=0.5).params
    assert math.isclose(p["shape"], 36.0, rel_tol=1e-12)
    assert math.isclose(p["scale"], 1.0 / 12.0, rel_tol=1e-12)
    with pytest.raises(ds.ParameterError) as e:
        ds.Swarm(n=4, delay_kind="exponential", mu=1.0, sigma=2.0)
    assert e.value.field == "sigma"


@pytest.mark.parametrize(
    "kw", [dict(n="x"), dict(n=2.5), dict(sigma="0.1"), dict(seed=1.0), dict(delay_kind=3),
           dict(delays="abc"), dict(bogus=1)]
)
def test_wrong_types_are_type_errors(kw):
    with pytest.raises(TypeError):
        ds.Swarm(**kw)


def test_positional_arguments_refused():
    with pytest.raises(TypeError):
        ds.Swarm(5)


def test_too_big_is_memory_error():
    with pytest.raises(MemoryError, match="max_memory"):
        ds.Swarm(n=100000, max_memory=1 << 20)


def test_integrate_errors():
    s = ds.Swarm(n=4)
    s.integrate(1)
    for bad in (-1.0, math.inf, math.nan, 0.5):
        with pytest.raises(ds.ParameterError) as e:
            s.integrate(bad)
        assert e.value.field == "t_end"
    with pytest.raises(TypeError):
        s.integrate("1")
    with pytest.raises(TypeError):
        s.integrate(2, callback=3)
    with pytest.raises(ValueError):
        s.integrate(2, callback=print, every=0)
    with pytest.raises(ValueError):
        s.step(-1)
    with pytest.raises(TypeError):
        s.step(1.5)
    assert s.t == 1.0  # nothing changed


def test_explicit_arrays():
    n = 4
    tau = np.full((n, n), 0.5)
    np.fill_diagonal(tau, 0.0)
    init = np.arange(n * 4, dtype=float).reshape(n, 4) / 10
    s = ds.Swarm(delays=tau, initial=init)
    assert s.n == n and s.params["delay_kind"] == "matrix"
    assert np.array_equal(s.delays, tau)
    assert np.array_equal(s.positions, init[:, :2]) and np.array_equal(s.velocities, init[:, 2:])
    e = ds.Swarm(n=6, samples=[0.5, 1.0, 2.0, 3.0])
    assert e.params["delay_kind"] == "empirical"


def test_callback_every():
    s = ds.Swarm(n=5)
    seen = []

    def cb(sw):
        seen.append(sw.steps)
        sw.positions  # a callback may read the swarm
        with pytest.raises(RuntimeError):
            sw.step()  # but not step it

    assert s.integrate(1, callback=cb, every=25) == "finished"
    assert seen == [25, 50, 75, 100]

    def boom(sw):
        raise ZeroDivisionError

    with pytest.raises(ZeroDivisionError):
        s.integrate(2, callback=boom, every=10)
    assert s.steps == 110
    s.integrate(2)
    assert s.steps == 200


def _cli_final(cli, tmp_path, *args):
    out = tmp_path / "final.csv"
    cli("simulate", *args, "--final", out, "--quiet")
    return np.array(read_final(out))


@pytest.mark.parametrize(
    "cli_args,kw",
    [
        (["-N", 30, "--sigma", 0.3, "--t-end", 5], dict(n=30, sigma=0.3)),
        (["-N", 12, "--sigma", 0.2, "--delay-seed", 3, "--seed", 7, "--t-end", 3, "-a", 1.5],
         dict(n=12, sigma=0.2, delay_seed=3, seed=7, a=1.5)),
        (["-N", 10, "--delay-law", "gamma:shape=3,scale=0.5", "--noise", 0.01, "--t-end", 2],
         dict(n=10, delay_kind="gamma", shape=3.0, scale=0.5, noise=0.01)),
        # t_end not a multiple of dt: both end at the step nearest t_end (1.2 and 0.9).
        (["-N", 8, "--dt", 0.6, "--t-end", 1], dict(n=8, dt=0.6)),
        (["-N", 8, "--dt", 0.3, "--t-end", 1], dict(n=8, dt=0.3)),
    ],
)
def test_bit_identical_with_the_cli(cli, tmp_path, cli_args, kw):
    t_end = float(cli_args[cli_args.index("--t-end") + 1])
    want = _cli_final(cli, tmp_path, *cli_args)
    s = ds.Swarm(**kw)
    s.integrate(t_end)
    assert np.array_equal(s.positions, want[:, :2])  # ==, every bit
    assert np.array_equal(s.velocities, want[:, 2:])


def test_summary_matches_the_cli_json(cli):
    out = cli("simulate", "-N", 20, "--sigma", 0.15, "--t-end", 10, "--json", "--quiet")
    j = json.loads(out.stdout)
    s = ds.Swarm(n=20, sigma=0.15)
    s.integrate(10)
    sm = s.summary()
    assert sm.mean_distance == j["mean_distance"] and sm.state == j["state"]
    assert sm.com_speed == j["com_speed"] and sm.polarization == j["polarization"]


def test_checkpoint_restart_is_the_uninterrupted_run(tmp_path):
    # An explicit window: a restored automatic one is resolved again from the next t_end.
    a = ds.Swarm(n=15, sigma=0.3, window_t1=1.0, window_t2=6.0)
    a.integrate(3)
    path = tmp_path / "c.ckpt"
    a.checkpoint(path)
    b = ds.Swarm.restart(path)
    assert isinstance(b, ds.Swarm) and b.t == 3.0 and b.n == 15
    a.integrate(6)
    b.integrate(6)
    assert np.array_equal(a.positions, b.positions)
    assert a.summary() == b.summary()
    with pytest.raises(OSError):
        ds.Swarm.restart(tmp_path / "missing.ckpt")
    bad = tmp_path / "bad.ckpt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError):
        ds.Swarm.restart(bad)
    with pytest.raises(OSError):
        a.checkpoint(tmp_path / "no" / "such" / "dir.ckpt")


def test_checkpoint_restart_matches_cli(cli, tmp_path):
    """A checkpoint of Python continues in the CLI to the same bits, and back."""
    s = ds.Swarm(n=10, sigma=0.3)
    s.integrate(2)
    s.checkpoint(tmp_path / "p.ckpt")
    cli("simulate", "--restart", tmp_path / "p.ckpt", "--t-end", 4, "--final",
        tmp_path / "f.csv", "--quiet")
    s.integrate(4)
    assert np.array_equal(s.positions, np.array(read_final(tmp_path / "f.csv"))[:, :2])


def test_diverged_run_is_a_result():
    s = ds.Swarm(n=3, a=1e300, box=1e10, initial_velocity="uniform")
    reason = s.integrate(50)
    if reason == "diverged":
        assert s.stop_reason == "diverged"
        with pytest.raises(RuntimeError):
            s.step()


def test_ctrl_c_during_integrate():
    s = ds.Swarm(n=300, sigma=0.2)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        s.integrate(10000)  # minutes of work
    timer.join()
    assert time.monotonic() - t0 < 5.0
    k = s.steps
    assert 0 < k < 1000000 and s.t == k * 0.01  # a whole number of steps
    ref = ds.Swarm(n=300, sigma=0.2)
    ref.step(k)
    assert np.array_equal(ref.positions, s.positions)  # a valid state
    s.step(3)
    assert s.steps == k + 3


def test_ctrl_c_during_step():
    s = ds.Swarm(n=300)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        s.step(10**9)
    timer.join()
    assert 0 < s.steps < 10**9


def test_two_swarms_on_two_threads_give_the_sequential_bits():
    kws = [dict(n=120, sigma=0.3, delay_seed=2), dict(n=120, sigma=0.2, seed=5)]
    seq = []
    for kw in kws:
        s = ds.Swarm(**kw)
        s.integrate(4)
        seq.append(s.positions)
    par = [ds.Swarm(**kw) for kw in kws]
    th = [threading.Thread(target=p.integrate, args=(4,)) for p in par]
    for t in th:
        t.start()
    for t in th:
        t.join()
    for p, q in zip(par, seq):
        assert np.array_equal(p.positions, q)


def test_one_swarm_shared_by_two_threads():
    s = ds.Swarm(n=40, sigma=0.2)
    errors = []

    def work():
        try:
            for _ in range(50):
                s.step(7)
                s.positions
                s.observe()
        except Exception as e:  # pragma: no cover
            errors.append(e)

    th = [threading.Thread(target=work) for _ in range(2)]
    for t in th:
        t.start()
    for t in th:
        t.join()
    assert not errors and s.steps == 2 * 50 * 7
    ref = ds.Swarm(n=40, sigma=0.2)
    ref.step(700)
    assert np.array_equal(ref.positions, s.positions)


def test_regenerated_stencils_give_the_stored_bits():
    runs = {}
    for mode in ("stored", "regenerate"):
        s = ds.Swarm(n=37, sigma=0.5, asymmetric_draws=1, stencils=mode, threads=2)
        s.integrate(1.0)
        assert s.params["stencils"] == mode
        runs[mode] = (s.positions, s.velocities)
    assert np.array_equal(runs["stored"][0], runs["regenerate"][0])
    assert np.array_equal(runs["stored"][1], runs["regenerate"][1])
    with pytest.raises(ValueError, match="stencils"):
        ds.Swarm(n=20, graph="er", stencils="regenerate")


def test_restart_negative_memory_and_summary_thresholds_refused(tmp_path):
    # issue 30: the library's checks (ds_classify_params_check), not silent acceptance.
    s = ds.Swarm(n=6)
    s.integrate(0.05)
    for kw, v in (("ring_fraction", -1), ("ring_fraction", math.nan), ("alignment", 2),
                  ("alignment", -5), ("speed_tol", -1)):
        with pytest.raises(ds.ParameterError) as e:
            s.summary(**{kw: v})
        assert e.value.field == kw
    path = str(tmp_path / "c.ck")
    s.checkpoint(path)
    with pytest.raises(ds.ParameterError) as e:
        ds.Swarm.restart(path, max_memory=-1)
    assert e.value.field == "max_memory"
    with pytest.raises(ds.ParameterError) as e:
        ds.Swarm(sigma=1e308)
    assert e.value.field == "sigma"
