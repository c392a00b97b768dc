"""Figures of an atlas: one per family (best value, proven band, closed form, gap to the bound in percent)
and an overview of every family's distance from its closed-form bound."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["family_figure", "overview_figure"]


def _arr(rows, key):
    return np.array([r[key] if r[key] is not None else math.nan for r in rows], dtype=float)


def family_figure(family: str, rows: list[dict]) -> Figure:
    """Top: best value (UB) vs N - filled where certified, hollow where open - the proven band [LB, UB]
    shaded, and the closed-form bound dashed. Bottom: UB and LB above the closed form, in percent of it.

    ``rows`` are the family's :func:`layout_opt.atlas.report.table_rows`.
    """
    rows = sorted(rows, key=lambda r: r["n"])
    n = np.array([r["n"] for r in rows])
    ub, lb, cf = _arr(rows, "ub"), _arr(rows, "lb"), _arr(rows, "closed_form")
    cert = np.array([bool(r["certified"]) for r in rows])
    fig = new_figure(8.0, 7.0)
    ax = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax)
    r0 = rows[0]
    ax.fill_between(n, lb, ub, color="C1", alpha=0.35, step=None, label="proven band [LB, UB]")
    ax.plot(n, cf, "k--", linewidth=1, label="closed-form bound")
    ax.plot(n, lb, "-", color="C1", linewidth=1, label="LB (proven)")
    ax.plot(n, ub, "-", color="C0", linewidth=1, alpha=0.7)
    ax.scatter(n[cert], ub[cert], color="C0", s=36, zorder=3, label="UB, certified (UB - LB <= 1e-6)")
    ax.scatter(n[~cert], ub[~cert], facecolors="white", edgecolors="C0", s=36, zorder=3, label="UB, open")
    ax.set_ylabel("GDOP (effective, lengths / a)")
    ax.set_title(f"{family}: {r0['mount']}, {r0['units']} units, {r0['axes']} axes, model {r0['model']}", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    pu = 100 * (ub - cf) / cf
    pl = 100 * (lb - cf) / cf
    ax2.axhline(0.0, color="k", linestyle="--", linewidth=1)
    ax2.vlines(n, pl, pu, color="C1", linewidth=6, alpha=0.35, zorder=1, label="proven band")
    ax2.plot(n, pl, "_", color="C1", markersize=12, markeredgewidth=2, zorder=2, label="LB above the closed form")
    ax2.scatter(n[cert], pu[cert], color="C0", s=30, zorder=3, label="UB above the closed form (certified)")
    ax2.scatter(n[~cert], pu[~cert], facecolors="white", edgecolors="C0", s=30, zorder=3,
                label="UB above the closed form (open)")
    ax2.set_ylabel("above the closed-form bound [%]")
    ax2.set_xlabel("N (single-axis accelerometers)")
    ax2.set_xticks(n)
    top = float(np.nanmax(np.concatenate([pu, pl, [0.0]])))
    ax2.set_ylim(-0.05 * max(top, 0.1), 1.12 * max(top, 0.1))
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7, loc="best")
    return fig


def overview_figure(rows: list[dict]) -> Figure:
    """Every family's best value above its closed-form bound, in percent, vs N (hollow where open)."""
    fig = new_figure(13.0, 6.0)
    ax = fig.add_subplot(1, 1, 1)
    fams: dict[str, list] = {}
    for r in rows:
        fams.setdefault(r["family"], []).append(r)
    markers = "osD^v<>ph*XP"
    for i, (fam, rs) in enumerate(fams.items()):
        rs = sorted(rs, key=lambda r: r["n"])
        n = np.array([r["n"] for r in rs])
        pu = np.array([r["ub_over_closed_form_percent"] for r in rs], dtype=float)
        cert = np.array([bool(r["certified"]) for r in rs])
        c, m = f"C{i % 10}", markers[i % len(markers)]
        ax.plot(n, pu, "-", color=c, linewidth=1, alpha=0.6)
        ax.scatter(n[cert], pu[cert], color=c, marker=m, s=30, zorder=3, label=fam)
        ax.scatter(n[~cert], pu[~cert], facecolors="white", edgecolors=c, marker=m, s=30, zorder=3,
                   label=None if cert.any() else fam)
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_xlabel("N (single-axis accelerometers)")
    ax.set_ylabel("best value above the closed-form bound [%] (symlog)")
    ax.set_title("every family against its own closed-form bound (filled: certified global optimum)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ns = sorted({r["n"] for r in rows})
    ax.set_xticks(ns)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig
