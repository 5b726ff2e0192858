"""Inverse dynamics and equations of motion with the legs' mass and the actuators' friction.

The model (after Tsai, 2000, "Solving the inverse dynamics of a Stewart-Gough manipulator by
the principle of virtual work", J. Mech. Des. 122(1)):

- each leg is a UPS chain: a **universal joint at the base**, a prismatic actuator, a
  **spherical joint at the platform**; joints are frictionless, the actuator has friction
  (:mod:`hexamodel.dynamics.friction`);
- each leg is two rigid bodies on the leg's axis: the cylinder, hinged at the base joint ``B_i``
  with its centre of mass ``e_1`` from it, and the piston, hinged at the platform joint ``A_i``
  with its centre of mass ``e_2`` from it, each with mass ``m_1``, ``m_2`` and transverse moment
  of inertia ``I_1``, ``I_2`` about its centre of mass (:class:`hexamodel.model.parts.Legs`);
- **neglected**: the bodies' moment of inertia about the leg axis, hence the spin of a leg
  about its own axis (which the universal joint would fix, up to a small term that depends on
  the orientation of its cross); the joints' masses, sizes and friction; the elasticity of
  every part. With the axial inertia zero, a leg's kinetic energy depends only on its transverse
  angular velocity ``u x u'``, so the model does not depend on the base joint's type.

With ``s_i = A_i - B_i = l_i u_i``, the cylinder's centre is at ``B_i + e_1 u_i``, the piston's
at ``A_i - e_2 u_i``, and both turn with ``omega_i = u_i x u'_i``. A leg's kinetic energy is
then a quadratic form in the platform joint's velocity ``s'_i``:

    T_i = 1/2 s'_i^T M_A s'_i,   M_A = m_2 u u^T + k (1 - u u^T),
    k = (m_1 e_1^2 + m_2 (l - e_2)^2 + I_1 + I_2) / l^2.

By virtual work, the leg adds to the payload's generalized force ``Q`` the term
``J_A^T f_i``, where ``J_A = [1, -[R a_i]x E]`` maps pose rates to ``A_i'`` and

    f_i = F_2 + P_i (e_1 F_1 - e_2 F_2 + (I_1 + I_2) u''_i) / l_i,   P_i = 1 - u_i u_i^T,

with ``F_b = m_b (a_b - g)`` the Newton-Euler force of body ``b`` (``a_1 = e_1 u''``,
``a_2 = A'' - e_2 u''``). Then ``J^T (tau - f_friction) = Q_payload + sum_i J_A,i^T f_i``.
With ``m_1 = m_2 = I_1 = I_2 = 0`` every ``f_i`` is exactly zero and the forces are bit for bit
those of :func:`hexamodel.dynamics.payload.inverse_dynamics`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import cross, pose_array
from hexamodel._arrays import dot as _dot
from hexamodel._arrays import matvec as _matvec
from hexamodel.dynamics import payload as payload_dynamics
from hexamodel.dynamics.friction import friction_forces
from hexamodel.kinematics.legs import leg_geometry, twist_jacobian_of
from hexamodel.kinematics.platform_motion import PlatformMotion, platform_motion
from hexamodel.kinematics.rotation import euler_rate_matrices, skew

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


def _direction_derivatives(motion: PlatformMotion) -> tuple[np.ndarray, np.ndarray]:
    """``u'`` and ``u''`` of the leg directions, shapes (..., 6, 3)."""
    legs = motion.legs
    u, length = legs.directions, legs.lengths[..., None]
    l_dot, l_ddot = motion.leg_velocities[..., None], motion.leg_accelerations[..., None]
    u_dot = (motion.joint_velocities - l_dot * u) / length
    u_ddot = (motion.joint_accelerations - l_ddot * u - 2.0 * l_dot * u_dot) / length
    return u_dot, u_ddot


def leg_joint_forces(platform: Platform, motion: PlatformMotion) -> np.ndarray:
    """The force each leg's inertia and weight demand at its platform joint.

    ``f_i`` is defined by virtual work: the leg's inertia and weight forces do the work
    ``f_i . dA_i`` in a virtual displacement ``dA_i`` of the platform joint (module docstring).

    Parameters
    ----------
    motion : PlatformMotion
        From :func:`hexamodel.kinematics.platform_motion.platform_motion`.

    Returns
    -------
    numpy.ndarray, shape (..., 6, 3)
        [N] in the base frame.
    """
    legs = platform.legs
    u, length = motion.legs.directions, motion.legs.lengths[..., None]
    _, u_ddot = _direction_derivatives(motion)
    gravity = np.array([0.0, 0.0, -platform.gravity])
    cylinder = legs.cylinder_mass * (legs.cylinder_com * u_ddot - gravity)
    piston = legs.piston_mass * (motion.joint_accelerations - legs.piston_com * u_ddot - gravity)
    transverse = (
        legs.cylinder_com * cylinder
        - legs.piston_com * piston
        + (legs.cylinder_inertia + legs.piston_inertia) * u_ddot
    ) / length
    transverse = transverse - u * _dot(u, transverse)[..., None]
    return piston + transverse


def joint_wrench(motion: PlatformMotion, joint_forces: np.ndarray) -> np.ndarray:
    """``[sum f_i; sum (R a_i) x f_i]``: forces at the platform joints as a wrench about o.

    Parameters
    ----------
    joint_forces : array_like, shape (..., 6, 3)
        [N] in the base frame, one per platform joint.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        [N, N m], base frame.
    """
    force = np.sum(joint_forces, axis=-2)
    moment = np.sum(cross(motion.legs.arms, joint_forces), axis=-2)
    return np.concatenate([force, moment], axis=-1)


def joint_generalized_forces(motion: PlatformMotion, joint_forces: np.ndarray) -> np.ndarray:
    """``sum_i J_A,i^T f_i``: forces at the platform joints as pose-coordinate forces.

    Parameters
    ----------
    joint_forces : array_like, shape (..., 6, 3)
        [N] in the base frame, one per platform joint.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        ``[sum f; E^T sum (R a_i) x f_i]`` [N, N m/rad].
    """
    return payload_dynamics.wrench_to_pose_coordinates(motion, joint_wrench(motion, joint_forces))


def leg_generalized_forces(platform: Platform, motion: PlatformMotion) -> np.ndarray:
    """The legs' share of ``M q'' + C q' + G`` in pose coordinates; shape (..., 6)."""
    return joint_generalized_forces(motion, leg_joint_forces(platform, motion))


def generalized_forces(platform: Platform, motion: PlatformMotion, *, legs: bool = True
                       ) -> np.ndarray:
    """``Q = M q'' + C q' + G`` of the payload and, with ``legs``, the legs; shape (..., 6)."""
    Q = payload_dynamics.payload_generalized_forces(platform, motion)
    if legs:
        Q = Q + leg_generalized_forces(platform, motion)
    return Q


def inverse_dynamics(
    platform: Platform,
    pose: np.ndarray,
    pose_rate: np.ndarray,
    pose_acceleration: np.ndarray,
    *,
    legs: bool = True,
    friction: bool = True,
    compiled: bool | None = None,
) -> np.ndarray:
    """Actuator forces for a motion of the platform, with leg mass and actuator friction.

    Parameters
    ----------
    pose, pose_rate, pose_acceleration : array_like, shape (..., 6)
        Absolute pose [m, rad], its rate [m/s, rad/s] and acceleration [m/s², rad/s²].
    legs : bool
        Include the legs' inertia and weight (``platform.legs``).
    friction : bool
        Include the actuators' friction (``platform.actuator``).
    compiled : bool, optional
        None (default): the compiled batch core where it builds, else numpy; True: compiled
        or :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference).

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Axial actuator forces [N], positive when pushing: the force the drive produces between
        cylinder and piston, friction included (with leg mass it differs from the force at the
        joints). ``legs=False, friction=False`` is the seed's model,
        :func:`hexamodel.dynamics.payload.inverse_dynamics`.
    """
    forces = payload_dynamics.compiled_inverse_dynamics(
        platform, pose, pose_rate, pose_acceleration, legs, friction, compiled)
    if forces is not None:
        return forces
    motion = platform_motion(platform, pose, pose_rate, pose_acceleration)
    # Balance the wrench about o with the twist Jacobian: the same as J^T tau = Q, without
    # the Euler-rate matrix, which is singular at pitch = ±90°.
    # Terms that are exactly zero (massless legs, no friction) are skipped, not computed.
    wrench = payload_dynamics.payload_wrench(platform, motion)
    if legs and not platform.legs.is_massless:
        wrench = wrench + joint_wrench(motion, leg_joint_forces(platform, motion))
    tau = payload_dynamics.solve_leg_forces(twist_jacobian_of(motion.legs), wrench)
    actuator = platform.actuator
    if friction and (actuator.viscous_friction > 0.0 or actuator.coulomb_friction > 0.0):
        tau = tau + friction_forces(actuator, motion.leg_velocities)
    return tau


def _leg_mass_coefficients(platform: Platform, lengths: np.ndarray) -> np.ndarray:
    """``k`` of ``M_A = m_2 u u^T + k (1 - u u^T)``, shape (..., 6) [kg]."""
    legs = platform.legs
    return (
        legs.cylinder_mass * legs.cylinder_com**2
        + legs.piston_mass * (lengths - legs.piston_com) ** 2
        + legs.cylinder_inertia
        + legs.piston_inertia
    ) / lengths**2


def leg_mass_matrix(platform: Platform, pose: np.ndarray) -> np.ndarray:
    """The legs' share of the mass matrix in pose coordinates, ``sum_i J_A^T M_A J_A``.

    Parameters
    ----------
    pose : array_like, shape (..., 6)

    Returns
    -------
    numpy.ndarray, shape (..., 6, 6)
        Symmetric, positive semi-definite.
    """
    pose = pose_array(pose)
    geometry = leg_geometry(platform, pose)
    E = euler_rate_matrices(pose[..., 3:])
    return _leg_mass_matrix(platform, geometry.arms, geometry.lengths, geometry.directions, E)


def _leg_mass_matrix(platform, arms, lengths, directions, E):
    # M_A = k 1 + (m_2 - k) u u^T: the k part is a point mass k_i at each platform joint, the
    # rest is J^T diag(m_2 - k) J because u_i^T J_A,i is row i of J.
    k = _leg_mass_coefficients(platform, lengths)
    Et = np.swapaxes(E, -1, -2)
    weighted = k[..., None] * arms
    first = np.sum(weighted, axis=-2)
    second = np.swapaxes(weighted, -1, -2) @ arms
    spread = np.trace(second, axis1=-2, axis2=-1)
    point = np.zeros(lengths.shape[:-1] + (6, 6))
    point[..., :3, :3] = np.sum(k, axis=-1)[..., None, None] * np.eye(3)
    first_cross = skew(first)
    point[..., :3, 3:] = -first_cross @ E
    point[..., 3:, :3] = Et @ first_cross
    point[..., 3:, 3:] = Et @ (spread[..., None, None] * np.eye(3) - second) @ E
    moment_arms = cross(arms, directions) @ E
    J = np.concatenate([directions, moment_arms], axis=-1)
    axial = platform.legs.piston_mass - k
    return point + np.swapaxes(J * axial[..., None], -1, -2) @ J


def mass_matrix(platform: Platform, pose: np.ndarray, *, legs: bool = True) -> np.ndarray:
    """Mass matrix ``M(q)`` of the payload and, with ``legs``, the legs; shape (..., 6, 6)."""
    M = payload_dynamics.payload_mass_matrix(platform, pose)
    if legs:
        M = M + leg_mass_matrix(platform, pose)
    return M


def bias_forces(platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, *,
                legs: bool = True) -> np.ndarray:
    """``C(q, q') q' + G(q)``: generalized forces at zero pose acceleration; shape (..., 6)."""
    zeros = np.zeros(np.broadcast_shapes(np.shape(pose), np.shape(pose_rate)))
    motion = platform_motion(platform, pose, pose_rate, zeros)
    return generalized_forces(platform, motion, legs=legs)


def kinetic_energy(platform: Platform, pose: np.ndarray, pose_rate: np.ndarray, *,
                   legs: bool = True) -> np.ndarray:
    """Kinetic energy ``T`` of the payload and, with ``legs``, the legs [J], shape (...,)."""
    zeros = np.zeros(np.broadcast_shapes(np.shape(pose), np.shape(pose_rate)))
    motion = platform_motion(platform, pose, pose_rate, zeros)
    rotation, omega = motion.legs.rotation, motion.angular_velocity
    r = _matvec(rotation, platform.payload_com)
    v_c = motion.linear_velocity + cross(omega, r)
    body_omega = _matvec(np.swapaxes(rotation, -1, -2), omega)
    payload = platform.payload
    momentum = (payload.inertia * body_omega if not np.any(payload.products)
                else _matvec(payload.inertia_tensor, body_omega))  # I omega_b, platform axes
    energy = 0.5 * payload.mass * _dot(v_c, v_c) + 0.5 * _dot(momentum, body_omega)
    if legs:
        k = _leg_mass_coefficients(platform, motion.legs.lengths)
        speed = motion.joint_velocities
        axial = motion.leg_velocities
        transverse = _dot(speed, speed) - axial**2
        energy = energy + 0.5 * np.sum(platform.legs.piston_mass * axial**2 + k * transverse,
                                       axis=-1)
    return energy


def potential_energy(platform: Platform, pose: np.ndarray, *, legs: bool = True) -> np.ndarray:
    """Gravitational potential energy ``V`` (zero at Z = 0) [J], shape (...,)."""
    pose = pose_array(pose)
    geometry = leg_geometry(platform, pose)
    g = platform.gravity
    c = pose[..., :3] + _matvec(geometry.rotation, platform.payload_com)
    energy = platform.payload.mass * g * c[..., 2]
    if legs:
        part = platform.legs
        base_z = platform.base_joints[:, 2]
        joint_z = base_z + geometry.lengths * geometry.directions[..., 2]
        u_z = geometry.directions[..., 2]
        heights = part.cylinder_mass * (base_z + part.cylinder_com * u_z) + part.piston_mass * (
            joint_z - part.piston_com * u_z
        )
        energy = energy + g * np.sum(heights, axis=-1)
    return energy
