"""Proven lower bounds from a dual point: the bound of :mod:`.groups` maximised over the scale, rounded down.

For a dual point Z (p x k) and units counted per group (n_g in group g), every layout satisfies (see
:mod:`.groups`) tr(E^T M^-1 E) >= 2 t a - t^2 b for all t, with a = tr(Z^T E) and b = sum_g n_g sigma_g(Z);
the best t = a / b gives::

    objective (squared index)  >=  a^2 / b     (a > 0; else the bound is 0)

When only bounds on the counts are known (l_g <= n_g <= u_g, sum n_g = N: a node of the branch and bound,
or the root), b is replaced by its maximum over those counts (a fractional knapsack, :func:`max_count_sum`),
which keeps the bound valid for every count vector of the node.

Rounding: a is rounded down and b up by a relative margin (``MARGIN``, 1e-10, far above the rounding error
of these sums in float64; every sigma is already an upper bound inflated by its own margin), and the
quotient is rounded down by one more relative margin. The result does not depend on how accurately a
solver found Z: any Z gives a valid bound; a good Z only gives a higher one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .groups import MARGIN

__all__ = ["DualBound", "max_count_sum", "bound_from_sigmas", "dual_bound", "objective_columns"]


def objective_columns(objective: str) -> tuple[int, ...]:
    """The unknown columns E whose trace of the inverse information is the squared index."""
    return {"gdop": (0, 1, 2, 3, 4, 5), "p_gdop": (0, 1, 2), "w_gdop": (3, 4, 5)}[objective]


@dataclass(frozen=True)
class DualBound:
    """A proven lower bound of the squared index: value = a^2 / b (rounded down).

    Attributes
    ----------
    value : float
        Lower bound of the squared objective (e.g. GDOP^2) over every layout the counts allow.
    a : float
        tr(Z^T E), rounded down.
    sigmas : ndarray (G,)
        Upper bounds of the support functions sigma_g(Z Z^T).
    """

    value: float
    a: float
    sigmas: np.ndarray

    @property
    def index(self) -> float:
        """Lower bound of the index itself (square root, rounded down)."""
        return _down(math.sqrt(self.value)) if self.value > 0 else 0.0


def _down(x: float) -> float:
    return math.nextafter(x * (1 - MARGIN), -math.inf) if math.isfinite(x) else x


def max_count_sum(sigmas: np.ndarray, lower: np.ndarray, upper: np.ndarray, total: int) -> float:
    """max sum_g n_g sigma_g over real l <= n <= u with sum n = total (greedy: largest sigma first).

    ValueError when no count vector satisfies the bounds.
    """
    s = np.asarray(sigmas, dtype=float)
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    if np.any(lo > hi) or lo.sum() > total + 1e-9 or hi.sum() < total - 1e-9:
        raise ValueError("no count vector satisfies the node's bounds")
    n = lo.copy()
    left = total - lo.sum()
    for g in np.argsort(-s, kind="stable"):
        if left <= 0:
            break
        add = min(hi[g] - lo[g], left)
        n[g] += add
        left -= add
    return float(n @ s)


def bound_from_sigmas(a: float, b: float) -> float:
    """a^2 / b with a rounded down and b up (see the module docstring); 0 when a <= 0."""
    a_low = a - MARGIN * abs(a)
    b_up = b + MARGIN * abs(b) + 1e-300
    if a_low <= 0:
        return 0.0
    return _down(a_low * a_low / b_up)


def dual_bound(z: np.ndarray, groups, columns, *, counts=None, lower=None, upper=None,
               total: int | None = None) -> DualBound:
    """The proven bound a^2 / b of one dual point.

    Parameters
    ----------
    z : ndarray (p, k)
        The dual point (any real matrix; typically M*^-1 E of a relaxation's solution).
    groups : sequence
        Objects with ``support(z) -> float`` (:mod:`.groups`).
    columns : tuple of int
        The objective's unknown columns (E), k of them.
    counts : array of int, optional
        Units per group (fixed). Otherwise ``lower``, ``upper`` and ``total`` bound them.
    """
    z = np.asarray(z, dtype=float)
    a = float(sum(z[c, j] for j, c in enumerate(columns)))
    sig = np.array([g.support(z) for g in groups], dtype=float)
    if counts is not None:
        b = float(np.asarray(counts, dtype=float) @ sig)
    else:
        b = max_count_sum(sig, lower, upper, int(total))
    return DualBound(value=bound_from_sigmas(a, b), a=a, sigmas=sig)
