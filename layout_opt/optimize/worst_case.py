"""Designing for the worst case over the directions of omega: the exchange loop.

The registry terms ``crb_worst`` and ``crb_f_alpha_worst`` (:mod:`layout_opt.terms`) give the solver T = S^2,
S the smoothed maximum of the per-direction value g_d over a finite direction set D (the ``crb:`` section:
a Fibonacci hemisphere plus ``extra_directions``, sharpness beta), while the value reported for a layout is
its true worst case V = max over all unit d of g_d (:func:`~layout_opt.crb.worst.true_worst_case`). A
minimiser of S can hide a peak between the directions of D, and S differs from max_D g by the smoothing,
so after the multi-start this loop (a semi-infinite-programming exchange method) repeats:

1. at the current layout compute S, m = max_D g and V with its direction d*;
2. stop when V - S <= tol V for every CRB term of the objective and constraints;
3. if V > m (1 + tol / 2), add d* to D (the set misses the peak);
   if m - S > (tol / 2) V, double beta (the smoothing is too soft), up to ``beta_max``;
4. re-optimise the enlarged / sharpened problem from the current layout (one local solve through the
   solver registry) and go to 1.

With the "mean" smoothing (power mean, the problem file's default) S <= m <= V at every layout, and S has
the minimisers of the log-sum-exp. If the last solve found the global minimiser theta* of S over D, then
S(theta*) <= min over layouts of max_D g <= min over layouts of V, so V(theta*) - S(theta*) bounds how far
the reported V is above the true minimax value; with local solves it is that statement for the basin found.
Only the best start of the multi-start is refined (the others keep their first-round values).

The loop sits outside the solver adapters: it calls :func:`layout_opt.optimize.optimize` once and then the
registry's ``solve(compiled, x0, lb, ub, options=, seed=)`` adapter per round. It reads no files.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..crb.worst import worst_case_expression
from ..model import Layout

__all__ = ["TermCheck", "ExchangeRound", "ExchangeResult", "Recheck", "crb_terms_of", "needs_exchange", "check_terms",
           "refine_worst_case", "design_worst_case", "with_directions", "recheck", "refined_result",
           "RECHECK_DIRECTIONS"]

RECHECK_DIRECTIONS = 2000  # hemisphere grid of the independent re-check of a reported worst case


@dataclass(frozen=True)
class TermCheck:
    """A CRB term at one layout: the smoothed value, the set's maximum and the true worst case.

    Attributes
    ----------
    term : str
    smoothed : float
        S over the problem's direction set (what the solver saw, as the term itself: sqrt T).
    set_max : float
        max over the direction set of g_d.
    true : float
        V, the true worst case over all directions (the reported value).
    direction : tuple of float
        A unit direction attaining V.
    n_directions : int
        Size of the direction set.
    beta : float
    """

    term: str
    smoothed: float
    set_max: float
    true: float
    direction: tuple[float, float, float]
    n_directions: int
    beta: float

    @property
    def gap(self) -> float:
        """|V - S| / V (inf when V is infinite or not positive)."""
        if not (math.isfinite(self.true) and self.true > 0 and math.isfinite(self.smoothed)):
            return math.inf
        return abs(self.true - self.smoothed) / self.true

    def to_dict(self) -> dict:
        return {"term": self.term, "smoothed": self.smoothed, "set_max": self.set_max, "true": self.true,
                "relative_gap": self.gap, "direction": list(self.direction), "n_directions": self.n_directions,
                "beta": self.beta}


@dataclass(frozen=True)
class ExchangeRound:
    """One round: the checks at the round's layout and the solve that produced it (round 0: the multi-start)."""

    index: int
    checks: tuple[TermCheck, ...]
    objective: float
    status: str
    message: str
    iterations: int
    time_s: float

    def to_dict(self) -> dict:
        return {"round": self.index, "objective": self.objective, "status": self.status, "message": self.message,
                "iterations": self.iterations, "time_s": self.time_s, "checks": [c.to_dict() for c in self.checks]}


@dataclass(frozen=True)
class ExchangeResult:
    """The outcome of :func:`refine_worst_case` (module docstring).

    Attributes
    ----------
    problem : DesignProblem
        The final problem: the original with the grown direction set and the final beta in its ``crb``.
    initial : OptimizeResult
        The multi-start on the original direction set.
    layout : Layout
        The returned layout (the last round's when converged, else the round with the smallest objective).
    theta : tuple of float
    piece : str
    objective : float
        The reported objective value at ``layout``: the true worst case for a single CRB term.
    values : dict
        Every term of the objective and constraints at ``layout`` (true values; indices too).
    checks : tuple of TermCheck
        At ``layout``, over the final direction set.
    rounds : tuple of ExchangeRound
    converged : bool
        V - S <= tol V for every CRB term at ``layout``.
    tol : float
    message : str
    time_s : float
    """

    problem: object
    initial: object
    layout: Layout
    theta: tuple[float, ...]
    piece: str
    objective: float
    values: dict
    checks: tuple[TermCheck, ...]
    rounds: tuple[ExchangeRound, ...]
    converged: bool
    tol: float
    message: str
    time_s: float
    notes: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict:
        spec = self.problem.crb_spec
        return {"objective": self.objective, "values": dict(self.values), "converged": self.converged,
                "tol": self.tol, "message": self.message, "piece": self.piece,
                "checks": [c.to_dict() for c in self.checks], "rounds": [r.to_dict() for r in self.rounds],
                "final_directions": len(spec.directions()), "final_beta": spec.beta,
                "added_directions": [list(d) for d in spec.extra_directions], "time_s": self.time_s,
                "initial_best_objective": None if self.initial.best is None else self.initial.best.objective,
                "starts": self.initial.n_starts, "seed": self.initial.seed, "solver": self.initial.solver}


def crb_terms_of(problem) -> tuple[str, ...]:
    """The worst-case-over-directions terms (registry ``worst_over_directions``) in the problem's objective or
    constraints, in registry order."""
    from ..terms import TERMS

    used = [k for k, _ in problem.objective] + [k for k, _ in problem.constraints]
    return tuple(k for k in TERMS if k in used and TERMS[k].worst_over_directions)


def needs_exchange(problem) -> bool:
    """True when ``problem`` optimises a worst case over directions (objective or constraint): its optimum
    must go through :func:`refine_worst_case` before it is reported."""
    return bool(crb_terms_of(problem))


def check_terms(problem, layout: Layout) -> tuple[TermCheck, ...]:
    """S, max over the set and the true worst case of each CRB term of ``problem`` at ``layout`` (numpy)."""
    from ..crb.worst import true_worst_case

    spec = problem.crb_spec
    out = []
    for term in crb_terms_of(problem):
        with np.errstate(invalid="ignore"):  # a blind layout: inf values, S = nan -> reported as inf
            smooth, mx, _ = worst_case_expression(layout.positions, layout.axes, size=layout.size, term=term,
                                                  spec=spec)
        smooth = float(smooth) if math.isfinite(float(smooth)) else math.inf
        wc = true_worst_case(layout, term=term, spec=spec, n_grid=spec.check_directions)
        out.append(TermCheck(term=term, smoothed=float(smooth), set_max=float(mx), true=float(wc.value),
                             direction=tuple(float(x) for x in wc.direction), n_directions=len(spec.directions()),
                             beta=spec.beta))
    return tuple(out)


def with_directions(problem, extra: list, beta: float):
    """``problem`` with the ``crb:`` section's extra directions and beta replaced (a new frozen problem)."""
    spec = dataclasses.replace(problem.crb_spec, extra_directions=tuple(tuple(d) for d in extra), beta=float(beta))
    return dataclasses.replace(problem, crb=json.dumps(spec.to_dict(), sort_keys=True))


def _piece(problem, label: str):
    for p in problem.subproblems():
        if p.label == label:
            return p
    raise ValueError(f"piece {label!r} not found in problem {problem.name}")  # pragma: no cover


def refine_worst_case(problem, result, *, solver: str = "ipopt", options: dict | None = None, tol: float = 1e-3,
                      max_rounds: int = 16, beta_max: float = 1e5, seed: int = 0,
                      start: Layout | None = None) -> ExchangeResult:
    """The exchange loop (module docstring) from the best start of ``result`` (an OptimizeResult of ``problem``).

    Parameters
    ----------
    problem : DesignProblem
        With a ``crb:`` section and a CRB term in its objective or constraints.
    result : OptimizeResult
        :func:`layout_opt.optimize.optimize` of ``problem``.
    solver, options : the local solver of the re-optimisations (a key of the solver registry and its options).
    tol : float
        Relative agreement required between the smoothed and the true worst case.
    max_rounds : int
        Re-optimisations at most.
    beta_max : float
        Cap of the sharpness.
    seed : int
        Passed to the adapter (stochastic solvers).
    start : Layout, optional
        Start from this layout instead (a warm start, e.g. the solution of a related problem): one local solve of
        ``problem`` from it, then the loop. It must fit the problem's first piece (``param.from_layout``).
    """
    from ..optimize import check_options, get_solver
    from ..optimize.multistart import piece_point
    from ..optimize.solvers import is_feasible

    if not crb_terms_of(problem):
        raise ValueError(f"problem {problem.name} has no CRB worst-case term (crb_worst, crb_f_alpha_worst)")
    if not (tol > 0 and math.isfinite(tol)):
        raise ValueError(f"tol must be a positive number, got {tol!r}")
    if result.best is None:
        raise ValueError("the optimisation found no finite feasible start to refine")
    t0 = time.perf_counter()
    opts = check_options(solver, options, n_constraints=problem.n_constraint_rows)
    info = get_solver(solver)
    cur = problem
    if start is None:
        label = result.best.piece
        piece = _piece(cur, label)
        theta = np.asarray(result.best.theta, dtype=float)
        status, message, iters = result.best.status, "multi-start: " + result.best.message, result.best.iterations
    else:
        piece = cur.subproblems()[0]
        label = piece.label
        lb, ub = piece.param.bounds()
        res = info.solve(cur.compile(piece), piece.param.from_layout(start), lb, ub, options=opts, seed=seed)
        theta = piece.param.normalise(np.clip(np.asarray(res.x, dtype=float), lb, ub))
        status, message, iters = res.status, f"from layout {start.name}: " + res.message, res.iterations
    rounds: list[ExchangeRound] = []
    kept: list[tuple[float, int, np.ndarray, object, object]] = []  # (objective, round, theta, problem, piece)
    stop = ""
    for k in range(max_rounds + 1):
        t_round = time.perf_counter()
        layout = piece.param.layout(theta)
        checks = check_terms(cur, layout)
        pt = piece_point(cur, piece, theta)
        feasible = is_feasible(cur.compile(piece), pt["theta"])  # the one (scaled) feasibility rule
        objective = pt["objective"] if feasible else math.inf
        rounds.append(ExchangeRound(index=k, checks=checks, objective=float(objective), status=status,
                                    message=message, iterations=int(iters), time_s=time.perf_counter() - t_round))
        kept.append((float(objective), k, theta.copy(), cur, piece))
        if all(c.gap <= tol for c in checks):
            stop = f"converged after {k} re-optimisation(s): smoothed and true worst case agree within {tol:g}"
            break
        if any(not math.isfinite(c.true) for c in checks):
            stop = "the layout is blind to some rotation (infinite worst case): nothing to refine"
            break
        if k == max_rounds:
            stop = f"not converged within {max_rounds} re-optimisations"
            break
        spec = cur.crb_spec
        extra = [tuple(d) for d in spec.extra_directions]
        dirs = spec.directions()
        beta = spec.beta
        changed = False
        for c in checks:
            d = np.asarray(c.direction)
            if c.true > c.set_max * (1 + tol / 2) and np.max(np.abs(dirs @ d)) < 1 - 1e-12:
                extra.append(tuple(float(x) for x in d))
                dirs = np.vstack([dirs, d])
                changed = True
            if abs(c.set_max - c.smoothed) > tol / 2 * c.true and beta < beta_max:
                beta = min(2 * beta, beta_max)
        changed = changed or beta != spec.beta
        if not changed:
            stop = "not converged: the worst direction is already in the set and beta is at its cap"
            break
        cur = with_directions(cur, extra, beta)
        piece = _piece(cur, label)
        compiled = cur.compile(piece)
        lb, ub = piece.param.bounds()
        res = info.solve(compiled, theta, lb, ub, options=opts, seed=seed)
        status, message, iters = res.status, res.message, res.iterations
        theta = piece.param.normalise(np.clip(np.asarray(res.x, dtype=float), lb, ub))
    converged = stop.startswith("converged")
    if converged:
        objective, k_best, theta, cur, piece = kept[-1]
    else:
        objective, k_best, theta, cur, piece = min(kept, key=lambda t: (t[0], t[1]))
        stop += f"; returning round {k_best} (smallest objective)"
    origin = (f"best of {result.n_starts} starts ({result.solver}, seed {result.seed})" if start is None
              else f"local solve ({solver}) from layout {start.name}")
    layout = piece.param.layout(theta, name=problem.name, meta={
        "description": f"crb exchange loop: {origin}, round {k_best}",
        "source": f"layout_opt.optimize.worst_case, problem {problem.name}", "status": "optimised"})
    pt = piece_point(cur, piece, theta)
    return ExchangeResult(problem=cur, initial=result, layout=layout, theta=tuple(float(v) for v in theta),
                          piece=label, objective=float(objective), values=dict(pt["indices"]),
                          checks=rounds[k_best].checks, rounds=tuple(rounds), converged=converged, tol=float(tol),
                          message=stop, time_s=time.perf_counter() - t0)


def design_worst_case(problem, *, solver: str = "ipopt", options: dict | None = None, starts: int = 8, seed: int = 0,
                      workers: int = 1, tol: float = 1e-3, max_rounds: int = 16, beta_max: float = 1e5,
                      progress=None) -> ExchangeResult:
    """Multi-start :func:`layout_opt.optimize.optimize` of ``problem``, then :func:`refine_worst_case`."""
    from ..optimize import optimize

    res = optimize(problem, solver=solver, options=options, starts=starts, seed=seed, workers=workers,
                   progress=progress)
    out = refine_worst_case(problem, res, solver=solver, options=options, tol=tol, max_rounds=max_rounds,
                            beta_max=beta_max, seed=seed)
    return dataclasses.replace(out, time_s=res.time_s + out.time_s)


@dataclass(frozen=True)
class Recheck:
    """An independent re-search of a worst-case term at a layout (a grid other than the reporting one).

    Attributes
    ----------
    term : str
    reported : float
        The value the registry reports (grid of ``check_directions`` + refinement).
    value : float
        The re-check's worst case: a Fibonacci hemisphere of ``n_grid`` directions plus the 13 structured
        ones (``n_directions`` in all), refined from its best points (:func:`~layout_opt.crb.worst.true_worst_case`).
    grid_value : float
        The best value on the re-check's grid alone (before refinement).
    direction : tuple of float
    n_directions : int
    """

    term: str
    reported: float
    value: float
    grid_value: float
    direction: tuple[float, float, float]
    n_directions: int

    @property
    def true(self) -> float:
        """The worst case found by either search (what is reported after the re-check)."""
        return max(self.reported, self.value)

    @property
    def relative_difference(self) -> float:
        """|value - reported| / reported (0 when both are inf, inf when only one is)."""
        if self.value == self.reported:
            return 0.0
        if not (math.isfinite(self.value) and math.isfinite(self.reported)) or self.reported <= 0:
            return math.inf
        return abs(self.value - self.reported) / self.reported

    def to_dict(self) -> dict:
        return {"term": self.term, "reported": self.reported, "recheck": self.value, "grid_value": self.grid_value,
                "relative_difference": self.relative_difference, "true": self.true,
                "direction": list(self.direction), "n_directions": self.n_directions}


def recheck(problem, layout: Layout, *, n_grid: int = RECHECK_DIRECTIONS) -> tuple[Recheck, ...]:
    """Each worst-case term of ``problem`` at ``layout``: the reported value and a re-search over ``n_grid``
    hemisphere directions (+ 13 structured, + refinement), numpy only."""
    from ..crb.worst import true_worst_case

    if n_grid < RECHECK_DIRECTIONS:
        raise ValueError(f"the re-check needs at least {RECHECK_DIRECTIONS} directions, got {n_grid}")
    spec = problem.crb_spec
    values = problem.term_values(layout)
    out = []
    for term in crb_terms_of(problem):
        wc = true_worst_case(layout, term=term, spec=spec, n_grid=n_grid)
        out.append(Recheck(term=term, reported=float(values[term]), value=float(wc.value),
                           grid_value=float(wc.grid_value), direction=tuple(float(x) for x in wc.direction),
                           n_directions=int(wc.n_directions)))
    return tuple(out)


def refined_result(result, ex: ExchangeResult, *, n_grid: int = RECHECK_DIRECTIONS):
    """``result`` (the multi-start, an OptimizeResult) with its best replaced by the exchange loop's layout.

    The best start keeps its index and seed; its value, indices, theta, gradient and status are those of the
    loop's returned round, with every worst-case term raised to the larger of the reported value and the
    :func:`recheck` (so the objective is the true worst case found). The bound's gap and the certificate are
    recomputed and a note says what was done. Returns (new OptimizeResult, report): the report (JSON-able, the
    ``worst_case`` object of result.json) holds the true worst case of each term, the re-checks, the loop
    (:meth:`ExchangeResult.to_dict`: rounds, added directions, final beta) and the multi-start's best value.
    """
    from ..optimize import NUISANCE_RCOND, _facts, certificate_holds
    from ..optimize.multistart import piece_point
    from ..optimize.solvers import is_feasible

    prob = result.problem
    piece = _piece(ex.problem, ex.piece)
    pt = piece_point(ex.problem, piece, np.asarray(ex.theta))
    layout = ex.layout
    if result.best_layout is not None and "units" in result.best_layout.meta:  # the unit grouping of the file
        layout = layout.with_meta(units=result.best_layout.meta["units"])
    checks = recheck(prob, layout, n_grid=n_grid)
    indices = dict(pt["indices"])
    for c in checks:
        indices[c.term] = c.true
    feasible = is_feasible(ex.problem.compile(piece), pt["theta"])  # the one (scaled) feasibility rule
    objective = prob.value_of(indices) if feasible else math.inf
    last = next(r for r in ex.rounds if r.checks is ex.checks)  # the round the loop returned
    best = dataclasses.replace(
        result.best, status=last.status, message=f"exchange loop: {ex.message} (multi-start: {result.best.message})",
        objective=float(objective), indices=indices, piece=ex.piece, theta=tuple(ex.theta),
        grad_norm=pt["grad_norm"], max_violation=pt["max_violation"], nuisance_rcond=pt["nuisance_rcond"],
        iterations=result.best.iterations + sum(r.iterations for r in ex.rounds[1:]),
        time_s=result.best.time_s + ex.time_s)
    bound = result.bound
    gap = None if bound is None or not math.isfinite(objective) else objective - bound
    degenerate = bool(best.nuisance_rcond < NUISANCE_RCOND)
    certified = certificate_holds(gap, prob.certify_tol, degenerate=degenerate)
    added = len(ex.problem.crb_spec.extra_directions) - len(prob.crb_spec.extra_directions)
    notes = [n for n in result.notes if not n.startswith("the best layout's nuisance block")] + [
        f"worst case over the directions of omega: the best start was refined by the exchange loop "
        f"({len(ex.rounds) - 1} re-optimisation(s), {added} direction(s) added, beta {prob.crb_spec.beta:g} -> "
        f"{ex.problem.crb_spec.beta:g}; {ex.message}); reported values are true worst cases, re-checked over "
        f"{checks[0].n_directions} directions + refinement"]
    if degenerate:
        notes.append(f"the refined layout's nuisance block is nearly rank-deficient (s_min/s_max = "
                     f"{best.nuisance_rcond:.3g} < {NUISANCE_RCOND:g}): not certified")
    # epsilon constraints on a worst-case term hold for the smoothed value; state the true value against the cap
    caps = [{"term": k, "max": mx, "true": indices[k], "relative_excess": indices[k] / mx - 1.0}
            for k, mx in prob.constraints if k in indices and k in {c.term for c in checks}]
    for cap in caps:
        if cap["relative_excess"] > 0:
            notes.append(f"the true worst case of the constrained term {cap['term']} ({cap['true']:.9g}) exceeds its "
                         f"cap {cap['max']:g} by {cap['relative_excess']:.3g} (relative): the cap holds for the "
                         "smoothed value; a smaller exchange_tol tightens it")
    report = {"true_worst_case": {c.term: c.true for c in checks}, "objective": float(objective),
              "constraints": caps,
              "recheck_directions": checks[0].n_directions, "converged": ex.converged,
              "rounds": len(ex.rounds) - 1, "multistart_best_objective": result.best.objective,
              "recheck": [c.to_dict() for c in checks], "exchange": ex.to_dict()}
    out = dataclasses.replace(result, best=best, best_layout=layout, gap=gap, certified=certified,
                              degenerate=degenerate, notes=tuple(notes), facts=_facts(prob, layout),
                              time_s=result.time_s + ex.time_s)
    return out, report

