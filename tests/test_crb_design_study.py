"""results/crb/study is what the code produces: the committed table from the committed layouts (fast, two rows),
the design card's blindness (fast subset), the figures, the CLI's input errors, and a slow regeneration of the
omega0 = 1 row by optimisation."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.crb.blind import blind_check
from layout_opt.crb.worst import CRBTermSpec, worst_case_expression
from layout_opt.studies import crb as study

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "results" / "crb" / "study"
CARD = ROOT / "results" / "sweep" / "design-card" / "layouts"


def _table() -> dict[float, dict[str, float]]:
    with open(OUT / "table.csv", newline="") as fh:
        return {float(r["omega0"]): {k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)}


def _study() -> dict:
    return json.loads((OUT / "study.json").read_text())


def _close(a: float, b: float, rel: float = 1e-8) -> bool:
    return (math.isinf(a) and math.isinf(b)) or a == pytest.approx(b, rel=rel, abs=1e-14)


def test_committed_table_columns_and_settings():
    table, data = _table(), _study()
    assert list(table) == list(study.OMEGAS) == data["settings"]["omegas"]
    with open(OUT / "table.csv") as fh:
        assert tuple(fh.readline().strip().split(",")) == study.TABLE_COLUMNS
    s = data["settings"]
    assert (s["n"], s["size"], s["sigma"], s["starts"]) == (12, 0.035, 0.01, 8)
    for r in data["rows"]:
        assert r["optimum"]["run"]["converged"] and r["gdop_family_best"]["run"]["converged"]
        assert r["optimum"]["run"]["relative_gap"] <= s["tol"]
        # the best GDOP-optimal layout is feasible for the unconstrained problem: never better than its optimum
        assert r["optimum"]["crb_worst"] <= r["gdop_family_best"]["crb_worst"] * (1 + s["tol"])
        assert r["lower_bound"]["crb_worst"] <= r["optimum"]["crb_worst"]
        assert r["gdop_family_best"]["gdop_excess"] <= s["family_eps"] * (1 + 1e-6)
        assert r["paper"]["crb_worst"] is None  # inf in JSON: the paper's layout is blind
    last = data["rows"][-1]  # at omega0 = 5 the closed-form bound is nearly attained
    assert last["optimum"]["crb_worst"] <= 1.005 * last["lower_bound"]["crb_worst"]


def test_every_committed_worst_case_is_the_true_worst_case_of_its_committed_layout():
    from layout_opt.crb.worst import true_worst_case

    table = _table()
    for r in _study()["rows"]:
        spec = CRBTermSpec(omega=r["omega0"], sigma=0.01)
        for key, col in (("optimum", "optimum_crb_worst"), ("gdop_family_best", "family_crb_worst")):
            lay = load_layout(OUT / "layouts" / f"{r[key]['layout']}.yaml")
            assert _close(true_worst_case(lay, spec=spec).value, table[r["omega0"]][col]), (r["omega0"], key)


@pytest.mark.parametrize("omega0", [study.OMEGAS[0], pytest.param(study.OMEGAS[-1], marks=pytest.mark.slow)])
def test_committed_rows_are_what_the_code_computes_from_the_committed_layouts(omega0):
    row = _table()[omega0]
    data = next(r for r in _study()["rows"] if r["omega0"] == omega0)
    lays = {k: load_layout(OUT / "layouts" / f"{data[k]['layout']}.yaml") for k in ("optimum", "gdop_family_best")}
    refs = {k: load_layout(ROOT / p) for k, p in study.REFERENCES.items()}
    ev = {k: study.evaluate_layout(v, omega0) for k, v in {**lays, **refs}.items()}
    data_ev = {**data, **ev}
    fresh = study.table_rows({"rows": [{**data_ev, "omega0": omega0,
                                        "optimum": {**ev["optimum"], "run": data["optimum"]["run"]},
                                        "gdop_family_best": {**ev["gdop_family_best"],
                                                             "run": data["gdop_family_best"]["run"]}}]})[0]
    for col in study.TABLE_COLUMNS:
        assert _close(fresh[col], row[col]), (col, fresh[col], row[col])
    # the smoothed value is the surrogate over the final direction set the run recorded
    spec = CRBTermSpec.from_dict(data["optimum"]["run"]["final_crb"])
    lay = lays["optimum"]
    s, _, _ = worst_case_expression(lay.positions, lay.axes, size=lay.size, term="crb_worst", spec=spec)
    assert _close(float(s), row["optimum_smoothed"], rel=1e-8)
    assert (row["optimum_crb_worst"] - row["optimum_smoothed"]) / row["optimum_crb_worst"] == pytest.approx(
        row["optimum_gap"], rel=1e-6)


def test_committed_blindness_of_the_design_card_subset():
    rows = {r["layout"]: r for r in _study()["blind"]}
    assert len(rows) == len(list(CARD.glob("*.yaml")))
    for name in ("design-card-sphere-free-n9", "design-card-sphere-free-n10", "design-card-sphere-free-n12",
                 "design-card-model9-valid-n12", "design-card-cube-n11"):
        b = blind_check(load_layout(CARD / f"{name}.yaml"))
        assert (b.blind, b.exact) == (rows[name]["blind"], rows[name]["exact"])
        assert _close(b.min_ratio, rows[name]["min_singular_ratio"], rel=1e-6) or max(b.min_ratio, rows[name][
            "min_singular_ratio"]) < 1e-10  # round-off level at an exact zero
    # N <= 10: always exactly blind (README); model-9 layouts: blind on the coordinate planes
    assert all(r["exact"] for r in rows.values() if r["n"] <= 10 or r["family"] == "model9-valid")
    rb = {r["n"]: r for r in _study()["random_blind"]}
    assert rb[9]["exact"] == rb[9]["layouts"] and rb[10]["exact"] == rb[10]["layouts"]


@pytest.mark.slow
def test_committed_blindness_of_every_design_card_layout():
    """Which N = 9..18 design-card layouts are blind to some rotation: every committed row recomputed (~10 s)."""
    rows = {r["layout"]: r for r in _study()["blind"]}
    paths = sorted(CARD.glob("*.yaml"))
    assert {p.stem for p in paths} == set(rows) and {r["n"] for r in rows.values()} == set(range(9, 19))
    for path in paths:
        b, r = blind_check(load_layout(path)), rows[path.stem]
        assert (b.blind, b.exact) == (r["blind"], r["exact"]), path.stem
        assert _close(b.min_ratio, r["min_singular_ratio"], rel=1e-6) or max(b.min_ratio, r["min_singular_ratio"]) \
            < 1e-10, path.stem


def test_figures_from_committed_data_and_fresh_maps(tmp_path):
    from layout_opt.plots import save_figure
    from layout_opt.plots.crb import crb_vs_omega_figure, omega_index_maps_figure

    data = _study()
    for r in data["rows"]:  # JSON null = inf
        r["paper"]["crb_worst"] = math.inf
    p1 = save_figure(crb_vs_omega_figure(data), tmp_path / "a.png")
    maps = {k: study.omega_index_map(load_layout(ROOT / v), n_lon=36, n_lat=18)
            for k, v in study.REFERENCES.items() if k != "gdop_card"}
    pm = maps["paper"]
    assert len(pm["blind_directions"]) and pm["omega_index"].max() > 1e4 * pm["omega_index"].min()
    assert np.ptp(maps["triads"]["omega_index"]) < 1e-6  # isotropic triads: 27/(8K) in every direction
    assert maps["triads"]["omega_index"][0, 0] == pytest.approx(27 / 32, rel=1e-5)
    p2 = save_figure(omega_index_maps_figure(maps), tmp_path / "b.png")
    assert p1.stat().st_size > 10_000 and p2.stat().st_size > 10_000


@pytest.mark.parametrize(("args", "message"), [
    (["--omegas", "2", "1"], "--omegas: expected increasing positive rates [rad/s], got [2.0, 1.0]"),
    (["--starts", "0"], "--starts: expected an integer >= 1, got 0"),
    (["--tol", "-1"], "--tol: expected a positive number, got -1.0"),
])
def test_crb_study_cli_input_errors(capsys, args, message):
    assert main(["crb-study", *args, "--out", "/nonexistent/never-written"]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.slow
def test_regenerated_first_row_matches_the_committed_one():
    """Optimise again (omega0 = 1: optimum and best GDOP-optimal layout): the committed row is reproduced."""
    s = _study()["settings"]
    data = study.run(omegas=(study.OMEGAS[0],), starts=s["starts"], family_starts=s["family_starts"], seed=s["seed"],
                     tol=s["tol"], bisect_steps=0, blind=False, maps=False)
    fresh = study.table_rows(data)[0]
    row = _table()[study.OMEGAS[0]]
    for col in study.TABLE_COLUMNS:
        assert _close(fresh[col], row[col], rel=1e-6), (col, fresh[col], row[col])
