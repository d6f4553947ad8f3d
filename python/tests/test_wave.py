# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm.wave: the rotating wave, its spectrum and its continuation through the C API, bit
for bit what `delayswarm wave --json` prints for the same model (the same library calls: the
JSON's %.17g numbers read back exactly), from the collapsed start and from a run's end state;
a Swarm's own realisation; the refusals naming the keyword (the library's checks); a start that
does not converge; Ctrl-C."""
import json
import math
import signal

import numpy as np
import pytest

import delayswarm as ds


def same(x, y):
    """Bit equality of a float and its JSON value (NaN written as null)."""
    return (y is None and math.isnan(x)) or float(x) == y


def check_wave_json(w, d):
    assert same(w.omega, d["omega"]) and same(w.com_radius, d["com_radius"])
    assert same(w.mean_distance, d["mean_distance"]) and same(w.radius, d["radius"])
    assert same(w.residual, d["residual"]) and w.iterations == d["iterations"]
    assert [float(h) for h in w.history] == d["history"]
    assert list(w.center) == d["center"]


def check_spectrum_json(s, d):
    assert s.unstable == d["unstable"] and len(s.roots) == len(d["roots"])
    for k, r in enumerate(d["roots"]):
        assert s.roots[k].real == r["re"] and s.roots[k].imag == r["im"], k
        assert s.multiplicity[k] == r["multiplicity"] and s.kind[k] == r["kind"]


def check_branch_json(b, d):
    assert b.name == d["param"] and b.end == d["end"] and b.loss == d["loss"]
    assert same(b.param_c, d["param_c"])
    assert list(b.folds) == d["folds"] and list(b.hopf) == d["hopf"]
    assert len(b.param) == len(d["points"])
    for k, p in enumerate(d["points"]):
        for key in ("param", "omega", "com_radius", "mean_distance"):
            assert same(getattr(b, key)[k], p[key]), (k, key)
        assert bool(b.fold[k]) == p["fold"]
        if "unstable" in p:
            assert b.unstable[k] == p["unstable"] and same(b.re[k], p["re"])
            assert same(b.im[k], p["im"])
        else:
            assert b.unstable[k] == -1 and math.isnan(b.re[k])


def test_collapsed_spectrum_continuation_match_cli(cli):
    args = ["-N", 8, "--sigma", 0.1, "--delay-seed", 7, "--roots", 6]
    cont = ["--continue", "sigma", "--to", 0.3, "--points", 6]
    d = json.loads(cli("wave", *args, *cont, "--json").stdout)
    w = ds.wave(n=8, sigma=0.1, delay_seed=7, roots=6, cont="sigma", to=0.3, points=6)
    assert isinstance(w, ds.Wave) and w.start == d["start"] == "collapsed"
    assert w.rho.shape == (8, 2) and w.residual <= 1e-10
    check_wave_json(w, d)
    check_spectrum_json(w.spectrum, d["spectrum"])
    assert w.unstable == d["spectrum"]["unstable"]
    nt = w.spectrum.nontrivial
    assert len(nt) == 6 and np.all(np.diff(nt.real) <= 0)
    assert isinstance(w.branch, ds.WaveBranch)
    check_branch_json(w.branch, d["continuation"])
    assert w.branch.param[0] == 0.1 and w.branch.param[-1] == 0.3 and w.branch.end == "range"


def test_state_start_matches_cli(cli, tmp_path):
    # A wave, a run started on it (its past on the wave), the wave found again from the end.
    wcsv, fcsv = tmp_path / "w.csv", tmp_path / "f.csv"
    cli("wave", "-N", 8, "--sigma", 0.15, "--roots", 0, "--output", wcsv, "-q")
    cli("simulate", "-N", 8, "--sigma", 0.15, "--history", f"wave:{wcsv}", "--t-end", 20,
        "--final", fcsv, "-q")
    d = json.loads(cli("wave", "-N", 8, "--sigma", 0.15, "--roots", 4, "--state", fcsv,
                       "--json").stdout)
    state = np.loadtxt(fcsv, delimiter=",", ndmin=2)
    assert state.shape == (8, 4)
    w = ds.wave(n=8, sigma=0.15, state=state, roots=4)
    assert w.start == d["start"] == "state"
    check_wave_json(w, d)
    check_spectrum_json(w.spectrum, d["spectrum"])


def test_swarm_realisation():
    # wave(swarm) takes the swarm's delays and state: the same as its keywords and its state.
    w0 = ds.wave(n=6, sigma=0.2, roots=0)
    init = np.column_stack([w0.rho, -w0.omega * w0.rho[:, 1], w0.omega * w0.rho[:, 0]])
    s = ds.Swarm(n=6, sigma=0.2, initial=init)
    state = np.column_stack([s.positions, s.velocities])
    a = ds.wave(s, roots=3)
    b = ds.wave(n=6, sigma=0.2, state=state, roots=3)
    assert a.start == "state" and a.omega == b.omega and np.array_equal(a.rho, b.rho)
    assert np.array_equal(a.spectrum.roots, b.spectrum.roots)
    assert abs(a.omega - w0.omega) <= 1e-9 * abs(w0.omega)  # the same wave, found again
    with pytest.raises(TypeError):
        ds.wave(s, n=6)


def test_vectors():
    w = ds.wave(n=5, sigma=0.1, roots=4, vectors=True)
    v = w.spectrum.vectors
    assert v.shape == (len(w.spectrum.roots), 10) and v.dtype == np.complex128
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-12)
    # the rotation's eigenvector is J rho (normalised), up to a complex factor
    k = w.spectrum.kind.index("rotation")
    jr = np.column_stack([-w.rho[:, 1], w.rho[:, 0]]).ravel()
    jr /= np.linalg.norm(jr)
    assert abs(abs(np.vdot(jr, v[k])) - 1.0) < 1e-8
    assert ds.wave(n=5, sigma=0.1, roots=4).spectrum.vectors is None


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"n": 1}, "n"),
        ({"sigma": -1.0}, "sigma"),
        ({"noise": 0.1}, "noise"),
        ({"switch_rate": 0.1}, "switch_rate"),
        ({"tol": 0.0}, "tol"),
        ({"max_iter": 0}, "max_iter"),
        ({"max_iter": 61}, "max_iter"),
        ({"roots": 999}, "roots"),
        ({"n": 50, "sigma": 0.0, "repulsion": 0.5}, "repulsion"),
        ({"cont": "x", "to": 1.0}, "cont"),
        ({"cont": "sigma"}, "to"),
        ({"to": 1.0}, "to"),
        ({"cont": "sigma", "to": 0.3, "points": 1}, "points"),
        ({"cont": "N", "to": 2.5}, "to"),
        ({"start": "state"}, "start"),
        ({"start": "bogus"}, "start"),
        ({"state": np.zeros((3, 4))}, "state"),
    ],
)
def test_refusals(kw, field):
    args = {"n": 6, "sigma": 0.1, "roots": 2}
    args.update(kw)
    with pytest.raises(ds.ParameterError) as e:
        ds.wave(**args)
    assert e.value.field == field, str(e.value)
    assert str(e.value).startswith(field + ":")


def test_signal_speed_matches_cli(cli):
    # A finite signal speed: the wave and its spectrum bit for bit the CLI's, apart from the
    # constant-delay wave; an agent as fast as the signal is refused (DS_ERR_RANGE).
    args = ["-N", 6, "--sigma", 0.2, "--roots", 4, "--signal-speed", 3]
    d = json.loads(cli("wave", *args, "--json").stdout)
    w = ds.wave(n=6, sigma=0.2, roots=4, signal_speed=3.0)
    check_wave_json(w, d)
    check_spectrum_json(w.spectrum, d["spectrum"])
    assert w.omega != ds.wave(n=6, sigma=0.2, roots=0).omega
    with pytest.raises(RuntimeError, match="signal speed"):
        ds.wave(n=6, sigma=0.2, roots=0, signal_speed=0.3)


def test_not_converged_and_typos():
    with pytest.raises(LookupError, match="residual"):
        ds.wave(n=20, sigma=0.4, roots=0, max_iter=1)
    with pytest.raises(TypeError, match="did you mean 'sigma'"):
        ds.wave(sigmaa=0.1)


def test_ctrl_c_interrupts():
    # SIGALRM's handler raises KeyboardInterrupt (as Ctrl-C's would) 0.3 s into a continuation
    # of minutes: the worker polls the job's cancel and wave() raises it.
    def boom(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, boom)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        with pytest.raises(KeyboardInterrupt):
            ds.wave(n=40, sigma=0.0, roots=20, cont="sigma", to=0.5, points=1000)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
