"""Sweeps: one base problem, families of overrides, a list of N each; every problem optimised and tabulated.

::

    name: design-card
    description: ...
    base: ../paper-sphere-dual-12.yaml      # a problem file (relative to this file) or an inline mapping
    solver: {name: ipopt, starts: 4, seed: 0, options: {}}   # for every problem (overrides the base's)
    families:
      - label: sphere-free                  # becomes part of each problem's name
        set: {units: single, axes: free, model: "6"}   # any problem keys (mount, units, axes, model, ...)
        n: [9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
    vary: {}                                # optional: extra keys with value lists, crossed with every family

Execution (:func:`run_sweep`): one task per problem, submitted to a ``concurrent.futures`` executor: a
process pool of ``workers`` (spawn context, persistent across the sweep, so every worker keeps its
per-process caches: compiled CasADi functions and IPOPT solver objects per piece, orbit types, face
patterns) or any executor passed in, e.g. a Dask ``distributed.Client().get_executor()`` or Ray's
``ray.util.multiprocessing`` pool wrapped as an executor - an optional extra, not a dependency: tasks
are plain picklable data (:class:`~layout_opt.problem.DesignProblem` and solver settings) and return
plain rows. Each problem's multi-start runs inline inside its task (``workers=1``), so the result of
every problem does not depend on the number of workers or on the executor.

Rows (:class:`SweepRow`): N, family, mount, units, axes, model, the best of each index (at the best
layout), the bound of the objective, the gap, certified, how many starts reached the best value
(within the problem's certify_tol) and the bound, pieces searched of the enumeration, time.
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import math
import multiprocessing
import signal
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from .config.common import read_yaml_mapping, validate_model
from .errors import InputError
from .optimize import interrupt

__all__ = ["SweepSpec", "SweepRow", "SweepResult", "load_sweep", "sweep_from_mapping", "run_sweep", "run_task"]


class _Family(BaseModel):
    model_config = ConfigDict(extra="forbid")

    label: str
    set: dict[str, Any] = Field(default_factory=dict)
    n: list[int] = Field(min_length=1)


class _Solver(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = "ipopt"
    starts: int = Field(default=4, ge=1)
    seed: int = Field(default=0, ge=0)
    options: dict[str, Any] = Field(default_factory=dict)


class _SweepFile(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str
    description: str = ""
    base: str | dict[str, Any]
    solver: _Solver = Field(default_factory=_Solver)
    families: list[_Family] = Field(min_length=1)
    vary: dict[str, list[Any]] = Field(default_factory=dict)


@dataclass(frozen=True)
class SweepTask:
    """One problem of a sweep (plain picklable data)."""

    index: int
    family: str
    problem: Any  # DesignProblem
    solver: str
    options: dict
    starts: int
    seed: int


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: its tasks, in the file's order."""

    name: str
    description: str
    tasks: tuple[SweepTask, ...]
    source: str = ""


@dataclass(frozen=True)
class SweepRow:
    index: int
    family: str
    name: str
    n: int
    mount: str
    units: str
    axes: str
    model: str
    symmetry: str | None
    objective: str
    best: float
    p_gdop: float
    w_gdop: float
    gdop: float
    gdop_normalised: float  # GDOP with the layout's bounding radius as the length (fair across mounts)
    bounding_radius: float
    bound: float | None
    gap: float | None
    certified: bool
    degenerate: bool
    starts: int
    reached_best: int
    reached_bound: int
    statuses: dict
    pieces_searched: int
    pieces_total: int
    time_s: float
    layout: dict | None = field(default=None, repr=False)


@dataclass(frozen=True)
class SweepResult:
    name: str
    description: str
    rows: tuple[SweepRow, ...]
    workers: int
    executor: str
    time_s: float


def sweep_from_mapping(data: dict[str, Any], *, file: str | None = None, base_dir: Path | None = None) -> SweepSpec:
    """Validate a sweep mapping and build every problem (one-line InputError naming the key otherwise)."""
    from .config.problem import problem_from_mapping

    spec: _SweepFile = validate_model(_SweepFile, data, file=file)  # type: ignore[assignment]
    if isinstance(spec.base, str):
        path = (base_dir or Path(".")) / spec.base
        base = read_yaml_mapping(path, what="problem")
    else:
        base = dict(spec.base)
    base = {k: v for k, v in base.items() if k not in ("references", "solver")}
    tasks = []
    keys = sorted(spec.vary)
    for fi, fam in enumerate(spec.families):
        for combo in itertools.product(*[spec.vary[k] for k in keys]) if keys else [()]:
            extra = dict(zip(keys, combo, strict=True))
            for n in fam.n:
                label = fam.label + "".join(f"-{k}{v}" for k, v in extra.items())
                data_p = {**base, **fam.set, **extra, "n": n, "name": f"{spec.name}-{label}-n{n}",
                          "solver": {"name": spec.solver.name, "options": spec.solver.options}}
                try:
                    problem, _ = problem_from_mapping(data_p, file=None)
                except InputError as exc:
                    raise InputError(f"family {fam.label!r}, n = {n}: {exc}", file=file,
                                     key=f"families[{fi}]") from None
                tasks.append(SweepTask(index=len(tasks), family=label, problem=problem, solver=spec.solver.name,
                                       options=dict(spec.solver.options), starts=spec.solver.starts,
                                       seed=spec.solver.seed))
    return SweepSpec(name=spec.name, description=spec.description, tasks=tuple(tasks), source=str(file or ""))


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep YAML file (the base problem path is relative to it)."""
    data = read_yaml_mapping(path, what="sweep")
    return sweep_from_mapping(data, file=str(path), base_dir=Path(path).parent)


def run_task(task: SweepTask) -> SweepRow:
    """Optimise one problem (inline multi-start) and summarise it as a row."""
    from .optimize import optimize

    t0 = time.perf_counter()
    res = optimize(task.problem, solver=task.solver, options=task.options or None, starts=task.starts,
                   seed=task.seed, workers=1)
    if res.partial:  # a stop signal (or Ctrl-C) cut the problem's multi-start short: stop the sweep too
        raise interrupt.Interrupted(interrupt.requested() or signal.SIGINT)
    prob = task.problem
    inf = math.inf
    best = res.best
    ind = best.indices if best is not None else {"p_gdop": inf, "w_gdop": inf, "gdop": inf}
    val = best.objective if best is not None else inf
    tol = prob.certify_tol
    statuses: dict[str, int] = {}
    for s in res.starts:
        statuses[s.status] = statuses.get(s.status, 0) + 1
    facts = res.facts
    norm = facts.get("indices_normalised_by_bounding_radius", {}).get("gdop", inf)
    from .symbolic import compile_problem

    compile_problem.cache_clear()  # tasks share no compiled problem, and each holds ~40-60 MB of CasADi functions
    return SweepRow(
        index=task.index, family=task.family, name=prob.name, n=prob.n, mount=prob.mount, units=prob.units,
        axes=prob.axes, model=prob.model, symmetry=prob.symmetry, objective=prob.objective_name, best=val,
        p_gdop=ind["p_gdop"], w_gdop=ind["w_gdop"], gdop=ind["gdop"], gdop_normalised=norm,
        bounding_radius=facts.get("layout_bounding_radius", math.nan), bound=res.bound, gap=res.gap,
        certified=res.certified, degenerate=res.degenerate, starts=len(res.starts),
        reached_best=sum(1 for s in res.starts if s.objective <= val + tol),
        reached_bound=res.success_count, statuses=statuses, pieces_searched=facts.get("pieces_searched", 0),
        pieces_total=facts.get("pieces_total", 0), time_s=time.perf_counter() - t0,
        layout=res.best_layout.to_mapping() if res.best_layout is not None else None,
    )


def run_sweep(spec: SweepSpec, *, workers: int = 1, executor: cf.Executor | None = None,
              progress: Callable[[int, int, SweepRow], None] | None = None) -> SweepResult:
    """Run every task of the sweep; rows in the spec's order whatever the completion order.

    Parameters
    ----------
    spec : SweepSpec
    workers : int
        Processes of the default pool (1 = inline, no pool). Ignored when ``executor`` is given.
    executor : concurrent.futures.Executor, optional
        Any executor with ``submit`` (a Dask or Ray executor works the same way; not needed otherwise).
        It is not shut down here.
    progress : callable, optional
        ``progress(done, total, row)`` after each finished problem.
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    t0 = time.perf_counter()
    # largest problems first: better load balance on a pool (the rows are re-ordered afterwards)
    order = sorted(spec.tasks, key=lambda t: -t.problem.n)
    rows: list[SweepRow] = []
    kind = "inline"
    if executor is None and workers == 1:
        for task in spec.tasks:
            interrupt.check()
            rows.append(run_task(task))
            if progress:
                progress(len(rows), len(spec.tasks), rows[-1])
    else:
        own = executor is None
        with interrupt.deferred():  # workers ignore SIGINT; SIGTERM from the parent ends them at once
            ex = executor or cf.ProcessPoolExecutor(max_workers=workers, initializer=interrupt.worker_init,
                                                    mp_context=multiprocessing.get_context("spawn"))
        kind = f"process pool ({workers} workers)" if own else type(ex).__name__
        futures: list[cf.Future] = []
        try:
            futures = [ex.submit(run_task, t) for t in order]
            for fut in cf.as_completed(futures):
                rows.append(fut.result())
                if progress:
                    progress(len(rows), len(spec.tasks), rows[-1])
        except KeyboardInterrupt:
            with interrupt.deferred(raise_on_exit=False):
                if own:  # the pool marks its own pending futures broken (cancelling them here races with it)
                    _terminate_workers(ex)
                else:
                    for f in futures:
                        f.cancel()
            raise
        finally:
            if own:
                with interrupt.deferred(raise_on_exit=False):
                    ex.shutdown(wait=True, cancel_futures=True)
    rows.sort(key=lambda r: r.index)
    return SweepResult(name=spec.name, description=spec.description, rows=tuple(rows),
                       workers=1 if executor is None and workers == 1 else workers, executor=kind,
                       time_s=time.perf_counter() - t0)


def _terminate_workers(ex: cf.ProcessPoolExecutor) -> None:
    """End the pool's worker processes now (a running task is not waited for): SIGTERM, then join."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


# -- tables ------------------------------------------------------------------------------------------------
COLUMNS = ("family", "n", "mount", "units", "axes", "model", "symmetry", "best", "p_gdop", "w_gdop", "gdop",
           "gdop_normalised", "bounding_radius", "bound", "gap", "certified", "reached_best", "reached_bound",
           "starts", "pieces_searched", "pieces_total", "time_s")


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "inf" if v > 0 else ("nan" if math.isnan(v) else "-inf")
        return f"{v:.9g}"
    return str(v)


def table_csv(result: SweepResult) -> str:
    lines = [",".join(COLUMNS)]
    for r in result.rows:
        d = asdict(r)
        lines.append(",".join(_fmt(d[c]) for c in COLUMNS))
    return "\n".join(lines) + "\n"


def table_md(result: SweepResult, *, timings: bool = True) -> str:
    """Markdown table: one row per problem (gap and certificate against the mount's closed-form bound)."""
    head = ["family", "N", "mount / units / axes / model", "p_gdop", "w_gdop", "gdop", "gdop / R", "bound",
            "gap", "certified", "starts at best", "starts at bound", "pieces"]
    if timings:
        head.append("time [s]")
    out = [f"# Sweep {result.name}", "", result.description, "",
           "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in result.rows:
        sym = f" / {r.symmetry}" if r.symmetry else ""
        cells = [r.family, str(r.n), f"{r.mount} / {r.units} / {r.axes} / {r.model}{sym}", f"{r.p_gdop:.6f}",
                 f"{r.w_gdop:.6f}", f"{r.gdop:.6f}", f"{r.gdop_normalised:.6f}",
                 "" if r.bound is None else f"{r.bound:.6f}", "" if r.gap is None else f"{r.gap:.2e}",
                 "**yes**" if r.certified else "no", f"{r.reached_best}/{r.starts}", f"{r.reached_bound}/{r.starts}",
                 f"{r.pieces_searched}/{r.pieces_total}"]
        if timings:
            cells.append(f"{r.time_s:.2f}")
        out.append("| " + " | ".join(cells) + " |")
    out += ["", "gdop / R: GDOP with the layout's bounding radius R as the normalising length (fair across mounts); "
            "bound: closed-form bound with the mount's largest |r|; pieces: discrete pieces searched / enumerated "
            "(cube face patterns, model-9 type patterns, orbit combinations)."]
    return "\n".join(out) + "\n"
