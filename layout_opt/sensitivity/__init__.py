"""Installation-error sensitivity of an accelerometer array: error model, excitations, first-order
analytic figures, a vectorised Monte-Carlo and a CasADi objective (pure numerics, no I/O).

Modules (every public name is re-exported here):

* :mod:`.error_model`: :class:`ErrorModel`, the tangent frame, perturbed axes, :class:`Installation`
  and its seeded draws;
* motion states (excitations): :class:`MotionStates` and its constructors live in the core,
  :mod:`layout_opt.model.motion` (one motion type and one gravity constant, G0 = 9.80665 m/s^2, for the
  whole package), and are re-exported here;
* :mod:`.readings`: exact perturbed readings and the nominal decoder's estimate errors;
* :mod:`.analytic`: first order and the rigorous bound on its remainder;
* :mod:`.montecarlo`: the vectorised Monte-Carlo;
* :mod:`.objective`: the CasADi objective of the optimiser (built on :mod:`layout_opt.model.kernel`);
* :mod:`.setup`: :class:`SensitivitySetup` and :func:`setup_from_dict` (a validated section -> setup).

The error model (per single-axis accelerometer i, all independent, zero mean)
--------------------------------------------------------------------------------
* position error dr_i, three components, each uniform on +-delta_r or normal with sigma delta_r;
* axis error: two small angles (alpha_i, beta_i), uniform on +-delta_theta or normal. They act in the
  tangent frame of the sensor::

      t1 = (r^ x u) / |r^ x u|      (r^ = r / |r|; fallback when r = 0 or u || r, see tangent_frame)
      t2 = u x t1

  For the usual surface mount (u perpendicular to r) t1 = r^ x u lies in the mounting (tangent) plane
  and t2 = r^ is its normal: alpha_i is the error *in the sensitive-axis plane* (u turns about the
  mounting normal, staying in the plane) and beta_i the error *out of it* (u tilts toward r^), as in the
  paper's Section III. The perturbed axis is the exact rotation of u by the angle
  theta = sqrt(alpha^2 + beta^2) toward v = alpha t1 + beta t2 (the exponential map of the sphere)::

      u~ = cos(theta) u + sin(theta)/theta v          (|u~| = 1 exactly)

* optional scale-factor error k_i (relative) and bias b_i [m/s^2] with the same distribution family.

True reading and estimate error
-------------------------------
A_i = (1 + k_i) u~_i . s(r_i + dr_i) + b_i with the exact field s(r) = f + G r,
G = [alpha]x + [w]x^2 (no linearisation). The decoder is the NOMINAL least-squares decoder
D = :func:`layout_opt.model.decoder` of the chosen model; its first six rows D6 give f = p'' + g
[m/s^2] and alpha = w' [rad/s^2]. Model "6" is handed the true angular rate (its nominal rate terms
q_i . m(w) are subtracted before decoding); models 9/11/12 estimate their rate terms. The error is

    e = D6 (A - k) - x,    x = (f, alpha),   k_i = q_i . m(w) for model 6, 0 otherwise.

Linear algebra used throughout: with z = (f, vec G) (12 numbers, vec column-major) every reading is
linear in z, A_i = [u~_i, vec(u~_i r~_i^T)] . z, because u^T G r = vec(u r^T) . vec(G).

First order (docs/math.md, verified in tests against Monte-Carlo)
-----------------------------------------------------------------
dA_i = du_i . s_i + u_i^T G dr_i + k_i (u_i . s_i) + b_i + O(2), du_i = alpha t1 + beta t2, so with
per-angle variance v_t, per-component position variance v_r (uniform on +-d: d^2/3; normal: d^2)::

    E[dA_i^2] = v_t |s_i - (u_i.s_i) u_i|^2 + v_r |G^T u_i|^2 + v_k (u_i.s_i)^2 + v_b
    E|e_f|^2  = |b_f|^2 + sum_i |D_f[:, i]|^2 E[dA_i^2]      (likewise for alpha)

where b = D6 (A_nom - k) - x is the misspecification bias of the model (zero for a valid model). Over a
set of motion states the figures are averaged over the states; averages only need the moments
Z = mean_s z z^T and Gamma = mean_s G G^T, which is what the CasADi objective uses.
"""

from __future__ import annotations

from ..model.constants import G0
from ..model.motion import MotionStates, concatenate_states, constant_states, sinusoidal_states, with_gravity
from .analytic import FirstOrderResult, first_order, first_order_remainder_bound
from .error_model import (
    DISTRIBUTIONS,
    ErrorModel,
    Installation,
    draw_installation,
    perturbed_axes,
    tangent_frame,
)
from .error_model import _cos_sinc as _cos_sinc  # private, re-exported for the tests
from .montecarlo import MonteCarloResult, monte_carlo
from .montecarlo import _chunk_size as _chunk_size  # private, for the benchmark
from .montecarlo import _MCKernel as _MCKernel  # private, for the tests and the benchmark
from .objective import sensitivity_function, sensitivity_objective
from .readings import _known_rate_terms as _known_rate_terms  # private, for the benchmark
from .readings import estimation_errors, nominal_readings, reading_errors, true_readings
from .setup import SensitivitySetup, setup_from_dict

__all__ = [
    "G0",
    "DISTRIBUTIONS",
    "ErrorModel",
    "MotionStates",
    "Installation",
    "MonteCarloResult",
    "FirstOrderResult",
    "SensitivitySetup",
    "concatenate_states",
    "constant_states",
    "sinusoidal_states",
    "with_gravity",
    "tangent_frame",
    "perturbed_axes",
    "draw_installation",
    "true_readings",
    "nominal_readings",
    "reading_errors",
    "estimation_errors",
    "monte_carlo",
    "first_order",
    "first_order_remainder_bound",
    "sensitivity_function",
    "sensitivity_objective",
    "setup_from_dict",
]
