"""Velocities and accelerations of the platform and its legs along a batch of states."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import cross, pose_array
from hexamodel._arrays import dot as _dot
from hexamodel._compiled import batch as _batch
from hexamodel.kinematics.legs import LegGeometry, leg_geometry, pose_jacobian_of
from hexamodel.kinematics.rotation import euler_rate_matrices, euler_rate_matrix_derivatives

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class PlatformMotion:
    """Kinematic state of the platform and legs (from :func:`platform_motion`).

    Attributes
    ----------
    legs : LegGeometry
        Rotation, arms, lengths and directions, shapes (..., 3, 3), (..., 6, 3), (..., 6),
        (..., 6, 3).
    rate_matrix : (..., 3, 3)
        ``E``: angular velocity from Euler-angle rates.
    jacobian : (..., 6, 6)
        ``J``: leg rates from pose rates.
    linear_velocity, linear_acceleration : (..., 3)
        Velocity and acceleration of the platform origin o [m/s, m/s²].
    angular_velocity, angular_acceleration : (..., 3)
        ``omega``, ``alpha`` in the base frame [rad/s, rad/s²].
    leg_velocities, leg_accelerations : (..., 6)
        ``l'`` [m/s] and ``l''`` [m/s²].
    joint_velocities, joint_accelerations : (..., 6, 3)
        Velocity and acceleration of the platform joints ``A_i`` in the base frame
        [m/s, m/s²].
    """

    legs: LegGeometry
    rate_matrix: np.ndarray
    jacobian: np.ndarray
    linear_velocity: np.ndarray
    linear_acceleration: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray
    leg_velocities: np.ndarray
    leg_accelerations: np.ndarray
    joint_velocities: np.ndarray
    joint_accelerations: np.ndarray


def platform_motion(
    platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, pose_acceleration: np.ndarray
) -> PlatformMotion:
    """Everything kinematic about a batch of states, computed once for kinematics and dynamics.

    Parameters
    ----------
    pose, pose_rate, pose_acceleration : array_like, shape (..., 6)
        Absolute pose and its first and second time derivatives (SI, Euler-angle rates).
    """
    pose = pose_array(pose)
    rate = pose_array(pose_rate, "pose_rate")
    acceleration = pose_array(pose_acceleration, "pose_acceleration")
    pose, rate, acceleration = np.broadcast_arrays(pose, rate, acceleration)
    legs = leg_geometry(platform, pose)
    E = euler_rate_matrices(pose[..., 3:])
    dE = euler_rate_matrix_derivatives(pose[..., 3:], rate[..., 3:])
    omega = np.einsum("...ij,...j->...i", E, rate[..., 3:])
    alpha = np.einsum("...ij,...j->...i", E, acceleration[..., 3:]) + np.einsum(
        "...ij,...j->...i", dE, rate[..., 3:]
    )
    arms = legs.arms
    omega_b = omega[..., None, :]
    joint_velocity = rate[..., None, :3] + cross(omega_b, arms)
    joint_acceleration = (
        acceleration[..., None, :3]
        + cross(alpha[..., None, :], arms)
        + cross(omega_b, cross(omega_b, arms))
    )
    l_dot = _dot(legs.directions, joint_velocity)
    # From l^2 = s.s: l l'' + l'^2 = s'.s' + s.s''.
    l_ddot = (_dot(joint_velocity, joint_velocity) - l_dot**2) / legs.lengths + _dot(
        legs.directions, joint_acceleration
    )
    return PlatformMotion(
        legs=legs,
        rate_matrix=E,
        jacobian=pose_jacobian_of(legs, E),
        linear_velocity=rate[..., :3],
        linear_acceleration=acceleration[..., :3],
        angular_velocity=omega,
        angular_acceleration=alpha,
        leg_velocities=l_dot,
        leg_accelerations=l_ddot,
        joint_velocities=joint_velocity,
        joint_accelerations=joint_acceleration,
    )


def leg_accelerations(
    platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, pose_acceleration: np.ndarray,
    *, compiled: bool | None = None,
) -> np.ndarray:
    """Leg accelerations ``l''`` (closed form, from ``l l' = s.s'``).

    Parameters
    ----------
    pose, pose_rate, pose_acceleration : array_like, shape (..., 6)
        Pose and its first and second time derivatives (SI).
    compiled : bool, optional
        As in :func:`hexamodel.kinematics.legs.inverse_kinematics`.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Leg accelerations [m/s²].
    """
    lib = _batch.library(compiled)
    if lib is not None:
        pose, rate, acceleration = (pose_array(pose), pose_array(pose_rate, "pose_rate"),
                                    pose_array(pose_acceleration, "pose_acceleration"))
        return _batch.legs(lib, platform, pose, rate, acceleration, lengths=False,
                           accelerations=True)[0]
    motion = platform_motion(platform, pose, pose_rate, pose_acceleration)
    return motion.leg_accelerations
