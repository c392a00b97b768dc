"""Contract tests over the term registry: every term under every model it is defined for.

A new entry of ``layout_opt.terms.TERMS`` gets these for free: its symbolic square equals its numpy
value squared (or brackets it, for a smoothed maximum), its exact gradient matches central differences,
its closed-form bound holds on random layouts, and its value agrees with an independent oracle.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from helpers import (
    BOUND_SLACK,
    SYMBOLIC_RTOL,
    assert_gradient_matches,
    fd_gradient,
    random_ball_layout,
)

from layout_opt.config.sensitivity import sensitivity_from_mapping
from layout_opt.crb.worst import CRBTermSpec, direction_values
from layout_opt.model import MODELS, Layout, evaluate_model
from layout_opt.terms import TERMS, TermContext, available, term_values

N = 14  # redundant under every model (12 unknowns at most)
SIZE = 0.035
CASES = [pytest.param(name, model, id=f"{name}-m{model}") for name, t in TERMS.items() for model in t.models]


# the crb: section of the contract tests: few directions and a coarse check grid keep them fast; unequal
# weights and per-sensor noise exercise every input of the terms
CRB = CRBTermSpec(omega=1.5, sigma=tuple(0.01 * (1 + 0.5 * (k % 3)) for k in range(N)), weights=(1.0, 0.5, 2.0),
                  n_directions=8, beta=30.0, smoothing="mean", check_directions=256)


def _context(name: str, model: str, n: int = N) -> TermContext:
    setup = None
    if TERMS[name].needs_sensitivity:
        setup = sensitivity_from_mapping({"model": model, "gravity": True,
                                          "excitation": [{"specific_force": [0.3, -0.2, 0.1],
                                                          "angular_acceleration": [4.0, 2.0, -3.0],
                                                          "angular_velocity": [1.0, 0.5, -0.7]}]}).to_setup()
    return TermContext(model=model, size=SIZE, n=n, units="single", sensitivity=setup,
                       crb=CRB if TERMS[name].needs_crb else None)


def _function(name: str, ctx: TermContext) -> ca.Function:
    """T as a Function of z = (vec X, vec U) (X = r / a), axes normalised by the caller's layout."""
    z = ca.SX.sym("z", 6 * ctx.n)
    x = ca.reshape(z[: 3 * ctx.n], ctx.n, 3)
    u = ca.reshape(z[3 * ctx.n:], ctx.n, 3)
    return ca.Function("t", [z], [TERMS[name].symbolic(x, u, ctx)])


def _z(layout: Layout) -> np.ndarray:
    return np.concatenate([(layout.positions / layout.size).ravel(order="F"), layout.axes.ravel(order="F")])


@pytest.mark.parametrize(("name", "model"), CASES)
def test_symbolic_value_equals_numpy_value(name, model):
    rng = np.random.default_rng(11)
    ctx = _context(name, model)
    f = _function(name, ctx)
    for _ in range(2):
        lay = random_ball_layout(rng, N, SIZE)
        sym = float(f(_z(lay)))
        val = TERMS[name].value(lay, ctx)
        if name == "worst_failure_gdop":  # log-sum-exp surrogate of max_i GDOP_(-i)^2 with beta = 20
            assert val**2 <= sym * (1 + SYMBOLIC_RTOL) and sym <= val**2 + math.log(N) / 20.0 + 1e-12
        elif TERMS[name].needs_crb:  # T = S^2, S the power mean over the set: M^(-1/beta) max_set <= S <= max_set
            per = direction_values(lay.positions, lay.axes, CRB.directions(), size=SIZE, term=name, spec=CRB)
            m = len(per)
            assert per.max() <= val * (1 + 1e-12)  # the true worst case is at least the sampled one
            assert (m ** (-1 / CRB.beta) * per.max()) ** 2 * (1 - SYMBOLIC_RTOL) <= sym
            assert sym <= per.max() ** 2 * (1 + SYMBOLIC_RTOL)
        else:
            assert sym == pytest.approx(val**2, rel=SYMBOLIC_RTOL)


@pytest.mark.parametrize(("name", "model"), CASES)
def test_gradient_matches_finite_differences(name, model):
    rng = np.random.default_rng(5)
    ctx = _context(name, model)
    f = _function(name, ctx)
    z = ca.SX.sym("z", 6 * N)
    grad = ca.Function("g", [z], [ca.gradient(f(z), z)])
    lay = random_ball_layout(rng, N, SIZE)
    z0 = _z(lay)
    exact = np.asarray(grad(z0), dtype=float).ravel()
    fd = fd_gradient(lambda v: float(f(v)), z0)
    assert_gradient_matches(exact, fd, what=f"{name} under model {model}")


@pytest.mark.parametrize(("name", "model"), [c for c in CASES if TERMS[c.values[0]].bound is not None])
def test_closed_form_bound_holds_on_random_layouts(name, model):
    rng = np.random.default_rng(2)
    ctx = _context(name, model)
    for _ in range(5):
        lay = random_ball_layout(rng, N, SIZE, radius_ratio=rng.uniform(0.5, 1.0))
        rho = lay.bounding_radius / SIZE
        b = TERMS[name].bound(N, rho, "single")
        assert TERMS[name].value(lay, ctx) >= b * (1 - BOUND_SLACK)


def _remove(lay: Layout, i: int) -> Layout:
    keep = [k for k in range(lay.n) if k != i]
    return lay.replace(positions=lay.positions[keep], axes=lay.axes[keep], names=tuple(lay.names[k] for k in keep))


@pytest.mark.parametrize("model", list(MODELS))
def test_worst_failure_value_is_the_max_over_removed_sensors(model):
    """Independent oracle: remove each sensor, re-evaluate, take the max (a mean would fail this)."""
    rng = np.random.default_rng(3)
    lay = random_ball_layout(rng, N, SIZE)
    ctx = _context("worst_failure_gdop", model)
    per = [evaluate_model(_remove(lay, i), model).indices.gdop for i in range(N)]
    assert TERMS["worst_failure_gdop"].value(lay, ctx) == pytest.approx(max(per), rel=1e-9)
    assert max(per) > np.mean(per) * (1 + 1e-6)  # the oracle can tell a max from a mean here


def test_availability_follows_the_declared_models_and_needs():
    assert "rate_gdop" in available(TermContext(model="12", size=SIZE, n=N))
    assert "rate_gdop" not in available(TermContext(model="6", size=SIZE, n=N))
    assert "worst_failure_gdop" not in available(TermContext(model="12", size=SIZE, n=12))
    assert "sensitivity" not in available(TermContext(model="6", size=SIZE, n=N))
    assert "crb_worst" not in available(TermContext(model="6", size=SIZE, n=N))  # no crb: section
    assert {"crb_worst", "crb_f_alpha_worst"} <= set(available(TermContext(model="6", size=SIZE, n=N, crb=CRB)))
    assert "crb_worst" not in available(TermContext(model="9", size=SIZE, n=N, crb=CRB))
    lay = random_ball_layout(np.random.default_rng(0), 7, SIZE)
    vals = term_values(lay, TermContext(model="6", size=SIZE, n=7))
    assert set(vals) == {"p_gdop", "w_gdop", "gdop", "worst_failure_gdop"}


def test_problem_vocabulary_is_the_registry():
    from layout_opt.config.problem import problem_from_mapping
    from layout_opt.errors import InputError
    from layout_opt.pareto import TERMS as PARETO_TERMS
    from layout_opt.symbolic import TERM_NAMES

    assert tuple(PARETO_TERMS) == tuple(TERMS) == TERM_NAMES
    for name in TERMS:
        base = {"name": "t", "n": 14, "size": SIZE, "units": "single", "axes": "free", "mount": "sphere",
                "model": TERMS[name].models[0], "objective": name}
        if TERMS[name].needs_sensitivity:
            base["sensitivity"] = {"model": "6"}
        if TERMS[name].needs_crb:
            base["crb"] = {"directions": 8}
        prob, _ = problem_from_mapping(base, file="<t>")
        assert prob.objective == ((name, 1.0),)
    with pytest.raises(InputError, match="rate_gdop is defined for model 12 only"):
        problem_from_mapping({"name": "t", "n": 14, "size": SIZE, "units": "single", "axes": "free",
                              "model": "6", "objective": "rate_gdop"}, file="<t>")


def test_model9_allows_every_term_it_defines():
    """The paper's own decoder can be designed for its own error analysis (terms under model 9)."""
    from layout_opt.config.problem import problem_from_mapping

    for name in ("sensitivity", "worst_failure_gdop"):
        m = {"name": "t", "n": 12, "size": SIZE, "units": "dual", "axes": "tangent", "model": "9",
             "objective": name}
        if name == "sensitivity":
            m["sensitivity"] = {"model": "9"}
        prob, _ = problem_from_mapping(m, file="<t>")
        assert prob.subproblems()  # the face-pattern pieces exist and carry a valid floor
        assert all(math.isfinite(p.floor) or p.floor == -math.inf for p in prob.subproblems())

