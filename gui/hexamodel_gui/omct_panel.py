"""The Objective Motion Cueing Test of the current platform and washout, as Bode plots.

:func:`hexamodel.cueing.omct.run_omct` runs on a :class:`~hexamodel_gui.jobs.JobSlot` (progress
bar, *Cancel*), again once the edits of the platform or the washout pause, and only while the
tab is shown (a change made while it is hidden is measured when it is shown again). The ten
tests are drawn as gain (log-log) and phase against frequency, limited points as red crosses,
and the fidelity regions of :func:`hexamodel.cueing.omct.read_regions` where they give bounds
(the shipped file gives none).

The runs are made in the worker thread itself (``workers=1``), not in the core's process pool:
from a thread the pool has to spawn its processes, which re-imports the program's main module
(``python -m hexamodel`` has no main guard) and starts a fresh interpreter per process.
Cancelling stops at the end of the frequency being run (under 2 s on the commanded chain); a
cancelled run is not waited for when the configuration changes: its result is dropped.
"""

from __future__ import annotations

import time

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QFont
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from hexamodel import Platform, WashoutParameters
from hexamodel.cueing.omct import (
    CHAINS,
    TESTS,
    OmctOptions,
    OmctRegions,
    OmctResult,
    read_regions,
    run_omct,
)
from hexamodel.plotting.omct import (
    PHASE_CONVENTION,
    gain_limits,
    gain_unit,
    unwrapped_steps,
)

from .axes import LogAxis, fitting_title
from .jobs import JobSlot

#: Quiet time after a change before the OMCT is run again [ms].
SETTLE_MS = 600
#: How the signals are written in the titles.
SYMBOLS = {"phi": "φ", "theta": "θ", "psi": "ψ", "f_x": "f_x", "f_y": "f_y", "f_z": "f_z"}
GAIN_PEN = pg.mkPen((31, 119, 180), width=1.6)
LIMITED_PEN = pg.mkPen((200, 30, 30), width=1.5)
REGION_PEN = pg.mkPen((40, 150, 60), width=1.2, style=Qt.PenStyle.DashLine)
REGION_BRUSH = pg.mkBrush(40, 150, 60, 45)
TICK_FONT = QFont()
TICK_FONT.setPointSize(7)
#: Columns of the grid of tests (each test: gain above phase).
COLUMNS = 5
#: Room left of the lowest and right of the highest frequency, in decades.
X_MARGIN_DECADES = 0.2
#: Width of the value axes [px]: the widest label, ``0.001`` or ``10⁻⁴``, fits.
AXIS_WIDTH = 36


def title(test) -> str:
    """``"1: θ → θ"``."""
    return f"{test.number}: {SYMBOLS[test.input]} → {SYMBOLS[test.output]}"


def omct_job(platform: Platform, washout: WashoutParameters, chain: str,
             frequencies: tuple[int, ...] | None):
    """A :class:`Worker` job running the core's OMCT in the calling thread."""
    def job(progress):
        return run_omct(platform, washout, options=OmctOptions(chain=chain), workers=1,
                        progress=progress, frequencies=frequencies)
    return job


class OmctPanel(QWidget):
    """Bode plots of the ten OMCT tests. ``computed(OmctResult)`` when a run is done."""

    computed = Signal(object)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        #: Frequency indices to run (None: all twelve); the tests use a few.
        self.frequencies: tuple[int, ...] | None = None
        self.regions: OmctRegions = read_regions()
        self.result: OmctResult | None = None
        self.jobs = JobSlot(self)
        self._platform: Platform | None = None
        self._washout: WashoutParameters | None = None
        self._stale = False
        self._started = 0.0

        self.info = QLabel("")
        self.info.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.chain = QComboBox()
        self.chain.addItems(list(CHAINS))
        self.chain.setToolTip("commanded: washout and safety layer (about 15 s);\n"
                              "platform: also the leg servo and the platform's dynamics "
                              "(minutes)")
        self.run_button = QPushButton("Run")
        self.cancel = QPushButton("Cancel")
        self.cancel.setEnabled(False)
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setTextVisible(False)
        self.progress.setMaximumWidth(160)
        self.progress.setVisible(False)  # shown while a run is on: the summary needs the room
        controls = QHBoxLayout()
        controls.addWidget(self.info, stretch=1)
        controls.addWidget(QLabel("chain"))
        for widget in (self.chain, self.progress, self.run_button, self.cancel):
            controls.addWidget(widget)
        self.key = QLabel("")
        self.key.setWordWrap(True)  # never wider than the tab
        self.key.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.canvas = pg.GraphicsLayoutWidget()
        self.canvas.setBackground("w")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(controls)
        layout.addWidget(self.key)
        layout.addWidget(self.canvas, stretch=1)

        self.gain_plots: list[pg.PlotItem] = []
        self.phase_plots: list[pg.PlotItem] = []
        self.gain_curves: list[pg.PlotDataItem] = []
        self.phase_curves: list[pg.PlotDataItem] = []
        self.gain_marks: list[pg.ScatterPlotItem] = []
        self.phase_marks: list[pg.ScatterPlotItem] = []
        self._region_items: list[tuple[pg.PlotItem, object]] = []

        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self.compute)
        self.jobs.progress.connect(self._progressed)
        self.jobs.done.connect(self._show)
        self.jobs.failed.connect(self._failed)
        self.jobs.ended.connect(self._ended)
        self.run_button.clicked.connect(self.compute)
        self.cancel.clicked.connect(self._cancel_clicked)
        self.chain.currentTextChanged.connect(self._chain_changed)
        self.info.setText("  The OMCT runs when this tab is shown.")
        self._show_key()

    def _ensure_plots(self) -> None:
        """Make the twenty plots, the first time they are needed (it takes a while: not
        for a window whose OMCT is never looked at)."""
        if self.gain_plots:
            return
        for i, test in enumerate(TESTS):
            block, column = divmod(i, COLUMNS)
            self._make_plots(test, 2 * block, column)
        first = self.gain_plots[0]
        for item in self.gain_plots[1:] + self.phase_plots:
            item.setXLink(first)

    def _make_plots(self, test, row: int, column: int) -> None:
        gain = self.canvas.addPlot(row=row, col=column, enableMenu=False, axisItems={
            "left": LogAxis("left"), "bottom": LogAxis("bottom")})  # (no menu made)
        phase = self.canvas.addPlot(row=row + 1, col=column, enableMenu=False,
                                    axisItems={"bottom": LogAxis("bottom")})
        fitting_title(gain, f"{title(test)}<br>gain [{gain_unit(test)}]")
        for item, what in ((gain, f"gain [{gain_unit(test)}]"), (phase, "phase [deg]")):
            item.showGrid(x=True, y=True, alpha=0.25)
            item.setToolTip(f"test {title(test)}: {what} against ω [rad/s]")
            for side in ("left", "bottom"):
                axis = item.getAxis(side)
                axis.enableAutoSIPrefix(False)
                axis.setStyle(tickFont=TICK_FONT)
            item.getAxis("left").setWidth(AXIS_WIDTH)
            item.setMinimumWidth(40)
        gain.setLogMode(x=True, y=True)
        phase.setLogMode(x=True, y=False)
        phase.setYRange(-180, 180, padding=0.05)
        phase.getAxis("left").setTicks([[(v, f"{v}") for v in (-180, -90, 0, 90, 180)]])
        if row == 2:
            phase.setLabel("bottom", "ω [rad/s]")
        self.gain_curves.append(gain.plot(pen=GAIN_PEN, symbol="o", symbolSize=4,
                                          symbolBrush=(31, 119, 180), symbolPen=None))
        self.phase_curves.append(phase.plot(pen=GAIN_PEN, symbol="o", symbolSize=4,
                                            symbolBrush=(31, 119, 180), symbolPen=None))
        for item, marks in ((gain, self.gain_marks), (phase, self.phase_marks)):
            scatter = pg.ScatterPlotItem(symbol="x", size=10, pen=LIMITED_PEN,
                                         brush=pg.mkBrush(200, 30, 30))
            item.addItem(scatter)
            marks.append(scatter)
        self.gain_plots.append(gain)
        self.phase_plots.append(phase)

    # -- when to run -------------------------------------------------------------------------

    def set_configuration(self, platform: Platform, washout: WashoutParameters) -> None:
        """A new platform or washout: the shown OMCT is out of date; run again once the edits
        pause (if the tab is shown; else when it is)."""
        self._platform, self._washout = platform, washout
        self._stale = True
        self._retire()
        if self.isVisible():
            self._settle.start()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        self._ensure_plots()
        super().showEvent(event)
        if self._stale and not self.jobs.running and not self._settle.isActive():
            self._settle.start()

    def _chain_changed(self, _chain: str) -> None:
        if self._platform is not None:
            self.set_configuration(self._platform, self._washout)

    @property
    def pending(self) -> bool:
        """True while a run is scheduled or running."""
        return self._settle.isActive() or self.jobs.running

    @property
    def worker(self):
        """The running measurement's worker, or None."""
        return self.jobs.worker

    def compute(self) -> None:
        """Run the OMCT now on a worker (dropping any other run)."""
        self._retire()
        platform, washout = self._platform, self._washout
        if platform is None:
            return
        chain = self.chain.currentText()
        self._stale = False
        self._started = time.perf_counter()
        self.progress.setValue(0)
        self.progress.setVisible(True)
        self.cancel.setEnabled(True)
        self.info.setText(f"  running the OMCT ({chain} chain)…")
        self.jobs.start(omct_job(platform, washout, chain, self.frequencies))

    def _retire(self) -> None:
        """Stop the scheduled run and ask the running one to stop, without waiting for it
        (its result is dropped)."""
        self._settle.stop()
        self.jobs.retire()
        self.cancel.setEnabled(False)
        self.progress.setVisible(False)

    def _cancel_clicked(self) -> None:
        self._retire()
        self.info.setText("  cancelled")

    def stop(self) -> None:
        """Cancel every run and wait for their threads (closing the window)."""
        self._settle.stop()
        self.jobs.stop()
        self.cancel.setEnabled(False)

    # -- results -----------------------------------------------------------------------------

    def _progressed(self, fraction: float) -> None:
        self.progress.setValue(int(1000 * fraction))

    def _failed(self, message: str) -> None:
        self.info.setText(f"  failed: {message}")

    def _ended(self) -> None:
        self.cancel.setEnabled(False)
        self.progress.setVisible(False)

    def _show(self, result: OmctResult) -> None:
        self.show_result(result)
        seconds = time.perf_counter() - self._started
        measured = np.isfinite(result.gain)
        limited = int(np.count_nonzero(result.limited & measured))
        self.progress.setValue(1000)
        self.info.setText(f"  {result.chain} chain: {int(measured.sum())} points, "
                          f"{limited} limited, {seconds:.1f} s")
        self.info.setToolTip(f"OMCT of the {result.chain} chain: {int(measured.sum())} points "
                             f"measured, {limited} limited, in {seconds:.1f} s")
        self.computed.emit(result)

    def show_result(self, result: OmctResult) -> None:
        """Draw ``result`` (the core's :class:`OmctResult`)."""
        self._ensure_plots()
        self.result = result
        omega = result.frequencies
        limited = result.limited
        for i in range(len(TESTS)):
            gain, phase = result.gain[i], result.phase_deg[i]
            ok = np.isfinite(gain) & (gain > 0)
            self.gain_curves[i].setData(omega[ok], gain[ok])
            ok_phase = np.isfinite(phase)
            # as the core gives it, in (-180, 180], the line broken where it wraps
            self.phase_curves[i].setData(omega[ok_phase], phase[ok_phase],
                                         connect=unwrapped_steps(phase[ok_phase]))
            bad = limited[i] & ok
            # scatter items are not log-transformed by the plot: give them log10 coordinates
            self.gain_marks[i].setData(np.log10(omega[bad]), np.log10(gain[bad]))
            bad_phase = limited[i] & ok_phase
            self.phase_marks[i].setData(np.log10(omega[bad_phase]), phase[bad_phase])
            # every point inside, with a margin (as in the report's figure)
            low, high = gain_limits(gain[ok])
            self.gain_plots[i].setYRange(np.log10(low), np.log10(high), padding=0)
        self.gain_plots[0].setXRange(np.log10(omega[0]) - X_MARGIN_DECADES,
                                     np.log10(omega[-1]) + X_MARGIN_DECADES, padding=0)
        self._show_regions(omega)

    def _show_key(self) -> None:
        regions = self.regions
        where = ((f"fidelity region ({regions.source})" if regions.source else
                  "fidelity region") if regions.defined() else
                 "no fidelity regions given (the shipped file has none)")
        self.key.setText("  <span style='color:#1f77b4'>&#9473;&#9473; gain, "
                         f"{PHASE_CONVENTION}</span> "
                         "&nbsp; <span style='color:#c81e1e'>&#10005; limited (safety layer "
                         "or tilt limits acted)</span> &nbsp; "
                         f"<span style='color:#28963c'>&#9632; {where}</span>")

    def _show_regions(self, omega: np.ndarray) -> None:
        self._show_key()
        for item, region in self._region_items:
            item.removeItem(region)
        self._region_items = []
        regions = self.regions
        for i in range(len(TESTS)):
            self._region(self.gain_plots[i], omega, regions.gain_min[i], regions.gain_max[i],
                         log=True)
            self._region(self.phase_plots[i], omega, regions.phase_min_deg[i],
                         regions.phase_max_deg[i], log=False)

    def _region(self, item: pg.PlotItem, omega, low, high, log: bool) -> None:
        """The bounds as dashed lines, and the band between them filled where both exist
        (in the plot's own log10 coordinates where the axis is logarithmic)."""
        x = np.log10(omega)

        def y(values):
            values = np.asarray(values, dtype=float)
            if not log:
                return values
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(values > 0, np.log10(values), np.nan)

        low, high = y(low), y(high)
        for bound in (low, high):
            if np.any(np.isfinite(bound)):
                line = pg.PlotCurveItem(x, bound, pen=REGION_PEN, connect="finite")
                item.addItem(line, ignoreBounds=True)
                self._region_items.append((item, line))
        both = np.isfinite(low) & np.isfinite(high)
        if np.count_nonzero(both) >= 1:
            # one polygon per run of consecutive frequencies with both bounds
            edges = np.flatnonzero(np.diff(np.concatenate([[0], both.astype(int), [0]])))
            for start, end in zip(edges[::2], edges[1::2], strict=True):
                xs, lo, hi = x[start:end], low[start:end], high[start:end]
                if xs.size == 1:  # a single frequency: a short bar
                    xs = np.array([xs[0] - 0.03, xs[0] + 0.03])
                    lo, hi = np.repeat(lo, 2), np.repeat(hi, 2)
                band = pg.FillBetweenItem(pg.PlotCurveItem(xs, lo), pg.PlotCurveItem(xs, hi),
                                          brush=REGION_BRUSH)
                band.setZValue(-10)
                item.addItem(band, ignoreBounds=True)
                self._region_items.append((item, band))
