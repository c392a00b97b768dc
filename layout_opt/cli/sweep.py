"""``layout-opt sweep SWEEP.yaml``: optimise a family of problems, write table.csv, table.md, gdop_vs_n.png."""

from __future__ import annotations

import argparse
import sys
from dataclasses import asdict, replace
from pathlib import Path

from ..config.common import check_design_size, check_workers
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json, dump_yaml
from .export import exports_beside
from .progress import Progress

HELP = "run a sweep of problems (e.g. N = 9..18 per mount/units) and tabulate best indices, bounds, certificates"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("sweep", help="sweep YAML file")
    p.add_argument("--out", metavar="DIR", help="output directory (default results/sweep/<name>/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--workers", default="auto", metavar="W",
                   help="worker processes, or auto (default): inline when the estimated work is too small to "
                        "pay for worker start-up, else a pool of the usable cores; the choice is printed and "
                        "recorded in sweep.json")
    p.add_argument("--force-workers", action="store_true", help="allow more workers than CPU cores")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def run(args: argparse.Namespace) -> int:
    from ..sweep import load_sweep, run_sweep

    workers = args.workers
    if workers != "auto":
        try:
            workers = int(workers)
        except ValueError:
            workers = 0
        if workers < 1:
            raise InputError(f"--workers: expected an integer >= 1 or auto, got {args.workers}")
    if workers != "auto":
        check_workers(workers, force=args.force_workers, source="--workers")
    spec = load_sweep(args.sweep)
    for task in spec.tasks:
        check_design_size(task.problem.n, command="sweep", file=args.sweep, key=f"families[{task.family}].n")
    out = Path(args.out) if args.out else Path("results") / "sweep" / spec.name
    check_output_dir(out, force=args.force)
    bar = Progress(len(spec.tasks), "sweep", unit="problems", enabled=not args.quiet)

    def progress(done, total, row):
        mark = "certified" if row.certified else f"gap {row.gap:.3g}" if row.gap is not None else "no bound"
        bar.update(done, note=f"last {row.name}: gdop {row.gdop:.6f} ({mark}), {row.time_s:.1f} s")

    if workers == "auto":
        from ..sweep import auto_workers, choose_execution

        workers, why = choose_execution(spec.tasks, auto_workers())
        if not args.quiet:
            print(f"sweep execution: {why}", file=sys.stderr)
    else:
        why = ""
    with bar:
        result = run_sweep(spec, workers=workers, progress=progress)
    if why:
        result = replace(result, execution=why)
    write_sweep(out, result, force=args.force)
    n_cert = sum(r.certified for r in result.rows)
    print(f"sweep {result.name}: {len(result.rows)} problems in {result.time_s:.1f} s ({result.execution}); "
          f"{n_cert} certified global optima; written: {out}/table.csv, table.md, gdop_vs_n.png, sweep.json, "
          f"layouts/ (NAME.yaml and its exports NAME.csv, .mat, .json, .placement.md, .html)")
    return 0


def write_sweep(out: Path, result, *, force: bool = False) -> None:
    from ..plots import save_figure
    from ..plots.sweep import gdop_vs_n_figure
    from ..sweep import table_csv, table_md

    with atomic_directory(out, command="sweep", force=force) as tmp:
        tmp = Path(tmp)
        atomic_write_text(tmp / "table.csv", table_csv(result))
        atomic_write_text(tmp / "table.md", table_md(result))
        rows = []
        for r in result.rows:
            d = asdict(r)
            lay = d.pop("layout")
            rows.append(d)
            if lay is not None:
                (tmp / "layouts").mkdir(exist_ok=True)
                atomic_write_text(tmp / "layouts" / f"{r.name}.yaml", dump_yaml(lay))
                exports_beside(tmp / "layouts" / f"{r.name}.yaml", r.model)
        data = {"name": result.name, "description": result.description, "workers": result.workers,
                "executor": result.executor, "execution": result.execution, "time_s": result.time_s, "rows": rows}
        atomic_write_text(tmp / "sweep.json", dump_json(data))
        save_figure(gdop_vs_n_figure(result), tmp / "gdop_vs_n.png")
