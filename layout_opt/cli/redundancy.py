"""``layout-opt redundancy FILE``: parity space, fault detectability / isolability, failure
combinatorics and (with ``--fdi``) a simulated parity-test fault detection and isolation scheme.

Also :func:`write_reference_results`, which produces the committed ``results/redundancy/``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..config.layout_file import choose_model, load_layout
from ..errors import InputError
from ..io import atomic_directory, atomic_write_text, check_output_dir, dump_json
from ..model import MODELS, Layout
from ..redundancy import (
    MAX_PATTERNS,
    Motion,
    default_model,
    failure_analysis,
    parity_analysis,
    report_dict,
    report_text,
    simulate_fdi,
)

FDI_LIMIT = 20_000_000  # simulated readings (sensors x runs x samples x sensors) held in memory at once

HELP = "redundancy of a layout: parity space, fault detection/isolation, tolerated failures"

__all__ = ["HELP", "configure", "run", "analyse", "write_reference_results"]


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="layout YAML file")
    p.add_argument("--model", choices=list(MODELS),
                   help="decoding model (default: the layout's design_model, else the first of 9, 11, 12 that "
                        "is valid for the layout and identifies (f, alpha), else 6)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--fdi", action="store_true", help="simulate the parity (GLR) test with bias and step faults")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulation (and of pattern sampling), 0")
    p.add_argument("--trials", type=int, default=200, help="simulated runs per faulty sensor (200)")
    p.add_argument("--samples", type=int, default=40, help="samples per run (40)")
    p.add_argument("--sigma", type=float, default=1e-3, help="accelerometer noise sigma [m/s^2] (1e-3)")
    p.add_argument("--fault", type=float, default=6.0, help="fault size in units of sigma (6)")
    p.add_argument("--false-alarm", type=float, default=1e-3, help="design false-alarm rate per sample (1e-3)")
    p.add_argument("--motion", choices=["sinusoid", "constant", "paper"], default="sinusoid",
                   help="excitation of --fdi: 'sinusoid' (2 Hz rate and force sinusoids about a constant rate, "
                        "gravity; 200 Hz sampling), 'constant' (constant rate and gravity) or 'paper' (the "
                        "sensitivity module's 1 Hz paper excitation with gravity, --samples steps per period)")
    p.add_argument("--max-patterns", type=int, default=MAX_PATTERNS,
                   help=f"enumerate failure patterns up to this many per k, else sample ({MAX_PATTERNS})")
    p.add_argument("--out", metavar="DIR", help="also write redundancy.json, redundancy.txt and figures to DIR")
    p.add_argument("--force", action="store_true",
                   help="write into an existing --out directory that is not a layout-opt result directory "
                        "(its other files are kept)")


def motion_for(name: str, samples: int):
    """The excitation named on the command line (see ``--motion``)."""
    if name == "sinusoid":
        return Motion()
    if name == "constant":
        return Motion(w1=(0.0, 0.0, 0.0), a1=(0.0, 0.0, 0.0))
    if name == "paper":
        try:
            from ..sensitivity import sinusoidal_states, with_gravity
        except ImportError as exc:  # pragma: no cover - the sensitivity module ships with the package
            raise InputError(f"--motion paper needs layout_opt.sensitivity ({exc})") from None
        return with_gravity(sinusoidal_states(steps=samples))
    raise InputError(f"--motion: expected sinusoid, constant or paper, got {name!r}")


def analyse(layout: Layout, model: str, *, fdi: bool = False, seed: int = 0, trials: int = 200,
            samples: int = 40, sigma: float = 1e-3, fault: float = 6.0, false_alarm: float = 1e-3,
            max_patterns: int = MAX_PATTERNS, motion: str = "sinusoid") -> tuple[dict, object]:
    """The report dict (and the ParityAnalysis) of one layout and model; ``fault`` in units of sigma."""
    par = parity_analysis(layout, model)
    fa = failure_analysis(layout, model, max_patterns=max_patterns, rng=seed)
    sims = None
    if fdi:
        exc = motion_for(motion, samples)
        sims = {kind: simulate_fdi(layout, model, kind=kind, fault=fault * sigma, sigma=sigma,
                                   false_alarm=false_alarm, trials=trials, samples=samples, rng=seed + i,
                                   motion=exc)
                for i, kind in enumerate(("bias", "step"))}
    data = report_dict(layout, par, fa, sims)
    if fdi:
        for f in data["fdi"].values():
            f["motion"] = motion
    return data, par


def _check(args: argparse.Namespace) -> None:
    for flag, val in (("--sigma", args.sigma), ("--fault", args.fault)):
        if not (math.isfinite(val) and val > 0):
            raise InputError(f"{flag}: expected a positive number, got {val!r}")
    if not 0 < args.false_alarm < 1:
        raise InputError(f"--false-alarm: expected a probability in (0, 1), got {args.false_alarm!r}")
    for flag, val, low in (("--trials", args.trials, 1), ("--samples", args.samples, 2),
                           ("--max-patterns", args.max_patterns, 1)):
        if val < low:
            raise InputError(f"{flag}: expected an integer >= {low}, got {val}")


def run(args: argparse.Namespace) -> int:
    _check(args)
    if args.out:
        check_output_dir(args.out, force=args.force)
    layout = load_layout(args.file)
    if layout.n < 6:
        raise InputError(f"expected at least 6 accelerometers (six unknowns p'', w'), got {layout.n}",
                         file=args.file, key="accelerometers")
    choice = choose_model(layout, given=((args.model, "--model"),), default=lambda: default_model(layout),
                          default_why="the first of 9, 11, 12 valid for the layout that identifies (f, alpha), else 6")
    model = choice["model"]
    size = layout.n**2 * args.trials * args.samples
    if args.fdi and size > FDI_LIMIT:
        raise InputError(f"--fdi with N = {layout.n}: N^2 x --trials x --samples = {size:.3g} readings is "
                         f"too many (limit {FDI_LIMIT:.0e}); lower --trials or --samples")
    par = parity_analysis(layout, model)
    if args.fdi and par.dim == 0:
        raise InputError(f"model {model} has no redundancy on this layout (rank {par.rank} = N): "
                         "no parity space, so no fault detection (--fdi)", file=args.file)
    data, par = analyse(layout, model, fdi=args.fdi, seed=args.seed, trials=args.trials, samples=args.samples,
                        sigma=args.sigma, fault=args.fault, false_alarm=args.false_alarm,
                        max_patterns=args.max_patterns, motion=args.motion)
    data["model_choice"] = choice
    text = f"decoding with {choice['text']}\n" + report_text(data)
    if args.out:
        with atomic_directory(args.out, command="redundancy", force=args.force) as tmp:
            _write_one(Path(tmp), "redundancy", data, par, text)
    if args.json:
        print(dump_json(data), end="")
    else:
        print(text)
    return 0


def _write_one(out: Path, stem: str, data: dict, par, text: str) -> None:
    from ..plots import save_figure
    from ..plots.redundancy import failure_figure, fdi_figure, parity_angle_figure

    atomic_write_text(out / f"{stem}.json", dump_json(data))
    atomic_write_text(out / f"{stem}.txt", text + "\n")
    label = f"{data['name']} ({data.get('status') or '-'}), model {data['model']}"
    if par.dim:
        save_figure(parity_angle_figure(par.cos, par.names, title=f"{label}: parity-vector angles"),
                    out / f"{stem}-parity-angles.png")
    save_figure(failure_figure(data), out / f"{stem}-failures.png")
    if "fdi" in data:
        save_figure(fdi_figure(data), out / f"{stem}-fdi.png")


# ----------------------------------------------------------------------------------------------------
# Committed reference results
# ----------------------------------------------------------------------------------------------------

REFERENCE_FDI = {"seed": 0, "trials": 200, "samples": 40, "sigma": 1e-3, "fault": 6.0, "false_alarm": 1e-3,
                 "motion": "sinusoid"}


def reference_data(layouts_dir: str | Path = "problems/layouts") -> dict[str, dict[str, dict]]:
    """Every reference layout under every model (FDI for paper-spherical-12, models 9 and 6)."""
    out: dict[str, dict[str, dict]] = {}
    for path in sorted(Path(layouts_dir).glob("*.yaml")):
        layout = load_layout(path)
        out[layout.name] = {}
        for model in MODELS:
            fdi = layout.name == "paper-spherical-12" and model in ("9", "6")
            out[layout.name][model] = analyse(layout, model, fdi=fdi, **REFERENCE_FDI)[0]
    return out


def _summary(data: dict[str, dict[str, dict]]) -> str:
    lines = [
        "Redundancy of the reference layouts (layout-opt redundancy; regenerate with",
        "  python -c 'from layout_opt.cli.redundancy import write_reference_results as w; w()')",
        "status: only paper-spherical-12 is documented geometry; the others are reconstructions, derived or",
        "guessed layouts (see each file's 'status'). 'valid' = the model's assumption holds for the layout.",
        "",
        f"{'layout':<24}{'status':<15}{'model':>5}{'valid':>6}{'rank':>5}{'p':>3}{'detect':>7}{'isolable':>9}"
        f"{'groups':>7}{'min angle':>10}{'tolerates':>10}{'GDOP':>8}{'worst k=1':>10}",
    ]
    for name, models in data.items():
        for model, d in models.items():
            k1 = d["failures"][0]["worst_gdop"] if d["failures"] else None
            k1s = f"{k1:.4f}" if k1 is not None else "-"
            gd = f"{d['gdop']:.4f}" if d["gdop"] is not None else "-"
            ang = "-" if d["min_parity_angle_deg"] is None else f"{d['min_parity_angle_deg']:.3f}"
            lines.append(
                f"{name:<24}{d['status'] or '-':<15}{model:>5}{('yes' if d['model_valid'] else 'no'):>6}"
                f"{d['rank']:>5}{d['parity_dim']:>3}{('all' if all(d['detectable']) else 'no'):>7}"
                f"{('yes' if d['isolable'] else 'no'):>9}{len(d['indistinguishable_groups']):>7}"
                f"{ang:>10}{d['tolerates']:>10}{gd:>8}{k1s:>10}")
    paper = data.get("paper-spherical-12", {}).get("9")
    if paper:
        k3 = next((c for c in paper["failures"] if c["k"] == 3), None)
        lines += [
            "",
            "The paper's claims for its own layout (paper-spherical-12, model 9):",
            f"  9-of-12 subsets that solve model 9: {k3['solvable'] if k3 else '-'} of {k3['total'] if k3 else '-'} "
            "(the paper's '64 combinations')",
            f"  redundancy (parity dimension): {paper['parity_dim']}; every single fault detectable: "
            f"{'yes' if all(paper['detectable']) else 'no'}; every single fault isolable: "
            f"{'yes' if paper['isolable'] else 'no'}",
            "  indistinguishable groups: " + "; ".join(", ".join(g) for g in paper["indistinguishable_groups"]),
            f"  tolerates any {paper['tolerates']} failure(s)",
        ]
        for model in ("9", "6"):
            for kind, f in (data["paper-spherical-12"][model].get("fdi") or {}).items():
                m = f["mean"]
                lines.append(
                    f"  FDI, model {model}, {kind} faults of {f['fault'] / f['sigma']:.3g} sigma: detection "
                    f"{m['detection_rate']:.3f} (analytic {m['detection_expected']:.3f}), false alarms "
                    f"{f['false_alarm_rate']:.2g} (design {f['false_alarm']:g}), correct isolation "
                    f"{m['isolation_rate']:.3f} (group {m['group_isolation_rate']:.3f}); RMS |f error| "
                    f"healthy {m['error_f_healthy']:.3g}, faulty {m['error_f_faulty']:.3g}, reconfigured "
                    f"{m['error_f_reconfigured']:.3g} m/s^2")
    return "\n".join(lines) + "\n"


def write_reference_results(out_dir: str | Path = "results/redundancy",
                            layouts_dir: str | Path = "problems/layouts", *, figures: bool = True) -> dict:
    """Write ``results/redundancy/`` (replacing the previous run's files): one JSON per layout (all models), the
    summary table, the paper layout's text reports and, with ``figures``, its PNGs. Returns the data."""
    from ..redundancy import parity_analysis as _pa

    data = reference_data(layouts_dir)
    layouts = {load_layout(p).name: load_layout(p) for p in sorted(Path(layouts_dir).glob("*.yaml"))}
    with atomic_directory(out_dir, command="redundancy-reference") as tmp:
        out = Path(tmp)
        for name, models in data.items():
            atomic_write_text(out / f"{name}.json", dump_json(models))
        atomic_write_text(out / "summary.txt", _summary(data))
        paper = data.get("paper-spherical-12")
        if paper:
            for model in ("9", "6"):
                text = report_text(paper[model]) + "\n"
                if figures:
                    _write_one(out, f"paper-spherical-12-model{model}", paper[model],
                               _pa(layouts["paper-spherical-12"], model), text.rstrip("\n"))
                else:
                    atomic_write_text(out / f"paper-spherical-12-model{model}.txt", text)
                    atomic_write_text(out / f"paper-spherical-12-model{model}.json", dump_json(paper[model]))
    return data
