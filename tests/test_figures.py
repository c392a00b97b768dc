"""Figures on the committed results: every mount's view, no warnings, no colliding labels, honest panels.

Each figure function runs on the committed result of every mount (rebuilt from result.json, no solver run)
under ``warnings.simplefilter("error")``; label boxes are measured with the Agg renderer.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem_file
from layout_opt.optimize.results import OptimizeResult, StartResult
from layout_opt.plots.labels import LABEL_GID, boxes_over_points, label_boxes, overlapping_pairs, place_labels

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "results"
OPTIMIZED = sorted(p.parent.name for p in RESULTS.glob("*/result.json") if (ROOT / "problems" / f"{p.parent.name}.yaml")
                   .is_file())
# one committed result per view in the default run (shared points, keep-out and separation on the sphere); the
# other committed results run with -m slow
# (boards: the plain board and both faces of a board with features; the other boards and the stack run with -m slow)
DEFAULT = {"board-triaxial-12", "board-triaxial-8", "cube-single-12", "cylinder-single-12", "paper-sphere-dual-12",
           "sites-housing-8", "sphere-constrained-10"}
# boards with features (outline, keep-outs, faces) and the stack: the board view fed by the mount's BoardFace data
BOARDS = ("board-single-10", "board-triaxial-8", "board-triaxial-32", "board-stack-triaxial-8")
CASES = [n if n in DEFAULT else pytest.param(n, marks=[pytest.mark.slow]) for n in OPTIMIZED]
MOUNT_PHRASE = {"sphere": "the sphere radius", "cube": "the cube half-side", "plane": "the board half-length",
                "stack": "the board half-length",
                "cylinder": "the cylinder radius", "sites": "normalising length"}


def _inf(v):
    return math.inf if v is None else v


def committed_result(name: str) -> OptimizeResult:
    """The committed optimize result of ``results/<name>/`` rebuilt without a solver run."""
    problem, _, _ = load_problem_file(ROOT / "problems" / f"{name}.yaml")
    d = json.loads((RESULTS / name / "result.json").read_text())
    starts = tuple(StartResult(
        index=s["index"], seed=s["seed"], status=s["status"], message=s["message"], objective=_inf(s["objective"]),
        indices={k: _inf(v) for k, v in s["indices"].items() if not isinstance(v, (dict, str, list))},
        piece=s["piece"], theta=(), grad_norm=_inf(s["grad_norm"]), max_violation=_inf(s["max_violation"]),
        pieces_solved=s["pieces_solved"], pieces_pruned=s["pieces_pruned"], iterations=s["iterations"],
        evaluations=s["evaluations"], time_s=s["time_s"], nuisance_rcond=s.get("nuisance_rcond", 1.0))
        for s in d["starts"])
    finite = [s for s in starts if math.isfinite(s.objective)]
    best = min(finite, key=lambda s: (s.objective, s.index)) if finite else None
    return OptimizeResult(
        problem=problem, solver=d["solver"]["name"], options=d["solver"]["options"], seed=d["solver"]["seed"],
        n_starts=d["solver"]["starts"], starts=starts, best=best,
        best_layout=load_layout(RESULTS / name / "layout.yaml"),
        bound=d["bound"], certified=d["certified"], gap=d["gap"], partial=d["partial"], workers=1,
        time_s=d["time_s"], versions=d["versions"], notes=tuple(d["notes"]), degenerate=d["degenerate"],
        facts=d["mount_facts"])


def _strict(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = fn(*args, **kwargs)
        fig.canvas.draw()
    return fig


def _expand(label: str) -> list[str]:
    """Sensor names of a group label: ``A3/A4`` and ``A1-A3``."""
    out = []
    for part in label.split("/"):
        m = re.fullmatch(r"(.*?)(\d+)-(.*?)(\d+)", part)
        if m and m.group(1) == m.group(3):
            out += [f"{m.group(1)}{k}" for k in range(int(m.group(2)), int(m.group(4)) + 1)]
        else:
            out.append(part)
    return out


def _assert_labels_clear(fig) -> None:
    """No two labels of one axes overlap; no label covers a labelled point of its axes."""
    boxes = label_boxes(fig, draw=False)  # drawn by _strict
    assert boxes, "the figure has no part labels"
    for ax in {id(a): a for a, _ in boxes}.values():
        mine = [b for a, b in boxes if a is ax]
        pairs = overlapping_pairs(mine)
        assert not pairs, f"overlapping labels in {ax.get_title()!r}: {pairs}"
        anchors = ax.transData.transform(np.array([t.xy for t in ax.texts if t.get_gid() == LABEL_GID]))
        hit = boxes_over_points(mine, anchors)
        assert not hit, f"labels over points in {ax.get_title()!r}: {hit}"


# -- layout.png -----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", CASES)
def test_layout_figure_on_every_committed_result(name):
    from layout_opt.plots.optimize import layout_figure

    res = committed_result(name)
    prob, lay = res.problem, res.best_layout
    fig = _strict(layout_figure, lay, title=name, mount=prob.mounting, min_separation=prob.min_separation,
                  keep_out=prob.keep_out, units=prob.units)
    _assert_labels_clear(fig)
    if prob.mounting.drawing().view == "board":
        _assert_labels_inside_their_panels(fig)
    title = fig._suptitle.get_text()
    assert "a = " in title and MOUNT_PHRASE[prob.mount] in title, title
    # every sensor named exactly once over the flat panels (sensors sharing a point share one label)
    names = [n for t in fig.findobj(lambda a: getattr(a, "get_gid", lambda: None)() == LABEL_GID)
             for n in _expand(t.get_text())]
    assert sorted(names) == sorted(lay.names), names
    view = prob.mounting.drawing().view
    expected = {"plane": "board", "stack": "board", "cube": "box", "cylinder": "cylinder", "sphere": "sphere"}.get(
        prob.mount)
    if expected:
        assert view == expected
    if prob.units != "single":  # units share a point: one label per unit
        labels = [t.get_text() for t in fig.findobj(lambda a: getattr(a, "get_gid", lambda: None)() == LABEL_GID)]
        assert len(labels) == prob.n_units


def _assert_labels_inside_their_panels(fig) -> None:
    """Every part label lies inside its own axes (nothing clipped, none over another panel or the legend)."""
    for ax, b in label_boxes(fig, draw=False):
        e = ax.get_window_extent()
        assert e.x0 <= b[0] and e.y0 <= b[1] and b[2] <= e.x1 and b[3] <= e.y1, \
            f"a label leaves its panel {ax.get_title()!r}: {b} not in {e.extents}"


def test_sites_housing_is_drawn_as_a_box_net_and_scattered_sites_fall_back_to_orthographic_views():
    from layout_opt.geometry.registry import Sites
    from layout_opt.geometry.sites import SiteSet
    from layout_opt.model import Layout
    from layout_opt.plots.layout_views import layout_view_figure

    res = committed_result("sites-housing-8")
    assert res.problem.mounting.drawing().view == "box"
    rng = np.random.default_rng(5)
    pts = [tuple(map(float, p)) for p in rng.normal(size=(9, 3)) * 0.02]
    mount = Sites(size=0.03, sites=SiteSet(tuple(pts), tuple(((1.0, 0.0, 0.0),) for _ in pts)))
    drawing = mount.drawing()
    assert drawing.view == ""  # not on their bounding box: the generic view
    lay = Layout(name="scatter", size=0.03, positions=np.array(pts[:6]), axes=np.tile([0.0, 0.6, 0.8], (6, 1)))
    fig = _strict(layout_view_figure, lay, drawing, title="generic")
    _assert_labels_clear(fig)
    titles = {ax.get_title() for ax in fig.axes}
    assert {"top view, from +z", "front view, from -y", "side view, from +x", "3-D view"} <= titles


def test_board_view_draws_two_faces_with_holes_keep_outs_and_footprints():
    from matplotlib.patches import Polygon

    from layout_opt.geometry.registry import BoardChip, BoardFace, BoardFeature, MountDrawing
    from layout_opt.model import Layout
    from layout_opt.plots.layout_views import layout_view_figure

    a, b = 0.04, 0.025
    rect = np.array([[-a, -b], [a, -b], [a, b], [-a, b]])
    t = np.linspace(0, 2 * np.pi, 24)
    hole = np.column_stack([-0.034 + 0.0016 * np.cos(t), 0.019 + 0.0016 * np.sin(t)])
    keep = np.array([[-0.01, -0.008], [0.012, -0.008], [0.012, 0.008], [-0.01, 0.008]])
    sq = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * 0.0015

    def chip(sensors, c):
        return BoardChip(sensors=sensors, centre=np.array(c), outline=np.array(c) + sq)

    top = BoardFace("top (+z)", np.array([0, 0, 8e-4]), np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), rect,
                    (BoardFeature("hole", hole, "M3"), BoardFeature("keep_out", keep, "MCU")), (0.003, 0.003),
                    chips=(chip((0, 1), (0.03, 0.02)), chip((2,), (-0.03, -0.015))))
    # seen from below: face coordinates (x, -y)
    bottom = BoardFace("bottom (-z), seen from below", np.array([0, 0, -8e-4]), np.array([1.0, 0, 0]),
                       np.array([0, -1.0, 0]), rect, (BoardFeature("hole", hole * [1, -1], "M3"),), (0.003, 0.003),
                       chips=(chip((3, 4), (0.02, 0.01)), chip((5,), (-0.025, -0.015))))
    drawing = MountDrawing(lines=(), points=np.zeros((0, 3)), extent=a, view="board", faces=(top, bottom),
                           normalisation="a = 40 mm: the board half-length")
    pos = np.array([[0.03, 0.02, 8e-4], [0.03, 0.02, 8e-4], [-0.03, -0.015, 8e-4], [0.02, -0.01, -8e-4],
                    [0.02, -0.01, -8e-4], [-0.025, 0.015, -8e-4]])
    axes = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0], [0, 0, 1.0]])
    lay = Layout(name="two-face", size=a, positions=pos, axes=axes)
    fig = _strict(layout_view_figure, lay, drawing, title="board", min_separation=0.008)
    _assert_labels_clear(fig)
    _assert_labels_inside_their_panels(fig)
    panels = [ax for ax in fig.axes if ax.get_title().startswith(("top", "bottom"))]
    assert [ax.get_title() for ax in panels] == ["top (+z)\n2 parts, 3 sensors",
                                                 "bottom (-z), seen from below\n2 parts, 3 sensors"]
    # outline + hole + keep-out + 2 chip footprints on top, outline + hole + 2 footprints below
    assert [sum(isinstance(p, Polygon) for p in ax.patches) for ax in panels] == [5, 4]
    labels = [[t.get_text() for t in ax.texts if t.get_gid() == LABEL_GID] for ax in panels]
    assert labels == [["A1/A2", "A3"], ["A4/A5", "A6"]]
    # the face seen from below is in board coordinates with y pointing down: its chip at board y = -10 mm
    assert panels[1].yaxis_inverted() and not panels[0].yaxis_inverted()
    chips = [p for p in panels[1].patches if p.get_gid() == "board-chip"]
    assert np.allclose(chips[0].get_xy()[:4].mean(axis=0), [20.0, -10.0])


# -- the board view from the board mount's data --------------------------------------------------------------
def _board_figure(name):
    from layout_opt.plots.optimize import layout_figure

    res = committed_result(name)
    prob = res.problem
    fig = _strict(layout_figure, res.best_layout, title=name, mount=prob.mounting,
                  min_separation=prob.min_separation, keep_out=prob.keep_out, units=prob.units)
    return res, fig


def _by_gid(ax, gid):
    return [p for p in ax.patches if p.get_gid() == gid]


def test_board_view_draws_the_mounts_footprints_and_keep_outs():
    """board-triaxial-8 (both faces): every patch of a face panel is the mount's: the outline, the keep-outs of
    that face, one footprint per part (at the mount's BoardChip outline), one separation circle per part."""
    res, fig = _board_figure("board-triaxial-8")
    prob, lay = res.problem, res.best_layout
    drawing = prob.mounting.drawing(lay, prob.units)
    panels = [ax for ax in fig.axes if " face (z = " in ax.get_title()]
    assert len(panels) == len(drawing.faces) == 2
    on_face = {"top": np.sum(lay.positions[::3, 2] > 0), "bottom": np.sum(lay.positions[::3, 2] < 0)}
    for ax, face in zip(panels, drawing.faces, strict=True):
        side = "top" if face.origin[2] > 0 else "bottom"
        n_ko = sum(1 for ko in prob.board.keep_outs if side in ko.faces)
        assert len(face.chips) == on_face[side] and len(face.features) == n_ko
        assert len(_by_gid(ax, "board-outline")) == 1
        assert len(_by_gid(ax, "board-keep_out")) == n_ko
        assert len(_by_gid(ax, "board-chip")) == len(face.chips)
        assert len(_by_gid(ax, "min-separation")) == len(face.chips)
        assert len(ax.patches) == 1 + n_ko + 2 * len(face.chips)  # nothing else drawn
        # each footprint where the mount puts it (face coordinates -> board coordinates [mm])
        sign = np.array([1.0, face.e2[1]])
        drawn = sorted(tuple(np.round(p.get_xy()[:4].mean(axis=0), 6)) for p in _by_gid(ax, "board-chip"))
        given = sorted(tuple(np.round(1e3 * c.outline.mean(axis=0) * sign, 6)) for c in face.chips)
        assert drawn == given
        assert ax.yaxis_inverted() == (side == "bottom")  # seen from below: y points down
    # the figure follows the mount's data: one chip fewer on the top face, one footprint fewer drawn
    import dataclasses as dc

    from layout_opt.plots.layout_views import layout_view_figure

    top = drawing.faces[0]
    fewer = dc.replace(drawing, faces=(dc.replace(top, chips=top.chips[1:]),) + drawing.faces[1:])
    fig2 = _strict(layout_view_figure, lay, fewer, title="fewer")
    assert len(_by_gid(fig2.axes[0], "board-chip")) == len(top.chips) - 1


def test_every_mount_takes_the_layout_in_its_drawing_hook():
    """The drawing hook has one signature on every mount of the registry: drawing(layout, units) gives the same
    view as drawing(); only the boards put the layout's parts (their chips) into the faces."""
    from layout_opt.geometry.registry import MOUNT_CLASSES
    from layout_opt.problem import DesignProblem

    for cls in MOUNT_CLASSES:
        for k, ex in enumerate(cls.examples()[-1:]):  # the last: a board with features on the plane
            prob = DesignProblem(name=f"{cls.name}-{k}", **ex)
            if cls.enumerated:
                continue
            piece = prob.subproblems()[0]
            lay = piece.param.layout(piece.param.random(np.random.default_rng(k)))
            with_layout, plain = prob.mounting.drawing(lay, prob.units), prob.mounting.drawing()
            assert with_layout.view == plain.view and len(with_layout.faces) == len(plain.faces)
            chips = [c for f in with_layout.faces for c in f.chips]
            if getattr(prob.mounting, "board", None) is not None:
                assert sorted(i for c in chips for i in c.sensors) == list(range(prob.n))
            else:
                assert not chips


def test_a_stack_of_two_double_sided_boards_is_a_grid_one_column_per_board():
    from layout_opt.geometry.board import Board, KeepOut, rectangle
    from layout_opt.plots.optimize import layout_figure
    from layout_opt.problem import DesignProblem

    e = [tuple(map(float, v)) for v in np.eye(3)]
    brd = Board(outline=rectangle((0, 0), (0.06, 0.04)), part_axes=(tuple(e),), orientations=(0, 90),
                faces=("top", "bottom"), thickness=0.0016, footprint=(0.003, 0.003),
                keep_outs=(KeepOut("rectangle", polygon=rectangle((-0.01, -0.012), (0.016, 0.008)), faces=("bottom",),
                                   label="conn"),))
    prob = DesignProblem(name="stack", n=24, size=0.03, units="triaxial", axes="aligned", model="6", mount="stack",
                         spacing=0.02, board=brd)
    piece = prob.subproblems()[0]
    lay = piece.param.layout(piece.param.random(np.random.default_rng(1)))
    fig = _strict(layout_figure, lay, mount=prob.mounting, units=prob.units)
    panels = {ax.get_title().split("\n")[0]: ax.get_position() for ax in fig.axes}
    lt, lb = panels["lower board, top face (z = -9.2 mm), seen from above"], \
        panels["lower board, bottom face (z = -10.8 mm), seen from below (mirrored: y points down)"]
    ut = panels["upper board, top face (z = +10.8 mm), seen from above"]
    assert lt.x0 == pytest.approx(lb.x0) and lt.y0 > lb.y0  # a board's faces in one column, top face above
    assert ut.x0 > lt.x0 and ut.y0 == pytest.approx(lt.y0)  # the boards side by side
    assert "s = 20 mm apart" in fig._suptitle.get_text()
    # the connector is on the bottom faces only
    assert [len(_by_gid(ax, "board-keep_out")) for ax in fig.axes] == [0, 1, 0, 1]


@pytest.fixture(scope="module")
def board32():
    return _board_figure("board-triaxial-32")


def test_board_labels_do_not_collide_on_board_triaxial_32(board32):
    res, fig = board32
    _assert_labels_clear(fig)
    _assert_labels_inside_their_panels(fig)
    boxes = [b for _, b in label_boxes(fig, draw=False)]
    assert len(boxes) == res.problem.n_units == 32
    # and no part label covers a chip footprint
    ax = fig.axes[0]
    chips = [ax.transData.transform(p.get_xy()) for p in _by_gid(ax, "board-chip")]
    chip_boxes = [np.array([*c.min(axis=0), *c.max(axis=0)]) for c in chips]
    assert len(chip_boxes) == 32
    assert not [(i, j) for i, j in overlapping_pairs(boxes + chip_boxes, tol_px=0.5) if i < 32 <= j]


def test_board_label_check_fails_with_labels_forced_onto_the_parts(board32):
    """The checks can fail: the same labels moved onto their parts' positions overlap each other and the chips."""
    res, fig = board32
    ax = fig.axes[0]
    labels = [t for t in ax.texts if t.get_gid() == LABEL_GID]
    saved = [t.xyann for t in labels]
    try:
        for t in labels:
            t.xyann = (0.0, 0.0)  # the text centred on its anchor
        boxes = [b for _, b in label_boxes(fig)]
        assert overlapping_pairs(boxes), "labels on the 4 mm part pitch should overlap"
        anchors = ax.transData.transform(np.array([t.xy for t in labels]))
        assert boxes_over_points(boxes, anchors)
    finally:
        for t, xy in zip(labels, saved, strict=True):
            t.xyann = xy


# -- label placement ----------------------------------------------------------------------------------------
def _dense_axes():
    from layout_opt.plots import new_figure

    fig = new_figure(5.0, 4.0)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    rng = np.random.default_rng(0)
    pts = np.concatenate([rng.normal(0, 0.12, (14, 2)), [[0.5, 0.5], [0.5, 0.5 + 1e-3]]])
    ax.scatter(pts[:, 0], pts[:, 1], s=10)
    return fig, ax, pts, [f"A{k + 1}" for k in range(len(pts))]


def test_label_placement_has_no_overlapping_boxes_in_a_dense_cluster():
    fig, ax, pts, names = _dense_axes()
    place_labels(ax, pts, names)
    boxes = [b for _, b in label_boxes(fig)]
    assert len(boxes) == len(names)
    assert overlapping_pairs(boxes) == []
    assert boxes_over_points(boxes, ax.transData.transform(pts)) == []


def test_label_checks_reject_labels_drawn_on_their_points():
    """The checker can fail: the naive placement (each label on its point) overlaps in the same cluster."""
    fig, ax, pts, names = _dense_axes()
    for p, s in zip(pts, names, strict=True):
        ax.annotate(s, xy=tuple(p), ha="center", va="center", fontsize=7).set_gid(LABEL_GID)
    boxes = [b for _, b in label_boxes(fig)]
    assert overlapping_pairs(boxes)
    assert boxes_over_points(boxes, ax.transData.transform(pts))


def test_group_names():
    from layout_opt.plots.layout_views import group_names

    assert group_names(["A3", "A4"]) == "A3/A4"
    assert group_names(["A1", "A2", "A3"]) == "A1-A3"
    assert group_names(["A1", "A5", "A9"]) == "A1/A5/A9"
    assert _expand("A10-A12") == ["A10", "A11", "A12"]


# -- starts.png ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", CASES)
def test_starts_figure_on_every_committed_result(name):
    from layout_opt.plots.optimize import starts_figure

    res = committed_result(name)
    fig = _strict(starts_figure, res)
    main, right = fig.axes[0], fig.axes[1]
    assert main.collections and right.collections, "a panel is empty"
    if res.bound is not None:
        lo, hi = main.get_ylim()
        assert lo <= res.bound <= hi, "the bound line is outside the y-range"


def test_starts_legend_names_the_bound_by_its_kind():
    """A board's bound is the board's own relaxation, not a closed form: the legend says so (the kind comes from
    the mount registry); the sphere's stays the terms' closed-form bound."""
    from layout_opt.plots.optimize import starts_figure

    for name, kind in (("board-triaxial-8", "board bound (moment-arm relaxation over the outline)"),
                       ("sphere-constrained-10", "closed-form bound")):
        res = committed_result(name)
        assert res.problem.mounting.bound_kind(res.problem) == kind
        fig = _strict(starts_figure, res)
        texts = _legend_texts(fig)
        assert any(t.startswith(f"{kind} {res.bound:.6f}") for t in texts), texts
        assert ("closed-form" in " ".join(texts)) == (kind == "closed-form bound")


def _values_drawn(ax) -> list[float]:
    return [float(y) for c in ax.collections for y in np.asarray(c.get_offsets())[:, 1]]


def test_starts_without_a_feasible_value_are_never_drawn_as_values():
    from layout_opt.plots.optimize import starts_figure

    res = committed_result("sphere-constrained-10")
    st = list(res.starts)
    st[1] = dataclasses.replace(st[1], status="infeasible", objective=math.inf)
    st[2] = dataclasses.replace(st[2], status="solver_error", objective=math.inf)
    res = dataclasses.replace(res, starts=tuple(st))
    fig = _strict(starts_figure, res)
    main, strip = fig.axes[0], fig.axes[2]
    finite = sorted(s.objective for s in st if math.isfinite(s.objective))
    assert sorted(_values_drawn(main)) == pytest.approx(finite)  # old figure: infeasible drawn at the top value
    marks = [m for c in strip.collections for m in np.asarray(c.get_offsets())]
    assert len(marks) == 2


def test_weighted_objective_without_bound_fills_the_right_panel_without_warnings():
    from layout_opt.plots.optimize import starts_figure

    res = committed_result("paper-sphere-dual-12-model6")
    prob = dataclasses.replace(res.problem, objective=(("gdop", 1.0), ("w_gdop", 0.5)))
    starts = tuple(dataclasses.replace(s, objective=s.indices["gdop"] ** 2 + 0.5 * s.indices["w_gdop"] ** 2)
                   for s in res.starts)
    res = dataclasses.replace(res, problem=prob, starts=starts, best=min(starts, key=lambda s: s.objective), bound=None)
    fig = _strict(starts_figure, res)  # the old figure warned (empty legend) and left this panel empty
    right = fig.axes[1]
    assert right.collections and right.get_yscale() == "log"
    assert "best start" in right.get_ylabel()
    assert "gdop" in fig.axes[0].get_title() and "w_gdop" in fig.axes[0].get_title()


# -- redundancy, sweep, isolability --------------------------------------------------------------------------
def _redundancy_data(paths):
    out = []
    for path in paths:
        d = json.loads(path.read_text())
        if "failures" in d:
            out.append(d)
        else:
            out += [m for m in d.values() if isinstance(m, dict) and m.get("failures") and m.get("gdop") is not None]
    return out


def _check_redundancy_figures(data) -> None:
    from layout_opt.plots.redundancy import failure_figure, fdi_figure

    for d in data:
        fig = _strict(failure_figure, d)
        assert fig.axes[0].get_yscale() == "log"
        assert fig.axes[0].get_legend() is None and fig.legends  # the legend under the axes
        if "fdi" in d:
            fig = _strict(fdi_figure, d)
            assert all(ax.get_legend() is None for ax in fig.axes) and len(fig.legends) == 2
            # every bar below the top of its axes: nothing is hidden behind a legend inside the axes
            for ax in fig.axes:
                top = max(p.get_height() for p in ax.patches)
                assert top <= ax.get_ylim()[1]


def test_redundancy_figures_on_the_committed_figures_data():
    """The committed redundancy figures' data (paper-spherical-12, models 6 and 9, with FDI), and a failure
    table whose worst pattern reaches 9499 (a log scale keeps the small values readable)."""
    data = _redundancy_data(sorted((RESULTS / "redundancy").glob("paper-spherical-12-model*.json")))
    assert len(data) == 2 and all("fdi" in d for d in data)
    wide = json.loads((RESULTS / "redundancy" / "octa-triads-18.json").read_text())["6"]
    wide["failures"][8]["worst_gdop"] = 9499.0
    _check_redundancy_figures(data + [wide])


@pytest.mark.slow
def test_redundancy_figures_on_every_reference_layout():
    data = _redundancy_data(sorted((RESULTS / "redundancy").glob("*.json")))
    assert len(data) > 10
    _check_redundancy_figures(data)


def _sweep_result(certified=None, units=None):
    from layout_opt.sweep import SweepResult, SweepRow

    d = json.loads((RESULTS / "sweep" / "design-card" / "sweep.json").read_text())
    fields = {f.name for f in dataclasses.fields(SweepRow)}
    rows = tuple(SweepRow(**{k: v for k, v in r.items() if k in fields}) for r in d["rows"])
    if units is not None:
        rows = tuple(r for r in rows if r.units in units)
    if certified is not None:
        rows = tuple(dataclasses.replace(r, certified=certified) for r in rows)
    return SweepResult(name=d["name"], description=d["description"], rows=rows, workers=d["workers"],
                       executor=d["executor"], time_s=d["time_s"])


def _legend_texts(fig) -> list[str]:
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    return [t.get_text() for lg in legends for t in lg.get_texts()]


@pytest.mark.parametrize("certified", [None, False])
def test_sweep_figure_names_each_family_once(certified):
    from layout_opt.plots.sweep import gdop_vs_n_figure

    res = _sweep_result(certified=certified)
    texts = _legend_texts(_strict(gdop_vs_n_figure, res))
    for fam in {r.family for r in res.rows}:
        assert sum(t.startswith(f"{fam} (") for t in texts) == 1, texts
    assert any("22.5" in t for t in texts)


def test_sweep_figure_draws_only_the_bounds_of_the_families_shown():
    from layout_opt.plots.sweep import gdop_vs_n_figure

    texts = _legend_texts(_strict(gdop_vs_n_figure, _sweep_result(units={"single", "dual"})))
    assert any("sqrt(18/N)" in t for t in texts) and not any("22.5" in t for t in texts)
    texts = _legend_texts(_strict(gdop_vs_n_figure, _sweep_result(units={"triaxial"})))
    assert any("22.5" in t for t in texts) and not any("sqrt(18/N)" in t for t in texts)


def test_isolability_points_sit_at_their_n_on_or_above_the_bound():
    from layout_opt.isolability import IsolabilityRow
    from layout_opt.plots.redundancy import isolability_price_figure

    d = json.loads((RESULTS / "isolability" / "result.json").read_text())
    fields = {f.name for f in dataclasses.fields(IsolabilityRow)}
    nan = {"gdop": math.inf, "price": math.inf, "achieved_min_angle_deg": math.nan, "bound": math.nan}
    rows = [IsolabilityRow(**{k: (nan[k] if v is None and k in nan else v) for k, v in r.items() if k in fields})
            for r in d["rows"]]  # JSON writes inf / nan as null; angle_deg None = no constraint
    fig = _strict(isolability_price_figure, rows, model=d["model"], size=d["size"])
    ax = fig.axes[0]
    ns = {r.n for r in rows}
    pts = np.concatenate([np.asarray(c.get_offsets()) for c in ax.collections])
    assert len(pts) == sum(math.isfinite(r.gdop) for r in rows)
    assert set(pts[:, 0]) <= ns  # no horizontal offset
    assert np.all(pts[:, 1] >= np.sqrt(18 / pts[:, 0]) - 1e-9)  # each point on or above its bound
    assert "a = 35 mm" in ax.get_title()
