"""Figures of the estimation-aware design study (layout_opt.studies.crb): worst cases vs omega0, omega_index maps."""

from __future__ import annotations

import math

import numpy as np
from matplotlib import colormaps, colors
from matplotlib.figure import Figure

from . import new_figure

__all__ = ["crb_vs_omega_figure", "omega_index_maps_figure"]

_LABELS = {
    "optimum": "crb_worst optimum (exchange loop)",
    "gdop_family_best": "best GDOP-optimal layout (GDOP at its bound)",
    "gdop_card": "design card's GDOP optimum (a GDOP-optimal layout)",
    "triads": "tetra-triads-12 (isotropic triads)",
}


def crb_vs_omega_figure(data: dict) -> Figure:
    """Left: true worst-case crb_worst [SI] vs omega0 per layout (the paper's is infinite: noted). Right: how the
    optimum leaves the GDOP-optimal family: its GDOP excess over sqrt(18/N) and its axes' radial component
    |u.r|/a vs omega0, with the bisection bracket of the transition shaded."""
    fig = new_figure(12.5, 4.8)
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    rows = data["rows"]
    w = np.array([r["omega0"] for r in rows])
    styles = {"optimum": ("C0", "o", "-"), "gdop_family_best": ("C1", "s", "--"), "gdop_card": ("C2", "^", ":"),
              "triads": ("C3", "D", "-.")}
    for key, (c, m, ls) in styles.items():
        v = np.array([r[key]["crb_worst"] for r in rows])
        ax.plot(w, v, ls, color=c, marker=m, markersize=5, label=_LABELS[key])
    curve = data.get("lower_bound_curve") or [{"omega0": r["omega0"], **r["lower_bound"]} for r in rows]
    wc = np.array([c["omega0"] for c in curve])
    ax.plot(wc, [c["crb_worst"] for c in curve], "-", color="k", linewidth=1,
            label="closed-form lower bound (crb_worst_lower_bound)")
    ax.plot([], [], " ", label="paper-spherical-12: infinite at every omega0 (blind)")
    ax.set_yscale("log")
    ax.set_xlabel("omega0 = |omega| [rad/s]")
    ax.set_ylabel("crb_worst [SI]")
    ax.set_title("crb_worst = max over directions of tr CRB_f + tr CRB_alpha + tr CRB_omega", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")

    opt = [r["optimum"] for r in rows]
    steps = data.get("transition", {}).get("steps", [])
    ws = np.array([s["omega0"] for s in steps])
    ex = np.array([o["gdop_excess"] for o in opt])
    tl = np.array([o["tilt_mean"] for o in opt])
    order = np.argsort(np.concatenate([w, ws]))
    w_all = np.concatenate([w, ws])[order]
    ex_all = np.concatenate([ex, [s["gdop_excess"] for s in steps]])[order]
    tl_all = np.concatenate([tl, [s["tilt_mean"] for s in steps]])[order]
    ax2.plot(w_all, tl_all, "-o", color="C0", markersize=4, label="optimum: mean |u.r| / a (axis tilt out of the "
                                                                  "tangent plane, sin)")
    ax2.plot(w_all, np.maximum(ex_all, 1e-9) * 10, "-s", color="C4", markersize=4,
             label="optimum: 10 x (GDOP / sqrt(18/N) - 1)")
    ax2.plot(wc, [c["tilt"] for c in curve], "--", color="k", linewidth=1,
             label="tilt sqrt(x*) rewarded by the lower bound")
    fam = np.array([r["gdop_family_best"]["gdop_excess"] for r in rows])
    ax2.plot(w, np.maximum(fam, 1e-9) * 10, ":", color="C1", label="best GDOP-optimal: 10 x GDOP excess (constraint)")
    br = data.get("transition", {}).get("bracket")
    if br:
        ax2.axvspan(br[0], br[1], color="0.85", zorder=0, label=f"leaves the GDOP family below omega0 in "
                                                                f"[{br[0]:.3f}, {br[1]:.3f}]")
    ax2.set_xlabel("omega0 [rad/s]")
    ax2.set_ylabel("dimensionless")
    ax2.set_title("where the optimum leaves the GDOP-optimal family", fontsize=10)
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7, loc="upper right")
    s = data["settings"]
    fig.suptitle(f"N = {s['n']} single free axes on the sphere a = {s['size'] * 1000:g} mm, sigma = {s['sigma']:g} "
                 f"m/s^2, unit weights (SI)", fontsize=11)
    return fig


def omega_index_maps_figure(maps: dict, *, titles: dict | None = None, vmax: float | None = None) -> Figure:
    """omega_index over the sphere of omega directions, one Mollweide (equal-area) panel per layout.

    ``maps``: name -> {"lon_edges", "lat_edges", "omega_index" (n_lat, n_lon), "blind_directions" (k, 3)} as from
    :func:`layout_opt.studies.crb.omega_index_map`. One logarithmic colour scale for all panels; directions whose
    value exceeds ``vmax`` (default: 30 x the largest finite minimum) are drawn in the "over" colour, exact blind
    directions as white crosses (with their antipodes). Longitude = atan2(d_y, d_x), latitude = asin(d_z).
    """
    titles = titles or {}
    names = list(maps)
    finite_min = [float(np.min(m["omega_index"][np.isfinite(m["omega_index"])])) for m in maps.values()]
    vmin = min(finite_min)
    vmax = vmax or 30 * max(finite_min)
    cmap = colormaps["viridis"].with_extremes(over="#b2182b", bad="#b2182b")
    norm = colors.LogNorm(vmin=vmin, vmax=vmax)
    cols = 2 if len(names) <= 4 else 3
    rws = math.ceil(len(names) / cols)
    fig = new_figure(5.2 * cols, 3.2 * rws + 0.8)
    mesh = None
    for i, name in enumerate(names):
        m = maps[name]
        ax = fig.add_subplot(rws, cols, i + 1, projection="mollweide")
        v = np.ma.masked_invalid(np.where(np.isinf(m["omega_index"]), np.nan, m["omega_index"]))
        mesh = ax.pcolormesh(m["lon_edges"], m["lat_edges"], v, cmap=cmap, norm=norm, shading="flat",
                             rasterized=True)
        bd = np.asarray(m.get("blind_directions", np.zeros((0, 3)))).reshape(-1, 3)
        if len(bd):
            bd = np.concatenate([bd, -bd])
            ax.plot(np.arctan2(bd[:, 1], bd[:, 0]), np.arcsin(np.clip(bd[:, 2], -1, 1)), "x", color="white",
                    markersize=6, markeredgewidth=1.5)
        fin = m["omega_index"][np.isfinite(m["omega_index"])]
        ax.set_title(f"{titles.get(name, name)}\nomega_index: min {fin.min():.3g}, max on grid {fin.max():.3g}",
                     fontsize=8)
        ax.tick_params(labelsize=6)
        ax.grid(True, alpha=0.4)
    cb = fig.colorbar(mesh, ax=fig.axes, orientation="horizontal", fraction=0.05, pad=0.06, extend="max")
    cb.set_label("omega_index = a^2 |omega|^2 tr CRB_omega / sigma^2 (independent of |omega|); red: above "
                 f"{vmax:.3g} or blind; x: blind directions found by the search (samples of the blind set)", fontsize=8)
    return fig
