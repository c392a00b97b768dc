"""Exports of a layout (layout_opt.export): CSV, JSON, .mat, placement table, their read-back, the CLI."""

from __future__ import annotations

import ast
import io
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from layout_opt import export as E
from layout_opt.cli.main import main
from layout_opt.config.layout_csv import load_layout_csv
from layout_opt.config.layout_file import load_layout
from layout_opt.errors import InputError
from layout_opt.model import Layout, decoder, evaluate, observation_matrix

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
LAYOUTS = ROOT / "problems" / "layouts"
PAPER = LAYOUTS / "paper-spherical-12.yaml"


def _board(angle_deg: float = 30.0) -> Layout:
    """Three aligned triads and two single-axis parts turned by ``angle_deg`` (and + 90) on an 80 x 50 mm
    board in z = 0."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    pos = [[0.04, 0.025, 0]] * 3 + [[-0.04, -0.025, 0]] * 3 + [[-0.04, 0.025, 0]] * 3 + [[0.04, -0.025, 0],
                                                                                          [0, 0, 0]]
    ax = [np.eye(3)[k] for k in range(3)] * 3 + [[c, s, 0], [-s, c, 0]]
    return Layout("board-11", 0.04, pos, ax, names=[f"A{i + 1}" for i in range(11)],
                  meta={"units": [["A1", "A2", "A3"], ["A4", "A5", "A6"], ["A7", "A8", "A9"]],
                        "status": "derived"})


def _random(seed: int, n: int = 9) -> Layout:
    rng = np.random.default_rng(seed)
    return Layout(f"random-{seed}", 0.03, 0.03 * rng.standard_normal((n, 3)), rng.standard_normal((n, 3)))


def _assert_same(a: Layout, b: Layout, tol: float = 1e-12) -> None:
    scale = E.position_scale(a)
    assert b.names == a.names and b.name == a.name and b.size == a.size
    assert np.max(np.abs(b.positions - a.positions)) <= tol * scale
    assert np.max(np.abs(b.axes - a.axes)) <= tol
    assert (b.meta.get("units") or None) == (a.meta.get("units") or None)
    for key in ("description", "source", "status"):
        assert b.meta.get(key) == a.meta.get(key)


def _layouts() -> list[Layout]:
    return [load_layout(p) for p in sorted(LAYOUTS.glob("*.yaml"))] + [_board(), _random(0), _random(1)]


# -- digits -------------------------------------------------------------------------------------------
def test_numbers_carry_the_digits_that_matter():
    assert E.format_number(0.0340000000000005, 0.035) == "0.034"
    assert E.format_number(0.1 + 0.2) == "0.3"
    assert E.format_number(1e-17, 0.035) == "0"       # round-off of a zero
    assert E.format_number(-3e-13) == "0"             # an axis component below 1e-12
    assert E.format_number(2e-12) == "2e-12"          # above it: kept
    assert E.format_number(1.0) == "1" and E.format_number(-0.0) == "0"
    assert E.format_number(0.260867436428512) == "0.2608674364285"  # real digits kept to 1e-13
    # the rule the files follow: within 1e-13 of the scale, never coarser
    rng = np.random.default_rng(3)
    for x in rng.standard_normal(200) * 0.03:
        assert abs(float(E.format_number(x, 0.035)) - x) <= 1e-13 * 0.035


def test_csv_and_json_write_0_034_not_its_round_off():
    lay = Layout("digits", 0.035, [[0.0340000000000005, 1e-17, -0.035], [0, 0.035, 0]],
                 [[1, 3e-13, 0], [0.6, 0.8000000000000002, 0]])
    text = E.layout_csv_text(lay)
    rows = [r for r in text.splitlines() if r.startswith("A")]
    assert rows == ["A1,0.034,0,-0.035,1,0,0,U1,", "A2,0,0.035,0,0.6,0.8,0,U2,"]
    assert "0.0340000000000005" not in text and "e-17" not in text and "e-13" not in text
    data = json.loads(E.layout_json_text(lay))
    assert data["accelerometers"][0]["position"] == [0.034, 0.0, -0.035]
    assert data["accelerometers"][1]["axis"] == [0.6, 0.8, 0.0]
    assert "0.0340000000000005" not in E.layout_json_text(lay)
    # the evaluation summary drops the last binary digit's noise (1.9999999999999998, 1.0000000000000002)
    summary = E.layout_json_text(load_layout(PAPER))
    numbers = re.findall(r"-?\d+\.\d+(?:e[-+]?\d+)?", summary)
    digits = {x: len(x.lstrip("-").split("e")[0].replace(".", "").lstrip("0")) for x in numbers}
    assert max(digits.values()) <= 15, [x for x, d in digits.items() if d > 15]


# -- CSV ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("lay", _layouts(), ids=lambda x: x.name)
def test_csv_round_trip_to_1e_12(lay, tmp_path):
    path = tmp_path / "layout.csv"
    path.write_text(E.layout_csv_text(lay))
    back = load_layout(path)
    _assert_same(lay, back)


def test_csv_columns_parts_and_board_angles():
    text = E.layout_csv_text(_board(30.0))
    body = [r.split(",") for r in text.splitlines() if not r.startswith("#")]
    assert body[0] == ["name", "x", "y", "z", "ux", "uy", "uz", "part", "angle_deg"]
    by_name = {r[0]: r for r in body[1:]}
    assert by_name["A1"][7] == by_name["A3"][7] == "U1" and by_name["A4"][7] == "U2"
    assert by_name["A10"][7] == "U4" and by_name["A11"][7] == "U5"
    assert [by_name[f"A{i}"][8] for i in range(1, 12)] == ["0"] * 9 + ["30", "120"]
    assert by_name["A10"][1:4] == ["0.04", "-0.025", "0"]
    # off a board the angle column is blank
    sphere = E.layout_csv_text(load_layout(PAPER))
    assert all(r.endswith(",") for r in sphere.splitlines() if r.startswith("A"))


def test_csv_reader_rejects_bad_input_in_one_line(tmp_path):
    good = E.layout_csv_text(_board(30.0))
    cases = {
        "no size": (good.replace("# size: 0.04\n", ""), "missing the header line '# size: A'"),
        "bad number": (good.replace("A2,0.04,", "A2,abc,", 1), "line 7, column x: expected a number, got 'abc'"),
        "unknown column": (good.replace(",angle_deg", ",angle"), "unknown column 'angle'"),
        "short row": (good.replace("A8,-0.04,0.025,0,", "A8,-0.04,0.025,"), "fields, expected 9"),
        "zero axis": (good.replace("A1,0.04,0.025,0,1,0,0", "A1,0.04,0.025,0,0,0,0"), "line 6, ux, uy, uz"),
        "duplicate": (good.replace("A2,", "A1,", 1), "line 7, name: duplicate name 'A1'"),
        "edited angle": (good.replace(",U4,30", ",U4,45"), "angle_deg 45 disagrees with the axes (30 deg"),
    }
    for label, (text, expected) in cases.items():
        assert text != good, label
        p = tmp_path / f"{label.replace(' ', '_')}.csv"
        p.write_text(text)
        with pytest.raises(InputError) as exc:
            load_layout_csv(p)
        msg = str(exc.value)
        assert "\n" not in msg and msg.startswith(str(p)), (label, msg)
        assert expected in msg, (label, msg)


def test_csv_round_trip_of_awkward_names_and_text(tmp_path):
    lay = Layout("awkward", 0.03, [[0.03, 0, 0], [0, 0.03, 0], [0, 0, 0.03]], np.eye(3),
                 names=["A,1", 'B"2', "#3"],
                 meta={"description": "yes", "source": "a: b # no comment\nsecond line, ünï", "status": "guess",
                       "meta": {"mount": "sphere", "k": [1, 2]}})
    p = tmp_path / "awkward.csv"
    p.write_text(E.layout_csv_text(lay), encoding="utf-8")
    back = load_layout(p)
    _assert_same(lay, back)
    assert dict(back.meta) == dict(lay.meta)


def test_csv_from_another_tool_minimal_columns(tmp_path):
    p = tmp_path / "mine.csv"
    p.write_text("# size: 0.035\nname,x,y,z,ux,uy,uz\nS1,0.035,0,0,0,1,0\nS2,0,0.035,0,0,0,1\n")
    lay = load_layout(p)
    assert lay.name == "mine" and lay.n == 2 and "units" not in lay.meta
    assert np.allclose(lay.axes, [[0, 1, 0], [0, 0, 1]])


# -- JSON ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("lay", [load_layout(PAPER), _board(), _random(2)], ids=lambda x: x.name)
def test_json_round_trip_and_evaluation(lay, tmp_path):
    text = E.layout_json_text(lay)
    data = json.loads(text)
    ev = evaluate(lay)
    gdop = data["evaluation"]["gdop"]
    assert gdop == pytest.approx(ev.paper.gdop, rel=1e-12) if math.isfinite(ev.paper.gdop) else gdop is None
    assert data["evaluation"]["model"] == "6" and "records no design model" in data["evaluation"]["model_note"]
    assert np.allclose(data["evaluation"]["decoder"], decoder(lay, "6"), atol=1e-12 * 1e3)
    path = tmp_path / "layout.json"
    path.write_text(text)
    _assert_same(lay, load_layout(path))


# -- .mat ---------------------------------------------------------------------------------------------
def _cellstr(arr) -> list[str]:
    return [str(np.asarray(x).ravel()[0]) for x in np.asarray(arr).ravel()]


def test_mat_round_trip_via_loadmat(tmp_path):
    lay = load_layout(PAPER)
    path = tmp_path / "layout.mat"
    E.write_export_file(path, E.layout_mat_bytes(lay))
    m = scipy.io.loadmat(path)
    assert np.array_equal(m["positions"], lay.positions) and np.array_equal(m["axes"], lay.axes)
    assert _cellstr(m["names"]) == list(lay.names)
    assert _cellstr(m["parts"]) == ["U1", "U1", "U2", "U2", "U3", "U3", "U4", "U4", "U5", "U5", "U6", "U6"]
    assert m["size"].shape == (1, 1) and m["size"][0, 0] == 0.035 and str(m["name"][0]) == "paper-spherical-12"
    assert str(m["design_model"][0]) == "6"
    assert _cellstr(m["unknowns"]) == ["f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z"]
    assert m["decoder"].shape == (6, 12)
    assert np.allclose(m["decoder"], decoder(lay, "6"), rtol=0, atol=1e-12)
    assert "records no design model, so model 6" in str(m["description"][0])
    assert np.all(np.isnan(m["angle_deg"]))  # not a board
    # the exported decoder inverts the observation model: D H = I on the six unknowns (physical units)
    h = observation_matrix(lay, "6", scaled=False)
    assert np.allclose(m["decoder"] @ h, np.eye(6), atol=1e-12)


def test_mat_uses_the_recorded_design_model_and_says_so():
    lay = load_layout(PAPER)
    rec = lay.replace(meta={**dict(lay.meta), "design_model": "9"})
    m = scipy.io.loadmat(io.BytesIO(E.layout_mat_bytes(rec)))
    assert str(m["design_model"][0]) == "9" and m["decoder"].shape == (9, 12)
    assert np.allclose(m["decoder"], decoder(lay, "9"), rtol=0, atol=1e-12)
    assert "recorded in the layout" in str(m["description"][0])
    # an explicit model wins; an unknown recorded model is an error naming the key
    assert scipy.io.loadmat(io.BytesIO(E.layout_mat_bytes(rec, model="12")))["decoder"].shape == (12, 12)
    with pytest.raises(InputError, match="design_model: unknown decoding model '7'"):
        E.layout_mat_bytes(lay.replace(meta={"design_model": 7}))
    board = scipy.io.loadmat(io.BytesIO(E.layout_mat_bytes(_board(30.0))))
    assert board["angle_deg"].ravel().tolist() == [0] * 9 + [30, 120]


# -- placement ----------------------------------------------------------------------------------------
def test_placement_table_in_millimetres():
    md = E.placement_text(_board(30.0))
    rows = [r for r in md.splitlines() if r.startswith("| U")]
    assert rows == [
        "| U1 | A1 A2 A3 | 40.000 | 25.000 | 0.000 | +x +y +z | 0.00 |",
        "| U2 | A4 A5 A6 | -40.000 | -25.000 | 0.000 | +x +y +z | 0.00 |",
        "| U3 | A7 A8 A9 | -40.000 | 25.000 | 0.000 | +x +y +z | 0.00 |",
        "| U4 | A10 | 40.000 | -25.000 | 0.000 | (0.8660, 0.5000, 0.0000) | 30.00 |",
        "| U5 | A11 | 0.000 | 0.000 | 0.000 | (-0.5000, 0.8660, 0.0000) | 120.00 |",
    ]
    assert "| part | sensors | x [mm] | y [mm] | z [mm] | sensing axes | angle [deg] |" in md
    csv_rows = E.placement_text(load_layout(PAPER), fmt="csv").splitlines()
    assert csv_rows[0] == "part,sensors,x_mm,y_mm,z_mm,axes"
    assert csv_rows[1] == "U1,A1 A2,35.000,0.000,0.000,+z +y"
    assert len(csv_rows) == 7


def test_placement_reports_a_spread_part():
    lay = Layout("spread", 0.03, [[0.03, 0, 0], [0.03, 0.002, 0], [0, 0, 0.03]], np.eye(3),
                 meta={"units": [["A1", "A2"]]})
    md = E.placement_text(lay)
    assert "| U1 | A1 A2 | 30.000 | 1.000 | 0.000 | +x +y | 1.000 |" in md
    assert "spread [mm]" in md


# -- write_exports and the CLI ------------------------------------------------------------------------
def test_write_exports_beside_a_layout_yaml(tmp_path):
    lay = load_layout(PAPER)
    paths = E.write_exports(tmp_path, lay, "9")
    assert sorted(p.name for p in paths) == ["layout.csv", "layout.html", "layout.json", "layout.mat",
                                             "placement.md"]
    _assert_same(lay, load_layout(tmp_path / "layout.csv"))
    _assert_same(lay, load_layout(tmp_path / "layout.json"))
    assert scipy.io.loadmat(tmp_path / "layout.mat")["decoder"].shape == (9, 12)
    assert "| U6 | A11 A12 | 0.000 | -35.000 | 0.000 | +z -x |" in (tmp_path / "placement.md").read_text()
    assert (tmp_path / "layout.html").read_text().startswith("<!DOCTYPE html>")
    assert not list(tmp_path.glob(".*tmp"))  # atomic writes leave no temporary files


def test_cli_export_formats_and_evaluate_a_csv(tmp_path, capsys):
    out = tmp_path / "p.csv"
    assert main(["export", str(PAPER), "--format", "csv", "--out", str(out)]) == 0
    assert main(["evaluate", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["gdop"] == pytest.approx(math.sqrt(1.5), rel=1e-12)
    assert main(["export", str(out), "--format", "placement"]) == 0
    assert "| U1 | A1 A2 | 35.000 | 0.000 | 0.000 | +z +y |" in capsys.readouterr().out
    assert main(["export", str(PAPER), "--format", "json", "--model", "12"]) == 0
    assert json.loads(capsys.readouterr().out)["evaluation"]["model"] == "12"
    assert main(["export", str(PAPER), "--format", "all", "--out", str(tmp_path / "all")]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 5


@pytest.mark.parametrize("argv, expected", [
    (["--format", "xlsx"], "argument --format: invalid choice: 'xlsx'"),
    (["--format", "all"], "--format all writes several files: give --out DIRECTORY"),
    (["--format", "csv", "--model", "7"], "argument --model: invalid choice: '7'"),
])
def test_cli_export_bad_input_exit_2_one_line(argv, expected, capsys):
    assert main(["export", str(PAPER), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err, err


def test_cli_export_missing_file_and_bad_csv(tmp_path, capsys):
    assert main(["export", str(tmp_path / "nope.csv"), "--format", "json"]) == 2
    assert "nope.csv: no such file" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_text("name,x,y,z,ux,uy,uz\nA1,0,0,0,1,0,0\n")
    assert main(["evaluate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing the header line '# size: A'" in err


# -- the HTML view without a browser ------------------------------------------------------------------
def test_html_view_is_self_contained_and_free_of_matplotlib():
    from layout_opt.export.html3d import layout_html

    src = (ROOT / "layout_opt" / "export" / "html3d.py").read_text()
    imported = {a.name.split(".")[0] for n in ast.walk(ast.parse(src)) if isinstance(n, ast.Import) for a in n.names}
    imported |= {(n.module or "").split(".")[0] for n in ast.walk(ast.parse(src)) if isinstance(n, ast.ImportFrom)}
    assert "matplotlib" not in imported
    lay = Layout("x</script><b>", 0.03, [[0.03, 0, 0], [0, 0.03, 0]], [[0, 1, 0], [0, 0, 1]],
                 names=["A</script>", "B&"])
    page = layout_html(lay)
    low = page.lower()
    assert "http://" not in low and "https://" not in low and "<link" not in low and " src=" not in low
    assert low.count("</script>") == 1  # a name cannot end the script element
    assert "<title>x&lt;/script&gt;&lt;b&gt;" in page
