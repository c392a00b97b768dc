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
        out.append(f"| {d['problem']} | {d['layout']} ({st}) | yes ({d['piece']}) | {_g(d['objective'], '.6f')} | "
                   f"{_g(d['bound'], '.6f')} | {_g(d['gradient_norm'], '.3g')} | "
                   f"{_g(eig[0] if eig else None, '.3g')} | {zm} | "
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
    """table.json and table.md, each written atomically (other files in ``out`` are kept)."""
    atomic_write_text(out / "table.json", dump_json(rows))
    atomic_write_text(out / "table.md", _README + table_markdown(rows))


STARTS_STUDY = {"n": 11, "units": "single", "axes": "tangent", "model": "11", "grid": 30, "angles": 4,
                "starts": 24, "sigma": 0.05, "seed": 0}


def relaxation_report(size: float = 0.035) -> dict:
    """Certificates on the standard candidate sets and the starts study (rounded like the table)."""
    import warnings

    from ..optimize import optimize
    from ..problem import DesignProblem
    from ..relax import sphere_candidates
    from ..verify import relaxation_cases, relaxation_certificate, relaxation_starts_study

    certs = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # cvxpy's "solution may be inaccurate": the status says it
        for case in relaxation_cases(size):
            c = relaxation_certificate(case["candidates"], case["n_units"], model=case["model"],
                                       closed_form=case["closed_form"], closed_form_note=case["note"],
                                       label=case["label"])
            entry = {"label": c.label, "candidates": c.description, "m": c.m, "unit_size": c.unit_size,
                     "n_units": c.n_units, "n": c.n_units * c.unit_size, "model": c.model, "status": c.status,
                     "relaxation_bound_gdop": c.bound_gdop, "selection_gdop": c.selection_gdop, "gap": c.gap,
                     "closed_form": c.closed_form, "closed_form_note": c.closed_form_note,
                     "relaxation_tighter": c.relaxation_tighter, "certifies": c.statement()}
            if "problem" in case:  # model 9: the exact face-pattern enumeration over the whole mount
                res = optimize(case["problem"], starts=2, seed=0)
                entry["exact_optimum_gdop"] = res.best.objective if res.best else None
                entry["exact_optimum_piece"] = res.best.piece if res.best else None
            certs.append(entry)
        st = STARTS_STUDY
        prob = DesignProblem(name=f"starts-{st['units']}-{st['axes']}-{st['n']}-model{st['model']}", n=st["n"],
                             size=size, units=st["units"], axes=st["axes"], model=st["model"])
        cand = sphere_candidates(st["grid"], size, units=st["units"], angles=st["angles"])
        study = relaxation_starts_study(prob, cand, starts=st["starts"], sigma=st["sigma"], seed=st["seed"])
    starts = {
        "problem": study.problem, "objective": prob.objective_name, "model": prob.model, "solver": study.solver,
        "starts": study.starts, "sigma": study.sigma, "seed": study.seed, "tol": study.tol, "best": study.best,
        "closed_form": prob.bound(), "candidates": cand.description,
        "relaxation_selection_gdop": study.relaxation_gdop, "relaxation_bound_gdop": study.relaxation_bound,
        "random": {"values": list(study.random_values), "status": list(study.random_status),
                   "successes": study.random_successes},
        "relaxation": {"values": list(study.relax_values), "status": list(study.relax_status),
                       "successes": study.relax_successes},
    }
    return _rounded({"certificates": certs, "starts": starts, "settings": dict(STARTS_STUDY)})


def relaxation_markdown(data: dict) -> str:
    out = ["| case | candidates | N | model | relaxation bound | rounded+polished | closed-form | tighter | "
           "exact optimum (model 9 enumeration) |", "|" + "---|" * 9]
    for c in data["certificates"]:
        rb = "-" if c["relaxation_bound_gdop"] is None else f"{c['relaxation_bound_gdop']:.6f}"
        ex = c.get("exact_optimum_gdop")
        desc = c["candidates"].replace("|", "")  # no table pipes
        out.append(f"| {c['label']} | {c['m']}: {desc} | {c['n']} | {c['model']} | {rb} | "
                   f"{c['selection_gdop']:.6f} | {c['closed_form']:.6f} | {'yes' if c['relaxation_tighter'] else 'no'}"
                   f" | {'-' if ex is None else f'{ex:.6f}'} |")
    s = data["starts"]
    out += ["", f"Starts study ({s['problem']}, {s['solver']}, {s['starts']} starts each): random "
                f"{s['random']['successes']}/{s['starts']}, relaxation-seeded {s['relaxation']['successes']}/"
                f"{s['starts']} reach the best value {s['best']:.9f} (within {s['tol']:g})."]
    return "\n".join(out) + "\n"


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
