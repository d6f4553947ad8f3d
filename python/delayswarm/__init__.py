# SPDX-License-Identifier: BSD-3-Clause
"""delayswarm: swarms of self-propelled agents coupled through random delays.

The model of Lindley, Mier-y-Teran-Romero and Schwartz, "Randomly Distributed Delayed
Communication and Coherent Swarm Patterns":

    r_i' = v_i
    v_i' = (alpha - beta |v_i|^2) v_i - (a/N) sum_{j != i} (r_i(t) - r_j(t - tau_ij))

with tau_ij = tau_ji drawn once per pair from a delay law (by default the Gaussian of location
mu = tau_0 and scale sigma = tau_1 truncated to [delay_min, delay_max]), integrated by Heun's
method with quadratic interpolation of the history, bit for bit as the C library and the
``delayswarm`` command line do.

    import delayswarm as ds
    s = ds.Swarm(n=150, sigma=0.15)
    s.integrate(300)
    print(s.summary().state, s.summary().mean_distance)
    x = s.positions            # N x 2 NumPy array

See docs/python.md for the whole API, the errors, threads and the GIL.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from . import h5md
from ._core import MAX_THREADS, ParameterError

__all__ = [
    "Swarm",
    "Summary",
    "Lyapunov",
    "Observables",
    "ParameterError",
    "sweep",
    "DelayLaw",
    "stability",
    "Stability",
    "bifurcation",
    "Curve",
    "meanfield",
    "MeanField",
    "wave",
    "Wave",
    "WaveSpectrum",
    "WaveBranch",
    "parameters",
    "STATES",
    "STOP_REASONS",
    "Frames",
    "h5md",
    "version",
]


def __dir__() -> List[str]:
    """The package's API only (PEP 562): not the modules it imports (typing, numpy, math)."""
    return sorted(__all__ + ["Parameter", "MAX_THREADS"])


#: Keywords of Swarm besides the parameter table's rows.
_ARRAYS = ("delays", "initial", "graph_matrix", "samples")


def _near(exc: TypeError, names: Sequence[str]) -> TypeError:
    """exc with "did you mean 'X'?" when it is about an unknown keyword and a name is near."""
    import difflib
    import re

    m = re.search(r"unexpected keyword argument '([^']+)'", str(exc))
    near = difflib.get_close_matches(m.group(1), list(names), n=1, cutoff=0.6) if m else []
    return TypeError(f"{exc}; did you mean '{near[0]}'?") if near else exc


class _Progress:
    """progress=: None or False (nothing), True (tqdm when it is installed, else a line on
    stderr at each tenth), or a callable(done, total) called as work completes."""

    def __init__(self, progress: Any, total: float, unit: str) -> None:
        self.fn: Optional[Callable[[float, float], Any]] = None
        self.bar: Any = None
        self.total, self.unit, self.tenth = total, unit, 0
        if callable(progress):
            self.fn = progress
        elif progress:
            try:
                import tqdm  # optional

                self.bar = tqdm.tqdm(total=total, unit=unit)
            except ImportError:
                self.fn = self._line

    def _line(self, done: float, total: float) -> None:
        import sys

        tenth = int(10 * done / total) if total else 10
        if tenth > self.tenth:
            self.tenth = tenth
            print(f"delayswarm: {done:g}/{total:g} {self.unit}", file=sys.stderr)

    def __call__(self, done: float, total: Optional[float] = None) -> None:
        if total is not None:
            self.total = total
        if self.bar is not None:
            if total is not None:
                self.bar.total = total
            self.bar.update(done - self.bar.n)
        elif self.fn is not None:
            self.fn(done, self.total)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class Frames(NamedTuple):
    """What Swarm.run returns: the times reached and the state at each (like solve_ivp's t and
    y at t_eval, DelayDiffEq.jl's saveat)."""

    t: np.ndarray  #: F times (the step grid's: each t_eval rounded as integrate() rounds it)
    positions: np.ndarray  #: F x N x 2
    velocities: np.ndarray  #: F x N x 2

version: str = _core.version

#: ds_state values in sweep records (the ``state`` column) by index.
STATES: Tuple[str, ...] = ("unclassified", "ring", "rotating", "translating", "stationary")
#: ds_stop_reason values in sweep records (the ``stop_reason`` column) by index.
STOP_REASONS: Tuple[str, ...] = ("none", "finished", "diverged", "interrupted")


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One row of the library's parameter table (a keyword of Swarm and sweep)."""

    name: str
    type: str  # "float", "uint64", "size", "int" or "enum"
    default: Any
    kinds: int  # bit k: a parameter of delay kind k only; 0: of every run
    choices: Tuple[str, ...]  # the names of an enum's values
    delay_law: bool  # a field of the delay law (a DelayLaw keyword too)


def parameters() -> List[Parameter]:
    """The model's parameters: the keywords of Swarm (and of sweep's model, DelayLaw's law
    fields), their types and defaults, read from the library's parameter table."""
    return [
        Parameter(name, typ, default, kinds, tuple(choices), bool(law))
        for name, typ, default, kinds, choices, law in _core._param_table()
    ]


@dataclasses.dataclass(frozen=True)
class Observables:
    """Instantaneous observables of the swarm (ds_observables)."""

    time: float
    com: Tuple[float, float]  #: centre of mass R
    com_vel: Tuple[float, float]  #: its velocity R'
    mean_distance: float  #: (1/N) sum |r_i - R|
    polarization: float  #: |sum v_i / |v_i|| / N
    angular_momentum: float  #: (1/N) sum (r_i - R) x (v_i - V)
    mean_speed: float  #: (1/N) sum |v_i|
    n_ccw: int  #: agents turning counter-clockwise about R
    n_cw: int  #: ... clockwise


@dataclasses.dataclass(frozen=True)
class Summary:
    """Averages over the window (t1, t2) and the classification (ds_summary).

    mean_distance is the paper's <dr>_(t1,t2); a ring has <dr> ~ sqrt(alpha/beta)/sqrt(a)."""

    t1: float
    t2: float
    samples: int
    mean_distance: float
    com_speed: float
    com_vel_mean: Tuple[float, float]
    polarization: float
    angular_momentum: float
    mean_speed: float
    state: str  #: "ring", "rotating", "translating", "stationary" or "unclassified"
    ring_time: float
    compact_time: float
    ring_exits: int
    compact_exits: int


@dataclasses.dataclass(frozen=True)
class Lyapunov:
    """The K largest Lyapunov exponents of a run (ds_swarm_lyapunov): averaged over the QR
    intervals inside the averaging window, in the order of the QR's columns (largest first once
    converged), with batch-means standard errors (NaN with fewer than 2 intervals)."""

    exponents: Any  #: numpy array of K
    stderr: Any  #: numpy array of K
    intervals: int  #: QR intervals averaged
    batches: int  #: batches of the standard error
    interval: float  #: the QR interval (a whole number of steps)
    t1: float  #: the span averaged
    t2: float


class Swarm(_core._Swarm):
    """N agents with random communication delays (ds_swarm).

    Keywords are the names of the library's parameter table (see ``parameters()``), each with
    the library's default: ``n`` (N, 50), ``a`` (2), ``mu`` (tau_0, 2), ``sigma`` (tau_1, 0),
    ``delay_min``/``delay_max`` (the truncation, 0 and inf), ``delay_kind`` ("truncated_gaussian",
    also "gauss" as on the command line, "uniform", "gamma", ...) with the law's own fields (``lo``, ``hi``, ``shape``, ...),
    ``alpha``, ``beta``, ``repulsion``, ``graph``, ``noise``, ``dt`` (0.01), ``seed``,
    ``delay_seed``, ``box``, ``history``, ``threads`` (1), ``max_memory``, ...; and the arrays
    ``delays`` (an N x N matrix tau_ij), ``initial`` (N x 4: x, y, vx, vy), ``graph_matrix``
    (N x N A_ij) and ``samples`` (an empirical law's delays). A refused value raises
    ParameterError (a ValueError) naming the keyword; a wrong type TypeError; a run too large
    for max_memory MemoryError.
    """

    def __init__(self, **kwargs: Any) -> None:
        try:
            super().__init__(**kwargs)
        except TypeError as e:
            raise _near(e, [p.name for p in parameters()] + list(_ARRAYS)) from None

    def integrate(  # type: ignore[override]
        self,
        t_end: float,
        callback: Optional[Callable[["Swarm"], Any]] = None,
        every: int = 1,
        progress: Any = None,
    ) -> str:
        """Heun steps to t_end (see the extension's integrate: callback(self) every `every`
        steps); progress (True: tqdm if installed, else lines on stderr; or a callable(t, t_end))
        reports the time reached, in 100 pieces whose ends are steps of the same run (the bits
        do not change)."""
        if not progress:
            return super().integrate(t_end, callback, every)
        pr, t0 = _Progress(progress, float(t_end), "time"), self.t
        reason = "finished"
        try:
            for k in range(1, 101):
                t = t0 + (float(t_end) - t0) * k / 100 if k < 100 else float(t_end)
                reason = super().integrate(t, callback, every)
                pr(min(self.t, float(t_end)))
                if reason != "finished":
                    break
        finally:
            pr.close()
        return reason

    def run(self, t_eval: Sequence[float], progress: Any = None) -> Frames:
        """Integrates through the ascending times t_eval (each >= the current time) and returns
        the times reached with the positions and velocities there (Frames), as solve_ivp's
        t_eval does; stops early, with the frames so far, if the run diverges."""
        te = np.asarray(t_eval, dtype=float).ravel()
        dt = float(self.params["dt"])
        if te.size and (np.any(np.diff(te) < 0) or not np.all(np.isfinite(te)) or
                        te[0] < self.t - 0.5 * dt):
            err = ParameterError(f"t_eval: must be finite, ascending and >= t = {self.t:g}")
            err.field = "t_eval"
            raise err
        ts, rs, vs = [], [], []
        pr = _Progress(progress, float(te.size), "frames")
        try:
            for k, t in enumerate(te):
                if t > self.t:
                    reason = super().integrate(float(t))
                    if reason != "finished":
                        break
                ts.append(self.t)
                rs.append(self.positions)
                vs.append(self.velocities)
                pr(k + 1)
        finally:
            pr.close()
        n = self.n
        return Frames(
            np.asarray(ts, dtype=float),
            np.asarray(rs, dtype=float).reshape(len(rs), n, 2),
            np.asarray(vs, dtype=float).reshape(len(vs), n, 2),
        )

    def summary(
        self, ring_fraction: float = 0.5, speed_tol: float = 0.05, alignment: float = 0.9
    ) -> Summary:
        """The window averages and the state, classified with these thresholds."""
        d = self._summary(ring_fraction=ring_fraction, speed_tol=speed_tol, alignment=alignment)
        return Summary(**d)

    def lyapunov(self) -> Lyapunov:
        """The Lyapunov exponents of the tangent copies started by ``lyapunov_start(k,
        interval=1.0, seed=1, batches=10)``, over the window (``set_window``, or the last 20%
        of ``integrate``'s t_end). RuntimeError before any interval averaged."""
        return Lyapunov(**self._lyapunov())

    def observe(self) -> Observables:  # type: ignore[override]
        """The observables now."""
        return Observables(**super().observe())

    def __repr__(self) -> str:
        try:
            return f"<delayswarm.Swarm n={self.n} t={self.t:g} {self.stop_reason}>"
        except RuntimeError:
            return "<delayswarm.Swarm (not initialised)>"


def sweep(
    n: Union[int, Sequence[int]] = 50,
    a: Union[float, Sequence[float]] = 2.0,
    mu: Union[float, Sequence[float], None] = 2.0,
    sigma: Union[float, Sequence[float], None] = 0.0,
    realizations: int = 100,
    t_end: float = 300.0,
    *,
    ics: int = 1,
    seed: int = 1,
    delay_seed: int = 1,
    per_run_initial: bool = False,
    box: float = 1.0,
    dt: float = 0.01,
    window: Optional[Tuple[float, float]] = None,
    delay_min: float = 0.0,
    delay_max: float = math.inf,
    ring_fraction: float = 0.5,
    speed_tol: float = 0.05,
    alignment: float = 0.9,
    max_memory: int = 0,
    threads: int = 0,
    axes: Optional[Dict[str, Sequence[float]]] = None,
    as_frame: bool = False,
    progress: Any = None,
    **model: Any,
):
    """Every combination of n x a x mu x sigma (x the extra ``axes``) times ``ics`` initial
    conditions times ``realizations`` delay draws (ds_sweep, in memory, no file), on ``threads``
    OpenMP threads (0: all); run k is bit for bit the Swarm of the same parameters.

    Returns the run records, a NumPy structured array in run order (fields run, point,
    realization, ic, n, a, mu, sigma, seed, delay_seed, mean_distance, state (an index into
    STATES), stop_reason, com_speed, polarization, angular_momentum, mean_speed, final_time,
    wall_time, ring_time, compact_time, ring_exits, compact_exits), or with as_frame=True a
    pandas DataFrame with state and stop_reason as names. The array also carries the names, in
    the fields state_name and stop_reason_name. Other keywords (``delay_kind``, ``alpha``,
    ``noise``, ...) set every run's model; an unknown one raises TypeError with the nearest
    name. progress: True (tqdm when installed, else lines on stderr) or a callable(done, total)
    called with the runs finished, about every 50 ms. Ctrl-C stops the sweep
    (KeyboardInterrupt)."""
    w1, w2 = (-1.0, -1.0) if window is None else (float(window[0]), float(window[1]))
    pr = _Progress(progress, 0.0, "runs") if progress else None
    try:
        recs = _sweep_core(pr, n, a, mu, sigma, realizations, ics, seed, delay_seed,
                           per_run_initial, box, dt, t_end, w1, w2, delay_min, delay_max,
                           ring_fraction, speed_tol, alignment, max_memory, threads, model, axes)
    finally:
        if pr is not None:
            pr.close()
    recs = _with_names(recs)
    if not as_frame:
        return recs
    import pandas as pd  # optional dependency

    df = pd.DataFrame.from_records(recs[[f for f in recs.dtype.names if not f.endswith("_name")]])
    df["state"] = recs["state_name"]
    df["stop_reason"] = recs["stop_reason_name"]
    return df


#: sweep()'s own keywords, for the nearest name to an unknown one.
_SWEEP_KEYWORDS = ("n", "a", "mu", "sigma", "realizations", "t_end", "ics", "seed", "delay_seed",
                   "per_run_initial", "box", "dt", "window", "delay_min", "delay_max",
                   "ring_fraction", "speed_tol", "alignment", "max_memory", "threads", "axes",
                   "as_frame", "progress")


def _with_names(recs: np.ndarray) -> np.ndarray:
    """recs with the fields state_name and stop_reason_name (STATES and STOP_REASONS)."""
    names = list(STATES) + ["unknown"]
    state = np.asarray(recs["state"], dtype=np.int64)
    state = np.where((state >= 0) & (state < len(STATES)), state, len(STATES))
    dt = np.dtype(recs.dtype.descr + [("state_name", "U13"), ("stop_reason_name", "U11")])
    out = np.empty(recs.shape, dtype=dt)
    for f in recs.dtype.names:
        out[f] = recs[f]
    out["state_name"] = np.asarray(names)[state]
    out["stop_reason_name"] = np.asarray(STOP_REASONS)[np.asarray(recs["stop_reason"])]
    return out


def _sweep_core(pr, n, a, mu, sigma, realizations, ics, seed, delay_seed, per_run_initial, box,
                dt, t_end, w1, w2, delay_min, delay_max, ring_fraction, speed_tol, alignment,
                max_memory, threads, model, axes):
    try:
        return _core._sweep(
            n=n,
            a=a,
            mu=mu,
            sigma=sigma,
            realizations=realizations,
            ics=ics,
            seed=seed,
            delay_seed=delay_seed,
            per_run_initial=per_run_initial,
            box=box,
            dt=dt,
            t_end=t_end,
            window_t1=w1,
            window_t2=w2,
            delay_min=delay_min,
            delay_max=delay_max,
            ring_fraction=ring_fraction,
            speed_tol=speed_tol,
            alignment=alignment,
            max_memory=max_memory,
            threads=threads,
            model=model,
            axes=axes,
            progress=pr,
        )
    except TypeError as e:
        raise _near(e, [p.name for p in parameters()] + list(_SWEEP_KEYWORDS)) from None


class DelayLaw:
    """A law of the delays tau (ds_delay_dist).

    ``DelayLaw()`` is the paper's: the Gaussian of location mu = tau_0 = 2 and scale
    sigma = tau_1 = 0 truncated to [delay_min, delay_max] = [0, inf). ``kind`` is one of
    "fixed", "truncated_gaussian", "uniform" (lo, hi), "gamma" (shape, scale, shift),
    "lognormal" (m, s, shift), "exponential" (mean, shift), "mixture" (w, mu1, sigma1, mu2,
    sigma2, delay_min, delay_max) or "empirical" (samples, sorted). A refused law raises
    ParameterError naming the field."""

    def __init__(self, kind: str = "truncated_gaussian", **fields: Any) -> None:
        self._kw: Dict[str, Any] = dict(fields, delay_kind=kind)
        if "samples" in fields:
            self._kw["samples"] = np.ascontiguousarray(fields["samples"], dtype=float)
        resolved, (self.mean, self.variance) = _core._law_check(self._kw)
        #: The law's resolved fields (its kind's parameters).
        self.fields: Dict[str, Any] = resolved
        self.kind: str = resolved["delay_kind"]

    def pdf(self, tau):
        """The density rho(tau) (elementwise)."""
        return _scalar(_core._law_eval(self._kw, "pdf", tau), tau)

    def cdf(self, tau):
        """The distribution function P(tau' <= tau)."""
        return _scalar(_core._law_eval(self._kw, "cdf", tau), tau)

    def quantile(self, u):
        """The tau with cdf(tau) = u, u in (0, 1) (NaN outside)."""
        return _scalar(_core._law_eval(self._kw, "quantile", u), u)

    def laplace(self, lam, exact: bool = True):
        """L(lambda) = E[exp(-lambda tau)] (complex, elementwise); exact=False: the paper's
        Gaussian approximation exp(-lambda mu + lambda^2 sigma^2 / 2). NaN where it does not
        exist."""
        return _scalar(_core._law_laplace(self._kw, lam, exact), lam)

    @property
    def sd(self) -> float:
        return math.sqrt(self.variance)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.fields.items() if k != "delay_kind")
        return f"DelayLaw({self.kind!r}, {args})"


def _scalar(out, like):
    return out[()] if np.ndim(like) == 0 else out


def _law(law: Optional[DelayLaw], mu: Optional[float], sigma: Optional[float], **more):
    if law is None:
        kw: Dict[str, Any] = {}
        if mu is not None:
            kw["mu"] = mu
        if sigma is not None:
            kw["sigma"] = sigma
        kw.update({k: v for k, v in more.items() if v is not None})
        return kw
    if not isinstance(law, DelayLaw):
        raise TypeError("law: expected a DelayLaw")
    return law._kw


@dataclasses.dataclass(frozen=True)
class Stability:
    """Rightmost roots lambda of D(lambda) = a (1 - L(lambda)) - lambda + lambda^2 (the
    stationary state's characteristic equation), rightmost first."""

    roots: np.ndarray  #: complex
    residual: np.ndarray  #: |D(root)|
    unstable: int  #: nontrivial roots with Re > 1e-10
    trivial: complex  #: the removed root lambda = 0 as computed
    bound: float  #: every root with Re >= 0 has |lambda| <= bound
    nodes: int  #: Chebyshev nodes used


def stability(
    a: float,
    mu: Optional[float] = None,
    sigma: Optional[float] = None,
    *,
    law: Optional[DelayLaw] = None,
    delay_min: Optional[float] = None,
    delay_max: Optional[float] = None,
    shift: float = 0.0,
    nodes: int = 0,
    tail: float = 1e-13,
) -> Stability:
    """The rightmost roots at coupling a for the Gaussian law (mu = tau_0, sigma = tau_1) or
    any DelayLaw (ds_stability_compute)."""
    kw = _law(law, mu, sigma, delay_min=delay_min, delay_max=delay_max)
    return Stability(**_core._stability(a, kw, shift, nodes, tail))


@dataclasses.dataclass(frozen=True)
class Curve:
    """One curve in the (a, mu) plane: kind "pitchfork", "pitchfork_approx", "hopf" (Eq. (hopf),
    member n), "hopf_exact", "global" or "global_approx"; omega the Hopf frequency."""

    kind: str
    n: int
    omega: np.ndarray
    a: np.ndarray
    mu: np.ndarray
    max_deviation: float
    part: Tuple[float, float, float]  #: (omega, a, mu) where hopf_exact parts from hopf


def bifurcation(
    sigma: float = 0.0,
    *,
    law: Optional[DelayLaw] = None,
    delay_min: float = 0.0,
    delay_max: float = math.inf,
    n_max: int = 3,
    a_max: float = 0.0,
    mu_max: float = 8.0,
    points: int = 600,
    part_tol: float = 1e-3,
    exact: bool = True,
) -> List[Curve]:
    """The pitchfork, Hopf and global-bifurcation curves of the paper's bifurcation figure at
    one sigma (ds_bifurcation_create), or of a law's shift family."""
    kw = None if law is None else _law(law, None, None)
    curves = _core._bifurcation(
        sigma, kw, delay_min, delay_max, n_max, a_max, mu_max, points, part_tol, exact
    )
    return [Curve(**c) for c in curves]


@dataclasses.dataclass(frozen=True)
class MeanField:
    """The mean-field DDE R'' = (1 - |R'|^2) R' - a (R - int rho(tau) R(t - tau) dtau):
    samples t_k = k dt of R (count x 2) and V = R', and the window's asymptotic state."""

    t: np.ndarray
    R: np.ndarray
    V: np.ndarray
    summary: Dict[str, Any]
    stop_reason: str


def meanfield(
    a: float,
    mu: Optional[float] = None,
    sigma: Optional[float] = None,
    t_end: float = 300.0,
    *,
    law: Optional[DelayLaw] = None,
    dt: float = 0.01,
    r0: Tuple[float, float] = (0.0, 0.0),
    v0: Tuple[float, float] = (0.1, 0.0),
    history: str = "constant",
    swirl: float = 0.0,
    tail: float = 1e-13,
    window: Optional[Tuple[float, float]] = None,
    max_memory: int = 1 << 30,
) -> MeanField:
    """Integrates the mean field to t_end (ds_meanfield_*; Ctrl-C raises KeyboardInterrupt)."""
    kw = _law(law, mu, sigma)
    w1, w2 = (-1.0, -1.0) if window is None else (float(window[0]), float(window[1]))
    d = _core._meanfield(
        a, t_end, kw, dt, tuple(r0), tuple(v0), history, swirl, tail, w1, w2, max_memory
    )
    return MeanField(**d)


@dataclasses.dataclass(frozen=True)
class WaveSpectrum:
    """The rightmost roots of the linearisation about a rotating wave (ds_wave_spectrum): the
    trivial roots (0: rotation, +-i omega: translation) flagged in ``kind``, then the K rightmost
    non-trivial ones, by Re descending; ``unstable`` is the certified count of non-trivial roots
    in Re > 0 (argument principle), with multiplicity."""

    roots: np.ndarray  #: complex
    multiplicity: np.ndarray  #: int, the kernel dimension of Delta(root)
    kind: List[str]  #: "nontrivial", "rotation" or "translation"
    residual: np.ndarray  #: smallest over largest singular value of Delta(root)
    vectors: Optional[np.ndarray]  #: count x 2N complex eigenvectors (vectors=True), else None
    unstable: int
    listed_unstable: int
    bound: float  #: every root with Re >= 0 has |lambda| <= bound
    wave_residual: float
    evaluations: int
    expansions: int

    @property
    def nontrivial(self) -> np.ndarray:
        """The non-trivial roots only (complex, rightmost first)."""
        return self.roots[np.asarray(self.kind) == "nontrivial"]


@dataclasses.dataclass(frozen=True)
class WaveBranch:
    """A continuation of the wave in ``name`` (ds_wave_continue): one entry per point; unstable is
    -1 and re, im NaN where the point has no certified spectrum."""

    name: str  #: "sigma", "a", "mu" or "N"
    param: np.ndarray
    omega: np.ndarray
    com_radius: np.ndarray
    mean_distance: np.ndarray
    radius: np.ndarray
    residual: np.ndarray
    fold: np.ndarray  #: bool: a fold lies between the previous point and this one
    unstable: np.ndarray  #: int
    re: np.ndarray  #: the rightmost non-trivial root's real part
    im: np.ndarray  #: and its |imaginary part|
    folds: np.ndarray  #: refined parameter values of the folds
    hopf: np.ndarray  #: and of the Hopf points
    end: str  #: "range", "ceases" or "points"
    loss: str  #: how stability is first lost: "none", "fold", "hopf", "real", "ceases", "start"
    param_c: float  #: where (NaN for loss "none")

    @property
    def sigma_c(self) -> float:
        """param_c: where the wave stops being stable (the issue's sigma_c for name "sigma")."""
        return self.param_c


@dataclasses.dataclass(frozen=True)
class Wave:
    """A rotating wave r_i(t) = c + R(omega t) rho_i of one delay realisation (ds_wave_find), with
    its spectrum and its continuation when asked (``delayswarm.wave``)."""

    start: str  #: "collapsed", "splay" or "state"
    omega: float
    rho: np.ndarray  #: N x 2, the agents about the centre in the co-rotating frame
    center: Tuple[float, float]
    com_radius: float
    mean_distance: float
    radius: float
    residual: float  #: max |g| of the co-rotating equations
    iterations: int
    history: np.ndarray  #: max |g| at each Newton iterate, the start first
    spectrum: Optional[WaveSpectrum]  #: None with roots=0 or when not certified
    spectrum_error: str  #: why the spectrum is None although asked ("" otherwise)
    branch: Optional[WaveBranch]  #: the continuation (cont=...), else None

    @property
    def unstable(self) -> Optional[int]:
        """The certified count of unstable non-trivial roots (None without a spectrum)."""
        return None if self.spectrum is None else self.spectrum.unstable


_WAVE_OWN = ("start", "state", "tol", "max_iter", "roots", "vectors", "cont", "to", "points",
             "stability_every")


def wave(
    swarm: Optional[Swarm] = None,
    *,
    start: Optional[str] = None,
    state: Any = None,
    tol: float = 1e-10,
    max_iter: int = 40,
    roots: int = 20,
    vectors: bool = False,
    cont: Optional[str] = None,
    to: Optional[float] = None,
    points: int = 100,
    stability_every: int = 1,
    **params: Any,
) -> Wave:
    """The rotating wave of one delay realisation by Newton (the library's ds_wave_find, as
    ``delayswarm wave`` computes it, bit for bit), its spectrum and its continuation.

    The realisation is a Swarm's (``swarm``: its delays, graph and parameters; the start is then
    its current state, start "state") or the model of the Swarm keywords in ``params`` (``n``,
    ``a``, ``mu``, ``sigma``, ``delay_seed``, ...), the start "collapsed" (the mean field's
    rotating solution, the default), "splay" (one ring, one direction) or "state" with
    ``state`` an N x 4 array (x, y, vx, vy). tol and max_iter: Newton's. roots: the rightmost
    K roots of the linearisation and the certified count of unstable ones (0: no spectrum;
    vectors=True adds the eigenvectors). cont ("sigma", "a", "mu" or "N") with ``to``: the
    continuation from the model's value of that parameter to ``to`` over ``points`` points,
    the spectrum at every ``stability_every``-th point (with roots > 0), its folds, Hopf points
    and where the wave stops being stable (WaveBranch.sigma_c).

    Refused values raise ParameterError naming the keyword (the library's own checks, as on the
    command line); a start that does not converge LookupError with the last residual; Ctrl-C
    KeyboardInterrupt (the computation polls it).
    """
    if swarm is not None and params:
        raise TypeError(
            "wave(): a Swarm brings its own parameters; got also " + ", ".join(sorted(params))
        )
    try:
        d = _core._wave(
            swarm, params or None, start, state, float(tol), int(max_iter), int(roots),
            bool(vectors), cont, math.nan if to is None else float(to), int(points),
            int(stability_every),
        )
    except TypeError as e:
        raise _near(e, [p.name for p in parameters()] + list(_ARRAYS) + list(_WAVE_OWN)) from None
    spec = None if d["spectrum"] is None else WaveSpectrum(**d["spectrum"])
    branch = None if d["branch"] is None else WaveBranch(**d["branch"])
    w = d["wave"]
    return Wave(start=d["start"], spectrum=spec, spectrum_error=d["spectrum_error"],
                branch=branch, **w)
