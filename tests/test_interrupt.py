"""SIGINT and SIGTERM stop every path: real signals to a real ``layout-opt`` subprocess.

Each run is signalled once it is well into its computation (its own CPU time past the start-up and the
compile), and must then exit 130 (SIGINT) or 143 (SIGTERM) after at most a few seconds of its own CPU
time (writing the partial result included; the wall clock is only a hang guard, because the test
machine may be shared), with nothing on stderr that looks like a traceback or a leaked semaphore.

Before the fix CasADi caught the KeyboardInterrupt raised inside IPOPT, logged it and returned as if the
start had failed, so the run carried on with the next start: whether a Ctrl-C stopped the run depended
on whether it landed in Python code or inside IPOPT (7 times in 10 on the paper's problem). The
default run signals once per path; the slow tests repeat every path at random moments.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
CPU_BUDGET = 3.0  # [s] of the child's own CPU time from the signal to its exit
WALL_LIMIT = 60.0  # [s] hang guard only
_TICK = os.sysconf("SC_CLK_TCK")


def _stat(pid: int) -> list[str]:
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def _tree_cpu(pid: int) -> float:
    """CPU [s] of a process and all its descendants, live (utime + stime) or reaped (cutime + cstime):
    what ``wait4`` reports for it once it has exited and reaped its workers."""
    children: dict[int, list[int]] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                children.setdefault(int(_stat(int(d.name))[1]), []).append(int(d.name))
            except (OSError, IndexError):
                continue
    total, todo = 0.0, [pid]
    while todo:
        p = todo.pop()
        try:
            f = _stat(p)
        except OSError:
            continue
        total += sum(int(v) for v in f[11:15]) / _TICK
        todo += children.get(p, [])
    return total


def _run_and_signal(args: list[str], sig: int, tmp_path: Path, *, cpu_before: float):
    """Run ``layout-opt ARGS``, send ``sig`` once the child and its workers have used ``cpu_before`` s of
    CPU; return (exit code, CPU after the signal, wall after it, stderr)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg", OMP_NUM_THREADS="1")
    err_path = tmp_path / f"stderr-{time.monotonic_ns()}.txt"
    with open(err_path, "w") as err, open(os.devnull, "w") as out:
        proc = subprocess.Popen([sys.executable, "-m", "layout_opt", *args], stdout=out, stderr=err, env=env,
                                cwd=tmp_path)
        t_start = time.monotonic()
        try:
            while _tree_cpu(proc.pid) < cpu_before:
                assert proc.poll() is None, f"the run ended before it was signalled: {err_path.read_text()}"
                assert time.monotonic() - t_start < 120, "the run did not get going"
                time.sleep(0.02)
            cpu0 = _tree_cpu(proc.pid)
            t0 = time.monotonic()
            os.kill(proc.pid, sig)
            while True:
                pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
                if pid:
                    break
                if time.monotonic() - t0 > WALL_LIMIT:
                    proc.kill()
                    proc.wait()
                    pytest.fail(f"still running {WALL_LIMIT:g} s after signal {sig}: {err_path.read_text()[-500:]}")
                time.sleep(0.02)
        finally:
            if proc.returncode is None and proc.poll() is None:  # pragma: no cover - a failed assertion above
                proc.kill()
                proc.wait()
    proc.returncode = os.waitstatus_to_exitcode(status)
    cpu_after = usage.ru_utime + usage.ru_stime - cpu0
    return proc.returncode, cpu_after, time.monotonic() - t0, err_path.read_text()


def _check(result, sig: int) -> None:
    code, cpu_after, wall, err = result
    assert code == 128 + sig, f"exit {code} (expected {128 + sig}); stderr: {err[-800:]}"
    assert cpu_after <= CPU_BUDGET, f"{cpu_after:.2f} s of CPU after the signal (wall {wall:.2f} s)"
    for bad in ("Traceback", "resource_tracker", "leaked", "KeyboardInterrupt", "Error"):
        assert bad not in err, f"{bad!r} on stderr: {err[-800:]}"
    assert "interrupted" in err


def _optimize(tmp_path: Path, workers: int = 1) -> list[str]:
    return ["optimize", str(PROBLEMS / "paper-sphere-dual-12-model6.yaml"), "--starts", "2500", "--quiet",
            "--workers", str(workers), "--out", str(tmp_path / "out")]


def _pareto(tmp_path: Path) -> list[str]:
    return ["pareto", str(PROBLEMS / "pareto/gdop-worst-failure-7.yaml"), "--out", str(tmp_path / "front")]


def _sweep_file(tmp_path: Path) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(f"name: interrupt-me\nbase: {PROBLEMS / 'paper-sphere-dual-12-model6.yaml'}\n"
                    "solver: {name: ipopt, starts: 400, seed: 0}\n"
                    "families:\n  - label: a\n    set: {units: single, axes: free}\n    n: [9, 10, 11, 12]\n")
    return path


# -- default run: one signal per path --------------------------------------------------------------------
def test_sigint_stops_an_inline_ipopt_optimize(tmp_path):
    _check(_run_and_signal(_optimize(tmp_path), signal.SIGINT, tmp_path, cpu_before=3.5), signal.SIGINT)


def test_sigterm_stops_a_pareto_front(tmp_path):
    _check(_run_and_signal(_pareto(tmp_path), signal.SIGTERM, tmp_path, cpu_before=3.0), signal.SIGTERM)


# -- slow: every path, several times, at random moments ------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_optimize_inline_stops_every_time(tmp_path, sig):
    rng = random.Random(sig)
    for _ in range(5):
        _check(_run_and_signal(_optimize(tmp_path), sig, tmp_path, cpu_before=3.0 + 2 * rng.random()), sig)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_optimize_pool_stops_every_time(tmp_path, sig):
    rng = random.Random(sig)
    for _ in range(3):
        _check(_run_and_signal(_optimize(tmp_path, workers=2), sig, tmp_path, cpu_before=5.0 + 3 * rng.random()),
               sig)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_pareto_stops_every_time(tmp_path, sig):
    rng = random.Random(sig)
    for _ in range(3):
        _check(_run_and_signal(_pareto(tmp_path), sig, tmp_path, cpu_before=3.0 + 3 * rng.random()), sig)


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_sweep_stops_every_time(tmp_path, workers):
    path = _sweep_file(tmp_path)
    for sig in (signal.SIGINT, signal.SIGTERM):
        args = ["sweep", str(path), "--out", str(tmp_path / "sweep"), "--workers", str(workers)]
        _check(_run_and_signal(args, sig, tmp_path, cpu_before=4.0 + 2 * workers), sig)
