"""One cell of the atlas: a problem, how it is searched, and the computation that proves its bound.

A cell's computation (:func:`run_cell`) is a pure function of the cell (plain picklable data, seeded): the
same cell gives the same numbers inline, in a process pool or on a Dask worker. It returns a
:class:`CellResult` (plain JSON-able data) with

* ``ub`` - the best value found (the index of its layout, evaluated by numpy), and that layout;
* ``lb`` - a proven lower bound, and ``proof`` - how it was proven:

  - ``closed form``: :meth:`DesignProblem.bound` - the trace bound of the mount and units, or the mount's own
    geometry bound where it is larger (the board: in-plane vs out-of-plane moment arms);
  - ``relaxation dual``: the branch and bound over the units per region of the board or the cylinder with
    the convex relaxation's dual points evaluated rigorously (:mod:`.bnb`, :mod:`.dual`);
  - ``piece floors``: the branch and bound over the problem's pieces (model-9 type patterns, cube face
    patterns), each bounded by the closed form and by the dual cuts;
  - ``exhaustive``: every piece evaluated exactly (dual units under model 9, :mod:`.exact`);
  - ``2-design argument``: the quantitative form of the argument for three triads and for three dual units on
    the sphere (:func:`three_triads_bound`, :func:`three_dual_units_bound`);

* ``certified`` - ub - lb <= ``CERTIFY_TOL`` (1e-6) and the best layout not degenerate;
* ``strict`` - why the closed form cannot be attained where that is known (a spherical 2-design argument),
  which makes a cell's gap real but not its size;
* the branch and bound's counts (leaves, relaxations solved, local searches, pruned, open) and the seeds.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["ATLAS_FORMAT", "CERTIFY_TOL", "SearchSettings", "AtlasCell", "CellResult", "run_cell", "cell_key"]

ATLAS_FORMAT = 4  # part of every cache key: bump when a cell's computation changes its numbers
# (4: the merged solver door - scaled feasibility rule with polish - and the mounts' own geometry bounds)
CERTIFY_TOL = 1e-6
PROOFS = ("closed form", "relaxation dual", "piece floors", "exhaustive", "2-design argument")


@dataclass(frozen=True)
class SearchSettings:
    """How a cell is searched (every count, no time limit: a run is reproducible).

    Attributes
    ----------
    solver, options : str, tuple
        The local solver and its options (as sorted (key, value) pairs).
    starts, seed : int
        Stage 1: ``optimize(problem, starts=starts, seed=seed)`` (the sweep's computation).
    max_pieces : int or None
        Pieces searched in stage 1 (the problem's own ``max_pieces`` when None).
    extra_starts : int
        One-piece problems not certified after stage 1: this many more starts (seed derived).
    explore, explore_starts : int
        Branch and bound: at most ``explore`` local searches on leaves that are pieces, each with
        ``explore_starts`` seeded starts.
    relax : int
        Branch and bound: at most this many relaxations (root included).
    """

    solver: str = "ipopt"
    options: tuple = ()
    starts: int = 4
    seed: int = 0
    max_pieces: int | None = None
    extra_starts: int = 8
    explore: int = 0
    explore_starts: int = 2
    relax: int = 200

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["options"] = dict(self.options)
        return d


@dataclass(frozen=True)
class AtlasCell:
    """A family's problem at one N (``problem``: a :class:`~layout_opt.problem.DesignProblem`)."""

    index: int
    family: str
    n: int
    problem: Any
    search: SearchSettings

    @property
    def key(self) -> str:
        return cell_key(self.problem, self.search)


def cell_key(problem, search: SearchSettings) -> str:
    """Hash of everything that decides the cell's numbers: the resolved problem (without its name and
    description), the search settings and :data:`ATLAS_FORMAT`."""
    d = problem.to_dict()
    d.pop("name", None)
    d.pop("description", None)
    text = json.dumps({"format": ATLAS_FORMAT, "problem": d, "search": search.to_dict()}, sort_keys=True,
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


@dataclass(frozen=True)
class CellResult:
    """The outcome of one cell (see the module docstring); ``to_dict``/``from_dict`` for the cache."""

    key: str
    index: int
    family: str
    n: int
    mount: str
    units: str
    axes: str
    model: str
    objective: str
    ub: float
    lb: float
    closed_form: float
    certified: bool
    proof: str
    proof_detail: str
    strict: str | None
    nodes: dict
    incumbent: dict
    indices: dict
    gdop_normalised: float
    bounding_radius: float
    seeds: dict
    settings: dict
    time_s: float
    layout: dict | None = field(default=None, repr=False)

    @property
    def gap(self) -> float:
        return self.ub - self.lb

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> CellResult:
        names = {f.name for f in dataclasses.fields(cls)}
        missing = names - set(d) - {"layout"}
        if missing:
            raise ValueError(f"a cell record lacks {', '.join(sorted(missing))}")
        vals = {k: d[k] for k in names if k in d}
        for k in ("ub", "lb", "closed_form", "gdop_normalised", "bounding_radius"):
            vals[k] = math.inf if vals[k] is None else float(vals[k])  # JSON has no inf: None stands for it
        return cls(**vals)


def _plain_sphere(problem) -> bool:
    """The sphere |r| = a without a symmetry constraint (the mount registry's class, not its variant)."""
    from ..geometry.registry import Sphere

    return type(problem.mounting) is Sphere


def _strict_reason(problem) -> str | None:
    """Why the closed form cannot be attained (spherical 2-design arguments), or None if not known."""
    if not _plain_sphere(problem) or problem.units == "single":
        return None
    m = problem.n_units
    what = "dual units" if problem.units == "dual" else "triads"
    if problem.units == "dual" and problem.model == "9":
        return None  # decided exactly by the enumeration
    need = (f"for {what} the closed form needs A and D isotropic and B = 0, i.e. the m = {m} unit points must "
            f"be a spherical 2-design (sum r^ = 0, sum r^ r^T = (m/3) I)")
    if m == 3:
        return need + ": three unit vectors summing to zero are coplanar, so their second moment is not (m/3) I"
    if m == 5:
        return need + ": no 5-point spherical 2-design exists (Mimura 1990; tests/test_sweep.py checks it numerically)"
    return None


def three_triads_bound(problem) -> float | None:
    """sqrt(8/3) for three triads on the sphere |r| = a (N = 9), a proven lower bound of GDOP; else None.

    m triads at unit points p_k (r = a p_k) give A = m I, D = m I - S, B = -[s]x with S = sum p p^T and
    s = sum p (a triad's information does not depend on its orientation). The diagonal blocks of M^-1 are
    (A - B D^-1 B^T)^-1 >= A^-1 (trace 3/m) and X^-1 with X = D - B^T A^-1 B = m I - S - (|s|^2 I - s s^T) / m
    = c I - C, where C = S - s s^T / m = sum (p - s/m)(p - s/m)^T >= 0 and c = tr C = m - |s|^2 / m <= m.
    For m = 3 the centred points span at most a plane: C has eigenvalues (g1, g2, 0) with g1 + g2 = c, so
    X has (g2, g1, c) and tr X^-1 = 1/g1 + 1/g2 + 1/c >= 4/c + 1/c >= 5/3. Hence GDOP^2 >= 1 + 5/3 = 8/3,
    attained by three points on a great circle 120 degrees apart (s = 0, g1 = g2 = 3/2). Every model's
    effective GDOP is at least the 6-column one, so the bound holds under each.
    """
    if not _plain_sphere(problem) or problem.units != "triaxial" or problem.n != 9:
        return None
    from .structure import objective_name

    if objective_name(problem) != "gdop":
        return None
    return math.nextafter(math.sqrt(8.0 / 3.0) * (1 - 1e-15), -math.inf)


def three_dual_units_bound(problem) -> float | None:
    """sqrt(10/3) for three tangent dual units on the sphere |r| = a (N = 6), a proven lower bound of GDOP.

    A tangent dual unit at the unit point p with axes a, b (a x b = p) adds I - p p^T to both diagonal blocks of
    M and -[p]x, [p]x off the diagonal, so M = [[A, B], [-B, A]] (B antisymmetric) is the real form of the
    Hermitian H = A - i B = sum_k 2 q_k q_k^*, q_k = (a_k + i b_k) / sqrt 2 (the circular unit vector about
    p_k), and tr M^-1 = 2 tr H^-1 = tr G^-1 with G = Q^* Q the Gram matrix of the three q_k. For 3 x 3 Hermitian
    G with unit diagonal, tr G^-1 = (3 - S2) / det G with S2 = sum |G_jk|^2 and
    det G = 1 - S2 + 2 Re(G12 G23 G31) <= 1 - S2 + 2 u12 u13 u23, where |G_jk| = u_jk = (1 + p_j . p_k) / 2.
    So GDOP^2 >= 10/3 follows from g = 7 S2 - 20 u12 u13 u23 - 1 >= 0. With c_jk = p_j . p_k = -1/2 + d_jk,
    d = sum d_jk = |p1 + p2 + p3|^2 / 2 >= 0 and r = |(d_jk)| <= 3 sqrt(3) / 2 (|c_jk| <= 1), exactly
    g = 9/8 d - 5/8 d^2 + 19/8 r^2 - 5/2 d12 d13 d23; with |d12 d13 d23| <= (r / sqrt 3)^3, r >= d / sqrt 3 and
    19/8 r^2 - 5/(6 sqrt 3) r^3 increasing for r <= 19 sqrt(3) / 10, g >= d (9/8 + d/6 - 5 d^2 / 54) >= 0 for
    0 <= d <= 9/2 (which holds). Equality: three points on a great circle 120 degrees apart. Every model's
    effective GDOP is at least the 6-column one.
    """
    if not _plain_sphere(problem) or problem.units != "dual" or problem.n != 6 or problem.axes != "tangent":
        return None
    from .structure import objective_name

    if objective_name(problem) != "gdop":
        return None
    return math.nextafter(math.sqrt(10.0 / 3.0) * (1 - 1e-15), -math.inf)


def _layout_facts(problem, layout) -> tuple[dict, float, float]:
    from ..model import evaluate_model

    rep = evaluate_model(layout, problem.model)
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    r = float(layout.bounding_radius)
    norm = evaluate_model(layout.replace(size=r), problem.model).indices.gdop
    return ind, float(norm), r


def run_cell(cell: AtlasCell) -> CellResult:
    """Compute one cell: incumbent, proven lower bound, certificate (see the module docstring)."""
    from ..geometry.faces import FacePattern
    from ..terms import TERMS
    from .bnb import run_bnb
    from .dual import objective_columns
    from .exact import dual_model9_exact
    from .search import derived_seed, layout_value, multistart, solve_piece
    from .structure import count_search, objective_name

    t0 = time.perf_counter()
    p, s = cell.problem, cell.search
    opts = dict(s.options)
    cf = p.bound()
    cf = cf if math.isfinite(cf) else 0.0
    obj = objective_name(p)
    seeds: dict[str, Any] = {"stage1": s.seed}
    nodes: dict[str, Any] = {"what": "", "leaves": 1, "relaxations": 0, "explored": 0, "pruned": 0, "open": 1}
    proof, detail = "closed form", ""
    lb = cf
    if _plain_sphere(p) and p.model == "9" and p.units == "dual" and obj is not None:
        ex = dual_model9_exact(p.n_units, objective_columns(obj))
        if ex.value_sq is None:
            raise ValueError(f"{p.name}: no face-point pattern of {p.n_units} dual units is observable")
        lay = FacePattern(points=ex.points, size=p.size).layout(
            np.tile([1.0, 0.0], len(ex.points)), name=p.name,
            meta={"status": "optimised", "source": f"layout-opt atlas, exact enumeration ({p.name})",
                  "units": [[f"A{i + 1}", f"A{i + 2}"] for i in range(0, p.n, 2)]})
        ub = layout_value(p, lay)
        inc = {"source": "exact enumeration", "piece": "faces " + " ".join(
            ("+x", "-x", "+y", "-y", "+z", "-z")[c] for c in ex.points), "starts": 0, "reached": ex.ties,
            "statuses": {}, "degenerate": False}
        lb, proof = ex.lower, "exhaustive"
        detail = (f"all {ex.patterns} face-point patterns of {p.n_units} dual units (up to the octahedral group; "
                  f"{ex.observable} observable) evaluated in exact rational arithmetic: a dual unit's model-9 "
                  f"information at a face point does not depend on its angle; {ex.ties} optimal pattern(s)")
        nodes = {"what": "face-point pattern", "leaves": ex.patterns, "relaxations": 0, "explored": ex.patterns,
                 "pruned": 0, "open": 0}
        layout, degenerate = lay, False
    else:
        best = multistart(p, solver=s.solver, options=opts, starts=s.starts, seed=s.seed, max_pieces=s.max_pieces,
                          source="multi-start")
        search = count_search(p)
        if best.value - cf > CERTIFY_TOL and search is None and s.extra_starts > 0:
            seeds["extra"] = derived_seed(s.seed, 1)
            more = multistart(p, solver=s.solver, options=opts, starts=s.extra_starts, seed=seeds["extra"],
                              max_pieces=None, source="extra multi-start")
            if more.value < best.value:
                best = more
        if search is not None and best.value - cf > CERTIFY_TOL:
            from .sdp import Relaxation

            relaxation = Relaxation(search.groups, search.columns, search.total) if s.relax > 0 else None
            pieces = p._all_pieces() if search.pieces else ()
            state = {"best": best}
            if search.pieces:
                seeds["explore"] = f"SeedSequence([{s.seed}, 2, leaf]).spawn({s.explore_starts})"

            def explore(leaf: int):
                sub = [int(x.generate_state(1)[0]) for x in
                       np.random.SeedSequence([s.seed, 2, leaf]).spawn(s.explore_starts)]
                got = solve_piece(p, pieces[leaf], solver=s.solver, options=opts, seeds=sub, name=p.name)
                if got.value < state["best"].value:
                    state["best"] = dataclasses.replace(got, source=f"branch and bound, leaf {leaf}")
                return got.value ** 2 if math.isfinite(got.value) else None

            searched = min(p.max_pieces if s.max_pieces is None else s.max_pieces, len(pieces))
            res = run_bnb(search, relaxation, best.value ** 2, explore=explore if search.pieces else None,
                          max_relax=s.relax, max_explore=s.explore, searched=range(searched))
            best = state["best"]
            if best.value - res.lower > CERTIFY_TOL and not search.pieces and s.extra_starts > 0:
                seeds["extra"] = derived_seed(s.seed, 1)
                more = multistart(p, solver=s.solver, options=opts, starts=s.extra_starts, seed=seeds["extra"],
                                  max_pieces=None, source="extra multi-start")
                if more.value < best.value:
                    best = more
                    res = res.with_upper(more.value ** 2)
            lb = max(cf, res.lower)
            nodes = {"what": search.what, "leaves": res.leaves, "relaxations": res.relaxations,
                     "explored": res.explored, "pruned": res.pruned, "open": res.open, "cuts": res.cuts,
                     "root_bound": res.root_bound, "root_relaxed": res.root_relaxed,
                     "lowest_open": res.lowest_open}
            if lb > cf * (1 + 1e-12) + 1e-15:
                proof = "relaxation dual" if not search.pieces else "piece floors"
            detail = (f"branch and bound over {res.leaves} leaves ({search.what}s): {res.relaxations} relaxations "
                      f"solved, {res.explored} local searches, {res.pruned} pruned, {res.open} open; root bound "
                      f"{res.root_bound:.9g} (closed form {cf:.9g})")
        elif search is not None:
            pieces_total = len(search.leaves)
            nodes = {"what": search.what, "leaves": pieces_total, "relaxations": 0, "explored": 0,
                     "pruned": pieces_total, "open": 0}
            detail = "the incumbent reaches the closed form, which floors every leaf: all pruned"
        if not detail:
            trace = p.value_of({k: t.bound(p.n, p.mount_radius / p.size, p.units) for k, t in TERMS.items()
                                if t.bound is not None}) if obj is not None else cf
            detail = ("trace bound: GDOP^2 >= 9/N + 9/(rho^2 N) (triads: 27/(2 rho^2 N)), rho = bounding radius / a"
                      if cf <= trace * (1 + 1e-12) else
                      f"the mount's own geometry bound {cf:.9g} (above the trace bound {trace:.9g})")
            detail += "; attained" if best.value - cf <= CERTIFY_TOL else ""
        inc = {"source": best.source, "piece": best.piece, "starts": best.starts, "reached": best.reached,
               "statuses": best.statuses, "degenerate": best.degenerate}
        layout, degenerate = best.layout, best.degenerate
        ub = layout_value(p, layout) if layout is not None else math.inf
    special = three_triads_bound(p)
    if special is not None and special > lb:
        lb, proof = special, "2-design argument"
        detail = ("three triads on the sphere: GDOP^2 >= 3/m + tr((c I - C)^-1) >= 1 + 5/3 with C the centred second "
                  "moment of the three points (rank <= 2: they are coplanar) and c = tr C <= 3, so GDOP >= sqrt(8/3) "
                  "(layout_opt.atlas.cell.three_triads_bound)")
    special = three_dual_units_bound(p)
    if special is not None and special > lb:
        lb, proof = special, "2-design argument"
        detail = ("three tangent dual units on the sphere: GDOP^2 = tr G^-1 for the Gram matrix G of their circular "
                  "unit vectors, >= (3 - S2) / (1 - S2 + 2 u12 u13 u23) with u_jk = (1 + p_j.p_k) / 2, which is "
                  ">= 10/3 on every triple of unit points (layout_opt.atlas.cell.three_dual_units_bound)")
    if layout is not None:
        ind, norm, radius = _layout_facts(p, layout)
    else:
        ind, norm, radius = {"p_gdop": math.inf, "w_gdop": math.inf, "gdop": math.inf}, math.inf, math.nan
    if ub < lb - 1e-9 * max(1.0, abs(lb)):
        raise ArithmeticError(f"{p.name}: the best layout ({ub!r}) is below the proven bound ({lb!r}): "
                              "a bound is wrong")
    lb = min(lb, ub)
    certified = bool(ub - lb <= CERTIFY_TOL and not degenerate)
    strict = _strict_reason(p) if not certified else None
    if proof == "closed form" and nodes["what"] == "":
        nodes = {"what": "one smooth piece", "leaves": 1, "relaxations": 0, "explored": 0,
                 "pruned": 1 if certified else 0, "open": 0 if certified else 1}
    res = CellResult(
        key=cell.key, index=cell.index, family=cell.family, n=p.n, mount=p.mount, units=p.units, axes=p.axes,
        model=p.model, objective=p.objective_name, ub=float(ub), lb=float(lb), closed_form=float(cf),
        certified=certified, proof=proof, proof_detail=detail, strict=strict,
        nodes=nodes, incumbent=inc, indices=ind, gdop_normalised=norm, bounding_radius=radius, seeds=seeds,
        settings=s.to_dict(), time_s=time.perf_counter() - t0,
        layout=layout.to_mapping() if layout is not None else None,
    )
    # as plain JSON data (non-finite numbers as None): a computed cell equals the same cell read from a store
    from ..io import dump_json

    return CellResult.from_dict(json.loads(dump_json(res.to_dict())))
