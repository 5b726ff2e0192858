"""What model-predictive motion cueing returns: its results (:class:`MpcResult`) and the plan
the next sample starts from (:class:`MpcPlan`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hexamodel.cueing.pipeline import CueingResult
from hexamodel.cueing.washout import WashoutOutput


@dataclass(frozen=True)
class MpcResult(CueingResult):
    """A :class:`~hexamodel.cueing.pipeline.CueingResult` of
    :class:`~hexamodel.cueing.mpc.MpcCueing`, plus:

    Attributes
    ----------
    fallback : (T,) bool
        Samples whose command is not a fresh solution (the QP failed or ran over its budget,
        or no solve was attempted): the previous plan, the blend, or the classical washout.
    solve_time : (T,)
        Wall time of each sample's linearisation and QP [s] (0 where none was attempted).
    iterations : (T,) int
        The QP solver's iterations.
    blend : (T,)
        The classical washout's share of the command, 0 (the MPC's) to 1 (the classical's).
    """

    fallback: np.ndarray
    solve_time: np.ndarray
    iterations: np.ndarray
    blend: np.ndarray


@dataclass(frozen=True)
class MpcPlan:
    """The plan the next sample starts from (the last solution, shifted along the grid).

    Attributes
    ----------
    time : (N + 1,)
        The nodes' times ahead of the next sample [s] (0 first).
    state : (N + 1, 12)
        Pose and velocity relative to neutral at the nodes (the first is the next sample's).
    control : (N, 6)
        The acceleration held over each interval.
    valid : bool
        Whether it is a solution (False before the first one and after a fallback that
        ended in the classical washout).
    """

    time: np.ndarray
    state: np.ndarray
    control: np.ndarray
    valid: bool


def stack_results(samples: list[MpcResult]) -> MpcResult:
    """Time-first arrays from one-sample results."""
    if not samples:
        raise ValueError("run: no samples")
    demand = WashoutOutput(*(np.array([getattr(s.demand, name) for s in samples])
                             for name in ("pose", "velocity", "acceleration")))
    fields = {f.name: np.array([getattr(s, f.name) for s in samples])
              for f in dataclasses.fields(MpcResult) if f.name != "demand"}
    return MpcResult(demand=demand, **fields)
