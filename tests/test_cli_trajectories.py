"""The simulate, envelope, workspace and manoeuvres commands, end to end: through the
command line's main in this process (the ``hexamodel`` fixture: its exit status and what it
wrote to the file descriptors 1 and 2), and ``python -m hexamodel`` in a subprocess once."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_support import main_in_process

from hexamodel import Platform
from hexamodel.io.results import RESULT_COLUMNS
from hexamodel.io.trajectory_files import write_trajectory
from hexamodel.trajectories.manoeuvres import list_manoeuvres, manoeuvre

SRC = Path(__file__).resolve().parents[1] / "src"


@pytest.fixture
def hexamodel(monkeypatch, capfd):
    """``hexamodel(*args, cwd=None)``: the command run by main() in this process, in ``cwd``
    (without the interpreter's start and imports a subprocess costs each run)."""
    def run(*args, cwd=None) -> subprocess.CompletedProcess:
        return main_in_process(args, cwd, monkeypatch, capfd)
    return run


def python_m_hexamodel(*args) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(SRC), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "hexamodel", *map(str, args)], env=env,
                          capture_output=True, text=True, timeout=300)


def assert_one_line_error(run, *words):
    assert run.returncode == 2, run
    assert "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, run.stderr
    for word in words:
        assert word in lines[0]


@pytest.mark.parametrize("command", ["simulate", "envelope", "workspace", "manoeuvres"])
def test_every_command_has_help(hexamodel, command):
    run = hexamodel(command, "--help")
    assert run.returncode == 0 and "usage: hexamodel " + command in run.stdout


def test_manoeuvres_lists_every_name(hexamodel):
    run = hexamodel("manoeuvres")
    assert run.returncode == 0
    assert [line.split()[0] for line in run.stdout.splitlines()] == list_manoeuvres()


def test_envelope_json_is_keyed_by_dof_with_negative_min(hexamodel, tmp_path):
    config = tmp_path / "platform.toml"
    Platform.default().to_file(config)
    run = hexamodel("envelope", "--config", config, "--json")
    assert run.returncode == 0, run.stderr
    table = json.loads(run.stdout)
    assert list(table) == ["surge", "sway", "heave", "roll", "pitch", "yaw"]
    for entry in table.values():
        assert entry["min"] < 0 < entry["max"]
        assert entry["velocity"] > 0 and entry["acceleration"] > 0
    assert table["heave"]["max"] == pytest.approx(0.35, abs=0.03)
    assert table["yaw"]["max"] == pytest.approx(np.radians(25), abs=np.radians(1))
    text = hexamodel("envelope")
    assert text.returncode == 0 and "surge" in text.stdout and "deg" in text.stdout


def test_simulate_a_named_manoeuvre_writes_results_and_plot(hexamodel, tmp_path):
    pytest.importorskip("matplotlib")  # the plot needs the fmu extra
    out, plot = tmp_path / "results.csv", tmp_path / "results.png"
    run = hexamodel("simulate", "--trajectory", "cyclic_pitch_doublet", "--out", out,
                    "--plot", plot, "--sample-rate", 50)
    assert run.returncode == 0, run.stderr
    assert "feasible" in run.stdout and "margin" in run.stdout
    assert "simulate" in run.stderr and "100%" in run.stderr  # the progress bar
    header = out.read_text().splitlines()[0].split(",")
    assert tuple(header) == RESULT_COLUMNS
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert table.shape == (501, len(RESULT_COLUMNS))
    assert np.all(table[:, header.index("limits.ok")] == 1)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_a_csv_file_and_strict_fails_when_infeasible(hexamodel, tmp_path):
    platform = Platform.default()
    trajectory = manoeuvre("pedal_turn", platform, sample_rate=50.0, scale=1.5)
    path = tmp_path / "big_turn.csv"
    write_trajectory(trajectory, path, derivatives=False)
    run = hexamodel("simulate", "--trajectory", path, "--strict")
    assert run.returncode == 1
    assert "NOT feasible" in run.stdout
    relaxed = hexamodel("simulate", "--trajectory", path, "--out", tmp_path / "r.csv")
    assert relaxed.returncode == 0


def test_workspace_csv_and_png(hexamodel, tmp_path):
    pytest.importorskip("matplotlib")  # the PNG needs the fmu extra
    out = tmp_path / "ws.csv"
    run = hexamodel("workspace", "--orientation", "0,0,10", "--points", 20, "--out", out)
    assert run.returncode == 0, run.stderr
    assert "volume" in run.stdout and "100%" in run.stderr
    # what it wrote, in cue's words (results: the CSV, plot: the picture)
    assert run.stdout.splitlines()[-1] == f"results: {out}"
    points = np.loadtxt(out, delimiter=",", skiprows=1)
    assert out.read_text().splitlines()[0] == "x,y,z,condition"
    platform = Platform.default()
    poses = np.column_stack([points[:, :3], np.zeros((len(points), 2)),
                             np.full(len(points), np.radians(10))]) + platform.neutral_pose
    lengths = platform.inverse_kinematics(poses)
    assert np.all((lengths >= 1.606) & (lengths <= 2.206))
    np.testing.assert_allclose(points[:, 3], platform.condition_number(poses), rtol=1e-6)
    png = tmp_path / "ws.png"
    run = hexamodel("workspace", "--points", 16, "--out", png)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[-1] == f"plot: {png}"
    assert png.read_bytes()[:4] == b"\x89PNG"
    orientation = hexamodel("workspace", "--position", "0,0,0.1", "--points", 12, "--out",
                            tmp_path / "orientation.csv")
    assert orientation.returncode == 0, orientation.stderr
    assert (tmp_path / "orientation.csv").read_text().startswith("roll,pitch,yaw,condition")


@pytest.mark.parametrize("args, words", [
    (["simulate", "--trajectory", "barrel_roll"], ["barrel_roll", "neither"]),
    (["simulate", "--trajectory", "absent.csv"], ["no such trajectory file"]),
    (["simulate", "--trajectory", "pedal_turn", "--config", "absent.toml"], ["--config"]),
    (["simulate", "--trajectory", "pedal_turn", "--sample-rate", "0"], ["--sample-rate"]),
    (["simulate", "--trajectory", "pedal_turn", "--sample-rate", "inf"], ["--sample-rate"]),
    (["simulate", "--trajectory", "pedal_turn", "--sample-rate", "nan"], ["--sample-rate"]),
    (["simulate", "--trajectory", "pedal_turn", "--out", "no/such/dir/r.csv"], ["--out"]),
    (["envelope", "--config", "absent.toml"], ["--config"]),
    (["workspace", "--orientation", "1,2", "--out", "w.csv"], ["--orientation"]),
    (["workspace", "--out", "w.txt"], [".csv or .png"]),
    (["workspace", "--points", "1", "--out", "w.csv"], ["--points"]),
    (["workspace", "--orientation", "0,0,80", "--out", "w.csv"], ["reachable"]),
])
def test_bad_input_gives_a_one_line_message(hexamodel, tmp_path, args, words):
    assert_one_line_error(hexamodel(*args, cwd=tmp_path), *words)


def test_bad_trajectory_file_names_column_and_row(hexamodel, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,0,0,x,0,0\n")
    assert_one_line_error(hexamodel("simulate", "--trajectory", path), "'roll'", "row 2")


def test_bad_config_is_one_line(hexamodel, tmp_path):
    config = tmp_path / "bad.toml"
    config.write_text("[payload]\nmass = -1\n")
    assert_one_line_error(hexamodel("envelope", "--config", config), "payload.mass")


def test_manoeuvres_with_a_config_says_which_are_feasible_there(hexamodel, tmp_path):
    from hexamodel import simulate

    default = Platform.default()
    peaks = {name: float(np.max(np.abs(simulate(default, manoeuvre(name, default)).velocities)))
             for name in list_manoeuvres()}
    limit = float(np.median(list(peaks.values())))  # some manoeuvres faster, some slower
    assert min(peaks.values()) < limit < max(peaks.values())
    config = tmp_path / "slow.toml"
    default.replace(**{"actuator.max_velocity": limit}).to_file(config)
    run = hexamodel("manoeuvres", "--config", config)
    assert run.returncode == 0, run.stderr
    lines = {line.split()[0]: line for line in run.stdout.splitlines()}
    assert list(lines) == list_manoeuvres()
    for name, peak in peaks.items():
        if peak <= limit:
            assert "  feasible" in lines[name] and "NOT" not in lines[name]
        else:
            assert "NOT feasible: speed" in lines[name]
    Platform.default().to_file(config)
    run = hexamodel("manoeuvres", "--config", config)  # docs/trajectories.md: all feasible
    assert run.returncode == 0 and run.stdout.count("  feasible") == len(peaks)
    assert "NOT" not in run.stdout
    assert_one_line_error(hexamodel("manoeuvres", "--config", tmp_path / "absent.toml"),
                          "--config")


def test_a_csv_with_a_byte_order_mark_is_read(hexamodel, tmp_path):
    path = tmp_path / "bom.csv"
    rows = "\n".join(f"{0.01 * k:g},0,0,{0.01 * np.sin(0.1 * k):.6f},0,0,0" for k in range(50))
    path.write_text("t,x,y,z,roll,pitch,yaw\n" + rows + "\n", encoding="utf-8-sig")
    assert path.read_bytes().startswith(b"\xef\xbb\xbf")
    run = hexamodel("simulate", "--trajectory", path)
    assert run.returncode == 0, run.stderr
    assert "bom: 50 samples" in run.stdout


def test_a_csv_that_is_not_utf8_is_a_one_line_error_naming_the_file(hexamodel, tmp_path):
    path = tmp_path / "latin.csv"
    path.write_bytes("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0 # \xe9\n".encode("latin-1"))
    assert_one_line_error(hexamodel("simulate", "--trajectory", path), str(path), "UTF-8")


def test_too_few_rows_to_estimate_derivatives_is_a_one_line_error_naming_the_file(hexamodel,
                                                                                  tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n"
                    "0.02,0,0,0.001,0,0,0\n")
    assert_one_line_error(hexamodel("simulate", "--trajectory", path), str(path),
                          "at least 5 rows")


def test_no_command_is_info_with_its_options(hexamodel, tmp_path):
    config = tmp_path / "heavy.toml"
    Platform.default().replace(**{"payload.mass": 3000.0}).to_file(config)
    run = hexamodel("--config", config)
    assert run.returncode == 0, run.stderr
    assert run.stdout == hexamodel("info", "--config", config).stdout
    assert "payload 3000 kg" in run.stdout
    assert hexamodel().stdout == hexamodel("info").stdout
    assert_one_line_error(hexamodel("--config", tmp_path / "absent.toml"), "--config")
    help_ = python_m_hexamodel("--help")    # the module's entry point, once
    assert help_.returncode == 0 and "COMMAND" in help_.stdout


def numeric_options():
    """(command, option, help) of every option of every command that takes numbers."""
    import argparse

    from hexamodel.cli import build_parser

    commands = next(a for a in build_parser()._actions
                    if isinstance(a, argparse._SubParsersAction)).choices
    for name, parser in commands.items():
        for action in parser._actions:
            if action.option_strings and action.type in (int, float):
                yield name, action, (action.help or "") % vars(action)


def test_every_numeric_option_says_its_default_and_seconds_say_so():
    options = list(numeric_options())
    assert len(options) > 20
    for command, action, text in options:
        assert "default" in text, (command, action.option_strings, text)
        if action.type is float and action.metavar in ("S", "H"):   # a time
            assert "[s]" in text or "seconds" in text, (command, action.option_strings, text)
