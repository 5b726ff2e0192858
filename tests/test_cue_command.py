"""Aircraft-motion CSV files and ``hexamodel cue``, end to end through the command line's
main (in this process: the module's entry point ``python -m hexamodel`` is run once, by
test_cli_trajectories)."""

import csv
import re
import subprocess

import numpy as np
import pytest
from cli_support import ROOT, main_in_process

from hexamodel import AircraftMotion, Platform, WashoutParameters
from hexamodel.io.aircraft_files import read_aircraft_motion, write_aircraft_motion

G = 9.80665


@pytest.fixture
def hexamodel(monkeypatch, capfd):
    """``hexamodel(*args)``: the command run by main() in this process."""
    def run(*args) -> subprocess.CompletedProcess:
        return main_in_process(args, None, monkeypatch, capfd)
    return run


def violent_motion(n=1500, dt=0.01):
    t = np.arange(n) * dt
    force = np.column_stack([G * np.sign(np.sin(0.9 * t)), 0.6 * G * np.sin(1.7 * t),
                             -G + 1.5 * G * np.sin(2.3 * t)])
    rate = np.column_stack([0.8 * np.sin(t), 0.6 * np.sin(0.5 * t), 1.0 * np.sin(0.3 * t)])
    return AircraftMotion(t, force, rate)


def test_motion_files_round_trip_exactly(tmp_path):
    motion = violent_motion(50)
    write_aircraft_motion(tmp_path / "m.csv", motion)
    back = read_aircraft_motion(tmp_path / "m.csv")
    for name in ("time", "specific_force", "angular_rate"):
        np.testing.assert_array_equal(getattr(back, name), getattr(motion, name))


@pytest.mark.parametrize("text, pattern", [
    ("t,f_x,f_y,f_z,p,q\n0,0,0,-9.8,0,0\n", r"header \(line 1\): missing column 'r'"),
    ("t,f_x,f_y,f_z,p,q,r,w\n0,0,0,-9.8,0,0,0,1\n", r"header \(line 1\): unknown column 'w'"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0,0,0,-9.8,0,0,0\n",
     r"row 2 \(line 3\), column 't': time 0 s does not increase"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,nan,-9.8,0,0,0\n", r"row 1 \(line 2\), column 'f_y': 'nan' is not "
     r"finite"),
    ("# comment\nt,f_x,f_y,f_z,p,q,r\n0,0,x,-9.8,0,0,0\n",
     r"row 1 \(line 3\), column 'f_y': 'x' is not a number"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0\n", r"row 1 \(line 2\): 6 values for 7 columns"),
    ("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n0.02,0,0,-9.8,0,0,0\n"
     "0.04,0,0,-9.8,0,0,0\n", r"row 4 \(line 5\), column 't': time 0.04 s is 0.02 s after the "
     r"previous sample.*not evenly spaced"),
])
def test_bad_motion_files_are_refused_naming_row_and_column(tmp_path, text, pattern):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=pattern) as error:
        read_aircraft_motion(path)
    assert str(error.value).startswith(f"{path}: ")


def test_motion_and_trajectory_files_word_their_errors_alike(tmp_path):
    from hexamodel.io.trajectory_files import read_trajectory

    motion, trajectory = tmp_path / "m.csv", tmp_path / "t.csv"
    motion.write_text("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.1,0,0,-9.8,0,zz,0\n")
    trajectory.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,0,0,0,zz,0\n")
    messages = []
    for path, read in ((motion, read_aircraft_motion),
                       (trajectory, lambda p: read_trajectory(p, np.zeros(6)))):
        with pytest.raises(ValueError) as error:
            read(path)
        messages.append(str(error.value).replace(str(path), "FILE"))
    assert messages == ["FILE: row 2 (line 3), column 'q': 'zz' is not a number",
                        "FILE: row 2 (line 3), column 'pitch': 'zz' is not a number"]


def test_unevenly_spaced_motion_is_read_on_request_but_refused_by_the_washout(tmp_path):
    path = tmp_path / "uneven.csv"
    path.write_text("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n"
                    "0.05,0,0,-9.8,0,0,0\n")
    motion = read_aircraft_motion(path, evenly_spaced=False)
    with pytest.raises(ValueError, match="not evenly spaced"):
        motion.step  # noqa: B018


def test_cue_with_unevenly_spaced_motion_names_the_file_and_the_row(tmp_path, hexamodel):
    motion = violent_motion(20)
    time = motion.time.copy()
    time[12:] += 0.004  # row 13 comes late
    path = tmp_path / "late.csv"
    write_aircraft_motion(path, AircraftMotion(time, motion.specific_force, motion.angular_rate))
    run = hexamodel("cue", "--motion", path)
    assert run.returncode == 2
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    assert f"{path}: row 13 (line 14), column 't'" in lines[0]
    assert "not evenly spaced" in lines[0]


def test_cue_keeps_the_legs_in_stroke_and_says_when_it_limited(tmp_path, hexamodel):
    write_aircraft_motion(tmp_path / "m.csv", violent_motion())
    config = tmp_path / "sim.toml"
    platform = Platform.default()
    platform.to_file(config)
    full = WashoutParameters.from_parameters(
        {f"gain_{a}": 1.0 for a in ("x", "y", "z", "roll", "pitch", "yaw")})
    config.write_text(config.read_text() + "\n" + full.to_toml())
    run = hexamodel("cue", "--motion", tmp_path / "m.csv", "--config", config,
                    "--out", tmp_path / "r.csv")
    assert run.returncode == 0, run.stderr
    assert "safety layer acting" in run.stdout
    with (tmp_path / "r.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 1500
    # every column is one --help names (it left out the speeds and the limits)
    import argparse

    from hexamodel.cli import build_parser

    commands = next(a for a in build_parser()._actions
                    if isinstance(a, argparse._SubParsersAction)).choices
    described = next(a.help for a in commands["cue"]._actions if "--out" in a.option_strings)
    # and one docs/cueing.md names (it left out the speeds, the condition and the limits)
    page = " ".join((ROOT / "docs" / "cueing.md").read_text(encoding="utf-8").split())
    (on_page,) = re.findall(r"`--out` writes (.*?);", page)
    for name in rows[0]:
        group = name.split(".")[0]
        pattern = (re.sub(r"\[\d\]$", "[i]", name) if "[" in name
                   else f"{group}.*" if group in ("aircraft", "command", "cue") else name)
        assert pattern in described, (name, described)
        assert f"`{pattern}`" in on_page, (name, on_page)
    limited = np.array([int(r["cueing.limited"]) for r in rows])
    lengths = np.array([[float(r[f"leg.length[{i}]"]) for i in range(1, 7)] for r in rows])
    assert 0 < limited.mean() < 1
    a = platform.actuator
    assert lengths.min() >= a.min_length + full.stroke_margin
    assert lengths.max() <= a.max_length - full.stroke_margin


def test_cue_with_zero_gains_leaves_the_platform_at_neutral(tmp_path, hexamodel):
    write_aircraft_motion(tmp_path / "m.csv", violent_motion(300))
    config = tmp_path / "still.toml"
    Platform.default().to_file(config)
    still = WashoutParameters.from_parameters(
        {f"gain_{a}": 0.0 for a in ("x", "y", "z", "roll", "pitch", "yaw")})
    config.write_text(config.read_text() + "\n" + still.to_toml())
    run = hexamodel("cue", "--motion", tmp_path / "m.csv", "--config", config,
                    "--out", tmp_path / "r.csv")
    assert run.returncode == 0, run.stderr
    with (tmp_path / "r.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    commands = np.array([[float(r[f"command.{a}"]) for a in ("x", "y", "z", "roll", "pitch",
                                                             "yaw")] for r in rows])
    assert np.all(commands == 0.0)


def test_cue_refuses_a_bad_file_in_one_line(tmp_path, hexamodel):
    (tmp_path / "bad.csv").write_text("t,f_x\n0,1\n")
    run = hexamodel("cue", "--motion", tmp_path / "bad.csv")
    assert run.returncode == 2 and "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "missing" in lines[0]
    assert hexamodel("cue", "--help").returncode == 0


def test_cue_score_json(tmp_path, hexamodel):
    import json

    write_aircraft_motion(tmp_path / "m.csv", violent_motion(800))
    done = hexamodel("cue", "--motion", tmp_path / "m.csv", "--score", "--json")
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    assert set(data["score"]["axes"]) == {"f_x", "f_y", "f_z", "p", "q", "r"}
    assert data["score"]["total"] > 0 and 0 <= data["limited_fraction"] <= 1
    for axis in data["score"]["axes"].values():
        assert set(axis) == {"rms", "correlation", "delay_s", "false_cue_s"}
    text = hexamodel("cue", "--motion", tmp_path / "m.csv", "--score", "--plot",
                     tmp_path / "c.png")
    assert text.returncode == 0, text.stderr
    assert "perceived cueing score" in text.stdout and (tmp_path / "c.png").stat().st_size
    assert hexamodel("cue", "--motion", tmp_path / "m.csv", "--json").returncode == 2


def test_the_delay_of_an_axis_the_flight_does_not_move_is_null_and_n_a(tmp_path, hexamodel):
    """A flight in the pitch plane: no sway, roll or yaw. Their delays and correlations are
    not defined (the table said -1.00 s, the search's bound, and a correlation of 0.000 for
    such an axis); the JSON stays strict JSON."""
    import json

    t = np.arange(800) * 0.01
    write_aircraft_motion(tmp_path / "m.csv", AircraftMotion(
        t, np.column_stack([2 * np.sin(t), 0 * t, -G + np.sin(2 * t)]),
        np.column_stack([0 * t, 0.1 * np.sin(t), 0 * t])))

    def no_constant(name):
        raise AssertionError(f"{name} in the JSON")

    done = hexamodel("cue", "--motion", tmp_path / "m.csv", "--score", "--json")
    assert done.returncode == 0, done.stderr
    axes = json.loads(done.stdout, parse_constant=no_constant)["score"]["axes"]
    assert {name for name, axis in axes.items() if axis["delay_s"] is None} == {"f_y", "p", "r"}
    assert all(set(axis) == {"rms", "correlation", "delay_s", "false_cue_s"}
               for axis in axes.values())
    text = hexamodel("cue", "--motion", tmp_path / "m.csv", "--score")
    rows = {line.split()[0]: line.split() for line in text.stdout.splitlines()
            if line.split() and line.split()[0] in axes}
    assert {name for name, row in rows.items() if row[4] == "n/a"} == {"f_y", "p", "r"}
    assert float(rows["q"][4]) == pytest.approx(axes["q"]["delay_s"], abs=0.005)
    assert {name for name, axis in axes.items() if axis["correlation"] is None} == {"f_y", "p",
                                                                                   "r"}
    assert {name for name, row in rows.items() if row[3] == "n/a"} == {"f_y", "p", "r"}
    assert float(rows["q"][3]) == pytest.approx(axes["q"]["correlation"], abs=0.0005)


def test_a_variant_flown_only_where_the_variants_fly_alike_is_noted(tmp_path, hexamodel):
    """--variant 3 for the default 60 s is variant 1's flight too: the command says so (on
    stderr, the report unchanged); not without a variant, nor past the fly-off."""
    from hexamodel.cli.common import variant_note

    assert variant_note("v", "ah1s_flight_test", 3, 120.0) is not None
    assert variant_note("v", "ah1s_flight_test", 3, 120.01) is None
    assert variant_note("v", "ah1s_flight_test", None, 60.0) is None
    pytest.importorskip("jsbsim")
    short = hexamodel("cue", "--jsbsim", "ah1s_flight_test", "--variant", "3", "--duration",
                      "2", "--step", "0.05")
    assert short.returncode == 0, short.stderr
    notes = [line for line in short.stderr.splitlines() if "note:" in line]
    assert notes == ["hexamodel cue: note: --variant 3 (--duration 2) ends at 2 s: the AH-1S "
                     "flight test's variants fly alike until 120 s (run-up, lift-off, hover), "
                     "so this is every variant's flight; fly past 120 s for the variant's own"]
    plain = hexamodel("cue", "--jsbsim", "ah1s_flight_test", "--duration", "2", "--step",
                      "0.05")
    assert "note:" not in plain.stderr
    # NAME:VARIANT, as tune --jsbsim takes it, is NAME --variant VARIANT (it was 'no JSBSim
    # script ah1s_flight_test:3')
    colon = hexamodel("cue", "--jsbsim", "ah1s_flight_test:3", "--duration", "2", "--step",
                      "0.05")
    assert colon.returncode == 0, colon.stderr
    assert colon.stdout == short.stdout
    assert colon.stdout.startswith("ah1s_flight_test variant 3: 41 samples over 2 s")
