"""Index evaluation benchmark: GDOP^2 with its gradient for arrays of N = 12 .. 768 accelerometers.

The function timed is the squared effective GDOP of a plain parameterisation theta = (X, U),
theta = [x_1, ..., x_N, u_1, ..., u_N] (6N,), X = r / a (N x 3, dimensionless), U the sensing axes
(N x 3, not normalised: the function of 6N free variables is what is differentiated)::

    G = [U, X x U, Q(X, U)]        (N x k: the 6 rigid-body columns and the model's nuisance columns)
    M = G^T G,  E = [I_6 0]        (k x k, and the selector of the 6 unknowns f, alpha)
    F = tr (E M^-1 E^T)            (= tr S^-1 with S = J^T (I - P_Q) J, block inversion)

Model 6 has no Q (F = tr (J^T J)^-1); model 9 has the three cross products u_j x_k + u_k x_j; model 12
adds the three u_j x_j - u.x (the columns of :func:`layout_opt.symbolic.nuisance_sx`).

Three implementations of (F, dF/dtheta), checked against each other before any timing:

* ``casadi``: ``casadi.Function`` of value and gradient built from
  :func:`layout_opt.symbolic.index_traces` (SX, reverse mode), the optimiser's own expressions;
* ``numpy``: the analytic gradient written here. With W = M^-1 E^T E M^-1,
  dF = -tr(M^-1 dM M^-1 restricted to E) = -tr(W dM) and dM = dG^T G + G^T dG, so
  dF/dG = -2 G W (N x k); the chain rule through the columns then gives dF/dX and dF/dU row by row
  (d(x x u) = dx x u + x x du, so c . d(x x u) = dx . (u x c) + du . (c x x));
* ``fd``: forward differences of the numpy value, ``scipy.optimize.approx_fprime`` (what a user
  writes without derivatives: 6N + 1 evaluations per gradient).

Timings are the median over ``repeats`` batches (each batch long enough to be above the clock
resolution) with min, max and the interquartile range; calls per second = 1 / median. The scaling
exponent is the slope of log(time per call) against log N (least squares over the sizes).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from ..model import kernel

__all__ = [
    "SIZES",
    "MODELS_TIMED",
    "random_theta",
    "numpy_value",
    "numpy_value_grad",
    "casadi_value_grad",
    "fd_grad",
    "timing_summary",
    "time_calls",
    "scaling_exponent",
    "check_agreement",
    "run_index_benchmark",
]

SIZES = (12, 48, 192, 768)
MODELS_TIMED = ("6", "9", "12")  # 11 needs u.x = 0 (tangent axes); the plain (X, U) chart has none
_SEED = 20240808


# -- the function ------------------------------------------------------------------------------------
def _split(theta: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(theta, dtype=float)
    if t.shape != (6 * n,):
        raise ValueError(f"theta must have shape ({6 * n},), got {t.shape}")
    return t[: 3 * n].reshape(n, 3), t[3 * n:].reshape(n, 3)


def random_theta(n: int, rng: np.random.Generator | int | None = None) -> np.ndarray:
    """A seeded generic point: X uniform on the unit sphere, U uniform unit axes (6N,)."""
    gen = np.random.default_rng(rng)
    x = gen.standard_normal((n, 3))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    u = gen.standard_normal((n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return np.concatenate([x.ravel(), u.ravel()])


def _columns(x: np.ndarray, u: np.ndarray, model: str) -> np.ndarray:
    """G = [U, X x U, Q] (N x k): the kernel's observation columns (:mod:`layout_opt.model.kernel`)."""
    return kernel.observation_columns(x, u, model)


def numpy_value(theta: np.ndarray, n: int, model: str = "6") -> float:
    """F(theta) = tr (E (G^T G)^-1 E^T), the squared effective GDOP (inf where G^T G is singular)."""
    x, u = _split(theta, n)
    g = _columns(x, u, model)
    try:
        minv = np.linalg.inv(g.T @ g)
    except np.linalg.LinAlgError:
        return math.inf
    return float(np.trace(minv[:6, :6]))


def numpy_value_grad(theta: np.ndarray, n: int, model: str = "6") -> tuple[float, np.ndarray]:
    """F(theta) and its analytic gradient dF/dtheta (6N,) (formulas in the module docstring)."""
    x, u = _split(theta, n)
    g = _columns(x, u, model)
    minv = np.linalg.inv(g.T @ g)
    value = float(np.trace(minv[:6, :6]))
    w = minv[:, :6] @ minv[:6, :]  # W = M^-1 E^T E M^-1 (k x k, symmetric)
    gb = -2.0 * (g @ w)  # dF/dG (N x k)
    ub = gb[:, 0:3].copy()  # columns u
    c = gb[:, 3:6]  # columns x x u:  xbar += u x c,  ubar += c x x
    xb = np.cross(u, c)
    ub += np.cross(c, x)
    if model != "6":
        k = 6
        if model in ("11", "12"):
            m = 2 if model == "11" else 3
            s = gb[:, k:k + m]  # columns u_j x_j - u.x
            tot = np.sum(s, axis=1, keepdims=True)
            ub[:, :m] += s * x[:, :m]
            xb[:, :m] += s * u[:, :m]
            ub -= tot * x
            xb -= tot * u
            k += m
        for col, (j, kk) in enumerate(((0, 1), (0, 2), (1, 2))):  # columns u_j x_k + u_k x_j
            q = gb[:, k + col]
            ub[:, j] += q * x[:, kk]
            ub[:, kk] += q * x[:, j]
            xb[:, kk] += q * u[:, j]
            xb[:, j] += q * u[:, kk]
    return value, np.concatenate([xb.ravel(), ub.ravel()])


def casadi_value_grad(n: int, model: str = "6"):
    """A ``casadi.Function`` theta (6N,) -> (F, dF/dtheta), built from :func:`symbolic.index_traces`."""
    import casadi as ca

    from ..symbolic import index_traces

    theta = ca.SX.sym("theta", 6 * n)
    x = ca.reshape(theta[: 3 * n], 3, n).T  # row i = theta[3i:3i+3] (CasADi reshapes column-major)
    u = ca.reshape(theta[3 * n:], 3, n).T
    f = index_traces(x, u, model)["gdop"]
    return ca.Function(f"gdop2_m{model}_n{n}", [theta], [f, ca.gradient(f, theta)])


def fd_grad(theta: np.ndarray, n: int, model: str = "6") -> tuple[float, np.ndarray]:
    """F and the forward-difference gradient of the numpy value (scipy.optimize.approx_fprime)."""
    from scipy.optimize import approx_fprime

    def f(t):
        return numpy_value(t, n, model)

    return f(theta), approx_fprime(theta, f)


# -- timing ------------------------------------------------------------------------------------------
def timing_summary(times: Sequence[float]) -> dict:
    """Median, min, max, quartiles and count of a list of times [s]."""
    t = np.asarray(list(times), dtype=float)
    q1, med, q3 = np.percentile(t, [25, 50, 75])
    return {"median_s": float(med), "min_s": float(t.min()), "max_s": float(t.max()),
            "q1_s": float(q1), "q3_s": float(q3), "iqr_s": float(q3 - q1), "repeats": int(t.size)}


def time_calls(fn: Callable[[], object], *, repeats: int, min_batch_s: float) -> dict:
    """Per-call time of ``fn()``: ``repeats`` batches of ``number`` calls, ``number`` chosen so that one
    batch lasts at least ``min_batch_s``; returns :func:`timing_summary` of per-call times plus
    ``number`` and ``calls_per_s`` (1 / median)."""
    t0 = time.perf_counter()
    fn()  # warm-up (first-call allocation, lazy imports), not a sample
    dt = time.perf_counter() - t0
    number = 1
    if dt < min_batch_s:  # calibrate the batch length; this batch is the first sample
        number = max(1, int(min_batch_s / max(dt, 1e-9)))
        while True:
            t0 = time.perf_counter()
            for _ in range(number):
                fn()
            dt = time.perf_counter() - t0
            if dt >= min_batch_s or number >= 1 << 20:
                break
            number = max(number * 2, int(number * 1.2 * min_batch_s / max(dt, 1e-9)))
        per = [dt / number]
    else:
        per = []
    while len(per) < repeats:
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        per.append((time.perf_counter() - t0) / number)
    out = timing_summary(per)
    out["number"] = number
    out["calls_per_s"] = 1.0 / out["median_s"]
    return out


def scaling_exponent(sizes: Sequence[int], times: Sequence[float]) -> float:
    """Least-squares slope of log t against log N."""
    return float(np.polyfit(np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float)), 1)[0])


# -- agreement ---------------------------------------------------------------------------------------
def check_agreement(n: int, model: str, *, rng: int = _SEED, casadi_fn=None) -> dict:
    """Compare value and gradient of the three implementations and the model package at one point.

    Returns relative errors (``|a - b| / max(|b|, tiny)`` for values, ``||a - b|| / ||b||`` for
    gradients, the numpy analytic gradient as reference) and ``ok`` (value agreement 1e-9 among
    numpy, CasADi and :func:`layout_opt.model.evaluate_model`; CasADi gradient 1e-8; finite
    differences 1e-4).
    """
    from ..model import Layout, evaluate_model, gdop_indices, six_columns

    theta = random_theta(n, rng)
    f_np, g_np = numpy_value_grad(theta, n, model)
    fn = casadi_fn if casadi_fn is not None else casadi_value_grad(n, model)
    f_ca, g_ca = fn(theta)
    f_ca, g_ca = float(f_ca), np.asarray(g_ca, dtype=float).ravel()
    f_fd, g_fd = fd_grad(theta, n, model)
    x, u = _split(theta, n)
    a = 0.035
    lay = Layout(name=f"bench-{n}", size=a, positions=a * x, axes=u)
    if model == "6":
        ref = gdop_indices(six_columns(lay)).gdop ** 2
    else:
        ref = evaluate_model(lay, model).indices.gdop ** 2

    def rel(p, q):
        return float(abs(p - q) / max(abs(q), 1e-300))

    def relv(p, q):
        return float(np.linalg.norm(p - q) / max(np.linalg.norm(q), 1e-300))

    out = {
        "n": n, "model": model, "value": f_np,
        "value_rel_casadi": rel(f_ca, f_np), "value_rel_model_package": rel(ref, f_np),
        "value_rel_fd": rel(f_fd, f_np),
        "grad_rel_casadi": relv(g_ca, g_np), "grad_rel_fd": relv(g_fd, g_np),
    }
    out["ok"] = bool(out["value_rel_casadi"] < 1e-9 and out["value_rel_model_package"] < 1e-9
                     and out["value_rel_fd"] < 1e-12 and out["grad_rel_casadi"] < 1e-8
                     and out["grad_rel_fd"] < 1e-4)
    return out


# -- the benchmark -----------------------------------------------------------------------------------
def run_index_benchmark(*, quick: bool = False, sizes: Sequence[int] | None = None,
                        models: Sequence[str] = MODELS_TIMED, repeats: int | None = None,
                        min_batch_s: float | None = None, fd_max_n: int | None = None) -> dict:
    """Calls per second of (value, gradient) by CasADi, numpy (analytic) and numpy finite differences.

    Parameters
    ----------
    quick : bool
        The same sizes, 3 repeats, short batches (5 ms instead of 50 ms).
    sizes, repeats, min_batch_s : optional
        Override the sizes of N, the number of timed batches and the minimum batch duration [s].
    fd_max_n : int, optional
        Largest N timed with finite differences (their cost grows as N^2; default: all sizes).

    Returns
    -------
    dict
        ``agreement`` (per model and N, :func:`check_agreement`, all before timing), ``timings``
        [model][method][N] (:func:`time_calls`), ``scaling_exponent`` [model][method], ``build_s``
        (CasADi construction time per model and N), ``speedup_numpy_vs_fd`` and
        ``speedup_casadi_vs_fd`` at each N (median FD time / median time), ``all_agree``.
    """
    sizes = tuple(sizes or SIZES)
    repeats = repeats or (3 if quick else 7)
    min_batch_s = min_batch_s if min_batch_s is not None else (0.005 if quick else 0.05)
    fd_max_n = fd_max_n or max(sizes)
    out: dict = {
        "function": "squared effective GDOP F = tr(E (G^T G)^-1 E^T) and dF/dtheta, theta = (X, U) in R^(6N)",
        "sizes": list(sizes), "models": list(models), "repeats": repeats, "min_batch_s": min_batch_s,
        "seed": _SEED, "methods": {
            "casadi": "casadi.Function (SX, reverse-mode gradient) from symbolic.index_traces",
            "numpy": "numpy value + analytic gradient dF/dG = -2 G M^-1 E^T E M^-1",
            "fd": "scipy.optimize.approx_fprime (forward differences, 6N+1 numpy values)",
        },
        "agreement": {}, "build_s": {}, "timings": {}, "scaling_exponent": {},
        "speedup_numpy_vs_fd": {}, "speedup_casadi_vs_fd": {}, "speedup_numpy_vs_casadi": {},
    }
    all_ok = True
    for model in models:
        out["agreement"][model], out["build_s"][model] = {}, {}
        tm: dict = {"casadi": {}, "numpy": {}, "fd": {}}
        for n in sizes:
            t0 = time.perf_counter()
            fn = casadi_value_grad(n, model)
            out["build_s"][model][str(n)] = time.perf_counter() - t0
            agree = check_agreement(n, model, casadi_fn=fn)
            out["agreement"][model][str(n)] = agree
            all_ok &= agree["ok"]
            theta = random_theta(n, _SEED + 1)
            tm["casadi"][str(n)] = time_calls(lambda fn=fn, t=theta: fn(t), repeats=repeats,
                                              min_batch_s=min_batch_s)
            tm["numpy"][str(n)] = time_calls(lambda t=theta, n=n, m=model: numpy_value_grad(t, n, m),
                                             repeats=repeats, min_batch_s=min_batch_s)
            if n <= fd_max_n:
                tm["fd"][str(n)] = time_calls(lambda t=theta, n=n, m=model: fd_grad(t, n, m),
                                              repeats=repeats, min_batch_s=min_batch_s)
        out["timings"][model] = tm
        out["scaling_exponent"][model] = {
            meth: scaling_exponent([int(k) for k in d], [v["median_s"] for v in d.values()])
            for meth, d in tm.items() if len(d) >= 2
        }
        out["speedup_numpy_vs_fd"][model] = {k: tm["fd"][k]["median_s"] / tm["numpy"][k]["median_s"]
                                             for k in tm["fd"]}
        out["speedup_casadi_vs_fd"][model] = {k: tm["fd"][k]["median_s"] / tm["casadi"][k]["median_s"]
                                              for k in tm["fd"]}
        out["speedup_numpy_vs_casadi"][model] = {k: tm["casadi"][k]["median_s"] / tm["numpy"][k]["median_s"]
                                                 for k in tm["numpy"]}
    out["all_agree"] = bool(all_ok)
    return out


def memory_probe(*, quick: bool = False) -> None:
    """One value + gradient call per method at the largest N, model 12 (for the tracemalloc pass)."""
    n = max(SIZES)
    theta = random_theta(n, _SEED + 1)
    casadi_value_grad(n, "12")(theta)
    numpy_value_grad(theta, n, "12")
    fd_grad(theta, n, "12")
