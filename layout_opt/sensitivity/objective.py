"""The installation-error objective of the optimiser as CasADi SX functions (exact derivatives), built on
the kernel's observation columns (:mod:`layout_opt.model.kernel`).

Averages over the motion states only need the moments Z = mean_s z z^T and Gamma = mean_s G G^T of
z = (f, vec G) (12 numbers, vec column-major): every reading is linear in z,
A_i = [u~_i, vec(u~_i r~_i^T)] . z, because u^T G r = vec(u r^T) . vec(G).
"""

from __future__ import annotations

import numpy as np

from ..model import MODELS, kernel
from .error_model import _EPS_FRAME, _cos_sinc, draw_installation

__all__ = ["sensitivity_function", "sensitivity_objective"]


def _sx_cross(a, b):
    """a x b of two 3 x 1 CasADi columns (the kernel's row-wise cross product on 1 x 3 rows)."""
    return kernel.cross_rows(a.T, b.T).T


def _sx_frame(r, u):
    """tangent_frame for one sensor, symbolic, with the same branches (casadi.if_else)."""
    import casadi as ca

    c = _sx_cross(r, u)
    nc = ca.sqrt(ca.sumsqr(c))
    nr = ca.sqrt(ca.sumsqr(r))
    ref = ca.if_else(ca.fabs(u[0]) < 0.9, ca.DM([1, 0, 0]), ca.DM([0, 1, 0]))
    cf = _sx_cross(ref, u)
    ok = ca.logic_and(nc > _EPS_FRAME * nr, nc > 0)
    t1 = ca.if_else(ok, c / ca.if_else(ok, nc, 1.0), cf / ca.sqrt(ca.sumsqr(cf)))
    return t1, _sx_cross(u, t1)


def sensitivity_function(n: int, size: float, model: str | None, spec, *, ridge: float = 0.0):
    """The installation-error objective as a :class:`casadi.Function` built in SX (exact derivatives).

    ``f(positions (N, 3) [m], axes (N, 3)) -> (mse_linear [m^2/s^4], mse_angular_a2 [m^2/s^4])`` where
    mse_angular_a2 = a^2 E|e_alpha|^2 (a = ``size``), both means over the setup's motion states.
    Axes are normalised inside. The decoder is D = solve(H^T H, H^T) with H scaled by 1/a (requires
    full column rank; ``ridge`` > 0 solves (H^T H + ridge diag(0_6, I)) instead, i.e. regularises the
    nuisance block only, which keeps the (f, alpha) rows finite where the rate terms are not all
    identifiable, e.g. models 11/12 on the paper's symmetric layout; their error is O(ridge)).
    ``spec`` is a :class:`~layout_opt.sensitivity.SensitivitySetup` (or anything with ``to_setup()``, e.g.
    the YAML spec); ``model=None`` takes the setup's model.

    Parameters
    ----------
    n : int
        Number of accelerometers N.
    size : float
        The size a [m] (angular errors are reported as a^2 E|e_alpha|^2).
    model : {"6", "9", "11", "12"} or None
        The decoding model; None takes the setup's.
    spec : SensitivitySetup
        Error model, motion states, method and weights.
    ridge : float
        Regularisation of the nuisance block (dimensionless, 0 for none).

    Returns
    -------
    casadi.Function
        ``f(positions (N, 3) [m], axes (N, 3)) -> (mse_linear, mse_angular_a2)``, both [m^2/s^4].

    method "analytic": the first-order closed form with state moments Z, Gamma (module docstring),
    including the misspecification bias tr(L Z L^T), L = D6 (R - K) - E.
    method "saa": the exact perturbed readings for ``saa_samples`` fixed draws (common random numbers
    from ``seed``, drawn as :func:`draw_installation`), e_s = M z_s + c, averaged in closed form over
    the states: mean_s |e|^2 = tr(M Z M^T) + 2 c^T M z_bar + |c|^2.
    """
    import casadi as ca

    setup = spec.to_setup() if hasattr(spec, "to_setup") else spec
    model = str(model if model is not None else setup.model)
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}")
    n = int(n)
    a = float(size)
    n_nuis = len(MODELS[model].nuisance)
    if n < 6 + n_nuis:
        raise ValueError(f"model {model} needs at least {6 + n_nuis} accelerometers, got {n}")
    zmom, zbar, gam = setup.states.moments()
    zmom = ca.DM(zmom)
    zbar_dm = ca.DM(zbar)
    gam = ca.DM(gam)
    v_r, v_t, v_k, v_b = setup.errors.variances()

    pos = ca.SX.sym("positions", n, 3)
    ax = ca.SX.sym("axes", n, 3)
    rs, us = [], []
    for i in range(n):
        u0 = ax[i, :].T
        rs.append(pos[i, :].T)
        us.append(u0 / ca.sqrt(ca.sumsqr(u0)))
    h = kernel.observation_columns(pos / a, ca.horzcat(*us).T, model)  # (N, p) scaled (model.kernel)
    reg = np.zeros(6 + n_nuis)
    reg[6:] = float(ridge)
    dsc = ca.solve(h.T @ h + ca.diag(ca.DM(reg)), h.T)  # (p, N), scaled unknowns
    d6 = ca.vertcat(dsc[0:3, :], dsc[3:6, :] / a)  # physical f, alpha rows

    # E: extracts (f, alpha) from z; alpha_x = (G21 - G12)/2, ... with vec index 3 + 3 j + c = G[c, j]
    e_np = np.zeros((6, 12))
    e_np[0:3, 0:3] = np.eye(3)
    for k, (c1, j1, c2, j2) in enumerate(((2, 1, 1, 2), (0, 2, 2, 0), (1, 0, 0, 1))):
        e_np[3 + k, 3 + 3 * j1 + c1] = 0.5
        e_np[3 + k, 3 + 3 * j2 + c2] = -0.5
    emat = ca.DM(e_np)

    def reading_row(u, r, known: bool):
        """Row rho with A = rho . z; minus the known (symmetric) rate part for model 6."""
        outer = ca.vec(u @ r.T)  # column-major: index 3 j + c = u_c r_j
        if known:
            outer = ca.vec((u @ r.T - r @ u.T) / 2)  # u^T G r - u^T sym(G) r = antisymmetric part only
        return ca.horzcat(u.T, outer.T)

    known = model == "6"
    if setup.method == "analytic":
        p_rows = []
        w = []
        for i in range(n):
            u, r = us[i], rs[i]
            p_i = ca.horzcat(ca.DM.eye(3), ca.kron(r.T, ca.DM.eye(3)))  # s_i = P_i z
            s_i = p_i @ zmom @ p_i.T  # mean_s s s^T
            usu = u.T @ s_i @ u
            w.append(v_t * (ca.trace(s_i) - usu) + v_r * (u.T @ gam @ u) + v_k * usu + v_b)
            p_rows.append(reading_row(u, r, known))
        wv = ca.vertcat(*w)
        lmat = d6 @ ca.vertcat(*p_rows) - emat  # (6, 12) misspecification map
        lf, la = lmat[0:3, :], lmat[3:6, :]
        mse_l = ca.sum1(ca.sum2((d6[0:3, :] ** 2) @ wv)) + ca.trace(lf @ zmom @ lf.T)
        mse_a = ca.sum1(ca.sum2((d6[3:6, :] ** 2) @ wv)) + ca.trace(la @ zmom @ la.T)
    else:
        inst = draw_installation(setup.errors, n, setup.saa_samples, setup.seed)
        frames = [_sx_frame(rs[i], us[i]) for i in range(n)]
        mse_l = 0
        mse_a = 0
        for k in range(inst.samples):
            al, be = inst.angles[k, :, 0], inst.angles[k, :, 1]
            cth, sth = _cos_sinc(al**2 + be**2)
            rows, cvec = [], []
            for i in range(n):
                t1, t2 = frames[i]
                ut = cth[i] * us[i] + sth[i] * (al[i] * t1 + be[i] * t2)
                rt = rs[i] + ca.DM(inst.position[k, i])
                row = (1.0 + inst.scale[k, i]) * ca.horzcat(ut.T, ca.vec(ut @ rt.T).T)
                if known:  # subtract the nominal known rate terms q_i . m(w) = u^T sym(G) r
                    row = row - ca.horzcat(ca.DM.zeros(1, 3), ca.vec((us[i] @ rs[i].T + rs[i] @ us[i].T) / 2).T)
                rows.append(row)
                cvec.append(inst.bias[k, i])
            m = d6 @ ca.vertcat(*rows) - emat  # e_s = M z_s + c
            c = d6 @ ca.DM(cvec)
            for part, sl in ((0, slice(0, 3)), (1, slice(3, 6))):
                mm, cc = m[sl, :], c[sl]
                val = ca.trace(mm @ zmom @ mm.T) + 2 * cc.T @ mm @ zbar_dm + ca.sumsqr(cc)
                if part == 0:
                    mse_l = mse_l + val
                else:
                    mse_a = mse_a + val
        mse_l = mse_l / inst.samples
        mse_a = mse_a / inst.samples
    return ca.Function(
        f"sensitivity_{setup.method}_m{model}", [pos, ax], [mse_l, a**2 * mse_a],
        ["positions", "axes"], ["mse_linear", "mse_angular_a2"],
    )


def sensitivity_objective(n: int, size: float, model: str | None, spec, *, ridge: float = 0.0):
    """The scalar objective ``f(positions, axes) -> w_l E|e_f|^2 + w_a a^2 E|e_alpha|^2`` [m^2/s^4].

    The weights (w_l, w_a) are the setup's ``weights`` (YAML ``sensitivity.objective.weights``); its
    square root is a combined RMS in m/s^2 (the angular part as the tangential acceleration error at
    radius a). Built on :func:`sensitivity_function` (same method, same exact derivatives).

    Parameters
    ----------
    n : int
        Number of accelerometers N.
    size : float
        The size a [m].
    model : {"6", "9", "11", "12"} or None
        The decoding model; None takes the setup's.
    spec : SensitivitySetup
        Error model, motion states, method and the weights (w_l, w_a) [1].
    ridge : float
        Regularisation of the nuisance block, as in :func:`sensitivity_function`.

    Returns
    -------
    casadi.Function
        ``f(positions (N, 3) [m], axes (N, 3)) -> scalar`` [m^2/s^4].
    """
    import casadi as ca

    setup = spec.to_setup() if hasattr(spec, "to_setup") else spec
    f = sensitivity_function(n, size, model, setup, ridge=ridge)
    pos = ca.SX.sym("positions", int(n), 3)
    ax = ca.SX.sym("axes", int(n), 3)
    lin, ang = f(pos, ax)
    wl, wa = setup.weights
    return ca.Function("sensitivity_objective", [pos, ax], [wl * lin + wa * ang], ["positions", "axes"],
                       ["objective"])
