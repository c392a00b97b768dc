"""Failures found by the hostile campaign (``tools/hostile_campaign.py``, issue 13), each pinned with a real file.

Each test makes any computation raise (the old code computed first and checked later, or not at all), so
on the old code it fails fast with exit 3 or a changed file instead of running for minutes.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from layout_opt.cli.main import main
from layout_opt.config.common import MAX_DESIGN_N

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
PAPER = PROBLEMS / "layouts" / "paper-spherical-12.yaml"
SMALL = """name: big
n: {n}
size: 0.035
mount: sphere
units: single
axes: tangent
model: "6"
objective: gdop
solver: {{name: ipopt, starts: 1, seed: 0}}
"""


def _tree(d: Path) -> dict:
    return {p.relative_to(d).as_posix(): (p.read_bytes() if p.is_file() else None) for p in sorted(d.rglob("*"))}


@pytest.fixture
def no_computation(monkeypatch):
    """Any solver start, front, sweep task or study raises: a command that gets that far fails the test."""
    def boom(*a, **k):
        raise AssertionError("the command computed before refusing its input")

    from layout_opt import problem as problem_mod
    from layout_opt.studies import crb as crb_study

    monkeypatch.setattr(problem_mod.DesignProblem, "subproblems", boom)
    monkeypatch.setattr(crb_study, "run", boom)


def _one_line(capsys, *needles: str) -> str:
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("layout-opt: error: "), err
    for n in needles:
        assert n in err, err
    return err


# -- crb-study checked neither --out nor --workers before its minutes of computation -------------------------

def test_crb_study_refuses_a_users_directory_before_computing(tmp_path, capsys, no_computation):
    proj = tmp_path / "proj"
    proj.mkdir()
    (proj / "notes.md").write_text("the user's notes\n")
    before = _tree(proj)
    assert main(["crb-study", "--out", str(proj)]) == 2
    _one_line(capsys, "not a layout-opt result directory")
    assert _tree(proj) == before


@pytest.mark.parametrize("kind", ["file", "symlink", "dot"])
def test_crb_study_refuses_files_links_and_dot(tmp_path, capsys, monkeypatch, no_computation, kind):
    target = tmp_path / "f.txt"
    target.write_text("precious\n")
    if kind == "symlink":
        (tmp_path / "link").symlink_to(target)
        out = str(tmp_path / "link")
    elif kind == "dot":
        monkeypatch.chdir(tmp_path)
        out = "."
    else:
        out = str(target)
    assert main(["crb-study", "--out", out]) == 2
    _one_line(capsys, "--out")
    assert target.read_text() == "precious\n"


def test_crb_study_caps_workers_at_the_cores(tmp_path, capsys, no_computation):
    n = len(os.sched_getaffinity(0)) + 1
    assert main(["crb-study", "--workers", str(n), "--out", str(tmp_path / "new")]) == 2
    _one_line(capsys, f"{n} worker processes", "--force-workers")


# -- export --out onto a directory crashed (exit 3), onto a symlink replaced the link -----------------------

@pytest.mark.parametrize("fmt", ["csv", "json", "mat"])
def test_export_refuses_a_directory_a_symlink_and_a_path_under_a_file(tmp_path, capsys, fmt):
    precious = tmp_path / f"precious.{fmt}"
    precious.write_text("precious\n")
    folder = tmp_path / "folder"
    folder.mkdir()
    (folder / "notes.md").write_text("notes\n")
    link = tmp_path / f"link.{fmt}"
    link.symlink_to(precious)
    for target, needle in ((folder, "is a directory"), (link, "symbolic link"),
                           (Path(str(precious) + "/x"), "is not a directory")):
        assert main(["export", str(PAPER), "--format", fmt, "--out", str(target)]) == 2
        _one_line(capsys, needle)
    assert precious.read_text() == "precious\n"
    assert link.is_symlink() and os.readlink(link) == str(precious)
    assert _tree(folder) == {"notes.md": b"notes\n"}


def test_export_refuses_a_read_only_place_and_still_writes_a_file(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["export", str(PAPER), "--format", "csv", "--out", str(ro / "x.csv")]) == 2
        _one_line(capsys, "read-only")
    finally:
        ro.chmod(0o755)
    out = tmp_path / "new" / "x.csv"
    assert main(["export", str(PAPER), "--format", "csv", "--out", str(out)]) == 0
    assert "A12" in out.read_text()


# -- very large N: one line up front, naming the supported size and the estimated time ----------------------

@pytest.mark.parametrize("n", [2000, 10000])
def test_optimize_refuses_very_large_n_up_front(tmp_path, capsys, no_computation, n):
    f = tmp_path / "big.yaml"
    f.write_text(SMALL.format(n=n))
    assert main(["optimize", str(f), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = _one_line(capsys, f"{f}: n: N = {n} accelerometers: optimize supports at most N = {MAX_DESIGN_N}",
                    "per start here")
    assert "days" in err
    assert not (tmp_path / "o").exists()


def test_pareto_and_sweep_refuse_very_large_n_up_front(tmp_path, capsys, no_computation):
    f = tmp_path / "front.yaml"
    f.write_text(SMALL.format(n=12) + "pareto: {objectives: [gdop, n], values: [6, 2000], starts: 1, seed: 0}\n")
    assert main(["pareto", str(f), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _one_line(capsys, "pareto.values", "N = 2000 accelerometers: pareto supports at most")
    base = tmp_path / "base.yaml"
    base.write_text(SMALL.format(n=12))
    s = tmp_path / "sweep.yaml"
    s.write_text(f"name: big-sweep\nbase: {base}\nsolver: {{name: ipopt, starts: 1, seed: 0}}\n"
                 "families:\n  - label: a\n    set: {units: single}\n    n: [12, 5000]\n")
    assert main(["sweep", str(s), "--out", str(tmp_path / "s"), "--quiet"]) == 2
    _one_line(capsys, "families[a].n", "N = 5000 accelerometers: sweep supports at most")


def test_the_largest_committed_design_is_within_the_limit():
    from layout_opt.config.problem import load_problem_file

    ns = [load_problem_file(p)[0].n for p in PROBLEMS.glob("*.yaml") if "sensitivity" not in p.name]
    assert max(ns) <= MAX_DESIGN_N, ns


def test_campaign_summary_is_committed_with_every_category():
    data = json.loads((ROOT / "results" / "reliability" / "campaign.json").read_text())
    assert data["total"]["tried"] >= 300
    assert {"outdir", "yaml", "values", "flags", "degenerate", "defaults", "signals", "concurrent", "kill9",
            "large_n"} <= set(data["categories"])


# -- counts typed on the command line: a 400-digit --starts crashed (OverflowError), sweep had no worker cap ---

def test_huge_starts_on_the_command_line_are_one_line(tmp_path, capsys, no_computation):
    f = tmp_path / "p.yaml"
    f.write_text(SMALL.format(n=6))
    assert main(["optimize", str(f), "--starts", "9" * 400, "--out", str(tmp_path / "o")]) == 2
    _one_line(capsys, "--starts: expected at most 1,000,000")
    front = tmp_path / "front.yaml"
    front.write_text(SMALL.format(n=6) + "pareto: {objectives: [gdop, n], values: [6, 8], starts: 1, seed: 0}\n")
    assert main(["pareto", str(front), "--starts", "9" * 400, "--out", str(tmp_path / "f")]) == 2
    _one_line(capsys, "--starts: expected at most 1,000,000")


def test_sweep_caps_workers_at_the_cores(tmp_path, capsys, no_computation):
    base = tmp_path / "base.yaml"
    base.write_text(SMALL.format(n=6))
    s = tmp_path / "sweep.yaml"
    s.write_text(f"name: w\nbase: {base}\nsolver: {{name: ipopt, starts: 1, seed: 0}}\n"
                 "families:\n  - label: a\n    set: {units: single}\n    n: [6]\n")
    n = len(os.sched_getaffinity(0)) + 1
    assert main(["sweep", str(s), "--workers", str(n), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _one_line(capsys, f"{n} worker processes", "--force-workers")


def test_sensitivity_samples_flag_has_the_files_limit(capsys, monkeypatch):
    """``--samples 10000000000000`` was accepted and ran the Monte-Carlo (a silent hang); the file's
    ``samples`` was already capped at 10^8."""
    import layout_opt.cli.sensitivity as cli_sens

    def boom(*a, **k):
        raise AssertionError("the Monte-Carlo ran")

    monkeypatch.setattr(cli_sens, "monte_carlo", boom)
    prob = PROBLEMS / "sensitivity-paper.yaml"
    assert main(["sensitivity", str(PAPER), "--problem", str(prob), "--samples", "10000000000000"]) == 2
    _one_line(capsys, "--samples: expected an integer 2 .. 100,000,000")


@pytest.mark.parametrize("flag, values", [("--omega", ["1e308", "1e308", "0"]), ("--alpha", ["1e7", "0", "0"])])
def test_crb_refuses_rates_whose_squares_overflow(capsys, flag, values):
    """``--omega 1e308 1e308 0`` printed RuntimeWarnings and a report of inf / nan, exit 0."""
    extra = [] if flag == "--omega" else ["--omega", "1", "0", "0"]
    assert main(["crb", str(PAPER), flag, *values, *extra]) == 2
    _one_line(capsys, f"{flag}: expected a magnitude of at most 1e+06")


@pytest.mark.parametrize("n, needle", [("100000", "N = 100000 accelerometers: isolability supports at most"),
                                       ("9-999999999999", "--n / --angles: expected lists like 9-18")])
def test_isolability_refuses_huge_counts_up_front(tmp_path, capsys, monkeypatch, n, needle):
    """``--n 100000`` went straight into the optimiser (a silent hang); a huge range built a list first."""
    import layout_opt.isolability as iso

    def boom(*a, **k):
        raise AssertionError("the study ran")

    monkeypatch.setattr(iso, "price_of_isolability", boom)
    assert main(["isolability", "--n", n, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    _one_line(capsys, needle)
