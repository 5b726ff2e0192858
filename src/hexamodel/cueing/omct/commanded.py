"""The commanded chain: every test's input at one frequency through the motion cueing
(the classical washout and safety layer, or the MPC), and the limits that acted there."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexamodel.cueing.aircraft import body_to_platform
from hexamodel.cueing.omct.definition import FREQUENCIES, OmctOptions, omct_input
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.model.washout_parameters import WashoutParameters


def tilt_limits_acted(parameters: WashoutParameters, specific_force: np.ndarray,
                      gravity: float, step: float) -> tuple[bool, bool]:
    """Whether tilt coordination's angle and rate limits act on this input (T, 3).

    Judged from the input alone: the scaled specific force's horizontal part needs a tilt
    ``asin(K |f_xy| / g)`` beyond ``tilt_limit``; or the tilt target (pitch
    ``-asin(K_x f_x / g)``, roll ``asin(K_y f_y / (g cos pitch))``, platform frame) moves by
    more than ``tilt_rate_limit * step`` in a step.
    """
    if gravity == 0.0:
        return False, False
    p = parameters
    force = body_to_platform(specific_force)
    fx, fy = p.gain_x * force[:, 0] / gravity, p.gain_y * force[:, 1] / gravity
    angle = bool(np.any(np.hypot(fx, fy) > np.sin(p.tilt_limit) * (1.0 + 1e-12)))
    pitch = -np.arcsin(np.clip(fx, -1.0, 1.0))
    roll = np.arcsin(np.clip(fy / np.cos(pitch), -1.0, 1.0))
    target = np.stack([roll, pitch], axis=-1)
    change = np.abs(np.diff(np.vstack([np.zeros((1, 2)), target]), axis=0))
    return angle, bool(np.any(change > p.tilt_rate_limit * step * (1.0 + 1e-9)))


#: Samples of the commanded chain past the measured window: the per-frequency integration
#: reads two (for its central differences), the batched one's common grid needs a few more
#: steps past the window (:func:`run_lanes`). The washout is causal, so the extra samples
#: change none before them; the limits are judged over the first ``end + 2`` only.
PAST = 2
PAST_BATCHED = 12


@dataclass
class Commands:
    """The commanded chain of all tests at one frequency (what both platform paths start
    from): timing, inputs, the washout's results (``samples`` of them) and the limits."""

    k: int
    omega: float
    step: float
    start: int
    end: int
    inputs: list
    results: list
    limits: list

    def first(self, options: OmctOptions) -> int:
        """Sample where the platform simulation starts (``lead_time`` before ``start``)."""
        return max(0, self.start - int(np.ceil(options.lead_time / self.step - 1e-9)))


def commands_at(platform, parameters, options, k, tests, amplitudes, past=PAST) -> Commands:
    omega = FREQUENCIES[k]
    step, fade, start, end = options.timing(omega)
    gravity = platform.gravity
    judged = end + PAST
    inputs, results, limits = [], [], []
    cueing = _cueing(platform, parameters, options, step)
    for test, amplitude in zip(tests, amplitudes, strict=True):
        motion = omct_input(test, omega, amplitude, step, end + past, fade, gravity)
        cueing.reset()
        result = cueing.run(motion.specific_force, motion.angular_rate)
        acted = []
        if result.limited[:judged].any():
            acted.append("safety")
        if options.algorithm == "classical":
            angle, rate = tilt_limits_acted(parameters, motion.specific_force[:judged],
                                            gravity, step)
            acted += ["tilt_angle"] * angle + ["tilt_rate"] * rate
        else:
            acted += ["fallback"] * bool(result.fallback[:judged].any())
            acted += ["mpc_bound"] * bool(cueing.at_bounds(result)[:judged].any())
        inputs.append(motion)
        results.append(result)
        limits.append(acted)
    return Commands(k, omega, step, start, end, inputs, results, limits)


def _cueing(platform, parameters, options, step):
    """The motion cueing of ``options.algorithm`` at sampling step ``step``."""
    if options.algorithm == "classical":
        return MotionCueing(platform, parameters, dt=step)
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    mpc = MpcParameters(compiled=True, budget=None) if options.mpc is None else options.mpc
    return MpcCueing(platform, parameters, dt=step, mpc=mpc)
