"""``layout-opt compare A B``: are two layouts the same up to rotation, relabelling and axis sign flips?"""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from ..compare import Alignment, compare_layouts
from ..config.layout_file import load_layout
from ..errors import InputError
from ..io import dump_json
from ..model import Layout

HELP = ("compare two layout files: equivalent up to a rotation (proper or improper), a relabelling "
        "and axis sign flips?")


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("a", metavar="A.yaml", help="first layout file")
    p.add_argument("b", metavar="B.yaml", help="second layout file")
    p.add_argument("--positions-only", action="store_true",
                   help="compare only the sets of distinct mounting points (axes ignored)")
    p.add_argument("--tol", type=float, default=1e-6,
                   help="largest RMS residual (dimensionless: positions / size, unit axes) still "
                        "called equivalent (1e-6)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    if not (math.isfinite(args.tol) and args.tol > 0):
        raise InputError(f"--tol: expected a positive number, got {args.tol!r}")
    a, b = load_layout(args.a), load_layout(args.b)
    al = compare_layouts(a, b, positions_only=args.positions_only, tol=args.tol)
    data = alignment_dict(al, a, b, files=(args.a, args.b))
    print(dump_json(data) if args.json else alignment_text(data), end="" if args.json else "\n")
    return 0


def _label(layout: Layout, idx: tuple[int, ...]) -> str:
    return "+".join(layout.names[i] for i in idx)


def _describe(layout: Layout, file: str | None) -> dict[str, Any]:
    return {
        "name": layout.name,
        "file": file,
        "n": layout.n,
        "size": layout.size,
        "status": layout.meta.get("status"),
        "source": layout.meta.get("source"),
    }


def alignment_dict(al: Alignment, a: Layout, b: Layout, *, files: tuple[str | None, str | None] = (None, None)
                   ) -> dict[str, Any]:
    """The ``compare --json`` object: the verdict and the alignment with sensor (or point) names."""
    if al.positions_only:
        names_a = [_label(a, g) for g in al.points_a]
        names_b = [_label(b, g) for g in al.points_b]
    else:
        names_a, names_b = list(a.names), list(b.names)
    perm = {names_a[i]: names_b[j] for i, j in enumerate(al.permutation)}
    return {
        "a": _describe(a, files[0]),
        "b": _describe(b, files[1]),
        "positions_only": al.positions_only,
        "equivalent": al.equivalent,
        "residual": al.residual,
        "tol": al.tol,
        "rotation": None if al.rotation is None else al.rotation.tolist(),
        "proper": al.proper if al.rotation is not None else None,
        "det": None if al.rotation is None else float(np.linalg.det(al.rotation)),
        "scale": al.scale,
        "permutation": perm,
        "permutation_index": list(al.permutation),
        "signs": {names_a[i]: s for i, s in enumerate(al.signs)},
        "multiplicities_match": al.multiplicities_match,
        "message": al.message,
    }


def alignment_text(d: dict[str, Any]) -> str:
    """Readable text of an :func:`alignment_dict` object."""
    lines = []
    for tag in ("a", "b"):
        x = d[tag]
        status = f"; status {x['status']}" if x["status"] else ""
        source = f"; source: {x['source']}" if x["source"] else ""
        lines.append(f"{tag.upper()}: {x['name']} ({x['n']} sensors, size {x['size']:g} m{status}{source})")
    what = "mounting points (positions only)" if d["positions_only"] else "layouts"
    lines.append(f"compared: {what}")
    lines.append(f"equivalent: {'yes' if d['equivalent'] else 'no'}")
    res = d["residual"]
    over = ("distinct points, positions / size" if d["positions_only"]
            else "sensors, positions / size, unit axes")
    lines.append(f"residual: {res:.3g} (tol {d['tol']:.3g}; RMS over {over})")
    lines.append(d["message"])
    if d["rotation"] is None:
        return "\n".join(lines)
    kind = "proper, det +1" if d["proper"] else "improper, det -1"
    lines.append(f"rotation Q ({kind}; Q p_A / a_A = p_B / a_B, a_B / a_A = {d['scale']:g}):")
    for row in d["rotation"]:
        lines.append("  [" + " ".join(f"{_zero(x):+.6f}" for x in row) + "]")
    head = "matched points (A -> B)" if d["positions_only"] else "permutation (A -> B)"
    lines.append(f"{head}:")
    pairs = [f"{k} -> {v}" for k, v in d["permutation"].items()]
    width = max(len(p) for p in pairs) + 2
    per_line = max(1, 100 // width)
    for i in range(0, len(pairs), per_line):
        lines.append("  " + "".join(f"{p:<{width}}" for p in pairs[i:i + per_line]).rstrip())
    if not d["positions_only"]:
        flipped = [k for k, s in d["signs"].items() if s < 0]
        lines.append("sign flips (Q u_A = -u_B): " + (", ".join(flipped) if flipped else "none"))
    elif d["multiplicities_match"] is False:
        lines.append("note: matched points carry different numbers of sensors")
    return "\n".join(lines)


def _zero(x: float) -> float:
    return 0.0 if abs(x) < 5e-13 else x
