"""Figures of the redundancy analysis: parity-vector angles, GDOP after failures, FDI rates.

Each function takes plain data (the dicts of :func:`layout_opt.redundancy.report_dict` or a
:class:`~layout_opt.redundancy.ParityAnalysis`) and returns a Figure; nothing is shown or written.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["parity_angle_figure", "failure_figure", "fdi_figure", "isolability_price_figure"]


def parity_angle_figure(cos: np.ndarray, names: list[str] | tuple[str, ...], *, title: str = "") -> Figure:
    """Heat map of the angle [deg] between the lines of the parity vectors of every sensor pair.

    Parameters
    ----------
    cos : ndarray, shape (N, N)
        cos(theta_ij) (``ParityAnalysis.cos``); 0 deg = parallel (faults indistinguishable).
    names : sequence of str, length N
    """
    c = np.clip(np.abs(np.asarray(cos, dtype=float)), 0.0, 1.0)
    ang = np.degrees(np.arccos(c))
    np.fill_diagonal(ang, np.nan)  # a sensor with itself: not a pair
    n = len(names)
    # at most 16 x 15 inches whatever N (N = 1000 would otherwise ask for a 2-gigapixel image)
    fig = new_figure(min(0.42 * n + 3.0, 16.0), min(0.38 * n + 2.2, 15.0))
    ax = fig.add_subplot(1, 1, 1)
    im = ax.imshow(ang, cmap="viridis", vmin=0.0, vmax=90.0)
    if n <= 60:
        ax.set_xticks(range(n), labels=list(names), rotation=90)
        ax.set_yticks(range(n), labels=list(names))
    if n <= 20:
        for i in range(n):
            for j in range(n):
                if i != j:
                    ax.text(j, i, f"{ang[i, j]:.0f}", ha="center", va="center", fontsize=6,
                            color="white" if ang[i, j] < 45 else "black")
    cb = fig.colorbar(im, ax=ax, shrink=0.8)
    cb.set_label("angle between parity vectors [deg] (0 = not isolable)")
    ax.set_title(title or "parity-vector angles", fontsize=10)
    return fig


def failure_figure(data: dict) -> Figure:
    """Worst and mean GDOP over solvable failure patterns (log scale: one near-singular pattern can reach
    thousands), and the solvable fraction, against k; the legend sits under the axes.

    ``data`` is a :func:`~layout_opt.redundancy.report_dict` (keys ``failures``, ``gdop``, ...).
    """
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    rows = data["failures"]
    ks = [0] + [r["k"] for r in rows]
    worst = [data["gdop"]] + [r["worst_gdop"] for r in rows]
    mean = [data["gdop"]] + [r["mean_gdop"] for r in rows]
    frac = [1.0] + [r["solvable"] / r["evaluated"] for r in rows]
    fig = new_figure(7.0, 4.8, layout="constrained")
    ax = fig.add_subplot(1, 1, 1)

    def finite(v):
        return [np.nan if (x is None or not math.isfinite(x)) else x for x in v]

    ax.plot(ks, finite(worst), "o-", color="C3", label="worst GDOP over solvable patterns")
    ax.plot(ks, finite(mean), "s--", color="C0", label="mean GDOP over solvable patterns")
    ax.set_xlabel("number of failed sensors k")
    size = data.get("size")
    norm = f", lever arms / a, a = {1e3 * size:g} mm" if size else ""
    ax.set_ylabel(f"effective GDOP (log scale{norm})")
    vals = [v for v in finite(worst) + finite(mean) if np.isfinite(v)]
    if vals:
        ax.set_yscale("log")
        lo, hi = min(vals), max(vals)
        ax.set_ylim(lo / 1.08, hi * 1.08)
        ratio = hi / lo
        subs = np.arange(1.0, 10.0, 0.25) if ratio < 5 else (1.0, 1.5, 2.0, 3.0, 5.0, 7.0) if ratio < 30 else (
            1.0, 2.0, 5.0)
        ax.yaxis.set_major_locator(LogLocator(base=10, subs=subs))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
        ax.yaxis.set_minor_formatter(NullFormatter())
    if len(ks) <= 30:  # a table of hundreds of k (large N) keeps automatic ticks
        ax.set_xticks(ks)
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.bar(ks, frac, color="0.6", alpha=0.35, width=0.6, label="solvable fraction of patterns")
    ax2.set_ylabel("solvable fraction of the C(N, k) patterns")
    ax2.set_ylim(0, 1.05)
    for k, fr in zip(ks, frac, strict=True) if len(ks) <= 30 else ():
        if fr == 0:
            ax2.text(k, 0.02, "none\nsolvable", ha="center", va="bottom", fontsize=7, color="0.35")
    ax.set_zorder(ax2.get_zorder() + 1)
    ax.patch.set_visible(False)
    ax.axvline(data["tolerates"] + 0.5, color="k", lw=0.8, ls=":", label=f"tolerates any {data['tolerates']}")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    fig.legend(h1 + h2, l1 + l2, loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    ax.set_title(f"{data['name']} ({data.get('status') or '-'}), model {data['model']}: "
                 f"tolerates any {data['tolerates']} failure(s)", fontsize=10)
    return fig


def fdi_figure(data: dict) -> Figure:
    """Per-sensor FDI results of every simulated fault kind in ``data['fdi']``.

    Left: detection rate (simulated bars, analytic markers) and correct-isolation rate; right: RMS
    |f error| healthy / faulty / after reconfiguration. One legend per column, under the panels (never on
    the bars).
    """
    kinds = list(data["fdi"])
    fig = new_figure(8.0, 3.0 * len(kinds) + 1.4, layout="constrained")
    names = data["sensors"]
    x = np.arange(len(names))
    left = right = None
    for row, kind in enumerate(kinds):
        f = data["fdi"][kind]
        per = {k: np.array([np.nan if v is None else v for v in vals]) for k, vals in f["per_sensor"].items()}
        ax = fig.add_subplot(len(kinds), 2, 2 * row + 1)
        ax.bar(x - 0.2, per["detection_rate"], 0.4, label="detection (simulated)", color="C0")
        ax.plot(x - 0.2, per["detection_expected"], "k_", ms=10, mew=2, label="detection (analytic)")
        ax.bar(x + 0.2, per["isolation_rate"], 0.4, label="correct isolation | alarm", color="C2")
        ax.set_xticks(x, labels=names, rotation=90, fontsize=7)
        ax.set_ylim(0, 1.05)
        ax.set_yticks(np.linspace(0, 1, 6))
        ax.set_ylabel("rate per sample")
        ax.set_title(f"{kind} fault {f['fault'] / f['sigma']:.3g} sigma; false alarms "
                     f"{f['false_alarm_rate']:.2g} (design {f['false_alarm']:g})", fontsize=9)
        left = ax.get_legend_handles_labels()
        ax = fig.add_subplot(len(kinds), 2, 2 * row + 2)
        ax.bar(x - 0.27, per["error_f_healthy"], 0.27, label="healthy", color="0.6")
        ax.bar(x, per["error_f_faulty"], 0.27, label="faulty, no FDI", color="C3")
        ax.bar(x + 0.27, per["error_f_reconfigured"], 0.27, label="after reconfiguration", color="C2")
        ax.set_xticks(x, labels=names, rotation=90, fontsize=7)
        ax.set_ylabel("RMS |f error| [m/s^2]")
        top = np.nanmax([per["error_f_healthy"], per["error_f_faulty"], per["error_f_reconfigured"]])
        ax.set_ylim(0, 1.08 * top)
        ax.set_title(f"{kind} fault: specific-force error", fontsize=9)
        right = ax.get_legend_handles_labels()
    if left is not None:
        fig.legend(*left, loc="outside lower left", ncol=2, fontsize=7.5, frameon=False)
        fig.legend(*right, loc="outside lower right", ncol=2, fontsize=7.5, frameon=False)
    fig.suptitle(f"{data['name']} ({data.get('status') or '-'}), model {data['model']}: parity GLR test, "
                 f"fault in each sensor (x axis)", fontsize=10)
    return fig


def isolability_price_figure(rows, *, model: str = "6", size: float = 0.035) -> Figure:
    """The price of isolability on the sphere |r| = ``size`` [m] (the normalising length a).

    Top: best GDOP vs N for each minimum parity angle (None: unconstrained) and the bound sqrt(18/N); every
    point sits at its own N (no horizontal offset: a point is never drawn below its bound), series told
    apart by concentric hollow markers of decreasing size. Middle: the price, GDOP / unconstrained GDOP - 1
    [%]. Bottom: the cells without a value, x proven infeasible (Welch bound), o no feasible start found.
    ``rows`` are :class:`~layout_opt.isolability.IsolabilityRow`.
    """
    import math as _m

    import numpy as _np

    fig = new_figure(7.8, 8.0, layout="constrained")
    gs = fig.add_gridspec(3, 1, height_ratios=(5, 2.6, 1.6))
    ax = fig.add_subplot(gs[0])
    axp = fig.add_subplot(gs[1], sharex=ax)
    axs = fig.add_subplot(gs[2], sharex=ax)
    ns = sorted({r.n for r in rows})
    angles = []
    for r in rows:
        if r.angle_deg not in angles:
            angles.append(r.angle_deg)
    nn = _np.linspace(min(ns), max(ns), 200)
    ax.plot(nn, _np.sqrt(18 / nn), color="0.45", lw=1.2, ls="--", label="bound sqrt(18/N)", zorder=1)
    sizes = _np.linspace(120, 22, max(len(angles), 2))
    markers = "os^Dvp"
    for k, ang in enumerate(angles):
        sel = sorted((r for r in rows if r.angle_deg == ang), key=lambda r: r.n)
        ok = [r for r in sel if _m.isfinite(r.gdop)]
        label = "no constraint" if ang is None else f"min parity angle {ang:g} deg"
        colour = f"C{k}"
        mk = markers[k % len(markers)]
        ax.plot([r.n for r in ok], [r.gdop for r in ok], "-", color=colour, lw=0.9, alpha=0.7, zorder=2)
        ax.scatter([r.n for r in ok], [r.gdop for r in ok], s=sizes[k], marker=mk, facecolors="none",
                   edgecolors=colour, linewidths=1.3, label=label, zorder=3)
        priced = [r for r in ok if _m.isfinite(r.price)]
        axp.plot([r.n for r in priced], [100 * (r.price - 1) for r in priced], "-", color=colour, lw=0.9, alpha=0.7)
        axp.scatter([r.n for r in priced], [100 * (r.price - 1) for r in priced], s=0.6 * sizes[k], marker=mk,
                    facecolors="none", edgecolors=colour, linewidths=1.2)
        proven = [r.n for r in sel if not _m.isfinite(r.gdop) and getattr(r, "proven_infeasible", False)]
        unknown = [r.n for r in sel if not _m.isfinite(r.gdop) and not getattr(r, "proven_infeasible", False)]
        if proven:
            axs.scatter(proven, [k] * len(proven), marker="x", color=colour, s=40)
        if unknown:
            axs.scatter(unknown, [k] * len(unknown), marker="o", facecolors="none", edgecolors=colour, s=40)
    ax.set_ylabel(f"best GDOP (model {model}, lever arms / a)")
    ax.set_title(f"Price of isolability on the sphere, a = {1e3 * size:g} mm (the sphere radius)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.tick_params(labelbottom=False)
    axp.set_ylabel("price [%]\n(GDOP / unconstrained - 1)", fontsize=9)
    axp.grid(alpha=0.3)
    axp.tick_params(labelbottom=False)
    axs.set_yticks(range(len(angles)), labels=["none" if a is None else f"{a:g} deg" for a in angles], fontsize=7)
    axs.set_ylim(-0.6, len(angles) - 0.4)
    axs.set_ylabel("no value", fontsize=9)
    axs.set_title("cells without a value: x proven infeasible (Welch bound), o no feasible start found",
                  fontsize=8)
    axs.set_xlabel("N (single-axis accelerometers)")
    axs.set_xticks(ns)
    axs.grid(alpha=0.3)
    return fig
