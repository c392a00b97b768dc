"""Shared loading helpers: YAML reading and pydantic errors as one line naming file and key path.

The YAML loader (:func:`read_yaml_mapping`) is PyYAML's safe loader with these differences, each a
refusal with one line naming the file (and the line) rather than a crash or a silent surprise:

* files over :data:`MAX_FILE_BYTES` are not read (``/dev/zero`` would never end);
* nesting deeper than :data:`MAX_DEPTH` is refused (Python's recursion limit would end it otherwise);
* anchors and aliases may stand for at most :data:`ALIAS_BUDGET` nodes in total beyond the nodes written
  out, and an alias may not contain itself (an "alias bomb" of nine nested nine-fold aliases is 1.5 kB of
  text and 9^9 values);
* a key given twice in one mapping is an error (PyYAML keeps the last silently);
* integers of more than :data:`MAX_INT_DIGITS` digits are refused;
* floats written without a dot or without an exponent sign (``35e-3``, ``1E5``, ``1.0e5``), strings in
  YAML 1.1, are read as numbers (YAML 1.2 does).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import InputError, format_key_path, input_warning, short_repr

__all__ = ["read_yaml_mapping", "validate_model", "as_vector3", "as_positive", "as_nonnegative", "as_file_name",
           "as_size", "warn_unusual_size", "finite_float", "available_cores", "check_workers",
           "check_design_size", "MAX_DESIGN_N", "MAX_DESIGN_N_LINEAR", "MAX_NAME_LENGTH",
           "SIZE_RANGE", "USUAL_SIZE_RANGE"]

MAX_FILE_BYTES = 10 * 1024 * 1024  # an input file above 10 MB is refused (layouts and problems are kB)
MAX_DEPTH = 64  # YAML nesting levels (the deepest shipped file has 6)
ALIAS_BUDGET = 10_000  # nodes that aliases may add in total (sum over aliases of the aliased node's size)
MAX_INT_DIGITS = 1000  # decimal digits of a YAML integer
MAX_NAME_LENGTH = 100  # characters of a name used in file names (file systems allow 255 bytes in all)
SIZE_RANGE = (1e-6, 1e3)  # accepted lengths a [m]: 1 um .. 1 km; outside, no layout is meant
USUAL_SIZE_RANGE = (1e-3, 10.0)  # lengths a [m] outside 1 mm .. 10 m are accepted with a warning

_FILE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")


def as_file_name(value: Any) -> str:
    """A name used in file names (layouts, results directories); ValueError with the expectation otherwise.

    The whole string must match (``re.fullmatch``: ``$`` would accept a trailing newline) and be at most
    :data:`MAX_NAME_LENGTH` characters.
    """
    if not isinstance(value, str) or not _FILE_NAME.fullmatch(value):
        raise ValueError("expected a file-name-safe string (letters, digits, '_', '.', '+', '-'), "
                         f"got {short_repr(value)}")
    if len(value) > MAX_NAME_LENGTH:
        raise ValueError(f"expected a name of at most {MAX_NAME_LENGTH} characters (it names files and "
                         f"directories), got {len(value)} characters")
    return value


class _Refused(yaml.MarkedYAMLError):
    """A YAML document the loader refuses (see the module docstring)."""


_FLOAT_12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


class _Loader(yaml.SafeLoader):
    """The safe loader with a depth limit, an alias budget, unique keys and YAML 1.2 exponent floats."""

    def __init__(self, stream: str):
        super().__init__(stream)
        self._depth = 0
        self._alias_nodes = 0
        self._sizes: dict[int, int] = {}  # id(node) -> number of nodes it stands for, aliases expanded

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            node = self.anchors.get(event.anchor)
            if node is not None:
                size = self._sizes.get(id(node))
                if size is None:
                    raise _Refused(None, None, f"alias *{event.anchor} refers to a node that contains it",
                                   event.start_mark)
                self._alias_nodes += size
                if self._alias_nodes > ALIAS_BUDGET:
                    raise _Refused(None, None, f"aliases stand for more than {ALIAS_BUDGET} values "
                                   "(the budget of anchors and aliases; an alias bomb?)", event.start_mark)
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise _Refused(None, None, f"nested deeper than {MAX_DEPTH} levels", self.peek_event().start_mark)
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        if isinstance(node, yaml.SequenceNode):
            size = 1 + sum(self._sizes[id(v)] for v in node.value)
        elif isinstance(node, yaml.MappingNode):
            size = 1 + sum(self._sizes[id(k)] + self._sizes[id(v)] for k, v in node.value)
            self._unique_keys(node)
        else:
            size = 1
        self._sizes[id(node)] = size
        return node

    @staticmethod
    def _unique_keys(node: yaml.MappingNode) -> None:
        seen: dict[tuple[str, str], Any] = {}
        for key, _ in node.value:
            if not isinstance(key, yaml.ScalarNode) or key.tag == "tag:yaml.org,2002:merge":
                continue
            first = seen.setdefault((key.tag, key.value), key.start_mark)
            if first is not key.start_mark:
                raise _Refused(None, None, f"duplicate key {short_repr(key.value)} (first at line {first.line + 1})",
                               key.start_mark)

    def construct_yaml_int(self, node):
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise _Refused(None, None, f"an integer of {digits} digits", node.start_mark)
        return super().construct_yaml_int(node)


_Loader.add_constructor("tag:yaml.org,2002:int", _Loader.construct_yaml_int)
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def read_yaml_mapping(path: str | Path, *, what: str) -> dict[str, Any]:
    """Read a YAML file that must hold a mapping; :class:`InputError` otherwise (see the module docstring)."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise InputError(f"larger than {MAX_FILE_BYTES // (1024 * 1024)} MB, not read (a {what} is a few kB)",
                             file=str(path))
        text = raw.decode("utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, expected a {what} YAML file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot be read ({exc})", file=str(path)) from None
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except _Refused as exc:
        mark = exc.problem_mark
        raise InputError(f"refused: {exc.problem} at line {mark.line + 1}, column {mark.column + 1}",
                         file=str(path)) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise InputError(f"not valid YAML: {problem}{where}", file=str(path)) from None
    except RecursionError:  # a belt to the depth limit's braces
        raise InputError("refused: nested too deeply", file=str(path)) from None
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
    got = short_repr(err.get("input"))
    if kind == "value_error":
        msg = str(err.get("msg", ""))
        return msg.removeprefix("Value error, ")
    if kind == "extra_forbidden":
        allowed = _allowed_keys(cls, loc)
        return "unknown key" + (f" (allowed: {', '.join(allowed)})" if allowed else "")
    if kind in ("literal_error", "enum"):
        expected = err.get("ctx", {}).get("expected", "")
        return f"expected one of {expected}, got {got}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return f"{err.get('msg', '')[0].lower()}{err.get('msg', '')[1:]}, got {got}"
    if kind in _PYDANTIC_MESSAGES:
        text = _PYDANTIC_MESSAGES[kind]
        if kind != "missing":
            text += f", got {got}"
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


def available_cores() -> int:
    """CPU cores this process may run on (its affinity mask where the OS has one, else ``os.cpu_count()``)."""
    import os

    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def check_workers(workers: int, *, force: bool, source: str, file: str | None = None) -> int:
    """``workers`` unless it exceeds :func:`available_cores` without ``force`` (then :class:`InputError`).

    More worker processes than cores only share the cores (each solver start is CPU-bound) and multiply the
    memory (every worker builds its own CasADi functions).
    """
    cores = available_cores()
    if workers > cores and not force:
        raise InputError(f"{workers} worker processes for {cores} CPU core{'s' if cores > 1 else ''}: more workers "
                         "than cores only share them and multiply the memory; use at most "
                         f"{cores} (or --force-workers)", file=file, key=source)
    return workers


MAX_DESIGN_N = 100  # accelerometers (sensing axes) a design optimisation accepts
MAX_DESIGN_N_LINEAR = 10000  # ... on the linear-cost path (LBFGS on the mapped build: sphere, no constraint rows)
_T_START_REF, _N_REF = 25.0, 50  # [s] one IPOPT start, N = 50 free single axes on the sphere (300 parameters)


def check_design_size(n: int, *, command: str, file: str | None = None, key: str | None = "n",
                      linear: bool = False) -> None:
    """Refuse, up front, a design optimisation with more than :data:`MAX_DESIGN_N` accelerometers.

    Why the limit: every solver start works on the dense derivatives of the (6..12) x N observation matrix
    over all 2N..6N parameters. Measured on the project's 2-core machine (issue 13): one IPOPT start takes
    about 25 s at N = 50 (free single axes on the sphere, 300 parameters) and did not finish in 240 s at
    N = 100; the cost grows about as the cube of the parameter count, so N = 2000 would take weeks per start
    and its memory grows past gigabytes. The largest committed design (a 96-axis board) needs 2.5 s per
    SLSQP start. Above the limit the command stops with one line naming the limit and the estimate.

    ``linear``: the run takes the path whose cost is linear in N
    (:meth:`layout_opt.problem.DesignProblem.scales_linearly`: LBFGS on the mapped build, a sphere without
    constraint rows); its limit is :data:`MAX_DESIGN_N_LINEAR` (N = 9999: 4 starts in 84 s and 1.8 GB here).
    """
    limit = MAX_DESIGN_N_LINEAR if linear else MAX_DESIGN_N
    if n <= limit:
        return
    est = _T_START_REF * (n / _N_REF) ** 3
    when = (f"{est / 86400:.3g} days" if est >= 86400 else f"{est / 3600:.3g} h" if est >= 3600
            else f"{est / 60:.3g} min")
    if linear:
        raise InputError(f"N = {n} accelerometers: {command} supports at most N = {MAX_DESIGN_N_LINEAR} on its "
                         "linear-cost path (N = 9999 took 84 s and 1.8 GB for 4 starts here; memory grows with N)",
                         file=file, key=key)
    raise InputError(f"N = {n} accelerometers: {command} supports at most N = {MAX_DESIGN_N} (one solver start "
                     f"costs about {_T_START_REF:g} s at N = {_N_REF} and grows about as N^3: an estimated {when} "
                     "per start here; a sphere problem of index terms without constraint rows, under solver auto, "
                     f"takes the linear-cost path up to N = {MAX_DESIGN_N_LINEAR})", file=file, key=key)


def finite_float(value: Any) -> float | None:
    """``float(value)`` for a real number (not a bool) that is finite as a float, else None (no OverflowError)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        x = float(value)
    except OverflowError:  # an integer beyond 1.8e308
        return None
    return x if math.isfinite(x) else None


def as_vector3(value: Any, *, nonzero: bool = False) -> list[float]:
    """Three finite numbers (a list); ValueError with the expectation otherwise."""
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ValueError(f"expected three finite numbers [x, y, z], got {short_repr(value)}")
    out = [finite_float(x) for x in value]
    if any(x is None for x in out):
        raise ValueError(f"expected three finite numbers [x, y, z], got {short_repr(value)}")
    if nonzero and all(x == 0 for x in out):
        raise ValueError(f"expected a non-zero direction, got {short_repr(value)}")
    return out  # type: ignore[return-value]


def as_positive(value: Any, what: str) -> float:
    x = finite_float(value)
    if x is None or x <= 0:
        raise ValueError(f"expected a positive finite number ({what}), got {short_repr(value)}")
    return x


def as_nonnegative(value: Any, what: str) -> float:
    x = finite_float(value)
    if x is None or x < 0:
        raise ValueError(f"expected a non-negative finite number ({what}), got {short_repr(value)}")
    return x


def as_size(value: Any, what: str) -> float:
    """A length a [m] within :data:`SIZE_RANGE` (outside it the numbers are meaningless or overflow)."""
    x = as_positive(value, what)
    lo, hi = SIZE_RANGE
    if not lo <= x <= hi:
        raise ValueError(f"expected a length between {lo:g} and {hi:g} m ({what}), got {short_repr(value)}")
    return x


def warn_unusual_size(value: float | None, *, file: str | None, key: str) -> None:
    """One warning line on stderr for a length outside :data:`USUAL_SIZE_RANGE` (units typed wrong?)."""
    lo, hi = USUAL_SIZE_RANGE
    if value is not None and not lo <= value <= hi:
        hint = "a length in millimetres?" if value > hi else "a length in kilometres?"
        input_warning(f"{value:g} m is outside the usual 1 mm .. 10 m of an accelerometer array ({hint})",
                      file=file, key=key)
