"""What to tune: the free parameters, the flights and the score's weights
(:class:`TuningProblem`), and one parameter set's evaluation over every flight."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.analysis import cluster
from hexamodel.analysis.simulation import simulate
from hexamodel.analysis.tuning.evaluation import CUEING, FlightScore, TuningEvaluation
from hexamodel.analysis.tuning.flights import Flight
from hexamodel.analysis.tuning.parameters import ALGORITHMS, mpc_class, mpc_parameters, mpc_values
from hexamodel.analysis.tuning.variables import TuningVariable
from hexamodel.cueing.perception import (
    AXES,
    Perceived,
    PerceptionParameters,
    perceive,
    score_cues,
)
from hexamodel.model.washout_parameters import WashoutParameters
from hexamodel.trajectories.trajectory import Trajectory

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters
    from hexamodel.cueing.pipeline import CueingResult
    from hexamodel.model.platform import Platform


#: Constraints, in the order reported; each <= 0 when held.
CONSTRAINTS = ("limited", "stroke", "speed", "force")

#: The leg limits whose usage is reported (1 = at the limit).
LIMITS = ("stroke", "speed", "force")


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
            MpcParameters = mpc_class()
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
        return tuple(perceive(f.motion.specific_force, f.motion.angular_rate, f.motion.step,
                              self.platform.gravity, self.perception).window(f.first)
                     for f in self.flights)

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
        cue = perceive(result.cue_specific_force, result.cue_angular_rate, motion.step,
                       self.platform.gravity, self.perception).window(k)
        score = score_cues(aircraft, cue, motion.step, self.perception)
        errors = dict(score.normalised)
        trajectory = Trajectory.from_relative(motion.time[k:], result.pose[k:],
                                              result.velocity[k:], result.acceleration[k:],
                                              self.platform.neutral_pose, flight.name)
        usage = simulate(self.platform, trajectory).peak_usage()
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

    def fingerprint(self, samples: bool = True) -> str:
        """A hash of everything that defines the problem (to check a study against).

        With ``samples=False`` the flights count by their names and weights alone (not their
        samples nor their windows' starts): stand-ins of the same names and weights give the
        same hash, so a study of another problem can be told before any flight is had."""
        if not samples:
            flights = ["names and weights", *((f.name, f.weight) for f in self.flights)]
        else:
            flights = [(f.name, f.weight, f.start, hashlib.sha256(np.ascontiguousarray(
                np.hstack([f.motion.time[:, None], f.motion.specific_force,
                           f.motion.angular_rate])).tobytes()).hexdigest())
                       for f in self.flights]
        text = json.dumps([
            {k: (v if isinstance(v, int | float | str | bool) else repr(v))
             for k, v in self.platform.parameters().items()},
            self.start.parameters(), [dataclasses.astuple(v) for v in self.variables],
            flights, self.axis_weights, self.max_limited,
            dataclasses.asdict(self.perception), self.algorithm,
            None if self.mpc is None else repr(self.mpc)])
        return hashlib.sha256(text.encode()).hexdigest()

