"""Parity space, detectability/isolability and failure combinatorics (layout_opt.redundancy)."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.config.layout_file import load_layout
from layout_opt.model import Layout, evaluate_model, observation_matrix
from layout_opt.redundancy import (
    failure_analysis,
    parity_analysis,
    parity_basis,
    remove_sensors,
    single_failure_gdop,
)

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"


def paper() -> Layout:
    return load_layout(LAYOUTS / "paper-spherical-12.yaml")


def random_layout(seed: int, n: int = 12, size: float = 0.05) -> Layout:
    rng = np.random.default_rng(seed)
    pos = rng.normal(size=(n, 3))
    pos *= size / np.linalg.norm(pos, axis=1, keepdims=True) * rng.uniform(0.5, 1.0, size=(n, 1))
    return Layout("random", size, pos, rng.normal(size=(n, 3)))


# ------------------------------------------------------------------------------------------------
# parity basis: definitions checked against independent formulas
# ------------------------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(10, 16), model=st.sampled_from(["6", "9"]))
def test_parity_basis_is_orthonormal_left_null_space(seed, n, model):
    lay = random_layout(seed, n)
    h = observation_matrix(lay, model)
    v = parity_basis(h)
    assert v.shape == (n, n - np.linalg.matrix_rank(h))
    np.testing.assert_allclose(v.T @ v, np.eye(v.shape[1]), atol=1e-12)
    np.testing.assert_allclose(v.T @ h, 0.0, atol=1e-12)
    # V V^T = I - H H^+ (the basis-free projector)
    np.testing.assert_allclose(v @ v.T, np.eye(n) - h @ np.linalg.pinv(h), atol=1e-10)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), angle=st.floats(0.0, 2 * math.pi), perm_seed=st.integers(0, 1000),
       model=st.sampled_from(["6", "12"]))
def test_parity_quantities_invariant_under_rotation_and_relabelling(seed, angle, perm_seed, model):
    """Models 6 and 12 are rotation-invariant (model 9's product columns are tied to body axes)."""
    lay = random_layout(seed, 14)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]) @ np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    a = parity_analysis(lay, model)
    b = parity_analysis(lay.transformed(rot), model)
    np.testing.assert_allclose(b.norms, a.norms, atol=1e-10)
    np.testing.assert_allclose(np.abs(b.cos), np.abs(a.cos), atol=1e-9)
    perm = np.random.default_rng(perm_seed).permutation(lay.n)
    p = lay.replace(positions=lay.positions[perm], axes=lay.axes[perm], names=tuple(lay.names[i] for i in perm))
    cp = parity_analysis(p, model)
    np.testing.assert_allclose(cp.norms, a.norms[perm], atol=1e-10)
    np.testing.assert_allclose(np.abs(cp.cos), np.abs(a.cos)[np.ix_(perm, perm)], atol=1e-9)
    # flipping the sign of an axis flips the sign of that sensor's parity vector only
    flip = lay.replace(axes=lay.axes * np.where(np.arange(lay.n) == 3, -1.0, 1.0)[:, None])
    np.testing.assert_allclose(np.abs(parity_analysis(flip, model).cos), np.abs(a.cos), atol=1e-9)


def test_duplicated_sensor_closed_form():
    """Six generic sensors plus a copy of the first (model 6): p = 1, V = (e_1 - e_7)/sqrt(2).

    So A1 and A7 are detectable with |v| = 1/sqrt(2) and indistinguishable; A2..A6 are undetectable.
    """
    base = random_layout(3, 6)
    lay = base.replace(positions=np.vstack([base.positions, base.positions[:1]]),
                       axes=np.vstack([base.axes, base.axes[:1]]), names=())
    par = parity_analysis(lay, "6")
    assert par.dim == 1
    np.testing.assert_allclose(par.norms, [2**-0.5, 0, 0, 0, 0, 0, 2**-0.5], atol=1e-9)
    assert par.detectable == (True, False, False, False, False, False, True)
    assert par.group_names() == [["A1", "A7"]]
    assert not par.isolable
    assert [lay.names[i] for i in par.undetectable] == ["A2", "A3", "A4", "A5", "A6"]
    fa = failure_analysis(lay, "6")
    # removing any one of A2..A6 loses the motion; removing A1 or A7 does not
    assert fa.counts[0].solvable == 2 and fa.tolerates == 0


def test_generic_layout_is_isolable_and_perturbation_breaks_parallelism():
    lay = random_layout(11, 12)
    par = parity_analysis(lay, "6")
    assert par.dim == 6 and par.isolable and par.min_angle_deg > 1.0
    # and the checker can fail: the duplicated-sensor layout above is not isolable (tested there)


# ------------------------------------------------------------------------------------------------
# the paper's layout (seed paper, Section II-D, Table III)
# ------------------------------------------------------------------------------------------------


def axis_groups(lay: Layout) -> list[list[str]]:
    """Sensors grouped by the body axis their sensitive axis lies along (the paper's Table III)."""
    k = np.argmax(np.abs(lay.axes), axis=1)
    return sorted([lay.names[i] for i in np.flatnonzero(k == j)] for j in range(3))


def test_paper_layout_model9_parity_claims():
    lay = paper()
    par = parity_analysis(lay, "9")
    assert par.model_valid
    assert par.dim == 3  # 12 readings, 9 unknowns
    assert all(par.detectable)  # fault detection: possible
    np.testing.assert_allclose(par.norms, 0.5, atol=1e-12)  # each group's parity vector is (1,1,1,1)/2
    assert not par.isolable  # fault isolation: only down to the axis group
    assert sorted(par.group_names()) == axis_groups(lay)
    assert par.min_angle_deg == pytest.approx(0.0, abs=1e-6)
    # parity vectors of different groups are orthogonal
    c = np.abs(par.cos)
    grp = {s: gi for gi, g in enumerate(axis_groups(lay)) for s in g}
    for i, j in itertools.combinations(range(12), 2):
        expect = 1.0 if grp[lay.names[i]] == grp[lay.names[j]] else 0.0
        assert c[i, j] == pytest.approx(expect, abs=1e-9)


def test_paper_64_combinations_by_brute_force_rank():
    """The paper's '64 combinations' (9-of-12 subsets solving model 9) by numpy.linalg.matrix_rank."""
    lay = paper()
    h = observation_matrix(lay, "9")
    brute = sum(np.linalg.matrix_rank(h[list(keep)]) == 9 for keep in itertools.combinations(range(12), 9))
    assert brute == 64 == 4**3
    fa = failure_analysis(lay, "9")
    by_k = {c.k: c for c in fa.counts}
    assert by_k[3].solvable == 64 and by_k[3].total == 220 and by_k[3].exact
    assert by_k[2].solvable == 66 - 3 * math.comb(4, 2)  # two failures in one axis group are fatal
    assert by_k[1].solvable == 12
    assert by_k[4].solvable == 0
    assert fa.tolerates == 1
    # GDOP after one failure: closed form from the decoupled groups is sqrt(2) (full: sqrt(1.5))
    assert by_k[1].worst_gdop == pytest.approx(math.sqrt(2.0), rel=1e-12)
    assert fa.gdop == pytest.approx(math.sqrt(1.5), rel=1e-12)


def test_paper_model6_is_isolable():
    par = parity_analysis(paper(), "6")
    assert par.dim == 6 and all(par.detectable) and par.isolable
    assert failure_analysis(paper(), "6").tolerates == 3


# ------------------------------------------------------------------------------------------------
# failure combinatorics against the model's own evaluation of each reduced layout
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", ["6", "9", "12"])
def test_failure_counts_match_evaluate_model_on_reduced_layouts(model):
    lay = load_layout(LAYOUTS / "octa-triads-18.yaml") if model == "12" else random_layout(5, 13)
    fa = failure_analysis(lay, model, k_max=2)
    full = evaluate_model(lay, model)
    for c in fa.counts:
        solv, motion, gd = 0, 0, []
        for removed in itertools.combinations(range(lay.n), c.k):
            rep = evaluate_model(remove_sensors(lay, removed), model)
            ok = all(r or not f for r, f in zip(rep.identifiable, full.identifiable, strict=True))
            solv += ok
            motion += rep.motion_identifiable
            if ok:
                gd.append(rep.indices.gdop)
        assert (c.solvable, c.motion_solvable) == (solv, motion)
        assert c.worst_gdop == pytest.approx(max(gd), rel=1e-9)
        assert c.mean_gdop == pytest.approx(float(np.mean(gd)), rel=1e-9)


def test_single_failure_gdop_matches_reduced_layouts():
    lay = random_layout(8, 12)
    g = single_failure_gdop(lay, "9")
    ref = [evaluate_model(remove_sensors(lay, [i]), "9").indices.gdop for i in range(12)]
    np.testing.assert_allclose(g, ref, rtol=1e-10)


def test_sampling_beyond_cap_is_seeded_and_consistent():
    lay = paper()  # model 6, k = 5: 732 of 792 patterns solvable (exact enumeration)
    exact = failure_analysis(lay, "6", k_max=5)
    a = failure_analysis(lay, "6", k_max=5, max_patterns=400, rng=7)
    b = failure_analysis(lay, "6", k_max=5, max_patterns=400, rng=7)
    c = failure_analysis(lay, "6", k_max=5, max_patterns=400, rng=8)
    assert a == b
    assert a.counts[4] != c.counts[4]
    k5 = a.counts[4]
    assert not k5.exact and k5.evaluated == 400 and k5.total == 792
    assert a.counts[2].exact and a.counts[2] == exact.counts[2]  # C(12, 3) = 220 <= 400: enumerated
    assert not a.counts[3].exact  # C(12, 4) = 495 > 400: sampled
    frac = exact.counts[4].solvable / 792
    assert 0 < frac < 1
    assert abs(k5.solvable / 400 - frac) < 5 * math.sqrt(frac * (1 - frac) / 400)
    assert k5.worst_gdop <= exact.counts[4].worst_gdop + 1e-12
    assert abs(k5.mean_gdop - exact.counts[4].mean_gdop) < 0.1 * exact.counts[4].mean_gdop
    # a sampled k never proves tolerance: exact proves 3, the capped run only up to k = 3 as well
    assert exact.tolerates == 3 and a.tolerates == 3


def test_rank_deficient_nuisance_definition():
    """Model 12 on the paper layout: the squared-rate columns vanish, so H (12 columns) has rank 9.

    'Solvable' then means the nine identifiable unknowns stay identifiable: the same counts as model 9.
    """
    lay = paper()
    f12, f9 = failure_analysis(lay, "12"), failure_analysis(lay, "9")
    assert [c.solvable for c in f12.counts] == [c.solvable for c in f9.counts]
    assert f12.identifiable == (True,) * 6 + (False,) * 3 + (True,) * 3
    assert parity_analysis(lay, "12").dim == 3


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown model"):
        parity_analysis(paper(), "7")
    with pytest.raises(ValueError, match="k_max"):
        failure_analysis(paper(), "9", k_max=12)
    with pytest.raises(ValueError, match="max_patterns"):
        failure_analysis(paper(), "9", max_patterns=0)


# ------------------------------------------------------------------------------------------------
# The parity projector decides failure tolerance (matrix determinant lemma), an independent oracle:
# for H of full column rank, H without the rows S keeps full column rank iff det P_SS != 0, since
# det(M - H_S^T H_S) = det M det(I - H_S M^-1 H_S^T) = det M det P_SS. Hence pattern {i} is solvable
# iff P_ii > 0 (sensor i detectable), and every pair is solvable iff every single fault is isolable.
# ------------------------------------------------------------------------------------------------

_SITES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1],
                   [1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
_AXES = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1]], dtype=float)


@settings(max_examples=30, deadline=None)
@given(sites=st.lists(st.integers(0, 9), min_size=9, max_size=12),
       axes=st.lists(st.integers(0, 5), min_size=12, max_size=12),
       model=st.sampled_from(["6", "9"]))
def test_failure_counts_are_principal_minors_of_the_parity_projector(sites, axes, model):
    from hypothesis import assume

    n = len(sites)
    lay = Layout("d", 0.04, 0.04 * _SITES[sites], _AXES[axes[:n]])
    h = observation_matrix(lay, model)
    assume(np.linalg.matrix_rank(h) == h.shape[1])
    par = parity_analysis(lay, model)
    p = par.projector
    fa = failure_analysis(lay, model, k_max=min(3, n - h.shape[1]))
    for c in fa.counts:
        minors = [abs(np.linalg.det(p[np.ix_(s, s)])) for s in itertools.combinations(range(n), c.k)]
        assert c.solvable == sum(m > 1e-9 for m in minors), c
        assert all(m < 1e-9 or m > 1e-6 for m in minors)  # no borderline case hides a tolerance issue
    frac = [c.solvable / c.total for c in fa.counts]
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(frac))
    if fa.counts:
        assert (fa.counts[0].solvable == n) == all(par.detectable)
    if len(fa.counts) >= 2 and all(par.detectable):
        assert (fa.counts[1].solvable == math.comb(n, 2)) == par.isolable
        assert (fa.tolerates >= 2) == par.isolable


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), model=st.sampled_from(["6", "9"]))
def test_gdop_grows_as_sensors_fail(seed, model):
    """Removing rows can only shrink H^T H, so every single-failure GDOP is at least the full one; and
    the solvable fraction of k-patterns never increases with k (each solvable (k+1)-set has k+1
    solvable k-subsets, each solvable k-set at most N-k solvable supersets)."""
    lay = random_layout(seed, 13)
    fa = failure_analysis(lay, model, k_max=3)
    assert np.all(single_failure_gdop(lay, model) >= fa.gdop * (1 - 1e-12))
    solv = [c.solvable / c.total for c in fa.counts]
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(solv))
