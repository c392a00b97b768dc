"""The Gauss-Newton ML estimator: exact on noise-free readings, efficient at high SNR (attains the CRB),
biased at small |omega|, and the sign of omega resolved only by a window with alpha != 0."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.crb.bound import Window, crb
from layout_opt.crb.ml import ml_estimate, monte_carlo, simulate_readings
from layout_opt.model import Layout

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"


def sphere_layout(seed: int, n: int = 12, size: float = 0.035) -> Layout:
    rng = np.random.default_rng(seed)
    x = rng.standard_normal((n, 3))
    return Layout(name=f"sphere-{seed}", size=size, positions=size * x / np.linalg.norm(x, axis=1)[:, None],
                  axes=rng.standard_normal((n, 3)))


F = np.array([0.2, -0.1, 9.80665])
ALPHA = np.array([2.0, -1.0, 0.5])
OMEGA = np.array([1.0, 2.0, -0.5])


def test_noise_free_single_sample_is_recovered_up_to_sign():
    lay = sphere_layout(3)
    y = simulate_readings(lay, F, ALPHA, OMEGA, sigma=1e-30, trials=1, rng=0)[0, 0]
    est = ml_estimate(lay, y, sigma=0.01)
    assert est.converged
    np.testing.assert_allclose(est.f, F, atol=1e-9)
    np.testing.assert_allclose(est.alpha, ALPHA, atol=1e-7)
    assert min(np.abs(est.omega - OMEGA).max(), np.abs(est.omega + OMEGA).max()) < 1e-8


def test_noise_free_window_recovers_the_sign():
    lay = sphere_layout(3)
    win = Window(5, 100.0, ALPHA)
    y = simulate_readings(lay, F, ALPHA, OMEGA, sigma=1e-30, window=win, trials=1, rng=0)[0]
    est = ml_estimate(lay, y, sigma=0.01, window=win)
    np.testing.assert_allclose(est.theta, np.concatenate([F, ALPHA, OMEGA]), atol=1e-7)
    np.testing.assert_allclose(est.omega_end, OMEGA + ALPHA * win.t_end, atol=1e-7)
    with pytest.raises(ValueError, match=r"readings must have shape \(5, 12\)"):
        ml_estimate(lay, y[0], sigma=0.01, window=win)


@pytest.mark.parametrize("name", ["sphere", "paper-spherical-12"])
def test_ml_attains_the_crb_at_high_snr(name):
    lay = sphere_layout(3) if name == "sphere" else load_layout(LAYOUTS / f"{name}.yaml")
    mc = monte_carlo(lay, OMEGA, sigma=1e-4, alpha=ALPHA, trials=400, seed=7)
    assert mc.converged == 1.0
    for g in ("f", "alpha", "omega"):
        # the Monte-Carlo MSE / CRB, with the efficient estimator's sampling noise removed ...
        assert mc.ratio_control_variate[g] == pytest.approx(1.0, abs=0.01)
        # ... and the plain one within its own sampling error
        assert abs(mc.ratio[g] - 1.0) <= 3 * mc.ratio_se[g]
        assert abs(mc.bias[g]).max() <= 4 * mc.bias_se[g].max()


# -- issue 17 done-when: the plain Monte-Carlo MSE / CRB within 5 % at high SNR ----------------------------------
HIGH_SNR_SIGMA = 1e-4  # m/s^2: a |omega|^2 = 0.18 m/s^2 and |alpha| a = 0.08 m/s^2 are >> sigma
EFFICIENCY_TRIALS = 8000  # SE of MSE/CRB ~ sqrt(2 tr C^2 / T) / tr C <= 0.016, so 5 % is > 3 SE


def _attains(ratio: float, se: float, tol: float = 0.05) -> str | None:
    """None when the Monte-Carlo shows MSE / CRB within ``tol`` of 1 with tol > 3 SE; otherwise why not."""
    if not 3 * se < tol:
        return f"too few trials: 3 SE = {3 * se:.3g} is not below {tol:g}"
    if abs(ratio - 1.0) > tol:
        return f"MSE / CRB = {ratio:.4f} is outside 1 +- {tol:g}"
    return None


@pytest.fixture(scope="module")
def paper_high_snr():
    lay = load_layout(LAYOUTS / "paper-spherical-12.yaml")
    return lay, monte_carlo(lay, OMEGA, sigma=HIGH_SNR_SIGMA, alpha=ALPHA, trials=EFFICIENCY_TRIALS, seed=7)


def test_plain_monte_carlo_attains_the_crb_within_5_percent_at_high_snr(paper_high_snr):
    _, mc = paper_high_snr
    assert mc.converged == 1.0 and mc.trials == EFFICIENCY_TRIALS and mc.seed == 7
    for g in ("f", "alpha", "omega"):
        assert _attains(mc.ratio[g], mc.ratio_se[g]) is None, (g, mc.ratio[g], mc.ratio_se[g])


def test_the_5_percent_check_rejects_a_biased_estimator_a_wrong_sigma_and_too_few_trials(paper_high_snr):
    lay, mc = paper_high_snr
    for g in ("f", "alpha", "omega"):
        # the ML estimate plus a constant offset b with |b|^2 = 0.1 tr CRB: mean |e + b|^2 = mse + 2 b.mean(e) + |b|^2
        b = np.full(3, np.sqrt(0.1 * mc.crb_trace[g] / 3))
        biased = (mc.mse[g] + 2 * b @ mc.bias[g] + b @ b) / mc.crb_trace[g]
        assert "outside" in _attains(biased, mc.ratio_se[g])
    # the bound of a 5 % larger sigma (the readings' noise misstated): MSE / CRB ~ 1 / 1.05^2
    wrong = crb(lay, OMEGA, sigma=1.05 * HIGH_SNR_SIGMA)
    for g, tr in (("f", wrong.trace_f), ("alpha", wrong.trace_alpha), ("omega", wrong.trace_omega)):
        assert "outside" in _attains(mc.mse[g] / tr, mc.ratio_se[g])
    # 200 trials cannot resolve 5 %
    few = monte_carlo(lay, OMEGA, sigma=HIGH_SNR_SIGMA, alpha=ALPHA, trials=200, seed=7)
    assert all("too few trials" in _attains(few.ratio[g], few.ratio_se[g]) for g in ("f", "alpha", "omega"))


def test_ml_is_biased_at_small_omega():
    lay = sphere_layout(3)
    small = 0.08 * OMEGA / np.linalg.norm(OMEGA)  # a |omega|^2 = 2e-4 m/s^2, well below sigma
    mc = monte_carlo(lay, small, sigma=0.01, trials=400, seed=7)
    z = np.abs(mc.bias["omega"]) / mc.bias_se["omega"]
    assert z.max() > 6  # a bias many standard errors wide
    assert abs(mc.ratio_control_variate["omega"] - 1.0) > 0.5  # far from the bound (a biased estimator)
    assert abs(mc.ratio["omega"] - 1.0) > 0.5


def test_sign_needs_alpha_over_the_window():
    lay = sphere_layout(3)
    with_alpha = monte_carlo(lay, OMEGA, sigma=1e-3, window=Window(4, 100.0, 10 * ALPHA), trials=100, seed=1)
    assert with_alpha.sign_identifiable and with_alpha.sign_flips == 0.0
    assert with_alpha.ratio_control_variate["omega"] == pytest.approx(1.0, abs=0.05)
    without = monte_carlo(lay, OMEGA, sigma=1e-3, window=Window(4, 100.0), trials=100, seed=1)
    assert not without.sign_identifiable
    assert 0.2 < without.sign_flips < 0.8  # the two branches fit equally well: a coin toss


def test_seeded_and_reproducible():
    lay = sphere_layout(4)
    a = monte_carlo(lay, OMEGA, sigma=1e-3, trials=30, seed=5)
    b = monte_carlo(lay, OMEGA, sigma=1e-3, trials=30, seed=5)
    c = monte_carlo(lay, OMEGA, sigma=1e-3, trials=30, seed=6)
    assert dict(a.mse) == dict(b.mse) and dict(a.mse) != dict(c.mse)


def test_monte_carlo_validation():
    lay = sphere_layout(4)
    with pytest.raises(ValueError, match="trials must be a positive integer"):
        monte_carlo(lay, OMEGA, trials=0)
    with pytest.raises(ValueError, match="alpha must equal the window's alpha"):
        monte_carlo(lay, OMEGA, alpha=(1.0, 0.0, 0.0), window=Window(3, 10.0), trials=2)
