"""The term registry: every quantity a layout can be designed for, in one table.

A *term* is a non-negative figure of merit of a layout under a decoding model. The optimiser works
with its square T (a smooth trace or mean squared error; see :mod:`layout_opt.symbolic`), reports
the term itself, and certifies against the term's closed-form lower bound where one exists. Each
entry of :data:`TERMS` states, once:

* ``symbolic(x, u, ctx)``: T as a CasADi expression of X = r / a and U (N x 3), exact derivatives;
* ``value(layout, ctx)``: the reported term by numpy, independent of the CasADi expression (for a
  smoothed term, the exact value: e.g. the true maximum, not the log-sum-exp surrogate);
* ``bound(n, rho, units)``: a closed-form lower bound of the reported term for N sensing axes with
  every |r_i| <= rho a (None where no closed form is known: such a term is never certified);
* its unit, label, description, the models it is defined for, what else it needs, and what its bound is
  (``bound_kind``, the name a figure's legend gives it);
* ``worst_over_directions``: the term is a worst case over the directions of omega, smoothed for the
  solver over a finite direction set; a front door that optimises it runs the exchange loop
  (:mod:`layout_opt.optimize.worst_case`) so that the reported optimum is the true worst case.

The problem-file vocabulary (``objective``, ``constraints[].index``), the pareto objectives and the
reports are derived from this table: adding a term is one entry here plus its contract test
(``tests/test_term_registry.py`` runs every entry under every model it allows).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .model import MODELS, evaluate_model, kernel, lower_bounds

__all__ = ["Term", "TermContext", "TERMS", "INDEX_TERMS", "WORST_CASE_TERMS", "term", "term_names", "available",
           "term_values"]


@dataclass(frozen=True)
class TermContext:
    """What a term needs besides the layout.

    Attributes
    ----------
    model : str
        Decoding model whose effective quantities are meant.
    size : float
        a [m] (X = r / a in the symbolic builders).
    n : int
        Number of sensing axes N.
    units : str
        "single", "dual" or "triaxial" (for bounds).
    sensitivity : object or None
        The :class:`~layout_opt.sensitivity.SensitivitySetup` of the problem's ``sensitivity:`` section.
    crb : object or None
        The :class:`~layout_opt.crb.worst.CRBTermSpec` of the problem's ``crb:`` section (omega0, noise,
        weights, direction set, smoothing), needed by the worst-case Cramér-Rao terms.
    """

    model: str
    size: float
    n: int
    units: str = "single"
    sensitivity: Any = None
    crb: Any = None


@dataclass(frozen=True)
class Term:
    """One registry entry (see the module docstring)."""

    name: str
    label: str
    unit: str
    description: str
    symbolic: Callable[[Any, Any, TermContext], Any]
    value: Callable[[Any, TermContext], float]
    bound: Callable[[int, float, str], float] | None = None
    models: tuple[str, ...] = tuple(MODELS)
    needs_sensitivity: bool = False
    needs_redundancy: bool = False
    needs_crb: bool = False
    worst_over_directions: bool = False  # smoothed max over a direction set: optimise with the exchange loop
    index: bool = False  # one of the three GDOP indices (compiled together from the Schur complement)
    bound_kind: str = "closed-form bound"  # what ``bound`` is, as a figure's legend names it

    def unavailable(self, ctx: TermContext) -> str | None:
        """Why the term cannot be used in ``ctx`` (None when it can)."""
        if ctx.model not in self.models:
            return f"{self.name} is defined for model {', '.join(self.models)} only, not model {ctx.model}"
        need = MODELS[ctx.model].n_unknowns
        if self.needs_redundancy and ctx.n <= need:
            return (f"{self.name} needs redundancy: model {ctx.model} has {need} unknowns, so n must exceed "
                    f"{need}, got n = {ctx.n}")
        if self.needs_sensitivity and ctx.sensitivity is None:
            return f"the {self.name} term needs a 'sensitivity:' section (error model and excitation)"
        if self.needs_crb and ctx.crb is None:
            return (f"the {self.name} term needs a 'crb:' section (omega [rad/s], sigma [m/s^2], weights, "
                    "directions)")
        return None


# -- the GDOP indices --------------------------------------------------------------------------------
def _index_symbolic(name: str):
    def build(x, u, ctx: TermContext):
        j = kernel.six_columns_of(x, u)
        s, *_ = kernel.effective_information(j, kernel.nuisance_columns_of(x, u, ctx.model))
        return kernel.index_traces(s)[name]

    return build


def _index_value(name: str):
    def value(layout, ctx: TermContext) -> float:
        return float(getattr(evaluate_model(layout, ctx.model).indices, name))

    return value


def _index_bound(name: str):
    def bound(n: int, rho: float, units: str) -> float:
        b = lower_bounds(n, radius_ratio=rho, units="triaxial" if units == "triaxial" else "single")
        return float(getattr(b, name))

    return bound


# -- installation-error sensitivity ------------------------------------------------------------------
def _sensitivity_symbolic(x, u, ctx: TermContext):
    from .sensitivity import sensitivity_objective

    st = ctx.sensitivity
    return sensitivity_objective(ctx.n, ctx.size, st.model, st)(x * float(ctx.size), u)


def _sensitivity_value(layout, ctx: TermContext) -> float:
    from .sensitivity import first_order

    st = ctx.sensitivity
    fo = first_order(layout, st.model, st.errors, st.states)
    wl, wa = st.weights
    return math.sqrt(wl * fo.mse_linear + wa * layout.size**2 * fo.mse_angular)


# -- worst single failure ----------------------------------------------------------------------------
def _worst_failure_symbolic(x, u, ctx: TermContext):
    from .redundancy import worst_single_failure_gdop_function

    return worst_single_failure_gdop_function(ctx.n, ctx.model)(x * float(ctx.size), u, float(ctx.size))[0]


def _worst_failure_value(layout, ctx: TermContext) -> float:
    from .redundancy import single_failure_gdop

    return float(np.max(single_failure_gdop(layout, ctx.model)))


def _worst_failure_bound(n: int, rho: float, units: str) -> float:
    # after one failure N - 1 unit axes remain (tr A = N - 1, tr D <= rho^2 (N - 1), and for triads
    # still tr D <= 2 rho^2 N / 3): GDOP^2 >= 9/(N-1) + max(9/(N-1), 27/(2N) for triads) / rho^2
    m = n - 1
    if m <= 0:
        return math.inf
    tw = (9.0 / m if units != "triaxial" else max(9.0 / m, 27.0 / (2 * n))) / rho**2
    return math.sqrt(9.0 / m + tw)


# -- rate-product GDOP (model 12) --------------------------------------------------------------------
def _rate_symbolic(x, u, ctx: TermContext):
    return kernel.rate_block_trace(kernel.six_columns_of(x, u), kernel.nuisance_columns_of(x, u, "12"))


def _rate_value(layout, ctx: TermContext) -> float:
    from .model import observation_matrix

    h = observation_matrix(layout, "12")
    m = h.T @ h
    try:
        c = np.linalg.inv(m)
    except np.linalg.LinAlgError:
        return math.inf
    return float(math.sqrt(np.trace(c[6:, 6:]))) if np.linalg.cond(m) < 1e12 else math.inf


# -- worst case of the Cramer-Rao bound over the directions of omega ------------------------------------
# The reported term is the true worst case V = max over unit d of g(omega0 d) (layout_opt.crb.worst:
# g = w_f tr CRB_f + w_alpha tr CRB_alpha + w_omega tr CRB_omega [SI], or tau_f_alpha [1]), found by
# true_worst_case (dense hemisphere grid + local refinement). The symbolic T is the square of the
# smoothed worst case S over the section's direction set, T = S^2, so that T relates to V as every
# other T to its term (weighted objectives add w T, epsilon constraints read T <= max^2). With the
# "mean" smoothing (the problem file's default) M^(-1/beta) max_set g <= S <= max_set g <= V, i.e.
# T <= V^2; with "lse", max_set g <= S <= M^(1/beta) max_set g. The exchange loop of
# layout_opt.optimize.worst_case adds the true worst directions to the set until S and V agree.
_CRB_MODELS = ("6", "11", "12")  # model 9 layouts read only the rate cross products: blind about body axes


def _crb_symbolic(name: str):
    def build(x, u, ctx: TermContext):
        from .crb.worst import worst_case_expression

        smooth, _, _ = worst_case_expression(x * float(ctx.size), u, size=float(ctx.size), term=name, spec=ctx.crb)
        return smooth**2

    return build


def _crb_value(name: str):
    def value(layout, ctx: TermContext) -> float:
        from .crb.worst import true_worst_case

        return float(true_worst_case(layout, term=name, spec=ctx.crb, n_grid=ctx.crb.check_directions).value)

    return value


def _crb_f_alpha_bound(n: int, rho: float, units: str) -> float:
    # tau_f_alpha >= its model-6 value (docs/crb.md, fact 3) = GDOP^2 with the noise-weighted columns,
    # whose weights have mean 1: tr A = N, tr D <= rho^2 N, so tau >= 9/N + 9/(rho^2 N) for every unit
    # kind (the single-axis bound; triads only tighten it with equal noise, which the section may not have)
    return 9.0 / n + 9.0 / (rho**2 * n)


TERMS: dict[str, Term] = {
    "p_gdop": Term("p_gdop", "p''GDOP (effective)", "1",
                   "noise gain of the specific force f: sqrt(tr [S^-1]_ff) with the model's nuisance projected out",
                   _index_symbolic("p_gdop"), _index_value("p_gdop"), _index_bound("p_gdop"), index=True),
    "w_gdop": Term("w_gdop", "w'GDOP (effective)", "1",
                   "noise gain of a alpha: sqrt(tr [S^-1]_aa) (alpha in units of sigma / a)",
                   _index_symbolic("w_gdop"), _index_value("w_gdop"), _index_bound("w_gdop"), index=True),
    "gdop": Term("gdop", "GDOP (effective)", "1",
                 "total noise gain of (f, a alpha): sqrt(tr S^-1), S = J^T (I - P_Q) J",
                 _index_symbolic("gdop"), _index_value("gdop"), _index_bound("gdop"), index=True),
    "sensitivity": Term("sensitivity", "installation-error RMS [m/s^2] (first order)", "m/s^2",
                        "sqrt(w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2), first-order installation-error RMS over the "
                        "excitation of the problem's sensitivity: section (decoded with that section's model)",
                        _sensitivity_symbolic, _sensitivity_value, None, needs_sensitivity=True),
    "worst_failure_gdop": Term("worst_failure_gdop", "worst GDOP after one failure", "1",
                               "max over sensors i of the effective GDOP with sensor i removed (optimised through a "
                               "log-sum-exp surrogate; the value reported is the exact maximum)",
                               _worst_failure_symbolic, _worst_failure_value, _worst_failure_bound,
                               needs_redundancy=True),
    "rate_gdop": Term("rate_gdop", "rate-product GDOP (model 12)", "1",
                      "sqrt(tr [(H^T H)^-1]_qq) over the six angular-rate products (scaled by a): their noise gain",
                      _rate_symbolic, _rate_value, None, models=("12",)),
    "crb_worst": Term("crb_worst", "worst-case CRB trace sum over the directions of omega",
                      "m^2/s^4, rad^2/s^4, rad^2/s^2 (weighted sum)",
                      "max over directions d of w_f tr CRB_f + w_alpha tr CRB_alpha + w_omega tr CRB_omega at "
                      "omega = omega0 d (SI units, the crb: section's omega0, sigma and weights; estimating f, alpha "
                      "and omega from one sample); optimised through a smoothed maximum over the section's direction "
                      "set, reported as the true worst case (grid + refinement); infinite for a layout blind to "
                      "some rotation", _crb_symbolic("crb_worst"), _crb_value("crb_worst"), None,
                      models=_CRB_MODELS, needs_crb=True, worst_over_directions=True),
    "crb_f_alpha_worst": Term("crb_f_alpha_worst", "worst-case tau_f_alpha over the directions of omega", "1",
                              "max over directions d of tau_f_alpha = (tr CRB_f + a^2 tr CRB_alpha) / sigma^2 at omega "
                              "= omega0 d: the (f, alpha) noise gain with omega estimated too (GDOP^2 when omega is "
                              "known); smoothed for the solver, reported as the true worst case",
                              _crb_symbolic("crb_f_alpha_worst"), _crb_value("crb_f_alpha_worst"), _crb_f_alpha_bound,
                              models=_CRB_MODELS, needs_crb=True, worst_over_directions=True),
}

INDEX_TERMS = tuple(k for k, t in TERMS.items() if t.index)
WORST_CASE_TERMS = tuple(k for k, t in TERMS.items() if t.worst_over_directions)


def term(name: str) -> Term:
    """The registry entry ``name``; ValueError naming the choices otherwise."""
    try:
        return TERMS[name]
    except KeyError:
        raise ValueError(f"unknown term {name!r}; expected one of {', '.join(TERMS)}") from None


def term_names() -> tuple[str, ...]:
    """Every registered term, in table order (the problem-file vocabulary)."""
    return tuple(TERMS)


def available(ctx: TermContext) -> tuple[str, ...]:
    """The terms usable in ``ctx`` (model, N, sections), in table order."""
    return tuple(k for k, t in TERMS.items() if t.unavailable(ctx) is None)


def term_values(layout, ctx: TermContext, names=None) -> dict[str, float]:
    """The reported values (numpy) of ``names`` (default: every available term) at ``layout``."""
    names = available(ctx) if names is None else tuple(names)
    return {k: term(k).value(layout, ctx) for k in names}
