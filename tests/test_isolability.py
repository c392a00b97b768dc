"""Price of isolability: the Welch bound, the constrained optimum meets its angle, the CLI writes its files."""

from __future__ import annotations

import json
import math

import pytest

from layout_opt.cli.main import main
from layout_opt.isolability import price_of_isolability, welch_max_angle_deg


def test_welch_bound_closed_forms():
    assert welch_max_angle_deg(3, 2) == pytest.approx(60.0)  # three lines in the plane: 60 degrees apart
    assert welch_max_angle_deg(6, 3) == pytest.approx(math.degrees(math.acos(1 / math.sqrt(5))))  # icosahedron
    assert welch_max_angle_deg(4, 4) == 90.0


def test_constrained_optimum_meets_its_angle_and_proven_cells_are_skipped():
    rows = price_of_isolability([9], [30, 60], starts=2, seed=0)
    free, c30, c60 = rows
    assert free.angle_deg is None and free.certified and free.price == 1.0
    assert c30.achieved_min_angle_deg >= 30 - 1e-3 and c30.isolable and c30.gdop >= free.gdop - 1e-9
    assert c60.proven_infeasible and c60.starts == 0 and math.isinf(c60.gdop)  # Welch: <= 60 deg for N = 9


def test_cli_writes_table_and_plot(tmp_path, capsys):
    out = tmp_path / "iso"
    assert main(["isolability", "--n", "9", "--angles", "60", "--starts", "1", "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == [".layout-opt.json", "price.png", "result.json", "table.csv",
                                                     "table.md"]
    data = json.loads((out / "result.json").read_text())
    assert [r["proven_infeasible"] for r in data["rows"]] == [False, True]
    assert "| 9 | 60 | infeasible |" in (out / "table.md").read_text()


def test_cli_bad_input(capsys):
    assert main(["isolability", "--angles", "95"]) == 2
    assert capsys.readouterr().err == "layout-opt: error: --angles: expected angles in (0, 90) degrees, got '95'\n"
