"""Convex relaxation of candidate-site design: a valid lower bound, tight where the closed form is."""

from __future__ import annotations

import math

import numpy as np
import pytest

from layout_opt.model import evaluate, lower_bounds
from layout_opt.relax import cube_candidates, relax, selection_trace, sphere_candidates

FACES = np.vstack([np.eye(3), -np.eye(3)])


@pytest.fixture(scope="module")
def sphere_dual():
    return sphere_candidates(24, 0.035, units="dual", angles=3, extra_points=FACES)


def test_relaxed_bound_is_below_every_selection(sphere_dual):
    """Every 0/1 selection is feasible for the relaxation: its GDOP is >= the relaxed bound."""
    r = relax(sphere_dual, 6, model="6")
    assert r.status == "optimal"
    rows = sphere_dual.rows("6")
    rng = np.random.default_rng(0)
    for _ in range(200):
        sel = rng.choice(sphere_dual.m, size=6, replace=False)
        assert math.sqrt(selection_trace(rows, sel)) >= r.bound_gdop - 1e-6
    assert r.polished_gdop >= r.bound_gdop - 1e-6
    # with the six face centres among the candidates the relaxation reaches the closed-form bound
    assert r.bound_gdop == pytest.approx(math.sqrt(18 / 12), abs=1e-6)


def test_model9_on_exact_candidates_recovers_the_paper_optimum(sphere_dual):
    cand = sphere_dual.exact_for("9")
    assert cand.m == 18  # only the face centres, three in-plane angles each, keep model 9 exact
    r = relax(cand, 6, model="9")
    assert r.bound_gdop == pytest.approx(math.sqrt(1.5), abs=1e-6)
    assert r.polished_gdop == pytest.approx(math.sqrt(1.5), abs=1e-9)
    ev = evaluate(cand.layout(r.selection))
    assert ev.models["9"].valid and ev.models["9"].indices.gdop == pytest.approx(math.sqrt(1.5), abs=1e-9)


def test_cube_relaxation_matches_the_corner_bound():
    """Half-side a, corners at sqrt(3) a: GDOP >= sqrt(9/N + 9/(3 N)) (= 1 for N = 12); the grid holds corners."""
    cand = cube_candidates(3, 0.035)
    r = relax(cand, 12, model="6")
    b = lower_bounds(12, radius_ratio=math.sqrt(3))
    assert r.bound_gdop == pytest.approx(b.gdop, abs=1e-5)
    assert r.polished_gdop >= r.bound_gdop - 1e-6


@pytest.mark.parametrize("criterion", ["D", "E"])
def test_other_criteria_solve_and_round(criterion):
    cand = cube_candidates(3, 0.035)
    r = relax(cand, 12, model="6", criterion=criterion)
    assert r.status == "optimal" and r.bound_gdop is None and math.isfinite(r.polished_gdop)
    assert abs(r.weights.sum() - 12) < 1e-5


def test_bad_arguments():
    cand = cube_candidates(2, 0.035)
    with pytest.raises(ValueError, match="criterion must be A, D or E"):
        relax(cand, 6, criterion="Z")
    with pytest.raises(ValueError, match="n_units = 0"):
        relax(cand, 0)
