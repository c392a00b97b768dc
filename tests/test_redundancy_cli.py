"""``layout-opt redundancy`` and the committed results/redundancy/."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from layout_opt.cli.main import main
from layout_opt.cli.redundancy import write_reference_results

ROOT = Path(__file__).resolve().parents[1]
LAYOUTS = ROOT / "problems" / "layouts"
PAPER = str(LAYOUTS / "paper-spherical-12.yaml")


def run_json(capsys, *argv):
    assert main(["redundancy", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_of_the_issue(capsys):
    d = run_json(capsys, PAPER, "--model", "9")
    assert d["parity_dim"] == 3
    assert d["detectable"] == [True] * 12
    assert d["isolable"] is False
    assert sorted(d["indistinguishable_groups"]) == [
        ["A1", "A5", "A7", "A11"], ["A2", "A4", "A6", "A9"], ["A3", "A8", "A10", "A12"]]
    assert d["tolerates"] == 1
    rows = {r["k"]: r for r in d["failures"]}
    assert {k: (r["solvable"], r["total"]) for k, r in rows.items()} == {1: (12, 12), 2: (48, 66), 3: (64, 220),
                                                                         4: (0, 495)}
    assert rows[1]["worst_gdop"] == pytest.approx(math.sqrt(2))
    assert rows[4]["worst_gdop"] is None and rows[4]["mean_gdop"] is None  # strict JSON: null
    assert "fdi" not in d


def test_default_model_is_the_first_valid_one(capsys):
    assert run_json(capsys, PAPER)["model"] == "9"
    # tetra-triads: models 9 and 11 are misspecified, 12 holds (and leaves no redundancy)
    d = run_json(capsys, str(LAYOUTS / "tetra-triads-12.yaml"))
    assert d["model"] == "12" and d["model_valid"] and d["parity_dim"] == 0
    assert d["detectable"] == [False] * 12 and d["tolerates"] == 0
    # six sensors: only model 6 identifies the motion
    assert run_json(capsys, str(LAYOUTS / "chen-cube-6.yaml"))["model"] == "6"


def test_table_output(capsys):
    assert main(["redundancy", PAPER, "--model", "6"]) == 0
    out = capsys.readouterr().out
    assert "parity-space dimension 6" in out
    assert "every single fault isolable:   yes" in out
    assert "tolerates any 3 failure(s)" in out


def test_misspecified_model_is_flagged(capsys):
    assert main(["redundancy", str(LAYOUTS / "tetra-triads-12.yaml"), "--model", "9"]) == 0
    assert "assumption FAILS" in capsys.readouterr().out


def test_fdi_and_out_directory(capsys, tmp_path):
    out = tmp_path / "red"
    d = run_json(capsys, PAPER, "--model", "6", "--fdi", "--trials", "20", "--samples", "10", "--seed", "3",
                 "--out", str(out))
    for kind in ("bias", "step"):
        f = d["fdi"][kind]
        assert f["dof"] == 6 and f["trials"] == 20 and f["samples"] == 10
        assert len(f["per_sensor"]["detection_rate"]) == 12
        assert 0 <= f["false_alarm_rate"] < 0.05
    assert d["fdi"]["bias"]["seed"] == 3 and d["fdi"]["step"]["seed"] == 4
    names = sorted(p.name for p in out.iterdir())
    assert names == [".layout-opt.json", "redundancy-failures.png", "redundancy-fdi.png",
                     "redundancy-parity-angles.png", "redundancy.json", "redundancy.txt"]
    assert json.loads((out / "redundancy.json").read_text()) == d


@pytest.mark.parametrize("motion", ["constant", "paper"])
def test_fdi_motions(capsys, motion):
    d = run_json(capsys, PAPER, "--model", "9", "--fdi", "--trials", "10", "--samples", "8", "--motion", motion)
    f = d["fdi"]["bias"]
    assert f["motion"] == motion and f["samples"] == 8
    # model 9 holds for this layout, so exact kinematics leave only noise: false alarms at the design rate
    assert f["false_alarm_rate"] < 0.02


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["/nonexistent.yaml"], "nonexistent.yaml"),
        ([PAPER, "--sigma", "-1"], "--sigma: expected a positive number, got -1.0"),
        ([PAPER, "--false-alarm", "1"], "--false-alarm: expected a probability in (0, 1), got 1.0"),
        ([PAPER, "--trials", "0"], "--trials: expected an integer >= 1, got 0"),
        ([PAPER, "--model", "7"], "invalid choice: '7'"),
        ([str(LAYOUTS / "chen-cube-6.yaml"), "--model", "6", "--fdi"], "no parity space"),
        ([PAPER, "--fdi", "--trials", "100000"], "too many"),
    ],
)
def test_bad_input_is_one_line(capsys, argv, message):
    assert main(["redundancy", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("layout-opt: error: ") and message in err
    assert err.count("\n") == 1


def _close(a, b, path=""):
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-6, abs=1e-9), path
    else:
        assert a == b, path


def test_committed_results_are_regenerated(tmp_path):
    """results/redundancy/ is exactly what write_reference_results writes (text and JSON files)."""
    committed = ROOT / "results" / "redundancy"
    out = tmp_path / "redundancy"
    write_reference_results(out, LAYOUTS, figures=False)
    new = {p.name for p in out.iterdir()}
    old = {p.name for p in committed.iterdir() if p.suffix in (".json", ".txt")}
    assert new == old
    manifest = json.loads((committed / ".layout-opt.json").read_text())
    assert manifest["files"] == sorted(p.name for p in committed.iterdir() if p.name != ".layout-opt.json")
    assert set(json.loads((out / ".layout-opt.json").read_text())["files"]) == new - {".layout-opt.json"}
    for name in sorted(new - {".layout-opt.json"}):
        if name.endswith(".json"):
            _close(json.loads((out / name).read_text()), json.loads((committed / name).read_text()), name)
        else:
            assert (out / name).read_text() == (committed / name).read_text(), name
