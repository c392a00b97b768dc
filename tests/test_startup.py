"""Start-up: `layout-opt --help` and `layout-opt evaluate` import neither CasADi, cvxpy, NLopt nor matplotlib."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("casadi", "cvxpy", "matplotlib", "nlopt")


def _loaded_after(argv: list[str], extra: str = "") -> set[str]:
    """Heavy modules loaded after running the CLI with ``argv`` (and ``extra`` code) in a fresh interpreter."""
    code = ("import contextlib, io, sys\n"
            "from layout_opt.cli.main import main\n"
            "try:\n"
            "    with contextlib.redirect_stdout(io.StringIO()):\n"
            f"        main({argv!r})\n"
            "except SystemExit:\n"  # argparse's --help exits
            "    pass\n"
            f"{extra}\n"
            f"print('loaded:' + ','.join(m for m in {HEAVY!r} if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    line = [x for x in out.stdout.splitlines() if x.startswith("loaded:")]
    assert line, f"the probe printed nothing: {out.stdout!r} {out.stderr!r}"
    return {m for m in line[0].removeprefix("loaded:").split(",") if m}


@pytest.mark.parametrize("argv", [["--help"], ["evaluate", str(ROOT / "problems/layouts/paper-spherical-12.yaml")],
                                  ["evaluate", "--help"], ["optimize", "--help"]])
def test_light_commands_import_no_heavy_backend(argv):
    assert _loaded_after(argv) == set()


def test_the_probe_sees_a_heavy_import():
    assert "matplotlib" in _loaded_after(["--help"], extra="import layout_opt.plots")
