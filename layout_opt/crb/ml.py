"""Maximum-likelihood estimation of (f, alpha, omega) by Gauss-Newton, and a seeded Monte-Carlo of it.

The ML estimate under white Gaussian noise minimises the whitened least-squares cost

    c(theta) = 1/2 sum_k sum_i (y_ik - u_i.f - (r_i x u_i).alpha - h_i(omega_k))^2 / sigma_i^2,

with omega_k = omega0 + alpha t_k (a single sample is the window K = 1, t_0 = 0). Gauss-Newton with a
Levenberg-Marquardt safeguard: the step solves (H + lambda diag H) delta = Phi_w^T res with H = Phi_w^T Phi_w
the Fisher information of :mod:`layout_opt.crb.fisher` (same rows), lambda shrinks after a decrease and
grows otherwise. All trials and starts are iterated together as one numpy batch.

Starts. The readings are linear in (f, alpha, m) with m the six rate products (model 12): the min-norm
least-squares fit of each sample gives f, alpha and P = [[m_xx, m_xy, m_xz], ...] ~ omega omega^T, up to
a multiple of I where the layout does not separate the squares (u.r = 0). Its top eigenpair gives
omega ~ +- sqrt(l1 - (l2 + l3) / 2) v1 (the eigenvalue gap is shift-invariant). From this and from the
three body axes at the same magnitude the estimator starts; for a window it also starts from the
sign-flipped rate history (omega0 from -omega_k - alpha t_k), the other sign branch. One sample cannot tell
+omega from -omega (h is even): the two branches have equal cost and mirrored Gauss-Newton iterates, so
only one of each pair is run and the sign of a single-sample estimate is arbitrary.

Monte-Carlo: readings from the direct oracle :func:`layout_opt.model.specific_force_field` plus seeded
noise; per group (f, alpha, omega at the window end) the mean-square error over the trials, its ratio to
tr CRB, and the bias. Where the sign is not identifiable the omega error is taken modulo sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..model import Layout, rate_coefficients, specific_force_field
from ..model.indices import G0
from .bound import DEFAULT_SIGMA, Window, crb, noise_vector
from .fisher import PARAMETERS, WINDOW_PARAMETERS, rate_readings, static_columns, window_rows

__all__ = ["MLEstimate", "MonteCarloResult", "ml_estimate", "simulate_readings", "monte_carlo"]

GROUP_NAMES = ("f", "alpha", "omega")


@dataclass(frozen=True)
class MLEstimate:
    """One ML estimate.

    Attributes
    ----------
    parameters : tuple of str
    theta : ndarray (9,)
        (f [m/s^2], alpha [rad/s^2], omega or omega0 [rad/s]).
    omega_end : ndarray (3,)
        omega at the last sample.
    cost : float
        Whitened half sum of squared residuals at the estimate.
    converged : bool
    iterations : int
    start : int
        Index of the start that gave the lowest cost.
    """

    parameters: tuple[str, ...]
    theta: np.ndarray
    omega_end: np.ndarray
    cost: float
    converged: bool
    iterations: int
    start: int

    @property
    def f(self) -> np.ndarray:
        return self.theta[0:3]

    @property
    def alpha(self) -> np.ndarray:
        return self.theta[3:6]

    @property
    def omega(self) -> np.ndarray:
        """omega (single sample) or omega0 (window)."""
        return self.theta[6:9]


@dataclass(frozen=True)
class MonteCarloResult:
    """Monte-Carlo of the ML estimator against the Cramér-Rao bound.

    Attributes
    ----------
    trials, seed : int
    mse : mapping group -> float
        E|theta_hat_g - theta_g|^2 over the trials (SI; omega at the window end, modulo sign where the
        sign is not identifiable).
    crb_trace : mapping group -> float
        tr CRB_g (inf where not identifiable).
    ratio : mapping group -> float or None
        mse / crb_trace (None where the bound is infinite); ``ratio_se`` its Monte-Carlo standard error.
    ratio_control_variate : mapping group -> float or None
        1 + mean(|e_ML|^2 - |e_lin|^2) / tr CRB, with e_lin = Phi_w^+ e_w the efficient first-order error
        on the same noise (E|e_lin|^2 = tr CRB exactly): an estimate of the same ratio with most of the
        Monte-Carlo noise removed where the estimator is near-linear.
    bias : mapping group -> ndarray (3,)
        Mean error; ``bias_se`` its standard error.
    sign_identifiable : bool
        Whether the readings determine the sign of omega (a window with alpha != 0).
    sign_flips : float
        Fraction of trials whose omega estimate is nearer -omega than +omega.
    converged : float
        Fraction of trials whose best start converged.
    """

    trials: int
    seed: int
    mse: MappingProxyType
    crb_trace: MappingProxyType
    ratio: MappingProxyType
    ratio_se: MappingProxyType
    ratio_control_variate: MappingProxyType
    bias: MappingProxyType
    bias_se: MappingProxyType
    sign_identifiable: bool
    sign_flips: float
    converged: float


def _sample_setup(window: Window | None) -> np.ndarray:
    return np.zeros(1) if window is None else window.times


def _predict(r, u, theta, times):
    """Noise-free readings (P, K, N) of theta (P, 9) at the sample times (K,)."""
    stat = static_columns(r, u)
    j = np.stack(stat, axis=1)  # (N, 6)
    lin = theta[:, :6] @ j.T  # (P, N)
    out = []
    for t in times:
        wk = theta[:, 6:] + t * theta[:, 3:6]
        out.append(lin + rate_readings(r, u, wk))
    return np.stack(out, axis=1)


def _gauss_newton(r, u, y, winv, times, theta0, *, max_iter: int, tol: float):
    """Batched Levenberg-Marquardt-safeguarded Gauss-Newton. y (P, K, N), theta0 (P, 9)."""
    theta = np.array(theta0, dtype=float)
    p = theta.shape[0]
    lam = np.full(p, 1e-3)
    done = np.zeros(p, dtype=bool)
    converged = np.zeros(p, dtype=bool)
    iters = np.zeros(p, dtype=int)

    def residual(th, rows):
        return ((y[rows] - _predict(r, u, th, times)) * winv).reshape(th.shape[0], -1)

    res = residual(theta, slice(None))
    cost = 0.5 * np.sum(res**2, axis=1)
    for _ in range(max_iter):
        act = ~done
        if not np.any(act):
            break
        th = theta[act]
        jac = np.concatenate(window_rows(r, u, th[:, 6:], th[:, 3:6], times, weights=winv), axis=-2)
        h = np.swapaxes(jac, -1, -2) @ jac  # (P', 9, 9)
        g = np.einsum("pki,pk->pi", jac, res[act])
        dg = np.diagonal(h, axis1=-2, axis2=-1)
        damp = lam[act][:, None] * dg + 1e-12 * np.max(dg, axis=-1, keepdims=True)
        step = np.linalg.solve(h + damp[:, :, None] * np.eye(9), g[:, :, None])[:, :, 0]
        trial = th + step
        res_t = residual(trial, act)
        cost_t = 0.5 * np.sum(res_t**2, axis=1)
        better = cost_t < cost[act]
        fit_change = np.einsum("pi,pij,pj->p", step, h, step)  # |Phi_w step|^2, whitened units
        # stationary: the step moves the fitted readings by < sqrt(tol) noise sigmas, or no longer lowers the cost
        conv = (fit_change <= tol) | (better & (cost[act] - cost_t <= 1e-13 * cost[act]))
        stuck = lam[act] > 1e10  # no descent found: stop, not converged
        idx = np.flatnonzero(act)
        acc = idx[better]
        theta[acc] = trial[better]
        res[acc] = res_t[better]
        cost[acc] = cost_t[better]
        lam[idx] = np.where(better, np.maximum(lam[idx] / 3.0, 1e-9), lam[idx] * 5.0)
        iters[idx] += 1
        done[idx[conv | stuck]] = True
        converged[idx[conv]] = True
    return theta, cost, converged, iters


def _omega_from_products(m: np.ndarray) -> np.ndarray:
    """omega ~ sqrt(l1 - (l2 + l3)/2) v1 from rate products m (..., 6) (order of rate_coefficients)."""
    pm = np.empty(m.shape[:-1] + (3, 3))
    for j in range(3):
        pm[..., j, j] = m[..., j]
    for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
        pm[..., i, j] = pm[..., j, i] = m[..., 3 + k]
    lam, v = np.linalg.eigh(pm)
    mag = np.sqrt(np.maximum(lam[..., 2] - 0.5 * (lam[..., 0] + lam[..., 1]), 0.0))
    return mag[..., None] * v[..., :, 2]


def _starts(r, u, y, winv, times, *, window: bool) -> np.ndarray:
    """Start points (B, S, 9) from the linear model-12 fit of each sample (module notes)."""
    j = np.stack(static_columns(r, u), axis=1)
    h = np.concatenate([j, rate_coefficients(r, u)], axis=1) * winv[:, None]  # whitened (N, 12)
    x = np.einsum("ij,bkj->bki", np.linalg.pinv(h, rcond=1e-10), y * winv)  # (B, K, 12)
    f = x[..., 0:3].mean(axis=1)
    alpha = x[..., 3:6].mean(axis=1)
    wk = _omega_from_products(x[..., 6:])  # (B, K, 3), each up to sign
    for k in range(1, wk.shape[1]):  # one continuous sign branch
        flip = np.einsum("bi,bi->b", wk[:, k], wk[:, k - 1]) < 0
        wk[flip, k] *= -1.0
    t = np.asarray(times)[None, :, None]
    branches = [np.mean(wk - alpha[:, None, :] * t, axis=1)]
    if window:
        branches.append(np.mean(-wk - alpha[:, None, :] * t, axis=1))
    mag = np.linalg.norm(branches[0], axis=-1, keepdims=True)
    mag = np.where(mag > 0, mag, 1.0)
    omegas = branches + [mag * np.eye(3)[j] for j in range(3)]
    if window:
        omegas += [-mag * np.eye(3)[j] for j in range(3)]
    return np.stack([np.concatenate([f, alpha, w], axis=1) for w in omegas], axis=1)


def _solve(layout: Layout, y: np.ndarray, sigma, window: Window | None, starts, max_iter: int, tol: float):
    """y (B, K, N) -> best theta (B, 9), cost, converged, iterations, start index."""
    r, u = layout.positions, layout.axes
    winv = 1.0 / noise_vector(sigma, layout.n)
    times = _sample_setup(window)
    b = y.shape[0]
    if starts is None:
        th0 = _starts(r, u, y, winv, times, window=window is not None)
    else:
        th0 = np.broadcast_to(np.asarray(starts, dtype=float), (b,) + np.shape(starts)[-2:]).copy()
    s = th0.shape[1]
    th, cost, conv, iters = _gauss_newton(r, u, np.repeat(y, s, axis=0), winv, times, th0.reshape(b * s, 9),
                                          max_iter=max_iter, tol=tol)
    cost = cost.reshape(b, s)
    best = np.argmin(cost, axis=1)
    pick = np.arange(b) * s + best
    return th[pick], cost[np.arange(b), best], conv[pick], iters.reshape(b, s).sum(axis=1), best


def ml_estimate(layout: Layout, readings, *, sigma=DEFAULT_SIGMA, window: Window | None = None, starts=None,
                max_iter: int = 100, tol: float = 1e-12) -> MLEstimate:
    """ML estimate of (f, alpha, omega) from one sample (N,) or of (f, alpha, omega0) from a window (K, N).

    Parameters
    ----------
    readings : array_like (N,) or (K, N)
        Accelerometer readings [m/s^2] (sample k at t_k = k / window.rate).
    sigma : float or (N,)
        Reading noise [m/s^2].
    window : Window, optional
        Required for K > 1 samples (its ``alpha`` is not used: alpha is estimated).
    starts : array_like (S, 9), optional
        Start points; default the linear-fit starts of the module notes.
    """
    y = np.asarray(readings, dtype=float)
    k = 1 if window is None else window.samples
    if y.shape != (k, layout.n) and not (k == 1 and y.shape == (layout.n,)):
        raise ValueError(f"readings must have shape ({k}, {layout.n})" + ("" if k > 1 else f" or ({layout.n},)")
                         + f", got {y.shape}")
    th, cost, conv, iters, best = _solve(layout, y.reshape(1, k, layout.n), sigma, window, starts, max_iter, tol)
    theta = th[0]
    t_end = 0.0 if window is None else window.t_end
    theta.setflags(write=False)
    w_end = theta[6:] + t_end * theta[3:6]
    w_end.setflags(write=False)
    return MLEstimate(parameters=PARAMETERS if window is None else WINDOW_PARAMETERS, theta=theta, omega_end=w_end,
                      cost=float(cost[0]), converged=bool(conv[0]), iterations=int(iters[0]), start=int(best[0]))


def _clean_readings(layout: Layout, f, alpha, omega, window: Window | None) -> np.ndarray:
    """Noise-free readings (K, N) from the direct oracle s(r) = f + alpha x r + w x (w x r)."""
    f, alpha, omega = (np.asarray(v, dtype=float) for v in (f, alpha, omega))
    return np.stack([np.einsum("ij,ij->i", layout.axes,
                               specific_force_field(layout.positions, f, alpha, omega + t * alpha))
                     for t in _sample_setup(window)])


def simulate_readings(layout: Layout, f, alpha, omega, *, sigma=DEFAULT_SIGMA, window: Window | None = None,
                      trials: int = 1, rng=None) -> np.ndarray:
    """Noisy readings (trials, K, N) [m/s^2] from the direct oracle s(r) = f + alpha x r + w x (w x r).

    ``omega`` is omega0 for a window (omega(t_k) = omega0 + alpha t_k); noise N(0, sigma_i^2), seeded.
    """
    rng = np.random.default_rng(rng)
    sig = noise_vector(sigma, layout.n)
    clean = _clean_readings(layout, f, alpha, omega, window)
    return clean[None] + sig * rng.standard_normal((int(trials),) + clean.shape)


def monte_carlo(layout: Layout, omega, *, sigma=DEFAULT_SIGMA, f=(0.0, 0.0, G0), alpha=None,
                window: Window | None = None, trials: int = 200, seed: int = 0,
                max_iter: int = 100) -> MonteCarloResult:
    """Seeded Monte-Carlo of :func:`ml_estimate` against :func:`layout_opt.crb.bound.crb`.

    Parameters
    ----------
    omega : (3,)
        True omega (omega0 for a window) [rad/s].
    f : (3,)
        True specific force [m/s^2] (default gravity along +z at rest).
    alpha : (3,), optional
        True alpha [rad/s^2]: the window's (an explicit value must agree with it), zero for one sample.
    trials, seed : int
        Number of noise realisations and the seed of their generator.
    """
    if isinstance(trials, bool) or int(trials) != trials or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    if window is not None:
        if alpha is not None and not np.allclose(alpha, window.alpha):
            raise ValueError("alpha must equal the window's alpha (or be omitted)")
        alpha = window.alpha
    alpha = np.zeros(3) if alpha is None else np.asarray(alpha, dtype=float)
    truth = np.concatenate([np.asarray(f, dtype=float), alpha, np.asarray(omega, dtype=float)])
    t_end = 0.0 if window is None else window.t_end
    bound = crb(layout, omega, sigma=sigma, window=window)
    y = simulate_readings(layout, truth[:3], alpha, truth[6:], sigma=sigma, window=window, trials=trials, rng=seed)
    th, _, conv, _, _ = _solve(layout, y, sigma, window, None, max_iter, 1e-12)

    # The efficient first-order error on the same noise: d theta = Phi_w^+ e_w (E|L d theta|^2 = tr CRB exactly).
    winv = 1.0 / noise_vector(sigma, layout.n)
    phi_w = np.concatenate(window_rows(layout.positions, layout.axes, truth[6:], alpha, _sample_setup(window),
                                       weights=winv), axis=0)
    noise_w = ((y - _clean_readings(layout, truth[:3], alpha, truth[6:], window)[None]) * winv).reshape(len(y), -1)
    lin = noise_w @ np.linalg.pinv(phi_w, rcond=1e-10).T  # (T, 9)

    w_true = truth[6:] + t_end * alpha
    w_hat = th[:, 6:] + t_end * th[:, 3:6]
    flips = np.linalg.norm(w_hat + w_true, axis=1) < np.linalg.norm(w_hat - w_true, axis=1)
    sign_ok = not bound.sign_ambiguous
    if not sign_ok:  # the readings cannot tell the sign: error modulo sign
        w_hat = np.where(flips[:, None], -w_hat, w_hat)
    errors = {"f": th[:, 0:3] - truth[0:3], "alpha": th[:, 3:6] - truth[3:6], "omega": w_hat - w_true}
    lin_errors = {"f": lin[:, 0:3], "alpha": lin[:, 3:6], "omega": lin[:, 6:] + t_end * lin[:, 3:6]}
    traces = {"f": bound.trace_f, "alpha": bound.trace_alpha, "omega": bound.trace_omega}
    n = int(trials)
    mse, ratio, ratio_se, ratio_cv, bias, bias_se = {}, {}, {}, {}, {}, {}
    for g in GROUP_NAMES:
        sq = np.sum(errors[g] ** 2, axis=1)
        sq_lin = np.sum(lin_errors[g] ** 2, axis=1)
        mse[g] = float(np.mean(sq))
        ok = math.isfinite(traces[g]) and traces[g] > 0
        ratio[g] = mse[g] / traces[g] if ok else None
        ratio_se[g] = float(np.std(sq, ddof=1) / math.sqrt(n) / traces[g]) if ok and n > 1 else None
        ratio_cv[g] = 1.0 + float(np.mean(sq - sq_lin)) / traces[g] if ok else None
        bias[g] = errors[g].mean(axis=0)
        bias_se[g] = errors[g].std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(3, math.inf)
    return MonteCarloResult(
        trials=n, seed=int(seed), mse=MappingProxyType(mse), crb_trace=MappingProxyType(traces),
        ratio=MappingProxyType(ratio), ratio_se=MappingProxyType(ratio_se),
        ratio_control_variate=MappingProxyType(ratio_cv), bias=MappingProxyType(bias),
        bias_se=MappingProxyType(bias_se), sign_identifiable=sign_ok, sign_flips=float(np.mean(flips)),
        converged=float(np.mean(conv)),
    )
