"""The window opens offscreen, says where OpenGL is missing, and its panels show the core."""

import numpy as np
import pytest
from PySide6.QtCore import QPointF

from hexamodel import Platform


def test_the_window_opens_with_every_panel(window):
    assert window.isVisible()
    trajectory = window.session.trajectory
    for key, plot in window.plots.plots.items():
        assert len(plot.curves[0].xData) == len(trajectory), key
    assert window.analysis.count() == 3
    assert window.summary.table.rowCount() == 6


def test_without_opengl_the_view_says_so(window):
    view = window.view
    assert view.gl is None
    assert "offscreen" in view.unavailable
    assert "not available" in view.label.text()
    assert view.render_image() is None


def test_the_summary_shows_the_cores_peaks_and_margins(window):
    result = window.session.result
    actuator = window.session.platform.actuator
    peaks = np.max(np.abs(result.forces), axis=0)
    for leg in range(6):
        assert float(window.summary.cell(leg, 1)) == pytest.approx(peaks[leg] / 1000, abs=0.006)
        margin = (actuator.max_force - peaks[leg]) / 1000
        assert float(window.summary.cell(leg, 3)) == pytest.approx(margin, abs=0.006)


def test_a_force_limit_below_every_load_marks_every_leg_and_fails(window):
    # below the smallest force any leg needs along the trajectory (all legs push: they carry
    # the payload), so every leg is beyond the limit all the time
    smallest = float(np.min(np.abs(window.session.result.forces)))
    assert 0.0 < smallest < float(np.min(Platform.default().static_leg_forces()))
    window.parameters.leaf("actuator.max_force").setValue(0.5 * smallest)
    result = window.session.result
    assert not result.feasible
    assert "NOT feasible" in window.summary.verdict.text()
    assert "force" in window.summary.verdict.text()
    # the core finds no acceleration envelope when the static load alone is too much (the
    # envelope is computed when its tab is shown)
    window.show_tab("Motion envelope")
    assert "No motion envelope" in window.envelope.verdict.text()
    # every leg is beyond the limit from the first sample on: one crossing mark per leg at t=0
    marks = window.plots.plots["forces"].marks
    x, y = marks.getData()
    assert len(x) == 6
    np.testing.assert_array_equal(x, 0.0)
    np.testing.assert_allclose(np.sort(y), np.sort(result.forces[0] / 1000))


def test_an_edit_sets_the_data_of_the_plots_it_changes_only(window):
    plots = window.plots.plots
    kept = {key: plots[key].curves[0].yData for key in ("lengths", "speeds", "condition")}
    forces = plots["forces"].curves[0].yData
    window.parameters.leaf("payload.mass").setValue(window.session.platform.payload.mass + 300)
    result = window.session.result
    for key, data in kept.items():      # the kinematics do not depend on the mass
        assert plots[key].curves[0].yData is data, key
    assert not np.array_equal(plots["forces"].curves[0].yData, forces)
    np.testing.assert_array_equal(plots["forces"].curves[5].yData, result.forces[:, 5] / 1000)
    np.testing.assert_array_equal(plots["lengths"].curves[2].yData, result.lengths[:, 2])
    # another stroke: the same lengths, new limit lines (and marks where a leg leaves them)
    window.parameters.leaf("actuator.max_length").setValue(
        float(np.max(result.lengths)) - 0.01)
    assert plots["lengths"].curves[0].yData is kept["lengths"]
    assert plots["lengths"].limits[1].value() == pytest.approx(float(np.max(result.lengths))
                                                               - 0.01)
    assert len(plots["lengths"].marks.getData()[0]) >= 1


def test_the_envelope_table_shows_the_cores_envelope_and_follows_the_platform(window):
    from hexamodel.analysis.envelope import motion_envelope

    def shown(row, column):
        return float(window.envelope.cell(row, column))

    envelope = motion_envelope(window.session.platform)
    assert window.envelope.table.rowCount() == 0    # not computed while its tab is hidden
    window.show_tab("Motion envelope")
    assert window.envelope.table.rowCount() == 6
    assert shown(2, 2) == pytest.approx(envelope.max[2], abs=5e-4)       # heave up [m]
    assert shown(3, 1) == pytest.approx(np.degrees(envelope.min[3]), abs=5e-4)  # roll [deg]
    window.parameters.leaf("actuator.max_length").setValue(2.3)   # shown: follows at once
    longer = motion_envelope(window.session.platform)
    assert longer.max[2] > envelope.max[2]
    assert shown(2, 2) == pytest.approx(longer.max[2], abs=5e-4)
    window.show_tab("Trajectory summary")     # hidden: an edit leaves the table as it was,
    window.parameters.leaf("actuator.max_length").setValue(2.2)
    assert shown(2, 2) == pytest.approx(longer.max[2], abs=5e-4)
    window.show_tab("Motion envelope")        # and showing it brings it up to date
    shorter = motion_envelope(window.session.platform)
    assert shorter.max[2] < longer.max[2]
    assert shown(2, 2) == pytest.approx(shorter.max[2], abs=5e-4)


def test_hovering_shows_the_values_at_that_time(window, qtbot):
    plots = window.plots
    result = window.session.result
    text = plots.values_text("forces", 2.0)
    index = int(np.searchsorted(result.time, 2.0))
    assert "t = 2.00 s" in text
    assert f"leg 3: {result.forces[index, 2] / 1000:.4g} kN" in text
    box = plots.plots["forces"].item.vb
    scene_point = box.mapViewToScene(QPointF(2.0, 0.0))
    plots.canvas.scene().sigMouseMoved.emit(scene_point)
    hover = plots.plots["forces"].hover
    assert hover.isVisible()
    assert "t = 2.00 s" in hover.textItem.toPlainText()


def test_the_workspace_slice_is_computed_off_the_ui_thread(window, qtbot):
    panel = window.workspace
    with qtbot.waitSignal(panel.computed, timeout=20000) as blocker:
        panel.compute(41)
    piece = blocker.args[0]
    assert piece.reachable.shape == (41, 41)
    # the neutral position is reachable, and the condition number there is the core's
    i, j = np.argmin(np.abs(piece.x)), np.argmin(np.abs(piece.y))
    assert piece.reachable[i, j]
    pose = window.session.platform.neutral_pose + [piece.x[i], piece.y[j], 0, 0, 0, 0]
    assert piece.condition[i, j] == pytest.approx(
        float(window.session.platform.condition_number(pose)))
    width = (piece.x[-1] - piece.x[0]) * (piece.y[-1] - piece.y[0])
    assert 0 < piece.area < width
    assert panel.worker is None or not panel.worker.isRunning()


def test_a_fine_workspace_can_be_cancelled(window, qtbot):
    panel = window.workspace
    qtbot.waitUntil(lambda: not panel.pending, timeout=20000)
    panel.compute(1601)
    worker = panel.worker
    assert worker is not None
    panel.cancel.click()
    assert not worker.isRunning()
    assert panel.info.text() == "cancelled"
    assert panel.worker is None


def test_the_screenshot_offscreen_is_not_blank(window, tmp_path):
    from PySide6.QtGui import QImage

    from hexamodel_gui.app import play_once_and_save

    path = tmp_path / "shot.png"
    assert play_once_and_save(window, path, frames=5)
    image = QImage(str(path))
    assert image.width() == window.width() and image.height() == window.height()
    grey = np.array([[image.pixelColor(x, y).lightness() for x in range(0, image.width(), 5)]
                     for y in range(0, image.height(), 5)], dtype=float)
    assert grey.std() > 10.0


def test_a_closed_window_leaves_no_python_objects_behind(qtbot):
    # A lambda on the session's signals that captured a widget kept the session, the widgets'
    # Python side and pyqtgraph's tree items alive after the window was destroyed; a stale
    # tree-item wrapper then came back for a new object at the freed address (crashes).
    import gc

    import shiboken6
    from PySide6.QtCore import QEvent, QObject
    from PySide6.QtWidgets import QApplication

    from hexamodel_gui.session import Session
    from hexamodel_gui.window import MainWindow

    gc.collect()
    before = {id(wrapper) for wrapper in shiboken6.getAllValidWrappers()}
    main = MainWindow()
    main.show()
    qtbot.waitExposed(main)
    main.close()
    main.deleteLater()
    QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    del main
    gc.collect()
    left = [w for w in shiboken6.getAllValidWrappers() if id(w) not in before]
    assert not [w for w in left if isinstance(w, Session)]
    assert not [type(w).__name__ for w in left if isinstance(w, QObject)
                and not isinstance(w, QApplication)]


def test_the_plot_legends_cover_no_plot_and_name_the_limit_line(window):
    plots = window.plots
    areas = [plot.item.sceneBoundingRect() for plot in plots.plots.values()]
    for legend in plots.legends.values():
        box = legend.sceneBoundingRect()
        assert box.height() > 0
        assert not any(box.intersects(area) for area in areas)
    labels = [label.text for _, label in plots.legends["legs"].items]
    assert labels == [*(f"leg {i}" for i in range(1, 7)), "limit"]
    sample = plots.legends["legs"].items[-1][0].item
    assert sample.opts["pen"].style() == plots.plots["forces"].limits[0].pen.style()
    for plot in plots.plots.values():  # no legend left inside a plot
        assert plot.item.legend is None


def test_the_verdict_names_a_joint_angle_limit():
    import dataclasses

    import numpy as np

    from hexamodel import Platform, simulate
    from hexamodel.trajectories import manoeuvre
    from hexamodel_gui.reports import _verdict

    platform = Platform.default()
    result = simulate(platform, manoeuvre("pedal_turn", platform, sample_rate=50))
    joint = np.ones_like(result.within_stroke)
    joint[5, 2] = False  # one leg beyond its joint-angle limit at one sample
    verdict = _verdict(dataclasses.replace(result, within_joint=joint))
    assert verdict.startswith("NOT feasible: joint-angle limit exceeded in 1 of")
