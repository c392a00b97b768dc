"""``layout-opt optimize PROBLEM.yaml``: multi-start design optimisation, results written atomically.

When the objective or a constraint holds a worst case over the directions of omega (a registry term with
``worst_over_directions``: ``crb_worst``, ``crb_f_alpha_worst``), the best start is then refined by the
exchange loop (:func:`layout_opt.optimize.worst_case.refine_worst_case`, the ``crb:`` section's
``exchange_tol`` / ``exchange_rounds``) and re-checked over another direction grid
(:func:`~layout_opt.optimize.worst_case.recheck`); result.json's ``worst_case`` object records the true
worst case, the re-check and every round.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

from ..config.common import check_design_size, check_workers
from ..config.layout_file import load_layout
from ..config.problem import MAX_COUNT, load_problem_file
from ..errors import InputError, short_repr
from ..export import EXPORT_FILES
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json, partial_path
from ..optimize import FEAS_TOL, optimize, stationarity
from ..optimize.serialize import result_dict, stationarity_dict
from ..optimize.worst_case import needs_exchange
from .export import write_layout_and_exports
from .progress import Progress

HELP = "optimise a layout for a problem YAML (multi-start, exact derivatives) and certify it"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("problem", help="problem YAML file")
    p.add_argument("--out", metavar="DIR", help="result directory (default results/<name>/; an interrupted "
                   "run writes DIR.partial/ instead)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--starts", type=int, metavar="K", help="number of random starts (overrides the file)")
    p.add_argument("--seed", type=int, metavar="S", help="run seed (overrides the file)")
    p.add_argument("--workers", type=int, metavar="W",
                   help="worker processes (overrides the file); at most the CPU cores unless --force-workers")
    p.add_argument("--force-workers", action="store_true", help="allow more workers than CPU cores")
    p.add_argument("--solver", metavar="NAME",
                   help="solver (overrides the file): auto (the default: nlopt:LD_LBFGS without constraint rows, "
                        "ipopt with them), or a solver's name, e.g. ipopt, nlopt:LD_SLSQP")
    p.add_argument("--reference", action="append", default=[], metavar="LAYOUT",
                   help="also evaluate this layout file as a start point (stationarity); repeatable")
    p.add_argument("--json", action="store_true", help="print result.json on stdout")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


class _Bar:
    """The progress over starts (:class:`~layout_opt.cli.progress.Progress`: a bar on a terminal, a line every
    few seconds when stderr is piped), called by the optimiser after each finished start."""

    def __init__(self, enabled: bool, total: int = 1):
        self.progress = Progress(total, "optimize", unit="starts", enabled=enabled)
        self.enabled = enabled
        self.best = math.inf

    def __call__(self, done: int, total: int, res) -> None:
        self.progress.total = max(total, 1)
        self.best = min(self.best, res.objective)
        val = f"{self.best:.9g}" if math.isfinite(self.best) else "none yet"
        self.progress.update(done, note=f"best {val}, last {res.status}")

    def close(self) -> None:
        self.progress.close()


def run(args: argparse.Namespace) -> int:
    problem, solver, file_refs = load_problem_file(args.problem)
    check_design_size(problem.n, command="optimize", file=args.problem,
                      linear=problem.scales_linearly(args.solver or solver.name))
    out = Path(args.out) if args.out else Path("results") / problem.name
    check_output_dir(out, force=args.force)
    check_output_dir(partial_path(out), force=args.force, flag="--out (partial result)")
    for flag, val, low in (("--starts", args.starts, 1), ("--seed", args.seed, 0), ("--workers", args.workers, 1)):
        if val is not None and val < low:
            raise InputError(f"{flag}: expected an integer >= {low}, got {val}")
    if args.starts is not None and args.starts > MAX_COUNT:
        raise InputError(f"--starts: expected at most {MAX_COUNT:,}, got {short_repr(args.starts)}")
    name = args.solver or solver.name
    options = solver.options if args.solver in (None, solver.name) else {}
    starts = args.starts or solver.starts
    seed = solver.seed if args.seed is None else args.seed
    workers = args.workers or solver.workers
    check_workers(workers, force=args.force_workers, source="--workers" if args.workers else "solver.workers",
                  file=None if args.workers else args.problem)
    try:
        from ..optimize import check_options

        check_options(name, options, n_constraints=problem.n_constraint_rows)
    except ValueError as exc:
        raise InputError(f"--solver: {exc}") from None

    references = []
    for ref in [*map(str, file_refs), *args.reference]:
        lay = load_layout(ref)
        entry = {"file": ref, "name": lay.name, "status": lay.meta.get("status")}
        try:
            entry.update(fits=True, **stationarity_dict(stationarity(problem, lay)))
        except ValueError as exc:
            entry.update(fits=False, reason=str(exc))
        references.append(entry)

    bar = _Bar(not args.quiet, 1 if problem.mounting.enumerated else starts)
    try:
        result = optimize(problem, solver=name, options=options, starts=starts, seed=seed, workers=workers,
                          progress=bar)
    finally:
        bar.close()
    worst = None
    if needs_exchange(problem) and result.best is not None and not problem.mounting.enumerated:
        if result.partial:
            result = dataclasses.replace(result, notes=(*result.notes, (
                "interrupted before the exchange loop: the best start is not refined; its value is a true worst "
                "case but possibly not the minimax of its basin")))
        else:
            result, worst = _exchange(problem, result, name, options, seed, quiet=args.quiet)
    if result.best_layout is not None:  # the layout file records the model it was designed for
        result = dataclasses.replace(result, best_layout=result.best_layout.with_meta(design_model=problem.model))
    data = result_dict(result, references=references)
    if worst is not None:
        data["worst_case"] = worst
    written = partial_path(out) if result.partial else out  # a partial result never replaces a complete one
    _write(written, result, data, force=args.force)
    if args.json:
        print(dump_json(data), end="")
    else:
        print(_summary(result, data, written))
    if result.partial:
        print(f"layout-opt: interrupted; partial result ({len(result.starts)} starts) written to {written}/; "
              f"{out} left as it was", file=sys.stderr)
        return 130
    return 0 if result.best is not None else 1


def _exchange(problem, result, solver: str, options: dict, seed: int, *, quiet: bool):
    """The exchange loop from the multi-start's best start, then the re-check: (refined result, report).

    An interrupt during the loop keeps the multi-start's result, marked partial (not refined)."""
    from ..optimize.worst_case import refine_worst_case, refined_result

    spec = problem.crb_spec
    if not quiet:
        print(f"optimize: exchange loop on the best start (worst case over directions, tol {spec.exchange_tol:g}, "
              f"at most {spec.exchange_rounds} re-optimisations) ...", file=sys.stderr, flush=True)
    try:
        ex = refine_worst_case(problem, result, solver=solver, options=options, tol=spec.exchange_tol,
                               max_rounds=spec.exchange_rounds, seed=seed)
        return refined_result(result, ex)
    except KeyboardInterrupt:
        note = ("interrupted during the exchange loop: the best start is the multi-start's, not refined; its "
                "value is a true worst case but possibly not the minimax of the basin")
        return dataclasses.replace(result, partial=True, notes=(*result.notes, note)), None


def _write(out: Path, result, data: dict, *, force: bool = False) -> None:
    from ..plots import save_figure
    from ..plots.optimize import layout_figure, starts_figure

    with atomic_directory(out, command="optimize", force=force) as tmp:
        tmp = Path(tmp)
        atomic_write_text(tmp / "result.json", dump_json(data))
        if result.best_layout is not None:
            write_layout_and_exports(tmp / "layout.yaml", result.best_layout)  # records design_model
            how = (f"exact enumeration of {result.facts.get('selections_evaluated')} selections"
                   if result.problem.mounting.enumerated else f"best of {len(result.starts)} starts")
            title = (f"{result.problem.name}: {how}, "
                     f"{result.problem.objective_name} = {result.best.objective:.6f} (model {result.problem.model})")
            save_figure(layout_figure(result.best_layout, title=title, mount=result.problem.mounting,
                                      min_separation=result.problem.min_separation, keep_out=result.problem.keep_out,
                                      units=result.problem.units),
                        tmp / "layout.png")
        save_figure(starts_figure(result), tmp / "starts.png")


def _summary(result, data: dict, out: Path) -> str:
    from ..optimize import AutoChoice

    prob = result.problem
    where = prob.mounting.phrase
    sym = f", symmetry {prob.symmetry}" if prob.symmetry else ""
    lines = [f"problem {prob.name}: N = {prob.n} {prob.units} ({prob.axes} axes) on {where} = {prob.size:g} m{sym}, "
             f"model {prob.model}, objective {prob.objective_name}"]
    enumerated = prob.mounting.enumerated
    if enumerated:
        k = result.facts.get("selections_evaluated")
        lines.append(f"solver: exact enumeration of {k if k is not None else 'all'} selections in "
                     f"{result.time_s:.2f} s" + (" (PARTIAL)" if result.partial else ""))
    else:
        if result.solver_requested == "auto":  # the door's choice, as auto_choice's line says it
            lines.append(AutoChoice(result.solver, {}, result.solver_reason).line)
        lines.append(f"solver {result.solver}: {len(result.starts)}/{result.n_starts} starts in {result.time_s:.2f} s"
                     + (" (PARTIAL)" if result.partial else ""))
    counts: dict[str, int] = {}
    for s in result.starts:
        counts[s.status] = counts.get(s.status, 0) + 1
    if not enumerated:
        lines.append("status: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    if result.best is None:
        lines.append("no start reached a finite feasible value")
    else:
        ind = result.best.indices
        where = result.best.piece if enumerated else f"start {result.best.index}, {result.best.piece}"
        lines.append(f"best: {prob.objective_name} = {result.best.objective:.9f} ({where}); "
                     f"p_gdop {ind['p_gdop']:.6f}, w_gdop {ind['w_gdop']:.6f}, "
                     f"gdop {ind['gdop']:.6f}")
        if not (len(prob.objective) == 1 and prob.objective[0][1] == 1.0):
            lines.append(_terms_line(prob, ind, result.best.objective))
    agree = ""
    if result.best is not None and not enumerated:
        at_best = sum(1 for s in result.starts if s.objective - result.best.objective <= prob.certify_tol)
        agree = f"{at_best} of {len(result.starts)} starts at the best value (within {prob.certify_tol:g})"
        if data.get("worst_case") is not None:  # the starts' values are before the exchange loop refined the best
            agree += " (the starts' values are before the exchange loop)"
    if result.bound is not None:
        lines.append(f"bound {result.bound:.9f}: {'CERTIFIED global optimum' if result.certified else 'not certified'}"
                     + (f", gap {result.gap:.3g}" if result.gap is not None else "")
                     + ("" if enumerated else f"; {result.success_count} of {len(result.starts)} starts within "
                        f"{prob.certify_tol:g} of the bound") + (f"; {agree}" if agree else ""))
    elif agree:
        lines.append(f"no closed-form bound for this objective; {agree}")
    for ref in data["references"]:
        if ref.get("fits"):
            verdict = "stationary" if ref["stationary"] else "NOT stationary"
            lines.append(f"reference {ref['name']}: {prob.objective_name} = {ref['objective']:.9f}, gradient norm "
                         f"on the manifold {ref['grad_norm']:.3g} ({verdict})")
        else:
            lines.append(f"reference {ref['name']}: does not fit the problem ({ref['reason']})")
    facts = result.facts
    if "indices_normalised_by_bounding_radius" in facts:
        nz = facts["indices_normalised_by_bounding_radius"]
        lines.append(f"bounding radius R = {facts['layout_bounding_radius']:.6g} m (mount "
                     f"{facts['mount_bounding_radius']:.6g} m); normalised by R: w_gdop {nz['w_gdop']:.6f}, "
                     f"gdop {nz['gdop']:.6f}")
    tol_m = FEAS_TOL * prob.size  # the feasibility rule for lengths: short by at most 1e-7 a [m]

    def short(v: float, sep: str) -> str:
        if v > tol_m:
            return f"{sep} VIOLATED by {v:.3g} m"
        return f"{sep} short by {v:.2g} m, within the feasibility rule (1e-7 a = {tol_m:.2g} m)" if v > 0 else ""

    for key, rep in facts.get("mount_constraints", {}).items():
        if key == "min_separation":
            lines.append(f"min_separation {rep['required']:g} m: achieved {rep['achieved']:.6g} m"
                         + short(rep["violation"], ","))
        elif key == "board":  # a board's outline, keep-outs and footprints (layout_opt.geometry.board)
            gaps = [f"{k['keep_out']} {k['nearest_gap'] * 1e3:.4g} mm" for k in rep["keep_outs"]]
            if "footprints" in rep:
                gaps.append(f"footprints {rep['footprints']['nearest_gap'] * 1e3:.4g} mm")
            lines.append(f"board clearances (required {rep['clearance'] * 1e3:g} mm): " + ", ".join(gaps)
                         + short(rep["violation"], ";"))
        elif key == "keep_out":
            for cone in rep:
                bad = " (VIOLATED)" if cone["violation_deg"] > 1e-7 else ""
                lines.append(f"keep-out cone {cone['angle_deg']:g} deg around {cone['direction']}: nearest unit at "
                             f"{cone['achieved_deg']:.4f} deg{bad}")
    worst = data.get("worst_case")
    if worst is not None:
        ex = worst["exchange"]
        lines.append(f"exchange loop: {worst['rounds']} re-optimisation(s), "
                     f"{len(ex['added_directions'])} direction(s) added, final beta {ex['final_beta']:g}; "
                     f"{ex['message']}; multi-start best {worst['multistart_best_objective']:.9g}")
        for c in worst["recheck"]:
            lines.append(f"true worst case {c['term']} = {c['true']:.9g} (direction "
                         f"[{', '.join(f'{x:.4f}' for x in c['direction'])}]); re-checked over "
                         f"{c['n_directions']} directions + refinement: {c['recheck']:.9g} (relative difference "
                         f"{c['relative_difference']:.2g})")
    for note in result.notes:
        lines.append(f"note: {note}")
    exports = ", ".join(EXPORT_FILES.values())
    lines.append(f"written: {out}/result.json, layout.yaml, {exports}, layout.png, starts.png" if result.best_layout
                 is not None else f"written: {out}/result.json, starts.png")
    return "\n".join(lines)


def _terms_line(prob, indices: dict, value: float) -> str:
    """Each term of a weighted objective at the best layout: its value, weight and share of the sum."""
    from ..terms import TERMS

    parts = []
    for k, w in prob.objective:
        v = indices.get(k)
        if v is None:
            continue
        unit = "" if TERMS[k].unit == "1" else f" {TERMS[k].unit}"
        parts.append(f"{k} {v:.6g}{unit} (weight {w:g}, contributes {w * v * v:.6g})")
    return f"weighted objective = sum of weight x term^2 = {value:.9g}: " + ", ".join(parts)
