"""What a simulation says about the platform: per-leg peaks, when they happen, the margins.

:func:`summarize` reduces a :class:`~hexamodel.analysis.simulation.SimulationResult` to the
numbers a motion-system engineer checks against the actuator data sheet.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._validate import plural
from hexamodel.analysis.singularities import intervals, singularity_crossings
from hexamodel.dynamics.drives import DriveSizing, drive_response, drive_sizing

if TYPE_CHECKING:
    from hexamodel.analysis.simulation import SimulationResult
    from hexamodel.model.platform import Platform


def _time_width(least: int, *times: np.ndarray) -> int:
    """The width of a table's times, ``@t.tts``: ``least`` characters, or those of the longest
    time printed (``123.45`` past 100 s), so a column's ``@`` stay one above the other."""
    finite = np.concatenate([np.asarray(t, dtype=float).ravel() for t in times])
    finite = finite[np.isfinite(finite)]
    return max([least, *(len(f"{t:.2f}") for t in finite)])


@dataclass(frozen=True)
class SimulationSummary:
    """Peaks and margins of a simulation (from :func:`summarize`); leg arrays have shape (6,).

    Margins are distances to the limit, negative where it is exceeded.

    Attributes
    ----------
    min_length, min_length_time, max_length, max_length_time : (6,)
        Shortest and longest leg length [m] and when [s].
    short_margin, long_margin : (6,)
        ``min_length - actuator.min_length`` and ``actuator.max_length - max_length`` [m].
    peak_speed, peak_speed_time, speed_margin : (6,)
        Largest ``|l'|`` [m/s], when [s], and ``actuator.max_velocity - peak_speed``.
    peak_force, peak_force_time, force_margin : (6,)
        The force of largest magnitude (signed, + pushing) [N], when [s], and
        ``actuator.max_force - |peak_force|``.
    max_condition, max_condition_time : float
        Largest condition number and when.
    singularity_threshold : float
    singular_intervals : tuple of (start, end)
        Time spans [s] where the condition number exceeds the threshold.
    crossings : (K,)
        Times [s] between two samples where ``det J`` changes sign: the motion passed through
        a singularity that the sampling may have stepped over.
    violation_samples : int
        Samples with any limit exceeded or a singularity.
    first_violation_time : float
        NaN when there is none.
    feasible : bool
        Every leg inside its stroke, speed, force and joint-angle limits and no singularity
        (the drive's ratings are judged apart, in ``drive.sized``).
    drive : DriveSizing or None
        The drives' duty against their ratings, when the platform has a ``[drive]``.
    base_joint_angle, base_joint_angle_time, base_joint_margin : (6,) or None
        Each leg's largest angle from its base joint's axis [rad], when [s], and
        ``joint.base_max_angle - angle`` [rad] (``inf`` where the base joints have no limit).
    platform_joint_angle, platform_joint_angle_time, platform_joint_margin : (6,) or None
        The same at the platform joints.
    """

    min_length: np.ndarray
    min_length_time: np.ndarray
    max_length: np.ndarray
    max_length_time: np.ndarray
    short_margin: np.ndarray
    long_margin: np.ndarray
    peak_speed: np.ndarray
    peak_speed_time: np.ndarray
    speed_margin: np.ndarray
    peak_force: np.ndarray
    peak_force_time: np.ndarray
    force_margin: np.ndarray
    max_condition: float
    max_condition_time: float
    singularity_threshold: float
    singular_intervals: tuple[tuple[float, float], ...]
    crossings: np.ndarray
    violation_samples: int
    first_violation_time: float
    feasible: bool
    drive: DriveSizing | None = None
    base_joint_angle: np.ndarray | None = None
    base_joint_angle_time: np.ndarray | None = None
    base_joint_margin: np.ndarray | None = None
    platform_joint_angle: np.ndarray | None = None
    platform_joint_angle_time: np.ndarray | None = None
    platform_joint_margin: np.ndarray | None = None

    def _joint_lines(self) -> list[str]:
        """The per-leg joint-angle table (degrees), if the result had the angles."""
        if self.base_joint_angle is None or self.platform_joint_angle is None:
            return []

        def margin(value: float) -> str:
            return f"{np.degrees(value):>8.2f}" if np.isfinite(value) else f"{'no limit':>8}"

        w = _time_width(6, self.base_joint_angle_time, self.platform_joint_angle_time)
        lines = [f"{'leg':>3} {'base joint [deg]':>{w + 11}} {'margin':>8} "
                 f"{'platform joint [deg]':>{w + 15}} {'margin':>8}"]
        for i in range(6):
            lines.append(
                f"{i + 1:>3} {np.degrees(self.base_joint_angle[i]):>8.2f} "
                f"@{self.base_joint_angle_time[i]:>{w}.2f}s {margin(self.base_joint_margin[i])} "
                f"{np.degrees(self.platform_joint_angle[i]):>12.2f} "
                f"@{self.platform_joint_angle_time[i]:>{w}.2f}s "
                f"{margin(self.platform_joint_margin[i])}")
        return lines

    def to_text(self) -> str:
        """A table of the per-leg peaks and margins, and the conditioning (for printing)."""
        w = _time_width(5, self.min_length_time, self.max_length_time, self.peak_speed_time,
                        self.peak_force_time)
        lines = [f"{'leg':>3} {'min len [m]':>{w + 8}} {'max len [m]':>{w + 8}} "
                 f"{'margin [m]':>10} {'|speed| [m/s]':>{w + 10}} {'margin':>7} "
                 f"{'force [N]':>{w + 12}} {'margin [N]':>10}"]
        for i in range(6):
            lines.append(
                f"{i + 1:>3} {self.min_length[i]:>6.3f} @{self.min_length_time[i]:>{w}.2f}s "
                f"{self.max_length[i]:>6.3f} @{self.max_length_time[i]:>{w}.2f}s "
                f"{min(self.short_margin[i], self.long_margin[i]):>10.3f} "
                f"{self.peak_speed[i]:>7.3f} @{self.peak_speed_time[i]:>{w}.2f}s "
                f"{self.speed_margin[i]:>7.3f} "
                f"{self.peak_force[i]:>9.0f} @{self.peak_force_time[i]:>{w}.2f}s "
                f"{self.force_margin[i]:>10.0f}")
        lines += self._joint_lines()
        lines.append(f"condition number: max {self.max_condition:.3f} at "
                     f"{self.max_condition_time:.2f} s (threshold {self.singularity_threshold:g})")
        if self.singular_intervals or self.crossings.size:
            spans = ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in self.singular_intervals)
            lines.append(f"near-singular: {spans or 'none'}; det J changes sign at "
                         f"{', '.join(f'{t:.3f} s' for t in self.crossings) or 'no sample'}")
        if self.feasible:
            joints = self.base_joint_margin is not None and bool(np.any(np.isfinite(
                np.concatenate([self.base_joint_margin, self.platform_joint_margin]))))
            limits = "stroke, speed, force and joint-angle" if joints else "stroke, speed and force"
            lines.append(f"feasible: every leg inside {limits} limits throughout")
        else:
            lines.append(f"NOT feasible: {plural(self.violation_samples, 'sample')} outside "
                         "the limits, "
                         f"the first at {self.first_violation_time:.3f} s")
        if self.drive is not None:
            lines.append(self.drive.to_text())
        return "\n".join(lines)


def _peak(time: np.ndarray, values: np.ndarray, largest: bool) -> tuple[np.ndarray, np.ndarray]:
    index = np.argmax(values, axis=0) if largest else np.argmin(values, axis=0)
    return values[index, np.arange(values.shape[1])], time[index]


def summarize(result: SimulationResult, platform: Platform | None = None) -> SimulationSummary:
    """Per-leg peaks, their times and margins, conditioning and singularities of a simulation.

    Parameters
    ----------
    result : SimulationResult
    platform : Platform, optional
        Whose limits the margins are to; default: the platform the result was simulated with.
    """
    platform = result.platform if platform is None else platform
    if platform is None:
        raise ValueError("platform: the result does not say which platform it was simulated "
                         "with; pass it")
    actuator = platform.actuator
    time = result.time
    min_length, min_time = _peak(time, result.lengths, largest=False)
    max_length, max_time = _peak(time, result.lengths, largest=True)
    speed, speed_time = _peak(time, np.abs(result.velocities), largest=True)
    force_index = np.argmax(np.abs(result.forces), axis=0)
    force = result.forces[force_index, np.arange(6)]
    condition = np.where(np.isfinite(result.condition), result.condition, np.inf)
    worst = int(np.argmax(condition))
    ok = result.limits_ok
    bad = np.flatnonzero(~ok)
    drive = None
    if platform.drive is not None:
        response = drive_response(platform.drive, result.forces, result.velocities,
                                  result.accelerations)
        drive = drive_sizing(platform.drive, time, response)
    return SimulationSummary(
        min_length=min_length,
        min_length_time=min_time,
        max_length=max_length,
        max_length_time=max_time,
        short_margin=min_length - actuator.min_length,
        long_margin=actuator.max_length - max_length,
        peak_speed=speed,
        peak_speed_time=speed_time,
        speed_margin=actuator.max_velocity - speed,
        peak_force=force,
        peak_force_time=time[force_index],
        force_margin=actuator.max_force - np.abs(force),
        max_condition=float(condition[worst]),
        max_condition_time=float(time[worst]),
        singularity_threshold=float(result.singularity_threshold),
        singular_intervals=intervals(time, result.singular),
        crossings=singularity_crossings(platform, result.trajectory),
        violation_samples=int(bad.size),
        first_violation_time=float(time[bad[0]]) if bad.size else float("nan"),
        feasible=bool(bad.size == 0),
        drive=drive,
        **_joint_peaks(platform, result),
    )


def _joint_peaks(platform: Platform, result: SimulationResult) -> dict[str, np.ndarray]:
    """Per-leg joint-angle peaks, their times and margins (empty without the angles)."""
    if result.base_joint_angles is None or result.platform_joint_angles is None:
        return {}
    peaks: dict[str, np.ndarray] = {}
    limits = platform.joint_limits
    for side, angles, limited, limit in (
            ("base", result.base_joint_angles, limits.base_limited, limits.base_max_angle),
            ("platform", result.platform_joint_angles, limits.platform_limited,
             limits.platform_max_angle)):
        angle, time = _peak(result.time, angles, largest=True)
        peaks[f"{side}_joint_angle"] = angle
        peaks[f"{side}_joint_angle_time"] = time
        peaks[f"{side}_joint_margin"] = limit - angle if limited else np.full(6, np.inf)
    return peaks
