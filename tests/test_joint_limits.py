"""Joint-angle limits: the angles against an independent computation from the joints, the
parameters, and each place the limits count (reachability, envelope, safety layer, the step's
limit flag, the simulation's summary and limit usage, the design constraint)."""

import math

import numpy as np
import pytest
from conftest import zyx_rotation

from hexamodel import JointLimits, Platform, simulate
from hexamodel.analysis.envelope import motion_envelope
from hexamodel.analysis.workspace import reachability
from hexamodel.cueing.safety import limit_command
from hexamodel.kinematics import joint_angles
from hexamodel.step.python_kernel import StepModel
from hexamodel.step.reference import CoreStepModel
from hexamodel.trajectories.trajectory import sine

DEFAULT = Platform.default()


def independent_angles(platform, pose, base_axes=None, platform_axes=None):
    """Angles [deg] at the base and platform joints from the joint positions, written here:
    ``B_i``, ``A_i = p + R a_i``, ``u = (A - B) / |A - B|``, axes from the neutral joints
    (or given), and ``arccos`` of the dot products."""
    def directions(p, R):
        tops = p + platform.platform_joints @ R.T
        legs = tops - platform.base_joints
        return legs / np.linalg.norm(legs, axis=1, keepdims=True)

    neutral = directions(np.array([0.0, 0.0, platform.neutral_height]), np.eye(3))
    n_base = neutral if base_axes is None else base_axes / np.linalg.norm(
        base_axes, axis=1, keepdims=True)
    n_top = neutral if platform_axes is None else platform_axes / np.linalg.norm(
        platform_axes, axis=1, keepdims=True)
    R = zyx_rotation(pose[3:])
    u = directions(pose[:3], R)
    base = np.degrees(np.arccos(np.clip(np.sum(u * n_base, axis=1), -1, 1)))
    top = np.degrees(np.arccos(np.clip(np.sum(u * (n_top @ R.T), axis=1), -1, 1)))
    return base, top


def limited(base=None, top=None, platform=DEFAULT, **values):
    changes = dict(values)
    if base is not None:
        changes["joint.base_max_angle"] = math.radians(base)
    if top is not None:
        changes["joint.platform_max_angle"] = math.radians(top)
    return platform.replace(**changes)


# -- the angles -------------------------------------------------------------------------------

def test_angles_equal_an_independent_computation_from_the_joints():
    rng = np.random.default_rng(3)
    poses = DEFAULT.neutral_pose + rng.uniform(-1, 1, (40, 6)) * [0.3, 0.3, 0.2, 0.3, 0.3, 0.4]
    angles = joint_angles(DEFAULT, poses)
    assert angles.base.shape == angles.platform.shape == (40, 6)
    for k, pose in enumerate(poses):
        base, top = independent_angles(DEFAULT, pose)
        np.testing.assert_allclose(np.degrees(angles.base[k]), base, atol=1e-6)
        np.testing.assert_allclose(np.degrees(angles.platform[k]), top, atol=1e-6)
    np.testing.assert_allclose(angles.base_cosine, np.cos(angles.base), atol=1e-12)
    # The default mounting axes are the neutral legs' directions: no angle there. numpy's
    # directions are those axes bit for bit; the compiled core's leg lengths may round the
    # other way in the last bit, which leaves an angle of about 1e-17 rad.
    assert np.all(joint_angles(DEFAULT, DEFAULT.neutral_pose, compiled=False).base == 0.0)
    assert np.all(joint_angles(DEFAULT, DEFAULT.neutral_pose).base <= 1e-15)


def test_given_mounting_axes_are_used_and_normalised():
    rng = np.random.default_rng(4)
    neutral = DEFAULT.base_joint_axes
    base_axes = 2.5 * (neutral + rng.normal(0, 0.05, (6, 3)))   # tilted a few degrees
    platform_axes = neutral + rng.normal(0, 0.05, (6, 3))
    platform = DEFAULT.replace(**{"joint.base_axes": base_axes.tolist(),
                                  "joint.platform_axes": platform_axes.tolist(),
                                  "joint.base_max_angle": math.radians(30.0)})
    pose = DEFAULT.neutral_pose + [0.1, -0.2, 0.05, 0.1, -0.05, 0.2]
    angles = joint_angles(platform, pose)
    base, top = independent_angles(DEFAULT, pose, base_axes, platform_axes)
    np.testing.assert_allclose(np.degrees(angles.base), base, atol=1e-6)
    np.testing.assert_allclose(np.degrees(angles.platform), top, atol=1e-6)
    assert np.all(np.degrees(joint_angles(platform, platform.neutral_pose).base) > 0.5)


# -- the parameters ---------------------------------------------------------------------------

@pytest.mark.parametrize("changes, message", [
    ({"joint.base_max_angle": 0.0}, "joint.base_max_angle must be positive, got 0.0"),
    ({"joint.platform_max_angle": -0.1}, "joint.platform_max_angle must be positive"),
    ({"joint.base_max_angle": math.nan}, "joint.base_max_angle must be finite"),
    ({"joint.platform_max_angle": 2.0},
     r"joint.platform_max_angle must be at most pi/2 rad \(90 deg, no limit\), got 2.0"),
    ({"joint.base_axes": [[0, 0, 1]] * 5}, "joint.base_axes must be six"),
    ({"joint.platform_axes": [[0, 0, 1]] * 5 + [[0, 0, 0]]},
     "joint.platform_axes: the axis of leg 6 is zero"),
    ({"joint.base_axes": [[0, 0, 1]] * 6, "joint.base_max_angle": 0.2},
     r"joint.base_axes: at the neutral pose leg 1 is 32.\d\d deg from its base joint's axis, "
     r"beyond joint.base_max_angle = 0.2 rad"),
])
def test_bad_joint_limits_are_refused_by_name(changes, message):
    with pytest.raises(ValueError, match=message):
        DEFAULT.replace(**changes)


def test_the_default_is_no_limit_and_pi_over_2_switches_a_side_off():
    limits = DEFAULT.joint_limits
    assert limits == JointLimits() and not limits.limited
    assert limits.base_max_angle == limits.platform_max_angle == math.pi / 2
    assert limits.cosine_limits() == (-2.0, -2.0)
    on = limited(base=20.0).joint_limits
    assert on.base_limited and not on.platform_limited
    assert on.cosine_limits() == (math.cos(math.radians(20.0)), -2.0)


def test_joint_limits_round_trip_through_the_toml_file(tmp_path):
    axes = (DEFAULT.base_joint_axes + [0.0, 0.01, 0.0]).tolist()
    platform = limited(base=25.0, top=18.5, **{"joint.platform_axes": axes})
    path = tmp_path / "joints.toml"
    platform.to_file(path)
    assert "[joint]" in path.read_text()
    again = Platform.from_file(path)
    assert again == platform and again.parameters() == platform.parameters()
    np.testing.assert_array_equal(again.platform_joint_axes, platform.platform_joint_axes)


# -- where they count --------------------------------------------------------------------------

def test_reachability_drops_exactly_the_poses_beyond_a_joint_limit():
    platform = limited(base=10.0, top=14.0)
    rng = np.random.default_rng(5)
    poses = DEFAULT.neutral_pose + rng.uniform(-1, 1, (3000, 6)) * [0.3, 0.3, 0.2, 0.2, 0.2, 0.3]
    _, before = reachability(DEFAULT, poses)
    stroke, after = reachability(platform, poses)
    inside = np.array([np.all(independent_angles(DEFAULT, pose)[0] <= 10.0)
                       and np.all(independent_angles(DEFAULT, pose)[1] <= 14.0)
                       for pose in poses])
    np.testing.assert_array_equal(after, before & inside)
    np.testing.assert_array_equal(stroke, reachability(DEFAULT, poses)[0])
    assert 100 < np.sum(before & ~inside) and np.sum(after) > 100


def test_a_joint_limit_ends_an_excursion_and_the_envelope_names_the_joint():
    free = motion_envelope(DEFAULT, tolerance=1e-8)
    # Yaw: at +25.4° the legs 1, 3, 5 reach max_length; what angle do the joints reach?
    pose = DEFAULT.neutral_pose.copy()
    pose[5] = free.max[5]
    base, top = independent_angles(DEFAULT, pose)
    # A platform-joint limit below that: the excursion ends where the largest platform angle
    # reaches the limit, earlier than the stroke, and "limited by" says which joint.
    limit = 0.8 * top.max()
    platform = limited(top=limit)
    envelope = motion_envelope(platform, tolerance=1e-8)
    assert envelope.max[5] < free.max[5] - math.radians(1.0)
    pose[5] = envelope.max[5]
    _, top_at = independent_angles(DEFAULT, pose)
    assert top_at.max() == pytest.approx(limit, abs=1e-5)
    legs = np.flatnonzero(np.isclose(top_at, top_at.max(), atol=1e-4)) + 1
    expected = (f"platform joint {legs[0]}" if legs.size == 1
                else f"platform joints {', '.join(map(str, legs))}")
    assert envelope.max_limit[5] == expected
    lengths = DEFAULT.inverse_kinematics(pose)
    assert lengths.max() < DEFAULT.actuator.max_length - 1e-3   # the stroke is not binding
    # The same for the base joints, on surge.
    pose = DEFAULT.neutral_pose.copy()
    pose[0] = free.max[0]
    limit = 0.7 * independent_angles(DEFAULT, pose)[0].max()
    envelope = motion_envelope(limited(base=limit), tolerance=1e-8)
    pose[0] = envelope.max[0]
    assert independent_angles(DEFAULT, pose)[0].max() == pytest.approx(limit, abs=1e-5)
    assert envelope.max_limit[0].startswith("base joint")
    assert envelope.velocity.tolist() == free.velocity.tolist()   # rates do not change


def test_the_safety_layer_scales_a_command_to_the_joint_limit():
    platform = limited(top=6.0)
    command = np.array([0.0, 0.0, 0.0, 0.0, 0.0, math.radians(20.0)])   # yaw 20°
    zero = np.zeros(6)
    result = limit_command(platform, command, zero, zero)
    assert bool(result.limited) and 0.0 < float(result.scale) < 1.0
    _, top = independent_angles(DEFAULT, platform.absolute_pose(result.pose))
    assert top.max() <= 6.0 and top.max() > 6.0 - 1e-4   # at the limit (bisection)
    assert float(limit_command(DEFAULT, command, zero, zero).scale) == 1.0  # the stroke allows it


@pytest.mark.parametrize("model", [StepModel, CoreStepModel])
def test_the_step_flags_a_joint_beyond_its_limit(model):
    platform = limited(base=5.0, top=8.0)
    rng = np.random.default_rng(6)
    step, free = model(platform), model(DEFAULT)
    flagged = 0
    for _ in range(300):
        relative = rng.uniform(-1, 1, 6) * [0.1, 0.1, 0.07, 0.08, 0.08, 0.1]
        zero = [0.0] * 6
        base, top = independent_angles(DEFAULT, platform.absolute_pose(relative))
        inside = bool(np.all(base <= 5.0) and np.all(top <= 8.0))
        result = step.evaluate_relative(relative.tolist(), zero, zero)
        expected = free.evaluate_relative(relative.tolist(), zero, zero).limits_ok and inside
        assert result.limits_ok == expected
        flagged += not inside
    assert 50 < flagged < 250


def test_the_summary_reports_joint_angle_peaks_and_margins():
    platform = limited(base=12.0)
    trajectory = sine(platform.neutral_pose, np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.1]),
                      np.array([0.5, 1, 1, 1, 1, 0.7]), 4.0, 100.0)
    result = simulate(platform, trajectory)
    angles = np.array([independent_angles(DEFAULT, pose) for pose in trajectory.pose])
    summary = result.summary()
    np.testing.assert_allclose(np.degrees(summary.base_joint_angle), angles[:, 0].max(axis=0),
                               atol=1e-6)
    np.testing.assert_allclose(np.degrees(summary.platform_joint_angle),
                               angles[:, 1].max(axis=0), atol=1e-6)
    index = np.argmax(angles[:, 0], axis=0)
    np.testing.assert_array_equal(summary.base_joint_angle_time, trajectory.time[index])
    np.testing.assert_allclose(summary.base_joint_margin,
                               math.radians(12.0) - summary.base_joint_angle, atol=1e-12)
    assert np.all(np.isinf(summary.platform_joint_margin))   # no limit there
    text = summary.to_text()
    assert "base joint [deg]" in text and "no limit" in text
    # Usage: the joint counts where it is the largest fraction of a limit.
    usage = result.limit_usage
    stroke_speed_force = simulate(DEFAULT, trajectory).limit_usage
    np.testing.assert_allclose(usage, np.maximum(stroke_speed_force,
                                                 np.radians(angles[:, 0]) / math.radians(12.0)),
                               atol=1e-9)
    assert result.feasible == bool(np.all(angles[:, 0] <= 12.0)
                                   and simulate(DEFAULT, trajectory).feasible)


def test_without_limits_results_are_unchanged():
    trajectory = sine(DEFAULT.neutral_pose, np.full(6, 0.05), np.ones(6), 2.0, 100.0)
    result = simulate(DEFAULT, trajectory)
    assert result.within_joint.all()
    actuator = DEFAULT.actuator
    middle = 0.5 * (actuator.min_length + actuator.max_length)
    expected = np.maximum.reduce([np.abs(result.lengths - middle) / (0.5 * actuator.stroke),
                                  np.abs(result.velocities) / actuator.max_velocity,
                                  np.abs(result.forces) / actuator.max_force])
    np.testing.assert_array_equal(result.limit_usage, expected)
