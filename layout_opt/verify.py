"""Optimality checks of a layout as a point of a design problem: KKT, second order, global bound.

Pure computation, returns data (:class:`Verification`); the CLI prints it.

Setting. The problem minimises f(theta) = sum_k w_k index_k^2 (traces, see :mod:`layout_opt.symbolic`)
subject to c(theta) <= 0 (epsilon constraints index^2 - max^2), where theta -> (X = r / a, U) is the
parameterisation phi of one smooth piece (the chart-free sphere map, or a model-9 face pattern). phi is
a submersion onto the manifold of layouts but not an immersion: scaling a block of theta, or adding a
normal component to a tangent-axis vector, changes nothing. Those are the *gauge* directions
ker dphi, null by construction; they are projected out first and counted (``gauge_dim``).

Tangent space. B (n_params x d) spans (ker dphi)^perp and is normalised so that dphi B has orthonormal
columns in the embedding space (vec X, vec U): B-coordinates are an orthonormal basis of the tangent
space of the layout manifold with the metric of (r / a, u) displacements (each sensor row counted
once, so a dual unit's point counts twice). With Jc_A the Jacobian of the active constraints,
Z spans null(Jc_A B): the tangent space of the active constraints.

First order (KKT). Multipliers of the active constraints by least squares,
lambda = argmin |B^T (grad f + Jc_A^T lambda)|; stationarity residual = that norm (the Riemannian
gradient of the Lagrangian), primal feasibility max(c, 0), complementarity max |lambda_i c_i|, dual
signs min lambda; each against its own tolerance (:class:`Check`).

Second order. At a KKT point, d^2/dt^2 f(phi(theta + t B z)) = Hess_R L (z, z) (the curve's
acceleration pairs with the gradient of the Lagrangian, which vanishes on the tangent space of the
active constraints), so the eigenvalues of Z^T B^T (Hess_theta L) B Z are those of the Riemannian
Hessian of the Lagrangian restricted to that tangent space, in the embedding metric.

Zero modes and their explanation (K = the eigenvectors with |eig| <= zero_tol):

* ``rotations``: the whole-body rotation generators dX = X G^T, dU = U G^T (G = [e_k]x), where they are
  tangent (not for body-aligned triads or face patterns, whose manifolds are not rotation invariant).
  Every index is rotation invariant, so at a critical point they lie in K; the rank of
  span(rotations) within K is counted and the residual |H v| reported.
* ``point_rotations``: rotations of the mounting points alone, axes kept (tangent only for body-aligned
  triads: a whole-body rotation composed with frame rotations of the triads, whose information
  I, I - r^ r^T, -[r^]x does not depend on the frame), beyond the rotations above.
* ``unit_axes``: rotations of one unit's axes about its own point (the in-plane angle of a dual unit,
  the frame of a triad): tangent ones within K, beyond the above.
* ``information``: directions that keep the effective information S = J^T (I - P_Q) J unchanged to first
  order (dS v = 0) and lie in K: every index depends on the layout only through S, so where the point
  reaches the closed-form bound these are directions along the set {S = S*} of global minima
  (a family like the model-6 continuum A = D = (N/3) I, B = 0; a curved one, hence probed below).
* anything else in K is ``unexplained``: the second-order test is inconclusive there, and a
  higher-order probe f(phi(theta +- t B z)) - f (t = ``probe_step``) is reported; a decrease marks a
  saddle of higher order.

Classification: ``not_on_mount`` (the layout does not fit the piece), ``infeasible``,
``not_stationary``, ``saddle`` (an eigenvalue < -zero_tol, or a decreasing probe),
``degenerate_minimum`` (positive semidefinite with unexplained zero modes, or information modes at a
point below which the bound is not reached), ``strict_local_minimum`` (positive definite up to the
explained modes). Global: value - bound <= certify_tol with the closed-form bound of the problem
(:meth:`DesignProblem.bound`) makes a stationary feasible point a certified global minimum.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .model import Layout, evaluate_model, kernel
from .optimize.solvers import FEAS_TOL, STATIONARY_RTOL, is_stationary, stationarity_tol
from .problem import DesignProblem, SubProblem
from .symbolic import INDEX_NAMES, index_traces

__all__ = ["CLASSIFICATIONS", "Check", "Tolerances", "Verification", "verify", "verification_dict",
           "piece_for_layout", "tangent_basis", "KKT", "kkt_conditions", "RelaxationCertificate",
           "relaxation_certificate", "StartsStudy", "relaxation_starts_study", "relaxation_cases"]

CLASSIFICATIONS = ("strict_local_minimum", "degenerate_minimum", "saddle", "not_stationary", "infeasible",
                   "not_on_mount", "enumerated_optimum", "not_optimal_selection")

_FACE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")


@dataclass(frozen=True)
class Tolerances:
    """Tolerances of the checks (all dimensionless; the objective is in squared-index units).

    gradient : |Riemannian gradient of L| <= gradient * (1 + |f|) (the optimiser's stationarity rule,
        :func:`layout_opt.optimize.is_stationary`, default STATIONARY_RTOL)
    feasibility : c_i <= feasibility * scale_i (the optimiser's feasibility rule with each row's own
        scale, :class:`layout_opt.symbolic.ConstraintRow`; default FEAS_TOL)
    active : c_i >= -active * max_i^2 counts as active
    dual : lambda_i >= -dual
    complementarity : |lambda_i c_i| <= complementarity
    zero : |eig| <= max(zero * max|eig|, zero_abs) is a zero mode
    gauge : singular values of dphi below gauge * s_max are gauge directions
    tangent : a generator is tangent when its residual off the tangent space is <= tangent * |v|
    """

    gradient: float = STATIONARY_RTOL
    feasibility: float = FEAS_TOL
    active: float = 1e-6
    dual: float = 1e-7
    complementarity: float = 1e-7
    zero: float = 1e-6
    zero_abs: float = 1e-10
    gauge: float = 1e-9
    tangent: float = 1e-8
    probe_step: float = 1e-2

    def __post_init__(self) -> None:
        for k in ("gradient", "feasibility", "active", "dual", "complementarity", "zero", "zero_abs",
                  "gauge", "tangent", "probe_step"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"tolerance {k} must be a positive number, got {v!r}")


@dataclass(frozen=True)
class Check:
    """One KKT condition: its value, its tolerance, and whether it holds (value <= tol)."""

    name: str
    value: float
    tol: float
    passed: bool
    detail: str = ""


@dataclass(frozen=True)
class Verification:
    """Outcome of :func:`verify` (see the module docstring for every quantity).

    Attributes
    ----------
    fits : bool
        False when the layout does not lie on the problem's mount/piece (``reason`` says why); then
        every other field is a placeholder and ``classification`` is ``not_on_mount``.
    objective : float
        Reported value (the index for a single-index objective) from an independent numpy evaluation.
    traces_objective : float
        The compiled objective f(theta) (squared indices).
    gradient_norm : float
        |B^T (grad f + Jc_A^T lambda)|, the Riemannian gradient of the Lagrangian.
    gauge_gradient_norm : float
        |grad f| along the gauge directions (0 up to round-off by construction: a sanity check).
    multipliers, active : tuple
        Multipliers of the compiled constraint rows c(theta) <= 0 (zero where inactive) and the active rows.
    active_bounds, bound_multipliers : tuple
        The active box bounds of the piece's theta as (parameter index, "lower" | "upper") and their
        multipliers (>= 0 at a KKT point; the mount's edges, corners, end rings).
    hessian_eigenvalues : tuple of float
        Eigenvalues of the reduced Hessian of the Lagrangian, ascending (length ``tangent_dim`` minus
        active constraints and bounds).
    zero_modes : int
    zero_mode_explanation : dict
        Counts ``rotations``, ``point_rotations``, ``unit_axes``, ``information``, ``unexplained``
        (summing to zero_modes).
    """

    problem: str
    layout: str
    layout_status: str | None
    fits: bool
    reason: str
    piece: str
    n_params: int = 0
    gauge_dim: int = 0
    tangent_dim: int = 0
    objective: float = math.nan
    traces_objective: float = math.nan
    indices: dict = field(default_factory=dict)
    gradient_norm: float = math.nan
    gauge_gradient_norm: float = math.nan
    multipliers: tuple[float, ...] = ()
    active: tuple[int, ...] = ()
    active_bounds: tuple[tuple[int, str], ...] = ()
    bound_multipliers: tuple[float, ...] = ()
    checks: tuple[Check, ...] = ()
    stationary: bool = False
    feasible: bool = False
    hessian_eigenvalues: tuple[float, ...] = ()
    zero_tol: float = math.nan
    zero_modes: int = 0
    zero_mode_explanation: dict = field(default_factory=dict)
    rotation_residual: float | None = None
    probes: tuple[float, ...] = ()
    classification: str = "not_on_mount"
    bound: float | None = None
    gap: float | None = None
    certified_global: bool = False
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class KKT:
    """First-order conditions in tangent coordinates (see :func:`kkt_conditions`)."""

    active: tuple[int, ...]
    multipliers: np.ndarray  # (m,), zero for inactive rows
    active_jacobian: np.ndarray  # (d, |active|): reduced gradients of the active rows as columns
    checks: tuple[Check, ...]


def kkt_conditions(grad: np.ndarray, cons: np.ndarray, jac: np.ndarray, scales: np.ndarray, fval: float,
                   tol: Tolerances) -> KKT:
    """KKT conditions of min f s.t. c <= 0 from tangent-space quantities.

    Parameters
    ----------
    grad : (d,) gradient of f in orthonormal tangent coordinates.
    cons : (m,) constraint values c_i; jac : (m, d) their gradients in the same coordinates.
    scales : (m,) positive scale of each row (feasibility and activity are judged on c_i / scale_i).
    fval : objective value (the stationarity tolerance is relative to 1 + |f|).

    Multipliers of the active rows by least squares, lambda = argmin |grad + J_A^T lambda|; the four
    checks: stationarity |grad + J_A^T lambda|, primal feasibility max (c / scale)_+, complementarity
    max |lambda_i c_i|, dual signs -min lambda_i.
    """
    d = grad.shape[0]
    m = cons.shape[0]
    active = tuple(int(i) for i in np.flatnonzero(cons >= -tol.active * scales)) if m else ()
    a_red = jac[list(active)].T if active else np.zeros((d, 0))
    lam_a = np.linalg.lstsq(a_red, -grad, rcond=None)[0] if active else np.zeros(0)
    if active and np.min(lam_a) < -tol.dual:
        # a degenerate active set (more active rows than free directions, e.g. a board's footprint, separation
        # and edge rows at one unit) has many multiplier vectors; KKT asks for one with lambda >= 0: the
        # non-negative least-squares one, when it fits the gradient as well
        from scipy.optimize import nnls

        lam_nn, _ = nnls(a_red, -grad, maxiter=50 * max(a_red.shape))
        if np.linalg.norm(grad + a_red @ lam_nn) <= max(np.linalg.norm(grad + a_red @ lam_a), 1e-300) + \
                tol.gradient * (1 + abs(fval)):
            lam_a = lam_nn
    lam = np.zeros(m)
    lam[list(active)] = lam_a
    resid = grad + a_red @ lam_a
    gnorm = float(np.linalg.norm(resid)) if np.all(np.isfinite(resid)) else math.inf
    gtol = stationarity_tol(fval, tol.gradient)
    viol = float(np.max(np.maximum(cons / scales, 0))) if m else 0.0
    compl = float(np.max(np.abs(lam * cons))) if m else 0.0
    dual_min = float(np.min(lam_a)) if active else 0.0
    checks = (
        Check("stationarity", gnorm, gtol, is_stationary(gnorm, fval, tol.gradient),
              "|projected gradient of the Lagrangian| on the tangent space (gauge removed)"),
        Check("primal_feasibility", viol, tol.feasibility, viol <= tol.feasibility,
              "max (c_i / scale_i)_+ (epsilon constraints: (term^2 - max^2) / max^2)"),
        Check("complementarity", compl, tol.complementarity, compl <= tol.complementarity,
              "max |lambda_i c_i|"),
        Check("dual_signs", max(-dual_min, 0.0), tol.dual, dual_min >= -tol.dual,
              "-min lambda_i over active constraints (multipliers of c <= 0 must be >= 0)"),
    )
    return KKT(active=active, multipliers=lam, active_jacobian=a_red, checks=checks)


def _near_bounds(theta: np.ndarray, lb: np.ndarray, ub: np.ndarray, tol: float):
    """Box bounds within ``tol`` of theta as rows c <= 0: (index, side) list, values c (k,), gradients (k, n)."""
    rows, vals, grads = [], [], []
    for i in np.flatnonzero(theta <= lb + tol):
        rows.append((int(i), "lower"))
        vals.append(lb[i] - theta[i])
        grads.append(-np.eye(theta.size)[i])
    for i in np.flatnonzero(theta >= ub - tol):
        rows.append((int(i), "upper"))
        vals.append(theta[i] - ub[i])
        grads.append(np.eye(theta.size)[i])
    return rows, np.array(vals, dtype=float), np.array(grads, dtype=float).reshape(len(rows), theta.size)


def piece_for_layout(problem: DesignProblem, layout: Layout) -> SubProblem:
    """The smooth piece of ``problem`` a layout belongs to (model 9: its face pattern; cube: its faces).

    Delegates to the optimiser's own mapping (the one its ``references`` use), so the verifier and the
    optimiser agree on every mount; raises ValueError (why) when the layout does not fit.
    """
    from .optimize import piece_of_layout  # the optimiser's layout -> piece mapping (all mounts)

    return piece_of_layout(problem, layout)


@functools.lru_cache(maxsize=32)
def _functions(problem: DesignProblem, piece: SubProblem) -> dict[str, Any]:
    """CasADi functions of one piece: embedding and its Jacobian, Lagrangian Hessian, information S."""
    import casadi as ca

    param, model = piece.param, piece.model
    compiled = problem.compile(piece)
    th = compiled.nlp["x"]
    x, u = param.symbolic(th)
    x = ca.SX(x)
    emb = ca.vertcat(ca.vec(x), ca.vec(u))
    lam = ca.SX.sym("lam", compiled.n_cons)
    lag = compiled.nlp["f"] + (ca.dot(lam, compiled.nlp["g"]) if compiled.n_cons else 0)
    hl, _ = ca.hessian(lag, th)
    # effective information S = J^T (I - P_Q) J, its 21 upper-triangle entries
    s, _, _, _ = kernel.effective_information(kernel.six_columns_of(x, u), kernel.nuisance_columns_of(x, u, model))
    s_up = ca.vertcat(*[s[a, b] for a in range(6) for b in range(a, 6)])
    tr = index_traces(x, u, model)
    return {
        "compiled": compiled,
        "emb": ca.Function("emb", [th], [emb, ca.jacobian(emb, th)]),
        "hess_l": ca.Function("hess_l", [th, lam], [hl]),
        "info": ca.Function("info", [th], [ca.jacobian(s_up, th)]),
        "traces": ca.Function("traces", [th], [ca.vertcat(*[tr[k] for k in ("p_gdop", "w_gdop", "gdop")])]),
    }


def tangent_basis(jm: np.ndarray, *, rtol: float = 1e-9) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """From dphi (embedding x n_params): B (n_params x d) with dphi B orthonormal, the orthonormal
    tangent images E = dphi B (embedding x d), and a gauge basis (n_params x g) spanning ker dphi.

    Singular values below rtol * max(s_max, 1) are gauge: at a normalised theta the non-gauge ones are O(1)
    (unit-vector normalisations have the tangent projector as derivative), so a piece whose map is locally
    constant (a rigid symmetric orbit, s_max ~ round-off) has d = 0 rather than a round-off direction."""
    _, s, vt = np.linalg.svd(jm, full_matrices=True)
    smax = s[0] if s.size else 0.0
    d = int(np.sum(s > rtol * max(smax, 1.0))) if smax > 0 else 0
    basis = vt[:d].T / s[:d]
    return basis, jm @ basis, vt[d:].T


def _orth(a: np.ndarray, rtol: float = 1e-8) -> np.ndarray:
    if a.size == 0:
        return a.reshape(a.shape[0], 0)
    uu, s, _ = np.linalg.svd(a, full_matrices=False)
    if not s.size or s[0] == 0:
        return uu[:, :0]
    return uu[:, : int(np.sum(s > rtol * s[0]))]


def _null(a: np.ndarray, dim: int, rtol: float = 1e-9) -> np.ndarray:
    """Orthonormal basis of the null space of a (m x dim)."""
    if a.size == 0:
        return np.eye(dim)
    _, s, vt = np.linalg.svd(a, full_matrices=True)
    smax = s[0] if s.size else 0.0
    r = int(np.sum(s > rtol * smax)) if smax > 0 else 0
    return vt[r:].T


def _vec_f(m: np.ndarray) -> np.ndarray:
    """Column-major vec (CasADi's ca.vec)."""
    return np.asarray(m, dtype=float).T.ravel()


def _generators(layout_x: np.ndarray, layout_u: np.ndarray, unit: int) -> tuple[list, list]:
    """Embedding-space vectors of whole-body rotations (3), and of rotations of the mounting points alone
    (3) followed by rotations of one unit's axes about its own point (3 per unit)."""
    gens = [np.array([[0, 0, 0], [0, 0, -1], [0, 1, 0]], float),
            np.array([[0, 0, 1], [0, 0, 0], [-1, 0, 0]], float),
            np.array([[0, -1, 0], [1, 0, 0], [0, 0, 0]], float)]
    rot = [np.concatenate([_vec_f(layout_x @ g.T), _vec_f(layout_u @ g.T)]) for g in gens]
    units = [np.concatenate([_vec_f(layout_x @ g.T), np.zeros(layout_u.size)]) for g in gens]
    n = layout_x.shape[0]
    for k in range(0, n, unit):
        for g in gens:
            du = np.zeros_like(layout_u)
            du[k: k + unit] = layout_u[k: k + unit] @ g.T
            units.append(np.concatenate([np.zeros(layout_x.size), _vec_f(du)]))
    return rot, units


def _within(cands: list[np.ndarray], emb_basis: np.ndarray, z: np.ndarray, k_basis: np.ndarray,
            tol: float) -> np.ndarray:
    """Reduced coordinates (orthonormal columns, in Z coordinates) of span(cands) ∩ tangent space ∩ span K.

    A combination of candidates may be tangent where no single one is (a dual unit's in-plane rotation
    is a combination of the three body-axis generators of its axes): the tangent part of the span is
    null((I - E E^T) C) mapped by E^T C.
    """
    cols = [v / np.linalg.norm(v) for v in cands if np.linalg.norm(v) > 0]
    if not cols:
        return np.zeros((z.shape[1], 0))
    c = _orth(np.array(cols).T)  # orthonormal basis of the candidates' span (embedding space)
    off = c - emb_basis @ (emb_basis.T @ c)
    _, s, vt = np.linalg.svd(off, full_matrices=True)
    keep = np.ones(c.shape[1], dtype=bool)
    keep[: s.size] = s <= tol
    alpha = vt[keep].T  # combinations with no component off the tangent space
    if alpha.shape[1] == 0:
        return np.zeros((z.shape[1], 0))
    tangent = z.T @ (emb_basis.T @ (c @ alpha))
    span = _orth(tangent)
    return _in_k(span, k_basis)


def _in_k(span: np.ndarray, k_basis: np.ndarray) -> np.ndarray:
    """Orthonormal basis of span ∩ span K (principal angles ~ 0)."""
    if span.shape[1] == 0 or k_basis.shape[1] == 0:
        return np.zeros((span.shape[0], 0))
    uu, s, _ = np.linalg.svd(span.T @ k_basis, full_matrices=False)
    keep = s > 1 - 1e-6
    return span @ uu[:, keep]


def verify(problem: DesignProblem, layout: Layout, *, tol: Tolerances | None = None) -> Verification:
    """KKT, second-order and global check of ``layout`` as a point of ``problem`` (module docstring).

    Parameters
    ----------
    problem : DesignProblem
    layout : Layout
        Positions [m] on the problem's sphere, sensors unit by unit as the parameterisation expects.
    tol : Tolerances, optional

    Returns
    -------
    Verification
    """
    tol = tol or Tolerances()
    status = layout.meta.get("status") if layout.meta else None
    if problem.mounting.enumerated:  # candidate sites: a discrete choice, checked against the enumeration
        return _verify_enumerated(problem, layout, status)
    try:
        piece = piece_for_layout(problem, layout)
        with np.errstate(invalid="ignore", divide="ignore"):
            theta = piece.param.from_layout(layout)
            finite = np.all(np.isfinite(theta)) and all(np.all(np.isfinite(a)) for a in piece.param.arrays(theta))
        if not finite:
            raise ValueError("the parameterisation is undefined there (an axis with no component in the "
                             "plane it must lie in, e.g. a radial axis where axes must be tangent)")
    except ValueError as exc:
        return Verification(problem=problem.name, layout=layout.name, layout_status=status, fits=False,
                            reason=f"not on the mount: {exc}", piece="none")
    fn = _functions(problem, piece)
    compiled = fn["compiled"]
    notes: list[str] = list(problem.notes)
    fval, grad = compiled.value_grad(theta)
    cons, jc = compiled.constraints(theta)
    _, jm = fn["emb"](theta)
    jm = np.asarray(jm, dtype=float)
    basis, emb_basis, gauge = tangent_basis(jm, rtol=tol.gauge)
    d = basis.shape[1]
    n_params = compiled.n_params
    gauge_grad = float(np.linalg.norm(gauge.T @ grad)) if gauge.size else 0.0
    if gauge.shape[1]:
        notes.append(f"{gauge.shape[1]} of the {n_params} parameters are gauge directions of the chart-free "
                     "parameterisation (block scalings, normal components of tangent-axis vectors, "
                     "Gram-Schmidt components): null by construction, projected out")

    # -- first order -----------------------------------------------------------------------------
    # scale of each constraint row (the optimiser's rule): max^2 for epsilon constraints, 2 d / a for a
    # separation, 1 for the isolability rows (cos^2, P_ii) and keep-out cones
    maxes = np.asarray(compiled.row_scales(), dtype=float).reshape(-1)
    # the piece's box bounds (the mount's: cube edges and corners, board edges, cylinder end rings) within
    # the activity tolerance are constraints too: lb_i - theta_i <= 0 (gradient -e_i) and theta_i - ub_i <= 0
    # (gradient +e_i), with multipliers >= 0 like every row c <= 0
    lb, ub = problem.mounting.box_bounds(piece)
    box, box_c, box_j = _near_bounds(theta, lb, ub, tol.active)
    m_rows = compiled.n_cons
    kkt = kkt_conditions(basis.T @ grad, np.concatenate([cons, box_c]), np.vstack([jc, box_j]) @ basis,
                         np.concatenate([maxes, np.ones(len(box))]), fval, tol)
    checks, a_red = kkt.checks, kkt.active_jacobian
    active = tuple(i for i in kkt.active if i < m_rows)
    lam = kkt.multipliers[:m_rows]
    active_bounds = tuple(box[i - m_rows] for i in kkt.active if i >= m_rows)
    bound_lam = tuple(float(kkt.multipliers[i]) for i in kkt.active if i >= m_rows)
    if active_bounds:
        notes.append(f"{len(active_bounds)} box bounds of the piece are active ({problem.mounting.bound_meaning}): "
                     "their multipliers enter the KKT conditions (and must be >= 0), and the Hessian is restricted "
                     "to the tangent space of the active set, which keeps those coordinates fixed")
    gnorm = checks[0].value
    feasible = checks[1].passed
    stationary = checks[0].passed and checks[3].passed and checks[2].passed

    # -- second order ----------------------------------------------------------------------------
    # bound rows are linear in theta: they add nothing to the Hessian of the Lagrangian, only to Z
    hl = np.asarray(fn["hess_l"](theta, lam), dtype=float)
    z = _null(a_red.T, d) if kkt.active else np.eye(d)
    h_red = z.T @ basis.T @ hl @ basis @ z
    h_red = (h_red + h_red.T) / 2
    try:
        eig, vec = np.linalg.eigh(h_red) if h_red.size else (np.zeros(0), np.zeros((0, 0)))
    except np.linalg.LinAlgError:  # a degenerate layout (objective not finite, H not finite): no spectrum
        eig, vec = np.full(h_red.shape[0], np.nan), np.full(h_red.shape, np.nan)
    scale = float(np.max(np.abs(eig))) if eig.size else 0.0
    ztol = max(tol.zero * scale, tol.zero_abs)
    zero = np.abs(eig) <= ztol
    k_basis = vec[:, zero]
    n_zero = int(np.sum(zero))

    pos, ax = piece.param.arrays(theta)
    x = pos / problem.size
    rot_c, unit_c = _generators(x, ax, problem.unit_size)
    rot_in = _within(rot_c, emb_basis, z, k_basis, tol.tangent)
    rot_resid = None
    tangent_rot = []
    for v in rot_c:
        c = emb_basis.T @ v
        if np.linalg.norm(v - emb_basis @ c) <= tol.tangent * np.linalg.norm(v):
            tangent_rot.append(z.T @ c)
    if tangent_rot:
        rmat = np.array(tangent_rot).T
        rot_resid = float(np.max(np.linalg.norm(h_red @ rmat, axis=0) / np.linalg.norm(rmat, axis=0)))
    point_in = _within(rot_c + unit_c[:3], emb_basis, z, k_basis, tol.tangent)
    unit_in = _within(rot_c + unit_c, emb_basis, z, k_basis, tol.tangent)
    info_j = np.asarray(fn["info"](theta), dtype=float) @ basis @ z
    only_indices = all(k in INDEX_NAMES for k, _ in problem.objective + problem.constraints) and \
        problem.isolable is None
    # directions keeping S fixed explain zero modes only when every term is a function of S alone
    info_null = _null(info_j, z.shape[1], rtol=1e-7) if only_indices else np.zeros((z.shape[1], 0))
    both = _orth(np.concatenate([unit_in, info_null], axis=1)) if unit_in.size or info_null.size else unit_in
    all_in = _in_k(both, k_basis)
    n_rot, n_pt, n_unit, n_all = rot_in.shape[1], point_in.shape[1], unit_in.shape[1], all_in.shape[1]
    expl = {"rotations": n_rot, "point_rotations": n_pt - n_rot, "unit_axes": n_unit - n_pt,
            "information": n_all - n_unit, "unexplained": n_zero - n_all}

    # higher-order probe along the unexplained zero modes
    probes: list[float] = []
    if expl["unexplained"] > 0:
        rest = k_basis - all_in @ (all_in.T @ k_basis) if n_all else k_basis
        for zz in _orth(rest).T:
            for sgn in (1.0, -1.0):
                th2 = piece.param.normalise(theta + sgn * tol.probe_step * basis @ (z @ zz))
                probes.append(compiled.value(th2) - fval)

    # -- reported values and classification --------------------------------------------------------
    lay_th = piece.param.layout(theta)
    rep = evaluate_model(lay_th, problem.model)
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    ind.update(problem.term_values(lay_th))
    value = problem.value_of(ind)
    bound = problem.bound()
    bound = bound if math.isfinite(bound) else None  # nan: a term without a closed-form bound
    gap = None if bound is None or not math.isfinite(value) else value - bound
    neg = bool(eig.size and eig[0] < -ztol)
    probe_neg = bool(probes and min(probes) < -1e-12 * max(1.0, abs(fval)))
    if not feasible:
        cls = "infeasible"
    elif not stationary:
        cls = "not_stationary"
    elif neg or probe_neg:
        cls = "saddle"
    elif expl["unexplained"] > 0 or (expl["information"] > 0 and not (gap is not None
                                                                      and gap <= problem.certify_tol)):
        cls = "degenerate_minimum"  # information modes explain a family only where the bound is reached
    else:
        cls = "strict_local_minimum"
    certified = bool(stationary and feasible and gap is not None and gap <= problem.certify_tol)
    if expl["information"] and not certified:
        notes.append("information-preserving zero modes (dS v = 0) at a point that is not certified global: "
                     "flat to second order, a family of equal-index layouts only to first order in S, so the "
                     "point is classified degenerate_minimum")
    if probe_neg and not neg:
        notes.append("positive semidefinite but the objective decreases along an unexplained zero mode "
                     f"(step {tol.probe_step:g}): a saddle of higher order")
    return Verification(
        problem=problem.name, layout=layout.name, layout_status=status, fits=True, reason="", piece=piece.label,
        n_params=n_params, gauge_dim=int(gauge.shape[1]), tangent_dim=d, objective=value, traces_objective=fval,
        indices=ind, gradient_norm=gnorm, gauge_gradient_norm=gauge_grad,
        multipliers=tuple(float(v) for v in lam), active=active, active_bounds=active_bounds,
        bound_multipliers=bound_lam, checks=checks, stationary=stationary,
        feasible=feasible, hessian_eigenvalues=tuple(float(v) for v in eig), zero_tol=ztol, zero_modes=n_zero,
        zero_mode_explanation=expl, rotation_residual=rot_resid, probes=tuple(probes), classification=cls,
        bound=bound, gap=gap, certified_global=certified, notes=tuple(notes),
    )


def _verify_enumerated(problem: DesignProblem, layout: Layout, status: str | None) -> Verification:
    """A layout on candidate sites: which selection it is, its value, and the exact optimum over the site list.

    There is no tangent space: the check is the enumeration itself (every selection of distinct sites with
    one allowed axis set each, :func:`layout_opt.geometry.sites.enumerate_sites`). ``enumerated_optimum``
    when the layout's value equals the optimum (``stationary`` then says the same), ``not_optimal_selection``
    otherwise, ``infeasible`` when it breaks min_separation or a keep-out cone; certified global against the
    closed-form bound by the same rule as :func:`layout_opt.optimize.optimize`.
    """
    from .geometry.constraints import constraint_report
    from .geometry.sites import optimal_sites

    mount = problem.mounting
    try:
        sel = mount.selection_of_layout(problem, layout)
    except ValueError as exc:
        return Verification(problem=problem.name, layout=layout.name, layout_status=status, fits=False,
                            reason=f"not on the mount: {exc}", piece="none")
    site, _, _ = problem.sites.candidates()
    label = "sites " + " ".join(str(int(site[c])) for c in sel)
    lay = layout.replace(size=problem.size)
    rep = evaluate_model(lay, problem.model)
    ind = {"p_gdop": rep.indices.p_gdop, "w_gdop": rep.indices.w_gdop, "gdop": rep.indices.gdop}
    value = problem.value_of(ind)
    # the exact optimum over the site list: enumeration, or past its limit the branch and bound (which proves it)
    best = optimal_sites(problem.sites, problem.n, problem.units, problem.size, problem.model, problem.objective,
                         min_separation=problem.min_separation, keep_out=problem.keep_out, name=problem.name)
    if best is None:
        best_value = math.inf
    else:
        rb = evaluate_model(best.layout, problem.model).indices
        best_value = problem.value_of({"p_gdop": rb.p_gdop, "w_gdop": rb.w_gdop, "gdop": rb.gdop})
    cons = problem.mount_constraints
    report = constraint_report(cons, lay.positions) if cons.active else {}
    viol = max([report.get("min_separation", {}).get("violation", 0.0)]
               + [c["violation_deg"] for c in report.get("keep_out", [])])
    exact = problem.model not in ("9", "11") or rep.valid
    feasible = viol <= 1e-12 and exact
    excess = value - best_value
    etol = 1e-9 * max(1.0, abs(best_value))
    # a branch and bound stopped at its node limit proves nothing beyond its bound: then optimal only at the bound
    proven = best is not None and best.proof != "bound"
    optimal = bool(feasible and math.isfinite(value) and excess <= etol and proven)
    how = ("no finite selection" if best is None else f"{best.evaluated} selections enumerated" if best.proof ==
           "enumeration" else f"{best.proof}, {best.nodes} relaxations, {best.evaluated} selections evaluated")
    checks = (
        Check("enumeration", float(excess), etol, optimal,
              f"objective minus the exact optimum over the site list ({how})"),
        Check("primal_feasibility", float(viol), 1e-12, viol <= 1e-12,
              "min_separation [m] and keep-out [deg] violations of the selection"),
    )
    bound = problem.bound()
    bound = bound if math.isfinite(bound) else None
    gap = None if bound is None or not math.isfinite(value) else value - bound
    cls = "infeasible" if not feasible else "enumerated_optimum" if optimal else "not_optimal_selection"
    notes = list(problem.notes)
    if not exact:
        notes.append(f"the selection is not model-{problem.model} exact: {rep.reason}")
    return Verification(
        problem=problem.name, layout=layout.name, layout_status=status, fits=True, reason="", piece=label,
        objective=value, traces_objective=math.nan, indices=ind, gradient_norm=math.nan, checks=checks,
        stationary=optimal, feasible=feasible, classification=cls, bound=bound, gap=gap,
        certified_global=bool(optimal and gap is not None and gap <= problem.certify_tol), notes=tuple(notes),
    )


def verification_dict(v: Verification, *, digits: int | None = None) -> dict[str, Any]:
    """The ``verify --json`` object. ``digits`` rounds floats (for committed tables)."""

    def r(x):
        if x is None or digits is None or not isinstance(x, float) or not math.isfinite(x):
            return x
        return float(f"{x:.{digits}g}")

    out: dict[str, Any] = {
        "problem": v.problem, "layout": v.layout, "layout_status": v.layout_status, "fits": v.fits,
        "reason": v.reason, "piece": v.piece,
    }
    if not v.fits:
        out.update(stationary=False, gradient_norm=None, hessian_eigenvalues=[], zero_modes=None,
                   classification=v.classification, bound=None, certified_global=False)
        return out
    out.update({
        "objective": r(v.objective), "traces_objective": r(v.traces_objective),
        "indices": {k: r(x) for k, x in v.indices.items()},
        "stationary": v.stationary, "feasible": v.feasible,
        "gradient_norm": r(v.gradient_norm), "gauge_gradient_norm": r(v.gauge_gradient_norm),
        "checks": {c.name: {"value": r(c.value), "tol": c.tol, "passed": c.passed, "detail": c.detail}
                   for c in v.checks},
        "multipliers": [r(x) for x in v.multipliers], "active_constraints": list(v.active),
        **({"active_bounds": [{"param": i, "side": side, "multiplier": r(lam)}
                              for (i, side), lam in zip(v.active_bounds, v.bound_multipliers, strict=True)]}
           if v.active_bounds else {}),
        "n_params": v.n_params, "gauge_dim": v.gauge_dim, "tangent_dim": v.tangent_dim,
        "hessian_eigenvalues": [r(x) for x in v.hessian_eigenvalues], "zero_tol": r(v.zero_tol),
        "zero_modes": v.zero_modes, "zero_mode_explanation": dict(v.zero_mode_explanation),
        "rotation_residual": r(v.rotation_residual), "probes": [r(x) for x in v.probes],
        "classification": v.classification, "bound": r(v.bound), "gap": r(v.gap),
        "certified_global": v.certified_global, "notes": list(v.notes),
    })
    return out


# ----------------------------------------------------------------------------------------------------
# The convex relaxation as a certificate and as a source of starts
# ----------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RelaxationCertificate:
    """What the A-optimal relaxation (:func:`layout_opt.relax.relax`) certifies on a candidate set.

    ``bound_gdop`` is a lower bound on the effective GDOP of **every selection of ``n_units`` units
    from these ``m`` candidates** (weights relaxed to [0, 1]); it says nothing about layouts off the
    candidate set. ``selection_gdop`` is the rounded and swap-polished selection; where
    ``gap`` = selection - bound is ~0 that selection is a certified optimum *among the candidates*.
    ``closed_form`` is the trace bound for the mount's largest radius (valid for all layouts, often
    not attainable there); ``relaxation_tighter`` says whether the relaxation improves on it.
    """

    label: str
    description: str
    model: str
    n_units: int
    unit_size: int
    m: int
    status: str
    bound_gdop: float | None
    selection_gdop: float
    gap: float | None
    closed_form: float
    closed_form_note: str
    relaxation_tighter: bool
    time_s: float
    selection_layout: Layout | None = None

    def statement(self) -> str:
        if self.bound_gdop is None:
            return f"relaxation status {self.status}: no bound"
        s = (f"no selection of {self.n_units} of these {self.m} candidate units has model-{self.model} GDOP below "
             f"{self.bound_gdop:.6f}; the rounded+polished selection has {self.selection_gdop:.6f} "
             f"(gap {self.gap:.3g})")
        if self.relaxation_tighter:
            s += f"; tighter than the closed-form {self.closed_form:.6f} ({self.closed_form_note})"
        else:
            s += f"; no tighter than the closed-form {self.closed_form:.6f} ({self.closed_form_note})"
        return s


def relaxation_certificate(candidates, n_units: int, *, model: str, closed_form: float, closed_form_note: str,
                           label: str, tol: float = 1e-6) -> RelaxationCertificate:
    """Solve the A-optimal relaxation on ``candidates`` and state what it certifies (see the class)."""
    from .relax import relax

    r = relax(candidates, n_units, model=model, criterion="A")
    tighter = bool(r.bound_gdop is not None and r.bound_gdop > closed_form * (1 + tol))
    lay = candidates.layout(r.selection, name=label) if math.isfinite(r.polished_gdop) else None
    return RelaxationCertificate(
        label=label, description=candidates.description, model=str(model), n_units=n_units, unit_size=candidates.k,
        m=candidates.m, status=r.status, bound_gdop=r.bound_gdop, selection_gdop=r.polished_gdop, gap=r.gap,
        closed_form=closed_form, closed_form_note=closed_form_note, relaxation_tighter=tighter, time_s=r.time_s,
        selection_layout=lay,
    )


@dataclass(frozen=True)
class StartsStudy:
    """Multi-start success with random starts vs starts drawn around the relaxation's selection.

    Each relaxation start is the rounded selection's theta plus ``sigma`` times a standard normal
    draw (start 0 unperturbed), normalised; random starts are uniform on the manifold, as in
    :func:`layout_opt.optimize.optimize`. Both use the same solver and options. A start succeeds
    when its end value is within ``tol`` of the best value seen by either group.
    """

    problem: str
    solver: str
    starts: int
    sigma: float
    seed: int
    best: float
    tol: float
    random_values: tuple[float, ...]
    random_status: tuple[str, ...]
    relax_values: tuple[float, ...]
    relax_status: tuple[str, ...]
    relaxation_gdop: float
    relaxation_bound: float | None
    time_random_s: float
    time_relax_s: float

    @property
    def random_successes(self) -> int:
        return sum(1 for v in self.random_values if v - self.best <= self.tol)

    @property
    def relax_successes(self) -> int:
        return sum(1 for v in self.relax_values if v - self.best <= self.tol)


def relaxation_starts_study(problem: DesignProblem, candidates, *, starts: int = 12, sigma: float = 0.05,
                            seed: int = 0, solver: str = "ipopt", tol: float = 1e-6) -> StartsStudy:
    """Compare random starts with relaxation-seeded starts on a one-piece (sphere) problem."""
    from .optimize import check_options, get_solver, is_feasible
    from .optimize.multistart import piece_point, start_seeds
    from .relax import relax

    pieces = problem.subproblems()
    if len(pieces) != 1:
        raise ValueError("the starts study needs a one-piece problem (not model 9's face patterns)")
    piece = pieces[0]
    compiled = problem.compile(piece)
    lb, ub = piece.param.bounds()
    opts = check_options(solver, {}, n_constraints=problem.n_constraint_rows)
    info = get_solver(solver)
    unit = problem.unit_size
    r = relax(candidates, problem.n // unit, model=problem.compiled_model, criterion="A")
    theta0 = piece.param.from_layout(candidates.layout(r.selection))
    seeds = start_seeds(seed, starts)

    def run(x0, s):
        res = info.solve(compiled, x0, lb, ub, options=opts, seed=s)  # the registry's door: clipped, polished
        pt = piece_point(problem, piece, np.asarray(res.x))
        ok = is_feasible(compiled, pt["theta"]) and math.isfinite(pt["objective"])
        return (pt["objective"] if ok else math.inf), res.status

    t0 = time.perf_counter()
    rand = [run(piece.param.random(np.random.default_rng(s)), s) for s in seeds]
    t1 = time.perf_counter()
    rng = np.random.default_rng(seed)
    rel = []
    for k, s in enumerate(seeds):
        x0 = theta0 if k == 0 else piece.param.normalise(theta0 + sigma * rng.standard_normal(theta0.size))
        rel.append(run(x0, s))
    t2 = time.perf_counter()
    best = min(v for v, _ in rand + rel)
    return StartsStudy(
        problem=problem.name, solver=solver, starts=starts, sigma=sigma, seed=seed, best=best, tol=tol,
        random_values=tuple(v for v, _ in rand), random_status=tuple(s for _, s in rand),
        relax_values=tuple(v for v, _ in rel), relax_status=tuple(s for _, s in rel),
        relaxation_gdop=r.polished_gdop, relaxation_bound=r.bound_gdop, time_random_s=t1 - t0, time_relax_s=t2 - t1,
    )


def relaxation_cases(size: float = 0.035) -> list[dict[str, Any]]:
    """The candidate sets where the closed-form bound is not tight or the mount is not a sphere.

    Each entry: label, candidates, n_units, model, closed-form bound and its note, and (model 9) the
    DesignProblem whose exact face-pattern enumeration gives the true optimum for comparison.
    """
    from .model import lower_bounds
    from .relax import Candidates, cube_candidates, sphere_candidates

    g = np.linspace(-1.0, 1.0, 7)
    board = np.array([[x, y, 0.0] for x in g for y in g]) * size
    triads = np.repeat(np.eye(3)[None], len(board), axis=0)
    i = np.arange(60) + 0.5
    z = 1 - 2 * i / 60
    phi = math.pi * (1 + math.sqrt(5)) * i
    fib = np.stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z], axis=1)
    faces = np.vstack([np.eye(3), -np.eye(3)])
    m9 = sphere_candidates(20, size, units="dual", angles=4, extra_points=faces).exact_for("9")
    return [
        {"label": "cube-single-12", "candidates": cube_candidates(5, size), "n_units": 12, "model": "6",
         "closed_form": lower_bounds(12, radius_ratio=math.sqrt(3)).gdop,
         "note": "trace bound with |r| <= sqrt(3) a (cube of half-side a)"},
        {"label": "board-triads-12",
         "candidates": Candidates(board, triads, size, "planar board -a <= x, y <= a, z = 0 (7 x 7 grid), "
                                                       "body-aligned triads"),
         "n_units": 4, "model": "6", "closed_form": lower_bounds(12, radius_ratio=math.sqrt(2), units="triaxial").gdop,
         "note": "triad trace bound with |r| <= sqrt(2) a (board corners)"},
        {"label": "sphere-triads-15",
         "candidates": Candidates(fib * size, np.repeat(np.eye(3)[None], 60, axis=0), size,
                                  "60 Fibonacci points on the sphere of radius a, body-aligned triads"),
         "n_units": 5, "model": "6", "closed_form": lower_bounds(15, units="triaxial").gdop,
         "note": "triad trace bound sqrt(22.5/N), not attained by 5 triads (optimiser: 1.226687)"},
        {"label": "model9-dual-10", "candidates": m9, "n_units": 5, "model": "9",
         "closed_form": lower_bounds(10).gdop, "note": "sqrt(18/N), 6-column",
         "problem": DesignProblem(name="model9-dual-10", n=10, size=size, units="dual", axes="tangent", model="9")},
        {"label": "model9-dual-12", "candidates": m9, "n_units": 6, "model": "9",
         "closed_form": lower_bounds(12).gdop, "note": "sqrt(18/N), 6-column (attained: the paper's layout)",
         "problem": DesignProblem(name="model9-dual-12", n=12, size=size, units="dual", axes="tangent", model="9")},
    ]
