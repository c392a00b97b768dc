"""Layouts from the CSV and JSON exports (:mod:`layout_opt.export`), validated like the layout YAML.

CSV::

    # name: paper-spherical-12        header lines '# key: value' (value: inline YAML) before the column
    # size: 0.035                     header: the layout-file keys other than accelerometers/units;
    # status: documented              size [m] is required, name defaults to the file's stem; other
                                      '#' lines there are comments (a row may start with '#')
    name,x,y,z,ux,uy,uz,part,angle_deg
    A1,0.035,0,0,0,0,1,U1,

Columns name, x, y, z [m], ux, uy, uz are required, ``part`` (sensors sharing a package become a
``units`` group) and ``angle_deg`` (a board part's orientation, derived from the axes: checked against
them, never used to turn a part) are optional; any other column is an error. JSON: the layout-file
mapping; its ``evaluation`` key (output of the export) is not read back.

Errors are one line: file, line (or key), what was expected.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import yaml

from ..errors import InputError
from ..model.layout import Layout
from .layout_file import layout_from_mapping

__all__ = ["load_layout_export", "load_layout_csv", "load_layout_json", "CSV_REQUIRED", "CSV_OPTIONAL"]

CSV_REQUIRED = ("name", "x", "y", "z", "ux", "uy", "uz")
CSV_OPTIONAL = ("part", "angle_deg")
#: |angle_deg - angle from the axes| above this is an edited angle (the axes decide)
_ANGLE_TOL_DEG = 1e-6


def load_layout_export(path: str | Path) -> Layout:
    """A layout from a ``.csv`` or ``.json`` export (dispatch on the suffix)."""
    suffix = Path(path).suffix.lower()
    if suffix == ".csv":
        return load_layout_csv(path)
    if suffix == ".json":
        return load_layout_json(path)
    raise InputError(f"expected a .csv or .json layout export, got suffix {suffix!r}", file=str(path))


def _read_text(path: str | Path, what: str) -> str:
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, expected a {what}", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot be read ({exc})", file=str(path)) from None


def load_layout_json(path: str | Path) -> Layout:
    """A layout from JSON: a layout-file mapping, optionally with the export's ``evaluation`` key."""
    text = _read_text(path, "layout JSON file")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}",
                         file=str(path)) from None
    if not isinstance(data, dict):
        raise InputError(f"expected a mapping (layout), got a {type(data).__name__}", file=str(path),
                         key="(top level)")
    data = {k: v for k, v in data.items() if k != "evaluation"}
    return layout_from_mapping(data, file=str(path))


def load_layout_csv(path: str | Path) -> Layout:
    """A layout from CSV (see the module docstring); :class:`InputError` on bad input."""
    file = str(path)
    text = _read_text(path, "layout CSV file")
    header: dict[str, Any] = {}
    body: list[tuple[int, str]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#") and not body:  # '#' lines before the column header only
            content = stripped[1:].strip()
            key, sep, value = content.partition(":")
            key = key.strip()
            if sep and key and " " not in key:
                if key in header:
                    raise InputError(f"header key {key!r} given twice", file=file, key=f"line {lineno}")
                try:
                    header[key] = yaml.safe_load(value) if value.strip() else None
                except yaml.YAMLError:
                    raise InputError(f"header {key}: value {value.strip()!r} is not valid YAML", file=file,
                                     key=f"line {lineno}") from None
            continue
        body.append((lineno, line))
    if not body:
        raise InputError("no column header line (expected " + ",".join(CSV_REQUIRED) + ",...)", file=file)
    rows = list(csv.reader([line for _, line in body]))
    lines = [n for n, _ in body]
    columns = [c.strip() for c in rows[0]]
    unknown = [c for c in columns if c not in CSV_REQUIRED + CSV_OPTIONAL]
    if unknown:
        raise InputError(f"unknown column {unknown[0]!r}; expected {', '.join(CSV_REQUIRED + CSV_OPTIONAL)}",
                         file=file, key=f"line {lines[0]}")
    missing = [c for c in CSV_REQUIRED if c not in columns]
    if missing:
        raise InputError(f"missing column {missing[0]!r} (required: {', '.join(CSV_REQUIRED)})", file=file,
                         key=f"line {lines[0]}")
    if len(set(columns)) != len(columns):
        dup = next(c for c in columns if columns.count(c) > 1)
        raise InputError(f"column {dup!r} given twice", file=file, key=f"line {lines[0]}")
    col = {c: k for k, c in enumerate(columns)}
    if len(rows) < 2:
        raise InputError("no accelerometer rows", file=file)
    accels: list[dict[str, Any]] = []
    parts: list[str] = []
    angles: list[float | None] = []
    for row, lineno in zip(rows[1:], lines[1:], strict=True):
        where = f"line {lineno}"
        if len(row) != len(columns):
            raise InputError(f"{len(row)} fields, expected {len(columns)} ({','.join(columns)})", file=file,
                             key=where)
        cell = {c: row[k].strip() for c, k in col.items()}
        vals = {}
        for c in ("x", "y", "z", "ux", "uy", "uz"):
            vals[c] = _number(cell[c], file, f"{where}, column {c}")
        accels.append({"name": cell["name"], "position": [vals["x"], vals["y"], vals["z"]],
                       "axis": [vals["ux"], vals["uy"], vals["uz"]]})
        parts.append(cell.get("part", ""))
        angle = cell.get("angle_deg", "")
        angles.append(_number(angle, file, f"{where}, column angle_deg") if angle else None)
    if "size" not in header:
        raise InputError("missing the header line '# size: A' (the normalising length a [m], e.g. the sphere "
                         "radius)", file=file)
    for key in ("accelerometers", "units"):
        if key in header:
            raise InputError(f"header key {key!r}: given by the rows (columns and 'part'), not a header",
                             file=file)
    mapping = dict(header)
    mapping.setdefault("name", Path(path).stem)
    mapping["accelerometers"] = accels
    units = _units_from_parts(parts, [a["name"] for a in accels])
    if units is not None:
        mapping["units"] = units
    try:
        layout = layout_from_mapping(mapping, file=file)
    except InputError as err:
        raise _row_error(err, lines[1:], file) from None
    _check_angles(layout, parts, angles, lines[1:], file)
    return layout


def _number(text: str, file: str, where: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise InputError(f"expected a number, got {text!r}", file=file, key=where) from None
    if not math.isfinite(x):
        raise InputError(f"expected a finite number, got {text!r}", file=file, key=where)
    return x


def _units_from_parts(parts: list[str], names: list[str]) -> list[list[str]] | None:
    """The ``units`` groups: parts of two or more sensors, in order of first sensor (None if there are none).

    A part of one sensor (or a blank part) is no unit, as in a layout file without ``units``."""
    groups: dict[str, list[str]] = {}
    for part, name in zip(parts, names, strict=True):
        if part:
            groups.setdefault(part, []).append(name)
    units = [g for g in groups.values() if len(g) > 1]
    return units or None


def _row_error(err: InputError, lines: list[int], file: str) -> InputError:
    """Point an ``accelerometers[i]...`` key of the mapping validation at the CSV line."""
    key = err.key or ""
    if key.startswith("accelerometers["):
        i = int(key[len("accelerometers["): key.index("]")])
        rest = key[key.index("]") + 1:].lstrip(".")
        column = {"position": "x, y, z", "axis": "ux, uy, uz", "name": "name"}.get(rest, rest)
        return InputError(err.message, file=file, key=f"line {lines[i]}" + (f", {column}" if column else ""))
    if key.startswith("units["):
        return InputError(err.message, file=file, key="column part")
    return err


def _check_angles(layout: Layout, parts: list[str], angles: list[float | None], lines: list[int],
                  file: str) -> None:
    """The angle_deg column is derived from the axes: an edited value is an error, never ignored."""
    if all(a is None for a in angles):
        return
    from ..export import part_angles, parts_of

    expected = part_angles(layout)
    part_of = {}
    for name, idx in parts_of(layout):
        for i in idx:
            part_of[i] = name
    for i, given in enumerate(angles):
        if given is None:
            continue
        want = expected[part_of[i]]
        if want is None:
            raise InputError("angle_deg is given but the layout is not on a board (a board: every z = 0, or "
                             "'# meta: {mount: plane}'); leave it blank", file=file, key=f"line {lines[i]}")
        diff = abs((given - want + 180.0) % 360.0 - 180.0)
        if diff > _ANGLE_TOL_DEG:
            raise InputError(f"angle_deg {given:g} disagrees with the axes ({want:g} deg from ux, uy); the axes "
                             f"decide: edit ux, uy, uz to turn a part", file=file, key=f"line {lines[i]}")
