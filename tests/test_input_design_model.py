"""Layouts record the model they were designed for; analyses default to it and say so (issue 13, item 12)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import yaml

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]


def _cores() -> int:
    """The CPU cores this process may use (what the commands cap --workers at)."""
    return len(os.sched_getaffinity(0))

PAPER = ROOT / "problems" / "layouts" / "paper-spherical-12.yaml"
MODEL6 = (ROOT / "problems" / "paper-sphere-dual-12-model6.yaml").read_text().replace(
    "references: [layouts/paper-spherical-12.yaml]", "references: []")
MINIMAL_SECTION = "sensitivity:\n  position_error: 0.001\n  axis_error: 0.01\n"
DESIGNED = "model 6 (the model this layout was designed for)"


def _with_design_model(tmp_path: Path, model: str) -> Path:
    f = tmp_path / f"paper-designed-{model}.yaml"
    f.write_text(PAPER.read_text().replace("status: documented\n", f"status: documented\ndesign_model: \"{model}\"\n"))
    return f


@pytest.fixture(scope="module")
def optimized(tmp_path_factory):
    """``layout-opt optimize`` of a model-6 problem (one start, more workers than cores, forced)."""
    tmp = tmp_path_factory.mktemp("opt")
    prob = tmp / "p.yaml"
    prob.write_text(MODEL6)
    out = tmp / "out"
    rc = main(["optimize", str(prob), "--out", str(out), "--starts", "1", "--quiet", "--json",
               "--workers", str(_cores() + 1), "--force-workers"])
    return rc, out


def test_optimize_records_the_design_model(optimized, capsys):
    rc, out = optimized
    assert rc == 0
    raw = yaml.safe_load((out / "layout.yaml").read_text())
    assert raw["design_model"] == "6"
    assert list(raw)[-2:] == ["design_model", "accelerometers"]
    assert load_layout(out / "layout.yaml").meta["design_model"] == "6"
    result = json.loads((out / "result.json").read_text())
    assert result["best"]["layout"]["design_model"] == "6"
    assert result["solver"]["workers"] == _cores() + 1  # --force-workers let it through


def test_redundancy_of_an_optimized_layout_defaults_to_its_design_model(optimized, capsys):
    """The old default, the first of 9, 11, 12 valid for the layout, was model 12 for this model-6 design."""
    _, out = optimized
    assert main(["redundancy", str(out / "layout.yaml")]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0] == f"decoding with {DESIGNED}"
    assert text.splitlines()[2].startswith("model 6: rank 6, parity-space dimension 6")
    assert main(["redundancy", str(out / "layout.yaml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["model"] == "6" and data["model_choice"] == {"model": "6", "source": "design_model",
                                                              "text": DESIGNED}


def test_redundancy_without_a_design_model_says_it_is_a_default(capsys):
    assert main(["redundancy", str(PAPER), "--json"]) == 0
    choice = json.loads(capsys.readouterr().out)["model_choice"]
    assert choice == {"model": "9", "source": "default",
                      "text": "model 9 (a default: the first of 9, 11, 12 valid for the layout that identifies "
                              "(f, alpha), else 6; the layout file records no design_model)"}
    assert main(["redundancy", str(PAPER), "--model", "11", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model_choice"]["text"] == "model 11 (--model)"


@pytest.mark.parametrize("problem_model, design, model, why", [
    (None, "6", "6", "the model this layout was designed for"),
    (None, None, "9", "a default: the paper's decoder; the layout file records no design_model"),
    ('"6"', None, "6", "the problem file's model"),
    ('"12"', "6", "6", "the model this layout was designed for"),
])
def test_minimal_sensitivity_section_decodes_with_the_design_model(tmp_path, capsys, problem_model, design,
                                                                    model, why):
    prob = tmp_path / "s.yaml"
    prob.write_text((f"model: {problem_model}\n" if problem_model else "") + MINIMAL_SECTION)
    lay = _with_design_model(tmp_path, design) if design else PAPER
    assert main(["sensitivity", str(lay), "--problem", str(prob), "--samples", "50"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("installation-error sensitivity of paper-spherical-12 (documented), a = 35 mm, "
                               f"model {model}")
    assert lines[1] == f"decoding with model {model} ({why})"


def test_the_sections_own_model_wins(tmp_path, capsys):
    prob = tmp_path / "s.yaml"
    prob.write_text(MINIMAL_SECTION + '  model: "11"\n')
    assert main(["sensitivity", str(_with_design_model(tmp_path, "6")), "--problem", str(prob), "--samples", "50",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["model"] == "11" and data["model_choice"]["text"] == "model 11 (the sensitivity section's model)"


def test_a_problems_sensitivity_section_without_model_decodes_with_the_problems_model(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(MODEL6 + MINIMAL_SECTION)
    problem, _ = load_problem(f)
    assert json.loads(problem.sensitivity)["model"] == "6"


def test_evaluate_headline_uses_the_design_model(tmp_path, capsys):
    lay = _with_design_model(tmp_path, "9")
    assert main(["evaluate", str(lay)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[4] == ("headline, decoding with model 9 (the model this layout was designed for): "
                        "p''GDOP 0.8660   w'GDOP 0.8660   GDOP 1.2247")
    assert main(["evaluate", str(PAPER), "--json"]) == 0
    head = json.loads(capsys.readouterr().out)["headline"]
    assert head["model"] == "6" and head["source"] == "default" and head["text"] == (
        "model 6 (a default: the paper's six-column model; the layout file records no design_model)")


def test_verify_defaults_to_the_design_model_when_the_problem_names_none(tmp_path, capsys):
    prob = tmp_path / "p.yaml"
    text = (ROOT / "problems" / "paper-sphere-dual-12.yaml").read_text()
    prob.write_text("\n".join(ln for ln in text.splitlines() if not ln.startswith(("model:", "references:"))) + "\n")
    assert main(["verify", str(_with_design_model(tmp_path, "9")), "--problem", str(prob)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1] == "checked with model 9 (the model this layout was designed for)"
    assert "classification: strict_local_minimum" in lines
    assert main(["verify", str(PAPER), "--problem", str(prob), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["model_choice"]["text"] == ("model 6 (a default: the model of a problem file without model:; "
                                            "the layout file records no design_model)")


def test_verify_notes_a_design_model_other_than_the_problems(tmp_path, capsys):
    prob = ROOT / "problems" / "paper-sphere-dual-12-model6.yaml"
    assert main(["verify", str(_with_design_model(tmp_path, "9")), "--problem", str(prob), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["model_choice"]["text"] == "model 6 (the problem's model)"
    assert data["notes"][-1] == "the layout was designed for model 9, checked with model 6 (the problem's model)"


@pytest.mark.parametrize("value, message", [
    ('"7"', "design_model: expected one of '6', '9', '11', '12', got '7'"),
    ("[6]", "design_model: expected one of '6', '9', '11', '12', got [6]"),
])
def test_bad_design_model_is_one_line(tmp_path, capsys, value, message):
    f = tmp_path / "l.yaml"
    f.write_text(PAPER.read_text().replace("status: documented\n", f"status: documented\ndesign_model: {value}\n"))
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == f"layout-opt: error: {f}: {message}\n"


def test_integer_design_model_is_accepted(tmp_path):
    f = tmp_path / "l.yaml"
    f.write_text(PAPER.read_text().replace("status: documented\n", "status: documented\ndesign_model: 12\n"))
    assert load_layout(f).meta["design_model"] == "12"


def test_committed_optimize_layouts_load_and_record_their_problems_model():
    """results/<name>/layout.yaml (written by `layout-opt optimize problems/<name>.yaml`) loads - sites-housing-8
    could not, its `sites:` metadata was a top-level key - and records the problem's model."""
    found = sorted(ROOT.glob("results/*/layout.yaml"))
    assert len(found) >= 9
    for f in found:
        problem, _ = load_problem(ROOT / "problems" / f"{f.parent.name}.yaml")
        assert load_layout(f).meta["design_model"] == problem.model, f
