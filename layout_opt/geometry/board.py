"""Circuit boards: outline, keep-outs, faces, parts with discrete orientations and footprints, stacks.

Coordinates are the board's own, in metres: x, y in the board plane, z along its normal, the origin the body's
reference point (every index is about it). A board (:class:`Board`) has

* an **outline**: a rectangle or a simple polygon (counter-clockwise or not; stored counter-clockwise);
* **keep-outs**: circles (mounting holes, the processor's pad), rectangles (connectors) and polygons, each
  on both faces or on the named ones;
* **faces**: ``top`` (z = +t/2) and/or ``bottom`` (z = -t/2) for thickness t; a part on the bottom face is
  turned over about the board's x axis;
* optional **parts**: the part's sensing axes in its own frame as its datasheet gives them (``part_axes``:
  alternatives, e.g. an x-axis part or a z-axis part), turned about its face normal by one of
  ``orientations`` [deg]; a part's axes on the board are ``F R_z(theta) u_part`` with F = I on the top
  face and F = diag(1, -1, -1) on the bottom face (theta measured about the part's own normal);
* an optional **footprint** w x l [m] per part and a ``clearance`` [m] that footprints keep from each
  other and from keep-outs.

The two-board stack (:class:`~layout_opt.geometry.registry.Stack`) is two such boards, identical, parallel,
mid-planes at z = -s/2 and +s/2 (``spacing`` s). Where a unit may sit is a **level**: a (board, face) pair
at its height z.

Discrete choices are pieces. Units are identical, so a piece is a count vector over the *slots* (level,
axis class): an axis class is a set of (part, orientation) choices giving the same axes up to sign and order
(the information of a unit does not see either), e.g. an x-axis part at 0 and 180 deg. Count vectors are
enumerated up to the mount's symmetry (the signed axis permutations of x, y and the mirror z -> -z that map
the outline, keep-outs, levels, footprint and axis classes to themselves, when every objective term is a
rotation-invariant index), ordered by an exact lower bound (floor) per piece, lowest first; ``max_pieces``
of them are searched and the notes say which floor the rest start at.

Constraint rows c(X) <= 0 (X = r / a, one function of the layout, the same for every piece; a unit's level is
read from its height, so rows of a face-specific keep-out are -1 on the other faces):

* **outline keep-in**: the centres stay in the outline's bounding box shrunk by the footprint (box bounds: for a
  rectangle outline that is all, exact: the footprint touches the edge at the bound); a convex polygon adds one
  linear row per edge not on that box, n.q + h(n) - b <= 0 with h(n) the footprint's support; a non-convex
  outline is its convex hull (keep-in rows) minus its pockets, which are keep-outs (exact decomposition, no
  approximation).
* **keep-outs**: clearance - sd(q) <= 0 with sd the exact signed distance to the keep-out grown by the
  footprint (Minkowski sum; a convex polygon stays a polygon, a circle against a rectangular footprint is the
  distance from the circle's centre to the footprint minus the radius). For a convex polygon, sd is max_i
  (n_i . q - b_i) inside and in the edge regions and |q - v| in the vertex region of v: C^1 and piecewise
  C^2 on the feasible side, no smoothing. A non-convex keep-out is split into convex parts (ear clipping,
  merged where the union stays convex): outside each part is outside the union. The clearance is at least
  ``MIN_CLEARANCE`` a, which keeps every active row away from a vertex where |q - v| has no derivative.
* **footprints**: two parts on the same level keep their footprints ``clearance`` apart: the signed distance
  of q_k - q_l to the rectangle of half-sides h_k + h_l (exact for axis-parallel footprints).

With orientations in 90-degree steps a w x l footprint is taken as the square of side max(w, l) (it covers
both turns; exact for square parts); with other angles the square of side sqrt(w^2 + l^2); without
orientations (continuous axes) or with multiples of 180 deg only, w x l itself.

Bounds (what a flat or stacked array can reach, :func:`board_bounds`). With J = [u, x x u] (x = r / a),
A = sum u u^T, D = sum (x x u)(x x u)^T: gdop^2 >= tr A^-1 + tr D^-1 (the diagonal blocks of M^-1 dominate A^-1
and D^-1), tr A^-1 >= sum_j 1 / A_jj and tr D^-1 >= sum_j 1 / D_jj >= 1 / D_33 + max(1 / D_11 + 1 / D_22,
4 / (D_11 + D_22)). For a sensor with axis u at height z and |x| <= X, |y| <= Y, |(x, y)| <= rho:

    D_11 = (y u_z - z u_y)^2,  D_22 = (z u_x - x u_z)^2,  D_33 = (x u_y - y u_x)^2 <= rho^2 (1 - u_z^2).

In-plane rotation rate needs in-plane axes with in-plane arms, in-plane angular acceleration needs
out-of-plane axes (u_z) with in-plane arms, or in-plane axes with out-of-plane arms (z): on a flat board
(z = 0) the out-of-plane share u_z^2 serves both alpha_x, alpha_y and f_z, and the in-plane share f_x, f_y
and alpha_z, which the sphere's isotropic optimum never has to trade. Per piece (fixed axes) A is exact and
each D_jj is bounded by its largest value over the centre box; with continuous axes the sums
(sum u_x^2, sum u_y^2, sum u_z^2) = (alpha, beta, gamma) are free with alpha + beta + gamma = N and
Cauchy-Schwarz gives D_11 <= (Y sqrt gamma + h sqrt beta)^2, D_22 <= (X sqrt gamma + h sqrt alpha)^2,
D_33 <= min((X sqrt beta + Y sqrt alpha)^2, rho^2 (alpha + beta)) (h = the largest |z| / a); the bound is
minimised over the simplex by interval branch and bound (every term decreases in each of alpha, beta,
gamma, so the value at a cell's upper corner bounds the cell: a proof, not a sample). Triads: A = (N/3) I,
D_11 <= sum (Y^2 + z^2), D_22 <= sum (X^2 + z^2), D_33 <= sum min(X^2 + Y^2, rho^2). Models 9, 11, 12 only
remove information (their Schur complement is below model 6's), so these bound every model. The sphere-type
bound with the bounding radius R holds too; the problem's bound is the larger of the two.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..model import Layout
from .mounts import _axis_params, _Mounted
from .sphere import _Ops
from .units import UNIT_SIZES, check_units

__all__ = ["Polygon", "KeepOut", "Board", "Level", "AxisClass", "BoardParameterisation", "BoardRows",
           "BoardSketch", "TopView", "board_pieces", "board_bounds", "rectangle", "MIN_CLEARANCE"]

MIN_CLEARANCE = 1e-4  # smallest clearance of a keep-out or footprint row, relative to a (see the module notes)
_ZTOL = 1e-9  # two heights closer than this (relative to a) are the same level
MAX_PATTERNS = 500_000  # count vectors over the slots, at most (before symmetry reduction)


# ---------------------------------------------------------------------------------------------------
# plane geometry
# ---------------------------------------------------------------------------------------------------
def _cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _segments_cross(p1, p2, q1, q2) -> bool:
    """Proper or touching intersection of segments p1p2 and q1q2 (shared endpoints excluded by the caller)."""
    d1 = _cross2(np.subtract(q2, q1), np.subtract(p1, q1))
    d2 = _cross2(np.subtract(q2, q1), np.subtract(p2, q1))
    d3 = _cross2(np.subtract(p2, p1), np.subtract(q1, p1))
    d4 = _cross2(np.subtract(p2, p1), np.subtract(q2, p1))
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return False


@dataclass(frozen=True)
class Polygon:
    """A simple polygon, vertices counter-clockwise [m] (the closing vertex not repeated)."""

    vertices: tuple[tuple[float, float], ...]

    @classmethod
    def of(cls, points) -> Polygon:
        """The polygon of ``points`` ((k, 2), either orientation); ValueError saying what is wrong."""
        pts = [tuple(float(v) for v in p) for p in points]
        if len(pts) >= 2 and np.allclose(pts[0], pts[-1]):
            pts = pts[:-1]
        if len(pts) < 3:
            raise ValueError(f"a polygon needs at least 3 vertices, got {len(pts)}")
        if any(len(p) != 2 or not all(math.isfinite(v) for v in p) for p in pts):
            raise ValueError("every polygon vertex must be two finite numbers [x, y]")
        arr = np.array(pts)
        scale = float(np.max(np.abs(arr))) or 1.0
        k = len(pts)
        for i in range(k):
            if np.linalg.norm(arr[i] - arr[(i + 1) % k]) <= 1e-12 * scale:
                raise ValueError(f"polygon vertices {i} and {(i + 1) % k} coincide")
        for i in range(k):
            for j in range(i + 1, k):
                if j == i + 1 or (i == 0 and j == k - 1):
                    continue
                if _segments_cross(arr[i], arr[(i + 1) % k], arr[j], arr[(j + 1) % k]):
                    raise ValueError(f"the polygon's edges {i} and {j} cross (it must be simple)")
        area2 = float(np.sum(arr[:, 0] * np.roll(arr[:, 1], -1) - np.roll(arr[:, 0], -1) * arr[:, 1]))
        if abs(area2) <= 1e-12 * scale * scale:
            raise ValueError("the polygon has zero area")
        if area2 < 0:
            pts = pts[::-1]
        return cls(tuple(pts))

    @property
    def array(self) -> np.ndarray:
        return np.array(self.vertices, dtype=float)

    @property
    def area(self) -> float:
        a = self.array
        return 0.5 * float(np.sum(a[:, 0] * np.roll(a[:, 1], -1) - np.roll(a[:, 0], -1) * a[:, 1]))

    @property
    def perimeter(self) -> float:
        a = self.array
        return float(np.sum(np.linalg.norm(a - np.roll(a, -1, axis=0), axis=1)))

    def bbox(self) -> tuple[float, float, float, float]:
        a = self.array
        return float(a[:, 0].min()), float(a[:, 0].max()), float(a[:, 1].min()), float(a[:, 1].max())

    @property
    def is_convex(self) -> bool:
        a = self.array
        k = len(a)
        return all(_cross2(a[(i + 1) % k] - a[i], a[(i + 2) % k] - a[(i + 1) % k]) >= -1e-15 for i in range(k))

    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """Outward unit normals (k, 2) and offsets (k,) of a convex polygon: inside iff n . q <= b for all."""
        a = self.array
        e = np.roll(a, -1, axis=0) - a
        n = np.column_stack([e[:, 1], -e[:, 0]])
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return n, np.einsum("ij,ij->i", n, a)

    def contains(self, q, tol: float = 0.0) -> np.ndarray:
        """Points (M, 2) inside or within ``tol`` of the polygon (even-odd rule, plus the distance test)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        a = self.array
        b = np.roll(a, -1, axis=0)
        inside = np.zeros(len(q), dtype=bool)
        for p0, p1 in zip(a, b, strict=True):
            cond = (p0[1] > q[:, 1]) != (p1[1] > q[:, 1])
            with np.errstate(divide="ignore", invalid="ignore"):
                xint = p0[0] + (q[:, 1] - p0[1]) * (p1[0] - p0[0]) / (p1[1] - p0[1])
            inside ^= cond & (q[:, 0] < xint)
        if tol > 0:
            inside |= self.boundary_distance(q) <= tol
        return inside

    def boundary_distance(self, q) -> np.ndarray:
        """Distance of points (M, 2) to the polygon's boundary [m]."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        a = self.array
        b = np.roll(a, -1, axis=0)
        e = b - a
        t = np.clip(np.einsum("mij,ij->mi", q[:, None, :] - a[None], e) / np.sum(e * e, axis=1), 0, 1)
        near = a[None] + t[:, :, None] * e[None]
        return np.min(np.linalg.norm(q[:, None, :] - near, axis=2), axis=1)

    def signed_distance(self, q) -> np.ndarray:
        """Signed distance of points (M, 2): negative inside [m]."""
        d = self.boundary_distance(q)
        return np.where(self.contains(q), -d, d)

    def convex_hull(self) -> Polygon:
        pts = sorted(set(self.vertices))

        def half(seq):
            out: list = []
            for p in seq:
                while len(out) >= 2 and _cross2(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                    out.pop()
                out.append(p)
            return out

        lower, upper = half(pts), half(pts[::-1])
        return Polygon(tuple(lower[:-1] + upper[:-1]))

    def convex_parts(self) -> tuple[Polygon, ...]:
        """Convex polygons whose union is this polygon (ear-clipping triangles, merged while convex)."""
        if self.is_convex:
            return (self,)
        verts = list(range(len(self.vertices)))
        a = self.array
        tris = []
        guard = 0
        while len(verts) > 3 and guard < 10_000:
            guard += 1
            for i in range(len(verts)):
                i0, i1, i2 = verts[i - 1], verts[i], verts[(i + 1) % len(verts)]
                if _cross2(a[i1] - a[i0], a[i2] - a[i1]) <= 1e-18:
                    continue  # reflex or flat: not an ear
                tri = Polygon((tuple(a[i0]), tuple(a[i1]), tuple(a[i2])))
                others = [v for v in verts if v not in (i0, i1, i2)]
                # no other vertex in the closed triangle (one on its diagonal would make the cut touch the boundary)
                scale = float(np.max(np.abs(a))) or 1.0
                if others and np.any(tri.contains(a[others], tol=1e-12 * scale)):
                    continue
                tris.append([i0, i1, i2])
                verts.pop(i)
                break
            else:  # pragma: no cover - a simple polygon always has an ear
                raise ValueError("ear clipping failed (is the polygon simple?)")
        tris.append(verts)
        # merge neighbours sharing an edge while the union stays convex (Hertel-Mehlhorn)
        parts = [list(t) for t in tris]
        merged = True
        while merged:
            merged = False
            for i, j in itertools.combinations(range(len(parts)), 2):
                u = _merge(parts[i], parts[j])
                if u is not None and Polygon(tuple(tuple(a[v]) for v in u)).is_convex:
                    parts[i] = u
                    parts.pop(j)
                    merged = True
                    break
        return tuple(Polygon(tuple(tuple(map(float, a[v])) for v in p)) for p in parts)

    def pockets(self) -> tuple[Polygon, ...]:
        """The regions of the convex hull outside the polygon (each a simple polygon)."""
        if self.is_convex:
            return ()
        hull = set(self.convex_hull().vertices)
        idx = [i for i, v in enumerate(self.vertices) if v in hull]
        k = len(self.vertices)
        out = []
        for a, b in zip(idx, idx[1:] + [idx[0] + k], strict=True):
            if b - a > 1:
                chain = [self.vertices[i % k] for i in range(a, b + 1)]
                out.append(Polygon.of(chain))
        return tuple(out)

    def mapped(self, g: np.ndarray) -> Polygon:
        """The image under a 2 x 2 orthogonal map (orientation restored)."""
        return Polygon.of(self.array @ np.asarray(g).T)

    def same_as(self, other: Polygon, tol: float) -> bool:
        """Same vertex cycle (up to the starting vertex) within ``tol``."""
        a, b = self.array, other.array
        if a.shape != b.shape:
            return False
        return any(np.max(np.abs(np.roll(b, s, axis=0) - a)) <= tol for s in range(len(a)))

    def polyline(self) -> np.ndarray:
        a = self.array
        return np.vstack([a, a[:1]])


def _merge(p: list[int], q: list[int]) -> list[int] | None:
    """The union polygon of two vertex cycles sharing exactly one edge (None otherwise)."""
    ep = {(p[i], p[(i + 1) % len(p)]) for i in range(len(p))}
    shared = [(a, b) for (a, b) in ((q[i], q[(i + 1) % len(q)]) for i in range(len(q))) if (b, a) in ep]
    if len(shared) != 1:
        return None
    a, b = shared[0]  # q goes a -> b, p goes b -> a
    i = p.index(b)
    p_rot = p[i:] + p[:i]  # starts at b, ends at a
    j = q.index(a)
    q_rot = q[j:] + q[:j]  # starts at a, then b
    return p_rot + q_rot[2:]


def rectangle(center, size) -> Polygon:
    """The axis-parallel rectangle of ``size`` (width along x, length along y) [m] about ``center``."""
    cx, cy = (float(v) for v in center)
    w, h = (float(v) for v in size)
    if not (w > 0 and h > 0):
        raise ValueError(f"a rectangle needs a positive width and length, got {size!r}")
    return Polygon(((cx - w / 2, cy - h / 2), (cx + w / 2, cy - h / 2), (cx + w / 2, cy + h / 2),
                    (cx - w / 2, cy + h / 2)))


# ---------------------------------------------------------------------------------------------------
# the board
# ---------------------------------------------------------------------------------------------------
FACES = ("top", "bottom")


@dataclass(frozen=True)
class KeepOut:
    """A region no part may touch: ``kind`` circle (``center``, ``radius``) or rectangle / polygon (``polygon``),
    on the faces ``faces`` (default both)."""

    kind: str
    center: tuple[float, float] | None = None
    radius: float | None = None
    polygon: Polygon | None = None
    faces: tuple[str, ...] = FACES
    label: str = ""

    def __post_init__(self) -> None:
        if self.kind not in ("circle", "rectangle", "polygon"):
            raise ValueError(f"unknown keep-out kind {self.kind!r}")
        if self.kind == "circle" and not (self.radius and self.radius > 0 and self.center is not None):
            raise ValueError("a circular keep-out needs a center [x, y] and a radius > 0")
        if self.kind != "circle" and self.polygon is None:
            raise ValueError(f"a {self.kind} keep-out needs its polygon")
        if not self.faces or any(f not in FACES for f in self.faces):
            raise ValueError(f"keep-out faces must be a non-empty subset of {FACES}, got {self.faces!r}")

    def parts(self) -> tuple[Polygon, ...]:
        return () if self.kind == "circle" else self.polygon.convex_parts()

    def polyline(self, k: int = 48) -> np.ndarray:
        if self.kind == "circle":
            t = np.linspace(0, 2 * np.pi, k + 1)
            return np.column_stack([self.center[0] + self.radius * np.cos(t), self.center[1] + self.radius * np.sin(t)])
        return self.polygon.polyline()

    def signed_distance(self, q: np.ndarray) -> np.ndarray:
        """Signed distance of points (M, 2) from the region [m] (negative inside)."""
        q = np.atleast_2d(q)
        if self.kind == "circle":
            return np.linalg.norm(q - np.asarray(self.center), axis=1) - self.radius
        return self.polygon.signed_distance(q)

    def mapped(self, g2: np.ndarray, flip: bool) -> KeepOut:
        faces = tuple(sorted({("bottom" if f == "top" else "top") if flip else f for f in self.faces},
                             key=FACES.index))
        if self.kind == "circle":
            c = tuple(float(v) for v in np.asarray(g2) @ np.asarray(self.center))
            return KeepOut("circle", center=c, radius=self.radius, faces=faces, label=self.label)
        return KeepOut(self.kind, polygon=self.polygon.mapped(g2), faces=faces, label=self.label)

    def same_as(self, other: KeepOut, tol: float) -> bool:
        if set(self.faces) != set(other.faces) or (self.kind == "circle") != (other.kind == "circle"):
            return False
        if self.kind == "circle":
            return (abs(self.radius - other.radius) <= tol
                    and np.max(np.abs(np.subtract(self.center, other.center))) <= tol)
        return self.polygon.same_as(other.polygon, tol)

    def to_dict(self) -> dict:
        if self.kind == "circle":
            shape = {"circle": {"center": list(self.center), "radius": self.radius}}
        else:
            shape = {"polygon": [list(v) for v in self.polygon.vertices]}
        return {**shape, "faces": list(self.faces)}


@dataclass(frozen=True)
class Level:
    """Where a unit may sit: board ``board`` (0 = the only one or the lower, 1 = the upper), face ``face``, at
    height ``z`` [m]; ``flip`` for a bottom face (the part turned over about the board's x axis)."""

    name: str
    board: int
    face: str
    z: float

    @property
    def flip(self) -> bool:
        return self.face == "bottom"

    @property
    def frame(self) -> np.ndarray:
        """F: part frame -> board frame at this level (before the orientation turn)."""
        return np.diag([1.0, -1.0, -1.0]) if self.flip else np.eye(3)


def _rz(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    # round exact quarter turns so that classes compare exactly
    c, s = (round(c) if abs(c - round(c)) < 1e-15 else c), (round(s) if abs(s - round(s)) < 1e-15 else s)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class AxisClass:
    """One axis class at a level: the axes (k x 3, board frame) of its first member and every (part, deg) in it."""

    axes: tuple[tuple[float, float, float], ...]
    members: tuple[tuple[int, float], ...]

    @property
    def part(self) -> int:
        return self.members[0][0]

    @property
    def orientation(self) -> float:
        return self.members[0][1]

    @property
    def label(self) -> str:
        return f"p{self.part}@{self.orientation:g}"


def _axis_key(axes: np.ndarray, ndigits: int = 9) -> tuple:
    """Axes up to sign and order (what a unit's information sees)."""
    out = []
    for u in np.asarray(axes, dtype=float):
        j = int(np.argmax(np.abs(u) > 1e-12))  # first non-zero component positive
        v = u if u[j] > 0 else -u
        out.append(tuple(round(float(x), ndigits) + 0.0 for x in v))
    return tuple(sorted(out))


@dataclass(frozen=True)
class Board:
    """One board's features (see the module docstring); lengths in metres.

    Attributes
    ----------
    outline : Polygon or None
        None: the mount's rectangle |x| <= a, |y| <= b (``size``, ``half_width``).
    outline_kind : str
        ``rectangle`` (box bounds) or ``polygon``.
    keep_outs : tuple of KeepOut
    faces : tuple of str
        ``("top",)``, ``("bottom",)`` or both.
    thickness : float
        t [m]; faces at z = +-t/2 (required > 0 for two faces).
    part_axes : tuple or None
        Allowed part axis sets in the part frame (each k unit 3-vectors), None for continuous axes.
    orientations : tuple of float
        Turns about the face normal [deg] (with ``part_axes``).
    footprint : (w, l) or None
        Part footprint [m] (width along the part's x, length along its y).
    clearance : float
        Gap [m] footprints keep from each other and from keep-outs (at least ``MIN_CLEARANCE`` a is used).
    """

    outline: Polygon | None = None
    outline_kind: str = "rectangle"
    keep_outs: tuple[KeepOut, ...] = ()
    faces: tuple[str, ...] = ("top",)
    thickness: float = 0.0
    part_axes: tuple[tuple[tuple[float, float, float], ...], ...] | None = None
    orientations: tuple[float, ...] = (0.0,)
    footprint: tuple[float, float] | None = None
    clearance: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "faces", tuple(self.faces))
        object.__setattr__(self, "orientations", tuple(float(v) for v in self.orientations))
        if not self.faces or any(f not in FACES for f in self.faces) or len(set(self.faces)) != len(self.faces):
            raise ValueError(f"faces must be top, bottom or both, got {list(self.faces)!r}")
        if not (self.thickness >= 0 and math.isfinite(self.thickness)):
            raise ValueError(f"thickness must be a non-negative length [m], got {self.thickness!r}")
        if len(self.faces) == 2 and not self.thickness > 0:
            raise ValueError("both faces need the board's thickness: t > 0 [m] (the faces are at z = +-t/2)")
        if self.outline_kind not in ("rectangle", "polygon"):
            raise ValueError(f"unknown outline kind {self.outline_kind!r}")
        if self.footprint is not None and not all(v > 0 and math.isfinite(v) for v in self.footprint):
            raise ValueError(f"a footprint is a positive width and length [m], got {list(self.footprint)!r}")
        if not (self.clearance >= 0 and math.isfinite(self.clearance)):
            raise ValueError(f"clearance must be a non-negative length [m], got {self.clearance!r}")
        if not self.orientations or len(set(self.orientations)) != len(self.orientations):
            raise ValueError(f"orientations must be distinct angles [deg], got {list(self.orientations)!r}")
        if self.part_axes is not None:
            sets = []
            for a in self.part_axes:
                u = np.asarray(a, dtype=float)
                if u.ndim != 2 or u.shape[1] != 3 or not np.all(np.linalg.norm(u, axis=1) > 0):
                    raise ValueError("every part axis set is a list of non-zero 3-vectors")
                u = u / np.linalg.norm(u, axis=1, keepdims=True)
                if np.max(np.abs(u @ u.T - np.eye(len(u)))) > 1e-6:
                    raise ValueError("the axes of a part must be mutually orthogonal")
                sets.append(tuple(tuple(float(x) for x in v) for v in u))
            object.__setattr__(self, "part_axes", tuple(sets))
        elif self.orientations != (0.0,):
            raise ValueError("orientations turn the part's datasheet axes: give part_axes too")

    def with_outline(self, outline: Polygon, kind: str) -> Board:
        return Board(outline=outline, outline_kind=kind, keep_outs=self.keep_outs, faces=self.faces,
                     thickness=self.thickness, part_axes=self.part_axes, orientations=self.orientations,
                     footprint=self.footprint, clearance=self.clearance)

    # -- derived geometry -----------------------------------------------------------------------
    def half_extents(self) -> tuple[float, float]:
        """Half-sides (hx, hy) [m] of the footprint rectangle the rows use (module docstring)."""
        if self.footprint is None:
            return 0.0, 0.0
        w, ell = self.footprint
        turns = [o % 180.0 for o in self.orientations] if self.part_axes is not None else [0.0]
        if all(abs(t) < 1e-9 or abs(t - 180) < 1e-9 for t in turns):
            return w / 2, ell / 2
        if all(min(abs(t - 90), abs(t), abs(t - 180)) < 1e-9 for t in turns):
            return max(w, ell) / 2, max(w, ell) / 2
        d = math.hypot(w, ell)
        return d / 2, d / 2

    def centre_box(self) -> tuple[float, float, float, float]:
        """(x0, x1, y0, y1) [m]: the box the part centres stay in (the outline's box shrunk by the footprint)."""
        x0, x1, y0, y1 = self.outline.bbox()
        hx, hy = self.half_extents()
        return x0 + hx, x1 - hx, y0 + hy, y1 - hy

    def keep_in(self) -> Polygon | None:
        """The convex polygon of the keep-in rows (None for a rectangle outline: box bounds)."""
        if self.outline_kind == "rectangle":
            return None
        return self.outline if self.outline.is_convex else self.outline.convex_hull()

    def keep_in_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """Outward normals (r, 2) and offsets (r,) [m] of the keep-in rows: the hull's edges, except those on the
        outline's bounding box, which the box bounds of the centres already impose (two rows with parallel
        gradients would make the active set degenerate)."""
        poly = self.keep_in()
        if poly is None:
            return np.zeros((0, 2)), np.zeros(0)
        nrm, off = poly.halfplanes()
        x0, x1, y0, y1 = self.outline.bbox()
        box = {(1.0, 0.0): x1, (-1.0, 0.0): -x0, (0.0, 1.0): y1, (0.0, -1.0): -y0}
        scale = max(abs(x0), abs(x1), abs(y0), abs(y1))
        keep = []
        for i, (nv, b) in enumerate(zip(nrm, off, strict=True)):
            key = tuple(float(round(v)) for v in nv) if np.allclose(np.abs(nv), np.round(np.abs(nv)), atol=1e-12) \
                else None
            if key in box and abs(b - box[key]) <= 1e-12 * scale:
                continue
            keep.append(i)
        return nrm[keep], off[keep]

    def all_keep_outs(self) -> tuple[KeepOut, ...]:
        """The keep-outs and, for a non-convex outline, its pockets (keep-outs on every face)."""
        pockets = tuple(KeepOut("polygon", polygon=p, label=f"outline pocket {i + 1}")
                        for i, p in enumerate(self.outline.pockets())) if self.outline_kind == "polygon" else ()
        return self.keep_outs + pockets

    def levels(self, spacing: float | None = None) -> tuple[Level, ...]:
        """Every level: one board at z = 0 (``spacing`` None) or two at z = -s/2 and +s/2."""
        boards = [(0, 0.0, "")] if spacing is None else [(0, -spacing / 2, "lower "), (1, spacing / 2, "upper ")]
        out = []
        for b, z0, prefix in boards:
            for f in self.faces:
                z = z0 + (self.thickness / 2 if f == "top" else -self.thickness / 2)
                out.append(Level(f"{prefix}{f}", b, f, z))
        return tuple(out)

    def classes(self, level: Level, units: str) -> tuple[AxisClass, ...]:
        """The axis classes at a level (part_axes turned by every orientation, merged up to sign and order)."""
        if self.part_axes is None:
            return ()
        k = UNIT_SIZES[units]
        seen: dict[tuple, list] = {}
        for p, a in enumerate(self.part_axes):
            if len(a) != k:
                raise ValueError(f"part_axes[{p}] has {len(a)} axes, {units} units need {k}")
            for deg in self.orientations:
                u = (level.frame @ _rz(deg) @ np.asarray(a, dtype=float).T).T
                u = np.where(np.abs(u) < 1e-15, 0.0, u) + 0.0
                key = _axis_key(u)
                if key not in seen:
                    seen[key] = [tuple(tuple(float(x) for x in v) for v in u), []]
                seen[key][1].append((p, deg))
        return tuple(AxisClass(axes, tuple(members)) for axes, members in seen.values())

    def to_dict(self) -> dict:
        out: dict = {}
        if self.outline_kind == "polygon":
            out["outline"] = {"polygon": [list(v) for v in self.outline.vertices]}
        elif self.outline is not None:
            x0, x1, y0, y1 = self.outline.bbox()
            out["outline"] = {"rectangle": {"center": [(x0 + x1) / 2, (y0 + y1) / 2], "size": [x1 - x0, y1 - y0]}}
        out["keep_out"] = [k.to_dict() for k in self.keep_outs]
        out["faces"] = list(self.faces)
        out["thickness"] = self.thickness
        if self.part_axes is not None:
            out["part_axes"] = [[list(v) for v in a] for a in self.part_axes]
            out["orientations"] = list(self.orientations)
        if self.footprint is not None:
            out["footprint"] = list(self.footprint)
        out["clearance"] = self.clearance
        return out


# ---------------------------------------------------------------------------------------------------
# the parameterisation of one piece
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BoardParameterisation(_Mounted):
    """Units on a board's levels; unit k at height ``z[k]`` [m] with fixed axes ``unit_axes[k]`` (k x 3,
    board frame) or continuous axes of kind ``axes`` (``unit_axes`` None; ``tangent`` = in the board plane).

    theta per unit: (x / a, y / a) in the centre box (box bounds, the outline's edges for a rectangle), then
    the axis vectors of the continuous case (as on the plane). ``slots`` names each unit's level and class for
    the layout's metadata.
    """

    n: int
    size: float
    units: str
    axes: str
    z: tuple[float, ...]
    box: tuple[float, float, float, float]
    unit_axes: tuple | None = None
    slots: tuple[tuple[str, int, float], ...] = field(default=(), compare=True)  # (level name, part, deg) per unit
    region: Polygon | None = None  # random starts: centres inside this outline ...
    avoid: tuple = ()  # ... and outside these keep-outs (on the unit's face)

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        if len(self.z) != self.n_points:
            raise ValueError(f"z needs one height per unit ({self.n_points}), got {len(self.z)}")
        x0, x1, y0, y1 = self.box
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"the centre box {self.box!r} is empty (the footprint does not fit the outline)")
        if self.unit_axes is not None and len(self.unit_axes) != self.n_points:
            raise ValueError("unit_axes needs one axis set per unit")

    @property
    def axis_params(self) -> int:
        return 0 if self.unit_axes is not None else _axis_params(self.units, self.axes)

    def _pos_bounds(self, k: int):
        x0, x1, y0, y1 = self.box
        a = self.size
        return [x0 / a, y0 / a], [x1 / a, y1 / a]

    def _point(self, ops, k, p):
        zk = self.z[k] / self.size
        x = ops.ca.vertcat(p[0], p[1], ops.ca.SX(zk)) if ops.symbolic else np.array([p[0], p[1], zk])
        return x, ops.const([0.0, 0.0, 1.0])

    def _map(self, theta, ops: _Ops):
        if self.unit_axes is None:
            return super()._map(theta, ops)
        xs, us = [], []
        q = self.per_point
        for k in range(self.n_points):
            x, _ = self._point(ops, k, theta[q * k: q * k + 2])
            for u in self.unit_axes[k]:
                xs.append(x)
                us.append(ops.const(list(u)))
        return xs, us

    def _invert(self, x: np.ndarray, k: int, tol: float) -> np.ndarray:
        lo, hi = self._pos_bounds(k)
        zk = self.z[k] / self.size
        if abs(x[2] - zk) > tol:
            raise ValueError(f"unit {k + 1} at z = {x[2] * self.size:.6g} m is not on its level z = {self.z[k]:.6g} m")
        if not all(lo[i] - tol <= x[i] <= hi[i] + tol for i in range(2)):
            raise ValueError(f"unit {k + 1} at {x * self.size} is outside the board's centre box")
        return np.clip(x[:2], lo, hi)

    def layout(self, theta: np.ndarray, *, name: str = "optimised", meta: dict | None = None) -> Layout:
        """The layout, with each unit's level, part and orientation under ``meta.board``."""
        meta = dict(meta or {})
        if self.slots:
            inner = dict(meta.get("meta", {}))
            inner["board"] = {"units": [{"level": lv, **({"part": p, "orientation_deg": d} if p >= 0 else {})}
                                        for lv, p, d in self.slots]}
            meta["meta"] = inner
        pos, ax = self.arrays(theta)
        return Layout(name=name, size=self.size, positions=pos, axes=ax, meta=meta)

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """Centres uniform in the centre box, redrawn (up to 200 times) until inside the outline and outside the
        keep-outs of their face; axes from normal vectors (normalised)."""
        theta = self.normalise(super().random(rng))
        q = self.per_point
        x0, x1, y0, y1 = self.box
        for k in range(self.n_points):
            face = self.slots[k][0].split()[-1] if self.slots else "top"
            for _ in range(200):
                c = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1)])
                inside = self.region is None or bool(self.region.contains(c[None])[0])
                clear = all(ko.signed_distance(c[None])[0] > 0 for ko in self.avoid if face in ko.faces)
                if inside and clear:
                    break
            theta[q * k: q * k + 2] = c / self.size
        return theta


# ---------------------------------------------------------------------------------------------------
# pieces, symmetry and floors
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Slot:
    """A (level, axis class) pair; ``cls`` None for continuous axes."""

    level: int
    cls: AxisClass | None

    def label(self, levels) -> str:
        name = levels[self.level].name.replace(" ", ".")
        return name if self.cls is None else f"{name}/{self.cls.label}"


def board_slots(board: Board, levels: tuple[Level, ...], units: str) -> tuple[Slot, ...]:
    out = []
    for i, lv in enumerate(levels):
        if board.part_axes is None:
            out.append(Slot(i, None))
        else:
            out.extend(Slot(i, c) for c in board.classes(lv, units))
    return tuple(out)


def _compositions(m: int, s: int):
    """Every count vector of m units over s slots (stars and bars), as an (P, s) int array."""
    rows = []
    for bars in itertools.combinations(range(m + s - 1), s - 1):
        prev, row = -1, []
        for b in bars:
            row.append(b - prev - 1)
            prev = b
        row.append(m + s - 2 - prev)
        rows.append(row)
    return np.array(rows, dtype=int).reshape(-1, s)


_SIGNED_PERMS = tuple(np.array(g, dtype=float) for g in (
    [[1, 0], [0, 1]], [[-1, 0], [0, 1]], [[1, 0], [0, -1]], [[-1, 0], [0, -1]],
    [[0, 1], [1, 0]], [[0, -1], [1, 0]], [[0, 1], [-1, 0]], [[0, -1], [-1, 0]]))


def board_symmetries(board: Board, levels: tuple[Level, ...], slots: tuple[Slot, ...], *, tol: float) \
        -> list[np.ndarray]:
    """Slot permutations of the mount's symmetries (the identity first): signed permutations of x, y
    combined with z -> -z that map outline, keep-outs, footprint, levels and axis classes onto themselves."""
    perms = []
    hx, hy = board.half_extents()
    for g2, sz in itertools.product(_SIGNED_PERMS, (1.0, -1.0)):
        g = np.eye(3)
        g[:2, :2] = g2
        g[2, 2] = sz
        if abs(g2[0, 1]) > 0 and abs(hx - hy) > tol:
            continue  # a non-square footprint is not mapped onto itself by x <-> y
        if not board.outline.mapped(g2).same_as(board.outline, tol):
            continue
        flip = sz < 0
        kos = board.keep_outs
        if not all(any(k.mapped(g2, flip).same_as(o, tol) for o in kos) for k in kos):
            continue
        # levels: z -> sz z, a top face becomes a bottom face under the mirror
        lmap = []
        for lv in levels:
            face = ("bottom" if lv.face == "top" else "top") if flip else lv.face
            hit = [j for j, o in enumerate(levels) if abs(o.z - sz * lv.z) <= tol and o.face == face]
            if not hit:
                break
            lmap.append(hit[0])
        if len(lmap) != len(levels):
            continue
        smap = []
        for s in slots:
            target = lmap[s.level]
            if s.cls is None:
                j = [i for i, o in enumerate(slots) if o.level == target]
            else:
                key = _axis_key((g @ np.asarray(s.cls.axes).T).T)
                j = [i for i, o in enumerate(slots) if o.level == target and o.cls is not None
                     and _axis_key(o.cls.axes) == key]
            if len(j) != 1:
                break
            smap.append(j[0])
        if len(smap) == len(slots):
            perms.append(np.array(smap))
    return perms


@dataclass(frozen=True)
class _Extents:
    """Normalised extents of the centre region (by a): X = max |x|, Y = max |y|, rho = max |(x, y)|, the
    centre box (x0, x1, y0, y1) / a."""

    box: tuple[float, float, float, float]
    rho: float

    @property
    def x_max(self) -> float:
        return max(abs(self.box[0]), abs(self.box[1]))

    @property
    def y_max(self) -> float:
        return max(abs(self.box[2]), abs(self.box[3]))

    @property
    def corners(self) -> np.ndarray:
        x0, x1, y0, y1 = self.box
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def _extents(board: Board, size: float) -> _Extents:
    x0, x1, y0, y1 = board.centre_box()
    box = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    rho = min(float(np.max(np.linalg.norm(box, axis=1))), float(np.max(np.linalg.norm(board.outline.array, axis=1))))
    return _Extents((x0 / size, x1 / size, y0 / size, y1 / size), rho / size)


def _sensor_maxima(u: np.ndarray, z: float, ext: _Extents) -> np.ndarray:
    """Per-sensor upper bounds (d11, d22, d33, d11 + d22) over the centre box, for axes u (n, 3) at height z / a."""
    c = ext.corners  # (4, 2): x, y
    x, y = c[:, 0][None], c[:, 1][None]
    ux, uy, uz = u[:, 0:1], u[:, 1:2], u[:, 2:3]
    d11 = (y * uz - z * uy) ** 2
    d22 = (z * ux - x * uz) ** 2
    d33 = (x * uy - y * ux) ** 2
    d33 = np.minimum(d33.max(axis=1), ext.rho ** 2 * (ux[:, 0] ** 2 + uy[:, 0] ** 2))
    return np.column_stack([d11.max(axis=1), d22.max(axis=1), d33, (d11 + d22).max(axis=1)])


def _trace_d_bound(dsum: np.ndarray) -> np.ndarray:
    """(P,) lower bounds of tr D^-1 from upper bounds (P, 4) of D_11, D_22, D_33 and D_11 + D_22."""
    with np.errstate(divide="ignore"):
        d = np.where(dsum > 0, 1.0 / dsum, np.inf)
    w = d[:, 2] + np.maximum(d[:, 0] + d[:, 1], 4 * d[:, 3])
    return w


def piece_floors(counts: np.ndarray, slots: tuple[Slot, ...], levels: tuple[Level, ...], board: Board,
                 size: float, n_units: int, units: str, axes: str) -> dict[str, np.ndarray]:
    """Lower bounds of (p_gdop^2, w_gdop^2, gdop^2) for every count vector (P, S) (module docstring)."""
    ext = _extents(board, size)
    k = UNIT_SIZES[units]
    if board.part_axes is not None:
        a_slot = np.array([np.asarray(s.cls.axes).T @ np.asarray(s.cls.axes) for s in slots])  # (S, 3, 3)
        d_slot = np.array([_sensor_maxima(np.asarray(s.cls.axes), levels[s.level].z / size, ext).sum(axis=0)
                           for s in slots])  # (S, 4)
        amat = np.einsum("ps,sij->pij", counts, a_slot)
        ev = np.linalg.eigvalsh(amat)
        with np.errstate(divide="ignore", invalid="ignore"):
            p2 = np.where(ev[:, 0] > 1e-12 * np.maximum(ev[:, -1], 1e-300), np.sum(1.0 / ev, axis=1), np.inf)
        w2 = _trace_d_bound(counts @ d_slot)
        return {"p_gdop": p2, "w_gdop": w2, "gdop": p2 + w2}
    # continuous axes: triads have A = m I and |x|^2 I - x x^T per unit; others the simplex bound per piece
    if units == "triaxial":
        zz = np.array([(levels[s.level].z / size) ** 2 for s in slots])
        cap = min(ext.x_max ** 2 + ext.y_max ** 2, ext.rho ** 2)
        d11 = counts @ (ext.y_max ** 2 + zz)
        d22 = counts @ (ext.x_max ** 2 + zz)
        d33 = np.full(len(counts), n_units * cap)
        d12 = counts @ (cap + 2 * zz)
        p2 = np.full(len(counts), 3.0 / n_units)
        w2 = _trace_d_bound(np.column_stack([d11, d22, d33, d12]))
        return {"p_gdop": p2, "w_gdop": w2, "gdop": p2 + w2}
    out: dict[str, list] = {"p_gdop": [], "w_gdop": [], "gdop": []}
    cache: dict[float, dict] = {}
    for row in counts:
        h = max(abs(levels[s.level].z) / size for s, c in zip(slots, row, strict=True) if c)
        if h not in cache:
            cache[h] = continuous_bound(n_units * k, ext, h, tangent=axes == "tangent")
        for key in out:
            out[key].append(cache[h][key] ** 2)
    return {key: np.array(v) for key, v in out.items()}


def continuous_bound(n: int, ext: _Extents, h: float, *, tangent: bool = False) -> dict[str, float]:
    """Proven lower bounds of (p_gdop, w_gdop, gdop) for n single-axis sensors with free axes on the centre box at
    heights |z| <= h a (module docstring: the simplex bound by interval branch and bound)."""
    if tangent:
        return {"p_gdop": math.inf, "w_gdop": math.inf, "gdop": math.inf}
    big_x, big_y, rho = ext.x_max, ext.y_max, ext.rho

    def terms(al, be, ga):
        with np.errstate(divide="ignore", invalid="ignore"):
            tra = 1 / al + 1 / be + 1 / ga
            d11 = (big_y * np.sqrt(ga) + h * np.sqrt(be)) ** 2
            d22 = (big_x * np.sqrt(ga) + h * np.sqrt(al)) ** 2
            d33 = np.minimum((big_x * np.sqrt(be) + big_y * np.sqrt(al)) ** 2, rho ** 2 * (al + be))
            trd = 1 / d33 + np.maximum(1 / d11 + 1 / d22, 4 / (d11 + d22))
        return tra, trd

    out = {}
    for key in ("p_gdop", "w_gdop", "gdop"):
        def f(al, be, ga, key=key):
            tra, trd = terms(al, be, ga)
            return tra if key == "p_gdop" else trd if key == "w_gdop" else tra + trd
        out[key] = math.sqrt(_simplex_min(f, float(n)))
    return out


def _simplex_min(f, n: float, *, grid: int = 32, batch: int = 1024, rounds: int = 40, rtol: float = 1e-6) -> float:
    """A proven lower bound of min f(alpha, beta, n - alpha - beta) over alpha, beta > 0, alpha + beta < n, for f
    decreasing in each argument (vectorised in numpy).

    A cell [a, a + d] x [b, b + d] is bounded below by f(a + d, b + d, n - a - b) (every point of the cell has
    smaller or equal arguments); the cells with the lowest bounds are split in four, ``batch`` at a time, until
    the lowest bound is within ``rtol`` of the best value sampled at cell centres or ``rounds`` are done. The
    minimum over the remaining cells' bounds is returned (lowered by 1e-12 relative for round-off).
    """
    d0 = n / grid
    ii, jj = np.meshgrid(np.arange(grid), np.arange(grid), indexing="ij")
    ok = (ii + jj) < grid
    a, b = ii[ok] * d0, jj[ok] * d0
    d = np.full(a.shape, d0)

    def bound(a, b, d):
        return np.asarray(f(a + d, b + d, n - a - b), dtype=float)

    def sample(a, b, d):
        ac, bc = a + d / 2, b + d / 2
        gc = n - ac - bc
        with np.errstate(invalid="ignore"):
            v = np.asarray(f(ac, bc, np.where(gc > 0, gc, np.nan)), dtype=float)
        return float(np.nanmin(v)) if np.any(np.isfinite(v)) else math.inf

    lb = bound(a, b, d)
    best = sample(a, b, d)
    for _ in range(rounds):
        low = float(np.min(lb))
        if best - low <= rtol * abs(best):
            break
        k = min(batch, len(lb))
        pick = np.argpartition(lb, k - 1)[:k]
        rest = np.ones(len(lb), dtype=bool)
        rest[pick] = False
        h = d[pick] / 2
        na = np.concatenate([a[pick], a[pick] + h, a[pick], a[pick] + h])
        nb = np.concatenate([b[pick], b[pick], b[pick] + h, b[pick] + h])
        nd = np.concatenate([h, h, h, h])
        keep = na + nb < n
        na, nb, nd = na[keep], nb[keep], nd[keep]
        nlb = bound(na, nb, nd)
        best = min(best, sample(na, nb, nd))
        # cells whose bound exceeds a sampled value cannot hold the minimiser: dropped
        a, b, d = np.concatenate([a[rest], na]), np.concatenate([b[rest], nb]), np.concatenate([d[rest], nd])
        lb = np.concatenate([lb[rest], nlb])
        live = lb <= best
        a, b, d, lb = a[live], b[live], d[live], lb[live]
    return max(0.0, min(float(np.min(lb)), best) * (1 - 1e-12))


@dataclass(frozen=True)
class Pieces:
    """The board's pieces: per piece the per-unit slot indices and its floor (traces of the objective)."""

    slots: tuple[Slot, ...]
    patterns: tuple[tuple[int, ...], ...]  # count vectors, searched order
    floors: tuple[float, ...]
    total: int  # count vectors up to symmetry (before the infinite-floor filter)
    dropped: int  # unobservable patterns (infinite floor) removed
    group_order: int
    index_floors: dict  # per index: the smallest floor over every pattern (a bound of the whole problem)


def board_pieces(board: Board, levels: tuple[Level, ...], size: float, n_units: int, units: str, axes: str,
                 objective: tuple[tuple[str, float], ...], *, invariant: bool) -> Pieces:
    """Every count vector over the slots up to the mount's symmetry (``invariant``: every term is a
    rotation-invariant index), with floors, lowest first, the unobservable ones (infinite floor) dropped."""
    slots = board_slots(board, levels, units)
    total = math.comb(n_units + len(slots) - 1, len(slots) - 1)
    if total > MAX_PATTERNS:
        raise ValueError(f"{total} patterns of {n_units} units over {len(slots)} (level, axis class) slots are too "
                         f"many (limit {MAX_PATTERNS}): use fewer part axes, orientations or faces")
    counts = _compositions(n_units, len(slots))
    perms = board_symmetries(board, levels, slots, tol=1e-9 * size) if invariant else []
    if len(perms) > 1:
        keep = np.ones(len(counts), dtype=bool)
        for perm in perms[1:]:
            img = np.zeros_like(counts)
            img[:, perm] = counts
            # keep a vector when it is lexicographically >= every image (one per orbit)
            diff = counts - img
            first = np.argmax(diff != 0, axis=1)
            sign = diff[np.arange(len(diff)), first]
            keep &= sign >= 0
        counts = counts[keep]
    fl = piece_floors(counts, slots, levels, board, size, n_units, units, axes)
    obj = np.zeros(len(counts))
    for key, w in objective:
        if key in fl:
            obj = obj + w * fl[key]
    finite = np.isfinite(obj)
    index_floors = {key: float(np.sqrt(np.min(v))) if len(v) else math.inf for key, v in fl.items()}
    spread = np.sum((counts - n_units / len(slots)) ** 2, axis=1)
    order = sorted(np.flatnonzero(finite), key=lambda i: (obj[i], spread[i], tuple(-counts[i])))
    return Pieces(slots=slots, patterns=tuple(tuple(int(v) for v in counts[i]) for i in order),
                  floors=tuple(float(obj[i]) for i in order), total=len(counts), dropped=int(np.sum(~finite)),
                  group_order=max(len(perms), 1), index_floors=index_floors)


def board_bounds(board: Board, levels: tuple[Level, ...], size: float, n: int, units: str, axes: str) \
        -> dict[str, float]:
    """Proven lower bounds of p_gdop, w_gdop, gdop on the board (every piece; module docstring)."""
    k = UNIT_SIZES[units]
    m = n // k
    if board.part_axes is not None or units == "triaxial":
        pcs = board_pieces(board, levels, size, m, units, axes, (("gdop", 1.0),), invariant=False)
        return pcs.index_floors
    ext = _extents(board, size)
    h = max(abs(lv.z) for lv in levels) / size
    return continuous_bound(n, ext, h, tangent=axes == "tangent")


# ---------------------------------------------------------------------------------------------------
# constraint rows
# ---------------------------------------------------------------------------------------------------
def _grow(poly: Polygon, hx: float, hy: float) -> Polygon:
    """Minkowski sum of a convex polygon and the rectangle [-hx, hx] x [-hy, hy] (convex hull of vertex sums)."""
    if hx == 0 and hy == 0:
        return poly
    pts = [(x + sx * hx, y + sy * hy) for x, y in poly.vertices for sx in (-1, 1) for sy in (-1, 1)]
    return Polygon(tuple(sorted(set(pts)))).convex_hull()


def _sd_convex_sx(ca, q, verts: np.ndarray):
    """Exact signed distance of the SX point q (2 x 1) to the convex polygon ``verts`` (k, 2), CCW."""
    k = len(verts)
    e = np.roll(verts, -1, axis=0) - verts
    tang = e / np.linalg.norm(e, axis=1, keepdims=True)
    nrm = np.column_stack([tang[:, 1], -tang[:, 0]])
    off = np.einsum("ij,ij->i", nrm, verts)
    hs = [nrm[i, 0] * q[0] + nrm[i, 1] * q[1] - off[i] for i in range(k)]
    sd = hs[0]
    for h in hs[1:]:
        sd = ca.fmax(sd, h)
    # vertex regions: v_i between edge i-1 (tangent t_prev) and edge i (tangent t_i), outside
    for i in range(k):
        d0, d1 = q[0] - verts[i, 0], q[1] - verts[i, 1]
        t_prev, t_next = tang[i - 1], tang[i]
        region = ca.logic_and(d0 * t_prev[0] + d1 * t_prev[1] >= 0, d0 * t_next[0] + d1 * t_next[1] <= 0)
        sd = ca.if_else(region, ca.sqrt(d0 * d0 + d1 * d1), sd)
    return sd


@dataclass(frozen=True)
class BoardRows:
    """The board's constraint rows (module docstring), hashable; lengths in metres, ``size`` = a.

    ``levels`` the heights [m] and faces of the levels, ``keep_in`` the keep-in rows (n_x, n_y, b [m]),
    ``keep_outs`` the keep-outs (pockets included), ``half`` the footprint half-sides, ``clearance`` the row
    clearance [m] (already at least MIN_CLEARANCE a), ``pairs`` whether footprints are kept apart.
    """

    size: float
    unit_size: int
    levels: tuple[tuple[float, str], ...]
    keep_in: tuple[tuple[float, float, float], ...]  # (n_x, n_y, b [m]) per keep-in row: n . q <= b
    keep_outs: tuple[KeepOut, ...]
    half: tuple[float, float]
    clearance: float
    pairs: bool

    @classmethod
    def of(cls, board: Board, levels: tuple[Level, ...], size: float, unit_size: int) -> BoardRows:
        nrm, off = board.keep_in_rows()
        rows = tuple((float(n[0]), float(n[1]), float(b)) for n, b in zip(nrm, off, strict=True))
        return cls(size=size, unit_size=unit_size, levels=tuple((lv.z, lv.face) for lv in levels),
                   keep_in=rows, keep_outs=board.all_keep_outs(), half=board.half_extents(),
                   clearance=max(board.clearance, MIN_CLEARANCE * size), pairs=board.footprint is not None)

    @property
    def has_rows(self) -> bool:
        return bool(self.keep_in) or bool(self.keep_outs) or self.pairs

    def _applies(self, ko: KeepOut) -> tuple[float, ...] | None:
        """Heights [m] of the levels a keep-out applies to (None: every level)."""
        zs = tuple(z for z, f in self.levels if f in ko.faces)
        return None if len(zs) == len(self.levels) else zs

    def n_rows(self, n: int) -> int:
        m = n // self.unit_size
        rows = 0
        rows += m * len(self.keep_in)
        for ko in self.keep_outs:
            rows += m * (1 if ko.kind == "circle" else len(ko.parts()))
        if self.pairs:
            rows += m * (m - 1) // 2
        return rows

    def sx(self, x):
        """The rows as a list of SX scalars (x: N x 3 SX of r / a)."""
        import casadi as ca

        a = self.size
        k = self.unit_size
        pts = [x[i, :].T for i in range(0, int(x.shape[0]), k)]
        hx, hy = self.half[0] / a, self.half[1] / a
        eps = self.clearance / a
        ztol = _ZTOL
        rows = []
        for p in pts:
            for nx, ny, b in self.keep_in:
                rows.append(nx * p[0] + ny * p[1] + hx * abs(nx) + hy * abs(ny) - b / a)
        square = rectangle((0.0, 0.0), (2 * max(hx, 1e-300), 2 * max(hy, 1e-300)))
        for ko in self.keep_outs:
            zs = self._applies(ko)
            for p in pts:
                if ko.kind == "circle":
                    c = np.asarray(ko.center) / a
                    d = ca.vertcat(c[0] - p[0], c[1] - p[1])
                    sd = _sd_convex_sx(ca, d, square.array) if (hx > 0 or hy > 0) else ca.sqrt(ca.dot(d, d))
                    parts = [eps + ko.radius / a - sd]
                else:
                    parts = [eps - _sd_convex_sx(ca, p[:2], _grow(part, self.half[0], self.half[1]).array / a)
                             for part in ko.parts()]
                for row in parts:
                    if zs is not None:
                        on = ca.SX(0)
                        for z in zs:
                            on = ca.logic_or(on, ca.fabs(p[2] - z / a) <= ztol)
                        row = ca.if_else(on, row, -1.0)
                    rows.append(row)
        if self.pairs:
            pair_box = rectangle((0.0, 0.0), (4 * hx, 4 * hy)).array
            for i in range(len(pts)):
                for j in range(i + 1, len(pts)):
                    d = pts[i] - pts[j]
                    row = eps - _sd_convex_sx(ca, d[:2], pair_box)
                    if len(self.levels) > 1:
                        row = ca.if_else(ca.fabs(d[2]) <= ztol, row, -1.0)
                    rows.append(row)
        return rows

    def row_info(self, n: int) -> list[tuple]:
        """(kind, label, scale, data) of every row of :meth:`sx`, in the same order: each row is a signed
        distance in units of a (scale 1: the feasibility rule bounds the intrusion by tol * a metres)."""
        m = n // self.unit_size
        a = float(self.size)
        out = []
        for k in range(m):
            for i in range(len(self.keep_in)):
                out.append(("board", f"unit {k + 1} inside the board outline (edge {i + 1})", 1.0, (a,)))
        for j, ko in enumerate(self.keep_outs):
            parts = 1 if ko.kind == "circle" else len(ko.parts())
            for k in range(m):
                for _ in range(parts):
                    out.append(("board", f"unit {k + 1} clear of keep-out {j + 1} ({ko.kind})", 1.0, (a,)))
        if self.pairs:
            for i in range(m):
                for j in range(i + 1, m):
                    out.append(("board", f"footprints of units {i + 1} and {j + 1} apart", 1.0, (a,)))
        return out

    def report(self, positions: np.ndarray) -> dict:
        """Achieved clearances [m] of a layout (positions (N, 3) [m]) and their violations."""
        pts = np.asarray(positions, dtype=float)[:: self.unit_size]
        hx, hy = self.half
        foot = rectangle((0.0, 0.0), (2 * max(hx, 1e-300), 2 * max(hy, 1e-300)))
        out: dict = {"clearance": self.clearance, "footprint_half_sides": [hx, hy]}
        if self.keep_in:
            worst = max(float(np.max(pts[:, 0] * nx + pts[:, 1] * ny - (b - hx * abs(nx) - hy * abs(ny))))
                        for nx, ny, b in self.keep_in)
            out["outline"] = {"worst_row": worst, "violation": max(0.0, worst)}
        items = []
        for ko in self.keep_outs:
            zs = self._applies(ko)
            on = np.ones(len(pts), dtype=bool) if zs is None else np.any(
                np.abs(pts[:, 2:3] - np.array(zs)[None]) <= _ZTOL * self.size, axis=1)
            if not np.any(on):
                continue
            q = pts[on, :2]
            if ko.kind == "circle":
                d = foot.signed_distance(np.asarray(ko.center)[None] - q) if hx > 0 or hy > 0 else \
                    np.linalg.norm(q - np.asarray(ko.center), axis=1)
                gap = d - ko.radius
            else:
                gap = np.min([_grow(part, hx, hy).signed_distance(q) for part in ko.parts()], axis=0)
            g = float(np.min(gap))
            items.append({"keep_out": ko.label or ko.kind, "kind": ko.kind, "faces": list(ko.faces),
                          "nearest_gap": g, "violation": max(0.0, self.clearance - g)})
        out["keep_outs"] = items
        if self.pairs and len(pts) > 1:
            box = rectangle((0.0, 0.0), (4 * hx, 4 * hy))
            same = [(i, j) for i, j in itertools.combinations(range(len(pts)), 2)
                    if abs(pts[i, 2] - pts[j, 2]) <= _ZTOL * self.size]
            gaps = [float(box.signed_distance((pts[i] - pts[j])[None, :2])[0]) for i, j in same]
            if gaps:
                g = min(gaps)
                out["footprints"] = {"nearest_gap": g, "violation": max(0.0, self.clearance - g)}
        viol = [out.get("outline", {}).get("violation", 0.0), out.get("footprints", {}).get("violation", 0.0),
                *[i["violation"] for i in items]]
        out["violation"] = max(viol)
        return out


# ---------------------------------------------------------------------------------------------------
# drawing data
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BoardSketch:
    """What a top view of the board draws: the outline and the keep-outs (2-D polylines [m], closed)."""

    outline: np.ndarray
    keep_outs: tuple[dict, ...]  # {label, kind, faces, polyline (k, 2)}
    levels: tuple[dict, ...]  # {name, z}
    footprint_half_sides: tuple[float, float]


@dataclass(frozen=True)
class TopView:
    """Top-view data of a layout on a board: the sketch plus one entry per unit (chip).

    ``chips``: {unit, sensors, level, centre (2,), footprint (5, 2) closed polyline [m], part, orientation_deg,
    axes: [{sensor, in_plane (2,) unit or zero, z (the axis' z component)}], label, label_at (2,)} with label
    anchors chosen so that label boxes (``label_size`` [m]) overlap no other label and no footprint.
    """

    sketch: BoardSketch
    chips: tuple[dict, ...]
    label_size: tuple[float, float]


def _label_spots(centres: np.ndarray, half: tuple[float, float], box: tuple[float, float]) -> list[np.ndarray]:
    """Greedy label anchors around each centre: the first of 8 directions (then farther rings) whose label box
    overlaps no earlier label box and no footprint."""
    hx, hy = max(half[0], box[0] / 2), max(half[1], box[1] / 2)
    rects = [(c[0] - half[0], c[0] + half[0], c[1] - half[1], c[1] + half[1]) for c in centres]
    placed: list[tuple[float, float, float, float]] = []
    out = []
    dirs = [(1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (0, 1), (-1, 0), (0, -1)]

    def clash(r):
        return any(r[0] < s[1] and s[0] < r[1] and r[2] < s[3] and s[2] < r[3] for s in placed + rects)

    for c in centres:
        spot = None
        for ring in range(1, 6):
            for dx, dy in dirs:
                p = c + ring * np.array([dx * (hx + box[0] / 2), dy * (hy + box[1] / 2)])
                r = (p[0] - box[0] / 2, p[0] + box[0] / 2, p[1] - box[1] / 2, p[1] + box[1] / 2)
                if not clash(r):
                    spot = p
                    break
            if spot is not None:
                break
        if spot is None:
            spot = c + np.array([hx + box[0] / 2, hy + box[1] / 2])
            r = (spot[0] - box[0] / 2, spot[0] + box[0] / 2, spot[1] - box[1] / 2, spot[1] + box[1] / 2)
        placed.append(r)
        out.append(spot)
    return out


# ---------------------------------------------------------------------------------------------------
# pieces as parameterisations, and the way back from a layout
# ---------------------------------------------------------------------------------------------------
def pattern_label(pattern, slots, levels) -> str:
    return "board " + " ".join(f"{s.label(levels)}:{c}" for s, c in zip(slots, pattern, strict=True) if c)


def piece_parameterisation(board: Board, levels: tuple[Level, ...], slots: tuple[Slot, ...], unit_slots,
                           n: int, size: float, units: str, axes: str, unit_axes=None) -> BoardParameterisation:
    """The parameterisation of units in the slots ``unit_slots`` (one slot index per unit); ``unit_axes`` overrides
    the classes' axes (same axes up to sign and order, as a layout file has them)."""
    z = tuple(levels[slots[s].level].z for s in unit_slots)
    fixed = None
    if board.part_axes is not None:
        fixed = tuple(unit_axes[i] if unit_axes is not None else slots[s].cls.axes for i, s in enumerate(unit_slots))
    names = tuple((levels[slots[s].level].name, slots[s].cls.part if slots[s].cls else -1,
                   slots[s].cls.orientation if slots[s].cls else 0.0) for s in unit_slots)
    return BoardParameterisation(n, size, units, axes, z, board.centre_box(), fixed, names,
                                 region=board.outline if board.outline_kind == "polygon" else None,
                                 avoid=board.keep_outs)


def units_of_layout(board: Board, levels: tuple[Level, ...], slots: tuple[Slot, ...], layout: Layout, units: str,
                    *, tol: float = 1e-6):
    """Per unit the slot index and (fixed axes) the class axes in the layout's order and signs; ValueError why not."""
    k = UNIT_SIZES[units]
    a = layout.size
    out, axes_out = [], []
    for unit in range(layout.n // k):
        blk = slice(k * unit, k * unit + k)
        p = layout.positions[k * unit]
        if np.max(np.abs(layout.positions[blk] - p)) > tol * a:
            raise ValueError(f"the sensors of unit {unit + 1} do not share a point")
        lv = [i for i, level in enumerate(levels) if abs(p[2] - level.z) <= tol * a]
        if not lv:
            raise ValueError(f"unit {unit + 1} at z = {p[2]:.6g} m is on no level of the board "
                             f"({', '.join(f'{level.name} z = {level.z:g} m' for level in levels)})")
        cands = [i for i, s in enumerate(slots) if s.level == lv[0]]
        if board.part_axes is None:
            out.append(cands[0])
            continue
        u = layout.axes[blk]
        hit = None
        for i in cands:
            cos = np.abs(u @ np.asarray(slots[i].cls.axes).T)
            if np.all(np.isclose(np.sort(cos, axis=1)[:, -1], 1.0, atol=1e-6)) and \
                    sorted(np.argmax(cos, axis=1)) == list(range(k)):
                sign = np.sign(np.einsum("ij,ij->i", u, np.asarray(slots[i].cls.axes)[np.argmax(cos, axis=1)]))
                snapped = np.asarray(slots[i].cls.axes)[np.argmax(cos, axis=1)] * sign[:, None]
                hit = (i, tuple(tuple(float(x) for x in v) for v in snapped))
                break
        if hit is None:
            raise ValueError(f"unit {unit + 1}'s axes are none of the parts' axes in the allowed orientations on the "
                             f"{levels[lv[0]].name} face")
        out.append(hit[0])
        axes_out.append(hit[1])
    return out, (axes_out if board.part_axes is not None else None)


def top_view(board: Board, levels: tuple[Level, ...], slots: tuple[Slot, ...], layout: Layout, units: str, *,
             label_size: tuple[float, float] | None = None) -> TopView:
    """Top-view data of ``layout`` on the board (see :class:`TopView`)."""
    k = UNIT_SIZES[units]
    unit_slots, _ = units_of_layout(board, levels, slots, layout, units)
    hx, hy = board.half_extents()
    w, ell = board.footprint if board.footprint is not None else (0.0, 0.0)
    x0, x1, y0, y1 = board.outline.bbox()
    box = label_size or (0.06 * (x1 - x0), 0.03 * (y1 - y0))
    centres = np.array([layout.positions[k * i, :2] for i in range(len(unit_slots))])
    spots = _label_spots(centres, (hx, hy), box)
    chips = []
    for i, s in enumerate(unit_slots):
        slot = slots[s]
        deg = slot.cls.orientation if slot.cls is not None else 0.0
        rect = rectangle((0.0, 0.0), (w, ell)).polyline() if board.footprint is not None else np.zeros((5, 2))
        rot = _rz(deg)[:2, :2]
        if levels[slot.level].flip:
            rot = np.diag([1.0, -1.0]) @ rot
        names = layout.names[k * i: k * i + k]
        chips.append({
            "unit": i + 1, "sensors": list(names), "level": levels[slot.level].name,
            "centre": centres[i].copy(), "footprint": centres[i] + rect @ rot.T,
            "part": slot.cls.part if slot.cls is not None else None, "orientation_deg": deg,
            "axes": [{"sensor": nm, "in_plane": layout.axes[k * i + j, :2].copy(),
                      "z": float(layout.axes[k * i + j, 2])} for j, nm in enumerate(names)],
            "label": f"U{i + 1}", "label_at": spots[i],
        })
    return TopView(sketch=sketch(board, levels), chips=tuple(chips), label_size=tuple(box))


def sketch(board: Board, levels: tuple[Level, ...]) -> BoardSketch:
    kos = tuple({"label": ko.label or ko.kind, "kind": ko.kind, "faces": list(ko.faces), "polyline": ko.polyline()}
                for ko in board.keep_outs)
    return BoardSketch(outline=board.outline.polyline(), keep_outs=kos,
                       levels=tuple({"name": lv.name, "z": lv.z} for lv in levels),
                       footprint_half_sides=board.half_extents())
