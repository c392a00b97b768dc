"""verify on box-bounded mounts: active bounds (cube edges and corners, board edges, cylinder end rings) are
constraints with signed multipliers, and verify agrees with optimize's committed certificate on every mount.

Before bounds were handled, ``verify`` called the committed cube, board and cylinder optima not_stationary
(projected gradient 0.068, 0.67, 0.15: the outward push at the bounds) while their result.json said converged
(the cube's certified, gap 0).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem_file
from layout_opt.verify import Tolerances, _near_bounds, kkt_conditions, verify

ROOT = Path(__file__).resolve().parent.parent

BOUNDED = ["cube-single-12", "board-triaxial-12", "cylinder-single-12"]
MINIMA = ("strict_local_minimum", "degenerate_minimum")


def _case(name: str):
    problem = load_problem_file(ROOT / "problems" / f"{name}.yaml")[0]
    layout = load_layout(ROOT / "results" / name / "layout.yaml")
    result = json.loads((ROOT / "results" / name / "result.json").read_text())
    return problem, layout, result


SPHERE = ["paper-sphere-dual-12", "paper-sphere-dual-12-model6", "paper-sphere-dual-12-oh", "triaxial-12",
          "sphere-constrained-10"]
_SLOW = {"paper-sphere-dual-12-model6", "sphere-constrained-10"}  # no box bounds, covered by test_verify too


@pytest.mark.parametrize("name", [*BOUNDED, "sites-housing-8",
                                  *(pytest.param(n, marks=pytest.mark.slow) if n in _SLOW else n for n in SPHERE)])
def test_verify_agrees_with_the_committed_certificate(name):
    problem, layout, result = _case(name)
    v = verify(problem, layout)
    assert v.fits and v.feasible and v.stationary, v.checks
    assert v.certified_global == result["certified"]
    assert v.gap == pytest.approx(result["gap"], abs=1e-9)
    assert v.objective == pytest.approx(result["best"]["objective"], rel=1e-9)
    if problem.mounting.enumerated:
        assert v.classification == "enumerated_optimum"
        assert v.piece == result["best"]["piece"]
    elif name in SPHERE:
        assert v.classification in MINIMA and not v.active_bounds  # the sphere's box is never reached
    else:
        assert v.classification in MINIMA
        # the optimum sits on the mount's edges: active bounds with positive multipliers
        assert v.active_bounds and min(v.bound_multipliers) > 1e-3
        assert all(side in ("lower", "upper") for _, side in v.active_bounds)
        assert any("box bounds of the piece are active" in n for n in v.notes)


def test_cube_corners_are_the_active_bounds():
    problem, layout, _ = _case("cube-single-12")
    v = verify(problem, layout)
    piece = problem.mounting.piece_of_layout(problem, layout)
    theta = piece.param.from_layout(layout)
    lb, ub = piece.param.bounds()
    # every in-face coordinate of every unit is at +-1 (all twelve units at corners): 24 bounds
    q = piece.param.per_point
    pos_idx = [q * k + j for k in range(problem.n_units) for j in range(2)]
    assert sorted(i for i, _ in v.active_bounds) == sorted(pos_idx)
    for (i, side), lam in zip(v.active_bounds, v.bound_multipliers, strict=True):
        assert theta[i] == (ub[i] if side == "upper" else lb[i]) and lam > 0
    # the reduced Hessian lives on the free coordinates only (48 tangent - 24 fixed)
    assert len(v.hessian_eigenvalues) == v.tangent_dim - len(v.active_bounds) == 24


def _moved_inward(problem, layout, index: int, step: float):
    """The layout with the bounded coordinate theta_index moved ``step`` into the box (still on the mount)."""
    piece = problem.mounting.piece_of_layout(problem, layout)
    theta = piece.param.from_layout(layout)
    lb, ub = piece.param.bounds()
    assert theta[index] in (lb[index], ub[index])  # the coordinate sits on a bound at the optimum
    theta[index] += step if theta[index] == lb[index] else -step
    return piece.param.layout(theta, name="moved")


@pytest.mark.parametrize(("name", "index"), [
    ("cube-single-12", 0),        # a corner unit moved along its face, off the edge
    ("board-triaxial-12", 1),     # a triad moved in from the board's edge
    ("cylinder-single-12", 2),    # a unit moved off the end ring
])
def test_verify_rejects_a_point_moved_off_its_bound(name, index):
    problem, layout, _ = _case(name)
    moved = _moved_inward(problem, layout, index, 0.2)
    assert np.max(problem.mounting.residual(moved.positions)) < 1e-12  # still on the mount
    v = verify(problem, moved)
    assert v.fits and v.feasible
    assert not v.stationary and v.classification == "not_stationary" and not v.certified_global
    assert v.gradient_norm > 1e-4


def test_verify_rejects_another_selection_of_sites():
    from layout_opt.geometry.registry import Sites
    from layout_opt.geometry.sites import enumerate_sites
    from layout_opt.problem import DesignProblem

    problem = DesignProblem(name="sites", **Sites.examples()[0])
    best = enumerate_sites(problem.sites, problem.n, problem.units, problem.size, problem.model, problem.objective)
    assert verify(problem, best.layout).classification == "enumerated_optimum"
    axes = best.layout.axes.copy()
    axes[0] = np.roll(axes[0], 1)  # the same site with another of its allowed (body) axes
    v = verify(problem, best.layout.replace(axes=axes))
    assert v.fits and v.classification == "not_optimal_selection" and not v.stationary
    assert v.checks[0].name == "enumeration" and v.checks[0].value > 0
    off = best.layout.replace(positions=best.layout.positions * 0.9)
    assert verify(problem, off).classification == "not_on_mount"


def test_bound_rows_have_the_signs_of_c_le_0():
    """One coordinate in [-1, 1], f = (theta - t0)^2: at the upper bound a minimiser beyond it (t0 = 2) gives
    a multiplier >= 0, one inside (t0 = 0.5) a negative one, which the dual-sign check rejects; the same at
    the lower bound. A swapped gradient sign in the bound rows would flip every verdict."""
    tol = Tolerances()
    lb, ub = np.array([-1.0]), np.array([1.0])
    for theta, t0, ok in ((1.0, 2.0, True), (1.0, 0.5, False), (-1.0, -2.0, True), (-1.0, -0.5, False)):
        th = np.array([theta])
        rows, c, jac = _near_bounds(th, lb, ub, tol.active)
        assert rows == [(0, "upper" if theta > 0 else "lower")] and c[0] == 0.0
        grad = 2 * (th - t0)
        kkt = kkt_conditions(grad, c, jac, np.ones(1), float((theta - t0) ** 2), tol)
        checks = {ch.name: ch for ch in kkt.checks}
        assert checks["stationarity"].passed
        assert checks["dual_signs"].passed is ok
        assert kkt.multipliers[0] == pytest.approx(abs(2 * (theta - t0)) * (1 if ok else -1))
    # an interior point has no bound rows
    assert _near_bounds(np.array([0.3]), lb, ub, tol.active)[0] == []
