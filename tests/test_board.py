"""Boards (issue 12): outline, keep-outs, faces, parts turned in discrete steps, footprints, the stack, the bound.

Every checker here is shown to fail on a bad case: a chip overlapping a hole makes its row positive, a layout
off its level does not fit, a pattern set with two members of one orbit is caught, random layouts never beat
the bound. The worked example (``problems/board-single-10.yaml``) runs end to end with the default solver.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem, problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.geometry.board import (
    Board,
    BoardRows,
    KeepOut,
    Polygon,
    _sd_convex_sx,
    board_pieces,
    board_slots,
    board_symmetries,
    rectangle,
)
from layout_opt.io import write_layout
from layout_opt.model import Layout, evaluate_model, lower_bounds
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "problems" / "board-single-10.yaml"
E = [tuple(map(float, v)) for v in np.eye(3)]
L_SHAPE = [(-0.04, -0.025), (0.04, -0.025), (0.04, 0.0), (0.0, 0.0), (0.0, 0.025), (-0.04, 0.025)]


# -- plane geometry -------------------------------------------------------------------------------------
def _grid(poly: Polygon, k: int = 61) -> np.ndarray:
    x0, x1, y0, y1 = poly.bbox()
    g = np.stack(np.meshgrid(np.linspace(x0 - 0.01, x1 + 0.01, k), np.linspace(y0 - 0.01, y1 + 0.01, k)), -1)
    return g.reshape(-1, 2)


@pytest.mark.parametrize("pts", [L_SHAPE, [(0, 0), (3, 0), (3, 1), (2, 1), (2, 3), (1, 3), (1, 1), (0, 1)],
                                 [(0, 0), (2, 0), (1, 0.4), (2, 2), (0, 2), (0.6, 1)]])
def test_convex_parts_and_pockets_decompose_the_polygon_exactly(pts):
    poly = Polygon.of(pts)
    assert not poly.is_convex and poly.area > 0
    q = _grid(poly)
    away = poly.boundary_distance(q) > 1e-9  # boundary points are in both sets up to round-off
    parts = poly.convex_parts()
    assert all(p.is_convex for p in parts)
    assert math.isclose(sum(p.area for p in parts), poly.area, rel_tol=1e-12)
    in_parts = np.any([p.contains(q) for p in parts], axis=0)
    assert np.array_equal(in_parts[away], poly.contains(q)[away])
    hull = poly.convex_hull()
    in_hull = hull.contains(q)
    in_pockets = np.any([p.contains(q) for p in poly.pockets()], axis=0)
    away &= np.all([p.boundary_distance(q) > 1e-9 for p in poly.pockets()], axis=0)
    assert np.array_equal(in_hull[away], (poly.contains(q) | in_pockets)[away])
    assert math.isclose(hull.area, poly.area + sum(p.area for p in poly.pockets()), rel_tol=1e-12)


def test_polygon_input_is_checked():
    with pytest.raises(ValueError, match="edges 0 and 2 cross"):
        Polygon.of([(0, 0), (1, 1), (1, 0), (0, 1)])  # a bow tie
    with pytest.raises(ValueError, match="at least 3 vertices"):
        Polygon.of([(0, 0), (1, 1)])
    with pytest.raises(ValueError, match="zero area"):
        Polygon.of([(0, 0), (1, 1), (2, 2)])
    cw = Polygon.of([(0, 0), (0, 1), (1, 1), (1, 0)])  # clockwise input is stored counter-clockwise
    assert cw.area == pytest.approx(1.0)


@pytest.mark.parametrize("verts", [[(0, 0), (1, 0), (0.3, 0.8)], rectangle((0.2, -0.1), (0.5, 0.3)).vertices,
                                   [(np.cos(t), np.sin(t)) for t in np.linspace(0, 2 * np.pi, 8)[:-1]]])
def test_signed_distance_row_is_the_exact_signed_distance(verts):
    """The CasADi row equals the brute-force signed distance (segment distances, even-odd inside test) and is C^1."""
    import casadi as ca

    poly = Polygon.of(verts)
    q = ca.SX.sym("q", 2)
    sd = _sd_convex_sx(ca, q, poly.array)
    fun = ca.Function("sd", [q], [sd, ca.gradient(sd, q)])
    rng = np.random.default_rng(4)
    pts = rng.uniform(-1.5, 1.5, size=(400, 2))
    val = np.array([float(fun(p)[0]) for p in pts])
    np.testing.assert_allclose(val, poly.signed_distance(pts), atol=1e-12)
    h = 1e-7
    for p in pts[poly.signed_distance(pts) > 1e-3][:40]:  # outside: C^1 with the gradient of the distance
        g = np.asarray(fun(p)[1]).ravel()
        fd = [(poly.signed_distance([p + h * e])[0] - poly.signed_distance([p - h * e])[0]) / (2 * h)
              for e in np.eye(2)]
        np.testing.assert_allclose(g, fd, atol=1e-6)
        assert abs(np.linalg.norm(g) - 1) < 1e-9


# -- the rows: a chip overlapping a keep-out or another chip is caught ------------------------------------
_COMPILED: dict = {}


def _rows_at(rows: BoardRows, positions: np.ndarray) -> np.ndarray:
    import casadi as ca

    key = (rows, len(positions))
    if key not in _COMPILED:
        x = ca.SX.sym("x", len(positions), 3)
        _COMPILED[key] = ca.Function("c", [x], [ca.vertcat(*rows.sx(x))])
    return np.asarray(_COMPILED[key](positions / rows.size), dtype=float).ravel()


def _footprint_gap(centre, half, keep: KeepOut) -> float:
    """Brute force: the smallest signed distance from the keep-out over a dense sample of the footprint square
    (edges and inside; <= 0 where they touch). Sampling overestimates the gap by at most the spacing."""
    s = np.linspace(-1, 1, 41)
    pts = np.stack(np.meshgrid(centre[0] + s * half[0], centre[1] + s * half[1]), -1).reshape(-1, 2)
    return float(np.min(keep.signed_distance(pts)))


def test_rows_match_a_brute_force_overlap_test_and_can_fail():
    hole = KeepOut("circle", center=(0.01, 0.005), radius=0.003)
    conn = KeepOut("rectangle", polygon=rectangle((-0.02, 0.0), (0.01, 0.006)), faces=("top",))
    brd = Board(outline=rectangle((0, 0), (0.08, 0.05)), keep_outs=(hole, conn), faces=("top", "bottom"),
                thickness=0.002, footprint=(0.004, 0.004), clearance=0.0005)
    rows = BoardRows.of(brd, brd.levels(), 0.04, 1)
    half = brd.half_extents()
    step = 2 * half[0] / 40
    rng = np.random.default_rng(0)
    seen = {"violated": 0, "clear": 0}
    for _ in range(200):
        c = rng.uniform([-0.035, -0.02], [0.035, 0.02])
        pos = np.array([[c[0], c[1], 0.001], [0.035, -0.02, -0.001]])  # a second chip far away, on the bottom
        worst = float(np.max(_rows_at(rows, pos)))
        gap = min(_footprint_gap(c, half, hole), _footprint_gap(c, half, conn))
        if gap < rows.clearance - step:
            assert worst > 0, c
            seen["violated"] += 1
        elif gap > rows.clearance + step:
            assert worst <= 0, c
            seen["clear"] += 1
        assert (rows.report(pos)["violation"] > 0) == (worst > 0)
    assert min(seen.values()) > 10  # both cases were exercised
    # the connector is on the top face only: the same spot on the bottom face is allowed
    on_conn = np.array([[-0.02, 0.0, 0.001], [0.03, -0.015, 0.001]])
    assert np.max(_rows_at(rows, on_conn)) > 0
    assert np.max(_rows_at(rows, on_conn * [1, 1, -1])) <= 0
    # two footprints on one face closer than their width overlap; on opposite faces they do not
    pair = np.array([[0.03, -0.015, 0.001], [0.033, -0.015, 0.001]])
    assert np.max(_rows_at(rows, pair)) > 0 and rows.report(pair)["footprints"]["violation"] > 0
    assert np.max(_rows_at(rows, pair * [[1, 1, 1], [1, 1, -1]])) <= 0


# -- axis classes, pieces and the mount's symmetry ---------------------------------------------------------
def test_axis_classes_merge_turns_with_the_same_axes():
    top, bottom = Board(faces=("top", "bottom"), thickness=0.001, outline=rectangle((0, 0), (1, 1)),
                        part_axes=((E[0],),), orientations=(0, 90, 180, 270)).levels()
    brd = Board(outline=rectangle((0, 0), (1, 1)), part_axes=((E[0],),), orientations=(0, 90, 180, 270))
    cls = brd.classes(top, "single")
    assert [c.members for c in cls] == [((0, 0.0), (0, 180.0)), ((0, 90.0), (0, 270.0))]
    assert np.allclose(np.abs(cls[1].axes), [E[1]])
    triad = Board(outline=rectangle((0, 0), (1, 1)), part_axes=(tuple(E),), orientations=(0, 90, 180, 270))
    assert len(triad.classes(top, "triaxial")) == 1 and len(triad.classes(bottom, "triaxial")) == 1
    tilted = Board(outline=rectangle((0, 0), (1, 1)), part_axes=(((1 / math.sqrt(2), 0.0, 1 / math.sqrt(2)),),),
                   orientations=(0, 90, 180, 270))
    assert len(tilted.classes(top, "single")) == 4  # (+-1, 0, 1) and (0, +-1, 1) differ even up to sign
    flipped = tilted.classes(bottom, "single")[0].axes[0]  # turned over about x: z -> -z, y -> -y
    assert np.allclose(flipped, (1 / math.sqrt(2), 0.0, -1 / math.sqrt(2)))


def test_patterns_are_one_per_orbit_of_the_symmetry_group():
    brd = Board(outline=rectangle((0, 0), (0.04, 0.04)), faces=("top", "bottom"), thickness=0.002,
                part_axes=((E[0],), (E[2],)), orientations=(0, 90, 180, 270))
    levels = brd.levels()
    slots = board_slots(brd, levels, "single")
    perms = board_symmetries(brd, levels, slots, tol=1e-12)
    assert len(perms) == 16  # the square's 8 in-plane symmetries times the mirror z -> -z
    pcs = board_pieces(brd, levels, 0.02, 5, "single", "free", (("gdop", 1.0),), invariant=True)
    everything = [c for c in itertools.product(range(6), repeat=len(slots)) if sum(c) == 5]

    def orbit(c):
        out = set()
        for p in perms:
            img = [0] * len(c)
            for i, j in enumerate(p):
                img[j] = c[i]
            out.add(tuple(img))
        return out

    kept = set(pcs.patterns)
    n_kept = pcs.total
    # every count vector lies in the orbit of exactly one kept pattern (finite floors or not)
    reps = {max(orbit(c)) for c in everything}
    assert n_kept == len(reps)
    assert all(max(orbit(c)) == c for c in kept)
    # a hole through one corner leaves the mirror z -> -z; on the top face only, no symmetry is left and every
    # count vector is its own piece
    hole = KeepOut("circle", center=(0.015, 0.01), radius=0.002)
    through = Board(outline=brd.outline, faces=brd.faces, thickness=brd.thickness, part_axes=brd.part_axes,
                    orientations=brd.orientations, keep_outs=(hole,))
    assert len(board_symmetries(through, levels, slots, tol=1e-12)) == 2
    lop = Board(outline=brd.outline, faces=brd.faces, thickness=brd.thickness, part_axes=brd.part_axes,
                orientations=brd.orientations, keep_outs=(KeepOut("circle", center=hole.center, radius=hole.radius,
                                                                   faces=("top",)),))
    assert len(board_symmetries(lop, levels, slots, tol=1e-12)) == 1
    assert board_pieces(lop, levels, 0.02, 5, "single", "free", (("gdop", 1.0),), invariant=True).total == \
        len(everything)


# -- the bound -------------------------------------------------------------------------------------------
def test_piece_floors_are_never_beaten_by_random_layouts():
    prob, _ = load_problem(EXAMPLE)
    rng = np.random.default_rng(1)
    for piece in prob.subproblems()[:4]:
        for _ in range(30):
            lay = piece.param.layout(piece.param.random(rng))
            g = evaluate_model(lay, "6").indices.gdop
            assert g ** 2 >= piece.floor * (1 - 1e-12)
    assert prob.bound() ** 2 <= min(p.floor for p in prob.subproblems()) * (1 + 1e-12)


@pytest.mark.parametrize(("units", "axes"), [("single", "free"), ("dual", "free"), ("triaxial", "free")])
def test_continuous_axes_bound_is_never_beaten(units, axes):
    """Random layouts on a rectangle with two faces, and layouts pushed to the corners, stay above the bound."""
    base = {"name": "b", "size": 0.04, "mount": "plane", "half_width": 0.025, "units": units, "axes": axes,
            "model": "6", "board": Board(faces=("top", "bottom"), thickness=0.004)}
    prob = DesignProblem(n=12, **base)
    b = prob.mounting.geometry_bounds(prob)
    rho = prob.mount_radius / prob.size
    sphere = lower_bounds(12, radius_ratio=rho, units=units)
    assert b["gdop"] > sphere.gdop  # the flat board's geometry bounds sharper than its bounding ball
    rng = np.random.default_rng(3)
    for piece in prob.subproblems():
        for _ in range(20):
            th = piece.param.random(rng)
            lay = piece.param.layout(th)
            assert evaluate_model(lay, "6").indices.gdop >= b["gdop"] * (1 - 1e-12)
            corners = lay.replace(positions=np.sign(lay.positions) * [0.04, 0.025, 0.002])
            assert evaluate_model(corners, "6").indices.gdop >= b["gdop"] * (1 - 1e-12)


def test_corner_triads_reach_the_board_bound_and_the_committed_result_is_certified():
    prob, _ = load_problem(ROOT / "problems" / "board-triaxial-12.yaml")
    pos = np.repeat([[sx * 0.04, sy * 0.025, 0.0] for sx in (1, -1) for sy in (1, -1)], 3, axis=0)
    lay = Layout(name="c", size=0.04, positions=pos, axes=np.tile(np.eye(3), (4, 1)))
    assert evaluate_model(lay, "6").indices.gdop == pytest.approx(prob.bound(), rel=1e-12)
    res = json.loads((ROOT / "results/board-triaxial-12/result.json").read_text())
    assert res["certified"] and abs(res["gap"]) <= 1e-9
    assert any("sphere-type bound" in n for n in res["notes"])  # shown beside the sphere's


def test_the_worked_example_states_both_bounds():
    prob, _ = load_problem(EXAMPLE)
    note = next(n for n in prob.notes if n.startswith("bound:"))
    rho = prob.mount_radius / prob.size
    sphere = lower_bounds(prob.n, radius_ratio=rho).gdop
    assert f"gdop >= {prob.bound():.6g}" in note and f"gdop >= {sphere:.6g}" in note
    assert prob.bound() > sphere + 0.2


# -- input -----------------------------------------------------------------------------------------------
_BASE = {"name": "b", "n": 6, "size": 0.04, "mount": "plane", "units": "single", "axes": "free", "model": "6"}


@pytest.mark.parametrize(("change", "message"), [
    ({"board": {"outline": {"polygon": [[0, 0], [0.01, 0.01], [0.01, 0], [0, 0.01]]}}},
     "board.outline.polygon: the polygon's edges 0 and 2 cross (it must be simple)"),
    ({"half_width": 0.02, "board": {"orientations": [0, 90]}},
     "board.orientations: orientations turn the part's datasheet axes: give board.part_axes too"),
    ({"half_width": 0.02, "board": {"faces": ["top", "bottom"]}},
     "board.thickness: both faces need the board's thickness: t > 0 [m] (the faces are at z = +-t/2)"),
    ({"half_width": 0.02, "board": {"footprint": [0.1, 0.01]}},
     "board.footprint: a part of footprint 0.1 x 0.01 m does not fit the outline"),
    ({"half_width": 0.02, "board": {"part_axes": [[1, 0, 0]], "orientations": [0, 90, 180, 270]}},
     "board.part_axes: no pattern of parts, orientations and faces observes every unknown: f_z and alpha_x, "
     "alpha_y (no axis with a z component)"),
    ({"half_width": 0.02, "board": {"keep_out": [{"circle": {"center": [0, 0], "radius": 0.01}, "rectangle":
                                                  {"size": [0.01, 0.01]}}]}},
     "board.keep_out[0]: expected exactly one of circle: {center, radius}, rectangle: {center, size}, "
     "polygon: [[x, y], ...], got ['circle', 'rectangle']"),
    ({"half_width": 0.02, "board": {"colour": "green"}},
     "board.colour: unknown key (allowed: outline, keep_out, faces, thickness, part_axes, orientations, "
     "footprint, clearance)"),
    ({"mount": "stack", "board": {"outline": {"rectangle": {"size": [0.06, 0.04]}}}},
     "spacing: a stack needs spacing: s [m] > 0 (the distance between the boards' mid-planes)"),
    ({"mount": "stack", "spacing": 0.02}, "board.outline: a stack needs board.outline (the outline of its two "
                                          "identical boards)"),
    ({"half_width": 0.02, "axes": "tangent", "board": {"part_axes": [[1, 0, 0], [0, 0, 1]]}},
     "axes: tangent axes need every part axis in the board plane in every orientation (a part axis has a z "
     "component); use axes: free"),
])
def test_board_input_errors_are_one_line(change, message):
    with pytest.raises(InputError) as exc:
        problem_from_mapping({**_BASE, **change}, file="b.yaml")
    assert str(exc.value) == "b.yaml: " + message


def test_board_keys_belong_to_plane_and_stack():
    with pytest.raises(InputError, match="board: applies to mount: plane, stack only, not to mount: sphere$"):
        problem_from_mapping({**_BASE, "mount": "sphere", "board": {}})
    with pytest.raises(InputError, match="spacing: applies to mount: stack only, not to mount: plane$"):
        problem_from_mapping({**_BASE, "half_width": 0.02, "spacing": 0.01})


# -- the worked example end to end ----------------------------------------------------------------------------
def _worked_example(tmp_path, capsys, *, pieces: int | None, starts: int | None):
    src = EXAMPLE
    if pieces is not None:  # the fast run: the same board, its first pieces only
        src = tmp_path / "board.yaml"
        src.write_text(EXAMPLE.read_text().replace("max_pieces: 10", f"max_pieces: {pieces}"))
    out = tmp_path / "res"
    more = ["--starts", str(starts)] if starts else []
    assert main(["optimize", str(src), "--out", str(out), "--quiet", *more]) == 0
    res = json.loads((out / "result.json").read_text())
    assert res["solver"]["name"] == "ipopt" and res["best"]["status"] == "converged"
    # (until the feasibility rule of issue 12 item 1 lands, some IPOPT starts end 'infeasible' by ~1e-8: IPOPT's
    # bound relaxation plus the clip to the box against an absolute 1e-8 test; start 0 of this run is one)
    assert all(s["status"] == "converged" or s["max_violation"] < 1e-7 for s in res["starts"])
    rep = res["mount_facts"]["mount_constraints"]
    assert rep["board"]["violation"] <= 1e-9 and rep["min_separation"]["violation"] <= 1e-9
    lay = out / "layout.yaml"
    units = load_layout(lay).meta["meta"]["board"]["units"]
    assert len(units) == 10 and {u["orientation_deg"] for u in units} <= {0.0, 90.0}
    capsys.readouterr()
    assert main(["verify", str(lay), "--problem", str(src), "--json"]) == 0
    v = json.loads(capsys.readouterr().out)
    assert v["fits"] and v["stationary"] and v["feasible"] and v["classification"] in ("strict_local_minimum",
                                                                                         "degenerate_minimum")
    assert main(["evaluate", str(lay)]) == 0
    assert main(["redundancy", str(lay)]) == 0
    assert main(["sensitivity", str(lay), "--problem", str(src), "--samples", "100"]) == 0
    return res


def test_worked_example_converges_with_ipopt_and_every_command_reads_its_layout(tmp_path, capsys):
    _worked_example(tmp_path, capsys, pieces=2, starts=2)


@pytest.mark.slow
def test_worked_example_regenerates_its_committed_result(tmp_path, capsys):
    res = _worked_example(tmp_path, capsys, pieces=None, starts=None)
    committed = json.loads((ROOT / "results/board-single-10/result.json").read_text())
    assert res["best"]["objective"] == pytest.approx(committed["best"]["objective"], rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["board-triaxial-8", "board-triaxial-32", "board-stack-triaxial-8"])
def test_triad_boards_regenerate_and_verify_stationary(name, tmp_path, capsys):
    """The 8- and 32-chip boards and the stack, with the default solver (auto -> ipopt: constraint rows)."""
    path = ROOT / "problems" / f"{name}.yaml"
    out = tmp_path / name
    assert main(["optimize", str(path), "--out", str(out), "--quiet"]) == 0
    res = json.loads((out / "result.json").read_text())
    assert res["solver"]["requested"] == "auto" and res["solver"]["name"] == "ipopt"
    committed = json.loads((ROOT / "results" / name / "result.json").read_text())
    assert res["best"]["objective"] == pytest.approx(committed["best"]["objective"], rel=1e-6)
    np.testing.assert_allclose(load_layout(out / "layout.yaml").positions,
                               load_layout(ROOT / "results" / name / "layout.yaml").positions, atol=1e-9)
    for lay in (ROOT / "results" / name / "layout.yaml",):
        capsys.readouterr()
        assert main(["verify", str(lay), "--problem", str(path), "--json"]) == 0
        v = json.loads(capsys.readouterr().out)
        assert v["stationary"] and v["feasible"], v["checks"]
        assert main(["evaluate", str(lay)]) == 0 and main(["redundancy", str(lay)]) == 0
        assert main(["sensitivity", str(lay), "--problem", str(path), "--samples", "100"]) == 0


def test_a_layout_off_its_level_or_with_foreign_axes_does_not_fit():
    prob, _ = load_problem(EXAMPLE)
    piece = prob.subproblems()[0]
    lay = piece.param.layout(piece.param.random(np.random.default_rng(0)), name="x")
    assert prob.mounting.piece_of_layout(prob, lay).label == piece.label
    with pytest.raises(ValueError, match="on no level"):
        prob.mounting.piece_of_layout(prob, lay.replace(positions=lay.positions + [0, 0, 0.001]))
    tilted = lay.axes.copy()
    tilted[0] = [0.6, 0.0, 0.8]
    with pytest.raises(ValueError, match="none of the parts' axes"):
        prob.mounting.piece_of_layout(prob, lay.replace(axes=tilted))


def test_triad_axes_in_another_order_and_sign_still_fit(tmp_path):
    prob = DesignProblem(name="t", n=6, size=0.03, units="triaxial", axes="aligned", model="6", mount="plane",
                         half_width=0.02, board=Board(part_axes=(tuple(E),), orientations=(0, 90)))
    piece = prob.subproblems()[0]
    lay = piece.param.layout(piece.param.random(np.random.default_rng(1)), name="t")
    perm = lay.axes.reshape(2, 3, 3)[:, [1, 0, 2]] * [[1], [-1], [1]]
    other = lay.replace(axes=perm.reshape(6, 3))
    write_layout(tmp_path / "l.yaml", other)
    back = load_layout(tmp_path / "l.yaml")
    found = prob.mounting.piece_of_layout(prob, back)
    theta = found.param.from_layout(back)
    np.testing.assert_allclose(found.param.arrays(theta)[1], back.axes, atol=1e-12)
    assert found.label == piece.label


# -- drawing data ----------------------------------------------------------------------------------------
def test_top_view_data_of_the_committed_example():
    prob, _ = load_problem(EXAMPLE)
    lay = load_layout(ROOT / "results/board-single-10/layout.yaml")
    drawing = prob.mounting.drawing(lay, prob.units)
    view = drawing.top_view
    assert drawing.board is view.sketch and len(view.chips) == prob.n_units  # one sketch for both views
    outline = Polygon.of(view.sketch.outline[:-1])
    kos = prob.board.keep_outs
    boxes = []
    for chip in view.chips:
        fp = chip["footprint"]
        assert np.all(outline.contains(fp, tol=1e-9))  # every footprint corner on the board
        for ko in kos:
            if chip["level"].split()[-1] in ko.faces:
                assert np.all(ko.signed_distance(fp) > 0)  # and off every keep-out
        assert len(chip["axes"]) == 1 and chip["label"] == f"U{chip['unit']}"
        w, h = view.label_size
        boxes.append((chip["label_at"][0] - w / 2, chip["label_at"][0] + w / 2, chip["label_at"][1] - h / 2,
                      chip["label_at"][1] + h / 2))
    hx, hy = view.sketch.footprint_half_sides
    rects = [(c["centre"][0] - hx, c["centre"][0] + hx, c["centre"][1] - hy, c["centre"][1] + hy) for c in view.chips]
    for i, r in enumerate(boxes):  # labels collide with no other label and no footprint
        for s in boxes[i + 1:] + rects:
            assert not (r[0] < s[1] - 1e-12 and s[0] < r[1] - 1e-12 and r[2] < s[3] - 1e-12 and s[2] < r[3] - 1e-12)


@pytest.mark.parametrize("name", ["board-triaxial-8", "board-stack-triaxial-8"])
def test_board_faces_of_the_mount_drawing(name):
    """The board view's data comes from the mount: one BoardFace per level, each part on the face of its level at
    its position (face coordinates: (x, y) from above, (x, -y) seen from below), footprints turned by the part's
    orientation, the keep-outs of that face; without a layout the same faces without chips."""
    prob, _ = load_problem(ROOT / "problems" / f"{name}.yaml")
    lay = load_layout(ROOT / "results" / name / "layout.yaml")
    mount = prob.mounting
    drawing = mount.drawing(lay, prob.units)
    assert drawing.view == "board" and mount.drawing(lay).faces[0].chips  # units read from the layout too
    levels = mount.board_levels()
    assert len(drawing.faces) == len(levels)
    assert sorted(i for f in drawing.faces for c in f.chips for i in c.sensors) == list(range(lay.n))
    for face, lv in zip(drawing.faces, levels, strict=True):
        assert face.origin[2] == pytest.approx(lv.z) and face.board == lv.board
        below = lv.face == "bottom"
        assert np.allclose(np.cross(face.e1, face.e2), [0, 0, -1.0 if below else 1.0])  # seen from outside
        assert ("seen from below (mirrored" in face.name) == below
        assert len(face.features) == sum(1 for ko in prob.board.keep_outs if lv.face in ko.faces)
        for chip in face.chips:
            p = lay.positions[list(chip.sensors)]
            assert np.allclose(p[:, 2], lv.z)
            assert np.allclose(chip.centre, face.coordinates(p[:1])[0])
            hx, hy = prob.board.footprint[0] / 2, prob.board.footprint[1] / 2
            assert np.allclose(np.sort(np.abs(chip.outline - chip.centre), axis=0), [[hx, hy]] * 4)
    if mount.stack_spacing() is not None:
        assert f"s = {mount.spacing * 1e3:g} mm" in drawing.caption
        assert {f.board for f in drawing.faces} == {0, 1}
    assert all(not f.chips for f in mount.drawing().faces)


# -- the stack ---------------------------------------------------------------------------------------------
def test_stack_levels_bound_and_mirror_symmetry():
    brd = Board(outline=rectangle((0, 0), (0.06, 0.04)), part_axes=(tuple(E),), orientations=(0, 90),
                faces=("top", "bottom"), thickness=0.0016)
    stack = DesignProblem(name="s", n=12, size=0.03, units="triaxial", axes="aligned", model="6", mount="stack",
                          spacing=0.02, board=brd)
    plane = DesignProblem(name="p", n=12, size=0.03, units="triaxial", axes="aligned", model="6", mount="plane",
                          board=brd)
    assert [lv.z for lv in stack.mounting.board_levels()] == pytest.approx([-0.0092, -0.0108, 0.0108, 0.0092])
    # the second board's lever arms lower the bound below the single board's
    assert stack.bound() < plane.bound() - 0.05
    pcs = stack.mounting._pieces(stack)
    assert pcs.group_order == 8  # D2 in the plane times the mirror z -> -z (which swaps the boards)
    assert len(pcs.patterns) < math.comb(4 + 3, 3)
