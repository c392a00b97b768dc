"""Fisher information of (f, alpha, omega) from one sample or a window of samples of an array.

Sensor i (position r_i [m], unit axis u_i, white Gaussian noise sigma_i [m/s^2]) reads::

    A_i = u_i . f + (r_i x u_i) . alpha + h_i(omega) + e_i,    h_i(omega) = u_i^T [omega]x^2 r_i
        = (u_i . omega)(r_i . omega) - |omega|^2 (u_i . r_i) = omega^T S_i omega / 2,
    S_i = u_i r_i^T + r_i u_i^T - 2 (u_i . r_i) I,    dh_i/domega = S_i omega.

The row of sensor i in the Jacobian Phi of the readings with respect to theta = (f, alpha, omega) is
``phi_i = [u_i^T, (r_i x u_i)^T, (S_i omega)^T]`` and the Fisher information is

    I = Phi^T W Phi = sum_i phi_i phi_i^T / sigma_i^2                           (9 x 9, SI units).

Window: K samples at times t_k = k / rate (k = 0..K-1), f and alpha constant, omega(t) = omega0 + alpha t,
parameters theta = (f, alpha, omega0). Since d omega(t_k) / d alpha = t_k I, the row of sensor i at sample
k is ``[u_i^T, (r_i x u_i)^T + t_k (S_i omega_k)^T, (S_i omega_k)^T]`` with omega_k = omega(t_k), and
I = sum_k Phi_k^T W Phi_k. The bound of omega at the window end t_end = (K-1) / rate follows from the
Jacobian L = [0, t_end I, I] of omega(t_end) = omega0 + alpha t_end: CRB_omega_end = L CRB L^T.

One implementation, two back ends: every function here evaluates on numpy arrays (positions and axes
(N, 3); omega (3,) or a batch (..., 3), giving rows (..., N, 9)) and on CasADi SX/MX matrices (positions
and axes N x 3, omega a length-3 sequence of floats or symbols, giving N x 9), dispatching on the type of
its arguments like :mod:`layout_opt.geometry.sphere`, so the design terms built on it cannot drift from
the numpy analysis.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "PARAMETERS",
    "WINDOW_PARAMETERS",
    "GROUPS",
    "ops_for",
    "NumpyOps",
    "CasadiOps",
    "static_columns",
    "rate_columns",
    "rate_readings",
    "sensor_rows",
    "window_rows",
    "gram",
    "fisher",
    "window_fisher",
    "sample_times",
]

PARAMETERS = ("f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z", "omega_x", "omega_y", "omega_z")
WINDOW_PARAMETERS = ("f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z", "omega0_x", "omega0_y", "omega0_z")
GROUPS = {"f": slice(0, 3), "alpha": slice(3, 6), "omega": slice(6, 9)}


class NumpyOps:
    """The few operations the shared formulas need, on numpy arrays (batched over leading axes)."""

    symbolic = False

    @staticmethod
    def components(v):
        """The three components of a vector (3,) -> floats, or of a batch (..., 3) -> (..., 1) arrays."""
        v = np.asarray(v, dtype=float)
        if v.ndim == 1:
            return [float(v[0]), float(v[1]), float(v[2])]
        return [v[..., j][..., None] for j in range(3)]

    @staticmethod
    def columns(m):
        """The three columns of an (N, 3) array, each (N,)."""
        return [m[:, 0], m[:, 1], m[:, 2]]

    @staticmethod
    def hcat(cols):
        """Columns (each broadcastable to (..., N)) side by side: (..., N, len(cols))."""
        return np.stack(np.broadcast_arrays(*[np.asarray(c, dtype=float) for c in cols]), axis=-1)

    @staticmethod
    def matmul(a, b):
        return a @ b

    @staticmethod
    def t(a):
        return np.swapaxes(a, -1, -2)

    @staticmethod
    def row_block(a, rows: slice):
        return a[..., rows, :]

    @staticmethod
    def eye(n: int):
        return np.eye(n)

    @staticmethod
    def inv(a):
        return np.linalg.inv(a)

    @staticmethod
    def trace(a):
        return np.trace(a, axis1=-2, axis2=-1)

    @staticmethod
    def trace_inv_prod(s, x, *, rtol: float = 1e-12):
        """tr(S^-1 X) for symmetric S >= 0, X >= 0 (batched, dimensionless); inf where S is singular to
        ``rtol`` unless X vanishes (to ``rtol``, absolutely) on the null space of S.

        From S = V diag(l) V^T: tr(S^-1 X) = sum_j (v_j^T X v_j) / l_j.
        """
        lam, v = np.linalg.eigh(s)
        proj = np.einsum("...ij,...ik,...kj->...j", v, x, v)  # v_j^T X v_j
        singular = lam <= rtol * np.max(np.abs(lam), axis=-1, keepdims=True)
        seen = proj > rtol * np.maximum(1.0, np.max(np.abs(proj), axis=-1, keepdims=True))
        terms = np.where(singular, np.where(seen, np.inf, 0.0), proj / np.where(singular, 1.0, lam))
        return np.sum(terms, axis=-1)

    @staticmethod
    def log(x):
        return np.log(x)

    @staticmethod
    def exp(x):
        return np.exp(x)

    @staticmethod
    def max(x):
        return np.max(x, axis=-1)

    @staticmethod
    def sum(x):
        return np.sum(x, axis=-1)


class CasadiOps:
    """The same operations on CasADi SX / MX / DM matrices (no batching: one omega at a time)."""

    symbolic = True

    def __init__(self) -> None:
        import casadi as ca

        self.ca = ca

    @staticmethod
    def components(v):
        return [v[0], v[1], v[2]]

    @staticmethod
    def columns(m):
        return [m[:, 0], m[:, 1], m[:, 2]]

    def hcat(self, cols):
        return self.ca.horzcat(*cols)

    def matmul(self, a, b):
        return self.ca.mtimes(a, b)

    @staticmethod
    def t(a):
        return a.T

    @staticmethod
    def row_block(a, rows: slice):
        return a[rows, :]

    def eye(self, n: int):
        return self.ca.DM.eye(n)

    def inv(self, a):
        return self.ca.inv(a)

    def trace(self, a):
        return self.ca.trace(a)

    def trace_inv_prod(self, s, x, *, rtol: float = 1e-12):
        """tr(S^-1 X); S must be non-singular where the expression is evaluated."""
        return self.ca.trace(self.ca.solve(s, x))

    def log(self, x):
        return self.ca.log(x)

    def exp(self, x):
        return self.ca.exp(x)

    def max(self, x):
        return self.ca.mmax(x)

    def sum(self, x):
        return self.ca.sum1(x)


_NUMPY = NumpyOps()


def _is_casadi(x) -> bool:
    return type(x).__module__.split(".")[0] == "casadi"


def ops_for(*args):
    """:class:`CasadiOps` if any argument (or element of a sequence argument) is a CasADi object, else numpy."""
    for a in args:
        items = a if isinstance(a, (list, tuple)) else (a,)
        if any(_is_casadi(x) for x in items):
            return CasadiOps()
    return _NUMPY


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def static_columns(positions, axes, *, ops=None):
    """The omega-independent columns [u_i, r_i x u_i] as six column vectors ([1] x 3, [m] x 3).

    Parameters
    ----------
    positions, axes : ndarray (N, 3) or CasADi N x 3
        r_i [m] and unit u_i.

    Returns
    -------
    list of 6 columns, each (N,) (numpy) or N x 1 (CasADi).
    """
    ops = ops or ops_for(positions, axes)
    r, u = ops.columns(positions), ops.columns(axes)
    return u + _cross(r, u)


def rate_columns(positions, axes, omega, *, ops=None):
    """dh_i/domega = S_i omega = (r_i . omega) u_i + (u_i . omega) r_i - 2 (u_i . r_i) omega [m rad/s].

    ``omega`` is (3,) (floats or symbols) or, for numpy, a batch (..., 3); the columns are then (..., N).
    """
    ops = ops or ops_for(positions, axes, omega)
    return _rate_columns(ops.columns(positions), ops.columns(axes), ops.components(omega))


def _rate_columns(r, u, w):
    rw, uw, ur = _dot(r, w), _dot(u, w), _dot(u, r)
    return [rw * u[j] + uw * r[j] - 2.0 * ur * w[j] for j in range(3)]


def rate_readings(positions, axes, omega, *, ops=None):
    """h_i(omega) = (u_i . omega)(r_i . omega) - |omega|^2 (u_i . r_i) [m/s^2], shape (..., N) or N x 1."""
    ops = ops or ops_for(positions, axes, omega)
    r, u, w = ops.columns(positions), ops.columns(axes), ops.components(omega)
    return _dot(u, w) * _dot(r, w) - _dot(w, w) * _dot(u, r)


def _weighted(cols, weights, scales):
    out = []
    for j, c in enumerate(cols):
        s = scales[j // 3]
        c = c * s if s != 1.0 else c
        out.append(c if weights is None else c * weights)
    return out


def sensor_rows(positions, axes, omega, *, weights=None, scales: Sequence[float] = (1.0, 1.0, 1.0), ops=None,
                static=None):
    """Rows phi_i = [u_i^T, (r_i x u_i)^T, (S_i omega)^T] of the single-sample Jacobian.

    Parameters
    ----------
    positions, axes : ndarray (N, 3) or CasADi N x 3
    omega : array_like (3,) or (..., 3) (numpy), or a length-3 sequence / 3 x 1 CasADi vector [rad/s]
    weights : ndarray (N,) or CasADi N x 1, optional
        Row multipliers, e.g. 1 / sigma_i [s^2/m] for the whitened Jacobian W^(1/2) Phi.
    scales : three floats
        Column-group multipliers (f, alpha, omega), e.g. (1, 1/a, 1/(a |omega|)) for dimensionless columns.
    static : list, optional
        Precomputed :func:`static_columns` (shared between many omegas in a symbolic graph).

    Returns
    -------
    ndarray (..., N, 9) or CasADi N x 9; columns in the order of :data:`PARAMETERS`.
    """
    ops = ops or ops_for(positions, axes, omega)
    stat = static if static is not None else static_columns(positions, axes, ops=ops)
    cols = stat + rate_columns(positions, axes, omega, ops=ops)
    return ops.hcat(_weighted(cols, weights, scales))


def sample_times(samples: int, rate: float) -> np.ndarray:
    """t_k = k / rate, k = 0..K-1 [s]; the window ends at t_end = (K - 1) / rate."""
    return np.arange(int(samples), dtype=float) / float(rate)


def window_rows(positions, axes, omega0, alpha, times, *, weights=None, scales: Sequence[float] = (1.0, 1.0, 1.0),
                ops=None):
    """Per-sample Jacobian blocks of the window model, theta = (f, alpha, omega0).

    Row of sensor i at sample k: [u_i^T, (r_i x u_i)^T + t_k (S_i omega_k)^T, (S_i omega_k)^T] with
    omega_k = omega0 + alpha t_k. ``omega0`` and ``alpha`` are (3,) or (numpy) batches (..., 3).

    Returns
    -------
    list of K blocks, each (..., N, 9) (numpy) or N x 9 (CasADi).
    """
    ops = ops or ops_for(positions, axes, omega0, alpha)
    stat = static_columns(positions, axes, ops=ops)
    r, u = ops.columns(positions), ops.columns(axes)
    w0, al = ops.components(omega0), ops.components(alpha)
    blocks = []
    for t in np.asarray(times, dtype=float):
        rc = _rate_columns(r, u, [w0[j] + float(t) * al[j] for j in range(3)])  # S_i omega(t_k)
        cols = stat[:3] + [stat[3 + j] + float(t) * rc[j] for j in range(3)] + rc
        blocks.append(ops.hcat(_weighted(cols, weights, scales)))
    return blocks


def gram(phi, *, ops=None):
    """Phi^T Phi over the sensor axis: (..., 9, 9) or a CasADi 9 x 9."""
    ops = ops or ops_for(phi)
    return ops.matmul(ops.t(phi), phi)


def _inverse_sigma(sigma, n: int, ops):
    if ops.symbolic:
        import casadi as ca

        s = np.broadcast_to(np.asarray(sigma, dtype=float), (n,))
        return ca.DM(1.0 / s)
    return 1.0 / np.broadcast_to(np.asarray(sigma, dtype=float), (n,))


def fisher(positions, axes, omega, *, sigma=1.0):
    """Single-sample Fisher information I = sum_i phi_i phi_i^T / sigma_i^2 of (f, alpha, omega).

    Parameters
    ----------
    positions, axes : ndarray (N, 3) or CasADi N x 3
    omega : (3,) [rad/s] (numpy: or a batch (..., 3))
    sigma : float or (N,) [m/s^2]
        Reading noise standard deviations.

    Returns
    -------
    ndarray (..., 9, 9) or CasADi 9 x 9, SI units (rows/columns f [m/s^2], alpha [rad/s^2], omega [rad/s]).
    """
    ops = ops_for(positions, axes, omega)
    n = int(positions.shape[0])
    phi = sensor_rows(positions, axes, omega, weights=_inverse_sigma(sigma, n, ops), ops=ops)
    return gram(phi, ops=ops)


def window_fisher(positions, axes, omega0, alpha, times, *, sigma=1.0):
    """Window Fisher information sum_k Phi_k^T W Phi_k of (f, alpha, omega0), SI units, 9 x 9."""
    ops = ops_for(positions, axes, omega0, alpha)
    n = int(positions.shape[0])
    blocks = window_rows(positions, axes, omega0, alpha, times, weights=_inverse_sigma(sigma, n, ops), ops=ops)
    total = gram(blocks[0], ops=ops)
    for b in blocks[1:]:
        total = total + gram(b, ops=ops)
    return total
