"""Candidate sites past exact enumeration and unobservable site lists (issue 12, items 4 and 5).

The branch and bound must find what exact enumeration finds, its lower bound must hold at any weights (it is a
proof, not the solver's number), and a site list that cannot observe an unknown is an input error naming it.
The committed 14-choose-10 result was checked once against a full enumeration of its 59108049 selections:
``enumerate_sites(..., max_selections=10**9)`` took 1143 s and found gdop^2 = 1.8145454545454545 at sites
(0, 1, 2, 3, 4, 5, 6, 7, 10, 11), the selection the branch and bound proves optimal in seconds.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem
from layout_opt.geometry.sites import (
    _TARGETS,
    SiteSet,
    _evaluator,
    default_site_axes,
    enumerate_sites,
    optimal_sites,
    site_information,
    unobservable,
)
from layout_opt.relax import _SiteRelaxation
from layout_opt.verify import verify

ROOT = Path(__file__).resolve().parent.parent
BOX = [(sx * 0.03, sy * 0.02, sz * 0.015) for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]
FACES = [(0.03, 0, 0), (-0.03, 0, 0), (0, 0.02, 0), (0, -0.02, 0), (0, 0, 0.015), (0, 0, -0.015)]


def _sites(points, units="single"):
    return SiteSet(tuple(points), tuple(default_site_axes(units) for _ in points))


@pytest.mark.parametrize(("points", "n", "units", "model", "objective", "min_sep"), [
    (BOX + FACES[:1], 6, "single", "6", (("gdop", 1.0),), None),
    (BOX[:7], 6, "single", "6", (("p_gdop", 1.0), ("w_gdop", 0.5)), None),
    (BOX + FACES[:2], 6, "single", "6", (("gdop", 1.0),), 0.026),
    (BOX[:6] + FACES, 18, "triaxial", "12", (("gdop", 1.0),), None),
])
def test_branch_and_bound_finds_the_enumerated_optimum(points, n, units, model, objective, min_sep):
    sites = _sites(points, units)
    exact = enumerate_sites(sites, n, units, 0.03, model, objective, min_separation=min_sep)
    bb = optimal_sites(sites, n, units, 0.03, model, objective, min_separation=min_sep, max_selections=10)
    assert bb.proof == "branch and bound"
    assert bb.traces_objective == pytest.approx(exact.traces_objective, rel=1e-9)
    assert bb.lower_bound <= bb.traces_objective * (1 + 1e-12)
    assert bb.lower_bound >= exact.traces_objective * (1 - 1e-9)  # closed: the bound meets the optimum
    assert bb.root_bound <= exact.traces_objective
    if min_sep is not None:  # the selection keeps the separation
        pos = bb.layout.positions[:: 3 if units == "triaxial" else 1]
        assert min(np.linalg.norm(a - b) for a, b in itertools.combinations(pos, 2)) >= min_sep


def _relaxation(sites, n, units, model, objective):
    site, pos, ax, keep, rows, infos = site_information(sites, units, 0.03, model)
    p = infos.shape[1]
    terms = tuple((w, tuple(_TARGETS[k]) + tuple(range(6, p)), len(_TARGETS[k])) for k, w in objective)
    return _SiteRelaxation(rows, site, sites.m, n, terms), _evaluator(infos, objective), site


def test_the_dual_bound_holds_at_any_weights_and_is_tight_at_the_relaxed_optimum():
    """The bound is a proof: at random (non-optimal, even infeasible) weights it stays below every selection,
    and at the solver's weights it meets the relaxed optimum. A deliberately wrong bound would be caught."""
    sites = _sites(BOX + FACES[:1])
    rel, evaluate, site = _relaxation(sites, 6, "single", "6", (("gdop", 1.0),))
    sels = [list(c) for combo in itertools.combinations(range(sites.m), 6)
            for c in itertools.product(*[np.flatnonzero(site == s) for s in combo])]
    best = float(np.min(evaluate(np.array(sels))))
    rng = np.random.default_rng(0)
    for _ in range(20):
        w0 = rng.uniform(0.01, 1.0, size=len(site))
        assert rel.bound_at(w0, {}, frozenset()) <= best
    w = rel.solve({}, frozenset(), "CLARABEL")
    f, g, _ = rel.value_grad(w)
    tight = rel.bound_at(w, {}, frozenset())
    assert tight <= best and tight == pytest.approx(f, rel=1e-4)  # at the optimum the duality gap is the solver's error
    # the gradient inequality itself: phi(w) >= phi(w0) + g.(w - w0) at random pairs (what the bound rests on)
    for _ in range(20):
        w0, w1 = rng.uniform(0.05, 1.0, size=(2, len(site)))
        f0, g0, _ = rel.value_grad(w0)
        assert rel.value_grad(w1)[0] >= f0 + g0 @ (w1 - w0) - 1e-9
    # a node with site 0 fixed out: its bound lies below every selection without site 0
    out = frozenset({0})
    rest = float(np.min(evaluate(np.array([s for s in sels if all(site[c] != 0 for c in s)]))))
    assert rel.bound_at(w, {}, out) <= rest


def test_a_stopped_search_reports_a_proven_bound_and_its_gap():
    sites = _sites(BOX + FACES)
    res = optimal_sites(sites, 10, "single", 0.03, "6", (("gdop", 1.0),), max_selections=10, max_nodes=3)
    assert res.proof == "bound" and res.nodes <= 3 + 4
    assert res.lower_bound < res.traces_objective
    assert res.lower_bound <= 1.8145454545454545  # the enumerated optimum (module docstring)


def test_committed_14_choose_10_result_has_its_bound_and_gap():
    prob, _ = load_problem(ROOT / "problems/sites-housing-14.yaml")
    assert prob.mounting.sites.m == 14 and prob.n == 10
    res = json.loads((ROOT / "results/sites-housing-14/result.json").read_text())
    facts = res["mount_facts"]
    assert res["solver"]["name"] == "branch-and-bound" and facts["proof"] == "branch and bound"
    assert facts["selections_total"] == 59108049 > 2_000_000
    value = res["best"]["objective"]
    assert value == pytest.approx(math.sqrt(1.8145454545454545), rel=1e-12)  # the full enumeration's optimum
    assert facts["site_list_lower_bound"] <= value and facts["site_list_gap"] <= 1e-9 * value
    assert facts["relaxation_root_bound"] < facts["site_list_lower_bound"]
    assert res["bound"] < facts["relaxation_root_bound"] and res["gap"] > 0.1  # the closed form is far below
    assert any("branch and bound" in n for n in res["notes"])
    lay = load_layout(ROOT / "results/sites-housing-14/layout.yaml")
    assert lay.meta["meta"]["sites"] == [0, 1, 2, 3, 4, 5, 6, 7, 10, 11]


@pytest.mark.slow
def test_14_choose_10_solves_and_verifies(tmp_path):
    path = ROOT / "problems/sites-housing-14.yaml"
    assert main(["optimize", str(path), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    res = json.loads((tmp_path / "r/result.json").read_text())
    assert res["best"]["objective"] == pytest.approx(math.sqrt(1.8145454545454545), rel=1e-12)
    prob, _ = load_problem(path)
    v = verify(prob, load_layout(tmp_path / "r/layout.yaml"))
    assert v.classification == "enumerated_optimum" and v.stationary


def _grid_sites(axes):
    pts = [[x, y, 0.0] for x in (-0.03, -0.01, 0.01, 0.03) for y in (-0.02, 0.0, 0.02)]
    return {"name": "grid-12", "n": 8, "size": 0.03, "mount": "sites", "units": "single", "axes": "free",
            "model": "6", "objective": "gdop", "sites": [{"point": p, "axes": axes} for p in pts]}


def test_unobservable_sites_are_an_input_error_with_one_line(tmp_path, capsys):
    import yaml

    path = tmp_path / "grid.yaml"
    path.write_text(yaml.safe_dump(_grid_sites([[0, 0, 1], [1, 0, 0]])))
    code = main(["optimize", str(path), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "internal error" not in err
    assert err.strip() == (f"layout-opt: error: {path}: sites: no selection of the 12 sites observes f_y (needed by "
                           "gdop): the 24 usable site/axis candidates together leave it unobserved under model 6")
    # with a y axis allowed the same grid is observable (the check can pass): the problem loads
    path.write_text(yaml.safe_dump(_grid_sites([[0, 0, 1], [1, 0, 0], [0, 1, 0]])))
    load_problem(path)


def test_unobservable_names_combinations_and_each_index():
    pts = [(x, y, 0.0) for x in (-0.03, 0.03) for y in (-0.02, 0.02)]
    z_only = SiteSet(tuple(pts), tuple((((0.0, 0.0, 1.0),),) for _ in pts))
    why = unobservable(z_only, "single", 0.03, "6", (("w_gdop", 1.0),))
    assert why.startswith("no selection of the 4 sites observes alpha_z (needed by w_gdop)")
    assert unobservable(z_only, "single", 0.03, "6", (("p_gdop", 1.0),)).startswith(
        "no selection of the 4 sites observes f_x, f_y")
    diag = SiteSet(tuple(pts), tuple((((1.0, 1.0, 0.0),), ((0.0, 0.0, 1.0),)) for _ in pts))
    assert "f_x - f_y" in unobservable(diag, "single", 0.03, "6", (("p_gdop", 1.0),))
