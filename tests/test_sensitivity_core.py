"""Installation-error sensitivity: geometry of the perturbation, readings, first order vs Monte-Carlo."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.config.layout_file import load_layout
from layout_opt.model import Layout, specific_force_field
from layout_opt.sensitivity import (
    ErrorModel,
    Installation,
    MotionStates,
    _cos_sinc,
    _MCKernel,
    constant_states,
    draw_installation,
    estimation_errors,
    first_order,
    first_order_remainder_bound,
    monte_carlo,
    nominal_readings,
    perturbed_axes,
    reading_errors,
    sinusoidal_states,
    tangent_frame,
    true_readings,
    with_gravity,
)

ROOT = Path(__file__).resolve().parents[1]
PAPER = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
WANG = load_layout(ROOT / "problems" / "layouts" / "wang-edges-12.yaml")


def _generic_layout(seed: int = 7, n: int = 14) -> Layout:
    """A layout with no special structure (every model is misspecified or exact only by accident)."""
    rng = np.random.default_rng(seed)
    return Layout("generic", 0.035, 0.035 * rng.uniform(-1, 1, (n, 3)), rng.standard_normal((n, 3)))


def _state_sets():
    base = sinusoidal_states(steps=40)
    return {"sinusoid": base, "sinusoid+g": with_gravity(base),
            "constant": constant_states([((5, 5, 5), (5, 5, 5), (1.0, -0.5, 2.0))])}


vec = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)


# ---------------------------------------------------------------------------------------------------
# geometry
# ---------------------------------------------------------------------------------------------------
def test_frame_of_a_tangent_axis_is_mounting_plane_and_normal():
    t1, t2 = tangent_frame(PAPER.positions, PAPER.axes)
    rhat = PAPER.positions / np.linalg.norm(PAPER.positions, axis=1, keepdims=True)
    np.testing.assert_allclose(t1, np.cross(rhat, PAPER.axes), atol=1e-15)
    np.testing.assert_allclose(t2, rhat, atol=1e-15)  # beta tilts the axis toward the outward normal


@settings(max_examples=60, deadline=None)
@given(vec, vec)
def test_frame_is_orthonormal_with_the_axis(r, u):
    r, u = np.array([r]), np.array([u])
    if np.linalg.norm(u) < 1e-3:
        u = np.array([[0.0, 0.0, 1.0]])
    u = u / np.linalg.norm(u)
    t1, t2 = tangent_frame(r, u)
    m = np.stack([u[0], t1[0], t2[0]])
    np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(m) == pytest.approx(1.0)  # right-handed (u, t1, t2)


def test_frame_fallback_for_axis_along_lever_arm_and_origin():
    r = np.array([[0.0, 0.0, 0.02], [0.0, 0.0, 0.0], [0.03, 0.0, 0.0]])
    u = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    t1, t2 = tangent_frame(r, u)
    np.testing.assert_allclose(t1[0], np.cross([1.0, 0, 0], u[0]))  # e_x reference
    np.testing.assert_allclose(t1[2], np.cross([0.0, 1, 0], u[2]))  # |u_x| >= 0.9: e_y reference
    for i in range(3):
        assert abs(t1[i] @ u[i]) < 1e-15 and abs(np.linalg.norm(t1[i]) - 1) < 1e-15


@settings(max_examples=80, deadline=None)
@given(st.floats(0.0, 30.0, allow_nan=False))
def test_cos_sinc_series_matches_trig(q):
    for arr in (np.array([q]), np.array([q, q / 7, 0.0]), np.array([q * 1e-6])):
        c, s = _cos_sinc(arr)
        th = np.sqrt(arr)
        np.testing.assert_allclose(c, np.cos(th), rtol=0, atol=2e-16 * max(1.0, arr.max()))
        ref = np.where(th > 0, np.sin(th) / np.where(th > 0, th, 1), 1.0)
        np.testing.assert_allclose(s, ref, rtol=0, atol=2e-16 * max(1.0, arr.max()))


@settings(max_examples=50, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))
def test_perturbed_axis_is_an_exact_rotation_by_theta(al, be):
    t1, t2 = tangent_frame(PAPER.positions, PAPER.axes)
    ang = np.tile([al, be], (PAPER.n, 1))
    ut = perturbed_axes(PAPER.axes, t1, t2, ang)
    np.testing.assert_allclose(np.linalg.norm(ut, axis=1), 1.0, atol=1e-15)
    theta = math.hypot(al, be)
    cosang = np.clip(np.einsum("ij,ij->i", ut, PAPER.axes), -1, 1)
    np.testing.assert_allclose(np.arccos(cosang), theta, atol=1e-7)
    # direction of the tilt: alpha t1 + beta t2
    if theta > 1e-6:
        d = ut - np.cos(theta) * PAPER.axes
        np.testing.assert_allclose(d / np.linalg.norm(d, axis=1, keepdims=True),
                                   (al * t1 + be * t2) / theta, atol=1e-9)


def test_alpha_stays_in_the_mounting_plane_beta_leaves_it():
    t1, t2 = tangent_frame(PAPER.positions, PAPER.axes)
    rhat = PAPER.positions / np.linalg.norm(PAPER.positions, axis=1, keepdims=True)
    ua = perturbed_axes(PAPER.axes, t1, t2, np.tile([0.01, 0.0], (PAPER.n, 1)))
    ub = perturbed_axes(PAPER.axes, t1, t2, np.tile([0.0, 0.01], (PAPER.n, 1)))
    np.testing.assert_allclose(np.einsum("ij,ij->i", ua, rhat), 0.0, atol=1e-16)
    np.testing.assert_allclose(np.einsum("ij,ij->i", ub, rhat), math.sin(0.01), rtol=1e-14)


# ---------------------------------------------------------------------------------------------------
# motion states and readings
# ---------------------------------------------------------------------------------------------------
def test_rate_matrix_and_z_vector_reproduce_the_field():
    sts = _state_sets()["constant"]
    rng = np.random.default_rng(1)
    r = rng.standard_normal((5, 3))
    u = rng.standard_normal((5, 3))
    g = sts.rate_matrices()[0]
    field = specific_force_field(r, sts.specific_force[0], sts.angular_acceleration[0], sts.angular_velocity[0])
    np.testing.assert_allclose(sts.specific_force[0] + r @ g.T, field, atol=1e-13)
    rows = np.concatenate([u, np.einsum("nc,nj->njc", u, r).reshape(5, 9)], axis=1)  # [u, vec(u r^T)]
    np.testing.assert_allclose(rows @ sts.z_vectors()[0], np.einsum("ij,ij->i", u, field), atol=1e-13)


def test_sinusoid_rate_is_the_integral_of_the_angular_acceleration():
    s = sinusoidal_states(steps=20001, duration=1.0, endpoint=True, initial_rate=(0.3, 0, -1))
    w, a, t = s.angular_velocity, s.angular_acceleration, s.times
    np.testing.assert_allclose(np.gradient(w, t, axis=0)[1:-1], a[1:-1], atol=1e-5)
    np.testing.assert_allclose(w[0], [0.3, 0, -1])
    np.testing.assert_allclose(np.abs(s.specific_force).max(axis=0), [0.1, 0.5, 0.2], rtol=1e-6)
    np.testing.assert_allclose(np.abs(a).max(axis=0), [10, 5, 5], rtol=1e-6)


def test_gravity_adds_standard_gravity_along_the_stated_axis():
    s = with_gravity(constant_states([((0, 0, 0), (0, 0, 0))]), direction=(0, 2.0, 0))
    np.testing.assert_allclose(s.specific_force, [[0, 9.80665, 0]], rtol=1e-15)  # standard gravity, not 9.81
    with pytest.raises(ValueError, match="non-zero"):
        with_gravity(s, direction=(0, 0, 0))


def test_states_and_error_model_are_validated():
    with pytest.raises(ValueError, match=r"specific_force must have shape \(S, 3\)"):
        MotionStates(np.zeros((2, 2)), np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="disagree in length"):
        MotionStates(np.zeros((2, 3)), np.zeros((3, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="position error must be a non-negative finite number, got -1"):
        ErrorModel(position=-1)
    with pytest.raises(ValueError, match="distribution must be one of uniform, normal, got 'cauchy'"):
        ErrorModel(distribution="cauchy")


@pytest.mark.parametrize("layout", [PAPER, WANG, _generic_layout()], ids=["paper", "wang", "generic"])
def test_zero_errors_give_the_nominal_readings(layout):
    sts = _state_sets()["sinusoid+g"]
    inst = Installation.single(layout.n)
    np.testing.assert_allclose(true_readings(layout, inst, sts)[0], nominal_readings(layout, sts), atol=1e-13)


@pytest.mark.parametrize("model", ["6", "9", "11", "12"])
def test_zero_errors_decode_exactly_on_the_paper_layout(model):
    for sts in _state_sets().values():
        e = estimation_errors(PAPER, model, Installation.single(PAPER.n), sts)
        assert np.abs(e).max() < 1e-11


def test_model_6_is_handed_the_true_rate_and_is_exact_on_any_layout():
    lay = _generic_layout()
    sts = _state_sets()["constant"]
    assert np.abs(estimation_errors(lay, "6", Installation.single(lay.n), sts)).max() < 1e-11


def test_misspecified_model_has_the_first_order_bias_exactly():
    lay = _generic_layout()  # squared-rate coefficients are not zero: model 9 is misspecified
    sts = _state_sets()["constant"]
    e = estimation_errors(lay, "9", Installation.single(lay.n), sts)[0, 0]
    fo = first_order(lay, "9", ErrorModel(position=0, axis=0), sts)
    assert fo.bias_mse_linear > 1e-6
    assert fo.mse_linear == pytest.approx(float(np.sum(e[:3] ** 2)), rel=1e-10)
    assert fo.mse_angular == pytest.approx(float(np.sum(e[3:] ** 2)), rel=1e-10)


def test_position_error_enters_exactly_linearly():
    """u . s(r + dr) - u . s(r) = u^T G dr (exact: the field is affine in r)."""
    sts = _state_sets()["constant"]
    dr = np.random.default_rng(3).uniform(-1e-3, 1e-3, (PAPER.n, 3))
    e = reading_errors(PAPER, Installation.single(PAPER.n, position=dr), sts)[0, 0]
    g = sts.rate_matrices()[0]
    np.testing.assert_allclose(e, np.einsum("ic,cj,ij->i", PAPER.axes, g, dr), atol=1e-15)
    # and the paper's Fig. 2 value: A1 (axis z at (a, 0, 0)) reads u.(alpha x dr) when w = 0
    s0 = constant_states([((5, 5, 5), (5, 5, 5), (0, 0, 0))])
    d = np.zeros((PAPER.n, 3))
    d[0] = [-1e-3, 1e-3, 0.7e-3]
    e0 = reading_errors(PAPER, Installation.single(PAPER.n, position=d), s0)[0, 0, 0]
    assert e0 == pytest.approx(np.cross([5, 5, 5], d[0])[2]) and abs(e0) == pytest.approx(0.01)


def test_first_order_reading_error_is_the_derivative():
    """(A(eps x) - A(0)) / eps -> du.s + u^T G dr + k u.s + b, central differences."""
    sts = _state_sets()["sinusoid+g"]
    lay = WANG
    rng = np.random.default_rng(4)
    dr, ang = rng.standard_normal((lay.n, 3)), rng.standard_normal((lay.n, 2))
    k, b = rng.standard_normal(lay.n), rng.standard_normal(lay.n)
    eps = 1e-6

    def a(t):
        return true_readings(lay, Installation.single(lay.n, position=t * dr, angles=t * ang, scale=t * k,
                                                      bias=t * b), sts)[0]

    fd = (a(eps) - a(-eps)) / (2 * eps)
    t1, t2 = tangent_frame(lay.positions, lay.axes)
    du = ang[:, :1] * t1 + ang[:, 1:] * t2
    g = sts.rate_matrices()
    lin = np.empty_like(fd)
    for s in range(sts.n):
        field = specific_force_field(lay.positions, sts.specific_force[s], sts.angular_acceleration[s],
                                     sts.angular_velocity[s])
        us = np.einsum("ij,ij->i", lay.axes, field)
        lin[s] = np.einsum("ij,ij->i", du, field) + np.einsum("ic,cj,ij->i", lay.axes, g[s], dr) + k * us + b
    np.testing.assert_allclose(fd, lin, atol=1e-7 * np.abs(lin).max())


# ---------------------------------------------------------------------------------------------------
# vectorised Monte-Carlo
# ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dist", ["uniform", "normal"])
@pytest.mark.parametrize("model", ["6", "9", "12"])
def test_vectorised_kernel_equals_the_reference_per_sample(dist, model):
    lay = _generic_layout(n=13)
    err = ErrorModel(position=2e-3, axis=0.05, distribution=dist, scale_factor=3e-3, bias=0.01)
    sts = _state_sets()["sinusoid+g"]
    inst = draw_installation(err, lay.n, 9, 11)
    ref = estimation_errors(lay, model, inst, sts)  # (K, S, 6)
    vals = np.concatenate([inst.position, inst.angles, inst.scale[..., None], inst.bias[..., None]], axis=2)
    mag = np.array([err.position] * 3 + [err.axis] * 2 + [err.scale_factor, err.bias])
    raw = (vals / mag + 1) / 2 if dist == "uniform" else vals / mag  # the kernel's unit draws
    fast = _MCKernel(lay, model, err, sts).errors_of(np.ascontiguousarray(raw.transpose(1, 2, 0)))
    np.testing.assert_allclose(fast.transpose(2, 1, 0), ref, atol=1e-12 * np.abs(ref).max())


def test_monte_carlo_is_deterministic_per_seed():
    sts = _state_sets()["sinusoid"]
    a = monte_carlo(PAPER, "9", ErrorModel(), sts, samples=500, rng=5)
    b = monte_carlo(PAPER, "9", ErrorModel(), sts, samples=500, rng=5)
    c = monte_carlo(PAPER, "9", ErrorModel(), sts, samples=500, rng=6)
    assert a.mse_linear == b.mse_linear and a.component_mse == b.component_mse
    assert c.mse_linear != a.mse_linear
    assert a.seed == 5


def test_monte_carlo_reading_variance_matches_first_order_per_sensor():
    """E[dA_i^2] per accelerometer, independent of the decoder."""
    sts = constant_states([((1, -2, 9.80665), (5, 5, 5), (1, 1, 1))])
    err = ErrorModel()
    inst = draw_installation(err, WANG.n, 40000, 9)
    e = reading_errors(WANG, inst, sts)[:, 0, :]
    mc, se = (e**2).mean(axis=0), (e**2).std(axis=0) / math.sqrt(e.shape[0])
    fo = first_order(WANG, "9", err, sts).reading_variance
    assert np.all(np.abs(mc - fo) <= 4 * se + 1e-3 * fo)


CASES = [
    (PAPER, "9", "sinusoid"), (PAPER, "9", "sinusoid+g"), (PAPER, "6", "constant"),
    (WANG, "9", "sinusoid+g"), (WANG, "6", "constant"), (_generic_layout(), "12", "sinusoid+g"),
]


@pytest.mark.parametrize(("layout", "model", "states"), CASES,
                         ids=[f"{c[0].name}-m{c[1]}-{c[2]}" for c in CASES])
def test_first_order_agrees_with_monte_carlo_at_the_paper_errors(layout, model, states):
    """|MC - FO| <= 3 s.e. + the rigorous first-order remainder bound (uniform errors)."""
    sts = _state_sets()[states]
    err = ErrorModel(scale_factor=1e-3, bias=5e-3)
    mc = monte_carlo(layout, model, err, sts, samples=20000, rng=2)
    fo = first_order(layout, model, err, sts)
    bl, ba = first_order_remainder_bound(layout, model, err, sts)
    assert abs(mc.mse_linear - fo.mse_linear) <= 3 * mc.mse_linear_se + bl
    assert abs(mc.mse_angular - fo.mse_angular) <= 3 * mc.mse_angular_se + ba
    # the bound is informative at these magnitudes (a few per cent of the figure), so the test can fail
    assert bl < 0.1 * fo.mse_linear and ba < 0.1 * fo.mse_angular
    for j in range(6):
        assert abs(mc.component_mse[j] - fo.component_mse[j]) <= 3 * mc.component_mse_se[j] + max(bl, ba)


def test_a_wrong_variance_would_be_caught():
    """Normal errors with sigma d have 3x the variance of uniform on +-d: the test sees the factor."""
    sts = _state_sets()["sinusoid+g"]
    uni = first_order(PAPER, "9", ErrorModel(), sts)
    nor = first_order(PAPER, "9", ErrorModel(distribution="normal"), sts)
    assert nor.mse_linear == pytest.approx(3 * uni.mse_linear, rel=1e-12)
    mc = monte_carlo(PAPER, "9", ErrorModel(distribution="normal"), sts, samples=20000, rng=3)
    assert abs(mc.mse_linear - nor.mse_linear) < 4 * mc.mse_linear_se + 0.02 * nor.mse_linear
    assert abs(mc.mse_linear - uni.mse_linear) > 50 * mc.mse_linear_se


def test_position_only_errors_are_exactly_first_order():
    sts = _state_sets()["sinusoid"]
    err = ErrorModel(position=5e-3, axis=0.0)
    mc = monte_carlo(PAPER, "9", err, sts, samples=20000, rng=4)
    fo = first_order(PAPER, "9", err, sts)
    assert first_order_remainder_bound(PAPER, "9", err, sts) == (0.0, 0.0)
    assert abs(mc.mse_angular - fo.mse_angular) <= 3.5 * mc.mse_angular_se


def test_first_order_departs_at_large_errors():
    """At 80x the paper's errors (0.8 rad, 80 mm) the exact MSE is clearly off the first-order one."""
    sts = with_gravity(sinusoidal_states(steps=30))
    err = ErrorModel(position=0.08, axis=0.8)
    mc = monte_carlo(PAPER, "9", err, sts, samples=8000, rng=8)
    fo = first_order(PAPER, "9", err, sts)
    assert abs(mc.mse_angular - fo.mse_angular) > 6 * mc.mse_angular_se
    assert abs(mc.mse_linear - fo.mse_linear) > 6 * mc.mse_linear_se
    # while at the paper's errors the same check holds within the standard error plus remainder
    small = monte_carlo(PAPER, "9", ErrorModel(), sts, samples=8000, rng=8)
    fo_s = first_order(PAPER, "9", ErrorModel(), sts)
    assert abs(small.mse_angular - fo_s.mse_angular) < 3 * small.mse_angular_se + \
        first_order_remainder_bound(PAPER, "9", ErrorModel(), sts)[1]


def test_gravity_makes_the_axis_error_dominate():
    """Without gravity the position error dominates w' (paper's Fig. 5); with gravity the axis error."""
    base = sinusoidal_states(steps=50)
    pos, ax = ErrorModel(axis=0.0), ErrorModel(position=0.0)
    off = [first_order(PAPER, "9", e, base).mse_angular for e in (pos, ax)]
    on = [first_order(PAPER, "9", e, with_gravity(base)).mse_angular for e in (pos, ax)]
    assert off[0] > off[1] and on[1] > 10 * on[0]


def test_monte_carlo_rejects_too_few_samples():
    with pytest.raises(ValueError, match="samples must be >= 2"):
        monte_carlo(PAPER, "9", ErrorModel(), _state_sets()["constant"], samples=1)


def test_streamed_statistics_equal_the_direct_ones_on_the_same_draws():
    """Block-merged mean / standard error == numpy's on the per-sample values (last block shorter)."""
    sts = with_gravity(sinusoidal_states(steps=7))
    err = ErrorModel(distribution="normal")
    r = monte_carlo(WANG, "9", err, sts, samples=3001, rng=1, chunk=200)
    gen, ker, vals, done = np.random.default_rng(1), _MCKernel(WANG, "9", err, sts), [], 0
    while done < 3001:
        m = min(200, 3001 - done)
        e = ker.errors_of(ker.draw(gen, np.empty((WANG.n, 5, m))))
        vals.append(np.einsum("jsk,jsk->kj", e, e) / sts.n)
        done += m
    v = np.concatenate(vals)
    for got, x in ((r.mse_linear, v[:, :3].sum(1)), (r.mse_angular, v[:, 3:].sum(1))):
        assert got == pytest.approx(x.mean(), rel=1e-12)
    assert r.mse_angular_se == pytest.approx(v[:, 3:].sum(1).std(ddof=1) / math.sqrt(3001), rel=1e-10)
    np.testing.assert_allclose(r.component_mse_se, v.std(axis=0, ddof=1) / math.sqrt(3001), rtol=1e-10)


@pytest.mark.parametrize("states", ["sinusoid", "sinusoid+g"])
def test_remainder_bound_holds_for_normal_errors(states):
    sts = _state_sets()[states]
    err = ErrorModel(distribution="normal", scale_factor=1e-3)
    mc = monte_carlo(WANG, "9", err, sts, samples=20000, rng=12)
    fo = first_order(WANG, "9", err, sts)
    bl, ba = first_order_remainder_bound(WANG, "9", err, sts)
    assert abs(mc.mse_linear - fo.mse_linear) <= 3 * mc.mse_linear_se + bl
    assert abs(mc.mse_angular - fo.mse_angular) <= 3 * mc.mse_angular_se + ba
    assert bl < 0.2 * fo.mse_linear and ba < 0.2 * fo.mse_angular
