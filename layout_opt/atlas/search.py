"""Incumbents: the multi-start of :func:`layout_opt.optimize.optimize` and local searches on single pieces.

Every random start is seeded: stage 1 is ``optimize(problem, starts, seed)`` exactly as the sweep runs it
(the same pieces, starts and seed give the same layouts); the extra starts of a one-piece problem are a
second ``optimize`` with the seed ``SeedSequence([seed, 1])``; a local search on leaf i of the branch and
bound uses ``SeedSequence([seed, 2, i]).spawn(starts)``. :func:`derived_seed` is that rule.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout, evaluate_model

__all__ = ["Incumbent", "derived_seed", "multistart", "solve_piece"]


@dataclass(frozen=True, eq=False)
class Incumbent:
    """A layout with its objective value (the index) and where it came from."""

    value: float
    layout: Layout | None
    piece: str
    source: str
    starts: int = 0
    reached: int = 0
    statuses: dict = dataclasses.field(default_factory=dict)
    degenerate: bool = False


def derived_seed(seed: int, *path: int) -> int:
    """A uint32 seed from the cell's seed and a path of integers (stage, leaf, ...)."""
    return int(np.random.SeedSequence([int(seed), *map(int, path)]).generate_state(1)[0])


def multistart(problem, *, solver: str, options: dict | None, starts: int, seed: int, max_pieces: int | None,
               source: str) -> Incumbent:
    """``optimize`` on the problem (with ``max_pieces`` pieces when given), inline; the best as an Incumbent."""
    from ..optimize import optimize
    from ..symbolic import compile_problem

    prob = problem if max_pieces is None else dataclasses.replace(problem, max_pieces=int(max_pieces))
    res = optimize(prob, solver=solver, options=options or None, starts=starts, seed=seed, workers=1)
    statuses: dict[str, int] = {}
    for s in res.starts:
        statuses[s.status] = statuses.get(s.status, 0) + 1
    compile_problem.cache_clear()  # every cell compiles its own functions (tens of MB each)
    if res.best is None or not math.isfinite(res.best.objective):
        return Incumbent(math.inf, None, "none", source, len(res.starts), 0, statuses)
    val = float(res.best.objective)
    reached = sum(1 for s in res.starts if s.objective <= val + problem.certify_tol)
    return Incumbent(val, res.best_layout, res.best.piece, source, len(res.starts), reached, statuses,
                     bool(res.degenerate))


def solve_piece(problem, piece, *, solver: str, options: dict | None, seeds, name: str) -> Incumbent:
    """Local searches on one piece from seeded random starts, as one start of ``optimize`` solves a piece:
    through the solver door (:meth:`~layout_opt.optimize.solvers.SolverInfo.solve`: clipped, polished,
    status in the package's vocabulary) and its one scaled feasibility rule."""
    from ..optimize import check_options, get_solver
    from ..optimize.multistart import piece_point
    from ..optimize.solvers import is_feasible

    opts = check_options(solver, options, n_constraints=problem.n_constraint_rows)
    info = get_solver(solver)
    compiled = problem.compile(piece)
    best = None
    statuses: dict[str, int] = {}
    vals = []
    for s in seeds:
        rng = np.random.default_rng(int(s))
        x0 = piece.param.random(rng)
        lb, ub = piece.param.bounds()
        res = info.solve(compiled, x0, lb, ub, options=opts, seed=int(s))
        pt = piece_point(problem, piece, np.asarray(res.x))
        feasible = is_feasible(compiled, pt["theta"])
        status = res.status if feasible else "infeasible"
        statuses[status] = statuses.get(status, 0) + 1
        v = pt["objective"] if feasible and math.isfinite(pt["objective"]) else math.inf
        vals.append(v)
        if best is None or v < best[0]:
            best = (v, pt["layout"])
    if best is None or not math.isfinite(best[0]):
        return Incumbent(math.inf, None, piece.label, "local search", len(vals), 0, statuses)
    lay = best[1].replace(name=name) if hasattr(best[1], "replace") else best[1]
    reached = sum(1 for v in vals if v <= best[0] + problem.certify_tol)
    return Incumbent(best[0], lay, piece.label, "local search", len(vals), reached, statuses)


def layout_value(problem, layout: Layout) -> float:
    """The problem's objective value of a layout (numpy evaluation of its model's effective indices)."""
    rep = evaluate_model(layout, problem.model)
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    return problem.value_of(ind)
