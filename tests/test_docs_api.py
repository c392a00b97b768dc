"""The API reference's sources stay complete; the build itself (Sphinx, -W) runs in ``.ci/run``.

Without Sphinx installed, this checks what the build relies on: every page of ``docs/`` is in the site's
table of contents, every object the ``docs/api/*.rst`` pages name imports, the registries and entry points
the reference must cover are on a page, and the entry points carry numpydoc ``Parameters`` and ``Returns``
sections documenting every argument, with shapes or units.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

#: the entry points named in issue 16 and the front doors: numpydoc sections with shapes and units
ENTRY_POINTS = [
    "layout_opt.config.problem.problem_from_mapping",
    "layout_opt.io.write_layout",
    "layout_opt.model.evaluate",
    "layout_opt.model.evaluate_model",
    "layout_opt.optimize.optimize",
    "layout_opt.sensitivity.monte_carlo",
    "layout_opt.sensitivity.first_order",
    "layout_opt.sensitivity.sensitivity_function",
    "layout_opt.sensitivity.sensitivity_objective",
    "layout_opt.pareto.trace_front",
    "layout_opt.pareto.sweep_front",
    "layout_opt.redundancy.parity_analysis",
    "layout_opt.redundancy.failure_analysis",
    "layout_opt.redundancy.simulate_fdi",
    "layout_opt.redundancy.analyse",
    "layout_opt.crb.fisher",
    "layout_opt.export.write_exports",
    "layout_opt.export.export_content",
]

#: modules the reference documents whole (their ``__all__``)
WHOLE_MODULES = ["layout_opt.model.kernel", "layout_opt.terms", "layout_opt.geometry.registry",
                 "layout_opt.sensitivity", "layout_opt.redundancy", "layout_opt.pareto", "layout_opt.crb",
                 "layout_opt.export"]

DIRECTIVE = re.compile(r"^\.\. auto(module|function|class|data)::\s*(\S+)", re.M)
SECTION = re.compile(r"^(\w[\w ]*)\n-{3,}$", re.M)
UNIT_OR_SHAPE = re.compile(r"\[[^\]\n]*\]|\(N, 3\)|\(k, N\)|\(N,\)|\(N, N\)")


def _resolve(dotted: str):
    """The object a dotted name names: an attribute of its parent module first (``layout_opt.crb.fisher``
    is the function the package exports, not the submodule of that name), else the module."""
    mod, _, attr = dotted.rpartition(".")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError):
        return importlib.import_module(dotted)


def numpydoc_problems(func) -> list[str]:
    """What a numpydoc docstring of ``func`` lacks: sections, documented parameters, a shape or unit."""
    doc = inspect.getdoc(func) or ""
    sections = SECTION.findall(doc)
    problems = [f"no {s} section" for s in ("Parameters", "Returns") if s not in sections]
    m = re.search(r"^Parameters\n-+\n(.*?)(?=^\w[\w ]*\n-{3,}$|\Z)", doc, re.M | re.S)
    documented: set[str] = set()
    for line in (m.group(1).splitlines() if m else []):
        head = re.match(r"^(\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::|$)", line)
        if head:
            documented |= {x.strip().lstrip("*") for x in head.group(1).split(",")}
    params = [p for p in inspect.signature(func).parameters if p != "self"]
    problems += [f"parameter {p!r} not documented" for p in params if p not in documented]
    if not UNIT_OR_SHAPE.search(doc):
        problems.append("no shape or unit")
    return problems


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_entry_points_have_numpydoc_sections_with_shapes_and_units(name):
    assert numpydoc_problems(_resolve(name)) == []


def test_the_docstring_check_rejects_a_bare_docstring():
    def bare(layout, model, *, rtol=1e-9):
        """Evaluate a layout."""

    def half(layout, model):
        """Evaluate.

        Parameters
        ----------
        layout : Layout
            Positions (N, 3) [m].

        Returns
        -------
        float
        """

    assert set(numpydoc_problems(bare)) == {"no Parameters section", "no Returns section",
                                            "parameter 'layout' not documented", "parameter 'model' not documented",
                                            "parameter 'rtol' not documented", "no shape or unit"}
    assert numpydoc_problems(half) == ["parameter 'model' not documented"]


def _api_targets() -> list[tuple[str, str]]:
    pages = sorted((DOCS / "api").glob("*.rst"))
    return [(kind, name) for p in pages for kind, name in DIRECTIVE.findall(p.read_text())]


def test_every_object_the_api_pages_name_imports():
    targets = _api_targets()
    assert len(targets) > 10
    for _kind, name in targets:
        assert _resolve(name) is not None, name


def test_the_reference_covers_the_registries_and_entry_points():
    targets = _api_targets()
    whole = {name for kind, name in targets if kind == "module"}
    assert set(WHOLE_MODULES) <= whole
    text = "\n".join(p.read_text() for p in (DOCS / "api").glob("*.rst"))
    for name in ENTRY_POINTS:
        mod, _, attr = name.rpartition(".")
        assert name in text or mod in whole or attr in text, name


def _toctree_entries() -> set[str]:
    text = (DOCS / "index.rst").read_text()
    out = set()
    for block in re.findall(r"^\.\. toctree::\n((?:[ \t]+.*\n|\n)*)", text, re.M):
        out |= {ln.strip() for ln in block.splitlines() if ln.strip() and not ln.strip().startswith(":")}
    api = (DOCS / "api" / "index.rst").read_text()
    for block in re.findall(r"^\.\. toctree::\n((?:[ \t]+.*\n|\n)*)", api, re.M):
        out |= {"api/" + ln.strip() for ln in block.splitlines() if ln.strip() and not ln.strip().startswith(":")}
    return out


def test_every_page_of_docs_is_in_the_site():
    pages = {p.relative_to(DOCS).with_suffix("").as_posix() for p in DOCS.rglob("*") if p.suffix in (".md", ".rst")}
    pages.discard("index")
    entries = _toctree_entries()
    assert pages - entries == set()
    assert {"math", "crb", "guides/python-api"} <= entries
    assert entries - pages == set()  # no entry without its page


def test_docs_extra_lists_the_build_tools():
    text = (ROOT / "pyproject.toml").read_text()
    m = re.search(r"^docs = \[(.*)\]$", text, re.M)
    assert m and all(tool in m.group(1) for tool in ("sphinx", "numpydoc", "myst-parser"))


def _conf():
    spec = importlib.util.spec_from_file_location("_layout_opt_docs_conf", DOCS / "conf.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_plain_text_bars_are_escaped_outside_literals():
    conf = _conf()
    assert conf._escape_bars("|r_i| <= a, ``|x|`` kept") == r"\|r_i\| <= a, ``|x|`` kept"
    assert conf._escape_bars(r"already \| escaped") == r"already \| escaped"
    lines = ["|v_i| = sqrt(P_ii)"]
    conf._plain_math_bars(None, "function", "f", None, {}, lines)
    assert lines == [r"\|v_i\| = sqrt(P_ii)"]
