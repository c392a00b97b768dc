"""Pareto fronts of two design objectives: epsilon-constraint tracing, weighted-sum seeding, filtering.

Pure computation (no files); :mod:`layout_opt.cli.pareto` writes the results and figures.

Terms. Every objective is a named *term* T(theta) >= 0 whose square root is the reported value
(the convention of :mod:`layout_opt.symbolic`: squared indices are smooth traces):

* ``p_gdop``, ``w_gdop``, ``gdop``: the problem model's effective indices (symbolic.index_traces);
* ``sensitivity``: sqrt(w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2) [m/s^2], first-order installation error
  (symbolic.extra_term_traces, the problem's ``sensitivity:`` section);
* ``worst_failure_gdop``: the smooth (log-sum-exp) worst effective GDOP after one sensor failure
  (optimised; the reported value is the exact max, redundancy.single_failure_gdop);
* ``rate_gdop`` (model 12 only, defined here): sqrt(tr [(H^T H)^-1]_qq) over the six angular-rate
  product unknowns (scaled by a like the alpha columns: the unknown is a m(w)), i.e. the noise
  amplification of the rate-product estimates; its partner ``gdop`` is model 12's (f, alpha) GDOP.
  It is the trade-off between sensing along the lever arm (u.r != 0 feeds the squared-rate columns)
  and across it (r x u feeds alpha).

Epsilon constraint. With objectives (f1, f2): the anchors minimise f1 and f2 alone (multi-start), each
then polished lexicographically (minimise the other subject to the first within ``lex_tol`` relative of
its optimum, widened to 1e-4 and 1e-2 if that thin set is not reached: the GDOP optimum of the paper's
mount is a continuum with different sensitivities, and only its best member is non-dominated). Between
them, ``points - 2`` bounds eps_k evenly spaced (or log-spaced) in f2 from the f1-anchor's f2 down to
the f2-anchor's; each point minimises f1 subject to f2 <= eps_k (T2 <= eps_k^2), started from its
neighbour's solution (warm start) and from ``starts`` random points on the manifold (multi-start, the
front is non-convex), keeping the best feasible end point. A weighted-sum pass (``weighted`` > 0 weights
on the normalised squared terms) adds points and warm starts. Finally only the non-dominated points are
kept (:func:`non_dominated`).

Solvers. The weights and the epsilon bounds are parameters p of one compiled problem per front
(:func:`layout_opt.symbolic.compile_problem` with ``weights=`` and ``bounds=``: rows c = T - p <= 0,
given to IPOPT as T <= p; a bound +inf drops its row), so a front compiles once; every point is
solved through the solver registry (``get_solver(name).solve(..., params=p)``,
:mod:`layout_opt.optimize.solvers`), with IPOPT by default
and any registered solver that supports constraints (NLopt's SLSQP, MMA, ...) as the problem file's
``solver:`` choice. With IPOPT the fronts turn off its bound relaxation (``bound_relax_factor 0``,
``constr_viol_tol 1e-12``: an epsilon bound must hold as given) unless the file sets them. A point is
kept when it satisfies the registry's feasibility rule (each row within 1e-7 of its own scale: an
epsilon bound relative to eps^2).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .model import Layout, evaluate_model
from .problem import DesignProblem
from .symbolic import INDEX_NAMES, index_traces
from .terms import TERMS as TERM_REGISTRY
from .terms import TermContext
from .terms import term_values as registry_values

__all__ = ["TERMS", "FrontSpec", "ParetoPoint", "ParetoResult", "non_dominated", "trace_front", "sweep_front",
           "term_values", "term_expressions", "angular_error"]

TERMS: dict[str, str] = {k: t.label for k, t in TERM_REGISTRY.items()}  # labels of layout_opt.terms
SWEEPS: dict[str, str] = {"n": "number of accelerometers N", "size": "sphere radius a [m]"}
SWEEP_ONLY: dict[str, str] = {"angular_error": "angular-acceleration error RMS [rad/s^2] (size sweep only)"}

# IPOPT options of the epsilon-constraint solves unless the problem file sets them
_FRONT_IPOPT = {"bound_relax_factor": 0.0, "constr_viol_tol": 1e-12}


@dataclass(frozen=True)
class FrontSpec:
    """What to trace (the ``pareto:`` section of a problem YAML).

    Parameters
    ----------
    objectives : (str, str) or (str, str, str)
        Terms (``TERMS``) to minimise, or one term and a sweep variable (``n`` or ``size``) whose
        ``values`` are swept (each point then minimises the term at that value). With three terms the
        first is minimised over a grid of bounds on the other two.
    points : int
        Points of the epsilon sweep including the two anchors (three objectives: about ``points``
        grid cells, ceil(sqrt(points)) bounds per constrained objective).
    starts : int
        Random starts per point (besides the warm start).
    weighted : int
        Weighted-sum seeding points (0: none).
    seed : int
    values : tuple of float
        Sweep values for ``n`` / ``size``.
    noise_sigma : float
        Accelerometer noise sigma [m/s^2] of the ``size`` sweep's angular error (see :func:`sweep_front`).
    lex_tol : float
        Relative slack of the lexicographic anchor polish.
    spacing : {"linear", "log"}
        Spacing of the epsilon bounds in f2 (log for fronts spanning decades).
    refine : int
        Extra epsilon points, each bisecting (in f2) the neighbouring pair of front points with the
        largest relative jump in f1 (where a steep front is under-resolved).
    """

    objectives: tuple[str, str]
    points: int = 15
    starts: int = 2
    weighted: int = 0
    seed: int = 0
    values: tuple[float, ...] = ()
    noise_sigma: float = 0.0
    lex_tol: float = 1e-6
    spacing: str = "linear"
    refine: int = 0

    def __post_init__(self) -> None:
        obj = tuple(str(o) for o in self.objectives)
        object.__setattr__(self, "objectives", obj)
        if len(obj) not in (2, 3) or len(set(obj)) != len(obj):
            raise ValueError(f"expected two (or three) different objectives, got {list(obj)}")
        sweeps = [o for o in obj if o in SWEEPS]
        for o in obj:
            if o in SWEEP_ONLY and "size" not in obj:
                raise ValueError(f"{o} is the objective of a size sweep: use objectives [{o}, size]")
            if o not in TERMS and o not in SWEEPS and o not in SWEEP_ONLY:
                raise ValueError(f"unknown objective {o!r}; expected terms {', '.join(TERMS)} or a sweep over "
                                 f"{', '.join(SWEEPS)}")
        if len(sweeps) > 1:
            raise ValueError("at most one sweep variable (n or size)")
        if len(obj) == 3 and (sweeps or any(o in SWEEP_ONLY for o in obj)):
            raise ValueError("three objectives must all be terms (no n / size sweep)")
        if sweeps and not self.values:
            raise ValueError(f"a sweep over {sweeps[0]} needs values")
        if "size" in obj and "angular_error" not in obj:
            raise ValueError("a size sweep traces angular_error: use objectives [angular_error, size]")
        if self.spacing not in ("linear", "log"):
            raise ValueError(f"spacing must be linear or log, got {self.spacing!r}")
        if not sweeps and self.points < 2:
            raise ValueError(f"points must be >= 2, got {self.points}")
        if self.starts < 0 or self.weighted < 0:
            raise ValueError("starts and weighted must be >= 0")
        object.__setattr__(self, "values", tuple(float(v) for v in self.values))

    @property
    def sweep(self) -> str | None:
        return next((o for o in self.objectives if o in SWEEPS), None)


@dataclass(frozen=True)
class ParetoPoint:
    """One solved point: objective values (reported units), every index, how it was found."""

    values: dict[str, float]
    indices: dict[str, float]
    method: str  # anchor / anchor-polish / epsilon / weighted / sweep
    bound: float | None  # the epsilon bound (reported units) or the sweep value
    status: str
    message: str
    layout: Layout
    theta: tuple[float, ...] = ()
    time_s: float = 0.0


@dataclass(frozen=True)
class ParetoResult:
    """A front: non-dominated ``points`` sorted by the first objective, and everything computed."""

    problem: DesignProblem
    spec: FrontSpec
    points: tuple[ParetoPoint, ...]
    computed: tuple[ParetoPoint, ...]
    time_s: float
    notes: tuple[str, ...] = field(default=())


def non_dominated(values: np.ndarray, *, rtol: float = 1e-9) -> np.ndarray:
    """Indices of the non-dominated rows of ``values`` (k, m) under minimisation, sorted by column 0.

    Row i is dominated if some row j is <= in every column and < in one (with relative slack
    ``rtol``); of rows equal within rtol only the first is kept. Non-finite rows are dropped.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 2:
        raise ValueError(f"values must be (k, m), got shape {v.shape}")
    ok = np.all(np.isfinite(v), axis=1)
    idx = [i for i in range(v.shape[0]) if ok[i]]
    keep = []
    for i in idx:
        slack = rtol * np.maximum(1.0, np.abs(v[i]))
        dominated = False
        for j in idx:
            if j == i:
                continue
            le = np.all(v[j] <= v[i] + slack)
            lt = np.any(v[j] < v[i] - slack)
            if le and (lt or j < i):
                dominated = True
                break
        if not dominated:
            keep.append(i)
    return np.array(sorted(keep, key=lambda i: tuple(v[i])), dtype=int)


# -- terms ------------------------------------------------------------------------------------------
def term_expressions(problem: DesignProblem, x, u, names, setup=None) -> dict[str, Any]:
    """SX expressions T (squared terms) of ``names`` at X = r / a, U (N x 3 SX), by their registry entries
    (the three indices from one Schur complement, :func:`layout_opt.symbolic.index_traces`)."""
    ctx = TermContext(model=problem.compiled_model, size=problem.size, n=problem.n, units=problem.units,
                      sensitivity=setup, crb=problem.crb_spec)
    out: dict[str, Any] = {}
    if any(k in INDEX_NAMES for k in names):
        tr = index_traces(x, u, ctx.model)
        out.update({k: tr[k] for k in names if k in INDEX_NAMES})
    for k in names:
        if k not in INDEX_NAMES:
            why = TERM_REGISTRY[k].unavailable(ctx)
            if why and TERM_REGISTRY[k].needs_sensitivity:
                raise ValueError(f"{why} (pass the problem's sensitivity setup)")
            out[k] = TERM_REGISTRY[k].symbolic(x, u, ctx)
    return out


def term_values(problem: DesignProblem, layout: Layout, setup=None) -> dict[str, float]:
    """Every applicable term at ``layout`` by numpy (independent of the CasADi expressions): each
    registry entry's ``value`` (layout_opt.terms) available for the problem's model, N and ``setup``
    (the three effective indices always; ``sensitivity`` when ``setup`` is given; ``worst_failure_gdop``,
    the exact max, when N exceeds the model's unknowns; ``rate_gdop`` for model 12)."""
    ctx = TermContext(model=problem.model, size=problem.size, n=layout.n, units=problem.units, sensitivity=setup,
                      crb=problem.crb_spec)
    return registry_values(layout, ctx)


# -- one compiled scalarised problem per front --------------------------------------------------------
@dataclass(frozen=True)
class _Terms:
    """The term expressions of a front for :func:`layout_opt.symbolic.compile_problem` (hashable).

    ``term_expressions`` for the TERMS; ``angular_error`` (the size sweep's objective, needs ``sigma``):
    E|e_alpha|^2 [(rad/s^2)^2] = (sigma^2 w_gdop^2 + a^2 mse_angular) / a^2 with the fixed installation
    errors of the sensitivity setup (sensitivity_function).
    """

    problem: DesignProblem
    setup: Any = None
    sigma: float | None = None

    def __call__(self, x, u, names) -> dict[str, Any]:
        plain = [k for k in names if k != "angular_error"]
        out = term_expressions(self.problem, x, u, plain, self.setup) if plain else {}
        if "angular_error" in names:
            from .sensitivity import sensitivity_function

            if self.setup is None:
                raise ValueError("the size sweep needs the problem's sensitivity: section (installation errors)")
            a = self.problem.size
            tr = index_traces(x, u, self.problem.compiled_model)
            _, ang_a2 = sensitivity_function(self.problem.n, a, self.setup.model, self.setup)(x * a, u)
            out["angular_error"] = (float(self.sigma) ** 2 * tr["w_gdop"] + ang_a2) / a**2
        return out


class _Scalarised:
    """min sum_k w_k T_k(theta) s.t. T_c(theta) <= b_c and the problem's own constraints (T - max^2 <= 0,
    isolability, mounting), compiled once with the weights w and the bounds b as parameters and solved
    through the solver registry (any solver that supports constraints)."""

    def __init__(self, problem: DesignProblem, names: tuple[str, ...], cons: tuple[str, ...], setup,
                 options: dict, *, solver: str = "ipopt", seed: int = 0, sigma: float | None = None,
                 front_options: bool = True):
        from .optimize.solvers import check_options, get_solver
        from .symbolic import compile_problem

        self.problem = problem
        piece = _one_piece(problem)
        self.param = piece.param
        self.names = tuple(names)
        self.cons = tuple(cons)
        self.compiled = compile_problem(self.param, problem.compiled_model, (), problem.constraints, problem.extras,
                                        weights=self.names, bounds=self.cons,
                                        builder=_Terms(problem, setup, sigma))
        opts = dict(options or {})
        if solver == "auto":  # the door's rule on this compiled problem (its bound rows are constraint rows)
            from .optimize.solvers import auto_choice

            check_options("auto", opts)
            choice = auto_choice(n_constraints=self.compiled.n_cons, n_params=self.compiled.n_params, options=opts)
            solver, opts = choice.name, dict(choice.options)
        if solver == "ipopt" and front_options:
            opts = {**_FRONT_IPOPT, **opts}
        self.solver = solver
        self.info = get_solver(solver)
        self.options = check_options(solver, opts, n_constraints=self.compiled.n_cons)
        self.seed = int(seed)
        self.term_names = self.compiled.term_names

    def params(self, weights, ubg) -> np.ndarray:
        """p = (weights, bounds on the squared terms; +inf: no bound)."""
        return np.concatenate([np.asarray(weights, float), np.asarray(ubg, float)])

    def term_at(self, theta) -> dict[str, float]:
        return self.compiled.term_values(theta)

    def value(self, theta) -> float:
        """The (single) objective term at theta (the size sweep's E|e_alpha|^2)."""
        return self.compiled.term_values(theta)[self.names[0]]

    def solve(self, x0, weights, ubg) -> tuple[np.ndarray, str, str]:
        lb, ub = self.param.bounds()
        res = self.info.solve(self.compiled, x0, lb, ub, options=self.options, seed=self.seed,
                              params=self.params(weights, ubg))
        return self.param.normalise(np.asarray(res.x)), res.status, res.message

    def feasible(self, theta, ubg) -> bool:
        from .optimize.solvers import is_feasible

        weights = np.ones(len(self.names))
        return is_feasible(self.compiled, theta, self.params(weights, ubg))


def _one_piece(problem: DesignProblem):
    pieces = problem.subproblems()
    if len(pieces) != 1:
        raise ValueError(f"pareto fronts need a problem with one smooth piece; {problem.name} has {len(pieces)} "
                         "(model 9 face patterns, cube face patterns or symmetry orbit types)")
    return pieces[0]


def _best_of(sc: _Scalarised, starts: list[np.ndarray], weights, ubg) -> tuple[np.ndarray | None, str, str]:
    best, best_f, best_st = None, math.inf, ("solver_error", "no start")
    for x0 in starts:
        if not all(math.isfinite(v) for v in sc.term_at(x0).values()):
            continue  # e.g. a reference layout where this model is not identifiable
        th, status, msg = sc.solve(x0, weights, ubg)
        t = sc.term_at(th)
        f = sum(w * t[k] for w, k in zip(weights, sc.names, strict=True))
        if not (math.isfinite(f) and sc.feasible(th, ubg)):
            continue
        if f < best_f - 1e-14 * max(1.0, abs(f)):
            best, best_f, best_st = th, f, (status, msg)
    return best, best_st[0], best_st[1]


def _point(problem, sc, theta, setup, method, bound, status, msg, t0, objectives) -> ParetoPoint:
    lay = sc.param.layout(theta, name=f"{problem.name}-{method}", meta={
        "status": "optimised", "source": f"layout-opt pareto, problem {problem.name} ({method})"})
    vals = term_values(problem, lay, setup)
    return ParetoPoint(values={k: vals[k] for k in objectives}, indices=vals, method=method, bound=bound,
                       status=status, message=msg, layout=lay, theta=tuple(float(v) for v in theta),
                       time_s=time.perf_counter() - t0)


def trace_front(problem: DesignProblem, spec: FrontSpec, *, setup=None, options: dict | None = None,
                extra_starts: tuple[Layout, ...] = (), solver: str = "ipopt", progress=None) -> ParetoResult:
    """Epsilon-constraint front of two terms (module docstring). ``setup``: the sensitivity setup.

    ``extra_starts``: layouts (e.g. the reference layouts) on the problem's mount, used as additional
    starts of both anchors and of every epsilon point; those that do not fit the mount are skipped.
    ``solver``: a registered solver (:data:`layout_opt.optimize.SOLVERS`) supporting constraints (a sweep
    over ``n`` or ``size`` has none); ``options`` its options.
    ``progress(done, total, what)`` is called after each point (anchor, weighted, epsilon, refinement).

    Parameters
    ----------
    problem : DesignProblem
        The mount, N, size a [m] and constraints; its objective is replaced by the two terms of ``spec``.
    spec : FrontSpec
        The two objectives (term names of :mod:`layout_opt.terms`, each in its own unit: GDOP indices
        dimensionless, sensitivity terms [m/s^2], worst failure GDOP dimensionless), the number of
        points, starts and seed.
    setup : SensitivitySetup, optional
        Needed when an objective is a sensitivity term.
    options : dict, optional
        Options of ``solver``.
    extra_starts : tuple of Layout
        Additional starts (positions (N, 3) [m], axes (N, 3)).
    solver : str
        A registered solver supporting constraints.
    progress : callable, optional
        ``progress(done, total, what)``.

    Returns
    -------
    ParetoResult
        ``points``: the non-dominated :class:`ParetoPoint` objects sorted by the first objective, each with
        its layout, its two term values, indices, bound, solver status and the method (anchor, weighted,
        epsilon) that found it; ``computed``: every point computed.
    """
    if spec.sweep:
        return sweep_front(problem, spec, setup=setup, options=options, solver=solver, progress=progress)
    if len(spec.objectives) == 3:
        return _trace3(problem, spec, setup=setup, options=options, extra_starts=extra_starts, solver=solver,
                       progress=progress)
    tick = progress or (lambda done, total, what: None)
    total = 2 + spec.weighted + max(spec.points - 2, 0) + spec.refine
    _one_piece(problem)  # ValueError for several pieces (model 9, cube, symmetry)
    t_start = time.perf_counter()
    f1, f2 = spec.objectives
    opts = dict(options or {})
    sc_a = _Scalarised(problem, (f1, f2), (f1, f2), setup, opts, solver=solver, seed=spec.seed)  # w, b free
    rng = np.random.default_rng(spec.seed)
    big = math.inf  # no bound

    fixed = []
    for lay in extra_starts:
        try:
            fixed.append(sc_a.param.from_layout(lay))
        except ValueError:
            continue

    def randoms(k):
        return [sc_a.param.random(rng) for _ in range(k)] + fixed

    computed: list[ParetoPoint] = []
    # anchors: minimise f1 (then f2 within lex_tol of f1's optimum), and the other way round
    anchors = {}
    for main_i, a in enumerate((f1, f2)):
        t0 = time.perf_counter()
        w = (1.0, 0.0) if main_i == 0 else (0.0, 1.0)
        th, st, msg = _best_of(sc_a, randoms(max(1, spec.starts + 1)), w, (big, big))
        if th is None:
            raise RuntimeError(f"no feasible start minimising {a}")
        computed.append(_point(problem, sc_a, th, setup, f"anchor {a}", None, st, msg, t0, spec.objectives))
        ta = sc_a.term_at(th)[a]
        t0 = time.perf_counter()
        w2 = (0.0, 1.0) if main_i == 0 else (1.0, 0.0)
        th2 = None
        for slack in (spec.lex_tol, 1e-4, 1e-2):  # widen if the thin lexicographic set is not reached
            ub = (ta * (1 + slack), big) if main_i == 0 else (big, ta * (1 + slack))
            th2, st2, msg2 = _best_of(sc_a, [th], w2, ub)
            if th2 is not None:
                break
        if th2 is not None:
            th = th2
            computed.append(_point(problem, sc_a, th, setup, f"anchor {a} (lexicographic)", None, st2, msg2, t0,
                                   spec.objectives))
        anchors[a] = th
        tick(main_i + 1, total, f"anchor {a}")
    hi = math.sqrt(sc_a.term_at(anchors[f1])[f2])
    lo = math.sqrt(sc_a.term_at(anchors[f2])[f2])
    seeds: list[np.ndarray] = []
    if spec.weighted:
        n1 = sc_a.term_at(anchors[f1])[f1]
        n2 = sc_a.term_at(anchors[f2])[f2]
        for j, lam in enumerate(np.linspace(0, 1, spec.weighted + 2)[1:-1]):
            t0 = time.perf_counter()
            w = ((1 - lam) / n1, lam / n2)
            th, st, msg = _best_of(sc_a, [anchors[f1], anchors[f2]] + randoms(spec.starts), w, (big, big))
            if th is not None:
                seeds.append(th)
                computed.append(_point(problem, sc_a, th, setup, f"weighted {lam:.3g}", None, st, msg, t0,
                                       spec.objectives))
            tick(3 + j, total, f"weighted {lam:.3g}")
    prev = anchors[f1]
    collapsed = hi - lo <= 1e-9 * max(1.0, hi)
    done = 2 + spec.weighted
    if collapsed:
        total = done
    if spec.spacing == "log":
        grid = np.geomspace(hi, lo, spec.points) if lo > 0 else np.linspace(hi, lo, spec.points)
    else:
        grid = np.linspace(hi, lo, spec.points)
    for eps in ([] if collapsed else grid[1:-1]):
        t0 = time.perf_counter()
        warm = [prev] + [s for s in seeds if math.sqrt(sc_a.term_at(s)[f2]) <= eps]
        th, st, msg = _best_of(sc_a, warm + randoms(spec.starts), (1.0, 0.0), (big, eps**2))
        done += 1
        tick(done, total, f"epsilon {f2} <= {eps:.4g}")
        if th is None:
            continue
        prev = th
        computed.append(_point(problem, sc_a, th, setup, "epsilon", float(eps), st, msg, t0, spec.objectives))
    for _ in range(0 if collapsed else spec.refine):
        vals = np.array([[p.values[f1], p.values[f2]] for p in computed])
        front = [computed[i] for i in non_dominated(vals)]
        if len(front) < 2:
            break
        jumps = [abs(q.values[f1] - p.values[f1]) / max(abs(p.values[f1]), 1e-300)
                 for p, q in zip(front[:-1], front[1:], strict=True)]
        k = int(np.argmax(jumps))
        a, b = front[k], front[k + 1]
        s1, s2 = a.values[f2], b.values[f2]
        eps = math.sqrt(s1 * s2) if spec.spacing == "log" and s1 > 0 and s2 > 0 else 0.5 * (s1 + s2)
        t0 = time.perf_counter()
        warm = [np.asarray(a.theta), np.asarray(b.theta)]
        th, st, msg = _best_of(sc_a, warm + randoms(spec.starts), (1.0, 0.0), (big, eps**2))
        done += 1
        tick(done, total, f"refine {f2} <= {eps:.4g}")
        if th is None:
            break
        computed.append(_point(problem, sc_a, th, setup, "epsilon (refine)", float(eps), st, msg, t0,
                               spec.objectives))
    vals = np.array([[p.values[f1], p.values[f2]] for p in computed])
    keep = non_dominated(vals)
    notes = [f"{len(computed)} points computed, {len(keep)} non-dominated (rtol 1e-9)"]
    if collapsed:
        notes.append(f"no trade-off found: minimising {f2} alone ends where minimising {f1} does ({f2} = {hi:.9g} "
                     "at both anchors, as optimised), so the front is a single point and no epsilon sweep was run")
    return ParetoResult(problem=problem, spec=spec, points=tuple(computed[i] for i in keep),
                        computed=tuple(computed), time_s=time.perf_counter() - t_start, notes=tuple(notes))


def _trace3(problem: DesignProblem, spec: FrontSpec, *, setup, options, extra_starts, solver: str = "ipopt",
            progress=None) -> ParetoResult:
    """Three objectives: minimise f1 subject to f2 <= e2, f3 <= e3 on a grid between the anchors' values.

    Anchors minimise each term alone (multi-start); each of f2, f3 gets k = ceil(sqrt(points)) bounds
    from the worst anchor value to its own minimum; cells are visited row by row, each warm-started
    from the previous solution and the anchors, plus ``starts`` random starts; infeasible cells (the
    bounds conflict) are skipped. The non-dominated filter is the same m-dimensional one.
    """
    t_start = time.perf_counter()
    tick = progress or (lambda done, total, what: None)
    f1, f2, f3 = spec.objectives
    _one_piece(problem)
    sc = _Scalarised(problem, (f1, f2, f3), (f1, f2, f3), setup, dict(options or {}), solver=solver, seed=spec.seed)
    rng = np.random.default_rng(spec.seed)
    big = math.inf  # no bound
    fixed = []
    for lay in extra_starts:
        try:
            fixed.append(sc.param.from_layout(lay))
        except ValueError:
            continue

    def randoms(k):
        return [sc.param.random(rng) for _ in range(k)] + fixed

    computed: list[ParetoPoint] = []
    anchors = []
    for i, name in enumerate(spec.objectives):
        t0 = time.perf_counter()
        w = tuple(1.0 if j == i else 0.0 for j in range(3))
        th, st, msg = _best_of(sc, randoms(max(1, spec.starts + 1)), w, (big, big, big))
        if th is None:
            raise RuntimeError(f"no feasible start minimising {name}")
        anchors.append(th)
        computed.append(_point(problem, sc, th, setup, f"anchor {name}", None, st, msg, t0, spec.objectives))
        tick(i + 1, 3 + max(2, math.ceil(math.sqrt(spec.points))) ** 2, f"anchor {name}")
    k = max(2, math.ceil(math.sqrt(spec.points)))
    terms = [sc.term_at(th) for th in anchors]
    grids = []
    for name in (f2, f3):
        lo = math.sqrt(min(t[name] for t in terms))
        hi = math.sqrt(max(t[name] for t in terms))
        grids.append(np.linspace(hi, lo, k + 1)[:-1] if hi > lo * (1 + 1e-9) else np.array([hi]))
    prev = anchors[0]
    done, total = 3, 3 + len(grids[0]) * len(grids[1])
    for e2 in grids[0]:
        for e3 in grids[1]:
            t0 = time.perf_counter()
            th, st, msg = _best_of(sc, [prev] + anchors + randoms(spec.starts), (1.0, 0.0, 0.0),
                                   (big, e2**2, e3**2))
            done += 1
            tick(done, total, f"cell {f2} <= {e2:.4g}, {f3} <= {e3:.4g}")
            if th is None:
                continue
            prev = th
            computed.append(_point(problem, sc, th, setup, "epsilon", float(e2), st, msg, t0, spec.objectives))
            computed[-1] = dataclasses.replace(computed[-1], message=f"{msg}; bounds {f2} <= {e2:.6g}, "
                                                                      f"{f3} <= {e3:.6g}")
    vals = np.array([[p.values[c] for c in spec.objectives] for p in computed])
    keep = non_dominated(vals)
    notes = [f"three objectives: {len(computed)} points computed on a {len(grids[0])} x {len(grids[1])} grid of "
             f"bounds, {len(keep)} non-dominated"]
    return ParetoResult(problem=problem, spec=spec, points=tuple(computed[i] for i in keep),
                        computed=tuple(computed), time_s=time.perf_counter() - t_start, notes=tuple(notes))


def sweep_front(problem: DesignProblem, spec: FrontSpec, *, setup=None, options: dict | None = None,
                solver: str = "ipopt", progress=None) -> ParetoResult:
    """A front against a design variable: for each value of ``n`` or ``size``, minimise the term.

    ``n``: the problem with N = value (multi-start), minimising the term (GDOP vs cost).
    ``size``: the problem on the sphere a = value minimising the physical angular-acceleration error
    E|e_alpha|^2 = sigma^2 w_gdop^2 / a^2 + (installation part of the sensitivity term) / a^2
    [(rad/s^2)^2], i.e. accelerometer noise ``noise_sigma`` amplified by w'GDOP / a plus the first-order
    installation error with the section's *fixed* position and axis errors (weights linear 0,
    angular 1); the reported term is its square root ``angular_error`` [rad/s^2].

    Parameters
    ----------
    problem : DesignProblem
        The mount, N, size a [m] and constraints.
    spec : FrontSpec
        ``sweep`` (``n`` or ``size``), its ``values`` (integers, or sizes a [m]), the term minimised,
        starts, seed and ``noise_sigma`` [m/s^2].
    setup : SensitivitySetup, optional
        Needed for a sweep over ``size`` (the installation errors).
    options : dict, optional
        Options of ``solver``.
    solver : str
        A registered solver.
    progress : callable, optional
        ``progress(done, total, what)`` after each value.

    Returns
    -------
    ParetoResult
        One :class:`ParetoPoint` per value (design variable, term value), the non-dominated ones in
        ``points``.
    """
    t_start = time.perf_counter()
    var = spec.sweep
    term = next(o for o in spec.objectives if o != var)
    opts = dict(options or {})
    rng = np.random.default_rng(spec.seed)
    computed = []
    prev = None
    tick = progress or (lambda done, total, what: None)
    for step, val in enumerate(spec.values):
        t0 = time.perf_counter()
        if var == "n":
            prob = dataclasses.replace(problem, n=int(val))
        else:
            prob = dataclasses.replace(problem, size=float(val))
        if var == "n":
            sc = _Scalarised(prob, (term,), (), setup, opts, solver=solver, seed=spec.seed)
        else:
            sc = _SizeObjective(prob, setup, spec.noise_sigma, opts, solver=solver, seed=spec.seed)
        starts = [sc.param.random(rng) for _ in range(max(1, spec.starts))]
        if prev is not None and var == "size":
            starts.insert(0, prev)  # same parameterisation shape: warm start from the neighbour
        th, st, msg = _best_of(sc, starts, (1.0,), ())
        tick(step + 1, len(spec.values), f"{var} = {val:g}")
        if th is None:
            continue
        prev = th
        pt = _point(prob, sc, th, setup, "sweep", float(val), st, msg, t0, (term,) if var == "n" else ())
        vals = dict(pt.indices)
        if var == "size":
            vals["angular_error"] = angular_error(pt.layout, setup, spec.noise_sigma, model=prob.model)
            vals["size"] = float(val)
            values = {"size": float(val), "angular_error": vals["angular_error"]}
        else:
            vals["n"] = float(val)
            values = {"n": float(val), term: vals[term]}
        computed.append(dataclasses.replace(pt, values=values, indices=vals))
    cols = list(spec.objectives) if var == "n" else ["size", "angular_error"]
    arr = np.array([[p.values[c] for c in cols] for p in computed]) if computed else np.zeros((0, 2))
    keep = non_dominated(arr) if computed else np.zeros(0, int)
    notes = [f"sweep over {var}: {len(computed)} points, {len(keep)} non-dominated"]
    return ParetoResult(problem=problem, spec=spec, points=tuple(computed[i] for i in keep),
                        computed=tuple(computed), time_s=time.perf_counter() - t_start, notes=tuple(notes))


def angular_error(layout: Layout, setup, sigma: float, *, model: str = "6") -> float:
    """sqrt(sigma^2 w'GDOP^2 / a^2 + E|e_alpha|^2_installation) [rad/s^2] by numpy (first order).

    sigma [m/s^2] is the accelerometer noise; w'GDOP the effective index of ``model`` (scaled by a);
    the installation part is :func:`layout_opt.sensitivity.first_order`'s mse_angular.
    """
    from .sensitivity import first_order

    w = evaluate_model(layout, model).indices.w_gdop
    fo = first_order(layout, setup.model, setup.errors, setup.states)
    return math.sqrt(sigma**2 * w**2 / layout.size**2 + fo.mse_angular)


class _SizeObjective(_Scalarised):
    """E|e_alpha|^2 [(rad/s^2)^2] = sigma^2 w_gdop^2 / a^2 + mse_angular (sensitivity_function, fixed errors)."""

    def __init__(self, problem: DesignProblem, setup, sigma: float, options: dict, *, solver: str = "ipopt",
                 seed: int = 0):
        if setup is None:
            raise ValueError("the size sweep needs the problem's sensitivity: section (installation errors)")
        super().__init__(problem, ("angular_error",), (), setup, options, solver=solver, seed=seed, sigma=sigma,
                         front_options=False)
