"""Real-array scale: a 384-axis design solved and certified, and the optimiser's index + gradient at N = 768.

Two measurements (no assertion on a time anywhere):

* :func:`run_solve_n384`: 128 triaxial chips with free axes on the sphere (N = 384 sensing axes, model 6),
  ``starts`` starts of :func:`layout_opt.optimize.optimize` from a cold compile cache with the default
  solver (``auto`` where the registry has it, else NLopt LBFGS, the gradient method the default picks for a
  bound-only problem); wall time, certificate, statuses, compile time of the mapped build.
* :func:`run_index_grad_n768`: objective (GDOP^2) + gradient of 768 single free axes on the sphere through
  the optimiser's own path, :meth:`layout_opt.symbolic.CompiledProblem.value_grad` (mapped build, numpy
  kernel), against the numpy path of the index benchmark (:func:`layout_opt.benchmarks.indices.numpy_value_grad`,
  the plain (X, U) chart, no parameterisation) and against the all-sensor SX build the optimiser used before
  (``mapped=False``); values and gradients compared first.
"""

from __future__ import annotations

import time

import numpy as np

from .indices import numpy_value_grad, time_calls

__all__ = ["run_solve_n384", "run_index_grad_n768", "run_scale_benchmark", "memory_probe"]

_SEED = 20240808


def default_solver() -> str:
    """``auto`` where the solver registry has it, else ``nlopt:LD_LBFGS``."""
    from ..optimize import SOLVERS

    return "auto" if "auto" in SOLVERS else "nlopt:LD_LBFGS"


def run_solve_n384(*, starts: int = 4, seed: int = 0, n: int = 384, model: str = "6") -> dict:
    """Solve 128 triaxial chips (free axes, sphere a = 35 mm) from a cold cache; see the module docstring."""
    from ..optimize import optimize
    from ..problem import DesignProblem
    from ..symbolic import compile_problem

    problem = DesignProblem(name=f"sphere-triaxial-{n}", n=n, size=0.035, units="triaxial", axes="free",
                            model=model)
    solver = default_solver()
    compile_problem.cache_clear()
    t0 = time.perf_counter()
    compiled = problem.compile(problem.subproblems()[0])
    compile_s = time.perf_counter() - t0
    compile_problem.cache_clear()
    t0 = time.perf_counter()
    res = optimize(problem, solver=solver, starts=starts, seed=seed)
    total = time.perf_counter() - t0
    return {"problem": problem.name, "n": n, "model": model, "starts": starts, "seed": seed, "solver": solver,
            "mapped_build": bool(compiled.mapped), "numpy_kernel": compiled.kernel is not None,
            "compile_s": compile_s, "time_s": total, "certified": bool(res.certified), "gap": res.gap,
            "bound": res.bound, "best": None if res.best is None else res.best.objective,
            "statuses": [s.status for s in res.starts], "start_times_s": [s.time_s for s in res.starts]}


def run_index_grad_n768(*, n: int = 768, models=("6", "12"), quick: bool = False) -> dict:
    """Calls per second of objective + gradient at N = ``n``: optimiser path, numpy path, the SX build."""
    from ..geometry import SphereParameterisation
    from ..symbolic import compile_problem

    repeats, min_batch = (3, 0.02) if quick else (7, 0.1)
    param = SphereParameterisation(n, 0.035, "single", "free")
    theta = param.random(np.random.default_rng(_SEED))
    plain = np.concatenate([a.ravel() for a in (param.arrays(theta)[0] / param.size, param.arrays(theta)[1])])
    out: dict = {"n": n, "param": "sphere, single free axes", "objective": "gdop^2", "models": list(models),
                 "repeats": repeats, "min_batch_s": min_batch, "per_model": {}}
    for model in models:
        compile_problem.cache_clear()
        t0 = time.perf_counter()
        fast = compile_problem(param, model, (("gdop", 1.0),), ())
        build_mapped = time.perf_counter() - t0
        t0 = time.perf_counter()
        sx = compile_problem(param, model, (("gdop", 1.0),), (), mapped=False)
        build_sx = time.perf_counter() - t0
        f_fast, g_fast = fast.value_grad(theta)
        f_sx, g_sx = sx.value_grad(theta)
        f_np, _ = numpy_value_grad(plain, n, model)
        agree = {"value_rel_sx": abs(f_fast - f_sx) / abs(f_sx),
                 "grad_rel_sx": float(np.linalg.norm(g_fast - g_sx) / np.linalg.norm(g_sx)),
                 "value_rel_numpy_path": abs(f_fast - f_np) / abs(f_np)}
        t_fast = time_calls(lambda c=fast: c.value_grad(theta), repeats=repeats, min_batch_s=min_batch)
        t_np = time_calls(lambda m=model: numpy_value_grad(plain, n, m), repeats=repeats, min_batch_s=min_batch)
        t_sx = time_calls(lambda c=sx: c.fg(theta, []), repeats=repeats, min_batch_s=min_batch)
        out["per_model"][model] = {
            "mapped_build": bool(fast.mapped), "numpy_kernel": fast.kernel is not None,
            "build_s_mapped": build_mapped, "build_s_sx": build_sx, "agreement": agree,
            "optimizer": t_fast, "numpy": t_np, "sx": t_sx,
            "optimizer_vs_numpy": t_np["median_s"] / t_fast["median_s"],
            "optimizer_vs_sx": t_sx["median_s"] / t_fast["median_s"],
        }
    return out


def run_scale_benchmark(*, quick: bool = False, solve_n: int = 384, index_n: int = 768) -> dict:
    """Both measurements (quick: model 6 only for the index); ``solve_n``, ``index_n`` smaller for tests."""
    solve = run_solve_n384(n=solve_n)
    idx = run_index_grad_n768(n=index_n, quick=quick, models=("6",) if quick else ("6", "12"))
    return {"solve_n384": solve, "index_grad_n768": idx,
            "targets": {"solve_n384_s": 60.0, "optimizer_vs_numpy_n768": 1.0}}


def memory_probe(*, quick: bool = False) -> None:
    run_index_grad_n768(models=("6",), quick=True)
