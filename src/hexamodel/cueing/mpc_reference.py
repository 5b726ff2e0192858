"""What the MPC tracks: the aircraft's motion predicted over the horizon, and what is perceived.

numpy only (no CasADi): :mod:`hexamodel.cueing.mpc` calls these once per sample.

**Prediction** (:func:`predict`) of the aircraft's motion, scaled by the MPC's own gains, at
the times ``tau`` ahead (s):

- ``"hold"``: today's value held, ``r(tau) = r(0)``;
- ``"decay"``: today's deviation from rest decays exponentially, ``r(tau) = rest + (r(0) -
  rest) exp(-tau / T)`` (``T`` per kind: specific force, angular rate), what a piloted
  flight allows: a manoeuvre's force and rate do not last, and the pilot returns toward
  1 g and level flight;
- ``"extrapolate"``: today's deviation carried on by its rate of change, then decaying like
  ``"decay"``'s, ``r(tau) = rest + (d + d' T_e (1 - exp(-tau / T_e))) exp(-tau / T)`` with
  ``d = r(0) - rest`` and ``d'`` its rate now (:class:`RateFilter`, from past samples only):
  the deviation is expected to go on changing as it changes now, the change itself fading
  over ``T_e`` (per axis; at most ``d' T_e`` more, ``d' tau`` for ``tau << T_e``), and the
  whole to return to rest over ``T``. ``T_e = 0`` on an axis, or a rate of zero, is
  ``"decay"`` exactly;
- ``"preview"``: the known future of a recorded or replayed flight, linearly interpolated
  between its samples and held past its end (the upper bound of what prediction can give).

**Rate** (:class:`RateFilter`): ``"extrapolate"``'s ``d'``, a first-order filtered derivative
per axis of the reference's deviation from rest, ``y' = (x' - y) / T_d`` (``T_d =
extrapolation_filter_time``), discretised exactly for an input linear between samples, ``y_k
= a y_(k-1) + (1 - a) (x_k - x_(k-1)) / dt`` with ``a = exp(-dt / T_d)``; it starts at zero
(steady state) and follows a ramp of slope ``c`` as ``c (1 - a^k)``: causal, a sample's rate
depends on that sample and the ones before it only.

**Onset** (:class:`OnsetFilter`): before it is predicted, the reference's specific force may
pass a first-order high-pass per axis, ``y' = -y / T + x'`` on the deviation from rest
(``T = onset_time_force``; 0 leaves the axis as flown). What it keeps is the onset of a force:
a vertical force that lasts longer than the stroke can follow is then not chased to the
stroke's end and braked there (a false cue of the other sign), and a force held is washed out
at the rate the filter sets. Held, the filter's input gives ``y(tau) = y(0) exp(-tau / T)``:
``"decay"`` with the same time constant predicts exactly that. It is discretised exactly for
an input linear between samples (first-order hold), ``y_k = a y_(k-1) + b (x_k - x_(k-1))``
with ``a = exp(-dt / T)``, ``b = T (1 - a) / dt``, and starts in steady state (output 0: a
force already there at the first sample is not an onset).

**Perception** (:class:`PerceptionState`): the otolith and canal filters of
:mod:`hexamodel.cueing.perception`, advanced one sample at a time exactly as
:func:`~hexamodel.cueing.perception.perceive` advances them (first-order hold at the sampling
step, steady state for the first sample), so that the MPC knows where the pilot's perception of
the cues and of the aircraft stands when it plans the next ones.
"""

from __future__ import annotations

import math

import numpy as np

from hexamodel.cueing.discretisation import first_order_hold
from hexamodel.cueing.perception import PerceptionParameters, state_space

#: Prediction modes of the reference.
PREDICTIONS = ("hold", "decay", "extrapolate", "preview")


def predict(mode: str, now: np.ndarray, rest: np.ndarray, tau: np.ndarray,
            time_constant: np.ndarray, dt: float,
            preview: np.ndarray | None = None, rate: np.ndarray | None = None,
            extrapolation_time: np.ndarray | None = None) -> np.ndarray:
    """The reference at ``tau`` ahead.

    Parameters
    ----------
    mode : {"hold", "decay", "extrapolate", "preview"}
    now : (6,)
        Today's scaled reference ``[f_x, f_y, f_z, p, q, r]``.
    rest : (6,)
        Its value at rest ``[0, 0, -g, 0, 0, 0]``.
    tau : (N,)
        Times ahead [s], >= 0.
    time_constant : (6,)
        ``"decay"``'s and ``"extrapolate"``'s time constants ``T`` [s], > 0.
    dt : float
        ``preview``'s sampling step [s].
    preview : (M, 6), optional
        ``"preview"``: the scaled reference at the next ``M`` samples (``dt``, ``2 dt``, ...
        ahead); with ``M = 0`` today's value is held.
    rate : (6,), optional
        ``"extrapolate"``: the rate of change of the reference now, ``d'`` [unit/s]
        (:class:`RateFilter`).
    extrapolation_time : (6,), optional
        ``"extrapolate"``: ``T_e`` per axis [s], >= 0 (0: that axis decays as ``"decay"``).

    Returns
    -------
    (N, 6)
    """
    tau = np.asarray(tau, dtype=float)
    if mode == "hold":
        return np.tile(now, (tau.size, 1))
    if mode == "decay":
        return rest + (now - rest) * np.exp(-tau[:, None] / time_constant)
    if mode == "extrapolate":
        if rate is None or extrapolation_time is None:
            raise ValueError('prediction "extrapolate" needs the rate and the extrapolation '
                             'times')
        T_e = np.asarray(extrapolation_time, dtype=float)
        # T_e (1 - exp(-tau / T_e)), 0 where T_e = 0 (expm1: exact for small tau / T_e)
        safe = np.where(T_e > 0.0, T_e, 1.0)
        carried = np.where(T_e > 0.0, -safe * np.expm1(-tau[:, None] / safe), 0.0)
        deviation = (now - rest) + np.asarray(rate, dtype=float) * carried
        return rest + deviation * np.exp(-tau[:, None] / time_constant)
    if mode != "preview":
        raise ValueError(f"prediction must be one of {PREDICTIONS}, got {mode!r}")
    if preview is None:
        raise ValueError('prediction "preview" needs the future of the flight (run() has it; '
                         'step() takes preview=)')
    samples = np.vstack([now[None, :], np.asarray(preview, dtype=float).reshape(-1, 6)])
    position = np.clip(tau / dt, 0.0, samples.shape[0] - 1.0)
    below = np.floor(position).astype(int)
    above = np.minimum(below + 1, samples.shape[0] - 1)
    weight = (position - below)[:, None]
    return (1.0 - weight) * samples[below] + weight * samples[above]


class _SampledFilter:
    """A filter advanced one sample at a time: discretised again only when the step changes."""

    dt: float | None = None

    def set_step(self, dt: float) -> None:
        """Discretise at ``dt`` (the next update spans ``dt``)."""
        if dt != self.dt:
            self.dt = dt
            self._discretise(dt)

    def _discretise(self, dt: float) -> None:
        raise NotImplementedError

    def reset(self) -> None:
        raise NotImplementedError


class OnsetFilter(_SampledFilter):
    """The first-order high-pass of the **Onset** paragraph, three axes, one sample at a time.

    Parameters
    ----------
    time_constant : (3,)
        ``T`` per axis [s], >= 0; 0: the axis passes unchanged.
    dt : float
        Sampling step [s], > 0.
    """

    def __init__(self, time_constant, dt: float) -> None:
        self.time_constant = np.asarray(time_constant, dtype=float).reshape(3)
        self.active = self.time_constant > 0.0
        self.set_step(dt)
        self.reset()

    def _discretise(self, dt: float) -> None:
        T = np.where(self.active, self.time_constant, 1.0)
        self._a = np.where(self.active, np.exp(-dt / T), 0.0)
        self._b = np.where(self.active, T * (1.0 - self._a) / dt, 1.0)
        self._ahead: dict[int, np.ndarray] = {}

    def reset(self) -> None:
        """Before the first sample."""
        self._input: np.ndarray | None = None
        self._output = np.zeros(3)

    def update(self, deviation: np.ndarray) -> np.ndarray:
        """The filtered deviation (3,) of this sample, whose deviation from rest (3,) is
        ``deviation``."""
        x = np.asarray(deviation, dtype=float)
        if self._input is None:
            self._input = x.copy()
        y = self._a * self._output + self._b * (x - self._input)
        self._output = np.where(self.active, y, x)
        self._input = x.copy()
        return self._output.copy()

    def ahead(self, deviation: np.ndarray) -> np.ndarray:
        """The filter's output over the next samples (M, 3), whose deviations are
        ``deviation`` (M, 3), from the current state, which is left unchanged."""
        x = np.asarray(deviation, dtype=float).reshape(-1, 3)
        M = x.shape[0]
        if M == 0 or self._input is None:
            return x.copy() if self._input is None else x[:0].copy()
        toeplitz, powers = self._lower(M)                   # (3, M, M), (M, 3)
        steps = np.diff(np.vstack([self._input[None, :], x]), axis=0)   # (M, 3)
        # y_j = a^j y_0 + b sum_{i<=j} a^(j-i) dx_i
        y = powers * self._output + self._b * np.einsum("aji,ia->ja", toeplitz, steps)
        return np.where(self.active, y, x)

    def _lower(self, M: int) -> tuple[np.ndarray, np.ndarray]:
        """``a^(j-i)`` for ``j >= i`` (else 0) per axis, and ``a^j`` for j = 1..M."""
        if M not in self._ahead:
            lag = np.arange(M)[:, None] - np.arange(M)[None, :]
            toeplitz = np.where(lag >= 0, self._a[:, None, None] ** np.maximum(lag, 0), 0.0)
            self._ahead[M] = (toeplitz, self._a[None, :] ** np.arange(1, M + 1)[:, None])
        return self._ahead[M]


class RateFilter(_SampledFilter):
    """The filtered derivative of the **Rate** paragraph, six axes, one sample at a time.

    Parameters
    ----------
    time_constant : float
        ``T_d`` [s], > 0.
    dt : float
        Sampling step [s], > 0.
    """

    def __init__(self, time_constant: float, dt: float) -> None:
        self.time_constant = float(time_constant)
        self.set_step(dt)
        self.reset()

    def _discretise(self, dt: float) -> None:
        self._a = math.exp(-dt / self.time_constant)
        self._b = (1.0 - self._a) / dt

    def reset(self) -> None:
        """Before the first sample."""
        self._input: np.ndarray | None = None
        self.rate = np.zeros(6)

    def update(self, deviation: np.ndarray) -> np.ndarray:
        """The rate (6,) at this sample, whose deviation from rest (6,) is ``deviation``."""
        x = np.asarray(deviation, dtype=float)
        if self._input is None:
            self._input = x.copy()
        self.rate = self._a * self.rate + self._b * (x - self._input)
        self._input = x.copy()
        return self.rate.copy()


class PerceptionState(_SampledFilter):
    """Otolith (force axes) and canal (rate axes) filter states, one sample at a time.

    Parameters
    ----------
    dt : float
        Sampling step [s].
    parameters : PerceptionParameters, optional

    Attributes
    ----------
    state : (6, 2)
        Per axis ``f_x, f_y, f_z, p, q, r`` the two filter states (zero before the first
        sample).
    """

    def __init__(self, dt: float, parameters: PerceptionParameters | None = None) -> None:
        self.systems = state_space(parameters)
        otolith, canal = self.systems
        self._A = np.array([otolith[0]] * 3 + [canal[0]] * 3)          # (6, 2, 2)
        self._B = np.array([otolith[1][:, 0]] * 3 + [canal[1][:, 0]] * 3)  # (6, 2)
        self._C = np.array([otolith[2][0]] * 3 + [canal[2][0]] * 3)    # (6, 2)
        self._D = np.array([otolith[3]] * 3 + [canal[3]] * 3)           # (6,)
        self.set_step(dt)
        self.reset()

    def _discretise(self, dt: float) -> None:
        holds = [first_order_hold(A, B[:, None], dt) for A, B in zip(self._A, self._B,
                                                                     strict=True)]
        self._Phi = np.array([h[0] for h in holds])
        self._Gamma0 = np.array([h[1][:, 0] for h in holds])
        self._Gamma1 = np.array([h[2][:, 0] for h in holds])

    def reset(self) -> None:
        """Before the first sample."""
        self.state = np.zeros((6, 2))
        self._input: np.ndarray | None = None

    def coasted(self) -> np.ndarray:
        """(6, 2): the state one step on with the input held at the last sample's (zero-order
        hold; the state itself before the first sample)."""
        if self._input is None:
            return self.state.copy()
        return (np.einsum("aij,aj->ai", self._Phi, self.state)
                + self._Gamma0 * self._input[:, None])

    def update(self, deviation: np.ndarray) -> np.ndarray:
        """Advance to the sample whose input (deviation from rest, (6,)) is ``deviation``;
        returns the perceived signal (6,), :func:`perceive`'s at that sample."""
        u = np.asarray(deviation, dtype=float)
        if self._input is None:
            # steady state for the first input: A x + B u = 0
            self.state = -np.linalg.solve(self._A, (self._B * u[:, None])[..., None])[..., 0]
        else:
            self.state = (np.einsum("aij,aj->ai", self._Phi, self.state)
                          + self._Gamma0 * self._input[:, None]
                          + self._Gamma1 * (u - self._input)[:, None])
        self._input = u.copy()
        return self.output(self.state, u)

    def output(self, state: np.ndarray, deviation: np.ndarray) -> np.ndarray:
        """``C x + D u`` per axis, (6,)."""
        return np.einsum("ai,ai->a", self._C, state) + self._D * deviation
