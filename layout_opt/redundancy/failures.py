"""Failure combinatorics: which sets of failed sensors a layout survives, and the GDOP after them.

Pure numerics (numpy); no I/O, no printing (progress goes to an optional callback).

Definitions
-----------
For k failed sensors, a pattern F (the set of k removed rows, S the N - k kept rows) leaves the model
**solvable** when every unknown that the model identifies with all N sensors is still identifiable
from the rows S (e_j in the row space of H_S, the test of :func:`layout_opt.model.evaluate_model`).
When H has full column rank this is "H_S keeps full column rank" (the paper's definition of a
solvable combination); when the nuisance block is rank-deficient (models 11 and 12 on layouts whose
squared-rate coefficients vanish) it is "the same unknowns stay identifiable". **motion_solvable**
asks only that (f, alpha) stay identifiable; the layout **tolerates** k failures when every pattern of
k' <= k failures is motion-solvable (proved by exact enumeration only), and tolerates none when it does
not identify (f, alpha) with all sensors. The GDOP of a pattern is the model's effective GDOP (nuisance
projected out) on the rows S.

The parity criterion (no rank computation per pattern)
------------------------------------------------------
Let H = U Sigma W^T (U: N x r, r = rank H) and V (N x p, p = N - r) the parity basis, so [U V] is
orthogonal and V_F V_F^T = I_k - U_F U_F^T = P_FF (P = V V^T, rows and columns F). Then

    rank H_S = r   <=>   V_F has full row rank k   <=>   P_FF is positive definite
                   <=>   G = U_S^T U_S = I_r - U_F^T U_F is positive definite

(P_FF and G share their eigenvalues other than 1, all in [0, 1]). When it holds, the row space of H_S
is that of H: every identifiable unknown stays identifiable, and with M = H^T H (M^+ = W Sigma^-2 W^T;
the (f, alpha) entries of any generalised inverse are the covariance, as they are estimable) the GDOP
follows from the k x k downdate (Woodbury)

    (M - H_F^T H_F)^+ = M^+ + B_F^T P_FF^-1 B_F,      B = H^+ = W Sigma^-1 U^T  (m x N),
    GDOP_S^2 = GDOP^2 + tr(B6_F P_FF^-1 B6_F^T),       B6 = rows (f, alpha) of B,

or, for r < k <= p, from the r x r form GDOP_S^2 = tr(C6 G^-1 C6^T), C = W Sigma^-1: whichever of k and
r is smaller is factored. The factorisation is an LDL^T with structural-zero pivots skipped (exact for a
positive semi-definite matrix: a zero pivot's Schur-complement column is zero), vectorised over all
patterns of one k (batch axis last, so every step is one contiguous vector operation), followed by
the forward solve Y = L^-1 X^T with X = B_F or C.

A pattern whose G is singular loses the unknowns' directions X z, z in null(G). For a skipped pivot s,
z_s = L^-T e_s, and X z_s = (L^-1 X^T)^T e_s is column s of the forward solve already done: with the
lost directions orthonormalised (Gram-Schmidt), resid_j(S) = resid_j + |P_lost e_j|^2 and e_j stays
identifiable iff resid_j(S) < 1e-6 (evaluate_model's test). For k > p (fewer kept rows than the rank)
the kept rows' Gram matrix K = H_S H_S^T (N - k < r) is smaller: H_S^T K^- H_S is the orthogonal
projector onto the row space of H_S for any generalised inverse, so resid_j = 1 - h_j^T K^- h_j
(h_j = column j of H_S), from the same LDL^T and forward solve.

Numerical safety: a pivot below 1e-14 (relative) is a structural zero (the rounding floor of a Gram
matrix is about 1e-16; the SVD test of the reference counts a singular value above
1e-9 max(1, s_max)). G's eigenvalues lie in [0, 1], so lambda_min(G) >= det G = prod(pivots), and
det G > 1e-16 s_max^2 / s_min^2 certifies that the reference keeps the rank (10x margin in the singular
value); GDOP_S^2 max(1, s_max^2) < 1e8 certifies its eigenvalue test of J~. A pattern with a pivot in
[1e-14, 1e-8) is factored again with diagonal pivoting (rank-revealing; an unpivoted elimination of a
matrix with several null directions can leave rounding far above the structural zero); one still in
that band, or not certified, is evaluated directly (an SVD of H_S, the reference, ``method="direct"``),
and so is the GDOP of the rare pattern that stays solvable with a smaller rank (nuisance rank-deficient
H). The worst pattern of each k is confirmed by the reference evaluation of every pattern within a
relative 1e-9 of the maximum when N - k <= 64 (exact ties: the first pattern in enumeration order);
the reported worst GDOP is then the reference's value.

Enumeration and sampling
------------------------
Every C(N, k) pattern is enumerated when there are at most ``max_patterns``; beyond, ``samples``
patterns are drawn uniformly (with replacement) from a seeded generator (the k smallest of N uniform
numbers per pattern, in any chunking the same draws). Work is done in chunks of at most 4096 patterns
and about 8 MB per array whatever N.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

import numpy as np

from ..model import DEFAULT_RTOL, Layout, observation_matrix
from .parity import _rank_mask, _spec

__all__ = [
    "IDENT_TOL",
    "MAX_PATTERNS",
    "PATTERN_BUDGET",
    "MIN_SAMPLES",
    "METHODS",
    "FailureCount",
    "FailureAnalysis",
    "PatternEvaluation",
    "failure_analysis",
    "default_k_max",
    "default_samples",
    "evaluate_patterns",
    "sample_patterns",
    "single_failure_gdop",
    "remove_sensors",
]

IDENT_TOL = 1e-6  # as in evaluate_model: e_j identifiable when |(I - P_row) e_j|^2 < IDENT_TOL
MAX_PATTERNS = 100_000  # enumerate C(N, k) up to this many patterns, else sample
PATTERN_BUDGET = 50_000_000  # default work of the sampled k's, in patterns x N (see default_samples)
MIN_SAMPLES = 200  # ... but at least this many patterns per sampled k
METHODS = ("parity", "direct")

_NULL_TOL = 1e-14  # relative pivot of a Gram matrix counted as a structural zero
_PIVOT_MIN = 1e-8  # relative pivots in [_NULL_TOL, _PIVOT_MIN) are not trusted: pivoted re-run, then the reference
_CERT = 1e-16  # det G > _CERT max(1, s_max^2) / s_min^2 certifies the SVD test's rank of H_S (10x margin in s)
_GDOP2_MAX = 1e8  # GDOP_S^2 max(1, s_max^2) below this certifies the eigenvalue test of J~ (10x margin)
_REFINE_RTOL = 1e-9  # worst-pattern candidates: GDOP within this relative distance of the maximum
_REFINE_MAX_ROWS = 64  # ... confirmed by the reference (an SVD of H_S) when H_S has at most this many rows
_CHUNK_FLOATS = 1 << 20  # floats per working array of one chunk (8 MB)
_MAX_CHUNK = 4096  # patterns per chunk (length-P vectors stay in cache: measured fastest)


# ----------------------------------------------------------------------------------------------------
# Results
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FailureCount:
    """Failure patterns of k sensors.

    Attributes
    ----------
    k : int
        Number of failed sensors.
    total : int
        C(N, k).
    evaluated : int
        Patterns evaluated (= total when ``exact``, else a seeded uniform sample, with replacement).
    exact : bool
        Every pattern was enumerated.
    solvable : int
        Evaluated patterns after which every unknown identified by the full layout stays identifiable.
    motion_solvable : int
        Evaluated patterns after which (f, alpha) stay identifiable.
    worst_gdop, mean_gdop : float
        Largest and mean effective GDOP over the solvable patterns (inf / nan when none).
    worst_pattern : tuple of int
        The failed sensors of the worst solvable pattern (empty when none).
    direct : int
        Patterns evaluated by the direct SVD test (ill-conditioned ones, see the module docstring; the
        worst-pattern confirmation not counted).
    """

    k: int
    total: int
    evaluated: int
    exact: bool
    solvable: int
    motion_solvable: int
    worst_gdop: float
    mean_gdop: float
    worst_pattern: tuple[int, ...]
    direct: int = 0

    @property
    def all_solvable(self) -> bool:
        return self.solvable == self.evaluated

    @property
    def all_motion_solvable(self) -> bool:
        return self.motion_solvable == self.evaluated


@dataclass(frozen=True)
class FailureAnalysis:
    """Failure combinatorics of a layout under a model (see the module docstring for the definitions).

    Attributes
    ----------
    model : str
    names : tuple of str
        Sensor names, length N.
    gdop : float
        Effective GDOP with all sensors (inf when (f, alpha) are not identifiable).
    identifiable : tuple of bool
        Per unknown of the model: identifiable with all sensors.
    counts : tuple of FailureCount
        k = 1, 2, ... up to ``k_max`` or the first exactly enumerated k where no pattern is solvable or
        motion-solvable (supersets of such patterns are not either).
    max_patterns : int
        Enumeration limit per k.
    seed : int or None
        Seed of the pattern sampling (None: a Generator or fresh entropy was passed).
    samples : int
        Patterns drawn per sampled k.
    k_max : int
        Largest k asked for.
    method : {"parity", "direct"}
    """

    model: str
    names: tuple[str, ...]
    gdop: float
    identifiable: tuple[bool, ...]
    counts: tuple[FailureCount, ...]
    max_patterns: int
    seed: int | None
    samples: int = MAX_PATTERNS
    k_max: int = 0
    method: str = "parity"

    @property
    def motion_identifiable(self) -> bool:
        """(f, alpha) are identifiable with all sensors."""
        return all(self.identifiable[:6])

    @property
    def tolerates(self) -> int:
        """Largest k such that after every pattern of k' <= k failures (f, alpha) stay identifiable.

        0 when the layout does not identify (f, alpha) at all. Only exact counts prove it; a sampled k
        never raises the value.
        """
        if not self.motion_identifiable:
            return 0
        t = 0
        for c in self.counts:
            if c.exact and c.all_motion_solvable:
                t = c.k
            else:
                break
        return t

    @property
    def exact_patterns(self) -> int:
        """Patterns evaluated by exact enumeration (over every k)."""
        return sum(c.evaluated for c in self.counts if c.exact)

    @property
    def sampled_patterns(self) -> int:
        """Patterns evaluated by sampling (over every k)."""
        return sum(c.evaluated for c in self.counts if not c.exact)

    @property
    def exact_ks(self) -> tuple[int, ...]:
        return tuple(c.k for c in self.counts if c.exact)

    @property
    def sampled_ks(self) -> tuple[int, ...]:
        return tuple(c.k for c in self.counts if not c.exact)


@dataclass(frozen=True)
class PatternEvaluation:
    """Per-pattern results of :func:`evaluate_patterns`, each shape (P,).

    ``gdop`` is the effective GDOP of the solvable patterns (inf where (f, alpha) are not
    identifiable; for unsolvable patterns only the direct method fills it in, as the reference does).
    ``direct`` marks the patterns evaluated by the direct SVD test.
    """

    solvable: np.ndarray
    motion_solvable: np.ndarray
    gdop: np.ndarray
    direct: np.ndarray


# ----------------------------------------------------------------------------------------------------
# The reference: an SVD of every reduced H (method "direct")
# ----------------------------------------------------------------------------------------------------


def _kept_rows(n: int, removed: np.ndarray) -> np.ndarray:
    """The complement of each row of ``removed`` (P, k) in range(n), ascending: (P, n - k)."""
    p, k = removed.shape
    keep = np.ones(p * n, dtype=bool)
    keep[(removed + (np.arange(p) * n)[:, None]).ravel()] = False
    return (np.flatnonzero(keep) % n).reshape(p, n - k)


def _batch_eval(h: np.ndarray, kept: np.ndarray, rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Identifiability (P, m) and effective GDOP (P,) of H restricted to each row set ``kept`` (P, n_k).

    Vectorised versions of evaluate_model's identifiability test and of gdop_indices applied to
    J~ = (I - U_Q U_Q^T) J, U_Q the left singular vectors of the kept nuisance block.
    """
    hs = h[kept]  # (P, n_k, m)
    _, s, vt = np.linalg.svd(hs, full_matrices=False)
    mask = _rank_mask(s, rtol)  # (P, min)
    resid = 1.0 - np.einsum("pr,prk->pk", mask.astype(float), vt**2)
    ident = resid < IDENT_TOL
    js = hs[:, :, :6]
    qs = hs[:, :, 6:]
    if qs.shape[2]:
        uq, sq, _ = np.linalg.svd(qs, full_matrices=False)
        uq = uq * _rank_mask(sq, rtol)[:, None, :]
        js = js - uq @ np.einsum("pnr,pnc->prc", uq, js)
    m = np.einsum("pni,pnj->pij", js, js)
    ev = np.linalg.eigvalsh(m)[:, ::-1]
    full = np.all(_rank_mask(np.clip(ev, 0.0, None), rtol), axis=1)
    with np.errstate(divide="ignore"):
        tr = np.where(full, np.sum(1.0 / np.where(full[:, None], ev, 1.0), axis=1), np.inf)
    return ident, np.sqrt(tr)


def _direct(h: np.ndarray, removed: np.ndarray, need: np.ndarray, rtol: float):
    """(solvable, motion_solvable, gdop) of each pattern by the SVD reference, in bounded chunks."""
    n, m = h.shape
    p, k = removed.shape
    solv = np.zeros(p, dtype=bool)
    mot = np.zeros(p, dtype=bool)
    gd = np.full(p, np.inf)
    step = _chunk_len(max(1, (n - k) * m))
    for a in range(0, p, step):
        ident, g = _batch_eval(h, _kept_rows(n, removed[a:a + step]), rtol)
        solv[a:a + step] = np.all(ident | ~need[None, :], axis=1)
        mot[a:a + step] = np.all(ident[:, :6], axis=1)
        gd[a:a + step] = g
    return solv, mot, gd


# ----------------------------------------------------------------------------------------------------
# The parity kernel (method "parity")
# ----------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Kernel:
    """What every pattern of one layout and model shares (module docstring's notation)."""

    h: np.ndarray  # (N, m) scaled observation matrix
    u: np.ndarray  # (N, r) left singular vectors of the column space
    c: np.ndarray  # (m, r) C = W Sigma^-1, H^+ = C U^T
    bt: np.ndarray  # (m, N) B = H^+
    proj: np.ndarray  # (N, N) P = V V^T = I - U U^T
    gram: np.ndarray  # (N, N) H H^T
    resid: np.ndarray  # (m,) |(I - P_row) e_j|^2 with all sensors
    need: np.ndarray  # (m,) identifiable with all sensors
    gdop2: float  # GDOP^2 with all sensors (meaningful when motion_full)
    s2: float  # max(1, s_max^2)
    cert: float  # det G above this certifies the rank of H_S (see _column_side)

    @property
    def rank(self) -> int:
        return int(self.u.shape[1])

    @property
    def motion_full(self) -> bool:
        return bool(np.all(self.need[:6]))


def _kernel(h: np.ndarray, rtol: float) -> _Kernel:
    u, s, vt = np.linalg.svd(h, full_matrices=False)
    mask = _rank_mask(s, rtol)
    r = int(mask.sum())
    u = np.ascontiguousarray(u[:, :r])
    w = vt[:r].T  # (m, r)
    c = w / s[:r]
    resid = 1.0 - np.sum(w**2, axis=1)  # = 1 - sum over counted rows of vt^2, as evaluate_model
    s2 = max(1.0, float(s[0]) ** 2) if s.size else 1.0
    smin2 = float(s[r - 1]) ** 2 if r else 1.0
    return _Kernel(h=h, u=u, c=c, bt=np.ascontiguousarray(c @ u.T), proj=np.eye(h.shape[0]) - u @ u.T,
                   gram=h @ h.T, resid=resid, need=resid < IDENT_TOL, gdop2=float(np.sum(c[:6] ** 2)),
                   s2=s2, cert=_CERT * s2 / smin2)


def _ldl(a: np.ndarray, null_tol: float, pivot_min: float):
    """Vectorised LDL^T of symmetric positive semi-definite matrices, zero pivots skipped.

    Parameters
    ----------
    a : ndarray, shape (d, d, P)
        The matrices, batch axis last (every operation is on contiguous length-P vectors); only the
        lower triangle is read. Overwritten.
    null_tol, pivot_min : float
        A pivot < ``null_tol`` is a structural zero (its column of L is set to zero: for a PSD matrix
        the rest of that Schur-complement column is zero too); a pivot in [null_tol, pivot_min) makes
        the matrix "ambiguous".

    Returns
    -------
    inv_piv : ndarray, shape (d, P)
        1 / D (0 at skipped pivots).
    low : ndarray, shape (d, d, P)
        L in its strict lower triangle (the unit diagonal implied), A = L D L^T.
    det : ndarray, shape (P,)
        The product of the pivots (0 when one was skipped).
    skipped : ndarray of bool, shape (d, P)
        The pivots skipped (structural zeros).
    ambiguous : ndarray of bool, shape (P,)
        Some pivot was in the untrusted band.
    """
    d, _, p = a.shape
    inv_piv = np.empty((d, p))
    det = np.ones(p)
    skipped = np.empty((d, p), dtype=bool)
    ambiguous = np.zeros(p, dtype=bool)
    buf = np.empty((d, p))
    for j in range(d):
        pj = a[j, j]
        sk = pj < null_tol
        ambiguous |= ~sk & (pj < pivot_min)
        skipped[j] = sk
        inv = np.where(sk, 0.0, 1.0 / np.where(sk, 1.0, pj))
        inv_piv[j] = inv
        det *= np.where(sk, 0.0, pj)
        dcol = a[j + 1:, j].copy()  # d_j l_lj for l > j
        for i in range(j + 1, d):
            lij = a[i, j]
            lij *= inv  # l_ij (zero at a skipped pivot)
            b = buf[:i - j]
            np.multiply(dcol[:i - j], lij, out=b)  # Schur complement, row i: A_il -= l_ij d_j l_lj
            a[i, j + 1:i + 1] -= b
    return inv_piv, a, det, skipped, ambiguous


def _forward(low: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Y = L^-1 R in place for unit lower triangular L (strict part of ``low``, (d, d, P)), R (q, d, P).

    Row by row, y_i -= sum_{j < i} l_ij y_j (one einsum per row: measured fastest).
    """
    for i in range(1, low.shape[0]):
        y[:, i] -= np.einsum("jp,cjp->cp", low[i, :i], y[:, :i])
    return y


def _ldl_pivoted(a: np.ndarray, rhs: np.ndarray, null_tol: float, pivot_min: float):
    """Diagonally pivoted LDL^T (rank-revealing for PSD matrices) with the forward solve of ``rhs``.

    For the few matrices where the unpivoted factorisation met a pivot in the untrusted band (the
    Schur complements of an unpivoted elimination of a matrix with several null directions can carry
    rounding far above the structural zero). Each step takes the largest remaining diagonal entry.

    Parameters
    ----------
    a : ndarray, shape (d, d, P)
        Full symmetric matrices.
    rhs : ndarray, shape (q, d, P)

    Returns
    -------
    inv_piv : (d, P), y : (q, d, P), skipped : (d, P), det : (P,), ambiguous : (P,)
        As :func:`_ldl` and :func:`_forward`, in pivot order: ``y[:, j]`` is the forward-solve value at
        the j-th pivot (where skipped, the lost direction X z).
    """
    a = np.array(a, dtype=float)
    y = np.array(rhs, dtype=float)
    d, _, p = a.shape
    col_idx = np.arange(p)
    diag = np.arange(d)
    active = np.ones((d, p), dtype=bool)
    inv_piv = np.zeros((d, p))
    skipped = np.zeros((d, p), dtype=bool)
    det = np.ones(p)
    ambiguous = np.zeros(p, dtype=bool)
    out = np.empty_like(y)
    for j in range(d):
        dg = np.where(active, a[diag, diag], -np.inf)
        piv_i = np.argmax(dg, axis=0)
        pj = dg[piv_i, col_idx]
        sk = pj < null_tol  # the largest remaining: every remaining one is a structural zero too
        ambiguous |= ~sk & (pj < pivot_min)
        skipped[j] = sk
        inv = np.where(sk, 0.0, 1.0 / np.where(sk, 1.0, pj))
        inv_piv[j] = inv
        det *= np.where(sk, 0.0, pj)
        col = a[:, piv_i, col_idx] * active
        yp = y[:, piv_i, col_idx]
        out[:, j] = yp
        active[piv_i, col_idx] = False
        lcol = col * inv
        y -= lcol[None] * yp[:, None, :]
        a -= lcol[:, None, :] * col[None, :, :]
    return inv_piv, out, skipped, det, ambiguous


def _gather2(mat: np.ndarray, rows: np.ndarray, *, full: bool = False) -> np.ndarray:
    """mat[rows_i, rows_j] for every pattern (lower triangle; both with ``full``): (d, P) -> (d, d, P)."""
    d, p = rows.shape
    ii, jj = np.tril_indices(d)
    out = np.empty((d, d, p))
    vals = np.take(mat.ravel(), (rows * mat.shape[1])[ii] + rows[jj])  # (d(d+1)/2, P)
    flat = out.reshape(d * d, p)
    flat[ii * d + jj] = vals
    if full:
        flat[jj * d + ii] = vals
    return out


def _row_side(kern: _Kernel, removed: np.ndarray):
    """Identifiability from K = H_S H_S^T for every pattern: (solvable, motion, ambiguous), each (P,).

    resid_j = 1 - h_j^T K^- h_j = 1 - sum over kept pivots of (L^-1 H_S)_ij^2 / d_i.
    """
    n = kern.h.shape[0]
    kept = np.ascontiguousarray(_kept_rows(n, removed).T)  # (n_k, P)
    # the unknowns that can still be decided: all when the kept rows could carry every needed one
    cols = np.arange(kern.h.shape[1]) if int(kern.need.sum()) <= kept.shape[0] else np.arange(6)
    hcols = kern.h.T[cols]
    tol = (_NULL_TOL * kern.s2, _PIVOT_MIN * kern.s2)
    inv_piv, low, _, _, amb = _ldl(_gather2(kern.gram, kept), *tol)
    y = _forward(low, np.take(hcols, kept, axis=1))  # L^-1 H_S, (q, n_k, P)
    resid = 1.0 - np.einsum("ip,qip->pq", inv_piv, y**2)
    if amb.any():  # again with pivoting
        idx = np.flatnonzero(amb)
        ki = kept[:, idx]
        inv2, y2, _, _, amb2 = _ldl_pivoted(_gather2(kern.gram, ki, full=True), np.take(hcols, ki, axis=1), *tol)
        resid[idx] = 1.0 - np.einsum("ip,qip->pq", inv2, y2**2)
        amb[idx] = amb2
    ident = resid < IDENT_TOL
    mot = np.all(ident[:, :6], axis=1)
    if cols.size == 6:
        return np.zeros(removed.shape[0], dtype=bool), mot, amb
    return np.all(ident | ~kern.need[None, :], axis=1), mot, amb


def _lost_identifiability(kern: _Kernel, x: np.ndarray, skipped: np.ndarray, which: np.ndarray):
    """Identifiability after a rank drop: solvable, motion, ambiguous, each (P,).

    For a skipped pivot s of G = L D L^T, z_s = L^-T e_s spans (with the others) null(G), and the
    unknowns lose the direction X z_s (X = B_F for G = P_FF, C for G = U_S^T U_S; in the row space
    of H). Since (L^-1 X^T)^T e_s = X L^-T e_s, that direction is column s of the forward solve
    ``x`` = L^-1 X^T: no extra solve. resid_j(S) = resid_j + |P_span e_j|^2 (Gram-Schmidt).

    Parameters
    ----------
    x : ndarray, shape (m, d, P)
        L^-1 X^T.
    skipped : ndarray of bool, shape (d, P)
    which : ndarray of bool, shape (P,)
        The patterns to decide (others are left False).
    """
    d, p = skipped.shape
    m = x.shape[0]
    pat, pos = np.nonzero(skipped.T & which[:, None])  # by pattern, then pivot (ascending)
    count = np.bincount(pat, minlength=p)
    start = np.cumsum(count) - count
    flat = x.reshape(m, d * p)
    solv = np.zeros(p, dtype=bool)
    mot = np.zeros(p, dtype=bool)
    amb = np.zeros(p, dtype=bool)
    for c in np.unique(count[count > 0]):  # patterns losing c directions
        grp = np.flatnonzero(count == c)
        proj2 = np.zeros((m, grp.size))
        basis: list[np.ndarray] = []
        for a in range(c):  # Gram-Schmidt of the lost directions (twice when there are several)
            v = np.take(flat, pos[start[grp] + a] * p + grp, axis=1)
            n_in = np.sqrt(np.sum(v**2, axis=0))
            for _ in range(2 if basis else 0):
                for q in basis:
                    v = v - np.sum(q * v, axis=0) * q
            nv = np.sqrt(np.sum(v**2, axis=0))
            amb[grp] |= ~(nv > 1e-8 * n_in)
            q = v / np.where(nv > 0, nv, 1.0)
            basis.append(q)
            proj2 += q**2
        ident = (kern.resid[:, None] + proj2) < IDENT_TOL  # (m, P')
        solv[grp] = np.all(ident | ~kern.need[:, None], axis=0)
        mot[grp] = np.all(ident[:6], axis=0)
    return solv, mot, amb


def _column_matrix(kern: _Kernel, removed: np.ndarray, *, full: bool = False) -> np.ndarray:
    """G of every pattern, batch last (d, d, P): P_FF for k <= r (lower triangle unless ``full``), else
    U_S^T U_S = I_r - U_F^T U_F (from whichever of the kept and removed rows are fewer)."""
    k, r = removed.shape[1], kern.rank
    if k <= r:
        return _gather2(kern.proj, np.ascontiguousarray(removed.T), full=full)
    n, p = kern.u.shape[0], removed.shape[0]
    kept = n - k < k
    rows = _kept_rows(n, removed) if kept else removed
    g = np.zeros((p, r, r)) if kept else np.broadcast_to(np.eye(r), (p, r, r)).copy()
    step = max(1, _CHUNK_FLOATS // (p * r))  # rows per block: bounded memory at any N
    for a in range(0, rows.shape[1], step):
        ub = kern.u[rows[:, a:a + step]]  # (P, rows, r)
        if kept:
            g += ub.transpose(0, 2, 1) @ ub
        else:
            g -= ub.transpose(0, 2, 1) @ ub
    return np.ascontiguousarray(np.moveaxis(g, 0, -1))


def _column_side(kern: _Kernel, removed: np.ndarray):
    """Patterns with k <= p: the downdate where the rank holds, the lost directions where it drops.

    G (P_FF or U_S^T U_S) has eigenvalues in [0, 1], so lambda_min(G) >= det G: det G > ``cert``
    certifies that the SVD test keeps the rank (s_min(H_S)^2 >= lambda_min(G) s_min(H)^2, 10x margin);
    GDOP_S^2 max(1, s_max^2) < _GDOP2_MAX certifies its eigenvalue test of J~. Patterns with a pivot in
    the untrusted band are factored again with pivoting.

    Returns
    -------
    solvable, motion, gdop2, direct : ndarray, shape (P,)
        ``gdop2`` is meaningful where solvable and not direct; ``direct``: leave to the reference.
    """
    k, r = removed.shape[1], kern.rank
    m = kern.bt.shape[0]
    g0 = kern.gdop2 if k <= r else 0.0

    def rhs(q: int, rem: np.ndarray) -> np.ndarray:  # X^T, first q rows of X = B_F or C: (q, d, P')
        if k <= r:
            return np.take(kern.bt[:q], np.ascontiguousarray(rem.T), axis=1)
        return np.repeat(kern.c[:q][:, :, None], rem.shape[0], axis=2)

    def decide(inv_piv, skipped, det, amb, x6, lost):
        """Flags from one factorisation; ``lost(mask)`` -> (solvable, motion, bad) of the masked patterns."""
        singular = skipped.any(axis=0)
        gdop2 = g0 + np.einsum("ip,qip->p", inv_piv, x6**2)
        ok = ~singular & ~amb & (det > kern.cert)
        if kern.motion_full:
            ok &= gdop2 * kern.s2 < _GDOP2_MAX
        solv = ok.copy()
        mot = ok & kern.motion_full
        direct = ~ok & ~singular
        deg = singular & ~amb
        if deg.any():
            s_, m_, bad = lost(deg)
            solv[deg], mot[deg] = s_, m_
            # a solvable pattern of smaller rank (nuisance rank-deficient H): its GDOP from the reference
            direct[deg] = bad | (s_ & kern.motion_full)
        return solv, mot, gdop2, direct | amb

    inv_piv, low, det, skipped, amb = _ldl(_column_matrix(kern, removed), _NULL_TOL, _PIVOT_MIN)
    many = np.mean(skipped.any(axis=0) & ~amb) > 0.5  # one forward solve with all m rows for every pattern
    x = _forward(low, rhs(m if many else 6, removed))

    def lost(mask):
        if many:
            s_, m_, bad = _lost_identifiability(kern, x, skipped, mask)
            return s_[mask], m_[mask], bad[mask]
        idx = np.flatnonzero(mask)
        xd = _forward(np.take(low, idx, axis=2), rhs(m, removed[idx]))
        return _lost_identifiability(kern, xd, np.take(skipped, idx, axis=1), np.ones(idx.size, dtype=bool))

    solv, mot, gdop2, direct = decide(inv_piv, skipped, det, amb, x[:6], lost)
    if amb.any():  # again with pivoting
        idx = np.flatnonzero(amb)
        rem = removed[idx]
        inv2, x2, sk2, det2, amb2 = _ldl_pivoted(_column_matrix(kern, rem, full=True), rhs(m, rem),
                                                 _NULL_TOL, _PIVOT_MIN)

        def lost2(mask):
            s_, m_, bad = _lost_identifiability(kern, x2, sk2, mask)
            return s_[mask], m_[mask], bad[mask]

        solv[idx], mot[idx], gdop2[idx], direct[idx] = decide(inv2, sk2, det2, amb2, x2[:6], lost2)
    return solv, mot, gdop2, direct


def _parity_eval(kern: _Kernel, removed: np.ndarray, rtol: float) -> PatternEvaluation:
    """Every pattern of one k (rows of ``removed``) by the parity criterion; see the module docstring."""
    p, k = removed.shape
    n = kern.h.shape[0]
    gd = np.full(p, np.inf)
    if kern.rank == 0:
        solv = np.zeros(p, dtype=bool)
        mot = np.zeros(p, dtype=bool)
        direct = np.ones(p, dtype=bool)
    elif k <= n - kern.rank:
        solv, mot, gdop2, direct = _column_side(kern, removed)
        if kern.motion_full:
            fine = solv & ~direct
            gd[fine] = np.sqrt(gdop2[fine])
    else:
        solv, mot, amb = _row_side(kern, removed)
        direct = amb | (solv & kern.motion_full)
    if direct.any():
        idx = np.flatnonzero(direct)
        solv[idx], mot[idx], gd[idx] = _direct(kern.h, removed[idx], kern.need, rtol)
    return PatternEvaluation(solv, mot, gd, direct)


# ----------------------------------------------------------------------------------------------------
# Patterns
# ----------------------------------------------------------------------------------------------------


def _chunk_len(floats_per_pattern: int) -> int:
    return int(max(1, min(_MAX_CHUNK, _CHUNK_FLOATS // max(1, floats_per_pattern))))


def _pattern_chunk(n: int, k: int, m: int, r: int) -> int:
    """Patterns per chunk of the parity evaluation: its arrays hold about d^2 + d m floats per pattern
    (d = min(k, r), or the kept rows N - k on the row side) besides the (P, N) index work."""
    d = min(k, r) if k <= n - r else n - k
    return _chunk_len(d * d + d * m + n)


def _combination_chunks(n: int, k: int, step: int) -> Iterator[np.ndarray]:
    it = itertools.combinations(range(n), k)
    while True:
        block = list(itertools.islice(it, step))
        if not block:
            return
        yield np.array(block, dtype=np.intp).reshape(len(block), k)


def _sample_chunks(gen: np.random.Generator, n: int, k: int, count: int, step: int) -> Iterator[np.ndarray]:
    """``count`` uniform k-subsets of range(n), sorted rows, drawn ``step`` at a time.

    The k smallest of n uniform numbers per row (the same patterns as sorting all n, in any chunking:
    the generator fills row after row).
    """
    step = max(1, min(step, _CHUNK_FLOATS // n))
    for a in range(0, count, step):
        x = gen.random((min(step, count - a), n))
        idx = np.argpartition(x, k - 1, axis=1)[:, :k] if k < n else np.argsort(x, axis=1)
        yield np.sort(idx, axis=1)


def sample_patterns(n: int, k: int, count: int, rng: np.random.Generator | int | None = 0) -> np.ndarray:
    """``count`` uniformly drawn k-subsets of range(n) (with replacement), shape (count, k), rows sorted."""
    gen = np.random.default_rng(rng)
    return np.concatenate(list(_sample_chunks(gen, n, k, count, _MAX_CHUNK)) or [np.zeros((0, k), np.intp)])


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")


def evaluate_patterns(layout: Layout, model: str, removed, *, method: str = "parity",
                      rtol: float = DEFAULT_RTOL) -> PatternEvaluation:
    """Solvability, motion solvability and GDOP after each failure pattern (rows of ``removed``).

    Parameters
    ----------
    removed : array_like of int, shape (P, k)
        Failed sensors of each pattern (distinct indices per row; one k for all rows).
    method : {"parity", "direct"}
        The parity criterion with the Woodbury downdate (default) or an SVD of every reduced H.
    """
    _check_method(method)
    spec = _spec(model)
    removed = np.asarray(removed, dtype=np.intp)
    if removed.ndim != 2 or (removed.size and (removed.min() < 0 or removed.max() >= layout.n)):
        raise ValueError(f"removed must be a (P, k) array of sensor indices in 0..{layout.n - 1}")
    if removed.shape[1] >= layout.n:
        raise ValueError(f"cannot remove k = {removed.shape[1]} of N = {layout.n} sensors")
    if removed.shape[1] > 1 and np.any(np.diff(np.sort(removed, axis=1), axis=1) == 0):
        raise ValueError("a pattern names the same sensor twice")
    h = observation_matrix(layout, spec.name)
    kern = _kernel(h, rtol)
    if method == "direct":
        s, m, g = _direct(h, removed, kern.need, rtol)
        return PatternEvaluation(s, m, g, np.ones(removed.shape[0], dtype=bool))
    n, k = layout.n, removed.shape[1]
    step = _pattern_chunk(n, k, h.shape[1], kern.rank)
    out = [_parity_eval(kern, removed[a:a + step], rtol) for a in range(0, removed.shape[0], step)]
    if not out:
        z = np.zeros(0, dtype=bool)
        return PatternEvaluation(z, z, np.zeros(0), z)
    return PatternEvaluation(*(np.concatenate([getattr(o, f) for o in out])
                               for f in ("solvable", "motion_solvable", "gdop", "direct")))


def default_k_max(n: int, need: np.ndarray) -> int:
    """N - min(6, c), c the number of unknowns identifiable with all sensors (0 when c = 0).

    (f, alpha) need six readings, so N - 6 when the layout identifies them; a layout that identifies
    c < 6 unknowns keeps them until fewer than c readings are left.
    """
    count = int(np.sum(need))
    if count == 0:
        return 0
    return n - min(6, count)


def default_samples(n: int, k_max: int, max_patterns: int = MAX_PATTERNS) -> int:
    """Patterns drawn per sampled k (those with C(N, k) > ``max_patterns``).

    ``max_patterns`` (as for every N up to about 30), unless that makes more than ``PATTERN_BUDGET``
    pattern rows (sampled k's x patterns x N) in all; then ``PATTERN_BUDGET // (sampled k's x N)``, at
    least ``MIN_SAMPLES``: N = 96 (88 sampled k's) draws 5 918 per k, N = 1000 draws 200.
    """
    sampled = sum(1 for k in range(1, k_max + 1) if math.comb(n, k) > max_patterns)
    if sampled and sampled * max_patterns * n > PATTERN_BUDGET:
        return min(max_patterns, max(MIN_SAMPLES, PATTERN_BUDGET // (sampled * n)))
    return max_patterns


def failure_analysis(
    layout: Layout,
    model: str,
    *,
    k_max: int | None = None,
    max_patterns: int = MAX_PATTERNS,
    samples: int | None = None,
    rng: np.random.Generator | int | None = 0,
    rtol: float = DEFAULT_RTOL,
    method: str = "parity",
    progress: Callable[[int, int, int, bool], None] | None = None,
) -> FailureAnalysis:
    """Solvability and GDOP after every pattern of k = 1, 2, ... sensor failures.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
        The decoding model.
    k_max : int, optional
        Largest k examined. Default N - 6 ((f, alpha) need six readings) when the layout identifies
        (f, alpha), else N - (number of identifiable unknowns) when that is larger (0 when none is).
        Enumeration stops early after the first exactly enumerated k with no solvable and no
        motion-solvable pattern (a superset of an unsolvable pattern is unsolvable).
    max_patterns : int
        Enumerate all C(N, k) patterns up to this many; beyond, sample.
    samples : int, optional
        Patterns drawn (uniformly, with replacement, from ``rng``) per sampled k; default
        :func:`default_samples` (``max_patterns``, fewer at large N).
    rng : numpy.random.Generator, int or None
        Only used when sampling.
    rtol : float
        Rank tolerance of each reduced observation matrix (relative to its largest singular value).
    method : {"parity", "direct"}
        "parity" (default): the parity criterion and the Woodbury downdate, batched per k (module
        docstring); "direct": an SVD of every reduced H (the reference, slow).
    progress : callable, optional
        ``progress(k, k_max, evaluated, exact)`` after each k.

    Returns
    -------
    FailureAnalysis
        One :class:`FailureCount` per k: the patterns evaluated (all, or sampled), how many leave every
        identified unknown (and how many leave (f, alpha)) identifiable, and the worst and mean effective
        GDOP (dimensionless) over the solvable patterns with the worst pattern's failed sensors.
    """
    spec = _spec(model)
    _check_method(method)
    if max_patterns < 1:
        raise ValueError(f"max_patterns must be >= 1, got {max_patterns}")
    if samples is not None and samples < 1:
        raise ValueError(f"samples must be >= 1, got {samples}")
    n = layout.n
    h = observation_matrix(layout, spec.name)
    full_ident, full_gdop = _batch_eval(h, np.arange(n)[None, :], rtol)
    need = full_ident[0]
    kern = replace(_kernel(h, rtol), need=need)
    kmax = default_k_max(n, need) if k_max is None else int(k_max)
    if not 0 <= kmax <= n - 1:
        raise ValueError(f"k_max must lie in 0..{n - 1}, got {k_max}")
    seed = rng if isinstance(rng, int) else None
    gen = np.random.default_rng(rng)
    if samples is None:
        samples = default_samples(n, kmax, max_patterns)
    counts = []
    for k in range(1, kmax + 1):
        total = math.comb(n, k)
        exact = total <= max_patterns
        count = total if exact else samples
        step = _pattern_chunk(n, k, h.shape[1], kern.rank)
        chunks = _combination_chunks(n, k, step) if exact else _sample_chunks(gen, n, k, count, step)
        c = _count_k(kern, k, total, exact, count, chunks, need, rtol, method)
        counts.append(c)
        if progress is not None:
            progress(k, kmax, count, exact)
        if exact and c.solvable == 0 and c.motion_solvable == 0:
            break
    return FailureAnalysis(spec.name, layout.names, float(full_gdop[0]), tuple(bool(x) for x in need),
                           tuple(counts), max_patterns, seed, samples=samples, k_max=kmax, method=method)


def _count_k(kern: _Kernel, k: int, total: int, exact: bool, count: int, chunks, need: np.ndarray,
             rtol: float, method: str) -> FailureCount:
    """One row of the failure table from the pattern chunks of one k."""
    gd = np.empty(count)
    solv = np.empty(count, dtype=bool)
    mot = np.empty(count, dtype=bool)
    n_direct = 0
    best = -np.inf
    cand_idx: list[np.ndarray] = []
    cand_pat: list[np.ndarray] = []
    a = 0
    for removed in chunks:
        b = a + removed.shape[0]
        if method == "direct":
            s_, m_, g_ = _direct(kern.h, removed, need, rtol)
        else:
            ev = _parity_eval(kern, removed, rtol)
            s_, m_, g_ = ev.solvable, ev.motion_solvable, ev.gdop
            n_direct += int(ev.direct.sum())
        solv[a:b], mot[a:b], gd[a:b] = s_, m_, g_
        if s_.any() and not (math.isinf(best) and cand_idx):  # an infinite worst: the first one is kept
            best = max(best, float(np.max(g_[s_])))
            near = np.flatnonzero(s_ & _near(g_, best))
            if math.isinf(best):
                near = near[:1]
                cand_idx.clear()
                cand_pat.clear()
            cand_idx.append(a + near)
            cand_pat.append(removed[near])
        a = b
    assert a == count, (a, count)
    if not solv.any():
        return FailureCount(k, total, count, exact, 0, int(mot.sum()), math.inf, math.nan, (), n_direct)
    idx = np.concatenate(cand_idx)
    pats = np.concatenate(cand_pat)
    keep = _near(gd[idx], best)
    idx, pats = idx[keep], pats[keep]
    if method == "direct" or math.isinf(best) or kern.h.shape[0] - k > _REFINE_MAX_ROWS:
        g_ref = gd[idx]  # (an infinite worst: every candidate ties, the first is taken)
    else:  # confirm the worst by the reference evaluation of every candidate (exact ties: first index)
        s_ref, _, g_ref = _direct(kern.h, pats, need, rtol)
        g_ref = np.where(s_ref, g_ref, -np.inf)
        if not np.any(s_ref):
            g_ref = gd[idx]
    w = int(np.argmax(g_ref))
    return FailureCount(k, total, count, exact, int(solv.sum()), int(mot.sum()), float(g_ref[w]),
                        float(np.mean(gd[solv])), tuple(int(x) for x in pats[w]), n_direct)


def _near(g: np.ndarray, best: float) -> np.ndarray:
    """g within a relative _REFINE_RTOL of ``best`` (all infinite values when best is inf)."""
    if math.isinf(best):
        return np.isinf(g)
    return g >= best - _REFINE_RTOL * abs(best)


def single_failure_gdop(layout: Layout, model: str, *, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """Effective GDOP after removing each single sensor, shape (N,) (inf where (f, alpha) are lost)."""
    spec = _spec(model)
    h = observation_matrix(layout, spec.name)
    n = layout.n
    out = np.empty(n)
    step = _chunk_len((n - 1) * h.shape[1])
    for a in range(0, n, step):
        removed = np.arange(a, min(n, a + step))[:, None]
        out[a:a + step] = _batch_eval(h, _kept_rows(n, removed), rtol)[1]
    return out


def remove_sensors(layout: Layout, removed) -> Layout:
    """``layout`` without the sensors at the indices ``removed`` (names kept for the others)."""
    rem = set(int(i) for i in removed)
    keep = [i for i in range(layout.n) if i not in rem]
    if not keep:
        raise ValueError("cannot remove every sensor")
    return layout.replace(positions=layout.positions[keep], axes=layout.axes[keep],
                          names=tuple(layout.names[i] for i in keep))
