"""Shared test helpers: finite differences, the tolerance policy, reference problems with known optima.

Reference problems are factories carrying their known optimum and where it comes from (the habit of
cvxpy's solver_test_helpers): a test asks a problem for its answer instead of re-typing a number.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

# -- tolerance policy ----------------------------------------------------------------------------------
#: symbolic (CasADi) against numpy evaluation of the same quantity: round-off only
SYMBOLIC_RTOL = 1e-8
#: an exact gradient against central differences with step FD_STEP (truncation O(h^2), round-off O(eps/h))
FD_STEP = 1e-6
FD_RTOL = 1e-5
FD_ATOL = 1e-7
#: a closed-form bound may be met with equality up to round-off
BOUND_SLACK = 1e-9


def fd_gradient(f: Callable[[np.ndarray], float], x: np.ndarray, h: float = FD_STEP) -> np.ndarray:
    """Central differences (f(x + h e_i) - f(x - h e_i)) / 2h, shape of x."""
    x = np.asarray(x, dtype=float)
    g = np.zeros_like(x)
    for i in range(x.size):
        e = np.zeros_like(x)
        e.flat[i] = h
        g.flat[i] = (f(x + e) - f(x - e)) / (2 * h)
    return g


def assert_gradient_matches(grad: np.ndarray, fd: np.ndarray, *, rtol: float = FD_RTOL, atol: float = FD_ATOL,
                            what: str = "gradient") -> None:
    """Exact gradient = central differences, relative to the gradient's own size."""
    grad, fd = np.asarray(grad, dtype=float), np.asarray(fd, dtype=float)
    scale = max(1.0, float(np.max(np.abs(fd))))
    err = float(np.max(np.abs(grad - fd)))
    assert err <= rtol * scale + atol, f"{what}: max |exact - FD| = {err:.3g} (scale {scale:.3g})"


def random_unit_rows(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def random_ball_layout(rng: np.random.Generator, n: int, size: float = 0.035, *, radius_ratio: float = 1.0):
    """N single axes, positions uniform-ish in the ball |r| <= radius_ratio a, free axes."""
    from layout_opt.model import Layout

    d = random_unit_rows(rng, n)
    rad = radius_ratio * size * rng.uniform(0.3, 1.0, n) ** (1 / 3)
    return Layout(name="random", size=size, positions=d * rad[:, None], axes=random_unit_rows(rng, n))


# -- reference problems ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class ReferenceProblem:
    """A problem mapping (problem-file form) with its known optimal value and the source of that value."""

    name: str
    mapping: dict
    optimum: float
    source: str

    def problem(self):
        from layout_opt.config.problem import problem_from_mapping

        return problem_from_mapping(dict(self.mapping), file=f"<{self.name}>")[0]


def paper_problem_model6() -> ReferenceProblem:
    """The seed paper's problem, 12 dual tangent units... as 12 single axes: GDOP sqrt(18/12) = sqrt(1.5)."""
    return ReferenceProblem(
        name="paper-model6",
        mapping={"name": "ref-paper-model6", "n": 12, "size": 0.035, "units": "dual", "axes": "tangent",
                 "model": "6", "objective": "gdop"},
        optimum=math.sqrt(1.5),
        source="trace bound GDOP >= sqrt(18/N) (docs/math.md, Bounds), attained by the paper's Table I layout "
               "(A = D = 4 I, B = 0); results/paper-sphere-dual-12-model6",
    )


def single_tangent_6() -> ReferenceProblem:
    """Six single tangent axes on the sphere: GDOP sqrt(18/6) = sqrt(3) (an orthonormal-frame layout attains it)."""
    return ReferenceProblem(
        name="single-tangent-6",
        mapping={"name": "ref-single-6", "n": 6, "size": 0.035, "units": "single", "axes": "tangent",
                 "model": "6", "objective": "gdop"},
        optimum=math.sqrt(3.0),
        source="trace bound GDOP >= sqrt(18/N) with N = 6 (docs/math.md); problems/verify/single-tangent-6.yaml",
    )


REFERENCE_PROBLEMS = (paper_problem_model6, single_tangent_6)
