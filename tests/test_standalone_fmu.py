"""The standalone C FMUs (hexamodel.fmi.standalone) against FMPy's validation, the pythonfmu
slave's description and the Python core's numbers; error semantics; FMU states."""

from __future__ import annotations

import ctypes
import re
import zipfile

import numpy as np
import pytest

pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_support import ON_CI  # noqa: E402
from standalone_support import (  # noqa: E402
    BUILD_STDERR,
    OUTPUTS,
    STEP,
    TABLE,
    VARIABLES,
    VR,
    CFmu,
    Reference,
    aircraft_signal,
    assert_close,
    pose_signal,
    run,
    standalone,
)

VERSIONS = ("2.0", "3.0")


@pytest.fixture(params=VERSIONS)
def fmu(request, standalone_fmus):
    return standalone_fmus[request.param]


def test_validates(fmu):
    assert validate_fmu(str(fmu)) == []


def test_description_matches_pythonfmu(fmu):
    from fmpy import read_model_description
    ours = read_model_description(str(fmu)).modelVariables
    reference = Reference().slave.to_xml().find("ModelVariables")
    if ours[0].name == "time":  # FMI 3.0's independent variable, after the table
        assert ours[0].causality == "independent" and ours[0].valueReference == len(VARIABLES)
        ours = ours[1:]
    assert len(ours) == len(reference) == len(VARIABLES)
    types = {"Real": ("Real", "Float64"), "Integer": ("Integer", "Int32"),
             "Boolean": ("Boolean",)}
    for mine, theirs in zip(ours, reference, strict=True):
        scalar = theirs[0]
        assert mine.name == theirs.get("name")
        assert mine.valueReference == int(theirs.get("valueReference"))
        assert mine.description == theirs.get("description")
        assert mine.causality == theirs.get("causality")
        assert mine.variability == theirs.get("variability")
        assert mine.type in types[scalar.tag]
        assert (mine.unit or None) == scalar.get("unit")
        if scalar.get("start") is None:
            assert mine.start is None
        elif scalar.tag == "Real":
            assert float(mine.start) == pytest.approx(float(scalar.get("start")), rel=1e-15)
        else:
            assert str(mine.start).lower() == scalar.get("start")


def test_sources_listed(standalone_fmus):
    from fmpy import read_model_description
    for fmu in standalone_fmus.values():
        configuration = read_model_description(str(fmu)).buildConfigurations[0]
        files = configuration.sourceFileSets[0].sourceFiles
        assert {"hexa_fmu.c", "hexa_model.c"} <= set(files)


# -- numbers ---------------------------------------------------------------------------------

CASES = {
    "pose, estimated rates": ({}, lambda k: pose_signal(k, False)),
    "pose, rates from inputs": ({"derivatives_from_inputs": True},
                                lambda k: pose_signal(k, True)),
    "aircraft through the washout": ({"input_mode": 1}, aircraft_signal),
    "pose, heavier payload": ({"payload.mass": 1500.0, "actuator.viscous_friction": 2000.0},
                              lambda k: pose_signal(k, False)),
}


@pytest.mark.parametrize("case", list(CASES))
def test_equals_python_core(fmu, case):
    parameters, signal = CASES[case]
    steps = 600
    expected = run(Reference(), parameters, signal, steps)
    c = CFmu(fmu)
    try:
        actual = run(c, parameters, signal, steps)
    finally:
        c.free()
    assert_close(actual, expected, rtol=1e-9)
    assert np.any(expected[:, OUTPUTS.index("leg.velocity[1]")] != 0.0)


def test_simulate_fmu_with_input_signal(fmu):
    """FMPy's simulate_fmu with an input signal, pose mode and input_mode 1."""
    import fmpy
    time = np.arange(0.0, 0.2 + STEP / 2, STEP)
    signal = np.zeros(len(time), dtype=[("time", float), ("pose.z", float), ("pose.roll", float)])
    signal["time"], signal["pose.z"], signal["pose.roll"] = time, 0.1 * time, 0.2 * time
    result = fmpy.simulate_fmu(str(fmu), stop_time=0.2, step_size=STEP, output_interval=STEP,
                               input=signal, output=["leg.length[1]", "limits.ok"])
    assert result["time"][-1] == pytest.approx(0.2)
    assert result["leg.length[1]"][-1] > result["leg.length[1]"][0]
    result = fmpy.simulate_fmu(str(fmu), stop_time=0.2, output_interval=STEP,
                               start_values={"input_mode": 1, "aircraft.f_x": 2.0},
                               output=["command.x", "cue.f_x", "cueing.limited"])
    assert result["time"][-1] == pytest.approx(0.2)
    assert result["command.x"][-1] > 0.0


# -- errors ----------------------------------------------------------------------------------


def _failing(call):
    with pytest.raises(FMICallException) as error:
        call()
    assert "status 3" in str(error.value)


def _logged(c: CFmu, *words):
    text = "\n".join(message for status, message in c.messages if status == 3)
    for word in words:
        assert word in text, text
    c.messages.clear()


def test_impossible_platform_fails_exit_initialization(fmu):
    c = CFmu(fmu)
    c.enter()
    c.set({"actuator.max_length": 1.0})
    _failing(c.exit)
    _logged(c, "ExitInitializationMode", "actuator.max_length")
    _failing(lambda: c.step(0.0))  # still in initialisation mode: no step
    c.set({"actuator.max_length": TABLE.VARIABLES[VR["actuator.max_length"]].start})
    c.exit()  # fixed: the same instance initialises
    c.step(0.0)
    c.free()


def test_bad_washout_parameter_and_input_mode(fmu):
    c = CFmu(fmu)
    c.enter()
    c.set({"input_mode": 1, "washout.break_x": -1.0})
    _failing(c.exit)
    _logged(c, "washout.break_x")
    c.set({"washout.break_x": 1.0, "input_mode": 7})
    _failing(c.exit)
    _logged(c, "input_mode = 7")
    c.free()


@pytest.mark.parametrize("mode", [0, 1])
def test_nan_input_fails_the_step_naming_it(fmu, mode):
    c = CFmu(fmu)
    c.enter()
    c.set({"input_mode": mode})
    c.exit()
    c.step(0.0)
    before = c.get()
    name = "pose.pitch" if mode == 0 else "aircraft.q"
    c.set({name: float("nan")})
    _failing(lambda: c.step(STEP))
    _logged(c, name, "nan")
    assert np.array_equal(c.get(), before)
    c.set({name: 0.0})
    c.step(STEP)  # the instance goes on
    unused = "aircraft.q" if mode == 0 else "pose.pitch"
    c.set({unused: float("inf")})  # an input this mode does not use is no error
    c.step(2 * STEP)
    c.free()


def test_fixed_parameter_refused_after_initialisation(fmu):
    c = CFmu(fmu)
    c.enter()
    c.exit()
    _failing(lambda: c.set({"payload.mass": 10.0}))
    _logged(c, "payload.mass", "fixed")
    _failing(lambda: c.set({"input_mode": 1}))
    _failing(lambda: c.set({"leg.force[1]": 1.0}))  # an output
    _logged(c, "leg.force[1]", "output")
    c.step(0.0)
    c.free()


def test_wrong_types_and_references(fmu):
    c = CFmu(fmu)
    c.enter()
    f = c.fmu
    real_get = f.getReal if c.version == "2.0" else f.getFloat64
    integer_get = f.getInteger if c.version == "2.0" else f.getInt32
    _failing(lambda: real_get([VR["limits.ok"]]))
    _failing(lambda: integer_get([VR["pose.x"]]))
    _failing(lambda: real_get([100000]))
    _logged(c, "limits.ok", "100000")
    c.free()


def test_wrong_state_calls(fmu):
    c = CFmu(fmu)
    f = c.fmu
    real_get = f.getReal if c.version == "2.0" else f.getFloat64
    _failing(lambda: c.step(0.0))                     # before initialisation
    _failing(c.exit)                                  # not in initialisation mode
    _failing(lambda: real_get([VR["leg.length[1]"]]))  # nothing computed yet
    c.enter()
    _failing(c.enter)
    _failing(f.terminate)
    c.exit()
    c.step(0.0)
    f.terminate()
    _failing(lambda: c.step(STEP))
    _failing(lambda: c.set({"pose.x": 0.1}))
    assert real_get([VR["leg.length[1]"]])[0] > 0  # outputs readable after terminate
    f.reset()
    c.enter()
    c.exit()
    c.step(0.0)
    c.free()
    assert c.messages and all(status == 3 for status, _ in c.messages)


def test_null_instance(fmu):
    """Every entry point called with a NULL instance returns an error (or nothing)."""
    c = CFmu(fmu)
    library = ctypes.CDLL(c.fmu.dll._name)  # its own function objects: FMPy's keep their types
    prefix = "fmi2" if c.version == "2.0" else "fmi3"
    names = [n for n in dir(c.fmu) if n.startswith(prefix)]
    skip = {"fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate", "fmi3GetVersion",
            "fmi3InstantiateCoSimulation", "fmi3InstantiateModelExchange",
            "fmi3InstantiateScheduledExecution"}
    zeros = [None] * 12
    called = 0
    for name in names:
        if name in skip:
            continue
        function = getattr(library, name)
        function.restype = ctypes.c_int
        function.argtypes = None
        status = function(*zeros[: 1 + 8])
        if name.endswith("FreeInstance"):
            continue
        assert status == 3, name
        called += 1
    assert called > 20
    c.free()


def test_instantiation_checks_token(fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave
    description = read_model_description(str(fmu))
    kind = FMU2Slave if description.fmiVersion == "2.0" else FMU3Slave
    slave = kind(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=extract(str(fmu)),
                 modelIdentifier=description.coSimulation.modelIdentifier, instanceName="x")
    with pytest.raises(Exception, match="nstantiate"):
        slave.instantiate()


# -- FMU states ------------------------------------------------------------------------------


@pytest.mark.parametrize("mode", [0, 1])
@pytest.mark.parametrize("serialise", [False, True])
def test_state_restores_bit_identically(fmu, mode, serialise):
    c = CFmu(fmu)
    f = c.fmu
    signal = (lambda k: pose_signal(k, False)) if mode == 0 else aircraft_signal
    c.enter()
    c.set({"input_mode": mode})
    c.exit()
    for k in range(50):
        c.set(signal(k))
        c.step(k * STEP)
    state = f.getFMUState()
    if serialise:
        data = f.serializeFMUState(state)
        f.freeFMUState(state)
        state = f.deserializeFMUState(data) if c.version == "3.0" else f.deSerializeFMUstate(data)

    def go_on():
        rows = []
        for k in range(50, 120):
            c.set(signal(k))
            c.step(k * STEP)
            rows.append(c.get())
        return np.array(rows)

    first = go_on()
    f.setFMUState(state)
    second = go_on()
    assert first.tobytes() == second.tobytes()
    f.freeFMUState(state)
    c.free()


def test_state_checks_its_header(fmu):
    c = CFmu(fmu)
    f = c.fmu
    c.enter()
    c.exit()
    state = f.getFMUState()
    data = bytearray(f.serializeFMUState(state))
    deserialise = f.deserializeFMUState if c.version == "3.0" else f.deSerializeFMUstate
    for bad in (bytes(data[:-1]), b"x" + bytes(data[1:]),
                bytes(data[:8]) + b"\x07" + bytes(data[9:])):
        _failing(lambda bad=bad: deserialise(bad))
    _logged(c, "cannot read the state")
    f.freeFMUState(state)
    c.free()


def test_outputs_in_initialisation_mode(fmu):
    """Outputs read in initialisation mode are those after it (they are InitialUnknowns), for
    the values set so far; an impossible platform makes the read fail, naming the reason."""
    c = CFmu(fmu)
    c.enter()
    c.set({"pose.z": 0.1, "payload.mass": 900.0})
    during = c.get()
    c.exit()
    assert np.array_equal(c.get(), during)
    c.free()
    c = CFmu(fmu)
    c.enter()
    c.set({"actuator.max_length": 1.0})
    _failing(lambda: c.get(["leg.length[1]"]))
    _logged(c, "cannot be computed", "actuator.max_length")
    c.free()


def test_build_is_warning_free(standalone_fmus):
    """The build (gcc and, where found, mingw; -Wall -Wextra) prints nothing on stderr: the
    session's own build, by ``python -m hexamodel.fmi.standalone``'s main
    (standalone_support.build_recording_stderr keeps what it wrote)."""
    assert (standalone_fmus["2.0"].parent / BUILD_STDERR).read_text(encoding="utf-8") == ""


def test_two_builds_are_byte_identical(standalone_fmus, tmp_path):
    """Archives and binaries alike (fixed dates, sorted names; mingw writes no link time and
    takes the default image base, not one hashed from the temporary output path), whatever
    the folder they are built in.

    The FMI 2.0 FMU is built again, for every platform. FMI 3.0's binaries come from the same
    compile (flags, folders, the step library) and its archive from the same writer, so of
    its own only its two descriptions are made again here (without compiling): a time, a
    random token or a folder in either fails; and no source uses the compiler's date and time
    macros, the one way its entry point (fmi3.c) alone could differ between two builds."""
    platforms = standalone.platforms_of(standalone_fmus["2.0"])
    again = standalone.build_fmus(tmp_path / "again", platforms, versions=("2.0",))
    assert again["2.0"].read_bytes() == standalone_fmus["2.0"].read_bytes()
    with zipfile.ZipFile(standalone_fmus["3.0"]) as archive:
        build = archive.read("sources/buildDescription.xml")
        c_files = re.findall(r'<SourceFile name="([^"]+)"', build.decode())
        assert sorted(c_files) == sorted(name.removeprefix("sources/") for name in
                                         archive.namelist() if name.endswith(".c"))
        assert archive.read("modelDescription.xml") == standalone.model_description_3(TABLE)
        assert build == standalone.build_description_3(c_files)
        for name in archive.namelist():
            if name.startswith("sources/") and name.endswith((".c", ".h")):
                text = archive.read(name).decode()
                assert not any(macro in text for macro in
                               ("__DATE__", "__TIME__", "__TIMESTAMP__")), name
    if ON_CI:
        assert platforms == ["linux64", "win64"]


def test_the_header_is_generated_not_stored():
    from hexamodel.step.native import SOURCE_DIR

    assert not (SOURCE_DIR / "hexa_variables.h").exists()
    assert not (standalone.FMI_SOURCE_DIR / "hexa_variables.h").exists()
    header = standalone.variables_header(TABLE)
    assert f"#define HEXA_VARIABLES {len(VARIABLES)}" in header
    assert standalone.instantiation_token(TABLE, "2.0") in header


def test_a_table_the_contract_does_not_match_is_refused(monkeypatch):
    import dataclasses

    extra = dataclasses.replace(VARIABLES[-1], name="cue.extra", slot=12)
    monkeypatch.setattr(TABLE, "VARIABLES", (*VARIABLES, extra))
    with pytest.raises(ValueError, match="step contract"):
        standalone.variables_header(TABLE)
