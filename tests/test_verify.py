"""layout-opt verify: KKT / second-order / global checks, and that each check can fail."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem_file
from layout_opt.config.sensitivity import sensitivity_from_mapping
from layout_opt.model import Layout, evaluate_model
from layout_opt.problem import DesignProblem
from layout_opt.studies.verify_tables import verify_table
from layout_opt.verify import Tolerances, kkt_conditions, verification_dict, verify

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "problems/layouts/paper-spherical-12.yaml"
SQUARE = ROOT / "problems/verify/layouts/square-triads-12.yaml"


def _problem(name: str) -> DesignProblem:
    return load_problem_file(ROOT / "problems" / name)[0]


def test_paper_layout_model6_strict_minimum_up_to_explained_modes_and_certified():
    v = verify(_problem("paper-sphere-dual-12-model6.yaml"), load_layout(PAPER))
    assert v.fits and v.stationary and v.feasible
    assert v.gradient_norm < 1e-12
    # 6 units x (3 point + 3 axis parameters): 18 gauge (scale of x, scale and normal part of y)
    assert (v.n_params, v.gauge_dim, v.tangent_dim) == (36, 18, 18)
    ex = v.zero_mode_explanation
    assert ex["rotations"] == 3 and ex["unexplained"] == 0
    assert ex["unit_axes"] == 6  # one in-plane angle per dual unit (H^T H does not depend on it)
    assert v.zero_modes == sum(ex.values()) == 12
    assert v.rotation_residual < 1e-12
    eig = np.array(v.hessian_eigenvalues)
    assert np.all(eig > -1e-12) and np.sum(eig > 1e-3) == 6
    assert v.classification == "strict_local_minimum"
    assert v.certified_global and abs(v.bound - math.sqrt(18 / 12)) < 1e-12


def test_paper_layout_model9_face_pattern_all_angles_flat_certified():
    v = verify(_problem("paper-sphere-dual-12.yaml"), load_layout(PAPER))
    assert v.piece.startswith("faces") and v.tangent_dim == 6
    assert v.zero_mode_explanation["unit_axes"] == 6 and v.zero_modes == 6
    assert v.zero_mode_explanation["rotations"] == 0  # a rotation leaves the face points: not tangent
    assert v.classification == "strict_local_minimum" and v.certified_global


def test_rotation_generators_span_exactly_three_null_directions():
    # independent check: rotate the paper layout by a small angle and compare the objective
    prob = _problem("paper-sphere-dual-12-model6.yaml")
    lay = load_layout(PAPER)
    rep0 = evaluate_model(lay, "6").indices.gdop
    for axis in np.eye(3):
        t = 0.3
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        rot = np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * k @ k
        assert abs(evaluate_model(lay.transformed(rot), "6").indices.gdop - rep0) < 1e-12
    v = verify(prob, lay)
    assert v.zero_mode_explanation["rotations"] == 3


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), eps=st.floats(1e-4, 1e-2))
def test_perturbed_paper_layout_is_not_stationary(seed, eps):
    prob = _problem("paper-sphere-dual-12-model6.yaml")
    param = prob.sphere_param()
    theta = param.from_layout(load_layout(PAPER))
    rng = np.random.default_rng(seed)
    lay = param.layout(theta + eps * rng.standard_normal(theta.size))
    v = verify(prob, lay)
    assert v.fits
    assert not v.stationary and v.classification == "not_stationary"
    assert not v.certified_global


def test_perturbed_face_angles_model9_still_stationary_but_positions_break_the_mount():
    # model 9's piece is the torus of in-plane angles, on which the objective is constant (facts of the
    # optimal set): changing angles keeps a certified minimum; moving a unit off its face point leaves it.
    prob = _problem("paper-sphere-dual-12.yaml")
    lay = load_layout(PAPER)
    ax = lay.axes.copy()
    c, s = math.cos(0.4), math.sin(0.4)
    ax[0], ax[1] = c * ax[0] + s * ax[1], -s * ax[0] + c * ax[1]  # unit at +x, axes in the y-z plane
    v = verify(prob, lay.replace(axes=ax))
    assert v.stationary and v.certified_global
    pos = lay.positions.copy()
    pos[0:2] = 0.035 * np.array([math.cos(0.01), math.sin(0.01), 0.0])
    moved = verify(prob, lay.replace(positions=pos))
    assert not moved.fits and moved.classification == "not_on_mount" and "face point" in moved.reason


def test_constructed_saddle_is_a_saddle_with_the_predicted_descent():
    prob = _problem("triaxial-12.yaml")
    lay = load_layout(SQUARE)
    v = verify(prob, lay)
    assert v.stationary and v.gradient_norm < 1e-12
    assert v.classification == "saddle" and v.hessian_eigenvalues[0] < -0.1
    # independent: lift triads 1, 3 by +phi and 2, 4 by -phi towards +-z; the objective (GDOP^2) falls
    # like 6 lambda phi^2 if this is the eigen-direction (12 sensor rows moved by phi each: |dX|^2 = 12 phi^2)
    def f(phi):
        pts = []
        for k, p in enumerate(lay.positions[::3] / lay.size):
            sgn = 1.0 if k % 2 == 0 else -1.0
            pts.append(math.cos(phi) * p + sgn * math.sin(phi) * np.array([0, 0, 1.0]))
        new = lay.replace(positions=lay.size * np.repeat(np.array(pts), 3, axis=0))
        return evaluate_model(new, "6").indices.gdop ** 2
    h = 1e-3
    second = (f(h) - 2 * f(0) + f(-h)) / h**2
    assert second < 0
    assert abs(second / 12 - v.hessian_eigenvalues[0]) < 1e-4 * 12  # d^2/ds^2 with s = sqrt(12) phi
    assert f(0.2) < f(0.0)


def test_tetra_triads_certified_square_not():
    prob = _problem("triaxial-12.yaml")
    v = verify(prob, load_layout(ROOT / "problems/layouts/tetra-triads-12.yaml"))
    assert v.classification == "strict_local_minimum" and v.certified_global
    # body-aligned triads: whole-body rotations are not on the manifold, rotating the points alone is
    assert v.zero_mode_explanation["rotations"] == 0 and v.zero_mode_explanation["point_rotations"] == 3


def test_not_on_the_mount_is_said():
    prob = _problem("paper-sphere-dual-12-model6.yaml")
    v = verify(prob, load_layout(ROOT / "problems/layouts/wang-edges-12.yaml"))
    assert not v.fits and v.classification == "not_on_mount" and "sphere" in v.reason
    d = verification_dict(v)
    assert d["stationary"] is False and d["certified_global"] is False


def test_kkt_conditions_multipliers_and_dual_signs():
    # min x^2 + y^2 in tangent coordinates at (1, 0): grad = (2, 0)
    tol = Tolerances()
    g = np.array([2.0, 0.0])
    # constraint 1 - x <= 0 (active, gradient (-1, 0)): lambda = 2 >= 0, a KKT point
    k = kkt_conditions(g, np.array([0.0]), np.array([[-1.0, 0.0]]), np.ones(1), 1.0, tol)
    assert k.active == (0,) and abs(k.multipliers[0] - 2) < 1e-12 and all(c.passed for c in k.checks)
    # constraint x - 1 <= 0 at the same point: lambda = -2, dual sign check fails
    k = kkt_conditions(g, np.array([0.0]), np.array([[1.0, 0.0]]), np.ones(1), 1.0, tol)
    assert not k.checks[3].passed and k.checks[0].passed
    # inactive constraint: no multiplier, gradient not zero -> not stationary
    k = kkt_conditions(g, np.array([-0.5]), np.array([[-1.0, 0.0]]), np.ones(1), 1.0, tol)
    assert k.active == () and not k.checks[0].passed
    # violated constraint: primal feasibility fails
    k = kkt_conditions(np.zeros(2), np.array([0.1]), np.array([[-1.0, 0.0]]), np.ones(1), 1.0, tol)
    assert not k.checks[1].passed


def test_inactive_epsilon_constraint_at_an_optimiser_solution():
    """A cap that does not bind (gdop <= 1.38 while the optimum has 1.3693): no active row, zero multiplier,
    and the optimiser's best layout verifies as a stationary, certified point."""
    from layout_opt.optimize import optimize

    prob = DesignProblem(name="cap", n=12, size=0.035, units="triaxial", axes="aligned", model="6",
                         objective=(("gdop", 1.0),), constraints=(("gdop", 1.38),))
    res = optimize(prob, starts=2, seed=1)
    v = verify(prob, res.best_layout)
    assert v.active == () and v.multipliers == (0.0,)
    assert v.stationary and v.feasible and v.certified_global, verification_dict(v)["checks"]


def test_cli_json_and_text(capsys):
    rc = main(["verify", str(PAPER), "--problem", str(ROOT / "problems/paper-sphere-dual-12-model6.yaml"),
               "--json"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("stationary", "gradient_norm", "hessian_eigenvalues", "zero_modes", "classification", "bound",
                "certified_global"):
        assert key in d
    assert d["stationary"] is True and d["certified_global"] is True
    rc = main(["verify", str(SQUARE), "--problem", str(ROOT / "problems/triaxial-12.yaml")])
    out = capsys.readouterr().out
    assert rc == 0 and "classification: saddle" in out
    assert main(["verify", str(PAPER)]) == 2
    assert "expected LAYOUT and --problem" in capsys.readouterr().err


def test_committed_table_regenerates():
    committed = json.loads((ROOT / "results/verify/table.json").read_text())
    rows = verify_table(ROOT / "problems/verify/table.yaml")
    fresh = json.loads(json.dumps(rows))
    assert len(fresh) == len(committed)
    for a, b in zip(fresh, committed, strict=True):
        assert (a["problem"], a["layout"], a["classification"], a["fits"]) == \
            (b["problem"], b["layout"], b["classification"], b["fits"])
        if a["fits"]:
            assert a["zero_modes"] == b["zero_modes"]
            assert a["zero_mode_explanation"] == b["zero_mode_explanation"]
            assert a["certified_global"] == b["certified_global"]
            assert a["objective"] == pytest.approx(b["objective"], rel=1e-8)
            assert np.allclose(a["hessian_eigenvalues"], b["hessian_eigenvalues"], atol=1e-9)
    # the table's message: every documented/reference layout that fits and reaches its bound is certified
    by = {(d["problem"], d["layout"]): d for d in committed}
    assert by[("paper-sphere-dual-12", "paper-spherical-12")]["certified_global"]
    assert by[("triaxial-12", "square-triads-12")]["classification"] == "saddle"


def test_model_layout_fixture_sanity():
    # the square layout of the saddle test is what its file says
    lay = load_layout(SQUARE)
    assert isinstance(lay, Layout) and lay.n == 12 and np.allclose(np.linalg.norm(lay.positions, axis=1), 0.035)


def test_pareto_epsilon_points_are_kkt_points_with_positive_multipliers():
    """Cross-check of two modules: a point of the committed GDOP-sensitivity front minimises GDOP subject
    to sensitivity <= its bound, so verify must find the constraint active with a multiplier > 0."""
    import yaml

    sec = yaml.safe_load((ROOT / "problems/pareto/gdop-sensitivity-12.yaml").read_text())["sensitivity"]
    front = json.loads((ROOT / "results/pareto/gdop-sensitivity-12/front.json").read_text())
    pts = [p for p in front["front"] if p["method"] == "epsilon" and p["status"] == "converged"][:2]
    assert pts
    for p in pts:
        # the bound is stored to 9 digits and the layout file rounds positions: pad the cap by 1e-7
        prob = DesignProblem(name="eps", n=12, size=0.035, units="dual", axes="tangent", model="6",
                             objective=(("gdop", 1.0),), constraints=(("sensitivity", p["bound"] * (1 + 1e-7)),),
                             sensitivity=sensitivity_from_mapping(sec).model_dump_json(exclude_none=True))
        v = verify(prob, load_layout(ROOT / "results/pareto/gdop-sensitivity-12" / p["file"]))
        assert v.active == (0,) and v.multipliers[0] > 1.0
        assert v.stationary and v.feasible
        # gravity and the excitation fix the body frame: no whole-body rotation is a symmetry here;
        # the zero modes are the dual units' in-plane angles
        assert v.zero_mode_explanation["rotations"] == 0
        assert v.zero_mode_explanation["unexplained"] == 0
        assert v.classification == "strict_local_minimum"
        assert not v.certified_global  # the cap binds: GDOP above its closed-form bound


def test_cli_mode_conflicts_are_input_errors(capsys):
    assert main(["verify", str(PAPER), "--table", "x"]) == 2
    assert "--table runs the spec's problems" in capsys.readouterr().err
    assert main(["verify", "--relaxation", "x", "--table", "y"]) == 2
    assert "--relaxation runs its own fixed cases" in capsys.readouterr().err
    assert main(["verify", str(PAPER), "--problem", "p.yaml", "--zero-tol", "0"]) == 2
    assert "--zero-tol: expected a positive number" in capsys.readouterr().err


def test_projected_gradient_matches_finite_differences_of_the_numpy_indices():
    """Independent first-order check: central differences of GDOP^2 (numpy evaluate_model of the mapped
    layout) along the verifier's orthonormal tangent basis give the same projected gradient norm."""
    from layout_opt.verify import _functions, piece_for_layout, tangent_basis

    prob = load_problem_file(ROOT / "problems/verify/single-tangent-9.yaml")[0]
    lay = load_layout(ROOT / "problems/layouts/zou-nine-a.yaml")
    v = verify(prob, lay)
    piece = piece_for_layout(prob, lay)
    theta = piece.param.from_layout(lay)
    _, jm = _functions(prob, piece)["emb"](theta)
    basis, _, _ = tangent_basis(np.asarray(jm, dtype=float))

    def f(th):
        return evaluate_model(piece.param.layout(th), "6").indices.gdop ** 2

    h = 1e-6
    g = np.array([(f(theta + h * b) - f(theta - h * b)) / (2 * h) for b in basis.T])
    assert np.linalg.norm(g) == pytest.approx(v.gradient_norm, rel=1e-5)
    assert v.gradient_norm > 1.0  # the zou-nine guess is far from stationary on this mount
