"""Frozen result records with a fixed status vocabulary."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["STATUSES", "STATUS_GROUPS", "SOLUTION_STATUSES", "NUISANCE_RCOND", "LocalResult", "StartResult",
           "OptimizeResult"]

# The one status vocabulary of every solve (each solver's table is in .solvers), grouped as cvxpy does:
#   solution present
#     converged            : the solver reports convergence (KKT to its tolerance)
#     converged_inaccurate : the solver reports a solution to a looser tolerance (IPOPT
#                            Solved_To_Acceptable_Level, NLopt ROUNDOFF_LIMITED at a feasible finite point)
#   inaccurate / stopped
#     max_iterations       : an iteration / evaluation / time budget ran out
#     interrupted          : stopped by SIGINT / SIGTERM (a start cut short; the run raises Interrupted)
#   infeasible
#     infeasible           : the solver reports infeasibility, or the end point violates the feasibility
#                            rule (c_i <= FEAS_TOL * scale_i) after the polish step
#   error
#     solver_error         : anything else the solver reports (its own message is kept)
STATUSES = ("converged", "converged_inaccurate", "max_iterations", "infeasible", "solver_error", "interrupted")
STATUS_GROUPS = {
    "solution": ("converged", "converged_inaccurate"),
    "inaccurate": ("max_iterations", "interrupted"),
    "infeasible": ("infeasible",),
    "error": ("solver_error",),
}
SOLUTION_STATUSES = STATUS_GROUPS["solution"]

NUISANCE_RCOND = 1e-3  # s_min / s_max of Q below this: the nuisance block is (nearly) losing rank


@dataclass(frozen=True)
class LocalResult:
    """One local solve from one start point (what every adapter returns)."""

    x: tuple[float, ...]
    fun: float
    status: str
    message: str
    iterations: int
    evaluations: int
    time_s: float

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown status {self.status!r}; expected one of {', '.join(STATUSES)}")


@dataclass(frozen=True)
class StartResult:
    """One multi-start member.

    Attributes
    ----------
    index : int
        Position in the start sequence.
    seed : int
        The start's own seed: ``SeedSequence(seed).spawn(starts)[index].generate_state(1)[0]``; the
        start point is ``default_rng(seed)`` drawn on the manifold, NLopt's ``srand`` gets it too.
    status, message : str
        Of the solve that produced the start's best piece.
    objective : float
        The reported value (index, or weighted sum of squares), ``inf`` if none.
    indices : dict
        Effective p_gdop, w_gdop, gdop at the end point.
    piece : str
        Which smooth piece (``sphere``, or a model-9 face pattern) the best value came from.
    theta : tuple of float
        Normalised end point in that piece's parameterisation.
    grad_norm : float
        Riemannian gradient norm of the objective (traces) at the end point.
    max_violation : float
        Largest constraint value c(theta) (<= 0 feasible; 0 without constraints).
    pieces_solved, pieces_pruned : int
        Model 9: face patterns solved and pruned by their exact floors.
    nuisance_rcond : float
        s_min / s_max of the nuisance block Q at the end point (1 for model 6): near 0, the model's
        effective index is approaching a point where Q loses rank (a discontinuity, see
        :mod:`layout_opt.model.indices`), so the value is an infimum being crept towards.
    iterations, evaluations : int
    time_s : float
    """

    index: int
    seed: int
    status: str
    message: str
    objective: float
    indices: dict[str, float]
    piece: str
    theta: tuple[float, ...]
    grad_norm: float
    max_violation: float
    pieces_solved: int
    pieces_pruned: int
    iterations: int
    evaluations: int
    time_s: float
    nuisance_rcond: float = 1.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "seed": self.seed,
            "status": self.status,
            "message": self.message,
            "objective": self.objective,
            "indices": dict(self.indices),
            "piece": self.piece,
            "grad_norm": self.grad_norm,
            "max_violation": self.max_violation,
            "pieces_solved": self.pieces_solved,
            "pieces_pruned": self.pieces_pruned,
            "nuisance_rcond": self.nuisance_rcond,
            "iterations": self.iterations,
            "evaluations": self.evaluations,
            "time_s": self.time_s,
        }


@dataclass(frozen=True)
class OptimizeResult:
    """The outcome of :func:`layout_opt.optimize.optimize`; keeps a back-reference to its problem.

    ``best`` is None when no start produced a finite feasible value. ``certified`` is True when the
    best value is within ``problem.certify_tol`` of the closed-form ``bound`` (a global optimum);
    ``gap`` is best - bound otherwise. ``partial`` marks an interrupted run (finished starts only).
    ``degenerate`` is True when the best layout's nuisance block is nearly rank-deficient
    (``nuisance_rcond`` below :data:`NUISANCE_RCOND`): the value is then an infimum approached by
    ill-conditioned layouts, never certified, and ``notes`` says so. ``facts`` holds the mount's and
    the best layout's bounding radius, the indices normalised by it, the mounting-constraint report
    (achieved separation, keep-out angles, violations) and how many discrete pieces were searched.
    ``solver`` is the solver that ran; ``solver_requested`` what was asked for (``auto``, the default, or
    the same name) and ``solver_reason`` why ``auto`` chose it.
    """

    problem: Any
    solver: str
    options: dict[str, Any]
    seed: int
    n_starts: int
    starts: tuple[StartResult, ...]
    best: StartResult | None
    best_layout: Any
    bound: float | None
    certified: bool
    gap: float | None
    partial: bool
    workers: int
    time_s: float
    versions: dict[str, str]
    notes: tuple[str, ...] = field(default=())
    degenerate: bool = False
    facts: dict[str, Any] = field(default_factory=dict)  # mount facts: bounding radius, normalised indices, ...
    solver_requested: str = ""  # what the caller asked for (``auto`` or a solver's name); "" = ``solver``
    solver_reason: str = ""  # why ``auto`` chose ``solver`` ("" when the solver was named)

    @property
    def success_count(self) -> int:
        """Starts whose value reaches the bound within the problem's tolerance."""
        if self.bound is None:
            return 0
        return sum(1 for s in self.starts if s.objective - self.bound <= self.problem.certify_tol)
