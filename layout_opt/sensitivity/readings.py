"""Readings of the perturbed array and the nominal decoder (reference implementation, direct field
evaluation; pure numpy).

A_i = (1 + k_i) u~_i . s(r_i + dr_i) + b_i with the exact field s(r) = f + G r, G = [alpha]x + [w]x^2
(no linearisation). The decoder is the NOMINAL least-squares decoder D = :func:`layout_opt.model.decoder`
of the chosen model; its first six rows D6 give f = p'' + g [m/s^2] and alpha = w' [rad/s^2]. Model "6"
is handed the true angular rate (its nominal rate terms q_i . m(w) are subtracted before decoding);
models 9/11/12 estimate their rate terms. The error is e = D6 (A - k) - x, x = (f, alpha).
"""

from __future__ import annotations

import numpy as np

from ..model import MODELS, Layout, decoder, rate_coefficients, specific_force_field
from ..model.motion import MotionStates
from .error_model import Installation, perturbed_axes, tangent_frame

__all__ = ["nominal_readings", "true_readings", "reading_errors", "estimation_errors"]


def nominal_readings(layout: Layout, states: MotionStates) -> np.ndarray:
    """Error-free readings A_i(s) = u_i . s(r_i) [m/s^2], shape (S, N)."""
    out = np.empty((states.n, layout.n))
    for s in range(states.n):
        field = specific_force_field(layout.positions, states.specific_force[s],
                                     states.angular_acceleration[s], states.angular_velocity[s])
        out[s] = np.einsum("ij,ij->i", layout.axes, field)
    return out


def true_readings(layout: Layout, inst: Installation, states: MotionStates) -> np.ndarray:
    """Readings of the perturbed array, exact: (1 + k) u~ . s(r + dr) + b [m/s^2], shape (K, S, N)."""
    t1, t2 = tangent_frame(layout.positions, layout.axes)
    ut = perturbed_axes(layout.axes, t1, t2, inst.angles)  # (K, N, 3)
    rt = layout.positions + inst.position  # (K, N, 3)
    out = np.empty((inst.samples, states.n, layout.n))
    for s in range(states.n):
        field = specific_force_field(rt.reshape(-1, 3), states.specific_force[s],
                                     states.angular_acceleration[s], states.angular_velocity[s])
        out[:, s, :] = np.einsum("knj,knj->kn", ut, field.reshape(rt.shape))
    return (1.0 + inst.scale)[:, None, :] * out + inst.bias[:, None, :]


def reading_errors(layout: Layout, inst: Installation, states: MotionStates) -> np.ndarray:
    """Output error of every accelerometer, true - nominal reading [m/s^2], shape (K, S, N)."""
    return true_readings(layout, inst, states) - nominal_readings(layout, states)[None]


def _known_rate_terms(layout: Layout, model: str, states: MotionStates) -> np.ndarray:
    """k_i(s) = q_i . m(w_s) for model 6 (handed the true rate), else 0; shape (S, N)."""
    if str(model) != "6":
        return np.zeros((states.n, layout.n))
    return states.rate_products() @ rate_coefficients(layout.positions, layout.axes).T


def _decoder6(layout: Layout, model: str) -> np.ndarray:
    if str(model) not in MODELS:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}")
    return decoder(layout, str(model))[:6]


def estimation_errors(layout: Layout, model: str, inst: Installation, states: MotionStates) -> np.ndarray:
    """e = D6 (A - k) - x: error of (f [m/s^2], alpha [rad/s^2]) per sample and state, shape (K, S, 6)."""
    d6 = _decoder6(layout, model)
    a = true_readings(layout, inst, states) - _known_rate_terms(layout, model, states)[None]
    return np.einsum("jn,ksn->ksj", d6, a) - states.truth()[None]
