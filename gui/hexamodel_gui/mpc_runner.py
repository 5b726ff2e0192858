"""The MPC motion cueing of the current flight, on a worker, with progress and cancel.

:class:`hexamodel.cueing.mpc.MpcCueing` solves a QP per sample, so it runs through a
:class:`~hexamodel_gui.jobs.JobSlot`: its ``run(..., progress=)`` reports how far it is
(and is cancelled there). The GUI chooses the MPC's prediction and tracking (the tab's
boxes) and keeps the core's ``MpcParameters`` defaults otherwise, except two, because it
cues a recorded flight offline:

- ``compiled=True``: the stage linearisations are generated as C and compiled once, then
  cached on disk for the user (``~/.cache/hexamodel/mpc``, or ``$HEXAMODEL_CACHE/mpc``); the
  first build for a platform takes seconds (the tab says so while it waits; it cannot be
  interrupted, so a cancel takes effect when it ends), later ones a fraction of a second, and
  the solves are several times faster than with CasADi's virtual machine. Without a C
  compiler (``$CC``, default ``gcc``) the virtual machine is used, and the tab says so;
- ``budget=None``: no solve falls back to the classical washout for taking too long (on a
  machine busy with the GUI the wall-time budget would make the result depend on the load).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import os
import shutil

import numpy as np
from PySide6.QtCore import QTimer, Signal
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSizePolicy,
    QWidget,
)

from hexamodel import Platform, WashoutParameters
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.mpc import MpcParameters

from .jobs import JobSlot

#: Quiet time after a change before the MPC is run again [ms].
SETTLE_MS = 500
#: Results kept (the last configurations and modes asked for).
KEPT = 4


def mpc_missing() -> str | None:
    """Why the MPC cannot run here (CasADi not installed), or None."""
    if importlib.util.find_spec("casadi") is None:
        return 'the MPC cueing needs CasADi: pip install "hexamodel[mpc]"'
    return None


def compiler_found() -> bool:
    """Whether the C compiler the compiled MPC uses (``$CC``, default ``gcc``) is here."""
    return shutil.which(os.environ.get("CC", "gcc")) is not None


def gui_parameters(prediction: str, tracking: str, compiled: bool | None = None,
                   base: MpcParameters | None = None) -> MpcParameters:
    """The ``MpcParameters`` the GUI runs: ``base`` (default: the core's defaults) with this
    ``prediction`` and ``tracking``, ``budget=None`` and ``compiled`` (default: when a C
    compiler is found)."""
    compiled = compiler_found() if compiled is None else compiled
    return dataclasses.replace(MpcParameters() if base is None else base,
                               prediction=prediction, tracking=tracking, budget=None,
                               compiled=compiled)


#: Fields the GUI sets itself or names already; the others, where not the core's defaults,
#: come from ``--mpc FILE.toml`` and are named in the label.
_NAMED = ("prediction", "tracking", "budget", "compiled")
#: Changed fields named in full before the label says how many more there are.
_NAMED_CHANGES = 2


def describe(mpc: MpcParameters) -> str:
    """The MPC's mode as the tab names it: ``MPC (decay, physical)``, and the fields that
    are not the core's defaults: ``MPC (decay, perceived; weight_jerk=0.3)``,
    ``MPC (decay, perceived; horizon=8, step=0.1, +2 more)``."""
    defaults = MpcParameters()
    changed = [f"{f.name}={getattr(mpc, f.name)!r}" for f in dataclasses.fields(mpc)
               if f.name not in _NAMED and getattr(mpc, f.name) != getattr(defaults, f.name)]
    mode = f"{mpc.prediction}, {mpc.tracking}"
    if changed:
        more = len(changed) - _NAMED_CHANGES
        mode += "; " + ", ".join(changed[:_NAMED_CHANGES]) + (f", +{more} more" if more > 0
                                                               else "")
    return f"MPC ({mode})"


#: What the job says while it builds the solver.
BUILDING = {True: "building the solver (compiling its C functions; the first time for a "
                  "platform takes seconds)…",
            False: "building the solver (no C compiler: CasADi's virtual machine, "
                   "slower)…"}
SOLVING = "solving…"


def mpc_job(platform: Platform, washout: WashoutParameters, motion: AircraftMotion,
            mpc: MpcParameters):
    """A :class:`~hexamodel_gui.jobs.Worker` job: the MPC cueing of ``motion`` from rest at
    neutral, with the progress of ``MpcCueing.run``."""
    def job(progress):
        from hexamodel.cueing.mpc import MpcCueing

        progress(0.0, BUILDING[mpc.compiled])
        try:
            cueing = MpcCueing(platform, washout, dt=motion.step, mpc=mpc)
        except (RuntimeError, OSError) as error:  # the C compiler failed
            raise ValueError(f"the MPC could not be built: {error}") from None
        progress(0.0, SOLVING)
        return cueing.run(motion.specific_force, motion.angular_rate,
                          progress=lambda done, total: progress(done / total if total
                                                                else 1.0))
    return job


def fallback_counts(result) -> tuple[int, int, int]:
    """``(fell back, blended, classical)``: samples without a fresh solution, those of them
    whose command blends the MPC's plan and the classical one (0 < blend < 1), and those
    that are the classical washout's alone (blend 1)."""
    blend = np.asarray(result.blend)
    return (int(np.count_nonzero(result.fallback)),
            int(np.count_nonzero((blend > 0.0) & (blend < 1.0))),
            int(np.count_nonzero(blend >= 1.0)))


def fallback_text(result) -> str:
    """How many samples fell back, in words."""
    fell, blended, classical = fallback_counts(result)
    total = len(result.fallback)
    if not fell:
        return f"no sample of {total} fell back"
    return (f"{fell} of {total} samples fell back ({100.0 * fell / total:.1f} %: "
            f"{fell - blended - classical} on the previous plan, {blended} blended, "
            f"{classical} classical)")


def _same(a: tuple | None, b: tuple | None) -> bool:
    """The same flight, platform and washout objects (the core's are immutable) and equal
    MPC parameters."""
    return (a is not None and b is not None and all(x is y for x, y in zip(a[:3], b[:3],
                                                                            strict=True))
            and a[3] == b[3])


class MpcRunner(QWidget):
    """Runs the MPC for one flight, configuration and mode at a time and keeps the last
    results. ``computed(result)`` when a run for the one last asked for is done,
    ``failed(str)`` when the core refused it."""

    computed = Signal(object)
    failed = Signal(str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.label = QLabel("")
        # long texts are cut, not allowed to widen the window (the tooltip has them whole)
        self.label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setTextVisible(False)
        self.progress.setMaximumWidth(120)
        self.cancel = QPushButton("Cancel")
        self.cancel.setToolTip("Stop computing the MPC (the classical washout keeps playing)")
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.label, stretch=1)
        layout.addWidget(self.progress)
        layout.addWidget(self.cancel)
        self.cancel.clicked.connect(self._cancel_clicked)
        self.jobs = JobSlot(self)
        self.jobs.progress.connect(self._progressed)
        self.jobs.stage.connect(self._staged)
        self.jobs.done.connect(self._finished_ok)
        self.jobs.failed.connect(self._failed)
        self.jobs.ended.connect(self._ended)
        self._wanted: tuple | None = None      # (motion, platform, washout, mpc) asked for
        self._running: tuple | None = None     # what the worker computes
        self._done: list[tuple[tuple, object]] = []  # (key, result), the newest last
        self._settle = QTimer(self)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self._start)
        self._show_idle("")

    def result_for(self, motion, platform, washout, mpc: MpcParameters):
        """The MPC's result for exactly this flight, configuration and mode, or None."""
        key = (motion, platform, washout, mpc)
        for done, result in self._done:
            if _same(done, key):
                return result
        return None

    @property
    def running_parameters(self) -> MpcParameters | None:
        """The ``MpcParameters`` of the run scheduled or running, or None."""
        return self._wanted[3] if self.pending and self._wanted is not None else None

    def request(self, motion: AircraftMotion, platform: Platform,
                washout: WashoutParameters, mpc: MpcParameters) -> None:
        """Compute the MPC for this flight, configuration and mode (once the edits pause),
        unless it is done or being done; a run for anything else is dropped."""
        key = (motion, platform, washout, mpc)
        if self.result_for(*key) is not None or (self.pending and _same(self._wanted, key)):
            return
        self._retire()
        self._wanted = key
        self._job = mpc_job(platform, washout, motion, mpc)
        self._settle.start()
        self._show_busy(f"{describe(mpc)}: waiting for the edits to pause…")

    def _start(self) -> None:
        self.jobs.start(self._job)
        self._running = self._wanted
        self.progress.setValue(0)
        self._show_busy(f"{describe(self._running[3])}: starting…")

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
        self.label.setToolTip(text)
        self.progress.show()
        self.cancel.show()

    def _show_idle(self, text: str) -> None:
        self.label.setText(text)
        self.label.setToolTip(text)
        self.progress.hide()
        self.cancel.hide()

    def _progressed(self, fraction: float) -> None:
        self.progress.setValue(int(1000 * fraction))

    def _staged(self, text: str) -> None:
        if self._running is not None:
            self._show_busy(f"{describe(self._running[3])}: {text}")
            # a stage without a fraction of its own (the build): a busy bar
            self.progress.setRange(0, 0 if text != SOLVING else 1000)

    def _finished_ok(self, result) -> None:
        self._done = [*self._done, (self._running, result)][-KEPT:]
        self._show_idle(f"{describe(self._running[3])}: {fallback_text(result)}")
        self.computed.emit(result)

    def _failed(self, message: str) -> None:
        self._show_idle("MPC failed")
        self.failed.emit(message)

    def _ended(self) -> None:
        self._running = None
        self.progress.setRange(0, 1000)
        if self.progress.isVisible():
            self._show_idle(self.label.text())
