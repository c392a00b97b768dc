"""The Fisher rows of layout_opt.crb.fisher: against finite differences of the direct reading oracle, and
the numpy and CasADi back ends of the one implementation against each other."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from layout_opt.crb.fisher import (
    fisher,
    rate_readings,
    sample_times,
    sensor_rows,
    static_columns,
    window_fisher,
    window_rows,
)
from layout_opt.model import Layout, specific_force_field


def random_layout(seed: int, n: int = 12, size: float = 0.035) -> Layout:
    rng = np.random.default_rng(seed)
    return Layout(name=f"random-{seed}", size=size, positions=rng.uniform(-size, size, (n, 3)),
                  axes=rng.standard_normal((n, 3)))


def readings(layout: Layout, theta: np.ndarray, t: float = 0.0) -> np.ndarray:
    """u_i . s(r_i) from the direct oracle, theta = (f, alpha, omega0), omega(t) = omega0 + alpha t."""
    f, alpha, w0 = theta[:3], theta[3:6], theta[6:]
    s = specific_force_field(layout.positions, f, alpha, w0 + t * alpha)
    return np.einsum("ij,ij->i", layout.axes, s)


def fd_jacobian(layout: Layout, theta: np.ndarray, t: float = 0.0, h: float = 1e-5) -> np.ndarray:
    jac = np.empty((layout.n, 9))
    for k in range(9):
        e = np.zeros(9)
        e[k] = h
        jac[:, k] = (readings(layout, theta + e, t) - readings(layout, theta - e, t)) / (2 * h)
    return jac


THETA = np.array([0.3, -0.2, 9.80665, 1.5, -0.7, 0.4, 1.2, -2.0, 0.6])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_rows_and_fisher_match_finite_differences_of_the_oracle(seed):
    lay = random_layout(seed)
    rows = sensor_rows(lay.positions, lay.axes, THETA[6:])
    fd = fd_jacobian(lay, THETA)
    np.testing.assert_allclose(rows, fd, rtol=1e-7, atol=1e-9)
    sigma = np.linspace(0.005, 0.02, lay.n)
    info = fisher(lay.positions, lay.axes, THETA[6:], sigma=sigma)
    np.testing.assert_allclose(info, fd.T @ (fd / sigma[:, None] ** 2), rtol=1e-6)


def test_finite_difference_check_rejects_a_wrong_row():
    """The check above can fail: dropping the -2 (u.r) omega term of dh/domega is caught."""
    lay = random_layout(3)
    r, u, w = lay.positions, lay.axes, THETA[6:]
    wrong = np.einsum("ij,j->i", r, w)[:, None] * u + np.einsum("ij,j->i", u, w)[:, None] * r
    fd = fd_jacobian(lay, THETA)
    assert np.max(np.abs(wrong - fd[:, 6:])) > 1e-3 * np.max(np.abs(fd[:, 6:]))


def test_rate_readings_are_the_centripetal_term():
    lay = random_layout(4)
    w = np.array([0.4, 1.7, -2.2])
    direct = np.einsum("ij,ij->i", lay.axes, specific_force_field(lay.positions, np.zeros(3), np.zeros(3), w))
    np.testing.assert_allclose(rate_readings(lay.positions, lay.axes, w), direct, rtol=1e-12, atol=1e-15)


def test_window_rows_match_finite_differences():
    lay = random_layout(5)
    times = sample_times(4, 50.0)
    blocks = window_rows(lay.positions, lay.axes, THETA[6:], THETA[3:6], times)
    for t, blk in zip(times, blocks, strict=True):
        np.testing.assert_allclose(blk, fd_jacobian(lay, THETA, t), rtol=1e-7, atol=1e-9)
    info = window_fisher(lay.positions, lay.axes, THETA[6:], THETA[3:6], times, sigma=0.01)
    stacked = np.concatenate([fd_jacobian(lay, THETA, t) for t in times])
    np.testing.assert_allclose(info, stacked.T @ stacked / 0.01**2, rtol=1e-6)


def test_numpy_and_casadi_back_ends_agree():
    lay = random_layout(6, n=10)
    pos = ca.SX.sym("r", lay.n, 3)
    ax = ca.SX.sym("u", lay.n, 3)
    w = THETA[6:]
    sigma = np.linspace(0.01, 0.03, lay.n)
    f_sx = ca.Function("f", [pos, ax], [fisher(pos, ax, list(w), sigma=sigma)])
    np.testing.assert_allclose(np.array(f_sx(lay.positions, lay.axes)),
                               fisher(lay.positions, lay.axes, w, sigma=sigma), rtol=1e-12)
    times = sample_times(3, 20.0)
    fw_sx = ca.Function("fw", [pos, ax], [window_fisher(pos, ax, list(w), list(THETA[3:6]), times, sigma=sigma)])
    np.testing.assert_allclose(np.array(fw_sx(lay.positions, lay.axes)),
                               window_fisher(lay.positions, lay.axes, w, THETA[3:6], times, sigma=sigma), rtol=1e-12)
    # symbolic omega too (MX back end)
    pm, am, wm = ca.MX.sym("r", lay.n, 3), ca.MX.sym("u", lay.n, 3), ca.MX.sym("w", 3)
    rows_mx = ca.Function("rows", [pm, am, wm], [sensor_rows(pm, am, wm)])
    np.testing.assert_allclose(np.array(rows_mx(lay.positions, lay.axes, w)),
                               sensor_rows(lay.positions, lay.axes, w), rtol=1e-12)


def test_batched_omega_equals_one_at_a_time():
    lay = random_layout(7)
    ws = np.random.default_rng(0).standard_normal((5, 3))
    batch = fisher(lay.positions, lay.axes, ws, sigma=0.02)
    assert batch.shape == (5, 9, 9)
    for w, info in zip(ws, batch, strict=True):
        np.testing.assert_allclose(info, fisher(lay.positions, lay.axes, w, sigma=0.02), rtol=1e-13)
    assert len(static_columns(lay.positions, lay.axes)) == 6
