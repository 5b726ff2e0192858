"""How fast the GUI answers: a parameter edit on a 60 s, 100 Hz trajectory, and playback frames.

Run with ``python benchmarks/gui_response.py``: on the display there is, or under Xvfb with
``DISPLAY=:99 QT_QPA_PLATFORM=xcb`` (the 3D view on). With no display (neither ``DISPLAY`` nor
``WAYLAND_DISPLAY``) and ``QT_QPA_PLATFORM`` unset, it chooses Qt's offscreen platform itself
and says so (the 3D view is then off, so frames cost less than on a screen). An edit is timed
as a user sees it, from the new value to the end of the paint that shows it: the core's batch
simulation, the ``setData`` of every curve, then Qt's event loop until it has painted every
widget the edit changed (events are processed until a pass paints nothing more) and, with the
3D view on, until its OpenGL window has drawn any frame asked for. The target is
50 ms per edit (issue 21; 0.2 s in issue 6). Each edit is made twice, with the compiled batch
core and with the numpy core (``HEXAMODEL_NO_NATIVE_CORE=1``), alternating, so that both see
the same load; each timed edit (of 20 kg) follows an untimed one with the same core, as a
user's edits follow each other (the two cores' results differ in the last bits, so an edit
right after the other core's would redraw every plot, not only those the edit changed).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "src"), str(ROOT / "gui")]

import numpy as np  # noqa: E402
from PySide6.QtCore import QEvent, QObject  # noqa: E402

from hexamodel import Platform, simulate  # noqa: E402
from hexamodel.trajectories.trajectory import sine  # noqa: E402
from hexamodel_gui.app import application, headless_reason  # noqa: E402
from hexamodel_gui.session import Session  # noqa: E402
from hexamodel_gui.sources import TrajectorySource  # noqa: E402
from hexamodel_gui.window import MainWindow  # noqa: E402

DURATION, RATE = 60.0, 100.0


def sixty_seconds(platform: Platform):
    return sine(platform.neutral_pose, [0.15, 0.12, 0.08, 0.09, 0.09, 0.14],
                [0.21, 0.27, 0.5, 0.33, 0.41, 0.17], DURATION, RATE, name="60 s sines")


class PaintCounter(QObject):
    """Counts the paint events of every widget of the application."""

    def __init__(self) -> None:
        super().__init__()
        self.paints = 0

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 - Qt's name
        if event.type() == QEvent.Type.Paint:
            self.paints += 1
        return False


class FrameWatch:
    """Whether the 3D view (an OpenGL window of its own) has a frame asked for and not yet
    drawn: Qt renders such a window on an update request that the platform may deliver a few
    milliseconds later, after the widgets' paint, so the timing waits for it."""

    def __init__(self, scene) -> None:
        self.pending = False
        self.count = 0  # frames drawn
        if scene is not None:
            ask = scene.update

            def update(*args) -> None:
                self.pending = True
                ask(*args)

            scene.update = update
            scene.frameSwapped.connect(self._drawn)

    def _drawn(self) -> None:
        self.pending = False
        self.count += 1


def settle(app, counter: PaintCounter, frames: FrameWatch | None = None) -> int:
    """Process events until a pass paints nothing and the 3D view has drawn any frame asked
    for (what was changed is on screen); returns how many widgets were painted."""
    painted = 0
    for _ in range(20):
        before = counter.paints
        app.processEvents()
        if counter.paints == before:
            break
        painted += counter.paints - before
    deadline = time.perf_counter() + 1.0
    while frames is not None and frames.pending and time.perf_counter() < deadline:
        app.processEvents()
        time.sleep(0.0002)
    return painted


def main() -> None:
    reason = headless_reason()
    if reason is not None:  # Qt would abort trying to load xcb
        os.environ["QT_QPA_PLATFORM"] = "offscreen"
        print(f"{reason}: using Qt's offscreen platform (QT_QPA_PLATFORM=offscreen)")
    app = application()
    platform = Platform.default()
    session = Session(platform, TrajectorySource("60 s sines", sixty_seconds))
    window = MainWindow(session)
    window.show()
    counter = PaintCounter()
    app.installEventFilter(counter)
    drawn = FrameWatch(window.view.scene)
    for _ in range(5):
        settle(app, counter, drawn)
    samples = len(session.trajectory)

    core = {"compiled": [], "numpy": []}
    edits = {"compiled": [], "numpy": []}
    paints = {"compiled": [], "numpy": []}
    for mass in np.linspace(1200.0, 1800.0, 12):
        for mode in core:
            if mode == "numpy":
                os.environ["HEXAMODEL_NO_NATIVE_CORE"] = "1"
            else:
                os.environ.pop("HEXAMODEL_NO_NATIVE_CORE", None)
            start, start_cpu = time.perf_counter(), time.process_time()
            simulate(session.platform.replace(**{"payload.mass": float(mass) + 0.25}),
                     session.trajectory)
            core[mode].append((time.perf_counter() - start, time.process_time() - start_cpu))
            # a new value every time (the numpy edits half a kilogram on), so each recomputes
            value = float(mass) + (0.5 if mode == "numpy" else 0.0)
            # first 20 kg less with this core, untimed: the timed edit then changes what a
            # 20 kg edit changes (the forces, their peaks in the summary)
            window.parameters.leaf("payload.mass").setValue(value - 20.0)
            settle(app, counter, drawn)
            start, start_cpu = time.perf_counter(), time.process_time()
            window.parameters.leaf("payload.mass").setValue(value)
            paints[mode].append(settle(app, counter, drawn))
            edits[mode].append((time.perf_counter() - start, time.process_time() - start_cpu))
    os.environ.pop("HEXAMODEL_NO_NATIVE_CORE", None)

    frames = []
    drawn_before = drawn.count
    for index in np.linspace(0, samples - 1, 60).astype(int):
        start, start_cpu = time.perf_counter(), time.process_time()
        session.set_index(int(index))
        settle(app, counter, drawn)  # Qt repaints what changed: the cursors and the 3D view
        frames.append((time.perf_counter() - start, time.process_time() - start_cpu))

    print(f"trajectory: {samples} samples ({DURATION:g} s at {RATE:g} Hz), "
          f"Qt platform {app.platformName()}, 3D view: "
          f"{'on' if window.view.gl is not None else 'off'}"
          + (f" ({drawn.count - drawn_before} frames drawn in the 60 playback steps)"
             if window.view.gl is not None else ""))
    print(f"load average {os.getloadavg()[0]:.1f}; widgets painted per edit (median): "
          f"{statistics.median(paints['compiled']):g}")
    # CPU time: this process's, all threads (on a loaded machine, what the wall time would be
    # on a quiet one, as long as the work runs on one thread)
    print(f"{'step':<44} {'median [ms]':>12} {'max [ms]':>10} {'median CPU [ms]':>16}")
    for label, times in (("core simulate() alone", core["compiled"]),
                         ("core simulate() alone, numpy core", core["numpy"]),
                         ("parameter edit -> window repainted", edits["compiled"]),
                         ("the same, numpy core", edits["numpy"]),
                         ("playback frame (move time, repaint)", frames)):
        wall, cpu = zip(*times, strict=True)
        print(f"{label:<44} {1e3 * statistics.median(wall):>12.1f} {1e3 * max(wall):>10.1f} "
              f"{1e3 * statistics.median(cpu):>16.1f}")
    window.close()


if __name__ == "__main__":
    main()
