"""FMI's calling rules in all three FMUs (non-finite inputs at initialisation, every parameter
checked in every mode, communication points and step sizes, motion cueing on the host's step),
the standalone FMUs' serialised states (checksum, token) and the C hosts that check the same
from outside Python, under valgrind and under AddressSanitizer and UndefinedBehaviorSanitizer.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")
from fmpy import read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmu_support import ROOT, require_compiler, skip_or_fail  # noqa: E402
from standalone_support import (  # noqa: E402
    OUTPUTS,
    STEP,
    VARIABLES,
    CFmu,
    aircraft_signal,
    host_args,
    pose_signal,
    standalone,
)

from hexamodel.step.contract import COMMUNICATION_TOLERANCE  # noqa: E402

SCRIPTS = ROOT / "tests" / "fmu_scripts"
KINDS = ("2.0", "3.0", "pythonfmu")
POSE_INPUTS = [v.name for v in VARIABLES if v.group == "input"]
AIRCRAFT_INPUTS = [v.name for v in VARIABLES if v.group == "aircraft"]
WASHOUT = [v.name for v in VARIABLES if v.group == "washout"]
START = {v.name: v.start for v in VARIABLES}


class SlaveDriver:
    """The pythonfmu FMU's slave (fmu_src/HexaPlatform.py) as the C FMUs' driver is used: what
    the FMU runs, without the wrapper (pythonfmu can report failure only through doStep)."""

    def __init__(self, slave_class):
        self.slave = slave_class(instance_name="rules")
        self.slave.setup_experiment(0.0)
        self.by_name = {v.name: v for v in self.slave.vars.values()}

    def enter(self):
        self.slave.enter_initialization_mode()

    def set(self, values: dict):
        for name, value in values.items():
            self.by_name[name].setter(value)

    def exit(self) -> bool:
        self.slave.exit_initialization_mode()
        return not self.slave._failure

    def step(self, t: float, h: float = STEP) -> bool:
        return self.slave.do_step(t, h)

    def get(self, names=OUTPUTS) -> np.ndarray:
        return np.array([float(self.by_name[name].getter()) for name in names])

    def errors(self) -> str:
        text = "\n".join(m.msg for m in self.slave.log_queue if m.status.name == "error")
        self.slave.log_queue.clear()
        return text

    def free(self):
        pass


class FmuDriver:
    """A standalone FMU through FMPy, its calls as booleans."""

    def __init__(self, fmu):
        self.c = CFmu(fmu)

    def enter(self):
        self.c.enter()

    def set(self, values: dict):
        self.c.set(values)

    def exit(self) -> bool:
        return _succeeds(self.c.exit)

    def step(self, t: float, h: float = STEP) -> bool:
        return _succeeds(lambda: self.c.step(t, h))

    def get(self, names=OUTPUTS) -> np.ndarray:
        return self.c.get(names)

    def errors(self) -> str:
        text = "\n".join(message for status, message in self.c.messages if status == 3)
        self.c.messages.clear()
        return text

    def free(self):
        self.c.free()


def _succeeds(call) -> bool:
    try:
        call()
    except FMICallException as error:
        assert "status 3" in str(error)  # fmi2Error / fmi3Error, never worse
        return False
    return True


@pytest.fixture(params=KINDS)
def driver(request, standalone_fmus, slave_class):
    """A fresh instance of each FMU, in initialisation mode; freed after the test."""
    made = []

    def make(values=None):
        kind = request.param
        d = SlaveDriver(slave_class) if kind == "pythonfmu" else FmuDriver(
            standalone_fmus[kind])
        d.enter()
        d.set(values or {})
        made.append(d)
        return d

    yield make
    for d in made:
        d.free()


# -- initialisation --------------------------------------------------------------------------

@pytest.mark.parametrize("name", POSE_INPUTS + AIRCRAFT_INPUTS)
def test_a_non_finite_input_of_the_mode_fails_initialisation_naming_it(driver, name):
    mode = 1 if name in AIRCRAFT_INPUTS else 0
    for value in (math.nan, math.inf, -math.inf):
        d = driver({"input_mode": mode, "derivatives_from_inputs": True, name: value})
        assert not d.exit()
        text = d.errors()
        assert f"input not finite: {name} = {value!r}" in text, text
        assert not d.step(0.0)  # no step after a failed initialisation


@pytest.mark.parametrize("mode", [0, 1])
def test_inputs_the_mode_does_not_use_change_nothing(driver, mode):
    unused = AIRCRAFT_INPUTS + POSE_INPUTS[6:] if mode == 0 else POSE_INPUTS
    signal = (lambda k: pose_signal(k, False)) if mode == 0 else aircraft_signal

    def outputs(values):
        d = driver({"input_mode": mode, **values})
        assert d.exit(), d.errors()
        rows = []
        for k in range(30):
            d.set(signal(k))
            assert d.step(k * STEP), d.errors()
            rows.append(d.get())
        return np.array(rows)

    expected = outputs({})
    for value in (math.nan, math.inf):
        got = outputs(dict.fromkeys(unused, value))
        assert got.tobytes() == expected.tobytes()


@pytest.mark.parametrize("mode", [0, 1])
def test_every_washout_parameter_is_checked_in_either_mode(driver, mode):
    for name in WASHOUT:
        d = driver({"input_mode": mode, name: math.nan})
        assert not d.exit()
        assert f"bad washout parameter: {name} must be finite, got nan" in d.errors()


# -- communication points --------------------------------------------------------------------

def test_steps_that_break_the_calling_rules_are_refused_naming_the_times(driver):
    d = driver()
    assert d.exit()
    assert not d.step(5.0)  # the first step starts at the start time
    assert "t = 5.0 s does not continue from the previous step's end 0.0 s" in d.errors()
    assert d.step(0.0)
    for h in (0.0, -STEP, math.nan, math.inf):
        assert not d.step(STEP, h)
        assert f"doStep at t = 0.001 s refused: the communication step size h = {h!r} s is " \
               f"not positive and finite" in d.errors()
    for t in (5.0, 0.0, 2 * STEP, STEP * (1 - 10 * COMMUNICATION_TOLERANCE)):
        before = d.get()
        assert not d.step(t)
        text = d.errors()
        assert f"t = {t!r} s does not continue from the previous step's end 0.001 s" in text
        assert f"to {COMMUNICATION_TOLERANCE!r} relative" in text
        assert d.get().tobytes() == before.tobytes()  # a refused step changes nothing
    t = STEP * (1 + COMMUNICATION_TOLERANCE / 10)  # rounding of the host's arithmetic
    assert d.step(t), d.errors()
    assert d.step(t + STEP, 3 * STEP)  # the step size may change
    assert d.step(t + 4 * STEP)


def test_motion_cueing_integrates_over_the_step_the_host_passes(driver):
    """Two hosts that compute the same communication points differently (k h, or a running
    sum) get the same bits: the washout's sample spacing is h, not a difference of times."""
    def run(times):
        d = driver({"input_mode": 1})
        assert d.exit()
        rows = []
        for k, t in enumerate(times):
            d.set(aircraft_signal(k))
            assert d.step(t), d.errors()
            rows.append(d.get())
        return np.array(rows)

    n = 400
    multiplied = [k * STEP for k in range(n)]
    summed = np.cumsum([0.0] + [STEP] * (n - 1)).tolist()
    assert multiplied != summed  # the hosts do round differently
    assert run(multiplied).tobytes() == run(summed).tobytes()


def test_phase_errors_say_in_which_mode(standalone_fmus):
    for fmu in standalone_fmus.values():
        d = FmuDriver(fmu)
        d.enter()
        assert not d.step(0.0)
        assert "not allowed when the instance is in initialisation mode" in d.errors()
        assert d.exit()
        assert not _succeeds(d.c.enter)
        assert "not allowed when the instance is in step mode" in d.errors()
        d.free()


# -- counters --------------------------------------------------------------------------------

def test_the_slave_s_violation_count_saturates_at_the_fmi_integer_s_largest(slave_class):
    d = SlaveDriver(slave_class)
    d.set({"derivatives_from_inputs": True})
    assert d.exit()
    d.slave._violations = 2**31 - 2  # 25 days of violations at 1 kHz, as a state would hold
    for k, expected in enumerate((2**31 - 1, 2**31 - 1, 2**31 - 1)):
        d.set({"pose.z": 0.5})  # beyond the stroke
        assert d.step(k * STEP)
        assert d.get(["limits.violations"])[0] == expected
    assert d.slave._violations == 2**31 + 1  # the count itself goes on


# -- serialised states -----------------------------------------------------------------------

@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_state_changed_in_any_byte_or_of_another_token_is_refused(standalone_fmus, version):
    c = CFmu(standalone_fmus[version])
    f = c.fmu
    c.enter()
    c.set({"input_mode": 1})
    c.exit()
    for k in range(20):
        c.set(aircraft_signal(k))
        c.step(k * STEP)
    state = f.getFMUState()
    data = bytes(f.serializeFMUState(state))
    deserialise = f.deserializeFMUState if version == "3.0" else f.deSerializeFMUstate
    accepted = []
    for i in range(len(data)):
        corrupted = bytearray(data)
        corrupted[i] ^= 0xFF
        if _succeeds(lambda corrupted=corrupted: deserialise(bytes(corrupted))):
            accepted.append(i)
    assert accepted == [], f"{len(accepted)} of {len(data)} corrupted states accepted"
    assert "its checksum does not match its contents" in "\n".join(m for _, m in c.messages)
    token = read_model_description(str(standalone_fmus[version])).guid.encode()
    at = data.index(token)
    other = bytearray(data)
    other[at + 1:at + 2] = b"0" if data[at + 1:at + 2] != b"0" else b"1"
    c.messages.clear()
    assert not _succeeds(lambda: deserialise(bytes(other)))
    assert "it belongs to another FMU (instantiation token)" in c.messages[-1][1]
    restored = deserialise(data)  # intact: it restores
    f.setFMUState(restored)
    f.freeFMUState(restored)
    f.freeFMUState(state)
    c.free()


# -- the C hosts: valgrind, and AddressSanitizer with UndefinedBehaviorSanitizer --------------

def _plan(fmu: Path, path: Path) -> Path:
    """rules_host's plan, from the FMU's model description (start values verbatim)."""
    description = read_model_description(str(fmu))
    kinds = {"Real": "R", "Integer": "I", "Boolean": "B"}
    lines = [f"guid {description.guid}"]
    for v in description.modelVariables:
        if v.name == "input_mode":
            lines.append(f"mode {v.valueReference}")
        elif v.name == "derivatives_from_inputs":
            lines.append(f"flag {v.valueReference}")
        if v.causality == "parameter":
            lines.append(f"parameter {v.valueReference} {kinds[v.type]} {v.start} {v.name}")
        elif v.causality == "input":
            use = ("aircraft" if v.name.startswith("aircraft.") else
                   "pose" if v.name.startswith("pose.") else "rate")
            lines.append(f"input {v.valueReference} {use} {v.start} {v.name}")
        elif v.causality == "output":
            lines.append(f"output {v.valueReference} {kinds[v.type]}")
    path.write_text("\n".join(lines) + "\n")
    return path


def _clean_env():
    """No PYTHONPATH, no LD_PRELOAD: nothing of Python reaches the C hosts."""
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_PRELOAD")}


SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all",
            "-fno-omit-frame-pointer"]
HOST_FLAGS = ["-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror"]


def _compile(compiler, sources, out, *flags, libraries=("-lm", "-ldl")):
    subprocess.run([*compiler, *HOST_FLAGS, *flags, f"-I{standalone.fmi_include_dir()}",
                    *map(str, sources), "-o", str(out), *libraries], check=True)
    return out


def _step_library_sources():
    from hexamodel.step import native
    return native.sources(), native.SOURCE_DIR


@pytest.fixture(scope="module")
def fmu2_sources(standalone_fmus, tmp_path_factory):
    """The FMI 2.0 FMU unzipped: its binary, its sources and the rules plan."""
    folder = tmp_path_factory.mktemp("fmu2")
    with zipfile.ZipFile(standalone_fmus["2.0"]) as archive:
        archive.extractall(folder)
    _plan(standalone_fmus["2.0"], folder / "plan.txt")
    return folder


def _guid(fmu2_sources) -> str:
    """The FMU's instantiation token, from the rules plan's first line."""
    first = (fmu2_sources / "plan.txt").read_text().splitlines()[0]
    return first.removeprefix("guid ")


def test_c_hosts_under_valgrind(fmu2_sources, tmp_path):
    if shutil.which("valgrind") is None:
        skip_or_fail("valgrind is not installed")
    compiler = require_compiler()
    rules = _compile(compiler, [SCRIPTS / "rules_host.c"], tmp_path / "rules_host")
    sources, folder = _step_library_sources()
    counter = _compile(compiler, [SCRIPTS / "counter_check.c", *sources], tmp_path / "counter",
                       f"-I{folder}", "-fno-fast-math", "-ffp-contract=off")
    state = _compile(compiler, [SCRIPTS / "state_check.c"], tmp_path / "state_check",
                     f"-I{fmu2_sources / 'sources'}")
    binary = fmu2_sources / "binaries" / "linux64" / "HexaPlatformC.so"
    for command in ([str(rules), str(binary), str(fmu2_sources / "plan.txt")], [str(counter)],
                    [str(state), str(binary), _guid(fmu2_sources)]):
        done = subprocess.run(["valgrind", "--error-exitcode=99", "--leak-check=full",
                               "--errors-for-leak-kinds=definite,indirect", *command],
                              capture_output=True, text=True, env=_clean_env(), timeout=900)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        assert "ERROR SUMMARY: 0 errors" in done.stderr
        assert "FAIL" not in done.stdout
        assert command[0] == str(counter) or "failures 0" in done.stdout


def test_c_hosts_under_address_and_undefined_behaviour_sanitizers(fmu2_sources, tmp_path):
    """The FMU's own sources (sources/ of HexaPlatformC.fmu) and the hosts built with
    -fsanitize=address,undefined: every host runs clean (a finding aborts the run). The
    counter check links the FMU's copy of the step library (the checkout's files, copied)."""
    compiler = require_compiler()
    folder = fmu2_sources / "sources"
    step_names = {path.name for path in _step_library_sources()[0] if path.suffix == ".c"}
    sources = sorted(folder.glob("*.c"))
    step = [path for path in sources if path.name in step_names]
    assert len(step) == len(step_names)  # the FMU carries the whole step library
    # The step library (most of the compile) instrumented once, linked into the FMU and into
    # counter_check alike: the same flags as either build had compiled it with.
    objects = tmp_path / "step"
    objects.mkdir()
    subprocess.run([*compiler, *HOST_FLAGS, *SANITIZE, "-fPIC", "-fno-fast-math",
                    "-ffp-contract=off", f"-I{folder}", "-c", *map(str, step)], cwd=objects,
                   check=True)
    step_objects = sorted(objects.glob("*.o"))
    binary = _compile(compiler, [path for path in sources if path not in step] + step_objects,
                      tmp_path / "HexaPlatformC.so", *SANITIZE, "-shared", "-fPIC",
                      "-fno-fast-math", "-ffp-contract=off", f"-I{folder}",
                      libraries=("-lm",))
    rules = _compile(compiler, [SCRIPTS / "rules_host.c"], tmp_path / "rules_host", *SANITIZE)
    host = _compile(compiler, [SCRIPTS / "standalone_host.c"], tmp_path / "host", *SANITIZE)
    counter = _compile(compiler, [SCRIPTS / "counter_check.c", *step_objects],
                       tmp_path / "counter", *SANITIZE, f"-I{folder}", "-fno-fast-math",
                       "-ffp-contract=off")
    state = _compile(compiler, [SCRIPTS / "state_check.c"], tmp_path / "state_check",
                     *SANITIZE, f"-I{folder}")
    env = _clean_env() | {"ASAN_OPTIONS": "abort_on_error=0:exitcode=98",
                          "UBSAN_OPTIONS": "print_stacktrace=1:exitcode=97"}
    commands = [[str(rules), str(binary), str(fmu2_sources / "plan.txt")], [str(counter)],
                [str(state), str(binary), _guid(fmu2_sources)],
                *([str(host), *host_args(binary, mode, steps=2000)] for mode in (0, 1))]
    for command in commands:
        done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=900)
        report = done.stdout[-2000:] + done.stderr[-4000:]
        assert done.returncode == 0, report
        assert "runtime error" not in done.stderr and "Sanitizer" not in done.stderr, report
        assert "FAIL" not in done.stdout
