"""``layout-opt crb LAYOUT --omega WX WY WZ``: the Cramér-Rao bound of (f, alpha, omega) for one motion state.

Noise: ``--sigma`` [m/s^2] if given; else the layout file's ``meta: {noise_sigma: ...}`` (one number, a list
with one number per accelerometer, or a mapping sensor name -> number); else 0.01 m/s^2.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..config.layout_file import load_layout
from ..crb.bound import DEFAULT_SIGMA, Window, crb, describe_direction
from ..crb.fisher import rate_readings
from ..errors import InputError
from ..io import dump_json
from ..model import Layout

HELP = "Cramér-Rao bound of (f, alpha, omega) at a given angular rate; optional window and ML Monte-Carlo"

_UNITS = {"f": "m^2/s^4", "alpha": "rad^2/s^4", "omega": "rad^2/s^2"}
_ROOT_UNITS = {"f": "m/s^2", "alpha": "rad/s^2", "omega": "rad/s"}


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="LAYOUT", help="layout YAML file")
    p.add_argument("--omega", type=float, nargs=3, required=True, metavar=("WX", "WY", "WZ"),
                   help="angular rate [rad/s] (omega0, at the window's first sample, with --window)")
    p.add_argument("--sigma", type=float, metavar="S",
                   help=f"reading noise [m/s^2] of every sensor (default: the layout's meta.noise_sigma, "
                        f"else {DEFAULT_SIGMA})")
    p.add_argument("--window", type=int, metavar="K", help="K samples (with --rate): omega(t) = omega0 + alpha t")
    p.add_argument("--rate", type=float, metavar="HZ", help="sample rate [Hz] of the window")
    p.add_argument("--alpha", type=float, nargs=3, metavar=("AX", "AY", "AZ"),
                   help="angular acceleration [rad/s^2] of the window (default 0); without --window only the "
                        "true value of the Monte-Carlo")
    p.add_argument("--ml-trials", type=int, metavar="T", help="run a seeded Monte-Carlo of the ML estimator")
    p.add_argument("--seed", type=int, default=0, help="seed of the Monte-Carlo noise (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")


MAX_RATE = 1e6  # [rad/s] and [rad/s^2]: |omega|, |alpha| beyond it square past 1e12 and lose the readings


def _finite(flag: str, values) -> None:
    for v in values:
        if not math.isfinite(v):
            raise InputError(f"{flag}: expected finite numbers, got {v!r}")
    size = math.hypot(*(float(v) for v in values))
    if size > MAX_RATE:
        raise InputError(f"{flag}: expected a magnitude of at most {MAX_RATE:g} (rad/s, rad/s^2), got {size:g} "
                         "(its squares would overflow the readings)")


def _noise(layout: Layout, args: argparse.Namespace) -> tuple[np.ndarray | float, str]:
    if args.sigma is not None:
        if not (math.isfinite(args.sigma) and args.sigma > 0):
            raise InputError(f"--sigma: expected a positive noise level in m/s^2, got {args.sigma!r}")
        return float(args.sigma), "--sigma"
    extra = layout.meta.get("meta") or {}
    if "noise_sigma" not in extra:
        return DEFAULT_SIGMA, "default"
    raw = extra["noise_sigma"]
    key = "meta.noise_sigma"
    if isinstance(raw, dict):
        unknown = sorted(set(raw) - set(layout.names))
        if unknown:
            raise InputError(f"unknown accelerometer {unknown[0]!r}", file=args.file, key=f"{key}.{unknown[0]}")
        missing = [nm for nm in layout.names if nm not in raw]
        if missing:
            raise InputError(f"no noise level for accelerometer {missing[0]!r}", file=args.file, key=key)
        vals, keys = [raw[nm] for nm in layout.names], [f"{key}.{nm}" for nm in layout.names]
    elif isinstance(raw, list):
        if len(raw) != layout.n:
            raise InputError(f"expected {layout.n} noise levels (one per accelerometer), got {len(raw)}",
                             file=args.file, key=key)
        vals, keys = raw, [f"{key}[{i}]" for i in range(layout.n)]
    else:
        vals, keys = [raw], [key]
    out = []
    for v, k in zip(vals, keys, strict=True):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
            raise InputError(f"expected a positive noise level in m/s^2, got {v!r}", file=args.file, key=k)
        out.append(float(v))
    return (out[0] if not isinstance(raw, (dict, list)) else np.array(out)), f"layout {key}"


def _window(args: argparse.Namespace) -> Window | None:
    if (args.window is None) != (args.rate is None):
        raise InputError("--window and --rate go together")
    if args.window is None:
        return None
    if args.window < 1:
        raise InputError(f"--window: expected a positive number of samples, got {args.window}")
    if not (math.isfinite(args.rate) and args.rate > 0):
        raise InputError(f"--rate: expected a positive frequency in Hz, got {args.rate!r}")
    return Window(args.window, args.rate, args.alpha if args.alpha is not None else (0.0, 0.0, 0.0))


def _matrix(m):
    return None if m is None else [[float(x) for x in row] for row in m]


def _finite_or_none(x: float):
    return float(x) if math.isfinite(x) else None


def _blind_line(layout: Layout, omega: np.ndarray, direction: dict[str, float], names) -> bool | None:
    """For a null direction inside the rate block: do the rate readings stay equal along the whole line?"""
    if not direction or not all(nm.startswith("omega") for nm in direction):
        return None
    v = np.array([direction.get(nm, 0.0) for nm in names[6:]])
    scale = max(float(np.linalg.norm(omega)), 1.0)
    h0 = rate_readings(layout.positions, layout.axes, omega)
    worst = max(float(np.max(np.abs(rate_readings(layout.positions, layout.axes, omega + t * scale * v) - h0)))
                for t in (-2.0, -0.5, 0.5, 2.0))
    return worst <= 1e-12 * max(1.0, layout.size * scale**2)


def run(args: argparse.Namespace) -> int:
    _finite("--omega", args.omega)
    if args.alpha is not None:
        _finite("--alpha", args.alpha)
    if args.ml_trials is not None and args.ml_trials < 1:
        raise InputError(f"--ml-trials: expected a positive number of trials, got {args.ml_trials}")
    window = _window(args)
    layout = load_layout(args.file)
    if layout.n < 6:
        raise InputError(f"expected at least 6 accelerometers (six unknowns f, alpha), got {layout.n}",
                         file=args.file, key="accelerometers")
    sigma, sigma_source = _noise(layout, args)
    omega = np.array(args.omega, dtype=float)
    res = crb(layout, omega, sigma=sigma, window=window)

    directions = res.unidentifiable_directions()
    blind = [_blind_line(layout, omega, d, res.parameters) if window is None else None for d in directions]
    data: dict = {
        "layout": layout.name,
        "n": layout.n,
        "size": layout.size,
        "sigma": sigma if np.ndim(sigma) == 0 else [float(x) for x in np.atleast_1d(sigma)],
        "sigma_source": sigma_source,
        "sigma_ref": res.sigma_ref,
        "omega": [float(x) for x in omega],
        "window": None if window is None else {
            "samples": window.samples, "rate": window.rate, "alpha": [float(x) for x in window.alpha],
            "t_end": window.t_end, "omega_end": [float(x) for x in res.omega_end]},
        "parameters": list(res.parameters),
        "fisher_rank": res.rank,
        "identifiable": dict(zip(res.parameters, res.identifiable, strict=True)),
        "f_identifiable": res.f_identifiable,
        "alpha_identifiable": res.alpha_identifiable,
        "omega_identifiable": res.omega_identifiable,
        "sign_ambiguous": res.sign_ambiguous,
        "crb_trace_f": _finite_or_none(res.trace_f),
        "crb_trace_alpha": _finite_or_none(res.trace_alpha),
        "crb_trace_omega": _finite_or_none(res.trace_omega),
        "crb_f": _matrix(res.crb_f),
        "crb_alpha": _matrix(res.crb_alpha),
        "crb_omega": _matrix(res.crb_omega),
        "units": {"crb_trace_f": _UNITS["f"], "crb_trace_alpha": _UNITS["alpha"], "crb_trace_omega": _UNITS["omega"]},
        "tau_f_alpha": _finite_or_none(res.tau_f_alpha),
        "tau_f_alpha_known_omega": _finite_or_none(res.tau_f_alpha_known_omega),
        "omega_index": _finite_or_none(res.omega_index),
        "unidentifiable_directions": directions,
        "unidentifiable_directions_coordinates": "scaled (f [m/s^2], a alpha, a |omega| omega)",
        "blind_along_line": blind,
        "seed": args.seed if args.ml_trials is not None else None,
    }
    if args.ml_trials is not None:
        from ..crb.ml import monte_carlo

        mc = monte_carlo(layout, omega, sigma=sigma, alpha=None if window is not None else args.alpha,
                         window=window, trials=args.ml_trials, seed=args.seed)
        data["ml_over_crb"] = dict(mc.ratio)
        data["ml"] = {
            "trials": mc.trials,
            "seed": mc.seed,
            "mse": dict(mc.mse),
            "ml_over_crb_se": dict(mc.ratio_se),
            "ml_over_crb_control_variate": dict(mc.ratio_control_variate),
            "bias": {g: [float(x) for x in v] for g, v in mc.bias.items()},
            "bias_se": {g: [float(x) for x in v] for g, v in mc.bias_se.items()},
            "sign_identifiable": mc.sign_identifiable,
            "sign_flips": mc.sign_flips,
            "converged": mc.converged,
        }
    if args.json:
        print(dump_json(data), end="")
        return 0
    print(_text(data, res))
    return 0


def _fmt_vec(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def _text(d: dict, res) -> str:
    win = d["window"]
    mode = "one sample" if win is None else (f"window of {win['samples']} samples at {win['rate']:g} Hz, "
                                             f"alpha = {_fmt_vec(win['alpha'])} rad/s^2")
    sig = d["sigma"]
    sig_text = f"{sig:g} m/s^2" if not isinstance(sig, list) else f"per sensor ({min(sig):g}..{max(sig):g} m/s^2)"
    lines = [
        f"Cramér-Rao bound of {d['layout']} (N = {d['n']}, a = {d['size']:g} m): omega = {_fmt_vec(d['omega'])} rad/s"
        + ("" if win is None else f" at t = 0 ({_fmt_vec(win['omega_end'])} rad/s at the window end)"),
        f"  {mode}, sigma = {sig_text} ({d['sigma_source']})",
        f"  Fisher information: rank {d['fisher_rank']} of 9",
        "  identifiable: " + ", ".join(f"{g} {'yes' if d[g + '_identifiable'] else 'no'}"
                                       for g in ("f", "alpha", "omega")),
    ]
    for g in ("f", "alpha", "omega"):
        tr = d[f"crb_trace_{g}"]
        what = "omega at the window end" if (g == "omega" and win is not None) else g
        if tr is None:
            lines.append(f"  tr CRB_{g:<6}  not identifiable ({what})")
        else:
            lines.append(f"  tr CRB_{g:<6} {tr:.4g} {_UNITS[g]}   (rms error >= {math.sqrt(tr):.4g} "
                         f"{_ROOT_UNITS[g]}, {what})")
    tau, tau6 = d["tau_f_alpha"], d["tau_f_alpha_known_omega"]
    lines.append(f"  tau_f_alpha = {tau:.4g}" if tau is not None else "  tau_f_alpha = inf")
    if tau6 is not None:
        lines[-1] += f"   (with omega known: {tau6:.4g}; the price of estimating omega: "
        lines[-1] += f"{(tau / tau6 - 1) * 100:.3g} %)" if tau is not None else "unbounded)"
    oi = d["omega_index"]
    lines.append(f"  omega_index = {oi:.4g}" if oi is not None else "  omega_index = inf (omega not identifiable)")
    for k, (dirn, blind) in enumerate(zip(d["unidentifiable_directions"], d["blind_along_line"], strict=True)):
        text = describe_direction(dirn)
        if all(nm.startswith("omega") for nm in dirn):
            v = np.array([dirn.get(nm, 0.0) for nm in res.parameters[6:]])
            if not np.any(d["omega"]):
                sentence = ("at omega = 0 the readings are quadratic in omega with zero slope: no direction of "
                            "omega is seen to first order")
                lines.append(f"  blind direction {k + 1}: {text}: {sentence}")
                continue
            sentence = (f"a change of the rate along {_fmt_vec(v)} leaves every reading unchanged to first order "
                        "(this component of omega is not observed)")
            if blind:
                sentence += "; the readings stay the same along that whole line of rates, so a rotation about it " \
                            "leaves no trace in the readings at all"
        else:
            sentence = "this combination of parameters changes no reading to first order"
        lines.append(f"  blind direction {k + 1}: {text}: {sentence}")
    if d["sign_ambiguous"]:
        lines.append("  sign: +omega and -omega give the same readings (h is even in omega)"
                     + ("" if win is None else " while alpha = 0") + "; omega is determined up to sign")
    if "ml" in d:
        ml = d["ml"]
        parts = []
        for g in ("f", "alpha", "omega"):
            r, se = d["ml_over_crb"][g], ml["ml_over_crb_se"][g]
            parts.append(f"{g} {r:.3f} +- {se:.3f}" if r is not None else f"{g} n/a")
        lines.append(f"  ML Monte-Carlo ({ml['trials']} trials, seed {ml['seed']}): MSE / CRB = " + ", ".join(parts)
                     + ("" if ml["sign_identifiable"] else " (omega modulo sign)"))
        cv = ml["ml_over_crb_control_variate"]
        lines.append("    with the efficient first-order error on the same noise as control variate: "
                     + ", ".join(f"{g} {cv[g]:.4f}" if cv[g] is not None else f"{g} n/a"
                                 for g in ("f", "alpha", "omega")))
        if ml["sign_identifiable"] and ml["sign_flips"] > 0:
            lines.append(f"  the ML estimate took the wrong sign of omega in {ml['sign_flips'] * 100:.3g} % of the "
                         "trials: alpha over the window separates +omega from -omega only weakly (the bound is local)")
    return "\n".join(lines)
