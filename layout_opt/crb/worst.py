"""Worst case of the bound over the directions of omega: the design terms and their true-value check.

Two terms, over the directions d of omega on the shell |omega| = omega0:

    crb_worst          = max_d  w_f tr CRB_f + w_alpha tr CRB_alpha + w_omega tr CRB_omega   (SI units)
    crb_f_alpha_worst  = max_d  tau_f_alpha = (tr CRB_f + a^2 tr CRB_alpha) / sigma_ref^2    (dimensionless)

Only the direction matters, up to sign: the omega columns of the Jacobian are linear in omega, so
omega -> s omega multiplies them by s and CRB(f, alpha) does not change while CRB_omega scales as
1/s^2 (docs/crb.md). A hemisphere of directions therefore covers the sphere.

Per direction (single sample, dimensionless columns Phi_s = (sigma_ref / sigma_i) [u, (r x u)/a, S d / a]
with S d = dh/domega / |omega|, :mod:`layout_opt.crb.fisher`), the blocks of M = Phi_s^T Phi_s are
A (6 x 6, independent of d), B (6 x 3) and C (3 x 3), and by block elimination

    (M^-1)_omega = Sc^-1,  Sc = C - B^T A^-1 B,      (M^-1)_(f,alpha) = A^-1 + K Sc^-1 K^T,  K = A^-1 B,

so a direction costs one 3 x 3 inverse (A^-1 is shared):

    tr CRB_f     = sigma_ref^2 [tr (A^-1)_ff + tr(Sc^-1 K_f^T K_f)]
    tr CRB_alpha = sigma_ref^2 / a^2 [tr (A^-1)_aa + tr(Sc^-1 K_a^T K_a)]
    tr CRB_omega = sigma_ref^2 / (a^2 omega0^2) tr Sc^-1.

Smoothing for a solver: the log-sum-exp of the logarithms (a p-norm, scale-free, beta dimensionless)

    S = exp(c + log(sum_d exp(beta (log g_d - c))) / beta),   c = max_d log g_d,
    max_d g_d <= S <= M^(1/beta) max_d g_d                     (M directions, smoothing "lse"),

whose derivative is the softmax-weighted sum of the dg_d (c cancels); or its normalised form, the power
mean (mean over d in place of the sum, smoothing "mean"),

    S_mean = S M^(-1/beta),      M^(-1/beta) max_d g_d <= S_mean <= max_d g_d,

which has the same minimisers (a constant factor) but bounds the set's maximum from below: it equals
the maximum where g is flat over the set (an equalised worst case, as at a minimax optimum) and, at a
global minimiser of S_mean, S_mean <= min over layouts of the true worst case, so the gap between the
true worst case and S_mean there bounds the suboptimality (:mod:`layout_opt.optimize.worst_case`). The
per-direction values are returned too, for an epigraph formulation (one constraint per direction). The same code
evaluates on
numpy arrays (batched over directions) and on CasADi symbols. The value reported for a layout is
:func:`true_worst_case`: a dense hemisphere grid plus the body axes and diagonals, then a local
refinement on the sphere (a batched compass search, :func:`refine_on_sphere`) from the best grid points.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .bound import DEFAULT_SIGMA, noise_vector
from .fisher import _is_casadi, _rate_columns, ops_for, static_columns

__all__ = ["TERMS", "SMOOTHINGS", "CRBTermSpec", "WorstCase", "crb_spec_from_json", "hemisphere_directions",
           "structured_directions", "direction_traces", "direction_values", "smooth_max", "refine_on_sphere",
           "worst_case_expression", "worst_case_function", "crb_worst_lower_bound",
           "true_worst_case"]

TERMS = ("crb_worst", "crb_f_alpha_worst")
SMOOTHINGS = ("lse", "mean")
_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


@dataclass(frozen=True)
class CRBTermSpec:
    """Settings of the worst-case terms (the problem file's ``crb:`` section).

    Parameters
    ----------
    omega : float
        omega0 = |omega| of the shell [rad/s] (> 0).
    sigma : float or tuple of float
        Reading noise [m/s^2], one value or one per sensor.
    weights : (w_f, w_alpha, w_omega)
        Non-negative weights of the traces in ``crb_worst`` (not all zero).
    n_directions : int
        Directions of the smoothed term (a Fibonacci hemisphere).
    beta : float
        Sharpness of the log-domain log-sum-exp (dimensionless, > 0).
    extra_directions : tuple of (3,) tuples
        Directions added to the hemisphere set (normalised here; e.g. the true worst directions an
        exchange loop found, :mod:`layout_opt.optimize.worst_case`).
    smoothing : {"lse", "mean"}
        The log-sum-exp S (>= the set's maximum) or the power mean S M^(-1/beta) (<= it); module notes.
    check_directions : int
        Hemisphere grid of :func:`true_worst_case` when it reports the term's value (the registry's
        ``value``), before the local refinement.
    exchange_tol : float
        Relative agreement of the smoothed and the true worst case at which the exchange loop of
        :mod:`layout_opt.optimize.worst_case` stops (``layout-opt optimize``), > 0.
    exchange_rounds : int
        Re-optimisations of that loop at most (>= 0).
    """

    omega: float = 1.0
    sigma: float | tuple[float, ...] = DEFAULT_SIGMA
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0)
    n_directions: int = 64
    beta: float = 50.0
    extra_directions: tuple = ()
    smoothing: str = "lse"
    check_directions: int = 4096
    exchange_tol: float = 1e-3
    exchange_rounds: int = 16

    def __post_init__(self) -> None:
        if not (math.isfinite(float(self.omega)) and float(self.omega) > 0):
            raise ValueError(f"omega must be a positive rate in rad/s, got {self.omega!r}")
        sig = np.atleast_1d(np.asarray(self.sigma, dtype=float))
        if not np.all(np.isfinite(sig)) or np.any(sig <= 0):
            raise ValueError(f"sigma must be positive noise levels in m/s^2, got {self.sigma!r}")
        w = tuple(float(x) for x in self.weights)
        if len(w) != 3 or any(not math.isfinite(x) or x < 0 for x in w) or not any(w):
            raise ValueError(f"weights must be three non-negative numbers, not all zero, got {self.weights!r}")
        if isinstance(self.n_directions, bool) or int(self.n_directions) != self.n_directions or self.n_directions < 1:
            raise ValueError(f"n_directions must be a positive integer, got {self.n_directions!r}")
        if not (math.isfinite(float(self.beta)) and float(self.beta) > 0):
            raise ValueError(f"beta must be positive, got {self.beta!r}")
        extra = np.asarray(self.extra_directions, dtype=float).reshape(-1, 3) if len(self.extra_directions) else \
            np.zeros((0, 3))
        norms = np.linalg.norm(extra, axis=1)
        if not np.all(np.isfinite(extra)) or np.any(norms <= 0):
            raise ValueError(f"extra_directions must be non-zero 3-vectors, got {self.extra_directions!r}")
        if self.smoothing not in SMOOTHINGS:
            raise ValueError(f"smoothing must be one of {', '.join(SMOOTHINGS)}, got {self.smoothing!r}")
        c = self.check_directions
        if isinstance(c, bool) or int(c) != c or c < 1:
            raise ValueError(f"check_directions must be a positive integer, got {c!r}")
        object.__setattr__(self, "extra_directions", tuple(tuple(float(x) for x in v) for v in extra / norms[:, None]))
        if not (math.isfinite(float(self.exchange_tol)) and float(self.exchange_tol) > 0):
            raise ValueError(f"exchange_tol must be a positive number, got {self.exchange_tol!r}")
        k = self.exchange_rounds
        if isinstance(k, bool) or int(k) != k or k < 0:
            raise ValueError(f"exchange_rounds must be a non-negative integer, got {k!r}")
        object.__setattr__(self, "check_directions", int(c))
        object.__setattr__(self, "exchange_tol", float(self.exchange_tol))
        object.__setattr__(self, "exchange_rounds", int(k))
        object.__setattr__(self, "omega", float(self.omega))
        object.__setattr__(self, "sigma", float(sig[0]) if np.ndim(self.sigma) == 0 else tuple(sig.tolist()))
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "n_directions", int(self.n_directions))
        object.__setattr__(self, "beta", float(self.beta))

    def directions(self) -> np.ndarray:
        """The smoothed term's direction set: the Fibonacci hemisphere, then the extra directions, (M, 3)."""
        extra = np.array(self.extra_directions, dtype=float).reshape(-1, 3)
        return np.concatenate([hemisphere_directions(self.n_directions), extra])

    def to_dict(self) -> dict:
        """JSON-able form (the problem file's ``crb:`` keys; :meth:`from_dict` inverts it)."""
        wf, wa, ww = self.weights
        return {"omega": self.omega, "sigma": list(self.sigma) if isinstance(self.sigma, tuple) else self.sigma,
                "weights": {"f": wf, "alpha": wa, "omega": ww}, "directions": self.n_directions, "beta": self.beta,
                "extra_directions": [list(d) for d in self.extra_directions], "smoothing": self.smoothing,
                "check_directions": self.check_directions, "exchange_tol": self.exchange_tol,
                "exchange_rounds": self.exchange_rounds}

    @classmethod
    def from_dict(cls, d: dict) -> CRBTermSpec:
        """The spec of a validated ``crb:`` section (keys of :meth:`to_dict`; missing keys take the defaults)."""
        w = d.get("weights", {})
        sigma = d.get("sigma", DEFAULT_SIGMA)
        return cls(omega=d.get("omega", 1.0), sigma=tuple(sigma) if isinstance(sigma, list) else sigma,
                   weights=(w.get("f", 1.0), w.get("alpha", 1.0), w.get("omega", 1.0)),
                   n_directions=d.get("directions", 64), beta=d.get("beta", 50.0),
                   extra_directions=tuple(tuple(v) for v in d.get("extra_directions", ())),
                   smoothing=d.get("smoothing", "lse"), check_directions=d.get("check_directions", 4096),
                   exchange_tol=d.get("exchange_tol", 1e-3), exchange_rounds=d.get("exchange_rounds", 16))


def crb_worst_lower_bound(n: int, *, size: float, spec: CRBTermSpec, rho: float = 1.0) -> tuple[float, float]:
    """A closed-form lower bound of ``crb_worst`` for N sensing axes with every |r_i| <= rho a: (bound, x*).

    For every direction d the three traces are bounded separately (block inverses dominate the inverses of
    the diagonal blocks): tr CRB_f >= s^2 tr A^-1 >= 9 s^2 / N, tr CRB_alpha >= (s^2 / a^2) 9 / tr D,
    tr CRB_omega(d) >= (s^2 / (a^2 omega0^2)) 9 / tr C(d), with s = sigma_ref, A = sum u u^T (tr A = N),
    D = sum (r x u)(r x u)^T / a^2 and C(d) = sum (S d)(S d)^T / a^2 (noise weights of mean 1 inside).
    The max over d is at least the mean over d, and by Jensen mean 9 / tr C(d) >= 9 / mean tr C(d), with
    mean_d |S d|^2 = |S|_F^2 / 3 = (2 |r|^2 + 6 (u.r)^2) / 3. With x = mean_i (u_i.r_i)^2 / a^2 in [0, rho^2]:
    tr D <= N (rho^2 - x), mean tr C <= N (2 rho^2 + 6 x) / 3, so

        crb_worst >= w_f 9 s^2 / N + w_alpha (s^2 / a^2) 9 / (N (rho^2 - x))
                     + w_omega (s^2 / (a^2 omega0^2)) 27 / (N (2 rho^2 + 6 x)),

    minimised over x: the stationary point solves (2 rho^2 + 6 x) / (rho^2 - x) = k = sqrt(18 w_omega /
    (w_alpha omega0^2)), x* = rho^2 (k - 2) / (k + 6) where k > 2 and x* = 0 (tangent axes) otherwise. The
    bound is not attained in general (the traces' own bounds need isotropic, decoupled information at once);
    x* only says which trade the bound rewards: radial axis components buy omega information at the price of
    alpha information below omega0 = (3 / sqrt 2) sqrt(w_omega / w_alpha).
    """
    s2 = float(np.mean(np.atleast_1d(np.asarray(spec.sigma, dtype=float)) ** -2) ** -1)
    wf, wa, ww = spec.weights
    a2, w2, r2 = float(size) ** 2, spec.omega**2, float(rho) ** 2

    def value(x: float) -> float:
        out = wf * 9 * s2 / n + ww * s2 / (a2 * w2) * 27 / (n * (2 * r2 + 6 * x))
        return out + (wa * s2 / a2 * 9 / (n * (r2 - x)) if wa > 0 else 0.0)

    if wa == 0:  # no price for tilting: radial axes (x = rho^2) maximise the omega information
        return value(r2), r2
    k = math.sqrt(18 * ww / (wa * w2))
    x = r2 * (k - 2) / (k + 6) if k > 2 else 0.0
    return value(x), x


@functools.lru_cache(maxsize=64)
def crb_spec_from_json(text: str) -> CRBTermSpec:
    """The :class:`CRBTermSpec` of a ``crb:`` section stored as JSON (hashable; DesignProblem.crb)."""
    return CRBTermSpec.from_dict(json.loads(text))


@dataclass(frozen=True)
class WorstCase:
    """The true worst case of a term over the directions of omega.

    Attributes
    ----------
    term : str
    value : float
        max over directions (inf where the bound is infinite in some direction).
    direction : ndarray (3,)
        A unit direction attaining it (sign is immaterial).
    grid_value : float
        The best value on the grid alone, at ``grid_direction``.
    n_directions : int
        Grid directions evaluated (hemisphere).
    evaluations : int
        All evaluations, refinement included.
    """

    term: str
    value: float
    direction: np.ndarray
    grid_value: float
    grid_direction: np.ndarray
    n_directions: int
    evaluations: int


def hemisphere_directions(m: int) -> np.ndarray:
    """m unit vectors spread over the hemisphere z > 0 (Fibonacci lattice), shape (m, 3). Deterministic."""
    if m < 1:
        raise ValueError(f"need at least one direction, got {m}")
    k = np.arange(m, dtype=float)
    z = (k + 0.5) / m  # area-uniform in z on (0, 1)
    rho = np.sqrt(1.0 - z**2)
    phi = k * _GOLDEN_ANGLE
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)


def structured_directions() -> np.ndarray:
    """The 13 axes of the cube's symmetry (3 body axes, 6 face diagonals, 4 body diagonals), one sign each."""
    out = [np.eye(3)[j] for j in range(3)]
    for i, j in ((0, 1), (0, 2), (1, 2)):
        for s in (1.0, -1.0):
            v = np.zeros(3)
            v[i], v[j] = 1.0, s
            out.append(v / math.sqrt(2))
    for sy in (1.0, -1.0):
        for sz in (1.0, -1.0):
            out.append(np.array([1.0, sy, sz]) / math.sqrt(3))
    return np.array(out)


def direction_traces(positions, axes, directions, *, size: float, sigma, omega0: float):
    """(tr CRB_f, tr CRB_alpha, tr CRB_omega, tau_f_alpha) at omega = omega0 d for each direction d.

    Parameters
    ----------
    positions, axes : ndarray (N, 3) or CasADi N x 3
    directions : ndarray (M, 3), or one CasADi 3 x 1 direction
        Unit directions.
    size : float
        a [m].
    sigma : float or (N,)
        Noise [m/s^2].
    omega0 : float
        |omega| [rad/s].

    Returns
    -------
    four ndarray (M,) (numpy) or four CasADi M x 1 columns: [m^2/s^4], [rad^2/s^4], [rad^2/s^2], [1].
    The numpy values are inf where the bound is infinite; the CasADi ones assume a non-singular Fisher.
    """
    ops = ops_for(positions, axes)
    n = int(positions.shape[0])
    a = float(size)
    s = noise_vector(sigma, n)
    sref = float(np.mean(s**-2) ** -0.5)
    wrow = sref / s
    if ops.symbolic:
        import casadi as ca

        wrow = ca.DM(wrow)
    r, u = ops.columns(positions), ops.columns(axes)
    stat = static_columns(positions, axes, ops=ops)
    j_s = ops.hcat([c * wrow for c in stat[:3]] + [c * (wrow / a) for c in stat[3:]])  # (N, 6)
    amat = ops.matmul(ops.t(j_s), j_s)
    ainv = ops.inv(amat)
    base_f = ops.trace(ainv[:3, :3])
    base_a = ops.trace(ainv[3:, 3:])
    if _is_casadi(directions):  # one symbolic direction (3 x 1)
        batches = [[directions[0], directions[1], directions[2]]]
    else:
        dirs = np.asarray(directions, dtype=float).reshape(-1, 3)
        batches = [[float(x) for x in d] for d in dirs] if ops.symbolic else [[dirs[:, j][:, None] for j in range(3)]]
    out: list[list] = [[], [], [], []]
    for d in batches:
        g_s = ops.hcat([c * (wrow / a) for c in _rate_columns(r, u, d)])  # S d / a, (..., N, 3)
        b = ops.matmul(ops.t(j_s), g_s)  # (..., 6, 3)
        c = ops.matmul(ops.t(g_s), g_s)
        k = ops.matmul(ainv, b)
        schur = c - ops.matmul(ops.t(b), k)
        kf, ka = ops.row_block(k, slice(0, 3)), ops.row_block(k, slice(3, 6))
        xf = ops.matmul(ops.t(kf), kf)
        xa = ops.matmul(ops.t(ka), ka)
        tf = sref**2 * (base_f + ops.trace_inv_prod(schur, xf))
        ta = sref**2 / a**2 * (base_a + ops.trace_inv_prod(schur, xa))
        tw = sref**2 / (a**2 * omega0**2) * ops.trace_inv_prod(schur, ops.eye(3))
        tau = base_f + base_a + ops.trace_inv_prod(schur, xf + xa)
        for lst, v in zip(out, (tf, ta, tw, tau), strict=True):
            lst.append(v)
    if ops.symbolic:
        return tuple(ca.vertcat(*lst) for lst in out)
    return tuple(np.asarray(lst[0], dtype=float).reshape(-1) for lst in out)


def direction_values(positions, axes, directions, *, size: float, term: str, spec: CRBTermSpec):
    """The term's value at each direction: g_d of ``crb_worst`` [SI] or tau_f_alpha [1]; (M,) or M x 1."""
    if term not in TERMS:
        raise ValueError(f"unknown term {term!r}; expected one of {', '.join(TERMS)}")
    tf, ta, tw, tau = direction_traces(positions, axes, directions, size=size, sigma=spec.sigma,
                                       omega0=spec.omega)
    if term == "crb_f_alpha_worst":
        return tau
    wf, wa, ww = spec.weights
    return wf * tf + wa * ta + ww * tw


def smooth_max(values, beta: float, *, mean: bool = False):
    """exp(c + log(sum exp(beta (log v - c))) / beta), c = max log v: max <= S <= M^(1/beta) max.

    ``mean=True``: the power mean exp(c + log(mean exp(beta (log v - c))) / beta) = S M^(-1/beta), with
    M^(-1/beta) max <= S_mean <= max (M = number of values).
    """
    ops = ops_for(values)
    lv = ops.log(values)
    c = ops.max(lv)
    total = ops.sum(ops.exp(beta * (lv - c)))
    if mean:
        total = total / int(values.shape[-1] if not ops.symbolic else values.shape[0])
    return ops.exp(c + ops.log(total) / beta)


def worst_case_expression(positions, axes, *, size: float, term: str, spec: CRBTermSpec, directions=None):
    """(smoothed worst case, max over the direction set, per-direction values) of ``term``.

    ``positions`` [m] and ``axes`` may be CasADi SX/MX (N x 3) or numpy (N, 3); ``directions`` defaults to
    ``spec.directions()`` (the hemisphere of ``spec.n_directions`` plus ``spec.extra_directions``); the
    smoothing is ``spec.smoothing``.
    """
    dirs = spec.directions() if directions is None else np.asarray(directions, dtype=float)
    vals = direction_values(positions, axes, dirs, size=size, term=term, spec=spec)
    ops = ops_for(vals)
    return smooth_max(vals, spec.beta, mean=spec.smoothing == "mean"), ops.max(vals), vals


def worst_case_function(n: int, *, size: float, term: str, spec: CRBTermSpec, directions=None,
                        mapped: bool = False):
    """CasADi Function ``term(positions[N x 3] m, axes[N x 3]) -> (smooth, max, per_direction[M x 1])``.

    ``mapped=False``: one SX graph with every direction inlined (fast to evaluate; its dense Hessian is
    large, ~25 M nodes for N = 12 and 64 directions). ``mapped=True``: an SX function of one (symbolic)
    direction, mapped over the direction set in MX, so that derivatives are built per direction.
    """
    import casadi as ca

    if not mapped:
        pos = ca.SX.sym("positions", int(n), 3)
        ax = ca.SX.sym("axes", int(n), 3)
        smooth, mx, vals = worst_case_expression(pos, ax, size=size, term=term, spec=spec, directions=directions)
        return ca.Function(term, [pos, ax], [smooth, mx, vals], ["positions", "axes"],
                           ["smooth", "max", "per_direction"])
    dirs = spec.directions() if directions is None else np.asarray(directions, dtype=float)
    ps, us, d = ca.SX.sym("positions", int(n), 3), ca.SX.sym("axes", int(n), 3), ca.SX.sym("direction", 3)
    one = ca.Function(term + "_direction", [ps, us, d],
                      [direction_values(ps, us, d, size=size, term=term, spec=spec)])
    pos, ax = ca.MX.sym("positions", int(n), 3), ca.MX.sym("axes", int(n), 3)
    vals = one.map(len(dirs))(pos, ax, ca.DM(dirs.T)).T  # M x 1
    smooth = smooth_max(vals, spec.beta, mean=spec.smoothing == "mean")
    return ca.Function(term, [pos, ax], [smooth, ca.mmax(vals), vals], ["positions", "axes"],
                       ["smooth", "max", "per_direction"])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


_COMPASS = np.array([[math.cos(k * math.pi / 4), math.sin(k * math.pi / 4)] for k in range(8)])  # (8, 2)


def _spread_starts(grid: np.ndarray, order: np.ndarray, k: int, step: float) -> np.ndarray:
    """Up to k grid directions in ``order`` (best first), pairwise more than 2 grid steps apart (up to sign)."""
    starts: list[np.ndarray] = []
    for idx in order:
        d = grid[idx]
        if all(abs(float(d @ s)) < math.cos(2 * step) for s in starts):
            starts.append(d)
        if len(starts) >= k:
            break
    return np.array(starts).reshape(-1, 3)


def refine_on_sphere(fun, starts: np.ndarray, step: float, *, min_step: float = 1e-9, max_iter: int = 400):
    """Local maxima of ``fun`` on the unit sphere by a batched compass search from each start.

    Each iteration evaluates, for every start still active, 8 points at angle h around its current direction
    (one batch of ``fun``); a start moves to its best neighbour if that is higher and halves h otherwise,
    until h < ``min_step`` [rad]. A compass search converges to a stationary point of a smooth function; at
    a maximum the value error is O(h^2).

    Parameters
    ----------
    fun : callable
        (M, 3) unit directions -> (M,) values (+inf allowed: returned at once).
    starts : ndarray (K, 3)
    step : float
        Initial h [rad] (the grid spacing).

    Returns
    -------
    (directions (K, 3), values (K,), evaluations, hit) with ``hit`` the first direction where ``fun`` was
    +inf (None if none).
    """
    d = _unit(np.array(starts, dtype=float).reshape(-1, 3))
    val = np.asarray(fun(d), dtype=float).copy()
    evals = len(d)
    if np.any(np.isinf(val)):
        return d, val, evals, d[int(np.argmax(val))].copy()
    h = np.full(len(d), float(step))
    for _ in range(max_iter):
        active = np.flatnonzero(h >= min_step)
        if active.size == 0:
            break
        da = d[active]
        e1 = _unit(np.cross(da, np.eye(3)[np.argmin(np.abs(da), axis=1)]))
        e2 = np.cross(da, e1)
        ha = h[active][:, None, None]
        tang = _COMPASS[None, :, 0:1] * e1[:, None, :] + _COMPASS[None, :, 1:2] * e2[:, None, :]  # (A, 8, 3)
        cand = np.cos(ha) * da[:, None, :] + np.sin(ha) * tang
        cv = np.asarray(fun(cand.reshape(-1, 3)), dtype=float).reshape(len(active), 8)
        evals += cv.size
        if np.any(np.isinf(cv)):
            i, j = np.unravel_index(int(np.argmax(cv)), cv.shape)
            return d, val, evals, _unit(cand[i, j])
        j = np.argmax(cv, axis=1)
        best = cv[np.arange(len(active)), j]
        up = best > val[active]
        mv = active[up]
        d[mv] = _unit(cand[np.flatnonzero(up), j[up]])
        val[mv] = best[up]
        h[active[~up]] *= 0.5
    return d, val, evals, None


def true_worst_case(layout: Layout, *, term: str = "crb_worst", spec: CRBTermSpec | None = None,
                    n_grid: int = 4096, n_refine: int = 8) -> WorstCase:
    """The worst case of ``term`` over all directions of omega: grid search plus local refinement.

    Parameters
    ----------
    layout : Layout
    term : {"crb_worst", "crb_f_alpha_worst"}
    spec : CRBTermSpec, optional
        omega0, sigma, weights (defaults: 1 rad/s, 0.01 m/s^2, 1, 1, 1).
    n_grid : int
        Fibonacci hemisphere directions (plus the 13 structured ones).
    n_refine : int
        Best grid points (pairwise more than two grid steps apart) refined by :func:`refine_on_sphere`.
    """
    spec = spec or CRBTermSpec()
    pos, ax = layout.positions, layout.axes

    def values(dirs: np.ndarray) -> np.ndarray:
        v = direction_values(pos, ax, dirs, size=layout.size, term=term, spec=spec)
        return np.where(np.isnan(v), np.inf, v)

    grid = np.concatenate([hemisphere_directions(n_grid), structured_directions()])
    gv = values(grid)
    evals = len(grid)
    order = np.argsort(-gv)
    best_val, best_dir = float(gv[order[0]]), grid[order[0]].copy()
    grid_val, grid_dir = best_val, best_dir.copy()
    if math.isfinite(best_val):
        step = math.sqrt(4 * math.pi / (2 * n_grid))  # grid spacing [rad]
        starts = _spread_starts(grid, order, n_refine, step)
        dirs, vals, n_ev, hit = refine_on_sphere(values, starts, step)
        evals += n_ev
        if hit is not None:  # a direction where the bound is infinite: the worst case is inf
            best_val, best_dir = math.inf, hit
        elif float(np.max(vals)) > best_val:
            k = int(np.argmax(vals))
            best_val, best_dir = float(vals[k]), dirs[k].copy()
    if best_dir[np.argmax(np.abs(best_dir))] < 0:
        best_dir = -best_dir
    best_dir.setflags(write=False)
    grid_dir.setflags(write=False)
    return WorstCase(term=term, value=best_val, direction=best_dir, grid_value=grid_val, grid_direction=grid_dir,
                     n_directions=len(grid), evaluations=evals)
