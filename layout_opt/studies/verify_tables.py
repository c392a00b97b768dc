"""The verify studies behind ``results/verify/``: the stationarity table of the paper's and the reference
layouts, and the convex relaxation as a certificate and a source of starts (``run``-style functions that
return data; :mod:`layout_opt.cli.verify` writes the files)."""

from __future__ import annotations

import math
from pathlib import Path

from ..config.common import read_yaml_mapping
from ..config.layout_file import load_layout
from ..config.problem import load_problem_file
from ..errors import InputError
from ..verify import Tolerances, verification_dict, verify


def _g(x, spec: str) -> str:
    """A number of the table: ``format(x, spec)`` ('inf', 'nan' as such), 'none' for None."""
    return "none" if x is None else format(x, spec)


__all__ = ["verify_table", "table_markdown", "relaxation_report", "relaxation_markdown", "TABLE_DIGITS", "TINY",
           "STARTS_STUDY"]


TABLE_DIGITS = 9  # significant digits of the committed table


TINY = 1e-13  # |x| below this is written as 0 in the committed table (round-off, machine dependent)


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
