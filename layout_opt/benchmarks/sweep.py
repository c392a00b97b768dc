"""Sweep benchmark: the N = 9..18 design-card sweep with 1 and 2 worker processes.

Two sources, recorded in ``sweep_source``:

* ``run_sweep``: :func:`layout_opt.sweep.run_sweep` on ``problems/sweeps/design-card.yaml``, when the
  sweep module and the file exist (the shipped sweep, its own starts). Every timed run is a fresh
  process (cold compile caches, as a user's command): ``workers=1`` is run_sweep's inline path,
  ``workers=2`` its spawn process pool, whose start-up is inside the timing; the time is the wall
  clock around ``run_sweep`` (loading the file and importing are outside);
* ``fallback``: the equivalent multi-problem run built here from the design card's families that this
  version's :class:`~layout_opt.problem.DesignProblem` can express (sphere mount only: sphere-free,
  sphere-tangent, sphere-dual with even N, triaxial with N = 9, 12, 15, 18, and the model-9-valid
  family = dual tangent units under model 9, even N >= 10; the cube family is not expressible and is
  listed under ``families_missing``). Each problem is one task of a
  ``concurrent.futures.ProcessPoolExecutor`` (spawn context, ``workers`` processes), each task runs
  :func:`layout_opt.optimize.optimize` with ``starts`` starts inline; tasks are submitted largest N
  first (longest-processing-time order, so the last task is short).

A fallback timing is the wall clock from creating the pool (process start-up and imports included: a
user pays them) to the last result. The parallel efficiency is ``median(t_1) / (2 median(t_2))`` (1 = perfect).
1- and 2-worker runs are interleaved, so a change of machine load affects both alike.
"""

from __future__ import annotations

import importlib
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from .indices import timing_summary

__all__ = ["FAMILIES", "fallback_problems", "run_sweep_benchmark", "DESIGN_CARD"]

DESIGN_CARD = Path(__file__).resolve().parents[2] / "problems" / "sweeps" / "design-card.yaml"

# (family, units, axes, model, N values)
FAMILIES: tuple[tuple[str, str, str, str, tuple[int, ...]], ...] = (
    ("sphere-free", "single", "free", "6", tuple(range(9, 19))),
    ("sphere-tangent", "single", "tangent", "6", tuple(range(9, 19))),
    ("sphere-dual", "dual", "tangent", "6", tuple(range(10, 19, 2))),
    ("triaxial", "triaxial", "free", "6", (9, 12, 15, 18)),
    ("model9-dual", "dual", "tangent", "9", tuple(range(10, 19, 2))),
)
FAMILIES_MISSING = ("cube (mount not available in this version of DesignProblem)",)
QUICK_N = (9, 10, 12)


def fallback_problems(*, quick: bool = False) -> list:
    """The fallback sweep's problems (``quick``: only N in (9, 10, 12) of each family), largest N first."""
    from ..problem import DesignProblem

    out = []
    for fam, units, axes, model, ns in FAMILIES:
        for n in ns:
            if quick and n not in QUICK_N:
                continue
            out.append(DesignProblem(name=f"{fam}-{n}", n=n, size=0.035, units=units, axes=axes, model=model))
    return sorted(out, key=lambda p: -p.n)


def _solve(problem, starts: int, seed: int) -> dict:
    """One task: optimise one problem inline (runs in a worker process)."""
    from ..optimize import optimize

    t0 = time.perf_counter()
    res = optimize(problem, starts=starts, seed=seed)
    return {"name": problem.name, "n": problem.n,
            "best": None if res.best is None else float(res.best.objective),
            "bound": res.bound, "certified": bool(res.certified), "time_s": time.perf_counter() - t0}


def _time_pool(problems: list, workers: int, starts: int, seed: int) -> tuple[float, list[dict]]:
    ctx = multiprocessing.get_context("spawn")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
        futs = [ex.submit(_solve, p, starts, seed) for p in problems]
        results = [f.result() for f in futs]
    return time.perf_counter() - t0, results


def _shipped_sweep_missing(card: Path) -> str:
    """Why the shipped sweep cannot be timed ("" when it can)."""
    if not card.is_file():
        return f"{card} does not exist"
    try:
        mod = importlib.import_module("layout_opt.sweep")
    except ModuleNotFoundError as exc:
        return f"layout_opt.sweep not importable ({exc})"
    if not (hasattr(mod, "run_sweep") and hasattr(mod, "load_sweep")):
        return "layout_opt.sweep has no run_sweep/load_sweep"
    return ""


def timed_shipped_run(*, workers: int, card: str | None = None) -> dict:
    """One timed ``run_sweep(load_sweep(card), workers=workers)`` (run in a fresh process).

    ``card`` defaults to the design card, ``problems/sweeps/design-card.yaml``.
    """
    from ..sweep import load_sweep, run_sweep

    spec = load_sweep(card or DESIGN_CARD)
    t0 = time.perf_counter()
    res = run_sweep(spec, workers=workers)
    dt = time.perf_counter() - t0
    return {"time_s": dt, "problems": len(spec.tasks), "starts_per_problem": spec.tasks[0].starts,
            "certified": sum(bool(r.certified) for r in res.rows), "executor": res.executor,
            "sum_task_time_s": sum(r.time_s for r in res.rows)}


def run_sweep_benchmark(*, quick: bool = False, repeats: int | None = None, starts: int | None = None,
                        seed: int = 0, force_fallback: bool = False, max_problems: int | None = None,
                        card: str | None = None) -> dict:
    """Total sweep time with 1 and 2 workers (median and spread of ``repeats`` runs) and the efficiency.

    Parameters
    ----------
    quick : bool
        The fallback with N in (9, 10, 12) only, 2 starts, 1 repeat (the shipped sweep is never used).
    repeats : int, optional
        Runs per worker count (default: 2 of the shipped sweep, 3 of the fallback; quick 1).
    starts : int, optional
        Starts per problem of the fallback (default 4, quick 2).
    seed : int
        Run seed of every problem.
    force_fallback : bool
        Time the fallback even if the shipped sweep exists.
    max_problems : int, optional
        Keep only the first (largest) problems of the fallback (the test suite's smoke setting).
    card : str, optional
        Another sweep file instead of the design card (tests).
    """
    card_path = Path(card) if card else DESIGN_CARD
    why_not = "quick run" if quick else "forced" if force_fallback else _shipped_sweep_missing(card_path)
    out: dict = {"quick": bool(quick), "workers_timed": [1, 2]}
    times = None
    task_sums: dict[int, list[float]] = {1: [], 2: []}
    if not why_not:
        try:
            times = _shipped_times(out, card_path, repeats or 2, task_sums)
        except RuntimeError as exc:  # the sweep module failed: time the fallback and say why
            why_not = "run_sweep failed: " + str(exc).strip().splitlines()[-1][:300]
            out = {"quick": bool(quick), "workers_timed": [1, 2]}
            task_sums = {1: [], 2: []}
    if times is None:
        times = _fallback_times(out, repeats or (1 if quick else 3), starts or (2 if quick else 4), seed,
                                task_sums, quick=quick, max_problems=max_problems, reason=why_not)
    for w, key in ((1, "1_worker"), (2, "2_workers")):  # CPU contention shows as longer tasks with 2 workers
        out[f"sum_task_time_s_{key}"] = float(np.median(task_sums[w]))
    out["time_1_worker"] = timing_summary(times[1])
    out["time_2_workers"] = timing_summary(times[2])
    t1, t2 = out["time_1_worker"]["median_s"], out["time_2_workers"]["median_s"]
    out["sweep_time_s_1_worker"] = t1
    out["sweep_time_s_2_workers"] = t2
    out["sweep_speedup_2_workers"] = t1 / t2
    out["sweep_parallel_efficiency"] = t1 / (2.0 * t2)
    out["target_s"] = 120.0
    return out


def _shipped_times(out: dict, card_path: Path, repeats: int,
                   task_sums: dict[int, list[float]]) -> dict[int, list[float]]:
    from .memory import run_isolated

    out["sweep_source"] = ("run_sweep:problems/sweeps/design-card.yaml" if card_path == DESIGN_CARD
                           else f"run_sweep:{card_path}")
    out["how"] = ("each run in a fresh process (cold caches): workers=1 runs inline, workers=2 in run_sweep's "
                  "spawn process pool (pool start-up included)")
    out["repeats"] = repeats
    times: dict[int, list[float]] = {1: [], 2: []}
    runs = []
    for _ in range(repeats):
        for w in (1, 2):
            r = run_isolated("layout_opt.benchmarks.sweep:timed_shipped_run",
                             kwargs={"workers": w, "card": str(card_path)})
            times[w].append(r["result"]["time_s"])
            task_sums[w].append(r["result"]["sum_task_time_s"])
            runs.append({"workers": w, **r["result"], "memory": r["memory"]})
    out["runs"] = runs
    for k in ("problems", "starts_per_problem", "certified", "sum_task_time_s"):
        out[k] = runs[0][k]
    return times


def _fallback_times(out: dict, repeats: int, starts: int, seed: int, task_sums: dict[int, list[float]], *,
                    quick: bool, max_problems: int | None, reason: str) -> dict[int, list[float]]:
    problems = fallback_problems(quick=quick)[:max_problems]
    out["sweep_source"] = "fallback:optimize-in-ProcessPoolExecutor"
    out["fallback_reason"] = reason
    out["how"] = "each run a fresh spawn ProcessPoolExecutor of 1 or 2 workers (start-up included)"
    out["repeats"] = repeats
    out["families"] = [{"family": f, "units": u, "axes": a, "model": m,
                        "n": [n for n in ns if not quick or n in QUICK_N]} for f, u, a, m, ns in FAMILIES]
    out["families_missing"] = list(FAMILIES_MISSING)
    out["starts_per_problem"] = starts
    out["seed"] = seed
    out["problems"] = len(problems)
    times: dict[int, list[float]] = {1: [], 2: []}
    per_problem: list[dict] = []
    for _ in range(repeats):
        for w in (1, 2):
            t, res = _time_pool(problems, w, starts, seed)
            times[w].append(t)
            task_sums[w].append(sum(r["time_s"] for r in res))
            if w == 1 and not per_problem:
                per_problem = res
    out["per_problem_1_worker"] = per_problem
    out["certified"] = sum(r["certified"] for r in per_problem)
    out["sum_task_time_s"] = sum(r["time_s"] for r in per_problem)
    return times


def memory_probe(*, quick: bool = False) -> None:
    """The sweep's largest task, inline (for the tracemalloc pass; workers are other processes)."""
    _solve(fallback_problems(quick=quick)[0], 2 if quick else 4, 0)


# -- inline or a pool for a small sweep (sweep.choose_execution) --------------------------------------------
SMALL12 = {
    "name": "small12",
    "description": "12 small problems: single free and tangent axes on the sphere, N = 9..14, model 6",
    "base": {"name": "b", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6"},
    "solver": {"name": "ipopt", "starts": 4, "seed": 0},
    "families": [{"label": "free", "n": [9, 10, 11, 12, 13, 14]},
                 {"label": "tangent", "set": {"axes": "tangent"}, "n": [9, 10, 11, 12, 13, 14]}],
}


def run_small_sweep_choice(*, quick: bool = False, max_problems: int | None = None) -> dict:
    """The 12-problem sweep inline and with a 2-worker spawn pool (wall times, pool start-up included), and the
    choice ``workers="auto"`` makes for it (:func:`layout_opt.sweep.choose_execution`) with its reason; the
    ``auto`` time is the time of the execution it chose. Rows compared (the result must not depend on it).

    ``quick`` uses 1 start per problem instead of 4; ``max_problems`` keeps the first problems only (tests).
    """
    from dataclasses import replace

    from ..sweep import auto_workers, choose_execution, run_sweep, sweep_from_mapping
    from ..symbolic import compile_problem

    data = {**SMALL12, "solver": {**SMALL12["solver"], "starts": 1 if quick else 4}}
    spec = sweep_from_mapping(data)
    if max_problems:
        spec = replace(spec, tasks=spec.tasks[:max_problems])
    out: dict = {"problems": len(spec.tasks), "starts_per_problem": data["solver"]["starts"]}
    keys = {}
    for label, workers in (("inline", 1), ("2_workers", 2)):
        compile_problem.cache_clear()
        t0 = time.perf_counter()
        res = run_sweep(spec, workers=workers)
        out[f"time_s_{label}"] = time.perf_counter() - t0
        out[f"executor_{label}"] = res.executor
        keys[label] = [(r.name, round(r.gdop, 9)) for r in res.rows]
    w, why = choose_execution(spec.tasks, min(2, auto_workers()))
    out["time_s_auto"] = out["time_s_inline"] if w == 1 else out["time_s_2_workers"]
    out["auto_execution"] = why
    out["auto_choice"] = "inline" if w == 1 else "pool"
    out["rows_agree"] = keys["inline"] == keys["2_workers"]
    out["sweep_small12_inline_s"] = out["time_s_inline"]
    out["sweep_small12_2_workers_s"] = out["time_s_2_workers"]
    out["sweep_small12_auto_s"] = out["time_s_auto"]
    out["sweep_small12_auto_choice"] = out["auto_choice"]
    return out
