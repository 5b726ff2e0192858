"""At the default window size every tab shows all it holds, legibly: no tick labels piled on
one another, no plot or panel reaching past its canvas or the window, no table cell cut
short, every OMCT point inside its axes, the phase drawn as the core gives it."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, QRectF, QSize
from PySide6.QtGui import QFontMetrics, QImage, QPainter

from hexamodel import AircraftMotion
from hexamodel.cueing.omct import TESTS, OmctOptions, run_omct
from hexamodel.plotting.omct import unwrapped_steps

from .test_cueing import gentle_flight

#: 0.1, 1.58 and 15.8 rad/s: the gains' extremes of all twelve frequencies (so the same log
#: axes), and a phase wrap between the first two in tests 6 and 8; under a second.
OMCT_FREQUENCIES = (0, 6, 11)
#: Half the size of the largest mark on an OMCT plot (the limited points' crosses) [px].
MARK_RADIUS = 5.0
TOLERANCE = 0.5


def widget_rect(item) -> QRectF:
    """A graphics widget's own rectangle in scene coordinates (not its bounding rect, which
    for an axis with a grid spans the plot)."""
    return item.mapRectToScene(item.rect())


def inside(outer: QRectF, inner: QRectF) -> bool:
    return (inner.left() >= outer.left() - TOLERANCE and inner.top() >= outer.top() - TOLERANCE
            and inner.right() <= outer.right() + TOLERANCE
            and inner.bottom() <= outer.bottom() + TOLERANCE)


def viewport_rect(canvas) -> QRectF:
    return canvas.mapToScene(canvas.viewport().rect()).boundingRect()


def tick_label_rects(plot) -> list[tuple[str, QRectF]]:
    """The tick labels an axis draws (its own drawing specs), in scene coordinates."""
    image = QImage(4, 4, QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    try:
        labels = []
        for side in ("left", "bottom"):
            axis = plot.getAxis(side)
            for rect, _flags, text in axis.generateDrawSpecs(painter)[2]:
                labels.append((text, axis.mapRectToScene(rect)))
        return labels
    finally:
        painter.end()


def title_rect(plot) -> QRectF:
    title = plot.titleLabel
    return title.item.mapRectToScene(title.item.boundingRect())


def assert_grid_is_legible(canvas, plots) -> None:
    """Each plot inside the canvas and its parts inside the plot; no two tick labels or
    titles overlap, and all of them lie inside the canvas."""
    view = viewport_rect(canvas)
    texts = []
    for plot in plots:
        frame = widget_rect(plot)
        assert inside(view, frame), (frame, view)
        for part in (plot.vb, plot.getAxis("left"), plot.getAxis("bottom"), plot.titleLabel):
            assert inside(frame, widget_rect(part)), (type(part).__name__, frame)
        texts += tick_label_rects(plot)
        if plot.titleLabel.isVisible():
            texts.append((plot.titleLabel.text, title_rect(plot)))
    assert len(texts) > 2 * len(plots)
    for text, rect in texts:
        assert inside(view, rect), text
    for (a, ra), (b, rb) in itertools.combinations(texts, 2):
        assert not ra.intersects(rb), (a, b, ra, rb)


def assert_inside_the_window(window, widget) -> None:
    """``widget`` lies wholly inside the window and inside its parent."""
    top_left = widget.mapTo(window, QPoint(0, 0))
    bottom_right = widget.mapTo(window, QPoint(widget.width(), widget.height()))
    assert top_left.x() >= 0 and top_left.y() >= 0
    assert bottom_right.x() <= window.width() and bottom_right.y() <= window.height()
    parent = widget.parentWidget()
    assert widget.geometry().right() <= parent.width() and widget.minimumSizeHint().width() \
        <= parent.width(), type(widget).__name__


@pytest.fixture
def omct(window, qtbot):
    panel = window.omct
    panel.frequencies = OMCT_FREQUENCIES
    with qtbot.waitSignal(panel.computed, timeout=30000):
        window.right.setCurrentWidget(panel)
    qtbot.wait(50)
    return panel


def test_the_omct_tab_labels_its_log_axes_without_piles_and_shows_all_ten_tests(window, omct):
    # (one window for the layout and the points: a window takes seconds to build)
    assert window.size() == QSize(1600, 1000)  # the default size
    assert_inside_the_window(window, omct)
    assert_grid_is_legible(omct.canvas, omct.gain_plots + omct.phase_plots)
    # the run's summary is whole (it was cut at '48 limite' beside the finished progress bar)
    assert "limited" in omct.info.text()
    assert QFontMetrics(omct.info.font()).horizontalAdvance(omct.info.text()) \
        <= omct.info.width(), (omct.info.text(), omct.info.width())
    for plot in omct.gain_plots:
        labels = [text for text, _ in tick_label_rects(plot)]
        assert len(labels) >= 4, labels  # a log axis says what it spans
        assert plot.titleLabel.item.scale() >= 0.75  # titles are not shrunk out of sight
    # the units: compound ones in parentheses
    assert "gain [rad/(m/s²)]" in omct.gain_plots[8].titleLabel.text
    assert "gain [(m/s²)/rad]" in omct.gain_plots[6].titleLabel.text
    assert "gain [1]" in omct.gain_plots[0].titleLabel.text
    # every point inside its axes, and the phase the core's (the table's), wrapped
    result = omct.result
    expected = run_omct(window.session.platform, window.session.washout,
                        options=OmctOptions(chain="commanded"), workers=1,
                        frequencies=OMCT_FREQUENCIES)
    np.testing.assert_array_equal(result.phase_deg, expected.phase_deg)
    for i in range(len(TESTS)):
        for plot, curve, log_y in ((omct.gain_plots[i], omct.gain_curves[i], True),
                                   (omct.phase_plots[i], omct.phase_curves[i], False)):
            frame = widget_rect(plot.vb).adjusted(MARK_RADIUS, MARK_RADIUS, -MARK_RADIUS,
                                                  -MARK_RADIUS)
            for x, y in zip(curve.xData, curve.yData, strict=True):
                point = plot.vb.mapViewToScene(QPointF(np.log10(x), np.log10(y) if log_y else y))
                assert inside(frame, QRectF(point, point)), (TESTS[i].number, x, y)
        phase = result.phase_deg[i][np.isfinite(result.phase_deg[i])]
        curve = omct.phase_curves[i]
        np.testing.assert_array_equal(curve.yData, phase)  # wrapped, as the table prints it
        np.testing.assert_array_equal(curve.opts["connect"], unwrapped_steps(phase))
    assert not unwrapped_steps(result.phase_deg[5][[0, 1, 2]]).all()  # test 6 wraps: broken
    assert "(−180°, 180°]" in omct.key.text()


def ten_millisecond_flight() -> AircraftMotion:
    """Six samples 2 ms apart: time ticks of 0.002 s, whose labels crowd a narrow axis."""
    time = np.arange(6) * 0.002
    force = np.zeros((6, 3))
    force[:, 0] = [0.0, 0.1, 0.2, 0.2, 0.1, 0.0]
    force[:, 2] = -9.81
    return AircraftMotion(time, force, np.zeros((6, 3)))


def still_flight() -> AircraftMotion:
    """A second at rest, sampled at 10 Hz: the washout's cue of f_z differs from it by
    milli-m/s², whose tick labels (-9.8095, ...) were too wide for the axis: none were drawn."""
    time = np.arange(10) * 0.1
    force = np.zeros((10, 3))
    force[:, 2] = -9.81
    return AircraftMotion(time, force, np.zeros((10, 3)))


@pytest.mark.parametrize("flight", [gentle_flight, ten_millisecond_flight, still_flight])
def test_the_cues_tab_shows_its_four_columns_and_a_row_per_measure(window, tmp_path, qtbot,
                                                                    flight):
    from hexamodel.io.aircraft_files import write_aircraft_motion

    write_aircraft_motion(tmp_path / "flight.csv", flight())
    assert window.load_aircraft_csv(tmp_path / "flight.csv")
    cues = window.cues
    assert window.right.currentWidget() is cues
    qtbot.wait(50)
    assert_inside_the_window(window, cues)
    plots = [*cues.items.values(), *cues.perceived_items.values()]
    assert_grid_is_legible(cues.canvas, plots)
    for plot in plots:
        assert plot.titleLabel.item.scale() >= 0.9  # at most a little smaller
        image = QImage(4, 4, QImage.Format.Format_ARGB32)
        painter = QPainter(image)
        try:  # every value axis says what it spans
            labels = [text for _, _, text in plot.getAxis("left").generateDrawSpecs(painter)[2]]
        finally:
            painter.end()
        assert len(labels) >= 2, (plot.titleLabel.text, labels, plot.vb.viewRange()[1])
    assert_cells_fit(cues.scores.table)
    # the classical and the tuned classical washout: per measure a row each
    assert cues.scores.table.rowCount() == 8


def assert_cells_fit(table) -> None:
    """Every cell's and header's text fits its column, and every column is in view."""
    metrics = QFontMetrics(table.font())
    header = table.horizontalHeader()
    header_metrics = QFontMetrics(header.font())
    total = 0
    for c in range(table.columnCount()):
        width = table.columnWidth(c)
        total += width
        title = table.horizontalHeaderItem(c).text()
        assert max(header_metrics.horizontalAdvance(line) for line in title.split("\n")) \
            <= width, title
        for r in range(table.rowCount()):
            text = table.item(r, c).text()
            assert metrics.horizontalAdvance(text) + 4 <= width, (text, width)
    assert total <= table.viewport().width()


def test_the_legs_tab_and_the_trajectory_summary_show_everything_whole(window):
    assert window.size() == QSize(1600, 1000)
    plots = window.plots
    assert_inside_the_window(window, plots)
    assert_grid_is_legible(plots.canvas, [plot.item for plot in plots.plots.values()])
    for plot in plots.plots.values():
        assert plot.item.titleLabel.item.scale() >= 0.9
    table = window.summary.table
    assert_inside_the_window(window, window.summary)
    assert_cells_fit(table)
    margins = [table.item(0, c).text() for c in (3, 6, 9)]
    assert all(text[0] in "+-" and "…" not in text for text in margins)


def test_log_ticks_never_crowd_their_labels_and_label_every_axis():
    from hexamodel_gui.axes import LABEL_GAP, log_label, log_ticks

    def measure(label: str) -> float:  # about 5 px a character
        return 5.0 * len(label)

    generator = np.random.default_rng(19)
    for _ in range(300):
        low = generator.uniform(-5, 3)
        high = low + generator.uniform(0.01, 6)
        pixels = generator.uniform(40, 400)
        labelled, minor = log_ticks(low, high, pixels, measure)
        assert all(low - 1e-9 <= v <= high + 1e-9 for v in labelled + minor)
        assert not set(labelled) & set(minor)
        positions = np.asarray(labelled) * pixels / (high - low)
        for a, b, pa, pb in zip(labelled, labelled[1:], positions, positions[1:],
                                strict=False):
            room = max(measure(log_label(a)), measure(log_label(b))) + LABEL_GAP
            assert pb - pa >= room - 1e-6, (low, high, pixels, a, b)
        if pixels >= 100:
            assert len(labelled) >= 2, (low, high, pixels)


def test_the_workspace_slice_says_its_result_whole(window, qtbot):
    # it was cut at 'z = 1.60 r' beside the finished progress bar and the buttons
    panel = window.workspace
    with qtbot.waitSignal(panel.computed, timeout=20000):
        window.show_tab("Workspace slice")
    qtbot.wait(50)
    text = panel.info.text()
    assert "reachable at z = " in text and "condition" in text
    assert QFontMetrics(panel.info.font()).horizontalAdvance(text) <= panel.info.width(), (
        text, panel.info.width())
    assert_inside_the_window(window, panel.info)


def test_the_workspace_colour_bar_shows_its_tick_labels_whole(window, qtbot):
    # its top label (the highest condition number, '2.5') was cut at the plot's top edge
    panel = window.workspace
    with qtbot.waitSignal(panel.computed, timeout=20000):
        window.show_tab("Workspace slice")
    qtbot.wait(50)
    axis = panel.colour_bar.axis
    image = QImage(4, 4, QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    try:
        labels = [(text, axis.mapRectToScene(rect))
                  for rect, _flags, text in axis.generateDrawSpecs(painter)[2]]
    finally:
        painter.end()
    assert len(labels) >= 3, labels
    view = viewport_rect(panel.plot)
    for text, rect in labels:
        assert inside(view, rect), (text, rect, view)
