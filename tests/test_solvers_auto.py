"""Contract of the default solver ``auto`` (issue 14 item 1) and the board example under it (issue 12).

The rule (``layout_opt.optimize.solvers.auto_choice``): no constraint rows -> nlopt:LD_LBFGS; constraint rows
-> ipopt with the exact Hessian; constraint rows and more than AUTO_LARGE_PARAMS chart coordinates -> ipopt
with the limited-memory Hessian. The choice is recorded (result.json: solver.requested / name / reason) and
printed; an explicitly named solver is used unchanged; options given without a name are IPOPT's (as before
auto), so auto then picks ipopt.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.problem import problem_from_mapping
from layout_opt.optimize import optimize, resolve_solver
from layout_opt.optimize import solvers as solvers_mod
from layout_opt.optimize.serialize import result_dict
from layout_opt.optimize.solvers import AUTO_LARGE_PARAMS, auto_choice, check_options, get_solver
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parent.parent
BOARD = ROOT / "problems" / "board-single-10.yaml"
FREE = DesignProblem(name="free-6", n=6, size=0.02, units="single", axes="tangent", model="6")
CAPPED = DesignProblem(name="capped-6", n=6, size=0.02, units="single", axes="tangent", model="6",
                       constraints=(("w_gdop", 1.5),))


# -- the rule --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("rows", "params", "bounded", "name", "options", "reason"), [
    (0, 12, False, "nlopt:LD_LBFGS", {}, "unconstrained chart"),
    (0, 12, True, "nlopt:LD_LBFGS", {}, "bound-only chart"),
    (0, 10 * AUTO_LARGE_PARAMS, True, "nlopt:LD_LBFGS", {}, "bound-only chart"),  # large N without rows: LBFGS
    (3, 12, True, "ipopt", {}, "3 constraint rows: exact Hessian"),
    (3, AUTO_LARGE_PARAMS, True, "ipopt", {}, "exact Hessian"),
    (3, AUTO_LARGE_PARAMS + 1, True, "ipopt", {"hessian": "limited-memory"}, "limited-memory Hessian"),
])
def test_auto_rule_picks_by_rows_and_coordinates(rows, params, bounded, name, options, reason):
    c = auto_choice(n_constraints=rows, n_params=params, bounded=bounded)
    assert (c.name, c.options) == (name, options) and reason in c.reason
    assert c.line == f"solver: auto -> {name} ({c.reason})"
    check_options(c.name, c.options, n_constraints=rows)  # a valid option set of a solver that takes the rows
    with pytest.raises(ValueError, match="counts >= 0"):
        auto_choice(n_constraints=-1, n_params=params)


def test_options_without_a_name_are_ipopts_and_unknown_names_list_auto():
    assert check_options("auto", None) == {} and check_options("auto", {"max_iter": 10}) == {"max_iter": 10}
    with pytest.raises(ValueError, match="unknown option 'maxeval' for solver ipopt"):
        check_options("auto", {"maxeval": 10})
    c = auto_choice(n_constraints=0, n_params=12, options={"hessian": "limited-memory"})
    assert (c.name, c.options) == ("ipopt", {"hessian": "limited-memory"}) and "IPOPT's" in c.reason
    c = auto_choice(n_constraints=2, n_params=AUTO_LARGE_PARAMS + 1, options={"max_iter": 7})
    assert (c.name, c.options) == ("ipopt", {"hessian": "limited-memory", "max_iter": 7})
    with pytest.raises(ValueError, match=r"unknown solver 'lbfgs' \(available: auto, ipopt"):
        get_solver("lbfgs")


# -- optimize(): applied once per problem, recorded ------------------------------------------------------
def test_default_is_auto_and_records_lbfgs_for_a_bound_only_problem():
    res = optimize(FREE, starts=2, seed=0)
    assert res.solver == "nlopt:LD_LBFGS" and res.solver_requested == "auto"
    assert res.solver_reason == "bound-only chart"
    assert res.options == get_solver("nlopt:LD_LBFGS").defaults
    d = result_dict(res)["solver"]
    assert (d["requested"], d["name"], d["reason"]) == ("auto", "nlopt:LD_LBFGS", "bound-only chart")
    assert res.certified and all(s.status in ("converged", "converged_inaccurate") for s in res.starts)


def test_auto_records_ipopt_for_a_constrained_problem_and_limited_memory_at_large_size(monkeypatch):
    res = optimize(CAPPED, starts=1, seed=0)
    assert (res.solver, res.solver_requested) == ("ipopt", "auto") and res.options["hessian"] == "exact"
    assert "1 constraint rows" in res.solver_reason and math.isfinite(res.best.objective)
    n_params = CAPPED.subproblems()[0].param.n_params
    monkeypatch.setattr(solvers_mod, "AUTO_LARGE_PARAMS", n_params - 1)  # this problem counts as large now
    big = optimize(CAPPED, starts=1, seed=0)
    assert big.solver == "ipopt" and big.options["hessian"] == "limited-memory"
    assert "limited-memory Hessian" in big.solver_reason
    assert result_dict(big)["solver"]["options"]["hessian"] == "limited-memory"


def test_a_named_solver_is_used_unchanged():
    res = optimize(FREE, solver="ipopt", starts=1, seed=0)
    assert (res.solver, res.solver_requested, res.solver_reason) == ("ipopt", "ipopt", "")
    assert result_dict(res)["solver"]["requested"] == "ipopt"
    assert resolve_solver(FREE, "nlopt:LD_SLSQP") is None and resolve_solver(FREE).name == "nlopt:LD_LBFGS"
    res = optimize(FREE, options={"max_iter": 50}, starts=1)  # options without a name: IPOPT's
    assert (res.solver, res.solver_requested, res.options["max_iter"]) == ("ipopt", "auto", 50)


def test_get_solver_auto_chooses_per_compiled_problem():
    for prob, name in ((FREE, "nlopt:LD_LBFGS"), (CAPPED, "ipopt")):
        piece = prob.subproblems()[0]
        lb, ub = piece.param.bounds()
        x0 = piece.param.random(np.random.default_rng(3))
        res = get_solver("auto").solve(prob.compile(piece), x0, lb, ub, options=check_options("auto", None))
        assert res.message.startswith(f"auto -> {name}: ") and res.status in ("converged", "converged_inaccurate")


def test_problem_file_without_a_solver_name_means_auto():
    base = {"name": "f", "n": 6, "size": 0.02, "units": "single", "axes": "tangent", "model": "6"}
    _, spec = problem_from_mapping(base)
    assert spec.name == "auto"
    _, spec = problem_from_mapping({**base, "solver": {"name": "ipopt"}})
    assert spec.name == "ipopt"


def test_cli_prints_the_choice_and_honours_solver(tmp_path, capsys):
    src = tmp_path / "p.yaml"
    src.write_text("name: p\nn: 6\nsize: 0.02\nunits: single\naxes: tangent\nmodel: '6'\nsolver: {starts: 2}\n")
    assert main(["optimize", str(src), "--out", str(tmp_path / "a"), "--quiet"]) == 0
    assert "solver: auto -> nlopt:LD_LBFGS (bound-only chart)\n" in capsys.readouterr().out
    d = json.loads((tmp_path / "a" / "result.json").read_text())["solver"]
    assert (d["requested"], d["name"]) == ("auto", "nlopt:LD_LBFGS")
    assert main(["optimize", str(src), "--out", str(tmp_path / "b"), "--quiet", "--solver", "nlopt:LD_SLSQP"]) == 0
    out = capsys.readouterr().out
    assert "solver: auto" not in out and "solver nlopt:LD_SLSQP: 2/2 starts" in out
    d = json.loads((tmp_path / "b" / "result.json").read_text())["solver"]
    assert (d["requested"], d["name"], d["reason"]) == ("nlopt:LD_SLSQP", "nlopt:LD_SLSQP", "")
    src.write_text(src.read_text().replace("{starts: 2}", "{starts: 2, options: {maxeval: 5}}"))
    assert main(["optimize", str(src), "--out", str(tmp_path / "c"), "--quiet"]) == 2
    assert "solver.options: unknown option 'maxeval' for solver ipopt" in capsys.readouterr().err


# -- issue 12's board under the default ------------------------------------------------------------------
def test_board_with_outline_holes_keep_out_and_separation_converges_under_the_default(tmp_path, capsys):
    """The worked board (polygon outline, two circular holes, a rectangular keep-out, min_separation, 10 single
    parts turned in 90-degree steps), its first piece, 2 starts: auto -> ipopt converges, feasible to the rule,
    and verify calls the written layout a stationary minimum."""
    text = BOARD.read_text()
    assert "name: ipopt" not in text and "circle" in text and "rectangle" in text and "polygon" in text
    src = tmp_path / "board.yaml"
    src.write_text(text.replace("max_pieces: 10", "max_pieces: 1"))
    out = tmp_path / "res"
    assert main(["optimize", str(src), "--out", str(out), "--quiet", "--starts", "2"]) == 0
    assert "solver: auto -> ipopt (130 constraint rows: exact Hessian)" in capsys.readouterr().out
    res = json.loads((out / "result.json").read_text())
    assert (res["solver"]["requested"], res["solver"]["name"]) == ("auto", "ipopt")
    assert all(s["status"] == "converged" for s in res["starts"])
    rep = res["mount_facts"]["mount_constraints"]
    assert rep["board"]["violation"] <= 1e-7 * 0.04 and rep["min_separation"]["violation"] <= 1e-7 * 0.04
    assert main(["verify", str(out / "layout.yaml"), "--problem", str(src), "--json"]) == 0
    v = json.loads(capsys.readouterr().out)
    assert v["stationary"] and v["feasible"] and v["certified_global"] == res["certified"]
