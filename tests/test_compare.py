"""Tests of :mod:`layout_opt.compare` and ``layout-opt compare``.

Oracles: layouts built as exact images of others (random orthogonal maps, permutations, sign flips),
perturbed layouts that cannot be images, the cube symmetry group acting on the paper's layout, and the
invariance of every index under equivalence.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.cli.main import main
from layout_opt.compare import Alignment, compare_layouts, distinct_points
from layout_opt.config.layout_file import load_layout
from layout_opt.model import Layout, evaluate

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"
PAPER = LAYOUTS / "paper-spherical-12.yaml"
OCTA = LAYOUTS / "octa-triads-18.yaml"
WANG = LAYOUTS / "wang-edges-12.yaml"


def _random_orthogonal(rng: np.random.Generator, proper: bool) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))  # Haar-distributed orthogonal matrix
    if (np.linalg.det(q) > 0) != proper:
        q[:, 0] = -q[:, 0]
    return q


def _random_layout(rng: np.random.Generator, n: int, geometry: str, size: float = 0.035) -> Layout:
    """Positions [m] of one of several geometries (generic, paired, collinear, planar, at the origin)."""
    if geometry == "generic":
        p = rng.standard_normal((n, 3))
    elif geometry == "pairs":  # sensors two by two at shared points (dual units)
        p = np.repeat(rng.standard_normal(((n + 1) // 2, 3)), 2, axis=0)[:n]
    elif geometry == "collinear":  # all on one line through the origin
        p = rng.standard_normal(n)[:, None] * rng.standard_normal(3)[None, :]
    elif geometry == "planar":
        p = rng.standard_normal((n, 3)) @ np.diag([1.0, 1.0, 0.0]) @ _random_orthogonal(rng, True)
    elif geometry == "origin":
        p = np.zeros((n, 3))
    else:  # pragma: no cover
        raise AssertionError(geometry)
    return Layout("a", size, 0.5 * size * p, rng.standard_normal((n, 3)))


def _image(layout: Layout, q: np.ndarray, perm: np.ndarray, signs: np.ndarray, size: float) -> Layout:
    """B with sensor perm[i] = Q (sensor i of A), axis times signs[i], at size ``size``."""
    pos = np.empty_like(layout.positions)
    ax = np.empty_like(layout.axes)
    pos[perm] = layout.positions @ q.T * (size / layout.size)
    ax[perm] = signs[:, None] * (layout.axes @ q.T)
    names = np.empty(layout.n, dtype=object)
    names[perm] = [f"B{i}" for i in range(layout.n)]
    return Layout("b", size, pos, ax, names=tuple(names))


def _assert_reproduces(al: Alignment, a: Layout, b: Layout, atol: float = 1e-9) -> None:
    """The returned alignment maps A onto B: Q p_A / a_A = p_B[perm] / a_B, Q u_A = s u_B[perm]."""
    perm = np.asarray(al.permutation)
    assert sorted(perm.tolist()) == list(range(b.n))
    assert set(al.signs) <= {-1, 1} and len(al.signs) == a.n
    q = al.rotation
    np.testing.assert_allclose(q @ q.T, np.eye(3), atol=1e-12)
    assert al.proper == (np.linalg.det(q) > 0)
    np.testing.assert_allclose(a.positions @ q.T / a.size, b.positions[perm] / b.size, atol=atol)
    np.testing.assert_allclose(a.positions @ q.T * al.scale, b.positions[perm], atol=atol * b.size)
    np.testing.assert_allclose(a.axes @ q.T, np.asarray(al.signs)[:, None] * b.axes[perm], atol=atol)


GEOMETRIES = st.sampled_from(["generic", "pairs", "collinear", "planar", "origin"])


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 14), geometry=GEOMETRIES, proper=st.booleans(),
       size_b=st.sampled_from([0.035, 35.0, 1.0]))
def test_image_is_equivalent_and_alignment_reproduces_it(seed, n, geometry, proper, size_b):
    rng = np.random.default_rng(seed)
    a = _random_layout(rng, n, geometry)
    q = _random_orthogonal(rng, proper)
    b = _image(a, q, rng.permutation(n), rng.choice([-1, 1], size=n), size_b)
    al = compare_layouts(a, b)
    assert al.equivalent, al.message
    assert al.residual < 1e-9
    assert al.scale == pytest.approx(size_b / a.size)
    _assert_reproduces(al, a, b)
    if geometry == "generic" and n >= 3:
        # a generic layout is chiral: only the true Q aligns it, so properness is that of Q
        assert al.proper == proper
        np.testing.assert_allclose(al.rotation, q, atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 14), geometry=st.sampled_from(["generic", "pairs"]))
def test_one_axis_rotated_by_a_tenth_of_a_radian_is_not_equivalent(seed, n, geometry):
    rng = np.random.default_rng(seed)
    a = _random_layout(rng, n, geometry)
    k = int(rng.integers(n))
    u = a.axes[k]
    w = np.cross(u, rng.standard_normal(3))
    w /= np.linalg.norm(w)
    ax = a.axes.copy()
    ax[k] = np.cos(0.1) * u + np.sin(0.1) * w  # rotated by 0.1 rad in the plane (u, w)
    perturbed = a.replace(axes=ax)
    b = _image(perturbed, _random_orthogonal(rng, bool(rng.integers(2))), rng.permutation(n),
               rng.choice([-1, 1], size=n), 0.035)
    al = compare_layouts(a, b)
    assert not al.equivalent, al.message
    assert al.residual > 1e-3
    assert al.message.startswith("not equivalent")
    # but the mounting points are unchanged
    assert compare_layouts(a, b, positions_only=True).equivalent


def test_noise_below_tol_is_equivalent_above_is_not():
    rng = np.random.default_rng(7)
    a = load_layout(PAPER)
    b = _image(a, _random_orthogonal(rng, True), rng.permutation(a.n), rng.choice([-1, 1], size=a.n), a.size)
    noisy = b.replace(positions=b.positions + 1e-9 * b.size * rng.standard_normal((a.n, 3)),
                      axes=b.axes + 1e-9 * rng.standard_normal((a.n, 3)))
    al = compare_layouts(a, noisy)
    assert al.equivalent and 1e-11 < al.residual < 1e-8
    _assert_reproduces(al, a, noisy, atol=1e-8)
    assert not compare_layouts(a, noisy, tol=1e-12).equivalent
    # the positions-only comparison merges the noisy coincident points at the same tolerance
    assert compare_layouts(a, noisy, positions_only=True).equivalent


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 14), geometry=st.sampled_from(["generic", "pairs"]))
def test_residual_is_least_squares_optimal_under_noise(seed, n, geometry):
    # the reported residual is at most that of the true map (Q, pi, s) used to build B, and no
    # orthogonal matrix near the returned one does better (it is the Procrustes optimum)
    rng = np.random.default_rng(seed)
    a = _random_layout(rng, n, geometry)
    q = _random_orthogonal(rng, bool(rng.integers(2)))
    perm, signs = rng.permutation(n), rng.choice([-1, 1], size=n)
    b = _image(a, q, perm, signs, a.size)
    sigma = 1e-4
    b = b.replace(positions=b.positions + sigma * b.size * rng.standard_normal((n, 3)),
                  axes=b.axes + sigma * rng.standard_normal((n, 3)))

    def residual(qq, pp, ss):
        dp = a.positions @ qq.T / a.size - b.positions[pp] / b.size
        du = a.axes @ qq.T - ss[:, None] * b.axes[pp]
        return np.sqrt((np.sum(dp**2) + np.sum(du**2)) / n)

    al = compare_layouts(a, b, tol=1e-2)
    assert al.equivalent
    p_al, s_al = np.asarray(al.permutation), np.asarray(al.signs)
    assert al.residual == pytest.approx(residual(al.rotation, p_al, s_al), rel=1e-9)
    assert al.residual <= residual(q, perm, signs) + 1e-15
    for _ in range(10):
        k = rng.standard_normal(3) * 1e-3
        skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        r = np.linalg.matrix_power(np.eye(3) + skew / 64, 64)  # ~ expm(skew), orthogonal to O(|k|^2/64)
        u, _, vt = np.linalg.svd(r)
        assert al.residual <= residual(u @ vt @ al.rotation, p_al, s_al) + 1e-15


def test_different_numbers_of_sensors_are_not_equivalent():
    a = load_layout(PAPER)
    b = Layout("b", a.size, a.positions[:11], a.axes[:11])
    al = compare_layouts(a, b)
    assert not al.equivalent
    assert al.residual == np.inf and al.rotation is None and al.permutation == []
    assert al.message == "different numbers of sensors: 12 vs 11"
    # dropping a sensor keeps the six mounting points
    assert compare_layouts(a, b, positions_only=True).equivalent


def _cube_group() -> list[np.ndarray]:
    """The 48 signed permutation matrices: the full symmetry group of the cube (O_h)."""
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product([1.0, -1.0], repeat=3):
            m = np.zeros((3, 3))
            m[range(3), perm] = signs
            out.append(m)
    return out


def test_paper_layout_is_equivalent_to_its_images_under_the_cube_group():
    a = load_layout(PAPER)
    rng = np.random.default_rng(3)
    group = _cube_group()
    assert len(group) == 48
    ref = evaluate(a).paper
    for g in group:
        b = _image(a, g, rng.permutation(a.n), rng.choice([-1, 1], size=a.n), a.size)
        al = compare_layouts(a, b)
        assert al.equivalent and al.residual < 1e-12, al.message
        _assert_reproduces(al, a, b, atol=1e-12)
        # equivalent layouts have the same indices (an independent check of the notion)
        assert evaluate(b).paper.gdop == pytest.approx(ref.gdop, abs=1e-12)
    # the paper's layout has improper symmetries: its mirror image is reached by a proper rotation
    mirror = compare_layouts(a, a.transformed(np.diag([1.0, 1.0, -1.0])))
    assert mirror.equivalent and mirror.proper


def test_chiral_layout_and_its_mirror_need_an_improper_rotation():
    rng = np.random.default_rng(11)
    a = _random_layout(rng, 8, "generic")
    al = compare_layouts(a, a.transformed(np.diag([-1.0, 1.0, 1.0])))
    assert al.equivalent and not al.proper
    np.testing.assert_allclose(al.rotation, np.diag([-1.0, 1.0, 1.0]), atol=1e-12)


def test_paper_and_octahedral_triads_share_their_mounting_points_only():
    paper, octa = load_layout(PAPER), load_layout(OCTA)
    full = compare_layouts(paper, octa)
    assert not full.equivalent and "12 vs 18" in full.message
    pos = compare_layouts(paper, octa, positions_only=True)
    assert pos.equivalent and pos.residual < 1e-12
    assert pos.multiplicities_match is False and pos.signs == []
    assert [len(g) for g in pos.points_a] == [2] * 6 and [len(g) for g in pos.points_b] == [3] * 6
    # the matched points coincide after the rotation
    q = pos.rotation
    for i, j in enumerate(pos.permutation):
        pa = paper.positions[list(pos.points_a[i])].mean(axis=0) / paper.size
        pb = octa.positions[list(pos.points_b[j])].mean(axis=0) / octa.size
        np.testing.assert_allclose(q @ pa, pb, atol=1e-12)


def test_wang_edges_is_not_the_paper_layout():
    paper, wang = load_layout(PAPER), load_layout(WANG)
    al = compare_layouts(wang, paper)
    assert not al.equivalent and al.residual > 0.1
    pos = compare_layouts(wang, paper, positions_only=True)
    assert not pos.equivalent and "12 vs 6" in pos.message


def test_reference_layouts_are_equivalent_only_to_themselves():
    layouts = [load_layout(f) for f in sorted(LAYOUTS.glob("*.yaml"))]
    assert len(layouts) >= 5
    for x, y in itertools.combinations_with_replacement(layouts, 2):
        al = compare_layouts(x, y)
        assert al.equivalent == (x is y), (x.name, y.name, al.message)
        if x is y:
            assert al.residual == 0.0


def test_positions_only_prefers_matching_multiplicities():
    # two sensors at +x, one at -x: the half-turn about z and the identity both map the point set
    # {+x, -x} onto itself, but only the identity keeps the sensor counts
    a = Layout("a", 1.0, [[1, 0, 0], [1, 0, 0], [-1, 0, 0]], np.eye(3))
    q = _random_orthogonal(np.random.default_rng(5), True)
    al = compare_layouts(a, a.transformed(q), positions_only=True)
    assert al.equivalent and al.multiplicities_match is True
    np.testing.assert_allclose(al.rotation @ [1, 0, 0], q @ [1, 0, 0], atol=1e-12)


def test_units_do_not_matter_only_positions_over_size():
    a = load_layout(PAPER)
    mm = a.replace(size=35.0, positions=a.positions * 1000.0)
    al = compare_layouts(a, mm)
    assert al.equivalent and al.scale == pytest.approx(1000.0)
    bigger = a.replace(positions=a.positions * 1.01)  # same size, larger radius: not the same array
    assert not compare_layouts(a, bigger).equivalent


def test_distinct_points_groups_coincident_sensors():
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 0], [1, 0, 1e-9], [2, 0, 0]], dtype=float)
    assert distinct_points(p, merge=1e-6) == ((0, 2), (1, 3), (4,))
    assert distinct_points(p, merge=1e-12) == ((0, 2), (1,), (3,), (4,))


@pytest.mark.parametrize("tol", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_tolerance_is_rejected(tol):
    a = load_layout(PAPER)
    with pytest.raises(ValueError, match="tol must be a positive number"):
        compare_layouts(a, a, tol=tol)


# ---------------------------------------------------------------------------------------------- CLI


def test_cli_text(capsys):
    assert main(["compare", str(PAPER), str(PAPER)]) == 0
    out = capsys.readouterr().out
    assert "equivalent: yes" in out
    assert "rotation Q (proper, det +1" in out
    assert "A1 -> A1" in out and "sign flips (Q u_A = -u_B): none" in out
    assert "status documented" in out


def test_cli_not_equivalent_exits_zero_and_labels_the_guess(capsys):
    assert main(["compare", str(PAPER), str(WANG)]) == 0
    out = capsys.readouterr().out
    assert "equivalent: no" in out and "status guess" in out


def test_cli_json_positions_only(capsys):
    assert main(["compare", str(PAPER), str(OCTA), "--positions-only", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["equivalent"] is True and data["residual"] < 1e-12
    assert data["proper"] is True and len(data["rotation"]) == 3
    assert data["permutation"]["A1+A2"] == "T1x+T1y+T1z"
    assert data["signs"] == {} and data["multiplicities_match"] is False


def test_cli_json_full(tmp_path, capsys):
    a = load_layout(PAPER)
    rng = np.random.default_rng(1)
    perm = rng.permutation(a.n)
    signs = rng.choice([-1, 1], size=a.n)
    b = _image(a, _cube_group()[17], perm, signs, a.size)
    from layout_opt.io import write_layout

    path = tmp_path / "b.yaml"
    write_layout(path, b)
    assert main(["compare", str(PAPER), str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["equivalent"] is True
    assert set(data) >= {"equivalent", "residual", "rotation", "proper", "permutation", "signs"}
    assert set(data["permutation"]) == set(a.names) and set(data["permutation"].values()) == set(b.names)
    al = compare_layouts(a, load_layout(path))
    assert data["permutation"] == {a.names[i]: b.names[j] for i, j in enumerate(al.permutation)}


def test_cli_json_different_n_gives_nulls(capsys):
    assert main(["compare", str(PAPER), str(OCTA), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["equivalent"] is False and data["residual"] is None and data["rotation"] is None


def test_cli_bad_input(tmp_path, capsys):
    assert main(["compare", str(tmp_path / "missing.yaml"), str(PAPER)]) == 2
    assert "missing.yaml" in capsys.readouterr().err
    assert main(["compare", str(PAPER), str(PAPER), "--tol", "0"]) == 2
    assert "--tol: expected a positive number" in capsys.readouterr().err
