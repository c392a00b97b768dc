"""The ``crb:`` section of a problem YAML: the motion shell and noise of the worst-case Cramér-Rao terms.

::

    objective: crb_worst           # or crb_f_alpha_worst, or inside weighted: / constraints / pareto
    crb:
      omega: 1.0                   # omega0 = |omega| of the shell [rad/s]
      sigma: 0.01                  # reading noise [m/s^2]: one number or one per sensing axis (N numbers)
      weights: {f: 1, alpha: 1, omega: 1}   # crb_worst = max_d w_f tr CRB_f + w_alpha tr CRB_alpha
                                             #                + w_omega tr CRB_omega (SI units)
      directions: 64               # Fibonacci hemisphere of the smoothed worst case (the solver's set)
      beta: 50                     # sharpness of the smoothed maximum (dimensionless)
      smoothing: mean              # mean (<= the set's max) | lse (>= it); layout_opt.crb.worst
      extra_directions: []         # optional directions [x, y, z] added to the set
      check_directions: 4096       # grid of the true worst-case search that reports the value
      exchange_tol: 1.0e-3         # layout-opt optimize: stop the exchange loop when (true - smoothed) / true
                                   # <= this for every worst-case term
      exchange_rounds: 16          # ... or after this many re-optimisations

The terms are defined for models 6, 11 and 12 (the Cramér-Rao bound itself does not depend on the
decoding model; model 9's exact layouts are blind to rotations about the body axes). The optimiser works
with T = S^2, S the smoothed worst case over the direction set; the value reported for a layout is its
true worst case over all directions (:mod:`layout_opt.terms`). ``layout_opt.optimize.worst_case.design_worst_case``
runs the exchange loop (add the true worst direction, sharpen beta, re-optimise) until the two agree;
``layout-opt optimize`` runs it after the multi-start whenever the objective or a constraint holds a
worst-case term (the registry's ``worst_over_directions``), with ``exchange_tol`` and ``exchange_rounds``.
With many directions IPOPT's exact Hessian is expensive to build: set ``solver: {options: {hessian:
limited-memory}}`` (what ``layout-opt crb-study`` uses).

Only this section is read here; errors are one line, ``file: crb.weights.f: ...``.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator

from ..errors import InputError
from .common import as_nonnegative, as_positive, as_vector3, validate_model

__all__ = ["CRBSpec", "CRBWeightsSpec", "crb_from_mapping"]


def _direction(v: Any) -> list[float]:
    """A non-zero 3-vector, normalised."""
    vec = as_vector3(v, nonzero=True)
    norm = math.sqrt(sum(x * x for x in vec))
    return [x / norm for x in vec]


_Direction = Annotated[list[float], BeforeValidator(_direction)]


class CRBWeightsSpec(BaseModel):
    """Weights of the three traces in ``crb_worst`` (non-negative, not all zero)."""

    model_config = ConfigDict(extra="forbid")

    f: Any = 1.0
    alpha: Any = 1.0
    omega: Any = 1.0

    @field_validator("f", "alpha", "omega", mode="before")
    @classmethod
    def _w(cls, v: Any) -> float:
        return as_nonnegative(v, "weight of a CRB trace")

    @model_validator(mode="after")
    def _some(self) -> CRBWeightsSpec:
        if self.f == 0 and self.alpha == 0 and self.omega == 0:
            raise ValueError("at least one weight must be positive")
        return self


class CRBSpec(BaseModel):
    """The validated ``crb:`` section (defaults: omega0 = 1 rad/s, sigma = 0.01 m/s^2, unit weights)."""

    model_config = ConfigDict(extra="forbid")

    omega: Any = 1.0
    sigma: Any = 0.01
    weights: CRBWeightsSpec = Field(default_factory=CRBWeightsSpec)
    directions: int = Field(default=64, ge=1, le=100_000)
    beta: Any = 50.0
    smoothing: Literal["mean", "lse"] = "mean"
    extra_directions: list[_Direction] = Field(default_factory=list)
    check_directions: int = Field(default=4096, ge=1, le=10_000_000)
    exchange_tol: Any = 1e-3
    exchange_rounds: int = Field(default=16, ge=0, le=1000)

    @field_validator("omega", mode="before")
    @classmethod
    def _omega(cls, v: Any) -> float:
        return as_positive(v, "omega0 [rad/s]")

    @field_validator("exchange_tol", mode="before")
    @classmethod
    def _tol(cls, v: Any) -> float:
        return as_positive(v, "relative tolerance of the exchange loop")

    @field_validator("beta", mode="before")
    @classmethod
    def _beta(cls, v: Any) -> float:
        return as_positive(v, "smoothing sharpness beta")

    @field_validator("sigma", mode="before")
    @classmethod
    def _sigma(cls, v: Any) -> float | list[float]:
        if isinstance(v, list):
            if not v:
                raise ValueError("expected a positive noise level [m/s^2] or a non-empty list of them")
            out = []
            for k, x in enumerate(v):
                try:
                    out.append(as_positive(x, "noise level [m/s^2]"))
                except ValueError as exc:
                    raise ValueError(f"entry {k}: {exc}") from None
            return out
        return as_positive(v, "noise level [m/s^2] (or a list, one per sensing axis)")

    def to_term_spec(self):
        """The core's :class:`~layout_opt.crb.worst.CRBTermSpec`."""
        from ..crb.worst import CRBTermSpec

        return CRBTermSpec.from_dict(self.model_dump(mode="json"))


def crb_from_mapping(section: Any, *, file: str | None = None) -> CRBSpec:
    """Validate a ``crb:`` mapping; :class:`InputError` naming ``crb.<key path>``."""
    if section is None:
        section = {}
    try:  # validated without the prefix (so unknown-key messages list the allowed keys), then prefixed
        return validate_model(CRBSpec, section, file=file)  # type: ignore[return-value]
    except InputError as err:
        key = "crb" if err.key in (None, "(top level)") else "crb" + (
            "" if err.key.startswith("[") else ".") + err.key
        raise InputError(err.message, file=err.file, key=key) from None
