"""Point groups and orbits: group axioms, orders, invariance, and the paper's layout as one Oh orbit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt import load_layout
from layout_opt.compare import compare_layouts
from layout_opt.geometry.symmetry import (
    GROUP_NAMES,
    achievable_orbit_sizes,
    is_invariant,
    orbit_layout,
    orbit_size,
    point_group,
    possible_counts,
)
from layout_opt.model import Layout, evaluate

ROOT = Path(__file__).resolve().parents[1]
PAPER = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
ORDERS = {"C1": 1, "C2": 2, "C3": 3, "C4": 4, "C5": 5, "C6": 6, "D2": 4, "D3": 6, "D4": 8, "D5": 10, "D6": 12,
          "T": 12, "O": 24, "I": 60, "Td": 24, "Oh": 48, "Ih": 120, "Ci": 2, "Cs": 2, "mirror:xy": 2,
          "mirror:yz": 2, "mirror:zx": 2}


@pytest.mark.parametrize("name", GROUP_NAMES)
def test_group_axioms_and_order(name):
    g = point_group(name)
    assert g.order == ORDERS[name]
    m = g.matrices
    np.testing.assert_allclose(m[0], np.eye(3))
    np.testing.assert_allclose(np.einsum("gij,gkj->gik", m, m), np.broadcast_to(np.eye(3), m.shape), atol=1e-12)
    keys = {tuple(np.round(x, 6).ravel() + 0.0) for x in m}
    for a in m:  # closed under products
        for b in m[:: max(1, g.order // 12)]:
            assert tuple(np.round(a @ b, 6).ravel() + 0.0) in keys
    assert g.proper == (name in ("C1", "C2", "C3", "C4", "C5", "C6", "D2", "D3", "D4", "D5", "D6", "T", "O", "I"))


def test_unknown_group_lists_the_names():
    with pytest.raises(ValueError, match="unknown symmetry group 'Q7'; expected one of C1, C2"):
        point_group("Q7")


def test_paper_layout_is_one_oh_orbit_of_a_dual_unit():
    """Six dual units at the face centres with coordinate tangent axes = G.(a e_x, {e_y, e_z}), G = Oh."""
    oh = point_group("Oh")
    assert is_invariant(PAPER.positions, PAPER.axes, oh)
    assert orbit_size(oh, [1, 0, 0], [[0, 1, 0], [0, 0, 1]]) == 6
    pos, ax = orbit_layout(oh, [(np.array([0.035, 0, 0]), np.array([[0, 1.0, 0], [0, 0, 1.0]]))])
    lay = Layout(name="orbit", size=0.035, positions=pos, axes=ax)
    assert lay.n == 12 and compare_layouts(lay, PAPER).equivalent


def test_invariance_detects_a_perturbation():
    moved = PAPER.positions.copy()
    moved[0] += [0, 1e-4, 0]
    assert not is_invariant(moved, PAPER.axes, point_group("Oh"))
    assert is_invariant(moved, PAPER.axes, point_group("C1"))


@given(st.sampled_from(["C3", "D4", "T", "O", "Td", "Oh", "I", "mirror:zx"]), st.integers(0, 2**32 - 1))
@settings(max_examples=25, deadline=None)
def test_orbit_layouts_are_invariant_and_keep_indices_under_the_group(name, seed):
    rng = np.random.default_rng(seed)
    g = point_group(name)
    p = rng.normal(size=3)
    u = rng.normal(size=(1, 3))
    pos, ax = orbit_layout(g, [(p / np.linalg.norm(p), u)])
    assert pos.shape[0] == g.order  # generic seed: full orbit
    assert is_invariant(pos, ax, g)
    lay = Layout(name="o", size=1.0, positions=pos, axes=ax)
    for q in g.matrices[:5]:
        assert evaluate(lay.transformed(q)).paper.gdop == pytest.approx(evaluate(lay).paper.gdop, rel=1e-9)


def test_orbit_sizes():
    """Oh on the sphere: vertices of the octahedron (6), cube (8), cuboctahedron (12), 24, 48."""
    assert achievable_orbit_sizes(point_group("Oh"), "single") == [6, 8, 12, 24, 48]
    assert achievable_orbit_sizes(point_group("Oh"), "dual", tangent=True) == [6, 12, 24, 48]
    assert achievable_orbit_sizes(point_group("T"), "triaxial") == [4, 6, 12]
    assert possible_counts(point_group("Oh"), "dual", n_max=30, tangent=True) == [12, 24]
    assert possible_counts(point_group("T"), "single", n_max=14) == [4, 6, 8, 10, 12, 14]
