"""The seed paper reproduced: Table I, Eq. 19 and 10, Table III, the 64 subsets, the errata; and the committed
results/paper/ is exactly what `layout-opt paper` produces."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from layout_opt import load_layout
from layout_opt import paper_data as P
from layout_opt.cli.main import main
from layout_opt.paper import (
    direction_groups,
    eq10_exact,
    errata,
    model9_coefficients,
    omega_squared,
    paper_layout,
    solving_subsets,
    table2_rows,
)

ROOT = Path(__file__).resolve().parents[1]
LAY = paper_layout()


def _refs():
    return {load_layout(f).name: load_layout(f) for f in (ROOT / "problems" / "layouts").glob("*.yaml")}


def test_table1_matches_the_shipped_layout_file():
    shipped = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    np.testing.assert_array_equal(shipped.positions, LAY.positions)
    np.testing.assert_array_equal(shipped.axes, LAY.axes)
    assert shipped.names == LAY.names


def test_eq19_as_printed_agrees_with_the_model():
    """Seed paper Eq. 19: the twelve reading equations (printed correctly)."""
    c = model9_coefficients(LAY)
    for name, row in zip(LAY.names, c, strict=True):
        comp = {s: int(round(x)) for x, s in zip(row, P.UNKNOWN_SYMBOLS, strict=True) if abs(x) > 1e-12}
        assert comp == P.EQ19_PRINTED[name], name


def test_eq10_decoder_entries_and_its_two_misprinted_zeros():
    """Seed paper Eq. 10: entries are +-1/4 and +-1/(4a); the printed row 5 (w'_y) misses A5's +1/(4a) and the
    garbled row 9 (wy wz) misses A9's +1/(4a)."""
    d = eq10_exact(LAY)
    assert {x for row in d for x in row} == {Fraction(0), Fraction(1, 4), Fraction(-1, 4)}
    assert d[4][4] == Fraction(1, 4) and P.EQ10_PRINTED[4][4] == 0
    assert d[8][8] == Fraction(1, 4) and P.EQ10_PRINTED[8][8] == 0
    assert len(P.EQ10_PRINTED[8]) == 13
    mism = [(r, i) for r in range(9) for i in range(12) if Fraction(P.EQ10_PRINTED[r][i], 4) != d[r][i]]
    assert mism == [(4, 4), (8, 8)]


def test_eq7_recomputed_is_symmetric():
    om = omega_squared()
    assert om[2][0] == {"xz": 1} and om[2][1] == {"yz": 1}
    assert all(om[i][j] == om[j][i] for i in range(3) for j in range(3))


def test_64_subsets_solve_model_9():
    """Seed paper Section II-D: 64 combinations; enumeration confirms 64 of C(12, 9) = 220."""
    assert solving_subsets(LAY, "9", 9) == (64, 220)
    assert solving_subsets(LAY, "9", 8) == (0, 495)


def test_table3_groups():
    groups = direction_groups(LAY)
    assert [g["sensors"] for g in groups] == [list(s) for _, s, *_ in P.TABLE_III_PRINTED]
    assert [g["redundancy"] for g in groups] == [1, 1, 1]
    assert [g["solving_subsets"] for g in groups] == [4, 4, 4]
    assert groups[1]["unknowns"] == ["p''_by", "w'_bx - w_by w_bz", "w'_bz + w_bx w_by"]


def test_errata_found_by_computation():
    t2 = table2_rows(_refs())
    where = [e.where for e in errata(LAY, t2)]
    assert "Eq. 10, row 5 (w'_by), column A5" in where
    assert "Eq. 10, row 9 (w_by w_bz), column A9" in where
    assert "Table II, Another twelve accelerometer layout structure [20], p''GDOP" in where
    assert "Eq. 7, entry (3,1)" in where and "Eq. 7, entry (3,2)" in where
    assert sum(w.startswith("Table III, Y group") for w in where) == 3  # two combinations + redundancy
    # nothing the paper prints correctly is flagged
    assert not any(w.startswith("Eq. 19") for w in where)
    assert not any("Section II-D" in w for w in where)


def test_table2_rows_and_honest_models():
    rows = {r["layout"]: r for r in table2_rows(_refs())}
    assert rows["paper-spherical-12"]["honest_model"] == "9"
    assert rows["paper-spherical-12"]["gdop_honest"] == pytest.approx(np.sqrt(1.5))
    assert not rows["schopp-four-triads-12"]["model9_valid"]
    assert rows["schopp-four-triads-12"]["gdop_honest"] == pytest.approx(np.sqrt(6))
    assert rows["zou-nine-a"]["gdop_honest"] == pytest.approx(np.sqrt(3))  # model 9 costs 1.6073 -> 1.7321
    assert [r["matches_print"] for r in rows.values()].count(False) == 2  # the two [20] guesses vs 0.8860


def test_committed_results_paper_are_what_the_command_produces(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["paper", "--out", str(out), "--layouts", str(ROOT / "problems" / "layouts")]) == 0
    committed = ROOT / "results" / "paper"
    produced = sorted(p.name for p in out.iterdir())
    assert produced == sorted(p.name for p in committed.iterdir())
    assert json.loads((out / ".layout-opt.json").read_text())["files"] == produced[1:]  # the manifest first
    for name in produced:
        if name.endswith((".md", ".txt", ".csv", ".json")):
            assert (out / name).read_text() == (committed / name).read_text(), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["solving_9_subsets"]["count"] == 64


def test_paper_command_keeps_old_results_when_interrupted(tmp_path, monkeypatch):
    out = tmp_path / "paper"
    out.mkdir()
    (out / "old.txt").write_text("earlier run")

    import layout_opt.cli.paper as cp

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(cp, "_readme", boom)
    assert main(["paper", "--out", str(out), "--no-figures", "--force"]) == 130  # old.txt: not a result dir
    assert (out / "old.txt").read_text() == "earlier run"
    assert sorted(p.name for p in out.iterdir()) == ["old.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["paper"]  # no temporary directory left behind
