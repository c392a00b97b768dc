#!/usr/bin/env python3
"""The reliability campaign of issue 13: a hostile and careless user replayed through the real CLI.

    nice python tools/hostile_campaign.py --out results/reliability

Every run is a real ``python -m layout_opt ...`` subprocess in a scratch directory, under an address-space
limit (``resource.setrlimit(RLIMIT_AS)``, 2 GB; 3 GB for the few very-large-N runs) and a time-out, so a
hang or a memory blow-up fails the run instead of the machine. Each run carries its expected outcome:

* the exit code (0 success, 2 bad input, 130 SIGINT, 143 SIGTERM; never 3 "internal error");
* for exit 2: stderr is exactly one line ``layout-opt: error: ...`` (naming the file and key path where
  there is one), and a pattern of that line;
* never a traceback (``Traceback``, ``KeyboardInterrupt``, ``resource_tracker``) on stdout or stderr;
* every directory / file the run must not touch is byte-for-byte as before (trees compared);
* extra per-run checks (a warning line, a default named, the partial result beside the complete one,
  stale temporaries removed, the run stopping within seconds of a signal, ...).

Categories follow the issue's items (outdir: 1 and 11; yaml: 2 and 11; values: 6, 7 and 11; flags: 11;
degenerate: 8 and 9; defaults: 12; signals: 3 and 4; concurrent and kill9: 5; large_n: 10; determinism).
The script prints tried / held per category and writes ``DIR/campaign.json`` (every run: argv, expected,
got, exit code, wall and CPU time, why it failed). Scratch files go to a temporary directory, removed at
the end (``--keep`` keeps it). Exit code 0 when every run held, 1 otherwise.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import re
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
PAPER_LAYOUT = PROBLEMS / "layouts" / "paper-spherical-12.yaml"
MODEL6 = PROBLEMS / "paper-sphere-dual-12-model6.yaml"
GB = 1024**3
BAD_MARKERS = ("Traceback", "KeyboardInterrupt", "resource_tracker", "internal error", "leaked semaphore")

# A fast problem (six dual-axis units, SLSQP: milliseconds per start).
SMALL_PROBLEM = """name: {name}
n: 6
size: 0.02
mount: sphere
units: dual
axes: tangent
model: "6"
objective: gdop
solver: {{name: "nlopt:LD_SLSQP", starts: {starts}, seed: 0}}
"""

LAYOUT_TEXT = PAPER_LAYOUT.read_text()
PROBLEM_TEXT = MODEL6.read_text().replace("references: [layouts/paper-spherical-12.yaml]", "references: []")


# -- the run record ----------------------------------------------------------------------------------------

@dataclass
class Case:
    category: str
    name: str
    argv: list[str]
    codes: tuple[int, ...] = (2,)
    err: str | None = None  # regex searched in stderr
    out: str | None = None  # regex searched in stdout
    preserve: list[Path] = field(default_factory=list)  # trees that must not change
    check: Callable[[subprocess.CompletedProcess], str | None] | None = None
    timeout: float = 60.0
    mem: int = 2 * GB
    cwd: Path | None = None
    one_line: bool = True  # exit 2 must be one line on stderr
    signal: tuple[int, float] | None = None  # (signal, seconds after start)
    before: Callable[[], None] | None = None  # set-up run just before this case


@dataclass
class Outcome:
    category: str
    name: str
    argv: list[str]
    expected: str
    code: int | None
    held: bool
    why: str
    wall_s: float
    cpu_s: float
    stderr_tail: str


def tree(p: Path) -> dict:
    """Snapshot of a path: file hashes, link targets, modes (a directory recursively)."""
    if p.is_symlink():
        return {"link": os.readlink(p)}
    if not p.exists():
        return {"missing": True}
    if p.is_file() or not p.is_dir():
        try:
            return {"file": hashlib.sha256(p.read_bytes()).hexdigest(), "mode": stat.S_IMODE(p.stat().st_mode)}
        except OSError:
            return {"special": True}
    out = {"mode": stat.S_IMODE(p.stat().st_mode)}
    for q in sorted(p.rglob("*")):
        rel = q.relative_to(p).as_posix()
        if q.is_symlink():
            out[rel] = "link:" + os.readlink(q)
        elif q.is_file():
            out[rel] = hashlib.sha256(q.read_bytes()).hexdigest()
        else:
            out[rel] = "dir"
    return out


CODE = ROOT  # the package under test (--code)
WALL_FACTOR = 4  # wall-clock guard = 4 x the CPU limit + 30 s (the machine is shared: wall time is not CPU time)


def env() -> dict:
    return {**os.environ, "PYTHONPATH": str(CODE), "MPLBACKEND": "Agg", "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1", "PYTHONWARNINGS": "default"}


def _limit(mem: int, cpu: float | None = None):
    """Address-space cap, and a CPU-time cap (the hang guard that does not depend on the machine's load)."""
    def f():
        resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
        if cpu is not None:
            resource.setrlimit(resource.RLIMIT_CPU, (int(cpu), int(cpu) + 5))
        os.setpgrp()
    return f


def _proc_cpu(pid: int) -> float:
    """CPU [s] used so far by a live process and its children (workers)."""
    total = 0.0
    try:
        f = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        total += sum(int(v) for v in f[11:15]) / os.sysconf("SC_CLK_TCK")
    except OSError:
        pass
    for kid in Path(f"/proc/{pid}/task/{pid}/children").read_text().split() if Path(
            f"/proc/{pid}/task/{pid}/children").exists() else []:
        total += _proc_cpu(int(kid))
    return total


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_case(c: Case, scratch: Path) -> Outcome:
    if c.before:
        c.before()
    snaps = {p: tree(p) for p in c.preserve}
    argv = [sys.executable, "-m", "layout_opt", *c.argv]
    cpu0, t0 = _cpu_children(), time.monotonic()
    why, code, out, err = "", None, "", ""
    with tempfile.TemporaryFile(dir=scratch) as fo, tempfile.TemporaryFile(dir=scratch) as fe:
        proc = subprocess.Popen(argv, stdout=fo, stderr=fe, stdin=subprocess.DEVNULL, env=env(),
                                cwd=c.cwd or scratch, preexec_fn=_limit(c.mem, c.timeout))
        t_sig = None
        try:
            if c.signal:  # signal once the run has used `after` s of its own CPU (start-up is ~1.5 s)
                sig, after = c.signal
                while proc.poll() is None and _proc_cpu(proc.pid) < after:
                    time.sleep(0.05)
                if proc.poll() is None:
                    t_sig = time.monotonic()
                    os.kill(proc.pid, sig)
            code = proc.wait(timeout=WALL_FACTOR * c.timeout + 30)
            if code in (-signal.SIGXCPU, -signal.SIGKILL) and not c.signal:
                why = f"time-out: used its {c.timeout:g} s of CPU (a hang)"
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            why = f"time-out: still running after {WALL_FACTOR * c.timeout + 30:g} s of wall clock (a hang)"
        stopped_in = time.monotonic() - t_sig if t_sig else None
        fo.seek(0)
        fe.seek(0)
        out = fo.read().decode(errors="replace")
        err = fe.read().decode(errors="replace")
    wall, cpu = time.monotonic() - t0, _cpu_children() - cpu0
    res = subprocess.CompletedProcess(c.argv, code, out, err)
    res.stopped_in = stopped_in  # type: ignore[attr-defined]
    res.signalled = t_sig is not None  # type: ignore[attr-defined]
    if not why:
        why = judge(c, res, snaps)
    expected = f"exit {'/'.join(map(str, c.codes))}" + (f", stderr ~ /{c.err}/" if c.err else "")
    return Outcome(c.category, c.name, c.argv, expected, code, not why, why, round(wall, 2), round(cpu, 2),
                   err[-600:])


def judge(c: Case, res, snaps) -> str:
    code, out, err = res.returncode, res.stdout, res.stderr
    if code not in c.codes:
        return f"exit {code}, expected {c.codes}; stderr: {err.strip()[-300:]!r}"
    for bad in BAD_MARKERS:
        if bad in err or bad in out:
            return f"{bad!r} in the output"
    if code == 2 and c.one_line:
        lines = err.splitlines()
        if len(lines) != 1 or not lines[0].startswith("layout-opt: error: "):
            return f"exit 2 but stderr is not one 'layout-opt: error:' line: {err[-300:]!r}"
    if c.err and not re.search(c.err, err):
        return f"stderr does not match /{c.err}/: {err.strip()[-300:]!r}"
    if c.out and not re.search(c.out, out):
        return f"stdout does not match /{c.out}/: {out.strip()[-300:]!r}"
    for p, before in snaps.items():
        if tree(p) != before:
            return f"{p} changed"
    if c.check:
        msg = c.check(res)
        if msg:
            return msg
    return ""


# -- scratch inputs ------------------------------------------------------------------------------------------

class Scratch:
    def __init__(self, root: Path):
        self.root = root
        self.k = 0

    def path(self, stem: str) -> Path:
        self.k += 1
        return self.root / f"{self.k:04d}-{stem}"

    def file(self, stem: str, text: str | bytes) -> Path:
        p = self.path(stem)
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text)
        return p

    def foreign_dir(self, stem: str, with_input: Path | None = None) -> Path:
        d = self.path(stem)
        d.mkdir()
        (d / "notes.md").write_text("the user's notes\n")
        (d / "data").mkdir()
        (d / "data" / "measurements.csv").write_text("t,a\n0,1\n")
        if with_input is not None:
            shutil.copy(with_input, d / with_input.name)
        return d


def with_key(text: str, key: str, value: str) -> str:
    lines, done = [], False
    for ln in text.splitlines():
        if ln.startswith(f"{key}:"):
            lines.append(f"{key}: {value}")
            done = True
        else:
            lines.append(ln)
    if not done:
        lines.append(f"{key}: {value}")
    return "\n".join(lines) + "\n"


def bomb_anchors() -> str:
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    prev = "a"
    for c in "bcdefghi":
        lines.append(f"{c}: &{c} [" + ", ".join([f"*{prev}"] * 9) + "]")
        prev = c
    return "\n".join(lines) + "\n"


def layout_text(name: str, positions, axes, size: float = 0.035, extra: str = "", units: int = 1) -> str:
    lines = [f"name: {name}", f"size: {size!r}"]
    if units > 1:
        groups = [[f"A{k + j + 1}" for j in range(units)] for k in range(0, len(positions), units)]
        lines.append("units: " + str(groups).replace("'", ""))
    if extra:
        lines.append(extra.rstrip("\n"))
    lines.append("accelerometers:")
    for i, (p, u) in enumerate(zip(positions, axes, strict=True)):
        lines.append(f"  - {{name: A{i + 1}, position: [{', '.join(repr(float(x)) for x in p)}], "
                     f"axis: [{', '.join(repr(float(x)) for x in u)}]}}")
    return "\n".join(lines) + "\n"


def paper_geometry():
    import yaml

    data = yaml.safe_load(LAYOUT_TEXT)
    return [a["position"] for a in data["accelerometers"]], [a["axis"] for a in data["accelerometers"]]


# -- the campaign --------------------------------------------------------------------------------------------

def build(s: Scratch, rng: random.Random, quick: bool) -> list[Case]:
    import math

    cases: list[Case] = []
    add = cases.append
    pos, ax = paper_geometry()
    small = s.file("small.yaml", SMALL_PROBLEM.format(name="small", starts=2))
    layout = s.file("paper-spherical-12.yaml", LAYOUT_TEXT)
    sweep = s.file("sweep.yaml", f"name: tiny-sweep\nbase: {small}\nsolver: {{name: \"nlopt:LD_SLSQP\", starts: 1, "
                   "seed: 0}\nfamilies:\n  - label: a\n    set: {units: dual}\n    n: [6]\n")
    pareto = s.file("pareto.yaml", SMALL_PROBLEM.format(name="tiny-front", starts=1)
                    + "pareto: {objectives: [gdop, n], values: [6, 8], starts: 1, seed: 0}\n")
    with_out = {  # command -> argv before --out (the refusal must come before any computation)
        "optimize": ["optimize", str(small), "--quiet"],
        "redundancy": ["redundancy", str(layout)],
        "sweep": ["sweep", str(sweep), "--quiet"],
        "pareto": ["pareto", str(pareto), "--quiet"],
        "paper": ["paper", "--no-figures"],
        "isolability": ["isolability", "--n", "9"],
        "bench": ["bench", "--quick"],
        "crb-study": ["crb-study"],
    }

    # ---- outdir (items 1, 6, 11): every command, every kind of path that must be refused ----
    n0 = len(cases)
    for cmd, base in with_out.items():
        d = s.foreign_dir(f"proj-{cmd}", with_input=layout)
        add(Case("outdir", f"{cmd}: --out onto a user's directory (input and notes inside)", [*base, "--out", str(d)],
                 err="not a layout-opt result directory", preserve=[d]))
        e = s.path(f"empty-{cmd}")
        e.mkdir()
        (e / ".hidden-notes").write_text("x")
        if cmd in ("optimize", "redundancy", "paper"):
            add(Case("outdir", f"{cmd}: --out onto a directory holding only a dotfile", [*base, "--out", str(e)],
                 err="not a layout-opt result directory", preserve=[e]))
        f = s.file(f"file-{cmd}.txt", "a user's file\n")
        add(Case("outdir", f"{cmd}: --out onto a file", [*base, "--out", str(f)], err="not a directory",
                 preserve=[f]))
        tgt = s.foreign_dir(f"target-{cmd}")
        link = s.path(f"link-{cmd}")
        link.symlink_to(tgt)
        add(Case("outdir", f"{cmd}: --out onto a symlink to a directory", [*base, "--out", str(link)],
                 err="symbolic link", preserve=[link, tgt]))
        dl = s.path(f"dangling-{cmd}")
        dl.symlink_to(s.root / "nowhere")
        if cmd in ("optimize", "redundancy", "paper"):
            add(Case("outdir", f"{cmd}: --out onto a dangling symlink", [*base, "--out", str(dl)], err="symbolic link",
                 preserve=[dl]))
        cwd = s.foreign_dir(f"cwd-{cmd}")
        add(Case("outdir", f"{cmd}: --out .", [*base, "--out", "."], err="current directory", preserve=[cwd],
                 cwd=cwd))
        if cmd in ("optimize", "redundancy", "paper"):
            add(Case("outdir", f"{cmd}: --out ..", [*base, "--out", ".."], err="current directory", cwd=cwd,
                     preserve=[cwd]))
        ro = s.path(f"readonly-{cmd}")
        ro.mkdir()
        ro.chmod(0o555)
        add(Case("outdir", f"{cmd}: --out onto a read-only directory", [*base, "--out", str(ro)], err="read-only",
                 preserve=[ro]))
        rop = s.path(f"roparent-{cmd}")
        rop.mkdir()
        rop.chmod(0o555)
        add(Case("outdir", f"{cmd}: --out inside a read-only directory", [*base, "--out", str(rop / "new")],
                 err="read-only", preserve=[rop]))
        add(Case("outdir", f"{cmd}: --out under a file", [*base, "--out", str(f) + "/sub"], err="not a directory",
                 preserve=[f]))
        add(Case("outdir", f"{cmd}: --out name ending in a newline", [*base, "--out", str(s.path("esc")) + "\n"],
                 err="control characters"))
    for c in cases[n0:]:
        c.timeout = 20.0  # a refusal comes before any computation
    # result directories: the run replaces its own files, keeps the user's; --force into a foreign directory
    for cmd in ("optimize", "redundancy", "sweep", "pareto", "paper"):
        base = with_out[cmd]
        res = s.path(f"result-{cmd}")

        def make_result(res=res, base=base):
            subprocess.run([sys.executable, "-m", "layout_opt", *base, "--out", str(res)], env=env(),
                           capture_output=True, cwd=s.root, timeout=120)
            (res / "notes.md").write_text("notes kept\n")

        def kept(r, res=res):
            man = json.loads((res / ".layout-opt.json").read_text())
            if (res / "notes.md").read_text() != "notes kept\n":
                return "the user's notes were not kept"
            missing = [f for f in man["files"] if not (res / f).exists()]
            return f"manifest names missing files {missing}" if missing else None
        add(Case("outdir", f"{cmd}: rerun into its own result directory keeps the user's notes",
                 [*base, "--out", str(res)], codes=(0,), before=make_result, check=kept, timeout=120))
        fd = s.foreign_dir(f"force-{cmd}")

        def forced(r, fd=fd):
            ok = (fd / "notes.md").read_text() == "the user's notes\n" and (fd / "data/measurements.csv").exists()
            return None if ok and (fd / ".layout-opt.json").exists() else "--force lost the user's files"
        add(Case("outdir", f"{cmd}: --force into a user's directory keeps its files", [*base, "--out", str(fd),
                 "--force"], codes=(0,), check=forced, timeout=120))
    # export writes one file
    for fmt, suffix in (("csv", "csv"), ("json", "json"), ("mat", "mat")):
        f = s.file(f"precious.{suffix}", "precious\n")
        d = s.foreign_dir(f"exportdir-{fmt}")
        link = s.path(f"exportlink.{suffix}")
        link.symlink_to(f)
        for what, target, pres in (("an existing directory", d, [d]), ("a symlink", link, [link, f]),
                                   ("a path under a file", Path(str(f) + "/x"), [f])):
            add(Case("outdir", f"export --format {fmt} --out onto {what}",
                     ["export", str(layout), "--format", fmt, "--out", str(target)], codes=(2,), preserve=pres))

    # ---- yaml (items 2, 6, 11): hostile YAML text ----
    bomb = bomb_anchors()
    for key in ("name", "n", "size", "objective", "model", "mount", "solver"):
        p = s.file(f"bomb-{key}.yaml", bomb + with_key(PROBLEM_TEXT, key, "*i"))
        add(Case("yaml", f"alias bomb at problem key {key} (optimize)", ["optimize", str(p), "--out",
                 str(s.path("o"))], err="alias bomb", timeout=30))
    for key in ("size", "accelerometers"):
        p = s.file(f"bomb-layout-{key}.yaml", bomb + with_key(LAYOUT_TEXT, key, "*i"))
        for cmd in (["evaluate"], ["redundancy"], ["export", "--format", "csv", "--out", str(s.path("x.csv"))],
                    ["crb", "--omega", "1", "0", "0"]):
            add(Case("yaml", f"alias bomb at layout key {key} ({cmd[0]})", [cmd[0], str(p), *cmd[1:]],
                     err="alias bomb", timeout=30))
    pb = s.file("bomb-sens.yaml", bomb + PROBLEM_TEXT + "sensitivity: {position_error: *i, axis_error: 0.01}\n")
    add(Case("yaml", "alias bomb in a sensitivity section", ["sensitivity", str(layout), "--problem", str(pb)],
             err="alias bomb", timeout=30))
    add(Case("yaml", "alias bomb as verify --problem", ["verify", str(layout), "--problem",
             str(s.file("bomb-verify.yaml", bomb + with_key(PROBLEM_TEXT, "n", "*i")))], err="alias bomb", timeout=30))
    add(Case("yaml", "alias bomb in a sweep file", ["sweep", str(s.file("bomb-sweep.yaml", bomb + "name: *i\n")),
             "--out", str(s.path("o"))], err="alias bomb", timeout=30))
    add(Case("yaml", "alias bomb in a pareto file", ["pareto", str(s.file("bomb-pareto.yaml", bomb + PROBLEM_TEXT
             + "pareto: {objectives: *i}\n")), "--out", str(s.path("o"))], err="alias bomb", timeout=30))
    add(Case("yaml", "self-referencing alias", ["evaluate", str(s.file("loop.yaml", "a: &a [1, *a]\n" + LAYOUT_TEXT))],
             codes=(2,), timeout=30))
    add(Case("yaml", "small anchors and aliases still work", ["evaluate", str(s.file("anch.yaml", LAYOUT_TEXT.replace(
        "size: 0.035", "size: &s 0.035\nmeta: {again: *s}", 1)))], codes=(0,)))
    for depth in (200, 5000, 50000):
        for cmd in ("evaluate", "redundancy"):
            p = s.file(f"deep{depth}.yaml", LAYOUT_TEXT.replace("size: 0.035", "size: " + "[" * depth + "]" * depth))
            add(Case("yaml", f"nesting depth {depth} ({cmd})", [cmd, str(p)], timeout=30))
        p = s.file(f"deepmap{depth}.yaml", PROBLEM_TEXT + "x: " + "{a: " * depth + "1" + "}" * depth + "\n")
        add(Case("yaml", f"nested mappings depth {depth} in a problem", ["optimize", str(p), "--out",
                 str(s.path("o"))], timeout=30))
    for cmd in (["evaluate"], ["redundancy"], ["verify", "--problem", str(MODEL6)], ["crb", "--omega", "1", "0", "0"]):
        add(Case("yaml", f"/dev/zero as the layout ({cmd[0]})", [cmd[0], "/dev/zero", *cmd[1:]], timeout=30))
    add(Case("yaml", "/dev/zero as the problem", ["optimize", "/dev/zero", "--out", str(s.path("o"))], timeout=30))
    add(Case("yaml", "/dev/zero as --problem", ["sensitivity", str(layout), "--problem", "/dev/zero"], timeout=30))
    add(Case("yaml", "/dev/null as the layout", ["evaluate", "/dev/null"]))
    add(Case("yaml", "a directory as the layout", ["evaluate", str(s.root)]))
    add(Case("yaml", "a missing layout file", ["evaluate", str(s.path("missing.yaml"))]))
    add(Case("yaml", "binary garbage", ["evaluate", str(s.file("garbage.yaml", bytes(range(256)) * 8))]))
    add(Case("yaml", "not UTF-8", ["evaluate", str(s.file("latin1.yaml", LAYOUT_TEXT.replace(
        "Table I", "Tabl\xe9 I").encode("latin-1")))]))
    add(Case("yaml", "a YAML list at the top", ["evaluate", str(s.file("list.yaml", "- 1\n- 2\n"))]))
    add(Case("yaml", "a scalar at the top", ["optimize", str(s.file("scalar.yaml", "42\n"))]))
    add(Case("yaml", "an empty file", ["evaluate", str(s.file("empty.yaml", ""))]))
    add(Case("yaml", "a python tag", ["evaluate", str(s.file("tag.yaml", "x: !!python/object/apply:os.system ['true']\n"
                                                         + LAYOUT_TEXT))]))
    add(Case("yaml", "a custom tag", ["optimize", str(s.file("tag2.yaml", with_key(PROBLEM_TEXT, "size",
                                                                                   "!mm 35"))), "--out",
             str(s.path("o"))]))
    add(Case("yaml", "tab indentation", ["evaluate", str(s.file("tab.yaml", LAYOUT_TEXT.replace("  - ", "\t- ")))]))
    add(Case("yaml", "unterminated flow sequence", ["evaluate", str(s.file("unterm.yaml",
                                                                            LAYOUT_TEXT.replace("]}", "}", 1)))]))
    for key, dup in (("size", "size: 0.05"), ("n", "n: 10"), ("model", 'model: "9"'), ("name", "name: other")):
        p = s.file(f"dup-{key}.yaml", PROBLEM_TEXT + dup + "\n")
        add(Case("yaml", f"duplicate problem key {key}", ["optimize", str(p), "--out", str(s.path("o"))],
                 err=rf"duplicate key '?{key}'?|{key}.*duplicate"))
    p = s.file("dup-layout.yaml", LAYOUT_TEXT + "size: 0.05\n")
    add(Case("yaml", "duplicate layout key size", ["evaluate", str(p)], err="duplicate"))
    p = s.file("dup-acc.yaml", LAYOUT_TEXT.replace("{name: A1,", "{name: A1, name: A9,", 1))
    add(Case("yaml", "duplicate key inside an accelerometer", ["evaluate", str(p)], err="duplicate"))
    p = s.file("dup-sens.yaml", PROBLEM_TEXT + "sensitivity: {position_error: 0.001, axis_error: 0.01, "
               "axis_error: 0.02}\n")
    add(Case("yaml", "duplicate key in a sensitivity section", ["sensitivity", str(layout), "--problem", str(p)],
             err="duplicate"))
    for digits in (400, 100000):
        big = "9" * digits
        add(Case("yaml", f"{digits}-digit integer as n", ["optimize", str(s.file(f"bigint{digits}.yaml", with_key(
            PROBLEM_TEXT, "n", big))), "--out", str(s.path("o"))], timeout=30))
        add(Case("yaml", f"{digits}-digit integer as size (layout)", ["evaluate", str(s.file(
            f"bigint-size{digits}.yaml", with_key(LAYOUT_TEXT, "size", big)))], timeout=30))
        add(Case("yaml", f"{digits}-digit integer as starts", ["optimize", str(s.file(f"bigstarts{digits}.yaml",
                 with_key(PROBLEM_TEXT, "solver", f"{{name: ipopt, starts: {big}, seed: 0}}"))), "--out",
                 str(s.path("o"))], timeout=30))
        add(Case("yaml", f"{digits}-digit integer as seed", ["optimize", str(s.file(f"bigseed{digits}.yaml",
                 with_key(PROBLEM_TEXT, "solver", f"{{name: ipopt, starts: 1, seed: {big}}}"))), "--out",
                 str(s.path("o"))], timeout=30))
    add(Case("yaml", "400-digit integer in a position", ["evaluate", str(s.file("bigpos.yaml", LAYOUT_TEXT.replace(
        "position: [", "position: [" + "9" * 400 + ", ", 1).replace(", 0.0", "", 1)))], timeout=30))
    for text, value in (("35e-3", 0.035), ("3.5e-2", 0.035), ("35E-3", 0.035), ("0.035", 0.035), ("3.5E-02", 0.035)):
        add(Case("yaml", f"size: {text} read as a number", ["evaluate", str(s.file("size-" + text + ".yaml", with_key(
            LAYOUT_TEXT, "size", text))), "--json"], codes=(0,),
            check=lambda r, v=value: None if abs(json.loads(r.stdout)["size"] - v) < 1e-15 else "size not read"))
    for key, value, pat in (("name", "'" + "x" * 300 + "'", "name"), ("name", '"escape\\n"', "name"),
                            ("name", '"../../etc"', "name"), ("name", '".."', "name"),
                            ("name", '"a\\tb"', "name"), ("name", "123", None), ("name", "null", "name")):
        for kind in ("problem", "layout"):
            txt = PROBLEM_TEXT if kind == "problem" else LAYOUT_TEXT
            p = s.file(f"name-{kind}.yaml", with_key(txt, key, value))
            argv = ["optimize", str(p), "--quiet"] if kind == "problem" else ["redundancy", str(p)]
            codes = (2,) if pat else (0, 2)
            add(Case("yaml", f"{kind} name {value[:20]!s}", argv, codes=codes, err=pat, cwd=s.root,
                     timeout=60, check=lambda r: None if not list(s.root.glob("results/*\n*")) else
                     "a result directory with a newline in its name"))

    # ---- values (items 6, 7, 11): numbers a careless user types ----
    def lay(name, positions=pos, axes=ax, size=0.035, extra=""):
        return s.file(f"{name}.yaml", layout_text(name, positions, axes, size, extra))

    tiny = [[1e-320 * (1 if a > 0 else -1 if a < 0 else 0) for a in u] for u in ax]
    huge = [[1e308 * (1 if a > 0 else -1 if a < 0 else 0) for a in u] for u in ax]

    def same_gdop(r, tag="paper"):
        try:
            g = json.loads(r.stdout)["gdop"]
        except (ValueError, KeyError):
            return "no JSON gdop"
        return None if g is not None and math.isfinite(g) and g > 0 else f"gdop {g}"
    for name, axes_ in (("axes-1e-320", tiny), ("axes-1e308", huge),
                        ("axes-mixed", [[u[0] * 1e300, u[1] * 1e300, u[2] * 1e300] for u in ax])):
        p = lay(name, axes=axes_)
        for cmd in (["evaluate", "--json"], ["redundancy", "--json"], ["export", "--format", "json"]):
            add(Case("values", f"{name} ({cmd[0]})", [cmd[0], str(p), *cmd[1:]], codes=(0,),
                     check=same_gdop if cmd[0] == "evaluate" else None))
    p = lay("axis-1e308-1e308-0", axes=[[1e308, 1e308, 0]] + ax[1:])
    add(Case("values", "axis [1e308, 1e308, 0] normalised, not zero", ["evaluate", str(p), "--json"], codes=(0,),
             check=same_gdop))
    for name, axis in (("zero-axis", [0, 0, 0]), ("nan-axis", [".nan", 0, 0]), ("inf-axis", [".inf", 0, 0]),
                       ("short-axis", [1, 0]), ("long-axis", [1, 0, 0, 0]), ("string-axis", ["x", 0, 0]),
                       ("bool-axis", ["true", 0, 0]), ("nested-axis", [[1], 0, 0])):
        txt = LAYOUT_TEXT.replace("axis: [", "axis: [" + ", ".join(map(str, axis)) + "] #", 1)
        txt = re.sub(r"\] #[^}]*\}", "]}", txt, count=1)
        p = s.file(f"{name}.yaml", txt)
        for cmd in (["evaluate"], ["redundancy"]):
            add(Case("values", f"{name} ({cmd[0]})", [cmd[0], str(p), *cmd[1:]], err="accelerometers"))
    for name, position in (("nan-pos", [".nan", 0, 0]), ("inf-pos", ["-.inf", 0, 0]), ("short-pos", [0.035]),
                           ("str-pos", ["'0.035'", 0, 0])):
        txt = re.sub(r"position: \[[^\]]*\]", "position: [" + ", ".join(map(str, position)) + "]", LAYOUT_TEXT,
                     count=1)
        p = s.file(f"{name}.yaml", txt)
        for cmd in ("evaluate", "redundancy", "export"):
            extra = ["--format", "csv"] if cmd == "export" else []
            add(Case("values", f"{name} ({cmd})", [cmd, str(p), *extra], err="accelerometers"))
    p = lay("scaled-1e300", positions=[[x * 1e300 for x in q] for q in pos])
    for cmd in (["evaluate"], ["redundancy"], ["verify", "--problem", str(MODEL6)], ["export", "--format", "csv"]):
        add(Case("values", f"positions scaled by 1e300 ({cmd[0]})", [cmd[0], str(p), *cmd[1:]], codes=(2,)))
    p = lay("scaled-1e-300", positions=[[x * 1e-300 for x in q] for q in pos], size=1e-300)
    add(Case("values", "positions and size scaled by 1e-300", ["evaluate", str(p)], codes=(2,)))
    origin = lay("all-at-origin", positions=[[0, 0, 0]] * 12)
    for cmd in (["evaluate"], ["evaluate", "--json"], ["redundancy"], ["redundancy", "--json"],
                ["verify", "--problem", str(MODEL6)], ["crb", "--omega", "1", "0", "0"],
                ["export", "--format", "csv"], ["sensitivity", "--problem", str(PROBLEMS / "sensitivity-paper.yaml"),
                                                "--samples", "200"]):
        add(Case("values", f"every sensor at the origin ({' '.join(cmd[:2])})", [cmd[0], str(origin), *cmd[1:]],
                 codes=(0, 1, 2)))
    one = lay("all-at-one-point", positions=[[0.035, 0, 0]] * 12)
    for cmd in (["evaluate"], ["redundancy"], ["verify", "--problem", str(MODEL6)]):
        add(Case("values", f"every sensor at one point ({cmd[0]})", [cmd[0], str(one), *cmd[1:]], codes=(0, 1, 2)))
    for size in ("1e308", "1e-308", "0", "-0.035", ".inf", ".nan", "'big'", "true"):
        add(Case("values", f"layout size {size}", ["evaluate", str(s.file("size.yaml", with_key(LAYOUT_TEXT, "size",
                                                                                                size)))],
                 err="size"))
        add(Case("values", f"problem size {size}", ["optimize", str(s.file("psize.yaml", with_key(PROBLEM_TEXT, "size",
                                                                                                 size))),
                                                    "--out", str(s.path("o"))], err="size"))
    for size, warn in (("50", True), ("35", True), ("0.0005", True), ("12", True), ("0.035", False), ("2", False)):
        def warned(r, warn=warn):
            lines = [ln for ln in r.stderr.splitlines() if "mm" in ln or "size" in ln]
            if warn and len(lines) != 1:
                return f"expected one warning line for the size, got {r.stderr!r}"
            if not warn and r.stderr.strip() and "decoding" not in r.stderr:
                return f"unexpected stderr {r.stderr!r}"
            return None
        scaled = [[x * float(size) / 0.035 for x in q] for q in pos]
        add(Case("values", f"layout size {size} m ({'warns' if warn else 'quiet'})",
                 ["evaluate", str(lay(f"size{size}", positions=scaled, size=float(size)))], codes=(0,), check=warned))
    add(Case("values", "problem size 50 (mm typed as m) warns", ["optimize", str(s.file("p50.yaml", with_key(
        SMALL_PROBLEM.format(name="p50", starts=1), "size", "50"))), "--out", str(s.path("o")), "--quiet"], codes=(0,),
        err=r"size"))
    for key, value in (("n", "0"), ("n", "-3"), ("n", "5"), ("n", "6.5"), ("n", "'twelve'"), ("n", "true"),
                       ("n", "1e3"), ("model", '"7"'), ("model", "[6]"), ("objective", "fastest"),
                       ("objective", "[]"), ("mount", "donut"), ("units", "quad"), ("axes", "sideways"),
                       ("solver", "{name: ipopt, starts: 0, seed: 0}"), ("solver", "{name: ipopt, starts: -1}"),
                       ("solver", "{name: nosuch, starts: 1}"), ("solver", "{name: ipopt, starts: 1, seed: -5}"),
                       ("solver", "{name: ipopt, starts: 1.5}"), ("solver", "ipopt"),
                       ("constraints", "{gdop: 1}"), ("constraints", "[{term: nosuch, max: 1}]"),
                       ("references", "[nosuch.yaml]"), ("references", "7"), ("min_separation", "-1"),
                       ("min_separation", ".nan"), ("description", "[1, 2]")):
        add(Case("values", f"problem {key}: {value}", ["optimize", str(s.file("pv.yaml", with_key(PROBLEM_TEXT, key,
                                                                                                 value))),
                                                       "--out", str(s.path("o"))], err=key if key not in (
                                                           "references",) else "references|nosuch"))
    for key, value in (("sizee", "0.035"), ("Mount", "sphere"), ("objetive", "gdop"), ("half_width", "0.01"),
                       ("solver", "{name: ipopt, starts: 1, sede: 0}")):
        add(Case("values", f"unknown / misplaced key {key}", ["optimize", str(s.file("uk.yaml", with_key(PROBLEM_TEXT,
                                                                                                        key, value))),
                                                              "--out", str(s.path("o"))],
                 err=key.split(":")[0] if key != "solver" else "sede"))
    cube = (PROBLEMS / "cube-single-12.yaml").read_text()
    for key in ("half_width", "height", "radius"):
        add(Case("values", f"{key} on a cube", ["optimize", str(s.file("cubek.yaml", cube + f"{key}: 0.01\n")),
                                                "--out", str(s.path("o"))], err=key))
    for key, value in (("colour", "red"), ("position", "[0, 0, 0]"), ("name", "'A1'")):
        txt = LAYOUT_TEXT.replace("{name: A1,", f"{{name: A1, {key}: {value}," if key != "name" else "{name: A1,", 1)
        if key == "name":
            txt = LAYOUT_TEXT.replace("{name: A2,", "{name: A1,", 1)
        add(Case("values", f"accelerometer key {key} (unknown / duplicate)", ["evaluate", str(s.file("ak.yaml", txt))],
                 err="accelerometers|A1|name|duplicate"))
    add(Case("values", "layout unknown key", ["evaluate", str(s.file("luk.yaml", LAYOUT_TEXT + "sise: 0.035\n"))],
             err="sise"))
    sens_p = PROBLEM_TEXT
    for section, pat in (("{position_error: -1, axis_error: 0.01}", "position_error"),
                         ("{position_error: .nan, axis_error: 0.01}", "position_error"),
                         ("{position_error: 0.001, axis_error: 0.01, samples: 0}", "samples"),
                         ("{position_error: 0.001, axis_error: 0.01, samples: 1e12}", "samples"),
                         ("{position_error: 0.001, axis_error: 0.01, distribution: cauchy}", "distribution"),
                         ("{position_error: 0.001, axis_errr: 0.01}", "axis_errr"),
                         ("{position_error: 0.001, axis_error: 0.01, model: 7}", "model"),
                         ("[1, 2]", "sensitivity")):
        add(Case("values", f"sensitivity section {section[:40]}", ["sensitivity", str(layout), "--problem",
                 str(s.file("sens.yaml", sens_p + f"sensitivity: {section}\n"))], err=pat))

    # ---- flags (item 11) ----
    flag_cases = [
        (["evaluate", str(layout), "--rtol", "10"], "rtol"), (["evaluate", str(layout), "--rtol", "-1"], "rtol"),
        (["evaluate", str(layout), "--rtol", "nan"], "rtol"), (["evaluate", str(layout), "--rtol", "1"], "rtol"),
        (["evaluate", str(layout), "--model", "7"], "model"), (["evaluate", str(layout), "--noise-density", "-1",
                                                               "--bandwidth", "10"], "noise"),
        (["evaluate", str(layout), "--noise-density", "nan", "--bandwidth", "10"], "noise"),
        (["evaluate", str(layout), "--bandwidth", "inf", "--noise-density", "10"], "bandwidth"),
        (["optimize", str(small), "--workers", "16"], "workers"), (["optimize", str(small), "--workers", "0"],
                                                                   "workers"),
        (["optimize", str(small), "--workers", "99999999999999999999"], "workers"),
        (["optimize", str(small), "--starts", "0"], "starts"), (["optimize", str(small), "--starts", "-5"], "starts"),
        (["optimize", str(small), "--starts", "1e3"], "starts"), (["optimize", str(small), "--seed", "-1"], "seed"),
        (["optimize", str(small), "--solver", "nosuch"], "solver"),
        (["optimize", str(small), "--starts", "9" * 400], "starts"),
        (["sweep", str(sweep), "--workers", "16"], "workers"), (["sweep", str(sweep), "--workers", "-1"], "workers"),
        (["crb-study", "--workers", "16", "--out", str(s.path("o"))], "workers"),
        (["pareto", str(pareto), "--points", "0"], "points"), (["pareto", str(pareto), "--starts", "-1"], "starts"),
        (["redundancy", str(layout), "--k-max", "99"], "k-max"), (["redundancy", str(layout), "--trials", "-1",
                                                                  "--fdi"], "trials"),
        (["redundancy", str(layout), "--sigma", "-1", "--fdi"], "sigma"),
        (["redundancy", str(layout), "--fdi", "--trials", "9" * 30], "trials|fdi"),
        (["sensitivity", str(layout), "--problem", str(PROBLEMS / "sensitivity-paper.yaml"), "--samples", "0"],
         "samples"),
        (["sensitivity", str(layout), "--problem", str(PROBLEMS / "sensitivity-paper.yaml"), "--samples",
          "10000000000000"], "samples"),
        (["crb", str(layout), "--omega", "nan", "0", "0"], "omega"),
        (["crb", str(layout), "--omega", "1", "0", "0", "--sigma", "-1"], "sigma"),
        (["crb", str(layout), "--omega", "1e308", "1e308", "0"], "omega"),
        (["crb", str(layout), "--omega", "1", "0", "0", "--window", "-3"], "window"),
        (["verify", str(layout), "--gradient-tol", "-1", "--problem", str(MODEL6)], "gradient"),
        (["verify", str(layout), "--zero-tol", "nan", "--problem", str(MODEL6)], "zero"),
        (["compare", str(layout), str(layout), "--tol", "-1"], "tol"),
        (["isolability", "--n", "3", "--out", str(s.path("o"))], "n"),
        (["isolability", "--n", "100000", "--out", str(s.path("o"))], "n"),
        (["nosuchcommand"], "invalid choice|nosuch"), (["evaluate"], "required|file"),
        (["evaluate", str(layout), "--bogus"], "unrecognized|bogus"),
    ]
    for argv, pat in flag_cases:
        out_needed = argv[0] in ("optimize", "sweep", "pareto") and "--out" not in argv
        add(Case("flags", " ".join(a if len(a) < 30 else a[:12] + "..." for a in argv[:1] + argv[2:]),
                 argv + (["--out", str(s.path("o"))] if out_needed else []), err=pat, timeout=60))
    add(Case("flags", "optimize --workers 16 --force-workers is allowed", ["optimize", str(small), "--workers", "16",
             "--force-workers", "--starts", "2", "--out", str(s.path("o")), "--quiet"], codes=(0,), timeout=120))
    add(Case("flags", "evaluate --rtol 1e-6 accepted", ["evaluate", str(layout), "--rtol", "1e-6"], codes=(0,)))

    # ---- degenerate layouts (items 8, 9) ----
    import numpy as np

    ang = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    eq = (0.035 * np.c_[np.cos(ang), np.sin(ang), 0 * ang]).tolist()
    degenerate = {
        "parallel-axes-6": (eq, [[0, 0, 1]] * 6, 1),
        "radial-axes-12": (pos, [[x / 0.035 for x in q] for q in pos], 1),
        "one-point-triads": ([[0, 0, 0.035]] * 12, np.vstack([np.eye(3)] * 4).tolist(), 3),
        "coplanar-tangent-6": (eq, [[-np.sin(a), np.cos(a), 0] for a in ang], 1),
        "two-points-12": ([[0.035, 0, 0]] * 6 + [[-0.035, 0, 0]] * 6, (ax * 1), 1),
        "duplicate-sensors-12": ([pos[0]] * 12, [ax[0]] * 12, 1),
        "axes-along-x-12": (pos, [[1, 0, 0]] * 12, 1),
        "paper-minus-half": (pos[:6], ax[:6], 1),
        "rank3-line": ([[0.035 * k / 6, 0, 0] for k in range(12)], [[1, 0, 0]] * 12, 1),
        "origin-12": ([[0, 0, 0]] * 12, ax, 1),
    }
    dfiles = {}
    for name, (p_, a_, units) in degenerate.items():
        dfiles[name] = s.file(f"{name}.yaml", layout_text(name, p_, a_, 0.035, units=units))
    verify_problems = {1: [MODEL6], 3: [PROBLEMS / "triaxial-12.yaml"]}
    for name, f in dfiles.items():
        units = degenerate[name][2]
        for prob in verify_problems[units]:
            for js in ([], ["--json"]):
                def vcheck(r, js=js):
                    if r.returncode == 2:
                        return None
                    if js:
                        try:
                            d = json.loads(r.stdout)
                        except ValueError:
                            return "--json output is not JSON"
                        return None if "classification" in d or "fits" in d else "no classification in JSON"
                    return None if "classification" in r.stdout or "does not fit" in r.stdout or "fits" in r.stdout \
                        else "no classification in the report"
                add(Case("degenerate", f"verify {name} on {prob.stem}{' --json' if js else ''}",
                         ["verify", str(f), "--problem", str(prob), *js], codes=(0, 1, 2), check=vcheck))

    def rcheck(r):
        txt = r.stdout
        if "tolerates" in txt and re.search(r"not identif|does not identify|cannot", txt) is None:
            rk = re.search(r"rank (\d+)", txt)
            if rk and int(rk.group(1)) < 6:
                return "claims tolerance for a layout that does not identify (f, alpha)"
        return None

    def rjson(r):
        if r.returncode != 0:
            return None
        try:
            d = json.loads(r.stdout)
        except ValueError:
            return "--json output is not JSON"
        txt = json.dumps(d)
        if '"identifies": false' in txt or '"identifiable": false' in txt:
            tol = d.get("tolerates") or d.get("failures", {}).get("tolerates") if isinstance(d.get("failures"), dict) \
                else d.get("tolerates")
            if tol not in (None, 0, -1):
                return f"non-identifying layout reports tolerates {tol}"
        return None
    for name, f in dfiles.items():
        for model in (None,):
            m = ["--model", model] if model else []
            add(Case("degenerate", f"redundancy {name}{' model ' + model if model else ''}",
                     ["redundancy", str(f), *m], codes=(0, 1, 2), check=rcheck))
        add(Case("degenerate", f"redundancy {name} --json", ["redundancy", str(f), "--json"], codes=(0, 1, 2),
                 check=rjson))
    rank3 = dfiles["rank3-line"]
    add(Case("degenerate", "rank-deficient layout says so first", ["redundancy", str(rank3)], codes=(0, 1, 2),
             check=lambda r: None if r.returncode == 2 or re.search(r"not identif|does not identify",
                                                                     r.stdout[:600]) else
             "the report does not say first that (f, alpha) are not identifiable"))

    # ---- model defaults (item 12) ----
    opt_out = s.path("opt-model6")

    def make_opt():
        subprocess.run([sys.executable, "-m", "layout_opt", "optimize", str(small), "--out", str(opt_out), "--quiet"],
                       env=env(), capture_output=True, cwd=s.root, timeout=120)
    add(Case("defaults", "redundancy of an optimize layout defaults to its design model and says so",
             ["redundancy", str(opt_out / "layout.yaml")], codes=(0,), before=make_opt,
             out=r"^decoding with model 6 \(the model this layout was designed for\)"))
    add(Case("defaults", "redundancy --json of an optimize layout: model 6",
             ["redundancy", str(opt_out / "layout.yaml"), "--json"], codes=(0,),
             check=lambda r: None if '"6"' in r.stdout or ': 6' in r.stdout else "not model 6"))
    add(Case("defaults", "redundancy without a design model names its default", ["redundancy", str(layout)],
             codes=(0,), out=r"^decoding with model 9 \(a default"))
    cyl = (PROBLEMS / "cylinder-single-12.yaml").read_text()
    for design, prob_text in (("6", PROBLEM_TEXT), ("6-cyl", cyl), ("9", (PROBLEMS / "paper-sphere-dual-12.yaml")
                                                                 .read_text().replace(
                                                                     "references: [layouts/paper-spherical-12.yaml]",
                                                                     "references: []"))):
        p = s.file(f"sens-min-{design}.yaml", prob_text + "sensitivity: {position_error: 0.001, axis_error: 0.01}\n")
        model = design.split("-")[0]
        add(Case("defaults", f"minimal sensitivity section on a model-{design} problem decodes with model {model}",
                 ["sensitivity", str(layout if design != "6-cyl" else opt_out / "layout.yaml"), "--problem", str(p),
                  "--samples", "300"], codes=(0,), out=rf"decoding with model {model}"))
    for cmd in (["evaluate"], ["verify", "--problem", str(small)], ["export", "--format", "json"],
                ["crb", "--omega", "1", "0", "0"]):
        add(Case("defaults", f"{cmd[0]} of an optimize layout runs", [cmd[0], str(opt_out / "layout.yaml"), *cmd[1:]],
                 codes=(0,)))

    # ---- determinism ----
    for cmd in (["optimize", str(small), "--quiet", "--seed", "3"],):
        outs = [s.path("det-a"), s.path("det-b")]

        def same(r, outs=outs):
            def clean(p):
                d = json.loads((p / "result.json").read_text())
                return json.dumps(_strip_times(d), sort_keys=True)
            return None if clean(outs[0]) == clean(outs[1]) else "two runs with one seed differ"
        add(Case("determinism", "optimize twice with one seed: first", [*cmd, "--out", str(outs[0])], codes=(0,)))
        add(Case("determinism", "optimize twice with one seed: same result.json", [*cmd, "--out", str(outs[1])],
                 codes=(0,), check=same))
    for cmd in (["redundancy", str(layout), "--json"], ["evaluate", str(layout), "--json"],
                ["sensitivity", str(layout), "--problem", str(PROBLEMS / "sensitivity-paper.yaml"), "--samples", "300",
                 "--json"]):
        store = {}

        def first(r, store=store):
            store["out"] = _strip_times(json.loads(r.stdout))
            return None

        def second(r, store=store):
            return None if _strip_times(json.loads(r.stdout)) == store.get("out") else "two runs differ"
        add(Case("determinism", f"{cmd[0]} --json twice: first", cmd, codes=(0,), check=first))
        add(Case("determinism", f"{cmd[0]} --json twice: same", cmd, codes=(0,), check=second))

    # ---- signals (items 3, 4) ----
    big = s.file("sig-problem.yaml", PROBLEM_TEXT)
    sig_sweep = s.file("sig-sweep.yaml", f"name: interrupt-me\nbase: {big}\nsolver: {{name: ipopt, "
                       "starts: 400, seed: 0}\nfamilies:\n  - label: a\n    set: {units: single, axes: free}\n"
                       "    n: [9, 10, 11, 12]\n")
    sig_front = PROBLEMS / "pareto/gdop-worst-failure-7.yaml"
    n_sig = 2 if quick else 4
    for k in range(n_sig):
        for which in ("optimize", "optimize-pool", "pareto", "sweep"):
            sig = signal.SIGINT if k % 2 == 0 else signal.SIGTERM
            after = round(rng.uniform(2.5, 8.0), 2)
            out = s.path(f"sig-{which}")
            if which.startswith("optimize"):
                argv = ["optimize", str(big), "--starts", "2500", "--quiet", "--out", str(out),
                        "--workers", "2" if which == "optimize-pool" else "1"]
                cmd = "optimize"
            elif which == "pareto":
                argv, cmd = ["pareto", str(sig_front), "--out", str(out), "--quiet"], "pareto"
            else:
                argv, cmd = ["sweep", str(sig_sweep), "--out", str(out), "--quiet"], "sweep"

            def earlier(out=out, cmd=cmd):
                _fake_result(out, cmd)

            def sigcheck(r, out=out, cmd=cmd):
                if not r.signalled:
                    return None  # finished before the signal (a complete run)
                if r.stopped_in is not None and r.stopped_in > 20:
                    return f"took {r.stopped_in:.1f} s to stop after the signal"
                if "interrupted" not in r.stderr:
                    return "no 'interrupted' line"
                if cmd == "optimize" and "partial result" in r.stderr:
                    part = out.with_name(out.name + ".partial")
                    if not (part / "result.json").exists():
                        return "says it wrote a partial result but .partial/ has no result.json"
                    if not json.loads((part / "result.json").read_text()).get("partial"):
                        return "the .partial result is not marked partial"
                return None
            add(Case("signals", f"{'SIGINT' if sig == signal.SIGINT else 'SIGTERM'} to {which} after {after} s of CPU",
                     argv, codes=(128 + int(sig),), before=earlier, preserve=[out], signal=(sig, after),
                     check=sigcheck, timeout=after + 60, one_line=False))

    # ---- concurrent writers and kill -9 (item 5) ----
    # (run by run_concurrent / run_kill9 below; they are not single Cases)

    # ---- very large N (item 10) ----
    for n, units in ((2000, "single"), (10000, "single"), (2001, "single"), (100000, "single")):
        p = s.file(f"big-{n}.yaml", SMALL_PROBLEM.format(name=f"big{n}", starts=1).replace("n: 6", f"n: {n}")
                   .replace("units: dual", f"units: {units}"))
        add(Case("large_n", f"optimize N = {n}", ["optimize", str(p), "--out", str(s.path("o")), "--quiet"],
                 codes=(0, 2), timeout=60, mem=3 * GB, err=None,
                 check=lambda r: None if r.returncode == 0 or re.search(r"\d", r.stderr) else "no size named"))
    # the linear-cost path (solver auto on a sphere without constraint rows: LBFGS on the mapped build) runs
    for n, code in ((2001, 0), (10002, 2)):
        p = s.file(f"big-auto-{n}.yaml", SMALL_PROBLEM.format(name=f"bigauto{n}", starts=1).replace("n: 6", f"n: {n}")
                   .replace("units: dual", "units: triaxial").replace("axes: tangent", "axes: free")
                   .replace('name: "nlopt:LD_SLSQP", ', ""))
        add(Case("large_n", f"optimize N = {n} (solver auto, linear-cost path)",
                 ["optimize", str(p), "--out", str(s.path("o")), "--quiet"], codes=(code,), timeout=60, mem=3 * GB,
                 err=None if code == 0 else r"at most N = 10000 on its linear-cost path"))
    p = s.file("big-ipopt-2000.yaml", with_key(PROBLEM_TEXT, "n", "2000").replace("units: dual", "units: single"))
    add(Case("large_n", "optimize N = 2000 (IPOPT)", ["optimize", str(p), "--out", str(s.path("o")), "--quiet"],
             codes=(0, 2), timeout=60, mem=3 * GB))
    for n in (1000, 5000):
        rs = np.random.default_rng(n)
        pp = rs.normal(size=(n, 3))
        pp = 0.035 * pp / np.linalg.norm(pp, axis=1, keepdims=True)
        aa = rs.normal(size=(n, 3))
        aa /= np.linalg.norm(aa, axis=1, keepdims=True)
        f = s.file(f"big-layout-{n}.yaml", layout_text(f"big{n}", pp.tolist(), aa.tolist()))
        for cmd in (["redundancy"], ["redundancy", "--json"], ["evaluate"], ["export", "--format", "csv"]):
            add(Case("large_n", f"{' '.join(cmd)} N = {n}", [cmd[0], str(f), *cmd[1:]], codes=(0, 2), timeout=60,
                     mem=3 * GB))
        if n == 1000:
            add(Case("large_n", "sensitivity N = 1000", ["sensitivity", str(f), "--problem",
                     str(PROBLEMS / "sensitivity-paper.yaml"), "--samples", "200"], codes=(0, 2), timeout=60,
                     mem=3 * GB))
            add(Case("large_n", "verify N = 1000", ["verify", str(f), "--problem", str(MODEL6)], codes=(0, 1, 2),
                     timeout=60, mem=3 * GB))
    return cases


TIMING_KEYS = ("time", "seconds", "elapsed", "timing", "wall_s", "cpu_s", "started", "finished", "machine", "date",
               "version")


def _strip_times(d):
    if isinstance(d, dict):
        return {k: _strip_times(v) for k, v in d.items() if not (k.endswith("time_s") or k in TIMING_KEYS)}
    if isinstance(d, list):
        return [_strip_times(v) for v in d]
    return d


def _fake_result(out: Path, command: str) -> None:
    """A complete earlier result in ``out`` (manifest, result file, the user's notes)."""
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    (out / "result.json").write_text(json.dumps({"partial": False, "note": "complete earlier run"}))
    (out / "notes.md").write_text("the user's notes\n")
    (out / ".layout-opt.json").write_text(json.dumps({"layout-opt": "result directory", "command": command,
                                                       "version": "0", "files": ["result.json"]}))


def run_concurrent(s: Scratch, rounds: int) -> list[Outcome]:
    """Three processes writing the same out directory ``rounds`` times each (redundancy: ~1 s a run)."""
    out = s.path("concurrent")
    lay = s.file("conc-layout.yaml", LAYOUT_TEXT)
    outcomes = []
    for r in range(rounds):
        cpu0, t0 = _cpu_children(), time.monotonic()
        procs = [subprocess.Popen([sys.executable, "-m", "layout_opt", "redundancy", str(lay), "--out", str(out)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env(), cwd=s.root,
                                  preexec_fn=_limit(2 * GB)) for _ in range(3)]
        why = []
        for k, p in enumerate(procs):
            try:
                _, err = p.communicate(timeout=120)
            except subprocess.TimeoutExpired:
                p.kill()
                _, err = p.communicate()
                why.append(f"writer {k} hung")
                continue
            err = err.decode(errors="replace")
            if p.returncode != 0:
                why.append(f"writer {k} exit {p.returncode}: {err.strip()[-200:]}")
            elif any(b in err for b in BAD_MARKERS):
                why.append(f"writer {k}: traceback")
        man = json.loads((out / ".layout-opt.json").read_text()) if (out / ".layout-opt.json").exists() else None
        if man is None:
            why.append("no manifest after the round")
        else:
            missing = [f for f in man["files"] if not (out / f).exists()]
            if missing:
                why.append(f"manifest names missing files {missing}")
        left = [e.name for e in out.parent.iterdir() if e.name.startswith(f".{out.name}.")]
        if left:
            why.append(f"temporaries left: {left}")
        outcomes.append(Outcome("concurrent", f"3 writers into one directory, round {r + 1}",
                                ["redundancy", str(lay), "--out", str(out)], "exit 0 x3, consistent directory",
                                0 if not why else 1, not why, "; ".join(why), round(time.monotonic() - t0, 2),
                                round(_cpu_children() - cpu0, 2), ""))
    return outcomes


def run_kill9(s: Scratch, rng: random.Random, rounds: int) -> list[Outcome]:
    """kill -9 an optimize at a random moment, then rerun into the same directory: exit 0, temporaries gone."""
    prob = s.file("k9.yaml", SMALL_PROBLEM.format(name="k9", starts=400))
    outcomes = []
    for _ in range(rounds):
        out = s.path("kill9")
        _fake_result(out, "optimize")
        before = tree(out)
        cpu0, t0 = _cpu_children(), time.monotonic()
        after = round(rng.uniform(1.0, 5.0), 2)
        p = subprocess.Popen([sys.executable, "-m", "layout_opt", "optimize", str(prob), "--out", str(out), "--quiet"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env(), cwd=s.root,
                             preexec_fn=_limit(2 * GB))
        why = []
        try:
            p.wait(timeout=after)
            finished = True
        except subprocess.TimeoutExpired:
            finished = False
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
        if not finished and tree(out) != before:
            why.append("kill -9 changed the complete result")
        rerun = subprocess.run([sys.executable, "-m", "layout_opt", "optimize", str(SMALL_PROBLEM and prob), "--out",
                                str(out), "--quiet", "--starts", "2"], capture_output=True, env=env(), cwd=s.root,
                               preexec_fn=_limit(2 * GB), timeout=120)
        if rerun.returncode != 0:
            why.append(f"rerun exit {rerun.returncode}: {rerun.stderr.decode(errors='replace')[-200:]}")
        left = [e.name for e in out.parent.iterdir() if e.name.startswith(f".{out.name}.")]
        if left:
            why.append(f"stale temporaries left after the rerun: {left}")
        if (out / "notes.md").read_text() != "the user's notes\n":
            why.append("the user's notes were lost")
        outcomes.append(Outcome("kill9", f"kill -9 optimize after {after} s, then rerun", ["optimize", str(prob),
                                "--out", str(out)], "rerun exit 0, no temporaries, notes kept",
                                rerun.returncode, not why, "; ".join(why), round(time.monotonic() - t0, 2),
                                round(_cpu_children() - cpu0, 2), ""))
    return outcomes


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="directory for campaign.json")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--quick", action="store_true", help="fewer signal / concurrency rounds")
    ap.add_argument("--only", help="run only the categories named (comma-separated)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory")
    ap.add_argument("--code", type=Path, default=ROOT,
                    help="directory holding the layout_opt package under test (default this checkout; e.g. an "
                         "export of an older commit, to count what it held)")
    args = ap.parse_args(argv)
    global CODE
    CODE = args.code.resolve()
    rng = random.Random(args.seed)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="hostile-campaign-"))
    s = Scratch(scratch)
    only = set(args.only.split(",")) if args.only else None
    t_start, cpu_start = time.monotonic(), _cpu_children()
    outcomes: list[Outcome] = []
    try:
        cases = [c for c in build(s, rng, args.quick) if only is None or c.category in only]
        for i, c in enumerate(cases):
            o = run_case(c, scratch)
            outcomes.append(o)
            mark = "held" if o.held else "FAILED"
            print(f"[{i + 1}/{len(cases)}] {o.category}: {o.name[:90]}: {mark}{'' if o.held else ' - ' + o.why[:300]}",
                  flush=True)
        if only is None or "concurrent" in only:
            outcomes += run_concurrent(s, 2 if args.quick else 5)
        if only is None or "kill9" in only:
            outcomes += run_kill9(s, rng, 2 if args.quick else 5)
    finally:
        for p in scratch.rglob("*"):  # read-only test directories
            if p.is_dir() and not p.is_symlink():
                p.chmod(0o755)
        if not args.keep:
            shutil.rmtree(scratch, ignore_errors=True)
    per = OrderedDict()
    for o in outcomes:
        t = per.setdefault(o.category, {"tried": 0, "held": 0})
        t["tried"] += 1
        t["held"] += o.held
    total = {"tried": len(outcomes), "held": sum(o.held for o in outcomes)}
    summary = {"command": "nice python tools/hostile_campaign.py --out " + str(args.out) + (" --quick" if args.quick
                                                                                           else ""),
               "code": str(CODE), "seed": args.seed, "wall_s": round(time.monotonic() - t_start, 1),
               "cpu_s_children": round(_cpu_children() - cpu_start, 1), "categories": per, "total": total,
               "failures": [o.__dict__ for o in outcomes if not o.held],
               "runs": [{k: v for k, v in o.__dict__.items() if k != "stderr_tail"} for o in outcomes]}
    (out_dir / "campaign.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(f"\n{'category':<12} {'tried':>6} {'held':>6}")
    for k, v in per.items():
        print(f"{k:<12} {v['tried']:>6} {v['held']:>6}")
    print(f"{'total':<12} {total['tried']:>6} {total['held']:>6}")
    print(f"wall {summary['wall_s']} s, CPU of the runs {summary['cpu_s_children']} s; written {out_dir}/campaign.json")
    return 0 if total["tried"] == total["held"] else 1


if __name__ == "__main__":
    sys.exit(main())
