"""The design optimiser's front door: :func:`optimize` (multi-start over a solver registry).

Data flow: DesignProblem -> pieces (parameterisations) -> compiled CasADi functions -> solver adapter
-> per-start results -> best layout, closed-form bound, certificate. See :mod:`.solvers` for the
registry and :mod:`.multistart` for seeding and parallelism.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..geometry import FacePattern
from ..model import Layout
from ..problem import DesignProblem, SubProblem
from .multistart import piece_point, run_starts, start_seeds
from .results import NUISANCE_RCOND, STATUSES, LocalResult, OptimizeResult, StartResult
from .solvers import SOLVERS, check_options, get_solver, solver_versions

__all__ = [
    "optimize",
    "stationarity",
    "Stationarity",
    "OptimizeResult",
    "StartResult",
    "LocalResult",
    "STATUSES",
    "SOLVERS",
    "check_options",
    "get_solver",
    "solver_versions",
]


def optimize(
    problem: DesignProblem,
    *,
    solver: str = "ipopt",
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
    solver : str
        A key of :data:`SOLVERS` (``ipopt``, ``nlopt:LD_SLSQP``, ...).
    options : dict, optional
        Solver options (unknown names are an error; defaults in ``SOLVERS[solver].defaults``).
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
        ``partial=True`` if interrupted by Ctrl-C (finished starts only).
    """
    if starts < 1:
        raise ValueError(f"starts must be >= 1, got {starts}")
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    opts = check_options(solver, options, n_constraints=problem.n_constraint_rows)
    seeds = start_seeds(seed, starts)
    t0 = time.perf_counter()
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
        m = {"single": 1, "dual": 2, "triaxial": 3}[problem.units]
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
    certified = bool(gap is not None and gap <= problem.certify_tol and not degenerate)
    return OptimizeResult(
        problem=problem, solver=solver, options=opts, seed=int(seed), n_starts=int(starts),
        starts=tuple(done), best=best, best_layout=layout, bound=bound, certified=certified, gap=gap,
        partial=interrupted, workers=int(workers), time_s=elapsed, versions=solver_versions(),
        notes=tuple(notes), degenerate=degenerate,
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


def _piece_of(problem: DesignProblem, layout: Layout) -> SubProblem:
    if problem.model == "9":
        pat = FacePattern.of_layout(layout)
        return SubProblem("faces " + " ".join(("+x", "-x", "+y", "-y", "+z", "-z")[c] for c in pat.points),
                          FacePattern(points=pat.points, size=problem.size), "9", -math.inf)
    return SubProblem("sphere", problem.sphere_param(), problem.compiled_model, -math.inf)


def stationarity(problem: DesignProblem, layout: Layout) -> Stationarity:
    """Evaluate ``layout`` as a start point of ``problem``: objective, gradient norm, Hessian.

    Raises ValueError if the layout does not fit the problem's parameterisation (wrong N, units,
    not on the sphere, or - for model 9 - a unit off the face points).
    """
    piece = _piece_of(problem, layout)
    theta = piece.param.from_layout(layout)
    pt = piece_point(problem, piece, theta)
    compiled = problem.compile(piece)
    eig = np.linalg.eigvalsh(compiled.hessian(pt["theta"]))
    return Stationarity(piece=piece.label, objective=pt["objective"], traces_objective=pt["traces_objective"],
                        grad_norm=pt["grad_norm"], hessian_min_eig=float(eig[0]),
                        max_violation=pt["max_violation"], indices=pt["indices"])
