"""The platform model: geometry, payload, actuators and gravity, frozen and validated."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property
from os import PathLike
from typing import Any

import numpy as np

from hexamodel import _validate, kinematics
from hexamodel._arrays import read_only
from hexamodel.constants import STANDARD_GRAVITY
from hexamodel.dynamics import legs as leg_dynamics
from hexamodel.dynamics import payload as payload_dynamics
from hexamodel.model import files
from hexamodel.model.drive import DRIVE_PARAMETERS, Drive
from hexamodel.model.geometry import (
    LEG_PAIRS,
    Geometry,
    JointGeometry,
    SeedGeometry,
    segment_distances,
)
from hexamodel.model.parameter_table import PARAMETERS
from hexamodel.model.parts import Actuator, JointLimits, Legs, Payload
from hexamodel.model.washout_parameters import WashoutParameters

_GEOMETRY_KEYS = {
    "base.radius": "base_radius",
    "base.pair_offset": "base_pair_offset",
    "base.joint_height": "base_joint_height",
    "platform.radius": "platform_radius",
    "platform.pair_offset": "platform_pair_offset",
    "platform.joint_depth": "platform_joint_depth",
}
_JOINT_KEYS = {"base.joints": "base_joints", "platform.joints": "platform_joints"}
#: The joint limits' non-scalar keys: the mounting axes (six [x, y, z] each).
_AXIS_KEYS = {"joint.base_axes": "base_axes", "joint.platform_axes": "platform_axes"}


def _drive(values: dict[str, Any], base: Drive | None) -> Drive | None:
    """The drive of a dotted mapping: ``base`` with the ``drive.*`` values changed, or a new
    drive from them if ``base`` is None; ``base`` itself when none is given."""
    changes = {key.split(".", 1)[1]: value for key, value in values.items()
               if key.startswith("drive.")}
    if not changes:
        return base
    return Drive.from_parameters(changes, base)


def _unit_rows(vectors: np.ndarray) -> np.ndarray:
    """Rows scaled to unit length, read-only, shape (n, 3)."""
    return read_only(vectors / np.linalg.norm(vectors, axis=-1, keepdims=True))


@dataclass(frozen=True)
class Platform:
    """A Stewart-Gough motion platform.

    Parameters
    ----------
    geometry : SeedGeometry or JointGeometry
        Where the twelve joints are.
    payload : Payload
        Platform plus cab.
    actuator : Actuator
        Stroke, speed, force limits, leg diameter and friction.
    neutral_height : float
        z of the platform frame's origin o at the neutral pose [m].
    gravity : float
        [m/s²], acting along -Z.
    legs : Legs
        Masses of the legs' cylinders and pistons (default: massless, the seed's model).
    drive : Drive or None
        The legs' servo motor, gearing and ball screw (default: none, and nothing about the
        platform depends on it; :mod:`hexamodel.dynamics.drives` uses it).
    joint_limits : JointLimits
        The joints' largest angles from their mounting axes (default: none).

    Raises
    ------
    ValueError
        Naming the parameter, if the platform cannot exist: the neutral pose outside the
        stroke or beyond a joint's angle limit, or legs that intersect or pass closer than
        ``actuator.diameter`` there.
    """

    geometry: Geometry
    payload: Payload
    actuator: Actuator
    neutral_height: float = 1.6
    gravity: float = STANDARD_GRAVITY
    legs: Legs = Legs()
    drive: Drive | None = None
    joint_limits: JointLimits = JointLimits()

    def __post_init__(self) -> None:
        if not isinstance(self.geometry, SeedGeometry | JointGeometry):
            raise ValueError("geometry must be a SeedGeometry or a JointGeometry")
        if not isinstance(self.payload, Payload):
            raise ValueError("payload must be a Payload")
        if not isinstance(self.actuator, Actuator):
            raise ValueError("actuator must be an Actuator")
        if not isinstance(self.legs, Legs):
            raise ValueError("legs must be a Legs")
        if self.drive is not None and not isinstance(self.drive, Drive):
            raise ValueError("drive must be a Drive or None")
        if not isinstance(self.joint_limits, JointLimits):
            raise ValueError("joint_limits must be a JointLimits")
        for body in ("cylinder", "piston"):
            com = getattr(self.legs, f"{body}_com")
            if com > self.actuator.min_length:
                raise ValueError(
                    f"leg.{body}_com = {com} m lies beyond the shortest leg "
                    f"(actuator.min_length = {self.actuator.min_length} m)"
                )
        _validate.store_floats(self, {"neutral_height": "neutral_height", "gravity": "gravity"})
        _validate.positive("neutral_height", self.neutral_height)
        _validate.non_negative("gravity", self.gravity)
        self._check_neutral_pose()
        self._check_neutral_joint_angles()

    def _check_neutral_joint_angles(self) -> None:
        """With mounting axes given, every neutral leg within its joints' limits."""
        limits = self.joint_limits
        if not limits.limited or (limits.base_axes is None and limits.platform_axes is None):
            return  # the default axes are the neutral legs: both angles are zero there
        angles = kinematics.joint_angles(self, self.neutral_pose)
        for side, values in (("base", angles.base), ("platform", angles.platform)):
            limit = getattr(limits, f"{side}_max_angle")
            if getattr(limits, f"{side}_limited") and np.any(values > limit):
                leg = int(np.argmax(values))
                raise ValueError(
                    f"joint.{side}_axes: at the neutral pose leg {leg + 1} is "
                    f"{math.degrees(values[leg]):.2f} deg from its {side} joint's axis, beyond "
                    f"joint.{side}_max_angle = {limit} rad ({math.degrees(limit):.2f} deg)"
                )

    def _check_neutral_pose(self) -> None:
        lengths = self.inverse_kinematics(self.neutral_pose)
        low, high = self.actuator.min_length, self.actuator.max_length
        for leg, length in enumerate(lengths, start=1):
            if not low <= length <= high:
                raise ValueError(
                    f"neutral_height: at the neutral pose leg {leg} is {length:.4f} m long, "
                    f"outside the stroke [actuator.min_length, actuator.max_length] = "
                    f"[{low}, {high}] m"
                )
        platform_joints = self.neutral_pose[:3] + self.platform_joints
        shares_joint = np.any(
            [
                np.linalg.norm(ends[LEG_PAIRS[:, 0]] - ends[LEG_PAIRS[:, 1]], axis=-1) < 1e-9
                for ends in (self.base_joints, platform_joints)
            ],
            axis=0,
        )
        gaps = segment_distances(self.base_joints, platform_joints, LEG_PAIRS)
        for (i, j), gap, shared in zip(LEG_PAIRS, gaps, shares_joint, strict=True):
            if not shared and gap < max(self.actuator.diameter, 1e-9):
                if gap < 1e-9:
                    hint = (" (in the seed layout, base.pair_offset and platform.pair_offset "
                            "need opposite signs)" if isinstance(self.geometry, SeedGeometry)
                            else "")
                    raise ValueError(
                        f"geometry: legs {i + 1} and {j + 1} intersect at the neutral pose{hint}"
                    )
                raise ValueError(
                    f"geometry: legs {i + 1} and {j + 1} pass {gap:.4f} m apart at the neutral "
                    f"pose, closer than actuator.diameter = {self.actuator.diameter} m"
                )

    # -- construction ---------------------------------------------------------------------

    @classmethod
    def default(cls) -> Platform:
        """The default helicopter-simulator platform (1.5 t cab; the docs' Conventions page)."""
        base_angle, platform_angle = math.radians(50.0), math.radians(10.0)
        return cls(
            geometry=SeedGeometry(
                base_radius=1.6 * math.cos(base_angle),
                base_pair_offset=1.6 * math.sin(base_angle),
                base_joint_height=0.0,
                platform_radius=1.1 * math.cos(platform_angle),
                platform_pair_offset=-1.1 * math.sin(platform_angle),
                platform_joint_depth=0.0,
            ),
            payload=Payload(mass=1500.0, Ixx=1500.0, Iyy=1500.0, Izz=1800.0, com_z=0.8),
            actuator=Actuator(min_length=1.606, max_length=2.206, max_velocity=0.8,
                              max_force=20e3, diameter=0.1, viscous_friction=1000.0,
                              coulomb_friction=300.0, coulomb_smoothing_velocity=0.01),
            neutral_height=1.6,
            gravity=STANDARD_GRAVITY,
            legs=Legs.electric_1500kg(),
        )

    def seed_model(self) -> Platform:
        """This platform with massless legs and frictionless actuators: the seed's model."""
        actuator = dataclasses.replace(self.actuator, viscous_friction=0.0, coulomb_friction=0.0)
        return dataclasses.replace(self, legs=Legs(), actuator=actuator)

    def parameters(self) -> dict[str, Any]:
        """The platform as a flat mapping of dotted names (``"payload.mass"``) to values.

        A :class:`JointGeometry` appears as ``base.joints`` and ``platform.joints`` (lists of
        six ``[x, y, z]``) instead of the six seed parameters.
        """
        values: dict[str, Any] = {}
        if isinstance(self.geometry, SeedGeometry):
            for key, attribute in _GEOMETRY_KEYS.items():
                values[key] = float(getattr(self.geometry, attribute))
        else:
            for key, attribute in _JOINT_KEYS.items():
                values[key] = getattr(self.geometry, attribute).tolist()
        values["neutral_height"] = float(self.neutral_height)
        for section, part in (("payload", self.payload), ("actuator", self.actuator),
                              ("leg", self.legs)):
            for item in dataclasses.fields(part):
                values[f"{section}.{item.name}"] = float(getattr(part, item.name))
        limits = self.joint_limits
        values["joint.base_max_angle"] = float(limits.base_max_angle)
        values["joint.platform_max_angle"] = float(limits.platform_max_angle)
        values["gravity"] = float(self.gravity)
        for key, attribute in _AXIS_KEYS.items():  # mounting axes, only where given
            axes = getattr(limits, attribute)
            if axes is not None:
                values[key] = axes.tolist()
        if self.drive is not None:  # the optional [drive] table, last
            values.update(self.drive.parameters())
        return values

    @classmethod
    def from_parameters(cls, values: dict[str, Any], base: Platform | None = None) -> Platform:
        """Build a platform from dotted names; missing names keep ``base``'s values.

        Parameters
        ----------
        values : dict
            Dotted names as in :meth:`parameters`.
        base : Platform, optional
            Where unspecified parameters come from (default: :meth:`default`).

        Raises
        ------
        ValueError
            For an unknown name, a bad value, or a platform that cannot exist.
        """
        base = cls.default() if base is None else base
        known = ({info.name for info in PARAMETERS} | set(_JOINT_KEYS) | set(_AXIS_KEYS)
                 | {info.name for info in DRIVE_PARAMETERS})
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown parameter(s): {', '.join(unknown)}")
        seed_given = [key for key in _GEOMETRY_KEYS if key in values]
        joints_given = [key for key in _JOINT_KEYS if key in values]
        if seed_given and joints_given:
            raise ValueError(
                f"give either the seed layout ({', '.join(seed_given)}) or explicit joints "
                f"({', '.join(joints_given)}), not both"
            )
        if joints_given:
            if len(joints_given) != 2:
                raise ValueError("base.joints and platform.joints must be given together")
            geometry: Geometry = JointGeometry(values["base.joints"], values["platform.joints"])
        elif isinstance(base.geometry, SeedGeometry):
            geometry = dataclasses.replace(
                base.geometry, **{_GEOMETRY_KEYS[key]: values[key] for key in seed_given}
            )
        elif seed_given:
            raise ValueError(
                f"{', '.join(seed_given)}: this platform's joints are given explicitly "
                f"(base.joints, platform.joints), so the seed layout's parameters do not apply"
            )
        else:
            geometry = base.geometry

        def section(name: str, part: Any) -> Any:
            changes = {
                key.split(".", 1)[1]: value for key, value in values.items()
                if key.startswith(name + ".")
            }
            return dataclasses.replace(part, **changes)

        return cls(
            geometry=geometry,
            payload=section("payload", base.payload),
            actuator=section("actuator", base.actuator),
            neutral_height=values.get("neutral_height", base.neutral_height),
            gravity=values.get("gravity", base.gravity),
            legs=section("leg", base.legs),
            joint_limits=section("joint", base.joint_limits),
            drive=_drive(values, base.drive),
        )

    def replace(self, **values: Any) -> Platform:
        """A copy with some dotted-name parameters changed, e.g.
        ``platform.replace(**{"payload.mass": 1200.0})``; validated like a new platform."""
        return Platform.from_parameters(values, base=self)

    @classmethod
    def from_file(cls, path: str | PathLike) -> Platform:
        """Load a TOML configuration (see :mod:`hexamodel.model.files`); ``ValueError`` names the
        file and the bad or unknown key."""
        platform_values, washout_values = files.read_tables(path)
        try:
            # A platform file's [washout] table is checked too (it is not part of the
            # platform): a bad one is refused now, not when the cueing first runs.
            WashoutParameters.from_parameters(washout_values)
            return cls.from_parameters(platform_values)
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None

    def to_file(self, path: str | PathLike) -> None:
        """Save as a TOML configuration that :meth:`from_file` reads back exactly."""
        files.write_file(path, self.parameters())

    # -- derived quantities -----------------------------------------------------------------

    @cached_property
    def base_joints(self) -> np.ndarray:
        """Base joints B_i in the base frame, shape (6, 3) [m]."""
        return self.geometry.base_joints

    @cached_property
    def platform_joints(self) -> np.ndarray:
        """Platform joints A_i in the platform frame, shape (6, 3) [m]."""
        return self.geometry.platform_joints

    @cached_property
    def base_joint_axes(self) -> np.ndarray:
        """Mounting axes of the base joints in the base frame, unit vectors, shape (6, 3):
        ``joint_limits.base_axes``, or the legs' directions at the neutral pose."""
        axes = self.joint_limits.base_axes
        return self._neutral_directions if axes is None else _unit_rows(axes)

    @cached_property
    def platform_joint_axes(self) -> np.ndarray:
        """Mounting axes of the platform joints in the platform frame, unit vectors, shape
        (6, 3): ``joint_limits.platform_axes``, or the legs' directions at the neutral pose
        (where the platform frame is parallel to the base frame)."""
        axes = self.joint_limits.platform_axes
        return self._neutral_directions if axes is None else _unit_rows(axes)

    @cached_property
    def _neutral_directions(self) -> np.ndarray:
        directions = kinematics.leg_geometry(self, self.neutral_pose).directions
        return read_only(np.array(directions))

    @cached_property
    def payload_com(self) -> np.ndarray:
        """Payload centre of mass in the platform frame, shape (3,) [m]."""
        return self.payload.com

    @property
    def neutral_pose(self) -> np.ndarray:
        """Absolute neutral pose ``[0, 0, neutral_height, 0, 0, 0]``, shape (6,)."""
        return np.array([0.0, 0.0, self.neutral_height, 0.0, 0.0, 0.0])

    def absolute_pose(self, relative_pose: np.ndarray) -> np.ndarray:
        """Absolute pose from a pose relative to neutral (as files give it); shape (..., 6)."""
        return np.asarray(relative_pose, dtype=float) + self.neutral_pose

    def relative_pose(self, absolute_pose: np.ndarray) -> np.ndarray:
        """Pose relative to neutral from an absolute pose; shape (..., 6)."""
        return np.asarray(absolute_pose, dtype=float) - self.neutral_pose

    # -- kinematics and dynamics (see the modules for the details) ---------------------------

    def inverse_kinematics(self, pose: np.ndarray, *,
                           compiled: bool | None = None) -> np.ndarray:
        """Leg lengths [m], shape (..., 6), at absolute poses ``(..., 6)``."""
        return kinematics.inverse_kinematics(self, pose, compiled=compiled)

    def jacobian(self, pose: np.ndarray, *, compiled: bool | None = None) -> np.ndarray:
        """``J`` with ``leg rates = J @ pose rates``, shape (..., 6, 6)."""
        return kinematics.jacobian(self, pose, compiled=compiled)

    def forward_kinematics(self, lengths: np.ndarray, guess: np.ndarray | None = None,
                           **options: Any) -> np.ndarray:
        """Absolute pose from leg lengths ``(..., 6)``; raises ``ConvergenceError``."""
        return kinematics.forward_kinematics(self, lengths, guess, **options)

    def solve_forward_kinematics(self, lengths: np.ndarray, guess: np.ndarray | None = None,
                                 **options: Any) -> kinematics.ForwardKinematicsResult:
        """Forward kinematics returning a result with per-sample convergence."""
        return kinematics.solve_forward_kinematics(self, lengths, guess, **options)

    def leg_velocities(self, pose: np.ndarray, pose_rate: np.ndarray, *,
                       compiled: bool | None = None) -> np.ndarray:
        """Leg speeds [m/s], shape (..., 6)."""
        return kinematics.leg_velocities(self, pose, pose_rate, compiled=compiled)

    def leg_accelerations(self, pose: np.ndarray, pose_rate: np.ndarray,
                          pose_acceleration: np.ndarray, *,
                          compiled: bool | None = None) -> np.ndarray:
        """Leg accelerations [m/s²], shape (..., 6)."""
        return kinematics.leg_accelerations(self, pose, pose_rate, pose_acceleration,
                                            compiled=compiled)

    def condition_number(self, pose: np.ndarray, *,
                         compiled: bool | None = None) -> np.ndarray:
        """Condition number of the scaled twist Jacobian, shape (...,)."""
        return kinematics.condition_number(self, pose, compiled=compiled)

    def is_singular(self, pose: np.ndarray,
                    threshold: float = kinematics.SINGULARITY_THRESHOLD) -> np.ndarray:
        """True where the condition number exceeds ``threshold``, shape (...,)."""
        return kinematics.is_singular(self, pose, threshold)

    def inverse_dynamics(self, pose: np.ndarray, pose_rate: np.ndarray,
                         pose_acceleration: np.ndarray, *, legs: bool = True,
                         friction: bool = True, compiled: bool | None = None) -> np.ndarray:
        """Actuator forces [N], + = pushing, shape (..., 6): payload, legs and friction.

        ``legs=False, friction=False`` gives the seed's model (massless legs, no friction);
        see :func:`hexamodel.dynamics.legs.inverse_dynamics` (also for ``compiled``).
        """
        return leg_dynamics.inverse_dynamics(self, pose, pose_rate, pose_acceleration,
                                             legs=legs, friction=friction, compiled=compiled)

    def mass_matrix(self, pose: np.ndarray, *, legs: bool = True) -> np.ndarray:
        """Mass matrix in pose coordinates (payload and, by default, legs); (..., 6, 6)."""
        if not legs:
            return payload_dynamics.payload_mass_matrix(self, pose)
        return leg_dynamics.mass_matrix(self, pose)

    def static_leg_forces(self, pose: np.ndarray | None = None) -> np.ndarray:
        """Leg forces holding the payload at rest [N], shape (..., 6) (default: neutral)."""
        pose = self.neutral_pose if pose is None else np.asarray(pose, dtype=float)
        zeros = np.zeros_like(pose)
        return self.inverse_dynamics(pose, zeros, zeros)
