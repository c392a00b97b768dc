"""The reading model of a rigid accelerometer array and its four decoding models.

Accelerometer i at r_i [m] with unit axis u_i reads the specific force at its point::

    A_i = u_i . s(r_i),   s(r) = f + alpha x r + w x (w x r),   f = p'' + g
        = u_i . f + (r_i x u_i) . alpha + q_i . m(w)

with the six angular-rate products m = (wx^2, wy^2, wz^2, wx*wy, wx*wz, wy*wz) and, from
u^T (w w^T - |w|^2 I) r = (u.w)(r.w) - |w|^2 (u.r), the coefficients

    on wj^2    : u_ij r_ij - u_i . r_i
    on wj*wk   : u_ij r_ik + u_ik r_ij     (j < k)

Decoding models, named by their number of unknowns:

* ``"6"``  : (f, alpha); the rate terms are supplied from elsewhere (integration of alpha).
* ``"9"``  : (f, alpha, wx*wy, wx*wz, wy*wz), the paper's (Eq. 3-10). Exact only where every
  squared-rate coefficient vanishes, i.e. u_i and r_i use disjoint body coordinates.
* ``"11"`` : when every u_i . r_i = 0 the three squared-rate coefficients of a row sum to zero, so
  only (wx^2 - wz^2, wy^2 - wz^2) and the three products enter: c_x wx^2 + c_y wy^2 + c_z wz^2 =
  c_x (wx^2 - wz^2) + c_y (wy^2 - wz^2).
* ``"12"`` : all six products (the general linear model).

Scaled matrices divide every column but the specific-force ones by a, so that all columns are
dimensionless; this changes no effective index, only how the nuisance block is reported.
"""

from __future__ import annotations

import numpy as np

from . import kernel
from .kernel import MODELS, SIX_UNKNOWNS, ModelSpec
from .layout import Layout

__all__ = [
    "MODELS",
    "ModelSpec",
    "SIX_UNKNOWNS",
    "rate_coefficients",
    "observation_matrix",
    "nuisance_columns",
    "six_columns",
    "specific_force_field",
]

def rate_coefficients(positions: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Coefficients q_i of the six angular-rate products in each reading.

    Parameters
    ----------
    positions, axes : ndarray, shape (N, 3)
        r_i [m] and unit u_i.

    Returns
    -------
    ndarray, shape (N, 6)
        Columns (wx^2, wy^2, wz^2, wx*wy, wx*wz, wy*wz) [m] (:func:`kernel.rate_coefficient_columns`).
    """
    return kernel.rate_coefficient_columns(np.asarray(positions, dtype=float), np.asarray(axes, dtype=float))


def six_columns(layout: Layout, *, scaled: bool = True) -> np.ndarray:
    """J = [u_i^T, (r_i x u_i)^T / a], shape (N, 6) (the paper's Eq. 15 with Eq. 18).

    With ``scaled=False`` the lever-arm columns are in metres (not divided by a).
    """
    lever = kernel.lever_columns(layout.positions, layout.axes)
    if scaled:
        lever = lever / layout.size
    return np.concatenate([layout.axes, lever], axis=1)


def nuisance_columns(layout: Layout, model: str, *, scaled: bool = True) -> np.ndarray:
    """The angular-rate columns of ``model``, shape (N, k) with k = 0, 3, 5 or 6 [1, or m unscaled]."""
    q = kernel.nuisance_columns_of(layout.positions, layout.axes, model)
    return q / layout.size if scaled else q


def observation_matrix(layout: Layout, model: str, *, scaled: bool = True) -> np.ndarray:
    """H of ``model``: readings = H @ unknowns, shape (N, n_unknowns).

    Columns in the order of ``MODELS[model].unknowns``. With ``scaled=True`` every column but the
    specific-force ones is divided by a (dimensionless); with ``scaled=False`` H maps physical
    unknowns (m/s^2, rad/s^2, rad^2/s^2) to readings in m/s^2.
    """
    return np.concatenate([six_columns(layout, scaled=scaled), nuisance_columns(layout, model, scaled=scaled)],
                          axis=1)


def specific_force_field(
    positions: np.ndarray, f: np.ndarray, alpha: np.ndarray, w: np.ndarray
) -> np.ndarray:
    """s(r) = f + alpha x r + w x (w x r): the specific force [m/s^2] at each point, shape (N, 3).

    This is the direct (non-linearised) evaluation, the oracle for the linear models above.
    """
    r = np.asarray(positions, dtype=float)
    f = np.asarray(f, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    w = np.asarray(w, dtype=float)
    return f + np.cross(alpha, r) + np.cross(w, np.cross(w, r))
