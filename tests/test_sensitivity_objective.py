"""The CasADi sensitivity objective: value vs the numpy first order / Monte-Carlo, gradient vs finite differences."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.model import Layout
from layout_opt.sensitivity import (
    ErrorModel,
    SensitivitySetup,
    draw_installation,
    estimation_errors,
    first_order,
    sinusoidal_states,
    with_gravity,
)

ROOT = Path(__file__).resolve().parents[1]
PAPER = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
WANG = load_layout(ROOT / "problems" / "layouts" / "wang-edges-12.yaml")
STATES = with_gravity(sinusoidal_states(steps=12))
ERR = ErrorModel(scale_factor=2e-3, bias=3e-3)


def _perturbed(layout: Layout, seed: int) -> Layout:
    rng = np.random.default_rng(seed)
    return layout.replace(positions=layout.positions + 0.004 * rng.standard_normal(layout.positions.shape),
                          axes=layout.axes + 0.3 * rng.standard_normal(layout.axes.shape))


@pytest.mark.parametrize("model", ["6", "9", "11", "12"])
def test_analytic_objective_equals_numpy_first_order(model):
    from layout_opt.sensitivity import sensitivity_function

    setup = SensitivitySetup(ERR, STATES, model=model)
    f = sensitivity_function(12, 0.035, None, setup)
    # models 11/12 are rank deficient on the symmetric paper layout (rank 9): only perturbed layouts
    layouts = (PAPER, _perturbed(PAPER, 1), _perturbed(WANG, 2)) if model in "69" else (_perturbed(PAPER, 1),
                                                                                         _perturbed(WANG, 2))
    for lay in layouts:
        lin, ang = (float(v) for v in f(lay.positions, lay.axes))
        fo = first_order(lay, model, ERR, STATES)  # per-state loop, no moments: an independent path
        assert lin == pytest.approx(fo.mse_linear, rel=1e-9)
        assert ang == pytest.approx(fo.mse_angular * lay.size**2, rel=1e-9)


@pytest.mark.parametrize("model", ["11", "12"])
def test_rank_deficient_nuisance_needs_the_ridge(model):
    from layout_opt.sensitivity import sensitivity_function

    setup = SensitivitySetup(ERR, STATES, model=model)
    plain = sensitivity_function(12, 0.035, None, setup)(PAPER.positions, PAPER.axes)
    assert not np.isfinite(float(plain[0]))  # solve(H^T H, H^T) needs full column rank
    lin, ang = (float(v) for v in sensitivity_function(12, 0.035, None, setup, ridge=1e-10)(PAPER.positions,
                                                                                             PAPER.axes))
    fo = first_order(PAPER, model, ERR, STATES)  # numpy: pseudo-inverse decoder
    assert lin == pytest.approx(fo.mse_linear, rel=1e-6)
    assert ang == pytest.approx(fo.mse_angular * 0.035**2, rel=1e-6)


def test_axes_are_normalised_inside():
    from layout_opt.sensitivity import sensitivity_function

    f = sensitivity_function(12, 0.035, "9", SensitivitySetup(ERR, STATES))
    lay = _perturbed(PAPER, 3)
    a = f(lay.positions, lay.axes)[0]
    b = f(lay.positions, 3.7 * lay.axes)[0]
    assert float(a) == pytest.approx(float(b), rel=1e-12)


@pytest.mark.parametrize("method", ["analytic", "saa"])
def test_gradient_matches_central_differences(method):
    from layout_opt.sensitivity import sensitivity_function

    setup = SensitivitySetup(ERR, STATES, model="9", method=method, saa_samples=6, seed=4)
    f = sensitivity_function(12, 0.035, None, setup)
    p, u = ca.SX.sym("p", 12, 3), ca.SX.sym("u", 12, 3)
    out = f(p, u)
    obj = out[0] + out[1]
    grad = ca.Function("g", [p, u], [ca.gradient(obj, ca.veccat(p, u))])
    val = ca.Function("v", [p, u], [obj])
    lay = _perturbed(PAPER, 5)
    x0 = np.concatenate([lay.positions.ravel(order="F"), lay.axes.ravel(order="F")])
    g = np.array(grad(lay.positions, lay.axes)).ravel()

    def v(x):
        return float(val(x[:36].reshape(12, 3, order="F"), x[36:].reshape(12, 3, order="F")))

    rng = np.random.default_rng(0)
    for _ in range(4):  # directional derivatives along random directions (positions and axes scaled)
        d = rng.standard_normal(72)
        d[:36] *= 0.01
        h = 1e-6
        fd = (v(x0 + h * d) - v(x0 - h * d)) / (2 * h)
        assert g @ d == pytest.approx(fd, rel=2e-6, abs=1e-12)


@pytest.mark.parametrize("model", ["6", "9"])
def test_saa_objective_equals_the_control_variate_estimate_on_the_same_draws(model):
    from layout_opt.sensitivity import sensitivity_function
    from layout_opt.sensitivity.objective import saa_plan
    from layout_opt.sensitivity.saa import control_variate_estimate

    setup = SensitivitySetup(ERR, STATES, model=model, method="saa", saa_samples=10, seed=9)
    f = sensitivity_function(12, 0.035, None, setup)
    k = saa_plan(12, 0.035, setup).samples
    inst = draw_installation(ERR, 12, k, 9)  # common random numbers: the same seed, the same draws
    for lay in (PAPER, _perturbed(WANG, 6)):
        cv = control_variate_estimate(lay, model, ERR, STATES, samples=k, inst=inst)  # numpy, per-state loop
        e = estimation_errors(lay, model, inst, STATES)
        plain = float(np.mean(np.sum(e[..., :3] ** 2, axis=-1)))
        assert cv.plain_linear == pytest.approx(plain, rel=1e-12)
        lin, ang = (float(x) for x in f(lay.positions, lay.axes))
        assert lin == pytest.approx(cv.mse_linear, rel=1e-9)
        assert ang == pytest.approx(cv.mse_angular * 0.035**2, rel=1e-9)


def test_saa_is_deterministic_and_approaches_the_analytic_value():
    from layout_opt.sensitivity import sensitivity_function

    lay = PAPER
    a = sensitivity_function(12, 0.035, "9", SensitivitySetup(ERR, STATES))(lay.positions, lay.axes)
    s1 = sensitivity_function(12, 0.035, "9", SensitivitySetup(ERR, STATES, method="saa", saa_samples=200,
                                                               seed=1))
    s2 = sensitivity_function(12, 0.035, "9", SensitivitySetup(ERR, STATES, method="saa", saa_samples=200,
                                                               seed=1))
    v1, v2 = s1(lay.positions, lay.axes), s2(lay.positions, lay.axes)
    assert float(v1[0]) == float(v2[0])
    assert float(v1[0]) == pytest.approx(float(a[0]), rel=0.15)  # 200 samples: ~10 % sampling error
    assert float(v1[1]) == pytest.approx(float(a[1]), rel=0.15)


def test_bad_arguments():
    from layout_opt.sensitivity import sensitivity_function

    with pytest.raises(ValueError, match="model 12 needs at least 12 accelerometers, got 8"):
        sensitivity_function(8, 0.035, "12", SensitivitySetup(ERR, STATES))
    with pytest.raises(ValueError, match="method must be 'analytic' or 'saa'"):
        SensitivitySetup(ERR, STATES, method="exact")
    with pytest.raises(ValueError, match="unknown model '7'"):
        SensitivitySetup(ERR, STATES, model="7")


def test_scalar_objective_uses_the_yaml_weights():
    from layout_opt.config.sensitivity import sensitivity_from_mapping
    from layout_opt.sensitivity import sensitivity_function, sensitivity_objective

    spec = sensitivity_from_mapping({"excitation": [{"sinusoid": {"steps": 8}}], "gravity": True,
                                     "objective": {"weights": {"linear": 2.0, "angular": 0.5}}})
    lay = _perturbed(WANG, 8)
    lin, ang = (float(v) for v in sensitivity_function(12, 0.035, None, spec)(lay.positions, lay.axes))
    obj = float(sensitivity_objective(12, 0.035, None, spec)(lay.positions, lay.axes))
    assert obj == pytest.approx(2.0 * lin + 0.5 * ang, rel=1e-12)
    fo = first_order(lay, "9", spec.error_model(), spec.states())
    assert obj == pytest.approx(2.0 * fo.mse_linear + 0.5 * 0.035**2 * fo.mse_angular, rel=1e-9)
