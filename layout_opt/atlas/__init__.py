"""The atlas: the best layout for every mount, part type, model and N, each with a proven lower bound.

An atlas (:class:`AtlasSpec`, from ``layout_opt.config.atlas``) is a list of cells: one
:class:`~.cell.AtlasCell` per family and N. :func:`run` computes the cells that a *store* (a cache keyed by
a hash of each cell's problem and search settings, e.g. :class:`~.cache.DirectoryStore`) does not hold yet,
inline, in a process pool or on any ``concurrent.futures`` executor - a Dask cluster's
``distributed.Client(address).get_executor()`` included - and puts each finished cell into the store as
soon as it arrives, so an interrupted or extended atlas resumes without recomputing a finished cell. Every
cell is a seeded, deterministic computation of its own data (:func:`~.cell.run_cell`): the numbers do not
depend on where or in which order the cells ran.

How the bounds are proven: :mod:`.groups` (support functions), :mod:`.dual` (the bound of a dual point),
:mod:`.sdp` (the relaxation that supplies dual points), :mod:`.bnb` (branch and bound over count vectors),
:mod:`.exact` (exact enumeration), :mod:`.structure` (which mount has which groups). Tables and the write-up:
:mod:`.report`; figures: :mod:`layout_opt.plots.atlas`.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import multiprocessing
import time
from collections.abc import Callable
from dataclasses import dataclass

from ..optimize import interrupt
from .cell import ATLAS_FORMAT, CERTIFY_TOL, AtlasCell, CellResult, SearchSettings, run_cell

__all__ = ["AtlasSpec", "FamilyInfo", "AtlasResult", "run", "run_cell", "AtlasCell", "CellResult",
           "SearchSettings", "ATLAS_FORMAT", "CERTIFY_TOL"]


@dataclass(frozen=True)
class FamilyInfo:
    """A family of the atlas: its label, the problem keys it sets, and its note."""

    label: str
    note: str
    settings: dict


@dataclass(frozen=True)
class AtlasSpec:
    """A validated atlas: its cells in the file's order, the N it skipped (with the reason), its families."""

    name: str
    description: str
    cells: tuple[AtlasCell, ...]
    skipped: tuple[tuple[str, int, str], ...] = ()
    families: tuple[FamilyInfo, ...] = ()
    source: str = ""
    readme_template: str | None = None
    comparison: tuple | None = None  # (reference rows, {reference family: atlas family}, column)


@dataclass(frozen=True)
class AtlasResult:
    """The cells of an atlas with their results (None: not computed yet), and how this run went."""

    spec: AtlasSpec
    results: tuple[CellResult | None, ...]
    computed: int
    from_store: int
    executor: str
    workers: int
    time_s: float

    @property
    def pending(self) -> int:
        return sum(r is None for r in self.results)

    def rows(self) -> list[CellResult]:
        """The finished cells, in the atlas's order."""
        return [r for r in self.results if r is not None]


def _terminate_workers(ex: cf.ProcessPoolExecutor) -> None:
    """End the own pool's worker processes now (a running cell is not waited for): SIGTERM, then join (as the
    sweep does; its finished cells are already in the store)."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


def run(spec: AtlasSpec, *, store=None, workers: int = 1, executor: cf.Executor | None = None,
        max_cells: int | None = None, families: set[str] | None = None, compute: bool = True,
        progress: Callable[[int, int, CellResult], None] | None = None) -> AtlasResult:
    """Compute the cells of ``spec`` that ``store`` does not hold; every result in the atlas's order.

    Parameters
    ----------
    spec : AtlasSpec
    store : object, optional
        ``get(key) -> CellResult | None`` and ``put(result)`` (:class:`~.cache.DirectoryStore`); each finished
        cell is put as soon as it arrives.
    workers : int
        Processes of the default pool (1 = inline). Ignored when ``executor`` is given.
    executor : concurrent.futures.Executor, optional
        Any executor (a Dask ``Client.get_executor()``); not shut down here.
    max_cells : int, optional
        Compute at most this many new cells (an atlas can be run in chunks).
    families : set of str, optional
        Compute only cells of these families (the others are still read from the store).
    compute : bool
        False: only read the store.
    progress : callable, optional
        ``progress(done, total, result)`` after each newly computed cell.
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    t0 = time.perf_counter()
    results: list[CellResult | None] = []
    for cell in spec.cells:
        got = store.get(cell.key) if store is not None else None
        if got is not None:  # the key is the problem and its search; the label and position are this atlas's
            got = dataclasses.replace(got, index=cell.index, family=cell.family)
        results.append(got)
    from_store = sum(r is not None for r in results)
    todo = [c for c, r in zip(spec.cells, results, strict=True)
            if r is None and compute and (families is None or c.family in families)]
    if max_cells is not None:
        todo = todo[: max(0, int(max_cells))]
    kind = "inline"

    def finish(res: CellResult) -> None:
        results[res.index] = res
        if store is not None:
            store.put(res)
        if progress:
            progress(done[0], len(todo), res)

    done = [0]
    if todo and executor is None and workers == 1:
        for cell in todo:
            interrupt.check()
            res = run_cell(cell)
            done[0] += 1
            finish(res)
    elif todo:
        own = executor is None
        with interrupt.deferred():  # workers ignore SIGINT; SIGTERM from the parent ends them at once
            ex = executor or cf.ProcessPoolExecutor(max_workers=workers, initializer=interrupt.worker_init,
                                                    mp_context=multiprocessing.get_context("spawn"))
        kind = f"process pool ({workers} workers)" if own else type(ex).__name__
        order = sorted(todo, key=lambda c: -c.problem.n)  # largest first: better balance (results re-ordered)
        futures: list[cf.Future] = []
        try:
            futures = [ex.submit(run_cell, c) for c in order]
            for fut in cf.as_completed(futures):
                res = fut.result()
                done[0] += 1
                finish(res)
        except BaseException:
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
    return AtlasResult(spec=spec, results=tuple(results), computed=done[0], from_store=from_store, executor=kind,
                       workers=1 if executor is None and workers == 1 else workers,
                       time_s=time.perf_counter() - t0)
