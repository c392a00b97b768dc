"""The sphere's map theta -> (X, U) in vectorised numpy with its exact reverse-mode derivative.

:class:`~layout_opt.geometry.sphere.SphereParameterisation` maps every point block independently (the same
formulas for each of its P = N / m units, see that module): this module evaluates all P blocks at once
as (P, 3) arrays and pulls a cotangent (dF/dX, dF/dU) back to dF/dtheta with the hand-written adjoints of
its three operations::

    n = a / |a|                 abar = (nbar - (nbar . n) n) / |a|
    t = y - (y . w) w           ybar = tbar - (tbar . w) w,   wbar = -(y . w) tbar - (tbar . w) y
    c = a x b                   abar = b x cbar,              bbar = cbar x a

Layout: :func:`sphere_forward_t` / :func:`sphere_pullback_t` hold the units in columns (X (3, P), U (3, m, P)),
so every row operation runs over one contiguous row of P numbers (row-wise (P, 3) slices are strided and cost
several times more at N = 768); single free axes normalise (r, y0) together, one pass each way.
:func:`sphere_forward` / :func:`sphere_pullback` give the (N, 3) arrays of ``SphereParameterisation.arrays``.

The fast objective kernel of :mod:`layout_opt.symbolic` uses it at large N; a test compares the map with
``SphereParameterisation.arrays`` and the pull-back with finite differences and with CasADi.
"""

from __future__ import annotations

import numpy as np

from .sphere import SphereParameterisation

__all__ = ["sphere_forward", "sphere_pullback", "sphere_forward_t", "sphere_pullback_t"]


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Column-wise a . b of (3, P) arrays, (P,)."""
    return np.einsum("ip,ip->p", a, b)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Column-wise a x b of (3, P) arrays (rows contiguous: three products per component, no numpy.cross)."""
    out = np.empty(a.shape)
    np.subtract(a[1] * b[2], a[2] * b[1], out=out[0])
    np.subtract(a[2] * b[0], a[0] * b[2], out=out[1])
    np.subtract(a[0] * b[1], a[1] * b[0], out=out[2])
    return out


def _unit(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    nrm = np.sqrt(_dot(a, a))
    return a / nrm, nrm


def _unit_bar(n: np.ndarray, nrm: np.ndarray, nbar: np.ndarray) -> np.ndarray:
    return (nbar - _dot(nbar, n) * n) / nrm


def sphere_forward_t(param: SphereParameterisation, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict]:
    """The map in the transposed layout the fast kernel uses: X = r / a as (3, P) (one column per unit) and
    U as (3, m, P) (axis k of unit p in ``U[:, k, p]``; a read-only broadcast for aligned triads), and the
    tape :func:`sphere_pullback_t` needs. Rows are contiguous, so every operation is one pass over P."""
    npts, pp = param.n_points, param.per_point
    b = np.ascontiguousarray(np.asarray(theta, dtype=float).reshape(npts, pp).T)  # (per_point, P)
    units, axes = param.units, param.axes
    if units == "single" and axes == "free":  # (r, y0) -> (r / |r|, y0 / |y0|): both in one pass
        pair = b.reshape(2, 3, npts)
        nrm = np.sqrt((pair * pair).sum(axis=1))  # (2, P) (einsum costs more on this shape)
        unit = pair / nrm[:, None]
        return unit[0], unit[1][:, None, :], {"rhat": unit[0], "pair": unit, "pair_norm": nrm}
    rhat, nr = _unit(b[0:3])
    tape: dict = {"rhat": rhat, "nr": nr}
    if units == "triaxial" and axes == "aligned":
        uu = np.broadcast_to(np.eye(3)[:, :, None], (3, 3, npts))
    elif axes == "tangent":  # single or dual tangent: u from y0 projected on the tangent plane
        y0 = b[3:6]
        d = _dot(y0, rhat)
        u, nt = _unit(y0 - d * rhat)
        tape.update(y0=y0, d=d, u=u, nt=nt)
        if units == "single":
            uu = u[:, None, :]
        else:
            uu = np.empty((3, 2, npts))
            uu[:, 0] = u
            uu[:, 1] = _cross(rhat, u)
    elif units == "single":  # free single axis
        u, n0 = _unit(b[3:6])
        tape.update(u=u, n0=n0)
        uu = u[:, None, :]
    else:  # dual free or triaxial free: Gram-Schmidt of (y0, y1)
        u, n0 = _unit(b[3:6])
        y1 = b[6:9]
        d = _dot(y1, u)
        v, nt = _unit(y1 - d * u)
        tape.update(u=u, n0=n0, y1=y1, d=d, v=v, nt=nt)
        uu = np.empty((3, 3 if units == "triaxial" else 2, npts))
        uu[:, 0] = u
        uu[:, 1] = v
        if units == "triaxial":
            uu[:, 2] = _cross(u, v)
    return rhat, uu, tape


def sphere_pullback_t(param: SphereParameterisation, tape: dict, xbar: np.ndarray, ubar: np.ndarray) -> np.ndarray:
    """dF/dtheta (n_params,) from dF/dX (3, P) and dF/dU (3, m, P) (:func:`sphere_forward_t`'s layout)."""
    npts = param.n_points
    if "pair" in tape:  # single free axes: n = a / |a| on both vectors, abar = (nbar - (nbar . n) n) / |a|
        unit, nrm = tape["pair"], tape["pair_norm"]
        nbar = np.empty((2, 3, npts))
        nbar[0] = xbar
        nbar[1] = ubar[:, 0]
        nbar -= (nbar * unit).sum(axis=1)[:, None] * unit
        res = np.empty((npts, 6))  # written through its transpose: no copy back to theta's order
        np.divide(nbar, nrm[:, None], out=res.T.reshape(2, 3, npts))
        return res.ravel()
    rhat = tape["rhat"]
    rbar = xbar
    res = np.empty((npts, param.per_point))
    out = res.T  # (per_point, P) view of theta's order
    units, axes = param.units, param.axes
    if units == "triaxial" and axes == "aligned":
        pass
    elif axes == "tangent":
        u, y0, d = tape["u"], tape["y0"], tape["d"]
        ub = ubar[:, 0]
        if units == "dual":  # v = rhat x u
            vb = ubar[:, 1]
            rbar = rbar + _cross(u, vb)
            ub = ub + _cross(vb, rhat)
        tb = _unit_bar(u, tape["nt"], ub)  # t = y0 - (y0 . r) r
        tr = _dot(tb, rhat)
        out[3:6] = tb - tr * rhat
        rbar = rbar - d * tb - tr * y0
    elif units == "single":
        out[3:6] = _unit_bar(tape["u"], tape["n0"], ubar[:, 0])
    else:
        u, v, y1, d = tape["u"], tape["v"], tape["y1"], tape["d"]
        ub = ubar[:, 0]
        vb = ubar[:, 1]
        if units == "triaxial":  # e3 = u x v
            wb = ubar[:, 2]
            ub = ub + _cross(v, wb)
            vb = vb + _cross(wb, u)
        tb = _unit_bar(v, tape["nt"], vb)  # t = y1 - (y1 . u) u
        tu = _dot(tb, u)
        out[6:9] = tb - tu * u
        ub = ub - d * tb - tu * y1
        out[3:6] = _unit_bar(u, tape["n0"], ub)
    out[0:3] = _unit_bar(rhat, tape["nr"], rbar)
    return res.ravel()


def sphere_forward(param: SphereParameterisation, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict]:
    """X = r / a and U (both (N, 3), sensor i = unit i // m, axis i % m) of ``theta`` (n_params,), and the
    tape :func:`sphere_pullback` needs (:func:`sphere_forward_t` rearranged)."""
    rhat, uu, tape = sphere_forward_t(param, theta)
    m = uu.shape[1]
    x = np.repeat(rhat.T, m, axis=0)
    u = np.ascontiguousarray(np.transpose(uu, (2, 1, 0)).reshape(-1, 3))
    return x, u, tape


def sphere_pullback(param: SphereParameterisation, tape: dict, xbar: np.ndarray, ubar: np.ndarray) -> np.ndarray:
    """dF/dtheta (n_params,) from dF/dX and dF/dU (both (N, 3), :func:`sphere_forward`'s order)."""
    npts, m = param.n_points, param.unit_size
    xb = np.ascontiguousarray(np.asarray(xbar, dtype=float).reshape(npts, m, 3).sum(axis=1).T)
    ub = np.ascontiguousarray(np.transpose(np.asarray(ubar, dtype=float).reshape(npts, m, 3), (2, 1, 0)))
    return sphere_pullback_t(param, tape, xb, ub)
