"""The README's sample outputs are what the commands print (layout_opt.tools.readme_samples).

Each sample block of README.md is regenerated (the command run in-process from a scratch directory, or the
committed file's excerpt) and compared after the tool's normalisation (timings, round-off below 1e-12). The
long runs (``paper``, ``optimize`` with its figures, ``verify``, ``sensitivity``, the Pareto front) are
marked slow; ``python -m layout_opt.tools.readme_samples --write`` rewrites the blocks.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from layout_opt.tools import readme_samples as RS

ROOT = Path(__file__).resolve().parents[1]
TEXT = (ROOT / "README.md").read_text(encoding="utf-8")
FAST = [n for n, s in RS.SAMPLES.items() if not s.slow]
SLOW = [n for n, s in RS.SAMPLES.items() if s.slow]


def test_every_output_block_of_the_readme_is_a_sample():
    blocks = RS.readme_samples(TEXT)
    assert set(blocks) == set(RS.SAMPLES) - set(RS.ALIASES)
    # every shown command run (a text block starting with "$ layout-opt") carries a sample marker
    runs = re.findall(r"^(.*)\n```text\n\$ layout-opt", TEXT, re.M)
    assert runs and all(line.startswith("<!-- sample: ") for line in runs), runs


@pytest.mark.parametrize("name", FAST)
def test_fast_sample_matches_fresh_output(name):
    assert RS.differences(TEXT, [name]) == {}


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_slow_sample_matches_fresh_output(name):
    assert RS.differences(TEXT, [name]) == {}


def test_directory_listings_list_every_file_they_count():
    for name, (_, _, body) in RS.readme_samples(TEXT).items():
        assert RS.check_listing(body) == [], name
    assert RS.check_listing("wrote 3 files to x/\n  a\n  b\nTable") == ["'wrote 3 files to x/' lists 2 files"]


def test_paper_listing_names_every_file_the_command_writes():
    body = RS.readme_samples(TEXT)["paper"][2]
    listed = {ln.strip() for ln in body.splitlines() if ln.startswith("  ")}
    committed = {p.name for p in (ROOT / "results" / "paper").iterdir() if p.name != ".layout-opt.json"}
    assert listed == committed and f"wrote {len(committed)} files" in body


def test_excerpts_mark_their_elisions():
    lines = [f"l{i}" for i in range(10)]
    assert RS.excerpt(lines, ((0, 2), (5, 6))) == ["l0", "l1", "...", "l5", "..."]
    assert RS.excerpt(lines, ((3, None),)) == ["...", *lines[3:]]
    # the redundancy sample is cut inside its sensor table: the cut shows
    body = RS.readme_samples(TEXT)["redundancy"][2].splitlines()
    assert body[body.index("      A3   0.5000         yes      3") + 1] == "..."


def test_normalisation_covers_timings_and_round_off_only():
    a = "solver ipopt: 20/20 starts in 0.10 s\nbound 1.2247: gap -2.22e-16; 20 of 20 starts\n(0.0434 s)"
    b = "solver ipopt: 20/20 starts in 3.5 s\nbound 1.2247: gap 1.1e-16; 20 of 20 starts\n(12 s)"
    assert RS.normalise(a) == RS.normalise(b)
    assert RS.normalise("gap 2.2e-09") != RS.normalise("gap 2.2e-10")  # not round-off: compared
    assert RS.normalise("gdop 1.224745") != RS.normalise("gdop 1.224746")


def test_a_stale_sample_is_reported(tmp_path):
    stale = TEXT.replace("model 12: not identifiable: wx^2, wy^2, wz^2", "model 12: not identifiable: wx^2", 1)
    assert stale != TEXT
    diff = RS.differences(stale, ["evaluate"])
    assert set(diff) == {"evaluate"}
    fixed = RS.rewrite(stale, ["evaluate"])
    assert RS.differences(fixed, ["evaluate"]) == {} and fixed == TEXT
