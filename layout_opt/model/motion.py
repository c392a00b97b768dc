"""Rigid-body motion states (excitations), the one motion type of the package (numpy only, no I/O).

A state is what the body does at one instant: the specific force f = p'' + g [m/s^2] (gravity
reaction included when "on"), the angular acceleration alpha = w' [rad/s^2] and the angular velocity
w [rad/s]. Every reading of the array follows from it through the exact field
s(r) = f + alpha x r + w x (w x r) (:func:`layout_opt.model.specific_force_field`).

Constructors:

* :func:`constant_states`: a list of (f, alpha, w) triples;
* :func:`sinusoidal_states`: the seed paper's 1 Hz sinusoids (Section III), rate integrated from alpha;
* :func:`harmonic_states`: a constant rate plus a rate sinusoid, alpha its derivative, f = gravity
  plus a force sinusoid, sampled at a fixed rate (the fault-detection excitation of
  :mod:`layout_opt.redundancy`, there called ``Motion``);
* :func:`with_gravity`: add the gravity reaction G0 = 9.80665 m/s^2 (standard gravity) along a body
  direction; :func:`concatenate_states`: one set of states from several.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .constants import G0

__all__ = [
    "MotionStates",
    "constant_states",
    "sinusoidal_states",
    "harmonic_states",
    "with_gravity",
    "concatenate_states",
]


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


def _vec3(name: str, v) -> np.ndarray:
    a = np.asarray(v, dtype=float).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be three finite numbers, got {v!r}")
    return a


def harmonic_states(
    samples: int,
    *,
    w0=(0.5, -0.3, 0.8),
    w1=(1.0, 0.5, -0.7),
    a1=(2.0, -1.0, 0.5),
    gravity=(0.0, 0.0, G0),
    freq: float = 2.0,
    rate: float = 200.0,
) -> MotionStates:
    """A constant rate plus a sinusoid, sampled ``samples`` times at ``rate`` [Hz] from t = 0.

    w(t) = w0 + w1 sin(2 pi freq t) [rad/s], alpha = w' = 2 pi freq w1 cos(2 pi freq t) [rad/s^2],
    f(t) = gravity + a1 sin(2 pi freq t) [m/s^2] (``gravity``: the reaction fixed in the body, default
    G0 along +z). ``w1 = a1 = 0`` gives constant motion. The defaults are the fault-detection
    excitation of :mod:`layout_opt.redundancy` (its ``Motion()``).
    """
    w0, w1, a1, g = (_vec3(k, v) for k, v in (("w0", w0), ("w1", w1), ("a1", a1), ("gravity", gravity)))
    freq, rate = float(freq), float(rate)
    if not (freq >= 0 and rate > 0 and math.isfinite(freq) and math.isfinite(rate)):
        raise ValueError(f"freq must be >= 0 and rate > 0 [Hz], got {freq}, {rate}")
    if int(samples) < 1:
        raise ValueError(f"samples must be >= 1, got {samples!r}")
    t = np.arange(int(samples)) / rate
    ph = 2 * math.pi * freq * t
    sn, cs = np.sin(ph)[:, None], np.cos(ph)[:, None]
    w = w0 + w1 * sn
    alpha = 2 * math.pi * freq * w1 * cs
    f = g + a1 * sn
    return MotionStates(f, alpha, w, times=t, label=f"harmonic {freq:g} Hz")


def with_gravity(states: MotionStates, *, magnitude: float = G0, direction=(0.0, 0.0, 1.0)) -> MotionStates:
    """Add the gravity reaction ``magnitude`` [m/s^2] (default G0 = 9.80665, standard gravity) along the
    unit body ``direction`` to f = p'' + g.

    (An accelerometer at rest with its axis along ``direction`` reads +magnitude.)
    """
    d = np.asarray(direction, float)
    nd = float(np.linalg.norm(d))
    if nd == 0 or not math.isfinite(nd):
        raise ValueError(f"gravity direction must be a non-zero vector, got {direction!r}")
    return MotionStates(states.specific_force + magnitude * d / nd, states.angular_acceleration,
                        states.angular_velocity, times=states.times,
                        label=(states.label + " + gravity").strip())


def concatenate_states(parts: Sequence[MotionStates]) -> MotionStates:
    """One set of states from several, in order (times dropped; labels joined by " + ")."""
    parts = list(parts)
    if not parts:
        raise ValueError("expected at least one set of motion states")
    if len(parts) == 1:
        return parts[0]
    return MotionStates(
        *[np.concatenate([np.asarray(getattr(p, k)) for p in parts], axis=0)
          for k in ("specific_force", "angular_acceleration", "angular_velocity")],
        label=" + ".join(p.label for p in parts),
    )
