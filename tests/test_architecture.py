"""The rooms and the direction of their imports (see ARCHITECTURE.md), held against the code.

An AST walk over every module of the package, counting every import (module level and the lazy ones
inside functions alike): the core rooms import nothing downstream, no two rooms import each other in a
cycle, and the pure numerical core loads neither pydantic nor PyYAML.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "layout_opt"

#: the numerical core: model, geometry, the kernel and terms, problem, optimiser and the analyses it compiles
CORE = {"model", "geometry", "terms", "symbolic", "problem", "optimize", "sensitivity", "redundancy", "relax",
        "errors", "crb"}
#: rooms downstream of the core (files, schemas, presentation, studies, the shell)
DOWNSTREAM = {"config", "cli", "plots", "io", "studies", "benchmarks"}


def _room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def import_edges(package: Path = PACKAGE) -> dict[str, set[tuple[str, str]]]:
    """room -> {(imported room, file)} over every import statement of every module."""
    edges: dict[str, set[tuple[str, str]]] = defaultdict(set)
    root = package.parent
    for f in sorted(package.rglob("*.py")):
        parts = f.relative_to(root).with_suffix("").parts
        module = ".".join(parts)
        pkg = module[: -len(".__init__")] if module.endswith(".__init__") else module.rsplit(".", 1)[0]
        if module.endswith(".__init__"):
            module = pkg
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    if node.module:
                        targets = [".".join([*base, node.module])]
                    else:
                        targets = [".".join([*base, a.name]) for a in node.names]
                elif node.module and node.module.split(".")[0] == package.name:
                    targets = [node.module]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names if a.name.split(".")[0] == package.name]
            for t in targets:
                a, b = _room(module), _room(t)
                if a != b and b != "__version__":
                    edges[a].add((b, str(f.relative_to(root))))
    return edges


def room_cycles(edges: dict[str, set[tuple[str, str]]]) -> list[list[str]]:
    """Strongly connected components with more than one room (Tarjan)."""
    graph = {a: {b for b, _ in bs} for a, bs in edges.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def test_core_imports_nothing_downstream():
    bad = sorted((a, b, f) for a, bs in import_edges().items() if a in CORE for b, f in bs if b in DOWNSTREAM)
    assert not bad, "core rooms import downstream rooms: " + "; ".join(f"{f}: {a} -> {b}" for a, b, f in bad)


def test_the_atlas_imports_neither_the_shell_nor_files_nor_figures():
    """ARCHITECTURE.md: the atlas room reads no configuration, draws nothing and knows no command."""
    bad = sorted((b, f) for b, f in import_edges().get("atlas", ()) if b in {"cli", "plots", "config"})
    assert not bad, "atlas imports: " + "; ".join(f"{f}: -> {b}" for b, f in bad)


def test_no_package_level_import_cycle():
    cycles = room_cycles(import_edges())
    assert not cycles, f"import cycles between rooms: {cycles}"


def test_the_checks_can_fail(tmp_path):
    """A planted upward import and a planted cycle are found (the checker is not vacuous)."""
    pkg = tmp_path / "layout_opt"
    for room in ("model", "config"):
        (pkg / room).mkdir(parents=True)
        (pkg / room / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "model" / "core.py").write_text("def f():\n    from ..config import x\n")
    (pkg / "config" / "load.py").write_text("from layout_opt.model.core import f\n")
    edges = import_edges(pkg)
    assert ("config", "layout_opt/model/core.py") in edges["model"]
    assert room_cycles(edges) == [["config", "model"]]


@pytest.mark.parametrize("module", ["layout_opt.model", "layout_opt.geometry", "layout_opt.terms"])
def test_numerical_core_loads_no_configuration_layer(module):
    code = (f"import sys, {module}; "
            "print(','.join(m for m in ('pydantic', 'yaml', 'matplotlib', 'cvxpy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=PACKAGE.parent).stdout.strip()
    assert out == "", f"import {module} loaded {out}"


def test_solver_backends_are_called_from_the_solver_registry_only():
    calls = []
    for f in PACKAGE.rglob("*.py"):
        text = f.read_text(encoding="utf-8")
        for needle in ("nlpsol(", "nlopt.opt("):
            if needle in text and f.name != "solvers.py":
                calls.append(f"{f.relative_to(PACKAGE.parent)}: {needle}")
    assert not calls, "solver backends called outside optimize/solvers.py: " + "; ".join(calls)


def test_observation_columns_live_in_the_kernel_only():
    """The rate-coefficient formula u_j x_k + u_k x_j is written once (layout_opt/model/kernel.py)."""
    import re

    # the product coefficient u_j x_k + u_k x_j in the spellings a copy takes: columns of (N, 3) matrices,
    # entries of 3-vectors, or the kernel's own column accessor
    patterns = [re.compile(r"\[:, *j\] *\* *\w+\[:, *k\] *\+ *\w+\[:, *k\] *\* *\w+\[:, *j\]"),
                re.compile(r"u\[0\] *\* *\w+\[1\] *\+ *u\[1\] *\* *\w+\[0\]"),
                re.compile(r"c\(u, *j\) *\* *c\(x, *k\) *\+ *c\(u, *k\) *\* *c\(x, *j\)")]
    kernel = PACKAGE / "model" / "kernel.py"
    found = [str(f.relative_to(PACKAGE.parent)) for f in PACKAGE.rglob("*.py") if f != kernel
             and any(p.search(f.read_text(encoding="utf-8")) for p in patterns)]
    assert not found, f"observation columns re-written outside the kernel: {found}"
    assert any(p.search(kernel.read_text(encoding="utf-8")) for p in patterns)  # the check sees the one copy
