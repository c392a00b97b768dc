"""The ``layout-opt`` command line: ``main(argv) -> int`` and the error boundary.

Each subcommand is a module of this package exposing ``HELP`` (one line), ``configure(parser)`` and
``run(args) -> int``. The registry below maps the command name to the module; a new subcommand is one
module plus one line here.

Exit codes: 0 success, 1 the run finished but reports a failure (e.g. a check that did not pass),
2 bad input (one line on stderr: file, key path, what was expected), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback
from collections.abc import Sequence

from ..errors import InputError

__all__ = ["main", "entry_point", "COMMANDS"]

COMMANDS: dict[str, str] = {
    "evaluate": "layout_opt.cli.evaluate",
    "paper": "layout_opt.cli.paper",
    "optimize": "layout_opt.cli.optimize",
    "compare": "layout_opt.cli.compare",
    "sensitivity": "layout_opt.cli.sensitivity",
    "redundancy": "layout_opt.cli.redundancy",
    "isolability": "layout_opt.cli.isolability",
    "sweep": "layout_opt.cli.sweep",
    "pareto": "layout_opt.cli.pareto",
    "verify": "layout_opt.cli.verify",
    "bench": "layout_opt.cli.bench",
    "crb": "layout_opt.cli.crb",
    "atlas": "layout_opt.cli.atlas",
}


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors as one line and exit code 2 (argparse's own convention)."""

    def error(self, message: str) -> None:  # pragma: no cover - exercised through main()
        raise InputError(f"{message} (see '{self.prog} --help')")


def _available() -> dict[str, object]:
    mods = {}
    for name, path in COMMANDS.items():
        try:
            mods[name] = importlib.import_module(path)
        except ModuleNotFoundError as exc:
            if exc.name == path:  # the subcommand is not part of this version
                continue
            raise
    return mods


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(
        prog="layout-opt",
        description="Design and evaluate accelerometer arrays for gyro-free inertial sensing.",
    )
    parser.add_argument("--version", action="version", version=f"layout-opt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, mod in _available().items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.configure(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (never raises for user errors)."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return 2
        return int(args._run(args) or 0)
    except InputError as err:
        print(f"layout-opt: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("layout-opt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `layout-opt evaluate x.yaml | head`
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115
        except OSError:
            pass
        return 0
    except Exception:  # a crash: keep the traceback, but in a file, with versions
        log = _crash_log()
        print(f"layout-opt: internal error (a bug); details in {log}", file=sys.stderr)
        return 3


def _crash_log() -> str:
    import platform
    import tempfile

    from .. import __version__

    fd, path = tempfile.mkstemp(prefix="layout-opt-crash-", suffix=".log")
    with os.fdopen(fd, "w") as fh:
        fh.write(f"layout-opt {__version__}, Python {platform.python_version()}, {platform.platform()}\n")
        fh.write(traceback.format_exc())
    return path


def entry_point() -> None:  # pragma: no cover - console script
    sys.exit(main())
