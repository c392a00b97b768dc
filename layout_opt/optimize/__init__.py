"""The design optimiser's front door: :func:`optimize` (multi-start over a solver registry).

Data flow: DesignProblem -> pieces (parameterisations) -> compiled CasADi functions -> solver adapter
-> per-start results -> best layout, closed-form bound, certificate. See :mod:`.solvers` for the
registry and :mod:`.multistart` for seeding and parallelism.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..model import Layout
from ..problem import DesignProblem, SubProblem
from .interrupt import Interrupted
from .multistart import piece_point, run_starts, start_seeds
from .results import (  # noqa: F401
    NUISANCE_RCOND,
    SOLUTION_STATUSES,
    STATUS_GROUPS,
    STATUSES,
    LocalResult,
    OptimizeResult,
    StartResult,
)
from .solvers import (
    AUTO,
    FEAS_TOL,
    SOLVERS,
    STATIONARY_RTOL,
    AutoChoice,
    auto_choice,
    check_options,
    get_solver,
    is_feasible,
    is_stationary,
    solver_versions,
)

__all__ = [
    "optimize",
    "resolve_solver",
    "AUTO",
    "AutoChoice",
    "auto_choice",
    "certificate_holds",
    "stationarity",
    "piece_of_layout",
    "Stationarity",
    "OptimizeResult",
    "StartResult",
    "LocalResult",
    "STATUSES",
    "STATUS_GROUPS",
    "SOLUTION_STATUSES",
    "SOLVERS",
    "FEAS_TOL",
    "STATIONARY_RTOL",
    "is_feasible",
    "is_stationary",
    "Interrupted",
    "check_options",
    "get_solver",
    "solver_versions",
]


def certificate_holds(gap: float | None, tol: float, *, degenerate: bool) -> bool:
    """The certificate rule: the best value is within ``tol`` of the closed-form bound, and the best
    layout is not degenerate (a nuisance block near rank loss makes the value an infimum, not an optimum)."""
    return bool(gap is not None and gap <= tol and not degenerate)


def resolve_solver(problem: DesignProblem, solver: str = AUTO, options: dict | None = None) -> AutoChoice | None:
    """What ``solver`` means for ``problem``: the :func:`~layout_opt.optimize.solvers.auto_choice` for
    ``auto`` (on the problem's constraint rows, its largest piece's chart coordinates and the options given),
    None for an explicitly named solver (used unchanged) and for candidate sites (exact enumeration, no NLP
    solver)."""
    if solver != AUTO or problem.mounting.enumerated:
        return None
    params = [p.param for p in problem.subproblems()]
    n_params = max((p.n_params for p in params), default=0)
    bounded = False
    for p in params:
        lb, ub = p.bounds()
        bounded = bounded or bool(np.any(np.isfinite(lb)) or np.any(np.isfinite(ub)))
    return auto_choice(n_constraints=problem.n_constraint_rows, n_params=n_params, bounded=bounded,
                       options=options)


def optimize(
    problem: DesignProblem,
    *,
    solver: str = AUTO,
    options: dict | None = None,
    starts: int = 20,
    seed: int = 0,
    workers: int = 1,
    progress: Callable[[int, int, StartResult], None] | None = None,
) -> OptimizeResult:
    """Multi-start minimisation of ``problem`` with one registered solver.

    Parameters
    ----------
    problem : DesignProblem
        The mount, N, size a [m], objective terms and constraints (positions enter as X = r / a).
    solver : str
        ``auto`` (the default: the solver :func:`resolve_solver` picks for the problem, recorded in
        ``solver_requested`` / ``solver_reason``) or a key of :data:`SOLVERS` (``ipopt``,
        ``nlopt:LD_SLSQP``, ...), used unchanged.
    options : dict, optional
        Solver options (unknown names are an error; defaults in ``SOLVERS[solver].defaults``); with
        ``auto`` they are IPOPT's and ``auto`` picks ``ipopt``.
    starts : int
        Number of random starts on the manifold.
    seed : int
        Run seed; start k uses ``start_seeds(seed, starts)[k]``.
    workers : int
        Processes (1 = inline). The result does not depend on it.
    progress : callable, optional
        ``progress(done, total, start_result)`` after each finished start (the CLI's progress bar).

    Returns
    -------
    OptimizeResult
        The best layout (positions (N, 3) [m], unit axes (N, 3)), its objective value in the terms'
        units, every start's result, the closed-form bound and the certificate; ``partial=True`` if
        interrupted by Ctrl-C (finished starts only).
    """
    if starts < 1:
        raise ValueError(f"starts must be >= 1, got {starts}")
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    requested = solver
    opts = check_options(solver, options, n_constraints=problem.n_constraint_rows)
    choice = resolve_solver(problem, solver, options)
    reason = ""
    if choice is not None:  # auto: the rule's solver with the options it sets, on that solver's defaults
        solver, reason = choice.name, choice.reason
        opts = check_options(solver, choice.options, n_constraints=problem.n_constraint_rows)
    seeds = start_seeds(seed, starts)
    t0 = time.perf_counter()
    if problem.mounting.enumerated:  # candidate sites: exact enumeration instead of smooth pieces
        res = _optimize_sites(problem, solver, opts, seed, starts, workers, t0)
        return replace(res, solver_requested=requested)
    done, interrupted = run_starts(problem, solver, opts, seeds, workers=workers, progress=progress)
    elapsed = time.perf_counter() - t0
    finite = [s for s in done if math.isfinite(s.objective)]
    best = min(finite, key=lambda s: (s.objective, s.index)) if finite else None
    layout = None
    if best is not None:
        piece = next(p for p in problem.subproblems() if p.label == best.piece)
        meta = {"description": f"best of {len(done)} starts of layout-opt optimize ({solver}, seed {seed})",
                "source": f"layout-opt optimize, problem {problem.name}",
                "status": "optimised"}
        m = problem.unit_size
        if m > 1:  # the layout file's unit grouping: consecutive sensors share a part
            meta["units"] = [[f"A{i + 1}" for i in range(k, k + m)] for k in range(0, problem.n, m)]
        layout = piece.param.layout(np.asarray(best.theta), name=problem.name, meta=meta)
    bound = problem.bound()
    bound = bound if math.isfinite(bound) else None
    gap = None if best is None or bound is None else best.objective - bound
    notes = list(problem.notes)
    degenerate = bool(best is not None and best.nuisance_rcond < NUISANCE_RCOND)
    if degenerate:
        notes.append(
            f"the best layout's nuisance block Q of model {problem.model} is nearly rank-deficient "
            f"(s_min/s_max = {best.nuisance_rcond:.3g} < {NUISANCE_RCOND:g}): the effective index is creeping "
            "towards an infimum where Q loses rank (model 12: axes tending to u.r = 0), where it jumps; the "
            "value is not an attained, well-conditioned optimum and is not certified"
        )
    certified = certificate_holds(gap, problem.certify_tol, degenerate=degenerate)
    return OptimizeResult(
        problem=problem, solver=solver, options=opts, seed=int(seed), n_starts=int(starts),
        starts=tuple(done), best=best, best_layout=layout, bound=bound, certified=certified, gap=gap,
        partial=interrupted, workers=int(workers), time_s=elapsed, versions=solver_versions(),
        notes=tuple(notes), degenerate=degenerate, facts=_facts(problem, layout),
        solver_requested=requested, solver_reason=reason,
    )


def _facts(problem: DesignProblem, layout: Layout | None, **extra) -> dict:
    """Mount facts of the best layout: bounding radius, indices normalised by it, constraint report, pieces.

    The w'GDOP and GDOP of a layout depend on the normalising length: with R in place of a the moment-arm
    columns scale by a / R, so w'GDOP_R = w'GDOP_a R / a. Normalising by each layout's own bounding radius
    compares layouts on different mounts fairly (a cube's corners lie at sqrt(3) a, which a comparison by
    half-side a rewards); the closed-form bound 3 / sqrt(N) then holds for w'GDOP_R on every mount.
    """
    from ..geometry.constraints import constraint_report
    from ..model import evaluate_model

    done, total = problem.pattern_counts()
    out: dict = {"mount": problem.mount, "mount_bounding_radius": problem.mount_radius,
                 "pieces_searched": done, "pieces_total": total, **extra}
    if layout is not None:
        r = float(layout.bounding_radius)
        ind = evaluate_model(layout.replace(size=r), problem.model).indices
        out["layout_bounding_radius"] = r
        out["indices_normalised_by_bounding_radius"] = {"p_gdop": ind.p_gdop, "w_gdop": ind.w_gdop,
                                                        "gdop": ind.gdop}
        cons = problem.mount_constraints
        if cons.active:
            out["mount_constraints"] = constraint_report(cons, layout.positions)
        if problem.symmetry is not None:
            from ..geometry.symmetry import is_invariant, point_group

            out["invariant_under_group"] = bool(is_invariant(layout.positions, layout.axes,
                                                             point_group(problem.symmetry), tol=1e-7))
    return out


def _optimize_sites(problem: DesignProblem, solver: str, opts: dict, seed: int, starts: int, workers: int,
                    t0: float) -> OptimizeResult:
    """The optimum over the site list (deterministic: one record, whatever the starts): exact enumeration up
    to the enumeration limit, branch and bound with the convex relaxation as node bound beyond it
    (:func:`layout_opt.geometry.sites.optimal_sites`)."""
    from ..geometry.sites import count_selections, optimal_sites
    from ..model import evaluate_model

    res = optimal_sites(problem.sites, problem.n, problem.units, problem.size, problem.model, problem.objective,
                        min_separation=problem.min_separation, keep_out=problem.keep_out, name=problem.name)
    bound = problem.bound()
    bound = bound if math.isfinite(bound) else None
    notes = list(problem.notes)
    total = count_selections(problem.sites, problem.n_units)
    if res is None:  # every selection is singular or breaks min_separation: a result without a best layout
        inf = math.inf
        start = StartResult(
            index=0, seed=int(seed), status="infeasible",
            message=f"none of the {total} selections of the site list has a finite objective under the "
                    "constraints (min_separation, keep-out cones, model exactness)",
            objective=inf, indices={"p_gdop": inf, "w_gdop": inf, "gdop": inf}, piece="none", theta=(),
            grad_norm=inf, max_violation=inf, pieces_solved=0, pieces_pruned=0, iterations=0, evaluations=0,
            time_s=time.perf_counter() - t0,
        )
        return OptimizeResult(
            problem=problem, solver="enumeration", options=opts, seed=int(seed), n_starts=int(starts),
            starts=(start,), best=None, best_layout=None, bound=bound, certified=False, gap=None, partial=False,
            workers=int(workers), time_s=time.perf_counter() - t0, versions=solver_versions(), notes=tuple(notes),
            facts=_facts(problem, None, exact=False, selections_total=total),
        )
    rep = evaluate_model(res.layout, problem.model)
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    value = problem.value_of(ind)
    status = "converged" if math.isfinite(value) else "infeasible"
    single = len(problem.objective) == 1 and problem.objective[0][1] == 1.0

    def reported(traces: float) -> float:  # traces (sum w index^2) in the reported unit (the index itself)
        return math.sqrt(max(traces, 0.0)) if single else traces

    extra: dict = {"exact": res.proof != "bound", "proof": res.proof, "selections_total": total,
                   "selections_evaluated": res.evaluated, "optimal_ties": res.ties}
    if res.proof == "enumeration":
        message = f"exact enumeration of {res.evaluated} selections ({res.ties} within 1e-9 of the optimum)"
        method = "enumeration"
    else:
        lower = reported(res.lower_bound)
        extra.update(site_list_lower_bound=lower, site_list_gap=value - lower,
                     relaxation_root_bound=reported(res.root_bound), relaxation_nodes=res.nodes)
        method = "branch-and-bound"
        message = (f"branch and bound over {total} selections: {res.nodes} relaxations solved, "
                   f"{res.evaluated} selections evaluated; "
                   + ("optimal over the site list (tree exhausted, 1e-9 relative)" if res.proof == "branch and bound"
                      else f"stopped at the node limit: lower bound {lower:.9g}, gap {value - lower:.3g}"))
        notes.append(
            f"sites: {total} selections exceed the exact-enumeration limit; branch and bound with the convex "
            f"relaxation as node bound: root relaxation bound {reported(res.root_bound):.9g} (gap "
            f"{value - reported(res.root_bound):.3g} to the selection), "
            + (f"closed by branching: the selection is optimal over the site list to 1e-9 relative, proven lower "
               f"bound {lower:.9g}" if res.proof == "branch and bound"
               else f"not closed within the node limit: proven lower bound {lower:.9g}, gap {value - lower:.3g}")
            + "; each bound is the Frank-Wolfe dual value of the relaxation at the solver's weights, from closed "
            "formulas, lowered by a floating-point error margin (it holds whatever the solver's tolerance)")
    start = StartResult(
        index=0, seed=int(seed), status=status, message=message,
        objective=value, indices=ind, piece="sites " + " ".join(str(s) for s in res.sites),
        theta=tuple(float(c) for c in res.selection), grad_norm=0.0, max_violation=0.0, pieces_solved=1,
        pieces_pruned=0, iterations=0, evaluations=res.evaluated, time_s=res.time_s,
    )
    gap = None if bound is None else value - bound
    if problem.model == "9" and not rep.valid:  # pragma: no cover - candidates are filtered in the problem
        notes.append(f"the selected sites are not model-9 exact: {rep.reason}")
    return OptimizeResult(
        problem=problem, solver=method, options=opts, seed=int(seed), n_starts=int(starts),
        starts=(start,), best=start, best_layout=res.layout, bound=bound,
        certified=bool(gap is not None and gap <= problem.certify_tol), gap=gap, partial=False,
        workers=int(workers), time_s=time.perf_counter() - t0, versions=solver_versions(), notes=tuple(notes),
        facts=_facts(problem, res.layout, **extra),
    )


@dataclass(frozen=True)
class Stationarity:
    """First- and second-order check of a layout as a point of the problem's manifold.

    ``grad_norm`` is the Euclidean gradient of the objective (traces) at the normalised theta, which
    is the Riemannian gradient (see :mod:`layout_opt.geometry.sphere`); ``hessian_min_eig`` the
    smallest eigenvalue of the Hessian there (>= 0 up to round-off at a local minimum; the scale and
    symmetry directions give zeros).
    """

    piece: str
    objective: float
    traces_objective: float
    grad_norm: float
    hessian_min_eig: float
    max_violation: float
    indices: dict


def piece_of_layout(problem: DesignProblem, layout: Layout) -> SubProblem:
    """The smooth piece of ``problem`` a layout lies on: the mount's own map
    (:meth:`layout_opt.geometry.registry.Mount.piece_of_layout`; ValueError saying why it fits none)."""
    return problem.mounting.piece_of_layout(problem, layout)


def stationarity(problem: DesignProblem, layout: Layout) -> Stationarity:
    """Evaluate ``layout`` as a start point of ``problem``: objective, gradient norm, Hessian.

    Raises ValueError if the layout does not fit the problem's parameterisation (wrong N, units,
    not on the sphere, or - for model 9 - a unit off the face points).
    """
    piece = piece_of_layout(problem, layout)
    theta = piece.param.from_layout(layout)
    pt = piece_point(problem, piece, theta)
    compiled = problem.compile(piece)
    eig = np.linalg.eigvalsh(compiled.hessian(pt["theta"]))
    return Stationarity(piece=piece.label, objective=pt["objective"], traces_objective=pt["traces_objective"],
                        grad_norm=pt["grad_norm"], hessian_min_eig=float(eig[0]),
                        max_violation=pt["max_violation"], indices=pt["indices"])
