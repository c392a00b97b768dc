"""``--out DIR`` never deletes a user's files; a bad output path is one line, exit 2, before any computation.

A result directory carries a manifest (``.layout-opt.json``: command, version, files). An existing, non-empty
directory without one is refused unless ``--force``; within a result directory only the run's files are
replaced, a user's files survive, the files of the previous run that this run does not write are dropped.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from layout_opt import __version__
from layout_opt.cli.main import main
from layout_opt.errors import InputError
from layout_opt.io import MANIFEST, atomic_directory, check_output_dir, read_manifest

ROOT = Path(__file__).resolve().parents[1]
LAYOUT = ROOT / "problems" / "layouts" / "paper-spherical-12.yaml"
CUBE = ROOT / "problems" / "layouts" / "chen-cube-6.yaml"  # cheap: model 6, no parity space, one figure


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}


def _tree(d: Path) -> dict[str, bytes]:
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


# -- the reproduction: redundancy proj/x.yaml --out proj ------------------------------------------------
def test_out_refuses_a_users_directory_and_force_keeps_its_files(tmp_path, capsys):
    proj = tmp_path / "proj"
    proj.mkdir()
    (proj / "chen-cube-6.yaml").write_bytes(CUBE.read_bytes())
    (proj / "notes.md").write_text("notes\n")
    before = _tree(proj)
    proc = subprocess.run([sys.executable, "-m", "layout_opt", "redundancy", str(proj / "chen-cube-6.yaml"),
                           "--out", str(proj)], env=_env(), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "not a layout-opt result directory" in proc.stderr
    assert "--force" in proc.stderr and proc.stdout == ""
    assert _tree(proj) == before

    assert main(["redundancy", str(proj / "chen-cube-6.yaml"), "--out", str(proj), "--force", "--model", "6"]) == 0
    capsys.readouterr()
    after = _tree(proj)
    assert {k: after[k] for k in before} == before  # the input file and the notes survive
    manifest = read_manifest(proj)
    assert manifest["command"] == "redundancy" and manifest["version"] == __version__
    assert set(manifest["files"]) == set(after) - set(before) - {MANIFEST}
    assert "redundancy.json" in manifest["files"]

    assert [p.name for p in tmp_path.iterdir()] == ["proj"]  # no temporary directory beside it
    check_output_dir(proj)  # now a result directory: the next run needs no --force (and keeps the files, below)


# -- every command: bad output paths refused before any computation ---------------------------------------------
COMMANDS = {  # argv before --out, and the computation that must not start
    "optimize": (["optimize", str(ROOT / "problems" / "cube-single-12.yaml")], "layout_opt.cli.optimize.optimize"),
    "pareto": (["pareto", str(ROOT / "problems" / "pareto" / "gdop-n.yaml")], "layout_opt.cli.pareto.trace_front"),
    "sweep": (["sweep", str(ROOT / "problems" / "sweeps" / "design-card.yaml")], "layout_opt.sweep.run_sweep"),
    "redundancy": (["redundancy", str(LAYOUT)], "layout_opt.cli.redundancy.analyse"),
    "paper": (["paper"], "layout_opt.cli.paper.paper_outputs"),
    "isolability": (["isolability", "--n", "9"], "layout_opt.isolability.price_of_isolability"),
    "bench": (["bench", "--quick"], "layout_opt.benchmarks.runner.run_bench"),
}


def _make(kind: str, base: Path) -> tuple[str, str]:
    """An output path of the given bad kind under ``base`` (the cwd) and a fragment of its message."""
    if kind == "file":
        (base / "out").write_text("a user's file\n")
        return "out", "is not a directory"
    if kind == "symlink":
        (base / "real").mkdir()
        (base / "out").symlink_to("real")
        return "out", "symbolic link"
    if kind == "cwd":
        return ".", "current directory"
    if kind == "parent-is-file":
        (base / "f").write_text("x")
        return "f/out", "is not a directory"
    if kind == "read-only":
        with atomic_directory(base / "out", command="test") as tmp:  # a result directory, but read-only
            (tmp / "result.json").write_text("{}")
        (base / "out").chmod(0o555)
        return "out", "read-only"
    if kind == "foreign":
        (base / "out").mkdir()
        (base / "out" / "thesis.tex").write_text("years of work")
        return "out", "not a layout-opt result directory"
    raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["file", "symlink", "cwd", "parent-is-file", "read-only", "foreign"])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_bad_output_path_is_one_line_exit_2_before_computing(command, kind, tmp_path, monkeypatch, capsys):
    argv, compute = COMMANDS[command]
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    out, message = _make(kind, work)
    before = _tree(tmp_path)

    def computing(*a, **k):  # stands for the computation: as if Ctrl-C came the moment it started
        raise KeyboardInterrupt

    monkeypatch.setattr(compute, computing)
    try:
        assert main([*argv, "--out", out]) == 2  # refused: the computation never started (that would be 130)
    finally:
        if kind == "read-only":
            (work / "out").chmod(0o755)
    err = capsys.readouterr().err
    assert err.startswith("layout-opt: error: --out") and err.count("\n") == 1, err
    assert message in err
    assert _tree(tmp_path) == before
    if kind == "symlink":
        assert (work / "out").is_symlink()
    if kind == "foreign":  # --force lets the command through to its computation (and leaves the directory)
        assert main([*argv, "--out", out, "--force"]) == 130
        assert _tree(tmp_path) == before


def test_check_output_dir_accepts_new_empty_and_result_directories(tmp_path):
    check_output_dir(tmp_path / "new" / "deeper")
    (tmp_path / "empty").mkdir()
    check_output_dir(tmp_path / "empty")
    with atomic_directory(tmp_path / "res", command="test") as tmp:
        (tmp / "a.txt").write_text("a")
    (tmp_path / "res" / "notes.md").write_text("mine")
    check_output_dir(tmp_path / "res")
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "x").write_text("x")
    with pytest.raises(InputError, match="--force"):
        check_output_dir(tmp_path / "foreign")
    check_output_dir(tmp_path / "foreign", force=True)
    with pytest.raises(InputError, match="one line|symbolic|not a directory|current|result"):
        check_output_dir(tmp_path / "foreign" / "x")
    for weird in (tmp_path / "escape\n", tmp_path / "a\tb"):  # e.g. a problem name ending in a newline
        with pytest.raises(InputError, match="control characters") as exc:
            check_output_dir(weird)
        assert "\n" not in str(exc.value)
    assert not (tmp_path / "escape\n").exists()


# -- atomic_directory: what is kept, what is replaced, what is dropped ------------------------------------------
def test_result_directory_keeps_user_files_and_drops_stale_run_files(tmp_path):
    out = tmp_path / "res"
    with atomic_directory(out, command="first") as tmp:
        (tmp / "result.json").write_text("1")
        (tmp / "layout.png").write_text("1")
        (tmp / "layouts").mkdir()
        (tmp / "layouts" / "point_00.yaml").write_text("1")
        (tmp / "layouts" / "point_01.yaml").write_text("1")
    (out / "notes.md").write_text("mine")
    (out / "layouts" / "my-layout.yaml").write_text("mine")
    (out / "drafts").mkdir()
    (out / "link").symlink_to("notes.md")
    (out / "result.json.bak").write_text("mine")
    os.chmod(out / "notes.md", 0o600)
    with atomic_directory(out, command="second") as tmp:
        (tmp / "result.json").write_text("2")
        (tmp / "layouts").mkdir()
        (tmp / "layouts" / "point_00.yaml").write_text("2")
    assert _tree(out) == {MANIFEST: (out / MANIFEST).read_bytes(), "result.json": b"2", "notes.md": b"mine",
                          "layouts/point_00.yaml": b"2", "layouts/my-layout.yaml": b"mine", "link": b"mine",
                          "result.json.bak": b"mine"}
    assert (out / "drafts").is_dir() and (out / "link").is_symlink()
    assert (out / "notes.md").stat().st_mode & 0o777 == 0o600
    m = json.loads((out / MANIFEST).read_text())
    assert m == {"layout-opt": "result directory", "command": "second", "version": __version__,
                 "files": ["layouts/point_00.yaml", "result.json"]}
    assert [p.name for p in tmp_path.iterdir()] == ["res"]


def test_interrupted_body_leaves_the_old_directory_and_no_temporaries(tmp_path):
    out = tmp_path / "res"
    with atomic_directory(out, command="t") as tmp:
        (tmp / "result.json").write_text("complete")
    before = _tree(out)
    with pytest.raises(KeyboardInterrupt), atomic_directory(out, command="t") as tmp:
        (tmp / "result.json").write_text("half")
        raise KeyboardInterrupt
    assert _tree(out) == before
    assert [p.name for p in tmp_path.iterdir()] == ["res"]


def test_a_user_file_in_the_way_of_the_run_refuses_and_keeps_everything(tmp_path):
    out = tmp_path / "res"
    with atomic_directory(out, command="t") as tmp:
        (tmp / "a.txt").write_text("1")
    (out / "layouts").write_text("a user's file where the run writes a directory")
    before = _tree(out)
    with pytest.raises(InputError, match="cannot keep 'layouts'"), atomic_directory(out, command="t") as tmp:
        (tmp / "layouts").mkdir()
        (tmp / "layouts" / "p.yaml").write_text("2")
    assert _tree(out) == before
    assert [p.name for p in tmp_path.iterdir()] == ["res"]


def test_foreign_directory_needs_force_and_then_keeps_same_named_files_replaced_only(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "result.json").write_text("user's")
    (out / "thesis.tex").write_text("years")
    with pytest.raises(InputError, match="--force"), atomic_directory(out, command="t") as tmp:
        (tmp / "result.json").write_text("run")
    assert (out / "result.json").read_text() == "user's"
    with atomic_directory(out, command="t", force=True) as tmp:
        (tmp / "result.json").write_text("run")
    assert (out / "result.json").read_text() == "run" and (out / "thesis.tex").read_text() == "years"


# -- the committed result directories are result directories ----------------------------------------------------
def _committed():
    return sorted(p.parent for p in (ROOT / "results").rglob(MANIFEST))


def test_committed_result_directories_carry_true_manifests():
    dirs = _committed()
    assert len(dirs) >= 20
    for d in dirs:
        m = read_manifest(d)
        files = sorted(p.relative_to(d).as_posix() for p in d.rglob("*") if p.is_file() and p.name != MANIFEST)
        assert m["files"] == files, d
        assert set(m) == {"layout-opt", "command", "version", "files"}, d  # deterministic: no time, no host path
    for d in (ROOT / "results").iterdir():  # every command's default results/<name>/ is recognised
        if (d / "result.json").is_file() or (d / "front.json").is_file():
            assert d in dirs, d
