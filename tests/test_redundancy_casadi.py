"""CasADi fault-tolerance objectives against the numpy analysis and finite differences."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from layout_opt.model import Layout, evaluate_model
from layout_opt.redundancy import (
    failure_analysis,
    isolability_function,
    pair_indices,
    parity_analysis,
    single_failure_gdop,
    worst_single_failure_gdop_function,
)


def random_layout(seed: int, n: int, size: float = 0.04) -> Layout:
    rng = np.random.default_rng(seed)
    pos = rng.normal(size=(n, 3))
    pos *= size / np.linalg.norm(pos, axis=1, keepdims=True)
    return Layout("r", size, pos, rng.normal(size=(n, 3)))


@pytest.mark.parametrize(("model", "n"), [("6", 9), ("9", 12), ("12", 15)])
def test_worst_single_failure_values_match_numpy(model, n):
    lay = random_layout(1, n)
    f = worst_single_failure_gdop_function(n, model, beta=50.0)
    lse, mx, without = (np.array(x, dtype=float).ravel() for x in f(lay.positions, lay.axes, lay.size))
    ref = single_failure_gdop(lay, model)
    np.testing.assert_allclose(np.sqrt(without), ref, rtol=1e-8)
    worst = failure_analysis(lay, model, k_max=1).counts[0].worst_gdop
    assert math.sqrt(mx[0]) == pytest.approx(worst, rel=1e-8)
    assert mx[0] <= lse[0] <= mx[0] + math.log(n) / 50.0 + 1e-12


def test_axes_are_normalised_inside():
    lay = random_layout(2, 10)
    f = worst_single_failure_gdop_function(10, "6")
    a = np.array(f(lay.positions, lay.axes, lay.size)[2])
    b = np.array(f(lay.positions, 3.7 * lay.axes, lay.size)[2])
    np.testing.assert_allclose(a, b, rtol=1e-12)


def _fd_check(fun, x0: np.ndarray, out_index: int, row: int, h: float = 1e-6, rtol: float = 1e-5):
    """Compare CasADi's reverse-mode gradient of one output entry with central differences."""
    x = ca.MX.sym("x", x0.size)
    n = x0.size // 6
    pos = ca.reshape(x[: 3 * n], n, 3)
    ax = ca.reshape(x[3 * n:], n, 3)
    outs = fun(pos, ax, 0.04)
    y = outs[out_index][row]
    g = ca.Function("g", [x], [y, ca.gradient(y, x)])
    val, grad = g(x0)
    grad = np.array(grad, dtype=float).ravel()
    fd = np.empty_like(x0)
    for k in range(x0.size):
        e = np.zeros_like(x0)
        e[k] = h
        fd[k] = (float(g(x0 + e)[0]) - float(g(x0 - e)[0])) / (2 * h)
    scale = max(1.0, float(np.max(np.abs(fd))))
    np.testing.assert_allclose(grad, fd, atol=rtol * scale, rtol=rtol)
    return float(val)


def test_gradients_match_finite_differences():
    n = 13
    lay = random_layout(4, n)
    x0 = np.concatenate([lay.positions.ravel(order="F"), lay.axes.ravel(order="F")])
    f = worst_single_failure_gdop_function(n, "9", beta=5.0)
    _fd_check(f, x0, 0, 0, h=1e-7)  # the log-sum-exp surrogate
    _fd_check(f, x0, 2, 3, h=1e-7)  # GDOP^2 without sensor 4
    g = isolability_function(n, "9", beta=5.0)
    _fd_check(g, x0, 0, 5, h=1e-7)  # one pair's cos^2
    _fd_check(g, x0, 1, 2, h=1e-7)  # P_33
    _fd_check(g, x0, 2, 0, h=1e-7)  # log-sum-exp of the cos^2


@pytest.mark.parametrize("model", ["6", "9"])
def test_isolability_matches_parity_analysis(model):
    n = 12
    lay = random_layout(6, n)
    cos2, pdiag, _, _ = isolability_function(n, model)(lay.positions, lay.axes, lay.size)
    par = parity_analysis(lay, model)
    pairs = pair_indices(n)
    assert pairs.shape == (n * (n - 1) // 2, 2)
    np.testing.assert_allclose(np.array(cos2).ravel(), par.cos[pairs[:, 0], pairs[:, 1]] ** 2, atol=1e-10)
    np.testing.assert_allclose(np.array(pdiag).ravel(), par.norms**2, atol=1e-12)
    _, _, lse, mx = isolability_function(n, model, beta=40.0)(lay.positions, lay.axes, lay.size)
    assert float(mx) == pytest.approx(float(np.max(np.array(cos2))), abs=1e-15)
    assert float(mx) <= float(lse) <= float(mx) + math.log(len(pairs)) / 40.0
    # min angle from the constraint vector equals the analysis' min angle
    min_angle = math.degrees(math.acos(math.sqrt(float(np.max(np.array(cos2))))))
    assert min_angle == pytest.approx(par.min_angle_deg, abs=1e-6)


def test_isolability_sees_parallel_parity_vectors():
    """The paper layout under model 9: pairs in one axis group have cos^2 = 1."""
    from pathlib import Path

    from layout_opt.config.layout_file import load_layout

    lay = load_layout(Path(__file__).resolve().parents[1] / "problems" / "layouts" / "paper-spherical-12.yaml")
    cos2 = np.array(isolability_function(12, "9")(lay.positions, lay.axes, lay.size)[0]).ravel()
    par = parity_analysis(lay, "9")
    in_group = {(i, j) for g in par.groups for i in g for j in g if i < j}
    for (i, j), c in zip(pair_indices(12), cos2, strict=True):
        assert c == pytest.approx(1.0 if (i, j) in in_group else 0.0, abs=1e-9)


def test_too_few_sensors_rejected():
    with pytest.raises(ValueError, match="needs N > 9"):
        worst_single_failure_gdop_function(9, "9")
    with pytest.raises(ValueError, match="needs N > 12"):
        isolability_function(12, "12")
    with pytest.raises(ValueError, match="beta"):
        worst_single_failure_gdop_function(10, "6", beta=0.0)
    with pytest.raises(ValueError, match="beta"):
        isolability_function(10, "6", beta=-1.0)


def test_indispensable_sensor_gives_a_huge_finite_value():
    """Seven sensors, model 6, the seventh a copy of the first: removing any of A2..A6 loses the motion."""
    base = random_layout(9, 6)
    pos = np.vstack([base.positions, base.positions[:1]])
    ax = np.vstack([base.axes, base.axes[:1]])
    _, mx, without = worst_single_failure_gdop_function(7, "6")(pos, ax, base.size)
    w = np.array(without).ravel()
    assert np.all(np.isfinite(w))
    assert np.all(w[1:6] > 1e8) and np.all(w[[0, 6]] < 1e3)
    assert float(mx) == pytest.approx(float(np.max(w)))


def _sphere_nlp(n: int, model: str, a: float, *, theta_deg: float | None, objective: str):
    """A small NLP on the sphere: r_i = a p_i/|p_i|, free axes; the fault-tolerance functions as a plugin."""
    p = ca.SX.sym("p", n, 3)
    u = ca.SX.sym("u", n, 3)
    r = a * p / ca.repmat(ca.sqrt(ca.sum2(p**2)), 1, 3)
    un = u / ca.repmat(ca.sqrt(ca.sum2(u**2)), 1, 3)
    worst = worst_single_failure_gdop_function(n, model, beta=20.0)
    f = worst(r, un, a)[0] if objective == "worst" else _gdop2(r, un, a)
    g, lbg, ubg = [], [], []
    if theta_deg is not None:
        cos2, pdiag, _, _ = isolability_function(n, model)(r, un, a)
        g = [cos2, pdiag]
        lbg = [-np.inf] * cos2.shape[0] + [0.05] * n
        ubg = [math.cos(math.radians(theta_deg)) ** 2] * cos2.shape[0] + [np.inf] * n
    x = ca.vertcat(ca.vec(p), ca.vec(u))
    nlp = {"x": x, "f": f, "g": ca.vertcat(*g) if g else ca.SX(0, 1)}
    solver = ca.nlpsol("s", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes",
                                           "ipopt.max_iter": 500})
    return solver, np.array(lbg), np.array(ubg)


def _gdop2(r, u, a):
    lever = ca.horzcat(r[:, 1] * u[:, 2] - r[:, 2] * u[:, 1], r[:, 2] * u[:, 0] - r[:, 0] * u[:, 2],
                       r[:, 0] * u[:, 1] - r[:, 1] * u[:, 0]) / a
    j = ca.horzcat(u, lever)
    return ca.trace(ca.inv(j.T @ j))


def _layout_from(x: np.ndarray, n: int, a: float) -> Layout:
    p = x[: 3 * n].reshape(3, n).T
    u = x[3 * n:].reshape(3, n).T
    return Layout("opt", a, a * p / np.linalg.norm(p, axis=1, keepdims=True), u)


def test_isolability_constraint_works_inside_ipopt():
    """The functions plug into an NLP: IPOPT returns a layout the numpy analysis certifies isolable
    with the requested margin (model 6, N = 10 on a sphere; one seeded start)."""
    n, a = 10, 0.05
    solver, lbg, ubg = _sphere_nlp(n, "6", a, theta_deg=30.0, objective="gdop")
    x0 = np.random.default_rng(0).normal(size=6 * n)
    sol = solver(x0=x0, lbg=lbg, ubg=ubg)
    assert solver.stats()["success"]
    lay = _layout_from(np.array(sol["x"]).ravel(), n, a)
    par = parity_analysis(lay, "6")
    assert par.isolable and par.min_angle_deg >= 30.0 - 1e-4
    # on the sphere the GDOP bound sqrt(18/N) is still reached with that margin (no price at 30 deg)
    assert evaluate_model(lay, "6").indices.gdop == pytest.approx(math.sqrt(18 / n), rel=1e-5)


def test_worst_single_failure_objective_inside_ipopt():
    n, a = 9, 0.05
    solver, _, _ = _sphere_nlp(n, "6", a, theta_deg=None, objective="worst")
    sol = solver(x0=np.random.default_rng(1).normal(size=6 * n))
    assert solver.stats()["success"]
    lay = _layout_from(np.array(sol["x"]).ravel(), n, a)
    worst = failure_analysis(lay, "6", k_max=1).counts[0].worst_gdop
    assert worst**2 <= float(sol["f"]) <= worst**2 + math.log(n) / 20.0 + 1e-9
    # removing one of 9 leaves 8 sensors: GDOP >= sqrt(18/8)
    assert worst >= math.sqrt(18 / 8) - 1e-9
