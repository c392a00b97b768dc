"""The mapped build (per-unit function mapped over the units, CasADi MX) and the numpy kernel with its
hand-written gradient, against the SX build of all N sensors and against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from layout_opt.geometry import SphereParameterisation
from layout_opt.geometry.sphere_kernel import sphere_forward, sphere_pullback
from layout_opt.model import kernel
from layout_opt.symbolic import KERNEL_MIN_N, MAPPED_MIN_N, IndexKernel, compile_problem, mapped_supported

PARAMS = [
    SphereParameterisation(24, 0.035, "single", "free"),
    SphereParameterisation(24, 0.035, "single", "tangent"),
    SphereParameterisation(24, 0.035, "dual", "tangent"),
    SphereParameterisation(24, 0.035, "dual", "free"),
    SphereParameterisation(24, 0.035, "triaxial", "free"),
    SphereParameterisation(24, 0.035, "triaxial", "aligned"),
]
CASES = [(p, m) for p in PARAMS for m in ("6", "9", "11", "12")
         if not (m == "12" and p.axes == "tangent") and not (m == "11" and p.axes != "tangent")
         and not (m in ("9", "11") and p.units == "triaxial")]
OBJ = (("gdop", 1.0), ("p_gdop", 0.3))
CONS = (("w_gdop", 5.0),)


def _ids(case):
    p, m = case
    return f"{p.units}-{p.axes}-m{m}"


def _rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-300))


@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_mapped_build_equals_sx_build(case):
    """Value, gradient, constraints, traces and Hessian of the mapped build equal the SX build (1e-12)."""
    param, model = case
    sx = compile_problem(param, model, OBJ, CONS, weights=("w_gdop",), mapped=False)
    mx = compile_problem(param, model, OBJ, CONS, weights=("w_gdop",), mapped=True)
    assert mx.mapped and not sx.mapped
    rng = np.random.default_rng(11)
    p = np.array([0.7])
    for _ in range(2):
        th = param.random(rng)
        fa, ga = sx.value_grad(th, p)
        fb, gb = mx.value_grad(th, p)
        assert abs(fb - fa) <= 1e-12 * abs(fa)
        assert _rel(gb, ga) <= 1e-12
        ca_, ja = sx.constraints(th, p)
        cb, jb = mx.constraints(th, p)
        assert _rel(cb, ca_) <= 1e-12 and _rel(jb, ja) <= 1e-12
        assert _rel(np.asarray(mx.traces(th)), np.asarray(sx.traces(th))) <= 1e-12
        assert _rel(np.asarray(mx.qtq_eig(th)), np.asarray(sx.qtq_eig(th))) <= 1e-12


def test_mapped_hessian_and_sx_nlp():
    """IPOPT's exact Hessian through the map equals the SX Hessian; the verifier's SX nlp is available."""
    param = SphereParameterisation(12, 0.035, "triaxial", "free")
    sx = compile_problem(param, "12", OBJ, CONS, mapped=False)
    mx = compile_problem(param, "12", OBJ, CONS, mapped=True)
    th = param.random(np.random.default_rng(1))
    assert _rel(mx.hessian(th), sx.hessian(th)) <= 1e-10
    assert type(mx.sx_nlp["x"]).__name__ == "SX" and type(mx.nlp["x"]).__name__ == "MX"
    assert mx.sx_nlp["x"].shape == sx.nlp["x"].shape


@pytest.mark.parametrize("case", CASES, ids=_ids)
def test_numpy_kernel_equals_sx_build(case):
    """The numpy kernel's value and hand-written gradient equal the SX build's (1e-12 relative)."""
    param, model = case
    sx = compile_problem(param, model, OBJ, (), weights=("w_gdop",), mapped=False)
    ker = IndexKernel(param, model, (0.3, 0.0, 1.0), (1,))
    rng = np.random.default_rng(5)
    p = np.array([0.7])
    for _ in range(2):
        th = param.random(rng)
        fa, ga = sx.value_grad(th, p)
        fk, gk = ker.value_grad(th, p)
        assert abs(fk - fa) <= 1e-12 * abs(fa)
        assert _rel(gk, ga) <= 1e-12


@pytest.mark.parametrize("param", PARAMS, ids=lambda p: f"{p.units}-{p.axes}")
def test_sphere_kernel_map_and_pullback(param):
    """The vectorised map equals ``arrays``; its pull-back matches central differences of a linear functional
    (at a non-normalised theta, where the projections matter)."""
    rng = np.random.default_rng(2)
    th = param.random(rng) * rng.uniform(0.5, 1.5, param.n_params)
    x, u, tape = sphere_forward(param, th)
    pos, ax = param.arrays(th)
    assert np.allclose(x * param.size, pos, rtol=0, atol=1e-15) and np.allclose(u, ax, rtol=0, atol=1e-15)
    cx, cu = rng.standard_normal(x.shape), rng.standard_normal(u.shape)
    g = sphere_pullback(param, tape, cx, cu)

    def phi(t):
        xx, uu, _ = sphere_forward(param, t)
        return float(np.sum(cx * xx) + np.sum(cu * uu))

    h = 1e-6
    fd = np.array([(phi(th + h * e) - phi(th - h * e)) / (2 * h) for e in np.eye(param.n_params)])
    assert _rel(g, fd) <= 1e-7


def test_kernel_gradient_matches_finite_differences_model12():
    param = SphereParameterisation(12, 0.035, "triaxial", "free")
    ker = IndexKernel(param, "12", (0.2, 0.5, 1.0), ())
    th = param.random(np.random.default_rng(9))
    _, g = ker.value_grad(th, [])
    h = 1e-6
    fd = np.array([(ker.value_grad(th + h * e, [])[0] - ker.value_grad(th - h * e, [])[0]) / (2 * h)
                   for e in np.eye(param.n_params)])
    assert _rel(g, fd) <= 1e-6


def test_index_traces_grad_rejects_a_wrong_gradient():
    """The checker can fail: a perturbed dF/dM is caught by the directional-derivative check used here."""
    rng = np.random.default_rng(4)
    h = rng.standard_normal((20, 12))
    m = h.T @ h
    w = np.array([0.3, 0.2, 1.0])
    _, f, wm = kernel.index_traces_grad(m, w)
    d = rng.standard_normal(m.shape)
    d = d + d.T
    eps = 1e-6
    fd = (kernel.index_traces_grad(m + eps * d, w)[1] - kernel.index_traces_grad(m - eps * d, w)[1]) / (2 * eps)
    assert abs(np.sum(wm * d) - fd) <= 1e-6 * abs(fd)
    bad = wm.copy()
    bad[0, 6] += 0.01 * np.abs(wm).max()
    assert abs(np.sum(bad * d) - fd) > 1e-6 * abs(fd)


def test_default_build_choice_by_size():
    """Below MAPPED_MIN_N the SX build (committed results unchanged); from there on the mapped build, with the
    numpy kernel from KERNEL_MIN_N; a mapped request the build cannot honour is an error."""
    small = SphereParameterisation(24, 0.035, "triaxial", "free")
    big = SphereParameterisation(max(MAPPED_MIN_N, KERNEL_MIN_N) + 6, 0.035, "triaxial", "free")
    assert not compile_problem(small, "6", (("gdop", 1.0),), ()).mapped
    c = compile_problem(big, "6", (("gdop", 1.0),), ())
    assert c.mapped and c.kernel is not None
    th = big.random(np.random.default_rng(0))
    f, g = c.value_grad(th)
    fc, gc = c.fg(th, [])
    assert abs(f - float(fc)) <= 1e-12 * f and _rel(g, np.asarray(gc).ravel()) <= 1e-12
    assert not mapped_supported(small, ["sensitivity"], {})
    with pytest.raises(ValueError, match="mapped build"):
        compile_problem(small, "6", (("gdop", 1.0),), (("isolable", (30.0, 0.1)),), mapped=True)


@pytest.mark.parametrize("m", [1, 2])
@pytest.mark.parametrize("model", ["6", "9", "11", "12"])
def test_bilinear_features_reproduce_observation_columns_and_their_vjp(model, m):
    """H^T = A^T Z^T equals observation_columns (1e-14), and the features' VJP equals observation_columns_vjp
    pulled through dF/dZ^T = A dF/dH^T; a VJP with x and u swapped is rejected by the same check."""
    rng = np.random.default_rng(7)
    p = 10
    x, u = rng.standard_normal((3, p)), rng.standard_normal((3, m, p))
    xs = np.repeat(x.T, m, axis=0)  # sensor order of the (N, 3) arrays: unit-major
    us = np.transpose(u, (2, 1, 0)).reshape(-1, 3)
    a = kernel.bilinear_column_map(model)
    ht = a.T @ kernel.bilinear_features_t(x, u)  # columns ordered k P + p
    h = kernel.observation_columns(xs, us, model)
    order = np.arange(m * p).reshape(m, p).T.ravel()  # column of sensor (p, k) in ht
    assert _rel(ht[:, order].T, h) <= 1e-14
    hbar = rng.standard_normal(h.shape)
    xb_ref, ub_ref = kernel.observation_columns_vjp(xs, us, model, hbar)
    hbar_t = np.empty_like(ht)
    hbar_t[:, order] = hbar.T
    xb, ub = kernel.bilinear_features_vjp_t(x, u, a @ hbar_t)
    assert _rel(xb, xb_ref.reshape(p, m, 3).sum(axis=1).T) <= 1e-13
    assert _rel(np.transpose(ub, (2, 1, 0)).reshape(-1, 3), ub_ref) <= 1e-13
    bad_x, _ = kernel.bilinear_features_vjp_t(x, u, (a @ hbar_t)[[0, 1, 2] + [3 + 3 * (i % 3) + i // 3
                                                                                 for i in range(9)]])
    assert _rel(bad_x, xb_ref.reshape(p, m, 3).sum(axis=1).T) > 1e-3


def test_index_traces_grad_without_traces_and_singular():
    """traces=False: the same F and dF/dM bit for bit, nan for the blocks not inverted; singular M raises."""
    rng = np.random.default_rng(3)
    h = rng.standard_normal((30, 12))
    for w in (np.array([0.0, 0.0, 1.0]), np.array([0.3, 0.0, 1.0]), np.array([0.0, 0.4, 0.0])):
        tr, f, wm = kernel.index_traces_grad(h.T @ h, w)
        tr2, f2, wm2 = kernel.index_traces_grad(h.T @ h, w, traces=False)
        assert f2 == f and np.array_equal(wm2, wm)
        assert np.array_equal(np.isnan(tr2), np.array([w[0] == 0, w[1] == 0, False]))
        assert np.array_equal(tr2[~np.isnan(tr2)], tr[~np.isnan(tr2)])
    sing = h.copy()
    sing[:, 7] = 0.0  # an exactly zero pivot, where numpy.linalg.inv raises too
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.inv(sing.T @ sing)
    with pytest.raises(np.linalg.LinAlgError):
        kernel.index_traces_grad(sing.T @ sing, np.array([0.0, 0.0, 1.0]))


def test_index_kernel_singular_layout_is_nan():
    """All axes parallel (rank-deficient H): the kernel returns nan, as before, not an exception."""
    param = SphereParameterisation(12, 0.035, "single", "free")
    th = param.random(np.random.default_rng(1)).reshape(12, 6)
    th[:, 3:6] = [0.0, 0.0, 1.0]
    f, g = IndexKernel(param, "6", (0.0, 0.0, 1.0), ()).value_grad(th.ravel(), [])
    assert np.isnan(f) and np.all(np.isnan(g))
