"""SimulationResult.limit_usage: each leg's largest fraction of its stroke, speed and force
limits."""

import numpy as np
import pytest

from hexamodel import Platform, SimulationResult, simulate
from hexamodel.trajectories.trajectory import sine


def result_with(platform, lengths, velocities, forces):
    lengths, velocities, forces = (np.asarray(a, dtype=float) for a in
                                   (lengths, velocities, forces))
    trajectory = simulate(platform, sine(platform.neutral_pose, np.zeros(6), np.ones(6), 0.01 *
                                         (len(lengths) - 1), 100.0)).trajectory
    return SimulationResult.from_legs(platform, trajectory, lengths, velocities,
                                      np.zeros_like(lengths), forces, np.ones(len(lengths)))


def legs_at_rest(platform, samples):
    """The actuator, its mid-stroke length and half stroke [m], and ``samples`` samples of
    legs at mid-stroke, still and unloaded: lengths, velocities, forces, (samples, 6) each."""
    actuator = platform.actuator
    middle = 0.5 * (actuator.min_length + actuator.max_length)
    half = 0.5 * (actuator.max_length - actuator.min_length)
    return (actuator, middle, half, np.full((samples, 6), middle), np.zeros((samples, 6)),
            np.zeros((samples, 6)))


def test_a_leg_at_one_limit_uses_all_of_it_and_the_largest_usage_counts():
    platform = Platform.default()
    actuator, middle, half, lengths, velocities, forces = legs_at_rest(platform, 5)
    velocities[0, 0] = actuator.max_velocity          # leg 1 at its speed limit
    velocities[0, 1] = -actuator.max_velocity         # leg 2 too, retracting
    lengths[1, 2] = actuator.max_length               # leg 3 at the end of its stroke
    lengths[1, 3] = actuator.min_length               # leg 4 at the other end
    forces[2, 4] = -actuator.max_force                # leg 5 at its force limit
    lengths[3, :] = middle + 0.5 * half               # half the stroke used ...
    velocities[3, :] = 0.25 * actuator.max_velocity   # ... a quarter of the speed ...
    forces[3, :] = 0.75 * actuator.max_force          # ... three quarters of the force
    velocities[4, 5] = 1.5 * actuator.max_velocity    # leg 6 beyond its speed limit
    usage = result_with(platform, lengths, velocities, forces).limit_usage
    assert usage.shape == (5, 6)
    expected = np.zeros((5, 6))
    expected[0, :2] = expected[1, 2:4] = expected[2, 4] = 1.0
    expected[3, :] = 0.75
    expected[4, 5] = 1.5
    np.testing.assert_allclose(usage, expected, atol=1e-12)


def test_usage_above_one_exactly_where_a_leg_is_outside_a_limit():
    platform = Platform.default()
    trajectory = sine(platform.neutral_pose, [0, 0, 0.25, 0, 0, 0], np.full(6, 0.8), 3.0, 200.0)
    result = simulate(platform, trajectory)
    usage = result.limit_usage
    inside = result.within_stroke & result.within_speed & result.within_force
    assert np.any(~inside) and np.any(inside)  # a case with both
    np.testing.assert_array_equal(usage <= 1.0, inside)


def test_a_result_without_its_platform_has_no_usage():
    platform = Platform.default()
    result = result_with(platform, np.full((2, 6), 1.0), np.zeros((2, 6)), np.zeros((2, 6)))
    fields = {name: getattr(result, name) for name in result.__dataclass_fields__}
    bare = SimulationResult(**{**fields, "platform": None})
    with pytest.raises(ValueError, match="platform"):
        _ = bare.limit_usage


def test_each_limits_peak_is_its_own_largest_usage_over_legs_and_samples():
    """peak_usage: per limit, the largest usage anywhere; the three peaks come from different
    legs and samples, so a peak taken over the wrong quantity or one sample fails."""
    platform = Platform.default()
    actuator, middle, half, lengths, velocities, forces = legs_at_rest(platform, 4)
    lengths[0, 5] = middle - 0.9 * half               # 0.9 of the stroke, retracted
    lengths[2, 1] = middle + 0.4 * half
    velocities[1, 3] = -0.3 * actuator.max_velocity   # 0.3 of the speed
    forces[3, 0] = 1.2 * actuator.max_force           # beyond the force rating
    forces[0, 2] = -0.5 * actuator.max_force
    result = result_with(platform, lengths, velocities, forces)
    peaks = result.peak_usage()
    assert set(peaks) == {"stroke", "speed", "force"}
    assert peaks["stroke"] == pytest.approx(0.9, abs=1e-12)
    assert peaks["speed"] == pytest.approx(0.3, abs=1e-12)
    assert peaks["force"] == pytest.approx(1.2, abs=1e-12)
    # the per-sample usage is the largest of the three, leg by leg
    parts = result.actuator_usage
    np.testing.assert_array_equal(
        result.limit_usage, np.maximum(np.maximum(parts["stroke"], parts["speed"]),
                                       parts["force"]))
