"""Parity space of a layout under a decoding model: fault signatures, detectability and isolability.

Pure numerics (numpy); no I/O.

With the (scaled) observation matrix H (N x m) of a decoding model and r = rank H (numerical rank as
in :mod:`layout_opt.model.indices`), the parity space is the left null space: V (N x p), p = N - r,
orthonormal columns, V^T H = 0, taken from the last N - r left singular vectors of H. The readings
A = H x + e + b e_i (noise e, a fault of size b in sensor i) give the parity vector

    y = V^T A = V^T e + b v_i,      v_i = row i of V (sensor i's fault signature).

V is unique up to an orthogonal p x p rotation, so only basis-free quantities are reported:

    P = V V^T = I - H H^+,   |v_i|^2 = P_ii,   cos(theta_ij) = P_ij / sqrt(P_ii P_jj).

A fault in i is detectable iff v_i != 0 (P_ii > 0); faults in i and j are distinguishable iff v_i and
v_j are not parallel (|cos theta_ij| < 1). P is smooth in the layout wherever the rank of H is
constant, which is what the design constraint :func:`~layout_opt.redundancy.isolability_function` uses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import DEFAULT_RTOL, MODELS, Layout, evaluate_model, observation_matrix

__all__ = ["DETECT_TOL", "ISOLATE_TOL", "ParityAnalysis", "parity_basis", "parity_analysis"]

DETECT_TOL = 1e-6  # a parity vector counts as zero when |v_i| <= DETECT_TOL (|v_i| <= 1 always)
ISOLATE_TOL = 1e-6  # v_i, v_j count as parallel when |cos theta_ij| >= 1 - ISOLATE_TOL


def _spec(model: str):
    try:
        return MODELS[str(model)]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}") from None


def _rank_mask(s: np.ndarray, rtol: float) -> np.ndarray:
    """Boolean mask of singular values that count (last axis sorted descending), as in indices._rank."""
    if s.shape[-1] == 0:
        return np.zeros(s.shape, dtype=bool)
    return s > rtol * np.maximum(1.0, s[..., :1])




def parity_basis(h: np.ndarray, *, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """Orthonormal basis V of the left null space of ``h``.

    Parameters
    ----------
    h : ndarray, shape (N, m)
        Observation matrix (dimensionless columns).
    rtol : float
        A singular value counts when it exceeds ``rtol * max(1, s_max)``.

    Returns
    -------
    ndarray, shape (N, N - rank h)
        V with V^T V = I and V^T h = 0 (to rounding).
    """
    h = np.asarray(h, dtype=float)
    u, s, _ = np.linalg.svd(h, full_matrices=True)
    r = int(np.sum(_rank_mask(s, rtol)))
    return u[:, r:]


@dataclass(frozen=True)
class ParityAnalysis:
    """Parity space of one layout under one decoding model.

    Attributes
    ----------
    model : str
    names : tuple of str
        Sensor names, length N.
    rank : int
        Numerical rank of H.
    basis : ndarray, shape (N, p)
        V, orthonormal, V^T H = 0; row i is sensor i's parity vector (basis-dependent).
    projector : ndarray, shape (N, N)
        P = V V^T = I - H H^+ (basis-free).
    norms : ndarray, shape (N,)
        |v_i| = sqrt(P_ii) in [0, 1].
    cos : ndarray, shape (N, N)
        cos(theta_ij) = P_ij / sqrt(P_ii P_jj) (0 where either vector is zero; 1 on the diagonal).
    detectable : tuple of bool
        |v_i| > ``detect_tol``.
    groups : tuple of tuple of int
        Classes (size >= 2) of detectable sensors whose parity vectors are parallel
        (|cos| >= 1 - ``isolate_tol``): a fault in one cannot be told from a fault in another.
    min_angle_deg : float
        Smallest angle between the lines of two detectable parity vectors [deg] (nan if fewer than
        two detectable sensors; 0 when some pair is parallel).
    model_valid : bool
        The model's assumption holds for the layout (see ``evaluate_model``).
    """

    model: str
    names: tuple[str, ...]
    rank: int
    basis: np.ndarray
    projector: np.ndarray
    norms: np.ndarray
    cos: np.ndarray
    detectable: tuple[bool, ...]
    groups: tuple[tuple[int, ...], ...]
    min_angle_deg: float
    model_valid: bool
    detect_tol: float = DETECT_TOL
    isolate_tol: float = ISOLATE_TOL

    @property
    def dim(self) -> int:
        """Parity-space dimension p = N - rank."""
        return int(self.basis.shape[1])

    @property
    def isolable(self) -> bool:
        """Every single fault is detectable and distinguishable from every other single fault."""
        return all(self.detectable) and not self.groups

    @property
    def undetectable(self) -> tuple[int, ...]:
        return tuple(i for i, d in enumerate(self.detectable) if not d)

    def group_names(self) -> list[list[str]]:
        return [[self.names[i] for i in g] for g in self.groups]


def parity_analysis(
    layout: Layout,
    model: str,
    *,
    rtol: float = DEFAULT_RTOL,
    detect_tol: float = DETECT_TOL,
    isolate_tol: float = ISOLATE_TOL,
) -> ParityAnalysis:
    """Parity space, detectability and isolability of single faults of ``layout`` under ``model``.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
        The decoding model whose observation matrix H (N, k) defines the parity space.
    rtol : float
        Rank tolerance of H (relative to its largest singular value, at least 1).
    detect_tol, isolate_tol : float
        In (0, 1): a fault of sensor i is detectable when its parity vector has norm |v_i| > detect_tol,
        and faults i, j are isolable when |cos| of the angle between v_i and v_j < 1 - isolate_tol.

    Returns
    -------
    ParityAnalysis
        Rank of H, parity basis V (N, N - rank), projector P (N, N), parity norms |v_i| (N,), cosines
        (N, N), the detectable sensors, the groups of sensors whose faults cannot be told apart and the
        smallest angle between parity vectors [deg].
    """
    spec = _spec(model)
    if not (0 < detect_tol < 1 and 0 < isolate_tol < 1):
        raise ValueError(f"tolerances must lie in (0, 1), got detect_tol={detect_tol}, "
                         f"isolate_tol={isolate_tol}")
    h = observation_matrix(layout, spec.name)
    v = parity_basis(h, rtol=rtol)
    p = v @ v.T
    norms = np.sqrt(np.clip(np.diag(p), 0.0, None))
    det = norms > detect_tol
    safe = np.where(det, norms, 1.0)
    cos = p / np.outer(safe, safe)
    cos[~det, :] = 0.0
    cos[:, ~det] = 0.0
    np.fill_diagonal(cos, 1.0)
    cos = np.clip(cos, -1.0, 1.0)
    groups = _parallel_classes(cos, det, isolate_tol)
    idx = np.flatnonzero(det)
    if idx.size >= 2:
        c = np.abs(cos[np.ix_(idx, idx)])
        np.fill_diagonal(c, 0.0)
        min_angle = math.degrees(math.acos(min(1.0, float(c.max()))))
    else:
        min_angle = math.nan
    rep = evaluate_model(layout, spec.name, rtol=rtol)
    for arr in (v, p, norms, cos):
        arr.setflags(write=False)
    return ParityAnalysis(
        model=spec.name,
        names=layout.names,
        rank=layout.n - v.shape[1],
        basis=v,
        projector=p,
        norms=norms,
        cos=cos,
        detectable=tuple(bool(x) for x in det),
        groups=groups,
        min_angle_deg=min_angle,
        model_valid=rep.valid,
        detect_tol=detect_tol,
        isolate_tol=isolate_tol,
    )


def _parallel_classes(cos: np.ndarray, det: np.ndarray, tol: float) -> tuple[tuple[int, ...], ...]:
    """Connected components (size >= 2) of the 'parallel' relation among detectable sensors."""
    n = cos.shape[0]
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    par = (np.abs(cos) >= 1.0 - tol) & det[:, None] & det[None, :]
    for i, j in zip(*np.nonzero(np.triu(par, 1)), strict=True):
        parent[find(int(i))] = find(int(j))
    classes: dict[int, list[int]] = {}
    for i in range(n):
        if det[i]:
            classes.setdefault(find(i), []).append(i)
    return tuple(sorted(tuple(c) for c in classes.values() if len(c) >= 2))

