"""The default path against the hand-written baseline: ``optimize(problem)`` (solver ``auto``) vs scipy SLSQP
with finite differences, at the paper's size and at N = 96.

Two problems, both dual tangent units on the sphere under model 6 (the smooth model, unconstrained on the
chart, so ``auto`` picks what its rule says for them; the record names the choice):

* the paper's problem, N = 12 (6 dual units, a = 35 mm), 20 starts;
* N = 96 (48 dual units, a = 35 mm), 4 starts.

For each, the same starts as :func:`layout_opt.optimize.optimize` draws (start k is
``SphereParameterisation.random(default_rng(start_seeds(seed, starts)[k]))``) are given to
``scipy.optimize.minimize(method="SLSQP")`` with 2-point finite-difference gradients of the numpy objective
tr (J^T J)^-1 (:func:`layout_opt.benchmarks.optimizer.numpy_gdop2`, the same parameterisation, the same
box). A start succeeds when its GDOP is within 1e-6 of the closed-form bound sqrt(18 / N). The default's
time is a cold start (the compile cache cleared: compile included); ``repeats`` runs, medians.

Figures: ``optimizer_default_speedup_vs_scipy_fd`` (N = 12) and ``optimizer_default_speedup_vs_scipy_fd_n96``
= median baseline time / median default time, with both success rates beside them (the ratio counts only
when the default succeeds at least as often: ``..._same_success``). No assertion on any time.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["run_default_solver_benchmark", "CASES", "FIGURE_KEYS"]

_TOL = 1e-6
CASES = {"n12": {"n": 12, "starts": 20}, "n96": {"n": 96, "starts": 4}}
FIGURE_KEYS = {"n12": "optimizer_default_speedup_vs_scipy_fd", "n96": "optimizer_default_speedup_vs_scipy_fd_n96"}


def _problem(n: int):
    from ..problem import DesignProblem

    name = "paper-sphere-dual-12-model6" if n == 12 else f"sphere-dual-{n}-model6"
    return DesignProblem(name=name, n=n, size=0.035, units="dual", axes="tangent", model="6")


def _default_run(problem, starts: int, seed: int) -> dict:
    """``optimize(problem)`` from a cold compile cache: time, the solver auto chose, GDOP per start."""
    from ..optimize import optimize
    from ..symbolic import compile_problem

    compile_problem.cache_clear()
    t0 = time.perf_counter()
    res = optimize(problem, starts=starts, seed=seed)
    return {"time_s": time.perf_counter() - t0, "solver": res.solver, "requested": res.solver_requested,
            "reason": res.solver_reason, "values": [float(s.objective) for s in res.starts],
            "statuses": [s.status for s in res.starts]}


def _scipy_fd_run(problem, starts: int, seed: int) -> dict:
    """scipy SLSQP with finite-difference gradients of :func:`numpy_gdop2` from the same starts."""
    from scipy.optimize import minimize

    from ..optimize.multistart import start_seeds
    from .optimizer import numpy_gdop2

    param = problem.sphere_param()
    lb, ub = param.bounds()
    vals, nfev = [], 0
    t0 = time.perf_counter()
    for s in start_seeds(seed, starts):
        x0 = param.random(np.random.default_rng(s))
        r = minimize(numpy_gdop2, x0, method="SLSQP", bounds=list(zip(lb, ub, strict=True)),
                     options={"maxiter": 1000, "ftol": 1e-14})
        nfev += int(r.nfev)
        vals.append(math.sqrt(max(numpy_gdop2(r.x), 0.0)))
    return {"time_s": time.perf_counter() - t0, "values": vals, "evaluations": nfev}


def run_default_solver_benchmark(*, quick: bool = False, repeats: int | None = None, seed: int = 0,
                                 cases: tuple[str, ...] = ("n12", "n96"), starts: dict | None = None) -> dict:
    """Time the default path and the scipy finite-difference baseline on the cases (module docstring).

    Parameters
    ----------
    quick : bool
        One run per case instead of three (the same starts: the figures keep their meaning).
    repeats : int, optional
        Runs per case (overrides ``quick``).
    seed : int
        Run seed (start seeds as in :func:`layout_opt.optimize.optimize`).
    cases : tuple of str
        Keys of :data:`CASES` to run.
    starts : dict, optional
        Starts per case key, overriding :data:`CASES` (the test suite's tiny setting; the figures are then
        not the issue's).

    Returns
    -------
    dict
        Per case the chosen solver, median times, success rates and the ratio; the figure keys at the top.
    """
    from ..model import lower_bounds
    from ..optimize import solver_versions

    repeats = repeats or (1 if quick else 3)
    out: dict = {"repeats": repeats, "seed": seed, "success_tol": _TOL, "versions": solver_versions(), "cases": {}}
    for key in cases:
        spec = {**CASES[key], **({"starts": starts[key]} if starts and key in starts else {})}
        problem = _problem(spec["n"])
        target = lower_bounds(spec["n"]).gdop
        runs_d = [_default_run(problem, spec["starts"], seed) for _ in range(repeats)]
        runs_b = [_scipy_fd_run(problem, spec["starts"], seed) for _ in range(repeats)]

        def rate(values, target=target) -> float:
            return sum(abs(v - target) <= _TOL for v in values) / len(values)

        t_d = float(np.median([r["time_s"] for r in runs_d]))
        t_b = float(np.median([r["time_s"] for r in runs_b]))
        rd, rb = rate(runs_d[0]["values"]), rate(runs_b[0]["values"])
        out["cases"][key] = {
            "problem": problem.name, "n": spec["n"], "starts": spec["starts"], "target_gdop": target,
            "default": {"requested": runs_d[0]["requested"], "solver": runs_d[0]["solver"],
                        "reason": runs_d[0]["reason"], "time_s": t_d,
                        "times_s": [r["time_s"] for r in runs_d], "success_rate": rd,
                        "best": min(runs_d[0]["values"]), "statuses": runs_d[0]["statuses"]},
            "scipy:SLSQP-fd": {"time_s": t_b, "times_s": [r["time_s"] for r in runs_b], "success_rate": rb,
                               "best": min(runs_b[0]["values"]), "evaluations": runs_b[0]["evaluations"],
                               "derivatives": "2-point finite differences (scipy default)"},
            "speedup": t_b / t_d,
            "same_success": rd >= rb,
        }
        out[FIGURE_KEYS[key]] = t_b / t_d
        out[FIGURE_KEYS[key] + "_same_success"] = rd >= rb
    out["targets"] = {FIGURE_KEYS["n12"]: 20.0, FIGURE_KEYS["n96"]: 100.0}
    return out


def memory_probe(*, quick: bool = False) -> None:
    run_default_solver_benchmark(quick=True, cases=("n12",))
