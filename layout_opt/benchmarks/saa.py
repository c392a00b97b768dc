"""The Monte-Carlo (SAA) sensitivity objective against the analytic (first-order) one (issue 14 item 4).

The case: 12 single tangent axes on the a = 35 mm sphere, model 6, the paper's error sizes (1 mm,
0.01 rad, uniform), its 1 Hz sinusoid (100 steps) with standard gravity, ``starts`` starts of the
default solver from the same seed for both methods. Figures:

* ``saa_time_ratio_vs_analytic``: wall time of ``optimize`` (compile included) with method ``saa``
  over method ``analytic`` (target <= 3);
* ``saa_solver_errors``: starts of the SAA run that ended in ``solver_error`` (target 0);
* ``saa_design_mc_check``: the SAA design scores within one standard error of the analytic design or
  better under a plain Monte-Carlo of ``check_samples`` draws, the same draws for both
  (:func:`layout_opt.sensitivity.saa.design_check`); with the scores, their standard errors and the RMS of
  p'' + g [m/s^2] and w' [rad/s^2];
* ``saa_samples``: the sample size chosen from the pilot's standard error, and the expected relative
  standard error of the remainder mean.
"""

from __future__ import annotations

import math
import os
import time

__all__ = ["run_saa_benchmark", "saa_problem", "FIGURE_KEYS"]

FIGURE_KEYS = ("saa_time_ratio_vs_analytic", "saa_design_mc_check", "saa_solver_errors", "saa_samples",
               "saa_expected_rel_se", "saa_time_s", "saa_analytic_time_s", "saa_check_excess_in_se")


def saa_problem(method: str, *, saa_samples: int = 64, seed: int = 0):
    """The benchmark problem (module docstring) with the sensitivity objective of ``method``."""
    from ..config.problem import problem_from_mapping

    sens = {"model": "6", "position_error": 0.001, "axis_error": 0.01, "distribution": "uniform",
            "gravity": True, "seed": int(seed),
            "excitation": [{"sinusoid": {"frequency": 1.0, "linear_amplitude": [0.1, 0.5, 0.2],
                                         "angular_acceleration_amplitude": [10, 5, 5], "steps": 100}}],
            "objective": {"method": method, "saa_samples": int(saa_samples)}}
    spec = {"name": f"saa-bench-{method}", "n": 12, "size": 0.035, "mount": "sphere", "units": "single",
            "axes": "tangent", "model": "6", "objective": "sensitivity", "sensitivity": sens}
    return problem_from_mapping(spec, file="<saa benchmark>")[0]


def _setup(problem):
    from ..symbolic import sensitivity_setup_from_json

    return sensitivity_setup_from_json(problem.sensitivity)


def run_saa_benchmark(*, quick: bool = False, starts: int = 4, repeats: int | None = None,
                      check_samples: int | None = None, seed: int = 0) -> dict:
    """Time both objectives (best of ``repeats``, interleaved) and check the SAA design; JSON-able dict."""
    from ..optimize import optimize
    from ..sensitivity.objective import saa_plan
    from ..sensitivity.saa import design_check

    repeats = repeats or (1 if quick else 3)
    check_samples = int(check_samples or 4000)
    probs = {m: saa_problem(m, seed=seed) for m in ("analytic", "saa")}
    times = {m: math.inf for m in probs}
    results = {}
    for _ in range(repeats):
        for m, p in probs.items():
            t0 = time.perf_counter()
            res = optimize(p, starts=starts, seed=seed)
            times[m] = min(times[m], time.perf_counter() - t0)
            results[m] = res
    setup = _setup(probs["saa"])
    plan = saa_plan(12, 0.035, setup)
    chk = design_check(results["saa"].best_layout, results["analytic"].best_layout, setup,
                       samples=check_samples, seed=seed + 4000)
    statuses = {m: [s.status for s in r.starts] for m, r in results.items()}
    out = {
        "problem": "12 single tangent axes, sphere a = 35 mm, model 6, 1 mm / 0.01 rad uniform, 1 Hz sinusoid "
                   "x 100 steps, gravity",
        "quick": bool(quick), "starts": int(starts), "repeats": int(repeats), "seed": int(seed),
        "solver": {m: r.solver for m, r in results.items()},
        "statuses": statuses,
        "saa_time_s": times["saa"], "saa_analytic_time_s": times["analytic"],
        "saa_time_ratio_vs_analytic": times["saa"] / times["analytic"],
        "saa_solver_errors": sum(s == "solver_error" for s in statuses["saa"]),
        "saa_samples": plan.samples, "saa_expected_rel_se": plan.expected_rel_se,
        "saa_pilot": {"samples": plan.pilot, "remainder_sd": plan.remainder_sd, "first_order": plan.first_order,
                      "rel_se_target": plan.rel_se, "capped": plan.capped},
        "saa_design_mc_check": chk.passed,
        "saa_check_excess_in_se": chk.excess_in_se,
        "check": {"samples": check_samples, "seed": seed + 4000,
                  **{f"{name}_{k}": getattr(sc, k) for name, sc in (("saa", chk.candidate),
                                                                   ("analytic", chk.reference))
                     for k in ("score", "score_se", "rms_linear", "rms_angular")}},
        "targets": {"saa_time_ratio_vs_analytic": 3.0, "saa_solver_errors": 0, "saa_design_mc_check": True},
    }
    try:
        out["load_average_1min"] = os.getloadavg()[0]
    except OSError:  # pragma: no cover
        out["load_average_1min"] = None
    return out


def memory_probe(*, quick: bool = False) -> None:
    run_saa_benchmark(quick=True, starts=2, check_samples=500)
