"""Every committed ``problems/**/*.yaml`` loads through the loader of the command that reads it (fast: no solve).

Layout files (``layouts/`` directories) through ``load_layout``; pareto problems through the pareto command's
loader; sweeps through ``load_sweep``; atlases through ``load_atlas``; the verify table spec through its keys
and every file it names; every other file as a problem file (its reference layouts and ``sensitivity:``
section included).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from layout_opt.config.common import read_yaml_mapping
from layout_opt.config.layout_file import load_layout
from layout_opt.config.pareto import load_pareto_problem
from layout_opt.config.problem import load_problem_file
from layout_opt.config.sensitivity import load_sensitivity_section
from layout_opt.errors import InputError
from layout_opt.sweep import load_sweep

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
FILES = sorted(PROBLEMS.rglob("*.yaml"))


def load_any(path: Path, root: Path = PROBLEMS) -> str:
    """Load ``path`` with the loader its place under ``root`` calls for; returns the kind. InputError if bad."""
    rel = path.relative_to(root)
    if "layouts" in rel.parts[:-1]:
        load_layout(path)
        return "layout"
    if rel.parts[0] == "pareto":
        load_pareto_problem(path)
        return "pareto"
    if rel.parts[0] == "sweeps":
        assert load_sweep(path).tasks
        return "sweep"
    if rel.parts[0] == "atlas":
        from layout_opt.config.atlas import load_atlas

        assert load_atlas(path).cells
        return "atlas"
    if rel == Path("verify", "table.yaml"):
        spec = read_yaml_mapping(path, what="verify table spec")
        if set(spec) != {"problems", "layouts"}:
            raise InputError(f"expected the keys problems and layouts, got {sorted(spec)}", file=str(path))
        for p in spec["problems"]:
            load_problem_file(path.parent / p)
        for p in spec["layouts"]:
            load_layout(path.parent / p)
        return "verify table"
    _, _, refs = load_problem_file(path)
    for ref in refs:
        load_layout(ref)
    if "sensitivity" in read_yaml_mapping(path, what="problem"):
        load_sensitivity_section(path)
    return "problem"


def test_there_are_files_of_every_kind():
    kinds = {load_any(p) for p in FILES}
    assert kinds == {"layout", "pareto", "sweep", "verify table", "problem", "atlas"}
    assert len(FILES) >= 30


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(PROBLEMS)) for p in FILES])
def test_every_problem_file_loads(path):
    load_any(path)


@pytest.mark.parametrize("name", ["layouts/paper-spherical-12.yaml", "pareto/gdop-n.yaml", "sweeps/design-card.yaml",
                                  "verify/table.yaml", "cube-single-12.yaml"])
def test_the_check_rejects_a_misspelt_key(name, tmp_path):
    """The loaders are strict: one misspelt top-level key in a copy is refused (so the test above can fail)."""
    src = PROBLEMS / name
    dst = tmp_path / "problems" / name
    dst.parent.mkdir(parents=True)
    text = src.read_text()
    first = next(line for line in text.splitlines() if line and not line.startswith(("#", " ", "-")))
    key = first.split(":", 1)[0]
    dst.write_text(text.replace(first, first.replace(key, key + "x", 1), 1))
    assert load_any(src)
    with pytest.raises(InputError, match=key):
        load_any(dst, tmp_path / "problems")
