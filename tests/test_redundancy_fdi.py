"""The parity GLR test and the fault-injection simulation (layout_opt.redundancy)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from layout_opt.config.layout_file import load_layout
from layout_opt.model import decoder, observation_matrix
from layout_opt.redundancy import (
    Motion,
    ParityTest,
    clean_readings,
    detection_probability,
    parity_analysis,
    parity_basis,
    simulate_fdi,
)

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"


def paper():
    return load_layout(LAYOUTS / "paper-spherical-12.yaml")


def binomial_ok(rate: float, p: float, n: int, z: float = 5.0) -> bool:
    return abs(rate - p) <= z * math.sqrt(p * (1 - p) / n) + 1e-12


def test_exact_readings_have_zero_parity_under_a_valid_model():
    """Exact kinematics (specific_force_field) lie in range(H) when the model holds: V^T A = 0."""
    lay = paper()
    a, truth = clean_readings(lay, "9", Motion(), 30)
    v = parity_basis(observation_matrix(lay, "9"))
    scale = np.max(np.abs(a))
    assert np.max(np.abs(a @ v)) < 1e-12 * scale
    # and the decoder returns the true (f, alpha)
    np.testing.assert_allclose(a @ decoder(lay, "9")[:6].T, truth, atol=1e-9 * scale)
    # model 6 with the known centripetal terms removed: also exact
    a6, _ = clean_readings(lay, "6", Motion(), 30)
    assert np.max(np.abs(a6 @ parity_basis(observation_matrix(lay, "6")))) < 1e-12 * scale


def test_misspecified_model_leaves_a_parity_residual():
    """Model 9 on the tetra-triads layout (squared-rate terms present) is not exact: the parity
    vector sees the model error, so the test can raise alarms without any fault."""
    lay = load_layout(LAYOUTS / "tetra-triads-12.yaml")
    assert not parity_analysis(lay, "9").model_valid
    a, _ = clean_readings(lay, "9", Motion(), 30)
    v = parity_basis(observation_matrix(lay, "9"))
    assert np.max(np.abs(a @ v)) > 1e-3


def test_glr_isolates_a_large_fault_exactly_without_noise():
    lay = paper()
    par = parity_analysis(lay, "6")
    test = ParityTest(par.basis, 1e-3, 1e-3)
    a, _ = clean_readings(lay, "6", Motion(), 5)
    faulty = a[None, :, :] + 0.05 * np.eye(12)[:, None, :]  # (sensor, T, N)
    d, alarm, iso = test.statistics(faulty)
    assert alarm.all()
    assert (iso == np.arange(12)[:, None]).all()
    # d = (b |v_i| / sigma)^2 exactly, since V^T A = b v_i
    np.testing.assert_allclose(d, ((0.05 * par.norms / 1e-3) ** 2)[:, None] * np.ones((1, 5)), rtol=1e-8)


def test_threshold_is_the_chi2_quantile():
    par = parity_analysis(paper(), "9")
    t = ParityTest(par.basis, 2e-3, 0.01)
    assert t.dof == 3
    assert stats.chi2.sf(t.threshold, 3) == pytest.approx(0.01, rel=1e-10)
    with pytest.raises(ValueError, match="false_alarm"):
        ParityTest(par.basis, 1e-3, 1.5)
    with pytest.raises(ValueError, match="sigma"):
        ParityTest(par.basis, -1.0, 0.01)
    with pytest.raises(ValueError, match="parity space is empty"):
        ParityTest(np.zeros((6, 0)), 1e-3, 0.01)


@pytest.mark.parametrize("model", ["6", "9"])
def test_monte_carlo_rates_match_analytic(model):
    """False-alarm rate ~ P_FA and detection rate ~ 1 - F_ncx2 (noncentral chi2), within 5 sigma."""
    sim = simulate_fdi(paper(), model, kind="bias", fault=5e-3, sigma=1e-3, false_alarm=0.02,
                       trials=150, samples=20, rng=3)
    n_free = 150 * 20
    assert binomial_ok(sim.false_alarm_rate, 0.02, n_free)
    par = parity_analysis(paper(), model)
    expect = detection_probability(par.norms, 5e-3, sigma=1e-3, dof=par.dim, false_alarm=0.02)
    np.testing.assert_allclose(sim.detection_expected, expect)
    for rate, p in zip(sim.detection_rate, expect, strict=True):
        assert binomial_ok(float(rate), float(p), 150 * 20)


def test_model6_paper_layout_isolates_and_reconfigures():
    """Model 6 on the paper layout is single-fault isolable: a 10-sigma bias is isolated, and the
    reconfigured output is as good as the healthy one, while the unmitigated one is much worse."""
    sim = simulate_fdi(paper(), "6", kind="bias", fault=1e-2, sigma=1e-3, trials=60, samples=20, rng=1)
    assert np.all(sim.detection_rate > 0.95)
    assert np.all(sim.isolation_rate > 0.95)
    assert np.all(sim.error_f_faulty > 2 * sim.error_f_healthy)
    assert np.all(sim.error_f_reconfigured < 1.3 * sim.error_f_healthy)
    assert np.all(sim.error_a_reconfigured < 1.3 * sim.error_a_healthy)


def test_model9_paper_layout_isolates_only_to_the_axis_group():
    sim = simulate_fdi(paper(), "9", kind="bias", fault=2e-2, sigma=1e-3, trials=60, samples=20, rng=2)
    assert np.all(sim.detection_rate > 0.95)
    assert np.all(sim.group_isolation_rate > 0.99)
    # within a group of four parallel parity vectors the pick is arbitrary: far from certain
    assert np.mean(sim.isolation_rate) < 0.6


def test_step_faults_and_delay():
    sim = simulate_fdi(paper(), "6", kind="step", fault=2e-2, sigma=1e-3, trials=40, samples=30, rng=4)
    assert np.all(sim.detection_rate > 0.99)
    assert np.all(sim.first_alarm_delay < 0.5)  # 20 sigma x |v_i| ~ 0.7: alarms at the onset sample
    assert sim.false_alarm_rate < 0.01


def test_simulation_is_deterministic_for_a_seed():
    kw = {"kind": "step", "trials": 20, "samples": 10}
    a = simulate_fdi(paper(), "9", rng=5, **kw)
    b = simulate_fdi(paper(), "9", rng=5, **kw)
    c = simulate_fdi(paper(), "9", rng=6, **kw)
    np.testing.assert_array_equal(a.detection_rate, b.detection_rate)
    np.testing.assert_array_equal(a.error_f_reconfigured, b.error_f_reconfigured)
    assert not np.array_equal(a.error_f_faulty, c.error_f_faulty)


def test_simulation_rejects_bad_options():
    with pytest.raises(ValueError, match="kind"):
        simulate_fdi(paper(), "9", kind="drift")
    with pytest.raises(ValueError, match="trials"):
        simulate_fdi(paper(), "9", trials=0)
    with pytest.raises(ValueError, match="freq"):
        Motion(rate=0.0)


def test_motion_states_object_is_accepted():
    """Any object with (S, 3) specific_force / angular_acceleration / angular_velocity drives the
    simulation (e.g. the sensitivity module's MotionStates); S fixes the number of samples."""
    from types import SimpleNamespace

    f, alpha, w = Motion().sample(12)
    states = SimpleNamespace(specific_force=f, angular_acceleration=alpha, angular_velocity=w)
    a1, t1 = clean_readings(paper(), "9", states, 999)
    a2, t2 = clean_readings(paper(), "9", Motion(), 12)
    np.testing.assert_array_equal(a1, a2)
    np.testing.assert_array_equal(t1, t2)
    sim = simulate_fdi(paper(), "9", motion=states, trials=5, samples=999, rng=0)
    assert sim.samples == 12
    with pytest.raises(TypeError, match="motion"):
        clean_readings(paper(), "9", object(), 5)


def test_sensitivity_excitation():
    import layout_opt.sensitivity as sens

    states = sens.with_gravity(sens.sinusoidal_states(steps=25))
    a, truth = clean_readings(paper(), "9", states, 0)
    assert a.shape == (25, 12)
    np.testing.assert_allclose(truth[:, 3:], states.angular_acceleration)
    assert np.max(np.abs(a @ parity_basis(observation_matrix(paper(), "9")))) < 1e-9
