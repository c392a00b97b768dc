"""Start-up: CPU time of ``layout-opt --help`` and ``layout-opt evaluate`` in a fresh process, and the small
sweep's inline / pool choice (:func:`layout_opt.benchmarks.sweep.run_small_sweep_choice`).

The CPU time (user + system) of each child is read from ``resource.getrusage(RUSAGE_CHILDREN)`` around a
``subprocess.run([python, -m, layout_opt, ...])``; the figure ``cli_startup_s`` is the larger median of the
two commands (target: under 0.5 s). Nothing here asserts on a time.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

__all__ = ["cli_cpu_s", "run_startup_benchmark", "LAYOUT_FILE"]

LAYOUT_FILE = Path(__file__).resolve().parents[2] / "problems" / "layouts" / "paper-spherical-12.yaml"


def cli_cpu_s(args: list[str]) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of ``python -m layout_opt ARGS`` in a fresh process (exit 0 required)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "layout_opt", *args], capture_output=True, text=True,
                          env={**os.environ, "MPLBACKEND": "Agg"}, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"layout-opt {' '.join(args)} exited {proc.returncode}: {proc.stderr.strip()[-300:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def run_startup_benchmark(*, quick: bool = False, repeats: int | None = None,
                          sweep_problems: int | None = None) -> dict:
    """``repeats`` (default 5, quick 2) runs of each command; medians; and the small sweep's choice
    (``sweep_problems``: its first problems only, for tests)."""
    from .sweep import run_small_sweep_choice

    repeats = repeats or (2 if quick else 5)
    commands = {"help": ["--help"], "evaluate": ["evaluate", str(LAYOUT_FILE)]}
    out: dict = {"repeats": repeats, "commands": {k: " ".join(["layout-opt", *v]) for k, v in commands.items()}}
    for key, args in commands.items():
        runs = [cli_cpu_s(args) for _ in range(repeats)]
        out[f"cpu_s_{key}"] = float(np.median([r[0] for r in runs]))
        out[f"wall_s_{key}"] = float(np.median([r[1] for r in runs]))
        out[f"cpu_s_{key}_values"] = [r[0] for r in runs]
    out["cli_startup_s"] = max(out["cpu_s_help"], out["cpu_s_evaluate"])
    out["target_cli_startup_s"] = 0.5
    out["sweep_choice"] = run_small_sweep_choice(quick=quick, max_problems=sweep_problems)
    return out


def memory_probe(*, quick: bool = False) -> None:
    cli_cpu_s(["--help"])
