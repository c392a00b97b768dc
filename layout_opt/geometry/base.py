"""The declared interfaces of the geometry room: a parameterisation theta -> layout, and a smooth piece.

Every smooth piece of a design problem is a :class:`Parameterisation` (the sphere's chart-free map,
the cube's faces, the board, the cylinder's lateral surface, the model-9 face and type patterns, the
symmetric orbit unions): a map from a parameter vector theta (dimensionless, ``n_params``) to the N
mounting points r_i [m] and unit sensing axes u_i of a layout, written once for numpy arrays and CasADi
SX expressions alike. The optimiser, the verifier and the contract tests use only this interface
(``tests/test_mount_registry.py`` checks every registered mount against it).

A :class:`SubProblem` is one smooth piece of a problem: a parameterisation, the decoding model compiled
on it, and a lower bound (floor) of the objective on that piece. Mounts (:mod:`.registry`) produce
them; :class:`MountError` is how a mount says that a problem cannot be posed on it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..model import Layout

__all__ = ["Parameterisation", "LayoutMap", "SubProblem", "MountError"]


@runtime_checkable
class Parameterisation(Protocol):
    """theta -> layout of one smooth piece of a mount (frozen, hashable data).

    Attributes
    ----------
    n : int
        Number of single-axis accelerometers N (sensors are numbered unit by unit: sensor m k + j is
        axis j of unit k, m the unit size).
    size : float
        The normalising length a [m] (sphere radius, cube half-side, board half-length, cylinder
        radius); X = r / a is dimensionless.
    units : str
        ``single``, ``dual`` or ``triaxial`` (:mod:`.units`).
    n_params : int
        Length of theta.

    Methods
    -------
    bounds() -> (lb, ub)
        The box lb <= theta <= ub, both shape (n_params,), dimensionless. Bounds with a geometric
        meaning (the cube's in-face coordinates p in [-1, 1]: its edges and corners; the board's edges;
        the cylinder's end rings t = +-1) are reached exactly and are constraints of the problem (the
        verifier gives them multipliers); the others (|theta_i| <= ``BOX`` = 2 on normalised vectors)
        are a safeguard that a normalised theta never reaches.
    arrays(theta) -> (positions, axes)
        theta shape (n_params,) -> positions r (N, 3) [m] and unit axes u (N, 3).
    symbolic(theta) -> (X, U)
        theta an SX column (n_params x 1) -> CasADi SX matrices X = r / a (N x 3, dimensionless) and
        U (N x 3); the same map as ``arrays`` (a contract test compares both at random theta).
    layout(theta, *, name, meta) -> Layout
        The layout of ``arrays(theta)`` with ``size`` a.
    normalise(theta) -> theta
        The normal-form representative of the same layout (unit vectors where a vector is read as a
        direction, box coordinates clipped), shape (n_params,); at it the Euclidean gradient with
        respect to theta is the Riemannian gradient on the layout manifold.
    random(rng) -> theta
        A normalised random start inside ``bounds()`` (uniform on the manifold where that is defined).
    from_layout(layout, *, tol) -> theta
        The normalised theta with ``layout(theta)`` equal to ``layout`` (positions within tol a, axes
        up to sign within |cos| >= 1 - tol); ValueError saying why when the layout is not on this piece.
    """

    n: int
    size: float

    @property
    def units(self) -> str: ...

    @property
    def n_params(self) -> int: ...

    def bounds(self) -> tuple[np.ndarray, np.ndarray]: ...

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def symbolic(self, theta: Any) -> tuple[Any, Any]: ...

    def layout(self, theta: np.ndarray, *, name: str = "optimised", meta: dict | None = None) -> Layout: ...

    def normalise(self, theta: np.ndarray) -> np.ndarray: ...

    def random(self, rng: np.random.Generator) -> np.ndarray: ...

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray: ...


class LayoutMap:
    """Shared method of the parameterisations: ``layout(theta)`` from ``arrays(theta)`` and ``size``."""

    def layout(self, theta: np.ndarray, *, name: str = "optimised", meta: dict | None = None) -> Layout:
        """The :class:`~layout_opt.model.Layout` of theta (positions [m], unit axes, size a)."""
        pos, ax = self.arrays(theta)  # type: ignore[attr-defined]
        return Layout(name=name, size=self.size, positions=pos, axes=ax, meta=meta or {})  # type: ignore[attr-defined]


@dataclass(frozen=True)
class SubProblem:
    """One smooth piece: a parameterisation, the model compiled on it, and its exact floor.

    Attributes
    ----------
    label : str
        Human-readable name (``sphere``, ``cube faces +x:2 ...``, ``faces +x -x ...``), used in results.
    param : Parameterisation
    model : str
        The decoding model compiled on the piece ("6", "9", "11", "12").
    floor : float
        A lower bound of the objective (traces) on this piece, -inf if unknown.
    """

    label: str
    param: object
    model: str
    floor: float  # lower bound of the objective on this piece (-inf if unknown)


class MountError(ValueError):
    """A problem that cannot be posed on a mount; ``key`` is the problem-file key it concerns."""

    def __init__(self, message: str, *, key: str):
        super().__init__(message)
        self.key = key
