"""Failure analysis against the rank loop a user would write (issue 14, item 3).

Layouts: eight triaxial units at the vertices of a cube (N = 24, model 12; the issue's 35 s case) and
32 triads at Fibonacci points of the a = 35 mm sphere (N = 96, the default model), both constructed
here.

* ``batched``: :func:`layout_opt.redundancy.evaluate_patterns` (the parity criterion and the Woodbury
  downdate, vectorised over every pattern of one k);
* ``loop``: per pattern, ``numpy.linalg.matrix_rank`` of the reduced H and, when it keeps full column
  rank, ``numpy.linalg.inv`` of its normal matrix for the GDOP;

on the same failure patterns: those ``layout-opt redundancy`` evaluates for the cube (every k, exact
enumeration up to 100 000 patterns, seeded samples beyond), in quick mode every ``stride``-th of them.
The two must agree (solvability of every pattern, GDOP to 1e-9); ``agree`` says whether they did.
``redundancy_speedup_vs_rank_loop`` = loop CPU time / batched CPU time (``_wall``: the same in wall
clock). Also timed (wall clock): the whole report (:func:`layout_opt.redundancy.analyse`) of both
layouts, ``redundancy_report_s_n24`` and ``redundancy_report_s_n96``. Targets: speedup >= 20, N = 96
report < 10 s.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from ..model import Layout, observation_matrix
from ..redundancy import (
    MAX_PATTERNS,
    analyse,
    default_k_max,
    default_model,
    default_samples,
    evaluate_patterns,
    failure_analysis,
    sample_patterns,
)

__all__ = ["cube_triads", "sphere_triads", "report_patterns", "rank_loop", "run_redundancy_benchmark"]

TARGET_SPEEDUP = 20.0
TARGET_REPORT_S_N96 = 10.0


def _triads(name: str, points: np.ndarray, a: float) -> Layout:
    pos = np.repeat(points, 3, axis=0)
    axes = np.tile(np.eye(3), (len(points), 1))
    names = tuple(f"T{i + 1}{c}" for i in range(len(points)) for c in "xyz")
    return Layout(name, a, pos, axes, names=names)


def cube_triads(a: float = 0.035) -> Layout:
    """Triads (body axes) at the 8 vertices of the cube inscribed in the sphere of radius a, N = 24."""
    pts = np.array(list(itertools.product([1.0, -1.0], repeat=3))) * a / math.sqrt(3.0)
    return _triads("cube-triads-24", pts, a)


def sphere_triads(n_triads: int = 32, a: float = 0.035) -> Layout:
    """Triads (body axes) at ``n_triads`` Fibonacci points of the sphere of radius a, N = 3 n_triads."""
    i = np.arange(n_triads) + 0.5
    phi = np.arccos(1.0 - 2.0 * i / n_triads)
    th = math.pi * (1.0 + math.sqrt(5.0)) * i
    pts = a * np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)], axis=1)
    return _triads(f"sphere-triads-{3 * n_triads}", pts, a)


def report_patterns(layout: Layout, model: str, *, max_patterns: int = MAX_PATTERNS, seed: int = 0):
    """The failure patterns ``layout-opt redundancy`` evaluates: [(k, exact, removed (P, k))], in order
    (the same seeded draws as :func:`~layout_opt.redundancy.failure_analysis`; no early stop applied)."""
    n = layout.n
    fa0 = failure_analysis(layout, model, k_max=0)
    kmax = default_k_max(n, np.array(fa0.identifiable))
    samples = default_samples(n, kmax, max_patterns)
    gen = np.random.default_rng(seed)
    out = []
    for k in range(1, kmax + 1):
        if math.comb(n, k) <= max_patterns:
            out.append((k, True, np.array(list(itertools.combinations(range(n), k)), dtype=np.intp)))
        else:
            out.append((k, False, sample_patterns(n, k, samples, gen)))
    return out


def rank_loop(h: np.ndarray, removed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per pattern: full column rank of the reduced H (``matrix_rank``) and its GDOP (``inv``).

    What a user would write; valid for H of full column rank (the effective GDOP is then the (f, alpha)
    block of (H_S^T H_S)^-1). Returns (solvable (P,), gdop (P,), inf where not solvable).
    """
    m = h.shape[1]
    solv = np.zeros(removed.shape[0], dtype=bool)
    gd = np.full(removed.shape[0], np.inf)
    for i, f in enumerate(removed):
        hs = np.delete(h, f, axis=0)
        if np.linalg.matrix_rank(hs) == m:
            c = np.linalg.inv(hs.T @ hs)
            solv[i] = True
            gd[i] = math.sqrt(np.trace(c[:6, :6]))
    return solv, gd


def _worst(solv: np.ndarray, gd: np.ndarray) -> float:
    return float(np.max(gd[solv])) if solv.any() else math.inf


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _since(t0: tuple[float, float]) -> tuple[float, float]:
    return time.perf_counter() - t0[0], time.process_time() - t0[1]


def run_redundancy_benchmark(*, quick: bool = False, stride: int | None = None, repeats: int | None = None,
                             reports: bool = True) -> dict:
    """Time the batched failure analysis against the rank loop on the cube's report patterns.

    Both are timed in CPU time of this process (``time.process_time``; BLAS single-threaded in the bench's
    child processes), which a shared machine disturbs far less than the wall clock; wall times are
    reported beside. The batched timing is the best of ``repeats``, the loop runs once.

    Parameters
    ----------
    quick : bool
        Every 10th pattern of each k (default stride; full: every pattern, about 1.36 million).
    stride : int, optional
        Use every ``stride``-th pattern of each k.
    repeats : int, optional
        Repetitions of the batched timing (default 3) and of the report timings (default 3, quick 1);
        the best is kept.
    reports : bool
        Also time the whole report (:func:`~layout_opt.redundancy.analyse`) of the N = 24 and N = 96
        layouts (else those figures are None).
    """
    stride = stride or (10 if quick else 1)
    report_repeats = repeats or (1 if quick else 3)
    repeats = repeats or 3
    cube = cube_triads()
    model = "12"
    h = observation_matrix(cube, model)
    assert np.linalg.matrix_rank(h) == h.shape[1], "the cube layout must have full column rank under model 12"
    sets = [(k, exact, removed[::stride]) for k, exact, removed in report_patterns(cube, model)]
    n_patterns = sum(r.shape[0] for _, _, r in sets)

    t_batched = (math.inf, math.inf)
    for _ in range(repeats):
        t0 = _clock()
        batched = [evaluate_patterns(cube, model, r) for _, _, r in sets]
        t_batched = min(t_batched, _since(t0), key=lambda t: t[1])
    t0 = _clock()
    loop = [rank_loop(h, r) for _, _, r in sets]
    t_loop = _since(t0)

    per_k = []
    agree = True
    for (k, exact, r), b, (ls, lg) in zip(sets, batched, loop, strict=True):
        wb, wl = _worst(b.solvable, b.gdop), _worst(ls, lg)
        same = (bool(np.array_equal(b.solvable, ls))
                and bool(np.allclose(b.gdop[ls], lg[ls], rtol=1e-9, atol=0.0))
                and (wb == wl or (math.isfinite(wb) and abs(wb - wl) <= 1e-9 * wl)))
        agree &= same
        per_k.append({"k": k, "exact": exact, "patterns": int(r.shape[0]), "solvable_batched": int(b.solvable.sum()),
                      "solvable_loop": int(ls.sum()), "worst_gdop_batched": wb if math.isfinite(wb) else None,
                      "worst_gdop_loop": wl if math.isfinite(wl) else None, "direct": int(b.direct.sum()),
                      "agree": same})

    report_times: dict = {}
    if reports:
        for lay in (cube, sphere_triads(32)):
            mdl = model if lay.n == 24 else default_model(lay)
            best = (math.inf, math.inf)
            for _ in range(report_repeats):
                t0 = _clock()
                data, _ = analyse(lay, mdl)
                best = min(best, _since(t0), key=lambda t: t[0])
            report_times[str(lay.n)] = {
                "layout": lay.name, "model": mdl, "wall_s": best[0], "cpu_s": best[1],
                "tolerates": data["tolerates"], "patterns_exact": data["patterns"]["exact"],
                "patterns_sampled": data["patterns"]["sampled"], "samples_per_k": data["patterns"]["samples_per_k"]}
    return {
        "layout": cube.name, "model": model, "n": cube.n, "quick": bool(quick), "stride": stride,
        "repeats": repeats, "patterns": n_patterns, "ks": len(sets), "clock": "process_time",
        "batched_s": t_batched[1], "loop_s": t_loop[1], "batched_wall_s": t_batched[0], "loop_wall_s": t_loop[0],
        "batched_us_per_pattern": 1e6 * t_batched[1] / n_patterns, "loop_us_per_pattern": 1e6 * t_loop[1] / n_patterns,
        "redundancy_speedup_vs_rank_loop": t_loop[1] / t_batched[1],
        "redundancy_speedup_vs_rank_loop_wall": t_loop[0] / t_batched[0],
        "agree": bool(agree), "per_k": per_k,
        "redundancy_report_s_n24": report_times["24"]["wall_s"] if reports else None,
        "redundancy_report_s_n96": report_times["96"]["wall_s"] if reports else None,
        "reports": report_times,
        "targets": {"speedup_vs_rank_loop": TARGET_SPEEDUP, "report_s_n96": TARGET_REPORT_S_N96},
    }


def memory_probe(*, quick: bool = False) -> None:
    """A re-run for the memory figures: the N = 96 report (quick: the cube's, 2000 patterns per sampled k)."""
    if quick:
        analyse(cube_triads(), "12", pattern_samples=2000)
    else:
        lay = sphere_triads(32)
        analyse(lay, default_model(lay))
