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
    ({"colour": "red"}, "prob.yaml: colour: unknown key (allowed: name, description, n, size, mount, half_width, "
                        "height, sites, symmetry, min_separation, keep_out, max_per_face, max_pieces, board, spacing, "
                        "units, axes, "
                        "model, objective, constraints, certify_tol, references, solver, sensitivity, crb, pareto)"),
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
    ({"mount": "cube"},
     "prob.yaml: model: model 9 needs u and r with disjoint coordinate supports; its exact enumeration is "
     "implemented on the sphere (and on candidate sites, which are filtered), not on mount: cube"),
    ({"units": "triaxial", "axes": "free", "model": "11"},
     "prob.yaml: model: model 11 assumes u.r = 0 for every sensor; the three axes of a triad cannot all be "
     "perpendicular to a non-zero r (use model 6 or 12 with triaxial units)"),
    ({"axes": "free", "model": 11},
     "prob.yaml: axes: model 11 assumes u.r = 0 for every sensor, which on the sphere means tangent axes; got "
     "axes: free (set axes: tangent)"),
    ({"model": "7"}, "prob.yaml: model: expected one of '6', '9', '11', '12', got '7'"),
    ({"mount": "box"}, "prob.yaml: mount: expected one of 'sphere', 'cube', 'plane', 'cylinder', 'sites' or "
                       "'stack', got 'box'"),
    ({"size": -1}, "prob.yaml: size: expected a positive finite number (a [m]: sphere radius, cube half-side, "
                   "board half-length or cylinder radius), got -1"),
    # issue 4: mounts, symmetry, mounting constraints
    ({"symmetry": "Q7"}, "prob.yaml: symmetry: unknown symmetry group 'Q7'; expected one of C1, C2, C3, C4, C5, "
                         "C6, D2, D3, D4, D5, D6, T, O, I, Td, Oh, Ih, Ci, Cs, mirror:xy, mirror:yz, mirror:zx "
                         "(or Cn, Dn for n >= 1)"),
    ({"symmetry": "T", "units": "single", "axes": "free", "model": "6", "n": 9},
     "prob.yaml: n: n = 9 is not a sum of orbit sizes x unit size for single units with free axes under T; "
     "possible n up to 48: 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 32, 34, 36, 38, 40, 42, 44, 46, "
     "48"),
    ({"symmetry": "Oh", "n": 10},
     "prob.yaml: n: n = 10 is not a sum of orbit sizes x unit size for dual units with tangent axes under Oh "
     "that model 9 keeps exact; possible n up to 48: 12, 24, 36, 48"),
    ({"min_separation": 0.06},
     "prob.yaml: min_separation: no layout of 6 units can keep min_separation = 0.06 m: spherical-cap packing "
     "bound: caps of angular radius 59 deg are disjoint, so at most 4 units fit on the sphere of radius "
     "0.035 m, not 6"),
    ({"mount": "sites", "units": "single", "axes": "free", "model": "6", "n": 6,
      "sites": [{"point": [0.03, 0, 0]}] * 3},
     "prob.yaml: sites: the site list has 3 sites, it cannot hold 6 single units (n = 6)"),
    ({"mount": "sites", "units": "single", "axes": "free", "model": "6", "n": 6,
      "sites": [{"point": [0.03, 0, 0], "axes": [[1, 0]]}] * 6},
     "prob.yaml: sites[0].axes[0]: expected a vector [x, y, z] (single units), got [1, 0]"),
    ({"mount": "plane", "units": "triaxial", "axes": "aligned", "model": "6"},
     "prob.yaml: half_width: a plane board needs half_width: b [m] > 0 (|y| <= b)"),
    ({"keep_out": [{"direction": [0, 0, 0], "angle_deg": 10}]},
     "prob.yaml: keep_out[0].direction: expected a non-zero direction, got [0, 0, 0]"),
    ({"mount": "cube", "units": "single", "axes": "free", "model": "6", "max_per_face": 1},
     "prob.yaml: max_per_face: max_per_face = 1 leaves room for at most 6 units on the six faces, the problem "
     "has 12"),
    ({"objective": "gdp"},
     "prob.yaml: objective: expected one of p_gdop, w_gdop, gdop, sensitivity, worst_failure_gdop, rate_gdop, "
     "crb_worst, crb_f_alpha_worst or {weighted: {index: weight, ...}}, got 'gdp'"),
    ({"objective": {"weighted": {"gdop": 1.0, "p": 2}}},
     "prob.yaml: objective: unknown index 'p' in weighted (allowed: p_gdop, w_gdop, gdop, sensitivity, "
     "worst_failure_gdop, rate_gdop, crb_worst, crb_f_alpha_worst)"),
    ({"objective": {"weighted": {"gdop": 0}}},
     "prob.yaml: objective: expected a positive finite number (weight of gdop), got 0"),
    ({"constraints": [{"index": "w_gdop", "max": 0.9}, {"index": "w_gdop", "max": 1, "limit": 1}]},
     "prob.yaml: constraints[1].limit: unknown key (allowed: index, max, isolable)"),
    ({"constraints": [{"index": "w_gdop", "max": 0}]},
     "prob.yaml: constraints[0].max: expected a positive finite number (largest allowed index), got 0"),
    ({"solver": {"name": "nlopt:LD_NEWTON"}},
     "prob.yaml: solver.name: unknown solver 'nlopt:LD_NEWTON' (available: auto, ipopt, nlopt:LD_SLSQP, "
     "nlopt:LD_MMA, nlopt:LD_CCSAQ, nlopt:LD_LBFGS, nlopt:LN_COBYLA, nlopt:GN_ISRES, nlopt:G_MLSL_LDS, "
     "nlopt:AUGLAG)"),
    ({"solver": {"name": "ipopt", "options": {"maxiter": 5}}},
     "prob.yaml: solver.options.maxiter: unknown option for solver ipopt (allowed: max_iter, tol, hessian, "
     "bound_relax_factor, constr_viol_tol)"),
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
