"""Convex relaxation of candidate-site design (cvxpy): lower bounds and good starts.

Choose n units out of M candidate units (a unit = a mounting point with its k sensing axes). Each
candidate c contributes the information H_c^T H_c of its k rows (H = the scaled observation matrix of
the decoding model). Relaxing the 0/1 choice to weights w_c in [0, 1] with sum w = n gives a convex
problem in the information M(w) = sum_c w_c H_c^T H_c:

* ``A``-optimal: minimise tr of the (f, alpha) block of M^-1 = sum_{k<6} e_k^T M^-1 e_k (cvxpy's
  ``matrix_frac``); for model 6 this is GDOP^2, for models 9/11/12 the effective GDOP^2 (the block of
  the inverse is the inverse of the Schur complement, so nuisance terms are accounted for).
* ``D``-optimal: maximise log det M (all unknowns of the model).
* ``E``-optimal: maximise t subject to [[M_ff - t I, M_fq], [M_qf, M_qq]] >= 0, i.e. the smallest
  eigenvalue of the Schur complement (the (f, alpha) information) is at least t.

Every 0/1 selection of n candidates is feasible for the relaxation, so the relaxed A-optimum is a lower
bound on GDOP^2 (effective) of **every layout drawn from these candidates** - not of all layouts on the
mount; the candidate grid must be fine enough for that to mean something. The weights are rounded to a
selection (the n largest) and polished by a swap search; the result reports both and the gap.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from .model import Layout, observation_matrix

__all__ = ["Candidates", "RelaxationResult", "sphere_candidates", "cube_candidates", "relax", "selection_trace"]


@dataclass(frozen=True, eq=False)
class Candidates:
    """M candidate units: ``positions`` (M, 3) [m], ``axes`` (M, k, 3) unit vectors, and the size a [m]."""

    positions: np.ndarray
    axes: np.ndarray
    size: float
    description: str = ""

    def __post_init__(self) -> None:
        p = np.asarray(self.positions, dtype=float)
        u = np.asarray(self.axes, dtype=float)
        if u.ndim == 2:
            u = u[:, None, :]
        if p.ndim != 2 or p.shape[1] != 3 or u.shape[0] != p.shape[0] or u.shape[2] != 3:
            raise ValueError(f"candidates need positions (M, 3) and axes (M, k, 3), got {p.shape} and {u.shape}")
        u = u / np.linalg.norm(u, axis=2, keepdims=True)
        object.__setattr__(self, "positions", p)
        object.__setattr__(self, "axes", u)

    @property
    def m(self) -> int:
        return int(self.positions.shape[0])

    @property
    def k(self) -> int:
        return int(self.axes.shape[1])

    def layout(self, selection, name: str = "relaxation") -> Layout:
        """The layout of the selected candidate units."""
        sel = list(selection)
        pos = np.repeat(self.positions[sel], self.k, axis=0)
        ax = self.axes[sel].reshape(-1, 3)
        return Layout(name=name, size=self.size, positions=pos, axes=ax,
                      meta={"status": "optimised", "source": f"convex relaxation: {self.description}"})

    def exact_for(self, model: str) -> Candidates:
        """The candidates for which ``model`` is exact (model 9: all squared-rate coefficients zero; model 11:
        every axis perpendicular to its lever arm); the relaxation itself cannot impose that."""
        from .model import rate_coefficients

        pos = np.repeat(self.positions, self.k, axis=0)
        q = rate_coefficients(pos, self.axes.reshape(-1, 3)).reshape(self.m, self.k, 6) / self.size
        ur = np.einsum("ckj,ckj->ck", self.axes, np.repeat(self.positions[:, None, :], self.k, axis=1)) / self.size
        if model == "9":
            keep = np.all(np.abs(q[:, :, :3]) < 1e-9, axis=(1, 2))
        elif model == "11":
            keep = np.all(np.abs(ur) < 1e-9, axis=1)
        else:
            keep = np.ones(self.m, dtype=bool)
        return Candidates(self.positions[keep], self.axes[keep], self.size,
                          f"{self.description}, exact for model {model} ({int(keep.sum())} of {self.m})")

    def rows(self, model: str) -> np.ndarray:
        """Scaled observation rows per candidate, shape (M, k, n_unknowns)."""
        lay = Layout(name="cand", size=self.size, positions=np.repeat(self.positions, self.k, axis=0),
                     axes=self.axes.reshape(-1, 3))
        h = observation_matrix(lay, model)
        return h.reshape(self.m, self.k, -1)


def _fibonacci_sphere(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = math.pi * (1 + math.sqrt(5)) * i
    rho = np.sqrt(1 - z**2)
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)


def _tangent_basis(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ref = np.array([0.0, 0.0, 1.0]) if abs(p[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    t1 = np.cross(ref, p)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(p, t1)


def sphere_candidates(n_points: int, size: float, *, units: str = "single", angles: int = 4,
                      extra_points=None) -> Candidates:
    """Candidate units on the sphere of radius ``size``: a Fibonacci grid of ``n_points`` (plus optional
    ``extra_points``, unit vectors), each with ``angles`` tangent orientations (single: tangent axis at
    angle pi j / angles; dual: the orthogonal tangent pair turned by pi j / (2 angles))."""
    pts = _fibonacci_sphere(n_points)
    if extra_points is not None:
        ep = np.atleast_2d(np.asarray(extra_points, dtype=float))
        pts = np.vstack([pts, ep / np.linalg.norm(ep, axis=1, keepdims=True)])
    pos, ax = [], []
    for p in pts:
        t1, t2 = _tangent_basis(p)
        for j in range(angles):
            th = math.pi * j / angles if units == "single" else math.pi * j / (2 * angles)
            u = math.cos(th) * t1 + math.sin(th) * t2
            pos.append(size * p)
            ax.append([u] if units == "single" else [u, np.cross(p, u)])
    return Candidates(np.array(pos), np.array(ax), size,
                      f"{len(pts)} sphere points x {angles} tangent orientations ({units})")


def cube_candidates(per_edge: int, size: float, *, units: str = "single") -> Candidates:
    """Candidate units on the cube of half-side ``size``: a per_edge x per_edge grid on each face (edges
    and corners included), axes along the two in-face coordinate axes and their diagonals (single), or the
    in-face coordinate pair (dual)."""
    g = np.linspace(-1.0, 1.0, per_edge)
    pos, ax = [], []
    for k in range(3):
        i, j = [x for x in range(3) if x != k]
        for s in (-1.0, 1.0):
            for a in g:
                for b in g:
                    p = np.zeros(3)
                    p[k], p[i], p[j] = s, a, b
                    ei, ej = np.eye(3)[i], np.eye(3)[j]
                    if units == "single":
                        for u in (ei, ej, (ei + ej) / math.sqrt(2), (ei - ej) / math.sqrt(2)):
                            pos.append(size * p)
                            ax.append([u])
                    else:
                        pos.append(size * p)
                        ax.append([ei, ej])
    return Candidates(np.array(pos), np.array(ax), size, f"cube faces, {per_edge}x{per_edge} grid ({units})")


def selection_trace(rows: np.ndarray, selection) -> float:
    """Effective GDOP^2 = tr of the (f, alpha) block of (H^T H)^-1 for the selected candidates (inf if singular)."""
    h = rows[list(selection)].reshape(-1, rows.shape[2])
    m = h.T @ h
    try:
        c = np.linalg.inv(m)
    except np.linalg.LinAlgError:
        return math.inf
    if not np.all(np.isfinite(c)) or np.linalg.cond(m) > 1e12:
        return math.inf
    return float(np.trace(c[:6, :6]))


def _polish(rows: np.ndarray, start: list[int], pool: list[int], rounds: int) -> tuple[list[int], float]:
    """Best-improvement swaps of one selected unit for one unselected pool unit, until none helps."""
    sel = list(start)
    best = selection_trace(rows, sel)
    for _ in range(rounds):
        improved = False
        for a in range(len(sel)):
            for c in pool:
                if c in sel:
                    continue
                trial = sel.copy()
                trial[a] = c
                v = selection_trace(rows, trial)
                if v < best - 1e-12:
                    sel, best, improved = trial, v, True
        if not improved:
            break
    return sel, best


def _greedy(rows: np.ndarray, infos: np.ndarray, order: list[int], n_units: int, eps: float = 1e-6) -> list[int]:
    """Greedy A-optimal selection on the information regularised by eps I (so early steps are defined)."""
    p = infos.shape[1]
    m = eps * np.eye(p)
    sel: list[int] = []
    for _ in range(n_units):
        best, arg = math.inf, None
        for c in order:
            if c in sel:
                continue
            v = float(np.trace(np.linalg.inv(m + infos[c])[:6, :6]))
            if v < best - 1e-12:
                best, arg = v, c
        sel.append(arg)
        m = m + infos[arg]
    return sel


@dataclass(frozen=True, eq=False)
class RelaxationResult:
    """Outcome of :func:`relax`.

    Attributes
    ----------
    relaxed_value : float
        Optimum of the relaxation: GDOP^2 lower bound (A), log det M (D) or lambda_min (E).
    bound_gdop : float or None
        sqrt(relaxed A value): a lower bound on the effective GDOP of any selection (A only).
    weights : ndarray (M,)
    selection : tuple of int
        The n candidate units chosen after rounding and swap polishing.
    rounded_gdop, polished_gdop : float
        Effective GDOP of the top-n rounding and of the final selection (the better of top-n and greedy,
        polished by swaps).
    gap : float or None
        polished_gdop - bound_gdop (A only).
    """

    criterion: str
    model: str
    n_units: int
    status: str
    solver: str
    relaxed_value: float
    bound_gdop: float | None
    weights: np.ndarray
    selection: tuple[int, ...]
    rounded_gdop: float
    polished_gdop: float
    gap: float | None
    time_s: float
    candidates: Candidates


def relax(candidates: Candidates, n_units: int, *, model: str = "6", criterion: str = "A",
          solver: str | None = None, polish_rounds: int = 20) -> RelaxationResult:
    """Solve the relaxed design problem and round it (see the module docstring).

    Parameters
    ----------
    candidates : Candidates
    n_units : int
        Units to choose (N / k sensors).
    model : {"6", "9", "11", "12"}
    criterion : {"A", "D", "E"}
    solver : str, optional
        cvxpy solver name (default Clarabel, else SCS).
    """
    if criterion not in ("A", "D", "E"):
        raise ValueError(f"criterion must be A, D or E, got {criterion!r}")
    if not 1 <= n_units <= candidates.m:
        raise ValueError(f"n_units = {n_units} must be between 1 and the {candidates.m} candidates")
    t0 = time.perf_counter()
    rows = candidates.rows(model)  # (M, k, p)
    p = rows.shape[2]
    infos = np.einsum("cki,ckj->cij", rows, rows)  # (M, p, p)
    w = cp.Variable(candidates.m, nonneg=True)
    # M(w) = sum_c w_c I_c, written as one matrix product for speed
    m_expr = cp.reshape(infos.reshape(candidates.m, p * p).T @ w, (p, p), order="C")
    m_sym = (m_expr + m_expr.T) / 2
    cons = [w <= 1, cp.sum(w) == n_units]
    if criterion == "A":
        obj = cp.Minimize(sum(cp.matrix_frac(np.eye(p)[:, k], m_sym) for k in range(6)))
    elif criterion == "D":
        obj = cp.Maximize(cp.log_det(m_sym))
    else:
        t = cp.Variable()
        shift = np.zeros((p, p))
        shift[:6, :6] = np.eye(6)
        cons.append(m_sym - t * shift >> 0)
        obj = cp.Maximize(t)
    prob = cp.Problem(obj, cons)
    chosen = solver or ("CLARABEL" if "CLARABEL" in cp.installed_solvers() else "SCS")
    try:
        prob.solve(solver=chosen)
        status = prob.status
    except cp.error.SolverError as exc:
        status = f"solver_error: {exc}"
    weights = np.clip(np.asarray(w.value if w.value is not None else np.zeros(candidates.m)), 0, 1)
    value = float(prob.value) if prob.value is not None else math.nan
    # Rounding: the n largest weights and a greedy pass (add the candidate that most lowers the regularised
    # effective trace, in weight order on ties); keep the better, then swap while it improves.
    order = [int(i) for i in np.argsort(-weights, kind="stable")]
    top = order[:n_units]
    rounded = selection_trace(rows, top)
    greedy = _greedy(rows, infos, order, n_units)
    pool = order[: max(4 * n_units, int(np.sum(weights > 1e-3)))]
    polished_runs = [_polish(rows, start, pool, polish_rounds) for start in (top, greedy)]
    sel, best = min(polished_runs, key=lambda sv: sv[1])
    bound = math.sqrt(value) if criterion == "A" and status in ("optimal", "optimal_inaccurate") else None
    polished = math.sqrt(best) if math.isfinite(best) else math.inf
    return RelaxationResult(
        criterion=criterion, model=str(model), n_units=n_units, status=str(status), solver=chosen,
        relaxed_value=value, bound_gdop=bound, weights=weights, selection=tuple(sorted(sel)),
        rounded_gdop=math.sqrt(rounded) if math.isfinite(rounded) else math.inf, polished_gdop=polished,
        gap=(polished - bound) if bound is not None else None, time_s=time.perf_counter() - t0,
        candidates=candidates,
    )
