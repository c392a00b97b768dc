"""The convex relaxation of a node (cvxpy): its optimum M* gives the dual point Z = M*^-1 E.

A node fixes bounds on the units per group (l_g <= n_g <= u_g, sum n_g = N). Relaxing each unit's
information to the convex hull of its set S_g (:mod:`.groups`) and the counts to reals gives a convex
problem in the information M::

    minimise tr T   s.t.  [[T, E^T], [E, M]] >= 0,   M = sum_g (mixture of n_g elements of conv S_g)

* vertex and circle groups: a PSD block S_v (d x d) per vertex (circle: per sampled angle) with
  contribution P_v S_v P_v^T and sum_v tr S_v = n_g (rigid units: a weight w_v >= 0 and P_v P_v^T);
* trigonometric units: the moments z_1 = sum e^(i t), z_2 = sum e^(2 i t) of the n_g angles, in the
  Caratheodory-Toeplitz body [[n, z1, z2], [z1*, n, z1], [z2*, z1*, n]] >= 0 (the convex hull of the
  moment curve; only |z_2| <= n when the first harmonic is absent), contribution n C0 + Re z1 C1 +
  Im z1 S1 + Re z2 C2 + Im z2 S2.

Only the dual point matters for the proof (:mod:`.dual` evaluates the bound rigorously at Z, over the
*continuous* groups, whatever the sampling and the solver's tolerance); the relaxation's own optimum is
reported as ``relaxed`` for information. One problem is compiled per cell and re-solved per node with the
count bounds as parameters.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

__all__ = ["Relaxation", "RelaxationPoint"]

_OPTS = {"CLARABEL": {"tol_gap_abs": 1e-12, "tol_gap_rel": 1e-12, "tol_feas": 1e-12, "max_iter": 400}}


@dataclass(frozen=True, eq=False)
class RelaxationPoint:
    """The relaxation at one node: status, relaxed optimum (squared index), M* and the dual point Z."""

    status: str
    relaxed: float
    m: np.ndarray | None
    z: np.ndarray | None


class Relaxation:
    """The compiled relaxation of a set of groups (see the module docstring).

    Parameters
    ----------
    groups : sequence
        :class:`~.groups.VertexGroup`, :class:`~.groups.CircleGroup` or :class:`~.groups.TrigGroup`.
    columns : tuple of int
        The objective's unknown columns.
    total : int
        Units in all (N / unit size).
    per_arc : int
        Sampled angles per circle arc in the primal (the bound itself uses the whole arc).
    """

    def __init__(self, groups, columns, total: int, *, per_arc: int = 24):
        import cvxpy as cp

        self.groups = tuple(groups)
        self.columns = tuple(columns)
        self.total = int(total)
        g_count = len(self.groups)
        p = _dimension(self.groups[0])
        e = np.zeros((p, len(self.columns)))
        for j, c in enumerate(self.columns):
            e[c, j] = 1.0
        self.e = e
        n = cp.Variable(g_count)
        self.lower = cp.Parameter(g_count)
        self.upper = cp.Parameter(g_count)
        cons = [n >= self.lower, n <= self.upper, cp.sum(n) == self.total]
        m_terms = []
        for gi, grp in enumerate(self.groups):
            if grp.kind in ("vertex", "circle"):
                mats = list(grp.mats) if grp.kind == "vertex" else grp.sample(per_arc)
                if grp.rigid:
                    w = cp.Variable(len(mats), nonneg=True)
                    cons.append(cp.sum(w) == n[gi])
                    m_terms += [w[i] * (mt @ mt.T) for i, mt in enumerate(mats)]
                else:
                    d = mats[0].shape[1]
                    blocks = [cp.Variable((d, d), PSD=True) for _ in mats]
                    cons.append(sum(cp.trace(b) for b in blocks) == n[gi])
                    m_terms += [mt @ b @ mt.T for mt, b in zip(mats, blocks, strict=True)]
            else:
                c0, c1, s1, c2, s2 = grp.coef
                x1, y1, x2, y2 = (cp.Variable() for _ in range(4))
                if grp.first_harmonic:
                    re = cp.bmat([[n[gi], x1, x2], [x1, n[gi], x1], [x2, x1, n[gi]]])
                    im = cp.bmat([[0, y1, y2], [-y1, 0, y1], [-y2, -y1, 0]])
                    big = cp.bmat([[re, -im], [im, re]])
                    cons.append((big + big.T) / 2 >> 0)
                else:
                    cons.append(cp.SOC(n[gi], cp.hstack([x2, y2])))
                m_terms.append(n[gi] * c0 + x1 * c1 + y1 * s1 + x2 * c2 + y2 * s2)
        m = sum(m_terms)
        k = len(self.columns)
        t = cp.Variable((k, k), symmetric=True)
        lmi = cp.bmat([[t, e.T], [e, m]])
        cons.append((lmi + lmi.T) / 2 >> 0)
        self._m = m
        self._problem = cp.Problem(cp.Minimize(cp.trace(t)), cons)

    def solve(self, lower, upper) -> RelaxationPoint:
        """Solve at count bounds ``lower <= n <= upper`` (arrays of length G)."""
        import cvxpy as cp

        self.lower.value = np.asarray(lower, dtype=float)
        self.upper.value = np.asarray(upper, dtype=float)
        status = "error"
        for solver in ("CLARABEL", "SCS"):
            if solver not in cp.installed_solvers():
                continue
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    self._problem.solve(solver=solver, **_OPTS.get(solver, {}))
                status = str(self._problem.status)
            except (cp.error.SolverError, ValueError, ArithmeticError) as exc:
                status = f"solver_error: {type(exc).__name__}"
                continue
            if status in ("optimal", "optimal_inaccurate"):
                break
        if status not in ("optimal", "optimal_inaccurate") or self._m.value is None:
            return RelaxationPoint(status, math.nan, None, None)
        mv = np.asarray(self._m.value, dtype=float)
        mv = (mv + mv.T) / 2
        try:
            z = np.linalg.solve(mv, self.e)
        except np.linalg.LinAlgError:
            z = np.linalg.lstsq(mv, self.e, rcond=None)[0]
        return RelaxationPoint(status, float(self._problem.value), mv, z)


def _dimension(group) -> int:
    if group.kind == "vertex":
        return int(group.mats[0].shape[0])
    if group.kind == "circle":
        return int(group.arcs[0][0].shape[0])
    return int(group.coef[0].shape[0])
