"""Long computations off the UI thread, with progress and cancel.

A job is a function ``job(progress)`` that calls ``progress(fraction)`` (0 to 1) between
chunks of its work and returns its result: the shape of the core's ``progress=`` callbacks
(e.g. :func:`hexamodel.analysis.grid_workspace`); ``progress(fraction, "what now")`` also says
which stage the job is in (e.g. building a solver before running it), for the panel to show.
:class:`Worker` runs it on a ``QThread``; cancelling makes the next ``progress`` call raise
:class:`Cancelled`, which ends the job. :class:`JobSlot` keeps a panel's one current job and
the ones it replaced, until their threads end.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QObject, QThread, Signal

#: ``progress(fraction)`` or ``progress(fraction, stage)``.
Progress = Callable[..., None]
JobFunction = Callable[[Progress], Any]


class Cancelled(Exception):
    """Raised inside a job by its progress callback once the job is cancelled."""


class Worker(QThread):
    """Runs one job. Signals: ``progress(float)``, ``stage(str)``, ``done(object)``,
    ``failed(str)``, ``cancelled()``; exactly one of the last three ends a run."""

    progress = Signal(float)
    stage = Signal(str)
    done = Signal(object)
    failed = Signal(str)
    cancelled = Signal()

    def __init__(self, job: JobFunction, parent=None) -> None:
        super().__init__(parent)
        self._job = job

    def _report(self, fraction: float, stage: str | None = None) -> None:
        if self.isInterruptionRequested():
            raise Cancelled
        if stage is not None:
            self.stage.emit(stage)
        self.progress.emit(float(fraction))

    def run(self) -> None:
        try:
            result = self._job(self._report)
            if self.isInterruptionRequested():
                raise Cancelled
        except Cancelled:
            self.cancelled.emit()
        except (ValueError, ArithmeticError) as error:
            self.failed.emit(str(error))
        else:
            self.done.emit(result)

    def cancel(self, wait: bool = True) -> None:
        """Ask the job to stop at its next progress report (and wait for the thread)."""
        self.requestInterruption()
        if wait:
            self.wait()


class JobSlot(QObject):
    """A panel's one current job. Starting a job retires the current one: it is asked to
    stop and not waited for, and nothing it reports is passed on. :meth:`stop` waits for
    every thread, the retired ones included, so none outlives the window (a ``QThread``
    destroyed while it runs aborts the program).

    Signals, only ever for the current job: ``progress(float)``, ``stage(str)``,
    ``done(object)``, ``failed(str)``, and ``ended()`` when its thread has finished (after
    ``done`` or ``failed``, or cancelled)."""

    progress = Signal(float)
    stage = Signal(str)
    done = Signal(object)
    failed = Signal(str)
    ended = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        #: The current job's worker, or None.
        self.worker: Worker | None = None
        self._retiring: list[Worker] = []

    @property
    def running(self) -> bool:
        """True from :meth:`start` until the current job's thread has finished."""
        return self.worker is not None

    @property
    def threads(self) -> int:
        """Threads not yet finished: the current job's and the retired ones'."""
        return len(self._retiring) + (self.worker is not None)

    def start(self, job: JobFunction) -> Worker:
        """Run ``job`` on a new worker (retiring the current one)."""
        self.retire()
        worker = Worker(job, self)
        # bound methods of this object: the signals cross from the worker's thread queued
        worker.progress.connect(self._progressed)
        worker.stage.connect(self._staged)
        worker.done.connect(self._done)
        worker.failed.connect(self._failed)
        worker.finished.connect(self._finished)
        self.worker = worker
        worker.start()
        return worker

    def retire(self) -> None:
        """Ask the current job to stop, without waiting for it; drop what it reports."""
        worker, self.worker = self.worker, None
        if worker is not None:
            worker.cancel(wait=False)
            self._retiring.append(worker)

    def stop(self) -> None:
        """Retire the current job and wait for every thread."""
        self.retire()
        for worker in self._retiring:
            worker.wait()
        self._retiring.clear()  # finished (each is deleted when its finished signal arrives)

    def _current(self) -> bool:
        return self.sender() is self.worker

    def _progressed(self, fraction: float) -> None:
        if self._current():
            self.progress.emit(fraction)

    def _staged(self, text: str) -> None:
        if self._current():
            self.stage.emit(text)

    def _done(self, result) -> None:
        if self._current():
            self.done.emit(result)

    def _failed(self, message: str) -> None:
        if self._current():
            self.failed.emit(message)

    def _finished(self) -> None:
        worker = self.sender()
        if worker in self._retiring:
            self._retiring.remove(worker)
        if worker is self.worker:
            self.worker = None
            self.ended.emit()
        worker.deleteLater()
