"""The MPC motion cueing of the current flight, on a worker, with progress and cancel.

:class:`hexamodel.cueing.mpc.MpcCueing` solves an optimal control problem per sample (about
10 ms each with CasADi's virtual machine on the development machine: a minute for a 60 s
flight at 100 Hz), so it runs on a :class:`~hexamodel_gui.jobs.Worker`, in chunks of samples
between which it reports progress and can be cancelled. It is built with the core's
``MpcParameters`` defaults except two, because the GUI cues a recorded flight offline:

- ``compiled=False``: the problem builds in a fraction of a second (the compiled build takes
  about a minute the first time and cannot be interrupted; the solves are then about three
  times faster);
- ``budget=None``: no solve falls back to the classical washout for taking too long (on a
  machine busy with the GUI the wall-time budget would make the result depend on the load).
"""

from __future__ import annotations

import dataclasses
import importlib.util

import numpy as np
from PySide6.QtCore import QTimer, Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QProgressBar, QPushButton, QWidget

from hexamodel import Platform, WashoutParameters
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.washout import WashoutOutput

from .jobs import JobSlot

#: Samples solved between two progress reports (and chances to cancel).
CHUNK = 50
#: Quiet time after a change before the MPC is run again [ms].
SETTLE_MS = 500


def mpc_missing() -> str | None:
    """Why the MPC cannot run here (CasADi not installed), or None."""
    if importlib.util.find_spec("casadi") is None:
        return 'the MPC cueing needs CasADi: pip install "hexamodel[mpc]"'
    return None


def concatenate(parts: list):
    """One result from consecutive results of :meth:`MpcCueing.run` (time first)."""
    first = parts[0]
    values = {}
    for field in dataclasses.fields(first):
        if field.name == "demand":
            values["demand"] = WashoutOutput(*(np.concatenate([getattr(p.demand, name)
                                                               for p in parts])
                                               for name in ("pose", "velocity",
                                                            "acceleration")))
        else:
            values[field.name] = np.concatenate([getattr(p, field.name) for p in parts])
    return type(first)(**values)


def mpc_job(platform: Platform, washout: WashoutParameters, motion: AircraftMotion,
            chunk: int = CHUNK):
    """A :class:`Worker` job: the MPC cueing of ``motion`` from rest at neutral."""
    def job(progress):
        from hexamodel.cueing.mpc import MpcCueing, MpcParameters

        progress(0.0)
        cueing = MpcCueing(platform, washout, dt=motion.step,
                           mpc=MpcParameters(budget=None, compiled=False))
        force, rate = motion.specific_force, motion.angular_rate
        total, parts = len(force), []
        for start in range(0, total, chunk):
            parts.append(cueing.run(force[start:start + chunk], rate[start:start + chunk]))
            progress(min(start + chunk, total) / total)
        return concatenate(parts)
    return job


def _same(a: tuple | None, b: tuple | None) -> bool:
    """The same flight, platform and washout objects (the core's are immutable)."""
    return a is not None and b is not None and all(x is y for x, y in zip(a, b, strict=True))


class MpcRunner(QWidget):
    """Runs the MPC for one flight and configuration at a time and keeps the last result.
    ``computed(result)`` when a run for the configuration last asked for is done,
    ``failed(str)`` when the core refused it."""

    computed = Signal(object)
    failed = Signal(str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.label = QLabel("")
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setTextVisible(False)
        self.progress.setMaximumWidth(120)
        self.cancel = QPushButton("Cancel")
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.label)
        layout.addWidget(self.progress)
        layout.addWidget(self.cancel)
        self.cancel.clicked.connect(self._cancel_clicked)
        self.jobs = JobSlot(self)
        self.jobs.progress.connect(self._progressed)
        self.jobs.done.connect(self._finished_ok)
        self.jobs.failed.connect(self._failed)
        self.jobs.ended.connect(self._ended)
        self._wanted: tuple | None = None      # (motion, platform, washout) asked for
        self._running: tuple | None = None     # what the worker computes
        self._done: tuple | None = None        # (key, result) of the last run
        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self._start)
        self._show_idle("")

    def result_for(self, motion, platform, washout):
        """The MPC's result for exactly this flight and configuration, or None."""
        if self._done is not None and _same(self._done[0], (motion, platform, washout)):
            return self._done[1]
        return None

    def request(self, motion: AircraftMotion, platform: Platform,
                washout: WashoutParameters) -> None:
        """Compute the MPC for this flight and configuration (once the edits pause), unless
        it is done or being done."""
        key = (motion, platform, washout)
        if self.result_for(*key) is not None or _same(self._running, key):
            return
        self._retire()
        self._wanted = key
        self._job = mpc_job(platform, washout, motion)
        self._settle.start()
        self._show_busy("MPC: waiting for the edits to pause…")

    def _start(self) -> None:
        self.jobs.start(self._job)
        self._running = self._wanted
        self.progress.setValue(0)
        self._show_busy("MPC: solving…")

    @property
    def pending(self) -> bool:
        """True while a run is scheduled or running."""
        return self._settle.isActive() or self.jobs.running

    @property
    def worker(self):
        """The running MPC's worker, or None."""
        return self.jobs.worker

    def _retire(self) -> None:
        self._settle.stop()
        self.jobs.retire()
        self._running = None

    def _cancel_clicked(self) -> None:
        self._retire()
        self._show_idle("MPC cancelled")

    def stop(self) -> None:
        """Cancel every run and wait for the threads (closing the window, or back to the
        classical washout)."""
        self._retire()
        self.jobs.stop()
        self._show_idle("")

    def _show_busy(self, text: str) -> None:
        self.label.setText(text)
        self.progress.show()
        self.cancel.show()

    def _show_idle(self, text: str) -> None:
        self.label.setText(text)
        self.progress.hide()
        self.cancel.hide()

    def _progressed(self, fraction: float) -> None:
        self.progress.setValue(int(1000 * fraction))

    def _finished_ok(self, result) -> None:
        self._done = (self._running, result)
        share = 100.0 * float(np.mean(result.fallback))
        self._show_idle(f"MPC: {share:.1f} % of the samples fell back")
        self.computed.emit(result)

    def _failed(self, message: str) -> None:
        self._show_idle("MPC failed")
        self.failed.emit(message)

    def _ended(self) -> None:
        self._running = None
        if self.progress.isVisible():
            self._show_idle(self.label.text())
