"""What the pilot perceives: semicircular canals, otoliths, thresholds, and a cueing score.

**Models** (per axis, the same for the three axes; aircraft body axes, SI):

- *semicircular canals*, angular rate in, perceived rate out:
  ``H_scc(s) = tau_c s / (tau_c s + 1) * tau_a s / (tau_a s + 1)``, the canal's high-pass
  and its adaptation, with ``tau_c = 5.7 s`` and ``tau_a = 80 s``: the "SCC time constant"
  and "SCC adaptation time constant" of Rader, Oman & Merfeld, J Neurophysiol 102:2232-2244
  (2009), Table 4. (The same form with 5.73 s and 80 s is used elsewhere; the
  per-axis variants of other authors are not used.)
- *otoliths*, specific force in, perceived specific force out:
  ``H_oto(s) = (tau_n s + 1) / ((tau_l s + 1)(tau_s s + 1))`` with ``tau_n = 13.2 s``,
  ``tau_l = 5.33 s``, ``tau_s = 0.66 s``: the Young-Meiry form as given, with gain
  ``K = 0.4``, in Murgovski's thesis ("Vehicle modelling and washout filter tuning for the
  Chalmers Vehicle Simulator", Chalmers, 2007) and implementations that follow it. Only these
  SECONDARY sources were read; the primary (Young & Meiry 1968) was not. The gain is set to 1
  here (unit steady-state gain), so the perceived force is in m/s² and the thresholds apply
  to it; aircraft and simulator pass through the same model, so the gain cancels in every
  comparison but the thresholds.

Both act on the deviation from rest: ``f - (0, 0, -g)`` and ``omega``. They are discretised
exactly by a first-order hold (:mod:`hexamodel.cueing.discretisation`) and start in steady
state for the first sample.

**Thresholds** (:class:`PerceptionParameters`; applied to the perceived signals):

- yaw rate 0.71 °/s: the high-frequency plateau of the yaw-rotation threshold fitted by
  Grabherr et al., Exp Brain Res 186:677-681 (2008) (abstract read);
- roll and pitch rate 3.0 and 3.6 °/s, surge/sway 0.17 m/s², heave 0.28 m/s²: the values
  usually quoted from Reid & Nahon, UTIAS Report 307 (1985). NOT VERIFIED: the report was
  not read; replace them when checked.

**Score** (:func:`score_cues`), per axis ``f_x, f_y, f_z, p, q, r`` of the perceived aircraft
signal ``a`` and the perceived cue ``c``: ``rms`` of ``c - a``; Pearson ``correlation``
(NaN, not defined, where ``a`` or ``c`` is no signal, as below);
``delay_s``, the lag of ``c`` behind ``a`` that maximises their cross-correlation (within
``max_delay``; NaN, not defined, where the pilot cannot feel ``a``: ``|a|`` never above the
axis's threshold over the scored samples, e.g. the AH-1S lift-off's yaw rate, whose best
match the search answered at its bound; and where ``a`` or ``c`` is no signal: its range
under :data:`NO_SIGNAL` times the threshold, e.g. a constant, whose mean subtracted leaves
round-off); ``false_cue_s``, how long ``c`` is above
its threshold while ``a`` is below it or of the other sign. ``total`` is the mean over the
six axes of ``rms / max(RMS(a), threshold)``: 0 for perfect cues, about 1 for no motion at
all (a fixed base), lower is better.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields

import numpy as np

from hexamodel import _validate
from hexamodel._compiled import batch as _batch
from hexamodel.cueing.discretisation import first_order_hold

#: The six axes of the score: specific force x, y, z and the body rates p, q, r.
AXES = ("f_x", "f_y", "f_z", "p", "q", "r")


@dataclass(frozen=True)
class PerceptionParameters:
    """Time constants [s] and thresholds (m/s², rad/s) of the perception model.

    Parameters
    ----------
    canal_time_constant, canal_adaptation : float
        ``tau_c``, ``tau_a`` of the canals [s], > 0 (Rader et al. 2009, Table 4).
    otolith_lead, otolith_long, otolith_short : float
        ``tau_n``, ``tau_l``, ``tau_s`` of the otoliths [s], > 0 (secondary sources).
    threshold_x, threshold_y, threshold_z : float
        Specific-force thresholds [m/s²], > 0 (Reid & Nahon 1985 as quoted, unverified).
    threshold_p, threshold_q, threshold_r : float
        Rate thresholds [rad/s], > 0 (roll, pitch: Reid & Nahon as quoted, unverified; yaw:
        Grabherr et al. 2008).
    """

    canal_time_constant: float = 5.7
    canal_adaptation: float = 80.0
    otolith_lead: float = 13.2
    otolith_long: float = 5.33
    otolith_short: float = 0.66
    threshold_x: float = 0.17
    threshold_y: float = 0.17
    threshold_z: float = 0.28
    threshold_p: float = math.radians(3.0)
    threshold_q: float = math.radians(3.6)
    threshold_r: float = math.radians(0.71)

    def __post_init__(self) -> None:
        for item in fields(self):
            object.__setattr__(self, item.name,
                               _validate.positive(f"perception.{item.name}",
                                                  getattr(self, item.name)))

    @property
    def thresholds(self) -> np.ndarray:
        """(6,) in :data:`AXES` order."""
        return np.array([self.threshold_x, self.threshold_y, self.threshold_z,
                         self.threshold_p, self.threshold_q, self.threshold_r])


def _second_order(b1: float, b0: float, a1: float, a0: float, direct: float):
    """``direct + (b1 s + b0) / (s^2 + a1 s + a0)`` as (A, B, C, D) of one channel."""
    return (np.array([[0.0, 1.0], [-a0, -a1]]), np.array([[0.0], [1.0]]),
            np.array([[b0, b1]]), direct)


def _channels(p: PerceptionParameters):
    tc, ta = p.canal_time_constant, p.canal_adaptation
    a1, a0 = 1.0 / tc + 1.0 / ta, 1.0 / (tc * ta)
    canal = _second_order(-a1, -a0, a1, a0, 1.0)       # s^2 / (s^2 + a1 s + a0)
    tn, tl, ts = p.otolith_lead, p.otolith_long, p.otolith_short
    otolith = _second_order(tn / (tl * ts), 1.0 / (tl * ts), (tl + ts) / (tl * ts),
                            1.0 / (tl * ts), 0.0)
    return otolith, canal


def _filter(system, u: np.ndarray, dt: float, lib=None) -> np.ndarray:
    """One SISO channel over (T, 3) inputs, three axes at once, from steady state (the loop
    over samples in C with ``lib``, the compiled batch core)."""
    A, B, C, D = system
    Phi, Gamma0, Gamma1 = first_order_hold(A, B, dt)
    x = -np.linalg.solve(A, B) @ u[:1]                 # (2, 3): steady state for u[0]
    if lib is not None:
        return _batch.second_order_filter(lib, Phi, Gamma0[:, 0], Gamma1[:, 0], C[0], D, x, u)
    y = np.empty_like(u)
    y[0] = C @ x + D * u[0]
    for k in range(1, u.shape[0]):
        x = Phi @ x + Gamma0 @ u[k - 1:k] + Gamma1 @ (u[k:k + 1] - u[k - 1:k])
        y[k] = C @ x + D * u[k]
    return y


@dataclass(frozen=True)
class Perceived:
    """Perceived motion, time first.

    Attributes
    ----------
    specific_force : (T, 3)
        Perceived deviation of the specific force from rest [m/s²], aircraft axes.
    angular_rate : (T, 3)
        Perceived body rates [rad/s].
    """

    specific_force: np.ndarray
    angular_rate: np.ndarray

    def stacked(self) -> np.ndarray:
        """(T, 6) in :data:`AXES` order."""
        return np.concatenate([self.specific_force, self.angular_rate], axis=-1)

    def window(self, first: int) -> Perceived:
        """The samples from index ``first`` on: a window perceived after its run-in."""
        return Perceived(self.specific_force[first:], self.angular_rate[first:])


def perceive(specific_force: np.ndarray, angular_rate: np.ndarray, dt: float,
             gravity: float, parameters: PerceptionParameters | None = None, *,
             compiled: bool | None = None) -> Perceived:
    """What the otoliths and canals make of a motion.

    Parameters
    ----------
    specific_force, angular_rate : array_like, shape (T, 3)
        At the head, aircraft body axes [m/s²], [rad/s]; evenly sampled, time first.
    dt : float
        Sampling step [s].
    gravity : float
        [m/s²]: rest is ``(0, 0, -gravity)``.
    parameters : PerceptionParameters, optional
    compiled : bool, optional
        None (default): the filters' loop over samples in compiled code where the C step
        library builds, else numpy; True: compiled or
        :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference).

    Returns
    -------
    Perceived
    """
    p = PerceptionParameters() if parameters is None else parameters
    force = np.asarray(specific_force, dtype=float)
    rate = np.asarray(angular_rate, dtype=float)
    if force.ndim != 2 or force.shape[1:] != (3,) or rate.shape != force.shape:
        raise ValueError(f"specific_force and angular_rate must both have shape (T, 3), got "
                         f"{force.shape} and {rate.shape}")
    if force.shape[0] < 1:
        raise ValueError("perceive: no samples")
    dt = _validate.positive("dt", dt)
    otolith, canal = _channels(p)
    rest = np.array([0.0, 0.0, -_validate.non_negative("gravity", gravity)])
    lib = _batch.library(compiled)
    return Perceived(_filter(otolith, force - rest, dt, lib), _filter(canal, rate, dt, lib))


@dataclass(frozen=True)
class AxisScore:
    """How well one axis is cued (see the module docstring); units of the axis, seconds
    (``correlation`` NaN where either signal is none; ``delay_s`` NaN there too and where the
    aircraft's signal stays within its threshold)."""

    rms: float
    correlation: float
    delay_s: float
    false_cue_s: float


@dataclass(frozen=True)
class CueScore:
    """The score of a cueing run: ``total``, one :class:`AxisScore` per axis and each axis's
    normalised error ``rms / max(RMS(a), threshold)`` (``total`` is their mean)."""

    total: float
    axes: dict[str, AxisScore]
    normalised: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """``{"total": float, "axes": {"f_x": {"rms": ..., ...}, ...}}`` (plain types; a
        correlation or delay not defined, NaN, is ``None``: JSON's null)."""
        return {"total": self.total, "axes": {
            name: {key: None if isinstance(value, float) and math.isnan(value) else value
                   for key, value in asdict(score).items()}
            for name, score in self.axes.items()}}


#: A signal whose range (max - min) is at most this fraction of its axis's threshold is no
#: signal: its correlation and delay are not defined (NaN). Far below anything perceived,
#: far above round-off.
NO_SIGNAL = 1e-9


def _correlation(a: np.ndarray, c: np.ndarray, threshold: float) -> float:
    """Pearson's correlation of ``a`` and ``c``; NaN where either's range is at most
    :data:`NO_SIGNAL` ``* threshold`` (no signal: a zero or round-off standard deviation)."""
    floor = NO_SIGNAL * threshold
    if a.size < 2 or np.ptp(a) <= floor or np.ptp(c) <= floor:
        return math.nan
    a0, c0 = a - a.mean(), c - c.mean()
    return float(np.mean(a0 * c0) / (np.std(a) * np.std(c)))


def _delay(a: np.ndarray, c: np.ndarray, dt: float, max_delay: float,
           threshold: float) -> float:
    """The lag of ``c`` behind ``a`` [s] maximising their cross-correlation, within
    ``max_delay``; NaN where ``|a|`` stays within ``threshold`` (nothing the pilot feels to
    be late for) or either's range is at most :data:`NO_SIGNAL` ``* threshold`` (no signal)."""
    floor = NO_SIGNAL * threshold
    if (a.size < 2 or np.max(np.abs(a)) <= threshold or np.ptp(a) <= floor
            or np.ptp(c) <= floor):
        return math.nan
    lags = int(max_delay / dt)
    a0, c0 = a - a.mean(), c - c.mean()
    n = a0.size
    if lags < 1:
        return 0.0  # the only lag searched
    size = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.rfft(c0, size) * np.conj(np.fft.rfft(a0, size))
    cross = np.fft.irfft(spectrum, size)
    # cross[m] = sum_t c(t + m) a(t): a positive m is c lagging behind a
    candidates = np.concatenate([cross[size - lags:], cross[:lags + 1]])
    return float((np.argmax(candidates) - lags) * dt)


def score_cues(aircraft: Perceived, cue: Perceived, dt: float,
               parameters: PerceptionParameters | None = None,
               max_delay: float = 1.0) -> CueScore:
    """Compare the perceived cues with the perceived aircraft motion, axis by axis.

    Parameters
    ----------
    aircraft, cue : Perceived
        From :func:`perceive`, the same length.
    dt : float
        Sampling step [s].
    parameters : PerceptionParameters, optional
        For the thresholds.
    max_delay : float
        Largest delay searched [s], >= 0.

    Returns
    -------
    CueScore
    """
    p = PerceptionParameters() if parameters is None else parameters
    dt = _validate.positive("dt", dt)
    max_delay = _validate.non_negative("max_delay", max_delay)
    a, c = aircraft.stacked(), cue.stacked()
    if a.shape != c.shape:
        raise ValueError(f"aircraft and cue must have the same shape, got {a.shape} and "
                         f"{c.shape}")
    thresholds = p.thresholds
    axes, normalised = {}, {}
    for i, name in enumerate(AXES):
        ai, ci = a[:, i], c[:, i]
        rms = float(np.sqrt(np.mean((ci - ai) ** 2)))
        felt = np.abs(ci) > thresholds[i]
        false = felt & ((np.abs(ai) < thresholds[i]) | (np.sign(ci) != np.sign(ai)))
        axes[name] = AxisScore(rms, _correlation(ai, ci, thresholds[i]),
                               _delay(ai, ci, dt, max_delay, thresholds[i]),
                               float(np.count_nonzero(false) * dt))
        # (a Python float either way: a numpy threshold was written into comparison.csv
        # as np.float64(...))
        normalised[name] = rms / max(float(np.sqrt(np.mean(ai**2))), float(thresholds[i]))
    return CueScore(float(np.mean(list(normalised.values()))), axes, normalised)


def state_space(parameters: PerceptionParameters | None = None):
    """The continuous state-space models ``(A, B, C, D)`` of one axis of each organ.

    The same systems :func:`perceive` discretises (its input is the deviation from rest), for
    a caller that builds them into a model of its own (the MPC's perceived-cue tracking).

    Parameters
    ----------
    parameters : PerceptionParameters, optional

    Returns
    -------
    otolith, canal : tuple
        Each ``(A (2, 2), B (2, 1), C (1, 2), D float)``: specific force [m/s²] in, perceived
        specific force out (otoliths); angular rate [rad/s] in, perceived rate out (canals).
    """
    p = PerceptionParameters() if parameters is None else parameters
    return tuple(tuple(np.array(m, dtype=float) if i < 3 else float(m)
                       for i, m in enumerate(system)) for system in _channels(p))
