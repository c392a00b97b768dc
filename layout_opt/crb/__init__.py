"""Cramér-Rao bounds of (f, alpha, omega) for accelerometer arrays, an ML estimator and worst-case terms.

Pure numerics, no I/O (docs/crb.md has the derivations):

* :mod:`.fisher` - the Jacobian rows and Fisher information, single sample and window, written once for
  numpy and CasADi;
* :mod:`.bound`  - the bound, its rank, the unidentifiable directions, the indices tau_f_alpha and
  omega_index;
* :mod:`.ml`     - the Gauss-Newton ML estimator and its seeded Monte-Carlo;
* :mod:`.worst`  - the worst case over directions of omega (smoothed CasADi terms, true numpy search).
"""

from .bound import DEFAULT_SIGMA, CRBResult, Window, crb, crb_arrays, describe_direction, rate_coupling
from .fisher import PARAMETERS, WINDOW_PARAMETERS, fisher, sensor_rows, window_fisher, window_rows
from .ml import MLEstimate, MonteCarloResult, ml_estimate, monte_carlo, simulate_readings
from .worst import (
    TERMS,
    CRBTermSpec,
    WorstCase,
    direction_values,
    hemisphere_directions,
    true_worst_case,
    worst_case_expression,
    worst_case_function,
)

__all__ = [
    "DEFAULT_SIGMA",
    "PARAMETERS",
    "TERMS",
    "WINDOW_PARAMETERS",
    "CRBResult",
    "CRBTermSpec",
    "MLEstimate",
    "MonteCarloResult",
    "Window",
    "WorstCase",
    "crb",
    "crb_arrays",
    "describe_direction",
    "direction_values",
    "fisher",
    "hemisphere_directions",
    "ml_estimate",
    "monte_carlo",
    "rate_coupling",
    "sensor_rows",
    "simulate_readings",
    "true_worst_case",
    "window_fisher",
    "window_rows",
    "worst_case_expression",
    "worst_case_function",
]
