"""Installation-error model of an accelerometer array and its seeded draws (pure numpy).

Per single-axis accelerometer i, all independent, zero mean: a position error dr_i (three components),
two small axis angles (alpha_i, beta_i) in the tangent frame of the sensor (:func:`tangent_frame`), and
optionally a relative scale-factor error k_i and a bias b_i [m/s^2]; each uniform on +-delta or normal
with sigma delta. The perturbed axis is the exact rotation of u by theta = |(alpha, beta)| toward
v = alpha t1 + beta t2 (:func:`perturbed_axes`): u~ = cos(theta) u + sin(theta)/theta v.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["DISTRIBUTIONS", "ErrorModel", "Installation", "draw_installation", "tangent_frame", "perturbed_axes"]

DISTRIBUTIONS = ("uniform", "normal")
_EPS_FRAME = 1e-9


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
