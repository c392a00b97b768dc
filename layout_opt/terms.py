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
* its unit, label, description, the models it is defined for, and what else it needs.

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

__all__ = ["Term", "TermContext", "TERMS", "INDEX_TERMS", "term", "term_names", "available", "term_values"]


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
    """

    model: str
    size: float
    n: int
    units: str = "single"
    sensitivity: Any = None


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
    index: bool = False  # one of the three GDOP indices (compiled together from the Schur complement)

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
}

INDEX_TERMS = tuple(k for k, t in TERMS.items() if t.index)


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
