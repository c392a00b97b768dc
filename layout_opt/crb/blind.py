"""Blindness to a rotation: the directions of omega for which the Fisher information is rank-deficient.

By fact 1 of docs/crb.md the rank of I(omega) depends only on the direction d = omega / |omega| (omega != 0),
and +d, -d give the same rank. With the scaled whitened Jacobian Phi_s(d) = [u, (r x u)/a, S d / a]
(rows weighted by sigma_ref / sigma_i, :mod:`layout_opt.crb.fisher`), the layout is *blind to rotations
about d* when Phi_s(d) has rank < 9, i.e. when its smallest singular value s_9(d) vanishes: some
combination of (f, alpha, omega) then leaves the readings unchanged to first order, and the bound of
omega (or of f, alpha) is infinite there.

:func:`blind_check` minimises the dimensionless ratio rho(d) = s_9(d) / s_1(d) over the hemisphere: a
Fibonacci grid plus the 13 cube-symmetry axes (where structural blindness sits, e.g. the body axes of
model-9 layouts, fact 7), then a compass search from the lowest grid points
(:func:`~layout_opt.crb.worst.refine_on_sphere`, down to steps of 1e-13 rad). rho is Lipschitz in d and vanishes
linearly at an isolated blind direction, so the refined minimum reaches ~1e-13 there: the layout is then
*exactly* blind (rank-deficient, min rho < 1e-11). A positive minimum below ``rtol`` (1e-6) is *practically*
blind: some combination of the parameters then has a bound >= 1e12 times its isotropic size. Every
grid-separated minimum below ``rtol`` is listed. A layout that does not resolve (f, alpha) even with omega
known (rank J < 6) is blind in every direction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .bound import DEFAULT_SIGMA, noise_vector
from .fisher import rate_columns, static_columns
from .worst import _spread_starts, hemisphere_directions, refine_on_sphere, structured_directions

__all__ = ["BLIND_RTOL", "EXACT_RTOL", "BlindCheck", "singular_ratio", "blind_check"]

BLIND_RTOL = 1e-6  # practically blind: the bound of some combination is >= 1e12 times its isotropic size
EXACT_RTOL = 1e-11  # rank-deficient: zero to round-off (the refinement resolves an isolated zero to ~1e-13 rad)


@dataclass(frozen=True)
class BlindCheck:
    """Where (if anywhere) a layout is blind to rotations.

    Attributes
    ----------
    blind : bool
        Practically blind: min rho below ``rtol`` (1e-6), or (f, alpha) not resolved at all.
    exact : bool
        Rank-deficient: min rho below :data:`EXACT_RTOL` (zero to round-off), or (f, alpha) not resolved.
    min_ratio : float
        min over the searched directions of rho(d) = s_9 / s_1 (dimensionless).
    direction : ndarray (3,)
        Where it is attained (sign immaterial; largest component positive).
    blind_directions : tuple of (3,) tuples
        Distinct local minima below ``rtol`` (empty when not blind).
    static_rank : int
        Rank of the (f, alpha) columns alone (6 unless the layout is degenerate with omega known).
    n_directions, evaluations : int
    rtol : float
    """

    blind: bool
    exact: bool
    min_ratio: float
    direction: np.ndarray
    blind_directions: tuple[tuple[float, float, float], ...]
    static_rank: int
    n_directions: int
    evaluations: int
    rtol: float

    def to_dict(self) -> dict:
        return {"blind": self.blind, "exact": self.exact, "min_singular_ratio": self.min_ratio,
                "direction": self.direction.tolist(),
                "blind_directions": [list(d) for d in self.blind_directions], "static_rank": self.static_rank,
                "n_directions": self.n_directions, "evaluations": self.evaluations, "rtol": self.rtol}


def _canonical(d: np.ndarray) -> np.ndarray:
    d = np.array(d, dtype=float)
    return -d if d[np.argmax(np.abs(d))] < 0 else d


def singular_ratio(positions, axes, directions, *, size: float, sigma=DEFAULT_SIGMA) -> np.ndarray:
    """rho(d) = s_9 / s_1 of the scaled whitened Jacobian Phi_s(d) for each unit direction d, (M,).

    Parameters
    ----------
    positions, axes : ndarray (N, 3)
        [m] and unit axes.
    directions : ndarray (M, 3)
    size : float
        a [m].
    sigma : float or (N,)
        Noise [m/s^2] (only its ratios between sensors matter).
    """
    r, u = np.asarray(positions, dtype=float), np.asarray(axes, dtype=float)
    n = r.shape[0]
    s = noise_vector(sigma, n)
    w = float(np.mean(s**-2) ** -0.5) / s
    a = float(size)
    stat = static_columns(r, u)
    j = np.stack([c * w for c in stat[:3]] + [c * (w / a) for c in stat[3:]], axis=1)  # (N, 6)
    dirs = np.asarray(directions, dtype=float).reshape(-1, 3)
    g = np.stack([c * (w / a) for c in rate_columns(r, u, dirs)], axis=-1)  # S d / a, (M, N, 3)
    phi = np.concatenate([np.broadcast_to(j, (len(dirs), n, 6)), g], axis=-1)  # (M, N, 9)
    sv = np.linalg.svd(phi, compute_uv=False)
    if sv.shape[-1] < 9:  # fewer than 9 readings: rank < 9 everywhere
        return np.zeros(len(dirs))
    return sv[:, -1] / np.maximum(sv[:, 0], 1e-300)


def blind_check(layout: Layout, *, sigma=DEFAULT_SIGMA, n_grid: int = 4096, n_refine: int = 8,
                rtol: float = BLIND_RTOL) -> BlindCheck:
    """Search the directions of omega for a rank-deficient Fisher information (module docstring)."""
    pos, ax = layout.positions, layout.axes

    def neg_ratio(dirs: np.ndarray) -> np.ndarray:
        return -singular_ratio(pos, ax, dirs, size=layout.size, sigma=sigma)

    s = noise_vector(sigma, layout.n)
    stat = static_columns(pos, ax)
    j = np.stack(list(stat[:3]) + [c / layout.size for c in stat[3:]], axis=1) / s[:, None]
    sj = np.linalg.svd(j, compute_uv=False)
    static_rank = int(np.sum(sj > 1e-9 * max(1.0, float(sj[0]))))
    grid = np.concatenate([hemisphere_directions(n_grid), structured_directions()])
    gv = neg_ratio(grid)
    evals = len(grid)
    order = np.argsort(-gv)  # smallest ratio first
    step = math.sqrt(4 * math.pi / (2 * n_grid))
    starts = _spread_starts(grid, order, n_refine, step)
    dirs, vals, n_ev, _ = refine_on_sphere(neg_ratio, starts, step, min_step=1e-13)
    evals += n_ev
    ratios = -vals
    k = int(np.argmin(ratios))
    found: list[np.ndarray] = []
    for i in np.argsort(ratios):
        if ratios[i] < rtol and all(abs(float(dirs[i] @ f)) < math.cos(step) for f in found):
            found.append(_canonical(dirs[i]))
    best = _canonical(dirs[k])
    best.setflags(write=False)
    return BlindCheck(blind=bool(ratios[k] < rtol or static_rank < 6), exact=bool(ratios[k] < EXACT_RTOL or
                                                                                 static_rank < 6),
                      min_ratio=float(ratios[k]), direction=best,
                      blind_directions=tuple(tuple(float(x) for x in f) for f in found), static_rank=static_rank,
                      n_directions=len(grid), evaluations=evals, rtol=float(rtol))
