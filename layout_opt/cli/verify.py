"""``layout-opt verify LAYOUT --problem PROBLEM.yaml``: KKT, second-order and global checks of a layout.

``layout-opt verify --table DIR [--spec problems/verify/table.yaml]`` runs every problem of the spec
against every layout of the spec with the same N and writes DIR/table.json and DIR/table.md (the
committed ``results/verify/``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..config.common import read_yaml_mapping
from ..config.layout_file import load_layout
from ..config.problem import load_problem_file
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, dump_json
from ..verify import Tolerances, verification_dict, verify

HELP = "check that a layout is a KKT point / local / global minimum of a problem (stationarity, Hessian)"

DEFAULT_SPEC = "problems/verify/table.yaml"
TABLE_DIGITS = 9  # significant digits of the committed table
TINY = 1e-13  # |x| below this is written as 0 in the committed table (round-off, machine dependent)


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("layout", nargs="?", help="layout YAML file")
    p.add_argument("--problem", metavar="YAML", help="problem YAML file the layout is checked against")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--table", metavar="DIR", help="verify the spec's problems x layouts, write DIR/table.{json,md}")
    p.add_argument("--spec", metavar="YAML", default=DEFAULT_SPEC,
                   help=f"with --table: problems and layouts to check (default {DEFAULT_SPEC})")
    p.add_argument("--gradient-tol", type=float, metavar="T", default=Tolerances.gradient,
                   help=f"stationarity tolerance, relative to 1 + |f| (default {Tolerances.gradient:g})")
    p.add_argument("--zero-tol", type=float, metavar="T", default=Tolerances.zero,
                   help=f"zero-mode tolerance relative to the largest |eigenvalue| (default {Tolerances.zero:g})")


def run(args: argparse.Namespace) -> int:
    for flag, val in (("--gradient-tol", args.gradient_tol), ("--zero-tol", args.zero_tol)):
        if not (math.isfinite(val) and val > 0):
            raise InputError(f"{flag}: expected a positive number, got {val!r}")
    tol = Tolerances(gradient=args.gradient_tol, zero=args.zero_tol)
    if args.table:
        if args.layout or args.problem:
            raise InputError("--table runs the spec's problems and layouts; give no LAYOUT or --problem")
        rows = verify_table(args.spec, tol=tol)
        write_table(Path(args.table), rows)
        print(table_markdown(rows), end="")
        print(f"written: {args.table}/table.json, table.md")
        return 0
    if not args.layout or not args.problem:
        raise InputError("expected LAYOUT and --problem PROBLEM.yaml (or --table DIR)")
    problem, _, _ = load_problem_file(args.problem)
    layout = load_layout(args.layout)
    v = verify(problem, layout, tol=tol)
    data = verification_dict(v)
    if args.json:
        print(dump_json(data), end="")
    else:
        print(summary_text(data))
    return 0 if v.fits else 1


def summary_text(d: dict) -> str:
    """Human-readable lines of one verification dict."""
    lines = [f"layout {d['layout']} ({d['layout_status'] or 'no status'}) as a point of problem {d['problem']}"]
    if not d["fits"]:
        lines.append(f"classification: not_on_mount ({d['reason']})")
        return "\n".join(lines)
    lines.append(f"piece {d['piece']}: {d['n_params']} parameters = {d['tangent_dim']} tangent + "
                 f"{d['gauge_dim']} gauge directions (null by construction, projected out)")
    ind = d["indices"]
    lines.append(f"objective {d['objective']:.9g} (p_gdop {ind['p_gdop']:.6f}, w_gdop {ind['w_gdop']:.6f}, "
                 f"gdop {ind['gdop']:.6f})")
    for name, c in d["checks"].items():
        lines.append(f"  {name:<20s} {c['value']:.3g} (tol {c['tol']:.3g}) {'ok' if c['passed'] else 'FAILED'}")
    eig = d["hessian_eigenvalues"]
    if eig:
        lines.append(f"Hessian of the Lagrangian on the tangent space: {len(eig)} eigenvalues, min {eig[0]:.3g}, "
                     f"max {eig[-1]:.3g}; {d['zero_modes']} zero modes (|eig| <= {d['zero_tol']:.3g})")
    ex = d["zero_mode_explanation"]
    lines.append("zero modes: " + ", ".join(f"{k} {v}" for k, v in ex.items()))
    if d["rotation_residual"] is not None:
        lines.append(f"rotation generators: |H v| / |v| <= {d['rotation_residual']:.3g}")
    lines.append(f"classification: {d['classification']}")
    if d["bound"] is not None:
        lines.append(f"closed-form bound {d['bound']:.9g}, gap {d['gap']:.3g}: "
                     + ("CERTIFIED global minimum" if d["certified_global"] else "not certified"))
    for note in d["notes"]:
        lines.append(f"note: {note}")
    return "\n".join(lines)


def verify_table(spec_path: str | Path, *, tol: Tolerances | None = None) -> list[dict]:
    """Verification dicts for every (problem, layout with the same N) of the spec file."""
    spec = read_yaml_mapping(spec_path, what="verify table spec")
    base = Path(spec_path).parent
    for key in ("problems", "layouts"):
        if not isinstance(spec.get(key), list) or not spec[key]:
            raise InputError("expected a non-empty list of file paths", file=str(spec_path), key=key)
    extra = set(spec) - {"problems", "layouts"}
    if extra:
        raise InputError("unknown key (allowed: problems, layouts)", file=str(spec_path), key=sorted(extra)[0])
    layouts = [(str(p), load_layout(base / p)) for p in spec["layouts"]]
    rows = []
    for pf in spec["problems"]:
        problem, _, _ = load_problem_file(base / pf)
        for lf, lay in layouts:
            if lay.n != problem.n:
                continue
            d = _rounded(verification_dict(verify(problem, lay, tol=tol)))
            d = {"problem_file": str(pf), "layout_file": lf, **d}
            rows.append(d)
    return rows


def _rounded(x):
    if isinstance(x, float):
        if not math.isfinite(x):
            return x
        if abs(x) < TINY:
            return 0.0
        return float(f"{x:.{TABLE_DIGITS}g}")
    if isinstance(x, dict):
        return {k: _rounded(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_rounded(v) for v in x]
    return x


def table_markdown(rows: list[dict]) -> str:
    head = ("| problem | layout (status) | fits | objective | bound | gradient norm | min eig | zero modes "
            "(rot / point rot / unit axes / information / unexplained) | classification | certified global |")
    out = [head, "|" + "---|" * 10]
    for d in rows:
        st = d["layout_status"] or "-"
        if not d["fits"]:
            out.append(f"| {d['problem']} | {d['layout']} ({st}) | no: {d['reason']} | | | | | | not_on_mount | |")
            continue
        ex = d["zero_mode_explanation"]
        zm = (f"{d['zero_modes']} ({ex['rotations']} / {ex['point_rotations']} / {ex['unit_axes']} / "
              f"{ex['information']} / {ex['unexplained']})")
        eig = d["hessian_eigenvalues"]
        out.append(f"| {d['problem']} | {d['layout']} ({st}) | yes ({d['piece']}) | {d['objective']:.6f} | "
                   f"{d['bound']:.6f} | {d['gradient_norm']:.3g} | {eig[0]:.3g} | {zm} | "
                   f"{d['classification']} | {'yes' if d['certified_global'] else 'no'} |")
    return "\n".join(out) + "\n"


_README = """# Stationarity and optimality of the paper's and the reference layouts

Produced by `layout-opt verify --table results/verify` (spec: `problems/verify/table.yaml`; the code is
`layout_opt/verify.py`, the command `layout_opt/cli/verify.py`); `tests/test_verify.py` regenerates it and
compares. `table.json` holds every field of `layout-opt verify --json` per row (floats to 9 significant
digits, |x| < 1e-13 written as 0).

Layout status as in the layout files: `documented` = the paper's own geometry (Table I); `reconstruction` /
`guess` = geometries built to reproduce a row of the paper's Table II, NOT the cited authors' documented
geometry; `derived` = designed here (square-triads-12 is a constructed saddle, a test of the checker).
Problems `single-tangent-12-r0707` and `triaxial-12-r0866` are spheres of the radius the wang-* guesses
actually have (their w'GDOP is normalised by that radius, not by 35 mm).

Columns: gradient norm = |projected gradient of the Lagrangian| on the tangent space (gauge directions of the
chart-free parameterisation removed); min eig = smallest eigenvalue of the Lagrangian Hessian on the tangent
space of the active constraints; zero modes explained by whole-body rotations / rotations of the mounting
points alone (body-aligned triads) / rotations of one unit's axes (dual in-plane angle, triad frame) /
directions that keep the effective information matrix S fixed to first order (families such as the model-6
continuum A = D = (N/3) I, B = 0) / unexplained. Certified global = stationary, feasible and within
certify_tol of the closed-form bound.

"""


def write_table(out: Path, rows: list[dict]) -> None:
    with atomic_directory(out) as tmp:
        tmp = Path(tmp)
        atomic_write_text(tmp / "table.json", dump_json(rows))
        atomic_write_text(tmp / "table.md", _README + table_markdown(rows))
