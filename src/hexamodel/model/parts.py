"""The payload, actuator, leg and joint-limit parameters, as frozen and validated dataclasses."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hexamodel._arrays import read_only
from hexamodel.model.parameter_table import PARAMETERS, check_fields


@dataclass(frozen=True)
class Payload:
    """What the legs carry: platform plus cab, as one rigid body.

    Parameters
    ----------
    mass : float
        [kg], > 0.
    Ixx, Iyy, Izz : float
        Moments of inertia about the centre of mass, about axes parallel to the platform
        frame [kg m²]; > 0 and obeying the triangle inequality.
    Ixy, Ixz, Iyz : float
        Products of inertia about the same axes [kg m²], ``Ixy = ∫ x y dm`` and so on (the
        engineering convention: the tensor's off-diagonal entries are their negatives, see
        :attr:`inertia_tensor`); default 0, the platform axes being principal.
    com_x, com_y, com_z : float
        Centre of mass in the platform frame [m].

    Raises
    ------
    ValueError
        Naming the parameters, if no rigid body has this inertia: the tensor must be positive
        definite and its principal moments must obey the triangle inequality (each at most the
        sum of the other two).
    """

    mass: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixy: float = 0.0
    Ixz: float = 0.0
    Iyz: float = 0.0
    com_x: float = 0.0
    com_y: float = 0.0
    com_z: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self, PARAMETERS, "payload")
        moments = {axis: getattr(self, axis) for axis in ("Ixx", "Iyy", "Izz")}
        for axis, others in (("Ixx", ("Iyy", "Izz")), ("Iyy", ("Ixx", "Izz")),
                             ("Izz", ("Ixx", "Iyy"))):
            total = moments[others[0]] + moments[others[1]]
            if moments[axis] > total * (1.0 + 1e-12):
                raise ValueError(
                    f"payload.{axis} = {moments[axis]} exceeds payload.{others[0]} + "
                    f"payload.{others[1]} = {total}: no rigid body has such moments of inertia"
                )
        if self.Ixy != 0.0 or self.Ixz != 0.0 or self.Iyz != 0.0:
            check_inertia(self.Ixx, self.Iyy, self.Izz, self.Ixy, self.Ixz, self.Iyz)

    @property
    def inertia(self) -> np.ndarray:
        """The moments ``(Ixx, Iyy, Izz)`` (the tensor's diagonal), shape (3,) [kg m²]."""
        return np.array([self.Ixx, self.Iyy, self.Izz], dtype=float)

    @property
    def products(self) -> np.ndarray:
        """The products of inertia ``(Ixy, Ixz, Iyz)``, shape (3,) [kg m²]."""
        return np.array([self.Ixy, self.Ixz, self.Iyz], dtype=float)

    @property
    def inertia_tensor(self) -> np.ndarray:
        """The inertia tensor about the centre of mass, platform axes, shape (3, 3) [kg m²]:
        ``[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]``."""
        return inertia_tensor(self.Ixx, self.Iyy, self.Izz, self.Ixy, self.Ixz, self.Iyz)

    @property
    def com(self) -> np.ndarray:
        """Centre of mass in the platform frame, shape (3,) [m]."""
        return np.array([self.com_x, self.com_y, self.com_z], dtype=float)


def inertia_tensor(Ixx: float, Iyy: float, Izz: float, Ixy: float = 0.0, Ixz: float = 0.0,
                   Iyz: float = 0.0) -> np.ndarray:
    """The inertia tensor of moments and products (engineering convention), shape (3, 3).

    ``Ixy = ∫ x y dm`` is a product of inertia; the tensor's entry is ``-Ixy``, so that the
    angular momentum is ``h = I ω`` [kg m², kg m² s⁻¹].
    """
    return np.array([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]], dtype=float)


def check_inertia(Ixx: float, Iyy: float, Izz: float, Ixy: float, Ixz: float,
                  Iyz: float) -> None:
    """Refuse an inertia no rigid body has; the messages name the products given.

    Exact criteria, the same arithmetic as the C configuration (``hexa_config.c``):

    - **positive definite**: the leading minors ``Ixx``, ``Ixx Iyy - Ixy²`` and the
      determinant are positive (Sylvester);
    - **triangle inequality** of the principal moments ``λ_i <= λ_j + λ_k``: the second-moment
      tensor ``S = ∫ r rᵀ dm = tr(I)/2 · 1 - I``, whose eigenvalues are
      ``(λ_j + λ_k - λ_i) / 2``, is positive semidefinite: its diagonal and its 2x2 principal
      minors and determinant are not negative (to a rounding tolerance of ``1e-12`` relative
      to ``tr(I)``, its square and cube, as the moments' check).

    Raises
    ------
    ValueError
    """
    given = f"payload.Ixy = {Ixy}, payload.Ixz = {Ixz}, payload.Iyz = {Iyz}"
    a, b, c = -Ixy, -Ixz, -Iyz          # the tensor's entries xy, xz, yz
    minor = Ixx * Iyy - a * a
    determinant = Ixx * (Iyy * Izz - c * c) - a * (a * Izz - c * b) + b * (a * c - Iyy * b)
    if not (minor > 0.0 and determinant > 0.0):
        raise ValueError(f"{given}: the inertia tensor is not positive definite, so no rigid "
                         f"body has it (the products are too large for the moments)")
    half = 0.5 * (Ixx + Iyy + Izz)
    sx, sy, sz = half - Ixx, half - Iyy, half - Izz   # S = half 1 - I: off-diagonal Ixy ...
    tolerance = 1e-12 * (2.0 * half)
    minors = (sx * sy - Ixy * Ixy, sx * sz - Ixz * Ixz, sy * sz - Iyz * Iyz)
    s_determinant = (sx * (sy * sz - Iyz * Iyz) - Ixy * (Ixy * sz - Iyz * Ixz)
                     + Ixz * (Ixy * Iyz - sy * Ixz))
    if (min(sx, sy, sz) < -tolerance or min(minors) < -tolerance * (2.0 * half)
            or s_determinant < -tolerance * (2.0 * half) ** 2):
        raise ValueError(f"{given}: the principal moments of inertia break the triangle "
                         f"inequality (one exceeds the sum of the other two), so no rigid "
                         f"body has them")


@dataclass(frozen=True)
class Actuator:
    """The six identical actuators' limits.

    Parameters
    ----------
    min_length, max_length : float
        Joint-to-joint leg length at the ends of the stroke [m].
    max_velocity : float
        Largest leg speed ``|l'|`` [m/s].
    max_force : float
        Largest axial force ``|tau|`` [N].
    diameter : float
        Outer diameter of a leg [m]: two legs whose axes pass closer than this collide.
    viscous_friction : float
        Viscous friction coefficient ``c_v`` [N s/m], >= 0.
    coulomb_friction : float
        Coulomb (dry) friction force ``F_c`` [N], >= 0.
    coulomb_smoothing_velocity : float
        Leg speed ``v_s`` [m/s], > 0, over which the Coulomb force is smoothed through zero:
        the friction force is ``c_v l' + F_c tanh(l' / v_s)`` (:mod:`hexamodel.dynamics.friction`).

    Notes
    -----
    A bare ``Actuator(...)`` is frictionless; :meth:`hexamodel.Platform.default` gives its
    actuators ``c_v = 1000 N s/m``, ``F_c = 300 N``, ``v_s = 0.01 m/s``. These are engineering
    estimates for a 20 kN ball-screw electric actuator, not a datasheet: ball screws run at
    about 90 % efficiency, and seals, the nut's preload and the joints take a dry force of
    1-2 % of the rated force (here 300 N = 1.5 % of 20 kN); the viscous part, mostly the
    motor's and the screw's drag referred to the leg, costs 800 N (4 % of the rated force) at
    the 0.8 m/s speed limit.
    """

    min_length: float
    max_length: float
    max_velocity: float
    max_force: float
    diameter: float = 0.1
    viscous_friction: float = 0.0
    coulomb_friction: float = 0.0
    coulomb_smoothing_velocity: float = 0.01

    def __post_init__(self) -> None:
        check_fields(self, PARAMETERS, "actuator")
        low, high = self.min_length, self.max_length
        if high <= low:
            raise ValueError(
                f"actuator.max_length ({high}) must be greater than actuator.min_length ({low})"
            )

    @property
    def stroke(self) -> float:
        """``max_length - min_length`` [m]."""
        return self.max_length - self.min_length


@dataclass(frozen=True)
class Legs:
    """The six identical legs' masses, as two rigid bodies each (cylinder and piston).

    The cylinder hangs from the base joint, the piston from the platform joint; both lie on
    the leg's axis and slide along it against each other. Each body is axisymmetric with its
    moment of inertia about its own axis neglected (see :mod:`hexamodel.dynamics.legs`).

    Parameters
    ----------
    cylinder_mass : float
        [kg], >= 0.
    cylinder_com : float
        Distance of the cylinder's centre of mass from the base joint, along the leg [m].
    cylinder_inertia : float
        Moment of inertia of the cylinder about a transverse axis through its centre of
        mass [kg m²], >= 0.
    piston_mass : float
        [kg], >= 0.
    piston_com : float
        Distance of the piston's centre of mass from the platform joint, along the leg [m].
    piston_inertia : float
        Moment of inertia of the piston about a transverse axis through its centre of
        mass [kg m²], >= 0.

    Notes
    -----
    A bare ``Legs()`` is massless (the seed's model). :meth:`hexamodel.Platform.default`
    uses :meth:`electric_1500kg`.
    """

    cylinder_mass: float = 0.0
    cylinder_com: float = 0.0
    cylinder_inertia: float = 0.0
    piston_mass: float = 0.0
    piston_com: float = 0.0
    piston_inertia: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self, PARAMETERS, "leg")
        for body in ("cylinder", "piston"):
            mass, inertia = getattr(self, f"{body}_mass"), getattr(self, f"{body}_inertia")
            if mass == 0.0 and inertia > 0.0:
                raise ValueError(
                    f"leg.{body}_inertia = {inertia} with leg.{body}_mass = 0: a body without "
                    f"mass has no moment of inertia"
                )

    @classmethod
    def electric_1500kg(cls) -> Legs:
        """Legs of a 20 kN, 0.6 m stroke electric actuator for a 1.5 t motion base.

        Engineering estimates (no single datasheet), for a ball-screw actuator with its motor
        at the base end, 1.606 m retracted between joint centres:

        - cylinder (tube, screw, bearings, motor and gearbox): 45 kg, centre of mass 0.45 m
          from the base joint (the motor sits near the joint), 1.1 m long, so about
          ``m L² / 12 = 4.5 kg m²`` about its centre;
        - piston (rod, nut, rod-end fitting): 15 kg, 0.8 m long, centre of mass 0.40 m from
          the platform joint, ``15 × 0.8² / 12 = 0.8 kg m²``.

        60 kg a leg is in the range of the catalogue masses of 20 kN-class electric cylinders
        with 600 mm stroke plus a servo motor (roughly 40-70 kg).
        """
        return cls(
            cylinder_mass=45.0, cylinder_com=0.45, cylinder_inertia=4.5,
            piston_mass=15.0, piston_com=0.40, piston_inertia=0.8,
        )

    @property
    def is_massless(self) -> bool:
        """True when both bodies have zero mass (and so zero inertia)."""
        return self.cylinder_mass == 0.0 and self.piston_mass == 0.0


#: The joint-angle limit that is no limit [rad]: ``pi/2`` (90°) switches a side's check off.
NO_JOINT_LIMIT = math.pi / 2


def _axes(label: str, value) -> np.ndarray | None:
    """Six mounting axes as given, a read-only (6, 3) array (any non-zero length), or None."""
    if value is None:
        return None
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{label} must be six [x, y, z] triples of numbers") from None
    if array.shape != (6, 3):
        raise ValueError(f"{label} must be six [x, y, z] triples, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{label} must be finite")
    norms = np.linalg.norm(array, axis=-1)
    if np.any(norms <= 0.0):
        leg = int(np.argmin(norms)) + 1
        raise ValueError(f"{label}: the axis of leg {leg} is zero and has no direction")
    return read_only(array)


@dataclass(frozen=True)
class JointLimits:
    """How far each joint lets its leg swing: the largest angle between the leg and the
    joint's mounting axis, for the base (universal) and the platform (spherical) joints.

    Parameters
    ----------
    base_max_angle, platform_max_angle : float
        [rad], in ``(0, pi/2]``; ``pi/2`` (90°, :data:`NO_JOINT_LIMIT`, the default) means no
        limit: that side is not checked.
    base_axes : sequence of six (x, y, z), optional
        Mounting axes of the base joints in the base frame, each pointing along the leg
        (towards the platform) when the joint is centred. Default: the legs' directions at
        the neutral pose. Any non-zero length (the platform normalises them).
    platform_axes : sequence of six (x, y, z), optional
        Mounting axes of the platform joints in the platform frame, pointing the same way
        (from the base towards the platform joint, i.e. away from the base). Default: the
        legs' directions at the neutral pose.

    Notes
    -----
    The angle of leg ``i`` at its base joint is the angle between ``u_i`` and ``n_Bi``, at its
    platform joint between ``u_i`` and ``R n_Pi`` (:func:`hexamodel.kinematics.joint_angles`).
    A universal joint's two angles and a spherical joint's cone are both bounded this way (a
    cone about the axis); the spin of a leg about its own axis is not limited.
    """

    base_max_angle: float = NO_JOINT_LIMIT
    platform_max_angle: float = NO_JOINT_LIMIT
    base_axes: np.ndarray | None = field(default=None, compare=False)
    platform_axes: np.ndarray | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        check_fields(self, PARAMETERS, "joint")
        for side in ("base", "platform"):
            object.__setattr__(self, f"{side}_axes",
                               _axes(f"joint.{side}_axes", getattr(self, f"{side}_axes")))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, JointLimits):
            return NotImplemented
        same = (self.base_max_angle, self.platform_max_angle) == (
            other.base_max_angle, other.platform_max_angle)
        for mine, theirs in ((self.base_axes, other.base_axes),
                             (self.platform_axes, other.platform_axes)):
            same = same and (mine is None) == (theirs is None) and (
                mine is None or bool(np.array_equal(mine, theirs)))
        return same

    def __hash__(self) -> int:
        return hash((self.base_max_angle, self.platform_max_angle,
                     None if self.base_axes is None else self.base_axes.tobytes(),
                     None if self.platform_axes is None else self.platform_axes.tobytes()))

    @property
    def base_limited(self) -> bool:
        """True when the base joints have a limit (``base_max_angle < pi/2``)."""
        return self.base_max_angle < NO_JOINT_LIMIT

    @property
    def platform_limited(self) -> bool:
        """True when the platform joints have a limit (``platform_max_angle < pi/2``)."""
        return self.platform_max_angle < NO_JOINT_LIMIT

    @property
    def limited(self) -> bool:
        """True when either side has a limit."""
        return self.base_limited or self.platform_limited

    def cosine_limits(self) -> tuple[float, float]:
        """``cos`` of each side's limit, or -2 where there is none (the check
        ``u . n >= cos(limit)`` then always holds): ``(base, platform)``."""
        return (math.cos(self.base_max_angle) if self.base_limited else -2.0,
                math.cos(self.platform_max_angle) if self.platform_limited else -2.0)
