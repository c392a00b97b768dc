"""Contract tests of the mount registry and the parameterisation interface.

Every registered mount class (``MOUNT_CLASSES``, variants included) declares small example problems; every
test below runs on every smooth piece of every example, so a new mount gets them for free. The geometry
checks use the mount's own definition (:meth:`Mount.residual`, :meth:`Mount.normals`), which is written
independently of the parameterisations, so a parameterisation that leaves its mount fails.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import ProblemFile
from layout_opt.geometry import Parameterisation
from layout_opt.geometry.faces import FacePattern
from layout_opt.geometry.model9 import Model9SinglePattern
from layout_opt.geometry.mounts import CubeParameterisation, CylinderParameterisation, PlaneParameterisation
from layout_opt.geometry.orbits import SymmetricParameterisation
from layout_opt.geometry.registry import (
    MOUNT_CLASSES,
    MOUNT_NAMES,
    MOUNTS,
    Mount,
    mount_from_fields,
)
from layout_opt.geometry.sites import enumerate_sites
from layout_opt.geometry.sphere import SphereParameterisation
from layout_opt.io import write_layout
from layout_opt.model import evaluate
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "layout_opt"

EXAMPLES = [(cls, i, ex) for cls in MOUNT_CLASSES for i, ex in enumerate(cls.examples())]


def _id(case) -> str:
    cls, i, ex = case
    return f"{cls.__name__}-{i}-{ex['units']}-{ex['axes']}-m{ex['model']}"


def _problem(ex: dict) -> DesignProblem:
    return DesignProblem(name="contract", **ex)


def _smooth_cases():
    out = []
    for cls, i, ex in EXAMPLES:
        if cls.enumerated:
            continue
        prob = _problem(ex)
        for piece in prob.subproblems()[:3]:
            out.append(pytest.param(prob, piece, id=f"{_id((cls, i, ex))}-{piece.label}"))
    return out


SMOOTH = _smooth_cases()


def test_every_mount_is_registered_with_examples_of_its_own_class():
    assert tuple(MOUNTS) == MOUNT_NAMES == ("sphere", "cube", "plane", "cylinder", "sites", "stack")
    for name, cls in MOUNTS.items():
        assert cls.name == name and issubclass(cls, Mount)
    for cls in MOUNT_CLASSES:
        assert cls.examples(), cls
        for ex in cls.examples():
            assert type(_problem(ex).mounting) is cls  # the example exercises this very class
    # the problem file accepts exactly the registry's names
    assert set(ProblemFile.model_fields["mount"].annotation.__args__) == set(MOUNT_NAMES)
    with pytest.raises(ValueError, match="unknown mount 'torus'"):
        mount_from_fields("torus", 1.0)


@pytest.mark.parametrize("cls", [SphereParameterisation, CubeParameterisation, PlaneParameterisation,
                                 CylinderParameterisation, FacePattern, Model9SinglePattern,
                                 SymmetricParameterisation])
def test_parameterisation_classes_declare_the_protocol_methods(cls):
    for name in ("bounds", "arrays", "symbolic", "layout", "normalise", "random", "from_layout"):
        assert callable(getattr(cls, name, None)), (cls, name)


@pytest.mark.parametrize(("problem", "piece"), SMOOTH)
def test_piece_conforms_to_the_parameterisation_protocol(problem, piece):
    par = piece.param
    assert isinstance(par, Parameterisation)
    assert par.n == problem.n and par.size == problem.size and par.units == problem.units
    lb, ub = par.bounds()
    assert lb.shape == ub.shape == (par.n_params,) and np.all(lb < ub)
    assert all(np.array_equal(a, b) for a, b in zip(problem.mounting.box_bounds(piece), (lb, ub), strict=True))


@pytest.mark.parametrize(("problem", "piece"), SMOOTH)
def test_random_layouts_are_on_the_mount_inside_the_box_and_round_trip(problem, piece):
    par, mount = piece.param, problem.mounting
    rng = np.random.default_rng(2024)
    lb, ub = mount.box_bounds(piece)
    k = problem.unit_size
    for _ in range(3):
        theta = par.random(rng)
        assert theta.shape == (par.n_params,)
        assert np.all(theta >= lb) and np.all(theta <= ub), "a random start leaves the box"
        lay = par.layout(theta, name="x")
        pos, ax = lay.positions, lay.axes
        # on the mount, by the mount's own geometry
        assert np.max(mount.residual(pos)) <= 1e-12 * mount.radius
        assert np.allclose(np.linalg.norm(ax, axis=1), 1.0)
        # the sensors of a unit share a point and their axes are orthonormal
        for u in range(problem.n_units):
            blk = slice(k * u, k * u + k)
            assert np.allclose(pos[blk], pos[k * u])
            assert np.allclose(ax[blk] @ ax[blk].T, np.eye(k), atol=1e-12)
        if problem.axes == "tangent":
            nrm = mount.normals(pos)
            assert np.max(np.abs(np.einsum("ij,ij->i", ax, nrm))) <= 1e-12
        if problem.axes == "aligned":
            assert np.allclose(np.abs(ax), np.tile(np.eye(3), (problem.n_units, 1)))
        # normal form: idempotent, same layout
        th_n = par.normalise(theta)
        assert np.allclose(par.normalise(th_n), th_n)
        assert np.allclose(par.arrays(th_n)[0], pos)
        # round trip layout -> theta -> layout
        back = par.layout(par.from_layout(lay))
        assert np.allclose(back.positions, pos, atol=1e-12 * problem.size)
        assert np.allclose(np.abs(np.einsum("ij,ij->i", back.axes, ax)), 1.0)


@pytest.mark.parametrize(("problem", "piece"), SMOOTH)
def test_symbolic_map_equals_numpy_map(problem, piece):
    import casadi as ca

    par = piece.param
    th = ca.SX.sym("theta", par.n_params)
    x, u = par.symbolic(th)
    assert (int(x.shape[0]), int(x.shape[1])) == (problem.n, 3) == (int(u.shape[0]), int(u.shape[1]))
    fun = ca.Function("map", [th], [x, u])
    rng = np.random.default_rng(7)
    for _ in range(3):
        theta = par.random(rng) + 0.05 * rng.standard_normal(par.n_params)  # also off the normal form
        theta = np.clip(theta, *par.bounds())
        xs, us = (np.asarray(v, dtype=float) for v in fun(theta))
        pos, ax = par.arrays(theta)
        assert np.allclose(xs * problem.size, pos, atol=1e-12 * problem.size)
        assert np.allclose(us, ax, atol=1e-12)


@pytest.mark.parametrize(("problem", "piece"), SMOOTH)
def test_piece_of_layout_finds_the_piece_a_layout_came_from(problem, piece):
    rng = np.random.default_rng(11)
    lay = piece.param.layout(piece.param.random(rng))
    found = problem.mounting.piece_of_layout(problem, lay)
    assert found.label == piece.label
    assert found.model == piece.model
    again = found.param.layout(found.param.from_layout(lay))
    assert np.allclose(again.positions, lay.positions, atol=1e-12 * problem.size)


def test_piece_of_layout_rejects_a_layout_off_the_mount():
    for cls, _, ex in EXAMPLES:
        if cls.enumerated:
            continue
        prob = _problem(ex)
        piece = prob.subproblems()[0]
        lay = piece.param.layout(piece.param.random(np.random.default_rng(3)))
        off = lay.replace(positions=lay.positions * 1.1 + 1e-3)  # scaled and shifted: on no mount
        with pytest.raises(ValueError):
            found = prob.mounting.piece_of_layout(prob, off)
            found.param.from_layout(off)


@pytest.mark.parametrize("case", [c for c in EXAMPLES if c[0].enumerated], ids=_id)
def test_enumerated_mounts_select_their_own_sites(case):
    _, _, ex = case
    prob = _problem(ex)
    mount = prob.mounting
    assert prob.subproblems() == ()
    res = enumerate_sites(prob.sites, prob.n, prob.units, prob.size, prob.model, prob.objective)
    assert np.max(mount.residual(res.layout.positions)) == 0.0
    assert mount.selection_of_layout(prob, res.layout) == res.selection
    with pytest.raises(ValueError, match="no smooth parameterisation"):
        mount.piece_of_layout(prob, res.layout)
    moved = res.layout.replace(positions=res.layout.positions + [0.0, 0.0, 1e-3])
    with pytest.raises(ValueError, match="not at a candidate site"):
        mount.selection_of_layout(prob, moved)


@pytest.mark.parametrize("case", EXAMPLES, ids=_id)
def test_dictionary_form_radius_and_drawing(case):
    cls, _, ex = case
    prob = _problem(ex)
    mount = prob.mounting
    d = mount.to_dict()
    assert d["size"] == prob.size and set(d) <= {"size", *cls.keys}
    assert prob.to_dict()["mount_parameters"] == d and prob.to_dict()["bounding_radius"] == mount.radius
    drawing = mount.drawing()
    pts = np.concatenate([*drawing.lines, drawing.points.reshape(-1, 3)]) if drawing.lines else drawing.points
    assert len(pts) and np.max(np.linalg.norm(pts, axis=1)) <= mount.radius * (1 + 1e-12)
    assert drawing.extent > 0 and mount.phrase and isinstance(mount.notes(prob), list)
    # the bounding radius is attained or approached by the mount's own points
    if not cls.enumerated:
        piece = prob.subproblems()[0]
        rng = np.random.default_rng(5)
        r = max(np.max(np.linalg.norm(piece.param.arrays(piece.param.random(rng))[0], axis=1)) for _ in range(20))
        assert r <= mount.radius * (1 + 1e-12)


def test_problem_file_rejects_another_mounts_keys(tmp_path):
    from layout_opt.config.problem import problem_from_mapping
    from layout_opt.errors import InputError

    base = {"name": "x", "n": 6, "size": 0.03, "units": "single", "axes": "free"}
    with pytest.raises(InputError, match="half_width: applies to mount: plane only"):
        problem_from_mapping({**base, "half_width": 0.02})
    with pytest.raises(InputError, match="height: applies to mount: cylinder only"):
        problem_from_mapping({**base, "mount": "plane", "half_width": 0.02, "height": 0.02})
    prob, _ = problem_from_mapping({**base, "mount": "plane", "half_width": 0.02})
    assert prob.mounting.to_dict() == {"size": 0.03, "half_width": 0.02}


# -- the seams: no mount branches or unit-size tables outside their modules ---------------------------
_BRANCH = re.compile(r"\bmount\s*(==|!=)|\bmount\s+(not\s+)?in\s*[(\[{]|\.mount\s+(not\s+)?in\b")


def _sources():
    return [p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts]


def test_no_mount_branch_outside_the_registry():
    hits = []
    for path in _sources():
        if path.relative_to(PACKAGE).as_posix() == "geometry/registry.py":
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if _BRANCH.search(line):
                hits.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not hits, "mount branches outside layout_opt/geometry/registry.py:\n" + "\n".join(hits)


def test_the_branch_pattern_finds_a_branch():
    assert _BRANCH.search('if problem.mount == "cube":') and _BRANCH.search('if mount in ("plane", "x"):')
    assert _BRANCH.search('if self.mount != "sites":') and _BRANCH.search("if problem.mount not in MOUNTS:")
    assert not _BRANCH.search("mount = problem.mounting")


def test_unit_sizes_are_typed_once():
    hits = [f"{p.relative_to(ROOT)}:{n}" for p in _sources() if p.name != "units.py"
            for n, line in enumerate(p.read_text().splitlines(), 1) if '"triaxial": 3' in line]
    assert not hits, hits


# -- layout files: everything a command wrote loads back -------------------------------------------------
def _committed_layouts():
    return sorted(p for p in (ROOT / "results").rglob("*.yaml") if "accelerometers:" in p.read_text())


def test_every_committed_result_layout_loads_and_evaluates():
    paths = _committed_layouts()
    assert any(p.parent.name == "sites-housing-8" for p in paths)
    assert len([p for p in paths if p.name == "layout.yaml"]) >= 9
    for path in paths:
        lay = load_layout(path)
        ev = evaluate(lay)
        assert ev.layout.n == lay.n and set(ev.models) >= {"6", "9", "11", "12"}, path


def test_sites_layout_round_trips_through_the_layout_file(tmp_path, capsys):
    prob = _problem(MOUNTS["sites"].examples()[0])
    res = enumerate_sites(prob.sites, prob.n, prob.units, prob.size, prob.model, prob.objective, name="s")
    write_layout(tmp_path / "layout.yaml", res.layout)
    back = load_layout(tmp_path / "layout.yaml")
    assert np.allclose(back.positions, res.layout.positions)
    assert back.meta["meta"]["sites"] == list(res.sites)
    assert main(["evaluate", str(ROOT / "results/sites-housing-8/layout.yaml")]) == 0
    assert "sites-housing-8" in capsys.readouterr().out
