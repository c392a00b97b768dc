"""The optimiser benchmark runs and its hand-written baseline objective is the same function (no timings asserted)."""

from __future__ import annotations

import numpy as np
import pytest

from layout_opt.benchmarks.optimizer import numpy_gdop2, run_optimizer_benchmark
from layout_opt.geometry import SphereParameterisation
from layout_opt.model import evaluate_model


def test_baseline_objective_matches_the_model():
    param = SphereParameterisation(12, 0.035, "dual", "tangent")
    rng = np.random.default_rng(0)
    for _ in range(5):
        theta = rng.standard_normal(param.n_params)
        ref = evaluate_model(param.layout(theta), "6").indices.gdop ** 2
        assert numpy_gdop2(theta) == pytest.approx(ref, rel=1e-10)


def test_benchmark_quick_smoke():
    out = run_optimizer_benchmark(quick=True)
    assert out["starts"] == 3
    assert set(out["methods"]) == {"ipopt", "nlopt:LD_SLSQP", "nlopt:LD_LBFGS", "scipy:SLSQP-fd"}
    assert out["fastest_method"] in ("ipopt", "nlopt:LD_SLSQP", "nlopt:LD_LBFGS")
    for m in out["methods"].values():
        assert m["time_s"] > 0 and 0 <= m["successes"] <= 3
        assert m["best"] >= out["target_gdop"] - 1e-9
    assert out["optimizer_speedup_vs_scipy_fd"] > 0
