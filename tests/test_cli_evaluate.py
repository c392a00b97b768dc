"""`layout-opt evaluate`: the JSON contract, the table, the decoder, the noise figures."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")


def _json(capsys, *args):
    assert main(["evaluate", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_contract(capsys):
    d = _json(capsys, PAPER)
    for key in ("name", "n", "size", "p_gdop", "w_gdop", "gdop", "models"):
        assert key in d
    assert d["name"] == "paper-spherical-12" and d["n"] == 12 and d["size"] == 0.035
    assert d["gdop"] == pytest.approx(math.sqrt(1.5), abs=1e-12)
    assert set(d["models"]) == {"6", "9", "11", "12"}
    for m in d["models"].values():
        for key in ("p_gdop", "w_gdop", "gdop", "rank", "redundancy", "valid", "reason"):
            assert key in m
    assert d["models"]["9"]["rank"] == 9 and d["models"]["9"]["redundancy"] == 3 and d["models"]["9"]["valid"]


def test_json_nulls_where_not_identifiable(capsys):
    d = _json(capsys, str(ROOT / "problems" / "layouts" / "chen-cube-6.yaml"))
    assert d["models"]["9"]["gdop"] is None and d["models"]["9"]["reason"].startswith("not identifiable")
    assert d["models"]["6"]["gdop"] == pytest.approx(math.sqrt(3), abs=1e-12)


def test_json_model_9_invalid_for_triads(capsys):
    d = _json(capsys, str(ROOT / "problems" / "layouts" / "schopp-four-triads-12.yaml"))
    assert d["models"]["9"]["valid"] is False and "misspecified" in d["models"]["9"]["reason"]


def test_decoder_rows_and_values(capsys):
    d = _json(capsys, PAPER, "--model", "9")
    assert d["unknowns"] == ["f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z", "wx*wy", "wx*wz", "wy*wz"]
    dec = np.array(d["decoder"])
    assert dec.shape == (9, 12)
    np.testing.assert_allclose(dec[4, 4], 1 / (4 * 0.035))  # Eq. 10 row 5, A5 (printed 0: erratum)
    np.testing.assert_allclose(np.abs(dec[:3][dec[:3] != 0]), 0.25)


def test_noise(capsys):
    d = _json(capsys, PAPER, "--noise-density", "50", "--bandwidth", "400")
    sigma = 50e-6 * 9.80665 * 20
    assert d["noise"]["models"]["9"]["p_sigma"] == pytest.approx(math.sqrt(0.75) * sigma)


def test_table_output(capsys):
    assert main(["evaluate", PAPER, "--model", "9"]) == 0
    out = capsys.readouterr().out
    assert "GDOP 1.2247" in out and "least-squares decoder of model 9" in out and "7.143" in out


def test_flag_errors(capsys):
    assert main(["evaluate", PAPER, "--noise-density", "50"]) == 2
    assert capsys.readouterr().err == "layout-opt: error: --noise-density and --bandwidth go together\n"
    assert main(["evaluate", PAPER, "--model", "7"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("layout-opt: error: argument --model: invalid choice: '7'") and err.count("\n") == 1


def test_console_script_runs_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\n")
    proc = subprocess.run([sys.executable, "-m", "layout_opt", "evaluate", str(bad)], capture_output=True,
                          text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1


@pytest.mark.parametrize("name, units, bound", [
    ("octa-triads-18", "triaxial", math.sqrt(22.5 / 18)),
    ("paper-spherical-12", "dual", math.sqrt(18 / 12)),
    ("chen-cube-6", "single", math.sqrt(18 / 6)),
])
def test_bound_follows_the_unit_grouping(capsys, name, units, bound):
    d = _json(capsys, str(ROOT / "problems" / "layouts" / f"{name}.yaml"))
    assert d["bounds"]["units"] == units and d["bounds"]["gdop"] == pytest.approx(bound)
