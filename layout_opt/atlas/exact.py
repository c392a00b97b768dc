"""Exact enumeration where a piece's value does not depend on its continuous parameters.

Dual units under model 9 sit at face points +-a e_k with both axes in the orthogonal coordinate plane
(:mod:`layout_opt.geometry.faces`). Their information is a trigonometric polynomial of degree <= 2 in the
in-plane angle, and its fit (:func:`~.groups.trig_coefficients`) has only a constant term: per unit at +a e_x,
u = (0, c, s) and v = (0, -s, c) give u u^T + v v^T = I - e_x e_x^T, moment arms e_x x u, e_x x v with the
same sum, and rate-product rows (c, s, 0), (-s, c, 0) whose cross products with the other columns cancel
in c and s. So every face-point pattern has one information matrix M with integer entries, and its
effective GDOP^2 = tr S^-1 with S = A - B G^+ B^T (A = J^T J, B = J^T Q, G = Q^T Q; a rank-deficient G is
reduced to independent columns exactly) is a rational number computed here in exact arithmetic. The minimum
over all patterns (up to the octahedral group) is the global optimum over model-9-exact dual layouts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..model import observation_matrix
from .groups import trig_coefficients

__all__ = ["ExactEnumeration", "dual_model9_exact", "exact_index_sq"]


@dataclass(frozen=True)
class ExactEnumeration:
    """Outcome of :func:`dual_model9_exact`: the best pattern and its exact squared index."""

    points: tuple[int, ...]
    value_sq: Fraction | None  # None: no pattern is observable
    patterns: int
    observable: int
    ties: int

    @property
    def lower(self) -> float:
        """The index rounded down (sqrt of the exact rational)."""
        if self.value_sq is None:
            return math.inf
        return _sqrt_fraction_down(self.value_sq)


def _sqrt_fraction_down(q: Fraction) -> float:
    """A float <= sqrt(q) (integer square roots of the scaled numerator and denominator)."""
    scale = 10**40
    num = math.isqrt(q.numerator * scale * scale // q.denominator)  # floor(sqrt(q) * scale)
    return math.nextafter(num / scale, -math.inf)


def _fractions(m: np.ndarray) -> list[list[Fraction]]:
    out = []
    for row in m:
        r = []
        for v in row:
            iv = round(float(v))
            if abs(v - iv) > 1e-9:
                raise ValueError(f"expected an integer information matrix, got an entry {v!r}")
            r.append(Fraction(iv))
        out.append(r)
    return out


def _independent(g: list[list[Fraction]]) -> list[int]:
    """Indices of a maximal set of linearly independent columns of a PSD Gram matrix (exact elimination)."""
    n = len(g)
    keep: list[int] = []
    for j in range(n):
        idx = keep + [j]
        if _det([[g[a][b] for b in idx] for a in idx]) != 0:
            keep.append(j)
    return keep


def _det(a: list[list[Fraction]]) -> Fraction:
    a = [row[:] for row in a]
    n = len(a)
    det = Fraction(1)
    for c in range(n):
        p = next((r for r in range(c, n) if a[r][c] != 0), None)
        if p is None:
            return Fraction(0)
        if p != c:
            a[c], a[p] = a[p], a[c]
            det = -det
        det *= a[c][c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            if f:
                for k in range(c, n):
                    a[r][k] -= f * a[c][k]
    return det


def _inverse(a: list[list[Fraction]]) -> list[list[Fraction]] | None:
    n = len(a)
    aug = [row[:] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(a)]
    for c in range(n):
        p = next((r for r in range(c, n) if aug[r][c] != 0), None)
        if p is None:
            return None
        aug[c], aug[p] = aug[p], aug[c]
        piv = aug[c][c]
        aug[c] = [v / piv for v in aug[c]]
        for r in range(n):
            if r != c and aug[r][c] != 0:
                f = aug[r][c]
                aug[r] = [v - f * w for v, w in zip(aug[r], aug[c], strict=True)]
    return [row[n:] for row in aug]


def exact_index_sq(m: np.ndarray, columns, n_six: int = 6) -> Fraction | None:
    """tr of the ``columns`` block of S^-1 for an integer information matrix M (p x p), exactly.

    S = A - B G^+ B^T is the effective information of the first ``n_six`` unknowns (the nuisance block G
    reduced to independent columns). None when S is singular (the index is infinite).
    """
    f = _fractions(m)
    a = [row[:n_six] for row in f[:n_six]]
    if len(f) > n_six:
        g = [row[n_six:] for row in f[n_six:]]
        keep = _independent(g)
        if keep:
            gi = _inverse([[g[i][j] for j in keep] for i in keep])
            b = [[f[r][n_six + j] for j in keep] for r in range(n_six)]
            bg = [[sum(b[r][i] * gi[i][j] for i in range(len(keep))) for j in range(len(keep))] for r in range(n_six)]
            a = [[a[r][c] - sum(bg[r][i] * b[c][i] for i in range(len(keep))) for c in range(n_six)]
                 for r in range(n_six)]
    inv = _inverse(a)
    if inv is None:
        return None
    return sum((inv[c][c] for c in columns), Fraction(0))


def _unit_information(code: int, model: str) -> np.ndarray:
    """The information of a dual unit at face point ``code``; ValueError unless it is angle-independent."""
    from ..geometry.faces import FacePattern

    pat = FacePattern(points=(code,), size=1.0)

    def info(t):
        h = observation_matrix(pat.layout(np.array([math.cos(t), math.sin(t)])), model)
        return h.T @ h

    coef = trig_coefficients(info)
    if any(np.any(c) for c in coef[1:]):
        raise ValueError(f"the information of a dual unit at face point {code} depends on its angle")
    return coef[0]


def dual_model9_exact(n_units: int, columns, model: str = "9") -> ExactEnumeration:
    """Every face-point pattern of ``n_units`` dual units up to the octahedral group, evaluated exactly."""
    from ..geometry.faces import face_patterns

    infos = [_unit_information(c, model) for c in range(6)]
    best, best_pts, ties, observable = None, (), 0, 0
    pats = face_patterns(n_units)
    for pts in pats:
        m = sum(infos[c] for c in pts)
        v = exact_index_sq(m, columns)
        if v is None:
            continue
        observable += 1
        if best is None or v < best:
            best, best_pts, ties = v, tuple(pts), 1
        elif v == best:
            ties += 1
    return ExactEnumeration(points=best_pts, value_sq=best, patterns=len(pats), observable=observable, ties=ties)
