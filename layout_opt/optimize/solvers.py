"""The solver registry: the one door to the NLP solvers, one result record, an honest status.

Every optimisation of the package (optimize's starts, Pareto epsilon points, weighted passes and size
sweeps, the relaxation start study) calls ``get_solver(name).solve(compiled, x0, lb, ub, *, options,
seed, params)`` on a :class:`layout_opt.symbolic.CompiledProblem` (objective with exact gradient and
Hessian, constraints c(theta, p) <= 0 with exact Jacobian, parameters p: weights and bounds). This
module is the only one that calls ``casadi.nlpsol`` and ``nlopt.opt``; only it knows CasADi's
``p/lbg/ubg`` and NLopt's in-place ``grad[:]``. A solver failure is a status with the solver's message,
never an exception; unknown options are an error (:func:`check_options`).

What :meth:`SolverInfo.solve` adds to every adapter:

* **one status vocabulary** (:data:`layout_opt.optimize.results.STATUSES`), one table per solver here;
* **one feasibility rule**: an end point is feasible when c_i <= FEAS_TOL * scale_i for every row, each
  row against its own size (:class:`layout_opt.symbolic.ConstraintRow`: an index bound relative to
  max^2, a separation relative to the mount size, ...). The end point is clipped to the box and, when the
  solver reports a solution (converged, converged_inaccurate) that violates the rule by no more than a
  solver's own slack (IPOPT relaxes every bound by 1e-8 relative, then the box clip moves points again),
  projected back by a few least-norm Gauss-Newton steps (:func:`polish`); a point that stays infeasible
  has status ``infeasible`` and a message naming the row and the violation in that row's unit;
* **interrupts**: a SIGINT / SIGTERM during the solve stops it at the next iteration (IPOPT's iteration
  callback, NLopt's objective) and raises :class:`~layout_opt.optimize.interrupt.Interrupted` after it.

**The default, ``auto``** (:func:`auto_choice`, the one place the rule lives): the solver that is fast for the
problem at hand, chosen from the problem's shape alone:

* no constraint rows (the problem is unconstrained or bound-only on its chart): ``nlopt:LD_LBFGS``, a
  quasi-Newton method on the exact gradient (no QP, no Hessian to build);
* constraint rows (index caps, min_separation, keep-outs, board outlines, footprints): ``ipopt`` with the
  exact Hessian, which converges to the lowest stationary points on the committed board problems (SLSQP
  and MMA stall short of contacts there);
* constraint rows and more than :data:`AUTO_LARGE_PARAMS` chart coordinates: ``ipopt`` with
  ``hessian: limited-memory`` (the exact SX Hessian of the Lagrangian grows with the square of the
  coordinates and dominates time and memory there).

:func:`optimize <layout_opt.optimize.optimize>` applies the rule once per problem (the largest piece decides)
and records the request and the choice (``result.json``: ``solver.requested``, ``solver.name``,
``solver.reason``); ``get_solver("auto")`` applies it per compiled problem for the other drivers. Solver
options given without a solver name are IPOPT's, as they were when IPOPT was the default (e.g. ``solver:
{options: {hessian: limited-memory}}``): ``auto`` then picks ``ipopt`` with them, whatever the shape. An
explicitly named solver is used unchanged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from . import interrupt
from .results import SOLUTION_STATUSES, LocalResult

__all__ = ["SOLVERS", "AUTO", "AUTO_LARGE_PARAMS", "AutoChoice", "AUTO_SOLVER", "auto_choice",
           "SolverInfo", "FEAS_TOL", "POLISH_MAX", "STATIONARY_RTOL", "IPOPT_STATUS", "NLOPT_STATUS",
           "check_options", "get_solver", "solver_versions", "max_scaled_violation", "is_feasible",
           "violation_message", "polish", "is_stationary", "stationarity_tol"]

FEAS_TOL = 1e-7  # c_i <= FEAS_TOL * scale_i is feasible (scale_i: the row's own size, ConstraintRow)
POLISH_MAX = 1e-4  # end points violating the rule by at most this (scaled) are projected back (polish)
STATIONARY_RTOL = 1e-7  # |Riemannian gradient| <= STATIONARY_RTOL * (1 + |f|) is stationary


# -- the stationarity rule ---------------------------------------------------------------------------
def stationarity_tol(fval: float, rtol: float = STATIONARY_RTOL) -> float:
    """The largest gradient norm counted as stationary at objective value ``fval``: rtol (1 + |f|).

    f is the objective in its own (squared-index) units, so the rule is relative to the objective's size
    and still meaningful where f is near 0.
    """
    return float(rtol) * (1.0 + abs(float(fval)))


def is_stationary(grad_norm: float, fval: float, rtol: float = STATIONARY_RTOL) -> bool:
    """The one stationarity rule (optimize's report, verify's KKT check): |grad| <= rtol (1 + |f|)."""
    return bool(math.isfinite(grad_norm) and grad_norm <= stationarity_tol(fval, rtol))


# -- the feasibility rule --------------------------------------------------------------------------
def max_scaled_violation(compiled, theta: np.ndarray, params=None) -> tuple[float, int]:
    """(max_i c_i / scale_i, its row) at theta (0.0, -1 without constraints; rows without a bound skipped).

    A non-finite constraint value counts as an infinite violation.
    """
    if not compiled.n_cons:
        return 0.0, -1
    c, _ = compiled.constraints(np.asarray(theta, dtype=float), params)
    bounded = ~np.isneginf(c)
    with np.errstate(invalid="ignore"):
        v = np.where(bounded, c / compiled.row_scales(params), -np.inf)
    v = np.where(np.isnan(v), np.inf, v)
    i = int(np.argmax(v))
    return float(v[i]), i


def is_feasible(compiled, theta: np.ndarray, params=None, *, tol: float = FEAS_TOL) -> bool:
    """The one feasibility rule: c_i <= tol * scale_i for every constraint row."""
    return max_scaled_violation(compiled, theta, params)[0] <= tol


def violation_message(compiled, theta: np.ndarray, params=None) -> str:
    """The worst row's violation in its own unit, e.g. ``units 2 and 5 at least 0.01 m apart: 3e-10 m too
    close`` (empty when feasible to the rule)."""
    v, i = max_scaled_violation(compiled, theta, params)
    if v <= FEAS_TOL or i < 0:
        return ""
    c, _ = compiled.constraints(np.asarray(theta, dtype=float), params)
    row = compiled.rows[i]
    if not math.isfinite(c[i]):
        return f"{row.label}: not finite at the end point"
    return f"{row.violation_text(float(c[i]), compiled.params(params))} ({v / FEAS_TOL:.3g} x the tolerance)"


def polish(compiled, theta: np.ndarray, lb: np.ndarray, ub: np.ndarray, params=None, *,
           steps: int = 12) -> np.ndarray:
    """Project theta (in the box) onto the rule's feasible set by least-norm Gauss-Newton steps.

    Rows with c_i above the target -0.01 FEAS_TOL scale_i are moved onto it, dtheta = pinv(J_A) (t - c)_A,
    with the box coordinates a step would leave held at their bound; a few steps of size ~ the violation
    (1e-8) change the objective by the same order. Returns the projected point, or theta unchanged if
    the steps do not reach the rule.
    """
    x0 = np.clip(np.asarray(theta, dtype=float), lb, ub)
    if not compiled.n_cons:
        return x0
    target = -0.01 * FEAS_TOL * compiled.row_scales(params)
    x = x0.copy()
    held = np.zeros(x.size, dtype=bool)
    for _ in range(steps):
        c, jac = compiled.constraints(x, params)
        act = c > target
        if not np.any(act):
            break
        if not (np.all(np.isfinite(c[act])) and np.all(np.isfinite(jac[act]))):
            return x0
        a = jac[act][:, ~held]
        dx = np.zeros(x.size)
        dx[~held] = np.linalg.lstsq(a, target[act] - c[act], rcond=None)[0]
        xn = x + dx
        out = (xn < lb) | (xn > ub)
        held |= out
        x = np.clip(xn, lb, ub)
    return x if is_feasible(compiled, x, params) else x0


# -- registry record ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class SolverInfo:
    """One registered solver.

    ``adapter(compiled, x0, lb, ub, *, options, seed, params) -> LocalResult`` is the raw adapter (the
    solver's own end point and status); :meth:`solve` is the door every caller uses.
    """

    name: str
    adapter: Callable[..., LocalResult]
    options: dict[str, type]  # allowed option names -> type
    defaults: dict[str, Any]
    constraints: bool  # supports inequality constraints
    description: str

    def solve(self, compiled, x0, lb, ub, *, options: dict, seed: int = 0, params=None) -> LocalResult:
        """Solve from x0 in the box [lb, ub] with parameters ``params`` (None: the problem's defaults).

        Returns the end point clipped to the box and polished onto the constraints (module docstring),
        its objective (inf where the point is infeasible to the rule), and the status in the package's
        vocabulary; raises
        :class:`~layout_opt.optimize.interrupt.Interrupted` on SIGINT / SIGTERM.
        """
        p = compiled.params(params)
        lb = np.asarray(lb, dtype=float)
        ub = np.asarray(ub, dtype=float)
        interrupt.check()
        with interrupt.deferred():  # a stop signal is recorded, the solver polls it; raised on leaving
            raw = self.adapter(compiled, np.asarray(x0, dtype=float), lb, ub, options=options, seed=seed, params=p)
        x = np.clip(np.asarray(raw.x, dtype=float), lb, ub)
        status, message = raw.status, raw.message
        v, _ = max_scaled_violation(compiled, x, p)
        if FEAS_TOL < v <= POLISH_MAX and status in SOLUTION_STATUSES:  # a solution just outside: project it
            before = violation_message(compiled, x, p)
            y = polish(compiled, x, lb, ub, p)
            if is_feasible(compiled, y, p):
                x = y
                message += f"; end point projected onto the constraints (before: {before})"
        if not is_feasible(compiled, x, p):
            if status != "infeasible":
                status = "infeasible"
                message += f"; the end point is infeasible: {violation_message(compiled, x, p)}"
            fun = math.inf
        else:
            fun = compiled.value(x, p)
            if not math.isfinite(fun) and status in ("converged", "converged_inaccurate"):
                status, message = "solver_error", message + "; the objective is not finite at the end point"
        return replace(raw, x=tuple(float(v) for v in x), fun=fun, status=status, message=message)


# -- IPOPT through casadi.nlpsol ---------------------------------------------------------------------
# IPOPT's ApplicationReturnStatus (as CasADi's stats()["return_status"]) -> the package's vocabulary;
# any other string is a solver_error.
IPOPT_STATUS = {
    "Solve_Succeeded": "converged",
    "Solved_To_Acceptable_Level": "converged_inaccurate",  # acceptable_tol met, not tol
    "Feasible_Point_Found": "converged_inaccurate",  # square problems only: a feasible point, no optimality
    "Maximum_Iterations_Exceeded": "max_iterations",
    "Maximum_CpuTime_Exceeded": "max_iterations",
    "Maximum_WallTime_Exceeded": "max_iterations",
    "Infeasible_Problem_Detected": "infeasible",
    "User_Requested_Stop": "interrupted",  # the iteration callback saw a stop signal
    "Search_Direction_Becomes_Too_Small": "solver_error",
    "Diverging_Iterates": "solver_error",
    "Restoration_Failed": "solver_error",
    "Error_In_Step_Computation": "solver_error",
    "Not_Enough_Degrees_Of_Freedom": "solver_error",
    "Invalid_Problem_Definition": "solver_error",
    "Invalid_Option": "solver_error",
    "Invalid_Number_Detected": "solver_error",
    "Unrecoverable_Exception": "solver_error",
    "NonIpopt_Exception_Thrown": "solver_error",
    "Insufficient_Memory": "solver_error",
    "Internal_Error": "solver_error",
}

_IPOPT_EXTRA = {"bound_relax_factor": float, "constr_viol_tol": float}  # optional, IPOPT's defaults otherwise

_STOP_CALLBACK = None


def _stop_callback():
    """A casadi.Callback for nlpsol's ``iteration_callback``: returns 1 (IPOPT stops with
    User_Requested_Stop) once a stop signal was recorded (:func:`layout_opt.optimize.interrupt.requested`).
    It reads only f (every other input is declared empty), so a call costs microseconds; one instance
    serves every solver of the process."""
    global _STOP_CALLBACK
    if _STOP_CALLBACK is None:
        import casadi as ca

        class _Stop(ca.Callback):
            def __init__(self):
                ca.Callback.__init__(self)
                self.construct("stop_on_signal", {})

            def get_n_in(self):
                return ca.nlpsol_n_out()

            def get_n_out(self):
                return 1

            def get_name_in(self, i):
                return ca.nlpsol_out(i)

            def get_name_out(self, i):
                return "ret"

            def get_sparsity_in(self, i):
                return ca.Sparsity.dense(1, 1) if ca.nlpsol_out(i) == "f" else ca.Sparsity(0, 0)

            def eval(self, arg):
                return [1 if interrupt.requested() is not None else 0]

        _STOP_CALLBACK = _Stop()
    return _STOP_CALLBACK


def _ipopt(compiled, x0, lb, ub, *, options: dict, seed: int, params: np.ndarray) -> LocalResult:
    import casadi as ca

    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": int(options["max_iter"]), "ipopt.tol": float(options["tol"]),
            "ipopt.hessian_approximation": str(options["hessian"])}
    for k in _IPOPT_EXTRA:
        if k in options:
            opts[f"ipopt.{k}"] = float(options[k])
    key = ("ipopt", tuple(sorted(opts.items())))
    solver = compiled.solvers.get(key)  # built once per compiled problem and option set
    if solver is None:
        solver = ca.nlpsol("ipopt_layout", "ipopt", compiled.nlp, {**opts, "iteration_callback": _stop_callback()})
        compiled.solvers[key] = solver
    t0 = time.perf_counter()
    p, upper = compiled.nlp_upper(params)
    kw: dict[str, Any] = {"x0": x0, "lbx": lb, "ubx": ub}
    if compiled.n_p:
        kw["p"] = p
    if compiled.n_cons:
        kw.update(lbg=-np.inf, ubg=upper)
    try:
        sol = solver(**kw)
        stats = solver.stats()
    except RuntimeError as exc:  # an evaluation error inside IPOPT
        return LocalResult(tuple(x0), math.inf, "solver_error", f"IPOPT: {exc}".splitlines()[0], 0, 0,
                           time.perf_counter() - t0)
    msg = str(stats.get("return_status", "unknown"))
    status = IPOPT_STATUS.get(msg, "solver_error")
    x = np.asarray(sol["x"], dtype=float).ravel()
    return LocalResult(tuple(float(v) for v in x), float(sol["f"]), status, f"IPOPT: {msg}",
                       int(stats.get("iter_count", 0)), int(stats.get("n_call_nlp_f", 0)),
                       time.perf_counter() - t0)


# -- NLopt through the compiled value+gradient functions ---------------------------------------------
# nlopt result codes -> (the package's vocabulary, NLopt's name). ROUNDOFF_LIMITED: NLopt stopped because
# round-off prevented progress, usually at the optimum's precision: a solution, inaccurate, when the
# point is feasible and finite (SolverInfo.solve demotes it otherwise).
NLOPT_STATUS = {
    1: ("converged", "SUCCESS"),
    2: ("converged", "STOPVAL_REACHED"),
    3: ("converged", "FTOL_REACHED"),
    4: ("converged", "XTOL_REACHED"),
    5: ("max_iterations", "MAXEVAL_REACHED"),
    6: ("max_iterations", "MAXTIME_REACHED"),
    -1: ("solver_error", "FAILURE"),
    -2: ("solver_error", "INVALID_ARGS"),
    -3: ("solver_error", "OUT_OF_MEMORY"),
    -4: ("converged_inaccurate", "ROUNDOFF_LIMITED"),
    -5: ("interrupted", "FORCED_STOP"),
}


def _nlopt_factory(algorithm: str, *, local: bool = False):
    def solve(compiled, x0, lb, ub, *, options: dict, seed: int, params: np.ndarray) -> LocalResult:
        import nlopt

        n = compiled.n_params
        p, upper = compiled.bound_rows(params)
        free = np.isinf(upper)  # rows without a bound (a parametric bound +inf)
        nlopt.srand(int(seed))  # stochastic algorithms (ISRES, MLSL) draw from the run's seed only
        opt = nlopt.opt(getattr(nlopt, algorithm), n)
        opt.set_lower_bounds(np.asarray(lb, dtype=float))
        opt.set_upper_bounds(np.asarray(ub, dtype=float))
        seen: dict[str, Any] = {"f": 0, "x": np.asarray(x0, dtype=float)}

        def f(x, grad):
            if interrupt.requested() is not None:
                raise nlopt.ForcedStop
            seen["f"] += 1
            seen["x"] = np.array(x)  # NLopt's exceptions lose the point: keep the latest
            val, g = compiled.value_grad(x, p)
            if grad.size > 0:
                grad[:] = g
            return val if math.isfinite(val) else 1e300

        opt.set_min_objective(f)
        if compiled.n_cons:
            def c(result, x, grad):
                val, jac = compiled.cons(x, p)
                val = np.asarray(val, dtype=float).ravel()
                result[:] = np.where(free, -1.0, val)
                if grad.size > 0:
                    grad[:] = np.where(free[:, None], 0.0, np.asarray(jac, dtype=float).reshape(compiled.n_cons, -1))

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
        raised = False
        try:
            x = opt.optimize(x)
            code = opt.last_optimize_result()
        except nlopt.ForcedStop:
            code, raised = -5, True
        except nlopt.RoundoffLimited:
            code, raised = -4, True
        except Exception as exc:  # noqa: BLE001 - nlopt.runtime_error and friends: a status, not a crash
            code, raised = f"{type(exc).__name__}: {exc}", True
        status, msg = NLOPT_STATUS.get(code, ("solver_error", str(code))) if not isinstance(code, str) \
            else ("solver_error", code)
        if raised:  # NLopt raised instead of returning a point: the last one evaluated
            x = seen["x"]
        fun = compiled.value(x, p)
        return LocalResult(tuple(float(v) for v in x), fun, status, f"NLopt {algorithm}: {msg}",
                           0, seen["f"], time.perf_counter() - t0)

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
        "ipopt", _ipopt, {"max_iter": int, "tol": float, "hessian": str, **_IPOPT_EXTRA},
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


# -- the default: auto -------------------------------------------------------------------------------
AUTO = "auto"
# Chart coordinates above which a constrained problem gets IPOPT's limited-memory Hessian. Measured (1 start,
# a loaded 2-core machine): 48 dual units on the sphere with min_separation (288 coordinates, 1128 rows) take
# 40 s and 470 MB with the exact Hessian, 5.2 s and 95 MB with limited memory, the same value; below, on
# board-triaxial-32 (64 coordinates, 1120 rows), the exact Hessian reaches lower points (best of 4 starts
# 0.539317 against 0.540261) in less time.
AUTO_LARGE_PARAMS = 256


@dataclass(frozen=True)
class AutoChoice:
    """What ``auto`` picked: the solver's name, the options it sets (the solver's defaults otherwise) and why."""

    name: str
    options: dict[str, Any]
    reason: str

    @property
    def line(self) -> str:
        """The printed line: ``solver: auto -> nlopt:LD_LBFGS (bound-only chart)`` (the reason names the
        options auto sets, e.g. the limited-memory Hessian)."""
        return f"solver: auto -> {self.name} ({self.reason})"


def auto_choice(*, n_constraints: int, n_params: int, bounded: bool = True,
                options: dict[str, Any] | None = None) -> AutoChoice:
    """The ``auto`` rule (module docstring): the solver for a problem of this shape.

    Parameters
    ----------
    n_constraints : int
        Inequality constraint rows c(theta) <= 0 (box bounds on the chart are not rows).
    n_params : int
        Chart coordinates (the largest piece's, for a problem of several pieces).
    bounded : bool
        Whether the chart has finite box bounds (only the reason's wording depends on it).
    options : dict, optional
        Solver options given without a solver name: IPOPT's (module docstring), so the choice is ``ipopt``;
        the options the rule sets come first, the given ones override them.

    Returns
    -------
    AutoChoice
    """
    if n_constraints < 0 or n_params < 0:
        raise ValueError(f"expected counts >= 0, got n_constraints={n_constraints}, n_params={n_params}")
    if options:
        rule = auto_choice(n_constraints=n_constraints, n_params=n_params, bounded=bounded)
        given = ", ".join(f"{k} {v}" for k, v in options.items())
        if rule.name == "ipopt":
            return AutoChoice("ipopt", {**rule.options, **options},
                              f"{n_constraints} constraint rows, the options given: {given}")
        return AutoChoice("ipopt", dict(options), f"options given without a solver name are IPOPT's: {given}")
    if n_constraints == 0:
        return AutoChoice("nlopt:LD_LBFGS", {}, "bound-only chart" if bounded else "unconstrained chart")
    if n_params > AUTO_LARGE_PARAMS:
        return AutoChoice("ipopt", {"hessian": "limited-memory"},
                          f"{n_constraints} constraint rows, {n_params} chart coordinates > {AUTO_LARGE_PARAMS}: "
                          "limited-memory Hessian")
    return AutoChoice("ipopt", {}, f"{n_constraints} constraint rows: exact Hessian")


def _auto_adapter(compiled, x0, lb, ub, *, options: dict, seed: int, params: np.ndarray) -> LocalResult:
    """``auto`` on one compiled problem: the rule on its rows and coordinates, then that solver's adapter."""
    bounded = bool(np.any(np.isfinite(lb)) or np.any(np.isfinite(ub)))
    choice = auto_choice(n_constraints=compiled.n_cons, n_params=compiled.n_params, bounded=bounded,
                         options=options)
    opts = check_options(choice.name, choice.options)
    raw = SOLVERS[choice.name].adapter(compiled, x0, lb, ub, options=opts, seed=seed, params=params)
    return replace(raw, message=f"auto -> {choice.name}: {raw.message}")


AUTO_SOLVER = SolverInfo(AUTO, _auto_adapter, dict(SOLVERS["ipopt"].options), {}, True,
                         "the default: nlopt:LD_LBFGS without constraint rows, ipopt with them "
                         f"(limited-memory Hessian above {AUTO_LARGE_PARAMS} coordinates)")


def get_solver(name: str) -> SolverInfo:
    """The registered solver ``name``, or :data:`AUTO_SOLVER` for ``auto``; ValueError for an unknown name."""
    if name == AUTO:
        return AUTO_SOLVER
    try:
        return SOLVERS[name]
    except KeyError:
        raise ValueError(f"unknown solver {name!r} (available: {AUTO}, {', '.join(SOLVERS)})") from None


def check_options(name: str, options: dict[str, Any] | None, *, n_constraints: int = 0) -> dict[str, Any]:
    """The solver's options with defaults filled in; ValueError naming an unknown or bad option."""
    info = get_solver(name)
    out = dict(info.defaults)
    if name == AUTO:  # options without a solver name are IPOPT's (auto_choice): checked as such, kept as given
        if options:
            check_options("ipopt", options, n_constraints=n_constraints)
        return dict(options or {})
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
