"""Limits where a one-line bug in the C step would have passed every other test: a joint-angle
limit on one side only (base or platform), and a pose between the singularity threshold and the
singularity itself with stroke, speed and force inside their limits. The C step, the Python step
and the batched core flag the same, and so do the FMUs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from step_reference import SPREAD, random_states

from hexamodel import Platform
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD
from hexamodel.step.contract import within_limits
from hexamodel.step.native import NativeStepModel, load_kernel
from hexamodel.step.python_kernel import StepModel
from hexamodel.step.reference import CoreStepModel

DEFAULT = Platform.default()
#: One side limited, the other at pi/2 (no limit).
ONE_SIDED = {"base only": {"joint.base_max_angle": math.radians(5.0)},
             "platform only": {"joint.platform_max_angle": math.radians(6.0)}}


@pytest.fixture(scope="module")
def kernel(step_library):
    return load_kernel(step_library)


def _at_rest(platform, count, seed):
    pose, _, _ = random_states(platform, seed, count, spread=0.45 * SPREAD)
    return pose, np.zeros_like(pose)


@pytest.mark.parametrize("side", ONE_SIDED)
def test_a_joint_limit_on_one_side_flags_as_the_core(kernel, side):
    platform = DEFAULT.replace(**ONE_SIDED[side])
    pose, zero = _at_rest(platform, 1500, 21)
    expected = [r.limits_ok for r in CoreStepModel(platform).evaluate_batch(pose, zero, zero)]
    for model in (NativeStepModel(platform, kernel), StepModel(platform)):
        got = [model.evaluate(p.tolist(), z.tolist(), z.tolist()).limits_ok
               for p, z in zip(pose, zero, strict=True)]
        assert got == expected, type(model).__name__
    # The limit is what flags them: the free platform passes more, the other side limited
    # at the same angle flags other poses.
    free = [r.limits_ok for r in CoreStepModel(DEFAULT).evaluate_batch(pose, zero, zero)]
    assert 0.1 < np.mean(expected) < np.mean(free) - 0.05
    other = "joint.platform_max_angle" if side == "base only" else "joint.base_max_angle"
    (angle,) = ONE_SIDED[side].values()
    swapped = DEFAULT.replace(**{other: angle})
    flags = [r.limits_ok for r in CoreStepModel(swapped).evaluate_batch(pose, zero, zero)]
    assert flags != expected


@pytest.mark.parametrize("side", ONE_SIDED)
def test_the_fmus_flag_a_one_sided_joint_limit_as_the_core(standalone_fmus, side):
    pytest.importorskip("fmpy")
    pytest.importorskip("pythonfmu")
    from standalone_support import OUTPUTS, CFmu, Reference, run

    platform = DEFAULT.replace(**ONE_SIDED[side])
    pose, zero = _at_rest(platform, 150, 22)
    relative = pose - platform.neutral_pose
    expected = [r.limits_ok for r in CoreStepModel(platform).evaluate_batch(pose, zero, zero)]
    assert 0.1 < np.mean(expected) < 0.9

    def signal(k):
        values = {f"pose.{axis}": float(x) for axis, x in
                  zip(("x", "y", "z", "roll", "pitch", "yaw"), relative[k], strict=True)}
        return values | {f"{kind}.{axis}": 0.0 for kind in ("vel", "acc")
                         for axis in ("x", "y", "z", "roll", "pitch", "yaw")}

    parameters = {"derivatives_from_inputs": True, **ONE_SIDED[side]}
    column = OUTPUTS.index("limits.ok")
    drivers = [Reference(), *(CFmu(fmu) for fmu in standalone_fmus.values())]
    for driver in drivers:
        rows = run(driver, parameters, signal, len(pose))
        assert [bool(x) for x in rows[1:, column]] == expected, type(driver).__name__
        if isinstance(driver, CFmu):
            driver.free()


def test_a_near_singular_pose_inside_every_other_limit_is_not_ok(kernel):
    """Yawed towards 90 degrees the platform loses its yaw stiffness; with stroke and force to
    spare (3 m legs, 2 MN) the condition number alone breaks the limits beyond the threshold,
    in C as in numpy, before the forces do."""
    platform = DEFAULT.replace(**{"actuator.max_length": 3.0, "actuator.max_force": 2e6})
    zero = [0.0] * 6
    models = (NativeStepModel(platform, kernel), StepModel(platform), CoreStepModel(platform))
    for degrees in (88.0, 88.9, 89.5):
        pose = platform.neutral_pose + [0, 0, 0, 0, 0, math.radians(degrees)]
        condition = float(platform.condition_number(pose))
        lengths = platform.inverse_kinematics(pose)
        forces = platform.inverse_dynamics(pose, np.zeros(6), np.zeros(6))
        parts = within_limits(platform, lengths, np.zeros(6), forces, condition)
        assert parts["stroke"].all() and parts["force"].all() and parts["speed"].all()
        assert condition < 1e4  # between the threshold and the singularity, not at it
        ok = condition <= SINGULARITY_THRESHOLD
        assert ok == (degrees == 88.0) and bool(parts["singular"]) != ok
        for model in models:
            assert model.evaluate(pose.tolist(), zero, zero).limits_ok == ok, (
                type(model).__name__, degrees)
