"""Figures of an optimisation result: the layout on its sphere, and the spread over the starts."""

from __future__ import annotations

import math

from matplotlib.figure import Figure

from . import new_figure

__all__ = ["layout_figure", "starts_figure"]

# one colour per status of layout_opt.optimize.STATUSES (a test checks that every status has one)
_STATUS_COLOURS = {"converged": "tab:blue", "converged_inaccurate": "tab:cyan", "max_iterations": "tab:orange",
                   "infeasible": "tab:red", "solver_error": "tab:purple", "interrupted": "tab:gray"}


def layout_figure(layout, *, title: str = "", arrow: float = 0.45, mount=None, min_separation: float | None = None,
                  keep_out=(), units: str | None = None) -> Figure:
    """The layout in the view a designer uses for its mount (:mod:`layout_opt.plots.layout_views`).

    ``mount`` is a mount of the registry (:mod:`layout_opt.geometry.registry`, e.g. ``problem.mounting``),
    or a mapping ``{"mount": name, "size": a [m], "half_width": b, "height": h}``; default: the sphere
    |r| = a. The mount's :meth:`~layout_opt.geometry.registry.Mount.drawing` names the view (sphere:
    two hemispheres and a 3-D inset; cube and box housings: the unfolded net; cylinder: unrolled; board:
    every face from outside; any other mount: orthographic top, front and side views). Each axis is an
    arrow of ``arrow`` a; ``min_separation`` [m] draws the separation circles, ``keep_out`` (direction,
    angle_deg) pairs the keep-out cones. The title's second line states the normalising length a.
    The mount's drawing hook is given the layout (and ``units``, single / dual / triaxial; None: the mount
    reads them from the layout): a board puts each part's footprint, turned by its orientation, on its face.
    """
    from ..geometry.registry import mount_from_fields
    from .layout_views import layout_view_figure

    if mount is None:
        mount = mount_from_fields("sphere", layout.size)
    elif isinstance(mount, dict):
        mount = mount_from_fields(mount.get("mount", "sphere"), mount.get("size", layout.size),
                                  half_width=mount.get("half_width"), height=mount.get("height"),
                                  sites=mount.get("sites"))
    return layout_view_figure(layout, mount.drawing(layout, units), title=title, arrow=arrow,
                              min_separation=min_separation, keep_out=keep_out)


def starts_figure(result) -> Figure:
    """The objective value reached by every start (sorted), coloured by status; right: its distance to the
    problem's bound (named by what it is: :meth:`~layout_opt.geometry.registry.Mount.bound_kind`) on a log
    scale (floored at 1e-16), or, for an objective without a bound (a weighted objective with a term that has
    none), its distance to the best start.

    Starts without a finite feasible value (infeasible, failed) are never drawn as values: they are marked
    x in a strip labelled "no feasible value" below each panel. The bound line is always inside the
    y-range. ``result`` is an :class:`~layout_opt.optimize.OptimizeResult`.
    """
    from matplotlib.ticker import MaxNLocator, NullLocator

    prob = result.problem
    fig = new_figure(10.5, 4.8)
    gs = fig.add_gridspec(2, 2, height_ratios=(6, 1), hspace=0.08, wspace=0.28, left=0.08, right=0.98,
                          bottom=0.2, top=0.82)
    ax, ax2 = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])
    strips = (fig.add_subplot(gs[1, 0], sharex=ax), fig.add_subplot(gs[1, 1], sharex=ax2))
    good = sorted((s for s in result.starts if math.isfinite(s.objective)), key=lambda s: (s.objective, s.index))
    bad = sorted((s for s in result.starts if not math.isfinite(s.objective)), key=lambda s: s.index)
    order = good + bad
    xs = {s.index: k + 1 for k, s in enumerate(order)}
    values = [s.objective for s in good]
    best = values[0] if values else None
    bound = result.bound
    # what the bound is (the mount's own, e.g. a board's relaxation, or the terms' closed form): the registries say
    kind = prob.mounting.bound_kind(prob) if bound is not None else ""
    ref, ref_label = (bound, "bound") if bound is not None else (best, "best start")
    for status, colour in _STATUS_COLOURS.items():
        sel = [s for s in good if s.status == status]
        if sel:
            x = [xs[s.index] for s in sel]
            ax.scatter(x, [s.objective for s in sel], color=colour, s=28, label=status, zorder=3)
            if ref is not None:
                ax2.scatter(x, [max(s.objective - ref, 1e-16) for s in sel], color=colour, s=28, label=status,
                            zorder=3)
        sel = [s for s in bad if s.status == status]
        if sel:
            for st in strips:
                st.scatter([xs[s.index] for s in sel], [0.0] * len(sel), marker="x", color=colour, s=36, zorder=3,
                           label=f"{status}, no feasible value" if st is strips[0] else None)
    if bound is not None and values:
        ax.axhline(bound, color="k", linestyle="--", linewidth=1, label=f"{kind} {bound:.6f}")
        ax2.axhline(prob.certify_tol, color="tab:green", linestyle=":", linewidth=1.2,
                    label=f"certificate tolerance {prob.certify_tol:g}")
    if values:
        lo, hi = min(values + ([bound] if bound is not None else [])), max(values)
        span = hi - lo
        pad = 0.08 * span if span > 1e-9 * max(1.0, abs(hi)) else 1e-3 * max(1.0, abs(hi))
        ax.set_ylim(lo - pad, hi + pad)  # the bound is always inside the range
        ax.ticklabel_format(axis="y", useOffset=False)
        ax2.set_yscale("log")
        ax2.set_ylabel(f"objective - {ref_label} (floored at 1e-16)")
        if bound is None:
            ax2.set_title("no closed-form bound for this objective: distance to the best start", fontsize=9)
    else:
        for a in (ax, ax2):
            a.text(0.5, 0.5, "no start reached a finite feasible value"
                   + (f"\n({kind} {bound:.6f})" if bound is not None else ""), transform=a.transAxes,
                   ha="center", va="center", fontsize=9, color="tab:red")
            a.yaxis.set_major_locator(NullLocator())
    n = max(len(order), 1)
    for a, st in zip((ax, ax2), strips, strict=True):
        a.set_xlim(0.4, n + 0.6)
        a.xaxis.set_major_locator(MaxNLocator(integer=True))
        a.grid(True, alpha=0.3)
        a.tick_params(labelbottom=False)
        h, lab = a.get_legend_handles_labels()
        h2, lab2 = st.get_legend_handles_labels()
        if h or h2:  # under the panel, never on the data
            st.legend(h + h2, lab + lab2, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -1.3), ncol=2,
                      frameon=False)
    for st in strips:
        if n <= 12:
            st.set_xticks(range(1, n + 1))
        else:
            st.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
        st.set_ylim(-1, 1)
        st.yaxis.set_major_locator(NullLocator())
        st.set_ylabel("no feasible\nvalue", fontsize=7, rotation=0, ha="right", va="center")
        st.set_xlabel("start (feasible ones sorted by objective, then the others)")
        st.grid(True, axis="x", alpha=0.3)
        if not bad:
            st.text(0.5, 0.0, "none", transform=st.get_yaxis_transform(), ha="center", va="center", fontsize=7,
                    color="0.5")
    ax.set_ylabel(f"{prob.objective_name} (model {prob.model})")
    if values and prob.objective_name not in result.best.indices:  # a weighted objective: each term's value
        from ..terms import TERMS

        parts = [f"{k} {result.best.indices[k]:.6g}" + ("" if TERMS[k].unit == "1" else f" {TERMS[k].unit}")
                 for k, _ in prob.objective if k in result.best.indices]
        ax.set_title("best start: " + ", ".join(parts), fontsize=9)
    norm = prob.mounting.drawing().normalisation or f"a = {prob.size * 1e3:g} mm"
    if prob.mounting.enumerated:
        k = result.facts.get("selections_evaluated")
        run = f"exact enumeration of {k if k is not None else 'all'} selections (one optimum, no starts)"
    else:
        run = f"{result.solver}, {len(result.starts)} starts (seed {result.seed})"
    head = (f"{prob.name}: {run}; "
            + (f"{result.success_count} reach the bound within {prob.certify_tol:g}" if bound is not None
               else f"{sum(1 for v in values if v - best <= prob.certify_tol)} within {prob.certify_tol:g} of the best"
               if values else "no feasible start")
            + (" [partial]" if result.partial else ""))
    fig.suptitle(f"{head}\nindices normalised by {norm}", fontsize=10)
    return fig
