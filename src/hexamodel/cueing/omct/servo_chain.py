"""The platform chain of one frequency on its own sample grid: the commands through the
leg servo and the platform's forward dynamics (RK4), the reference the batched path
(:mod:`hexamodel.cueing.omct.lanes`) is tested against; and the cues and limits of a
simulated motion, which both paths share."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexamodel.cueing.cues import pilot_cues
from hexamodel.cueing.omct.commanded import commands_at
from hexamodel.cueing.omct.response import OmctPoint, measured_points

if TYPE_CHECKING:
    from hexamodel.cueing.omct.definition import OmctOptions, OmctTest
    from hexamodel.model.platform import Platform
    from hexamodel.model.washout_parameters import WashoutParameters


def run_frequency(platform: Platform, parameters: WashoutParameters, options: OmctOptions,
                   k: int, tests: tuple[OmctTest, ...],
                   amplitudes: tuple[float, ...]) -> list[OmctPoint]:
    """All ``tests`` at frequency ``FREQUENCIES[k]``: the commanded chain, or the platform
    chain integrated on this frequency's own sample grid (:func:`_platform_chain`; what
    :func:`run_omct` does instead is :func:`run_lanes`, which tests compare with this)."""
    commands = commands_at(platform, parameters, options, k, tests, amplitudes)
    results = commands.results
    if options.chain == "commanded":
        poses = np.stack([r.pose for r in results], axis=1)
        forces = np.stack([r.cue_specific_force for r in results], axis=1)
    else:
        first = commands.first(options)
        poses, forces, acted = _platform_chain(
            platform, parameters, options, commands.step,
            np.stack([r.pose[first:] for r in results], axis=1),
            np.stack([r.velocity[first:] for r in results], axis=1))
        poses, forces = (np.concatenate([np.full((first,) + a.shape[1:], np.nan), a])
                         for a in (poses, forces))
        for i, names in enumerate(acted):
            commands.limits[i] += names
    return measured_points(commands, tests, poses, forces)


def derivative(x: np.ndarray, step: float) -> np.ndarray:
    """Time derivative of samples (T, ...): 4th-order central differences inside, 2nd-order
    at the two samples of each end (2e-5 relative error at 16 rad/s and 0.01 s)."""
    d = np.gradient(x, step, axis=0)
    d[2:-2] = (x[:-4] - 8.0 * x[1:-3] + 8.0 * x[3:-1] - x[4:]) / (12.0 * step)
    return d


def _platform_chain(platform, parameters, options, step, command, command_rate):
    """The commands (T, N, 6) (relative pose and its rate, N tests) through the servo and the
    platform's forward dynamics, as one batch from the first command's state: simulated
    relative poses (T, N, 6), cue forces (T, N, 3) and the limits that acted per test.

    The reference of the batched path (:func:`run_lanes`): one RK4 step per sample."""
    from hexamodel.dynamics.control import PDGravity
    from hexamodel.dynamics.forward import step as forward_step

    neutral = platform.neutral_pose
    pose_ref, rate_ref = neutral + command, command_rate
    count = pose_ref.shape[0]

    def reference(t):
        # Linear between samples: the RK4 stages fall at and half-way between them.
        x = min(max(t / step, 0.0), count - 1.0)
        n = min(int(x), count - 2)
        w = x - n
        return ((1.0 - w) * pose_ref[n] + w * pose_ref[n + 1],
                (1.0 - w) * rate_ref[n] + w * rate_ref[n + 1], None)

    servo = PDGravity(platform, reference, stiffness=options.servo_stiffness,
                      damping=options.servo_damping, legs=options.legs)
    q, qd = pose_ref[0].copy(), rate_ref[0].copy()
    poses, rates, taus = (np.empty_like(pose_ref) for _ in range(3))
    for n in range(count):
        poses[n], rates[n] = q, qd
        taus[n] = servo(n * step, q, qd)
        if n + 1 < count:
            q, qd = forward_step(platform, servo, n * step, q, qd, step, legs=options.legs,
                                 friction=options.friction, initial_forces=taus[n])
    if not (np.all(np.isfinite(poses)) and np.all(np.isfinite(rates))):
        raise ValueError("omct: the platform's simulation diverged (servo too stiff for dt?)")
    # The motion's acceleration: the simulated rates differentiated (4th-order central
    # differences). The equations of motion evaluated at the RK4 states are 2 % off at this
    # step: there q'' is set by the servo's tiny tracking error, which RK4 resolves coarsely
    # (the error falls as dt^4; the trajectory is fine).
    return cues_and_limits(platform, parameters, poses, rates, derivative(rates, step),
                            taus)


def cues_and_limits(platform, parameters, poses, rates, accelerations, taus):
    """Relative poses, cue forces and the platform's limits per test from the simulated
    absolute poses, rates, accelerations (T, N, 6) and the actuator forces (T', N, 6)."""
    neutral = platform.neutral_pose
    relative = poses - neutral
    force, _ = pilot_cues(platform, relative, rates, accelerations,
                          parameters.pilot_station)
    lengths = platform.inverse_kinematics(poses)
    actuator = platform.actuator
    acted = []
    for i in range(poses.shape[1]):
        names = []
        if np.any(np.abs(taus[:, i]) > actuator.max_force):
            names.append("force")
        if np.any((lengths[:, i] < actuator.min_length) | (lengths[:, i] > actuator.max_length)):
            names.append("stroke")
        acted.append(names)
    return relative, force, acted
