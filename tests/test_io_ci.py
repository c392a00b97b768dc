"""CI honesty: ``.ci/run`` stops on a failed install, runs the README's test command as written, and fails on
a failing test, no tests, a failed docs install, a docs build warning, or slow tests that run out of their
time budget.

``.ci/run`` is run for real (bash) in a copy of the repository layout, with fake ``python3`` and ``ruff`` first
on PATH that log their arguments and exit as told; nothing is installed or tested for real.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

FAKE = """#!/usr/bin/env bash
echo "$(basename "$0") $*" >> "$FAKE_LOG"
if [ "$(basename "$0")" = ruff ]; then exit "${FAKE_RUFF_RC:-0}"; fi
case "$*" in
  "-m pip install -e .[docs]") exit "${FAKE_DOCS_PIP_RC:-0}" ;;
  "-m pip install"*) exit "${FAKE_PIP_RC:-0}" ;;
  "-m sphinx"*) exit "${FAKE_SPHINX_RC:-0}" ;;
  *"-m slow"*) sleep "${FAKE_SLOW_SLEEP:-0}"; exit "${FAKE_SLOW_RC:-0}" ;;
  "-m pytest"*) exit "${FAKE_PYTEST_RC:-0}" ;;
esac
exit 99
"""


def _readme_test_command() -> str:
    text = (ROOT / "README.md").read_text()
    cmds = re.findall(r"```bash\n(.*?)\n```", text, flags=re.S)
    return next(c for c in cmds if "pytest" in c)


@pytest.fixture()
def ci(tmp_path):
    repo = tmp_path / "repo"
    (repo / ".ci").mkdir(parents=True)
    shutil.copy2(ROOT / ".ci" / "run", repo / ".ci" / "run")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for name in ("python3", "ruff"):
        (bin_dir / name).write_text(FAKE)
        (bin_dir / name).chmod(0o755)
    log = tmp_path / "log"

    def run(**env):
        log.write_text("")
        full = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "FAKE_LOG": str(log),
                "LAYOUT_OPT_SLOW_BUDGET": "1", **{k: str(v) for k, v in env.items()}}
        proc = subprocess.run(["bash", str(repo / ".ci" / "run")], env=full, capture_output=True, text=True,
                              timeout=60)
        return proc.returncode, log.read_text().splitlines(), proc.stderr

    return run


def test_ci_runs_the_readme_test_command_as_written():
    command = _readme_test_command()
    assert command == "python3 -m pip install -e '.[test]' && python3 -m pytest -q"
    assert f"( {command} )" in (ROOT / ".ci" / "run").read_text()


def test_pytest_shows_skip_reasons():
    opts = re.search(r"^addopts = (.*)$", (ROOT / "pyproject.toml").read_text(), flags=re.M).group(1)
    assert "-rs" in opts.strip("\"").split()


def _docs_build(call: str) -> bool:
    """The Sphinx build with warnings as errors, into a scratch directory (not the repository)."""
    words = call.split()
    return (words[:3] == ["python3", "-m", "sphinx"] and "-W" in words and words[-2] == "docs"
            and not words[-1].startswith(("docs", ".")))


def test_green_run_calls_everything_in_order(ci):
    rc, calls, _ = ci()
    assert rc == 0
    assert calls[:4] == ["python3 -m pip install -e .[test]", "python3 -m pytest -q", "ruff check layout_opt tests",
                         "python3 -m pip install -e .[docs]"]
    assert _docs_build(calls[4]), calls[4]
    assert calls[5:] == ["python3 -m pytest -q -rs -p no:cacheprovider -m slow"]


def test_docs_install_failure_or_build_warning_fails_the_run(ci):
    rc, calls, _ = ci(FAKE_DOCS_PIP_RC=1)
    assert rc != 0 and calls[-1] == "python3 -m pip install -e .[docs]"  # no build after a failed install
    rc, calls, _ = ci(FAKE_SPHINX_RC=2)
    assert rc != 0 and _docs_build(calls[-1])  # a warning (-W) stops the run before the slow tests


def test_failed_install_stops_the_run(ci):
    rc, calls, _ = ci(FAKE_PIP_RC=1)
    assert rc != 0
    assert calls == ["python3 -m pip install -e .[test]"]  # no tests, no ruff, no slow tests after it


@pytest.mark.parametrize("code", [1, 5])
def test_failing_or_empty_test_run_fails(ci, code):
    rc, calls, _ = ci(FAKE_PYTEST_RC=code)
    assert rc == code and len(calls) == 2


@pytest.mark.parametrize("env, message", [
    ({"FAKE_SLOW_SLEEP": 10}, "time budget"),
    ({"FAKE_SLOW_RC": 5}, "no slow tests"),
    ({"FAKE_SLOW_RC": 1}, ""),
    ({"FAKE_RUFF_RC": 1}, ""),
])
def test_slow_tests_failures_timeouts_and_ruff_fail_the_run(ci, env, message):
    rc, calls, err = ci(**env)
    assert rc != 0
    assert message in err


def test_ci_script_is_bash_clean():
    subprocess.run(["bash", "-n", str(ROOT / ".ci" / "run")], check=True)
