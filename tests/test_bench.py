"""layout-opt bench: the index implementations it times, its helpers, and a smoke run writing every key.

No test asserts on a time (machines differ); timings are only checked to be positive and finite.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.benchmarks import indices as bi
from layout_opt.benchmarks.memory import run_isolated
from layout_opt.benchmarks.runner import ITEMS, figure_names
from layout_opt.cli import bench as cli_bench
from layout_opt.cli.main import main
from layout_opt.errors import InputError
from layout_opt.model import Layout, evaluate_model, gdop_indices, six_columns

# the test suite's smallest setting: the same keys as --quick, one repeat, a 2-problem sweep
TINY = {"indices": {"repeats": 1, "min_batch_s": 0.0}, "optimizer": {"repeats": 1},
        "sweep": {"max_problems": 2}, "mc": {"repeats": 1},
        "redundancy": {"stride": 500, "repeats": 1, "reports": False},
        "default_solver": {"starts": {"n12": 2, "n96": 1}},
        "scale": {"solve_n": 192, "index_n": 192}, "startup": {"repeats": 1, "sweep_problems": 2},
        "saa": {"starts": 2, "check_samples": 500}}


def _central_grad(f, x, h=1e-6):
    g = np.empty_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        g[i] = (f(x + e) - f(x - e)) / (2 * h)
    return g


# -- the numpy implementation against independent oracles ---------------------------------------------
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(12, 30), model=st.sampled_from(["6", "9", "11", "12"]))
def test_numpy_gradient_matches_central_differences(seed, n, model):
    theta = bi.random_theta(n, seed)
    f, g = bi.numpy_value_grad(theta, n, model)
    assert f == pytest.approx(bi.numpy_value(theta, n, model), rel=1e-14)
    gc = _central_grad(lambda t: bi.numpy_value(t, n, model), theta)
    assert np.linalg.norm(g - gc) <= 1e-6 * np.linalg.norm(g)


@pytest.mark.parametrize("model", ["6", "9", "11", "12"])
def test_numpy_value_is_the_model_packages_effective_gdop(model):
    n, a = 16, 0.035
    theta = bi.random_theta(n, 3)
    x, u = theta[: 3 * n].reshape(n, 3), theta[3 * n:].reshape(n, 3)
    lay = Layout(name="t", size=a, positions=a * x, axes=u)
    ref = gdop_indices(six_columns(lay)).gdop if model == "6" else evaluate_model(lay, model).indices.gdop
    assert bi.numpy_value(theta, n, model) == pytest.approx(ref**2, rel=1e-10)


def test_value_scales_as_inverse_square_of_the_axes_and_is_rotation_invariant_model6():
    n = 20
    theta = bi.random_theta(n, 11)
    x, u = theta[: 3 * n].reshape(n, 3), theta[3 * n:].reshape(n, 3)
    f = bi.numpy_value(theta, n)
    # J = [U, X x U] is linear in U: M scales by c^2, tr M^-1 by 1/c^2
    assert bi.numpy_value(np.concatenate([x.ravel(), 3.0 * u.ravel()]), n) == pytest.approx(f / 9.0, rel=1e-12)
    q, _ = np.linalg.qr(np.random.default_rng(5).standard_normal((3, 3)))
    q *= np.sign(np.linalg.det(q))  # a proper rotation: J -> J blockdiag(Q^T, Q^T)
    rot = np.concatenate([(x @ q.T).ravel(), (u @ q.T).ravel()])
    assert bi.numpy_value(rot, n) == pytest.approx(f, rel=1e-12)


def test_regular_layout_reaches_the_closed_form_bound():
    # the paper's six face points with two tangent axes each: M = (N/3) I_6, GDOP^2 = 18/N
    x = np.repeat(np.vstack([np.eye(3), -np.eye(3)]), 2, axis=0)
    u = np.array([[0, 1, 0], [0, 0, 1], [0, 0, 1], [1, 0, 0], [1, 0, 0], [0, 1, 0]] * 2, float)
    theta = np.concatenate([x.ravel(), u.ravel()])
    assert bi.numpy_value(theta, 12) == pytest.approx(18 / 12, rel=1e-12)


@pytest.mark.parametrize("model", bi.MODELS_TIMED)
def test_casadi_and_numpy_agree_and_the_check_can_fail(model):
    res = bi.check_agreement(12, model)
    assert res["ok"], res
    wrong = bi.casadi_value_grad(12, "6" if model != "6" else "9")
    bad = bi.check_agreement(12, model, casadi_fn=wrong)
    assert not bad["ok"]


def test_theta_shape_is_validated():
    with pytest.raises(ValueError, match="shape"):
        bi.numpy_value(np.zeros(5), 12)
    with pytest.raises(ValueError, match="model"):
        bi.numpy_value(bi.random_theta(12, 0), 12, "7")


# -- timing and memory helpers --------------------------------------------------------------------------
def test_timing_summary_and_scaling_exponent():
    s = bi.timing_summary([4.0, 1.0, 3.0, 2.0])
    assert (s["median_s"], s["min_s"], s["max_s"], s["repeats"]) == (2.5, 1.0, 4.0, 4)
    assert s["iqr_s"] == pytest.approx(1.5)
    sizes = [12, 48, 192, 768]
    assert bi.scaling_exponent(sizes, [3e-6 * n**2 for n in sizes]) == pytest.approx(2.0)
    assert bi.scaling_exponent(sizes, [5e-4] * 4) == pytest.approx(0.0, abs=1e-12)


def test_time_calls_counts_every_call():
    calls = []
    out = bi.time_calls(lambda: calls.append(1), repeats=3, min_batch_s=1e-3)
    # one warm-up, the calibration batches, then the timed batches of `number` calls each
    assert len(calls) >= 1 + 3 * out["number"]
    assert out["median_s"] > 0 and math.isfinite(out["calls_per_s"]) and out["repeats"] == 3


def test_run_isolated_reports_memory_and_propagates_failures():
    res = run_isolated("layout_opt.benchmarks.indices:timing_summary", kwargs={"times": [1.0, 2.0]})
    assert res["result"]["median_s"] == 1.5
    mem = res["memory"]
    assert mem["rss_peak_mib"] >= mem["rss_baseline_mib"] > 10  # numpy + scipy + casadi are loaded
    assert mem["tracemalloc_peak_mib"] is None
    with pytest.raises(RuntimeError, match="failed"):
        run_isolated("layout_opt.benchmarks.indices:timing_summary", kwargs={"times": []})


# -- the command ----------------------------------------------------------------------------------------
def _check_bench_object(data: dict, out_dir) -> None:
    missing = [k for k in figure_names() if k not in data]
    assert not missing, missing
    unlisted = set(data) - set(figure_names()) - {"machine", "command", "items", "notes"}
    assert not unlisted, unlisted  # every top-level figure is a listed, stable name
    assert data["quick"] is True
    assert set(data["items"]) == set(ITEMS)
    assert data["index_all_agree"] is True
    for k in ("optimizer_speedup_vs_scipy_fd", "optimizer_default_speedup_vs_scipy_fd",
              "optimizer_default_speedup_vs_scipy_fd_n96", "mc_speedup_vs_loop", "sweep_parallel_efficiency",
              "sweep_time_s_1_worker", "sweep_time_s_2_workers", "index_calls_per_s_numpy_m6_n768",
              "index_scaling_exponent_fd_m6", "memory_rss_peak_mib_indices"):
        assert isinstance(data[k], float) and math.isfinite(data[k]), k
    for k in figure_names():
        if k.startswith(("index_calls_per_s_", "optimizer_time_s_", "memory_rss_peak_mib_", "wall_s_")):
            assert data[k] > 0, k
    assert data["machine"]["cores_logical"] >= 1 and data["machine"]["versions"]["casadi"]
    on_disk = json.loads((out_dir / "bench.json").read_text())
    assert on_disk == data
    md = (out_dir / "bench.md").read_text()
    assert "optimizer_speedup_vs_scipy_fd" in md and "load average" in md


def test_bench_smoke_writes_every_key(tmp_path, capsys):
    out = tmp_path / "bench"
    args = argparse.Namespace(quick=True, out=str(out), json=True)
    assert cli_bench.run(args, settings=TINY) == 0
    data = json.loads(capsys.readouterr().out)
    _check_bench_object(data, out)


@pytest.mark.slow
def test_bench_quick_through_main(tmp_path, capsys):
    out = tmp_path / "bench"
    assert main(["bench", "--quick", "--out", str(out), "--json"]) == 0
    _check_bench_object(json.loads(capsys.readouterr().out), out)


def test_bench_rejects_unknown_options(capsys):
    assert main(["bench", "--fast"]) == 2
    assert "unrecognized arguments" in capsys.readouterr().err


def test_sweep_item_times_run_sweep_when_it_exists(tmp_path):
    from layout_opt.benchmarks.sweep import run_sweep_benchmark

    card = tmp_path / "tiny.yaml"
    card.write_text(
        "name: tiny\nbase: {name: b, n: 12, size: 0.035, mount: sphere, units: dual, axes: tangent, model: '6'}\n"
        "solver: {name: ipopt, starts: 1, seed: 0}\n"
        "families:\n  - label: dual\n    set: {units: dual, axes: tangent}\n    n: [10, 12]\n")
    res = run_sweep_benchmark(repeats=1, card=str(card))
    assert res["sweep_source"] == f"run_sweep:{card}"
    assert res["problems"] == 2 and res["starts_per_problem"] == 1
    assert [r["workers"] for r in res["runs"]] == [1, 2]
    assert "process pool" in res["runs"][1]["executor"] and res["runs"][0]["executor"] == "inline"
    assert res["sweep_parallel_efficiency"] == pytest.approx(
        res["sweep_time_s_1_worker"] / (2 * res["sweep_time_s_2_workers"]))


def test_sweep_item_falls_back_when_run_sweep_fails(tmp_path):
    from layout_opt.benchmarks.sweep import run_sweep_benchmark

    card = tmp_path / "broken.yaml"
    card.write_text("name: broken\nfamilies: 3\n")  # loads as YAML, fails validation in the child
    res = run_sweep_benchmark(repeats=1, card=str(card), max_problems=1, starts=1)
    assert res["sweep_source"].startswith("fallback")
    assert res["fallback_reason"].startswith("run_sweep failed")
    assert res["problems"] == 1 and res["time_1_worker"]["repeats"] == 1


def test_bench_quick_never_replaces_full_figures(tmp_path, capsys):
    out = tmp_path / "bench"
    out.mkdir()
    (out / "bench.json").write_text(json.dumps({"quick": False}), encoding="utf-8")
    args = argparse.Namespace(quick=True, out=str(out), json=True, force=False)
    with pytest.raises(InputError, match="full run"):
        cli_bench.run(args, settings=TINY)
    assert json.loads((out / "bench.json").read_text(encoding="utf-8")) == {"quick": False}
