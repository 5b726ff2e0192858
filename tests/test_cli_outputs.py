"""Every command checks its arguments and output paths before any work, and never leaves half
an output: cli.common.Outputs on a real file system, the refusals through the command line's
main in this process, the runs in a subprocess."""

from __future__ import annotations

import subprocess
import urllib.error
import urllib.request
import warnings
from pathlib import Path

import numpy as np
import pytest
from cli_support import error_line, hexamodel, main_in_process

from hexamodel import AircraftMotion, __version__
from hexamodel.cli.common import Outputs
from hexamodel.io.aircraft_files import write_aircraft_motion

CHECKPOINT = "checkpoint.json"  # hexamodel.analysis.design.CHECKPOINT (no extra needed here)


def listing(folder) -> dict[str, bytes]:
    """Every file under ``folder`` (hidden ones too) by relative path, with its content."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


# -- Outputs ---------------------------------------------------------------------------------


def test_a_file_is_put_in_place_at_the_end_and_an_error_leaves_the_old_one(tmp_path):
    target = tmp_path / "results.csv"
    target.write_text("old")
    outputs = Outputs()
    stage = outputs.file(target, "--out")
    assert stage.parent == tmp_path and stage.suffix == ".csv" and stage != target
    with pytest.raises(RuntimeError, match="halfway"), outputs:
        stage.write_text("half")
        raise RuntimeError("halfway")
    assert listing(tmp_path) == {"results.csv": b"old"}
    outputs = Outputs()
    stage = outputs.file(target, "--out")
    with outputs:
        stage.write_text("new")
        assert target.read_text() == "old"  # until the end
    assert listing(tmp_path) == {"results.csv": b"new"}


def test_paths_are_checked_when_declared(tmp_path):
    (tmp_path / "folder").mkdir()
    (tmp_path / "file").write_text("x")
    outputs = Outputs()
    with pytest.raises(ValueError, match="--out: no such directory: .*missing"):
        outputs.file(tmp_path / "missing" / "a.csv", "--out")
    with pytest.raises(ValueError, match="--out: .*folder is a directory; give a file"):
        outputs.file(tmp_path / "folder", "--out")
    with pytest.raises(ValueError, match=r"--shot: give a \.png file"):
        outputs.file(tmp_path / "a.jpg", "--shot", suffixes=(".png",))
    with pytest.raises(ValueError, match="--out: .*file is a file; give a directory"):
        outputs.folder(tmp_path / "file", "--out")
    outputs.file(tmp_path / "a.csv", "--out")
    with pytest.raises(ValueError, match="--plot and --out name the same path"):
        outputs.file(tmp_path / "a.csv", "--plot")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "folder"]


def test_a_result_folder_is_refused_unless_overwrite_and_replaced_only_at_the_end(tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    Outputs().folder(out, "--out")  # empty: as good as new
    (out / "old.json").write_text("old")
    with pytest.raises(ValueError, match="--out: .*report exists and is not empty: give "
                       "--overwrite"):
        Outputs().folder(out, "--out")
    outputs = Outputs()
    stage = outputs.folder(out, "--out", overwrite=True)
    with pytest.raises(KeyboardInterrupt), outputs:
        (stage / "new.json").write_text("half")
        raise KeyboardInterrupt
    assert listing(tmp_path) == {"report/old.json": b"old"}
    outputs = Outputs()
    stage = outputs.folder(out, "--out", overwrite=True)
    with outputs:
        (stage / "new.json").write_text("new")
    assert listing(tmp_path) == {"report/new.json": b"new"}


def test_a_merged_folder_keeps_its_other_files(tmp_path):
    dist = tmp_path / "dist"
    dist.mkdir()
    (dist / "other.whl").write_text("wheel")
    (dist / "A.fmu").write_text("old")
    outputs = Outputs()
    stage = outputs.folder(dist, "--out", merge=True)
    with outputs:
        (stage / "A.fmu").write_text("new")
        (stage / "B.fmu").write_text("new")
    assert listing(tmp_path) == {"dist/A.fmu": b"new", "dist/B.fmu": b"new",
                                 "dist/other.whl": b"wheel"}


def test_a_resumable_run_keeps_its_checkpoint_after_an_error_and_resume_continues_it(
        tmp_path, capsys):
    out = tmp_path / "run"
    outputs = Outputs()
    stage = outputs.folder(out, "--out", checkpoint=CHECKPOINT)
    assert stage == tmp_path / "run.partial"
    with pytest.raises(KeyboardInterrupt), outputs:
        (stage / CHECKPOINT).write_text("generation 1")
        raise KeyboardInterrupt
    assert "kept in" in capsys.readouterr().err and not out.exists()
    with pytest.raises(ValueError, match="an interrupted run is in .*run.partial: give "
                       "--resume"):
        Outputs().folder(out, "--out", checkpoint=CHECKPOINT)
    outputs = Outputs()
    stage = outputs.folder(out, "--out", resume=True, checkpoint=CHECKPOINT)
    with outputs:
        assert (stage / CHECKPOINT).read_text() == "generation 1"
        (stage / CHECKPOINT).write_text("generation 2")
        (stage / "pareto.csv").write_text("front")
    assert listing(tmp_path) == {"run/checkpoint.json": b"generation 2",
                                 "run/pareto.csv": b"front"}
    with pytest.raises(ValueError, match="--out: .*run holds a run already: give --resume"):
        Outputs().folder(out, "--out", checkpoint=CHECKPOINT)


def test_resuming_a_finished_run_replaces_it_only_when_it_succeeds(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / CHECKPOINT).write_text("generation 2")
    # refused before any progress (e.g. a checkpoint of another problem): the copy goes
    outputs = Outputs()
    outputs.folder(out, "--out", resume=True, checkpoint=CHECKPOINT)
    with pytest.raises(ValueError, match="another problem"), outputs:
        raise ValueError("another problem")
    assert "kept" not in capsys.readouterr().err
    assert listing(tmp_path) == {"run/checkpoint.json": b"generation 2"}
    # interrupted after some progress: that is kept, the finished run too
    outputs = Outputs()
    stage = outputs.folder(out, "--out", resume=True, checkpoint=CHECKPOINT)
    with pytest.raises(KeyboardInterrupt), outputs:
        (stage / CHECKPOINT).write_text("generation 3")
        raise KeyboardInterrupt
    assert listing(tmp_path) == {"run/checkpoint.json": b"generation 2",
                                 "run.partial/checkpoint.json": b"generation 3"}
    outputs = Outputs()
    stage = outputs.folder(out, "--out", overwrite=True, checkpoint=CHECKPOINT)
    with outputs:  # afresh: the interrupted run is dropped first
        assert not (stage / CHECKPOINT).exists()
        (stage / CHECKPOINT).write_text("generation 1")
    assert listing(tmp_path) == {"run/checkpoint.json": b"generation 1"}


def test_resume_needs_a_checkpoint(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "pareto.csv").write_text("a run without its checkpoint")
    with pytest.raises(ValueError, match="--resume: no checkpoint to continue"):
        Outputs().folder(tmp_path / "run", "--out", resume=True, checkpoint=CHECKPOINT)
    with pytest.raises(ValueError, match="--overwrite and --resume: give one"):
        Outputs().folder(tmp_path / "run", "--out", overwrite=True, resume=True,
                         checkpoint=CHECKPOINT)


# -- the commands ----------------------------------------------------------------------------


def flight_csv(folder, seconds: float = 2.0):
    t = np.arange(int(seconds / 0.01)) * 0.01
    path = folder / "flight.csv"
    write_aircraft_motion(path, AircraftMotion(
        t, np.column_stack([2 * np.sin(t), 0.5 * np.sin(2 * t), -9.80665 + 0 * t]),
        np.column_stack([0.1 * np.sin(t), 0 * t, 0.05 + 0 * t])))
    return path


REFUSED = [
    (["omct", "--out", "a-file"], "--out: a-file is a file; give a directory"),
    (["omct", "--out", "full"], "--out: full exists and is not empty: give --overwrite"),
    (["tune", "--jsbsim", "ah1s_flight_test:1", "--held-out", "ah1s_flight_tst:3", "--out",
      "run"], "--held-out ah1s_flight_tst:3: no JSBSim script 'ah1s_flight_tst' (looked for "),
    # the option's value as written, the option in the place of the library's parameter name
    (["cue", "--jsbsim", "nosuch"], "--jsbsim nosuch: no JSBSim script 'nosuch' (looked for "),
    # a variant of a script that reads none (it flew the script's one flight, named a variant)
    (["cue", "--jsbsim", "c1721", "--variant", "2"], "--variant 2: the JSBSim script c1721 has "
     "no variants (it does not read simulation/test-variant)"),
    (["tune", "--jsbsim", "c1721:2", "--out", "run"], "--jsbsim c1721:2: the JSBSim script "
     "c1721 has no variants"),
    (["gui", "--aircraft", "jsbsim:c1721:2", "--screenshot", "g.png"],
     "--aircraft jsbsim:c1721:2: the JSBSim script c1721 has no variants"),
    (["gui", "--aircraft", "jsbsim:nosuch:2", "--screenshot", "g.png"],
     "--aircraft jsbsim:nosuch:2: no JSBSim script 'nosuch' (looked for "),
    (["tune", "--jsbsim", "ah1s_flight_test:1", "ah1s_flight_test:1", "--out", "run"],
     "--jsbsim, --motion: ah1s_flight_test:1 given more than once"),
    (["tune", "--motion", "flight.csv", "--held-out", "ah1s_flight_test:3",
      "ah1s_flight_test:3", "--out", "run"],
     "--held-out, --held-out-motion: ah1s_flight_test:3 given more than once"),
    (["tune", "--jsbsim", "ah1s_flight_test:9", "--out", "run"],
     "--jsbsim ah1s_flight_test:9: the AH-1S flight test has variants 1 to 4"),
    (["tune", "--motion", "flight.csv", "--weight", "other=2", "--out", "run"],
     "--weight: no flight other (flights: flight)"),
    (["tune", "--motion", "flight.csv", "--out", "full"], "--out: full exists and is not "
     "empty (and holds no run to resume): give --overwrite to replace it, or another folder"),
    # tune's checkpoint is its study (docs/tuning.md, its other messages), named as such
    (["tune", "--motion", "flight.csv", "--out", "run", "--resume"],
     "--resume: no study to continue: neither run/study.db nor run.partial/study.db exists"),
    (["design", "--out", "full"], "--out: full exists and is not empty (and holds no run "
     "to resume): give --overwrite"),
    (["design", "--out", "run", "--generations", "0"], "--generations must be at least 1"),
    (["design", "--out", "run", "--population", "3"], "--population must be at least 4"),
    (["design", "--out", "run", "--resume"], "--resume: no checkpoint to continue"),
    (["design", "--out", "full", "--resume"], "--resume: no checkpoint to continue"),
    (["cue", "--jsbsim", "ah1s_flight_test", "--variant", "9"],
     "--variant 9: the AH-1S flight test has variants 1 to 4"),
    (["cue", "--jsbsim", "ah1s_flight_test", "--variant", "0"], "--variant 0: the AH-1S"),
    (["cue", "--jsbsim", "ah1s_flight_test", "--variant", "-1"], "--variant -1: the AH-1S"),
    (["cue", "--motion", "flight.csv", "--variant", "2"], "--variant: only with --jsbsim"),
    (["cue", "--jsbsim", "ah1s_flight_test:3", "--variant", "2"],
     "--jsbsim ah1s_flight_test:3 and --variant 2: give the variant once"),
    (["cue", "--jsbsim", "ah1s_flight_test:x"],
     "--jsbsim 'ah1s_flight_test:x': the variant must be an integer"),
    (["cue", "--jsbsim", "ah1s_flight_test:9"],
     "--variant 9: the AH-1S flight test has variants 1 to 4"),
    (["simulate", "--trajectory", "hover_sequence", "--out", "a-file/r.csv"],
     "--out: no such directory: a-file"),
    (["simulate", "--trajectory", "hover_sequence", "--out", "r.csv", "--plot", "r.csv"],
     "--plot and --out name the same path"),
    (["workspace", "--out", "w.txt"], "--out: give a .csv or .png file"),
    (["build-fmu", "--out", "a-file"], "--out: a-file is a file; give a directory"),
    (["gui", "--screenshot", "g.jpg"], "--screenshot: give a .png file"),
    # every option named as it is written
    (["design", "--out", "run", "--workers", "0"], "--workers must be at least 1"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--workers", "0"],
     "--workers must be at least 1"),
    (["omct", "--workers", "0"], "--workers must be at least 1"),
    (["omct", "--tests", "0", "3"], "--tests: numbers 1 to 10, got [0, 3]"),
    (["omct", "--frequencies", "12"], "--frequencies: indices 0 to 11, got [12]"),
    # a repeated index or test ran once, without a word
    (["omct", "--frequencies", "8", "8"], "--frequencies: 8 given more than once"),
    (["omct", "--frequencies", "3", "8", "3", "8", "5"],
     "--frequencies: 3, 8 given more than once"),
    (["omct", "--tests", "2", "4", "2"], "--tests: 2 given more than once"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--trials", "0"],
     "--trials must be at least 2"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--trials", "1"],
     "--trials must be at least 2, got 1"),  # it said 'trials must be an integer >= 2'
    (["tune", "--motion", "flight.csv", "--out", "run", "--trials", "1", "--algorithm", "mpc"],
     "--trials must be at least 2, got 1"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--batch", "0"],
     "--batch must be at least 1"),
    (["tune", "--jsbsim", "ah1s_flight_test", "--out", "run", "--start", "-1"],
     "--start must be finite and at least 0"),
    (["tune", "--jsbsim", "ah1s_flight_test", "--out", "run", "--duration", "0"],
     "--duration must be finite and positive"),
    (["cue", "--jsbsim", "ah1s_flight_test", "--step", "0"], "--step must be finite and "
     "positive"),
    (["design", "--out", "run", "--scheduler", "tcp://127.0.0.1:1", "--dashboard"],
     "--dashboard: only for a local cluster"),
    (["gui", "--aircraft", "jsbsim:ah1s_flight_test", "--duration", "0", "--screenshot",
      "g.png"], "--duration must be positive"),
    # a flight from a file is flown as it is: what would change a JSBSim flight is refused
    # (--duration and --step were ignored, where --variant was refused)
    # the option a name or file was not found for is named ('nosuch' is neither ...)
    (["simulate", "--trajectory", "nosuch"], "--trajectory: 'nosuch' is neither a built-in "
     "manoeuvre (hover_turbulence, "),
    (["simulate", "--trajectory", "absent.csv"],
     "--trajectory: no such trajectory file: absent.csv"),
    # aircraft motion given as a trajectory: the columns expected, and where it belongs
    (["simulate", "--trajectory", "flight.csv"], "--trajectory: flight.csv: header (line 1): "
     "expected the columns t, x, y, z, roll, pitch, yaw (optionally vx ... vyaw, ax ... ayaw), "
     "got t, f_x, f_y, f_z, p, q, r: this looks like aircraft motion: use hexamodel cue "
     "--motion flight.csv"),
    (["design", "--out", "run", "--manoeuvres", "pedal_turn,nosuch"],
     "--manoeuvres: 'nosuch' is neither a built-in manoeuvre"),
    (["design", "--out", "run", "--manoeuvres", "absent.csv"],
     "--manoeuvres: no such trajectory file: absent.csv"),
    (["design", "--out", "run", "--objectives", "peak_force,mass"],
     "--objectives: unknown objective 'mass'; known: peak_force, rms_torque"),
    (["design", "--out", "run", "--objectives", "rms_torque,peak_force"],
     "--objectives: objective 'rms_torque' needs a [drive] table in the platform"),
    (["demo", "--fmu", "nothere.fmu"], "--fmu: no such file: nothere.fmu"),  # 'no such FMU'
    (["demo", "--fmu", "a-file"], "--fmu: not an FMU (not a zip archive): a-file"),
    (["cue", "--motion", "flight.csv", "--duration", "3"], "--duration: only with --jsbsim"),
    (["cue", "--motion", "flight.csv", "--step", "0.02"], "--step: only with --jsbsim"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--start", "10"],
     "--start: only with JSBSim flights (--jsbsim, --held-out); a --motion file is scored "
     "whole"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--run-in", "5"],
     "--run-in: only with JSBSim flights"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--duration", "5"],
     "--duration: only with JSBSim flights"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--step", "0.02"],
     "--step: only with JSBSim flights"),
    (["gui", "--duration", "30", "--screenshot", "g.png"],
     "--duration: only with --aircraft jsbsim:SCRIPT"),
    (["gui", "--aircraft", "flight.csv", "--duration", "30", "--screenshot", "g.png"],
     "--duration: only with --aircraft jsbsim:SCRIPT"),
    # a scheduler's address is checked before the search (Dask refused it at the first
    # evaluation: tune had begun its run folder, design had printed its header)
    (["design", "--out", "run", "--scheduler", "notanaddress"],
     "--scheduler: expected an address tcp://HOST:PORT, got 'notanaddress'"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--scheduler", "tcp://host:99999"],
     "--scheduler: expected an address tcp://HOST:PORT, got 'tcp://host:99999'"),
    (["omct", "--scheduler", "tcp://host"], "--scheduler: expected an address"),
    # a CSV writer's file is a .csv (a .txt got CSV without a word)
    (["simulate", "--trajectory", "pedal_turn", "--out", "r.txt"],
     "--out: give a .csv file, got r.txt"),
    (["cue", "--motion", "flight.csv", "--out", "cue.txt"],
     "--out: give a .csv file, got cue.txt"),
    (["omct", "--derive-amplitudes", "amplitudes.txt"],
     "--derive-amplitudes: give a .csv file, got amplitudes.txt"),
    # omct --png: the Bode plots alone, a .png in a folder that exists
    (["omct", "--png", "omct.jpg"], "--png: give a .png file, got omct.jpg"),
    (["omct", "--png", "omct"], "--png: give a .png file, got omct"),
    (["omct", "--png", "missing/omct.png"], "--png: no such directory: missing"),
    (["omct", "--derive-amplitudes", "amplitudes.csv", "--png", "omct.png"],
     "--derive-amplitudes: not with --png"),
]


@pytest.mark.parametrize("args, message", REFUSED, ids=[" ".join(a) for a, _ in REFUSED])
def test_refused_before_any_work_in_one_line(args, message, tmp_path, monkeypatch, capfd):
    (tmp_path / "a-file").write_text("x")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "comparison.json").write_text("{}")
    flight_csv(tmp_path)
    before = listing(tmp_path)
    run = main_in_process(args, tmp_path, monkeypatch, capfd)
    line = error_line(run)
    assert line.startswith(f"hexamodel {args[0]}: error: {message}"), line
    assert run.stdout == ""  # no header, no table: nothing began
    assert listing(tmp_path) == before


def test_a_failure_halfway_leaves_neither_output(tmp_path, monkeypatch, capfd):
    """The plot fails after the results CSV was written (a full disk, say: its writer
    raises OSError): the command says so in one line, and neither output is left, nor a
    temporary file."""
    pytest.importorskip("matplotlib")
    import hexamodel.plotting.cueing as cueing_plots

    def full_disk(path, *args, **kwargs):
        Path(path).write_bytes(b"half a picture")  # it began to write, then failed
        raise OSError(28, "No space left on device", str(path))

    flight_csv(tmp_path)
    before = listing(tmp_path)
    monkeypatch.setattr(cueing_plots, "plot_cueing", full_disk)
    run = main_in_process(["cue", "--motion", "flight.csv", "--out", "r.csv", "--plot",
                           "p.png"], tmp_path, monkeypatch, capfd)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.splitlines()[-1].startswith("hexamodel cue: error:")
    assert "No space left on device" in run.stderr
    assert "results: " not in run.stdout
    assert listing(tmp_path) == before


def test_omct_overwrite_replaces_the_report_at_the_end(tmp_path, monkeypatch, capfd):
    (tmp_path / "report").mkdir()
    (tmp_path / "report" / "old.txt").write_text("old")
    run = main_in_process(["omct", "--chain", "commanded", "--frequencies", "6", "--workers",
                           "1", "--out", "report", "--overwrite"], tmp_path, monkeypatch, capfd)
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in (tmp_path / "report").iterdir()) == [
        "omct.csv", "omct.html", "omct.json", "omct.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


def test_omct_png_writes_the_bode_plots_replacing_an_existing_file(tmp_path, monkeypatch,
                                                                   capfd):
    """``omct --png FILE``: the figure ``--out`` puts in omct.png, alone; an existing file is
    replaced at the end, as ``cue --plot``'s is."""
    pytest.importorskip("matplotlib")
    (tmp_path / "omct.png").write_text("old")
    run = main_in_process(["omct", "--chain", "commanded", "--frequencies", "6", "--workers",
                           "1", "--png", "omct.png"], tmp_path, monkeypatch, capfd)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[-1] == "png: omct.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["omct.png"]
    data = (tmp_path / "omct.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert width >= 800 and height >= 1000  # ten tests' gain and phase panels, legible
    assert len(data) > 20_000  # drawn panels, not an empty canvas


def test_version(monkeypatch, capfd):
    run = main_in_process(["--version"], None, monkeypatch, capfd)
    assert run.returncode == 0 and run.stdout.strip() == f"hexamodel {__version__}"


def _status(link: str) -> int:
    """The HTTP status of a GET of ``link`` (loopback, no proxy)."""
    direct = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    try:
        with direct.open(link, timeout=30) as reply:
            return reply.status
    except urllib.error.HTTPError as error:
        return error.code


def test_local_clusters_start_no_dashboard_and_do_not_warn_side_by_side():
    pytest.importorskip("distributed")
    from hexamodel.analysis.cluster import open_client

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with open_client(workers=1) as first, open_client(workers=1) as second:
            for client in (first, second):
                http = client.scheduler_info()["services"]["dashboard"]  # the plain server
                assert http != 8787
                base = f"http://127.0.0.1:{http}"
                assert _status(base + "/health") == 200 and _status(base + "/status") == 404
    assert not [w for w in caught if "already in use" in str(w.message)], [
        str(w.message) for w in caught]


def test_the_dashboard_serves_when_asked():
    pytest.importorskip("bokeh")
    from hexamodel.analysis.cluster import open_client

    with open_client(workers=1, dashboard="127.0.0.1:0") as client:
        link = client.dashboard_link
        assert link.startswith("http://127.0.0.1:") and link.endswith("/status")
        assert _status(link) == 200


@pytest.mark.xdist_group("dask-commands")
def test_design_header_plurals_and_the_dashboard_when_asked(tmp_path):
    pytest.importorskip("bokeh")
    run = hexamodel("design", "--manoeuvres", "pedal_turn", "--sample-rate", "10",
                    "--population", "4", "--generations", "1", "--workers", "1", "--no-plot",
                    "--dashboard", "127.0.0.1:0", "--out", "run", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    header = run.stdout.splitlines()[0]
    assert "1 manoeuvre, 4 designs x 1 generation on a local cluster of 1 worker" in header
    link = next(line for line in run.stdout.splitlines() if line.startswith("dashboard: "))
    assert link.startswith("dashboard: http://127.0.0.1:")
    assert not (tmp_path / "run.partial").exists() and (tmp_path / "run" / CHECKPOINT).is_file()


@pytest.mark.xdist_group("dask-commands")
def test_tune_header_plurals_and_no_dashboard(tmp_path):
    flight_csv(tmp_path)
    run = hexamodel("tune", "--motion", "flight.csv", "--trials", "2", "--batch", "2",
                    "--workers", "1", "--no-plot", "--out", "run", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "1 flight (flight), 2 trials in batches of 2 on a local cluster of 1 worker" in (
        run.stdout.splitlines()[0])
    assert "dashboard" not in run.stdout + run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight.csv", "run"]


def test_cue_shows_the_flight_and_the_legs_progress(tmp_path, monkeypatch, capfd):
    pytest.importorskip("jsbsim")
    run = main_in_process(["cue", "--jsbsim", "ah1s_flight_test", "--duration", "2"], tmp_path,
                          monkeypatch, capfd)
    assert run.returncode == 0, run.stderr
    bars = run.stderr.splitlines()  # not a terminal: each bar once, finished
    assert any(line.startswith("fly ah1s_flight_test 2 s [") and "100%" in line for line in bars)
    assert any(line.startswith("legs 201 samples [") and "100%" in line for line in bars)


#: ``python -m hexamodel ARGS`` (as ``-c`` with ARGS after it) started as from a terminal:
#: SIGINT unblocked and raising KeyboardInterrupt. A child inherits its parent's signal mask
#: and ignored signals, and in the whole suite's worker processes the design never saw the
#: signal (it ran to its end, exit 0), though the same test alone always did.
AS_FROM_A_TERMINAL = ("import runpy, signal; "
                      "signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT}); "
                      "signal.signal(signal.SIGINT, signal.default_int_handler); "
                      "runpy.run_module('hexamodel', run_name='__main__', alter_sys=True)")


@pytest.mark.xdist_group("dask-commands")
def test_an_interrupted_design_is_kept_and_resumed(tmp_path, dask_client, monkeypatch, capfd):
    """Ctrl-C (SIGINT) during a design run on a real cluster: exit 130, no DIR, the
    checkpoint kept in DIR.partial; a new run is refused; --resume finishes it into DIR.
    (200 generations of 4 designs, some 10 s, so that it cannot end before the signal
    arrives on a loaded machine; it is resumed to one generation more than it kept, in this
    process on the session's cluster.)"""
    import json
    import signal
    import sys
    import time

    from cli_support import hiding_env
    from dask_support import scheduler_address

    args = [sys.executable, "-m", "hexamodel", "design", "--manoeuvres", "pedal_turn",
            "--sample-rate", "10", "--objectives", "peak_force,condition", "--population", "4",
            "--generations", "200", "--workers", "1", "--no-plot", "--out", "run"]
    env = hiding_env(tmp_path)
    run = subprocess.Popen([sys.executable, "-c", AS_FROM_A_TERMINAL, *args[3:]], cwd=tmp_path,
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    checkpoint = tmp_path / "run.partial" / CHECKPOINT
    deadline = time.monotonic() + 300
    while not checkpoint.exists() and run.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    run.send_signal(signal.SIGINT)
    _, err = run.communicate(timeout=300)
    assert run.returncode == 130, err
    assert "Traceback" not in err
    # the command's own lines, named as its error lines are ('hexamodel: the run so far ...')
    assert err.strip().splitlines()[-2:] == [
        "hexamodel design: the run so far is kept in run.partial: give --resume to continue it",
        "hexamodel design: interrupted"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.partial"]
    refused = main_in_process(args[3:], tmp_path, monkeypatch, capfd)
    assert refused.returncode == 2 and "an interrupted run is in run.partial" in refused.stderr
    kept = len(json.loads(checkpoint.read_text())["generation_sizes"])
    assert 1 <= kept < 200
    here = [*args[3:], "--resume"]
    here[here.index("--generations") + 1] = str(kept + 1)
    here[here.index("--workers"):here.index("--workers") + 2] = [
        "--scheduler", scheduler_address(dask_client)]
    resumed = main_in_process(here, tmp_path, monkeypatch, capfd)
    assert resumed.returncode == 0, resumed.stderr
    assert f"over {kept + 1} generations" in resumed.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_scheduler_that_does_not_answer_is_named(tmp_path, monkeypatch, capfd):
    """A well-formed --scheduler address where nothing listens: after the wait, one line
    naming the option and the address (distributed's own words were 'Timed out trying to
    connect to ... after 30 s'), exit 2, nothing written."""
    import socket

    from hexamodel.analysis import cluster

    pytest.importorskip("distributed")
    with socket.socket() as probe:  # a port that was free a moment ago: nothing listens
        probe.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{probe.getsockname()[1]}"
    monkeypatch.setattr(cluster, "SCHEDULER_TIMEOUT", 1.0)
    run = main_in_process(["omct", "--chain", "commanded", "--frequencies", "11", "--tests",
                           "1", "--scheduler", address, "--out", "report"], tmp_path,
                          monkeypatch, capfd)
    assert run.returncode == 2
    assert error_line(run) == (f"hexamodel omct: error: --scheduler: no Dask scheduler "
                               f"answered at {address} within 1 s (is it running, and "
                               f"reachable from here?)")
    assert not any(tmp_path.iterdir())
