"""A layout in the view a designer uses: one flat view per kind of mount, labels that never collide.

The mount's :class:`~layout_opt.geometry.registry.MountDrawing` names the view:

* ``sphere``: the upper hemisphere seen from +z and the lower one seen from -z (orthographic, x to the right
  in both; the lower view has y pointing down), latitude circles every 30 deg, the 3-D view as an inset;
* ``box``: the box (cube, or a housing whose sites lie on their bounding box) unfolded as a net, every face
  seen from outside; a point on an edge or a corner is drawn on one of its faces (the least crowded);
* ``cylinder``: the lateral surface unrolled (arc length R phi to the right, z up), seen from outside;
* ``board``: every face of the board seen from outside, side by side, in board coordinates (a face seen from
  below is mirrored: y points down; a stack's boards side by side, a board's faces in one column when both
  boards have two): outline, keep-outs, holes, each part's footprint and the separation circles, all from the
  mount's :class:`~layout_opt.geometry.registry.BoardFace` data (no front or side views);
* anything else: orthographic top, front and side views of the parts and the mount's lines, with the 3-D
  view as an inset (the fallback for a mount without a view of its own).

In every view a part is a black dot; each sensing axis is an arrow of its in-view component (full length =
the unit axis), coloured by its rank among the sensors at that point (1st red, 2nd green, 3rd blue, the
order of the label), with a circled dot where the axis points towards the viewer and a circled cross where it
points away (|u . n| > 0.3). Sensors sharing a point, or points that coincide in the view, share one label
("A3/A4"); labels are placed by :func:`layout_opt.plots.labels.place_labels`. Lengths in millimetres.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from . import new_figure
from .labels import place_labels

__all__ = ["layout_view_figure", "group_names", "ARROW_COLOURS"]

ARROW_COLOURS = ("tab:red", "tab:green", "tab:blue", "tab:purple", "tab:orange", "tab:brown")
OUT_TOL = 0.3  # |u . n| above which the axis component towards / away from the viewer is marked
_GREY = "0.55"


@dataclass
class _Panel:
    """One flat panel: which sensors it shows, where, and their axes' in-view components."""

    ax: object
    idx: np.ndarray  # (k,) sensor indices
    xy: np.ndarray  # (k, 2) [mm] positions in the panel
    d: np.ndarray  # (k, 2) in-view components of the unit axes
    out: np.ndarray  # (k,) component towards the viewer
    ghosts: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # [mm] grey points of other panels
    sites: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # [mm] candidate sites
    fixed: list = field(default_factory=list)  # texts drawn in the panel that labels avoid
    keep_clear: list = field(default_factory=list)  # polygons (k, 2) [mm] (chip footprints) that labels avoid
    arrow_pt: float | None = None  # arrow shaft width [pt] (None: the default share of the axes width)
    leader_px: float = 18.0  # a label farther than this from its point gets a leader line
    label_pad_px: float = 2.0  # clearance around a label box


def group_names(names: list[str]) -> str:
    """One label for sensors at one point: ``A3/A4``; runs of three or more consecutive numbers
    of one prefix as ``A1-A3``."""
    parsed = [re.fullmatch(r"(.*?)(\d+)", n) for n in names]
    if len(names) < 3 or not all(parsed):
        return "/".join(names)
    pre = {m.group(1) for m in parsed}
    nums = [int(m.group(2)) for m in parsed]
    if len(pre) == 1 and nums == list(range(nums[0], nums[0] + len(nums))):
        return f"{names[0]}-{names[-1]}"
    return "/".join(names)


def _ranks(positions: np.ndarray, tol: float) -> np.ndarray:
    """Rank of each sensor among the sensors at its point (0 for the first), in sensor order."""
    ranks = np.zeros(len(positions), dtype=int)
    for i in range(len(positions)):
        ranks[i] = int(np.sum(np.max(np.abs(positions[:i] - positions[i]), axis=1) <= tol)) if i else 0
    return ranks


def _groups_2d(xy: np.ndarray, tol: float) -> list[list[int]]:
    """Indices (into xy) of points that coincide in the view, first-seen order."""
    groups: list[list[int]] = []
    for i, p in enumerate(xy):
        for g in groups:
            if np.max(np.abs(xy[g[0]] - p)) <= tol:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


def _frame_arrows(ax, origin, right: str, up: str, length: float) -> None:
    """A small body-frame indicator: which body axes point right and up in this panel."""
    kw = {"arrowstyle": "->", "lw": 0.9, "color": "0.3"}
    ox, oy = origin
    ax.annotate("", xy=(ox + length, oy), xytext=(ox, oy), arrowprops=kw, zorder=2)
    ax.annotate("", xy=(ox, oy + length), xytext=(ox, oy), arrowprops=kw, zorder=2)
    ax.text(ox + length * 1.08, oy, right, fontsize=7, color="0.3", va="center", ha="left")
    ax.text(ox, oy + length * 1.08, up, fontsize=7, color="0.3", va="bottom", ha="center")


MAX_PART_LABELS = 64  # parts (points) per panel labelled one by one; past it the panel says so


def _draw_parts(panel: _Panel, layout, ranks: np.ndarray, arrow_mm: float, scale_mm: float) -> None:
    """Points, axis arrows, towards/away marks and the non-colliding labels of one panel."""
    ax = panel.ax
    if len(panel.sites):
        ax.scatter(panel.sites[:, 0], panel.sites[:, 1], s=70, facecolors="none", edgecolors=_GREY,
                   linewidths=0.9, zorder=2)
    if len(panel.ghosts):
        ax.scatter(panel.ghosts[:, 0], panel.ghosts[:, 1], s=16, facecolors="none", edgecolors="0.65",
                   linewidths=0.8, zorder=2)
    tips = []
    if len(panel.idx):
        ax.scatter(panel.xy[:, 0], panel.xy[:, 1], s=16, color="k", zorder=4)
        cols = [ARROW_COLOURS[ranks[i] % len(ARROW_COLOURS)] for i in panel.idx]
        long = np.linalg.norm(panel.d, axis=1) > 0.05
        if long.any():
            dd = panel.d[long] * arrow_mm
            width = 0.0045
            if panel.arrow_pt is not None:  # a fixed shaft width in points, as a share of the axes width
                width = panel.arrow_pt / (72.0 * ax.get_position().width * ax.figure.get_figwidth())
            ax.quiver(panel.xy[long, 0], panel.xy[long, 1], dd[:, 0], dd[:, 1],
                      color=[c for c, k in zip(cols, long, strict=True) if k], angles="xy", scale_units="xy",
                      scale=1.0, width=width, headwidth=4.0, headlength=4.5, headaxislength=4.0, zorder=3)
            for p, v in zip(panel.xy[long], dd, strict=True):
                tips += [p + v, p + 0.5 * v, p + 0.75 * v, p + 0.25 * v]
        for inner, sel in ((".", panel.out > OUT_TOL), ("x", panel.out < -OUT_TOL)):  # circled dot / cross
            if sel.any():
                cc = [c for c, k in zip(cols, sel, strict=True) if k]
                ax.scatter(panel.xy[sel, 0], panel.xy[sel, 1], marker="o", s=95, facecolors="none", edgecolors=cc,
                           linewidths=1.3, zorder=5)
                ax.scatter(panel.xy[sel, 0], panel.xy[sel, 1], marker=inner, s=40 if inner == "x" else 60, color=cc,
                           linewidths=1.2, zorder=5)
        _cover(ax, np.concatenate([panel.xy, np.asarray(tips).reshape(-1, 2)]))
        groups = _groups_2d(panel.xy, 1e-6 * scale_mm)
        if len(groups) > MAX_PART_LABELS:  # past a few dozen parts a label per part is unreadable
            ax.text(0.01, 0.01, f"{len(groups)} parts: labels omitted (names in layout.csv)", transform=ax.transAxes,
                    fontsize=7, color="0.35", ha="left", va="bottom")
            return
        anchors = np.array([panel.xy[g[0]] for g in groups])
        texts = [group_names([layout.names[panel.idx[k]] for k in g]) for g in groups]
        obstacles = [np.asarray(tips).reshape(-1, 2), panel.ghosts, panel.sites]
        fixed = []
        if panel.fixed or panel.keep_clear:
            ax.apply_aspect()  # the final axes box, before measuring
            rend = ax.figure.canvas.get_renderer()
            for t in panel.fixed:
                bb = t.get_window_extent(rend)
                fixed.append([bb.x0, bb.y0, bb.x1, bb.y1])
            for q in panel.keep_clear:  # a footprint's box on screen
                px = ax.transData.transform(np.asarray(q, dtype=float).reshape(-1, 2))
                fixed.append([*px.min(axis=0), *px.max(axis=0)])
        place_labels(ax, anchors, texts, obstacles=np.concatenate(obstacles), fixed_boxes=fixed, fontsize=7.5,
                     leader_px=panel.leader_px, pad_px=panel.label_pad_px)


def _cover(ax, pts: np.ndarray, margin: float = 0.08) -> None:
    """Widen the axes limits (never narrow them) so that they hold ``pts`` (k, 2) with a margin."""
    if not len(pts):
        return
    for get, put, col in ((ax.get_xlim, ax.set_xlim, 0), (ax.get_ylim, ax.set_ylim, 1)):
        lo, hi = get()
        flip = lo > hi
        a, b = min(lo, hi), max(lo, hi)
        m = margin * (b - a)
        a2, b2 = min(a, float(pts[:, col].min()) - m), max(b, float(pts[:, col].max()) + m)
        if (a2, b2) != (a, b):
            put((b2, a2) if flip else (a2, b2))


def _in_view(axes: np.ndarray, right: np.ndarray, up: np.ndarray, towards: np.ndarray):
    """(in-view components (k, 2), component towards the viewer (k,)) of unit axes (k, 3) with per-row or
    shared bases."""
    r = np.broadcast_to(right, axes.shape)
    u = np.broadcast_to(up, axes.shape)
    t = np.broadcast_to(towards, axes.shape)
    return (np.column_stack([np.sum(axes * r, axis=1), np.sum(axes * u, axis=1)]), np.sum(axes * t, axis=1))


def _square(ax, half_w: float, half_h: float, cx: float = 0.0, cy: float = 0.0) -> None:
    ax.set_xlim(cx - half_w, cx + half_w)
    ax.set_ylim(cy - half_h, cy + half_h)
    ax.set_aspect("equal", adjustable="box")


# -- the 3-D view (inset, and the whole figure of old) ----------------------------------------------------
def draw_3d(ax, layout, drawing, *, arrow: float = 0.45, labels: bool = False) -> None:
    """The mount's grey lines and sites, the parts and their axis arrows on a 3-D axes [mm]."""
    a_mm = layout.size * 1e3
    for line in drawing.lines:
        ax.plot(*(1e3 * np.asarray(line).T), color=_GREY, linewidth=0.5)
    if len(drawing.points):
        p = 1e3 * np.asarray(drawing.points)
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=25, facecolors="none", edgecolors=_GREY, depthshade=False)
    pos = layout.positions * 1e3
    ax.scatter(pos[:, 0], pos[:, 1], pos[:, 2], color="k", s=10, depthshade=False)
    ranks = _ranks(layout.positions, 1e-9 * max(layout.size, 1e-12))
    d = layout.axes * a_mm * arrow
    ax.quiver(pos[:, 0], pos[:, 1], pos[:, 2], d[:, 0], d[:, 1], d[:, 2],
              color=[ARROW_COLOURS[r % len(ARROW_COLOURS)] for r in ranks], arrow_length_ratio=0.25, linewidth=1.0)
    ext = max(1e3 * drawing.extent, float(np.max(np.abs(pos))) if pos.size else 0.0) * 1.15
    for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setter(-ext, ext)
    ax.set_box_aspect((1, 1, 1))
    ax.tick_params(labelsize=6, pad=0)
    ax.set_xlabel("x", fontsize=7, labelpad=-8)
    ax.set_ylabel("y", fontsize=7, labelpad=-8)
    ax.set_zlabel("z", fontsize=7, labelpad=-8)
    ax.set_title("3-D view", fontsize=8)


# -- the views ----------------------------------------------------------------------------------------------
def _sphere_view(layout, drawing, fig, *, min_separation, keep_out, arrow):
    a = drawing.dims[0] * 1e3
    pos = layout.positions * 1e3
    tol = 1e-6 * a
    panels = []
    t = np.linspace(0, 2 * np.pi, 361)
    # both panels use body (x, y) as data coordinates; the lower one, seen from -z, has its y axis pointing down
    right, up = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    for k, (name, sz) in enumerate((("upper hemisphere (z >= 0), seen from +z", 1.0),
                                    ("lower hemisphere (z < 0), seen from -z (y down)", -1.0))):
        ax = fig.add_axes((0.03 + 0.345 * k, 0.1, 0.3, 0.74))
        towards = np.array([0.0, 0.0, sz])
        ax.add_patch(Circle((0, 0), a, fill=True, fc="0.97", ec="0.3", lw=1.0, zorder=0))
        for lat in (30, 60):
            ax.plot(a * math.sin(math.radians(lat)) * np.cos(t), a * math.sin(math.radians(lat)) * np.sin(t),
                    ":", color="0.7", lw=0.7, zorder=1)
        for lon in range(0, 180, 45):
            c, s = math.cos(math.radians(lon)), math.sin(math.radians(lon))
            ax.plot([-a * c, a * c], [-a * s, a * s], ":", color="0.7", lw=0.7, zorder=1)
        sel = pos[:, 2] >= -tol if sz > 0 else pos[:, 2] < -tol
        idx = np.flatnonzero(sel)
        xy = np.column_stack([pos[idx] @ right, pos[idx] @ up])
        d, out = _in_view(layout.axes[idx], right, up, towards)
        ghosts = np.zeros((0, 2))
        if sz < 0:  # the rim (equator) points drawn in the upper view, as grey rings here
            rim = np.abs(pos[:, 2]) <= tol
            ghosts = np.column_stack([pos[rim] @ right, pos[rim] @ up])
        for direction, beta in keep_out:  # the cone's boundary circle, visible part
            dv = np.asarray(direction, dtype=float)
            dv = dv / np.linalg.norm(dv)
            e1 = np.cross(dv, [1.0, 0, 0] if abs(dv[0]) < 0.9 else [0, 1.0, 0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(dv, e1)
            b = math.radians(beta)
            ring = a * (math.cos(b) * dv + math.sin(b) * (np.outer(np.cos(t), e1) + np.outer(np.sin(t), e2)))
            vis = ring[:, 2] * sz >= 0
            rx, ry = ring @ right, ring @ up
            rx[~vis] = np.nan
            ax.plot(rx, ry, "--", color="tab:red", lw=1.0, zorder=2)
            if vis.all():  # the whole cap is on this hemisphere: shade it
                ax.fill(rx, ry, color="tab:red", alpha=0.08, zorder=1)
        if min_separation:
            _sphere_separation_circles(ax, pos[idx], a, min_separation * 1e3, right, up, sz)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("x [mm]", fontsize=8)
        ax.set_ylabel("y [mm]", fontsize=8)
        ax.tick_params(labelsize=7)
        _square(ax, (1.12 + arrow) * a, (1.12 + arrow) * a)  # an arrow at the rim stays inside
        if sz < 0:
            ax.invert_yaxis()  # seen from below: y points down
        panels.append(_Panel(ax=ax, idx=idx, xy=xy, d=d, out=out, ghosts=ghosts))
    inset = fig.add_axes((0.69, 0.2, 0.3, 0.62), projection="3d")
    draw_3d(inset, layout, drawing, arrow=arrow)
    return panels, a, a


def _sphere_separation_circles(ax, pos, a, d, right, up, sz) -> None:
    """Circles on the sphere at chord distance d / 2 around each point (visible half only)."""
    t = np.linspace(0, 2 * np.pi, 90)
    psi = 2 * math.asin(min(1.0, d / (4 * a)))
    for p in pos:
        n = p / np.linalg.norm(p)
        e1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        ring = a * (math.cos(psi) * n + math.sin(psi) * (np.outer(np.cos(t), e1) + np.outer(np.sin(t), e2)))
        rx, ry = ring @ right, ring @ up
        rx[ring[:, 2] * sz < 0] = np.nan
        ax.plot(rx, ry, "-", color="tab:olive", lw=0.6, alpha=0.8, zorder=1)


_BOX_FACES = (  # name, normal axis and sign, right, up, (column, row) in the net (row 0: the side strip)
    ("-y", 1, -1, np.array([1.0, 0, 0]), np.array([0, 0, 1.0])),
    ("+x", 0, 1, np.array([0, 1.0, 0]), np.array([0, 0, 1.0])),
    ("+y", 1, 1, np.array([-1.0, 0, 0]), np.array([0, 0, 1.0])),
    ("-x", 0, -1, np.array([0, -1.0, 0]), np.array([0, 0, 1.0])),
    ("+z", 2, 1, np.array([0, 1.0, 0]), np.array([-1.0, 0, 0])),
    ("-z", 2, -1, np.array([0, 1.0, 0]), np.array([1.0, 0, 0])),
)


def _box_faces(h):
    """Each face of the net: (name, normal (3,), right, up, lower-left offset (2,), width, height) [mm].

    The four sides -y, +x, +y, -x form a strip (each seen from outside, z up); +z sits above +x and -z
    below it, so every shared edge of the net is an edge of the box."""
    hx, hy, hz = h
    off = {"-y": (0.0, 0.0), "+x": (2 * hx, 0.0), "+y": (2 * hx + 2 * hy, 0.0), "-x": (4 * hx + 2 * hy, 0.0),
           "+z": (2 * hx, 2 * hz), "-z": (2 * hx, -2 * hx)}
    out = []
    for name, k, s, right, up in _BOX_FACES:
        n = np.zeros(3)
        n[k] = s
        w = 2 * float(np.abs(right) @ h)
        hh = 2 * float(np.abs(up) @ h)
        out.append((name, n, right, up, np.array(off[name]), w, hh))
    return out


def _assign_box_faces(pts: np.ndarray, h: np.ndarray, faces, tol: float) -> list[int]:
    """The face of each point (N, 3) [mm] relative to the centre: among the faces it lies on, the one with
    the fewest points so far (edges and corners belong to several)."""
    count = [0] * len(faces)
    out = []
    for p in pts:
        on = [i for i, f in enumerate(faces) if abs(p @ f[1] - float(np.abs(f[1]) @ h)) <= tol]
        if not on:  # not on the box surface: the face of its largest relative coordinate
            k = int(np.argmax(np.abs(p) / h))
            on = [i for i, f in enumerate(faces) if f[1][k] == math.copysign(1.0, p[k])]
        best = min(on, key=lambda i: (count[i], i))
        count[best] += 1
        out.append(best)
    return out


def _box_view(layout, drawing, fig, *, min_separation, keep_out, arrow):
    h = np.array(drawing.dims, dtype=float) * 1e3
    c = np.array(drawing.centre, dtype=float) * 1e3
    faces = _box_faces(h)
    pos = layout.positions * 1e3 - c
    tol = 1e-6 * float(np.max(h))
    sites = (np.asarray(drawing.points, dtype=float).reshape(-1, 3) * 1e3 - c) if len(drawing.points) else np.zeros(
        (0, 3))
    # one face per distinct point: parts first, then the free sites
    distinct: list[np.ndarray] = []
    key = []
    for p in list(pos) + list(sites):
        for j, q in enumerate(distinct):
            if np.max(np.abs(q - p)) <= tol:
                key.append(j)
                break
        else:
            key.append(len(distinct))
            distinct.append(p)
    face_of = _assign_box_faces(np.array(distinct), h, faces, tol) if distinct else []
    hx, hy, hz = h
    width, top, bottom = 4 * hx + 4 * hy, 2 * hz + 2 * hx, -2 * hx
    ax = fig.add_axes((0.04, 0.1, 0.92, 0.78))
    xy = np.zeros((len(pos), 2))
    site_xy = []
    for fi, (name, _n, right, up, off, w, hh) in enumerate(faces):
        ax.add_patch(Polygon([off, off + [w, 0], off + [w, hh], off + [0, hh]], closed=True, fc="0.97", ec="0.3",
                             lw=1.0, zorder=0))
        ax.text(off[0] + w / 2, off[1] + 0.78 * hh, f"{name} face\n(right {_axis_name(right)}, up {_axis_name(up)})",
                fontsize=7, color="0.6", ha="center", va="center", zorder=1, linespacing=1.3)
        for i, p in enumerate(pos):
            if face_of[key[i]] == fi:
                xy[i] = off + np.array([p @ right + float(np.abs(right) @ h), p @ up + float(np.abs(up) @ h)])
        for j, p in enumerate(sites):
            if face_of[key[len(pos) + j]] == fi:
                site_xy.append(off + np.array([p @ right + float(np.abs(right) @ h), p @ up + float(np.abs(up) @ h)]))
    face_idx = [face_of[key[i]] for i in range(len(pos))]
    rights = np.array([faces[f][2] for f in face_idx]).reshape(-1, 3)
    ups = np.array([faces[f][3] for f in face_idx]).reshape(-1, 3)
    normals = np.array([faces[f][1] for f in face_idx]).reshape(-1, 3)
    d, out = _in_view(layout.axes, rights, ups, normals) if len(pos) else (np.zeros((0, 2)), np.zeros(0))
    if min_separation:
        for p in xy:
            ax.add_patch(Circle(tuple(p), 0.5e3 * min_separation, fill=False, ec="tab:olive", lw=0.6, zorder=1))
    m = 0.12 * max(width, top - bottom)
    ax.set_xlim(-m, width + m)
    ax.set_ylim(bottom - m, top + m)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("net coordinates [mm] (each face seen from outside)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title("the box unfolded: sides -y, +x, +y, -x (z up), +z above and -z below the +x face", fontsize=9)
    fixed = [t for t in ax.texts]
    panel = _Panel(ax=ax, idx=np.arange(len(pos)), xy=xy, d=d, out=out,
                   sites=np.array(site_xy).reshape(-1, 2), fixed=fixed)
    return [panel], float(np.max(h)), float(np.min(h))


def _axis_name(v: np.ndarray) -> str:
    k = int(np.argmax(np.abs(v)))
    return ("+" if v[k] > 0 else "-") + "xyz"[k]


def _cylinder_view(layout, drawing, fig, *, min_separation, keep_out, arrow):
    r_mm, h_mm = drawing.dims[0] * 1e3, drawing.dims[1] * 1e3
    pos = layout.positions * 1e3
    phi = np.arctan2(pos[:, 1], pos[:, 0])
    xy = np.column_stack([r_mm * phi, pos[:, 2]])
    e_phi = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros_like(phi)])
    e_r = np.column_stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)])
    d, out = _in_view(layout.axes, e_phi, np.array([0.0, 0.0, 1.0]), e_r)
    ax = fig.add_axes((0.05, 0.16, 0.66, 0.6))
    w = math.pi * r_mm
    ax.add_patch(Polygon([(-w, -h_mm / 2), (w, -h_mm / 2), (w, h_mm / 2), (-w, h_mm / 2)], closed=True,
                         fc="0.97", ec="0.3", lw=1.0, zorder=0))
    for deg in range(-135, 180, 45):
        ax.plot([r_mm * math.radians(deg)] * 2, [-h_mm / 2, h_mm / 2], ":", color="0.7", lw=0.7, zorder=1)
    if min_separation:
        for p in xy:
            ax.add_patch(Circle(tuple(p), 0.5e3 * min_separation, fill=False, ec="tab:olive", lw=0.6, zorder=1))
    m = max(0.3 * h_mm, 0.08 * w)
    ax.set_xlim(-w - 0.1 * w, w + 0.1 * w)
    ax.set_ylim(-h_mm / 2 - m, h_mm / 2 + m)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("arc length R phi [mm] (phi = atan2(y, x); seen from outside)", fontsize=8)
    ax.set_ylabel("z [mm]", fontsize=8)
    ax.tick_params(labelsize=7)
    sec = ax.secondary_xaxis("top", functions=(lambda s: np.degrees(s / r_mm), lambda g: np.radians(g) * r_mm))
    sec.set_xticks(range(-180, 181, 45))
    sec.tick_params(labelsize=7)
    sec.set_xlabel("phi [deg]", fontsize=8)
    ax.set_title("the lateral surface unrolled", fontsize=9, pad=24)
    inset = fig.add_axes((0.74, 0.2, 0.25, 0.6), projection="3d")
    draw_3d(inset, layout, drawing, arrow=arrow)
    return [_Panel(ax=ax, idx=np.arange(len(pos)), xy=xy, d=d, out=out)], r_mm, min(r_mm, h_mm / 2)


def _signed_axis(e: np.ndarray) -> tuple[int, float]:
    """(index, sign) of the board axis a unit in-plane direction runs along."""
    k = int(np.argmax(np.abs(e)))
    return k, (1.0 if e[k] > 0 else -1.0)


def _board_grid(faces) -> list[tuple[int, int]]:
    """(row, column) of each face's panel: the boards side by side (one column group per board), a board's
    faces side by side, or with two boards of two faces each one column per board (top faces above)."""
    boards = sorted({f.board for f in faces})
    per = [sum(1 for f in faces if f.board == b) for b in boards]
    if len(boards) > 1 and max(per) > 1:
        out, seen = [], {b: 0 for b in boards}
        for f in faces:
            out.append((seen[f.board], boards.index(f.board)))
            seen[f.board] += 1
        return out
    return [(0, j) for j in range(len(faces))]


def _board_geometry(faces) -> tuple[np.ndarray, np.ndarray, float]:
    """(lower-left, upper-right, margin) [mm] of the board's data box: the outline's box (every face's, in
    board coordinates) with a margin that holds the labels and the frame indicator."""
    pts = []
    for f in faces:
        k1, s1 = _signed_axis(f.e1)
        k2, s2 = _signed_axis(f.e2)
        pts.append(1e3 * np.asarray(f.outline, dtype=float) * [s1, s2])
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    return lo, hi, 0.16 * float(np.max(hi - lo))


def _board_view(layout, drawing, fig, *, min_separation, keep_out, arrow):
    """Every face of the board seen from outside, in board coordinates [mm] (a face seen from below keeps x to
    the right and has y pointing down: its y axis is inverted, the drawing mirrored); outline, keep-outs (hatched),
    each part's footprint as the mount gives it (:class:`~layout_opt.geometry.registry.BoardChip`), separation
    circles; the axes and labels are drawn by :func:`_draw_parts`."""
    faces = drawing.faces
    pos = layout.positions
    # which face each sensor is on: the mount's chips where it gives them, else the nearest face plane
    face_of = np.full(len(pos), -1)
    for j, face in enumerate(faces):
        for chip in face.chips:
            face_of[list(chip.sensors)] = j
    if np.any(face_of < 0):
        dist = np.column_stack([f.plane_distance(pos) for f in faces])
        face_of = np.where(face_of < 0, np.argmin(dist, axis=1), face_of)
    grid = _board_grid(faces)
    rows, cols = max(r for r, _ in grid) + 1, max(c for _, c in grid) + 1
    lo, hi, m = _board_geometry(faces)
    w_mm, h_mm = float(hi[0] - lo[0]) + 2 * m, float(hi[1] - lo[1]) + 2 * m
    pw = {1: 7.6, 2: 6.0}.get(cols, 4.8)  # panel width [in]
    ph = pw * h_mm / w_mm
    top_in, bottom_in, gap_w, gap_h = (1.1 if drawing.caption else 0.9), 1.0, 0.7, 0.75
    fw, fh = cols * pw + (cols - 1) * gap_w + 0.9, rows * ph + (rows - 1) * gap_h + top_in + bottom_in
    fig.set_size_inches(fw, fh)
    chips_all = [c for f in faces for c in f.chips if len(c.outline)]
    if chips_all:  # arrows at chip scale: 0.85 of the nearest chip centre, at least a chip length, at most
        # 1.6 chip lengths or 16 % of the board's short side
        chip_mm = 1e3 * max(float(np.max(np.ptp(c.outline, axis=0))) for c in chips_all)
        nn = math.inf
        for f in faces:
            cc = 1e3 * np.array([c.centre for c in f.chips]).reshape(-1, 2)
            if len(cc) > 1:
                dist = np.linalg.norm(cc[:, None] - cc[None], axis=2) + np.diag(np.full(len(cc), np.inf))
                nn = min(nn, float(dist.min()))
        arrow_mm = float(np.clip(0.85 * nn, chip_mm, max(1.6 * chip_mm, 0.16 * float(np.min(hi - lo)))))
    else:
        arrow_mm = arrow * min(layout.size * 1e3, float(np.min(hi - lo)) / 2)
    panels = []
    for j, face in enumerate(faces):
        r, c = grid[j]
        x0 = (0.6 + c * (pw + gap_w)) / fw
        y0 = (bottom_in + (rows - 1 - r) * (ph + gap_h)) / fh
        ax = fig.add_axes((x0, y0, pw / fw, ph / fh))
        k1, s1 = _signed_axis(face.e1)
        k2, s2 = _signed_axis(face.e2)
        sign = np.array([s1, s2])  # face (e1, e2) -> board coordinates; an axis with sign -1 is inverted
        outline = 1e3 * np.asarray(face.outline, dtype=float) * sign
        ax.add_patch(Polygon(outline, closed=True, fc="#eef5ea", ec="0.25", lw=1.2, zorder=0, gid="board-outline"))
        keep_clear = []
        feature_labels = []
        for feat in face.features:
            poly = 1e3 * np.asarray(feat.polygon, dtype=float) * sign
            style = ({"fc": "white", "ec": "0.3", "lw": 0.9} if feat.kind == "hole" else
                     {"fc": (0.84, 0.15, 0.16, 0.14), "ec": "tab:red", "lw": 0.9, "hatch": "////"})
            if feat.circle is not None:
                cx, cy, rad = feat.circle
                ctr = 1e3 * np.array([cx, cy]) * sign
                ax.add_patch(Circle(tuple(ctr), 1e3 * rad, zorder=1, gid=f"board-{feat.kind}", **style))
            else:
                ax.add_patch(Polygon(poly, closed=True, zorder=1, gid=f"board-{feat.kind}", **style))
            keep_clear.append(poly)  # labels keep off the keep-outs where they can
            if feat.label:
                feature_labels.append((poly.mean(axis=0) if feat.circle is None else ctr, feat.label, poly))
        idx = np.flatnonzero(face_of == j)
        xy = 1e3 * face.coordinates(pos[idx]) * sign
        d, out = _in_view(layout.axes[idx], face.e1, face.e2, np.cross(face.e1, face.e2))
        d = d * sign
        for chip in face.chips:
            if len(chip.outline):
                q = 1e3 * np.asarray(chip.outline, dtype=float) * sign
                ax.add_patch(Polygon(q, closed=True, fc="0.82", ec="0.3", lw=0.7, zorder=2, gid="board-chip"))
                keep_clear.append(q)
        if min_separation:
            for p in xy[_first_of_points(xy)]:
                ax.add_patch(Circle(tuple(p), 0.5e3 * min_separation, fill=False, ec="tab:olive", lw=0.6, ls="--",
                                    zorder=1, gid="min-separation"))
        ax.set_xlim(lo[0] - m, hi[0] + m)
        ax.set_ylim(lo[1] - m, hi[1] + m)
        if s1 < 0:
            ax.invert_xaxis()
        if s2 < 0:
            ax.invert_yaxis()
        ax.set_aspect("equal", adjustable="box")
        _board_frame(ax, lo, hi, m, "xyz"[k1], "xyz"[k2], s1 < 0, s2 < 0)
        nparts = len(face.chips) if face.chips else len(_first_of_points(xy))
        ax.set_title(f"{face.name}\n{nparts} parts, {len(idx)} sensors", fontsize=9)
        ax.set_xlabel(f"{'xyz'[k1]} [mm]" + (" (pointing left)" if s1 < 0 else ""), fontsize=8)
        ax.set_ylabel(f"{'xyz'[k2]} [mm]" + (" (pointing down)" if s2 < 0 else ""), fontsize=8)
        ax.tick_params(labelsize=7)
        fixed = list(ax.texts)
        if feature_labels:
            anchors = np.array([f[0] for f in feature_labels])
            arts = place_labels(ax, anchors, [f[1] for f in feature_labels], obstacles=np.concatenate(
                [xy.reshape(-1, 2)] + [q for q in keep_clear]) if len(xy) or keep_clear else None,
                fontsize=6.5, colors=["tab:red"] * len(anchors), point_px=3.0, leader_px=4.0)
            for t in arts:
                t.set_gid("board-feature-label")
            fixed += arts
        panels.append(_Panel(ax=ax, idx=idx, xy=xy, d=d, out=out, fixed=fixed, keep_clear=keep_clear, arrow_pt=1.1,
                             leader_px=4.0 if face.chips else 18.0, label_pad_px=3.5))
    half = arrow_mm / arrow
    return panels, 1e3 * float(np.max(np.abs(np.concatenate([np.asarray(f.outline) for f in faces])))), half


def _first_of_points(xy: np.ndarray) -> np.ndarray:
    """Indices of the first of each group of coincident points (k, 2)."""
    return np.array([g[0] for g in _groups_2d(xy, 1e-6 * max(1.0, float(np.max(np.abs(xy))) if len(xy) else 1.0))],
                    dtype=int)


def _board_frame(ax, lo, hi, m, right: str, up: str, flip_x: bool, flip_y: bool) -> None:
    """The board-frame indicator in the lower-left corner of the panel as seen: arrows along +right and +up
    in board coordinates (on an inverted axis the arrow points left / down)."""
    length = 0.45 * m
    ox = hi[0] + 0.55 * m if flip_x else lo[0] - 0.55 * m
    oy = hi[1] + 0.55 * m if flip_y else lo[1] - 0.55 * m
    dx, dy = length, length
    kw = {"arrowstyle": "->", "lw": 0.9, "color": "0.3"}
    ax.annotate("", xy=(ox + dx, oy), xytext=(ox, oy), arrowprops=kw, zorder=2)
    ax.annotate("", xy=(ox, oy + dy), xytext=(ox, oy), arrowprops=kw, zorder=2)
    ax.text(ox + dx * 1.12, oy, f"+{right}", fontsize=7, color="0.3", va="center",
            ha="right" if flip_x else "left")
    ax.text(ox, oy + dy * 1.12, f"+{up}", fontsize=7, color="0.3", ha="center", va="top" if flip_y else "bottom")


_ORTHO = (  # name, right, up, towards the viewer
    ("top view, from +z", np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0])),
    ("front view, from -y", np.array([1.0, 0, 0]), np.array([0, 0, 1.0]), np.array([0, -1.0, 0])),
    ("side view, from +x", np.array([0, 1.0, 0]), np.array([0, 0, 1.0]), np.array([1.0, 0, 0])),
)


def _ortho_view(layout, drawing, fig, *, min_separation, keep_out, arrow):
    pos = layout.positions * 1e3
    ext = max(1e3 * drawing.extent, float(np.max(np.abs(pos))) if pos.size else 0.0)
    sites = 1e3 * np.asarray(drawing.points, dtype=float).reshape(-1, 3)
    panels = []
    boxes = ((0.06, 0.53, 0.4, 0.37), (0.06, 0.1, 0.4, 0.37), (0.55, 0.1, 0.4, 0.37))
    for (name, right, up, towards), box in zip(_ORTHO, boxes, strict=True):
        ax = fig.add_axes(box)
        for line in drawing.lines:
            q = 1e3 * np.asarray(line)
            ax.plot(q @ right, q @ up, color=_GREY, lw=0.7, zorder=0)
        xy = np.column_stack([pos @ right, pos @ up])
        d, out = _in_view(layout.axes, right, up, towards)
        if min_separation:
            for p in xy:
                ax.add_patch(Circle(tuple(p), 0.5e3 * min_separation, fill=False, ec="tab:olive", lw=0.6, zorder=1))
        _square(ax, 1.35 * ext, 1.35 * ext)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel(f"{_axis_name(right)} [mm]", fontsize=8)
        ax.set_ylabel(f"{_axis_name(up)} [mm]", fontsize=8)
        ax.tick_params(labelsize=7)
        used = np.array([not np.any(np.max(np.abs(pos - s), axis=1) <= 1e-6 * ext) for s in sites], dtype=bool)
        sxy = np.column_stack([sites @ right, sites @ up])[used] if len(sites) else np.zeros((0, 2))
        panels.append(_Panel(ax=ax, idx=np.arange(len(pos)), xy=xy, d=d, out=out, sites=sxy))
    inset = fig.add_axes((0.55, 0.52, 0.4, 0.4), projection="3d")
    draw_3d(inset, layout, drawing, arrow=arrow)
    return panels, ext, ext


_VIEWS = {"sphere": (_sphere_view, (13.0, 5.6)), "box": (_box_view, (11.0, 7.6)),
          "cylinder": (_cylinder_view, (13.0, 5.0)), "board": (_board_view, None), "": (_ortho_view, (10.0, 9.5))}


def layout_view_figure(layout, drawing, *, title: str = "", arrow: float = 0.45, min_separation: float | None = None,
                       keep_out=()) -> Figure:
    """The layout on its mount in the mount's view (module docstring).

    Parameters
    ----------
    layout : Layout
        Positions (N, 3) [m], unit axes (N, 3), names.
    drawing : MountDrawing
        The mount's drawing (its ``view`` selects the figure; an unknown view gets the orthographic views).
    title : str
        First title line; the second states the normalising length a (``drawing.normalisation``).
    arrow : float
        Length of a unit axis arrow, as a fraction of a.
    min_separation : float, optional
        [m]: circles of radius min_separation / 2 around each part (overlapping circles = violated).
    keep_out : sequence of (direction (3,), angle_deg)
        Keep-out cones about the origin, drawn on the sphere.
    """
    view = drawing.view if drawing.view in _VIEWS else ""
    if view == "board" and not drawing.faces:
        view = ""
    build, size = _VIEWS[view]
    if view == "board":
        size = (8.0, 6.0)  # the board view sets the figure's size from its panels
    fig = new_figure(*size)
    panels, scale, length = build(layout, drawing, fig, min_separation=min_separation, keep_out=tuple(keep_out),
                                  arrow=arrow)
    ranks = _ranks(layout.positions, 1e-9 * max(layout.size, 1e-12))
    a_mm = layout.size * 1e3
    for p in panels:
        _draw_parts(p, layout, ranks, arrow * min(a_mm, length), scale)
    _legend(fig, layout, ranks, panels, min_separation=min_separation, keep_out=keep_out, drawing=drawing,
            view=view)
    norm = drawing.normalisation or f"a = {a_mm:g} mm"
    first = title or f"{layout.name}: N = {layout.n}"
    caption = f"\n{drawing.caption}" if drawing.caption else ""
    fig.suptitle(f"{first}\n{norm}; indices normalised by a; lengths in mm{caption}", fontsize=10, y=0.99)
    return fig


def _legend(fig, layout, ranks, panels, *, min_separation, keep_out, drawing, view) -> None:
    """One legend under the panels: only what the figure shows."""
    items = [(Line2D([], [], ls="", marker="o", color="k", ms=4), "part (mounting point)")]
    nrank = int(ranks.max()) + 1 if len(ranks) else 1
    for r in range(nrank):
        which = ("1st", "2nd", "3rd")[r] if r < 3 else f"{r + 1}th"
        items.append((Line2D([], [], color=ARROW_COLOURS[r % len(ARROW_COLOURS)], lw=1.6),
                      (f"axis of the {which} sensor of a {'part' if view == 'board' else 'label'}" if nrank > 1
                       else "sensing axis (in-view part)")))
    outs = np.concatenate([p.out for p in panels]) if panels else np.zeros(0)
    ring = {"ls": "", "marker": "o", "mfc": "none", "mec": "k", "mew": 1.3, "ms": 9}
    if np.any(outs > OUT_TOL):
        items.append(((Line2D([], [], **ring), Line2D([], [], ls="", marker=".", color="k", ms=7)),
                      f"axis towards the viewer (|u.n| > {OUT_TOL:g})"))
    if np.any(outs < -OUT_TOL):
        items.append(((Line2D([], [], **ring), Line2D([], [], ls="", marker="x", color="k", mew=1.2, ms=5)),
                      "axis away from the viewer"))
    if any(len(p.sites) for p in panels):
        items.append((Line2D([], [], ls="", marker="o", mfc="none", mec=_GREY, ms=8), "free candidate site"))
    if any(len(p.ghosts) for p in panels):
        items.append((Line2D([], [], ls="", marker="o", mfc="none", mec="0.65", ms=5),
                      "on the equator (drawn in the upper view)"))
    if min_separation:
        items.append((Line2D([], [], color="tab:olive", lw=0.8),
                      f"radius min_separation / 2 = {0.5e3 * min_separation:g} mm (overlap = violated)"))
    if keep_out and view == "sphere":
        items.append((Line2D([], [], color="tab:red", ls="--", lw=1.0), "keep-out cone boundary"))
    if view == "board":
        feats = {f.kind for face in drawing.faces for f in face.features}
        if "keep_out" in feats:
            items.append((Patch(fc=(0.84, 0.15, 0.16, 0.14), hatch="////", ec="tab:red"),
                          "keep-out (as in the problem file)"))
        if "hole" in feats:
            items.append((Patch(fc="white", ec="0.3"), "hole"))
        chips = [c for face in drawing.faces for c in face.chips if len(c.outline)]
        if chips:
            fp = next(f.footprint for f in drawing.faces if f.footprint is not None)
            items.append((Patch(fc="0.82", ec="0.3"), f"part footprint {1e3 * fp[0]:g} x {1e3 * fp[1]:g} mm, "
                                                     "turned by its orientation"))
        elif any(face.footprint is not None for face in drawing.faces):
            items.append((Patch(fc="0.8", ec="0.35"), "chip footprint"))
    fig.legend([h for h, _ in items], [lab for _, lab in items], loc="upper center", bbox_to_anchor=(0.5, 0.05),
               ncol=min(4, len(items)), fontsize=8, frameon=False)
