"""Pure numerical core: layouts, observation models, indices and decoders (numpy only, no I/O)."""

from . import kernel
from .indices import (
    DEFAULT_RTOL,
    VALIDITY_TOL,
    Evaluation,
    Indices,
    ModelReport,
    decoder,
    evaluate,
    evaluate_model,
    gdop_indices,
    lower_bounds,
    noise_sigma,
)
from .layout import Layout
from .observation import (
    MODELS,
    SIX_UNKNOWNS,
    ModelSpec,
    nuisance_columns,
    observation_matrix,
    rate_coefficients,
    six_columns,
    specific_force_field,
)

__all__ = [
    "DEFAULT_RTOL",
    "VALIDITY_TOL",
    "Evaluation",
    "Indices",
    "Layout",
    "MODELS",
    "ModelReport",
    "ModelSpec",
    "SIX_UNKNOWNS",
    "decoder",
    "evaluate",
    "kernel",
    "evaluate_model",
    "gdop_indices",
    "lower_bounds",
    "noise_sigma",
    "nuisance_columns",
    "observation_matrix",
    "rate_coefficients",
    "six_columns",
    "specific_force_field",
]
