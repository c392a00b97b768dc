"""``layout-opt bench [--quick] [--out DIR] [--json]``: the performance figures, against the baselines.

Runs :func:`layout_opt.benchmarks.runner.run_bench` (every item in its own process), writes
DIR/bench.json and DIR/bench.md atomically (an interrupted run leaves the previous results), and
prints the table (or, with ``--json``, the JSON object) on stdout. Progress goes to stderr.

Without ``--out`` the files go to a new scratch directory (``layout-opt-bench-*`` under the system's temporary
directory, named on stdout); the committed figures are written only when asked for
(``--out results/bench``), and a ``--quick`` run never replaces a directory holding a full run's bench.json.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..io import atomic_directory, check_output_dir, dump_json

HELP = "measure index evaluation, optimiser, sweep and Monte-Carlo performance against the baselines"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true",
                   help="a smoke run (< 60 s): same keys, fewer repeats, smaller sweep; marked \"quick\": true")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="result directory, replaced on success (default: a new scratch directory; the committed "
                        "figures: --out results/bench)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--json", action="store_true", help="print the JSON object instead of the table")


def run(args: argparse.Namespace, *, settings: dict | None = None) -> int:
    import json
    import tempfile

    from ..benchmarks.runner import render_markdown, render_table, run_bench
    from ..errors import InputError

    force = getattr(args, "force", False)
    if args.out is None:
        out = Path(tempfile.mkdtemp(prefix="layout-opt-bench-")) / "bench"
    else:
        out = Path(args.out)
        old = out / "bench.json"
        if args.quick and old.is_file():
            try:
                full = json.loads(old.read_text(encoding="utf-8")).get("quick") is False
            except (OSError, ValueError, AttributeError):
                full = False
            if full:
                raise InputError(f"--out {out}: holds a full run's bench.json; a --quick run does not replace it "
                                 "(leave out --out for a scratch directory)")
    check_output_dir(out, force=force)

    def progress(msg: str) -> None:
        print(f"bench: {msg}", file=sys.stderr, flush=True)

    data = run_bench(quick=args.quick, settings=settings, progress=progress)
    with atomic_directory(out, command="bench", force=force) as tmp:
        (Path(tmp) / "bench.json").write_text(dump_json(data), encoding="utf-8")
        (Path(tmp) / "bench.md").write_text(render_markdown(data), encoding="utf-8")
    if args.json:
        print(dump_json(data), end="")
    else:
        print(render_table(data), end="")
        print(f"written: {out / 'bench.json'}, {out / 'bench.md'}")
    return 0
