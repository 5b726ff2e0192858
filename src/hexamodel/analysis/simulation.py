"""Run a platform along a trajectory: leg lengths, speeds, forces, conditioning and limits."""

from __future__ import annotations

import concurrent.futures
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from os import PathLike
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._compiled import batch as _batch
from hexamodel.analysis.summary import SimulationSummary, summarize
from hexamodel.io.results import write_results
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD, condition_number
from hexamodel.kinematics.legs import JointAngles, joint_angles_of
from hexamodel.kinematics.legs import joint_angles as joint_angles_at
from hexamodel.kinematics.platform_motion import platform_motion
from hexamodel.plotting.simulation import plot_simulation
from hexamodel.step.contract import limit_values, within_limits

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform
    from hexamodel.trajectories.trajectory import Trajectory


@dataclass(frozen=True)
class SimulationResult:
    """Leg quantities along a trajectory (from :func:`simulate`); time first.

    Attributes
    ----------
    trajectory : Trajectory
    lengths, velocities, accelerations, forces : (T, 6)
        Leg lengths [m], speeds [m/s], accelerations [m/s²] and actuator forces [N].
    condition : (T,)
        Condition number of the scaled twist Jacobian.
    within_stroke, within_speed, within_force : (T, 6) bool
        Each leg inside its actuator limit (see also ``within_joint``).
    singular : (T,) bool
        Condition number above the singularity threshold.
    platform : Platform or None
        The platform simulated (for :meth:`summary`).
    singularity_threshold : float
    base_joint_angles, platform_joint_angles : (T, 6) or None
        Each leg's angle from its base and platform joints' mounting axes [rad]
        (:func:`hexamodel.kinematics.joint_angles`).
    within_joint : (T, 6) bool or None
        Each leg within both joints' angle limits (all True without limits).
    """

    trajectory: Trajectory
    lengths: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    forces: np.ndarray
    condition: np.ndarray
    within_stroke: np.ndarray
    within_speed: np.ndarray
    within_force: np.ndarray
    singular: np.ndarray
    platform: Platform | None = field(default=None, repr=False)
    singularity_threshold: float = SINGULARITY_THRESHOLD
    base_joint_angles: np.ndarray | None = field(default=None, repr=False)
    platform_joint_angles: np.ndarray | None = field(default=None, repr=False)
    within_joint: np.ndarray | None = field(default=None, repr=False)

    @property
    def time(self) -> np.ndarray:
        """Sample times [s], shape (T,)."""
        return self.trajectory.time

    @cached_property
    def limits_ok(self) -> np.ndarray:
        """Every leg inside every limit and no singularity, per sample; shape (T,) (computed
        once, read-only: the summary, the report and :attr:`feasible` each read it)."""
        legs_ok = self.within_stroke & self.within_speed & self.within_force
        if self.within_joint is not None:
            legs_ok = legs_ok & self.within_joint
        ok = np.all(legs_ok, axis=-1) & ~self.singular
        ok.flags.writeable = False
        return ok

    @property
    def actuator_usage(self) -> dict[str, np.ndarray]:
        """Each leg's usage of its actuator's limits, per sample: ``"stroke"``
        ``|L - L_mid| / (stroke / 2)`` (0 at mid-stroke, 1 at either end), ``"speed"``
        ``|v| / max_velocity`` and ``"force"`` ``|F| / max_force``, shape (T, 6) each,
        dimensionless (1 is at the limit), with :attr:`platform`'s actuator.

        Raises
        ------
        ValueError
            If the result does not know its platform.
        """
        if self.platform is None:
            raise ValueError("platform: the result does not say which platform it was "
                             "simulated with, so it has no limits")
        actuator = self.platform.actuator
        middle = 0.5 * (actuator.min_length + actuator.max_length)
        return {"stroke": np.abs(self.lengths - middle) / (0.5 * (actuator.max_length
                                                                  - actuator.min_length)),
                "speed": np.abs(self.velocities) / actuator.max_velocity,
                "force": np.abs(self.forces) / actuator.max_force}

    def peak_usage(self) -> dict[str, float]:
        """The largest of :attr:`actuator_usage` over every leg and sample, per limit
        (``"stroke"``, ``"speed"``, ``"force"``; NaN if any sample is NaN)."""
        return {name: float(np.max(usage)) for name, usage in self.actuator_usage.items()}

    @property
    def limit_usage(self) -> np.ndarray:
        """How much of its limits each leg uses, per sample; shape (T, 6), dimensionless.

        The largest of the stroke usage ``|L - L_mid| / (stroke / 2)`` (0 at mid-stroke, 1 at
        either end), the speed usage ``|v| / max_velocity``, the force usage
        ``|F| / max_force``, with the limits of :attr:`platform`'s actuator, and, on each side
        whose joints have an angle limit, the joint usage ``angle / max_angle``: 1 is at a
        limit, above 1 beyond it.

        Raises
        ------
        ValueError
            If the result does not know its platform.
        """
        legs = self.actuator_usage
        usage = np.maximum(np.maximum(legs["stroke"], legs["speed"]), legs["force"])
        limits = self.platform.joint_limits
        for limited, angles, limit in (
                (limits.base_limited, self.base_joint_angles, limits.base_max_angle),
                (limits.platform_limited, self.platform_joint_angles,
                 limits.platform_max_angle)):
            if limited and angles is not None:
                usage = np.maximum(usage, angles / limit)
        return usage

    @property
    def feasible(self) -> bool:
        """True when the platform can fly the whole trajectory."""
        return bool(np.all(self.limits_ok))

    @classmethod
    def from_legs(cls, platform: Platform, trajectory: Trajectory, lengths: np.ndarray,
                  velocities: np.ndarray, accelerations: np.ndarray, forces: np.ndarray,
                  condition: np.ndarray,
                  singularity_threshold: float = SINGULARITY_THRESHOLD, *,
                  joint_angles: JointAngles | None = None) -> SimulationResult:
        """A result from leg quantities computed elsewhere (e.g. by the FMU), with the limit
        checks of :func:`simulate`; arrays (T, 6) and (T,) as in the attributes. The joint
        angles are computed from the trajectory's poses unless given."""
        if joint_angles is None:
            joint_angles = joint_angles_at(platform, trajectory.pose)
        within = within_limits(platform, lengths, velocities, forces, condition,
                               singularity_threshold,
                               joint_cosines=(joint_angles.base_cosine,
                                              joint_angles.platform_cosine))
        return cls._of(platform, trajectory, lengths, velocities, accelerations, forces,
                       condition, singularity_threshold, joint_angles.base,
                       joint_angles.platform, within)

    @classmethod
    def _of(cls, platform: Platform, trajectory: Trajectory, lengths: np.ndarray,
            velocities: np.ndarray, accelerations: np.ndarray, forces: np.ndarray,
            condition: np.ndarray, singularity_threshold: float, base_angles: np.ndarray,
            platform_angles: np.ndarray, within: dict[str, np.ndarray]) -> SimulationResult:
        """A result from leg quantities, the joint angles (T, 6) and their limit checks
        (``within_limits``'s dict)."""
        return cls(
            trajectory=trajectory,
            lengths=lengths,
            velocities=velocities,
            accelerations=accelerations,
            forces=forces,
            condition=condition,
            within_stroke=within["stroke"],
            within_speed=within["speed"],
            within_force=within["force"],
            singular=within["singular"],
            platform=platform,
            singularity_threshold=float(singularity_threshold),
            base_joint_angles=base_angles,
            platform_joint_angles=platform_angles,
            within_joint=within["joint"],
        )

    def summary(self) -> SimulationSummary:
        """Per-leg peaks, their times and the margins to the limits
        (:func:`hexamodel.analysis.summary.summarize`)."""
        return summarize(self)

    def to_csv(self, path: str | PathLike) -> None:
        """Write the outputs as CSV under the FMU's output names
        (:func:`hexamodel.io.results.write_results`)."""
        write_results(self, path)

    def plot(self, path: str | PathLike | None = None):
        """Leg lengths, speeds, forces and conditioning against their limits (matplotlib,
        imported only here); saved to ``path`` if given. Returns the figure."""
        return plot_simulation(self, path)


#: Samples simulated per block by numpy (bounds the memory of the batched Jacobians).
BLOCK = 50_000
#: From this many samples, the compiled path shares a trajectory between two threads (each
#: half one library call, which releases the GIL) where the machine has more than one core.
THREADED = 32_768


def simulate(
    platform: Platform,
    trajectory: Trajectory,
    singularity_threshold: float = SINGULARITY_THRESHOLD,
    progress: Callable[[float], None] | None = None,
    *,
    compiled: bool | None = None,
) -> SimulationResult:
    """Inverse kinematics and dynamics over a whole trajectory, batched.

    Parameters
    ----------
    platform : Platform
    trajectory : Trajectory
        Absolute poses with their derivatives, (T, 6) each.
    singularity_threshold : float
        Condition number above which a sample counts as singular.
    progress : callable, optional
        Called with the fraction done (0 to 1) after each block of :data:`BLOCK` samples (on
        two threads: after each half).
    compiled : bool, optional
        None (default): the compiled batch core where it builds (every quantity of a sample in
        one pass; from :data:`THREADED` samples on, the two halves of the trajectory on two
        threads), else numpy; True: compiled or :class:`~hexamodel.step.native.KernelError`;
        False: numpy (the reference).
    """
    lib = _batch.library(compiled)
    count = len(trajectory)
    outs, flags = _outputs(count)
    limits = np.array([*limit_values(platform, singularity_threshold),
                       *platform.joint_limits.cosine_limits()])

    def run(block: slice) -> int:
        pose = trajectory.pose[block]
        velocity, acceleration = trajectory.velocity[block], trajectory.acceleration[block]
        try:
            if lib is None:
                raise _batch.Refused
            _batch.simulate(lib, platform, pose, velocity, acceleration,
                            platform.geometry.platform_scale,
                            [out[block] for out in outs] + [None, None], limits,
                            [flag[block] for flag in flags])
        except _batch.Refused:   # numpy, or a sample numpy treats its own way (singular)
            for begin in range(0, len(pose), BLOCK):
                part = slice(begin, begin + BLOCK)
                rows = slice(block.start + begin, block.start + min(begin + BLOCK, len(pose)))
                *values, base_cosine, top_cosine = _simulated_block(
                    platform, pose[part], velocity[part], acceleration[part])
                for out, value in zip(outs, values, strict=True):
                    out[rows] = value
                lengths, velocities, _, forces, condition, _, _ = (out[rows] for out in outs)
                within = within_limits(platform, lengths, velocities, forces, condition,
                                       singularity_threshold,
                                       joint_cosines=(base_cosine, top_cosine))
                for flag, name in zip(flags, _FLAGS, strict=True):
                    flag[rows] = within[name]
        return len(pose)

    threads = 2 if lib is not None and count >= THREADED and (os.cpu_count() or 1) > 1 else 1
    size = -(-count // threads) if threads > 1 else BLOCK
    blocks = [slice(begin, min(begin + size, count)) for begin in range(0, count, size)]
    done = 0
    pool = concurrent.futures.ThreadPoolExecutor(threads) if threads > 1 else None
    try:
        for finished in (pool.map(run, blocks) if pool is not None else map(run, blocks)):
            done += finished
            if progress is not None:
                progress(done / count)
    finally:
        if pool is not None:
            pool.shutdown()
    lengths, velocities, accelerations, forces, condition, base, top = outs
    return SimulationResult._of(platform, trajectory, lengths, velocities, accelerations,
                                forces, condition, float(singularity_threshold), base, top,
                                dict(zip(_FLAGS, flags, strict=True)))


def _outputs(count: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """simulate's outputs for ``count`` samples, C-contiguous views of one allocation:
    lengths, speeds, accelerations, forces (T, 6), condition (T,), base and platform joint
    angles (T, 6) (float); the limit rule's stroke, speed, force, joint (T, 6) and singular
    (T,) (bool).

    One block, not fourteen arrays: numpy asks the kernel for huge pages for an allocation of
    4 MiB or more; at 60 001 samples, fourteen arrays first touched in 4 KiB pages cost
    about a third as much as the whole pass."""
    floats, booleans = [(count, 6)] * 4 + [(count,)] + [(count, 6)] * 2, [(count, 6)] * 4 + [
        (count,)]
    sizes = [8 * int(np.prod(shape)) for shape in floats] + [int(np.prod(shape))
                                                               for shape in booleans]
    memory = np.empty(sum(sizes), dtype=np.uint8)
    views, offset = [], 0
    for shape, size, dtype in zip(floats + booleans, sizes, [np.float64] * len(floats)
                                  + [np.bool_] * len(booleans), strict=True):
        views.append(memory[offset:offset + size].view(dtype).reshape(shape))
        offset += size
    return views[:len(floats)], views[len(floats):]


#: The parts of the limit rule, in ``hexa_batch_simulate``'s order (within_limits' keys).
_FLAGS = ("stroke", "speed", "force", "joint", "singular")


def _simulated_block(platform: Platform, pose: np.ndarray, velocity: np.ndarray,
                     acceleration: np.ndarray) -> tuple:
    """The numpy core's quantities of :func:`simulate` for one block of samples."""
    motion = platform_motion(platform, pose, velocity, acceleration)
    forces = platform.inverse_dynamics(pose, velocity, acceleration, compiled=False)
    angles = joint_angles_of(platform, motion.legs)
    return (motion.legs.lengths, motion.leg_velocities, motion.leg_accelerations, forces,
            condition_number(platform, pose, compiled=False), *angles)
