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

import numpy as np

from .geometry import FacePattern, SphereParameterisation, check_units, face_patterns
from .geometry.constraints import MountConstraints, separation_infeasible
from .geometry.model9 import Model9SinglePattern, model9_single_patterns, types_of_counts
from .geometry.mounts import (
    FACE_NAMES,
    CubeParameterisation,
    CylinderParameterisation,
    PlaneParameterisation,
    cube_face_patterns,
    faces_of_counts,
    mount_radius,
)
from .geometry.sites import MAX_SELECTIONS, SiteSet, count_selections
from .model import MODELS, gdop_indices
from .terms import INDEX_TERMS, TERMS, TermContext, term_values

__all__ = ["DesignProblem", "ProblemError", "SubProblem", "MOUNTS"]

MOUNTS = ("sphere", "cube", "plane", "cylinder", "sites")


class ProblemError(ValueError):
    """An impossible or unsupported problem; ``key`` is the spec key it concerns."""

    def __init__(self, message: str, *, key: str):
        super().__init__(message)
        self.key = key


@dataclass(frozen=True)
class SubProblem:
    """One smooth piece: a parameterisation, the model compiled on it, and its exact floor."""

    label: str
    param: object
    model: str
    floor: float  # lower bound of the objective on this piece (-inf if unknown)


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
        combinations) are searched, in their stated order; the result says how many of how many.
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

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", str(self.model))
        object.__setattr__(self, "objective", tuple((str(k), float(w)) for k, w in self.objective))
        object.__setattr__(self, "constraints", tuple((str(k), float(m)) for k, m in self.constraints))
        if self.mount not in MOUNTS:
            raise ProblemError(f"unknown mount {self.mount!r}; expected one of {', '.join(MOUNTS)}", key="mount")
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
        mount, m = self.mount, self.model
        if mount == "plane" and not (self.half_width and self.half_width > 0):
            raise ProblemError("a plane board needs half_width: b [m] > 0 (|y| <= b)", key="half_width")
        if mount == "cylinder" and not (self.height and self.height > 0):
            raise ProblemError("a cylinder needs height: h [m] > 0", key="height")
        if mount == "sites" and self.sites is None:
            raise ProblemError("mount: sites needs a sites: list of candidate points", key="sites")
        if mount != "sphere" and m == "9" and mount != "sites":
            raise ProblemError(
                f"model 9 needs u and r with disjoint coordinate supports; its exact enumeration is implemented "
                f"on the sphere (and on candidate sites, which are filtered), not on mount: {mount}", key="model")
        if mount not in ("sphere", "sites") and m == "11":
            raise ProblemError(
                f"model 11 assumes u.r = 0 for every sensor, which only tangent axes on the sphere guarantee; "
                f"not available on mount: {mount}", key="model")
        if self.symmetry is not None:
            self._check_symmetry()
        if self.max_per_face is not None:
            if mount != "cube":
                raise ProblemError("max_per_face applies to mount: cube only", key="max_per_face")
            if self.max_per_face < 1 or 6 * self.max_per_face < self.n_units:
                raise ProblemError(f"max_per_face = {self.max_per_face} leaves room for at most "
                                   f"{6 * max(self.max_per_face, 0)} units on the six faces, the problem has "
                                   f"{self.n_units}", key="max_per_face")
        if self.max_pieces < 1:
            raise ProblemError(f"max_pieces must be >= 1, got {self.max_pieces}", key="max_pieces")
        for i, (d, beta) in enumerate(self.keep_out):
            if len(d) != 3 or not np.linalg.norm(d) > 0 or not 0 < beta < 180:
                raise ProblemError(f"a keep-out cone needs a non-zero direction and 0 < angle_deg < 180, got "
                                   f"{d!r}, {beta!r}", key=f"keep_out[{i}]")
        if self.min_separation is not None:
            if not (self.min_separation > 0 and math.isfinite(self.min_separation)):
                raise ProblemError(f"min_separation must be a positive length [m], got {self.min_separation!r}",
                                   key="min_separation")
            why = None
            if mount != "sites":
                why = separation_infeasible(self.min_separation, self.n_units, mount, size=self.size,
                                            radius=self.mount_radius, half_width=self.half_width)
            if why:
                raise ProblemError(f"no layout of {self.n_units} units can keep min_separation = "
                                   f"{self.min_separation:g} m: {why}", key="min_separation")
        if mount == "sites":
            if self.symmetry is not None:
                raise ProblemError("symmetry is not available with mount: sites", key="symmetry")
            if self.n_units > self.sites.m:
                raise ProblemError(f"the site list has {self.sites.m} sites, it cannot hold {self.n_units} "
                                   f"{self.units} units (n = {self.n})", key="sites")
            total = count_selections(self.sites, self.n_units)
            if total > MAX_SELECTIONS:
                raise ProblemError(f"{total} selections of {self.n_units} of the {self.sites.m} sites are too many "
                                   f"for exact enumeration (limit {MAX_SELECTIONS})", key="sites")
            if any(len(a) != self.unit_size for sets in self.sites.axes for a in sets):
                raise ProblemError(f"every allowed axis set of a site must hold {self.unit_size} axes "
                                   f"({self.units} units)", key="sites")
            if self.objective_terms - {"p_gdop", "w_gdop", "gdop"} or self.constraints or self.isolable:
                raise ProblemError("mount: sites supports p_gdop, w_gdop and gdop objectives without index "
                                   "constraints in this version", key="objective")

    def _check_symmetry(self) -> None:
        from .geometry.orbits import orbit_types
        from .geometry.symmetry import point_group

        if self.mount != "sphere":
            raise ProblemError(f"symmetry is implemented on the sphere only, not on mount: {self.mount}",
                               key="symmetry")
        try:
            point_group(self.symmetry)
        except ValueError as exc:
            raise ProblemError(str(exc), key="symmetry") from None
        if self.model == "9" and self.units == "triaxial":
            return
        if not self._symmetric_pieces_raw():
            sizes = {orbit_types(self.symmetry, self.units, self.axes)[i].size for i in self._allowed_types()}
            n_max = max(48, 2 * self.n)
            reach = {0}
            for _ in range(n_max):
                reach |= {r + z for r in reach for z in sizes if r + z <= n_max // self.unit_size}
            counts = sorted(self.unit_size * r for r in reach if r > 0)
            listed = ", ".join(map(str, counts)) if counts else "none"
            raise ProblemError(
                f"n = {self.n} is not a sum of orbit sizes x unit size for {self.units} units with {self.axes} "
                f"axes under {self.symmetry}" + (" that model 9 keeps exact" if self.model == "9" else "")
                + f"; possible n up to {max(48, 2 * self.n)}: {listed}", key="n")

    @property
    def unit_size(self) -> int:
        return {"single": 1, "dual": 2, "triaxial": 3}[self.units]

    @property
    def n_units(self) -> int:
        return self.n // self.unit_size

    @property
    def objective_terms(self) -> set[str]:
        return {k for k, _ in self.objective}

    @property
    def mount_radius(self) -> float:
        """Largest |r| [m] on the mount (for sites: the farthest site)."""
        if self.mount == "sites":
            return float(max(np.linalg.norm(p) for p in self.sites.points))
        return mount_radius(self.mount, self.size, half_width=self.half_width, height=self.height)

    @property
    def mount_constraints(self) -> MountConstraints:
        return MountConstraints(min_separation=self.min_separation,
                                keep_out=tuple((tuple(map(float, d)), float(b)) for d, b in self.keep_out),
                                unit_size=self.unit_size, size=self.size)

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
        if self.model == "9" and self.units == "single" and self.mount == "sphere" and self.symmetry is None:
            done, total = self.pattern_counts()
            out.append(
                "model 9 is exact only with every squared-rate coefficient zero: each single sensor is a face "
                "type (r = +-a e_k, u in the orthogonal coordinate plane) or a ring type (r on the great circle "
                "orthogonal to e_k, u = e_k); the type-count patterns up to the octahedral group were searched "
                f"most balanced first: {done} of {total}"
                + (" (all: exact)" if done == total else " (not all: a value above the bound is the best found, "
                   "not a proof)")
            )
        if self.mount == "cube":
            done, total = self.pattern_counts()
            out.append(
                "cube: each unit's face is a discrete choice; face-count patterns up to the cube's 48 symmetries "
                f"were enumerated and searched most balanced first: {done} of {total}"
                + (" (all)" if done == total else "") + "; in-face positions in [-1, 1]^2 (edges and corners "
                "included), bound with the corner radius sqrt(3) a"
            )
        if self.mount == "plane":
            out.append("plane board: " + plane_resolution_note(self.units, self.axes))
        if self.mount == "cylinder":
            out.append("cylinder: units on the lateral surface (end caps not used); bound with the corner radius "
                       "sqrt(R^2 + h^2/4)")
        if self.symmetry is not None:
            done, total = self.pattern_counts()
            out.append(
                f"symmetry {self.symmetry}: the layout is a union of orbits of seed units; each orbit type's seed "
                "is restricted to the fixed set of its stabiliser; orbit combinations holding n sensors searched "
                f"(most free parameters first): {done} of {total}"
            )
        if self.mount == "sites":
            out.append("sites: every selection of distinct sites with one allowed axis set each was evaluated "
                       "(exact enumeration): the best is the global optimum over the site list")
        if self.model == "9" and self.units == "dual" and self.symmetry is None:
            out.append(
                "model 9 is exact only with every squared-rate coefficient zero; for dual units this puts "
                "each unit at a face point +-a e_k with both axes in the orthogonal coordinate plane; all "
                "face-point multisets up to the octahedral group were searched by branch and bound "
                "(exact angle-independent 6-column floors)"
            )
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
        if self.mount_constraints.active and self.mount != "sites":
            out.append(("mount", self.mount_constraints))
        return tuple(out)

    @property
    def n_constraint_rows(self) -> int:
        """Rows of c(theta) <= 0: one per epsilon constraint, N + 1 for the isolability constraint."""
        rows = len(self.constraints) + (self.n + 1 if self.isolable is not None else 0)
        if self.mount != "sites":
            rows += self.mount_constraints.n_rows(self.n)
        return rows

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

    def _symmetric_pieces_raw(self) -> list[SubProblem]:
        """Every orbit combination holding n sensors (model 9: only orbit types that keep it exact)."""
        from .geometry.orbits import SymmetricParameterisation, orbit_combinations, orbit_types

        types = orbit_types(self.symmetry, self.units, self.axes)
        allowed = self._allowed_types()
        out = []
        for combo in orbit_combinations(self.symmetry, self.units, self.axes, self.n):
            if not set(combo) <= allowed:
                continue
            par = SymmetricParameterisation(self.n, self.size, self.units, self.axes, self.symmetry, combo)
            label = f"{self.symmetry} orbits " + " + ".join(f"{types[i].size}[type {i}]" for i in combo)
            out.append(SubProblem(label, par, self.compiled_model, self._bound_traces()))
        return out

    def _allowed_types(self) -> set[int]:
        """Orbit types usable for this problem (model 9: those whose members keep it exact)."""
        from .geometry.orbits import SymmetricParameterisation, orbit_types
        from .model import evaluate_model

        types = orbit_types(self.symmetry, self.units, self.axes)
        allowed = set(range(len(types)))
        if self.model == "9":
            # a type is kept when its members are model-9 exact at random parameters: the squared-rate
            # coefficients are algebraic in the parameters, so vanishing at random points means vanishing
            # on the whole (irreducible) family with probability 1
            rng = np.random.default_rng(12345)
            keep = set()
            for i, t in enumerate(types):
                par = SymmetricParameterisation(self.unit_size * t.size, self.size, self.units, self.axes,
                                                self.symmetry, (i,))
                if all(evaluate_model(par.layout(par.random(rng)), "9").valid for _ in range(3)):
                    keep.add(i)
            allowed = keep
        return allowed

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
        if self.mount == "sites":
            return ()
        if self.symmetry is not None:
            return tuple(self._symmetric_pieces_raw())
        floor = self._bound_traces()
        if self.mount == "cube":
            out = []
            for counts in cube_face_patterns(self.n_units, max_per_face=self.max_per_face):
                par = CubeParameterisation(self.n, self.size, self.units, self.axes, faces_of_counts(counts))
                label = "cube faces " + " ".join(f"{FACE_NAMES[f]}:{c}" for f, c in enumerate(counts) if c)
                out.append(SubProblem(label, par, self.compiled_model, floor))
            return tuple(out)
        if self.mount == "plane":
            par = PlaneParameterisation(self.n, self.size, self.half_width, self.units, self.axes)
            return (SubProblem("plane", par, self.compiled_model, -math.inf),)
        if self.mount == "cylinder":
            par = CylinderParameterisation(self.n, self.size, self.height, self.units, self.axes)
            return (SubProblem("cylinder", par, self.compiled_model, -math.inf),)
        if self.model == "9" and self.units == "single":
            out = []
            for counts in model9_single_patterns(self.n):
                par = Model9SinglePattern(types_of_counts(counts), self.size)
                label = "types " + " ".join(f"{_TYPE_NAMES[t]}:{c}" for t, c in enumerate(counts) if c)
                out.append(SubProblem(label, par, "9", floor))
            return tuple(out)
        return self._sphere_pieces()

    def _sphere_pieces(self) -> tuple[SubProblem, ...]:
        if self.model == "9":
            pieces = []
            for pts in face_patterns(self.n // 2):
                pat = FacePattern(points=pts, size=self.size)
                six = _pattern_indices(pat)
                floor = sum(w * six.get(k, 0.0) ** 2 for k, w in self.objective)  # other terms: T >= 0
                if not math.isfinite(floor):
                    continue  # the 6-column indices are infinite for every angle: not observable
                if any(six.get(k, 0.0) > mx for k, mx in self.constraints):
                    continue  # even the 6-column index violates a constraint: infeasible piece
                pieces.append(SubProblem("faces " + " ".join(_FACE_NAMES[c] for c in pts), pat, "9", floor))
            return tuple(sorted(pieces, key=lambda s: s.floor))
        return (SubProblem("sphere", self.sphere_param(), self.compiled_model, -math.inf),)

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
        return {k: t.bound(self.n, rho, self.units) for k, t in TERMS.items() if t.bound is not None}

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
        out: dict = {"size": self.size}
        if self.mount == "plane":
            out["half_width"] = self.half_width
        if self.mount == "cylinder":
            out["height"] = self.height
        if self.mount == "sites":
            out["sites"] = [{"point": list(p), "axes": [list(map(list, a)) for a in sets]}
                            for p, sets in zip(self.sites.points, self.sites.axes, strict=True)]
        return out


_FACE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")
_TYPE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z", "ring-x", "ring-y", "ring-z")


@functools.lru_cache(maxsize=32)
def _all_pieces(problem: DesignProblem) -> tuple[SubProblem, ...]:
    return problem._pieces_uncached()


def plane_resolution_note(units: str, axes: str) -> str:
    """Which unknowns a planar array (z = 0) resolves under each model, from ranks of a generic layout."""
    from .geometry.mounts import PlaneParameterisation
    from .model import MODELS, evaluate_model

    k = {"single": 1, "dual": 2, "triaxial": 3}[units]
    n = 12 * k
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


def _pattern_indices(pat: FacePattern) -> dict[str, float]:
    """The 6-column indices of a face pattern (angle-independent, see geometry.faces)."""
    lay = pat.layout(np.tile([1.0, 0.0], len(pat.points)))
    j = np.concatenate([lay.axes, np.cross(lay.positions / lay.size, lay.axes)], axis=1)
    ind = gdop_indices(j)
    return {"p_gdop": ind.p_gdop, "w_gdop": ind.w_gdop, "gdop": ind.gdop}

