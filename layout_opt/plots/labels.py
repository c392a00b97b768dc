"""Label placement: each label beside its point, no two labels overlapping, no label over a point.

A greedy search in display space (pixels of the figure's Agg renderer): the text extent of every label is
measured first; labels are then placed most crowded first, each at the first candidate position around
its anchor (rings of growing radius, 16 directions each, up-right preferred) whose padded box overlaps no
placed label, no obstacle (points, arrow samples, fixed texts) and stays inside the axes. Where no such
candidate exists within the rings, the free candidate that stays inside the axes but may touch an
obstacle is taken, and a thin leader line joins a label placed far from its point.

The axes must have their final limits and aspect before :func:`place_labels` is called (labels are
offsets in points from their anchors, so they keep their places at any dpi).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.text import Text

__all__ = ["LABEL_GID", "place_labels", "label_boxes", "overlapping_pairs", "boxes_over_points"]

LABEL_GID = "part-label"  # the gid of every label artist (the tests find them by it)


def _renderer(fig):
    return fig.canvas.get_renderer()


def _overlap(box: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Overlap areas [px^2] of one box (x0, y0, x1, y1) with each of ``boxes`` (K, 4)."""
    if len(boxes) == 0:
        return np.zeros(0)
    w = np.minimum(box[2], boxes[:, 2]) - np.maximum(box[0], boxes[:, 0])
    h = np.minimum(box[3], boxes[:, 3]) - np.maximum(box[1], boxes[:, 1])
    return np.clip(w, 0, None) * np.clip(h, 0, None)


def place_labels(ax, anchors, texts: Sequence[str], *, obstacles=None, fixed_boxes=None, fontsize: float = 7.0,
                 colors=None, pad_px: float = 2.0, point_px: float = 6.0, rings: int = 10,
                 leader_px: float = 18.0) -> list:
    """Annotate ``texts`` beside ``anchors`` without overlaps; returns the annotation artists.

    Parameters
    ----------
    ax : matplotlib Axes
        With its final limits and aspect.
    anchors : array_like, shape (K, 2)
        Label anchors in data coordinates (one label per anchor; group coincident points beforehand).
    texts : sequence of str, length K
    obstacles : array_like, shape (M, 2), optional
        Further points in data coordinates that no label may cover (arrow tips, other markers).
    fixed_boxes : array_like, shape (F, 4), optional
        Display boxes (x0, y0, x1, y1) [px] of texts already drawn that labels avoid.
    fontsize : float
        [pt].
    colors : sequence of colour, optional
        One per label (default black).
    pad_px, point_px : float
        Clearance around a label box and half-size of a point's box [px].
    rings : int
        Candidate rings around each anchor.
    leader_px : float
        A label further than this from its anchor gets a leader line.
    """
    fig = ax.figure
    anchors = np.asarray(anchors, dtype=float).reshape(-1, 2)
    if len(anchors) != len(texts):
        raise ValueError(f"{len(anchors)} anchors for {len(texts)} labels")
    if len(anchors) == 0:
        return []
    ax.apply_aspect()
    rend = _renderer(fig)
    to_px = ax.transData.transform
    p_anchor = to_px(anchors)
    obst = [p_anchor]
    if obstacles is not None and len(obstacles):
        obst.append(to_px(np.asarray(obstacles, dtype=float).reshape(-1, 2)))
    obst_pts = np.concatenate(obst)
    obst_boxes = np.column_stack([obst_pts - point_px, obst_pts + point_px])
    if fixed_boxes is not None and len(fixed_boxes):
        obst_boxes = np.concatenate([obst_boxes, np.asarray(fixed_boxes, dtype=float).reshape(-1, 4)])
    frame = ax.get_window_extent(rend)
    fx0, fy0, fx1, fy1 = frame.x0, frame.y0, frame.x1, frame.y1

    sizes = []
    for s in texts:  # measured with the renderer the figure is saved with (Agg)
        t = ax.text(0.0, 0.0, s, fontsize=fontsize, ha="center", va="center")
        bb = t.get_window_extent(rend)
        t.remove()
        sizes.append((bb.width, bb.height))
    sizes = np.array(sizes)

    # most crowded first: the number of other anchors within 60 px
    d = np.linalg.norm(p_anchor[:, None, :] - p_anchor[None, :, :], axis=2)
    order = np.argsort(-(d < 60).sum(axis=1), kind="stable")
    angles = np.radians(np.array([45, 135, 315, 225, 90, 270, 0, 180, 22.5, 67.5, 112.5, 157.5, 202.5,
                                  247.5, 292.5, 337.5]))
    placed = np.zeros((0, 4))
    centres = np.zeros((len(texts), 2))
    for k in order:
        w, h = sizes[k]
        best = None
        fallback = None
        for ring in range(rings):
            r = point_px + pad_px + 1.0 + ring * max(4.0, 0.6 * h)
            for a in angles:
                c = p_anchor[k] + np.array([math.cos(a) * (w / 2 + r), math.sin(a) * (h / 2 + r)])
                box = np.array([c[0] - w / 2 - pad_px, c[1] - h / 2 - pad_px, c[0] + w / 2 + pad_px,
                                c[1] + h / 2 + pad_px])
                inside = box[0] >= fx0 and box[1] >= fy0 and box[2] <= fx1 and box[3] <= fy1
                if not inside or _overlap(box, placed).sum() > 0:
                    continue
                hit = _overlap(box, obst_boxes).sum()
                if hit == 0:
                    best = (c, box)
                    break
                if fallback is None or hit < fallback[0]:
                    fallback = (hit, c, box)
            if best is not None:
                break
        if best is None and fallback is not None:
            best = fallback[1:]
        if best is None:  # crowded beyond the rings: go further out, inside the axes, until free of labels
            for ring in range(rings, 20 * rings):
                r = point_px + pad_px + 1.0 + ring * max(4.0, 0.6 * h)
                for a in angles:
                    c = p_anchor[k] + np.array([math.cos(a) * (w / 2 + r), math.sin(a) * (h / 2 + r)])
                    box = np.array([c[0] - w / 2 - pad_px, c[1] - h / 2 - pad_px, c[0] + w / 2 + pad_px,
                                    c[1] + h / 2 + pad_px])
                    if (box[0] >= fx0 and box[1] >= fy0 and box[2] <= fx1 and box[3] <= fy1
                            and _overlap(box, placed).sum() == 0):
                        best = (c, box)
                        break
                if best is not None:
                    break
        if best is None:  # no room at all inside the axes: outside, still free of other labels
            for ring in range(20 * rings):
                r = point_px + pad_px + 1.0 + ring * max(4.0, 0.6 * h)
                c = p_anchor[k] + np.array([0.0, h / 2 + r])
                box = np.array([c[0] - w / 2 - pad_px, c[1] - h / 2 - pad_px, c[0] + w / 2 + pad_px,
                                c[1] + h / 2 + pad_px])
                if _overlap(box, placed).sum() == 0:
                    best = (c, box)
                    break
        if best is None:  # nowhere free of other labels even outside the axes: just above the anchor
            c = p_anchor[k] + np.array([0.0, h / 2 + point_px + pad_px + 1.0])
            best = (c, np.array([c[0] - w / 2 - pad_px, c[1] - h / 2 - pad_px, c[0] + w / 2 + pad_px,
                                 c[1] + h / 2 + pad_px]))
        centres[k] = best[0]
        placed = np.vstack([placed, best[1]])

    colors = list(colors) if colors is not None else ["k"] * len(texts)
    px_to_pt = 72.0 / fig.dpi
    out = []
    for k, s in enumerate(texts):
        off = (centres[k] - p_anchor[k]) * px_to_pt
        far = np.linalg.norm(centres[k] - p_anchor[k]) - 0.5 * math.hypot(*sizes[k]) > leader_px
        ann = ax.annotate(
            s, xy=tuple(anchors[k]), xytext=tuple(off), textcoords="offset points", ha="center", va="center",
            fontsize=fontsize, color=colors[k], zorder=6, annotation_clip=False,
            bbox={"boxstyle": "square,pad=0.05", "fc": "white", "ec": "none", "alpha": 0.75},
            arrowprops={"arrowstyle": "-", "lw": 0.5, "color": "0.45", "shrinkA": 0, "shrinkB": 3} if far else None,
        )
        ann.set_gid(LABEL_GID)
        out.append(ann)
    return out


# -- checks (used by the tests; they measure what was drawn) --------------------------------------------
def label_boxes(fig, *, draw: bool = True) -> list[tuple[object, np.ndarray]]:
    """(axes, box (x0, y0, x1, y1) [px]) of every placed label of ``fig``, measured after a draw (``draw``
    False: the figure was drawn already)."""
    if draw:
        fig.canvas.draw()
    rend = _renderer(fig)
    out = []
    for ax in fig.axes:
        for t in ax.texts:
            if t.get_gid() == LABEL_GID:
                bb = Text.get_window_extent(t, rend)  # the text only (an Annotation adds its leader line)
                out.append((ax, np.array([bb.x0, bb.y0, bb.x1, bb.y1])))
    return out


def overlapping_pairs(boxes: Sequence[np.ndarray], *, tol_px: float = 0.0) -> list[tuple[int, int]]:
    """Index pairs of boxes (x0, y0, x1, y1) that overlap by more than ``tol_px`` in both directions."""
    b = np.asarray(boxes, dtype=float).reshape(-1, 4)
    pairs = []
    for i in range(len(b)):
        for j in range(i + 1, len(b)):
            w = min(b[i, 2], b[j, 2]) - max(b[i, 0], b[j, 0])
            h = min(b[i, 3], b[j, 3]) - max(b[i, 1], b[j, 1])
            if w > tol_px and h > tol_px:
                pairs.append((i, j))
    return pairs


def boxes_over_points(boxes: Sequence[np.ndarray], points_px: np.ndarray) -> list[tuple[int, int]]:
    """(box, point) index pairs where a box contains a point [px]."""
    b = np.asarray(boxes, dtype=float).reshape(-1, 4)
    p = np.asarray(points_px, dtype=float).reshape(-1, 2)
    return [(i, j) for i in range(len(b)) for j in range(len(p))
            if b[i, 0] < p[j, 0] < b[i, 2] and b[i, 1] < p[j, 1] < b[i, 3]]
