"""The Motion cues tab: the perceived signals and the perception score (the core's
``perceive`` and ``score_cues``) of the classical washout, the tuned classical washout and the
MPC side by side; the MPC's modes, run on a worker with progress, replaced, cancelled, its
fallbacks counted and shaded; the tuned set shipped, opened from a tune folder, and the
warning when the platform is not the one it was tuned for."""

import dataclasses
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PySide6.QtCore import Qt

from hexamodel import MotionCueing, Platform, WashoutParameters
from hexamodel.cueing import mpc_reference
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.mpc import MpcCueing, MpcParameters
from hexamodel.cueing.perception import AXES, perceive, score_cues
from hexamodel.io.aircraft_files import write_aircraft_motion
from hexamodel_gui import tuned

from .conftest import require
from .test_cueing import STEP, G, core_cueing, gentle_flight
from .test_legibility import assert_cells_fit

MEASURES = ("RMS error", "correlation", "delay [s]", "false cue [s]")


def short_flight(seconds: float = 1.5) -> AircraftMotion:
    motion = gentle_flight()
    n = int(round(seconds / STEP))
    return AircraftMotion(motion.time[:n], motion.specific_force[:n], motion.angular_rate[:n])


@pytest.fixture
def flight(window, tmp_path):
    def load(motion):
        path = tmp_path / "flight.csv"
        write_aircraft_motion(path, motion)
        assert window.load_aircraft_csv(path)
        return window.session.aircraft
    return load


def offline(**changes) -> MpcParameters:
    """What the GUI runs, built here from the core's defaults (not by the GUI's code)."""
    return dataclasses.replace(MpcParameters(), budget=None, compiled=True, **changes)


def independent_mpc(session, motion, mpc):
    return MpcCueing(session.platform, session.washout, dt=motion.step, mpc=mpc).run(
        motion.specific_force, motion.angular_rate)


def shipped_washout() -> WashoutParameters:
    """The shipped set as the core reads the file (its pilot station and stroke margin are
    the default washout's, which the default platform's window uses)."""
    return WashoutParameters.from_file(tuned.SHIPPED)


def expected_scores(motion, cueings: dict) -> dict:
    aircraft = perceive(motion.specific_force, motion.angular_rate, STEP, G)
    return {name: score_cues(aircraft, perceive(c.cue_specific_force, c.cue_angular_rate,
                                                STEP, G), STEP)
            for name, c in cueings.items()}


def assert_table_shows(table, expected: dict) -> None:
    """Per measure one row per algorithm, in order, with the numbers of ``expected``."""
    names = list(expected)
    assert table.table.rowCount() == 4 * len(names)
    assert table.table.columnCount() == 9  # measure, algorithm, six axes, total
    for k, measure in enumerate(MEASURES):
        for i, name in enumerate(names):
            row = k * len(names) + i
            assert table.cell(row, 0) == (measure if i == 0 else "")
            assert table.cell(row, 1) == name
            score = expected[name]
            for c, axis in enumerate(AXES, start=2):
                a = score.axes[axis]
                value = (a.rms, a.correlation, a.delay_s, a.false_cue_s)[k]
                if k == 0 and not axis.startswith("f_"):
                    value = np.degrees(value)
                form = ("{:.3f}", "{:+.2f}", "{:+.2f}", "{:.1f}")[k]
                shown = "n/a" if np.isnan(value) else form.format(value)  # a delay of no signal
                assert table.cell(row, c) == shown, (name, measure, axis)
            assert table.cell(row, 8) == (f"{score.total:.3f}" if k == 0 else "")


def test_the_perceived_signals_and_both_washouts_scores_are_the_cores(window, flight):
    motion = flight(gentle_flight())
    cueing = core_cueing(window.session.platform, motion)
    aircraft = perceive(motion.specific_force, motion.angular_rate, STEP, G)
    cue = perceive(cueing.cue_specific_force, cueing.cue_angular_rate, STEP, G)
    cues = window.cues
    for k, axis in enumerate("xyz"):
        np.testing.assert_allclose(cues.perceived_aircraft_curves[f"f_{axis}"].yData,
                                   aircraft.specific_force[:, k], atol=1e-12)
        np.testing.assert_allclose(cues.perceived_cue_curves[f"f_{axis}"].yData,
                                   cue.specific_force[:, k], atol=1e-9)
    for k, axis in enumerate("pqr"):
        np.testing.assert_allclose(cues.perceived_cue_curves[axis].yData,
                                   np.degrees(cue.angular_rate[:, k]), atol=1e-9)
    # the classical washout (the platform's) and the shipped tuned set, side by side
    tuned_cueing = MotionCueing(window.session.platform, shipped_washout(),
                                dt=motion.step).run(motion.specific_force, motion.angular_rate)
    expected = expected_scores(motion, {"classical": cueing, "tuned classical": tuned_cueing})
    assert expected["classical"].total != pytest.approx(expected["tuned classical"].total)
    assert_table_shows(cues.scores, expected)
    assert "tuned classical: shipped set (AH-1S variants 1 and 2" in cues.scores.verdict.text()
    headers = [cues.scores.table.horizontalHeaderItem(c).text() for c in range(9)]
    assert headers[2] == "f_x\n[m/s²]" and headers[7] == "r\n[deg/s]"
    assert not cues.tuned_warning.isVisibleTo(window)  # the platform is the one tuned for
    # a washout edit scores the new cues; the tuned set's cues stay as they were
    window.parameters.leaf("washout.gain_yaw").setValue(0.2)
    assert cues.score["classical"].total != pytest.approx(expected["classical"].total)
    assert cues.score["tuned classical"].total == pytest.approx(
        expected["tuned classical"].total, rel=1e-12)


def test_the_score_table_says_n_a_for_what_is_not_defined():
    """A flight in the pitch plane, cued by the core's washout: sway, roll and yaw move
    neither aircraft nor cue, so their correlation and delay are not defined (the table
    showed a correlation of +0.00 for them); pitch, felt and cued, has both."""
    from hexamodel_gui.cue_plots import score_table

    t = np.arange(800) * STEP
    motion = AircraftMotion(t, np.column_stack([2 * np.sin(t), 0 * t, -G + np.sin(2 * t)]),
                            np.column_stack([0 * t, 0.1 * np.sin(t), 0 * t]))
    cueing = core_cueing(Platform.default(), motion)
    score = expected_scores(motion, {"classical": cueing})["classical"]
    table = score_table({"classical": score})
    rows = {row[0]: dict(zip(AXES, row[2:8], strict=True)) for row in table.rows}
    for measure in ("correlation", "delay [s]"):
        assert {axis for axis, cell in rows[measure].items() if cell == "n/a"} == {"f_y", "p",
                                                                                  "r"}
    assert rows["correlation"]["q"] == f"{score.axes['q'].correlation:+.2f}"


def test_a_platform_edit_says_the_tuned_set_is_for_another_platform(window, flight):
    flight(short_flight(0.5))
    cues = window.cues
    assert not cues.tuned_warning.isVisibleTo(window)
    window.parameters.leaf("payload.mass").setValue(1800.0)
    assert cues.tuned_warning.isVisibleTo(window)
    assert "tuned for another platform" in cues.tuned_warning.text()
    assert "payload.mass" in cues.tuned_warning.text()
    assert "hexamodel tune" in cues.tuned_warning.toolTip()  # how the set was made
    # its score is of the set on this platform: the core's safety layer and legs
    window.reset_platform()
    assert not cues.tuned_warning.isVisibleTo(window)


def test_the_shipped_set_is_a_tuned_set_for_the_default_platform_and_says_how_it_was_made():
    shipped = tuned.shipped()
    assert shipped.differences(Platform.default()) == []
    assert shipped.washout != WashoutParameters()
    header = shipped.description
    for part in ("hexamodel tune --jsbsim ah1s_flight_test:1 ah1s_flight_test:2",
                 "--trials 40", "--seed 1", "40 trials (36 feasible), seed 1"):
        assert part in header
    # the simulator's own parameters come from the platform's washout, the rest is tuned
    moved = WashoutParameters(pilot_x=0.3, stroke_margin=0.02, gain_x=0.2)
    on = shipped.on(moved)
    assert (on.pilot_x, on.stroke_margin) == (0.3, 0.02)
    assert on.gain_x == shipped.washout.gain_x != moved.gain_x


def test_open_tuned_washout_scores_a_tune_folders_set(window, flight, tmp_path):
    require("optuna", "tune")
    from hexamodel.analysis import cluster, tuning

    motion = flight(short_flight(1.0))
    # a real (tiny) tuning run, saved as hexamodel tune saves it
    start = WashoutParameters()
    problem = tuning.TuningProblem(window.session.platform, start,
                                   tuning.default_variables(start),
                                   (tuning.Flight("short", motion),))
    result = tuning.optimise(problem, cluster.SerialEvaluator(problem),
                             tuning.SearchOptions(trials=3, seed=1, batch=1, startup=1))
    folder = tmp_path / "tune-run"
    result.save(folder, plot=False)
    assert window.open_tuned_washout(folder)
    cues = window.cues
    expected = expected_scores(motion, {
        "classical": core_cueing(window.session.platform, motion),
        "tuned classical": MotionCueing(window.session.platform, result.tuned,
                                        dt=motion.step).run(motion.specific_force,
                                                            motion.angular_rate)})
    assert_table_shows(cues.scores, expected)
    tip = cues.scores.table.item(1, 1).toolTip()
    assert str(folder) in tip and "3 trials" in tip and "seed 1" in tip
    assert "tuned classical: tune-run (hexamodel tune)" in cues.scores.verdict.text()
    # its platform TOML works as well; a tuning of the MPC is refused, saying why
    assert window.open_tuned_washout(folder / "tuned.toml")
    mpc_run = tmp_path / "mpc-run"
    shutil.copytree(folder, mpc_run)
    report = json.loads((mpc_run / "comparison.json").read_text())
    (mpc_run / "comparison.json").write_text(json.dumps({**report, "algorithm": "mpc"}))
    assert not window.open_tuned_washout(mpc_run)
    assert "tuning of the mpc cueing" in window.last_error
    assert not window.open_tuned_washout(tmp_path / "nothing")
    assert window.tuned.label == "tune-run (hexamodel tune)"  # the last good one stays


def test_the_mpc_runs_in_the_chosen_mode_beside_both_washouts(window, flight, qtbot):
    require("casadi", "mpc")
    motion = flight(short_flight())
    session = window.session
    classical = session.cueing
    cues = window.cues
    assert cues.algorithm_key == "classical" and cues.mpc_mode == ("decay", "perceived")
    tip = Qt.ItemDataRole.ToolTipRole
    for box in (cues.algorithm, cues.prediction, cues.tracking):  # every choice explained
        assert box.toolTip() and all(box.itemData(i, tip) for i in range(box.count()))
    # every prediction the core has is offered, and nothing else
    offered = [cues.prediction.itemData(i) for i in range(cues.prediction.count())]
    assert sorted(offered) == sorted(mpc_reference.PREDICTIONS)
    cues.prediction.setCurrentIndex(cues.prediction.findData("hold"))
    cues.tracking.setCurrentIndex(cues.tracking.findData("physical"))
    assert not window.mpc_pending  # the classical washout is played: no MPC is run
    stages = []
    cues.mpc.jobs.stage.connect(stages.append)
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        cues.algorithm.setCurrentIndex(1)
        assert window.mpc_pending
        assert session.cueing is classical  # the classical washout plays meanwhile
        qtbot.waitUntil(lambda: cues.mpc.progress.isVisible())
    assert stages[0].startswith("building the solver") and stages[-1] == "solving…"
    qtbot.waitUntil(lambda: session.cueing is not classical, timeout=5000)
    # the mode reached MpcParameters: the played command is the core's MPC in that mode...
    expected = independent_mpc(session, motion, offline(prediction="hold",
                                                        tracking="physical"))
    played = session.cueing
    np.testing.assert_allclose(played.pose, expected.pose, atol=1e-9)
    np.testing.assert_allclose(session.trajectory.relative_pose, expected.pose, atol=1e-9)
    # ... which differs from the other modes' (so neither choice was lost on the way)
    for other in (offline(), offline(prediction="hold"), offline(tracking="physical")):
        assert np.abs(independent_mpc(session, motion, other).pose - expected.pose).max() \
            > 1e-4, other
    assert session.classical_cueing is classical
    # three algorithms side by side, each scored as the core scores its cues
    tuned_cueing = MotionCueing(session.platform, shipped_washout(), dt=motion.step).run(
        motion.specific_force, motion.angular_rate)
    scores = expected_scores(motion, {"classical": classical, "tuned classical": tuned_cueing,
                                      "MPC (hold, physical)": expected})
    assert_table_shows(cues.scores, scores)
    assert_cells_fit(cues.scores.table)
    grid = cues.scores.table
    for row in range(grid.rowCount()):  # all twelve rows in view
        assert grid.visualItemRect(grid.item(row, 0)).bottom() <= grid.viewport().height()
    assert f"no sample of {len(motion.time)} fell back" in cues.scores.verdict.text()
    assert "Playing the command of the MPC (hold, physical)" in cues.info.text()
    np.testing.assert_allclose(cues.cue_curves["f_x"].yData, expected.cue_specific_force[:, 0],
                               atol=1e-9)
    # back to the classical washout: its command, at once; the MPC's score stays shown
    cues.algorithm.setCurrentIndex(0)
    assert session.cueing is classical
    assert set(cues.score) == {"classical", "tuned classical", "MPC (hold, physical)"}
    # and to the MPC again: the result is kept for this configuration and mode
    cues.algorithm.setCurrentIndex(1)
    assert session.cueing is played and not window.mpc_pending


def test_the_mpc_runs_with_the_parameters_it_was_given(window, flight, qtbot):
    # hexamodel gui --mpc FILE.toml: the window's mpc_base, under the tab's mode
    require("casadi", "mpc")
    motion = flight(short_flight(1.0))
    session = window.session
    window.mpc_base = MpcParameters(weight_jerk=1.5, budget=0.0)  # the budget is the GUI's
    with qtbot.waitSignal(window.cues.mpc.computed, timeout=60000):
        window.cues.algorithm.setCurrentIndex(1)
    qtbot.waitUntil(lambda: session.cueing is not session.classical_cueing, timeout=5000)
    expected = independent_mpc(session, motion, offline(weight_jerk=1.5))
    np.testing.assert_allclose(session.cueing.pose, expected.pose, atol=1e-9)
    assert np.abs(independent_mpc(session, motion, offline()).pose - expected.pose).max() > 1e-4
    # the file's field is named where the MPC is (its budget is the GUI's: not named)
    label = "MPC (decay, perceived; weight_jerk=1.5)"
    assert set(window.cues.score) == {"classical", "tuned classical", label}
    assert f"Playing the command of the {label}" in window.cues.info.text()


def test_the_mpcs_label_names_the_fields_not_the_cores_defaults():
    from hexamodel_gui.mpc_runner import describe

    assert describe(MpcParameters(budget=0.0, compiled=True)) == "MPC (decay, perceived)"
    assert describe(MpcParameters(prediction="hold", horizon=8)) == (
        "MPC (hold, perceived; horizon=8)")
    assert describe(MpcParameters(horizon=8, step=0.1, weight_jerk=1.0, backoff=0.0)) == (
        "MPC (decay, perceived; horizon=8, step=0.1, +2 more)")


def test_a_change_while_the_mpc_runs_replaces_it_and_cancel_stops_it(window, flight, qtbot):
    require("casadi", "mpc")
    motion = flight(short_flight(1.0))
    session = window.session
    cues = window.cues
    cues.algorithm.setCurrentIndex(1)
    # (waitUntil returns without running the event loop after its check: the run cannot
    # have been delivered before the change below, which retires it)
    qtbot.waitUntil(lambda: cues.mpc.worker is not None, timeout=5000)
    first = cues.mpc.worker
    # a new mode while it runs: the run is replaced, and what it finds is dropped
    cues.prediction.setCurrentIndex(cues.prediction.findData("preview"))
    assert cues.mpc.worker is None and cues.mpc.pending
    assert cues.mpc.running_parameters.prediction == "preview"
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        pass
    qtbot.waitUntil(lambda: session.cueing is not session.classical_cueing, timeout=5000)
    assert cues.mpc.worker is not first
    preview = window.mpc_parameters
    assert preview.prediction == "preview"
    np.testing.assert_allclose(session.cueing.pose, independent_mpc(
        session, motion, offline(prediction="preview")).pose, atol=1e-9)
    assert cues.mpc.result_for(motion, session.platform, session.washout,
                               dataclasses.replace(preview, prediction="decay")) is None
    # an edit while it runs: the same
    window.parameters.leaf("washout.gain_x").setValue(0.4)
    assert session.cueing is session.classical_cueing  # played at once
    qtbot.waitUntil(lambda: cues.mpc.worker is not None, timeout=5000)
    window.parameters.leaf("washout.stroke_margin").setValue(0.02)
    assert cues.mpc.worker is None and cues.mpc.pending
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        pass
    qtbot.waitUntil(lambda: session.cueing is not session.classical_cueing, timeout=5000)
    assert session.washout.stroke_margin == 0.02
    assert cues.mpc.result_for(session.aircraft, session.platform, session.washout,
                               preview) is session.cueing
    np.testing.assert_allclose(session.cueing.pose, independent_mpc(
        session, motion, offline(prediction="preview")).pose, atol=1e-9)
    # cancel
    window.parameters.leaf("washout.gain_x").setValue(0.45)
    qtbot.waitUntil(lambda: cues.mpc.worker is not None, timeout=5000)
    cues.mpc.cancel.click()
    assert not window.mpc_pending and "cancelled" in cues.mpc.label.text()
    assert session.cueing is session.classical_cueing
    assert "MPC (preview, perceived): not computed yet" in cues.scores.verdict.text()


def test_the_mpcs_fallbacks_are_counted_and_shaded(window, flight, qtbot, monkeypatch):
    require("casadi", "mpc")
    from hexamodel_gui import window as window_module
    from hexamodel_gui.cue_plots import limited_spans

    # an iteration cap the QP solver meets at rest but not once the motion is under way:
    # real failures, so every kind of fallback (plan held, blend, classical) occurs
    capped = {"max_iterations": 8, "fallback_hold": 0.03, "fallback_blend": 0.1}
    real = window_module.gui_parameters
    monkeypatch.setattr(window_module, "gui_parameters",
                        lambda *a, **k: dataclasses.replace(real(*a, **k), **capped))
    motion = flight(short_flight())
    cues = window.cues
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        cues.algorithm.setCurrentIndex(1)
    qtbot.waitUntil(lambda: window.session.cueing is not window.session.classical_cueing,
                    timeout=5000)
    expected = independent_mpc(window.session, motion, offline(**capped))
    fell = int(np.count_nonzero(expected.fallback))
    blended = int(np.count_nonzero((expected.blend > 0) & (expected.blend < 1)))
    classical = int(np.count_nonzero(expected.blend == 1))
    assert fell > 0 and blended > 0  # the test shows something
    total = len(motion.time)
    text = (f"{fell} of {total} samples fell back ({100 * fell / total:.1f} %: "
            f"{fell - blended - classical} on the previous plan, {blended} blended, "
            f"{classical} classical)")
    assert text in cues.scores.verdict.text() and text in cues.mpc.label.text()
    assert cues.fallback_spans == limited_spans(motion.time, expected.fallback)
    assert cues.fallback_spans  # shaded on the plots
    cues.algorithm.setCurrentIndex(0)  # the classical washout never falls back
    assert cues.fallback_spans == []


#: A window whose MPC runs while it is closed and destroyed, then the application quits: a
#: QThread destroyed while it runs would abort.
CLOSE_WHILE_THE_MPC_RUNS = """
import sys
from PySide6.QtCore import QEvent, QThread
from PySide6.QtWidgets import QApplication
from hexamodel_gui.app import application
from hexamodel_gui.window import MainWindow
app = application()
window = MainWindow()
window.show()
assert window.load_aircraft_csv(sys.argv[1])
window.cues.algorithm.setCurrentIndex(1)
while window.cues.mpc.worker is None:
    app.processEvents()
    QThread.msleep(5)
assert window.cues.mpc.worker.isRunning()
window.close()
window.deleteLater()
QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
del window
app.processEvents()
print("closed cleanly")
"""


def test_a_window_closed_while_the_mpc_runs_ends_cleanly(child_env, tmp_path):
    require("casadi", "mpc")
    write_aircraft_motion(tmp_path / "flight.csv", gentle_flight())  # 1000 samples
    done = subprocess.run([sys.executable, "-c", CLOSE_WHILE_THE_MPC_RUNS,
                           str(tmp_path / "flight.csv")],
                          env=child_env(QT_QPA_PLATFORM="offscreen"), capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "closed cleanly" in done.stdout
    assert "Destroyed while thread" not in done.stderr
