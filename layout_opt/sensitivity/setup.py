"""The settings of the sensitivity objective (:class:`SensitivitySetup`) and the one code path from a
validated ``sensitivity:`` section, as plain data, to them (:func:`setup_from_dict`)."""

from __future__ import annotations

from dataclasses import dataclass

from ..model import MODELS
from ..model.motion import MotionStates, concatenate_states, constant_states, sinusoidal_states, with_gravity
from .error_model import ErrorModel

__all__ = ["SensitivitySetup", "setup_from_dict"]


@dataclass(frozen=True, eq=False)
class SensitivitySetup:
    """Everything the sensitivity objective needs, without YAML (see config.sensitivity.SensitivitySpec).

    Parameters
    ----------
    errors : ErrorModel
    states : MotionStates
    model : str
        Decoding model.
    method : {"analytic", "saa"}
        First-order closed form, or first order + a sample-average approximation of the remainder
        over K fixed draws (common random numbers from ``seed``: deterministic and smooth).
    saa_samples : int
        Upper bound of K (K itself is chosen from a pilot's standard error, objective.saa_plan).
    seed : int
    weights : (float, float)
        (w_linear, w_angular) of the scalar objective w_l mse_linear + w_a a^2 mse_angular.
    samples : int
        Monte-Carlo samples for reports (the CLI).
    """

    errors: ErrorModel
    states: MotionStates
    model: str = "9"
    method: str = "analytic"
    saa_samples: int = 64
    seed: int = 0
    weights: tuple[float, float] = (1.0, 1.0)
    samples: int = 4000

    def __post_init__(self) -> None:
        if str(self.model) not in MODELS:
            raise ValueError(f"unknown model {self.model!r}; expected one of {', '.join(MODELS)}")
        if self.method not in ("analytic", "saa"):
            raise ValueError(f"method must be 'analytic' or 'saa', got {self.method!r}")
        if int(self.saa_samples) < 1:
            raise ValueError(f"saa_samples must be >= 1, got {self.saa_samples!r}")
        object.__setattr__(self, "model", str(self.model))


def setup_from_dict(section: dict) -> SensitivitySetup:
    """The :class:`SensitivitySetup` of a *validated* ``sensitivity:`` section as plain data.

    ``section`` is what :class:`layout_opt.config.sensitivity.SensitivitySpec` dumps (defaults filled
    in, ``None`` values left out); the problem carries it as JSON so that it stays hashable. This is
    the one place where a section becomes errors, motion states and objective settings, used by the
    configuration layer and by the compiled objective alike (the core reads no YAML).
    """
    errors = ErrorModel(position=section["position_error"], axis=section["axis_error"],
                        distribution=section["distribution"], scale_factor=section["scale_factor_error"],
                        bias=section["bias_error"])
    parts = []
    for e in section["excitation"]:
        s = e.get("sinusoid")
        if s is not None:
            parts.append(sinusoidal_states(linear_amplitude=s["linear_amplitude"],
                                           angular_amplitude=s["angular_acceleration_amplitude"],
                                           frequency=s["frequency"], duration=s.get("duration"),
                                           steps=s["steps"], initial_rate=s["initial_angular_velocity"]))
        else:
            parts.append(constant_states([(e["specific_force"], e["angular_acceleration"],
                                           e.get("angular_velocity") or (0.0, 0.0, 0.0))]))
    states = concatenate_states(parts)
    if section["gravity"]:
        states = with_gravity(states, direction=section["gravity_direction"])
    obj = section["objective"]
    w = obj["weights"]
    return SensitivitySetup(errors=errors, states=states, model=str(section["model"]), method=obj["method"],
                            saa_samples=obj["saa_samples"], seed=section["seed"],
                            weights=(w["linear"], w["angular"]), samples=section["samples"])
