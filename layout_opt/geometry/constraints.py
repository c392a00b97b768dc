"""Mounting constraints: minimum separation between units and keep-out cones, as smooth c <= 0 rows,
with numerical checks of a layout and provable-infeasibility tests run before optimising.

With X = r / a (one row per sensor; a unit's sensors share a row value) and unit points x_k::

    separation   (d / a)^2 - |x_k - x_l|^2 <= 0               for every pair of units k < l
    keep-out     x_k . n - cos(beta) |x_k| <= 0                for every unit k and cone (n, beta)

(the keep-out row says the angle between r_k and the cone axis n is at least beta; |x_k| > 0 on every
mount except a plane board through the origin, where a cone is measured from the origin too).
Both are polynomial / algebraic in X, so exact derivatives come with the rest of the CasADi graph.
``max_per_face`` (cube) is not a smooth constraint: it removes face-count patterns before solving.
A board's outline, keep-outs and footprints add their own rows (:class:`~layout_opt.geometry.board.BoardRows`,
``board``): exact signed distances, C^1 and piecewise C^2 on the feasible side.

Provable infeasibility (:func:`separation_infeasible`):

* sphere of radius R: units at chord distance >= d are at angular distance >= gamma = 2 asin(d / 2R),
  so the spherical caps of angular radius gamma / 2 around them are disjoint; each has area
  2 pi R^2 (1 - cos(gamma / 2)), so m (1 - cos(gamma / 2)) <= 2 (and d <= 2R when m >= 2).
* any mount lying within a ball of radius R: balls of radius d / 2 around the units are disjoint and lie in
  the ball of radius R + d / 2, so m (d / 2)^3 <= (R + d / 2)^3 (a weaker volume bound).
* a board 2a x 2b: discs of radius d / 2 are disjoint inside the (2a + d) x (2b + d) rectangle, so
  m pi d^2 / 4 <= (2a + d)(2b + d).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MountConstraints", "separation_infeasible", "constraint_report", "cap_packing", "disc_packing",
           "ball_packing"]


@dataclass(frozen=True)
class MountConstraints:
    """Hashable mounting constraints of a problem.

    Parameters
    ----------
    min_separation : float or None
        d [m], smallest distance between two units' points.
    keep_out : tuple of ((nx, ny, nz), angle_deg)
        Cones around unit directions n with half-angle beta [deg].
    unit_size : int
        Sensors per unit (consecutive sensors share a point).
    size : float
        a [m] (the normalising length of X).
    board : BoardRows or None
        The rows of a board's outline, keep-outs and footprints (after the separation and cone rows).
    """

    min_separation: float | None = None
    keep_out: tuple[tuple[tuple[float, float, float], float], ...] = ()
    unit_size: int = 1
    size: float = 1.0
    board: object | None = None

    @property
    def active(self) -> bool:
        return self.min_separation is not None or bool(self.keep_out) or (self.board is not None and
                                                                            self.board.has_rows)

    def n_rows(self, n: int) -> int:
        m = n // self.unit_size
        board = self.board.n_rows(n) if self.board is not None else 0
        return (m * (m - 1) // 2 if self.min_separation is not None else 0) + m * len(self.keep_out) + board

    def sx(self, x):
        """The c <= 0 rows as a CasADi column (x: N x 3 SX of r / a)."""
        import casadi as ca

        k = self.unit_size
        pts = [x[i, :].T for i in range(0, int(x.shape[0]), k)]
        rows = []
        if self.min_separation is not None:
            d2 = (self.min_separation / self.size) ** 2
            for i in range(len(pts)):
                for j in range(i + 1, len(pts)):
                    diff = pts[i] - pts[j]
                    rows.append(d2 - ca.dot(diff, diff))
        for n, beta in self.keep_out:
            nv = np.asarray(n, dtype=float) / np.linalg.norm(n)
            cb = math.cos(math.radians(beta))
            for p in pts:
                rows.append(ca.dot(p, ca.DM(nv)) - cb * ca.sqrt(ca.dot(p, p) + 1e-12))
        if self.board is not None:
            rows += self.board.sx(x)
        return ca.vertcat(*rows) if rows else ca.SX(0, 1)

    def row_info(self, n: int) -> list[tuple]:
        """(kind, label, scale, data) of every row of :meth:`sx`, in the same order.

        The scale measures each row against the mount size a (the feasibility rule is c <= tol * scale):
        a separation row (d / a)^2 - |x_k - x_l|^2 ~ 2 (d / a) (d - D) / a has scale 2 d / a, so the
        rule bounds the distance deficit d - D by tol * a [m]; a keep-out row x.n - cos(beta)|x| is a
        length in units of a (scale 1).
        """
        m = n // self.unit_size
        out = []
        if self.min_separation is not None:
            d = float(self.min_separation)
            for i in range(m):
                for j in range(i + 1, m):
                    out.append(("min_separation", f"units {i + 1} and {j + 1} at least {d:g} m apart",
                                2 * d / self.size, (d, float(self.size))))
        for nv, beta in self.keep_out:
            for k in range(m):
                out.append(("keep_out", f"unit {k + 1} outside the {beta:g} deg keep-out cone about "
                                        f"{list(map(float, nv))}", 1.0, (float(self.size),)))
        if self.board is not None:
            out += self.board.row_info(n)
        return out


def constraint_report(cons: MountConstraints, positions: np.ndarray) -> dict:
    """Achieved separation and keep-out angles of a layout (positions (N, 3) [m]), with violations."""
    pts = np.asarray(positions, dtype=float)[:: cons.unit_size]
    out: dict = {}
    if cons.min_separation is not None:
        dist = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
        iu = np.triu_indices(len(pts), 1)
        dmin = float(dist[iu].min()) if iu[0].size else math.inf
        out["min_separation"] = {"required": cons.min_separation, "achieved": dmin,
                                 "violation": max(0.0, cons.min_separation - dmin)}
    if cons.keep_out:
        cones = []
        for n, beta in cons.keep_out:
            nv = np.asarray(n, dtype=float) / np.linalg.norm(n)
            nrm = np.linalg.norm(pts, axis=1)
            ang = np.degrees(np.arccos(np.clip(pts @ nv / np.where(nrm > 0, nrm, 1.0), -1, 1)))
            amin = float(ang.min())
            cones.append({"direction": list(map(float, nv)), "angle_deg": beta, "achieved_deg": amin,
                          "violation_deg": max(0.0, beta - amin)})
        out["keep_out"] = cones
    if cons.board is not None and cons.board.has_rows:
        out["board"] = cons.board.report(positions)
    return out


def separation_infeasible(d: float, n_units: int, mount: str, *, size: float, radius: float,
                          half_width: float | None = None) -> str | None:
    """Why ``n_units`` points at mutual distance >= d cannot fit on the mount (None if no proof).

    The mount's own packing bound (:meth:`layout_opt.geometry.registry.Mount.packing`) with these
    dimensions: the spherical-cap bound on the sphere, the disc bound on a board, the ball bound otherwise.
    """
    if n_units < 2 or d <= 0:
        return None
    from .registry import mount_class

    return mount_class(mount).packing(d, n_units, size=size, radius=radius, half_width=half_width)


def cap_packing(d: float, n_units: int, size: float) -> str | None:
    """Spherical-cap bound on the sphere of radius ``size`` [m] (module docstring)."""
    if n_units < 2 or d <= 0:
        return None
    if d > 2 * size:
        return f"two points of a sphere of radius {size:g} m are at most {2 * size:g} m apart"
    gamma = 2 * math.asin(d / (2 * size))
    cap = 1 - math.cos(gamma / 2)
    m_max = math.floor(2 / cap + 1e-12)
    if n_units > m_max:
        return (f"spherical-cap packing bound: caps of angular radius {math.degrees(gamma / 2):.4g} deg are "
                f"disjoint, so at most {m_max} units fit on the sphere of radius {size:g} m, not {n_units}")
    return None


def disc_packing(d: float, n_units: int, a: float, b: float) -> str | None:
    """Disc bound on the board 2a x 2b [m] (module docstring)."""
    if n_units < 2 or d <= 0:
        return None
    m_max = math.floor((2 * a + d) * (2 * b + d) / (math.pi * d * d / 4) + 1e-12)
    if n_units > m_max:
        return (f"disc packing bound: discs of radius d/2 = {d / 2:g} m are disjoint inside the "
                f"{2 * a + d:g} x {2 * b + d:g} m rectangle, so at most {m_max} units fit, "
                f"not {n_units}")
    return None


def ball_packing(d: float, n_units: int, radius: float) -> str | None:
    """Ball bound for any mount lying within the ball of radius ``radius`` [m] (module docstring)."""
    if n_units < 2 or d <= 0:
        return None
    if d > 2 * radius:
        return f"every point of the mount is within {radius:g} m of the centre, so at most {2 * radius:g} m apart"
    m_max = math.floor(((radius + d / 2) / (d / 2)) ** 3 + 1e-12)
    if n_units > m_max:
        return (f"ball packing bound: balls of radius d/2 = {d / 2:g} m are disjoint inside the ball of radius "
                f"{radius + d / 2:g} m, so at most {m_max} units fit, not {n_units}")
    return None
