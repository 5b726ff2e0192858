"""HexaPlatform.fmu built from this checkout, run by FMPy and libcosim like a user's host would.

The FMU is built once per session (``built_fmu``). Anything that could crash the host runs in a
subprocess whose exit code is checked.
"""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest
from fmu_support import ON_CI, ROOT, run_script

from hexamodel import Platform, simulate
from hexamodel.constants import AXES
from hexamodel.fmi.build import bundled_kernel
from hexamodel.step.native import find_compiler, kernel_filename
from hexamodel.trajectories.trajectory import sine

fmpy = pytest.importorskip("fmpy")

SCRIPTS = ROOT / "tests" / "fmu_scripts"
LEG_FORCES = [f"leg.force[{i}]" for i in range(1, 7)]
LEG_LENGTHS = [f"leg.length[{i}]" for i in range(1, 7)]


def multi_axis_sine(platform, duration=2.0, frequency=1.0):
    return sine(platform.neutral_pose, [0.1, 0.1, 0.08, 0.08, 0.08, 0.1], frequency, duration,
                1000.0, phase=[0.0, 1.0, 2.0, 3.0, 4.0, 5.0])


def columns(result, names):
    return np.column_stack([result[name] for name in names])


def test_fmu_validates_and_bundles_the_package(built_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(built_fmu)) == []
    names = zipfile.ZipFile(built_fmu).namelist()
    assert "resources/hexamodel/step/python_kernel.py" in names
    assert "resources/requirements.txt" in names
    assert "resources/HexaPlatform.py" in names
    if find_compiler() is not None or ON_CI:  # the build compiles the step where it can
        assert bundled_kernel(built_fmu) == f"resources/hexamodel/{kernel_filename()}"
    description = fmpy.read_model_description(str(built_fmu))
    assert description.defaultExperiment.stopTime == "10.0"
    assert float(description.defaultExperiment.stepSize) == 1e-3
    variables = {v.name: v for v in description.modelVariables}
    assert variables["leg.force[1]"].unit == "N" and variables["payload.Izz"].unit == "kg.m2"


def test_start_values_change_results_as_the_library_predicts(built_fmu):
    changes = {"payload.mass": 1200.0, "payload.com_z": 0.5, "neutral_height": 1.7,
               "actuator.max_force": 30e3}
    result = fmpy.simulate_fmu(str(built_fmu), stop_time=0.01, start_values=changes,
                               output=LEG_FORCES + LEG_LENGTHS)
    platform = Platform.default().replace(**changes)
    forces, lengths = columns(result, LEG_FORCES), columns(result, LEG_LENGTHS)
    np.testing.assert_allclose(forces, np.broadcast_to(platform.static_leg_forces(),
                                                       forces.shape), rtol=1e-12)
    np.testing.assert_allclose(lengths[-1], platform.inverse_kinematics(platform.neutral_pose),
                               rtol=1e-12)
    default = Platform.default().static_leg_forces()
    assert np.all(np.abs(forces[-1] - default) > 100.0)  # the start values did change them


#: The FMU as built here (with the compiled step where a C compiler is found) and without it.
BOTH_STEPS = pytest.mark.parametrize("fmu_fixture", ["built_fmu", "python_step_fmu"])


@BOTH_STEPS
def test_outputs_equal_the_library_over_a_trajectory(fmu_fixture, request):
    built_fmu = request.getfixturevalue(fmu_fixture)
    platform = Platform.default()
    motion = multi_axis_sine(platform)
    names = ([f"pose.{a}" for a in AXES] + [f"vel.{a}" for a in AXES]
             + [f"acc.{a}" for a in AXES])
    signal = np.zeros(len(motion), dtype=[("time", float)] + [(n, float) for n in names])
    signal["time"] = motion.time
    for k, name in enumerate(names):
        source = (motion.relative_pose, motion.velocity, motion.acceleration)[k // 6]
        signal[name] = source[:, k % 6]
    outputs = LEG_LENGTHS + [f"leg.velocity[{i}]" for i in range(1, 7)] + LEG_FORCES
    result = fmpy.simulate_fmu(
        str(built_fmu), stop_time=motion.time[-1], step_size=1e-3, output_interval=1e-3,
        start_values={"derivatives_from_inputs": True}, input=signal,
        output=[*outputs, "jacobian.condition", "limits.ok"],
    )
    assert result["time"][-1] == pytest.approx(motion.time[-1])
    # FMPy labels the outputs of doStep(t, h) with t + h: row k + 1 belongs to sample k.
    fmu = result[1:]
    library = simulate(platform, motion)
    count = len(fmu)
    for name, expected in (("leg.length", library.lengths), ("leg.velocity", library.velocities),
                           ("leg.force", library.forces)):
        got = columns(fmu, [f"{name}[{i}]" for i in range(1, 7)])
        scale = np.max(np.abs(expected))
        np.testing.assert_allclose(got, expected[:count], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(fmu["jacobian.condition"], library.condition[:count], rtol=1e-9)
    np.testing.assert_array_equal(fmu["limits.ok"], library.limits_ok[:count])


@BOTH_STEPS
def test_estimated_derivatives_meet_the_force_bound(fmu_fixture, request):
    built_fmu = request.getfixturevalue(fmu_fixture)
    from hexamodel.fmi.host import co_simulate

    platform = Platform.default()
    motion = multi_axis_sine(platform, duration=3.0)
    run = co_simulate(built_fmu, motion)  # poses only: the FMU estimates rate and acceleration
    assert len(run.time) == len(motion)
    exact = platform.inverse_dynamics(motion.pose, motion.velocity, motion.acceleration)
    static = platform.inverse_dynamics(motion.pose, 0 * motion.velocity, 0 * motion.velocity)
    amplitude = np.max(np.abs(exact - static))
    settled = motion.time >= 0.1
    assert np.max(np.abs(run.forces - exact)[settled]) <= 0.01 * amplitude


def test_the_slave_says_which_step_it_runs(built_fmu, python_step_fmu):
    from hexamodel.fmi.host import co_simulate

    motion = multi_axis_sine(Platform.default(), duration=0.01)
    compiled = " ".join(m for _, _, m in co_simulate(built_fmu, motion).messages)
    python = " ".join(m for _, _, m in co_simulate(python_step_fmu, motion).messages)
    assert "stepping in Python: no compiled step at" in python
    if bundled_kernel(built_fmu) is not None or ON_CI:
        assert f"stepping with the compiled step {kernel_filename()}" in compiled


def test_a_refused_step_raises_naming_the_time_and_the_fmus_message(built_fmu):
    # A NaN pose in the middle of a run: the FMU discards that step and logs why; the host
    # raises instead of returning the rows before it.
    from types import SimpleNamespace

    from hexamodel.errors import FmuStepError
    from hexamodel.fmi.host import co_simulate

    motion = multi_axis_sine(Platform.default(), duration=0.01)
    pose = motion.relative_pose.copy()
    pose[5, 4] = np.nan
    broken = SimpleNamespace(time=motion.time, relative_pose=pose)
    with pytest.raises(FmuStepError) as caught:
        co_simulate(built_fmu, broken)
    error = caught.value
    assert error.time == motion.time[5] and error.status == 2  # discard
    assert "t = 0.005 s" in str(error) and "pose.pitch = nan" in str(error)
    assert "\n" not in str(error)  # one line, for the CLI
    assert any("not finite" in message for _, _, message in error.messages)


def test_a_step_refused_for_a_bad_parameter_quotes_the_initialisation_error(built_fmu):
    from hexamodel.errors import FmuStepError
    from hexamodel.fmi.host import co_simulate

    motion = multi_axis_sine(Platform.default(), duration=0.01)
    with pytest.raises(FmuStepError, match=r"t = 0 s.*actuator\.max_length") as caught:
        co_simulate(built_fmu, motion, {"actuator.max_length": 1.7})
    assert caught.value.time == 0.0


def failure(built_fmu, case):
    completed = run_script(SCRIPTS / "failures.py", str(built_fmu), case)
    assert completed.returncode == 0, completed.stderr[-2000:]
    return json.loads(completed.stdout)


def test_nan_input_fails_the_step_with_a_readable_log(built_fmu):
    report = failure(built_fmu, "nan")
    assert report["statuses"] == [0, 2, 0]  # ok, discard (refused), ok again
    (message,) = [m for m in report["messages"] if "not finite" in m]
    assert "pose.pitch = nan" in message and "t = 0.001 s" in message
    assert 3 in report["message_status"]  # logged with status error


def test_bad_parameter_fails_initialisation_with_a_readable_log(built_fmu):
    report = failure(built_fmu, "bad_parameter")
    assert report["statuses"] == [2]
    assert "initialisation failed" in report["messages"][0]
    assert "actuator.max_length" in report["messages"][0]


def test_parameter_set_after_initialisation_is_refused(built_fmu):
    report = failure(built_fmu, "refused_parameter")
    assert report["statuses"] == [0, 2, 1500.0]  # refused at the next step; value kept
    assert any("payload.mass is fixed" in m for m in report["messages"])


@BOTH_STEPS
def test_time_going_back_is_refused_naming_the_times(fmu_fixture, request):
    report = failure(request.getfixturevalue(fmu_fixture), "back_in_time")
    assert report["statuses"] == [0, 0, 2]
    (message,) = [m for m in report["messages"] if "does not continue" in m]
    assert message.startswith("doStep at t = 0.0005 s refused: t = 0.0005 s does not continue "
                              "from the previous step's end 0.002 s")


@pytest.fixture(scope="session")
def source_fmu(tmp_path_factory):
    from pythonfmu import FmuBuilder

    return FmuBuilder.build_FMU(SCRIPTS / "SineSource.py", dest=tmp_path_factory.mktemp("src"))


def test_two_instances_in_one_libcosim_execution(built_fmu, source_fmu):
    pytest.importorskip("libcosimpy")
    completed = run_script(SCRIPTS / "cosim.py", str(built_fmu), str(source_fmu), "400")
    assert completed.returncode == 0, completed.stderr[-2000:]
    records = json.loads(completed.stdout)["records"]
    assert len(records) == 400
    moving_in = np.array([r["moving_inputs"] for r in records])
    source_out = np.array([r["source"] for r in records])
    # The connection delivers the source's output of the previous communication point.
    np.testing.assert_allclose(moving_in[1:], source_out[:-1], rtol=0, atol=1e-15)
    platform = Platform.default()
    pose = platform.absolute_pose(moving_in[:, :6])
    forces = platform.inverse_dynamics(pose, moving_in[:, 6:12], moving_in[:, 12:])
    moving = np.array([r["moving"] for r in records])
    np.testing.assert_allclose(moving[:, 12:], forces, rtol=0,
                               atol=1e-9 * np.max(np.abs(forces)))
    np.testing.assert_allclose(moving[:, :6], platform.inverse_kinematics(pose), rtol=1e-12)
    # The other instance, with its own mass and a constant pose, holds its static forces.
    parked_platform = platform.replace(**{"payload.mass": 1200.0})
    parked_pose = parked_platform.absolute_pose(np.array(records[0]["parked_inputs"][:6]))
    expected = parked_platform.static_leg_forces(parked_pose)
    parked = np.array([r["parked"] for r in records])
    np.testing.assert_allclose(parked[:, 12:], np.broadcast_to(expected, (400, 6)), rtol=1e-9)
    assert np.all(np.abs(moving[:, 12:] - parked[:, 12:]).max(axis=1) > 1.0)


def test_a_long_run_does_not_grow_in_memory(built_fmu):
    steps = 100_000  # 10^6 steps: benchmarks/fmu_memory.py
    completed = run_script(SCRIPTS / "memory.py", str(built_fmu), str(steps), timeout=600)
    assert completed.returncode == 0, completed.stderr[-2000:]
    report = json.loads(completed.stdout)
    early, late = report["rss_kb"][str(steps // 10)], report["rss_kb"][str(steps)]
    assert report["messages"] == []  # no warning or error in the whole run
    # 90 000 steps after warm-up: well under a byte per step (a leak of one float per step
    # would be 2 MB).
    assert late - early < 1024, report


def test_the_fmu_runs_its_bundled_package(built_fmu, tmp_path):
    # A host without hexamodel on its path: the FMU's resources/ copy is what runs.
    import os
    import subprocess
    import sys

    code = (
        "import sys, fmpy\n"
        f"fmpy.simulate_fmu({str(built_fmu)!r}, stop_time=0.01)\n"
        "print(sys.modules['hexamodel'].__file__)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    completed = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path,
                               capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    loaded = completed.stdout.strip().splitlines()[-1]
    assert "/resources/hexamodel/__init__.py" in loaded and str(ROOT) not in loaded


def test_a_host_session_sets_integer_parameters_for_motion_cueing(built_fmu):
    # input_mode is an Integer parameter: the host helper sets it as one (a Real setter would
    # be refused as fatal). An aircraft at rest (specific force -g along body z, no rotation)
    # asks for no motion: the platform holds neutral with its static leg forces.
    from hexamodel.fmi.host import FmuSession

    platform = Platform.default()
    session = FmuSession(built_fmu, {"input_mode": 1})
    try:
        fmu, refs = session.fmu, session.refs
        fmu.setReal(refs(["aircraft.f_z"]), [-platform.gravity])
        for k in range(200):
            fmu.doStep(currentCommunicationPoint=k * 0.01, communicationStepSize=0.01)  # raises
        commands = fmu.getReal(refs([f"command.{a}" for a in AXES]))
        forces = fmu.getReal(refs(LEG_FORCES))
    finally:
        session.close()
    np.testing.assert_allclose(commands, 0.0, atol=1e-12)
    np.testing.assert_allclose(forces, platform.static_leg_forces(), rtol=1e-9)
    assert [m for status, _, m in session.messages if status >= 2] == []  # no error logged


def test_build_script_requiring_the_compiled_step_without_a_compiler_fails_in_one_line(tmp_path):
    import os
    import subprocess
    import sys

    env = {**os.environ, "CC": str(tmp_path / "no-such-cc")}
    completed = subprocess.run(
        [sys.executable, str(ROOT / "build_fmu.py"), "--native", "--out", str(tmp_path)],
        env=env, capture_output=True, text=True, timeout=120)
    assert completed.returncode == 2
    (line,) = completed.stderr.strip().splitlines()
    assert line.startswith("hexamodel build-fmu: error: cannot run the C compiler")
    assert not (tmp_path / "x.fmu").exists()
