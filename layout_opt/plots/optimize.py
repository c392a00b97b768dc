"""Figures of an optimisation result: the layout on its sphere, and the spread over the starts."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["layout_figure", "starts_figure"]

# one colour per status of layout_opt.optimize.STATUSES (a test checks that every status has one)
_STATUS_COLOURS = {"converged": "tab:blue", "converged_inaccurate": "tab:cyan", "max_iterations": "tab:orange",
                   "infeasible": "tab:red", "solver_error": "tab:purple", "interrupted": "tab:gray"}


def layout_figure(layout, *, title: str = "", arrow: float = 0.45, mount=None) -> Figure:
    """3-D view of the layout on its mount; each sensing axis an arrow of ``arrow`` a.

    ``mount`` is a mount of the registry (:mod:`layout_opt.geometry.registry`, e.g. ``problem.mounting``),
    or a mapping ``{"mount": name, "size": a [m], "half_width": b, "height": h}``; default: the sphere
    |r| = a. The mount draws itself (:meth:`~layout_opt.geometry.registry.Mount.drawing`). Positions in
    millimetres; sensors sharing a point (dual/triaxial units) get one dot.
    """
    from ..geometry.registry import mount_from_fields

    fig = new_figure(6.5, 6.0)
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    a_mm = layout.size * 1e3
    if mount is None:
        mount = mount_from_fields("sphere", layout.size)
    elif isinstance(mount, dict):
        mount = mount_from_fields(mount.get("mount", "sphere"), mount.get("size", layout.size),
                                  half_width=mount.get("half_width"), height=mount.get("height"),
                                  sites=mount.get("sites"))
    kind = mount.name
    ext = _draw_mount(ax, mount.drawing())
    pos = layout.positions * 1e3
    ax.scatter(pos[:, 0], pos[:, 1], pos[:, 2], color="k", s=25, depthshade=False, label="mounting point")
    d = layout.axes * a_mm * arrow
    ax.quiver(pos[:, 0], pos[:, 1], pos[:, 2], d[:, 0], d[:, 1], d[:, 2], color="tab:red",
              arrow_length_ratio=0.25, linewidth=1.5, label="sensing axis")
    for name, p, q in zip(layout.names, pos, d, strict=True):
        ax.text(*(p + 1.1 * q), name, fontsize=7, color="tab:red")
    lim = max(ext, float(np.max(np.abs(pos))) if pos.size else 0.0) * 1.35
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title or f"{layout.name}: N = {layout.n} on the {kind} (a = {a_mm:g} mm)", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def _draw_mount(ax, drawing) -> float:
    """The mount's polylines (grey) and candidate points (hollow grey); returns its half-extent [mm]."""
    grey = {"color": "0.55", "linewidth": 0.8}
    for line in drawing.lines:
        ax.plot(*(1e3 * np.asarray(line).T), **grey)
    if len(drawing.points):
        p = 1e3 * np.asarray(drawing.points)
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=40, facecolors="none", edgecolors="0.55", depthshade=False,
                   label="candidate site")
    return 1e3 * drawing.extent


def starts_figure(result) -> Figure:
    """Objective value reached by every start (sorted), coloured by status, with the closed-form bound;
    right panel: the gap to the bound on a log scale (floored at 1e-16).

    ``result`` is an :class:`~layout_opt.optimize.OptimizeResult`.
    """
    from matplotlib.ticker import MaxNLocator

    fig = new_figure(10.0, 4.2)
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    starts = sorted(result.starts, key=lambda s: s.objective)
    xs = np.arange(1, len(starts) + 1)
    finite = [s.objective for s in starts if math.isfinite(s.objective)]
    top = max(finite) if finite else 1.0
    for status, colour in _STATUS_COLOURS.items():
        sel = [(x, s.objective if math.isfinite(s.objective) else top) for x, s in zip(xs, starts, strict=True)
               if s.status == status]
        if not sel:
            continue
        ax.scatter([p[0] for p in sel], [p[1] for p in sel], color=colour, s=28, label=status, zorder=3)
        if result.bound is not None:
            gaps = [max(v - result.bound, 1e-16) for _, v in sel]
            ax2.scatter([p[0] for p in sel], gaps, color=colour, s=28, label=status, zorder=3)
    prob = result.problem
    if result.bound is not None:
        ax.axhline(result.bound, color="k", linestyle="--", linewidth=1,
                   label=f"closed-form bound {result.bound:.6f}")
        ax2.axhline(prob.certify_tol, color="tab:green", linestyle=":", linewidth=1.2,
                    label=f"certificate tolerance {prob.certify_tol:g}")
        ax2.set_yscale("log")
        ax2.set_ylabel("objective - bound (floored at 1e-16)")
    if finite and max(finite) - min(finite) < 1e-9:
        lo = min(finite)
        ax.set_ylim(lo - 1e-3 * max(1.0, abs(lo)), lo + 1e-3 * max(1.0, abs(lo)))
        ax.ticklabel_format(axis="y", useOffset=False)
    for a in (ax, ax2):
        a.set_xlabel("start (sorted by objective)")
        a.xaxis.set_major_locator(MaxNLocator(integer=True))
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8, loc="best")
    ax.set_ylabel(f"{prob.objective_name} (model {prob.model})")
    fig.suptitle(
        f"{prob.name}: {result.solver}, {len(result.starts)} starts (seed {result.seed}); "
        f"{result.success_count} reach the bound within {prob.certify_tol:g}"
        + (" [partial]" if result.partial else ""),
        fontsize=10,
    )
    return fig
