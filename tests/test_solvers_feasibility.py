"""One feasibility rule (each constraint row against its own size), the polish step, the messages in the
row's own unit, and one stationarity rule shared by optimize's report and verify."""

from __future__ import annotations

import math

import numpy as np
import pytest

from layout_opt.geometry.constraints import MountConstraints, constraint_report
from layout_opt.optimize import FEAS_TOL, STATIONARY_RTOL, Stationarity, is_stationary, optimize
from layout_opt.optimize.serialize import stationarity_dict
from layout_opt.optimize.solvers import check_options, get_solver, is_feasible, max_scaled_violation, polish
from layout_opt.problem import DesignProblem
from layout_opt.symbolic import ConstraintRow
from layout_opt.verify import Tolerances, kkt_conditions

A, B = 0.04, 0.025  # board half-length and half-width [m] (problems/board-triaxial-12.yaml)


def _board(n=10, d=0.01, units="single", axes="free", **kw):
    return DesignProblem(name=f"board-{units}-{n}", n=n, size=A, half_width=B, mount="plane", units=units,
                         axes=axes, model="6", min_separation=d, **kw)


def test_board_with_min_separation_converges_with_the_default_solver():
    """Issue 12 item 1: 10 single parts on the 80 x 50 mm board with min_separation 10 mm. IPOPT relaxes
    its bounds by 1e-8 and the end point is clipped to the board, so a separation row ends ~1.5e-8 above
    0: infeasible under the old absolute 1e-8 rule on every start, feasible relative to the board size."""
    prob = _board()
    res = optimize(prob, starts=2, seed=0)
    assert [s.status for s in res.starts] == ["converged", "converged"], [s.message for s in res.starts]
    assert res.best is not None and all(math.isfinite(s.objective) for s in res.starts)
    rep = constraint_report(prob.mount_constraints, res.best_layout.positions)["min_separation"]
    assert rep["violation"] <= FEAS_TOL * A  # at most 4 nm closer than 10 mm


def test_a_small_separation_is_polished_onto_the_rule():
    """With d = 2 mm the same 1e-8 slack is 4.4e-9 m, above the rule's FEAS_TOL a = 4e-9 m: the end
    point is projected back (a few Gauss-Newton steps) and says so, in metres."""
    prob = _board(d=0.002)
    res = optimize(prob, starts=1, seed=2)
    s = res.starts[0]
    assert s.status == "converged" and "projected onto the constraints" in s.message, s.message
    assert " m too close" in s.message
    piece = prob.subproblems()[0]
    assert is_feasible(prob.compile(piece), np.asarray(s.theta))


def test_polish_projects_a_slightly_infeasible_point():
    prob = _board(d=0.002)
    piece = prob.subproblems()[0]
    compiled = prob.compile(piece)
    lb, ub = piece.param.bounds()
    res = optimize(prob, starts=1, seed=2)
    theta = np.asarray(res.starts[0].theta)
    c, jac = compiled.constraints(theta)
    i = int(np.argmax(c))  # the most nearly active row: push it 5x the tolerance outside
    step = jac[i] / np.dot(jac[i], jac[i]) * (5 * FEAS_TOL * compiled.row_scales()[i] - c[i])
    bad = np.clip(theta + step, lb, ub)
    assert not is_feasible(compiled, bad)
    good = polish(compiled, bad, lb, ub)
    assert is_feasible(compiled, good) and np.linalg.norm(good - bad) < 1e-6
    v, i_worst = max_scaled_violation(compiled, bad)
    assert i_worst == i and v == pytest.approx(5 * FEAS_TOL, rel=1e-3)


def test_row_scales_follow_each_constraint_kind():
    prob = _board(n=6, d=0.01, keep_out=(((0.0, 0.0, 1.0), 20.0),), objective=(("p_gdop", 1.0),),
                  constraints=(("w_gdop", 2.0),))
    compiled = prob.compile(prob.subproblems()[0])
    kinds = [r.kind for r in compiled.rows]
    assert kinds == ["index"] + ["min_separation"] * 15 + ["keep_out"] * 6
    np.testing.assert_allclose(compiled.row_scales(), [4.0] + [2 * 0.01 / A] * 15 + [1.0] * 6)


def test_violation_messages_use_the_rows_own_unit():
    d, a = 0.01, 0.04
    (kind, label, scale, data), = MountConstraints(min_separation=d, unit_size=1, size=a).row_info(2)
    row = ConstraintRow(kind, label, scale, data)
    achieved = d - 3e-6
    c = (d * d - achieved * achieved) / a**2
    assert row.violation_text(c) == "units 1 and 2 at least 0.01 m apart: 3e-06 m too close"
    idx = ConstraintRow("index", "w_gdop <= 1.3", 1.69, (1.3, "w_gdop"))
    assert idx.violation_text((1.3 + 2e-4) ** 2 - 1.69) == "w_gdop <= 1.3: 0.0002 over the bound"
    sens = ConstraintRow("index", "sensitivity <= 0.05", 0.0025, (0.05, "sensitivity"))
    assert "m/s^2 over the bound" in sens.violation_text(1e-6)


def test_an_infeasible_end_point_names_the_row_and_unit():
    """NLopt ends somewhere on an unreachable cap: the registry marks it infeasible and says by how much,
    in the index's own unit (not 'index^2')."""
    prob = DesignProblem(name="hopeless", n=6, size=0.02, units="single", axes="tangent", model="6",
                         objective=(("p_gdop", 1.0),), constraints=(("w_gdop", 1.0),))  # bound sqrt(1.5)
    piece = prob.subproblems()[0]
    lb, ub = piece.param.bounds()
    x0 = piece.param.random(np.random.default_rng(0))
    res = get_solver("nlopt:LD_MMA").solve(prob.compile(piece), x0, lb, ub,
                                          options=check_options("nlopt:LD_MMA", {"maxeval": 50}))
    assert res.status == "infeasible" and math.isinf(res.fun)
    assert "w_gdop <= 1: " in res.message and "over the bound" in res.message and "index^2" not in res.message


# -- one stationarity rule -----------------------------------------------------------------------------
def test_one_stationarity_rule_for_the_report_and_verify():
    assert Tolerances().gradient == STATIONARY_RTOL and Tolerances().feasibility == FEAS_TOL
    f = 1.5  # the paper's GDOP^2
    g = 2e-7  # below 1e-7 (1 + 1.5) = 2.5e-7: stationary by the relative rule (not by an absolute 1e-8)
    st = Stationarity(piece="sphere", objective=math.sqrt(f), traces_objective=f, grad_norm=g, hessian_min_eig=0.0,
                      max_violation=0.0, indices={})
    assert is_stationary(g, f) and stationarity_dict(st)["stationary"] is True
    kkt = kkt_conditions(np.array([g, 0.0]), np.zeros(0), np.zeros((0, 2)), np.zeros(0), f, Tolerances())
    assert kkt.checks[0].passed is True
    g2 = 3e-7
    st2 = Stationarity(piece="sphere", objective=math.sqrt(f), traces_objective=f, grad_norm=g2, hessian_min_eig=0.0,
                       max_violation=0.0, indices={})
    assert not is_stationary(g2, f) and stationarity_dict(st2)["stationary"] is False
    kkt = kkt_conditions(np.array([g2, 0.0]), np.zeros(0), np.zeros((0, 2)), np.zeros(0), f, Tolerances())
    assert kkt.checks[0].passed is False
    assert not is_stationary(math.inf, f) and not is_stationary(math.nan, f)
