"""``layout-opt redundancy FILE``: parity space, fault detectability / isolability, failure
combinatorics and (with ``--fdi``) a simulated parity-test fault detection and isolation scheme.

A thin wrapper: checks the arguments, calls :func:`layout_opt.redundancy.analyse`, prints and writes.
Also :func:`write_reference_results`, which writes the committed ``results/redundancy/``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from ..config.layout_file import choose_model, load_layout
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from ..model import MODELS
from ..redundancy import (
    MAX_PATTERNS,
    MOTIONS,
    analyse,
    check_fdi_size,
    default_model,
    parity_analysis,
    reference_data,
    report_text,
    summary_text,
)

HELP = "redundancy of a layout: parity space, fault detection/isolation, tolerated failures"
MAX_SENSORS = 2000  # the parity analysis holds several N x N matrices (projector, angles, Gram)
PROGRESS_AFTER_S = 2.0  # without --progress, report progress once a run has taken this long

__all__ = ["HELP", "MAX_SENSORS", "configure", "run", "write_reference_results"]


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="layout YAML file")
    p.add_argument("--model", choices=list(MODELS),
                   help="decoding model (default: the layout's design_model, else the first of 9, 11, 12 that "
                        "is valid for the layout and identifies (f, alpha), else 6)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--fdi", action="store_true", help="simulate the parity (GLR) test with bias and step faults")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulation (and of pattern sampling), 0")
    p.add_argument("--trials", type=int, default=200, help="simulated runs per faulty sensor (200)")
    p.add_argument("--samples", type=int, default=40, help="samples per run (40)")
    p.add_argument("--sigma", type=float, default=1e-3, help="accelerometer noise sigma [m/s^2] (1e-3)")
    p.add_argument("--fault", type=float, default=6.0, help="fault size in units of sigma (6)")
    p.add_argument("--false-alarm", type=float, default=1e-3, help="design false-alarm rate per sample (1e-3)")
    p.add_argument("--motion", choices=list(MOTIONS), default="sinusoid",
                   help="excitation of --fdi: 'sinusoid' (2 Hz rate and force sinusoids about a constant rate, "
                        "gravity; 200 Hz sampling), 'constant' (constant rate and gravity) or 'paper' (the "
                        "paper's 1 Hz excitation with gravity, --samples steps per period); gravity is standard "
                        "gravity 9.80665 m/s^2")
    p.add_argument("--max-patterns", type=int, default=MAX_PATTERNS,
                   help=f"enumerate failure patterns up to this many per k, else sample ({MAX_PATTERNS})")
    p.add_argument("--failure-samples", type=int, metavar="N",
                   help="failure patterns drawn per sampled k (default: --max-patterns, fewer at large N; "
                        "see the report's 'patterns' line)")
    p.add_argument("--k-max", type=int, metavar="K",
                   help="largest number of failed sensors examined (default N - 6 when the layout identifies "
                        "(f, alpha))")
    p.add_argument("--progress", action="store_true",
                   help=f"report progress on stderr after every k (default: once a run takes {PROGRESS_AFTER_S:g} s)")
    p.add_argument("--out", metavar="DIR", help="also write redundancy.json, redundancy.txt and figures to DIR")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")


def _check(args: argparse.Namespace) -> None:
    for flag, val in (("--sigma", args.sigma), ("--fault", args.fault)):
        if not (math.isfinite(val) and val > 0):
            raise InputError(f"{flag}: expected a positive number, got {val!r}")
    if not 0 < args.false_alarm < 1:
        raise InputError(f"--false-alarm: expected a probability in (0, 1), got {args.false_alarm!r}")
    for flag, val, low in (("--trials", args.trials, 1), ("--samples", args.samples, 2),
                           ("--max-patterns", args.max_patterns, 1), ("--failure-samples", args.failure_samples, 1),
                           ("--k-max", args.k_max, 0)):
        if val is not None and val < low:
            raise InputError(f"{flag}: expected an integer >= {low}, got {val}")


class _Progress:
    """Progress of the failure table on stderr: every k with --progress, else once the run is slow."""

    def __init__(self, always: bool, name: str) -> None:
        self.always = always
        self.name = name
        self.t0 = time.perf_counter()
        self.last = -math.inf

    def __call__(self, k: int, k_max: int, evaluated: int, exact: bool) -> None:
        now = time.perf_counter() - self.t0
        if not self.always and (now < PROGRESS_AFTER_S or now - self.last < 1.0):
            return
        self.last = now
        how = "exact" if exact else "sampled"
        print(f"redundancy: {self.name}: failures k = {k} of at most {k_max} ({evaluated:,} patterns, {how}), "
              f"{now:.1f} s", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    _check(args)
    if args.out:
        check_output_dir(args.out, force=args.force)
    layout = load_layout(args.file)
    if layout.n < 6:
        raise InputError(f"expected at least 6 accelerometers (six unknowns p'', w'), got {layout.n}",
                         file=args.file, key="accelerometers")
    if layout.n > MAX_SENSORS:
        raise InputError(f"N = {layout.n} accelerometers: redundancy supports at most {MAX_SENSORS} (its parity "
                         f"analysis holds N x N matrices, {layout.n**2 * 8 / 2**20:.0f} MiB each at this N)",
                         file=args.file, key="accelerometers")
    if args.k_max is not None and args.k_max > layout.n - 1:
        raise InputError(f"--k-max: expected at most N - 1 = {layout.n - 1}, got {args.k_max}")
    if args.fdi:
        try:
            check_fdi_size(layout.n, args.trials, args.samples)
        except ValueError as exc:
            raise InputError(f"--fdi: {exc} (--trials, --samples)") from None
    choice = choose_model(layout, given=((args.model, "--model"),), default=lambda: default_model(layout),
                          default_why="the first of 9, 11, 12 valid for the layout that identifies (f, alpha), else 6")
    model = choice["model"]
    if args.fdi and (par := parity_analysis(layout, model)).dim == 0:
        raise InputError(f"model {model} has no redundancy on this layout (rank {par.rank} = N): "
                         "no parity space, so no fault detection (--fdi)", file=args.file)
    data, par = analyse(layout, model, fdi=args.fdi, seed=args.seed, trials=args.trials, samples=args.samples,
                        sigma=args.sigma, fault=args.fault, false_alarm=args.false_alarm,
                        max_patterns=args.max_patterns, motion=args.motion, k_max=args.k_max,
                        pattern_samples=args.failure_samples, progress=_Progress(args.progress, layout.name))
    data["model_choice"] = choice
    text = f"decoding with {choice['text']}\n" + report_text(data)
    if args.out:
        with atomic_directory(args.out, command="redundancy", force=args.force) as tmp:
            _write_one(Path(tmp), "redundancy", data, par, text)
    if args.json:
        print(dump_json(data), end="")
    else:
        print(text)
    return 0


def _write_one(out: Path, stem: str, data: dict, par, text: str) -> None:
    from ..plots import save_figure
    from ..plots.redundancy import failure_figure, fdi_figure, parity_angle_figure

    atomic_write_text(out / f"{stem}.json", dump_json(data))
    atomic_write_text(out / f"{stem}.txt", text + "\n")
    label = f"{data['name']} ({data.get('status') or '-'}), model {data['model']}"
    if par.dim:
        save_figure(parity_angle_figure(par.cos, par.names, title=f"{label}: parity-vector angles"),
                    out / f"{stem}-parity-angles.png")
    save_figure(failure_figure(data), out / f"{stem}-failures.png")
    if "fdi" in data:
        save_figure(fdi_figure(data), out / f"{stem}-fdi.png")


# ----------------------------------------------------------------------------------------------------
# Committed reference results
# ----------------------------------------------------------------------------------------------------


def write_reference_results(out_dir: str | Path = "results/redundancy",
                            layouts_dir: str | Path = "problems/layouts", *, figures: bool = True) -> dict:
    """Write ``results/redundancy/`` (replacing the previous run's files): one JSON per layout (all models), the
    summary table, the paper layout's text reports and, with ``figures``, its PNGs. Returns the data
    (:func:`layout_opt.redundancy.reference_data` of every ``*.yaml`` in ``layouts_dir``)."""
    layouts = {lay.name: lay for lay in (load_layout(p) for p in sorted(Path(layouts_dir).glob("*.yaml")))}
    data = reference_data(layouts.values())
    with atomic_directory(out_dir, command="redundancy-reference") as tmp:
        out = Path(tmp)
        for name, models in data.items():
            atomic_write_text(out / f"{name}.json", dump_json(models))
        atomic_write_text(out / "summary.txt", summary_text(data))
        paper = data.get("paper-spherical-12")
        if paper:
            for model in ("9", "6"):
                text = report_text(paper[model]) + "\n"
                if figures:
                    _write_one(out, f"paper-spherical-12-model{model}", paper[model],
                               parity_analysis(layouts["paper-spherical-12"], model), text.rstrip("\n"))
                else:
                    atomic_write_text(out / f"paper-spherical-12-model{model}.txt", text)
                    atomic_write_text(out / f"paper-spherical-12-model{model}.json", dump_json(paper[model]))
    return data
