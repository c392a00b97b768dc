"""Progress on stderr and what the commands print: a bar on a terminal, a line every few seconds when piped
(real subprocesses with stderr to a pipe), each weighted term, starts at the best value, exact enumeration."""

from __future__ import annotations

import dataclasses
import io
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

from layout_opt.cli.progress import Progress, format_seconds

ROOT = Path(__file__).resolve().parent.parent


def _env(**extra) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["MPLBACKEND"] = "Agg"
    env.update(extra)
    return env


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_progress_lines_when_not_a_terminal():
    out, clock = io.StringIO(), _Clock()
    p = Progress(4, "job", unit="items", stream=out, interval=5.0, tty=False, clock=clock, heartbeat=False)
    clock.t = 2.0
    p.update(1)  # 2 s: not yet
    assert out.getvalue() == ""
    clock.t = 6.0
    p.update(2, note="best 1.5")
    assert out.getvalue() == "job: 2/4 items (50%), 6 s elapsed, ETA 6 s; best 1.5\n"
    clock.t = 7.0
    p.update(3)  # 1 s after the last line: silent
    clock.t = 12.0
    p.update(4)
    p.close()
    lines = out.getvalue().splitlines()
    assert lines[1] == "job: 4/4 items (100%), 12 s elapsed; best 1.5"
    assert lines[2] == "job: 4/4 items done in 12 s"


def test_progress_short_run_is_silent_and_quiet_prints_nothing():
    out, clock = io.StringIO(), _Clock()
    with Progress(3, "job", stream=out, tty=False, clock=clock, heartbeat=False) as p:
        for k in range(3):
            clock.t += 0.5
            p.update(k + 1)
    assert out.getvalue() == ""
    out = io.StringIO()
    with Progress(3, "job", stream=out, tty=True, enabled=False, heartbeat=False) as p:
        p.update(3)
    assert out.getvalue() == ""


def test_progress_bar_on_a_terminal_has_an_eta():
    out, clock = io.StringIO(), _Clock()
    p = Progress(10, "optimize", unit="starts", stream=out, tty=True, clock=clock, heartbeat=False)
    clock.t = 3.0
    p.update(3, note="best 1.22")
    assert out.getvalue().startswith("\roptimize [#######")
    assert "3/10 starts" in out.getvalue() and "ETA 7 s" in out.getvalue() and "best 1.22" in out.getvalue()
    p.close()
    assert out.getvalue().endswith("\n")
    assert format_seconds(187) == "3 min 07 s" and format_seconds(3725) == "1 h 02 min"


def test_progress_prints_lines_to_a_pipe_from_a_real_subprocess():
    """A real process with stderr to a pipe: lines (no carriage returns), an ETA, the closing line; the
    heartbeat writes a line while one item runs longer than the interval."""
    code = textwrap.dedent("""
        import time
        from layout_opt.cli.progress import Progress
        with Progress(3, "demo", unit="items", interval=0.3) as p:
            p.update(1)
            time.sleep(1.6)       # one long item: the heartbeat speaks
            p.update(2)
            p.update(3)
        print("stdout untouched")
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "stdout untouched\n"
    lines = proc.stderr.splitlines()
    assert "\r" not in proc.stderr
    assert any(ln.startswith("demo: 1/3 items") and "ETA" in ln for ln in lines), lines
    assert lines[-1].startswith("demo: 3/3 items done in"), lines


def test_optimize_shows_progress_when_piped(tmp_path, capsys, monkeypatch):
    """The old bar was drawn on a terminal only: a piped run (here: captured stderr) printed no progress."""
    from layout_opt.cli.main import main

    monkeypatch.setenv("LAYOUT_OPT_PROGRESS_INTERVAL", "0")
    prob = str(ROOT / "problems" / "paper-sphere-dual-12-model6.yaml")
    assert main(["optimize", prob, "--starts", "2", "--out", str(tmp_path / "a")]) == 0
    cap = capsys.readouterr()
    assert "optimize: 1/2 starts (50%)" in cap.err and "optimize: 2/2 starts done in" in cap.err
    assert "2 of 2 starts at the best value" in cap.out


def test_isolability_shows_progress_when_piped(tmp_path, capsys, monkeypatch):
    from layout_opt.cli.main import main

    monkeypatch.setenv("LAYOUT_OPT_PROGRESS_INTERVAL", "0")
    assert main(["isolability", "--n", "9", "--angles", "70", "--starts", "1", "--out", str(tmp_path / "iso")]) == 0
    err = capsys.readouterr().err
    assert "isolability: 1/2 cells" in err and "isolability: 2/2 cells done in" in err


def test_pareto_shows_progress_when_piped(tmp_path, capsys, monkeypatch):
    from layout_opt.cli.main import main

    monkeypatch.setenv("LAYOUT_OPT_PROGRESS_INTERVAL", "0")
    problem = tmp_path / "front.yaml"
    problem.write_text("name: tiny-front\nn: 7\nsize: 0.035\nmount: sphere\nunits: single\naxes: tangent\n"
                       "model: '6'\nobjective: gdop\nsolver: {name: ipopt, starts: 1, seed: 0}\n"
                       "pareto: {objectives: [gdop, n], values: [6, 7], starts: 1, seed: 0}\n")
    assert main(["pareto", str(problem), "--out", str(tmp_path / "f")]) == 0
    err = capsys.readouterr().err
    assert "pareto: 1/2 points (50%)" in err and "last n = 6" in err
    assert "pareto: 2/2 points done in" in err


# -- what optimize and sensitivity print ----------------------------------------------------------------------
def _committed(name):
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_figures import committed_result

    return committed_result(name)


def test_summary_of_exact_enumeration_names_the_selections():
    from layout_opt.cli.optimize import _summary

    res = _committed("sites-housing-8")
    text = _summary(res, {"references": []}, Path("out"))
    assert f"solver: exact enumeration of {res.facts['selections_evaluated']} selections in" in text
    assert "1/1 starts" not in text and "start 0" not in text


def test_summary_says_how_many_starts_reached_the_best_value_and_each_weighted_term():
    from layout_opt.cli.optimize import _summary

    res = _committed("sphere-constrained-10")
    text = _summary(res, {"references": []}, Path("out"))
    assert "4 of 4 starts within 1e-06 of the bound; 4 of 4 starts at the best value" in text
    prob = dataclasses.replace(res.problem, objective=(("gdop", 1.0), ("w_gdop", 0.5)))
    starts = tuple(dataclasses.replace(s, objective=s.indices["gdop"] ** 2 + 0.5 * s.indices["w_gdop"] ** 2)
                   for s in res.starts)
    best = min(starts, key=lambda s: s.objective)
    res = dataclasses.replace(res, problem=prob, starts=starts, best=best, bound=None, gap=None, certified=False)
    text = _summary(res, {"references": []}, Path("out"))
    g, w = best.indices["gdop"], best.indices["w_gdop"]
    assert (f"weighted objective = sum of weight x term^2 = {best.objective:.9g}: gdop {g:.6g} (weight 1, "
            f"contributes {g * g:.6g}), w_gdop {w:.6g} (weight 0.5, contributes {0.5 * w * w:.6g})") in text
    assert "no closed-form bound for this objective; 4 of 4 starts at the best value" in text


def test_sensitivity_prints_the_optimisers_scalar(capsys):
    from layout_opt.cli.main import main
    from layout_opt.config.layout_file import load_layout
    from layout_opt.config.sensitivity import load_sensitivity_file
    from layout_opt.terms import TERMS, TermContext

    layout_file = ROOT / "problems" / "layouts" / "paper-spherical-12.yaml"
    problem = ROOT / "problems" / "sensitivity-paper.yaml"
    assert main(["sensitivity", str(layout_file), "--problem", str(problem), "--samples", "50"]) == 0
    out = capsys.readouterr().out
    spec, _ = load_sensitivity_file(problem)
    lay = load_layout(layout_file)
    value = TERMS["sensitivity"].value(lay, TermContext(model="9", size=lay.size, n=lay.n, sensitivity=spec.to_setup()))
    line = next(ln for ln in out.splitlines() if ln.startswith("objective term 'sensitivity'"))
    assert f"= {value:.5g} m/s^2 (first order, model 9)" in line
    assert math.isclose(float(line.split("= ")[1].split(" ")[0]), value, rel_tol=1e-4)

