"""The estimation-aware design study (issue 17, item 5): ``results/crb/`` via ``layout-opt crb-study``.

N = 12 single free axes on the sphere a = 35 mm, sigma = 0.01 m/s^2, omega0 from 1 to 5 rad/s:

* the closed-form lower bound of ``crb_worst`` (:func:`~layout_opt.crb.worst.crb_worst_lower_bound`) and the
  axis tilt it rewards;
* the optimum of ``crb_worst`` (unit weights, SI; :func:`layout_opt.optimize.worst_case.design_worst_case`: multi-start,
  then the exchange loop until the smoothed and the true worst case agree to ``tol``);
* the best GDOP-optimal layout: the same objective subject to GDOP <= sqrt(18/N) (1 + ``family_eps``), i.e.
  within the optimal set of the GDOP problem (the paper's problem for single free axes; that set has tangent
  axes only, so it is searched with ``axes: tangent``);
* reference layouts evaluated at every omega0: the paper's (problems/layouts/paper-spherical-12.yaml), the
  isotropic triad array (tetra-triads-12.yaml) and the design card's GDOP optimum (an arbitrary member of the
  GDOP-optimal family, results/sweep/design-card/layouts/design-card-sphere-free-n12.yaml);
* where the optimum leaves the GDOP-optimal family: bisection on omega0 of "GDOP of the crb optimum exceeds the
  bound by more than ``leave_tol``", between the grid points where that changes;
* omega_index over the sphere of directions (the maps' data) for the paper's, the triads', the GDOP-card and
  the optimal layouts;
* which layouts of the design-card sweep (N = 9..18) are blind to some rotation (:func:`~layout_opt.crb.blind.
  blind_check`).

Every value of a layout is computed here from the layout (true worst cases by grid + refinement), so the
committed tables can be checked against the committed layout files (:func:`evaluate_layout`). ``run``
returns JSON-able data plus the layouts and the map arrays; it writes nothing and imports no matplotlib.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from ..config.layout_file import load_layout
from ..crb.blind import blind_check
from ..crb.bound import rate_coupling
from ..crb.worst import CRBTermSpec, crb_worst_lower_bound, direction_traces, hemisphere_directions, true_worst_case
from ..model import Layout, evaluate_model

__all__ = ["OMEGAS", "REFERENCES", "run", "crb_problem", "evaluate_layout", "omega_index_map", "sphere_grid",
           "blind_table", "random_blindness", "table_rows", "TABLE_COLUMNS"]

ROOT = Path(__file__).resolve().parents[2]
OMEGAS = (1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0)
REFERENCES = {
    "paper": "problems/layouts/paper-spherical-12.yaml",
    "triads": "problems/layouts/tetra-triads-12.yaml",
    "gdop_card": "results/sweep/design-card/layouts/design-card-sphere-free-n12.yaml",
}
DESIGN_CARD = "results/sweep/design-card/layouts"
LBFGS = {"hessian": "limited-memory"}  # the exact Hessian of 64 inlined directions is too large to build
# the GDOP-capped problem: its optimum sits on the cap of a thin shell around the GDOP-optimal set, where IPOPT
# with a limited-memory Hessian stalls at violations ~1e-8 (the optimiser's feasibility tolerance); SLSQP's
# dense quasi-Newton step satisfies the cap to round-off
FAMILY_SOLVER = ("nlopt:LD_SLSQP", {"maxeval": 3000, "xtol_rel": 1e-10, "ftol_rel": 1e-12})


def crb_problem(omega0: float, *, n: int = 12, size: float = 0.035, sigma: float = 0.01, directions: int = 64,
                gdop_max: float | None = None):
    """The study's DesignProblem: crb_worst at omega0 (unit weights) on N single free axes, optionally GDOP-capped."""
    from ..config.problem import problem_from_mapping

    m = {"name": f"crb-sphere-single-{n}-w{omega0:g}", "n": n, "size": size, "units": "single", "axes": "free",
         "model": "6", "objective": "crb_worst",
         "crb": {"omega": float(omega0), "sigma": float(sigma), "directions": int(directions)}}
    if gdop_max is not None:
        # GDOP = sqrt(18/N) needs tr D = sum_i |r_i x u_i|^2 / a^2 = N, i.e. every axis tangent (u_i . r_i = 0):
        # the GDOP-optimal family of free axes lies in the tangent parameterisation, which the cap then searches
        m["name"] += "-gdop-family"
        m["axes"] = "tangent"
        m["constraints"] = [{"index": "gdop", "max": float(gdop_max)}]
    return problem_from_mapping(m, file="<crb study>")[0]


def evaluate_layout(layout: Layout, omega0: float, *, sigma: float = 0.01, n_grid: int = 4096) -> dict:
    """Every number the study reports for one layout at omega0 (JSON-able; inf where blind).

    crb_worst [SI] and crb_f_alpha_worst [1] (true worst cases), the traces at the crb_worst direction,
    omega_index over a grid of directions (max, min), model-6 GDOP and its excess over sqrt(18/N), the radial
    component |u.r|/a of the axes, ||J^T Q|| (zero iff CRB(f, alpha) = model 6 for every omega, docs/crb.md
    fact 6), and the blindness search.
    """
    spec = CRBTermSpec(omega=float(omega0), sigma=float(sigma))
    wc = true_worst_case(layout, term="crb_worst", spec=spec, n_grid=n_grid)
    tau = true_worst_case(layout, term="crb_f_alpha_worst", spec=spec, n_grid=n_grid)
    tf, ta, tw, _ = direction_traces(layout.positions, layout.axes, wc.direction[None, :], size=layout.size,
                                     sigma=sigma, omega0=omega0)
    dirs = hemisphere_directions(n_grid)
    _, _, tw_all, _ = direction_traces(layout.positions, layout.axes, dirs, size=layout.size, sigma=sigma,
                                       omega0=1.0)
    om = layout.size**2 * tw_all / sigma**2  # omega_index (independent of |omega|)
    gdop = float(evaluate_model(layout, "6").indices.gdop)
    bound = math.sqrt(18.0 / layout.n)
    tilt = np.abs(np.sum(layout.axes * layout.positions, axis=1)) / layout.size
    blind = blind_check(layout, sigma=sigma, n_grid=n_grid)
    return {
        "crb_worst": float(wc.value),
        "worst_direction": [float(x) for x in wc.direction],
        "trace_f": float(tf[0]), "trace_alpha": float(ta[0]), "trace_omega": float(tw[0]),
        "crb_f_alpha_worst": float(tau.value),
        "omega_index_max": float(np.max(om)), "omega_index_min": float(np.min(om)),
        "gdop": gdop, "gdop_excess": gdop / bound - 1.0,
        "tilt_mean": float(np.mean(tilt)), "tilt_min": float(np.min(tilt)), "tilt_max": float(np.max(tilt)),
        "rate_coupling": float(np.linalg.norm(rate_coupling(layout, sigma=sigma))),
        "blind": blind.blind, "blind_exact": blind.exact, "min_singular_ratio": blind.min_ratio,
    }


def sphere_grid(n_lon: int = 180, n_lat: int = 90) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lon edges (n_lon + 1,) [rad], lat edges (n_lat + 1,) [rad], unit directions at the cell centres
    (n_lat, n_lon, 3)) of an equiangular grid over the whole sphere of directions."""
    lon = np.linspace(-math.pi, math.pi, n_lon + 1)
    lat = np.linspace(-math.pi / 2, math.pi / 2, n_lat + 1)
    lo, la = np.meshgrid(0.5 * (lon[1:] + lon[:-1]), 0.5 * (lat[1:] + lat[:-1]))
    d = np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], axis=-1)
    return lon, lat, d


def omega_index_map(layout: Layout, *, sigma: float = 0.01, n_lon: int = 180, n_lat: int = 90) -> dict:
    """omega_index = a^2 |omega|^2 tr CRB_omega / sigma^2 over the sphere of omega directions (inf where blind).

    Returns {"lon_edges", "lat_edges", "omega_index" (n_lat, n_lon) at the cell centres, "blind_directions"
    (the exact blind directions of :func:`~layout_opt.crb.blind.blind_check`, which a grid can miss)}.
    """
    lon, lat, d = sphere_grid(n_lon, n_lat)
    _, _, tw, _ = direction_traces(layout.positions, layout.axes, d.reshape(-1, 3), size=layout.size, sigma=sigma,
                                   omega0=1.0)
    vals = (layout.size**2 * tw / sigma**2).reshape(d.shape[:2])
    b = blind_check(layout, sigma=sigma, n_grid=1024)
    return {"lon_edges": lon, "lat_edges": lat, "omega_index": np.where(np.isnan(vals), np.inf, vals),
            "blind_directions": np.array(b.blind_directions).reshape(-1, 3)}


def blind_table(directory: Path, *, n_grid: int = 4096) -> list[dict]:
    """The blindness search over every layout file of ``directory`` (the design-card sweep), N = 9..18."""
    rows = []
    for path in sorted(Path(directory).glob("*.yaml")):
        lay = load_layout(path)
        b = blind_check(lay, n_grid=n_grid)
        family, n = path.stem.removeprefix("design-card-").rsplit("-n", 1)
        rows.append({"layout": path.stem, "family": family, "n": int(n), "blind": b.blind, "exact": b.exact,
                     "min_singular_ratio": b.min_ratio, "direction": [float(x) for x in b.direction],
                     "blind_directions": [list(v) for v in b.blind_directions], "static_rank": b.static_rank})
    rows.sort(key=lambda r: (r["family"], r["n"]))
    return rows


def random_blindness(*, ns=(9, 10, 11, 12), layouts: int = 20, seed: int = 0, n_grid: int = 2048) -> list[dict]:
    """How often random layouts (uniform points on the sphere, uniform axes; seeded) are blind, per N."""
    out = []
    rng = np.random.default_rng(seed)
    for n in ns:
        exact = practical = 0
        ratios = []
        for _ in range(layouts):
            x, u = rng.standard_normal((n, 3)), rng.standard_normal((n, 3))
            lay = Layout(name=f"random-{n}", size=0.035, positions=0.035 * x / np.linalg.norm(x, axis=1)[:, None],
                         axes=u)
            b = blind_check(lay, n_grid=n_grid)
            exact += b.exact
            practical += b.blind
            ratios.append(b.min_ratio)
        out.append({"n": n, "layouts": layouts, "exact": exact, "blind": practical,
                    "min_ratio_smallest": float(min(ratios)), "min_ratio_largest": float(max(ratios))})
    return out


def _design(omega0: float, *, gdop_max, starts, seed, tol, workers, directions, sigma, n, size, warm=None):
    """Multi-start + exchange loop; with ``warm`` (a layout) also the exchange loop from it, keeping the better."""
    from ..optimize.worst_case import design_worst_case, refine_worst_case

    prob = crb_problem(omega0, n=n, size=size, sigma=sigma, directions=directions, gdop_max=gdop_max)
    solver, options = ("ipopt", LBFGS) if gdop_max is None else FAMILY_SOLVER
    res = design_worst_case(prob, solver=solver, options=options, starts=starts, seed=seed, tol=tol, workers=workers)
    source = "multi-start"
    alternative = None
    if warm is not None:
        alt = refine_worst_case(prob, res.initial, solver=solver, options=options, tol=tol, seed=seed, start=warm)
        alternative = {"source": f"from {warm.name}", "objective": alt.objective, "converged": alt.converged}
        if alt.converged and alt.objective < res.objective:
            alternative = {"source": "multi-start", "objective": res.objective, "converged": res.converged}
            res, source = alt, f"from {warm.name}"
    summary = {"source": source, "alternative": alternative,
               "objective": res.objective, "converged": res.converged, "message": res.message,
               "rounds": len(res.rounds) - 1, "smoothed": res.checks[0].smoothed, "set_max": res.checks[0].set_max,
               "relative_gap": res.checks[0].gap, "final_directions": len(res.problem.crb_spec.directions()),
               "final_beta": res.problem.crb_spec.beta, "final_crb": res.problem.crb_spec.to_dict(),
               "starts_objectives": [s.objective for s in res.initial.starts], "time_s": res.time_s,
               "solver": solver, "solver_options": dict(options)}
    return res.layout, summary


def run(*, omegas=OMEGAS, n: int = 12, size: float = 0.035, sigma: float = 0.01, starts: int = 8,
        family_starts: int = 16, seed: int = 0,
        tol: float = 1e-4, directions: int = 64, family_eps: float = 1e-5, leave_tol: float = 1e-4,
        bisect_steps: int = 4, workers: int = 1, blind: bool = True, maps: bool = True, root: Path = ROOT,
        progress=None) -> dict:
    """The study's data (module docstring). Deterministic for given arguments.

    ``starts`` random starts for the crb_worst optimum, ``family_starts`` for the GDOP-capped problem (its
    landscape has more local minima). Returns a dict with JSON-able ``settings``, ``rows`` (one per omega0),
    ``transition``, ``references``,
    ``blind`` (design card) and, not JSON-able, ``layouts`` (name -> Layout) and ``maps`` (name -> arrays).
    """
    t0 = time.perf_counter()
    say = progress or (lambda msg: None)
    bound = math.sqrt(18.0 / n)
    refs = {k: load_layout(Path(root) / p) for k, p in REFERENCES.items()}
    kw = {"starts": starts, "seed": seed, "tol": tol, "workers": workers, "directions": directions, "sigma": sigma,
          "n": n, "size": size}
    rows, layouts = [], {}
    for w in omegas:
        name_o, name_f = f"crb-optimum-w{w:g}", f"gdop-family-best-w{w:g}"
        say(f"omega0 = {w:g}: best GDOP-optimal layout")
        fam, fam_run = _design(w, gdop_max=bound * (1 + family_eps), **{**kw, "starts": family_starts})
        # the optimum: the multi-start's, or the exchange loop from the best GDOP-optimal layout (a feasible start
        # of the unconstrained problem) if that ends lower
        say(f"omega0 = {w:g}: crb_worst optimum")
        opt, opt_run = _design(w, gdop_max=None, warm=fam.replace(name=name_f), **kw)
        layouts[name_o] = opt.replace(name=name_o)
        layouts[name_f] = fam.replace(name=name_f)
        lb, x_lb = crb_worst_lower_bound(n, size=size, spec=CRBTermSpec(omega=float(w), sigma=float(sigma)))
        row = {"omega0": float(w), "lower_bound": {"crb_worst": lb, "tilt": math.sqrt(x_lb)},
               "optimum": {**evaluate_layout(opt, w, sigma=sigma), "run": opt_run, "layout": name_o},
               "gdop_family_best": {**evaluate_layout(fam, w, sigma=sigma), "run": fam_run, "layout": name_f}}
        for k, lay in refs.items():
            row[k] = evaluate_layout(lay, w, sigma=sigma)
        rows.append(row)

    # where the optimum leaves the GDOP-optimal family: its GDOP excess crosses leave_tol
    transition = {"criterion": f"GDOP of the crb_worst optimum above sqrt(18/N) by more than {leave_tol:g} "
                               "(relative)", "leave_tol": leave_tol, "steps": []}
    outside = [r["optimum"]["gdop_excess"] > leave_tol for r in rows]
    cross = [i for i in range(len(rows) - 1) if outside[i] and not outside[i + 1]]
    if cross:
        lo, hi = rows[cross[0]]["omega0"], rows[cross[0] + 1]["omega0"]
        for _ in range(bisect_steps):
            mid = 0.5 * (lo + hi)
            say(f"transition: omega0 = {mid:g}")
            lay, info = _design(mid, gdop_max=None, **kw)
            ev = evaluate_layout(lay, mid, sigma=sigma)
            transition["steps"].append({"omega0": mid, "gdop_excess": ev["gdop_excess"], "tilt_mean": ev["tilt_mean"],
                                        "crb_worst": ev["crb_worst"], "converged": info["converged"]})
            if ev["gdop_excess"] > leave_tol:
                lo = mid
            else:
                hi = mid
        transition["bracket"] = [lo, hi]
        # near the transition the tilt grows like sqrt(omega* - omega0) (a pitchfork): extrapolate mean tilt^2
        # linearly to zero through the two tilted points closest to the bracket
        pts = sorted([(s["omega0"], s["tilt_mean"]) for s in transition["steps"] if s["gdop_excess"] > leave_tol]
                     + [(r["omega0"], r["optimum"]["tilt_mean"]) for r in rows if r["optimum"]["gdop_excess"] >
                        leave_tol])[-2:]
        if len(pts) == 2 and pts[1][0] > pts[0][0]:
            (w1, c1), (w2, c2) = pts
            slope = (c2**2 - c1**2) / (w2 - w1)
            transition["tilt_squared_zero"] = w2 - c2**2 / slope if slope < 0 else None
            transition["tilt_squared_points"] = [list(p) for p in pts]
    else:
        transition["bracket"] = None

    curve = []
    for w in np.linspace(omegas[0], omegas[-1], 161):
        lb, x_lb = crb_worst_lower_bound(n, size=size, spec=CRBTermSpec(omega=float(w), sigma=float(sigma)))
        curve.append({"omega0": float(w), "crb_worst": lb, "tilt": math.sqrt(x_lb)})
    out = {
        "lower_bound_curve": curve,
        "settings": {"n": n, "size": size, "sigma": sigma, "omegas": [float(w) for w in omegas], "starts": starts,
                     "family_starts": family_starts,
                     "seed": seed, "tol": tol, "directions": directions, "family_eps": family_eps,
                     "gdop_bound": bound, "weights": {"f": 1.0, "alpha": 1.0, "omega": 1.0},
                     "solver": {"optimum": ["ipopt", dict(LBFGS)], "gdop_family": list(FAMILY_SOLVER)},
                     "references": dict(REFERENCES)},
        "rows": rows,
        "transition": transition,
        "layouts": layouts,
    }
    if blind:
        say("design card: blindness")
        out["blind"] = blind_table(Path(root) / DESIGN_CARD)
        out["random_blind"] = random_blindness(seed=seed)
    if maps:
        pick = {"paper": refs["paper"], "triads": refs["triads"], "gdop_card": refs["gdop_card"]}
        for w in (omegas[0], omegas[-1]):
            pick[f"crb-optimum-w{w:g}"] = layouts[f"crb-optimum-w{w:g}"]
        pick[f"gdop-family-best-w{omegas[0]:g}"] = layouts[f"gdop-family-best-w{omegas[0]:g}"]
        out["maps"] = {k: omega_index_map(v, sigma=sigma) for k, v in pick.items()}
    out["time_s"] = time.perf_counter() - t0
    return out


TABLE_COLUMNS = ("omega0", "lower_bound", "lower_bound_tilt", "optimum_crb_worst", "optimum_smoothed", "optimum_gap",
                 "optimum_rounds",
                 "optimum_gdop_excess", "optimum_tilt_mean", "optimum_tilt_min", "optimum_tilt_max",
                 "optimum_trace_f", "optimum_trace_alpha", "optimum_trace_omega", "optimum_omega_index_min",
                 "optimum_omega_index_max",
                 "family_crb_worst", "family_gdop_excess", "family_tilt_max", "gain_over_family", "gdop_card_crb_worst",
                 "triads_crb_worst", "paper_crb_worst", "paper_crb_f_alpha_worst")


def table_rows(data: dict) -> list[dict]:
    """One flat row per omega0 (the columns of table.csv / table.md)."""
    out = []
    for r in data["rows"]:
        o, f = r["optimum"], r["gdop_family_best"]
        out.append({
            "omega0": r["omega0"], "lower_bound": r["lower_bound"]["crb_worst"],
            "lower_bound_tilt": r["lower_bound"]["tilt"], "optimum_crb_worst": o["crb_worst"],
            "optimum_smoothed": o["run"]["smoothed"],
            "optimum_gap": o["run"]["relative_gap"], "optimum_rounds": o["run"]["rounds"],
            "optimum_gdop_excess": o["gdop_excess"], "optimum_tilt_mean": o["tilt_mean"],
            "optimum_tilt_min": o["tilt_min"], "optimum_tilt_max": o["tilt_max"], "optimum_trace_f": o["trace_f"],
            "optimum_trace_alpha": o["trace_alpha"], "optimum_trace_omega": o["trace_omega"],
            "optimum_omega_index_min": o["omega_index_min"], "optimum_omega_index_max": o["omega_index_max"],
            "family_crb_worst": f["crb_worst"], "family_gdop_excess": f["gdop_excess"],
            "family_tilt_max": f["tilt_max"],
            "gain_over_family": (f["crb_worst"] - o["crb_worst"]) / f["crb_worst"],
            "gdop_card_crb_worst": r["gdop_card"]["crb_worst"], "triads_crb_worst": r["triads"]["crb_worst"],
            "paper_crb_worst": r["paper"]["crb_worst"], "paper_crb_f_alpha_worst": r["paper"]["crb_f_alpha_worst"],
        })
    return out
