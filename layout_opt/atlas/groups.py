"""Where a unit may go, as sets of information matrices with rigorous support functions.

Every decoding model reads a unit's k axes as k rows h = P(x) u of the scaled observation matrix, with
X = r / a and P(x) the p x 3 matrix whose columns are the rows of the unit axes e_1, e_2, e_3 (every column
of every model is linear in u: u itself, x x u, and the rate coefficients u_j x_j - u.x, u_j x_k + u_k x_j).
A unit placed in a *group* contributes an information matrix I = H^T H (p x p) from a set S_g; a layout's
information is M = sum over units of its I. For any Z (p x k) and t, with E the k unknown columns whose
trace is the objective (GDOP: the six of (f, alpha))::

    tr(E^T M^-1 E) >= 2 t tr(Z^T E) - t^2 tr(Z^T M Z) >= 2 t tr(Z^T E) - t^2 sum_g n_g sigma_g(Z Z^T)

from ||M^-1/2 E - t M^1/2 Z||_F^2 >= 0, where sigma_g(W) = sup over S_g of <W, I> is the support function
of the group and n_g the number of units in it (:mod:`.dual` maximises over t). The bound holds for every
layout whose units lie in their groups, whatever Z is: Z only decides how good it is. Each group below
returns a **rigorous upper bound** of sigma_g (an over-estimate only loosens the bound):

* :class:`VertexGroup` - a polytope of positions (a board quadrant, a cube face) with a fixed axis basis B
  (free axes: I; in-plane axes: 2 columns) or a rigid unit of fixed axes. For fixed u the map
  x -> |Z^T P(x) B u|^2 is convex (P is affine in x), so its maximum over the polytope is at a vertex:
  sigma = max_v ||Z^T P(v) B||_2^2 (single axes, u any unit vector of span B) or ||Z^T P(v) B||_F^2 (a unit
  whose axes are an orthonormal basis of span B: its information P B B^T P^T does not depend on how the
  basis is turned - a triad contributes P(x) P(x)^T whatever its orientation, under every model).
* :class:`CircleGroup` - positions on circle arcs x(phi) = c + e_1' cos phi + e_2' sin phi (the end rings of
  a cylinder; its axial coordinate enters affinely, so the end rings carry the maximum). sigma is bounded on
  every sub-arc by a second-order Taylor bound with a proven bound L2 of the second derivative, refined
  adaptively (:func:`adaptive_sup`).
* :class:`TrigGroup` - a unit with one angle theta whose information is a trigonometric polynomial of
  degree <= 2 (model-9 face and ring types, dual units at face points); sigma is the maximum of a scalar
  trigonometric polynomial (closed form sqrt(a^2 + b^2) when only the second harmonic is present).

Floating point: sigma is computed in float64 and inflated by a relative margin ``MARGIN`` (1e-10) that
covers the rounding of these few-term sums and of a backward-stable symmetric eigenvalue solver (errors
of order 1e-15 relative); the caller adds its own margins (:mod:`.dual`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model import kernel

__all__ = ["MARGIN", "point_rows", "VertexGroup", "CircleGroup", "TrigGroup", "adaptive_sup", "trig_coefficients"]

MARGIN = 1e-10  # relative inflation of every computed support value (covers float64 rounding many times over)
_EYE3 = np.eye(3)


def point_rows(x: np.ndarray, model: str) -> np.ndarray:
    """P(x): the rows of the observation matrix of the unit axes at X = r / a, as columns, shape (p, 3).

    A sensor with axis u at x reads the row h = P(x) u (every column of every model is linear in u).
    """
    x = np.asarray(x, dtype=float).reshape(1, 3)
    cols = [kernel.observation_columns(x, _EYE3[k: k + 1], model)[0] for k in range(3)]
    return np.stack(cols, axis=1)


def _spectral_sq(v: np.ndarray) -> float:
    """||V||_2^2 (largest eigenvalue of V^T V), inflated by the margin."""
    k = v.T @ v
    lam = float(np.linalg.eigvalsh(k)[-1])
    return max(lam, 0.0) + MARGIN * (float(np.sum(v * v)) + 1e-300)


def adaptive_sup(value, upper, lo: float, hi: float, *, pieces: int = 64, rel_tol: float = 1e-11,
                 max_rounds: int = 60) -> float:
    """A rigorous upper bound of sup f over [lo, hi] from interval upper bounds, refined where needed.

    Parameters
    ----------
    value : callable
        ``value(mid)`` -> f at the midpoints (vectorised, shape (m,)): lower estimates of the supremum.
    upper : callable
        ``upper(mid, h)`` -> an upper bound of f on [mid - h, mid + h] for each midpoint (shape (m,)).
    lo, hi : float
        The interval [rad].

    Intervals whose upper bound exceeds the best value found by more than the tolerance are halved until
    none does (or ``max_rounds``). Every discarded interval had its bound below best + tol at the time, so
    ``max(best + tol, bounds of the remaining intervals)`` bounds f everywhere.
    """
    mids = lo + (np.arange(pieces) + 0.5) * (hi - lo) / pieces
    h = 0.5 * (hi - lo) / pieces
    best = -math.inf
    ub = math.inf
    for _ in range(max_rounds):
        vals = np.asarray(value(mids), dtype=float)
        best = max(best, float(np.max(vals)))
        ubs = np.asarray(upper(mids, h), dtype=float)
        tol = rel_tol * max(1.0, abs(best))
        keep = ubs > best + tol
        if not np.any(keep):
            return best + tol
        ub = float(np.max(ubs))
        mids = np.concatenate([mids[keep] - h / 2, mids[keep] + h / 2])
        h = h / 2
        if mids.size > 200_000:  # pathological flatness: stop refining, the bound stays rigorous
            break
    return max(ub, best + rel_tol * max(1.0, abs(best)))


def trig_sup(c0: float, a1: float, b1: float, a2: float, b2: float, lo: float = 0.0,
             hi: float = 2 * math.pi) -> float:
    """Rigorous upper bound of max of c0 + a1 cos t + b1 sin t + a2 cos 2t + b2 sin 2t over [lo, hi]."""
    full = hi - lo >= 2 * math.pi - 1e-15
    r1, r2 = math.hypot(a1, b1), math.hypot(a2, b2)
    scale = abs(c0) + r1 + r2
    if full and r1 == 0.0:
        return c0 + r2 + MARGIN * (scale + 1e-300)
    l2 = r1 + 4.0 * r2  # |f''| <= |a1 cos + b1 sin| + 4 |a2 cos 2t + b2 sin 2t|

    def f(t):
        return c0 + a1 * np.cos(t) + b1 * np.sin(t) + a2 * np.cos(2 * t) + b2 * np.sin(2 * t)

    def fp(t):
        return -a1 * np.sin(t) + b1 * np.cos(t) - 2 * a2 * np.sin(2 * t) + 2 * b2 * np.cos(2 * t)

    sup = adaptive_sup(f, lambda m, h: f(m) + np.abs(fp(m)) * h + 0.5 * l2 * h * h, lo, hi)
    return sup + MARGIN * (scale + 1e-300)


def trig_coefficients(info) -> tuple[np.ndarray, ...]:
    """(C0, C1, S1, C2, S2) with I(t) = C0 + C1 cos t + S1 sin t + C2 cos 2t + S2 sin 2t, from 5 samples.

    ``info(t)`` must be a trigonometric polynomial of degree <= 2 in t (p x p); the fit is exact for it and
    the caller checks the residual at other angles.
    """
    ts = 2 * math.pi * np.arange(5) / 5
    samples = np.array([info(t) for t in ts])
    basis = np.stack([np.ones(5), np.cos(ts), np.sin(ts), np.cos(2 * ts), np.sin(2 * ts)], axis=1)
    coef = np.linalg.solve(basis, samples.reshape(5, -1)).reshape((5,) + samples.shape[1:])
    for t in (0.37, 1.91, 4.4):  # an exact fit reproduces every other angle
        rebuilt = coef[0] + coef[1] * math.cos(t) + coef[2] * math.sin(t) + coef[3] * math.cos(2 * t) \
            + coef[4] * math.sin(2 * t)
        if not np.allclose(rebuilt, info(t), atol=1e-12 * max(1.0, float(np.max(np.abs(samples))))):
            raise ValueError("the unit's information is not a trigonometric polynomial of degree <= 2 in its angle")
    coef[np.abs(coef) < 1e-14 * max(1.0, float(np.max(np.abs(coef))))] = 0.0
    return tuple(coef)


@dataclass(frozen=True, eq=False)
class VertexGroup:
    """Units in a polytope of positions with a fixed axis basis (see the module docstring).

    Attributes
    ----------
    label : str
    mats : tuple of ndarray
        P(v) B per vertex v, each (p, d): the rows of the d basis axes at the vertex.
    rigid : bool
        False: one single-axis sensor per unit, its axis any unit vector of span B (sigma: spectral norm).
        True: a rigid unit whose d axes are an orthonormal basis of span B (sigma: Frobenius norm).
    """

    label: str
    mats: tuple
    rigid: bool = False
    kind: str = field(default="vertex", init=False)

    @classmethod
    def of_points(cls, label: str, vertices, model: str, *, basis=None, rigid: bool = False) -> VertexGroup:
        """The group of the polytope with these vertices (each X = r / a, shape (3,)); ``basis`` (3, d)."""
        b = _EYE3 if basis is None else np.asarray(basis, dtype=float)
        return cls(label, tuple(point_rows(v, model) @ b for v in vertices), rigid)

    def support(self, z: np.ndarray) -> float:
        out = 0.0
        for m in self.mats:
            v = z.T @ m
            s = float(np.sum(v * v)) * (1 + MARGIN) if self.rigid else _spectral_sq(v)
            out = max(out, s)
        return out


@dataclass(frozen=True, eq=False)
class CircleGroup:
    """Single free-axis sensors (or rigid units of basis B) on circle arcs x(phi) = c + e cos phi + f sin phi.

    Attributes
    ----------
    label : str
    arcs : tuple of (P0, Pc, Ps, lo, hi)
        P(x(phi)) B = P0 + Pc cos phi + Ps sin phi (each (p, d)) on [lo, hi] [rad].
    rigid : bool
        As in :class:`VertexGroup`.
    """

    label: str
    arcs: tuple
    rigid: bool = False
    kind: str = field(default="circle", init=False)

    @classmethod
    def of_circles(cls, label: str, circles, model: str, *, basis=None, rigid: bool = False) -> CircleGroup:
        """``circles``: (centre, e, f, lo, hi) with X(phi) = centre + e cos phi + f sin phi."""
        b = _EYE3 if basis is None else np.asarray(basis, dtype=float)
        arcs = []
        for c, e, f, lo, hi in circles:
            p0 = point_rows(np.asarray(c, dtype=float), model) @ b
            # P is affine in x: P(c + e cos + f sin) = P(c) + (P(c + e) - P(c)) cos + (P(c + f) - P(c)) sin
            pc = point_rows(np.asarray(c, dtype=float) + np.asarray(e, dtype=float), model) @ b - p0
            ps = point_rows(np.asarray(c, dtype=float) + np.asarray(f, dtype=float), model) @ b - p0
            arcs.append((p0, pc, ps, float(lo), float(hi)))
        return cls(label, tuple(arcs), rigid)

    def sample(self, per_arc: int) -> list[np.ndarray]:
        """P(x(phi_j)) B at ``per_arc`` equally spaced angles of each arc (for the primal relaxation)."""
        out = []
        for p0, pc, ps, lo, hi in self.arcs:
            full = hi - lo >= 2 * math.pi - 1e-12
            ts = lo + (hi - lo) * (np.arange(per_arc) / per_arc if full else np.linspace(0, 1, per_arc))
            out += [p0 + pc * math.cos(t) + ps * math.sin(t) for t in ts]
        return out

    def support(self, z: np.ndarray) -> float:
        out = 0.0
        for p0, pc, ps, lo, hi in self.arcs:
            v0, vc, vs = z.T @ p0, z.T @ pc, z.T @ ps
            if self.rigid:  # ||V(phi)||_F^2 is a scalar trigonometric polynomial of degree 2
                c0 = float(np.sum(v0 * v0) + 0.5 * (np.sum(vc * vc) + np.sum(vs * vs)))
                s = trig_sup(c0, 2 * float(np.sum(v0 * vc)), 2 * float(np.sum(v0 * vs)),
                             0.5 * float(np.sum(vc * vc) - np.sum(vs * vs)), float(np.sum(vc * vs)), lo, hi)
            else:
                s = _circle_spectral_sup(v0, vc, vs, lo, hi)
            out = max(out, s)
        return out


def _circle_spectral_sup(v0: np.ndarray, vc: np.ndarray, vs: np.ndarray, lo: float, hi: float) -> float:
    """Rigorous bound of max over phi of ||V(phi)||_2^2, V = V0 + Vc cos phi + Vs sin phi.

    Full circle: a sum-of-squares certificate (:func:`fejer_riesz_sup`); an arc: adaptive Taylor bounds
    (:func:`_taylor_spectral_sup`).
    """
    if hi - lo >= 2 * math.pi - 1e-12:
        k0 = v0.T @ v0 + 0.5 * (vc.T @ vc + vs.T @ vs)
        k1c = v0.T @ vc + vc.T @ v0
        k1s = v0.T @ vs + vs.T @ v0
        k2c = 0.5 * (vc.T @ vc - vs.T @ vs)
        k2s = 0.5 * (vc.T @ vs + vs.T @ vc)
        got = fejer_riesz_sup((k0, k1c, k1s, k2c, k2s))
        if got is not None:
            return got
    return _taylor_spectral_sup(v0, vc, vs, lo, hi)


def fejer_riesz_sup(coef) -> float | None:
    """Rigorous upper bound of max over the circle of lam_max(K(phi)) by a Gram (sum-of-squares) certificate.

    K(phi) = K0 + K1c cos + K1s sin + K2c cos 2phi + K2s sin 2phi (d x d symmetric) is sum_k A_k z^k with
    z = e^(i phi), A_0 = K0, A_1 = (K1c - i K1s) / 2, A_2 = (K2c - i K2s) / 2. A Hermitian G >= 0 (3 x 3 blocks)
    with G00 + G11 + G22 = t I - A0, G01 + G12 = -A1, G02 = -A2 makes t I - K(phi) = v* G v with
    v = (I, z I, z^2 I), a sum of squares (the matrix Fejer-Riesz theorem: exact for the minimal t). The
    solver's G is checked, not trusted: with residuals R0, R1, R2 of those equations,
    t I - K(phi) = v* G v + R(phi) >= (3 lam_min(G) - ||R0|| - 2 ||R1|| - 2 ||R2||) I, so

        max lam_max(K) <= t - 3 lam_min(G) + ||R0||_F + 2 ||R1||_F + 2 ||R2||_F   (+ a float margin).

    None when the solver fails (the caller falls back to Taylor bounds).
    """
    import warnings

    import cvxpy as cp

    k0, k1c, k1s, k2c, k2s = (np.asarray(c, dtype=float) for c in coef)
    d = k0.shape[0]
    a0, a1, a2 = k0.astype(complex), (k1c - 1j * k1s) / 2, (k2c - 1j * k2s) / 2
    g = cp.Variable((3 * d, 3 * d), hermitian=True)
    t = cp.Variable()

    def blk(i, j):
        return g[i * d:(i + 1) * d, j * d:(j + 1) * d]

    cons = [g >> 0, blk(0, 0) + blk(1, 1) + blk(2, 2) == t * np.eye(d) - a0, blk(0, 1) + blk(1, 2) == -a1,
            blk(0, 2) == -a2]
    prob = cp.Problem(cp.Minimize(t), cons)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            prob.solve(solver="CLARABEL", tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12, max_iter=300)
    except (cp.error.SolverError, ValueError, ArithmeticError):
        return None
    if prob.status not in ("optimal", "optimal_inaccurate") or g.value is None:
        return None
    gv = np.asarray(g.value)
    gv = (gv + gv.conj().T) / 2
    tv = float(t.value)

    def b(i, j):
        return gv[i * d:(i + 1) * d, j * d:(j + 1) * d]

    r0 = tv * np.eye(d) - a0 - (b(0, 0) + b(1, 1) + b(2, 2))
    r1 = -a1 - (b(0, 1) + b(1, 2))
    r2 = -a2 - b(0, 2)
    lam = float(np.linalg.eigvalsh(gv)[0])
    res = float(np.linalg.norm(r0) + 2 * np.linalg.norm(r1) + 2 * np.linalg.norm(r2))
    scale = float(np.linalg.norm(k0) + np.linalg.norm(k1c) + np.linalg.norm(k1s) + np.linalg.norm(k2c)
                  + np.linalg.norm(k2s)) + abs(tv)
    return tv - 3 * lam + res + MARGIN * (scale + float(np.linalg.norm(gv)) + 1e-300)


def _taylor_spectral_sup(v0: np.ndarray, vc: np.ndarray, vs: np.ndarray, lo: float, hi: float) -> float:
    """Rigorous bound of max over [lo, hi] of ||V(phi)||_2^2 by adaptive second-order Taylor bounds.

    For a fixed unit u, g(phi) = |V(phi) u|^2 has |g''| <= 2 |V' u|^2 + 2 |V u| |V'' u| <= L2 with
    r = sqrt(||Vc||^2 + ||Vs||^2) (Frobenius; ||V'||, ||V''|| <= r) and L2 = 2 r^2 + 2 (||V0|| + r) r. On
    [m - h, m + h]: g(m + t) <= u^T (K + t K') u + L2 t^2 / 2 <= max(lam(K + h K'), lam(K - h K')) + L2 h^2 / 2
    (lam_max is convex in t), with K = V^T V and K' = V'^T V + V^T V' at m.
    """
    r = math.sqrt(float(np.sum(vc * vc) + np.sum(vs * vs)))
    l2 = 2 * r * r + 2 * (math.sqrt(float(np.sum(v0 * v0))) + r) * r

    def mats(m):
        c, s = np.cos(m)[:, None, None], np.sin(m)[:, None, None]
        v = v0[None] + vc[None] * c + vs[None] * s
        vp = -vc[None] * s + vs[None] * c
        return v, vp

    def value(m):
        v, _ = mats(m)
        return np.linalg.eigvalsh(np.einsum("mki,mkj->mij", v, v))[:, -1]

    def upper(m, h):
        v, vp = mats(m)
        k = np.einsum("mki,mkj->mij", v, v)
        kp = np.einsum("mki,mkj->mij", vp, v)
        kp = kp + np.transpose(kp, (0, 2, 1))
        a = np.linalg.eigvalsh(k + h * kp)[:, -1]
        b = np.linalg.eigvalsh(k - h * kp)[:, -1]
        return np.maximum(a, b) + 0.5 * l2 * h * h

    sup = adaptive_sup(value, upper, lo, hi)
    return max(sup, 0.0) + MARGIN * (float(np.sum(v0 * v0)) + r * r + 1e-300)


@dataclass(frozen=True, eq=False)
class TrigGroup:
    """A unit with one free angle whose information I(t) is a trigonometric polynomial of degree <= 2.

    Attributes
    ----------
    label : str
    coef : tuple of ndarray
        (C0, C1, S1, C2, S2), each (p, p) (:func:`trig_coefficients`).
    """

    label: str
    coef: tuple
    kind: str = field(default="trig", init=False)

    @property
    def first_harmonic(self) -> bool:
        return bool(np.any(self.coef[1]) or np.any(self.coef[2]))

    def support(self, z: np.ndarray) -> float:
        w = z @ z.T
        c = [float(np.sum(w * m)) for m in self.coef]
        return trig_sup(*c)
