"""Designing for the worst case over omega directions: the crb: section, the exchange loop, blindness.

The done-when of issue 17 item 4: optimising crb_worst (omega0 = 1 rad/s, 8 starts) on N = 12 single free axes
on the sphere a = 35 mm, sigma = 0.01 m/s^2, returns a layout whose worst case, checked over at least 2000
independent directions, equals the reported value (slow; a smaller version runs by default).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from layout_opt.config.layout_file import load_layout
from layout_opt.config.problem import load_problem, problem_from_mapping
from layout_opt.crb.blind import blind_check, singular_ratio
from layout_opt.crb.bound import crb
from layout_opt.crb.worst import CRBTermSpec, direction_values, true_worst_case
from layout_opt.errors import InputError
from layout_opt.optimize import optimize
from layout_opt.optimize.worst_case import check_terms, design_worst_case, refine_worst_case

ROOT = Path(__file__).resolve().parent.parent
LAYOUTS = ROOT / "problems" / "layouts"
CARD = ROOT / "results" / "sweep" / "design-card" / "layouts"
LBFGS = {"hessian": "limited-memory"}


def _problem(**crb_keys):
    base = {"name": "crb-t", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6",
            "objective": "crb_worst", "crb": {"omega": 1.0, "sigma": 0.01, **crb_keys}}
    return problem_from_mapping(base, file="<t>")[0]


def _independent_check(layout, value: float, spec: CRBTermSpec, term: str = "crb_worst", m: int = 5000):
    """Random directions (not the search grid, not the solver's set): none above the value, the best close to it."""
    rng = np.random.default_rng(2024)
    d = rng.standard_normal((m, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    vals = direction_values(layout.positions, layout.axes, d, size=layout.size, term=term, spec=spec)
    return float(vals.max())


def test_exchange_loop_reports_the_true_worst_case_small():
    """Fast version of the done-when: 1 start, a 12-direction set the exchange loop must enlarge."""
    prob = _problem(directions=12, check_directions=1024)
    res = design_worst_case(prob, options=LBFGS, starts=1, seed=0, tol=1e-3)
    assert res.converged, res.message
    assert res.problem.crb_spec.extra_directions  # the true worst direction was missing from the set: added
    assert len(res.rounds) >= 2
    (c,) = res.checks
    assert c.smoothed <= c.set_max * (1 + 1e-12) and c.set_max <= c.true * (1 + 1e-12)  # mean smoothing
    assert (c.true - c.smoothed) / c.true <= 1e-3
    # the reported value is the true worst case of the returned layout, by an independent dense check
    assert res.objective == pytest.approx(c.true, rel=1e-12)
    fine = true_worst_case(res.layout, spec=res.problem.crb_spec, n_grid=4096).value
    assert res.objective == pytest.approx(fine, rel=1e-9)
    best = _independent_check(res.layout, res.objective, res.problem.crb_spec)
    assert best <= res.objective * (1 + 1e-9)
    assert best >= res.objective * (1 - 2e-3)
    # the multi-start alone (16 directions) reported a layout whose true worst case is higher
    assert res.initial.best.objective > res.objective


def test_exchange_loop_that_cannot_finish_says_so():
    prob = _problem(directions=4, check_directions=512)
    res = optimize(prob, options=LBFGS, starts=1, seed=0)
    out = refine_worst_case(prob, res, options=LBFGS, tol=1e-3, max_rounds=0)
    assert not out.converged and "not converged within 0" in out.message
    (c,) = out.checks
    assert c.true > 1.5 * c.set_max  # four directions miss the peak by far
    assert out.objective == pytest.approx(c.true, rel=1e-12)  # what is reported is still the true worst case
    with pytest.raises(ValueError, match="no CRB worst-case term"):
        refine_worst_case(problem_from_mapping({"name": "g", "n": 12, "size": 0.035, "units": "single",
                                                "axes": "free"}, file="<t>")[0], res)


@pytest.mark.slow
def test_done_when_crb_worst_optimum_equals_its_checked_worst_case():
    """Issue 17: omega0 = 1 rad/s, 8 starts, N = 12 single free axes on a = 35 mm, sigma = 0.01 m/s^2."""
    prob = _problem()
    res = design_worst_case(prob, options=LBFGS, starts=8, seed=0, tol=1e-3)
    assert res.converged, res.message
    best = _independent_check(res.layout, res.objective, res.problem.crb_spec, m=20000)
    assert best <= res.objective * (1 + 1e-9)
    assert best >= res.objective * (1 - 1e-3)
    assert res.objective < 0.1608  # below the isotropic triad array (tetra-triads-12: 0.16079)


def test_problem_file_with_a_crb_section(tmp_path):
    text = {"name": "crb-file", "n": 12, "size": 0.035, "units": "single", "axes": "free", "model": "6",
            "objective": {"weighted": {"crb_worst": 1.0, "gdop": 0.01}},
            "constraints": [{"index": "crb_f_alpha_worst", "max": 2.0}],
            "crb": {"omega": 2.0, "sigma": 0.02, "weights": {"f": 1, "alpha": 0.5, "omega": 2}, "directions": 32},
            "solver": {"options": {"hessian": "limited-memory"}}}
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(text))
    prob, solver = load_problem(path)
    spec = prob.crb_spec
    assert (spec.omega, spec.sigma, spec.weights, spec.n_directions, spec.smoothing) == (2.0, 0.02, (1.0, 0.5, 2.0),
                                                                                          32, "mean")
    assert prob.to_dict()["crb"]["weights"] == {"f": 1.0, "alpha": 0.5, "omega": 2.0}
    assert ("crb", prob.crb) in prob.extras
    lay = load_layout(LAYOUTS / "tetra-triads-12.yaml")
    vals = prob.term_values(lay)
    assert set(vals) == {"crb_worst", "crb_f_alpha_worst"}
    assert vals["crb_f_alpha_worst"] == pytest.approx(1.875, rel=1e-5)  # 22.5 / N for isotropic triads
    # the compiled objective is sum w T with T_crb = S^2 <= V^2
    from layout_opt.crb.worst import worst_case_expression
    s, _, _ = worst_case_expression(lay.positions, lay.axes, size=lay.size, term="crb_worst", spec=spec)
    assert s <= vals["crb_worst"] * (1 + 1e-12)
    # pareto's term expressions see the section too
    from layout_opt.pareto import term_values
    assert term_values(prob, lay)["crb_worst"] == pytest.approx(vals["crb_worst"], rel=1e-12)


@pytest.mark.parametrize(("crb", "message"), [
    ({"omega": -1}, "p.yaml: crb.omega: expected a positive finite number (omega0 [rad/s]), got -1"),
    ({"weights": {"f": 0, "alpha": 0, "omega": 0}}, "p.yaml: crb.weights: at least one weight must be positive"),
    ({"weights": {"beta": 1}}, "p.yaml: crb.weights.beta: unknown key (allowed: f, alpha, omega)"),
    ({"sigma": [0.01, 0.02]}, "p.yaml: crb.sigma: sigma lists 2 noise levels; the problem has n = 12 sensing axes "
                              "(give one number or one per axis)"),
    ({"sigma": [0.01, -0.02]}, "p.yaml: crb.sigma: entry 1: expected a positive finite number (noise level "
                               "[m/s^2]), got -0.02"),
    ({"extra_directions": [[0, 0, 0]]},
     "p.yaml: crb.extra_directions[0]: expected a non-zero direction, got [0, 0, 0]"),
    ({"directions": 0}, "p.yaml: crb.directions: input should be greater than or equal to 1, got 0"),
    ({"smoothing": "max"}, "p.yaml: crb.smoothing: expected one of 'mean' or 'lse', got 'max'"),
    ({"omega0": 1}, "p.yaml: crb.omega0: unknown key (allowed: omega, sigma, weights, directions, beta, smoothing, "
                    "extra_directions, check_directions, exchange_tol, exchange_rounds)"),
    ({"exchange_tol": 0}, "p.yaml: crb.exchange_tol: expected a positive finite number (relative tolerance of the "
                          "exchange loop), got 0"),
    ({"exchange_rounds": -1}, "p.yaml: crb.exchange_rounds: input should be greater than or equal to 0, got -1"),
])
def test_crb_section_errors_are_one_line_with_the_key_path(crb, message):
    base = {"name": "t", "n": 12, "size": 0.035, "units": "single", "axes": "free", "objective": "crb_worst",
            "crb": crb}
    with pytest.raises(InputError) as exc:
        problem_from_mapping(base, file="p.yaml")
    assert str(exc.value) == message


def test_crb_terms_need_the_section_and_a_model_with_body_rate_readings():
    base = {"name": "t", "n": 12, "size": 0.035, "units": "single", "axes": "free", "objective": "crb_f_alpha_worst"}
    with pytest.raises(InputError, match=r"objective: the crb_f_alpha_worst term needs a 'crb:' section"):
        problem_from_mapping(base, file="p.yaml")
    with pytest.raises(InputError, match="model: crb_worst is defined for model 6, 11, 12 only, not model 9"):
        problem_from_mapping({**base, "objective": "crb_worst", "units": "dual", "axes": "tangent", "model": "9",
                              "crb": {}}, file="p.yaml")
    prob = problem_from_mapping({**base, "crb": {}}, file="p.yaml")[0]
    assert prob.bound() == pytest.approx(1.5)  # 9/N + 9/N: the paper's decoupled layout attains it
    assert true_worst_case(load_layout(LAYOUTS / "paper-spherical-12.yaml"), term="crb_f_alpha_worst",
                           spec=prob.crb_spec, n_grid=256).value == pytest.approx(1.5, rel=1e-9)


def test_check_terms_at_a_blind_layout():
    prob = _problem(directions=8)
    (c,) = check_terms(prob, load_layout(LAYOUTS / "paper-spherical-12.yaml"))
    assert math.isinf(c.true) and math.isinf(c.gap)


# -- blindness --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [9, 10])
def test_at_most_ten_axes_are_always_blind_and_the_paper_is_blind_on_its_coordinate_planes(n):
    """N = 9: Phi(d) is square and det Phi(-d) = -det Phi(d), so it vanishes somewhere. N = 10: the omega columns
    projected off span J give a symmetric bilinear map R^3 x R^3 -> R^4, which always has a zero (else RP^2
    would embed in R^3; results/crb/README.md)."""
    rng = np.random.default_rng(7 + n)
    from layout_opt.model import Layout

    for _ in range(2):
        x, u = rng.standard_normal((n, 3)), rng.standard_normal((n, 3))
        lay = Layout(name=f"r{n}", size=0.035, positions=0.035 * x / np.linalg.norm(x, axis=1)[:, None], axes=u)
        b = blind_check(lay, n_grid=512)
        assert b.blind and b.exact and b.min_ratio < 1e-11
        assert crb(lay, 1.3 * b.direction).rank == 8  # the independent pseudo-inverse analysis agrees
    # eleven axes: generically not blind (and the check can say so)
    x, u = rng.standard_normal((11, 3)), rng.standard_normal((11, 3))
    b = blind_check(Layout(name="r11", size=0.035, positions=0.035 * x / np.linalg.norm(x, axis=1)[:, None], axes=u),
                    n_grid=512)
    assert not b.blind and not b.exact and b.min_ratio > 1e-6
    paper_layout = load_layout(LAYOUTS / "paper-spherical-12.yaml")
    paper = blind_check(paper_layout, n_grid=256)
    assert paper.blind and paper.min_ratio < 1e-12
    found = np.array(paper.blind_directions)
    assert {(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)} <= {tuple(np.abs(np.round(d, 9))) for d in found}
    # only the rate cross products enter its readings: with omega_x = 0 the readings depend on omega_y omega_z
    # alone, so it is blind on the three coordinate great circles (every blind direction found lies on one)
    assert np.all(np.min(np.abs(found), axis=1) < 1e-6)
    res = crb(paper_layout, (0.0, 0.6, 0.8))
    assert res.rank == 8 and res.unidentifiable_directions()[0].keys() == {"omega_y", "omega_z"}
    assert crb(paper_layout, (0.5, 0.5, 0.7)).rank == 9


def test_triads_and_a_gdop_optimal_twelve_are_not_blind():
    for path in (LAYOUTS / "tetra-triads-12.yaml", CARD / "design-card-sphere-free-n12.yaml"):
        b = blind_check(load_layout(path), n_grid=512)
        assert not b.blind and b.min_ratio > 1e-2 and not b.blind_directions
    # and the check can fail: the ratio vanishes where crb() reports rank 8
    lay = load_layout(CARD / "design-card-sphere-free-n10.yaml")
    b = blind_check(lay, n_grid=512)
    assert b.blind and b.exact
    assert crb(lay, b.direction).rank == 8
    assert singular_ratio(lay.positions, lay.axes, b.direction[None, :], size=lay.size)[0] < 1e-11
    # nearly blind is told apart from exactly blind: a positive minimum ~4e-8 near a body diagonal
    near = blind_check(load_layout(CARD / "design-card-cube-n11.yaml"), n_grid=512)
    assert near.blind and not near.exact and 1e-9 < near.min_ratio < 1e-6


# -- the closed-form lower bound of crb_worst ------------------------------------------------------------
@pytest.mark.parametrize("omega0", [0.7, 5.0])
def test_crb_worst_lower_bound_holds_and_its_minimiser_is_the_grid_minimum(omega0):
    from layout_opt.crb.worst import crb_worst_lower_bound
    from layout_opt.model import Layout

    rng = np.random.default_rng(int(omega0 * 10))
    weights = (1.0, 0.5, 2.0)
    for n in (11, 14):
        sigma = tuple(0.01 * rng.uniform(0.5, 2.0, n))
        spec = CRBTermSpec(omega=omega0, sigma=sigma, weights=weights)
        bound, x = crb_worst_lower_bound(n, size=0.035, spec=spec, rho=1.0)
        for _ in range(2):
            p = rng.standard_normal((n, 3))
            p *= (0.035 * rng.uniform(0.6, 1.0, n) / np.linalg.norm(p, axis=1))[:, None]  # |r| <= a
            lay = Layout(name="r", size=0.035, positions=p, axes=rng.standard_normal((n, 3)))
            assert true_worst_case(lay, spec=spec, n_grid=256).value >= bound
    # x* minimises the bound's function of x = mean (u.r)^2 / a^2 (a grid over [0, 1) agrees)
    spec = CRBTermSpec(omega=omega0, weights=weights)
    bound, x = crb_worst_lower_bound(12, size=0.035, spec=spec)
    xs = np.linspace(0.0, 0.999, 20001)
    s2, a2 = 1e-4, 0.035**2
    f = 9 * s2 / 12 + 0.5 * s2 / a2 * 9 / (12 * (1 - xs)) + 2.0 * s2 / (a2 * omega0**2) * 27 / (12 * (2 + 6 * xs))
    assert bound == pytest.approx(f.min(), rel=1e-7)
    assert x == pytest.approx(xs[np.argmin(f)], abs=1e-3)
    assert (x > 0) == (omega0 < 3 / math.sqrt(2) * math.sqrt(2.0 / 0.5))  # tilt rewarded below the threshold
