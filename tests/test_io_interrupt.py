"""Ctrl-C (a real SIGINT to a real ``layout-opt optimize``) never replaces a complete result with a partial one:
the partial result goes to ``<out>.partial/``, the CLI says where, ``<out>`` stays byte for byte as it was."""

from __future__ import annotations

import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

from layout_opt.io import MANIFEST, atomic_directory, read_manifest

ROOT = Path(__file__).resolve().parents[1]

# Six dual-axis units on a sphere with NLopt's SLSQP: a few ms per start; the run is far from done when we stop it.
PROBLEM = """name: sig-small
n: 6
size: 0.02
mount: sphere
units: dual
axes: tangent
model: "6"
objective: gdop
solver: {name: "nlopt:LD_SLSQP", starts: 100000, seed: 0}
"""


def _tree(d: Path) -> dict[str, bytes]:
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def test_sigint_writes_the_partial_result_beside_the_complete_one(tmp_path):
    (tmp_path / "p.yaml").write_text(PROBLEM)
    out = tmp_path / "res"
    with atomic_directory(out, command="optimize") as tmp:  # an earlier, complete result
        (tmp / "result.json").write_text(json.dumps({"partial": False, "note": "complete earlier run"}))
        (tmp / "layout.yaml").write_text("name: earlier\n")
    (out / "notes.md").write_text("the user's notes\n")
    before = _tree(out)

    master, slave = pty.openpty()  # stderr on a terminal: the progress bar shows when a start has finished
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc = subprocess.Popen([sys.executable, "-m", "layout_opt", "optimize", str(tmp_path / "p.yaml"), "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=slave, env=env, text=True)
    os.close(slave)
    err = ""
    deadline = time.monotonic() + 120
    try:
        while not re.search(r"\] [1-9]\d*/100000 starts", err):
            assert time.monotonic() < deadline, err
            ready, _, _ = select.select([master], [], [], 5)
            if ready:
                err += os.read(master, 4096).decode(errors="replace")
            assert proc.poll() is None, err
        proc.send_signal(signal.SIGINT)
        stdout, _ = proc.communicate(timeout=60)
        while select.select([master], [], [], 0.5)[0]:
            err += os.read(master, 4096).decode(errors="replace")
    except OSError:  # EIO: the terminal's other end closed
        pass
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(master)
    assert proc.returncode == 130, err
    assert _tree(out) == before  # the complete result (and the notes) untouched
    partial = tmp_path / "res.partial"
    data = json.loads((partial / "result.json").read_text())
    assert data["partial"] is True and 1 <= len(data["starts"]) < 100000
    assert read_manifest(partial)["command"] == "optimize" and (partial / MANIFEST).is_file()
    assert f"written to {partial}/" in err and f"{out} left as it was" in err
    assert "Traceback" not in err
    assert f"written: {partial}/result.json" in stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "res", "res.partial"]
