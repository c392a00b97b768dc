"""``layout-opt evaluate FILE``: indices, ranks and validity of a layout under every decoding model."""

from __future__ import annotations

import argparse
import math

from ..config.layout_file import choose_model, load_layout
from ..errors import InputError
from ..io import dump_json
from ..model import MODELS, evaluate
from ..report import evaluation_dict, evaluation_table, fmt

# --rtol: numerical rank = singular values above rtol * the largest. Below ~1e-15 (a few machine epsilons)
# round-off counts as rank; above 1e-2 directions that carry 1 % of the largest one count as null.
RTOL_RANGE = (1e-15, 1e-2)

HELP = "evaluate a layout file: the paper's GDOP indices and every decoding model's effective indices"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="layout YAML file")
    p.add_argument("--model", choices=list(MODELS),
                   help="headline model, and print its least-squares decoder (default headline: the layout's "
                        "design_model, else 6)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--noise-density", type=float, metavar="UG",
                   help="accelerometer noise density [ug/sqrt(Hz)] for absolute output noise")
    p.add_argument("--bandwidth", type=float, metavar="HZ", help="noise bandwidth [Hz] (with --noise-density)")
    p.add_argument("--rtol", type=float, default=1e-9,
                   help=f"relative tolerance of numerical ranks, {RTOL_RANGE[0]:g} .. {RTOL_RANGE[1]:g} (1e-9)")


def run(args: argparse.Namespace) -> int:
    if (args.noise_density is None) != (args.bandwidth is None):
        raise InputError("--noise-density and --bandwidth go together")
    for flag, val in (("--noise-density", args.noise_density), ("--bandwidth", args.bandwidth),
                      ("--rtol", args.rtol)):
        if val is not None and not (math.isfinite(val) and val > 0):
            raise InputError(f"{flag}: expected a positive number, got {val!r}")
    if not RTOL_RANGE[0] <= args.rtol <= RTOL_RANGE[1]:
        raise InputError(f"--rtol: expected {RTOL_RANGE[0]:g} .. {RTOL_RANGE[1]:g}, got {args.rtol:g} (singular "
                         f"values below rtol x the largest count as zero: under {RTOL_RANGE[0]:g} round-off counts "
                         f"as rank, over {RTOL_RANGE[1]:g} real directions count as null)")
    layout = load_layout(args.file)
    if layout.n < 6:
        raise InputError(
            f"expected at least 6 accelerometers (six unknowns p'', w'), got {layout.n}",
            file=args.file, key="accelerometers",
        )
    if args.model is not None and layout.n < MODELS[args.model].n_unknowns:
        need = MODELS[args.model].n_unknowns
        raise InputError(
            f"model {args.model} has {need} unknowns and needs at least {need} accelerometers, got {layout.n}",
            file=args.file, key="accelerometers",
        )
    ev = evaluate(layout, rtol=args.rtol)
    data = evaluation_dict(ev, model=args.model, noise_density=args.noise_density, bandwidth=args.bandwidth)
    data["headline"] = headline(ev, args.model)
    if args.json:
        print(dump_json(data), end="")
        return 0
    print(evaluation_table(ev, noise=data.get("noise"), headline=_headline_text(data["headline"])))
    if args.model is not None:
        print()
        print(_decoder_text(data))
    return 0


def headline(ev, model: str | None) -> dict:
    """The headline: the effective indices of --model, else of the layout's design model, else of model 6."""
    choice = choose_model(ev.layout, given=((model, "--model"),), default="6",
                          default_why="the paper's six-column model")
    rep = ev.models[choice["model"]]
    ind = rep.indices
    return {**choice, "valid": rep.valid, "motion_identifiable": rep.motion_identifiable,
            "p_gdop": ind.p_gdop if math.isfinite(ind.p_gdop) else None,
            "w_gdop": ind.w_gdop if math.isfinite(ind.w_gdop) else None,
            "gdop": ind.gdop if math.isfinite(ind.gdop) else None}


def _headline_text(h: dict) -> str:
    valid = "" if h["valid"] else ", MISSPECIFIED for this layout"
    return (f"headline, decoding with {h['text']}: p''GDOP {fmt(h['p_gdop'])}   w'GDOP {fmt(h['w_gdop'])}   "
            f"GDOP {fmt(h['gdop'])}{valid}")


def _decoder_text(data: dict) -> str:
    lines = [f"least-squares decoder of model {data['model']} (rows: unknowns; columns: sensors; physical units)"]
    width = max(len(s) for s in data["sensors"]) + 1
    width = max(width, 9)
    lines.append(" " * 11 + "".join(f"{s:>{width}}" for s in data["sensors"]))
    ident = data["models"][data["model"]]["identifiable"]
    for name, row in zip(data["unknowns"], data["decoder"], strict=True):
        flag = "" if ident[name] else "   (not identifiable)"
        lines.append(f"{name:>10} " + "".join(f"{x:>{width}.4g}" if abs(x) > 1e-12 else f"{0:>{width}}"
                                               for x in row) + flag)
    return "\n".join(lines)
