"""Starting the GUI, and the ``--screenshot`` mode (load, play once, save the window, exit)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
from PySide6.QtCore import QElapsedTimer, QThread, qInstallMessageHandler
from PySide6.QtWidgets import QApplication

from hexamodel import Platform, WashoutParameters
from hexamodel.cueing.mpc_parameters import MpcParameters

from . import sources
from .session import Session
from .window import MainWindow

#: Frames the screenshot mode shows while it plays the trajectory once.
SCREENSHOT_FRAMES = 60


def headless_reason() -> str | None:
    """Why Qt could not open a window here (no display and no Qt platform chosen), or None."""
    if os.environ.get("QT_QPA_PLATFORM") or not sys.platform.startswith("linux"):
        return None
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return "no display (DISPLAY is not set)"


#: Qt platforms that draw nowhere a user could see.
INVISIBLE_PLATFORMS = ("offscreen", "minimal")


#: What Qt's invisible platforms say of every window they cannot size by hints: noise on a
#: screenshot's stderr, which is made as asked all the same.
INVISIBLE_PLATFORM_NOISE = frozenset({"This plugin does not support propagateSizeHints()"})


def _without_invisible_platform_noise(mode, context, message: str) -> None:
    """A Qt message handler: Qt's messages on stderr as its own handler writes them (category
    first, if any), but for :data:`INVISIBLE_PLATFORM_NOISE`."""
    if message in INVISIBLE_PLATFORM_NOISE:
        return
    category = getattr(context, "category", None)
    prefix = f"{category}: " if category and category != "default" else ""
    print(f"{prefix}{message}", file=sys.stderr)


def invisible_platform_reason() -> str | None:
    """Why a window would open where nobody sees it (``QT_QPA_PLATFORM`` offscreen or
    minimal), or None."""
    chosen = os.environ.get("QT_QPA_PLATFORM", "").split(":")[0].strip().lower()
    if chosen in INVISIBLE_PLATFORMS:
        return f"QT_QPA_PLATFORM={chosen} shows no window"
    return None


def application() -> QApplication:
    """The running ``QApplication``, or a new one."""
    app = QApplication.instance()
    if app is None:
        app = QApplication(sys.argv[:1])
        app.setApplicationName("hexamodel")
    return app


def build_window(platform: Platform | None = None, trajectory: str | None = None,
                 aircraft: str | None = None, washout: WashoutParameters | None = None,
                 duration: float = 60.0, tab: str | None = None,
                 design: str | Path | None = None, algorithm: str = "classical",
                 prediction: str | None = None, tracking: str | None = None,
                 mpc: MpcParameters | None = None) -> MainWindow:
    """A window over ``platform`` (default: the default platform) and ``washout`` playing
    ``trajectory`` (a built-in name or a CSV path; default: the default built-in) or cueing
    ``aircraft`` (a flight CSV, or ``jsbsim:SCRIPT[:VARIANT]`` flown for ``duration`` seconds
    on a worker: see :attr:`MainWindow.flight_pending`), with the design result ``design``
    (a ``hexamodel design --out`` folder) in the *Design* tab, and the tab ``tab`` in front
    (:meth:`MainWindow.show_tab`; the *Design* tab when ``design`` is given), playing the
    Motion cues tab's ``algorithm`` (``"classical"`` or ``"mpc"``, with the MPC's
    ``prediction`` and ``tracking``, default the core's, and the MPC's other parameters
    ``mpc``, an ``MpcParameters``, default the core's)."""
    platform = Platform.default() if platform is None else platform
    if trajectory is not None and aircraft is not None:
        raise ValueError("--trajectory and --aircraft: give one of them")
    flight = None
    if aircraft is not None and aircraft.startswith(sources.JSBSIM_PREFIX):
        flight = sources.parse_jsbsim(aircraft)
        source = sources.from_spec(None, platform)
    elif aircraft is not None:
        if not Path(aircraft).is_file():
            raise ValueError(f"--aircraft: no such file: {aircraft}")
        source = sources.aircraft_csv(aircraft)
    else:
        source = sources.from_spec(trajectory, platform)
    window = MainWindow(Session(platform, source, washout))
    window.mpc_base = mpc
    cues = window.cues
    for box, value, name in ((cues.prediction, prediction, "prediction"),
                             (cues.tracking, tracking, "tracking"),
                             (cues.algorithm, algorithm, "algorithm")):
        if value is not None:
            index = box.findData(value)
            if index < 0:
                window.close()
                raise ValueError(f"{name}: {value!r} is not one of "
                                 f"{[box.itemData(i) for i in range(box.count())]}")
            box.setCurrentIndex(index)
    if design is not None and not window.open_design_result(design):
        window.close()
        raise ValueError(f"--design: {window.last_error}")
    if aircraft is not None and flight is None:
        window._show_cueing_tabs()
    if flight is not None and not window.fly_jsbsim(*flight, duration):
        raise ValueError(f"--aircraft: {window.last_error}")
    if tab is not None:
        try:
            window.show_tab(tab, keep=flight is not None)
        except ValueError:
            window.close()
            raise
    return window


def _settle(app: QApplication, milliseconds: int = 50) -> None:
    clock = QElapsedTimer()
    clock.start()
    while clock.elapsed() < milliseconds:
        app.processEvents()


def play_once_and_save(window: MainWindow, path: str | Path,
                       frames: int = SCREENSHOT_FRAMES) -> bool:
    """Play the trajectory once (fast: ``frames`` frames), stop where the legs are most
    loaded (the most telling moment of the manoeuvre; for aircraft motion, where the command
    tilts the platform most), and save the window to ``path``.
    A JSBSim flight being flown, and then the MPC being computed, are waited for first."""
    app = application()
    session = window.session
    clock = QElapsedTimer()
    clock.start()
    while (window.flight_pending or window.mpc_pending) and clock.elapsed() < 600000:
        app.processEvents()
        QThread.msleep(10)
    if window.last_error:
        return False
    last = len(session.trajectory) - 1
    for index in np.linspace(0, last, frames).round().astype(int):
        session.set_index(int(index))
        app.processEvents()
    if session.cueing is not None:  # cueing: where the command tilts the platform most
        session.set_index(int(np.argmax(np.abs(session.cueing.pose[:, 3:5]).sum(axis=1))))
    else:
        session.set_index(int(np.argmax(window.usage_history.max(axis=1))))
    clock.restart()
    while (window.workspace.pending or window.omct.pending) and clock.elapsed() < 120000:
        app.processEvents()
        QThread.msleep(10)
    _settle(app, 300)
    return window.save_screenshot(path)


def run(platform: Platform | None = None, trajectory: str | None = None,
        screenshot: str | Path | None = None, aircraft: str | None = None,
        washout: WashoutParameters | None = None, duration: float = 60.0,
        tab: str | None = None, design: str | Path | None = None,
        algorithm: str = "classical", prediction: str | None = None,
        tracking: str | None = None, mpc: MpcParameters | None = None) -> int:
    """Open the window (until it is closed) or, with ``screenshot``, save it and return.

    Returns the exit status (0 on success). Without a display, a screenshot is made on Qt's
    offscreen platform (the 3D view then says it is not available); a window cannot be opened,
    nor on a Qt platform that shows nothing (``offscreen``, ``minimal``): it would run unseen
    until killed.
    """
    reason = headless_reason()
    if screenshot is None:
        reason = reason or invisible_platform_reason()
        if reason is not None:
            raise ValueError(f"{reason}: the window needs a display; start an X server (e.g. "
                             "Xvfb :99 & export DISPLAY=:99) and run again, or save the window "
                             "as a picture without one: --screenshot FILE.png")
    elif reason is not None:
        os.environ["QT_QPA_PLATFORM"] = "offscreen"
    app = application()
    window = build_window(platform, trajectory, aircraft, washout, duration, tab, design,
                          algorithm, prediction, tracking, mpc)
    if screenshot is None:
        window.show()
        return app.exec()
    quiet = invisible_platform_reason() is not None  # offscreen: set above, or by the user
    previous = qInstallMessageHandler(_without_invisible_platform_noise) if quiet else None
    try:
        window.show()
        _settle(app, 200)
        ok = play_once_and_save(window, screenshot)
        if not ok:
            print(f"hexamodel gui: error: {window.last_error}", file=sys.stderr)
        window.close()
    finally:
        if quiet:
            qInstallMessageHandler(previous)  # None: Qt's own again
    return 0 if ok else 2
