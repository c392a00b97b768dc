"""Fault detection and isolation with the parity (GLR) test, fault injection and reconfiguration.

Pure numerics (numpy, scipy.stats); no I/O.

With white reading noise of standard deviation sigma, y = V^T A ~ N(b v_i, sigma^2 I_p) (V the parity
basis, :mod:`layout_opt.redundancy.parity`). Detection: |y|^2 / sigma^2 > chi2_p^-1(1 - P_FA)
(false-alarm rate P_FA exactly, under a correct model). The detection probability of a fault b in
sensor i is 1 - F_ncx2(threshold; p, (b |v_i| / sigma)^2). Isolation: the GLR of "fault in sensor j of
unknown size" is (v_j^T y)^2 / (|v_j|^2 sigma^2); the isolated sensor is the arg max over the
detectable sensors. Once a sensor is isolated it is excluded (latched) and the unknowns are decoded
from the remaining N - 1 readings.

The excitation is one type, :class:`Motion` (constant plus sinusoid, gravity = standard gravity
9.80665 m/s^2 along body z); :func:`named_motion` gives the command line's three excitations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from ..model import DEFAULT_RTOL, Layout, decoder, specific_force_field
from ..model.indices import G0
from .failures import remove_sensors
from .parity import DETECT_TOL, _spec, parity_analysis

__all__ = [
    "FDI_LIMIT",
    "MOTIONS",
    "Motion",
    "ParityTest",
    "FaultSimulation",
    "detection_probability",
    "simulate_fdi",
    "clean_readings",
    "motion_arrays",
    "named_motion",
    "check_fdi_size",
]

FDI_LIMIT = 20_000_000  # simulated readings (sensors x runs x samples x sensors) held in memory at once
MOTIONS = ("sinusoid", "constant", "paper")

@dataclass(frozen=True)
class ParityTest:
    """Parity-space GLR test for single faults.

    Parameters
    ----------
    basis : ndarray, shape (N, p)
        Orthonormal parity basis V (``parity_basis``), p >= 1.
    sigma : float
        Reading noise standard deviation [m/s^2].
    false_alarm : float
        Design false-alarm probability per sample, in (0, 1).
    detectable : ndarray of bool, shape (N,)
        Sensors that may be isolated (default |v_i| > DETECT_TOL).
    """

    basis: np.ndarray
    sigma: float
    false_alarm: float
    detectable: np.ndarray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        v = np.array(self.basis, dtype=float)
        if v.ndim != 2 or v.shape[1] < 1:
            raise ValueError(f"the parity space is empty (shape {v.shape}): no redundancy, no detection")
        if not (math.isfinite(self.sigma) and self.sigma > 0):
            raise ValueError(f"sigma must be a positive noise level [m/s^2], got {self.sigma!r}")
        if not 0 < self.false_alarm < 1:
            raise ValueError(f"false_alarm must lie in (0, 1), got {self.false_alarm!r}")
        norms = np.linalg.norm(v, axis=1)
        det = norms > DETECT_TOL if self.detectable is None else np.asarray(self.detectable, dtype=bool)
        v.setflags(write=False)
        object.__setattr__(self, "basis", v)
        object.__setattr__(self, "detectable", det)
        object.__setattr__(self, "sigma", float(self.sigma))

    @property
    def dof(self) -> int:
        return int(self.basis.shape[1])

    @property
    def threshold(self) -> float:
        """chi2_p^-1(1 - P_FA): the alarm level of |y|^2 / sigma^2."""
        return float(stats.chi2.isf(self.false_alarm, self.dof))

    def statistics(self, readings: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Detection statistic, alarm and isolated sensor for readings of shape (..., N) [m/s^2].

        Returns
        -------
        d : ndarray, shape (...)
            |V^T A|^2 / sigma^2 (chi2_p under no fault).
        alarm : ndarray of bool, shape (...)
            d > threshold.
        isolated : ndarray of int, shape (...)
            arg max_i over detectable sensors of (v_i^T y)^2 / |v_i|^2.
        """
        y = np.asarray(readings, dtype=float) @ self.basis  # (..., p)
        d = np.sum(y**2, axis=-1) / self.sigma**2
        v = self.basis
        norms2 = np.sum(v**2, axis=1)
        g = (y @ v.T) ** 2 / np.where(self.detectable, norms2, 1.0)  # (..., N) GLR per sensor (x sigma^2)
        g = np.where(self.detectable, g, -np.inf)
        return d, d > self.threshold, np.argmax(g, axis=-1)


def detection_probability(norm: float | np.ndarray, fault: float, *, sigma: float, dof: int,
                          false_alarm: float) -> np.ndarray:
    """Per-sample probability that |y|^2/sigma^2 exceeds the threshold with a fault ``fault`` [m/s^2]
    in a sensor of parity norm ``norm``: 1 - F_ncx2(chi2_p^-1(1 - P_FA); p, (fault |v_i| / sigma)^2)."""
    thr = stats.chi2.isf(false_alarm, dof)
    lam = (np.asarray(norm, dtype=float) * fault / sigma) ** 2
    return stats.ncx2.sf(thr, dof, np.maximum(lam, 1e-300))


@dataclass(frozen=True)
class Motion:
    """A rigid-body excitation, sampled at ``rate`` [Hz]: constant plus sinusoid.

    w(t) = w0 + w1 sin(2 pi freq t + phase) [rad/s], alpha = w' = 2 pi freq w1 cos(2 pi freq t + phase)
    [rad/s^2], f(t) = g + a1 sin(2 pi freq t) [m/s^2] (f = p'' + g, gravity ``g`` fixed in the body;
    default standard gravity 9.80665 m/s^2 along +z). ``w1 = a1 = 0`` gives constant motion;
    :meth:`paper` the paper's 1 Hz excitation.
    """

    w0: tuple[float, float, float] = (0.5, -0.3, 0.8)
    w1: tuple[float, float, float] = (1.0, 0.5, -0.7)
    a1: tuple[float, float, float] = (2.0, -1.0, 0.5)
    g: tuple[float, float, float] = (0.0, 0.0, G0)
    freq: float = 2.0
    rate: float = 200.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        for name in ("w0", "w1", "a1", "g"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3 or not all(map(math.isfinite, v)):
                raise ValueError(f"{name} must be three finite numbers, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        if not (self.freq >= 0 and self.rate > 0):
            raise ValueError(f"freq must be >= 0 and rate > 0 [Hz], got {self.freq}, {self.rate}")
        if not math.isfinite(self.phase):
            raise ValueError(f"phase must be finite [rad], got {self.phase!r}")

    @classmethod
    def paper(cls, samples: int, *, frequency: float = 1.0) -> Motion:
        """The paper's time-domain excitation (Section III), one period in ``samples`` steps, with gravity.

        f = A_f sin(2 pi nu t) + g, alpha = A_a sin(2 pi nu t), w = A_a (1 - cos(2 pi nu t)) / (2 pi nu),
        A_f = (0.1, 0.5, 0.2) m/s^2, A_a = (10, 5, 5) rad/s^2, nu = 1 Hz, t = 0, 1/(nu S), ... (the
        excitation of :func:`layout_opt.sensitivity.sinusoidal_states`, here with standard gravity):
        w1 = A_a / (2 pi nu), w0 = w1, phase = -pi/2.
        """
        if int(samples) < 1 or not (math.isfinite(frequency) and frequency > 0):
            raise ValueError(f"need samples >= 1 and frequency > 0, got {samples}, {frequency}")
        w1 = tuple(x / (2 * math.pi * frequency) for x in (10.0, 5.0, 5.0))
        return cls(w0=w1, w1=w1, a1=(0.1, 0.5, 0.2), freq=frequency, rate=frequency * int(samples),
                   phase=-math.pi / 2)

    def sample(self, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """f, alpha, w at t = 0, 1/rate, ...; each shape (samples, 3)."""
        t = np.arange(samples) / self.rate
        ph = 2 * math.pi * self.freq * t
        sn = np.sin(ph)[:, None]
        sr, cr = (sn, np.cos(ph)[:, None]) if self.phase == 0 else (np.sin(ph + self.phase)[:, None],
                                                                    np.cos(ph + self.phase)[:, None])
        w = np.array(self.w0) + np.array(self.w1) * sr
        alpha = 2 * math.pi * self.freq * np.array(self.w1) * cr
        f = np.array(self.g) + np.array(self.a1) * sn
        return f, alpha, w


def named_motion(name: str, samples: int) -> Motion:
    """The excitation of ``layout-opt redundancy --fdi --motion NAME``.

    "sinusoid": ``Motion()`` (2 Hz rate and force sinusoids about a constant rate, gravity, 200 Hz);
    "constant": constant rate and gravity; "paper": :meth:`Motion.paper` with ``samples`` steps.
    """
    if name == "sinusoid":
        return Motion()
    if name == "constant":
        return Motion(w1=(0.0, 0.0, 0.0), a1=(0.0, 0.0, 0.0))
    if name == "paper":
        return Motion.paper(samples)
    raise ValueError(f"motion: expected one of {', '.join(MOTIONS)}, got {name!r}")


def check_fdi_size(n: int, trials: int, samples: int) -> None:
    """Raise ValueError when the simulation would hold more than :data:`FDI_LIMIT` readings at once."""
    size = n**2 * trials * samples
    if size > FDI_LIMIT:
        raise ValueError(f"the FDI simulation with N = {n}: N^2 x trials x samples = {size:.3g} readings is "
                         f"too many (limit {FDI_LIMIT:.0e}); lower the trials or samples")


def motion_arrays(motion, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """f [m/s^2], alpha [rad/s^2], w [rad/s], each (T, 3), from a :class:`Motion` (sampled ``samples``
    times) or from any states object with ``specific_force``, ``angular_acceleration`` and
    ``angular_velocity`` arrays of shape (S, 3) (e.g. :class:`layout_opt.sensitivity.MotionStates`;
    then T = S and ``samples`` is ignored)."""
    if hasattr(motion, "sample"):
        return motion.sample(samples)
    try:
        arrs = [np.atleast_2d(np.asarray(getattr(motion, k), dtype=float))
                for k in ("specific_force", "angular_acceleration", "angular_velocity")]
    except AttributeError:
        raise TypeError(f"motion must be a Motion or motion states, got {type(motion).__name__}") from None
    if any(a.ndim != 2 or a.shape[1] != 3 or a.shape[0] != arrs[0].shape[0] for a in arrs):
        raise ValueError(f"motion states must be three (S, 3) arrays, got {[a.shape for a in arrs]}")
    return arrs[0], arrs[1], arrs[2]


def clean_readings(layout: Layout, model: str, motion, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Exact readings A_i(t) = u_i . s(r_i, t) [m/s^2], shape (T, N), and truth (f, alpha), (T, 6).

    ``motion``: see :func:`motion_arrays`. For model "6" (rate terms known from elsewhere) the known
    term u_i . w x (w x r_i) is subtracted, as that model's user would.
    """
    f, alpha, w = motion_arrays(motion, samples)
    r = layout.positions
    s = specific_force_field(r, f[:, None, :], alpha[:, None, :], w[:, None, :])  # (T, N, 3)
    a = np.einsum("tni,ni->tn", s, layout.axes)
    if str(model) == "6":
        cen = np.cross(w[:, None, :], np.cross(w[:, None, :], r))
        a = a - np.einsum("tni,ni->tn", cen, layout.axes)
    return a, np.concatenate([f, alpha], axis=1)


@dataclass(frozen=True)
class FaultSimulation:
    """Monte-Carlo of the parity test with injected faults, and reconfiguration.

    Rates are per sample. Arrays indexed [sensor] are for a fault injected in that sensor.

    Attributes
    ----------
    kind : {"bias", "step"}
        "bias": offset ``fault`` on every sample; "step": offset from a random onset sample on.
    fault : float
        Fault size [m/s^2].
    sigma, false_alarm, threshold, dof : as in :class:`ParityTest`.
    false_alarm_rate : float
        Alarm rate on fault-free samples (fault-free runs and, for steps, samples before the onset).
    detection_rate : ndarray, shape (N,)
        Alarm rate on faulty samples.
    detection_expected : ndarray, shape (N,)
        The analytic per-sample detection probability (:func:`detection_probability`).
    isolation_rate : ndarray, shape (N,)
        Among alarmed faulty samples, the fraction isolated to the faulty sensor.
    group_isolation_rate : ndarray, shape (N,)
        ... to the faulty sensor or one indistinguishable from it.
    first_alarm_delay : ndarray, shape (N,)
        Mean number of samples from the fault onset to the first alarm (over runs that alarm).
    error_f_healthy, error_f_faulty, error_f_reconfigured : ndarray, shape (N,)
        RMS |f_hat - f| [m/s^2] on the faulty samples: no fault, fault without FDI, fault with
        FDI (latched exclusion of the sensor isolated at the first alarm, then decoding from the rest).
    error_a_healthy, error_a_faulty, error_a_reconfigured : ndarray, shape (N,)
        The same for alpha [rad/s^2].
    trials, samples, seed : run size and seed.
    """

    model: str
    kind: str
    fault: float
    sigma: float
    false_alarm: float
    threshold: float
    dof: int
    model_valid: bool
    false_alarm_rate: float
    detection_rate: np.ndarray
    detection_expected: np.ndarray
    isolation_rate: np.ndarray
    group_isolation_rate: np.ndarray
    first_alarm_delay: np.ndarray
    error_f_healthy: np.ndarray
    error_f_faulty: np.ndarray
    error_f_reconfigured: np.ndarray
    error_a_healthy: np.ndarray
    error_a_faulty: np.ndarray
    error_a_reconfigured: np.ndarray
    trials: int
    samples: int
    seed: int | None


def _exclusion_decoders(layout: Layout, model: str, rtol: float) -> np.ndarray:
    """D_(-i) embedded in N columns (zero column i): shape (N, 6, N), physical units."""
    n = layout.n
    out = np.zeros((n, 6, n))
    for i in range(n):
        keep = [j for j in range(n) if j != i]
        out[i][:, keep] = decoder(remove_sensors(layout, [i]), model, rtol=rtol)[:6]
    return out


def simulate_fdi(
    layout: Layout,
    model: str,
    *,
    kind: str = "bias",
    fault: float | None = None,
    sigma: float = 1e-3,
    false_alarm: float = 1e-3,
    motion=None,
    trials: int = 100,
    samples: int = 40,
    rng: np.random.Generator | int | None = 0,
    rtol: float = DEFAULT_RTOL,
) -> FaultSimulation:
    """Inject a fault of size ``fault`` [m/s^2] into each sensor in turn and run the parity test.

    Readings are exact kinematics (:func:`clean_readings`) plus white Gaussian noise sigma [m/s^2]
    plus the fault. Vectorised over sensors x trials x samples.

    Parameters
    ----------
    layout : Layout
        N accelerometers: positions (N, 3) [m], unit axes (N, 3).
    model : {"6", "9", "11", "12"}
        The decoding model of the parity test.
    kind : {"bias", "step"}
        A constant bias from the start, or a step at a random onset.
    fault : float, optional
        Fault size [m/s^2]; default 6 sigma.
    sigma : float
        Reading noise standard deviation [m/s^2].
    false_alarm : float
        False-alarm probability per run that sets the chi-square threshold of the test.
    motion : Motion or motion states, optional
        The excitation (default ``Motion()``); see :func:`motion_arrays` (the sensitivity module's
        ``MotionStates`` work too, and then fix the number of samples).
    trials, samples : int
        Runs per faulty sensor (and fault-free runs), samples per run.
    rng : Generator, int or None
        Noise and step onsets.
    rtol : float
        Rank tolerance of the observation matrix.

    Returns
    -------
    FaultSimulation
        The chi-square threshold and its degrees of freedom, the false-alarm rate of the fault-free runs,
        per faulty sensor (N,) the detection, isolation and group-isolation rates and the first-alarm delay
        [samples], and the RMS errors of f [m/s^2] and alpha [rad/s^2] healthy, faulty and after
        reconfiguration.
    """
    spec = _spec(model)
    if kind not in ("bias", "step"):
        raise ValueError(f"kind must be 'bias' or 'step', got {kind!r}")
    if trials < 1 or samples < 2:
        raise ValueError(f"need trials >= 1 and samples >= 2, got {trials}, {samples}")
    fault = 6.0 * sigma if fault is None else float(fault)
    motion = Motion() if motion is None else motion
    a0, truth = clean_readings(layout, spec.name, motion, samples)  # (T, N), (T, 6)
    samples = a0.shape[0]
    if samples < 2:
        raise ValueError(f"need at least 2 motion samples, got {samples}")
    gen = np.random.default_rng(rng)
    seed = rng if isinstance(rng, int) else None
    par = parity_analysis(layout, spec.name, rtol=rtol)
    test = ParityTest(par.basis, sigma, false_alarm, np.array(par.detectable))
    n = layout.n
    d_full = decoder(layout, spec.name, rtol=rtol)[:6]  # (6, N)
    d_ex = _exclusion_decoders(layout, spec.name, rtol)  # (N, 6, N)

    # Fault-free runs: readings (K, T, N).
    noise0 = sigma * gen.standard_normal((trials, samples, n))
    _, alarm0, _ = test.statistics(a0 + noise0)

    # Faulty runs: (N faulty sensor, K, T, N readings).
    noise = sigma * gen.standard_normal((n, trials, samples, n))
    if kind == "bias":
        onset = np.zeros((n, trials), dtype=int)
    else:
        onset = gen.integers(1, samples, size=(n, trials))
    active = np.arange(samples)[None, None, :] >= onset[:, :, None]  # (N, K, T)
    healthy = a0 + noise
    faulty = healthy + fault * active[..., None] * np.eye(n)[:, None, None, :]
    _, alarm, iso = test.statistics(faulty)

    fa_samples = alarm0.sum() + (alarm & ~active).sum()
    fa_total = alarm0.size + (~active).sum()
    det_rate = _masked_mean(alarm, active)
    sensor = np.arange(n)[:, None, None]
    hit = alarm & active
    iso_ok = _masked_mean(iso == sensor, hit)
    group_of = np.arange(n)
    for g in par.groups:
        group_of[list(g)] = g[0]
    iso_grp = _masked_mean(group_of[iso] == group_of[sensor], hit)

    # Latched reconfiguration: from the first alarm on, exclude the sensor isolated at that alarm.
    any_alarm = alarm.any(axis=2)
    first = np.where(any_alarm, np.argmax(alarm, axis=2), samples)  # (N, K)
    latched = np.take_along_axis(iso, np.minimum(first, samples - 1)[..., None], axis=2)[..., 0]
    delay = np.where(any_alarm & (first >= onset), first - onset, np.nan)
    with np.errstate(invalid="ignore"):
        mean_delay = np.array([np.nanmean(x) if np.any(np.isfinite(x)) else np.nan for x in delay])

    est_healthy = healthy @ d_full.T  # (N, K, T, 6)
    est_faulty = faulty @ d_full.T
    est_ex = np.einsum("skcn,sktn->sktc", d_ex[latched], faulty)
    use_ex = np.arange(samples)[None, None, :] >= first[:, :, None]
    est_rec = np.where(use_ex[..., None], est_ex, est_faulty)

    def rms(est: np.ndarray, cols: slice) -> np.ndarray:
        e2 = np.sum((est[..., cols] - truth[None, None, :, cols]) ** 2, axis=-1)
        return np.sqrt(_masked_mean(e2, active))

    f_, a_ = slice(0, 3), slice(3, 6)
    return FaultSimulation(
        model=spec.name, kind=kind, fault=fault, sigma=float(sigma), false_alarm=float(false_alarm),
        threshold=test.threshold, dof=test.dof, model_valid=par.model_valid,
        false_alarm_rate=float(fa_samples / fa_total),
        detection_rate=det_rate,
        detection_expected=detection_probability(par.norms, fault, sigma=sigma, dof=test.dof,
                                                 false_alarm=false_alarm),
        isolation_rate=iso_ok, group_isolation_rate=iso_grp, first_alarm_delay=mean_delay,
        error_f_healthy=rms(est_healthy, f_), error_f_faulty=rms(est_faulty, f_),
        error_f_reconfigured=rms(est_rec, f_),
        error_a_healthy=rms(est_healthy, a_), error_a_faulty=rms(est_faulty, a_),
        error_a_reconfigured=rms(est_rec, a_),
        trials=int(trials), samples=int(samples), seed=seed,
    )


def _masked_mean(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean of x over the last two axes where mask holds (nan where nothing is masked in)."""
    num = np.sum(np.where(mask, x, 0), axis=(-2, -1))
    den = np.sum(mask, axis=(-2, -1))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.maximum(den, 1), np.nan)

