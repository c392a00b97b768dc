"""``layout-opt pareto PROBLEM.yaml [--out DIR]``: a Pareto front of two objectives.

The problem YAML carries a ``pareto:`` section (its keys, schema and loader: :mod:`layout_opt.config.pareto`;
the front's data: :mod:`layout_opt.studies.pareto_front`; this module traces, writes and prints).

Writes DIR/front.csv (one row per non-dominated point: the objectives named as in the YAML, the other
indices, solver status, the layout file), DIR/front.json (also the dominated points and the reference
layouts), DIR/layouts/point_XX.yaml, DIR/front.png and DIR/gallery.png (three layouts along the front).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..config.common import check_design_size
from ..config.layout_file import load_layout
from ..config.pareto import load_pareto_problem
from ..config.problem import MAX_COUNT
from ..errors import InputError, short_repr
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from ..model import lower_bounds
from ..pareto import ParetoResult, trace_front
from ..studies.pareto_front import front_csv, front_data, summary_text
from .export import write_layout_and_exports
from .progress import Progress

HELP = "trace a Pareto front of two objectives (epsilon constraint, warm starts, multi-start)"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("problem", help="problem YAML file with a pareto: section")
    p.add_argument("--out", metavar="DIR", help="result directory (default results/pareto/<name>/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--points", type=int, metavar="K", help="epsilon points (overrides the file)")
    p.add_argument("--starts", type=int, metavar="K", help="random starts per point (overrides the file)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def run(args: argparse.Namespace) -> int:
    import dataclasses

    problem, spec, setup, refs, solver, ref_starts = load_pareto_problem(args.problem)
    check_design_size(problem.n, command="pareto", file=args.problem)
    if spec.sweep == "n":
        check_design_size(int(max(spec.values)), command="pareto", file=args.problem, key="pareto.values")
    out = Path(args.out) if args.out else Path("results") / "pareto" / problem.name
    check_output_dir(out, force=args.force)
    for flag, val, low in (("--points", args.points, 2), ("--starts", args.starts, 0)):
        if val is not None and val < low:
            raise InputError(f"{flag}: expected an integer >= {low}, got {val}")
        if val is not None and val > MAX_COUNT:
            raise InputError(f"{flag}: expected at most {MAX_COUNT:,}, got {short_repr(val)}")
    if args.points is not None:
        spec = dataclasses.replace(spec, points=args.points)
    if args.starts is not None:
        spec = dataclasses.replace(spec, starts=args.starts)
    refs = [(str(p), load_layout(p)) for p in refs]  # (file as given, layout)
    extra = tuple(lay for _, lay in refs) if ref_starts else ()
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
            result = trace_front(problem, spec, setup=setup, options=dict(solver.options), extra_starts=extra,
                                 solver=solver.name, progress=progress)
    except ValueError as exc:  # e.g. a problem with several pieces
        raise InputError(str(exc), file=str(args.problem)) from None
    data = front_data(result, refs, setup)
    write_front(out, result, data, force=args.force)
    print(summary_text(data, out))
    return 0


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
            write_layout_and_exports(tmp / "layouts" / f"point_{k:02d}.yaml",
                                     p.layout.replace(name=f"{prob.name}-point-{k:02d}"), prob.model)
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
