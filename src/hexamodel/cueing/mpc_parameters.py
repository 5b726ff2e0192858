"""The parameters of model-predictive motion cueing (:class:`MpcParameters`), validated.

Numbers only: no CasADi, no solver. :mod:`hexamodel.cueing.mpc` (the controller) and the
tuning (:mod:`hexamodel.analysis.tuning`, which names them ``mpc.<field>``) read them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from hexamodel import _validate
from hexamodel.cueing.mpc_qp import QP_SOLVERS
from hexamodel.cueing.mpc_reference import PREDICTIONS

#: QP solvers :class:`MpcParameters` accepts (:mod:`hexamodel.cueing.mpc_qp`).
SOLVERS = QP_SOLVERS
#: What the cost tracks.
TRACKINGS = ("physical", "perceived")
_AXES3 = ("weight_force", "weight_rate", "weight_position", "weight_velocity",
          "weight_attitude", "weight_angular_velocity", "weight_acceleration",
          "weight_angular_acceleration", "scale_force", "scale_rate")
_NON_NEGATIVE3 = _AXES3 + ("onset_time_force", "extrapolation_time_force",
                           "extrapolation_time_rate")
_POSITIVE3 = ("max_acceleration", "max_angular_acceleration", "prediction_time_force",
              "prediction_time_rate")


def _three(name: str, value: Any, check: Callable[[str, Any], float]) -> tuple[float, ...]:
    """Three numbers from a number or a sequence of three, each checked."""
    values = [value] * 3 if np.ndim(value) == 0 else list(value)
    if len(values) != 3:
        raise ValueError(f"mpc.{name} must be a number or three numbers, got {value!r}")
    return tuple(check(f"mpc.{name}", v) for v in values)


def _choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ValueError(f"mpc.{name} must be one of {choices}, got {value!r}")
    return value


@dataclass(frozen=True)
class MpcParameters:
    """Horizon, reference, weights, limits, solver and watchdog of
    :class:`~hexamodel.cueing.mpc.MpcCueing`.

    Weights are per axis (a number applies to all three), on quantities integrated over the
    horizon, so they do not depend on its sampling. Every field is a number, a tuple of
    three numbers, a string or a flag, so a search can vary them by name
    (``mpc.weight_force``).

    Parameters
    ----------
    horizon : int
        Intervals ``N`` of the horizon, >= 2.
    step : float
        Length of the intervals [s], > 0, rounded to whole samples (at least one); the first
        interval runs from now to the next point of that grid.
    prediction : {"hold", "decay", "extrapolate", "preview"}
        How the reference is predicted over the horizon: held at today's value, decaying
        toward rest (what a piloted flight allows), carried on by its current rate of change
        and then decaying (causal, like ``"decay"``), or the flight's known future (``run``
        has it; ``step`` takes ``preview=``); see :mod:`hexamodel.cueing.mpc_reference`.
    prediction_time_force, prediction_time_rate : float or 3 floats
        ``"decay"``'s (and ``"extrapolate"``'s) time constants for the specific force
        (x, y, z) and the angular rate (p, q, r) [s], > 0: how long a deviation from rest is
        expected to last (the defaults expect a vertical force to pass within half a second,
        the angular rates to last some 6 s, the surge force 16 s and the sway force 54 s: a
        heave onset is cued, not held against the stroke, and a sustained surge or sway
        force is held by tilt).
    extrapolation_time_force, extrapolation_time_rate : float or 3 floats
        ``"extrapolate"``'s ``T_e`` for the specific force (x, y, z) and the angular rate
        (p, q, r) [s], >= 0: how long the current rate of change of a deviation is expected
        to go on (it fades as ``exp(-tau / T_e)``; 0: the axis is not extrapolated, as
        ``"decay"``). Unused by the other predictions. The defaults were searched on the
        training flights of ``docs/mpc.md`` (most of them matter little there; the surge
        force's 3 s costs pitch rate on a start with a transient, as the page says).
    extrapolation_filter_time : float
        ``"extrapolate"``: the time constant ``T_d`` [s], > 0, of the first-order filtered
        derivative that estimates the rate of change from past samples
        (:class:`~hexamodel.cueing.mpc_reference.RateFilter`): longer is smoother and later.
    onset_time_force : float or 3 floats
        Time constants [s], >= 0, of a first-order high-pass on the reference's specific
        force (x, y, z) beyond gravity, before it is predicted; 0 (the default) leaves an axis
        as flown (:class:`~hexamodel.cueing.mpc_reference.OnsetFilter`). For a vertical
        force that lasts: chased as flown, it ends at the stroke's end with a braking cue
        of the other sign; high-passed, that cue is smaller, but a short pulse's high-pass
        overshoots after it, a false cue in the reference itself.
    tracking : {"physical", "perceived"}
        Track the cue itself, or the cue as the otoliths and canals perceive it.
    physical_share : float
        ``"perceived"``: the share, in [0, 1], of the cost that tracks the physical cue (the
        rest tracks the perceived one). Some is needed: the otoliths are a low-pass, and a
        cost on the perceived cue alone lets the plan chatter between its intervals.
    scale_force, scale_rate : float or 3 floats
        The reference: the aircraft's specific force beyond gravity and its body rates times
        these [1], >= 0.
    weight_force, weight_rate : float or 3 floats
        Error of the (perceived) specific force x, y, z [1/(m/s²)² s] and angular rate
        p, q, r [1/(rad/s)² s], aircraft body axes.
    weight_position, weight_velocity : float or 3 floats
        Position away from neutral [1/m² s] and linear velocity [1/(m/s)² s].
    weight_attitude, weight_angular_velocity : float or 3 floats
        Roll, pitch, yaw away from neutral [1/rad² s]; their rates [1/(rad/s)² s].
    weight_acceleration, weight_angular_acceleration : float or 3 floats
        The control [1/(m/s²)² s], [1/(rad/s²)² s].
    weight_jerk : float
        Change of the acceleration from the previous sample's and from each interval's to
        the next [1/(m/s² or rad/s²)²]: executed, a grid point is a sample like any other.
    weight_terminal : float
        Terminal pose cost, times ``weight_position`` and ``weight_attitude`` [s].
    max_acceleration, max_angular_acceleration : float or 3 floats
        Bounds of the commanded acceleration [m/s²] and Euler-angle acceleration [rad/s²],
        > 0; the braking law's deceleration stays within them.
    braking_time : float
        ``T_b`` of the terminal condition [s], at least one interval: the platform must be
        able to stop from the horizon's end along ``q + v T_b / 2``.
    tilt_limit : float, optional
        Largest combined tilt ``acos(cos roll cos pitch)`` [rad], in (0, pi/2); default
        ``washout.tilt_limit``.
    weight_tilt_rate : float
        Weight [1/(rad/s)² s], >= 0, of the soft tilt-rate limit
        (:mod:`hexamodel.cueing.mpc_tilt_rate`): at each stage the cue's roll and pitch rates
        may lie anywhere between zero and the aircraft's rate, and up to ``tilt_rate_limit``
        beyond that span; an excess ``s`` costs ``weight_tilt_rate * s^2 / 2`` per unit time
        (a slack of the QP: exact, never infeasible). The classical washout's tilt-rate limit
        as a soft one: tilting faster than the pilot's rotation threshold is felt as a
        rotation. The default is the smallest power of ten that keeps steps of 1 and 2 m/s²
        of surge and of sway within 1.25 times the limit (a requirement of the design, as
        ``docs/mpc.md`` says); 0: none (and no slacks in the QP).
    tilt_rate_limit : float, optional
        That limit [rad/s], > 0; default ``washout.tilt_rate_limit``.
    weight_tilt_coordination : float
        Weight [1/rad² s], >= 0, of the tilt coordination
        (:mod:`hexamodel.cueing.mpc_tilt_coordination`): the cab's roll and pitch over the
        horizon are pulled toward the tilt whose gravity gives the reference's surge and sway
        force after a low-pass, a deviation ``d`` costing ``weight_tilt_coordination * d^2 / 2``
        per unit time. Without it the tracker hands a held force between the stroke and the
        tilt, and the tilt swings beyond the force's and back, felt as rotation; 0: none.
    tilt_coordination_time : float, optional
        The low-pass's time constant [s], > 0: how long a force must last to be given by the
        tilt rather than the stroke; default the mean delay of the washout's tilt low-pass,
        ``2 washout.tilt_damping / washout.tilt_break`` (0.67 s for its defaults).
    backoff : float
        Extra distance [m], >= 0, kept from the stroke ends beyond ``washout.stroke_margin``,
        so that the linearisation's error never reaches the safety layer's margin.
    speed_backoff : float
        Fraction of ``actuator.max_velocity`` kept in reserve, in [0, 1).
    solver : {"daqp", "proxqp", "piqp"}
        The QP solver (:mod:`hexamodel.cueing.mpc_qp`).
    checked_middles : int
        The intervals, from the first, in [0, ``horizon``], whose middles are constrained too
        (the legs' lengths and speeds and the tilt; the nodes always are): where the plan is
        executed. Each adds 13 rows to the QP; further out the plan is planned again before
        it is executed.
    max_iterations : int
        The QP solver's iteration cap, >= 1 (a capped solve fails: its sample falls back).
    sqp_iterations : int
        Most QPs per sample, >= 1: after each, the plan's constraints are evaluated, and
        another Gauss-Newton step is taken from it while they are violated by more than
        the margins kept for that (``backoff`` for a leg's length, ``speed_backoff`` of the
        speed, a milliradian of tilt; most samples need one: real-time iteration).
    trust_region : float
        How far one QP may move each acceleration from the plan it was linearised about, as
        a fraction of ``max_acceleration`` and ``max_angular_acceleration``, > 0: the
        linearisation of the legs holds only near that plan.
    tolerance : float
        The QP solver's tolerance, > 0.
    budget : float, optional
        Wall time [s], >= 0, the linearisation and QP of one sample may take, or ``None`` for
        no limit (deterministic, for tests and offline studies); a slower sample follows the
        previous plan (see ``fallback_hold``).
    fallback_hold : float
        How long [s], >= 0, a failed or late sample keeps following the previous plan before
        the command blends into the classical washout's.
    fallback_blend : float
        Duration [s], >= 0, of that blend (0: switch at once).
    compiled : bool
        Generate C code for the stage linearisations (CasADi's code generator) and compile it
        with ``gcc -O2`` into a shared library cached on disk by a hash of the code (see
        :class:`MpcCueing`'s ``cache_dir``): seconds the first time for a platform and these
        parameters, then instant, and several times faster than CasADi's virtual machine
        (the default, for tests).
    """

    horizon: int = 12
    step: float = 0.15
    prediction: str = "decay"
    prediction_time_force: float | tuple[float, float, float] = (16.2, 54.0, 0.5)
    prediction_time_rate: float | tuple[float, float, float] = 6.0
    extrapolation_time_force: float | tuple[float, float, float] = (3.0, 1.0, 0.3)
    extrapolation_time_rate: float | tuple[float, float, float] = (0.3, 3.0, 0.3)
    extrapolation_filter_time: float = 0.1
    onset_time_force: float | tuple[float, float, float] = (0.0, 0.0, 0.0)
    tracking: str = "perceived"
    physical_share: float = 0.8
    scale_force: float | tuple[float, float, float] = 1.0
    scale_rate: float | tuple[float, float, float] = 1.0
    weight_force: float | tuple[float, float, float] = (27.0, 24.3, 1.0)
    weight_rate: float | tuple[float, float, float] = (180.0, 20.0, 1800.0)
    weight_position: float | tuple[float, float, float] = 0.6
    weight_velocity: float | tuple[float, float, float] = 0.45
    weight_attitude: float | tuple[float, float, float] = (0.0, 0.0, 0.6)
    weight_angular_velocity: float | tuple[float, float, float] = 0.15
    weight_acceleration: float | tuple[float, float, float] = 1e-3
    weight_angular_acceleration: float | tuple[float, float, float] = 1e-3
    weight_jerk: float = 0.15
    weight_terminal: float = 1.0
    max_acceleration: float | tuple[float, float, float] = 10.0
    max_angular_acceleration: float | tuple[float, float, float] = 30.0
    braking_time: float = 0.8
    tilt_limit: float | None = None
    weight_tilt_rate: float = 1e5
    tilt_rate_limit: float | None = None
    weight_tilt_coordination: float = 0.0
    tilt_coordination_time: float | None = None
    backoff: float = 3e-3
    speed_backoff: float = 0.01
    solver: str = "daqp"
    checked_middles: int = 3
    max_iterations: int = 200
    sqp_iterations: int = 4
    trust_region: float = 0.2
    tolerance: float = 1e-8
    budget: float | None = 0.009
    fallback_hold: float = 0.2
    fallback_blend: float = 0.2
    compiled: bool = False

    def __post_init__(self) -> None:
        for name in ("horizon", "max_iterations", "sqp_iterations", "checked_middles"):
            value = getattr(self, name)
            least = {"horizon": 2, "checked_middles": 0}.get(name, 1)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) \
                    or value < least:
                raise ValueError(f"mpc.{name} must be an integer >= {least}, got {value!r}")
            object.__setattr__(self, name, int(value))
        if self.checked_middles > self.horizon:
            raise ValueError(f"mpc.checked_middles must be at most mpc.horizon = "
                             f"{self.horizon}, got {self.checked_middles}")
        for name in ("trust_region", "step", "braking_time", "tolerance",
                     "extrapolation_filter_time"):
            object.__setattr__(self, name, _validate.positive(f"mpc.{name}",
                                                              getattr(self, name)))
        for name in _NON_NEGATIVE3:
            object.__setattr__(self, name, _three(name, getattr(self, name),
                                                  _validate.non_negative))
        for name in _POSITIVE3:
            object.__setattr__(self, name, _three(name, getattr(self, name),
                                                  _validate.positive))
        for name in ("weight_jerk", "weight_terminal", "backoff", "fallback_hold",
                     "fallback_blend", "weight_tilt_rate", "weight_tilt_coordination"):
            object.__setattr__(self, name,
                               _validate.non_negative(f"mpc.{name}", getattr(self, name)))
        _choice("prediction", self.prediction, PREDICTIONS)
        _choice("tracking", self.tracking, TRACKINGS)
        _choice("solver", self.solver, SOLVERS)
        if self.tilt_limit is not None:
            limit = _validate.positive("mpc.tilt_limit", self.tilt_limit)
            if limit >= math.pi / 2:
                raise ValueError(f"mpc.tilt_limit must be below pi/2 rad, got {limit}")
            object.__setattr__(self, "tilt_limit", limit)
        if self.tilt_rate_limit is not None:
            object.__setattr__(self, "tilt_rate_limit",
                               _validate.positive("mpc.tilt_rate_limit", self.tilt_rate_limit))
        if self.tilt_coordination_time is not None:
            object.__setattr__(self, "tilt_coordination_time", _validate.positive(
                "mpc.tilt_coordination_time", self.tilt_coordination_time))
        share = _validate.non_negative("mpc.physical_share", self.physical_share)
        if share > 1.0:
            raise ValueError(f"mpc.physical_share must be at most 1, got {share}")
        object.__setattr__(self, "physical_share", share)
        backoff = _validate.non_negative("mpc.speed_backoff", self.speed_backoff)
        if backoff >= 1.0:
            raise ValueError(f"mpc.speed_backoff must be below 1, got {backoff}")
        object.__setattr__(self, "speed_backoff", backoff)
        if self.budget is not None:
            object.__setattr__(self, "budget", _validate.non_negative("mpc.budget",
                                                                      self.budget))
        if not isinstance(self.compiled, bool):
            raise ValueError(f"mpc.compiled must be True or False, got {self.compiled!r}")
