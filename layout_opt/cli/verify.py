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
from ..config.layout_file import choose_model, design_model, load_layout
from ..config.problem import load_problem_file, problem_from_mapping
from ..errors import InputError
from ..io import atomic_write_text, dump_json
from ..studies.verify_tables import relaxation_markdown, relaxation_report, table_markdown, verify_table
from ..verify import Tolerances, verification_dict, verify

HELP = "check that a layout is a KKT point / local / global minimum of a problem (stationarity, Hessian)"

DEFAULT_SPEC = "problems/verify/table.yaml"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("layout", nargs="?", help="layout YAML file")
    p.add_argument("--problem", metavar="YAML", help="problem YAML file the layout is checked against")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--table", metavar="DIR", help="verify the spec's problems x layouts, write DIR/table.{json,md}")
    p.add_argument("--relaxation", metavar="DIR",
                   help="relaxation certificates (cube, board triads, model 9) and the relaxation-vs-random starts "
                        "study; writes DIR/relaxation.{json,md} and DIR/relaxation_starts.png")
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
    if args.relaxation:
        if args.layout or args.problem or args.table:
            raise InputError("--relaxation runs its own fixed cases; give no LAYOUT, --problem or --table")
        data = relaxation_report()
        write_relaxation(Path(args.relaxation), data)
        print(relaxation_markdown(data), end="")
        print(f"written: {args.relaxation}/relaxation.json, relaxation.md, relaxation_starts.png")
        return 0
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
    # the problem file's model when it names one, else the layout's design model, else problem files' default 6
    raw = read_yaml_mapping(args.problem, what="problem")
    choice = choose_model(layout, given=((problem.model if "model" in raw else None, "the problem's model"),),
                          default=problem.model, default_why="the model of a problem file without model:")
    if choice["model"] != problem.model:
        try:
            problem, _ = problem_from_mapping({**raw, "model": choice["model"]}, file=args.problem)
        except InputError as err:
            raise InputError(f"{err.message} (model {choice['model']} is the design_model of {args.layout}; "
                             "give model: in the problem file to check another)", file=err.file, key=err.key) from None
    v = verify(problem, layout, tol=tol)
    data = verification_dict(v)
    data["model_choice"] = choice
    dm = design_model(layout)
    if dm is not None and dm != choice["model"]:
        data["notes"] = [*data.get("notes", []), f"the layout was designed for model {dm}, checked with "
                         f"{choice['text']}"]
    if args.json:
        print(dump_json(data), end="")
    else:
        print(summary_text(data))
    return 0 if v.fits else 1


def _g(x, spec: str) -> str:
    """A number of the summary: ``format(x, spec)`` ('inf', 'nan' as such), 'none' for None."""
    return "none" if x is None else format(x, spec)


def summary_text(d: dict) -> str:
    """Human-readable lines of one verification dict (every value may be None: a degenerate layout)."""
    lines = [f"layout {d['layout']} ({d['layout_status'] or 'no status'}) as a point of problem {d['problem']}"]
    if d.get("model_choice"):
        lines.append(f"checked with {d['model_choice']['text']}")
    if not d["fits"]:
        lines.append(f"classification: not_on_mount ({d['reason']})")
        return "\n".join(lines)
    lines.append(f"piece {d['piece']}: {d['n_params']} parameters = {d['tangent_dim']} tangent + "
                 f"{d['gauge_dim']} gauge directions (null by construction, projected out)")
    ind = d["indices"]
    lines.append(f"objective {_g(d['objective'], '.9g')} (p_gdop {_g(ind['p_gdop'], '.6f')}, "
                 f"w_gdop {_g(ind['w_gdop'], '.6f')}, gdop {_g(ind['gdop'], '.6f')})")
    degenerate = d["objective"] is None or not math.isfinite(d["objective"])
    if degenerate:
        lines.append("degenerate layout: the objective is not finite (the problem's model does not identify its "
                     "unknowns from this layout); no derivatives, Hessian or zero modes exist here")
    for name, c in d["checks"].items():
        lines.append(f"  {name:<20s} {_g(c['value'], '.3g')} (tol {_g(c['tol'], '.3g')}) "
                     f"{'ok' if c['passed'] else 'FAILED'}")
    eig = d["hessian_eigenvalues"]
    if eig and not degenerate:
        lines.append(f"Hessian of the Lagrangian on the tangent space: {len(eig)} eigenvalues, "
                     f"min {_g(eig[0], '.3g')}, max {_g(eig[-1], '.3g')}; {d['zero_modes']} zero modes "
                     f"(|eig| <= {_g(d['zero_tol'], '.3g')})")
    if not degenerate:
        ex = d["zero_mode_explanation"]
        lines.append("zero modes: " + ", ".join(f"{k} {v}" for k, v in ex.items()))
        if d["rotation_residual"] is not None:
            lines.append(f"rotation generators: |H v| / |v| <= {d['rotation_residual']:.3g}")
    lines.append(f"classification: {d['classification']}")
    if d["bound"] is not None:
        lines.append(f"closed-form bound {_g(d['bound'], '.9g')}, gap {_g(d['gap'], '.3g')}: "
                     + ("CERTIFIED global minimum" if d["certified_global"] else "not certified"))
    for note in d["notes"]:
        lines.append(f"note: {note}")
    return "\n".join(lines)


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
    """table.json and table.md, each written atomically (other files in ``out`` are kept)."""
    atomic_write_text(out / "table.json", dump_json(rows))
    atomic_write_text(out / "table.md", _README + table_markdown(rows))


_RELAX_README = """# The convex relaxation as a certificate and as a source of starts

Produced by `layout-opt verify --relaxation results/verify` (code: `relaxation_certificate`,
`relaxation_starts_study`, `relaxation_cases` in `layout_opt/verify.py`, on `layout_opt.relax.relax`);
`tests/test_relax_integration.py` checks it. What a relaxation bound certifies: no selection of n units
**from that candidate set** has a lower effective GDOP. It is not a bound for layouts off the candidates;
the closed-form trace bound is valid for every layout on the mount but may be unattainable. "tighter" =
the relaxation bound exceeds the closed form, i.e. it proves something the closed form does not.

"""


def write_relaxation(out: Path, data: dict) -> None:
    from ..plots import save_figure
    from ..plots.verify import starts_study_figure

    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "relaxation.json", dump_json(data))
    atomic_write_text(out / "relaxation.md", _RELAX_README + relaxation_markdown(data))
    save_figure(starts_study_figure(data["starts"]), out / "relaxation_starts.png")
