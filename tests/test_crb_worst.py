"""The worst-case design terms: the CasADi expression against the numpy analysis, its exact gradient against
finite differences, and the true worst case against a dense independent check."""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.crb.bound import crb
from layout_opt.crb.worst import (
    CRBTermSpec,
    direction_values,
    hemisphere_directions,
    smooth_max,
    true_worst_case,
    worst_case_expression,
    worst_case_function,
)
from layout_opt.model import Layout

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"


def sphere_layout(seed: int, n: int = 12, size: float = 0.035) -> Layout:
    rng = np.random.default_rng(seed)
    x = rng.standard_normal((n, 3))
    return Layout(name=f"sphere-{seed}", size=size, positions=size * x / np.linalg.norm(x, axis=1)[:, None],
                  axes=rng.standard_normal((n, 3)))


SPEC = CRBTermSpec(omega=2.0, sigma=0.01, weights=(1.0, 0.5, 2.0), n_directions=24, beta=40.0)


def _reference_values(layout: Layout, dirs: np.ndarray, term: str, spec: CRBTermSpec) -> np.ndarray:
    """The same term from the pseudo-inverse analysis of layout_opt.crb.bound (an independent path)."""
    out = []
    for d in dirs:
        res = crb(layout, spec.omega * d, sigma=spec.sigma)
        if term == "crb_f_alpha_worst":
            out.append(res.tau_f_alpha)
        else:
            wf, wa, ww = spec.weights
            out.append(wf * res.trace_f + wa * res.trace_alpha + ww * res.trace_omega)
    return np.array(out)


@pytest.mark.parametrize("term", ["crb_worst", "crb_f_alpha_worst"])
@pytest.mark.parametrize("seed", [0, 1])
def test_casadi_value_equals_the_numpy_analysis(term, seed):
    lay = sphere_layout(seed)
    fun = worst_case_function(lay.n, size=lay.size, term=term, spec=SPEC)
    smooth, mx, per = (np.array(v).ravel() for v in fun(lay.positions, lay.axes))
    dirs = hemisphere_directions(SPEC.n_directions)
    ref = _reference_values(lay, dirs, term, SPEC)
    np.testing.assert_allclose(per, ref, rtol=1e-9)
    assert mx[0] == pytest.approx(ref.max(), rel=1e-9)
    np.testing.assert_allclose(smooth, smooth_max(ref, SPEC.beta), rtol=1e-9)
    # the same code on numpy arrays
    np_smooth, np_max, np_per = worst_case_expression(lay.positions, lay.axes, size=lay.size, term=term, spec=SPEC)
    np.testing.assert_allclose(np_per, ref, rtol=1e-9)
    assert ref.max() <= smooth[0] <= ref.max() * SPEC.n_directions ** (1 / SPEC.beta)
    # the mapped (MX over one symbolic direction) variant is the same function
    mapped = worst_case_function(lay.n, size=lay.size, term=term, spec=SPEC, mapped=True)
    m_smooth, _, m_per = (np.array(v).ravel() for v in mapped(lay.positions, lay.axes))
    np.testing.assert_allclose(m_per, ref, rtol=1e-9)
    np.testing.assert_allclose(m_smooth, smooth, rtol=1e-12)


@pytest.mark.parametrize("term", ["crb_worst", "crb_f_alpha_worst"])
def test_casadi_gradient_matches_central_differences(term):
    lay = sphere_layout(3)
    pos = ca.SX.sym("r", lay.n, 3)
    ax = ca.SX.sym("u", lay.n, 3)
    smooth = worst_case_expression(pos, ax, size=lay.size, term=term, spec=SPEC)[0]
    grad = ca.Function("g", [pos, ax], [ca.gradient(smooth, pos), ca.gradient(smooth, ax)])
    g_pos, g_ax = (np.array(v) for v in grad(lay.positions, lay.axes))

    def value(p, u):
        return float(worst_case_expression(p, u, size=lay.size, term=term, spec=SPEC)[0])

    rng = np.random.default_rng(0)
    for _ in range(3):
        dp = rng.standard_normal(lay.positions.shape) * lay.size
        du = rng.standard_normal(lay.axes.shape)
        h = 1e-6
        fd = (value(lay.positions + h * dp, lay.axes + h * du)
              - value(lay.positions - h * dp, lay.axes - h * du)) / (2 * h)
        exact = float(np.sum(g_pos * dp) + np.sum(g_ax * du))
        assert exact == pytest.approx(fd, rel=1e-5, abs=1e-9 * abs(value(lay.positions, lay.axes)))
    # and the check can fail: a gradient with one entry wrong is rejected
    bad = g_pos.copy()
    bad[0, 0] += 10 * max(1.0, abs(bad[0, 0]))
    dp = np.zeros_like(bad)
    dp[0, 0] = lay.size
    fd = (value(lay.positions + 1e-6 * dp, lay.axes) - value(lay.positions - 1e-6 * dp, lay.axes)) / 2e-6
    assert abs(float(np.sum(bad * dp)) - fd) > 1e-3 * abs(fd) + 1e-12


def test_direction_sign_is_immaterial():
    lay = sphere_layout(4)
    d = hemisphere_directions(10)
    for term in ("crb_worst", "crb_f_alpha_worst"):
        np.testing.assert_allclose(direction_values(lay.positions, lay.axes, d, size=lay.size, term=term, spec=SPEC),
                                   direction_values(lay.positions, lay.axes, -d, size=lay.size, term=term, spec=SPEC),
                                   rtol=1e-10)


@pytest.mark.parametrize("term", ["crb_worst", "crb_f_alpha_worst"])
def test_true_worst_case_is_the_worst_over_an_independent_dense_check(term):
    lay = sphere_layout(5)
    spec = CRBTermSpec(omega=1.0)
    wc = true_worst_case(lay, term=term, spec=spec, n_grid=2048)
    assert wc.n_directions >= 2000
    # the value is attained at the reported direction ...
    at = direction_values(lay.positions, lay.axes, wc.direction[None, :], size=lay.size, term=term, spec=spec)[0]
    assert at == pytest.approx(wc.value, rel=1e-12)
    # ... and no direction of a random dense set (not the search grid) exceeds it
    rng = np.random.default_rng(1)
    check = rng.standard_normal((5000, 3))
    check /= np.linalg.norm(check, axis=1)[:, None]
    vals = direction_values(lay.positions, lay.axes, check, size=lay.size, term=term, spec=spec)
    assert vals.max() <= wc.value * (1 + 1e-9)
    assert wc.value >= wc.grid_value
    # the 64-direction set of the smoothed term does not see more than the truth
    sampled = direction_values(lay.positions, lay.axes, hemisphere_directions(64), size=lay.size, term=term, spec=spec)
    assert sampled.max() <= wc.value * (1 + 1e-12)


def test_worst_case_of_the_paper_layout():
    """Decoupled (f, alpha): tau_f_alpha = GDOP^2 = 1.5 in every direction; blind about a body axis:
    crb_worst is infinite, attained on a body axis."""
    lay = load_layout(LAYOUTS / "paper-spherical-12.yaml")
    tau = true_worst_case(lay, term="crb_f_alpha_worst", n_grid=512)
    assert tau.value == pytest.approx(1.5, rel=1e-9)
    full = true_worst_case(lay, term="crb_worst", n_grid=512)
    assert math.isinf(full.value)
    assert np.max(np.abs(full.direction)) == pytest.approx(1.0)


def test_spec_validation():
    with pytest.raises(ValueError, match="omega must be a positive rate"):
        CRBTermSpec(omega=0.0)
    with pytest.raises(ValueError, match="weights must be three non-negative numbers"):
        CRBTermSpec(weights=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="beta must be positive"):
        CRBTermSpec(beta=-1.0)
    with pytest.raises(ValueError, match="unknown term"):
        direction_values(np.zeros((6, 3)), np.eye(3).repeat(2, axis=0), np.eye(3), size=1.0, term="gdop",
                         spec=CRBTermSpec())
