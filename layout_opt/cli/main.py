"""The ``layout-opt`` command line: ``main(argv) -> int`` and the error boundary.

Each subcommand is a module of this package exposing ``HELP`` (one line), ``configure(parser)`` and
``run(args) -> int``. The registry below maps the command name to the module; a new subcommand is one
module plus one line here.

Exit codes: 0 success, 1 the run finished but reports a failure (e.g. a check that did not pass),
2 bad input (one line on stderr: file, key path, what was expected), 130 interrupted by SIGINT (Ctrl-C),
143 stopped by SIGTERM.

Signals: for the whole run SIGINT and SIGTERM are handled by :mod:`layout_opt.optimize.interrupt`: the
first one stops every path within about a second (the running solver at its next iteration, multi-start
loops between starts, worker pools terminated); a command that keeps partial results writes them and
returns 130, which becomes 143 for SIGTERM.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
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
    "export": "layout_opt.cli.export",
    "crb-study": "layout_opt.cli.crb_study",
    "atlas": "layout_opt.cli.atlas",
}


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors as one line and exit code 2 (argparse's own convention)."""

    def error(self, message: str) -> None:  # pragma: no cover - exercised through main()
        raise InputError(f"{message} (see '{self.prog} --help')")


def _help_of(path: str) -> str | None:
    """The module's ``HELP`` string read from its source (no import: ``layout-opt --help`` stays light);
    None when the module is not part of this version."""
    import ast
    import importlib.util

    spec = importlib.util.find_spec(path)
    if spec is None or not spec.origin:
        return None
    with open(spec.origin, encoding="utf-8") as fh:
        tree = ast.parse(fh.read())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "HELP" for t in node.targets):
            return str(ast.literal_eval(node.value))
    return ""


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; only ``command``'s module is imported (the others are listed with their HELP, read
    from their source), so start-up costs what the chosen command needs and ``--help`` almost nothing."""
    from .. import __version__

    parser = _Parser(
        prog="layout-opt",
        description="Design and evaluate accelerometer arrays for gyro-free inertial sensing.",
    )
    parser.add_argument("--version", action="version", version=f"layout-opt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, path in COMMANDS.items():
        if name == command:
            mod = importlib.import_module(path)
            p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
            mod.configure(p)
            p.set_defaults(_run=mod.run)
            continue
        text = _help_of(path)
        if text is not None:
            sub.add_parser(name, help=text, description=text)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (never raises for user errors, nor for SIGINT / SIGTERM)."""
    from ..optimize import interrupt

    with interrupt.handlers():
        code = _main(argv)
        if code == 130:  # a command that wrote its partial result after an interrupt
            code = interrupt.exit_code(130)
    return code


def _main(argv: Sequence[str] | None) -> int:
    from ..optimize import interrupt

    try:
        argv = list(sys.argv[1:] if argv is None else argv)
        command = next((a for a in argv if not a.startswith("-")), None)
        parser = build_parser(command if command in COMMANDS else None)
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return 2
        return int(args._run(args) or 0)
    except InputError as err:
        print(f"layout-opt: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        sig = interrupt.requested()
        print("layout-opt: interrupted" + (" (SIGTERM)" if sig == signal.SIGTERM else ""), file=sys.stderr)
        return interrupt.exit_code(130)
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
