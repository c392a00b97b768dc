"""First-order (analytic) installation-error figures and a rigorous bound on their remainder (pure numpy).

dA_i = du_i . s_i + u_i^T G dr_i + k_i (u_i . s_i) + b_i + O(2), du_i = alpha t1 + beta t2, so with
per-angle variance v_t, per-component position variance v_r (uniform on +-d: d^2/3; normal: d^2)::

    E[dA_i^2] = v_t |s_i - (u_i.s_i) u_i|^2 + v_r |G^T u_i|^2 + v_k (u_i.s_i)^2 + v_b
    E|e_f|^2  = |b_f|^2 + sum_i |D_f[:, i]|^2 E[dA_i^2]      (likewise for alpha)

where b = D6 (A_nom - k) - x is the misspecification bias of the model (zero for a valid model),
averaged over the motion states (docs/math.md, verified in tests against Monte-Carlo).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout, specific_force_field
from ..model.motion import MotionStates
from .error_model import ErrorModel
from .readings import _decoder6, _known_rate_terms, nominal_readings

__all__ = ["FirstOrderResult", "first_order", "first_order_remainder_bound"]


@dataclass(frozen=True)
class FirstOrderResult:
    """First-order expected squared errors, means over states.

    Attributes
    ----------
    mse_linear, mse_angular : float
        E|e_f|^2 [m^2/s^4], E|e_alpha|^2 [rad^2/s^4].
    component_mse : tuple of 6 float
        E[e_j^2] per unknown.
    reading_variance : ndarray, shape (N,)
        mean over states of E[dA_i^2] [m^2/s^4] (per-accelerometer output error variance).
    bias_mse_linear, bias_mse_angular : float
        The misspecification part |b|^2 (zero for a valid model).
    """

    model: str
    mse_linear: float
    mse_angular: float
    component_mse: tuple[float, ...]
    reading_variance: np.ndarray
    bias_mse_linear: float
    bias_mse_angular: float

    @property
    def rms_linear(self) -> float:
        return math.sqrt(self.mse_linear)

    @property
    def rms_angular(self) -> float:
        return math.sqrt(self.mse_angular)


def _reading_variance(layout: Layout, errors: ErrorModel, states: MotionStates) -> np.ndarray:
    """E[dA_i^2] per state, shape (S, N): v_t |s - (u.s) u|^2 + v_r |G^T u|^2 + v_k (u.s)^2 + v_b."""
    v_r, v_t, v_k, v_b = errors.variances()
    u = layout.axes
    out = np.empty((states.n, layout.n))
    g = states.rate_matrices()
    for s in range(states.n):
        field = specific_force_field(layout.positions, states.specific_force[s],
                                     states.angular_acceleration[s], states.angular_velocity[s])
        us = np.einsum("ij,ij->i", u, field)
        perp2 = np.einsum("ij,ij->i", field, field) - us**2
        gtu = u @ g[s]  # rows (G^T u_i)^T
        out[s] = v_t * perp2 + v_r * np.einsum("ij,ij->i", gtu, gtu) + v_k * us**2 + v_b
    return out


def first_order(layout: Layout, model: str, errors: ErrorModel, states: MotionStates) -> FirstOrderResult:
    """First-order expected squared estimate errors (module docstring), averaged over ``states``.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
        The decoding model whose least-squares decoder estimates (f, alpha).
    errors : ErrorModel
        The installation errors: axis misalignment [rad], position error [m], scale factor [1], bias
        [m/s^2], each with its distribution.
    states : MotionStates
        S motion states: specific force (S, 3) [m/s^2], angular rate (S, 3) [rad/s], angular
        acceleration (S, 3) [rad/s^2].

    Returns
    -------
    FirstOrderResult
        ``mse_linear`` E|e_f|^2 [m^2/s^4] and ``mse_angular`` E|e_alpha|^2 [rad^2/s^4] to first order in
        the errors, means over the S states; per-component errors, the reading variances (N,) [m^2/s^4]
        and the misspecification (bias) parts.
    """
    d6 = _decoder6(layout, model)
    w = _reading_variance(layout, errors, states)  # (S, N)
    comp = (w @ (d6**2).T).mean(axis=0)  # sum_i D_ji^2 E[dA_i^2], mean over states
    a0 = nominal_readings(layout, states) - _known_rate_terms(layout, model, states)
    b = a0 @ d6.T - states.truth()  # (S, 6) misspecification bias
    b2 = (b**2).mean(axis=0)
    comp = comp + b2
    return FirstOrderResult(
        model=str(model),
        mse_linear=float(comp[:3].sum()),
        mse_angular=float(comp[3:].sum()),
        component_mse=tuple(float(x) for x in comp),
        reading_variance=w.mean(axis=0),
        bias_mse_linear=float(b2[:3].sum()),
        bias_mse_angular=float(b2[3:].sum()),
    )


def _norm_moments(distribution: str, dim: int, jmax: int) -> np.ndarray:
    """E[|x|^j], j = 0..jmax, for x in R^dim with i.i.d. unit components (uniform on [-1, 1] or N(0, 1)).

    Normal: |x| is chi with ``dim`` degrees of freedom, E|x|^j = 2^(j/2) Gamma((dim + j)/2) / Gamma(dim/2).
    Uniform: tensor Gauss-Legendre quadrature (48 nodes per axis; relative error < 1e-6 for odd j,
    where |x|^j is not smooth at 0), inflated by 1e-5 so that the bound stays a bound.
    """
    j = np.arange(jmax + 1)
    if distribution == "normal":
        return np.array([2 ** (k / 2) * math.gamma((dim + k) / 2) / math.gamma(dim / 2) for k in j])
    x, w = np.polynomial.legendre.leggauss(48)
    grids = np.meshgrid(*([x] * dim), indexing="ij")
    wts = np.prod(np.meshgrid(*([w / 2] * dim), indexing="ij"), axis=0)
    r = np.sqrt(sum(g**2 for g in grids))
    return np.array([float(np.sum(wts * r**k)) for k in j]) * (1 + 1e-5)


def first_order_remainder_bound(layout: Layout, model: str, errors: ErrorModel,
                                states: MotionStates) -> tuple[float, float]:
    """Rigorous bound on |exact E|e|^2 - first order| for the linear and angular outputs.

    Exact reading error dA = dX + k X_nominal-plus-dX + b with dX = u~.s(r~) - u.s(r); first order
    dA1 = v.s + u^T G dr + k u.s + b. With c = cos theta, s = sin(theta)/theta, |v| = theta and the
    pointwise inequalities |c - 1| <= theta^2/2, |s - 1| <= theta^2/6, |c|, |s| <= 1, |v.s| <= theta |s_perp|::

        |dA - dA1| <= rho = t^2/2 |u.s| + t^3/6 |s_perp| + t^2/2 |G^T u| p + t ||G|| p
                            + |k| (t^2/2 |u.s| + t |s_perp| + |G^T u| p + t ||G|| p)

    (t = theta, p = |dr|, random). The remainders e_i = dA_i - dA1_i are independent across sensors,
    so for the estimate error y = b + D dA1 + D e (D the output's rows, M = D^T D)::

        E|D e|^2 <= R = sum_i M_ii E[rho_i^2] + sum_{i != j} |M_ij| E[rho_i] E[rho_j]
        |E|y|^2 - FO| <= 2 sqrt(FO R) + R          (Cauchy-Schwarz)

    per state, averaged over the states. E[rho], E[rho^2] follow from the moments of theta, |dr|, |k|
    (:func:`_norm_moments`), so the bound holds for both distributions.
    """
    d6 = _decoder6(layout, model)
    dt, dp, dk = errors.axis, errors.position, errors.scale_factor
    mt = _norm_moments(errors.distribution, 2, 6) * dt ** np.arange(7)  # E[theta^j]
    mp = _norm_moments(errors.distribution, 3, 2) * dp ** np.arange(3)  # E[|dr|^j]
    mk = _norm_moments(errors.distribution, 1, 2) * dk ** np.arange(3)  # E[|k|^j]
    g = states.rate_matrices()
    u = layout.axes
    w_all = _reading_variance(layout, errors, states)
    a0 = nominal_readings(layout, states) - _known_rate_terms(layout, model, states)
    b = a0 @ d6.T - states.truth()
    out = np.zeros(2)
    for s in range(states.n):
        field = specific_force_field(layout.positions, states.specific_force[s],
                                     states.angular_acceleration[s], states.angular_velocity[s])
        us = np.abs(np.einsum("ij,ij->i", u, field))
        sperp = np.sqrt(np.maximum(np.einsum("ij,ij->i", field, field) - us**2, 0.0))
        gtu = np.linalg.norm(u @ g[s], axis=1)
        gn = float(np.linalg.norm(g[s], 2))
        # rho_i = sum_m coef_m(i) theta^a p^b |k|^c
        terms = [(us / 2, (2, 0, 0)), (sperp / 6, (3, 0, 0)), (gtu / 2, (2, 1, 0)), (np.full(layout.n, gn), (1, 1, 0)),
                 (us / 2, (2, 0, 1)), (sperp, (1, 0, 1)), (gtu, (0, 1, 1)), (np.full(layout.n, gn), (1, 1, 1))]
        m1 = sum(c * mt[a] * mp[bb] * mk[cc] for c, (a, bb, cc) in terms)
        m2 = sum(c1 * c2 * mt[a1 + a2] * mp[b1 + b2] * mk[k1 + k2]
                 for c1, (a1, b1, k1) in terms for c2, (a2, b2, k2) in terms)
        for j, rows in enumerate((slice(0, 3), slice(3, 6))):
            dm = d6[rows]
            mm = dm.T @ dm
            off = np.abs(mm - np.diag(np.diag(mm)))
            rr = float(np.diag(mm) @ m2 + m1 @ off @ m1)
            fo = float(np.sum((dm**2) @ w_all[s]) + np.sum(b[s, rows] ** 2))
            out[j] += 2 * math.sqrt(fo * rr) + rr
    out /= states.n
    return float(out[0]), float(out[1])
