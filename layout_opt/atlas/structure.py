"""The discrete structure of a problem as groups and leaves (:class:`~.bnb.CountSearch`), per mount.

* sphere, single units, model 9: the nine model-9 types (face types +-x, +-y, +-z: r = +-a e_k with u in
  the orthogonal coordinate plane; ring types: r on the great circle orthogonal to e_k with u = e_k), each
  a unit with one angle whose information is a trigonometric polynomial of degree 2
  (:class:`~.groups.TrigGroup`); leaves: the type-count patterns up to the octahedral group, in the
  order of :func:`~layout_opt.geometry.model9.model9_single_patterns` - the problem's own pieces.
* cube: the six faces, each the polytope of its four corners (:class:`~.groups.VertexGroup`); leaves:
  the face-count patterns up to the cube's 48 symmetries - the problem's own pieces.
* plane (board |x| <= a, |y| <= b): the four closed quadrants, each the rectangle of its four vertices;
  leaves: the units per quadrant, up to the board's reflections x -> -x, y -> -y (and x <-> y when a = b).
* cylinder (lateral surface, radius R, height h): the two closed halves z >= 0 and z <= 0, each the
  circles z = 0 and z = +-h/2 (the axial coordinate enters affinely, so the circles carry every maximum,
  :class:`~.groups.CircleGroup`); leaves: units per half, up to z -> -z.

Units: single axes that are free (basis I) or in the mount's plane (cube face, board); rigid units whose
information does not depend on their orientation - triads (aligned or free: P(x) P(x)^T), dual units with
both axes in a fixed plane (P(x) B B^T P(x)^T). Other combinations (dual units with free axes, tangent
axes on the cylinder) have no group structure here: their cells are bounded by the closed form only.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..geometry.mounts import cube_face_patterns
from ..model import observation_matrix
from .bnb import CountSearch
from .dual import objective_columns
from .groups import CircleGroup, TrigGroup, VertexGroup, trig_coefficients

__all__ = ["count_search", "objective_name", "model9_single_groups"]

_EYE = np.eye(3)
_PLANE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}


def objective_name(problem) -> str | None:
    """The objective's index when it is one index with weight 1 (gdop, p_gdop, w_gdop), else None."""
    if len(problem.objective) == 1 and problem.objective[0][1] == 1.0 and problem.objective[0][0] in (
            "gdop", "p_gdop", "w_gdop") and not problem.constraints and problem.isolable is None:
        return problem.objective[0][0]
    return None


def _unit_kind(problem, plane_basis):
    """(basis (3, d), rigid) of the problem's units in a region whose plane has ``plane_basis``; None when the
    units' information depends on an orientation this module cannot bound."""
    u, ax = problem.units, problem.axes
    if u == "single":
        if ax == "free":
            return _EYE, False
        if ax == "tangent" and plane_basis is not None:
            return plane_basis, False
        return None
    if u == "triaxial":
        return _EYE, True  # a triad's information is P P^T whatever its orientation
    if u == "dual" and ax == "tangent" and plane_basis is not None:
        return plane_basis, True
    return None


def model9_single_groups(model: str = "9") -> tuple[TrigGroup, ...]:
    """The nine model-9 sensor types as trigonometric units (see the module docstring)."""
    from ..geometry.model9 import TYPE_NAMES, Model9SinglePattern

    out = []
    for t in range(9):
        pat = Model9SinglePattern((t,), 1.0)

        def info(theta, pat=pat):
            h = observation_matrix(pat.layout(np.array([math.cos(theta), math.sin(theta)])), model)
            return h.T @ h

        out.append(TrigGroup(TYPE_NAMES[t], trig_coefficients(info)))
    return tuple(out)


def count_search(problem) -> CountSearch | None:
    """The :class:`~.bnb.CountSearch` of a problem, or None when it has no group structure here.

    The mount's registry class (``problem.mounting``, :mod:`layout_opt.geometry.registry`) selects its
    builder in :func:`_builders`, by exact class: a variant of a mount (a subclass, e.g. the sphere with a
    symmetry constraint) has pieces of its own and gets no count search unless it registers one.
    """
    obj = objective_name(problem)
    if obj is None or problem.symmetry is not None or problem.min_separation or problem.keep_out:
        return None
    build = _builders().get(type(problem.mounting))
    if build is None:
        return None
    return build(problem, problem.mounting, objective_columns(obj), problem._bound_traces(), problem.compiled_model,
                 problem.n_units)


def _builders() -> dict:
    """Mount registry class -> builder(problem, mount, columns, floor, model, units) of its count search."""
    from ..geometry.registry import Cube, Cylinder, Plane, Sphere, Stack

    return {Sphere: _sphere_search, Cube: _cube_search, Plane: _board_search, Cylinder: _cylinder_search,
            Stack: _stack_search}


def _sphere_search(problem, mount, cols, floor, m, k):
    """Single units under model 9: the type-count patterns (the problem's own pieces)."""
    if problem.model != "9" or problem.units != "single":
        return None
    from ..geometry.model9 import model9_single_patterns, types_of_counts
    from ..geometry.registry import _types_label

    pats = model9_single_patterns(problem.n)
    return CountSearch(model9_single_groups(m), np.array(pats, dtype=int), cols, k, floor,
                       "model-9 type-count pattern",
                       leaf_labels=lambda i: _types_label(types_of_counts(pats[i])), pieces=True)


def _cube_search(problem, mount, cols, floor, m, k):
    """The six faces as corner polytopes; leaves: the face-count patterns (the problem's own pieces)."""
    if problem.max_per_face is not None:
        return None
    groups = []
    for f in range(6):
        axis, sign = f // 2, (1.0 if f % 2 == 0 else -1.0)
        i, j = _PLANE[axis]
        kind = _unit_kind(problem, _EYE[:, [i, j]])
        if kind is None:
            return None
        verts = []
        for si, sj in itertools.product((1.0, -1.0), repeat=2):
            v = np.zeros(3)
            v[axis], v[i], v[j] = sign, si, sj
            verts.append(v)
        groups.append(VertexGroup.of_points(f"face {'+-'[f % 2]}{'xyz'[axis]}", verts, m, basis=kind[0],
                                            rigid=kind[1]))
    pats = cube_face_patterns(k)
    names = ("+x", "-x", "+y", "-y", "+z", "-z")
    return CountSearch(tuple(groups), np.array(pats, dtype=int), cols, k, floor, "cube face-count pattern",
                       leaf_labels=lambda i: "cube faces " + " ".join(
                           f"{names[f]}:{c}" for f, c in enumerate(pats[i]) if c), pieces=True)


def _board_search(problem, mount, cols, floor, m, k):
    """The plain rectangle |x| <= a, |y| <= b (no ``board:`` features): units per closed quadrant."""
    if mount.board is not None:
        return None  # outlines, keep-outs and discrete parts: the board's own pieces and bounds
    beta = problem.half_width / problem.size
    kind = _unit_kind(problem, _EYE[:, [0, 1]])
    if kind is None:
        return None
    groups = []
    signs = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    for sx, sy in signs:
        verts = [np.array([sx * i, sy * beta * j, 0.0]) for i in (0, 1) for j in (0, 1)]
        groups.append(VertexGroup.of_points(f"quadrant x{'+-'[sx < 0]} y{'+-'[sy < 0]}", verts, m,
                                            basis=kind[0], rigid=kind[1]))
    # quadrant permutations of the reflections (order of `signs`): x -> -x, y -> -y, both; x <-> y if a = b
    perms = [(0, 1, 2, 3), (1, 0, 3, 2), (3, 2, 1, 0), (2, 3, 0, 1)]
    if abs(beta - 1) < 1e-12:
        perms += [(0, 3, 2, 1), (2, 1, 0, 3), (1, 2, 3, 0), (3, 0, 1, 2)]
    leaves = _canonical_compositions(k, 4, perms)
    return CountSearch(tuple(groups), leaves, cols, k, floor, "units per board quadrant",
                       leaf_labels=lambda i: "quadrants " + "/".join(str(int(v)) for v in leaves[i]))


def _stack_search(problem, mount, cols, floor, m, k):
    """The two-board stack with continuous axes: units per board face (level), each the polytope of the
    outline's convex hull at its height (a keep-out or a footprint only shrinks the set: the bound still holds);
    leaves up to the mirror z -> -z when it maps the levels onto each other."""
    brd = mount.features()
    if brd is None or brd.part_axes is not None:
        return None  # discrete parts: the board's own pieces and bounds
    kind = _unit_kind(problem, _EYE[:, [0, 1]])
    if kind is None:
        return None
    hull = np.asarray(brd.outline.convex_hull().array, dtype=float) / problem.size
    levels = mount.board_levels()
    groups = tuple(VertexGroup.of_points(f"level {lv.name}", [np.array([x, y, lv.z / problem.size]) for x, y in hull],
                                         m, basis=kind[0], rigid=kind[1]) for lv in levels)
    zs = sorted(lv.z for lv in levels)
    perms = [tuple(range(len(levels)))]
    if len(levels) == 2 and abs(zs[0] + zs[1]) <= 1e-12 * problem.size and _mirror_symmetric(hull):
        perms.append((1, 0))
    leaves = _canonical_compositions(k, len(levels), perms)
    names = [lv.name for lv in levels]
    return CountSearch(groups, leaves, cols, k, floor, "units per board face",
                       leaf_labels=lambda i: "faces " + " ".join(f"{nm}:{int(c)}" for nm, c in zip(names, leaves[i],
                                                                                                       strict=True)))


def _mirror_symmetric(points: np.ndarray) -> bool:
    """Whether the polygon's vertex set is mapped onto itself by (x, y) -> (x, -y) - with the swap of the two
    levels this is the rotation by 180 degrees about the x axis, a symmetry of every unit kind here."""
    a = {(round(float(x), 12), round(float(y), 12)) for x, y in points}
    return a == {(x, -y) for x, y in a}


def _cylinder_search(problem, mount, cols, floor, m, k):
    """The lateral surface: units per closed half z >= 0, z <= 0 (each its two bounding circles)."""
    kind = _unit_kind(problem, None)
    if kind is None:
        return None
    hz = 0.5 * problem.height / problem.size
    groups = []
    for label, zs in (("z >= 0", (0.0, hz)), ("z <= 0", (0.0, -hz))):
        circles = [((0.0, 0.0, z), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 0.0, 2 * math.pi) for z in zs]
        groups.append(CircleGroup.of_circles(f"half {label}", circles, m, basis=kind[0], rigid=kind[1]))
    leaves = _canonical_compositions(k, 2, [(0, 1), (1, 0)])
    return CountSearch(tuple(groups), leaves, cols, k, floor, "units per cylinder half",
                       leaf_labels=lambda i: "halves " + "/".join(str(int(v)) for v in leaves[i]))


def _canonical_compositions(total: int, parts: int, perms) -> np.ndarray:
    """Count vectors of ``parts`` non-negative integers summing to ``total``, one per orbit of the
    permutations (the lexicographically largest member), most balanced first."""
    seen = set()
    for cut in itertools.combinations(range(total + parts - 1), parts - 1):
        c = [b - a - 1 for a, b in zip((-1, *cut), (*cut, total + parts - 1), strict=True)]
        seen.add(max(tuple(c[p] for p in perm) for perm in perms))
    mean = total / parts
    return np.array(sorted(seen, key=lambda c: (sum((v - mean) ** 2 for v in c), tuple(-v for v in c))), dtype=int)
