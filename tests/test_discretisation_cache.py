"""A step size that drifts in its last bits (a host's clock arithmetic) shares one exact
discretisation of the washout, in numpy and in C, and both still agree along it; a step that
really differs gets its own. (``benchmarks/cueing_drift.py`` measures what it saves.)"""

from __future__ import annotations

import math
import struct

import numpy as np
from fmu_support import require_compiler

from hexamodel import MotionCueing, Platform, WashoutParameters
from hexamodel.cueing.washout import DISCRETISATION_TOLERANCE, WashoutFilter

H = 1e-3


def _drifting(n: int) -> list[float]:
    """Steps of H changed by up to 8 units in the last place, a different one nearly every
    step (seeded)."""
    ulp = math.nextafter(H, 1.0) - H
    offsets = np.random.default_rng(3).integers(-8, 9, n)
    return [H + int(k) * ulp for k in offsets]


def _inputs(k: int):
    t = k * H
    return ([2.0 * math.sin(1.3 * t), 0.5 * math.sin(2.1 * t), -9.80665 + math.sin(t)],
            [0.2 * math.sin(0.7 * t), 0.1 * math.cos(1.1 * t), 0.05])


def test_the_numpy_washout_discretises_a_drifting_step_once():
    steps = _drifting(300)
    assert len(set(steps)) == 17
    washout = WashoutFilter(WashoutParameters(), dt=H)
    for k, dt in enumerate(steps):
        washout.step(*_inputs(k), dt)
    assert list(washout._discrete) == [steps[0]]  # the first step seen keys them all
    washout.step(*_inputs(300), H * (1 + 10 * DISCRETISATION_TOLERANCE))
    assert len(washout._discrete) == 2  # beyond the tolerance: a discretisation of its own


def test_the_c_cueing_discretises_a_drifting_step_once_and_equals_numpy():
    require_compiler()
    from hexamodel.step.compiled import CompiledCueing

    platform = Platform.default()
    compiled = CompiledCueing(platform, WashoutParameters())
    reference = MotionCueing(platform, WashoutParameters(), dt=H, compiled=False)
    steps = _drifting(300)
    for k, dt in enumerate(steps):
        sample = compiled.step(*_inputs(k), dt)
        expected = reference.step(*_inputs(k), dt)
        np.testing.assert_allclose(sample.command[:6], expected.pose, rtol=0, atol=1e-13)
        np.testing.assert_allclose(sample.cue[:3], expected.cue_specific_force, rtol=0,
                                   atol=1e-12)
    # The state holds the discretisations' keys: only the first step's is there (a cache
    # keyed on the exact step would hold the last four distinct ones).
    state = compiled.snapshot()
    held = sorted(dt for dt in set(steps) if struct.pack("<d", dt) in state)
    assert held == [steps[0]]
    # C's tolerance is numpy's: a tenth of it shares the discretisation, ten times gets its own.
    for factor, own in ((0.1, False), (10.0, True)):
        dt = steps[0] * (1 + factor * DISCRETISATION_TOLERANCE)
        compiled.step(*_inputs(0), dt)
        assert (struct.pack("<d", dt) in compiled.snapshot()) == own, factor
