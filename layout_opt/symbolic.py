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
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .model import kernel
from .terms import INDEX_TERMS, TERMS, TermContext

__all__ = ["INDEX_NAMES", "EXTRA_TERMS", "TERM_NAMES", "index_traces", "extra_term_traces", "CompiledProblem",
           "ConstraintRow", "compile_problem", "mapped_index_traces", "mapped_supported", "IndexKernel",
           "MAPPED_MIN_N", "KERNEL_MIN_N"]

INDEX_NAMES = INDEX_TERMS  # compiled together from one Schur complement (index_traces)
# Terms beyond the GDOP indices (layout_opt.terms: sensitivity, worst_failure_gdop, rate_gdop, ...), each
# a squared "index" T whose square root is reported, built by its registry entry.
EXTRA_TERMS = tuple(k for k in TERMS if k not in INDEX_TERMS)
TERM_NAMES = tuple(TERMS)
# the unit of a term's reported value (sqrt T) where it is not a dimensionless index (messages)
TERM_UNITS = {**{k: f" {t.unit}" for k, t in TERMS.items() if t.unit != "1"}, "angular_error": " rad/s^2"}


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
class ConstraintRow:
    """One row c_i(theta, p) <= 0 of a compiled problem: what it bounds, its scale, its unit.

    The feasibility rule (:func:`layout_opt.optimize.solvers.max_scaled_violation`) is
    c_i <= FEAS_TOL * scale_i, each row measured against its own size:

    ============== ================================ ============================================
    kind           c                                scale
    ============== ================================ ============================================
    index          T - max^2 (T a squared term)     max^2 (relative to its bound)
    bound          T - p_k (a parametric bound)     p_k (relative to its bound)
    min_separation ((d / a)^2 - |x_k - x_l|^2)      2 d / a: the rule reads "closer than d by at
                                                    most FEAS_TOL * a [m]" (relative to the mount)
    keep_out       x.n - cos(beta) |x|               1: (r.n - cos(beta)|r|) <= FEAS_TOL * a [m]
    isolability    cos^2(angle) - cos^2(min angle)  1 (a cosine squared)
    detectability  min - P_ii                       1 (a projector diagonal, in [0, 1])
    ============== ================================ ============================================

    Attributes
    ----------
    kind : str
        One of the kinds above.
    label : str
        What the row says, e.g. ``gdop <= 1.3``, ``units 2 and 5 at least 0.01 m apart``.
    scale : float
        The row's size (> 0); for ``bound`` rows the bound p_k itself (see :meth:`scale_at`).
    data : tuple
        What :meth:`violation_text` needs: (max,) for index, (d, a) for min_separation, (a,) for keep_out,
        (min angle deg,) for isolability, () otherwise; index and bound rows end with the term's name.
    param : int
        Index into p of a ``bound`` row's bound (-1 otherwise).
    """

    kind: str
    label: str
    scale: float
    data: tuple = ()
    param: int = -1

    def scale_at(self, p: np.ndarray) -> float:
        if self.param >= 0:
            return max(abs(float(p[self.param])), 1e-300)
        return self.scale

    def violation_text(self, c: float, p: np.ndarray | None = None) -> str:
        """``c > 0`` in the row's own unit: the index excess, metres, degrees."""
        import math as _m

        if self.kind in ("index", "bound"):
            cap = float(self.data[0]) if self.kind == "index" else _m.sqrt(max(float(p[self.param]), 0.0))
            unit = TERM_UNITS.get(self.data[-1], "")
            return f"{self.label}: {_m.sqrt(cap**2 + c) - cap:.3g}{unit} over the bound"
        if self.kind == "min_separation":
            d, a = self.data
            achieved = _m.sqrt(max(d * d - c * a * a, 0.0))
            return f"{self.label}: {d - achieved:.3g} m too close"
        if self.kind == "keep_out":
            return f"{self.label}: r.n - cos(beta)|r| = {c * self.data[0]:.3g} m"
        if self.kind == "board":
            return f"{self.label}: {c * self.data[0]:.3g} m too far in"
        if self.kind == "isolability":
            lo = float(self.data[0])
            cos2 = min(max(_m.cos(_m.radians(lo)) ** 2 + c, 0.0), 1.0)
            return f"{self.label}: smallest angle {lo - _m.degrees(_m.acos(_m.sqrt(cos2))):.3g} deg too small"
        return f"{self.label}: {c:.3g} below (dimensionless)"


@dataclass(frozen=True)
class CompiledProblem:
    """Compiled CasADi functions of one (parameterisation, model, objective, constraints).

    The problem may have parameters p (``n_p`` of them, named ``p_names``): weights of objective terms
    and bounds of parametric constraint rows, so one compiled problem serves a whole Pareto front.
    Every function takes (theta, p); the methods accept ``params=None`` for the defaults
    ``p_default`` (p is empty for an ordinary design problem).

    Attributes
    ----------
    n_params : int
        Length of theta.
    fg : casadi.Function
        (theta, p) -> (objective, gradient (n_params,)).
    hess : casadi.Function (property)
        (theta, p) -> Hessian of the objective (n_params x n_params), built on first use.
    cons : casadi.Function or None
        (theta, p) -> (c (m,), dc/dtheta (m x n_params)); feasible where c <= 0.
    traces : casadi.Function
        theta -> the three squared indices (p_gdop^2, w_gdop^2, gdop^2).
    nlp : dict
        {"x", "p", "f", "g"} SX expressions for ``casadi.nlpsol``, with g <= :meth:`nlp_upper` (p): c = g - u(p).
        A parametric bound enters as the row's upper bound (g = T, u = p_k) rather than as T - p_k in g,
        so IPOPT solves exactly the problem it solved before bounds were parameters (its iterates on
        T - p differ by round-off, which a creeping front amplifies).
    n_cons : int
    rows : tuple of ConstraintRow
        One per row of c: kind, label, scale (the feasibility rule), unit.
    n_p : int
    p_names : tuple of str
        ``weight <term>`` and ``bound <term>`` (bounds on the squared term T).
    p_default : tuple of float
        Weights 1, bounds +inf (no bound).
    terms : casadi.Function
        theta -> every term T (squared index) used, in the order of ``term_names``.
    term_names : tuple of str
    """

    n_params: int
    fg: Any
    cons: Any
    traces: Any
    qtq_eig: Any
    nlp: dict
    n_cons: int
    rows: tuple = ()
    n_p: int = 0
    p_names: tuple = ()
    p_default: tuple = ()
    terms: Any = None
    term_names: tuple = ()
    solvers: dict = field(default_factory=dict, compare=False, repr=False)  # adapters' per-problem cache
    mapped: bool = False
    kernel: Any = field(default=None, compare=False, repr=False)
    sx_build: Any = field(default=None, compare=False, repr=False)

    # -- parameters --------------------------------------------------------------------------------
    def params(self, params=None) -> np.ndarray:
        """p as a float array (the defaults for None); ValueError for a wrong length."""
        p = np.asarray(self.p_default if params is None else params, dtype=float).ravel()
        if p.shape != (self.n_p,):
            raise ValueError(f"expected {self.n_p} parameters ({', '.join(self.p_names) or 'none'}), got {p.size}")
        return p

    def bound_rows(self, params=None) -> tuple[np.ndarray, np.ndarray]:
        """(p to evaluate with, row upper bounds u (m,)): c <= u, u = 0, or +inf for a parametric bound
        given as +inf (no bound: that row is dropped, evaluated with its bound replaced by 0)."""
        p = self.params(params)
        upper = np.zeros(self.n_cons)
        free = ~np.isfinite(p)
        if np.any(free):
            for i, row in enumerate(self.rows):
                if row.param >= 0 and free[row.param]:
                    upper[i] = np.inf
            p = np.where(free, 0.0, p)
        return p, upper

    def nlp_upper(self, params=None) -> tuple[np.ndarray, np.ndarray]:
        """(p to evaluate with, upper bounds of ``nlp["g"]``): p_k for a parametric bound row (+inf: no
        bound), 0 for the others."""
        p, upper = self.bound_rows(params)
        full = self.params(params)
        out = upper.copy()
        for i, row in enumerate(self.rows):
            if row.param >= 0:
                out[i] = full[row.param]
        return p, out

    def row_scales(self, params=None) -> np.ndarray:
        """scale_i of every row (the feasibility rule c_i <= tol * scale_i)."""
        p = self.params(params)
        return np.array([r.scale_at(p) for r in self.rows], dtype=float)

    # -- evaluation --------------------------------------------------------------------------------
    def value(self, theta: np.ndarray, params=None) -> float:
        if self.kernel is not None:
            return self.kernel.value_grad(theta, self.bound_rows(params)[0])[0]
        return float(self.fg(theta, self.bound_rows(params)[0])[0])

    def value_grad(self, theta: np.ndarray, params=None) -> tuple[float, np.ndarray]:
        """(objective, gradient (n_params,)): the numpy kernel where the problem has one (large N, see
        :func:`compile_problem`), else the compiled CasADi function ``fg``."""
        if self.kernel is not None:
            return self.kernel.value_grad(theta, self.bound_rows(params)[0])
        f, g = self.fg(theta, self.bound_rows(params)[0])
        return float(f), np.asarray(g, dtype=float).ravel()

    @property
    def sx_nlp(self) -> dict:
        """``nlp`` as SX expressions of theta (the verifier's symbolic Lagrangian needs SX): ``nlp`` itself,
        or for a mapped build the same problem compiled the per-sensor way (built on first use)."""
        if not self.mapped:
            return self.nlp
        return self.sx_build().nlp

    @property
    def hess(self):
        """(theta, p) -> Hessian of the objective, built on first use (the symbolic Hessian is most of
        the compile time, and gradient-only solvers never need it)."""
        h = self.solvers.get("_hessian")
        if h is None:
            import casadi as ca

            expr, _ = ca.hessian(self.nlp["f"], self.nlp["x"])
            h = self.solvers["_hessian"] = ca.Function("hessian_f", [self.nlp["x"], self.nlp["p"]], [expr])
        return h

    def hessian(self, theta: np.ndarray, params=None) -> np.ndarray:
        return np.asarray(self.hess(theta, self.bound_rows(params)[0]), dtype=float)

    def constraints(self, theta: np.ndarray, params=None) -> tuple[np.ndarray, np.ndarray]:
        """(c (m,), dc/dtheta (m, n_params)); a row without bound (parametric bound +inf) reads -inf."""
        if self.cons is None:
            return np.zeros(0), np.zeros((0, self.n_params))
        p, upper = self.bound_rows(params)
        c, dc = self.cons(theta, p)
        c = np.asarray(c, dtype=float).ravel()
        dc = np.asarray(dc, dtype=float).reshape(self.n_cons, -1)
        if np.any(np.isinf(upper)):
            c = np.where(np.isinf(upper), -np.inf, c)
            dc = np.where(np.isinf(upper)[:, None], 0.0, dc)
        return c, dc

    def term_values(self, theta: np.ndarray) -> dict[str, float]:
        """Every term T (squared) used by the problem at theta."""
        v = np.asarray(self.terms(theta), dtype=float).ravel()
        return dict(zip(self.term_names, (float(t) for t in v), strict=True))

    def index_values(self, theta: np.ndarray) -> dict[str, float]:
        """The three indices (square roots of the traces; nan where not finite/positive)."""
        t = np.asarray(self.traces(theta), dtype=float).ravel()
        return {k: float(np.sqrt(v)) if np.isfinite(v) and v > 0 else float("inf")
                for k, v in zip(INDEX_NAMES, t, strict=True)}


def _builtin_terms(x, u, model: str, size: float, names, extra: dict) -> dict[str, Any]:
    """The terms of TERM_NAMES (index traces, extra terms) and Q^T Q under ``qtq``."""
    tr = index_traces(x, u, model)
    if set(names) & set(EXTRA_TERMS):
        need = {}
        if "sensitivity" in names:
            need["sensitivity_setup"] = sensitivity_setup_from_json(extra["sensitivity"])
        if "crb" in extra:  # the crb: section (layout_opt.crb.worst.CRBTermSpec)
            from .crb.worst import crb_spec_from_json

            need["crb"] = crb_spec_from_json(extra["crb"])
        tr.update(extra_term_traces(x, u, model, size, names, need))
    return tr


# -- the mapped build: one per-unit function, mapped over the units --------------------------------------
MAPPED_MIN_N = 192  # sphere problems of index terms with N >= this compile the mapped way (MX + map)
KERNEL_MIN_N = 192  # ... and evaluate objective + gradient with the numpy kernel (faster than SX from ~192)


def mapped_supported(param, names, extra: dict, builder=None) -> bool:
    """Whether the objective and constraints are index terms of a sphere parameterisation (its units map
    independently, :mod:`layout_opt.geometry.sphere`), with no term or constraint needing every X, U at once."""
    from .geometry.sphere import SphereParameterisation

    return (builder is None and type(param) is SphereParameterisation and set(names) <= set(INDEX_NAMES)
            and not extra)


def _unit_information(param, model: str):
    """(unit function blk (per_point) -> upper triangle of h^T h summed over the unit's sensors, k).

    H^T H = sum over units of the unit's rows' outer products: the one SX function, built once whatever N.
    """
    import casadi as ca

    from .geometry.sphere import SphereParameterisation

    one = SphereParameterisation(param.unit_size, param.size, param.units, param.axes)
    blk = ca.SX.sym("blk", param.per_point)
    x, u = one.symbolic(blk)
    h = kernel.observation_columns(x, u, model)
    k = int(h.shape[1])
    hh = ca.mtimes(h.T, h)
    fn = ca.Function("unit_information", [blk], [ca.vertcat(*[hh[a, b] for a, b in kernel.information_upper(k)])])
    return fn, k


def _information_traces(k: int):
    """SX function: upper triangle of H^T H -> (p_gdop^2, w_gdop^2, gdop^2, vec Q^T Q) (the Schur complement
    of :func:`layout_opt.model.kernel.effective_information`, from the assembled matrix)."""
    import casadi as ca

    v = ca.SX.sym("m", k * (k + 1) // 2)
    m = kernel.information_from_upper(v, k)
    if k > 6:
        qtq = m[6:, 6:]
        s = kernel.schur_information(m[:6, :6], m[:6, 6:], qtq)
    else:
        qtq, s = ca.SX(1, 1), m
    tr = kernel.index_traces(s)
    return ca.Function("information_traces", [v], [tr["p_gdop"], tr["w_gdop"], tr["gdop"], ca.vec(qtq)])


def mapped_index_traces(param, model: str, theta) -> dict[str, Any]:
    """{p_gdop, w_gdop, gdop, qtq} as MX of theta: the unit function mapped over the P units, summed, and the
    traces of the sum. Graph size and memory are O(1) + O(P), compile time independent of N."""
    import casadi as ca

    unit, k = _unit_information(param, model)
    summed = ca.sum2(unit.map(param.n_points)(ca.reshape(theta, param.per_point, param.n_points)))
    p2, w2, g2, qtq = _information_traces(k)(summed)
    return {"p_gdop": p2, "w_gdop": w2, "gdop": g2, "qtq": ca.reshape(qtq, k - 6, k - 6) if k > 6 else None}


@dataclass(frozen=True)
class IndexKernel:
    """Objective sum_c w_c T_c (+ sum_i p_i T_i) of the index traces on the sphere, value and exact gradient in
    numpy: the map and its pull-back in the transposed layout (:func:`layout_opt.geometry.sphere_kernel.
    sphere_forward_t`, X (3, P), U (3, m, P), contiguous rows), H^T = A^T Z^T with Z = [u, vec(x u^T)]
    (:func:`layout_opt.model.kernel.bilinear_column_map`, entries 0 and +-1), M = H^T H,
    :func:`layout_opt.model.kernel.index_traces_grad`, dF/dH = 2 H dF/dM so dF/dZ^T = 2 A dF/dM H^T (one
    matmul), :func:`layout_opt.model.kernel.bilinear_features_vjp_t`. O(N k^2) per call in about 30 array
    operations whatever the model, no symbolic graph."""

    param: Any
    model: str
    fixed: tuple  # (3,) weights of (p_gdop, w_gdop, gdop) with fixed weights
    weight_terms: tuple  # for each weight parameter p_i, the index (0, 1, 2) of its term

    def value_grad(self, theta, p) -> tuple[float, np.ndarray]:
        from .geometry.sphere_kernel import sphere_forward_t, sphere_pullback_t

        w = np.array(self.fixed, dtype=float)
        if self.weight_terms:
            p = np.asarray(p, dtype=float).ravel()
            for i, t in enumerate(self.weight_terms):
                w[t] += p[i]
        x, u, tape = sphere_forward_t(self.param, theta)  # (3, P), (3, m, P): contiguous rows
        a = kernel.bilinear_column_map(self.model)  # H = Z A, Z = [u, vec(x u^T)]
        ht = a.T @ kernel.bilinear_features_t(x, u)  # H^T (k, N)
        try:
            _, f, wm = kernel.index_traces_grad(ht @ ht.T, w, traces=False)
        except np.linalg.LinAlgError:
            return math.nan, np.full(self.param.n_params, math.nan)
        zbar = (2.0 * (a @ wm)) @ ht  # dF/dZ^T = A dF/dH^T, dF/dH = 2 H dF/dM
        xbar, ubar = kernel.bilinear_features_vjp_t(x, u, zbar)
        return f, sphere_pullback_t(self.param, tape, xbar, ubar)


@functools.lru_cache(maxsize=64)
def compile_problem(param, model: str, objective: tuple[tuple[str, float], ...],
                    constraints: tuple[tuple[str, float], ...], extras: tuple = (), *,
                    weights: tuple[str, ...] = (), bounds: tuple[str, ...] = (), builder=None,
                    mapped: bool | None = None) -> CompiledProblem:
    """Build and compile sum_k w_k T_k + sum_j p_j T_j subject to T_i - p_i <= 0, T_l - max_l^2 <= 0, ...

    Parameters
    ----------
    param : parameterisation (``symbolic(theta) -> (X, U)``, ``n_params``, ``size``)
    model : str
        Decoding model of the index traces.
    objective : ((term, weight), ...)
        Fixed-weight terms; T_k is the squared index (trace) of term k (INDEX_NAMES, or EXTRA_TERMS
        built from ``extras``).
    constraints : ((term, max), ...)
        Epsilon constraints term <= max, as T - max^2 <= 0.
    extras : tuple
        Hashable data: ``(("sensitivity", json_of_section), ("crb", json_of_section),
        ("isolable", (deg, detect)), ("mount", MountConstraints))``.
    weights : tuple of str
        Terms whose weights are the parameters p[0 : len(weights)] (added to ``objective``).
    bounds : tuple of str
        Terms with parametric bounds T <= p[len(weights) + i] (rows c = T - p, first in c).
    builder : hashable callable, optional
        ``builder(X, U, names) -> {name: SX}``: the term expressions (default: the built-in terms).
    mapped : bool, optional
        The mapped build (:func:`mapped_index_traces`: CasADi MX, one per-unit SX function mapped over the
        units, compile time and memory linear in N, IPOPT's exact Hessian through the map) instead of one SX
        expression of all N sensors. Default: where :func:`mapped_supported` and N >= ``MAPPED_MIN_N``, so
        every smaller problem keeps the SX build and its results bit for bit. From N >= ``KERNEL_MIN_N``
        :meth:`CompiledProblem.value_grad` uses the numpy kernel (:class:`IndexKernel`), which is faster
        than CasADi's virtual machine there. True where not supported is a ValueError.

    Cached per process (all arguments are hashable frozen data), so a worker compiles once and a
    Pareto front, whose weights and bounds are parameters, compiles once.
    """
    import casadi as ca

    extra = dict(extras)
    names = sorted({k for k, _ in objective} | {k for k, _ in constraints} | set(weights) | set(bounds))
    supported = mapped_supported(param, names, extra, builder)
    if mapped is None:
        mapped = supported and int(param.n) >= MAPPED_MIN_N
    elif mapped and not supported:
        raise ValueError("the mapped build needs a sphere parameterisation and index terms only "
                         f"({', '.join(INDEX_NAMES)}), without extras; got terms {names}, extras {sorted(extra)}")
    sym = ca.MX if mapped else ca.SX
    theta = sym.sym("theta", param.n_params)
    n_w, n_b = len(weights), len(bounds)
    p = sym.sym("p", n_w + n_b)
    x = u = None  # the mapped build has no N x 3 matrices (extras, which need them, are not supported there)
    if mapped:
        tr = idx = mapped_index_traces(param, model, theta)
    elif builder is None:
        x, u = param.symbolic(theta)
        tr = _builtin_terms(x, u, model, param.size, names, extra)
        idx = tr
    else:
        x, u = param.symbolic(theta)
        tr = builder(x, u, tuple(names))
        idx = {k: tr[k] for k in INDEX_NAMES if k in tr}
        if len(idx) < len(INDEX_NAMES) or "qtq" not in tr:
            idx = index_traces(x, u, model)
    parts_f = [w * tr[name] for name, w in objective] + [p[i] * tr[name] for i, name in enumerate(weights)]
    f = sum(parts_f, sym(0))
    grad = ca.gradient(f, theta)
    fg = ca.Function("fg", [theta, p], [f, grad])
    traces = ca.Function("traces", [theta], [ca.vertcat(*[idx[k] for k in INDEX_NAMES])])
    qtq = idx["qtq"] if idx.get("qtq") is not None else sym(1, 1)
    qtq_f = ca.Function("qtq", [theta], [qtq])
    terms = ca.Function("terms", [theta], [ca.vertcat(*[tr[k] for k in names])])
    parts = [tr[name] for name in bounds]  # g <= p (nlp_upper); c = g - p
    rows = [ConstraintRow("bound", f"{name} <= its bound", 1.0, (name,), param=n_w + i)
            for i, name in enumerate(bounds)]
    parts += [tr[name] - mx**2 for name, mx in constraints]
    rows += [ConstraintRow("index", f"{name} <= {mx:g}", float(mx) ** 2, (float(mx), name)) for name, mx in constraints]
    if "isolable" in extra:
        deg, det = extra["isolable"]
        parts.append(isolability_constraints(x, u, model, param.size, deg, det))
        rows.append(ConstraintRow("isolability", f"every pair of parity vectors at least {deg:g} deg apart", 1.0,
                                  (float(deg),)))
        rows += [ConstraintRow("detectability", f"sensor {i + 1} detectability P_ii >= {det:g}", 1.0)
                 for i in range(int(x.shape[0]))]
    if "mount" in extra:  # mounting constraints (layout_opt.geometry.constraints.MountConstraints)
        mc = extra["mount"]
        parts.append(mc.sx(x))
        rows += [ConstraintRow(*r) for r in mc.row_info(int(x.shape[0]))]
    g = ca.vertcat(*parts) if parts else sym(0, 1)
    n_cons = int(g.shape[0])
    offset = ca.vertcat(p[n_w:], sym(n_cons - n_b, 1)) if n_b else sym(n_cons, 1)
    if len(rows) != n_cons:  # pragma: no cover - a constraint family without row information
        raise AssertionError(f"{n_cons} constraint rows but {len(rows)} row descriptions (each row needs a "
                             "kind, label and scale: MountConstraints.row_info must follow MountConstraints.sx)")
    cons = ca.Function("cons", [theta, p], [g - offset, ca.jacobian(g, theta)]) if n_cons else None
    fast = None
    sx_build = None
    if mapped:
        order = {k: i for i, k in enumerate(INDEX_NAMES)}
        fixed = [0.0, 0.0, 0.0]
        for name, w in objective:
            fixed[order[name]] += float(w)
        if int(param.n) >= KERNEL_MIN_N:
            fast = IndexKernel(param, str(model), tuple(fixed), tuple(order[k] for k in weights))

        def sx_build():
            return compile_problem(param, model, objective, constraints, extras, weights=weights, bounds=bounds,
                                   mapped=False)
    return CompiledProblem(
        n_params=param.n_params, fg=fg, cons=cons, traces=traces, qtq_eig=qtq_f,
        nlp={"x": theta, "p": p, "f": f, "g": g}, n_cons=n_cons, rows=tuple(rows), n_p=n_w + n_b,
        p_names=tuple(f"weight {k}" for k in weights) + tuple(f"bound {k}" for k in bounds),
        p_default=(1.0,) * n_w + (math.inf,) * n_b, terms=terms, term_names=tuple(names),
        mapped=bool(mapped), kernel=fast, sx_build=sx_build,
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
