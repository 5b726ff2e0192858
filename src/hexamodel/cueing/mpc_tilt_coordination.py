"""The MPC's tilt coordination: a cost that steers the cab's roll and pitch toward the tilt
whose gravity gives the reference's sustained surge and sway force.

The MPC has no tilt channel of its own (gravity comes in through the cab's attitude), so its
tracker gives a sustained surge or sway force with the stroke and the tilt together and hands
the force over between them: while the stroke returns to the middle, the tilt swings to make
up for the return's force, at the tilt-rate limit (on a held step of 1 m/s² the cab tilts
1.18 times as far as the force needs, and back). The pilot feels each swing as a rotation.
A classical washout's tilt follows a low-pass of the force instead. This cost adds

    1/2 w sum_k h_k |theta_k - theta*_k|^2

to the MPC's objective, over the horizon's intervals ``k`` (``h_k`` long) at their
midpoints, where ``theta = (roll, pitch)`` is the plan's tilt relative to neutral and
``theta*`` the *coordinated tilt*: the tilt whose gravity gives the reference's surge and
sway force beyond rest after a first-order low-pass ``y' = (x - y) / T``, the filter carried
sample by sample and run on over the horizon through the reference's prediction, each angle
clipped to a limit (the controller's: a tenth inside its tilt rows' bound). The angles are
linear in the plan's controls, so the cost is exactly quadratic in them: no linearisation and
no new unknowns in the QP. The stroke keeps the onsets (the force the low-pass has not
reached) and the tilt moves once, as far as the force needs.

Numbers only: the controller (:mod:`hexamodel.cueing.mpc`) keeps a :class:`TiltCoordination`
and adds :func:`tilt_cost` to its QP.
"""

from __future__ import annotations

import math

import numpy as np


def tilt_of(force: np.ndarray, gravity: float, limit: float) -> np.ndarray:
    """``(..., 2)`` roll and pitch [rad] whose gravity gives the surge and sway specific
    force ``force`` (..., 2) [m/s²] beyond rest (aircraft body axes, x forward, y right):
    ``f_x = -g sin(pitch)``, ``f_y = -g cos(pitch) sin(roll)`` (the cue at rest, the cab
    tilted; nose up is felt as a push back into the seat). Each angle clipped to
    ``[-limit, limit]`` [rad]; the roll is the one that gives the sway force at the clipped
    pitch (the pitch the cab will hold: with the unclipped one, a surge force near ``g``
    would ask for a roll toward 90 degrees)."""
    force = np.asarray(force, dtype=float)
    pitch = np.clip(-np.arcsin(np.clip(force[..., 0] / gravity, -1.0, 1.0)), -limit, limit)
    roll = -np.arcsin(np.clip(force[..., 1] / (gravity * np.cos(pitch)), -1.0, 1.0))
    return np.stack([np.clip(roll, -limit, limit), pitch], axis=-1)


class TiltCoordination:
    """The coordinated tilt of the module docstring, one sample at a time.

    Parameters
    ----------
    time_constant : float
        ``T`` of the low-pass [s], > 0.
    dt : float
        Sampling step [s], > 0.
    gravity : float
        [m/s²].
    limit : float
        Largest roll and pitch of the coordinated tilt [rad].
    """

    def __init__(self, time_constant: float, dt: float, gravity: float, limit: float) -> None:
        self.time_constant = float(time_constant)
        self.gravity = float(gravity)
        self.limit = float(limit)
        self.set_step(dt)
        self.reset()

    def set_step(self, dt: float) -> None:
        """A new sampling step [s]."""
        self._gain = 1.0 - math.exp(-dt / self.time_constant)

    def reset(self) -> None:
        """At rest: no force held."""
        self.force = np.zeros(2)

    def update(self, deviation: np.ndarray) -> None:
        """One sample whose reference surge and sway force beyond rest is ``deviation``
        (2,) [m/s²]."""
        self.force = self.force + self._gain * (np.asarray(deviation, float)[:2] - self.force)

    def targets(self, deviation: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """``(N, 2)`` coordinated roll and pitch [rad] at the times ``tau`` (N,) [s] ahead
        (increasing), where the reference's surge and sway force beyond rest is predicted to
        be ``deviation`` (N, 2): the low-pass run on from its state, the reference held
        between the times (each interval's value from the previous time on). The state is
        left unchanged."""
        deviation = np.asarray(deviation, dtype=float)[:, :2]
        decay = np.exp(-np.diff(np.concatenate([[0.0], tau])) / self.time_constant)
        force, out = self.force, np.empty_like(deviation)
        for k, (x, a) in enumerate(zip(deviation, decay, strict=True)):
            force = x + a * (force - x)
            out[k] = force
        return tilt_of(out, self.gravity, self.limit)


def tilt_cost(H: np.ndarray, g: np.ndarray, S: np.ndarray, offset: np.ndarray,
              targets: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The QP ``1/2 U'HU + g'U`` plus ``1/2 sum weights (S U + offset - targets)^2``.

    Parameters
    ----------
    H, g : (n, n), (n,)
    S, offset : (r, n), (r,)
        The tilts at the midpoints, ``S U + offset`` [rad] (stage-major: roll, pitch).
    targets : (r,)
        The coordinated tilts [rad], likewise.
    weights : (r,)
        ``w h_k`` of each.
    """
    WS = weights[:, None] * S
    return H + S.T @ WS, g + WS.T @ (offset - targets)
