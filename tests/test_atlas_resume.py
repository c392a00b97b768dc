"""An atlas run killed half-way (SIGKILL, a real subprocess) resumes from its cache: no finished cell is
computed again, and the final table is that of an uninterrupted run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

from layout_opt.atlas import run
from layout_opt.atlas.report import table_csv
from layout_opt.config.atlas import atlas_from_mapping

ROOT = Path(__file__).resolve().parents[1]
SPEC = {
    "name": "resume",
    "base": {"size": 0.035, "objective": "gdop"},
    "search": {"starts": 2, "seed": 5, "extra_starts": 0},
    "families": [{"label": "free", "set": {"units": "single", "axes": "free", "model": "6"},
                  "n": {"from": 6, "to": 11}}],
}


def _strip(text: str) -> list[list[str]]:
    rows = [line.split(",") for line in text.splitlines()]
    keep = [i for i, c in enumerate(rows[0]) if c != "time_s"]
    return [[r[i] for i in keep] for r in rows]


def test_a_killed_run_resumes_without_recomputing_and_equals_an_uninterrupted_run(tmp_path):
    path = tmp_path / "resume.yaml"
    path.write_text(yaml.safe_dump(SPEC))
    out = tmp_path / "out"
    cache = out / "cache"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "layout_opt", "atlas", str(path), "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        t0 = time.monotonic()
        while len(list(cache.glob("*.json"))) < 2:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() - t0 < 180, "no cell finished in time"
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    done = {p.name: p.stat().st_mtime_ns for p in cache.glob("*.json")}
    assert 2 <= len(done) < 6, f"not killed half-way: {len(done)} of 6 cells on disk"
    assert not (out / "table.csv").exists()  # the report is written only by a finished run
    second = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert f"({6 - len(done)} computed" in second.stdout and f"{len(done)} from the cache" in second.stdout
    assert {p.name: p.stat().st_mtime_ns for p in cache.glob("*.json") if p.name in done} == done
    assert len(list(cache.glob("*.json"))) == 6
    uninterrupted = run(atlas_from_mapping(SPEC))
    assert _strip((out / "table.csv").read_text()) == _strip(table_csv(uninterrupted.results))
