"""Analysis panels: tables (trajectory summary, motion envelope) and the workspace slice."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QFontMetrics
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSizePolicy,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from hexamodel import Platform

from . import reports
from .jobs import JobSlot

#: Grid sizes of the workspace slice: computed on every platform change, and on request.
COARSE_POINTS, FINE_POINTS = 61, 401
#: Quiet time after a platform change before the slice is recomputed [ms].
SETTLE_MS = 300


class TablePanel(QWidget):
    """A read-only table with a verdict line above it. Every column is at least as wide as
    its widest text (none is cut short, scrolling sideways when the table needs more room
    than it has); the room left over is shared among the columns, or with ``fit_contents``
    left free."""

    def __init__(self, fit_contents: bool = False, parent=None) -> None:
        super().__init__(parent)
        self.fit_contents = fit_contents
        self._shown: reports.Table | None = None
        self._content_widths: list[int] = []  # per column, its widest text's (or header's)
        self.verdict = QLabel("")
        self.verdict.setWordWrap(True)
        self.table = QTableWidget()
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.verticalHeader().setVisible(False)
        self.table.horizontalHeader().setMinimumSectionSize(30)
        self.table.setStyleSheet("QTableWidget { font-size: 8pt; } "
                                 "QHeaderView::section { font-size: 8pt; padding: 1px; }")
        self.table.setWordWrap(False)
        self.table.setAlternatingRowColors(True)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.verdict)
        layout.addWidget(self.table)

    def show_table(self, table: reports.Table) -> None:
        if table == self._shown:  # the same cells: nothing to lay out again
            return
        before, self._shown = self._shown, table
        if self.verdict.text() != table.verdict:  # (a wrapped label lays its panel out again)
            self.verdict.setText(table.verdict)
        colour = "#1b7f3b" if table.ok else "#c0201e"
        style = f"font-weight: bold; color: {colour};"
        if self.verdict.styleSheet() != style:  # a new style sheet restyles the panel
            self.verdict.setStyleSheet(style)
        if (before is not None and before.headers == table.headers
                and [len(row) for row in before.rows] == [len(row) for row in table.rows]):
            # The same grid (an edit): set the cells whose text changed only, so that the
            # rows keep their heights and the columns are set again only where they must be
            # (setting a width lays out and repaints the whole panel).
            changed = set()
            for r, (old, new) in enumerate(zip(before.rows, table.rows, strict=True)):
                for c, text in enumerate(new):
                    if text != old[c]:
                        item = self.table.item(r, c)
                        item.setText(text)
                        item.setToolTip(text)
                        changed.add(c)
            self._fit_columns(changed)
            return
        self.table.setColumnCount(len(table.headers))
        self.table.setHorizontalHeaderLabels(table.headers)
        self.table.setRowCount(len(table.rows))
        for r, row in enumerate(table.rows):
            for c, text in enumerate(row):
                item = QTableWidgetItem(text)
                item.setTextAlignment(Qt.AlignmentFlag.AlignCenter)
                item.setToolTip(text)
                self.table.setItem(r, c, item)
        self.table.resizeRowsToContents()
        self._fit_columns(range(len(table.headers)))

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt's name
        super().resizeEvent(event)
        self._fit_columns(range(self.table.columnCount()))

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        super().showEvent(event)  # (polished now: its style sheet's font is the one measured)
        self._fit_columns(range(self.table.columnCount()))

    def _fit_columns(self, changed=()) -> None:
        """Each column as wide as its text, and the spare width shared among them (as
        ``resizeColumnsToContents`` and then the share would make them); the text's width is
        measured again in the ``changed`` columns only, and a column is set only when its
        width changes (a width set lays out and repaints the whole panel)."""
        table = self.table
        columns = table.columnCount()
        if not columns:
            return
        header = table.horizontalHeader()
        if len(self._content_widths) != columns:
            self._content_widths, changed = [0] * columns, range(columns)
        for c in changed:
            self._content_widths[c] = max(table.sizeHintForColumn(c), header.sectionSizeHint(c))
        widths = list(self._content_widths)
        if not self.fit_contents:
            spare = table.viewport().width() - sum(widths)
            if spare > 0:
                widths = [width + spare // columns + (1 if c < spare % columns else 0)
                          for c, width in enumerate(widths)]
        for c, width in enumerate(widths):
            if table.columnWidth(c) != width:
                table.setColumnWidth(c, width)

    def cell(self, row: int, column: int) -> str:
        return self.table.item(row, column).text()


class WorkspacePanel(QWidget):
    """The constant-orientation workspace slice at the neutral height, computed on a worker
    thread with a progress bar and a cancel button. ``computed(WorkspaceSlice)`` when done."""

    computed = Signal(object)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self._plot: pg.PlotWidget | None = None  # made when first shown or drawn (_ensure_plot)
        self.info = QLabel("")
        self.info.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.fine = QPushButton(f"Fine ({FINE_POINTS}×{FINE_POINTS})")
        self.cancel = QPushButton("Cancel")
        self.cancel.setEnabled(False)
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setTextVisible(False)
        controls = QHBoxLayout()
        controls.addWidget(self.progress, stretch=1)
        for widget in (self.fine, self.cancel):
            controls.addWidget(widget)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        # The result on a line of its own: beside the bar and the buttons the narrow tab cut
        # it ('0.78 m² reachable at z = 1.60 r').
        layout.addWidget(self.info)
        layout.addLayout(controls)
        self._platform: Platform | None = None
        #: True while the slice shown is not the current platform's (computed when shown).
        self._stale = False
        self.jobs = JobSlot(self)
        self.slice: reports.WorkspaceSlice | None = None
        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(lambda: self.compute(COARSE_POINTS))
        self.fine.clicked.connect(lambda: self.compute(FINE_POINTS))
        self.cancel.clicked.connect(self.stop)
        self.jobs.progress.connect(self._progressed)
        self.jobs.done.connect(self._show)
        self.jobs.failed.connect(self._failed)
        self.jobs.ended.connect(self._ended)

    def _ensure_plot(self) -> None:
        """Make the slice's plot, image and colour bar the first time they are shown or
        drawn (a window whose slice is never looked at does without them)."""
        if self._plot is not None:
            return
        plot = self._plot = pg.PlotWidget(background="w", enableMenu=False)  # (no menu made)
        plot.setLabel("bottom", "x", units="m")
        plot.setLabel("left", "y", units="m")
        for side in ("left", "bottom"):
            plot.getAxis(side).enableAutoSIPrefix(False)
        plot.setToolTip("Reachable positions at the neutral height and orientation, "
                        "coloured by the condition number of the Jacobian")
        self._image = pg.ImageItem()
        plot.addItem(self._image)
        self._colour_bar = pg.ColorBarItem(values=(1.0, 10.0),
                                           colorMap=pg.colormap.get("viridis"),
                                           label="condition number", interactive=False)
        self._colour_bar.setImageItem(self._image, insert_in=plot.getPlotItem())
        # the bar's ends are the view's, its end labels centred on them: room above the view
        # for half a label, or the top one ('2.5') is cut at the widget's edge
        layout = plot.getPlotItem().layout
        left, _, right, bottom = layout.getContentsMargins()
        font = self._colour_bar.axis.style["tickFont"] or plot.font()
        layout.setContentsMargins(left, QFontMetrics(font).height() / 2 + 1, right, bottom)
        self.layout().addWidget(plot)
        plot.show()  # (at once, not when the event loop next runs: it is made while shown)
        self.layout().activate()  # its size now: the slice's range is fitted to it

    @property
    def plot(self) -> pg.PlotWidget:
        """The slice's plot (made first if need be)."""
        self._ensure_plot()
        return self._plot

    @property
    def image(self) -> pg.ImageItem:
        """The slice's image: the condition number where reachable."""
        self._ensure_plot()
        return self._image

    @property
    def colour_bar(self) -> pg.ColorBarItem:
        """The colour bar of the image's condition number."""
        self._ensure_plot()
        return self._colour_bar

    def set_platform(self, platform: Platform) -> None:
        """A new platform: recompute the coarse slice once the edits pause (so the worker
        does not compete with the plots' update for the interpreter), if the tab is shown,
        else when it is next shown; the slice being computed is dropped, not waited for."""
        self._settle.stop()
        self.jobs.retire()
        self.cancel.setEnabled(False)
        self._platform = platform
        self._stale = True
        if self.isVisible():
            self._settle.start()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        self._ensure_plot()
        super().showEvent(event)
        if self._stale and not self.jobs.running and not self._settle.isActive():
            self._settle.start()

    def compute(self, points: int) -> None:
        """Start computing the slice on a ``points`` x ``points`` grid (the one running is
        dropped)."""
        self._settle.stop()
        platform = self._platform
        if platform is None:
            return
        self._stale = False
        self.progress.setValue(0)
        self.cancel.setEnabled(True)
        self.info.setText(f"computing {points}×{points}…")
        self.jobs.start(lambda progress: reports.workspace_slice(platform, points, progress))

    @property
    def pending(self) -> bool:
        """True while a recomputation is scheduled or running."""
        return self._settle.isActive() or self.jobs.running

    @property
    def worker(self):
        """The running computation's worker, or None."""
        return self.jobs.worker

    def stop(self) -> None:
        """Cancel the running computation, if any, and wait for the threads."""
        self._settle.stop()
        if self.jobs.running:
            self.info.setText("cancelled")
        self.jobs.stop()
        self.cancel.setEnabled(False)

    def _progressed(self, fraction: float) -> None:
        self.progress.setValue(int(1000 * fraction))

    def _failed(self, message: str) -> None:
        self.info.setText(f"failed: {message}")

    def _ended(self) -> None:
        self.cancel.setEnabled(False)

    def _show(self, result: reports.WorkspaceSlice) -> None:
        self.slice = result
        condition = np.where(result.reachable, result.condition, np.nan)
        finite = condition[np.isfinite(condition)]
        low, high = (float(finite.min()), float(finite.max())) if finite.size else (1.0, 2.0)
        self.image.setImage(condition, autoLevels=False)
        self.colour_bar.setLevels((low, max(high, low * 1.01)))
        dx, dy = result.x[1] - result.x[0], result.y[1] - result.y[0]
        self.image.setRect(result.x[0] - dx / 2, result.y[0] - dy / 2,
                           dx * len(result.x), dy * len(result.y))
        self.plot.setAspectLocked(True)
        self.plot.autoRange()
        self.progress.setValue(1000)
        self.info.setText(f"{result.area:.2f} m² reachable at z = {result.height:.2f} m, "
                          f"condition {low:.2f}–{high:.2f}")
        self.info.setToolTip(self.info.text())
        self.computed.emit(result)
