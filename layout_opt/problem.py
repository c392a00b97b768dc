"""A design problem: mount, units, axes, decoding model, objective and constraints, validated.

:class:`DesignProblem` is plain frozen data (picklable, hashable: worker processes rebuild their
compiled functions from it). It knows its parameterisation(s), its closed-form bound and the
structural facts a result must state; it imports no solver backend and reads no file.

Structural decisions, made here once:

* Model 9 needs every squared-rate coefficient to vanish (see :mod:`layout_opt.geometry.faces`). For
  dual units the feasible set is a finite union of angle tori at face points: the problem is split
  into one sub-problem per pattern (orbit representative), ordered by the exact pattern floor. For
  triaxial units it forces r = 0 (every axis of a triad would need a zero where r is non-zero), so
  it is rejected. For single units each sensor is a face or a ring type
  (:mod:`layout_opt.geometry.model9`): one sub-problem per type-count pattern up to the octahedral
  group, searched in the stated order up to ``max_pieces`` (their floor is the closed-form bound, so
  pruning happens only once a start reaches it); the result says how many of how many were searched.
* Discrete pieces of the other mounts and of symmetry: the cube's face-count patterns up to its 48
  symmetries, the orbit combinations of a point group that hold N sensors. Candidate sites are not
  pieces: they are enumerated exactly (:mod:`layout_opt.geometry.sites`).
* Everything mount-specific (checks, pieces, layout -> piece, bounding radius, notes, dictionary form)
  is the mount's own, in the mount registry (:mod:`layout_opt.geometry.registry`, ``problem.mounting``).
* Mounting constraints (min_separation, keep_out) are smooth rows c(theta) <= 0 compiled with the
  indices (:mod:`layout_opt.geometry.constraints`); settings a packing bound proves impossible, and
  max_per_face that cannot hold the units, are rejected before optimising.
* Model 11 assumes u . r = 0: on the sphere that is exactly ``axes: tangent``; other axes and other
  mounts are rejected (triaxial units cannot satisfy it at all). Model 9 is rejected on the cube,
  plane and cylinder (its exact enumeration is implemented on the sphere and on filtered sites).
* Model 12 with tangent axes: the three squared-rate columns sum to -2 u.r = 0, so Q is
  rank-deficient by construction and its Schur complement does not exist; the effective indices,
  which depend only on span(Q), are those of model 11 (span Q12 = span Q11 there), which is what is
  optimised, and the result says so (``notes``).
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field

from .geometry import UNIT_SIZES, SphereParameterisation, check_units
from .geometry.base import MountError, SubProblem
from .geometry.board import Board
from .geometry.constraints import MountConstraints
from .geometry.registry import MOUNT_NAMES, Mount, mount_class, mount_of, plane_resolution_note
from .geometry.sites import SiteSet
from .model import MODELS
from .terms import INDEX_TERMS, TERMS, TermContext, term_values

__all__ = ["DesignProblem", "ProblemError", "SubProblem", "MOUNTS", "plane_resolution_note"]

MOUNTS = MOUNT_NAMES  # the mount registry's names (layout_opt.geometry.registry)


class ProblemError(ValueError):
    """An impossible or unsupported problem; ``key`` is the spec key it concerns."""

    def __init__(self, message: str, *, key: str):
        super().__init__(message)
        self.key = key


@dataclass(frozen=True)
class DesignProblem:
    """Minimise sum_k w_k index_k^2 over layouts on the mount, subject to index_j <= max_j.

    Parameters
    ----------
    name : str
    n : int
        Number of single-axis accelerometers N.
    size : float
        Sphere radius a [m].
    units, axes : str
        See :mod:`layout_opt.geometry.units`.
    model : {"6", "9", "11", "12"}
        Decoding model whose effective indices are used.
    objective : tuple of (term, weight)
        Term names in ``TERM_NAMES`` (the three indices, ``sensitivity``, ``worst_failure_gdop``) with
        positive weights; the objective is sum_k w_k T_k with T_k the squared term.
    constraints : tuple of (term, max)
        Epsilon constraints term <= max (imposed as T - max^2 <= 0).
    sensitivity : str or None
        The validated ``sensitivity:`` section as JSON (hashable), needed by the ``sensitivity`` term.
    crb : str or None
        The validated ``crb:`` section as JSON (hashable; :meth:`CRBTermSpec.to_dict
        <layout_opt.crb.worst.CRBTermSpec.to_dict>` keys), needed by ``crb_worst`` and ``crb_f_alpha_worst``.
    isolable : (float, float) or None
        "Every single fault isolable": (smallest angle between parity vectors [deg], smallest
        detectability P_ii) as smooth constraints (layout_opt.redundancy.isolability_function).
    mount : {"sphere", "cube", "plane", "cylinder", "sites"}
        ``size`` is the sphere radius, the cube's half-side, the board's half-length a (|x| <= a) or the
        cylinder's radius; ``half_width`` is the board's b (|y| <= b), ``height`` the cylinder's h;
        ``sites`` the candidate sites (:class:`~layout_opt.geometry.sites.SiteSet`).
    symmetry : str or None
        Point group name (sphere only): the layout is a union of orbits of seed units
        (:mod:`layout_opt.geometry.orbits`).
    min_separation : float or None
        Smallest distance between two units [m].
    keep_out : tuple of ((nx, ny, nz), angle_deg)
        Cones no unit may enter.
    max_per_face : int or None
        Cube: at most this many units assigned to one face.
    max_pieces : int
        At most this many discrete pieces (cube face patterns, model-9 single-unit type patterns, orbit
        combinations, board face/orientation patterns) are searched, in their stated order; the result says how
        many of how many.
    board : Board or None
        Board features (plane and stack): outline, keep-outs, faces, part axes and orientations, footprint
        (:class:`~layout_opt.geometry.board.Board`).
    spacing : float or None
        The stack's distance between the two boards' mid-planes [m].
    certify_tol : float
        A result is certified when the best value is within this of the closed-form bound.
    """

    name: str
    n: int
    size: float
    units: str
    axes: str
    model: str
    objective: tuple[tuple[str, float], ...] = (("gdop", 1.0),)
    constraints: tuple[tuple[str, float], ...] = ()
    mount: str = "sphere"
    certify_tol: float = 1e-6
    description: str = field(default="", compare=False)
    sensitivity: str | None = None
    crb: str | None = None
    isolable: tuple[float, float] | None = None
    half_width: float | None = None
    height: float | None = None
    sites: SiteSet | None = None
    symmetry: str | None = None
    min_separation: float | None = None
    keep_out: tuple = ()
    max_per_face: int | None = None
    max_pieces: int = 8
    board: Board | None = None
    spacing: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", str(self.model))
        object.__setattr__(self, "objective", tuple((str(k), float(w)) for k, w in self.objective))
        object.__setattr__(self, "constraints", tuple((str(k), float(m)) for k, m in self.constraints))
        try:
            mount_class(self.mount)  # the registry's names
        except MountError as exc:
            raise ProblemError(str(exc), key=exc.key) from None
        if not (math.isfinite(self.size) and self.size > 0):
            raise ProblemError(f"size must be a positive length in metres, got {self.size!r}", key="size")
        try:
            check_units(self.n, self.units, self.axes)
        except ValueError as exc:
            key = "n" if "multiple" in str(exc) else "axes" if "axes" in str(exc) else "units"
            raise ProblemError(str(exc), key=key) from None
        if self.model not in MODELS:
            raise ProblemError(f"unknown model {self.model!r}; expected one of {', '.join(MODELS)}",
                               key="model")
        need = MODELS[self.model].n_unknowns
        if self.n < need:
            raise ProblemError(
                f"model {self.model} has {need} unknowns and needs n >= {need} accelerometers, "
                f"got n = {self.n}",
                key="model",
            )
        if not self.objective:
            raise ProblemError("the objective needs at least one index", key="objective")
        for name, w in self.objective:
            if name not in TERMS:
                raise ProblemError(f"unknown index {name!r}; expected one of {', '.join(TERMS)}",
                                   key="objective")
            if not (math.isfinite(w) and w > 0):
                raise ProblemError(f"weight of {name} must be a positive number, got {w!r}", key="objective")
        for i, (name, mx) in enumerate(self.constraints):
            if name not in TERMS:
                raise ProblemError(f"unknown index {name!r}; expected one of {', '.join(TERMS)}",
                                   key=f"constraints[{i}].index")
            if not (math.isfinite(mx) and mx > 0):
                raise ProblemError(f"max must be a positive number, got {mx!r}", key=f"constraints[{i}].max")
        if self.isolable is not None:
            object.__setattr__(self, "isolable", (float(self.isolable[0]), float(self.isolable[1])))
        object.__setattr__(self, "keep_out", tuple((tuple(float(v) for v in d), float(b)) for d, b in self.keep_out))
        self._check_terms()
        self._check_model()
        self._check_mount()

    def _check_terms(self) -> None:
        """Every term must be defined for the model and have what it needs (:meth:`Term.unavailable`)."""
        ctx = self.term_context(setup=False)
        for where, pairs in (("objective", self.objective), ("constraints", self.constraints)):
            for name, _ in pairs:
                why = TERMS[name].unavailable(ctx)
                if why:
                    raise ProblemError(why, key="model" if ctx.model not in TERMS[name].models else where)
        need = MODELS[self.model].n_unknowns
        if self.isolable is not None and self.n <= need:
            raise ProblemError(
                f"isolable needs redundancy: model {self.model} has {need} unknowns, so n must exceed {need}, "
                f"got n = {self.n}", key="constraints")
        if self.isolable is not None and not 0 < self.isolable[0] < 90:
            raise ProblemError(f"min_angle_deg must be in (0, 90), got {self.isolable[0]!r}", key="constraints")
        if self.crb is not None:
            try:
                spec = self.crb_spec
            except (ValueError, TypeError) as exc:
                raise ProblemError(f"invalid crb section: {exc}", key="crb") from None
            if isinstance(spec.sigma, tuple) and len(spec.sigma) != self.n:
                raise ProblemError(f"sigma lists {len(spec.sigma)} noise levels; the problem has n = {self.n} "
                                   "sensing axes (give one number or one per axis)", key="crb.sigma")

    @property
    def crb_spec(self):
        """The :class:`~layout_opt.crb.worst.CRBTermSpec` of the ``crb:`` section (None without one)."""
        if self.crb is None:
            return None
        from .crb.worst import crb_spec_from_json

        return crb_spec_from_json(self.crb)

    def term_context(self, *, setup: bool = True) -> TermContext:
        """The :class:`~layout_opt.terms.TermContext` of this problem (its model, size, N, units and, with
        ``setup``, the sensitivity setup and the CRB spec of its sections; without, the sections' JSON text)."""
        st = self.sensitivity
        if setup and self.sensitivity is not None:
            from .symbolic import sensitivity_setup_from_json

            st = sensitivity_setup_from_json(self.sensitivity)
        return TermContext(model=self.model, size=self.size, n=self.n, units=self.units, sensitivity=st,
                           crb=self.crb_spec if setup else self.crb)

    def _check_model(self) -> None:
        m, units, axes = self.model, self.units, self.axes
        if m == "9" and units == "triaxial":
            raise ProblemError(
                "model 9 needs every squared-rate coefficient u_ij r_ij - u.r to vanish, i.e. u and r with "
                "disjoint non-zero coordinates; a triad has a non-zero component along every coordinate "
                "where r is non-zero, so only r = 0 would do (use model 6 or 12 with triaxial units)",
                key="model",
            )
        if m == "11" and units == "triaxial":
            raise ProblemError(
                "model 11 assumes u.r = 0 for every sensor; the three axes of a triad cannot all be "
                "perpendicular to a non-zero r (use model 6 or 12 with triaxial units)",
                key="model",
            )
        if m == "11" and axes != "tangent":
            raise ProblemError(
                f"model 11 assumes u.r = 0 for every sensor, which on the sphere means tangent axes; got "
                f"axes: {axes} (set axes: tangent)",
                key="axes",
            )

    def _check_mount(self) -> None:
        """Every mount-related check, made by the mount (:meth:`layout_opt.geometry.registry.Mount.check`):
        its keys, the models it keeps exact, symmetry, max_per_face, keep-out cones, min_separation and
        its packing bound, the site list."""
        try:
            self.mounting.check(self)
        except MountError as exc:
            raise ProblemError(str(exc), key=exc.key) from None

    def _check_symmetry(self) -> None:
        try:
            self.mounting.check_symmetry(self)
        except MountError as exc:
            raise ProblemError(str(exc), key=exc.key) from None

    @property
    def mounting(self) -> Mount:
        """The mount of this problem from the mount registry (its checks, pieces, radius, notes, drawing)."""
        return mount_of(self)

    @property
    def unit_size(self) -> int:
        return UNIT_SIZES[self.units]

    @property
    def n_units(self) -> int:
        return self.n // self.unit_size

    @property
    def objective_terms(self) -> set[str]:
        return {k for k, _ in self.objective}

    @property
    def mount_radius(self) -> float:
        """Largest |r| [m] on the mount (for sites: the farthest site)."""
        return self.mounting.radius

    @property
    def mount_constraints(self) -> MountConstraints:
        return MountConstraints(min_separation=self.min_separation,
                                keep_out=tuple((tuple(map(float, d)), float(b)) for d, b in self.keep_out),
                                unit_size=self.unit_size, size=self.size,
                                board=self.mounting.constraint_rows(self))  # a board's own rows (None elsewhere)

    # -- structure ------------------------------------------------------------------------------
    @property
    def compiled_model(self) -> str:
        """The model whose Schur complement is compiled (11 for model 12 with tangent axes)."""
        if self.model == "12" and self.axes == "tangent":
            return "11"
        return self.model

    @property
    def notes(self) -> tuple[str, ...]:
        out = []
        if self.model == "12" and self.axes == "tangent":
            out.append(
                "model 12 with tangent axes is rank-deficient by construction: the squared-rate columns sum "
                "to -2 u.r = 0, so at most 11 of its 12 unknowns are identifiable and (Q^T Q) is singular "
                "everywhere; the effective indices depend only on span(Q), which equals model 11's, so "
                "model 11's effective indices were optimised (model 12's bound is only approached as an "
                "infimum by layouts with u.r != 0)"
            )
        out += self.mounting.notes(self)
        return tuple(out)

    @property
    def extras(self) -> tuple:
        """Hashable data the compiled terms need (see :func:`layout_opt.symbolic.compile_problem`)."""
        out = []
        if self.sensitivity is not None:
            out.append(("sensitivity", self.sensitivity))
        if self.crb is not None:
            out.append(("crb", self.crb))
        if self.isolable is not None:
            out.append(("isolable", self.isolable))
        if self.mount_constraints.active and not self.mounting.enumerated:
            out.append(("mount", self.mount_constraints))
        return tuple(out)

    @property
    def n_constraint_rows(self) -> int:
        """Rows of c(theta) <= 0: one per epsilon constraint, N + 1 for the isolability constraint."""
        rows = len(self.constraints) + (self.n + 1 if self.isolable is not None else 0)
        if not self.mounting.enumerated:
            rows += self.mount_constraints.n_rows(self.n)
        return rows

    def scales_linearly(self, solver: str) -> bool:
        """Whether a run with ``solver`` takes the path whose cost is linear in N: a first-order solver
        (``auto`` picks LBFGS when there are no constraint rows) on the mapped build
        (:func:`layout_opt.symbolic.mapped_supported`: sphere, index terms, no extras). Measured on 2 cores:
        4 starts of N = 9999 free triads in 84 s and 1.8 GB, N = 2001 in 8 s."""
        from .symbolic import mapped_supported

        mount = self.mounting
        if solver not in ("auto", "nlopt:LD_LBFGS") or self.n_constraint_rows or not mount.linear_cost:
            return False
        if self.model in mount.exact_models:  # the exact pieces (patterns), not one chart
            return False
        names = sorted({k for k, _ in self.objective})
        return all(mapped_supported(piece.param, names, dict(self.extras)) for piece in self.subproblems())

    def compile(self, piece: SubProblem):
        """The compiled CasADi functions of one piece (cached per process)."""
        from .symbolic import compile_problem

        return compile_problem(piece.param, piece.model, self.objective, self.constraints, self.extras)

    def term_values(self, layout) -> dict[str, float]:
        """Numpy values of the extra (non-index) terms used by the objective or constraints, at ``layout``
        (each term's registry ``value``: e.g. ``worst_failure_gdop`` the exact worst case, no surrogate)."""
        used = [k for k in TERMS if k in {n for n, _ in self.objective + self.constraints} and k not in INDEX_TERMS]
        return term_values(layout, self.term_context(), used) if used else {}

    @property
    def objective_name(self) -> str:
        if len(self.objective) == 1 and self.objective[0][1] == 1.0:
            return self.objective[0][0]
        return "weighted(" + ", ".join(f"{w:g}*{k}^2" for k, w in self.objective) + ")"

    def sphere_param(self) -> SphereParameterisation:
        return SphereParameterisation(self.n, self.size, self.units, self.axes)

    def _bound_traces(self) -> float:
        """A lower bound of the compiled objective sum w_k T_k: the closed-form bounds squared, 0 for a
        term without one (every T_k >= 0)."""
        b = self.bound_indices()
        return float(sum(w * b.get(k, 0.0) ** 2 for k, w in self.objective))

    def pattern_counts(self) -> tuple[int, int]:
        """(pieces searched, pieces in the exact enumeration) for the discrete part of the problem."""
        return len(self.subproblems()), len(self._all_pieces())

    def _all_pieces(self) -> list[SubProblem]:
        return list(_all_pieces(self))

    def subproblems(self) -> tuple[SubProblem, ...]:
        """The smooth pieces, in the order a start visits them (see :func:`_all_pieces`)."""
        pieces = _all_pieces(self)
        if self.model == "9" and self.units == "dual" and self.symmetry is None:
            return pieces  # exact floors prune soundly: every pattern is kept
        return pieces[: self.max_pieces]

    def _pieces_uncached(self) -> tuple[SubProblem, ...]:
        return self.mounting.pieces(self)

    # -- certificates ---------------------------------------------------------------------------
    def bound_indices(self) -> dict[str, float]:
        """Closed-form lower bounds of the indices for |r| <= R (the mount's bounding radius) and these units.

        The trace argument of :func:`layout_opt.model.lower_bounds` with rho = R / a: tr A = N,
        tr D = sum (|r_i|^2 - (u_i . r_i)^2) / a^2 <= rho^2 N (triads: 2 rho^2 N / 3), so w'GDOP >=
        3 / (rho sqrt N); the cube has rho = sqrt 3 (corners), the board sqrt(a^2 + b^2) / a, the cylinder
        sqrt(R^2 + h^2 / 4) / R, sites max |r_site| / a. Attained only if every sensor sits at |r| = R
        with u perpendicular to r and A, D isotropic, B = 0.
        """
        rho = self.mount_radius / self.size
        out = {k: t.bound(self.n, rho, self.units) for k, t in TERMS.items() if t.bound is not None}
        # the mount's own geometry may bound sharper (a board: in-plane vs out-of-plane moment arms)
        for k, v in self.mounting.geometry_bounds(self).items():
            if k in out and math.isfinite(v):
                out[k] = max(out[k], v)
        return out

    def value_of(self, indices: dict[str, float]) -> float:
        """The reported objective value: the index itself for one index, else sum w index^2."""
        if len(self.objective) == 1 and self.objective[0][1] == 1.0:
            return float(indices[self.objective[0][0]])
        return float(sum(w * indices[k] ** 2 for k, w in self.objective))

    def bound(self) -> float:
        """Lower bound of :meth:`value_of` (each term bounded separately; not always attainable); nan when
        the objective has a term without a closed-form bound (e.g. sensitivity)."""
        b = self.bound_indices()
        if any(k not in b for k, _ in self.objective):
            return math.nan
        return self.value_of(b)

    def to_dict(self) -> dict:
        """The resolved problem (every default filled in), as written into result.json."""
        return {
            "name": self.name,
            "description": self.description,
            "n": self.n,
            "size": self.size,
            "mount": self.mount,
            "units": self.units,
            "axes": self.axes,
            "model": self.model,
            "compiled_model": self.compiled_model,
            "objective": {k: w for k, w in self.objective},
            "objective_form": "sum of weight * index^2 (traces); the reported value is the index itself "
                              "when the objective is a single index with weight 1",
            "constraints": [{"index": k, "max": m} for k, m in self.constraints]
            + ([{"isolable": {"min_angle_deg": self.isolable[0], "min_detectability": self.isolable[1]}}]
               if self.isolable is not None else []),
            "sensitivity": None if self.sensitivity is None else json.loads(self.sensitivity),
            "crb": None if self.crb is None else json.loads(self.crb),
            "certify_tol": self.certify_tol,
            "mount_parameters": self._mount_dict(),
            "bounding_radius": self.mount_radius,
            "symmetry": self.symmetry,
            "min_separation": self.min_separation,
            "keep_out": [{"direction": list(d), "angle_deg": b} for d, b in self.keep_out],
            "max_per_face": self.max_per_face,
            "max_pieces": self.max_pieces,
        }

    def _mount_dict(self) -> dict:
        return self.mounting.to_dict()


@functools.lru_cache(maxsize=32)
def _all_pieces(problem: DesignProblem) -> tuple[SubProblem, ...]:
    return problem._pieces_uncached()
