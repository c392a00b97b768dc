"""Sweeps: spec validation, determinism across workers and executors, tables and figure, the design card."""

from __future__ import annotations

import concurrent.futures as cf
import csv
import io
import json
from pathlib import Path

import pytest
import yaml

from layout_opt.cli.main import main
from layout_opt.errors import InputError
from layout_opt.sweep import COLUMNS, load_sweep, run_sweep, sweep_from_mapping, table_csv, table_md

ROOT = Path(__file__).resolve().parents[1]
SMALL = {
    "name": "small",
    "description": "two tiny families",
    "base": {"name": "b", "n": 6, "size": 0.02, "units": "single", "axes": "free", "model": "6"},
    "solver": {"name": "ipopt", "starts": 2, "seed": 1},
    "families": [
        {"label": "free", "n": [6, 9]},
        {"label": "dual", "set": {"units": "dual", "axes": "tangent"}, "n": [6, 8]},
    ],
}


def _key(rows):
    return [(r.name, r.n, round(r.gdop, 12), r.certified, r.reached_best, r.reached_bound) for r in rows]


def test_sweep_is_deterministic_across_workers_and_executors():
    spec = sweep_from_mapping(SMALL)
    assert [t.problem.name for t in spec.tasks] == ["small-free-n6", "small-free-n9", "small-dual-n6", "small-dual-n8"]
    inline = run_sweep(spec, workers=1)
    pooled = run_sweep(spec, workers=2)
    with cf.ThreadPoolExecutor(max_workers=2) as ex:
        threaded = run_sweep(spec, executor=ex)
    assert _key(inline.rows) == _key(pooled.rows) == _key(threaded.rows)
    assert threaded.executor == "ThreadPoolExecutor" and pooled.executor.startswith("process pool")
    for r in inline.rows:  # sphere, single/dual: the bound sqrt(18/N) is reached and certified ...
        if r.name != "small-dual-n6":
            assert r.certified and abs(r.gdop - (18 / r.n) ** 0.5) < 1e-6 and r.reached_bound == r.starts == 2
        else:  # ... except by 3 dual units: B = 0 needs sum r^ = 0 (coplanar points), A = 2 I needs them not coplanar
            assert not r.certified and r.gap > 0.09 and r.reached_best == 2


def test_tables_and_cli(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert "4 problems" in capsys.readouterr().out
    rows = list(csv.DictReader(io.StringIO((out / "table.csv").read_text())))
    assert list(rows[0]) == list(COLUMNS) and len(rows) == 4
    assert [r["n"] for r in rows] == ["6", "9", "6", "8"]
    assert [r["certified"] for r in rows] == ["true", "true", "false", "true"]
    md = (out / "table.md").read_text()
    assert md.count("| free |") == 2 and md.count("| dual |") == 2
    assert (out / "gdop_vs_n.png").stat().st_size > 10_000
    data = json.loads((out / "sweep.json").read_text())
    assert len(data["rows"]) == 4 and (out / "layouts" / "small-dual-n8.yaml").is_file()
    assert main(["evaluate", str(out / "layouts" / "small-dual-n8.yaml")]) == 0


def test_table_functions_roundtrip():
    res = run_sweep(sweep_from_mapping({**SMALL, "families": [SMALL["families"][0]]}), workers=1)
    assert table_csv(res).count("\n") == 3
    assert "certified" in table_md(res, timings=False) and "time [s]" not in table_md(res, timings=False)


def test_bad_sweep_input_is_one_line(tmp_path):
    bad = {**SMALL, "families": [{"label": "x", "set": {"units": "dual"}, "n": [7]}]}
    with pytest.raises(InputError) as exc:
        sweep_from_mapping(bad, file="s.yaml")
    assert str(exc.value) == ("s.yaml: families[0]: family 'x', n = 7: n: n = 7 is not a multiple of the unit "
                              "size 2 (units: dual)")
    with pytest.raises(InputError, match="^s.yaml: families: "):
        sweep_from_mapping({**SMALL, "families": []}, file="s.yaml")
    with pytest.raises(InputError, match="^s.yaml: colour: unknown key"):
        sweep_from_mapping({**SMALL, "colour": 1}, file="s.yaml")
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({**SMALL, "base": "missing.yaml"}))
    with pytest.raises(InputError, match="missing.yaml: no such file"):
        load_sweep(path)


def test_design_card_loads():
    spec = load_sweep(ROOT / "problems" / "sweeps" / "design-card.yaml")
    fams = {}
    for t in spec.tasks:
        fams.setdefault(t.family, []).append(t.problem.n)
    assert fams == {"sphere-free": list(range(9, 19)), "sphere-tangent": list(range(9, 19)),
                    "sphere-dual": [10, 12, 14, 16, 18], "triaxial": [9, 12, 15, 18], "cube": list(range(9, 19)),
                    "model9-valid": list(range(9, 19))}
    assert len({t.problem.name for t in spec.tasks}) == len(spec.tasks)
    m9 = [t.problem for t in spec.tasks if t.family == "model9-valid"]
    assert all(p.model == "9" and p.units == "single" for p in m9)


@pytest.mark.slow
def test_committed_design_card_sweep_is_what_the_command_writes(tmp_path):
    """Regenerate the committed sweep (about 2 minutes on 2 cores) and compare everything but the timings."""
    out = tmp_path / "dc"
    assert main(["sweep", str(ROOT / "problems" / "sweeps" / "design-card.yaml"), "--out", str(out), "--quiet",
                 "--workers", "2"]) == 0
    committed = ROOT / "results" / "sweep" / "design-card"

    def strip(path):
        rows = list(csv.DictReader(io.StringIO(path.read_text())))
        for r in rows:
            r.pop("time_s")
        return rows

    assert strip(out / "table.csv") == strip(committed / "table.csv")
    # every layout with its exports beside it (layout_opt.cli.export.exports_beside), as committed
    names = sorted(p.name for p in (out / "layouts").iterdir())
    assert names == sorted(p.name for p in (committed / "layouts").iterdir())
    from layout_opt.tools.refresh_exports import stale

    assert stale(out) == []


def test_no_five_point_spherical_2_design_numerically():
    """The README's proven-gap argument for 5 dual units / 5 aligned triads needs: no 5 unit vectors with
    sum r^ = 0 and sum r^ r^T = (5/3) I (no 5-point spherical 2-design; Mimura 1990). Numerical support:
    least squares from 40 seeded starts never gets the residual near 0 (while 4 and 6 points reach 0)."""
    import numpy as np
    from scipy.optimize import least_squares

    def resid(x, m):
        p = x.reshape(m, 3)
        p = p / np.linalg.norm(p, axis=1, keepdims=True)
        s = p.T @ p - (m / 3) * np.eye(3)
        return np.concatenate([p.sum(axis=0), s[np.triu_indices(3)]])

    rng = np.random.default_rng(0)
    best = {m: min(np.linalg.norm(least_squares(resid, rng.normal(size=3 * m), args=(m,)).fun)
                   for _ in range(40)) for m in (4, 5, 6)}
    assert best[4] < 1e-8 and best[6] < 1e-8
    assert best[5] > 0.1
