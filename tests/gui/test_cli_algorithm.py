"""``hexamodel gui --algorithm classical|mpc --prediction --tracking``: the command line's
choice reaches the Motion cues tab, and what cannot run is refused before any window opens."""

from __future__ import annotations

import pytest
from cli_support import error_line, hexamodel, main_in_process

from hexamodel.cli import build_parser
from hexamodel.cli.gui import check_arguments, window_options
from hexamodel.cueing.mpc import MpcParameters
from hexamodel_gui.app import build_window

from .conftest import require


def window_of(*argv: str):
    """The window ``hexamodel gui ARGV`` opens: the command's own parsing, checks and
    options, then the GUI's ``build_window``."""
    args = build_parser().parse_args(["gui", *argv])
    check_arguments(args)
    return build_window(**window_options(args))


@pytest.fixture
def out(tmp_path):
    """The folder the refused commands would write their picture in (the command runs in
    its parent, where a hidden package's site folder goes)."""
    folder = tmp_path / "out"
    folder.mkdir()
    return folder


@pytest.mark.parametrize(("argv", "expected"), [
    ((), ("classical", MpcParameters().prediction, MpcParameters().tracking)),
    # neither is the default (decay, perceived), so each choice is seen to arrive
    (("--algorithm", "mpc", "--prediction", "hold", "--tracking", "physical"),
     ("mpc", "hold", "physical")),
])
def test_the_algorithm_and_the_mpcs_mode_reach_the_motion_cues_tab(qapp, adopt_window, argv,
                                                                   expected):
    if "mpc" in argv:
        require("casadi", "mpc")
    window = adopt_window(window_of(*argv))
    cues = window.cues
    assert (cues.algorithm_key, *cues.mpc_mode) == expected
    assert window.last_error == ""  # the MPC was not refused (CasADi is here)


def test_the_mpcs_mode_without_the_mpc_is_refused_before_a_window_opens(out, monkeypatch,
                                                                        capfd):
    # the command's main in this process: refused before Qt is started (the next test runs
    # the real command)
    run = main_in_process(["gui", "--prediction", "hold", "--screenshot", out / "shot.png"],
                          out.parent, monkeypatch, capfd)
    assert error_line(run) == "hexamodel gui: error: --prediction: only with --algorithm mpc"
    assert list(out.iterdir()) == []  # no picture, not even a partial one
    args = build_parser().parse_args(["gui", "--tracking", "perceived"])
    with pytest.raises(ValueError, match="^--tracking: only with --algorithm mpc$"):
        check_arguments(args)


def test_the_mpc_without_casadi_names_the_extra_before_a_window_opens(out):
    run = hexamodel("gui", "--algorithm", "mpc", "--screenshot", out / "shot.png",
                    cwd=out.parent, hidden=("casadi",))
    assert error_line(run) == ("hexamodel gui: error: --algorithm mpc needs casadi, which is "
                               "not installed: pip install 'hexamodel[mpc]'")
    assert list(out.iterdir()) == []


def test_a_bad_algorithm_is_refused_by_the_parser(out):
    run = hexamodel("gui", "--algorithm", "lqr", "--screenshot", out / "shot.png",
                    cwd=out.parent)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "--algorithm: invalid choice: 'lqr'" in run.stderr
    assert list(out.iterdir()) == []
