"""How a tuning search runs (:class:`SearchOptions`): trials, seed, batch and start-up."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
