"""Vectorised Monte-Carlo of the installation errors (samples x sensors x states in numpy; exact
perturbed readings, nominal decoder)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..model import Layout, specific_force_field
from ..model.motion import MotionStates
from .error_model import ErrorModel, _cos_sinc, tangent_frame
from .readings import _decoder6, _known_rate_terms

__all__ = ["MonteCarloResult", "monte_carlo"]


@dataclass(frozen=True)
class MonteCarloResult:
    """Monte-Carlo figures (means over samples and states) with their standard errors.

    ``mse_*`` are mean squared error norms ([m^2/s^4] for linear, [rad^2/s^4] angular); ``rms_*`` their
    square roots, ``*_se`` standard errors (of a root by the delta method, se(mse) / (2 rms)).
    ``component_mse`` / ``component_mse_se``: per unknown (f_x, f_y, f_z, alpha_x, alpha_y, alpha_z).
    """

    model: str
    samples: int
    states: int
    seed: object
    mse_linear: float
    mse_linear_se: float
    mse_angular: float
    mse_angular_se: float
    component_mse: tuple[float, ...]
    component_mse_se: tuple[float, ...]
    seconds: float
    errors: ErrorModel = field(default_factory=ErrorModel)

    @property
    def rms_linear(self) -> float:
        return math.sqrt(self.mse_linear)

    @property
    def rms_angular(self) -> float:
        return math.sqrt(self.mse_angular)

    @property
    def rms_linear_se(self) -> float:
        return self.mse_linear_se / (2 * self.rms_linear) if self.rms_linear > 0 else 0.0

    @property
    def rms_angular_se(self) -> float:
        return self.mse_angular_se / (2 * self.rms_angular) if self.rms_angular > 0 else 0.0


class _MCKernel:
    """Precomputed constants of the vectorised Monte-Carlo for one layout, model, errors and states.

    Algebra (exact, no linearisation): with the true axis u~ = c u + s (alpha t1 + beta t2) and
    s(r + dr) = s_i + G dr, a reading is

        u~ . s(r + dr) = c P0 + s (alpha P1 + beta P2),   P_k = t_k . s_i + (G^T t_k) . dr

    (t_0 = u, t_1, t_2 the tangent frame), so per sensor the position errors enter through one small
    matrix product W_i (3 S, 3) @ dr_i (3, Kc), done for all sensors in one batched ``matmul``.
    Data layout: a block of raw draws X has shape (N, C, Kc) (C = 5, or 7 with scale/bias; rows dr_x,
    dr_y, dr_z, alpha, beta, k, b); uniform draws X in [0, 1) enter as dr = delta (2 X - 1), whose
    scale and offset are folded into W and the constants.
    """

    def __init__(self, layout: Layout, model: str, errors: ErrorModel, states: MotionStates):
        self.n = n = layout.n
        self.s = ns = states.n
        self.errors = errors
        self.ncomp = 7 if errors.has_scale_or_bias else 5
        self.uniform = errors.distribution == "uniform"
        self.d6 = np.ascontiguousarray(_decoder6(layout, model))
        known = _known_rate_terms(layout, model, states)  # (S, N)
        self.c0 = (states.truth() + known @ self.d6.T).T[:, :, None].copy()  # (6, S, 1)
        t1, t2 = tangent_frame(layout.positions, layout.axes)
        frame = np.stack([layout.axes, t1, t2], axis=1)  # (N, 3 [k], 3)
        g = states.rate_matrices()  # (S, 3, 3)
        fields = np.stack([specific_force_field(layout.positions, states.specific_force[s],
                                                states.angular_acceleration[s], states.angular_velocity[s])
                           for s in range(ns)], axis=0)  # (S, N, 3)
        w = np.einsum("nkc,scj->nskj", frame, g).reshape(n, 3 * ns, 3)  # rows (G^T t_k)^T per (s, k)
        e = np.einsum("nkc,snc->nsk", frame, fields).reshape(n, 3 * ns, 1)  # t_k . s_i
        d = errors.position
        if self.uniform:  # dr = d (2 X - 1)
            e = e - d * w.sum(axis=2, keepdims=True)
            w = 2.0 * d * w
            self.a_scale, self.a_off = 2.0 * errors.axis, -errors.axis
            self.k_scale, self.k_off = 2.0 * errors.scale_factor, 1.0 - errors.scale_factor
            self.b_scale, self.b_off = 2.0 * errors.bias, -errors.bias
        else:
            w = d * w
            self.a_scale, self.a_off = errors.axis, 0.0
            self.k_scale, self.k_off = errors.scale_factor, 1.0
            self.b_scale, self.b_off = errors.bias, 0.0
        self.w = np.ascontiguousarray(w)
        self.e = np.ascontiguousarray(e)
        self.qmax = 2.0 * errors.axis**2 if self.uniform else None  # theta^2 <= 2 delta^2 (uniform)

    def draw(self, gen: np.random.Generator, buf: np.ndarray) -> np.ndarray:
        """Raw unit draws into ``buf`` (N, C, Kc): uniform [0, 1) or standard normal."""
        if self.uniform:
            gen.random(out=buf)
        else:
            gen.standard_normal(out=buf)
        return buf

    def errors_of(self, x: np.ndarray) -> np.ndarray:
        """Estimate errors (6, S, Kc) of one block of raw draws x (N, C, Kc) (x is left unchanged)."""
        n, ns = self.n, self.s
        kc = x.shape[2]
        al = x[:, 3, :] * self.a_scale
        be = x[:, 4, :] * self.a_scale
        if self.a_off:
            al += self.a_off
            be += self.a_off
        q = al * al
        q += be * be
        c, s = _cos_sinc(q, self.qmax)
        al *= s  # s alpha
        be *= s  # s beta
        p = np.matmul(self.w, x[:, 0:3, :])  # (N, 3 S, Kc)
        p += self.e
        p = p.reshape(n, ns, 3, kc)
        a = p[:, :, 0, :] * c[:, None, :]
        a += p[:, :, 1, :] * al[:, None, :]
        a += p[:, :, 2, :] * be[:, None, :]  # (N, S, Kc)
        if self.ncomp == 7:
            a *= (x[:, 5, :] * self.k_scale + self.k_off)[:, None, :]
            a += (x[:, 6, :] * self.b_scale + self.b_off)[:, None, :]
        err = (self.d6 @ a.reshape(n, ns * kc)).reshape(6, ns, kc)
        err -= self.c0
        return err


def _chunk_size(n: int, s: int) -> int:
    return int(max(16, min(8192, 16384 // max(1, n * s))))


def monte_carlo(layout: Layout, model: str, errors: ErrorModel, states: MotionStates, *,
                samples: int = 4000, rng=0, chunk: int | None = None) -> MonteCarloResult:
    """Monte-Carlo of the estimate errors, vectorised over samples x sensors x states.

    Parameters
    ----------
    layout, model, errors, states
        The nominal array (positions (N, 3) [m], unit axes (N, 3)), the decoding model ("6", "9", "11",
        "12"), the error model (misalignment [rad], position [m], scale [1], bias [m/s^2]) and the S motion
        states (specific force [m/s^2], angular rate [rad/s], angular acceleration [rad/s^2], each (S, 3)).
    samples : int
        K realisations of the installation errors (each used for all states).
    rng : numpy.random.Generator or int or None
        Seed or generator (``numpy.random.default_rng(rng)``); the result records it when it is an int.
    chunk : int, optional
        Samples per vectorised block (default: about 16k sensor-sample-states per block, in cache).
        The assignment of draws to sensors depends on it: same seed and chunk, same result.

    Returns
    -------
    MonteCarloResult
        Means over samples and states of |e_f|^2 [m^2/s^4] and |e_alpha|^2 [rad^2/s^4] with standard
        errors computed from the K per-sample state means (samples are independent; states are not).
    """
    samples = int(samples)
    if samples < 2:
        raise ValueError(f"samples must be >= 2 (standard errors), got {samples}")
    t0 = time.perf_counter()
    gen = np.random.default_rng(rng)
    ker = _MCKernel(layout, model, errors, states)
    kc = int(chunk) if chunk else _chunk_size(layout.n, states.n)
    buf = np.empty((layout.n, ker.ncomp, kc))
    # running mean and sum of squared deviations of 8 per-sample figures (6 unknowns, linear, angular),
    # merged block by block (Chan et al.): O(block) memory, no large temporaries
    vals = np.empty((8, kc))
    mean = np.zeros(8)
    m2 = np.zeros(8)
    done = 0
    while done < samples:
        m = min(kc, samples - done)
        if m < kc:  # last, shorter block: fresh contiguous buffers
            buf = np.empty((layout.n, ker.ncomp, m))
            vals = np.empty((8, m))
        e = ker.errors_of(ker.draw(gen, buf))
        np.einsum("jsk,jsk->jk", e, e, out=vals[:6])
        vals[:6] /= states.n  # mean over states
        np.add(vals[0] + vals[1], vals[2], out=vals[6])
        np.add(vals[3] + vals[4], vals[5], out=vals[7])
        mu_b = vals.mean(axis=1)
        d = vals - mu_b[:, None]
        m2_b = np.einsum("jk,jk->j", d, d)
        delta = mu_b - mean
        tot = done + m
        mean += delta * (m / tot)
        m2 += m2_b + delta**2 * (done * m / tot)
        done = tot
    se = np.sqrt(m2 / (samples - 1) / samples)
    ml, sl, ma, sa = float(mean[6]), float(se[6]), float(mean[7]), float(se[7])
    comp = [(float(mean[j]), float(se[j])) for j in range(6)]
    return MonteCarloResult(
        model=str(model),
        samples=samples,
        states=states.n,
        seed=rng if isinstance(rng, (int, np.integer)) or rng is None else "generator",
        mse_linear=ml,
        mse_linear_se=sl,
        mse_angular=ma,
        mse_angular_se=sa,
        component_mse=tuple(c[0] for c in comp),
        component_mse_se=tuple(c[1] for c in comp),
        seconds=time.perf_counter() - t0,
        errors=errors,
    )
