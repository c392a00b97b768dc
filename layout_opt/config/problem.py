"""The problem YAML: schema, validation with file:key-path messages, and the DesignProblem it builds.

::

    name: paper-sphere-dual-12   # results go to results/<name>/ unless --out says otherwise
    description: ...             # optional free text
    n: 12                        # number of single-axis accelerometers (sensing axes)
    size: 0.035                  # a [m]
    mount: sphere                # sphere | cube | plane | cylinder | sites (see below)
    units: dual                  # single | dual | triaxial
    axes: tangent                # free | tangent | aligned
    model: "9"                   # "6" | "9" | "11" | "12" (an integer is accepted too)
    objective: gdop              # p_gdop | w_gdop | gdop | {weighted: {gdop: 1.0, w_gdop: 0.5}}
    constraints: []              # [{index: w_gdop, max: 0.9}]
    certify_tol: 1.0e-6          # optional: certified when best - bound <= this
    references: [layouts/x.yaml] # optional: layout files (relative to this file) evaluated as start points
    solver: {name: auto, starts: 20, seed: 0, workers: 1, options: {}}
                                 # name: auto (the default: nlopt:LD_LBFGS without constraint rows, ipopt
                                 # with them; layout_opt.optimize.solvers.auto_choice) or a solver's name,
                                 # used unchanged; options without a name are IPOPT's (auto -> ipopt)
    # mounts (issue 4): cube (size = half-side a), plane (half_width: b, board |x| <= a, |y| <= b, z = 0),
    # cylinder (size = radius R, height: h, lateral surface), sites (sites: [{point: [x, y, z], axes: [...]}]),
    # stack (spacing: s, two boards at z = -+s/2); plane and stack take a board: section (issue 12):
    board:                       # lengths in metres, the board's own coordinates
      outline: {polygon: [[x, y], ...]}             # or {rectangle: {center: [x, y], size: [w, l]}}
      keep_out: [{circle: {center: [x, y], radius: r}}, {rectangle: {...}, faces: [top]}, {polygon: [...]}]
      faces: [top]               # top | bottom | [top, bottom] (needs thickness)
      thickness: 0.0016
      part_axes: [[1, 0, 0]]     # the part's axes in its own frame (alternatives; sets for dual/triaxial)
      orientations: [0, 90, 180, 270]   # turns about the face normal [deg]
      footprint: [0.003, 0.003]  # w x l [m]; footprints may not overlap
      clearance: 0.0002          # gap between footprints and to keep-outs [m]
    symmetry: Oh                 # optional point group (sphere): union of orbits of seed units; also
                                 # "mirror:xy" or {mirror: xy|yz|zx}
    min_separation: 0.01         # optional [m] between units
    keep_out: [{direction: [0, 0, 1], angle_deg: 30}]   # optional cones no unit may enter
    max_per_face: 2              # optional (cube)
    max_pieces: 8                # discrete pieces searched (cube face patterns, model-9 type patterns, orbits)
    sensitivity: {...}           # optional: installation-error settings (`layout-opt sensitivity` and the
                                 # `sensitivity` objective term); validated here too
    crb: {omega: 1.0, sigma: 0.01, weights: {f: 1, alpha: 1, omega: 1}, directions: 64}
                                 # optional: settings of the crb_worst / crb_f_alpha_worst terms (config/crb.py)
    # objective terms (layout_opt.terms.TERMS): p_gdop, w_gdop, gdop, sensitivity (first-order installation-
    # error RMS [m/s^2]), rate_gdop (model 12),
    # worst_failure_gdop (worst effective GDOP after one sensor failure), crb_worst and crb_f_alpha_worst
    # (worst case over the directions of omega of the Cramer-Rao bound; need crb:); constraints also accept
    # {isolable: {min_angle_deg: 30, min_detectability: 0.0}} (every single fault isolable)

A weighted objective minimises sum_k weight_k * index_k^2 (see :mod:`layout_opt.symbolic`). Every
error is one :class:`~layout_opt.errors.InputError` line: file, key path, what was expected.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..errors import InputError, short_repr
from ..geometry.registry import MOUNT_KEYS, MOUNT_NAMES, MOUNTS
from ..geometry.units import UNIT_SIZES
from ..model.layout import MAX_LEVER_RATIO
from ..problem import DesignProblem, ProblemError
from ..terms import TERMS
from .common import (
    as_file_name,
    as_nonnegative,
    as_positive,
    as_size,
    as_vector3,
    read_yaml_mapping,
    validate_model,
    warn_unusual_size,
)
from .layout_file import as_model_name

__all__ = ["ProblemFile", "SolverSpec", "load_problem", "load_problem_file", "problem_from_mapping"]

Term = Literal[tuple(TERMS)]  # the term registry's vocabulary (layout_opt.terms)

MAX_COUNT = 1_000_000  # ceiling of the counts (n, starts, ...) a file may give; the commands' own limits are lower


class IsolableSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    min_angle_deg: Any = 30.0
    min_detectability: Any = 0.0

    @field_validator("min_angle_deg", mode="before")
    @classmethod
    def _angle(cls, v: Any) -> float:
        x = as_positive(v, "smallest angle between parity vectors [deg]")
        if x >= 90:
            raise ValueError(f"expected an angle below 90 degrees, got {short_repr(v)}")
        return x

    @field_validator("min_detectability", mode="before")
    @classmethod
    def _det(cls, v: Any) -> float:
        return as_nonnegative(v, "smallest parity-projector diagonal P_ii")


class ConstraintSpec(BaseModel):
    """``{index: NAME, max: VALUE}`` (epsilon constraint) or ``{isolable: {min_angle_deg, min_detectability}}``."""

    model_config = ConfigDict(extra="forbid")

    index: Term | None = None
    max: Any = None
    isolable: IsolableSpec | None = None

    @field_validator("max", mode="before")
    @classmethod
    def _max(cls, v: Any) -> float | None:
        return None if v is None else as_positive(v, "largest allowed index")

    @model_validator(mode="after")
    def _one_form(self) -> ConstraintSpec:
        if self.isolable is not None:
            if self.index is not None or self.max is not None:
                raise ValueError("a constraint is either {index, max} or {isolable: {...}}, not both")
        elif self.index is None or self.max is None:
            raise ValueError("expected {index: NAME, max: VALUE} or {isolable: {min_angle_deg: DEG}}")
        return self


class KeepOutSpec(BaseModel):
    """A cone no unit may enter: axis ``direction`` (any length) and half-angle ``angle_deg``."""

    model_config = ConfigDict(extra="forbid")

    direction: Any
    angle_deg: Any

    @field_validator("direction", mode="before")
    @classmethod
    def _dir(cls, v: Any) -> list[float]:
        return as_vector3(v, nonzero=True)

    @field_validator("angle_deg", mode="before")
    @classmethod
    def _angle(cls, v: Any) -> float:
        x = as_positive(v, "cone half-angle [deg]")
        if x >= 180:
            raise ValueError(f"expected a half-angle below 180 degrees, got {short_repr(v)}")
        return x


class SiteSpec(BaseModel):
    """A candidate site: ``point`` [m] and optionally the allowed ``axes`` (single units: a list of vectors;
    dual / triaxial units: a list of axis sets, each a list of 2 / 3 orthogonal vectors)."""

    model_config = ConfigDict(extra="forbid")

    point: Any
    axes: list[Any] | None = None

    @field_validator("point", mode="before")
    @classmethod
    def _point(cls, v: Any) -> list[float]:
        return as_vector3(v)


def _as_xy(v: Any) -> tuple[float, float]:
    import math

    if not isinstance(v, (list, tuple)) or len(v) != 2 or any(
            isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)) for x in v):
        raise ValueError(f"expected two finite numbers [x, y] [m], got {v!r}")
    return float(v[0]), float(v[1])


def _as_size2(v: Any) -> tuple[float, float]:
    w, h = _as_xy(v)
    if not (w > 0 and h > 0):
        raise ValueError(f"expected a positive width and length [w, l] [m], got {v!r}")
    return w, h


def _as_points(v: Any) -> list[tuple[float, float]]:
    if not isinstance(v, list) or len(v) < 3:
        raise ValueError(f"expected a list of at least 3 vertices [[x, y], ...] [m], got {v!r}")
    return [_as_xy(p) for p in v]


class CircleSpec(BaseModel):
    """``{center: [x, y], radius: r}`` [m]."""

    model_config = ConfigDict(extra="forbid")

    center: Any
    radius: Any

    @field_validator("center", mode="before")
    @classmethod
    def _c(cls, v: Any) -> tuple[float, float]:
        return _as_xy(v)

    @field_validator("radius", mode="before")
    @classmethod
    def _r(cls, v: Any) -> float:
        return as_positive(v, "radius [m]")


class RectangleSpec(BaseModel):
    """``{center: [x, y], size: [w, l]}`` [m] (sides along the board's x and y)."""

    model_config = ConfigDict(extra="forbid")

    center: Any = (0.0, 0.0)
    size: Any

    @field_validator("center", mode="before")
    @classmethod
    def _c(cls, v: Any) -> tuple[float, float]:
        return _as_xy(v)

    @field_validator("size", mode="before")
    @classmethod
    def _s(cls, v: Any) -> tuple[float, float]:
        return _as_size2(v)


class ShapeSpec(BaseModel):
    """Exactly one of ``circle``, ``rectangle``, ``polygon`` (keep-outs: plus the ``faces`` they apply to)."""

    model_config = ConfigDict(extra="forbid")

    circle: CircleSpec | None = None
    rectangle: RectangleSpec | None = None
    polygon: Any = None
    faces: list[Literal["top", "bottom"]] | None = None

    @field_validator("polygon", mode="before")
    @classmethod
    def _p(cls, v: Any) -> list | None:
        return None if v is None else _as_points(v)

    @model_validator(mode="after")
    def _one(self) -> ShapeSpec:
        given = [k for k in ("circle", "rectangle", "polygon") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("expected exactly one of circle: {center, radius}, rectangle: {center, size}, "
                             f"polygon: [[x, y], ...], got {given or 'none'}")
        return self


class BoardSpec(BaseModel):
    """The ``board:`` section (mounts plane and stack), lengths in metres in the board's own coordinates."""

    model_config = ConfigDict(extra="forbid")

    outline: ShapeSpec | None = None
    keep_out: list[ShapeSpec] = Field(default_factory=list)
    faces: list[Literal["top", "bottom"]] = Field(default_factory=lambda: ["top"])
    thickness: Any = 0.0
    part_axes: list[Any] | None = None
    orientations: list[Any] | None = None
    footprint: Any = None
    clearance: Any = 0.0

    @field_validator("thickness", "clearance", mode="before")
    @classmethod
    def _len(cls, v: Any) -> float:
        return as_nonnegative(v, "length [m]")

    @field_validator("footprint", mode="before")
    @classmethod
    def _fp(cls, v: Any) -> tuple[float, float] | None:
        return None if v is None else _as_size2(v)

    @field_validator("orientations", mode="before")
    @classmethod
    def _or(cls, v: Any) -> list[float] | None:
        import math

        if v is None:
            return None
        if not isinstance(v, list) or not v or any(
                isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)) for x in v):
            raise ValueError(f"expected a non-empty list of angles [deg], got {v!r}")
        return [float(x) for x in v]


class SolverSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = "auto"  # the solver door's rule (layout_opt.optimize.solvers.auto_choice)
    starts: int = Field(default=20, ge=1, le=MAX_COUNT)
    seed: int = Field(default=0, ge=0, le=2**64 - 1)
    workers: int = Field(default=1, ge=1, le=MAX_COUNT)  # above the cores: refused by the commands
    options: dict[str, Any] = Field(default_factory=dict)


class ProblemFile(BaseModel):
    """Schema of a problem file (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")

    name: str
    description: str = ""
    n: int = Field(ge=1, le=MAX_COUNT)
    size: Any
    mount: Literal[MOUNT_NAMES] = "sphere"  # the mount registry's names (layout_opt.geometry.registry)
    half_width: Any = None
    height: Any = None
    sites: list[SiteSpec] | None = None
    symmetry: Any = None
    min_separation: Any = None
    keep_out: list[KeepOutSpec] = Field(default_factory=list)
    max_per_face: int | None = Field(default=None, ge=1, le=MAX_COUNT)
    max_pieces: int = Field(default=8, ge=1, le=MAX_COUNT)
    board: BoardSpec | None = None  # mounts plane and stack: outline, keep-outs, faces, parts, footprint
    spacing: Any = None  # mount stack: distance between the two boards' mid-planes [m]
    units: Literal["single", "dual", "triaxial"]
    axes: Literal["free", "tangent", "aligned"]
    model: Any = "6"
    objective: Any = Field(default="gdop", validate_default=True)
    constraints: list[ConstraintSpec] = Field(default_factory=list)
    certify_tol: Any = 1e-6
    references: list[str] = Field(default_factory=list)
    solver: SolverSpec = Field(default_factory=SolverSpec)
    sensitivity: dict[str, Any] | None = None  # validated below (the section `layout-opt sensitivity` reads)
    crb: dict[str, Any] | None = None  # validated below (config/crb.py: the worst-case Cramér-Rao terms)
    pareto: dict[str, Any] | None = None  # read and validated by `layout-opt pareto`

    @field_validator("name", mode="before")
    @classmethod
    def _name(cls, v: Any) -> str:
        return as_file_name(v)

    @field_validator("size", mode="before")
    @classmethod
    def _size(cls, v: Any) -> float:
        return as_size(v, "a [m]: sphere radius, cube half-side, board half-length or cylinder radius")

    @field_validator("symmetry", mode="before")
    @classmethod
    def _symmetry(cls, v: Any) -> str | None:
        # `symmetry: Oh`, `symmetry: "mirror:xy"` or the mapping form `symmetry: {mirror: xy}`
        if v is None or isinstance(v, str):
            return v
        if isinstance(v, dict) and list(v) == ["mirror"] and v["mirror"] in ("xy", "yz", "zx"):
            return f"mirror:{v['mirror']}"
        raise ValueError("expected a point-group name (e.g. Oh, D4, mirror:xy) or {mirror: xy|yz|zx}, "
                         f"got {short_repr(v)}")

    @field_validator("half_width", "height", "spacing", mode="before")
    @classmethod
    def _mount_lengths(cls, v: Any) -> float | None:
        return None if v is None else as_size(v, "length [m]")

    @field_validator("min_separation", mode="before")
    @classmethod
    def _lengths(cls, v: Any) -> float | None:
        return None if v is None else as_positive(v, "length [m]")

    @field_validator("certify_tol", mode="before")
    @classmethod
    def _tol(cls, v: Any) -> float:
        return as_positive(v, "certificate tolerance")

    @field_validator("model", mode="before")
    @classmethod
    def _model(cls, v: Any) -> str:
        return as_model_name(v)

    @field_validator("objective", mode="before")
    @classmethod
    def _objective(cls, v: Any) -> dict[str, float]:
        names = tuple(TERMS)
        if isinstance(v, str) and v in names:
            return {v: 1.0}
        if isinstance(v, dict) and set(v) == {"weighted"} and isinstance(v["weighted"], dict) and v["weighted"]:
            out = {}
            for k, w in v["weighted"].items():
                if k not in names:
                    raise ValueError(f"unknown index {short_repr(k)} in weighted (allowed: {', '.join(names)})")
                out[k] = as_positive(w, f"weight of {k}")
            return out
        raise ValueError(f"expected one of {', '.join(names)} or {{weighted: {{index: weight, ...}}}}, "
                         f"got {short_repr(v)}")


def problem_from_mapping(data: dict[str, Any], *, file: str | None = None) -> tuple[DesignProblem, SolverSpec]:
    """Validate a problem mapping; the problem and its solver section, or one-line InputError.

    Use :func:`load_problem_file` for the whole spec (reference layouts included).

    Parameters
    ----------
    data : dict
        The problem file's mapping (as ``yaml.safe_load`` returns it): ``name``, ``mount``, ``size`` a [m],
        ``n``, ``objective``, the mount's keys (e.g. ``half_width`` [m]), ``constraints``, ``solver``, ...;
        lengths in metres unless a key says otherwise (``*_mm``, ``*_deg``).
    file : str, optional
        The file the mapping came from; an :class:`~layout_opt.errors.InputError` names it with the key path.

    Returns
    -------
    problem : DesignProblem
        The frozen, validated problem (positions scaled by a inside: X = r / a).
    solver : SolverSpec
        The ``solver:`` section (name, starts, seed, workers, options).

    Raises
    ------
    InputError
        One line naming the file and the key path of the first invalid value.
    """
    problem, solver, _ = _build(data, file=file)
    return problem, solver


def _build(data: dict[str, Any], *, file: str | None) -> tuple[DesignProblem, SolverSpec, list[str]]:
    from ..optimize.solvers import check_options

    spec: ProblemFile = validate_model(ProblemFile, data, file=file)  # type: ignore[assignment]
    for key in MOUNT_KEYS:  # a mount's own keys (the registry's) are refused on the others, not silently ignored
        if getattr(spec, key) is not None and key not in MOUNTS[spec.mount].keys:
            owners = ", ".join(name for name, cls in MOUNTS.items() if key in cls.keys)
            raise InputError(f"applies to mount: {owners} only, not to mount: {spec.mount}", file=file, key=key)
    for key in ("size", "half_width", "height"):
        warn_unusual_size(getattr(spec, key), file=file, key=key)
    objective = tuple(spec.objective.items())
    sens_json = None
    if spec.sensitivity is not None:  # the same section `layout-opt sensitivity` reads, validated the same way
        from .sensitivity import sensitivity_from_mapping

        # without its own model: the problem's (the model the design is decoded with)
        sens_json = sensitivity_from_mapping(spec.sensitivity, file=file, default_model=spec.model
                                             ).model_dump_json(exclude_none=True)
    crb_json = None
    if spec.crb is not None:  # the crb_worst / crb_f_alpha_worst settings (config/crb.py)
        from .crb import crb_from_mapping

        crb_json = json.dumps(crb_from_mapping(spec.crb, file=file).to_term_spec().to_dict(), sort_keys=True)
    iso = [c.isolable for c in spec.constraints if c.isolable is not None]
    if len(iso) > 1:
        raise InputError("at most one isolable constraint", file=file, key="constraints")
    sites = _sites(spec, file) if spec.sites is not None else None
    board = _board(spec, file) if spec.board is not None else None
    try:
        problem = DesignProblem(
            name=spec.name, n=spec.n, size=spec.size, units=spec.units, axes=spec.axes, model=spec.model,
            objective=objective,
            constraints=tuple((c.index, c.max) for c in spec.constraints if c.isolable is None),
            mount=spec.mount, certify_tol=spec.certify_tol, description=spec.description,
            sensitivity=sens_json, crb=crb_json,
            isolable=(iso[0].min_angle_deg, iso[0].min_detectability) if iso else None,
            half_width=spec.half_width, height=spec.height, sites=sites, symmetry=spec.symmetry,
            min_separation=spec.min_separation,
            keep_out=tuple((tuple(k.direction), k.angle_deg) for k in spec.keep_out),
            max_per_face=spec.max_per_face, max_pieces=spec.max_pieces, board=board, spacing=spec.spacing,
        )
    except ProblemError as exc:
        raise InputError(str(exc), file=file, key=exc.key) from None
    from ..optimize.solvers import SOLVERS

    if spec.solver.name in SOLVERS:
        for key in spec.solver.options:
            if key not in SOLVERS[spec.solver.name].options:
                allowed = ", ".join(SOLVERS[spec.solver.name].options)
                raise InputError(f"unknown option for solver {spec.solver.name} (allowed: {allowed})",
                                 file=file, key=f"solver.options.{key}")
    try:
        check_options(spec.solver.name, spec.solver.options, n_constraints=problem.n_constraint_rows)
    except ValueError as exc:
        key = "solver.name" if "unknown solver" in str(exc) or "does not support" in str(exc) else "solver.options"
        raise InputError(str(exc), file=file, key=key) from None
    return problem, spec.solver, list(spec.references)


def _sites(spec: ProblemFile, file: str | None):
    """The SiteSet of the ``sites:`` list (axes normalised; default axis sets per unit kind)."""
    import numpy as np

    from ..geometry.sites import SiteSet, default_site_axes

    k = UNIT_SIZES[spec.units]
    points, axes = [], []
    for i, site in enumerate(spec.sites):
        lever = max(abs(x) for x in site.point) / spec.size
        if lever > MAX_LEVER_RATIO:
            raise InputError(f"|point| / size above {MAX_LEVER_RATIO:g}: point and size must both be in metres",
                             file=file, key=f"sites[{i}].point")
        points.append(tuple(site.point))
        if site.axes is None:
            axes.append(default_site_axes(spec.units))
            continue
        sets = []
        for j, entry in enumerate(site.axes):
            key = f"sites[{i}].axes[{j}]"
            try:
                vecs = [as_vector3(entry, nonzero=True)] if k == 1 else [as_vector3(v, nonzero=True) for v in entry]
            except (ValueError, TypeError):
                what = "a vector [x, y, z]" if k == 1 else f"a list of {k} vectors"
                raise InputError(f"expected {what} ({spec.units} units), got {short_repr(entry)}",
                                 file=file, key=key) from None
            if len(vecs) != k:
                raise InputError(f"expected {k} axes per set ({spec.units} units), got {len(vecs)}", file=file, key=key)
            u = np.array(vecs)
            u = u / np.max(np.abs(u), axis=1, keepdims=True)  # no overflow of |u|^2 for huge components
            u = u / np.linalg.norm(u, axis=1, keepdims=True)
            if np.max(np.abs(u @ u.T - np.eye(k))) > 1e-6:
                raise InputError("the axes of a set must be mutually orthogonal", file=file, key=key)
            sets.append(tuple(tuple(float(x) for x in v) for v in u))
        if not sets:
            raise InputError("an empty axes list leaves the site unusable", file=file, key=f"sites[{i}].axes")
        axes.append(tuple(sets))
    if not points:
        raise InputError("the site list is empty", file=file, key="sites")
    return SiteSet(tuple(points), tuple(axes))


def _board(spec: ProblemFile, file: str | None):
    """The :class:`~layout_opt.geometry.board.Board` of the ``board:`` section (one-line errors with key paths)."""
    import numpy as np

    from ..geometry.board import Board, KeepOut, Polygon, rectangle

    b = spec.board
    k = UNIT_SIZES[spec.units]

    def shape(sh: ShapeSpec, key: str):
        try:
            if sh.rectangle is not None:
                return "rectangle", rectangle(sh.rectangle.center, sh.rectangle.size)
            if sh.polygon is not None:
                return "polygon", Polygon.of(sh.polygon)
        except ValueError as exc:
            raise InputError(str(exc), file=file, key=key + (".polygon" if sh.polygon is not None else
                                                             ".rectangle")) from None
        return "circle", None

    outline, outline_kind = None, "rectangle"
    if b.outline is not None:
        if b.outline.circle is not None or b.outline.faces is not None:
            raise InputError("an outline is a rectangle: {center, size} or a polygon: [[x, y], ...] (no circle, "
                             "no faces)", file=file, key="board.outline")
        outline_kind, outline = shape(b.outline, "board.outline")
    keep = []
    for i, sh in enumerate(b.keep_out):
        kind, poly = shape(sh, f"board.keep_out[{i}]")
        faces = tuple(dict.fromkeys(sh.faces)) if sh.faces else ("top", "bottom")
        label = f"keep_out[{i}] ({kind})"
        if kind == "circle":
            keep.append(KeepOut("circle", center=sh.circle.center, radius=sh.circle.radius, faces=faces, label=label))
        else:
            keep.append(KeepOut(kind, polygon=poly, faces=faces, label=label))
    part_axes = None
    if b.part_axes is not None:
        part_axes = []
        entries = b.part_axes
        # single parts: a list of alternative axes [[x, y, z], ...]; dual / triaxial: one set [[...], [...]] or
        # alternative sets [[[...], [...]], ...]
        flat = all(isinstance(e, (list, tuple)) and e and not isinstance(e[0], (list, tuple)) for e in entries)
        sets = [[e] for e in entries] if (k == 1 and flat) else ([entries] if flat else entries)
        for j, entry in enumerate(sets):
            key = f"board.part_axes[{j}]" if not (flat and k > 1) else "board.part_axes"
            try:
                vecs = [as_vector3(v, nonzero=True) for v in entry]
            except (ValueError, TypeError):
                raise InputError(f"expected {'vectors [x, y, z]' if k == 1 else f'sets of {k} vectors'} "
                                 f"({spec.units} parts), got {entry!r}", file=file, key=key) from None
            if len(vecs) != k:
                raise InputError(f"a {spec.units} part has {k} axes, got {len(vecs)}", file=file, key=key)
            u = np.array(vecs) / np.linalg.norm(vecs, axis=1, keepdims=True)
            if np.max(np.abs(u @ u.T - np.eye(k))) > 1e-6:
                raise InputError("the axes of a part must be mutually orthogonal", file=file, key=key)
            part_axes.append(tuple(tuple(float(x) for x in v) for v in u))
    if b.orientations is not None and part_axes is None:
        raise InputError("orientations turn the part's datasheet axes: give board.part_axes too", file=file,
                         key="board.orientations")
    try:
        return Board(outline=outline, outline_kind=outline_kind, keep_outs=tuple(keep), faces=tuple(b.faces),
                     thickness=b.thickness, part_axes=tuple(part_axes) if part_axes else None,
                     orientations=tuple(b.orientations) if b.orientations else (0.0,), footprint=b.footprint,
                     clearance=b.clearance)
    except ValueError as exc:
        msg = str(exc)
        key = ("board.thickness" if "thickness" in msg else "board.faces" if "faces" in msg else
               "board.orientations" if "orientation" in msg else "board")
        raise InputError(msg, file=file, key=key) from None


def load_problem(path: str | Path) -> tuple[DesignProblem, SolverSpec]:
    """Read and validate a problem YAML file."""
    problem, solver, _ = load_problem_file(path)
    return problem, solver


def load_problem_file(path: str | Path) -> tuple[DesignProblem, SolverSpec, list[Path]]:
    """Problem, solver section and the reference layout paths (resolved against the file's directory)."""
    data = read_yaml_mapping(path, what="problem")
    problem, solver, refs = _build(data, file=str(path))
    base = Path(path).parent
    out = []
    for i, ref in enumerate(refs):
        p = base / ref
        if not p.is_file():
            raise InputError(f"no such layout file {str(p)!r}", file=str(path), key=f"references[{i}]")
        out.append(p)
    return problem, solver, out
