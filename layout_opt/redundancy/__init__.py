"""Redundancy of a layout: parity space, fault detectability and isolability, failure combinatorics,
a parity (GLR) fault detection and isolation scheme with reconfiguration, and CasADi fault-tolerance
objectives for the optimiser.

Rooms (each module's docstring states its mathematics):

- :mod:`~layout_opt.redundancy.parity`     parity space, fault signatures, detectable / isolable faults
- :mod:`~layout_opt.redundancy.failures`   failure combinatorics: the parity criterion and the Woodbury
  downdate, batched over every pattern of k failures (exact enumeration or seeded sampling)
- :mod:`~layout_opt.redundancy.fdi`        the parity GLR test, the excitation (:class:`Motion`), fault
  injection and reconfiguration
- :mod:`~layout_opt.redundancy.objectives` CasADi functions for the optimiser (worst single-failure GDOP,
  isolability)
- :mod:`~layout_opt.redundancy.report`     the JSON vocabulary and text tables of ``layout-opt redundancy``,
  :func:`analyse` and the reference-layout study

Pure numerics; no I/O, no printing. For H of full column rank, the determinant lemma ties failures to
the parity space: det(H^T H - H_S^T H_S) = det(H^T H) det(P_SS), so the rows S can fail iff the
principal minor det P_SS != 0. Hence a single failure of i is survivable iff i is detectable
(P_ii > 0), and every pair of failures is survivable iff every single fault is isolable
(P_ii P_jj - P_ij^2 > 0): a layout tolerates two failures exactly when it isolates single faults.
"""

from .failures import (
    IDENT_TOL,
    MAX_PATTERNS,
    METHODS,
    MIN_SAMPLES,
    PATTERN_BUDGET,
    FailureAnalysis,
    FailureCount,
    PatternEvaluation,
    default_k_max,
    default_samples,
    evaluate_patterns,
    failure_analysis,
    remove_sensors,
    sample_patterns,
    single_failure_gdop,
)
from .fdi import (
    FDI_LIMIT,
    MOTIONS,
    FaultSimulation,
    Motion,
    ParityTest,
    check_fdi_size,
    clean_readings,
    detection_probability,
    motion_arrays,
    named_motion,
    simulate_fdi,
)
from .objectives import _symbolic_h as _symbolic_h  # noqa: F401 (kept importable for the shared kernel work)
from .objectives import _symbolic_inputs as _symbolic_inputs  # noqa: F401
from .objectives import (
    isolability_function,
    pair_indices,
    worst_single_failure_gdop_function,
)
from .parity import DETECT_TOL, ISOLATE_TOL, ParityAnalysis, parity_analysis, parity_basis
from .report import (
    REFERENCE_FDI,
    SOLVABLE_DEFINITION,
    TOLERATES_DEFINITION,
    analyse,
    default_model,
    failures_dict,
    fdi_dict,
    parity_dict,
    reference_data,
    report_dict,
    report_text,
    summary_text,
)

__all__ = [
    "DETECT_TOL",
    "ISOLATE_TOL",
    "IDENT_TOL",
    "MAX_PATTERNS",
    "PATTERN_BUDGET",
    "MIN_SAMPLES",
    "METHODS",
    "FDI_LIMIT",
    "MOTIONS",
    "ParityAnalysis",
    "FailureCount",
    "FailureAnalysis",
    "PatternEvaluation",
    "Motion",
    "FaultSimulation",
    "ParityTest",
    "parity_basis",
    "parity_analysis",
    "failure_analysis",
    "default_k_max",
    "default_samples",
    "evaluate_patterns",
    "sample_patterns",
    "detection_probability",
    "simulate_fdi",
    "clean_readings",
    "motion_arrays",
    "named_motion",
    "check_fdi_size",
    "remove_sensors",
    "pair_indices",
    "default_model",
    "parity_dict",
    "failures_dict",
    "fdi_dict",
    "report_dict",
    "report_text",
    "analyse",
    "reference_data",
    "summary_text",
    "REFERENCE_FDI",
    "SOLVABLE_DEFINITION",
    "TOLERATES_DEFINITION",
    "worst_single_failure_gdop_function",
    "isolability_function",
    "single_failure_gdop",
]
