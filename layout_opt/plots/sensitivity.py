"""Figures of the installation-error analysis: colour-map slices of an error cube and error time series.

The functions take plain arrays (computed with :mod:`layout_opt.sensitivity`, e.g. by
:mod:`layout_opt.studies.paper_figures`) and return Figures.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["slices_figure", "time_series_figure", "mc_vs_first_order_figure"]


def slices_figure(
    x: np.ndarray,
    y: np.ndarray,
    panels: Sequence[Sequence[tuple[str, np.ndarray]]],
    *,
    xlabel: str,
    ylabel: str,
    title: str,
    colorbar_label: str,
    row_labels: Sequence[str] | None = None,
    symmetric: bool = True,
) -> Figure:
    """Rows x columns of colour maps sharing one colour scale.

    Parameters
    ----------
    x, y : ndarray, shape (nx,), (ny,)
        Axis values of every panel.
    panels : rows of (panel title, values (ny, nx)).
    symmetric : bool
        Diverging colour map centred on zero (signed errors).
    """
    nr, nc = len(panels), max(len(r) for r in panels)
    fig = new_figure(4.0 * nc + 1.2, 3.4 * nr + 0.9)
    vals = np.concatenate([np.ravel(v) for row in panels for _, v in row])
    vmax = float(np.max(np.abs(vals))) or 1.0
    norm = dict(vmin=-vmax, vmax=vmax) if symmetric else dict(vmin=float(vals.min()), vmax=float(vals.max()))
    cmap = "RdBu_r" if symmetric else "viridis"
    axes = fig.subplots(nr, nc, squeeze=False, gridspec_kw={"wspace": 0.15, "hspace": 0.35})
    im = None
    for i, row in enumerate(panels):
        for j in range(nc):
            ax = axes[i][j]
            if j >= len(row):
                ax.set_visible(False)
                continue
            name, v = row[j]
            im = ax.pcolormesh(x, y, v, cmap=cmap, shading="auto", **norm)
            ax.set_title(name, fontsize=10)
            ax.set_xlabel(xlabel)
            if j == 0:
                ax.set_ylabel((row_labels[i] + "\n" if row_labels else "") + ylabel)
            else:
                ax.tick_params(labelleft=False)
            ax.set_aspect("equal")
            ax.set_xticks(np.linspace(float(np.min(x)), float(np.max(x)), 3))
            ax.set_yticks(np.linspace(float(np.min(y)), float(np.max(y)), 5))
    cb = fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.85)
    cb.set_label(colorbar_label)
    fig.suptitle(title, fontsize=11)
    return fig


def time_series_figure(
    t: np.ndarray,
    panels: Sequence[Sequence[tuple[str, Mapping[str, np.ndarray], str]]],
    *,
    title: str,
    xlabel: str = "time [s]",
    sharey_rows: bool = False,
) -> Figure:
    """Rows x columns of line plots: each panel (title, {legend label: series (T,)}, y label)."""
    nr, nc = len(panels), max(len(r) for r in panels)
    fig = new_figure(5.2 * nc, 2.6 * nr + 0.8)
    axes = fig.subplots(nr, nc, squeeze=False, sharex=True)
    for i, row in enumerate(panels):
        for j in range(nc):
            ax = axes[i][j]
            if j >= len(row):
                ax.set_visible(False)
                continue
            name, series, ylab = row[j]
            for lab, s in series.items():
                ax.plot(t, s, label=lab, lw=1.2)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.set_title(name, fontsize=10)
            ax.set_ylabel(ylab)
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
            if i == nr - 1:
                ax.set_xlabel(xlabel)
            ax.legend(fontsize=8, ncol=min(3, len(series)), loc="upper right")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def mc_vs_first_order_figure(
    scale: np.ndarray,
    curves: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
    *,
    title: str,
    xlabel: str,
    ylabel: str,
) -> Figure:
    """Left: Monte-Carlo RMS (+-2 s.e.) and first-order RMS against an error scale (log-log); right:
    their ratio MC / first order (+-2 s.e.), where the departure of first order shows.

    ``curves``: label -> (mc_rms, mc_rms_se, first_order_rms), each shape (len(scale),).
    """
    fig = new_figure(11.0, 4.3)
    ax, bx = fig.subplots(1, 2)
    for lab, (mc, se, fo) in curves.items():
        line = ax.plot(scale, fo, "-", label=f"{lab}: first order")[0]
        ax.errorbar(scale, mc, yerr=2 * se, fmt="o", ms=4, color=line.get_color(), label=f"{lab}: Monte-Carlo")
        bx.errorbar(scale, mc / fo, yerr=2 * se / fo, fmt="o-", ms=4, color=line.get_color(), label=lab)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    bx.axhline(1.0, color="0.5", lw=0.8)
    bx.set_xscale("log")
    bx.set_xlabel(xlabel)
    bx.set_ylabel("Monte-Carlo RMS / first-order RMS  (+-2 s.e.)")
    bx.grid(alpha=0.3, which="both")
    bx.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
