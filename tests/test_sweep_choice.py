"""Sweeps choose inline execution when the work is too small to pay for worker start-up (workers="auto")."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from layout_opt.cli.main import main
from layout_opt.sweep import choose_execution, estimate_task_s, run_sweep, sweep_from_mapping

ROOT = Path(__file__).resolve().parents[1]
TINY = {
    "name": "tiny",
    "description": "two tiny problems",
    "base": {"name": "b", "n": 6, "size": 0.02, "units": "single", "axes": "free", "model": "6"},
    "solver": {"name": "ipopt", "starts": 2, "seed": 1},
    "families": [{"label": "free", "n": [6, 9]}],
}


def test_small_sweeps_run_inline_and_large_ones_on_a_pool():
    tasks = sweep_from_mapping(TINY).tasks
    w, why = choose_execution(tasks, 2)
    assert w == 1 and why.startswith("inline")
    # the same problems made large: 40 starts at N = 96 each is far above the pool's start-up
    big = [replace(t, starts=40, problem=replace(t.problem, n=96)) for t in tasks]
    assert estimate_task_s(big[0]) > 100 * estimate_task_s(tasks[0])
    w, why = choose_execution(big, 2)
    assert w == 2 and why.startswith("process pool of 2 workers")
    assert choose_execution(big, 1)[0] == 1  # one core: never a pool


def test_auto_records_the_choice_and_keeps_the_rows():
    spec = sweep_from_mapping(TINY)
    auto = run_sweep(spec, workers="auto")
    inline = run_sweep(spec, workers=1)
    assert auto.executor == "inline" and auto.execution.startswith("inline: estimated work")
    assert [(r.name, r.gdop) for r in auto.rows] == [(r.name, r.gdop) for r in inline.rows]
    with pytest.raises(ValueError, match="auto"):
        run_sweep(spec, workers="many")


def test_cli_prints_and_records_the_choice(tmp_path, capsys):
    path = tmp_path / "tiny.yaml"
    path.write_text(json.dumps(TINY), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out)]) == 0
    cap = capsys.readouterr()
    assert "sweep execution: inline" in cap.err
    data = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    assert data["executor"] == "inline" and data["execution"].startswith("inline: estimated work")
    assert main(["sweep", str(path), "--out", str(tmp_path / "o2"), "--workers", "zero"]) == 2
