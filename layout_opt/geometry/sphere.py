"""Chart-free parameterisations theta -> layout on the sphere of radius a.

Every mounting point k is a free 3-vector x_k with r_k = a x_k / |x_k|; every axis comes from free
3-vectors too::

    free axis        u = y / |y|
    tangent axis     u = t / |t|,  t = y - (y . r^) r^          (r^ = x / |x|)
    dual, tangent    u from y as a tangent axis,  v = r^ x u     (orthonormal, both tangent)
    dual, free       u = y1 / |y1|,  v = t / |t|,  t = y2 - (y2 . u) u   (Gram-Schmidt)
    triaxial, free   e1, e2 by Gram-Schmidt of (y1, y2), e3 = e1 x e2
    triaxial aligned e1, e2, e3 = the body axes (no parameters)

No chart, no pole: the map is smooth wherever the normalised vectors are non-zero, and the objective
is invariant under scaling each block, so every solver runs unconstrained (inside a box) on the
product manifold. At a *normalised* theta (|x_k| = 1, y = the axis itself, tangent where required)
the Euclidean gradient with respect to theta is the Riemannian gradient on the manifold:
d(x/|x|)/dx = (I - x^ x^T) / |x| is the tangent projector when |x| = 1, and likewise for every
normalisation and Gram-Schmidt step. :meth:`SphereParameterisation.normalise` maps any theta there.

The same code builds numpy arrays and CasADi SX expressions (the ``_Ops`` switch), so the symbolic
indices and the numpy reference implementation cannot drift apart silently; a test compares both
with :func:`layout_opt.model.evaluate`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .base import LayoutMap
from .units import UNIT_SIZES, check_units

__all__ = ["SphereParameterisation", "BOX"]

BOX = 2.0  # every theta component is kept in [-BOX, BOX]; normalised starts have |theta_i| <= 1


class _Ops:
    """Vector operations on numpy (3,) arrays or CasADi 3x1 SX columns."""

    def __init__(self, symbolic: bool):
        self.symbolic = symbolic
        if symbolic:
            import casadi as ca

            self.ca = ca

    def dot(self, a, b):
        return self.ca.dot(a, b) if self.symbolic else float(np.dot(a, b))

    def cross(self, a, b):
        return self.ca.cross(a, b) if self.symbolic else np.cross(a, b)

    def unit(self, a):
        return a / (self.ca.sqrt(self.ca.dot(a, a)) if self.symbolic else np.sqrt(np.dot(a, a)))

    def const(self, v):
        return self.ca.SX(self.ca.DM(v)) if self.symbolic else np.asarray(v, dtype=float)


_BODY = np.eye(3)


@dataclass(frozen=True)
class SphereParameterisation(LayoutMap):
    """N sensing axes in ``units`` on the sphere |r| = a, axes of kind ``axes``.

    Parameters
    ----------
    n : int
        Number of single-axis accelerometers.
    size : float
        Sphere radius a [m].
    units : {"single", "dual", "triaxial"}
    axes : {"free", "tangent", "aligned"}

    Notes
    -----
    theta is laid out point by point: [x_k (3), axis vectors of unit k (0, 3 or 6)] for k = 1..N/m.
    Sensors are numbered unit by unit (sensor m k + j is axis j of unit k).
    """

    n: int
    size: float
    units: str
    axes: str

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        if not (np.isfinite(self.size) and self.size > 0):
            raise ValueError(f"size must be a positive length in metres, got {self.size!r}")

    # -- sizes ---------------------------------------------------------------------------------
    @property
    def unit_size(self) -> int:
        return UNIT_SIZES[self.units]

    @property
    def n_points(self) -> int:
        return self.n // self.unit_size

    @property
    def axis_params(self) -> int:
        """Free axis parameters per point."""
        if self.units == "triaxial":
            return 0 if self.axes == "aligned" else 6
        if self.units == "dual" and self.axes == "free":
            return 6
        return 3

    @property
    def per_point(self) -> int:
        return 3 + self.axis_params

    @property
    def n_params(self) -> int:
        return self.n_points * self.per_point

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The box [-BOX, BOX]^n_params."""
        return np.full(self.n_params, -BOX), np.full(self.n_params, BOX)

    # -- the map -----------------------------------------------------------------------------
    def _unit_axes(self, ops: _Ops, rhat, y):
        if self.units == "single":
            if self.axes == "free":
                return [ops.unit(y[0:3])]
            return [ops.unit(y[0:3] - ops.dot(y[0:3], rhat) * rhat)]
        if self.units == "dual":
            if self.axes == "tangent":
                u = ops.unit(y[0:3] - ops.dot(y[0:3], rhat) * rhat)
                return [u, ops.cross(rhat, u)]
            u = ops.unit(y[0:3])
            return [u, ops.unit(y[3:6] - ops.dot(y[3:6], u) * u)]
        if self.axes == "aligned":
            return [ops.const(_BODY[j]) for j in range(3)]
        e1 = ops.unit(y[0:3])
        e2 = ops.unit(y[3:6] - ops.dot(y[3:6], e1) * e1)
        return [e1, e2, ops.cross(e1, e2)]

    def _map(self, theta, ops: _Ops):
        """Lists of unit positions r/a and axes, one entry per sensor."""
        xs, us = [], []
        p = self.per_point
        for k in range(self.n_points):
            blk = theta[p * k: p * (k + 1)]
            rhat = ops.unit(blk[0:3])
            for u in self._unit_axes(ops, rhat, blk[3:p]):
                xs.append(rhat)
                us.append(u)
        return xs, us

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions [m] and unit axes, shapes (N, 3), of parameter vector ``theta`` (n_params,)."""
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (self.n_params,):
            raise ValueError(f"theta must have shape ({self.n_params},), got {theta.shape}")
        xs, us = self._map(theta, _Ops(False))
        return self.size * np.array(xs), np.array(us)

    def symbolic(self, theta):
        """CasADi SX (N x 3) matrices X = r / a and U of an SX column ``theta``."""
        import casadi as ca

        xs, us = self._map(theta, _Ops(True))
        return ca.horzcat(*xs).T, ca.horzcat(*us).T

    # -- starts and normal form --------------------------------------------------------------
    def normalise(self, theta: np.ndarray) -> np.ndarray:
        """The normalised representative of ``theta``: x_k = r_k / a and y = the axes themselves.

        At this point the gradient with respect to theta is the Riemannian gradient (module notes).
        """
        pos, ax = self.arrays(theta)
        return self._theta(pos / self.size, ax)

    def _theta(self, xhat: np.ndarray, ax: np.ndarray) -> np.ndarray:
        m, p = self.unit_size, self.per_point
        out = np.zeros(self.n_params)
        for k in range(self.n_points):
            out[p * k: p * k + 3] = xhat[m * k]
            if self.axis_params:
                out[p * k + 3: p * k + 6] = ax[m * k]
            if self.axis_params == 6:
                out[p * k + 6: p * k + 9] = ax[m * k + 1]
        return out

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """A start uniform on the manifold (normal vectors, normalised), as a normalised theta."""
        theta = rng.standard_normal(self.n_params)
        return self.normalise(theta)

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray:
        """The normalised theta of a layout of this shape, or ValueError saying why it does not fit.

        Sensors must come unit by unit (m consecutive sensors share a point); axis signs are free
        (a flipped axis changes no index), so a dual unit's second axis may be -(r^ x u).
        """
        if layout.n != self.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the problem {self.n}")
        xhat = layout.positions / self.size
        rad = np.linalg.norm(xhat, axis=1)
        if np.max(np.abs(rad - 1)) > tol:
            raise ValueError(f"the layout is not on the sphere of radius {self.size:g} m")
        theta = self._theta(xhat, layout.axes)
        pos, ax = self.arrays(theta)
        m = self.unit_size
        if np.max(np.abs(pos - layout.positions)) > tol * self.size:
            raise ValueError(f"consecutive groups of {m} sensors do not share a point ({self.units} units)")
        cos = np.abs(np.einsum("ij,ij->i", ax, layout.axes))
        if not np.all(np.isfinite(ax)) or np.min(cos) < 1 - tol:
            bad = int(np.argmin(cos))
            raise ValueError(
                f"sensor {layout.names[bad]}'s axis is not reproduced by {self.units} units with "
                f"{self.axes} axes (|cos| = {cos[bad]:.6g})"
            )
        return theta
