"""The price of isolability: best GDOP with and without "every single fault isolable" (issue: fault tolerance).

For each N, minimise GDOP on the sphere (single free axes, model 6 unless told otherwise) once without and
once with the smooth isolability constraint of :func:`layout_opt.symbolic.isolability_constraints`: the
smallest angle between the parity vectors of any two sensors at least ``theta``. The price is the ratio
of the two optima. Every figure is measured by the optimiser (multi-start, seeded); the parity angle of
each returned layout is re-measured with :func:`layout_opt.redundancy.parity_analysis` (numpy), so a row
states what the layout achieves, not only what the solver was asked for.

Some cells are infeasible by a theorem, not a search: the N parity vectors (rows of V, V^T H = 0) are N
lines in R^p, p = N - rank H, and for N > p lines the Welch bound gives max_{i != j} cos^2 theta_ij >=
(N - p) / (p (N - 1)), so no layout has all angles above arccos sqrt((N - p) / (p (N - 1))); the bound is
attained only by an equiangular tight frame, which needs N <= p (p + 1) / 2 (Gerzon). Such cells are
reported as ``proven_infeasible`` without running the optimiser.

Pure: returns rows; the CLI writes them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from .model import MODELS
from .optimize import optimize
from .problem import DesignProblem
from .redundancy import parity_analysis

__all__ = ["IsolabilityRow", "price_of_isolability", "welch_max_angle_deg"]


def welch_max_angle_deg(n: int, p: int) -> float:
    """Largest possible smallest angle [deg] between n lines in R^p (Welch bound; 90 when n <= p)."""
    if p <= 0:
        return 0.0
    if n <= p:
        return 90.0
    return math.degrees(math.acos(math.sqrt((n - p) / (p * (n - 1)))))


@dataclass(frozen=True)
class IsolabilityRow:
    """One (N, angle) point. ``angle_deg`` None is the unconstrained optimum."""

    n: int
    angle_deg: float | None
    gdop: float
    bound: float
    certified: bool
    feasible_starts: int
    starts: int
    best_count: int
    achieved_min_angle_deg: float
    isolable: bool
    price: float
    time_s: float
    welch_max_angle_deg: float = 90.0
    proven_infeasible: bool = False


def price_of_isolability(ns, angles, *, units: str = "single", axes: str = "free", model: str = "6",
                         size: float = 0.035, starts: int = 8, seed: int = 0, solver: str = "ipopt",
                         progress=None) -> list[IsolabilityRow]:
    """Rows for every N in ``ns`` and every angle in ``(None, *angles)`` (None: no constraint).

    ``best_count`` counts the feasible starts within 1e-6 of the best. A constrained problem where no
    start is feasible gets gdop = inf (say "not found", not "impossible": a multi-start proves nothing).
    """
    rows: list[IsolabilityRow] = []
    for n in ns:
        free = None
        for ang in (None, *angles):
            t0 = time.perf_counter()
            welch = welch_max_angle_deg(int(n), int(n) - MODELS[model].n_unknowns)
            p_dim = int(n) - MODELS[model].n_unknowns
            # beyond the bound, or at it when no equiangular tight frame can exist (Gerzon: N > p(p+1)/2)
            if ang is not None and (ang > welch + 1e-9 or (ang >= welch - 1e-9 and n > p_dim * (p_dim + 1) // 2)):
                rows.append(IsolabilityRow(
                    n=int(n), angle_deg=float(ang), gdop=math.inf, bound=rows[-1].bound if rows else math.nan,
                    certified=False, feasible_starts=0, starts=0, best_count=0, achieved_min_angle_deg=math.nan,
                    isolable=False, price=math.inf, time_s=time.perf_counter() - t0, welch_max_angle_deg=welch,
                    proven_infeasible=True))
                if progress is not None:
                    progress(rows[-1])
                continue
            prob = DesignProblem(name=f"iso-{n}", n=int(n), size=size, units=units, axes=axes, model=model,
                                 isolable=None if ang is None else (float(ang), 0.0))
            res = optimize(prob, solver=solver, starts=starts, seed=seed)
            feas = [s for s in res.starts if math.isfinite(s.objective)]
            best = res.best.objective if res.best is not None else math.inf
            count = sum(1 for s in feas if s.objective <= best + 1e-6)
            if res.best_layout is not None:
                par = parity_analysis(res.best_layout, model)
                achieved, iso = par.min_angle_deg, par.isolable
            else:
                achieved, iso = math.nan, False
            if ang is None:
                free = best
            rows.append(IsolabilityRow(
                n=int(n), angle_deg=None if ang is None else float(ang), gdop=best,
                bound=res.bound if res.bound is not None else math.nan, certified=res.certified,
                feasible_starts=len(feas), starts=starts, best_count=count, achieved_min_angle_deg=achieved,
                isolable=iso, price=best / free if free and math.isfinite(best) else math.inf,
                time_s=time.perf_counter() - t0, welch_max_angle_deg=welch,
            ))
            if progress is not None:
                progress(rows[-1])
    return rows
