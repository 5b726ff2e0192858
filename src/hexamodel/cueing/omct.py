"""The Objective Motion Cueing Test (OMCT): frequency responses of the whole motion system.

The OMCT (ICAO Doc 9625 ed. 3/4, Attachment F; Hosman & Advani, Aeronautical Journal 2016)
drives the motion system with one sinusoid of the aircraft's motion at the pilot reference
point and compares the simulator's motion at the same point with it, at twelve frequencies,
in ten tests (:data:`TESTS`): six direct ones (θ→θ, φ→φ, ψ→ψ, f_x→f_x, f_y→f_y, f_z→f_z)
and four cross-couplings (θ→f_x, φ→f_y, f_x→θ, f_y→φ).

**Inputs** (aircraft body axes, SI; what a flight model gives at the pilot reference point,
the centre of the aircraft's rotation in these tests):

- rotational test, angle ``A e(t) sin(w t)`` about one axis: its body rate is the angle's
  exact derivative (one axis, so Euler rate = body rate) and its specific force is gravity's
  share, ``f = -R^T (0, 0, g)``: pitch ``(g sin θ, 0, -g cos θ)``, roll
  ``(0, -g sin φ, -g cos φ)``, yaw ``(0, 0, -g)``;
- translational test: ``f = (0, 0, -g) + A e(t) sin(w t)`` along one axis, no rotation.

``e(t)`` fades in smoothly (``10 x^3 - 15 x^4 + 6 x^5``, ``x = t / T_f``, so that rate and
acceleration stay continuous), then stays at 1
for a settling time and the whole periods that are measured (:class:`OmctOptions`). The
sampling step is shortened slightly per frequency so that a period is a whole number of
samples: the single-bin DFT over whole periods then sees no leakage from the harmonics.

**Outputs**: the simulator's attitude (aerospace angles) or the specific force at the
pilot's head (:func:`hexamodel.cueing.cues.pilot_cues`, aircraft axes), over the measured
periods; gain ``|Y| / |U|`` and phase ``arg(Y / U)`` of the fundamentals of output ``Y`` and
input ``U``, and the distortion: the RMS of what is left of the output after its mean and
fundamental, over the fundamental's RMS.

**Chains**: ``"commanded"``, the washout and the safety layer (:class:`MotionCueing`), the
simulator's motion being the commanded pose; ``"platform"``, that command through the legs'
inverse kinematics, the leg servo :class:`hexamodel.dynamics.control.PDGravity` and the
platform's forward dynamics with the legs' mass and friction
(:func:`hexamodel.dynamics.forward.step`, RK4), the simulator's motion being the simulated
pose. All runs are integrated as one batch per worker at the common step ``dt`` and
interpolated back to each frequency's own samples (see "the batched platform chain" below:
within 1.2e-4 in gain and 0.07° in phase of integrating each frequency at its own step, a
tenth of RK4's own error there).

**Limits**: a point is ``limited`` when, anywhere in its run, the safety layer scaled the
command, the tilt coordination's angle or rate limit acted (judged from the input: the
scaled specific force's tilt, ``asin(K |f_xy| / g)`` beyond ``tilt_limit``, or the tilt
target moving faster than ``tilt_rate_limit``), and in the ``platform`` chain also when an
actuator force exceeded ``max_force`` or a leg left its stroke. The MPC
(``OmctOptions.algorithm="mpc"``) has no tilt-coordination channel: its points are limited
where the safety layer acted, a sample fell back to the classical washout, or one of its own
leg or tilt constraints was reached (``"mpc_bound"``: the MPC is then nonlinear).

The input amplitudes and the fidelity regions are data (:func:`read_amplitudes`,
:func:`read_regions`); the shipped amplitude table is NOT ICAO's (whose numbers this project
could not obtain) but this platform's, by the rule in its file (:func:`derive_amplitudes`).
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from os import PathLike
from typing import TYPE_CHECKING

import numpy as np

from hexamodel import _validate
from hexamodel._compiled import batch as _batch
from hexamodel.cueing.aircraft import attitude_to_platform, body_to_platform
from hexamodel.cueing.cues import pilot_cues
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters
    from hexamodel.model.platform import Platform

#: The twelve test frequencies [rad/s]: ``10**(0.2 k - 1)``, k = 0 .. 11 (0.1 ... 15.849).
FREQUENCIES = tuple(float(10.0 ** (0.2 * k - 1.0)) for k in range(12))

#: The chains :func:`run_omct` can measure.
CHAINS = ("commanded", "platform")

#: The cueing algorithms :func:`run_omct` can drive: the classical washout
#: (:class:`MotionCueing`) or model-predictive cueing (:class:`hexamodel.cueing.mpc.MpcCueing`).
ALGORITHMS = ("classical", "mpc")

#: Signal names: the three aerospace angles and the three specific-force components.
SIGNALS = ("phi", "theta", "psi", "f_x", "f_y", "f_z")
_UNITS = {"phi": "rad", "theta": "rad", "psi": "rad", "f_x": "m/s2", "f_y": "m/s2",
          "f_z": "m/s2"}


@dataclass(frozen=True)
class OmctTest:
    """One of the ten tests: its number, input and output signal (names of :data:`SIGNALS`)."""

    number: int
    input: str
    output: str

    @property
    def rotational(self) -> bool:
        """Whether the input is an angle (tests 1-3, 7, 8)."""
        return self.input in ("phi", "theta", "psi")

    @property
    def input_unit(self) -> str:
        return _UNITS[self.input]

    @property
    def output_unit(self) -> str:
        return _UNITS[self.output]


#: The ten tests in their order.
TESTS = (
    OmctTest(1, "theta", "theta"), OmctTest(2, "phi", "phi"), OmctTest(3, "psi", "psi"),
    OmctTest(4, "f_x", "f_x"), OmctTest(5, "f_y", "f_y"), OmctTest(6, "f_z", "f_z"),
    OmctTest(7, "theta", "f_x"), OmctTest(8, "phi", "f_y"),
    OmctTest(9, "f_x", "theta"), OmctTest(10, "f_y", "phi"),
)


@dataclass(frozen=True)
class OmctOptions:
    """How the runs are made.

    Parameters
    ----------
    chain : {"commanded", "platform"}
        What is measured (module docstring). Default ``"platform"``.
    dt : float
        Largest sampling step [s], > 0; each frequency uses the largest step at or below it
        that divides the period evenly.
    fade_time : float
        Length of the fade-in [s], > 0.
    settle_time : float
        Time at full amplitude before the measurement [s], >= 0.
    measure_time : float
        Least length of the measurement [s], > 0; at least one whole period.
    servo_stiffness, servo_damping : float
        The leg servo's gains (:class:`~hexamodel.dynamics.control.PDGravity`) [N/m], [N s/m]
        (``platform`` chain).
    legs, friction : bool
        Plant model of the ``platform`` chain: the legs' mass, the actuators' friction.
    lead_time : float
        The ``platform`` chain's simulation starts this long before the measurement [s],
        > 0, at the commanded pose and rate (the servo's transient dies out in a fraction of
        it; the washout's own transients are over by then).
    algorithm : {"classical", "mpc"}
        The motion cueing driven (:data:`ALGORITHMS`). Default ``"classical"``.
    mpc : MpcParameters, optional
        ``"mpc"``'s parameters; default ``MpcParameters(compiled=True, budget=None)``: no time
        budget, so no sample falls back for being slow and the result does not depend on the
        machine's load (CasADi needed: ``pip install "hexamodel[mpc]"``).
    compiled : bool, optional
        The ``platform`` chain's servo and RK4 steps in the compiled batch core (None, the
        default: where it builds; True: required; False: numpy,
        :func:`hexamodel.dynamics.forward.step`).
    """

    chain: str = "platform"
    dt: float = 0.01
    fade_time: float = 8.0
    settle_time: float = 12.0
    measure_time: float = 4.0
    servo_stiffness: float = 2.0e6
    servo_damping: float = 6.0e4
    legs: bool = True
    friction: bool = True
    lead_time: float = 1.0
    algorithm: str = "classical"
    mpc: MpcParameters | None = None
    compiled: bool | None = None

    def __post_init__(self) -> None:
        if self.chain not in CHAINS:
            raise ValueError(f"chain must be one of {', '.join(CHAINS)}, got {self.chain!r}")
        if self.algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                             f"{self.algorithm!r}")
        for name in ("dt", "fade_time", "measure_time", "servo_stiffness", "lead_time"):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))
        for name in ("settle_time", "servo_damping"):
            object.__setattr__(self, name, _validate.non_negative(name, getattr(self, name)))

    def timing(self, omega: float) -> tuple[float, int, int, int]:
        """``(step, fade, start, end)`` for frequency ``omega`` [rad/s]: the step [s] and
        the sample indices where the fade ends and the measured whole periods start and end
        (the run has ``end`` samples, ``t = step * n``)."""
        period = 2.0 * np.pi / omega
        per_period = int(np.ceil(period / self.dt - 1e-9))
        step = period / per_period
        fade = int(np.ceil(self.fade_time / step - 1e-9))
        periods = max(1, int(np.ceil(self.measure_time / period - 1e-9)))
        start = fade + int(np.ceil(self.settle_time / step - 1e-9))
        return step, fade, start, start + periods * per_period


@dataclass(frozen=True)
class OmctInput:
    """The aircraft's motion of one run (aircraft body axes, time first).

    Attributes
    ----------
    time : (T,)
        [s].
    signal : (T,)
        The input signal (angle [rad] or specific-force component [m/s²], its rest value
        removed).
    specific_force, angular_rate : (T, 3)
        What the washout receives [m/s²], [rad/s].
    angle, rate, acceleration : (T, 3)
        Aerospace attitude ``phi, theta, psi`` [rad] and its first and second derivatives
        (zero for a translational test).
    """

    time: np.ndarray
    signal: np.ndarray
    specific_force: np.ndarray
    angular_rate: np.ndarray
    angle: np.ndarray
    rate: np.ndarray
    acceleration: np.ndarray


def omct_input(test: OmctTest, omega: float, amplitude: float, step: float, samples: int,
               fade: int, gravity: float) -> OmctInput:
    """The aircraft's motion for one run (see the module docstring).

    Parameters
    ----------
    test : OmctTest
    omega : float
        [rad/s].
    amplitude : float
        Of the angle [rad] or specific force [m/s²].
    step : float
        Sampling step [s].
    samples, fade : int
        Length of the run and of the fade-in, in samples.
    gravity : float
        [m/s²].
    """
    t = step * np.arange(samples)
    fade_time = step * fade
    # smootherstep 10 x^3 - 15 x^4 + 6 x^5: rate and acceleration continuous at both ends
    x = np.minimum(t / fade_time, 1.0)
    e = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    de = 30.0 * x**2 * (1.0 - x) ** 2 / fade_time
    dde = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / fade_time**2
    s, c = np.sin(omega * t), np.cos(omega * t)
    u = amplitude * e * s
    du = amplitude * (de * s + e * omega * c)
    ddu = amplitude * (dde * s + 2.0 * de * omega * c - e * omega**2 * s)
    force = np.zeros((samples, 3))
    force[:, 2] = -gravity
    angle, rate, acceleration = (np.zeros((samples, 3)) for _ in range(3))
    if test.rotational:
        axis = ("phi", "theta", "psi").index(test.input)
        angle[:, axis], rate[:, axis], acceleration[:, axis] = u, du, ddu
        if test.input == "theta":
            force[:, 0], force[:, 2] = gravity * np.sin(u), -gravity * np.cos(u)
        elif test.input == "phi":
            force[:, 1], force[:, 2] = -gravity * np.sin(u), -gravity * np.cos(u)
    else:
        force[:, ("f_x", "f_y", "f_z").index(test.input)] += u
    return OmctInput(t, u, force, rate.copy(), angle, rate, acceleration)


def fundamental(signal: np.ndarray, time: np.ndarray, omega: float) -> tuple[complex, float]:
    """Fundamental and distortion of ``signal`` over whole periods (time first).

    Parameters
    ----------
    signal : (N, ...)
        Samples over whole periods of ``omega`` (evenly spaced, none repeated).
    time : (N,)
        [s].
    omega : float
        [rad/s].

    Returns
    -------
    coefficient : complex array (...)
        ``Y`` with ``signal ≈ mean + Re(Y exp(i omega t))``.
    distortion : array (...)
        RMS of the rest over the fundamental's RMS (``inf`` for a zero fundamental).
    """
    signal = np.asarray(signal, dtype=float)
    rotor = np.exp(-1j * omega * time).reshape((-1,) + (1,) * (signal.ndim - 1))
    coefficient = 2.0 * np.mean(signal * rotor, axis=0)
    rest = signal - signal.mean(axis=0) - np.real(coefficient * np.conj(rotor))
    with np.errstate(divide="ignore", invalid="ignore"):
        distortion = np.sqrt(np.mean(rest**2, axis=0)) / (np.abs(coefficient) / np.sqrt(2.0))
    return coefficient, distortion


def _output_signal(test: OmctTest, pose: np.ndarray, force: np.ndarray) -> np.ndarray:
    """The test's output from the simulator's relative pose (..., 6) and cue force (..., 3)."""
    if test.output in ("phi", "theta", "psi"):
        return attitude_to_platform(pose[..., 3:])[..., ("phi", "theta", "psi").index(
            test.output)]
    return force[..., ("f_x", "f_y", "f_z").index(test.output)]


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


@dataclass(frozen=True)
class OmctPoint:
    """One run's result (arrays over the tests of one frequency in :func:`_run_frequency`)."""

    gain: float
    phase_deg: float
    distortion: float
    limits: tuple[str, ...]


#: Samples of the commanded chain past the measured window: the per-frequency integration
#: reads two (for its central differences), the batched one's common grid needs a few more
#: steps past the window (:func:`_run_lanes`). The washout is causal, so the extra samples
#: change none before them; the limits are judged over the first ``end + 2`` only.
_PAST = 2
_PAST_BATCHED = 12


@dataclass
class _Commands:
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


def _commands(platform, parameters, options, k, tests, amplitudes, past=_PAST) -> _Commands:
    omega = FREQUENCIES[k]
    step, fade, start, end = options.timing(omega)
    gravity = platform.gravity
    judged = end + _PAST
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
    return _Commands(k, omega, step, start, end, inputs, results, limits)


def _points(commands: _Commands, tests, poses, forces) -> list[OmctPoint]:
    """Gain, phase and distortion per test from the simulator's relative poses (T, N, 6) and
    cue forces (T, N, 3) on the frequency's own sample grid (rows before the platform
    simulation's start may be NaN)."""
    window = slice(commands.start, commands.end)
    time = commands.inputs[0].time[window]
    omega = commands.omega
    points = []
    for i, test in enumerate(tests):
        u, _ = fundamental(commands.inputs[i].signal[window], time, omega)
        y, distortion = fundamental(_output_signal(test, poses[window, i], forces[window, i]),
                                    time, omega)
        ratio = y / u
        phase = float(np.degrees(np.angle(ratio)))
        if phase <= -180.0:
            phase += 360.0
        points.append(OmctPoint(float(abs(ratio)), phase, float(distortion),
                                tuple(commands.limits[i])))
    return points


def _cueing(platform, parameters, options, step):
    """The motion cueing of ``options.algorithm`` at sampling step ``step``."""
    if options.algorithm == "classical":
        return MotionCueing(platform, parameters, dt=step)
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    mpc = MpcParameters(compiled=True, budget=None) if options.mpc is None else options.mpc
    return MpcCueing(platform, parameters, dt=step, mpc=mpc)


def _run_frequency(platform: Platform, parameters: WashoutParameters, options: OmctOptions,
                   k: int, tests: tuple[OmctTest, ...],
                   amplitudes: tuple[float, ...]) -> list[OmctPoint]:
    """All ``tests`` at frequency ``FREQUENCIES[k]``: the commanded chain, or the platform
    chain integrated on this frequency's own sample grid (:func:`_platform_chain`; what
    :func:`run_omct` does instead is :func:`_run_lanes`, which tests compare with this)."""
    commands = _commands(platform, parameters, options, k, tests, amplitudes)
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
    return _points(commands, tests, poses, forces)


def _derivative(x: np.ndarray, step: float) -> np.ndarray:
    """Time derivative of samples (T, ...): 4th-order central differences inside, 2nd-order
    at the two samples of each end (2e-5 relative error at 16 rad/s and 0.01 s)."""
    d = np.gradient(x, step, axis=0)
    d[2:-2] = (x[:-4] - 8.0 * x[1:-3] + 8.0 * x[3:-1] - x[4:]) / (12.0 * step)
    return d


def _platform_chain(platform, parameters, options, step, command, command_rate):
    """The commands (T, N, 6) (relative pose and its rate, N tests) through the servo and the
    platform's forward dynamics, as one batch from the first command's state: simulated
    relative poses (T, N, 6), cue forces (T, N, 3) and the limits that acted per test.

    The reference of the batched path (:func:`_run_lanes`): one RK4 step per sample."""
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
    return _cues_and_limits(platform, parameters, poses, rates, _derivative(rates, step),
                            taus)


def _cues_and_limits(platform, parameters, poses, rates, accelerations, taus):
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


# --- the batched platform chain ----------------------------------------------------------
#
# Integrated one frequency at a time (above), the platform chain is ~20 000 RK4 steps of a
# batch of ten, and a step's cost is numpy's per-call overhead more than the batch's size
# (CPU per step on this machine: 3.4 ms for 10 runs, 3.5 for 20, 4.9 for 60, 6.6 for 120).
# So the runs go side by side into one batch per worker, at one step:
#
# - pieces: a run longer than ``_PIECE_TIME`` is cut into pieces, each simulated from the
#   commanded state ``lead_time`` before its first sample, as the run itself is (the
#   servo's transient from there has died out by many orders of magnitude when the piece's
#   samples begin; the plant is stateless but for (q, q'));
# - lanes: each piece takes one slot per test, and pieces follow one another in the same
#   slots (first-fit decreasing into "lanes" as long as the longest piece), each frequency
#   in one worker's batch: all twelve make thirteen lanes of at most 1 707 steps, six or
#   seven per worker;
# - the common grid ``h = options.dt`` (each frequency's own step is at most that, shortened
#   by up to 1 % so that a period is a whole number of samples): each piece's servo follows
#   the same reference as before, its commanded samples interpolated linearly (now at the
#   common grid's RK4 stages), and its state is brought back to the frequency's own samples
#   by cubic Hermite interpolation: pose from (q, q'), rate from (q', q''), acceleration
#   from (q'', q'''), those derivatives by central differences on the common grid. The
#   interpolation error is O((w h)^4), about 1e-6 of the signal at 16 rad/s, and the
#   single-bin DFT over whole periods sees the same samples as before.
#
# The result differs from the per-frequency integration (:func:`_run_frequency`) by RK4's
# error at a step up to 1 % longer (the reference's kinks at the own samples now fall inside
# RK4 steps), the interpolation and the pieces' start: tests/test_omct.py bounds it.

#: Longest stretch of a run's own samples one piece covers [s] (plus ``lead_time``).
_PIECE_TIME = 16.0


@dataclass(frozen=True)
class _Piece:
    """Own samples ``lo`` to ``hi`` (exclusive) of frequency ``k``'s run, simulated from
    sample ``begin`` (``lead_time`` earlier, or the run's first) for ``nodes`` common-grid
    nodes: to the last sample, plus six so that the differences and the interpolation there
    are central ones."""

    k: int
    begin: int
    lo: int
    hi: int
    nodes: int


def _pieces(options: OmctOptions, k: int, piece_time: float = _PIECE_TIME) -> list[_Piece]:
    """Frequency ``k``'s run (own samples from the simulation's start to ``end + 2``) in
    pieces of at most ``piece_time`` [s] of samples."""
    step, _, start, end = options.timing(FREQUENCIES[k])
    lead = int(np.ceil(options.lead_time / step - 1e-9))
    first = max(0, start - lead)
    longest = max(1, int(piece_time / step))
    pieces = []
    for lo in range(first, end + _PAST, longest):
        hi = min(lo + longest, end + _PAST)
        begin = first if lo == first else lo - lead
        span = (hi - 1 - begin) * step
        pieces.append(_Piece(k, begin, lo, hi, int(np.ceil(span / options.dt - 1e-9)) + 7))
    return pieces


def _packs(options: OmctOptions, ks, workers: int,
           piece_time: float = _PIECE_TIME) -> list[list[tuple[_Piece, ...]]]:
    """The frequencies ``ks`` shared among at most ``workers`` batches (each frequency whole
    in one, so that the batch can finish its points; the longest runs first, each to the
    least loaded batch), and each batch's pieces in lanes (first-fit decreasing into lanes
    as long as the longest piece of all, longest lane first)."""
    pieces = {k: _pieces(options, k, piece_time) for k in ks}
    capacity = max(p.nodes for group in pieces.values() for p in group)
    loads, groups = [0] * workers, [[] for _ in range(workers)]
    for k in sorted(ks, key=lambda k: -sum(p.nodes for p in pieces[k])):
        i = loads.index(min(loads))
        groups[i].append(k)
        loads[i] += sum(p.nodes for p in pieces[k])
    packs = []
    for group in groups:
        lanes: list[list[_Piece]] = []
        for piece in sorted((p for k in group for p in pieces[k]), key=lambda p: -p.nodes):
            for lane in lanes:
                if _lane_length(lane) + piece.nodes <= capacity:
                    lane.append(piece)
                    break
            else:
                lanes.append([piece])
        if lanes:
            packs.append(sorted((tuple(lane) for lane in lanes), key=_lane_length,
                                reverse=True))
    return packs


def _lane_length(lane) -> int:
    return sum(p.nodes for p in lane)


def _hermite(values: np.ndarray, slopes: np.ndarray, step: float,
             time: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation of samples (T, ...) at ``n step`` with their time
    derivatives ``slopes``, at ``time`` (S,) within the samples' span."""
    x = np.clip(time / step, 0.0, values.shape[0] - 1.0)
    n = np.minimum(x.astype(int), values.shape[0] - 2)
    u = (x - n).reshape((-1,) + (1,) * (values.ndim - 1))
    u2, u3 = u * u, u * u * u
    return ((2.0 * u3 - 3.0 * u2 + 1.0) * values[n] + (u3 - 2.0 * u2 + u) * step * slopes[n]
            + (3.0 * u2 - 2.0 * u3) * values[n + 1] + (u3 - u2) * step * slopes[n + 1])


def _run_lanes(platform: Platform, parameters: WashoutParameters, options: OmctOptions,
               lanes: tuple[tuple[_Piece, ...], ...], tests: tuple[OmctTest, ...],
               amplitudes: dict[int, tuple[float, ...]],
               report: Callable[[float], None] | None = None) -> dict[int, list[OmctPoint]]:
    """The platform chain of ``tests`` for the pieces in ``lanes`` (all pieces of each
    frequency among them) as one batch on the common grid (see the comment above);
    ``report(fraction)`` is called as it goes (an exception it raises stops the run).
    Returns the points per frequency index."""
    from hexamodel.dynamics.control import PDGravity
    from hexamodel.dynamics.forward import step as forward_step

    h = options.dt
    width = len(tests)
    neutral = platform.neutral_pose
    ks = sorted({p.k for lane in lanes for p in lane})
    commands = {k: _commands(platform, parameters, options, k, tests, amplitudes[k],
                             past=_PAST_BATCHED) for k in ks}
    # Where each piece sits: lane (its slots), first node; the longest lane is the batch's.
    place = []
    for lane_index, lane in enumerate(lanes):
        offset = 0
        for piece in lane:
            place.append((piece, slice(lane_index * width, (lane_index + 1) * width), offset,
                          piece is lane[-1]))
            offset += piece.nodes
    length = max(_lane_length(lane) for lane in lanes)
    batch = len(lanes) * width

    # The servo's reference at every RK4 stage (node m/2 of the common grid, m = 0 .. 2L-2):
    # each piece's commanded samples from its ``begin`` interpolated linearly at its own
    # time, held after the last (a lane's last piece to the batch's end: it rests there).
    stages = 2 * length - 1
    reference_pose = np.empty((stages, batch, 6))
    reference_rate = np.empty((stages, batch, 6))
    starts = {}                                     # node -> [(slots, pose, rate)]
    for piece, slots, offset, last_in_lane in place:
        c = commands[piece.k]
        pose = neutral + np.stack([r.pose[piece.begin:] for r in c.results], axis=1)
        rate = np.stack([r.velocity[piece.begin:] for r in c.results], axis=1)
        m = np.arange(2 * offset, stages if last_in_lane else 2 * (offset + piece.nodes) - 1)
        x = np.clip((m - 2 * offset) * (0.5 * h) / c.step, 0.0, pose.shape[0] - 1.0)
        n = np.minimum(x.astype(int), pose.shape[0] - 2)
        w = (x - n)[:, None, None]
        reference_pose[m, slots] = (1.0 - w) * pose[n] + w * pose[n + 1]
        reference_rate[m, slots] = (1.0 - w) * rate[n] + w * rate[n + 1]
        starts.setdefault(offset, []).append((slots, pose[0], rate[0]))

    def reference(t):
        m = int(round(2.0 * t / h))
        return reference_pose[m], reference_rate[m], None

    servo = PDGravity(platform, reference, stiffness=options.servo_stiffness,
                      damping=options.servo_damping, legs=options.legs)
    gains = (options.servo_stiffness, options.servo_damping, options.legs)
    lib = _batch.library(options.compiled)
    if lib is not None:   # the reference's leg lengths and speeds at every stage, at once
        reference_lengths, reference_speeds = _batch.legs(
            lib, platform, reference_pose, reference_rate, speeds=True)
    q, qd = np.empty((batch, 6)), np.empty((batch, 6))
    poses, rates, taus = (np.empty((length, batch, 6)) for _ in range(3))
    every = max(1, length // 100)
    for n in range(length):
        # A piece starts at the state of its first command (as _platform_chain's run); the
        # step into this node (the previous piece's last, which read this piece's reference
        # at its end) is thrown away.
        for slots, pose, rate in starts.get(n, ()):
            q[slots], qd[slots] = pose, rate
        poses[n], rates[n] = q, qd
        if lib is not None and n + 1 < length:
            try:   # the servo's forces and one RK4 step of the whole batch in one C call
                _batch.servo_step(lib, platform, reference_lengths[2 * n:2 * n + 3],
                                  reference_speeds[2 * n:2 * n + 3], gains, options.legs,
                                  options.friction, h, 0, q, qd, taus[n])
            except _batch.Refused:   # an exactly singular matrix: numpy's step from here
                q[:], qd[:] = poses[n], rates[n]
                lib = None
            else:
                if report is not None and n % every == 0:
                    report(n / length)
                continue
        taus[n] = servo(n * h, q, qd)
        if n + 1 < length:
            q, qd = forward_step(platform, servo, n * h, q, qd, h, legs=options.legs,
                                 friction=options.friction, initial_forces=taus[n])
        if report is not None and n % every == 0:
            report(n / length)

    relative = {k: np.full((c.end + _PAST, width, 6), np.nan) for k, c in commands.items()}
    forces = {k: np.full((c.end + _PAST, width, 3), np.nan) for k, c in commands.items()}
    platform_limits: dict[int, list[set]] = {}
    for piece, slots, offset, _ in place:
        c = commands[piece.k]
        nodes = slice(offset, offset + piece.nodes)
        q, qd, tau = poses[nodes, slots], rates[nodes, slots], taus[nodes, slots]
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            raise ValueError("omct: the platform's simulation diverged (servo too stiff "
                             "for dt?)")
        qdd = _derivative(qd, h)          # as in _platform_chain, on the common grid
        qddd = _derivative(qdd, h)
        own = c.step * np.arange(piece.lo - piece.begin, piece.hi - piece.begin)
        # The limits over the piece's own samples (the actuator forces at the nodes there)
        sampled = slice(int(own[0] / h), int(np.ceil(own[-1] / h - 1e-9)) + 1)
        rows, forces_k, acted = _cues_and_limits(
            platform, parameters, _hermite(q, qd, h, own), _hermite(qd, qdd, h, own),
            _hermite(qdd, qddd, h, own), tau[sampled])
        relative[piece.k][piece.lo:piece.hi] = rows
        forces[piece.k][piece.lo:piece.hi] = forces_k
        for i, names in enumerate(acted):
            platform_limits.setdefault(piece.k, [set() for _ in tests])[i].update(names)
    for k, acted in platform_limits.items():
        for i, names in enumerate(acted):
            commands[k].limits[i] += [name for name in ("force", "stroke") if name in names]
    if report is not None:
        report(1.0)
    return {k: _points(c, tests, relative[k], forces[k]) for k, c in commands.items()}


@dataclass(frozen=True)
class OmctResult:
    """An OMCT: per test (rows, :data:`TESTS` order) and frequency (columns).

    Attributes
    ----------
    frequencies : (12,)
        [rad/s].
    chain : str
    tests : tuple of OmctTest
    amplitude, gain, phase_deg, distortion : (10, 12)
        Input amplitude (rad or m/s²); gain (output over input, SI); phase [deg] in
        (-180, 180]; distortion [1].
    limits : tuple of tuples of tuples of str
        What acted per point (``"safety"``, ``"tilt_angle"``, ``"tilt_rate"``, ``"force"``,
        ``"stroke"``; for the MPC ``"fallback"``, a sample fell back to the classical
        washout, and ``"mpc_bound"``, one of its leg or tilt constraints was reached).
    algorithm : str
        The cueing algorithm driven (:data:`ALGORITHMS`).
    """

    frequencies: np.ndarray
    chain: str
    tests: tuple[OmctTest, ...]
    amplitude: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    distortion: np.ndarray
    limits: tuple = field(repr=False)
    algorithm: str = "classical"

    @property
    def limited(self) -> np.ndarray:
        """(10, 12) bool: whether any limit acted."""
        return np.array([[bool(p) for p in row] for row in self.limits])

    def to_dict(self) -> dict:
        """The JSON object of ``hexamodel omct --json`` (plain Python types)."""
        def floats(row):
            return [float(v) if np.isfinite(v) else None for v in row]

        return {
            "frequencies": [float(w) for w in self.frequencies],
            "chain": self.chain,
            "algorithm": self.algorithm,
            "tests": [{
                "test": test.number, "input": test.input, "output": test.output,
                "input_unit": test.input_unit, "output_unit": test.output_unit,
                "amplitude": floats(self.amplitude[i]), "gain": floats(self.gain[i]),
                "phase_deg": floats(self.phase_deg[i]),
                "distortion": floats(self.distortion[i]),
                "limited": [bool(v) for v in self.limited[i]],
                "limits": [list(v) for v in self.limits[i]],
            } for i, test in enumerate(self.tests)],
        }


#: ``mapper(function, items, done)``: ``[function(item) for item in items]`` in order,
#: anywhere (e.g. one task per item on a Dask cluster:
#: :func:`hexamodel.analysis.cluster.client_mapper`), ``done()`` as each finishes.
Mapper = Callable[[Callable, Sequence, Callable[[], None] | None], list]


def serial_mapper(function: Callable, items: Sequence,
                  done: Callable[[], None] | None = None) -> list:
    """The :data:`Mapper` of this process: the items one after the other."""
    results = []
    for item in items:
        results.append(function(item))
        if done is not None:
            done()
    return results


def _pack_job(job: tuple) -> dict:
    """:func:`_run_lanes` of one job tuple (what a mapper's worker runs)."""
    return _run_lanes(*job, None)


def _frequency_job(job: tuple) -> list:
    """:func:`_run_frequency` of one job tuple."""
    return _run_frequency(*job)


def _run_packs(platform, parameters, options, packs, tests, amplitudes, progress, mapper):
    """:func:`_run_lanes` of each pack of lanes: in this process without a ``mapper``,
    reporting as the batches advance; else through ``mapper``, reporting as packs finish.
    Returns the packs' points."""
    weights = np.array([max(_lane_length(lane) for lane in pack) for pack in packs],
                       dtype=float)
    weights /= weights.sum()
    if mapper is None:
        points = []
        for i, pack in enumerate(packs):
            before = float(weights[:i].sum())
            report = None if progress is None else (
                lambda fraction, before=before, share=weights[i]:
                progress(before + share * fraction))
            points.append(_run_lanes(platform, parameters, options, pack, tests, amplitudes,
                                     report))
        if progress is not None:
            progress(1.0)
        return points
    finished = []

    def done():
        finished.append(1)
        if progress is not None:   # packs finish in any order: the share of the work done
            progress(float(np.sort(weights)[:len(finished)].sum()))

    jobs = [(platform, parameters, options, pack, tests, amplitudes) for pack in packs]
    return mapper(_pack_job, jobs, done)


def run_omct(platform: Platform, parameters: WashoutParameters | None = None,
             amplitudes: np.ndarray | None = None, options: OmctOptions | None = None, *,
             workers: int = 2, progress: Callable[[float], None] | None = None,
             tests: tuple[int, ...] | None = None,
             frequencies: tuple[int, ...] | None = None,
             mapper: Mapper | None = None) -> OmctResult:
    """Run an OMCT: every test at every frequency.

    Parameters
    ----------
    platform : Platform
    parameters : WashoutParameters, optional
    amplitudes : array_like, shape (10, 12), optional
        Input amplitudes [rad or m/s²] per test (:data:`TESTS` order) and frequency; default
        :func:`read_amplitudes` of the shipped table.
    options : OmctOptions, optional
    workers : int
        Batches the ``platform`` chain's runs are shared among (one per worker of the
        ``mapper``; at most one per lane, four for all twelve frequencies); 1: one batch.
    progress : callable, optional
        Called with the fraction done (0 to 1) as frequencies finish (``platform`` chain in
        one batch in this process: as it advances, about every 1 % of its steps; in several:
        as each finishes); an exception it raises stops the run and propagates.
    tests : tuple of int, optional
        Test numbers to run (default all); rows of the others are NaN.
    frequencies : tuple of int, optional
        Indices k of :data:`FREQUENCIES` to run (default all); columns of the others are NaN.
    mapper : callable, optional
        Where the batches (``commanded`` chain: the frequencies) run: a :data:`Mapper`, e.g.
        :func:`hexamodel.analysis.cluster.client_mapper` of a Dask client (what
        ``hexamodel omct`` does); default this process, one after the other.

    Returns
    -------
    OmctResult
    """
    parameters = WashoutParameters() if parameters is None else parameters
    options = OmctOptions() if options is None else options
    amplitudes = read_amplitudes() if amplitudes is None else np.asarray(amplitudes, float)
    if amplitudes.shape != (len(TESTS), len(FREQUENCIES)):
        raise ValueError(f"amplitudes must have shape (10, 12), got {amplitudes.shape}")
    if not np.all(np.isfinite(amplitudes) & (amplitudes > 0)):
        raise ValueError("amplitudes must be positive and finite")
    workers = int(workers)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    chosen = tuple(t for t in TESTS if tests is None or t.number in tests)
    if not chosen:
        raise ValueError(f"tests: no such test among {tests}")
    rows = [TESTS.index(t) for t in chosen]
    # Longest runs first, so that the pool's workers finish together.
    chosen_k = range(len(FREQUENCIES)) if frequencies is None else sorted(set(frequencies))
    if not chosen_k or not all(0 <= k < len(FREQUENCIES) for k in chosen_k):
        raise ValueError(f"frequencies must be indices 0 to 11, got {frequencies}")
    order = sorted(chosen_k, key=lambda k: -options.timing(FREQUENCIES[k])[3])
    weight = {k: options.timing(FREQUENCIES[k])[3] for k in order}
    total = float(sum(weight.values()))
    shape = (len(TESTS), len(FREQUENCIES))
    gain, phase, distortion = (np.full(shape, np.nan) for _ in range(3))
    limits = [[() for _ in FREQUENCIES] for _ in TESTS]

    def store(k, points):
        for row, point in zip(rows, points, strict=True):
            gain[row, k], phase[row, k] = point.gain, point.phase_deg
            distortion[row, k], limits[row][k] = point.distortion, point.limits

    if progress is not None:
        progress(0.0)
    if options.chain == "platform":
        # One batch per worker (_run_lanes): the frequencies shared out among the workers,
        # their runs in pieces, the pieces in lanes.
        packs = _packs(options, order, workers)
        job_amplitudes = {k: tuple(float(amplitudes[r, k]) for r in rows) for k in order}
        for points in _run_packs(platform, parameters, options, packs, chosen,
                                 job_amplitudes, progress, mapper):
            for k, p in points.items():
                store(k, p)
        return OmctResult(np.array(FREQUENCIES), options.chain, TESTS, amplitudes.copy(),
                          gain, phase, distortion, tuple(tuple(row) for row in limits),
                          options.algorithm)
    jobs = [(platform, parameters, options, k, chosen,
             tuple(float(amplitudes[r, k]) for r in rows)) for k in order]
    finished = []

    def done():   # frequencies finish in any order: the share of the work done, at least
        finished.append(1)
        if progress is not None:   # may raise to cancel (the GUI's Worker)
            progress(float(sum(sorted(weight.values())[:len(finished)])) / total)

    for k, points in zip(order, (mapper or serial_mapper)(_frequency_job, jobs, done),
                         strict=True):
        store(k, points)
    return OmctResult(np.array(FREQUENCIES), options.chain, TESTS, amplitudes.copy(), gain,
                      phase, distortion, tuple(tuple(row) for row in limits), options.algorithm)


# --- data files --------------------------------------------------------------------------

def _data(name: str):
    return resources.files("hexamodel.cueing").joinpath("data", name)


def _rows(path) -> tuple[str, list[dict[str, str]]]:
    if path is None:
        raise ValueError("no file")
    try:
        text = path.read_text(encoding="utf-8") if hasattr(path, "read_text") else open(
            path, encoding="utf-8").read()
    except OSError as error:
        raise OSError(f"{path}: {error.strerror or error}") from None
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    return str(path), list(csv.DictReader(lines))


def _index(name: str, row: dict[str, str], number: int) -> tuple[int, int]:
    try:
        test, k = int(row["test"]), int(row["k"])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{name}: row {number}: 'test' and 'k' must be integers") from None
    if not 1 <= test <= len(TESTS) or not 0 <= k < len(FREQUENCIES):
        raise ValueError(f"{name}: row {number}: no test {test} at frequency index {k}")
    return test - 1, k


def _number(name: str, row: dict[str, str], column: str, number: int) -> float:
    try:
        return _validate.finite(column, float(row[column]))
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{name}: row {number}: column {column!r} must be a number, got "
                         f"{row.get(column)!r}") from None


def read_amplitudes(path: str | PathLike | None = None) -> np.ndarray:
    """Input amplitudes (10, 12) from a CSV ``test, k, omega_rad_s, amplitude[, unit]``
    (``#`` lines are comments; every test and frequency once; rad or m/s²). Default: the
    shipped table (``hexamodel/cueing/data/omct_amplitudes.csv``, see its header)."""
    name, rows = _rows(_data("omct_amplitudes.csv") if path is None else path)
    table = np.full((len(TESTS), len(FREQUENCIES)), np.nan)
    for number, row in enumerate(rows, start=1):
        i, k = _index(name, row, number)
        value = _number(name, row, "amplitude", number)
        if value <= 0:
            raise ValueError(f"{name}: row {number}: amplitude must be positive, got {value}")
        table[i, k] = value
    missing = np.argwhere(np.isnan(table))
    if missing.size:
        i, k = missing[0]
        raise ValueError(f"{name}: no amplitude for test {i + 1} at frequency index {k}")
    return table


@dataclass(frozen=True)
class OmctRegions:
    """Fidelity regions per test and frequency (NaN where none is given).

    Attributes
    ----------
    gain_min, gain_max, phase_min_deg, phase_max_deg : (10, 12)
    source : str
        Where the numbers come from (the file's ``# source:`` line).
    """

    gain_min: np.ndarray
    gain_max: np.ndarray
    phase_min_deg: np.ndarray
    phase_max_deg: np.ndarray
    source: str = ""

    def defined(self) -> bool:
        return bool(np.any(np.isfinite(self.gain_min) | np.isfinite(self.gain_max)
                           | np.isfinite(self.phase_min_deg) | np.isfinite(self.phase_max_deg)))


def read_regions(path: str | PathLike | None = None) -> OmctRegions:
    """Fidelity regions from a CSV ``test, k, gain_min, gain_max, phase_min_deg,
    phase_max_deg`` (empty cells: no bound). Default: the shipped file, which holds none
    (no published numbers could be obtained; see its header)."""
    name, rows = _rows(_data("omct_regions.csv") if path is None else path)
    source_path = _data("omct_regions.csv") if path is None else path
    text = (source_path.read_text(encoding="utf-8") if hasattr(source_path, "read_text")
            else open(source_path, encoding="utf-8").read())
    source = " ".join(line.split(":", 1)[1].strip() for line in text.splitlines()
                      if line.lower().startswith("# source:"))
    columns = ("gain_min", "gain_max", "phase_min_deg", "phase_max_deg")
    tables = {c: np.full((len(TESTS), len(FREQUENCIES)), np.nan) for c in columns}
    for number, row in enumerate(rows, start=1):
        i, k = _index(name, row, number)
        for column in columns:
            if (row.get(column) or "").strip():
                tables[column][i, k] = _number(name, row, column, number)
    return OmctRegions(*(tables[c] for c in columns), source=source)


#: Largest amplitudes :func:`derive_amplitudes` considers: 10° for angles, 2 m/s² for forces.
AMPLITUDE_CAPS = {"rad": float(np.radians(10.0)), "m/s2": 2.0}


def _largest_safe(platform, parameters, options, k, test, cap, iterations):
    """Largest amplitude <= cap at which the safety layer does not act (log bisection)."""
    omega = FREQUENCIES[k]
    step, fade, _, end = options.timing(omega)

    def safe(amplitude):
        motion = omct_input(test, omega, amplitude, step, end, fade, platform.gravity)
        cueing = MotionCueing(platform, parameters, dt=step)
        return not cueing.run(motion.specific_force, motion.angular_rate).limited.any()

    if safe(cap):
        return cap
    low, high = cap * 1e-4, cap
    for _ in range(iterations):
        middle = np.sqrt(low * high)
        low, high = (middle, high) if safe(middle) else (low, middle)
    return low


def _largest_safe_job(job: tuple) -> float:
    return _largest_safe(*job)


def derive_amplitudes(platform: Platform, parameters: WashoutParameters | None = None,
                      fraction: float = 0.5, *, iterations: int = 10,
                      progress: Callable[[float], None] | None = None,
                      mapper: Mapper | None = None) -> np.ndarray:
    """Amplitudes (10, 12) by this project's rule (the ICAO table being unavailable).

    For each test and frequency: the largest amplitude, up to :data:`AMPLITUDE_CAPS`, at
    which the safety layer does not act on the ``commanded`` chain of ``platform`` with
    ``parameters`` (log bisection, ``iterations`` halvings of the ratio), times
    ``fraction``, rounded down to two significant digits. The 120 searches run through
    ``mapper`` (:func:`run_omct`; default this process).
    """
    parameters = WashoutParameters() if parameters is None else parameters
    fraction = _validate.positive("fraction", fraction)
    options = OmctOptions(chain="commanded")
    jobs = [(platform, parameters, options, k, test, AMPLITUDE_CAPS[test.input_unit],
             int(iterations)) for test in TESTS for k in range(len(FREQUENCIES))]
    finished = []

    def done():
        finished.append(1)
        if progress is not None:
            progress(len(finished) / len(jobs))

    largest = np.array((mapper or serial_mapper)(_largest_safe_job, jobs, done))
    value = fraction * largest.reshape(len(TESTS), len(FREQUENCIES))
    scale = 10.0 ** (np.floor(np.log10(value)) - 1)
    return np.floor(value / scale * (1 + 1e-9)) * scale


#: The header of an amplitude file written by :func:`write_amplitudes` (before its notes).
AMPLITUDE_RULE = """\
# OMCT input amplitudes per test and frequency index k (omega = 10**(0.2 k - 1) rad/s):
# rad for the angle inputs (tests 1-3, 7, 8), m/s^2 for the specific-force inputs (4-6, 9, 10).
#
# source: NOT the ICAO table. ICAO Doc 9625 ed. 4 Attachment F (and Hosman & Advani,
# Aeronautical Journal 2016) give the standard's amplitudes; this project could not obtain
# them (docs/omct.md, "Where the data came from"). These numbers follow hexamodel's own rule,
# computed by hexamodel.cueing.omct.derive_amplitudes:
#   largest amplitude, at most 10 deg (angles) or 2 m/s^2 (forces), at which the safety layer
#   does not act in the commanded chain (log bisection, 8 halvings of the ratio), times 0.5,
#   rounded down to two significant digits.
# The tilt coordination's own limits (angle, rate) are not part of the rule: where they act,
# the OMCT reports the point as limited and its distortion.
"""


def write_amplitudes(path: str | PathLike, table: np.ndarray, note: str = "") -> None:
    """Write an amplitude table (10, 12) as :func:`read_amplitudes` reads it, with
    :data:`AMPLITUDE_RULE` and ``note`` (comment lines) as its header."""
    table = np.asarray(table, dtype=float)
    if table.shape != (len(TESTS), len(FREQUENCIES)):
        raise ValueError(f"table must have shape (10, 12), got {table.shape}")
    lines = [AMPLITUDE_RULE.rstrip("\n")]
    lines += [f"# {line}" for line in note.splitlines()]
    lines.append("test,k,omega_rad_s,amplitude,unit")
    for i, test in enumerate(TESTS):
        for k, omega in enumerate(FREQUENCIES):
            lines.append(f"{test.number},{k},{omega:.4f},{table[i, k]:.6g},{test.input_unit}")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")
