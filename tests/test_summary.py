"""Simulation summaries (peaks, times, margins), singularities along trajectories, results CSV."""

import csv

import numpy as np
import pytest
from trajectories_reference import bisect_excursion

from hexamodel import Platform, simulate
from hexamodel.analysis.singularities import intervals
from hexamodel.io.results import RESULT_COLUMNS
from hexamodel.trajectories.generators import point_to_point


@pytest.fixture(scope="module")
def platform():
    # The seed's model (massless legs, no friction), whose forces have closed forms here.
    return Platform.default().seed_model()


def heave(platform, height, rate=1000.0):
    end = np.zeros(6)
    end[2] = height
    return point_to_point(platform.neutral_pose, np.zeros(6), end, 2.0, sample_rate=rate,
                          hold=0.5)


def test_heave_move_peaks_and_margins_match_the_closed_form(platform):
    trajectory = heave(platform, 0.3)
    summary = simulate(platform, trajectory).summary()
    # Pure heave with d_B = d_p = 0 and a centred payload: every leg has the same length
    # l = sqrt(h^2 + z^2), h the constant horizontal span, and force m (g + z'') / (6 z / l).
    lengths0 = platform.inverse_kinematics(platform.neutral_pose)
    h2 = lengths0[0] ** 2 - 1.6**2
    z = trajectory.pose[:, 2]
    length = np.sqrt(h2 + z**2)
    actuator = platform.actuator
    np.testing.assert_allclose(summary.max_length, np.sqrt(h2 + 1.9**2))
    np.testing.assert_allclose(summary.max_length_time, 2.5, atol=1e-3)  # reached at the end
    np.testing.assert_allclose(summary.min_length, lengths0)
    np.testing.assert_allclose(summary.long_margin, actuator.max_length - np.sqrt(h2 + 1.9**2))
    np.testing.assert_allclose(summary.short_margin, lengths0 - actuator.min_length)
    speed = z * trajectory.velocity[:, 2] / length
    np.testing.assert_allclose(summary.peak_speed, speed.max(), rtol=1e-9)
    np.testing.assert_allclose(summary.peak_speed_time, trajectory.time[np.argmax(speed)])
    np.testing.assert_allclose(summary.speed_margin, actuator.max_velocity - speed.max())
    force = 1500.0 * (9.80665 + trajectory.acceleration[:, 2]) / (6 * z / length)
    np.testing.assert_allclose(summary.peak_force, force.max(), rtol=1e-9)
    np.testing.assert_allclose(summary.peak_force_time, trajectory.time[np.argmax(force)])
    assert summary.feasible and np.isnan(summary.first_violation_time)
    assert summary.singular_intervals == () and summary.crossings.size == 0
    assert "feasible" in summary.to_text()


def test_first_violation_is_where_the_heave_leaves_the_stroke(platform):
    trajectory = heave(platform, 0.45)
    summary = simulate(platform, trajectory).summary()
    limit = bisect_excursion(axis=2, sign=+1)
    z = trajectory.relative_pose[:, 2]
    expected = trajectory.time[np.argmax(z > limit)]
    assert not summary.feasible
    assert summary.first_violation_time == pytest.approx(expected)
    assert summary.violation_samples == np.count_nonzero(z > limit)
    assert np.all(summary.long_margin < 0)
    assert "NOT feasible" in summary.to_text()


def test_one_sample_outside_the_limits_is_one_sample(platform):
    """The count's noun agrees with it: '1 sample', as '2 samples'."""
    from hexamodel import Trajectory

    time = np.arange(5) * 0.01
    pose = np.zeros((5, 6))
    pose[2, 2] = 0.45  # one sample heaved out of the stroke
    for beyond, words in ((1, "NOT feasible: 1 sample outside the limits, the first at "
                               "0.020 s"),
                          (2, "NOT feasible: 2 samples outside the limits")):
        pose[3, 2] = 0.45 if beyond == 2 else 0.0
        trajectory = Trajectory.from_relative(time, pose, np.zeros_like(pose),
                                              np.zeros_like(pose), platform.neutral_pose)
        summary = simulate(platform, trajectory).summary()
        assert summary.violation_samples == beyond
        assert words in summary.to_text()


def test_the_tables_columns_stay_aligned_past_100_s():
    """A 120 s heave: peaks at 0 s, about 60 s and 120 s. Each table's rows are as long as
    its header and have their '@' one above the other (times past 100 s, printed 5 wide,
    pushed the rest of their row a character right: `cue --duration 180` printed so)."""
    platform = Platform.default()
    end = np.zeros(6)
    end[2] = 0.2
    trajectory = point_to_point(platform.neutral_pose, np.zeros(6), end, 120.0,
                                sample_rate=10.0, hold=0.5)
    summary = simulate(platform, trajectory).summary()
    assert summary.max_length_time.min() > 100 and summary.min_length_time.max() < 10
    lines = summary.to_text().splitlines()
    short = simulate(platform, heave(platform, 0.1)).summary().to_text().splitlines()
    for table, before in ((lines[0:7], short[0:7]), (lines[7:14], short[7:14])):  # legs, joints
        assert len({len(row) for row in table[1:]}) == 1, "\n".join(table)
        ats = {tuple(i for i, c in enumerate(row) if c == "@") for row in table[1:]}
        assert len(ats) == 1, "\n".join(table)
        # the header as much shorter than a row as on a short flight's table
        assert len(table[1]) - len(table[0]) == len(before[1]) - len(before[0])
        assert table[0].split() == before[0].split()


def test_yaw_sweep_through_ninety_degrees_is_flagged_singular(platform):
    end = np.zeros(6)
    end[5] = 2.0
    trajectory = point_to_point(platform.neutral_pose, np.zeros(6), end, 4.0, sample_rate=100.0)
    result = simulate(platform, trajectory)
    summary = result.summary()
    # The default layout is singular at yaw = ±90° (the legs all turn tangential to the
    # circle): det J changes sign there.
    yaw = trajectory.relative_pose[:, 5]
    crossing = np.interp(np.pi / 2, yaw, trajectory.time)
    assert summary.crossings.size == 1
    assert summary.crossings[0] == pytest.approx(crossing, abs=0.01)
    assert any(a <= crossing + 0.01 and crossing - 0.01 <= b
               for a, b in summary.singular_intervals)
    assert summary.max_condition > result.singularity_threshold
    assert not summary.feasible


def test_intervals_of_flags():
    t = np.arange(8.0)
    flags = np.array([1, 1, 0, 0, 1, 0, 1, 1], dtype=bool)
    assert intervals(t, flags) == ((0.0, 1.0), (4.0, 4.0), (6.0, 7.0))
    assert intervals(t, np.zeros(8, bool)) == ()


def test_results_csv_has_the_fmu_output_names_and_the_values(platform, tmp_path):
    result = simulate(platform, heave(platform, 0.45, rate=100.0))
    path = tmp_path / "results.csv"
    result.to_csv(path)
    with path.open() as handle:
        header = next(csv.reader(handle))
    assert tuple(header) == RESULT_COLUMNS
    assert header[1] == "leg.length[1]" and header[-3] == "jacobian.condition"
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, 0], result.time)
    np.testing.assert_allclose(table[:, 1:7], result.lengths, rtol=1e-8)
    np.testing.assert_allclose(table[:, 7:13], result.velocities, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(table[:, 13:19], result.forces, rtol=1e-8)
    np.testing.assert_array_equal(table[:, 20], result.limits_ok)
    np.testing.assert_array_equal(table[:, 21], np.cumsum(~result.limits_ok))
    assert table[-1, 21] == result.summary().violation_samples > 0


def test_summary_needs_a_platform_when_the_result_has_none(platform):
    import dataclasses

    from hexamodel.analysis.summary import summarize

    result = dataclasses.replace(simulate(platform, heave(platform, 0.1, 100.0)), platform=None)
    with pytest.raises(ValueError, match="platform"):
        summarize(result)
    assert summarize(result, platform).feasible
