"""The observation model, written once for numpy arrays and CasADi expressions.

Every formula of the reading model that more than one room needs lives here, as functions of
(X, U) with X = r / a and U the unit axes, both (N, 3), that build numpy arrays from numpy input
and CasADi expressions from CasADi input (SX, MX or DM). The backend is chosen from the type of
the arguments (:func:`ops_for`); the formulas are the same lines of code for both, so the numpy
reference and the symbolic objectives cannot drift apart. Only the linear-algebra primitives
differ: numpy evaluates a rank-aware projector (an SVD with a relative threshold), CasADi the
smooth Schur complement (valid where Q^T Q is invertible, which the problem checks at solutions).

Columns (the paper's Eq. 15/18 and :mod:`layout_opt.model.observation`)::

    J = [U, X x U]                                        (N x 6)
    q_i = (u_x x_x - u.x, u_y x_y - u.x, u_z x_z - u.x,  u_x x_y + u_y x_x, u_x x_z + u_z x_x,
           u_y x_z + u_z x_y)                             (N x 6, the rate-product coefficients / a)
    Q = q[:, model.rate_columns]                          (the model's nuisance columns)
    S = J^T J - J^T Q (Q^T Q)^-1 Q^T J = J^T (I - P_Q) J  (effective information of (f, alpha))
    traces: p = tr (S_11)^-1,  w = tr (S_22)^-1,  g = tr S^-1

The model's nuisance columns are data (:attr:`ModelSpec.rate_columns`), not branches.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "SIX_UNKNOWNS",
    "ModelSpec",
    "MODELS",
    "model_spec",
    "ops_for",
    "cross_rows",
    "dot_rows",
    "unit_rows",
    "lever_columns",
    "rate_coefficient_columns",
    "six_columns_of",
    "nuisance_columns_of",
    "assumed_zero_columns",
    "observation_columns",
    "effective_information",
    "index_traces",
    "rate_block_trace",
    "TRACE_NAMES",
    "schur_information",
    "information_upper",
    "information_from_upper",
    "observation_columns_vjp",
    "bilinear_column_map",
    "bilinear_features_t",
    "bilinear_features_vjp_t",
    "index_traces_grad",
]

SIX_UNKNOWNS = ("f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z")
RATE_PRODUCTS = ("wx^2", "wy^2", "wz^2", "wx*wy", "wx*wz", "wy*wz")  # order of the six coefficients
PAIRS = ((0, 1), (0, 2), (1, 2))
TRACE_NAMES = ("p_gdop", "w_gdop", "gdop")


@dataclass(frozen=True)
class ModelSpec:
    """A decoding model: its name, its nuisance unknowns and which rate coefficients they use.

    Attributes
    ----------
    name : str
        "6", "9", "11" or "12" (the number of unknowns).
    nuisance : tuple of str
        Names of the unknowns beyond (f, alpha), in column order.
    rate_columns : tuple of int
        Which of the six rate coefficients (``RATE_PRODUCTS`` order) form the nuisance columns. Model
        11 keeps the wx^2 and wy^2 coefficients, which are the coefficients of (wx^2 - wz^2) and
        (wy^2 - wz^2) once u.r = 0 makes the three squared-rate coefficients sum to zero.
    assumed_zero : tuple of str
        What the model takes as zero (its exactness condition): names among ``RATE_PRODUCTS``
        (their coefficients) and ``"u.r"``; empty when it assumes the rate terms known (model 6) or
        is general (model 12). :func:`assumed_zero_columns` evaluates them.
    assumption : str
        The exactness condition in words.
    """

    name: str
    nuisance: tuple[str, ...]
    rate_columns: tuple[int, ...]
    assumed_zero: tuple[str, ...]
    assumption: str

    @property
    def unknowns(self) -> tuple[str, ...]:
        """All unknowns in decoder row order: f (= p'' + g), alpha (= w'), then the nuisance terms."""
        return SIX_UNKNOWNS + self.nuisance

    @property
    def n_unknowns(self) -> int:
        return len(self.unknowns)


MODELS: dict[str, ModelSpec] = {
    "6": ModelSpec("6", (), (), (), "the angular-rate terms are known (integrated from alpha)"),
    "9": ModelSpec("9", ("wx*wy", "wx*wz", "wy*wz"), (3, 4, 5), ("wx^2", "wy^2", "wz^2"),
                   "every squared-rate coefficient u_ij r_ij - u_i.r_i vanishes"),
    "11": ModelSpec("11", ("wx^2-wz^2", "wy^2-wz^2", "wx*wy", "wx*wz", "wy*wz"), (0, 1, 3, 4, 5), ("u.r",),
                    "every axis is perpendicular to its lever arm (u_i.r_i = 0)"),
    "12": ModelSpec("12", RATE_PRODUCTS, (0, 1, 2, 3, 4, 5), (), "none (general linear model)"),
}


def model_spec(model: str) -> ModelSpec:
    """The :class:`ModelSpec` of ``model``; ValueError naming the choices otherwise."""
    try:
        return MODELS[str(model)]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}") from None


# -- backends ------------------------------------------------------------------------------------------
class _NumpyOps:
    """numpy primitives on (N, k) float arrays."""

    name = "numpy"

    @staticmethod
    def col(m, j):
        return m[:, j]

    @staticmethod
    def hcat(cols, n: int):
        if not cols:
            return np.zeros((n, 0))
        return np.column_stack(cols) if cols[0].ndim == 1 else np.concatenate(cols, axis=1)

    @staticmethod
    def dot_rows(a, b):
        return np.einsum("ij,ij->i", a, b)

    @staticmethod
    def sqrt(a):
        return np.sqrt(a)

    @staticmethod
    def rows(a):
        return int(a.shape[0])


class _CasadiOps:
    """CasADi primitives on N x k SX / MX / DM matrices."""

    name = "casadi"

    def __init__(self) -> None:
        import casadi as ca

        self.ca = ca

    @staticmethod
    def col(m, j):
        return m[:, j]

    def hcat(self, cols, n: int):
        if not cols:
            return None
        return self.ca.horzcat(*cols)

    def dot_rows(self, a, b):
        return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]

    def sqrt(self, a):
        return self.ca.sqrt(a)

    @staticmethod
    def rows(a):
        return int(a.shape[0])


_NUMPY = _NumpyOps()
_CASADI: _CasadiOps | None = None


def ops_for(*arrays: Any):
    """The backend of the arguments: CasADi if any is a CasADi matrix, else numpy.

    CasADi is imported only when a CasADi object is passed (``import layout_opt.model`` stays light).
    """
    global _CASADI
    for a in arrays:
        mod = type(a).__module__
        if mod.startswith("casadi"):
            if _CASADI is None:
                _CASADI = _CasadiOps()
            return _CASADI
    return _NUMPY


# -- the columns -------------------------------------------------------------------------------------
def cross_rows(a, b, ops=None):
    """Row-wise cross product a_i x b_i of two (N, 3) matrices."""
    ops = ops or ops_for(a, b)
    if ops is _NUMPY:  # numpy.cross's operations, written out (its broadcasting machinery costs ~3x)
        return _cross_fast(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    c = ops.col
    return ops.hcat([
        c(a, 1) * c(b, 2) - c(a, 2) * c(b, 1),
        c(a, 2) * c(b, 0) - c(a, 0) * c(b, 2),
        c(a, 0) * c(b, 1) - c(a, 1) * c(b, 0),
    ], ops.rows(a))


def dot_rows(a, b, ops=None):
    """Row-wise dot product a_i . b_i, shape (N,) (numpy) or N x 1 (CasADi)."""
    ops = ops or ops_for(a, b)
    return ops.dot_rows(a, b)


def unit_rows(a, ops=None):
    """Each row divided by its length (axes given as any non-zero vectors)."""
    ops = ops or ops_for(a)
    norm = ops.sqrt(ops.dot_rows(a, a))
    if ops is _NUMPY:
        return a / norm[:, None]
    return a / ops.ca.repmat(norm, 1, 3)


def lever_columns(x, u, ops=None):
    """X x U: the moment arms (r_i x u_i) / a, (N, 3)."""
    return cross_rows(x, u, ops)


def rate_coefficient_columns(x, u, ops=None):
    """The six rate-product coefficients q_i / a of every reading, (N, 6) (``RATE_PRODUCTS`` order).

    From u^T (w w^T - |w|^2 I) r = (u.w)(r.w) - |w|^2 (u.r): on wj^2 the coefficient is
    u_j x_j - u.x, on wj wk (j < k) it is u_j x_k + u_k x_j.
    """
    ops = ops or ops_for(x, u)
    c = ops.col
    ux = ops.dot_rows(u, x)
    squares = [c(u, j) * c(x, j) - ux for j in range(3)]
    products = [c(u, j) * c(x, k) + c(u, k) * c(x, j) for j, k in PAIRS]
    return ops.hcat(squares + products, ops.rows(x))


def six_columns_of(x, u, ops=None):
    """J = [U, X x U], (N, 6), dimensionless when X = r / a."""
    ops = ops or ops_for(x, u)
    return ops.hcat([u, lever_columns(x, u, ops)], ops.rows(x))


def nuisance_columns_of(x, u, model: str, ops=None):
    """Q: the model's rate columns, (N, k) with k = 0, 3, 5 or 6 (CasADi: None for model 6)."""
    ops = ops or ops_for(x, u)
    spec = model_spec(model)
    if not spec.rate_columns:
        return ops.hcat([], ops.rows(x))
    q = rate_coefficient_columns(x, u, ops)
    if ops is _NUMPY:
        return q[:, list(spec.rate_columns)]
    return ops.hcat([q[:, j] for j in spec.rate_columns], ops.rows(x))


def observation_columns(x, u, model: str, ops=None):
    """H = [J, Q] of ``model``, (N, n_unknowns): readings = H @ (f, a alpha, a m_model(w)) / ..."""
    ops = ops or ops_for(x, u)
    j = six_columns_of(x, u, ops)
    q = nuisance_columns_of(x, u, model, ops)
    if q is None:
        return j
    return ops.hcat([j, q], ops.rows(x))


def assumed_zero_columns(x, u, model: str, ops=None):
    """The quantities ``model`` assumes zero, one column each (N, k): rate coefficients / a and u.x.

    Their largest magnitude is the model's misspecification at a layout (0 where exact).
    """
    ops = ops or ops_for(x, u)
    spec = model_spec(model)
    if not spec.assumed_zero:
        return ops.hcat([], ops.rows(x))
    q = rate_coefficient_columns(x, u, ops)
    cols = [ops.dot_rows(u, x) if k == "u.r" else ops.col(q, RATE_PRODUCTS.index(k)) for k in spec.assumed_zero]
    return ops.hcat(cols, ops.rows(x))


# -- the effective information and its traces --------------------------------------------------------
def effective_information(j, q, *, rtol: float = 1e-9):
    """S = J^T (I - P_Q) J of the (f, alpha) unknowns, 6 x 6.

    numpy: with the projector I - U_k U_k^T from Q's SVD (U_k: singular vectors above ``rtol`` times
    max(1, s_max)), so a rank-deficient Q is handled; returns (S, J~ = (I - P_Q) J, rank Q, s(Q)).
    CasADi: the Schur complement J^T J - J^T Q (Q^T Q)^-1 Q^T J (Q^T Q invertible); returns
    (S, None, None, Q^T Q), the last for the problem's invertibility check.
    """
    ops = ops_for(j, q) if q is not None else ops_for(j)
    if ops is _NUMPY:
        n = j.shape[0]
        if q.shape[1] == 0:
            comp, k, s = np.eye(n), 0, np.zeros(0)
        else:
            uq, s, _ = np.linalg.svd(q, full_matrices=False)
            k = int(np.sum(s > rtol * max(1.0, float(s[0])))) if s.size else 0
            uk = uq[:, :k]
            comp = np.eye(n) - uk @ uk.T
        jt = comp @ j
        return jt.T @ jt, jt, k, s
    ca = ops.ca
    s = ca.mtimes(j.T, j)
    if q is None:
        return s, None, None, None
    jq = ca.mtimes(j.T, q)
    qtq = ca.mtimes(q.T, q)
    return schur_information(s, jq, qtq), None, None, qtq


def schur_information(jtj, jq, qtq):
    """S = J^T J - J^T Q (Q^T Q)^-1 Q^T J from the blocks of H^T H (CasADi: the one Schur formula)."""
    import casadi as ca

    return jtj - ca.mtimes(jq, ca.solve(qtq, jq.T))


def information_upper(k: int) -> tuple[tuple[int, int], ...]:
    """The (row, column) pairs of the upper triangle of a k x k symmetric matrix, row by row."""
    return tuple((a, b) for a in range(k) for b in range(a, k))


def information_from_upper(v, k: int):
    """The symmetric k x k CasADi matrix whose upper triangle (:func:`information_upper` order) is v."""
    import casadi as ca

    m = type(v)(k, k) if not isinstance(v, ca.DM) else ca.DM(k, k)
    for e, (a, b) in enumerate(information_upper(k)):
        m[a, b] = v[e]
        if a != b:
            m[b, a] = v[e]
    return m


# -- numpy gradients (the hand-written reverse mode of the fast kernels) ------------------------------
def _cross_fast(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (N, 3) arrays, written out (numpy.cross's broadcasting machinery costs more)."""
    out = np.empty(a.shape)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def observation_columns_vjp(x: np.ndarray, u: np.ndarray, model: str, hbar: np.ndarray):
    """(dF/dX, dF/dU), both (N, 3), from dF/dH (N, k) with H = :func:`observation_columns` (x, u, model).

    Row by row: J = [u, x x u], so c . d(x x u) = dx . (u x c) + du . (c x x); a squared-rate column
    u_j x_j - u.x gives s (u_j dx_j + x_j du_j - u.dx - x.du); a product column u_j x_k + u_k x_j gives
    q (u_j dx_k + x_k du_j + u_k dx_j + x_j du_k).
    """
    spec = model_spec(model)
    ubar = np.array(hbar[:, 0:3], dtype=float)
    c = hbar[:, 3:6]
    xbar = _cross_fast(u, c)
    ubar += _cross_fast(c, x)
    if spec.rate_columns:
        qbar = np.zeros((x.shape[0], 6))
        qbar[:, list(spec.rate_columns)] = hbar[:, 6:]
        s = qbar[:, :3]
        tot = np.sum(s, axis=1, keepdims=True)
        ubar += s * x - tot * x
        xbar += s * u - tot * u
        for col, (j, k) in enumerate(PAIRS):
            q = qbar[:, 3 + col]
            ubar[:, j] += q * x[:, k]
            ubar[:, k] += q * x[:, j]
            xbar[:, k] += q * u[:, j]
            xbar[:, j] += q * u[:, k]
    return xbar, ubar


@functools.lru_cache(maxsize=8)
def bilinear_column_map(model: str) -> np.ndarray:
    """A (12, k) with H = Z A for Z = [u, vec(x u^T)] (row i: u_i, then x_a u_b at column 3 + 3 a + b).

    Every column of H is linear in u or bilinear in (x, u): u_j; (x x u)_c = x_a u_b - x_b u_a;
    u_j x_j - u.x = -(sum over l != j of x_l u_l); u_j x_k + u_k x_j. Entries 0 and +-1 only. Read-only.
    """
    spec = model_spec(model)
    cols = []
    for j in range(3):  # u
        c = np.zeros(12)
        c[j] = 1.0
        cols.append(c)
    for a, b in ((1, 2), (2, 0), (0, 1)):  # x x u
        c = np.zeros(12)
        c[3 + 3 * a + b], c[3 + 3 * b + a] = 1.0, -1.0
        cols.append(c)
    rate = []
    for j in range(3):  # u_j x_j - u.x
        c = np.zeros(12)
        for m in range(3):
            if m != j:
                c[3 + 4 * m] = -1.0
        rate.append(c)
    for j, k in PAIRS:  # u_j x_k + u_k x_j
        c = np.zeros(12)
        c[3 + 3 * k + j] = c[3 + 3 * j + k] = 1.0
        rate.append(c)
    cols += [rate[i] for i in spec.rate_columns]
    out = np.array(cols).T.copy()
    out.setflags(write=False)
    return out


def bilinear_features_t(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Z^T (12, m P) of :func:`bilinear_column_map` from X (3, P) and U (3, m, P), column k P + p for axis k of
    unit p (whose position is X[:, p]); H^T = A^T Z^T."""
    m, npts = u.shape[1], u.shape[2]
    z = np.empty((12, m, npts))
    z[:3] = u
    np.multiply(x[:, None, None, :], u[None], out=z[3:].reshape(3, 3, m, npts))
    return z.reshape(12, m * npts)


def bilinear_features_vjp_t(x: np.ndarray, u: np.ndarray, zbar: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(dF/dX (3, P), dF/dU (3, m, P)) from dF/dZ^T (12, m P) of :func:`bilinear_features_t`:
    with Z_ab = x_a u_b, xbar_a = sum_(k, b) zbar_ab u_b and ubar_b = zbar_b + sum_a zbar_ab x_a."""
    m, npts = u.shape[1], u.shape[2]
    zb = zbar.reshape(12, m, npts)
    zq = zb[3:].reshape(3, 3, m, npts)
    if m == 1:  # one axis per unit: three-index contractions (einsum's four-index loop costs twice as much)
        zq3, u3 = zq.reshape(3, 3, npts), u.reshape(3, npts)
        xbar = np.einsum("abp,bp->ap", zq3, u3)
        ubar = (zb[:3].reshape(3, npts) + np.einsum("abp,ap->bp", zq3, x)).reshape(3, 1, npts)
        return xbar, ubar
    xbar = np.einsum("abkp,bkp->ap", zq, u)
    ubar = zb[:3] + np.einsum("abkp,ap->bkp", zq, x)
    return xbar, ubar


def index_traces_grad(m: np.ndarray, weights: np.ndarray, *,
                      traces: bool = True) -> tuple[np.ndarray, float, np.ndarray]:
    """The three squared indices of H^T H = M (k x k) and the gradient of sum_c w_c T_c with respect to M.

    S = M_11 - M_1q M_qq^-1 M_q1 (6 x 6, the same Schur complement as the CasADi path), T = (tr (S_ff)^-1,
    tr (S_aa)^-1, tr S^-1) (``TRACE_NAMES`` order). With G = dF/dS (d tr A^-1 = -tr A^-2 dA on each block)
    and K = M_1q M_qq^-1: dS = dM_11 - dM_1q K^T - K dM_q1 + K dM_qq K^T, so dF/dM = Z G Z^T with
    Z = [I_6; -K^T] (k x 6).

    Parameters
    ----------
    m : (k, k) array
    weights : (3,) array
        w_c of (p_gdop, w_gdop, gdop).
    traces : bool
        False: a block whose weight is 0 is not inverted (its trace is returned as nan; F and dF/dM are the
        same numbers, as the term enters with weight 0).

    Returns
    -------
    (traces (3,), F = w . traces, dF/dM (k, k), symmetric)

    Raises numpy.linalg.LinAlgError where S or M_qq is singular.
    """
    k = m.shape[0]
    m = np.asarray(m, dtype=float)
    if k > 6:
        kq = _solve(m[6:, 6:], m[6:, :6]).T  # K = M_1q M_qq^-1 (M_qq symmetric)
        s = m[:6, :6] - kq @ m[6:, :6]
    else:
        s = m
    s = 0.5 * (s + s.T)
    ff = _solve(s[:3, :3], _EYE3) if traces or weights[0] else None
    aa = _solve(s[3:, 3:], _EYE3) if traces or weights[1] else None
    si = _solve(s, _EYE6)
    tr = np.array([0.0 if ff is None else ff.trace(), 0.0 if aa is None else aa.trace(), si.trace()])
    f = float(weights @ tr)
    if ff is None:
        tr[0] = np.nan
    if aa is None:
        tr[1] = np.nan
    g = -weights[2] * (si @ si) if weights[2] else np.zeros((6, 6))
    if weights[0]:
        g[:3, :3] -= weights[0] * (ff @ ff)
    if weights[1]:
        g[3:, 3:] -= weights[1] * (aa @ aa)
    if k > 6:  # Z G Z^T with Z = [I_6; -K^T]: [[G, -G K], [-K^T G, K^T G K]]
        gk = g @ kq
        w = np.empty((k, k))
        w[:6, :6] = g
        w[:6, 6:] = -gk
        w[6:, :6] = -gk.T
        w[6:, 6:] = kq.T @ gk
    else:
        w = g
    return tr, f, w


_EYE3 = np.eye(3)
_EYE6 = np.eye(6)
_DGESV = None


def _solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a^-1 b by LAPACK gesv, the routine of numpy.linalg.solve / inv (the same numbers) without numpy.linalg's
    per-call wrapping, which costs several times the 6 x 6 solve itself. Singular a: numpy.linalg.LinAlgError."""
    global _DGESV
    if _DGESV is None:  # imported on first use: the CLI's start-up never pays for scipy.linalg
        from scipy.linalg.lapack import dgesv as _DGESV
    _, _, x, info = _DGESV(a, b)
    if info > 0:
        raise np.linalg.LinAlgError("Singular matrix")
    if info < 0:  # pragma: no cover - a malformed argument
        raise ValueError(f"dgesv: illegal argument {-info}")
    return x


def index_traces(s) -> dict[str, Any]:
    """Squared indices of an information matrix S (6 x 6): tr (S_11)^-1, tr (S_22)^-1, tr S^-1.

    CasADi only (the numpy reports use the rank-aware :func:`layout_opt.model.indices.gdop_indices`).
    """
    import casadi as ca

    return {
        "p_gdop": ca.trace(ca.inv(s[:3, :3])),
        "w_gdop": ca.trace(ca.inv(s[3:, 3:])),
        "gdop": ca.trace(ca.inv(s)),
    }


def rate_block_trace(j, q):
    """tr [(H^T H)^-1]_qq: the nuisance block of the inverse information, by the Schur complement
    Q^T Q - Q^T J (J^T J)^-1 J^T Q of J^T J in H^T H (the rate-product GDOP squared)."""
    ops = ops_for(j, q)
    if ops is _NUMPY:
        qj = q.T @ j
        return float(np.trace(np.linalg.inv(q.T @ q - qj @ np.linalg.solve(j.T @ j, qj.T))))
    ca = ops.ca
    qj = q.T @ j
    s = q.T @ q - qj @ ca.solve(j.T @ j, qj.T)
    return ca.trace(ca.inv(s))
