"""What the three FMUs' model descriptions tell a tool: start values that read back as the model's
own numbers (a host may apply them verbatim), display units on every angle and angular rate,
the validation's bounds as ``min`` and ``max``, and units on every dimensionless output."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest

pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from standalone_support import VARIABLES  # noqa: E402

from hexamodel import PARAMETERS, Platform, WashoutParameters  # noqa: E402
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS  # noqa: E402

KINDS = ("2.0", "3.0", "pythonfmu")
#: Every angle, angular rate and angular acceleration among the variables, written out.
ANGLES = {f"{group}.{axis}" for group in ("pose", "command") for axis in ("roll", "pitch", "yaw")}
ANGLES |= {"joint.base_max_angle", "joint.platform_max_angle", "washout.tilt_limit"}
RATES = {f"vel.{axis}" for axis in ("roll", "pitch", "yaw")}
RATES |= {f"{group}.{axis}" for group in ("aircraft", "cue") for axis in "pqr"}
RATES |= {"washout.tilt_rate_limit"}
ACCELERATIONS = {f"acc.{axis}" for axis in ("roll", "pitch", "yaw")}
#: Filter break frequencies in rad/s: no angular rates, so no deg/s.
FREQUENCIES = {f"washout.{kind}_{axis}" for kind in ("break", "return") for axis in "xyz"}
FREQUENCIES |= {f"washout.break_{axis}" for axis in ("roll", "pitch", "yaw")}
FREQUENCIES |= {"washout.tilt_break"}


@pytest.fixture(params=KINDS)
def fmu(request, standalone_fmus):
    if request.param == "pythonfmu":
        return request.getfixturevalue("built_fmu")
    return standalone_fmus[request.param]


def _variables(fmu) -> dict:
    """name -> FMPy's ModelVariable, without FMI 3.0's independent ``time``."""
    return {v.name: v for v in read_model_description(str(fmu)).modelVariables
            if v.causality != "independent"}


def _bits(value: float) -> bytes:
    return struct.pack("<d", value)


def test_every_start_value_reads_back_as_the_model_s_own_number(fmu):
    variables = _variables(fmu)
    model = {**Platform.default().parameters(), **WashoutParameters().parameters()}
    assert set(model) <= set(variables)
    for name, value in model.items():
        assert _bits(float(variables[name].start)) == _bits(value), name
    # The ones sixteen digits broke, pi/2 first (a hair above it is refused).
    assert float(variables["joint.base_max_angle"].start) == math.pi / 2
    assert float(variables["washout.tilt_limit"].start) == math.radians(10.0)
    for v in VARIABLES:  # the inputs' too
        if v.type == "Real" and v.start is not None:
            assert _bits(float(variables[v.name].start)) == _bits(v.start), v.name


def _typed(variable):
    if variable.type in ("Real", "Float64"):
        return float(variable.start)
    if variable.type in ("Integer", "Int32"):
        return int(variable.start)
    return variable.start == "true"


def test_a_host_applying_every_start_value_gets_the_default_run(fmu):
    """FMPy's simulate_fmu with every parameter set to its description's start value before
    initialisation: it initialises, runs to the end and gives the run that sets none."""
    variables = _variables(fmu)
    starts = {name: _typed(v) for name, v in variables.items() if v.causality == "parameter"}
    assert len(starts) == len(PARAMETERS) + len(WASHOUT_PARAMETERS) + 2
    outputs = [name for name, v in variables.items() if v.causality == "output"]
    time = np.arange(0.0, 0.05 + 5e-4, 1e-3)
    signal = np.zeros(len(time), dtype=[("time", float), ("pose.z", float),
                                        ("pose.roll", float)])
    signal["time"], signal["pose.z"], signal["pose.roll"] = time, 0.2 * time, 0.5 * time
    runs = [simulate_fmu(str(fmu), stop_time=0.05, step_size=1e-3, output_interval=1e-3,
                         input=signal, output=outputs, start_values=values)
            for values in ({}, starts)]
    for result in runs:
        assert result["time"][-1] == pytest.approx(0.05)  # not a silent stop at t = 0
    for name in outputs:
        np.testing.assert_array_equal(runs[1][name], runs[0][name], err_msg=name)
    assert np.ptp(runs[0]["leg.length[1]"]) > 0.0


def test_every_angle_and_angular_rate_has_a_display_unit(fmu):
    description = read_model_description(str(fmu))
    factors = {(unit.name, shown.name): float(shown.factor)
               for unit in description.unitDefinitions for shown in unit.displayUnits}
    assert factors == {("rad", "deg"): 180.0 / math.pi, ("rad/s", "deg/s"): 180.0 / math.pi,
                       ("rad/s2", "deg/s2"): 180.0 / math.pi}
    shown = {}
    for name, v in _variables(fmu).items():
        shown[name] = v.displayUnit
        if name in FREQUENCIES:
            assert v.unit == "rad/s" and not v.displayUnit, name
    assert {n for n, unit in shown.items() if unit == "deg"} == ANGLES
    assert {n for n, unit in shown.items() if unit == "deg/s"} == RATES
    assert {n for n, unit in shown.items() if unit == "deg/s2"} == ACCELERATIONS


def test_bounds_and_units_are_the_table_s(fmu):
    variables = _variables(fmu)
    assert variables["jacobian.condition"].unit == "1"
    assert (int(variables["input_mode"].min), int(variables["input_mode"].max)) == (0, 1)
    for info in PARAMETERS + WASHOUT_PARAMETERS:
        v = variables[info.name]
        for declared, bound in ((v.min, info.minimum), (v.max, info.maximum)):
            assert (declared is None) == (bound is None), info.name
            if bound is not None:
                assert _bits(float(declared)) == _bits(bound), info.name
    # what the validation says, written out: masses and lengths positive, joint angles at
    # most pi/2, gains from zero
    for name in ("payload.mass", "actuator.min_length", "actuator.max_length", "neutral_height",
                 "base.radius", "platform.radius"):
        assert float(variables[name].min) == 0.0 and variables[name].max is None, name
    for name in ("joint.base_max_angle", "joint.platform_max_angle", "washout.tilt_limit"):
        assert float(variables[name].max) == math.pi / 2, name
    for axis in ("x", "y", "z", "roll", "pitch", "yaw"):
        assert float(variables[f"washout.gain_{axis}"].min) == 0.0
    assert float(variables["washout.tilt_damping"].min) == 1.0
    for name in ("payload.Ixy", "payload.com_x", "washout.pilot_z", "base.pair_offset"):
        assert variables[name].min is None and variables[name].max is None, name
