"""``layout-opt pareto PROBLEM.yaml [--out DIR]``: a Pareto front of two objectives.

The problem YAML carries a ``pareto:`` section (read here, the rest goes to the problem loader)::

    pareto:
      objectives: [gdop, sensitivity]   # minimise both: the first subject to sweeps of bounds on the second
                                        # (a third term: a grid of bounds on the second and third)
      points: 15                        # epsilon points including the two anchors
      starts: 2                         # random starts per point besides the warm start
      weighted: 0                       # weighted-sum seeding points
      seed: 0
      values: [6, 7, 8]                 # for a sweep objective (n or size) instead of an epsilon sweep
      noise_sigma: 0.01                 # [m/s^2], the size sweep's accelerometer noise
      spacing: linear                   # linear | log: spacing of the epsilon bounds
      reference_starts: false           # true: the references (where on the mount) are extra starts
      refine: 0                         # extra points bisecting the steepest gap of the front

Writes DIR/front.csv (one row per non-dominated point: the objectives named as in the YAML, the other
indices, solver status, the layout file), DIR/front.json (also the dominated points and the reference
layouts), DIR/layouts/point_XX.yaml, DIR/front.png and DIR/gallery.png (three layouts along the front).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from ..config.common import read_yaml_mapping, validate_model
from ..config.layout_file import load_layout
from ..config.problem import problem_from_mapping
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json, write_layout
from ..model import lower_bounds
from ..pareto import SWEEP_ONLY, SWEEPS, TERMS, FrontSpec, ParetoResult, angular_error, term_values, trace_front
from .progress import Progress

HELP = "trace a Pareto front of two objectives (epsilon constraint, warm starts, multi-start)"
DIGITS = 9


class ParetoSection(BaseModel):
    model_config = ConfigDict(extra="forbid")

    objectives: list[str] = Field(min_length=2, max_length=3)
    points: int = Field(default=15, ge=2)
    starts: int = Field(default=2, ge=0)
    weighted: int = Field(default=0, ge=0)
    seed: int = Field(default=0, ge=0)
    values: list[float] = Field(default_factory=list)
    reference_starts: bool = False
    refine: int = Field(default=0, ge=0)
    noise_sigma: float = Field(default=0.0, ge=0)
    spacing: Literal["linear", "log"] = "linear"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("problem", help="problem YAML file with a pareto: section")
    p.add_argument("--out", metavar="DIR", help="result directory (default results/pareto/<name>/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--points", type=int, metavar="K", help="epsilon points (overrides the file)")
    p.add_argument("--starts", type=int, metavar="K", help="random starts per point (overrides the file)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def load_pareto_problem(path: str | Path):
    """(problem, FrontSpec, sensitivity setup or None, reference layout paths, IPOPT options) of a pareto
    problem file."""
    data = read_yaml_mapping(path, what="problem")
    if "pareto" not in data:
        raise InputError("expected a pareto: section (objectives: [a, b], points: K)", file=str(path), key="pareto")
    data = dict(data)
    sec: ParetoSection = validate_model(ParetoSection, data.pop("pareto") or {}, file=str(path),
                                        prefix=("pareto",))  # type: ignore[assignment]
    for i, o in enumerate(sec.objectives):
        if o not in TERMS and o not in SWEEPS and o not in SWEEP_ONLY:
            raise InputError(f"unknown objective {o!r} (terms: {', '.join(TERMS)}; sweeps: {', '.join(SWEEPS)})",
                             file=str(path), key=f"pareto.objectives[{i}]")
    problem, solver = problem_from_mapping(data, file=str(path))
    if solver.name != "ipopt":
        raise InputError("pareto fronts are traced with IPOPT (epsilon bounds as solver parameters); set "
                         "solver.name: ipopt", file=str(path), key="solver.name")
    setup = None
    if data.get("sensitivity") is not None:
        from ..config.sensitivity import sensitivity_from_mapping

        setup = sensitivity_from_mapping(data["sensitivity"], file=str(path)).to_setup()
    if "sensitivity" in sec.objectives or "size" in sec.objectives:
        if setup is None:
            raise InputError("this front needs a sensitivity: section (installation errors)", file=str(path),
                             key="sensitivity")
    try:
        spec = FrontSpec(objectives=tuple(sec.objectives), points=sec.points, starts=sec.starts,
                         weighted=sec.weighted, seed=sec.seed, values=tuple(sec.values),
                         noise_sigma=sec.noise_sigma, spacing=sec.spacing, refine=sec.refine)
    except ValueError as exc:
        raise InputError(str(exc), file=str(path), key="pareto") from None
    if problem.model == "9":
        raise InputError("pareto fronts need a smooth mount; model 9's face patterns are not supported (use model "
                         "6, 11 or 12)", file=str(path), key="model")
    refs = []
    for i, r in enumerate(data.get("references") or []):
        p = Path(path).parent / r
        if not p.is_file():
            raise InputError(f"no such layout file {str(p)!r}", file=str(path), key=f"references[{i}]")
        refs.append(p)
    return problem, spec, setup, refs, dict(solver.options), sec.reference_starts


def run(args: argparse.Namespace) -> int:
    import dataclasses

    problem, spec, setup, refs, options, ref_starts = load_pareto_problem(args.problem)
    out = Path(args.out) if args.out else Path("results") / "pareto" / problem.name
    check_output_dir(out, force=args.force)
    for flag, val, low in (("--points", args.points, 2), ("--starts", args.starts, 0)):
        if val is not None and val < low:
            raise InputError(f"{flag}: expected an integer >= {low}, got {val}")
    if args.points is not None:
        spec = dataclasses.replace(spec, points=args.points)
    if args.starts is not None:
        spec = dataclasses.replace(spec, starts=args.starts)
    extra = tuple(load_layout(p) for p in refs) if ref_starts else ()
    if spec.sweep:  # the points trace_front computes (it reports the exact count as it goes)
        steps = len(spec.values)
    elif len(spec.objectives) == 3:
        steps = 3 + max(2, math.ceil(math.sqrt(spec.points))) ** 2
    else:
        steps = 2 + spec.weighted + max(spec.points - 2, 0) + spec.refine
    bar = Progress(steps, "pareto", unit="points", enabled=not args.quiet)

    def progress(done, total, what):
        bar.total = max(total, 1)
        bar.update(done, note=f"last {what}")

    try:
        with bar:
            result = trace_front(problem, spec, setup=setup, options=options, extra_starts=extra,
                                 progress=progress)
    except ValueError as exc:  # e.g. a problem with several pieces
        raise InputError(str(exc), file=str(args.problem)) from None
    data = front_data(result, refs, setup)
    write_front(out, result, data, force=args.force)
    print(summary_text(data, out))
    return 0


def _r(x):
    if isinstance(x, float) and math.isfinite(x):
        return float(f"{x:.{DIGITS}g}")
    return x


def _columns(result: ParetoResult) -> list[str]:
    if result.spec.sweep == "size":
        return ["angular_error", "size"]
    return list(result.spec.objectives)


def front_data(result: ParetoResult, refs: list[Path], setup) -> dict[str, Any]:
    """The front.json mapping (floats rounded to 9 significant digits)."""
    import dataclasses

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
    references = []
    for path in refs:
        lay = load_layout(path)
        entry: dict[str, Any] = {"file": str(path), "name": lay.name, "status": lay.meta.get("status")}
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
        references.append(entry)
    b = prob.bound_indices()
    # fixed-N bounds mean nothing along an N sweep (the bound curve is drawn instead)
    bounds = {} if result.spec.sweep == "n" else {c: _r(b[c]) for c in cols if c in b and c != "sensitivity"}
    return {"problem": prob.to_dict(), "objectives": list(result.spec.objectives), "columns": cols,
            "spec": {"points": result.spec.points, "starts": result.spec.starts, "weighted": result.spec.weighted,
                     "spacing": result.spec.spacing, "refine": result.spec.refine,
                     "seed": result.spec.seed, "values": list(result.spec.values),
                     "noise_sigma": result.spec.noise_sigma},
            "bounds": bounds, "front": points, "computed": computed, "references": references,
            "notes": list(result.notes)}


def front_csv(data: dict) -> str:
    cols = data["columns"]
    others = sorted({k for p in data["front"] for k in p["indices"]} - set(cols))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols + others + ["method", "bound", "status", "layout_file"])
    for p in data["front"]:
        w.writerow([p[c] for c in cols] + [p["indices"].get(k) for k in others]
                   + [p["method"], p["bound"], p["status"], p["file"]])
    return buf.getvalue()


def write_front(out: Path, result: ParetoResult, data: dict, *, force: bool = False) -> None:
    from ..plots import save_figure
    from ..plots.pareto import front_figure, gallery_figure

    prob = result.problem
    cols = data["columns"]
    curve = None
    if result.spec.sweep == "n":
        import numpy as np

        ns = np.arange(min(result.spec.values), max(result.spec.values) + 1)
        units = "triaxial" if prob.units == "triaxial" else "single"
        curve = (ns, np.array([getattr(lower_bounds(int(k), units=units), cols[0]) for k in ns]))
    with atomic_directory(out, command="pareto", force=force) as tmp:
        tmp = Path(tmp)
        for k, p in enumerate(result.points):
            write_layout(tmp / "layouts" / f"point_{k:02d}.yaml", p.layout.replace(name=f"{prob.name}-point-{k:02d}"))
        atomic_write_text(tmp / "front.json", dump_json(data))
        atomic_write_text(tmp / "front.csv", front_csv(data))
        refs = [r for r in data["references"] if r.get("indices")]
        title = (f"{prob.name}: N = {prob.n} {prob.units} ({prob.axes} axes), a = {prob.size * 1e3:g} mm, "
                 f"model {prob.model}")
        fig = front_figure(tuple(cols), data["front"], data["computed"], references=refs,
                           bounds=data["bounds"], bound_curve=curve, title=title)
        save_figure(fig, tmp / "front.png")
        if result.points:
            idx = sorted({0, len(result.points) // 2, len(result.points) - 1})
            lays = [result.points[i].layout for i in idx]
            caps = [f"point {i:02d}: " + ", ".join(f"{c} {data['front'][i][c]:.4g}" for c in cols) for i in idx]
            save_figure(gallery_figure(lays, caps, title=f"{prob.name}: layouts along the front"),
                        tmp / "gallery.png")


def summary_text(data: dict, out: Path) -> str:
    cols = data["columns"]
    lines = [f"front {data['problem']['name']}: {' vs '.join(cols)}, {len(data['front'])} non-dominated of "
             f"{len(data['computed'])} computed"]
    for p in data["front"]:
        lines.append("  " + ", ".join(f"{c} {p[c]:.6g}" for c in cols) + f"  [{p['method']}, {p['status']}]")
    for r in data["references"]:
        if r.get("indices"):
            lines.append(f"reference {r['name']} ({r['status']}): " + ", ".join(
                f"{c} {r[c]:.6g}" for c in cols if r.get(c) is not None))
    lines.append(f"written: {out}/front.csv, front.json, front.png, gallery.png, layouts/")
    return "\n".join(lines)
