"""Tune a cueing algorithm over a set of flights: better perceived cues within the limits.

Two algorithms can be tuned (:data:`ALGORITHMS`): the classical washout
(:class:`hexamodel.cueing.pipeline.MotionCueing`, its :class:`WashoutParameters`) and the
model-predictive cueing (:class:`hexamodel.cueing.mpc.MpcCueing`, its ``MpcParameters``,
named ``mpc.<field>``, and the washout parameters it reads). A :class:`TuningProblem` names
the parameters that are free (:class:`TuningVariable`, each between bounds;
:func:`default_variables` without a file), the flights (:class:`Flight`: aircraft motion at
the pilot, from JSBSim or a CSV file, :func:`load_flights`) and the weights of the score.
:meth:`TuningProblem.evaluate` cues every flight with one parameter set, scores what the
pilot would perceive (:func:`hexamodel.cueing.perception.score_cues`) and flies the legs
along the command (:func:`hexamodel.analysis.simulation.simulate`).

**Windows.** A flight may begin with a run-in (:attr:`Flight.start`): samples that are cued
and perceived but neither scored nor counted against the limits, so the scored window starts
from the state the cueing, the legs and the perception have at that time in the flight, not
from rest (a window cut from a flight and cued from rest judges its own start-up transient).
:func:`load_flights` keeps :data:`RUN_IN` seconds before the window of a JSBSim flight.

**Objective** (minimised): ``sum_f w_f * sum_a w_a e_fa / sum_a w_a`` over the flights ``f``
and the six axes ``a`` (``f_x, f_y, f_z, p, q, r``), where ``e_fa`` is the perception
score's normalised error of that axis over the window, ``rms(c - a) / max(RMS(a),
threshold)``. With unit weights it is the sum over the flights of the score's ``total``.

**Constraints** (:data:`CONSTRAINTS`, each ``<= 0`` when held):

- ``limited``: the fraction of a flight's samples with limit activity (the safety layer
  scaled the command; for the MPC also: the sample fell back to the classical washout),
  minus what is allowed (by default the starting parameters' fraction on that flight: no more
  limit activity than the start), the worst flight;
- ``stroke``, ``speed``, ``force``: the largest usage over every leg, sample and flight
  (``|L - L_mid| / (stroke / 2)``, ``|v| / max_velocity``, ``|F| / max_force``) minus one.

:func:`optimise` searches with optuna's TPE sampler (seeded, constraint-aware), the
evaluations in batches on an evaluator (:class:`SerialEvaluator` here, or
:class:`DaskEvaluator` on a ``dask.distributed`` cluster). With a storage directory every
trial is recorded in ``DIR/study.db`` (SQLite) as it is asked and told, so an interrupted run
resumes where it stopped and ends where the uninterrupted one would.

optuna and Dask are imported only inside the functions that use them (``pip install
'hexamodel[tune]'``), :class:`~hexamodel.cueing.mpc.MpcCueing` (CasADi, ``pip install
'hexamodel[mpc]'``) only when an MPC set is cued; ``import hexamodel`` loads none of them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import json
import math
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel.analysis import cluster
from hexamodel.analysis.cluster import check_order, finite_bound, read_bounds
from hexamodel.analysis.cluster import evaluate as evaluate_set  # noqa: F401 (as before)
from hexamodel.analysis.simulation import simulate
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.perception import (
    AXES,
    Perceived,
    PerceptionParameters,
    perceive,
    score_cues,
)
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.model import files
from hexamodel.model.washout_parameters import WashoutParameters
from hexamodel.trajectories.trajectory import Trajectory

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters
    from hexamodel.cueing.pipeline import CueingResult
    from hexamodel.model.platform import Platform

#: ``progress(done, total, best)``: evaluations done and to do in this call, and the best
#: feasible objective known (the start's from the beginning; ``nan`` while none is).
Progress = Callable[[int, int, float], None]

#: The cueing algorithms that can be tuned.
ALGORITHMS = ("classical", "mpc")

#: Washout parameters that may be tuned (the pilot's station and the safety layer's stroke
#: margin are properties of the simulator, not of the cueing, and stay the start's).
TUNABLE = tuple(name for name in WashoutParameters.names()
                if not name.startswith("washout.pilot_") and name != "washout.stroke_margin")

#: Constraints, in the order reported; each <= 0 when held.
CONSTRAINTS = ("limited", "stroke", "speed", "force")

#: The leg limits whose usage is reported (1 = at the limit).
LIMITS = ("stroke", "speed", "force")

#: Seconds of a JSBSim flight cued before its window by default (:func:`load_flights`).
#: Measured on the AH-1S flight test (window 110-170 s, against a run-in from 0 s, where the
#: aircraft stands on the ground at rest): with 30 s every leg usage and the perception total
#: agree to 2e-4 (relative) even for the slowest filters of the default bounds, and to 3e-5
#: with the default washout; a window cued from rest overstated the speed usage 17 times.
RUN_IN = 30.0

#: The study's name in ``study.db`` and the file's name.
STUDY = "tune"
STUDY_FILE = "study.db"


def _log_scale(name: str) -> bool:
    """Frequencies (breaks, returns), the MPC's weights and its prediction time constants are
    searched on a log scale, the rest linearly."""
    return bool(re.match(r"washout\.(break_|return_|tilt_break$)|mpc\.(weight_|prediction_time_)",
                         name))


# -- the MPC's parameters by name ----------------------------------------------------------

#: ``MpcParameters`` fields that are not tuned: solver settings and the margins kept for the
#: solver's tolerance, not choices of the cueing.
MPC_FIXED = ("tolerance", "budget", "backoff", "speed_backoff")

_COMPONENT = re.compile(r"^mpc\.([a-z_0-9]+)(?:\[([0-2])\])?$")


def _mpc_class() -> type[MpcParameters]:
    from hexamodel.cueing.mpc import MpcParameters

    return MpcParameters


def mpc_tunable() -> tuple[str, ...]:
    """The MPC parameters that may be tuned: ``mpc.<field>`` for every ``MpcParameters``
    field that is a number (and not in :data:`MPC_FIXED`), and for the per-axis fields (three
    numbers) also each component ``mpc.<field>[0]`` ... ``[2]`` (``mpc.<field>`` sets the
    three alike)."""
    names = []
    defaults = _mpc_class()()
    for item in dataclasses.fields(defaults):
        value = getattr(defaults, item.name)
        if item.name in MPC_FIXED or isinstance(value, bool):
            continue
        if isinstance(value, float):
            names.append(f"mpc.{item.name}")
        elif isinstance(value, tuple) and len(value) == 3:
            names += [f"mpc.{item.name}"] + [f"mpc.{item.name}[{k}]" for k in range(3)]
    return tuple(names)


def mpc_values(mpc: MpcParameters, names: Sequence[str]) -> dict[str, float]:
    """The values of ``mpc``'s parameters ``names`` (of :func:`mpc_tunable`); a per-axis field
    named whole must have its three components alike (``ValueError`` otherwise)."""
    values = {}
    for name in names:
        field_name, component = _COMPONENT.match(name).groups()   # type: ignore[union-attr]
        value = getattr(mpc, field_name)
        if isinstance(value, tuple):
            if component is not None:
                value = value[int(component)]
            elif len(set(value)) != 1:
                raise ValueError(f"{name}: the start's three components differ ({value}); "
                                 f"tune them as {name}[0], [1] and [2]")
            else:
                value = value[0]
        values[name] = float(value)
    return values


def mpc_parameters(values: dict[str, float], base: MpcParameters) -> MpcParameters:
    """``base`` with the parameters ``values`` (``{"mpc.weight_rate": 10.0, ...}``, names of
    :func:`mpc_tunable`) changed; ``ValueError`` naming a bad one."""
    changes: dict[str, Any] = {}
    for name, value in values.items():
        match = _COMPONENT.match(name)
        if match is None:
            raise ValueError(f"{name!r} is not an MPC parameter (mpc.<field> or "
                             f"mpc.<field>[i])")
        field_name, component = match.groups()
        current = changes.get(field_name, getattr(base, field_name))
        if component is not None:
            parts = list(current)
            parts[int(component)] = float(value)
            changes[field_name] = tuple(parts)
        else:
            changes[field_name] = float(value)
    return dataclasses.replace(base, **changes)


def read_mpc_parameters(path: str | PathLike, base: MpcParameters | None = None
                        ) -> MpcParameters:
    """The ``[mpc]`` table of a TOML file (``mpc.toml`` of a tuning run) as ``MpcParameters``
    (``base``'s, default the defaults, where absent); ``ValueError`` naming the file and the
    bad or unknown key."""
    MpcParameters = _mpc_class()
    path = Path(path)
    try:
        document = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{path}: not valid TOML: {error}") from None
    table = document.get("mpc", {})
    known = {item.name for item in dataclasses.fields(MpcParameters)}
    unknown = sorted(set(table) - known) + sorted(set(document) - {"mpc"})
    if unknown or not isinstance(table, dict):
        raise ValueError(f"{path}: unknown key(s) {', '.join(unknown)}; give an [mpc] table "
                         f"of MpcParameters fields")
    values = {key: tuple(value) if isinstance(value, list) else value
              for key, value in table.items()}
    try:
        return dataclasses.replace(MpcParameters() if base is None else base, **values)
    except (ValueError, TypeError) as error:
        raise ValueError(f"{path}: {error}") from None


def mpc_toml(mpc: MpcParameters) -> str:
    """``mpc`` as an ``[mpc]`` TOML table (:func:`read_mpc_parameters` reads it back); a
    field that is ``None`` (no budget: deterministic) is left out, so it reads back as the
    default."""
    values = {f"mpc.{item.name}": getattr(mpc, item.name) for item in dataclasses.fields(mpc)
              if getattr(mpc, item.name) is not None}
    return ("# hexamodel MPC cueing parameters (hexamodel.cueing.mpc.MpcParameters)\n"
            + files.dumps(values))


def require(algorithm: str) -> None:
    """Refuse an unknown algorithm (``ValueError``) or one whose extra is missing
    (``ModuleNotFoundError`` naming it: the MPC needs CasADi, ``hexamodel[mpc]``)."""
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                         f"{algorithm!r}")
    if algorithm == "mpc" and importlib.util.find_spec("casadi") is None:
        raise ModuleNotFoundError("the MPC cueing needs CasADi, which is not installed: "
                                  "pip install 'hexamodel[mpc]'", name="casadi")


# -- free parameters -----------------------------------------------------------------------


@dataclass(frozen=True)
class TuningVariable:
    """One parameter the tuning may change, between bounds.

    Parameters
    ----------
    name : str
        A washout parameter of :data:`TUNABLE` (``"washout.gain_x"``; the ``washout.``
        prefix may be left out) or an MPC parameter of :func:`mpc_tunable`
        (``"mpc.weight_rate"``, ``"mpc.weight_attitude[2]"``; for ``algorithm="mpc"``).
    low, high : float
        Bounds, ``low < high``, in the parameter's unit; both must be valid values of the
        parameter (e.g. ``washout.tilt_damping >= 1``).

    Attributes
    ----------
    log : bool
        Searched on a log scale (the filters' break frequencies, the MPC's weights and
        prediction time constants).
    """

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        name = str(self.name)
        if not name.startswith(("washout.", "mpc.")):
            name = f"washout.{name}"
        if name.startswith("mpc."):
            known = mpc_tunable()
            if name not in known:
                raise ValueError(f"{self.name!r} is not an MPC parameter that can be tuned; "
                                 f"known: {', '.join(known)}")
        elif name not in TUNABLE:
            raise ValueError(f"{self.name!r} is not a washout parameter that can be tuned; "
                             f"known: {', '.join(TUNABLE)}")
        object.__setattr__(self, "name", name)
        for bound in ("low", "high"):
            value = finite_bound(name, bound, getattr(self, bound))
            object.__setattr__(self, bound, value)
            try:
                if name.startswith("mpc."):
                    mpc_parameters({name: value}, _mpc_class()())
                else:
                    WashoutParameters.from_parameters({name: value})
            except ValueError as error:
                raise ValueError(f"[{name!r}] {'min' if bound == 'low' else 'max'}: "
                                 f"{error}") from None
        check_order(name, self.low, self.high)

    @property
    def log(self) -> bool:
        return _log_scale(self.name) and self.low > 0

    @property
    def algorithm(self) -> str:
        """``"mpc"`` for an MPC parameter, ``"classical"`` for a washout parameter (which the
        MPC reads too: its reference's gains, tilt limit and fallback)."""
        return "mpc" if self.name.startswith("mpc.") else "classical"


def read_variables(path: str | PathLike) -> tuple[TuningVariable, ...]:
    """Free parameters from a TOML file: ``["washout.gain_x"]`` (or ``["mpc.weight_rate"]``)
    with ``min = ...`` and ``max = ...`` per parameter; ``ValueError`` naming the file and the
    table."""
    return read_bounds(path, TuningVariable, "parameters to tune")


#: The classical washout's default free parameters: name and bounds (widened to hold the
#: starting value).
DEFAULT_BOUNDS: dict[str, tuple[float, float]] = {
    **{f"washout.gain_{axis}": (0.1, 1.0) for axis in ("x", "y", "z", "roll", "pitch", "yaw")},
    **{f"washout.break_{axis}": (0.5, 6.0) for axis in ("x", "y", "z")},
    **{f"washout.break_{axis}": (0.1, 3.0) for axis in ("roll", "pitch", "yaw")},
    "washout.tilt_rate_limit": (math.radians(1.5), math.radians(6.0)),
}

#: The MPC's default free parameters: name and bounds (widened to hold the starting value),
#: the one table to extend: the MPC's own weights, prediction time constants and reference
#: scales, a decade or so either side of the defaults. The surge force's weight stays as it
#: is (scaling every weight alike changes nothing: the others are relative to it); the
#: attitude's roll and pitch weights stay 0 (the cab free to tilt).
MPC_BOUNDS: dict[str, tuple[float, float]] = {
    "mpc.weight_force[1]": (0.1, 10.0),
    "mpc.weight_force[2]": (0.1, 10.0),
    "mpc.weight_rate[0]": (20.0, 2000.0),
    "mpc.weight_rate[1]": (2.0, 200.0),
    "mpc.weight_rate[2]": (60.0, 6000.0),
    "mpc.weight_position": (0.06, 6.0),
    "mpc.weight_velocity": (0.015, 1.5),
    "mpc.weight_attitude[2]": (0.06, 6.0),
    "mpc.weight_angular_velocity": (0.015, 1.5),
    "mpc.weight_jerk": (0.01, 1.0),
    "mpc.prediction_time_force": (0.15, 20.0),
    "mpc.prediction_time_rate": (0.5, 30.0),
    "mpc.scale_force": (0.5, 1.0),
    "mpc.scale_rate": (0.5, 1.0),
}


def default_variables(start: WashoutParameters | None = None, algorithm: str = "classical",
                      mpc: MpcParameters | None = None) -> tuple[TuningVariable, ...]:
    """The default free parameters of ``algorithm``, each widened to hold the start's value.

    ``"classical"``: :data:`DEFAULT_BOUNDS`, the six gains in [0.1, 1], the translational
    breaks in [0.5, 6] rad/s, the rotational ones in [0.1, 3] rad/s and the tilt rate limit in
    [1.5, 6] °/s. ``"mpc"``: :data:`MPC_BOUNDS` about ``mpc`` (default ``MpcParameters()``);
    a per-axis field the table names whole whose start has unequal components is tuned by
    component instead (``mpc.weight_rate[0]`` ... ``[2]``, each with the field's bounds).
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                         f"{algorithm!r}")
    values = (WashoutParameters() if start is None else start).parameters()
    table = dict(DEFAULT_BOUNDS)
    if algorithm == "mpc":
        mpc = _mpc_class()() if mpc is None else mpc
        table = {}
        for name, bounds in MPC_BOUNDS.items():
            value = getattr(mpc, name[4:], None) if name.startswith("mpc.") else None
            if isinstance(value, tuple) and len(set(value)) > 1:
                table.update({f"{name}[{k}]": bounds for k in range(len(value))})
            else:
                table[name] = bounds
        values.update(mpc_values(mpc, [name for name in table if name.startswith("mpc.")]))
    return tuple(TuningVariable(name, min(low, values[name]), max(high, values[name]))
                 for name, (low, high) in table.items())


# -- flights -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Flight:
    """One flight of the set: the aircraft's motion at the pilot, its window and its weight.

    Parameters
    ----------
    name : str
    motion : AircraftMotion
        Evenly sampled, at least 2 samples: specific force [m/s²] and body rates [rad/s],
        aircraft body axes; the run-in, then the window.
    weight : float
        Its weight in the objective, >= 0.
    start : float, optional
        Time [s] of the window's first sample; the samples before it are the run-in, cued
        and perceived (so the window starts from the state the cueing, the legs and the
        perception have at that time in the flight) but neither scored nor counted against
        the limits. Default: the first sample (no run-in: cued from rest).
    """

    name: str
    motion: AircraftMotion = field(repr=False)
    weight: float = 1.0
    start: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.motion, AircraftMotion):
            raise ValueError(f"flight {self.name!r}: motion must be an AircraftMotion")
        if self.motion.time.size < 2:
            raise ValueError(f"flight {self.name!r}: needs at least 2 samples")
        self.motion.step  # noqa: B018 (refuses uneven samples, naming the first)
        weight = self.weight
        if isinstance(weight, bool | str) or not (math.isfinite(float(weight))
                                                  and float(weight) >= 0):
            raise ValueError(f"flight {self.name!r}: weight must be a finite number >= 0, got "
                             f"{weight!r}")
        object.__setattr__(self, "weight", float(weight))
        if self.start is not None:
            start = self.start
            if isinstance(start, bool | str) or not math.isfinite(float(start)):
                raise ValueError(f"flight {self.name!r}: start must be a finite time, got "
                                 f"{start!r}")
            object.__setattr__(self, "start", float(start))
            if self.motion.time.size - self.first < 2:
                raise ValueError(f"flight {self.name!r}: start {start:g} s leaves fewer than "
                                 f"2 samples (the flight ends at {self.motion.time[-1]:g} s)")

    @property
    def first(self) -> int:
        """Index of the window's first sample (the run-in's length in samples)."""
        if self.start is None:
            return 0
        time = self.motion.time
        return int(np.searchsorted(time, self.start - 0.5 * self.motion.step))

    @property
    def window(self) -> AircraftMotion:
        """The scored samples (times unchanged)."""
        k, m = self.first, self.motion
        return AircraftMotion(m.time[k:], m.specific_force[k:], m.angular_rate[k:])


def parse_jsbsim(spec: str) -> tuple[str, int | None]:
    """``"NAME[:VARIANT]"`` as ``(script, variant or None)``; ``ValueError`` naming it."""
    script, _, variant = str(spec).partition(":")
    if not script:
        raise ValueError(f"--jsbsim {spec!r}: give NAME[:VARIANT]")
    if not variant:
        return script, None
    try:
        return script, int(variant)
    except ValueError:
        raise ValueError(f"--jsbsim {spec!r}: the variant must be an integer") from None


def _cache_name(script: str, variant: int | None, end: float, step: float) -> str:
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", Path(script).stem)
    part = "" if variant is None else f"-v{variant}"
    return f"{stem}{part}-0-{end:g}s-{step:g}.csv"


def fly_window(spec: str, start: float = 0.0, duration: float = 60.0, step: float = 0.01,
               cache: str | PathLike | None = None, run_in: float = 0.0) -> AircraftMotion:
    """A JSBSim script (``"NAME[:VARIANT]"``) flown from 0 to ``start + duration`` [s],
    kept from ``start - run_in`` on (at most from 0; times unchanged).

    A flight is flown once: with ``cache`` the whole flight (from 0) is written there as an
    aircraft-motion CSV and always read back from that file (its numbers round-trip
    exactly), so a cached and a fresh flight are the same, whatever window is cut from it.
    """
    from hexamodel.io.aircraft_files import read_aircraft_motion, write_aircraft_motion

    script, variant = parse_jsbsim(spec)
    for label, value, low in (("start", start, 0.0), ("duration", duration, None),
                              ("step", step, None), ("run_in", run_in, 0.0)):
        if not math.isfinite(value) or (value < low if low is not None else value <= 0):
            raise ValueError(f"{label} must be finite and {'>= 0' if low is not None else '> 0'}"
                             f", got {value}")
    path = None if cache is None else Path(cache) / _cache_name(script, variant,
                                                                 start + duration, step)
    if path is not None and path.is_file():
        motion = read_aircraft_motion(path)
    else:
        from hexamodel.io.jsbsim import fly

        properties = {} if variant is None else {"simulation/test-variant": variant}
        motion = fly(script, start + duration, step, properties).motion
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_aircraft_motion(path, motion)
            motion = read_aircraft_motion(path)
    if np.count_nonzero(motion.time >= start - 0.5 * step) < 2:
        raise ValueError(f"{spec}: the flight ended at {motion.time[-1]:g} s, before "
                         f"{start:g} s")
    keep = motion.time >= start - run_in - 0.5 * step
    return AircraftMotion(motion.time[keep], motion.specific_force[keep],
                          motion.angular_rate[keep])


def load_flights(jsbsim: Sequence[str] = (), motions: Sequence[str | PathLike] = (),
                 start: float = 0.0, duration: float = 60.0, step: float = 0.01,
                 cache: str | PathLike | None = None,
                 weights: dict[str, float] | None = None,
                 run_in: float = RUN_IN) -> tuple[Flight, ...]:
    """The flight set: JSBSim scripts ``"NAME[:VARIANT]"`` (:func:`fly_window`, named as
    given; scored from ``start`` for ``duration`` after a run-in of ``run_in`` seconds, at
    most from 0) and aircraft-motion CSV files (named by their stem; scored whole, cued from
    rest at their first sample); ``weights`` by name (default 1; an unknown name is an
    error)."""
    from hexamodel.io.aircraft_files import read_aircraft_motion

    named: list[tuple[str, AircraftMotion, float | None]] = []
    for spec in jsbsim:
        named.append((str(spec), fly_window(spec, start, duration, step, cache, run_in),
                      start))
    for path in motions:
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"--motion: no such file: {path}")
        named.append((path.stem, read_aircraft_motion(path), None))
    names = [name for name, _, _ in named]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValueError(f"flights repeat: {', '.join(repeated)}")
    weights = dict(weights or {})
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise ValueError(f"weights for unknown flights: {', '.join(unknown)} (flights: "
                         f"{', '.join(names)})")
    return tuple(Flight(name, motion, weights.get(name, 1.0), window)
                 for name, motion, window in named)


# -- one parameter set ---------------------------------------------------------------------


@dataclass(frozen=True)
class FlightScore:
    """One flight cued with one parameter set.

    Attributes
    ----------
    name : str
    total : float
        The perception score's ``total`` (mean of ``axes``), lower is better.
    axes : dict of str to float
        Normalised error per axis of :data:`AXES`, ``rms(c - a) / max(RMS(a), threshold)``.
    limited : float
        Fraction of the window's samples with limit activity, 0 to 1: the safety layer
        acted, or (MPC) the sample fell back to the classical washout.
    usage : dict of str to float
        Largest ``stroke``, ``speed`` and ``force`` usage over legs and the window's samples
        (1 = at the limit; stroke 0 at mid-stroke).
    fallback : float
        Fraction of the window's samples where the MPC fell back to the classical washout
        (0 for the classical washout); counted in ``limited`` too.
    """

    name: str
    total: float
    axes: dict[str, float]
    limited: float
    usage: dict[str, float]
    fallback: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class TuningEvaluation:
    """One parameter set over the flight set (from :meth:`TuningProblem.evaluate`).

    Attributes
    ----------
    x : (n,)
        The free parameters' values, in the problem's order.
    objective : float
        Weighted sum of the flights' scores (``nan`` if not evaluated); lower is better.
    constraints : (4,)
        :data:`CONSTRAINTS`, each <= 0 when held.
    flights : tuple of FlightScore
    feasible : bool
    error : str
        Why the set could not be evaluated (empty if it was).
    """

    x: np.ndarray
    objective: float
    constraints: np.ndarray
    flights: tuple[FlightScore, ...]
    feasible: bool
    error: str = ""

    def to_dict(self) -> dict[str, Any]:
        """Plain data (for JSON and the study's records)."""
        return {"x": [float(v) for v in self.x], "objective": float(self.objective),
                "constraints": [float(v) for v in self.constraints],
                "flights": [score.to_dict() for score in self.flights],
                "feasible": bool(self.feasible), "error": self.error}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TuningEvaluation:
        return cls(np.array(data["x"], dtype=float), float(data["objective"]),
                   np.array(data["constraints"], dtype=float),
                   tuple(FlightScore(**score) for score in data["flights"]),
                   bool(data["feasible"]), str(data["error"]))


# -- the cueing algorithms -----------------------------------------------------------------


def cue_classical(platform: Platform, washout: WashoutParameters, mpc: MpcParameters | None,
                  motion: AircraftMotion) -> tuple[CueingResult, np.ndarray]:
    """The classical washout over ``motion`` from rest: its result and the fallback flags
    (none: (T,) False)."""
    result = MotionCueing(platform, washout, dt=motion.step).run(motion.specific_force,
                                                                 motion.angular_rate)
    return result, np.zeros(motion.time.size, dtype=bool)


def cue_mpc(platform: Platform, washout: WashoutParameters, mpc: MpcParameters | None,
            motion: AircraftMotion) -> tuple[CueingResult, np.ndarray]:
    """The MPC cueing over ``motion`` from rest: its result and where it fell back to the
    classical washout, (T,) bool. CasADi is imported here (by ``hexamodel.cueing.mpc``)."""
    from hexamodel.cueing.mpc import MpcCueing

    result = MpcCueing(platform, washout, dt=motion.step, mpc=mpc).run(motion.specific_force,
                                                                        motion.angular_rate)
    return result, np.asarray(result.fallback, dtype=bool)


#: Each algorithm's name in titles.
TITLES = {"classical": "Washout", "mpc": "MPC"}

#: How each algorithm cues a flight: ``cue(platform, washout, mpc, motion) -> (result,
#: fallback)``.
CUEING = {"classical": cue_classical, "mpc": cue_mpc}


# -- the problem ---------------------------------------------------------------------------


@dataclass(frozen=True)
class TuningProblem(cluster.BoundedProblem):
    """What to tune: free parameters and flights, about a platform and a starting point.

    Parameters
    ----------
    platform : Platform
    start : WashoutParameters
        The starting washout (the platform file's ``[washout]``); parameters not free keep
        its values. The MPC reads it too (its reference's gains, the pilot's station, the
        stroke margin and tilt limit, the fallback).
    variables : sequence of TuningVariable
    flights : sequence of Flight
    axis_weights : dict of str to float, optional
        Weight per axis of :data:`AXES` (default 1 each; those left out are 1), >= 0, not all 0.
    max_limited : float, optional
        Fraction of each flight's samples with limit activity allowed, 0 to 1; default: the
        starting point's fraction on that flight.
    perception : PerceptionParameters, optional
    algorithm : str
        The cueing tuned, of :data:`ALGORITHMS`: ``"classical"`` (``washout.*`` variables
        only) or ``"mpc"`` (``mpc.*`` and ``washout.*`` variables).
    mpc : MpcParameters, optional
        The MPC's starting parameters (``algorithm="mpc"``); default ``MpcParameters`` with
        ``budget=None``: every solve is used however long it takes, so an evaluation does not
        depend on the machine's load (deterministic, as the tuning's resumption needs).
    """

    platform: Platform
    start: WashoutParameters
    variables: tuple[TuningVariable, ...]
    flights: tuple[Flight, ...]
    axis_weights: dict[str, float] | None = None
    max_limited: float | None = None
    perception: PerceptionParameters = field(default_factory=PerceptionParameters)
    algorithm: str = "classical"
    mpc: MpcParameters | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "variables", tuple(self.variables))
        object.__setattr__(self, "flights", tuple(self.flights))
        if self.algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                             f"{self.algorithm!r}")
        if self.algorithm == "mpc":
            MpcParameters = _mpc_class()
            if self.mpc is None:
                object.__setattr__(self, "mpc", MpcParameters(budget=None))
            elif not isinstance(self.mpc, MpcParameters):
                raise ValueError("mpc must be an MpcParameters")
        elif self.mpc is not None:
            raise ValueError("mpc: only with algorithm 'mpc'")
        if not self.variables:
            raise ValueError("give at least one parameter to tune")
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"free parameters repeat: {', '.join(names)}")
        foreign = [v.name for v in self.variables
                   if v.algorithm == "mpc" and self.algorithm != "mpc"]
        if foreign:
            raise ValueError(f"{', '.join(foreign)}: MPC parameters, tuned only with "
                             f"algorithm 'mpc'")
        whole = {name.partition("[")[0] for name in names if "[" in name}
        if whole & set(names):
            raise ValueError(f"free parameters overlap: {', '.join(sorted(whole & set(names)))}"
                             f" both whole and by component")
        if not self.flights:
            raise ValueError("give at least one flight")
        flight_names = [f.name for f in self.flights]
        if len(set(flight_names)) != len(flight_names):
            raise ValueError(f"flights repeat: {', '.join(flight_names)}")
        if not any(f.weight > 0 for f in self.flights):
            raise ValueError("flight weights: at least one must be > 0")
        weights = dict(self.axis_weights or {})
        unknown = sorted(set(weights) - set(AXES))
        if unknown:
            raise ValueError(f"axis weights: unknown axis {', '.join(unknown)}; axes: "
                             f"{', '.join(AXES)}")
        full = {}
        for axis in AXES:
            value = weights.get(axis, 1.0)
            if isinstance(value, bool | str) or not (math.isfinite(float(value))
                                                     and float(value) >= 0):
                raise ValueError(f"axis weight {axis} must be a finite number >= 0, got "
                                 f"{value!r}")
            full[axis] = float(value)
        if not any(full.values()):
            raise ValueError("axis weights: at least one must be > 0")
        object.__setattr__(self, "axis_weights", full)
        if self.max_limited is not None:
            value = float(self.max_limited)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"max_limited must be a fraction in [0, 1], got "
                                 f"{self.max_limited}")
            object.__setattr__(self, "max_limited", value)

    # -- parameter sets ---------------------------------------------------------------------

    @property
    def start_x(self) -> np.ndarray:
        """The starting point's variables, shape (n,)."""
        values = self.start.parameters()
        if self.mpc is not None:
            values.update(mpc_values(self.mpc, [n for n in self.names
                                                if n.startswith("mpc.")]))
        return np.array([float(values[name]) for name in self.names])

    def washout(self, x: np.ndarray) -> WashoutParameters:
        """The parameter set ``x`` (n,) as washout parameters (its ``washout.*`` variables on
        :attr:`start`); ``ValueError`` naming a bad one."""
        return WashoutParameters.from_parameters(
            {name: float(value) for name, value in zip(self.names, x, strict=True)
             if name.startswith("washout.")}, base=self.start)

    def mpc_parameters(self, x: np.ndarray) -> MpcParameters | None:
        """The parameter set ``x`` (n,) as the MPC's parameters (its ``mpc.*`` variables on
        :attr:`mpc`); None for the classical washout."""
        if self.mpc is None:
            return None
        return mpc_parameters({name: float(value) for name, value in
                               zip(self.names, x, strict=True) if name.startswith("mpc.")},
                              self.mpc)

    def with_flights(self, flights: Sequence[Flight]) -> TuningProblem:
        """The same problem over other flights (e.g. held-out ones)."""
        return dataclasses.replace(self, flights=tuple(flights))

    # -- what every evaluation shares -------------------------------------------------------

    @cached_property
    def _axis_weights(self) -> np.ndarray:
        return np.array([self.axis_weights[axis] for axis in AXES])

    @cached_property
    def aircraft(self) -> tuple[Perceived, ...]:
        """Each flight's perceived aircraft motion over its window (perceived from the
        run-in's first sample on; computed once, before the problem is sent to the
        workers)."""
        return tuple(_window(perceive(f.motion.specific_force, f.motion.angular_rate,
                                      f.motion.step, self.platform.gravity, self.perception),
                             f.first) for f in self.flights)

    @cached_property
    def start_evaluation(self) -> TuningEvaluation:
        """The starting point over the flights, computed once (``ValueError`` if it cannot
        be); by default its limit activity is what the other sets are allowed."""
        x = self.start_x
        try:
            scores = self.score_flights(self.washout(x), self.mpc_parameters(x))
        except ValueError as error:
            raise ValueError(f"the starting point cannot be evaluated: {error}") from None
        allowed = (np.array([s.limited for s in scores]) if self.max_limited is None
                   else np.full(len(scores), self.max_limited))
        return self._judge(x, scores, allowed)

    @cached_property
    def allowed_limited(self) -> np.ndarray:
        """Fraction of each flight's samples with limit activity allowed, shape (F,)."""
        if self.max_limited is not None:
            return np.full(len(self.flights), self.max_limited)
        return np.array([score.limited for score in self.start_evaluation.flights])

    def prepare(self) -> TuningProblem:
        """Compute what every evaluation shares (the perceived flights, the allowed limit
        activity, the starting point's evaluation) now; returns self."""
        _ = self.aircraft, self.allowed_limited, self._axis_weights, self.start_evaluation
        return self

    # -- one parameter set ------------------------------------------------------------------

    def score_flights(self, washout: WashoutParameters,
                      mpc: MpcParameters | None = None) -> tuple[FlightScore, ...]:
        """Cue (run-in and window), perceive and fly the legs of every flight with
        ``washout`` (and, for the MPC, ``mpc``; default :attr:`mpc`), scored over each
        flight's window."""
        if self.algorithm == "mpc" and mpc is None:
            mpc = self.mpc
        cue = CUEING[self.algorithm]
        return tuple(self._score(flight, aircraft, *cue(self.platform, washout, mpc,
                                                        flight.motion))
                     for flight, aircraft in zip(self.flights, self.aircraft, strict=True))

    def _score(self, flight: Flight, aircraft: Perceived, result: CueingResult,
               fallback: np.ndarray) -> FlightScore:
        """One flight's score over its window from a cueing result over the whole flight."""
        motion, k = flight.motion, flight.first
        cue = _window(perceive(result.cue_specific_force, result.cue_angular_rate, motion.step,
                               self.platform.gravity, self.perception), k)
        score = score_cues(aircraft, cue, motion.step, self.perception)
        a = aircraft.stacked()
        scale = np.maximum(np.sqrt(np.mean(a**2, axis=0)), self.perception.thresholds)
        errors = {axis: score.axes[axis].rms / float(scale[i]) for i, axis in enumerate(AXES)}
        trajectory = Trajectory.from_relative(motion.time[k:], result.pose[k:],
                                              result.velocity[k:], result.acceleration[k:],
                                              self.platform.neutral_pose, flight.name)
        legs = simulate(self.platform, trajectory)
        actuator = self.platform.actuator
        middle = 0.5 * (actuator.min_length + actuator.max_length)
        usage = {
            "stroke": float(np.max(np.abs(legs.lengths - middle)) / (0.5 * actuator.stroke)),
            "speed": float(np.max(np.abs(legs.velocities)) / actuator.max_velocity),
            "force": float(np.max(np.abs(legs.forces)) / actuator.max_force),
        }
        fallback = np.asarray(fallback, dtype=bool)[k:]
        active = np.asarray(result.limited, dtype=bool)[k:] | fallback
        return FlightScore(flight.name, float(score.total), errors, float(np.mean(active)),
                           usage, float(np.mean(fallback)))

    def objective(self, scores: Sequence[FlightScore]) -> float:
        """``sum_f w_f * sum_a w_a e_fa / sum_a w_a`` of the flights' scores."""
        w = self._axis_weights
        return float(sum(flight.weight * float(np.dot(w, [s.axes[a] for a in AXES])) / w.sum()
                         for flight, s in zip(self.flights, scores, strict=True)))

    def constraints(self, scores: Sequence[FlightScore], allowed: np.ndarray) -> np.ndarray:
        """:data:`CONSTRAINTS` of the flights' scores, shape (4,): the worst flight's limit
        activity beyond ``allowed`` (F,), and each leg limit's largest usage minus one."""
        limited = np.array([s.limited for s in scores])
        return np.array([float(np.max(limited - allowed))]
                        + [max(s.usage[name] for s in scores) - 1.0 for name in LIMITS])

    def _judge(self, x: np.ndarray, scores: Sequence[FlightScore],
               allowed: np.ndarray) -> TuningEvaluation:
        constraints = self.constraints(scores, allowed)
        objective = self.objective(scores)
        feasible = bool(np.all(constraints <= 0.0) and math.isfinite(objective))
        return TuningEvaluation(x, objective, constraints, tuple(scores), feasible)

    def evaluate(self, x: np.ndarray) -> TuningEvaluation:
        """Parameter set ``x`` (n,) over every flight: objective, constraints and scores (the
        starting point's is computed once, :attr:`start_evaluation`)."""
        x = np.asarray(x, dtype=float)
        if "start_evaluation" in self.__dict__ and np.array_equal(x, self.start_x):
            return self.start_evaluation
        try:
            washout, mpc = self.washout(x), self.mpc_parameters(x)
            scores = self.score_flights(washout, mpc)
        except ValueError as error:
            return TuningEvaluation(x, math.nan, np.full(len(CONSTRAINTS), math.nan), (),
                                    False, str(error))
        return self._judge(x, scores, self.allowed_limited)

    def fingerprint(self) -> str:
        """A hash of everything that defines the problem (to check a study against)."""
        flights = [(f.name, f.weight, f.start, hashlib.sha256(np.ascontiguousarray(np.hstack(
            [f.motion.time[:, None], f.motion.specific_force, f.motion.angular_rate]))
            .tobytes()).hexdigest()) for f in self.flights]
        text = json.dumps([
            {k: (v if isinstance(v, int | float | str | bool) else repr(v))
             for k, v in self.platform.parameters().items()},
            self.start.parameters(), [dataclasses.astuple(v) for v in self.variables],
            flights, self.axis_weights, self.max_limited,
            dataclasses.asdict(self.perception), self.algorithm,
            None if self.mpc is None else repr(self.mpc)])
        return hashlib.sha256(text.encode()).hexdigest()


def _window(perceived: Perceived, first: int) -> Perceived:
    """The samples from ``first`` on."""
    return Perceived(perceived.specific_force[first:], perceived.angular_rate[first:])

# -- evaluators ----------------------------------------------------------------------------


class SerialEvaluator(cluster.SerialEvaluator):
    """Evaluate parameter sets one after the other in this process (the problem prepared,
    :meth:`TuningProblem.prepare`)."""

    def __init__(self, problem: TuningProblem):
        super().__init__(problem.prepare())


class DaskEvaluator(cluster.DaskEvaluator):
    """Evaluate parameter sets on a ``dask.distributed`` cluster, one task per set.

    Parameters
    ----------
    client : distributed.Client
    problem : TuningProblem
        Prepared (:meth:`TuningProblem.prepare`: the flights perceived once) and sent to every
        worker once, flights included: no worker flies or reads a flight.
    """

    def __init__(self, client: Any, problem: TuningProblem):
        super().__init__(client, problem.prepare())


# -- the search ----------------------------------------------------------------------------


@dataclass(frozen=True)
class SearchOptions:
    """How the search runs.

    Parameters
    ----------
    trials : int
        Parameter sets evaluated in all, the starting point included, >= 2.
    seed : int
        Seeds the sampler: the same seed, problem and options give the same run.
    batch : int
        Sets asked before their results are told, evaluated in parallel, >= 1. The run does
        not depend on the number of workers, only on this (more workers than ``batch`` idle).
    startup : int
        Sets drawn at random (seeded) before TPE models the results, >= 1.
    """

    trials: int = 40
    seed: int = 1
    batch: int = 4
    startup: int = 8

    def __post_init__(self) -> None:
        for name, low in (("trials", 2), ("batch", 1), ("startup", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
            object.__setattr__(self, name, int(value))
        if isinstance(self.seed, bool) or not isinstance(self.seed, int | np.integer):
            raise ValueError(f"seed must be an integer, got {self.seed!r}")
        object.__setattr__(self, "seed", int(self.seed))


def _trial_seed(seed: int, number: int) -> int:
    return int(np.random.SeedSequence([seed & 0xFFFFFFFF, number]).generate_state(1)[0])


def _constraints(trial: Any) -> Sequence[float]:
    return trial.user_attrs["constraints"]


def _sampler(options: SearchOptions, number: int, named: bool) -> Any:
    """The sampler of trial ``number``: seeded by (seed, number) alone, so a resumed run
    asks what the uninterrupted one asked (TPE keeps no other state)."""
    import optuna

    by_func = {} if named else {"constraints_func": _constraints}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return optuna.samplers.TPESampler(
            seed=_trial_seed(options.seed, number), n_startup_trials=options.startup,
            multivariate=True, constant_liar=True, **by_func)


@dataclass(frozen=True)
class TuningResult:
    """A tuning run's outcome (from :func:`optimise`).

    Attributes
    ----------
    problem : TuningProblem
    options : SearchOptions
    start : TuningEvaluation
        The starting point.
    best : TuningEvaluation
        The best feasible set evaluated (the start if none beat it).
    history : tuple of TuningEvaluation
        Every set evaluated, in trial order.
    """

    problem: TuningProblem
    options: SearchOptions
    start: TuningEvaluation
    best: TuningEvaluation
    history: tuple[TuningEvaluation, ...]

    @property
    def tuned(self) -> WashoutParameters:
        """The best set's washout parameters."""
        return self.problem.washout(self.best.x)

    @property
    def tuned_mpc(self) -> MpcParameters | None:
        """The best set's MPC parameters (None for the classical washout)."""
        return self.problem.mpc_parameters(self.best.x)

    @property
    def improvement(self) -> float:
        """``1 - tuned / start`` of the objective (0.2 = 20 % better)."""
        return 1.0 - self.best.objective / self.start.objective

    def best_so_far(self) -> np.ndarray:
        """The best feasible objective after each trial, shape (N,) (``nan`` before the
        first feasible one)."""
        best, out = math.inf, []
        for evaluation in self.history:
            if evaluation.feasible:
                best = min(best, evaluation.objective)
            out.append(best if math.isfinite(best) else math.nan)
        return np.array(out)

    def comparison(self, held_out: HeldOut | None = None) -> dict[str, Any]:
        """Start against tuned as plain data (for ``comparison.json``)."""
        problem = self.problem

        def describe(problem: TuningProblem, evaluation: TuningEvaluation) -> dict[str, Any]:
            return {
                "total": float(evaluation.objective),
                "flights": {s.name: s.total for s in evaluation.flights},
                "axes": {s.name: dict(s.axes) for s in evaluation.flights},
                "limited": {s.name: s.limited for s in evaluation.flights},
                "usage": {s.name: dict(s.usage) for s in evaluation.flights},
                "constraints": dict(zip(CONSTRAINTS, map(float, evaluation.constraints),
                                        strict=True)),
                "feasible": evaluation.feasible,
            }

        data = {
            "algorithm": problem.algorithm,
            "default": describe(problem, self.start),
            "tuned": describe(problem, self.best),
            "improvement": self.improvement,
            "variables": [{"name": v.name, "min": v.low, "max": v.high,
                           "default": float(x0), "tuned": float(x1)}
                          for v, x0, x1 in zip(problem.variables, self.start.x, self.best.x,
                                               strict=True)],
            "axis_weights": dict(problem.axis_weights),
            "flight_weights": {f.name: f.weight for f in problem.flights},
            "trials": len(self.history),
            "feasible_trials": sum(e.feasible for e in self.history),
            "seed": self.options.seed,
            "batch": self.options.batch,
        }
        if held_out is not None:
            data["held_out"] = {"default": describe(held_out.problem, held_out.start),
                                "tuned": describe(held_out.problem, held_out.tuned)}
        return data

    def table(self, held_out: HeldOut | None = None) -> list[dict[str, Any]]:
        """Rows ``{"set", "flight", "quantity", "default", "tuned", "change"}``: per flight the
        six axes' normalised errors and the total, then the safety layer's fraction and the
        leg limits' usage (for ``comparison.csv`` and ``comparison.txt``)."""
        rows = []
        sets = [("training", self.start, self.best)]
        if held_out is not None:
            sets.append(("held-out", held_out.start, held_out.tuned))
        for label, start, best in sets:
            for s0, s1 in zip(start.flights, best.flights, strict=True):
                quantities = [(axis, s0.axes[axis], s1.axes[axis]) for axis in AXES]
                quantities += [("total", s0.total, s1.total), ("limited", s0.limited,
                                                              s1.limited)]
                if self.problem.algorithm == "mpc":
                    quantities.append(("fallback", s0.fallback, s1.fallback))
                quantities += [(f"{name}_usage", s0.usage[name], s1.usage[name])
                               for name in LIMITS]
                for quantity, a, b in quantities:
                    change = b / a - 1.0 if a else math.nan
                    rows.append({"set": label, "flight": s0.name, "quantity": quantity,
                                 "default": a, "tuned": b, "change": change})
            rows.append({"set": label, "flight": "(objective)", "quantity": "total",
                         "default": start.objective, "tuned": best.objective,
                         "change": best.objective / start.objective - 1.0})
        return rows

    def to_text(self, held_out: HeldOut | None = None) -> str:
        """The comparison as a text table (for printing)."""
        rows = self.table(held_out)
        width = max(14, *(len(r["flight"]) for r in rows))
        lines = [f"{'set':<9} {'flight':<{width}} {'quantity':<13} {'default':>10} "
                 f"{'tuned':>10} {'change':>8}"]
        for r in rows:
            change = "" if not math.isfinite(r["change"]) else f"{100 * r['change']:+.1f}%"
            lines.append(f"{r['set']:<9} {r['flight']:<{width}} {r['quantity']:<13} "
                         f"{r['default']:>10.4f} {r['tuned']:>10.4f} {change:>8}")
        feasible = sum(e.feasible for e in self.history)
        lines.append(f"{len(self.history)} trials ({feasible} feasible), seed "
                     f"{self.options.seed}: objective {self.start.objective:.4f} -> "
                     f"{self.best.objective:.4f} ({100 * self.improvement:.1f} % better)")
        return "\n".join(lines)

    def save(self, out: str | PathLike, held_out: HeldOut | None = None,
             plot: bool = True) -> dict[str, Path]:
        """Write ``tuned.toml`` (the platform with its tuned ``[washout]``), for the MPC
        ``mpc.toml`` (its tuned ``[mpc]`` table, :func:`read_mpc_parameters`),
        ``comparison.json``, ``comparison.txt``, ``comparison.csv`` and (with matplotlib)
        ``convergence.png`` into ``out``; returns the paths by kind."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"tuned": out / "tuned.toml", "json": out / "comparison.json",
                 "text": out / "comparison.txt", "csv": out / "comparison.csv"}
        files.write_file(paths["tuned"], {**self.problem.platform.parameters(),
                                          **self.tuned.parameters()})
        tuned_mpc = self.tuned_mpc
        if tuned_mpc is not None:
            paths["mpc"] = out / "mpc.toml"
            paths["mpc"].write_text(mpc_toml(tuned_mpc), encoding="utf-8")
        paths["json"].write_text(json.dumps(self.comparison(held_out), indent=2) + "\n",
                                 encoding="utf-8")
        paths["text"].write_text(self.to_text(held_out) + "\n", encoding="utf-8")
        lines = ["set,flight,quantity,default,tuned,change"]
        lines += [f"{r['set']},{r['flight']},{r['quantity']},{r['default']!r},{r['tuned']!r},"
                  f"{r['change']!r}" for r in self.table(held_out)]
        paths["csv"].write_text("\n".join(lines) + "\n", encoding="utf-8")
        if plot:
            from hexamodel.plotting.tuning import plot_convergence

            paths["plot"] = out / "convergence.png"
            plot_convergence(np.array([e.objective for e in self.history]),
                             np.array([e.feasible for e in self.history], dtype=bool),
                             self.best_so_far(), self.start.objective, paths["plot"],
                             title=f"{TITLES[self.problem.algorithm]} tuning: convergence")
        return paths


@dataclass(frozen=True)
class HeldOut:
    """The starting and the tuned parameters on flights the tuning did not see."""

    problem: TuningProblem
    start: TuningEvaluation
    tuned: TuningEvaluation


def held_out(result: TuningResult, flights: Sequence[Flight]) -> HeldOut:
    """Evaluate the start and the tuned set on other flights (same weights and limits: the
    safety layer allowed what the start needs on each of them)."""
    problem = result.problem.with_flights(flights).prepare()
    return HeldOut(problem, problem.evaluate(result.start.x), problem.evaluate(result.best.x))


def _record(trial: Any, evaluation: TuningEvaluation, named: bool) -> None:
    values = [float(v) if math.isfinite(v) else 1e6 for v in evaluation.constraints]
    trial.set_user_attr("constraints", values)
    if named:
        for name, value in zip(CONSTRAINTS, values, strict=True):
            trial.set_constraint(name, value)
    trial.set_user_attr("evaluation", evaluation.to_dict())


def optimise(problem: TuningProblem, evaluator: Callable[..., list[TuningEvaluation]],
             options: SearchOptions | None = None, storage: str | PathLike | None = None,
             resume: bool = False, progress: Progress | None = None) -> TuningResult:
    """Tune: optuna's TPE over the free parameters, seeded and resumable.

    Parameters
    ----------
    problem : TuningProblem
    evaluator : callable
        ``evaluator(X, done) -> list of TuningEvaluation`` for sets ``X`` (N, n):
        :class:`SerialEvaluator` or :class:`DaskEvaluator`.
    options : SearchOptions, optional
    storage : path-like, optional
        A directory for ``study.db`` (SQLite), written as trials are asked and told; without
        it the study lives in memory.
    resume : bool
        Continue the study in ``storage`` (same problem and options) up to
        ``options.trials``: trials asked but not told are evaluated again (the same sets),
        so the run ends where an uninterrupted one would. Without it, a study there is
        replaced.
    progress : callable, optional
        ``progress(done, total, best)`` after each evaluation of this call.

    Notes
    -----
    The first trial is the starting point (when it lies within the bounds), so the tuned set
    is never worse than it on the flights. Each trial's sampler is seeded by the seed and the
    trial's number alone, and every batch is asked in full before it is evaluated and told in
    trial order: what is asked depends only on what the study holds, which a resumed run
    rebuilds.
    """
    import optuna

    # optuna >= 5 reads the constraints a trial was given (Trial.set_constraint); before
    # that, the sampler's constraints_func reads them from the trial's user attributes.
    named = hasattr(optuna.trial.Trial, "set_constraint")
    options = SearchOptions() if options is None else options
    problem.prepare()
    fingerprint = [problem.fingerprint(), dataclasses.astuple(options)[1:]]
    if storage is None:
        if resume:
            raise ValueError("resume: give the directory of the study to resume")
        store: Any = optuna.storages.InMemoryStorage()
    else:
        path = Path(storage) / STUDY_FILE
        if resume and not path.is_file():
            raise ValueError(f"resume: no study {path} to resume")
        if not resume and path.exists():
            path.unlink()
        path.parent.mkdir(parents=True, exist_ok=True)
        store = f"sqlite:///{path.resolve()}"
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if resume:
        study = optuna.load_study(study_name=STUDY, storage=store)
        if study.user_attrs.get("fingerprint") != json.loads(json.dumps(fingerprint)):
            raise ValueError(f"resume: {path} is of another problem, seed or batch")
    else:
        study = optuna.create_study(study_name=STUDY, storage=store, direction="minimize")
        study.set_user_attr("fingerprint", fingerprint)
        bounds = problem.bounds
        if np.all((problem.start_x >= bounds[:, 0]) & (problem.start_x <= bounds[:, 1])):
            study.enqueue_trial(dict(zip(problem.names, map(float, problem.start_x),
                                         strict=True)))
    distributions = {v.name: optuna.distributions.FloatDistribution(v.low, v.high, log=v.log)
                     for v in problem.variables}
    states = optuna.trial.TrialState

    def asked() -> int:
        return sum(t.state != states.WAITING for t in study.get_trials(deepcopy=False))

    completed = sum(t.state in (states.COMPLETE, states.FAIL)
                    for t in study.get_trials(deepcopy=False))
    total = max(options.trials - completed, 0)
    done = [0]
    records = {t.number: TuningEvaluation.from_dict(t.user_attrs["evaluation"])
               for t in study.get_trials(deepcopy=False) if "evaluation" in t.user_attrs
               and t.state in (states.COMPLETE, states.FAIL)}

    known = [problem.start_evaluation, *records.values()]

    def best() -> float:
        values = [e.objective for e in known if e.feasible]
        return min(values) if values else math.nan

    def one_done() -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], total, best())

    while True:
        # Ask the rest of the current batch (a resumed run may find it partly asked) ...
        number = asked()
        if any(t.state == states.RUNNING for t in study.get_trials(deepcopy=False)):
            end = -(-number // options.batch) * options.batch     # the batch begun
        else:
            end = (number // options.batch + 1) * options.batch   # the next batch
        end = min(options.trials, end)
        while number < end:
            study.sampler = _sampler(options, number, named)
            study.ask(distributions)
            number += 1
        # ... then evaluate every set asked and not told, and tell them in trial order.
        pending = sorted((t for t in study.get_trials(deepcopy=False)
                          if t.state == states.RUNNING), key=lambda t: t.number)
        if not pending:
            break
        X = np.array([[t.params[name] for name in problem.names] for t in pending])
        evaluations = evaluator(X, one_done)
        for frozen, evaluation in zip(pending, evaluations, strict=True):
            study.sampler = _sampler(options, frozen.number, named)
            trial = optuna.Trial(study, frozen._trial_id)
            _record(trial, evaluation, named)
            if math.isfinite(evaluation.objective):
                study.tell(trial, evaluation.objective)
            else:
                study.tell(trial, state=states.FAIL)
            records[frozen.number] = evaluation
            known.append(evaluation)
    history = tuple(records[k] for k in sorted(records))
    if not history:
        raise ValueError("no trial was evaluated")
    start_x = problem.start_x
    start = next((e for e in history if np.array_equal(e.x, start_x)), None)
    if start is None:
        start = problem.evaluate(start_x)
    feasible = [e for e in history if e.feasible]
    best_set = min(feasible, key=lambda e: e.objective) if feasible else start
    if start.feasible and start.objective <= best_set.objective:
        best_set = start
    return TuningResult(problem, options, start, best_set, history)
