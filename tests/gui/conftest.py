"""GUI tests: Qt's offscreen platform in this process; OpenGL under Xvfb in a subprocess.

The offscreen platform is chosen here, before anything imports Qt. The GUI package is taken
from this checkout's ``gui/`` folder (and the core from ``src/``), so the tests and CI test the
same code whether or not the project is installed.
"""

from __future__ import annotations

import contextlib
import gc
import os
import shutil
import subprocess
import sys
import weakref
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

# optuna keeps the errors of its optional imports, tracebacks and all. Imported for the first
# time inside a test, it would hold that test's frame, and so its window, until the end of the
# run, and such a window cannot be destroyed safely (_destroy_closed_windows).
with contextlib.suppress(ImportError):
    import optuna  # noqa: F401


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


#: Windows their tests have closed, destroyed before the next window is built (see window).
_closed_windows: list = []
#: Windows of failed tests, closed and never destroyed: the failure's traceback holds them.
_kept_windows: list = []
_FAILED = pytest.StashKey[bool]()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    """Marks a test whose call failed (adopt_window keeps its windows)."""
    report = yield
    if report.when == "call" and report.failed:
        item.stash[_FAILED] = True
    return report


def _destroy_closed_windows() -> None:
    """Destroy the closed windows, each while this function holds its only reference.

    A window's C++ side must go while nothing else holds its Python side. Some of its Python
    wrappers are of objects C++ made that are not QObjects (the invisible root item of
    pyqtgraph's parameter tree); Qt does not tell PySide when such an object goes, so while
    the window's Python side is held, the wrapper stays registered after its object is freed,
    and PySide hands it out for a new object at the freed address (seen as a rare abort, or a
    spin box's line edit coming back as a QTreeWidgetItem). pytest lets go of a test's
    fixture values only after its teardown, so the window of one test is destroyed when the
    next window is built, or when the session finishes."""
    from PySide6.QtCore import QEvent
    from PySide6.QtWidgets import QApplication, QTreeWidget

    from hexamodel_gui.jobs import Worker

    roots = []
    while _closed_windows:
        main = _closed_windows.pop()
        for worker in main.findChildren(Worker):  # a QThread destroyed running aborts
            worker.wait()
        # the trees' invisible root items (pyqtgraph's tree returns its own Python object,
        # which holds the wrapper of the C++ item): what a held window leaves stale
        roots += [weakref.ref(tree.invisibleRootItem()) for tree in main.findChildren(QTreeWidget)]
        main.deleteLater()
        QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
        del main
    gc.collect()
    assert not [root for root in roots if root() is not None], \
        "a destroyed window's tree root item still has its Python wrapper"


def pytest_sessionfinish(session):
    """The last closed window is destroyed once pytest has let go of it (see window)."""
    if _closed_windows:
        _destroy_closed_windows()


@pytest.fixture
def adopt_window(request):
    """``adopt_window(window)`` (returns it): ``window``, built by the test, is closed after
    the test and destroyed before the next window is built (_destroy_closed_windows says why).
    Not ``qtbot.addWidget``: it destroys the window during the teardown."""
    from PySide6.QtWidgets import QApplication

    from hexamodel_gui.jobs import Worker

    _destroy_closed_windows()
    adopted = []

    def adopt(main):
        adopted.append(main)
        return main

    yield adopt
    for main in adopted:
        main.close()
    QApplication.processEvents()
    (_kept_windows if request.node.stash.get(_FAILED, False) else _closed_windows).extend(adopted)
    for main in adopted:
        assert not [worker for worker in main.findChildren(Worker) if worker.isRunning()]
    assert not [widget for widget in QApplication.topLevelWidgets() if widget.isVisible()]


@pytest.fixture
def window(qtbot, adopt_window):
    """A main window over the default platform and trajectory, closed after the test and
    destroyed before the next window is built (_destroy_closed_windows says why)."""
    from hexamodel_gui.window import MainWindow

    main = adopt_window(MainWindow())
    main.show()
    qtbot.waitExposed(main)
    return main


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
