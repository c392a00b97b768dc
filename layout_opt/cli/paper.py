"""``layout-opt paper``: regenerate every table, equation and errata entry of the seed paper."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..config.layout_file import load_layout
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from ..paper import errata, paper_layout, paper_outputs, solving_subsets, table2_rows

HELP = "reproduce the seed paper (Tables I-III, Eq. 7/10/19, the 64 subsets, ERRATA.md) into results/paper/"

_REQUIRED = ("chen-cube-6", "zou-nine-a", "zou-nine-b", "schopp-four-triads-12", "wang-edges-12",
             "wang-tetra-triads-12", "paper-spherical-12")


def default_layout_dir() -> Path:
    """problems/layouts of the working directory, else of the source checkout this package runs from."""
    here = Path("problems/layouts")
    if here.is_dir():
        return here
    return Path(__file__).resolve().parents[2] / "problems" / "layouts"


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="results/paper", help="output directory (default results/paper/)")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")
    p.add_argument("--layouts", default=None, help="directory of the reference layout files "
                   "(default problems/layouts/)")
    p.add_argument("--no-figures", action="store_true", help="skip the error-analysis figures (Fig. 2-6)")


def load_reference_layouts(directory: Path) -> dict:
    if not directory.is_dir():
        raise InputError("reference layout directory not found (pass --layouts DIR)", file=str(directory))
    layouts = {}
    for f in sorted(directory.glob("*.yaml")):
        lay = load_layout(f)
        layouts[lay.name] = lay
    missing = [n for n in _REQUIRED if n not in layouts]
    if missing:
        raise InputError(f"missing reference layouts for Table II: {', '.join(missing)}", file=str(directory))
    return layouts


def write_figures(directory: Path, layouts: dict) -> list[str]:
    """Compute the error-analysis figures (:mod:`layout_opt.studies.paper_figures`), draw them
    (:mod:`layout_opt.plots.paper_figures`) and write the PNGs and ``paper_figures.json`` into
    ``directory``; returns the file names in order. ``layouts``: name -> Layout, with
    paper-spherical-12 and wang-edges-12."""
    from ..plots import save_figure
    from ..plots.paper_figures import paper_figures
    from ..studies.paper_figures import run as paper_figures_study

    data = paper_figures_study(layouts["paper-spherical-12"], layouts["wang-edges-12"])
    names = []
    for name, fig in paper_figures(data):
        save_figure(fig, Path(directory) / name)
        names.append(name)
    atomic_write_text(Path(directory) / "paper_figures.json", dump_json(data.summary_json()))
    names.append("paper_figures.json")
    return names


def run(args: argparse.Namespace) -> int:
    out = check_output_dir(args.out, force=args.force)
    layout_dir = Path(args.layouts) if args.layouts else default_layout_dir()
    layouts = load_reference_layouts(layout_dir)
    files = paper_outputs(layouts)
    lay = paper_layout()
    t2 = table2_rows(layouts)
    good, total = solving_subsets(lay, "9", 9)
    summary = {
        "paper": "Wu, Sun, Ni, Liu, Liu (HIT): accelerometer allocation scheme for a six-dimensional "
                 "acceleration sensor",
        "size_m": lay.size,
        "table2": t2,
        "solving_9_subsets": {"count": good, "of": total, "printed": 64},
        "errata": [e.__dict__ for e in errata(lay, t2)],
    }
    files["summary.json"] = dump_json(summary)
    with atomic_directory(out, command="paper", force=args.force) as tmp:
        for name, text in files.items():
            atomic_write_text(tmp / name, text)
        figures = [] if args.no_figures else write_figures(tmp, layouts)
        atomic_write_text(tmp / "README.md", _readme(sorted(files), figures))
    listed = [*sorted(files), *figures, "README.md"]  # every file written (the manifest aside)
    print(f"wrote {len(listed)} files to {out}/")
    for name in listed:
        print(f"  {name}")
    n_err = len(summary["errata"])
    print(f"Table II: {sum(t['matches_print'] for t in t2)}/{len(t2)} rows match the print; "
          f"9-subsets solving model 9: {good} of {total} (printed 64); {n_err} computed errata in ERRATA.md")
    return 0


_FIGURES = {
    "fig2_position_error_A1": "Fig. 2: A1 output error over the cube of position errors",
    "fig3_axis_error_A1": "Fig. 3: A1 output error over the axis-direction errors",
    "fig4_accelerometer_output_errors": "Fig. 4: A1-A4 output errors over time (position, direction, both)",
    "fig5_six_axis_error_paper-spherical-12": "Fig. 5: six-axis measurement error of the paper's layout",
    "fig5_six_axis_error_paper-spherical-12_gravity": "Fig. 5 with gravity on",
    "fig6_six_axis_error_wang-edges-12": "Fig. 6: the same for wang-edges-12 (a GUESS of ref. [20]'s layout)",
    "fig6_six_axis_error_wang-edges-12_gravity": "Fig. 6 with gravity on",
    "sensitivity_first_order_validity": "Monte-Carlo vs first-order error as the error magnitudes grow",
    "paper_figures": "seeds, parameters and expected RMS errors behind the figures",
}


def _readme(texts: list[str], figures: list[str]) -> str:
    lines = ["# The seed paper, recomputed", "",
             "Generated by `layout-opt paper` (do not edit: a test regenerates this directory and compares).",
             "a = 0.035 m (sphere radius = cube half-side of the paper's layout) wherever a number needs it.", "",
             "| file | content |", "|---|---|"]
    what = {
        "table1.md": "Table I (positions in units of a, axes)", "table1.csv": "Table I as CSV",
        "eq19.txt": "Eq. 19 reading equations from the model, and Eq. 7",
        "eq10.md": "Eq. 10 decoder with exact fractions",
        "table2.md": "Table II recomputed, with model-aware GDOP and model-9 validity",
        "table2.csv": "Table II as CSV", "table3.md": "Table III recomputed and the 64 subsets",
        "ERRATA.md": "every disagreement between print and computation", "summary.json": "all of it as JSON",
    }
    for t in texts:
        lines.append(f"| `{t}` | {what.get(t, '')} |")
    for f in figures:
        lines.append(f"| `{f}` | {_FIGURES.get(Path(f).stem, 'installation-error analysis')} |")
    return "\n".join(lines) + "\n"
