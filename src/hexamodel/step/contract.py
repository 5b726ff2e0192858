"""The single-sample step's contract, defined once: names, slots, the limit rule, the constants.

Every implementation of the step (the Python kernel :mod:`hexamodel.step.python_kernel`, the
compiled one ``hexastep.c`` loaded by :mod:`hexamodel.step.native`, the batched core behind
:class:`hexamodel.step.reference.CoreStepModel`) writes its result in the slots below, and
every consumer reads them from here: the FMU's variable table (:mod:`hexamodel.fmi.variables`),
the FMU host (:mod:`hexamodel.fmi.host`), the results files (:mod:`hexamodel.io.results`) and
the simulation's limit flags (:class:`hexamodel.analysis.simulation.SimulationResult`).

- **Inputs**: the pose relative to neutral, its rate and its acceleration (:data:`INPUTS`,
  18 values, Euler-angle rates), or in motion-cueing mode the aircraft's specific force and
  body rates (:data:`AIRCRAFT_INPUTS`).
- **Outputs**: 19 slots (:data:`OUTPUTS`): six leg lengths [m], six leg speeds [m/s], six
  actuator forces [N], the condition number; then the status :data:`STATUS`; in
  motion-cueing mode also :data:`CUEING_OUTPUTS` and :data:`CUEING_STATUS`.
- **The limit rule** (:func:`within_limits`): every value finite, every leg inside
  ``[min_length, max_length]``, ``|speed| <= max_velocity``, ``|force| <= max_force``, within
  its joints' angle limits (``u . n >= cos(limit)`` at each end, where the platform has
  them), and the condition number at most the singularity threshold.
- **Packed constants** (:data:`CONSTANTS`, :func:`pack_constants`): the platform's numbers in
  the order the compiled step reads them; :data:`LAYOUT` is the version both sides check.
- **Communication points** (:func:`communication_problem`, :data:`COMMUNICATION_TOLERANCE`):
  FMI's rule for ``doStep(t, h)``, which every FMU enforces with the same message.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from hexamodel.constants import AXES
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

LEGS = range(1, 7)

#: The step's inputs in slot order: pose, rate, acceleration, relative to neutral.
INPUTS: tuple[str, ...] = tuple(f"{block}.{axis}" for block in ("pose", "vel", "acc")
                                for axis in AXES)
#: The aircraft inputs of motion-cueing mode (aircraft body axes, SI).
AIRCRAFT_INPUTS: tuple[str, ...] = tuple(f"aircraft.{name}" for name in
                                         ("f_x", "f_y", "f_z", "p", "q", "r"))

LENGTHS = tuple(f"leg.length[{leg}]" for leg in LEGS)
VELOCITIES = tuple(f"leg.velocity[{leg}]" for leg in LEGS)
FORCES = tuple(f"leg.force[{leg}]" for leg in LEGS)
CONDITION = "jacobian.condition"
#: The 19 Real outputs in slot order.
OUTPUTS: tuple[str, ...] = (*LENGTHS, *VELOCITIES, *FORCES, CONDITION)
#: Where each quantity sits in :data:`OUTPUTS`.
SLOTS = {"lengths": slice(0, 6), "velocities": slice(6, 12), "forces": slice(12, 18),
         "condition": 18}
#: Status outputs: this step within the limits (Boolean), steps so far that were not (Integer).
STATUS: tuple[str, ...] = ("limits.ok", "limits.violations")
#: Motion-cueing outputs: the command sent to the platform (relative to neutral), then the
#: cues felt at the pilot's head (aircraft body axes).
CUEING_OUTPUTS: tuple[str, ...] = (
    *(f"command.{axis}" for axis in AXES),
    *(f"cue.{name}" for name in ("f_x", "f_y", "f_z", "p", "q", "r")),
)
#: The safety layer scaled the washout's command at this step (Boolean).
CUEING_STATUS = "cueing.limited"

#: Version of the packed-constant layout; the compiled step reports the same number.
LAYOUT = 3
#: The packed constants in order: name and count.
CONSTANTS: tuple[tuple[str, int], ...] = (
    ("joints", 36),            # per leg: base joint b (3), platform joint a (3) [m]
    ("mass", 1),               # payload mass [kg]
    ("inertia", 6),            # tensor entries xx, yy, zz, xy, xz, yz, platform axes [kg m²]
    ("com", 3),                # centre of mass in the platform frame [m]
    ("gravity", 1),            # [m/s²]
    ("scale", 1),              # platform joint-circle radius [m]
    ("leg_terms", 5),          # see leg_terms()
    ("legs_have_mass", 1),     # 0 or 1
    ("friction", 3),           # viscous [N s/m], Coulomb [N], smoothing speed [m/s]
    ("has_friction", 1),       # 0 or 1
    ("limits", 5),             # min, max length [m], speed [m/s], force [N], max condition
    ("joint_axes", 36),        # per leg: base joint axis n_B (3, base frame), platform
                               # joint axis n_P (3, platform frame), unit vectors
    ("joint_limits", 2),       # cos of the base, platform joints' limits; -2: no limit
)
CONSTANT_COUNT = sum(count for _, count in CONSTANTS)


def leg_terms(platform: Platform) -> tuple[float, ...]:
    """Constants of the legs' inertia and weight in the step (:mod:`hexamodel.dynamics.legs`).

    The force each leg demands at its platform joint is
    ``f = F_2 + P (e_1 F_1 - e_2 F_2 + (I_1 + I_2) u'') / l`` with ``F_1 = m_1 (e_1 u'' - g)``,
    ``F_2 = m_2 (A'' - e_2 u'' - g)`` and ``P = 1 - u u^T``, gathered as
    ``t = (K u'' - m_2 e_2 A'' + (m_1 e_1 - m_2 e_2) g e_z) / l`` with
    ``K = m_1 e_1² + m_2 e_2² + I_1 + I_2``, so ``f = F_2 + t - u (u . t)``. The last term lies
    along the leg: its wrench is the leg's own unit wrench, so it changes that leg's force by
    exactly ``-(u . t)``; the step balances ``F_2 + t`` and subtracts ``u . t`` from each force.

    Returns
    -------
    tuple of 5 float
        ``m_2``, ``m_2 e_2``, ``K``, ``(m_1 e_1 - m_2 e_2) g`` and ``m_2 g``.
    """
    legs, g = platform.legs, float(platform.gravity)
    m1, e1 = float(legs.cylinder_mass), float(legs.cylinder_com)
    m2, e2 = float(legs.piston_mass), float(legs.piston_com)
    inertia = float(legs.cylinder_inertia) + float(legs.piston_inertia)
    return (m2, m2 * e2, m1 * e1 * e1 + m2 * e2 * e2 + inertia, (m1 * e1 - m2 * e2) * g,
            m2 * g)


def pack_constants(platform: Platform,
                   singularity_threshold: float = SINGULARITY_THRESHOLD) -> tuple[float, ...]:
    """The platform's constants in the layout of :data:`CONSTANTS` (what ``hexastep.c`` reads).

    Raises
    ------
    ValueError
        If the neutral pose is not ``[0, 0, h, 0, 0, 0]`` (the step adds ``h`` to z only).
    """
    neutral = platform.neutral_pose
    if np.any(neutral[[0, 1, 3, 4, 5]] != 0.0):
        raise ValueError("the step assumes a neutral pose [0, 0, h, 0, 0, 0]")
    joints = [float(c) for base, arm in zip(platform.base_joints, platform.platform_joints,
                                            strict=True) for c in (*base, *arm)]
    payload, actuator, legs = platform.payload, platform.actuator, platform.legs
    terms = leg_terms(platform)
    massive = any(float(value) != 0.0 for value in (
        legs.cylinder_mass, legs.cylinder_com, legs.piston_mass, legs.piston_com,
        legs.cylinder_inertia, legs.piston_inertia))
    friction = (float(actuator.viscous_friction), float(actuator.coulomb_friction),
                float(actuator.coulomb_smoothing_velocity))
    packed = (*joints, float(payload.mass), *inertia_entries(payload),
              *(float(c) for c in payload.com), float(platform.gravity),
              float(platform.geometry.platform_scale), *terms, float(massive), *friction,
              float(friction[0] != 0.0 or friction[1] != 0.0),
              *limit_values(platform, singularity_threshold), *joint_axes(platform),
              *platform.joint_limits.cosine_limits())
    assert len(packed) == CONSTANT_COUNT
    return packed


def joint_axes(platform: Platform) -> tuple[float, ...]:
    """The joints' mounting axes, per leg ``n_B`` (base frame) then ``n_P`` (platform frame):
    36 floats (unit vectors)."""
    return tuple(float(c) for base, top in zip(platform.base_joint_axes,
                                                platform.platform_joint_axes, strict=True)
                 for c in (*base, *top))


def inertia_entries(payload) -> tuple[float, ...]:
    """The inertia tensor's six entries ``xx, yy, zz, xy, xz, yz`` [kg m²]: ``Ixx, Iyy, Izz,
    -Ixy, -Ixz, -Iyz`` (:attr:`hexamodel.model.parts.Payload.inertia_tensor`)."""
    return (float(payload.Ixx), float(payload.Iyy), float(payload.Izz), -float(payload.Ixy),
            -float(payload.Ixz), -float(payload.Iyz))


def limit_values(platform: Platform,
                 singularity_threshold: float = SINGULARITY_THRESHOLD) -> tuple[float, ...]:
    """``(min_length, max_length, max_velocity, max_force, max_condition)`` of the rule."""
    actuator = platform.actuator
    return (float(actuator.min_length), float(actuator.max_length),
            float(actuator.max_velocity), float(actuator.max_force),
            float(singularity_threshold))


class StepResult(NamedTuple):
    """The platform's legs at one sample (from :meth:`StepModel.evaluate`).

    Attributes
    ----------
    lengths, velocities, forces : tuple of 6 float
        Leg lengths [m], speeds [m/s] and actuator forces [N] (+ = pushing; NaN or huge at a
        singular pose).
    condition : float
        Condition number of the scaled twist Jacobian (from the eigenvalues of the legs' Gram
        matrix: relative error about ``eps * condition**2``, so above about 1e7 it says only
        "singular").
    limits_ok : bool
        Every leg within stroke, speed, force and joint-angle limits and the pose not
        near-singular, as :func:`within_limits`.
    """

    lengths: tuple[float, ...]
    velocities: tuple[float, ...]
    forces: tuple[float, ...]
    condition: float
    limits_ok: bool

    @classmethod
    def from_slots(cls, out, limits_ok: bool) -> StepResult:
        """A result from the 19 output slots (:data:`OUTPUTS`) and the limit flag."""
        return cls(tuple(out[0:6]), tuple(out[6:12]), tuple(out[12:18]), out[18],
                   bool(limits_ok))


class Limits:
    """The limit rule for one sample in plain floats (the step's hot path).

    Parameters
    ----------
    platform : Platform
    singularity_threshold : float
    """

    def __init__(self, platform: Platform,
                 singularity_threshold: float = SINGULARITY_THRESHOLD) -> None:
        self.low, self.high, self.speed, self.force, self.threshold = limit_values(
            platform, singularity_threshold)
        #: cos of the joints' limits (-2: none), and whether either side has one.
        self.base_cosine, self.platform_cosine = platform.joint_limits.cosine_limits()
        self.joints = platform.joint_limits.limited

    def joints_ok(self, base_cosines, platform_cosines) -> bool:
        """Every leg within its joints' angle limits, from the cosines ``u . n`` (sequences
        of 6 floats): ``u . n >= cos(limit)`` on each side (always true on a side without a
        limit; false for NaN)."""
        base, top = self.base_cosine, self.platform_cosine
        return all(b >= base and t >= top
                   for b, t in zip(base_cosines, platform_cosines, strict=True))

    def ok(self, lengths, velocities, forces, condition) -> bool:
        """:func:`within_limits` for one sample (sequences of 6 floats and a float)."""
        # min/max may skip a NaN, so finiteness is checked first (a NaN or inf makes the
        # sum's difference with itself NaN).
        total = sum(lengths) + sum(velocities) + sum(forces)
        speed, force = self.speed, self.force
        return (
            total - total == 0.0
            and condition <= self.threshold
            and min(lengths) >= self.low and max(lengths) <= self.high
            and min(velocities) >= -speed and max(velocities) <= speed
            and min(forces) >= -force and max(forces) <= force
        )


def within_limits(platform: Platform, lengths: np.ndarray, velocities: np.ndarray,
                  forces: np.ndarray, condition: np.ndarray,
                  singularity_threshold: float = SINGULARITY_THRESHOLD, *,
                  joint_cosines: tuple[np.ndarray, np.ndarray] | None = None,
                  ) -> dict[str, np.ndarray]:
    """The limit rule over a batch, part by part.

    Parameters
    ----------
    lengths, velocities, forces : array_like, shape (..., 6)
    condition : array_like, shape (...,)
    joint_cosines : (base, platform), each array_like of shape (..., 6), optional
        ``u . n`` at each leg's joints (:class:`hexamodel.kinematics.JointAngles`); needed
        when the platform has joint-angle limits.

    Returns
    -------
    dict of numpy.ndarray
        ``stroke``, ``speed``, ``force``, ``joint`` (each ``(..., 6)`` bool, False for NaN)
        and ``singular`` (``(...,)`` bool, True for NaN); a sample is within the limits where
        every leg is in stroke, speed, force and joint angle and the pose is not singular.

    Raises
    ------
    ValueError
        If the platform has joint-angle limits and ``joint_cosines`` is not given.
    """
    low, high, speed, force, threshold = limit_values(platform, singularity_threshold)
    lengths, velocities, forces, condition = (np.asarray(a, dtype=float) for a in (
        lengths, velocities, forces, condition))
    if joint_cosines is None:
        if platform.joint_limits.limited:
            raise ValueError("joint_cosines: the platform has joint-angle limits, so the rule "
                             "needs the legs' angles at their joints")
        joint = np.ones(lengths.shape, dtype=bool)
    else:
        base, top = platform.joint_limits.cosine_limits()
        joint = ((np.asarray(joint_cosines[0], dtype=float) >= base)
                 & (np.asarray(joint_cosines[1], dtype=float) >= top))
    return {
        "stroke": (lengths >= low) & (lengths <= high),
        "speed": np.abs(velocities) <= speed,
        "force": np.abs(forces) <= force,
        "joint": joint,
        "singular": ~(condition <= threshold),
    }


def finite(values) -> bool:
    """True when every value of a sequence of floats is finite (cheap for the hot path)."""
    total = sum(values)
    return total - total == 0.0 or all(map(math.isfinite, values))


#: Relative rounding a communication point may carry: ``doStep(t, h)`` must start where the
#: previous step ended, ``t = t_prev + h_prev`` (the start time at the first step), to within
#: this times ``max(|t_prev + h_prev|, h)``. Hosts that add their steps up, or multiply them
#: out (``t = k h``), differ from the FMU's sum by a few units in the last place (1e-16
#: relative); a jump of the host's clock is far beyond it. The standalone FMUs read it from
#: their generated header (``HEXA_TIME_TOLERANCE``).
COMMUNICATION_TOLERANCE = 1e-9


def communication_problem(expected: float, t: float, h: float) -> str:
    """Why ``doStep(t, h)`` breaks FMI's calling rules after a step that ended at ``expected``
    (the start time before the first step), or ``""``: ``h`` must be positive and finite and
    ``t`` must be ``expected`` (:data:`COMMUNICATION_TOLERANCE`). The standalone FMUs
    (``fmu_src/hexa_fmu.c``) say the same, word for word."""
    if not (math.isfinite(h) and h > 0.0):
        return f"the communication step size h = {h!r} s is not positive and finite"
    scale = max(abs(expected), h)
    if not abs(t - expected) <= COMMUNICATION_TOLERANCE * scale:
        return (f"t = {t!r} s does not continue from the previous step's end {expected!r} s "
                f"(t must be the previous t + h, to {COMMUNICATION_TOLERANCE!r} relative)")
    return ""
