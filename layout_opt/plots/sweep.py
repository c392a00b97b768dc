"""Figure of a sweep: best GDOP vs N per family with the closed-form bound curves."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["gdop_vs_n_figure"]


def gdop_vs_n_figure(result) -> Figure:
    """Left: best GDOP (normalised by a) per family vs N, filled markers where certified, dashed the family's
    closed-form bound (its mount's largest |r|). Right: the same layouts' GDOP normalised by their own
    bounding radius R, with the bounds that hold for it on every mount, drawn only for the unit kinds of the
    families shown: sqrt(18/N) (single/dual axes) and sqrt(22.5/N) (triaxial). One legend entry per family;
    ``result`` is a :class:`~layout_opt.sweep.SweepResult`.
    """
    from matplotlib.lines import Line2D

    fig = new_figure(12.0, 5.6)
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    fams: dict[str, list] = {}
    for r in result.rows:
        fams.setdefault(r.family, []).append(r)
    colours = [f"C{i}" for i in range(10)]
    markers = "osD^v<>ph*"
    all_n = sorted({r.n for r in result.rows})
    handles = []
    for i, (fam, rows) in enumerate(fams.items()):
        rows = sorted(rows, key=lambda r: r.n)
        c, m = colours[i % 10], markers[i % len(markers)]
        n = np.array([r.n for r in rows])
        g = np.array([r.gdop for r in rows])
        gn = np.array([r.gdop_normalised for r in rows])
        cert = np.array([r.certified for r in rows])
        r0 = rows[0]
        size = (r0.layout or {}).get("size") if getattr(r0, "layout", None) else None
        a_txt = f", a = {1e3 * size:g} mm" if size else ""
        desc = f"{fam} ({r0.mount}{a_txt}, {r0.units}, {r0.axes}, model {r0.model})"
        ax.plot(n, g, "-", color=c, linewidth=1, alpha=0.6)
        ax.scatter(n[cert], g[cert], color=c, marker=m, s=40, zorder=3)
        ax.scatter(n[~cert], g[~cert], facecolors="white", edgecolors=c, marker=m, s=40, zorder=3)
        b = [r.bound if r.bound is not None else math.nan for r in rows]
        ax.plot(n, b, "--", color=c, linewidth=1)
        ax2.plot(n, gn, "-", color=c, linewidth=1, alpha=0.6)
        ax2.scatter(n, gn, color=c, marker=m, s=30, zorder=3)
        handles.append(Line2D([], [], color=c, marker=m, ms=6, lw=1, label=desc))
    nn = np.linspace(min(all_n), max(all_n), 100)
    units = {r.units for r in result.rows}
    bounds = []
    if units & {"single", "dual"}:
        bounds.append(ax2.plot(nn, np.sqrt(18 / nn), "k--", linewidth=1, label="sqrt(18/N) (single, dual)")[0])
    if "triaxial" in units:
        bounds.append(ax2.plot(nn, np.sqrt(22.5 / nn), "k:", linewidth=1.2, label="sqrt(22.5/N) (triaxial)")[0])
    style = [Line2D([], [], color="k", ls="--", lw=1, label="closed-form bound of the family (dashed)"),
             Line2D([], [], ls="", marker="o", mfc="k", mec="k", label="filled: certified global optimum"),
             Line2D([], [], ls="", marker="o", mfc="white", mec="k", label="hollow: not certified")]
    ax.set_title("best GDOP (lever arms / a, a = the mount's size) vs N", fontsize=10)
    ax2.set_title("GDOP normalised by the layout's bounding radius R", fontsize=10)
    for a in (ax, ax2):
        a.set_xlabel("N (single-axis accelerometers)")
        a.set_xticks(all_n)
        a.grid(True, alpha=0.3)
    ax.set_ylabel("GDOP (dimensionless, moment arms / a)")
    ax2.set_ylabel("GDOP (moment arms / R)")
    ax.legend(handles=style, fontsize=7.5, loc="upper right")
    ax2.legend(handles=bounds, fontsize=7.5, loc="upper right")
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=8, frameon=False, bbox_to_anchor=(0.5, -0.02),
               title="families (same colour and marker in both panels)", title_fontsize=8)
    fig.subplots_adjust(bottom=0.1 + 0.045 * math.ceil(len(handles) / 2))
    fig.suptitle(f"sweep {result.name}: {len(result.rows)} problems", fontsize=11)
    return fig
