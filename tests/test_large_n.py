"""Real-array scale on the command line: the linear-cost path (LBFGS on the mapped build) takes N past the
general limit, everything else is still refused up front with one line (issues 13 item 10 and 14)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.common import MAX_DESIGN_N, MAX_DESIGN_N_LINEAR, check_design_size
from layout_opt.config.problem import problem_from_mapping
from layout_opt.errors import InputError

BASE = {"name": "big", "size": 0.035, "mount": "sphere", "units": "triaxial", "axes": "free", "model": "6",
        "objective": "gdop"}


def _problem(**kw):
    return problem_from_mapping({**BASE, **kw})[0]


def test_the_linear_cost_path_is_the_sphere_without_constraint_rows_under_a_first_order_solver():
    p = _problem(n=300)
    assert p.scales_linearly("auto") and p.scales_linearly("nlopt:LD_LBFGS")
    assert not p.scales_linearly("ipopt")  # exact Hessian: not linear
    assert not _problem(n=300, min_separation=0.002).scales_linearly("auto")  # N^2/2 pair rows
    assert not _problem(n=300, mount="cube").scales_linearly("auto")  # no mapped build off the sphere
    assert not _problem(n=300, objective="sensitivity", sensitivity={
        "position_error": 1e-4, "axis_error": 1e-3}).scales_linearly("auto")  # extras: not mapped


def test_the_size_check_has_two_limits_and_can_fail():
    check_design_size(MAX_DESIGN_N_LINEAR, command="optimize", linear=True)
    with pytest.raises(InputError, match=f"at most N = {MAX_DESIGN_N_LINEAR} on its linear-cost path"):
        check_design_size(MAX_DESIGN_N_LINEAR + 1, command="optimize", linear=True)
    with pytest.raises(InputError, match=f"at most N = {MAX_DESIGN_N} .*linear-cost path up to"):
        check_design_size(MAX_DESIGN_N + 1, command="optimize")


def test_optimize_past_the_general_limit_on_the_linear_path_certifies(tmp_path, capsys):
    f = tmp_path / "big.yaml"
    f.write_text("name: big-sphere\nn: 300\nsize: 0.035\nmount: sphere\nunits: triaxial\naxes: free\n"
                 "model: '6'\nobjective: gdop\nsolver: {starts: 2, seed: 0}\n")
    assert main(["optimize", str(f), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    res = json.loads((tmp_path / "o" / "result.json").read_text())
    assert res["solver"]["name"] == "nlopt:LD_LBFGS" and res["certified"] is True
    # the layout figure of a crowded array: labels omitted, said on the panel, no crash
    assert (tmp_path / "o" / "layout.png").stat().st_size > 0
    # the same file with min_separation leaves the linear path: refused up front, nothing written
    g = tmp_path / "sep.yaml"
    g.write_text(f.read_text().replace("objective: gdop", "objective: gdop\nmin_separation: 0.001"))
    capsys.readouterr()
    assert main(["optimize", str(g), "--out", str(tmp_path / "p"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"at most N = {MAX_DESIGN_N}" in err
    assert not (tmp_path / "p").exists()


def test_label_placement_never_fails_when_the_panel_is_full():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from layout_opt.plots.labels import place_labels

    # 100 labels at one point of a 1.5-inch panel: every ring, inside and outside the axes, is taken (the
    # placer before its last resort raised TypeError here, as it did on the N = 2001 layout figure)
    fig, ax = plt.subplots(figsize=(1.5, 1.5))
    pts = np.zeros((100, 2))
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    arts = place_labels(ax, pts, [f"A{k}-A{k + 2}" for k in range(100)], fontsize=7)
    assert len(arts) == 100
    plt.close(fig)
