"""Aircraft motion in the GUI: the session cues it through the core, the washout is tuned in
the tree, and the cue plots show the core's flight model and cues."""

import math
import subprocess
import sys

import numpy as np
import pytest
from cli_support import error_line, main_in_process

from hexamodel import Platform, WashoutParameters, simulate
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.pipeline import MotionCueing
from hexamodel.io.aircraft_files import write_aircraft_motion
from hexamodel_gui.parameter_panel import display_factor

G = 9.80665
STEP = 0.01


def gentle_flight() -> AircraftMotion:
    """A manoeuvre well inside the platform's reach: a surge pulse, a roll oscillation and a
    yaw rate step, on top of gravity (at rest f = (0, 0, -g))."""
    t = np.arange(0.0, 10.0, STEP)
    rng = np.random.default_rng(7)
    force = np.zeros((t.size, 3))
    force[:, 2] = -G
    force[:, 0] += 2.0 * ((t > 1) & (t < 3))
    force[:, 1] += 1.5 * np.sin(1.3 * t + rng.uniform(0, np.pi))
    rate = np.zeros((t.size, 3))
    rate[:, 0] = np.radians(10) * np.sin(2.0 * t)
    rate[:, 2] = np.radians(20) * ((t > 4) & (t < 8))
    return AircraftMotion(t, force, rate)


def aggressive_flight() -> AircraftMotion:
    """More than the platform can give: the safety layer has to act."""
    t = np.arange(0.0, 12.0, STEP)
    force = np.zeros((t.size, 3))
    force[:, 2] = -G + 6 * np.sin(2.1 * t)
    force[:, 0] += 12.0 * ((t > 1) & (t < 3))
    force[:, 1] += 8 * np.sin(1.3 * t)
    rate = np.zeros((t.size, 3))
    rate[:, 0] = np.radians(60) * np.sin(2.0 * t)
    rate[:, 2] = np.radians(120) * ((t > 4) & (t < 8))
    return AircraftMotion(t, force, rate)


def core_cueing(platform, motion, washout=None):
    return MotionCueing(platform, washout, dt=motion.step).run(motion.specific_force,
                                                               motion.angular_rate)


@pytest.fixture
def flight_csv(tmp_path):
    def write(motion, name="flight.csv"):
        path = tmp_path / name
        write_aircraft_motion(path, motion)
        return path
    return write


def test_a_flight_csv_is_played_as_the_cores_motion_cueing_commands(window, flight_csv):
    motion = gentle_flight()
    assert window.load_aircraft_csv(flight_csv(motion))
    session = window.session
    platform = session.platform
    expected = core_cueing(platform, motion)
    np.testing.assert_array_equal(session.aircraft.specific_force, motion.specific_force)
    trajectory = session.trajectory
    np.testing.assert_array_equal(trajectory.time, motion.time)
    np.testing.assert_allclose(trajectory.relative_pose, expected.pose, atol=1e-12)
    np.testing.assert_allclose(trajectory.velocity, expected.velocity, atol=1e-12)
    np.testing.assert_allclose(trajectory.acceleration, expected.acceleration, atol=1e-12)
    np.testing.assert_allclose(trajectory.pose, expected.pose + platform.neutral_pose,
                               atol=1e-12)
    # the rest of the pipeline is the usual one: the legs of the commanded motion
    np.testing.assert_allclose(session.result.forces, simulate(platform, trajectory).forces)
    assert window.transport.trajectories.currentText() == "flight.csv"
    assert window.right.currentWidget() is window.cues


def test_editing_a_washout_gain_changes_the_command_as_the_core_predicts(window, flight_csv):
    motion = gentle_flight()
    window.load_aircraft_csv(flight_csv(motion))
    session = window.session
    before = session.trajectory.relative_pose.copy()
    window.parameters.leaf("washout.gain_x").setValue(0.8)
    assert session.washout.gain_x == 0.8
    expected = core_cueing(session.platform, motion, WashoutParameters(gain_x=0.8))
    assert not expected.limited.any()
    np.testing.assert_allclose(session.trajectory.relative_pose, expected.pose, atol=1e-12)
    # surge is the high-passed, scaled specific force integrated twice: linear in the gain
    np.testing.assert_allclose(session.trajectory.relative_pose[:, 0], 1.6 * before[:, 0],
                               rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(session.result.lengths,
                               session.platform.inverse_kinematics(session.trajectory.pose))
    assert window.parameters.message("washout.gain_x") == ""


@pytest.mark.parametrize(("name", "value"), [
    ("washout.return_x", 0.0),       # no return to neutral (the field stops at the bound)
    ("washout.break_x", 0.0),        # no high-pass
    ("washout.damping_roll", 0.0),   # an undamped high-pass
    ("washout.tilt_limit", math.pi / 2),  # the field's end, 90 deg: the bound is open
])
def test_an_invalid_washout_value_is_refused_with_the_cores_message(window, qtbot, flight_csv,
                                                                    name, value):
    window.load_aircraft_csv(flight_csv(gentle_flight()))
    session = window.session
    washout, trajectory, result = session.washout, session.trajectory, session.result
    with pytest.raises(ValueError) as refusal:
        WashoutParameters.from_parameters({name: value})
    shown = display_factor(name)  # the tree shows angles in degrees
    window.parameters.leaf(name).setValue(value * shown)
    qtbot.waitUntil(lambda: not window.parameters.busy)
    assert session.washout is washout
    assert session.trajectory is trajectory and session.result is result
    assert window.parameters.message(name) == str(refusal.value)
    assert str(refusal.value) in window.parameters.refusal.text()
    assert window.parameters.leaf(name).value() == washout.parameters()[name] * shown


@pytest.mark.parametrize(("content", "named"), [
    ("t,f_x,f_y,f_z,p,q\n0,0,0,-9.8,0,0\n1,0,0,-9.8,0,0\n",
     "header (line 1): missing column 'r'"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,x,-9.8,0,0,0\n",
     "row 2 (line 3), column 'f_y': 'x' is not a number"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n0.05,0,0,-9.8,0,0,0\n",
     "row 3 (line 4), column 't': time 0.05 s is 0.04 s after the previous sample"),
    ("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", "unknown column 'x'"),
])
def test_a_bad_flight_csv_shows_an_error_and_keeps_the_old_trajectory(window, tmp_path,
                                                                       content, named):
    session = window.session
    before, result = session.trajectory, session.result
    path = tmp_path / "bad.csv"
    path.write_text(content)
    assert not window.load_aircraft_csv(path)
    assert named in window.last_error
    assert window.last_error in window.status.text()
    assert session.trajectory is before and session.result is result
    assert session.cueing is None


def test_the_cue_plots_show_the_cores_signals_and_where_the_safety_layer_acted(window,
                                                                              flight_csv):
    motion = aggressive_flight()
    window.load_aircraft_csv(flight_csv(motion))
    expected = core_cueing(window.session.platform, motion)
    assert expected.limited.any() and not expected.limited.all()
    cues = window.cues
    for k, axis in enumerate("xyz"):
        np.testing.assert_allclose(cues.cue_curves[f"f_{axis}"].yData,
                                   expected.cue_specific_force[:, k], atol=1e-12)
        np.testing.assert_array_equal(cues.aircraft_curves[f"f_{axis}"].yData,
                                      motion.specific_force[:, k])
    for k, axis in enumerate("pqr"):
        np.testing.assert_allclose(cues.cue_curves[axis].yData,
                                   np.degrees(expected.cue_angular_rate[:, k]), atol=1e-10)
        np.testing.assert_allclose(cues.aircraft_curves[axis].yData,
                                   np.degrees(motion.angular_rate[:, k]))
    # the shaded spans cover exactly the limited samples
    inside = np.zeros(motion.time.size, dtype=bool)
    for start, end in cues.spans:
        inside |= (motion.time > start) & (motion.time < end)
    np.testing.assert_array_equal(inside, expected.limited)
    # and a mark on the cue where each limited stretch starts
    starts = np.flatnonzero(np.diff(expected.limited.astype(int)) == 1) + 1
    marks = cues.marks["f_y"].getData()
    np.testing.assert_array_equal(marks[0], motion.time[starts])
    np.testing.assert_allclose(marks[1], expected.cue_specific_force[starts, 1], atol=1e-12)
    # and the safety layer kept every leg inside its stroke
    actuator = window.session.platform.actuator
    assert np.all(window.session.result.lengths >= actuator.min_length)
    assert np.all(window.session.result.lengths <= actuator.max_length)


def test_the_cue_cursor_follows_playback(window, flight_csv):
    window.load_aircraft_csv(flight_csv(gentle_flight()))
    session = window.session
    window.playback.loop = False
    window.playback.advance(2.5)
    assert session.time == pytest.approx(2.5, abs=STEP)
    assert window.cues.cursor_time == session.time
    window.cues.timeRequested.emit(7.0)
    assert session.time == pytest.approx(7.0, abs=STEP)
    assert window.cues.cursor_time == session.time == window.plots.cursor_time


def test_washout_values_are_saved_and_loaded_with_the_platform_toml(window, flight_csv,
                                                                    tmp_path):
    motion = gentle_flight()
    window.load_aircraft_csv(flight_csv(motion))
    window.parameters.leaf("washout.break_yaw").setValue(1.4)
    window.parameters.leaf("payload.mass").setValue(1200.0)
    path = tmp_path / "cueing.toml"
    assert window.save_config(path)
    saved = window.session.washout
    assert WashoutParameters.from_file(path) == saved  # the core reads the [washout] table
    assert Platform.from_file(path) == window.session.platform
    window.reset_platform()
    assert window.session.washout == WashoutParameters()
    assert window.parameters.leaf("washout.break_yaw").value() == WashoutParameters().break_yaw
    assert window.open_config(path)
    assert window.session.washout == saved
    assert window.parameters.leaf("washout.break_yaw").value() == 1.4
    expected = core_cueing(window.session.platform, motion, saved)
    np.testing.assert_allclose(window.session.trajectory.relative_pose, expected.pose,
                               atol=1e-12)


def test_the_jsbsim_source_flies_a_short_segment_off_the_ui_thread(window, qtbot):
    pytest.importorskip("jsbsim")
    from hexamodel.io.jsbsim import fly

    before = window.session.trajectory
    assert window.fly_jsbsim("ah1s_flight_test", None, 3.0)
    assert window.flight_pending and window.session.trajectory is before
    qtbot.waitUntil(lambda: not window.flight_pending, timeout=30000)
    assert window.last_error == ""
    assert window.flight.progress.value() == 1000  # the bar followed the flight to its end
    session = window.session
    flown = fly("ah1s_flight_test", 3.0, 0.01).motion
    np.testing.assert_array_equal(session.aircraft.time, flown.time)
    np.testing.assert_array_equal(session.aircraft.specific_force, flown.specific_force)
    expected = core_cueing(session.platform, flown)
    np.testing.assert_allclose(session.trajectory.relative_pose, expected.pose, atol=1e-12)
    assert "JSBSim ah1s_flight_test" in window.transport.trajectories.currentText()


def test_a_jsbsim_flight_can_be_cancelled_and_a_bad_script_is_reported(window, qtbot):
    pytest.importorskip("jsbsim")
    before = window.session.trajectory
    window.fly_jsbsim("ah1s_flight_test", 1, 600.0)
    assert window.flight.isVisibleTo(window) and window.flight.cancel.isEnabled()
    window.flight.cancel.click()  # the flight stops at its next progress report
    assert not window.flight_pending
    assert window.session.trajectory is before
    window.fly_jsbsim("no_such_script", None, 3.0)
    qtbot.waitUntil(lambda: not window.flight_pending, timeout=30000)
    assert "no_such_script" in window.last_error
    assert window.session.trajectory is before


def test_the_command_line_opens_a_cueing_session(child_env, tmp_path, monkeypatch,
                                                  capfd):
    path = tmp_path / "flight.csv"
    write_aircraft_motion(path, gentle_flight())
    shot = tmp_path / "shot.png"
    run = subprocess.run([sys.executable, "-m", "hexamodel", "gui", "--aircraft", str(path),
                          "--screenshot", str(shot)],
                         env=child_env(QT_QPA_PLATFORM="offscreen"), capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert shot.stat().st_size > 10000
    # refused before any window is built: the command's main in this process
    shot.unlink()
    run = main_in_process(["gui", "--aircraft", tmp_path / "missing.csv", "--screenshot", shot],
                          None, monkeypatch, capfd)
    assert "no such file" in error_line(run) and not shot.exists()
    run = main_in_process(["gui", "--aircraft", path, "--trajectory", "hover_sequence"], None,
                          monkeypatch, capfd)
    assert "give one of them" in error_line(run)


def test_results_export_of_a_flight_carries_the_aircraft_motion_commands_and_cues(window,
                                                                                  flight_csv,
                                                                                  tmp_path):
    motion = gentle_flight()
    assert window.load_aircraft_csv(flight_csv(motion))
    path = tmp_path / "flight_results.csv"
    assert window.export_results(path)
    table = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    expected = core_cueing(window.session.platform, motion)
    np.testing.assert_allclose(table["aircraft.f_x"], motion.specific_force[:, 0], rtol=1e-8)
    np.testing.assert_allclose(table["aircraft.r"], motion.angular_rate[:, 2], rtol=1e-8,
                               atol=1e-12)
    for k, axis in enumerate(("x", "y", "z", "roll", "pitch", "yaw")):
        np.testing.assert_allclose(table[f"command.{axis}"], expected.pose[:, k], rtol=1e-8,
                                   atol=1e-12)
    np.testing.assert_allclose(table["cue.f_z"], expected.cue_specific_force[:, 2], rtol=1e-8)
    np.testing.assert_array_equal(table["cueing.limited"].astype(bool), expected.limited)
    np.testing.assert_allclose(table["leg.force[1]"], window.session.result.forces[:, 0],
                               rtol=1e-8)
