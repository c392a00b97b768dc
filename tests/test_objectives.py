"""Objective terms beyond GDOP (installation-error sensitivity, worst GDOP after one failure) and the
isolability constraint, wired from the problem YAML into the compiled CasADi problem and the optimiser."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.config.problem import problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.optimize import optimize
from layout_opt.redundancy import parity_analysis, single_failure_gdop

SENS = {"model": "6", "position_error": 0.001, "axis_error": 0.01,
        "excitation": [{"specific_force": [5, 5, 5], "angular_acceleration": [5, 5, 5],
                        "angular_velocity": [0, 0, 0]}]}


def _problem(**kw):
    base = {"name": "t", "n": 12, "size": 0.035, "units": "dual", "axes": "tangent", "model": "6",
            "objective": "gdop"}
    base.update(kw)
    return problem_from_mapping(base, file="p.yaml")[0]


def _fd_grad(compiled, theta, h=1e-6):
    g = np.zeros_like(theta)
    for k in range(theta.size):
        e = np.zeros_like(theta)
        e[k] = h
        g[k] = (compiled.value(theta + e) - compiled.value(theta - e)) / (2 * h)
    return g


def test_sensitivity_term_matches_numpy_first_order_and_finite_differences():
    prob = _problem(objective="sensitivity", sensitivity=SENS)
    piece = prob.subproblems()[0]
    compiled = prob.compile(piece)
    theta = piece.param.normalise(piece.param.random(np.random.default_rng(3)))
    lay = piece.param.layout(theta)
    assert compiled.value(theta) == pytest.approx(prob.term_values(lay)["sensitivity"] ** 2, rel=1e-9)
    f, g = compiled.value_grad(theta)
    np.testing.assert_allclose(g, _fd_grad(compiled, theta), rtol=1e-5, atol=1e-9 * abs(f))


def test_sensitivity_objective_has_no_bound_and_is_not_certified():
    prob = _problem(objective="sensitivity", sensitivity=SENS)
    res = optimize(prob, starts=2, seed=0)
    assert res.bound is None and not res.certified
    assert res.best.objective == pytest.approx(prob.term_values(res.best_layout)["sensitivity"], rel=1e-12)


def test_worst_failure_term_is_an_upper_surrogate_and_bounded_below():
    prob = _problem(n=10, units="single", objective="worst_failure_gdop")
    piece = prob.subproblems()[0]
    compiled = prob.compile(piece)
    theta = piece.param.normalise(piece.param.random(np.random.default_rng(5)))
    exact = float(np.max(single_failure_gdop(piece.param.layout(theta), "6"))) ** 2
    lse = compiled.value(theta)
    assert exact <= lse <= exact + math.log(10) / 20 + 1e-9  # log-sum-exp with beta = 20
    f, g = compiled.value_grad(theta)
    np.testing.assert_allclose(g, _fd_grad(compiled, theta), rtol=1e-4, atol=1e-6 * np.max(np.abs(g)))
    res = optimize(prob, starts=3, seed=1)
    assert res.best.objective >= prob.bound_indices()["worst_failure_gdop"] - 1e-9
    assert prob.bound_indices()["worst_failure_gdop"] == pytest.approx(math.sqrt(18 / 9))


def test_isolable_constraint_is_met_by_the_optimum():
    prob = _problem(n=10, units="single", constraints=[{"isolable": {"min_angle_deg": 30}}])
    assert prob.isolable == (30.0, 0.0) and prob.n_constraint_rows == 11
    res = optimize(prob, starts=3, seed=2)
    assert res.best is not None and res.best.max_violation <= 1e-6
    par = parity_analysis(res.best_layout, "6")
    assert par.isolable


@pytest.mark.parametrize("kw, message", [
    ({"objective": "sensitivity"},
     "p.yaml: objective: the sensitivity term needs a 'sensitivity:' section (error model and excitation)"),
    ({"objective": "worst_failure_gdop", "n": 6, "units": "single"},
     "p.yaml: objective: worst_failure_gdop needs redundancy: model 6 has 6 unknowns, so n must exceed 6, got n = 6"),
    ({"constraints": [{"isolable": {"min_angle_deg": 95}}]},
     "p.yaml: constraints[0].isolable.min_angle_deg: expected an angle below 90 degrees, got 95"),
    ({"constraints": [{"index": "gdop"}]},
     "p.yaml: constraints[0]: expected {index: NAME, max: VALUE} or {isolable: {min_angle_deg: DEG}}"),
    ({"sensitivity": {"axis_error": -1}},
     "p.yaml: sensitivity.axis_error: expected a non-negative finite number (axis error [rad]), got -1"),
])
def test_bad_objective_configuration(kw, message):
    with pytest.raises(InputError) as exc:
        _problem(**kw)
    assert str(exc.value) == message


def test_sensitivity_section_from_yaml_with_sinusoid_compiles(tmp_path):
    """A section with the default (sinusoidal) excitation and optional keys left out round-trips through the
    hashable JSON the compiled problem rebuilds its setup from."""
    import yaml

    from layout_opt.config.problem import load_problem

    f = tmp_path / "p.yaml"
    data = yaml.safe_load((Path(__file__).resolve().parents[1] / "problems" / "sensitivity-paper.yaml").read_text())
    data.update(model="6", objective={"weighted": {"gdop": 1.0, "sensitivity": 10.0}})
    f.write_text(yaml.safe_dump(data))
    prob, _ = load_problem(f)
    piece = prob.subproblems()[0]
    theta = piece.param.normalise(piece.param.random(np.random.default_rng(0)))
    lay = piece.param.layout(theta)
    tv = prob.term_values(lay)
    from layout_opt.model import evaluate_model

    g2 = evaluate_model(lay, "6").indices.gdop ** 2
    assert prob.compile(piece).value(theta) == pytest.approx(g2 + 10.0 * tv["sensitivity"] ** 2, rel=1e-9)
