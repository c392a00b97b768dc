"""The documentation stays true: links resolve, cited files, tests and functions exist, guide commands run.

Conventions (docs/README.md):

* every relative Markdown link (and its ``#anchor`` where the target is Markdown) must resolve;
* every ``problems/...``, ``results/...``, ``layout_opt/...`` and ``docs/...`` path mentioned in README.md or
  docs/ must exist (templates such as ``results/<name>/`` are skipped);
* every ``tests/<file>.py::<name>`` reference must name a test defined in that file, and every back-quoted
  dotted name ``layout_opt.x.y`` must import;
* fenced blocks opened as ```` ```console test ```` are run: each ``$ layout-opt ...`` line is executed
  in-process (``layout_opt.cli.main.main``) from a scratch directory that holds read-only links to
  ``problems/`` and ``results/``, and must exit 0; commands that write results must write under ``out/``.
  Blocks opened as ```` ```python test ```` are executed there too, one namespace per document, in order.
  Plain ```` ```console ```` blocks (long runs) are shown, not run.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import re
import shlex
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
GUIDES = DOCS / "guides"


def doc_files() -> list[Path]:
    return [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]


def _rel(p: Path) -> str:
    return p.relative_to(ROOT).as_posix()


# -- parsing ---------------------------------------------------------------------------------------------
FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.M | re.S)
LINK = re.compile(r"!?\[[^\]\n]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
PATH = re.compile(r"(?<![\w./-])((?:problems|results|layout_opt|docs)/[A-Za-z0-9_./-]*)")
TEST_REF = re.compile(r"(?<![\w./-])(tests/[A-Za-z0-9_/]+\.py)(?:::([A-Za-z_]\w*))?")
NAME_REF = re.compile(r"`(layout_opt(?:\.[A-Za-z_]\w*)+)`")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$", re.M)


def fenced_blocks(text: str) -> list[tuple[str, str]]:
    """(info string, body) of every fenced code block, in order."""
    return [(m.group(1).strip(), m.group(2)) for m in FENCE.finditer(text)]


def without_code(text: str) -> str:
    """The text with fenced blocks and inline code removed (for headings and links)."""
    text = FENCE.sub("", text)
    return re.sub(r"`[^`\n]*`", "", text)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    h = re.sub(r"`([^`]*)`", r"\1", heading.strip()).lower()
    h = re.sub(r"[^\w\- ]", "", h)
    return h.replace(" ", "-")


def anchors(text: str) -> set[str]:
    out: set[str] = set()
    for m in HEADING.finditer(FENCE.sub("", text)):
        base = slug(m.group(2))
        s, k = base, 1
        while s in out:
            s, k = f"{base}-{k}", k + 1
        out.add(s)
    return out


def broken_links(text: str, base: Path) -> list[str]:
    """Relative links of ``text`` (a file in directory ``base``) whose target or anchor does not exist."""
    bad = []
    for m in LINK.finditer(without_code(text)):
        target = m.group(1)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        path, _, frag = target.partition("#")
        dest = (base / path).resolve() if path else None
        if dest is not None and not dest.exists():
            bad.append(f"{target}: no such file")
            continue
        if frag:
            doc = dest if dest is not None else None
            anchor_text = doc.read_text(encoding="utf-8") if doc is not None and doc.suffix == ".md" else (
                text if doc is None else None)
            if anchor_text is not None and frag not in anchors(anchor_text):
                bad.append(f"{target}: no heading #{frag}")
    return bad


def missing_paths(text: str, root: Path = ROOT) -> list[str]:
    """Repository paths (problems/, results/, layout_opt/, docs/) mentioned in ``text`` that do not exist."""
    bad = []
    for m in PATH.finditer(text):
        nxt = text[m.end(): m.end() + 1]
        if nxt in ("<", "*", "{", "["):  # a template such as results/<name>/ or results/x*/
            continue
        p = m.group(1).rstrip(".,:;")
        if not (root / p).exists():
            bad.append(p)
    return bad


def missing_tests(text: str, root: Path = ROOT) -> list[str]:
    """``tests/x.py`` and ``tests/x.py::name`` references whose file or function does not exist."""
    bad = []
    for m in TEST_REF.finditer(text):
        f, name = m.group(1), m.group(2)
        path = root / f
        if not path.exists():
            bad.append(f)
        elif name and not re.search(rf"^\s*(?:async\s+)?def {re.escape(name)}\(", path.read_text(), re.M):
            bad.append(f"{f}::{name}")
    return bad


def unresolved_names(text: str) -> list[str]:
    """Back-quoted dotted ``layout_opt...`` names that do not import or resolve."""
    bad = []
    for dotted in sorted(set(NAME_REF.findall(text))):
        parts = dotted.split(".")
        obj, i = None, len(parts)
        while i > 0:
            try:
                obj = importlib.import_module(".".join(parts[:i]))
                break
            except ModuleNotFoundError:
                i -= 1
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            bad.append(dotted)
            continue
        if obj is None:
            bad.append(dotted)
    return bad


def problems_of(text: str, base: Path) -> list[str]:
    return (broken_links(text, base) + missing_paths(text) + missing_tests(text) + unresolved_names(text))


# -- running ---------------------------------------------------------------------------------------------
WRITERS = {"optimize", "pareto", "sweep", "paper", "isolability"}
OUT_OPTIONS = {"--out", "--table", "--relaxation"}


def console_commands(body: str) -> list[list[str]]:
    """The ``$ `` commands of a console block (backslash continuations joined), split into words."""
    cmds, cur = [], None
    for line in body.splitlines():
        if cur is not None:
            cur += " " + line.strip()
        elif line.startswith("$ "):
            cur = line[2:].strip()
        else:
            continue
        if cur.endswith("\\"):
            cur = cur[:-1]
            continue
        cmds.append(shlex.split(cur))
        cur = None
    return cmds


def check_command(argv: list[str]) -> None:
    """Refuse a tested command that is not ``layout-opt`` or would write outside ``out/``."""
    if not argv or argv[0] != "layout-opt":
        raise ValueError(f"tested console commands must start with layout-opt: {' '.join(argv)}")
    sub = argv[1] if len(argv) > 1 else ""
    outs = [argv[k + 1] for k, w in enumerate(argv[:-1]) if w in OUT_OPTIONS]
    if sub in WRITERS and not any(w in OUT_OPTIONS for w in argv):
        raise ValueError(f"'{' '.join(argv)}' would write into results/: give --out out/...")
    for o in outs:
        if not o.startswith("out/"):
            raise ValueError(f"'{' '.join(argv)}' writes to {o}: tested commands write under out/")


def run_command(argv: list[str]) -> tuple[int, str, str]:
    """Run one checked command in-process; (exit code, stdout, stderr)."""
    from layout_opt.cli.main import main

    check_command(argv)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv[1:])
    return rc, out.getvalue(), err.getvalue()


def run_document(text: str, where: str) -> int:
    """Run every tested block of a document in order (cwd = the scratch directory); returns how many ran."""
    ns: dict = {"__name__": "__docs__"}
    ran = 0
    for info, body in fenced_blocks(text):
        words = info.split()
        if len(words) < 2 or words[1] != "test":
            continue
        if words[0] == "console":
            for argv in console_commands(body):
                rc, out, err = run_command(argv)
                assert rc == 0, f"{where}: '{' '.join(argv)}' exited {rc}\n{err}"
                assert out.strip(), f"{where}: '{' '.join(argv)}' printed nothing"
                ran += 1
        elif words[0] == "python":
            exec(compile(textwrap.dedent(body), f"<{where} python block>", "exec"), ns)  # noqa: S102
            ran += 1
        else:
            raise ValueError(f"{where}: unknown tested block kind {words[0]!r}")
    return ran


@pytest.fixture()
def sandbox(tmp_path, monkeypatch):
    """A scratch working directory with read-only views of problems/ and results/."""
    for name in ("problems", "results"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    return tmp_path


# -- the tests -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("doc", doc_files(), ids=_rel)
def test_links_paths_and_references_exist(doc):
    text = doc.read_text(encoding="utf-8")
    assert problems_of(text, doc.parent) == []


def test_every_guide_runs_something_and_uses_a_problem_file():
    guides = sorted(GUIDES.glob("*.md"))
    assert len(guides) >= 6
    for g in guides:
        text = g.read_text(encoding="utf-8")
        tested = [b for b in fenced_blocks(text) if b[0].split()[1:2] == ["test"]]
        assert tested, f"{_rel(g)} has no tested block"
        assert re.search(r"problems/\S+\.yaml", text), f"{_rel(g)} uses no file from problems/"


@pytest.mark.parametrize("doc", [DOCS / "math.md", *sorted(GUIDES.glob("*.md"))], ids=_rel)
def test_tested_blocks_run(doc, sandbox):
    assert run_document(doc.read_text(encoding="utf-8"), _rel(doc)) >= 1


# -- the checkers reject what they should --------------------------------------------------------------
BROKEN = """# Title

## A section

See [the math](math.md#no-such-heading), [nothing](nowhere.md), [here](#a-section) and [there](#nope).
Files: `problems/no-such-problem.yaml`, results/no-such-dir/x.json, results/<name>/ (a template).
Tests: `tests/test_model.py::test_no_such_test`, `tests/test_no_such_file.py`.
Names: `layout_opt.model.no_such_function`, `layout_opt.no_such_module`.
"""


def test_checkers_reject_a_deliberately_broken_snippet():
    found = problems_of(BROKEN, DOCS)
    assert found == [
        "math.md#no-such-heading: no heading #no-such-heading",
        "nowhere.md: no such file",
        "#nope: no heading #nope",
        "problems/no-such-problem.yaml",
        "results/no-such-dir/x.json",
        "tests/test_model.py::test_no_such_test",
        "tests/test_no_such_file.py",
        "layout_opt.model.no_such_function",
        "layout_opt.no_such_module",
    ]


def test_checkers_accept_a_good_snippet():
    good = ("# T\n\n## Reading model\n\n[m](math.md#1-the-reading-model), [self](#reading-model), "
            "`problems/layouts/paper-spherical-12.yaml`, `tests/test_model.py::test_noise_sigma_formula`, "
            "`layout_opt.model.indices.lower_bounds`, `layout_opt.problem.DesignProblem.bound`\n")
    assert problems_of(good, DOCS) == []


def test_runner_fails_on_a_failing_command_and_refuses_unsafe_ones(sandbox):
    bad = "```console test\n$ layout-opt evaluate problems/no-such-layout.yaml\n```\n"
    with pytest.raises(AssertionError, match="exited 2"):
        run_document(bad, "snippet")
    with pytest.raises(AssertionError):
        run_document("```python test\nassert 1 + 1 == 3\n```\n", "snippet")
    with pytest.raises(ValueError, match="would write into results/"):
        check_command(["layout-opt", "optimize", "problems/paper-sphere-dual-12.yaml"])
    with pytest.raises(ValueError, match="under out/"):
        check_command(["layout-opt", "redundancy", "x.yaml", "--out", "results/redundancy"])
    with pytest.raises(ValueError, match="must start with layout-opt"):
        check_command(["rm", "-rf", "results"])
    assert console_commands("$ layout-opt evaluate \\\n    a.yaml --json\nout\n") == [
        ["layout-opt", "evaluate", "a.yaml", "--json"]]
