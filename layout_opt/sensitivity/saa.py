"""The Monte-Carlo (SAA) sensitivity objective with the first order as a control variate (pure numpy
reference and sample-size choice; the CasADi objective is :func:`layout_opt.sensitivity.objective.saa_remainder`).

For one installation draw k the exact estimate error is e_k = D6 (A_k - k) - x and its first-order
prediction is e1_k = D6 (A0 + dA1_k - k) - x with dA1_i = du_i . s_i + u_i^T G dr_i + kappa_i u_i . s_i + b_i
(:mod:`.analytic`). E[mean_s |e1_k|^2] is the analytic first order FO exactly, so

    J_cv = FO + (1/K) sum_k q_k,     q_k = mean_s (|e_k|^2 - |e1_k|^2)

is an unbiased estimate of E mean_s |e|^2 whose variance is that of the remainder q (second order in
the errors) instead of that of |e|^2 (:func:`control_variate_estimate`). The samples are drawn once from
the setup's seed (common random numbers), so J_cv is a smooth deterministic function of the design.
:func:`saa_sample_size` chooses K from the standard error of q in a pilot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout, specific_force_field
from ..model.motion import MotionStates
from .analytic import first_order
from .error_model import ErrorModel, Installation, draw_installation, tangent_frame
from .readings import _decoder6, _known_rate_terms, estimation_errors, nominal_readings

__all__ = ["ControlVariateEstimate", "DesignCheck", "MCScore", "SampleSizeChoice", "control_variate_estimate",
           "design_check", "first_order_errors", "mc_score", "pilot_layout", "saa_sample_size", "SAA_REL_SE",
           "SAA_MIN_SAMPLES", "SAA_PILOT"]

SAA_REL_SE = 2e-3  # target standard error of the remainder mean, relative to the first-order objective
SAA_MIN_SAMPLES = 8
SAA_PILOT = 256  # pilot draws for the sample-size choice (their own stream, see saa_sample_size)


def first_order_errors(layout: Layout, model: str, inst: Installation, states: MotionStates) -> np.ndarray:
    """First-order prediction e1 = D6 (A0 + dA1 - k) - x per draw and state, shape (K, S, 6).

    dA1_i = (alpha t1 + beta t2) . s_i + u_i^T G dr_i + kappa_i u_i . s_i + b_i (linear in the errors).
    """
    d6 = _decoder6(layout, model)
    t1, t2 = tangent_frame(layout.positions, layout.axes)
    u = layout.axes
    g = states.rate_matrices()
    a0 = nominal_readings(layout, states) - _known_rate_terms(layout, model, states)  # (S, N)
    da = np.empty((inst.samples, states.n, layout.n))
    for s in range(states.n):
        field = specific_force_field(layout.positions, states.specific_force[s],
                                     states.angular_acceleration[s], states.angular_velocity[s])  # (N, 3)
        p1 = np.einsum("ij,ij->i", t1, field)
        p2 = np.einsum("ij,ij->i", t2, field)
        p0 = np.einsum("ij,ij->i", u, field)
        gtu = u @ g[s]  # (G^T u_i)^T
        da[:, s, :] = (inst.angles[..., 0] * p1 + inst.angles[..., 1] * p2
                       + np.einsum("knj,nj->kn", inst.position, gtu) + inst.scale * p0 + inst.bias)
    return np.einsum("jn,ksn->ksj", d6, a0[None] + da) - states.truth()[None]


@dataclass(frozen=True)
class ControlVariateEstimate:
    """E mean_s |e|^2 by first order + Monte-Carlo of the remainder, and the plain Monte-Carlo on the
    same draws, each with its standard error ([m^2/s^4] linear, [rad^2/s^4] angular).

    ``remainder_*`` are the per-draw remainders q_k (K,) [same units]; ``first_order_*`` the analytic FO.
    """

    samples: int
    seed: int
    first_order_linear: float
    first_order_angular: float
    mse_linear: float
    mse_linear_se: float
    mse_angular: float
    mse_angular_se: float
    plain_linear: float
    plain_linear_se: float
    plain_angular: float
    plain_angular_se: float
    remainder_linear: np.ndarray
    remainder_angular: np.ndarray


def _mean_se(x: np.ndarray) -> tuple[float, float]:
    k = x.size
    return float(x.mean()), float(x.std(ddof=1) / math.sqrt(k)) if k > 1 else math.inf


def control_variate_estimate(layout: Layout, model: str, errors: ErrorModel, states: MotionStates, *,
                             samples: int, seed: int = 0, inst: Installation | None = None
                             ) -> ControlVariateEstimate:
    """The control-variate estimate J_cv = FO + mean_k q_k (module docstring) with its standard error.

    Parameters
    ----------
    layout : Layout
        Positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
    errors : ErrorModel
    states : MotionStates
        S states (specific force, rate, angular acceleration, each (S, 3)).
    samples : int
        K draws (:func:`draw_installation` from ``seed``), unless ``inst`` is given.
    seed : int
    inst : Installation, optional
        The draws to use instead.

    Returns
    -------
    ControlVariateEstimate
    """
    if inst is None:
        inst = draw_installation(errors, layout.n, int(samples), seed)
    fo = first_order(layout, model, errors, states)
    e = estimation_errors(layout, model, inst, states)  # (K, S, 6)
    e1 = first_order_errors(layout, model, inst, states)
    ex = np.stack([np.sum(e[..., 0:3] ** 2, axis=2), np.sum(e[..., 3:6] ** 2, axis=2)]).mean(axis=2)  # (2, K)
    e1x = np.stack([np.sum(e1[..., 0:3] ** 2, axis=2), np.sum(e1[..., 3:6] ** 2, axis=2)]).mean(axis=2)
    q = ex - e1x
    (ql, qls), (qa, qas) = _mean_se(q[0]), _mean_se(q[1])
    (pl, pls), (pa, pas) = _mean_se(ex[0]), _mean_se(ex[1])
    return ControlVariateEstimate(
        samples=inst.samples, seed=int(seed), first_order_linear=fo.mse_linear, first_order_angular=fo.mse_angular,
        mse_linear=fo.mse_linear + ql, mse_linear_se=qls, mse_angular=fo.mse_angular + qa, mse_angular_se=qas,
        plain_linear=pl, plain_linear_se=pls, plain_angular=pa, plain_angular_se=pas,
        remainder_linear=q[0], remainder_angular=q[1])


@dataclass(frozen=True)
class SampleSizeChoice:
    """The SAA sample size chosen from a pilot: K = ceil((sd(q) / (rel_se FO))^2) in [min, cap].

    Attributes: ``samples`` K, ``pilot`` pilot draws, ``remainder_sd`` sd of the weighted per-draw
    remainder w_l q_l + w_a a^2 q_a [m^2/s^4], ``first_order`` the weighted FO objective [m^2/s^4],
    ``rel_se`` the target, ``expected_rel_se`` sd(q) / sqrt(K) / FO, ``capped`` when the cap bound K.
    """

    samples: int
    pilot: int
    remainder_sd: float
    first_order: float
    rel_se: float
    expected_rel_se: float
    capped: bool


def pilot_layout(n: int, size: float) -> Layout:
    """A deterministic reference layout for the pilot: N Fibonacci points on the sphere of radius a with
    tangent axes (r x e_z rotated by the golden angle), when the design itself is not known yet."""
    k = np.arange(n) + 0.5
    zc = 1 - 2 * k / n
    phi = math.pi * (3 - math.sqrt(5)) * k
    rho = np.sqrt(1 - zc**2)
    p = np.stack([rho * np.cos(phi), rho * np.sin(phi), zc], axis=1)
    ref = np.where((np.abs(p[:, 2]) < 0.9)[:, None], np.array([0, 0, 1.0]), np.array([1.0, 0, 0]))
    t = np.cross(p, ref)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    b = np.cross(p, t)
    ang = 2.399963 * np.arange(n)
    ax = np.cos(ang)[:, None] * t + np.sin(ang)[:, None] * b
    return Layout("saa-pilot", float(size), float(size) * p, ax)


def saa_sample_size(layout: Layout, setup, *, cap: int | None = None, rel_se: float = SAA_REL_SE,
                    pilot: int = SAA_PILOT) -> SampleSizeChoice:
    """Choose K so that the standard error of the remainder mean is ``rel_se`` of the FO objective.

    The pilot uses its own draws (seed ``setup.seed + 1``, :func:`draw_installation`), not the SAA's,
    at ``layout`` (the design, or :func:`pilot_layout`). ``cap`` (default ``setup.saa_samples``) bounds K.
    """
    cap = int(setup.saa_samples if cap is None else cap)
    est = control_variate_estimate(layout, setup.model, setup.errors, setup.states, samples=int(pilot),
                                   seed=int(setup.seed) + 1)
    wl, wa = setup.weights
    a2 = float(layout.size) ** 2
    q = wl * est.remainder_linear + wa * a2 * est.remainder_angular
    fo = wl * est.first_order_linear + wa * a2 * est.first_order_angular
    sd = float(q.std(ddof=1))
    need = math.ceil((sd / (rel_se * fo)) ** 2) if fo > 0 else cap
    k = int(min(cap, max(SAA_MIN_SAMPLES, need)))
    return SampleSizeChoice(samples=k, pilot=int(pilot), remainder_sd=sd, first_order=float(fo), rel_se=float(rel_se),
                            expected_rel_se=sd / math.sqrt(k) / fo if fo > 0 else math.inf, capped=need > cap)


@dataclass(frozen=True)
class MCScore:
    """Plain Monte-Carlo of one design's weighted objective w_l |e_f|^2 + w_a a^2 |e_alpha|^2 [m^2/s^4]
    (mean over draws and states) with its standard error, and the RMS figures of both outputs."""

    score: float
    score_se: float
    rms_linear: float
    rms_angular: float
    samples: int
    seed: int


def mc_score(layout: Layout, setup, *, samples: int = 4000, seed: int = 0, chunk: int = 250) -> MCScore:
    """The weighted objective of ``layout`` by plain Monte-Carlo (exact readings, ``samples`` draws of
    :func:`draw_installation` from ``seed`` in blocks of ``chunk``), standard error from the per-draw values."""
    wl, wa = setup.weights
    a2 = float(layout.size) ** 2
    gen = np.random.default_rng(int(seed))
    vals, lin, ang = [], [], []
    done = 0
    while done < samples:
        m = min(chunk, samples - done)
        inst = draw_installation(setup.errors, layout.n, m, gen)
        e = estimation_errors(layout, setup.model, inst, setup.states)  # (m, S, 6)
        el = np.sum(e[..., 0:3] ** 2, axis=2).mean(axis=1)
        ea = np.sum(e[..., 3:6] ** 2, axis=2).mean(axis=1)
        lin.append(el)
        ang.append(ea)
        vals.append(wl * el + wa * a2 * ea)
        done += m
    v = np.concatenate(vals)
    return MCScore(score=float(v.mean()), score_se=float(v.std(ddof=1) / math.sqrt(v.size)),
                   rms_linear=math.sqrt(float(np.concatenate(lin).mean())),
                   rms_angular=math.sqrt(float(np.concatenate(ang).mean())), samples=int(samples), seed=int(seed))


@dataclass(frozen=True)
class DesignCheck:
    """``candidate`` against ``reference`` under the same plain Monte-Carlo (same draws for both):
    passed iff candidate.score <= reference.score + reference.score_se (within one standard error)."""

    candidate: MCScore
    reference: MCScore
    passed: bool

    @property
    def excess_in_se(self) -> float:
        """(candidate - reference) / reference.score_se (<= 1 passes)."""
        return (self.candidate.score - self.reference.score) / self.reference.score_se


def design_check(candidate: Layout, reference: Layout, setup, *, samples: int = 4000, seed: int = 0) -> DesignCheck:
    """Score both designs by :func:`mc_score` on the same ``samples`` draws from ``seed`` and compare."""
    c = mc_score(candidate, setup, samples=samples, seed=seed)
    r = mc_score(reference, setup, samples=samples, seed=seed)
    return DesignCheck(candidate=c, reference=r, passed=bool(c.score <= r.score + r.score_se))
