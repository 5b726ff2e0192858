"""Inverse dynamics of the payload by the principle of virtual work (seed section 3, eq. 18).

With massless legs and frictionless joints, the virtual work of the actuator forces equals that
of the payload's inertia and weight:

    J(q)^T tau = M(q) q'' + C(q, q') q' + G(q) = Q,

where ``Q = [F; E^T (r x F + N)]`` maps the Newton-Euler wrench of the payload to the pose
coordinates ``q`` (``F = m (a_c - g)``, ``N = I_w alpha + omega x I_w omega`` with the whole
inertia tensor ``I_w = R I R^T``, products of inertia included, ``r = R c``). This is the
Lagrange form derived from ``T`` and ``V`` (the docs' Conventions page), and it sidesteps the
sign slips of the seed's printed equation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import cross, pose_array
from hexamodel._arrays import matvec as _matvec
from hexamodel._compiled import batch as _batch
from hexamodel.kinematics.legs import leg_geometry, twist_jacobian_of
from hexamodel.kinematics.platform_motion import PlatformMotion, platform_motion
from hexamodel.kinematics.rotation import euler_rate_matrices, skew

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


def world_inertia(platform: Platform, rotation: np.ndarray) -> np.ndarray:
    """The payload's inertia tensor about its centre of mass in the base frame,
    ``I_w = R I R^T`` (seed eq. 17, with the products of inertia), shape (..., 3, 3) [kg m²].

    ``I`` is :attr:`hexamodel.model.parts.Payload.inertia_tensor`; without products of inertia
    it is ``R diag(Ixx, Iyy, Izz) R^T``, computed as such (bit for bit the seed's model).
    """
    payload = platform.payload
    transpose = np.swapaxes(rotation, -1, -2)
    if not np.any(payload.products):
        return (rotation * payload.inertia[..., None, :]) @ transpose
    return rotation @ payload.inertia_tensor @ transpose


def payload_wrench(platform: Platform, motion: PlatformMotion) -> np.ndarray:
    """The wrench the legs must apply to the payload, ``[F; r x F + N]``; shape (..., 6).

    ``F = m (a_c - g)`` [N] and the moment about the platform origin o [N m], both in the
    base frame (Newton-Euler of the payload).
    """
    payload = platform.payload
    rotation = motion.legs.rotation
    omega, alpha = motion.angular_velocity, motion.angular_acceleration
    r = _matvec(rotation, platform.payload_com)
    a_c = (
        motion.linear_acceleration
        + cross(alpha, r)
        + cross(omega, cross(omega, r))
    )
    gravity = np.array([0.0, 0.0, -platform.gravity])
    force = payload.mass * (a_c - gravity)
    inertia = world_inertia(platform, rotation)
    moment = _matvec(inertia, alpha) + cross(omega, _matvec(inertia, omega))
    return np.concatenate([force, cross(r, force) + moment], axis=-1)


def wrench_to_pose_coordinates(motion: PlatformMotion, wrench: np.ndarray) -> np.ndarray:
    """``[F; E^T M]``: a wrench about o as generalized forces of the pose; shape (..., 6)."""
    angular = _matvec(np.swapaxes(motion.rate_matrix, -1, -2), wrench[..., 3:])
    return np.concatenate([wrench[..., :3], angular], axis=-1)


def payload_generalized_forces(platform: Platform, motion: PlatformMotion) -> np.ndarray:
    """``Q = M q'' + C q' + G`` of the payload, from a :class:`PlatformMotion`; shape (..., 6)."""
    return wrench_to_pose_coordinates(motion, payload_wrench(platform, motion))


def payload_mass_matrix(platform: Platform, pose: np.ndarray) -> np.ndarray:
    """Payload mass matrix ``M(q)`` in pose coordinates.

    ``M = [[m I, -m [r]x E], [m E^T [r]x, E^T (I_w - m [r]x [r]x) E]]`` with ``r = R c``.

    Parameters
    ----------
    pose : array_like, shape (..., 6)

    Returns
    -------
    numpy.ndarray, shape (..., 6, 6)
        [kg, kg m, kg m²] blocks; symmetric positive definite away from ``pitch = ±90°``.
    """
    pose = pose_array(pose)
    m = platform.payload.mass
    rotation = leg_geometry(platform, pose).rotation
    E = euler_rate_matrices(pose[..., 3:])
    Et = np.swapaxes(E, -1, -2)
    r_cross = skew(_matvec(rotation, platform.payload_com))
    M = np.zeros(pose.shape[:-1] + (6, 6))
    M[..., :3, :3] = m * np.eye(3)
    M[..., :3, 3:] = -m * r_cross @ E
    M[..., 3:, :3] = m * Et @ r_cross
    M[..., 3:, 3:] = Et @ (world_inertia(platform, rotation) - m * r_cross @ r_cross) @ E
    return M


def payload_bias_forces(platform: Platform, pose: np.ndarray, pose_rate: np.ndarray) -> np.ndarray:
    """``C(q, q') q' + G(q)``: the generalized forces at zero pose acceleration; shape (..., 6)."""
    zeros = np.zeros(np.broadcast_shapes(np.shape(pose), np.shape(pose_rate)))
    motion = platform_motion(platform, pose, pose_rate, zeros)
    return payload_generalized_forces(platform, motion)


def solve_leg_forces(jacobian: np.ndarray, generalized_forces: np.ndarray) -> np.ndarray:
    """Solve ``J^T tau = Q`` for the leg forces, batched; NaN where ``J`` is singular.

    With the twist Jacobian and a wrench about o (as :func:`inverse_dynamics` does, so that
    the Euler-angle singularity at ``pitch = ±90°`` plays no part) or with the pose Jacobian
    and generalized forces of the pose (the same system wherever ``E`` is invertible).
    """
    Jt = np.swapaxes(jacobian, -1, -2)
    try:
        return np.linalg.solve(Jt, generalized_forces[..., None])[..., 0]
    except np.linalg.LinAlgError:
        # Some sample is exactly singular: solve the rest, mark those NaN.
        singular = np.linalg.matrix_rank(Jt) < 6
        safe = np.where(singular[..., None, None], np.eye(6), Jt)
        tau = np.linalg.solve(safe, generalized_forces[..., None])[..., 0]
        tau[singular] = np.nan
        return tau


def payload_inverse_dynamics(
    platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, pose_acceleration: np.ndarray,
    *, compiled: bool | None = None,
) -> np.ndarray:
    """Actuator forces for a motion of the payload (massless legs, frictionless joints).

    Parameters
    ----------
    pose, pose_rate, pose_acceleration : array_like, shape (..., 6)
        Absolute pose [m, rad], its rate [m/s, rad/s] and acceleration [m/s², rad/s²]
        (Euler-angle derivatives; the docs' Conventions page).
    compiled : bool, optional
        As in :func:`hexamodel.kinematics.legs.inverse_kinematics`.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Axial actuator forces [N], positive when a leg pushes the platform away from the base.
    """
    forces = compiled_inverse_dynamics(platform, pose, pose_rate, pose_acceleration, False,
                                       False, compiled)
    if forces is not None:
        return forces
    motion = platform_motion(platform, pose, pose_rate, pose_acceleration)
    return solve_leg_forces(twist_jacobian_of(motion.legs), payload_wrench(platform, motion))


def compiled_inverse_dynamics(platform: Platform, pose, pose_rate, pose_acceleration,
                              legs: bool, friction: bool, compiled: bool | None
                              ) -> np.ndarray | None:
    """The inverse dynamics by the compiled batch core, or None where numpy must run (it is
    off, or some sample's Jacobian is exactly singular, where numpy decides by rank)."""
    lib = _batch.library(compiled)
    if lib is None:
        return None
    pose, rate, acceleration = (pose_array(pose), pose_array(pose_rate, "pose_rate"),
                                pose_array(pose_acceleration, "pose_acceleration"))
    try:
        return _batch.inverse_dynamics(lib, platform, pose, rate, acceleration, legs, friction)
    except _batch.Refused:
        return None
