"""The mount registry: every mount is one class that knows all of its own facts.

A mount is where the units may sit. Each class below holds the mount's own parameters (frozen data) and
knows, for a problem posed on it:

* its **checks** (:meth:`Mount.check`): its own keys, the decoding models it keeps exact, symmetry,
  ``max_per_face``, the mounting constraints and the packing bound that proves a separation impossible;
* its **pieces** (:meth:`Mount.pieces`): the smooth sub-problems (:class:`~.base.SubProblem`) a start
  visits, and the **layout -> piece** map (:meth:`Mount.piece_of_layout`) that optimise's references and
  verify use;
* its **bounding radius** R (:attr:`Mount.radius`), from which the closed-form bound takes rho = R / a;
* its **box bounds** (:meth:`Mount.box_bounds`): the geometric bounds of a piece's theta (cube edges and
  corners, board edges, cylinder end rings) that the verifier treats as constraints with multipliers;
* its **notes** for results, its **dictionary form** (``mount_parameters`` of result.json and the problem
  file's mount keys), the phrase a summary uses, and how it is **drawn** (:meth:`Mount.drawing`: pure
  polylines and points that :mod:`layout_opt.plots.optimize` draws);
* its **geometry** as a check independent of any parameterisation: :meth:`Mount.residual` (distance of a
  point from the mount [m]) and :meth:`Mount.normals` (the normal ``tangent`` axes are perpendicular to).

The problem (:class:`layout_opt.problem.DesignProblem`) is passed in as plain data (duck typed: n, units,
axes, model, objective, ... are read from it); nothing here imports the problem, a solver or a file
format. :data:`MOUNTS` maps the problem-file name to the class; :func:`mount_of` builds the mount of a
problem (the sphere with ``symmetry:`` is its variant :class:`SymmetricSphere`). A new mount is one class
here, registered in :data:`MOUNTS`, with its :meth:`Mount.examples`; the contract tests in
``tests/test_mount_registry.py`` then run on it.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..model import Layout, gdop_indices
from ..terms import INDEX_TERMS, TERMS
from .base import MountError, SubProblem
from .board import (
    MIN_CLEARANCE,
    Board,
    BoardRows,
    KeepOut,
    Pieces,
    Polygon,
    board_bounds,
    board_pieces,
    board_slots,
    pattern_label,
    piece_parameterisation,
    rectangle,
    sketch,
    top_view,
    units_of_layout,
)
from .constraints import ball_packing, cap_packing, disc_packing
from .faces import FacePattern, face_patterns
from .model9 import TYPE_NAMES, Model9SinglePattern, model9_single_patterns, types_of_counts
from .mounts import (
    FACE_NAMES,
    CubeParameterisation,
    CylinderParameterisation,
    PlaneParameterisation,
    cube_face_patterns,
    faces_of_counts,
)
from .sites import MAX_SELECTIONS, SiteSet, count_selections, unobservable
from .units import UNIT_SIZES

__all__ = ["Mount", "Sphere", "SymmetricSphere", "Cube", "Plane", "Cylinder", "Sites", "Stack", "MountDrawing",
           "BoardFace", "BoardFeature", "BoardChip", "MOUNTS",
           "MOUNT_NAMES", "MOUNT_KEYS", "MOUNT_CLASSES", "mount_class", "mount_of", "mount_from_fields",
           "plane_resolution_note"]

@dataclass(frozen=True)
class BoardFeature:
    """A keep-out or a hole of a board face, in the face's own coordinates.

    Attributes
    ----------
    kind : {"keep_out", "hole"}
    polygon : ndarray
        (k, 2) [m] vertices in the face's (e1, e2) coordinates (closed implicitly); a circle is a polygon too.
    label : str
        What the drawing writes beside it (e.g. "M3", "connector"); may be empty.
    shape : {"polygon", "rectangle", "circle"}
        The shape the problem file gave (a circle is drawn as a circle of ``circle``).
    circle : (float, float, float) or None
        (centre e1, centre e2, radius) [m] of a circular feature.
    """

    kind: str
    polygon: np.ndarray
    label: str = ""
    shape: str = "polygon"
    circle: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class BoardChip:
    """One part (chip) on a board face, in the face's own coordinates.

    Attributes
    ----------
    sensors : tuple of int
        Indices into the layout of the sensors of this part (one unit).
    centre : ndarray
        (2,) [m] the part's centre in the face's (e1, e2) coordinates.
    outline : ndarray
        (k, 2) [m] the part's footprint, turned by its orientation, in the face's coordinates (closed implicitly).
    part : int or None
        Index of the part's axis set in ``board.part_axes`` (None: continuous axes).
    orientation_deg : float
        The part's turn about its own normal [deg].
    """

    sensors: tuple[int, ...]
    centre: np.ndarray
    outline: np.ndarray
    part: int | None = None
    orientation_deg: float = 0.0


@dataclass(frozen=True)
class BoardFace:
    """One face of a board as a designer looks at it (from outside, towards -normal).

    Attributes
    ----------
    name : str
        E.g. "top (+z)", "bottom (-z), seen from below".
    origin : ndarray
        (3,) [m] a point of the face's plane (its (0, 0)).
    e1, e2 : ndarray
        (3,) unit in-plane directions drawn rightwards and upwards; e1 x e2 is the face's outward normal (a
        face seen from below has e2 = -y: the drawing is mirrored, y pointing down).
    outline : ndarray
        (k, 2) [m] the board outline in (e1, e2) coordinates.
    features : tuple of BoardFeature
        Keep-outs and holes of this face.
    footprint : (float, float) or None
        Nominal chip body (w, l) [m] of the face's parts (the legend states it; ``chips`` are drawn).
    chips : tuple of BoardChip
        The parts of a layout on this face (empty without a layout or without footprints).
    board : int
        Which board the face belongs to (0, or 0 / 1 for the lower / upper board of a stack).
    """

    name: str
    origin: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    outline: np.ndarray
    features: tuple[BoardFeature, ...] = ()
    footprint: tuple[float, float] | None = None
    chips: tuple[BoardChip, ...] = ()
    board: int = 0

    def plane_distance(self, positions: np.ndarray) -> np.ndarray:
        """|n . (r - origin)| [m] of points (N, 3) [m] from the face's plane."""
        n = np.cross(self.e1, self.e2)
        return np.abs((np.asarray(positions, dtype=float) - self.origin) @ n)

    def coordinates(self, points: np.ndarray) -> np.ndarray:
        """(M, 2) [m] face coordinates (e1, e2) of points (M, 3) [m] of the board frame."""
        rel = np.asarray(points, dtype=float).reshape(-1, 3) - self.origin
        return np.column_stack([rel @ self.e1, rel @ self.e2])


@dataclass(frozen=True)
class MountDrawing:
    """What a figure draws of a mount (:mod:`layout_opt.plots.optimize`): the view a designer uses.

    Attributes
    ----------
    lines : tuple of ndarray
        Polylines, each (k, 3) [m] (the 3-D view and the generic orthographic views).
    points : ndarray
        (M, 3) [m] marker points (candidate sites), possibly empty.
    extent : float
        Half-extent of the mount [m] (the axes limits cover it).
    view : str
        The flat view: ``"sphere"`` (two hemispheres seen from +z and -z), ``"box"`` (the box unfolded as
        a net), ``"cylinder"`` (the lateral surface unrolled), ``"board"`` (each face from outside), or
        ``""`` for a mount without a specific view (orthographic top, front and side views).
    dims : tuple of float
        The view's dimensions [m]: sphere (a,), box half-sides (hx, hy, hz), cylinder (R, h).
    centre : tuple of float
        (3,) [m] centre of the box view.
    faces : tuple of BoardFace
        The board view's faces, drawn side by side (with a layout: its chips on each face).
    normalisation : str
        What the normalising length a is on this mount (the figure's caption states it).
    caption : str
        A line the figure writes under its title (the stack: the boards' spacing).
    board, top_view
        Boards only: the 2-D sketch (outline and keep-outs) and, when :meth:`Mount.drawing` was given a layout,
        its top view (chip footprints, axes, label anchors that do not collide).
    """

    lines: tuple[np.ndarray, ...]
    points: np.ndarray
    extent: float
    view: str = ""
    dims: tuple[float, ...] = ()
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    faces: tuple[BoardFace, ...] = ()
    normalisation: str = ""
    caption: str = ""
    board: Any = None  # a board's top-view sketch (:class:`~.board.BoardSketch`: outline, keep-outs), or None
    top_view: Any = None  # with a layout: :class:`~.board.TopView` (chips, footprints, axes, label anchors)


def _mm(x: float) -> str:
    return f"{1e3 * x:.4g} mm"


def _no_points() -> np.ndarray:
    return np.zeros((0, 3))


def _grid_lines(grid: np.ndarray) -> tuple[np.ndarray, ...]:
    """The polylines of a wireframe over a (I, J, 3) grid: every row and every column."""
    return tuple(grid[i] for i in range(grid.shape[0])) + tuple(grid[:, j] for j in range(grid.shape[1]))


def _unit_size_of(board: Board, layout: Layout) -> int:
    """Sensors per unit of a board layout: the parts' axis count, else the layout's ``meta.board.units`` (one entry
    per unit, as optimise writes it), else the run of sensors sharing the first point."""
    if board.part_axes is not None:
        return len(board.part_axes[0])
    units = ((layout.meta or {}).get("meta", {}).get("board") or (layout.meta or {}).get("board") or {}).get("units")
    if units and layout.n % len(units) == 0 and layout.n // len(units) in (1, 2, 3):
        return layout.n // len(units)
    p = layout.positions
    k = 1
    while k < min(3, layout.n) and np.max(np.abs(p[k] - p[0])) <= 1e-9 * max(layout.size, 1e-12):
        k += 1
    return k


class Mount:
    """One kind of mount (abstract). Subclasses are frozen dataclasses holding the mount's parameters.

    The attributes listed are class attributes, set by each subclass.

    Attributes
    ----------
    name : str
        The problem file's ``mount:`` value.
    keys : tuple of str
        Problem-file keys of this mount besides ``size`` (e.g. ``half_width``).
    phrase : str
        How a summary names the mount and its size a ("the sphere a").
    exact_models : tuple of str
        Decoding models whose exactness the mount's pieces guarantee (model 9: every squared-rate
        coefficient zero; model 11: u.r = 0); the others are always exact.
    enumerated : bool
        True for a discrete mount solved by exact enumeration (no smooth pieces).
    bound_meaning : str
        What an active box bound of a piece's theta is on this mount (for the verifier's notes).
    geometry_bound_kind : str
        What the mount's own bound (:meth:`geometry_bounds`) is, as a figure's legend names it.
    """

    name: ClassVar[str] = ""
    keys: ClassVar[tuple[str, ...]] = ()
    phrase: ClassVar[str] = ""
    exact_models: ClassVar[tuple[str, ...]] = ()
    enumerated: ClassVar[bool] = False
    #: the mount's one-piece chart can take the mapped build (cost linear in N) outside its exact models
    linear_cost: ClassVar[bool] = False
    bound_meaning: ClassVar[str] = ""
    geometry_bound_kind: ClassVar[str] = "the mount's geometry bound"
    size: float

    # -- construction ---------------------------------------------------------------------------
    @classmethod
    def from_fields(cls, size: float, *, half_width: float | None = None, height: float | None = None,
                    sites: SiteSet | None = None, symmetry: str | None = None, board: Board | None = None,
                    spacing: float | None = None) -> Mount:
        """The mount from the problem file's fields (fields of other mounts are ignored here; the problem
        file rejects them)."""
        return cls(size=size)  # type: ignore[call-arg]

    @classmethod
    def examples(cls) -> tuple[dict[str, Any], ...]:
        """Small problems on this mount (DesignProblem keyword arguments without ``name``) covering its
        variants: the contract tests run on each."""
        raise NotImplementedError

    # -- checks ---------------------------------------------------------------------------------
    def check(self, problem) -> None:
        """Raise :class:`~.base.MountError` (message and key) when ``problem`` cannot be posed here."""
        self.check_fields(problem)
        self.check_model(problem)
        if problem.symmetry is not None:
            self.check_symmetry(problem)
        if problem.max_per_face is not None:
            self.check_max_per_face(problem)
        if problem.max_pieces < 1:
            raise MountError(f"max_pieces must be >= 1, got {problem.max_pieces}", key="max_pieces")
        for i, (d, beta) in enumerate(problem.keep_out):
            if len(d) != 3 or not np.linalg.norm(d) > 0 or not 0 < beta < 180:
                raise MountError(f"a keep-out cone needs a non-zero direction and 0 < angle_deg < 180, got "
                                 f"{d!r}, {beta!r}", key=f"keep_out[{i}]")
        d = problem.min_separation
        if d is not None:
            if not (d > 0 and math.isfinite(d)):
                raise MountError(f"min_separation must be a positive length [m], got {d!r}", key="min_separation")
            why = self.separation_infeasible(d, problem.n_units)
            if why:
                raise MountError(f"no layout of {problem.n_units} units can keep min_separation = {d:g} m: {why}",
                                 key="min_separation")
        self.check_capacity(problem)

    def check_fields(self, problem) -> None:
        """The mount's own parameters (its keys)."""

    def check_model(self, problem) -> None:
        m = problem.model
        if m == "9" and "9" not in self.exact_models:
            raise MountError(
                f"model 9 needs u and r with disjoint coordinate supports; its exact enumeration is implemented "
                f"on the sphere (and on candidate sites, which are filtered), not on mount: {self.name}", key="model")
        if m == "11" and "11" not in self.exact_models:
            raise MountError(
                f"model 11 assumes u.r = 0 for every sensor, which only tangent axes on the sphere guarantee; "
                f"not available on mount: {self.name}", key="model")

    def check_symmetry(self, problem) -> None:
        raise MountError(f"symmetry is implemented on the sphere only, not on mount: {self.name}", key="symmetry")

    def check_max_per_face(self, problem) -> None:
        raise MountError("max_per_face applies to mount: cube only", key="max_per_face")

    def check_capacity(self, problem) -> None:
        """Checks that need every other setting validated first (the site list's size, ...)."""

    def separation_infeasible(self, d: float, n_units: int) -> str | None:
        """Why ``n_units`` points at mutual distance >= d [m] cannot fit on the mount (None if no proof)."""
        return self.packing(d, n_units, size=self.size, radius=self.radius)

    @classmethod
    def packing(cls, d: float, n_units: int, *, size: float, radius: float,
                half_width: float | None = None) -> str | None:
        """The mount's packing bound with explicit dimensions (default: balls inside the bounding ball)."""
        return ball_packing(d, n_units, radius)

    # -- pieces ---------------------------------------------------------------------------------
    def pieces(self, problem) -> tuple[SubProblem, ...]:
        """Every smooth piece of the problem on this mount, in the order a start visits them."""
        raise NotImplementedError

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        """The piece ``layout`` lies on (ValueError saying why it fits none)."""
        raise NotImplementedError

    def geometry_bounds(self, problem) -> dict[str, float]:
        """Proven lower bounds of the indices from the mount's own geometry, sharper than the sphere-type bound
        with the bounding radius (the problem's bound is the larger of the two); {} when the mount has none."""
        return {}

    def bound_kind(self, problem) -> str:
        """What the problem's bound is (a figure's legend names it): the mount's own bound
        (:attr:`geometry_bound_kind`) where :meth:`geometry_bounds` is the binding one for a term of the
        objective, else the terms' closed-form bound (:attr:`layout_opt.terms.Term.bound_kind`)."""
        rho = self.radius / self.size
        own = self.geometry_bounds(problem)
        kinds = []
        for k, _ in problem.objective:
            t = TERMS[k]
            if t.bound is None:
                continue
            closed = t.bound(problem.n, rho, problem.units)
            g = own.get(k)
            kind = self.geometry_bound_kind if (g is not None and math.isfinite(g) and g > closed) else t.bound_kind
            if kind not in kinds:
                kinds.append(kind)
        return " and ".join(kinds) or "bound"

    def constraint_rows(self, problem):
        """The mount's own constraint rows (a board's outline, keep-outs, footprints), or None."""
        return None

    def box_bounds(self, piece: SubProblem) -> tuple[np.ndarray, np.ndarray]:
        """(lb, ub) of the piece's theta, each (n_params,): the bounds a verifier treats as constraints
        where they are active (at a normalised theta only the geometric ones can be)."""
        return piece.param.bounds()

    # -- facts ----------------------------------------------------------------------------------
    @property
    def radius(self) -> float:
        """The bounding radius R [m]: the largest |r| a point of the mount can have."""
        raise NotImplementedError

    def notes(self, problem) -> list[str]:
        """What a result on this mount states about its pieces and its bound."""
        return []

    def to_dict(self) -> dict:
        """The mount's parameters as written into result.json (``mount_parameters``)."""
        return {"size": self.size}

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        """How a figure draws the mount (the drawing hook of :func:`layout_opt.plots.optimize.layout_figure`).

        ``layout`` (and its ``units``: single, dual or triaxial; None: read from the layout) lets a mount put
        the layout's own mount data into the drawing (a board: each part's footprint on its face); mounts whose
        drawing does not depend on the layout ignore both. This default (a mount without a drawing of its own)
        has no lines, and the figure shows the parts in orthographic top, front and side views."""
        return MountDrawing(lines=(), points=_no_points(), extent=self.radius,
                            normalisation=f"a = {_mm(self.size)} ({self.phrase}; bounding radius {_mm(self.radius)})")

    # -- geometry (independent of the parameterisations) ----------------------------------------
    def residual(self, positions: np.ndarray) -> np.ndarray:
        """Distance [m] of each point (N, 3) [m] from the mount, shape (N,)."""
        raise NotImplementedError

    def normals(self, positions: np.ndarray) -> np.ndarray | None:
        """Unit normals (N, 3) at points of the mount (``tangent`` axes are perpendicular to them)."""
        return None


# -- the sphere and its variants ------------------------------------------------------------------------
_FACE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")


def _pattern_indices(pat: FacePattern) -> dict[str, float]:
    """The 6-column indices of a face pattern (angle-independent, see geometry.faces)."""
    lay = pat.layout(np.tile([1.0, 0.0], len(pat.points)))
    j = np.concatenate([lay.axes, np.cross(lay.positions / lay.size, lay.axes)], axis=1)
    ind = gdop_indices(j)
    return {"p_gdop": ind.p_gdop, "w_gdop": ind.w_gdop, "gdop": ind.gdop}


def _types_label(types: tuple[int, ...]) -> str:
    """``types +x:2 ring-z:1 ...`` (counts) for sensors numbered type by type, else one name per sensor."""
    if list(types) == sorted(types):
        return "types " + " ".join(f"{TYPE_NAMES[t]}:{types.count(t)}" for t in sorted(set(types)))
    return "types " + " ".join(TYPE_NAMES[t] for t in types)


@dataclass(frozen=True)
class Sphere(Mount):
    """The sphere |r| = a (``size`` = a [m]).

    Pieces: the chart-free sphere map; under model 9 the exact pieces - dual units: the face-point
    patterns (one in-plane angle per unit, :mod:`.faces`), ordered by their exact 6-column floors; single
    units: the type-count patterns (:mod:`.model9`), most balanced first, floored by the closed-form bound.
    """

    linear_cost: ClassVar[bool] = True

    size: float
    name: ClassVar[str] = "sphere"
    phrase: ClassVar[str] = "the sphere a"
    exact_models: ClassVar[tuple[str, ...]] = ("9", "11")

    @classmethod
    def from_fields(cls, size, *, half_width=None, height=None, sites=None, symmetry=None, board=None,
                    spacing=None) -> Mount:
        if symmetry is not None:
            return SymmetricSphere(size=size, group=symmetry)
        return cls(size=size)

    @classmethod
    def examples(cls):
        a = {"size": 0.035, "mount": "sphere"}
        return (
            {**a, "n": 8, "units": "single", "axes": "free", "model": "6"},
            {**a, "n": 12, "units": "single", "axes": "tangent", "model": "11"},
            {**a, "n": 8, "units": "dual", "axes": "tangent", "model": "6"},
            {**a, "n": 12, "units": "dual", "axes": "free", "model": "12"},
            {**a, "n": 9, "units": "triaxial", "axes": "free", "model": "6"},
            {**a, "n": 9, "units": "triaxial", "axes": "aligned", "model": "6"},
            {**a, "n": 10, "units": "dual", "axes": "tangent", "model": "9"},
            {**a, "n": 10, "units": "single", "axes": "tangent", "model": "9", "max_pieces": 3},
        )

    @property
    def radius(self) -> float:
        return float(self.size)

    @classmethod
    def packing(cls, d, n_units, *, size, radius, half_width=None):
        return cap_packing(d, n_units, size)

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        if problem.model == "9" and problem.units == "single":
            floor = problem._bound_traces()
            out = []
            for counts in model9_single_patterns(problem.n):
                types = types_of_counts(counts)
                out.append(SubProblem(_types_label(types), Model9SinglePattern(types, problem.size), "9", floor))
            return tuple(out)
        if problem.model == "9":
            return self._face_pattern_pieces(problem)
        return (SubProblem("sphere", problem.sphere_param(), problem.compiled_model, -math.inf),)

    def _face_pattern_pieces(self, problem) -> tuple[SubProblem, ...]:
        """Model 9, dual units: the face-point patterns, by their exact angle-independent 6-column floors
        (model 9's effective index is >= the 6-column one); patterns whose floor is infinite (unobservable)
        or already violates an index constraint are dropped."""
        pieces = []
        for pts in face_patterns(problem.n // 2):
            pat = FacePattern(points=pts, size=problem.size)
            six = _pattern_indices(pat)
            floor = sum(w * six.get(k, 0.0) ** 2 for k, w in problem.objective)  # other terms: T >= 0
            if floor == math.inf:
                continue  # the 6-column indices are infinite for every angle: not observable
            if any(k in six and six[k] > mx for k, mx in problem.constraints):
                continue  # even the 6-column index violates a constraint: infeasible piece
            pieces.append(SubProblem("faces " + " ".join(_FACE_NAMES[c] for c in pts), pat, "9", floor))
        return tuple(sorted(pieces, key=lambda s: s.floor))

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        if problem.model == "9" and problem.units == "single":
            pat = Model9SinglePattern.of_layout(layout)  # the pattern on the problem's sphere, not the file's size
            return SubProblem(_types_label(pat.types), Model9SinglePattern(types=pat.types, size=problem.size), "9",
                              -math.inf)
        if problem.model == "9":
            pat = FacePattern.of_layout(layout)
            return SubProblem("faces " + " ".join(_FACE_NAMES[c] for c in pat.points),
                              FacePattern(points=pat.points, size=problem.size), "9", -math.inf)
        return SubProblem("sphere", problem.sphere_param(), problem.compiled_model, -math.inf)

    def notes(self, problem) -> list[str]:
        out = []
        if problem.model == "9" and problem.units == "single":
            done, total = problem.pattern_counts()
            out.append(
                "model 9 is exact only with every squared-rate coefficient zero: each single sensor is a face "
                "type (r = +-a e_k, u in the orthogonal coordinate plane) or a ring type (r on the great circle "
                "orthogonal to e_k, u = e_k); the type-count patterns up to the octahedral group were searched "
                f"most balanced first: {done} of {total}"
                + (" (all: exact)" if done == total else " (not all: a value above the bound is the best found, "
                   "not a proof)")
            )
        if problem.model == "9" and problem.units == "dual":
            out.append(
                "model 9 is exact only with every squared-rate coefficient zero; for dual units this puts "
                "each unit at a face point +-a e_k with both axes in the orthogonal coordinate plane; all "
                "face-point multisets up to the octahedral group were searched by branch and bound "
                "(exact angle-independent 6-column floors)"
            )
        return out

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        u, v = np.mgrid[0: 2 * np.pi: 40j, 0: np.pi: 20j]
        grid = self.size * np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
        return MountDrawing(lines=_grid_lines(grid), points=_no_points(), extent=self.size, view="sphere",
                            dims=(self.size,), normalisation=f"a = {_mm(self.size)}: the sphere radius")

    def residual(self, positions):
        return np.abs(np.linalg.norm(np.asarray(positions, dtype=float), axis=1) - self.size)

    def normals(self, positions):
        p = np.asarray(positions, dtype=float)
        return p / np.linalg.norm(p, axis=1, keepdims=True)


@dataclass(frozen=True)
class SymmetricSphere(Sphere):
    """The sphere with ``symmetry: group``: layouts that are unions of orbits of seed units.

    Pieces: every orbit combination holding N sensors (:mod:`.orbits`), most free parameters first;
    under model 9 only the orbit types whose members keep it exact.
    """

    linear_cost: ClassVar[bool] = False  # orbit combinations: many pieces, not the mapped build

    group: str = "C1"

    @classmethod
    def examples(cls):
        a = {"size": 0.035, "mount": "sphere"}
        return (
            {**a, "n": 12, "units": "dual", "axes": "tangent", "model": "9", "symmetry": "Oh"},
            {**a, "n": 12, "units": "single", "axes": "tangent", "model": "6", "symmetry": "T", "max_pieces": 3},
            {**a, "n": 12, "units": "triaxial", "axes": "free", "model": "6", "symmetry": "T", "max_pieces": 3},
        )

    def _types(self, problem):
        from .orbits import orbit_types

        return orbit_types(self.group, problem.units, problem.axes)

    def allowed_types(self, problem) -> set[int]:
        """Orbit types usable for this problem (model 9: those whose members keep it exact)."""
        from ..model import evaluate_model
        from .orbits import SymmetricParameterisation

        types = self._types(problem)
        if problem.model != "9":
            return set(range(len(types)))
        # a type is kept when its members are model-9 exact at random parameters: the squared-rate
        # coefficients are algebraic in the parameters, so vanishing at random points means vanishing
        # on the whole (irreducible) family with probability 1
        rng = np.random.default_rng(12345)
        keep = set()
        for i, t in enumerate(types):
            par = SymmetricParameterisation(problem.unit_size * t.size, problem.size, problem.units, problem.axes,
                                            self.group, (i,))
            if all(evaluate_model(par.layout(par.random(rng)), "9").valid for _ in range(3)):
                keep.add(i)
        return keep

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        """Every orbit combination holding n sensors (model 9: only orbit types that keep it exact)."""
        from .orbits import SymmetricParameterisation, orbit_combinations

        types = self._types(problem)
        allowed = self.allowed_types(problem)
        floor = problem._bound_traces()
        out = []
        for combo in orbit_combinations(self.group, problem.units, problem.axes, problem.n):
            if not set(combo) <= allowed:
                continue
            par = SymmetricParameterisation(problem.n, problem.size, problem.units, problem.axes, self.group, combo)
            label = f"{self.group} orbits " + " + ".join(f"{types[i].size}[type {i}]" for i in combo)
            out.append(SubProblem(label, par, problem.compiled_model, floor))
        return tuple(out)

    def check_symmetry(self, problem) -> None:
        from .symmetry import point_group

        try:
            point_group(self.group)
        except ValueError as exc:
            raise MountError(str(exc), key="symmetry") from None
        if problem.model == "9" and problem.units == "triaxial":
            return  # the model check rejects it with its own reason
        if not self.pieces(problem):
            sizes = {self._types(problem)[i].size for i in self.allowed_types(problem)}
            n_max = max(48, 2 * problem.n)
            k = problem.unit_size
            reach = {0}
            for _ in range(n_max):
                reach |= {r + z for r in reach for z in sizes if r + z <= n_max // k}
            counts = sorted(k * r for r in reach if r > 0)
            listed = ", ".join(map(str, counts)) if counts else "none"
            exact = " that model 9 keeps exact" if problem.model == "9" else ""
            raise MountError(
                f"n = {problem.n} is not a sum of orbit sizes x unit size for {problem.units} units with "
                f"{problem.axes} axes under {self.group}{exact}; possible n up to {n_max}: {listed}", key="n")

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        """The first searched orbit combination the layout is (sensors ordered orbit by orbit)."""
        for piece in problem.subproblems():
            try:
                piece.param.from_layout(layout)
            except ValueError:
                continue
            return piece
        raise ValueError(f"the layout is not a union of orbits of any searched {self.group} orbit combination "
                         "(sensors ordered orbit by orbit, image by image, as the optimiser writes them)")

    def notes(self, problem) -> list[str]:
        done, total = problem.pattern_counts()
        return [f"symmetry {self.group}: the layout is a union of orbits of seed units; each orbit type's seed "
                "is restricted to the fixed set of its stabiliser; orbit combinations holding n sensors searched "
                f"(most free parameters first): {done} of {total}"]


# -- the cube -----------------------------------------------------------------------------------------
def _cube_label(faces: tuple[int, ...]) -> str:
    if list(faces) == sorted(faces):
        counts = [faces.count(f) for f in range(6)]
        return "cube faces " + " ".join(f"{FACE_NAMES[f]}:{c}" for f, c in enumerate(counts) if c)
    return "cube faces " + " ".join(FACE_NAMES[f] for f in faces)


@dataclass(frozen=True)
class Cube(Mount):
    """The faces of the cube |x|_inf = a (``size`` = half-side a [m]); edges and corners included.

    Pieces: one per face-count pattern up to the cube's 48 symmetries, most balanced first (at most
    ``max_per_face`` units per face); in-face coordinates p in [-1, 1]^2 are box bounds (edges, corners).
    """

    size: float
    name: ClassVar[str] = "cube"
    keys: ClassVar[tuple[str, ...]] = ("max_per_face",)
    phrase: ClassVar[str] = "the cube of half-side a"
    bound_meaning: ClassVar[str] = "in-face coordinates at +-1: units on the cube's edges and corners"

    @classmethod
    def examples(cls):
        a = {"size": 0.02, "mount": "cube"}
        return (
            {**a, "n": 6, "units": "single", "axes": "free", "model": "6", "max_pieces": 3},
            {**a, "n": 8, "units": "dual", "axes": "tangent", "model": "6", "max_pieces": 2},
            {**a, "n": 12, "units": "triaxial", "axes": "aligned", "model": "12", "max_pieces": 2},
            {**a, "n": 6, "units": "single", "axes": "tangent", "model": "6", "max_per_face": 1},
        )

    @property
    def radius(self) -> float:
        return math.sqrt(3.0) * self.size

    def check_max_per_face(self, problem) -> None:
        m = problem.max_per_face
        if m < 1 or 6 * m < problem.n_units:
            raise MountError(f"max_per_face = {m} leaves room for at most {6 * max(m, 0)} units on the six faces, "
                             f"the problem has {problem.n_units}", key="max_per_face")

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        floor = problem._bound_traces()
        out = []
        for counts in cube_face_patterns(problem.n_units, max_per_face=problem.max_per_face):
            faces = faces_of_counts(counts)
            par = CubeParameterisation(problem.n, problem.size, problem.units, problem.axes, faces)
            out.append(SubProblem(_cube_label(faces), par, problem.compiled_model, floor))
        return tuple(out)

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        """The face of each unit is its largest coordinate (any face of an edge or corner point reaches it)."""
        faces = []
        for x in layout.positions[:: problem.unit_size] / problem.size:
            k = int(np.argmax(np.abs(x)))
            faces.append(2 * k + (0 if x[k] > 0 else 1))
        par = CubeParameterisation(problem.n, problem.size, problem.units, problem.axes, tuple(faces))
        return SubProblem(_cube_label(par.faces), par, problem.compiled_model, -math.inf)

    def notes(self, problem) -> list[str]:
        done, total = problem.pattern_counts()
        return ["cube: each unit's face is a discrete choice; face-count patterns up to the cube's 48 symmetries "
                f"were enumerated and searched most balanced first: {done} of {total}"
                + (" (all)" if done == total else "") + "; in-face positions in [-1, 1]^2 (edges and corners "
                "included), bound with the corner radius sqrt(3) a"]

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        lines = []
        for s1 in (-1, 1):
            for s2 in (-1, 1):
                for k in range(3):
                    pts = np.zeros((2, 3))
                    i, j = [x for x in range(3) if x != k]
                    pts[:, k], pts[:, i], pts[:, j] = (-1, 1), s1, s2
                    lines.append(self.size * pts)
        a = self.size
        return MountDrawing(lines=tuple(lines), points=_no_points(), extent=a, view="box", dims=(a, a, a),
                            normalisation=f"a = {_mm(a)}: the cube half-side (bounding radius sqrt(3) a = "
                                          f"{_mm(self.radius)})")

    def residual(self, positions):
        return np.abs(np.max(np.abs(np.asarray(positions, dtype=float)), axis=1) - self.size)

    def normals(self, positions):
        p = np.asarray(positions, dtype=float)
        k = np.argmax(np.abs(p), axis=1)
        out = np.zeros_like(p)
        out[np.arange(len(p)), k] = np.sign(p[np.arange(len(p)), k])
        return out


# -- the board ----------------------------------------------------------------------------------------
def plane_resolution_note(units: str, axes: str) -> str:
    """Which unknowns a planar array (z = 0) resolves under each model, from ranks of a generic layout."""
    from ..model import MODELS, evaluate_model

    n = 12 * UNIT_SIZES[units]
    par = PlaneParameterisation(n, 1.0, 0.7, units, axes)
    lay = par.layout(par.random(np.random.default_rng(7)))
    parts = []
    for m in ("6", "9", "12"):
        rep = evaluate_model(lay, m)
        names = MODELS[m].unknowns
        bad = [u for u, ok in zip(names, rep.identifiable, strict=True) if not ok]
        parts.append(f"model {m}: rank {rep.rank} of {len(names)}"
                     + (f", not identifiable: {', '.join(bad)}" if bad else ", all identifiable"))
    return (f"generic {units} units with {axes} axes (z = 0 for every r): " + "; ".join(parts)
            + " (with r_z = 0 the w_y w_z column u_z r_y equals the alpha_x column (r x u)_x = r_y u_z, and "
            "the w_x w_z column u_z r_x equals minus the alpha_y column; in-plane axes, u_z = 0, leave f_z and "
            "alpha_x, alpha_y unobserved)")


@functools.lru_cache(maxsize=64)
def _pieces_of(board: Board, levels: tuple, size: float, n_units: int, units: str, axes: str, objective: tuple,
               invariant: bool) -> Pieces:
    return board_pieces(board, levels, size, n_units, units, axes, objective, invariant=invariant)


@functools.lru_cache(maxsize=64)
def _bounds_of(board: Board, levels: tuple, size: float, n: int, units: str, axes: str) -> dict:
    return board_bounds(board, levels, size, n, units, axes)


def _fmt_bounds(b: dict) -> str:
    return ", ".join(f"{k} >= {v:.6g}" for k, v in b.items() if k in ("p_gdop", "w_gdop", "gdop"))


class _Boarded:
    """What the plane with ``board:`` and the two-board stack share: levels, pieces over (level, axis class),
    the board's rows, bounds, notes, drawing and geometry (:mod:`.board`)."""

    size: float
    board: Board | None
    geometry_bound_kind: ClassVar[str] = "board bound (moment-arm relaxation over the outline)"

    # -- the board as resolved -----------------------------------------------------------------
    def features(self) -> Board | None:
        return self.board

    def board_levels(self) -> tuple:
        return self.features().levels(self.stack_spacing())

    def stack_spacing(self) -> float | None:
        return None

    def _invariant(self, problem) -> bool:
        return set(problem.objective_terms) <= set(INDEX_TERMS) and not problem.constraints

    def _pieces(self, problem) -> Pieces:
        return _pieces_of(self.features(), self.board_levels(), self.size, problem.n_units, problem.units,
                          problem.axes, problem.objective, self._invariant(problem))

    # -- checks ------------------------------------------------------------------------------------
    def check_board(self, problem) -> None:
        brd = self.features()
        k = problem.unit_size
        x0, x1, y0, y1 = brd.centre_box()
        if not (x0 < x1 and y0 < y1):
            raise MountError(f"a part of footprint {brd.footprint[0]:g} x {brd.footprint[1]:g} m does not fit the "
                             "outline", key="board.footprint")
        if brd.part_axes is not None:
            for i, a in enumerate(brd.part_axes):
                if len(a) != k:
                    raise MountError(f"a {problem.units} part has {k} axes, part_axes[{i}] has {len(a)}",
                                     key=f"board.part_axes[{i}]")
            classes = [c for lv in self.board_levels() for c in brd.classes(lv, problem.units)]
            if problem.axes == "tangent" and any(abs(u[2]) > 1e-12 for c in classes for u in c.axes):
                raise MountError("tangent axes need every part axis in the board plane in every orientation "
                                 "(a part axis has a z component); use axes: free", key="axes")
            if problem.axes == "aligned" and not all(
                    np.allclose(np.sort(np.abs(np.asarray(c.axes)), axis=0)[::-1].sum(axis=0), 1.0)
                    and np.allclose(np.abs(np.asarray(c.axes)) @ np.abs(np.asarray(c.axes)).T, np.eye(3))
                    for c in classes):
                raise MountError("aligned axes need the part's axes along the board's axes in every orientation "
                                 "(turns in 90-degree steps of a body-aligned triad); use axes: free", key="axes")
        if brd.footprint is not None:
            w, ell = brd.footprint
            cap = len(self.board_levels()) * brd.outline.area
            if problem.n_units * w * ell > cap * (1 + 1e-12):
                raise MountError(f"{problem.n_units} footprints of {w:g} x {ell:g} m cover "
                                 f"{problem.n_units * w * ell:.4g} m^2, more than the {len(self.board_levels())} "
                                 f"face(s) of the outline ({cap:.4g} m^2)", key="board.footprint")
        try:
            pcs = self._pieces(problem)
        except ValueError as exc:
            raise MountError(str(exc), key="board") from None
        if not pcs.patterns:
            raise MountError("no pattern of " + ("parts, orientations and faces" if brd.part_axes is not None else
                                                 "faces") + " observes every unknown: " + self._unobserved(problem),
                             key="board.part_axes" if brd.part_axes is not None else "axes")

    def _unobserved(self, problem) -> str:
        brd = self.features()
        if brd.part_axes is None:
            return "in-plane (tangent) axes on a flat board never observe f_z, alpha_x, alpha_y (use axes: free)"
        classes = [c for lv in self.board_levels() for c in brd.classes(lv, problem.units)]
        u = np.array([v for c in classes for v in c.axes])
        what = (("f_x (no axis with an x component)", 0), ("f_y (no axis with a y component)", 1),
                ("f_z and alpha_x, alpha_y (no axis with a z component)", 2))
        lost = [n for n, j in what if np.all(np.abs(u[:, j]) < 1e-12)]
        return "; ".join(lost) or "too few units for the axis classes (every pattern leaves A or D singular)"

    def separation_infeasible(self, d, n_units):
        """Discs of radius d/2 around same-level units are disjoint inside the hull grown by d/2 (Steiner):
        at most (A + P d/2 + pi d^2/4) / (pi d^2/4) per level."""
        brd = self.features()
        if brd is None or n_units < 2:
            return super().separation_infeasible(d, n_units)  # type: ignore[misc]
        hull = brd.outline.convex_hull()
        per = math.floor((hull.area + hull.perimeter * d / 2 + math.pi * d * d / 4) / (math.pi * d * d / 4) + 1e-12)
        levels = len(self.board_levels())
        if n_units > levels * per:
            return (f"disc packing bound: discs of radius d/2 = {d / 2:g} m around the units of one face are disjoint "
                    f"inside the outline's hull grown by d/2, so at most {per} units fit per face, {levels * per} on "
                    f"{levels} face(s), not {n_units}")
        return None

    # -- pieces --------------------------------------------------------------------------------------
    def board_pieces(self, problem) -> tuple[SubProblem, ...]:
        pcs = self._pieces(problem)
        brd, levels = self.features(), self.board_levels()
        out = []
        for pattern, floor in zip(pcs.patterns, pcs.floors, strict=True):
            unit_slots = [i for i, c in enumerate(pattern) for _ in range(c)]
            par = piece_parameterisation(brd, levels, pcs.slots, unit_slots, problem.n, self.size, problem.units,
                                         problem.axes)
            out.append(SubProblem(pattern_label(pattern, pcs.slots, levels), par, problem.compiled_model, floor))
        return tuple(out)

    def board_piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        pcs = self._pieces(problem)
        brd, levels = self.features(), self.board_levels()
        if layout.n != problem.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the problem {problem.n}")
        unit_slots, axes = units_of_layout(brd, levels, pcs.slots, layout.replace(size=self.size), problem.units)
        par = piece_parameterisation(brd, levels, pcs.slots, unit_slots, problem.n, self.size, problem.units,
                                     problem.axes, unit_axes=axes)
        if list(unit_slots) == sorted(unit_slots):
            counts = [unit_slots.count(i) for i in range(len(pcs.slots))]
            label = pattern_label(counts, pcs.slots, levels)
        else:
            label = "board " + " ".join(pcs.slots[i].label(levels) for i in unit_slots)
        return SubProblem(label, par, problem.compiled_model, -math.inf)

    # -- facts ---------------------------------------------------------------------------------------
    def board_radius(self) -> float:
        v = self.features().outline.array
        return float(max(math.sqrt(float(np.max(np.sum(v * v, axis=1))) + lv.z ** 2) for lv in self.board_levels()))

    def board_bounds(self, problem) -> dict[str, float]:
        return dict(_bounds_of(self.features(), self.board_levels(), self.size, problem.n, problem.units,
                               problem.axes))

    def constraint_rows(self, problem):
        if self.features() is None:
            return None
        rows = BoardRows.of(self.features(), self.board_levels(), self.size, problem.unit_size)
        return rows if rows.has_rows else None

    def board_notes(self, problem) -> list[str]:
        brd, levels = self.features(), self.board_levels()
        pcs = self._pieces(problem)
        done = min(problem.max_pieces, len(pcs.patterns))
        out = []
        lv = ", ".join(f"{x.name} z = {x.z * 1e3:g} mm" for x in levels)
        if brd.part_axes is not None:
            n_cls = len(pcs.slots)
            what = (f"parts {', '.join(str([list(map(float, u)) for u in a]) for a in brd.part_axes)} (part frame) "
                    f"turned by {', '.join(f'{o:g}' for o in brd.orientations)} deg; {n_cls} (level, axis class) slots")
        else:
            what = f"continuous {problem.axes} axes; {len(pcs.slots)} level(s)"
        sym = f" up to the mount's symmetry group of order {pcs.group_order}" if pcs.group_order > 1 else ""
        rest = pcs.floors[done] if done < len(pcs.floors) else None
        single = len(problem.objective) == 1 and problem.objective[0][1] == 1.0
        shown = (lambda t: math.sqrt(t)) if single else (lambda t: t)
        out.append(
            f"board levels: {lv}; {what}; {pcs.total} count patterns{sym}, {pcs.dropped} unobservable (infinite "
            f"floor) dropped, searched {done} of {len(pcs.patterns)} in order of their exact floors"
            + (f" (the unsearched start at floor {problem.objective_name} >= {shown(rest):.6g}: a best value below it "
               "proves them worse)" if rest is not None else " (all)"))
        hx, hy = brd.half_extents()
        if brd.footprint is not None or brd.keep_outs or brd.outline_kind == "polygon":
            fp = (f"footprints {brd.footprint[0] * 1e3:g} x {brd.footprint[1] * 1e3:g} mm taken as "
                  f"{2 * hx * 1e3:g} x {2 * hy * 1e3:g} mm (covers every allowed orientation), " if brd.footprint
                  else "")
            pockets = brd.outline_kind == "polygon" and not brd.outline.is_convex
            out.append(f"board rows: {fp}exact signed distances to the keep-outs grown by the footprint (Minkowski "
                       "sum; non-convex shapes split into convex parts"
                       f"{', the outline into its hull and pockets' if pockets else ''}), "
                       f"clearance {max(brd.clearance, MIN_CLEARANCE * self.size) * 1e3:g} mm "
                       f"(at least {MIN_CLEARANCE:g} a)")
        return out

    def bound_note(self, problem) -> str:
        rho = self.radius / self.size  # type: ignore[attr-defined]
        sphere = {k: t.bound(problem.n, rho, problem.units) for k, t in TERMS.items() if t.bound is not None}
        board = self.board_bounds(problem)
        return (f"bound: the board's own (in-plane vs out-of-plane moment arms over the outline, layout_opt.geometry."
                f"board): {_fmt_bounds(board)}; the sphere-type bound with the bounding radius R = "
                f"{self.radius * 1e3:.6g} mm: {_fmt_bounds(sphere)}; the result's bound is the larger of the two, "  # type: ignore[attr-defined]
                "so a gap to it is the optimiser's (or the discrete choices'), not the flat geometry's")

    def board_drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        """The board view's data: one :class:`BoardFace` per level (each seen from outside: a top face from
        above, a bottom face from below, mirrored so that y points down), its keep-outs and, with ``layout``,
        each part's footprint turned by its orientation (:func:`~.board.top_view`); the 3-D lines of the
        outline and keep-outs for the 3-D view."""
        brd, levels = self.features(), self.board_levels()
        r = self.board_radius()
        lines = []
        for lv in levels:
            lines.append(np.column_stack([brd.outline.polyline(), np.full(len(brd.outline.polyline()), lv.z)]))
            for ko in brd.keep_outs:
                if lv.face in ko.faces:
                    q = ko.polyline()
                    nq = np.linalg.norm(q, axis=1)
                    rmax = math.sqrt(max(r * r - lv.z ** 2, 0.0))
                    q = q * np.minimum(1.0, rmax / np.where(nq > 0, nq, 1.0))[:, None]  # drawn inside the radius
                    lines.append(np.column_stack([q, np.full(len(q), lv.z)]))
        view = None
        if layout is not None:
            k = UNIT_SIZES[units] if units is not None else _unit_size_of(brd, layout)
            units = {1: "single", 2: "dual", 3: "triaxial"}[k]
            view = top_view(brd, levels, board_slots(brd, levels, units), layout, units)
        x0, x1, y0, y1 = brd.outline.bbox()
        ext = max(abs(x0), abs(x1), abs(y0), abs(y1), max(abs(lv.z) for lv in levels))
        return MountDrawing(lines=tuple(lines), points=_no_points(), extent=ext, view="board",
                            faces=self.board_faces(view),
                            board=view.sketch if view is not None else sketch(brd, levels), top_view=view)

    def board_faces(self, view=None) -> tuple[BoardFace, ...]:
        """Every level as a :class:`BoardFace` (with the chips of ``view``, a :class:`~.board.TopView`)."""
        brd, levels = self.features(), self.board_levels()
        stacked = self.stack_spacing() is not None
        out = []
        for lv in levels:
            below = lv.flip
            e1, e2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, -1.0 if below else 1.0, 0.0])
            face = BoardFace(name="", origin=np.array([0.0, 0.0, lv.z]), e1=e1, e2=e2, outline=np.zeros((0, 2)))
            mirror = np.array([1.0, -1.0 if below else 1.0])  # board (x, y) -> face (e1, e2)
            feats = []
            for j, ko in enumerate(brd.keep_outs):
                if lv.face not in ko.faces:
                    continue
                circle = None
                if ko.kind == "circle":
                    cx, cy = np.asarray(ko.center, dtype=float) * mirror
                    circle = (float(cx), float(cy), float(ko.radius))
                label = (ko.label or f"keep_out[{j}]").removesuffix(f" ({ko.kind})")  # the shape is drawn
                feats.append(BoardFeature("keep_out", ko.polyline()[:-1] * mirror, label, shape=ko.kind,
                                          circle=circle))
            chips = []
            if view is not None:
                for c in view.chips:
                    if c["level"] != lv.name:
                        continue
                    k = len(c["sensors"])  # unit u holds sensors k (u - 1) ... k u - 1
                    fp = np.asarray(c["footprint"], dtype=float)[:-1] * mirror if brd.footprint else np.zeros((0, 2))
                    chips.append(BoardChip(sensors=tuple(range(k * (c["unit"] - 1), k * c["unit"])),
                                           centre=np.asarray(c["centre"], dtype=float) * mirror, outline=fp,
                                           part=c["part"], orientation_deg=float(c["orientation_deg"])))
            which = (("lower", "upper")[lv.board] + " board, ") if stacked else ""
            seen = "seen from below (mirrored: y points down)" if below else "seen from above"
            name = f"{which}{lv.face} face (z = {lv.z * 1e3:+.4g} mm), {seen}"
            out.append(dataclasses.replace(face, name=name, outline=brd.outline.array * mirror, features=tuple(feats),
                                           footprint=brd.footprint, chips=tuple(chips), board=lv.board))
        return tuple(out)

    def board_residual(self, positions):
        p = np.asarray(positions, dtype=float)
        brd = self.features()
        dz = np.min(np.abs(p[:, 2:3] - np.array([lv.z for lv in self.board_levels()])[None]), axis=1)
        out = np.maximum(brd.outline.signed_distance(p[:, :2]), 0.0)
        return dz + out


@dataclass(frozen=True)
class Plane(_Boarded, Mount):
    """The board |x| <= a, |y| <= b, z = 0 (``size`` = a [m], ``half_width`` = b [m]), or with ``board`` its
    features (:class:`~.board.Board`: outline, keep-outs, faces, parts with discrete orientations, footprints).

    One piece without ``board`` (the board coordinates p in [-1, 1]^2 are box bounds: the board's edges and
    corners); with it one piece per (level, axis class) count pattern (:func:`~.board.board_pieces`).
    """

    size: float
    half_width: float | None = None
    board: Board | None = None
    name: ClassVar[str] = "plane"
    keys: ClassVar[tuple[str, ...]] = ("half_width", "board")
    phrase: ClassVar[str] = "the board of half-length a"
    bound_meaning: ClassVar[str] = "board coordinates at their box bounds: units on the board's edges"

    @classmethod
    def from_fields(cls, size, *, half_width=None, height=None, sites=None, symmetry=None, board=None,
                    spacing=None) -> Mount:
        return cls(size=size, half_width=half_width, board=board)

    @classmethod
    def examples(cls):
        a = {"size": 0.04, "half_width": 0.025, "mount": "plane"}
        e = [tuple(map(float, v)) for v in np.eye(3)]
        holes = (KeepOut("circle", center=(0.03, 0.015), radius=0.003, label="hole"),
                 KeepOut("rectangle", polygon=rectangle((-0.01, 0.0), (0.012, 0.008)), faces=("top",), label="conn"))
        ell = Polygon.of([(-0.04, -0.025), (0.04, -0.025), (0.04, 0.0), (0.0, 0.0), (0.0, 0.025), (-0.04, 0.025)])
        return (
            {**a, "n": 6, "units": "single", "axes": "free", "model": "6"},
            {**a, "n": 8, "units": "dual", "axes": "tangent", "model": "6"},
            {**a, "n": 12, "units": "triaxial", "axes": "aligned", "model": "6"},
            {**a, "n": 6, "units": "single", "axes": "free", "model": "6",
             "board": Board(keep_outs=holes, part_axes=((e[0],), (e[2],)), orientations=(0, 90, 180, 270),
                            footprint=(0.004, 0.004)), "max_pieces": 3},
            {"size": 0.04, "mount": "plane", "n": 12, "units": "triaxial", "axes": "aligned", "model": "12",
             "board": Board(outline=ell, outline_kind="polygon", faces=("top", "bottom"), thickness=0.0016,
                            part_axes=(tuple(e),), orientations=(0, 90), footprint=(0.003, 0.003)),
             "max_pieces": 2},
            {**a, "n": 8, "units": "dual", "axes": "free", "model": "6",
             "board": Board(faces=("top", "bottom"), thickness=0.002, keep_outs=holes[:1]), "max_pieces": 2},
        )

    def features(self) -> Board | None:
        if self.board is None:
            return None
        if self.board.outline is not None:
            return self.board
        b = self.half_width or 0.0
        return self.board.with_outline(rectangle((0.0, 0.0), (2 * self.size, 2 * max(b, 1e-300))), "rectangle")

    def check_fields(self, problem) -> None:
        if self.board is not None and self.board.outline is not None:
            if self.half_width is not None:
                raise MountError("half_width is not used with board.outline (the outline gives the board's extent)",
                                 key="half_width")
        elif not (self.half_width and self.half_width > 0):
            raise MountError("a plane board needs half_width: b [m] > 0 (|y| <= b)", key="half_width")
        if self.board is not None:
            self.check_board(problem)

    @property
    def radius(self) -> float:
        if self.board is None:
            return math.hypot(self.size, self.half_width)
        return self.board_radius()

    @classmethod
    def packing(cls, d, n_units, *, size, radius, half_width=None):
        if half_width is None:
            return ball_packing(d, n_units, radius)
        return disc_packing(d, n_units, size, half_width)

    def separation_infeasible(self, d, n_units):
        if self.board is not None:
            return _Boarded.separation_infeasible(self, d, n_units)
        return self.packing(d, n_units, size=self.size, radius=self.radius, half_width=self.half_width)

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        if self.board is not None:
            return self.board_pieces(problem)
        par = PlaneParameterisation(problem.n, self.size, self.half_width, problem.units, problem.axes)
        return (SubProblem("plane", par, problem.compiled_model, -math.inf),)

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        if self.board is not None:
            return self.board_piece_of_layout(problem, layout)
        return problem.subproblems()[0]

    def geometry_bounds(self, problem) -> dict[str, float]:
        if self.board is None:  # the plain board: the same bound on the rectangle, z = 0, continuous axes
            if problem.model in ("9", "11"):
                return {}
            return dict(_bounds_of(self._plain(), self._plain().levels(None), self.size, problem.n, problem.units,
                                   problem.axes))
        return self.board_bounds(problem)

    def _plain(self) -> Board:
        return Board(outline=rectangle((0.0, 0.0), (2 * self.size, 2 * self.half_width)))

    def notes(self, problem) -> list[str]:
        out = ["plane board: " + plane_resolution_note(problem.units, problem.axes)]
        if self.board is not None:
            out += self.board_notes(problem)
            out.append(self.bound_note(problem))
        elif self.half_width:
            rho = self.radius / self.size
            sphere = {k: t.bound(problem.n, rho, problem.units) for k, t in TERMS.items() if t.bound is not None}
            out.append(f"bound: the board's own (in-plane vs out-of-plane moment arms, layout_opt.geometry.board): "
                       f"{_fmt_bounds(self.geometry_bounds(problem))}; the sphere-type bound with the bounding radius "
                       f"R = {self.radius * 1e3:.6g} mm: {_fmt_bounds(sphere)}; the result's bound is the larger of "
                       "the two")
        return out

    def to_dict(self) -> dict:
        out = {"size": self.size, "half_width": self.half_width}
        if self.board is not None:
            out["board"] = self.features().to_dict()
            if self.half_width is None:
                del out["half_width"]
        return out

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        if self.board is not None:  # every face of the board from outside, with the layout's parts
            return dataclasses.replace(self.board_drawing(layout, units), normalisation=(
                f"a = {_mm(self.size)}: the board half-length (bounding radius {_mm(self.radius)})"))
        a, b = self.size, self.half_width
        rect = np.array([[-a, -b, 0], [a, -b, 0], [a, b, 0], [-a, b, 0], [-a, -b, 0]], dtype=float)
        face = BoardFace(name="board z = 0, seen from +z", origin=np.zeros(3), e1=np.array([1.0, 0.0, 0.0]),
                         e2=np.array([0.0, 1.0, 0.0]), outline=rect[:4, :2].copy())
        return MountDrawing(lines=(rect,), points=_no_points(), extent=max(a, b), view="board", faces=(face,),
                            normalisation=f"a = {_mm(a)}: the board half-length (|y| <= b = {_mm(b)}; bounding "
                                          f"radius {_mm(self.radius)})")

    def residual(self, positions):
        if self.board is not None:
            return self.board_residual(positions)
        p = np.asarray(positions, dtype=float)
        out = np.maximum(np.abs(p[:, 0]) - self.size, 0.0)
        return np.abs(p[:, 2]) + out + np.maximum(np.abs(p[:, 1]) - self.half_width, 0.0)

    def normals(self, positions):
        return np.tile([0.0, 0.0, 1.0], (len(positions), 1))


# -- the two-board stack -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Stack(_Boarded, Mount):
    """Two identical parallel boards, mid-planes at z = -s/2 and +s/2 (``spacing`` s [m]), each with the features
    of ``board`` (its ``outline`` required). Pieces: the (board, face, axis class) count patterns
    (:func:`~.board.board_pieces`), up to the mirror z -> -z where it is a symmetry."""

    size: float
    spacing: float | None = None
    board: Board | None = None
    name: ClassVar[str] = "stack"
    keys: ClassVar[tuple[str, ...]] = ("spacing", "board")
    phrase: ClassVar[str] = "two stacked boards, a"
    bound_meaning: ClassVar[str] = "board coordinates at their box bounds: units on the boards' edges"

    @classmethod
    def from_fields(cls, size, *, half_width=None, height=None, sites=None, symmetry=None, board=None,
                    spacing=None) -> Mount:
        return cls(size=size, spacing=spacing, board=board)

    @classmethod
    def examples(cls):
        e = [tuple(map(float, v)) for v in np.eye(3)]
        rect = Board(outline=rectangle((0.0, 0.0), (0.06, 0.04)), outline_kind="rectangle")
        hexa = Polygon.of([(0.03 * math.cos(t), 0.03 * math.sin(t)) for t in np.linspace(0, 2 * math.pi, 7)[:-1]])
        return (
            {"size": 0.03, "mount": "stack", "spacing": 0.02, "n": 12, "units": "triaxial", "axes": "aligned",
             "model": "12", "board": rect},
            {"size": 0.03, "mount": "stack", "spacing": 0.015, "n": 6, "units": "single", "axes": "free", "model": "6",
             "board": Board(outline=hexa, outline_kind="polygon", keep_outs=(KeepOut("circle", center=(0.0, 0.0),
                                                                                      radius=0.004),)),
             "max_pieces": 2},
            {"size": 0.03, "mount": "stack", "spacing": 0.02, "n": 8, "units": "dual", "axes": "free", "model": "6",
             "board": Board(outline=rectangle((0.0, 0.0), (0.06, 0.04)), part_axes=((e[0], e[2]),),
                            orientations=(0, 90), footprint=(0.004, 0.005)), "max_pieces": 2},
        )

    def stack_spacing(self) -> float | None:
        return self.spacing

    def check_fields(self, problem) -> None:
        if not (self.spacing and self.spacing > 0 and math.isfinite(self.spacing)):
            raise MountError("a stack needs spacing: s [m] > 0 (the distance between the boards' mid-planes)",
                             key="spacing")
        if self.board is None or self.board.outline is None:
            raise MountError("a stack needs board.outline (the outline of its two identical boards)",
                             key="board.outline")
        if self.spacing <= self.board.thickness:
            raise MountError(f"spacing {self.spacing:g} m must exceed the board thickness {self.board.thickness:g} m",
                             key="spacing")
        self.check_board(problem)

    @property
    def radius(self) -> float:
        return self.board_radius()

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        return self.board_pieces(problem)

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        return self.board_piece_of_layout(problem, layout)

    def geometry_bounds(self, problem) -> dict[str, float]:
        return self.board_bounds(problem)

    def notes(self, problem) -> list[str]:
        return [f"stack: two identical boards, mid-planes at z = -+{self.spacing / 2 * 1e3:g} mm"] + \
            self.board_notes(problem) + [self.bound_note(problem)]

    def to_dict(self) -> dict:
        return {"size": self.size, "spacing": self.spacing, "board": self.board.to_dict()}

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        s = self.spacing * 1e3
        return dataclasses.replace(self.board_drawing(layout, units), normalisation=(
            f"a = {_mm(self.size)}: the board half-length (two boards {s:g} mm apart; bounding "
            f"radius {_mm(self.radius)})"), caption=(
            f"two identical boards, mid-planes s = {s:g} mm apart (lower at z = {-s / 2:g} mm, upper at z = "
            f"{s / 2:g} mm), each drawn on its own"))

    def residual(self, positions):
        return self.board_residual(positions)

    def normals(self, positions):
        return np.tile([0.0, 0.0, 1.0], (len(positions), 1))


# -- the cylinder -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Cylinder(Mount):
    """The lateral surface x^2 + y^2 = R^2, |z| <= h / 2 (``size`` = R [m], ``height`` = h [m]).

    One piece; the axial coordinate t = 2 z / h in [-1, 1] is a box bound (the end rings).
    """

    size: float
    height: float | None = None
    name: ClassVar[str] = "cylinder"
    keys: ClassVar[tuple[str, ...]] = ("height",)
    phrase: ClassVar[str] = "the cylinder of radius a"
    bound_meaning: ClassVar[str] = "axial coordinate at +-1: units on the cylinder's end rings z = +-h/2"

    @classmethod
    def from_fields(cls, size, *, half_width=None, height=None, sites=None, symmetry=None, board=None,
                    spacing=None) -> Mount:
        return cls(size=size, height=height)

    @classmethod
    def examples(cls):
        a = {"size": 0.03, "height": 0.06, "mount": "cylinder"}
        return (
            {**a, "n": 6, "units": "single", "axes": "tangent", "model": "6"},
            {**a, "n": 12, "units": "dual", "axes": "free", "model": "12"},
            {**a, "n": 9, "units": "triaxial", "axes": "free", "model": "6"},
        )

    def check_fields(self, problem) -> None:
        if not (self.height and self.height > 0):
            raise MountError("a cylinder needs height: h [m] > 0", key="height")

    @property
    def radius(self) -> float:
        return math.hypot(self.size, 0.5 * self.height)

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        par = CylinderParameterisation(problem.n, self.size, self.height, problem.units, problem.axes)
        return (SubProblem("cylinder", par, problem.compiled_model, -math.inf),)

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        return problem.subproblems()[0]

    def notes(self, problem) -> list[str]:
        return ["cylinder: units on the lateral surface (end caps not used); bound with the corner radius "
                "sqrt(R^2 + h^2/4)"]

    def to_dict(self) -> dict:
        return {"size": self.size, "height": self.height}

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        u, z = np.mgrid[0: 2 * np.pi: 40j, -0.5: 0.5: 5j]
        grid = np.stack([self.size * np.cos(u), self.size * np.sin(u), self.height * z], axis=-1)
        return MountDrawing(lines=_grid_lines(grid), points=_no_points(), extent=max(self.size, self.height / 2),
                            view="cylinder", dims=(self.size, self.height),
                            normalisation=f"a = {_mm(self.size)}: the cylinder radius (height h = "
                                          f"{_mm(self.height)}; bounding radius {_mm(self.radius)})")

    def residual(self, positions):
        p = np.asarray(positions, dtype=float)
        return np.abs(np.hypot(p[:, 0], p[:, 1]) - self.size) + np.maximum(np.abs(p[:, 2]) - self.height / 2, 0.0)

    def normals(self, positions):
        p = np.asarray(positions, dtype=float)
        n = np.column_stack([p[:, 0], p[:, 1], np.zeros(len(p))])
        return n / np.linalg.norm(n, axis=1, keepdims=True)


# -- candidate sites ----------------------------------------------------------------------------------
def _example_sites() -> SiteSet:
    pts = [(sx * 0.03, sy * 0.02, sz * 0.015) for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]
    e = [tuple(map(float, v)) for v in np.eye(3)]
    return SiteSet(tuple(pts), tuple(tuple((v,) for v in e) for _ in pts))


def _is_permutation(m: np.ndarray, tol: float = 1e-6) -> bool:
    return bool(np.all((m < tol) | (m > 1 - tol)) and np.allclose(m @ m.T, np.eye(len(m)), atol=tol))


@dataclass(frozen=True)
class Sites(Mount):
    """M candidate sites, each with its allowed axis sets (``sites``: :class:`~.sites.SiteSet`).

    Discrete: no smooth pieces; every selection of distinct sites with one allowed axis set each is
    evaluated (:func:`~.sites.enumerate_sites`), so the best is the global optimum over the site list; past
    the enumeration limit a branch and bound with the convex relaxation as node bound searches the same
    selections (:func:`~.sites.optimal_sites`) and reports its proven lower bound and gap. A site list whose
    candidates together leave an unknown unobserved is an input error naming it.
    """

    size: float
    sites: SiteSet | None = None
    name: ClassVar[str] = "sites"
    keys: ClassVar[tuple[str, ...]] = ("sites",)
    phrase: ClassVar[str] = "candidate sites, a"
    exact_models: ClassVar[tuple[str, ...]] = ("9", "11")
    enumerated: ClassVar[bool] = True

    @classmethod
    def from_fields(cls, size, *, half_width=None, height=None, sites=None, symmetry=None, board=None,
                    spacing=None) -> Mount:
        return cls(size=size, sites=sites)

    @classmethod
    def examples(cls):
        return ({"size": 0.03, "mount": "sites", "n": 6, "units": "single", "axes": "free", "model": "6",
                 "sites": _example_sites()},)

    def check_fields(self, problem) -> None:
        if self.sites is None:
            raise MountError("mount: sites needs a sites: list of candidate points", key="sites")

    def check_capacity(self, problem) -> None:
        m = problem.n_units
        if m > self.sites.m:
            raise MountError(f"the site list has {self.sites.m} sites, it cannot hold {m} {problem.units} units "
                             f"(n = {problem.n})", key="sites")
        if any(len(a) != problem.unit_size for sets in self.sites.axes for a in sets):
            raise MountError(f"every allowed axis set of a site must hold {problem.unit_size} axes "
                             f"({problem.units} units)", key="sites")
        if problem.objective_terms - set(INDEX_TERMS) or problem.constraints or problem.isolable:
            raise MountError("mount: sites supports p_gdop, w_gdop and gdop objectives without index "
                             "constraints in this version", key="objective")
        # nothing observable: the information of every candidate together already misses an unknown
        why = unobservable(self.sites, problem.units, problem.size, problem.model, problem.objective,
                           keep_out=problem.keep_out)
        if why:
            raise MountError(why, key="sites")

    def separation_infeasible(self, d, n_units):
        return None  # pairs of sites closer than d are never selected together (exact)

    @property
    def radius(self) -> float:
        if self.sites is None:
            raise ValueError("mount: sites has no sites")
        return float(max(np.linalg.norm(p) for p in self.sites.points))

    def pieces(self, problem) -> tuple[SubProblem, ...]:
        return ()

    def piece_of_layout(self, problem, layout: Layout) -> SubProblem:
        raise ValueError("candidate sites have no smooth parameterisation: a layout on them is checked against "
                         "the exact enumeration (layout-opt verify), not by stationarity")

    def selection_of_layout(self, problem, layout: Layout, *, tol: float = 1e-9) -> tuple[int, ...]:
        """The candidate index (:meth:`~.sites.SiteSet.candidates`) of each unit of ``layout``: distinct
        sites, each unit's axes one of its site's allowed sets up to sign and order; ValueError otherwise."""
        site, pos, ax = self.sites.candidates()
        k = problem.unit_size
        if layout.n != problem.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the problem {problem.n}")
        scale = max(self.radius, self.size)
        out, used = [], set()
        for unit in range(problem.n_units):
            p = layout.positions[k * unit]
            u = layout.axes[k * unit: k * unit + k]
            if np.max(np.abs(layout.positions[k * unit: k * unit + k] - p)) > tol * scale:
                raise ValueError(f"the sensors of unit {unit + 1} do not share a point")
            at = [c for c in range(len(site)) if np.max(np.abs(pos[c] - p)) <= tol * scale]
            if not at:
                raise ValueError(f"unit {unit + 1} at {p} is not at a candidate site")
            s = int(site[at[0]])
            if s in used:
                raise ValueError(f"two units at site {s}")
            # the unit's axes are the set's up to sign and order: |cosines| form a permutation matrix
            match = [c for c in at if _is_permutation(np.abs(u @ ax[c].T))]
            if not match:
                raise ValueError(f"unit {unit + 1}'s axes at site {s} are not one of its allowed axis sets")
            used.add(s)
            out.append(match[0])
        return tuple(out)

    def notes(self, problem) -> list[str]:
        total = count_selections(self.sites, problem.n_units)
        if total <= MAX_SELECTIONS:
            return ["sites: every selection of distinct sites with one allowed axis set each was evaluated "
                    "(exact enumeration): the best is the global optimum over the site list"]
        return [f"sites: {total} selections (distinct sites, one allowed axis set each) exceed the exact-enumeration "
                f"limit {MAX_SELECTIONS}: branch and bound over them with the convex relaxation as node bound "
                "(layout_opt.relax.branch_and_bound_sites); the result states its proven lower bound and gap"]

    def to_dict(self) -> dict:
        return {"size": self.size,
                "sites": [{"point": list(p), "axes": [list(map(list, a)) for a in sets]}
                          for p, sets in zip(self.sites.points, self.sites.axes, strict=True)]}

    def drawing(self, layout: Layout | None = None, units: str | None = None) -> MountDrawing:
        pts = np.array(self.sites.points if self.sites is not None else (), dtype=float).reshape(-1, 3)
        extent = float(np.max(np.abs(pts))) if pts.size else self.size
        norm = f"a = {_mm(self.size)}: the problem's normalising length"
        if pts.size:
            norm += f" (bounding radius of the sites {_mm(self.radius)})"
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            half, centre = (hi - lo) / 2, (hi + lo) / 2
            tol = 1e-9 * max(extent, self.size)
            on_box = np.any(np.abs(np.abs(pts - centre) - half) <= tol, axis=1)
            if np.all(half > tol) and np.all(on_box):  # every site on the surface of its bounding box: a housing
                return MountDrawing(lines=(), points=pts, extent=extent, view="box", dims=tuple(map(float, half)),
                                    centre=tuple(map(float, centre)), normalisation=norm)
        return MountDrawing(lines=(), points=pts, extent=extent, normalisation=norm)

    def residual(self, positions):
        p = np.asarray(positions, dtype=float)
        s = np.array(self.sites.points, dtype=float)
        return np.min(np.linalg.norm(p[:, None, :] - s[None], axis=2), axis=1)


# -- the registry -----------------------------------------------------------------------------------
MOUNTS: dict[str, type[Mount]] = {cls.name: cls for cls in (Sphere, Cube, Plane, Cylinder, Sites, Stack)}
MOUNT_NAMES: tuple[str, ...] = tuple(MOUNTS)
MOUNT_KEYS: tuple[str, ...] = tuple(dict.fromkeys(k for cls in MOUNTS.values() for k in cls.keys))
# every mount class, variants included (the contract tests run over these)
MOUNT_CLASSES: tuple[type[Mount], ...] = (Sphere, SymmetricSphere, Cube, Plane, Cylinder, Sites, Stack)


def mount_class(name: str) -> type[Mount]:
    """The registered class of mount ``name``; :class:`~.base.MountError` (a ValueError) for an unknown name."""
    if name not in MOUNTS:
        raise MountError(f"unknown mount {name!r}; expected one of {', '.join(MOUNT_NAMES)}", key="mount")
    return MOUNTS[name]


def mount_from_fields(mount: str, size: float, *, half_width: float | None = None, height: float | None = None,
                      sites: SiteSet | None = None, symmetry: str | None = None, board: Board | None = None,
                      spacing: float | None = None) -> Mount:
    """The mount named ``mount`` with these parameters; ValueError for an unknown name."""
    return mount_class(mount).from_fields(size, half_width=half_width, height=height, sites=sites,
                                          symmetry=symmetry, board=board, spacing=spacing)


def mount_of(problem) -> Mount:
    """The mount of a problem (its ``mount``, ``size``, mount keys and ``symmetry``)."""
    return mount_from_fields(problem.mount, problem.size, half_width=problem.half_width, height=problem.height,
                             sites=problem.sites, symmetry=problem.symmetry, board=getattr(problem, "board", None),
                             spacing=getattr(problem, "spacing", None))
