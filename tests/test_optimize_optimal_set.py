"""The optimal set of the paper's problem (the facts behind results/optimal-set/README.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from layout_opt.io import to_jsonable
from layout_opt.studies.optimal_set import optimal_set_facts, prism_layout

ROOT = Path(__file__).resolve().parents[1]
BOUND = math.sqrt(1.5)


@pytest.fixture(scope="module")
def facts():
    return optimal_set_facts(starts=5, seed=0)


def test_model9_optimal_points_are_the_face_centres(facts):
    finite = [r for r in facts["model9_patterns"] if r["gdop_model9"] is not None and math.isfinite(r["gdop_model9"])]
    assert len(facts["model9_patterns"]) == 27 and len(finite) == 3
    assert finite[0]["points"] == "+x -x +y -y +z -z" and finite[0]["gdop_model9"] == pytest.approx(BOUND, abs=1e-12)
    assert finite[1]["gdop_model9"] > BOUND + 0.2
    assert all(r["valid"] for r in facts["model9_patterns"])  # model 9 is exact on every pattern
    opt = facts["model9_optimiser"]
    assert opt["certified"] and opt["reached_bound"] == 5
    assert opt["vs_paper_positions_only"]["equivalent"]
    for best, paper in opt["indices_equal_to_paper"].values():
        assert best == pytest.approx(paper, abs=1e-12)


def test_in_plane_angle_changes_no_index(facts):
    inv = facts["angle_invariance"]
    assert inv["max_abs_change_of_HtH"] < 1e-12
    for rng in inv["gdop_range_by_model"].values():
        assert rng["max"] - rng["min"] < 1e-12 and rng["min"] == pytest.approx(BOUND, abs=1e-12)
    # with the axes along the body axes the optimum is unique up to rotation, relabelling and signs:
    assert inv["axes_along_body_axes_vs_paper"]["equivalent"]
    # ... while another O_h-symmetric member of the optimal set is a different array
    assert not inv["axes_at_45deg_vs_paper"]["equivalent"]
    assert inv["axes_at_45deg_gdop_model9"] == pytest.approx(BOUND, abs=1e-12)


def test_model6_family(facts):
    m6 = facts["model6_optimiser"]
    assert m6["certified"] and m6["reached_bound"] == 5
    assert m6["max_abs_M_minus_4I"] < 1e-6 and m6["paper_M_minus_4I"] == 0.0
    assert m6["max_abs_sum_rhat"] < 1e-6 and m6["max_abs_sum_rhat_rhatT_minus_2I"] < 1e-6
    for p in facts["prism_family"]:
        assert p["gdop_model6"] == pytest.approx(BOUND, abs=1e-12)
        assert p["positions_vs_paper"]["equivalent"] == (p["twist_deg"] == 60.0)


def test_prism_layout_is_a_model6_optimum_but_not_model9_exact():
    from layout_opt.model import evaluate_model

    lay = prism_layout(15.0)
    assert evaluate_model(lay, "6").indices.gdop == pytest.approx(BOUND, abs=1e-12)
    assert not evaluate_model(lay, "9").valid


def test_committed_facts_match_the_generator():
    """results/optimal-set/facts.json is the output of `python -m layout_opt.studies.optimal_set`."""
    committed = json.loads((ROOT / "results" / "optimal-set" / "facts.json").read_text())
    fresh = to_jsonable(optimal_set_facts(starts=committed["starts"], seed=committed["seed"]))
    _close(committed, fresh)


def _close(a, b, path="$"):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9), path
    else:
        assert a == b, path
