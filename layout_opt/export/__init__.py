"""Exports of a layout for other tools: CSV, MATLAB ``.mat``, JSON, a placement table, an HTML 3-D view.

Every ``*_text`` / ``*_bytes`` / ``*_dict`` function is pure (it builds a value and writes nothing);
:func:`write_exports` and :func:`write_export_file` are the only writers (atomic, like
:mod:`layout_opt.io`). What reads back:

* CSV and JSON load as layouts (``load_layout`` dispatches on the suffix; see
  :mod:`layout_opt.config.layout_csv`), so ``layout-opt evaluate layout.csv`` works;
* ``.mat`` is for MATLAB (``load layout.mat``) and ``scipy.io.loadmat``;
* the placement table (Markdown or CSV, millimetres) is for people and pick-and-place tools; the HTML
  view for eyes.

Numbers carry the digits that matter: a value is written with the fewest significant digits that
reproduce it to 1e-13 of its scale (positions: max(a, max |r_i|); axes: 1), and a component below 1e-12
of that scale (round-off of a zero) is written as 0. So ``0.0340000000000005`` is written ``0.034``
and a reloaded layout equals the original to 1e-12 of its scale.

Parts: sensors grouped by the layout's ``units`` (a dual or triaxial package) share a part ``U<k>``;
an ungrouped sensor is a part of its own. On a board (layout meta ``mount: plane`` / ``board``, or,
when the layout records no mount, every z zero; see :func:`mount_of`) each part also gets its orientation angle
psi [deg] about the board normal +z: the direction atan2(u_y, u_x) of its first axis with an in-plane
component (0 for a part whose every axis is the normal).
"""

from __future__ import annotations

import contextlib
import csv
import io as _stdio
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..model import MODELS, Layout, decoder, evaluate, evaluate_model

__all__ = [
    "FORMATS",
    "ZERO_TOL",
    "DIGITS_TOL",
    "DEFAULT_MODEL",
    "clean_number",
    "format_number",
    "position_scale",
    "design_model",
    "mount_of",
    "parts_of",
    "part_angles",
    "layout_mapping",
    "layout_csv_text",
    "layout_json_text",
    "layout_mat_dict",
    "layout_mat_bytes",
    "placement_rows",
    "placement_text",
    "export_content",
    "write_export_file",
    "EXPORT_FILES",
    "export_names",
    "write_exports",
    "stale_exports",
]

#: the formats of ``layout-opt export`` and their file suffixes
FORMATS = {"csv": ".csv", "mat": ".mat", "json": ".json", "placement": ".md", "html": ".html"}
#: |x| below ZERO_TOL * scale is round-off of a zero and written as 0
ZERO_TOL = 1e-12
#: a written number reproduces the stored one to DIGITS_TOL * scale
DIGITS_TOL = 1e-13
#: the decoder model when the layout records no design model
DEFAULT_MODEL = "6"
#: a board part's in-plane axis component below this is "along the normal" (no orientation from it)
_IN_PLANE_TOL = 1e-9
_BOARD_MOUNTS = ("plane", "board")


# -- numbers ------------------------------------------------------------------------------------------
def clean_number(x: float, scale: float = 1.0, *, zero_tol: float = ZERO_TOL, digits_tol: float = DIGITS_TOL) -> float:
    """``x`` with the digits that matter: the shortest decimal within ``digits_tol * scale``.

    Parameters
    ----------
    x : float
        The value (non-finite values are returned unchanged).
    scale : float
        Its scale (same unit as ``x``), e.g. the layout size for a position [m], 1 for an axis component.
    zero_tol, digits_tol : float
        |x| < zero_tol * scale gives 0.0; otherwise the result y has the fewest significant digits
        with |y - x| <= digits_tol * scale (at most 17, i.e. x itself).

    Returns
    -------
    float
        A float whose ``repr`` is that shortest decimal (``0.0`` never signed).
    """
    x = float(x)
    if not math.isfinite(x):
        return x
    if abs(x) < zero_tol * scale:
        return 0.0
    tol = digits_tol * scale
    for p in range(1, 18):
        y = float(f"{x:.{p}g}")
        if abs(y - x) <= tol:
            return 0.0 if y == 0 else y
    return x


def format_number(x: float, scale: float = 1.0) -> str:
    """:func:`clean_number` as text: ``0.034``, ``0``, ``1``, ``-2.5e-05``."""
    y = clean_number(x, scale)
    if not math.isfinite(y):
        return "nan" if math.isnan(y) else ("inf" if y > 0 else "-inf")
    s = repr(y)
    return s[:-2] if s.endswith(".0") else s


def position_scale(layout: Layout) -> float:
    """The scale of the layout's positions [m]: max(a, max_i |r_i|)."""
    return max(layout.size, layout.bounding_radius)


def _clean_positions(layout: Layout) -> np.ndarray:
    s = position_scale(layout)
    return np.array([[clean_number(x, s) for x in p] for p in layout.positions])


def _clean_axes(layout: Layout) -> np.ndarray:
    return np.array([[clean_number(x, 1.0) for x in u] for u in layout.axes])


# -- what the layout records --------------------------------------------------------------------------
def _meta_value(layout: Layout, key: str) -> Any:
    """``layout.meta[key]``, else the free ``meta:`` mapping of the layout file's ``key``."""
    value = layout.meta.get(key)
    if value is None:
        inner = layout.meta.get("meta")
        if isinstance(inner, dict):
            value = inner.get(key)
    return value


def design_model(layout: Layout, model: str | None = None) -> tuple[str, str]:
    """The decoding model to export and where it came from.

    Returns
    -------
    (model, note) : tuple of str
        ``model`` given, else the layout's recorded ``design_model``, else :data:`DEFAULT_MODEL`;
        ``note`` says which, as a phrase for the files' description.
    """
    if model is not None:
        source = "given to the export"
    else:
        model = _meta_value(layout, "design_model")
        source = "the design model recorded in the layout"
        if model is None:
            return DEFAULT_MODEL, (f"the layout records no design model, so model {DEFAULT_MODEL} "
                                   f"(angular-rate terms known) is assumed")
    model = str(model)
    if model not in MODELS:
        raise InputError(f"unknown decoding model {model!r}; expected one of {', '.join(MODELS)}",
                         key="design_model")
    return model, source


def mount_of(layout: Layout) -> dict[str, Any] | None:
    """The mount of the layout: ``{"mount": kind, "size": a, "half_width": b, "height": h, "inferred": bool}``.

    Read from ``mount`` in the layout meta or its free ``meta:`` mapping (a name, or a mapping with
    ``mount``/``kind``/``type`` and the dimensions [m]), with ``half_width`` and ``height`` beside it.
    Without a recorded mount it is inferred from the positions, to 1e-9 of the scale, in this order:
    every z zero: a board in z = 0 (half-length max |x|, half-width max |y|); every |r_i| = a: the
    sphere; every max_k |r_ik| = a: the cube; every |(x_i, y_i)| = a: the cylinder of height
    2 max |z_i|. None where nothing fits.
    """
    raw = _meta_value(layout, "mount")
    info: dict[str, Any] = {}
    if isinstance(raw, dict):
        kind = raw.get("mount") or raw.get("kind") or raw.get("type")
        info.update({k: raw[k] for k in ("size", "half_width", "height") if raw.get(k) is not None})
    else:
        kind = raw
    for key in ("half_width", "height"):
        if key not in info and _meta_value(layout, key) is not None:
            info[key] = _meta_value(layout, key)
    inferred = kind is None
    if inferred:
        kind = _infer_mount(layout)
        if kind is None:
            return None
    kind = str(kind)
    if kind == "board":
        kind = "plane"
    pos = layout.positions
    out: dict[str, Any] = {"mount": kind, "size": float(info.get("size", layout.size)), "inferred": inferred}
    if kind == "plane":
        if inferred:
            out["size"] = max(layout.size, float(np.max(np.abs(pos[:, 0]))))
        out["half_width"] = float(info.get("half_width", float(np.max(np.abs(pos[:, 1])))))
    if kind == "cylinder":
        out["height"] = float(info.get("height", 2 * float(np.max(np.abs(pos[:, 2])))))
    for key in ("half_width", "height"):
        if key in info:
            out[key] = float(info[key])
    return out


def _infer_mount(layout: Layout) -> str | None:
    pos, a = layout.positions, layout.size
    tol = 1e-9 * position_scale(layout)
    if np.all(np.abs(pos[:, 2]) < tol):
        return "plane"
    if np.all(np.abs(np.linalg.norm(pos, axis=1) - a) < tol):
        return "sphere"
    if np.all(np.abs(np.max(np.abs(pos), axis=1) - a) < tol):
        return "cube"
    if np.all(np.abs(np.hypot(pos[:, 0], pos[:, 1]) - a) < tol):
        return "cylinder"
    return None


def is_board(layout: Layout) -> bool:
    """True where :func:`mount_of` says the layout sits on a plane board."""
    m = mount_of(layout)
    return m is not None and m["mount"] in _BOARD_MOUNTS


def parts_of(layout: Layout) -> list[tuple[str, tuple[int, ...]]]:
    """The parts (packages) of the layout: ``[(name, sensor indices), ...]`` in order of first sensor.

    A ``units`` group of the layout is one part; every other sensor a part of its own. Names are
    ``U1, U2, ...``.
    """
    index = {nm: i for i, nm in enumerate(layout.names)}
    owner: dict[int, int] = {}
    groups: list[list[int]] = []
    for g in layout.meta.get("units") or []:
        idx = [index[nm] for nm in g if nm in index]
        if idx:
            for i in idx:
                owner[i] = len(groups)
            groups.append(idx)
    order: list[list[int]] = []
    seen: set[int] = set()
    for i in range(layout.n):
        if i in owner:
            k = owner[i]
            if k not in seen:
                seen.add(k)
                order.append(groups[k])
        else:
            order.append([i])
    return [(f"U{k + 1}", tuple(g)) for k, g in enumerate(order)]


def part_angles(layout: Layout) -> dict[str, float | None]:
    """Each part's orientation angle psi [deg] in (-180, 180] about the board normal +z (None off a board).

    psi = atan2(u_y, u_x) of the part's first axis with an in-plane component above 1e-9; 0 for a part
    whose axes are all along the normal.
    """
    parts = parts_of(layout)
    if not is_board(layout):
        return {name: None for name, _ in parts}
    out: dict[str, float | None] = {}
    for name, idx in parts:
        psi = 0.0
        for i in idx:
            ux, uy = layout.axes[i, 0], layout.axes[i, 1]
            if math.hypot(ux, uy) > _IN_PLANE_TOL:
                psi = math.degrees(math.atan2(uy, ux))
                break
        if psi <= -180.0:
            psi += 360.0
        out[name] = clean_number(psi, 360.0, digits_tol=1e-12)
    return out


# -- CSV ----------------------------------------------------------------------------------------------
CSV_COLUMNS = ("name", "x", "y", "z", "ux", "uy", "uz", "part", "angle_deg")
_CSV_HEADER_KEYS = ("name", "size", "description", "source", "status")


def _inline_yaml(value: Any) -> str:
    """A value as one line of YAML flow text (strings quoted only where YAML needs it; JSON, which is YAML,
    where a string holds a line break)."""
    import yaml

    from ..io import to_jsonable

    value = to_jsonable(value)
    text = yaml.safe_dump(value, default_flow_style=True, width=math.inf, allow_unicode=True, sort_keys=False)
    text = text.strip()
    if text.endswith("\n..."):
        text = text[: -len("\n...")]
    elif text.endswith("..."):
        text = text[: -len("...")].strip()
    if "\n" in text:
        text = json.dumps(value, ensure_ascii=False)
    return text


def layout_csv_text(layout: Layout) -> str:
    """The layout as CSV: ``#`` header lines (name, size [m], ...), then one row per accelerometer.

    Columns: name, x, y, z [m], ux, uy, uz (unit axis), part (see :func:`parts_of`), angle_deg (a board
    part's orientation, see :func:`part_angles`; blank off a board). Header lines ``# key: value`` carry
    the layout-file keys other than ``accelerometers`` and ``units`` (values as inline YAML);
    :func:`layout_opt.config.layout_csv.load_layout_csv` reads it back.
    """
    mapping = layout.to_mapping()
    mapping["size"] = clean_number(layout.size, layout.size)
    lines = ["# layout-opt layout (CSV): one row per single-axis accelerometer; positions x, y, z [m] in the "
             "body frame, ux, uy, uz the unit sensing axis, part = sensors sharing one package (the layout's "
             "units), angle_deg = a board part's rotation about the board normal +z [deg] (blank off a board)"]
    for key, value in mapping.items():
        if key in ("accelerometers", "units"):
            continue
        lines.append(f"# {key}: {_inline_yaml(value)}")
    buf = _stdio.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    pos = _clean_positions(layout)
    ax = _clean_axes(layout)
    angles = part_angles(layout)
    part = {}
    for name, idx in parts_of(layout):
        for i in idx:
            part[i] = name
    for i, nm in enumerate(layout.names):
        psi = angles[part[i]]
        w.writerow([nm, *(_fmt(x) for x in pos[i]), *(_fmt(x) for x in ax[i]), part[i],
                    "" if psi is None else _fmt(psi)])
    return "\n".join(lines) + "\n" + buf.getvalue()


def _fmt(y: float) -> str:
    """A float already cleaned, as the shortest text (``0``, ``1``, ``0.034``)."""
    s = repr(float(y))
    return s[:-2] if s.endswith(".0") else s


# -- JSON ---------------------------------------------------------------------------------------------
def layout_mapping(layout: Layout) -> dict[str, Any]:
    """The layout-file mapping with the numbers of :func:`clean_number` (the layout YAML's content)."""
    out = layout.to_mapping()
    out["size"] = clean_number(layout.size, layout.size)
    pos = _clean_positions(layout)
    ax = _clean_axes(layout)
    out["accelerometers"] = [
        {"name": nm, "position": [float(x) for x in p], "axis": [float(x) for x in u]}
        for nm, p, u in zip(layout.names, pos, ax, strict=True)
    ]
    return out


def layout_json_text(layout: Layout, *, model: str | None = None) -> str:
    """The layout mapping plus ``evaluation``: the ``evaluate --json`` object with the design model's decoder.

    It loads back as a layout (the ``evaluation`` key is output and is not read back).
    """
    from ..io import to_jsonable
    from ..report import evaluation_dict

    mdl, note = design_model(layout, model)
    data = layout_mapping(layout)
    ev = evaluation_dict(evaluate(layout), model=mdl)
    ev["model_note"] = f"decoder of model {mdl}: {note}"
    data["evaluation"] = _clean_relative(ev)
    return _pretty_json(to_jsonable(data)) + "\n"


def _clean_relative(obj: Any) -> Any:
    """Every float of a computed summary to 15 significant digits at most (relative 1e-15): the last
    binary digit's noise goes (1.9999999999999998 -> 2.0), every digit a table could show stays."""
    if isinstance(obj, dict):
        return {k: _clean_relative(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean_relative(v) for v in obj]
    if isinstance(obj, float):
        return clean_number(obj, abs(obj), digits_tol=1e-15)
    return obj


def _pretty_json(obj: Any, indent: int = 0) -> str:
    """Strict JSON, one line per mapping entry; a list of scalars (a vector, a matrix row) on one line."""
    pad = "  " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        body = ",\n".join(f"{pad}{json.dumps(k)}: {_pretty_json(v, indent + 1)}" for k, v in obj.items())
        return "{\n" + body + "\n" + "  " * indent + "}"
    if isinstance(obj, list) and any(isinstance(v, (dict, list)) for v in obj):
        if all(isinstance(v, dict) and all(not isinstance(x, (dict, list)) or _flat(x) for x in v.values())
               for v in obj):  # records (accelerometers): one per line
            body = ",\n".join(pad + json.dumps(v, allow_nan=False) for v in obj)
        else:
            body = ",\n".join(pad + _pretty_json(v, indent + 1) for v in obj)
        return "[\n" + body + "\n" + "  " * indent + "]"
    return json.dumps(obj, allow_nan=False)


def _flat(x: Any) -> bool:
    return isinstance(x, list) and not any(isinstance(v, (dict, list)) for v in x)


# -- MATLAB -------------------------------------------------------------------------------------------
def layout_mat_dict(layout: Layout, *, model: str | None = None) -> dict[str, Any]:
    """The variables of the ``.mat`` export.

    Returns
    -------
    dict
        ``name`` (char), ``size`` a [m], ``positions`` (N, 3) [m], ``axes`` (N, 3) unit, ``names`` and
        ``parts`` (N, 1) cell arrays, ``angle_deg`` (N, 1) board orientation (NaN off a board),
        ``design_model`` (char), ``unknowns`` (k, 1) cell, ``decoder`` (k, N): the least-squares decoder
        of the design model mapping readings [m/s^2] to f [m/s^2], alpha [rad/s^2] and rate products
        [rad^2/s^2] (round-off zeroed), ``identifiable`` (k, 1) logical, ``description`` (char).
    """
    mdl, note = design_model(layout, model)
    dec = np.array(decoder(layout, mdl), dtype=float)
    # round-off of the pseudo-inverse (~1e-17) written as exact zeros, as in `evaluate --json`
    dec[np.abs(dec) < 1e-13 * max(float(np.max(np.abs(dec))), 1e-300)] = 0.0
    rep = evaluate_model(layout, mdl)
    angles = part_angles(layout)
    part = {}
    for name, idx in parts_of(layout):
        for i in idx:
            part[i] = name
    description = (
        f"layout-opt export of layout {layout.name} (N = {layout.n}, a = {format_number(layout.size)} m): "
        f"positions [m] (N x 3) and unit sensing axes (N x 3) in the body frame; decoder (k x N) is the "
        f"least-squares decoding matrix of model {mdl} ({note}); it maps the N readings [m/s^2] to the "
        f"unknowns listed in 'unknowns' (f [m/s^2], alpha [rad/s^2], rate products [rad^2/s^2]); rows with "
        f"identifiable = 0 carry no meaning"
    )
    return {
        "name": layout.name,
        "size": float(layout.size),
        "positions": _clean_positions(layout),
        "axes": _clean_axes(layout),
        "names": _cell(layout.names),
        "parts": _cell([part[i] for i in range(layout.n)]),
        "angle_deg": np.array([[math.nan if angles[part[i]] is None else angles[part[i]]]
                               for i in range(layout.n)]),
        "design_model": mdl,
        "unknowns": _cell(MODELS[mdl].unknowns),
        "decoder": dec,
        "identifiable": np.array([[bool(b)] for b in rep.identifiable]),
        "description": description,
    }


def _cell(strings) -> np.ndarray:
    """A column cell array of strings for savemat."""
    arr = np.empty((len(strings), 1), dtype=object)
    for i, s in enumerate(strings):
        arr[i, 0] = str(s)
    return arr


def layout_mat_bytes(layout: Layout, *, model: str | None = None) -> bytes:
    """The ``.mat`` file (MATLAB 5 format, ``scipy.io.savemat``) of :func:`layout_mat_dict`."""
    from scipy.io import savemat

    from .. import __version__

    buf = _stdio.BytesIO()
    savemat(buf, layout_mat_dict(layout, model=model), do_compression=True, oned_as="column")
    data = bytearray(buf.getvalue())
    # The 116-byte descriptive text of the MAT header carries savemat's creation time; a fixed text instead
    # makes the file a function of the layout (committed exports stay byte-identical when regenerated).
    text = f"MATLAB 5.0 MAT-file, Platform: posix, Created by: layout-opt {__version__}".encode("ascii")
    data[:_MAT_TEXT] = text.ljust(_MAT_TEXT, b" ")
    return bytes(data)


_MAT_TEXT = 116  # bytes of descriptive text at the start of a MATLAB 5 file (then subsystem offset, version)


# -- placement table ----------------------------------------------------------------------------------
_AXIS_NAMES = {(1, 0, 0): "+x", (-1, 0, 0): "-x", (0, 1, 0): "+y", (0, -1, 0): "-y", (0, 0, 1): "+z",
               (0, 0, -1): "-z"}


def _axis_text(u: np.ndarray) -> str:
    """'+x' for a body axis (to 1e-9), else the unit vector to 4 decimals '(0.2609, 0.8005, 0.5396)'."""
    r = np.round(u)
    if np.max(np.abs(u - r)) < 1e-9 and tuple(int(v) for v in r) in _AXIS_NAMES:
        return _AXIS_NAMES[tuple(int(v) for v in r)]
    return "(" + ", ".join(_fixed(v, 4) for v in u) + ")"


def _fixed(x: float, digits: int) -> str:
    s = f"{x:.{digits}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def placement_rows(layout: Layout) -> list[dict[str, Any]]:
    """One row per part for manufacturing, in millimetres.

    Keys: ``part``, ``sensors`` (names), ``x_mm``, ``y_mm``, ``z_mm`` (centre = mean of the part's
    sensor positions, rounded to 1 um), ``axes`` (each sensor's axis: a body axis name or the unit
    vector to 4 decimals), ``angle_deg`` (board orientation to 0.01 deg, None off a board) and
    ``spread_mm`` (largest distance of a sensor from the centre, 0 for a co-located package).
    """
    rows = []
    angles = part_angles(layout)
    for name, idx in parts_of(layout):
        p = layout.positions[list(idx)] * 1e3
        c = p.mean(axis=0)
        spread = float(np.max(np.linalg.norm(p - c, axis=1)))
        rows.append({
            "part": name,
            "sensors": [layout.names[i] for i in idx],
            "x_mm": round(float(c[0]), 3) + 0.0,
            "y_mm": round(float(c[1]), 3) + 0.0,
            "z_mm": round(float(c[2]), 3) + 0.0,
            "axes": [_axis_text(layout.axes[i]) for i in idx],
            "angle_deg": None if angles[name] is None else round(float(angles[name]), 2) + 0.0,
            "spread_mm": round(spread, 3) + 0.0,
        })
    return rows


def placement_text(layout: Layout, *, fmt: str = "md") -> str:
    """The placement table as Markdown (``fmt="md"``) or CSV (``fmt="csv"``), millimetres.

    See :func:`placement_rows` for the columns and the rounding.
    """
    rows = placement_rows(layout)
    board = any(r["angle_deg"] is not None for r in rows)
    spread = any(r["spread_mm"] > 0 for r in rows)
    head = ["part", "sensors", "x [mm]", "y [mm]", "z [mm]", "sensing axes"]
    if board:
        head.append("angle [deg]")
    if spread:
        head.append("spread [mm]")

    def cells(r: dict) -> list[str]:
        out = [r["part"], " ".join(r["sensors"]), _fixed(r["x_mm"], 3), _fixed(r["y_mm"], 3),
               _fixed(r["z_mm"], 3), " ".join(r["axes"])]
        if board:
            out.append("" if r["angle_deg"] is None else _fixed(r["angle_deg"], 2))
        if spread:
            out.append(_fixed(r["spread_mm"], 3))
        return out

    if fmt == "csv":
        buf = _stdio.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["part", "sensors", "x_mm", "y_mm", "z_mm", "axes"] + (["angle_deg"] if board else [])
                   + (["spread_mm"] if spread else []))
        for r in rows:
            w.writerow(cells(r))
        return buf.getvalue()
    if fmt != "md":
        raise ValueError(f"fmt must be 'md' or 'csv', got {fmt!r}")
    m = mount_of(layout)
    where = "" if m is None else f", mount {m['mount']}"
    lines = [
        f"# Placement of {layout.name}",
        "",
        f"{len(rows)} parts, {layout.n} single-axis accelerometers, a = {format_number(layout.size * 1e3)} mm"
        f"{where}. Body frame, centres in millimetres (1 um), sensing axes as body axes or unit vectors"
        + ("; angle: the part's rotation about the board normal +z" if board else "")
        + ("; spread: largest sensor distance from the part's centre" if spread else "") + ".",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "|".join("---" if k < 2 or k == 5 else "---:" for k in range(len(head))) + "|",
    ]
    for r in rows:
        lines.append("| " + " | ".join(cells(r)) + " |")
    return "\n".join(lines) + "\n"


# -- one door -----------------------------------------------------------------------------------------
def export_content(layout: Layout, fmt: str, *, model: str | None = None, placement: str = "md") -> str | bytes:
    """The export of ``layout`` in ``fmt`` (a key of :data:`FORMATS`): text, or bytes for ``mat``.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    fmt : {"csv", "mat", "json", "placement", "html"}
        The format.
    model : {"6", "9", "11", "12"}, optional
        The decoder's model (``mat``, ``json``); default: the layout's design model, else 6.
    placement : {"md", "csv"}
        The placement table as Markdown or CSV (millimetres).

    Returns
    -------
    str or bytes
        The file's content (bytes for ``mat``).
    """
    if fmt == "csv":
        return layout_csv_text(layout)
    if fmt == "json":
        return layout_json_text(layout, model=model)
    if fmt == "mat":
        return layout_mat_bytes(layout, model=model)
    if fmt == "placement":
        return placement_text(layout, fmt=placement)
    if fmt == "html":
        from .html3d import layout_html

        return layout_html(layout)
    raise ValueError(f"unknown export format {fmt!r}; expected one of {', '.join(FORMATS)}")


def write_export_file(path: str | Path, content: str | bytes) -> Path:
    """Write ``content`` to ``path`` atomically (temporary file in the same directory, ``os.replace``)."""
    p = Path(path)
    if isinstance(content, str):
        from ..io import atomic_write_text

        atomic_write_text(p, content)
        return p
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(content)
            fh.flush()
            os.fsync(fh.fileno())
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return p


#: the files :func:`write_exports` writes beside a layout.yaml
EXPORT_FILES = {"csv": "layout.csv", "mat": "layout.mat", "json": "layout.json", "placement": "placement.md",
                "html": "layout.html"}


def export_names(stem: str = "layout") -> dict[str, str]:
    """The export file names beside a layout file ``<stem>.yaml``, by format.

    ``layout`` (a result directory's layout.yaml) gives :data:`EXPORT_FILES`; any other stem (a front's
    ``point_03``, a sweep's ``design-card-cube-n14``) gives ``<stem>.csv``, ``<stem>.mat``,
    ``<stem>.json``, ``<stem>.placement.md`` and ``<stem>.html``.
    """
    if stem == "layout":
        return dict(EXPORT_FILES)
    return {fmt: f"{stem}.placement.md" if fmt == "placement" else f"{stem}{FORMATS[fmt]}" for fmt in EXPORT_FILES}


def stale_exports(path: str | Path, layout: Layout, model: str | None = None) -> list[str]:
    """The export files beside the layout file ``path`` that are missing or differ from what
    :func:`write_exports` writes for ``layout`` (byte for byte); [] when all are up to date.

    ``layout`` is the layout as the file reads back (:func:`layout_opt.config.layout_file.load_layout`),
    which is what the writers export (:func:`layout_opt.cli.export.exports_beside`)."""
    p = Path(path)
    out = []
    for fmt, name in export_names(p.stem).items():
        content = export_content(layout, fmt, model=model)
        data = content.encode("utf-8") if isinstance(content, str) else content
        f = p.parent / name
        if not f.is_file() or f.read_bytes() != data:
            out.append(name)
    return out


def write_exports(directory: str | Path, layout: Layout, model: str | None = None, *,
                  stem: str = "layout") -> list[Path]:
    """Write layout.csv, layout.mat, layout.json, placement.md and layout.html into ``directory``.

    Parameters
    ----------
    directory : str or Path
        Where to write (created); each file is written atomically.
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}, optional
        The design model (its decoder (k, N) goes into the ``.mat`` and the JSON); None takes the
        layout's recorded ``design_model``, else model 6 (the files say which).
    stem : str
        The stem of the layout file they stand beside (:func:`export_names`); other stems than ``layout``
        give ``<stem>.csv``, ... .

    Returns
    -------
    list of Path
        The paths written, in the order of :data:`EXPORT_FILES`.
    """
    d = Path(directory)
    out = []
    for fmt, name in export_names(stem).items():
        out.append(write_export_file(d / name, export_content(layout, fmt, model=model)))
    return out
