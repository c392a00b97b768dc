"""The README's sample outputs, regenerated from real output.

``python -m layout_opt.tools.readme_samples [--write | --check] [--fast] [NAME ...]``

Every output block of README.md is a *sample*: a fenced ``text`` block preceded by the line
``<!-- sample: NAME -->``. Its content comes from one of :data:`SAMPLES`:

* a command (``$ layout-opt ...`` as the block's first line, then what it prints on stdout), run in-process
  (:func:`layout_opt.cli.main.main`) from a scratch directory that holds ``problems/`` and the committed
  ``results/`` as read-only links, apart from the result directories the samples write, which start absent
  (so a command writes to the ``results/<name>/`` the README shows, and the output is the one of a first run);
* an excerpt of a committed file's table (its header and chosen rows);
* what a command printed for its committed result: the ``pareto`` summary from ``front.json``, through the
  function the command prints with; the ``bench`` table as its committed report holds it.

Excerpts show every elision as a line ``...``; a listing of a directory lists every file it counts.

``--write`` rewrites the blocks of README.md with fresh output; ``--check`` (the default) compares and exits 1
naming the samples that differ. The comparison is after :func:`normalise`: timings (a number followed by the
unit ``s``) read ``<t> s`` and round-off (a number in e-notation of magnitude below 1e-12, as a gap of
-2.22e-16 or a Hessian eigenvalue of 8e-17) reads ``~0``, since both vary from run to run and machine to
machine; the README keeps the real values of the run that wrote it. ``tests/test_readme_samples.py`` runs the
check (the long samples are marked slow).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import re
import shlex
import sys
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
ELLIPSIS = "..."
MARKER = re.compile(r"^<!-- sample: ([\w.-]+) -->\n```text\n(.*?)^```[ \t]*$", re.M | re.S)


@dataclass(frozen=True)
class Sample:
    """One output block of the README.

    ``argv``: a command (the block starts with ``$ layout-opt ARGV``); ``render``: a function of the
    repository root returning the block's text instead; ``keep``: for an excerpt of a command's output, the
    0-based line ranges ``(start, stop)`` kept (every gap becomes a ``...`` line); ``writes``: the result
    directories (relative to the scratch directory) the command writes; ``slow``: a long run (its test is
    marked slow); ``what``: where a sample without a command comes from.
    """

    name: str
    argv: tuple[str, ...] = ()
    render: Callable[[Path], str] | None = None
    keep: tuple[tuple[int, int | None], ...] = ()
    writes: tuple[str, ...] = ()
    slow: bool = False
    what: str = ""


# -- excerpts -----------------------------------------------------------------------------------------------
def excerpt(lines: list[str], keep: tuple[tuple[int, int | None], ...]) -> list[str]:
    """The kept line ranges of ``lines`` with a ``...`` line for every gap (also before a range not at the
    start and after the last when it does not reach the end)."""
    if not keep:
        return list(lines)
    out: list[str] = []
    pos = 0
    for start, stop in keep:
        stop = len(lines) if stop is None else min(stop, len(lines))
        if start > pos:
            out.append(ELLIPSIS)
        out.extend(lines[start:stop])
        pos = stop
    if pos < len(lines):
        out.append(ELLIPSIS)
    return out


def table_excerpt(path: str, keep: Callable[[list[str]], bool]) -> Callable[[Path], str]:
    """The first Markdown table of a committed file: its header, separator and the rows whose cells
    ``keep`` accepts, every run of dropped rows shown as one ``...`` line."""

    def render(root: Path) -> str:
        lines = (root / path).read_text(encoding="utf-8").splitlines()
        start = next(i for i, ln in enumerate(lines) if ln.startswith("|"))
        stop = next((i for i in range(start, len(lines)) if not lines[i].startswith("|")), len(lines))
        rows = lines[start + 2:stop]
        ranges = [(0, 2)]
        for k, row in enumerate(rows):
            if keep([c.strip() for c in row.strip("|").split("|")]):
                if ranges[-1][1] == k + 2:
                    ranges[-1] = (ranges[-1][0], k + 3)
                else:
                    ranges.append((k + 2, k + 3))
        return "\n".join(excerpt(lines[start:stop], tuple(ranges)))

    return render


def pareto_summary(path: str) -> Callable[[Path], str]:
    """What ``layout-opt pareto PROBLEM`` printed for the committed front ``path`` (its ``front.json``),
    through the function the command prints with."""

    def render(root: Path) -> str:
        import json

        from ..studies.pareto_front import summary_text

        d = root / path
        data = json.loads((d / "front.json").read_text(encoding="utf-8"))
        problem = f"problems/pareto/{data['problem']['name']}.yaml"
        return f"$ layout-opt pareto {problem}\n" + summary_text(data, path)

    return render


def bench_sections(first: int, last: int) -> Callable[[Path], str]:
    """Sections ``first``..``last`` of the table ``layout-opt bench`` printed, as its committed report
    ``results/bench/bench.md`` holds it (the run's own output; the machine and load are that run's), with
    the elisions marked."""

    def render(root: Path) -> str:
        text = (root / "results/bench/bench.md").read_text(encoding="utf-8")
        table = re.search(r"^```\n(.*?)^```", text, re.M | re.S).group(1)
        lines = table.splitlines()
        heads = {int(ln.split(".")[0]): i for i, ln in enumerate(lines) if re.match(r"^\d+\. ", ln)}
        start = heads[first]
        stop = min((i for k, i in heads.items() if k > last), default=len(lines))
        while stop > start and not lines[stop - 1].strip():
            stop -= 1
        return "\n".join(excerpt(lines, ((start, stop),)))

    return render


#: every output block of the README, in the order of the README
SAMPLES: dict[str, Sample] = {s.name: s for s in [
    Sample("evaluate", argv=("evaluate", "problems/layouts/paper-spherical-12.yaml")),
    Sample("paper", argv=("paper",), writes=("results/paper",), slow=True),
    Sample("optimize", argv=("optimize", "problems/paper-sphere-dual-12.yaml"),
           writes=("results/paper-sphere-dual-12",), slow=True),
    Sample("compare", argv=("compare", "problems/layouts/paper-spherical-12.yaml",
                            "results/paper-sphere-dual-12-oh/layout.yaml")),
    Sample("verify", argv=("verify", "problems/layouts/paper-spherical-12.yaml", "--problem",
                           "problems/paper-sphere-dual-12-model6.yaml"), slow=True),
    Sample("sensitivity", argv=("sensitivity", "problems/layouts/paper-spherical-12.yaml", "--problem",
                                "problems/sensitivity-paper.yaml"), slow=True),
    Sample("redundancy", argv=("redundancy", "problems/layouts/paper-spherical-12.yaml"), keep=((0, 8), (16, None))),
    Sample("isolability-table", render=table_excerpt("results/isolability/table.md", lambda c: c[0] in ("9", "11")),
           what="results/isolability/table.md, the rows N = 9 and 11"),
    Sample("sweep-table", render=table_excerpt("results/sweep/design-card/table.md",
                                               lambda c: c[0] == "sphere-free" and c[1] == "9"),
           what="results/sweep/design-card/table.md, its first row"),
    Sample("pareto", render=pareto_summary("results/pareto/gdop-sensitivity-12"),
           what="the summary of the committed front"),
    Sample("pareto-run", argv=("pareto", "problems/pareto/gdop-sensitivity-12.yaml"),
           writes=("results/pareto/gdop-sensitivity-12",), slow=True,
           what="the same command run (checks the committed front's summary against a fresh run)"),
    Sample("bench", render=bench_sections(2, 4), what="results/bench/bench.md: the table layout-opt bench printed"),
]}
#: samples whose text is another sample's (checked against it, not written to the README)
ALIASES = {"pareto-run": "pareto"}


# -- running ------------------------------------------------------------------------------------------------
@contextlib.contextmanager
def _cwd(path: Path) -> Iterator[None]:
    old = os.getcwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


def scratch(root: Path, directory: Path, writes: tuple[str, ...]) -> Path:
    """Fill ``directory`` with links to ``root``'s ``problems/`` and ``results/``, the ``writes`` left absent
    (their parents real directories, their siblings links)."""
    (directory / "problems").symlink_to(root / "problems")
    targets = [Path(w) for w in writes]

    def mirror(src: Path, dst: Path, rel: Path) -> None:
        dst.mkdir(exist_ok=True)
        for child in sorted(src.iterdir()):
            r = rel / child.name
            if any(r == t for t in targets):
                continue
            if any(r in t.parents for t in targets):
                mirror(child, dst / child.name, r)
            else:
                (dst / child.name).symlink_to(child)

    mirror(root / "results", directory / "results", Path("results"))
    return directory


def run_command(argv: tuple[str, ...], root: Path = ROOT, writes: tuple[str, ...] = ()) -> str:
    """What ``layout-opt ARGV`` prints on stdout, run from a fresh scratch directory (see :func:`scratch`)."""
    from ..cli.main import main

    with tempfile.TemporaryDirectory(prefix="readme-sample-") as tmp:
        where = scratch(root, Path(tmp), writes)
        buf = io.StringIO()
        with _cwd(where), contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
            rc = main(list(argv))
        if rc != 0:
            raise RuntimeError(f"layout-opt {shlex.join(argv)} exited {rc}")
        return buf.getvalue().replace(str(where) + os.sep, "").replace(str(where), ".")


def render_sample(name: str, root: Path = ROOT) -> str:
    """The text of sample ``name`` (no trailing newline)."""
    s = SAMPLES[name]
    if s.render is not None:
        return s.render(root).rstrip("\n")
    lines = run_command(s.argv, root, s.writes).rstrip("\n").splitlines()
    return "\n".join([f"$ layout-opt {shlex.join(s.argv)}", *excerpt(lines, s.keep)])


# -- the README ---------------------------------------------------------------------------------------------
_TIME = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[-+]?\d+)? s\b")
_ROUNDOFF = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?e-(?:1[2-9]|[2-9]\d|\d{3,})\b")


def normalise(text: str) -> str:
    """Timings (a number followed by `` s``) as ``<t> s``; round-off (|x| < 1e-12 in e-notation) as ``~0``;
    trailing spaces dropped."""
    text = _TIME.sub("<t> s", text)
    text = _ROUNDOFF.sub("~0", text)
    return "\n".join(line.rstrip() for line in text.splitlines())


def readme_samples(text: str) -> dict[str, tuple[int, int, str]]:
    """name -> (start, end, body) of every sample block of the README text (the body's character span)."""
    return {m.group(1): (m.start(2), m.end(2), m.group(2)) for m in MARKER.finditer(text)}


def check_listing(body: str) -> list[str]:
    """A directory listing (``wrote N files to DIR/`` and the indented names) must list N files."""
    problems = []
    lines = body.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"^wrote (\d+) files to ", line)
        if m:
            listed = 0
            for nxt in lines[i + 1:]:
                if not nxt.startswith("  "):
                    break
                listed += 1
            if listed != int(m.group(1)):
                problems.append(f"{line!r} lists {listed} files")
    return problems


def differences(text: str, names: list[str] | None = None, root: Path = ROOT) -> dict[str, tuple[str, str]]:
    """name -> (in the README, fresh) for every sample whose normalised text differs."""
    blocks = readme_samples(text)
    out = {}
    for name in names or list(SAMPLES):
        shown = blocks[ALIASES.get(name, name)][2].rstrip("\n")
        fresh = render_sample(name, root)
        if normalise(shown) != normalise(fresh):
            out[name] = (shown, fresh)
    return out


def rewrite(text: str, names: list[str] | None = None, root: Path = ROOT) -> str:
    """The README text with the sample blocks ``names`` (default all) replaced by fresh output."""
    for name in names or [n for n in SAMPLES if n not in ALIASES]:
        start, end, _ = readme_samples(text)[name]
        text = text[:start] + render_sample(name, root) + "\n" + text[end:]
    return text


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m layout_opt.tools.readme_samples", description=__doc__.split("\n")[0])
    ap.add_argument("names", nargs="*", help=f"samples (default all: {', '.join(SAMPLES)})")
    ap.add_argument("--write", action="store_true", help="rewrite README.md's sample blocks from fresh output")
    ap.add_argument("--fast", action="store_true", help="only the samples that are not slow")
    args = ap.parse_args(argv)
    names = args.names or [n for n, s in SAMPLES.items() if not (args.fast and s.slow)]
    unknown = [n for n in names if n not in SAMPLES]
    if unknown:
        ap.error(f"unknown samples: {', '.join(unknown)}")
    text = README.read_text(encoding="utf-8")
    if args.write:
        new = rewrite(text, [n for n in names if n not in ALIASES])
        if new != text:
            README.write_text(new, encoding="utf-8")
        print(f"README.md: {len(names)} samples written")
        return 0
    diff = differences(text, names)
    for name, (shown, fresh) in diff.items():
        print(f"sample {name} differs from fresh output:\n--- README\n{shown}\n--- fresh\n{fresh}", file=sys.stderr)
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
