"""The computations behind the seed paper's error-analysis figures (Fig. 2-6) and a first-order validity
plot: ``run(paper, wang) -> PaperFiguresResult`` (numbers and arrays only: no matplotlib, no files).

Everything is computed with :mod:`layout_opt.sensitivity` (exact perturbed geometry, nominal decoder of
model 9, the paper's Eq. 9). :mod:`layout_opt.plots.paper_figures` draws the figures from the result;
``layout-opt paper`` (:mod:`layout_opt.cli.paper`) writes the PNGs and ``paper_figures.json``
(:meth:`PaperFiguresResult.summary_json`: the seed, the settings and the summary numbers behind each
figure).

* Fig. 2: output error of A1 over the cube of position errors +-1 mm (slices of dr_z), constant
  f = (5, 5, 5) m/s^2, alpha = (5, 5, 5) rad/s^2, w = 0. Exact result: e = u . (alpha x dr) (linear in
  dr, independent of a and of dr_z for A1), so a = 35 +- 1 mm changes nothing.
* Fig. 3: output error of A1 over direction-cosine increments (du_x, du_y, du_z) in +-0.01 (the axis
  u + du renormalised), slices of du_z, at a = 35 mm, gravity off and on; the title gives the
  largest error at a = 34, 35, 36 mm.
* Fig. 4: output errors of A1-A4 over time for one seeded realisation (uniform +-1 mm, +-0.01 rad),
  both errors / position only / direction only, 1 Hz sinusoids (amplitudes 0.1, 0.5, 0.2 m/s^2 and
  10, 5, 5 rad/s^2, w integrated from w' with w(0) = 0), gravity off and on.
* Fig. 5: the six-axis estimate errors over time for the paper's layout (same realisation, model 9).
* Fig. 6: the same for ``wang-edges-12`` (a GUESS of the paper's reference [20] geometry).

"Gravity on" adds the standard gravity G0 = 9.80665 m/s^2 along body +z to f = p'' + g.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ..model import Layout
from ..model.constants import G0
from ..sensitivity import (
    ErrorModel,
    Installation,
    MotionStates,
    constant_states,
    draw_installation,
    estimation_errors,
    first_order,
    monte_carlo,
    reading_errors,
    sinusoidal_states,
    with_gravity,
)

__all__ = ["SEED", "MODEL", "GRAVITY_TEXT", "SlicesFigure", "TimeSeriesFigure", "ValidityFigure",
           "PaperFiguresResult", "run"]

SEED = 20
MODEL = "9"
GRAVITY_TEXT = f"gravity {G0:g} m/s^2 along body +z"


# ----------------------------------------------------------------------------------------------------
# Figure data (what the plots module draws; stem = file name without .png)
# ----------------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SlicesFigure:
    """Rows x columns of colour maps sharing one colour scale.

    x, y : axis values, shapes (nx,), (ny,); rows: per row, (panel title, values (ny, nx)).
    """

    kind: ClassVar[str] = "slices"
    stem: str
    x: np.ndarray
    y: np.ndarray
    rows: tuple[tuple[tuple[str, np.ndarray], ...], ...]
    title: str
    xlabel: str
    ylabel: str
    colorbar_label: str
    row_labels: tuple[str, ...] | None = None


@dataclass(frozen=True, eq=False)
class TimeSeriesFigure:
    """Rows x columns of time series: each panel (title, {legend label: series (T,)}, y label);
    ``times`` [s], shape (T,)."""

    kind: ClassVar[str] = "time_series"
    stem: str
    times: np.ndarray
    rows: tuple[tuple[tuple[str, Mapping[str, np.ndarray], str], ...], ...]
    title: str


@dataclass(frozen=True, eq=False)
class ValidityFigure:
    """Monte-Carlo vs first-order RMS against an error scale: ``curves`` label -> (mc_rms, mc_rms_se,
    first_order_rms), each shape (len(scale),)."""

    kind: ClassVar[str] = "validity"
    stem: str
    scale: np.ndarray
    curves: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
    title: str
    xlabel: str
    ylabel: str


@dataclass(frozen=True, eq=False)
class PaperFiguresResult:
    """The figures' data in file order and the numbers behind them.

    Attributes
    ----------
    figures : tuple of SlicesFigure, TimeSeriesFigure or ValidityFigure
        Fig. 2, 3, 4, 5, 6, 5 (gravity), 6 (gravity), the first-order validity plot.
    summary : dict
        Seed, settings and summary numbers (full precision); :meth:`summary_json` rounds them.
    """

    figures: tuple
    summary: dict = field(default_factory=dict)

    def summary_json(self) -> dict:
        """The summary with floats at 6 significant digits (the JSON is compared when regenerated)."""
        return _rounded(self.summary)


# ----------------------------------------------------------------------------------------------------
# Computations
# ----------------------------------------------------------------------------------------------------
def _constant() -> MotionStates:
    return constant_states([((5.0, 5.0, 5.0), (5.0, 5.0, 5.0), (0.0, 0.0, 0.0))])


def _fig2(layout: Layout, meta: dict) -> SlicesFigure:
    d = np.linspace(-1e-3, 1e-3, 41)
    st = _constant()
    panels = []
    for z in (-1e-3, 0.0, 1e-3):
        dx, dy = np.meshgrid(d, d)
        pos = np.zeros((dx.size, layout.n, 3))
        pos[:, 0, 0], pos[:, 0, 1], pos[:, 0, 2] = dx.ravel(), dy.ravel(), z
        k = dx.size
        inst = Installation(pos, np.zeros((k, layout.n, 2)), np.zeros((k, layout.n)), np.zeros((k, layout.n)))
        e = reading_errors(layout, inst, st)[:, 0, 0].reshape(dx.shape)
        panels.append((f"dr_z = {z * 1e3:+.0f} mm", e))
    meta["fig2"] = {"max_abs_error": float(max(np.abs(v).max() for _, v in panels)),
                    "excitation": "f = (5,5,5) m/s^2, alpha = (5,5,5) rad/s^2, w = 0"}
    return SlicesFigure(
        "fig2_position_error_A1", d * 1e3, d * 1e3, (tuple(panels),),
        xlabel="dr_x [mm]", ylabel="dr_y [mm]", colorbar_label="A1 output error [m/s^2]",
        title="Fig. 2 (reproduced): A1 output error vs position error, paper layout, a = 35 mm\n"
              "f = (5,5,5) m/s^2, w' = (5,5,5) rad/s^2, w = 0: exactly u.(w' x dr), "
              "independent of a (34-36 mm) and of dr_z")


def _axis_error_a1(layout: Layout, size_m: float, du: np.ndarray, st: MotionStates) -> np.ndarray:
    """A1 reading error with axis normalise(u + du), A1 at (size, 0, 0); du shape (K, 3)."""
    pos = np.array([size_m, 0.0, 0.0])
    u = layout.axes[0]
    ut = u + du
    ut /= np.linalg.norm(ut, axis=1, keepdims=True)
    g = st.rate_matrices()[0]
    s = st.specific_force[0] + g @ pos
    return (ut - u) @ s


def _fig3(layout: Layout, meta: dict) -> SlicesFigure:
    d = np.linspace(-0.01, 0.01, 41)
    rows, labels = [], []
    extremes = {}
    for grav in (False, True):
        st = with_gravity(_constant()) if grav else _constant()
        row = []
        for z in (-0.01, 0.0, 0.01):
            dx, dy = np.meshgrid(d, d)
            du = np.stack([dx.ravel(), dy.ravel(), np.full(dx.size, z)], axis=1)
            row.append((f"du_z = {z:+.2f}", _axis_error_a1(layout, 0.035, du, st).reshape(dx.shape)))
        rows.append(tuple(row))
        labels.append("gravity on" if grav else "gravity off")
        cube = np.stack(np.meshgrid(d, d, d), axis=-1).reshape(-1, 3)
        extremes["on" if grav else "off"] = {
            f"{a * 1e3:.0f}mm": float(np.abs(_axis_error_a1(layout, a, cube, st)).max()) for a in (0.034, 0.035, 0.036)
        }
    meta["fig3"] = {"max_abs_error_by_a": extremes}
    ex = extremes["off"]
    return SlicesFigure(
        "fig3_axis_error_A1", d, d, tuple(rows), row_labels=tuple(labels),
        xlabel="du_x (direction cosine)", ylabel="du_y (direction cosine)",
        colorbar_label="A1 output error [m/s^2]",
        title="Fig. 3 (reproduced): A1 output error vs sensitive-axis direction error, a = 35 mm, "
              f"f = (5,5,5) m/s^2, w' = (5,5,5) rad/s^2 ({GRAVITY_TEXT} in the lower row)\n"
              f"max |error| over the cube, gravity off: {ex['34mm']:.4f} / {ex['35mm']:.4f} / "
              f"{ex['36mm']:.4f} m/s^2 at a = 34 / 35 / 36 mm "
              "(A1's axis is z: gravity along z enters at 2nd order only)")


def _realisation(n: int) -> Installation:
    return draw_installation(ErrorModel(), n, 1, SEED)


def _one_period(grav: bool) -> MotionStates:
    st = sinusoidal_states()
    return with_gravity(st) if grav else st


def _time_states(grav: bool) -> MotionStates:
    st = sinusoidal_states(duration=2.0, steps=401, endpoint=True)
    return with_gravity(st) if grav else st


_CASES = (("both errors", dict(position=True, axis=True)), ("position error only", dict(position=True, axis=False)),
          ("direction error only", dict(position=False, axis=True)))


def _fig4(layout: Layout, meta: dict) -> TimeSeriesFigure:
    inst = _realisation(layout.n)
    rows = []
    summary = {}
    for name, kw in _CASES:
        row = []
        for grav in (False, True):
            st = _time_states(grav)
            e = reading_errors(layout, inst.only(**kw), st)[0]  # (T, N)
            series = {layout.names[i]: e[:, i] for i in range(4)}
            row.append((f"{name}, gravity {'on' if grav else 'off'}", series, "output error [m/s^2]"))
            summary[f"{name}, gravity {'on' if grav else 'off'}"] = [float(np.sqrt(np.mean(e[:, i] ** 2)))
                                                                     for i in range(4)]
        rows.append(tuple(row))
    meta["fig4"] = {"rms_A1_A4": summary}
    return TimeSeriesFigure(
        "fig4_accelerometer_output_errors", st.times, tuple(rows),
        title="Fig. 4 (reproduced): output errors of A1-A4, paper layout, one random installation "
              f"(uniform +-1 mm, +-0.01 rad, seed {SEED})\n1 Hz sinusoids: f amplitudes "
              "(0.1, 0.5, 0.2) m/s^2, w' amplitudes (10, 5, 5) rad/s^2; right: " + GRAVITY_TEXT)


def _six_axis(layout: Layout, meta: dict, *, fig_no: int, grav: bool, key: str, title_name: str) -> TimeSeriesFigure:
    inst = _realisation(layout.n)
    st = _time_states(grav)
    rows = []
    summary = {}
    for name, kw in _CASES:
        e = estimation_errors(layout, MODEL, inst.only(**kw), st)[0]  # (T, 6)
        lin = {c: e[:, j] for j, c in enumerate(("p''x", "p''y", "p''z"))}
        ang = {c: e[:, 3 + j] for j, c in enumerate(("w'x", "w'y", "w'z"))}
        rows.append(((f"{name}: linear", lin, "error [m/s^2]"), (f"{name}: angular", ang, "error [rad/s^2]")))
        summary[name] = {"rms_linear": float(np.sqrt(np.mean(np.sum(e[:, :3] ** 2, axis=1)))),
                         "rms_angular": float(np.sqrt(np.mean(np.sum(e[:, 3:] ** 2, axis=1))))}
    meta[key] = {"layout": layout.name, "status": layout.meta.get("status"), "gravity": grav, "rms": summary}
    gtxt = GRAVITY_TEXT if grav else "gravity off"
    suffix = "_gravity" if grav else ""
    return TimeSeriesFigure(
        f"fig{fig_no}_six_axis_error_{layout.name}{suffix}", st.times, tuple(rows),
        title=f"Fig. {fig_no} (reproduced): six-axis measurement error, {title_name}, model 9, "
              f"one random installation (uniform +-1 mm, +-0.01 rad, seed {SEED}), {gtxt}\n"
              "1 Hz sinusoids: f amplitudes (0.1, 0.5, 0.2) m/s^2, "
              "w' amplitudes (10, 5, 5) rad/s^2")


def _validity(layout: Layout, meta: dict) -> ValidityFigure:
    """Monte-Carlo vs first order as the errors grow (both magnitudes scaled by k), gravity on.

    Independent seeds per scale (SEED + index), so the ratios are independent estimates.
    """
    st = with_gravity(sinusoidal_states(steps=50))
    scales = np.array([0.1, 0.3, 1.0, 3.0, 10.0, 20.0, 40.0, 80.0])
    res = {"linear": ([], [], []), "angular": ([], [], [])}
    for idx, k in enumerate(scales):
        err = ErrorModel(position=1e-3 * k, axis=0.01 * k)
        r = monte_carlo(layout, MODEL, err, st, samples=4000, rng=SEED + idx)
        fo = first_order(layout, MODEL, err, st)
        for key, m, se, f in (("linear", r.rms_linear, r.rms_linear_se, fo.rms_linear),
                              ("angular", r.rms_angular, r.rms_angular_se, fo.rms_angular)):
            res[key][0].append(m)
            res[key][1].append(se)
            res[key][2].append(f)
    meta["first_order_validity"] = {"scale": scales.tolist(), "samples": 4000, "seeds": f"{SEED} + index",
                                    **{f"{k}_{n}": v[i] for k, v in res.items()
                                       for i, n in enumerate(("mc_rms", "mc_rms_se", "first_order_rms"))}}
    curves = {"p'' [m/s^2]": tuple(np.array(x) for x in res["linear"]),
              "w' [rad/s^2]": tuple(np.array(x) for x in res["angular"])}
    return ValidityFigure(
        "sensitivity_first_order_validity", scales, curves,
        title="Monte-Carlo vs first order as the installation errors grow: paper layout, "
              "model 9, 1 Hz sinusoids + gravity (+z)\nuniform errors k x (1 mm, 0.01 rad), "
              f"4000 samples per point, seeds {SEED}+i",
        xlabel="error scale k (1 = the paper's 1 mm, 0.01 rad)", ylabel="RMS estimate error")


def _rounded(obj: Any) -> Any:
    """Floats to 6 significant digits."""
    if isinstance(obj, float):
        return float(f"{obj:.6g}")
    if isinstance(obj, dict):
        return {k: _rounded(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_rounded(v) for v in obj]
    return obj


def run(paper: Layout, wang: Layout) -> PaperFiguresResult:
    """Compute the data of the paper's Fig. 2-6 reproductions and the first-order validity plot.

    Parameters
    ----------
    paper : Layout
        The paper's Table I layout (``paper-spherical-12``), a = 35 mm.
    wang : Layout
        The reference layout of Fig. 6 (``wang-edges-12``, a guess of ref. [20]'s geometry).

    Returns
    -------
    PaperFiguresResult
        Figures in file order and the summary numbers (deterministic: every draw is seeded from SEED).
    """
    meta: dict = {"seed": SEED, "model": MODEL, "errors": "uniform, delta_r = 1 mm, delta_theta = 0.01 rad",
                  "gravity": GRAVITY_TEXT, "axis_error_frame": "alpha about the mounting normal r^ "
                  "(in the sensitive-axis plane), beta tilting toward r^ (out of it)"}
    figures = [_fig2(paper, meta), _fig3(paper, meta), _fig4(paper, meta)]
    for grav in (False, True):
        figures.append(_six_axis(paper, meta, fig_no=5, grav=grav, key="fig5" + ("_gravity" if grav else ""),
                                 title_name="paper layout (Table I)"))
        figures.append(_six_axis(wang, meta, fig_no=6, grav=grav, key="fig6" + ("_gravity" if grav else ""),
                                 title_name="wang-edges-12 (a GUESS of ref. [20]'s layout)"))
    figures.append(_validity(paper, meta))
    # one realisation is anecdotal: the expected (first-order) RMS over the error distribution compares
    meta["expected_rms_first_order"] = {
        lay.name: {("gravity_on" if g else "gravity_off"): {
            "rms_linear": first_order(lay, MODEL, ErrorModel(), _one_period(g)).rms_linear,
            "rms_angular": first_order(lay, MODEL, ErrorModel(), _one_period(g)).rms_angular}
            for g in (False, True)}
        for lay in (paper, wang)}
    return PaperFiguresResult(figures=tuple(figures), summary=meta)
