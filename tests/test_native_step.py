"""The compiled step (hexastep.c) computes what the batched core computes, and is refused when
it cannot be trusted."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from step_reference import SPREAD, assert_matches_core, random_states

from hexamodel import Platform
from hexamodel.step.contract import CONSTANT_COUNT as CONSTANTS
from hexamodel.step.contract import LAYOUT
from hexamodel.step.native import (
    KERNEL_SOURCE,
    KernelError,
    NativeStepModel,
    StepKernel,
    compile_kernel,
    find_compiler,
    kernel_filename,
    load_kernel,
)
from hexamodel.step.python_kernel import StepModel
from hexamodel.step.reference import CoreStepModel, step_model

DEFAULT = Platform.default()


@pytest.fixture(scope="module")
def kernel(step_library):
    return load_kernel(step_library)  # compiled once per run (conftest.py)


def seed_model(platform):
    return platform.seed_model()


def friction_only(platform):
    return platform.replace(**{name: 0.0 for name in (
        "leg.cylinder_mass", "leg.cylinder_com", "leg.cylinder_inertia", "leg.piston_mass",
        "leg.piston_com", "leg.piston_inertia")})


def legs_only(platform):
    return platform.replace(**{"actuator.viscous_friction": 0.0,
                               "actuator.coulomb_friction": 0.0})


def other_geometry(platform):
    return platform.replace(**{"payload.com_x": 0.2, "payload.com_y": -0.1,
                               "payload.Ixx": 1200.0, "payload.Ixy": 150.0,
                               "payload.Ixz": -90.0, "payload.Iyz": 60.0,
                               "platform.joint_depth": 0.1,
                               "base.joint_height": 0.05, "gravity": 9.81})


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_compiled_step_equals_the_core_for_the_full_model(kernel, seed):
    pose, rate, acceleration = random_states(DEFAULT, seed, 8)
    assert_matches_core(NativeStepModel(DEFAULT, kernel), DEFAULT, pose, rate, acceleration)


@pytest.mark.parametrize("variant", [seed_model, friction_only, legs_only, other_geometry])
def test_compiled_step_equals_the_core_for_other_models(kernel, variant):
    platform = variant(DEFAULT)
    pose, rate, acceleration = random_states(platform, 11, 30, spread=0.5 * SPREAD)
    assert_matches_core(NativeStepModel(platform, kernel), platform, pose, rate, acceleration)


def test_compiled_step_flags_the_same_limits_as_the_python_step(kernel):
    # States of which about half break the stroke, speed or force limits.
    pose, rate, acceleration = random_states(DEFAULT, 5, 3000, spread=0.5 * SPREAD)
    rate = 0.5 * rate
    native, python = NativeStepModel(DEFAULT, kernel), StepModel(DEFAULT)
    flags = []
    for k in range(len(pose)):
        state = (pose[k].tolist(), rate[k].tolist(), acceleration[k].tolist())
        flags.append((native.evaluate(*state).limits_ok, python.evaluate(*state).limits_ok))
    flags = np.array(flags)
    np.testing.assert_array_equal(flags[:, 0], flags[:, 1])
    assert 0.1 < flags[:, 0].mean() < 0.9  # both outcomes were exercised


def test_compiled_step_flags_joint_angle_limits_as_the_core_does(kernel):
    # A platform with joint-angle limits: about half the states break one (at rest, so the
    # stroke, speed and force rarely do); the compiled step's flag is the core's.
    platform = DEFAULT.replace(**{"joint.base_max_angle": math.radians(5.0),
                                  "joint.platform_max_angle": math.radians(8.0)})
    pose, _, _ = random_states(platform, 8, 2000, spread=0.45 * SPREAD)
    zero = np.zeros_like(pose)
    native, core = NativeStepModel(platform, kernel), CoreStepModel(platform)
    got = [native.evaluate(p.tolist(), z.tolist(), z.tolist()).limits_ok
           for p, z in zip(pose, zero, strict=True)]
    expected = [r.limits_ok for r in core.evaluate_batch(pose, zero, zero)]
    assert got == expected
    assert 0.1 < np.mean(got) < 0.9
    free = [r.limits_ok for r in CoreStepModel(DEFAULT).evaluate_batch(pose, zero, zero)]
    assert np.mean(free) > np.mean(got) + 0.05   # the joints, not the stroke, flagged them


def test_condition_near_and_at_a_singular_pose(kernel):
    # Yawed by 90 degrees the default platform is singular (its legs lose the yaw stiffness).
    model = NativeStepModel(DEFAULT, kernel)
    zero = [0.0] * 6
    for degrees in (80.0, 89.0, 89.9):
        pose = DEFAULT.neutral_pose + [0, 0, 0, 0, 0, math.radians(degrees)]
        expected = float(DEFAULT.condition_number(pose))
        # The Gram matrix's eigenvalues lose about eps * condition^2 relatively.
        got = model.evaluate(pose.tolist(), zero, zero).condition
        assert got == pytest.approx(expected, rel=1e-13 * max(1.0, expected**2))
    # At the singular pose itself the condition number is rounding noise (the Gram matrix
    # squares it): it must only say "singular" and fail the limits.
    pose = DEFAULT.neutral_pose + [0, 0, 0, 0, 0, math.pi / 2]
    result = model.evaluate(pose.tolist(), zero, zero)
    assert result.condition > 1e6 and not result.limits_ok


def test_a_wrong_number_of_components_is_refused(kernel):
    model = NativeStepModel(DEFAULT, kernel)
    six = [0.0] * 6
    with pytest.raises(ValueError, match="rate must have 6 components, got 5"):
        model.evaluate_relative(six, [0.0] * 5, six)
    with pytest.raises(ValueError, match="pose must have 6 components, got 7"):
        model.evaluate(six + [0.0], [0.0] * 5, six)


def test_relative_pose_is_about_neutral(kernel):
    model = NativeStepModel(DEFAULT, kernel)
    relative = [0.05, -0.02, 0.1, 0.02, -0.03, 0.1]
    rate, acceleration = [0.1, 0.0, -0.2, 0.05, 0.0, 0.1], [1.0, -2.0, 0.5, 0.3, -0.1, 0.2]
    absolute = DEFAULT.absolute_pose(relative).tolist()
    about_neutral = model.evaluate_relative(relative, rate, acceleration)
    absolute_result = model.evaluate(absolute, rate, acceleration)
    for field in ("lengths", "velocities", "forces"):
        np.testing.assert_allclose(getattr(about_neutral, field),
                                   getattr(absolute_result, field), rtol=1e-14)
    assert about_neutral.condition == pytest.approx(absolute_result.condition, rel=1e-14)
    assert about_neutral.limits_ok == absolute_result.limits_ok
    out = [math.nan] * 20
    ok = model.evaluate_relative_into(out, relative, rate, acceleration)
    result = model.evaluate_relative(relative, rate, acceleration)
    assert out[:19] == [*result.lengths, *result.velocities, *result.forces, result.condition]
    assert math.isnan(out[19]) and ok == result.limits_ok


def test_step_model_picks_the_compiled_step_when_it_agrees(kernel):
    model = step_model(DEFAULT, kernel=kernel)
    assert isinstance(model, NativeStepModel)
    assert isinstance(step_model(DEFAULT), StepModel)  # no kernel given: the Python step


def write_library(tmp_path, body, name="faulty"):
    """A shared library built from ``body`` (C), named like the kernel."""
    source = tmp_path / f"{name}.c"
    source.write_text(body)
    folder = tmp_path / name
    folder.mkdir()
    import subprocess

    target = folder / kernel_filename()
    subprocess.run([*find_compiler(), "-shared", "-fPIC", f"-I{KERNEL_SOURCE.parent}", "-o",
                    str(target), str(source)], check=True)
    return target


def test_a_kernel_that_disagrees_with_the_core_is_not_used(kernel, tmp_path):
    # A build that computes something else (here: zero forces) has the right layout and
    # loads, but step_model's check against the core turns it down.
    wrong = write_library(tmp_path, f"""
        int hexastep_constants(void) {{ return {CONSTANTS}; }}
        int hexastep_layout(void) {{ return {LAYOUT}; }}
        int hexastep_evaluate(const double *c, const double *s, double *o)
        {{ for (int i = 0; i < 19; ++i) o[i] = 1.0; return 1; }}
    """)
    assert isinstance(step_model(DEFAULT, kernel=StepKernel(wrong)), StepModel)


@pytest.mark.parametrize("defect, replacement", [
    ("out[6 + leg] = speed;", "out[6 + leg] = -speed;"),  # speeds of the wrong sign
    ("speed >= -max_speed && speed <= max_speed", "1"),  # the speed limit forgotten
])
def test_a_kernel_wrong_in_speeds_or_limits_alone_is_not_used(kernel, tmp_path, defect,
                                                              replacement):
    # Without friction the speeds do not enter the forces: only checking the speeds and the
    # limit flags themselves catches these.
    source = KERNEL_SOURCE.read_text()
    assert defect in source
    wrong = write_library(tmp_path, source.replace(defect, replacement))
    frictionless = legs_only(DEFAULT)
    assert isinstance(step_model(frictionless, kernel=kernel), NativeStepModel)
    assert isinstance(step_model(frictionless, kernel=StepKernel(wrong)), StepModel)


# CC="cc -ffast-math" overridden by the build: tests/test_step_library.py's
# test_shared_kernel_builds_once_per_user_and_never_raises checks it on the library its racing
# processes build with that CC (one compile for both).


def test_a_kernel_of_another_layout_is_refused(kernel, tmp_path):
    other = write_library(tmp_path, """
        int hexastep_constants(void) { return 61; }
        int hexastep_layout(void) { return 1; }
        int hexastep_evaluate(const double *c, const double *s, double *o) { return 0; }
    """)
    with pytest.raises(KernelError, match="another layout"):
        load_kernel(other)


def test_missing_or_foreign_libraries_are_refused_with_the_reason(tmp_path):
    with pytest.raises(KernelError, match="no compiled step at"):
        load_kernel(tmp_path / kernel_filename())
    text = tmp_path / "not_a_library.so"
    text.write_text("not machine code")
    with pytest.raises(KernelError, match="cannot load the compiled step"):
        load_kernel(text)


def test_a_missing_compiler_is_reported(tmp_path):
    with pytest.raises(KernelError, match="cannot run the C compiler"):
        compile_kernel(tmp_path, compiler=[str(tmp_path / "no-such-cc")])
    assert not (tmp_path / kernel_filename()).exists()
