"""The ``pareto:`` section of a problem YAML and the loader of a Pareto problem file.

::

    pareto:
      objectives: [gdop, sensitivity]   # minimise both: the first subject to sweeps of bounds on the second
                                        # (a third term: a grid of bounds on the second and third)
      points: 15                        # epsilon points including the two anchors
      starts: 2                         # random starts per point besides the warm start
      weighted: 0                       # weighted-sum seeding points
      seed: 0
      values: [6, 7, 8]                 # for a sweep objective (n or size) instead of an epsilon sweep
      noise_sigma: 0.01                 # [m/s^2], the size sweep's accelerometer noise
      spacing: linear                   # linear | log: spacing of the epsilon bounds
      reference_starts: false           # true: the references (where on the mount) are extra starts
      refine: 0                         # extra points bisecting the steepest gap of the front

The rest of the file is the problem (:func:`layout_opt.config.problem.problem_from_mapping`), with an
optional ``sensitivity:`` section (:mod:`layout_opt.config.sensitivity`) and ``references:`` (layout
files, relative to the problem file). Errors are one line naming the file and the key path.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from ..errors import InputError
from ..pareto import SWEEP_ONLY, SWEEPS, TERMS, FrontSpec
from .common import read_yaml_mapping, validate_model
from .problem import problem_from_mapping

__all__ = ["ParetoSection", "load_pareto_problem"]


class ParetoSection(BaseModel):
    """The validated ``pareto:`` section (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")

    objectives: list[str] = Field(min_length=2, max_length=3)
    points: int = Field(default=15, ge=2)
    starts: int = Field(default=2, ge=0)
    weighted: int = Field(default=0, ge=0)
    seed: int = Field(default=0, ge=0)
    values: list[float] = Field(default_factory=list)
    reference_starts: bool = False
    refine: int = Field(default=0, ge=0)
    noise_sigma: float = Field(default=0.0, ge=0)
    spacing: Literal["linear", "log"] = "linear"


def load_pareto_problem(path: str | Path):
    """(problem, FrontSpec, sensitivity setup or None, reference layout paths, solver section (``.name``,
    ``.options``), reference_starts) of a pareto problem file; :class:`InputError` naming the key path otherwise."""
    data = read_yaml_mapping(path, what="problem")
    if "pareto" not in data:
        raise InputError("expected a pareto: section (objectives: [a, b], points: K)", file=str(path), key="pareto")
    data = dict(data)
    sec: ParetoSection = validate_model(ParetoSection, data.pop("pareto") or {}, file=str(path),
                                        prefix=("pareto",))  # type: ignore[assignment]
    for i, o in enumerate(sec.objectives):
        if o not in TERMS and o not in SWEEPS and o not in SWEEP_ONLY:
            raise InputError(f"unknown objective {o!r} (terms: {', '.join(TERMS)}; sweeps: {', '.join(SWEEPS)})",
                             file=str(path), key=f"pareto.objectives[{i}]")
    problem, solver = problem_from_mapping(data, file=str(path))
    setup = None
    if data.get("sensitivity") is not None:
        from .sensitivity import sensitivity_from_mapping

        setup = sensitivity_from_mapping(data["sensitivity"], file=str(path)).to_setup()
    if "sensitivity" in sec.objectives or "size" in sec.objectives:
        if setup is None:
            raise InputError("this front needs a sensitivity: section (installation errors)", file=str(path),
                             key="sensitivity")
    try:
        spec = FrontSpec(objectives=tuple(sec.objectives), points=sec.points, starts=sec.starts,
                         weighted=sec.weighted, seed=sec.seed, values=tuple(sec.values),
                         noise_sigma=sec.noise_sigma, spacing=sec.spacing, refine=sec.refine)
    except ValueError as exc:
        raise InputError(str(exc), file=str(path), key="pareto") from None
    if problem.model == "9":
        raise InputError("pareto fronts need a smooth mount; model 9's face patterns are not supported (use model "
                         "6, 11 or 12)", file=str(path), key="model")
    refs = []
    for i, r in enumerate(data.get("references") or []):
        p = Path(path).parent / r
        if not p.is_file():
            raise InputError(f"no such layout file {str(p)!r}", file=str(path), key=f"references[{i}]")
        refs.append(p)
    if spec.sweep is None:
        from ..optimize import get_solver

        if not get_solver(solver.name).constraints:
            raise InputError(f"solver {solver.name} does not support inequality constraints, which the epsilon "
                             "bounds of a front are (use ipopt, nlopt:LD_SLSQP, nlopt:LD_MMA, nlopt:LD_CCSAQ, ...)",
                             file=str(path), key="solver.name")
    return problem, spec, setup, refs, solver, sec.reference_starts
