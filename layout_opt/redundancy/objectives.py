"""CasADi fault-tolerance objectives for the optimiser: the worst single-failure GDOP and the
isolability of single faults (squared cosines between parity vectors).

Pure symbolics (casadi, imported inside the builders); no I/O. The numpy counterparts are
:func:`layout_opt.redundancy.single_failure_gdop` and :func:`layout_opt.redundancy.parity_analysis`.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..model import kernel
from .parity import _spec

__all__ = ["pair_indices", "worst_single_failure_gdop_function", "isolability_function"]


def pair_indices(n: int) -> np.ndarray:
    """The (i, j), i < j, pairs in the order of :func:`isolability_function`'s output, shape (n(n-1)/2, 2)."""
    return np.array(list(itertools.combinations(range(n), 2)), dtype=int).reshape(-1, 2)


def _symbolic_h(ca, r, u, a, model: str):
    """Scaled observation matrix H (N x m) of ``model`` in CasADi SX (axes normalised here): the kernel's
    columns [U, (r x U) / a, Q(r, U) / a] (:mod:`layout_opt.model.kernel`)."""
    un = kernel.unit_rows(u)
    q = kernel.nuisance_columns_of(r, un, model)
    cols = [un, kernel.lever_columns(r, un) / a] + ([q / a] if q is not None else [])
    return ca.horzcat(*cols)


def _symbolic_inputs(ca, n: int, model: str, beta: float, purpose: str):
    """Checked (spec, r, u, a, H) symbols shared by the CasADi fault-tolerance functions (H scaled by 1/a)."""
    spec = _spec(model)
    if n <= spec.n_unknowns:
        raise ValueError(f"model {spec.name} needs N > {spec.n_unknowns} sensors for {purpose}, got N = {n}")
    if not beta > 0:
        raise ValueError(f"beta must be positive, got {beta}")
    r = ca.SX.sym("positions", n, 3)
    u = ca.SX.sym("axes", n, 3)
    a = ca.SX.sym("size")
    return spec, r, u, a, _symbolic_h(ca, r, u, a, spec.name)


def worst_single_failure_gdop_function(n: int, model: str, *, beta: float = 20.0):
    """CasADi Function of the GDOP after each single sensor failure and a smooth worst case.

    Sherman-Morrison on M = H^T H (H scaled, full column rank assumed): removing row h_i gives

        GDOP_(-i)^2 = tr[(M - h_i h_i^T)^-1]_ff,aa = GDOP^2 + |g_i|^2 / (1 - L_ii),
        g_i = (M^-1 h_i)[:6],   L_ii = h_i^T M^-1 h_i = 1 - P_ii,

    the (f, alpha) block of the inverse, i.e. the effective GDOP of the reduced layout (nuisance
    projected out). It is infinite where sensor i is indispensable (P_ii = 0; floored here at 1e-12, so
    the value is huge but finite). The smooth surrogate
    of max_i g_i (g_i = GDOP_(-i)^2) is the shifted log-sum-exp

        S = c + (1/beta) log sum_i exp(beta (g_i - c)),   c = max_i g_i,
        max_i g_i <= S <= max_i g_i + log(N) / beta,

    whose derivative does not depend on c (softmax weights). Requires H of full column rank: for
    models 11/12 on layouts whose squared-rate columns vanish identically, use model 9.

    Parameters
    ----------
    n : int
        Number of sensors N (> number of unknowns).
    model : {"6", "9", "11", "12"}
    beta : float
        Sharpness of the surrogate (> 0), in 1 / GDOP^2 units.

    Returns
    -------
    casadi.Function
        ``worst_single_failure_gdop(positions[N x 3] m, axes[N x 3], size m) ->
        (worst_gdop2_lse, worst_gdop2, gdop2_without[N x 1])``.
    """
    import casadi as ca

    spec, r, u, a, h = _symbolic_inputs(ca, n, model, beta, "single-failure tolerance")
    minv_ht = ca.solve(h.T @ h, h.T)  # M^-1 H^T, (m x N)
    # (M^-1)_kk = sum_n (M^-1 H^T)_kn^2, since M^-1 H^T H M^-1 = M^-1; GDOP^2 = sum over k < 6.
    gdop2 = ca.sum1(ca.sum2(minv_ht[:6, :] ** 2))
    lev = ca.sum1(h.T * minv_ht).T  # L_ii = h_i^T M^-1 h_i, (N x 1)
    g6 = minv_ht[:6, :]  # column i = (M^-1 h_i)[:6]
    # 1 - L_ii = P_ii >= 0 in exact arithmetic; floored at 1e-12 so that an indispensable sensor gives a
    # huge finite value (~1e12 x |g_i|^2) instead of a rounding-signed infinity.
    without = gdop2 + ca.sum1(g6**2).T / ca.fmax(1 - lev, 1e-12)
    c = ca.mmax(without)
    lse = c + ca.log(ca.sum1(ca.exp(beta * (without - c)))) / beta
    return ca.Function(
        "worst_single_failure_gdop", [r, u, a], [lse, c, without],
        ["positions", "axes", "size"], ["worst_gdop2_lse", "worst_gdop2", "gdop2_without"],
    )


def isolability_function(n: int, model: str, *, beta: float = 50.0):
    """CasADi Function of the squared cosines between the parity vectors of all sensor pairs.

    P = I - H (H^T H)^-1 H^T (H scaled, full column rank assumed), and for i < j in the order of
    :func:`pair_indices`

        c_ij = P_ij^2 / (P_ii P_jj) = cos^2(theta_ij),

    smooth wherever every P_ii > 0. "Every single fault isolable with margin theta_min" is the set of
    constraints c_ij <= cos^2(theta_min) together with P_ii >= delta (detectability), both outputs;
    or, as one constraint, the shifted log-sum-exp of the c_ij (c = max c_ij,
    S = c + log(sum exp(beta (c_ij - c))) / beta, max <= S <= max + log(N(N-1)/2) / beta) <= cos^2(theta_min).

    Parameters
    ----------
    n : int
        Number of sensors N (> number of unknowns of ``model``).
    model : {"6", "9", "11", "12"}
    beta : float
        Sharpness of the log-sum-exp (> 0).

    Returns
    -------
    casadi.Function
        ``isolability(positions[N x 3] m, axes[N x 3], size m) -> (cos2[N(N-1)/2 x 1], p_diag[N x 1],
        cos2_lse, cos2_max)``.
    """
    import casadi as ca

    spec, r, u, a, h = _symbolic_inputs(ca, n, model, beta, "a parity space")
    p = ca.SX.eye(n) - h @ ca.solve(h.T @ h, h.T)
    pairs = pair_indices(n)
    pd = ca.diag(p)
    cos2 = ca.vertcat(*[p[i, j] ** 2 / (pd[i] * pd[j]) for i, j in pairs])
    c = ca.mmax(cos2)
    lse = c + ca.log(ca.sum1(ca.exp(beta * (cos2 - c)))) / beta
    return ca.Function("isolability", [r, u, a], [cos2, pd, lse, c], ["positions", "axes", "size"],
                       ["cos2", "p_diag", "cos2_lse", "cos2_max"])

