"""The convex relaxation as a certificate (what it does and does not certify) and as a start source."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.relax import selection_trace
from layout_opt.verify import relaxation_cases, relaxation_certificate

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "results/verify/relaxation.json"


def _case(label):
    return next(c for c in relaxation_cases() if c["label"] == label)


def _cert(case):
    return relaxation_certificate(case["candidates"], case["n_units"], model=case["model"],
                                  closed_form=case["closed_form"], closed_form_note=case["note"], label=case["label"])


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_board_certificate_is_exact_by_brute_force():
    """Triads on a planar board: the relaxation bound beats the closed form, and enumerating all
    C(49, 4) selections confirms it is a lower bound attained by the polished selection."""
    case = _case("board-triads-12")
    c = _cert(case)
    assert c.relaxation_tighter and c.bound_gdop > case["closed_form"] + 1e-3
    rows = case["candidates"].rows("6")
    infos = np.einsum("cki,ckj->cij", rows, rows)
    combos = np.array(list(itertools.combinations(range(case["candidates"].m), 4)))
    m = infos[combos].sum(axis=1)
    det = np.linalg.det(m)
    ok = det > 1e-9
    tr = np.full(len(combos), np.inf)
    tr[ok] = np.trace(np.linalg.inv(m[ok]), axis1=1, axis2=2)
    best = math.sqrt(tr.min())
    assert best >= c.bound_gdop - 1e-6  # the relaxation is a lower bound over every selection
    assert c.selection_gdop == pytest.approx(best, abs=1e-9)  # and the polished selection is optimal
    assert math.sqrt(selection_trace(rows, list(combos[np.argmin(tr)]))) == pytest.approx(best, abs=1e-12)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_model9_relaxation_loose_at_n10_tight_at_n12():
    c10 = _cert(_case("model9-dual-10"))
    c12 = _cert(_case("model9-dual-12"))
    # N = 12: bound, selection and closed form coincide (the paper's face-centre layout)
    assert c12.bound_gdop == pytest.approx(math.sqrt(1.5), abs=1e-6)
    assert c12.selection_gdop == pytest.approx(math.sqrt(1.5), abs=1e-9)
    # N = 10: fractional weights reach the closed form, selections cannot: a gap, no certificate
    assert c10.bound_gdop == pytest.approx(math.sqrt(1.8), abs=1e-6)
    assert c10.gap > 0.2 and not c10.relaxation_tighter


def test_committed_relaxation_result_is_consistent_and_regenerates_its_certificates():
    import warnings

    data = json.loads(COMMITTED.read_text())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fresh = {c.label: c for c in (_cert(case) for case in relaxation_cases())}
    for c in data["certificates"]:
        f = fresh[c["label"]]
        assert c["selection_gdop"] == pytest.approx(f.selection_gdop, rel=1e-7)
        if c["relaxation_bound_gdop"] is not None:
            assert c["relaxation_bound_gdop"] == pytest.approx(f.bound_gdop, rel=1e-6)
        assert c["relaxation_tighter"] == f.relaxation_tighter
        # a relaxation bound never exceeds what a selection from the same candidates reaches
        assert c["relaxation_bound_gdop"] <= c["selection_gdop"] + 1e-6
        if "exact_optimum_gdop" in c:  # model 9: the exact enumeration is >= the relaxation bound
            assert c["exact_optimum_gdop"] >= c["relaxation_bound_gdop"] - 1e-6
    s = data["starts"]
    for key in ("random", "relaxation"):
        vals = np.array([np.inf if v is None else v for v in s[key]["values"]])
        assert s[key]["successes"] == int(np.sum(vals - s["best"] <= s["tol"]))
        assert len(vals) == s["starts"]
    assert s["best"] == pytest.approx(min(min(v for v in s[k]["values"] if v is not None)
                                          for k in ("random", "relaxation")))
    # the committed finding: relaxation-seeded starts succeed more often than random ones
    assert s["relaxation"]["successes"] > s["random"]["successes"]
    assert s["best"] > s["closed_form"]  # N = 11, model 11: the closed form is not attained


@pytest.mark.slow
def test_committed_relaxation_result_regenerates(tmp_path, capsys):
    from layout_opt.cli.main import main

    assert main(["verify", "--relaxation", str(tmp_path)]) == 0
    capsys.readouterr()
    a = json.loads((tmp_path / "relaxation.json").read_text())
    b = json.loads(COMMITTED.read_text())
    assert a["starts"]["random"]["successes"] == b["starts"]["random"]["successes"]
    assert a["starts"]["relaxation"]["successes"] == b["starts"]["relaxation"]["successes"]
    assert np.allclose([v or np.inf for v in a["starts"]["random"]["values"]],
                       [v or np.inf for v in b["starts"]["random"]["values"]], rtol=1e-6)
