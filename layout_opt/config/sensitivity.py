"""The ``sensitivity:`` section of a problem YAML: installation-error model, excitation and objective.

::

    sensitivity:
      model: "9"                 # decoder model: "6" | "9" | "11" | "12"
      position_error: 0.001      # delta_r [m] (half-width if uniform, sigma if normal)
      axis_error: 0.01           # delta_theta [rad], each of the two axis angles
      distribution: uniform      # uniform | normal
      scale_factor_error: 0.0    # optional, relative
      bias_error: 0.0            # optional [m/s^2]
      samples: 4000              # Monte-Carlo samples (the CLI's default)
      seed: 0
      gravity: false             # true: add G0 = 9.80665 m/s^2 along gravity_direction to every state's f
      gravity_direction: [0, 0, 1]
      excitation:                # list of constant states and/or sinusoids (default: the paper's sinusoid)
        - {specific_force: [0.1, 0.5, 0.2], angular_acceleration: [10, 5, 5], angular_velocity: [1, 1, 1]}
        - sinusoid: {frequency: 1.0, linear_amplitude: [0.1, 0.5, 0.2],
                     angular_acceleration_amplitude: [10, 5, 5], steps: 100}
      objective:                 # how the optimiser uses it (layout_opt.sensitivity.sensitivity_function)
        method: analytic         # analytic (first order) | saa (first order + sample average of the remainder)
        saa_samples: 64          # saa: at most this many fixed draws (K chosen from a pilot's standard error)
        weights: {linear: 1.0, angular: 1.0}   # w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2

Only this section is read (:func:`load_sensitivity_section`); other keys of the file are left to the
problem loader. Errors are one line: ``file: sensitivity.excitation[0].specific_force: ...``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..errors import InputError
from ..sensitivity import (
    ErrorModel,
    MotionStates,
    SensitivitySetup,
    setup_from_dict,
)
from .common import as_nonnegative, as_positive, as_vector3, read_yaml_mapping, validate_model
from .layout_file import as_model_name

MAX_SAMPLES = 100_000_000  # Monte-Carlo samples a section or --samples may ask for

__all__ = ["MAX_SAMPLES", "SensitivitySpec", "ExcitationSpec", "SinusoidSpec", "load_sensitivity_section",
           "load_sensitivity_file", "sensitivity_from_mapping"]


class SinusoidSpec(BaseModel):
    """The paper's time-domain excitation (defaults: its values)."""

    model_config = ConfigDict(extra="forbid")

    frequency: Any = 1.0
    linear_amplitude: Any = (0.1, 0.5, 0.2)
    angular_acceleration_amplitude: Any = (10.0, 5.0, 5.0)
    initial_angular_velocity: Any = (0.0, 0.0, 0.0)
    duration: Any = None
    steps: int = Field(default=100, ge=1, le=100000)

    @field_validator("frequency", mode="before")
    @classmethod
    def _freq(cls, v: Any) -> float:
        return as_positive(v, "frequency [Hz]")

    @field_validator("duration", mode="before")
    @classmethod
    def _dur(cls, v: Any) -> float | None:
        return None if v is None else as_positive(v, "duration [s]")

    @field_validator("linear_amplitude", "angular_acceleration_amplitude", "initial_angular_velocity",
                     mode="before")
    @classmethod
    def _vec(cls, v: Any) -> list[float]:
        return as_vector3(v)


class ExcitationSpec(BaseModel):
    """One excitation entry: a constant state (f, alpha, w) or ``sinusoid: {...}``."""

    model_config = ConfigDict(extra="forbid")

    specific_force: Any = None
    angular_acceleration: Any = None
    angular_velocity: Any = None
    sinusoid: SinusoidSpec | None = None

    @field_validator("specific_force", "angular_acceleration", "angular_velocity", mode="before")
    @classmethod
    def _vec(cls, v: Any) -> list[float]:
        return as_vector3(v)

    @model_validator(mode="after")
    def _kind(self) -> ExcitationSpec:
        constant = [k for k in ("specific_force", "angular_acceleration", "angular_velocity")
                    if getattr(self, k) is not None]
        if self.sinusoid is not None and constant:
            raise ValueError(f"give either sinusoid or a constant state, not both (also got {', '.join(constant)})")
        if self.sinusoid is None and (self.specific_force is None or self.angular_acceleration is None):
            raise ValueError("a constant state needs specific_force [m/s^2] and angular_acceleration [rad/s^2] "
                             "(angular_velocity [rad/s] optional), or give sinusoid: {...}")
        return self


class WeightsSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    linear: Any = 1.0
    angular: Any = 1.0

    @field_validator("linear", "angular", mode="before")
    @classmethod
    def _w(cls, v: Any) -> float:
        return as_nonnegative(v, "objective weight")

    @model_validator(mode="after")
    def _some(self) -> WeightsSpec:
        if self.linear == 0 and self.angular == 0:
            raise ValueError("at least one objective weight must be positive")
        return self


class ObjectiveSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    method: Literal["analytic", "saa"] = "analytic"
    saa_samples: int = Field(default=64, ge=1, le=100000)
    weights: WeightsSpec = Field(default_factory=WeightsSpec)


class SensitivitySpec(BaseModel):
    """The validated ``sensitivity:`` section (defaults: the paper's values)."""

    model_config = ConfigDict(extra="forbid")

    model: Literal["6", "9", "11", "12"] = "9"
    position_error: Any = 1e-3
    axis_error: Any = 0.01
    distribution: Literal["uniform", "normal"] = "uniform"
    scale_factor_error: Any = 0.0
    bias_error: Any = 0.0
    samples: int = Field(default=4000, ge=2, le=MAX_SAMPLES)
    seed: int = Field(default=0, ge=0)
    gravity: bool = False
    gravity_direction: Any = (0.0, 0.0, 1.0)
    excitation: list[ExcitationSpec] = Field(default_factory=lambda: [ExcitationSpec(sinusoid=SinusoidSpec())])
    objective: ObjectiveSpec = Field(default_factory=ObjectiveSpec)

    @field_validator("model", mode="before")
    @classmethod
    def _model(cls, v: Any) -> Any:
        return str(v) if isinstance(v, int) and not isinstance(v, bool) else v

    @field_validator("excitation", mode="before")
    @classmethod
    def _exc(cls, v: Any) -> Any:
        if isinstance(v, list) and not v:
            raise ValueError("expected a non-empty list of excitation entries (constant states or sinusoid: {...})")
        return v

    @field_validator("position_error", mode="before")
    @classmethod
    def _pos(cls, v: Any) -> float:
        return as_nonnegative(v, "position error [m]")

    @field_validator("axis_error", mode="before")
    @classmethod
    def _axis(cls, v: Any) -> float:
        return as_nonnegative(v, "axis error [rad]")

    @field_validator("scale_factor_error", mode="before")
    @classmethod
    def _scale(cls, v: Any) -> float:
        return as_nonnegative(v, "relative scale-factor error")

    @field_validator("bias_error", mode="before")
    @classmethod
    def _bias(cls, v: Any) -> float:
        return as_nonnegative(v, "bias error [m/s^2]")

    @field_validator("gravity_direction", mode="before")
    @classmethod
    def _gdir(cls, v: Any) -> list[float]:
        return as_vector3(v, nonzero=True)

    # -- the pure objects -------------------------------------------------------------------------
    def error_model(self) -> ErrorModel:
        return self.to_setup().errors

    def states(self) -> MotionStates:
        """All excitation entries' states, concatenated, with gravity added if asked."""
        return self.to_setup().states

    def to_setup(self) -> SensitivitySetup:
        """The core's setup, built by :func:`layout_opt.sensitivity.setup_from_dict` (one code path)."""
        return setup_from_dict(self.model_dump(mode="json", exclude_none=True))


def sensitivity_from_mapping(section: Any, *, file: str | None = None,
                             default_model: str | None = None) -> SensitivitySpec:
    """Validate a ``sensitivity:`` mapping; :class:`InputError` naming ``sensitivity.<key path>``.

    ``default_model``: the decoding model when the section names none (else ``"9"``, the paper's). Without
    it, ``"model" in spec.model_fields_set`` tells whether the section named its model.
    """
    if section is None:
        section = {}
    if default_model is not None and isinstance(section, dict) and "model" not in section:
        section = {**section, "model": default_model}
    try:  # validated without the prefix (so unknown-key messages list the allowed keys), then prefixed
        spec = validate_model(SensitivitySpec, section, file=file)
    except InputError as err:
        key = "sensitivity" if err.key in (None, "(top level)") else "sensitivity" + (
            "" if err.key.startswith("[") else ".") + err.key
        raise InputError(err.message, file=err.file, key=key) from None
    return spec


def load_sensitivity_section(path: str | Path) -> SensitivitySpec:
    """Read only the ``sensitivity:`` section of a problem YAML file (model default: ``"9"``)."""
    return load_sensitivity_file(path)[0]


def load_sensitivity_file(path: str | Path) -> tuple[SensitivitySpec, str | None]:
    """The ``sensitivity:`` section of a problem YAML file and the file's top-level ``model`` (if given).

    The section's ``model`` is its own when it names one (``"model" in spec.model_fields_set``), else ``"9"``;
    the caller chooses between that default, the layout's design model and the problem's model.
    """
    data = read_yaml_mapping(path, what="problem")
    if "sensitivity" not in data:
        raise InputError("no sensitivity section (expected a mapping 'sensitivity:' with the error model and "
                         "the excitation)", file=str(path), key="sensitivity")
    spec = sensitivity_from_mapping(data["sensitivity"], file=str(path))
    problem_model = None
    if "model" in data:
        try:
            problem_model = as_model_name(data["model"])
        except ValueError as exc:
            raise InputError(str(exc), file=str(path), key="model") from None
    return spec, problem_model
