"""A design problem: mount, units, axes, decoding model, objective and constraints, validated.

:class:`DesignProblem` is plain frozen data (picklable, hashable: worker processes rebuild their
compiled functions from it). It knows its parameterisation(s), its closed-form bound and the
structural facts a result must state; it imports no solver backend and reads no file.

Structural decisions, made here once:

* Model 9 needs every squared-rate coefficient to vanish (see :mod:`layout_opt.geometry.faces`). For
  dual units the feasible set is a finite union of angle tori at face points: the problem is split
  into one sub-problem per pattern (orbit representative), ordered by the exact pattern floor. For
  triaxial units it forces r = 0 (every axis of a triad would need a zero where r is non-zero), so
  it is rejected. Single units under model 9 (support patterns of r and u per sensor) are not
  implemented in this version and are rejected with that reason.
* Model 11 assumes u . r = 0: on the sphere that is exactly ``axes: tangent``; other axes are
  rejected (triaxial units cannot satisfy it at all).
* Model 12 with tangent axes: the three squared-rate columns sum to -2 u.r = 0, so Q is
  rank-deficient by construction and its Schur complement does not exist; the effective indices,
  which depend only on span(Q), are those of model 11 (span Q12 = span Q11 there), which is what is
  optimised, and the result says so (``notes``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from .geometry import FacePattern, SphereParameterisation, check_units, face_patterns
from .model import MODELS, gdop_indices, lower_bounds
from .symbolic import EXTRA_TERMS, TERM_NAMES

__all__ = ["DesignProblem", "ProblemError", "SubProblem"]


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
    isolable : (float, float) or None
        "Every single fault isolable": (smallest angle between parity vectors [deg], smallest
        detectability P_ii) as smooth constraints (layout_opt.redundancy.isolability_function).
    mount : str
        Only ``"sphere"`` in this version.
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
    isolable: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", str(self.model))
        object.__setattr__(self, "objective", tuple((str(k), float(w)) for k, w in self.objective))
        object.__setattr__(self, "constraints", tuple((str(k), float(m)) for k, m in self.constraints))
        if self.mount != "sphere":
            raise ProblemError(f"unknown mount {self.mount!r}; this version supports: sphere", key="mount")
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
            if name not in TERM_NAMES:
                raise ProblemError(f"unknown index {name!r}; expected one of {', '.join(TERM_NAMES)}",
                                   key="objective")
            if not (math.isfinite(w) and w > 0):
                raise ProblemError(f"weight of {name} must be a positive number, got {w!r}", key="objective")
        for i, (name, mx) in enumerate(self.constraints):
            if name not in TERM_NAMES:
                raise ProblemError(f"unknown index {name!r}; expected one of {', '.join(TERM_NAMES)}",
                                   key=f"constraints[{i}].index")
            if not (math.isfinite(mx) and mx > 0):
                raise ProblemError(f"max must be a positive number, got {mx!r}", key=f"constraints[{i}].max")
        if self.isolable is not None:
            object.__setattr__(self, "isolable", (float(self.isolable[0]), float(self.isolable[1])))
        self._check_terms()
        self._check_model()

    def _check_terms(self) -> None:
        used = {k for k, _ in self.objective} | {k for k, _ in self.constraints}
        where = "objective" if any(k == "sensitivity" for k, _ in self.objective) else "constraints"
        if "sensitivity" in used and self.sensitivity is None:
            raise ProblemError("the sensitivity term needs a 'sensitivity:' section (error model and excitation)",
                               key=where)
        need = MODELS[self.model].n_unknowns
        if ("worst_failure_gdop" in used or self.isolable is not None) and self.n <= need:
            what = "worst_failure_gdop" if "worst_failure_gdop" in used else "isolable"
            raise ProblemError(
                f"{what} needs redundancy: model {self.model} has {need} unknowns, so n must exceed {need}, "
                f"got n = {self.n}", key="objective" if what == "worst_failure_gdop" else "constraints")
        if self.isolable is not None and not 0 < self.isolable[0] < 90:
            raise ProblemError(f"min_angle_deg must be in (0, 90), got {self.isolable[0]!r}", key="constraints")
        if (used & set(EXTRA_TERMS) or self.isolable is not None) and self.model == "9":
            raise ProblemError(
                "sensitivity, worst_failure_gdop and isolable are not available with model 9 in this version "
                "(its exact face-pattern pieces are searched by their 6-column floors); use model 6, 11 or 12",
                key="model")

    def _check_model(self) -> None:
        m, units, axes = self.model, self.units, self.axes
        if m == "9" and units == "triaxial":
            raise ProblemError(
                "model 9 needs every squared-rate coefficient u_ij r_ij - u.r to vanish, i.e. u and r with "
                "disjoint non-zero coordinates; a triad has a non-zero component along every coordinate "
                "where r is non-zero, so only r = 0 would do (use model 6 or 12 with triaxial units)",
                key="model",
            )
        if m == "9" and units == "single":
            raise ProblemError(
                "model 9 with single units (an enumeration of the support patterns of r and u per sensor) "
                "is not implemented in this version; use dual units (exact face-point enumeration) or "
                "model 6, 11 or 12",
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
        if self.model == "9":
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
        if self.isolable is not None:
            out.append(("isolable", self.isolable))
        return tuple(out)

    @property
    def n_constraint_rows(self) -> int:
        """Rows of c(theta) <= 0: one per epsilon constraint, N + 1 for the isolability constraint."""
        return len(self.constraints) + (self.n + 1 if self.isolable is not None else 0)

    def compile(self, piece: SubProblem):
        """The compiled CasADi functions of one piece (cached per process)."""
        from .symbolic import compile_problem

        return compile_problem(piece.param, piece.model, self.objective, self.constraints, self.extras)

    def term_values(self, layout) -> dict[str, float]:
        """Numpy values of the extra terms used by the objective or constraints, at ``layout``.

        ``sensitivity``: sqrt(w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2) [m/s^2], first-order (analytic);
        ``worst_failure_gdop``: the exact worst effective GDOP after one failure (no surrogate).
        """
        used = {k for k, _ in self.objective} | {k for k, _ in self.constraints}
        out: dict[str, float] = {}
        if "sensitivity" in used:
            from .sensitivity import first_order
            from .symbolic import sensitivity_setup_from_json

            st = sensitivity_setup_from_json(self.sensitivity)
            fo = first_order(layout, st.model, st.errors, st.states)
            wl, wa = st.weights
            out["sensitivity"] = math.sqrt(wl * fo.mse_linear + wa * layout.size**2 * fo.mse_angular)
        if "worst_failure_gdop" in used:
            from .redundancy import single_failure_gdop

            out["worst_failure_gdop"] = float(np.max(single_failure_gdop(layout, self.model)))
        return out

    @property
    def objective_name(self) -> str:
        if len(self.objective) == 1 and self.objective[0][1] == 1.0:
            return self.objective[0][0]
        return "weighted(" + ", ".join(f"{w:g}*{k}^2" for k, w in self.objective) + ")"

    def sphere_param(self) -> SphereParameterisation:
        return SphereParameterisation(self.n, self.size, self.units, self.axes)

    def subproblems(self) -> tuple[SubProblem, ...]:
        """The smooth pieces, in the order a start visits them (increasing floor)."""
        if self.model == "9":
            pieces = []
            for pts in face_patterns(self.n // 2):
                pat = FacePattern(points=pts, size=self.size)
                six = _pattern_indices(pat)
                floor = sum(w * six[k] ** 2 for k, w in self.objective)
                if not math.isfinite(floor):
                    continue  # the 6-column indices are infinite for every angle: not observable
                if any(six[k] > mx for k, mx in self.constraints):
                    continue  # even the 6-column index violates a constraint: infeasible piece
                pieces.append(SubProblem("faces " + " ".join(_FACE_NAMES[c] for c in pts), pat, "9", floor))
            return tuple(sorted(pieces, key=lambda s: s.floor))
        return (SubProblem("sphere", self.sphere_param(), self.compiled_model, -math.inf),)

    # -- certificates ---------------------------------------------------------------------------
    def bound_indices(self) -> dict[str, float]:
        """Closed-form lower bounds of the three indices for |r| <= a and these units."""
        b = lower_bounds(self.n, units="triaxial" if self.units == "triaxial" else "single")
        out = {"p_gdop": b.p_gdop, "w_gdop": b.w_gdop, "gdop": b.gdop}
        # after one failure N - 1 unit axes remain (tr A = N - 1, tr D <= N - 1, and for triads still
        # tr D <= 2N/3): GDOP^2 >= 9/(N-1) + max(9/(N-1), 27/(2N) for triads)
        m = self.n - 1
        tw = 9.0 / m if self.units != "triaxial" else max(9.0 / m, 27.0 / (2 * self.n))
        out["worst_failure_gdop"] = math.sqrt(9.0 / m + tw) if m > 0 else math.inf
        out["sensitivity"] = 0.0  # no closed form: the trivial bound (a sensitivity objective is never certified)
        return out

    def value_of(self, indices: dict[str, float]) -> float:
        """The reported objective value: the index itself for one index, else sum w index^2."""
        if len(self.objective) == 1 and self.objective[0][1] == 1.0:
            return float(indices[self.objective[0][0]])
        return float(sum(w * indices[k] ** 2 for k, w in self.objective))

    def bound(self) -> float:
        """Lower bound of :meth:`value_of` (each term bounded separately; not always attainable); nan when
        the objective has a term without a closed-form bound (sensitivity)."""
        if any(k == "sensitivity" for k, _ in self.objective):
            return math.nan
        return self.value_of(self.bound_indices())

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
            "certify_tol": self.certify_tol,
        }


_FACE_NAMES = ("+x", "-x", "+y", "-y", "+z", "-z")


def _pattern_indices(pat: FacePattern) -> dict[str, float]:
    """The 6-column indices of a face pattern (angle-independent, see geometry.faces)."""
    lay = pat.layout(np.tile([1.0, 0.0], len(pat.points)))
    j = np.concatenate([lay.axes, np.cross(lay.positions / lay.size, lay.axes)], axis=1)
    ind = gdop_indices(j)
    return {"p_gdop": ind.p_gdop, "w_gdop": ind.w_gdop, "gdop": ind.gdop}

