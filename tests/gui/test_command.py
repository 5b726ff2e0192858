"""``hexamodel gui`` on the command line: the screenshot mode and its one-line errors."""

import subprocess
import sys

import numpy as np
import pytest
from cli_support import error_line, main_in_process
from PySide6.QtGui import QImage


@pytest.fixture
def hexamodel(child_env):
    def run(*args, **env):
        return subprocess.run([sys.executable, "-m", "hexamodel", *args], env=child_env(**env),
                              capture_output=True, text=True, timeout=120)
    return run


def test_screenshot_mode_writes_the_window_and_exits(hexamodel, tmp_path):
    path = tmp_path / "shot.png"
    run = hexamodel("gui", "--screenshot", str(path), QT_QPA_PLATFORM="offscreen")
    assert run.returncode == 0, run.stderr
    image = QImage(str(path))
    assert image.width() >= 800 and image.height() >= 600
    grey = np.array([[image.pixelColor(x, y).lightness() for x in range(0, image.width(), 9)]
                     for y in range(0, image.height(), 9)], dtype=float)
    assert grey.std() > 10.0


@pytest.fixture
def refused(monkeypatch, capfd):
    """``refused(*args, **env)``: the one error line of ``hexamodel ARGS``, refused before any
    window is built, run as the command's ``main`` in this process with ``env`` set (a
    subprocess would spend seconds starting Qt to print one line: the screenshot tests run the
    real command)."""
    def run(*args, **env):
        for name, value in env.items():
            monkeypatch.setenv(name, value)
        return error_line(main_in_process(args, None, monkeypatch, capfd))
    return run


def test_bad_input_gives_a_one_line_error(refused, tmp_path):
    # the trajectory is checked before any window, in the option's name, as simulate does
    assert "--trajectory: 'no such manoeuvre' is neither a built-in manoeuvre" in refused(
        "gui", "--trajectory", "no such manoeuvre", "--screenshot", tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()
    assert "--trajectory: no such trajectory file" in refused(
        "gui", "--trajectory", tmp_path / "missing.csv", "--screenshot", tmp_path / "x.png")
    assert "no such file" in refused("gui", "--config", tmp_path / "missing.toml")
    # --mpc FILE.toml: with the MPC only, a file that exists, of MpcParameters fields
    (tmp_path / "typo.toml").write_text("[mpc]\nweight_jerks = 1.0\n")
    assert "--mpc: only with --algorithm mpc" in refused("gui", "--mpc", tmp_path / "typo.toml")
    assert "--mpc: no such file" in refused("gui", "--algorithm", "mpc", "--mpc",
                                            tmp_path / "absent.toml")
    assert "unknown key(s) weight_jerks" in refused("gui", "--algorithm", "mpc", "--mpc",
                                                    tmp_path / "typo.toml")


def test_without_a_display_a_screenshot_is_made_offscreen(hexamodel, refused, tmp_path):
    path = tmp_path / "shot.png"
    run = hexamodel("gui", "--screenshot", str(path), QT_QPA_PLATFORM="", DISPLAY="",
                    WAYLAND_DISPLAY="")
    assert run.returncode == 0, run.stderr
    # nothing on stderr: not the offscreen platform's 'This plugin does not support
    # propagateSizeHints()' for the window it was asked to draw
    assert run.stderr == ""
    assert not QImage(str(path)).isNull()
    line = refused("gui", QT_QPA_PLATFORM="", DISPLAY="", WAYLAND_DISPLAY="")
    assert "no display" in line
    # it suggests what does show a window (an X server such as Xvfb) or needs none
    # (--screenshot), not the offscreen platform, which would open a window nobody sees
    assert "Xvfb" in line and "--screenshot" in line
    assert "offscreen" not in line


def test_the_window_is_not_opened_on_an_invisible_qt_platform(refused):
    line = refused("gui", QT_QPA_PLATFORM="offscreen")
    assert "QT_QPA_PLATFORM=offscreen shows no window" in line
    assert "Xvfb" in line and "--screenshot" in line


def test_without_the_gui_extra_the_command_says_what_to_install(child_env):
    code = ("import sys; sys.modules['PySide6'] = None\n"
            "from hexamodel.cli import main\n"
            "sys.exit(main(['gui']))\n")
    run = subprocess.run([sys.executable, "-c", code], env=child_env(),
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1
    assert "pip install 'hexamodel[gui]'" in run.stderr


def test_tab_brings_a_tab_to_the_front_and_a_bad_name_lists_them(window, hexamodel, tmp_path):
    window.show_tab("workspace")
    assert window.analysis.currentWidget() is window.workspace
    window.show_tab("OMCT")
    assert window.right.currentWidget() is window.omct
    with pytest.raises(ValueError, match="tabs: Legs and pose, Motion cues, OMCT"):
        window.show_tab("nope")
    run = hexamodel("gui", "--tab", "nope", "--screenshot", str(tmp_path / "x.png"),
                    QT_QPA_PLATFORM="offscreen")
    assert run.returncode == 2 and run.stderr.count("\n") == 1
    assert "--tab: no tab 'nope'; tabs: Legs and pose" in run.stderr


def test_the_screenshots_message_handler_drops_only_the_offscreen_noise(capfd):
    """Qt's other messages still reach stderr while a screenshot is made offscreen."""
    from PySide6.QtCore import qInstallMessageHandler, qWarning

    from hexamodel_gui.app import _without_invisible_platform_noise

    previous = qInstallMessageHandler(_without_invisible_platform_noise)
    try:
        qWarning("a real warning")
        qWarning("This plugin does not support propagateSizeHints()")
    finally:
        qInstallMessageHandler(previous)
    assert capfd.readouterr().err == "a real warning\n"


def test_a_variant_flown_only_where_the_variants_fly_alike_is_noted(hexamodel, tmp_path):
    """jsbsim:ah1s_flight_test:3 for 5 s is every variant's flight: the command says so on
    stderr, as cue and tune do (the window said 'variant 3' without a word)."""
    pytest.importorskip("jsbsim")
    run = hexamodel("gui", "--aircraft", "jsbsim:ah1s_flight_test:3", "--duration", "5",
                    "--screenshot", str(tmp_path / "shot.png"), QT_QPA_PLATFORM="offscreen")
    assert run.returncode == 0, run.stderr
    assert run.stderr.splitlines() == [
        "hexamodel gui: note: --aircraft jsbsim:ah1s_flight_test:3 (--duration 5) ends at 5 s: "
        "the AH-1S flight test's variants fly alike until 120 s (run-up, lift-off, hover), so "
        "this is every variant's flight; fly past 120 s for the variant's own"]
    assert (tmp_path / "shot.png").stat().st_size > 0
