"""Figures of an atlas: one per family (best value, proven band, closed form; the distance to the closed-form
bound in percent; the remaining gap UB - LB in percent) and an overview of every family as a family x N map."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["family_figure", "overview_figure", "GAP_FLOOR_PERCENT"]

#: remaining gaps below this [%] are drawn on the bottom line of the gap panel (certified cells sit there)
GAP_FLOOR_PERCENT = 1e-5


def _arr(rows, key):
    return np.array([r[key] if r[key] is not None else math.nan for r in rows], dtype=float)


def _legend_right(ax, **kw) -> None:
    """The legend beside the axes (never over the data)."""
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False, **kw)


def family_figure(family: str, rows: list[dict], *, normalisation: str = "") -> Figure:
    """Three panels over N, legends beside them.

    Top: best value (UB) - filled where certified, hollow where open - the proven band [LB, UB] shaded, the
    closed-form bound dashed. Middle: UB and LB above the closed form, in percent of it. Bottom: the
    remaining gap 100 (UB - LB) / LB on a log scale (certified cells, gap <= 1e-6, on the floor line).

    ``rows`` are the family's :func:`layout_opt.atlas.report.table_rows`; ``normalisation`` says what the
    length a of the indices is (the mount's :attr:`~layout_opt.geometry.registry.MountDrawing.normalisation`),
    shown under the title.
    """
    rows = sorted(rows, key=lambda r: r["n"])
    n = np.array([r["n"] for r in rows])
    ub, lb, cf = _arr(rows, "ub"), _arr(rows, "lb"), _arr(rows, "closed_form")
    cert = np.array([bool(r["certified"]) for r in rows])
    fig = new_figure(9.5, 9.0)
    ax, ax2, ax3 = (fig.add_subplot(3, 1, i) for i in (1, 2, 3))
    ax2.sharex(ax)
    ax3.sharex(ax)
    r0 = rows[0]
    ax.fill_between(n, lb, ub, color="C1", alpha=0.35, label="proven band [LB, UB]")
    ax.plot(n, cf, "k--", linewidth=1, label="closed-form bound")
    ax.plot(n, lb, "-", color="C1", linewidth=1, label="LB (proven)")
    ax.plot(n, ub, "-", color="C0", linewidth=1, alpha=0.7)
    ax.scatter(n[cert], ub[cert], color="C0", s=36, zorder=3, label="UB, certified\n(UB - LB <= 1e-6)")
    ax.scatter(n[~cert], ub[~cert], facecolors="white", edgecolors="C0", s=36, zorder=3, label="UB, open")
    ax.set_ylabel("GDOP (effective,\nlengths / a)")
    title = f"{family}: {r0['mount']}, {r0['units']} units, {r0['axes']} axes, model {r0['model']}"
    ax.set_title(title + (f"\n{normalisation}" if normalisation else ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    _legend_right(ax)

    pu = 100 * (ub - cf) / cf
    pl = 100 * (lb - cf) / cf
    ax2.axhline(0.0, color="k", linestyle="--", linewidth=1, label="closed-form bound")
    ax2.vlines(n, pl, pu, color="C1", linewidth=6, alpha=0.35, zorder=1, label="proven band")
    ax2.plot(n, pl, "_", color="C1", markersize=12, markeredgewidth=2, zorder=2, label="LB")
    ax2.scatter(n[cert], pu[cert], color="C0", s=30, zorder=3, label="UB (certified)")
    ax2.scatter(n[~cert], pu[~cert], facecolors="white", edgecolors="C0", s=30, zorder=3, label="UB (open)")
    ax2.set_ylabel("above the closed-form\nbound [%]")
    top = float(np.nanmax(np.concatenate([pu, pl, [0.0]])))
    ax2.set_ylim(-0.05 * max(top, 0.1), 1.12 * max(top, 0.1))
    ax2.grid(True, alpha=0.3)
    _legend_right(ax2)

    gap = 100 * (ub - lb) / lb
    shown = np.where(cert, GAP_FLOOR_PERCENT, np.maximum(gap, GAP_FLOOR_PERCENT))
    ax3.vlines(n, GAP_FLOOR_PERCENT, shown, color="C3", linewidth=3, alpha=0.5, zorder=1)
    ax3.scatter(n[cert], shown[cert], color="C2", marker="s", s=30, zorder=3,
                label=f"certified (UB - LB <= 1e-6;\ndrawn on the {GAP_FLOOR_PERCENT:g} % line)")
    ax3.scatter(n[~cert], shown[~cert], facecolors="white", edgecolors="C3", s=36, zorder=3,
                label="open: 100 (UB - LB) / LB")
    for x, g, c in zip(n, gap, cert, strict=True):
        if not c and math.isfinite(g):
            ax3.annotate(f"{g:.2g}", (x, max(g, GAP_FLOOR_PERCENT)), textcoords="offset points", xytext=(0, 6),
                         ha="center", fontsize=6.5)
    ax3.set_yscale("log")
    hi = float(np.nanmax(shown)) if np.any(np.isfinite(shown)) else 1.0
    ax3.set_ylim(GAP_FLOOR_PERCENT / 3, max(hi * 8, 1.0))  # at least up to 1 %: families compare by eye
    ax3.set_ylabel("remaining gap\nUB - LB [% of LB]")
    ax3.set_xlabel("N (single-axis accelerometers)")
    ax3.set_xticks(n)
    ax3.grid(True, alpha=0.3, which="major")
    _legend_right(ax3)
    for a in (ax, ax2):
        a.tick_params(labelbottom=False)
    fig.subplots_adjust(hspace=0.12)
    return fig


def _map(ax, fams, ns, values, text, *, title, cmap, norm) -> object:
    """One family x N panel: colour = value (light grey where it is at or below ``norm.vmin``), ``text[(i, j)]``
    written in the cell; blank where the atlas has no cell."""
    grid = np.full((len(fams), len(ns)), np.nan)
    for (i, j), v in values.items():
        grid[i, j] = v
    low = np.isfinite(grid) & ~(grid > norm.vmin)
    im = ax.imshow(np.where(np.isfinite(grid) & ~low, grid, np.nan), aspect="auto", cmap=cmap, norm=norm,
                   interpolation="nearest")
    ax.imshow(np.where(low, 1.0, np.nan), aspect="auto", cmap="Greys", vmin=0, vmax=6, interpolation="nearest")
    for (i, j), v in values.items():
        dark = math.isfinite(v) and v > norm.vmin and norm(v) > 0.55
        ax.text(j, i, text[(i, j)], ha="center", va="center", fontsize=6, color="white" if dark else "black")
    ax.set_xticks(range(len(ns)), [str(v) for v in ns], fontsize=7)
    ax.set_yticks(range(len(fams)), fams, fontsize=7)
    ax.set_xlabel("N (single-axis accelerometers)")
    ax.set_title(title, fontsize=9)
    ax.set_xticks(np.arange(-0.5, len(ns)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(fams)), minor=True)
    ax.grid(True, which="minor", color="white", linewidth=1.0)
    ax.tick_params(which="minor", length=0)
    return im


def _num(v: float) -> str:
    if not math.isfinite(v):
        return "inf"
    return f"{v:.2g}" if v < 10 else f"{v:.0f}"


def overview_figure(rows: list[dict]) -> Figure:
    """Every family x N as two maps: the best value above the family's own closed-form bound [%] ("0": at the
    bound to 1e-6 %), and the remaining gap UB - LB [% of LB] (a check mark: certified; blank: no cell)."""
    fams: list[str] = []
    for r in rows:
        if r["family"] not in fams:
            fams.append(r["family"])
    ns = sorted({int(r["n"]) for r in rows})
    col = {v: j for j, v in enumerate(ns)}
    above, gap, t_above, t_gap = {}, {}, {}, {}
    for r in rows:
        key = (fams.index(r["family"]), col[int(r["n"])])
        a, g = float(r["ub_over_closed_form_percent"]), float(r["gap_percent"])
        above[key], t_above[key] = a, ("0" if abs(a) < 1e-6 else _num(a))
        if r["certified"]:
            gap[key], t_gap[key] = 0.0, "\u2713"
        else:
            gap[key], t_gap[key] = g, _num(g)
    fig = new_figure(15.0, 0.4 * len(fams) + 2.6)
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    vals = [v for v in [*above.values(), *gap.values()] if math.isfinite(v) and v > 0]
    hi = max(vals) if vals else 1.0
    norm1 = LogNorm(vmin=1e-6, vmax=max(hi, 1e-2))
    norm2 = LogNorm(vmin=1e-6, vmax=max(hi, 1e-2))
    im1 = _map(ax1, fams, ns, above, t_above, title="best value above the family's closed-form bound [%]",
               cmap="viridis", norm=norm1)
    im2 = _map(ax2, fams, ns, gap, t_gap, title="remaining gap 100 (UB - LB) / LB [%]  (\u2713: certified, "
               "UB - LB <= 1e-6)", cmap="magma_r", norm=norm2)
    ax2.tick_params(labelleft=False)
    for im, ax in ((im1, ax1), (im2, ax2)):
        cb = fig.colorbar(im, ax=ax, orientation="horizontal", fraction=0.05, pad=0.12, aspect=50)
        cb.set_label("% (light grey: at most 1e-6 %)", fontsize=7)
        cb.ax.tick_params(labelsize=7)
    fig.subplots_adjust(wspace=0.04)
    return fig
