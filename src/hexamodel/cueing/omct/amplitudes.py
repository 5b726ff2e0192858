"""This project's amplitude rule (the ICAO table being unavailable): the largest input at
which the safety layer does not act, halved (:func:`derive_amplitudes`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from hexamodel import _validate
from hexamodel.cueing.omct.definition import FREQUENCIES, TESTS, OmctOptions, omct_input
from hexamodel.cueing.omct.runner import Mapper, serial_mapper
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

#: Largest amplitudes :func:`derive_amplitudes` considers: 10° for angles, 2 m/s² for forces.
AMPLITUDE_CAPS = {"rad": float(np.radians(10.0)), "m/s2": 2.0}
#: Halvings of the log bisection's ratio: the rule as the amplitude files' header states it
#: (:data:`hexamodel.cueing.omct.files.AMPLITUDE_RULE`), by which the shipped table was made.
ITERATIONS = 8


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
                      fraction: float = 0.5, *, iterations: int = ITERATIONS,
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
