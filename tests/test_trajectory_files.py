"""Trajectory CSV files: round trips, numerical derivatives, and every kind of bad file."""

import numpy as np
import pytest

from hexamodel import Platform
from hexamodel.errors import UnknownTrajectory
from hexamodel.io.trajectory_files import load_trajectory, read_trajectory, write_trajectory
from hexamodel.trajectories.manoeuvres import manoeuvre

NEUTRAL = np.array([0.0, 0.0, 1.6, 0.0, 0.0, 0.0])
HEADER = "t,x,y,z,roll,pitch,yaw"


def write(tmp_path, text, name="trajectory.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip_keeps_every_double(tmp_path):
    trajectory = manoeuvre("cyclic_roll_doublet", sample_rate=50.0)
    path = tmp_path / "roll.csv"
    write_trajectory(trajectory, path)
    back = read_trajectory(path, trajectory.neutral_pose)
    assert back.name == "roll"
    for name in ("time", "pose", "velocity", "acceleration"):
        np.testing.assert_array_equal(getattr(back, name), getattr(trajectory, name))


def test_file_without_derivatives_gets_smoothed_numerical_ones(tmp_path):
    t = np.arange(0.0, 6.0, 0.01)
    omega = 2 * np.pi * 0.5
    relative = np.zeros((t.size, 6))
    relative[:, 0] = 0.1 * np.sin(omega * t)
    relative[:, 5] = 0.2 * np.cos(omega * t)
    rows = "\n".join(",".join(f"{v:.12g}" for v in [ti, *pose]) for ti, pose in
                     zip(t, relative, strict=True))
    path = write(tmp_path, f"{HEADER}\n{rows}\n")
    trajectory = read_trajectory(path, NEUTRAL)
    np.testing.assert_allclose(trajectory.pose, relative + NEUTRAL)
    np.testing.assert_allclose(trajectory.velocity[:, 0], 0.1 * omega * np.cos(omega * t),
                               atol=1e-3 * 0.1 * omega)
    np.testing.assert_allclose(trajectory.acceleration[:, 5],
                               -0.2 * omega**2 * np.cos(omega * t), atol=1e-2 * 0.2 * omega**2)


def test_given_velocities_are_kept_and_accelerations_estimated(tmp_path):
    t = np.arange(0.0, 2.0, 0.01)
    path = tmp_path / "v.csv"
    table = np.column_stack([t, t**2 * 0.01, *np.zeros((5, t.size)), 0.02 * t,
                             *np.zeros((5, t.size))])
    np.savetxt(path, table, delimiter=",", comments="",
               header=HEADER + ",vx,vy,vz,vroll,vpitch,vyaw")
    trajectory = read_trajectory(path, NEUTRAL)
    np.testing.assert_allclose(trajectory.velocity[:, 0], 0.02 * t)
    np.testing.assert_allclose(trajectory.acceleration[:, 0], 0.02, atol=1e-9)


def test_comments_blank_lines_and_spaces_are_allowed(tmp_path):
    path = write(tmp_path, "# a comment\n t , x,y,z,roll,pitch,yaw\n0, 0,0,0,0,0,0\n\n"
                 "0.5,0,0,0,0,0,0\n1,0,0,0,0,0,0\n1.5,0,0,0,0,0,0\n2,0,0,0,0,0,0\n")
    assert len(read_trajectory(path, NEUTRAL)) == 5


GOOD_ROWS = "".join(f"{0.1 * k:g},0,0,0,0,0,0\n" for k in range(6))


@pytest.mark.parametrize("text, pattern", [
    ("t,x,y,z,roll,yaw\n0,0,0,0,0,0\n", r"header \(line 1\): missing column 'pitch'"),
    ("t,x,y,z,roll,pitch,yaw,heave\n", r"header \(line 1\): unknown column 'heave'"),
    ("t,x,y,z,roll,pitch,yaw,vx\n" + "0,0,0,0,0,0,0,0\n" * 2,
     r"header \(line 1\): missing column 'vy'"),
    ("t,x,y,z,roll,pitch,yaw,x\n", r"header \(line 1\): column 'x' appears twice"),
    (HEADER + "\n" + GOOD_ROWS + "0.6,0,0,abc,0,0,0\n", r"row 7 \(line 8\), column 'z': 'abc'"),
    (HEADER + "\n" + GOOD_ROWS + "0.6,0,0,0,0,nan,0\n",
     r"row 7 \(line 8\), column 'pitch': 'nan' is not finite"),
    (HEADER + "\n" + GOOD_ROWS + "0.6,0,0,0,0,0,inf\n",
     r"row 7 \(line 8\), column 'yaw': .*not finite"),
    (HEADER + "\n" + GOOD_ROWS + "0.5,0,0,0,0,0,0\n",
     r"row 7 \(line 8\), column 't': .*does not increase"),
    (HEADER + "\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n",
     r"row 2 \(line 3\), column 't': .*does not increase"),
    (HEADER + "\n" + GOOD_ROWS + "0.6,0,0,0,0,0\n", r"row 7 \(line 8\): 6 values.*'yaw'"),
    (HEADER + "\n" + GOOD_ROWS + "0.6,0,0,,0,0,0\n",
     r"row 7 \(line 8\), column 'z': '' is not a number"),
    ("", "empty file"),
    (HEADER + "\n0,0,0,0,0,0,0\n", "at least 2 rows"),
])
def test_bad_file_is_refused_naming_column_and_row(tmp_path, text, pattern):
    path = write(tmp_path, text)
    with pytest.raises(ValueError, match=pattern) as error:
        read_trajectory(path, NEUTRAL)
    assert str(path) in str(error.value)


def test_load_trajectory_resolves_names_and_files(tmp_path):
    platform = Platform.default()
    assert load_trajectory("pedal_turn", platform).name == "pedal_turn"
    path = tmp_path / "mine.csv"
    write_trajectory(manoeuvre("pedal_turn", platform), path)
    assert load_trajectory(str(path), platform).name == "mine"
    with pytest.raises(UnknownTrajectory, match="no such trajectory file") as refused:
        load_trajectory(str(tmp_path / "absent.csv"), platform)
    assert refused.value.spec == str(tmp_path / "absent.csv")
    with pytest.raises(UnknownTrajectory, match="neither a built-in manoeuvre") as refused:
        load_trajectory("barrel_roll", platform)
    assert refused.value.spec == "barrel_roll"


def test_an_aircraft_motion_file_is_named_as_such_with_the_columns_expected(tmp_path):
    """A file of specific force and angular rate (what cue --motion reads) given as a
    trajectory: the error names a trajectory's columns and the file's, and says what it is
    (it said only: unknown column 'f_x')."""
    from hexamodel.errors import AircraftMotionGiven

    path = tmp_path / "flight.csv"
    path.write_text("# a flight\nt,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n")
    with pytest.raises(AircraftMotionGiven) as caught:
        read_trajectory(path, np.zeros(6))
    assert str(caught.value) == (
        f"{path}: header (line 2): expected the columns t, x, y, z, roll, pitch, yaw "
        "(optionally vx ... vyaw, ax ... ayaw), got t, f_x, f_y, f_z, p, q, r: aircraft "
        "motion (read by hexamodel.io.aircraft_files.read_aircraft_motion)")
    assert isinstance(caught.value, ValueError)
    # some of a trajectory's columns with one of motion's: the unknown column, as before
    path.write_text("t,x,f_x\n0,0,0\n")
    with pytest.raises(ValueError, match="unknown column 'f_x'; known: t, x, y") as caught:
        read_trajectory(path, np.zeros(6))
    assert not isinstance(caught.value, AircraftMotionGiven)
