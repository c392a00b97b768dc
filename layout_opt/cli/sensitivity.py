"""``layout-opt sensitivity LAYOUT --problem PROBLEM.yaml``: installation-error sensitivity of a layout.

Monte-Carlo (exact perturbed geometry, nominal decoder) with standard errors, next to the first-order
closed form and a rigorous bound on the first-order remainder of the mean squared errors.
"""

from __future__ import annotations

import argparse
import math

from ..config.layout_file import choose_model, load_layout
from ..config.sensitivity import MAX_SAMPLES, load_sensitivity_file
from ..errors import InputError, short_repr
from ..io import dump_json
from ..model import MODELS, evaluate_model
from ..sensitivity import first_order, first_order_remainder_bound, monte_carlo

HELP = "installation-error sensitivity of a layout: Monte-Carlo and first order (the problem's sensitivity:)"

LIN = "p'' + g  [m/s^2]"
ANG = "w'  [rad/s^2]"
_UNKNOWNS = ("f_x", "f_y", "f_z", "alpha_x", "alpha_y", "alpha_z")


def configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("layout", help="layout YAML file")
    p.add_argument("--problem", required=True, help="problem YAML file with a sensitivity: section")
    p.add_argument("--samples", type=int, help="Monte-Carlo samples (default: the section's samples)")
    p.add_argument("--seed", type=int, help="random seed (default: the section's seed)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    if args.samples is not None and args.samples < 2:
        raise InputError(f"--samples: expected an integer >= 2, got {args.samples}")
    if args.samples is not None and args.samples > MAX_SAMPLES:
        raise InputError(f"--samples: expected an integer 2 .. {MAX_SAMPLES:,} (the sensitivity section's "
                         f"limit), got {short_repr(args.samples)}")
    if args.seed is not None and args.seed < 0:
        raise InputError(f"--seed: expected a non-negative integer, got {args.seed}")
    spec, problem_model = load_sensitivity_file(args.problem)
    layout = load_layout(args.layout)
    # the section's own model, else the layout's design model, else the problem file's model, else 9
    choice = choose_model(layout, given=((spec.model if "model" in spec.model_fields_set else None,
                                          "the sensitivity section's model"),),
                          after=((problem_model, "the problem file's model"),), default=spec.model,
                          default_why="the paper's decoder")
    model = choice["model"]
    need = MODELS[model].n_unknowns
    if layout.n < need:
        raise InputError(f"model {model} has {need} unknowns and needs at least {need} accelerometers, "
                         f"got {layout.n}", file=args.layout, key="accelerometers")
    report = evaluate_model(layout, model)
    if not report.motion_identifiable:
        raise InputError(f"p'' and w' are not identifiable under model {model} ({report.reason})",
                         file=args.layout, key="accelerometers")
    samples = args.samples if args.samples is not None else spec.samples
    seed = args.seed if args.seed is not None else spec.seed
    errors = spec.error_model()
    states = spec.states()
    mc = monte_carlo(layout, model, errors, states, samples=samples, rng=seed)
    fo = first_order(layout, model, errors, states)
    bound = first_order_remainder_bound(layout, model, errors, states)
    setup = spec.to_setup()
    term = _objective_term(layout, model, setup)
    data = {
        "layout": layout.name,
        "layout_status": layout.meta.get("status"),
        "size": layout.size,
        "model": model,
        "model_choice": choice,
        "model_valid": report.valid,
        "distribution": errors.distribution,
        "position_error": errors.position,
        "axis_error": errors.axis,
        "scale_factor_error": errors.scale_factor,
        "bias_error": errors.bias,
        "gravity": spec.gravity,
        "states": states.n,
        "samples": samples,
        "seed": seed,
        "rms_linear": mc.rms_linear,
        "rms_linear_se": mc.rms_linear_se,
        "rms_angular": mc.rms_angular,
        "rms_angular_se": mc.rms_angular_se,
        "rms_angular_times_a": mc.rms_angular * layout.size,
        "components": {
            k: {"rms": math.sqrt(m), "mse": m, "mse_se": se,
                "first_order_rms": math.sqrt(f)}
            for k, m, se, f in zip(_UNKNOWNS, mc.component_mse, mc.component_mse_se, fo.component_mse,
                                   strict=True)
        },
        "first_order": {
            "rms_linear": fo.rms_linear,
            "rms_angular": fo.rms_angular,
            "bias_rms_linear": math.sqrt(fo.bias_mse_linear),
            "bias_rms_angular": math.sqrt(fo.bias_mse_angular),
            "mse_remainder_bound_linear": bound[0],
            "mse_remainder_bound_angular": bound[1],
        },
        "objective_term": term,
        "seconds": mc.seconds,
    }
    if args.json:
        print(dump_json(data), end="")
        return 0
    print(_table(data))
    return 0


def _objective_term(layout, model: str, setup) -> dict:
    """The scalar the optimiser uses for the ``sensitivity`` term, at this layout: sqrt(w_l E|e_f|^2 + w_a a^2
    E|e_alpha|^2) [m/s^2] by the section's method (first order, or the sample average over its fixed draws),
    evaluated with the optimiser's own compiled function (:func:`layout_opt.sensitivity.sensitivity_objective`)."""
    import numpy as np

    from ..sensitivity import sensitivity_objective

    f = sensitivity_objective(layout.n, layout.size, model, setup)
    value = float(np.asarray(f(layout.positions, layout.axes)).item())
    wl, wa = setup.weights
    out = {"value": math.sqrt(max(value, 0.0)), "squared": value, "unit": "m/s^2", "method": setup.method,
           "saa_samples": None, "weights": {"linear": wl, "angular": wa}, "model": model}
    if setup.method == "saa":  # the K the objective used (chosen from the pilot's standard error) and why
        from ..sensitivity.objective import saa_plan

        plan = saa_plan(layout.n, layout.size, setup)
        out |= {"saa_samples": plan.samples, "saa_samples_max": setup.saa_samples,
                "saa_expected_rel_se": plan.expected_rel_se, "saa_pilot_samples": plan.pilot}
    return out


def _table(d: dict) -> str:
    status = f" ({d['layout_status']})" if d.get("layout_status") else ""
    grav = "on" if d["gravity"] else "off"
    lines = [
        f"installation-error sensitivity of {d['layout']}{status}, a = {d['size'] * 1000:g} mm, model {d['model']}"
        + ("" if d["model_valid"] else " (MISSPECIFIED for this layout)"),
        f"decoding with {d['model_choice']['text']}",
        f"errors: position {d['position_error'] * 1000:g} mm, axis {d['axis_error']:g} rad, "
        f"{d['distribution']}; scale {d['scale_factor_error']:g}, bias {d['bias_error']:g} m/s^2; gravity {grav}",
        f"{d['states']} motion state(s), {d['samples']} samples, seed {d['seed']} ({d['seconds']:.3g} s)",
        "",
        f"{'output':<22}{'Monte-Carlo RMS':>18}{'+- s.e.':>12}{'first order':>14}",
        f"{LIN:<22}{d['rms_linear']:>18.5g}{d['rms_linear_se']:>12.2g}"
        f"{d['first_order']['rms_linear']:>14.5g}",
        f"{ANG:<22}{d['rms_angular']:>18.5g}{d['rms_angular_se']:>12.2g}"
        f"{d['first_order']['rms_angular']:>14.5g}",
        "",
        f"{'component':<22}{'Monte-Carlo RMS':>18}{'':>12}{'first order':>14}",
    ]
    for k, c in d["components"].items():
        unit = "[m/s^2]" if k.startswith("f") else "[rad/s^2]"
        lines.append(f"{k + '  ' + unit:<22}{c['rms']:>18.5g}{'':>12}{c['first_order_rms']:>14.5g}")
    t = d["objective_term"]
    how = ("first order" if t["method"] == "analytic" else
           f"first order + sample average of the remainder over {t['saa_samples']} fixed draws")
    lines += ["", f"objective term 'sensitivity' (what optimize and pareto minimise): sqrt({t['weights']['linear']:g} "
              f"E|e_f|^2 + {t['weights']['angular']:g} a^2 E|e_w'|^2) = {t['value']:.5g} m/s^2 ({how}, model "
              f"{t['model']})"]
    fo = d["first_order"]
    if fo["mse_remainder_bound_linear"] is not None:
        lines.append("")
        lines.append(f"first-order remainder bound on the mean squared error: "
                     f"{fo['mse_remainder_bound_linear']:.3g} m^2/s^4 (linear), "
                     f"{fo['mse_remainder_bound_angular']:.3g} rad^2/s^4 (angular)")
    return "\n".join(lines)
