"""The atlas on a real Dask cluster: a scheduler and two workers as processes on 127.0.0.1 (``dask scheduler``,
``dask worker``), a small atlas run against them and compared with the local run, and the cluster stopped."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

try:
    import distributed
except ImportError as exc:  # the `test` extra installs it (CI runs this test): missing is a broken install
    raise ImportError("tests/test_atlas_cluster.py needs dask.distributed: pip install -e '.[test]'") from exc

from layout_opt.atlas import run
from layout_opt.atlas.cache import DirectoryStore
from layout_opt.atlas.report import table_csv
from layout_opt.cli.main import main
from layout_opt.config.atlas import atlas_from_mapping

#: the cluster's processes must be gone this many seconds after the test asked them to stop
STOP_S = 8.0

ROOT = Path(__file__).resolve().parents[1]
SMALL = {
    "name": "small",
    "base": {"size": 0.035, "objective": "gdop"},
    "search": {"starts": 2, "seed": 3, "extra_starts": 1},
    "families": [
        {"label": "dual-m9", "set": {"units": "dual", "axes": "tangent", "model": "9"}, "n": [10, 12]},
        {"label": "free", "set": {"units": "single", "axes": "free", "model": "6"}, "n": [6]},
        {"label": "board-triad", "set": {"mount": "plane", "size": 0.04, "half_width": 0.025, "units": "triaxial",
                                         "axes": "aligned", "model": "6"}, "n": [9]},
    ],
}


def _wait_for(predicate, timeout: float, what: str, procs) -> None:
    t0 = time.monotonic()
    while not predicate():
        for p in procs:
            if p.poll() is not None:
                raise RuntimeError(f"{what}: a cluster process exited with code {p.returncode}")
        if time.monotonic() - t0 > timeout:
            raise TimeoutError(f"{what}: not ready after {timeout} s")
        time.sleep(0.1)


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers, all on 127.0.0.1 only; always stopped afterwards (the workers
    run without a nanny, so each is one process and stopping it leaves nothing behind)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "MPLBACKEND": "Agg", "OMP_NUM_THREADS": "1"}
    sched_file = tmp_path / "scheduler.json"
    logs = tmp_path / "logs"
    logs.mkdir()
    procs: list[subprocess.Popen] = []
    try:
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(sched_file)], env=env, stdout=subprocess.DEVNULL,
            stderr=open(logs / "scheduler.log", "w")))  # noqa: SIM115 - closed with the process
        _wait_for(lambda: sched_file.is_file() and sched_file.stat().st_size > 0, 60, "scheduler", procs)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for i in range(2):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "dask", "worker", address, "--nworkers", "1", "--nthreads", "1", "--host",
                 "127.0.0.1", "--no-dashboard", "--no-nanny", "--local-directory", str(tmp_path / f"worker{i}")],
                env=env, stdout=subprocess.DEVNULL, stderr=open(logs / f"worker{i}.log", "w")))  # noqa: SIM115
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=90)
            assert all(w.startswith("tcp://127.0.0.1:") for w in client.scheduler_info()["workers"])
        yield address
    finally:
        t_stop = time.monotonic()
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
        deadline = t_stop + 3.0  # SIGTERM, then SIGKILL whatever still runs 3 s later
        for p in procs:
            try:
                p.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        took = time.monotonic() - t_stop
    assert all(p.poll() is not None for p in procs) and took < STOP_S, f"cluster stopped in {took:.1f} s"


def _strip(csv_text: str) -> list[list[str]]:
    rows = [line.split(",") for line in csv_text.splitlines()]
    keep = [i for i, c in enumerate(rows[0]) if c != "time_s"]
    return [[r[i] for i in keep] for r in rows]


@pytest.mark.slow  # a real scheduler and two workers (about 8 s); CI runs the slow tests
def test_atlas_on_a_dask_cluster_equals_the_local_run(cluster, tmp_path, capsys):
    spec = atlas_from_mapping(SMALL)
    local = run(spec)
    with distributed.Client(cluster, timeout="30s") as client:
        remote = run(spec, executor=client.get_executor(pure=False),
                     store=DirectoryStore(tmp_path / "remote-cache"))
        assert remote.executor == "ClientExecutor" and remote.computed == len(spec.cells)
        ran_on = client.run(lambda: os.getpid())
    assert len(set(ran_on.values())) == 2 and os.getpid() not in ran_on.values()
    for a, b in zip(local.results, remote.results, strict=True):
        da, db = a.to_dict(), b.to_dict()
        da.pop("time_s"), db.pop("time_s")
        assert da == db, a.family
    assert _strip(table_csv(local.results)) == _strip(table_csv(remote.results))
    # the command line: --scheduler, every cell on the cluster, the same table
    import yaml

    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    out = tmp_path / "out"
    assert main(["atlas", str(path), "--out", str(out), "--scheduler", cluster, "--quiet"]) == 0
    said = capsys.readouterr().out
    assert "4 computed" in said and "ClientExecutor" in said
    assert _strip((out / "table.csv").read_text()) == _strip(table_csv(local.results))


def test_an_unreachable_scheduler_is_one_line(tmp_path, capsys):
    import yaml

    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    assert main(["atlas", str(path), "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:1",
                 "--connect-timeout", "2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("layout-opt: error: --scheduler tcp://127.0.0.1:1: cannot connect") and err.count("\n") == 1
