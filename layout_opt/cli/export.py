"""``layout-opt export LAYOUT --format csv|mat|json|placement|html|all [--out FILE]``: a layout for other tools.

LAYOUT is a layout YAML (or a CSV/JSON export). Text formats go to stdout without ``--out``; ``mat``
needs ``--out`` or a pipe; ``all`` writes layout.csv, layout.mat, layout.json, placement.md and
layout.html into the directory ``--out`` (see :func:`layout_opt.export.write_exports`). The decoder in
the .mat and JSON files is the one of ``--model``, else of the layout's recorded design model, else of
model 6 (the files say which).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..config.layout_file import load_layout
from ..errors import InputError
from ..export import FORMATS, export_content, write_export_file, write_exports
from ..io import check_output_file, write_layout
from ..model import MODELS

HELP = "export a layout as CSV, MATLAB .mat, JSON, a placement table in mm, or an interactive 3-D HTML view"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="layout file (YAML, or a .csv/.json export)")
    p.add_argument("--format", required=True, choices=[*FORMATS, "all"],
                   help="csv, mat, json, placement (Markdown; CSV when --out ends in .csv), html, or all (into "
                        "the directory --out)")
    p.add_argument("--out", metavar="FILE", help="output file (directory for --format all); default stdout")
    p.add_argument("--model", choices=list(MODELS),
                   help="decoding model of the .mat/JSON decoder (default: the layout's design model, else 6)")


def run(args: argparse.Namespace) -> int:
    if args.out and args.format != "all":
        check_output_file(args.out)  # before reading and computing: a directory, a link, a read-only place
    layout = load_layout(args.file)
    try:
        if args.format == "all":
            if not args.out:
                raise InputError("--format all writes several files: give --out DIRECTORY")
            out = Path(args.out)
            if out.exists() and not out.is_dir():
                raise InputError("--out: expected a directory for --format all, got a file", file=str(out))
            for path in write_exports(out, layout, args.model):
                print(path)
            return 0
        placement = "csv" if args.out and Path(args.out).suffix.lower() == ".csv" else "md"
        content = export_content(layout, args.format, model=args.model, placement=placement)
    except InputError as err:
        if err.file is None:  # a bad recorded design model: name the layout file
            raise InputError(err.message, file=args.file, key=err.key) from None
        raise
    if args.out:
        write_export_file(args.out, content)
        return 0
    if isinstance(content, bytes):
        if sys.stdout.isatty():
            raise InputError("--format mat is binary: give --out FILE (or redirect stdout)")
        sys.stdout.flush()
        sys.stdout.buffer.write(content)
        sys.stdout.buffer.flush()
        return 0
    sys.stdout.write(content)
    return 0


def exports_beside(path: str | Path, model: str | None = None) -> list[Path]:
    """Write the exports of the layout file ``path`` beside it (:func:`layout_opt.export.export_names` of its
    stem): what every command that writes a layout file does, and what
    ``python -m layout_opt.tools.refresh_exports`` does for the committed results.

    The exports are made from the layout as the file reads back (its numbers as written), so a file and its
    exports always agree and a refresh of committed results reproduces the command's files byte for byte.

    Parameters
    ----------
    path : str or Path
        A layout YAML ``<stem>.yaml``.
    model : {"6", "9", "11", "12"}, optional
        The design model of the decoder in the ``.mat`` and JSON exports; None takes the layout's recorded
        ``design_model``, else model 6 (the files say which).

    Returns
    -------
    list of Path
        The export paths, in the order of :data:`layout_opt.export.EXPORT_FILES`.
    """
    p = Path(path)
    return write_exports(p.parent, load_layout(p), model, stem=p.stem)


def write_layout_and_exports(path: str | Path, layout, model: str | None = None) -> list[Path]:
    """Write the layout file ``path`` (:func:`layout_opt.io.write_layout`) and its exports beside it
    (:func:`exports_beside`); returns ``path`` and the export paths."""
    p = Path(path)
    write_layout(p, layout)
    return [p, *exports_beside(p, model)]
