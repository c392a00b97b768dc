"""Facts 1 to 3 of docs/crb.md as properties over arbitrary layouts (hypothesis), beside the named-layout tests
of tests/test_crb_bound.py: homogeneity in omega, rank 6 (= rank of the static columns) at omega = 0 and the
+-omega symmetry, and model 6 <= CRB(f, alpha) <= the linear rate-product model. Each check is shown to reject a
wrong claim too."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.crb.bound import crb
from layout_opt.crb.fisher import fisher, static_columns
from layout_opt.model import Layout, observation_matrix, specific_force_field

SIZE = 0.035


@st.composite
def layouts(draw, min_n: int = 6, max_n: int = 18):
    """N single axes at arbitrary points of the cube [-a, a]^3, arbitrary axes (seeded through hypothesis)."""
    n = draw(st.integers(min_n, max_n))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    axes = rng.standard_normal((n, 3))
    return Layout(name="h", size=SIZE, positions=rng.uniform(-SIZE, SIZE, (n, 3)), axes=axes)


omegas = st.tuples(*[st.floats(-5, 5) for _ in range(3)]).map(np.array).filter(lambda w: np.linalg.norm(w) > 0.05)


def _readings(layout: Layout, f, alpha, w) -> np.ndarray:
    return np.einsum("ij,ij->i", layout.axes, specific_force_field(layout.positions, f, alpha, w))


@settings(max_examples=25)
@given(layouts(), omegas, st.floats(0.1, 10.0), st.booleans())
def test_homogeneity_in_omega(layout, w, s, flip):
    """CRB(f, alpha) depends only on the line of omega; CRB_omega scales as 1 / s^2 (fact 1)."""
    s = -s if flip else s
    ref, res = crb(layout, w), crb(layout, s * w)
    assert res.rank == ref.rank
    if ref.rank < 9:  # an unidentifiable layout (few sensors): the same directions at every scale
        return
    np.testing.assert_allclose(res.crb[:6, :6], ref.crb[:6, :6], rtol=1e-7, atol=1e-12 * np.abs(ref.crb).max())
    np.testing.assert_allclose(res.crb_omega * s**2, ref.crb_omega, rtol=1e-7,
                               atol=1e-12 * np.abs(ref.crb_omega).max())


@settings(max_examples=25)
@given(layouts(min_n=3), omegas)
def test_rest_rank_is_the_static_rank_and_plus_minus_omega_read_alike(layout, w):
    """At omega = 0 the omega columns vanish: rank I = rank [u, r x u] <= 6, = 6 whenever (f, alpha) is resolved;
    h is even in omega, so +omega and -omega give the same readings and Fishers equal up to the omega signs."""
    i0 = fisher(layout.positions, layout.axes, np.zeros(3))
    assert np.all(i0[6:, :] == 0) and np.all(i0[:, 6:] == 0)
    j = np.stack(static_columns(layout.positions, layout.axes), axis=1)  # (N, 6)
    res = crb(layout, np.zeros(3))
    assert res.rank == np.linalg.matrix_rank(j / np.repeat([1.0, SIZE], 3)) <= 6
    if layout.n >= 6:  # generic axes and points: f and alpha resolved
        assert res.rank == 6 and res.f_identifiable and res.alpha_identifiable and not res.omega_identifiable
    f, alpha = np.array([0.1, -0.2, 9.80665]), np.array([3.0, -1.0, 0.5])
    np.testing.assert_allclose(_readings(layout, f, alpha, w), _readings(layout, f, alpha, -w), rtol=0,
                               atol=1e-14)
    d = np.diag([1.0] * 6 + [-1.0] * 3)
    np.testing.assert_allclose(fisher(layout.positions, layout.axes, -w), d @ fisher(layout.positions, layout.axes,
                                                                                      w) @ d, rtol=1e-12, atol=1e-9)


def _effective(layout: Layout, model: str) -> np.ndarray:
    h = observation_matrix(layout, model)
    return np.linalg.pinv(h.T @ h)[:6, :6]


def _loewner_gaps(layout: Layout, w, sigma: float = 0.01) -> tuple[float, float]:
    """(min eig of CRB - model 6, min eig of model 12 - CRB), (f, a alpha) per unit sigma."""
    res = crb(layout, w, sigma=sigma)
    g = np.repeat([1.0, layout.size], 3)
    c = res.crb[:6, :6] * g[:, None] * g[None, :] / sigma**2
    return float(np.linalg.eigvalsh(c - _effective(layout, "6")).min()), \
        float(np.linalg.eigvalsh(_effective(layout, "12") - c).min())


@settings(max_examples=20)
@given(layouts(min_n=13, max_n=20), omegas)
def test_model6_below_crb_below_the_linear_rate_model(layout, w):
    """Fact 3 on arbitrary layouts with enough sensors for model 12 (N > 12)."""
    lo, hi = _loewner_gaps(layout, w)
    scale = np.trace(_effective(layout, "12"))
    assert lo >= -1e-9 * scale and hi >= -1e-9 * scale


def test_the_order_check_rejects_swapped_bounds():
    """Can-fail: on a coupled random layout the bound lies strictly between (not below model 6, not above 12)."""
    rng = np.random.default_rng(8)
    lay = Layout(name="r", size=SIZE, positions=rng.uniform(-SIZE, SIZE, (14, 3)), axes=rng.standard_normal((14, 3)))
    w = np.array([0.8, -1.3, 0.5])
    res = crb(lay, w)
    g = np.repeat([1.0, SIZE], 3)
    c = res.crb[:6, :6] * g[:, None] * g[None, :] / res.sigma_ref**2
    c6, c12 = _effective(lay, "6"), _effective(lay, "12")
    assert np.trace(c) > np.trace(c6) * 1.01 and np.trace(c) < np.trace(c12) * 0.99
    assert np.linalg.eigvalsh(c6 - c).min() < -1e-6  # "CRB <= model 6" would be rejected
    assert np.linalg.eigvalsh(c - c12).min() < -1e-6  # "CRB >= model 12" would be rejected


@pytest.mark.parametrize("n", [9, 12])
def test_rest_rank_check_rejects_a_nonzero_rate(n):
    """Can-fail: away from omega = 0 a generic layout with N >= 9 has rank 9, not 6, and nonzero omega columns."""
    rng = np.random.default_rng(n)
    lay = Layout(name="r", size=SIZE, positions=rng.uniform(-SIZE, SIZE, (n, 3)), axes=rng.standard_normal((n, 3)))
    assert crb(lay, (0.3, -0.2, 0.9)).rank == 9
    assert np.abs(fisher(lay.positions, lay.axes, np.array([0.3, -0.2, 0.9]))[6:, 6:]).max() > 0
