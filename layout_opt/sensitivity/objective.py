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

__all__ = ["sensitivity_function", "sensitivity_objective", "saa_plan", "saa_remainder"]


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


def saa_plan(n: int, size: float, setup):
    """The SAA sample size K of a setup for N sensors (:func:`~layout_opt.sensitivity.saa.saa_sample_size`
    at the deterministic :func:`~layout_opt.sensitivity.saa.pilot_layout`, capped by ``saa_samples``)."""
    from .saa import pilot_layout, saa_sample_size

    return saa_sample_size(pilot_layout(int(n), float(size)), setup)


def _virtual_states(states):
    """Square root C' (13, r) of the augmented moments Z' = mean_s [z; 1][z; 1]^T (eigenvalues > 1e-13 max)
    as r virtual states: f_j = C'[0:3, j], G_j = C'[3:12, j] (column-major), bias weight C'[12, j]."""
    zmom, zbar, _ = states.moments()
    za = np.zeros((13, 13))
    za[:12, :12] = zmom
    za[:12, 12] = za[12, :12] = zbar
    za[12, 12] = 1.0
    lam, vec = np.linalg.eigh(za)
    keep = lam > 1e-13 * lam.max()
    return vec[:, keep] * np.sqrt(lam[keep])


def _saa_coefficients(inst, i: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-draw coefficients (K, 12) of sensor i on W_i's rows (m, l) = (t_m, [1, dr]) for the exact
    reading error minus the first-order one (Cd) and for the first-order one (C1, 6 non-zero columns),
    bias excluded.

    exact - nominal: (1 + k)(c [1, dr] . W_0 + s alpha [1, dr] . W_1 + s beta [1, dr] . W_2) - W_0[1];
    first order: k W_0[1] + dr . W_0[dr] + alpha W_1[1] + beta W_2[1].
    """
    al, be = inst.angles[:, i, 0], inst.angles[:, i, 1]
    dr = inst.position[:, i, :]
    kap = inst.scale[:, i]
    c, s = _cos_sinc(al**2 + be**2)
    one_dr = np.concatenate([np.ones((inst.samples, 1)), dr], axis=1)  # (K, 4)
    ex = (1.0 + kap)[:, None] * np.concatenate([c[:, None] * one_dr, (s * al)[:, None] * one_dr,
                                                 (s * be)[:, None] * one_dr], axis=1)
    ex[:, 0] -= 1.0
    fo = np.zeros((inst.samples, 12))
    fo[:, 0] = kap
    fo[:, 1:4] = dr
    fo[:, 4] = al
    fo[:, 8] = be
    return ex - fo, fo


def saa_remainder(rs, us, d6, lmat, states, inst):
    """The Monte-Carlo remainder (1/K) sum_k mean_s (|e_k|^2 - |e1_k|^2), linear and angular, in SX.

    Exact algebra (as :class:`~layout_opt.sensitivity.montecarlo._MCKernel`, here on r virtual states
    of :func:`_virtual_states`): sensor i's reading error in draw k is Coef_ki . W_i with the design
    part W_i (12, r), rows (t_m . (f_j + G_j r_i), G_j^T t_m), t_0 = u_i, (t_1, t_2) its tangent frame,
    and numeric per-draw coefficients (:func:`_saa_coefficients`). With Y_k = D6 dA_k (6, r) and
    L' = [L, 0] C' the misspecification, |e_k|^2 - |e1_k|^2 = (Y_k - Y1_k) . (2 L' + 2 Y1_k + (Y_k - Y1_k)).

    Parameters
    ----------
    rs, us : list of N casadi.SX (3, 1)
        Positions [m] and unit axes.
    d6 : casadi.SX (6, N)
        Physical decoder rows (f [m/s^2], alpha [rad/s^2]).
    lmat : casadi.SX (6, 12)
        Misspecification map L = D6 R - E.
    states : MotionStates
    inst : Installation
        The K fixed draws.

    Returns
    -------
    (casadi.SX, casadi.SX)
        The remainder means for |e_f|^2 [m^2/s^4] and |e_alpha|^2 [rad^2/s^4].
    """
    import casadi as ca

    cv = _virtual_states(states)  # (13, r)
    r = cv.shape[1]
    k = inst.samples
    fmat = ca.DM(cv[0:3, :])
    gcol = [ca.DM(np.stack([cv[3:12, j].reshape(3, 3, order="F")[:, ll] for j in range(r)], axis=1))
            for ll in range(3)]  # gcol[l][:, j] = G_j[:, l]
    bias_w = cv[12, :]  # (r,)
    xd, x1 = [], []
    for i, (ri, ui) in enumerate(zip(rs, us, strict=True)):
        t1, t2 = _sx_frame(ri, ui)
        tm = ca.horzcat(ui, t1, t2).T  # (3, 3), rows t_m^T
        sf = fmat + ri[0] * gcol[0] + ri[1] * gcol[1] + ri[2] * gcol[2]  # f_j + G_j r_i
        wm = tm @ ca.horzcat(sf, gcol[0], gcol[1], gcol[2])  # (3, 4 r)
        w_i = ca.vertcat(*[wm[m, ll * r:(ll + 1) * r] for m in range(3) for ll in range(4)])  # (12, r)
        cd, c1 = _saa_coefficients(inst, i)
        a1 = ca.sparsify(ca.DM(c1)) @ w_i  # structural zeros: no work for the six zero columns
        if np.any(inst.bias[:, i]):
            a1 = a1 + ca.DM(np.outer(inst.bias[:, i], bias_w))  # the bias enters e and e1 alike
        xd.append(ca.reshape((ca.DM(cd) @ w_i).T, 1, k * r))  # index k r + j
        x1.append(ca.reshape(a1.T, 1, k * r))
    yd = d6 @ ca.vertcat(*xd)  # (6, K r): e_k - e1_k
    # e_k + e1_k = 2 e1_k + (e_k - e1_k), e1_k = L' + D6 dA1_k
    ys = 2 * (d6 @ ca.vertcat(*x1)) + yd + 2 * ca.repmat(ca.horzcat(lmat, ca.DM.zeros(6, 1)) @ ca.DM(cv), 1, k)
    prod = yd * ys
    return ca.sum1(ca.sum2(prod[0:3, :])) / k, ca.sum1(ca.sum2(prod[3:6, :])) / k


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
    method "saa": the analytic value plus the Monte-Carlo remainder (1/K) sum_k mean_s (|e_k|^2 - |e1_k|^2)
    of the exact errors over their first-order predictions (the first order as a control variate,
    :func:`saa_remainder`) on K fixed draws (common random numbers from ``seed``, drawn as
    :func:`draw_installation`); K from :func:`saa_plan` (standard error of a pilot, at most ``saa_samples``).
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
    if setup.method == "saa":
        plan = saa_plan(n, a, setup)
        inst = draw_installation(setup.errors, n, plan.samples, setup.seed)
        rem_l, rem_a = saa_remainder(rs, us, d6, lmat, setup.states, inst)
        mse_l = mse_l + rem_l
        mse_a = mse_a + rem_a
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
