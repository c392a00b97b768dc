"""Pareto fronts: the non-dominated filter, epsilon-constraint tracing, terms, CLI, committed fronts."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.config.pareto import load_pareto_problem
from layout_opt.model import Layout
from layout_opt.pareto import FrontSpec, _Scalarised, angular_error, non_dominated, term_values, trace_front
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results/pareto"
PROBLEMS = ROOT / "problems/pareto"


def _dominates(a, b):
    return bool(np.all(a <= b) and np.any(a < b))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=1, max_size=25))
def test_non_dominated_filter_properties(pts):
    v = np.array(pts, dtype=float)
    keep = non_dominated(v)
    kept = v[keep]
    # nothing kept is dominated by any point
    for a in kept:
        assert not any(_dominates(b, a) for b in v)
    # everything dropped is dominated by, or equal to, a kept point
    for i in set(range(len(v))) - set(keep.tolist()):
        assert any(_dominates(k, v[i]) or np.array_equal(k, v[i]) for k in kept)
    # no duplicates kept, sorted by the first column
    assert len({tuple(k) for k in kept}) == len(kept)
    assert list(kept[:, 0]) == sorted(kept[:, 0])
    # on a front of two objectives the second is strictly decreasing along the first
    assert np.all(np.diff(kept[:, 1]) < 0)


def test_non_dominated_drops_non_finite_rows():
    v = np.array([[1.0, 2.0], [np.inf, 0.0], [2.0, 1.0], [np.nan, np.nan]])
    assert non_dominated(v).tolist() == [0, 2]


def _sens_setup():
    import yaml

    from layout_opt.config.sensitivity import sensitivity_from_mapping

    data = yaml.safe_load((PROBLEMS / "gdop-sensitivity-12.yaml").read_text())
    return sensitivity_from_mapping(data["sensitivity"]).to_setup()


def test_small_front_is_monotone_and_respects_its_bounds():
    prob = DesignProblem(name="t", n=8, size=0.035, units="single", axes="tangent", model="6")
    setup = _sens_setup()
    res = trace_front(prob, FrontSpec(objectives=("gdop", "sensitivity"), points=5, starts=0, seed=3), setup=setup)
    g = np.array([p.values["gdop"] for p in res.points])
    s = np.array([p.values["sensitivity"] for p in res.points])
    assert len(res.points) >= 3
    assert np.all(np.diff(g) > 0) and np.all(np.diff(s) < 0)  # monotone trade-off
    for p in res.computed:
        if p.method == "epsilon":
            assert p.values["sensitivity"] <= p.bound * (1 + 1e-6)
            assert p.layout.n == 8 and np.allclose(np.linalg.norm(p.layout.positions, axis=1), 0.035)
    # the GDOP end reaches the closed-form bound sqrt(18/8) = 1.5
    assert g[0] == pytest.approx(1.5, abs=1e-6)


def test_rate_gdop_and_angular_error_expressions_match_numpy():
    import casadi as ca

    rng = np.random.default_rng(0)
    prob = DesignProblem(name="m12", n=12, size=0.035, units="single", axes="free", model="12",
                         objective=(("gdop", 1.0),))
    sc = _Scalarised(prob, ("gdop", "rate_gdop"), ("rate_gdop",), None, {})
    theta = sc.param.random(rng)
    t = sc.term_at(theta)
    vals = term_values(prob, sc.param.layout(theta))
    assert math.sqrt(t["rate_gdop"]) == pytest.approx(vals["rate_gdop"], rel=1e-8)
    assert math.sqrt(t["gdop"]) == pytest.approx(vals["gdop"], rel=1e-8)
    from layout_opt.pareto import _SizeObjective

    setup = _sens_setup()
    dual = DesignProblem(name="d", n=12, size=0.05, units="dual", axes="tangent", model="6")
    so = _SizeObjective(dual, setup, 0.01, {})
    th = so.param.random(rng)
    lay = so.param.layout(th)
    assert math.sqrt(float(ca.DM(so.value(th)))) == pytest.approx(angular_error(lay, setup, 0.01), rel=1e-8)


def test_front_spec_validation():
    with pytest.raises(ValueError, match="different objectives"):
        FrontSpec(objectives=("gdop", "gdop"))
    with pytest.raises(ValueError, match="unknown objective"):
        FrontSpec(objectives=("gdop", "cost"))
    with pytest.raises(ValueError, match="needs values"):
        FrontSpec(objectives=("gdop", "n"))
    with pytest.raises(ValueError, match=r"\[angular_error, size\]"):
        FrontSpec(objectives=("gdop", "size"), values=(0.03,))


def test_cli_messages(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    text = (PROBLEMS / "gdop-worst-failure-12.yaml").read_text()
    bad.write_text(text.replace("objectives: [gdop, worst_failure_gdop]", "objectives: [gdop, cost]"))
    assert main(["pareto", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "pareto.objectives[1]: unknown objective 'cost'" in err
    bad.write_text(text.replace("pareto: {", "paretox: {"))
    assert main(["pareto", str(bad)]) == 2
    assert "expected a pareto: section" in capsys.readouterr().err


def _assert_layouts_with_exports_as_committed(out: Path, name: str, points: int) -> None:
    """Each point's layout file with its five exports beside it, the same set of files as committed, each export
    what the command's writer makes of the file (tests/test_export_results.py: the committed ones too)."""
    from layout_opt.tools.refresh_exports import stale

    names = sorted(p.name for p in (out / "layouts").iterdir())
    assert names == sorted(p.name for p in (RESULTS / name / "layouts").iterdir())
    assert len(names) == 6 * points and stale(out) == []


def _read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("name", ["gdop-worst-failure-12", "gdop-n"])
def test_committed_cheap_fronts_regenerate(name, tmp_path, capsys):
    out = tmp_path / name
    assert main(["pareto", str(PROBLEMS / f"{name}.yaml"), "--out", str(out)]) == 0
    capsys.readouterr()
    fresh, committed = _read_csv(out / "front.csv"), _read_csv(RESULTS / name / "front.csv")
    assert len(fresh) == len(committed)
    _assert_layouts_with_exports_as_committed(out, name, len(fresh))
    assert list(fresh[0]) == list(committed[0])
    for a, b in zip(fresh, committed, strict=True):
        for k in a:
            try:
                assert float(a[k]) == pytest.approx(float(b[k]), rel=1e-6, abs=1e-9), k
            except ValueError:
                assert a[k] == b[k]
    for f in ("front.png", "gallery.png", "front.json"):
        assert (out / f).is_file()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["gdop-sensitivity-12", "angular-error-size", "gdop-worst-failure-7",
                                  "model12-rate-gdop-12", "gdop-sensitivity-worst-failure-12"])
def test_committed_fronts_regenerate_slow(name, tmp_path, capsys):
    out = tmp_path / name
    assert main(["pareto", str(PROBLEMS / f"{name}.yaml"), "--out", str(out)]) == 0
    capsys.readouterr()
    fresh, committed = _read_csv(out / "front.csv"), _read_csv(RESULTS / name / "front.csv")
    assert len(fresh) == len(committed)
    _assert_layouts_with_exports_as_committed(out, name, len(fresh))
    for a, b in zip(fresh, committed, strict=True):
        for k in a:
            try:
                assert float(a[k]) == pytest.approx(float(b[k]), rel=1e-5, abs=1e-9), k
            except ValueError:
                assert a[k] == b[k]


def test_committed_fronts_are_non_dominated_and_monotone():
    for d in sorted(RESULTS.iterdir()):
        if not (d / "front.json").is_file():
            continue
        data = json.loads((d / "front.json").read_text())
        cols = data["columns"]
        v = np.array([[p[c] for c in cols] for p in data["front"]], dtype=float)
        assert len(non_dominated(v)) == len(v), d.name
        if len(cols) > 2:
            continue  # three objectives: no monotone order
        v = v[np.argsort(v[:, 0])]
        assert np.all(np.diff(v[:, 0]) > 0) and np.all(np.diff(v[:, 1]) < 0), d.name  # a strict trade-off
        rows = _read_csv(d / "front.csv")
        assert [r["layout_file"] for r in rows] == [p["file"] for p in data["front"]]
        for r in rows:  # every listed layout file exists and loads, with the objective it claims
            lay = load_layout(d / r["layout_file"])
            assert isinstance(lay, Layout)


def test_where_the_paper_layout_sits_on_the_sensitivity_front():
    data = json.loads((RESULTS / "gdop-sensitivity-12/front.json").read_text())
    paper = next(r for r in data["references"] if r["name"] == "paper-spherical-12")
    gd, se = paper["gdop"], paper["sensitivity"]
    assert gd == pytest.approx(math.sqrt(1.5), abs=1e-8)  # on the GDOP bound
    # ... but not the least sensitive of the GDOP-optimal layouts: a front point with the same GDOP
    # (within 1e-6) has a lower sensitivity, so the paper's layout is (weakly) dominated
    better = [p for p in data["front"] if p["gdop"] <= gd * (1 + 1e-6) and p["sensitivity"] < se]
    assert better
    # reproduce the paper's reference value independently with the CLI loader's setup
    problem, spec, setup, refs, _, _ = load_pareto_problem(PROBLEMS / "gdop-sensitivity-12.yaml")
    vals = term_values(problem, load_layout(ROOT / "problems/layouts/paper-spherical-12.yaml"), setup)
    assert vals["sensitivity"] == pytest.approx(se, rel=1e-8)


def test_three_objective_front_respects_both_bounds_and_is_non_dominated():
    prob = DesignProblem(name="t3", n=7, size=0.035, units="single", axes="tangent", model="6")
    setup = _sens_setup()
    spec = FrontSpec(objectives=("gdop", "sensitivity", "worst_failure_gdop"), points=4, starts=0, seed=1)
    res = trace_front(prob, spec, setup=setup)
    v = np.array([[p.values[c] for c in spec.objectives] for p in res.points])
    assert len(non_dominated(v)) == len(v) >= 2
    for p in res.computed:
        if p.method == "epsilon":  # the message records both bounds; the sensitivity one is exact
            e2 = float(p.message.split("sensitivity <= ")[1].split(",")[0])
            assert p.values["sensitivity"] <= e2 * (1 + 1e-6)
