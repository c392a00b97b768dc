"""Mounts (cube, plane, cylinder, sites), mounting constraints and model 9 with single units."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.config.problem import problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.geometry.constraints import MountConstraints, constraint_report, separation_infeasible
from layout_opt.geometry.faces import octahedral_group
from layout_opt.geometry.model9 import (
    Model9SinglePattern,
    _canonical,
    isotropy_possible,
    model9_single_patterns,
    types_of_counts,
)
from layout_opt.geometry.mounts import (
    CubeParameterisation,
    CylinderParameterisation,
    PlaneParameterisation,
    _canonical_counts,
    cube_face_patterns,
)
from layout_opt.geometry.sites import SiteSet, count_selections, default_site_axes, enumerate_sites
from layout_opt.model import Layout, evaluate_model, lower_bounds
from layout_opt.optimize import optimize
from layout_opt.problem import DesignProblem, plane_resolution_note
from layout_opt.symbolic import compile_problem

PARAMS = [
    CubeParameterisation(6, 0.03, "single", "free", (0, 1, 2, 3, 4, 5)),
    CubeParameterisation(6, 0.03, "single", "tangent", (0, 0, 2, 3, 5, 5)),
    CubeParameterisation(8, 0.03, "dual", "tangent", (0, 3, 4, 4)),
    CubeParameterisation(9, 0.03, "triaxial", "free", (1, 2, 5)),
    PlaneParameterisation(9, 0.05, 0.02, "triaxial", "aligned"),
    PlaneParameterisation(7, 0.05, 0.02, "single", "free"),
    CylinderParameterisation(7, 0.02, 0.06, "single", "tangent"),
    CylinderParameterisation(8, 0.02, 0.06, "dual", "free"),
]


@pytest.mark.parametrize("par", PARAMS, ids=lambda p: f"{type(p).__name__}-{p.units}-{p.axes}")
def test_parameterisations_are_on_their_mount_and_match_numpy(par):
    rng = np.random.default_rng(1)
    compiled = compile_problem(par, "6", (("gdop", 1.0),), ())
    for _ in range(3):
        th = par.random(rng)
        lay = par.layout(th)
        x = lay.positions / par.size
        if isinstance(par, CubeParameterisation):
            for k, f in enumerate(par.faces):
                pts = x[k * par.unit_size:(k + 1) * par.unit_size]
                assert np.allclose(pts[:, f // 2], 1.0 if f % 2 == 0 else -1.0)
                assert np.all(np.abs(pts) <= 1 + 1e-12)
            nrm = np.array([np.eye(3)[f // 2] for f in par.faces for _ in range(par.unit_size)])
        elif isinstance(par, PlaneParameterisation):
            assert np.allclose(x[:, 2], 0) and np.all(np.abs(lay.positions[:, 1]) <= par.half_width + 1e-15)
            nrm = np.tile([0.0, 0.0, 1.0], (par.n, 1))
        else:
            assert np.allclose(np.hypot(x[:, 0], x[:, 1]), 1) and np.all(np.abs(lay.positions[:, 2]) <= 0.03 + 1e-15)
            nrm = np.c_[x[:, :2], np.zeros(par.n)]
        if par.axes == "tangent":
            assert np.allclose(np.einsum("ij,ij->i", lay.axes, nrm), 0, atol=1e-12)
        if par.axes == "aligned":
            assert np.allclose(lay.axes, np.tile(np.eye(3), (par.n // 3, 1)))
        # units: consecutive sensors share a point and have orthonormal axes
        m = par.unit_size
        for k in range(0, par.n, m):
            assert np.allclose(lay.positions[k:k + m], lay.positions[k])
            assert np.allclose(lay.axes[k:k + m] @ lay.axes[k:k + m].T, np.eye(m), atol=1e-12)
        assert compiled.value(th) == pytest.approx(evaluate_model(lay, "6").indices.gdop ** 2, rel=1e-10)
        np.testing.assert_allclose(par.from_layout(lay), th, atol=1e-9)


def test_cube_face_patterns_are_the_orbits_of_the_cube_group():
    """One canonical count vector per orbit of the 48 symmetries (checked against a direct orbit count)."""
    group = octahedral_group()
    faces = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    perms = [[int(np.argmin(np.linalg.norm(faces - g @ f, axis=1))) for f in faces] for g in group]
    for m in (1, 2, 3, 5):
        orbits = set()
        for combo in itertools.combinations_with_replacement(range(6), m):
            c = np.bincount(combo, minlength=6)
            orbits.add(min(tuple(int(c[p.index(i)]) for i in range(6)) for p in perms))
        pats = cube_face_patterns(m)
        assert len(pats) == len(orbits) and len(set(pats)) == len(pats)
        assert all(_canonical_counts(p) == p and sum(p) == m for p in pats)
    assert len(cube_face_patterns(2)) == 3  # same face, adjacent faces, opposite faces
    assert all(max(p) <= 2 for p in cube_face_patterns(9, max_per_face=2))


def test_model9_type_patterns_are_orbits_and_layouts_are_exact():
    # the symmetry group acts on (face +x, -x, +y, -y, +z, -z, ring x, y, z) by signed axis permutations
    def act(c, perm, flips):
        out = [0] * 9
        for k in range(3):
            j = perm[k]
            a, b = c[2 * k], c[2 * k + 1]
            if flips[k]:
                a, b = b, a
            out[2 * j], out[2 * j + 1], out[6 + j] = a, b, c[6 + k]
        return tuple(out)

    for n in (2, 3, 4):
        orbits = set()
        for combo in itertools.combinations_with_replacement(range(9), n):
            c = tuple(int(v) for v in np.bincount(combo, minlength=9))
            orbits.add(min(act(c, p, f) for p in itertools.permutations(range(3))
                           for f in itertools.product((0, 1), repeat=3)))
        pats = model9_single_patterns(n)
        assert len(pats) == len(orbits) and all(_canonical(p) == p for p in pats)
    rng = np.random.default_rng(0)
    for counts in model9_single_patterns(10)[:5] + model9_single_patterns(7)[-3:]:
        par = Model9SinglePattern(types_of_counts(counts), 0.035)
        lay = par.layout(par.random(rng))
        rep = evaluate_model(lay, "9")
        assert rep.valid and rep.misspecification < 1e-12
        assert np.allclose(np.linalg.norm(lay.positions, axis=1), 0.035)
        assert Model9SinglePattern.of_layout(lay).types == par.types
    assert isotropy_possible((0, 0, 0, 0, 0, 0, 3, 3, 3)) and not isotropy_possible((0, 0, 0, 0, 0, 0, 4, 3, 3))


def test_model9_single_units_reach_the_bound_for_n9_and_stay_exact():
    """N = 9: three sensors on each coordinate great circle at 120 degrees, axes along the circle's normal:
    A = D = 3 I, B = 0, so GDOP = sqrt(18/9) = sqrt(2), model 9 exact."""
    prob = DesignProblem(name="m9", n=9, size=0.035, units="single", axes="tangent", model="9", max_pieces=1)
    res = optimize(prob, starts=2, seed=0)
    assert res.certified and res.best.objective == pytest.approx(math.sqrt(2), abs=1e-9)
    assert evaluate_model(res.best_layout, "9").valid
    assert "ring-x:3 ring-y:3 ring-z:3" in res.best.piece
    assert res.facts["pieces_total"] == len(model9_single_patterns(9)) and res.facts["pieces_searched"] == 1


def test_cube_bound_is_reached_at_the_corners_for_n12():
    """Cube of half-side a: |r| <= sqrt(3) a, so GDOP >= sqrt(9/N + 9/(3N)) = 1 for N = 12; reached with every
    sensor at a corner and its axis perpendicular to the corner's diagonal."""
    prob = DesignProblem(name="c12", n=12, size=0.03, units="single", axes="free", model="6", mount="cube",
                         max_pieces=2)
    assert prob.bound() == pytest.approx(lower_bounds(12, radius_ratio=math.sqrt(3)).gdop) == pytest.approx(1.0)
    res = optimize(prob, starts=2, seed=0)
    assert res.certified
    lay = res.best_layout
    assert np.allclose(np.abs(lay.positions), 0.03, atol=1e-6)  # corners
    assert np.allclose(np.einsum("ij,ij->i", lay.positions, lay.axes), 0, atol=1e-7)
    assert res.facts["layout_bounding_radius"] == pytest.approx(math.sqrt(3) * 0.03)
    # normalised by its own bounding radius the same layout meets the sphere's bound sqrt(18/N)
    assert res.facts["indices_normalised_by_bounding_radius"]["gdop"] == pytest.approx(math.sqrt(1.5), rel=1e-6)


def test_plane_resolution_from_ranks():
    note = plane_resolution_note("triaxial", "aligned")
    assert "model 6: rank 6 of 6, all identifiable" in note
    assert "model 9: rank 7 of 9, not identifiable: alpha_x, alpha_y, wx*wz, wy*wz" in note
    tangent = plane_resolution_note("single", "tangent")
    assert "model 6: rank 3 of 6, not identifiable: f_z, alpha_x, alpha_y" in tangent
    # the aliasing the note states: with r_z = 0 the w_y w_z column equals the alpha_x column
    rng = np.random.default_rng(3)
    pos = np.c_[rng.normal(size=(12, 2)), np.zeros(12)]
    ax = rng.normal(size=(12, 3))
    ax /= np.linalg.norm(ax, axis=1, keepdims=True)
    from layout_opt.model import observation_matrix

    h = observation_matrix(Layout(name="p", size=1.0, positions=pos, axes=ax), "9")
    np.testing.assert_allclose(h[:, 8], h[:, 3], atol=1e-12)   # wy*wz vs alpha_x
    np.testing.assert_allclose(h[:, 7], -h[:, 4], atol=1e-12)  # wx*wz vs -alpha_y


def _sites(units):
    pts = tuple(tuple(0.03 * np.array(v, dtype=float)) for v in itertools.product((-1, 1), repeat=3))
    return SiteSet(pts[:7], tuple(default_site_axes(units) for _ in pts[:7]))


def test_site_enumeration_is_exact_against_brute_force():
    sites = _sites("single")
    res = enumerate_sites(sites, 6, "single", 0.03, "6", (("gdop", 1.0),))
    assert res.evaluated == count_selections(sites, 6) == 7 * 3 ** 6
    _, pos, ax = sites.candidates()
    best = math.inf
    for combo in itertools.combinations(range(7), 6):
        for ch in itertools.product(range(3), repeat=6):
            sel = [3 * s + c for s, c in zip(combo, ch, strict=True)]
            lay = Layout(name="b", size=0.03, positions=pos[sel], axes=ax[sel].reshape(-1, 3))
            best = min(best, evaluate_model(lay, "6").indices.gdop ** 2)
    assert res.traces_objective == pytest.approx(best, rel=1e-10)
    assert evaluate_model(res.layout, "6").indices.gdop ** 2 == pytest.approx(best, rel=1e-10)


def test_sites_problem_from_yaml_and_model9_filter():
    pts = [[0.03 * a, 0.0, 0.0] for a in (1, -1)] + [[0.0, 0.03 * a, 0.0] for a in (1, -1)] + \
          [[0.0, 0.0, 0.03 * a] for a in (1, -1)] + [[0.03, 0.03, 0.0]]
    data = {"name": "s", "n": 12, "size": 0.03, "mount": "sites", "units": "dual", "axes": "free", "model": "9",
            "sites": [{"point": p} for p in pts]}
    prob, _ = problem_from_mapping(data)
    res = optimize(prob, starts=1)
    # model 9 keeps only exact candidates: the face points with their in-plane coordinate pair (the site at
    # (a, a, 0) has none); the six face points are the paper's layout, GDOP sqrt(1.5). The closed-form bound
    # uses the farthest site, sqrt(2) a, so it is lower and the exact optimum is not "certified" by it
    assert res.facts["exact"] and res.solver == "enumeration" and res.best.status == "converged"
    assert evaluate_model(res.best_layout, "9").valid
    assert res.best.objective == pytest.approx(math.sqrt(1.5))
    assert res.bound == pytest.approx(lower_bounds(12, radius_ratio=math.sqrt(2)).gdop) and not res.certified


@given(st.integers(2, 30), st.integers(0, 2**32 - 1))
@settings(max_examples=30, deadline=None)
def test_cap_packing_bound_never_rejects_a_realised_configuration(m, seed):
    """Random points on the sphere at their own minimum distance are never declared impossible."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(m, 3))
    p = 0.04 * p / np.linalg.norm(p, axis=1, keepdims=True)
    d = np.min([np.linalg.norm(a - b) for a, b in itertools.combinations(p, 2)])
    assert separation_infeasible(d * (1 - 1e-9), m, "sphere", size=0.04, radius=0.04) is None
    assert separation_infeasible(d * (1 - 1e-9), m, "cube", size=0.04, radius=0.04) is None


def test_packing_bound_is_tight_for_the_octahedron():
    # six points at chord distance sqrt(2) a exist (the octahedron); 2 asin(d / 2a) = 90 deg gives caps of 45 deg,
    # so the cap bound allows floor(2 / (1 - cos 45 deg)) = 6 units; slightly more separation forbids the 7th only
    assert separation_infeasible(math.sqrt(2) * 0.035, 6, "sphere", size=0.035, radius=0.035) is None
    assert "at most 6 units" in separation_infeasible(math.sqrt(2) * 0.035, 7, "sphere", size=0.035, radius=0.035)


def test_min_separation_and_keep_out_hold_at_the_optimum():
    prob = DesignProblem(name="mc", n=10, size=0.035, units="single", axes="free", model="6",
                         min_separation=0.03, keep_out=(((0.0, 0.0, 1.0), 40.0),))
    res = optimize(prob, starts=2, seed=1)
    rep = res.facts["mount_constraints"]
    assert rep["min_separation"]["achieved"] >= 0.03 - 1e-7 and rep["min_separation"]["violation"] <= 1e-7
    assert rep["keep_out"][0]["achieved_deg"] >= 40 - 1e-5
    assert all(s.max_violation <= 1e-8 for s in res.starts if s.status == "converged")
    # the report computes what it says
    cons = MountConstraints(min_separation=0.03, keep_out=(((0.0, 0.0, 1.0), 40.0),), unit_size=1, size=0.035)
    direct = constraint_report(cons, res.best_layout.positions)
    assert direct == rep


def test_constraints_are_enforced_not_just_reported():
    """Without the constraint the unconstrained optimum puts a unit inside the cone; with it, none."""
    cone = (((0.0, 0.0, 1.0), 60.0),)
    free = optimize(DesignProblem(name="f", n=6, size=0.02, units="dual", axes="tangent", model="6"), starts=1,
                    seed=0)
    pos = free.best_layout.positions
    ang = np.degrees(np.arccos(np.clip(pos[:, 2] / np.linalg.norm(pos, axis=1), -1, 1)))
    cons = MountConstraints(keep_out=cone, unit_size=2, size=0.02)
    res = optimize(DesignProblem(name="k", n=6, size=0.02, units="dual", axes="tangent", model="6", keep_out=cone),
                   starts=1, seed=0)
    rep = constraint_report(cons, res.best_layout.positions)["keep_out"][0]
    assert ang.min() < 60  # the same start without the constraint enters the cone
    assert rep["violation_deg"] <= 1e-6 and rep["achieved_deg"] >= 60 - 1e-6
    assert res.best.objective >= free.best.objective - 1e-9  # a constraint cannot improve the optimum


def test_bad_mount_input_is_one_line():
    base = {"name": "p", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6"}
    with pytest.raises(InputError, match=r"^height: a cylinder needs height: h \[m\] > 0$"):
        problem_from_mapping({**base, "mount": "cylinder"})
    with pytest.raises(InputError, match="^min_separation: no layout of 12 units can keep"):
        problem_from_mapping({**base, "mount": "cube", "min_separation": 0.2})
    with pytest.raises(InputError, match="^symmetry: symmetry is implemented on the sphere only"):
        problem_from_mapping({**base, "mount": "cube", "symmetry": "Oh"})


def test_sites_respect_separation_and_keep_out_filters():
    pts = [[0.03 * a, 0.03 * b, 0.03 * c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]
    pts += [[0.03, 0.03, 0.025], [0.03, 0, 0], [-0.03, 0, 0], [0, 0.03, 0], [0, -0.03, 0]]  # one 5 mm from a corner
    base = {"name": "s", "n": 6, "size": 0.03, "mount": "sites", "units": "single", "axes": "free", "model": "6",
            "sites": [{"point": p} for p in pts]}
    prob, _ = problem_from_mapping({**base, "min_separation": 0.01, "keep_out": [{"direction": [0, 0, -1],
                                                                                   "angle_deg": 60}]})
    res = optimize(prob, starts=1)
    pos = res.best_layout.positions
    d = min(np.linalg.norm(a - b) for a, b in itertools.combinations(pos, 2))
    assert d >= 0.01 and np.all(pos[:, 2] >= 0)  # the bottom corners lie 54.7 deg from -z: excluded
    free = optimize(problem_from_mapping(base)[0], starts=1)
    assert free.best.objective <= res.best.objective  # the filters only remove selections
    assert res.facts["mount_constraints"]["min_separation"]["violation"] == 0.0


def test_mirror_symmetry_mapping_form():
    base = {"name": "p", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6"}
    prob, _ = problem_from_mapping({**base, "symmetry": {"mirror": "zx"}})
    assert prob.symmetry == "mirror:zx"
    with pytest.raises(InputError, match="^symmetry: expected a point-group name"):
        problem_from_mapping({**base, "symmetry": {"mirror": "xz"}})
