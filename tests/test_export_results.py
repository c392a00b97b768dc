"""Exports beside every layout file: the writers write them, and every committed layout has them up to date.

Every command that writes a layout YAML (``optimize``: ``layout.yaml``; ``pareto``, ``sweep``, ``crb-study``:
``layouts/<stem>.yaml``) writes :func:`layout_opt.export.export_names` of its stem beside it, lists them in
the result manifest and in its ``written:`` line. The committed results (all but ``results/atlas/``, which
its own command regenerates) are refreshed by ``python -m layout_opt.tools.refresh_exports``, which calls the
same :func:`layout_opt.export.write_exports`.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.export import EXPORT_FILES, export_names, stale_exports
from layout_opt.io import read_manifest
from layout_opt.tools import refresh_exports as R

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
COMMITTED = R.result_directories(R.default_roots(RESULTS))


def test_committed_result_directories_are_found():
    names = {d.relative_to(RESULTS).as_posix() for d in COMMITTED}
    assert {"triaxial-12", "board-triaxial-8", "pareto/gdop-n", "sweep/design-card", "atlas"} <= names


@pytest.mark.parametrize("directory", COMMITTED, ids=lambda d: d.relative_to(RESULTS).as_posix())
def test_every_committed_layout_has_up_to_date_exports_in_its_manifest(directory):
    assert R.stale(directory) == []


def test_the_check_fails_on_a_stale_missing_or_unlisted_export(tmp_path):
    d = tmp_path / "triaxial-12"
    shutil.copytree(RESULTS / "triaxial-12", d)
    assert R.stale(d) == []
    csv = d / "layout.csv"
    csv.write_text(csv.read_text().replace("0.035", "0.036", 1))
    (d / "layout.mat").unlink()
    manifest = json.loads((d / ".layout-opt.json").read_text())
    manifest["files"].remove("layout.html")
    (d / ".layout-opt.json").write_text(json.dumps(manifest))
    assert sorted(R.stale(d)) == ["layout.csv", "layout.html (not in the manifest)", "layout.mat"]
    assert R.main(["--check", str(d)]) == 1
    assert R.main([str(d)]) == 0  # the refresh writes them back and lists them
    assert R.stale(d) == [] and R.main(["--check", str(d)]) == 0


def test_export_names_beside_a_layout_yaml_and_a_front_point():
    assert export_names() == EXPORT_FILES
    assert export_names("point_03") == {"csv": "point_03.csv", "mat": "point_03.mat", "json": "point_03.json",
                                        "placement": "point_03.placement.md", "html": "point_03.html"}


def test_mat_export_is_byte_reproducible():
    """savemat stamps its header with the time; the export writes a fixed header, so a refresh is a no-op."""
    from layout_opt.export import export_content

    lay = load_layout(RESULTS / "triaxial-12" / "layout.yaml")
    a = export_content(lay, "mat")
    assert a == export_content(lay, "mat") and b"Created on" not in a[:116]


def test_optimize_writes_the_exports_beside_layout_yaml(tmp_path, capsys):
    out = tmp_path / "r"
    problem = ROOT / "problems" / "paper-sphere-dual-12.yaml"
    assert main(["optimize", str(problem), "--out", str(out), "--starts", "1", "--quiet"]) == 0
    text = capsys.readouterr().out
    written = next(line for line in text.splitlines() if line.startswith("written: "))
    files = set(read_manifest(out)["files"])
    for name in EXPORT_FILES.values():
        assert (out / name).is_file() and name in files and name in written
    assert stale_exports(out / "layout.yaml", load_layout(out / "layout.yaml")) == []  # what the refresh writes
