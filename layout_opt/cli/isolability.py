"""``layout-opt isolability``: the price of isolability over N (best GDOP with and without the constraint)."""

from __future__ import annotations

import argparse
import math

from ..config.common import MAX_DESIGN_N, check_design_size
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from ..report import fmt
from .progress import Progress

HELP = "price of isolability: best GDOP over N with and without 'every single fault isolable' (min parity angle)"


def _int_range(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-", 1)
            if int(hi) - int(lo) > MAX_DESIGN_N:  # no list of a billion counts
                raise ValueError(part)
            out += list(range(int(lo), int(hi) + 1))
        else:
            out.append(int(part))
    return out


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n", default="9-18", help="sensor counts, e.g. 9-18 or 9,12,15 (default 9-18)")
    p.add_argument("--angles", default="30,45,60,70", help="minimum parity angles [deg] (default 30,45,60,70)")
    p.add_argument("--model", default="6", choices=["6", "11", "12"], help="decoding model (default 6)")
    p.add_argument("--axes", default="free", choices=["free", "tangent"], help="axis kind (default free)")
    p.add_argument("--starts", type=int, default=6, help="random starts per problem (default 6)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="results/isolability", help="output directory (default results/isolability/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--quiet", action="store_true")


def run(args: argparse.Namespace) -> int:
    from ..isolability import price_of_isolability

    try:
        ns = _int_range(args.n)
        angles = [float(a) for a in args.angles.split(",") if a.strip()]
    except ValueError:
        raise InputError(
            f"--n / --angles: expected lists like 9-18 and 30,45, got {args.n!r}, {args.angles!r}") from None
    if not ns or min(ns) < 7:
        raise InputError(f"--n: isolability needs a parity space of dimension >= 2, i.e. n >= 8 for model 6; "
                         f"got {args.n!r}")
    if any(not 0 < a < 90 for a in angles):
        raise InputError(f"--angles: expected angles in (0, 90) degrees, got {args.angles!r}")
    if args.starts < 1:
        raise InputError(f"--starts: expected a positive integer, got {args.starts}")
    check_design_size(max(ns), command="isolability", key=None)
    out = check_output_dir(args.out, force=args.force)
    bar = Progress(len(ns) * (1 + len(angles)), "isolability", unit="cells", enabled=not args.quiet)

    def progress(r):
        ang = "none" if r.angle_deg is None else f"{r.angle_deg:g} deg"
        bar.update(note=f"last N = {r.n}, min angle {ang}: GDOP {fmt(r.gdop, 6)} ({r.time_s:.1f} s)")

    with bar:
        rows = price_of_isolability(ns, angles, axes=args.axes, model=args.model, starts=args.starts,
                                    seed=args.seed, progress=progress)
    data = {"model": args.model, "units": "single", "axes": args.axes, "mount": "sphere", "size": 0.035,
            "starts": args.starts, "seed": args.seed, "solver": "ipopt",
            "rows": [r.__dict__ for r in rows]}
    text = _table(rows, args)
    with atomic_directory(out, command="isolability", force=args.force) as tmp:
        atomic_write_text(tmp / "table.md", text)
        atomic_write_text(tmp / "table.csv", _csv(rows))
        atomic_write_text(tmp / "result.json", dump_json({k: v for k, v in data.items()}))
        from ..plots import save_figure
        from ..plots.redundancy import isolability_price_figure

        save_figure(isolability_price_figure(rows, model=args.model, size=data["size"]), tmp / "price.png")
    if args.json:
        print(dump_json(data), end="")
    else:
        print(text, end="")
        print(f"written: {out}/table.md, table.csv, result.json, price.png")
    return 0


def _table(rows, args) -> str:
    lines = [
        "# Price of isolability",
        "",
        f"Best GDOP on the sphere (a = 0.035 m; single {args.axes} axes; model {args.model}; IPOPT, "
        f"{args.starts} seeded starts per cell, seed {args.seed}) with and without the constraint that every "
        "pair of parity vectors is at least the given angle apart (every single fault detectable and "
        "isolable with that margin). `achieved` is the smallest parity angle of the returned layout, "
        "re-measured in numpy. `infeasible` cells are proven so by the Welch bound on N lines in the "
        "parity space R^(N-6) (largest possible smallest angle in the last column); `not found` means no start "
        "satisfied the constraint, which proves nothing. Generated by `layout-opt isolability`.",
        "",
        "| N | min angle [deg] | best GDOP | bound sqrt(18/N) | price | certified | starts at best | achieved [deg] "
        "| Welch max [deg] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ang = "none" if r.angle_deg is None else f"{r.angle_deg:g}"
        g = ("infeasible" if r.proven_infeasible else "not found") if not math.isfinite(r.gdop) else f"{r.gdop:.6f}"
        price = "-" if not math.isfinite(r.price) else f"{r.price:.4f}"
        ach = "-" if not math.isfinite(r.achieved_min_angle_deg) else f"{r.achieved_min_angle_deg:.1f}"
        lines.append(f"| {r.n} | {ang} | {g} | {r.bound:.6f} | {price} | {'yes' if r.certified else 'no'} | "
                     f"{r.best_count}/{r.starts} | {ach} | {r.welch_max_angle_deg:.1f} |")
    return "\n".join(lines) + "\n"


def _csv(rows) -> str:
    head = ("n,min_angle_deg,gdop,bound,price,certified,feasible_starts,best_count,starts,achieved_min_angle_deg,"
            "welch_max_angle_deg,proven_infeasible\n")
    body = "".join(
        f"{r.n},{'' if r.angle_deg is None else r.angle_deg},{r.gdop:.9g},{r.bound:.9g},{r.price:.9g},"
        f"{r.certified},{r.feasible_starts},{r.best_count},{r.starts},{r.achieved_min_angle_deg:.6g},"
        f"{r.welch_max_angle_deg:.6g},{r.proven_infeasible}\n"
        for r in rows)
    return head + body
