"""``layout-opt evaluate FILE``: indices, ranks and validity of a layout under every decoding model."""

from __future__ import annotations

import argparse
import math

from ..config.layout_file import load_layout
from ..errors import InputError
from ..io import dump_json
from ..model import MODELS, evaluate
from ..report import evaluation_dict, evaluation_table

HELP = "evaluate a layout file: the paper's GDOP indices and every decoding model's effective indices"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="layout YAML file")
    p.add_argument("--model", choices=list(MODELS), help="also print this model's least-squares decoder")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--noise-density", type=float, metavar="UG",
                   help="accelerometer noise density [ug/sqrt(Hz)] for absolute output noise")
    p.add_argument("--bandwidth", type=float, metavar="HZ", help="noise bandwidth [Hz] (with --noise-density)")
    p.add_argument("--rtol", type=float, default=1e-9, help="relative tolerance of numerical ranks (1e-9)")


def run(args: argparse.Namespace) -> int:
    if (args.noise_density is None) != (args.bandwidth is None):
        raise InputError("--noise-density and --bandwidth go together")
    for flag, val in (("--noise-density", args.noise_density), ("--bandwidth", args.bandwidth),
                      ("--rtol", args.rtol)):
        if val is not None and not (math.isfinite(val) and val > 0):
            raise InputError(f"{flag}: expected a positive number, got {val!r}")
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
    if args.json:
        print(dump_json(data), end="")
        return 0
    print(evaluation_table(ev, noise=data.get("noise")))
    if args.model is not None:
        print()
        print(_decoder_text(data))
    return 0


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
