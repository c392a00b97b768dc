"""The committed atlas (results/atlas/): complete, consistent, every layout real, at least as good as the
design-card sweep, and every table and write-up number regenerated from the committed cell cache."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.atlas import run
from layout_opt.atlas.cache import DirectoryStore
from layout_opt.atlas.cell import PROOFS
from layout_opt.atlas.report import comparison_rows, render_readme, table_csv, table_md
from layout_opt.config.atlas import load_atlas
from layout_opt.config.layout_file import load_layout
from layout_opt.model import evaluate_model

ROOT = Path(__file__).resolve().parents[1]
SPEC_FILE = ROOT / "problems" / "atlas" / "atlas.yaml"
OUT = ROOT / "results" / "atlas"
SWEEP = ROOT / "results" / "sweep" / "design-card" / "sweep.json"


@pytest.fixture(scope="module")
def atlas():
    spec = load_atlas(SPEC_FILE)
    return run(spec, store=DirectoryStore(OUT / "cache"), compute=False)


def _rows(path: Path) -> list[dict]:
    return list(csv.DictReader(io.StringIO(path.read_text())))


def test_every_cell_is_committed_with_a_proven_bound_and_a_layout(atlas):
    assert atlas.pending == 0, [(c.family, c.n) for c, r in zip(atlas.spec.cells, atlas.results, strict=True)
                                if r is None]
    for r in atlas.rows():
        assert math.isfinite(r.lb) and r.lb <= r.ub and r.layout is not None, (r.family, r.n)
        assert r.lb >= r.closed_form - 1e-9 * r.closed_form  # never below the closed form it starts from
        assert r.certified == (r.ub - r.lb <= 1e-6 and not r.incumbent.get("degenerate")), (r.family, r.n)
        assert r.proof in PROOFS


def test_every_committed_layout_loads_lies_on_its_mount_and_has_its_value(atlas):
    for cell, r in zip(atlas.spec.cells, atlas.results, strict=True):
        lay = load_layout(OUT / "layouts" / f"{r.family}-n{r.n}.yaml")
        p = cell.problem
        rep = evaluate_model(lay, p.model)
        assert rep.indices.gdop == pytest.approx(r.ub, rel=1e-9, abs=1e-12), (r.family, r.n)
        assert lay.n == p.n and abs(lay.size - p.size) < 1e-15
        assert np.max(p.mounting.residual(lay.positions)) <= 1e-9 * p.size, (r.family, r.n)
        if p.model in ("9", "11"):
            assert rep.valid, (r.family, r.n, rep.reason)


def test_the_atlas_is_at_least_as_good_as_the_design_card_sweep(atlas):
    ref, mapping, column = atlas.spec.comparison
    rows = comparison_rows(atlas, list(ref), mapping, column=column)
    assert len(rows) == len(json.loads(SWEEP.read_text())["rows"]) == 49
    worse = [(r["family"], r["n"], r["difference"]) for r in rows if not r["difference"] <= 1e-9]
    assert not worse
    m9 = {r.n: r for r in atlas.rows() if r.family == "model9-valid"}
    assert m9[10].ub <= 1.348195  # the sweep write-up's exploratory value


def test_tables_and_write_up_regenerate_from_the_committed_cache(atlas):
    committed = _rows(OUT / "table.csv")
    fresh = list(csv.DictReader(io.StringIO(table_csv(atlas.results))))
    assert [{k: v for k, v in r.items() if k != "time_s"} for r in committed] == \
        [{k: v for k, v in r.items() if k != "time_s"} for r in fresh]
    assert (OUT / "table.md").read_text() == table_md(atlas)
    ref, mapping, column = atlas.spec.comparison
    readme = render_readme(atlas.spec.readme_template, atlas,
                           comparison=comparison_rows(atlas, list(ref), mapping, column=column))
    assert (OUT / "README.md").read_text() == readme
    for fam in {c.family for c in atlas.spec.cells}:
        assert (OUT / "figures" / f"{fam}.png").stat().st_size > 10_000


def test_the_write_ups_statements_hold_in_the_data(atlas):
    """What README.template.md says in words (the numbers are placeholders; these are its claims)."""
    cells = {(r.family, r.n): r for r in atlas.rows()}

    def fam(label):
        return {n: r for (f, n), r in cells.items() if f == label}

    for a, b in (("triad-aligned-m6", "triad-free-m6"), ("triad-aligned-m12", "triad-free-m12")):
        assert fam(a).keys() == fam(b).keys()
        for n, r in fam(a).items():  # a triad's orientation does not matter
            assert abs(r.ub - fam(b)[n].ub) < 1e-9 and r.certified == fam(b)[n].certified
    for r in fam("model9-valid").values():  # certified exactly where model 9 reaches the sphere's bound
        assert r.certified == (r.ub - r.closed_form <= 1e-6)
    assert all(r.certified for n, r in fam("sphere-tangent-m11").items() if n >= 12)
    d11 = fam("dual-tangent-m11")
    assert [n for n, r in d11.items() if not r.certified] == [12, 14, 18]
    d6 = fam("dual-tangent-m6")
    assert [n for n, r in d6.items() if not r.certified] == [10] and d6[6].proof == "2-design argument"
    d9 = fam("dual-tangent-m9")
    assert all(r.certified for r in d9.values())
    assert [n for n, r in d9.items() if r.ub - r.closed_form <= 1e-9] == [12, 24]
    for n, r in fam("cube-free-m6").items():  # at equal bounding radius the cube never beats the sphere
        assert r.gdop_normalised >= fam("sphere-free-m6")[n].ub - 1e-9
        if r.certified:  # ... and its certified optima sit at the corners
            assert abs(r.gdop_normalised - math.sqrt(18 / n)) < 1e-6
            pos = np.abs(np.array(load_layout(OUT / "layouts" / f"cube-free-m6-n{n}.yaml").positions)) / 0.035
            assert np.max(np.abs(pos - 1)) < 1e-6
    assert [n for n, r in fam("model9-valid").items() if not r.certified] == [10, 11, 13, 14]
    assert [n for n, r in fam("sphere-free-m6").items() if not r.certified] == [7]
    assert [n for n, r in fam("sphere-tangent-m11").items() if not r.certified] == [11]
    assert d11[14].incumbent["degenerate"]
    strict = sorted((r.family, r.n) for r in atlas.rows() if r.strict)
    assert strict == [("dual-tangent-m6", 10), ("triad-aligned-m12", 15),
                      ("triad-aligned-m6", 15), ("triad-free-m12", 15), ("triad-free-m6", 15)]
    for label in ("cylinder-aspect1-m6", "cylinder-aspect2-m6"):
        for r in fam(label).values():  # their proven bound is above the closed form everywhere
            assert r.lb > r.closed_form * 1.001 and r.proof == "relaxation dual"
    for label in ("board-free-m6", "board-triad-m6", "stack-free-m6", "stack-triad-m6"):
        for r in fam(label).values():  # the closed form is the board's own bound; the open cells lie above it
            assert r.proof in ("relaxation dual", "closed form") and r.lb >= r.closed_form
            assert r.certified or r.proof == "closed form" or r.lb > r.closed_form * (1 + 1e-4), (label, r.n)


#: committed cells recomputed by the slow test: one per kind of proof, the model-9 N = 10 cell of the issue
RECOMPUTED = (("dual-tangent-m9", 10), ("dual-tangent-m6", 6), ("sphere-free-m6", 7), ("board-free-m6", 7),
              ("cylinder-aspect2-m6", 9), ("model9-valid", 10))


@pytest.mark.slow
def test_committed_cells_equal_a_recomputation_on_this_code(atlas):
    """A few committed cells computed again from the atlas file (no cache): every field but the time agrees."""
    from layout_opt.atlas import run_cell

    cells = {(c.family, c.n): c for c in atlas.spec.cells}
    committed = {(r.family, r.n): r for r in atlas.rows()}
    proofs = set()
    for key in RECOMPUTED:
        fresh = run_cell(cells[key]).to_dict()
        old = committed[key].to_dict()
        fresh.pop("time_s"), old.pop("time_s")
        assert fresh == old, key
        proofs.add(fresh["proof"])
    assert len(proofs) >= 4  # the recomputed cells cover most kinds of proof
