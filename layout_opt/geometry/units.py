"""Sensor units and axis kinds: how many sensing axes share one mounting point, and how they may point.

* ``single``   : one axis per point (N points).
* ``dual``     : two orthogonal axes per point (N/2 points), as the seed paper's dual-axis parts.
* ``triaxial`` : an orthonormal triad per point (N/3 points), as MEMS triaxial parts.

Axis kinds: ``free`` (any unit vector / any orthonormal frame), ``tangent`` (in the tangent plane of the
mount at the point), ``aligned`` (the body axes; triaxial units only).
"""

from __future__ import annotations

__all__ = ["UNIT_SIZES", "AXIS_KINDS", "ALLOWED_AXES", "check_units"]

UNIT_SIZES: dict[str, int] = {"single": 1, "dual": 2, "triaxial": 3}
AXIS_KINDS = ("free", "tangent", "aligned")

# Which axis kinds each unit supports (a triad cannot be tangent: a tangent plane holds two axes).
ALLOWED_AXES: dict[str, tuple[str, ...]] = {
    "single": ("free", "tangent"),
    "dual": ("free", "tangent"),
    "triaxial": ("free", "aligned"),
}


def check_units(n: int, units: str, axes: str) -> None:
    """Raise ValueError (one line, the invariant and the offending value) for an impossible combination."""
    if units not in UNIT_SIZES:
        raise ValueError(f"unknown units {units!r}; expected one of {', '.join(UNIT_SIZES)}")
    if axes not in AXIS_KINDS:
        raise ValueError(f"unknown axes {axes!r}; expected one of {', '.join(AXIS_KINDS)}")
    k = UNIT_SIZES[units]
    if n % k:
        raise ValueError(f"n = {n} is not a multiple of the unit size {k} (units: {units})")
    if axes not in ALLOWED_AXES[units]:
        why = {
            ("triaxial", "tangent"): "a tangent plane holds only two orthogonal axes, a triad needs three",
            ("single", "aligned"): "aligned axes are the body axes of a triaxial part",
            ("dual", "aligned"): "aligned axes are the body axes of a triaxial part",
        }[(units, axes)]
        raise ValueError(
            f"{units} units cannot have {axes} axes: {why} (allowed: {', '.join(ALLOWED_AXES[units])})"
        )
