"""The analysis panels' contents as plain tables, from the core (no Qt).

Each function turns a core result into ``(headers, rows)`` of display strings, so the widgets
only lay them out.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hexamodel import Platform, SimulationResult
from hexamodel.analysis.envelope import DOF_NAMES, motion_envelope
from hexamodel.analysis.summary import summarize
from hexamodel.analysis.workspace import grid_workspace, tight_position_bounds


@dataclass(frozen=True)
class Table:
    """Headers, rows of cells (strings) and a one-line verdict."""

    headers: list[str]
    rows: list[list[str]]
    verdict: str = ""
    ok: bool = True


def _verdict(result: SimulationResult, first_time: float | None = None) -> str:
    if result.feasible:
        return f"Feasible: the platform can fly '{result.trajectory.name}'."
    reasons = [name for name, ok in (
        ("stroke", result.within_stroke.all()), ("speed", result.within_speed.all()),
        ("force", result.within_force.all()), ("singularity", not result.singular.any()),
        ("joint-angle", result.within_joint is None or result.within_joint.all()),
    ) if not ok]
    bad = ~result.limits_ok
    if first_time is None:
        first_time = float(result.time[np.argmax(bad)])
    return (f"NOT feasible: {', '.join(reasons)} limit exceeded in "
            f"{int(np.count_nonzero(bad))} of {len(result.time)} samples, "
            f"first at {first_time:.2f} s.")


#: Short enough that the ten columns fit the summary's width in the default window.
SUMMARY_HEADERS = ["leg", "peak\nF\n[kN]", "at\n[s]", "F\nmargin\n[kN]", "length\nmin\n[m]",
                   "length\nmax\n[m]", "stroke\nmargin\n[mm]", "peak\n|v|\n[m/s]", "at\n[s]",
                   "v\nmargin\n[m/s]"]


def trajectory_summary(platform: Platform, result: SimulationResult) -> Table:
    """Per leg: peak force, length range and peak speed with their margins (from
    :func:`hexamodel.analysis.summary.summarize`); feasible or not. Margins are the distances to the
    limits, negative beyond them."""
    return summary_tables(platform, result)[0]


DRIVE_HEADERS = ["leg", "RMS T\n[N·m]", "rated\n[N·m]", "peak |T|\n[N·m]", "rated\n[N·m]",
                 "peak |ω|\n[rad/s]", "rated\n[rad/s]", "peak |i|\n[A]", "rated\n[A]"]


def summary_tables(platform: Platform,
                   result: SimulationResult) -> tuple[Table, Table | None]:
    """The trajectory summary, and with a ``[drive]`` the drives' duty against their ratings
    (:class:`hexamodel.dynamics.drives.DriveSizing`: RMS and peak torque, speed, current per
    leg; power of the six drives in the verdict), else None; one call of the core's
    ``summarize``."""
    s = summarize(result, platform)
    return _summary_table(s, result), _drive_table(platform, s.drive)


def _drive_table(platform: Platform, sizing) -> Table | None:
    if sizing is None:
        return None
    drive = platform.drive
    rows = [[
        f"{leg + 1}", f"{sizing.rms_torque[leg]:.2f}", f"{drive.continuous_torque:g}",
        f"{sizing.peak_torque[leg]:.2f}", f"{drive.peak_torque:g}",
        f"{sizing.peak_speed[leg]:.1f}", f"{drive.max_speed:g}",
        f"{sizing.peak_current[leg]:.2f}", f"{drive.max_current:g}",
    ] for leg in range(6)]
    power = (f"six drives: peak {sizing.peak_electrical_power / 1e3:.2f} kW drawn, "
             f"{sizing.peak_regenerated_power / 1e3:.2f} kW fed back")
    verdict = (f"Drive sized ({power})." if sizing.sized else
               f"Drive NOT sized: {'; '.join(sizing.violations)} ({power}).")
    return Table(DRIVE_HEADERS, rows, verdict, sizing.sized)


def _summary_table(s, result: SimulationResult) -> Table:
    stroke_margin = np.minimum(s.short_margin, s.long_margin)
    rows = [[
        f"{leg + 1}", f"{s.peak_force[leg] / 1000:.2f}", f"{s.peak_force_time[leg]:.2f}",
        f"{s.force_margin[leg] / 1000:+.2f}", f"{s.min_length[leg]:.3f}",
        f"{s.max_length[leg]:.3f}", f"{stroke_margin[leg] * 1000:+.0f}",
        f"{s.peak_speed[leg]:.3f}", f"{s.peak_speed_time[leg]:.2f}",
        f"{s.speed_margin[leg]:+.3f}",
    ] for leg in range(6)]
    first = None if s.feasible else float(s.first_violation_time)
    return Table(SUMMARY_HEADERS, rows, _verdict(result, first), s.feasible)


def envelope_table(platform: Platform) -> Table:
    """The motion envelope of :func:`hexamodel.analysis.envelope.motion_envelope`: per DOF the
    excursions, the velocity and the accelerations at neutral, and what limits them (angles
    in degrees). ``ValueError`` (the core's) when the platform has none."""
    envelope = motion_envelope(platform)
    rows = []
    for k, name in enumerate(DOF_NAMES):
        factor, unit = (1.0, "m") if k < 3 else (180.0 / np.pi, "deg")
        rows.append([
            name, f"{envelope.min[k] * factor:+.3f}", f"{envelope.max[k] * factor:+.3f}", unit,
            f"{envelope.velocity[k] * factor:.3f}",
            f"{envelope.acceleration_min[k] * factor:+.1f}",
            f"{envelope.acceleration_max[k] * factor:+.1f}",
            envelope.min_limit[k], envelope.max_limit[k],
        ])
    headers = ["DOF", "min", "max", "unit", "velocity\n[unit/s]", "accel. −\n[unit/s²]",
               "accel. +\n[unit/s²]", "min limited by", "max limited by"]
    return Table(headers, rows, "Single-DOF excursions from neutral, and the rates the "
                 "actuators allow there.")


@dataclass(frozen=True)
class WorkspaceSlice:
    """Reachable positions on a horizontal grid at one height and orientation."""

    x: np.ndarray            # (nx,) relative to neutral [m]
    y: np.ndarray            # (ny,) relative to neutral [m]
    reachable: np.ndarray    # (nx, ny) bool
    condition: np.ndarray    # (nx, ny) condition number, NaN where not reachable
    height: float            # absolute z [m]

    @property
    def area(self) -> float:
        """Reachable area of the slice [m²]."""
        cell = (self.x[1] - self.x[0]) * (self.y[1] - self.y[0])
        return float(np.count_nonzero(self.reachable) * cell)


def workspace_slice(platform: Platform, points: int,
                    progress: Callable[[float], None]) -> WorkspaceSlice:
    """The constant-orientation workspace at the neutral height and orientation on a
    ``points`` x ``points`` grid over the core's position bounds, with the condition number
    (a job for :class:`hexamodel_gui.jobs.Worker`: ``progress`` is called between chunks)."""
    bounds = tight_position_bounds(platform)[:2]
    grid = grid_workspace(platform, ("x", "y"), bounds, points, condition=True,
                          progress=progress)
    x, y = grid.coordinates
    return WorkspaceSlice(x, y, grid.reachable, grid.condition, platform.neutral_height)
