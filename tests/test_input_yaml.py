"""Hostile and careless YAML (issue 13, items 2, 6, 11): every bad file is one pinned line and exit 2.

Where memory or recursion is at stake the real CLI runs in a subprocess under an address-space limit
and a time-out, so the old behaviour (13.7 GB in 60 s, a RecursionError) fails the test instead of the
machine.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from layout_opt.cli.main import main
from layout_opt.config.common import read_yaml_mapping

ROOT = Path(__file__).resolve().parents[1]
LAYOUT = (ROOT / "problems" / "layouts" / "paper-spherical-12.yaml").read_text()
PROBLEM = (ROOT / "problems" / "paper-sphere-dual-12-model6.yaml").read_text().replace(
    "references: [layouts/paper-spherical-12.yaml]", "references: []")
MEMORY_LIMIT = 2 * 1024**3  # bytes of address space for the subprocess


def _bomb_anchors() -> str:
    """Nine levels of nine-fold aliases: 1.5 kB of text standing for 9^9 = 387 million strings."""
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    prev = "a"
    for c in "bcdefghi":
        lines.append(f"{c}: &{c} [" + ", ".join([f"*{prev}"] * 9) + "]")
        prev = c
    return "\n".join(lines) + "\n"


def _with(text: str, key: str, value: str) -> str:
    """``text`` with the top-level ``key:`` line replaced by ``key: value``."""
    out = [f"{key}: {value}" if ln.startswith(f"{key}:") else ln for ln in text.splitlines()]
    assert out != text.splitlines(), key
    return "\n".join(out) + "\n"


def _limited():
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


_SCRIPT = """
import contextlib, io, json, sys
from layout_opt.cli.main import main
out = {}
for name, argv in json.loads(sys.argv[1]).items():
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        rc = main(argv)
    out[name] = [rc, o.getvalue(), e.getvalue()]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def limited(tmp_path_factory):
    """The hostile files where memory or recursion is at stake, each through the real CLI (``main``), all in
    one subprocess with at most 2 GB of address space and a time-out: {case: (exit code, stdout, stderr)}."""
    tmp = tmp_path_factory.mktemp("hostile")
    cases, files = {}, {}
    files["bomb-layout"] = tmp / "bomb.yaml"
    files["bomb-layout"].write_text(_bomb_anchors() + _with(LAYOUT, "size", "*i"))
    cases["bomb-layout"] = ["evaluate", str(files["bomb-layout"])]
    for key in ("name", "n", "size", "objective"):
        f = files[f"bomb-{key}"] = tmp / f"bomb-{key}.yaml"
        f.write_text(_bomb_anchors() + _with(PROBLEM, key, "*i"))
        cases[f"bomb-{key}"] = ["optimize", str(f), "--out", str(tmp / "out")]
    files["deep"] = tmp / "deep.yaml"
    files["deep"].write_text(LAYOUT.replace("size: 0.035", "size: " + "[" * 5000 + "]" * 5000))
    cases["deep"] = ["evaluate", str(files["deep"])]
    cases["dev-zero"] = ["evaluate", "/dev/zero"]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1"}
    res = subprocess.run([sys.executable, "-c", _SCRIPT, json.dumps(cases)], capture_output=True, text=True,
                         timeout=120, preexec_fn=_limited, env=env, cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]
    runs = {k: tuple(v) for k, v in json.loads(res.stdout).items()}
    return runs, files, tmp


# -- item 2: the alias bomb -----------------------------------------------------------------------

BOMB = ("refused: aliases stand for more than 10000 values (the budget of anchors and aliases; an alias bomb?) "
        "at line 5, column 8")


def test_alias_bomb_in_a_layout_file_is_refused_at_load_time(limited):
    runs, files, _ = limited
    assert len(files["bomb-layout"].read_bytes()) < 2500
    assert runs["bomb-layout"] == (2, "", f"layout-opt: error: {files['bomb-layout']}: {BOMB}\n")


@pytest.mark.parametrize("key", ["name", "n", "size", "objective"])
def test_alias_bomb_in_a_problem_file_is_refused_whatever_the_key(limited, key):
    """The keys of the issue's report. The refusal happens while composing the anchors (line 5: the fourth
    level already stands for more than 10000 values), before any value is built, validated or quoted - the
    old code blew up quoting the value in the error message."""
    runs, files, tmp = limited
    assert runs[f"bomb-{key}"] == (2, "", f"layout-opt: error: {files[f'bomb-{key}']}: {BOMB}\n")
    assert not (tmp / "out").exists()


def test_small_anchors_and_aliases_still_work(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(_with(PROBLEM, "solver", "&s {name: ipopt, starts: 1, seed: 0}") + "again: *s\n")
    assert read_yaml_mapping(f, what="problem")["again"]["starts"] == 1
    g = tmp_path / "l.yaml"
    g.write_text(LAYOUT.replace("axis: [0, 0, 1]}", "axis: &z [0, 0, 1]}", 1).replace("axis: [0, 0, 1]}", "axis: *z}"))
    assert "*z" in g.read_text()
    assert main(["evaluate", str(g), "--json"]) == 0


def test_a_self_referencing_alias_is_refused(tmp_path, capsys):
    f = tmp_path / "loop.yaml"
    f.write_text("a: &a [1, *a]\n" + LAYOUT)
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: refused: alias *a refers to a node that contains it at line 1, column 11\n")


def test_error_messages_quote_a_capped_repr():
    """The repr of a value standing for 9^9 strings is bounded (it shares its lists, as YAML aliases do)."""
    from layout_opt.errors import short_repr

    level = ["lol"] * 9
    for _ in range(8):
        level = [level] * 9
    text = short_repr(level)
    assert len(text) <= 200 and text.startswith("[[[[")
    assert short_repr("x" * 300) == repr("x" * 197)[:197] + "..."
    assert short_repr(10**400) == "100000000000000000000...000000 (401 digits)"
    assert short_repr(10**5000) == "<an integer of about 5001 digits>"
    assert short_repr([0, "a", 0]) == "[0, 'a', 0]" and short_repr({"mirror": "ab"}) == "{'mirror': 'ab'}"


# -- item 6: nesting, huge integers, endless files, long names ------------------------------------

def test_deeply_nested_yaml_is_one_line_not_a_recursion_error(limited):
    runs, files, _ = limited
    assert runs["deep"] == (2, "", f"layout-opt: error: {files['deep']}: refused: nested deeper than 64 levels at "
                                   "line 6, column 70\n")


def test_400_digit_integer_is_one_line(tmp_path, capsys):
    f = tmp_path / "big.yaml"
    f.write_text(_with(LAYOUT, "size", "1" + "0" * 400))
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: size: expected a positive finite number (the normalising length a in metres), "
        "got 100000000000000000000...000000 (401 digits)\n")


def test_integer_beyond_pythons_conversion_limit_is_refused_at_load_time(tmp_path, capsys):
    f = tmp_path / "huge.yaml"
    f.write_text(_with(PROBLEM, "n", "9" * 5000))
    assert main(["optimize", str(f), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: refused: an integer of 5000 digits at line 6, column 4\n")


def test_400_digit_counts_in_a_problem_are_one_line(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(_with(PROBLEM, "n", "1" + "0" * 400))
    assert main(["optimize", str(f), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: n: input should be less than or equal to 1000000, "
        "got 100000000000000000000...000000 (401 digits)\n")


def test_dev_zero_as_input_is_refused_after_10_mb(limited):
    runs, _, _ = limited
    assert runs["dev-zero"] == (2, "", "layout-opt: error: /dev/zero: larger than 10 MB, not read (a layout file is "
                                       "a few kB)\n")


def test_300_character_name_is_refused(tmp_path, capsys):
    f = tmp_path / "long.yaml"
    f.write_text(_with(LAYOUT, "name", "a" * 300))
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: name: expected a name of at most 100 characters (it names files and "
        "directories), got 300 characters\n")


# -- item 11: trailing newline, duplicate keys, YAML 1.1 floats -----------------------------------

def test_name_ending_in_a_newline_is_refused(tmp_path, capsys):
    f = tmp_path / "nl.yaml"
    f.write_text(_with(PROBLEM, "name", '"escape\\n"'))
    assert main(["optimize", str(f), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"layout-opt: error: {f}: name: expected a file-name-safe string (letters, digits, '_', '.', '+', '-'), "
        "got 'escape\\n'\n")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("text, key, first, line, col", [
    (LAYOUT + "size: 0.02\n", "size", 6, 22, 1),
    (LAYOUT.replace("  - {name: A1, position: [0.035, 0, 0]", "  - {name: A1, name: B1, position: [0.035, 0, 0]"),
     "name", 10, 10, 16),
], ids=["top-level", "in-a-flow-mapping"])
def test_duplicate_keys_are_an_error_naming_key_and_line(tmp_path, capsys, text, key, first, line, col):
    f = tmp_path / "dup.yaml"
    f.write_text(text)
    assert main(["evaluate", str(f)]) == 2
    assert capsys.readouterr().err == (f"layout-opt: error: {f}: refused: duplicate key '{key}' (first at line "
                                       f"{first}) at line {line}, column {col}\n")


@pytest.mark.parametrize("written, value", [("35e-3", 0.035), ("35E-3", 0.035), ("0.00035e2", 0.035),
                                            ("+3.5e-2", 0.035)])  # the last one: a float in YAML 1.1 too
def test_floats_without_dot_or_exponent_sign_are_numbers(tmp_path, capsys, written, value):
    f = tmp_path / "l.yaml"
    f.write_text(_with(LAYOUT, "size", written))
    assert read_yaml_mapping(f, what="layout file")["size"] == value
    assert main(["evaluate", str(f), "--json"]) == 0
    assert '"size": 0.035' in capsys.readouterr().out


def test_yaml_strings_stay_strings(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("a: e5\nb: 1e\nc: '35e-3'\nd: 1.2.3\ne: 0x1F\n")
    assert read_yaml_mapping(f, what="x") == {"a": "e5", "b": "1e", "c": "35e-3", "d": "1.2.3", "e": 31}
