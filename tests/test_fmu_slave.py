"""The HexaPlatform slave class, exercised directly (no FMU built): the variable table, the model
description additions and the behaviour of every entry point."""

from __future__ import annotations

import math
from xml.etree.ElementTree import tostring

import numpy as np
import pytest

from hexamodel import PARAMETERS, Platform
from hexamodel.kinematics.platform_motion import platform_motion

pytest.importorskip("pythonfmu")
from pythonfmu import Fmi2Variability  # noqa: E402
from pythonfmu.enums import Fmi2Status  # noqa: E402


def make(slave_class, **parameters):
    slave = slave_class(instance_name="test")
    by_name = {v.name: v for v in slave.vars.values()}
    for name, value in parameters.items():
        by_name[name].setter(value)
    return slave, by_name


def set_inputs(by_name, pose=None, rate=None, acceleration=None):
    for prefix, values in (("pose", pose), ("vel", rate), ("acc", acceleration)):
        if values is not None:
            for axis, value in zip(("x", "y", "z", "roll", "pitch", "yaw"), values,
                                   strict=True):
                by_name[f"{prefix}.{axis}"].setter(float(value))


def outputs(by_name, prefix):
    return np.array([by_name[f"{prefix}[{leg}]"].getter() for leg in range(1, 7)])


def errors(slave):
    return [m.msg for m in slave.log_queue if m.status == Fmi2Status.error]


def test_registration_follows_the_table(slave_class):
    from hexamodel.fmi import variables as table

    slave = slave_class(instance_name="test")
    registered = list(slave.vars.values())
    assert [v.name for v in registered] == [v.name for v in table.VARIABLES]
    names = {v.name for v in registered}
    assert {info.name for info in PARAMETERS} <= names
    for variable in registered:
        assert variable.description
        if type(variable).__name__ in ("Integer", "Boolean"):
            assert variable.variability in (Fmi2Variability.discrete, Fmi2Variability.fixed)
    defaults = Platform.default().parameters()
    for info in PARAMETERS:
        assert slave.get_real([table.VARIABLES.index(
            next(v for v in table.VARIABLES if v.name == info.name))])[0] == defaults[info.name]


def test_model_description_has_units_and_initial_unknowns(slave_class):
    from hexamodel.fmi import variables as table

    root = slave_class(instance_name="test").to_xml()
    defined = {unit.get("name") for unit in root.find("UnitDefinitions")}
    by_name = {v.name: v for v in table.VARIABLES}
    reals = 0
    for scalar in root.find("ModelVariables"):
        real = scalar.find("Real")
        expected = by_name[scalar.get("name")].unit
        if real is not None and expected:
            assert real.get("unit") == expected and expected in defined
            reals += 1
    assert reals >= 45
    outputs_listed = [u.get("index") for u in root.find("ModelStructure/Outputs")]
    initial = [u.get("index") for u in root.find("ModelStructure/InitialUnknowns")]
    assert outputs_listed == initial
    assert len(initial) == sum(v.causality == "output" for v in table.VARIABLES) == 34
    assert b"<UnitDefinitions>" in tostring(root)
    assert table.base_units("N.s/m") == {"kg": 1, "s": -1}
    assert table.base_units("kg.m2") == {"kg": 1, "m": 2}
    with pytest.raises(ValueError, match="furlong"):
        table.base_units("furlong/s")


def test_outputs_equal_the_library_with_given_derivatives(slave_class):
    slave, by_name = make(slave_class, **{"derivatives_from_inputs": True,
                                          "payload.mass": 1800.0})
    slave.exit_initialization_mode()
    platform = Platform.default().replace(**{"payload.mass": 1800.0})
    rng = np.random.default_rng(5)
    for k in range(5):
        rel = rng.uniform(-0.1, 0.1, 6)
        rate, acceleration = rng.uniform(-0.2, 0.2, 6), rng.uniform(-2, 2, 6)
        set_inputs(by_name, rel, rate, acceleration)
        assert slave.do_step(k * 1e-3, 1e-3) is True
        pose = platform.absolute_pose(rel)
        motion = platform_motion(platform, pose, rate, acceleration)
        forces = platform.inverse_dynamics(pose, rate, acceleration)
        np.testing.assert_allclose(outputs(by_name, "leg.length"), motion.legs.lengths,
                                   rtol=1e-12)
        np.testing.assert_allclose(outputs(by_name, "leg.velocity"), motion.leg_velocities,
                                   atol=1e-12)
        np.testing.assert_allclose(outputs(by_name, "leg.force"), forces, rtol=1e-12)
        assert by_name["jacobian.condition"].getter() == pytest.approx(
            float(platform.condition_number(pose)), rel=1e-12)
    assert by_name["limits.ok"].getter() is True
    assert by_name["limits.violations"].getter() == 0
    assert errors(slave) == []


def test_initial_outputs_belong_to_the_initial_inputs(slave_class):
    slave, by_name = make(slave_class)
    set_inputs(by_name, [0, 0, 0.1, 0, 0, 0])
    slave.exit_initialization_mode()
    platform = Platform.default()
    expected = platform.static_leg_forces(platform.absolute_pose([0, 0, 0.1, 0, 0, 0]))
    np.testing.assert_allclose(outputs(by_name, "leg.force"), expected, rtol=1e-12)


def test_limit_violations_are_counted(slave_class):
    slave, by_name = make(slave_class, derivatives_from_inputs=True)
    slave.exit_initialization_mode()
    for k, heave in enumerate([0.0, 0.5, 0.5, 0.0]):  # 0.5 m heave is beyond the stroke
        set_inputs(by_name, [0, 0, heave, 0, 0, 0])
        assert slave.do_step(k * 1e-3, 1e-3)
    assert by_name["limits.ok"].getter() is True  # the last step is back inside
    assert by_name["limits.violations"].getter() == 2


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_input_fails_the_step_naming_input_and_time(slave_class, value):
    slave, by_name = make(slave_class)
    slave.exit_initialization_mode()
    assert slave.do_step(0.0, 1e-3)
    by_name["pose.pitch"].setter(value)
    assert slave.do_step(0.001, 1e-3) is False
    (message,) = errors(slave)
    assert "pose.pitch" in message and "t = 0.001 s" in message
    by_name["pose.pitch"].setter(0.0)
    assert slave.do_step(0.001, 1e-3)  # a good input steps again, from where it stood


def test_unused_derivative_inputs_may_be_nan_when_estimating(slave_class):
    slave, by_name = make(slave_class)
    slave.exit_initialization_mode()
    by_name["acc.x"].setter(math.nan)
    assert slave.do_step(0.0, 1e-3)


def test_impossible_platform_fails_initialisation_naming_the_parameter(slave_class):
    slave, by_name = make(slave_class, **{"actuator.max_length": 1.7})
    slave.exit_initialization_mode()  # never raises
    (message,) = errors(slave)
    assert "initialisation failed" in message and "actuator" in message
    assert slave.do_step(0.0, 1e-3) is False
    assert "actuator" in errors(slave)[-1]


def test_parameters_are_refused_after_initialisation(slave_class):
    slave, by_name = make(slave_class)
    slave.enter_initialization_mode()
    by_name["payload.mass"].setter(1600.0)  # allowed during initialisation
    slave.exit_initialization_mode()
    by_name["payload.mass"].setter(900.0)
    assert by_name["payload.mass"].getter() == 1600.0
    assert "payload.mass is fixed" in errors(slave)[-1]
    assert slave.do_step(0.0, 1e-3) is False
    assert slave.do_step(0.0, 1e-3) is True  # reported once


def test_an_internal_failure_is_logged_with_its_traceback_not_raised(slave_class):
    slave, by_name = make(slave_class)
    slave.exit_initialization_mode()
    assert slave.do_step(0.0, 1e-3)
    by_name["pose.x"].setter(None)  # no number: nothing of the step's arithmetic expects it
    assert slave.do_step(0.001, 1e-3) is False
    message = errors(slave)[-1]
    assert "doStep at t = 0.001 s failed" in message and "Traceback" in message


def test_instances_are_independent(slave_class):
    light, light_vars = make(slave_class, **{"payload.mass": 1000.0})
    heavy, heavy_vars = make(slave_class, **{"payload.mass": 2000.0})
    light.exit_initialization_mode()
    heavy.exit_initialization_mode()
    light.do_step(0.0, 1e-3)
    heavy.do_step(0.0, 1e-3)
    for mass, by_name in ((1000.0, light_vars), (2000.0, heavy_vars)):
        expected = Platform.default().replace(**{"payload.mass": mass}).static_leg_forces()
        np.testing.assert_allclose(outputs(by_name, "leg.force"), expected, rtol=1e-12)
    assert outputs(heavy_vars, "leg.force")[0] > outputs(light_vars, "leg.force")[0] + 1000


def test_readme_variable_table_is_generated_from_the_slave_table(slave_class):
    from fmu_support import ROOT

    from hexamodel.fmi import variables as table

    page = (ROOT / "docs" / "fmu.md").read_text(encoding="utf-8")
    assert table.markdown_table() in page, (
        "docs/fmu.md variable table is stale: regenerate with "
        "`python -c 'from hexamodel.fmi import variables as t; "
        "print(t.markdown_table())'`"
    )


def test_bulk_real_access_equals_the_per_variable_getters_and_setters(slave_class):
    # get_real/set_real read and write the slots directly (what a host calls every step);
    # pythonfmu's base class goes through each variable's getter and setter.
    from pythonfmu import Fmi2Slave

    slave, by_name = make(slave_class, **{"derivatives_from_inputs": True})
    slave.exit_initialization_mode()
    reals = [vr for vr, v in slave.vars.items() if type(v).__name__ == "Real"]
    inputs = [vr for vr in reals if slave.vars[vr].causality.name == "input"]
    values = np.random.default_rng(8).uniform(-0.05, 0.05, len(inputs)).tolist()
    slave.set_real(inputs, values)
    assert [slave.vars[vr].getter() for vr in inputs] == values
    assert slave.do_step(0.0, 1e-3) is True
    assert slave.get_real(reals) == Fmi2Slave.get_real(slave, reals)
    assert slave.get_real(reals[::-1][:5]) == Fmi2Slave.get_real(slave, reals[::-1][:5])
    # A parameter among inputs still goes through its checked setter: refused, logged.
    mass = next(vr for vr in reals if slave.vars[vr].name == "payload.mass")
    slave.set_real([inputs[0], mass], [0.01, 900.0])
    assert by_name["payload.mass"].getter() == 1500.0
    assert by_name[slave.vars[inputs[0]].name].getter() == 0.01
    assert "payload.mass is fixed" in errors(slave)[-1]
    # A value reference that is not a Real: the base class's TypeError, as before.
    flag = next(vr for vr, v in slave.vars.items() if type(v).__name__ == "Boolean")
    with pytest.raises(TypeError):
        slave.get_real([flag])
    with pytest.raises(TypeError):
        slave.set_real([flag], [1.0])
