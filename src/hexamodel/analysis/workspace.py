"""Workspaces on grids of poses: constant orientation, constant position, and 2-D slices.

A pose is *reachable* when every leg is inside its stroke ``[l_min, l_max]``, within its
joints' angle limits (``platform.joint_limits``, where it has them: ``u . n >= cos(limit)`` at
the base and the platform joint) and no two legs pass closer than ``actuator.diameter`` (their
axes treated as segments between the joints; pairs that share a joint are not compared). The
grid is
cell-centred: ``n`` points at the centres of ``n`` equal cells spanning the bounds, so a volume
is the count of reachable points times the cell volume (the midpoint rule, which converges as
the grid is refined). Grid coordinates are relative to the neutral pose (SI: m and rad).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._compiled import batch as _batch
from hexamodel.constants import AXES
from hexamodel.kinematics.conditioning import condition_number
from hexamodel.kinematics.legs import joint_angles_of, leg_geometry
from hexamodel.model.geometry import LEG_PAIRS, segment_distances

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

Progress = Callable[[float], None]
_CHUNK = 20_000
DEG = np.pi / 180.0


def _separate_pairs(platform: Platform) -> np.ndarray:
    """Leg pairs that share no joint (only those can interfere)."""
    base, top = platform.base_joints, platform.platform_joints
    shared = (np.linalg.norm(base[LEG_PAIRS[:, 0]] - base[LEG_PAIRS[:, 1]], axis=-1) < 1e-9) | (
        np.linalg.norm(top[LEG_PAIRS[:, 0]] - top[LEG_PAIRS[:, 1]], axis=-1) < 1e-9)
    return LEG_PAIRS[~shared]


def leg_clearances(platform: Platform, poses: np.ndarray, *,
                   compiled: bool | None = None) -> np.ndarray:
    """Smallest distance between the axes of any two legs that share no joint.

    Parameters
    ----------
    poses : array_like, shape (N, 6)
        Absolute poses.
    compiled : bool, optional
        None (default): the compiled batch core where it builds, else numpy; True: compiled
        or :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference).

    Returns
    -------
    numpy.ndarray, shape (N,)
        [m]; ``inf`` if every pair shares a joint.
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 6)
    pairs = _separate_pairs(platform)
    if pairs.size == 0:
        return np.full(poses.shape[0], np.inf)
    lib = _batch.library(compiled)
    if lib is not None:
        return _batch.clearance(lib, platform, poses, pairs)
    legs = leg_geometry(platform, poses)
    tops = (poses[:, None, :3] + legs.arms).reshape(-1, 3)
    bases = np.broadcast_to(platform.base_joints, legs.arms.shape).reshape(-1, 3)
    flat = (pairs[None] + 6 * np.arange(poses.shape[0])[:, None, None]).reshape(-1, 2)
    return segment_distances(bases, tops, flat).reshape(poses.shape[0], -1).min(axis=1)


def reachability(platform: Platform, poses: np.ndarray, interference: bool = True,
                 progress: Progress | None = None, *,
                 compiled: bool | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Stroke, joint-angle and interference checks of a batch of poses, in chunks.

    Parameters
    ----------
    poses : array_like, shape (..., 6)
        Absolute poses.
    interference : bool
        Also require every leg pair to clear by ``actuator.diameter``.
    progress : callable, optional
        Called with the fraction done, 0 to 1, after each chunk.
    compiled : bool, optional
        As in :func:`leg_clearances` (the compiled path checks each pose in one pass).

    Returns
    -------
    within_stroke, reachable : numpy.ndarray of bool, shape (...,)
        ``reachable`` is ``within_stroke``, every joint within its angle limit and, if asked,
        no interference.
    """
    poses = np.asarray(poses, dtype=float)
    flat = poses.reshape(-1, 6)
    stroke = np.zeros(flat.shape[0], dtype=bool)
    reachable = np.zeros(flat.shape[0], dtype=bool)
    low, high = platform.actuator.min_length, platform.actuator.max_length
    diameter = max(platform.actuator.diameter, 1e-9)
    limits = platform.joint_limits
    base_cosine, top_cosine = limits.cosine_limits()
    lib = _batch.library(compiled)
    checks = (low, high, base_cosine, top_cosine, float(limits.limited), float(interference),
              diameter)
    pairs = _separate_pairs(platform)
    for begin in range(0, flat.shape[0], _CHUNK):
        chunk = flat[begin:begin + _CHUNK]
        if lib is not None:
            stroke[begin:begin + chunk.shape[0]], reachable[begin:begin + chunk.shape[0]] = (
                _batch.reachability(lib, platform, chunk, checks, pairs))
            if progress is not None:
                progress(min(1.0, (begin + chunk.shape[0]) / flat.shape[0]))
            continue
        legs = leg_geometry(platform, chunk)
        lengths = legs.lengths
        ok = np.all((lengths >= low) & (lengths <= high), axis=-1)
        stroke[begin:begin + chunk.shape[0]] = ok
        clear = ok.copy()
        if limits.limited:
            angles = joint_angles_of(platform, legs)
            clear &= np.all((angles.base_cosine >= base_cosine)
                            & (angles.platform_cosine >= top_cosine), axis=-1)
            ok = clear.copy()
        if interference and np.any(ok):
            clear[ok] = leg_clearances(platform, chunk[ok]) >= diameter
        reachable[begin:begin + chunk.shape[0]] = clear
        if progress is not None:
            progress(min(1.0, (begin + chunk.shape[0]) / flat.shape[0]))
    return stroke.reshape(poses.shape[:-1]), reachable.reshape(poses.shape[:-1])


@dataclass(frozen=True)
class Workspace:
    """Reachability on a grid over some pose coordinates, the others held fixed.

    Attributes
    ----------
    axes : tuple of str
        The gridded coordinates, names from ``x y z roll pitch yaw`` (1 to 3 of them).
    coordinates : tuple of numpy.ndarray
        Grid values of each axis relative to neutral [m or rad], shapes (n_1,), (n_2,), ...
    fixed_pose : (6,)
        The relative pose the other coordinates are held at.
    neutral_pose : (6,)
        Absolute neutral pose.
    within_stroke, reachable : (n_1, n_2, ...) bool
    condition : (n_1, n_2, ...) or None
        Condition number where reachable, NaN elsewhere (if computed).
    """

    axes: tuple[str, ...]
    coordinates: tuple[np.ndarray, ...] = field(repr=False)
    fixed_pose: np.ndarray = field(repr=False)
    neutral_pose: np.ndarray = field(repr=False)
    within_stroke: np.ndarray = field(repr=False)
    reachable: np.ndarray = field(repr=False)
    condition: np.ndarray | None = field(default=None, repr=False)

    @property
    def spacing(self) -> np.ndarray:
        """Cell size per axis [m or rad], shape (k,)."""
        return np.array([c[1] - c[0] if c.size > 1 else np.nan for c in self.coordinates])

    @property
    def bounds(self) -> np.ndarray:
        """The grid's span per axis, the outer edges of its first and last cells, shape
        (k, 2) [m or rad] (what :func:`grid_workspace` was given)."""
        edges = []
        for values in self.coordinates:
            half = 0.5 * (values[1] - values[0]) if values.size > 1 else 0.0
            edges.append((values[0] - half, values[-1] + half))
        return np.array(edges, dtype=float)

    @property
    def cell_measure(self) -> float:
        """Volume (area, length) of one grid cell [m^k, rad^k or mixed]."""
        return float(np.prod(self.spacing))

    @property
    def measure(self) -> float:
        """Reachable volume: reachable points times :attr:`cell_measure`."""
        return float(np.count_nonzero(self.reachable)) * self.cell_measure

    @property
    def volume(self) -> float:
        """:attr:`measure` of a three-axis grid: [m³] for positions, [rad³] for angles."""
        if len(self.axes) != 3:
            raise ValueError(f"volume needs a three-axis grid, this one has {self.axes}")
        return self.measure

    @property
    def touches_bounds(self) -> bool:
        """True if a reachable point lies on the outer layer of the grid: the bounds may cut
        the workspace, so the measure would be a lower bound."""
        mask = self.reachable
        for axis in range(mask.ndim):
            if np.any(np.take(mask, [0, -1], axis=axis)):
                return True
        return False

    def grid_poses(self) -> np.ndarray:
        """Relative poses of every grid point, shape (n_1, ..., 6)."""
        return _grid_poses(self.axes, self.coordinates, self.fixed_pose)

    def points(self) -> np.ndarray:
        """Coordinates of the reachable points, shape (N, k) [m or rad]."""
        mesh = np.meshgrid(*self.coordinates, indexing="ij")
        return np.stack([m[self.reachable] for m in mesh], axis=-1)

    def section(self, axis: str, value: float = 0.0) -> Workspace:
        """The grid plane nearest to ``axis = value`` (relative), as a workspace of one
        dimension fewer."""
        if axis not in self.axes:
            raise ValueError(f"axis must be one of {self.axes}, got {axis!r}")
        k = self.axes.index(axis)
        index = int(np.argmin(np.abs(self.coordinates[k] - value)))
        fixed = self.fixed_pose.copy()
        fixed[AXES.index(axis)] = self.coordinates[k][index]
        take = (slice(None),) * k + (index,)
        return Workspace(
            axes=self.axes[:k] + self.axes[k + 1:],
            coordinates=self.coordinates[:k] + self.coordinates[k + 1:],
            fixed_pose=fixed, neutral_pose=self.neutral_pose,
            within_stroke=self.within_stroke[take], reachable=self.reachable[take],
            condition=None if self.condition is None else self.condition[take],
        )


def _axis_indices(axes: Sequence[str]) -> list[int]:
    indices = []
    for axis in axes:
        if axis not in AXES:
            raise ValueError(f"unknown axis {axis!r}; axes are {', '.join(AXES)}")
        indices.append(AXES.index(axis))
    if len(set(indices)) != len(indices):
        raise ValueError(f"axes repeat: {axes}")
    return indices


def _grid_poses(axes, coordinates, fixed_pose) -> np.ndarray:
    mesh = np.meshgrid(*coordinates, indexing="ij")
    poses = np.broadcast_to(fixed_pose, mesh[0].shape + (6,)).copy()
    for index, values in zip(_axis_indices(axes), mesh, strict=True):
        poses[..., index] = values
    return poses


def cell_centres(low: float, high: float, points: int) -> np.ndarray:
    """``points`` centres of equal cells spanning ``[low, high]``."""
    if not high > low:
        raise ValueError(f"bounds must have high > low, got [{low}, {high}]")
    if int(points) < 1:
        raise ValueError(f"points must be at least 1, got {points}")
    step = (high - low) / int(points)
    return low + step * (np.arange(int(points)) + 0.5)


def grid_workspace(
    platform: Platform,
    axes: Sequence[str],
    bounds: Sequence[tuple[float, float]],
    points: int | Sequence[int] = 41,
    fixed_pose=None,
    interference: bool = True,
    condition: bool = False,
    progress: Progress | None = None,
) -> Workspace:
    """Reachability on a cell-centred grid over ``axes``, the other coordinates fixed.

    Parameters
    ----------
    axes : sequence of str
        1 to 3 names from ``x y z roll pitch yaw``.
    bounds : sequence of (low, high)
        Per axis, relative to neutral [m or rad].
    points : int or sequence of int
        Grid points per axis.
    fixed_pose : array_like, shape (6,), optional
        Relative pose for the coordinates not gridded (default 0: neutral).
    interference : bool
        Check leg interference as well as the stroke.
    condition : bool
        Also compute the condition number at the reachable points.
    progress : callable, optional
        Called with the fraction done.
    """
    axes = tuple(axes)
    _axis_indices(axes)
    if not 1 <= len(axes) <= 3:
        raise ValueError(f"grid 1 to 3 axes, got {len(axes)}")
    if len(bounds) != len(axes):
        raise ValueError(f"give one (low, high) per axis: {len(axes)} axes, {len(bounds)} bounds")
    counts = np.broadcast_to(np.asarray(points, dtype=int), (len(axes),))
    coordinates = tuple(cell_centres(float(lo), float(hi), int(n))
                        for (lo, hi), n in zip(bounds, counts, strict=True))
    fixed = np.zeros(6) if fixed_pose is None else np.asarray(fixed_pose, dtype=float)
    if fixed.shape != (6,) or not np.all(np.isfinite(fixed)):
        raise ValueError(f"fixed_pose must be 6 finite numbers, got {fixed_pose!r}")
    neutral = platform.neutral_pose
    poses = _grid_poses(axes, coordinates, fixed) + neutral
    stroke, reachable = reachability(platform, poses, interference, progress)
    cond = None
    if condition:
        cond = np.full(reachable.shape, np.nan)
        cond[reachable] = condition_number(platform, poses[reachable])
    return Workspace(axes, coordinates, fixed, neutral, stroke, reachable, cond)


def position_bounds(platform: Platform, orientation=(0.0, 0.0, 0.0)) -> np.ndarray:
    """A box that holds every position reachable at ``orientation`` (relative, rad).

    Leg ``i`` reaches only within ``l_max`` of ``c_i = b_i - R a_i``, so the positions lie in
    the box of the intersection of those balls. The box's floor is the lowest height at which
    no platform joint is below its base joint: the platform stays above the base (the mirror
    image of the workspace below the base also satisfies the stroke, but cannot be built).

    Returns
    -------
    numpy.ndarray, shape (3, 2)
        ``[[x_lo, x_hi], [y_lo, y_hi], [z_lo, z_hi]]`` relative to neutral [m].
    """
    angles = platform.neutral_pose[3:] + np.asarray(orientation, dtype=float)
    pose = np.concatenate([np.zeros(3), angles])
    centres = platform.base_joints - leg_geometry(platform, pose).arms  # (6, 3)
    reach = platform.actuator.max_length
    low = np.max(centres - reach, axis=0)
    high = np.min(centres + reach, axis=0)
    low[2] = max(low[2], float(np.max(centres[:, 2])))
    if np.any(high <= low):
        raise ValueError("no position is reachable at this orientation")
    return np.stack([low, high], axis=-1) - platform.neutral_pose[:3, None]


def tighten_bounds(platform: Platform, axes: Sequence[str], box, fixed_pose=None,
                   interference: bool = True, points: int = 32, margin: int = 2) -> np.ndarray:
    """``box`` (k, 2) shrunk to the reachable points of a coarse grid (``points`` per axis)
    plus ``margin`` coarse cells on every side, never beyond ``box``; shape (k, 2).

    The workspace of a Stewart platform fills a small part of any safe box, so this keeps a
    fine grid's points where the workspace is. A part thinner than a coarse cell could be
    cut; :attr:`Workspace.touches_bounds` tells when the result reaches the bounds.
    """
    box = np.asarray(box, dtype=float)
    coarse = grid_workspace(platform, axes, box, points, fixed_pose, interference)
    if not np.any(coarse.reachable):
        raise ValueError("no grid point of the workspace is reachable")
    tight = np.empty_like(box)
    for k, values in enumerate(coarse.coordinates):
        other = tuple(j for j in range(len(axes)) if j != k)
        hit = np.flatnonzero(np.any(coarse.reachable, axis=other))
        step = values[1] - values[0]
        tight[k] = (max(box[k, 0], values[hit[0]] - (margin + 0.5) * step),
                    min(box[k, 1], values[hit[-1]] + (margin + 0.5) * step))
    return tight


def tight_position_bounds(platform: Platform, orientation=(0.0, 0.0, 0.0),
                          interference: bool = True) -> np.ndarray:
    """:func:`position_bounds` shrunk by :func:`tighten_bounds`; shape (3, 2) [m]."""
    fixed = np.concatenate([np.zeros(3), np.asarray(orientation, dtype=float)])
    return tighten_bounds(platform, ("x", "y", "z"), position_bounds(platform, orientation),
                          fixed, interference)


def constant_orientation_workspace(
    platform: Platform,
    orientation=(0.0, 0.0, 0.0),
    points: int | Sequence[int] = 41,
    bounds=None,
    interference: bool = True,
    condition: bool = False,
    progress: Progress | None = None,
) -> Workspace:
    """Positions reachable at a fixed orientation, on an x, y, z grid.

    Parameters
    ----------
    orientation : array_like, shape (3,)
        ``[roll, pitch, yaw]`` relative to neutral [rad].
    points : int or (3,)
        Grid points per axis.
    bounds : array_like, shape (3, 2), optional
        Relative [m]; default :func:`tight_position_bounds`.
    """
    orientation = np.asarray(orientation, dtype=float)
    if orientation.shape != (3,) or not np.all(np.isfinite(orientation)):
        raise ValueError(f"orientation must be three finite angles, got {orientation!r}")
    box = (tight_position_bounds(platform, orientation, interference) if bounds is None
           else np.asarray(bounds, dtype=float))
    fixed = np.concatenate([np.zeros(3), orientation])
    return grid_workspace(platform, ("x", "y", "z"), box, points, fixed, interference,
                          condition, progress)


def orientation_workspace(
    platform: Platform,
    position=(0.0, 0.0, 0.0),
    points: int | Sequence[int] = 41,
    bounds=None,
    interference: bool = True,
    condition: bool = False,
    progress: Progress | None = None,
) -> Workspace:
    """Orientations reachable at a fixed position, on a roll, pitch, yaw grid.

    Parameters
    ----------
    position : array_like, shape (3,)
        Relative to neutral [m].
    bounds : array_like, shape (3, 2), optional
        Relative [rad]; default ±80° roll and pitch and ±120° yaw, shrunk by
        :func:`tighten_bounds`. The volume is in rad³ of Euler angles.
    """
    position = np.asarray(position, dtype=float)
    if position.shape != (3,) or not np.all(np.isfinite(position)):
        raise ValueError(f"position must be three finite numbers, got {position!r}")
    fixed = np.concatenate([position, np.zeros(3)])
    axes = ("roll", "pitch", "yaw")
    box = (tighten_bounds(platform, axes, np.array([[-80, 80], [-80, 80], [-120, 120]]) * DEG,
                          fixed, interference) if bounds is None
           else np.asarray(bounds, dtype=float))
    return grid_workspace(platform, axes, box, points, fixed, interference, condition,
                          progress)


def workspace_slice(
    platform: Platform,
    plane: str = "xy",
    offset: float = 0.0,
    orientation=(0.0, 0.0, 0.0),
    points: int = 201,
    bounds=None,
    interference: bool = True,
    condition: bool = True,
) -> Workspace:
    """A plane of the constant-orientation workspace, with its condition-number map.

    Parameters
    ----------
    plane : {"xy", "xz", "yz"}
    offset : float
        The third coordinate relative to neutral [m].
    orientation : array_like, shape (3,)
        Relative [rad].
    bounds : array_like, shape (2, 2), optional
        Default: the two axes' rows of :func:`position_bounds`.
    """
    if plane not in ("xy", "xz", "yz"):
        raise ValueError(f"plane must be xy, xz or yz, got {plane!r}")
    axes = tuple(plane)
    normal = ({"x", "y", "z"} - set(axes)).pop()
    orientation = np.asarray(orientation, dtype=float)
    if bounds is None:
        box = tight_position_bounds(platform, orientation, interference)
        bounds = box[[AXES.index(a) for a in axes]]
    fixed = np.concatenate([np.zeros(3), orientation])
    fixed[AXES.index(normal)] = float(offset)
    return grid_workspace(platform, axes, bounds, points, fixed, interference, condition)


#: The planes of :func:`orientation_slice`.
ORIENTATION_PLANES = (("roll", "pitch"), ("roll", "yaw"), ("pitch", "yaw"))


def orientation_slice(
    platform: Platform,
    plane: Sequence[str] = ("roll", "pitch"),
    offset: float = 0.0,
    position=(0.0, 0.0, 0.0),
    points: int = 161,
    bounds=None,
    interference: bool = True,
    condition: bool = True,
) -> Workspace:
    """A plane of the orientation workspace at ``position``, with its condition-number map,
    through exactly ``offset`` of the third angle (not the nearest plane of a 3-D grid).

    Parameters
    ----------
    plane : two of ``roll, pitch, yaw``
        In the order of :data:`ORIENTATION_PLANES`.
    offset : float
        The third angle relative to neutral [rad].
    position : array_like, shape (3,)
        Relative to neutral [m].
    bounds : array_like, shape (2, 2), optional
        Relative [rad]; default: those of :func:`orientation_workspace` for the two angles.
    """
    axes = tuple(plane)
    if axes not in ORIENTATION_PLANES:
        names = ", ".join("-".join(pair) for pair in ORIENTATION_PLANES)
        raise ValueError(f"plane must be one of {names}, got {'-'.join(map(str, axes))}")
    position = np.asarray(position, dtype=float)
    if position.shape != (3,) or not np.all(np.isfinite(position)):
        raise ValueError(f"position must be three finite numbers, got {position!r}")
    normal = ({"roll", "pitch", "yaw"} - set(axes)).pop()
    fixed = np.concatenate([position, np.zeros(3)])
    fixed[AXES.index(normal)] = float(offset)
    if bounds is None:
        full = np.array([[-80, 80], [-80, 80], [-120, 120]]) * DEG
        bounds = tighten_bounds(platform, axes,
                                full[[AXES.index(a) - 3 for a in axes]], fixed, interference)
    return grid_workspace(platform, axes, bounds, points, fixed, interference, condition)

