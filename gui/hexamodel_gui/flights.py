"""JSBSim flights for the GUI: a worker that flies a script, and the dialog that chooses one.

:class:`FlightRunner` runs :func:`hexamodel_gui.sources.jsbsim_flight` (the core's
:func:`hexamodel.io.jsbsim.fly`) on a :class:`~hexamodel_gui.jobs.Worker`, with a progress bar
and a *Cancel* button meant for the status bar. :class:`FlightDialog` offers the AH-1S flight
test's variants that the core names (:data:`hexamodel.io.jsbsim.AH1S_VARIANTS`) and the
flight time.
"""

from __future__ import annotations

import importlib.util

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QWidget,
)

from . import sources
from .jobs import JobSlot

#: Default JSBSim flight time [s] (the AH-1S test lifts off at 15-25 s and hovers by 60 s).
DEFAULT_DURATION = 60.0
MAX_DURATION = 2800.0


def jsbsim_missing() -> str | None:
    """Why JSBSim cannot fly here, or None."""
    if importlib.util.find_spec("jsbsim") is None:
        return "the jsbsim package is not installed (pip install jsbsim)"
    return None


def ah1s_flights() -> list[tuple[str, str, int | None]]:
    """``(label, script, variant)`` of the AH-1S flights the core names."""
    from hexamodel.io.jsbsim import AH1S_SCRIPT, AH1S_VARIANTS

    return [(f"AH-1S: {text} (variant {number})", AH1S_SCRIPT, number)
            for number, text in AH1S_VARIANTS.items()]


class FlightRunner(QWidget):
    """Flies one JSBSim script at a time off the UI thread.

    Signals: ``flown(AircraftSource)`` when a flight is done, ``failed(str)`` with JSBSim's or
    the core's message.
    """

    flown = Signal(object)
    failed = Signal(str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.label = QLabel("")
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setMaximumWidth(160)
        self.cancel = QPushButton("Cancel")
        self.cancel.clicked.connect(self.stop)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        for widget in (self.label, self.progress, self.cancel):
            layout.addWidget(widget)
        self.jobs = JobSlot(self)
        self.jobs.progress.connect(self._progressed)
        self.jobs.done.connect(self.flown)
        self.jobs.failed.connect(self.failed)
        self.jobs.ended.connect(self.hide)
        self.hide()

    @property
    def pending(self) -> bool:
        """True while a flight runs."""
        return self.jobs.running

    def fly(self, script: str, variant: int | None, duration: float) -> None:
        """Start flying ``script`` (stopping any other flight)."""
        self.stop()
        self.label.setText(f"flying {sources.jsbsim_label(script, variant)} ({duration:g} s)…")
        self.progress.setValue(0)
        self.show()
        self.jobs.start(lambda progress: sources.jsbsim_flight(script, variant, duration,
                                                               progress))

    def stop(self) -> None:
        """Cancel the running flight, if any, and wait for its thread."""
        self.jobs.stop()
        self.hide()

    def _progressed(self, fraction: float) -> None:
        self.progress.setValue(int(1000 * fraction))


class FlightDialog(QDialog):
    """Choose a JSBSim flight: script and variant, and the flight time."""

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Fly JSBSim")
        self.flights = QComboBox()
        for label, script, variant in ah1s_flights():
            self.flights.addItem(label, (script, variant))
        self.duration = QDoubleSpinBox()
        self.duration.setRange(1.0, MAX_DURATION)
        self.duration.setDecimals(0)
        self.duration.setSuffix(" s")
        self.duration.setValue(DEFAULT_DURATION)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QFormLayout(self)
        layout.addRow("Flight:", self.flights)
        layout.addRow("Flight time:", self.duration)
        layout.addRow(buttons)

    def choice(self) -> tuple[str, int | None, float]:
        """``(script, variant, duration)``."""
        script, variant = self.flights.currentData()
        return script, variant, float(self.duration.value())
