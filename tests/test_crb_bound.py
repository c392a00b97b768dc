"""Facts of the Cramér-Rao bound (derived in docs/crb.md), each tested on computed bounds."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.crb.bound import Window, crb, describe_direction, rate_coupling
from layout_opt.model import Layout, evaluate_model, observation_matrix, specific_force_field

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"
PAPER = LAYOUTS / "paper-spherical-12.yaml"


def random_layout(seed: int, n: int = 12, size: float = 0.035) -> Layout:
    rng = np.random.default_rng(seed)
    return Layout(name=f"random-{seed}", size=size, positions=rng.uniform(-size, size, (n, 3)),
                  axes=rng.standard_normal((n, 3)))


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def readings(layout: Layout, f, alpha, w) -> np.ndarray:
    return np.einsum("ij,ij->i", layout.axes, specific_force_field(layout.positions, f, alpha, w))


def scaled_crb_block(res, a: float) -> np.ndarray:
    """The (f, a alpha) 6 x 6 block of the bound per unit sigma (the scaling of layout_opt.model)."""
    g = np.repeat([1.0, a], 3)
    return res.crb[:6, :6] * g[:, None] * g[None, :] / res.sigma_ref**2


# -- homogeneity: only the direction of omega matters --------------------------------------------------------

@pytest.mark.parametrize("seed", [0, 1])
def test_crb_f_alpha_depends_only_on_direction_and_crb_omega_scales_inverse_square(seed):
    lay = random_layout(seed)
    w = np.array([0.8, -1.3, 0.5])
    ref = crb(lay, w)
    assert ref.rank == 9
    for s in (0.2, 3.0, -1.0, -7.0):
        res = crb(lay, s * w)
        np.testing.assert_allclose(res.crb_f, ref.crb_f, rtol=1e-9)
        np.testing.assert_allclose(res.crb_alpha, ref.crb_alpha, rtol=1e-9)
        np.testing.assert_allclose(res.crb_omega * s**2, ref.crb_omega, rtol=1e-9)
        assert res.omega_index == pytest.approx(ref.omega_index, rel=1e-9)


# -- omega = 0 and the sign ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["paper-spherical-12", "tetra-triads-12", "schopp-four-triads-12",
                                  "wang-edges-12", "chen-cube-6", "zou-nine-a", "random"])
def test_rank_six_at_rest_and_sign_symmetry(name):
    lay = random_layout(11) if name == "random" else load_layout(LAYOUTS / f"{name}.yaml")
    res = crb(lay, (0.0, 0.0, 0.0))
    assert res.rank == 6
    assert res.f_identifiable and res.alpha_identifiable and not res.omega_identifiable
    assert res.unidentifiable_directions() == [{"omega_x": 1.0}, {"omega_y": 1.0}, {"omega_z": 1.0}]
    w = np.array([0.7, -1.9, 1.1])
    f, alpha = np.array([0.1, 0.2, 9.8]), np.array([3.0, -1.0, 0.5])
    np.testing.assert_allclose(readings(lay, f, alpha, w), readings(lay, f, alpha, -w), rtol=0, atol=1e-15)
    assert crb(lay, w).sign_ambiguous


# -- model 6 <= CRB(f, alpha) <= model 12 (Loewner order) ---------------------------------------------------

def _effective(layout: Layout, model: str) -> np.ndarray:
    h = observation_matrix(layout, model)
    return np.linalg.pinv(h.T @ h)[:6, :6]


@pytest.mark.parametrize("seed", [2, 3, 4])
def test_loewner_order_between_model_6_and_the_linear_rate_model(seed):
    lay = random_layout(seed, n=14)
    c6, c12 = _effective(lay, "6"), _effective(lay, "12")
    r6, r12 = evaluate_model(lay, "6"), evaluate_model(lay, "12")
    np.testing.assert_allclose(np.trace(c6[:3, :3]), r6.p_gain**2, rtol=1e-9)
    np.testing.assert_allclose(np.trace(c12[3:, 3:]), r12.w_gain**2, rtol=1e-9)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        res = crb(lay, rng.standard_normal(3), sigma=0.02)
        c = scaled_crb_block(res, lay.size)
        assert np.linalg.eigvalsh(c - c6).min() >= -1e-9 * np.trace(c)
        assert np.linalg.eigvalsh(c12 - c).min() >= -1e-9 * np.trace(c12)
        assert r6.p_gain**2 - 1e-12 <= res.trace_f / 0.02**2 <= r12.p_gain**2 + 1e-12
        assert r6.w_gain**2 - 1e-12 <= lay.size**2 * res.trace_alpha / 0.02**2 <= r12.w_gain**2 + 1e-12
        assert res.tau_f_alpha_known_omega == pytest.approx(r6.indices.gdop**2, rel=1e-9)


def test_paper_layout_upper_bound_uses_the_products_it_excites():
    """u.r = 0 on the paper's layout: only the cross products enter; model 9 spans the same rate columns."""
    lay = load_layout(PAPER)
    assert evaluate_model(lay, "9").valid
    c9, c12 = _effective(lay, "9"), _effective(lay, "12")
    np.testing.assert_allclose(c9, c12, atol=1e-12)
    res = crb(lay, (0.3, 1.0, -0.4))
    c = scaled_crb_block(res, lay.size)
    assert np.linalg.eigvalsh(c9 - c).min() >= -1e-12


# -- closed form: centred triad arrays with isotropic scatter -----------------------------------------------

def isotropic_triads(rng: np.random.Generator) -> tuple[Layout, int, float]:
    """An octahedron (radius a) and a tetrahedron (radius a/2), each rotated, one triad per vertex with its
    own random orthonormal axes: centred, sum p p^T = (S/3) I."""
    a = 0.035
    octa = np.concatenate([np.eye(3), -np.eye(3)]) * a
    tetra = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3) * (a / 2)
    pts = np.concatenate([octa @ random_rotation(rng).T, tetra @ random_rotation(rng).T])
    pos, ax = [], []
    for p in pts:
        q = random_rotation(rng)
        pos += [p, p, p]
        ax += [q[:, 0], q[:, 1], q[:, 2]]
    return Layout(name="triads", size=a, positions=pos, axes=ax), len(pts), float(np.sum(pts**2))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_closed_form_for_centred_isotropic_triad_arrays(seed):
    rng = np.random.default_rng(seed)
    lay, k, s_sum = isotropic_triads(rng)
    pts = lay.positions[::3]
    np.testing.assert_allclose(pts.T @ pts, s_sum / 3 * np.eye(3), atol=1e-15)
    sigma = 0.01
    w = rng.standard_normal(3) * 2
    d = w / np.linalg.norm(w)
    res = crb(lay, w, sigma=sigma)
    np.testing.assert_allclose(res.crb_f, sigma**2 / k * np.eye(3), rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(res.crb_alpha, 3 * sigma**2 / (2 * s_sum) * np.eye(3), rtol=1e-9, atol=1e-14)
    expected_w = 3 * sigma**2 / (2 * s_sum * (w @ w)) * (np.eye(3) - 0.75 * np.outer(d, d))
    np.testing.assert_allclose(res.crb_omega, expected_w, rtol=1e-8, atol=1e-12 * np.abs(expected_w).max())
    assert res.trace_omega == pytest.approx(27 * sigma**2 / (8 * s_sum * (w @ w)), rel=1e-9)
    a = lay.size
    assert res.tau_f_alpha == pytest.approx(3 / k + 9 * a**2 / (2 * s_sum), rel=1e-9)
    assert res.omega_index == pytest.approx(27 * a**2 / (8 * s_sum), rel=1e-9)


def test_closed_form_on_the_repository_triad_layouts():
    """All triads at |p| = a (S = K a^2): tau = 7.5 / K = 22.5 / N (the triad GDOP bound), omega_index = 27/(8K)."""
    for name, k in (("tetra-triads-12", 4), ("octa-triads-18", 6)):
        res = crb(load_layout(LAYOUTS / f"{name}.yaml"), (0.5, -1.0, 2.0))
        assert res.tau_f_alpha == pytest.approx(7.5 / k, rel=1e-5)
        assert res.omega_index == pytest.approx(27 / (8 * k), rel=1e-5)


# -- the condition for CRB(f, alpha) = model 6 at every omega -----------------------------------------------

def _excess(layout: Layout, omegas) -> float:
    """max over omegas of tau_f_alpha / tau_f_alpha(known omega) - 1."""
    return max(crb(layout, w).tau_f_alpha / crb(layout, w).tau_f_alpha_known_omega - 1 for w in omegas)


@pytest.mark.parametrize("name", ["tetra-triads-12", "paper-spherical-12", "wang-edges-12"])
def test_decoupled_layouts_pay_nothing_for_omega(name):
    lay = load_layout(LAYOUTS / f"{name}.yaml")
    assert np.max(np.abs(rate_coupling(lay))) < 1e-12
    omegas = np.random.default_rng(5).standard_normal((20, 3))
    for w in omegas:
        res = crb(lay, w)
        c6 = _effective(lay, "6")
        np.testing.assert_allclose(scaled_crb_block(res, lay.size), c6, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("name", ["schopp-four-triads-12", "random"])
def test_coupled_layouts_pay_for_omega(name):
    lay = random_layout(8) if name == "random" else load_layout(LAYOUTS / f"{name}.yaml")
    assert np.max(np.abs(rate_coupling(lay))) > 0.1
    omegas = np.random.default_rng(5).standard_normal((20, 3))
    assert _excess(lay, omegas) > 0.05


def test_per_sensor_noise_weights_the_condition():
    """J^T W Q = 0 with W = diag(sigma_i^-2): unequal noise on a decoupled triad array breaks the decoupling."""
    lay = load_layout(LAYOUTS / "tetra-triads-12.yaml")
    sigma = np.full(lay.n, 0.01)
    sigma[:3] = 0.03  # one noisy triad
    assert np.max(np.abs(rate_coupling(lay, sigma=sigma))) > 0.1
    res = crb(lay, (1.0, 0.5, -0.2), sigma=sigma)
    assert res.tau_f_alpha > res.tau_f_alpha_known_omega * (1 + 1e-3)


# -- the paper's blind rotation ------------------------------------------------------------------------------

@pytest.mark.parametrize("axis", [0, 1, 2])
def test_paper_layout_is_blind_to_rotation_about_a_body_axis(axis):
    lay = load_layout(PAPER)
    w = 2.5 * np.eye(3)[axis]
    res = crb(lay, w)
    name = "omega_" + "xyz"[axis]
    assert res.rank == 8
    assert res.unidentifiable_directions() == [{name: 1.0}]
    assert describe_direction(res.unidentifiable_directions()[0]) == name
    assert not res.omega_identifiable and res.crb_omega is None and math.isinf(res.trace_omega)
    assert res.f_identifiable and res.alpha_identifiable
    # no trace at all: the readings are those of omega = 0 along the whole axis
    for s in (-3.0, 0.1, 4.0):
        np.testing.assert_allclose(readings(lay, np.zeros(3), np.zeros(3), s * np.eye(3)[axis]), 0.0, atol=1e-15)
    assert crb(lay, w + np.array([0.1, 0.2, 0.3])).rank == 9


def test_triad_array_is_not_blind_about_body_axes():
    res = crb(load_layout(LAYOUTS / "tetra-triads-12.yaml"), (1.0, 0.0, 0.0))
    assert res.rank == 9 and res.omega_identifiable


def test_mixed_null_direction_is_reported_in_parameter_names():
    """Six sensors: (f, alpha) use all of them; a non-zero omega adds columns the readings cannot carry."""
    lay = load_layout(LAYOUTS / "chen-cube-6.yaml")
    res = crb(lay, (0.4, 1.0, -0.3))
    assert res.rank == 6
    dirs = res.unidentifiable_directions()
    assert len(dirs) == 3 and all(set(d) - {"omega_x", "omega_y", "omega_z"} for d in dirs)
    assert not res.f_identifiable or not res.alpha_identifiable


# -- noise and windows --------------------------------------------------------------------------------------

def test_noise_scaling_and_a_useless_sensor():
    lay = random_layout(9, n=13)
    w = np.array([1.0, -0.5, 0.8])
    a, b = crb(lay, w, sigma=0.01), crb(lay, w, sigma=0.03)
    np.testing.assert_allclose(b.crb[~np.isnan(b.crb)], 9 * a.crb[~np.isnan(a.crb)], rtol=1e-9)
    assert b.tau_f_alpha == pytest.approx(a.tau_f_alpha, rel=1e-9)
    sigma = np.full(lay.n, 0.01)
    sigma[-1] = 1e6
    drop = lay.replace(positions=lay.positions[:-1], axes=lay.axes[:-1], names=lay.names[:-1])
    np.testing.assert_allclose(crb(lay, w, sigma=sigma).crb, crb(drop, w, sigma=0.01).crb, rtol=1e-6)


def test_window_of_one_sample_is_the_single_sample_bound():
    lay = random_layout(10)
    w = np.array([0.3, 1.1, -0.9])
    one = crb(lay, w, window=Window(1, 100.0, (2.0, 0.0, 1.0)))
    np.testing.assert_allclose(one.crb, crb(lay, w).crb, rtol=1e-9)


def test_window_bound_of_omega_at_the_end():
    lay = random_layout(12)
    win = Window(6, 50.0, (1.0, -2.0, 0.5))
    res = crb(lay, (0.3, 1.1, -0.9), window=win)
    ell = np.zeros((3, 9))
    ell[:, 3:6] = win.t_end * np.eye(3)
    ell[:, 6:] = np.eye(3)
    np.testing.assert_allclose(res.crb_omega, ell @ res.crb @ ell.T, rtol=1e-9)
    np.testing.assert_allclose(res.omega_end, np.array([0.3, 1.1, -0.9]) + win.alpha * 0.1, rtol=1e-12)
    assert not res.sign_ambiguous
    assert crb(lay, (0.3, 1.1, -0.9), window=Window(6, 50.0)).sign_ambiguous
    # more samples, tighter bounds
    assert res.trace_f < crb(lay, (0.3, 1.1, -0.9)).trace_f / 5


def test_window_breaks_the_single_axis_blindness_only_if_the_rate_leaves_the_axis():
    lay = load_layout(PAPER)
    assert crb(lay, (2.0, 0.0, 0.0), window=Window(10, 100.0, (3.0, 0.0, 0.0))).rank == 8
    assert crb(lay, (2.0, 0.0, 0.0), window=Window(10, 100.0, (0.0, 3.0, 0.0))).rank == 9


def test_validation():
    lay = random_layout(0)
    with pytest.raises(ValueError, match="omega must be three finite numbers"):
        crb(lay, (1.0, 2.0))
    with pytest.raises(ValueError, match="sigma must be a number or 12 numbers"):
        crb(lay, (1.0, 2.0, 3.0), sigma=[0.01, 0.02])
    with pytest.raises(ValueError, match="every sigma must be a positive"):
        crb(lay, (1.0, 2.0, 3.0), sigma=-1.0)
    with pytest.raises(ValueError, match="samples must be a positive integer"):
        Window(0, 10.0)
    with pytest.raises(ValueError, match="rate must be a positive frequency"):
        Window(3, 0.0)
