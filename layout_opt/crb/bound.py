"""The Cramér-Rao bound of (f, alpha, omega), its rank, the unidentifiable directions and two indices.

With the whitened Jacobian Phi_w = W^(1/2) Phi (rows phi_i / sigma_i, :mod:`layout_opt.crb.fisher`) the
Fisher information is I = Phi_w^T Phi_w. Everything numerical is done on the dimensionless matrix

    Phi_s = sigma_ref Phi_w G,   G = diag(1, 1, 1, 1/a, 1/a, 1/a, 1/(a w_s), 1/(a w_s), 1/(a w_s)),
    M = Phi_s^T Phi_s,           I = G^-1 M G^-1 / sigma_ref^2,

with w_s = |omega| (single sample; the largest |omega(t_k)| over a window; 1 where omega vanishes) and
sigma_ref = (mean_i sigma_i^-2)^(-1/2) (the equal-noise level with the same total information; sigma
itself when all sensors are alike). G only rescales, so the rank and the null space are those of I, and
the singular-value test (s > rtol * max(1, s_max), as in :mod:`layout_opt.model.indices`) decides them on
dimensionless columns.

Bound of a linear function c^T theta: it is identifiable iff c lies in range(I) (iff G c lies in
range(M)), and then its bound is c^T I^- c for any generalised inverse, here I^- = sigma_ref^2 G M^+ G.
So a rank-deficient I still bounds what it identifies; a group (f, alpha, omega or omega at the window
end, L theta with L = [0, t_end I, I]) has a finite bound iff all three rows of L are identifiable.

Indices (dimensionless):

    tau_f_alpha = (tr CRB_f + a^2 tr CRB_alpha) / sigma_ref^2     (= GDOP^2 of model 6 when omega is known)
    omega_index = a^2 |omega|^2 tr CRB_omega / sigma_ref^2        (depends only on the direction of omega)

The unidentifiable directions are the null space of I written in the scaled coordinates
(f, a alpha, a w_s omega) (the coordinates of M, whose null space is G^-1 null(I)), in reduced row
echelon form, each normalised, so that a structural blindness reads as a single parameter name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model import Layout
from .fisher import PARAMETERS, WINDOW_PARAMETERS, sample_times, sensor_rows, window_rows

__all__ = ["DEFAULT_SIGMA", "DEFAULT_RTOL", "Window", "CRBResult", "crb", "crb_arrays", "noise_vector",
           "describe_direction", "rate_coupling"]

DEFAULT_SIGMA = 0.01  # reading noise [m/s^2]
DEFAULT_RTOL = 1e-9


def _vec3(v, what: str) -> np.ndarray:
    a = np.array(v, dtype=float).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be three finite numbers, got {v!r}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class Window:
    """K samples at ``rate`` [Hz] (t_k = k / rate), constant alpha [rad/s^2], omega(t) = omega0 + alpha t."""

    samples: int
    rate: float
    alpha: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        if isinstance(self.samples, bool) or int(self.samples) != self.samples or self.samples < 1:
            raise ValueError(f"samples must be a positive integer, got {self.samples!r}")
        if not (math.isfinite(float(self.rate)) and float(self.rate) > 0):
            raise ValueError(f"rate must be a positive frequency in Hz, got {self.rate!r}")
        object.__setattr__(self, "samples", int(self.samples))
        object.__setattr__(self, "rate", float(self.rate))
        object.__setattr__(self, "alpha", _vec3(self.alpha, "alpha"))

    @property
    def times(self) -> np.ndarray:
        """Sample times t_k [s], shape (K,)."""
        return sample_times(self.samples, self.rate)

    @property
    def t_end(self) -> float:
        """Time of the last sample (K - 1) / rate [s]."""
        return (self.samples - 1) / self.rate


@dataclass(frozen=True, eq=False)
class CRBResult:
    """The bound of one motion state (single sample or window) for one layout.

    Attributes
    ----------
    parameters : tuple of str
        Names of theta (f, alpha, omega) or, for a window, (f, alpha, omega0).
    omega : ndarray (3,)
        omega [rad/s] (single sample) or omega0 (window).
    omega_end : ndarray (3,)
        The rate whose bound is ``crb_omega``: omega, or omega(t_end) for a window.
    window : Window or None
    size : float
        a [m].
    sigma : ndarray (N,)
        Reading noise sigma_i [m/s^2]; ``sigma_ref`` the reference level of the indices.
    fisher : ndarray (9, 9)
        I in SI units.
    rank : int
        Numerical rank of I (of the scaled whitened Jacobian).
    singular_values : tuple of float
        Of the scaled whitened Jacobian Phi_s, largest first.
    identifiable : tuple of bool
        Per parameter.
    null_space : ndarray (9, k)
        Orthogonal complement of the identifiable directions, scaled coordinates (module notes).
    crb : ndarray (9, 9)
        Bound of theta in SI units; NaN in the rows and columns of unidentifiable parameters.
    crb_f, crb_alpha, crb_omega : ndarray (3, 3) or None
        Group bounds [m^2/s^4], [rad^2/s^4], [rad^2/s^2] (omega at ``omega_end``); None when the group is
        not identifiable.
    trace_f, trace_alpha, trace_omega : float
        Their traces (inf when not identifiable).
    tau_f_alpha, omega_index : float
        The dimensionless indices (inf when not defined).
    tau_f_alpha_known_omega : float
        tau_f_alpha with omega (omega0) known: the model-6 value (GDOP^2 for equal noise).
    """

    parameters: tuple[str, ...]
    omega: np.ndarray
    omega_end: np.ndarray
    window: Window | None
    size: float
    sigma: np.ndarray
    sigma_ref: float
    fisher: np.ndarray
    rank: int
    singular_values: tuple[float, ...]
    identifiable: tuple[bool, ...]
    null_space: np.ndarray
    crb: np.ndarray
    crb_f: np.ndarray | None
    crb_alpha: np.ndarray | None
    crb_omega: np.ndarray | None
    trace_f: float
    trace_alpha: float
    trace_omega: float
    tau_f_alpha: float
    omega_index: float
    tau_f_alpha_known_omega: float

    @property
    def f_identifiable(self) -> bool:
        return self.crb_f is not None

    @property
    def alpha_identifiable(self) -> bool:
        return self.crb_alpha is not None

    @property
    def omega_identifiable(self) -> bool:
        """The whole rate vector (at the window end) has a finite bound."""
        return self.crb_omega is not None

    @property
    def sign_ambiguous(self) -> bool:
        """+omega and -omega explain the readings equally well: always for one sample (h is even in omega),
        and for a window with alpha = 0 (omega constant) or a single sample."""
        if self.window is None:
            return True
        return self.window.samples < 2 or not np.any(self.window.alpha)

    def unidentifiable_directions(self, *, tol: float = 1e-9) -> list[dict[str, float]]:
        """The null space as {parameter name: coefficient} (non-zero ones only), scaled coordinates."""
        out = []
        for v in self.null_space.T:
            out.append({nm: float(x) for nm, x in zip(self.parameters, v, strict=True) if abs(x) > tol})
        return out


def describe_direction(direction: dict[str, float], *, digits: int = 3) -> str:
    """'omega_x' or '0.707 alpha_z - 0.707 omega_y' for a direction from :meth:`CRBResult.unidentifiable_directions`."""
    items = list(direction.items())
    if len(items) == 1:
        return items[0][0]
    parts = []
    for k, (nm, x) in enumerate(items):
        mag = f"{abs(x):.{digits}g} {nm}"
        parts.append(("-" if x < 0 else "") + mag if k == 0 else ("- " if x < 0 else "+ ") + mag)
    return " ".join(parts)


def noise_vector(sigma, n: int) -> np.ndarray:
    """sigma as an (N,) array of positive finite noise levels [m/s^2] (a scalar is broadcast)."""
    s = np.array(sigma, dtype=float)
    if s.ndim == 0:
        s = np.full(n, float(s))
    if s.shape != (n,):
        raise ValueError(f"sigma must be a number or {n} numbers (one per sensor), got shape {s.shape}")
    if not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError(f"every sigma must be a positive noise level in m/s^2, got {s.tolist()}")
    return s


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _rref_rows(b: np.ndarray, tol: float = 1e-10) -> np.ndarray:
    """Reduced row echelon form of the rows of ``b`` (k x n), each row then normalised, pivot positive."""
    b = np.array(b, dtype=float)
    k, n = b.shape
    row = 0
    for col in range(n):
        if row >= k:
            break
        piv = row + int(np.argmax(np.abs(b[row:, col])))
        if abs(b[piv, col]) <= tol:
            continue
        b[[row, piv]] = b[[piv, row]]
        b[row] /= b[row, col]
        for r in range(k):
            if r != row:
                b[r] -= b[r, col] * b[row]
        row += 1
    b[np.abs(b) < tol] = 0.0
    norms = np.linalg.norm(b, axis=1, keepdims=True)
    return b / np.where(norms == 0, 1.0, norms)


def crb_arrays(positions, axes, omega, *, size: float, sigma=DEFAULT_SIGMA, window: Window | None = None,
               rtol: float = DEFAULT_RTOL) -> CRBResult:
    """The Cramér-Rao bound of (f, alpha, omega) for positions (N, 3) [m], unit axes (N, 3), size a [m].

    Parameters
    ----------
    omega : (3,)
        omega [rad/s], or omega0 (at t = 0) with a ``window``.
    sigma : float or (N,)
        Reading noise [m/s^2] (per sensor where given).
    window : Window, optional
        K samples with omega(t) = omega0 + alpha t; default one sample.
    rtol : float
        Relative singular-value threshold of the rank (dimensionless columns).
    """
    r = np.asarray(positions, dtype=float)
    u = np.asarray(axes, dtype=float)
    n = r.shape[0]
    a = float(size)
    if not (math.isfinite(a) and a > 0):
        raise ValueError(f"size must be a positive length in metres, got {size!r}")
    w = _vec3(omega, "omega")
    s = noise_vector(sigma, n)
    sref = float(np.mean(s**-2) ** -0.5)
    weights = sref / s  # dimensionless row multipliers

    if window is None:
        w_end = w
        ws = float(np.linalg.norm(w)) or 1.0
        g = np.repeat([1.0, 1.0 / a, 1.0 / (a * ws)], 3)
        phi = sensor_rows(r, u, w, weights=weights, scales=(1.0, 1.0 / a, 1.0 / (a * ws)))
        names = PARAMETERS
        lmap = np.zeros((3, 9))
        lmap[:, 6:] = np.eye(3)
    else:
        times = window.times
        w_end = _readonly(w + window.alpha * window.t_end)
        ws = float(max(np.linalg.norm(w + window.alpha * t) for t in times)) or 1.0
        g = np.repeat([1.0, 1.0 / a, 1.0 / (a * ws)], 3)
        phi = np.concatenate(window_rows(r, u, w, window.alpha, times, weights=weights,
                                         scales=(1.0, 1.0 / a, 1.0 / (a * ws))), axis=0)
        names = WINDOW_PARAMETERS
        lmap = np.zeros((3, 9))
        lmap[:, 3:6] = window.t_end * np.eye(3)
        lmap[:, 6:] = np.eye(3)

    _, sv, vt = np.linalg.svd(phi, full_matrices=True)
    rank = int(np.sum(sv > rtol * max(1.0, float(sv[0]) if sv.size else 0.0)))
    vr = vt[:rank].T  # orthonormal basis of range(M) (= row space of Phi_s)
    m_pinv = vr @ np.diag(1.0 / sv[:rank] ** 2) @ vr.T
    null = _rref_rows(vt[rank:]).T if rank < 9 else np.zeros((9, 0))

    def identifiable_rows(c: np.ndarray) -> bool:
        cs = c * g  # G c, rows
        resid = cs - (cs @ vr) @ vr.T
        return bool(np.all(np.linalg.norm(resid, axis=-1) <= 1e-6 * np.maximum(np.linalg.norm(cs, axis=-1), 1e-300)))

    def bound(c: np.ndarray) -> np.ndarray | None:
        if not identifiable_rows(c):
            return None
        cs = c * g
        out = sref**2 * cs @ m_pinv @ cs.T
        return _readonly(0.5 * (out + out.T))

    eye = np.eye(9)
    ident = tuple(identifiable_rows(eye[k:k + 1]) for k in range(9))
    full = sref**2 * (g[:, None] * m_pinv * g[None, :])
    bad = ~np.array(ident)
    full[bad, :] = np.nan
    full[:, bad] = np.nan

    crb_f = bound(eye[0:3])
    crb_alpha = bound(eye[3:6])
    crb_omega = bound(lmap)
    tr = [float(np.trace(c)) if c is not None else math.inf for c in (crb_f, crb_alpha, crb_omega)]
    tau = (tr[0] + a**2 * tr[1]) / sref**2
    wn2 = float(np.dot(w_end, w_end))
    omega_index = a**2 * wn2 * tr[2] / sref**2 if crb_omega is not None else math.inf

    m6 = (phi.T @ phi)[:6, :6]
    s6 = np.linalg.eigvalsh(m6)
    tau6 = float(np.trace(np.linalg.inv(m6))) if s6[0] > rtol**2 * max(1.0, s6[-1]) else math.inf

    fisher_si = (phi.T @ phi) / (sref**2 * g[:, None] * g[None, :])
    return CRBResult(
        parameters=names,
        omega=w,
        omega_end=_readonly(w_end),
        window=window,
        size=a,
        sigma=_readonly(s),
        sigma_ref=sref,
        fisher=_readonly(fisher_si),
        rank=rank,
        singular_values=tuple(float(x) for x in sv),
        identifiable=ident,
        null_space=_readonly(null),
        crb=_readonly(full),
        crb_f=crb_f,
        crb_alpha=crb_alpha,
        crb_omega=crb_omega,
        trace_f=tr[0],
        trace_alpha=tr[1],
        trace_omega=tr[2],
        tau_f_alpha=float(tau),
        omega_index=float(omega_index),
        tau_f_alpha_known_omega=tau6,
    )


def crb(layout: Layout, omega, *, sigma=DEFAULT_SIGMA, window: Window | None = None,
        rtol: float = DEFAULT_RTOL) -> CRBResult:
    """:func:`crb_arrays` of a :class:`~layout_opt.model.Layout` (a = ``layout.size``)."""
    return crb_arrays(layout.positions, layout.axes, omega, size=layout.size, sigma=sigma, window=window, rtol=rtol)


def rate_coupling(layout: Layout, *, sigma=DEFAULT_SIGMA) -> np.ndarray:
    """J_s^T W_s Q_s (6 x 6, dimensionless): the coupling of the (f, alpha) columns to the rate columns.

    J_s = [u, (r x u)/a], Q_s = the six rate-product columns / a (model 12), W_s = diag(sigma_ref^2 /
    sigma_i^2). CRB(f, alpha) equals its model-6 value for every omega iff this matrix vanishes
    (docs/crb.md): the omega columns S_i omega = Q^T dm/domega span a subspace of span(Q) for every
    omega, and together they span all of it.
    """
    from ..model import nuisance_columns, six_columns

    s = noise_vector(sigma, layout.n)
    w = np.mean(s**-2) ** -1 / s**2
    return six_columns(layout).T @ (w[:, None] * nuisance_columns(layout, "12"))
