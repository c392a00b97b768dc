"""`layout-opt sensitivity`, the `sensitivity:` YAML section, the paper figures and the MC benchmark."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from layout_opt.cli.main import main
from layout_opt.config.sensitivity import load_sensitivity_section, sensitivity_from_mapping
from layout_opt.errors import InputError
from layout_opt.sensitivity import sinusoidal_states

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
WANG = str(ROOT / "problems" / "layouts" / "wang-edges-12.yaml")
PROBLEM = str(ROOT / "problems" / "sensitivity-paper.yaml")


def _write(tmp_path: Path, text: str) -> str:
    p = tmp_path / "problem.yaml"
    p.write_text(text, encoding="utf-8")
    return str(p)


# ---------------------------------------------------------------------------------------------------
# the section
# ---------------------------------------------------------------------------------------------------
def test_shipped_problem_holds_the_paper_defaults():
    spec = load_sensitivity_section(PROBLEM)
    assert spec.model == "9" and spec.distribution == "uniform"
    assert (spec.position_error, spec.axis_error, spec.samples, spec.seed) == (0.001, 0.01, 4000, 0)
    setup = spec.to_setup()
    ref = sinusoidal_states()  # the paper's 1 Hz case, one period, 100 steps
    np.testing.assert_allclose(setup.states.specific_force, ref.specific_force)
    np.testing.assert_allclose(setup.states.angular_velocity, ref.angular_velocity)
    assert setup.method == "analytic" and setup.weights == (1.0, 1.0)
    # the defaults of an empty section are the same
    empty = sensitivity_from_mapping({})
    assert empty.error_model() == spec.error_model()


def test_issue_example_section_and_gravity():
    spec = sensitivity_from_mapping({
        "model": 9, "position_error": 0.001, "axis_error": 0.01, "distribution": "normal", "samples": 4000,
        "seed": 0, "gravity": True, "gravity_direction": [0, 0, -2],
        "excitation": [{"specific_force": [0.1, 0.5, 0.2], "angular_acceleration": [10, 5, 5],
                        "angular_velocity": [1, 1, 1]}, {"sinusoid": {"steps": 3}}],
    })
    st = spec.states()
    assert st.n == 4 and spec.model == "9"
    np.testing.assert_allclose(st.specific_force[0], [0.1, 0.5, 0.2 - 9.80665], rtol=1e-15)
    assert spec.error_model().variance_factor == 1.0


BAD = [
    ({"position_error": -1},
     "p.yaml: sensitivity.position_error: expected a non-negative finite number (position error [m]), got -1"),
    ({"axis_error": "big"},
     "p.yaml: sensitivity.axis_error: expected a non-negative finite number (axis error [rad]), got 'big'"),
    ({"distribution": "gauss"},
     "p.yaml: sensitivity.distribution: expected one of 'uniform' or 'normal', got 'gauss'"),
    ({"excitation": [{"specific_force": [1, 2], "angular_acceleration": [0, 0, 0]}]},
     "p.yaml: sensitivity.excitation[0].specific_force: expected three finite numbers [x, y, z], got [1, 2]"),
    ({"excitation": [{"specific_force": [0, 0, 0], "angular_acceleration": [0, 0, 0]},
                     {"specific_force": [1, 2, 3], "angular_acceleration": [1, "x", 0]}]},
     "p.yaml: sensitivity.excitation[1].angular_acceleration: expected three finite numbers [x, y, z], "
     "got [1, 'x', 0]"),
    ({"excitation": [{"specific_force": [1, 2, 3]}]},
     "p.yaml: sensitivity.excitation[0]: a constant state needs specific_force [m/s^2] and angular_acceleration "
     "[rad/s^2] (angular_velocity [rad/s] optional), or give sinusoid: {...}"),
    ({"excitation": [{"sinusoid": {"frequency": 0}}]},
     "p.yaml: sensitivity.excitation[0].sinusoid.frequency: expected a positive finite number (frequency [Hz]), "
     "got 0"),
    ({"excitation": []},
     "p.yaml: sensitivity.excitation: expected a non-empty list of excitation entries (constant states or "
     "sinusoid: {...})"),
    ({"model": "7"}, "p.yaml: sensitivity.model: expected one of '6', '9', '11' or '12', got '7'"),
    ({"samples": 1}, "p.yaml: sensitivity.samples: input should be greater than or equal to 2, got 1"),
    ({"objective": {"method": "exact"}},
     "p.yaml: sensitivity.objective.method: expected one of 'analytic' or 'saa', got 'exact'"),
    ({"gravity_direction": [0, 0, 0]},
     "p.yaml: sensitivity.gravity_direction: expected a non-zero direction, got [0, 0, 0]"),
    ({"objective": {"weights": {"linear": 0, "angular": 0}}},
     "p.yaml: sensitivity.objective.weights: at least one objective weight must be positive"),
    ({"delta_r": 1},
     "p.yaml: sensitivity.delta_r: unknown key (allowed: model, position_error, axis_error, distribution, "
     "scale_factor_error, bias_error, samples, seed, gravity, gravity_direction, excitation, objective)"),
    ([1, 2], "p.yaml: sensitivity: expected a mapping, got [1, 2]"),
]


@pytest.mark.parametrize(("section", "message"), BAD, ids=[m.split(": ")[1] for _, m in BAD])
def test_bad_sections_name_the_key_path(section, message):
    with pytest.raises(InputError) as exc:
        sensitivity_from_mapping(section, file="p.yaml")
    assert str(exc.value) == message


def test_missing_section(tmp_path):
    p = _write(tmp_path, "name: x\nn: 12\n")
    with pytest.raises(InputError) as exc:
        load_sensitivity_section(p)
    assert str(exc.value) == (f"{p}: sensitivity: no sensitivity section (expected a mapping 'sensitivity:' with "
                              "the error model and the excitation)")


# ---------------------------------------------------------------------------------------------------
# the command
# ---------------------------------------------------------------------------------------------------
def _json(capsys, *args) -> dict:
    assert main(["sensitivity", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_contract_and_agreement(capsys):
    d = _json(capsys, PAPER, "--problem", PROBLEM, "--samples", "3000")
    for key in ("rms_linear", "rms_angular", "rms_linear_se", "rms_angular_se", "first_order", "components"):
        assert key in d
    assert set(d["first_order"]) >= {"rms_linear", "rms_angular"}
    assert d["samples"] == 3000 and d["seed"] == 0 and d["model"] == "9" and d["states"] == 100
    fo = d["first_order"]
    # MSE agreement within 3 s.e. + remainder bound, in RMS terms
    for out in ("linear", "angular"):
        mse, se = d[f"rms_{out}"] ** 2, 2 * d[f"rms_{out}"] * d[f"rms_{out}_se"]
        assert abs(mse - fo[f"rms_{out}"] ** 2) <= 3 * se + fo[f"mse_remainder_bound_{out}"]
    lin = math.sqrt(sum(d["components"][k]["mse"] for k in ("f_x", "f_y", "f_z")))
    assert lin == pytest.approx(d["rms_linear"], rel=1e-12)


def test_seed_and_samples_flags(capsys):
    a = _json(capsys, PAPER, "--problem", PROBLEM, "--samples", "200", "--seed", "3")
    b = _json(capsys, PAPER, "--problem", PROBLEM, "--samples", "200", "--seed", "3")
    c = _json(capsys, PAPER, "--problem", PROBLEM, "--samples", "200", "--seed", "4")
    assert a["rms_linear"] == b["rms_linear"] != c["rms_linear"]
    assert a["first_order"] == c["first_order"]


def test_table_and_guess_label(capsys):
    assert main(["sensitivity", WANG, "--problem", PROBLEM, "--samples", "500"]) == 0
    out = capsys.readouterr().out
    assert "wang-edges-12 (guess)" in out
    assert "Monte-Carlo RMS" in out and "first order" in out and "p'' + g  [m/s^2]" in out


def test_cli_bad_section_is_one_line(tmp_path, capsys):
    p = _write(tmp_path, "sensitivity:\n  distribution: cauchy\n")
    assert main(["sensitivity", PAPER, "--problem", p]) == 2
    err = capsys.readouterr().err
    assert err == f"layout-opt: error: {p}: sensitivity.distribution: expected one of 'uniform' or 'normal', " \
                  "got 'cauchy'\n"


def test_cli_rejects_bad_flags_and_small_layouts(tmp_path, capsys):
    assert main(["sensitivity", PAPER, "--problem", PROBLEM, "--samples", "1"]) == 2
    assert capsys.readouterr().err == "layout-opt: error: --samples: expected an integer >= 2, got 1\n"
    six = str(ROOT / "problems" / "layouts" / "chen-cube-6.yaml")
    assert main(["sensitivity", six, "--problem", PROBLEM]) == 2
    assert "model 9 has 9 unknowns and needs at least 9 accelerometers, got 6" in capsys.readouterr().err


# ---------------------------------------------------------------------------------------------------
# figures and benchmark (smoke: produced, readable, seeded; numbers not asserted)
# ---------------------------------------------------------------------------------------------------
def test_paper_figures_are_computed_and_drawn():
    """The study computes the data (no files); the plots module draws one Figure per record."""
    from matplotlib.figure import Figure

    from layout_opt.config.layout_file import load_layout
    from layout_opt.plots.paper_figures import paper_figures
    from layout_opt.studies.paper_figures import GRAVITY_TEXT, SEED, run

    lays = ROOT / "problems" / "layouts"
    data = run(load_layout(lays / "paper-spherical-12.yaml"), load_layout(lays / "wang-edges-12.yaml"))
    drawn = paper_figures(data)
    names = [n for n, _ in drawn]
    assert names == [f"{s}.png" for s in (
        "fig2_position_error_A1", "fig3_axis_error_A1", "fig4_accelerometer_output_errors",
        "fig5_six_axis_error_paper-spherical-12", "fig6_six_axis_error_wang-edges-12",
        "fig5_six_axis_error_paper-spherical-12_gravity", "fig6_six_axis_error_wang-edges-12_gravity",
        "sensitivity_first_order_validity")]
    assert all(isinstance(f, Figure) and f.axes for _, f in drawn)
    meta = data.summary_json()
    assert meta["seed"] == SEED
    assert meta["gravity"] == GRAVITY_TEXT == "gravity 9.80665 m/s^2 along body +z"  # standard gravity
    assert meta["fig2"]["max_abs_error"] == pytest.approx(0.01)  # |u.(alpha x dr)| <= 5 * 2 * 1 mm
    # the paper's reading of Fig. 5/6: angular error dominates; its layout beats the reference one
    ex = meta["expected_rms_first_order"]
    for g in ("gravity_off", "gravity_on"):  # the paper's claim of Fig. 6, in expectation
        assert ex["paper-spherical-12"][g]["rms_angular"] < ex["wang-edges-12"][g]["rms_angular"]
    v = meta["first_order_validity"]
    assert abs(v["angular_mc_rms"][0] / v["angular_first_order_rms"][0] - 1) < 0.03


def test_benchmark_smoke():
    from layout_opt.benchmarks.sensitivity import run_mc_benchmark

    r = run_mc_benchmark(quick=True)
    for key in ("mc_speedup_vs_loop", "mc_over_floor", "mc_rate_n12", "mc_rate_n96", "layouts"):
        assert key in r
    assert set(r["layouts"]) == {"12", "96"}
    assert all(v["vectorised_rate"] > 0 and v["floor_rate"] > 0 for v in r["layouts"].values())
