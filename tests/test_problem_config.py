"""The problem YAML: shipped files load, bad input is one pinned line naming file and key path."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from layout_opt.cli.main import main
from layout_opt.config.problem import load_problem, load_problem_file, problem_from_mapping
from layout_opt.errors import InputError
from layout_opt.problem import DesignProblem

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "problems").glob("*.yaml"))

BASE = {"name": "p", "n": 12, "size": 0.035, "mount": "sphere", "units": "dual", "axes": "tangent",
        "model": "9", "objective": "gdop"}


def test_shipped_problems_load():
    names = {p.stem for p in SHIPPED}
    assert {"paper-sphere-dual-12", "paper-sphere-dual-12-model6", "triaxial-12"} <= names
    for path in SHIPPED:
        problem, solver, refs = load_problem_file(path)
        assert problem.name == path.stem
        assert solver.starts >= 1
        assert all(r.is_file() for r in refs)
    paper, _ = load_problem(ROOT / "problems" / "paper-sphere-dual-12.yaml")
    assert paper == DesignProblem(name="paper-sphere-dual-12", n=12, size=0.035, units="dual", axes="tangent",
                                  model="9", objective=(("gdop", 1.0),))


def _err(change: dict, *, drop: tuple = ()) -> str:
    data = {**BASE, **change}
    for k in drop:
        data.pop(k)
    with pytest.raises(InputError) as exc:
        problem_from_mapping(data, file="prob.yaml")
    return str(exc.value)


CASES = [
    ({"colour": "red"}, "prob.yaml: colour: unknown key (allowed: name, description, n, size, mount, units, axes, "
                        "model, objective, constraints, certify_tol, references, solver, sensitivity)"),
    ({"n": 11}, "prob.yaml: n: n = 11 is not a multiple of the unit size 2 (units: dual)"),
    ({"n": 10, "units": "triaxial", "axes": "free", "model": "6"},
     "prob.yaml: n: n = 10 is not a multiple of the unit size 3 (units: triaxial)"),
    ({"n": 8, "units": "single", "axes": "free", "model": "12"},
     "prob.yaml: model: model 12 has 12 unknowns and needs n >= 12 accelerometers, got n = 8"),
    ({"units": "triaxial", "axes": "tangent", "model": "6"},
     "prob.yaml: axes: triaxial units cannot have tangent axes: a tangent plane holds only two orthogonal "
     "axes, a triad needs three (allowed: free, aligned)"),
    ({"units": "triaxial", "axes": "aligned"},
     "prob.yaml: model: model 9 needs every squared-rate coefficient u_ij r_ij - u.r to vanish, i.e. u and r "
     "with disjoint non-zero coordinates; a triad has a non-zero component along every coordinate where r is "
     "non-zero, so only r = 0 would do (use model 6 or 12 with triaxial units)"),
    ({"units": "single", "axes": "free"},
     "prob.yaml: model: model 9 with single units (an enumeration of the support patterns of r and u per "
     "sensor) is not implemented in this version; use dual units (exact face-point enumeration) or model 6, "
     "11 or 12"),
    ({"units": "triaxial", "axes": "free", "model": "11"},
     "prob.yaml: model: model 11 assumes u.r = 0 for every sensor; the three axes of a triad cannot all be "
     "perpendicular to a non-zero r (use model 6 or 12 with triaxial units)"),
    ({"axes": "free", "model": 11},
     "prob.yaml: axes: model 11 assumes u.r = 0 for every sensor, which on the sphere means tangent axes; got "
     "axes: free (set axes: tangent)"),
    ({"model": "7"}, "prob.yaml: model: expected one of '6', '9', '11', '12', got '7'"),
    ({"mount": "cube"}, "prob.yaml: mount: expected one of 'sphere', got 'cube'"),
    ({"size": -1}, "prob.yaml: size: expected a positive finite number (sphere radius a [m]), got -1"),
    ({"objective": "gdp"},
     "prob.yaml: objective: expected one of p_gdop, w_gdop, gdop, sensitivity, worst_failure_gdop or "
     "{weighted: {index: weight, ...}}, got 'gdp'"),
    ({"objective": {"weighted": {"gdop": 1.0, "p": 2}}},
     "prob.yaml: objective: unknown index 'p' in weighted (allowed: p_gdop, w_gdop, gdop, sensitivity, "
     "worst_failure_gdop)"),
    ({"objective": {"weighted": {"gdop": 0}}},
     "prob.yaml: objective: expected a positive finite number (weight of gdop), got 0"),
    ({"constraints": [{"index": "w_gdop", "max": 0.9}, {"index": "w_gdop", "max": 1, "limit": 1}]},
     "prob.yaml: constraints[1].limit: unknown key (allowed: index, max, isolable)"),
    ({"constraints": [{"index": "w_gdop", "max": 0}]},
     "prob.yaml: constraints[0].max: expected a positive finite number (largest allowed index), got 0"),
    ({"solver": {"name": "nlopt:LD_NEWTON"}},
     "prob.yaml: solver.name: unknown solver 'nlopt:LD_NEWTON' (available: ipopt, nlopt:LD_SLSQP, "
     "nlopt:LD_MMA, nlopt:LD_CCSAQ, nlopt:LD_LBFGS, nlopt:LN_COBYLA, nlopt:GN_ISRES, nlopt:G_MLSL_LDS, "
     "nlopt:AUGLAG)"),
    ({"solver": {"name": "ipopt", "options": {"maxiter": 5}}},
     "prob.yaml: solver.options.maxiter: unknown option for solver ipopt (allowed: max_iter, tol, hessian)"),
    ({"solver": {"name": "ipopt", "options": {"max_iter": "many"}}},
     "prob.yaml: solver.options: option 'max_iter' of solver ipopt expects an integer, got 'many'"),
    ({"solver": {"name": "nlopt:G_MLSL_LDS"}, "constraints": [{"index": "w_gdop", "max": 0.9}]},
     "prob.yaml: solver.name: solver nlopt:G_MLSL_LDS does not support inequality constraints (use ipopt, "
     "nlopt:LD_SLSQP, nlopt:LD_MMA, nlopt:LD_CCSAQ, nlopt:LN_COBYLA, nlopt:GN_ISRES or nlopt:AUGLAG)"),
    ({"solver": {"starts": 0}}, "prob.yaml: solver.starts: input should be greater than or equal to 1, got 0"),
]


@pytest.mark.parametrize(("change", "message"), CASES, ids=[str(i) for i in range(len(CASES))])
def test_bad_problem_messages_pinned(change, message):
    assert _err(change) == message


def test_missing_key_message():
    assert _err({}, drop=("units",)) == "prob.yaml: units: required key is missing"


def test_model_as_integer_and_model12_tangent_note():
    problem, _ = problem_from_mapping({**BASE, "model": 12, "n": 12}, file="x.yaml")
    assert problem.model == "12" and problem.compiled_model == "11"
    assert "rank-deficient by construction" in problem.notes[0]


def test_cli_bad_problem_is_one_line_exit_2(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**BASE, "n": 11}))
    assert main(["optimize", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err == f"layout-opt: error: {path}: n: n = 11 is not a multiple of the unit size 2 (units: dual)\n"
    assert not (tmp_path / "out").exists()


def test_missing_reference_file(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump({**BASE, "references": ["nope.yaml"]}))
    with pytest.raises(InputError) as exc:
        load_problem_file(path)
    assert str(exc.value) == f"{path}: references[0]: no such layout file {str(tmp_path / 'nope.yaml')!r}"
