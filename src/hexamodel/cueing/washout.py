"""The classical washout (Reid & Nahon), linearised, as a filter stepped sample by sample.

From the specific force ``f`` at the pilot and the body rates ``p, q, r`` (aircraft body axes,
SI) to the platform's pose, velocity and acceleration relative to neutral:

- **translation**: ``a = K_f (f_p - (0, 0, g))`` (``f_p`` in the platform frame, gravity
  removed) through ``W(s) = s^2 / (s^2 + 2 zeta w s + w^2) * s / (s + w_r)`` and integrated
  twice: position ``W / s^2``, which returns to neutral under any sustained input;
- **tilt coordination**: the pitch and roll at which gravity stands in for the scaled
  specific force, ``theta = -asin(K_x f_x / g)``, ``phi = asin(K_y f_y / (g cos theta))``
  (platform angles, ``f`` in the platform frame), the horizontal force first shortened in its
  own direction to ``g sin(tilt_limit)`` so that the combined tilt (the cab's z axis from the
  vertical) stays within the tilt limit, then rate-limited per axis,
  then smoothed by ``w_t^2 / (s^2 + 2 zeta_t w_t s + w_t^2)`` (``zeta_t >= 1``, so the
  smoothing never outruns the rate limit and the tilt's angular acceleration stays finite);
- **rotation**: ``K_w w_p`` through ``s^2 / (s^2 + 2 zeta w s + w^2)`` and integrated once
  (Euler-angle rates = body rates: the small-angle form), so a sustained rate washes out.

Roll and pitch are the sums of the rotational and tilt channels. The translational channel
works in the neutral platform axes (no rotation of ``f`` by the platform's attitude): the
linear form of the algorithm, whose frequency response is that of the filters above.

**Discretisation**: exact first-order hold (matrix exponential of the whole linear
state-space, :mod:`hexamodel.cueing.discretisation`): the state at each sample is the
continuous filter's
for an input linear between samples, stable at every step. The rotational channels'
angular acceleration uses the slope of that input, ``(u_k - u_{k-1}) / h``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hexamodel import _validate
from hexamodel.constants import STANDARD_GRAVITY
from hexamodel.cueing.aircraft import body_to_platform
from hexamodel.cueing.discretisation import first_order_hold
from hexamodel.model.washout_parameters import WashoutParameters

_TRANS, _ROT, _TILT = 0, 9, 15  # first state of each group
_STATES, _INPUTS = 19, 8
#: Sample steps within this relative difference share one discretisation (exact first-order
#: hold): a host whose step drifts in its last bits does not recompute the matrix exponentials
#: every sample; the matrices then differ by about ``|A| dt`` times this (below 1e-11
#: relative). The C cueing (``hexa_cueing.c``, ``HEXA_FOH_TOLERANCE``) uses the same.
DISCRETISATION_TOLERANCE = 1e-9


@dataclass(frozen=True)
class WashoutOutput:
    """Platform motion commanded by the washout, relative to the neutral pose.

    Attributes
    ----------
    pose, velocity, acceleration : (..., 6)
        ``[x, y, z, roll, pitch, yaw]`` and its first and second time derivatives
        (m, rad; m/s, rad/s; m/s², rad/s²; Euler-angle rates).
    """

    pose: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


def _continuous(p: WashoutParameters):
    """``A, B`` and the output matrices of the linear part (see the module docstring)."""
    A = np.zeros((_STATES, _STATES))
    B = np.zeros((_STATES, _INPUTS))
    Cp, Cv, Ca = (np.zeros((6, _STATES)) for _ in range(3))
    Dv, Da, Ea = (np.zeros((6, _INPUTS)) for _ in range(3))
    for i, axis in enumerate("xyz"):
        w, zeta = getattr(p, f"break_{axis}"), getattr(p, f"damping_{axis}")
        wr = getattr(p, f"return_{axis}")
        a2, a1, a0 = 2 * zeta * w + wr, w * w + 2 * zeta * w * wr, w * w * wr
        s = _TRANS + 3 * i
        A[s, s + 1] = A[s + 1, s + 2] = 1.0
        A[s + 2, s:s + 3] = (-a0, -a1, -a2)
        B[s + 2, i] = 1.0
        Cp[i, s + 1] = 1.0                      # s / d(s)
        Cv[i, s + 2] = 1.0                      # s^2 / d(s)
        Ca[i, s:s + 3] = (-a0, -a1, -a2)        # s^3 / d(s) = 1 - (...) / d(s)
        Da[i, i] = 1.0
    for j, axis in enumerate(("roll", "pitch", "yaw")):
        w, zeta = getattr(p, f"break_{axis}"), getattr(p, f"damping_{axis}")
        s = _ROT + 2 * j
        A[s, s + 1] = 1.0
        A[s + 1, s:s + 2] = (-w * w, -2 * zeta * w)
        B[s + 1, 3 + j] = 1.0
        Cp[3 + j, s + 1] = 1.0                  # s / d(s)
        Cv[3 + j, s:s + 2] = (-w * w, -2 * zeta * w)
        Dv[3 + j, 3 + j] = 1.0                  # s^2 / d(s)
        # s^3 / d(s): d/dt of the rate = -w^2 angle - 2 zeta w rate + du/dt
        Ca[3 + j] = -w * w * Cp[3 + j] - 2 * zeta * w * Cv[3 + j]
        Da[3 + j] = -2 * zeta * w * Dv[3 + j]
        Ea[3 + j, 3 + j] = 1.0
    w, zeta = p.tilt_break, p.tilt_damping
    for k in range(2):                          # tilt roll, tilt pitch
        s = _TILT + 2 * k
        A[s, s + 1] = 1.0
        A[s + 1, s:s + 2] = (-w * w, -2 * zeta * w)
        B[s + 1, 6 + k] = w * w
        Cp[3 + k, s] = Cv[3 + k, s + 1] = 1.0
        Ca[3 + k, s:s + 2] = (-w * w, -2 * zeta * w)
        Da[3 + k, 6 + k] = w * w
    return A, B, (Cp, Cv, Dv, Ca, Da, Ea)


class WashoutFilter:
    """The classical washout as a stateful filter with a fixed (changeable) sampling step.

    Parameters
    ----------
    parameters : WashoutParameters, optional
        Default :class:`WashoutParameters()`.
    dt : float
        Sampling step [s], > 0; :meth:`step` may change it between samples.
    gravity : float
        [m/s²], >= 0 (0 disables tilt coordination).

    Notes
    -----
    The filter starts at rest: platform at neutral, aircraft at rest and level
    (``f = (0, 0, -g)``, no rotation), one step before the first sample (so the input ramps
    from rest to the first sample over one step). :meth:`step` takes one sample and returns
    the command at that sample; :meth:`run` takes a whole time series (time first) and gives
    exactly what stepping through it gives.
    """

    def __init__(self, parameters: WashoutParameters | None = None, dt: float = 0.01,
                 gravity: float = STANDARD_GRAVITY) -> None:
        self.parameters = WashoutParameters() if parameters is None else parameters
        if not isinstance(self.parameters, WashoutParameters):
            raise ValueError("parameters must be a WashoutParameters")
        self.gravity = _validate.non_negative("gravity", gravity)
        p = self.parameters
        self._A, self._B, self._outputs = _continuous(p)
        self._force_gain = np.array([p.gain_x, p.gain_y, p.gain_z])
        self._rate_gain = np.array([p.gain_roll, p.gain_pitch, p.gain_yaw])
        self._rest = np.array([0.0, 0.0, self.gravity])
        self._discrete: dict[float, tuple[np.ndarray, ...]] = {}
        self.dt = _validate.positive("dt", dt)
        self.reset()

    def reset(self) -> None:
        """Back to rest at neutral."""
        self._state = np.zeros(_STATES)
        self._input = np.zeros(_INPUTS)
        self._tilt = np.zeros(2)

    def _matrices(self, dt: float) -> tuple[np.ndarray, ...]:
        for step, matrices in self._discrete.items():  # a step drifting in its last bits
            if abs(step - dt) <= DISCRETISATION_TOLERANCE * dt:
                return matrices
        if len(self._discrete) > 16:
            self._discrete.clear()
        self._discrete[dt] = first_order_hold(self._A, self._B, dt)
        return self._discrete[dt]

    def _tilt_target(self, force: np.ndarray) -> np.ndarray:
        """Platform ``[roll, pitch]`` at which gravity gives the scaled force's x and y.

        The horizontal force ``(f_x, f_y)`` is first shortened, keeping its direction, to at
        most ``g sin(tilt_limit)``: the combined tilt (the angle between the cab's z axis and
        the vertical, ``acos(cos roll cos pitch)``) then stays within ``tilt_limit``. Then
        ``pitch = -asin(f_x / g)`` and ``roll = asin(f_y / (g cos pitch))`` (clipped to
        [-1, 1]); with no gravity there is no tilt.
        """
        g = self.gravity
        if g == 0.0:
            return np.zeros(2)
        fx, fy = float(force[0]), float(force[1])
        h = math.hypot(fx, fy)
        bound = g * math.sin(self.parameters.tilt_limit)
        if h > bound:
            fx, fy = fx * bound / h, fy * bound / h
        pitch = -math.asin(fx / g)
        roll = math.asin(min(1.0, max(-1.0, fy / (g * math.cos(pitch)))))
        return np.array([roll, pitch])

    def step(self, specific_force: np.ndarray, angular_rate: np.ndarray,
             dt: float | None = None) -> WashoutOutput:
        """Take one sample and return the command at its time.

        Parameters
        ----------
        specific_force : array_like, shape (3,)
            ``f = a - g`` at the pilot, aircraft body axes [m/s²].
        angular_rate : array_like, shape (3,)
            ``p, q, r`` [rad/s].
        dt : float, optional
            Time since the previous sample [s] (default: the current :attr:`dt`, which it
            then replaces).

        Returns
        -------
        WashoutOutput
            Arrays of shape (6,).
        """
        if dt is not None:
            self.dt = _validate.positive("dt", dt)
        force = body_to_platform(specific_force)
        rate = body_to_platform(angular_rate)
        if force.shape != (3,) or rate.shape != (3,):
            raise ValueError("specific_force and angular_rate must have shape (3,)")
        scaled = self._force_gain * force
        limit = self.parameters.tilt_rate_limit * self.dt
        self._tilt = self._tilt + np.clip(self._tilt_target(scaled) - self._tilt, -limit, limit)
        u = np.concatenate([scaled - self._force_gain * self._rest, self._rate_gain * rate,
                            self._tilt])
        Phi, Gamma0, Gamma1 = self._matrices(self.dt)
        self._state = Phi @ self._state + Gamma0 @ self._input + Gamma1 @ (u - self._input)
        slope = (u - self._input) / self.dt
        self._input = u
        x = self._state
        Cp, Cv, Dv, Ca, Da, Ea = self._outputs
        return WashoutOutput(Cp @ x, Cv @ x + Dv @ u, Ca @ x + Da @ u + Ea @ slope)

    def run(self, specific_force: np.ndarray, angular_rate: np.ndarray) -> WashoutOutput:
        """Filter a whole time series at the step :attr:`dt`, continuing from the state.

        The filter is recursive (and the tilt's rate limit nonlinear), so this loops over
        the samples; it is :meth:`step` applied in turn.

        Parameters
        ----------
        specific_force, angular_rate : array_like, shape (T, 3)
            As for :meth:`step`, time first.

        Returns
        -------
        WashoutOutput
            Arrays of shape (T, 6).
        """
        force = np.asarray(specific_force, dtype=float)
        rate = np.asarray(angular_rate, dtype=float)
        if force.ndim != 2 or force.shape[1] != 3 or rate.shape != force.shape:
            raise ValueError(
                f"specific_force and angular_rate must both have shape (T, 3), got "
                f"{force.shape} and {rate.shape}"
            )
        out = np.empty((3, force.shape[0], 6))
        for k in range(force.shape[0]):
            sample = self.step(force[k], rate[k])
            out[0, k], out[1, k], out[2, k] = sample.pose, sample.velocity, sample.acceleration
        return WashoutOutput(out[0], out[1], out[2])
