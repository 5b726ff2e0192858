"""One parameter set's evaluation (its scores per flight, objective and constraints) and the
cueing of each algorithm a problem cues the flights with."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters
    from hexamodel.cueing.pipeline import CueingResult
    from hexamodel.model.platform import Platform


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
