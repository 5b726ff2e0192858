"""Drivers shared by the standalone-FMU tests: the C FMUs (hexamodel.fmi.standalone) through
FMPy, the pythonfmu slave in this process as the reference, the FMUs built once per session."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from shared_builds import build_once

from hexamodel.fmi import standalone
from hexamodel.fmi import variables as TABLE

VARIABLES = TABLE.VARIABLES
VR = {v.name: vr for vr, v in enumerate(VARIABLES)}
TYPE = {v.name: v.type for v in VARIABLES}
OUTPUTS = [v.name for v in VARIABLES if v.causality == "output"]
STEP = 1e-3

# -- the C host (tests/fmu_scripts/standalone_host.c): its arguments --------------------------
HOST_GUID = standalone.instantiation_token(TABLE, "2.0")
HOST_REALS = ",".join(str(VR[n]) for n in OUTPUTS if VARIABLES[VR[n]].type == "Real")
HOST_INTEGERS = ",".join(str(VR[n]) for n in OUTPUTS if VARIABLES[VR[n]].type == "Integer")
HOST_BOOLEANS = ",".join(str(VR[n]) for n in OUTPUTS if VARIABLES[VR[n]].type == "Boolean")
#: Inputs per mode as vr:offset:amplitude, the mode's own first (the host's NaN check uses
#: the first one).
HOST_INPUTS = {
    0: ",".join(f"{VR['pose.' + a]}:0:{0.05 + 0.01 * i}" for i, a in enumerate(TABLE.AXES)),
    1: ",".join(f"{VR['aircraft.' + n]}:{-9.80665 if n == 'f_z' else 0.0}:{amplitude}"
                for n, amplitude in (("f_x", 2.0), ("f_y", 0.5), ("f_z", 1.0), ("p", 0.2),
                                     ("q", 0.1), ("r", 0.05))),
}
HOST_STEPS = 10_000


def host_args(binary, mode: int, steps: int = HOST_STEPS) -> list[str]:
    """standalone_host's arguments for the FMI 2.0 ``binary`` in ``input_mode`` ``mode``."""
    return [str(binary), HOST_GUID, str(steps), str(VR["input_mode"]), str(mode),
            HOST_INPUTS[mode], HOST_REALS, HOST_INTEGERS, HOST_BOOLEANS]


def pose_signal(k: int, exact: bool) -> dict[str, float]:
    """Inputs of pose mode at step k: a smooth manoeuvre in all six axes (and its rates)."""
    t = k * STEP
    w = np.array([1.3, 0.9, 2.1, 1.7, 1.1, 0.7])
    a = np.array([0.05, -0.04, 0.03, 0.04, -0.05, 0.06])
    values = {f"pose.{axis}": float(x)
              for axis, x in zip(TABLE.AXES, a * np.sin(w * t), strict=True)}
    if exact:
        values.update({f"vel.{axis}": float(x) for axis, x in
                       zip(TABLE.AXES, a * w * np.cos(w * t), strict=True)})
        values.update({f"acc.{axis}": float(x) for axis, x in
                       zip(TABLE.AXES, -a * w * w * np.sin(w * t), strict=True)})
    return values


def aircraft_signal(k: int) -> dict[str, float]:
    """Aircraft inputs of input_mode 1 at step k: a surge pulse, a roll and a yaw rate."""
    t = k * STEP
    return {"aircraft.f_x": 2.0 if 0.05 <= t < 0.4 else 0.0, "aircraft.f_y": 0.3 * math.sin(3 * t),
            "aircraft.f_z": -9.80665 + 0.5 * math.sin(5 * t), "aircraft.p": 0.1 * math.sin(2 * t),
            "aircraft.q": 0.05, "aircraft.r": 0.02 * t}


class CFmu:
    """A standalone FMU (FMI 2.0 or 3.0) through FMPy's FMU2Slave / FMU3Slave."""

    def __init__(self, path: Path, name: str = "c", logger=None, logging_on: bool = False):
        from fmpy import extract, read_model_description
        self.description = read_model_description(str(path))
        self.version = self.description.fmiVersion
        self.unzipdir = extract(str(path))
        identifier = self.description.coSimulation.modelIdentifier
        self.messages: list[tuple[int, str]] = []
        if self.version == "2.0":
            from fmpy.fmi2 import (
                FMU2Slave,
                calloc,
                fmi2CallbackAllocateMemoryTYPE,
                fmi2CallbackFreeMemoryTYPE,
                fmi2CallbackFunctions,
                fmi2CallbackLoggerTYPE,
                free,
            )
            self.fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=self.unzipdir,
                                 modelIdentifier=identifier, instanceName=name)
            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(self._log2)
            callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self._callbacks = callbacks
            self.fmu.instantiate(callbacks=callbacks, loggingOn=logging_on)
            self.fmu.setupExperiment(startTime=0.0)
        else:
            from fmpy.fmi3 import FMU3Slave
            self.fmu = FMU3Slave(guid=self.description.guid, unzipDirectory=self.unzipdir,
                                 modelIdentifier=identifier, instanceName=name)
            self.fmu.instantiate(loggingOn=logging_on, logMessage=self._log3)

    def _log2(self, env, name, status, category, message):
        self.messages.append((status, message.decode()))

    def _log3(self, env, status, category, message):
        self.messages.append((status, message.decode()))

    def enter(self):
        if self.version == "2.0":
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)

    def set(self, values: dict):
        for name, value in values.items():
            vr, kind = [VR[name]], TYPE[name]
            if kind == "Real":
                (self.fmu.setReal if self.version == "2.0" else self.fmu.setFloat64)(vr, [value])
            elif kind == "Integer":
                (self.fmu.setInteger if self.version == "2.0" else self.fmu.setInt32)(vr, [value])
            else:
                self.fmu.setBoolean(vr, [value])

    def get(self, names=OUTPUTS) -> np.ndarray:
        out = []
        for name in names:
            vr, kind = [VR[name]], TYPE[name]
            if kind == "Real":
                out += (self.fmu.getReal if self.version == "2.0" else self.fmu.getFloat64)(vr)
            elif kind == "Integer":
                out += (self.fmu.getInteger if self.version == "2.0" else self.fmu.getInt32)(vr)
            else:
                out += [float(x) for x in self.fmu.getBoolean(vr)]
        return np.array(out, dtype=float)

    def step(self, t: float, h: float = STEP):
        self.fmu.doStep(t, h)

    def exit(self):
        self.fmu.exitInitializationMode()

    def free(self):
        self.fmu.freeInstance()


class Reference:
    """The pythonfmu slave itself (fmu_src/HexaPlatform.py) in this process, no FMU
    around it (so no bundled library: the Python core's answers with the slave's semantics)."""

    def __init__(self):
        from hexamodel.fmi.build import SLAVE

        spec = importlib.util.spec_from_file_location("HexaPlatform", SLAVE)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        self.slave = module.HexaPlatform(instance_name="reference")
        self.slave.enter_initialization_mode()
    def set(self, values: dict):
        for name, value in values.items():
            vr, kind = [VR[name]], TYPE[name]
            {"Real": self.slave.set_real, "Integer": self.slave.set_integer,
             "Boolean": self.slave.set_boolean}[kind](vr, [value])

    def get(self, names=OUTPUTS) -> np.ndarray:
        out = []
        for name in names:
            vr, kind = [VR[name]], TYPE[name]
            out += [float(x) for x in {"Real": self.slave.get_real,
                                        "Integer": self.slave.get_integer,
                                        "Boolean": self.slave.get_boolean}[kind](vr)]
        return np.array(out, dtype=float)

    def exit(self):
        self.slave.exit_initialization_mode()

    def step(self, t: float, h: float = STEP):
        assert self.slave.do_step(t, h)


def run(driver, parameters: dict, signal, steps: int) -> np.ndarray:
    """Outputs after initialisation and after each of `steps` steps: (steps + 1, outputs)."""
    if isinstance(driver, CFmu):
        driver.enter()
    driver.set(parameters)
    driver.set(signal(0))
    driver.exit()
    rows = [driver.get()]
    for k in range(steps):
        driver.set(signal(k))
        driver.step(k * STEP)
        rows.append(driver.get())
    return np.array(rows)


def assert_close(actual: np.ndarray, expected: np.ndarray, rtol: float = 1e-9):
    """Each output column equal to rtol relative to its largest magnitude (exact for flags)."""
    assert actual.shape == expected.shape
    for j, name in enumerate(OUTPUTS):
        scale = np.max(np.abs(expected[:, j]))
        np.testing.assert_allclose(actual[:, j], expected[:, j], rtol=rtol,
                                   atol=rtol * scale + 1e-300, err_msg=name)


@pytest.fixture(scope="session")
def standalone_fmus(tmp_path_factory):
    """FMI version ("2.0", "3.0") -> the standalone FMU, built for every platform with a
    compiler (a missing gcc fails under CI=true)."""
    pytest.importorskip("fmpy")
    from fmu_support import require_compiler

    require_compiler()
    return build_once(tmp_path_factory, "standalone", build_recording_stderr)


#: Beside the session's standalone FMUs: what their build wrote to stderr (and any Python
#: warning it raised), for test_standalone_fmu.py's warning-free check of that very build.
BUILD_STDERR = "build-stderr.txt"


def build_recording_stderr(folder: Path) -> dict[str, Path]:
    """The FMUs built into ``folder`` by ``standalone.main`` (the entry point of ``python -m
    hexamodel.fmi.standalone``), by FMI version as it prints them; its stderr (the compilers'
    warnings) and its warnings are kept in ``folder / BUILD_STDERR``."""
    out, err = io.StringIO(), io.StringIO()
    with (warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out),
          contextlib.redirect_stderr(err)):
        warnings.simplefilter("always")
        status = standalone.main([str(folder)])
    (folder / BUILD_STDERR).write_text(err.getvalue() + "".join(
        f"{w.category.__name__}: {w.message}\n" for w in caught), encoding="utf-8")
    assert status == 0, err.getvalue()
    built = {}
    for line in out.getvalue().splitlines():
        label, _, path = line.partition(": ")
        built[label.removeprefix("FMI ")] = Path(path)
    assert sorted(built) == ["2.0", "3.0"], out.getvalue()
    return built
