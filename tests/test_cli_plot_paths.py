"""``--plot FILE``: a name whose suffix is no picture format is refused before any work (not
by matplotlib after the whole run, nor named by the temporary file it was written to)."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from cli_support import error_line, main_in_process

from hexamodel import AircraftMotion
from hexamodel.io.aircraft_files import write_aircraft_motion

pytest.importorskip("matplotlib", reason="plots need the fmu extra (matplotlib)")


@pytest.fixture
def hexamodel(monkeypatch, capfd):
    """``hexamodel(*args, cwd=...)``: the command run by main() in this process, in ``cwd``."""
    def run(*args, cwd) -> subprocess.CompletedProcess:
        return main_in_process(args, cwd, monkeypatch, capfd)
    return run


def gentle_flight(path):
    t = np.arange(0.0, 2.0, 0.01)
    force = np.column_stack([np.sin(t), np.zeros_like(t), np.full_like(t, -9.80665)])
    write_aircraft_motion(path, AircraftMotion(t, force, np.zeros((t.size, 3))))


@pytest.mark.parametrize("command", [
    ("simulate", "--trajectory", "pedal_turn"),
    ("cue", "--motion", "flight.csv"),
])
@pytest.mark.parametrize("name", ["results", "results.txt"])
def test_a_plot_without_a_picture_suffix_is_refused_before_the_work(tmp_path, command, name,
                                                                    hexamodel):
    gentle_flight(tmp_path / "flight.csv")
    run = hexamodel(*command, "--out", "r.csv", "--plot", name, cwd=tmp_path)
    assert error_line(run) == (f"hexamodel {command[0]}: error: --plot: {name} has no suffix "
                               f"of a picture format matplotlib writes (.png, .svg, .pdf, "
                               f".jpg, ...)")
    assert run.stdout == ""  # nothing was computed, so no table
    assert sorted(path.name for path in tmp_path.iterdir()) == ["flight.csv"]


def test_another_picture_format_is_written_in_that_format(tmp_path, hexamodel):
    run = hexamodel("simulate", "--trajectory", "pedal_turn", "--sample-rate", "20",
                    "--plot", "r.svg", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "r.svg").read_text(encoding="utf-8").lstrip().startswith("<?xml")
    assert [path.name for path in tmp_path.iterdir()] == ["r.svg"]
