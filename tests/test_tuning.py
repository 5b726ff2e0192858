"""Cueing tuning (hexamodel.analysis.tuning, hexamodel tune): a real, short run on a local
Dask cluster beats the default on its flights within the limits, holds on a flight it did not
see, and resumes to the run it would have been; a window is judged from the flight's state,
not from rest; the limit-activity constraint is the worst flight's; the MPC is tuned the same
way (its fallbacks count as limit activity)."""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from hexamodel.errors import CheckpointMismatch

pytest.importorskip("optuna")
pytest.importorskip("distributed")
pytest.importorskip("jsbsim")

from hexamodel import Platform, WashoutParameters  # noqa: E402
from hexamodel.analysis import cluster, tuning  # noqa: E402
from hexamodel.analysis.simulation import simulate  # noqa: E402
from hexamodel.analysis.tuning.parameters import (  # noqa: E402
    mpc_parameters,
    mpc_toml,
    mpc_tunable,
    mpc_values,
)
from hexamodel.analysis.tuning.problem import CONSTRAINTS, LIMITS  # noqa: E402
from hexamodel.analysis.tuning.variables import TuningVariable  # noqa: E402
from hexamodel.cueing.aircraft import AircraftMotion  # noqa: E402
from hexamodel.cueing.perception import Perceived, perceive, score_cues  # noqa: E402
from hexamodel.cueing.pipeline import MotionCueing, cue  # noqa: E402
from hexamodel.io.aircraft_files import read_aircraft_motion  # noqa: E402
from hexamodel.trajectories.trajectory import Trajectory  # noqa: E402

#: The AH-1S flight test's variants part at 120 s (fly-off); 110-140 s holds the end of the
#: hover and the first 20 s of each variant's own flight (cued from 80 s: the run-in).
WINDOW = {"start": 110.0, "duration": 30.0, "step": 0.01}
TRAINING = ("ah1s_flight_test:1", "ah1s_flight_test:2")
HELD_OUT = ("ah1s_flight_test:3",)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("flights")


@pytest.fixture(scope="module")
def flights(cache):
    return tuning.load_flights(TRAINING, **WINDOW, cache=cache)


@pytest.fixture(scope="module")
def held(cache):
    return tuning.load_flights(HELD_OUT, **WINDOW, cache=cache)


@pytest.fixture
def client(dask_client):
    """The session's cluster of two worker processes (tests/dask_support.py)."""
    return dask_client


def problem_for(flights):
    start = WashoutParameters()
    return tuning.TuningProblem(Platform.default(), start, tuning.default_variables(start),
                                flights)


@pytest.fixture(scope="module")
def start_evaluation(flights):
    return problem_for(flights).start_evaluation


def test_objective_is_the_sum_of_the_perception_totals(flights, start_evaluation):
    evaluation = start_evaluation
    platform = Platform.default()
    totals = []
    for flight in flights:
        m, k = flight.motion, flight.first        # cued from the run-in, scored from k on
        assert m.time[0] == pytest.approx(80.0) and m.time[k] == pytest.approx(110.0)
        result = cue(platform, m, WashoutParameters())
        score = score_cues(window(perceive(m.specific_force, m.angular_rate, m.step,
                                           platform.gravity), k),
                           window(perceive(result.cue_specific_force, result.cue_angular_rate,
                                           m.step, platform.gravity), k), m.step)
        totals.append(score.total)
    assert [s.total for s in evaluation.flights] == pytest.approx(totals, rel=1e-12)
    assert evaluation.objective == pytest.approx(sum(totals), rel=1e-12)
    assert evaluation.feasible


def window(perceived, k):
    return Perceived(perceived.specific_force[k:], perceived.angular_rate[k:])


def test_cached_flights_are_the_flights(flights, cache):
    again = tuning.load_flights(TRAINING, **WINDOW, cache=cache)   # read back, not flown
    for a, b in zip(flights, again, strict=True):
        np.testing.assert_array_equal(a.motion.specific_force, b.motion.specific_force)
    # The whole flights are kept, from 0 s, and every window is cut from them.
    assert sorted(p.name for p in cache.iterdir())[:2] == [
        "ah1s_flight_test-v1-0-140s-0.01-r2.csv", "ah1s_flight_test-v2-0-140s-0.01-r2.csv"]
    # The variants really differ in this window (they share their first 120 s).
    assert not np.allclose(flights[0].motion.specific_force, flights[1].motion.specific_force)


def test_the_progress_best_at_the_end_is_the_runs_best(flights):
    # One batch of four: the start and three random sets, told together at the end. The
    # progress's last best is the result's, not the start's (it lagged a batch behind).
    problem = problem_for(flights)
    calls = []
    result = tuning.optimise(problem, cluster.SerialEvaluator(problem),
                             tuning.SearchOptions(trials=4, batch=4, seed=1),
                             progress=lambda done, total, best: calls.append((done, total,
                                                                              best)))
    assert result.best.objective < result.start.objective   # a set beat the start
    assert calls[-1] == (4, 4, result.best.objective)
    assert [c[2] for c in calls[:4]] == [result.start.objective] * 4  # before the tell


def test_a_short_run_beats_the_default_by_25_percent_within_the_limits(flights, held, client,
                                                                        tmp_path):
    problem = problem_for(flights)
    calls = []
    result = tuning.optimise(problem, cluster.DaskEvaluator(client, problem),
                             tuning.SearchOptions(trials=24, seed=1), storage=tmp_path,
                             progress=lambda done, total, best: calls.append((done, total,
                                                                              best)))
    assert calls[-1][:2] == (24, 24)
    # The best known is the start's from the first set on (not nan until a batch is told).
    assert calls[0][2] == result.start.objective
    assert [c[2] for c in calls] == sorted((c[2] for c in calls), reverse=True)
    assert len(result.history) == 24
    np.testing.assert_array_equal(result.history[0].x, problem.start_x)  # the start first
    # At least 25 % better on the training flights (measured: 33.3 %; seeds 2 and 3: 30.4 %
    # and 31.6 %) ...
    assert result.best.feasible
    assert result.improvement >= 0.25
    # ... with no more safety-layer activity on any flight, every leg inside its limits.
    for s0, s1 in zip(result.start.flights, result.best.flights, strict=True):
        assert s1.limited <= s0.limited
        assert max(s1.usage.values()) < 1.0
    # On a flight it did not see (the autorotation) it is no worse (measured: 0.475 -> 0.367).
    other = tuning.held_out(result, held)
    assert other.tuned.objective <= other.start.objective
    assert other.tuned.flights[0].limited <= other.start.flights[0].limited
    assert max(other.tuned.flights[0].usage.values()) < 1.0

    paths = result.save(tmp_path, other)
    tuned = WashoutParameters.from_file(paths["tuned"])
    assert tuned == result.tuned
    assert Platform.from_file(paths["tuned"]) == Platform.default()
    data = json.loads(paths["json"].read_text())
    assert data["default"]["total"] == pytest.approx(result.start.objective)
    assert data["tuned"]["total"] == pytest.approx(result.best.objective)
    assert set(data["tuned"]["flights"]) == set(TRAINING)
    assert set(data["held_out"]["tuned"]["flights"]) == set(HELD_OUT)
    assert paths["csv"].read_text().startswith("set,flight,quantity,default,tuned,change\n")
    assert paths["plot"].stat().st_size > 10_000


class Stop(Exception):
    pass


def test_a_resumed_run_ends_where_the_uninterrupted_one_does(flights, client, tmp_path):
    short = [tuning.Flight(f.name, cut(f.window, 110.0, 120.0)) for f in flights]
    problem = problem_for(short)
    options = tuning.SearchOptions(trials=10, seed=7, batch=4, startup=4)
    whole = tuning.optimise(problem, cluster.DaskEvaluator(client, problem), options,
                            storage=tmp_path / "whole")

    def interrupt(done, total, best):
        if done == 6:   # in the second batch, two of its sets told... or not yet
            raise Stop

    with pytest.raises(Stop):
        tuning.optimise(problem, cluster.DaskEvaluator(client, problem), options,
                        storage=tmp_path / "cut", progress=interrupt)
    resumed = tuning.optimise(problem, cluster.DaskEvaluator(client, problem), options,
                              storage=tmp_path / "cut", resume=True)
    assert len(resumed.history) == len(whole.history) == 10
    for a, b in zip(whole.history, resumed.history, strict=True):
        np.testing.assert_array_equal(a.x, b.x)
        assert a.objective == b.objective
    np.testing.assert_array_equal(whole.best.x, resumed.best.x)

    # another seed or batch of the same problem: named, with both values
    for other, differs, saved, given in ((dict(seed=8), "seed", 7, 8),
                                         (dict(batch=2), "batch", 4, 2)):
        with pytest.raises(CheckpointMismatch, match=f"with {differs}") as refused:
            tuning.optimise(problem, cluster.SerialEvaluator(problem),
                            tuning.SearchOptions(**dict(dict(trials=10, seed=7, batch=4,
                                                             startup=4), **other)),
                            storage=tmp_path / "cut", resume=True)
        assert refused.value.path.parent == tmp_path / "cut"
        assert (refused.value.differs, refused.value.saved, refused.value.given) == (
            differs, (saved,), (given,))
    # A finished study resumed: nothing evaluated, and the progress says it is all done.
    calls = []
    again = tuning.optimise(problem, cluster.SerialEvaluator(problem), options,
                            storage=tmp_path / "whole", resume=True,
                            progress=lambda *call: calls.append(call))
    assert calls == [(0, 0, whole.best.objective)]
    assert len(again.history) == 10
    # The same check alone, before any evaluation: the study of these options, or refused.
    assert tuning.check_resume(problem, options, tmp_path / "cut").user_attrs["fingerprint"]
    with pytest.raises(CheckpointMismatch, match=r"with batch \(4,\), not \(3,\)$"):
        tuning.check_resume(problem, dataclasses.replace(options, batch=3), tmp_path / "cut")
    # several: every one named, with both values (it named the seed alone)
    with pytest.raises(CheckpointMismatch, match=r"with seed \(7,\), not \(9,\), batch "
                       r"\(4,\), not \(3,\), and startup \(4,\), not \(2,\)$") as refused:
        tuning.check_resume(problem, dataclasses.replace(options, seed=9, batch=3, startup=2),
                            tmp_path / "cut")
    assert refused.value.differences == {"seed": ((7,), (9,)), "batch": ((4,), (3,)),
                                         "startup": ((4,), (2,))}
    assert refused.value.differs == "seed, batch and startup"
    assert refused.value.saved is refused.value.given is None
    with pytest.raises(CheckpointMismatch, match="another problem") as refused:  # one flight
        tuning.check_resume(problem_for(short[:1]), options, tmp_path / "cut")
    assert refused.value.saved is None
    with pytest.raises(ValueError, match="no study"):
        tuning.check_resume(problem, options, tmp_path / "none")


def test_the_command_line(flights, client, tmp_path, capsys):
    from dask_support import scheduler_address

    from hexamodel.cli import main
    from hexamodel.io.aircraft_files import write_aircraft_motion

    csv = tmp_path / "hover.csv"                # 10 s of the first window, scored whole
    write_aircraft_motion(csv, cut(flights[0].window, 110.0, 120.0))
    out = tmp_path / "run"
    code = main(["tune", "--motion", str(csv), "--trials", "3", "--batch", "3", "--scheduler",
                 scheduler_address(client), "--seed", "2", "--axis-weight", "r=2", "--out",
                 str(out), "--no-plot"])
    assert code == 0
    text = capsys.readouterr().out
    assert "objective" in text and "tuned:" in text
    data = json.loads((out / "comparison.json").read_text())
    assert data["trials"] == 3 and data["axis_weights"]["r"] == 2.0
    assert (out / "study.db").is_file()
    WashoutParameters.from_file(out / "tuned.toml")
    # every path the command names is there: no flights/ line for aircraft-motion files
    # (nothing is flown, no folder is written; it named one that did not exist)
    named = dict(line.split(": ", 1) for line in text.splitlines()
                 if line.split(": ", 1)[-1].startswith(str(out)))
    assert {"tuned", "json", "text", "csv", "study"} <= set(named) and "flights" not in named
    assert all(Path(path).exists() for path in named.values()), named

    # resumed with another seed or batch: refused naming the option and both values; with
    # another problem (another axis weight) in the options' words; the run left as it was
    for changed, last in (
            (["--seed", "3", "--batch", "3", "--axis-weight", "r=2"],
             f"--resume: {out} holds a run with --seed 2, not 3: resume it with --seed 2"),
            (["--seed", "2", "--batch", "2", "--axis-weight", "r=2"],
             f"--resume: {out} holds a run with --batch 3, not 2: resume it with --batch 3"),
            (["--seed", "3", "--batch", "2", "--axis-weight", "r=2"],  # both (it named --seed)
             f"--resume: {out} holds a run with --seed 2, not 3, and --batch 3, not 2: resume "
             "it with --seed 2 --batch 3"),
            (["--seed", "2", "--batch", "3", "--axis-weight", "r=3"],
             f"--resume: {out} holds a run of another problem (--config, --variables, "
             "--algorithm, --budget, the training flights and their window, --weight, "
             "--axis-weight or --max-limited), seed or batch: resume it with the options it "
             "was run with")):
        assert main(["tune", "--motion", str(csv), "--trials", "4", "--scheduler",
                     scheduler_address(client), *changed, "--out", str(out), "--no-plot",
                     "--resume"]) == 2
        refused = capsys.readouterr()
        assert refused.err.strip().splitlines()[-1] == f"hexamodel tune: error: {last}"
        assert refused.out == ""  # before the run's header and the start's evaluation
        assert json.loads((out / "comparison.json").read_text())["trials"] == 3

    assert main(["tune", "--out", str(out)]) == 2
    assert "give at least one training flight" in capsys.readouterr().err


def test_a_refused_resume_is_all_it_says_and_a_finished_one_says_nothing_is_left(client,
                                                                                   tmp_path):
    """Through the command in a subprocess, on 5 s of an AH-1S variant (every variant's
    flight: the command notes it on stderr): --resume with another seed is one line and
    nothing else (the note came first); resumed with the trials it holds, the header and the
    bar say that nothing is left to do, and every file of the run stays as it was, byte for
    byte (comparison.csv had np.float64(...) for some values, written as plain floats by the
    resumed run)."""
    from cli_support import hexamodel
    from dask_support import scheduler_address

    out = tmp_path / "run"
    options = ["tune", "--jsbsim", "ah1s_flight_test:2", "--start", "0", "--duration", "5",
               "--trials", "2", "--batch", "2", "--scheduler", scheduler_address(client),
               "--out", out, "--no-plot"]
    first = hexamodel(*options, cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert "hexamodel tune: note: --jsbsim ah1s_flight_test:2" in first.stderr

    def files():
        return sorted((str(p.relative_to(out)), p.read_bytes()) for p in out.rglob("*")
                      if p.is_file())

    before = files()
    rows = (out / "comparison.csv").read_text().splitlines()[1:]
    assert rows and all(math.isfinite(float(cell)) or cell == "nan"
                        for row in rows for cell in row.split(",")[3:])

    refused = hexamodel(*options, "--resume", "--seed", "5", cwd=tmp_path)
    assert refused.returncode == 2
    assert refused.stderr.splitlines() == [
        f"hexamodel tune: error: --resume: {out} holds a run with --seed 1, not 5: resume it "
        "with --seed 1"]
    assert refused.stdout == ""
    assert files() == before

    again = hexamodel(*options, "--resume", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    header = again.stdout.splitlines()[0]
    assert header.endswith(f"seed 1: nothing left to do, {out} holds 2 trials (--trials 2); "
                           "the results are written again from them"), header
    assert "in batches of" not in header  # no cluster is started
    assert "tune 2 trials [" in again.stderr and "nothing left to do, best " in again.stderr
    assert "2 trials (2 feasible), seed 1" in again.stdout
    assert files() == before


def test_a_study_is_checked_without_its_flights_first(tmp_path):
    """check_resume(samples=False) takes stand-in flights of the same names and weights (what
    the command has before it reads or flies any): a study of another problem or other
    options is refused on them; the flights' samples are checked only with the flights."""
    flight = tuning.Flight("turn", cut(synthetic_flight(), 0.0, 2.0))
    problem = problem_for([flight])
    options = tuning.SearchOptions(trials=2, batch=2, seed=3)
    tuning.optimise(problem, cluster.SerialEvaluator(problem), options, storage=tmp_path,
                    origin={"window": 5})
    still = AircraftMotion(np.array([0.0, 0.01]), np.zeros((2, 3)), np.zeros((2, 3)))
    stand_in = problem_for([tuning.Flight("turn", still)])
    assert tuning.check_resume(stand_in, options, tmp_path, samples=False, origin={"window": 5})
    assert tuning.check_resume(stand_in, options, tmp_path, samples=False)  # none given
    with pytest.raises(CheckpointMismatch, match="another problem"):   # its samples differ
        tuning.check_resume(stand_in, options, tmp_path)
    for other in (problem_for([tuning.Flight("turn", still, weight=2.0)]),
                  problem_for([tuning.Flight("bank", still)]),
                  dataclasses.replace(stand_in, axis_weights={"r": 2.0})):
        with pytest.raises(CheckpointMismatch, match="another problem"):
            tuning.check_resume(other, options, tmp_path, samples=False)
    with pytest.raises(CheckpointMismatch, match="another problem"):
        tuning.check_resume(stand_in, options, tmp_path, samples=False, origin={"window": 6})
    with pytest.raises(CheckpointMismatch) as refused:
        tuning.check_resume(stand_in, dataclasses.replace(options, seed=4), tmp_path,
                            samples=False)
    assert refused.value.differences == {"seed": ((3,), (4,))}


def test_a_resume_of_another_problem_is_refused_before_any_flight_is_read(client, tmp_path):
    """Through the command in a subprocess: --resume with another option is refused in one
    line before any flight is had. Here the run's aircraft-motion file no longer holds a
    flight: it was read first, and its error was all the user was told. With the options
    the run was run with, the file is read and its flight checked against the study's
    (another of the same name is refused); a study written before the problem was kept
    apart from its flights resumes as before, and keeps it from then on."""
    import sqlite3

    import optuna
    from cli_support import hexamodel
    from dask_support import scheduler_address

    from hexamodel.io.aircraft_files import write_aircraft_motion

    csv = tmp_path / "turn.csv"
    write_aircraft_motion(csv, cut(synthetic_flight(), 0.0, 5.0))
    real = csv.read_bytes()
    out = tmp_path / "run"
    options = ["tune", "--motion", csv, "--trials", "2", "--batch", "2", "--scheduler",
               scheduler_address(client), "--out", out, "--no-plot"]
    first = hexamodel(*options, cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    problem = (f"hexamodel tune: error: --resume: {out} holds a run of another problem "
               "(--config, --variables, --algorithm, --budget, the training flights and their "
               "window, --weight, --axis-weight or --max-limited), seed or batch: resume it "
               "with the options it was run with")
    csv.write_text("this file no longer holds a flight\n")
    for changed, line in (
            (["--axis-weight", "r=2"], problem), (["--weight", "turn=2"], problem),
            (["--seed", "5"], f"hexamodel tune: error: --resume: {out} holds a run with "
                              "--seed 1, not 5: resume it with --seed 1")):
        refused = hexamodel(*options, "--resume", *changed, cwd=tmp_path)
        assert refused.returncode == 2
        assert refused.stderr.splitlines() == [line]
        assert refused.stdout == ""
    same = hexamodel(*options, "--resume", cwd=tmp_path)   # the file is read, and refused
    assert same.returncode == 2 and "unknown column" in same.stderr, same.stderr
    other = cut(synthetic_flight(), 0.0, 5.0)
    write_aircraft_motion(csv, AircraftMotion(other.time, other.specific_force,
                                              2.0 * other.angular_rate))
    refused = hexamodel(*options, "--resume", cwd=tmp_path)
    assert refused.returncode == 2
    assert refused.stderr.splitlines() == [problem] and refused.stdout == ""

    csv.write_bytes(real)
    study = out / "study.db"
    with sqlite3.connect(study) as db:   # as the studies written before were
        assert db.execute("DELETE FROM study_user_attributes WHERE key = 'setup'").rowcount == 1
    again = hexamodel(*options, "--resume", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert "nothing left to do" in again.stdout.splitlines()[0]
    kept = optuna.load_study(study_name="tune", storage=f"sqlite:///{study}").user_attrs
    assert {"fingerprint", "setup"} <= set(kept)


def test_free_parameters_are_validated(tmp_path):
    with pytest.raises(ValueError, match="washout.pilot_z.*not a washout parameter"):
        TuningVariable("washout.pilot_z", 0.0, 1.0)
    with pytest.raises(ValueError, match=r"\['washout.gain_x'\]: max \(0.1\) must be greater"):
        TuningVariable("gain_x", 0.5, 0.1)
    with pytest.raises(ValueError, match="tilt_damping.*min.*at least 1"):
        TuningVariable("washout.tilt_damping", 0.5, 2.0)
    path = tmp_path / "bounds.toml"
    path.write_text('["washout.gain_x"]\nmin = 0.2\nmax = 0.9\n\n["washout.break_y"]\n'
                    'min = 1.0\nmax = 4.0\n')
    variables = tuning.read_variables(path)
    assert [(v.name, v.low, v.high, v.log) for v in variables] == [
        ("washout.gain_x", 0.2, 0.9, False), ("washout.break_y", 1.0, 4.0, True)]
    path.write_text('["washout.gain_x"]\nmin = 0.2\n')
    with pytest.raises(ValueError, match=r"bounds.toml: \[\"washout.gain_x\"\]: missing max"):
        tuning.read_variables(path)
    with pytest.raises(ValueError, match="axis weights: unknown axis f_w"):
        tuning.TuningProblem(Platform.default(), WashoutParameters(), variables,
                             [tuning.Flight("a", AircraftMotion(np.arange(3.0) * 0.01,
                                                                np.zeros((3, 3)),
                                                                np.zeros((3, 3))))],
                             axis_weights={"f_w": 1.0})


# -- windows: judged from the flight's state ------------------------------------------------

G = 9.80665


def usage_series(platform, motion, parameters=None, begin=-math.inf):
    """Each leg limit's usage per sample of ``motion`` from ``begin`` on, cued from rest at
    its first sample, computed here from the cueing and the legs (not by the tuning)."""
    result = cue(platform, motion, parameters)
    k = int(np.searchsorted(motion.time, begin - 1e-9))
    legs = simulate(platform, Trajectory.from_relative(motion.time[k:], result.pose[k:],
                                                       result.velocity[k:],
                                                       result.acceleration[k:],
                                                       platform.neutral_pose, "flight"))
    a = platform.actuator
    middle = 0.5 * (a.min_length + a.max_length)
    return {"stroke": np.max(np.abs(legs.lengths - middle), axis=1) / (0.5 * a.stroke),
            "speed": np.max(np.abs(legs.velocities), axis=1) / a.max_velocity,
            "force": np.max(np.abs(legs.forces), axis=1) / a.max_force}


def cut(motion, begin, end=math.inf):
    keep = (motion.time >= begin - 1e-9) & (motion.time <= end + 1e-9)
    return AircraftMotion(motion.time[keep], motion.specific_force[keep],
                          motion.angular_rate[keep])


def synthetic_flight():
    """60 s at 100 Hz from rest: a sustained sway force ramped in over 1-3 s (a turn held),
    and one sharp surge pulse at 50-50.3 s, the flight's peak leg speed."""
    t = np.arange(6001) * 0.01
    force = np.zeros((t.size, 3))
    force[:, 2] = -G
    force[:, 1] = 1.5 * np.clip((t - 1.0) / 2.0, 0.0, 1.0)
    force[(t >= 50.0) & (t < 50.3), 0] = 4.0
    rate = np.zeros((t.size, 3))
    rate[:, 2] = 0.02 * np.sin(0.5 * t)
    return AircraftMotion(t, force, rate)


def test_a_windows_peak_usage_is_the_flights():
    platform = Platform.default()
    flight = synthetic_flight()                 # at rest at 0 s: cued from there, the truth
    truth = usage_series(platform, flight)
    peak = int(np.argmax(truth["speed"]))
    assert 50.0 <= flight.time[peak] <= 50.6    # the pulse is the flight's peak leg speed
    start_x = problem_for([tuning.Flight("x", flight)]).start_x

    def reported(begin, end, run_in):
        motion = cut(flight, begin - run_in, end)
        problem = problem_for([tuning.Flight("w", motion, start=begin if run_in else None)])
        return problem.evaluate(start_x).flights[0].usage

    for end, holds_peak in ((55.0, True), (48.0, False)):
        inside = (flight.time >= 40.0 - 1e-9) & (flight.time <= end + 1e-9)
        got = reported(40.0, end, run_in=tuning.RUN_IN)     # cued from 10 s
        for name in LIMITS:           # what the flight does in the window, no more
            assert got[name] == pytest.approx(float(np.max(truth[name][inside])), rel=1e-4)
        assert (got["speed"] == pytest.approx(float(truth["speed"][peak]), rel=1e-4)) \
            is holds_peak
    # Cued from rest at the window's start instead, the window without the pulse reports
    # its own start-up transient as if it were the flight's (the bug this run-in removes).
    quiet = (flight.time >= 40.0 - 1e-9) & (flight.time <= 48.0 + 1e-9)
    from_rest = reported(40.0, 48.0, run_in=0.0)
    assert from_rest["speed"] > 3.0 * float(np.max(truth["speed"][quiet]))


def test_the_flight_test_windows_are_judged_from_the_flights_state(flights, cache,
                                                                    start_evaluation):
    """The issue's case: cut at 110 s and cued from rest, both variants reported the same
    speed and force usage (their start-up transient at 110.5 s); from the run-in each reports
    its own flight's, as cued from the ground at 0 s."""
    platform = Platform.default()
    scores = start_evaluation.flights
    for flight, score in zip(flights, scores, strict=True):
        whole = read_aircraft_motion(sorted(cache.glob(f"*-v{flight.name[-1]}-0-140s-*.csv"))[0])
        assert whole.time[0] == 0.0
        truth = usage_series(platform, whole, begin=110.0)
        for name in LIMITS:
            assert score.usage[name] == pytest.approx(float(np.max(truth[name])), rel=1e-5)
    assert scores[1].usage["speed"] > 3.0 * scores[0].usage["speed"]


def test_a_flights_window_is_validated():
    motion = synthetic_flight()
    with pytest.raises(ValueError, match="start 60 s leaves fewer than 2 samples"):
        tuning.Flight("x", motion, start=60.0)
    with pytest.raises(ValueError, match="start must be a finite time"):
        tuning.Flight("x", motion, start=math.nan)
    assert tuning.Flight("x", motion, start=10.0).first == 1000
    assert tuning.Flight("x", motion).first == 0


# -- the limit-activity constraint ----------------------------------------------------------


def pulses(amplitude):
    """10 s at 100 Hz: surge pulses of ``amplitude`` [m/s²] (beyond what the platform can
    follow when large: the safety layer acts), cued from a 2 s run-in at rest."""
    t = np.arange(1001) * 0.01
    force = np.zeros((t.size, 3))
    force[:, 2] = -G
    force[:, 0] = amplitude * np.sign(np.sin(2 * np.pi * 0.4 * t)) * (t > 2.0)
    return AircraftMotion(t, force, np.zeros((t.size, 3)))


def limited_fraction(motion, parameters, start=2.0):
    """Where the safety layer acts in the window, from the cueing itself."""
    result = MotionCueing(Platform.default(), parameters, dt=motion.step).run(
        motion.specific_force, motion.angular_rate)
    return float(np.mean(result.limited[motion.time >= start - 1e-9]))


def test_the_limit_activity_constraint_is_the_worst_flights():
    quiet = tuning.Flight("quiet", pulses(0.5), start=2.0)
    hard = tuning.Flight("hard", pulses(15.0), start=2.0)
    start = WashoutParameters()
    fraction = limited_fraction(hard.motion, start)
    assert limited_fraction(quiet.motion, start) == 0.0 and 0.05 < fraction < 0.95
    variables = [TuningVariable("washout.gain_x", 0.1, 1.0)]
    for order in ((quiet, hard), (hard, quiet)):
        # An allowed fraction: the worst flight's excess (not the mean, nor the first's).
        problem = tuning.TuningProblem(Platform.default(), start, variables, order,
                                       max_limited=0.01)
        evaluation = problem.evaluate(problem.start_x)
        assert evaluation.constraints[0] == pytest.approx(fraction - 0.01, rel=1e-12)
        assert not evaluation.feasible
        # By default each flight may have what the start has on it: a set that adds limit
        # activity on one flight breaks the constraint by that flight's increase.
        problem = tuning.TuningProblem(Platform.default(), start, variables, order)
        more = problem.evaluate(np.array([1.0]))
        increase = limited_fraction(hard.motion, problem.washout(np.array([1.0]))) - fraction
        assert increase > 0.01
        assert more.constraints[0] == pytest.approx(increase, rel=1e-12)
        assert not more.feasible
        # Less activity on the hard flight: the worst is then the quiet one, at its own 0.
        less = problem.evaluate(np.array([0.1]))
        assert limited_fraction(hard.motion, problem.washout(np.array([0.1]))) < fraction
        assert less.constraints[0] == 0.0 and less.feasible


# -- the MPC --------------------------------------------------------------------------------


def test_the_mpc_variables_are_named_after_its_parameters(tmp_path):
    from hexamodel.cueing.mpc import MpcParameters

    tunable = mpc_tunable()
    assert set(tuning.MPC_BOUNDS) <= set(tunable) | set(tuning.TUNABLE)
    variables = tuning.default_variables(algorithm="mpc")
    names = [v.name for v in variables]
    for name in tuning.MPC_BOUNDS:          # each named whole, or by its three components
        assert name in names or [n for n in names if n.startswith(f"{name}[")] == [
            f"{name}[{k}]" for k in range(3)]
    # A per-axis field whose start has unequal components is tuned by component.
    uneven = tuning.default_variables(algorithm="mpc",
                                      mpc=MpcParameters(weight_position=(0.6, 0.6, 2.0)))
    low, high = tuning.MPC_BOUNDS["mpc.weight_position"]
    rates = [(v.name, v.low, v.high) for v in uneven
             if v.name.startswith("mpc.weight_position")]
    assert rates == [(f"mpc.weight_position[{k}]", low, high) for k in range(3)]
    # The MPC's own parameters only: its reference's scales are its own, not the washout's
    # gains; one weight (the surge force's) stays fixed, the others being relative to it.
    assert all(v.name.startswith("mpc.") for v in variables)
    assert {"mpc.scale_force", "mpc.scale_rate", "mpc.prediction_time_force[2]",
            "mpc.prediction_time_rate"} <= set(names)   # per axis: the defaults differ
    assert "mpc.weight_force" not in names and "mpc.weight_force[0]" not in names
    by_name = {v.name: v for v in variables}
    assert by_name["mpc.prediction_time_force[2]"].log and not by_name["mpc.scale_force"].log
    start = MpcParameters(budget=None)
    x = {v.name: v.high for v in variables if v.name.startswith("mpc.")}
    changed = mpc_parameters(x, start)
    values = mpc_values(changed, list(x))
    assert values == x
    assert changed.weight_attitude[:2] == start.weight_attitude[:2]   # one component only
    path = tmp_path / "bounds.toml"
    path.write_text('["mpc.weight_rate"]\nmin = 1.0\nmax = 50.0\n\n'
                    '["mpc.weight_attitude[2]"]\nmin = 0.5\nmax = 5.0\n')
    read = tuning.read_variables(path)
    assert [(v.name, v.log, v.algorithm) for v in read] == [
        ("mpc.weight_rate", True, "mpc"), ("mpc.weight_attitude[2]", True, "mpc")]
    with pytest.raises(ValueError, match="mpc.solver.*not an MPC parameter that can be tuned"):
        TuningVariable("mpc.solver", 0.0, 1.0)
    with pytest.raises(ValueError, match=r"\['mpc.weight_rate'\] min: "):
        TuningVariable("mpc.weight_rate", -1.0, 1.0)
    motion = tuning.Flight("a", pulses(0.5))
    with pytest.raises(ValueError, match="MPC parameters, tuned only with algorithm 'mpc'"):
        tuning.TuningProblem(Platform.default(), WashoutParameters(), read, [motion])
    # The MPC's file round-trips (its budget None is left out: the default on reading).
    path = tmp_path / "mpc.toml"
    path.write_text(mpc_toml(changed))
    expected = dataclasses.replace(changed, budget=MpcParameters().budget)
    assert tuning.read_mpc_parameters(path) == expected
    # How the MPC runs is the reader's: the tuning's uncompiled set, read by cue or the OMCT
    # over their compiled base, runs compiled (it carried compiled = false, which doubled
    # cue's CPU a sample against the real-time budget).
    assert not changed.compiled and "compiled" not in path.read_text()
    assert tuning.read_mpc_parameters(path, MpcParameters(compiled=True)) == \
        dataclasses.replace(expected, compiled=True)


def test_an_mpc_that_always_falls_back_is_the_classical_washout_and_limited():
    pytest.importorskip("casadi")
    from hexamodel.cueing.mpc import MpcParameters

    flights = [tuning.Flight("quiet", pulses(0.5), start=2.0),
               tuning.Flight("hard", pulses(15.0), start=2.0)]
    classical = problem_for(flights)
    # budget 0: no solve is tried, every sample takes the classical washout's command.
    mpc = tuning.TuningProblem(Platform.default(), WashoutParameters(),
                               tuning.default_variables(algorithm="mpc"), flights,
                               algorithm="mpc", mpc=MpcParameters(budget=0.0),
                               max_limited=0.25)
    got, expected = mpc.start_evaluation, classical.start_evaluation
    assert got.objective == pytest.approx(expected.objective, rel=1e-12)
    for a, b in zip(got.flights, expected.flights, strict=True):
        assert a.fallback == 1.0 and b.fallback == 0.0
        assert a.limited == 1.0                 # a fallback is limit activity
        assert a.usage == pytest.approx(b.usage, rel=1e-12)
    assert got.constraints[0] == pytest.approx(0.75)
    assert not got.feasible


def test_the_mpc_is_tuned_on_dask_from_the_command_line(flights, client, tmp_path, capsys):
    """A tiny MPC run (2 sets, 1 s of the flight test's hover, on the session's cluster):
    what it writes, not which weights win."""
    pytest.importorskip("casadi")
    from dask_support import scheduler_address

    from hexamodel.cli import main
    from hexamodel.cueing.mpc import MpcParameters
    from hexamodel.io.aircraft_files import write_aircraft_motion

    csv = tmp_path / "hover.csv"
    write_aircraft_motion(csv, cut(flights[0].window, 110.0, 111.0))
    out = tmp_path / "mpc-run"
    code = main(["tune", "--algorithm", "mpc", "--motion", str(csv), "--trials", "2",
                 "--batch", "2", "--scheduler", scheduler_address(client), "--seed", "3",
                 "--out", str(out), "--no-plot"])
    assert code == 0
    text = capsys.readouterr()
    assert "none feasible yet" not in text.err and "fallback" in text.out
    data = json.loads((out / "comparison.json").read_text())
    assert data["algorithm"] == "mpc" and data["trials"] == 2
    assert [v["name"] for v in data["variables"]] == [
        v.name for v in tuning.default_variables(algorithm="mpc")]
    assert data["tuned"]["total"] <= data["default"]["total"]
    assert set(data["tuned"]["constraints"]) == set(CONSTRAINTS)
    tuned = tuning.read_mpc_parameters(out / "mpc.toml")
    by_name = {v["name"]: v["tuned"] for v in data["variables"]}
    assert mpc_values(tuned, [n for n in by_name if n.startswith("mpc.")]) == {
        n: v for n, v in by_name.items() if n.startswith("mpc.")}
    assert tuned.budget == MpcParameters().budget       # a real-time budget for cueing
    # Only the MPC's own parameters are tuned: the washout (its fallback) is the start's.
    assert not any(name.startswith("washout.") for name in by_name)
    assert WashoutParameters.from_file(out / "tuned.toml") == WashoutParameters()
    assert ",fallback," in (out / "comparison.csv").read_text()


def test_a_missing_casadi_is_one_line(tmp_path, capsys, monkeypatch):
    from hexamodel.cli import main

    monkeypatch.setitem(sys.modules, "casadi", None)       # hidden: import casadi fails
    out = tmp_path / "run"
    motion = tmp_path / "flight.csv"
    motion.write_text("t,f_x,f_y,f_z,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n")
    assert main(["tune", "--algorithm", "mpc", "--motion", str(motion), "--out",
                 str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install 'hexamodel[mpc]'" in err
    assert not out.exists()
    assert main(["tune", "--budget", "0.01", "--motion", str(motion), "--out", str(out)]) == 2
    assert "--budget: only with --algorithm mpc" in capsys.readouterr().err


def test_the_run_ins_help_states_its_default(capsys):
    """--help gives the run-in's default as a number, the one flights are cut with (it said
    'tuning.RUN_IN, 30', a name the command line's reader does not know)."""
    from hexamodel.cli import main

    with pytest.raises(SystemExit):
        main(["tune", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"(default: {tuning.RUN_IN:g}; from 0 s at the earliest)" in text
    assert "tuning.RUN_IN" not in text
