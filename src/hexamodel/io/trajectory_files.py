"""Trajectory CSV files (docs: Trajectories) and resolving ``NAME|FILE.csv`` on the command line.

A file has a header row and one row per sample: ``t, x, y, z, roll, pitch, yaw`` (SI, pose
relative to neutral), optionally the velocities ``vx, vy, vz, vroll, vpitch, vyaw`` and the
accelerations ``ax, ay, az, aroll, apitch, ayaw``, each group complete or absent. Blank lines
and lines starting with ``#`` are skipped. A group that is absent is estimated from the poses
by :func:`hexamodel.trajectories.smoothing.local_polynomial_derivatives`. The reading and
checking, and the wording of the errors, are shared with the aircraft-motion files
(:mod:`hexamodel.io.aircraft_files`).
"""

from __future__ import annotations

from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.constants import AXES
from hexamodel.errors import AircraftMotionGiven, UnknownTrajectory
from hexamodel.io._csv import check_time, read_header, read_table
from hexamodel.trajectories.smoothing import (
    DEFAULT_DEGREE,
    DEFAULT_WINDOW,
    local_polynomial_derivatives,
)
from hexamodel.trajectories.trajectory import Trajectory

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

POSE_COLUMNS = ("t", *AXES)
VELOCITY_COLUMNS = tuple(f"v{axis}" for axis in AXES)
ACCELERATION_COLUMNS = tuple(f"a{axis}" for axis in AXES)


def read_trajectory(
    path: str | PathLike,
    neutral_pose,
    name: str | None = None,
    window: float = DEFAULT_WINDOW,
    degree: int = DEFAULT_DEGREE,
) -> Trajectory:
    """Read a trajectory CSV file.

    Parameters
    ----------
    path : path-like
    neutral_pose : array_like, shape (6,)
        Absolute neutral pose the file's relative poses are about [m, rad].
    name : str, optional
        Default: the file's stem.
    window, degree
        Of the local polynomial fit used for missing derivatives.

    Raises
    ------
    ValueError
        Naming the file and where, as ``FILE: row N (line L), column 'C': reason`` (data rows
        count from 1, lines from 1 with the header and skipped lines; ``FILE: header (line
        L): reason`` for the header), for a missing, unknown or duplicated column, a short
        row, a cell that is not a number, NaN or infinity, or a time that does not increase.
    AircraftMotionGiven
        A ``ValueError`` too, for a header of aircraft motion's columns (``t, f_x, ...``,
        :mod:`hexamodel.io.aircraft_files`), naming the columns a trajectory has.
    """
    path = Path(path)
    known = POSE_COLUMNS + VELOCITY_COLUMNS + ACCELERATION_COLUMNS
    expected = f"{', '.join(POSE_COLUMNS)}, vx ... vyaw, ax ... ayaw"
    try:
        table = read_table(path, known, POSE_COLUMNS, (VELOCITY_COLUMNS, ACCELERATION_COLUMNS),
                           known_text=expected)
    except ValueError:
        from hexamodel.io.aircraft_files import COLUMNS as MOTION_COLUMNS

        line, columns = read_header(path)
        if set(columns) - {"t"} and set(columns) <= set(MOTION_COLUMNS):
            raise AircraftMotionGiven(f"{path}: header (line {line})", columns,
                                      f"{', '.join(POSE_COLUMNS)} (optionally vx ... vyaw, "
                                      f"ax ... ayaw)") from None
        raise
    time = check_time(table)
    pose = np.column_stack([table.column(column) for column in AXES])
    groups = {}
    for group in (VELOCITY_COLUMNS, ACCELERATION_COLUMNS):
        if group[0] in table.columns:
            groups[group] = np.column_stack([table.column(column) for column in group])
    if len(groups) < 2:
        if time.size < int(degree) + 1:
            raise ValueError(f"{path}: need at least {int(degree) + 1} rows of data to "
                             f"estimate the missing derivatives (a degree-{int(degree)} fit), "
                             f"got {time.size}; or give the columns vx ... vyaw and "
                             f"ax ... ayaw")
        _, rate, acceleration = local_polynomial_derivatives(time, pose, window, degree)
        groups.setdefault(VELOCITY_COLUMNS, rate)
        groups.setdefault(ACCELERATION_COLUMNS, acceleration)
    return Trajectory.from_relative(time, pose, groups[VELOCITY_COLUMNS],
                                    groups[ACCELERATION_COLUMNS], neutral_pose,
                                    path.stem if name is None else name)


def write_trajectory(trajectory: Trajectory, path: str | PathLike,
                     derivatives: bool = True) -> None:
    """Write ``trajectory`` as CSV, poses relative to its neutral pose.

    Numbers are written with 17 significant digits, so a file reads back to the same doubles.

    Parameters
    ----------
    derivatives : bool
        Also write the ``v*`` and ``a*`` columns.
    """
    columns = list(POSE_COLUMNS)
    parts = [trajectory.time[:, None], trajectory.relative_pose]
    if derivatives:
        columns += [*VELOCITY_COLUMNS, *ACCELERATION_COLUMNS]
        parts += [trajectory.velocity, trajectory.acceleration]
    np.savetxt(path, np.hstack(parts), delimiter=",", header=",".join(columns), comments="",
               fmt="%.17g")


def load_trajectory(spec: str, platform: Platform, sample_rate: float = 100.0) -> Trajectory:
    """A built-in manoeuvre by name, or a ``.csv`` file, about ``platform``'s neutral pose.

    Parameters
    ----------
    spec : str
        A name from :func:`hexamodel.trajectories.list_manoeuvres`, or the path of a CSV file.
    sample_rate : float
        For a named manoeuvre [Hz].
    """
    from hexamodel.trajectories.manoeuvres import MANOEUVRES, manoeuvre

    check_trajectory_spec(spec)
    if spec in MANOEUVRES:
        return manoeuvre(spec, platform, sample_rate=sample_rate)
    return read_trajectory(Path(spec), platform.neutral_pose)


def check_trajectory_spec(spec: str) -> None:
    """:class:`~hexamodel.errors.UnknownTrajectory` (a ``ValueError``) unless ``spec`` names
    a built-in manoeuvre or an existing file, as
    :func:`load_trajectory` takes it (the file is not read: a command checks its arguments
    with this before any work)."""
    from hexamodel.trajectories.manoeuvres import MANOEUVRES

    if spec in MANOEUVRES:
        return
    path = Path(spec)
    if path.suffix.lower() == ".csv" or path.exists():
        if not path.is_file():
            raise UnknownTrajectory(spec, f"no such trajectory file: {path}")
        return
    raise UnknownTrajectory(spec, f"{spec!r} is neither a built-in manoeuvre "
                            f"({', '.join(MANOEUVRES)}) nor a .csv file")
