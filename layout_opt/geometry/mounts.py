"""Mounts other than the sphere: cube faces, a plane board, a cylinder's lateral surface.

Every class is a :class:`~layout_opt.geometry.base.Parameterisation` (``n_params``, ``symbolic(theta) ->
(X = r / a, U)``, ``arrays``, ``layout``, ``random``, ``normalise``, ``from_layout``, ``bounds``) and is
frozen, hashable data (compiled functions are cached per instance). What each mount knows beyond its
parameterisation (checks, pieces, radius, notes, drawing) is in :mod:`layout_opt.geometry.registry`.

Positions (per unit, a = ``size``)::

    cube face k, sign s     r / a = s e_k + p_1 e_i + p_2 e_j,   p in [-1, 1]^2 (box bounds: edges and
                            corners are the bounds, reached exactly; no smooth box map whose derivative
                            would vanish there)
    plane                   r = (a p_1, b p_2, 0),               p in [-1, 1]^2
    cylinder (lateral)      r = (R c / |(c, s)|, R s / |(c, s)|, (h / 2) t),  t in [-1, 1]

Axes use the same constructions as the sphere (:mod:`.sphere`), with the mount's normal n in place of
r^: ``tangent`` means in the face plane (cube), in the board plane (plane, n = e_z), or in the tangent
plane of the lateral surface (cylinder, n = (c, s, 0) / |.|).

The cube's face of each unit is a discrete choice: the problem enumerates the face-count patterns up
to the cube's 48 symmetries (:func:`cube_face_patterns`) and solves the continuous in-face problem on
each (see :mod:`layout_opt.problem`). Which face a unit on an edge or a corner "belongs to" is
immaterial: the closed faces overlap there, so every surface point is reachable from its faces.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .base import LayoutMap
from .sphere import BOX, SphereParameterisation, _Ops
from .units import UNIT_SIZES, check_units

__all__ = ["CubeParameterisation", "PlaneParameterisation", "CylinderParameterisation", "cube_face_patterns",
           "FACE_NAMES", "mount_radius"]

FACE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")
_IN_FACE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}  # in-face coordinates (i, j) of the face with normal axis k


def _axis_params(units: str, axes: str) -> int:
    if units == "triaxial":
        return 0 if axes == "aligned" else 6
    if units == "dual" and axes == "free":
        return 6
    return 3


class _Mounted(LayoutMap):
    """Shared plumbing: per unit ``n_pos`` position parameters then the axis vectors."""

    n: int
    size: float
    units: str
    axes: str
    n_pos = 2

    @property
    def unit_size(self) -> int:
        return UNIT_SIZES[self.units]

    @property
    def n_points(self) -> int:
        return self.n // self.unit_size

    @property
    def axis_params(self) -> int:
        return _axis_params(self.units, self.axes)

    @property
    def per_point(self) -> int:
        return self.n_pos + self.axis_params

    @property
    def n_params(self) -> int:
        return self.n_points * self.per_point

    def _pos_bounds(self, k: int) -> tuple[list[float], list[float]]:
        return [-1.0] * self.n_pos, [1.0] * self.n_pos

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = [], []
        for k in range(self.n_points):
            a, b = self._pos_bounds(k)
            lo += a + [-BOX] * self.axis_params
            hi += b + [BOX] * self.axis_params
        return np.array(lo), np.array(hi)

    # subclasses: _point(ops, k, p) -> (x = r / a as a 3-list/vector, normal)
    def _map(self, theta, ops: _Ops):
        xs, us = [], []
        q = self.per_point
        for k in range(self.n_points):
            blk = theta[q * k: q * (k + 1)]
            x, nrm = self._point(ops, k, blk[: self.n_pos])
            for u in SphereParameterisation._unit_axes(self, ops, nrm, blk[self.n_pos: q]):
                xs.append(x)
                us.append(u)
        return xs, us

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions [m] and unit axes, shapes (N, 3)."""
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (self.n_params,):
            raise ValueError(f"theta must have shape ({self.n_params},), got {theta.shape}")
        xs, us = self._map(theta, _Ops(False))
        return self.size * np.array(xs, dtype=float), np.array(us, dtype=float)

    def symbolic(self, theta):
        import casadi as ca

        xs, us = self._map(theta, _Ops(True))
        x = ca.vertcat(*[ca.horzcat(*[v[i] for i in range(3)]) for v in xs])
        u = ca.vertcat(*[ca.horzcat(*[v[i] for i in range(3)]) for v in us])
        return x, u

    def _theta(self, pos_params: np.ndarray, ax: np.ndarray) -> np.ndarray:
        m, q = self.unit_size, self.per_point
        out = np.zeros(self.n_params)
        for k in range(self.n_points):
            out[q * k: q * k + self.n_pos] = pos_params[k]
            if self.axis_params:
                out[q * k + self.n_pos: q * k + self.n_pos + 3] = ax[m * k]
            if self.axis_params == 6:
                out[q * k + self.n_pos + 3: q * k + self.n_pos + 6] = ax[m * k + 1]
        return out

    def normalise(self, theta: np.ndarray) -> np.ndarray:
        """Position parameters clipped to their box, axis vectors replaced by the axes themselves."""
        theta = np.asarray(theta, dtype=float)
        lo, hi = self.bounds()
        theta = np.clip(theta, lo, hi)
        _, ax = self.arrays(theta)
        q = self.per_point
        pp = np.array([self._pos_normal(theta[q * k: q * k + self.n_pos]) for k in range(self.n_points)])
        return self._theta(pp.reshape(self.n_points, self.n_pos), ax)

    def _pos_normal(self, p: np.ndarray) -> np.ndarray:
        return p

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """Positions uniform in the parameter box, axes from normal vectors (normalised)."""
        theta = rng.standard_normal(self.n_params)
        q = self.per_point
        for k in range(self.n_points):
            lo, hi = self._pos_bounds(k)
            theta[q * k: q * k + self.n_pos] = rng.uniform(lo, hi)
        return self.normalise(theta)

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray:
        if layout.n != self.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the problem {self.n}")
        pp = np.array([self._invert(layout.positions[self.unit_size * k] / self.size, k, tol)
                       for k in range(self.n_points)])
        theta = self._theta(pp.reshape(self.n_points, self.n_pos), layout.axes)
        pos, ax = self.arrays(theta)
        if np.max(np.abs(pos - layout.positions)) > tol * self.size:
            raise ValueError(f"consecutive groups of {self.unit_size} sensors do not share a point on the mount")
        cos = np.abs(np.einsum("ij,ij->i", ax, layout.axes))
        if np.min(cos) < 1 - tol:
            bad = int(np.argmin(cos))
            raise ValueError(f"sensor {layout.names[bad]}'s axis is not reproduced by {self.units} units with "
                             f"{self.axes} axes (|cos| = {cos[bad]:.6g})")
        return theta


@dataclass(frozen=True)
class CubeParameterisation(_Mounted):
    """Units on the faces of the cube |x|_inf = a; unit k on face ``faces[k]`` (0..5 = +x, -x, ..., -z).

    Parameters
    ----------
    n : int
        Sensing axes N.
    size : float
        Half-side a [m].
    units, axes : str
        ``tangent`` axes lie in the unit's face plane.
    faces : tuple of int
        Face code per unit (length N / unit size).
    """

    n: int
    size: float
    units: str
    axes: str
    faces: tuple[int, ...]

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        object.__setattr__(self, "faces", tuple(int(f) for f in self.faces))
        if len(self.faces) != self.n_points or any(f not in range(6) for f in self.faces):
            raise ValueError(f"faces must be {self.n_points} codes in 0..5, got {self.faces!r}")

    def _point(self, ops, k, p):
        c = self.faces[k]
        axis, sign = c // 2, (1.0 if c % 2 == 0 else -1.0)
        i, j = _IN_FACE[axis]
        x = [0.0, 0.0, 0.0]
        x[axis], x[i], x[j] = sign, p[0], p[1]
        nrm = np.zeros(3)
        nrm[axis] = sign
        if ops.symbolic:
            x = ops.ca.vertcat(*[ops.ca.SX(v) if isinstance(v, float) else v for v in x])
        else:
            x = np.array([float(v) for v in x])
        return x, ops.const(nrm)

    def _invert(self, x: np.ndarray, k: int, tol: float) -> np.ndarray:
        c = self.faces[k]
        axis, sign = c // 2, (1.0 if c % 2 == 0 else -1.0)
        i, j = _IN_FACE[axis]
        if abs(x[axis] - sign) > tol or max(abs(x[i]), abs(x[j])) > 1 + tol:
            raise ValueError(f"unit {k + 1} at {x * self.size} is not on face {FACE_NAMES[c]} of the cube")
        return np.clip([x[i], x[j]], -1, 1)


@dataclass(frozen=True)
class PlaneParameterisation(_Mounted):
    """Units on the board |x| <= a, |y| <= b, z = 0 (``tangent`` = in the board plane).

    ``size`` is a [m] (the normalising length), ``half_width`` is b [m].
    """

    n: int
    size: float
    half_width: float
    units: str
    axes: str

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        if not (self.half_width > 0 and math.isfinite(self.half_width)):
            raise ValueError(f"half_width must be a positive length, got {self.half_width!r}")

    def _point(self, ops, k, p):
        b = self.half_width / self.size
        if ops.symbolic:
            x = ops.ca.vertcat(p[0], b * p[1], ops.ca.SX(0.0))
        else:
            x = np.array([p[0], b * p[1], 0.0])
        return x, ops.const([0.0, 0.0, 1.0])

    def _invert(self, x: np.ndarray, k: int, tol: float) -> np.ndarray:
        b = self.half_width / self.size
        if abs(x[2]) > tol or abs(x[0]) > 1 + tol or abs(x[1]) > b * (1 + tol):
            raise ValueError(f"unit {k + 1} at {x * self.size} is not on the board")
        return np.clip([x[0], x[1] / b], -1, 1)


@dataclass(frozen=True)
class CylinderParameterisation(_Mounted):
    """Units on the lateral surface x^2 + y^2 = R^2, |z| <= h / 2 (``size`` = R [m], ``height`` = h [m]).

    Per unit: a 2-vector (c, s) giving the azimuth chart-free, and t in [-1, 1] with z = t h / 2.
    ``tangent`` axes are perpendicular to the surface normal (c, s, 0) / |(c, s)|.
    """

    n: int
    size: float
    height: float
    units: str
    axes: str
    n_pos = 3

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        if not (self.height > 0 and math.isfinite(self.height)):
            raise ValueError(f"height must be a positive length, got {self.height!r}")

    def _pos_bounds(self, k: int):
        return [-BOX, -BOX, -1.0], [BOX, BOX, 1.0]

    def _point(self, ops, k, p):
        hz = 0.5 * self.height / self.size
        if ops.symbolic:
            ca = ops.ca
            r = ca.sqrt(p[0] * p[0] + p[1] * p[1])
            x = ca.vertcat(p[0] / r, p[1] / r, hz * p[2])
            nrm = ca.vertcat(p[0] / r, p[1] / r, ca.SX(0.0))
        else:
            r = math.hypot(p[0], p[1])
            x = np.array([p[0] / r, p[1] / r, hz * p[2]])
            nrm = np.array([p[0] / r, p[1] / r, 0.0])
        return x, nrm

    def _pos_normal(self, p):
        r = math.hypot(p[0], p[1])
        return np.array([p[0] / r, p[1] / r, p[2]])

    def random(self, rng: np.random.Generator) -> np.ndarray:
        theta = rng.standard_normal(self.n_params)
        q = self.per_point
        for k in range(self.n_points):
            theta[q * k + 2] = rng.uniform(-1, 1)
        return self.normalise(theta)

    def _invert(self, x: np.ndarray, k: int, tol: float) -> np.ndarray:
        hz = 0.5 * self.height / self.size
        if abs(math.hypot(x[0], x[1]) - 1) > tol or abs(x[2]) > hz * (1 + tol):
            raise ValueError(f"unit {k + 1} at {x * self.size} is not on the cylinder's lateral surface")
        return np.array([x[0], x[1], np.clip(x[2] / hz, -1, 1)])


def mount_radius(mount: str, size: float, *, half_width: float | None = None, height: float | None = None) -> float:
    """The largest |r| [m] a point of the mount can have (the bounding radius R; see
    :attr:`layout_opt.geometry.registry.Mount.radius`)."""
    from .registry import mount_from_fields

    return mount_from_fields(mount, size, half_width=half_width, height=height).radius


# -- the cube's discrete part -----------------------------------------------------------------------------
def _canonical_counts(c: tuple[int, ...]) -> tuple[int, ...]:
    """Canonical form of face counts (c_+x, c_-x, c_+y, c_-y, c_+z, c_-z) under the 48 cube symmetries:
    a symmetry permutes the three axes and may swap the two faces of each axis."""
    pairs = sorted((tuple(sorted((c[2 * k], c[2 * k + 1]), reverse=True)) for k in range(3)), reverse=True)
    return tuple(v for p in pairs for v in p)


def cube_face_patterns(n_units: int, *, max_per_face: int | None = None) -> list[tuple[int, ...]]:
    """All face-count patterns of ``n_units`` units up to the cube's symmetry group, most balanced first.

    Returns canonical count vectors (c_+x, c_-x, c_+y, c_-y, c_+z, c_-z). Exactly one per orbit of
    the symmetry group on the count vectors (every orbit contains exactly one canonical vector, and
    the canonical form is constant on orbits). Ordered by the spread sum_f (c_f - n/6)^2 (a balanced
    pattern can make A and D isotropic; the order only decides which patterns are tried first).
    """
    cap = n_units if max_per_face is None else min(max_per_face, n_units)
    seen = set()
    for c in itertools.product(range(cap + 1), repeat=5):
        last = n_units - sum(c)
        if 0 <= last <= cap:
            seen.add(_canonical_counts((*c, last)))
    mean = n_units / 6
    return sorted(seen, key=lambda c: (sum((v - mean) ** 2 for v in c), c))


def faces_of_counts(counts: tuple[int, ...]) -> tuple[int, ...]:
    """Face code per unit for a count vector (units numbered face by face)."""
    return tuple(f for f, m in enumerate(counts) for _ in range(m))
