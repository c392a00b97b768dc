"""The solver registry: one adapter signature, one result record, an honest status.

Every adapter is ``solve(compiled, x0, lb, ub, *, options, seed) -> LocalResult`` on a
:class:`layout_opt.symbolic.CompiledProblem` (objective with exact gradient and Hessian, constraints
c(theta) <= 0 with exact Jacobian). Only this module knows CasADi's ``lbg/ubg`` and NLopt's
in-place ``grad[:]``; a solver failure is a status with the solver's message, never an exception.
Unknown options are an error (:func:`check_options`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .results import LocalResult

__all__ = ["SOLVERS", "SolverInfo", "check_options", "get_solver", "solver_versions"]

FEAS_TOL = 1e-8  # largest c(theta) counted as feasible


@dataclass(frozen=True)
class SolverInfo:
    name: str
    solve: Callable[..., LocalResult]
    options: dict[str, type]  # allowed option names -> type
    defaults: dict[str, Any]
    constraints: bool  # supports inequality constraints
    description: str


# -- IPOPT through casadi.nlpsol ---------------------------------------------------------------------
_IPOPT_STATUS = {
    "Solve_Succeeded": "converged",
    "Solved_To_Acceptable_Level": "converged",
    "Maximum_Iterations_Exceeded": "max_iterations",
    "Maximum_CpuTime_Exceeded": "max_iterations",
    "Maximum_WallTime_Exceeded": "max_iterations",
    "Infeasible_Problem_Detected": "infeasible",
}

def _ipopt(compiled, x0, lb, ub, *, options: dict, seed: int) -> LocalResult:
    import casadi as ca

    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": int(options["max_iter"]), "ipopt.tol": float(options["tol"]),
            "ipopt.hessian_approximation": str(options["hessian"])}
    key = ("ipopt", tuple(sorted(opts.items())))
    solver = compiled.solvers.get(key)  # built once per compiled problem and option set
    if solver is None:
        solver = ca.nlpsol("ipopt_layout", "ipopt", compiled.nlp, opts)
        compiled.solvers[key] = solver
    t0 = time.perf_counter()
    kw = {"x0": x0, "lbx": lb, "ubx": ub}
    if compiled.n_cons:
        kw.update(lbg=-np.inf, ubg=0.0)
    try:
        sol = solver(**kw)
        stats = solver.stats()
    except RuntimeError as exc:  # an evaluation error inside IPOPT
        return LocalResult(tuple(x0), math.inf, "solver_error", f"IPOPT: {exc}".splitlines()[0], 0, 0,
                           time.perf_counter() - t0)
    msg = str(stats.get("return_status", "unknown"))
    status = _IPOPT_STATUS.get(msg, "solver_error")
    x = np.asarray(sol["x"], dtype=float).ravel()
    return LocalResult(tuple(float(v) for v in x), float(sol["f"]), status, f"IPOPT: {msg}",
                       int(stats.get("iter_count", 0)), int(stats.get("n_call_nlp_f", 0)),
                       time.perf_counter() - t0)


# -- NLopt through the compiled value+gradient functions ---------------------------------------------
_NLOPT_STATUS = {
    1: ("converged", "SUCCESS"),
    2: ("converged", "STOPVAL_REACHED"),
    3: ("converged", "FTOL_REACHED"),
    4: ("converged", "XTOL_REACHED"),
    5: ("max_iterations", "MAXEVAL_REACHED"),
    6: ("max_iterations", "MAXTIME_REACHED"),
    -1: ("solver_error", "FAILURE"),
    -2: ("solver_error", "INVALID_ARGS"),
    -3: ("solver_error", "OUT_OF_MEMORY"),
    -4: ("solver_error", "ROUNDOFF_LIMITED"),
    -5: ("solver_error", "FORCED_STOP"),
}


def _nlopt_factory(algorithm: str, *, local: bool = False):
    def solve(compiled, x0, lb, ub, *, options: dict, seed: int) -> LocalResult:
        import nlopt

        n = compiled.n_params
        nlopt.srand(int(seed))  # stochastic algorithms (ISRES, MLSL) draw from the run's seed only
        opt = nlopt.opt(getattr(nlopt, algorithm), n)
        opt.set_lower_bounds(np.asarray(lb, dtype=float))
        opt.set_upper_bounds(np.asarray(ub, dtype=float))
        counter: dict[str, Any] = {"f": 0, "x": np.asarray(x0, dtype=float)}

        def f(x, grad):
            counter["f"] += 1
            counter["x"] = np.array(x)  # NLopt's exceptions lose the point: keep the latest
            val, g = compiled.value_grad(x)
            if grad.size > 0:
                grad[:] = g
            return val if math.isfinite(val) else 1e300

        opt.set_min_objective(f)
        if compiled.n_cons:
            def c(result, x, grad):
                val, jac = compiled.constraints(x)
                result[:] = val
                if grad.size > 0:
                    grad[:] = jac

            opt.add_inequality_mconstraint(c, np.full(compiled.n_cons, 1e-10))
        if local:
            sub = nlopt.opt(getattr(nlopt, str(options["local"])), n)
            sub.set_xtol_rel(float(options["xtol_rel"]))
            sub.set_ftol_rel(float(options["ftol_rel"]))
            sub.set_maxeval(int(options["local_maxeval"]))
            opt.set_local_optimizer(sub)
        opt.set_xtol_rel(float(options["xtol_rel"]))
        opt.set_ftol_rel(float(options["ftol_rel"]))
        opt.set_maxeval(int(options["maxeval"]))
        if options.get("maxtime"):
            opt.set_maxtime(float(options["maxtime"]))
        if options.get("population"):
            opt.set_population(int(options["population"]))
        t0 = time.perf_counter()
        x = np.asarray(x0, dtype=float)
        try:
            x = opt.optimize(x)
            code = opt.last_optimize_result()
            status, msg = _NLOPT_STATUS.get(code, ("solver_error", f"code {code}"))
        except nlopt.RoundoffLimited:
            status, msg = "solver_error", "ROUNDOFF_LIMITED"
        except Exception as exc:  # noqa: BLE001 - nlopt.runtime_error and friends: a status, not a crash
            status, msg = "solver_error", f"{type(exc).__name__}: {exc}"
        if status == "solver_error":
            x = counter["x"]  # the last point evaluated (NLopt raised instead of returning one)
        fun = compiled.value(x)
        return LocalResult(tuple(float(v) for v in x), fun, status, f"NLopt {algorithm}: {msg}",
                           0, counter["f"], time.perf_counter() - t0)

    return solve


_NLOPT_OPTS = {"maxeval": int, "xtol_rel": float, "ftol_rel": float, "maxtime": float}
_NLOPT_DEFAULTS = {"maxeval": 3000, "xtol_rel": 1e-12, "ftol_rel": 1e-15, "maxtime": 0.0}


def _nlopt_info(alg: str, *, constraints: bool, local: str | None = None, **extra) -> SolverInfo:
    opts = dict(_NLOPT_OPTS)
    defaults = dict(_NLOPT_DEFAULTS)
    if local is not None:
        opts.update(local=str, local_maxeval=int)
        defaults.update(local=local, local_maxeval=1000)
    for k, v in extra.items():
        opts[k] = type(v)
        defaults[k] = v
    return SolverInfo(f"nlopt:{alg}", _nlopt_factory(alg, local=local is not None), opts, defaults,
                      constraints, f"NLopt {alg}" + (f" (local {local})" if local else ""))


SOLVERS: dict[str, SolverInfo] = {
    "ipopt": SolverInfo(
        "ipopt", _ipopt, {"max_iter": int, "tol": float, "hessian": str},
        {"max_iter": 500, "tol": 1e-10, "hessian": "exact"}, True,
        "IPOPT (CasADi nlpsol) with the exact Hessian",
    ),
    "nlopt:LD_SLSQP": _nlopt_info("LD_SLSQP", constraints=True),
    "nlopt:LD_MMA": _nlopt_info("LD_MMA", constraints=True),
    "nlopt:LD_CCSAQ": _nlopt_info("LD_CCSAQ", constraints=True),
    "nlopt:LD_LBFGS": _nlopt_info("LD_LBFGS", constraints=False),
    "nlopt:LN_COBYLA": _nlopt_info("LN_COBYLA", constraints=True),
    "nlopt:GN_ISRES": _nlopt_info("GN_ISRES", constraints=True, population=0),
    "nlopt:G_MLSL_LDS": _nlopt_info("G_MLSL_LDS", constraints=False, local="LD_LBFGS"),
    "nlopt:AUGLAG": _nlopt_info("AUGLAG", constraints=True, local="LD_LBFGS"),
}


def get_solver(name: str) -> SolverInfo:
    try:
        return SOLVERS[name]
    except KeyError:
        raise ValueError(f"unknown solver {name!r} (available: {', '.join(SOLVERS)})") from None


def check_options(name: str, options: dict[str, Any] | None, *, n_constraints: int = 0) -> dict[str, Any]:
    """The solver's options with defaults filled in; ValueError naming an unknown or bad option."""
    info = get_solver(name)
    out = dict(info.defaults)
    for key, value in (options or {}).items():
        if key not in info.options:
            raise ValueError(f"unknown option {key!r} for solver {name} (allowed: {', '.join(info.options)})")
        kind = info.options[key]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool):
            what = {int: "an integer", float: "a number", str: "a string"}[kind]
            raise ValueError(f"option {key!r} of solver {name} expects {what}, got {value!r}")
        out[key] = value
    if name == "ipopt" and out["hessian"] not in ("exact", "limited-memory"):
        raise ValueError(f"option 'hessian' of solver ipopt expects exact or limited-memory, got {out['hessian']!r}")
    if "local" in out:
        import nlopt

        if not out["local"].startswith("LD_") or not hasattr(nlopt, out["local"]):
            raise ValueError(f"option 'local' of solver {name} expects an NLopt LD_* algorithm, got {out['local']!r}")
    if n_constraints and not info.constraints:
        raise ValueError(f"solver {name} does not support inequality constraints (use ipopt, nlopt:LD_SLSQP, "
                         f"nlopt:LD_MMA, nlopt:LD_CCSAQ, nlopt:LN_COBYLA, nlopt:GN_ISRES or nlopt:AUGLAG)")
    return out


def solver_versions() -> dict[str, str]:
    import casadi
    import nlopt

    return {
        "casadi": str(casadi.__version__),
        "nlopt": str(nlopt.__version__),
        "numpy": str(np.__version__),
    }
