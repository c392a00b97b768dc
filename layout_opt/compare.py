"""Are two layouts the same array? Alignment up to rotation, relabelling and axis sign flips.

Two layouts A and B (N single-axis accelerometers each) are *equivalent* when an orthogonal matrix Q
(a rotation, proper or improper), a permutation pi of the sensors and signs s_i in {+1, -1} give

    Q p_i / a_A  =  p_pi(i) / a_B        and        Q u_i  =  s_i u_pi(i)        for every i,

with p the positions [m], u the unit axes and a the layouts' sizes [m] (so the same array written in
millimetres with its size in millimetres is equivalent to the one in metres). Every index of
:mod:`layout_opt.model` is invariant under these maps, so equivalent layouts are interchangeable.

With ``positions_only`` the axes are ignored and the *sets of distinct mounting points* are compared
(several sensors at one point form one point): equivalence then means a Q and a bijection of the
distinct points. The numbers of sensors per point (multiplicities) are reported, and preferred when
several alignments fit, but not required to agree (six dual units and six triads at the octahedron
vertices have the same mounting points).

Algorithm
---------
The residual of an alignment (Q, pi, s) is the RMS mismatch, dimensionless,

    residual^2 = (1/N) sum_i ( |Q p_i/a_A - p_pi(i)/a_B|^2 + |Q u_i - s_i u_pi(i)|^2 ),

(positions-only: the first term alone, averaged over distinct points). For a fixed Q the best pi and s
follow from a linear assignment (``scipy.optimize.linear_sum_assignment``) on the cost
``|Q p_i - p_j|^2 + min_s |Q u_i - s u_j|^2``; for fixed pi and s the best orthogonal Q (reflections
allowed) is the orthogonal Procrustes solution Q = U V^T from the SVD U S V^T of sum_k y_k x_k^T.

Candidate rotations come from two reference vectors of A: v1 = the farthest distinct point, v2 = the
point (or, when every point lies on one line through the origin, the axis) farthest from the line of v1.
An alignment must map v1 and v2 to vectors w1, w2 of B of the same kinds, with |w1| = |v1|,
|w2| = |v2| and |w1 - w2| = |v1 - v2| (up to the noise the tolerance allows; axes up to sign). Each
such pair fixes Q on span(v1, v2), and the normal maps to +-normal: two candidates, one proper and one
improper. This enumeration is complete (every alignment within ``tol`` has a candidate near it), so
"not equivalent" is a decision, not a failed search. Each candidate is refined by alternating
assignment and Procrustes until the residual stops decreasing; the best is kept, preferring, among
alignments within ``tol``, equal multiplicities (positions-only) and then a proper rotation.

Degenerate cases: when all vectors (points and axes) lie on one line, rotations about it are
symmetries and any completion of the frame is exact; when every point is at the origin the axes alone
fix Q; different numbers of sensors (or of distinct points, positions-only) are not equivalent.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .model.layout import Layout

__all__ = ["Alignment", "compare_layouts", "distinct_points"]

# below this (dimensionless, positions divided by the size) a vector counts as zero or as collinear
_DEGENERATE = 1e-6


@dataclass(frozen=True, eq=False)
class Alignment:
    """The best alignment of layout A onto layout B found by :func:`compare_layouts`.

    Attributes
    ----------
    equivalent : bool
        ``residual <= tol``: B is A up to rotation, relabelling and sign flips (positions-only: the
        sets of distinct mounting points agree up to rotation).
    residual : float
        RMS mismatch after the best alignment, dimensionless (positions divided by each layout's size,
        axes unit vectors); ``inf`` when no alignment exists (different numbers of sensors or points).
    rotation : ndarray, shape (3, 3), or None
        Orthogonal Q with ``Q @ p_A / a_A ~ p_B / a_B`` (``None`` when no alignment exists).
    proper : bool
        ``det Q = +1`` (a rotation) rather than -1 (a rotation times a reflection); ``True`` when
        ``rotation`` is ``None``.
    permutation : list of int
        Full comparison: ``permutation[i]`` is the index of the sensor of B matched to sensor i of A.
        Positions-only: the index into ``points_b`` of the point matched to ``points_a[i]``.
    signs : list of int
        Full comparison: ``Q u_A[i] ~ signs[i] * u_B[permutation[i]]``; empty in positions-only mode.
    scale : float
        ``a_B / a_A``: ``Q @ p_A[i] * scale ~ p_B[permutation[i]]`` [m].
    message : str
        One line explaining the verdict.
    positions_only : bool
        Whether only the mounting points were compared.
    tol : float
        The tolerance the residual was compared with.
    points_a, points_b : tuple of tuple of int
        Distinct mounting points of each layout, each as the indices of the sensors mounted there.
    multiplicities_match : bool or None
        Positions-only: every matched pair of points carries the same number of sensors; ``None`` in a
        full comparison (where the permutation matches them by construction).
    """

    equivalent: bool
    residual: float
    rotation: np.ndarray | None
    proper: bool
    permutation: list[int]
    signs: list[int]
    scale: float
    message: str
    positions_only: bool
    tol: float
    points_a: tuple[tuple[int, ...], ...]
    points_b: tuple[tuple[int, ...], ...]
    multiplicities_match: bool | None = None

    def __post_init__(self) -> None:
        if self.rotation is not None:
            q = np.array(self.rotation, dtype=float)
            if q.shape != (3, 3):
                raise ValueError(f"rotation must be 3x3, got shape {q.shape}")
            q.setflags(write=False)
            object.__setattr__(self, "rotation", q)


def distinct_points(positions: np.ndarray, *, merge: float) -> tuple[tuple[int, ...], ...]:
    """Group sensors that share a mounting point.

    Parameters
    ----------
    positions : ndarray, shape (N, 3)
        Positions (any length unit, the same as ``merge``).
    merge : float
        Two sensors closer than this are at the same point (single-linkage clustering).

    Returns
    -------
    tuple of tuple of int
        The sensor indices at each distinct point, points in order of their first sensor.
    """
    p = np.asarray(positions, dtype=float)
    n = p.shape[0]
    label = list(range(n))

    def root(i: int) -> int:
        while label[i] != i:
            label[i] = label[label[i]]
            i = label[i]
        return i

    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    for i, j in zip(*np.nonzero(np.triu(d <= merge, k=1)), strict=True):
        ri, rj = root(int(i)), root(int(j))
        if ri != rj:
            label[max(ri, rj)] = min(ri, rj)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(root(i), []).append(i)
    return tuple(tuple(g) for g in sorted(groups.values(), key=lambda g: g[0]))


def compare_layouts(a: Layout, b: Layout, *, positions_only: bool = False, tol: float = 1e-6) -> Alignment:
    """Decide whether layout ``b`` is layout ``a`` up to rotation, relabelling and axis sign flips.

    Parameters
    ----------
    a, b : Layout
        The layouts; positions are compared after division by each layout's ``size``.
    positions_only : bool
        Compare only the sets of distinct mounting points (axes and multiplicities ignored).
    tol : float
        Largest dimensionless RMS residual (see the module docstring) still called equivalent; also
        the distance (positions / size) below which sensors share a mounting point.

    Returns
    -------
    Alignment
        The verdict and the best alignment found (the lowest residual over the candidates; among
        alignments within ``tol``, equal multiplicities and then proper rotations are preferred). When
        not equivalent, ``residual`` is the lowest residual found, an upper bound of the least one.
    """
    tol = float(tol)
    if not (np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a positive number, got {tol!r}")
    pa, pb = a.positions / a.size, b.positions / b.size
    ua, ub = np.asarray(a.axes), np.asarray(b.axes)
    scale = b.size / a.size
    pts_a, pts_b = distinct_points(pa, merge=tol), distinct_points(pb, merge=tol)
    ca = np.array([pa[list(g)].mean(axis=0) for g in pts_a])
    cb = np.array([pb[list(g)].mean(axis=0) for g in pts_b])
    common = dict(scale=scale, positions_only=positions_only, tol=tol, points_a=pts_a, points_b=pts_b)

    if positions_only:
        if len(pts_a) != len(pts_b):
            return Alignment(False, float("inf"), None, True, [], [],
                             message=f"different numbers of distinct mounting points: {len(pts_a)} vs "
                                     f"{len(pts_b)}", **common)
        # match distinct points; the "axes" are absent (zero columns contribute nothing)
        xa, xb = ca, cb
        za, zb = np.zeros((0, 3)), np.zeros((0, 3))
        n = len(pts_a)
    else:
        if a.n != b.n:
            return Alignment(False, float("inf"), None, True, [], [],
                             message=f"different numbers of sensors: {a.n} vs {b.n}", **common)
        xa, xb, za, zb = pa, pb, ua, ub
        n = a.n

    # pruning slack: an alignment with RMS residual <= tol moves no single vector by more than sqrt(n) tol
    slack = 2.0 * np.sqrt(n) * tol + 1e-12
    best: tuple | None = None
    # the identity is always tried too, so that a verdict "not equivalent" with no admissible candidate
    # still reports a (best-effort) alignment
    for q0 in [np.eye(3), *_candidates(ca, cb, ua if not positions_only else None, ub, slack)]:
        res, q, perm, signs = _refine(q0, xa, xb, za, zb)
        mult_ok = None
        if positions_only:
            mult_ok = all(len(pts_a[i]) == len(pts_b[j]) for i, j in enumerate(perm))
        proper = bool(np.linalg.det(q) > 0)
        within = res <= tol
        key = (0, mult_ok is False, not proper, res) if within else (1, res)
        if best is None or key < best[0]:
            best = (key, res, q, perm, signs, proper, mult_ok)
    assert best is not None
    _, res, q, perm, signs, proper, mult_ok = best
    equivalent = bool(res <= tol)
    kind = "a proper rotation" if proper else "an improper rotation (with a reflection)"
    what = "mounting points" if positions_only else "layouts"
    if equivalent:
        msg = f"equivalent {what}: {kind}, residual {res:.3g} <= tol {tol:.3g}"
        if positions_only and not mult_ok:
            msg += "; the numbers of sensors per point differ"
    else:
        msg = f"not equivalent {what}: best residual {res:.3g} > tol {tol:.3g} ({kind})"
    return Alignment(equivalent, float(res), q, proper, [int(j) for j in perm],
                     [] if positions_only else [int(s) for s in signs], message=msg,
                     multiplicities_match=mult_ok, **common)


def _frame(v1: np.ndarray, v2: np.ndarray | None) -> np.ndarray:
    """Orthonormal frame [e1 e2 e3] (columns): e1 along v1, e2 in span(v1, v2), e3 = e1 x e2."""
    e1 = v1 / np.linalg.norm(v1)
    if v2 is None:  # degenerate: any unit vector orthogonal to e1 (rotations about e1 are symmetries)
        v2 = np.eye(3)[int(np.argmin(np.abs(e1)))]
    w = v2 - (v2 @ e1) * e1
    e2 = w / np.linalg.norm(w)
    return np.column_stack([e1, e2, np.cross(e1, e2)])


def _candidates(ca: np.ndarray, cb: np.ndarray, ua: np.ndarray | None, ub: np.ndarray, slack: float):
    """Yield candidate orthogonal matrices Q (see the module docstring).

    ``ca``, ``cb`` are the distinct points (dimensionless); ``ua`` the axes of A (``None`` when axes
    are not compared), ``ub`` those of B. Reference vectors of kind "point" are matched to points of B,
    of kind "axis" to axes of B with either sign.
    """
    refs_a: list[tuple[np.ndarray, str]] = [(p, "point") for p in ca if np.linalg.norm(p) > _DEGENERATE]
    if ua is not None:
        refs_a += [(u, "axis") for u in ua]
    if not refs_a:  # positions-only, the single point at the origin
        yield np.eye(3)
        return
    pool_b = {
        "point": [p for p in cb if np.linalg.norm(p) > 1e-12],
        "axis": [s * u for u in ub for s in (1.0, -1.0)] if ua is not None else [],
    }
    norms = [np.linalg.norm(v) for v, _ in refs_a]
    i1 = int(np.argmax([nv if kind == "point" else 0.0 for nv, (_, kind) in zip(norms, refs_a, strict=True)]))
    v1, k1 = refs_a[i1]
    e1 = v1 / np.linalg.norm(v1)
    off = [np.linalg.norm(np.cross(e1, v)) for v, _ in refs_a]
    i2 = int(np.argmax(off))
    v2, k2 = refs_a[i2] if off[i2] > _DEGENERATE else (None, None)
    fa = _frame(v1, v2)
    n1 = np.linalg.norm(v1)
    for w1 in pool_b[k1]:
        if abs(np.linalg.norm(w1) - n1) > slack:
            continue
        seconds = [None] if v2 is None else [
            w2 for w2 in pool_b[k2]
            if abs(np.linalg.norm(w2) - np.linalg.norm(v2)) <= slack
            and abs(np.linalg.norm(w1 - w2) - np.linalg.norm(v1 - v2)) <= 2 * slack
            and np.linalg.norm(np.cross(w1 / np.linalg.norm(w1), w2)) > 1e-12
        ]
        for w2 in seconds:
            fb = _frame(w1, w2)
            for s in (1.0, -1.0):
                # Q fa = fb diag(1, 1, s): maps e1 -> f1, e2 -> f2, e3 -> s f3
                yield fb @ np.diag([1.0, 1.0, s]) @ fa.T


def _assign(q: np.ndarray, xa, xb, za, zb):
    """Best matching for fixed Q: (residual, permutation, signs)."""
    qx = xa @ q.T
    cost = np.sum((qx[:, None, :] - xb[None, :, :]) ** 2, axis=2)
    signs = np.ones(cost.shape, dtype=int)
    if za.shape[0]:
        qz = za @ q.T
        dot = qz @ zb.T
        # |Q u - s v|^2 = 2 - 2 s (Q u . v), least with s = sign(Q u . v)
        signs = np.where(dot >= 0, 1, -1)
        cost = cost + 2.0 - 2.0 * np.abs(dot)
    rows, cols = linear_sum_assignment(cost)
    res = float(np.sqrt(max(cost[rows, cols].sum(), 0.0) / len(rows)))
    return res, cols, signs[rows, cols]


def _refine(q: np.ndarray, xa, xb, za, zb, max_iter: int = 20):
    """Alternate assignment and orthogonal Procrustes from ``q``; the best (residual, Q, perm, signs)."""
    res, perm, signs = _assign(q, xa, xb, za, zb)
    best = (res, q, perm, signs)
    for _ in range(max_iter):
        x = np.vstack([xa, za])
        y = np.vstack([xb[perm], (signs[:, None] * zb[perm]) if za.shape[0] else zb])
        # orthogonal Procrustes, reflections allowed: argmin_Q sum |Q x_k - y_k|^2 = U V^T, Y^T X = U S V^T
        u, _, vt = np.linalg.svd(y.T @ x)
        q = u @ vt
        res, perm, signs = _assign(q, xa, xb, za, zb)
        if res >= best[0] - 1e-15:
            if res < best[0]:
                best = (res, q, perm, signs)
            break
        best = (res, q, perm, signs)
    # recompute the residual exactly for the kept alignment (the assignment cost uses 2 - 2|dot|)
    r, q, perm, signs = best
    d = np.sum((xa @ q.T - xb[perm]) ** 2)
    if za.shape[0]:
        d += np.sum((za @ q.T - signs[:, None] * zb[perm]) ** 2)
    return float(np.sqrt(d / xa.shape[0])), q, perm, signs
