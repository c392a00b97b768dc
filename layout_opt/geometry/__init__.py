"""Mounts, parameterisations theta -> layout and sensor units (pure numerics, no I/O).

:mod:`.base` declares the parameterisation interface and the smooth piece; :mod:`.registry` holds one class
per mount (its checks, pieces, layout -> piece map, bounding radius, box bounds, notes, dictionary form and
drawing); the parameterisations live in :mod:`.sphere`, :mod:`.mounts`, :mod:`.faces`, :mod:`.model9` and
:mod:`.orbits` and, for boards (outline, keep-outs, faces, parts with discrete orientations, footprints, the
two-board stack), :mod:`.board`.
"""

from .base import MountError, Parameterisation, SubProblem
from .faces import FACE_POINTS, FacePattern, face_patterns, octahedral_group, pattern_floor
from .sphere import BOX, SphereParameterisation
from .units import ALLOWED_AXES, AXIS_KINDS, UNIT_SIZES, check_units

__all__ = [
    "ALLOWED_AXES",
    "AXIS_KINDS",
    "BOX",
    "FACE_POINTS",
    "FacePattern",
    "MountError",
    "Parameterisation",
    "SubProblem",
    "SphereParameterisation",
    "UNIT_SIZES",
    "check_units",
    "face_patterns",
    "octahedral_group",
    "pattern_floor",
]
