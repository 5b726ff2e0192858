"""Design optimisation: variables, objectives and constraints, the optimiser, the command.

What is checked is true of any run: a design reported feasible passes ``hexamodel simulate
--strict`` on its own file; a design reported to dominate the start does so when its
objectives are computed again from its file; a resumed run ends where an uninterrupted one
does; the constraints are the simulation summary's margins. The command runs on a real Dask
LocalCluster of two workers (the session's), with small sizes.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import pickle
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hexamodel.errors import CheckpointMismatch

pytest.importorskip("pymoo")
pytest.importorskip("distributed")

from hexamodel import Drive, Platform, constant_orientation_workspace, simulate  # noqa: E402
from hexamodel.analysis import cluster, design  # noqa: E402
from hexamodel.analysis.design.results import dominates, non_dominated  # noqa: E402
from hexamodel.analysis.design.variables import DesignVariable  # noqa: E402
from hexamodel.io.trajectory_files import load_trajectory  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MANOEUVRES = ("pedal_turn", "cyclic_roll_doublet")
RATE = 20.0


def problem(objectives=("peak_force", "workspace_volume"), platform=None, variables=None):
    platform = Platform.default() if platform is None else platform
    return design.DesignProblem(
        platform, design.default_variables(platform) if variables is None else variables,
        objectives, design.load_motions(MANOEUVRES, RATE), workspace_points=11)


# -- variables -----------------------------------------------------------------------------


def test_variables_file(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('["base.radius"]\nmin = 0.9\nmax = 1.2\n\n["actuator.max_length"]\n'
                    'min = 2.1\nmax = 2.4\n')
    variables = design.read_variables(path)
    assert variables == (DesignVariable("base.radius", 0.9, 1.2),
                         DesignVariable("actuator.max_length", 2.1, 2.4))
    for text, message in [
        ('["payload.mass"]\nmin = 1\nmax = 2\n', "not a design parameter"),
        ('["base.radius"]\nmin = 1.2\nmax = 0.9\n', "must be greater than min"),
        ('["base.radius"]\nmin = 1.0\n', "missing max"),
        ('["base.radius"]\nmin = 1.0\nmax = 2.0\nstep = 1\n', "unknown key"),
        ("radius = 1\n", "must be a table"),
    ]:
        path.write_text(text)
        with pytest.raises(ValueError, match=message):
            design.read_variables(path)


def test_default_variables_hold_the_start_and_drive_lead_only_with_a_drive():
    platform = Platform.default()
    variables = design.default_variables(platform)
    names = [v.name for v in variables]
    assert "drive.lead" not in names
    start = problem().start_x
    assert np.all((start >= problem().bounds[:, 0]) & (start <= problem().bounds[:, 1]))
    with_drive = dataclasses.replace(platform, drive=Drive.electric_1500kg())
    assert "drive.lead" in [v.name for v in design.default_variables(with_drive)]


def test_problem_refusals():
    with pytest.raises(ValueError, match="unknown objective 'mass'"):
        problem(objectives=("mass",))
    with pytest.raises(ValueError, match="rms_torque.*needs a \\[drive\\]"):
        problem(objectives=("rms_torque", "peak_force"))


# -- one design ----------------------------------------------------------------------------


def test_constraints_are_the_summaries_margins():
    p = problem(objectives=("peak_force", "condition", "workspace_volume", "envelope"))
    evaluation = p.evaluate(p.start_x)
    assert evaluation.feasible and not evaluation.error
    platform = Platform.default()
    actuator = platform.actuator
    summaries = [simulate(platform, load_trajectory(name, platform, RATE)).summary()
                 for name in MANOEUVRES]
    g = dict(zip(p.constraint_names, evaluation.constraints, strict=True))
    peak_force = max(np.max(np.abs(s.peak_force)) for s in summaries)
    np.testing.assert_allclose(g["force"], peak_force / actuator.max_force - 1, rtol=1e-12)
    speed = max(np.max(s.peak_speed) for s in summaries)
    np.testing.assert_allclose(g["speed"], speed / actuator.max_velocity - 1, rtol=1e-12)
    short = min(min(s.short_margin.min(), s.long_margin.min()) for s in summaries)
    np.testing.assert_allclose(g["stroke"], -short / actuator.stroke, rtol=1e-12)
    condition = max(s.max_condition for s in summaries)
    np.testing.assert_allclose(g["singularity"], condition / 100.0 - 1, rtol=1e-12)
    objectives = dict(zip(p.objectives, evaluation.objectives, strict=True))
    assert objectives["peak_force"] == peak_force
    assert objectives["condition"] == condition
    np.testing.assert_allclose(objectives["envelope"], 1.0, rtol=1e-9)  # the start itself
    volume = constant_orientation_workspace(platform, points=11).volume
    assert objectives["workspace_volume"] == volume


def test_a_design_the_platform_refuses_is_infeasible_with_its_reason():
    p = problem()
    x = p.start_x.copy()
    x[p.names.index("actuator.min_length")] = 2.0  # neutral legs (1.9 m) below the stroke
    evaluation = p.evaluate(x)
    assert not evaluation.feasible
    assert "outside the stroke" in evaluation.error
    F, G = p.minimised(evaluation)
    assert np.all(G > 0) and np.all(np.isfinite(F))


def test_drive_constraints_and_rms_torque():
    platform = dataclasses.replace(Platform.default(), drive=Drive.electric_1500kg())
    p = problem(objectives=("rms_torque", "peak_force"), platform=platform)
    assert p.constraint_names[-4:] == ("drive.rms_torque", "drive.peak_torque",
                                       "drive.speed", "drive.current")
    evaluation = p.evaluate(p.start_x)
    assert evaluation.feasible
    sizings = [simulate(platform, load_trajectory(name, platform, RATE)).summary().drive
               for name in MANOEUVRES]
    assert evaluation.objectives[0] == pytest.approx(
        max(np.max(s.rms_torque) for s in sizings), rel=1e-12)
    weak = platform.replace(**{"drive.continuous_torque": 5.0, "drive.peak_torque": 5.0})
    evaluation = problem(("rms_torque", "peak_force"), weak).evaluate(p.start_x)
    assert not evaluation.feasible and not evaluation.error


def test_non_dominated():
    rng = np.random.default_rng(7)
    F = rng.random((60, 2))
    keep = non_dominated(F)
    for i in range(len(F)):
        beaten = any(dominates(F[j], F[i]) for j in range(len(F)) if j != i)
        assert (i in keep) == (not beaten)


# -- the optimiser -------------------------------------------------------------------------


def test_resumed_run_ends_where_an_uninterrupted_one_does(tmp_path):
    p = problem()
    whole = design.optimise(p, cluster.SerialEvaluator(p), generations=3, population=6,
                            seed=5, checkpoint=tmp_path / "a")
    design.optimise(p, cluster.SerialEvaluator(p), generations=2, population=6, seed=5,
                    checkpoint=tmp_path / "b")
    resumed = design.optimise(p, cluster.SerialEvaluator(p), generations=3, population=6,
                              seed=5, checkpoint=tmp_path / "b", resume=True)
    assert resumed.generations == whole.generations == 3
    np.testing.assert_array_equal([e.x for e in resumed.archive], [e.x for e in whole.archive])
    np.testing.assert_array_equal([e.x for e in resumed.pareto], [e.x for e in whole.pareto])
    with pytest.raises(CheckpointMismatch, match="with seed") as refused:
        design.optimise(p, cluster.SerialEvaluator(p), generations=4, population=6, seed=6,
                        checkpoint=tmp_path / "b", resume=True)
    assert (refused.value.differs, refused.value.saved, refused.value.given) == ("seed", (5,), (6,))
    # the same verdicts before any evaluation (the command's check ahead of its header),
    # naming every one that differs (both: it named the population alone)
    design.check_resume(p, 6, 5, tmp_path / "b")
    for population, seed, differences in ((6, 6, {"seed": ((5,), (6,))}),
                                          (8, 5, {"population": ((6,), (8,))}),
                                          (8, 6, {"population": ((6,), (8,)),
                                                  "seed": ((5,), (6,))})):
        with pytest.raises(CheckpointMismatch) as refused:
            design.check_resume(p, population, seed, tmp_path / "b")
        assert refused.value.differences == differences
        assert refused.value.differs == " and ".join(differences)
        one = list(differences.values())[0] if len(differences) == 1 else (None, None)
        assert (refused.value.saved, refused.value.given) == one
    assert str(refused.value).endswith("with population (6,), not (8,), and seed (5,), not (6,)")
    # another problem (here: other design variables) cannot say which of its parts differs
    other = problem(variables=design.default_variables(Platform.default())[:-1])
    with pytest.raises(CheckpointMismatch, match="another problem, population or seed") \
            as refused:
        design.check_resume(other, 6, 5, tmp_path / "b")
    assert refused.value.saved is None
    with pytest.raises(ValueError, match="resume: no checkpoint .*c.checkpoint.json"):
        design.check_resume(p, 6, 5, tmp_path / "c")
    # other objectives: named, with the run's and the given (the checkpoint's array shape was
    # named for another count, a hash for the same count)
    for objectives in (("peak_force",), ("peak_force", "condition")):
        with pytest.raises(CheckpointMismatch, match="objectives") as refused:
            design.check_resume(problem(objectives), 6, 5, tmp_path / "b")
        assert (refused.value.differs, refused.value.saved, refused.value.given) == (
            "objectives", ("peak_force", "workspace_volume"), objectives)


class _Payload:
    """What a crafted checkpoint would run when unpickled: it writes a marker file."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.write_text, (self.marker, "ran"))


def _rehash(folder: Path) -> None:
    """Make the head record its arrays file's present hash (a forger's first step)."""
    head_path = folder / design.CHECKPOINT
    head = json.loads(head_path.read_text())
    head["arrays_sha256"] = hashlib.sha256((folder / head["arrays"]).read_bytes()).hexdigest()
    head_path.write_text(json.dumps(head))


def test_the_reports_counts_agree_with_their_nouns():
    """One generation is '1 generation' ('over 1 generations', it said)."""
    p = dataclasses.replace(problem(), motions=design.load_motions(("pedal_turn",), 5.0))
    result = design.optimise(p, cluster.SerialEvaluator(p), generations=1, population=4, seed=3)
    count = int(np.sum(result.dominating))
    designs = f"{len(result.pareto)} Pareto design" + ("" if len(result.pareto) == 1 else "s")
    verb = "dominates" if count == 1 else "dominate"
    assert result.to_text().splitlines()[-1] == (f"{designs} from 4 evaluations over 1 "
                                                 f"generation; {count} {verb} the start")


def test_a_crafted_checkpoint_runs_no_code_and_is_refused(tmp_path):
    p = dataclasses.replace(problem(), motions=design.load_motions(("pedal_turn",), 5.0))
    saved = tmp_path / "saved"
    design.optimise(p, cluster.SerialEvaluator(p), generations=1, population=4, seed=3,
                    checkpoint=saved)
    assert not list(saved.glob("*.pkl"))
    head = json.loads((saved / design.CHECKPOINT).read_text())
    marker = tmp_path / "marker"

    def refused(edit, message):
        folder = tmp_path / f"case{len(list(tmp_path.glob('case*')))}"
        shutil.copytree(saved, folder)
        edit(folder, folder / head["arrays"])
        with pytest.raises(ValueError, match=message) as error:
            design.optimise(p, cluster.SerialEvaluator(p), generations=2, population=4,
                            seed=3, checkpoint=folder, resume=True)
        assert not marker.exists()
        return str(error.value)

    def pickle_as_arrays(folder, arrays):
        arrays.write_bytes(pickle.dumps(_Payload(marker)))
        _rehash(folder)

    why = refused(pickle_as_arrays, "pickled data or an object array, which is never loaded")
    assert head["arrays"] in why

    def object_array(folder, arrays):
        with np.load(arrays) as npz:
            kept = dict(npz)
        kept["x"] = np.array([_Payload(marker)] * 4, dtype=object)
        np.savez(arrays, **kept)
        _rehash(folder)

    refused(object_array, "pickled data or an object array")

    def one_array(folder, arrays):
        with open(arrays, "wb") as stream:
            np.save(stream, np.zeros(3))
        _rehash(folder)

    refused(one_array, "not an .npz of plain arrays")
    refused(lambda folder, arrays: (folder / design.CHECKPOINT).write_bytes(
        pickle.dumps(_Payload(marker))), "checkpoint.json is not a design checkpoint: it does "
        "not parse as JSON")

    def wrong_shape(folder, arrays):
        with np.load(arrays) as npz:
            kept = dict(npz)
        kept["objectives"] = kept["objectives"][:, :1]
        np.savez(arrays, **kept)
        _rehash(folder)

    refused(wrong_shape, r"'objectives' is float64 \(4, 1\), expected float64 \(4, 2\)")
    refused(lambda folder, arrays: arrays.write_bytes(arrays.read_bytes() + b"\0"),
            "its SHA-256 is not the one checkpoint.json records")

    def missing_key(folder, arrays):
        text = json.loads((folder / design.CHECKPOINT).read_text())
        del text["generation_sizes"]
        (folder / design.CHECKPOINT).write_text(json.dumps(text))

    refused(missing_key, "'generation_sizes' is missing")

    def moved_design(folder, arrays):
        with np.load(arrays) as npz:
            kept = dict(npz)
        kept["x"][1] += 1e-3
        np.savez(arrays, **kept)
        _rehash(folder)

    refused(moved_design, "does not replay: generation 1")
    old = tmp_path / "old"
    old.mkdir()
    (old / "checkpoint.pkl").write_bytes(pickle.dumps(_Payload(marker)))
    with pytest.raises(ValueError, match="no checkpoint"):
        design.optimise(p, cluster.SerialEvaluator(p), generations=2, population=4, seed=3,
                        checkpoint=old, resume=True)
    assert not marker.exists()


def in_process(capsys, *args: str) -> tuple[int, str, str]:
    """``hexamodel ARGS`` run by the command line's main in this process: its exit status,
    stdout and stderr."""
    from hexamodel.cli import main

    capsys.readouterr()
    status = main([str(arg) for arg in args])
    out, err = capsys.readouterr()
    return status, out, err


def test_command_on_a_cluster_and_the_designs_recheck(dask_client, tmp_path, capsys):
    """On the session's cluster of two workers (tests/dask_support.py; starting a local one
    with --workers is test_cli_outputs'), every design of the front rechecked from its file:
    feasible by ``simulate --strict``, its objectives as computed here."""
    from dask_support import scheduler_address

    out = tmp_path / "run"
    status, _, err = in_process(
        capsys, "design", "--manoeuvres", ",".join(MANOEUVRES), "--sample-rate", str(RATE),
        "--objectives", "peak_force,workspace_volume", "--generations", "3", "--population",
        "8", "--scheduler", scheduler_address(dask_client), "--seed", "3", "--out", str(out))
    assert status == 0, err
    rows = (out / "pareto.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[0] == "design" and header[-3:] == ["peak_force", "workspace_volume",
                                                      "dominates_start"]
    comparison = json.loads((out / "comparison.json").read_text())
    assert len(rows) - 1 == len(comparison["designs"]) >= 1
    assert (out / "pareto.png").stat().st_size > 0
    start = comparison["start"]["objectives"]
    for entry in comparison["designs"]:
        path = out / entry["file"]
        platform = Platform.from_file(path)
        assert entry["feasible"]
        for name in MANOEUVRES:  # feasible by the simulate command too
            status, stdout, _ = in_process(capsys, "simulate", "--config", str(path),
                                           "--trajectory", name, "--sample-rate", str(RATE),
                                           "--strict")
            assert status == 0, (entry["file"], name, stdout)
        peak = max(float(np.max(np.abs(simulate(platform, load_trajectory(
            name, platform, RATE)).forces))) for name in MANOEUVRES)
        volume = constant_orientation_workspace(platform, points=21).volume
        assert peak == entry["objectives"]["peak_force"]
        assert volume == entry["objectives"]["workspace_volume"]
        better = (peak <= start["peak_force"] and volume >= start["workspace_volume"]
                  and (peak < start["peak_force"] or volume > start["workspace_volume"]))
        assert better == entry["dominates_start"]


def test_resume_through_the_command(dask_client, tmp_path, capsys):
    from cli_support import hexamodel
    from dask_support import scheduler_address

    out = tmp_path / "run"
    options = ["design", "--manoeuvres", "pedal_turn", "--sample-rate", "10", "--population",
               "4", "--scheduler", scheduler_address(dask_client), "--seed", "2", "--out",
               str(out), "--no-plot"]
    assert in_process(capsys, *options, "--generations", "1")[0] == 0
    status, stdout, err = in_process(capsys, *options, "--generations", "2", "--resume")
    assert status == 0, err
    assert "over 2 generations" in stdout
    assert stdout.splitlines()[0].endswith("4 designs x 2 generations (1 done) on "
                                           f"{scheduler_address(dask_client)}")
    before = sorted((p.name, p.read_bytes()) for p in out.iterdir())
    # resumed with no more generations than it holds: the header says so (it said "4 designs
    # x 2 generations on ..."), and so does its bar, as tune's does (it was a bare "100%"),
    # and the run's files stay as they were, byte for byte (the command in a subprocess);
    # with fewer asked than it holds, the bar names the 2 it holds (it said "4 x 1")
    for asked in ("2", "1"):
        finished = hexamodel(*options, "--generations", asked, "--resume", cwd=tmp_path)
        assert finished.returncode == 0, finished.stderr
        assert finished.stdout.splitlines()[0].endswith(
            f"4 designs: nothing left to do, {out} holds 2 generations (--generations "
            f"{asked}); the results are written again from them")
        assert finished.stderr.splitlines() == [
            f"design 4 x 2 [{'#' * 30}] 100%  nothing left to do"]
        assert sorted((p.name, p.read_bytes()) for p in out.iterdir()) == before
    for changed, named, again in (
            (["--seed", "9"], "--seed 2, not 9", "--seed 2"),
            (["--population", "6"], "--population 4, not 6", "--population 4"),
            # both: each named (it named --population alone)
            (["--seed", "9", "--population", "6"],
             "--population 4, not 6, and --seed 2, not 9", "--population 4 --seed 2")):
        status, stdout, err = in_process(capsys, *options, "--generations", "2", "--resume",
                                         *changed)
        assert status == 2
        assert err.strip().splitlines() == [  # one line naming the options and both values
            f"hexamodel design: error: --resume: {out} holds a run with {named}: resume it "
            f"with {again}"]
        assert stdout == ""  # refused before the header 'design: 6 variables ...'
        assert sorted((p.name, p.read_bytes()) for p in out.iterdir()) == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no RUN.partial left
    # another problem (one more manoeuvre) cannot say which part differs, only which
    # options make the problem (it said "another problem, population or seed" alone)
    status, stdout, err = in_process(capsys, *options[:2], "pedal_turn,hover_sequence",
                                     *options[3:], "--generations", "2", "--resume")
    assert status == 2
    assert err.strip().splitlines() == [
        f"hexamodel design: error: --resume: {out} holds a run of another problem (--config, "
        "--variables, --manoeuvres or --sample-rate), population or seed: resume it with the "
        "options it was run with"]
    assert stdout == ""
    assert sorted((p.name, p.read_bytes()) for p in out.iterdir()) == before


def test_resume_with_other_objectives_names_the_option(dask_client, tmp_path, capsys):
    """--resume with other --objectives: one line naming the option, the run's objectives
    and the ones given (it named the checkpoint's array shape, or for as many objectives
    'another problem, population or seed'), before any output; nothing in the run changed."""
    from dask_support import scheduler_address

    out = tmp_path / "run"
    options = ["design", "--manoeuvres", "pedal_turn", "--sample-rate", "10", "--population",
               "4", "--scheduler", scheduler_address(dask_client), "--seed", "2", "--out",
               str(out), "--no-plot", "--objectives", "peak_force,condition"]
    assert in_process(capsys, *options, "--generations", "1")[0] == 0
    before = sorted((p.name, p.read_bytes()) for p in out.iterdir())
    for given in ("peak_force", "peak_force,workspace_volume", "condition,peak_force"):
        status, stdout, err = in_process(capsys, *options, "--generations", "2", "--resume",
                                         "--objectives", given)
        assert status == 2
        assert err.strip().splitlines() == [
            f"hexamodel design: error: --resume: {out} holds a run with --objectives "
            f"peak_force,condition, not {given}: resume it with --objectives "
            "peak_force,condition"]
        assert stdout == ""
        assert sorted((p.name, p.read_bytes()) for p in out.iterdir()) == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_import_hexamodel_stays_light():
    code = ("import sys, hexamodel, hexamodel.analysis.design, hexamodel.cli; "
            "print(sorted(m for m in ('pymoo', 'dask', 'distributed') if m in sys.modules))")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("side", ["platform", "base"])
def test_joint_angle_constraint_is_the_limited_side_s(side):
    """With one side limited (each in turn), the constraint is that side's largest angle over
    every manoeuvre (from simulate) over its limit, minus one (the other side's, against 90°,
    stays far below); and it is positive exactly where simulate finds a sample outside."""
    start = Platform.default()
    trajectories = [load_trajectory(name, start, RATE) for name in MANOEUVRES]
    free = [simulate(start, t) for t in trajectories]
    largest = max(float(np.max(getattr(r, f"{side}_joint_angles"))) for r in free)
    for limit in (1.05 * largest, 0.9 * largest):   # just clear, then just exceeded
        limits = dataclasses.replace(start.joint_limits, **{f"{side}_max_angle": limit})
        platform = dataclasses.replace(start, joint_limits=limits)
        p = problem(objectives=("peak_force",), platform=platform)
        g = dict(zip(p.constraint_names, p.evaluate(p.start_x).constraints, strict=True))
        results = [simulate(platform, t) for t in trajectories]
        angle = max(float(np.max(getattr(r, f"{side}_joint_angles"))) for r in results)
        np.testing.assert_allclose(g["joint_angle"], angle / limit - 1.0, rtol=1e-12)
        outside = not all(np.all(r.within_joint) for r in results)
        assert (g["joint_angle"] > 0) == outside
