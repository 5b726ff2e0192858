"""Forward kinematics: the pose from the six leg lengths, by vectorised Newton-Raphson.

Every sample reports whether it converged; a sample that did not is NaN, never an unconverged
guess (:class:`ForwardKinematicsResult`), and :func:`forward_kinematics` raises
:class:`~hexamodel.errors.ConvergenceError` for it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._arrays import pose_array
from hexamodel._compiled import batch as _batch
from hexamodel.errors import ConvergenceError
from hexamodel.kinematics.legs import LegGeometry, leg_geometry, pose_jacobian_of
from hexamodel.kinematics.rotation import euler_rate_matrices

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


@dataclass(frozen=True)
class ForwardKinematicsResult:
    """What :func:`solve_forward_kinematics` found.

    Attributes
    ----------
    pose : (..., 6)
        The solution where ``converged``; NaN elsewhere (never an unconverged guess).
    converged : (...,) bool
    iterations : (...,) int
        Newton iterations each sample took.
    residual : (...,)
        ``max_i |IK(pose)_i - l_i|`` at the last iterate [m].
    """

    pose: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray

    @property
    def success(self) -> bool:
        """True when every sample converged."""
        return bool(np.all(self.converged))

    @property
    def failed(self) -> np.ndarray:
        """Flat indices of the samples that did not converge."""
        return np.flatnonzero(~self.converged)


def _newton(platform, lengths, guess, tolerance, max_iterations, max_angle_step):
    """Vectorised Newton-Raphson on flat (n, 6) arrays; only unconverged samples iterate."""
    n = lengths.shape[0]
    pose = guess.copy()
    iterations = np.zeros(n, dtype=int)
    residual = np.full(n, np.inf)
    converged = np.zeros(n, dtype=bool)
    active = np.arange(n)
    for iteration in range(max_iterations + 1):
        legs = leg_geometry(platform, pose[active])
        error = legs.lengths - lengths[active]
        res = np.max(np.abs(error), axis=-1)
        residual[active] = res
        done = res <= tolerance
        converged[active[done]] = True
        bad = ~np.isfinite(res)
        keep = ~done & ~bad
        active = active[keep]
        if active.size == 0 or iteration == max_iterations:
            break
        J = pose_jacobian_of(
            LegGeometry(legs.rotation[keep], legs.arms[keep], legs.lengths[keep],
                        legs.directions[keep]),
            euler_rate_matrices(pose[active, 3:]),
        )
        try:
            step = np.linalg.solve(J, error[keep][..., None])[..., 0]
        except np.linalg.LinAlgError:
            step = np.einsum("nij,nj->ni", np.linalg.pinv(J), error[keep])
        # Limit angular steps so that a poor guess cannot throw the iterate across a branch.
        largest = np.max(np.abs(step[:, 3:]), axis=-1)
        scale = np.minimum(1.0, max_angle_step / np.maximum(largest, 1e-300))
        pose[active] -= step * scale[:, None]
        iterations[active] += 1
    return pose, converged, iterations, residual


def solve_forward_kinematics(
    platform: Platform,
    lengths: np.ndarray,
    guess: np.ndarray | None = None,
    *,
    tolerance: float = 1e-11,
    max_iterations: int = 30,
    max_angle_step: float = 0.5,
    continuation: bool = True,
    compiled: bool | None = None,
) -> ForwardKinematicsResult:
    """Pose from leg lengths by Newton-Raphson with the analytic Jacobian.

    Every sample starts from ``guess`` (default: the neutral pose). For a trajectory, a
    batch of shape (T, 6) is solved at once; any sample that fails is solved again starting
    from the nearest earlier sample that converged (warm start along the time axis).

    Parameters
    ----------
    lengths : array_like, shape (..., 6)
        Leg lengths [m].
    guess : array_like, shape (6,) or (..., 6), optional
        Starting pose(s) [m, rad], e.g. the previous solution of a trajectory.
    tolerance : float
        Convergence when every leg's length error is at most this [m].
    max_iterations : int
        Newton iterations per attempt.
    max_angle_step : float
        Largest change of any angle in one Newton step [rad]; a longer step is shortened
        (whole, keeping its direction), so that a poor guess cannot throw the iterate onto
        another branch of solutions. ``inf`` gives plain Newton.
    continuation : bool
        Retry each failed sample of a batch from the nearest earlier converged sample.
    compiled : bool, optional
        None (default): the compiled batch core where it builds, else numpy; True: compiled
        or :class:`~hexamodel.step.native.KernelError`; False: numpy (the reference). Both
        run the same iteration (steps, damping, continuation, convergence test).

    Samples with a NaN or infinite leg length never converge: their pose is NaN.

    Returns
    -------
    ForwardKinematicsResult
        With NaN poses where the solver did not converge.
    """
    lengths = pose_array(lengths, "lengths")
    if not tolerance > 0:
        raise ValueError(f"tolerance must be positive, got {tolerance}")
    if int(max_iterations) < 1:
        raise ValueError(f"max_iterations must be at least 1, got {max_iterations}")
    if not max_angle_step > 0:
        raise ValueError(f"max_angle_step must be positive, got {max_angle_step}")
    shape = lengths.shape[:-1]
    flat = lengths.reshape(-1, 6)
    start = platform.neutral_pose if guess is None else pose_array(guess, "guess")
    start = np.broadcast_to(start, lengths.shape).reshape(-1, 6)
    lib = _batch.library(compiled)
    if lib is not None:
        try:
            pose, converged, iterations, residual = _batch.forward_kinematics(
                lib, platform, flat, start, tolerance, int(max_iterations),
                float(max_angle_step), continuation)
        except _batch.Refused:   # an exactly singular Jacobian: numpy's pseudo-inverse
            pass
        else:
            return ForwardKinematicsResult(pose.reshape(shape + (6,)),
                                           converged.reshape(shape),
                                           iterations.reshape(shape), residual.reshape(shape))
    pose, converged, iterations, residual = _newton(
        platform, flat, start, tolerance, int(max_iterations), float(max_angle_step)
    )
    if continuation and not np.all(converged) and flat.shape[0] > 1:
        # Continuation: retry failures from the closest earlier converged solution.
        for index in np.flatnonzero(~converged):
            earlier = np.flatnonzero(converged[:index])
            if earlier.size == 0:
                continue
            warm = pose[earlier[-1]][None]
            p, c, it, r = _newton(platform, flat[index][None], warm, tolerance,
                                  int(max_iterations), float(max_angle_step))
            pose[index], converged[index] = p[0], c[0]
            iterations[index] += it[0]
            residual[index] = r[0]
    pose[~converged] = np.nan
    return ForwardKinematicsResult(
        pose.reshape(shape + (6,)),
        converged.reshape(shape),
        iterations.reshape(shape),
        residual.reshape(shape),
    )


def forward_kinematics(
    platform: Platform, lengths: np.ndarray, guess: np.ndarray | None = None, **options
) -> np.ndarray:
    """Pose from leg lengths; raises :class:`ConvergenceError` if any sample fails.

    See :func:`solve_forward_kinematics` for the parameters.

    Returns
    -------
    numpy.ndarray, shape (..., 6)
        Absolute pose [m, rad].
    """
    result = solve_forward_kinematics(platform, lengths, guess, **options)
    if not result.success:
        failed = result.failed
        shown = ", ".join(str(i) for i in failed[:10]) + (" ..." if failed.size > 10 else "")
        raise ConvergenceError(
            f"forward kinematics did not converge for {failed.size} of "
            f"{result.converged.size} samples (flat indices {shown})",
            failed,
            result,
        )
    return result.pose
