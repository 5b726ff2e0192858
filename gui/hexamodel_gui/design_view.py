"""A ``hexamodel design --out DIR`` folder in the *Design* tab: its Pareto front as a scatter
of two objectives, the starting design marked; clicking a design loads its ``design-NNN.toml``
into the editor.

The folder is read as :meth:`hexamodel.analysis.design.DesignResult.save` writes it:
``pareto.csv`` (one row per Pareto design: file, variables, objectives, dominates_start) and
``comparison.json`` (the objectives' names, units and senses, and the starting design's
values). The GUI computes nothing here: it shows the core's numbers and opens its files.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from hexamodel._validate import plural

START_BRUSH = pg.mkBrush(220, 120, 0)
FRONT_BRUSH = pg.mkBrush(31, 119, 180)
DOMINATING_BRUSH = pg.mkBrush(40, 150, 60)
CHOSEN_PEN = pg.mkPen((200, 30, 30), width=2.5)


@dataclass(frozen=True)
class DesignFolder:
    """What a design run wrote: the Pareto designs' files and objectives, the start's."""

    folder: Path
    objectives: tuple[str, ...]
    units: tuple[str, ...]
    senses: tuple[str, ...]                 # "min" or "max" per objective
    files: tuple[Path, ...]                 # design-NNN.toml per Pareto design
    values: np.ndarray                      # (P, objectives)
    dominates_start: np.ndarray             # (P,) bool
    start: np.ndarray                       # (objectives,), NaN where unknown

    def label(self, k: int) -> str:
        """``"peak_force [N] (min)"``."""
        return f"{self.objectives[k]} [{self.units[k]}] ({self.senses[k]})"


def read_design_folder(folder: str | Path) -> DesignFolder:
    """Read ``pareto.csv`` and ``comparison.json`` of a design folder; ``ValueError`` says
    what is missing or malformed."""
    folder = Path(folder)
    pareto, comparison = folder / "pareto.csv", folder / "comparison.json"
    for path in (pareto, comparison):
        if not path.is_file():
            raise ValueError(f"{folder}: no {path.name} (not a 'hexamodel design --out' "
                             "folder?)")
    try:
        info = json.loads(comparison.read_text(encoding="utf-8"))
        objectives = tuple(str(o["name"]) for o in info["objectives"])
        units = tuple(str(o.get("unit", "")) for o in info["objectives"])
        senses = tuple(str(o.get("sense", "min")) for o in info["objectives"])
        start_values = info.get("start", {}).get("objectives", {})
    except (json.JSONDecodeError, KeyError, TypeError) as error:
        raise ValueError(f"{comparison}: not a design comparison ({error})") from None
    if not objectives:
        raise ValueError(f"{comparison}: no objectives")
    with pareto.open(encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    files, values, dominating = [], [], []
    for number, row in enumerate(rows, start=2):
        try:
            values.append([float(row[name]) for name in objectives])
            files.append(folder / row["design"])
        except (KeyError, TypeError, ValueError):
            raise ValueError(f"{pareto}: line {number}: expected the columns design, "
                             f"{', '.join(objectives)} with numbers") from None
        dominating.append(str(row.get("dominates_start", "")).strip().lower() == "true")
    start = np.array([float(start_values.get(name, np.nan)) for name in objectives])
    return DesignFolder(folder, objectives, units, senses, tuple(files),
                        np.array(values, dtype=float).reshape(len(rows), len(objectives)),
                        np.array(dominating, dtype=bool), start)


#: What the tab says before a folder is opened.
EMPTY_HINT = ("No design result open: <i>Open…</i> (or <i>Design → Open design result…</i>) "
              "a <tt>hexamodel design --out DIR</tt> folder, or start the GUI with "
              "<tt>--design DIR</tt>.")


class DesignPanel(QWidget):
    """The *Design* tab: the Pareto front of a design folder. ``designChosen(path)`` when a
    design is clicked (the window opens it as a configuration); ``openRequested()`` when
    *Open…* is pressed (the window asks for the folder)."""

    designChosen = Signal(object)
    openRequested = Signal()

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.design: DesignFolder | None = None
        self.x_axis, self.y_axis = QComboBox(), QComboBox()
        self.open_button = QPushButton("Open…")
        self.open_button.setToolTip("Open a 'hexamodel design --out' folder")
        self.folder = QLabel("")
        self.folder.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.info = QLabel(EMPTY_HINT)
        self.info.setWordWrap(True)
        self._plot: pg.PlotWidget | None = None  # made when first shown or drawn (_ensure_plot)
        self.open_button.clicked.connect(self.openRequested)
        for box in (self.x_axis, self.y_axis):
            box.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        axes = QHBoxLayout()
        axes.addWidget(self.open_button)
        axes.addWidget(QLabel("x:"))
        axes.addWidget(self.x_axis)
        axes.addWidget(QLabel("y:"))
        axes.addWidget(self.y_axis)
        axes.addWidget(self.folder, stretch=1)
        key = QLabel("<span style='color:#dc7800'>&#9733; starting design</span> &nbsp; "
                     "<span style='color:#28963c'>&#9679; dominates the start</span> &nbsp; "
                     "<span style='color:#1f77b4'>&#9679; other Pareto designs</span> &nbsp; "
                     "click a design to load it into the editor")
        key.setWordWrap(True)
        key.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(axes)
        layout.addWidget(key)
        layout.addWidget(self.info)
        self.x_axis.currentIndexChanged.connect(self._draw)
        self.y_axis.currentIndexChanged.connect(self._draw)
        self.chosen_index: int | None = None
        self._show_axes(False)

    def _ensure_plot(self) -> None:
        """Make the scatter plot the first time it is shown or drawn (a window whose
        Design tab is never looked at does without it)."""
        if self._plot is not None:
            return
        plot = self._plot = pg.PlotWidget(background="w", enableMenu=False)  # (no menu made)
        plot.showGrid(x=True, y=True, alpha=0.25)
        for side in ("left", "bottom"):
            plot.getAxis(side).enableAutoSIPrefix(False)
        self._front = pg.ScatterPlotItem(size=10, pen=pg.mkPen("k", width=0.5),
                                         hoverable=True, tip=None)
        self._start = pg.ScatterPlotItem(symbol="star", size=24, brush=START_BRUSH,
                                         pen=pg.mkPen("k", width=0.8))
        self._chosen = pg.ScatterPlotItem(size=16, pen=CHOSEN_PEN, brush=pg.mkBrush(None))
        # the star beneath the dots: a Pareto design with the start's objectives (the front
        # can hold the start) shows its dot on the star instead of hiding under it
        for item in (self._start, self._front, self._chosen):
            plot.addItem(item)
        self._front.sigClicked.connect(self._clicked)
        layout = self.layout()
        layout.insertWidget(layout.indexOf(self.info), plot, stretch=1)  # above the info line
        plot.show()  # (at once, not when the event loop next runs: it is made while shown)
        layout.activate()  # its size now: the front's range is fitted to it

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        self._ensure_plot()
        super().showEvent(event)

    @property
    def plot(self) -> pg.PlotWidget:
        """The scatter plot of the front (made first if need be)."""
        self._ensure_plot()
        return self._plot

    @property
    def front(self) -> pg.ScatterPlotItem:
        """The Pareto designs' points (each point's data: its index)."""
        self._ensure_plot()
        return self._front

    @property
    def start(self) -> pg.ScatterPlotItem:
        """The starting design's star."""
        self._ensure_plot()
        return self._start

    @property
    def chosen(self) -> pg.ScatterPlotItem:
        """The ring around the chosen design."""
        self._ensure_plot()
        return self._chosen

    def _show_axes(self, shown: bool) -> None:
        for box in (self.x_axis, self.y_axis):
            box.setEnabled(shown)

    def show_design(self, design: DesignFolder) -> None:
        """Show the Pareto front of ``design`` (a read folder)."""
        self.design = design
        self.chosen_index = None
        self.folder.setText(str(design.folder))
        self.folder.setToolTip(str(design.folder))
        for box in (self.x_axis, self.y_axis):
            box.blockSignals(True)
            box.clear()
            for k in range(len(design.objectives)):
                box.addItem(design.label(k), k)
            box.blockSignals(False)
        self.y_axis.setCurrentIndex(min(1, len(design.objectives) - 1))
        self._show_axes(True)
        self._draw()
        self.plot.autoRange()
        count = int(design.dominates_start.sum())
        self.info.setText(f"{plural(len(design.files), 'Pareto design')}, {count} "
                          f"{'dominates' if count == 1 else 'dominate'} the start.")

    def axes(self) -> tuple[int, int]:
        """The objectives' indices on x and y."""
        return self.x_axis.currentData(), self.y_axis.currentData()

    def _draw(self, _index: int = 0) -> None:
        design = self.design
        if design is None:
            return
        kx, ky = self.axes()
        brushes = [DOMINATING_BRUSH if better else FRONT_BRUSH
                   for better in design.dominates_start]
        self.front.setData(design.values[:, kx], design.values[:, ky], brush=brushes,
                           data=list(range(len(design.files))))
        start = design.start[[kx, ky]]
        self.start.setData(*([[v] for v in start]) if np.all(np.isfinite(start)) else ([], []))
        self.plot.setLabel("bottom", design.label(kx))
        self.plot.setLabel("left", design.label(ky))
        self._mark()

    def _mark(self) -> None:
        k = self.chosen_index
        if k is None or self.design is None:
            self.chosen.setData([], [])
            return
        kx, ky = self.axes()
        self.chosen.setData([self.design.values[k, kx]], [self.design.values[k, ky]])

    def _clicked(self, _item, points, _event=None) -> None:
        if len(points):
            self.choose(int(points[0].data()))

    def choose(self, k: int) -> None:
        """Choose the ``k``-th Pareto design (0-based): mark it and ask to load its file."""
        self.chosen_index = k
        self._mark()
        design = self.design
        values = ", ".join(f"{name} = {value:.5g} {unit}" for name, value, unit in
                           zip(design.objectives, design.values[k], design.units, strict=True))
        self.info.setText(f"{design.files[k].name}: {values}")
        self.designChosen.emit(design.files[k])

