"""Figures of an optimisation result: the layout on its sphere, and the spread over the starts."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["layout_figure", "starts_figure"]

_STATUS_COLOURS = {"converged": "tab:blue", "max_iterations": "tab:orange", "infeasible": "tab:red",
                   "solver_error": "tab:purple"}


def layout_figure(layout, *, title: str = "", arrow: float = 0.45) -> Figure:
    """3-D view of the layout on the sphere |r| = a; each sensing axis an arrow of ``arrow`` a.

    Positions in millimetres; sensors sharing a point (dual/triaxial units) get one dot.
    """
    fig = new_figure(6.5, 6.0)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    a_mm = layout.size * 1e3
    u, v = np.mgrid[0: 2 * np.pi: 40j, 0: np.pi: 20j]
    ax.plot_wireframe(a_mm * np.cos(u) * np.sin(v), a_mm * np.sin(u) * np.sin(v), a_mm * np.cos(v),
                      color="0.8", linewidth=0.4)
    pos = layout.positions * 1e3
    ax.scatter(pos[:, 0], pos[:, 1], pos[:, 2], color="k", s=25, depthshade=False, label="mounting point")
    d = layout.axes * a_mm * arrow
    ax.quiver(pos[:, 0], pos[:, 1], pos[:, 2], d[:, 0], d[:, 1], d[:, 2], color="tab:red",
              arrow_length_ratio=0.25, linewidth=1.5, label="sensing axis")
    for name, p, q in zip(layout.names, pos, d, strict=True):
        ax.text(*(p + 1.1 * q), name, fontsize=7, color="tab:red")
    lim = a_mm * 1.35
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title or f"{layout.name}: N = {layout.n} on the sphere a = {a_mm:g} mm", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def starts_figure(result) -> Figure:
    """Objective value reached by every start (sorted), coloured by status, with the closed-form bound.

    ``result`` is an :class:`~layout_opt.optimize.OptimizeResult`.
    """
    fig = new_figure(7.0, 4.2)
    ax = fig.add_subplot(1, 1, 1)
    starts = sorted(result.starts, key=lambda s: (s.objective if math.isfinite(s.objective) else math.inf))
    xs = np.arange(1, len(starts) + 1)
    finite = [s.objective for s in starts if math.isfinite(s.objective)]
    top = max(finite) if finite else 1.0
    for status, colour in _STATUS_COLOURS.items():
        sel = [(x, s.objective if math.isfinite(s.objective) else top) for x, s in zip(xs, starts, strict=True)
               if s.status == status]
        if sel:
            ax.scatter([p[0] for p in sel], [p[1] for p in sel], color=colour, s=28, label=status, zorder=3)
    if result.bound is not None:
        ax.axhline(result.bound, color="k", linestyle="--", linewidth=1,
                   label=f"closed-form bound {result.bound:.6f}")
    prob = result.problem
    ok = result.success_count
    ax.set_xlabel("start (sorted by objective)")
    ax.set_ylabel(f"{prob.objective_name} (model {prob.model})")
    ax.set_title(
        f"{prob.name}: {result.solver}, {len(result.starts)} starts (seed {result.seed}); "
        f"{ok} reach the bound within {prob.certify_tol:g}" + (" [partial]" if result.partial else ""),
        fontsize=9,
    )
    if finite and max(finite) - min(finite) < 1e-9:
        lo = min(finite)
        ax.set_ylim(lo - 1e-3 * max(1.0, abs(lo)), lo + 1e-3 * max(1.0, abs(lo)))
        ax.ticklabel_format(axis="y", useOffset=False)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return fig
