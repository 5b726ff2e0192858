"""Inverse kinematics: the legs at a pose, their lengths, the Jacobians and the leg rates.

Every function takes the platform first and arrays whose last axis is the pose
``[x, y, z, roll, pitch, yaw]`` (absolute, in the base frame; metres and radians) and keeps
their leading shape: a pose of shape (6,) gives leg quantities of shape (6,), a batch (N, 6)
gives (N, 6).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from hexamodel._arrays import cross, pose_array
from hexamodel._compiled import batch as _batch
from hexamodel.kinematics.rotation import euler_rate_matrices, rotation_matrices

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class LegGeometry:
    """The legs at a batch of poses (from :func:`leg_geometry`).

    Attributes
    ----------
    rotation : (..., 3, 3)
        Platform orientation ``R``.
    arms : (..., 6, 3)
        ``R @ a_i``: platform joints relative to o, in the base frame [m].
    lengths : (..., 6)
        Leg lengths ``l_i`` [m].
    directions : (..., 6, 3)
        Unit vectors ``u_i`` from base joint to platform joint.
    """

    rotation: np.ndarray
    arms: np.ndarray
    lengths: np.ndarray
    directions: np.ndarray


def leg_geometry(platform: Platform, pose: np.ndarray) -> LegGeometry:
    """Leg vectors at ``pose`` (shape (..., 6)); see :class:`LegGeometry` for the shapes."""
    pose = pose_array(pose)
    rotation = rotation_matrices(pose[..., 3:])
    arms = platform.platform_joints @ np.swapaxes(rotation, -1, -2)
    legs = pose[..., None, :3] + arms - platform.base_joints
    lengths = np.sqrt(np.einsum("...ij,...ij->...i", legs, legs))
    with np.errstate(divide="ignore", invalid="ignore"):  # a zero-length leg has no direction
        directions = legs / lengths[..., None]
    return LegGeometry(rotation, arms, lengths, directions)


def inverse_kinematics(platform: Platform, pose: np.ndarray, *,
                       compiled: bool | None = None) -> np.ndarray:
    """Leg lengths ``l_i = |p + R a_i - b_i|`` (closed form).

    Parameters
    ----------
    pose : array_like, shape (..., 6)
        Absolute pose [m, rad].
    compiled : bool, optional
        None (default): the compiled batch core where it builds, else numpy; True: compiled
        or :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Leg lengths [m].
    """
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        return _batch.legs(lib, platform, pose)[0]
    return leg_geometry(platform, pose).lengths


def twist_jacobian_of(legs: LegGeometry) -> np.ndarray:
    """Rows ``[u_i, (R a_i) x u_i]``: leg rates from ``[v, omega]`` (base frame)."""
    moment_arms = cross(legs.arms, legs.directions)
    return np.concatenate([legs.directions, moment_arms], axis=-1)


def twist_jacobian(platform: Platform, pose: np.ndarray, *,
                   compiled: bool | None = None) -> np.ndarray:
    """Jacobian from the platform's twist ``[v, omega]`` to the leg rates.

    Unlike :func:`jacobian` it does not contain the Euler-rate matrix, so its conditioning
    belongs to the mechanism and not to the choice of angles.

    Returns
    -------
    numpy.ndarray, shape (..., 6, 6)
        Row ``i`` is ``[u_i, (R a_i) x u_i]`` (units 1 and m).

    ``compiled`` as in :func:`inverse_kinematics`.
    """
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        return _batch.jacobian(lib, platform, pose, twist=True)
    return twist_jacobian_of(leg_geometry(platform, pose))


def jacobian(platform: Platform, pose: np.ndarray, *,
             compiled: bool | None = None) -> np.ndarray:
    """Jacobian of the inverse kinematics: ``leg rates = J @ pose rates``.

    Parameters
    ----------
    pose : array_like, shape (..., 6)
        Absolute pose [m, rad].
    compiled : bool, optional
        As in :func:`inverse_kinematics`.

    Returns
    -------
    numpy.ndarray, shape (..., 6, 6)
        Row ``i`` is ``[u_i, ((R a_i) x u_i) @ E]`` (units 1 and m/rad).
    """
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        return _batch.jacobian(lib, platform, pose, twist=False)
    legs = leg_geometry(platform, pose)
    return pose_jacobian_of(legs, euler_rate_matrices(pose[..., 3:]))


def pose_jacobian_of(legs: LegGeometry, rate_matrix: np.ndarray) -> np.ndarray:
    """Rows ``[u_i, ((R a_i) x u_i) @ E]``: leg rates from pose rates, given ``E``."""
    moment_arms = cross(legs.arms, legs.directions)
    return np.concatenate([legs.directions, moment_arms @ rate_matrix], axis=-1)


def leg_velocities(platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, *,
                   compiled: bool | None = None) -> np.ndarray:
    """Leg speeds ``l' = J(q) q'``.

    Parameters
    ----------
    pose, pose_rate : array_like, shape (..., 6)
        Pose [m, rad] and its time derivative [m/s, rad/s].
    compiled : bool, optional
        As in :func:`inverse_kinematics` (the compiled path: ``u_i . A_i'``, the same
        quantity as the platform joints' velocity along the legs).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Leg speeds [m/s], positive when extending.
    """
    pose_rate = pose_array(pose_rate, "pose_rate")
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        return _batch.legs(lib, platform, pose, pose_rate, lengths=False, speeds=True)[0]
    return np.einsum("...ij,...j->...i", jacobian(platform, pose, compiled=False), pose_rate)


class JointAngles(NamedTuple):
    """Each leg's angle from its joints' mounting axes (from :func:`joint_angles`).

    Attributes
    ----------
    base, platform : (..., 6)
        At the base (universal) and platform (spherical) joints [rad], in ``[0, pi]``.
    base_cosine, platform_cosine : (..., 6)
        Their cosines ``u . n`` (what the limit rule compares with ``cos(limit)``).
    """

    base: np.ndarray
    platform: np.ndarray
    base_cosine: np.ndarray
    platform_cosine: np.ndarray


def _angle_between(directions: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angle between unit vectors, ``atan2(|u x n|, u . n)`` (accurate near 0), and its cosine."""
    cosine = np.einsum("...i,...i->...", directions, axes)
    sine = np.linalg.norm(cross(directions, axes), axis=-1)
    return np.arctan2(sine, cosine), cosine


def joint_angles_of(platform: Platform, legs: LegGeometry) -> JointAngles:
    """:func:`joint_angles` from the legs already computed at the poses."""
    platform_axes = platform.platform_joint_axes @ np.swapaxes(legs.rotation, -1, -2)
    base, base_cosine = _angle_between(legs.directions, platform.base_joint_axes)
    top, top_cosine = _angle_between(legs.directions, platform_axes)
    return JointAngles(base, top, base_cosine, top_cosine)


def joint_angles(platform: Platform, pose: np.ndarray, *,
                 compiled: bool | None = None) -> JointAngles:
    """The angle of each leg from its joints' mounting axes.

    At the base joint, between the leg's direction ``u_i`` and the base joint's axis ``n_Bi``
    (base frame, ``platform.base_joint_axes``); at the platform joint, between ``u_i`` and
    ``R n_Pi`` (``platform.platform_joint_axes``, fixed in the platform). Both axes default
    to the legs' directions at the neutral pose, where both angles are then zero.

    Parameters
    ----------
    pose : array_like, shape (..., 6)
        Absolute pose [m, rad].

    Returns
    -------
    JointAngles
        ``base`` and ``platform`` [rad], shape (..., 6) each, and their cosines.

    ``compiled`` as in :func:`inverse_kinematics`.
    """
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        return JointAngles(*_batch.joint_angles(lib, platform, pose))
    return joint_angles_of(platform, leg_geometry(platform, pose))
