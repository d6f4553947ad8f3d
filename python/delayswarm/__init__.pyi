# SPDX-License-Identifier: BSD-3-Clause
# Type stubs of the delayswarm package (the extension delayswarm._core and its wrappers).
from typing import Any, Callable, Dict, List, Literal, NamedTuple, Optional, Sequence, Tuple, Union

import os

import numpy as np
import numpy.typing as npt

from . import h5md as h5md

version: str
MAX_THREADS: int
STATES: Tuple[str, ...]
STOP_REASONS: Tuple[str, ...]

class ParameterError(ValueError):
    field: str

class Parameter:
    name: str
    type: str
    default: Any
    kinds: int
    choices: Tuple[str, ...]
    delay_law: bool

def parameters() -> List[Parameter]: ...

class Observables:
    time: float
    com: Tuple[float, float]
    com_vel: Tuple[float, float]
    mean_distance: float
    polarization: float
    angular_momentum: float
    mean_speed: float
    n_ccw: int
    n_cw: int

class Summary:
    t1: float
    t2: float
    samples: int
    mean_distance: float
    com_speed: float
    com_vel_mean: Tuple[float, float]
    polarization: float
    angular_momentum: float
    mean_speed: float
    state: str
    ring_time: float
    compact_time: float
    ring_exits: int
    compact_exits: int

class Lyapunov:
    exponents: npt.NDArray[np.float64]
    stderr: npt.NDArray[np.float64]
    intervals: int
    batches: int
    interval: float
    t1: float
    t2: float

StopReason = Literal["none", "finished", "diverged", "interrupted"]
ArrayLike = npt.ArrayLike
#: progress=: None/False, True (tqdm if installed, else lines on stderr) or a callable(done, total)
Progress = Union[None, bool, Callable[[float, float], Any]]

class Frames(NamedTuple):
    t: npt.NDArray[np.float64]
    positions: npt.NDArray[np.float64]
    velocities: npt.NDArray[np.float64]

def __dir__() -> List[str]: ...

class Swarm:
    def __init__(
        self,
        *,
        n: int = ...,
        a: float = ...,
        mu: float = ...,
        sigma: float = ...,
        delay_min: float = ...,
        delay_max: float = ...,
        delay_kind: str = ...,
        alpha: float = ...,
        beta: float = ...,
        dt: float = ...,
        seed: int = ...,
        delay_seed: int = ...,
        box: float = ...,
        threads: int = ...,
        max_memory: int = ...,
        delays: Optional[ArrayLike] = ...,
        initial: Optional[ArrayLike] = ...,
        graph_matrix: Optional[ArrayLike] = ...,
        samples: Optional[ArrayLike] = ...,
        **params: Any,
    ) -> None: ...
    @classmethod
    def restart(cls, path: Union[str, "os.PathLike[str]"], max_memory: int = ...) -> "Swarm": ...
    def step(self, k: int = ...) -> None: ...
    def integrate(
        self,
        t_end: float,
        callback: Optional[Callable[["Swarm"], Any]] = ...,
        every: int = ...,
        progress: Progress = ...,
    ) -> StopReason: ...
    def run(self, t_eval: Sequence[float], progress: Progress = ...) -> Frames: ...
    def observe(self) -> Observables: ...
    def summary(
        self, ring_fraction: float = ..., speed_tol: float = ..., alignment: float = ...
    ) -> Summary: ...
    def set_window(self, t1: float, t2: float) -> None: ...
    def lyapunov_start(
        self, k: int, interval: float = ..., seed: int = ..., batches: int = ...
    ) -> None: ...
    def lyapunov(self) -> Lyapunov: ...
    def set_threads(self, k: int) -> None: ...
    def checkpoint(self, path: Union[str, "os.PathLike[str]"]) -> None: ...
    @property
    def t(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def n(self) -> int: ...
    @property
    def stop_reason(self) -> StopReason: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @property
    def delays(self) -> npt.NDArray[np.float64]: ...
    @property
    def params(self) -> Dict[str, Any]: ...

def sweep(
    n: Union[int, Sequence[int]] = ...,
    a: Union[float, Sequence[float]] = ...,
    mu: Union[float, Sequence[float], None] = ...,
    sigma: Union[float, Sequence[float], None] = ...,
    realizations: int = ...,
    t_end: float = ...,
    *,
    ics: int = ...,
    seed: int = ...,
    delay_seed: int = ...,
    per_run_initial: bool = ...,
    box: float = ...,
    dt: float = ...,
    window: Optional[Tuple[float, float]] = ...,
    delay_min: float = ...,
    delay_max: float = ...,
    ring_fraction: float = ...,
    speed_tol: float = ...,
    alignment: float = ...,
    max_memory: int = ...,
    threads: int = ...,
    axes: Optional[Dict[str, Sequence[float]]] = ...,
    as_frame: bool = ...,
    progress: Progress = ...,
    **model: Any,
) -> Any: ...

class DelayLaw:
    kind: str
    mean: float
    variance: float
    fields: Dict[str, Any]
    def __init__(self, kind: str = ..., **fields: Any) -> None: ...
    def pdf(self, tau: ArrayLike) -> Any: ...
    def cdf(self, tau: ArrayLike) -> Any: ...
    def quantile(self, u: ArrayLike) -> Any: ...
    def laplace(self, lam: ArrayLike, exact: bool = ...) -> Any: ...
    @property
    def sd(self) -> float: ...

class Stability:
    roots: npt.NDArray[np.complex128]
    residual: npt.NDArray[np.float64]
    unstable: int
    trivial: complex
    bound: float
    nodes: int

def stability(
    a: float,
    mu: Optional[float] = ...,
    sigma: Optional[float] = ...,
    *,
    law: Optional[DelayLaw] = ...,
    delay_min: Optional[float] = ...,
    delay_max: Optional[float] = ...,
    shift: float = ...,
    nodes: int = ...,
    tail: float = ...,
) -> Stability: ...

class Curve:
    kind: str
    n: int
    omega: npt.NDArray[np.float64]
    a: npt.NDArray[np.float64]
    mu: npt.NDArray[np.float64]
    max_deviation: float
    part: Tuple[float, float, float]

def bifurcation(
    sigma: float = ...,
    *,
    law: Optional[DelayLaw] = ...,
    delay_min: float = ...,
    delay_max: float = ...,
    n_max: int = ...,
    a_max: float = ...,
    mu_max: float = ...,
    points: int = ...,
    part_tol: float = ...,
    exact: bool = ...,
) -> List[Curve]: ...

class MeanField:
    t: npt.NDArray[np.float64]
    R: npt.NDArray[np.float64]
    V: npt.NDArray[np.float64]
    summary: Dict[str, Any]
    stop_reason: str

def meanfield(
    a: float,
    mu: Optional[float] = ...,
    sigma: Optional[float] = ...,
    t_end: float = ...,
    *,
    law: Optional[DelayLaw] = ...,
    dt: float = ...,
    r0: Tuple[float, float] = ...,
    v0: Tuple[float, float] = ...,
    history: str = ...,
    swirl: float = ...,
    tail: float = ...,
    window: Optional[Tuple[float, float]] = ...,
    max_memory: int = ...,
) -> MeanField: ...

class WaveSpectrum:
    roots: npt.NDArray[np.complex128]
    multiplicity: npt.NDArray[np.intc]
    kind: List[str]
    residual: npt.NDArray[np.float64]
    vectors: Optional[npt.NDArray[np.complex128]]
    unstable: int
    listed_unstable: int
    bound: float
    wave_residual: float
    evaluations: int
    expansions: int
    @property
    def nontrivial(self) -> npt.NDArray[np.complex128]: ...

class WaveBranch:
    name: str
    param: npt.NDArray[np.float64]
    omega: npt.NDArray[np.float64]
    com_radius: npt.NDArray[np.float64]
    mean_distance: npt.NDArray[np.float64]
    radius: npt.NDArray[np.float64]
    residual: npt.NDArray[np.float64]
    fold: npt.NDArray[np.bool_]
    unstable: npt.NDArray[np.intc]
    re: npt.NDArray[np.float64]
    im: npt.NDArray[np.float64]
    folds: npt.NDArray[np.float64]
    hopf: npt.NDArray[np.float64]
    end: str
    loss: str
    param_c: float
    @property
    def sigma_c(self) -> float: ...

class Wave:
    start: str
    omega: float
    rho: npt.NDArray[np.float64]
    center: Tuple[float, float]
    com_radius: float
    mean_distance: float
    radius: float
    residual: float
    iterations: int
    history: npt.NDArray[np.float64]
    spectrum: Optional[WaveSpectrum]
    spectrum_error: str
    branch: Optional[WaveBranch]
    @property
    def unstable(self) -> Optional[int]: ...

def wave(
    swarm: Optional[Swarm] = ...,
    *,
    start: Optional[Literal["collapsed", "splay", "state"]] = ...,
    state: Optional[npt.ArrayLike] = ...,
    tol: float = ...,
    max_iter: int = ...,
    roots: int = ...,
    vectors: bool = ...,
    cont: Optional[Literal["sigma", "a", "mu", "N"]] = ...,
    to: Optional[float] = ...,
    points: int = ...,
    stability_every: int = ...,
    **params: Any,
) -> Wave: ...
