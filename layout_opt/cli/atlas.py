"""``layout-opt atlas ATLAS.yaml``: every cell's best layout with a proven lower bound; tables, figures, write-up.

Output directory (default ``results/atlas/<name>``)::

    cache/<key>.json       one finished cell each, written the moment it finishes (resume: kept cells are
                           never recomputed; the key hashes the cell's problem and search settings); the
                           report lists the atlas's cells in the manifest (a cache file of a cell the atlas no
                           longer has is dropped with the next report)
    table.csv, table.md    one row per cell: UB, LB, gap, certificate, proof, B&B counts, layout file
    atlas.json             every cell's data (pending cells by name)
    figures/<family>.png   best value, proven band and closed form vs N, gap to the bound in percent
    figures/overview.png   every family's distance from its closed-form bound
    layouts/<family>-n<N>.yaml   each best layout (loadable by every command that reads layouts)
    README.md              the atlas's write-up template rendered with its numbers (when it has one)

``--scheduler ADDRESS`` sends the cells to a Dask cluster (``pip install layout-opt[cluster]``); results are
those of a local run. ``--max-cells K`` computes at most K new cells and writes the report of what is there
(run it again to go on); ``--report-only`` computes nothing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json, dump_yaml, read_manifest
from .export import exports_beside

HELP = ("the atlas: best layouts with proven lower bounds for families of mounts, units and models over N "
        "(resumable, local or on a Dask cluster)")


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("atlas", help="atlas YAML file")
    p.add_argument("--out", metavar="DIR", help="output directory (default results/atlas/<name>/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory")
    p.add_argument("--workers", type=int, default=1, metavar="W", help="local worker processes (default 1)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the cells on the Dask cluster at ADDRESS (e.g. tcp://10.0.0.5:8786)")
    p.add_argument("--connect-timeout", type=float, default=20.0, metavar="S",
                   help="seconds to wait for the scheduler (default 20)")
    p.add_argument("--max-cells", type=int, metavar="K", help="compute at most K new cells in this run")
    p.add_argument("--families", metavar="A,B", help="compute only these families (others: from the cache)")
    p.add_argument("--report-only", action="store_true", help="compute nothing; write the report from the cache")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def run(args: argparse.Namespace) -> int:
    from ..atlas import run as run_atlas
    from ..atlas.cache import DirectoryStore
    from ..config.atlas import load_atlas

    if args.workers < 1:
        raise InputError(f"--workers: expected an integer >= 1, got {args.workers}")
    if args.max_cells is not None and args.max_cells < 0:
        raise InputError(f"--max-cells: expected an integer >= 0, got {args.max_cells}")
    spec = load_atlas(args.atlas)
    fams = None
    if args.families:
        fams = {f.strip() for f in args.families.split(",") if f.strip()}
        unknown = sorted(fams - {c.family for c in spec.cells})
        if unknown:
            raise InputError(f"--families: {unknown[0]!r} is not a family of {args.atlas}")
    out = Path(args.out) if args.out else Path("results") / "atlas" / spec.name
    check_output_dir(out, force=args.force)
    if not out.is_dir() or (read_manifest(out) is None and not any(out.iterdir())):
        with atomic_directory(out, command="atlas", force=args.force):
            pass  # an empty result directory: the cache below lives in it from the first cell on
    store = DirectoryStore(out / "cache")
    executor, client = None, None
    if args.scheduler:
        executor, client = _dask_executor(args.scheduler, args.connect_timeout)
    show = not args.quiet

    def progress(done, total, res):
        if show:
            mark = "certified" if res.certified else f"gap {res.gap:.3g}"
            sys.stderr.write(f"[{done}/{total}] {res.family} N = {res.n}: UB {res.ub:.6f}, LB {res.lb:.6f} ({mark}, "
                             f"{res.proof}), {res.time_s:.1f} s\n")
            sys.stderr.flush()

    try:
        result = run_atlas(spec, store=store, workers=args.workers, executor=executor, max_cells=args.max_cells,
                           families=fams, compute=not args.report_only, progress=progress)
    finally:
        if client is not None:
            client.close()
    write_atlas(out, result, force=args.force)
    rows = result.rows()
    n_cert = sum(r.certified for r in rows)
    bad = f"; {len(store.bad)} unreadable cache files ignored" if store.bad else ""
    print(f"atlas {spec.name}: {len(rows)} of {len(spec.cells)} cells ({result.computed} computed in "
          f"{result.time_s:.1f} s, {result.executor}; {result.from_store} from the cache{bad}); {n_cert} certified; "
          f"{result.pending} pending; written: {out}/table.csv, table.md, atlas.json, figures/, "
          f"layouts/ (NAME.yaml and its exports NAME.csv, .mat, .json, .placement.md, .html)"
          + (", README.md" if spec.readme_template else ""))
    return 0


def _dask_executor(address: str, timeout: float):
    try:
        from distributed import Client
    except ImportError:
        raise InputError("--scheduler needs dask.distributed: pip install 'layout-opt[cluster]'") from None
    try:
        client = Client(address, timeout=f"{max(timeout, 0.1)}s")
    except (OSError, TimeoutError) as exc:
        raise InputError(f"--scheduler {address}: cannot connect ({exc})") from None
    return client.get_executor(pure=False), client


def write_atlas(out: Path, result, *, force: bool = False) -> None:
    """Tables, JSON, figures, layouts and the write-up into ``out`` (one atomic swap; the cache is kept)."""
    from ..atlas.report import atlas_json, comparison_rows, layout_path, render_readme, table_csv, table_md, table_rows
    from ..plots import save_figure
    from ..plots.atlas import family_figure, overview_figure

    rows = table_rows(result.results)
    comparison = None
    if result.spec.comparison is not None:
        ref, mapping, column = result.spec.comparison
        comparison = comparison_rows(result, list(ref), mapping, column=column)
    readme = None
    if result.spec.readme_template is not None:
        try:
            readme = render_readme(result.spec.readme_template, result, comparison=comparison)
        except ValueError as exc:
            raise InputError(f"write-up template: {exc}", file=result.spec.source, key="readme") from None
    with atomic_directory(out, command="atlas", force=force) as tmp:
        tmp = Path(tmp)
        atomic_write_text(tmp / "table.csv", table_csv(result.results))
        atomic_write_text(tmp / "table.md", table_md(result))
        atomic_write_text(tmp / "atlas.json", dump_json(atlas_json(result)))
        for r in result.rows():
            # the cache as of this report, listed in the manifest like every file of the run (the run itself
            # writes each cell into OUT/cache/ the moment it finishes)
            _keep_cache_file(out / "cache" / f"{r.key}.json", tmp / "cache" / f"{r.key}.json", dump_json(r.to_dict()))
            if r.layout is not None:
                atomic_write_text(tmp / layout_path(r), dump_yaml(r.layout))
                exports_beside(tmp / layout_path(r), r.model)  # CSV, .mat, JSON, placement, HTML beside it
        # what a is, per family, as the mount states it (e.g. "a = 35 mm: the sphere radius")
        norms: dict[str, str] = {}
        for cell in result.spec.cells:
            if cell.family not in norms:  # one drawing per family, not per cell
                norms[cell.family] = cell.problem.mounting.drawing().normalisation
        fams: dict[str, list] = {}
        for row in rows:
            fams.setdefault(row["family"], []).append(row)
        for fam, frows in fams.items():
            save_figure(family_figure(fam, frows, normalisation=norms.get(fam, "")), tmp / "figures" / f"{fam}.png")
        if rows:
            save_figure(overview_figure(rows), tmp / "figures" / "overview.png")
        if readme is not None:
            atomic_write_text(tmp / "README.md", readme)


def _keep_cache_file(old: Path, new: Path, text: str) -> None:
    """``new`` with ``text``: a hard link to ``old`` when it already holds exactly that (the file the run wrote
    when the cell finished keeps its inode and time), else a fresh file."""
    import os
    import shutil

    try:
        same = old.read_text(encoding="utf-8") == text
    except OSError:
        same = False
    if same:
        new.parent.mkdir(parents=True, exist_ok=True)
        try:
            os.link(old, new)
        except OSError:
            shutil.copy2(old, new)
        return
    atomic_write_text(new, text)
