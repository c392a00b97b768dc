"""Redundancy of a layout: parity space, fault detectability and isolability, failure combinatorics,
a parity (GLR) fault detection and isolation scheme with reconfiguration, and CasADi fault-tolerance
objectives for the optimiser.

Pure numerics (numpy, scipy.stats, casadi); no I/O, no printing.

Parity space
------------
With the (scaled) observation matrix H (N x m) of a decoding model and r = rank H (numerical rank as
in :mod:`layout_opt.model.indices`), the parity space is the left null space: V (N x p), p = N - r,
orthonormal columns, V^T H = 0, taken from the last N - r left singular vectors of H. The readings
A = H x + e + b e_i (noise e, a fault of size b in sensor i) give the parity vector

    y = V^T A = V^T e + b v_i,      v_i = row i of V (sensor i's fault signature).

V is unique up to an orthogonal p x p rotation, so only basis-free quantities are reported:

    P = V V^T = I - H H^+,   |v_i|^2 = P_ii,   cos(theta_ij) = P_ij / sqrt(P_ii P_jj).

A fault in i is detectable iff v_i != 0 (P_ii > 0); faults in i and j are distinguishable iff v_i and
v_j are not parallel (|cos theta_ij| < 1). P is smooth in the layout wherever the rank of H is
constant, which is what the design constraint :func:`isolability_function` uses.

Failure combinatorics
---------------------
For k failed sensors, a pattern (the set of k removed rows) leaves the model **solvable** when every
unknown that the model identifies with all N sensors is still identifiable from the remaining rows
(e_k in the row space of the reduced H, the test of :func:`layout_opt.model.evaluate_model`). When H
has full column rank this is "the reduced H keeps full column rank" (the paper's definition of a
solvable combination); when the nuisance block is rank-deficient (models 11 and 12 on layouts whose
squared-rate coefficients vanish) it is "the same unknowns stay identifiable". The weaker count
``motion_solvable`` asks only that (f, alpha) stay identifiable. The GDOP of a pattern is the
model's effective GDOP (nuisance projected out) on the remaining sensors.

For H of full column rank, the determinant lemma ties failures to the parity space:
det(H^T H - H_S^T H_S) = det(H^T H) det(P_SS), so the rows S can fail iff the principal minor
det P_SS != 0. Hence a single failure of i is survivable iff i is detectable (P_ii > 0), and every
pair of failures is survivable iff every single fault is isolable (P_ii P_jj - P_ij^2 > 0): a layout
tolerates two failures exactly when it isolates single faults (checked in the tests).

Fault detection and isolation
-----------------------------
With white reading noise of standard deviation sigma, y ~ N(b v_i, sigma^2 I_p). Detection:
|y|^2 / sigma^2 > chi2_p^-1(1 - P_FA) (false-alarm rate P_FA exactly, under a correct model). The
detection probability of a fault b in sensor i is 1 - F_ncx2(threshold; p, (b |v_i| / sigma)^2).
Isolation: the GLR of "fault in sensor j of unknown size" is (v_j^T y)^2 / (|v_j|^2 sigma^2); the
isolated sensor is the arg max over the detectable sensors. Once a sensor is isolated it is
excluded (latched) and the unknowns are decoded from the remaining N - 1 readings.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from .model import (
    DEFAULT_RTOL,
    MODELS,
    Layout,
    decoder,
    evaluate_model,
    observation_matrix,
    specific_force_field,
)

__all__ = [
    "DETECT_TOL",
    "ISOLATE_TOL",
    "ParityAnalysis",
    "FailureCount",
    "FailureAnalysis",
    "Motion",
    "FaultSimulation",
    "ParityTest",
    "parity_basis",
    "parity_analysis",
    "failure_analysis",
    "detection_probability",
    "simulate_fdi",
    "clean_readings",
    "motion_arrays",
    "remove_sensors",
    "pair_indices",
    "default_model",
    "report_dict",
    "report_text",
    "SOLVABLE_DEFINITION",
    "worst_single_failure_gdop_function",
    "isolability_function",
    "single_failure_gdop",
]

DETECT_TOL = 1e-6  # a parity vector counts as zero when |v_i| <= DETECT_TOL (|v_i| <= 1 always)
ISOLATE_TOL = 1e-6  # v_i, v_j count as parallel when |cos theta_ij| >= 1 - ISOLATE_TOL
IDENT_TOL = 1e-6  # as in evaluate_model: e_k identifiable when |(I - P_row) e_k|^2 < IDENT_TOL
MAX_PATTERNS = 100_000


def _spec(model: str):
    try:
        return MODELS[str(model)]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}") from None


def _rank_mask(s: np.ndarray, rtol: float) -> np.ndarray:
    """Boolean mask of singular values that count (last axis sorted descending), as in indices._rank."""
    if s.shape[-1] == 0:
        return np.zeros(s.shape, dtype=bool)
    return s > rtol * np.maximum(1.0, s[..., :1])


# ----------------------------------------------------------------------------------------------------
# Parity space
# ----------------------------------------------------------------------------------------------------


def parity_basis(h: np.ndarray, *, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """Orthonormal basis V of the left null space of ``h``.

    Parameters
    ----------
    h : ndarray, shape (N, m)
        Observation matrix (dimensionless columns).
    rtol : float
        A singular value counts when it exceeds ``rtol * max(1, s_max)``.

    Returns
    -------
    ndarray, shape (N, N - rank h)
        V with V^T V = I and V^T h = 0 (to rounding).
    """
    h = np.asarray(h, dtype=float)
    u, s, _ = np.linalg.svd(h, full_matrices=True)
    r = int(np.sum(_rank_mask(s, rtol)))
    return u[:, r:]


@dataclass(frozen=True)
class ParityAnalysis:
    """Parity space of one layout under one decoding model.

    Attributes
    ----------
    model : str
    names : tuple of str
        Sensor names, length N.
    rank : int
        Numerical rank of H.
    basis : ndarray, shape (N, p)
        V, orthonormal, V^T H = 0; row i is sensor i's parity vector (basis-dependent).
    projector : ndarray, shape (N, N)
        P = V V^T = I - H H^+ (basis-free).
    norms : ndarray, shape (N,)
        |v_i| = sqrt(P_ii) in [0, 1].
    cos : ndarray, shape (N, N)
        cos(theta_ij) = P_ij / sqrt(P_ii P_jj) (0 where either vector is zero; 1 on the diagonal).
    detectable : tuple of bool
        |v_i| > ``detect_tol``.
    groups : tuple of tuple of int
        Classes (size >= 2) of detectable sensors whose parity vectors are parallel
        (|cos| >= 1 - ``isolate_tol``): a fault in one cannot be told from a fault in another.
    min_angle_deg : float
        Smallest angle between the lines of two detectable parity vectors [deg] (nan if fewer than
        two detectable sensors; 0 when some pair is parallel).
    model_valid : bool
        The model's assumption holds for the layout (see ``evaluate_model``).
    """

    model: str
    names: tuple[str, ...]
    rank: int
    basis: np.ndarray
    projector: np.ndarray
    norms: np.ndarray
    cos: np.ndarray
    detectable: tuple[bool, ...]
    groups: tuple[tuple[int, ...], ...]
    min_angle_deg: float
    model_valid: bool
    detect_tol: float = DETECT_TOL
    isolate_tol: float = ISOLATE_TOL

    @property
    def dim(self) -> int:
        """Parity-space dimension p = N - rank."""
        return int(self.basis.shape[1])

    @property
    def isolable(self) -> bool:
        """Every single fault is detectable and distinguishable from every other single fault."""
        return all(self.detectable) and not self.groups

    @property
    def undetectable(self) -> tuple[int, ...]:
        return tuple(i for i, d in enumerate(self.detectable) if not d)

    def group_names(self) -> list[list[str]]:
        return [[self.names[i] for i in g] for g in self.groups]


def parity_analysis(
    layout: Layout,
    model: str,
    *,
    rtol: float = DEFAULT_RTOL,
    detect_tol: float = DETECT_TOL,
    isolate_tol: float = ISOLATE_TOL,
) -> ParityAnalysis:
    """Parity space, detectability and isolability of single faults of ``layout`` under ``model``."""
    spec = _spec(model)
    if not (0 < detect_tol < 1 and 0 < isolate_tol < 1):
        raise ValueError(f"tolerances must lie in (0, 1), got detect_tol={detect_tol}, "
                         f"isolate_tol={isolate_tol}")
    h = observation_matrix(layout, spec.name)
    v = parity_basis(h, rtol=rtol)
    p = v @ v.T
    norms = np.sqrt(np.clip(np.diag(p), 0.0, None))
    det = norms > detect_tol
    safe = np.where(det, norms, 1.0)
    cos = p / np.outer(safe, safe)
    cos[~det, :] = 0.0
    cos[:, ~det] = 0.0
    np.fill_diagonal(cos, 1.0)
    cos = np.clip(cos, -1.0, 1.0)
    groups = _parallel_classes(cos, det, isolate_tol)
    idx = np.flatnonzero(det)
    if idx.size >= 2:
        c = np.abs(cos[np.ix_(idx, idx)])
        np.fill_diagonal(c, 0.0)
        min_angle = math.degrees(math.acos(min(1.0, float(c.max()))))
    else:
        min_angle = math.nan
    rep = evaluate_model(layout, spec.name, rtol=rtol)
    for arr in (v, p, norms, cos):
        arr.setflags(write=False)
    return ParityAnalysis(
        model=spec.name,
        names=layout.names,
        rank=layout.n - v.shape[1],
        basis=v,
        projector=p,
        norms=norms,
        cos=cos,
        detectable=tuple(bool(x) for x in det),
        groups=groups,
        min_angle_deg=min_angle,
        model_valid=rep.valid,
        detect_tol=detect_tol,
        isolate_tol=isolate_tol,
    )


def _parallel_classes(cos: np.ndarray, det: np.ndarray, tol: float) -> tuple[tuple[int, ...], ...]:
    """Connected components (size >= 2) of the 'parallel' relation among detectable sensors."""
    n = cos.shape[0]
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    par = (np.abs(cos) >= 1.0 - tol) & det[:, None] & det[None, :]
    for i, j in zip(*np.nonzero(np.triu(par, 1)), strict=True):
        parent[find(int(i))] = find(int(j))
    classes: dict[int, list[int]] = {}
    for i in range(n):
        if det[i]:
            classes.setdefault(find(i), []).append(i)
    return tuple(sorted(tuple(c) for c in classes.values() if len(c) >= 2))


# ----------------------------------------------------------------------------------------------------
# Failure combinatorics
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FailureCount:
    """Failure patterns of k sensors.

    Attributes
    ----------
    k : int
        Number of failed sensors.
    total : int
        C(N, k).
    evaluated : int
        Patterns evaluated (= total when ``exact``, else a seeded uniform sample, with replacement).
    exact : bool
        Every pattern was enumerated.
    solvable : int
        Evaluated patterns after which every unknown identified by the full layout stays identifiable.
    motion_solvable : int
        Evaluated patterns after which (f, alpha) stay identifiable.
    worst_gdop, mean_gdop : float
        Largest and mean effective GDOP over the solvable patterns (inf / nan when none).
    worst_pattern : tuple of int
        The failed sensors of the worst solvable pattern (empty when none).
    """

    k: int
    total: int
    evaluated: int
    exact: bool
    solvable: int
    motion_solvable: int
    worst_gdop: float
    mean_gdop: float
    worst_pattern: tuple[int, ...]

    @property
    def all_solvable(self) -> bool:
        return self.solvable == self.evaluated


@dataclass(frozen=True)
class FailureAnalysis:
    """Failure combinatorics of a layout under a model (see the module docstring for 'solvable')."""

    model: str
    names: tuple[str, ...]
    gdop: float
    identifiable: tuple[bool, ...]
    counts: tuple[FailureCount, ...]
    max_patterns: int
    seed: int | None

    @property
    def tolerates(self) -> int:
        """Largest k such that every pattern of k failures (for k' <= k) leaves the model solvable.

        Only exact counts prove it; a sampled k never raises the value.
        """
        t = 0
        for c in self.counts:
            if c.exact and c.all_solvable:
                t = c.k
            else:
                break
        return t


def _combinations(n: int, k: int) -> np.ndarray:
    if k == 0:
        return np.zeros((1, 0), dtype=np.intp)
    return np.fromiter(itertools.chain.from_iterable(itertools.combinations(range(n), k)),
                       dtype=np.intp, count=math.comb(n, k) * k).reshape(-1, k)


def _kept_rows(n: int, removed: np.ndarray) -> np.ndarray:
    keep = np.ones((removed.shape[0], n), dtype=bool)
    np.put_along_axis(keep, removed, False, axis=1)
    return np.nonzero(keep)[1].reshape(removed.shape[0], n - removed.shape[1])


def _batch_eval(h: np.ndarray, kept: np.ndarray, rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Identifiability (P, m) and effective GDOP (P,) of H restricted to each row set ``kept`` (P, n_k).

    Vectorised versions of evaluate_model's identifiability test and of gdop_indices applied to
    J~ = (I - U_Q U_Q^T) J, U_Q the left singular vectors of the kept nuisance block.
    """
    hs = h[kept]  # (P, n_k, m)
    _, s, vt = np.linalg.svd(hs, full_matrices=False)
    mask = _rank_mask(s, rtol)  # (P, min)
    resid = 1.0 - np.einsum("pr,prk->pk", mask.astype(float), vt**2)
    ident = resid < IDENT_TOL
    js = hs[:, :, :6]
    qs = hs[:, :, 6:]
    if qs.shape[2]:
        uq, sq, _ = np.linalg.svd(qs, full_matrices=False)
        uq = uq * _rank_mask(sq, rtol)[:, None, :]
        js = js - uq @ np.einsum("pnr,pnc->prc", uq, js)
    m = np.einsum("pni,pnj->pij", js, js)
    ev = np.linalg.eigvalsh(m)[:, ::-1]
    full = np.all(_rank_mask(np.clip(ev, 0.0, None), rtol), axis=1)
    with np.errstate(divide="ignore"):
        tr = np.where(full, np.sum(1.0 / np.where(full[:, None], ev, 1.0), axis=1), np.inf)
    return ident, np.sqrt(tr)


def failure_analysis(
    layout: Layout,
    model: str,
    *,
    k_max: int | None = None,
    max_patterns: int = MAX_PATTERNS,
    rng: np.random.Generator | int | None = 0,
    rtol: float = DEFAULT_RTOL,
    chunk: int = 20_000,
) -> FailureAnalysis:
    """Solvability and GDOP after every pattern of k = 1, 2, ... sensor failures.

    Parameters
    ----------
    layout : Layout
    model : {"6", "9", "11", "12"}
    k_max : int, optional
        Largest k examined (default N - 6: (f, alpha) need six readings). Enumeration stops early at
        the first exactly enumerated k with no motion-solvable pattern (a superset of an unsolvable
        pattern is unsolvable).
    max_patterns : int
        Enumerate all C(N, k) patterns up to this many; beyond, evaluate this many uniformly drawn
        patterns (with replacement) from ``rng``.
    rng : numpy.random.Generator, int or None
        Only used when sampling.

    Returns
    -------
    FailureAnalysis
    """
    spec = _spec(model)
    if max_patterns < 1:
        raise ValueError(f"max_patterns must be >= 1, got {max_patterns}")
    n = layout.n
    kmax = n - 6 if k_max is None else int(k_max)
    if not 0 <= kmax <= n - 1:
        raise ValueError(f"k_max must lie in 0..{n - 1}, got {k_max}")
    seed = rng if isinstance(rng, int) else None
    gen = np.random.default_rng(rng)
    h = observation_matrix(layout, spec.name)
    full_ident, full_gdop = _batch_eval(h, np.arange(n)[None, :], rtol)
    need = full_ident[0]
    counts = []
    for k in range(1, kmax + 1):
        total = math.comb(n, k)
        exact = total <= max_patterns
        if exact:
            removed = _combinations(n, k)
        else:
            removed = np.sort(np.argsort(gen.random((max_patterns, n)), axis=1)[:, :k], axis=1)
        ident = np.empty((removed.shape[0], h.shape[1]), dtype=bool)
        gd = np.empty(removed.shape[0])
        for a in range(0, removed.shape[0], chunk):
            i_, g_ = _batch_eval(h, _kept_rows(n, removed[a:a + chunk]), rtol)
            ident[a:a + chunk], gd[a:a + chunk] = i_, g_
        solv = np.all(ident | ~need[None, :], axis=1)
        motion = np.all(ident[:, :6], axis=1)
        if np.any(solv):
            g = np.where(solv, gd, -np.inf)
            w = int(np.argmax(g))
            worst, mean, pat = float(g[w]), float(np.mean(gd[solv])), tuple(int(x) for x in removed[w])
        else:
            worst, mean, pat = math.inf, math.nan, ()
        counts.append(FailureCount(k, total, int(removed.shape[0]), exact, int(solv.sum()), int(motion.sum()),
                                   worst, mean, pat))
        if exact and not motion.any():
            break
    return FailureAnalysis(spec.name, layout.names, float(full_gdop[0]), tuple(bool(x) for x in need),
                           tuple(counts), max_patterns, seed)


def remove_sensors(layout: Layout, removed) -> Layout:
    """``layout`` without the sensors at the indices ``removed`` (names kept for the others)."""
    rem = set(int(i) for i in removed)
    keep = [i for i in range(layout.n) if i not in rem]
    if not keep:
        raise ValueError("cannot remove every sensor")
    return layout.replace(positions=layout.positions[keep], axes=layout.axes[keep],
                          names=tuple(layout.names[i] for i in keep))


# ----------------------------------------------------------------------------------------------------
# Fault detection and isolation
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ParityTest:
    """Parity-space GLR test for single faults.

    Parameters
    ----------
    basis : ndarray, shape (N, p)
        Orthonormal parity basis V (``parity_basis``), p >= 1.
    sigma : float
        Reading noise standard deviation [m/s^2].
    false_alarm : float
        Design false-alarm probability per sample, in (0, 1).
    detectable : ndarray of bool, shape (N,)
        Sensors that may be isolated (default |v_i| > DETECT_TOL).
    """

    basis: np.ndarray
    sigma: float
    false_alarm: float
    detectable: np.ndarray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        v = np.array(self.basis, dtype=float)
        if v.ndim != 2 or v.shape[1] < 1:
            raise ValueError(f"the parity space is empty (shape {v.shape}): no redundancy, no detection")
        if not (math.isfinite(self.sigma) and self.sigma > 0):
            raise ValueError(f"sigma must be a positive noise level [m/s^2], got {self.sigma!r}")
        if not 0 < self.false_alarm < 1:
            raise ValueError(f"false_alarm must lie in (0, 1), got {self.false_alarm!r}")
        norms = np.linalg.norm(v, axis=1)
        det = norms > DETECT_TOL if self.detectable is None else np.asarray(self.detectable, dtype=bool)
        v.setflags(write=False)
        object.__setattr__(self, "basis", v)
        object.__setattr__(self, "detectable", det)
        object.__setattr__(self, "sigma", float(self.sigma))

    @property
    def dof(self) -> int:
        return int(self.basis.shape[1])

    @property
    def threshold(self) -> float:
        """chi2_p^-1(1 - P_FA): the alarm level of |y|^2 / sigma^2."""
        return float(stats.chi2.isf(self.false_alarm, self.dof))

    def statistics(self, readings: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Detection statistic, alarm and isolated sensor for readings of shape (..., N) [m/s^2].

        Returns
        -------
        d : ndarray, shape (...)
            |V^T A|^2 / sigma^2 (chi2_p under no fault).
        alarm : ndarray of bool, shape (...)
            d > threshold.
        isolated : ndarray of int, shape (...)
            arg max_i over detectable sensors of (v_i^T y)^2 / |v_i|^2.
        """
        y = np.asarray(readings, dtype=float) @ self.basis  # (..., p)
        d = np.sum(y**2, axis=-1) / self.sigma**2
        v = self.basis
        norms2 = np.sum(v**2, axis=1)
        g = (y @ v.T) ** 2 / np.where(self.detectable, norms2, 1.0)  # (..., N) GLR per sensor (x sigma^2)
        g = np.where(self.detectable, g, -np.inf)
        return d, d > self.threshold, np.argmax(g, axis=-1)


def detection_probability(norm: float | np.ndarray, fault: float, *, sigma: float, dof: int,
                          false_alarm: float) -> np.ndarray:
    """Per-sample probability that |y|^2/sigma^2 exceeds the threshold with a fault ``fault`` [m/s^2]
    in a sensor of parity norm ``norm``: 1 - F_ncx2(chi2_p^-1(1 - P_FA); p, (fault |v_i| / sigma)^2)."""
    thr = stats.chi2.isf(false_alarm, dof)
    lam = (np.asarray(norm, dtype=float) * fault / sigma) ** 2
    return stats.ncx2.sf(thr, dof, np.maximum(lam, 1e-300))


@dataclass(frozen=True)
class Motion:
    """A rigid-body excitation, sampled at ``rate`` [Hz]: constant plus sinusoid.

    w(t) = w0 + w1 sin(2 pi freq t) [rad/s], alpha = w' = 2 pi freq w1 cos(2 pi freq t) [rad/s^2],
    f(t) = g + a1 sin(2 pi freq t) [m/s^2] (f = p'' + g, gravity ``g`` fixed in the body).
    ``w1 = a1 = 0`` gives constant motion.
    """

    w0: tuple[float, float, float] = (0.5, -0.3, 0.8)
    w1: tuple[float, float, float] = (1.0, 0.5, -0.7)
    a1: tuple[float, float, float] = (2.0, -1.0, 0.5)
    g: tuple[float, float, float] = (0.0, 0.0, 9.80665)
    freq: float = 2.0
    rate: float = 200.0

    def __post_init__(self) -> None:
        for name in ("w0", "w1", "a1", "g"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3 or not all(map(math.isfinite, v)):
                raise ValueError(f"{name} must be three finite numbers, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        if not (self.freq >= 0 and self.rate > 0):
            raise ValueError(f"freq must be >= 0 and rate > 0 [Hz], got {self.freq}, {self.rate}")

    def sample(self, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """f, alpha, w at t = 0, 1/rate, ...; each shape (samples, 3)."""
        t = np.arange(samples) / self.rate
        ph = 2 * math.pi * self.freq * t
        sn, cs = np.sin(ph)[:, None], np.cos(ph)[:, None]
        w = np.array(self.w0) + np.array(self.w1) * sn
        alpha = 2 * math.pi * self.freq * np.array(self.w1) * cs
        f = np.array(self.g) + np.array(self.a1) * sn
        return f, alpha, w


def motion_arrays(motion, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """f [m/s^2], alpha [rad/s^2], w [rad/s], each (T, 3), from a :class:`Motion` (sampled ``samples``
    times) or from any states object with ``specific_force``, ``angular_acceleration`` and
    ``angular_velocity`` arrays of shape (S, 3) (e.g. :class:`layout_opt.sensitivity.MotionStates`;
    then T = S and ``samples`` is ignored)."""
    if hasattr(motion, "sample"):
        return motion.sample(samples)
    try:
        arrs = [np.atleast_2d(np.asarray(getattr(motion, k), dtype=float))
                for k in ("specific_force", "angular_acceleration", "angular_velocity")]
    except AttributeError:
        raise TypeError(f"motion must be a Motion or motion states, got {type(motion).__name__}") from None
    if any(a.ndim != 2 or a.shape[1] != 3 or a.shape[0] != arrs[0].shape[0] for a in arrs):
        raise ValueError(f"motion states must be three (S, 3) arrays, got {[a.shape for a in arrs]}")
    return arrs[0], arrs[1], arrs[2]


def clean_readings(layout: Layout, model: str, motion, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Exact readings A_i(t) = u_i . s(r_i, t) [m/s^2], shape (T, N), and truth (f, alpha), (T, 6).

    ``motion``: see :func:`motion_arrays`. For model "6" (rate terms known from elsewhere) the known
    term u_i . w x (w x r_i) is subtracted, as that model's user would.
    """
    f, alpha, w = motion_arrays(motion, samples)
    r = layout.positions
    s = specific_force_field(r, f[:, None, :], alpha[:, None, :], w[:, None, :])  # (T, N, 3)
    a = np.einsum("tni,ni->tn", s, layout.axes)
    if str(model) == "6":
        cen = np.cross(w[:, None, :], np.cross(w[:, None, :], r))
        a = a - np.einsum("tni,ni->tn", cen, layout.axes)
    return a, np.concatenate([f, alpha], axis=1)


@dataclass(frozen=True)
class FaultSimulation:
    """Monte-Carlo of the parity test with injected faults, and reconfiguration.

    Rates are per sample. Arrays indexed [sensor] are for a fault injected in that sensor.

    Attributes
    ----------
    kind : {"bias", "step"}
        "bias": offset ``fault`` on every sample; "step": offset from a random onset sample on.
    fault : float
        Fault size [m/s^2].
    sigma, false_alarm, threshold, dof : as in :class:`ParityTest`.
    false_alarm_rate : float
        Alarm rate on fault-free samples (fault-free runs and, for steps, samples before the onset).
    detection_rate : ndarray, shape (N,)
        Alarm rate on faulty samples.
    detection_expected : ndarray, shape (N,)
        The analytic per-sample detection probability (:func:`detection_probability`).
    isolation_rate : ndarray, shape (N,)
        Among alarmed faulty samples, the fraction isolated to the faulty sensor.
    group_isolation_rate : ndarray, shape (N,)
        ... to the faulty sensor or one indistinguishable from it.
    first_alarm_delay : ndarray, shape (N,)
        Mean number of samples from the fault onset to the first alarm (over runs that alarm).
    error_f_healthy, error_f_faulty, error_f_reconfigured : ndarray, shape (N,)
        RMS |f_hat - f| [m/s^2] on the faulty samples: no fault, fault without FDI, fault with
        FDI (latched exclusion of the sensor isolated at the first alarm, then decoding from the rest).
    error_a_healthy, error_a_faulty, error_a_reconfigured : ndarray, shape (N,)
        The same for alpha [rad/s^2].
    trials, samples, seed : run size and seed.
    """

    model: str
    kind: str
    fault: float
    sigma: float
    false_alarm: float
    threshold: float
    dof: int
    model_valid: bool
    false_alarm_rate: float
    detection_rate: np.ndarray
    detection_expected: np.ndarray
    isolation_rate: np.ndarray
    group_isolation_rate: np.ndarray
    first_alarm_delay: np.ndarray
    error_f_healthy: np.ndarray
    error_f_faulty: np.ndarray
    error_f_reconfigured: np.ndarray
    error_a_healthy: np.ndarray
    error_a_faulty: np.ndarray
    error_a_reconfigured: np.ndarray
    trials: int
    samples: int
    seed: int | None


def _exclusion_decoders(layout: Layout, model: str, rtol: float) -> np.ndarray:
    """D_(-i) embedded in N columns (zero column i): shape (N, 6, N), physical units."""
    n = layout.n
    out = np.zeros((n, 6, n))
    for i in range(n):
        keep = [j for j in range(n) if j != i]
        out[i][:, keep] = decoder(remove_sensors(layout, [i]), model, rtol=rtol)[:6]
    return out


def simulate_fdi(
    layout: Layout,
    model: str,
    *,
    kind: str = "bias",
    fault: float | None = None,
    sigma: float = 1e-3,
    false_alarm: float = 1e-3,
    motion=None,
    trials: int = 100,
    samples: int = 40,
    rng: np.random.Generator | int | None = 0,
    rtol: float = DEFAULT_RTOL,
) -> FaultSimulation:
    """Inject a fault of size ``fault`` [m/s^2] into each sensor in turn and run the parity test.

    Readings are exact kinematics (:func:`clean_readings`) plus white Gaussian noise sigma [m/s^2]
    plus the fault. Vectorised over sensors x trials x samples.

    Parameters
    ----------
    fault : float, optional
        Fault size [m/s^2]; default 6 sigma.
    motion : Motion or motion states, optional
        The excitation (default ``Motion()``); see :func:`motion_arrays` (the sensitivity module's
        ``MotionStates`` work too, and then fix the number of samples).
    trials, samples : int
        Runs per faulty sensor (and fault-free runs), samples per run.
    rng : Generator, int or None
        Noise and step onsets.
    """
    spec = _spec(model)
    if kind not in ("bias", "step"):
        raise ValueError(f"kind must be 'bias' or 'step', got {kind!r}")
    if trials < 1 or samples < 2:
        raise ValueError(f"need trials >= 1 and samples >= 2, got {trials}, {samples}")
    fault = 6.0 * sigma if fault is None else float(fault)
    motion = Motion() if motion is None else motion
    a0, truth = clean_readings(layout, spec.name, motion, samples)  # (T, N), (T, 6)
    samples = a0.shape[0]
    if samples < 2:
        raise ValueError(f"need at least 2 motion samples, got {samples}")
    gen = np.random.default_rng(rng)
    seed = rng if isinstance(rng, int) else None
    par = parity_analysis(layout, spec.name, rtol=rtol)
    test = ParityTest(par.basis, sigma, false_alarm, np.array(par.detectable))
    n = layout.n
    d_full = decoder(layout, spec.name, rtol=rtol)[:6]  # (6, N)
    d_ex = _exclusion_decoders(layout, spec.name, rtol)  # (N, 6, N)

    # Fault-free runs: readings (K, T, N).
    noise0 = sigma * gen.standard_normal((trials, samples, n))
    _, alarm0, _ = test.statistics(a0 + noise0)

    # Faulty runs: (N faulty sensor, K, T, N readings).
    noise = sigma * gen.standard_normal((n, trials, samples, n))
    if kind == "bias":
        onset = np.zeros((n, trials), dtype=int)
    else:
        onset = gen.integers(1, samples, size=(n, trials))
    active = np.arange(samples)[None, None, :] >= onset[:, :, None]  # (N, K, T)
    healthy = a0 + noise
    faulty = healthy + fault * active[..., None] * np.eye(n)[:, None, None, :]
    _, alarm, iso = test.statistics(faulty)

    fa_samples = alarm0.sum() + (alarm & ~active).sum()
    fa_total = alarm0.size + (~active).sum()
    det_rate = _masked_mean(alarm, active)
    sensor = np.arange(n)[:, None, None]
    hit = alarm & active
    iso_ok = _masked_mean(iso == sensor, hit)
    group_of = np.arange(n)
    for g in par.groups:
        group_of[list(g)] = g[0]
    iso_grp = _masked_mean(group_of[iso] == group_of[sensor], hit)

    # Latched reconfiguration: from the first alarm on, exclude the sensor isolated at that alarm.
    any_alarm = alarm.any(axis=2)
    first = np.where(any_alarm, np.argmax(alarm, axis=2), samples)  # (N, K)
    latched = np.take_along_axis(iso, np.minimum(first, samples - 1)[..., None], axis=2)[..., 0]
    delay = np.where(any_alarm & (first >= onset), first - onset, np.nan)
    with np.errstate(invalid="ignore"):
        mean_delay = np.array([np.nanmean(x) if np.any(np.isfinite(x)) else np.nan for x in delay])

    est_healthy = healthy @ d_full.T  # (N, K, T, 6)
    est_faulty = faulty @ d_full.T
    est_ex = np.einsum("skcn,sktn->sktc", d_ex[latched], faulty)
    use_ex = np.arange(samples)[None, None, :] >= first[:, :, None]
    est_rec = np.where(use_ex[..., None], est_ex, est_faulty)

    def rms(est: np.ndarray, cols: slice) -> np.ndarray:
        e2 = np.sum((est[..., cols] - truth[None, None, :, cols]) ** 2, axis=-1)
        return np.sqrt(_masked_mean(e2, active))

    f_, a_ = slice(0, 3), slice(3, 6)
    return FaultSimulation(
        model=spec.name, kind=kind, fault=fault, sigma=float(sigma), false_alarm=float(false_alarm),
        threshold=test.threshold, dof=test.dof, model_valid=par.model_valid,
        false_alarm_rate=float(fa_samples / fa_total),
        detection_rate=det_rate,
        detection_expected=detection_probability(par.norms, fault, sigma=sigma, dof=test.dof,
                                                 false_alarm=false_alarm),
        isolation_rate=iso_ok, group_isolation_rate=iso_grp, first_alarm_delay=mean_delay,
        error_f_healthy=rms(est_healthy, f_), error_f_faulty=rms(est_faulty, f_),
        error_f_reconfigured=rms(est_rec, f_),
        error_a_healthy=rms(est_healthy, a_), error_a_faulty=rms(est_faulty, a_),
        error_a_reconfigured=rms(est_rec, a_),
        trials=int(trials), samples=int(samples), seed=seed,
    )


def _masked_mean(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean of x over the last two axes where mask holds (nan where nothing is masked in)."""
    num = np.sum(np.where(mask, x, 0), axis=(-2, -1))
    den = np.sum(mask, axis=(-2, -1))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.maximum(den, 1), np.nan)


# ----------------------------------------------------------------------------------------------------
# CasADi design objectives
# ----------------------------------------------------------------------------------------------------


def pair_indices(n: int) -> np.ndarray:
    """The (i, j), i < j, pairs in the order of :func:`isolability_function`'s output, shape (n(n-1)/2, 2)."""
    return np.array(list(itertools.combinations(range(n), 2)), dtype=int).reshape(-1, 2)


def _symbolic_h(ca, r, u, a, model: str):
    """Scaled observation matrix H (N x m) of ``model`` in CasADi SX (axes normalised here)."""
    n = r.shape[0]
    un = u / ca.repmat(ca.sqrt(ca.sum2(u**2)), 1, 3)
    cols = [un]
    lever = ca.horzcat(
        r[:, 1] * un[:, 2] - r[:, 2] * un[:, 1],
        r[:, 2] * un[:, 0] - r[:, 0] * un[:, 2],
        r[:, 0] * un[:, 1] - r[:, 1] * un[:, 0],
    )
    cols.append(lever / a)
    ur = ca.sum2(un * r)
    squares = [(un[:, j] * r[:, j] - ur) / a for j in range(3)]
    products = [(un[:, j] * r[:, k] + un[:, k] * r[:, j]) / a for j, k in ((0, 1), (0, 2), (1, 2))]
    if model == "9":
        cols += products
    elif model == "11":
        cols += squares[:2] + products
    elif model == "12":
        cols += squares + products
    h = ca.horzcat(*cols)
    assert h.shape[0] == n
    return h


def _symbolic_inputs(ca, n: int, model: str, beta: float, purpose: str):
    """Checked (spec, r, u, a, H) symbols shared by the CasADi fault-tolerance functions (H scaled by 1/a)."""
    spec = _spec(model)
    if n <= spec.n_unknowns:
        raise ValueError(f"model {spec.name} needs N > {spec.n_unknowns} sensors for {purpose}, got N = {n}")
    if not beta > 0:
        raise ValueError(f"beta must be positive, got {beta}")
    r = ca.SX.sym("positions", n, 3)
    u = ca.SX.sym("axes", n, 3)
    a = ca.SX.sym("size")
    return spec, r, u, a, _symbolic_h(ca, r, u, a, spec.name)


def worst_single_failure_gdop_function(n: int, model: str, *, beta: float = 20.0):
    """CasADi Function of the GDOP after each single sensor failure and a smooth worst case.

    Sherman-Morrison on M = H^T H (H scaled, full column rank assumed): removing row h_i gives

        GDOP_(-i)^2 = tr[(M - h_i h_i^T)^-1]_ff,aa = GDOP^2 + |g_i|^2 / (1 - L_ii),
        g_i = (M^-1 h_i)[:6],   L_ii = h_i^T M^-1 h_i = 1 - P_ii,

    the (f, alpha) block of the inverse, i.e. the effective GDOP of the reduced layout (nuisance
    projected out). It is infinite where sensor i is indispensable (P_ii = 0; floored here at 1e-12, so
    the value is huge but finite). The smooth surrogate
    of max_i g_i (g_i = GDOP_(-i)^2) is the shifted log-sum-exp

        S = c + (1/beta) log sum_i exp(beta (g_i - c)),   c = max_i g_i,
        max_i g_i <= S <= max_i g_i + log(N) / beta,

    whose derivative does not depend on c (softmax weights). Requires H of full column rank: for
    models 11/12 on layouts whose squared-rate columns vanish identically, use model 9.

    Parameters
    ----------
    n : int
        Number of sensors N (> number of unknowns).
    model : {"6", "9", "11", "12"}
    beta : float
        Sharpness of the surrogate (> 0), in 1 / GDOP^2 units.

    Returns
    -------
    casadi.Function
        ``worst_single_failure_gdop(positions[N x 3] m, axes[N x 3], size m) ->
        (worst_gdop2_lse, worst_gdop2, gdop2_without[N x 1])``.
    """
    import casadi as ca

    spec, r, u, a, h = _symbolic_inputs(ca, n, model, beta, "single-failure tolerance")
    minv_ht = ca.solve(h.T @ h, h.T)  # M^-1 H^T, (m x N)
    # (M^-1)_kk = sum_n (M^-1 H^T)_kn^2, since M^-1 H^T H M^-1 = M^-1; GDOP^2 = sum over k < 6.
    gdop2 = ca.sum1(ca.sum2(minv_ht[:6, :] ** 2))
    lev = ca.sum1(h.T * minv_ht).T  # L_ii = h_i^T M^-1 h_i, (N x 1)
    g6 = minv_ht[:6, :]  # column i = (M^-1 h_i)[:6]
    # 1 - L_ii = P_ii >= 0 in exact arithmetic; floored at 1e-12 so that an indispensable sensor gives a
    # huge finite value (~1e12 x |g_i|^2) instead of a rounding-signed infinity.
    without = gdop2 + ca.sum1(g6**2).T / ca.fmax(1 - lev, 1e-12)
    c = ca.mmax(without)
    lse = c + ca.log(ca.sum1(ca.exp(beta * (without - c)))) / beta
    return ca.Function(
        "worst_single_failure_gdop", [r, u, a], [lse, c, without],
        ["positions", "axes", "size"], ["worst_gdop2_lse", "worst_gdop2", "gdop2_without"],
    )


def isolability_function(n: int, model: str, *, beta: float = 50.0):
    """CasADi Function of the squared cosines between the parity vectors of all sensor pairs.

    P = I - H (H^T H)^-1 H^T (H scaled, full column rank assumed), and for i < j in the order of
    :func:`pair_indices`

        c_ij = P_ij^2 / (P_ii P_jj) = cos^2(theta_ij),

    smooth wherever every P_ii > 0. "Every single fault isolable with margin theta_min" is the set of
    constraints c_ij <= cos^2(theta_min) together with P_ii >= delta (detectability), both outputs;
    or, as one constraint, the shifted log-sum-exp of the c_ij (c = max c_ij,
    S = c + log(sum exp(beta (c_ij - c))) / beta, max <= S <= max + log(N(N-1)/2) / beta) <= cos^2(theta_min).

    Parameters
    ----------
    n : int
        Number of sensors N (> number of unknowns of ``model``).
    model : {"6", "9", "11", "12"}
    beta : float
        Sharpness of the log-sum-exp (> 0).

    Returns
    -------
    casadi.Function
        ``isolability(positions[N x 3] m, axes[N x 3], size m) -> (cos2[N(N-1)/2 x 1], p_diag[N x 1],
        cos2_lse, cos2_max)``.
    """
    import casadi as ca

    spec, r, u, a, h = _symbolic_inputs(ca, n, model, beta, "a parity space")
    p = ca.SX.eye(n) - h @ ca.solve(h.T @ h, h.T)
    pairs = pair_indices(n)
    pd = ca.diag(p)
    cos2 = ca.vertcat(*[p[i, j] ** 2 / (pd[i] * pd[j]) for i, j in pairs])
    c = ca.mmax(cos2)
    lse = c + ca.log(ca.sum1(ca.exp(beta * (cos2 - c)))) / beta
    return ca.Function("isolability", [r, u, a], [cos2, pd, lse, c], ["positions", "axes", "size"],
                       ["cos2", "p_diag", "cos2_lse", "cos2_max"])


def single_failure_gdop(layout: Layout, model: str, *, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """Effective GDOP after removing each single sensor, shape (N,) (inf where not solvable)."""
    spec = _spec(model)
    h = observation_matrix(layout, spec.name)
    n = layout.n
    removed = np.arange(n)[:, None]
    _, g = _batch_eval(h, _kept_rows(n, removed), rtol)
    return g


# ----------------------------------------------------------------------------------------------------
# Plain-data reports (the vocabulary of ``layout-opt redundancy --json``) and text tables
# ----------------------------------------------------------------------------------------------------

SOLVABLE_DEFINITION = (
    "a failure pattern is solvable when every unknown that the model identifies with all sensors stays "
    "identifiable from the remaining readings (full column rank of the reduced H when H has full column "
    "rank); motion_solvable: (f, alpha) stay identifiable"
)


def default_model(layout: Layout, *, rtol: float = DEFAULT_RTOL) -> str:
    """The first of models 9, 11, 12 that is valid for ``layout`` and identifies (f, alpha); else "6"
    (rates supplied from elsewhere), the only model left for e.g. six sensors."""
    for name in ("9", "11", "12"):
        rep = evaluate_model(layout, name, rtol=rtol)
        if rep.valid and rep.motion_identifiable:
            return name
    return "6"


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _rounded(x: float, digits: int = 12) -> float | None:
    """Finite floats rounded to ``digits`` significant digits (stable committed files), else None."""
    if not math.isfinite(x):
        return None
    return float(f"{x:.{digits}g}")


def parity_dict(par: ParityAnalysis) -> dict:
    """Parity-space part of the JSON report."""
    return {
        "model": par.model,
        "model_valid": par.model_valid,
        "rank": par.rank,
        "parity_dim": par.dim,
        "sensors": list(par.names),
        "parity_norms": [_rounded(x) for x in par.norms],
        "detectable": list(par.detectable),
        "undetectable": [par.names[i] for i in par.undetectable],
        "isolable": par.isolable,
        "indistinguishable_groups": par.group_names(),
        "min_parity_angle_deg": _rounded(par.min_angle_deg, 9),
        "detect_tol": par.detect_tol,
        "isolate_tol": par.isolate_tol,
    }


def failures_dict(fa: FailureAnalysis) -> dict:
    """Failure-combinatorics part of the JSON report."""
    return {
        "gdop": _rounded(fa.gdop),
        "tolerates": fa.tolerates,
        "solvable_definition": SOLVABLE_DEFINITION,
        "max_patterns": fa.max_patterns,
        "failures": [
            {
                "k": c.k,
                "total": c.total,
                "evaluated": c.evaluated,
                "exact": c.exact,
                "solvable": c.solvable,
                "motion_solvable": c.motion_solvable,
                "worst_gdop": _rounded(c.worst_gdop),
                "mean_gdop": _rounded(c.mean_gdop),
                "worst_pattern": [fa.names[i] for i in c.worst_pattern],
            }
            for c in fa.counts
        ],
    }


def fdi_dict(sim: FaultSimulation, names: tuple[str, ...]) -> dict:
    """One fault kind's simulation results (per-sensor lists in sensor order, plus means)."""

    def lst(x: np.ndarray) -> list:
        return [_rounded(float(v), 6) for v in x]

    def mean(x: np.ndarray) -> float | None:
        x = np.asarray(x, dtype=float)
        return _rounded(float(np.nanmean(x)), 6) if np.any(np.isfinite(x)) else None

    per = {
        "detection_rate": sim.detection_rate,
        "detection_expected": sim.detection_expected,
        "isolation_rate": sim.isolation_rate,
        "group_isolation_rate": sim.group_isolation_rate,
        "first_alarm_delay": sim.first_alarm_delay,
        "error_f_healthy": sim.error_f_healthy,
        "error_f_faulty": sim.error_f_faulty,
        "error_f_reconfigured": sim.error_f_reconfigured,
        "error_a_healthy": sim.error_a_healthy,
        "error_a_faulty": sim.error_a_faulty,
        "error_a_reconfigured": sim.error_a_reconfigured,
    }
    return {
        "kind": sim.kind,
        "model": sim.model,
        "model_valid": sim.model_valid,
        "fault": sim.fault,
        "sigma": sim.sigma,
        "false_alarm": sim.false_alarm,
        "threshold": _rounded(sim.threshold),
        "dof": sim.dof,
        "trials": sim.trials,
        "samples": sim.samples,
        "seed": sim.seed,
        "false_alarm_rate": _rounded(sim.false_alarm_rate, 6),
        "sensors": list(names),
        "mean": {k: mean(v) for k, v in per.items()},
        "per_sensor": {k: lst(v) for k, v in per.items()},
    }


def report_dict(layout: Layout, par: ParityAnalysis, fa: FailureAnalysis,
                fdi: dict[str, FaultSimulation] | None = None) -> dict:
    """The whole ``layout-opt redundancy --json`` object."""
    out = {
        "name": layout.name,
        "n": layout.n,
        "size": layout.size,
        "source": layout.meta.get("source"),
        "status": layout.meta.get("status"),
        **parity_dict(par),
        **failures_dict(fa),
    }
    if fdi:
        out["fdi"] = {k: fdi_dict(s, layout.names) for k, s in fdi.items()}
    return out


def _fmt(x, spec: str = ".4g") -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return "inf" if x > 0 else "-"
    return format(x, spec)


def report_text(data: dict) -> str:
    """A readable table of :func:`report_dict`'s output."""
    lines = [f"{data['name']}: N = {data['n']}, size a = {data['size']} m, "
             f"status: {data.get('status') or '-'} (source: {data.get('source') or '-'})"]
    valid = "" if data["model_valid"] else (
        "  [the model's assumption FAILS for this layout: these results describe a misspecified model]")
    lines.append(f"model {data['model']}: rank {data['rank']}, "
                 f"parity-space dimension {data['parity_dim']}{valid}")
    groups = {s: gi for gi, g in enumerate(data["indistinguishable_groups"], 1) for s in g}
    lines.append("")
    lines.append(f"{'sensor':>8} {'|v_i|':>8} {'detectable':>11} {'group':>6}")
    for s, nv, d in zip(data["sensors"], data["parity_norms"], data["detectable"], strict=True):
        lines.append(f"{s:>8} {_fmt(nv, '.4f'):>8} {('yes' if d else 'NO'):>11} {groups.get(s, '-')!s:>6}")
    lines.append("")
    all_det = all(data["detectable"])
    lines.append(f"every single fault detectable: {'yes' if all_det else 'no'}"
                 + ("" if all_det else f" (undetectable: {', '.join(data['undetectable'])})"))
    lines.append(f"every single fault isolable:   {'yes' if data['isolable'] else 'no'}"
                 f" (smallest angle between parity vectors {_fmt(data['min_parity_angle_deg'], '.3f')} deg)")
    for gi, g in enumerate(data["indistinguishable_groups"], 1):
        lines.append(f"  group {gi}: faults in {', '.join(g)} cannot be told apart")
    lines.append("")
    lines.append(f"failures (GDOP with all sensors {_fmt(data['gdop'], '.4f')}; tolerates any "
                 f"{data['tolerates']} failure(s))")
    lines.append(f"{'k':>3} {'solvable':>9} {'of C(N,k)':>10} {'motion ok':>10} {'worst GDOP':>11} "
                 f"{'mean GDOP':>10}  worst pattern")
    for c in data["failures"]:
        samp = "" if c["exact"] else f" (sampled {c['evaluated']})"
        lines.append(f"{c['k']:>3} {c['solvable']:>9} {c['total']:>10} {c['motion_solvable']:>10} "
                     f"{_fmt(c['worst_gdop'], '.4f'):>11} {_fmt(c['mean_gdop'], '.4f'):>10}  "
                     f"{','.join(c['worst_pattern']) or '-'}{samp}")
    lines.append("solvable: " + data["solvable_definition"])
    for kind, f in (data.get("fdi") or {}).items():
        lines += [""] + _fdi_lines(kind, f)
    return "\n".join(lines)


def _fdi_lines(kind: str, f: dict) -> list[str]:
    m = {k: _fmt(v, ".3g") for k, v in f["mean"].items()}
    return [
        f"FDI simulation, {kind} faults of {f['fault']:.3g} m/s^2 ({f['fault'] / f['sigma']:.3g} sigma, "
        f"sigma = {f['sigma']:.3g} m/s^2), {f['trials']} runs x {f['samples']} samples per faulty sensor, "
        f"seed {f['seed']}" + (f", motion: {f['motion']}" if f.get("motion") else ""),
        f"  chi2({f['dof']}) threshold {_fmt(f['threshold'], '.4g')} for P_FA = {f['false_alarm']:g}; "
        f"measured false-alarm rate {_fmt(f['false_alarm_rate'], '.4g')}",
        f"  mean over sensors: detection rate {m['detection_rate']} (analytic {m['detection_expected']}), "
        f"correct isolation {m['isolation_rate']}, to the right group {m['group_isolation_rate']}, "
        f"first alarm after {m['first_alarm_delay']} samples",
        f"  RMS |f error| [m/s^2]:       healthy {m['error_f_healthy']}, faulty {m['error_f_faulty']}, "
        f"after reconfiguration {m['error_f_reconfigured']}",
        f"  RMS |alpha error| [rad/s^2]: healthy {m['error_a_healthy']}, faulty {m['error_a_faulty']}, "
        f"after reconfiguration {m['error_a_reconfigured']}",
    ]
