"""Sphinx configuration of the layout-opt documentation site.

Build (CI does this in ``.ci/run``; warnings are errors)::

    python -m pip install -e '.[docs]'
    python -m sphinx -W --keep-going -n -b html docs /tmp/layout-opt-docs

The API reference (``docs/api/*.rst``) is generated from the docstrings by autodoc, with numpydoc parsing
their sections; the guides and ``math.md`` are the Markdown pages of this folder, read by MyST.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's package, not an installed copy

project = "layout-opt"
author = "layout-opt authors"
copyright = "layout-opt authors"  # noqa: A001
from layout_opt import __version__ as release  # noqa: E402

version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
]

root_doc = "index"
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
templates_path: list[str] = []

# -- autodoc + numpydoc ---------------------------------------------------------------------------------
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc "Parameters" sections carry the types, shapes and units
autodoc_mock_imports: list[str] = []
numpydoc_show_class_members = False  # autodoc lists the members; numpydoc's own table would repeat them
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_attributes_as_param_list = True

# -- MyST (the Markdown pages) --------------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 4  # GitHub-style #anchors, as the pages link to each other on GitHub

# The Markdown pages link to repository files outside this folder (``../README.md``, ``problems/...``):
# those links are valid on GitHub and in a checkout (tests/test_docs.py checks them) but are not pages of
# the site, so they are rewritten to the repository path in monospace before MyST reads the page.
_OUTSIDE_LINK = re.compile(r"\[([^\]\n]*)\]\(((?:\.\./)+(?!docs/)[^)\s#]+)(#[^)\s]*)?\)")


def _rewrite_markdown(app, docname: str, source: list[str]) -> None:
    """Fence info strings ``python test`` / ``console test`` (the doc test's markers) become plain lexer
    names, and links leaving ``docs/`` become code spans of the repository path."""
    path = Path(app.env.doc2path(docname))
    if path.suffix != ".md":
        return
    text = source[0]
    text = re.sub(r"^```(\w+) test[ \t]*$", r"```\1", text, flags=re.M)
    here = path.parent

    def outside(m: re.Match) -> str:
        target = (here / m.group(2)).resolve()
        try:
            rel = target.relative_to(ROOT)
        except ValueError:
            return m.group(0)
        if rel.parts and rel.parts[0] == "docs":
            return m.group(0)
        return f"{m.group(1)} (`{rel.as_posix()}{m.group(3) or ''}`)"

    source[0] = _OUTSIDE_LINK.sub(outside, text)


# The docstrings write mathematics as plain text (STYLE: "|r_i| <= a", "|v_i| = sqrt(P_ii)"), where a bar
# is an absolute value or a norm and never an rST substitution or line block: every bar outside an inline
# literal is escaped before numpydoc and docutils read the docstring.
_LITERAL = re.compile(r"(``.+?``)")


def _escape_bars(line: str) -> str:
    parts = _LITERAL.split(line)
    return "".join(p if p.startswith("``") and p.endswith("``") and len(p) > 4
                   else re.sub(r"(?<!\\)\|", r"\\|", p) for p in parts)


def _plain_math_bars(app, what, name, obj, options, lines: list[str]) -> None:
    lines[:] = [_escape_bars(line) for line in lines]


def setup(app):
    app.connect("source-read", _rewrite_markdown)
    app.connect("autodoc-process-docstring", _plain_math_bars, priority=100)  # before numpydoc (500)
    return {"parallel_read_safe": True}


# -- HTML -------------------------------------------------------------------------------------------------
html_theme = "alabaster"
html_title = f"layout-opt {release}"
html_static_path: list[str] = []
