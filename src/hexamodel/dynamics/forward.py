"""Forward dynamics: the platform's motion under given actuator forces, fixed-step.

The equations of motion with the legs (:mod:`hexamodel.dynamics.legs`) are

    M(q) q'' + C(q, q') q' + G(q) = J(q)^T (tau - f_friction(l')),

with ``tau`` the actuator forces (+ = pushing) and ``f_friction`` the actuators' friction.
:func:`pose_accelerations` solves them for ``q''``; :func:`step` advances the state by one
step of fixed size and :func:`integrate` repeats it. Two methods:

- ``"rk4"`` (default): the classical fourth-order Runge-Kutta method, four evaluations of
  ``q''`` a step, global error O(dt⁴);
- ``"semi_implicit_euler"``: ``q'_{n+1} = q'_n + dt q''_n``, ``q_{n+1} = q_n + dt q'_{n+1}``,
  one evaluation a step, first order; it is symplectic when the mass matrix is constant and,
  with this mildly pose-dependent one, its energy error still oscillates without drifting
  (tested), which makes it the usual choice of hard real-time loops.

Fixed steps suit real-time use: each evaluation is one batched 6x6 solve and nothing
iterates, so the cost of a step is known in advance. The forces
come from a function of time and state, ``forces(t, pose, pose_rate) -> (..., 6)``, evaluated
at every Runge-Kutta stage (a continuous-time control law; a sampled controller can hold its
output between calls). Every function works on a batch of independent runs, shape (..., 6).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import pose_array
from hexamodel._compiled import batch as _batch
from hexamodel.dynamics import payload as payload_dynamics
from hexamodel.dynamics.friction import friction_forces
from hexamodel.dynamics.legs import _leg_mass_matrix, generalized_forces
from hexamodel.kinematics.platform_motion import platform_motion

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

#: ``forces(t, pose, pose_rate) -> actuator forces``: all arrays (..., 6), SI, + = pushing.
ForceLaw = Callable[[float, np.ndarray, np.ndarray], np.ndarray]

#: The fixed-step methods of :func:`step`.
METHODS = ("rk4", "semi_implicit_euler")


def pose_accelerations(
    platform: Platform,
    pose: np.ndarray,
    pose_rate: np.ndarray,
    forces: np.ndarray,
    *,
    legs: bool = True,
    friction: bool = True,
    compiled: bool | None = None,
) -> np.ndarray:
    """``q''`` from the equations of motion, given the actuator forces.

    Parameters
    ----------
    pose, pose_rate : array_like, shape (..., 6)
        Absolute pose [m, rad] and its rate [m/s, rad/s].
    forces : array_like, shape (..., 6)
        Actuator forces ``tau`` [N], positive when pushing.
    legs, friction : bool
        Include the legs' mass and the actuators' friction, as in
        :func:`hexamodel.dynamics.legs.inverse_dynamics` (of which this is the inverse).
    compiled : bool, optional
        None (default): the compiled batch core where it builds, else numpy; True: compiled
        or :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Pose accelerations [m/s², rad/s²].
    """
    pose = pose_array(pose)
    rate = pose_array(pose_rate, "pose_rate")
    forces = pose_array(forces, "forces")
    lib = _batch.library(compiled)
    if lib is not None:
        try:
            return _batch.pose_accelerations(lib, platform, pose, rate, forces, legs,
                                             friction)
        except _batch.Refused:   # an exactly singular mass matrix: numpy raises
            pass
    pose, rate, forces = np.broadcast_arrays(pose, rate, forces)
    motion = platform_motion(platform, pose, rate, np.zeros_like(pose))
    bias = generalized_forces(platform, motion, legs=legs)
    net = forces
    if friction:
        net = forces - friction_forces(platform.actuator, motion.leg_velocities)
    rhs = np.einsum("...ji,...j->...i", motion.jacobian, net) - bias
    M = _mass_matrix(platform, pose, motion, legs)
    return np.linalg.solve(M, rhs[..., None])[..., 0]


def _mass_matrix(platform, pose, motion, legs):
    M = payload_dynamics.payload_mass_matrix(platform, pose)
    if legs:
        geometry = motion.legs
        M = M + _leg_mass_matrix(platform, geometry.arms, geometry.lengths,
                                 geometry.directions, motion.rate_matrix)
    return M


def step(
    platform: Platform,
    forces: ForceLaw,
    time: float,
    pose: np.ndarray,
    pose_rate: np.ndarray,
    dt: float,
    *,
    method: str = "rk4",
    legs: bool = True,
    friction: bool = True,
    initial_forces: np.ndarray | None = None,
    compiled: bool | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One fixed step of the state ``(q, q')``.

    Parameters
    ----------
    forces : callable
        ``forces(t, pose, pose_rate) -> (..., 6)`` actuator forces [N].
    time : float
        Time at the start of the step [s].
    pose, pose_rate : array_like, shape (..., 6)
        State at ``time``.
    dt : float
        Step [s].
    method : {"rk4", "semi_implicit_euler"}
        See the module docstring.
    initial_forces : array_like, shape (..., 6), optional
        ``forces(time, pose, pose_rate)`` if the caller has it already (saves one call).
    compiled : bool, optional
        For :func:`pose_accelerations` (the force law is called as it is).

    Returns
    -------
    pose, pose_rate : numpy.ndarray, shape (..., 6)
        State at ``time + dt``.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")

    def derivative(t, q, qd, tau=None):
        tau = forces(t, q, qd) if tau is None else tau
        return qd, pose_accelerations(platform, q, qd, tau, legs=legs, friction=friction,
                                      compiled=compiled)

    q, qd = np.asarray(pose, dtype=float), np.asarray(pose_rate, dtype=float)
    if method == "semi_implicit_euler":
        qd = qd + dt * derivative(time, q, qd, initial_forces)[1]
        return q + dt * qd, qd
    half = 0.5 * dt
    k1q, k1v = derivative(time, q, qd, initial_forces)
    k2q, k2v = derivative(time + half, q + half * k1q, qd + half * k1v)
    k3q, k3v = derivative(time + half, q + half * k2q, qd + half * k2v)
    k4q, k4v = derivative(time + dt, q + dt * k3q, qd + dt * k3v)
    sixth = dt / 6.0
    return (q + sixth * (k1q + 2.0 * k2q + 2.0 * k3q + k4q),
            qd + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v))


@dataclass(frozen=True)
class ForwardDynamicsResult:
    """What :func:`integrate` computed.

    Attributes
    ----------
    time : (T,)
        Sample times [s], ``t0 + n dt``.
    pose, pose_rate : (T, ..., 6)
        State at each sample (absolute pose [m, rad], rate [m/s, rad/s]).
    forces : (T, ..., 6)
        Actuator forces [N] the force law gave at each sample's state.
    finite : bool
        False if the state became NaN or infinite (for example at a singular pose); the
        arrays then hold NaN from that sample on.
    """

    time: np.ndarray
    pose: np.ndarray
    pose_rate: np.ndarray
    forces: np.ndarray
    finite: bool

    def leg_lengths(self, platform: Platform) -> np.ndarray:
        """Leg lengths along the run [m], shape (T, ..., 6)."""
        return platform.inverse_kinematics(self.pose)


def integrate(
    platform: Platform,
    forces: ForceLaw,
    pose: np.ndarray,
    pose_rate: np.ndarray,
    duration: float,
    dt: float,
    *,
    t0: float = 0.0,
    method: str = "rk4",
    legs: bool = True,
    friction: bool = True,
    compiled: bool | None = None,
) -> ForwardDynamicsResult:
    """Integrate the equations of motion with fixed steps.

    Parameters
    ----------
    forces : callable
        ``forces(t, pose, pose_rate) -> (..., 6)`` actuator forces [N] (a controller, or a
        function of time alone for open-loop forces).
    pose, pose_rate : array_like, shape (..., 6)
        Initial absolute pose and rate; a batch (N, 6) integrates N runs at once.
    duration, dt : float
        Length of the run and the step [s]; ``round(duration / dt)`` steps are taken.
    t0 : float
        Initial time [s].
    method : {"rk4", "semi_implicit_euler"}
        The fixed-step method (module docstring).
    legs, friction : bool
        Plant model: include the legs' mass, the actuators' friction.
    compiled : bool, optional
        For :func:`pose_accelerations` (the force law is called as it is).

    Returns
    -------
    ForwardDynamicsResult
    """
    if not dt > 0 or not np.isfinite(dt):
        raise ValueError(f"dt must be positive and finite, got {dt}")
    if not duration >= 0 or not np.isfinite(duration):
        raise ValueError(f"duration must be non-negative and finite, got {duration}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    q = pose_array(pose).copy()
    qd = pose_array(pose_rate, "pose_rate")
    q, qd = (np.array(a) for a in np.broadcast_arrays(q, qd))
    steps = int(round(duration / dt))
    time = t0 + dt * np.arange(steps + 1)
    poses = np.full((steps + 1,) + q.shape, np.nan)
    rates = np.full_like(poses, np.nan)
    applied = np.full_like(poses, np.nan)
    finite = True
    for n in range(steps + 1):
        poses[n], rates[n] = q, qd
        applied[n] = forces(time[n], q, qd)
        if n == steps:
            break
        with np.errstate(all="ignore"):
            try:
                q, qd = step(platform, forces, time[n], q, qd, dt, method=method, legs=legs,
                             friction=friction, initial_forces=applied[n], compiled=compiled)
            except np.linalg.LinAlgError:
                finite = False
                break
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            finite = False
            break
    return ForwardDynamicsResult(time, poses, rates, applied, finite)
