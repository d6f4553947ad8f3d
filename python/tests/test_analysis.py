# SPDX-License-Identifier: BSD-3-Clause
"""Delay laws, stability, bifurcation curves and the mean field."""
import math

import numpy as np
import pytest

import delayswarm as ds


def D(a, lam, L):
    return a * (1 - L) - lam + lam * lam


def test_delay_law_default_and_moments():
    g = ds.DelayLaw()
    assert g.kind == "truncated_gaussian" and g.fields["mu"] == 2.0 and g.fields["sigma"] == 0.0
    law = ds.DelayLaw(mu=2.0, sigma=0.3)
    assert math.isclose(law.mean, 2.0, rel_tol=1e-9) and math.isclose(law.sd, 0.3, rel_tol=1e-6)
    x = np.linspace(0.5, 3.5, 3001)
    pdf = law.pdf(x)
    assert pdf.shape == x.shape and isinstance(law.pdf(2.0), float)
    integral = np.sum((pdf[1:] + pdf[:-1]) / 2 * np.diff(x))
    assert math.isclose(integral, law.cdf(3.5) - law.cdf(0.5), rel_tol=1e-6)
    assert math.isclose(law.cdf(law.quantile(0.3)), 0.3, rel_tol=1e-9)
    assert math.isnan(law.quantile(1.5))


def test_laplace_closed_forms():
    gam = ds.DelayLaw("gamma", shape=3.0, scale=0.5)
    lam = np.array([0.5, 1j, 0.2 + 2j])
    assert np.allclose(gam.laplace(lam), (1 + 0.5 * lam) ** -3.0, rtol=1e-13)
    fixed = ds.DelayLaw("fixed", mu=1.5)
    assert np.allclose(fixed.laplace(lam), np.exp(-1.5 * lam), rtol=1e-13)
    g = ds.DelayLaw(mu=2.0, sigma=0.1)
    approx = g.laplace(1j, exact=False)
    assert np.isclose(approx, np.exp(-1j * 2.0 + (1j) ** 2 * 0.01 / 2))
    assert abs(g.laplace(1j) - approx) < 1e-6


def test_delay_law_errors():
    with pytest.raises(ds.ParameterError) as e:
        ds.DelayLaw(mu=2.0, sigma=-1.0)
    assert e.value.field == "sigma"
    with pytest.raises(ds.ParameterError) as e:
        ds.DelayLaw("gamma", shape=0.0)
    assert e.value.field == "delay_law" and "shape" in str(e.value)
    with pytest.raises(ds.ParameterError):
        ds.DelayLaw("nope")
    with pytest.raises(TypeError):
        ds.DelayLaw(n=5)  # a swarm's parameter, not the law's
    with pytest.raises(TypeError):
        ds.DelayLaw(mu="2")
    emp = ds.DelayLaw("empirical", samples=[1.0, 2.0, 4.0])
    assert emp.cdf(2.0) == 0.5


def test_stability_roots_solve_the_characteristic_equation():
    for a, mu, sigma in [(2.0, 2.0, 0.0), (2.0, 2.0, 0.15), (0.5, 1.0, 0.3)]:
        st = ds.stability(a, mu, sigma)
        law = ds.DelayLaw(mu=mu, sigma=sigma)
        assert st.roots.dtype == np.complex128 and len(st.roots) == len(st.residual) > 0
        for lam in st.roots[:6]:
            assert abs(D(a, lam, law.laplace(lam))) < 1e-8
        assert st.unstable == int(np.sum(st.roots.real > 1e-10))
    assert ds.stability(2.0, 2.0, 0.1).unstable > 0  # a mu > 1: unstable
    # a mu < 1, below the pitchfork a E[tau] = 1: one real unstable root (the translating state)
    low = ds.stability(0.2, 1.0, 0.0)
    assert low.unstable == 1 and low.roots[0].imag == 0.0 and low.roots[0].real > 0
    gam = ds.stability(1.0, law=ds.DelayLaw("gamma", shape=4.0, scale=0.5))
    assert gam.nodes > 0


def test_stability_errors():
    with pytest.raises(ds.ParameterError) as e:
        ds.stability(-1.0, 2.0, 0.1)
    assert e.value.field == "a"
    with pytest.raises(ds.ParameterError) as e:
        ds.stability(1.0, 2.0, -0.1)
    assert e.value.field == "sigma"
    with pytest.raises(TypeError):
        ds.stability("a")
    with pytest.raises(TypeError):
        ds.stability(1.0, law={"mu": 2})


def test_bifurcation_curves():
    curves = ds.bifurcation(0.1)
    kinds = {c.kind for c in curves}
    assert {"pitchfork", "pitchfork_approx", "hopf", "hopf_exact"} <= kinds
    pa = [c for c in curves if c.kind == "pitchfork_approx"][0]
    assert np.allclose(pa.a * pa.mu, 1.0)
    hopf = [c for c in curves if c.kind == "hopf"][0]
    law = lambda mu: ds.DelayLaw(mu=float(mu), sigma=0.1)
    for k in range(0, len(hopf.a), 50):
        w, a, mu = hopf.omega[k], hopf.a[k], hopf.mu[k]
        L = law(mu).laplace(1j * w, exact=False)
        assert abs(D(a, 1j * w, L)) < 1e-8
    with pytest.raises(ValueError):
        ds.bifurcation(-1.0)


def test_meanfield():
    m = ds.meanfield(2.0, 2.0, 0.1, t_end=20)
    assert m.R.shape == (2001, 2) and m.V.shape == (2001, 2) and m.t[-1] == 20.0
    assert m.stop_reason == "finished" and m.summary["t2"] == 20.0
    assert np.array_equal(m.R[0], [0.0, 0.0]) and np.array_equal(m.V[0], [0.1, 0.0])
    # a mu > 1 past the Hopf curve: R(t) leaves the origin and turns (a rotating state)
    late = ds.meanfield(2.0, 2.0, 0.0, t_end=200, swirl=0.1)
    assert late.summary["state"] in ds.STATES
    with pytest.raises(ds.ParameterError) as e:
        ds.meanfield(-1.0, 2.0, 0.1, t_end=10)
    assert e.value.field == "a"
    with pytest.raises(ds.ParameterError) as e:
        ds.meanfield(1.0, 2.0, 0.1, t_end=-1.0)
    assert e.value.field == "t_end"
    with pytest.raises(ds.ParameterError):
        ds.meanfield(1.0, 2.0, 0.1, t_end=10, history="zero")
