"""Symmetric layouts on the sphere: orbit types of a unit under a point group, and their parameterisation.

A symmetric layout is a union of orbits G.(p, U) of seed units (point p, axes U = [u_1 .. u_k] as
columns). An *orbit type* is fixed by a representative unit (p0, U0): its stabiliser
H = {h in G : h maps the unit to itself} and, for each h in H, the signed permutation Pi_h of the
axes with h U0 = U0 Pi_h (axis signs do not matter: a flipped axis is the same sensor). Every unit in
the linear subspace

    L_H = {(p, U) : h p = p and h U = U Pi_h for all h in H}

is mapped to itself by H, so its orbit has at most |G| / |H| members: the images g_c (p, U) over the
coset representatives g_c of G / H. The seed is parameterised *inside* L_H (coordinates in an
orthonormal basis of it), then put on the mount by maps that commute with H and with Pi_h:

    p -> p / |p|                                         (h p^ = p^ because h p = p, h orthogonal)
    u_j -> (I - p^ p^T) u_j  for tangent axes            (commutes with h: h p^ = p^)
    U -> U (U^T U)^(-1/2)    orthonormalisation (polar)  (polar(h U Pi) = h polar(U) Pi, h, Pi orthogonal)

so the seed stays in L_H and the layout stays G-invariant for every parameter value (a test checks
:func:`~layout_opt.geometry.symmetry.is_invariant` on random parameters and on optimised results).
For two columns the polar factor is closed form: with M = U^T U (2 x 2), s = sqrt(det M) and
t = sqrt(tr M + 2 s), M^(1/2) = (M + s I) / t, so M^(-1/2) = t (M + s I)^-1. A free triad uses the
polar factor of its first two axes and e3 = e1 x e2, which commutes with Pi only when Pi fixes the third
axis up to sign; when the stabiliser permutes the third axis (e.g. a three-fold axis through the point
cycling the triad), the seed triad is U = R U0 with R = Cay(omega) a Cayley rotation and omega in
{omega : det(h) h omega = omega for h in H}: then h R h^-1 = R, so h U = R h U0 = U Pi_h (a chart of
the invariant frames around U0 that misses only half-turns). Aligned triads keep U = I: the group
must then consist of signed permutations (else its images would not be aligned).

Representatives come from the special points and directions of the group (rotation axes, mirror
normals, generic points of mirror planes, special frames), as in :mod:`.symmetry`; types are kept
once per conjugacy class (g (p0, U0) has stabiliser g H g^-1 and the same Pi).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..model import Layout
from .base import LayoutMap
from .sphere import BOX
from .symmetry import PointGroup, candidate_units, point_group
from .units import UNIT_SIZES, check_units

__all__ = ["OrbitType", "orbit_types", "orbit_combinations", "SymmetricParameterisation", "symmetric_counts"]


@dataclass(frozen=True)
class OrbitType:
    """One orbit type: representative, stabiliser, signed permutations, subspace bases, coset representatives.

    Attributes
    ----------
    size : int
        Units in the orbit (|G| / |H|).
    point_basis : tuple
        Orthonormal basis (d_p x 3, as nested tuples) of Fix(H) in R^3.
    axes_basis : tuple
        Orthonormal basis (d_u x 3k) of {U : h U = U Pi_h} (vec(U) column by column).
    cosets : tuple of int
        Indices into the group's matrices of one element per orbit member.
    rep_point, rep_axes : tuple
        The representative (p0 (3,), U0 (k x 3 rows)).
    label : str
        Human-readable description.
    """

    size: int
    point_basis: tuple
    axes_basis: tuple
    cosets: tuple[int, ...]
    rep_point: tuple
    rep_axes: tuple
    label: str
    axes_mode: str = "linear"  # "rotation": free triad U = Cay(omega) U0, omega in axes_basis (see notes)

    @property
    def n_point(self) -> int:
        return len(self.point_basis)

    @property
    def n_axes(self) -> int:
        return len(self.axes_basis)


def _null(a: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Orthonormal basis of the null space of a (rows of the result)."""
    if a.size == 0:
        return np.eye(a.shape[1])
    _, s, vt = np.linalg.svd(a)
    rank = int(np.sum(s > tol * max(1.0, s[0] if s.size else 0.0)))
    return vt[rank:]


def _signed_perm(hu: np.ndarray, u: np.ndarray, tol: float = 1e-7) -> np.ndarray | None:
    """Pi (k x k) with h U = U Pi (columns), or None if h does not map the axis lines onto themselves."""
    k = u.shape[1]
    pi = np.zeros((k, k))
    used = set()
    for j in range(k):
        dots = u.T @ hu[:, j]
        i = int(np.argmax(np.abs(dots)))
        if abs(abs(dots[i]) - 1) > tol or i in used:
            return None
        used.add(i)
        pi[i, j] = np.sign(dots[i])
    return pi


def _polar2(ops_ca, u1, u2):
    """Polar factor of the 3 x 2 matrix [u1 u2] (closed form), SX or numpy."""
    if ops_ca is None:
        dot, sqrt = np.dot, math.sqrt
    else:
        dot, sqrt = ops_ca.dot, ops_ca.sqrt
    m11, m12, m22 = dot(u1, u1), dot(u1, u2), dot(u2, u2)
    s = sqrt(m11 * m22 - m12 * m12)
    t = sqrt(m11 + m22 + 2 * s)
    # (M + s I)^-1 = [[m22 + s, -m12], [-m12, m11 + s]] / det, det = (m11 + s)(m22 + s) - m12^2
    det = (m11 + s) * (m22 + s) - m12 * m12
    a11, a12, a22 = t * (m22 + s) / det, -t * m12 / det, t * (m11 + s) / det
    return u1 * a11 + u2 * a12, u1 * a12 + u2 * a22


def _cayley_frame(ca, omega, u0_rows: np.ndarray) -> list:
    """Columns of Cay(omega) U0 (U0 given as rows), Cay(w) = I + 2 ([w/2]x + [w/2]x^2) / (1 + |w/2|^2):
    a rational, everywhere-smooth rotation (all rotations but the half-turns), the identity at 0."""
    if omega is None:
        return [ca.DM(v) if ca is not None else np.array(v) for v in u0_rows]
    w = omega / 2
    if ca is None:
        kx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        r = np.eye(3) + 2 * (kx + kx @ kx) / (1 + float(w @ w))
        return [r @ v for v in u0_rows]
    kx = ca.vertcat(ca.horzcat(0, -w[2], w[1]), ca.horzcat(w[2], 0, -w[0]), ca.horzcat(-w[1], w[0], 0))
    r = ca.DM.eye(3) + 2 * (kx + ca.mtimes(kx, kx)) / (1 + ca.dot(w, w))
    return [ca.mtimes(r, ca.DM(v)) for v in u0_rows]


def _candidates(group: PointGroup, units: str, tangent: bool, aligned: bool,
                rng) -> list[tuple[np.ndarray, np.ndarray]]:
    """Candidate representative units (point, axes rows k x 3) at special points with special axes."""
    return candidate_units(group, units, tangent=tangent, aligned=aligned, rng=rng)


@functools.lru_cache(maxsize=64)
def orbit_types(group_name: str, units: str, axes: str, seed: int = 0) -> tuple[OrbitType, ...]:
    """The orbit types of a unit (``units``, ``axes``) on the unit sphere under the group, one per
    conjugacy class of (stabiliser, Pi), smallest orbits first."""
    group = point_group(group_name)
    mats = group.matrices
    keys = {tuple(np.round(m, 7).ravel() + 0.0): i for i, m in enumerate(mats)}
    inv = [keys[tuple(np.round(m.T, 7).ravel() + 0.0)] for m in mats]
    mult = np.array([[keys[tuple(np.round(a @ b, 7).ravel() + 0.0)] for b in mats] for a in mats])
    tangent, aligned = axes == "tangent", axes == "aligned"
    if aligned and not all(np.allclose(np.abs(m), np.round(np.abs(m))) for m in mats):
        return ()
    rng = np.random.default_rng(seed)
    k = UNIT_SIZES[units]
    found: dict[tuple, OrbitType] = {}
    for p, u_rows in _candidates(group, units, tangent, aligned, rng):
        u = u_rows.T  # 3 x k columns
        stab, pis = [], []
        for i, h in enumerate(mats):
            if np.linalg.norm(h @ p - p) > 1e-7:
                continue
            pi = _signed_perm(h @ u, u)
            if pi is not None:
                stab.append(i)
                pis.append(pi)
        rotation = k == 3 and not aligned and any(abs(abs(pi[2, 2]) - 1) > 1e-9 for pi in pis)
        # canonical key under conjugation: min over g of the sorted (g h g^-1, Pi_h)
        conj = []
        for g in range(group.order):
            conj.append(tuple(sorted((int(mult[mult[g, h], inv[g]]), tuple(pi.ravel().astype(int)))
                                     for h, pi in zip(stab, pis, strict=True))))
        key = min(conj)
        if key in found:
            continue
        bp = _null(np.vstack([mats[h] - np.eye(3) for h in stab]))
        if aligned:
            bu = np.zeros((0, 9))
        elif rotation:
            # frames R U0 stay invariant iff h R h^-1 = R for h in H; with R = Cay(omega) that is
            # det(h) h omega = omega (h [w]x h^T = det(h) [h w]x)
            bu = _null(np.vstack([np.linalg.det(mats[h]) * mats[h] - np.eye(3) for h in stab]))
        else:
            # vec(h U) = (I_k kron h) vec U, vec(U Pi) = (Pi^T kron I_3) vec U (column-major vec)
            rows = [np.kron(np.eye(k), mats[h]) - np.kron(pi.T, np.eye(3)) for h, pi in zip(stab, pis, strict=True)]
            bu = _null(np.vstack(rows))
        # coset representatives: the first element mapping the representative to each distinct image
        cosets, images = [], []
        for i, g in enumerate(mats):
            img = g @ p
            if any(np.linalg.norm(img - q) < 1e-7 and _signed_perm(g @ u, uq) is not None for q, uq in images):
                continue
            images.append((img, g @ u))
            cosets.append(i)
        size = len(cosets)
        if size * len(stab) != group.order:  # pragma: no cover - orbit-stabiliser theorem
            raise AssertionError("orbit-stabiliser count mismatch")
        label = (f"orbit of {size} (stabiliser of order {len(stab)}; {len(bp)}-dim point set, "
                 f"{len(bu)}-dim axis set)")
        found[key] = OrbitType(size=size, point_basis=tuple(map(tuple, bp)), axes_basis=tuple(map(tuple, bu)),
                               cosets=tuple(cosets), rep_point=tuple(p), rep_axes=tuple(map(tuple, u_rows)),
                               label=label, axes_mode="rotation" if rotation else "linear")
    return tuple(sorted(found.values(), key=lambda t: (t.size, -t.n_point - t.n_axes, t.label)))


def symmetric_counts(group_name: str, units: str, axes: str, *, n_max: int) -> list[int]:
    """Sensor counts N <= n_max reachable as unions of orbits of the parameterised orbit types."""
    k = UNIT_SIZES[units]
    sizes = {t.size for t in orbit_types(group_name, units, axes)}
    reach = {0}
    for _ in range(n_max):
        reach |= {r + s for r in reach for s in sizes if r + s <= n_max // k}
    return sorted(k * r for r in reach if r > 0)


def orbit_combinations(group_name: str, units: str, axes: str, n: int) -> list[tuple[int, ...]]:
    """Multisets of orbit-type indices whose orbit sizes add up to n / unit size, most free parameters first."""
    types = orbit_types(group_name, units, axes)
    m = n // UNIT_SIZES[units]
    out = []

    def rec(start: int, left: int, acc: list[int]) -> None:
        if left == 0:
            out.append(tuple(acc))
            return
        for i in range(start, len(types)):
            if types[i].size <= left:
                rec(i, left - types[i].size, acc + [i])

    rec(0, m, [])
    dim = lambda c: sum(types[i].n_point + types[i].n_axes for i in c)  # noqa: E731
    return sorted(out, key=lambda c: (-dim(c), len(c), c))


@dataclass(frozen=True)
class SymmetricParameterisation(LayoutMap):
    """The union of the orbits of seed units of the given orbit types (sphere of radius ``size``).

    theta per seed: coordinates in the point basis, then in the axes basis. Sensors come orbit by
    orbit, image by image, axis by axis (a unit's axes consecutive).
    """

    n: int
    size: float
    units: str
    axes: str
    group: str
    types: tuple[int, ...]

    def __post_init__(self) -> None:
        check_units(self.n, self.units, self.axes)
        tt = self._types
        if any(i not in range(len(orbit_types(self.group, self.units, self.axes))) for i in self.types):
            raise ValueError(f"orbit type indices out of range: {self.types!r}")
        got = UNIT_SIZES[self.units] * sum(t.size for t in tt)
        if got != self.n:
            raise ValueError(f"the orbits hold {got} sensors, not n = {self.n}")

    @property
    def _types(self) -> list[OrbitType]:
        all_t = orbit_types(self.group, self.units, self.axes)
        return [all_t[i] for i in self.types if i < len(all_t)]

    @property
    def unit_size(self) -> int:
        return UNIT_SIZES[self.units]

    @property
    def n_params(self) -> int:
        return sum(t.n_point + t.n_axes for t in self._types)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(self.n_params, -BOX), np.full(self.n_params, BOX)

    def _seed_units(self, theta, ca):
        """Per seed (type, p^, U columns) after the equivariant normalisations."""
        out, o = [], 0
        k = self.unit_size
        for t in self._types:
            bp = np.array(t.point_basis).reshape(-1, 3)
            bu = np.array(t.axes_basis).reshape(-1, 3 if t.axes_mode == "rotation" else 3 * k)
            zp, zu = theta[o: o + t.n_point], theta[o + t.n_point: o + t.n_point + t.n_axes]
            o += t.n_point + t.n_axes
            if ca is None:
                p = bp.T @ np.asarray(zp)
                p = p / np.linalg.norm(p)
                vec = bu.T @ np.asarray(zu) if t.n_axes else None
            else:
                p = ca.mtimes(ca.DM(bp.T), zp)
                p = p / ca.sqrt(ca.dot(p, p))
                vec = ca.mtimes(ca.DM(bu.T), zu) if t.n_axes else None
            cols = []
            if t.axes_mode == "rotation":
                cols = _cayley_frame(ca, vec, np.array(t.rep_axes))
            elif self.axes == "aligned":
                cols = [np.eye(3)[j] for j in range(3)]
                if ca is not None:
                    cols = [ca.DM(c) for c in cols]
            else:
                dot = np.dot if ca is None else ca.dot
                for j in range(k):
                    c = vec[3 * j: 3 * j + 3]
                    if self.axes == "tangent":
                        c = c - dot(c, p) * p
                    cols.append(c)
                if k == 1:
                    nrm = (np.linalg.norm(cols[0]) if ca is None else ca.sqrt(ca.dot(cols[0], cols[0])))
                    cols = [cols[0] / nrm]
                else:
                    e1, e2 = _polar2(ca, cols[0], cols[1])
                    cols = [e1, e2] if k == 2 else [e1, e2, (np.cross(e1, e2) if ca is None else ca.cross(e1, e2))]
            out.append((t, p, cols))
        return out

    def _map(self, theta, ca):
        xs, us = [], []
        mats = point_group(self.group).matrices
        for t, p, cols in self._seed_units(theta, ca):
            for g in t.cosets:
                m = mats[g]
                gp = m @ p if ca is None else ca.mtimes(ca.DM(m), p)
                for c in cols:
                    xs.append(gp)
                    us.append(m @ c if ca is None else ca.mtimes(ca.DM(m), c))
        return xs, us

    def arrays(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (self.n_params,):
            raise ValueError(f"theta must have shape ({self.n_params},), got {theta.shape}")
        xs, us = self._map(theta, None)
        return self.size * np.array(xs), np.array(us)

    def symbolic(self, theta):
        import casadi as ca

        xs, us = self._map(theta, ca)
        return ca.horzcat(*xs).T, ca.horzcat(*us).T

    def normalise(self, theta: np.ndarray) -> np.ndarray:
        """Coordinates of the normalised seed (p^ and orthonormal axes projected back on the bases)."""
        theta = np.asarray(theta, dtype=float)
        out = []
        o = 0
        for t, p, cols in self._seed_units(theta, None):
            out += list(np.array(t.point_basis).reshape(-1, 3) @ p)
            o += t.n_point
            if t.axes_mode == "rotation":  # a chart: the rotation coordinates are kept as they are
                out += list(theta[o: o + t.n_axes])
            elif t.n_axes:
                vec = np.concatenate(cols)
                out += list(np.array(t.axes_basis).reshape(-1, 3 * self.unit_size) @ vec)
            o += t.n_axes
        return np.array(out, dtype=float)

    def random(self, rng: np.random.Generator) -> np.ndarray:
        """Normal coordinates in every seed's subspaces (a generic member of each orbit type), normalised."""
        for _ in range(100):
            theta = rng.standard_normal(self.n_params)
            th = self.normalise(theta)
            if np.all(np.isfinite(th)):
                return np.clip(th, -BOX, BOX)
        raise ValueError("could not draw a non-degenerate symmetric start")  # pragma: no cover

    def from_layout(self, layout: Layout, *, tol: float = 1e-5) -> np.ndarray:
        """The normalised theta of a layout that is this union of orbits, sensors in this order (orbit by
        orbit, image by image, as :meth:`arrays` numbers them); ValueError otherwise.

        Each orbit's seed is its first unit mapped back by its coset representative: the point's
        coordinates in the point basis, the axes' in the axes basis (linear mode), or for a Cayley
        frame U = R U0 the rotation R = U U0^T read back by the inverse Cayley map
        [omega / 2]x = (R - I)(R + I)^-1.
        """
        if layout.n != self.n:
            raise ValueError(f"the layout has {layout.n} accelerometers, the problem {self.n}")
        mats = point_group(self.group).matrices
        k = self.unit_size
        theta: list[float] = []
        row = 0
        with np.errstate(all="ignore"):
            for t in self._types:
                g0 = mats[t.cosets[0]]
                p = g0.T @ (layout.positions[row] / self.size)
                cols = [g0.T @ layout.axes[row + j] for j in range(k)]
                theta += list(np.array(t.point_basis).reshape(-1, 3) @ p)
                if t.n_axes and t.axes_mode == "rotation":
                    rot = np.array(cols).T @ np.array(t.rep_axes)  # R = U U0^T (U0 rows orthonormal)
                    kx = (rot - np.eye(3)) @ np.linalg.pinv(rot + np.eye(3))
                    omega = 2 * np.array([kx[2, 1], kx[0, 2], kx[1, 0]])
                    theta += list(np.array(t.axes_basis).reshape(-1, 3) @ omega)
                elif t.n_axes:
                    theta += list(np.array(t.axes_basis).reshape(-1, 3 * k) @ np.concatenate(cols))
                row += k * t.size
            th = self.normalise(np.array(theta, dtype=float))
            pos, ax = self.arrays(th)
            cos = np.abs(np.einsum("ij,ij->i", ax, layout.axes))
        if (not (np.all(np.isfinite(th)) and np.all(np.isfinite(pos)) and np.all(np.isfinite(cos)))
                or np.max(np.abs(pos - layout.positions)) > tol * self.size or np.min(cos) < 1 - tol):
            raise ValueError(f"the layout is not the union of orbits {self.describe()} (sensors orbit by orbit, "
                             "image by image)")
        return th

    def describe(self) -> str:
        tt = self._types
        return f"{self.group}: " + " + ".join(str(t.size) for t in tt) + " units"


def combos_label(group: str, units: str, axes: str, combo: tuple[int, ...]) -> str:
    types = orbit_types(group, units, axes)
    return f"{group} orbits " + " + ".join(f"{types[i].size}[t{i}]" for i in combo)

