"""Plain-data reports of the redundancy analysis (the vocabulary of ``layout-opt redundancy --json``),
their text tables, the one-call analysis :func:`analyse` and the reference-layout study
(:func:`reference_data`, :func:`summary_text`) behind the committed ``results/redundancy/``.

Pure: takes layouts and results, returns dicts and strings; no file I/O, no printing.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np

from ..model import DEFAULT_RTOL, MODELS, Layout, evaluate_model
from .failures import MAX_PATTERNS, FailureAnalysis, failure_analysis
from .fdi import FaultSimulation, named_motion, simulate_fdi
from .parity import ParityAnalysis, parity_analysis

__all__ = [
    "SOLVABLE_DEFINITION",
    "TOLERATES_DEFINITION",
    "REFERENCE_FDI",
    "default_model",
    "parity_dict",
    "failures_dict",
    "fdi_dict",
    "report_dict",
    "report_text",
    "analyse",
    "reference_data",
    "summary_text",
]

SOLVABLE_DEFINITION = (
    "a failure pattern is solvable when every unknown that the model identifies with all sensors stays "
    "identifiable from the remaining readings (full column rank of the reduced H when H has full column "
    "rank); motion_solvable: (f, alpha) stay identifiable"
)


TOLERATES_DEFINITION = (
    "tolerates k: after every pattern of k' <= k failures (f, alpha) stay identifiable (exact enumeration "
    "only; 0 when the layout does not identify (f, alpha) with all sensors)"
)

def default_model(layout: Layout, *, rtol: float = DEFAULT_RTOL) -> str:
    """The first of models 9, 11, 12 that is valid for ``layout`` and identifies (f, alpha); else "6"
    (rates supplied from elsewhere), the only model left for e.g. six sensors."""
    for name in ("9", "11", "12"):
        rep = evaluate_model(layout, name, rtol=rtol)
        if rep.valid and rep.motion_identifiable:
            return name
    return "6"


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _rounded(x: float, digits: int = 12) -> float | None:
    """Finite floats rounded to ``digits`` significant digits (stable committed files), else None."""
    if not math.isfinite(x):
        return None
    return float(f"{x:.{digits}g}")


def parity_dict(par: ParityAnalysis) -> dict:
    """Parity-space part of the JSON report."""
    return {
        "model": par.model,
        "model_valid": par.model_valid,
        "rank": par.rank,
        "parity_dim": par.dim,
        "sensors": list(par.names),
        "parity_norms": [_rounded(x) for x in par.norms],
        "detectable": list(par.detectable),
        "undetectable": [par.names[i] for i in par.undetectable],
        "isolable": par.isolable,
        "indistinguishable_groups": par.group_names(),
        "min_parity_angle_deg": _rounded(par.min_angle_deg, 9),
        "detect_tol": par.detect_tol,
        "isolate_tol": par.isolate_tol,
    }


def failures_dict(fa: FailureAnalysis) -> dict:
    """Failure-combinatorics part of the JSON report."""
    unknowns = MODELS[fa.model].unknowns
    return {
        "gdop": _rounded(fa.gdop),
        "motion_identifiable": fa.motion_identifiable,
        "not_identifiable": [u for u, ok in zip(unknowns, fa.identifiable, strict=True) if not ok],
        "tolerates": fa.tolerates,
        "solvable_definition": SOLVABLE_DEFINITION,
        "tolerates_definition": TOLERATES_DEFINITION,
        "max_patterns": fa.max_patterns,
        "patterns": {
            "k_max": fa.k_max,
            "exact": fa.exact_patterns,
            "exact_k": list(fa.exact_ks),
            "sampled": fa.sampled_patterns,
            "sampled_k": list(fa.sampled_ks),
            "samples_per_k": fa.samples if fa.sampled_ks else None,
            "seed": fa.seed if fa.sampled_ks else None,
        },
        "failures": [
            {
                "k": c.k,
                "total": c.total,
                "evaluated": c.evaluated,
                "exact": c.exact,
                "solvable": c.solvable,
                "motion_solvable": c.motion_solvable,
                "worst_gdop": _rounded(c.worst_gdop),
                "mean_gdop": _rounded(c.mean_gdop),
                "worst_pattern": [fa.names[i] for i in c.worst_pattern],
            }
            for c in fa.counts
        ],
    }


def fdi_dict(sim: FaultSimulation, names: tuple[str, ...]) -> dict:
    """One fault kind's simulation results (per-sensor lists in sensor order, plus means)."""

    def lst(x: np.ndarray) -> list:
        return [_rounded(float(v), 6) for v in x]

    def mean(x: np.ndarray) -> float | None:
        x = np.asarray(x, dtype=float)
        return _rounded(float(np.nanmean(x)), 6) if np.any(np.isfinite(x)) else None

    per = {
        "detection_rate": sim.detection_rate,
        "detection_expected": sim.detection_expected,
        "isolation_rate": sim.isolation_rate,
        "group_isolation_rate": sim.group_isolation_rate,
        "first_alarm_delay": sim.first_alarm_delay,
        "error_f_healthy": sim.error_f_healthy,
        "error_f_faulty": sim.error_f_faulty,
        "error_f_reconfigured": sim.error_f_reconfigured,
        "error_a_healthy": sim.error_a_healthy,
        "error_a_faulty": sim.error_a_faulty,
        "error_a_reconfigured": sim.error_a_reconfigured,
    }
    return {
        "kind": sim.kind,
        "model": sim.model,
        "model_valid": sim.model_valid,
        "fault": sim.fault,
        "sigma": sim.sigma,
        "false_alarm": sim.false_alarm,
        "threshold": _rounded(sim.threshold),
        "dof": sim.dof,
        "trials": sim.trials,
        "samples": sim.samples,
        "seed": sim.seed,
        "false_alarm_rate": _rounded(sim.false_alarm_rate, 6),
        "sensors": list(names),
        "mean": {k: mean(v) for k, v in per.items()},
        "per_sensor": {k: lst(v) for k, v in per.items()},
    }


def report_dict(layout: Layout, par: ParityAnalysis, fa: FailureAnalysis,
                fdi: dict[str, FaultSimulation] | None = None) -> dict:
    """The whole ``layout-opt redundancy --json`` object."""
    out = {
        "name": layout.name,
        "n": layout.n,
        "size": layout.size,
        "source": layout.meta.get("source"),
        "status": layout.meta.get("status"),
        **parity_dict(par),
        **failures_dict(fa),
    }
    if fdi:
        out["fdi"] = {k: fdi_dict(s, layout.names) for k, s in fdi.items()}
    return out


def _fmt(x, spec: str = ".4g") -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return "inf" if x > 0 else "-"
    return format(x, spec)


def _ks(ks: list[int]) -> str:
    """k = 1-5 (a contiguous run) or k = 1, 3, 4."""
    if len(ks) > 1 and ks == list(range(ks[0], ks[-1] + 1)):
        return f"k = {ks[0]}-{ks[-1]}"
    return "k = " + ", ".join(str(k) for k in ks)


def _pattern_line(pat: dict) -> str:
    exact = (f"{pat['exact']:,} enumerated exactly ({_ks(pat['exact_k'])})" if pat["exact_k"]
             else "none enumerated exactly")
    if not pat["sampled_k"]:
        return f"patterns: {exact}, none sampled"
    return (f"patterns: {exact}, {pat['sampled']:,} sampled ({_ks(pat['sampled_k'])}, "
            f"{pat['samples_per_k']:,} per k, seed {pat['seed'] if pat['seed'] is not None else '-'})")


def report_text(data: dict) -> str:
    """A readable table of :func:`report_dict`'s output."""
    lines = [f"{data['name']}: N = {data['n']}, size a = {data['size']} m, "
             f"status: {data.get('status') or '-'} (source: {data.get('source') or '-'})"]
    motion = data.get("motion_identifiable", True)
    if not motion:
        lines.append(f"model {data['model']} does NOT identify (f, alpha) on this layout (not identifiable: "
                     f"{', '.join(data['not_identifiable'])}): it cannot measure the motion, with or without "
                     "failures")
    valid = "" if data["model_valid"] else (
        "  [the model's assumption FAILS for this layout: these results describe a misspecified model]")
    lines.append(f"model {data['model']}: rank {data['rank']}, "
                 f"parity-space dimension {data['parity_dim']}{valid}")
    groups = {s: gi for gi, g in enumerate(data["indistinguishable_groups"], 1) for s in g}
    lines.append("")
    lines.append(f"{'sensor':>8} {'|v_i|':>8} {'detectable':>11} {'group':>6}")
    for s, nv, d in zip(data["sensors"], data["parity_norms"], data["detectable"], strict=True):
        lines.append(f"{s:>8} {_fmt(nv, '.4f'):>8} {('yes' if d else 'NO'):>11} {groups.get(s, '-')!s:>6}")
    lines.append("")
    all_det = all(data["detectable"])
    lines.append(f"every single fault detectable: {'yes' if all_det else 'no'}"
                 + ("" if all_det else f" (undetectable: {', '.join(data['undetectable'])})"))
    lines.append(f"every single fault isolable:   {'yes' if data['isolable'] else 'no'}"
                 f" (smallest angle between parity vectors {_fmt(data['min_parity_angle_deg'], '.3f')} deg)")
    for gi, g in enumerate(data["indistinguishable_groups"], 1):
        lines.append(f"  group {gi}: faults in {', '.join(g)} cannot be told apart")
    lines.append("")
    tol = (f"tolerates any {data['tolerates']} failure(s)" if motion
           else "tolerates no failure: (f, alpha) are not identifiable even with all sensors")
    lines.append(f"failures (GDOP with all sensors {_fmt(data['gdop'], '.4f')}; {tol})")
    lines.append(f"{'k':>3} {'solvable':>9} {'of C(N,k)':>10} {'motion ok':>10} {'worst GDOP':>11} "
                 f"{'mean GDOP':>10}  worst pattern")
    for c in data["failures"]:
        samp = "" if c["exact"] else f" (sampled {c['evaluated']})"
        lines.append(f"{c['k']:>3} {c['solvable']:>9} {c['total']:>10} {c['motion_solvable']:>10} "
                     f"{_fmt(c['worst_gdop'], '.4f'):>11} {_fmt(c['mean_gdop'], '.4f'):>10}  "
                     f"{','.join(c['worst_pattern']) or '-'}{samp}")
    if "patterns" in data:
        lines.append(_pattern_line(data["patterns"]))
    lines.append("solvable: " + data["solvable_definition"])
    if "tolerates_definition" in data:
        lines.append(data["tolerates_definition"])
    for kind, f in (data.get("fdi") or {}).items():
        lines += [""] + _fdi_lines(kind, f)
    return "\n".join(lines)


def _fdi_lines(kind: str, f: dict) -> list[str]:
    m = {k: _fmt(v, ".3g") for k, v in f["mean"].items()}
    return [
        f"FDI simulation, {kind} faults of {f['fault']:.3g} m/s^2 ({f['fault'] / f['sigma']:.3g} sigma, "
        f"sigma = {f['sigma']:.3g} m/s^2), {f['trials']} runs x {f['samples']} samples per faulty sensor, "
        f"seed {f['seed']}" + (f", motion: {f['motion']}" if f.get("motion") else ""),
        f"  chi2({f['dof']}) threshold {_fmt(f['threshold'], '.4g')} for P_FA = {f['false_alarm']:g}; "
        f"measured false-alarm rate {_fmt(f['false_alarm_rate'], '.4g')}",
        f"  mean over sensors: detection rate {m['detection_rate']} (analytic {m['detection_expected']}), "
        f"correct isolation {m['isolation_rate']}, to the right group {m['group_isolation_rate']}, "
        f"first alarm after {m['first_alarm_delay']} samples",
        f"  RMS |f error| [m/s^2]:       healthy {m['error_f_healthy']}, faulty {m['error_f_faulty']}, "
        f"after reconfiguration {m['error_f_reconfigured']}",
        f"  RMS |alpha error| [rad/s^2]: healthy {m['error_a_healthy']}, faulty {m['error_a_faulty']}, "
        f"after reconfiguration {m['error_a_reconfigured']}",
    ]


# ----------------------------------------------------------------------------------------------------
# One call: the analysis behind ``layout-opt redundancy``
# ----------------------------------------------------------------------------------------------------


def analyse(layout: Layout, model: str, *, fdi: bool = False, seed: int = 0, trials: int = 200,
            samples: int = 40, sigma: float = 1e-3, fault: float = 6.0, false_alarm: float = 1e-3,
            max_patterns: int = MAX_PATTERNS, motion: str = "sinusoid", k_max: int | None = None,
            pattern_samples: int | None = None,
            progress: Callable[[int, int, int, bool], None] | None = None) -> tuple[dict, ParityAnalysis]:
    """The report dict (and the ParityAnalysis) of one layout and model.

    ``fault`` in units of sigma [m/s^2]; ``seed`` seeds the pattern sampling and (seed, seed + 1) the
    bias and step simulations; ``samples`` is the FDI's samples per run, ``pattern_samples`` the failure
    patterns drawn per sampled k (see :func:`~layout_opt.redundancy.failure_analysis`, as ``k_max`` and
    ``progress``).

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
        The decoding model.
    fdi : bool
        Also simulate detection and isolation of bias and step faults.
    seed : int
        Seeds the pattern sampling and the simulations.
    trials, samples : int
        FDI runs per faulty sensor and samples per run.
    sigma : float
        Reading noise [m/s^2].
    fault : float
        Fault size in units of sigma.
    false_alarm : float
        False-alarm probability of the parity test.
    max_patterns : int
        Enumerate all C(N, k) failure patterns up to this many; beyond, sample.
    motion : str
        The FDI excitation (:data:`MOTIONS`).
    k_max : int, optional
        Largest number of failures examined.
    pattern_samples : int, optional
        Patterns drawn per sampled k.
    progress : callable, optional
        ``progress(k, k_max, evaluated, exact)``.

    Returns
    -------
    report : dict
        Plain data (:func:`report_dict`): parity, failures and, with ``fdi``, the simulations.
    parity : ParityAnalysis
        The parity analysis the report was built from.
    """
    par = parity_analysis(layout, model)
    fa = failure_analysis(layout, model, max_patterns=max_patterns, samples=pattern_samples, rng=seed,
                          k_max=k_max, progress=progress)
    sims = None
    if fdi:
        exc = named_motion(motion, samples)
        sims = {kind: simulate_fdi(layout, model, kind=kind, fault=fault * sigma, sigma=sigma,
                                   false_alarm=false_alarm, trials=trials, samples=samples, rng=seed + i,
                                   motion=exc)
                for i, kind in enumerate(("bias", "step"))}
    data = report_dict(layout, par, fa, sims)
    if fdi:
        for f in data["fdi"].values():
            f["motion"] = motion
    return data, par


# ----------------------------------------------------------------------------------------------------
# The reference-layout study (results/redundancy/)
# ----------------------------------------------------------------------------------------------------

REFERENCE_FDI = {"seed": 0, "trials": 200, "samples": 40, "sigma": 1e-3, "fault": 6.0, "false_alarm": 1e-3,
                 "motion": "sinusoid"}
REFERENCE_COMMAND = "python -c 'from layout_opt.cli.redundancy import write_reference_results as w; w()'"


def reference_data(layouts: Iterable[Layout]) -> dict[str, dict[str, dict]]:
    """Every layout under every model (FDI for paper-spherical-12, models 9 and 6): name -> model -> report."""
    out: dict[str, dict[str, dict]] = {}
    for layout in layouts:
        out[layout.name] = {}
        for model in MODELS:
            fdi = layout.name == "paper-spherical-12" and model in ("9", "6")
            out[layout.name][model] = analyse(layout, model, fdi=fdi, **REFERENCE_FDI)[0]
    return out


def summary_text(data: dict[str, dict[str, dict]]) -> str:
    """The table of every layout x model in ``data`` (:func:`reference_data`) and the paper's claims."""
    lines = [
        "Redundancy of the reference layouts (layout-opt redundancy; regenerate with",
        f"  {REFERENCE_COMMAND})",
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

