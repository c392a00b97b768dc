"""Installation-error sensitivity of an accelerometer array: error model, excitations, first-order
analytic figures, a vectorised Monte-Carlo and a CasADi objective (pure numerics, no I/O).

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
------------------------------------------------------------
dA_i = du_i . s_i + u_i^T G dr_i + k_i (u_i . s_i) + b_i + O(2), du_i = alpha t1 + beta t2, so with
per-angle variance v_t, per-component position variance v_r (uniform on +-d: d^2/3; normal: d^2)::

    E[dA_i^2] = v_t |s_i - (u_i.s_i) u_i|^2 + v_r |G^T u_i|^2 + v_k (u_i.s_i)^2 + v_b
    E|e_f|^2  = |b_f|^2 + sum_i |D_f[:, i]|^2 E[dA_i^2]      (likewise for alpha)

where b = D6 (A_nom - k) - x is the misspecification bias of the model (zero for a valid model). Over a
set of motion states the figures are averaged over the states; averages only need the moments
Z = mean_s z z^T and Gamma = mean_s G G^T, which is what the CasADi objective uses.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .model import MODELS, Layout, decoder, kernel, rate_coefficients, specific_force_field

__all__ = [
    "GRAVITY",
    "DISTRIBUTIONS",
    "ErrorModel",
    "MotionStates",
    "Installation",
    "MonteCarloResult",
    "FirstOrderResult",
    "SensitivitySetup",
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
]

GRAVITY = 9.81  # [m/s^2], the value
DISTRIBUTIONS = ("uniform", "normal")
_EPS_FRAME = 1e-9


# ----------------------------------------------------------------------------------------------------
# Error model and motion states
# ----------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ErrorModel:
    """Installation-error magnitudes of every accelerometer (independent, zero mean).

    Parameters
    ----------
    position : float
        delta_r [m]: half-width (uniform) or sigma (normal) of each position component.
    axis : float
        delta_theta [rad]: half-width or sigma of each of the two axis angles (alpha_i, beta_i).
    distribution : {"uniform", "normal"}
    scale_factor : float
        Relative scale-factor error half-width / sigma (0: none).
    bias : float
        Bias half-width / sigma [m/s^2] (0: none).
    """

    position: float = 1e-3
    axis: float = 0.01
    distribution: str = "uniform"
    scale_factor: float = 0.0
    bias: float = 0.0

    def __post_init__(self) -> None:
        for name in ("position", "axis", "scale_factor", "bias"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"{name} error must be a non-negative finite number, got {v!r}")
            object.__setattr__(self, name, float(v))
        if self.distribution not in DISTRIBUTIONS:
            raise ValueError(f"distribution must be one of {', '.join(DISTRIBUTIONS)}, got {self.distribution!r}")

    @property
    def variance_factor(self) -> float:
        """Variance per unit magnitude squared: 1/3 (uniform on +-d), 1 (normal, sigma d)."""
        return 1.0 / 3.0 if self.distribution == "uniform" else 1.0

    def variances(self) -> tuple[float, float, float, float]:
        """(v_r [m^2], v_t [rad^2], v_k [1], v_b [m^2/s^4]): variance of one component of each error."""
        c = self.variance_factor
        return (c * self.position**2, c * self.axis**2, c * self.scale_factor**2, c * self.bias**2)

    @property
    def has_scale_or_bias(self) -> bool:
        return self.scale_factor > 0 or self.bias > 0

    def replace(self, **kw) -> ErrorModel:
        d = {k: getattr(self, k) for k in ("position", "axis", "distribution", "scale_factor", "bias")}
        d.update(kw)
        return ErrorModel(**d)


@dataclass(frozen=True, eq=False)
class MotionStates:
    """S motion states of the body: specific force f = p'' + g [m/s^2], angular acceleration alpha = w'
    [rad/s^2] and angular velocity w [rad/s], each shape (S, 3); optional sample times [s], shape (S,).
    """

    specific_force: np.ndarray
    angular_acceleration: np.ndarray
    angular_velocity: np.ndarray
    times: np.ndarray | None = None
    label: str = ""

    def __post_init__(self) -> None:
        arrs = []
        for name in ("specific_force", "angular_acceleration", "angular_velocity"):
            a = np.array(getattr(self, name), dtype=float)
            if a.ndim == 1:
                a = a[None, :]
            if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
                raise ValueError(f"{name} must have shape (S, 3) with S >= 1, got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be finite")
            arrs.append(a)
        s = arrs[0].shape[0]
        if any(a.shape[0] != s for a in arrs):
            raise ValueError(f"state arrays disagree in length: {[a.shape[0] for a in arrs]}")
        for name, a in zip(("specific_force", "angular_acceleration", "angular_velocity"), arrs, strict=True):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        if self.times is not None:
            t = np.array(self.times, dtype=float).reshape(-1)
            if t.shape != (s,):
                raise ValueError(f"times must have shape ({s},), got {t.shape}")
            t.setflags(write=False)
            object.__setattr__(self, "times", t)

    @property
    def n(self) -> int:
        """Number of states S."""
        return int(self.specific_force.shape[0])

    def rate_matrices(self) -> np.ndarray:
        """G_s = [alpha_s]x + [w_s]x^2 = [alpha_s]x + w_s w_s^T - |w_s|^2 I, shape (S, 3, 3) [1/s^2]."""
        a, w = self.angular_acceleration, self.angular_velocity
        g = np.einsum("si,sj->sij", w, w) - np.einsum("si,si->s", w, w)[:, None, None] * np.eye(3)
        g[:, 0, 1] -= a[:, 2]
        g[:, 0, 2] += a[:, 1]
        g[:, 1, 0] += a[:, 2]
        g[:, 1, 2] -= a[:, 0]
        g[:, 2, 0] -= a[:, 1]
        g[:, 2, 1] += a[:, 0]
        return g

    def z_vectors(self) -> np.ndarray:
        """z_s = (f_s, vec G_s) with vec column-major (index 3 + 3 j + c holds G[c, j]), shape (S, 12)."""
        g = self.rate_matrices()
        return np.concatenate([self.specific_force, np.transpose(g, (0, 2, 1)).reshape(self.n, 9)], axis=1)

    def truth(self) -> np.ndarray:
        """x_s = (f_s, alpha_s), shape (S, 6)."""
        return np.concatenate([self.specific_force, self.angular_acceleration], axis=1)

    def rate_products(self) -> np.ndarray:
        """m(w_s) = (wx^2, wy^2, wz^2, wx wy, wx wz, wy wz), shape (S, 6)."""
        w = self.angular_velocity
        return np.stack([w[:, 0] ** 2, w[:, 1] ** 2, w[:, 2] ** 2, w[:, 0] * w[:, 1], w[:, 0] * w[:, 2],
                         w[:, 1] * w[:, 2]], axis=1)

    def moments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Z = mean_s z z^T (12, 12), z_bar = mean_s z (12,), Gamma = mean_s G G^T (3, 3))."""
        z = self.z_vectors()
        g = self.rate_matrices()
        return z.T @ z / self.n, z.mean(axis=0), np.einsum("sij,skj->ik", g, g) / self.n


def constant_states(states) -> MotionStates:
    """Constant motion states from a sequence of (f, alpha, w) triples (w may be omitted: zero)."""
    f, a, w = [], [], []
    for st in states:
        st = tuple(st)
        f.append(st[0])
        a.append(st[1])
        w.append(st[2] if len(st) > 2 and st[2] is not None else (0.0, 0.0, 0.0))
    return MotionStates(np.array(f, float), np.array(a, float), np.array(w, float), label="constant")


def sinusoidal_states(
    *,
    linear_amplitude=(0.1, 0.5, 0.2),
    angular_amplitude=(10.0, 5.0, 5.0),
    frequency: float = 1.0,
    duration: float | None = None,
    steps: int = 100,
    initial_rate=(0.0, 0.0, 0.0),
    endpoint: bool = False,
) -> MotionStates:
    """The paper's time-domain excitation (Section III): 1 Hz sinusoids sampled at ``steps`` times.

    f(t) = A_f sin(2 pi nu t) [m/s^2], alpha(t) = A_a sin(2 pi nu t) [rad/s^2] and the rate integrated
    from alpha: w(t) = w0 + A_a (1 - cos(2 pi nu t)) / (2 pi nu) [rad/s]. Default duration: one period
    (samples equally spaced without the end point, so means over states are period averages).
    """
    if not (math.isfinite(frequency) and frequency > 0):
        raise ValueError(f"frequency must be positive, got {frequency!r}")
    if duration is None:
        duration = 1.0 / frequency
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration!r}")
    if int(steps) < 1:
        raise ValueError(f"steps must be >= 1, got {steps!r}")
    t = np.linspace(0.0, duration, int(steps), endpoint=endpoint)
    om = 2.0 * math.pi * frequency
    af = np.asarray(linear_amplitude, float)
    aa = np.asarray(angular_amplitude, float)
    sn = np.sin(om * t)[:, None]
    f = sn * af
    a = sn * aa
    w = np.asarray(initial_rate, float) + (1.0 - np.cos(om * t))[:, None] * aa / om
    return MotionStates(f, a, w, times=t, label=f"sinusoid {frequency:g} Hz")


def with_gravity(states: MotionStates, *, magnitude: float = GRAVITY, direction=(0.0, 0.0, 1.0)) -> MotionStates:
    """Add the gravity reaction ``magnitude`` [m/s^2] along the unit body ``direction`` to f = p'' + g.

    (An accelerometer at rest with its axis along ``direction`` reads +magnitude.)
    """
    d = np.asarray(direction, float)
    nd = float(np.linalg.norm(d))
    if nd == 0 or not math.isfinite(nd):
        raise ValueError(f"gravity direction must be a non-zero vector, got {direction!r}")
    return MotionStates(states.specific_force + magnitude * d / nd, states.angular_acceleration,
                        states.angular_velocity, times=states.times,
                        label=(states.label + " + gravity").strip())


# ----------------------------------------------------------------------------------------------------
# Geometry of the perturbation
# ----------------------------------------------------------------------------------------------------
def tangent_frame(positions: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two unit directions (t1, t2) perpendicular to each axis u_i, shape (N, 3) each.

    t1 = (r x u)/|r x u| (for u perpendicular to r: r^ x u, in the mounting plane), t2 = u x t1
    (for u perpendicular to r: r^). Where |r x u| <= 1e-9 |r| (u parallel to r, or r = 0) the
    reference is a body axis instead of r: e_x if |u_x| < 0.9, else e_y.
    """
    r = np.asarray(positions, float)
    u = np.asarray(axes, float)
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    c = np.cross(r, u)
    nc = np.linalg.norm(c, axis=1)
    ok = nc > _EPS_FRAME * np.linalg.norm(r, axis=1)
    ok &= nc > 0
    ref = np.where((np.abs(u[:, 0]) < 0.9)[:, None], np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
    cf = np.cross(ref, u)
    t1 = np.where(ok[:, None], c / np.where(ok, nc, 1.0)[:, None], cf / np.linalg.norm(cf, axis=1)[:, None])
    t2 = np.cross(u, t1)
    return t1, t2


def _cos_sinc(q: np.ndarray, qmax: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """cos(sqrt(q)) and sin(sqrt(q))/sqrt(q) for q = theta^2 >= 0 to double precision.

    Small angles (max q <= 1, the usual case) use the Taylor series in q with enough terms that the
    first omitted one, q^(m+1)/(2m+2)!, is below 1e-17 (no sqrt, sin, cos); otherwise numpy's trig.
    ``qmax`` is an upper bound of q when known (bounded draws), else computed.
    """
    if qmax is None:
        qmax = float(np.max(q)) if q.size else 0.0
    if qmax > 1.0:
        th = np.sqrt(q)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = np.where(th > 0, np.sin(th) / np.where(th > 0, th, 1.0), 1.0)
        return np.cos(th), s
    m = 1
    fact = 24.0  # (2m+2)!
    while qmax ** (m + 1) / fact > 1e-17:
        m += 1
        fact *= (2 * m + 1) * (2 * m + 2)
    # Horner in q: cos = sum (-1)^n q^n/(2n)!, sinc = sum (-1)^n q^n/(2n+1)!, n = 0..m
    cc = [(-1) ** n / math.factorial(2 * n) for n in range(m + 1)]
    sc = [(-1) ** n / math.factorial(2 * n + 1) for n in range(m + 1)]
    c = np.full_like(q, cc[m])
    s = np.full_like(q, sc[m])
    for n in range(m - 1, -1, -1):
        c *= q
        c += cc[n]
        s *= q
        s += sc[n]
    return c, s


def perturbed_axes(axes: np.ndarray, t1: np.ndarray, t2: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """u~ = cos(theta) u + sin(theta)/theta (alpha t1 + beta t2), theta = |(alpha, beta)|.

    Parameters
    ----------
    axes, t1, t2 : ndarray, shape (N, 3)
    angles : ndarray, shape (..., N, 2)
        (alpha_i, beta_i) [rad].

    Returns
    -------
    ndarray, shape (..., N, 3), unit vectors.
    """
    al, be = angles[..., 0], angles[..., 1]
    c, s = _cos_sinc(al * al + be * be)
    v = al[..., None] * t1 + be[..., None] * t2
    return c[..., None] * axes + s[..., None] * v


@dataclass(frozen=True, eq=False)
class Installation:
    """K realisations of the installation errors of N accelerometers.

    Attributes
    ----------
    position : ndarray, shape (K, N, 3)
        dr [m].
    angles : ndarray, shape (K, N, 2)
        (alpha, beta) [rad] in the tangent frame of :func:`tangent_frame`.
    scale : ndarray, shape (K, N)
        Relative scale-factor errors.
    bias : ndarray, shape (K, N)
        Biases [m/s^2].
    """

    position: np.ndarray
    angles: np.ndarray
    scale: np.ndarray
    bias: np.ndarray

    def __post_init__(self) -> None:
        p = np.asarray(self.position, float)
        if p.ndim != 3 or p.shape[2] != 3:
            raise ValueError(f"position errors must have shape (K, N, 3), got {p.shape}")
        k, n = p.shape[:2]
        for name, shape in (("angles", (k, n, 2)), ("scale", (k, n)), ("bias", (k, n))):
            a = np.asarray(getattr(self, name), float)
            if a.shape != shape:
                raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
            object.__setattr__(self, name, a)
        object.__setattr__(self, "position", p)

    @property
    def samples(self) -> int:
        return int(self.position.shape[0])

    @classmethod
    def single(cls, n: int, *, position=None, angles=None, scale=None, bias=None) -> Installation:
        """One realisation (K = 1) from per-sensor arrays (missing ones zero)."""
        z3 = np.zeros((1, n, 3))
        return cls(
            z3 if position is None else np.asarray(position, float).reshape(1, n, 3),
            np.zeros((1, n, 2)) if angles is None else np.asarray(angles, float).reshape(1, n, 2),
            np.zeros((1, n)) if scale is None else np.asarray(scale, float).reshape(1, n),
            np.zeros((1, n)) if bias is None else np.asarray(bias, float).reshape(1, n),
        )

    def only(self, *, position: bool = True, axis: bool = True) -> Installation:
        """The same realisation with the position and/or axis errors zeroed (scale/bias kept)."""
        return Installation(self.position if position else np.zeros_like(self.position),
                            self.angles if axis else np.zeros_like(self.angles), self.scale, self.bias)


def draw_installation(errors: ErrorModel, n: int, samples: int, rng) -> Installation:
    """Draw ``samples`` realisations for ``n`` sensors from ``errors`` with a seeded generator.

    ``rng`` is a :class:`numpy.random.Generator` or a seed. Draw order: one (samples, n, 7) block of
    unit draws (uniform on [-1, 1) or standard normal) scaled by (dr x3, theta x2, k, b).
    """
    gen = np.random.default_rng(rng)
    shape = (int(samples), int(n), 7)
    x = gen.uniform(-1.0, 1.0, size=shape) if errors.distribution == "uniform" else gen.standard_normal(shape)
    x *= np.array([errors.position] * 3 + [errors.axis] * 2 + [errors.scale_factor, errors.bias])
    return Installation(x[..., 0:3], x[..., 3:5], x[..., 5], x[..., 6])


# ----------------------------------------------------------------------------------------------------
# Readings and decoding (reference implementation, direct field evaluation)
# ----------------------------------------------------------------------------------------------------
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


# ----------------------------------------------------------------------------------------------------
# Results
# ----------------------------------------------------------------------------------------------------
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


# ----------------------------------------------------------------------------------------------------
# First order
# ----------------------------------------------------------------------------------------------------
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
    """First-order expected squared estimate errors (module docstring), averaged over ``states``."""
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


# ----------------------------------------------------------------------------------------------------
# Monte-Carlo (vectorised over samples x sensors x states)
# ----------------------------------------------------------------------------------------------------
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
        The nominal array, the decoding model ("6", "9", "11", "12"), the error model, the motion states.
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
        Means over samples and states of |e_f|^2 and |e_alpha|^2 with standard errors computed from
        the K per-sample state means (samples are independent; states are not).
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


# ----------------------------------------------------------------------------------------------------
# Objective for the optimiser (CasADi SX: exact derivatives)
# ----------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SensitivitySetup:
    """Everything the sensitivity objective needs, without YAML (see config.sensitivity.SensitivitySpec).

    Parameters
    ----------
    errors : ErrorModel
    states : MotionStates
    model : str
        Decoding model.
    method : {"analytic", "saa"}
        First-order closed form, or a sample-average approximation over ``saa_samples`` fixed draws
        (common random numbers from ``seed``: deterministic and smooth).
    saa_samples : int
    seed : int
    weights : (float, float)
        (w_linear, w_angular) of the scalar objective w_l mse_linear + w_a a^2 mse_angular.
    samples : int
        Monte-Carlo samples for reports (the CLI).
    """

    errors: ErrorModel
    states: MotionStates
    model: str = "9"
    method: str = "analytic"
    saa_samples: int = 64
    seed: int = 0
    weights: tuple[float, float] = (1.0, 1.0)
    samples: int = 4000

    def __post_init__(self) -> None:
        if str(self.model) not in MODELS:
            raise ValueError(f"unknown model {self.model!r}; expected one of {', '.join(MODELS)}")
        if self.method not in ("analytic", "saa"):
            raise ValueError(f"method must be 'analytic' or 'saa', got {self.method!r}")
        if int(self.saa_samples) < 1:
            raise ValueError(f"saa_samples must be >= 1, got {self.saa_samples!r}")
        object.__setattr__(self, "model", str(self.model))


def _sx_cross(a, b):
    """a x b of two 3 x 1 CasADi columns (the kernel's row-wise cross product on 1 x 3 rows)."""
    return kernel.cross_rows(a.T, b.T).T


def _sx_frame(r, u):
    """tangent_frame for one sensor, symbolic, with the same branches (casadi.if_else)."""
    import casadi as ca

    c = _sx_cross(r, u)
    nc = ca.sqrt(ca.sumsqr(c))
    nr = ca.sqrt(ca.sumsqr(r))
    ref = ca.if_else(ca.fabs(u[0]) < 0.9, ca.DM([1, 0, 0]), ca.DM([0, 1, 0]))
    cf = _sx_cross(ref, u)
    ok = ca.logic_and(nc > _EPS_FRAME * nr, nc > 0)
    t1 = ca.if_else(ok, c / ca.if_else(ok, nc, 1.0), cf / ca.sqrt(ca.sumsqr(cf)))
    return t1, _sx_cross(u, t1)


def sensitivity_function(n: int, size: float, model: str | None, spec, *, ridge: float = 0.0):
    """The installation-error objective as a :class:`casadi.Function` built in SX (exact derivatives).

    ``f(positions (N, 3) [m], axes (N, 3)) -> (mse_linear [m^2/s^4], mse_angular_a2 [m^2/s^4])`` where
    mse_angular_a2 = a^2 E|e_alpha|^2 (a = ``size``), both means over the setup's motion states.
    Axes are normalised inside. The decoder is D = solve(H^T H, H^T) with H scaled by 1/a (requires
    full column rank; ``ridge`` > 0 solves (H^T H + ridge diag(0_6, I)) instead, i.e. regularises the
    nuisance block only, which keeps the (f, alpha) rows finite where the rate terms are not all
    identifiable, e.g. models 11/12 on the paper's symmetric layout; their error is O(ridge)).
    ``spec`` is a :class:`SensitivitySetup` (or anything with ``to_setup()``, e.g.
    the YAML spec); ``model=None`` takes the setup's model.

    method "analytic": the first-order closed form with state moments Z, Gamma (module docstring),
    including the misspecification bias tr(L Z L^T), L = D6 (R - K) - E.
    method "saa": the exact perturbed readings for ``saa_samples`` fixed draws (common random numbers
    from ``seed``, drawn as :func:`draw_installation`), e_s = M z_s + c, averaged in closed form over
    the states: mean_s |e|^2 = tr(M Z M^T) + 2 c^T M z_bar + |c|^2.
    """
    import casadi as ca

    setup = spec.to_setup() if hasattr(spec, "to_setup") else spec
    model = str(model if model is not None else setup.model)
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}")
    n = int(n)
    a = float(size)
    n_nuis = len(MODELS[model].nuisance)
    if n < 6 + n_nuis:
        raise ValueError(f"model {model} needs at least {6 + n_nuis} accelerometers, got {n}")
    zmom, zbar, gam = setup.states.moments()
    zmom = ca.DM(zmom)
    zbar_dm = ca.DM(zbar)
    gam = ca.DM(gam)
    v_r, v_t, v_k, v_b = setup.errors.variances()

    pos = ca.SX.sym("positions", n, 3)
    ax = ca.SX.sym("axes", n, 3)
    rs, us = [], []
    for i in range(n):
        u0 = ax[i, :].T
        rs.append(pos[i, :].T)
        us.append(u0 / ca.sqrt(ca.sumsqr(u0)))
    h = kernel.observation_columns(pos / a, ca.horzcat(*us).T, model)  # (N, p) scaled (model.kernel)
    reg = np.zeros(6 + n_nuis)
    reg[6:] = float(ridge)
    dsc = ca.solve(h.T @ h + ca.diag(ca.DM(reg)), h.T)  # (p, N), scaled unknowns
    d6 = ca.vertcat(dsc[0:3, :], dsc[3:6, :] / a)  # physical f, alpha rows

    # E: extracts (f, alpha) from z; alpha_x = (G21 - G12)/2, ... with vec index 3 + 3 j + c = G[c, j]
    e_np = np.zeros((6, 12))
    e_np[0:3, 0:3] = np.eye(3)
    for k, (c1, j1, c2, j2) in enumerate(((2, 1, 1, 2), (0, 2, 2, 0), (1, 0, 0, 1))):
        e_np[3 + k, 3 + 3 * j1 + c1] = 0.5
        e_np[3 + k, 3 + 3 * j2 + c2] = -0.5
    emat = ca.DM(e_np)

    def reading_row(u, r, known: bool):
        """Row rho with A = rho . z; minus the known (symmetric) rate part for model 6."""
        outer = ca.vec(u @ r.T)  # column-major: index 3 j + c = u_c r_j
        if known:
            outer = ca.vec((u @ r.T - r @ u.T) / 2)  # u^T G r - u^T sym(G) r = antisymmetric part only
        return ca.horzcat(u.T, outer.T)

    known = model == "6"
    if setup.method == "analytic":
        p_rows = []
        w = []
        for i in range(n):
            u, r = us[i], rs[i]
            p_i = ca.horzcat(ca.DM.eye(3), ca.kron(r.T, ca.DM.eye(3)))  # s_i = P_i z
            s_i = p_i @ zmom @ p_i.T  # mean_s s s^T
            usu = u.T @ s_i @ u
            w.append(v_t * (ca.trace(s_i) - usu) + v_r * (u.T @ gam @ u) + v_k * usu + v_b)
            p_rows.append(reading_row(u, r, known))
        wv = ca.vertcat(*w)
        lmat = d6 @ ca.vertcat(*p_rows) - emat  # (6, 12) misspecification map
        lf, la = lmat[0:3, :], lmat[3:6, :]
        mse_l = ca.sum1(ca.sum2((d6[0:3, :] ** 2) @ wv)) + ca.trace(lf @ zmom @ lf.T)
        mse_a = ca.sum1(ca.sum2((d6[3:6, :] ** 2) @ wv)) + ca.trace(la @ zmom @ la.T)
    else:
        inst = draw_installation(setup.errors, n, setup.saa_samples, setup.seed)
        frames = [_sx_frame(rs[i], us[i]) for i in range(n)]
        mse_l = 0
        mse_a = 0
        for k in range(inst.samples):
            al, be = inst.angles[k, :, 0], inst.angles[k, :, 1]
            cth, sth = _cos_sinc(al**2 + be**2)
            rows, cvec = [], []
            for i in range(n):
                t1, t2 = frames[i]
                ut = cth[i] * us[i] + sth[i] * (al[i] * t1 + be[i] * t2)
                rt = rs[i] + ca.DM(inst.position[k, i])
                row = (1.0 + inst.scale[k, i]) * ca.horzcat(ut.T, ca.vec(ut @ rt.T).T)
                if known:  # subtract the nominal known rate terms q_i . m(w) = u^T sym(G) r
                    row = row - ca.horzcat(ca.DM.zeros(1, 3), ca.vec((us[i] @ rs[i].T + rs[i] @ us[i].T) / 2).T)
                rows.append(row)
                cvec.append(inst.bias[k, i])
            m = d6 @ ca.vertcat(*rows) - emat  # e_s = M z_s + c
            c = d6 @ ca.DM(cvec)
            for part, sl in ((0, slice(0, 3)), (1, slice(3, 6))):
                mm, cc = m[sl, :], c[sl]
                val = ca.trace(mm @ zmom @ mm.T) + 2 * cc.T @ mm @ zbar_dm + ca.sumsqr(cc)
                if part == 0:
                    mse_l = mse_l + val
                else:
                    mse_a = mse_a + val
        mse_l = mse_l / inst.samples
        mse_a = mse_a / inst.samples
    return ca.Function(
        f"sensitivity_{setup.method}_m{model}", [pos, ax], [mse_l, a**2 * mse_a],
        ["positions", "axes"], ["mse_linear", "mse_angular_a2"],
    )


def sensitivity_objective(n: int, size: float, model: str | None, spec, *, ridge: float = 0.0):
    """The scalar objective ``f(positions, axes) -> w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2`` [m^2/s^4].

    The weights (w_l, w_a) are the setup's ``weights`` (YAML ``sensitivity.objective.weights``); its
    square root is a combined RMS in m/s^2 (the angular part as the tangential acceleration error at
    radius a). Built on :func:`sensitivity_function` (same method, same exact derivatives).
    """
    import casadi as ca

    setup = spec.to_setup() if hasattr(spec, "to_setup") else spec
    f = sensitivity_function(n, size, model, setup, ridge=ridge)
    pos = ca.SX.sym("positions", int(n), 3)
    ax = ca.SX.sym("axes", int(n), 3)
    lin, ang = f(pos, ax)
    wl, wa = setup.weights
    return ca.Function("sensitivity_objective", [pos, ax], [wl * lin + wa * ang], ["positions", "axes"],
                       ["objective"])


def setup_from_dict(section: dict) -> SensitivitySetup:
    """The :class:`SensitivitySetup` of a *validated* ``sensitivity:`` section as plain data.

    ``section`` is what :class:`layout_opt.config.sensitivity.SensitivitySpec` dumps (defaults filled
    in, ``None`` values left out); the problem carries it as JSON so that it stays hashable. This is
    the one place where a section becomes errors, motion states and objective settings, used by the
    configuration layer and by the compiled objective alike (the core reads no YAML).
    """
    errors = ErrorModel(position=section["position_error"], axis=section["axis_error"],
                        distribution=section["distribution"], scale_factor=section["scale_factor_error"],
                        bias=section["bias_error"])
    parts = []
    for e in section["excitation"]:
        s = e.get("sinusoid")
        if s is not None:
            parts.append(sinusoidal_states(linear_amplitude=s["linear_amplitude"],
                                           angular_amplitude=s["angular_acceleration_amplitude"],
                                           frequency=s["frequency"], duration=s.get("duration"),
                                           steps=s["steps"], initial_rate=s["initial_angular_velocity"]))
        else:
            parts.append(constant_states([(e["specific_force"], e["angular_acceleration"],
                                           e.get("angular_velocity") or (0.0, 0.0, 0.0))]))
    if len(parts) == 1:
        states = parts[0]
    else:
        states = MotionStates(
            *[np.concatenate([np.asarray(getattr(p, k)) for p in parts], axis=0)
              for k in ("specific_force", "angular_acceleration", "angular_velocity")],
            label=" + ".join(p.label for p in parts),
        )
    if section["gravity"]:
        states = with_gravity(states, direction=section["gravity_direction"])
    obj = section["objective"]
    w = obj["weights"]
    return SensitivitySetup(errors=errors, states=states, model=str(section["model"]), method=obj["method"],
                            saa_samples=obj["saa_samples"], seed=section["seed"],
                            weights=(w["linear"], w["angular"]), samples=section["samples"])
