"""Figures of a Pareto front: the front with anchor/reference layouts and bounds, and a 3-D gallery."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["front_figure", "gallery_figure"]

_LABELS = {
    "gdop": "GDOP (effective)",
    "p_gdop": "p''GDOP (effective)",
    "w_gdop": "w'GDOP (effective)",
    "sensitivity": "installation-error RMS [m/s$^2$] (first order)",
    "worst_failure_gdop": "worst GDOP after one sensor failure",
    "rate_gdop": "rate-product GDOP (model 12)",
    "n": "number of accelerometers N (cost)",
    "size": "sphere radius a [mm]",
    "angular_error": "angular-acceleration error RMS [rad/s$^2$]",
}


def _label(name: str) -> str:
    return _LABELS.get(name, name)


def front_figure(columns: tuple[str, ...], front: list[dict], computed: list[dict], *, references: list[dict],
                 bounds: dict[str, float], bound_curve: tuple[np.ndarray, np.ndarray] | None = None,
                 title: str = "") -> Figure:
    """The front (x = columns[1], y = columns[0]; a third objective, if any, as the colour).

    ``front`` / ``computed``: dicts with the two columns (non-dominated / all computed points);
    ``references``: dicts with the columns, ``name`` and ``status`` (labelled, guesses flagged);
    ``bounds``: closed-form bound per column name (drawn as lines); ``bound_curve``: (x, y) of a bound
    depending on the swept variable.
    """
    ycol, xcol = columns[0], columns[1]
    zcol = columns[2] if len(columns) > 2 else None
    scale = {c: (1e3 if c == "size" else 1.0) for c in columns}
    fig = new_figure(8.0, 5.6)
    ax = fig.add_subplot(1, 1, 1)

    def xy(rows):
        return (np.array([r[xcol] * scale[xcol] for r in rows]), np.array([r[ycol] * scale[ycol] for r in rows]))

    if computed:
        x, y = xy(computed)
        ax.scatter(x, y, s=18, facecolors="none", edgecolors="0.6", label="computed (dominated or duplicate)",
                   zorder=2)
    if front and zcol is not None:
        x, y = xy(front)
        z = np.array([r[zcol] for r in front])
        sc = ax.scatter(x, y, c=z, cmap="viridis", s=40, zorder=5, edgecolors="k", linewidths=0.4,
                        label="non-dominated points (colour: third objective)")
        fig.colorbar(sc, ax=ax, label=_label(zcol))
    elif front:
        x, y = xy(front)
        order = np.argsort(x)
        ax.plot(x[order], y[order], "-o", color="tab:blue", ms=5, lw=1.5, label="non-dominated front", zorder=5)
        if len(front) == 1:
            ax.annotate("the whole front: one point\n(no trade-off found)", (x[0], y[0]), xytext=(25, 25),
                        textcoords="offset points", fontsize=8, arrowprops={"arrowstyle": "->", "color": "tab:blue"},
                        color="tab:blue")
    markers = ["*", "D", "s", "^", "v", "P", "X"]
    skipped = []
    for k, r in enumerate(references):
        if not all(c in r and r[c] is not None and math.isfinite(r[c]) for c in columns):
            skipped.append(r["name"])
            continue
        st = r.get("status") or "no status"
        tag = {"documented": "paper, documented", "guess": "GUESS", "reconstruction": "reconstruction"}.get(st, st)
        if r.get("on_mount") is False:
            tag += "; not on this mount"
        if zcol is not None and r.get(zcol) is not None:
            tag += f"; {zcol} {r[zcol]:.4g}"
        ax.scatter([r[xcol] * scale[xcol]], [r[ycol] * scale[ycol]], marker=markers[k % len(markers)], s=110,
                   zorder=4, label=f"{r['name']} ({tag})", edgecolors="k", linewidths=0.6)
    for c, b in bounds.items():
        if b is None or not math.isfinite(b) or b <= 0:
            continue
        if c == ycol:
            ax.axhline(b * scale[c], color="tab:red", ls="--", lw=1, label=f"closed-form bound of {c}: {b:.4f}")
        elif c == xcol:
            ax.axvline(b * scale[c], color="tab:red", ls=":", lw=1, label=f"closed-form bound of {c}: {b:.4f}")
    if bound_curve is not None:
        ax.plot(bound_curve[0] * scale[xcol], bound_curve[1] * scale[ycol], "--", color="tab:red", lw=1,
                label="closed-form bound")
    allv = {c: [r[c] for r in (front + computed) if r.get(c) is not None and math.isfinite(r[c])] for c in columns}
    for c, setter in ((xcol, ax.set_xscale), (ycol, ax.set_yscale)):
        v = allv[c]
        if v and min(v) > 0 and max(v) / min(v) > 4:
            setter("log")  # the front spans decades
    if skipped:
        ax.text(0.01, 0.01, "not plotted (an objective is infinite: not identifiable): " + ", ".join(skipped),
                transform=ax.transAxes, fontsize=7, color="0.3")
    ax.set_xlabel(_label(xcol))
    ax.set_ylabel(_label(ycol))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7.5, loc="best")
    if ax.get_xscale() == "linear" and ax.get_yscale() == "linear":
        ax.ticklabel_format(useOffset=False)
    ax.set_title(title, fontsize=10)
    return fig


def gallery_figure(layouts: list, captions: list[str], *, title: str = "", arrow: float = 0.45) -> Figure:
    """Up to three layouts side by side in 3-D (positions in mm, axes as arrows of ``arrow`` a)."""
    k = len(layouts)
    fig = new_figure(5.0 * k, 5.2)
    for i, (lay, cap) in enumerate(zip(layouts, captions, strict=True)):
        ax = fig.add_subplot(1, k, i + 1, projection="3d")
        a_mm = lay.size * 1e3
        u, v = np.mgrid[0: 2 * np.pi: 30j, 0: np.pi: 15j]
        ax.plot_wireframe(a_mm * np.cos(u) * np.sin(v), a_mm * np.sin(u) * np.sin(v), a_mm * np.cos(v),
                          color="0.85", linewidth=0.4)
        pos = lay.positions * 1e3
        d = lay.axes * a_mm * arrow
        ax.scatter(pos[:, 0], pos[:, 1], pos[:, 2], color="k", s=18, depthshade=False)
        ax.quiver(pos[:, 0], pos[:, 1], pos[:, 2], d[:, 0], d[:, 1], d[:, 2], color="tab:red",
                  arrow_length_ratio=0.25, linewidth=1.2)
        lim = a_mm * 1.3
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_zlim(-lim, lim)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x [mm]", fontsize=8)
        ax.set_ylabel("y [mm]", fontsize=8)
        ax.set_zlabel("z [mm]", fontsize=8)
        ax.set_title(cap, fontsize=8.5)
    fig.suptitle(title + " (red arrows: sensing axes)", fontsize=10)
    return fig
