"""GDOP indices, identifiability, redundancy and least-squares decoders of a layout.

The paper's indices (Eq. 14-18), with J = [J1 J2], J1 rows u_i^T, J2 rows (r_i x u_i)^T / a::

    p''GDOP = sqrt(tr (J1^T J1)^-1),  w'GDOP = sqrt(tr (J2^T J2)^-1),  GDOP = sqrt(tr (J^T J)^-1)

Effective (model-aware) indices: a model with nuisance columns Q estimates them jointly with
(f, alpha); by the Frisch-Waugh-Lovell theorem the (f, alpha) block of (H^T H)^-1 is
(J~^T J~)^-1 with J~ = (I - P_Q) J and P_Q the orthogonal projector onto span(Q). The effective
indices are the same three formulas applied to J~ (so they equal the 6-column ones iff Q^T J = 0).
The per-output noise gains ``p_gain`` = sqrt(tr C_ff) and ``w_gain`` = sqrt(tr C_aa) of the joint
covariance C = (J~^T J~)^-1 are what one reading-noise sigma becomes on each output (w_gain in
units of sigma / a); gdop^2 = p_gain^2 + w_gain^2.

Ranks are numerical: a singular value counts when it exceeds ``rtol * max(1, s_max)`` (default
rtol = 1e-9, columns being dimensionless). An effective index is discontinuous where a nuisance
column moves from exactly zero to barely non-zero, so each report carries the singular values of the
nuisance block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernel
from .constants import G0
from .layout import Layout
from .observation import MODELS, SIX_UNKNOWNS, nuisance_columns, six_columns

__all__ = [
    "DEFAULT_RTOL",
    "VALIDITY_TOL",
    "Indices",
    "ModelReport",
    "Evaluation",
    "gdop_indices",
    "evaluate_model",
    "evaluate",
    "decoder",
    "lower_bounds",
    "noise_sigma",
    "G0",
]

DEFAULT_RTOL = 1e-9
VALIDITY_TOL = 1e-6  # largest |coefficient| / a a model may assume zero (files carry ~12 digits)


@dataclass(frozen=True)
class Indices:
    """p''GDOP, w'GDOP and GDOP (dimensionless); ``inf`` where not defined, with ``reason``."""

    p_gdop: float
    w_gdop: float
    gdop: float
    reason: str | None = None


@dataclass(frozen=True)
class ModelReport:
    """What a decoding model makes of a layout.

    Attributes
    ----------
    model : str
        "6", "9", "11" or "12".
    unknowns : tuple of str
        Row names of the decoder.
    rank : int
        Numerical rank of the observation matrix H.
    redundancy : int
        N - rank.
    valid : bool
        False where the model is misspecified for the layout (model 9 with non-vanishing squared-rate
        coefficients, model 11 with an axis not perpendicular to its lever arm).
    reason : str or None
        Why the model is invalid or some unknown is not identifiable.
    identifiable : tuple of bool
        Per unknown: estimable from the readings under this model.
    indices : Indices
        Effective p_gdop, w_gdop, gdop (``inf`` where not identifiable).
    p_gain, w_gain : float
        sqrt(tr C_ff), sqrt(tr C_aa) of the joint (f, alpha) covariance per unit reading sigma.
    nuisance_rank : int
        Numerical rank of the nuisance block Q (scaled by 1/a).
    nuisance_singular_values : tuple of float
        All singular values of Q, largest first (the conditioning that goes with the figure).
    misspecification : float
        Largest dimensionless coefficient the model assumes zero (max |q_i|/a over ignored columns).
    """

    model: str
    unknowns: tuple[str, ...]
    rank: int
    redundancy: int
    valid: bool
    reason: str | None
    identifiable: tuple[bool, ...]
    indices: Indices
    p_gain: float
    w_gain: float
    nuisance_rank: int
    nuisance_singular_values: tuple[float, ...]
    misspecification: float

    @property
    def nuisance_condition(self) -> float:
        """s_max / s_min over the non-zero singular values of Q (1 for an empty block)."""
        s = [x for x in self.nuisance_singular_values[: self.nuisance_rank]]
        return float(s[0] / s[-1]) if s else 1.0

    @property
    def motion_identifiable(self) -> bool:
        """All six of (f, alpha) estimable."""
        return all(self.identifiable[:6])


@dataclass(frozen=True)
class Evaluation:
    """The paper's 6-column indices and one report per decoding model."""

    layout: Layout
    paper: Indices
    models: dict[str, ModelReport]
    rtol: float


def _rank(s: np.ndarray, rtol: float) -> int:
    if s.size == 0:
        return 0
    return int(np.sum(s > rtol * max(1.0, float(s[0]))))


def _trace_inv(x: np.ndarray, rtol: float) -> float:
    """tr X^-1 for a symmetric PSD X; inf where X is singular to ``rtol``."""
    s = np.linalg.eigvalsh(x)[::-1]
    if s.size == 0:
        return 0.0
    if _rank(np.clip(s, 0.0, None), rtol) < s.size:
        return math.inf
    return float(np.sum(1.0 / s))


def gdop_indices(j: np.ndarray, *, rtol: float = DEFAULT_RTOL) -> Indices:
    """The paper's three indices of a (possibly projected) N x 6 matrix J = [J1 J2].

    Parameters
    ----------
    j : ndarray, shape (N, 6)
        Columns (u, (r x u)/a), dimensionless.
    """
    j1, j2 = j[:, :3], j[:, 3:]
    tp = _trace_inv(j1.T @ j1, rtol)
    tw = _trace_inv(j2.T @ j2, rtol)
    tg = _trace_inv(j.T @ j, rtol)
    reasons = []
    if math.isinf(tp):
        reasons.append("the sensing axes do not span 3-D space (p'' not resolvable)")
    if math.isinf(tw):
        reasons.append("the moment arms r_i x u_i do not span 3-D space (w' not resolvable)")
    if math.isinf(tg) and not reasons:
        reasons.append("p'' and w' columns are linearly dependent")
    return Indices(math.sqrt(tp), math.sqrt(tw), math.sqrt(tg), "; ".join(reasons) or None)


def _misspecification(layout: Layout, model: str) -> float:
    """Largest |quantity| / a the model assumes zero (:func:`kernel.assumed_zero_columns`)."""
    z = kernel.assumed_zero_columns(layout.positions, layout.axes, model) / layout.size
    return float(np.max(np.abs(z), initial=0.0))


def evaluate_model(layout: Layout, model: str, *, rtol: float = DEFAULT_RTOL) -> ModelReport:
    """Rank, identifiability, validity and effective indices of ``layout`` under ``model``.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3), size a [m].
    model : {"6", "9", "11", "12"}
        The decoding model (docs/math.md, section 2): its k unknowns are (f, alpha) and its nuisance
        rate terms.
    rtol : float
        Rank tolerance, as in :func:`evaluate`.

    Returns
    -------
    ModelReport
        Rank and redundancy N - k, per-unknown identifiability (k,), validity (the coefficients the model
        assumes zero, relative to a), effective indices (dimensionless), the noise gains ``p_gain`` of f
        (units of sigma) and ``w_gain`` of alpha (units of sigma / a), the nuisance singular values, the
        misspecification and the reason when a quantity is undefined.
    """
    spec = MODELS[str(model)]
    j = six_columns(layout)
    q = nuisance_columns(layout, spec.name)
    h = np.concatenate([j, q], axis=1)
    s_h = np.linalg.svd(h, compute_uv=False)
    rank = _rank(s_h, rtol)

    _, jt, q_rank, s_q = kernel.effective_information(j, q, rtol=rtol)  # J~ = (I - P_Q) J
    idx = gdop_indices(jt, rtol=rtol)

    # Identifiability: unknown k is estimable iff e_k lies in the row space of H.
    _, s_full, vt = np.linalg.svd(h, full_matrices=False)
    vr = vt[:rank]
    resid = 1.0 - np.sum(vr**2, axis=0)  # |(I - P_row) e_k|^2
    identifiable = tuple(bool(x < 1e-6) for x in resid)

    mis = _misspecification(layout, spec.name)
    valid = mis <= VALIDITY_TOL if spec.assumed_zero else True
    reasons = []
    if not valid:
        what = "u_i.r_i" if spec.assumed_zero == ("u.r",) else "squared-rate coefficients"
        reasons.append(f"misspecified: {what} up to {mis:.3g} a are non-zero, but the model assumes {spec.assumption}")
    lost = [nm for nm, ok in zip(spec.unknowns, identifiable, strict=True) if not ok]
    if lost:
        reasons.append("not identifiable: " + ", ".join(lost))
    if idx.reason and not lost:
        reasons.append(idx.reason)

    m = jt.T @ jt
    if _rank(np.clip(np.linalg.eigvalsh(m)[::-1], 0, None), rtol) == 6:
        c = np.linalg.inv(m)
        p_gain = math.sqrt(float(np.trace(c[:3, :3])))
        w_gain = math.sqrt(float(np.trace(c[3:, 3:])))
    else:
        p_gain = w_gain = math.inf
    return ModelReport(
        model=spec.name,
        unknowns=spec.unknowns,
        rank=rank,
        redundancy=layout.n - rank,
        valid=bool(valid),
        reason="; ".join(reasons) or None,
        identifiable=identifiable,
        indices=idx,
        p_gain=p_gain,
        w_gain=w_gain,
        nuisance_rank=q_rank,
        nuisance_singular_values=tuple(float(x) for x in s_q),
        misspecification=mis,
    )


def evaluate(layout: Layout, *, rtol: float = DEFAULT_RTOL) -> Evaluation:
    """The paper's indices and every model's report.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3), size a [m] (the index scale).
    rtol : float
        Rank tolerance: a singular value counts when it exceeds ``rtol * max(1, s_max)`` (columns are
        dimensionless, positions scaled by 1/a).

    Returns
    -------
    Evaluation
        ``paper``: the paper's six-column :class:`Indices` (p''GDOP, w''GDOP, GDOP; dimensionless, the
        angular part per a); ``models``: one :class:`ModelReport` per decoding model "6", "9", "11", "12".
    """
    paper = gdop_indices(six_columns(layout), rtol=rtol)
    models = {name: evaluate_model(layout, name, rtol=rtol) for name in MODELS}
    return Evaluation(layout=layout, paper=paper, models=models, rtol=rtol)


def decoder(layout: Layout, model: str, *, scaled: bool = False, rtol: float = DEFAULT_RTOL) -> np.ndarray:
    """The least-squares decoding matrix H^+ (the paper's Eq. 9-10), shape (n_unknowns, N).

    With ``scaled=False`` (default) it maps readings [m/s^2] to physical unknowns: f [m/s^2],
    alpha [rad/s^2], rate products [rad^2/s^2]. Rows of unknowns that are not identifiable (see
    :func:`evaluate_model`) are the minimum-norm solution's and carry no meaning.
    """
    j = six_columns(layout, scaled=True)
    q = nuisance_columns(layout, model, scaled=True)
    h = np.concatenate([j, q], axis=1)
    d = np.linalg.pinv(h, rcond=rtol)
    if scaled:
        return d
    # H_phys = H diag(1, 1, 1, a, ..., a)  =>  H_phys^+ = diag(1, 1, 1, 1/a, ...) H^+
    scale = np.ones(h.shape[1])
    scale[3:] = 1.0 / layout.size
    return scale[:, None] * d


def lower_bounds(n: int, *, radius_ratio: float = 1.0, units: str = "single") -> Indices:
    """Closed-form lower bounds of the 6-column indices.

    For N unit axes with |r_i| <= rho * a: tr(J1^T J1) = N and tr(J2^T J2) <= rho^2 N, and
    tr X^-1 >= 9 / tr X for 3x3 X > 0, so p''GDOP >= 3/sqrt(N), w'GDOP >= 3/(rho sqrt(N)) and
    GDOP^2 >= 9/N + 9/(rho^2 N) (the diagonal blocks of M^-1 dominate A^-1 and D^-1); rho = 1 gives
    sqrt(18/N). Triaxial units at |r_k| <= rho a add (I - r^ r^T) |r|^2/a^2 per triad to D, so
    tr D <= 2 rho^2 N / 3 and GDOP >= sqrt(9/N + 27/(2 rho^2 N)) (= sqrt(22.5/N) for rho = 1).

    Parameters
    ----------
    n : int
        Number of single-axis accelerometers.
    radius_ratio : float
        rho = max |r_i| / a.
    units : {"single", "dual", "triaxial"}
    """
    if n <= 0 or radius_ratio <= 0:
        return Indices(math.inf, math.inf, math.inf, "empty layout")
    tp = 9.0 / n
    frac = 2.0 / 3.0 if units == "triaxial" else 1.0
    tw = 9.0 / (frac * radius_ratio**2 * n)
    return Indices(math.sqrt(tp), math.sqrt(tw), math.sqrt(tp + tw))


def noise_sigma(report: ModelReport, *, size: float, density_ug: float, bandwidth_hz: float) -> dict:
    """1-sigma output noise of a layout decoded with ``report``'s model.

    Reading noise sigma = density [ug/sqrt(Hz)] * 1e-6 * g0 * sqrt(bandwidth [Hz]) (white noise over
    an equivalent noise bandwidth), identical and independent per accelerometer. Then
    sigma_f = p_gain * sigma [m/s^2] and sigma_alpha = w_gain * sigma / a [rad/s^2] (root of the
    trace of each output's covariance, i.e. the RMS of the error vector's norm).
    """
    sigma = density_ug * 1e-6 * G0 * math.sqrt(bandwidth_hz)
    return {
        "reading_sigma": sigma,
        "p_sigma": report.p_gain * sigma,
        "w_sigma": report.w_gain * sigma / size,
    }


def unknown_index(name: str) -> int:
    """Column of a motion unknown in J (helper for reports)."""
    return SIX_UNKNOWNS.index(name)
