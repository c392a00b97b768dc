"""Extreme numbers in layout and problem files (issue 13, items 6 and 7): a right answer, or one pinned line.

Each test feeds a real file to the real CLI (``main([...])`` returns the exit code).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.model import Layout

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "problems" / "layouts" / "paper-spherical-12.yaml"
LAYOUT = PAPER.read_text()
PROBLEM = (ROOT / "problems" / "paper-sphere-dual-12-model6.yaml").read_text().replace(
    "references: [layouts/paper-spherical-12.yaml]", "references: []")
A1 = "  - {name: A1, position: [0.035, 0, 0], axis: [0, 0, 1]}"


def _evaluate_json(capsys, path: Path) -> dict:
    assert main(["evaluate", str(path), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _write(tmp_path: Path, text: str, name: str = "l.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


# -- item 7: axes and positions at the ends of the float range ---------------------------------------

@pytest.mark.parametrize("axis", ["[0, 1e308, 1e308]", "[0, 1.0e+308, 1.5e+308]", "[0, 1e-320, 1e-320]",
                                  "[0, 5e-324, 5e-324]"])
def test_huge_and_subnormal_axes_are_normalised_without_overflow(tmp_path, capsys, axis):
    """[0, 1e308, 1e308] used to become the zero axis (|u|^2 overflows); now it is the direction (0, 1, 1)/sqrt 2."""
    f = _write(tmp_path, LAYOUT.replace(A1, A1.replace("axis: [0, 0, 1]", f"axis: {axis}")))
    ref = _write(tmp_path, LAYOUT.replace(A1, A1.replace("axis: [0, 0, 1]", "axis: [0, 1, 1]" if "1.5" not in axis
                                                         else "axis: [0, 1, 1.5]")), "ref.yaml")
    got, want = _evaluate_json(capsys, f), _evaluate_json(capsys, ref)
    assert got["gdop"] is not None
    for key in ("p_gdop", "w_gdop", "gdop"):
        assert got[key] == pytest.approx(want[key], rel=1e-12)
    assert {m: r["rank"] for m, r in got["models"].items()} == {m: r["rank"] for m, r in want["models"].items()}


def test_layout_normalises_huge_axes_directly():
    lay = Layout(name="x", size=1.0, positions=[[1, 0, 0]], axes=[[1e308, 1e308, 0]])
    np.testing.assert_allclose(lay.axes, [[2**-0.5, 2**-0.5, 0]])
    with pytest.raises(ValueError, match="axis 0 is the zero vector"):
        Layout(name="x", size=1.0, positions=[[1, 0, 0]], axes=[[0, 0, 0]])


def test_positions_scaled_by_1e300_are_refused_not_inf(tmp_path, capsys):
    text = LAYOUT.replace("0.035, 0, 0]", "3.5e+298, 0, 0]").replace("0, 0, -0.035]", "0, 0, -3.5e+298]")
    f = _write(tmp_path, text)
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: accelerometers[0].position: lever arm |r| / a = 1e+300 exceeds 1e+06 at "
        "accelerometer 0: positions and size must both be in metres\n")


def test_bounding_radius_has_no_overflow():
    lay = Layout(name="x", size=1e300, positions=[[1e305, 1e305, 0]], axes=[[0, 0, 1]])
    assert lay.bounding_radius == pytest.approx(2**0.5 * 1e305)


# -- item 6: sizes, every sensor at the origin --------------------------------------------------------

@pytest.mark.parametrize("size", ["1e308", "1.0e-308", "1e-300", "2e3"])
def test_absurd_sizes_are_one_line(tmp_path, capsys, size):
    f = _write(tmp_path, LAYOUT.replace("size: 0.035", f"size: {size}"))
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: size: expected a length between 1e-06 and 1000 m (the normalising length a in "
        f"metres), got {float(size)!r}\n")


def test_absurd_size_in_a_problem_is_one_line(tmp_path, capsys):
    f = _write(tmp_path, PROBLEM.replace("size: 0.035", "size: 1e308"), "p.yaml")
    assert main(["optimize", str(f), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: size: expected a length between 1e-06 and 1000 m (a [m]: sphere radius, cube "
        "half-side, board half-length or cylinder radius), got 1e+308\n")


def test_every_sensor_at_the_origin_is_reported(tmp_path, capsys):
    """The bound's guard max(rho, 1e-300) squared to 0 (ZeroDivisionError, exit 3); now w' has no bound."""
    text = "\n".join(ln.split(", position:")[0] + ", position: [0, 0, 0], axis:" + ln.split("axis:")[1]
                     if ln.startswith("  - {name:") else ln for ln in LAYOUT.splitlines()) + "\n"
    f = _write(tmp_path, text)
    data = _evaluate_json(capsys, f)
    assert data["bounding_radius"] == 0.0
    assert data["bounds"] == {"radius_ratio": 0.0, "units": "dual", "p_gdop": pytest.approx(3 / 12**0.5),
                              "w_gdop": None, "gdop": None}
    assert data["w_gdop"] is None and data["headline"]["gdop"] is None
    assert main(["evaluate", str(f)]) == 0
    out = capsys.readouterr().out
    assert "lower bounds for |r| <= 0 a (dual):  p''GDOP 0.8660   w'GDOP inf   GDOP inf\n" in out
    assert "  note: every sensor at the origin: no lever arm, w' is not observable\n" in out


# -- item 7: sizes outside 1 mm .. 10 m warn ----------------------------------------------------------

def test_millimetres_typed_as_metres_warn_one_line(tmp_path, capsys):
    text = LAYOUT.replace("size: 0.035", "size: 35").replace("0.035", "35")
    f = _write(tmp_path, text)
    assert main(["evaluate", str(f), "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == (f"layout-opt: warning: {f}: size: 35 m is outside the usual 1 mm .. 10 m of an accelerometer "
                   "array (a length in millimetres?)\n")
    assert json.loads(out)["size"] == 35


def test_problem_size_warns_and_usual_sizes_do_not(tmp_path, capsys):
    f = _write(tmp_path, PROBLEM.replace("size: 0.035", "size: 0.0005"), "p.yaml")
    from layout_opt.config.problem import load_problem

    load_problem(f)
    assert capsys.readouterr().err == (
        f"layout-opt: warning: {f}: size: 0.0005 m is outside the usual 1 mm .. 10 m of an accelerometer array "
        "(a length in kilometres?)\n")
    assert main(["evaluate", str(PAPER), "--json"]) == 0
    assert capsys.readouterr().err == ""
