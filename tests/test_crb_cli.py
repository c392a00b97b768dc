"""`layout-opt crb`: the JSON contract, the text report, per-sensor noise from the layout file, input errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml

from layout_opt.cli.main import main

LAYOUTS = Path(__file__).resolve().parents[1] / "problems" / "layouts"
PAPER = str(LAYOUTS / "paper-spherical-12.yaml")
TETRA = str(LAYOUTS / "tetra-triads-12.yaml")
DESIGNED = str(Path(__file__).resolve().parents[1] / "results" / "crb-worst-12" / "layout.yaml")

KEYS = ("fisher_rank", "omega_identifiable", "crb_trace_f", "crb_trace_alpha", "crb_trace_omega", "tau_f_alpha",
        "omega_index", "unidentifiable_directions", "seed")


def _json(capsys, *args):
    assert main(["crb", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_contract_and_the_paper_blind_axis(capsys):
    d = _json(capsys, PAPER, "--omega", "1", "0", "0")
    for key in KEYS:
        assert key in d
    assert d["fisher_rank"] == 8 and d["omega_identifiable"] is False
    assert d["crb_trace_omega"] is None and d["omega_index"] is None
    assert d["unidentifiable_directions"] == [{"omega_x": 1.0}]
    assert d["blind_along_line"] == [True]
    assert d["crb_trace_f"] == pytest.approx(0.01**2 * 0.75, rel=1e-9)  # p''GDOP^2 = 0.75
    assert d["tau_f_alpha"] == pytest.approx(1.5, rel=1e-9)  # GDOP^2: (f, alpha) decoupled from omega
    assert d["sigma"] == 0.01 and d["sigma_source"] == "default" and d["seed"] is None
    assert "ml_over_crb" not in d


def test_json_window_and_monte_carlo(capsys):
    d = _json(capsys, TETRA, "--omega", "1", "2", "0.5", "--window", "3", "--rate", "100", "--alpha", "20", "0", "0",
              "--sigma", "0.001", "--ml-trials", "40", "--seed", "3")
    assert d["fisher_rank"] == 9 and d["omega_identifiable"] is True and d["sign_ambiguous"] is False
    assert d["window"]["t_end"] == pytest.approx(0.02) and d["window"]["omega_end"] == pytest.approx([1.4, 2, 0.5])
    assert d["seed"] == 3 and d["ml"]["trials"] == 40 and d["sigma"] == 0.001
    assert set(d["ml_over_crb"]) == {"f", "alpha", "omega"}
    assert all(0.3 < v < 3 for v in d["ml_over_crb"].values())
    assert all(math.isfinite(d[k]) for k in ("crb_trace_f", "crb_trace_alpha", "crb_trace_omega"))


def test_json_monte_carlo_attains_the_crb_within_5_percent_at_high_snr(capsys):
    """Issue 17 done-when through the command: `crb LAYOUT ... --ml-trials T --seed S --json` on the committed
    crb_worst optimum; every key the issue lists, and the plain MSE / CRB within 5 % (> 3 SE) per group."""
    d = _json(capsys, DESIGNED, "--omega", "1", "2", "-0.5", "--alpha", "2", "-1", "0.5", "--sigma", "1e-4",
              "--ml-trials", "8000", "--seed", "7")
    for key in (*KEYS, "ml_over_crb"):
        assert key in d, key
    assert d["fisher_rank"] == 9 and d["omega_identifiable"] is True and d["unidentifiable_directions"] == []
    assert d["seed"] == 7 and d["ml"]["trials"] == 8000 and d["ml"]["converged"] == 1.0
    for g in ("f", "alpha", "omega"):
        se = d["ml"]["ml_over_crb_se"][g]
        assert 3 * se < 0.05 and abs(d["ml_over_crb"][g] - 1.0) <= 0.05, (g, d["ml_over_crb"][g], se)


def test_text_report_explains_the_blind_direction(capsys):
    assert main(["crb", PAPER, "--omega", "0", "2", "0"]) == 0
    out = capsys.readouterr().out
    assert "rank 8 of 9" in out
    assert "blind direction 1: omega_y: a change of the rate along (0, 1, 0)" in out
    assert "no trace in the readings at all" in out
    assert "omega is determined up to sign" in out


def _layout_file(tmp_path: Path, noise) -> str:
    data = yaml.safe_load(Path(TETRA).read_text())
    data["meta"] = {"noise_sigma": noise}
    p = tmp_path / "noisy.yaml"
    p.write_text(yaml.safe_dump(data))
    return str(p)


def test_per_sensor_noise_from_the_layout_file(tmp_path, capsys):
    names = [a["name"] for a in yaml.safe_load(Path(TETRA).read_text())["accelerometers"]]
    noise = {nm: (0.03 if nm.startswith("T1") else 0.01) for nm in names}
    d = _json(capsys, _layout_file(tmp_path, noise), "--omega", "1", "0.5", "-0.2")
    assert d["sigma_source"] == "layout meta.noise_sigma" and d["sigma"][:3] == [0.03] * 3
    assert d["tau_f_alpha"] > d["tau_f_alpha_known_omega"]  # unequal noise couples omega in
    flat = _json(capsys, _layout_file(tmp_path, 0.02), "--omega", "1", "0.5", "-0.2")
    assert flat["sigma"] == 0.02
    override = _json(capsys, _layout_file(tmp_path, noise), "--omega", "1", "0.5", "-0.2", "--sigma", "0.02")
    assert override["sigma_source"] == "--sigma" and override["crb_trace_f"] == pytest.approx(flat["crb_trace_f"])


@pytest.mark.parametrize(("args", "message"), [
    (["--window", "3"], "layout-opt: error: --window and --rate go together"),
    (["--sigma", "-1"], "layout-opt: error: --sigma: expected a positive noise level in m/s^2, got -1.0"),
    (["--ml-trials", "0"], "layout-opt: error: --ml-trials: expected a positive number of trials, got 0"),
    (["--window", "0", "--rate", "10"], "layout-opt: error: --window: expected a positive number of samples, got 0"),
])
def test_usage_errors(capsys, args, message):
    assert main(["crb", PAPER, "--omega", "1", "0", "0", *args]) == 2
    assert capsys.readouterr().err.strip() == message


def test_bad_noise_entries_name_the_key(tmp_path, capsys):
    path = _layout_file(tmp_path, [0.01, 0.02])
    assert main(["crb", path, "--omega", "1", "0", "0"]) == 2
    assert capsys.readouterr().err.strip() == (
        f"layout-opt: error: {path}: meta.noise_sigma: expected 12 noise levels (one per accelerometer), got 2")
    path = _layout_file(tmp_path, {"T1x": -0.01})
    assert main(["crb", path, "--omega", "1", "0", "0"]) == 2
    assert "meta.noise_sigma: no noise level for accelerometer 'T1y'" in capsys.readouterr().err
