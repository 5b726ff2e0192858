"""Time plots of a simulation: leg lengths, speeds and forces against their limits, the pose
and the condition number, with a time cursor, limit-crossing marks and values on hover.

The legends sit in a row of their own above the plots, so they never cover a curve: the legs
(and the dashed limit line) over the leg plots, the pose's axes over the pose plots.

Curves are made once; a new result only calls ``setData``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QVBoxLayout, QWidget

from hexamodel import Platform, SimulationResult
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD

from .axes import fitting_title
from .display import LEG_COLOURS, crossings

POSE_COLOURS = LEG_COLOURS
LIMIT_PEN = pg.mkPen((200, 30, 30), width=1.5, style=Qt.PenStyle.DashLine)
CURSOR_PEN = pg.mkPen((20, 20, 20), width=1.5)
LEGEND = {"labelTextSize": "8pt", "labelTextColor": (40, 40, 40), "horSpacing": 12,
          "verSpacing": -6}


@dataclass
class _Plot:
    """One plot: its item, curves, names, value scale, limit lines and crossing marks."""

    item: pg.PlotItem
    curves: list
    names: list[str]
    unit: str
    limits: list
    marks: pg.ScatterPlotItem
    cursor: pg.InfiniteLine
    hover: pg.TextItem


class PlotPanel(QWidget):
    """Six linked plots against time. ``timeRequested(float)`` when the cursor is dragged."""

    timeRequested = Signal(float)

    #: (key, title, unit, curve names, number of limit lines)
    LAYOUT = (
        ("lengths", "Leg lengths", "m", [f"leg {i}" for i in range(1, 7)], 2),
        ("translation", "Pose: translation from neutral", "m", ["x", "y", "z"], 0),
        ("speeds", "Leg speeds", "m/s", [f"leg {i}" for i in range(1, 7)], 2),
        ("rotation", "Pose: rotation", "deg", ["roll", "pitch", "yaw"], 0),
        ("forces", "Leg forces", "kN", [f"leg {i}" for i in range(1, 7)], 2),
        ("condition", f"Condition number (singular above {SINGULARITY_THRESHOLD:g})",
         "", ["condition"], 1),
    )

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        pg.setConfigOptions(antialias=True)
        self.canvas = pg.GraphicsLayoutWidget()
        self.canvas.setBackground("w")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.canvas)
        self._plots: dict[str, _Plot] = {}
        #: Called before the panel's contents are read (the window brings them up to date).
        self.before_reading: Callable[[], None] = lambda: None
        self._time = np.zeros(1)
        self._values: dict[str, np.ndarray] = {}
        self._within: dict[str, np.ndarray] = {}  # the limit flags the marks show
        self._ranges: dict[str, tuple] = {}  # by plot: (range asked, range then shown)
        for number, (key, title, unit, names, limits) in enumerate(self.LAYOUT):
            row, column = divmod(number, 2)
            self._plots[key] = self._make_plot(row + 1, column, title, unit, names, limits)
        first = self._plots["lengths"].item
        for plot in self._plots.values():
            if plot.item is not first:
                plot.item.setXLink(first)
        # Row 0: the legends, outside every plot. The pose's x, y, z and roll, pitch, yaw are
        # drawn in the same three colours.
        self._limit_sample = pg.PlotDataItem(pen=LIMIT_PEN)  # the legend's sample of a limit
        self.legends = {"legs": pg.LegendItem(colCount=4, **LEGEND),
                        "pose": pg.LegendItem(colCount=3, **LEGEND)}
        for column, legend in enumerate(self.legends.values()):
            self.canvas.addItem(legend, row=0, col=column)
        for curve, name in zip(self._plots["forces"].curves, self._plots["forces"].names,
                               strict=True):
            self.legends["legs"].addItem(curve, name)
        self.legends["legs"].addItem(self._limit_sample, "limit")
        for translation, rotation in zip(self._plots["translation"].curves,
                                         self._plots["rotation"].curves, strict=True):
            self.legends["pose"].addItem(translation, f"{translation.name()} / "
                                                      f"{rotation.name()}")
        self.canvas.ci.layout.setRowStretchFactor(0, 0)
        self.canvas.scene().sigMouseMoved.connect(self._hovered)

    @property
    def plots(self) -> dict[str, _Plot]:
        """The plots by key (see :attr:`LAYOUT`), brought up to date first."""
        self.before_reading()
        return self._plots

    def _make_plot(self, row, column, title, unit, names, limits) -> _Plot:
        item = self.canvas.addPlot(row=row, col=column, enableMenu=False)  # (no menu made)
        fitting_title(item, f"{title}" + (f" [{unit}]" if unit else ""), size="9pt")
        item.showGrid(x=True, y=True, alpha=0.25)
        item.setDownsampling(auto=True, mode="peak")
        item.setClipToView(True)
        if row == 3:
            item.setLabel("bottom", "time", units="s")
        else:  # linked to the bottom row's, which says the time (with its unit's prefix)
            item.getAxis("bottom").setStyle(showValues=False)
        # ~1 sample per pixel (peak-preserving): a 60 s, 100 Hz trajectory repaints quickly
        curves = [item.plot(pen=pg.mkPen(colour, width=1.0), name=name,
                            autoDownsampleFactor=1.0, antialias=False)
                  for colour, name in zip(LEG_COLOURS if len(names) == 6 else POSE_COLOURS,
                                          names, strict=False)]
        if len(names) == 1:
            curves[0].setPen(pg.mkPen((60, 60, 60), width=1.5))
        lines = []
        for _ in range(limits):
            line = pg.InfiniteLine(angle=0, pen=LIMIT_PEN, movable=False)
            item.addItem(line, ignoreBounds=False)
            lines.append(line)
        marks = pg.ScatterPlotItem(symbol="x", size=11, pen=pg.mkPen((200, 0, 0), width=2),
                                   brush=None)
        item.addItem(marks)
        cursor = pg.InfiniteLine(angle=90, pen=CURSOR_PEN, movable=True,
                                 hoverPen=pg.mkPen((0, 90, 200), width=3))
        cursor.sigDragged.connect(lambda line: self.timeRequested.emit(float(line.value())))
        item.addItem(cursor, ignoreBounds=True)
        hover = pg.TextItem(color=(20, 20, 20), fill=pg.mkBrush(255, 255, 255, 220),
                            border=pg.mkPen(150, 150, 150), anchor=(0, 0))
        hover.setZValue(100)
        hover.hide()
        item.addItem(hover, ignoreBounds=True)
        return _Plot(item, curves, list(names), unit, lines, marks, cursor, hover)

    # -- data --------------------------------------------------------------------------------

    def show_result(self, platform: Platform, result: SimulationResult) -> None:
        """Plot ``result`` (with ``platform``'s limits)."""
        actuator = platform.actuator
        relative = result.trajectory.relative_pose
        same_time = np.array_equal(result.time, self._time)
        before = self._values
        self._time = result.time
        self._values = {
            "lengths": result.lengths,
            "speeds": result.velocities,
            "forces": result.forces / 1000.0,
            "translation": relative[:, :3],
            "rotation": np.degrees(relative[:, 3:]),
            "condition": result.condition[:, None],
        }
        limits = {
            "lengths": (actuator.min_length, actuator.max_length),
            "speeds": (-actuator.max_velocity, actuator.max_velocity),
            "forces": (-actuator.max_force / 1000.0, actuator.max_force / 1000.0),
            "condition": (SINGULARITY_THRESHOLD,),
        }
        within = {
            "lengths": result.within_stroke,
            "speeds": result.within_speed,
            "forces": result.within_force,
            "condition": ~result.singular[:, None],
        }
        for key, plot in self._plots.items():
            values = self._values[key]
            for line, value in zip(plot.limits, limits.get(key, ()), strict=True):
                if float(line.value()) != value:
                    line.setValue(value)
            # An edit changes some plots only (the payload's mass: the forces alone; a limit:
            # its marks alone): the others keep their curves and marks.
            same = same_time and key in before and np.array_equal(values, before[key],
                                                                   equal_nan=True)
            if not same:
                # pyqtgraph's own checks for NaN and infinity, per curve and again at each
                # paint, cost more than this one
                finite = bool(np.isfinite(values).all())
                for curve, column in zip(plot.curves, values.T, strict=True):
                    curve.setData(self._time, column, skipFiniteCheck=finite)
            if key in within and not (same and np.array_equal(within[key],
                                                              self._within.get(key))):
                samples, legs = crossings(within[key])
                plot.marks.setData(self._time[samples], values[samples, legs])
        self._within = within
        self._autorange()

    def _autorange(self) -> None:
        """Each plot's value range: its curves and its limit lines (the condition number's
        line only when near the curve), padded. A range is set again only where it would
        change: another range wanted, or the plot zoomed or panned since (setting a range
        lays the plot's axes out again even when it is the same)."""
        for key, plot in self._plots.items():
            values = self._values[key]
            low, high = float(np.min(values)), float(np.max(values))
            for line in plot.limits:
                value = float(line.value())
                if key != "condition" or value < 2 * high:
                    low, high = min(low, value), max(high, value)
            pad = 0.06 * (high - low or 1.0)
            self._set_range(key, plot.item.setYRange, 1, (low - pad, high + pad), 0)
        self._set_range("time", self._plots["lengths"].item.setXRange, 0,
                        (float(self._time[0]), float(self._time[-1])), 0.01)

    def _set_range(self, key: str, set_range, axis: int, wanted: tuple[float, float],
                   padding: float) -> None:
        box = self._plots["lengths" if key == "time" else key].item.vb
        if self._ranges.get(key) == (wanted, box.viewRange()[axis]):
            return
        set_range(*wanted, padding=padding)
        self._ranges[key] = (wanted, box.viewRange()[axis])

    def show_time(self, time: float) -> None:
        """Put the cursor of every plot at ``time`` [s]."""
        for plot in self._plots.values():
            plot.cursor.blockSignals(True)
            plot.cursor.setValue(time)
            plot.cursor.blockSignals(False)

    @property
    def cursor_time(self) -> float:
        return float(self._plots["lengths"].cursor.value())

    # -- hover -------------------------------------------------------------------------------

    def values_text(self, key: str, time: float) -> str:
        """The text hovering at ``time`` over plot ``key``: the time and every curve's value at
        the sample nearest ``time``."""
        self.before_reading()
        plot = self._plots[key]
        index = int(np.argmin(np.abs(self._time - time)))
        values = self._values[key][index]
        unit = f" {plot.unit}" if plot.unit else ""
        lines = [f"t = {self._time[index]:.2f} s"]
        lines += [f"{name}: {value:.4g}{unit}" for name, value in
                  zip(plot.names, values, strict=True)]
        return "\n".join(lines)

    def _hovered(self, position) -> None:
        for key, plot in self._plots.items():
            box = plot.item.vb
            if box.sceneBoundingRect().contains(position):
                point = box.mapSceneToView(position)
                plot.hover.setText(self.values_text(key, point.x()))
                plot.hover.setPos(point)
                plot.hover.show()
            else:
                plot.hover.hide()

    def render_image(self) -> QImage:
        """The plots as a picture."""
        self.before_reading()
        return self.canvas.grab().toImage()
