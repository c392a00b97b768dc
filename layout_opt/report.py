"""Plain-data reports of evaluations (the JSON vocabulary of ``evaluate --json``), and text tables.

Pure: builds dicts and strings, writes nothing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .model import MODELS, Evaluation, Indices, ModelReport, decoder, lower_bounds, noise_sigma

__all__ = ["evaluation_dict", "model_dict", "evaluation_table", "fmt"]


def layout_units(lay) -> str:
    """The unit kind of a layout from its file's ``units`` grouping: 'triaxial' (every group an orthonormal
    triad at one point), 'dual' (every group two orthogonal axes at one point), else 'single'. Only
    triads change the closed-form bound (docs/math.md); dual units have the single-axis bound."""
    groups = lay.meta.get("units") or []
    if not groups or sum(len(g) for g in groups) != lay.n or len({len(g) for g in groups}) != 1:
        return "single"
    k = len(groups[0])
    if k not in (2, 3):
        return "single"
    idx = {nm: i for i, nm in enumerate(lay.names)}
    for g in groups:
        u = lay.axes[[idx[nm] for nm in g]]
        p = lay.positions[[idx[nm] for nm in g]]
        if not (np.allclose(u @ u.T, np.eye(k), atol=1e-9) and np.allclose(p, p[0], atol=1e-12)):
            return "single"
    return "triaxial" if k == 3 else "dual"


def layout_bounds(lay) -> Indices:
    """The closed-form lower bounds for the layout's radius ratio rho = max |r_i| / a and unit kind.

    rho^2 N = 0 (every sensor at the origin, or rho so small that its square underflows) leaves w' without
    any lever arm: its bound and GDOP's are infinite, p''GDOP's is 3 / sqrt(N) as for any rho.
    """
    rho = lay.bounding_radius / lay.size
    units = layout_units(lay)
    if rho * rho * lay.n > 0:
        return lower_bounds(lay.n, radius_ratio=rho, units=units)
    p = lower_bounds(lay.n, radius_ratio=1.0, units=units).p_gdop
    return Indices(p, math.inf, math.inf, "every sensor at the origin: no lever arm, w' is not observable")


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def model_dict(rep: ModelReport) -> dict[str, Any]:
    """One model's entry of ``evaluate --json`` ``models``."""
    ok = rep.indices
    return {
        "p_gdop": _num(ok.p_gdop),
        "w_gdop": _num(ok.w_gdop),
        "gdop": _num(ok.gdop),
        "p_gain": _num(rep.p_gain),
        "w_gain": _num(rep.w_gain),
        "rank": rep.rank,
        "redundancy": rep.redundancy,
        "valid": rep.valid,
        "reason": rep.reason,
        "unknowns": list(rep.unknowns),
        "identifiable": dict(zip(rep.unknowns, rep.identifiable, strict=True)),
        "motion_identifiable": rep.motion_identifiable,
        "misspecification": rep.misspecification,
        "nuisance": {
            "rank": rep.nuisance_rank,
            "singular_values": list(rep.nuisance_singular_values),
            "condition": _num(rep.nuisance_condition),
        },
    }


def evaluation_dict(
    ev: Evaluation,
    *,
    model: str | None = None,
    noise_density: float | None = None,
    bandwidth: float | None = None,
) -> dict[str, Any]:
    """The whole ``evaluate --json`` object.

    ``model`` adds the decoder of that model (physical units, rows in ``unknowns`` order);
    ``noise_density`` [ug/sqrt(Hz)] with ``bandwidth`` [Hz] adds each model's 1-sigma output noise.
    """
    lay = ev.layout
    rho = lay.bounding_radius / lay.size
    units = layout_units(lay)
    bound = layout_bounds(lay)
    out: dict[str, Any] = {
        "name": lay.name,
        "n": lay.n,
        "size": lay.size,
        "bounding_radius": lay.bounding_radius,
        "source": lay.meta.get("source"),
        "status": lay.meta.get("status"),
        "p_gdop": _num(ev.paper.p_gdop),
        "w_gdop": _num(ev.paper.w_gdop),
        "gdop": _num(ev.paper.gdop),
        "reason": ev.paper.reason,
        "bounds": {
            "radius_ratio": rho,
            "units": units,
            "p_gdop": _num(bound.p_gdop),
            "w_gdop": _num(bound.w_gdop),
            "gdop": _num(bound.gdop),
        },
        "rank_rtol": ev.rtol,
        "models": {name: model_dict(rep) for name, rep in ev.models.items()},
    }
    if noise_density is not None and bandwidth is not None:
        out["noise"] = {
            "density_ug_per_sqrt_hz": noise_density,
            "bandwidth_hz": bandwidth,
            "models": {
                name: {k: _num(v) for k, v in noise_sigma(
                    rep, size=lay.size, density_ug=noise_density, bandwidth_hz=bandwidth).items()}
                for name, rep in ev.models.items()
            },
        }
    if model is not None:
        out["model"] = model
        out["unknowns"] = list(MODELS[model].unknowns)
        dec = decoder(lay, model, rtol=ev.rtol)
        # round-off of the pseudo-inverse (~1e-17) shown as exact zeros
        dec[np.abs(dec) < 1e-13 * max(np.max(np.abs(dec)), 1e-300)] = 0.0
        out["decoder"] = dec.tolist()
        out["sensors"] = list(lay.names)
    return out


def fmt(x: float | None, digits: int = 4) -> str:
    """A number for tables: fixed digits, 'inf' for non-finite."""
    if x is None or not math.isfinite(x):
        return "inf"
    return f"{x:.{digits}f}"


def evaluation_table(ev: Evaluation, *, noise: dict | None = None, headline: str | None = None) -> str:
    """Readable text report of an evaluation; ``headline`` (one line) follows the paper's indices."""
    lay = ev.layout
    lines = [
        f"layout {lay.name}: N = {lay.n}, a = {lay.size:g} m, bounding radius {lay.bounding_radius:g} m"
        + (f"  [{lay.meta['status']}]" if lay.meta.get("status") else ""),
    ]
    if lay.meta.get("source"):
        lines.append(f"source: {lay.meta['source']}")
    units = layout_units(lay)
    b = layout_bounds(lay)
    lines.append(
        f"paper's 6-column indices (Eq. 14-18, w' normalised by a):  p''GDOP {fmt(ev.paper.p_gdop)}   "
        f"w'GDOP {fmt(ev.paper.w_gdop)}   GDOP {fmt(ev.paper.gdop)}"
    )
    lines.append(
        f"lower bounds for |r| <= {lay.bounding_radius / lay.size:.4g} a ({units}):  p''GDOP {fmt(b.p_gdop)}   "
        f"w'GDOP {fmt(b.w_gdop)}   GDOP {fmt(b.gdop)}"
    )
    if ev.paper.reason:
        lines.append(f"  note: {ev.paper.reason}")
    if b.reason:
        lines.append(f"  note: {b.reason}")
    if headline:
        lines.append(headline)
    lines.append("")
    head = f"{'model':>5} {'valid':>5} {'rank':>4} {'redund':>6} {'p_gdop':>8} {'w_gdop':>8} {'gdop':>8}" \
           f" {'p_gain':>8} {'w_gain':>8} {'nuis.rank':>9} {'nuis.cond':>9}"
    lines.append("effective (model-aware) indices; p_gain/w_gain: per-output noise gain of the joint decoder")
    lines.append(head)
    for name, rep in ev.models.items():
        ind = rep.indices
        lines.append(
            f"{name:>5} {'yes' if rep.valid else 'NO':>5} {rep.rank:>4} {rep.redundancy:>6} "
            f"{fmt(ind.p_gdop):>8} {fmt(ind.w_gdop):>8} {fmt(ind.gdop):>8} {fmt(rep.p_gain):>8} "
            f"{fmt(rep.w_gain):>8} {rep.nuisance_rank:>9} {fmt(rep.nuisance_condition, 2):>9}"
        )
    notes = [(name, rep.reason) for name, rep in ev.models.items() if rep.reason]
    if notes:
        lines.append("")
        for name, reason in notes:
            lines.append(f"model {name}: {reason}")
    if noise:
        lines.append("")
        lines.append(
            f"noise {noise['density_ug_per_sqrt_hz']:g} ug/sqrt(Hz) over {noise['bandwidth_hz']:g} Hz "
            f"(reading sigma {next(iter(noise['models'].values()))['reading_sigma']:.3g} m/s^2):"
        )
        for name, nz in noise["models"].items():
            p = nz["p_sigma"]
            w = nz["w_sigma"]
            ptxt = f"{p:.3g} m/s^2" if p is not None else "not resolvable"
            wtxt = f"{w:.3g} rad/s^2" if w is not None else "not resolvable"
            lines.append(f"  model {name:>2}: p'' {ptxt:>16}   w' {wtxt:>18}")
    return "\n".join(lines)
