"""Result-directory swaps are atomic: concurrent writers (real processes) never fail, the directory never
disappears and ends complete, a user's file survives every swap; kill -9 leftovers are cleaned up."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from layout_opt import io
from layout_opt.io import MANIFEST, atomic_directory, clean_stale_temporaries, read_manifest

ROOT = Path(__file__).resolve().parents[1]
FILES = ["f0.txt", "f1.txt", "f2.txt", "f3.txt", "sub/g.txt"]

WRITER = """
import sys
import time
from pathlib import Path
import layout_opt.io as io
target, tag, n, exchange = Path(sys.argv[1]), sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1"
FILES = sys.argv[5:]
if not exchange:
    io._renameat2 = None  # the lock-file fallback: two renames under the lock
while not (target.parent / "go").exists():  # all three start together
    time.sleep(0.005)
for i in range(n):
    token = f"{tag}-{i}"
    with io.atomic_directory(target, command="race") as tmp:
        for name in FILES:
            (tmp / name).parent.mkdir(exist_ok=True)
            (tmp / name).write_text(token)
print("ok", n)
"""

SLEEPER = """
import sys, time
from pathlib import Path
import layout_opt.io as io
with io.atomic_directory(Path(sys.argv[1]), command="sleeper") as tmp:
    (tmp / "half.txt").write_text("half")
    print("inside", flush=True)
    time.sleep(60)
"""


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def _race(tmp_path: Path, *, exchange: bool, n: int = 100) -> int:
    """Three writer processes, n swaps each, and this process watching; returns how often OUT was missing."""
    out = tmp_path / "res"
    with atomic_directory(out, command="race") as tmp:
        (tmp / "f0.txt").write_text("seed")
    (out / "notes.md").write_text("the user's notes\n")
    mode = "1" if exchange else "0"
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, str(out), f"w{k}", str(n), mode, *FILES], env=_env(),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for k in range(3)]
    time.sleep(0.3)
    (tmp_path / "go").touch()
    missing = 0
    while any(p.poll() is None for p in procs):
        missing += not out.is_dir()
    for p in procs:
        stdout, stderr = p.communicate(timeout=60)
        assert p.returncode == 0 and stdout.strip() == f"ok {n}", stderr
    tree = {f: (out / f).read_text() for f in FILES}
    assert len(set(tree.values())) == 1 and next(iter(tree.values())).endswith(f"-{n - 1}")  # one whole run
    assert (out / "notes.md").read_text() == "the user's notes\n"
    assert read_manifest(out)["files"] == sorted(FILES)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == sorted(
        [*FILES, MANIFEST, "notes.md"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["go", "res"]  # no temporaries, no lock file
    return missing


@pytest.mark.skipif(io._renameat2 is None, reason="renameat2 not available (not Linux / old glibc)")
def test_concurrent_writers_with_atomic_exchange(tmp_path):
    assert _race(tmp_path, exchange=True) == 0  # never a moment without the directory


def test_concurrent_writers_with_the_lock_fallback(tmp_path):
    _race(tmp_path, exchange=False, n=60)  # two renames under the lock: writers never fail, the result is whole


def test_kill_9_leftovers_are_cleaned_and_live_ones_kept(tmp_path):
    out = tmp_path / "res"
    with atomic_directory(out, command="t") as tmp:
        (tmp / "result.json").write_text("complete")
    procs = [subprocess.Popen([sys.executable, "-c", SLEEPER, str(out)], env=_env(), stdout=subprocess.PIPE,
                              text=True) for _ in range(2)]
    try:
        for p in procs:
            assert p.stdout.readline().strip() == "inside"
        temps = {p.pid: [t for t in tmp_path.iterdir() if t.name.startswith(f".res.tmp-{p.pid}-")] for p in procs}
        assert all(len(v) == 1 for v in temps.values())
        dead, alive = procs
        dead.send_signal(signal.SIGKILL)
        dead.wait(timeout=30)
        assert temps[dead.pid][0].is_dir()  # kill -9 leaves it behind ...
        with atomic_directory(out, command="t") as tmp:  # ... and the next write of the same directory removes it
            (tmp / "result.json").write_text("next")
        assert not temps[dead.pid][0].exists()
        assert temps[alive.pid][0].is_dir()  # a running writer's temporary is left alone
        assert (out / "result.json").read_text() == "next"
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
            p.wait(timeout=30)
            p.stdout.close()
    assert clean_stale_temporaries(out) == temps[alive.pid]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["res"]
