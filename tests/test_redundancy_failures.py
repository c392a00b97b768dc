"""Failure analysis by the parity criterion (layout_opt.redundancy.failures) against the reference (an SVD
of every reduced H, the algorithm before the parity kernel: ``method="direct"``), the plain rank loop a
user would write, brute force through evaluate_model, and the reliability issue's cases."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from layout_opt.benchmarks.redundancy import cube_triads, rank_loop
from layout_opt.cli.main import main
from layout_opt.config.layout_file import load_layout
from layout_opt.model import MODELS, Layout, evaluate_model, observation_matrix
from layout_opt.redundancy import (
    FailureAnalysis,
    Motion,
    analyse,
    evaluate_patterns,
    failure_analysis,
    remove_sensors,
    report_text,
    sample_patterns,
)
from layout_opt.redundancy import failures as F

ROOT = Path(__file__).resolve().parents[1]
LAYOUTS = sorted((ROOT / "problems" / "layouts").glob("*.yaml"))


def _close(a: float, b: float, rtol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rtol * abs(b)


def assert_same_analysis(a: FailureAnalysis, b: FailureAnalysis) -> None:
    """Same counts, worst patterns, tolerated failures; worst GDOP to 1e-9, the mean to 1e-9 (plus the
    rounding of ill-conditioned patterns, ~ eps cond(H_S)^2 <= 1e-13 GDOP^2 relative)."""
    assert (a.model, a.names, a.identifiable, a.tolerates, a.k_max) == (b.model, b.names, b.identifiable,
                                                                        b.tolerates, b.k_max)
    assert _close(a.gdop, b.gdop, 1e-12)
    assert len(a.counts) == len(b.counts)
    for x, y in zip(a.counts, b.counts, strict=True):
        assert (x.k, x.total, x.evaluated, x.exact, x.solvable, x.motion_solvable, x.worst_pattern) == (
            y.k, y.total, y.evaluated, y.exact, y.solvable, y.motion_solvable, y.worst_pattern), (x, y)
        assert _close(x.worst_gdop, y.worst_gdop, 1e-9), (x.k, x.worst_gdop, y.worst_gdop)
        tol = 1e-9 + (1e-13 * x.worst_gdop**2 if math.isfinite(x.worst_gdop) else 0.0)
        assert _close(x.mean_gdop, y.mean_gdop, tol), (x.k, x.mean_gdop, y.mean_gdop)


def assert_same_patterns(layout: Layout, model: str, removed: np.ndarray) -> np.ndarray:
    a = evaluate_patterns(layout, model, removed)
    b = evaluate_patterns(layout, model, removed, method="direct")
    np.testing.assert_array_equal(a.solvable, b.solvable)
    np.testing.assert_array_equal(a.motion_solvable, b.motion_solvable)
    s = b.solvable & np.isfinite(b.gdop)
    np.testing.assert_array_equal(np.isfinite(a.gdop[b.solvable]), np.isfinite(b.gdop[b.solvable]))
    err = np.abs(a.gdop[s] - b.gdop[s]) / b.gdop[s]
    assert np.all(err <= 1e-9 + 1e-13 * b.gdop[s] ** 2), err.max(initial=0.0)
    return a.direct


# ------------------------------------------------------------------------------------------------
# against the reference
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("path", [p for p in LAYOUTS if load_layout(p).n <= 12], ids=lambda p: p.stem)
@pytest.mark.parametrize("model", list(MODELS))
def test_committed_layouts_equal_the_reference(path, model):
    """Every k of every committed layout with N <= 12 (octa-triads-18: the regeneration test compares its
    committed numbers, written by the reference before the parity kernel existed)."""
    lay = load_layout(path)
    assert_same_analysis(failure_analysis(lay, model), failure_analysis(lay, model, method="direct"))


@pytest.mark.parametrize("model", list(MODELS))
def test_octa_triads_patterns_equal_the_reference(model):
    lay = load_layout(ROOT / "problems" / "layouts" / "octa-triads-18.yaml")
    for k in range(1, lay.n - 5):
        assert_same_patterns(lay, model, sample_patterns(lay.n, k, 300, k))


def test_the_checker_rejects_a_doctored_analysis():
    lay = load_layout(ROOT / "problems" / "layouts" / "octa-triads-18.yaml")
    fa = failure_analysis(lay, "12", k_max=2)
    assert_same_analysis(fa, fa)
    c = fa.counts[0]
    assert c.worst_gdop > c.mean_gdop * (1 + 1e-6)
    for bad in (replace(c, worst_gdop=c.mean_gdop), replace(c, solvable=c.solvable - 1),
                replace(c, worst_pattern=(0,))):
        with pytest.raises(AssertionError):
            assert_same_analysis(replace(fa, counts=(bad, *fa.counts[1:])), fa)


def _family(kind: str, seed: int, n: int) -> Layout:
    rng = np.random.default_rng(seed)
    a = 0.04
    if kind == "random":
        p = rng.normal(size=(n, 3))
        p *= a / np.linalg.norm(p, axis=1, keepdims=True) * rng.uniform(0.3, 1.0, (n, 1))
        return Layout(kind, a, p, rng.normal(size=(n, 3)))
    if kind == "triads":  # triaxial units: many exact degeneracies
        pts = rng.normal(size=(n // 3, 3)) * a
        return Layout(kind, a, np.repeat(pts, 3, axis=0), np.tile(np.eye(3), (n // 3, 1)))
    if kind == "lattice":  # positions and axes on a coarse lattice: structural zeros everywhere
        p = rng.integers(-1, 2, size=(n, 3)) * a
        ax = np.eye(3)[rng.integers(0, 3, n)] * rng.choice([-1.0, 1.0], (n, 1))
        return Layout(kind, a, p, ax)
    if kind == "duplicated":  # sensors repeated: parallel parity vectors
        base = _family("random", seed + 1, n // 2 + 1)
        idx = rng.integers(0, base.n, n)
        return Layout(kind, a, base.positions[idx], base.axes[idx])
    p = rng.normal(size=(n, 3)) * a  # planar
    p[:, 2] = 0.0
    return Layout(kind, a, p, rng.normal(size=(n, 3)))


@settings(max_examples=30, deadline=None)
@given(kind=st.sampled_from(["random", "triads", "lattice", "duplicated", "planar"]), seed=st.integers(0, 10**6),
       n=st.integers(9, 14), model=st.sampled_from(list(MODELS)))
def test_random_layouts_equal_the_reference(kind, seed, n, model):
    """Exact enumeration up to 150 patterns per k and seeded samples of 150 beyond: both methods see the
    same patterns."""
    n -= n % 3 if kind == "triads" else 0
    lay = _family(kind, seed, n)
    kw = {"max_patterns": 150, "samples": 150, "rng": seed}
    assert_same_analysis(failure_analysis(lay, model, **kw), failure_analysis(lay, model, method="direct", **kw))


def test_the_rank_loop_agrees_on_the_cube():
    """The plain loop of matrix_rank and inv per pattern (what a user writes) on the bench layout."""
    cube = cube_triads()
    h = observation_matrix(cube, "12")
    for k in (1, 2, 6, 10, 12, 13, 18):
        removed = sample_patterns(cube.n, k, 200, k)
        ev = evaluate_patterns(cube, "12", removed)
        solv, gd = rank_loop(h, removed)
        np.testing.assert_array_equal(ev.solvable, solv)
        np.testing.assert_allclose(ev.gdop[solv], gd[solv], rtol=1e-9)
        assert not ev.direct.any()


def test_near_degenerate_patterns_take_the_reference_path():
    """A cube of triads moved by 1e-5 a: its structural zeros become tiny non-zeros (~1e-10) in the untrusted band,
    which the kernel leaves to the reference (so the two still agree)."""
    cube = cube_triads()
    rng = np.random.default_rng(1)
    lay = cube.replace(positions=cube.positions + 1e-5 * cube.size * rng.normal(size=cube.positions.shape))
    direct = np.concatenate([assert_same_patterns(lay, "12", sample_patterns(lay.n, k, 300, k)) for k in (6, 10, 14)])
    assert direct.any()


def test_pivoted_factorisation_reveals_the_rank():
    """The pivoted LDL^T (the re-run of ambiguous patterns) against eigenvalues, on PSD matrices of known
    rank: the skipped pivots count the null space, the forward solve gives h^T G^+ h."""
    rng = np.random.default_rng(0)
    d, p = 8, 50
    ranks = rng.integers(3, d + 1, p)
    g = np.zeros((d, d, p))
    rhs = rng.normal(size=(2, d, p))
    for i, r in enumerate(ranks):
        a = rng.normal(size=(d, r)) * np.logspace(0, -3, r)
        g[:, :, i] = a @ a.T
        rhs[:, :, i] = (a @ rng.normal(size=(r, 2))).T  # in the range of G
    inv_piv, y, skipped, det, amb = F._ldl_pivoted(g, rhs, 1e-14, 1e-12)
    np.testing.assert_array_equal(skipped.sum(axis=0), d - ranks)
    assert not amb.any()
    quad = np.einsum("ip,qip->qp", inv_piv, y**2)
    for i in range(p):
        ref = np.einsum("qd,de,qe->q", rhs[:, :, i], np.linalg.pinv(g[:, :, i], rcond=1e-10), rhs[:, :, i])
        np.testing.assert_allclose(quad[:, i], ref, rtol=1e-7)
    assert np.all(det[ranks < d] == 0) and np.all(det[ranks == d] > 0)


# ------------------------------------------------------------------------------------------------
# against brute force: evaluate_model on the reduced layout
# ------------------------------------------------------------------------------------------------


def _brute(layout: Layout, model: str, k: int) -> tuple[int, int]:
    need = np.array(evaluate_model(layout, model).identifiable)
    solv = mot = 0
    for f in itertools.combinations(range(layout.n), k):
        ident = np.array(evaluate_model(remove_sensors(layout, f), model).identifiable)
        solv += bool(np.all(ident | ~need))
        mot += bool(np.all(ident[:6]))
    return solv, mot


def _at_the_origin(n: int = 12) -> Layout:
    """Every sensor at one point (the origin): f is identifiable, alpha is not (rank 3 under model 6)."""
    rng = np.random.default_rng(0)
    return Layout("origin", 0.035, np.zeros((n, 3)), rng.normal(size=(n, 3)))


def test_brute_force_counts():
    paper = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    for lay, model in ((paper, "9"), (paper, "12"), (_at_the_origin(), "6")):
        fa = failure_analysis(lay, model)
        for c in fa.counts[:4]:
            assert (c.solvable, c.motion_solvable) == _brute(lay, model, c.k), (lay.name, model, c.k)


# ------------------------------------------------------------------------------------------------
# issue 13, items 9 and 10: layouts that cannot measure the motion; large N
# ------------------------------------------------------------------------------------------------


def test_a_layout_that_does_not_identify_the_motion_tolerates_nothing():
    """All sensors at one point: the reference said "tolerates any 1 failure" and stopped at k = 1."""
    lay = _at_the_origin()
    fa = failure_analysis(lay, "6")
    assert not fa.motion_identifiable and fa.tolerates == 0
    assert evaluate_model(lay, "6").rank == 3
    # the table follows the identifiable unknowns (f) until fewer than 3 readings are left
    assert [c.k for c in fa.counts] == list(range(1, 10))
    assert all(c.all_solvable and c.motion_solvable == 0 for c in fa.counts)  # random axes: any 3 span
    data, _ = analyse(lay, "6")
    assert data["motion_identifiable"] is False and data["tolerates"] == 0
    assert data["not_identifiable"] == list(MODELS["6"].unknowns[3:6])
    text = report_text(data).splitlines()
    assert "does NOT identify (f, alpha)" in text[1]  # said first, right after the name
    assert "tolerates no failure" in report_text(data)


def _nuisance_once() -> Layout:
    """Model 9, N = 10: only the last sensor sees the w_x w_y product, so losing it loses that unknown but
    never (f, alpha)."""
    rng = np.random.default_rng(3)
    pos = rng.normal(size=(10, 3)) * 0.04
    ax = rng.normal(size=(10, 3))
    for i in range(9):  # u_x r_y + u_y r_x = 0
        w = np.array([pos[i, 1], pos[i, 0], 0.0])
        ax[i] -= ax[i] @ w / (w @ w) * w
    return Layout("nuisance-once", 0.04, pos, ax)


def test_tolerates_counts_the_motion_not_the_nuisance():
    lay = _nuisance_once()
    fa = failure_analysis(lay, "9")
    c = fa.counts[0]
    assert (c.solvable, c.motion_solvable, c.evaluated) == (9, 10, 10)
    assert fa.tolerates == 1  # the solvable count (every unknown) would say 0


def test_rank_three_layout_through_the_command(tmp_path, capsys):
    path = tmp_path / "point.yaml"
    rng = np.random.default_rng(0)
    rows = "\n".join(f"  - {{name: S{i}, position: [0.01, 0.02, 0.0], axis: {list(map(float, rng.normal(size=3)))}}}"
                     for i in range(12))
    path.write_text(f"name: point\nsize: 0.035\naccelerometers:\n{rows}\n")
    assert main(["redundancy", str(path), "--model", "6"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    # the first line after the model choice and the name
    assert lines[0].startswith("decoding with model 6") and "does NOT identify (f, alpha)" in lines[2]
    assert "tolerates any" not in out and "tolerates no failure" in out
    assert main(["redundancy", str(path), "--model", "6", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["motion_identifiable"] is False and d["tolerates"] == 0 and d["rank"] == 3


def test_too_many_sensors_are_refused_up_front(tmp_path, capsys):
    path = tmp_path / "big.yaml"
    rows = "\n".join(f"  - {{name: S{i}, position: [{i * 1e-5:.6f}, 0.01, 0.02], axis: [1, 0, 0]}}"
                     for i in range(2001))
    path.write_text(f"name: big\nsize: 0.035\naccelerometers:\n{rows}\n")
    assert main(["redundancy", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "supports at most 2000" in err


def test_progress_on_stderr(capsys):
    paper = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    assert main(["redundancy", paper, "--model", "6", "--progress"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 6 and all(line.startswith("redundancy: paper-spherical-12: failures k = ") for line in err)
    assert "k = 6 of at most 6 (924 patterns, exact)" in err[-1]


@pytest.mark.slow
def test_a_thousand_sensors_run_in_bounded_memory(tmp_path):
    """N = 1000 (the issue's 5 GB in 60 s): finishes with progress on stderr under a 1.5 GB address-space cap."""
    rng = np.random.default_rng(0)
    p = rng.normal(size=(1000, 3))
    p *= 0.035 / np.linalg.norm(p, axis=1, keepdims=True)
    ax = rng.normal(size=(1000, 3))
    rows = "\n".join(f"  - {{name: S{i}, position: {list(map(float, p[i]))}, axis: {list(map(float, ax[i]))}}}"
                     for i in range(1000))
    path = tmp_path / "n1000.yaml"
    path.write_text(f"name: n1000\nsize: 0.035\naccelerometers:\n{rows}\n")
    code = ("import resource, sys; resource.setrlimit(resource.RLIMIT_AS, (3 << 29, 3 << 29)); "
            "from layout_opt.cli.main import main; sys.exit(main(sys.argv[1:]))")
    res = subprocess.run([sys.executable, "-c", code, "redundancy", str(path), "--json"], capture_output=True,
                         text=True, timeout=900, cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]
    d = json.loads(res.stdout)
    assert d["patterns"]["sampled"] > 0 and d["failures"][-1]["k"] == 994
    assert "redundancy: n1000: failures k = " in res.stderr


# ------------------------------------------------------------------------------------------------
# enumeration, sampling, reporting
# ------------------------------------------------------------------------------------------------


def test_sampling_draws_the_reference_patterns_in_any_chunking():
    """The k smallest of N uniform numbers per row, as the reference drew them (argsort of one block)."""
    n, k, count = 24, 7, 1000
    ref = np.sort(np.argsort(np.random.default_rng(5).random((count, n)), axis=1)[:, :k], axis=1)
    np.testing.assert_array_equal(sample_patterns(n, k, count, 5), ref)
    gen = np.random.default_rng(5)
    chunks = np.concatenate(list(F._sample_chunks(gen, n, k, count, 37)))
    np.testing.assert_array_equal(chunks, ref)


def test_exact_and_sampled_split_is_reported():
    paper = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    fa = failure_analysis(paper, "6", max_patterns=300, samples=500, rng=4)
    assert fa.exact_ks == (1, 2, 3) and fa.sampled_ks == (4, 5, 6)  # C(12, 3) = 220 <= 300 < C(12, 4)
    assert fa.exact_patterns == 12 + 66 + 220 and fa.sampled_patterns == 3 * 500
    data, _ = analyse(paper, "6", max_patterns=300, pattern_samples=500, seed=4)
    assert data["patterns"] == {"k_max": 6, "exact": 298, "exact_k": [1, 2, 3], "sampled": 1500,
                                "sampled_k": [4, 5, 6], "samples_per_k": 500, "seed": 4}
    text = report_text(data)
    assert "patterns: 298 enumerated exactly (k = 1-3), 1,500 sampled (k = 4-6, 500 per k, seed 4)" in text
    assert text.count("(sampled 500)") == 3
    assert fa.tolerates == 3  # proved by the exact k only


def test_default_samples_keep_todays_draws_up_to_moderate_n():
    assert F.default_samples(24, 18) == 100_000  # the cube of triads: as before the budget existed
    assert F.default_samples(96, 90) < 10_000  # 32 triads: a few thousand per k
    assert F.default_samples(1000, 994) == F.MIN_SAMPLES


def test_worst_is_the_maximum_over_the_solvable_patterns():
    """An oracle for the reported worst and mean: every pattern of k = 3 of the paper layout, model 6."""
    paper = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    removed = np.array(list(itertools.combinations(range(12), 3)))
    ev = evaluate_patterns(paper, "6", removed, method="direct")
    c = failure_analysis(paper, "6", k_max=3).counts[2]
    assert c.worst_gdop == np.max(ev.gdop[ev.solvable])
    assert c.mean_gdop == pytest.approx(np.mean(ev.gdop[ev.solvable]), rel=1e-12)
    w = int(np.flatnonzero(ev.solvable & (ev.gdop == c.worst_gdop))[0])
    assert c.worst_pattern == tuple(removed[w])


def test_motion_is_the_paper_excitation_with_standard_gravity():
    from layout_opt import sensitivity as sens

    assert Motion().g == (0.0, 0.0, 9.80665)
    f, alpha, w = Motion.paper(25).sample(25)
    ref = sens.with_gravity(sens.sinusoidal_states(steps=25), magnitude=9.80665)
    np.testing.assert_allclose(f, ref.specific_force, atol=1e-12)
    np.testing.assert_allclose(alpha, ref.angular_acceleration, atol=1e-12)
    np.testing.assert_allclose(w, ref.angular_velocity, atol=1e-12)


def test_command_flags_for_the_failure_table(capsys):
    paper = str(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    assert main(["redundancy", paper, "--model", "6", "--k-max", "2", "--max-patterns", "20",
                 "--failure-samples", "30", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [(c["k"], c["evaluated"], c["exact"]) for c in d["failures"]] == [(1, 12, True), (2, 30, False)]
    assert d["patterns"]["samples_per_k"] == 30 and d["tolerates"] == 1
    for argv, message in ((["--failure-samples", "0"], "--failure-samples: expected an integer >= 1, got 0"),
                          (["--k-max", "12"], "--k-max: expected at most N - 1 = 11, got 12")):
        assert main(["redundancy", paper, *argv]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err


def test_patterns_are_validated():
    paper = load_layout(ROOT / "problems" / "layouts" / "paper-spherical-12.yaml")
    for bad in ([[1, 1]], [[0, 12]], [[-1, 2]], [list(range(12))]):
        with pytest.raises(ValueError):
            evaluate_patterns(paper, "6", bad)
