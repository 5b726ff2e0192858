"""Files the window reads and writes: trajectories, configurations, results and pictures."""

import numpy as np
import pytest
from PySide6.QtGui import QImage

from hexamodel import Platform, simulate


def write_csv(path, time, relative_pose):
    header = "t,x,y,z,roll,pitch,yaw"
    np.savetxt(path, np.column_stack([time, relative_pose]), delimiter=",", header=header,
               comments="")


def test_a_good_csv_is_played_about_the_neutral_pose(window, tmp_path):
    platform = window.session.platform
    time = np.arange(0, 5.0, 0.01)
    relative = np.zeros((time.size, 6))
    relative[:, 2] = 0.1 * np.sin(time)
    path = tmp_path / "heave.csv"
    write_csv(path, time, relative)
    assert window.load_csv(path)
    trajectory = window.session.trajectory
    np.testing.assert_allclose(trajectory.pose, relative + platform.neutral_pose)
    np.testing.assert_allclose(window.session.result.lengths,
                               platform.inverse_kinematics(trajectory.pose))
    assert window.transport.trajectories.currentText() == "heave.csv"


@pytest.mark.parametrize(("content", "named"), [
    ("t,x,y,z,roll,pitch\n0,0,0,0,0,0\n1,0,0,0,0,0\n", "yaw"),
    ("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,zero,0,0,0,0\n", "'y'"),
    ("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n", "time"),
])
def test_a_bad_csv_shows_an_error_and_keeps_the_old_trajectory(window, tmp_path, content,
                                                               named):
    before = window.session.trajectory
    result = window.session.result
    path = tmp_path / "bad.csv"
    path.write_text(content)
    assert not window.load_csv(path)
    assert named in window.last_error
    assert window.last_error in window.status.text()
    assert window.session.trajectory is before
    assert window.session.result is result


def test_results_export_reads_back(window, tmp_path):
    window.parameters.leaf("payload.mass").setValue(1300.0)
    path = tmp_path / "results.csv"
    assert window.export_results(path)
    table = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    result = window.session.result
    np.testing.assert_allclose(table["t"], result.time, atol=1e-6)
    for leg in range(6):
        np.testing.assert_allclose(table[f"leg.force[{leg + 1}]"], result.forces[:, leg],
                                   rtol=1e-8)
        np.testing.assert_allclose(table[f"leg.length[{leg + 1}]"], result.lengths[:, leg],
                                   rtol=1e-8)
    np.testing.assert_array_equal(table["limits.ok"].astype(bool), result.limits_ok)
    # an independent check: the file's forces are the core's for a 1300 kg payload
    expected = simulate(Platform.default().replace(**{"payload.mass": 1300.0}),
                        window.session.trajectory)
    np.testing.assert_allclose(table["leg.force[1]"], expected.forces[:, 0], rtol=1e-8)


def test_plots_export_writes_a_picture(window, tmp_path):
    path = tmp_path / "plots.png"
    assert window.export_plots(path)
    image = QImage(str(path))
    assert not image.isNull()
    assert image.width() > 300 and image.height() > 300
    pixels = np.array([image.pixel(x, y) for x in range(0, image.width(), 7)
                       for y in range(0, image.height(), 7)])
    assert len(np.unique(pixels)) > 20


def test_configuration_save_and_open_round_trip(window, tmp_path):
    window.parameters.leaf("payload.com_x").setValue(0.2)
    edited = window.session.platform
    path = tmp_path / "platform.toml"
    assert window.save_config(path)
    window.reset_platform()
    assert window.session.platform == Platform.default()
    assert window.open_config(path)
    assert window.session.platform == edited
    assert window.parameters.leaf("payload.com_x").value() == 0.2


def test_a_bad_configuration_is_refused_and_keeps_the_platform(window, tmp_path):
    before = window.session.platform
    path = tmp_path / "bad.toml"
    path.write_text("[payload]\nmass = -3.0\n")
    assert not window.open_config(path)
    assert "payload.mass" in window.last_error
    assert window.session.platform is before


def test_the_trajectory_follows_a_new_neutral_height(window):
    session = window.session
    relative = session.trajectory.relative_pose.copy()
    window.parameters.leaf("neutral_height").setValue(1.65)
    np.testing.assert_allclose(session.trajectory.relative_pose, relative, atol=1e-12)
    assert session.trajectory.neutral_pose[2] == 1.65
    # An edit that leaves the neutral pose keeps the trajectory (not rebuilt), and the new
    # platform is simulated on it; another neutral height rebuilds it again.
    kept = session.trajectory
    window.parameters.leaf("payload.mass").setValue(1234.0)
    assert session.trajectory is kept and session.result.trajectory is kept
    assert session.result.forces.tolist() == simulate(session.platform, kept).forces.tolist()
    window.parameters.leaf("neutral_height").setValue(1.6)
    assert session.trajectory is not kept and session.trajectory.neutral_pose[2] == 1.6
    np.testing.assert_allclose(session.trajectory.relative_pose, relative, atol=1e-12)



def test_a_platform_with_explicit_joints_greys_out_the_seed_layout(window, tmp_path):
    from hexamodel import JointGeometry

    default = Platform.default()
    joints = Platform(JointGeometry(default.base_joints, default.platform_joints),
                      default.payload, default.actuator, default.neutral_height,
                      default.gravity)
    path = tmp_path / "joints.toml"
    joints.to_file(path)
    assert window.open_config(path)
    panel = window.parameters
    assert not panel.leaf("base.radius").opts["enabled"]
    assert "explicit" in panel.message("base.radius")
    assert not panel.leaf("base.joint_circle_radius").opts["enabled"]  # nothing to derive from
    # the rest is still edited through the core
    panel.leaf("payload.mass").setValue(1200.0)
    expected = simulate(joints.replace(**{"payload.mass": 1200.0}), window.session.trajectory)
    np.testing.assert_array_equal(window.session.result.forces, expected.forces)
