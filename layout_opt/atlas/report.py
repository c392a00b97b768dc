"""Tables of an atlas (CSV, Markdown), its JSON, and the write-up rendered from a template with its numbers.

Everything here is a function of the results (no computation, no files): the CLI writes what it returns.

The write-up template is Markdown with placeholders that are replaced by numbers of the results:

* ``{{cells}}``, ``{{certified}}``, ``{{pending}}``, ``{{largest_gap}}`` (value, family and N),
  ``{{largest_gap_percent}}``, ``{{summary}}`` (a table per family), ``{{skipped}}``, ``{{comparison}}``
  (the reference table's comparison, see :func:`comparison_rows`), ``{{proofs}}`` (cells per proof),
  ``{{cell_minutes}}`` (the cells' computing time, summed, in minutes);
* ``{{cell FAMILY N FIELD [FORMAT]}}`` - one number of one cell; FIELD is a column of :data:`COLUMNS`
  (e.g. ``ub``, ``lb``, ``gap``, ``gap_percent``, ``ub_over_closed_form_percent``), FORMAT a Python format
  spec (default ``.6f`` for numbers);
* ``{{family FAMILY certified|cells|certified_n|open_n|max_gap|max_gap_percent}}``;
* ``{{pct FAMILY_A N_A FIELD_A FAMILY_B N_B FIELD_B}}`` - 100 (a / b - 1), two decimals;
* ``{{grid FIELD N1,N2,... [FORMAT]}}`` - a Markdown table of FIELD, one row per family, one column per N.

An unknown placeholder is an error (ValueError naming it), so a template cannot silently lose a number.
"""

from __future__ import annotations

import csv
import io
import math
import re
from typing import Any

from .cell import CellResult

__all__ = ["COLUMNS", "table_rows", "table_csv", "table_md", "atlas_json", "render_readme", "layout_path",
           "comparison_rows"]

COLUMNS = ("family", "n", "mount", "units", "axes", "model", "ub", "lb", "gap", "gap_percent", "certified",
           "proof", "closed_form", "ub_over_closed_form_percent", "lb_over_closed_form_percent", "strict",
           "leaves", "relaxations", "local_searches", "pruned", "open", "ub_source", "starts", "reached_best",
           "gdop_normalised", "bounding_radius", "layout", "key", "time_s")


def layout_path(r: CellResult) -> str:
    """Where the cell's best layout is written (relative to the output directory)."""
    return f"layouts/{r.family}-n{r.n}.yaml"


def _pct(x: float, ref: float) -> float:
    if not (ref and math.isfinite(x) and math.isfinite(ref)):
        return math.nan
    v = 100.0 * (x - ref) / ref
    return 0.0 if abs(v) < 1e-9 else v  # rounding noise of equal values (no "-0.000")


def table_rows(results) -> list[dict[str, Any]]:
    """One dict per finished cell with the :data:`COLUMNS`."""
    out = []
    for r in results:
        if r is None:
            continue
        nd = r.nodes
        out.append({
            "family": r.family, "n": r.n, "mount": r.mount, "units": r.units, "axes": r.axes, "model": r.model,
            "ub": r.ub, "lb": r.lb, "gap": r.gap, "gap_percent": _pct(r.ub, r.lb), "certified": r.certified,
            "proof": r.proof, "closed_form": r.closed_form,
            "ub_over_closed_form_percent": _pct(r.ub, r.closed_form),
            "lb_over_closed_form_percent": _pct(r.lb, r.closed_form), "strict": bool(r.strict),
            "leaves": nd.get("leaves", 0), "relaxations": nd.get("relaxations", 0),
            "local_searches": nd.get("explored", 0), "pruned": nd.get("pruned", 0), "open": nd.get("open", 0),
            "ub_source": r.incumbent.get("source", ""), "starts": r.incumbent.get("starts", 0),
            "reached_best": r.incumbent.get("reached", 0), "gdop_normalised": r.gdop_normalised,
            "bounding_radius": r.bounding_radius, "layout": layout_path(r) if r.layout is not None else "",
            "key": r.key, "time_s": r.time_s,
        })
    return out


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return f"{v:.10g}"
    return str(v)


def table_csv(results, *, timings: bool = True) -> str:
    cols = [c for c in COLUMNS if timings or c != "time_s"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for row in table_rows(results):
        w.writerow([_fmt(row[c]) for c in cols])
    return buf.getvalue()


def _num(v: float, spec: str = ".6f") -> str:
    return _fmt(v) if not (isinstance(v, float) and math.isfinite(v)) else format(v, spec)


def _families(result) -> list[str]:
    seen: list[str] = []
    for c in result.spec.cells:
        if c.family not in seen:
            seen.append(c.family)
    return seen


def summary_rows(result) -> list[dict[str, Any]]:
    """Per family: cells, certified, pending, the largest gap (absolute and relative to the lower bound)."""
    out = []
    rows = table_rows(result.results)
    for fam in _families(result):
        mine = [r for r in rows if r["family"] == fam]
        total = sum(1 for c in result.spec.cells if c.family == fam)
        worst = max(mine, key=lambda r: r["gap"], default=None)
        out.append({"family": fam, "cells": total, "done": len(mine), "certified": sum(r["certified"] for r in mine),
                    "max_gap": worst["gap"] if worst else math.nan,
                    "max_gap_percent": worst["gap_percent"] if worst else math.nan,
                    "max_gap_n": worst["n"] if worst else None,
                    "certified_n": [r["n"] for r in mine if r["certified"]],
                    "open_n": [r["n"] for r in mine if not r["certified"]],
                    "proofs": sorted({r["proof"] for r in mine})})
    return out


def _summary_md(result) -> str:
    head = "| family | mount / units / axes / model | N | certified | open (gap) | largest gap | proofs |"
    lines = [head, "|---|---|---|---|---|---|---|"]
    rows = table_rows(result.results)
    for s in summary_rows(result):
        mine = [r for r in rows if r["family"] == s["family"]]
        if not mine:
            lines.append(f"| {s['family']} | | | 0 of {s['cells']} (pending) | | | |")
            continue
        r0 = mine[0]
        ns = [r["n"] for r in mine]
        opens = ", ".join(f"{r['n']} ({r['gap_percent']:.2g} %)" for r in mine if not r["certified"]) or "none"
        gap = ("0" if s["max_gap"] <= 1e-6
               else f"{s['max_gap']:.3g} ({s['max_gap_percent']:.3g} %, N = {s['max_gap_n']})")
        pend = f" ({s['cells'] - s['done']} pending)" if s["done"] < s["cells"] else ""
        lines.append(f"| {s['family']} | {r0['mount']} / {r0['units']} / {r0['axes']} / {r0['model']} | "
                     f"{min(ns)}..{max(ns)} | {s['certified']} of {s['done']}{pend} | {opens} | {gap} | "
                     f"{', '.join(s['proofs'])} |")
    return "\n".join(lines)


def table_md(result, *, timings: bool = False) -> str:
    """The atlas as Markdown: a summary, then one table per family."""
    rows = table_rows(result.results)
    n_cert = sum(r["certified"] for r in rows)
    lg = _largest(rows)
    out = [f"# Atlas {result.spec.name}", "", result.spec.description, "",
           f"{len(rows)} of {len(result.spec.cells)} cells computed; {n_cert} certified (UB - LB <= 1e-6); "
           + (f"largest remaining gap {lg['gap']:.3g} ({lg['gap_percent']:.3g} % of LB) at {lg['family']} "
              f"N = {lg['n']}." if lg else "no open cell."), "", _summary_md(result), ""]
    head = ["N", "UB (best)", "LB (proven)", "gap", "gap %", "certified", "proof", "UB vs closed form %",
            "LB vs closed form %", "leaves / relaxed / searched / pruned / open", "layout"]
    if timings:
        head.append("time [s]")
    for fam in _families(result):
        mine = [r for r in rows if r["family"] == fam]
        if not mine:
            continue
        r0 = mine[0]
        out += [f"## {fam}", "", f"{r0['mount']}, {r0['units']} units, {r0['axes']} axes, model {r0['model']}", "",
                "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in mine:
            cells = [str(r["n"]), _num(r["ub"]), _num(r["lb"]), f"{r['gap']:.2e}" if math.isfinite(r["gap"]) else "",
                     _num(r["gap_percent"], ".3f"), "**yes**" if r["certified"] else "no",
                     r["proof"] + (" (strict)" if r["strict"] else ""), _num(r["ub_over_closed_form_percent"], ".3f"),
                     _num(r["lb_over_closed_form_percent"], ".3f"),
                     f"{r['leaves']} / {r['relaxations']} / {r['local_searches']} / {r['pruned']} / {r['open']}",
                     f"[{r['layout'].split('/')[-1]}]({r['layout']})" if r["layout"] else ""]
            if timings:
                cells.append(f"{r['time_s']:.1f}")
            out.append("| " + " | ".join(cells) + " |")
        out.append("")
    if result.spec.skipped:
        out += ["## Not posable", "", "| family | N | why |", "|---|---|---|"]
        out += [f"| {f} | {n} | {why} |" for f, n, why in result.spec.skipped]
        out.append("")
    out += ["UB: the best layout's value (its effective index, evaluated by numpy); LB: a proven lower bound; "
            "certified: UB - LB <= 1e-6. Proofs: closed form (the trace bound of the mount, or its own geometry "
            "bound where larger), relaxation dual "
            "(branch and bound over units per region with rigorously evaluated dual points of the convex "
            "relaxation), piece floors (branch and bound over the problem's pieces, floored by the closed "
            "form and dual cuts), exhaustive (every piece evaluated exactly); (strict): the closed form is "
            "provably not attained (2-design argument), the size of the gap is not proven. Leaves: the discrete "
            "pieces or count vectors of the branch and bound; relaxed: relaxations solved; searched: local "
            "searches; pruned: leaves whose bound reaches the best value."]
    return "\n".join(out) + "\n"


def _largest(rows):
    open_rows = [r for r in rows if not r["certified"]]
    return max(open_rows, key=lambda r: r["gap"], default=None)


def atlas_json(result) -> dict:
    """Every cell (finished ones with all their data, pending ones by name) and the run's facts."""
    cells = []
    for cell, r in zip(result.spec.cells, result.results, strict=True):
        if r is None:
            cells.append({"family": cell.family, "n": cell.n, "key": cell.key, "pending": True})
        else:
            d = r.to_dict()
            d.pop("layout")
            d["layout_file"] = layout_path(r)
            cells.append(d)
    return {"name": result.spec.name, "description": result.spec.description, "source": result.spec.source,
            "cells": cells, "skipped": [{"family": f, "n": n, "reason": w} for f, n, w in result.spec.skipped],
            "families": [{"label": f.label, "set": f.settings, "note": f.note} for f in result.spec.families]}


def comparison_rows(result, reference: list[dict], mapping: dict[str, str], *, column: str = "gdop"):
    """The reference table's rows (e.g. the design-card sweep's table.csv as dicts) next to the atlas cells
    of the mapped families: family, N, reference value, atlas UB, UB - reference."""
    rows = {(r["family"], r["n"]): r for r in table_rows(result.results)}
    out = []
    for ref in reference:
        fam = mapping.get(ref["family"])
        if fam is None:
            continue
        n = int(ref["n"])
        mine = rows.get((fam, n))
        val = float(ref[column])
        rc = ref.get("certified")
        out.append({"reference_family": ref["family"], "family": fam, "n": n, "reference": val,
                    "reference_certified": rc in (True, "true", "True"),
                    "ub": mine["ub"] if mine else math.nan, "certified": bool(mine and mine["certified"]),
                    "difference": (mine["ub"] - val) if mine else math.nan})
    return out


def _comparison_md(rows) -> str:
    if not rows:
        return "(no reference table)"
    lines = ["| reference family | atlas family | N | reference | certified there | atlas UB | certified here | "
             "atlas - reference |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['reference_family']} | {r['family']} | {r['n']} | {r['reference']:.6f} | "
                     f"{'yes' if r['reference_certified'] else 'no'} | {_num(r['ub'])} | "
                     f"{'yes' if r['certified'] else 'no'} | {r['difference']:.2e} |")
    better = sum(1 for r in rows if r["difference"] < -1e-9)
    worse = sum(1 for r in rows if r["difference"] > 1e-9)
    lines += ["", f"{len(rows)} cells compared: {better} better in the atlas, {worse} worse, "
                  f"{len(rows) - better - worse} equal (within 1e-9); certified: "
                  f"{sum(r['certified'] for r in rows)} here, {sum(r['reference_certified'] for r in rows)} there."]
    return "\n".join(lines)


_PCT = re.compile(r"\{\{\s*pct\s+(\S+)\s+(\d+)\s+(\w+)\s+(\S+)\s+(\d+)\s+(\w+)\s*\}\}")
_GRID = re.compile(r"\{\{\s*grid\s+(\w+)\s+([\d,]+)(?:\s+(\S+))?\s*\}\}")
_CELL = re.compile(r"\{\{\s*cell\s+(\S+)\s+(\d+)\s+(\w+)(?:\s+(\S+))?\s*\}\}")
_FAM = re.compile(r"\{\{\s*family\s+(\S+)\s+(\w+)\s*\}\}")
_NAMED = re.compile(r"\{\{\s*(\w+)\s*\}\}")


def render_readme(template: str, result, *, comparison: list[dict] | None = None) -> str:
    """The template with every placeholder replaced (see the module docstring)."""
    rows = table_rows(result.results)
    by = {(r["family"], r["n"]): r for r in rows}
    fams = {s["family"]: s for s in summary_rows(result)}

    def cell(m):
        fam, n, field, spec = m.group(1), int(m.group(2)), m.group(3), m.group(4)
        if field not in COLUMNS:
            raise ValueError(f"unknown cell field {field!r} in {m.group(0)}")
        r = by.get((fam, n))
        if r is None:
            if not any(c.family == fam and c.n == n for c in result.spec.cells):
                raise ValueError(f"no cell {fam} N = {n} in the atlas ({m.group(0)})")
            return "(pending)"
        v = r[field]
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, float):
            return _num(v, spec or ".6f")
        return format(v, spec) if spec else str(v)

    def value(fam, n, field, where):
        if field not in COLUMNS:
            raise ValueError(f"unknown cell field {field!r} in {where}")
        r = by.get((fam, n))
        if r is None and not any(c.family == fam and c.n == n for c in result.spec.cells):
            raise ValueError(f"no cell {fam} N = {n} in the atlas ({where})")
        return None if r is None else r[field]

    def pct(m):
        a = value(m.group(1), int(m.group(2)), m.group(3), m.group(0))
        b = value(m.group(4), int(m.group(5)), m.group(6), m.group(0))
        if a is None or b is None:
            return "(pending)"
        return f"{100.0 * (a / b - 1.0):+.2f} %"

    def grid(m):
        field, ns, spec = m.group(1), [int(x) for x in m.group(2).split(",") if x], m.group(3) or ".4f"
        if field not in COLUMNS:
            raise ValueError(f"unknown cell field {field!r} in {m.group(0)}")
        lines = ["| family | " + " | ".join(f"N = {n}" for n in ns) + " |", "|---|" + "---|" * len(ns)]
        for fam in _families(result):
            vals = []
            for n in ns:
                r = by.get((fam, n))
                v = None if r is None else r[field]
                vals.append("" if v is None else (_num(v, spec) if isinstance(v, float) else str(v)))
            lines.append(f"| {fam} | " + " | ".join(vals) + " |")
        return "\n".join(lines)

    def family(m):
        fam, field = m.group(1), m.group(2)
        if fam not in fams:
            raise ValueError(f"no family {fam!r} in the atlas ({m.group(0)})")
        s = fams[fam]
        if field == "certified":
            return f"{s['certified']} of {s['done']}"
        if field in ("certified_n", "open_n"):
            return ", ".join(map(str, s[field])) or "none"
        if field in ("cells",):
            return str(s["cells"])
        if field in ("max_gap", "max_gap_percent"):
            return _num(s[field], ".3g")
        raise ValueError(f"unknown family field {field!r} in {m.group(0)}")

    lg = _largest(rows)
    proofs: dict[str, int] = {}
    for r in rows:
        proofs[r["proof"]] = proofs.get(r["proof"], 0) + 1
    named = {
        "cells": str(len(rows)), "certified": str(sum(r["certified"] for r in rows)),
        "pending": str(result.pending),
        "largest_gap": (f"{lg['gap']:.3g} at {lg['family']} N = {lg['n']}" if lg else "none"),
        "largest_gap_percent": (f"{lg['gap_percent']:.3g} %" if lg else "0 %"),
        "summary": _summary_md(result),
        "skipped": "\n".join(f"* {f}, N = {n}: {w}" for f, n, w in result.spec.skipped) or "none",
        "comparison": _comparison_md(comparison or []),
        "proofs": ", ".join(f"{k}: {v}" for k, v in sorted(proofs.items())),
        "cell_minutes": f"{sum(r['time_s'] for r in rows) / 60:.0f}",
    }

    def name(m):
        key = m.group(1)
        if key not in named:
            raise ValueError(f"unknown placeholder {m.group(0)}")
        return named[key]

    text = _PCT.sub(pct, template)
    text = _GRID.sub(grid, text)
    text = _CELL.sub(cell, text)
    text = _FAM.sub(family, text)
    return _NAMED.sub(name, text)
