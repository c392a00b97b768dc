"""Command-line and problem-file input that used to be accepted silently or crash (issue 13, items 8, 11)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main

ROOT = Path(__file__).resolve().parents[1]


def _cores() -> int:
    """The CPU cores this process may use (what the commands cap --workers at)."""
    return len(os.sched_getaffinity(0))

PAPER = ROOT / "problems" / "layouts" / "paper-spherical-12.yaml"
MODEL6 = (ROOT / "problems" / "paper-sphere-dual-12-model6.yaml").read_text().replace(
    "references: [layouts/paper-spherical-12.yaml]", "references: []")
CUBE = (ROOT / "problems" / "cube-single-12.yaml").read_text()


def _write(tmp_path: Path, text: str, name: str) -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


def _layout(tmp_path: Path, name: str, positions, axes, size: float, units: int = 1) -> Path:
    lines = [f"name: {name}", f"size: {size}"]
    if units > 1:
        groups = [[f"A{k + j + 1}" for j in range(units)] for k in range(0, len(positions), units)]
        lines.append("units: " + str(groups).replace("'", ""))
    lines.append("accelerometers:")
    for i, (p, u) in enumerate(zip(positions, axes, strict=True)):
        lines.append(f"  - {{name: A{i + 1}, position: {[float(x) for x in p]}, axis: {[float(x) for x in u]}}}")
    return _write(tmp_path, "\n".join(lines) + "\n", f"{name}.yaml")


# -- item 8: verify reports degenerate layouts on the mount, in text and JSON --------------------------

def _equator_parallel(tmp_path):
    """Six points on the equator of the 35 mm sphere, every axis along z (tangent there): all parallel."""
    ang = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    pos = 0.035 * np.c_[np.cos(ang), np.sin(ang), 0 * ang]
    return _layout(tmp_path, "parallel-6", pos, [[0, 0, 1]] * 6, 0.035)


def _triads_at_one_point(tmp_path):
    """Four body-aligned triads at one point of the sphere (the Hessian is not finite: eigh did not converge)."""
    return _layout(tmp_path, "one-point-triads", [[0, 0, 0.035]] * 12, np.vstack([np.eye(3)] * 4), 0.035, units=3)


@pytest.mark.parametrize("make, problem", [(_equator_parallel, "verify/single-tangent-6.yaml"),
                                           (_triads_at_one_point, "triaxial-12.yaml")],
                         ids=["parallel-axes", "triads-at-one-point"])
def test_verify_reports_degenerate_layouts_in_text_and_json(tmp_path, capsys, make, problem):
    lay = make(tmp_path)
    prob = str(ROOT / "problems" / problem)
    assert main(["verify", str(lay), "--problem", prob]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    lines = out.splitlines()
    assert lines[1] == "checked with model 6 (the problem's model)"
    assert lines[3].startswith("objective inf (p_gdop ") and lines[3].endswith(", w_gdop inf, gdop inf)")
    assert lines[4] == ("degenerate layout: the objective is not finite (the problem's model does not identify its "
                        "unknowns from this layout); no derivatives, Hessian or zero modes exist here")
    assert "classification: not_stationary" in lines
    assert any(ln.startswith("closed-form bound ") and ln.endswith(", gap none: not certified") for ln in lines)
    assert main(["verify", str(lay), "--problem", prob, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["fits"] is True and data["objective"] is None and data["classification"] == "not_stationary"
    assert data["model_choice"] == {"model": "6", "source": "given", "text": "model 6 (the problem's model)"}


# -- item 11: mount keys, --rtol, --workers ------------------------------------------------------------

@pytest.mark.parametrize("key, value, mount", [("half_width", "0.01", "plane"), ("height", "0.05", "cylinder"),
                                               ("max_per_face", "2", "cube")])
def test_keys_of_another_mount_are_refused(tmp_path, capsys, key, value, mount):
    text = CUBE if mount != "cube" else MODEL6
    f = _write(tmp_path, text + f"{key}: {value}\n", "p.yaml")
    assert main(["optimize", str(f), "--out", str(tmp_path / "out")]) == 2
    here = "cube" if mount != "cube" else "sphere"
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: {key}: applies to mount: {mount} only, not to mount: {here}\n")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("rtol", ["10", "0.5", "1e-17"])
def test_rtol_outside_its_range_is_refused(capsys, rtol):
    assert main(["evaluate", str(PAPER), "--rtol", rtol]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: --rtol: expected 1e-15 .. 0.01, got {float(rtol):g} (singular values below rtol x the "
        "largest count as zero: under 1e-15 round-off counts as rank, over 0.01 real directions count as null)\n")


def test_rtol_in_range_is_accepted(capsys):
    assert main(["evaluate", str(PAPER), "--rtol", "1e-6", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["rank_rtol"] == 1e-6


def test_workers_beyond_the_cores_are_refused(tmp_path, capsys):
    cores = _cores()
    many = cores + 1
    f = _write(tmp_path, MODEL6, "p.yaml")
    assert main(["optimize", str(f), "--out", str(tmp_path / "out"), "--workers", str(many)]) == 2
    s = "s" if cores > 1 else ""
    assert capsys.readouterr().err == (
        f"layout-opt: error: --workers: {many} worker processes for {cores} CPU core{s}: more workers than cores "
        f"only share them and multiply the memory; use at most {cores} (or --force-workers)\n")
    g = _write(tmp_path, MODEL6.replace("seed: 0}", f"seed: 0, workers: {many}}}"), "q.yaml")
    assert main(["optimize", str(g), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {g}: solver.workers: {many} worker processes for {cores} CPU core{s}: more workers "
        f"than cores only share them and multiply the memory; use at most {cores} (or --force-workers)\n")
    assert not (tmp_path / "out").exists()
    # --force-workers: tests/test_input_design_model.py runs optimize with it
