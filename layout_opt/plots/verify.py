"""Figures of the verification side: multi-start success with random vs relaxation-seeded starts."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["starts_study_figure"]


def starts_study_figure(study: dict) -> Figure:
    """End values of every start (sorted) for both groups, the best value and the bounds (log gap panel).

    ``study`` is the ``starts`` mapping of results/verify/relaxation.json.
    """
    fig = new_figure(10.0, 4.2)
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    best = study["best"]
    for key, label, colour, mk in (("random", "random starts", "tab:orange", "o"),
                                   ("relaxation", "relaxation-seeded starts", "tab:blue", "s")):
        vals = sorted(v if v is not None and math.isfinite(v) else math.nan for v in study[key]["values"])
        xs = np.arange(1, len(vals) + 1)
        n_ok = study[key]["successes"]
        ax.plot(xs, vals, mk, color=colour, label=f"{label}: {n_ok}/{len(vals)} reach the best", ms=6)
        gaps = [max(v - best, 1e-16) if math.isfinite(v) else math.nan for v in vals]
        ax2.semilogy(xs, gaps, mk, color=colour, label=label, ms=6)
    ax.axhline(best, color="k", ls="--", lw=1, label=f"best end value {best:.6f}")
    if study.get("closed_form") is not None:
        ax.axhline(study["closed_form"], color="tab:red", ls=":", lw=1,
                   label=f"closed-form bound {study['closed_form']:.6f} (not attained)")
    ax2.axhline(study["tol"], color="tab:green", ls=":", lw=1.2, label=f"success tolerance {study['tol']:g}")
    ax.set_ylabel(f"{study['objective']} (model {study['model']})")
    ax2.set_ylabel("end value - best (floored at 1e-16)")
    for a in (ax, ax2):
        a.set_xlabel("start (sorted by end value)")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{study['problem']}: {study['solver']}, {study['starts']} starts per group; relaxation starts = "
                 f"rounded selection + {study['sigma']:g} N(0, 1) in theta", fontsize=10)
    return fig
