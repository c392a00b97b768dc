"""The layout file contract: shipped files load; bad input gets one pinned line, exit 2, no traceback."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from layout_opt import load_layout
from layout_opt.cli.main import main
from layout_opt.config.layout_file import STATUSES, layout_from_mapping
from layout_opt.io import dump_yaml

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "problems" / "layouts").glob("*.yaml"))
ONE = "  - {name: A1, position: [0, 0, 0], axis: [0, 0, 1]}\n"


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_layout_loads_with_provenance(path):
    lay = load_layout(path)
    assert lay.name == path.stem
    assert lay.meta["status"] in STATUSES and lay.meta["source"]
    np.testing.assert_allclose(np.linalg.norm(lay.axes, axis=1), 1.0)


def test_shipped_layouts_match_the_shared_reference_set():
    """problems/layouts/ is a copy of shared/reference/layouts/ (when that folder is beside the project)."""
    ref = ROOT.parent / "shared" / "reference" / "layouts"
    if not ref.is_dir():
        pytest.skip("shared/ not beside this checkout")
    import yaml

    for f in sorted(ref.glob("*.yaml")):
        text = f.read_text()
        ours = load_layout(ROOT / "problems" / "layouts" / f.name)
        # the shared files are not all valid YAML (unquoted ': ' in free text); compare the geometry lines
        accel = yaml.safe_load("\n".join(ln for ln in text.splitlines() if ln.startswith(("  -", "accel"))))
        np.testing.assert_allclose(ours.positions, [a["position"] for a in accel["accelerometers"]])


def test_round_trip_through_to_mapping():
    lay = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    import yaml

    again = layout_from_mapping(yaml.safe_load(dump_yaml(lay.to_mapping())))
    np.testing.assert_array_equal(again.positions, lay.positions)
    np.testing.assert_array_equal(again.axes, lay.axes)
    assert again.names == lay.names and dict(again.meta) == dict(lay.meta)


def test_axes_are_normalised_on_load(tmp_path):
    f = tmp_path / "l.yaml"
    f.write_text("name: x\nsize: 1\naccelerometers:\n  - {name: A1, position: [1, 0, 0], axis: [0, 3, 4]}\n")
    np.testing.assert_allclose(load_layout(f).axes, [[0, 0.6, 0.8]])


BAD = [
    ("notyaml", "name: x\nsize: [1\n",
     "not valid YAML: expected ',' or ']', but got '<stream end>' at line 3, column 1"),
    ("list", "- a\n- b\n", "(top level): expected a mapping (layout file), got a list"),
    ("empty", "", "(top level): expected a mapping (layout file), got an empty file"),
    ("nosize", "name: x\naccelerometers:\n" + ONE, "size: required key is missing"),
    ("noacc", "name: x\nsize: 0.035\n", "accelerometers: required key is missing"),
    ("badpos", "name: x\nsize: 1\naccelerometers:\n" + ONE * 0
     + "  - {name: A1, position: [0, 0, 0], axis: [0, 0, 1]}\n  - {name: A2, position: [0, 1], axis: [1, 0, 0]}\n",
     "accelerometers[1].position: expected three finite numbers [x, y, z], got [0, 1]"),
    ("nan", "name: x\nsize: 1\naccelerometers:\n  - {name: A1, position: [0, 0, .nan], axis: [0, 0, 1]}\n",
     "accelerometers[0].position: expected three finite numbers [x, y, z], got [0, 0, nan]"),
    ("strpos", "name: x\nsize: 1\naccelerometers:\n  - {name: A1, position: [0, a, 0], axis: [0, 0, 1]}\n",
     "accelerometers[0].position: expected three finite numbers [x, y, z], got [0, 'a', 0]"),
    ("zeroaxis", "name: x\nsize: 1\naccelerometers:\n  - {name: A1, position: [0, 0, 0], axis: [0, 0, 0]}\n",
     "accelerometers[0].axis: expected a non-zero direction, got [0, 0, 0]"),
    ("negsize", "name: x\nsize: -1\naccelerometers:\n" + ONE,
     "size: expected a positive finite number (the normalising length a in metres), got -1"),
    ("zerosize", "name: x\nsize: 0\naccelerometers:\n" + ONE,
     "size: expected a positive finite number (the normalising length a in metres), got 0"),
    ("dup", "name: x\nsize: 1\naccelerometers:\n" + ONE + ONE,
     "accelerometers[1].name: duplicate name 'A1' (also accelerometers[0])"),
    ("unknown", "name: x\nsize: 1\ncolour: red\naccelerometers:\n" + ONE,
     "colour: unknown key (allowed: name, size, accelerometers, description, source, status, units, design_model, "
     "meta)"),
    ("unkacc", "name: x\nsize: 1\naccelerometers:\n  - {name: A1, position: [0, 0, 0], axis: [0, 0, 1], gain: 2}\n",
     "accelerometers[0].gain: unknown key (allowed: name, position, axis)"),
    ("badname", "name: a b/c\nsize: 1\naccelerometers:\n" + ONE,
     "name: expected a file-name-safe string (letters, digits, '_', '.', '+', '-'), got 'a b/c'"),
    ("status", "name: x\nsize: 1\nstatus: maybe\naccelerometers:\n" + ONE,
     "status: expected one of documented, reconstruction, guess, derived, optimised, got 'maybe'"),
    ("units", "name: x\nsize: 1\nunits: [[A1, A9]]\naccelerometers:\n" + ONE,
     "units[0]: unknown accelerometer 'A9'"),
    ("few", "name: x\nsize: 1\naccelerometers:\n" + ONE,
     "accelerometers: expected at least 6 accelerometers (six unknowns p'', w'), got 1"),
]


@pytest.mark.parametrize("stem, text, message", BAD, ids=[b[0] for b in BAD])
def test_bad_layout_file_gives_one_pinned_line(tmp_path, capsys, stem, text, message):
    f = tmp_path / f"{stem}.yaml"
    f.write_text(text)
    assert main(["evaluate", str(f)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err == f"layout-opt: error: {f}: {message}\n"


def test_model_needing_more_sensors_is_an_error(capsys):
    f = ROOT / "problems" / "layouts" / "zou-nine-a.yaml"
    assert main(["evaluate", str(f), "--model", "12"]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: accelerometers: model 12 has 12 unknowns and needs at least 12 "
        "accelerometers, got 9\n")


def test_unresolvable_model_is_reported_not_an_error(capsys):
    """zou-nine-a under model 12 (no --model): 9 sensors cannot resolve 12 unknowns; reported in JSON."""
    assert main(["evaluate", str(ROOT / "problems" / "layouts" / "zou-nine-a.yaml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    m12 = data["models"]["12"]
    assert m12["rank"] == 9 and m12["redundancy"] == 0
    assert m12["identifiable"]["wx^2"] is False and m12["reason"].startswith("not identifiable")


def test_missing_file(capsys, tmp_path):
    assert main(["evaluate", str(tmp_path / "nope.yaml")]) == 2
    assert capsys.readouterr().err == f"layout-opt: error: {tmp_path / 'nope.yaml'}: no such file\n"
