"""The numerical core: reading model, indices, bounds, invariances, decoders.

Oracles: direct kinematics u.(f + alpha x r + w x (w x r)); the closed-form bounds of docs/math.md (derived in
layout_opt.model.indices.lower_bounds); the Frisch-Waugh-Lovell identity; the seed paper's Table II.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt import load_layout
from layout_opt.model import (
    MODELS,
    Layout,
    decoder,
    evaluate,
    evaluate_model,
    gdop_indices,
    lower_bounds,
    noise_sigma,
    observation_matrix,
    rate_coefficients,
    six_columns,
    specific_force_field,
)

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"
PAPER = load_layout(LAYOUTS / "paper-spherical-12.yaml")


def random_rotation(rng: np.random.Generator, proper: bool = True) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q if proper else -q


def random_layout(rng: np.random.Generator, n: int, *, size: float = 0.035, on_sphere: bool = False) -> Layout:
    pos = rng.normal(size=(n, 3))
    pos /= np.linalg.norm(pos, axis=1, keepdims=True)
    radius = np.ones(n) if on_sphere else rng.uniform(0.0, 1.0, size=n) ** (1 / 3)
    pos *= (radius * size)[:, None]
    axes = rng.normal(size=(n, 3))
    return Layout(name="random", size=size, positions=pos, axes=axes)


def triaxial_layout(rng: np.random.Generator, units: int, size: float = 0.035) -> Layout:
    pos, axes = [], []
    for _ in range(units):
        p = rng.normal(size=3)
        p *= size * rng.uniform(0, 1) ** (1 / 3) / np.linalg.norm(p)
        q = random_rotation(rng)
        for k in range(3):
            pos.append(p)
            axes.append(q[:, k])
    return Layout(name="triads", size=size, positions=pos, axes=axes)


seeds = st.integers(min_value=0, max_value=2**32 - 1)


# --- reading model -------------------------------------------------------------------------------

def test_rate_coefficients_match_direct_centripetal_term():
    """q_i . m(w) = u_i . (w x (w x r_i)) (docs/math.md, section 1), for random geometry and rates."""
    rng = np.random.default_rng(1)
    r = rng.normal(size=(50, 3))
    u = rng.normal(size=(50, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    w = rng.normal(size=3)
    m = np.array([w[0] ** 2, w[1] ** 2, w[2] ** 2, w[0] * w[1], w[0] * w[2], w[1] * w[2]])
    direct = np.einsum("ij,ij->i", u, np.cross(w, np.cross(w, r)))
    np.testing.assert_allclose(rate_coefficients(r, u) @ m, direct, atol=1e-12)


@given(seeds, st.integers(min_value=6, max_value=20))
@settings(max_examples=30, deadline=None)
def test_model12_reproduces_exact_readings(seed, n):
    """H_12 (physical) @ (f, alpha, m(w)) = u_i . s(r_i) exactly for any layout and motion."""
    rng = np.random.default_rng(seed)
    lay = random_layout(rng, n)
    f, alpha, w = rng.normal(size=3) * 9.8, rng.normal(size=3) * 20, rng.normal(size=3) * 5
    m = np.array([w[0] ** 2, w[1] ** 2, w[2] ** 2, w[0] * w[1], w[0] * w[2], w[1] * w[2]])
    h = observation_matrix(lay, "12", scaled=False)
    direct = np.einsum("ij,ij->i", lay.axes, specific_force_field(lay.positions, f, alpha, w))
    np.testing.assert_allclose(h @ np.concatenate([f, alpha, m]), direct, rtol=1e-10, atol=1e-10)


def test_model11_reparameterisation_is_exact_when_axes_perpendicular():
    """Under u.r = 0, c_x wx^2 + c_y wy^2 + c_z wz^2 = c_x (wx^2 - wz^2) + c_y (wy^2 - wz^2)."""
    rng = np.random.default_rng(3)
    r = rng.normal(size=(20, 3))
    u = np.cross(r, rng.normal(size=(20, 3)))
    lay = Layout(name="perp", size=1.0, positions=r, axes=u)
    w = rng.normal(size=3)
    f, alpha = rng.normal(size=3), rng.normal(size=3)
    unknown11 = np.concatenate([f, alpha, [w[0] ** 2 - w[2] ** 2, w[1] ** 2 - w[2] ** 2,
                                           w[0] * w[1], w[0] * w[2], w[1] * w[2]]])
    direct = np.einsum("ij,ij->i", lay.axes, specific_force_field(r, f, alpha, w))
    np.testing.assert_allclose(observation_matrix(lay, "11", scaled=False) @ unknown11, direct, atol=1e-10)
    assert evaluate_model(lay, "11").valid


def test_paper_layout_is_exact_under_model9_and_decoder_inverts_it():
    rng = np.random.default_rng(4)
    f, alpha, w = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    readings = np.einsum("ij,ij->i", PAPER.axes, specific_force_field(PAPER.positions, f, alpha, w))
    est = decoder(PAPER, "9") @ readings
    np.testing.assert_allclose(est[:6], np.concatenate([f, alpha]), atol=1e-12)
    np.testing.assert_allclose(est[6:], [w[0] * w[1], w[0] * w[2], w[1] * w[2]], atol=1e-12)
    d = decoder(PAPER, "9")
    np.testing.assert_allclose(d @ observation_matrix(PAPER, "9", scaled=False), np.eye(9), atol=1e-12)


# --- the paper's indices: reference values ------------------------------------------------------

@pytest.mark.parametrize(
    "name, p, w, g",
    [  # seed paper, Table II (four decimals as printed; the [20] row's 0.8860 is an erratum: 0.8660)
        ("chen-cube-6", 1.2247, 1.2247, 1.7321),
        ("zou-nine-a", 1.0000, 1.0408, 1.6073),
        ("zou-nine-b", 1.0000, 1.0408, 1.6073),
        ("schopp-four-triads-12", 0.8660, 1.2247, 1.7748),
        ("wang-edges-12", 0.8660, 1.2247, 1.5),
        ("wang-tetra-triads-12", 0.8660, 1.2247, 1.5),
        ("paper-spherical-12", 0.8660, 0.8660, 1.2247),
    ],
)
def test_table2_reference_values(name, p, w, g):
    ev = evaluate(load_layout(LAYOUTS / f"{name}.yaml"))
    assert ev.paper.p_gdop == pytest.approx(p, abs=5.1e-5)
    assert ev.paper.w_gdop == pytest.approx(w, abs=5.1e-5)
    assert ev.paper.gdop == pytest.approx(g, abs=5.1e-5)


def test_paper_layout_attains_the_bound_exactly():
    """A = D = 4 I, B = 0 (docs/math.md, section 4.2): GDOP = sqrt(18/12) = sqrt(1.5)."""
    j = six_columns(PAPER)
    np.testing.assert_allclose(j.T @ j, 4 * np.eye(6), atol=1e-12)
    ev = evaluate(PAPER)
    assert ev.paper.gdop == pytest.approx(math.sqrt(1.5), abs=1e-12)
    assert ev.paper.p_gdop == pytest.approx(3 / math.sqrt(12), abs=1e-12)


def test_octahedral_triads_attain_the_triaxial_bound():
    """Six orthonormal triads at the octahedron vertices: GDOP = sqrt(22.5/18)."""
    ev = evaluate(load_layout(LAYOUTS / "octa-triads-18.yaml"))
    b = lower_bounds(18, units="triaxial")
    assert ev.paper.gdop == pytest.approx(b.gdop, abs=1e-9) == pytest.approx(math.sqrt(22.5 / 18))
    assert ev.paper.w_gdop == pytest.approx(b.w_gdop, abs=1e-9)


# --- bounds --------------------------------------------------------------------------------------

@given(seeds, st.integers(min_value=6, max_value=30))
@settings(max_examples=60, deadline=None)
def test_bounds_hold_for_random_layouts(seed, n):
    """|r| <= a: p''GDOP, w'GDOP >= 3/sqrt(N), GDOP >= sqrt(18/N), GDOP^2 >= p''^2 + w'^2."""
    lay = random_layout(np.random.default_rng(seed), n)
    ind = evaluate(lay).paper
    assert ind.p_gdop >= 3 / math.sqrt(n) - 1e-12
    assert ind.w_gdop >= 3 / math.sqrt(n) - 1e-12
    assert ind.gdop >= math.sqrt(18 / n) - 1e-12
    assert ind.gdop**2 >= ind.p_gdop**2 + ind.w_gdop**2 - 1e-9


@given(seeds, st.integers(min_value=2, max_value=8))
@settings(max_examples=40, deadline=None)
def test_triaxial_bound_holds(seed, units):
    lay = triaxial_layout(np.random.default_rng(seed), units)
    assert evaluate(lay).paper.gdop >= math.sqrt(22.5 / lay.n) - 1e-12


def test_bound_radius_scaling():
    """|r| <= rho a: GDOP^2 >= 9/N + 9/(rho^2 N)."""
    b = lower_bounds(12, radius_ratio=math.sqrt(3))
    assert b.gdop == pytest.approx(math.sqrt(9 / 12 + 9 / (3 * 12)))


# --- invariances (hypothesis) --------------------------------------------------------------------

def _figures(lay: Layout, models=("6", "11", "12")) -> np.ndarray:
    ev = evaluate(lay)
    vals = [ev.paper.p_gdop, ev.paper.w_gdop, ev.paper.gdop]
    for m in models:
        r = ev.models[m]
        vals += [r.indices.p_gdop, r.indices.w_gdop, r.indices.gdop, r.p_gain, r.w_gain, r.rank]
    return np.array(vals)


@given(seeds, st.integers(min_value=12, max_value=18), st.booleans())
@settings(max_examples=40, deadline=None)
def test_rotation_invariance(seed, n, proper):
    """A rotation (proper or improper) of the whole layout leaves the 6-column indices and models 6 and 12
    unchanged (span of all six rate products is rotation-invariant; model 9's is frame-dependent)."""
    rng = np.random.default_rng(seed)
    lay = random_layout(rng, n)
    q = random_rotation(rng, proper)
    np.testing.assert_allclose(_figures(lay.transformed(q), ("6", "12")), _figures(lay, ("6", "12")), rtol=1e-8)


@given(seeds, st.integers(min_value=11, max_value=18), st.booleans())
@settings(max_examples=30, deadline=None)
def test_rotation_invariance_model11_on_perpendicular_layouts(seed, n, proper):
    """With every u_i perpendicular to r_i (model 11 valid), the traceless rate space is rotation-invariant."""
    rng = np.random.default_rng(seed)
    lay = random_layout(rng, n, on_sphere=True)
    lay = lay.replace(axes=np.cross(lay.positions, lay.axes))
    q = random_rotation(rng, proper)
    assert evaluate_model(lay, "11").valid
    np.testing.assert_allclose(_figures(lay.transformed(q), ("11",)), _figures(lay, ("11",)), rtol=1e-7)


@given(seeds, st.integers(min_value=12, max_value=18))
@settings(max_examples=40, deadline=None)
def test_relabelling_and_sign_flips_invariance(seed, n):
    rng = np.random.default_rng(seed)
    lay = random_layout(rng, n)
    perm = rng.permutation(n)
    signs = rng.choice([-1.0, 1.0], size=n)
    other = lay.replace(positions=lay.positions[perm], axes=lay.axes[perm] * signs[perm, None],
                        names=tuple(lay.names[i] for i in perm))
    allm = tuple(MODELS)
    np.testing.assert_allclose(_figures(other, allm), _figures(lay, allm), rtol=1e-9)


@given(seeds, st.floats(min_value=1e-3, max_value=1e3))
@settings(max_examples=30, deadline=None)
def test_change_of_units_invariance(seed, k):
    """Positions and size scaled together (m -> mm, say) leave every index unchanged."""
    lay = random_layout(np.random.default_rng(seed), 12)
    other = lay.replace(positions=lay.positions * k, size=lay.size * k)
    allm = tuple(MODELS)
    np.testing.assert_allclose(_figures(other, allm), _figures(lay, allm), rtol=1e-8)


def test_signed_permutation_keeps_model9_valid_and_indices():
    """The cube's symmetries (signed permutations) map the paper's layout to model-9-exact layouts."""
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = np.eye(3)[rng.permutation(3)] * rng.choice([-1.0, 1.0], size=3)
        ev = evaluate(PAPER.transformed(q))
        assert ev.models["9"].valid
        assert ev.models["9"].indices.gdop == pytest.approx(math.sqrt(1.5), abs=1e-12)


def test_generic_rotation_breaks_model9_validity():
    rot = random_rotation(np.random.default_rng(8))
    rep = evaluate_model(PAPER.transformed(rot), "9")
    assert not rep.valid and "misspecified" in rep.reason
    assert evaluate_model(PAPER.transformed(rot), "12").indices.gdop == pytest.approx(math.sqrt(1.5))


# --- effective indices ---------------------------------------------------------------------------

@given(seeds, st.integers(min_value=12, max_value=20))
@settings(max_examples=40, deadline=None)
def test_effective_index_is_frisch_waugh_block_and_dominates(seed, n):
    """Effective GDOP^2 = trace of the (f, alpha) block of (H^T H)^-1 (independent formula), >= 6-column
    GDOP^2, strictly when Q^T J != 0 (Loewner order)."""
    lay = random_layout(np.random.default_rng(seed), n)
    ev = evaluate(lay)
    h = observation_matrix(lay, "12")
    c = np.linalg.inv(h.T @ h)
    rep = ev.models["12"]
    rel = 1e-9 + 1e-14 * np.linalg.cond(h) ** 2  # two inverses of H^T H (condition number cond(H)^2) compared
    assert rep.indices.gdop**2 == pytest.approx(np.trace(c[:6, :6]), rel=rel)
    assert rep.p_gain**2 == pytest.approx(np.trace(c[:3, :3]), rel=rel)
    assert rep.w_gain**2 == pytest.approx(np.trace(c[3:6, 3:6]), rel=rel)
    j, q = h[:, :6], h[:, 6:]
    if np.linalg.norm(q.T @ j) > 1e-6:
        assert rep.indices.gdop > ev.paper.gdop
    assert rep.indices.gdop >= ev.paper.gdop - 1e-12


@pytest.mark.parametrize("name", ["paper-spherical-12", "wang-edges-12"])
def test_effective_equals_six_column_when_nuisance_orthogonal(name):
    lay = load_layout(LAYOUTS / f"{name}.yaml")
    h = observation_matrix(lay, "9")
    assert np.linalg.norm(h[:, 6:].T @ h[:, :6]) < 1e-12
    ev = evaluate(lay)
    assert ev.models["9"].indices.gdop == pytest.approx(ev.paper.gdop, abs=1e-12)
    assert ev.models["9"].indices.p_gdop == pytest.approx(ev.paper.p_gdop, abs=1e-12)


def test_effective_exceeds_six_column_for_schopp_reconstruction():
    """Schopp's four triads need the squared-rate terms: model 12 costs GDOP 1.7748 -> 2.4495."""
    ev = evaluate(load_layout(LAYOUTS / "schopp-four-triads-12.yaml"))
    assert ev.models["12"].indices.gdop == pytest.approx(math.sqrt(6), abs=1e-9)
    assert ev.models["12"].indices.gdop > ev.paper.gdop + 0.5


def test_discontinuity_is_flagged_by_the_nuisance_conditioning():
    """The paper's layout under model 12: exact zero squared-rate columns (rank 3); a 1e-7 mounting error
    makes them barely observable, the nuisance block becomes ill-conditioned and the report shows it."""
    rep0 = evaluate_model(PAPER, "12")
    assert rep0.nuisance_rank == 3 and rep0.motion_identifiable
    assert not any(rep0.identifiable[6:9])
    rng = np.random.default_rng(9)
    bumped = PAPER.replace(positions=PAPER.positions + rng.normal(scale=1e-7 * PAPER.size, size=(12, 3)))
    rep1 = evaluate_model(bumped, "12")
    assert rep1.nuisance_rank == 6
    assert rep1.nuisance_condition > 1e4
    assert min(rep1.nuisance_singular_values) < 1e-5


# --- degenerate layouts --------------------------------------------------------------------------

def test_rank_deficient_layouts_give_infinity_with_reason():
    pos = np.random.default_rng(0).normal(size=(8, 3)) * 0.01
    all_z = Layout(name="z", size=0.01, positions=pos, axes=np.tile([0, 0, 1.0], (8, 1)))
    ind = gdop_indices(six_columns(all_z))
    assert math.isinf(ind.p_gdop) and math.isinf(ind.gdop) and "p''" in ind.reason
    at_origin = Layout(name="o", size=0.01, positions=np.zeros((6, 3)), axes=np.eye(3).repeat(2, axis=0))
    ind = evaluate(at_origin).paper
    assert math.isinf(ind.w_gdop) and "w'" in ind.reason and ind.p_gdop == pytest.approx(math.sqrt(1.5))


def test_layout_validation():
    with pytest.raises(ValueError, match="zero vector"):
        Layout(name="x", size=1.0, positions=np.zeros((1, 3)), axes=np.zeros((1, 3)))
    with pytest.raises(ValueError, match="positive"):
        Layout(name="x", size=0.0, positions=np.zeros((1, 3)), axes=np.ones((1, 3)))
    with pytest.raises(ValueError, match="duplicate"):
        Layout(name="x", size=1.0, positions=np.zeros((2, 3)), axes=np.ones((2, 3)), names=("a", "a"))
    lay = Layout(name="x", size=1.0, positions=np.zeros((1, 3)), axes=[[0, 0, 2.0]])
    assert np.allclose(lay.axes, [[0, 0, 1]])
    with pytest.raises(ValueError):
        lay.positions[0, 0] = 1.0  # read-only


def test_noise_sigma_formula():
    rep = evaluate_model(PAPER, "9")
    nz = noise_sigma(rep, size=PAPER.size, density_ug=100.0, bandwidth_hz=100.0)
    sigma = 100e-6 * 9.80665 * 10.0
    assert nz["reading_sigma"] == pytest.approx(sigma)
    assert nz["p_sigma"] == pytest.approx(math.sqrt(0.75) * sigma)
    assert nz["w_sigma"] == pytest.approx(math.sqrt(0.75) * sigma / 0.035)
