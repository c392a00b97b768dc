"""Room seams of the studies split: the optimiser reads no files, plots only draw, studies draw nothing.

An AST walk over the imports of each module (module-level and inside functions alike).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "layout_opt"


def _imports(path: Path) -> set[str]:
    """Absolute names of everything ``path`` imports (relative imports resolved against its package)."""
    rel = path.relative_to(PKG.parent).with_suffix("")
    pkg = list(rel.parts[:-1])  # the package a relative import starts from (also for __init__.py)
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[: len(pkg) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
                if node.module is None:
                    out.update(f"{mod}.{a.name}" for a in node.names)
                else:
                    out.add(mod)
            elif node.module:
                out.add(node.module)
    return out


def _offenders(room: str, forbidden: tuple[str, ...]) -> list[str]:
    bad = []
    for f in sorted((PKG / room).rglob("*.py")):
        for name in sorted(_imports(f)):
            if any(name == p or name.startswith(p + ".") for p in forbidden):
                bad.append(f"{f.relative_to(PKG.parent)} imports {name}")
    return bad


@pytest.mark.parametrize(("room", "forbidden"), [
    ("optimize", ("layout_opt.config", "layout_opt.io", "layout_opt.studies", "layout_opt.cli", "layout_opt.plots")),
    ("plots", ("layout_opt.config", "layout_opt.sensitivity", "layout_opt.studies", "layout_opt.io",
               "layout_opt.cli")),
    ("studies", ("matplotlib", "layout_opt.plots", "layout_opt.cli")),
    ("sensitivity", ("layout_opt.config", "layout_opt.io", "layout_opt.cli", "layout_opt.plots",
                     "layout_opt.studies", "matplotlib", "yaml", "pydantic")),
])
def test_room_imports(room, forbidden):
    assert not _offenders(room, forbidden), "\n".join(_offenders(room, forbidden))


def test_the_walk_sees_relative_and_lazy_imports():
    """The walk resolves relative imports and sees lazy ones inside functions (else it would pass anything)."""
    assert "layout_opt.config.layout_file" in _imports(PKG / "studies" / "optimal_set.py")
    assert "layout_opt.plots.sensitivity" in _imports(PKG / "plots" / "paper_figures.py")
    assert "layout_opt.sensitivity" in _imports(PKG / "studies" / "paper_figures.py")
    cli = _imports(PKG / "cli" / "paper.py")  # lazy imports inside write_figures
    assert {"layout_opt.plots", "layout_opt.plots.paper_figures", "layout_opt.studies.paper_figures"} <= cli
