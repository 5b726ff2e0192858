"""Conditioning of the platform: how far a pose is from a singularity.

The condition number is that of the twist Jacobian with its angular columns divided by a
characteristic length (the platform's joint-circle radius), so it is dimensionless and free of
the Euler angles' own singularity; above :data:`SINGULARITY_THRESHOLD` a pose counts as
near-singular.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import pose_array
from hexamodel._compiled import batch as _batch
from hexamodel.kinematics.legs import twist_jacobian

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


def condition_number(
    platform: Platform, pose: np.ndarray, length_scale: float | None = None, *,
    compiled: bool | None = None,
) -> np.ndarray:
    """Condition number of the dimensionally consistent twist Jacobian.

    The angular columns of :func:`twist_jacobian` (metres) are divided by a characteristic
    length, by default the radius of the platform's joint circle, so that every entry is
    dimensionless; the 2-norm condition number of that matrix is returned. It is 1 for an
    isotropic platform and grows without bound towards a singularity.

    Parameters
    ----------
    pose : array_like, shape (..., 6)
    length_scale : float, optional
        Characteristic length [m].
    compiled : bool, optional
        As in :func:`hexamodel.kinematics.legs.inverse_kinematics` (the compiled path:
        one-sided Jacobi rotations, singular values to LAPACK's accuracy).

    Returns
    -------
    numpy.ndarray, shape (...,)
    """
    scale = platform.geometry.platform_scale if length_scale is None else float(length_scale)
    if not scale > 0:
        raise ValueError(f"length_scale must be positive, got {length_scale}")
    pose = pose_array(pose)
    lib = _batch.library(compiled)
    if lib is not None:
        try:
            return _batch.condition(lib, platform, pose, scale)
        except _batch.Refused:   # a non-finite Jacobian: numpy's SVD decides
            pass
    J = twist_jacobian(platform, pose, compiled=False)
    J[..., 3:] /= scale
    # A pose that is not finite (a failed forward kinematics' NaN sample) has no condition
    # number: NaN there, as the poses' other functions give; numpy's SVD would refuse the
    # whole batch for it (LinAlgError: SVD did not converge).
    finite = np.all(np.isfinite(J), axis=(-2, -1))
    condition = np.full(finite.shape, np.nan)
    singular_values = np.linalg.svd(J[finite], compute_uv=False)
    with np.errstate(divide="ignore"):
        condition[finite] = singular_values[..., 0] / singular_values[..., -1]
    return condition if condition.ndim else condition[()]


#: Condition number above which a pose is flagged as near-singular.
SINGULARITY_THRESHOLD = 100.0


def is_singular(
    platform: Platform, pose: np.ndarray, threshold: float = SINGULARITY_THRESHOLD, *,
    compiled: bool | None = None,
) -> np.ndarray:
    """True where :func:`condition_number` exceeds ``threshold``; shape (...,)."""
    return condition_number(platform, pose, compiled=compiled) > threshold
