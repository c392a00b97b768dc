"""Branch and bound over count vectors (units per group) with a pool of proven dual cuts.

The discrete part of a problem is a finite set of *leaves*: count vectors n (units per group, sum N),
canonical up to the mount's symmetries - the model-9 type patterns, the cube's face patterns, the units
per board quadrant or cylinder half. Every layout has at least one leaf (a unit on a boundary belongs to
both groups), so

    min over layouts  >=  min over leaves of (a proven lower bound of the leaf).

A leaf's bound is the best of: the closed-form floor of the problem; every cut in the pool; its own
relaxation (solved when the leaf is explored). A cut is one dual point Z with its numbers
(a = tr(Z^T E), sigma_g(Z)); it bounds every leaf at once, a^2 / (n . sigma) (:mod:`.dual`), so one
relaxation solved at the root or at a leaf prunes many others, and evaluating the whole pool over
hundreds of thousands of leaves is a matrix product.

The loop: the leaf with the lowest bound that is still below the incumbent (minus ``prune_tol``) is
explored: its relaxation is solved (a new cut) and, where the leaf is a smooth piece of the problem, a
local search on it may lower the incumbent (``explore`` callback). It stops when every leaf is pruned or
the budgets (``max_relax`` relaxations, ``max_explore`` local searches - counts, never times, so a run is
reproducible) are spent; the unexplored leaves keep their pool bounds. The proven lower bound is
min(incumbent, min over leaves of their bounds).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .dual import dual_bound
from .groups import MARGIN

__all__ = ["CountSearch", "BnBResult", "run_bnb"]


@dataclass(frozen=True, eq=False)
class CountSearch:
    """The discrete structure of a problem: groups, leaves (count vectors) and the objective's columns.

    Attributes
    ----------
    groups : tuple
        Groups of :mod:`.groups` (what ``support`` and the relaxation need).
    leaves : ndarray (L, G) of int
        Canonical count vectors, in the order a tie is explored.
    columns : tuple of int
        Objective columns (E).
    total : int
        Units in all.
    floor : float
        A proven lower bound of the squared objective for every layout (the closed form).
    what : str
        What a leaf is ("model-9 type pattern", "quadrant counts", ...).
    leaf_labels : callable or None
        leaf index -> label.
    pieces : bool
        Leaves are smooth pieces that a local search can solve.
    """

    groups: tuple
    leaves: np.ndarray
    columns: tuple
    total: int
    floor: float
    what: str
    leaf_labels: Callable[[int], str] | None = None
    pieces: bool = False


@dataclass(frozen=True)
class BnBResult:
    """Outcome of :func:`run_bnb` (squared objective values; see :attr:`lower` for the index)."""

    lower_sq: float
    upper_sq: float
    root_sq: float
    root_relaxed_sq: float
    leaves: int
    relaxations: int
    explored: int
    pruned: int
    open: int
    lowest_open: list = field(default_factory=list)
    cuts: int = 0
    bounds: np.ndarray | None = field(default=None, repr=False, compare=False)
    prune_tol: float = 1e-7

    def with_upper(self, upper_sq: float) -> BnBResult:
        """The same leaves' bounds against a better incumbent (found after the search): lower bound and
        pruned/open counts recomputed (every bound stays valid whatever the incumbent)."""
        if self.bounds is None or not upper_sq < self.upper_sq:
            return self
        pm = _sqrt_vec(self.bounds) >= _sqrt_down(upper_sq) - self.prune_tol
        return dataclasses.replace(self, upper_sq=upper_sq, lower_sq=min(upper_sq, self.lower_sq),
                                   pruned=int(pm.sum()), open=int((~pm).sum()),
                                   lowest_open=[x for x in self.lowest_open if x["bound"] < _sqrt_down(upper_sq)])

    @property
    def lower(self) -> float:
        """The proven lower bound of the index."""
        return _sqrt_down(self.lower_sq)

    @property
    def root_bound(self) -> float:
        """The root's proven bound of the index (closed form, or the root relaxation's dual if higher)."""
        return _sqrt_down(self.root_sq)

    @property
    def root_relaxed(self) -> float | None:
        """The root relaxation's optimum as an index (the solver's number, not a proof)."""
        return math.sqrt(self.root_relaxed_sq) if self.root_relaxed_sq == self.root_relaxed_sq else None


def _sqrt_down(x: float) -> float:
    if not x > 0:
        return 0.0
    if math.isinf(x):
        return math.inf
    return math.nextafter(math.sqrt(x) * (1 - MARGIN), -math.inf)


def run_bnb(search: CountSearch, relaxation, upper_sq: float, *,
            explore: Callable[[int], float | None] | None = None, max_relax: int = 200, max_explore: int = 0,
            searched=(), prune_tol: float = 1e-7) -> BnBResult:
    """Branch and bound over the leaves of ``search`` (see the module docstring).

    Parameters
    ----------
    search : CountSearch
    relaxation : :class:`~.sdp.Relaxation` or None
        The compiled relaxation of ``search.groups`` (None: pool bounds from no cut, floors only).
    upper_sq : float
        The incumbent's squared objective (inf if none).
    explore : callable, optional
        ``explore(leaf) -> squared objective of a layout found on the leaf`` (or None).
    searched : iterable of int
        Leaves the incumbent's search already covered (not searched again).
    prune_tol : float
        A leaf is pruned when its bound (as an index) is within this of the incumbent or above it.
    """
    leaves = np.asarray(search.leaves, dtype=float)
    n_leaves, g = leaves.shape
    bound = np.full(n_leaves, search.floor)
    cuts = 0
    relaxations = explored = 0
    ub = upper_sq
    root_sq = search.floor
    root_relaxed = math.nan

    def add_cut(z):
        """The dual point's numbers (sigma computed once), applied to every leaf; returns them."""
        nonlocal cuts
        db = dual_bound(z, search.groups, search.columns, lower=np.zeros(g), upper=np.full(g, search.total),
                        total=search.total)
        np.maximum(bound, _vector_bound(db.a, leaves @ db.sigmas), out=bound)
        cuts += 1
        return db

    if relaxation is not None and n_leaves:
        pt = relaxation.solve(np.zeros(g), np.full(g, search.total))
        relaxations += 1
        if pt.z is not None:
            root_relaxed = pt.relaxed
            root_sq = max(root_sq, add_cut(pt.z).value)
    done = np.zeros(n_leaves, dtype=bool)  # own relaxation solved
    tried = np.zeros(n_leaves, dtype=bool)  # local search run
    for i in searched:
        if 0 <= i < n_leaves:
            tried[i] = True

    def pruned_mask():
        return _sqrt_vec(bound) >= _sqrt_down(ub) - prune_tol

    can_explore = search.pieces and explore is not None
    while n_leaves:
        live = ~pruned_mask()
        need_relax = live & ~done if (relaxation is not None and relaxations < max_relax) else np.zeros_like(live)
        need_explore = live & ~tried if (can_explore and explored < max_explore) else np.zeros_like(live)
        cand = np.flatnonzero(need_relax | need_explore)
        if cand.size == 0:
            break
        leaf = int(cand[np.argmin(bound[cand])])  # argmin: the first of equal bounds (the stated order)
        if need_relax[leaf]:
            c = leaves[leaf]
            pt = relaxation.solve(c, c)
            relaxations += 1
            done[leaf] = True
            if pt.z is not None:
                add_cut(pt.z)  # includes the leaf's own bound a^2 / (c . sigma)
            if _sqrt_down(bound[leaf]) >= _sqrt_down(ub) - prune_tol:
                continue
        if need_explore[leaf]:
            tried[leaf] = True
            explored += 1
            got = explore(leaf)
            if got is not None and got < ub:
                ub = got
    pm = pruned_mask()
    lower = min(ub, float(np.min(bound))) if n_leaves else ub
    open_idx = np.flatnonzero(~pm)
    lowest = []
    for i in open_idx[np.argsort(bound[open_idx], kind="stable")][:5]:
        label = search.leaf_labels(int(i)) if search.leaf_labels else str(tuple(int(v) for v in leaves[i]))
        lowest.append({"leaf": label, "bound": _sqrt_down(float(bound[i])), "relaxed": bool(done[i]),
                       "searched": bool(tried[i])})
    return BnBResult(lower_sq=lower, upper_sq=ub, root_sq=root_sq, root_relaxed_sq=root_relaxed, leaves=n_leaves,
                     relaxations=relaxations, explored=explored, pruned=int(pm.sum()), open=int((~pm).sum()),
                     lowest_open=lowest, cuts=cuts, bounds=bound, prune_tol=prune_tol)


def _vector_bound(a: float, b: np.ndarray) -> np.ndarray:
    """Vectorised :func:`~.dual.bound_from_sigmas` (the same roundings, applied elementwise, downward)."""
    a_low = a - MARGIN * abs(a)
    if a_low <= 0:
        return np.zeros_like(b)
    b_up = b + MARGIN * np.abs(b) + 1e-300
    q = a_low * a_low / b_up
    return np.nextafter(q * (1 - MARGIN), -np.inf)


def _sqrt_vec(x: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        r = np.sqrt(np.maximum(x, 0.0))
    return np.nextafter(r * (1 - MARGIN), -np.inf)

