"""The atlas: rigorous support functions and dual bounds (that can fail), exact enumeration, the branch and
bound, cells, the cache, the spec and the report."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from layout_opt.atlas import AtlasCell, SearchSettings, run, run_cell
from layout_opt.atlas.bnb import CountSearch, run_bnb
from layout_opt.atlas.cache import DirectoryStore
from layout_opt.atlas.dual import dual_bound, max_count_sum
from layout_opt.atlas.exact import dual_model9_exact, exact_index_sq
from layout_opt.atlas.groups import (
    TrigGroup,
    VertexGroup,
    fejer_riesz_sup,
    point_rows,
    trig_coefficients,
    trig_sup,
)
from layout_opt.atlas.report import render_readme, table_csv, table_md
from layout_opt.atlas.sdp import Relaxation
from layout_opt.atlas.structure import count_search, model9_single_groups
from layout_opt.cli.main import main
from layout_opt.config.atlas import atlas_from_mapping
from layout_opt.config.problem import problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.model import Layout, evaluate_model, observation_matrix

HERE = Path(__file__).parent
GDOP = (0, 1, 2, 3, 4, 5)


def _board_problem(n, units="single", axes="free"):
    p, _ = problem_from_mapping({"name": f"b{n}", "n": n, "size": 0.04, "half_width": 0.025, "mount": "plane",
                                 "units": units, "axes": axes, "model": "6"})
    return p


def _random_board_layout(rng, n, beta=0.625):
    pos = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-beta, beta, n), np.zeros(n)])
    ax = rng.normal(size=(n, 3))
    return Layout(name="r", size=1.0, positions=pos, axes=ax / np.linalg.norm(ax, axis=1, keepdims=True))


def test_point_rows_reproduce_the_observation_rows():
    rng = np.random.default_rng(3)
    for model in ("6", "9", "11", "12"):
        x, u = rng.normal(size=3), rng.normal(size=3)
        u /= np.linalg.norm(u)
        lay = Layout(name="x", size=1.0, positions=x[None], axes=u[None])
        assert np.allclose(point_rows(x, model) @ u, observation_matrix(lay, model)[0], atol=1e-14)


def test_vertex_support_bounds_every_point_of_the_polytope_and_a_centre_only_support_does_not():
    rng = np.random.default_rng(0)
    beta = 0.625
    verts = [np.array([i, beta * j, 0.0]) for i in (0, 1) for j in (0, 1)]
    grp = VertexGroup.of_points("q", verts, "6")
    cheat = VertexGroup.of_points("centre only", [np.array([0.5, 0.5 * beta, 0.0])], "6")
    worst_cheat = -np.inf
    for _ in range(20):
        z = rng.normal(size=(6, 6))
        w = z @ z.T
        sig = grp.support(z)
        for _ in range(200):
            x = np.array([rng.uniform(0, 1), rng.uniform(0, beta), 0.0])
            u = rng.normal(size=3)
            u /= np.linalg.norm(u)
            h = point_rows(x, "6") @ u
            val = h @ w @ h
            assert val <= sig * (1 + 1e-12)
            worst_cheat = max(worst_cheat, val - cheat.support(z))
    assert worst_cheat > 0  # the checker above can fail: a support that misses the vertices is exceeded


def test_circle_and_trig_supports_bound_the_sampled_maximum_tightly():
    rng = np.random.default_rng(1)
    for _ in range(3):
        v0, vc, vs = (rng.normal(size=(6, 3)) for _ in range(3))
        ph = np.linspace(0, 2 * np.pi, 20001)[:, None, None]
        v = v0 + vc * np.cos(ph) + vs * np.sin(ph)
        brute = float(np.max(np.linalg.eigvalsh(np.einsum("mki,mkj->mij", v, v))[:, -1]))
        k0 = v0.T @ v0 + 0.5 * (vc.T @ vc + vs.T @ vs)
        coef = (k0, v0.T @ vc + vc.T @ v0, v0.T @ vs + vs.T @ v0, 0.5 * (vc.T @ vc - vs.T @ vs),
                0.5 * (vc.T @ vs + vs.T @ vc))
        sos = fejer_riesz_sup(coef)
        assert brute <= sos <= brute * (1 + 1e-6)
        c = rng.normal(size=5)
        t = np.linspace(0, 2 * np.pi, 200001)
        f = c[0] + c[1] * np.cos(t) + c[2] * np.sin(t) + c[3] * np.cos(2 * t) + c[4] * np.sin(2 * t)
        assert f.max() <= trig_sup(*c) <= f.max() + 1e-8


def test_trig_coefficients_reject_a_higher_harmonic():
    with pytest.raises(ValueError, match="degree <= 2"):
        trig_coefficients(lambda t: np.array([[math.cos(3 * t)]]))


def test_dual_bound_holds_for_random_layouts_and_counts():
    rng = np.random.default_rng(2)
    p = _board_problem(8)
    search = count_search(p)
    rel = Relaxation(search.groups, search.columns, 8)
    pt = rel.solve(np.zeros(4), np.full(4, 8))
    db = dual_bound(pt.z, search.groups, GDOP, lower=np.zeros(4), upper=np.full(4, 8), total=8)
    assert db.value <= pt.relaxed * (1 + 1e-9) and db.value >= pt.relaxed * (1 - 1e-6)
    for _ in range(200):
        lay = _random_board_layout(rng, 8)
        g = evaluate_model(lay, "6").indices.gdop
        assert db.index <= g
    # an arbitrary dual point still gives a valid (weaker) bound
    zr = rng.normal(size=(6, 6))
    weak = dual_bound(zr, search.groups, GDOP, lower=np.zeros(4), upper=np.full(4, 8), total=8)
    assert 0 <= weak.value < db.value
    assert max_count_sum(np.array([3.0, 1.0, 2.0]), np.zeros(3), np.array([1, 5, 1]), 3) == 3 + 2 + 1
    with pytest.raises(ValueError):
        max_count_sum(np.ones(2), np.array([2, 2]), np.array([3, 3]), 3)


def _stack_problem(n, units="single", axes="free"):
    p, _ = problem_from_mapping({"name": f"s{n}", "n": n, "size": 0.03, "mount": "stack", "spacing": 0.02,
                                 "board": {"outline": {"rectangle": {"center": [0, 0], "size": [0.06, 0.04]}}},
                                 "units": units, "axes": axes, "model": "6"})
    return p


def test_the_stack_search_bounds_random_stack_layouts():
    """Units per board face of the two-board stack: the root's dual bound holds for random layouts on the boards
    (and lies above the stack's closed form); an outline without the mirror gets no z -> -z reduction."""
    from layout_opt.atlas.structure import _mirror_symmetric

    rng = np.random.default_rng(4)
    p = _stack_problem(8)
    search = count_search(p)
    assert search.what == "units per board face" and [list(v) for v in search.leaves] == [[4, 4], [5, 3], [6, 2],
                                                                                           [7, 1], [8, 0]]
    rel = Relaxation(search.groups, search.columns, 8)
    pt = rel.solve(np.zeros(2), np.full(2, 8))
    db = dual_bound(pt.z, search.groups, GDOP, lower=np.zeros(2), upper=np.full(2, 8), total=8)
    assert db.index > p.bound() * 1.01
    beta, hz = 2 / 3, 1 / 3  # |y| <= 20 mm, z = +-10 mm, lengths / a = 30 mm
    for _ in range(200):
        pos = np.column_stack([rng.uniform(-1, 1, 8), rng.uniform(-beta, beta, 8), rng.choice([-hz, hz], 8)])
        ax = rng.normal(size=(8, 3))
        lay = Layout(name="r", size=1.0, positions=pos, axes=ax / np.linalg.norm(ax, axis=1, keepdims=True))
        assert db.index <= evaluate_model(lay, "6").indices.gdop
    assert _mirror_symmetric(np.array([[1, 0.5], [-1, 0.5], [-1, -0.5], [1, -0.5]]))
    assert not _mirror_symmetric(np.array([[1, 0.5], [-1, 0.7], [-1, -0.5], [1, -0.5]]))
    # discrete parts on the boards: no count search here (the board's own pieces and bounds)
    q, _ = problem_from_mapping({"name": "q", "n": 6, "size": 0.03, "mount": "stack", "spacing": 0.02,
                                 "board": {"outline": {"rectangle": {"center": [0, 0], "size": [0.06, 0.04]}},
                                           "part_axes": [[[1, 0, 0]], [[0, 0, 1]]], "orientations": [0, 90]},
                                 "units": "single", "axes": "free", "model": "6"})
    assert count_search(q) is None


def test_exact_dual_model9_matches_the_optimizer_and_single_types_are_not_angle_free():
    from layout_opt.optimize import optimize

    ex = dual_model9_exact(7, GDOP)
    p, _ = problem_from_mapping({"name": "d", "n": 14, "size": 0.035, "units": "dual", "axes": "tangent",
                                 "model": "9"})
    res = optimize(p, starts=1, seed=0)
    assert abs(ex.lower - res.best.objective) < 1e-12 and float(ex.value_sq) == pytest.approx(19 / 14)
    groups = model9_single_groups()
    assert all(isinstance(g, TrigGroup) and any(np.any(c) for c in g.coef[1:]) for g in groups)
    assert exact_index_sq(np.zeros((9, 9)), GDOP) is None


def test_bnb_certifies_the_board_at_n8_and_bounds_n6_above_the_closed_form():
    p8 = _board_problem(8)
    s8 = count_search(p8)
    res = run_bnb(s8, Relaxation(s8.groups, s8.columns, 8), 1.5259881795 ** 2)
    assert res.pruned == res.leaves and abs(res.lower - 1.52598818) < 1e-7
    p6 = _board_problem(6)
    s6 = count_search(p6)
    res6 = run_bnb(s6, Relaxation(s6.groups, s6.columns, 6), 1.8445767633 ** 2)
    from layout_opt.terms import TERMS

    cf = p6.bound()  # the larger of the board's own bound and the trace bound with the bounding radius
    trace = TERMS["gdop"].bound(6, p6.mount_radius / p6.size, "single")
    assert res6.root_bound >= cf - 1e-12 and res6.root_bound > trace + 0.15
    assert res6.lower >= res6.root_bound - 1e-12 and res6.lower < 1.8445767633
    assert res6.relaxations > 1 and res6.pruned + res6.open == res6.leaves
    # a better incumbent found later only lowers the bound to it and prunes more
    better = res6.with_upper(1.78 ** 2)
    assert better.lower <= 1.78 and better.pruned >= res6.pruned


def test_a_bound_above_the_best_layout_is_refused(monkeypatch):
    from layout_opt.problem import DesignProblem

    p = _board_problem(8)
    search = count_search(p)
    bad = CountSearch(search.groups, search.leaves, search.columns, search.total, floor=9.0, what="x")
    # the B&B never reports more than its incumbent ...
    assert run_bnb(bad, None, 1.6 ** 2).lower == pytest.approx(1.6, abs=1e-9)
    assert run_bnb(bad, None, 1.6 ** 2).lower == pytest.approx(1.6, abs=1e-9)
    q, _ = problem_from_mapping({"name": "t", "n": 6, "size": 0.035, "units": "single", "axes": "free", "model": "6"})
    monkeypatch.setattr(DesignProblem, "bound", lambda self: 2.0)  # ... and a cell checks its bound against UB
    with pytest.raises(ArithmeticError, match="below the proven bound"):
        run_cell(AtlasCell(0, "f", 6, q, SearchSettings(starts=1, extra_starts=0)))


def test_run_cell_is_deterministic_and_json_plain():
    p, _ = problem_from_mapping({"name": "t-n7", "n": 7, "size": 0.035, "units": "single", "axes": "free",
                                 "model": "6"})
    cell = AtlasCell(0, "free", 7, p, SearchSettings(starts=2, extra_starts=1))
    a, b = run_cell(cell), run_cell(cell)
    da, db = a.to_dict(), b.to_dict()
    da.pop("time_s"), db.pop("time_s")
    assert da == db
    assert a.proof == "closed form" and not a.certified and a.lb == pytest.approx(p.bound())
    assert a.seeds == {"stage1": 0, "extra": a.seeds["extra"]} and a.layout is not None
    json.dumps(a.to_dict())


def test_directory_store_roundtrip_and_bad_files(tmp_path):
    p, _ = problem_from_mapping({"name": "d-n10", "n": 10, "size": 0.035, "units": "dual", "axes": "tangent",
                                 "model": "9"})
    r = run_cell(AtlasCell(0, "d", 10, p, SearchSettings()))
    store = DirectoryStore(tmp_path / "cache")
    assert store.get(r.key) is None
    store.put(r)
    assert store.get(r.key) == r and store.keys() == [r.key]
    store.path(r.key).write_text("{not json")
    assert store.get(r.key) is None and store.bad == [store.path(r.key)]
    store.path("0" * 24).write_text(json.dumps({**r.to_dict(), "key": "other"}))
    assert store.get("0" * 24) is None


TINY = {
    "name": "tiny",
    "base": {"size": 0.035, "objective": "gdop"},
    "search": {"starts": 2, "extra_starts": 1},
    "families": [{"label": "dual-m9", "set": {"units": "dual", "axes": "tangent", "model": "9"},
                  "n": {"from": 8, "to": 12}},
                 {"label": "free", "set": {"units": "single", "axes": "free", "model": "6"}, "n": [6]}],
}


def test_atlas_spec_skips_what_cannot_be_posed_and_reports_errors_in_one_line():
    spec = atlas_from_mapping(TINY)
    assert [(c.family, c.n) for c in spec.cells] == [("dual-m9", 10), ("dual-m9", 12), ("free", 6)]
    assert spec.skipped[0][:2] == ("dual-m9", 8) and "model 9" in spec.skipped[0][2]
    bad = {**TINY, "families": [{"label": "x", "set": {"units": "dual", "axes": "tangent", "model": "6"}, "n": [7]}]}
    with pytest.raises(InputError, match=r"^a.yaml: families\[0\]: family 'x', n = 7: n: n = 7 is not a multiple"):
        atlas_from_mapping(bad, file="a.yaml")
    with pytest.raises(InputError, match=r"^a.yaml: families\[0\].search.stars: unknown key"):
        atlas_from_mapping({**TINY, "families": [{**TINY["families"][1], "search": {"stars": 3}}]}, file="a.yaml")
    with pytest.raises(InputError, match="repeats"):
        atlas_from_mapping({**TINY, "families": [TINY["families"][1], TINY["families"][1]]}, file="a.yaml")
    with pytest.raises(InputError, match="letters, digits"):
        atlas_from_mapping({**TINY, "families": [{**TINY["families"][1], "label": "a/b"}]}, file="a.yaml")
    with pytest.raises(InputError, match="the range is empty"):
        atlas_from_mapping({**TINY, "families": [{**TINY["families"][1], "n": {"from": 9, "to": 6}}]}, file="a.yaml")


def test_keys_change_with_the_problem_and_the_search_not_the_name():
    spec = atlas_from_mapping(TINY)
    cell = spec.cells[2]
    renamed = dataclasses.replace(cell, problem=dataclasses.replace(cell.problem, name="other"))
    assert renamed.key == cell.key
    assert dataclasses.replace(cell, search=dataclasses.replace(cell.search, seed=1)).key != cell.key
    assert dataclasses.replace(cell, problem=dataclasses.replace(cell.problem, size=0.03)).key != cell.key


def test_report_renders_numbers_and_refuses_unknown_placeholders():
    spec = atlas_from_mapping(TINY)
    res = run(spec)
    text = render_readme("{{certified}} of {{cells}}; {{cell dual-m9 10 ub .4f}}; {{family free certified}}", res)
    assert text == "3 of 3; 1.5811; 1 of 1"
    assert render_readme("{{pct dual-m9 10 ub dual-m9 12 ub}}", res) == f"{100 * (1.5811388 / 1.2247449 - 1):+.2f} %"
    grid = render_readme("{{grid ub 10,12 .3f}}", res).splitlines()
    assert grid[0] == "| family | N = 10 | N = 12 |" and grid[2] == "| dual-m9 | 1.581 | 1.225 |"
    assert grid[3] == "| free |  |  |"
    for bad in ("{{nope}}", "{{cell dual-m9 11 ub}}", "{{cell dual-m9 10 colour}}", "{{family x certified}}"):
        with pytest.raises(ValueError):
            render_readme(bad, res)
    csv_text = table_csv(res.results, timings=False)
    assert csv_text.splitlines()[0].startswith("family,n,mount") and len(csv_text.splitlines()) == 4
    assert "## dual-m9" in table_md(res) and "Not posable" in table_md(res)


def test_cli_writes_the_atlas_and_resumes_from_its_cache(tmp_path, capsys):
    path = tmp_path / "a.yaml"
    path.write_text(yaml.safe_dump({**TINY, "readme": "t.md"}))
    (tmp_path / "t.md").write_text("# {{certified}} certified of {{cells}}\n{{summary}}\n")
    out = tmp_path / "out"
    assert main(["atlas", str(path), "--out", str(out), "--quiet", "--max-cells", "2"]) == 0
    assert "2 of 3 cells (2 computed" in capsys.readouterr().out
    assert len(list((out / "cache").glob("*.json"))) == 2
    assert main(["atlas", str(path), "--out", str(out), "--quiet"]) == 0
    said = capsys.readouterr().out
    assert "3 of 3 cells (1 computed" in said and "2 from the cache" in said
    assert (out / "README.md").read_text().startswith("# 3 certified of 3")
    for f in ("table.csv", "table.md", "atlas.json", "figures/dual-m9.png", "figures/overview.png",
              "layouts/dual-m9-n12.yaml", "layouts/free-n6.yaml"):
        assert (out / f).is_file(), f
    assert main(["evaluate", str(out / "layouts" / "dual-m9-n12.yaml")]) == 0
    assert main(["atlas", str(path), "--out", str(out), "--report-only", "--quiet"]) == 0
    assert main(["atlas", str(path), "--out", str(out), "--families", "nope"]) == 2


def test_three_triads_bound_holds_for_random_points_and_is_attained():
    from layout_opt.atlas.cell import three_triads_bound

    p, _ = problem_from_mapping({"name": "t", "n": 9, "size": 1.0, "units": "triaxial", "axes": "aligned",
                                 "model": "6"})
    lb = three_triads_bound(p)
    assert lb == pytest.approx(math.sqrt(8 / 3), abs=1e-14)
    rng = np.random.default_rng(4)
    eye = np.eye(3)
    for _ in range(300):
        pts = rng.normal(size=(3, 3))
        pts /= np.linalg.norm(pts, axis=1, keepdims=True)
        lay = Layout(name="t", size=1.0, positions=np.repeat(pts, 3, axis=0), axes=np.tile(eye, (3, 1)))
        assert evaluate_model(lay, "6").indices.gdop >= lb
    ring = np.array([[math.cos(t), math.sin(t), 0.0] for t in (0, 2 * math.pi / 3, 4 * math.pi / 3)])
    best = Layout(name="t", size=1.0, positions=np.repeat(ring, 3, axis=0), axes=np.tile(eye, (3, 1)))
    assert evaluate_model(best, "6").indices.gdop == pytest.approx(lb, abs=1e-12)  # so 8/3 + eps would be false
    assert three_triads_bound(dataclasses.replace(p, n=12)) is None


def test_three_dual_units_bound_holds_for_random_points_and_is_attained():
    from layout_opt.atlas.cell import three_dual_units_bound

    p, _ = problem_from_mapping({"name": "t", "n": 6, "size": 1.0, "units": "dual", "axes": "tangent",
                                 "model": "6"})
    lb = three_dual_units_bound(p)
    assert lb == pytest.approx(math.sqrt(10 / 3), abs=1e-14)
    rng = np.random.default_rng(5)

    def gdop(pts):
        pos, ax = [], []
        for q in pts:
            a = np.cross(q, rng.normal(size=3))
            a /= np.linalg.norm(a)
            pos += [q, q]
            ax += [a, np.cross(q, a)]
        return evaluate_model(Layout(name="d", size=1.0, positions=np.array(pos), axes=np.array(ax)), "6").indices.gdop

    for _ in range(300):
        pts = rng.normal(size=(3, 3))
        pts /= np.linalg.norm(pts, axis=1, keepdims=True)
        g = gdop(pts)
        c = np.array([pts[0] @ pts[1], pts[0] @ pts[2], pts[1] @ pts[2]])
        u = (1 + c) / 2  # the derivation's intermediate bound (3 - S2) / (1 - S2 + 2 u u u) <= GDOP^2 ...
        assert g * g >= (3 - np.sum(u * u)) / (1 - np.sum(u * u) + 2 * np.prod(u)) * (1 - 1e-9)
        assert g >= lb  # ... and the bound itself
    ring = np.array([[math.cos(t), math.sin(t), 0.0] for t in (0, 2 * math.pi / 3, 4 * math.pi / 3)])
    assert gdop(ring) == pytest.approx(lb, abs=1e-12)
    assert three_dual_units_bound(dataclasses.replace(p, axes="free")) is None
