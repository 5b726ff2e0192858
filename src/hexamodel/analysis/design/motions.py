"""The manoeuvre set: relative motions flown about each design's neutral pose."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.trajectories.trajectory import Trajectory, sample_times

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class Motion:
    """A manoeuvre relative to neutral, to be flown about each design's neutral pose.

    Attributes
    ----------
    name : str
    time : (T,)
        [s].
    relative_pose, velocity, acceleration : (T, 6)
        Pose relative to neutral [m, rad] and its derivatives.
    """

    name: str
    time: np.ndarray = field(repr=False)
    relative_pose: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    acceleration: np.ndarray = field(repr=False)

    def trajectory(self, platform: Platform, offset: float = 0.0) -> Trajectory:
        """The motion about ``platform``'s neutral pose, times shifted by ``offset`` [s]; the
        poses exactly those :func:`hexamodel.io.load_trajectory` gives for the platform."""
        return Trajectory.from_relative(self.time + offset, self.relative_pose, self.velocity,
                                        self.acceleration, platform.neutral_pose, self.name)


def load_motions(specs: Sequence[str], sample_rate: float = 100.0) -> tuple[Motion, ...]:
    """The manoeuvre set: built-in manoeuvre names or trajectory CSV files (as
    ``hexamodel simulate --trajectory`` takes them), sampled at ``sample_rate`` [Hz]."""
    from hexamodel.io.trajectory_files import check_trajectory_spec, read_trajectory
    from hexamodel.trajectories.manoeuvres import MANOEUVRES

    motions = []
    for spec in specs:
        if spec in MANOEUVRES:
            manoeuvre = MANOEUVRES[spec]
            t = sample_times(manoeuvre.duration, sample_rate)
            pose, velocity, acceleration = manoeuvre.motion(t)
            # As hexamodel.trajectories.manoeuvre does (scale 1), so the poses agree exactly.
            motions.append(Motion(spec, t, 1.0 * pose, 1.0 * velocity, 1.0 * acceleration))
        else:
            check_trajectory_spec(spec)  # a built-in's name or an existing CSV
            trajectory = read_trajectory(spec, np.zeros(6))
            motions.append(Motion(spec, trajectory.time, trajectory.pose, trajectory.velocity,
                                  trajectory.acceleration))
    if not motions:
        raise ValueError("give at least one manoeuvre")
    return tuple(motions)


def cued_motion(name: str, trajectory: Trajectory) -> Motion:
    """A motion from a trajectory about any neutral pose, e.g. the cueing of a JSBSim flight
    (``hexamodel.cueing.cue`` of ``hexamodel.io.jsbsim.fly``)."""
    return Motion(name, np.asarray(trajectory.time), trajectory.relative_pose,
                  np.asarray(trajectory.velocity), np.asarray(trajectory.acceleration))
