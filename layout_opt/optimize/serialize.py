"""Plain-data view of an optimisation result (the result.json object)."""

from __future__ import annotations

from typing import Any

from ..model import evaluate
from ..report import evaluation_dict
from .results import OptimizeResult
from .solvers import is_stationary

__all__ = ["result_dict", "stationarity_dict"]


def stationarity_dict(st) -> dict[str, Any]:
    return {
        "piece": st.piece,
        "objective": st.objective,
        "traces_objective": st.traces_objective,
        "grad_norm": st.grad_norm,
        "stationary": is_stationary(st.grad_norm, st.traces_objective),
        "hessian_min_eig": st.hessian_min_eig,
        "max_violation": st.max_violation,
        "indices": dict(st.indices),
    }


def result_dict(result: OptimizeResult, *, references: list[dict] | None = None) -> dict[str, Any]:
    """The result.json mapping: problem, solver, versions, best, bound, certificate, starts."""
    prob = result.problem
    best = None
    if result.best is not None:
        lay = result.best_layout
        best = {
            "objective": result.best.objective,
            "objective_name": prob.objective_name,
            "start": result.best.index,
            "piece": result.best.piece,
            "status": result.best.status,
            "grad_norm": result.best.grad_norm,
            "indices": evaluation_dict(evaluate(lay)),
            "layout": lay.to_mapping(),
        }
    return {
        "problem": prob.to_dict(),
        "solver": {
            "name": result.solver,
            "requested": result.solver_requested or result.solver,
            "reason": result.solver_reason,
            "options": dict(result.options),
            "starts": result.n_starts,
            "seed": result.seed,
            "workers": result.workers,
            "start_seeds": "SeedSequence(seed).spawn(starts)[k].generate_state(1)[0]",
        },
        "versions": dict(result.versions),
        "partial": result.partial,
        "finished_starts": len(result.starts),
        "time_s": result.time_s,
        "best": best,
        "bound": result.bound,
        "bound_indices": prob.bound_indices(),
        "certified": result.certified,
        "degenerate": result.degenerate,
        "certify_tol": prob.certify_tol,
        "gap": result.gap,
        "reached_bound": result.success_count,
        "notes": list(result.notes),
        "mount_facts": dict(result.facts),
        "references": references or [],
        "starts": [s.to_dict() for s in result.starts],
    }
