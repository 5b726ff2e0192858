"""The Motion cues tab: the perceived signals and the perception score (the core's
``perceive`` and ``score_cues``), and the MPC cueing on a worker, played and scored beside the
classical washout."""

from importlib.util import find_spec

import numpy as np
import pytest

from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.mpc import MpcCueing, MpcParameters
from hexamodel.cueing.perception import perceive, score_cues
from hexamodel.io.aircraft_files import write_aircraft_motion

from .test_cueing import STEP, G, core_cueing, gentle_flight

needs_casadi = pytest.mark.skipif(find_spec("casadi") is None,
                                  reason="the MPC needs CasADi (the mpc extra)")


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


def test_the_perceived_signals_and_the_score_are_the_cores(window, flight):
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
    expected = score_cues(aircraft, cue, STEP)
    score = cues.score["classical"]
    assert score.total == pytest.approx(expected.total, rel=1e-9)
    table = cues.scores
    # one row per measure of the algorithm, one column per axis, the total beside the RMS
    assert table.table.rowCount() == 4
    headers = [table.table.horizontalHeaderItem(c).text() for c in range(9)]
    assert headers[2] == "f_x\n[m/s²]" and headers[7] == "r\n[deg/s]"
    assert [table.cell(r, 1) for r in range(4)] == ["RMS error", "correlation", "delay [s]",
                                                    "false cue [s]"]
    assert table.cell(0, 0) == "classical" and table.cell(1, 0) == ""
    assert table.cell(0, 2) == f"{expected.axes['f_x'].rms:.3f}"
    assert table.cell(0, 7) == f"{np.degrees(expected.axes['r'].rms):.3f}"
    assert table.cell(1, 7) == f"{expected.axes['r'].correlation:+.2f}"
    assert table.cell(2, 7) == f"{expected.axes['r'].delay_s:+.2f}"
    assert table.cell(3, 7) == f"{expected.axes['r'].false_cue_s:.1f}"
    assert table.cell(0, 8) == f"{expected.total:.3f}"
    # a washout edit scores the new cues
    window.parameters.leaf("washout.gain_yaw").setValue(0.2)
    assert cues.score["classical"].total != pytest.approx(expected.total)


@needs_casadi
def test_mpc_runs_in_the_background_is_played_and_scored_beside_the_classical(window, flight,
                                                                            qtbot):
    motion = flight(short_flight())
    session = window.session
    classical = session.cueing
    cues = window.cues
    assert cues.algorithm_key == "classical"  # the default
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        cues.algorithm.setCurrentIndex(1)
        assert window.mpc_pending
        assert session.cueing is classical  # the classical washout plays meanwhile
    qtbot.waitUntil(lambda: session.cueing is not classical, timeout=5000)
    expected = MpcCueing(session.platform, session.washout, dt=motion.step,
                         mpc=MpcParameters(budget=None)).run(motion.specific_force,
                                                             motion.angular_rate)
    played = session.cueing
    np.testing.assert_allclose(played.pose, expected.pose, atol=1e-9)
    np.testing.assert_allclose(session.trajectory.relative_pose, expected.pose, atol=1e-9)
    assert session.classical_cueing is classical
    assert set(cues.score) == {"classical", "MPC"}
    # a second algorithm adds rows, not columns
    assert cues.scores.table.columnCount() == 9
    assert cues.scores.table.rowCount() == 8
    assert cues.scores.cell(4, 0) == "MPC"
    assert cues.scores.cell(4, 8) == f"{cues.score['MPC'].total:.3f}"
    assert "Playing the MPC's command" in cues.info.text()
    np.testing.assert_allclose(cues.cue_curves["f_x"].yData, expected.cue_specific_force[:, 0],
                               atol=1e-9)
    # back to the classical washout: its command, at once
    cues.algorithm.setCurrentIndex(0)
    assert session.cueing is classical
    assert set(cues.score) == {"classical"}
    # and to the MPC again: the result is kept for this configuration
    cues.algorithm.setCurrentIndex(1)
    assert session.cueing is played and not window.mpc_pending


@needs_casadi
def test_an_edit_while_the_mpc_runs_cancels_it_and_runs_it_again(window, flight, qtbot):
    flight(short_flight(1.0))
    session = window.session
    cues = window.cues
    cues.algorithm.setCurrentIndex(1)
    qtbot.waitUntil(lambda: cues.mpc.worker is not None, timeout=5000)
    window.parameters.leaf("washout.gain_x").setValue(0.4)
    classical = session.cueing
    assert classical is session.classical_cueing
    with qtbot.waitSignal(cues.mpc.computed, timeout=60000):
        pass
    qtbot.waitUntil(lambda: session.cueing is not classical, timeout=5000)
    assert cues.mpc.result_for(session.aircraft, session.platform, session.washout) \
        is session.cueing
    # cancel
    window.parameters.leaf("washout.gain_x").setValue(0.45)
    qtbot.waitUntil(lambda: cues.mpc.worker is not None, timeout=5000)
    cues.mpc.cancel.click()
    assert not window.mpc_pending and "cancelled" in cues.mpc.label.text()
    assert session.cueing is session.classical_cueing
