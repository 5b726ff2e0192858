"""GUI tests: Qt's offscreen platform in this process; OpenGL under Xvfb in a subprocess.

The offscreen platform is chosen here, before anything imports Qt. The GUI package is taken
from this checkout's ``gui/`` folder (and the core from ``src/``), so the tests and CI test the
same code whether or not the project is installed.
"""

from __future__ import annotations

import gc
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from fmu_support import skip_or_fail

os.environ["QT_QPA_PLATFORM"] = "offscreen"
ROOT = Path(__file__).resolve().parents[2]
for folder in (ROOT / "gui", ROOT / "src"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))

pytest.importorskip("PySide6", reason="the GUI extra (PySide6) is not installed")
pytest.importorskip("pyqtgraph", reason="the GUI extra (pyqtgraph) is not installed")
pytest.importorskip("pytestqt", reason="pytest-qt is not installed")


@pytest.fixture(scope="session", autouse=True)
def mpc_cache(tmp_path_factory):
    """The compiled MPC's libraries of these tests: not the user's cache, but one for the
    run, shared by pytest-xdist's workers (the core writes a library under a temporary name
    and renames it, so workers building the same one at once are safe); child processes
    inherit it."""
    base = tmp_path_factory.getbasetemp()
    folder = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "mpc-cache"
    before = os.environ.get("HEXAMODEL_CACHE")
    os.environ["HEXAMODEL_CACHE"] = str(folder)
    yield folder
    if before is None:
        del os.environ["HEXAMODEL_CACHE"]
    else:
        os.environ["HEXAMODEL_CACHE"] = before


def require(module: str, extra: str) -> None:
    """Skip the test without ``module`` (the ``extra``), but fail on CI (``CI=true``), where
    every extra is installed."""
    from importlib.util import find_spec

    if find_spec(module) is None:
        reason = f"{module} is not installed (pip install 'hexamodel[{extra}]')"
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true, but {reason}")
        pytest.skip(reason)


@pytest.fixture
def child_env():
    """``child_env(**extra)``: the environment for a child Python that runs this checkout's
    core and GUI, with ``extra`` variables set."""
    def make(**extra: str) -> dict[str, str]:
        env = dict(os.environ)
        paths = [str(ROOT / "src"), str(ROOT / "gui")]
        if env.get("PYTHONPATH"):
            paths.append(env["PYTHONPATH"])
        env["PYTHONPATH"] = os.pathsep.join(paths)
        env.update(extra)
        return env
    return make


@pytest.fixture
def window(qtbot):
    """A main window over the default platform and trajectory, closed after the test."""
    from PySide6.QtCore import QEvent
    from PySide6.QtWidgets import QApplication

    from hexamodel_gui.jobs import Worker
    from hexamodel_gui.window import MainWindow

    main = MainWindow()
    qtbot.addWidget(main)
    main.show()
    qtbot.waitExposed(main)
    yield main
    main.close()
    QApplication.processEvents()
    assert not [worker for worker in main.findChildren(Worker) if worker.isRunning()]
    assert not [widget for widget in QApplication.topLevelWidgets() if widget.isVisible()]
    # Destroy the window now, and its Python side with it. Left to pytest-qt's deleteLater, it
    # is destroyed whenever the next test first spins the event loop, typically while that
    # test builds its own window, and PySide may then hand out a stale wrapper for a new object
    # at a freed address (seen as a rare crash or a QMenu coming back as a QTreeWidgetItem).
    main.deleteLater()
    QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    del main
    gc.collect()


@pytest.fixture(scope="session")
def xvfb_display():
    """A display of an ``Xvfb`` started for the tests (skips if there is no Xvfb)."""
    binary = shutil.which("Xvfb")
    if binary is None:
        skip_or_fail("no Xvfb on this machine: the OpenGL view cannot be tested "
                     "(apt-get install xvfb libgl1-mesa-dri)")
    # Xvfb picks a free display itself and writes its number to the pipe when it is ready
    # (-displayfd): no race with another worker or run choosing the same number.
    read, write = os.pipe()
    server = subprocess.Popen(
        [binary, "-displayfd", str(write), "-screen", "0", "1920x1200x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, pass_fds=(write,))
    os.close(write)
    with os.fdopen(read) as answer:  # at EOF (Xvfb died) it is empty
        number = answer.readline().strip()
    if not number.isdigit():
        server.kill()
        server.wait()
        skip_or_fail("Xvfb did not start")
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)
