"""How fast the GUI answers: a parameter edit on a 60 s, 100 Hz trajectory, and playback frames.

Run with ``python benchmarks/gui_response.py``: on the display there is, or under Xvfb with
``DISPLAY=:99 QT_QPA_PLATFORM=xcb`` (the 3D view on). With no display (neither ``DISPLAY`` nor
``WAYLAND_DISPLAY``) and ``QT_QPA_PLATFORM`` unset, it chooses Qt's offscreen platform itself
and says so (the 3D view is then off, so frames cost less than on a screen). An edit is timed
from the new value to the repainted window: the core's batch simulation, the ``setData`` of
every curve and the repaint of the plots. The target is 50 ms per edit (issue 21; 0.2 s in
issue 6). Each edit is made twice, with the compiled batch core and with the numpy core
(``HEXAMODEL_NO_NATIVE_CORE=1``), alternating, so that both see the same load.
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


def repaint(app, window) -> None:
    window.repaint()
    app.processEvents()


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
    for _ in range(5):
        repaint(app, window)
    samples = len(session.trajectory)

    core = {"compiled": [], "numpy": []}
    edits = {"compiled": [], "numpy": []}
    for mass in np.linspace(1200.0, 1800.0, 12):
        for mode in core:
            if mode == "numpy":
                os.environ["HEXAMODEL_NO_NATIVE_CORE"] = "1"
            else:
                os.environ.pop("HEXAMODEL_NO_NATIVE_CORE", None)
            start = time.perf_counter()
            simulate(session.platform.replace(**{"payload.mass": float(mass) + 0.25}),
                     session.trajectory)
            core[mode].append(time.perf_counter() - start)
            start = time.perf_counter()
            # a new value every time (the numpy edit half a kilogram on), so each recomputes
            value = float(mass) + (0.5 if mode == "numpy" else 0.0)
            window.parameters.leaf("payload.mass").setValue(value)
            repaint(app, window)
            edits[mode].append(time.perf_counter() - start)
    os.environ.pop("HEXAMODEL_NO_NATIVE_CORE", None)

    frames = []
    for index in np.linspace(0, samples - 1, 60).astype(int):
        start = time.perf_counter()
        session.set_index(int(index))
        app.processEvents()  # Qt repaints what changed: the cursors and the 3D view
        frames.append(time.perf_counter() - start)

    print(f"trajectory: {samples} samples ({DURATION:g} s at {RATE:g} Hz), "
          f"Qt platform {app.platformName()}, 3D view: "
          f"{'on' if window.view.gl is not None else 'off'}")
    print(f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'step':<44} {'median [ms]':>12} {'max [ms]':>10}")
    for label, times in (("core simulate() alone", core["compiled"]),
                         ("core simulate() alone, numpy core", core["numpy"]),
                         ("parameter edit -> window repainted", edits["compiled"]),
                         ("the same, numpy core", edits["numpy"]),
                         ("playback frame (move time, repaint)", frames)):
        print(f"{label:<44} {1e3 * statistics.median(times):>12.1f} {1e3 * max(times):>10.1f}")
    window.close()


if __name__ == "__main__":
    main()
