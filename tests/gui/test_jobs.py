"""One job at a time per panel (JobSlot): a replaced job's results are dropped, every thread is
waited for on stop, and a window closed while its jobs run ends cleanly."""

from __future__ import annotations

import subprocess
import sys
import threading
import time


def slow_job(seconds: float, result, started: threading.Event | None = None):
    """A job reporting progress every 10 ms for ``seconds`` (cancellable there)."""
    def job(progress):
        if started is not None:
            started.set()
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            progress(0.5)
            time.sleep(0.01)
        return result
    return job


def test_a_replaced_job_reports_nothing_and_stop_waits_for_every_thread(qtbot):
    from hexamodel_gui.jobs import JobSlot

    slot = JobSlot()
    done, ended = [], []
    slot.done.connect(done.append)
    slot.ended.connect(lambda: ended.append(True))
    # the first job ignores cancelling for a while (no progress call): it is retired, not
    # waited for, and its result never arrives
    first = slot.start(lambda progress: (time.sleep(0.3), "old")[1])
    second = slot.start(slow_job(0.05, "new"))
    assert slot.worker is second and slot.threads == 2
    with qtbot.waitSignal(slot.ended, timeout=5000):
        pass
    assert done == ["new"] and ended == [True]
    assert not slot.running
    slot.stop()  # waits for the retired one
    assert not first.isRunning() and slot.threads == 0
    qtbot.wait(20)
    assert done == ["new"]  # the retired job's result was dropped


def test_a_jobs_stages_are_passed_on_only_while_it_is_current(qtbot):
    from hexamodel_gui.jobs import JobSlot

    slot = JobSlot()
    stages, progress = [], []
    slot.stage.connect(stages.append)
    slot.progress.connect(progress.append)
    release = threading.Event()

    def staged(name):
        def job(report):
            report(0.0, f"{name}: building")
            release.wait(5)
            report(0.5, f"{name}: running")
            return name
        return job

    slot.start(staged("old"))
    qtbot.waitUntil(lambda: stages == ["old: building"], timeout=5000)
    slot.start(staged("new"))  # the old one is retired: its next stage is dropped
    release.set()
    with qtbot.waitSignal(slot.ended, timeout=5000):
        pass
    assert stages == ["old: building", "new: building", "new: running"]
    assert progress == [0.0, 0.0, 0.5]
    slot.stop()


def test_cancelled_by_stop_ends_without_a_result(qtbot):
    from hexamodel_gui.jobs import JobSlot

    slot = JobSlot()
    done = []
    slot.done.connect(done.append)
    started = threading.Event()
    worker = slot.start(slow_job(30.0, "never", started))
    assert started.wait(5)
    slot.stop()
    assert not worker.isRunning() and not slot.running
    qtbot.wait(20)
    assert done == []


#: A window whose workspace slice, OMCT and a retired OMCT run while it is closed and
#: destroyed, then the application quits: a QThread destroyed while it runs would abort.
CLOSE_WHILE_RUNNING = """
import sys
from PySide6.QtCore import QEvent
from PySide6.QtWidgets import QApplication
from hexamodel_gui.app import application
from hexamodel_gui.window import MainWindow
app = application()
window = MainWindow()
window.show()
window.omct.chain.setCurrentText("platform")
window.right.setCurrentWidget(window.omct)
window.omct.compute()
window.omct.compute()             # the first run is retired (and may still run)
# Last, so that it is surely still running at the check below (the OMCT's two starts took
# long enough for a slice started first to finish now and then).
window.workspace.compute(801)
assert window.omct.jobs.threads == 2 and window.omct.worker.isRunning()
assert window.workspace.worker.isRunning()
window.close()
window.deleteLater()
QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
del window
app.processEvents()
print("closed cleanly")
"""


def test_a_window_closed_while_its_jobs_run_ends_cleanly(child_env):
    done = subprocess.run([sys.executable, "-c", CLOSE_WHILE_RUNNING],
                          env=child_env(QT_QPA_PLATFORM="offscreen"), capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "closed cleanly" in done.stdout
    assert "Destroyed while thread" not in done.stderr
