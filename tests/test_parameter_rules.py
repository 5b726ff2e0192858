"""The parameter dataclasses' single-value rules are their tables' bounds, applied by one
function (``parameter_table.check_fields``): every field has a row, each kind of rule refuses
just beyond its bound with the parameter's name, the rule and the value, and the value stored
is a float."""

from __future__ import annotations

import dataclasses
import math

import pytest

from hexamodel.model.drive import DRIVE_PARAMETERS, Drive
from hexamodel.model.parameter_table import PARAMETERS, ParameterInfo
from hexamodel.model.parts import Actuator, JointLimits, Legs, Payload

ACTUATOR = {"min_length": 1.6, "max_length": 2.2, "max_velocity": 0.8, "max_force": 2e4}


@pytest.mark.parametrize(("cls", "section", "table"), [
    (Payload, "payload", PARAMETERS), (Actuator, "actuator", PARAMETERS),
    (Legs, "leg", PARAMETERS), (JointLimits, "joint", PARAMETERS),
    (Drive, "drive", DRIVE_PARAMETERS),
])
def test_every_number_field_has_a_row(cls, section, table):
    """A field without a row would go unchecked: each float field is named in the table."""
    rows = {info.name for info in table}
    numbers = {f.name for f in dataclasses.fields(cls) if f.type in ("float", float)}
    assert numbers and {f"{section}.{name}" for name in numbers} <= rows


def test_the_values_are_stored_as_floats():
    actuator = Actuator(min_length=1, max_length=2, max_velocity=1, max_force=20000)
    assert all(type(getattr(actuator, f.name)) is float for f in dataclasses.fields(actuator))


@pytest.mark.parametrize("value", [math.nan, math.inf, "1.6", True])
def test_not_a_finite_number(value):
    with pytest.raises(ValueError, match=r"^actuator\.min_length must be (finite|a number)"):
        Actuator(**{**ACTUATOR, "min_length": value})


def test_open_lower_bound_at_zero():
    with pytest.raises(ValueError, match=r"^actuator\.max_force must be positive, got 0\.0$"):
        Actuator(**{**ACTUATOR, "max_force": 0.0})
    assert Actuator(**{**ACTUATOR, "max_force": 5e-324}).max_force > 0


def test_closed_lower_bound_at_zero():
    with pytest.raises(ValueError, match=r"^leg\.piston_com must not be negative, got -1e-09$"):
        Legs(piston_com=-1e-9)
    assert Legs(piston_com=0.0).piston_com == 0.0


def test_both_bounds_with_a_reason():
    drive = dataclasses.asdict(Drive.electric_1500kg())
    for value in (1.0 + 2**-52, 0.0):
        with pytest.raises(ValueError, match=rf"^drive\.motor_efficiency must be in \(0, 1\], "
                                             rf"got {value!r}: an efficiency is a fraction"):
            Drive(**{**drive, "motor_efficiency": value})
    assert Drive(**{**drive, "motor_efficiency": 1.0}).motor_efficiency == 1.0


def test_an_upper_bound_named_in_words():
    with pytest.raises(ValueError, match=r"^joint\.base_max_angle must be at most pi/2 rad "
                                         r"\(90 deg, no limit\), got 1\.6$"):
        JointLimits(base_max_angle=1.6)
    with pytest.raises(ValueError, match=r"^joint\.base_max_angle must be positive, got -0\.1$"):
        JointLimits(base_max_angle=-0.1)
    assert JointLimits(base_max_angle=math.pi / 2).base_max_angle == math.pi / 2


@pytest.mark.parametrize(("row", "value", "message"), [
    (ParameterInfo("x", "m", "", minimum=2.0), 1.5, "x must be >= 2, got 1.5"),
    (ParameterInfo("x", "m", "", minimum=2.0, open_minimum=True), 2.0, "x must be > 2, got 2.0"),
    (ParameterInfo("x", "m", "", maximum=3.0), 3.5, "x must be at most 3, got 3.5"),
    (ParameterInfo("x", "m", "", maximum=3.0, open_maximum=True), 3.0,
     "x must be below 3, got 3.0"),
    (ParameterInfo("x", "m", "", minimum=-1.0, maximum=1.0, open_maximum=True), 1.0,
     r"x must be in [-1, 1), got 1.0"),
])
def test_other_bounds(row, value, message):
    with pytest.raises(ValueError) as error:
        row.check(value)
    assert str(error.value) == message
    assert not row.admits(value)
