"""Run every benchmark item, each in a fresh process, and assemble one JSON object and a table.

Items (the issue's numbering):

1. ``indices``   :func:`layout_opt.benchmarks.indices.run_index_benchmark`
2. ``optimizer`` :func:`layout_opt.benchmarks.optimizer.run_optimizer_benchmark`, repeated (one run = 20
   starts of each method from a cold compile cache); medians and spread over the repeats
3. ``sweep``     :func:`layout_opt.benchmarks.sweep.run_sweep_benchmark`
4. ``mc``        :func:`layout_opt.benchmarks.sensitivity.run_mc_benchmark`, repeated; medians and spread
5. memory of each, measured by :func:`layout_opt.benchmarks.memory.run_isolated`
6. ``redundancy`` :func:`layout_opt.benchmarks.redundancy.run_redundancy_benchmark` (batched failure analysis
   against the rank loop, and the report times)
7. ``default_solver`` :func:`layout_opt.benchmarks.default_solver.run_default_solver_benchmark` (the default
   path, ``optimize(problem)`` with solver ``auto``, against scipy SLSQP with finite differences at N = 12
   and N = 96)
8. ``scale``     :func:`layout_opt.benchmarks.scale.run_scale_benchmark` (N = 384 solved and certified, index +
   gradient at N = 768 on the optimiser's path)
9. ``startup``   :func:`layout_opt.benchmarks.startup.run_startup_benchmark` (CLI start-up CPU, the 12-problem
   sweep inline vs 2 workers and the automatic choice)
10. ``saa``      :func:`layout_opt.benchmarks.saa.run_saa_benchmark` (the Monte-Carlo sensitivity objective
   against the analytic one: time ratio, solver errors, a 4000-draw Monte-Carlo check of both designs)

The object holds flat, stable figure names at the top level (``FIGURES`` lists them with their
meaning; later versions compare with them), the machine (cores, CPU model, memory, library versions,
load average before and after: the machine may be shared, so the load says how far to trust the
timings) and every item's full result under ``items``. Nothing here asserts on a time.
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import sys
import time
from collections.abc import Callable

import numpy as np

from .indices import MODELS_TIMED, SIZES, timing_summary
from .memory import run_isolated

__all__ = ["run_bench", "machine_info", "render_table", "render_markdown", "figure_names", "SCHEMA",
           "optimizer_item", "mc_item", "ITEMS"]

SCHEMA = "layout-opt-bench/1"
ITEMS = ("indices", "optimizer", "sweep", "mc", "redundancy", "default_solver", "scale", "startup")
# One BLAS thread per process unless the user set otherwise: on a shared 2-core machine a multi-threaded
# OpenBLAS spinning against other processes made scipy's SLSQP ~10x slower per evaluation (measured:
# 1.3 ms vs 0.13 ms at load 5), which would inflate the baseline and every ratio against it.
BLAS_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
_METHODS = (("ipopt", "ipopt"), ("nlopt:LD_SLSQP", "nlopt_slsqp"), ("nlopt:LD_LBFGS", "nlopt_lbfgs"),
            ("scipy:SLSQP-fd", "scipy_slsqp_fd"))
_EXACT = ("ipopt", "nlopt:LD_SLSQP", "nlopt:LD_LBFGS")


# -- items 2 and 4: repeated runs of the existing benchmarks ---------------------------------------------
def _spread(values) -> dict:
    v = [float(x) for x in values]
    return {"median": float(np.median(v)), "min": min(v), "max": max(v), "values": v}


def optimizer_item(*, quick: bool = False, repeats: int | None = None) -> dict:
    """``run_optimizer_benchmark`` ``repeats`` times (default 5; quick: 2 runs of 3 starts, model 9 kept).

    The ratio is median(scipy FD time) / median time of the fastest exact-derivative method (IPOPT, NLopt
    SLSQP, NLopt LBFGS) whose success rate is at least the baseline's, cold (compile included); its spread is
    the min/max of the per-run ratios. ``speedup_warm`` uses that method's warm time (functions compiled).
    """
    from .optimizer import run_optimizer_benchmark

    repeats = repeats or (2 if quick else 5)
    starts = 3 if quick else 20
    runs = [run_optimizer_benchmark(starts=starts, quick=False) for _ in range(repeats)]
    methods = {}
    for key, _ in _METHODS:
        rs = [r["methods"][key] for r in runs]
        methods[key] = {
            "time": timing_summary([m["time_s"] for m in rs]),
            "solve_time": timing_summary([m.get("solve_time_s", m["time_s"]) for m in rs]),
            "warm_time": timing_summary([m.get("warm_time_s", m["time_s"]) for m in rs]),
            "success_rate": rs[0]["success_rate"],
            "successes": [m["successes"] for m in rs],
            "success_rate_constant": len({m["successes"] for m in rs}) == 1,
            "best": min(m["best"] for m in rs),
            "evaluations": rs[0]["evaluations"],
            "derivatives": rs[0]["derivatives"],
        }
    base = methods["scipy:SLSQP-fd"]["time"]["median_s"]
    rate = methods["scipy:SLSQP-fd"]["success_rate"]
    eligible = [k for k in _EXACT if methods[k]["success_rate"] >= rate] or list(_EXACT)
    best_key = min(eligible, key=lambda k: methods[k]["time"]["median_s"])
    fastest = methods[best_key]["time"]["median_s"]
    fastest_warm = methods[best_key]["warm_time"]["median_s"]
    m9 = [r["model9"] for r in runs]
    return {
        "problem": runs[0]["problem"], "starts": starts, "repeats": repeats, "seed": runs[0]["seed"],
        "target_gdop": runs[0]["target_gdop"], "success_tol": runs[0]["success_tol"],
        "versions": runs[0]["versions"], "methods": methods,
        "optimizer_speedup_vs_scipy_fd": base / fastest,
        "speedup_per_run": _spread([r["optimizer_speedup_vs_scipy_fd"] for r in runs]),
        "speedup_warm": base / fastest_warm,
        "fastest": best_key,
        "model9": {"problem": m9[0]["problem"], "solver": m9[0]["solver"],
                   "time": timing_summary([m["time_s"] for m in m9]),
                   "successes": m9[0]["successes"], "certified": all(m["certified"] for m in m9)},
        "target_speedup": 20.0,
        "runs": runs,
    }


def optimizer_probe(*, quick: bool = False) -> None:
    from .optimizer import run_optimizer_benchmark

    run_optimizer_benchmark(starts=3, quick=False)


_MC_KEYS = ("mc_speedup_vs_loop", "mc_over_floor", "mc_rate_n12", "mc_rate_n96", "mc_speedup_vs_loop_n96",
            "mc_over_floor_n96")


def mc_item(*, quick: bool = False, repeats: int | None = None) -> dict:
    """``run_mc_benchmark`` ``repeats`` times (default 3, quick 2): medians and min/max of its figures.

    Each run's times are already the best of several interleaved repetitions (see its docstring).
    """
    from .sensitivity import run_mc_benchmark

    repeats = repeats or (2 if quick else 3)
    runs = [run_mc_benchmark(quick=quick) for _ in range(repeats)]
    out = {"repeats": repeats, "quick": bool(quick), "unit": runs[0]["unit"], "model": runs[0]["model"]}
    for k in _MC_KEYS:
        s = _spread([r[k] for r in runs])
        out[k] = s["median"]
        out[k + "_spread"] = s
    for n in ("12", "96"):
        for k in ("loop_rate", "floor_rate", "vectorised_rate"):
            out[f"{k}_n{n}"] = float(np.median([r["layouts"][n][k] for r in runs]))
    out["targets"] = runs[0]["targets"]
    out["runs"] = runs
    return out


def mc_probe(*, quick: bool = False) -> None:
    from .sensitivity import run_mc_benchmark

    run_mc_benchmark(quick=True)


_TARGETS = {
    "indices": ("layout_opt.benchmarks.indices:run_index_benchmark", "layout_opt.benchmarks.indices:memory_probe"),
    "optimizer": ("layout_opt.benchmarks.runner:optimizer_item", "layout_opt.benchmarks.runner:optimizer_probe"),
    "sweep": ("layout_opt.benchmarks.sweep:run_sweep_benchmark", "layout_opt.benchmarks.sweep:memory_probe"),
    "mc": ("layout_opt.benchmarks.runner:mc_item", "layout_opt.benchmarks.runner:mc_probe"),
    "redundancy": ("layout_opt.benchmarks.redundancy:run_redundancy_benchmark",
                   "layout_opt.benchmarks.redundancy:memory_probe"),
    "default_solver": ("layout_opt.benchmarks.default_solver:run_default_solver_benchmark",
                       "layout_opt.benchmarks.default_solver:memory_probe"),
    "scale": ("layout_opt.benchmarks.scale:run_scale_benchmark", "layout_opt.benchmarks.scale:memory_probe"),
    "startup": ("layout_opt.benchmarks.startup:run_startup_benchmark", "layout_opt.benchmarks.startup:memory_probe"),
}


# -- the machine ---------------------------------------------------------------------------------------------
def _cpu_model() -> str | None:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def _mem_total_gib() -> float | None:
    try:
        with open("/proc/meminfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) / 1024.0**2
    except OSError:
        pass
    return None


def _versions() -> dict[str, str | None]:
    from importlib.metadata import PackageNotFoundError, version

    out: dict[str, str | None] = {}
    for pkg in ("layout-opt", "numpy", "scipy", "casadi", "nlopt", "cvxpy", "pydantic", "matplotlib"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


def load_average() -> list[float] | None:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return None


def machine_info() -> dict:
    """Cores, CPU model, memory, OS, Python and library versions, BLAS thread settings."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        usable = os.cpu_count()
    return {
        "cpu_model": _cpu_model(),
        "cores_logical": os.cpu_count(),
        "cores_usable": usable,
        "memory_gib": _mem_total_gib(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "versions": _versions(),
        "thread_env_of_parent": {k: os.environ.get(k) for k in BLAS_THREAD_VARS},
    }


# -- figures -------------------------------------------------------------------------------------------------
def _index_figures(r: dict) -> dict:
    out: dict = {"index_all_agree": r["all_agree"]}
    for m in MODELS_TIMED:
        for meth in ("casadi", "numpy", "fd"):
            for n in SIZES:
                t = r["timings"][m][meth].get(str(n))
                out[f"index_calls_per_s_{meth}_m{m}_n{n}"] = None if t is None else t["calls_per_s"]
            out[f"index_scaling_exponent_{meth}_m{m}"] = r["scaling_exponent"][m].get(meth)
        for n in SIZES:
            out[f"index_speedup_numpy_vs_fd_m{m}_n{n}"] = r["speedup_numpy_vs_fd"][m].get(str(n))
            out[f"index_speedup_casadi_vs_fd_m{m}_n{n}"] = r["speedup_casadi_vs_fd"][m].get(str(n))
    return out


def _optimizer_figures(r: dict) -> dict:
    out = {"optimizer_speedup_vs_scipy_fd": r["optimizer_speedup_vs_scipy_fd"],
           "optimizer_speedup_vs_scipy_fd_min": r["speedup_per_run"]["min"],
           "optimizer_speedup_vs_scipy_fd_max": r["speedup_per_run"]["max"],
           "optimizer_speedup_vs_scipy_fd_warm": r["speedup_warm"],
           "optimizer_starts": r["starts"]}
    for key, short in _METHODS:
        m = r["methods"][key]
        out[f"optimizer_time_s_{short}"] = m["time"]["median_s"]
        out[f"optimizer_success_rate_{short}"] = m["success_rate"]
    out["optimizer_model9_time_s"] = r["model9"]["time"]["median_s"]
    out["optimizer_model9_certified"] = r["model9"]["certified"]
    return out


def _sweep_figures(r: dict) -> dict:
    return {k: r[k] for k in ("sweep_source", "sweep_time_s_1_worker", "sweep_time_s_2_workers",
                              "sweep_speedup_2_workers", "sweep_parallel_efficiency")} | {
        "sweep_problems": r.get("problems")}


def _mc_figures(r: dict) -> dict:
    out = {k: r[k] for k in _MC_KEYS}
    out["mc_loop_rate_n12"] = r["loop_rate_n12"]
    out["mc_floor_rate_n12"] = r["floor_rate_n12"]
    return out


_REDUNDANCY_KEYS = ("redundancy_speedup_vs_rank_loop", "redundancy_report_s_n24", "redundancy_report_s_n96")


def _redundancy_figures(r: dict) -> dict:
    return {k: r[k] for k in _REDUNDANCY_KEYS} | {"redundancy_agree": r["agree"],
                                                   "redundancy_patterns": r["patterns"]}


def _default_solver_names() -> list[str]:
    from .default_solver import FIGURE_KEYS

    names = []
    for key in FIGURE_KEYS.values():
        names += [key, key + "_same_success"]
    return names + ["optimizer_default_solver", "optimizer_default_solver_n96"]


def _default_solver_figures(r: dict) -> dict:
    """The default path's ratios (item 7) and the solver ``auto`` chose for each case."""
    out = {k: r[k] for k in _default_solver_names() if k in r}
    for case, suffix in (("n12", ""), ("n96", "_n96")):
        if case in r["cases"]:
            out["optimizer_default_solver" + suffix] = r["cases"][case]["default"]["solver"]
    return out



_SCALE_KEYS = ("scale_solve_s_n384", "scale_certified_n384", "scale_solver_n384", "scale_compile_s_n384")
_INDEX_GRAD_KEYS = tuple(f"index_grad_{k}_n768_m{m}" for m in ("6", "12") for k in (
    "calls_per_s_optimizer", "calls_per_s_numpy", "calls_per_s_sx", "optimizer_vs_numpy", "optimizer_vs_sx"))


def _scale_figures(r: dict) -> dict:
    s = r["solve_n384"]
    out = {"scale_solve_s_n384": s["time_s"], "scale_certified_n384": s["certified"],
           "scale_solver_n384": s["solver"], "scale_compile_s_n384": s["compile_s"]}
    per = r["index_grad_n768"]["per_model"]
    for m in ("6", "12"):
        d = per.get(m)
        for k in ("optimizer", "numpy", "sx"):
            out[f"index_grad_calls_per_s_{k}_n768_m{m}"] = None if d is None else d[k]["calls_per_s"]
        out[f"index_grad_optimizer_vs_numpy_n768_m{m}"] = None if d is None else d["optimizer_vs_numpy"]
        out[f"index_grad_optimizer_vs_sx_n768_m{m}"] = None if d is None else d["optimizer_vs_sx"]
    return out


_STARTUP_KEYS = ("cli_startup_s", "cli_cpu_s_help", "cli_cpu_s_evaluate", "sweep_small12_inline_s",
                 "sweep_small12_2_workers_s", "sweep_small12_auto_s", "sweep_small12_auto_choice")


def _startup_figures(r: dict) -> dict:
    sw = r["sweep_choice"]
    return {"cli_startup_s": r["cli_startup_s"], "cli_cpu_s_help": r["cpu_s_help"],
            "cli_cpu_s_evaluate": r["cpu_s_evaluate"], "sweep_small12_inline_s": sw["time_s_inline"],
            "sweep_small12_2_workers_s": sw["time_s_2_workers"], "sweep_small12_auto_s": sw["time_s_auto"],
            "sweep_small12_auto_choice": sw["auto_choice"]}


_FIGURES = {"indices": _index_figures, "optimizer": _optimizer_figures, "sweep": _sweep_figures,
            "mc": _mc_figures, "redundancy": _redundancy_figures,
            "default_solver": _default_solver_figures, "scale": _scale_figures,
            "startup": _startup_figures}


# -- item 10: the Monte-Carlo (SAA) sensitivity objective against the analytic one (issue 14 item 4) --------
def _saa_figures(r: dict) -> dict:
    from .saa import FIGURE_KEYS

    return {k: r[k] for k in FIGURE_KEYS}


def _saa_figure_names() -> list[str]:
    from .saa import FIGURE_KEYS

    return list(FIGURE_KEYS)


def _saa_lines(d: dict) -> list[str]:
    """Item 10 of the table."""
    item = d["items"].get("saa")
    if not item:
        return []
    c = item["check"]
    return ["", f"10. SAA sensitivity objective ({item['problem']}; {item['starts']} starts, best of "
                f"{item['repeats']}): saa {_fmt(d['saa_time_s'])} s vs analytic {_fmt(d['saa_analytic_time_s'])} s "
                f"= {_fmt(d['saa_time_ratio_vs_analytic'])}x (target <= 3), solver errors {d['saa_solver_errors']}, "
                f"K = {d['saa_samples']} draws (expected relative SE {_fmt(d['saa_expected_rel_se'])})",
            f"    {c['samples']}-draw Monte-Carlo check: saa design {_fmt(c['saa_score'], '.5g')} +- "
            f"{_fmt(c['saa_score_se'])}, analytic design {_fmt(c['analytic_score'], '.5g')} +- "
            f"{_fmt(c['analytic_score_se'])} m^2/s^4 ({_fmt(d['saa_check_excess_in_se'], '.2f')} SE): within one SE "
            f"{_fmt(d['saa_design_mc_check'])}; RMS p''+g {_fmt(c['saa_rms_linear'], '.4g')} vs "
            f"{_fmt(c['analytic_rms_linear'], '.4g')} m/s^2, w' {_fmt(c['saa_rms_angular'], '.4g')} vs "
            f"{_fmt(c['analytic_rms_angular'], '.4g')} rad/s^2"]


ITEMS = ITEMS + ("saa",)
_TARGETS["saa"] = ("layout_opt.benchmarks.saa:run_saa_benchmark", "layout_opt.benchmarks.saa:memory_probe")
_FIGURES["saa"] = _saa_figures
# -- end of item 10 ------------------------------------------------------------------------------------------


def _memory_figures(item: str, mem: dict) -> dict:
    return {f"memory_rss_peak_mib_{item}": mem["rss_peak_mib"], f"memory_rss_item_mib_{item}": mem["rss_item_mib"],
            f"memory_children_rss_peak_mib_{item}": mem["children_rss_peak_mib"],
            f"memory_tracemalloc_peak_mib_{item}": mem["tracemalloc_peak_mib"],
            f"wall_s_{item}": None}


def figure_names() -> list[str]:
    """Every top-level figure name (stable; the keys a later version compares with)."""
    names = ["schema", "quick", "created_utc", "wall_s", "load_average_start", "load_average_end", "child_env"]
    fake_idx = {"all_agree": True, "timings": {m: {k: {} for k in ("casadi", "numpy", "fd")} for m in MODELS_TIMED},
                "scaling_exponent": {m: {} for m in MODELS_TIMED},
                "speedup_numpy_vs_fd": {m: {} for m in MODELS_TIMED},
                "speedup_casadi_vs_fd": {m: {} for m in MODELS_TIMED}}
    names += list(_index_figures(fake_idx))
    names += ["optimizer_speedup_vs_scipy_fd", "optimizer_speedup_vs_scipy_fd_min",
              "optimizer_speedup_vs_scipy_fd_max", "optimizer_speedup_vs_scipy_fd_warm", "optimizer_starts"]
    for _, short in _METHODS:
        names += [f"optimizer_time_s_{short}", f"optimizer_success_rate_{short}"]
    names += ["optimizer_model9_time_s", "optimizer_model9_certified"]
    names += ["sweep_source", "sweep_time_s_1_worker", "sweep_time_s_2_workers", "sweep_speedup_2_workers",
              "sweep_parallel_efficiency", "sweep_problems"]
    names += list(_MC_KEYS) + ["mc_loop_rate_n12", "mc_floor_rate_n12"]
    names += list(_REDUNDANCY_KEYS) + ["redundancy_agree", "redundancy_patterns"]
    names += _default_solver_names()
    names += list(_SCALE_KEYS) + list(_INDEX_GRAD_KEYS) + list(_STARTUP_KEYS)
    names += _saa_figure_names()
    for item in ITEMS:
        names += list(_memory_figures(item, {"rss_peak_mib": 0, "rss_item_mib": 0, "children_rss_peak_mib": 0,
                                             "tracemalloc_peak_mib": 0}))
    return names


# -- the run -------------------------------------------------------------------------------------------------
def run_bench(*, quick: bool = False, settings: dict[str, dict] | None = None,
              progress: Callable[[str], None] | None = None) -> dict:
    """Run every item in its own process; return the bench object (module docstring).

    Parameters
    ----------
    quick : bool
        Every item's quick setting (same keys, ``"quick": true``; fewer repeats, smaller sweep).
    settings : dict, optional
        Extra keyword arguments per item name (e.g. the test suite's even smaller setting).
    progress : callable, optional
        ``progress(message)`` before each item (the CLI prints it on stderr).
    """
    settings = settings or {}
    unknown = set(settings) - set(ITEMS)
    if unknown:
        raise ValueError(f"unknown benchmark items {sorted(unknown)}; expected some of {list(ITEMS)}")
    t_start = time.perf_counter()
    out: dict = {"schema": SCHEMA, "quick": bool(quick),
                 "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                 "load_average_start": load_average(), "machine": machine_info(),
                 "command": "layout-opt bench" + (" --quick" if quick else "")}
    child_env = {k: os.environ.get(k, "1") for k in BLAS_THREAD_VARS}
    out["child_env"] = child_env
    items: dict = {}
    figures: dict = {}
    for item in ITEMS:
        if progress:
            progress(f"{item} ...")
        target, probe = _TARGETS[item]
        kw = {"quick": quick, **settings.get(item, {})}
        la0 = load_average()
        res = run_isolated(target, kwargs=kw, probe=probe, probe_kwargs={"quick": quick}, env=child_env)
        items[item] = res["result"] | {"memory": res["memory"], "wall_s": res["wall_s"],
                                       "load_average_start": la0, "load_average_end": load_average()}
        figures |= _FIGURES[item](res["result"])
        figures |= _memory_figures(item, res["memory"])
        figures[f"wall_s_{item}"] = res["wall_s"]
    out["wall_s"] = time.perf_counter() - t_start
    out["load_average_end"] = load_average()
    out |= figures
    out["items"] = items
    out["notes"] = _notes(out)
    return out


def _notes(d: dict) -> list[str]:
    notes = [
        "timings are wall clock on the machine described under 'machine'; compare ratios, not absolute "
        "times, across machines",
        "load_average_* are os.getloadavg() (1, 5, 15 min) before and after: other processes may have shared "
        "the cores during the run",
        "memory_rss_* are ru_maxrss of a fresh process per item (baseline: interpreter + numpy, scipy, casadi, "
        "nlopt); memory_tracemalloc_peak_mib_* are Python/numpy allocations of each item's smaller probe run "
        "(C++ heaps of CasADi/IPOPT/NLopt not included); memory_children_* are the sweep's worker processes",
        "every item ran with " + ", ".join(f"{k}={v}" for k, v in d["child_env"].items())
        + " (single-threaded BLAS per process unless set otherwise: a multi-threaded OpenBLAS competing with "
        "other processes slowed scipy's SLSQP ~10x on this machine)",
    ]
    if d.get("sweep_source", "").startswith("fallback"):
        notes.append("sweep: the shipped layout_opt.sweep/design card was not used ("
                     + str(d["items"]["sweep"].get("fallback_reason")) + "); the equivalent run of "
                     "layout_opt.benchmarks.sweep was timed instead")
    return notes


# -- rendering -----------------------------------------------------------------------------------------------
def _fmt(x, spec: str = ".3g") -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return format(x, spec)
    return str(x)


def _ts(t: dict, scale: float = 1.0, unit: str = "s") -> str:
    return (f"{t['median_s'] * scale:.3g} {unit} [{t['min_s'] * scale:.3g}-{t['max_s'] * scale:.3g}]")


def render_table(d: dict) -> str:
    """The human-readable summary (medians with [min-max] over the repeats)."""
    m = d["machine"]
    lines = [f"layout-opt bench{' --quick' if d['quick'] else ''}  ({d['created_utc']}, {d['wall_s']:.0f} s)",
             f"machine: {m['cpu_model']}, {m['cores_usable']} usable cores, {_fmt(m['memory_gib'], '.1f')} GiB, "
             f"Python {m['python']}, numpy {m['versions']['numpy']}, casadi {m['versions']['casadi']}, "
             f"nlopt {m['versions']['nlopt']}, scipy {m['versions']['scipy']}",
             f"load average (1/5/15 min): start {d['load_average_start']}, end {d['load_average_end']}", ""]
    idx = d["items"]["indices"]
    lines.append(f"1. index evaluation: GDOP^2 + gradient, calls/s (median of {idx['repeats']} batches; "
                 f"values and gradients agree: {_fmt(idx['all_agree'])})")
    for model in MODELS_TIMED:
        lines.append(f"   model {model:>2}   " + "".join(f"{'N=' + str(n):>12}" for n in SIZES) + "   exponent")
        for meth in ("casadi", "numpy", "fd"):
            row = "".join(f"{_fmt(d.get(f'index_calls_per_s_{meth}_m{model}_n{n}'), '.3g'):>12}" for n in SIZES)
            lines.append(f"   {meth:<10}{row}   {_fmt(d[f'index_scaling_exponent_{meth}_m{model}'], '.2f'):>8}")
        row = "".join(f"{_fmt(d.get(f'index_speedup_numpy_vs_fd_m{model}_n{n}'), '.3g'):>12}" for n in SIZES)
        lines.append(f"   {'numpy/fd x':<10}{row}")
        cells = [t for meth in idx["timings"][model].values() for t in meth.values()]
        worst = max((t["max_s"] - t["min_s"]) / t["median_s"] for t in cells)
        lines.append(f"   {'':<10}(spread: (max-min)/median of a cell <= {worst:.0%})")
    lines.append("   (exponent: slope of log time per call vs log N; fd = scipy approx_fprime on the numpy value)")
    lines.append("")
    opt = d["items"]["optimizer"]
    lines.append(f"2. optimiser, {opt['problem']}, {opt['starts']} starts, {opt['repeats']} runs "
                 f"(time incl. CasADi compile; median [min-max]):")
    for key, _ in _METHODS:
        mm = opt["methods"][key]
        lines.append(f"   {key:<16} {_ts(mm['time']):<34} success {mm['success_rate']:.0%} "
                     f"({mm['derivatives']})")
    lines.append(f"   optimizer_speedup_vs_scipy_fd = {d['optimizer_speedup_vs_scipy_fd']:.3g} "
                 f"[{d['optimizer_speedup_vs_scipy_fd_min']:.3g}-{d['optimizer_speedup_vs_scipy_fd_max']:.3g}] "
                 f"(target {opt['target_speedup']:g}; warm, functions compiled: "
                 f"{d['optimizer_speedup_vs_scipy_fd_warm']:.3g})")
    lines.append(f"   model 9 ({opt['model9']['problem']}, ipopt): {_ts(opt['model9']['time'])}, "
                 f"certified {_fmt(opt['model9']['certified'])}")
    lines.append("")
    sw = d["items"]["sweep"]
    lines.append(f"3. sweep ({d['sweep_source']}; {_fmt(sw.get('problems'))} problems, "
                 f"{_fmt(sw.get('starts_per_problem'))} starts each, {sw['repeats']} runs):")
    lines.append(f"   1 worker  {_ts(sw['time_1_worker'])}")
    lines.append(f"   2 workers {_ts(sw['time_2_workers'])}")
    lines.append(f"   problems' own times summed: {sw['sum_task_time_s_1_worker']:.3g} s with 1 worker, "
                 f"{sw['sum_task_time_s_2_workers']:.3g} s with 2 (longer = the workers shared cores)")
    lines.append(f"   speedup {d['sweep_speedup_2_workers']:.3g}, parallel efficiency "
                 f"{d['sweep_parallel_efficiency']:.3g} (target: whole sweep < {sw['target_s']:g} s on 2 cores)")
    lines.append("")
    mc = d["items"]["mc"]
    lines.append(f"4. Monte-Carlo sensitivity (model {mc['model']}, {mc['unit']}; median of {mc['repeats']} runs):")
    for n in ("12", "96"):
        sfx = "" if n == "12" else "_n96"
        lines.append(f"   N={n:<3} vectorised {mc[f'vectorised_rate_n{n}']:.3g}/s, loop {mc[f'loop_rate_n{n}']:.3g}/s, "
                     f"floor {mc[f'floor_rate_n{n}']:.3g}/s: speedup vs loop {mc['mc_speedup_vs_loop' + sfx]:.3g} "
                     f"(target {mc['targets']['speedup_vs_loop']:g}), over floor {mc['mc_over_floor' + sfx]:.3g} "
                     f"(target <= {mc['targets']['over_floor']:g})")
    lines.append("")
    lines.append("5. memory per item (fresh process each): peak RSS / above baseline / workers' peak RSS / "
                 "tracemalloc peak of the probe [MiB]; wall time; 1-min load before -> after")
    for item in ITEMS:
        la = [d["items"][item].get(k) for k in ("load_average_start", "load_average_end")]
        la_txt = " -> ".join("-" if v is None else f"{v[0]:.2f}" for v in la)
        lines.append(f"   {item:<10} {_fmt(d[f'memory_rss_peak_mib_{item}'], '.0f'):>6} "
                     f"{_fmt(d[f'memory_rss_item_mib_{item}'], '.0f'):>6} "
                     f"{_fmt(d[f'memory_children_rss_peak_mib_{item}'], '.0f'):>6} "
                     f"{_fmt(d[f'memory_tracemalloc_peak_mib_{item}'], '.3g'):>8}   "
                     f"{d[f'wall_s_{item}']:>6.1f} s   {la_txt}")
    lines.append("")
    red = d["items"]["redundancy"]
    lines.append(f"6. failure analysis, {red['layout']} (N = {red['n']}, model {red['model']}), {red['patterns']} "
                 f"patterns over {red['ks']} k (CPU time; agree: {_fmt(red['agree'])}):")
    lines.append(f"   batched {red['batched_us_per_pattern']:.3g} us/pattern, rank loop "
                 f"{red['loop_us_per_pattern']:.3g} us/pattern: redundancy_speedup_vs_rank_loop = "
                 f"{_fmt(d['redundancy_speedup_vs_rank_loop'])} (target {red['targets']['speedup_vs_rank_loop']:g})")
    lines.append(f"   full report (layout-opt redundancy): N = 24 {_fmt(d['redundancy_report_s_n24'])} s, "
                 f"N = 96 {_fmt(d['redundancy_report_s_n96'])} s (target < {red['targets']['report_s_n96']:g} s)")
    lines += _default_solver_lines(d)
    lines.append("")
    sc = d["items"]["scale"]
    sv = sc["solve_n384"]
    lines.append(f"8. scale: {sv['problem']} (N = {sv['n']}, model {sv['model']}), {sv['starts']} starts, "
                 f"{sv['solver']}, cold: {_fmt(d['scale_solve_s_n384'])} s "
                 f"(compile {_fmt(d['scale_compile_s_n384'])} s, mapped build {_fmt(sv['mapped_build'])}), "
                 f"certified {_fmt(d['scale_certified_n384'])} (target < 60 s)")
    ig = sc["index_grad_n768"]
    for m in ig["models"]:
        lines.append(f"   index + gradient N = {ig['n']}, model {m}, calls/s: optimiser path "
                     f"{_fmt(d[f'index_grad_calls_per_s_optimizer_n768_m{m}'])}, numpy path (plain chart) "
                     f"{_fmt(d[f'index_grad_calls_per_s_numpy_n768_m{m}'])}, previous SX build "
                     f"{_fmt(d[f'index_grad_calls_per_s_sx_n768_m{m}'])}: optimiser / numpy "
                     f"{_fmt(d[f'index_grad_optimizer_vs_numpy_n768_m{m}'])} (target >= 1), optimiser / SX "
                     f"{_fmt(d[f'index_grad_optimizer_vs_sx_n768_m{m}'])}")
    lines.append("")
    st = d["items"]["startup"]
    lines.append(f"9. start-up CPU (median of {st['repeats']}): layout-opt --help {_fmt(d['cli_cpu_s_help'])} s, "
                 f"evaluate {_fmt(d['cli_cpu_s_evaluate'])} s: cli_startup_s = {_fmt(d['cli_startup_s'])} "
                 f"(target < {st['target_cli_startup_s']:g} s)")
    sw = st["sweep_choice"]
    lines.append(f"   sweep of {sw['problems']} small problems ({sw['starts_per_problem']} starts): inline "
                 f"{_fmt(d['sweep_small12_inline_s'])} s, 2 workers {_fmt(d['sweep_small12_2_workers_s'])} s; "
                 f"auto chose {d['sweep_small12_auto_choice']} ({sw['auto_execution']})")
    lines += _saa_lines(d)
    return "\n".join(lines) + "\n"


def _default_solver_lines(d: dict) -> list[str]:
    """Item 7 of the table: the default path against the scipy finite-difference baseline."""
    item = d["items"].get("default_solver")
    if not item:
        return []
    lines = ["", f"7. default solver (optimize(problem), solver auto; cold: compile included; median of "
                 f"{item['repeats']} runs) vs scipy SLSQP + finite differences, same starts:"]
    for key, c in item["cases"].items():
        dd, b = c["default"], c["scipy:SLSQP-fd"]
        target = item["targets"].get(f"optimizer_default_speedup_vs_scipy_fd{'' if key == 'n12' else '_' + key}")
        lines.append(f"   {c['problem']} (N = {c['n']}, {c['starts']} starts): auto -> {dd['solver']} "
                     f"{dd['time_s']:.3g} s, success {dd['success_rate']:.0%}; scipy {b['time_s']:.3g} s, success "
                     f"{b['success_rate']:.0%}: {c['speedup']:.3g}x (target {_fmt(target, 'g')})")
    return lines


def render_markdown(d: dict) -> str:
    """bench.md: what was run, on what, and the table."""
    return ("# layout-opt bench\n\n"
            f"`{d['command']}` at {d['created_utc']} (Python {d['machine']['python']}, "
            f"{sys.platform}). Full figures in `bench.json` (schema `{d['schema']}`).\n\n"
            "```\n" + render_table(d) + "```\n\n" + "\n".join(f"- {n}" for n in d["notes"]) + "\n")
