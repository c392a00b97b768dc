"""The sphere's map theta -> (X, U) in vectorised numpy with its exact reverse-mode derivative.

:class:`~layout_opt.geometry.sphere.SphereParameterisation` maps every point block independently (the same
formulas for each of its P = N / m units, see that module): this module evaluates all P blocks at once
as (P, 3) arrays and pulls a cotangent (dF/dX, dF/dU) back to dF/dtheta with the hand-written adjoints of
its three operations::

    n = a / |a|                 abar = (nbar - (nbar . n) n) / |a|
    t = y - (y . w) w           ybar = tbar - (tbar . w) w,   wbar = -(y . w) tbar - (tbar . w) y
    c = a x b                   abar = b x cbar,              bbar = cbar x a

The fast objective kernel of :mod:`layout_opt.symbolic` uses it at large N; a test compares the map with
``SphereParameterisation.arrays`` and the pull-back with finite differences and with CasADi.
"""

from __future__ import annotations

import numpy as np

from .sphere import SphereParameterisation

__all__ = ["sphere_forward", "sphere_pullback"]


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a . b as a column (P, 1)."""
    return np.einsum("ij,ij->i", a, b)[:, None]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b (P, 3) (numpy.cross's generic broadcasting costs several times more at these sizes)."""
    out = np.empty(a.shape)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _unit(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    nrm = np.sqrt(_dot(a, a))
    return a / nrm, nrm


def _unit_bar(n: np.ndarray, nrm: np.ndarray, nbar: np.ndarray) -> np.ndarray:
    return (nbar - _dot(nbar, n) * n) / nrm


def sphere_forward(param: SphereParameterisation, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict]:
    """X = r / a and U (both (N, 3)) of ``theta`` (n_params,), and the tape :func:`sphere_pullback` needs."""
    blk = np.asarray(theta, dtype=float).reshape(param.n_points, param.per_point)
    rhat, nr = _unit(blk[:, 0:3])
    tape: dict = {"rhat": rhat, "nr": nr}
    units, axes = param.units, param.axes
    if units == "triaxial" and axes == "aligned":
        ax = [np.broadcast_to(np.eye(3)[j], rhat.shape) for j in range(3)]
    elif axes == "tangent":  # single or dual tangent: u from y0 projected on the tangent plane
        y0 = blk[:, 3:6]
        d = _dot(y0, rhat)
        u, nt = _unit(y0 - d * rhat)
        tape.update(y0=y0, d=d, u=u, nt=nt)
        ax = [u] if units == "single" else [u, _cross(rhat, u)]
    elif units == "single":  # free single axis
        u, n0 = _unit(blk[:, 3:6])
        tape.update(u=u, n0=n0)
        ax = [u]
    else:  # dual free or triaxial free: Gram-Schmidt of (y0, y1)
        u, n0 = _unit(blk[:, 3:6])
        y1 = blk[:, 6:9]
        d = _dot(y1, u)
        v, nt = _unit(y1 - d * u)
        tape.update(u=u, n0=n0, y1=y1, d=d, v=v, nt=nt)
        ax = [u, v] if units == "dual" else [u, v, _cross(u, v)]
    if len(ax) == 1:
        return rhat, ax[0], tape
    x = np.repeat(rhat, len(ax), axis=0)
    uu = np.stack(ax, axis=1).reshape(-1, 3)
    return x, uu, tape


def sphere_pullback(param: SphereParameterisation, tape: dict, xbar: np.ndarray, ubar: np.ndarray) -> np.ndarray:
    """dF/dtheta (n_params,) from dF/dX and dF/dU (both (N, 3)) at the point of ``tape``."""
    npts, m = param.n_points, param.unit_size
    rhat = tape["rhat"]
    rbar = xbar if m == 1 else xbar.reshape(npts, m, 3).sum(axis=1)
    ab = ubar.reshape(npts, m, 3)
    out = np.empty((npts, param.per_point))
    units, axes = param.units, param.axes
    if units == "triaxial" and axes == "aligned":
        pass
    elif axes == "tangent":
        u, y0, d = tape["u"], tape["y0"], tape["d"]
        ub = ab[:, 0].copy()
        if units == "dual":  # v = rhat x u
            vb = ab[:, 1]
            rbar = rbar + _cross(u, vb)
            ub += _cross(vb, rhat)
        tb = _unit_bar(u, tape["nt"], ub)  # t = y0 - (y0 . r) r
        tr = _dot(tb, rhat)
        out[:, 3:6] = tb - tr * rhat
        rbar = rbar - d * tb - tr * y0
    elif units == "single":
        out[:, 3:6] = _unit_bar(tape["u"], tape["n0"], ab[:, 0])
    else:
        u, v, y1, d = tape["u"], tape["v"], tape["y1"], tape["d"]
        ub = ab[:, 0].copy()
        vb = ab[:, 1].copy()
        if units == "triaxial":  # e3 = u x v
            wb = ab[:, 2]
            ub += _cross(v, wb)
            vb += _cross(wb, u)
        tb = _unit_bar(v, tape["nt"], vb)  # t = y1 - (y1 . u) u
        tu = _dot(tb, u)
        out[:, 6:9] = tb - tu * u
        ub += -d * tb - tu * y1
        out[:, 3:6] = _unit_bar(u, tape["n0"], ub)
    out[:, 0:3] = _unit_bar(rhat, tape["nr"], rbar)
    return out.ravel()

