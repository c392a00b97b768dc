"""Model 9's exact constraint for dual units: the face-centre patterns and their in-plane angles.

Model 9 is exact only where every squared-rate coefficient vanishes, u_ij r_ij - u_i . r_i = 0 for
every sensor i and coordinate j. Summing over j gives u_i . r_i - 3 u_i . r_i = 0, so u_i . r_i = 0,
and then u_ij r_ij = 0 for each j: u_i and r_i have disjoint supports (non-zero coordinates).

Dual unit (u, v orthonormal at one point r, |r| = a): if r had two non-zero coordinates j, k, both u
and v would be supported on the third coordinate alone, hence parallel - impossible. So r = +-a e_k
(one of the 6 face centres of the circumscribed cube) and u, v span the coordinate plane orthogonal to
e_k; v = +-(r^ x u), the sign changing no index. The feasible set is therefore *exactly* a finite
union, over the multisets of occupied face points, of tori of in-plane angles: one free angle per
unit, parameterised chart-free as u = (y / |y|) in the plane (y in R^2), v = r^ x u.
(The same holds for "free" dual axes, which the constraint forces into that plane anyway.)

The discrete part is enumerated exactly: the multisets of m points among the 6, up to the 48 signed
permutations of the axes (the octahedral group, proper and improper), which map coordinate axes to
coordinate axes, permute the rate-product columns up to sign and so leave span(Q) and every
effective index unchanged. Branch and bound over the patterns is sound because the model-9 effective
GDOP is >= the 6-column GDOP (projection only removes information) and the 6-column GDOP of a
pattern does not depend on the angles (per unit u u^T + v v^T = I - r^ r^T, the moment-arm block
likewise, and the cross term -[r^]x): :func:`pattern_floor` is that exact per-pattern floor.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout, gdop_indices, lower_bounds
from .base import LayoutMap
from .sphere import BOX

__all__ = ["FACE_POINTS", "FacePattern", "face_patterns", "pattern_floor", "octahedral_group"]

# Face point codes 0..5: +x, -x, +y, -y, +z, -z.
FACE_POINTS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
_PLANE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}  # in-plane coordinates (i, j) for the point on axis k


def octahedral_group() -> list[np.ndarray]:
    """The 48 signed permutation matrices (the full octahedral group O_h)."""
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            m = np.zeros((3, 3))
            for row, (col, s) in enumerate(zip(perm, signs, strict=True)):
                m[row, col] = s
            out.append(m)
    return out


def _code(v: np.ndarray) -> int:
    k = int(np.argmax(np.abs(v)))
    return 2 * k + (0 if v[k] > 0 else 1)


def face_patterns(m: int) -> list[tuple[int, ...]]:
    """Representatives of the multisets of ``m`` face points up to the octahedral group.

    Each representative is the lexicographically smallest sorted code tuple of its orbit.
    """
    group = octahedral_group()
    perm_of = [tuple(_code(g @ p) for p in FACE_POINTS) for g in group]
    reps = set()
    for combo in itertools.combinations_with_replacement(range(6), m):
        reps.add(min(tuple(sorted(perm[c] for c in combo)) for perm in perm_of))
    return sorted(reps)


def pattern_floor(points: tuple[int, ...]) -> float:
    """The angle-independent 6-column GDOP of dual units at these face points (inf if singular)."""
    pat = FacePattern(points=tuple(points), size=1.0)
    theta = np.tile([1.0, 0.0], len(points))
    return gdop_indices(_six(pat.layout(theta))).gdop


def _six(layout: Layout) -> np.ndarray:
    x = layout.positions / layout.size
    return np.concatenate([layout.axes, np.cross(x, layout.axes)], axis=1)


class AngleTorus(LayoutMap):
    """Shared methods of parameterisations by one in-plane angle per unit, each a 2-vector (c, s) read as
    its direction (theta in R^(2m), the angle torus T^m): needs ``size``, ``n_params`` and ``arrays``."""

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(self.n_params, -BOX), np.full(self.n_params, BOX)

    def normalise(self, theta: np.ndarray) -> np.ndarray:
        t = np.asarray(theta, dtype=float).reshape(-1, 2)
        return (t / np.linalg.norm(t, axis=1, keepdims=True)).ravel()

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform in-plane angles (normal 2-vectors, normalised)."""
        return self.normalise(rng.standard_normal(self.n_params))


@dataclass(frozen=True)
class FacePattern(AngleTorus):
    """Dual units at fixed face points, each with one in-plane angle (theta: 2 per unit).

    Parameters
    ----------
    points : tuple of int
        Face point code of each unit (0..5 = +x, -x, +y, -y, +z, -z).
    size : float
        a [m].
    """

    points: tuple[int, ...]
    size: float

    def __post_init__(self) -> None:
        if not self.points or any(c not in range(6) for c in self.points):
            raise ValueError(f"face point codes must be in 0..5, got {self.points!r}")

    @property
    def n(self) -> int:
        return 2 * len(self.points)

    @property
    def n_params(self) -> int:
        return 2 * len(self.points)

    @property
    def units(self) -> str:
        return "dual"

    def _map(self, theta, symbolic: bool):
        if symbolic:
            import casadi as ca

            sqrt, zero = ca.sqrt, ca.SX(0)
        else:
            sqrt, zero = math.sqrt, 0.0
        xs, us = [], []
        for k, c in enumerate(self.points):
            axis, sign = c // 2, (1.0 if c % 2 == 0 else -1.0)
            i, j = _PLANE[axis]
            c0, s0 = theta[2 * k], theta[2 * k + 1]
            nrm = sqrt(c0 * c0 + s0 * s0)
            u = [zero, zero, zero]
            u[i], u[j] = c0 / nrm, s0 / nrm
            # v = r^ x u with r^ = sign e_axis: (e_k x e_i = e_j, e_k x e_j = -e_i for cyclic (k, i, j))
            v = [zero, zero, zero]
            v[i], v[j] = -sign * u[j], sign * u[i]
            x = [0.0, 0.0, 0.0]
            x[axis] = sign
            xs += [x, x]
            us += [u, v]
        return xs, us

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (self.n_params,):
            raise ValueError(f"theta must have shape ({self.n_params},), got {theta.shape}")
        xs, us = self._map(theta, False)
        return self.size * np.array(xs), np.array(us, dtype=float)

    def symbolic(self, theta):
        import casadi as ca

        xs, us = self._map(theta, True)
        x = ca.SX(ca.DM(np.array(xs)))
        u = ca.vertcat(*[ca.horzcat(*row) for row in us])
        return x, u

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray:
        """Normalised theta of a layout of dual units at exactly these face points (ValueError otherwise)."""
        if layout.n != self.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the pattern {self.n}")
        theta = np.zeros(self.n_params)
        for k, c in enumerate(self.points):
            axis = c // 2
            i, j = _PLANE[axis]
            u = layout.axes[2 * k]
            theta[2 * k], theta[2 * k + 1] = u[i], u[j]
        pos, ax = self.arrays(self.normalise(theta))
        if np.max(np.abs(pos - layout.positions)) > tol * self.size:
            raise ValueError("the layout's units are not at the pattern's face points")
        cos = np.abs(np.einsum("ij,ij->i", ax, layout.axes))
        if np.min(cos) < 1 - tol:
            raise ValueError("the layout's axes are not in the coordinate planes of their face points")
        return self.normalise(theta)

    @classmethod
    def of_layout(cls, layout: Layout, *, tol: float = 1e-5) -> FacePattern:
        """The pattern of a dual-unit layout whose units sit at face points (ValueError otherwise)."""
        x = layout.positions[::2] / layout.size
        codes = []
        for v in x:
            c = _code(v)
            if np.max(np.abs(v - FACE_POINTS[c])) > tol:
                raise ValueError(f"unit at {v * layout.size} is not at a face point of the sphere")
            codes.append(c)
        return cls(points=tuple(codes), size=layout.size)


def model9_bound(n: int) -> float:
    """sqrt(18/N): the 6-column bound, also a lower bound for model 9's effective GDOP."""
    return lower_bounds(n).gdop
