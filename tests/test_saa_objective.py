"""The SAA sensitivity objective with the first order as a control variate: exact gradient through the
fixed draws, common random numbers, the estimator against plain Monte-Carlo, the sample-size choice and
the Monte-Carlo design check (which must be able to fail)."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.sensitivity import (
    ErrorModel,
    SensitivitySetup,
    monte_carlo,
    sensitivity_function,
    sinusoidal_states,
    with_gravity,
)
from layout_opt.sensitivity.objective import saa_plan
from layout_opt.sensitivity.saa import control_variate_estimate, design_check, saa_sample_size

ROOT = Path(__file__).resolve().parents[1]
PAPER = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
STATES = with_gravity(sinusoidal_states(steps=6))
ERR = ErrorModel(scale_factor=2e-3, bias=3e-3)


def _perturbed(seed: int, pos: float = 0.004, ax: float = 0.3):
    rng = np.random.default_rng(seed)
    return PAPER.replace(positions=PAPER.positions + pos * rng.standard_normal((12, 3)),
                         axes=PAPER.axes + ax * rng.standard_normal((12, 3)))


@pytest.mark.parametrize("model", ["6", "9"])
def test_saa_gradient_matches_central_differences(model):
    setup = SensitivitySetup(ERR, STATES, model=model, method="saa", saa_samples=16, seed=2)
    f = sensitivity_function(12, 0.035, None, setup)
    p, u = ca.SX.sym("p", 12, 3), ca.SX.sym("u", 12, 3)
    lin, ang = f(p, u)
    obj = lin + ang
    grad = ca.Function("g", [p, u], [ca.gradient(obj, ca.veccat(p, u))])
    val = ca.Function("v", [p, u], [obj])
    lay = _perturbed(7)
    x0 = np.concatenate([lay.positions.ravel(order="F"), lay.axes.ravel(order="F")])
    g = np.array(grad(lay.positions, lay.axes)).ravel()

    def v(x):
        return float(val(x[:36].reshape(12, 3, order="F"), x[36:].reshape(12, 3, order="F")))

    rng = np.random.default_rng(1)
    for _ in range(4):
        d = rng.standard_normal(72)
        d[:36] *= 0.01
        h = 1e-6
        fd = (v(x0 + h * d) - v(x0 - h * d)) / (2 * h)
        assert g @ d == pytest.approx(fd, rel=2e-6, abs=1e-12)


def test_same_seed_same_answer_other_seed_other_draws():
    lay = _perturbed(3)
    vals = [float(sensitivity_function(12, 0.035, "6", SensitivitySetup(ERR, STATES, model="6", method="saa",
                                                                        seed=s))(lay.positions, lay.axes)[0])
            for s in (5, 5, 6)]
    assert vals[0] == vals[1]
    assert vals[0] != vals[2]
    ana = float(sensitivity_function(12, 0.035, "6", SensitivitySetup(ERR, STATES, model="6"))(lay.positions,
                                                                                                 lay.axes)[0])
    assert vals[0] == pytest.approx(ana, rel=1e-2)  # the remainder is small at the paper's error sizes
    assert vals[0] != ana


def test_control_variate_is_unbiased_against_plain_monte_carlo():
    # errors large enough that the first order alone is measurably wrong: the test can tell
    big = ErrorModel(position=0.006, axis=0.3, scale_factor=0.1, bias=0.01)
    cv = control_variate_estimate(PAPER, "9", big, STATES, samples=2000, seed=3)
    mc = monte_carlo(PAPER, "9", big, STATES, samples=40000, rng=11)  # the independent vectorised path
    for part in ("linear", "angular"):
        c, cs = getattr(cv, f"mse_{part}"), getattr(cv, f"mse_{part}_se")
        m, ms = getattr(mc, f"mse_{part}"), getattr(mc, f"mse_{part}_se")
        assert abs(c - m) <= 3 * np.hypot(cs, ms), part
        assert getattr(cv, f"plain_{part}_se") > 4 * cs  # the control variate removes most of the variance
    fo, m, ms = cv.first_order_linear, mc.mse_linear, mc.mse_linear_se
    assert abs(fo - m) > 5 * ms  # ... and without the remainder the same check fails


def test_sample_size_follows_the_standard_error():
    setup = SensitivitySetup(ERR, STATES, model="6", method="saa", saa_samples=10000, seed=0)
    lay = _perturbed(4)
    loose = saa_sample_size(lay, setup, rel_se=1e-2)
    tight = saa_sample_size(lay, setup, rel_se=1e-4)
    assert loose.samples == 8 and not loose.capped  # floor
    assert tight.samples > 100 and tight.expected_rel_se <= 1e-4 * (1 + 1e-9)
    capped = saa_sample_size(lay, SensitivitySetup(ERR, STATES, model="6", method="saa", saa_samples=20),
                             rel_se=1e-4)
    assert capped.samples == 20 and capped.capped and capped.expected_rel_se > 1e-4
    assert saa_plan(12, 0.035, setup).samples >= 8


def test_design_check_passes_the_same_design_and_fails_a_worse_one():
    setup = SensitivitySetup(ErrorModel(), STATES, model="6")
    same = design_check(PAPER, PAPER, setup, samples=400, seed=1)
    assert same.passed and same.excess_in_se == 0.0
    shrunk = PAPER.replace(positions=0.7 * PAPER.positions)  # shorter lever arms: larger angular errors
    worse = design_check(shrunk, PAPER, setup, samples=400, seed=1)
    assert not worse.passed and worse.excess_in_se > 1
    assert design_check(PAPER, shrunk, setup, samples=400, seed=1).passed
