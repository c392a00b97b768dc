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

__all__ = ["Candidates", "RelaxationResult", "sphere_candidates", "cube_candidates", "relax", "selection_trace",
           "SiteSearchResult", "branch_and_bound_sites"]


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


# ----------------------------------------------------------------------------------------------------
# Candidate sites past exact enumeration: branch and bound with the relaxation as the node bound
# ----------------------------------------------------------------------------------------------------
#
# The problem. C candidates (a site with one of its allowed axis sets), grouped by site; choose m sites and
# one candidate at each: w_c in {0, 1}, sum_{c in s} w_c <= 1 per site s, sum_c w_c = m, and no two chosen
# sites closer than min_separation (conflicting pairs). The objective is sum_k lambda_k phi_k(w) with
#
#     phi_k(w) = tr ( E_k^T M_{I_k}(w)^-1 E_k ),   M(w) = sum_c w_c H_c^T H_c,
#
# I_k the unknowns index k needs (its target block plus the nuisance block) and E_k its target columns
# within I_k: gdop^2 = tr of the (f, alpha) block of M^-1, p_gdop^2 = tr (S_11)^-1 = the f block of
# (M restricted to f and the nuisance)^-1, w_gdop^2 likewise (the definitions of layout_opt.symbolic).
# Each phi_k is convex in w (matrix_frac of an affine matrix), so relaxing w_c in [0, 1] gives a convex
# problem whose optimum is a lower bound on every selection (Boyd & Vandenberghe, Convex Optimization,
# sec. 7.5: the relaxed A-optimal experiment design).
#
# A bound that holds whatever the solver's tolerance. For convex differentiable phi and ANY w0 with M(w0)
# positive definite (w0 need not be feasible, nor optimal),
#
#     phi(w) >= phi(w0) + g(w0) . (w - w0)   for every w,       g_c = -|| H_{c,I} M_I(w0)^-1 E ||_F^2,
#
# so min over the node's polytope W of phi >= phi(w0) - g . w0 + min_{w in W} g . w. The last term is a
# linear programme solved exactly by sorting: every g_c <= 0, fixed candidates count with their g, and the
# r free sites still to choose contribute their r smallest per-site minima (conflicts are not imposed in it:
# a larger polytope, a smaller - still valid - bound; branching imposes them). This is the Frank-Wolfe
# (Lagrangian) dual value at w0: the numerical solver (cvxpy / Clarabel) only proposes w0, the bound is
# then evaluated from closed formulas, and lowered by a margin of 64 q eps cond(M_I(w0)) times the magnitude
# of its terms, which exceeds the floating-point error of the Cholesky solve and the sums (Higham, Accuracy
# and Stability of Numerical Algorithms, ch. 10). Under that standard error bound it is a proof.
#
# The search: best-first over nodes (sites fixed to a candidate or excluded), a child first tested with its
# parent's w0 (no solve), solved only when that does not prune it; a node whose completions number at most
# ``leaf_size`` is enumerated exactly; every solved node's weights are rounded to a selection (incumbent).
# Nodes whose bound reaches the incumbent within ``rel_tol`` are pruned. When the tree is exhausted the
# incumbent is optimal over the site list to ``rel_tol`` (relative); when ``max_nodes`` stops it first, the
# smallest bound of the open nodes is the proven lower bound and the gap is reported.


@dataclass(frozen=True)
class SiteSearchResult:
    """Outcome of :func:`branch_and_bound_sites`; objective values are sum_k lambda_k index_k^2 (traces).

    Attributes
    ----------
    selection : tuple of int or None
        Candidate index per chosen site (None when no selection has a finite objective).
    value : float
        Objective of ``selection`` (inf if none).
    lower_bound : float
        Proven lower bound of the objective over every feasible selection (equal to ``value`` up to
        ``rel_tol`` when ``proven``).
    root_bound : float
        The relaxation's bound at the root (before branching).
    proven : bool
        The tree was exhausted: ``selection`` is optimal over the site list within ``rel_tol``.
    nodes, leaves, evaluated : int
        Relaxations solved, leaves enumerated, exact selection evaluations.
    """

    selection: tuple[int, ...] | None
    value: float
    lower_bound: float
    root_bound: float
    proven: bool
    nodes: int
    leaves: int
    evaluated: int
    time_s: float
    rel_tol: float


class _SiteRelaxation:
    """The relaxation of one site problem: value, gradient, the safe bound and the parametrised cvxpy model."""

    def __init__(self, rows: np.ndarray, site_of: np.ndarray, n_sites: int, n_units: int,
                 terms: tuple[tuple[float, tuple[int, ...], int], ...]):
        self.rows = rows  # (C, k, p)
        self.infos = np.einsum("cki,ckj->cij", rows, rows)
        self.site_of = site_of
        self.n_sites = n_sites
        self.m = n_units
        self.terms = terms  # (weight, index set I, number of target columns t): the target is I[:t]
        self.by_site = [np.flatnonzero(site_of == s) for s in range(n_sites)]
        self._cvx = None

    # -- closed formulas ------------------------------------------------------------------------
    def value_grad(self, w: np.ndarray) -> tuple[float, np.ndarray, float]:
        """(sum_k lambda_k phi_k(w), its gradient (C,), the largest cond(M_I)); (inf, 0, inf) if singular."""
        f, g, kappa = 0.0, np.zeros(len(w)), 1.0
        m_full = np.tensordot(w, self.infos, axes=1)
        for lam, idx, t in self.terms:
            mi = m_full[np.ix_(idx, idx)]
            mi = (mi + mi.T) / 2
            ev = np.linalg.eigvalsh(mi)
            if not ev[0] > 1e-12 * max(ev[-1], 1e-300):
                return math.inf, g, math.inf
            chol = np.linalg.cholesky(mi)
            x = np.linalg.solve(chol.T, np.linalg.solve(chol, np.eye(len(idx))[:, :t]))  # M_I^-1 E, (q, t)
            f += lam * float(np.trace(x[:t]))
            hx = np.einsum("ckq,qt->ckt", self.rows[:, :, list(idx)], x)
            g -= lam * np.einsum("ckt,ckt->c", hx, hx)
            kappa = max(kappa, float(ev[-1] / ev[0]))
        return f, g, kappa

    def lp_min(self, g: np.ndarray, fixed: dict[int, int], out: frozenset) -> float:
        """min g . w over the node's polytope without the conflict rows (exact: a sort)."""
        r = self.m - len(fixed)
        val = float(sum(g[c] for c in fixed.values()))
        mins = sorted(float(np.min(g[self.by_site[s]])) for s in range(self.n_sites)
                      if s not in fixed and s not in out and self.by_site[s].size)
        if r > len(mins):
            return math.inf
        return val + sum(mins[:r])

    def bound_at(self, w0: np.ndarray, fixed: dict[int, int], out: frozenset,
                 at: tuple[float, np.ndarray, float] | None = None) -> float:
        """The safe lower bound of the node from the point w0 (see the comment block above); -inf if M(w0) is
        singular."""
        f, g, kappa = at if at is not None else self.value_grad(w0)
        if not math.isfinite(f):
            return -math.inf
        lp = self.lp_min(g, fixed, out)
        if not math.isfinite(lp):
            return math.inf  # the node holds no selection
        raw = f - float(g @ w0) + lp
        q = max(len(idx) for _, idx, _ in self.terms)
        margin = 64 * q * np.finfo(float).eps * kappa * (abs(f) + abs(float(g @ w0)) + abs(lp)) + 1e-300
        return raw - margin

    # -- the numerical relaxation (proposes w0 only) ----------------------------------------------
    def _model(self):
        if self._cvx is None:
            n_c = len(self.site_of)
            w = cp.Variable(n_c, nonneg=True)
            lo, hi = cp.Parameter(n_c, nonneg=True), cp.Parameter(n_c, nonneg=True)
            slo, shi = cp.Parameter(self.n_sites, nonneg=True), cp.Parameter(self.n_sites, nonneg=True)
            incidence = np.zeros((self.n_sites, n_c))
            for s, cs in enumerate(self.by_site):
                incidence[s, cs] = 1.0
            obj = 0
            for lam, idx, t in self.terms:
                q = len(idx)
                sub = self.infos[:, list(idx)][:, :, list(idx)].reshape(n_c, q * q)
                mat = cp.reshape(sub.T @ w, (q, q), order="C")
                obj = obj + lam * cp.matrix_frac(np.eye(q)[:, :t], (mat + mat.T) / 2)
            cons = [w >= lo, w <= hi, cp.sum(w) == self.m, incidence @ w <= shi, incidence @ w >= slo]
            self._cvx = (cp.Problem(cp.Minimize(obj), cons), w, lo, hi, slo, shi)
        return self._cvx

    def solve(self, fixed: dict[int, int], out: frozenset, solver: str) -> np.ndarray | None:
        """Weights near the node's relaxed optimum (None when the solver fails)."""
        prob, w, lo, hi, slo, shi = self._model()
        n_c = len(self.site_of)
        lo_v, hi_v = np.zeros(n_c), np.ones(n_c)
        slo_v, shi_v = np.zeros(self.n_sites), np.ones(self.n_sites)
        for s, c in fixed.items():
            hi_v[self.by_site[s]] = 0.0
            lo_v[c] = hi_v[c] = 1.0
            slo_v[s] = 1.0
        for s in out:
            hi_v[self.by_site[s]] = 0.0
            shi_v[s] = 0.0
        lo.value, hi.value, slo.value, shi.value = lo_v, hi_v, slo_v, shi_v
        try:
            prob.solve(solver=solver)
        except cp.error.SolverError:
            return None
        if w.value is None or prob.status not in ("optimal", "optimal_inaccurate"):
            return None
        return np.clip(np.asarray(w.value, dtype=float), lo_v, hi_v)


def _elementary(counts: list[int], r: int) -> int:
    """Number of ways to choose r of the sites and one candidate at each (e_r of the candidate counts)."""
    poly = [1]
    for c in counts:
        poly = [a + c * b for a, b in zip(poly + [0], [0] + poly, strict=True)]
    return poly[r] if 0 <= r < len(poly) else 0


def branch_and_bound_sites(rows: np.ndarray, site_of: np.ndarray, n_sites: int, n_units: int,
                           terms: tuple[tuple[float, tuple[int, ...], int], ...],
                           evaluate, *, conflicts: np.ndarray | None = None, rel_tol: float = 1e-9,
                           max_nodes: int = 20000, leaf_size: int = 20000, solver: str | None = None,
                           mix: float = 1e-7) -> SiteSearchResult:
    """The best selection of ``n_units`` sites (one candidate each) by branch and bound (comment block above).

    Parameters
    ----------
    rows : (C, k, p)
        Scaled observation rows of the usable candidates.
    site_of : (C,) int
        Site of each candidate, in 0..n_sites-1 (a site may have no usable candidate).
    terms : tuple of (weight, index set, t)
        The objective sum weight * tr(E^T M_I^-1 E) with E the first t columns of I.
    evaluate : callable
        (B, n_units) candidate indices -> (B,) exact objective values (inf where singular); the same
        function the exact enumeration uses, so both report identical values.
    conflicts : (n_sites, n_sites) bool, optional
        True for pairs of sites that may not be chosen together (min_separation).
    rel_tol : float
        A node is pruned when its bound >= incumbent (1 - rel_tol).
    max_nodes : int
        Relaxations solved at most (the result then reports the open nodes' bound and the gap).
    leaf_size : int
        Nodes with at most this many completions are enumerated exactly.
    mix : float
        w0 = (1 - mix) w + mix * uniform keeps M(w0) positive definite (the bound holds at any w0).
    """
    import heapq
    import itertools

    t0 = time.perf_counter()
    rel = _SiteRelaxation(np.asarray(rows, dtype=float), np.asarray(site_of), n_sites, n_units, terms)
    chosen = solver or ("CLARABEL" if "CLARABEL" in cp.installed_solvers() else "SCS")
    n_c = len(site_of)
    uniform = np.full(n_c, n_units / max(n_c, 1))
    conf = np.zeros((n_sites, n_sites), dtype=bool) if conflicts is None else np.asarray(conflicts, dtype=bool)
    best_val, best_sel = math.inf, None
    evaluated = leaves = nodes = 0

    def consider(sels: list[list[int]]) -> None:
        nonlocal best_val, best_sel, evaluated
        if not sels:
            return
        arr = np.array(sels, dtype=int)
        vals = np.asarray(evaluate(arr), dtype=float)
        evaluated += len(arr)
        i = int(np.argmin(vals))
        if vals[i] < best_val:
            best_val, best_sel = float(vals[i]), tuple(int(c) for c in arr[i])

    def ok_pair(sites_: list[int]) -> bool:
        return not any(conf[a, b] for a, b in itertools.combinations(sites_, 2))

    def round_weights(w: np.ndarray, fixed: dict[int, int], out: frozenset) -> list[int] | None:
        sel = dict(fixed)
        ys = sorted(((float(w[rel.by_site[s]].sum()), s) for s in range(n_sites)
                     if s not in fixed and s not in out and rel.by_site[s].size), reverse=True)
        for _, s in ys:
            if len(sel) == n_units:
                break
            if any(conf[s, t] for t in sel):
                continue
            sel[s] = int(rel.by_site[s][np.argmax(w[rel.by_site[s]])])
        return list(sel.values()) if len(sel) == n_units else None

    def exchange(sel: list[int]) -> None:
        """Best-improvement exchanges of one chosen candidate for any other usable one, until none helps."""
        nonlocal best_val, best_sel
        cur = list(sel)
        cur_val = float(evaluate(np.array([cur]))[0])
        for _ in range(50):
            trials = []
            used = [int(site_of[c]) for c in cur]
            for i in range(n_units):
                others = used[:i] + used[i + 1:]
                for c in range(n_c):
                    s = int(site_of[c])
                    if c == cur[i] or s in others or any(conf[s, t] for t in others):
                        continue
                    trials.append(cur[:i] + [c] + cur[i + 1:])
            if not trials:
                break
            vals = np.asarray(evaluate(np.array(trials)), dtype=float)
            j = int(np.argmin(vals))
            if not vals[j] < cur_val * (1 - 1e-12):
                break
            cur, cur_val = trials[j], float(vals[j])
        consider([cur])

    def completions(fixed: dict[int, int], out: frozenset) -> int:
        free = [s for s in range(n_sites) if s not in fixed and s not in out]
        return _elementary([len(rel.by_site[s]) for s in free], n_units - len(fixed))

    def enumerate_node(fixed: dict[int, int], out: frozenset) -> None:
        free = [s for s in range(n_sites) if s not in fixed and s not in out and rel.by_site[s].size]
        base = list(fixed.values())
        sels = []
        for combo in itertools.combinations(free, n_units - len(fixed)):
            if not ok_pair(list(combo)):
                continue
            for choice in itertools.product(*[rel.by_site[s] for s in combo]):
                sels.append(base + [int(c) for c in choice])
        consider(sels)

    def point(w: np.ndarray | None) -> np.ndarray:
        return uniform if w is None else (1 - mix) * w + mix * uniform

    root: dict[int, int] = {}
    root_out = frozenset(s for s in range(n_sites) if not rel.by_site[s].size)
    w_root = rel.solve(root, root_out, chosen)
    nodes += 1
    w0 = point(w_root)
    at0 = rel.value_grad(w0)
    root_bound = rel.bound_at(w0, root, root_out, at0)
    if w_root is not None:
        start = round_weights(w_root, root, root_out)
        if start is not None:
            exchange(start)
    heap = [(root_bound, 0, root, root_out, w0, at0)]
    counter = 1
    open_bound = math.inf
    while heap:
        lb, _, fixed, out, w_par, at_par = heapq.heappop(heap)
        if lb >= best_val * (1 - rel_tol):
            continue
        if completions(fixed, out) <= leaf_size:
            leaves += 1
            enumerate_node(fixed, out)
            continue
        if nodes >= max_nodes:
            open_bound = min(open_bound, lb)
            continue
        # branch on the free site whose weight is most fractional (ties: the heavier, then the lower index)
        free = [s for s in range(n_sites) if s not in fixed and s not in out]
        ys = {s: float(w_par[rel.by_site[s]].sum()) for s in free}
        s_b = max(free, key=lambda s: (min(ys[s], 1 - ys[s]), ys[s], -s))
        kids = [({**fixed, s_b: int(c)}, out | frozenset(int(t) for t in np.flatnonzero(conf[s_b])))
                for c in sorted(rel.by_site[s_b], key=lambda c: -w_par[c])]
        kids.append((fixed, out | {s_b}))
        for kf, ko in kids:
            ko = frozenset(s for s in ko if s not in kf)
            free_k = [s for s in range(n_sites) if s not in kf and s not in ko and rel.by_site[s].size]
            if len(kf) > n_units or len(kf) + len(free_k) < n_units:
                continue
            cheap = rel.bound_at(w_par, kf, ko, at_par)  # the parent's point: valid for the child, no solve
            if cheap >= best_val * (1 - rel_tol):
                continue
            w_k = rel.solve(kf, ko, chosen)
            nodes += 1
            wk0 = point(w_k)
            at_k = rel.value_grad(wk0)
            b = max(cheap, rel.bound_at(wk0, kf, ko, at_k))
            if w_k is not None:
                r = round_weights(w_k, kf, ko)
                if r is not None:
                    consider([r])
            if b < best_val * (1 - rel_tol):
                heapq.heappush(heap, (b, counter, kf, ko, wk0, at_k))
                counter += 1
    proven = not math.isfinite(open_bound)
    lower = min(best_val, open_bound) if math.isfinite(best_val) else (open_bound if not proven else math.inf)
    return SiteSearchResult(selection=best_sel, value=best_val, lower_bound=float(lower), root_bound=float(root_bound),
                            proven=proven, nodes=nodes, leaves=leaves, evaluated=evaluated,
                            time_s=time.perf_counter() - t0, rel_tol=rel_tol)
