"""Shared loading helpers: YAML reading and pydantic errors as one line naming file and key path."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import InputError, format_key_path

__all__ = ["read_yaml_mapping", "validate_model", "as_vector3", "as_positive", "as_nonnegative", "as_file_name"]

_FILE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


def as_file_name(value: Any) -> str:
    """A name used in file names (layouts, results directories); ValueError with the expectation otherwise."""
    if not isinstance(value, str) or not _FILE_NAME.match(value):
        raise ValueError(f"expected a file-name-safe string (letters, digits, '_', '.', '+', '-'), got {value!r}")
    return value


def read_yaml_mapping(path: str | Path, *, what: str) -> dict[str, Any]:
    """Read a YAML file that must hold a mapping; :class:`InputError` otherwise."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, expected a {what} YAML file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot be read ({exc})", file=str(path)) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise InputError(f"not valid YAML: {problem}{where}", file=str(path)) from None
    if not isinstance(data, dict):
        got = "an empty file" if data is None else f"a {type(data).__name__}"
        raise InputError(f"expected a mapping ({what}), got {got}", file=str(path), key="(top level)")
    return data


_PYDANTIC_MESSAGES = {
    "missing": "required key is missing",
    "string_type": "expected a string",
    "int_type": "expected an integer",
    "int_parsing": "expected an integer",
    "int_from_float": "expected an integer",
    "float_type": "expected a number",
    "float_parsing": "expected a number",
    "bool_type": "expected true or false",
    "bool_parsing": "expected true or false",
    "list_type": "expected a list",
    "dict_type": "expected a mapping",
    "model_type": "expected a mapping",
    "finite_number": "expected a finite number",
}


def validate_model(cls: type[BaseModel], data: Any, *, file: str | None, prefix: tuple = ()) -> BaseModel:
    """``cls.model_validate(data)`` with the first error as an :class:`InputError`."""
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        loc = tuple(prefix) + tuple(err.get("loc", ()))
        raise InputError(_message(err, cls, loc), file=file, key=format_key_path(loc)) from None


def _message(err: dict, cls: type[BaseModel], loc: tuple) -> str:
    kind = err.get("type", "")
    if kind == "value_error":
        msg = str(err.get("msg", ""))
        return msg.removeprefix("Value error, ")
    if kind == "extra_forbidden":
        allowed = _allowed_keys(cls, loc)
        return "unknown key" + (f" (allowed: {', '.join(allowed)})" if allowed else "")
    if kind in ("literal_error", "enum"):
        expected = err.get("ctx", {}).get("expected", "")
        return f"expected one of {expected}, got {err.get('input')!r}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return f"{err.get('msg', '')[0].lower()}{err.get('msg', '')[1:]}, got {err.get('input')!r}"
    if kind in _PYDANTIC_MESSAGES:
        text = _PYDANTIC_MESSAGES[kind]
        if kind != "missing":
            text += f", got {err.get('input')!r}"
        return text
    return str(err.get("msg", "invalid value"))


def _allowed_keys(cls: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the model that owns the unknown key (walks nested models by the location)."""
    model: Any = cls
    for part in loc[:-1]:
        if isinstance(part, int) or model is None:
            continue
        field = getattr(model, "model_fields", {}).get(part)
        if field is None:
            return []
        model = _inner_model(field.annotation)
    if model is None or not hasattr(model, "model_fields"):
        return []
    return [f.alias or name for name, f in model.model_fields.items()]


def _inner_model(annotation: Any) -> Any:
    import typing

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


def as_vector3(value: Any, *, nonzero: bool = False) -> list[float]:
    """Three finite numbers (a list); ValueError with the expectation otherwise."""
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ValueError(f"expected three finite numbers [x, y, z], got {value!r}")
    out = []
    for x in value:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)):
            raise ValueError(f"expected three finite numbers [x, y, z], got {value!r}")
        out.append(float(x))
    if nonzero and all(x == 0 for x in out):
        raise ValueError(f"expected a non-zero direction, got {value!r}")
    return out


def as_positive(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise ValueError(f"expected a positive finite number ({what}), got {value!r}")
    if value <= 0:
        raise ValueError(f"expected a positive finite number ({what}), got {value!r}")
    return float(value)


def as_nonnegative(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise ValueError(f"expected a non-negative finite number ({what}), got {value!r}")
    if value < 0:
        raise ValueError(f"expected a non-negative finite number ({what}), got {value!r}")
    return float(value)
