"""Physical constants of the package, defined once.

G0 is standard gravity (CGPM 1901, ISO 80000-3): the magnitude of the gravity reaction in every
"gravity on" excitation and the factor of ug -> m/s^2 noise-density conversions.
"""

from __future__ import annotations

__all__ = ["G0"]

G0 = 9.80665  # standard gravity [m/s^2]
