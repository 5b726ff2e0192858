"""Singularities along trajectories: near-singular spans and crossings of ``det J = 0``.

The platform is singular where its twist Jacobian loses rank. Sampled trajectories can step
over a singular pose without any sample being near it, so two tests are made: the condition
number (:func:`hexamodel.kinematics.legs.condition_number`) above a threshold at a sample, and a
change of sign of ``det J`` between consecutive samples (the determinant is continuous along a
continuous motion, so it must pass through zero in between). Condition-number maps over
workspace slices are :func:`hexamodel.analysis.workspace.workspace_slice` with ``condition=True``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import pose_array
from hexamodel._compiled import batch as _batch
from hexamodel.kinematics.legs import twist_jacobian

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform
    from hexamodel.trajectories.trajectory import Trajectory


def intervals(time: np.ndarray, flags: np.ndarray) -> tuple[tuple[float, float], ...]:
    """Spans ``(first, last)`` of the times [s] of each run of consecutive true ``flags``.

    Parameters
    ----------
    time : array_like, shape (T,)
    flags : array_like of bool, shape (T,)
    """
    flags = np.asarray(flags, dtype=bool)
    time = np.asarray(time, dtype=float)
    edges = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return tuple((float(time[a]), float(time[b])) for a, b in zip(starts, ends, strict=True))


def jacobian_determinants(platform: Platform, poses: np.ndarray, *,
                          compiled: bool | None = None) -> np.ndarray:
    """``det`` of the twist Jacobian (rows ``[u_i, (R a_i) x u_i]``), shape (...,) [m³].

    ``compiled`` as in :func:`hexamodel.kinematics.legs.inverse_kinematics` (the compiled
    path: Gaussian elimination with partial pivoting, as LAPACK's, in C).
    """
    poses = pose_array(poses)
    lib = _batch.library(compiled)
    if lib is not None:
        try:
            return _batch.determinant(lib, platform, poses)
        except _batch.Refused:   # a non-finite Jacobian: numpy decides
            pass
    return np.linalg.det(twist_jacobian(platform, poses, compiled=False))


def singularity_crossings(platform: Platform, trajectory: Trajectory, *,
                          compiled: bool | None = None) -> np.ndarray:
    """Times [s] where ``det J`` changes sign between two samples (linearly interpolated);
    ``compiled`` as in :func:`jacobian_determinants`.

    Returns
    -------
    numpy.ndarray, shape (K,)
        Empty when the trajectory never crosses a singularity (between samples or at one).
    """
    det = jacobian_determinants(platform, trajectory.pose, compiled=compiled)
    time = trajectory.time
    sign = np.sign(det)
    index = np.flatnonzero(sign[:-1] * sign[1:] < 0)
    fraction = det[index] / (det[index] - det[index + 1])
    zeros = np.flatnonzero(sign == 0)
    return np.sort(np.concatenate([time[index] + fraction * (time[index + 1] - time[index]),
                                   time[zeros]]))
