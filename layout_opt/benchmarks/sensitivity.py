"""Throughput of the installation-error Monte-Carlo (issue 5's performance figures).

Measured side by side in one run, for N = 12 (the paper's layout) and N = 96 (a seeded random
layout on the a = 35 mm sphere with tangent axes), one motion state:

* ``vectorised``: :func:`layout_opt.sensitivity.monte_carlo` (samples x sensors x states in numpy);
* ``loop``: a plain per-sample Python loop over the same computation (draw, rotate the axis, perturb
  the position, read, decode), on a subset of the samples, as a rate;
* ``floor``: drawing the same random numbers alone, in the same blocks (no Monte-Carlo can beat it).

Figures are sensor-samples per second per motion state (K N S / t). Targets from the issue:
``mc_speedup_vs_loop`` >= 50, ``mc_over_floor`` <= 3, vectorised >= 5e6 sensor-samples/s.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from ..model import Layout
from ..sensitivity import (
    ErrorModel,
    MotionStates,
    _chunk_size,
    _known_rate_terms,
    _MCKernel,
    constant_states,
    monte_carlo,
    tangent_frame,
    with_gravity,
)

__all__ = ["run_mc_benchmark", "benchmark_layouts"]

_SEED = 20240601


def benchmark_layouts() -> dict[int, Layout]:
    """The two benchmark layouts: the paper's 12 (constructed here) and a seeded random N = 96."""
    a = 0.035
    pos12 = a * np.array([[1, 0, 0], [1, 0, 0], [0, 0, -1], [0, 0, -1], [-1, 0, 0], [-1, 0, 0],
                          [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [0, -1, 0], [0, -1, 0]], float)
    ax12 = np.array([[0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 1, 0],
                     [0, 0, 1], [-1, 0, 0], [0, 1, 0], [1, 0, 0], [0, 0, 1], [-1, 0, 0]], float)
    rng = np.random.default_rng(_SEED)
    p = rng.standard_normal((96, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    v = np.cross(p, rng.standard_normal((96, 3)))
    return {
        12: Layout("paper-spherical-12", a, pos12, ax12),
        96: Layout("random-sphere-96", a, a * p, v),
    }


def _state() -> MotionStates:
    return with_gravity(constant_states([((5.0, 5.0, 5.0), (5.0, 5.0, 5.0), (1.0, 1.0, 1.0))]))


def _loop_mc(layout: Layout, model: str, errors: ErrorModel, states: MotionStates, samples: int, rng) -> float:
    """The same Monte-Carlo, one sample at a time (numpy on N-vectors); returns the linear MSE."""
    gen = np.random.default_rng(rng)
    ker = _MCKernel(layout, model, errors, states)
    u, r = layout.axes, layout.positions
    t1, t2 = tangent_frame(r, u)
    g = states.rate_matrices()
    f = states.specific_force
    c0 = ker.c0[:, :, 0].T  # (S, 6)
    scale = np.array([errors.position] * 3 + [errors.axis] * 2)
    acc = 0.0
    for _ in range(samples):
        x = (2.0 * gen.random((layout.n, 5)) - 1.0) * scale
        al, be = x[:, 3], x[:, 4]
        th = np.sqrt(al * al + be * be)
        sinc = np.where(th > 0, np.sin(th) / np.where(th > 0, th, 1.0), 1.0)
        ut = np.cos(th)[:, None] * u + sinc[:, None] * (al[:, None] * t1 + be[:, None] * t2)
        rt = r + x[:, 0:3]
        a = ut @ f.T + np.einsum("ni,sij,nj->sn", ut, g, rt).T  # (N, S)
        e = ker.d6 @ a - c0.T  # (6, S)
        acc += float(np.sum(e[:3] ** 2)) / states.n
    return acc / samples


def _floor(layout: Layout, errors: ErrorModel, states: MotionStates, samples: int, rng) -> None:
    """Draw the random numbers the Monte-Carlo draws, in the same blocks, and nothing else."""
    gen = np.random.default_rng(rng)
    ncomp = 7 if errors.has_scale_or_bias else 5
    kc = _chunk_size(layout.n, states.n)
    buf = np.empty((layout.n, ncomp, kc))
    done = 0
    while done < samples:
        m = min(kc, samples - done)
        if m < kc:
            buf = np.empty((layout.n, ncomp, m))
        if errors.distribution == "uniform":
            gen.random(out=buf)
        else:
            gen.standard_normal(out=buf)
        done += m


def _best(fn, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def run_mc_benchmark(*, quick: bool = False) -> dict:
    """Measure the Monte-Carlo throughput; returns a JSON-able dict (see the module docstring).

    ``quick`` uses fewer samples (a smoke run of a few seconds); the full run takes ~10-20 s.
    """
    errors = ErrorModel()  # the paper's: 1 mm, 0.01 rad, uniform
    states = _state()
    model = "9"
    repeats = 2 if quick else 7
    out: dict = {"seed": _SEED, "model": model, "states": states.n, "distribution": errors.distribution,
                 "quick": bool(quick), "unit": "sensor-samples per second per motion state", "layouts": {}}
    for n, layout in benchmark_layouts().items():
        k = (20000 if n == 12 else 4000) if quick else (400000 if n == 12 else 50000)
        k_loop = 300 if quick else 3000
        t_mc = t_floor = math.inf
        for _ in range(repeats):  # interleaved, best of each: the machine is shared
            t_mc = min(t_mc, _best(lambda layout=layout, k=k: monte_carlo(layout, model, errors, states,
                                                                          samples=k, rng=1), 1))
            t_floor = min(t_floor, _best(lambda layout=layout, k=k: _floor(layout, errors, states, k, 1), 1))
        t_loop = _best(lambda layout=layout, kl=k_loop: _loop_mc(layout, model, errors, states, kl, 1), 1)
        per_mc = t_mc / k
        per_loop = t_loop / k_loop
        per_floor = t_floor / k
        out["layouts"][str(n)] = {
            "n": n,
            "samples": k,
            "loop_samples": k_loop,
            "vectorised_seconds": t_mc,
            "floor_seconds": t_floor,
            "loop_seconds": t_loop,
            "vectorised_rate": n * states.n / per_mc,
            "loop_rate": n * states.n / per_loop,
            "floor_rate": n * states.n / per_floor,
            "speedup_vs_loop": per_loop / per_mc,
            "over_floor": per_mc / per_floor,
        }
    # many states at once: the paper's 100-step sinusoid (the states dimension rides on one BLAS call)
    from ..sensitivity import sinusoidal_states

    sin_states = with_gravity(sinusoidal_states(steps=100))
    lay12 = benchmark_layouts()[12]
    k = 4000 if quick else 40000
    t = _best(lambda: monte_carlo(lay12, model, errors, sin_states, samples=k, rng=1), repeats)
    out["sinusoid_100_states_n12"] = {"samples": k, "seconds": t,
                                      "sensor_sample_states_per_second": k * 12 * sin_states.n / t}
    l12 = out["layouts"]["12"]
    out["mc_speedup_vs_loop"] = l12["speedup_vs_loop"]
    out["mc_over_floor"] = l12["over_floor"]
    out["mc_rate_n12"] = l12["vectorised_rate"]
    out["mc_rate_n96"] = out["layouts"]["96"]["vectorised_rate"]
    out["mc_speedup_vs_loop_n96"] = out["layouts"]["96"]["speedup_vs_loop"]
    out["mc_over_floor_n96"] = out["layouts"]["96"]["over_floor"]
    out["targets"] = {"speedup_vs_loop": 50.0, "over_floor": 3.0, "rate": 5e6}
    out["targets_met"] = {
        n: {"speedup_vs_loop": bool(v["speedup_vs_loop"] >= 50), "over_floor": bool(v["over_floor"] <= 3),
            "rate": bool(v["vectorised_rate"] >= 5e6)}
        for n, v in out["layouts"].items()
    }
    try:  # the machine is shared: the load says how much to trust the timings
        out["load_average_1min"] = os.getloadavg()[0]
    except OSError:  # pragma: no cover
        out["load_average_1min"] = None
    out["cpu_count"] = os.cpu_count()
    _ = _known_rate_terms  # (imported for readers: model 6 subtracts these before decoding)
    return out
