"""The OMCT's definition: its frequencies, the ten tests, how the runs are made
(:class:`OmctOptions`) and the aircraft's motion that drives one run (:func:`omct_input`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel import _validate

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters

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
