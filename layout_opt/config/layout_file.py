"""The layout file: a YAML contract that other tools and checks read and write.

::

    name: paper-spherical-12          # required, used in file names
    size: 0.035                       # required: a [m], the normalising length
    description: ...                  # optional free text
    source: ...                       # optional: where the geometry comes from
    status: documented                # optional: documented | reconstruction | guess | derived | optimised
    units: [[A1, A2], [A3, A4]]       # optional: sensor names grouped into dual/triaxial units
    design_model: "6"                 # optional: the decoding model the layout was designed for ("6" | "9" |
                                      # "11" | "12"); written by `layout-opt optimize`, the analyses' default
    meta: {...}                       # optional: anything else, carried along untouched
    accelerometers:                   # required, one entry per single-axis accelerometer
      - {name: A1, position: [0.035, 0, 0], axis: [0, 0, 1]}   # position [m], axis non-zero

Axes are normalised on load. Every error is one line: file, key path, what was expected. ``size`` must lie
in 1 um .. 1 km (:data:`~layout_opt.config.common.SIZE_RANGE`); outside 1 mm .. 10 m it is accepted with a
warning line on stderr.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, field_validator, model_validator

from ..errors import InputError, short_repr
from ..model.layout import Layout, LayoutError
from .common import (
    as_file_name,
    as_size,
    as_vector3,
    read_yaml_mapping,
    validate_model,
    warn_unusual_size,
)

__all__ = ["LayoutFile", "load_layout", "layout_from_mapping", "STATUSES", "MODEL_NAMES", "as_model_name",
           "design_model", "choose_model"]

STATUSES = ("documented", "reconstruction", "guess", "derived", "optimised")
MODEL_NAMES = ("6", "9", "11", "12")


def as_model_name(value: Any) -> str:
    """A decoding model name ("6", "9", "11", "12"; an integer is accepted too); ValueError otherwise."""
    s = str(value) if isinstance(value, (int, str)) and not isinstance(value, bool) else None
    if s not in MODEL_NAMES:
        raise ValueError(f"expected one of '6', '9', '11', '12', got {short_repr(value)}")
    return s


def design_model(layout: Layout) -> str | None:
    """The model the layout was designed for (the layout file's ``design_model``), if recorded."""
    value = layout.meta.get("design_model")
    return str(value) if value is not None else None


def choose_model(layout: Layout, *, given: tuple = (), after: tuple = (), default: Any,
                 default_why: str) -> dict[str, str]:
    """The decoding model of an analysis and why: the first of ``given`` (``(model or None, reason)`` pairs,
    e.g. a command-line flag), the layout's :func:`design_model`, ``after`` (pairs), else ``default``
    (a model name, or a callable returning one) - which the text then calls a default.

    Returns ``{"model", "source", "text"}``; ``source`` is ``"given"``, ``"design_model"`` or ``"default"``,
    ``text`` e.g. ``"model 6 (the model this layout was designed for)"``.
    """
    for model, why in given:
        if model is not None:
            return {"model": str(model), "source": "given", "text": f"model {model} ({why})"}
    dm = design_model(layout)
    if dm is not None:
        return {"model": dm, "source": "design_model", "text": f"model {dm} (the model this layout was designed for)"}
    for model, why in after:
        if model is not None:
            return {"model": str(model), "source": "given", "text": f"model {model} ({why})"}
    model = default() if callable(default) else default
    return {"model": str(model), "source": "default",
            "text": f"model {model} (a default: {default_why}; the layout file records no design_model)"}


class AccelerometerEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str
    position: Any
    axis: Any

    @field_validator("name", mode="before")
    @classmethod
    def _name(cls, v: Any) -> str:
        if not isinstance(v, str) or not v.strip():
            raise ValueError(f"expected a non-empty string, got {short_repr(v)}")
        return v

    @field_validator("position", mode="before")
    @classmethod
    def _position(cls, v: Any) -> list[float]:
        return as_vector3(v)

    @field_validator("axis", mode="before")
    @classmethod
    def _axis(cls, v: Any) -> list[float]:
        return as_vector3(v, nonzero=True)


class LayoutFile(BaseModel):
    """Schema of a layout file (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")

    name: str
    size: Any
    accelerometers: list[AccelerometerEntry]
    description: str | None = None
    source: str | None = None
    status: str | None = None
    units: list[list[str]] | None = None
    design_model: Any = None
    meta: dict[str, Any] | None = None

    @field_validator("name", mode="before")
    @classmethod
    def _name(cls, v: Any) -> str:
        return as_file_name(v)

    @field_validator("size", mode="before")
    @classmethod
    def _size(cls, v: Any) -> float:
        return as_size(v, "the normalising length a in metres")

    @field_validator("design_model", mode="before")
    @classmethod
    def _design_model(cls, v: Any) -> str | None:
        return None if v is None else as_model_name(v)

    @field_validator("accelerometers", mode="before")
    @classmethod
    def _accels(cls, v: Any) -> Any:
        if not isinstance(v, list) or not v:
            raise ValueError(f"expected a non-empty list of accelerometers, got {short_repr(v)}")
        return v

    @field_validator("status")
    @classmethod
    def _status(cls, v: str | None) -> str | None:
        if v is not None and v not in STATUSES:
            raise ValueError(f"expected one of {', '.join(STATUSES)}, got {short_repr(v)}")
        return v

    @model_validator(mode="after")
    def _names_unique_and_units(self) -> LayoutFile:
        seen: dict[str, int] = {}
        for i, acc in enumerate(self.accelerometers):
            if acc.name in seen:
                raise ValueError(
                    f"accelerometers[{i}].name: duplicate name {short_repr(acc.name)} "
                    f"(also accelerometers[{seen[acc.name]}])"
                )
            seen[acc.name] = i
        if self.units is not None:
            used: set[str] = set()
            for k, group in enumerate(self.units):
                for nm in group:
                    if nm not in seen:
                        raise ValueError(f"units[{k}]: unknown accelerometer {short_repr(nm)}")
                    if nm in used:
                        raise ValueError(f"units[{k}]: accelerometer {short_repr(nm)} is in two units")
                    used.add(nm)
        return self


def layout_from_mapping(data: Any, *, file: str | None = None) -> Layout:
    """Validate a layout-file mapping and build the :class:`Layout`."""
    if not isinstance(data, dict):
        raise InputError(f"expected a mapping, got a {type(data).__name__}", file=file, key="(top level)")
    try:
        spec = validate_model(LayoutFile, data, file=file)
    except InputError as err:
        # Cross-field errors carry their own key path at the front of the message.
        if err.key == "(top level)" and ": " in err.message and err.message.split(": ")[0].startswith(
            ("accelerometers[", "units[")
        ):
            key, msg = err.message.split(": ", 1)
            raise InputError(msg, file=file, key=key) from None
        raise
    meta: dict[str, Any] = {}
    for key in ("description", "source", "status"):
        value = getattr(spec, key)
        if value is not None:
            meta[key] = value
    if spec.units is not None:
        meta["units"] = [list(g) for g in spec.units]
    if spec.meta is not None:
        meta["meta"] = dict(spec.meta)
    if spec.design_model is not None:
        meta["design_model"] = spec.design_model
    try:
        layout = Layout(
            name=spec.name,
            size=spec.size,
            positions=[a.position for a in spec.accelerometers],
            axes=[a.axis for a in spec.accelerometers],
            names=tuple(a.name for a in spec.accelerometers),
            meta=meta,
        )
    except LayoutError as exc:  # derived values (lever ratios, axis norms) out of range
        key = ("size" if exc.field == "size" else "accelerometers" if exc.index is None
               else f"accelerometers[{exc.index}].{exc.field}")
        raise InputError(str(exc), file=file, key=key) from None
    warn_unusual_size(layout.size, file=file, key="size")
    return layout


def load_layout(path: str | Path) -> Layout:
    """Load and validate a layout file; :class:`~layout_opt.errors.InputError` on bad input."""
    if Path(path).suffix.lower() in (".csv", ".json"):
        from .layout_csv import load_layout_export
        return load_layout_export(path)
    data = read_yaml_mapping(path, what="layout file")
    return layout_from_mapping(data, file=str(path))
