"""Symmetric layouts: orbit types, invariance of every parameter value and of optimised results, the paper's
problem under O_h, and the error listing the possible N."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from layout_opt import load_layout
from layout_opt.cli.main import main
from layout_opt.compare import compare_layouts
from layout_opt.config.problem import problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.geometry.orbits import SymmetricParameterisation, orbit_combinations, orbit_types, symmetric_counts
from layout_opt.geometry.symmetry import achievable_orbit_sizes, is_invariant, point_group, possible_counts
from layout_opt.model import evaluate_model
from layout_opt.optimize import optimize
from layout_opt.problem import DesignProblem
from layout_opt.symbolic import compile_problem

ROOT = Path(__file__).resolve().parents[1]
PAPER_FILE = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
PAPER = load_layout(PAPER_FILE)

CASES = [("Oh", "dual", "tangent"), ("Oh", "single", "free"), ("T", "single", "free"), ("D3", "dual", "tangent"),
         ("C4", "single", "tangent"), ("Td", "triaxial", "aligned"), ("I", "single", "tangent"),
         ("mirror:zx", "dual", "free"), ("T", "triaxial", "free")]


@pytest.mark.parametrize(("group", "units", "axes"), CASES)
def test_every_orbit_type_gives_invariant_layouts_for_random_parameters(group, units, axes):
    g = point_group(group)
    rng = np.random.default_rng(5)
    types = orbit_types(group, units, axes)
    assert types, "no orbit type"
    k = {"single": 1, "dual": 2, "triaxial": 3}[units]
    for i, t in enumerate(types):
        par = SymmetricParameterisation(k * t.size, 0.02, units, axes, group, (i,))
        for _ in range(2):
            th = par.random(rng)
            lay = par.layout(th)
            assert is_invariant(lay.positions, lay.axes, g, tol=1e-8), (i, t.label)
            assert np.allclose(np.linalg.norm(lay.positions, axis=1), 0.02)
            for j in range(0, lay.n, k):  # units: shared point, orthonormal axes (tangent where asked)
                u = lay.axes[j:j + k]
                assert np.allclose(u @ u.T, np.eye(k), atol=1e-10)
                if axes == "tangent":
                    assert np.allclose(u @ lay.positions[j], 0, atol=1e-12)
            # the symbolic map is the numpy map
            c = compile_problem(par, "6", (("gdop", 1.0),), ())
            ref = evaluate_model(lay, "6").indices.gdop
            if math.isfinite(ref):
                assert c.value(th) == pytest.approx(ref**2, rel=1e-9)
        assert g.order % t.size == 0  # orbit-stabiliser


@pytest.mark.parametrize(("group", "units", "tangent"),
                         [("Oh", "dual", True), ("Oh", "single", False), ("T", "single", False), ("I", "single", False),
                          ("D4", "dual", True), ("T", "triaxial", False), ("Oh", "triaxial", False)])
def test_orbit_sizes_agree_with_the_symmetry_module(group, units, tangent):
    axes = "tangent" if tangent else "free"
    sizes = sorted({t.size for t in orbit_types(group, units, axes)})
    assert sizes == achievable_orbit_sizes(point_group(group), units, tangent=tangent)
    assert symmetric_counts(group, units, axes, n_max=40) == possible_counts(point_group(group), units, n_max=40,
                                                                             tangent=tangent)


@pytest.mark.parametrize(("group", "units", "axes", "n", "model"),
                         [("T", "single", "free", 12, "6"), ("D3", "dual", "tangent", 12, "6"),
                          ("C3", "single", "tangent", 9, "6"), ("Td", "triaxial", "aligned", 12, "6"),
                          ("O", "single", "tangent", 12, "12"), ("T", "triaxial", "free", 12, "6")])
def test_optimised_symmetric_results_are_invariant(group, units, axes, n, model):
    prob = DesignProblem(name="s", n=n, size=0.03, units=units, axes=axes, model=model, symmetry=group, max_pieces=3)
    res = optimize(prob, starts=2, seed=0)
    assert res.best is not None
    lay = res.best_layout
    assert is_invariant(lay.positions, lay.axes, point_group(group), tol=1e-7)
    assert res.facts["invariant_under_group"] is True
    if units == "triaxial" and group == "T":  # four free triads on a tetrahedron (the triad cycled by C3)
        assert res.certified and res.best.objective == pytest.approx(math.sqrt(22.5 / 12))
    for s in res.starts:  # every start's end point too, not only the best
        if s.theta:
            piece = next(p for p in prob.subproblems() if p.label == s.piece)
            other = piece.param.layout(np.array(s.theta))
            assert is_invariant(other.positions, other.axes, point_group(group), tol=1e-7)


def test_paper_problem_under_oh_two_optimal_orbits_one_is_the_papers():
    """With symmetry Oh the paper's problem (N = 12 dual, tangent, model 9) has exactly two orbit combinations:
    six dual units at the face centres with the axes along the body axes (angle 0) or turned by 45 degrees.
    Both reach sqrt(1.5) (the in-plane angle changes no index at the face centres); the optimiser's best is the
    angle-0 member, which `compare` finds equivalent to the paper's layout. So O_h makes the optimum unique
    only up to this one binary choice, and the 45-degree member is not equivalent to the paper's."""
    prob = DesignProblem(name="oh", n=12, size=0.035, units="dual", axes="tangent", model="9", symmetry="Oh")
    pieces = prob.subproblems()
    assert len(pieces) == 2 and all(p.param.n_params == 2 for p in pieces)
    res = optimize(prob, starts=3, seed=0)
    assert res.certified and res.success_count == 3
    assert compare_layouts(res.best_layout, PAPER).equivalent
    rng = np.random.default_rng(0)
    other = [p for p in pieces if p.label != res.best.piece][0]
    lay45 = other.param.layout(other.param.random(rng))
    assert evaluate_model(lay45, "9").indices.gdop == pytest.approx(math.sqrt(1.5))
    assert not compare_layouts(lay45, PAPER).equivalent
    assert compare_layouts(lay45, PAPER, positions_only=True).equivalent


def test_cli_symmetric_paper_problem_compares_equivalent(tmp_path, capsys):
    prob = yaml.safe_load((ROOT / "problems" / "paper-sphere-dual-12.yaml").read_text())
    prob.update(symmetry="Oh", references=[], solver={"name": "ipopt", "starts": 2, "seed": 0})
    path = tmp_path / "oh.yaml"
    path.write_text(yaml.safe_dump(prob))
    out = tmp_path / "out"
    assert main(["optimize", str(path), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["compare", str(out / "layout.yaml"), PAPER_FILE, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["equivalent"] is True
    data = json.loads((out / "result.json").read_text())
    assert data["certified"] and data["mount_facts"]["invariant_under_group"]


def test_incompatible_n_lists_the_possible_counts():
    base = {"name": "p", "size": 0.035, "units": "single", "axes": "free", "model": "6", "symmetry": "Oh"}
    with pytest.raises(InputError) as exc:
        problem_from_mapping({**base, "n": 10}, file="s.yaml")
    msg = str(exc.value)
    assert msg.startswith("s.yaml: n: n = 10 is not a sum of orbit sizes")
    assert "possible n up to 48: 6, 8, 12, 14" in msg
    # and every listed n is accepted
    for n in (6, 8, 12, 14):
        prob, _ = problem_from_mapping({**base, "n": n})
        assert prob.subproblems()
    assert orbit_combinations("Oh", "single", "free", 10) == []
