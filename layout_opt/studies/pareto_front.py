"""The data of a traced Pareto front as committed in ``results/pareto/<name>/``: ``front.json``
(:func:`front_data`, also the dominated points and the reference layouts' values), ``front.csv``
(:func:`front_csv`) and the command's summary (:func:`summary_text`). Builds dicts and strings from a
:class:`~layout_opt.pareto.ParetoResult` and loaded layouts; reads and writes nothing
(``layout-opt pareto`` does, :mod:`layout_opt.cli.pareto`).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..model import Layout
from ..pareto import ParetoResult, angular_error, term_values

__all__ = ["DIGITS", "front_data", "front_csv", "summary_text"]

DIGITS = 9  # significant digits of every float in front.json / front.csv


def _r(x):
    if isinstance(x, float) and math.isfinite(x):
        return float(f"{x:.{DIGITS}g}")
    return x


def _columns(result: ParetoResult) -> list[str]:
    if result.spec.sweep == "size":
        return ["angular_error", "size"]
    return list(result.spec.objectives)


def front_data(result: ParetoResult, references: Sequence[tuple[str, Layout]], setup) -> dict[str, Any]:
    """The front.json mapping (floats rounded to 9 significant digits).

    Parameters
    ----------
    result : ParetoResult
        The traced front (:func:`layout_opt.pareto.trace_front`).
    references : sequence of (file, Layout)
        Reference layouts evaluated on the problem, with the file name recorded for each.
    setup : SensitivitySetup or None
        The installation-error setup of the problem (for the sensitivity and angular-error terms).
    """
    prob = result.problem
    cols = _columns(result)
    points = []
    for k, p in enumerate(result.points):
        points.append({"file": f"layouts/point_{k:02d}.yaml", "method": p.method, "bound": _r(p.bound),
                       "status": p.status, "message": p.message,
                       **{c: _r(p.indices.get(c, p.values.get(c))) for c in cols},
                       "indices": {c: _r(v) for c, v in p.indices.items()}})
    computed = [{"method": p.method, "bound": _r(p.bound), "status": p.status,
                 **{c: _r(p.indices.get(c, p.values.get(c))) for c in cols}} for p in result.computed]
    refs = []
    for file, lay in references:
        entry: dict[str, Any] = {"file": str(file), "name": lay.name, "status": lay.meta.get("status")}
        lprob = prob
        if result.spec.sweep == "n" and lay.n != prob.n:
            try:  # a cost sweep places each reference at its own N
                lprob = dataclasses.replace(prob, n=lay.n)
            except ValueError:
                pass
        if lay.n != lprob.n:
            entry["fits"] = False
            entry["reason"] = f"N = {lay.n}, the problem has N = {prob.n}"
        else:
            vals = term_values(lprob, lay, setup)
            if result.spec.sweep == "size":
                vals["angular_error"] = angular_error(lay, setup, result.spec.noise_sigma, model=prob.model)
                vals["size"] = lay.size
            if result.spec.sweep == "n":
                vals["n"] = float(lay.n)
            entry.update({c: _r(vals.get(c)) for c in cols if c in vals})
            entry["indices"] = {c: _r(v) for c, v in vals.items()}
            try:
                lprob.sphere_param().from_layout(lay)
                entry["on_mount"] = True
            except ValueError as exc:
                entry["on_mount"] = False
                entry["reason"] = f"not on this problem's mount: {exc}"
        refs.append(entry)
    b = prob.bound_indices()
    # fixed-N bounds mean nothing along an N sweep (the bound curve is drawn instead)
    bounds = {} if result.spec.sweep == "n" else {c: _r(b[c]) for c in cols if c in b and c != "sensitivity"}
    return {"problem": prob.to_dict(), "objectives": list(result.spec.objectives), "columns": cols,
            "spec": {"points": result.spec.points, "starts": result.spec.starts, "weighted": result.spec.weighted,
                     "spacing": result.spec.spacing, "refine": result.spec.refine,
                     "seed": result.spec.seed, "values": list(result.spec.values),
                     "noise_sigma": result.spec.noise_sigma},
            "bounds": bounds, "front": points, "computed": computed, "references": refs,
            "notes": list(result.notes)}



def front_csv(data: dict) -> str:
    """front.csv: one row per non-dominated point (objectives, the other indices sorted, method, bound,
    status, layout file)."""
    cols = data["columns"]
    others = sorted({k for p in data["front"] for k in p["indices"]} - set(cols))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols + others + ["method", "bound", "status", "layout_file"])
    for p in data["front"]:
        w.writerow([p[c] for c in cols] + [p["indices"].get(k) for k in others]
                   + [p["method"], p["bound"], p["status"], p["file"]])
    return buf.getvalue()


def summary_text(data: dict, out: str | Path) -> str:
    """The command's summary of a front: points, references and where the files went (``out``)."""
    cols = data["columns"]
    lines = [f"front {data['problem']['name']}: {' vs '.join(cols)}, {len(data['front'])} non-dominated of "
             f"{len(data['computed'])} computed"]
    for p in data["front"]:
        lines.append("  " + ", ".join(f"{c} {p[c]:.6g}" for c in cols) + f"  [{p['method']}, {p['status']}]")
    for r in data["references"]:
        if r.get("indices"):
            lines.append(f"reference {r['name']} ({r['status']}): " + ", ".join(
                f"{c} {r[c]:.6g}" for c in cols if r.get(c) is not None))
    lines.append(f"written: {out}/front.csv, front.json, front.png, gallery.png, layouts/ (point_XX.yaml and its "
                 f"exports point_XX.csv, .mat, .json, .placement.md, .html)")
    return "\n".join(lines)
