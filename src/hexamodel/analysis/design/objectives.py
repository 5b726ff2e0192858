"""What a design is judged by: the objectives (:data:`OBJECTIVES`) and the constraints
(:data:`CONSTRAINTS`, each a usage minus one), read from a design flown over the manoeuvre set
(:class:`DesignRun`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.analysis.workspace import leg_clearances
from hexamodel.dynamics.drives import DriveSizing, drive_response, drive_sizing

if TYPE_CHECKING:
    from hexamodel.analysis.simulation import SimulationResult
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class Objective:
    """An objective a design can be judged by.

    Attributes
    ----------
    name, unit, description : str
    maximise : bool
        True for the objectives to be made large (pymoo is given their negatives).
    needs_drive : bool
    """

    name: str
    unit: str
    description: str
    maximise: bool = False
    needs_drive: bool = False


#: The objectives, by name.
OBJECTIVES: dict[str, Objective] = {objective.name: objective for objective in (
    Objective("peak_force", "N", "largest |leg force| over the manoeuvre set"),
    Objective("rms_torque", "N m", "largest RMS motor torque of a leg over a manoeuvre",
              needs_drive=True),
    Objective("workspace_volume", "m3", "constant-orientation workspace volume at zero "
              "rotation", maximise=True),
    Objective("envelope", "1", "smallest single-DOF excursion (12: six DOFs, both signs) as "
              "a fraction of the starting design's", maximise=True),
    Objective("condition", "1", "largest condition number over the manoeuvre set"),
)}


class DesignRun:
    """One design flown over the manoeuvre set (what constraints and objectives read).

    Attributes
    ----------
    singularity_threshold : float
        The condition number the ``singularity`` constraint is relative to.
    platform : Platform
    result : SimulationResult
        The whole set as one trajectory, (T, 6) arrays.
    slices : tuple of slice
        Each manoeuvre's samples in ``result``.
    """

    def __init__(self, singularity_threshold: float, platform: Platform,
                 result: SimulationResult, slices: tuple[slice, ...]):
        self.singularity_threshold = singularity_threshold
        self.platform = platform
        self.result = result
        self.slices = slices

    @cached_property
    def clearance(self) -> np.ndarray:
        """Smallest distance between two legs' axes per sample, (T,) [m]."""
        return leg_clearances(self.platform, self.result.trajectory.pose)

    @cached_property
    def drive(self) -> tuple[DriveSizing, ...]:
        """The drive's duty over each manoeuvre (empty without a drive)."""
        drive = self.platform.drive
        if drive is None:
            return ()
        result = self.result
        response = drive_response(drive, result.forces, result.velocities,
                                  result.accelerations)
        sizings = []
        for part in self.slices:
            one = type(response)(**{name: getattr(response, name)[part]
                                    for name in response.__dataclass_fields__})
            sizings.append(drive_sizing(drive, result.time[part], one))
        return tuple(sizings)


def _drive_usage(run: DesignRun, duty: str, rating: str) -> float:
    value = max(float(np.max(getattr(sizing, duty))) for sizing in run.drive)
    return value / getattr(run.platform.drive, rating) - 1.0


@dataclass(frozen=True)
class Constraint:
    """A constraint on a design: ``value(run) <= 0`` when held (a usage minus one)."""

    name: str
    description: str
    value: Callable[[DesignRun], float]
    needs_drive: bool = False


def _stroke(run: DesignRun) -> float:
    actuator = run.platform.actuator
    lengths = run.result.lengths
    beyond = max(float(np.max(actuator.min_length - lengths)),
                 float(np.max(lengths - actuator.max_length)))
    return beyond / actuator.stroke


def _joint_angle(run: DesignRun) -> float:
    """The largest joint angle over the run as a fraction of its side's limit, minus one
    (the sides without a limit count against ``pi/2``, which no leg of a platform reaches)."""
    limits, result = run.platform.joint_limits, run.result
    return max(float(np.max(result.base_joint_angles)) / limits.base_max_angle,
               float(np.max(result.platform_joint_angles)) / limits.platform_max_angle) - 1.0


#: Every constraint, in the order reported.
CONSTRAINTS: tuple[Constraint, ...] = (
    Constraint("stroke", "leg length beyond a stroke end, as a fraction of the stroke",
               _stroke),
    Constraint("speed", "|leg speed| / actuator.max_velocity - 1",
               lambda run: float(np.max(np.abs(run.result.velocities)))
               / run.platform.actuator.max_velocity - 1.0),
    Constraint("force", "|leg force| / actuator.max_force - 1",
               lambda run: float(np.max(np.abs(run.result.forces)))
               / run.platform.actuator.max_force - 1.0),
    Constraint("singularity", "condition number / singularity threshold - 1",
               lambda run: float(np.max(run.result.condition))
               / run.singularity_threshold - 1.0),
    Constraint("clearance", "1 - smallest distance between two legs / actuator.diameter",
               lambda run: 1.0 - float(np.min(run.clearance))
               / max(run.platform.actuator.diameter, 1e-9)),
    Constraint("joint_angle", "largest joint angle / joint.*_max_angle - 1", _joint_angle),
    Constraint("drive.rms_torque", "RMS motor torque / drive.continuous_torque - 1",
               lambda run: _drive_usage(run, "rms_torque", "continuous_torque"), True),
    Constraint("drive.peak_torque", "|motor torque| / drive.peak_torque - 1",
               lambda run: _drive_usage(run, "peak_torque", "peak_torque"), True),
    Constraint("drive.speed", "|motor speed| / drive.max_speed - 1",
               lambda run: _drive_usage(run, "peak_speed", "max_speed"), True),
    Constraint("drive.current", "|motor current| / drive.max_current - 1",
               lambda run: _drive_usage(run, "peak_current", "max_current"), True),
)
