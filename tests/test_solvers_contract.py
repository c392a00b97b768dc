"""Contract tests of the solver registry: every adapter, its status table, the Pareto path.

Reference problem: N = 6 single tangent-axis sensors on the sphere, model 6, objective GDOP. Its
optimum is the closed-form trace bound GDOP = sqrt(18 / N) = sqrt(3) (``layout_opt.model.lower_bounds``;
the paper's bound, attained for N = 12 by the paper's layout), attained here by the octahedron
+-a e_k with the axes of each opposite pair equal (e_y, e_z, e_x for the x, y, z pairs): then
sum u u^T = sum (r x u)(r x u)^T / a^2 = 2 I and sum u (r x u)^T = 0, so p''GDOP^2 = w'GDOP^2 = 9 / N.
Each adapter starts from that layout perturbed (a good start), which keeps every solve well under a
second.
"""

from __future__ import annotations

import math
import signal

import numpy as np
import pytest

from layout_opt.model import Layout, lower_bounds
from layout_opt.optimize import STATUSES, interrupt
from layout_opt.optimize.solvers import IPOPT_STATUS, NLOPT_STATUS, SOLVERS, check_options, get_solver
from layout_opt.pareto import _best_of, _Scalarised
from layout_opt.problem import DesignProblem
from layout_opt.symbolic import compile_problem

N = 6
SIZE = 0.02
BOUND = math.sqrt(18 / N)  # closed-form GDOP bound, attained (module docstring)
PROBLEM = DesignProblem(name="octahedron-6", n=N, size=SIZE, units="single", axes="tangent", model="6")
# local solvers reach the optimum to 1e-6 from a good start; the global / derivative-free ones are only
# required to return an honest status and a value no better than the bound within a short budget
LOCAL = ("ipopt", "nlopt:LD_SLSQP", "nlopt:LD_MMA", "nlopt:LD_CCSAQ", "nlopt:LD_LBFGS", "nlopt:AUGLAG",
         "nlopt:G_MLSL_LDS")
BUDGET = {"nlopt:LN_COBYLA": {"maxeval": 300}, "nlopt:GN_ISRES": {"maxeval": 600},
          "nlopt:G_MLSL_LDS": {"maxeval": 600}}


def _octahedron() -> Layout:
    e = np.eye(3)
    pos = SIZE * np.array([e[0], -e[0], e[1], -e[1], e[2], -e[2]])
    axes = np.array([e[1], e[1], e[2], e[2], e[0], e[0]])
    return Layout(name="octahedron-6", size=SIZE, positions=pos, axes=axes)


@pytest.fixture(scope="module")
def piece():
    return PROBLEM.subproblems()[0]


@pytest.fixture(scope="module")
def good_start(piece):
    theta = piece.param.from_layout(_octahedron())
    rng = np.random.default_rng(7)
    return piece.param.normalise(theta + 0.05 * rng.standard_normal(theta.size))


def test_the_reference_layout_attains_the_closed_form_bound(piece):
    compiled = PROBLEM.compile(piece)
    theta = piece.param.from_layout(_octahedron())
    assert lower_bounds(N).gdop == pytest.approx(BOUND, rel=1e-15)
    assert compiled.value(theta) == pytest.approx(BOUND**2, rel=1e-12)
    assert np.linalg.norm(compiled.value_grad(theta)[1]) < 1e-10


@pytest.mark.parametrize("name", list(SOLVERS))
def test_every_adapter_on_the_reference_problem(name, piece, good_start):
    info = get_solver(name)
    compiled = PROBLEM.compile(piece)
    lb, ub = piece.param.bounds()
    opts = check_options(name, BUDGET.get(name))
    res = info.solve(compiled, good_start, lb, ub, options=opts, seed=3)
    assert res.status in STATUSES and res.message
    x = np.asarray(res.x)
    assert x.shape == (compiled.n_params,) and np.all(x >= lb) and np.all(x <= ub)
    assert res.fun == pytest.approx(compiled.value(x), rel=1e-12)  # the value of the returned point
    assert math.sqrt(res.fun) >= BOUND - 1e-9  # nobody beats a lower bound
    again = info.solve(compiled, good_start, lb, ub, options=opts, seed=3)
    assert (again.x, again.status) == (res.x, res.status)  # deterministic
    if name in LOCAL:
        assert res.status in ("converged", "converged_inaccurate", "max_iterations")
        assert math.sqrt(res.fun) == pytest.approx(BOUND, abs=1e-6)


@pytest.mark.parametrize("name", [n for n, info in SOLVERS.items() if info.constraints and n in LOCAL])
def test_every_constrained_adapter_on_the_pareto_path(name, piece, good_start):
    """One compiled problem with weights and bounds as parameters: a weighted point, an epsilon point
    whose bound is not binding, and an epsilon point below the closed-form bound (infeasible: no layout
    has w'GDOP^2 < 9 / N). Answers: p''GDOP^2 = w'GDOP^2 = 9 / N at the optimum."""
    sc = _Scalarised(PROBLEM, ("p_gdop", "w_gdop"), ("p_gdop", "w_gdop"), None, {}, solver=name)
    t_min = 9 / N
    # weighted pass: 0.3 T_p + 0.7 T_w, no bounds
    th, status, _ = _best_of(sc, [good_start], (0.3, 0.7), (math.inf, math.inf))
    assert status in ("converged", "converged_inaccurate")
    t = sc.term_at(th)
    assert 0.3 * t["p_gdop"] + 0.7 * t["w_gdop"] == pytest.approx(t_min, rel=1e-6)
    # epsilon point: min T_p s.t. w_gdop <= 1.001 sqrt(9 / N)
    eps = 1.001 * math.sqrt(t_min)
    th, status, _ = _best_of(sc, [good_start], (1.0, 0.0), (math.inf, eps**2))
    t = sc.term_at(th)
    assert t["p_gdop"] == pytest.approx(t_min, rel=1e-6) and t["w_gdop"] <= eps**2 * (1 + 1e-7)
    # an epsilon bound below the closed-form bound: no feasible point
    th, status, _ = _best_of(sc, [good_start], (1.0, 0.0), (math.inf, 0.9 * t_min))
    assert th is None
    lb, ub = sc.param.bounds()
    res = sc.info.solve(sc.compiled, good_start, lb, ub, options=sc.options, params=(1.0, 0.0, math.inf, 0.9 * t_min))
    assert res.status == "infeasible" and math.isinf(res.fun)
    assert "Infeasible_Problem_Detected" in res.message or "w_gdop <= its bound" in res.message


def test_a_front_compiles_once_and_reuses_its_solver():
    compile_problem.cache_clear()
    a = _Scalarised(PROBLEM, ("p_gdop", "w_gdop"), ("p_gdop", "w_gdop"), None, {})
    b = _Scalarised(PROBLEM, ("p_gdop", "w_gdop"), ("p_gdop", "w_gdop"), None, {})
    assert a.compiled is b.compiled and compile_problem.cache_info().misses == 1
    rng = np.random.default_rng(0)
    for eps in (1.4, 1.3, 1.25):  # three epsilon points, one IPOPT solver object
        a.solve(a.param.random(rng), (1.0, 0.0), (math.inf, eps**2))
    assert len([k for k in a.compiled.solvers if k != "_hessian"]) == 1
    assert a.compiled.n_p == 4 and a.compiled.p_names == ("weight p_gdop", "weight w_gdop", "bound p_gdop",
                                                          "bound w_gdop")


# -- the status vocabulary ---------------------------------------------------------------------------------
def test_every_table_maps_into_the_vocabulary():
    assert set(IPOPT_STATUS.values()) <= set(STATUSES)
    assert {s for s, _ in NLOPT_STATUS.values()} <= set(STATUSES)
    # the statuses every consumer draws / counts
    from layout_opt.plots.optimize import _STATUS_COLOURS

    assert set(_STATUS_COLOURS) == set(STATUSES)


def _raw(name, problem, x0, options, **kw):
    """The adapter's own status (before the registry's feasibility rule, which could mask a wrong entry)."""
    piece = problem.subproblems()[0]
    compiled = problem.compile(piece)
    lb, ub = piece.param.bounds()
    info = get_solver(name)
    return info.adapter(compiled, np.asarray(x0, float), lb, ub, options=check_options(name, options),
                        seed=0, params=compiled.params(), **kw)


def test_ipopt_codes_reach_the_right_statuses(good_start):
    assert _raw("ipopt", PROBLEM, good_start, None).status == "converged"
    res = _raw("ipopt", PROBLEM, good_start, {"max_iter": 1})
    assert res.status == "max_iterations" and "Maximum_Iterations_Exceeded" in res.message
    res = _raw("ipopt", PROBLEM, good_start, {"tol": 1e-30})  # unreachable tol: IPOPT's acceptable level
    assert res.status == "converged_inaccurate" and "Solved_To_Acceptable_Level" in res.message
    hopeless = DesignProblem(name="hopeless", n=N, size=SIZE, units="single", axes="tangent", model="6",
                             objective=(("p_gdop", 1.0),), constraints=(("w_gdop", 1.15),))  # bound: 1.22
    res = _raw("ipopt", hopeless, good_start, None)
    assert res.status == "infeasible" and "Infeasible_Problem_Detected" in res.message


def test_nlopt_codes_reach_the_right_statuses(good_start):
    assert _raw("nlopt:LD_SLSQP", PROBLEM, good_start, None).status == "converged"
    res = _raw("nlopt:LD_MMA", PROBLEM, good_start, {"maxeval": 3})
    assert res.status == "max_iterations" and "MAXEVAL_REACHED" in res.message
    assert NLOPT_STATUS[-4] == ("converged_inaccurate", "ROUNDOFF_LIMITED")  # demoted if infeasible (below)


@pytest.mark.parametrize("name", ["ipopt", "nlopt:LD_SLSQP"])
def test_a_stop_signal_stops_the_solver_and_raises(name, good_start):
    """With a stop signal recorded, IPOPT's iteration callback / NLopt's objective end the solve at once
    (status interrupted from the adapter) and the registry's door raises Interrupted."""
    piece = PROBLEM.subproblems()[0]
    compiled = PROBLEM.compile(piece)
    lb, ub = piece.param.bounds()
    interrupt._received = signal.SIGTERM
    try:
        res = _raw(name, PROBLEM, good_start, None)
        assert res.status == "interrupted"
        with pytest.raises(interrupt.Interrupted) as exc:
            get_solver(name).solve(compiled, good_start, lb, ub, options=check_options(name, None))
        assert exc.value.signum == signal.SIGTERM
    finally:
        interrupt.reset()


def test_roundoff_at_an_infeasible_point_is_not_a_solution(monkeypatch, good_start):
    """NLopt's ROUNDOFF_LIMITED counts as converged_inaccurate only at a feasible finite point."""
    import nlopt

    hopeless = DesignProblem(name="hopeless", n=N, size=SIZE, units="single", axes="tangent", model="6",
                             objective=(("p_gdop", 1.0),), constraints=(("w_gdop", 0.5),))

    def roundoff(self, x):
        raise nlopt.RoundoffLimited

    monkeypatch.setattr(nlopt.opt, "optimize", roundoff)
    piece = hopeless.subproblems()[0]
    lb, ub = piece.param.bounds()
    res = get_solver("nlopt:LD_SLSQP").solve(hopeless.compile(piece), good_start, lb, ub,
                                             options=check_options("nlopt:LD_SLSQP", None))
    assert res.status == "infeasible" and "ROUNDOFF_LIMITED" in res.message
    res = get_solver("nlopt:LD_SLSQP").solve(PROBLEM.compile(PROBLEM.subproblems()[0]), good_start, lb, ub,
                                             options=check_options("nlopt:LD_SLSQP", None))
    assert res.status == "converged_inaccurate"
