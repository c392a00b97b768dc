"""`layout-opt optimize` on a worst-case-over-directions objective: the exchange loop runs, the reported value is
the true worst case (re-checked over >= 2000 directions), result.json records the rounds (issue 17, done-when 2).

The committed result is results/crb-worst-12/ (`layout-opt optimize problems/crb-worst-12.yaml`).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from layout_opt import terms
from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem, problem_from_mapping
from layout_opt.crb.worst import direction_values, hemisphere_directions, true_worst_case
from layout_opt.optimize.worst_case import RECHECK_DIRECTIONS, needs_exchange, recheck

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems" / "crb-worst-12.yaml"
RESULT = ROOT / "results" / "crb-worst-12"


def _committed():
    data = json.loads((RESULT / "result.json").read_text())
    return data, load_layout(RESULT / "layout.yaml")


def _worst_over(layout, spec, n_grid: int) -> float:
    """The worst case of crb_worst over a hemisphere grid of n_grid directions (+ 13 structured) refined locally."""
    return float(true_worst_case(layout, term="crb_worst", spec=spec, n_grid=n_grid).value)


def test_committed_layout_worst_case_equals_the_reported_value():
    data, layout = _committed()
    prob = load_problem(PROBLEM)[0]
    spec = prob.crb_spec
    reported = data["best"]["objective"]
    assert data["best"]["objective_name"] == "crb_worst"
    # a direction search over >= 2000 directions (grid + refinement) on the committed layout file
    for n_grid in (2000, 3001):
        assert _worst_over(layout, spec, n_grid) == pytest.approx(reported, rel=1e-6)
    # a plain dense grid (no refinement) never exceeds it and comes close to it
    d = hemisphere_directions(40000)
    vals = direction_values(layout.positions, layout.axes, d, size=layout.size, term="crb_worst", spec=spec)
    assert vals.max() <= reported * (1 + 1e-6)
    assert vals.max() >= reported * (1 - 1e-5)
    wc = data["worst_case"]
    assert wc["true_worst_case"]["crb_worst"] == reported and wc["objective"] == reported
    assert wc["converged"] is True and wc["rounds"] == len(wc["exchange"]["rounds"]) - 1 >= 1
    assert wc["recheck_directions"] >= RECHECK_DIRECTIONS
    (c,) = wc["recheck"]
    assert c["n_directions"] >= RECHECK_DIRECTIONS and c["relative_difference"] <= 1e-6
    assert wc["exchange"]["tol"] == spec.exchange_tol == 1e-4
    assert wc["exchange"]["checks"][0]["relative_gap"] <= 1e-4
    # the multi-start alone stopped at a worse layout: the loop is what brought it down
    assert wc["multistart_best_objective"] > reported * (1 + 1e-4)
    assert data["problem"]["n"] == 12 and data["problem"]["size"] == 0.035 and data["solver"]["starts"] == 8
    assert data["problem"]["crb"]["omega"] == 1.0 and data["problem"]["crb"]["sigma"] == 0.01


def test_the_front_door_reproduces_the_study_optimum_at_one_rad_per_s():
    """`layout-opt optimize problems/crb-worst-12.yaml` and `layout-opt crb-study` (results/crb) run the same loop on
    the same problem (8 starts, seed 0, tol 1e-4): the committed values agree."""
    data, _ = _committed()
    study = json.loads((ROOT / "results" / "crb" / "study" / "study.json").read_text())
    row = next(r for r in study["rows"] if r["omega0"] == 1.0)
    assert data["best"]["objective"] == pytest.approx(row["optimum"]["crb_worst"], rel=1e-6)


def test_the_check_rejects_the_smoothed_value_and_a_perturbed_layout():
    """Can-fail: the solver's smoothed worst case, or the value of a nearby layout, is not the reported one."""
    data, layout = _committed()
    spec = load_problem(PROBLEM)[0].crb_spec
    reported = data["best"]["objective"]
    smoothed = data["worst_case"]["exchange"]["checks"][0]["smoothed"]
    assert smoothed != pytest.approx(_worst_over(layout, spec, 2000), rel=1e-6)
    axes = layout.axes.copy()
    axes[0] += [1e-3, 0.0, 0.0]
    moved = layout.replace(axes=axes / np.linalg.norm(axes, axis=1, keepdims=True))
    assert _worst_over(moved, spec, 2000) != pytest.approx(reported, rel=1e-6)


def test_the_exchange_loop_is_chosen_by_the_registry_flag(monkeypatch):
    base = {"name": "t", "n": 12, "size": 0.035, "units": "single", "axes": "free", "crb": {"omega": 1.0}}
    crb = problem_from_mapping({**base, "objective": "crb_worst"}, file="<t>")[0]
    weighted = problem_from_mapping({**base, "objective": {"weighted": {"gdop": 1.0, "crb_f_alpha_worst": 0.1}}},
                                    file="<t>")[0]
    capped = problem_from_mapping({**base, "objective": "gdop",
                                   "constraints": [{"index": "crb_worst", "max": 1.0}]}, file="<t>")[0]
    plain = problem_from_mapping({**base, "objective": "gdop"}, file="<t>")[0]
    assert needs_exchange(crb) and needs_exchange(weighted) and needs_exchange(capped)
    assert not needs_exchange(plain)
    assert set(terms.WORST_CASE_TERMS) == {"crb_worst", "crb_f_alpha_worst"}
    # a term without the flag is not refined, whatever its name
    monkeypatch.setitem(terms.TERMS, "crb_worst", dataclasses.replace(terms.TERMS["crb_worst"],
                                                                      worst_over_directions=False))
    assert not needs_exchange(crb)
    with pytest.raises(ValueError, match="at least 2000 directions"):
        recheck(crb, load_layout(RESULT / "layout.yaml"), n_grid=1000)


def _small_problem(tmp_path: Path) -> Path:
    text = {"name": "crb-small", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6",
            "objective": "crb_worst",
            "crb": {"omega": 1.0, "sigma": 0.01, "directions": 12, "check_directions": 1024, "exchange_tol": 3e-3},
            "solver": {"name": "ipopt", "starts": 1, "seed": 0, "options": {"hessian": "limited-memory"}}}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(text))
    return path


def test_optimize_cli_runs_the_exchange_loop_and_reports_the_true_worst_case(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["optimize", str(_small_problem(tmp_path)), "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    data = json.loads((out / "result.json").read_text())
    wc = data["worst_case"]
    assert wc["converged"] and wc["rounds"] >= 1 and wc["exchange"]["added_directions"]  # 12 directions miss the peak
    layout = load_layout(out / "layout.yaml")
    spec = load_problem(out.parent / "p.yaml")[0].crb_spec
    assert _worst_over(layout, spec, 2000) == pytest.approx(data["best"]["objective"], rel=1e-6)
    assert data["best"]["objective"] < wc["multistart_best_objective"]
    assert f"true worst case crb_worst = {data['best']['objective']:.9g}" in text
    assert "exchange loop:" in text and "re-checked over 2013 directions" in text


def test_optimize_cli_interrupted_in_the_exchange_loop_writes_a_partial_result(tmp_path, capsys, monkeypatch):
    import layout_opt.optimize.worst_case as wc

    def stop(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(wc, "refine_worst_case", stop)
    out = tmp_path / "res"
    assert main(["optimize", str(_small_problem(tmp_path)), "--out", str(out), "--quiet"]) == 130
    assert not out.exists()
    data = json.loads((tmp_path / "res.partial" / "result.json").read_text())
    assert data["partial"] is True and "worst_case" not in data
    assert any("interrupted during the exchange loop" in n for n in data["notes"])
    assert "partial result" in capsys.readouterr().err


@pytest.mark.slow
def test_regenerated_result_matches_the_committed_one(tmp_path, capsys):
    """`layout-opt optimize problems/crb-worst-12.yaml` again (about 20 s alone): same value, rounds and layout."""
    data, layout = _committed()
    out = tmp_path / "res"
    assert main(["optimize", str(PROBLEM), "--out", str(out), "--quiet"]) == 0
    new = json.loads((out / "result.json").read_text())
    assert new["best"]["objective"] == pytest.approx(data["best"]["objective"], rel=1e-6)
    assert new["worst_case"]["rounds"] == data["worst_case"]["rounds"]
    assert new["worst_case"]["multistart_best_objective"] == pytest.approx(
        data["worst_case"]["multistart_best_objective"], rel=1e-6)
    for k in ("p_gdop", "w_gdop", "gdop"):
        assert new["best"]["indices"][k] == pytest.approx(
            data["best"]["indices"][k], rel=1e-6)
    fresh = load_layout(out / "layout.yaml")
    np.testing.assert_allclose(fresh.positions, layout.positions, atol=1e-9)
    np.testing.assert_allclose(fresh.axes, layout.axes, atol=1e-9)
