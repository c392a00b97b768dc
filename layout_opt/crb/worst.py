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
    max_d g_d <= S <= M^(1/beta) max_d g_d                     (M directions),

whose derivative is the softmax-weighted sum of the dg_d (c cancels). The per-direction values are
returned too, for an epigraph formulation (one constraint per direction). The same code evaluates on
numpy arrays (batched over directions) and on CasADi symbols. The value reported for a layout is
:func:`true_worst_case`: a dense hemisphere grid plus the body axes and diagonals, then a local
Nelder-Mead refinement on the sphere from the best grid points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .bound import DEFAULT_SIGMA, noise_vector
from .fisher import _is_casadi, _rate_columns, ops_for, static_columns

__all__ = ["TERMS", "CRBTermSpec", "WorstCase", "hemisphere_directions", "structured_directions",
           "direction_traces", "direction_values", "smooth_max", "worst_case_expression", "worst_case_function",
           "true_worst_case"]

TERMS = ("crb_worst", "crb_f_alpha_worst")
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
    """

    omega: float = 1.0
    sigma: float | tuple[float, ...] = DEFAULT_SIGMA
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0)
    n_directions: int = 64
    beta: float = 50.0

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
        object.__setattr__(self, "omega", float(self.omega))
        object.__setattr__(self, "sigma", float(sig[0]) if np.ndim(self.sigma) == 0 else tuple(sig.tolist()))
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "n_directions", int(self.n_directions))
        object.__setattr__(self, "beta", float(self.beta))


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


def smooth_max(values, beta: float):
    """exp(c + log(sum exp(beta (log v - c))) / beta), c = max log v: max <= S <= M^(1/beta) max."""
    ops = ops_for(values)
    lv = ops.log(values)
    c = ops.max(lv)
    return ops.exp(c + ops.log(ops.sum(ops.exp(beta * (lv - c)))) / beta)


def worst_case_expression(positions, axes, *, size: float, term: str, spec: CRBTermSpec, directions=None):
    """(smoothed worst case, max over the direction set, per-direction values) of ``term``.

    ``positions`` [m] and ``axes`` may be CasADi SX/MX (N x 3) or numpy (N, 3); ``directions`` defaults to
    ``hemisphere_directions(spec.n_directions)``.
    """
    dirs = hemisphere_directions(spec.n_directions) if directions is None else np.asarray(directions, dtype=float)
    vals = direction_values(positions, axes, dirs, size=size, term=term, spec=spec)
    ops = ops_for(vals)
    return smooth_max(vals, spec.beta), ops.max(vals), vals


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
    dirs = hemisphere_directions(spec.n_directions) if directions is None else np.asarray(directions, dtype=float)
    ps, us, d = ca.SX.sym("positions", int(n), 3), ca.SX.sym("axes", int(n), 3), ca.SX.sym("direction", 3)
    one = ca.Function(term + "_direction", [ps, us, d],
                      [direction_values(ps, us, d, size=size, term=term, spec=spec)])
    pos, ax = ca.MX.sym("positions", int(n), 3), ca.MX.sym("axes", int(n), 3)
    vals = one.map(len(dirs))(pos, ax, ca.DM(dirs.T)).T  # M x 1
    return ca.Function(term, [pos, ax], [smooth_max(vals, spec.beta), ca.mmax(vals), vals], ["positions", "axes"],
                       ["smooth", "max", "per_direction"])


class _Unbounded(Exception):
    def __init__(self, direction: np.ndarray):
        super().__init__("unbounded")
        self.direction = direction


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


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
        Best grid points refined by Nelder-Mead in a tangent chart of the sphere.
    """
    from scipy.optimize import minimize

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
        starts: list[np.ndarray] = []
        for idx in order:
            d = grid[idx]
            if all(abs(float(d @ s)) < math.cos(2 * step) for s in starts):
                starts.append(d)
            if len(starts) >= n_refine:
                break
        for d0 in starts:
            e1 = _unit(np.cross(d0, np.eye(3)[int(np.argmin(np.abs(d0)))]))
            e2 = np.cross(d0, e1)

            def neg(x, d0=d0, e1=e1, e2=e2):
                d = _unit(d0 + x[0] * e1 + x[1] * e2)
                v = float(values(d[None, :])[0])
                if not math.isfinite(v):
                    raise _Unbounded(d)
                return -v

            try:
                res = minimize(neg, np.zeros(2), method="Nelder-Mead",
                               options={"xatol": 1e-7, "fatol": 1e-12 * max(1.0, abs(best_val)),
                                        "initial_simplex": np.array([[0, 0], [step, 0], [0, step]]),
                                        "maxiter": 400})
            except _Unbounded as hit:  # a direction where the bound is infinite: the worst case is inf
                best_val, best_dir = math.inf, hit.direction
                break
            evals += int(res.nfev)
            if -res.fun > best_val:
                best_val, best_dir = float(-res.fun), _unit(d0 + res.x[0] * e1 + res.x[1] * e2)
    if best_dir[np.argmax(np.abs(best_dir))] < 0:
        best_dir = -best_dir
    best_dir.setflags(write=False)
    grid_dir.setflags(write=False)
    return WorstCase(term=term, value=best_val, direction=best_dir, grid_value=grid_val, grid_direction=grid_dir,
                     n_directions=len(grid), evaluations=evals)
