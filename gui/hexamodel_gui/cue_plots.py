"""Motion cues against the flight model: specific force and body rates, side by side.

For an aircraft-motion trajectory, six plots against time: the flight model's specific force
``f_x, f_y, f_z`` [m/s²] and body rates ``p, q, r`` [deg/s] (dashed) and what the pilot feels on
the platform (``cue.*``, solid), all in aircraft body axes, from the core's
:class:`hexamodel.cueing.pipeline.CueingResult`; shaded bands where the safety layer limited the
command, with a red mark on the cue where each such stretch starts (visible at any zoom); a
time cursor like the other plots. Curves are made once; a new result only calls
``setData``.

Beside each plot, the same two signals as the pilot perceives them
(:func:`hexamodel.cueing.perception.perceive`: otoliths and semicircular canals, on the
deviation from rest), and below the plots the core's perception score of each algorithm the
window has a cueing of (:func:`hexamodel.cueing.perception.score_cues`: per axis RMS error,
correlation, delay and false-cue time, and the total), algorithms side by side: the
classical washout (the platform's ``[washout]``), the tuned classical washout
(:mod:`hexamodel_gui.tuned`) and the MPC in its mode. An *Algorithm* box above chooses what is
played, the classical washout or the MPC (computed by the window's
:class:`~hexamodel_gui.mpc_runner.MpcRunner`, whose progress and cancel sit below), and two
boxes the MPC's prediction and tracking; beside the MPC's progress, the button that opens
another tuned set, and a red line when the set is not for this platform.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.mpc import MpcParameters
from hexamodel.cueing.perception import AXES, CueScore, Perceived, perceive, score_cues
from hexamodel.cueing.pipeline import CueingResult

from . import reports
from .analysis import TablePanel
from .axes import fitting_title
from .mpc_runner import MpcRunner, fallback_text
from .plots import CURSOR_PEN

#: The algorithms the box offers: (shown name, key, tooltip).
ALGORITHMS = (
    ("classical washout", "classical", "Play the classical washout with the platform's "
     "[washout] parameters (the tree's washout group)"),
    ("MPC", "mpc", "Play the model-predictive cueing (hexamodel.cueing.mpc), in the mode "
     "chosen on the right; it is computed in the background and the classical washout plays "
     "meanwhile"),
)
_MPC = MpcParameters()


def _seconds(values: tuple[float, ...]) -> str:
    """Per-axis time constants as text: one number when the axes share it."""
    return f"{values[0]:g}" if len(set(values)) == 1 else ", ".join(f"{v:g}" for v in values)


#: The MPC's predictions of the aircraft's motion over its horizon: (shown, value, tooltip).
PREDICTIONS = (
    ("decay (piloted)", "decay", "The MPC assumes the aircraft's motion fades from what it "
     f"is now back to rest (time constants {_seconds(_MPC.prediction_time_force)} s for the "
     f"specific force, {_seconds(_MPC.prediction_time_rate)} s for the rates): all a live, "
     "piloted flight allows"),
    ("hold (piloted)", "hold", "The MPC assumes the aircraft's motion stays what it is now "
     "over the whole horizon"),
    ("extrapolate (piloted)", "extrapolate", "The MPC carries the aircraft's motion on as it "
     "is changing now (the change fading over "
     f"{_seconds(_MPC.extrapolation_time_force)} s for the specific force, "
     f"{_seconds(_MPC.extrapolation_time_rate)} s for the rates), then lets it fade to rest "
     "as 'decay' does"),
    ("preview (recorded)", "preview", "The MPC knows the recorded flight's future: the best "
     "any prediction can do, possible only for a recorded or replayed flight"),
)
#: What the MPC's cost tracks: (shown, value, tooltip).
TRACKINGS = (
    ("physical cue", "physical", "The MPC makes the specific force and rates the pilot feels "
     "on the platform match the aircraft's"),
    ("perceived cue", "perceived", "The MPC makes what the pilot perceives of them (the "
     "otolith and semicircular-canal models, as in the score below) match what the pilot "
     "would perceive in the aircraft"),
)
#: The score table's names of the algorithms.
CLASSICAL, TUNED = "classical", "tuned classical"

#: (key, title, unit) of each plot, aircraft axes; rates are shown in degrees per second.
LAYOUT = (
    ("f_x", "f_x, forward", "m/s²"),
    ("p", "p, roll rate", "deg/s"),
    ("f_y", "f_y, right", "m/s²"),
    ("q", "q, pitch rate", "deg/s"),
    ("f_z", "f_z, down", "m/s²"),
    ("r", "r, yaw rate", "deg/s"),
)
AIRCRAFT_PEN = pg.mkPen((110, 110, 110), width=1.2, style=Qt.PenStyle.DashLine)
CUE_PEN = pg.mkPen((31, 119, 180), width=1.6)
LIMITED_BRUSH = pg.mkBrush(220, 40, 40, 60)
LIMITED_PEN = pg.mkPen((200, 30, 30), width=1.5)
FALLBACK_BRUSH = pg.mkBrush(255, 150, 20, 70)
#: Width of the value axes [px].
AXIS_WIDTH = 42
#: The smallest span a value axis shows, in its unit (m/s² or deg/s): a near-still flight's
#: milli-units of difference got ticks too long for the axis (-9.8095: none was drawn), and
#: are far below the perception thresholds (0.17 m/s² and more, 0.71 deg/s and more).
MIN_VALUE_SPAN = 0.2
#: The key above the plots (rich text: dashed grey, solid blue, red, orange).
KEY = ("&nbsp;&nbsp;<span style='color:#6e6e6e'>- - - flight model</span> &nbsp; "
       "<span style='color:#1f77b4'>&#9473;&#9473; cue felt on the platform</span> &nbsp; "
       "<span style='color:#c81e1e'>&#9660; / red: safety layer acting</span> &nbsp; "
       "<span style='color:#d97800'>orange: the MPC fell back</span> &nbsp; "
       "<i>perceived</i>: by otoliths and canals (deviation from rest) &nbsp; axes: x forward, y "
       "right, z down")


def perceived_motion(force: np.ndarray, rate: np.ndarray, step: float,
                     gravity: float) -> Perceived:
    """The core's perception model of a motion (specific force and body rates)."""
    return perceive(force, rate, step, gravity)


#: The score's measures per axis, as the table's rows name them: (label, format).
MEASURES = (("RMS error", "{:.3f}"), ("correlation", "{:+.2f}"), ("delay [s]", "{:+.2f}"),
            ("false cue [s]", "{:.1f}"))


def score_table(scores: dict[str, CueScore], notes: list[str] | tuple[str, ...] = ()
                ) -> reports.Table:
    """Per measure one row per algorithm, side by side (RMS error of the perceived cue in
    m/s² or deg/s, correlation, delay [s], false-cue time [s]), one column per axis, and each
    algorithm's total beside its RMS errors; ``notes`` end the verdict."""
    headers = ["measure", "algorithm",
               *(axis + ("\n[m/s²]" if axis.startswith("f_") else "\n[deg/s]") for axis in AXES),
               "total\n(lower is better)"]
    rows = []
    for k, (measure, form) in enumerate(MEASURES):
        for i, (name, score) in enumerate(scores.items()):
            row = [measure if i == 0 else "", name]
            for axis in AXES:
                a = score.axes[axis]
                value = (a.rms, a.correlation, a.delay_s, a.false_cue_s)[k]
                if k == 0 and not axis.startswith("f_"):
                    value = np.degrees(value)
                row.append("n/a" if np.isnan(value) else form.format(value))  # not defined
            row.append(f"{score.total:.3f}" if k == 0 else "")
            rows.append(row)
    verdict = "Perception score: " + ", ".join(f"{name} {score.total:.3f}"
                                               for name, score in scores.items())
    if len(scores) > 1:
        verdict += f"; best: {min(scores, key=lambda name: scores[name].total)}"
    return reports.Table(headers, rows, ". ".join([verdict, *notes]) + ".")


def _choices(items, tooltip: str) -> QComboBox:
    """A box of ``(shown, value, tooltip)`` items, each item with its own tooltip."""
    box = QComboBox()
    for index, (text, value, tip) in enumerate(items):
        box.addItem(text, value)
        box.setItemData(index, tip, Qt.ItemDataRole.ToolTipRole)
    box.setToolTip(tooltip + ":\n" + "\n".join(f"• {text}: {tip}" for text, _, tip in items))
    return box


def fit_values(item: pg.PlotItem, *values: np.ndarray) -> None:
    """The value axis of ``item`` automatic, or, where ``values`` span less than
    :data:`MIN_VALUE_SPAN`, that span about their middle (pyqtgraph's range limit alone
    widens it upward, the curves on the bottom edge)."""
    finite = np.concatenate([np.asarray(v, dtype=float).ravel() for v in values])
    finite = finite[np.isfinite(finite)]
    if finite.size and np.ptp(finite) < MIN_VALUE_SPAN:
        middle = 0.5 * (float(finite.min()) + float(finite.max()))
        item.setYRange(middle - MIN_VALUE_SPAN / 2, middle + MIN_VALUE_SPAN / 2, padding=0)
    else:
        item.enableAutoRange(axis="y")


def limited_spans(time: np.ndarray, limited: np.ndarray) -> list[tuple[float, float]]:
    """``(start, end)`` times [s] of each run of samples where ``limited`` is true."""
    flags = np.concatenate([[False], np.asarray(limited, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(flags.astype(np.int8)))
    starts, ends = edges[::2], edges[1::2] - 1
    step = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    return [(float(time[a]) - 0.5 * step, float(time[b]) + 0.5 * step)
            for a, b in zip(starts, ends, strict=True)]


def limited_starts(limited: np.ndarray) -> np.ndarray:
    """Indices of the first sample of each run where ``limited`` is true."""
    flags = np.asarray(limited, dtype=bool)
    return np.flatnonzero(flags & ~np.concatenate([[False], flags[:-1]]))


def _shown(name: str, doc: str, plots: bool = True) -> property:
    """A read-only view of the panel's ``_name``, brought up to date before it is read."""
    def get(panel: CuePanel):
        panel.before_reading()
        if plots:
            panel._ensure_plots()
        return getattr(panel, f"_{name}")
    return property(get, doc=doc)


class CuePanel(QWidget):
    """Flight model vs cues. ``timeRequested(float)`` when a cursor is dragged;
    ``mpcModeChanged()`` when the MPC's prediction or tracking is chosen;
    ``tunedRequested()`` when *Open tuned washout…* is clicked."""

    timeRequested = Signal(float)
    mpcModeChanged = Signal()
    tunedRequested = Signal()

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self._empty = False  # showing no aircraft motion
        self.canvas = pg.GraphicsLayoutWidget()
        self.canvas.setBackground("w")
        self._info = QLabel("")
        self._info.setWordWrap(True)
        self.key = QLabel(KEY)
        self.key.setWordWrap(True)
        self.algorithm = _choices(ALGORITHMS, "The cueing algorithm played (its command is "
                                  "simulated, drawn in 3D and in the plots)")
        self.prediction = _choices(PREDICTIONS, "How the MPC predicts the aircraft's motion "
                                   "over its horizon (the next "
                                   f"{_MPC.horizon * _MPC.step:.1f} s)")
        self.tracking = _choices(TRACKINGS, "What the MPC's cost makes match the aircraft")
        for box, default in ((self.prediction, _MPC.prediction), (self.tracking, _MPC.tracking)):
            box.setCurrentIndex(max(0, box.findData(default)))  # the core's defaults
        self.mpc = MpcRunner()
        #: Which tuned set is scored, and how it was made (the table's row says it too).
        self.tuned_text = ("", "")
        #: Shown only when the tuned set is not for this platform, or cannot be cued.
        self._tuned_warning = QLabel("")
        self._tuned_warning.setWordWrap(True)
        self._tuned_warning.setStyleSheet("color: #c0201e;")
        self._tuned_warning.hide()
        self.open_tuned = QPushButton("Open tuned washout…")
        self.open_tuned.setToolTip("Score another tuned washout: a 'hexamodel tune --out' "
                                   "folder's tuned.toml, or the [washout] table of any "
                                   "platform TOML")
        self._scores = TablePanel()
        self._scores.setToolTip("The core's perception score (hexamodel.cueing.perception."
                                "score_cues) of each algorithm's cues against the aircraft's "
                                "motion, both perceived: the classical washout with the "
                                "platform's [washout], the tuned classical washout, the MPC."
                                "\nn/a: not defined (a correlation or delay of an axis "
                                "without signal; a delay where the aircraft's motion stays "
                                "below the threshold, nothing felt to be late for)")
        controls = QHBoxLayout()
        controls.addWidget(QLabel("  Algorithm:"))
        controls.addWidget(self.algorithm)
        controls.addSpacing(12)
        controls.addWidget(QLabel("MPC prediction:"))
        controls.addWidget(self.prediction)
        controls.addWidget(QLabel("tracks the"))
        controls.addWidget(self.tracking)
        controls.addStretch(1)
        status = QHBoxLayout()
        status.addSpacing(6)
        status.addWidget(self.mpc, stretch=1)
        status.addSpacing(8)
        status.addWidget(self.open_tuned)
        self.splitter = splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.addWidget(self.canvas)
        splitter.addWidget(self._scores)
        splitter.setStretchFactor(0, 3)
        splitter.setStretchFactor(1, 1)
        splitter.setSizes([560, 290])  # until the table says what it needs (_fit_scores)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(controls)
        layout.addLayout(status)
        layout.addWidget(self._tuned_warning)
        layout.addWidget(self._info)
        layout.addWidget(self.key)
        layout.addWidget(splitter, stretch=1)
        self.prediction.currentIndexChanged.connect(lambda _: self.mpcModeChanged.emit())
        self.tracking.currentIndexChanged.connect(lambda _: self.mpcModeChanged.emit())
        self.open_tuned.clicked.connect(self.tunedRequested)
        self._items: dict[str, pg.PlotItem] = {}
        self._aircraft_curves: dict[str, pg.PlotDataItem] = {}
        self._cue_curves: dict[str, pg.PlotDataItem] = {}
        #: The perceived signals' plots and curves, by the same keys.
        self._perceived_items: dict[str, pg.PlotItem] = {}
        self._perceived_aircraft_curves: dict[str, pg.PlotDataItem] = {}
        self._perceived_cue_curves: dict[str, pg.PlotDataItem] = {}
        self._score: dict[str, CueScore] = {}
        self._perceived: dict[int, tuple[object, Perceived]] = {}
        self._cursors: dict[str, pg.InfiniteLine] = {}
        self._marks: dict[str, pg.ScatterPlotItem] = {}
        self._spans: list[tuple[float, float]] = []
        #: ``(start, end)`` [s] of the stretches where the MPC played fell back.
        self._fallback_spans: list[tuple[float, float]] = []
        self._bands: dict[str, list[pg.LinearRegionItem]] = {}
        self._time = 0.0  # where the cursors are [s]
        #: Called before the panel's contents are read (the window brings them up to date).
        self.before_reading: Callable[[], None] = lambda: None
        self.show_cueing(None, None)

    def _ensure_plots(self) -> None:
        """Make the twelve plots the first time they are shown or needed (most of the
        panel's making: not for a window whose cues are never looked at)."""
        if self._items:
            return
        for number, (key, title, unit) in enumerate(LAYOUT):
            row, column = divmod(number, 2)
            self._make_plot(key, title, unit, row, column)
        first = self._items["f_x"]
        for item in [*self._items.values(), *self._perceived_items.values()]:
            if item is not first:
                item.setXLink(first)
        self.show_time(self._time)

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        self._ensure_plots()
        super().showEvent(event)

    # What the panel shows, read through these: brought up to date first (and the plots
    # made, for the plots' items); the panel itself uses the underscored names.
    items = _shown("items", "The flight model's and cues' plots, by axis key.")
    aircraft_curves = _shown("aircraft_curves", "The flight model's curves, by axis key.")
    cue_curves = _shown("cue_curves", "The cues' curves, by axis key.")
    perceived_items = _shown("perceived_items", "The perceived signals' plots, by axis key.")
    perceived_aircraft_curves = _shown("perceived_aircraft_curves",
                                       "The perceived flight model's curves, by axis key.")
    perceived_cue_curves = _shown("perceived_cue_curves",
                                  "The perceived cues' curves, by axis key.")
    marks = _shown("marks", "The marks where the safety layer starts acting, by axis key.")
    cursors = _shown("cursors", "The time cursors, by plot key.")
    spans = _shown("spans", "``(start, end)`` [s] of the stretches the safety layer acted.",
                   plots=False)
    fallback_spans = _shown("fallback_spans", "``(start, end)`` [s] of the stretches where "
                            "the MPC played fell back.", plots=False)
    score = _shown("score", "The perception score of each algorithm scored, by name.",
                   plots=False)
    scores = _shown("scores", "The score table's panel.", plots=False)
    info = _shown("info", "The line saying what is played.", plots=False)
    tuned_warning = _shown("tuned_warning", "Shown only when the tuned set is not for this "
                           "platform, or cannot be cued.", plots=False)

    @property
    def algorithm_key(self) -> str:
        """The chosen algorithm: ``"classical"`` or ``"mpc"``."""
        return self.algorithm.currentData()

    @property
    def mpc_mode(self) -> tuple[str, str]:
        """The MPC's ``(prediction, tracking)`` chosen, as ``MpcParameters`` spells them."""
        return self.prediction.currentData(), self.tracking.currentData()

    def show_tuned(self, label: str, description: str, differences: list[str],
                   problem: str = "") -> None:
        """Say which tuned washout is scored (``label``; ``description``: how it was made, the
        tooltip of its row in the table), and warn when the platform differs from the one it
        was tuned for (the ``differences``' names) or it cannot be cued (``problem``)."""
        self.tuned_text = (label, description)
        self.open_tuned.setToolTip(f"Scored now: {label}.\n\nScore another tuned washout: a "
                                   "'hexamodel tune --out' folder's tuned.toml, or the "
                                   "[washout] table of any platform TOML")
        warnings = []
        if differences:
            shown = ", ".join(differences[:4]) + (", …" if len(differences) > 4 else "")
            warnings.append(f"The tuned classical washout ({label}) was tuned for another "
                            f"platform: this one differs in {len(differences)} parameter(s) "
                            f"({shown}).")
        if problem:
            warnings.append(f"The tuned classical washout ({label}) cannot be cued: {problem}")
        self._tuned_warning.setText("  " + " ".join(warnings))
        self._tuned_warning.setToolTip(description)
        self._tuned_warning.setVisible(bool(warnings))

    def _make_plot(self, key: str, title: str, unit: str, row: int, column: int) -> None:
        item = self._plot_item(key, f"{title} [{unit}]", row, 2 * column)
        self._aircraft_curves[key] = item.plot(pen=AIRCRAFT_PEN, autoDownsampleFactor=1.0)
        self._cue_curves[key] = item.plot(pen=CUE_PEN, autoDownsampleFactor=1.0)
        marks = pg.ScatterPlotItem(symbol="t", size=11, pen=LIMITED_PEN,
                                   brush=pg.mkBrush(200, 30, 30))
        item.addItem(marks)
        self._marks[key] = marks
        self._items[key] = item
        perceived = self._plot_item(f"{key}~", f"{key} perceived [{unit}]", row, 2 * column + 1)
        self._perceived_aircraft_curves[key] = perceived.plot(pen=AIRCRAFT_PEN,
                                                              autoDownsampleFactor=1.0)
        self._perceived_cue_curves[key] = perceived.plot(pen=CUE_PEN, autoDownsampleFactor=1.0)
        self._perceived_items[key] = perceived

    def _plot_item(self, key: str, title: str, row: int, column: int) -> pg.PlotItem:
        item = self.canvas.addPlot(row=row, col=column, enableMenu=False)  # (no menu made)
        fitting_title(item, title)
        item.showGrid(x=True, y=True, alpha=0.25)
        item.setDownsampling(auto=True, mode="peak")
        item.setClipToView(True)
        item.getAxis("left").setWidth(AXIS_WIDTH)  # the linked time axes line up
        item.setLimits(minYRange=MIN_VALUE_SPAN)  # (the auto range widens to it)
        item.setMinimumWidth(60)
        if row == 2:
            item.setLabel("bottom", "time", units="s")
        else:  # linked to the bottom row's, which says the time (with its unit's prefix)
            item.getAxis("bottom").setStyle(showValues=False)
        cursor = pg.InfiniteLine(angle=90, pen=CURSOR_PEN, movable=True,
                                 hoverPen=pg.mkPen((0, 90, 200), width=3))
        cursor.sigDragged.connect(lambda line: self.timeRequested.emit(float(line.value())))
        item.addItem(cursor, ignoreBounds=True)
        self._cursors[key] = cursor
        self._bands[key] = []
        return item

    def show_cueing(self, motion: AircraftMotion | None, cueing: CueingResult | None,
                    gravity: float = 9.80665,
                    compare: dict[str, CueingResult | None] | None = None,
                    playing: str = "classical washout") -> None:
        """Plot ``motion`` (the flight model) against ``cueing`` (the core's result for it),
        both also as perceived, and score each cueing of ``compare`` (name: result, None
        where not computed; default ``{"classical": cueing}``); an MPC's result (one with
        ``fallback``) also says how many samples fell back, and the one played shades them.
        With None, empty plots and a hint."""
        if motion is None or cueing is None:
            if self._empty:  # already so (every platform edit of a trajectory comes here)
                return
            self._empty = True
            for key in self._items:
                for curves in (self._aircraft_curves, self._cue_curves,
                               self._perceived_aircraft_curves, self._perceived_cue_curves):
                    curves[key].setData([], [])
                self._marks[key].setData([], [])
            self._show_spans(np.zeros(0), np.zeros(0, dtype=bool), None)
            self._perceived.clear()
            self._score = {}
            self._show_scores(reports.Table([], [], "No perception score: no aircraft "
                                                "motion."))
            self._info.setText("  No aircraft motion: load a flight CSV or fly JSBSim "
                               "(Trajectory menu or Aircraft… below) to see the cues.")
            return
        self._empty = False
        self._ensure_plots()
        time = motion.time
        flight = self.flight_values(motion.specific_force, motion.angular_rate)
        felt = self.flight_values(cueing.cue_specific_force, cueing.cue_angular_rate)
        starts = limited_starts(cueing.limited)
        aircraft = self._perceive(motion, motion.specific_force, motion.angular_rate,
                                  motion.step, gravity)
        cue = self._perceive(cueing, cueing.cue_specific_force, cueing.cue_angular_rate,
                             motion.step, gravity)
        flight_perceived = self.flight_values(aircraft.specific_force, aircraft.angular_rate)
        felt_perceived = self.flight_values(cue.specific_force, cue.angular_rate)
        for key in self._items:
            self._aircraft_curves[key].setData(time, flight[key])
            self._cue_curves[key].setData(time, felt[key])
            self._marks[key].setData(time[starts], felt[key][starts])
            self._perceived_aircraft_curves[key].setData(time, flight_perceived[key])
            self._perceived_cue_curves[key].setData(time, felt_perceived[key])
            fit_values(self._items[key], flight[key], felt[key])
            fit_values(self._perceived_items[key], flight_perceived[key], felt_perceived[key])
        compare = {CLASSICAL: cueing} if compare is None else compare
        self._score = {}
        notes = [f"{TUNED}: {self.tuned_text[0]}"] if TUNED in compare else []
        for name, result in compare.items():
            if result is None:
                notes.append(f"{name}: not computed yet")
                continue
            perceived_cue = self._perceive(result, result.cue_specific_force,
                                           result.cue_angular_rate, motion.step, gravity)
            self._score[name] = score_cues(aircraft, perceived_cue, motion.step)
            if hasattr(result, "fallback"):
                notes.append(f"MPC: {fallback_text(result)}")
        self._show_scores(score_table(self._score, notes))
        self._forget(motion, cueing, *compare.values())
        self._items["f_x"].setXRange(float(time[0]), float(time[-1]), padding=0.01)
        self._show_spans(time, cueing.limited, getattr(cueing, "fallback", None))
        share = 100.0 * float(np.mean(cueing.limited))
        acting = (f"safety layer acting on {share:.2f} % of the samples, in "
                  f"{len(self._spans)} stretch(es)" if self._spans else
                  "the safety layer never had to act")
        self._info.setText(f"  Playing the command of the {playing}: {len(time)} samples; "
                           f"{acting}.")

    def _show_scores(self, table: reports.Table) -> None:
        """The score table, its algorithms' cells saying what each is, and every row in
        view (the splitter gives the table the height it needs when its rows change)."""
        rows_before = self._scores.table.rowCount()
        self._scores.show_table(table)
        grid = self._scores.table
        what = {CLASSICAL: "The classical washout with the platform's [washout] parameters "
                           "(the tree's washout group)",
                TUNED: f"The tuned classical washout: {self.tuned_text[0]}\n\n"
                       f"{self.tuned_text[1]}"}
        for r in range(grid.rowCount()):
            item = grid.item(r, 1)
            item.setToolTip(what.get(item.text(), item.text()))
        if grid.rowCount() != rows_before:
            self._fit_scores()

    def _fit_scores(self) -> None:
        """Give the score table the height its verdict, header and rows need (at most half
        the splitter), the plots the rest."""
        grid = self._scores.table
        panel = self._scores
        width = max(panel.width(), 400) - 8
        needed = (panel.verdict.heightForWidth(width) + grid.horizontalHeader().sizeHint().height()
                  + sum(grid.rowHeight(r) for r in range(grid.rowCount()))
                  + 2 * grid.frameWidth() + 8 + panel.layout().spacing() + 2)
        sizes = self.splitter.sizes()
        total = sum(sizes)
        if total > 0:
            below = min(needed, total // 2)
            self.splitter.setSizes([total - below, below])

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt's name
        super().resizeEvent(event)
        self._fit_scores()

    def _perceive(self, owner, force, rate, step: float, gravity: float) -> Perceived:
        """The perceived motion of ``owner`` (a flight or a cueing result), computed once."""
        known = self._perceived.get(id(owner))
        if known is None or known[0] is not owner:
            known = (owner, perceived_motion(force, rate, step, gravity))
            self._perceived[id(owner)] = known
        return known[1]

    def _forget(self, *owners) -> None:
        keep = {id(owner) for owner in owners if owner is not None}
        for key in list(self._perceived):
            if key not in keep:
                del self._perceived[key]

    @staticmethod
    def flight_values(force: np.ndarray, rate: np.ndarray) -> dict[str, np.ndarray]:
        """The plotted columns: force [m/s²] and rates converted to [deg/s]."""
        values = {f"f_{axis}": force[:, k] for k, axis in enumerate("xyz")}
        values.update({axis: np.degrees(rate[:, k]) for k, axis in enumerate("pqr")})
        return values

    def _show_spans(self, time: np.ndarray, limited: np.ndarray,
                    fallback: np.ndarray | None) -> None:
        self._spans = limited_spans(time, limited) if time.size else []
        self._fallback_spans = (limited_spans(time, fallback)
                               if time.size and fallback is not None else [])
        for key, item in self._items.items():
            for band in self._bands[key]:
                item.removeItem(band)
            self._bands[key] = []
            for spans, brush in ((self._fallback_spans, FALLBACK_BRUSH),
                                 (self._spans, LIMITED_BRUSH)):
                for span in spans:
                    band = pg.LinearRegionItem(span, movable=False, brush=brush,
                                               pen=pg.mkPen(None))
                    band.setZValue(-10)
                    item.addItem(band, ignoreBounds=True)
                    self._bands[key].append(band)

    def show_time(self, time: float) -> None:
        """Put every cursor at ``time`` [s]."""
        self._time = time
        for cursor in self._cursors.values():
            cursor.blockSignals(True)
            cursor.setValue(time)
            cursor.blockSignals(False)

    @property
    def cursor_time(self) -> float:
        return float(self._cursors["f_x"].value()) if self._cursors else self._time
