"""The optimiser: solver contract over the registry, the paper's problem, determinism, certificates."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.cli.main import main
from layout_opt.compare import compare_layouts
from layout_opt.config.layout_file import load_layout
from layout_opt.geometry import FacePattern, SphereParameterisation, face_patterns, octahedral_group
from layout_opt.model import evaluate_model, lower_bounds, observation_matrix, six_columns
from layout_opt.optimize import SOLVERS, STATUSES, optimize, stationarity
from layout_opt.optimize.multistart import start_seeds
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")


def _paper_problem(model: str, **kw) -> DesignProblem:
    return DesignProblem(name=f"paper-m{model}", n=12, size=0.035, units="dual", axes="tangent", model=model, **kw)


SMALL = DesignProblem(name="small", n=6, size=0.02, units="dual", axes="tangent", model="6")
SMALL_CONSTRAINED = DesignProblem(name="small-c", n=6, size=0.02, units="dual", axes="tangent", model="6",
                                  objective=(("p_gdop", 1.0),), constraints=(("w_gdop", 1.3),))
_GLOBAL_OPTS = {"maxeval": 1500}


def _opts(name):
    return dict(_GLOBAL_OPTS) if name.startswith("nlopt:G") else None


# -- contract: every registered solver --------------------------------------------------------------------
@pytest.mark.parametrize("name", list(SOLVERS))
def test_solver_contract(name):
    res = optimize(SMALL, solver=name, options=_opts(name), starts=2, seed=3)
    again = optimize(SMALL, solver=name, options=_opts(name), starts=2, seed=3)
    bound = lower_bounds(6).gdop
    assert res.solver == name and res.n_starts == 2 and len(res.starts) == 2 and not res.partial
    assert set(res.versions) == {"casadi", "nlopt", "numpy"}
    assert res.options == {**SOLVERS[name].defaults, **(_opts(name) or {})}
    for s, t in zip(res.starts, again.starts, strict=True):
        assert s.status in STATUSES and s.message
        assert math.isfinite(s.objective) and s.objective >= bound - 1e-9
        assert s.time_s >= 0 and s.seed == start_seeds(3, 2)[s.index]
        assert (s.objective, s.theta, s.status) == (t.objective, t.theta, t.status)  # deterministic
        # the reported index is an independent numpy evaluation of the returned layout
        lay = SphereParameterisation(6, 0.02, "dual", "tangent").layout(np.array(s.theta))
        assert evaluate_model(lay, "6").indices.gdop == pytest.approx(s.objective, rel=1e-12)
    assert res.best is not None and res.best_layout.n == 6
    if not name.startswith("nlopt:G"):  # local solvers converge on this small smooth problem
        assert all(s.status == "converged" for s in res.starts)
        assert all(s.grad_norm < 1e-5 for s in res.starts)


@pytest.mark.parametrize("name", [n for n, info in SOLVERS.items() if info.constraints])
def test_solver_contract_with_constraint(name):
    res = optimize(SMALL_CONSTRAINED, solver=name, options=_opts(name), starts=2, seed=4)
    for s in res.starts:
        assert s.status in STATUSES
        if s.status != "infeasible":
            assert s.max_violation <= 1e-8
            assert s.indices["w_gdop"] <= 1.3 + 1e-8
        else:
            assert s.objective == math.inf


def test_unknown_option_and_unsupported_constraint_are_errors():
    with pytest.raises(ValueError, match="unknown option 'maxevals' for solver nlopt:LD_MMA"):
        optimize(SMALL, solver="nlopt:LD_MMA", options={"maxevals": 3}, starts=1)
    with pytest.raises(ValueError, match="does not support inequality constraints"):
        optimize(SMALL_CONSTRAINED, solver="nlopt:LD_LBFGS", starts=1)


# -- the paper's problem ------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["9", "6"])
@pytest.mark.parametrize("solver", ["ipopt", "nlopt:LD_SLSQP"])
def test_paper_problem_reaches_bound_and_is_certified(model, solver):
    res = optimize(_paper_problem(model), solver=solver, starts=20, seed=0)
    target = math.sqrt(1.5)
    hits = sum(abs(s.objective - target) <= 1e-6 for s in res.starts)
    assert hits >= 18, [s.objective for s in res.starts]
    assert res.certified and res.bound == pytest.approx(target, abs=1e-15)
    assert abs(res.best.objective - target) <= 1e-6
    # the numbers come from numpy's evaluation of the best layout
    assert evaluate_model(res.best_layout, model).indices.gdop == pytest.approx(res.best.objective, abs=1e-12)


@pytest.mark.parametrize("model", ["9", "6"])
def test_paper_layout_is_stationary_and_a_perturbed_one_is_not(model):
    problem = _paper_problem(model)
    paper = load_layout(PAPER)
    st_ = stationarity(problem, paper)
    assert st_.grad_norm < 1e-8
    assert st_.objective == pytest.approx(math.sqrt(1.5), abs=1e-12)
    assert st_.hessian_min_eig > -1e-8  # second order: no descent direction either
    rng = np.random.default_rng(0)
    if model == "9":
        # model 9's manifold is the angle torus at the face points; the index does not depend on the
        # angles at all (see test_dual_gram_is_angle_independent), so perturb off the face points: the
        # checker must then refuse the layout (it is infeasible for model 9).
        moved = paper.replace(positions=paper.positions + 1e-3 * rng.standard_normal((12, 3)))
        with pytest.raises(ValueError, match="not at a face point"):
            stationarity(problem, moved)
    else:
        param = problem.sphere_param()
        theta = param.from_layout(paper) + 0.05 * rng.standard_normal(param.n_params)
        st2 = stationarity(problem, param.layout(theta))
        assert st2.grad_norm > 1e-3 and st2.objective > st_.objective


def test_model9_optimum_mounting_points_are_the_face_centres():
    problem = _paper_problem("9")
    pieces = problem.subproblems()
    # 27 orbits of 6-point multisets; 7 leave p'' or w' unobservable for every angle and are dropped
    assert len(face_patterns(6)) == 27 and len(pieces) == 20
    assert pieces[0].label == "faces +x -x +y -y +z -z" and pieces[0].floor == pytest.approx(1.5)
    assert all(p.floor > 1.5 + 0.05 for p in pieces[1:])
    res = optimize(problem, starts=4, seed=1)
    paper = load_layout(PAPER)
    for s in res.starts:
        assert s.piece == "faces +x -x +y -y +z -z" and s.pieces_solved == 1 and s.pieces_pruned == 19
    al = compare_layouts(res.best_layout, paper, positions_only=True)
    assert al.equivalent and al.residual < 1e-9
    assert evaluate_model(res.best_layout, "9").valid


def test_model6_optima_have_isotropic_information():
    """Every model-6 optimum found has M = J^T J = (N/3) I_6 (A = D = 4 I, B = 0), like the paper's."""
    res = optimize(_paper_problem("6"), starts=6, seed=2)
    for s in res.starts:
        lay = SphereParameterisation(12, 0.035, "dual", "tangent").layout(np.array(s.theta))
        j = six_columns(lay)
        assert np.allclose(j.T @ j, 4 * np.eye(6), atol=1e-6)
    j = six_columns(load_layout(PAPER))
    assert np.allclose(j.T @ j, 4 * np.eye(6), atol=1e-12)


# -- determinism and parallelism ----------------------------------------------------------------------------
def test_same_seed_same_result_whatever_the_workers():
    p = _paper_problem("6")
    one = optimize(p, starts=4, seed=5, workers=1)
    two = optimize(p, starts=4, seed=5, workers=2)
    assert [(s.seed, s.objective, s.theta) for s in one.starts] == [(s.seed, s.objective, s.theta) for s in two.starts]
    other = optimize(p, starts=4, seed=6)
    assert [s.seed for s in other.starts] != [s.seed for s in one.starts]
    assert [s.theta for s in other.starts] != [s.theta for s in one.starts]


def test_interrupt_keeps_finished_starts():
    def progress(done, total, res):
        if done == 2:
            raise KeyboardInterrupt

    res = optimize(_paper_problem("6"), starts=5, seed=0, progress=progress)
    assert res.partial and len(res.starts) == 2 and res.best is not None


# -- objectives, constraints, structural cases --------------------------------------------------------------
def test_weighted_objective_reaches_its_bound():
    p = _paper_problem("6", objective=(("gdop", 1.0), ("w_gdop", 0.5)))
    res = optimize(p, starts=3, seed=0)
    assert p.bound() == pytest.approx(1.5 + 0.5 * 0.75)
    assert res.certified and res.best.objective == pytest.approx(p.bound(), abs=1e-7)


def test_unreachable_constraint_is_infeasible_not_a_crash():
    p = _paper_problem("6", constraints=(("w_gdop", 0.8),))  # below the bound 3/sqrt(12) = 0.866
    res = optimize(p, starts=2, seed=0)
    assert all(s.status == "infeasible" and s.objective == math.inf for s in res.starts)
    assert res.best is None and not res.certified and res.gap is None


def test_binding_constraint_is_respected():
    # three dual units: GDOP's optimum has w'GDOP = sqrt(5/3) = 1.291; capping w'GDOP at 1.25 binds
    free = optimize(SMALL, starts=4, seed=0)
    assert free.best.indices["w_gdop"] == pytest.approx(math.sqrt(5 / 3), abs=1e-7)
    capped = DesignProblem(name="eps", n=6, size=0.02, units="dual", axes="tangent", model="6",
                           constraints=(("w_gdop", 1.25),))
    for solver in ("ipopt", "nlopt:LD_SLSQP"):
        res = optimize(capped, solver=solver, starts=4, seed=0)
        assert res.best.indices["w_gdop"] == pytest.approx(1.25, abs=1e-7)  # active
        assert res.best.objective > free.best.objective + 0.1
        assert not res.certified and res.gap > 0.1


def test_model12_with_tangent_axes_is_reported_rank_deficient():
    p = _paper_problem("12")
    res = optimize(p, starts=2, seed=0)
    assert any("rank-deficient by construction" in n for n in res.notes)
    rep = evaluate_model(res.best_layout, "12")
    assert rep.nuisance_rank == 5  # 6 columns, rank 5 everywhere with u.r = 0
    assert rep.indices.gdop == pytest.approx(res.best.objective, rel=1e-12)
    assert evaluate_model(res.best_layout, "11").indices.gdop == pytest.approx(res.best.objective, rel=1e-12)


# -- model 9 structure --------------------------------------------------------------------------------------
def _burnside(m: int) -> int:
    """Orbits of m-multisets of the 6 face points under O_h, by Burnside's lemma (independent count)."""
    from layout_opt.geometry import FACE_POINTS

    total = 0
    for g in octahedral_group():
        perm = [int(np.argmin(np.linalg.norm(FACE_POINTS - g @ p, axis=1))) for p in FACE_POINTS]
        seen, cycles = set(), []
        for i in range(6):
            if i not in seen:
                ln, j = 0, i
                while j not in seen:
                    seen.add(j)
                    j = perm[j]
                    ln += 1
                cycles.append(ln)
        # fixed multisets of size m = coefficient of t^m in prod 1 / (1 - t^l)
        coef = np.zeros(m + 1)
        coef[0] = 1
        for ln in cycles:
            for k in range(ln, m + 1):
                coef[k] += coef[k - ln]
        total += coef[m]
    return int(round(total / 48))


@pytest.mark.parametrize("m", [1, 2, 3, 4, 6])
def test_face_pattern_enumeration_is_complete(m):
    assert len(face_patterns(m)) == _burnside(m)


def test_face_patterns_cover_every_multiset():
    group = octahedral_group()
    reps = set(face_patterns(3))
    from layout_opt.geometry import FACE_POINTS

    for combo in itertools.combinations_with_replacement(range(6), 3):
        pts = FACE_POINTS[list(combo)]
        images = {tuple(sorted(int(np.argmin(np.linalg.norm(FACE_POINTS - g @ p, axis=1))) for p in pts))
                  for g in group}
        assert len(images & reps) == 1


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), model=st.sampled_from(["6", "9", "11", "12"]))
def test_dual_gram_is_angle_independent(seed, model):
    """For dual tangent units the rows (u, v = r^ x u) of a unit are a plane rotation of any other
    choice, and every column of H is linear in the axis: H^T H, hence every index of every model,
    depends on the mounting points only (anywhere on the sphere, not only at face points)."""
    rng = np.random.default_rng(seed)
    param = SphereParameterisation(12, 0.035, "dual", "tangent")
    theta = param.random(rng)
    lay = param.layout(theta)
    h = observation_matrix(lay, model)
    theta2 = theta.copy()
    for k in range(param.n_points):  # new in-plane axis for every unit, same point
        theta2[6 * k + 3: 6 * k + 6] = rng.standard_normal(3)
    h2 = observation_matrix(param.layout(theta2), model)
    assert np.allclose(h.T @ h, h2.T @ h2, atol=1e-12)


def test_branch_and_bound_agrees_with_exhaustive_search():
    """Every pattern's model-9 GDOP (angle-independent), brute force: the minimum is the face centres."""
    vals = {}
    for pts in face_patterns(6):
        pat = FacePattern(points=pts, size=0.035)
        vals[pts] = evaluate_model(pat.layout(pat.random(np.random.default_rng(0))), "9").indices.gdop
    best = min(vals, key=vals.get)
    assert best == (0, 1, 2, 3, 4, 5) and vals[best] == pytest.approx(math.sqrt(1.5), abs=1e-12)
    second = sorted(vals.values())[1]
    assert second > math.sqrt(1.5) + 0.05  # a strict, isolated optimum among the patterns


# -- CLI ------------------------------------------------------------------------------------------------------
def test_cli_writes_results_atomically(tmp_path, capsys):
    out = tmp_path / "res"
    rc = main(["optimize", str(ROOT / "problems" / "paper-sphere-dual-12.yaml"), "--out", str(out), "--starts", "3",
               "--json", "--quiet"])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"best", "bound", "certified", "starts", "problem", "versions", "solver", "partial"}
    assert data["certified"] is True and data["partial"] is False
    assert set(data["best"]) >= {"objective", "indices", "layout"}
    assert set(data["best"]["indices"]) >= {"name", "n", "size", "p_gdop", "w_gdop", "gdop", "models"}
    assert [set(s) >= {"seed", "status", "objective", "time_s"} for s in data["starts"]] == [True] * 3
    ref = data["references"][0]
    assert ref["name"] == "paper-spherical-12" and ref["stationary"] and ref["grad_norm"] < 1e-8
    assert json.loads((out / "result.json").read_text()) == data
    for f in ("layout.yaml", "layout.png", "starts.png"):
        assert (out / f).stat().st_size > 0
    assert main(["evaluate", str(out / "layout.yaml"), "--json"]) == 0
    ev = json.loads(capsys.readouterr().out)
    assert ev["models"]["9"]["gdop"] == pytest.approx(math.sqrt(1.5), abs=1e-9)
    assert ev["models"]["9"]["valid"] is True


def test_cli_interrupt_writes_partial_result(tmp_path, capsys, monkeypatch):
    import layout_opt.cli.optimize as cli

    def boom(self, done, total, res):
        if done == 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(cli._Bar, "__call__", boom)
    out = tmp_path / "res"
    rc = main(["optimize", str(ROOT / "problems" / "paper-sphere-dual-12-model6.yaml"), "--out", str(out),
               "--starts", "6"])
    assert rc == 130
    assert not out.exists()  # the partial result goes beside the (here absent) complete one
    data = json.loads((tmp_path / "res.partial" / "result.json").read_text())
    assert data["partial"] is True and len(data["starts"]) == 2 and data["finished_starts"] == 2
    assert "partial result" in capsys.readouterr().err


def test_budget_exhaustion_is_a_status():
    res = optimize(_paper_problem("6"), solver="ipopt", options={"max_iter": 1}, starts=1, seed=0)
    assert res.starts[0].status == "max_iterations" and "Maximum_Iterations_Exceeded" in res.starts[0].message
    res = optimize(_paper_problem("6"), solver="nlopt:LD_MMA", options={"maxeval": 3}, starts=1, seed=0)
    assert res.starts[0].status == "max_iterations" and "MAXEVAL_REACHED" in res.starts[0].message
    assert not res.certified


def test_creeping_model12_optimum_is_flagged_not_certified():
    """Model 12 with free axes: the bound sqrt(1.5) is approached only as u.r -> 0, where the squared-rate
    columns lose rank; the result must say so rather than report the ill-conditioned point as an optimum."""
    p = DesignProblem(name="m12", n=12, size=0.035, units="single", axes="free", model="12")
    res = optimize(p, solver="ipopt", options={"max_iter": 150}, starts=1, seed=0)
    assert res.degenerate and not res.certified
    assert res.best.nuisance_rcond < 1e-3
    assert any("nearly rank-deficient" in n for n in res.notes)
    # triads are well conditioned under model 12 and reach their own bound sqrt(22.5/12)
    t = optimize(DesignProblem(name="t12", n=12, size=0.035, units="triaxial", axes="free", model="12"),
                 starts=2, seed=0)
    assert not t.degenerate and t.certified and t.best.objective == pytest.approx(math.sqrt(22.5 / 12), abs=1e-6)


def test_model9_with_unsatisfiable_caps_is_infeasible():
    p = _paper_problem("9", constraints=(("w_gdop", 0.8),))
    assert p.subproblems() == ()
    res = optimize(p, starts=2, seed=0)
    assert [s.status for s in res.starts] == ["infeasible", "infeasible"]
    assert "no face-point pattern" in res.starts[0].message and res.best is None


def test_model9_with_free_dual_axes_uses_the_face_points():
    p = DesignProblem(name="f", n=12, size=0.035, units="dual", axes="free", model="9",
                      constraints=(("w_gdop", 0.9),))
    res = optimize(p, starts=2, seed=0)
    assert res.certified and evaluate_model(res.best_layout, "9").valid
