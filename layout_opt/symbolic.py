"""The index functions, written once in CasADi SX, with exact gradients and Hessians.

From X = r / a (N x 3) and U (N x 3)::

    J = [U, X x U]                           (N x 6, the paper's Eq. 15/18, dimensionless)
    Q = nuisance columns of the model / a   (model 9: u_j x_k + u_k x_j for jk = xy, xz, yz;
                                             model 11: + u_j x_j - u.x for j = x, y; model 12: + z)
    S = J^T J - J^T Q (Q^T Q)^-1 Q^T J       (Schur complement of Q^T Q in H^T H = J^T (I - P_Q) J)

and the squared effective indices (traces; :mod:`layout_opt.model.indices` for the definitions)::

    p_gdop^2 = tr (S_11)^-1,   w_gdop^2 = tr (S_22)^-1,   gdop^2 = tr S^-1

with S_11, S_22 the 3 x 3 diagonal blocks. The objective is a weighted sum of these *squared*
indices: a rational function of theta, smooth wherever S and Q^T Q are non-singular, with the same
minimisers as the index itself for a single index (the square root is monotone), while the index
has a derivative blowing up nowhere but adds a square root to every Hessian. A weighted sum of
traces is a weighted sum of variances, the natural scalarisation. Epsilon constraints
``index <= max`` are imposed as ``trace - max^2 <= 0`` (the one internal convention: c(theta) <= 0).

Q^T Q must be invertible for the Schur complement: that is checked numerically at solutions
(:func:`nuisance_gram_eigenvalues`), and the structural case (model 12 with tangent axes, whose
squared-rate columns sum to zero) is resolved before compiling (see :mod:`layout_opt.problem`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .model import kernel
from .terms import INDEX_TERMS, TERMS, TermContext

__all__ = ["INDEX_NAMES", "EXTRA_TERMS", "TERM_NAMES", "index_traces", "extra_term_traces", "CompiledProblem",
           "compile_problem"]

INDEX_NAMES = INDEX_TERMS  # compiled together from one Schur complement (index_traces)
# Terms beyond the GDOP indices (layout_opt.terms: sensitivity, worst_failure_gdop, rate_gdop, ...), each
# a squared "index" T whose square root is reported, built by its registry entry.
EXTRA_TERMS = tuple(k for k in TERMS if k not in INDEX_TERMS)
TERM_NAMES = tuple(TERMS)


def nuisance_sx(x, u, model: str):
    """Model ``model``'s nuisance columns (scaled by 1/a) as SX, N x k (None for model 6)."""
    return kernel.nuisance_columns_of(x, u, model)


def index_traces(x, u, model: str) -> dict[str, Any]:
    """Squared effective indices {p_gdop, w_gdop, gdop} as SX scalars, and Q^T Q under key ``qtq``
    (:func:`layout_opt.model.kernel.effective_information`)."""
    j = kernel.six_columns_of(x, u)
    s, _, _, qtq = kernel.effective_information(j, kernel.nuisance_columns_of(x, u, model))
    out = kernel.index_traces(s)
    out["qtq"] = qtq
    return out


def extra_term_traces(x, u, model: str, size: float, names, extras: dict) -> dict[str, Any]:
    """SX expressions of the requested extra terms (see EXTRA_TERMS) at X = r/a, U, by their registry
    entries (:mod:`layout_opt.terms`).

    ``extras`` holds what they need: ``sensitivity_setup`` (a SensitivitySetup) for ``sensitivity``, ``crb``
    (a CRBTermSpec) for the worst-case Cramér-Rao terms.
    """
    ctx = TermContext(model=model, size=float(size), n=int(x.shape[0]), sensitivity=extras.get("sensitivity_setup"),
                      crb=extras.get("crb"))
    return {k: TERMS[k].symbolic(x, u, ctx) for k in names if k in EXTRA_TERMS}


def isolability_constraints(x, u, model: str, size: float, min_angle_deg: float, min_detectability: float):
    """c <= 0 form of "every single fault isolable": smooth max of cos^2 between parity vectors minus
    cos^2(min angle), and min_detectability - P_ii for every sensor (layout_opt.redundancy)."""
    import math as _m

    import casadi as ca

    from .redundancy import isolability_function

    n = int(x.shape[0])
    _cos2, p_diag, cos2_lse, _cmax = isolability_function(n, model)(x * float(size), u, float(size))
    return ca.vertcat(cos2_lse - _m.cos(_m.radians(min_angle_deg)) ** 2, float(min_detectability) - p_diag)


@dataclass(frozen=True)
class CompiledProblem:
    """Compiled CasADi functions of one (parameterisation, model, objective, constraints).

    Attributes
    ----------
    n_params : int
    fg : casadi.Function
        theta -> (objective, gradient (n_params,)).
    hess : casadi.Function (property)
        theta -> Hessian of the objective (n_params x n_params), built on first use.
    cons : casadi.Function or None
        theta -> (c (m,), dc/dtheta (m x n_params)); feasible where c <= 0.
    traces : casadi.Function
        theta -> the three squared indices (p_gdop^2, w_gdop^2, gdop^2).
    nlp : dict
        {"x", "f", "g"} SX expressions for ``casadi.nlpsol``.
    n_cons : int
    """

    n_params: int
    fg: Any
    cons: Any
    traces: Any
    qtq_eig: Any
    nlp: dict
    n_cons: int
    solvers: dict = field(default_factory=dict, compare=False, repr=False)  # adapters' per-problem cache

    def value(self, theta: np.ndarray) -> float:
        return float(self.fg(theta)[0])

    def value_grad(self, theta: np.ndarray) -> tuple[float, np.ndarray]:
        f, g = self.fg(theta)
        return float(f), np.asarray(g, dtype=float).ravel()

    @property
    def hess(self):
        """theta -> Hessian of the objective, built on first use (the symbolic Hessian is most of the
        compile time, and gradient-only solvers never need it)."""
        h = self.solvers.get("_hessian")
        if h is None:
            import casadi as ca

            expr, _ = ca.hessian(self.nlp["f"], self.nlp["x"])
            h = self.solvers["_hessian"] = ca.Function("hessian_f", [self.nlp["x"]], [expr])
        return h

    def hessian(self, theta: np.ndarray) -> np.ndarray:
        return np.asarray(self.hess(theta), dtype=float)

    def constraints(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.cons is None:
            return np.zeros(0), np.zeros((0, self.n_params))
        c, dc = self.cons(theta)
        return np.asarray(c, dtype=float).ravel(), np.asarray(dc, dtype=float).reshape(self.n_cons, -1)

    def index_values(self, theta: np.ndarray) -> dict[str, float]:
        """The three indices (square roots of the traces; nan where not finite/positive)."""
        t = np.asarray(self.traces(theta), dtype=float).ravel()
        return {k: float(np.sqrt(v)) if np.isfinite(v) and v > 0 else float("inf")
                for k, v in zip(INDEX_NAMES, t, strict=True)}


@functools.lru_cache(maxsize=64)
def compile_problem(param, model: str, objective: tuple[tuple[str, float], ...],
                    constraints: tuple[tuple[str, float], ...], extras: tuple = ()) -> CompiledProblem:
    """Build and compile the objective sum_k w_k T_k and constraints T_j - max_j^2 <= 0.

    T_k is the squared index (trace) of term k (INDEX_NAMES, or EXTRA_TERMS built from ``extras``).
    ``extras`` is hashable data: ``(("sensitivity", json_of_section), ("crb", json_of_section),
    ("isolable", (deg, detect)), ("mount", MountConstraints))``.
    Cached per process (all arguments are hashable frozen data), so a worker compiles once.
    """
    import casadi as ca

    extra = dict(extras)
    theta = ca.SX.sym("theta", param.n_params)
    x, u = param.symbolic(theta)
    tr = index_traces(x, u, model)
    names = {k for k, _ in objective} | {k for k, _ in constraints}
    if names & set(EXTRA_TERMS):
        need = {}
        if "sensitivity" in names:
            need["sensitivity_setup"] = sensitivity_setup_from_json(extra["sensitivity"])
        if "crb" in extra:  # the crb: section (layout_opt.crb.worst.CRBTermSpec)
            from .crb.worst import crb_spec_from_json

            need["crb"] = crb_spec_from_json(extra["crb"])
        tr.update(extra_term_traces(x, u, model, param.size, names, need))
    f = sum((w * tr[name] for name, w in objective), ca.SX(0))
    grad = ca.gradient(f, theta)
    fg = ca.Function("fg", [theta], [f, grad])
    traces = ca.Function("traces", [theta], [ca.vertcat(*[tr[k] for k in INDEX_NAMES])])
    qtq = tr["qtq"] if tr["qtq"] is not None else ca.SX(1, 1)
    qtq_f = ca.Function("qtq", [theta], [qtq])
    parts = [tr[name] - mx**2 for name, mx in constraints]
    if "isolable" in extra:
        deg, det = extra["isolable"]
        parts.append(isolability_constraints(x, u, model, param.size, deg, det))
    if "mount" in extra:  # mounting constraints (layout_opt.geometry.constraints.MountConstraints)
        parts.append(extra["mount"].sx(x))
    g = ca.vertcat(*parts) if parts else ca.SX(0, 1)
    n_cons = int(g.shape[0])
    cons = ca.Function("cons", [theta], [g, ca.jacobian(g, theta)]) if n_cons else None
    return CompiledProblem(
        n_params=param.n_params, fg=fg, cons=cons, traces=traces, qtq_eig=qtq_f,
        nlp={"x": theta, "f": f, "g": g}, n_cons=n_cons,
    )


@functools.lru_cache(maxsize=16)
def sensitivity_setup_from_json(text: str):
    """The SensitivitySetup of a validated ``sensitivity:`` section stored as JSON (hashable)."""
    import json

    from .sensitivity import setup_from_dict

    return setup_from_dict(json.loads(text))


def nuisance_gram_eigenvalues(compiled: CompiledProblem, theta: np.ndarray) -> np.ndarray:
    """Eigenvalues of Q^T Q at theta (ascending; empty for model 6)."""
    m = np.asarray(compiled.qtq_eig(theta), dtype=float)
    if m.size <= 1 and not np.any(m):
        return np.zeros(0)
    return np.linalg.eigvalsh(m)
