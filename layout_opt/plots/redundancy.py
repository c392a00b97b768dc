"""Figures of the redundancy analysis: parity-vector angles, GDOP after failures, FDI rates.

Each function takes plain data (the dicts of :func:`layout_opt.redundancy.report_dict` or a
:class:`~layout_opt.redundancy.ParityAnalysis`) and returns a Figure; nothing is shown or written.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["parity_angle_figure", "failure_figure", "fdi_figure"]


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
    """Worst and mean GDOP over solvable failure patterns, and the solvable fraction, against k.

    ``data`` is a :func:`~layout_opt.redundancy.report_dict` (keys ``failures``, ``gdop``, ...).
    """
    rows = data["failures"]
    ks = [0] + [r["k"] for r in rows]
    worst = [data["gdop"]] + [r["worst_gdop"] for r in rows]
    mean = [data["gdop"]] + [r["mean_gdop"] for r in rows]
    frac = [1.0] + [r["solvable"] / r["evaluated"] for r in rows]
    fig = new_figure(7.0, 4.2)
    ax = fig.add_subplot(1, 1, 1)

    def finite(v):
        return [np.nan if (x is None or not math.isfinite(x)) else x for x in v]

    ax.plot(ks, finite(worst), "o-", color="C3", label="worst GDOP over solvable patterns")
    ax.plot(ks, finite(mean), "s--", color="C0", label="mean GDOP over solvable patterns")
    ax.set_xlabel("number of failed sensors k")
    ax.set_ylabel("effective GDOP (dimensionless)")
    if len(ks) <= 30:
        ax.set_xticks(ks)
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.bar(ks, frac, color="0.6", alpha=0.35, width=0.6, label="solvable fraction of patterns")
    ax2.set_ylabel("solvable fraction of the C(N, k) patterns")
    ax2.set_ylim(0, 1.05)
    ax.set_zorder(ax2.get_zorder() + 1)
    ax.patch.set_visible(False)
    ax.axvline(data["tolerates"] + 0.5, color="k", lw=0.8, ls=":")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=8)
    ax.set_title(f"{data['name']} ({data.get('status') or '-'}), model {data['model']}: "
                 f"tolerates any {data['tolerates']} failure(s)", fontsize=10)
    return fig


def fdi_figure(data: dict) -> Figure:
    """Per-sensor FDI results of every simulated fault kind in ``data['fdi']``.

    Top: detection rate (simulated bars, analytic markers) and correct-isolation rate; bottom: RMS
    |f error| healthy / faulty / after reconfiguration.
    """
    kinds = list(data["fdi"])
    fig = new_figure(8.0, 3.2 * len(kinds) + 1.0)
    names = data["sensors"]
    x = np.arange(len(names))
    for row, kind in enumerate(kinds):
        f = data["fdi"][kind]
        per = {k: np.array([np.nan if v is None else v for v in vals]) for k, vals in f["per_sensor"].items()}
        ax = fig.add_subplot(len(kinds), 2, 2 * row + 1)
        ax.bar(x - 0.2, per["detection_rate"], 0.4, label="detection (simulated)", color="C0")
        ax.plot(x - 0.2, per["detection_expected"], "k_", ms=10, mew=2, label="detection (analytic)")
        ax.bar(x + 0.2, per["isolation_rate"], 0.4, label="correct isolation | alarm", color="C2")
        ax.set_xticks(x, labels=names, rotation=90, fontsize=7)
        ax.set_ylim(0, 1.45)
        ax.set_yticks(np.linspace(0, 1, 6))
        ax.set_ylabel("rate per sample")
        ax.set_title(f"{kind} fault {f['fault'] / f['sigma']:.3g} sigma; false alarms "
                     f"{f['false_alarm_rate']:.2g} (design {f['false_alarm']:g})", fontsize=9)
        ax.legend(fontsize=7, loc="upper center", ncol=2)
        ax = fig.add_subplot(len(kinds), 2, 2 * row + 2)
        ax.bar(x - 0.27, per["error_f_healthy"], 0.27, label="healthy", color="0.6")
        ax.bar(x, per["error_f_faulty"], 0.27, label="faulty, no FDI", color="C3")
        ax.bar(x + 0.27, per["error_f_reconfigured"], 0.27, label="after reconfiguration", color="C2")
        ax.set_xticks(x, labels=names, rotation=90, fontsize=7)
        ax.set_ylabel("RMS |f error| [m/s^2]")
        top = np.nanmax([per["error_f_healthy"], per["error_f_faulty"], per["error_f_reconfigured"]])
        ax.set_ylim(0, 1.4 * top)
        ax.set_title(f"{kind} fault: specific-force error", fontsize=9)
        ax.legend(fontsize=7, loc="upper center", ncol=3)
    fig.suptitle(f"{data['name']} ({data.get('status') or '-'}), model {data['model']}: parity GLR test, "
                 f"fault in each sensor (x axis)", fontsize=10)
    fig.tight_layout()
    return fig


def isolability_price_figure(rows, *, model: str = "6"):
    """Best GDOP vs N for each minimum parity angle (None: unconstrained), with the bound sqrt(18/N); at the
    top, crosses mark cells proven infeasible and hollow circles cells where no start satisfied the constraint."""
    import math as _m

    import numpy as _np

    from . import new_figure

    fig = new_figure(7.5, 4.8)
    ax = fig.add_subplot(1, 1, 1)
    ns = sorted({r.n for r in rows})
    angles = []
    for r in rows:
        if r.angle_deg not in angles:
            angles.append(r.angle_deg)
    nn = _np.linspace(min(ns), max(ns), 200)
    ax.plot(nn, _np.sqrt(18 / nn), color="0.6", lw=1, ls="--", label="bound sqrt(18/N)")
    top = max(r.gdop for r in rows if _m.isfinite(r.gdop)) * 1.05
    for k, ang in enumerate(angles):
        sel = [r for r in rows if r.angle_deg == ang]
        ok = [r for r in sel if _m.isfinite(r.gdop)]
        proven = [r for r in sel if not _m.isfinite(r.gdop) and getattr(r, "proven_infeasible", False)]
        unknown = [r for r in sel if not _m.isfinite(r.gdop) and not getattr(r, "proven_infeasible", False)]
        label = "no constraint" if ang is None else f"min parity angle {ang:g} deg"
        off = 0.06 * (k - (len(angles) - 1) / 2)
        ax.plot([r.n + off for r in ok], [r.gdop for r in ok], marker="o", ms=4, lw=1, label=label)
        color = ax.lines[-1].get_color()
        if proven:
            ax.scatter([r.n + off for r in proven], [top] * len(proven), marker="x", color=color)
        if unknown:
            ax.scatter([r.n + off for r in unknown], [top] * len(unknown), marker="o", facecolors="none",
                       edgecolors=color)
    ax.set_xlabel("N (single-axis accelerometers)")
    ax.set_ylabel(f"best GDOP (model {model}, w' normalised by a)")
    ax.set_title("Price of isolability on the sphere\n"
                 "(at the top: x proven infeasible (Welch bound), o no feasible start found)", fontsize=10)
    ax.set_xticks(ns)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig
