"""Plot titles and logarithmic axes that stay legible in the small plots of a grid.

pyqtgraph's title label holds its plot at least as wide as its text: in a grid of narrow
plots the plot's inside then overflows the plot (and the last column the window).
:class:`FittingTitle` has a small minimum width and shrinks its text to the width it gets.

pyqtgraph's log axis labels every minor tick (2, 3, … 9 of each decade), which piles up on a
short axis. :class:`LogAxis` labels only as many ticks as fit: every decade (or every second,
third, … one), or 1-2-5 or every mantissa within a decade when the axis spans less, never two
labels closer than a label's height (left axis) or width (bottom axis); the other mantissas
stay as unlabelled ticks.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QFontMetricsF

#: A title is never given less than this width [px] (its text shrinks below its own width).
TITLE_MINIMUM_WIDTH = 20.0
#: Mantissas labelled within a decade, densest first (then whole decades).
MANTISSAS = ((1, 2, 3, 4, 5, 6, 7, 8, 9), (1, 2, 5), (1, 3), (1,))
#: Space left between two labels [px].
LABEL_GAP = 5.0
#: How far a horizontal axis's end label may reach beyond the axis [px].
LABEL_OVERHANG = 12
#: Shortest distance between two unlabelled ticks [px] (closer: only the labelled ones).
MINOR_SPACING = 3.0
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


class FittingTitle(pg.LabelItem):
    """A plot title whose minimum width is small: text wider than the title's width is drawn
    smaller to fit (so the plot can be as narrow as its grid makes it)."""

    def updateMin(self) -> None:  # noqa: N802 - pyqtgraph's name
        natural = self.item.boundingRect()
        height = natural.height() * self.item.scale()
        self.setMinimumWidth(TITLE_MINIMUM_WIDTH)
        self.setMinimumHeight(height)
        self._sizeHint = {
            Qt.SizeHint.MinimumSize: (TITLE_MINIMUM_WIDTH, height),
            # no more width wanted than the least: the grid's columns share its width alike
            Qt.SizeHint.PreferredSize: (TITLE_MINIMUM_WIDTH, height),
            Qt.SizeHint.MaximumSize: (-1, -1),
            Qt.SizeHint.MinimumDescent: (0, 0),
        }
        self.updateGeometry()

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt's name
        natural = self.item.boundingRect().width()
        width = self.rect().width()
        self.item.setScale(min(1.0, width / natural) if natural > 0 and width > 0 else 1.0)
        super().resizeEvent(event)


def fitting_title(plot: pg.PlotItem, text: str, size: str = "8pt") -> FittingTitle:
    """Give ``plot`` a :class:`FittingTitle` showing ``text`` (rich text; ``<br>`` for a second
    line) instead of its own title label."""
    old = plot.titleLabel
    plot.layout.removeItem(old)
    if old.scene() is not None:
        old.scene().removeItem(old)
    title = FittingTitle("", size=size, parent=plot)
    plot.layout.addItem(title, 0, 1)
    plot.titleLabel = title
    plot.setTitle(text, size=size)
    height = math.ceil(title.item.boundingRect().height())  # one line or more
    title.setMaximumHeight(height)
    plot.layout.setRowFixedHeight(0, height)
    return title


def log_label(position: float) -> str:
    """The label of the log-axis position ``position`` (log10 of the value): ``"0.02"``,
    ``"150"``, or ``"2·10⁻⁴"`` beyond 0.001 … 10 000."""
    value = 10.0 ** position
    if 1e-3 <= value < 1e4:
        return f"{value:.3g}"
    mantissa, exponent = f"{value:.2e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    power = f"10{str(int(exponent)).translate(_SUPERSCRIPT)}"
    return power if mantissa == "1" else f"{mantissa}·{power}"


def log_ticks(low: float, high: float, pixels: float, measure: Callable[[str], float]
              ) -> tuple[list[float], list[float]]:
    """Labelled and unlabelled tick positions (log10 of the values) in ``[low, high]`` (also
    log10) on an axis ``pixels`` long, where ``measure(label)`` is the room a label's text
    takes along the axis [px].

    The labelled ticks are the densest of: every mantissa, 1-2-5, 1-3, every decade, every
    2nd, 3rd, 5th, 10th, … decade (of the offset that labels most), whose neighbours are at
    least their labels' room plus :data:`LABEL_GAP` apart; on an axis within about a decade
    where that leaves fewer than two, evenly spaced round values. The unlabelled ticks are
    the other mantissas, where they are at least :data:`MINOR_SPACING` apart.
    """
    low, high = sorted((float(low), float(high)))
    span = high - low
    if not (np.isfinite(span) and span > 0 and pixels > 0):
        return [], []
    per_decade = pixels / span
    decades = range(math.floor(low), math.ceil(high) + 1)

    def inside(values):
        return [v for v in values if low - 1e-9 <= v <= high + 1e-9]

    def spaced(values) -> bool:
        if len(values) < 2:
            return False
        gap = float(np.min(np.diff(values))) * per_decade
        # (a label takes no less than no room: too close for the gap alone is too close)
        return gap >= LABEL_GAP and gap >= max(measure(log_label(v)) for v in values) + LABEL_GAP

    labelled: list[float] = []
    for mantissas in MANTISSAS:
        candidate = inside(sorted(d + math.log10(m) for d in decades for m in mantissas))
        if spaced(candidate):
            labelled = candidate
            break
    else:
        step = 1
        while step <= 2 * len(decades):
            candidates = [inside([d for d in decades if d % step == offset])
                          for offset in range(step)]
            candidate = max(candidates, key=len)
            if spaced(candidate):
                labelled = candidate
                break
            step = {1: 2, 2: 3, 3: 5}.get(step, step * 2)
        else:  # not two labels fit: the one nearest the middle
            middle = inside(list(decades))
            labelled = ([min(middle, key=lambda d: abs(d - (low + high) / 2))]
                        if middle else [])
    if len(labelled) < 2 and span < 1.0:  # within about a decade: round values
        def thinned(values):  # every n-th value, the fewest n that spaces them
            positions = np.asarray(values)
            for n in range(1, len(values)):
                # (from the first value: of the n ways to take every n-th, it has the most)
                if spaced(positions[::n]):
                    return values[::n]
            return []

        labelled = max((thinned(values) for values in _round_ticks(low, high)), key=len,
                       default=labelled) or labelled
    minor = inside(sorted(d + math.log10(m) for d in decades for m in range(1, 10)))
    if len(minor) >= 2 and float(np.min(np.diff(minor))) * per_decade < MINOR_SPACING:
        minor = inside(list(decades))
    return labelled, [v for v in minor
                      if not any(abs(v - label) < 1e-9 for label in labelled)]


def _round_ticks(low: float, high: float) -> list[list[float]]:
    """Sets of round values (multiples of 5, 2 or 1 times a power of ten, coarse to fine)
    between ``10**low`` and ``10**high``, as log10 positions; each set has two or more."""
    first, last = 10.0 ** low, 10.0 ** high
    top = math.floor(math.log10(last - first))
    sets = []
    for power in range(top, top - 4, -1):
        for factor in (5, 2, 1):
            step = factor * 10.0 ** power
            values = np.arange(math.ceil(first / step - 1e-9) * step, last + step * 1e-9, step)
            values = values[(values >= first * (1 - 1e-12)) & (values <= last * (1 + 1e-12))]
            if values.size >= 2:
                sets.append([math.log10(v) for v in values])
    return sets


class LogAxis(pg.AxisItem):
    """An axis whose log mode labels only the ticks that fit (:func:`log_ticks`); in linear
    mode it is pyqtgraph's own."""

    def __init__(self, orientation: str, **options) -> None:
        super().__init__(orientation, **options)
        # the labels are spaced here: pyqtgraph's own crowding limit must not drop them
        self.setStyle(maxTextLevel=0, textFillLimits=[(0, 1.0)])

    def boundingRect(self):  # noqa: N802 - Qt's name
        """pyqtgraph's, and on a horizontal axis :data:`LABEL_OVERHANG` more on each end,
        so an end label may reach into the empty corner beside the axis (with a grid shown,
        pyqtgraph drops every label not wholly above or below the plot)."""
        rect = super().boundingRect()
        if self.orientation in ("top", "bottom"):
            rect = rect.adjusted(-LABEL_OVERHANG, 0, LABEL_OVERHANG, 0)
        return rect

    def _measure(self) -> Callable[[str], float]:
        metrics = QFontMetricsF(self.style["tickFont"] or QFont())
        if self.orientation in ("left", "right"):
            height = metrics.height() * 0.8  # pyqtgraph draws its text rects 0.8 high
            return lambda _label: height
        return metrics.horizontalAdvance

    def logTickValues(self, minVal, maxVal, size, stdTicks):  # noqa: N802, N803
        labelled, minor = log_ticks(minVal, maxVal, size, self._measure())
        return [(1.0, labelled), (None, minor)]

    def logTickStrings(self, values, scale, spacing):  # noqa: N802
        return [log_label(v) for v in values]
