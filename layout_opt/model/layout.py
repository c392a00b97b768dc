"""The accelerometer layout: where each single-axis accelerometer sits and where it points.

A :class:`Layout` is the one geometric object every other module consumes. It is immutable and
validated at construction; axes are normalised to unit length.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

__all__ = ["Layout", "LayoutError", "MAX_LEVER_RATIO"]

MAX_LEVER_RATIO = 1e6  # max_i |r_i| / a above this: positions and size are not in the same unit


class LayoutError(ValueError):
    """An invalid layout; ``index`` (the sensor) and ``field`` ("position" | "axis" | "size") when known."""

    def __init__(self, message: str, *, index: int | None = None, field: str | None = None):
        super().__init__(message)
        self.index = index
        self.field = field


@dataclass(frozen=True, eq=False)
class Layout:
    """N single-axis accelerometers rigidly mounted on a body.

    Parameters
    ----------
    name : str
        Identifier, used in file names.
    size : float
        The normalising length a [m] (sphere radius, cube half-side, ...). The lever-arm columns of
        the observation matrix are divided by it, which makes w'GDOP dimensionless.
    positions : array_like, shape (N, 3)
        Positions r_i [m] of the accelerometers in the body frame.
    axes : array_like, shape (N, 3)
        Sensitive axes u_i (any non-zero vectors; normalised here).
    names : sequence of str, optional
        Sensor names (default ``A1..AN``); must be unique.
    meta : mapping, optional
        Free metadata carried along (description, source, status, units, ...).
    """

    name: str
    size: float
    positions: np.ndarray
    axes: np.ndarray
    names: tuple[str, ...] = ()
    meta: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self) -> None:
        pos = np.array(self.positions, dtype=float)
        ax = np.array(self.axes, dtype=float)
        if pos.ndim != 2 or pos.shape[1] != 3:
            raise ValueError(f"positions must have shape (N, 3), got {pos.shape}")
        if ax.shape != pos.shape:
            raise ValueError(f"axes must have the shape of positions {pos.shape}, got {ax.shape}")
        if pos.shape[0] == 0:
            raise ValueError("a layout needs at least one accelerometer")
        bad = ~(np.all(np.isfinite(pos), axis=1) & np.all(np.isfinite(ax), axis=1))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise LayoutError(f"positions and axes must be finite (accelerometer {i})", index=i,
                              field="position" if not np.all(np.isfinite(pos[i])) else "axis")
        size = float(self.size)
        if not (np.isfinite(size) and size > 0):
            raise LayoutError(f"size must be a positive length in metres, got {self.size!r}", field="size")
        scale = np.max(np.abs(ax), axis=1)
        if np.any(scale == 0):
            i = int(np.argmin(scale))
            raise LayoutError(f"axis {i} is the zero vector", index=i, field="axis")
        ax = _unit_rows(ax)
        # the lever-arm columns (r x u) / a and their squares must stay finite: |r| / a <= MAX_LEVER_RATIO
        lever = _norms(pos) / size
        if np.max(lever) > MAX_LEVER_RATIO:
            i = int(np.argmax(lever))
            raise LayoutError(f"lever arm |r| / a = {lever[i]:.3g} exceeds {MAX_LEVER_RATIO:g} at accelerometer "
                              f"{i}: positions and size must both be in metres", index=i, field="position")
        names = tuple(self.names) if self.names else tuple(f"A{i + 1}" for i in range(pos.shape[0]))
        if len(names) != pos.shape[0]:
            raise ValueError(f"{len(names)} names for {pos.shape[0]} accelerometers")
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"duplicate sensor names: {', '.join(dup)}")
        pos.setflags(write=False)
        ax.setflags(write=False)
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "axes", ax)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "meta", MappingProxyType(dict(self.meta)))

    @property
    def n(self) -> int:
        """Number of single-axis accelerometers N."""
        return int(self.positions.shape[0])

    @property
    def bounding_radius(self) -> float:
        """Largest lever arm max_i |r_i| [m]."""
        return float(np.max(_norms(self.positions)))

    def replace(self, **changes: Any) -> Layout:
        """Return a copy with some fields changed (validated again)."""
        fields = {
            "name": self.name,
            "size": self.size,
            "positions": self.positions,
            "axes": self.axes,
            "names": self.names,
            "meta": dict(self.meta),
        }
        fields.update(changes)
        return Layout(**fields)

    def with_meta(self, **changes: Any) -> Layout:
        """A copy with metadata keys added or changed; the geometry is kept bit for bit (not validated or
        normalised again, unlike :meth:`replace`)."""
        new = copy.copy(self)
        object.__setattr__(new, "meta", MappingProxyType({**self.meta, **changes}))
        return new

    def transformed(self, rotation: np.ndarray) -> Layout:
        """The layout with positions and axes both mapped by the 3x3 orthogonal matrix ``rotation``."""
        q = np.asarray(rotation, dtype=float)
        return self.replace(positions=self.positions @ q.T, axes=self.axes @ q.T)

    def to_mapping(self) -> dict[str, Any]:
        """The layout as a layout-file mapping (see :mod:`layout_opt.config.layout_file`)."""
        out: dict[str, Any] = {"name": self.name}
        for key in ("description", "source", "status"):
            if key in self.meta:
                out[key] = self.meta[key]
        out["size"] = self.size
        extra: dict[str, Any] = {}  # metadata that is not a layout-file key goes under meta: (a readable file)
        for key, value in self.meta.items():
            if key in ("units", "design_model", "meta"):
                out[key] = value
            elif key not in ("description", "source", "status"):
                extra[key] = value
        if extra:
            out["meta"] = {**dict(self.meta.get("meta") or {}), **extra}
        out["accelerometers"] = [
            {
                "name": nm,
                "position": [_clean(x) for x in p],
                "axis": [_clean(x) for x in u],
            }
            for nm, p, u in zip(self.names, self.positions, self.axes, strict=True)
        ]
        return out


def _norms(v: np.ndarray) -> np.ndarray:
    """Row norms |v_i| without overflow or underflow of the squares: rows whose plain norm overflows or
    lies below 1e-150 are divided by max_j |v_ij| first ([1e308, 1e308, 0] has the plain norm inf); the
    others keep the plain ``np.linalg.norm`` (bit for bit)."""
    with np.errstate(over="ignore", under="ignore"):
        norms = np.linalg.norm(v, axis=1)
    m = np.max(np.abs(v), axis=1)
    redo = (~np.isfinite(norms) | (norms < 1e-150)) & (m > 0)
    if np.any(redo):
        norms[redo] = m[redo] * np.linalg.norm(v[redo] / m[redo, None], axis=1)
    return norms


def _unit_rows(v: np.ndarray) -> np.ndarray:
    """v_i / |v_i| (no zero rows); rows whose plain norm overflows or underflows are divided by max_j |v_ij|
    first, the others are ``v / np.linalg.norm(v)`` bit for bit."""
    with np.errstate(over="ignore", under="ignore"):
        norms = np.linalg.norm(v, axis=1)
    redo = ~np.isfinite(norms) | (norms < 1e-150)
    out = v / np.where(redo, 1.0, norms)[:, None]
    if np.any(redo):
        w = v[redo] / np.max(np.abs(v[redo]), axis=1)[:, None]
        out[redo] = w / np.linalg.norm(w, axis=1)[:, None]
    return out


def _clean(x: float) -> float:
    """A float for files: exact zeros without sign, 15 significant digits."""
    v = float(f"{float(x):.15g}")
    return 0.0 if v == 0 else v
