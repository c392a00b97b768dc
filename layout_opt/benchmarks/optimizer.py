"""Optimiser benchmark: exact-derivative solvers vs what a user would write by hand.

The paper's mount and units under model 6 (smooth), ``starts`` random starts (the same ones for every
method: start k is ``SphereParameterisation.random(default_rng(start_seeds(seed, starts)[k]))``, the
points :func:`layout_opt.optimize.optimize` itself starts from):

* IPOPT through CasADi with the exact Hessian,
* NLopt LD_SLSQP and LD_LBFGS with exact gradients from the compiled CasADi function (model 6 is
  unconstrained on the chart-free parameterisation, so a quasi-Newton method without a QP applies),
* baseline: ``scipy.optimize.minimize(method="SLSQP")`` with finite-difference gradients of a numpy
  objective tr (J^T J)^-1 on the same parameterisation, the same box.

A start succeeds when its GDOP is within 1e-6 of the bound sqrt(18/N). Times are wall-clock, one
process. ``time_s`` is a cold start: the CasADi compile (and IPOPT's solver object) is included, the cache
cleared first; ``warm_time_s`` repeats the run with the compiled functions cached (what every further
run of the same problem costs). The headline ratio ``optimizer_speedup_vs_scipy_fd`` uses the cold time
of the fastest exact-derivative method whose success rate is at least the baseline's.
No assertion is made on them anywhere (machines differ).
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["run_optimizer_benchmark", "numpy_gdop2"]

_TOL = 1e-6


def numpy_gdop2(theta: np.ndarray) -> float:
    """tr (J^T J)^-1 of six dual tangent units from theta (6 x [x (3), y (3)]), vectorised numpy.

    The hand-written objective of the baseline: the same parameterisation as
    ``SphereParameterisation(12, a, "dual", "tangent")`` (a test checks that they agree).
    """
    t = np.asarray(theta, dtype=float).reshape(-1, 6)
    r = t[:, :3] / np.linalg.norm(t[:, :3], axis=1, keepdims=True)
    y = t[:, 3:]
    u = y - np.sum(y * r, axis=1, keepdims=True) * r
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(r, u)
    pos = np.repeat(r, 2, axis=0)
    ax = np.stack([u, v], axis=1).reshape(-1, 3)
    j = np.concatenate([ax, np.cross(pos, ax)], axis=1)
    try:
        return float(np.trace(np.linalg.inv(j.T @ j)))
    except np.linalg.LinAlgError:
        return 1e12


def run_optimizer_benchmark(*, starts: int = 20, seed: int = 0, quick: bool = False) -> dict:
    """Time and success rate of IPOPT, NLopt SLSQP and scipy SLSQP (finite differences).

    Parameters
    ----------
    starts : int
        Number of starts (``quick`` uses 3).
    seed : int
        Run seed (start seeds as in :func:`layout_opt.optimize.optimize`).
    quick : bool
        A smoke run (3 starts, model-9 timing skipped).

    Returns
    -------
    dict
        Per method ``time_s``, ``successes``, ``success_rate``, ``best``, and
        ``optimizer_speedup_vs_scipy_fd`` = baseline time / fastest exact-derivative time.
    """
    from scipy.optimize import minimize

    from ..model import lower_bounds
    from ..optimize import optimize, solver_versions
    from ..optimize.multistart import start_seeds
    from ..problem import DesignProblem
    from ..symbolic import compile_problem

    if quick:
        starts = 3
    problem = DesignProblem(name="paper-sphere-dual-12-model6", n=12, size=0.035, units="dual", axes="tangent",
                            model="6")
    target = lower_bounds(12).gdop
    out: dict = {"problem": problem.name, "starts": starts, "seed": seed, "target_gdop": target,
                 "success_tol": _TOL, "versions": solver_versions(), "methods": {}}

    exact = ("ipopt", "nlopt:LD_SLSQP", "nlopt:LD_LBFGS")
    for solver in exact:
        compile_problem.cache_clear()  # cold start: compile and the IPOPT solver object included
        t0 = time.perf_counter()
        res = optimize(problem, solver=solver, starts=starts, seed=seed)
        total = time.perf_counter() - t0
        t0 = time.perf_counter()
        optimize(problem, solver=solver, starts=starts, seed=seed)
        warm = time.perf_counter() - t0
        vals = [s.objective for s in res.starts]
        ok = sum(abs(v - target) <= _TOL for v in vals)
        out["methods"][solver] = {
            "time_s": total,
            "warm_time_s": warm,
            "solve_time_s": sum(s.time_s for s in res.starts),
            "successes": ok,
            "success_rate": ok / starts,
            "best": min(vals),
            "evaluations": sum(s.evaluations for s in res.starts),
            "derivatives": "exact Hessian (CasADi)" if solver == "ipopt" else "exact gradient (CasADi)",
        }

    param = problem.sphere_param()
    f = numpy_gdop2
    lb, ub = param.bounds()
    t0 = time.perf_counter()
    vals, nfev = [], 0
    for s in start_seeds(seed, starts):
        x0 = param.random(np.random.default_rng(s))
        r = minimize(f, x0, method="SLSQP", bounds=list(zip(lb, ub, strict=True)),
                     options={"maxiter": 1000, "ftol": 1e-14})
        nfev += int(r.nfev)
        vals.append(math.sqrt(max(f(r.x), 0.0)))
    total = time.perf_counter() - t0
    ok = sum(abs(v - target) <= _TOL for v in vals)
    out["methods"]["scipy:SLSQP-fd"] = {
        "time_s": total, "successes": ok, "success_rate": ok / starts, "best": min(vals), "evaluations": nfev,
        "derivatives": "2-point finite differences (scipy default)",
    }
    base_rate = out["methods"]["scipy:SLSQP-fd"]["success_rate"]
    eligible = [m for m in exact if out["methods"][m]["success_rate"] >= base_rate] or list(exact)
    fastest = min(eligible, key=lambda m: out["methods"][m]["time_s"])
    out["fastest_method"] = fastest
    out["optimizer_speedup_vs_scipy_fd"] = total / out["methods"][fastest]["time_s"]
    out["optimizer_speedup_vs_scipy_fd_warm"] = total / out["methods"][fastest]["warm_time_s"]
    out["optimizer_speedup_slsqp_vs_scipy_fd"] = total / out["methods"]["nlopt:LD_SLSQP"]["time_s"]

    if not quick:
        p9 = DesignProblem(name="paper-sphere-dual-12", n=12, size=0.035, units="dual", axes="tangent", model="9")
        compile_problem.cache_clear()  # cold start: compile and the IPOPT solver object included
        t0 = time.perf_counter()
        res = optimize(p9, solver="ipopt", starts=starts, seed=seed)
        out["model9"] = {
            "problem": p9.name, "solver": "ipopt", "time_s": time.perf_counter() - t0,
            "successes": sum(abs(s.objective - target) <= _TOL for s in res.starts), "certified": res.certified,
        }
    return out
