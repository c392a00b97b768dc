"""Model 9's exact constraint for single units on the sphere: support patterns of (r, u) per sensor.

Model 9 is exact iff every squared-rate coefficient vanishes, which forces u . r = 0 and then
u_j r_j = 0 for every coordinate j (see :mod:`.faces`): u and r have disjoint supports. With |r| = a
and |u| = 1 the supports are complementary-or-smaller, so each sensor is of one of nine types:

* ``face`` k+/k- (codes 0..5 = +x, -x, +y, -y, +z, -z): r = +-a e_k (one coordinate) and u in the
  coordinate plane orthogonal to e_k (one free angle);
* ``ring`` k (codes 6, 7, 8 for x, y, z): r on the great circle orthogonal to e_k (two coordinates,
  one free angle) and u = e_k (the remaining coordinate). A ring point that lands on a face point is
  also a face-type point with u = e_k, so the closed types cover every feasible sensor.

(r with three non-zero coordinates leaves no coordinate for u.) The feasible set is therefore exactly
the finite union, over the type-count vectors, of tori of angles: one chart-free 2-vector per sensor.
The discrete part is enumerated up to the 48 signed axis permutations (they map types to types, leave
span(Q) of model 9 invariant and so every effective index): a symmetry permutes the axes and may swap
the two face types of an axis, ring types are permuted with their axes. :func:`model9_single_patterns`
returns one canonical count vector per orbit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .faces import AngleTorus

__all__ = ["Model9SinglePattern", "model9_single_patterns", "TYPE_NAMES", "isotropy_possible", "types_of_counts"]

TYPE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z", "ring-x", "ring-y", "ring-z")
_PLANE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}


def _canonical(c: tuple[int, ...]) -> tuple[int, ...]:
    """(c_+x, c_-x, c_+y, c_-y, c_+z, c_-z, d_x, d_y, d_z) -> canonical form under the 48 symmetries."""
    trip = sorted(((max(c[2 * k], c[2 * k + 1]), min(c[2 * k], c[2 * k + 1]), c[6 + k]) for k in range(3)),
                  reverse=True)
    return tuple([v for t in trip for v in t[:2]] + [t[2] for t in trip])


def model9_single_patterns(n: int) -> list[tuple[int, ...]]:
    """Canonical type-count vectors of n single sensors, one per symmetry orbit, most balanced first.

    Patterns compatible with A = D = (N/3) I first (:func:`isotropy_possible`), then balanced ones
    (per-axis totals near n/3, equal counts on opposite faces); the order only decides which patterns are
    searched first.
    """
    # canonical forms are the triples per axis (n_face_max, n_face_min, n_ring) sorted in decreasing order,
    # so generate a >= b >= c directly (each orbit exactly once)
    by_sum: dict[int, list[tuple[int, int, int]]] = {}
    for p in range(n + 1):
        for q in range(p + 1):
            for d in range(n + 1 - p - q):
                by_sum.setdefault(p + q + d, []).append((p, q, d))
    triples = sorted((t for ts in by_sum.values() for t in ts), reverse=True)
    out = []
    for a in triples:
        for b in triples:
            if b > a:
                continue
            rest = n - sum(a) - sum(b)
            for c in by_sum.get(rest, []) if rest >= 0 else []:
                if c <= b:
                    out.append((a[0], a[1], b[0], b[1], c[0], c[1], a[2], b[2], c[2]))

    def spread(v):
        tot = [v[0] + v[1] + v[6], v[2] + v[3] + v[7], v[4] + v[5] + v[8]]
        return sum((t - n / 3) ** 2 for t in tot) + sum((v[2 * k] - v[2 * k + 1]) ** 2 for k in range(3))

    return sorted(out, key=lambda v: (not isotropy_possible(v), spread(v), v))


def isotropy_possible(counts: tuple[int, ...]) -> bool:
    """Whether A = D = (N/3) I is compatible with the pattern's per-axis ranges (a necessary condition
    for reaching the bound sqrt(18/N)).

    Per sensor: a ring-k sensor adds 1 to A_kk and its moment arm r^ x e_k lies in the plane orthogonal
    to e_k; a face-k sensor has u and e_k x u in that plane. So with n_f(k) face and n_r(k) ring
    sensors of axis k: n_r(k) <= A_kk <= n_r(k) + sum_{j != k} n_f(j) and D_kk <= N - n_f(k) - n_r(k).
    """
    n = sum(counts)
    nf = [counts[2 * k] + counts[2 * k + 1] for k in range(3)]
    nr = counts[6:9]
    third = n / 3
    return all(nr[k] <= third <= nr[k] + sum(nf[j] for j in range(3) if j != k) and n - nf[k] - nr[k] >= third
               for k in range(3))


def types_of_counts(counts: tuple[int, ...]) -> tuple[int, ...]:
    return tuple(t for t, m in enumerate(counts) for _ in range(m))


@dataclass(frozen=True)
class Model9SinglePattern(AngleTorus):
    """Single sensors of fixed types (see the module docstring), one 2-vector (angle) each.

    Parameters
    ----------
    types : tuple of int
        Type code per sensor (0..8).
    size : float
        Sphere radius a [m].
    """

    types: tuple[int, ...]
    size: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "types", tuple(int(t) for t in self.types))
        if not self.types or any(t not in range(9) for t in self.types):
            raise ValueError(f"type codes must be in 0..8, got {self.types!r}")

    @property
    def n(self) -> int:
        return len(self.types)

    @property
    def n_params(self) -> int:
        return 2 * self.n

    @property
    def units(self) -> str:
        return "single"

    def _map(self, theta, symbolic: bool):
        if symbolic:
            import casadi as ca

            sqrt, zero = ca.sqrt, ca.SX(0)
        else:
            sqrt, zero = math.sqrt, 0.0
        xs, us = [], []
        for k, t in enumerate(self.types):
            c0, s0 = theta[2 * k], theta[2 * k + 1]
            nrm = sqrt(c0 * c0 + s0 * s0)
            if t < 6:
                axis, sign = t // 2, (1.0 if t % 2 == 0 else -1.0)
                i, j = _PLANE[axis]
                x = [zero, zero, zero]
                x[axis] = sign + zero
                u = [zero, zero, zero]
                u[i], u[j] = c0 / nrm, s0 / nrm
            else:
                axis = t - 6
                i, j = _PLANE[axis]
                x = [zero, zero, zero]
                x[i], x[j] = c0 / nrm, s0 / nrm
                u = [zero, zero, zero]
                u[axis] = 1.0 + zero
            xs.append(x)
            us.append(u)
        return xs, us

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (self.n_params,):
            raise ValueError(f"theta must have shape ({self.n_params},), got {theta.shape}")
        xs, us = self._map(theta, False)
        return self.size * np.array(xs, dtype=float), np.array(us, dtype=float)

    def symbolic(self, theta):
        import casadi as ca

        xs, us = self._map(theta, True)
        x = ca.vertcat(*[ca.horzcat(*row) for row in xs])
        u = ca.vertcat(*[ca.horzcat(*row) for row in us])
        return x, u

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray:
        if layout.n != self.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the pattern {self.n}")
        theta = np.zeros(self.n_params)
        for k, t in enumerate(self.types):
            i, j = _PLANE[(t // 2) if t < 6 else t - 6]
            v = layout.axes[k] if t < 6 else layout.positions[k] / self.size
            theta[2 * k], theta[2 * k + 1] = v[i], v[j]
        th = self.normalise(theta)
        pos, ax = self.arrays(th)
        if (np.max(np.abs(pos - layout.positions)) > tol * self.size
                or np.min(np.abs(np.einsum("ij,ij->i", ax, layout.axes))) < 1 - tol):
            raise ValueError("the layout's sensors are not of the pattern's model-9 types")
        return th

    @classmethod
    def of_layout(cls, layout: Layout, *, tol: float = 1e-6) -> Model9SinglePattern:
        """The types of a model-9-exact single-axis layout on the sphere (ValueError otherwise)."""
        types = []
        for r, u in zip(layout.positions / layout.size, layout.axes, strict=True):
            big = np.abs(r) > tol
            if big.sum() == 1:
                k = int(np.argmax(big))
                types.append(2 * k + (0 if r[k] > 0 else 1))
            elif big.sum() == 2 and abs(abs(u[int(np.argmin(big))]) - 1) < tol:
                types.append(6 + int(np.argmin(big)))
            else:
                raise ValueError(f"sensor at {r * layout.size} with axis {u} is not of a model-9 type")
        return cls(types=tuple(types), size=layout.size)

