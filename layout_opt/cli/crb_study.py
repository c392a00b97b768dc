"""``layout-opt crb-study``: the estimation-aware design study (issue 17, item 5) into one result directory.

Writes (atomically, the directory as a whole): ``study.json`` (every number, settings, the transition
bisection, the design card's blindness), ``table.csv`` / ``table.md`` (one row per omega0), ``blind.csv`` /
``blind.md`` (design card, N = 9..18), ``layouts/*.yaml`` (the optima and the best GDOP-optimal layouts),
``crb_vs_omega.png`` and ``omega_index_maps.png``. The computation is :func:`layout_opt.studies.crb.run`.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..config.common import check_workers
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from .export import write_layout_and_exports

HELP = ("estimation-aware design study: crb_worst optima of N = 12 single free axes vs omega0, against the GDOP-"
        "optimal family and reference layouts; omega_index maps; blind layouts of the design card")

MAP_TITLES = {
    "paper": "paper-spherical-12 (paper's layout)",
    "triads": "tetra-triads-12 (isotropic triads)",
    "gdop_card": "design card's GDOP optimum (N = 12)",
}


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", metavar="DIR", default="results/crb/study", help="result directory (default "
                                                                             "results/crb/study)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(other files are kept)")
    p.add_argument("--omegas", type=float, nargs="+", metavar="W", help="omega0 values [rad/s] (default 1 1.25 1.5 "
                                                                        "1.75 2 2.5 3 4 5)")
    p.add_argument("--starts", type=int, default=8, metavar="K", help="random starts of the crb_worst optimum "
                                                                      "(default 8)")
    p.add_argument("--family-starts", type=int, default=16, metavar="K",
                   help="random starts of the best GDOP-optimal layout (default 16)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="run seed (default 0)")
    p.add_argument("--tol", type=float, default=1e-4, metavar="T",
                   help="relative agreement of smoothed and true worst case (default 1e-4)")
    p.add_argument("--bisect", type=int, default=4, metavar="K", help="bisection steps of the transition (default 4)")
    p.add_argument("--workers", type=int, default=1, metavar="W", help="worker processes of the multi-starts")
    p.add_argument("--force-workers", action="store_true", help="allow more workers than CPU cores")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def run(args: argparse.Namespace) -> int:
    from ..studies import crb as study

    for name, v, lo in (("--starts", args.starts, 1), ("--family-starts", args.family_starts, 1),
                        ("--workers", args.workers, 1), ("--bisect", args.bisect, 0)):
        if v < lo:
            raise InputError(f"{name}: expected an integer >= {lo}, got {v}")
    if not (args.tol > 0 and math.isfinite(args.tol)):
        raise InputError(f"--tol: expected a positive number, got {args.tol}")
    omegas = tuple(args.omegas) if args.omegas else study.OMEGAS
    if any(not (w > 0 and math.isfinite(w)) for w in omegas) or list(omegas) != sorted(set(omegas)):
        raise InputError(f"--omegas: expected increasing positive rates [rad/s], got {list(omegas)}")
    check_workers(args.workers, force=args.force_workers, source="--workers")
    out = check_output_dir(args.out, force=args.force)  # before the study's minutes of computation

    def progress(msg: str) -> None:
        if not args.quiet:
            sys.stderr.write(msg + "\n")
            sys.stderr.flush()

    data = study.run(omegas=omegas, starts=args.starts, family_starts=args.family_starts, seed=args.seed,
                     tol=args.tol, bisect_steps=args.bisect, workers=args.workers, progress=progress)
    write_study(out, data, force=args.force)
    br = data["transition"]["bracket"]
    print(f"crb study: {len(data['rows'])} omega0 values in {data['time_s']:.0f} s; the optimum leaves the "
          f"GDOP-optimal family below omega0 in {br if br else 'no bracket (no change on the grid)'}; written: {out}/ "
          f"(layouts/NAME.yaml with its exports NAME.csv, .mat, .json, .placement.md, .html)")
    return 0


def _fmt(x) -> str:
    if isinstance(x, bool) or x is None:
        return str(x)
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        return "inf" if math.isinf(x) else repr(x)
    return str(x)


def table_csv(rows: list[dict], columns) -> str:
    lines = [",".join(columns)]
    for r in rows:
        lines.append(",".join(_fmt(r[c]) for c in columns))
    return "\n".join(lines) + "\n"


def _g(x, digits: int = 6) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def table_md(data: dict) -> str:
    from ..studies.crb import table_rows

    s = data["settings"]
    rows = table_rows(data)
    head = ("| omega0 [rad/s] | lower bound | crb_worst optimum | smoothed | gap | rounds | GDOP excess | "
            "mean abs(u.r)/a | best GDOP-optimal | gain | GDOP-card optimum | triads | paper |")
    out = [f"# crb_worst: N = {s['n']} single free axes, sphere a = {s['size'] * 1000:g} mm, sigma = {s['sigma']:g} "
           "m/s^2", "",
           "True worst cases over all directions of omega [SI: m^2/s^4 + rad^2/s^4 + rad^2/s^2, unit weights]; "
           "'smoothed' is the power-mean surrogate over the final direction set, 'gap' (true - smoothed) / true; "
           "'GDOP excess' GDOP / sqrt(18/N) - 1 of the optimum; 'gain' (best GDOP-optimal - optimum) / best "
           "GDOP-optimal; 'lower bound' the closed form of layout_opt.crb.worst.crb_worst_lower_bound.", "", head,
           "|" + "---|" * 13]
    for r in rows:
        out.append("| " + " | ".join([
            f"{r['omega0']:g}", _g(r["lower_bound"]), _g(r["optimum_crb_worst"]), _g(r["optimum_smoothed"]),
            _g(r["optimum_gap"], 2),
            str(r["optimum_rounds"]), _g(r["optimum_gdop_excess"], 3), _g(r["optimum_tilt_mean"], 4),
            _g(r["family_crb_worst"]), _g(r["gain_over_family"], 3), _g(r["gdop_card_crb_worst"]),
            _g(r["triads_crb_worst"]), _g(r["paper_crb_worst"])]) + " |")
    out += ["", "Traces at the optimum's worst direction:", "",
            "| omega0 | tr CRB_f [m^2/s^4] | tr CRB_alpha [rad^2/s^4] | tr CRB_omega [rad^2/s^2] | omega_index "
            "min .. max | tilt min .. max |", "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['omega0']:g} | {_g(r['optimum_trace_f'])} | {_g(r['optimum_trace_alpha'])} | "
                   f"{_g(r['optimum_trace_omega'])} | {_g(r['optimum_omega_index_min'], 5)} .. "
                   f"{_g(r['optimum_omega_index_max'], 5)} | {_g(r['optimum_tilt_min'], 4)} .. "
                   f"{_g(r['optimum_tilt_max'], 4)} |")
    tr = data["transition"]
    out += ["", f"Transition ({tr['criterion']}): bracket {tr['bracket']}; mean tilt^2 extrapolated linearly to zero "
            f"at omega0 = {_g(tr.get('tilt_squared_zero'), 5)}", ""]
    for st in tr["steps"]:
        out.append(f"- omega0 = {st['omega0']:.6g}: GDOP excess {st['gdop_excess']:.3g}, mean abs(u.r)/a "
                   f"{st['tilt_mean']:.4g}, crb_worst {st['crb_worst']:.6g}")
    return "\n".join(out) + "\n"


BLIND_COLUMNS = ("layout", "family", "n", "blind", "exact", "min_singular_ratio", "n_blind_directions", "direction",
                 "static_rank")


def blind_rows(data: dict) -> list[dict]:
    out = []
    for r in data.get("blind", []):
        out.append({"layout": r["layout"], "family": r["family"], "n": r["n"], "blind": r["blind"], "exact": r["exact"],
                    "min_singular_ratio": r["min_singular_ratio"], "n_blind_directions": len(r["blind_directions"]),
                    "direction": " ".join(f"{x:.6f}" for x in r["direction"]), "static_rank": r["static_rank"]})
    return out


def blind_md(data: dict) -> str:
    rows = blind_rows(data)
    out = ["# Design card (results/sweep/design-card): blind to some rotation?", "",
           "min rho = min over omega directions of s_min / s_max of the scaled Fisher Jacobian (layout_opt.crb.blind); "
           "'exact': rank-deficient (min rho below 1e-11, zero to round-off); 'nearly': min rho below 1e-6 but "
           "positive (a bound >= 1e12 times its isotropic size: blind in practice). 'blind directions' counts the "
           "distinct minima below 1e-6 found from 8 refined grid points (a lower count: a blind curve has infinitely "
           "many).", "",
           "| layout | N | blind | min rho | blind directions | direction of the minimum |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        mark = "**exact**" if r["exact"] else "**nearly**" if r["blind"] else "no"
        out.append(f"| {r['layout']} | {r['n']} | {mark} | {r['min_singular_ratio']:.3g} | "
                   f"{r['n_blind_directions']} | {r['direction']} |")
    rb = data.get("random_blind", [])
    if rb:
        out += ["", "Random layouts (points uniform on the sphere, axes uniform; seeded), for comparison:", "",
                "| N | layouts | exactly blind | blind (incl. nearly) | min rho: smallest .. largest |",
                "|---|---|---|---|---|"]
        for r in rb:
            out.append(f"| {r['n']} | {r['layouts']} | {r['exact']} | {r['blind']} | {r['min_ratio_smallest']:.3g} .. "
                       f"{r['min_ratio_largest']:.3g} |")
    return "\n".join(out) + "\n"


def write_study(out: Path, data: dict, *, force: bool = False) -> None:
    from ..plots import save_figure
    from ..plots.crb import crb_vs_omega_figure, omega_index_maps_figure
    from ..studies.crb import TABLE_COLUMNS, table_rows

    with atomic_directory(out, command="crb-study", force=force) as tmp:
        tmp = Path(tmp)
        plain = {k: v for k, v in data.items() if k not in ("layouts", "maps")}
        if "maps" in data:
            plain["maps"] = {k: {"omega_index_min": float(m["omega_index"][m["omega_index"] < math.inf].min()),
                                 "omega_index_max_on_grid": float(m["omega_index"][m["omega_index"] < math.inf].max()),
                                 "grid": list(m["omega_index"].shape),
                                 "blind_directions": m["blind_directions"].tolist()} for k, m in data["maps"].items()}
        atomic_write_text(tmp / "study.json", dump_json(plain))
        atomic_write_text(tmp / "table.csv", table_csv(table_rows(data), TABLE_COLUMNS))
        atomic_write_text(tmp / "table.md", table_md(data))
        if "blind" in data:
            atomic_write_text(tmp / "blind.csv", table_csv(blind_rows(data), BLIND_COLUMNS))
            atomic_write_text(tmp / "blind.md", blind_md(data))
        (tmp / "layouts").mkdir()
        for name, lay in data["layouts"].items():
            write_layout_and_exports(tmp / "layouts" / f"{name}.yaml", lay)
        save_figure(crb_vs_omega_figure(data), tmp / "crb_vs_omega.png")
        if "maps" in data:
            titles = dict(MAP_TITLES)
            for k in data["maps"]:
                if k.startswith("crb-optimum-w"):
                    titles[k] = f"crb_worst optimum, omega0 = {k.removeprefix('crb-optimum-w')} rad/s"
                if k.startswith("gdop-family-best-w"):
                    titles[k] = f"best GDOP-optimal, omega0 = {k.removeprefix('gdop-family-best-w')} rad/s"
            save_figure(omega_index_maps_figure(data["maps"], titles=titles), tmp / "omega_index_maps.png")
