"""The CasADi index expressions against the numpy reference, and their derivatives against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.geometry import FacePattern, SphereParameterisation
from layout_opt.model import evaluate_model
from layout_opt.symbolic import INDEX_NAMES, compile_problem

PARAMS = [
    SphereParameterisation(12, 0.035, "single", "free"),
    SphereParameterisation(12, 0.035, "single", "tangent"),
    SphereParameterisation(12, 0.035, "dual", "tangent"),
    SphereParameterisation(12, 0.035, "dual", "free"),
    SphereParameterisation(12, 0.035, "triaxial", "free"),
    SphereParameterisation(12, 0.035, "triaxial", "aligned"),
]
# Models whose Schur complement exists generically on each parameterisation (model 11 and 12 with
# tangent axes are handled by the problem layer; model 12 needs u.r != 0).
CASES = [(p, m) for p in PARAMS for m in ("6", "9", "11", "12")
         if not (m == "12" and p.axes == "tangent") and not (m == "11" and p.axes != "tangent")]


def _ids(case):
    p, m = case
    return f"{p.units}-{p.axes}-m{m}"


@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_indices_match_numpy_evaluate(case):
    param, model = case
    rng = np.random.default_rng(7)
    c = compile_problem(param, model, (("gdop", 1.0),), ())
    for _ in range(3):
        theta = param.random(rng)
        got = c.index_values(theta)
        ref = evaluate_model(param.layout(theta), model).indices
        for name in INDEX_NAMES:
            assert got[name] == pytest.approx(getattr(ref, name), rel=1e-9), name


def test_face_pattern_indices_match_numpy():
    rng = np.random.default_rng(3)
    for pts in [(0, 1, 2, 3, 4, 5), (0, 0, 1, 2, 3, 4), (0, 2, 2, 3, 4, 5)]:
        pat = FacePattern(points=pts, size=0.02)
        c = compile_problem(pat, "9", (("gdop", 1.0),), ())
        theta = pat.random(rng)
        lay = pat.layout(theta)
        rep = evaluate_model(lay, "9")
        assert rep.valid, rep.reason  # model 9's constraint holds exactly on every pattern
        assert rep.misspecification == 0.0
        assert c.index_values(theta)["gdop"] == pytest.approx(rep.indices.gdop, rel=1e-10)


def _fd_grad(f, x, h=1e-6):
    g = np.zeros_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        g[i] = (f(x + e) - f(x - e)) / (2 * h)
    return g


DERIV_CASES = [pytest.param(c, i, id=f"{_ids(c)}-{i}") for c in CASES for i in INDEX_NAMES]


@pytest.mark.parametrize(("case", "index"), DERIV_CASES)
def test_gradient_and_hessian_match_finite_differences(case, index):
    param, model = case
    rng = np.random.default_rng(11)
    c = compile_problem(param, model, ((index, 1.0),), ())
    # a generic, non-normalised point (the derivatives hold everywhere, not only on the manifold); the
    # best conditioned of a few random draws, so that the finite differences themselves are accurate
    pts = [param.random(rng) * rng.uniform(0.7, 1.3, param.n_params) for _ in range(6)]
    theta = min(pts, key=c.value)
    f0, g = c.value_grad(theta)
    assert math.isfinite(f0)
    g_fd = _fd_grad(c.value, theta)
    assert np.allclose(g, g_fd, rtol=1e-5, atol=1e-6 * max(1.0, np.abs(g).max()))
    h = c.hessian(theta)
    assert np.allclose(h, h.T, atol=1e-9 * max(1.0, np.abs(h).max()))
    h_fd = np.array([_fd_grad(lambda t, i=i: c.value_grad(t)[1][i], theta) for i in range(theta.size)])
    assert np.allclose(h, h_fd, rtol=1e-4, atol=1e-5 * max(1.0, np.abs(h).max()))


def test_weighted_objective_and_constraints_are_traces():
    param = PARAMS[2]
    rng = np.random.default_rng(5)
    theta = param.random(rng)
    c = compile_problem(param, "6", (("gdop", 1.0), ("w_gdop", 0.5)), (("p_gdop", 0.9),))
    ind = c.index_values(theta)
    assert c.value(theta) == pytest.approx(ind["gdop"] ** 2 + 0.5 * ind["w_gdop"] ** 2, rel=1e-12)
    val, jac = c.constraints(theta)
    assert val[0] == pytest.approx(ind["p_gdop"] ** 2 - 0.81, rel=1e-12)
    fd = _fd_grad(lambda t: c.constraints(t)[0][0], theta)
    assert np.allclose(jac[0], fd, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("param", PARAMS[:5], ids=lambda p: f"{p.units}-{p.axes}")
def test_gradient_is_riemannian_at_normalised_theta(param):
    """Scale invariance: at a normalised theta the gradient is orthogonal to every normalised block."""
    rng = np.random.default_rng(2)
    c = compile_problem(param, "6", (("gdop", 1.0),), ())
    theta = param.random(rng)
    _, g = c.value_grad(theta)
    p = param.per_point
    for k in range(param.n_points):
        blk, gb = theta[p * k: p * (k + 1)], g[p * k: p * (k + 1)]
        assert abs(np.dot(blk[:3], gb[:3])) < 1e-10 * max(1, np.abs(g).max())
        for s in range(3, p, 3):
            assert abs(np.dot(blk[s:s + 3], gb[s:s + 3])) < 1e-10 * max(1, np.abs(g).max())


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), which=st.integers(0, len(PARAMS) - 1))
def test_parameterisation_round_trip_and_manifold(seed, which):
    param = PARAMS[which]
    rng = np.random.default_rng(seed)
    raw = rng.standard_normal(param.n_params)
    pos, ax = param.arrays(raw)
    # on the sphere, unit axes, the unit's structure
    assert np.allclose(np.linalg.norm(pos, axis=1), param.size)
    assert np.allclose(np.linalg.norm(ax, axis=1), 1.0)
    m = param.unit_size
    for k in range(param.n_points):
        grp = ax[m * k: m * (k + 1)]
        assert np.allclose(grp @ grp.T, np.eye(m), atol=1e-12)
        assert np.allclose(pos[m * k: m * (k + 1)], pos[m * k])
        if param.axes == "tangent":
            assert np.allclose(grp @ pos[m * k], 0.0, atol=1e-12 * param.size)
    theta = param.normalise(raw)
    assert np.allclose(param.arrays(theta)[0], pos) and np.allclose(param.arrays(theta)[1], ax)
    back = param.from_layout(param.layout(theta))
    assert np.allclose(back, theta)
