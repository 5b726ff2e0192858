"""Tabs updated when they can be seen: an edit updates what is visible at once; a hidden tab is
updated when it is shown, with the edited result, not the one from before.

These tests read the panels' underscored contents on purpose: the public attributes bring a
panel up to date before they answer, which would hide a tab left stale when it is shown.
"""

import numpy as np
import pytest

from hexamodel.cueing.perception import perceive, score_cues
from hexamodel.io.aircraft_files import write_aircraft_motion
from hexamodel_gui.analysis import TablePanel

from .test_cueing import core_cueing, gentle_flight


def forces_shown(window) -> np.ndarray:
    """The legs' forces the plots draw [kN], shape (T, 6)."""
    return np.column_stack([curve.yData for curve in window.plots._plots["forces"].curves])


def peak_forces_shown(window) -> np.ndarray:
    """The summary's peak force of each leg [kN], shape (6,)."""
    return np.array([float(window.summary.table.item(leg, 1).text()) for leg in range(6)])


def cue_shown(window) -> np.ndarray:
    """The specific force f_x the Motion cues tab draws as felt on the platform [m/s²]."""
    return window.cues._cue_curves["f_x"].yData


@pytest.fixture
def flown(window, tmp_path):
    """The window cueing a gentle flight (the Motion cues tab in front)."""
    path = tmp_path / "flight.csv"
    write_aircraft_motion(path, gentle_flight())
    assert window.load_aircraft_csv(path)
    assert window.right.currentWidget() is window.cues
    return window


def test_an_edit_updates_the_visible_plots_and_summary_at_once(window):
    mass = window.session.platform.payload.mass
    window.parameters.leaf("payload.mass").setValue(mass + 300)  # no event loop run after it
    result = window.session.result
    np.testing.assert_array_equal(forces_shown(window), result.forces / 1000)
    peaks = np.max(np.abs(result.forces), axis=0) / 1000
    np.testing.assert_allclose(peak_forces_shown(window), peaks, atol=0.006)


def test_hidden_plots_and_summary_show_the_edited_result_when_shown(window):
    before = forces_shown(window)
    peaks_before = peak_forces_shown(window)
    window.show_tab("Motion cues")
    window.show_tab("Motion envelope")
    mass = window.session.platform.payload.mass
    for step in (200, 400):  # two edits while hidden: the tabs show the last
        window.parameters.leaf("payload.mass").setValue(mass + step)
    result = window.session.result
    # hidden: nothing was redrawn (what the edit saves)
    np.testing.assert_array_equal(forces_shown(window), before)
    np.testing.assert_array_equal(peak_forces_shown(window), peaks_before)
    window.show_tab("Legs and pose")
    np.testing.assert_array_equal(forces_shown(window), result.forces / 1000)
    window.show_tab("Trajectory summary")
    peaks = np.max(np.abs(result.forces), axis=0)
    np.testing.assert_allclose(peak_forces_shown(window), peaks / 1000, atol=0.006)
    assert not np.allclose(peaks_before, peaks / 1000, atol=0.006)


def test_hidden_cues_show_the_edited_washout_when_shown(flown):
    window = flown
    before = cue_shown(window).copy()
    window.show_tab("Legs and pose")
    window.parameters.leaf("washout.gain_x").setValue(0.8)
    np.testing.assert_array_equal(cue_shown(window), before)  # hidden: not redrawn
    window.show_tab("Motion cues")
    expected = core_cueing(window.session.platform, window.session.aircraft,
                           window.session.washout)
    np.testing.assert_allclose(cue_shown(window), expected.cue_specific_force[:, 0],
                               rtol=1e-9, atol=1e-9)
    assert not np.allclose(cue_shown(window), before)
    motion = window.session.aircraft
    gravity = window.session.platform.gravity
    aircraft = perceive(motion.specific_force, motion.angular_rate, motion.step, gravity)
    felt = perceive(expected.cue_specific_force, expected.cue_angular_rate, motion.step,
                    gravity)
    total = score_cues(aircraft, felt, motion.step).total
    assert window.cues._score["classical"].total == pytest.approx(total, rel=1e-9)


def test_reading_a_hidden_panel_brings_it_up_to_date(flown):
    window = flown
    window.show_tab("Legs and pose")
    window.parameters.leaf("washout.gain_x").setValue(0.8)
    expected = core_cueing(window.session.platform, window.session.aircraft,
                           window.session.washout)
    np.testing.assert_allclose(window.cues.cue_curves["f_x"].yData,
                               expected.cue_specific_force[:, 0], rtol=1e-9, atol=1e-9)
    window.show_tab("Motion cues")
    window.parameters.leaf("payload.mass").setValue(1700.0)
    result = window.session.result
    np.testing.assert_array_equal(window.plots.plots["forces"].curves[2].yData,
                                  result.forces[:, 2] / 1000)
    window.current_tables()
    peaks = np.max(np.abs(result.forces), axis=0) / 1000
    np.testing.assert_allclose(peak_forces_shown(window), peaks, atol=0.006)


def test_the_cue_plots_are_made_only_when_the_tab_is_first_shown(window):
    assert window.cues._items == {}  # a window whose cues are never looked at pays nothing
    window.parameters.leaf("payload.mass").setValue(1500.0)
    assert window.cues._items == {}
    window.playback.advance(1.0)
    window.show_tab("Motion cues")
    assert len(window.cues._items) == len(window.cues._perceived_items) == 6
    # made where playback is, empty until a flight is loaded
    assert window.cues.cursor_time == window.session.time > 0
    assert all(curve.yData is None or len(curve.yData) == 0
               for curve in window.cues._cue_curves.values())


def test_the_workspace_and_design_plots_are_made_when_their_tabs_are_first_shown(window,
                                                                                 qtbot):
    workspace, design = window.workspace, window.design
    assert workspace._plot is None and design._plot is None
    window.parameters.leaf("payload.mass").setValue(1500.0)
    assert workspace._plot is None and design._plot is None
    window.show_tab("Design")
    assert design._plot.isVisible() and workspace._plot is None  # shown with the tab
    window.show_tab("Workspace slice")
    assert workspace._plot.isVisible()
    qtbot.wait(20)
    # laid out as before: the slice under its controls, the front between its axis boxes and
    # its info line, each taking the room its tab leaves
    plot = workspace._plot.geometry()
    assert plot.top() >= workspace.info.geometry().bottom()
    assert plot.bottom() <= workspace.height() and plot.height() > workspace.height() / 2
    window.show_tab("Design")
    plot = design._plot.geometry()
    assert design.x_axis.geometry().bottom() < plot.top()
    assert plot.bottom() < design.info.geometry().top()
    assert plot.height() > design.height() / 2


def test_an_in_place_table_update_fits_the_columns_as_a_fresh_layout_does(window):
    """An edit sets only the changed cells and widths; the widths must be those that
    resizing every column to its contents and sharing the spare width gives."""
    panel: TablePanel = window.summary
    table = panel.table
    window.parameters.leaf("payload.mass").setValue(3000.0)  # wider force columns
    window.parameters.leaf("payload.mass").setValue(200.0)   # and narrower ones
    widths = [table.columnWidth(c) for c in range(table.columnCount())]
    table.resizeColumnsToContents()
    fitted = [table.columnWidth(c) for c in range(table.columnCount())]
    spare = table.viewport().width() - sum(fitted)
    assert spare > 0  # (else no sharing is tested)
    count = len(fitted)
    expected = [w + spare // count + (1 if c < spare % count else 0)
                for c, w in enumerate(fitted)]
    assert widths == expected


def test_a_hidden_workspace_slice_is_computed_when_shown_for_the_edited_platform(window,
                                                                                 qtbot):
    from hexamodel_gui.analysis import COARSE_POINTS, SETTLE_MS
    from hexamodel_gui.reports import workspace_slice

    panel = window.workspace
    assert not panel.isVisible()
    qtbot.wait(SETTLE_MS + 200)  # the window's start: no slice computed for a hidden tab
    assert not panel.pending and panel.slice is None
    before = window.session.platform
    window.parameters.leaf("actuator.max_length").setValue(before.actuator.max_length + 0.1)
    qtbot.wait(SETTLE_MS + 200)  # nor after an edit
    assert not panel.pending and panel.slice is None
    with qtbot.waitSignal(panel.computed, timeout=20000) as blocker:
        window.show_tab("Workspace slice")
    shown = blocker.args[0]
    edited = workspace_slice(window.session.platform, COARSE_POINTS, lambda *_: None)
    old = workspace_slice(before, COARSE_POINTS, lambda *_: None)
    assert shown.area == pytest.approx(edited.area) and edited.area != pytest.approx(old.area)
    np.testing.assert_array_equal(shown.reachable, edited.reachable)
