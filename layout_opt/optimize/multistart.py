"""Multi-start: seeded starts on the parameter manifold, run inline or in a process pool.

Start k's seed is ``SeedSequence(seed).spawn(starts)[k].generate_state(1)[0]``: it depends on (seed,
k) alone, and every start is a deterministic computation from it, so the results do not depend on
the number of workers or on the order in which starts finish. Workers ignore SIGINT; the parent
catches Ctrl-C / SIGTERM (:mod:`.interrupt`), terminates the pool and keeps the finished starts.
"""

from __future__ import annotations

import functools
import math
import multiprocessing
import time
from collections.abc import Callable

import numpy as np

from ..model import evaluate_model
from . import interrupt
from .results import StartResult
from .solvers import get_solver, is_feasible, violation_message

__all__ = ["start_seeds", "run_start", "run_starts", "piece_point"]


def start_seeds(seed: int, starts: int) -> list[int]:
    """The per-start seeds (uint32) of a run."""
    return [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(int(seed)).spawn(int(starts))]


@functools.lru_cache(maxsize=16)
def _pieces(problem):
    return problem.subproblems()


def piece_point(problem, piece, theta: np.ndarray) -> dict:
    """Objective (traces), Riemannian gradient norm, constraint values and numpy-evaluated indices."""
    compiled = problem.compile(piece)
    th = piece.param.normalise(np.asarray(theta, dtype=float))
    fun, grad = compiled.value_grad(th)
    cons, _ = compiled.constraints(th)
    layout = piece.param.layout(th)
    rep = evaluate_model(layout, problem.model)  # independent numpy evaluation of the reported indices
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    ind.update(problem.term_values(layout))
    # conditioning of the nuisance block that was compiled (model 11's for model 12 with tangent axes,
    # whose Q12 is rank-deficient by construction and is reported as such in the problem's notes)
    rep_c = rep if piece.model == problem.model else evaluate_model(layout, piece.model)
    sv = rep_c.nuisance_singular_values
    rcond = float(sv[-1] / sv[0]) if sv and sv[0] > 0 else (1.0 if not sv else 0.0)
    return {
        "theta": th,
        "traces_objective": fun,
        "grad_norm": float(np.linalg.norm(grad)) if np.all(np.isfinite(grad)) else math.inf,
        "max_violation": float(np.max(cons)) if cons.size else 0.0,
        "indices": ind,
        "objective": problem.value_of(ind),
        "layout": layout,
        "nuisance_rcond": rcond,
    }


def run_start(problem, solver: str, options: dict, seed: int, index: int) -> StartResult:
    """Solve every piece of ``problem`` from start ``seed`` (branch and bound over model-9 patterns)."""
    info = get_solver(solver)
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    best = None
    best_f = math.inf
    solved = pruned = iters = evals = 0
    for piece in _pieces(problem):
        if piece.floor >= best_f - 1e-9 * max(1.0, abs(best_f)):
            pruned += 1  # its floor (a lower bound on the piece) already reaches the best value: cannot do better
            continue
        compiled = problem.compile(piece)
        x0 = piece.param.random(rng)
        lb, ub = piece.param.bounds()
        res = info.solve(compiled, x0, lb, ub, options=options, seed=seed)  # clipped, polished, status checked
        solved += 1
        iters += res.iterations
        evals += res.evaluations
        pt = piece_point(problem, piece, np.asarray(res.x))
        status, message = res.status, res.message
        feasible = is_feasible(compiled, pt["theta"])
        if not feasible and status != "infeasible":  # pragma: no cover - normalising moved it off the rule
            status = "infeasible"
            message += f"; the end point is infeasible: {violation_message(compiled, pt['theta'])}"
        f = pt["traces_objective"] if feasible and math.isfinite(pt["objective"]) else math.inf
        if best is None or f < best_f:
            best, best_f = (piece, pt, status, message, feasible), f
    if best is None:  # no piece at all: every model-9 pattern violates a constraint already in 6 columns
        inf = math.inf
        return StartResult(
            index=index, seed=seed, status="infeasible",
            message="no face-point pattern can satisfy the constraints: their angle-independent 6-column "
                    "indices, lower bounds of model 9's, already exceed the caps" if problem.model == "9"
                    else "the problem has no piece to solve",
            objective=inf, indices={"p_gdop": inf, "w_gdop": inf, "gdop": inf}, piece="none", theta=(),
            grad_norm=inf, max_violation=inf, pieces_solved=0, pieces_pruned=0, iterations=0, evaluations=0,
            time_s=time.perf_counter() - t0, nuisance_rcond=1.0,
        )
    piece, pt, status, message, feasible = best
    return StartResult(
        index=index, seed=seed, status=status, message=message,
        objective=pt["objective"] if feasible else math.inf,
        indices=pt["indices"], piece=piece.label, theta=tuple(float(v) for v in pt["theta"]),
        grad_norm=pt["grad_norm"], max_violation=pt["max_violation"], pieces_solved=solved,
        pieces_pruned=pruned, iterations=iters, evaluations=evals, time_s=time.perf_counter() - t0,
        nuisance_rcond=pt["nuisance_rcond"],
    )


def _worker(job):
    problem, solver, options, seed, index = job
    return run_start(problem, solver, options, seed, index)


def run_starts(problem, solver: str, options: dict, seeds: list[int], *, workers: int = 1,
               progress: Callable[[int, int, StartResult], None] | None = None,
               ) -> tuple[list[StartResult], bool]:
    """All starts; returns (finished results sorted by index, interrupted?).

    SIGINT / SIGTERM (or a KeyboardInterrupt from ``progress``) ends the run after the starts already
    finished: inline, the running start stops at its solver's next iteration; with a pool, the workers
    (which ignore SIGINT) are terminated.
    """
    jobs = [(problem, solver, options, s, k) for k, s in enumerate(seeds)]
    done: list[StartResult] = []
    interrupted = False
    if workers <= 1 or len(jobs) <= 1:
        try:
            for job in jobs:
                interrupt.check()
                done.append(_worker(job))
                if progress:
                    progress(len(done), len(jobs), done[-1])
        except KeyboardInterrupt:
            interrupted = True
    else:
        # "spawn", not "fork": the parent may hold BLAS / CasADi threads, and a forked child can then
        # deadlock on a lock copied in the locked state. Workers compile their own functions.
        ctx = multiprocessing.get_context("spawn")
        pool = None
        try:
            with interrupt.deferred():  # a pool half-built when a signal arrives would leak its processes
                pool = ctx.Pool(min(workers, len(jobs)), initializer=interrupt.worker_init)
            for res in pool.imap_unordered(_worker, jobs):
                done.append(res)
                if progress:
                    progress(len(done), len(jobs), res)
            pool.close()
        except KeyboardInterrupt:
            interrupted = True
            if pool is not None:
                with interrupt.deferred(raise_on_exit=False):
                    pool.terminate()
        finally:
            if pool is not None:
                with interrupt.deferred(raise_on_exit=False):
                    pool.join()
    return sorted(done, key=lambda r: r.index), interrupted
