"""The bounds of the parameter tables (what the FMUs declare as min and max, where the GUI's
fields stop) are the validation's: just beyond each the core and the C step library refuse the
value, naming the parameter; at a closed bound both accept it."""

from __future__ import annotations

import math

import pytest
from fmu_support import require_compiler

from hexamodel import PARAMETERS, Platform, WashoutParameters
from hexamodel.cueing.safety import check_margin
from hexamodel.model.drive import DRIVE_PARAMETERS
from hexamodel.model.parameter_table import DISPLAY_UNITS
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS

#: What a bound's value needs of the others to pass their rules (a body without mass has no
#: moment of inertia).
COMPANIONS = {"leg.cylinder_mass": {"leg.cylinder_inertia": 0.0},
              "leg.piston_mass": {"leg.piston_inertia": 0.0}}


def _cases():
    """(row, value, refused) for every bound: beyond it refused, at it refused iff open."""
    for info in PARAMETERS + WASHOUT_PARAMETERS:
        for bound, outward, opened in ((info.minimum, -math.inf, info.open_minimum),
                                       (info.maximum, math.inf, info.open_maximum)):
            if bound is not None:
                yield info, math.nextafter(bound, outward), True
                yield info, bound, opened


CASES = list(_cases())


def _core_refusal(name: str, value: float) -> str:
    """The core's message for the platform or washout with ``name = value``, or ""."""
    changes = {name: value, **COMPANIONS.get(name, {})}
    try:
        if name.startswith("washout."):
            parameters = WashoutParameters.from_parameters(changes)
            check_margin(Platform.default(), parameters.stroke_margin)
        else:
            Platform.default().replace(**changes)
    except ValueError as error:
        return str(error)
    return ""


@pytest.mark.parametrize(("info", "value", "refused"), CASES,
                         ids=[f"{i.name}={v!r}" for i, v, _ in CASES])
def test_the_core_refuses_exactly_beyond_the_bounds(info, value, refused):
    message = _core_refusal(info.name, value)
    assert bool(message) == refused, message
    if refused:
        assert info.name in message
        assert info.admits(value) is False
    else:
        assert info.admits(value)


def test_the_c_step_library_refuses_exactly_beyond_the_bounds():
    require_compiler()
    from hexamodel.step.compiled import CompiledModel, platform_values, washout_values

    names = [info.name for info in PARAMETERS]
    washout_names = [info.name for info in WASHOUT_PARAMETERS]
    model = CompiledModel()
    for info, value, refused in CASES:
        platform, washout = platform_values(Platform.default()), washout_values(None)
        for name, number in {info.name: value, **COMPANIONS.get(info.name, {})}.items():
            if name in names:
                platform[names.index(name)] = number
            else:
                washout[washout_names.index(name)] = number
        ok, message = model.init(platform, washout, 1)
        assert ok != refused, (info.name, value, message)
        if refused:
            assert info.name in message


def test_every_bounded_row_is_checked_and_display_units_are_the_si_unit_s():
    bounded = {info.name for info, _, _ in CASES}
    assert len(bounded) == sum(1 for info in PARAMETERS + WASHOUT_PARAMETERS
                               if info.minimum is not None or info.maximum is not None) > 40
    for info in PARAMETERS + WASHOUT_PARAMETERS + DRIVE_PARAMETERS:
        if info.display_unit:
            assert DISPLAY_UNITS[info.display_unit][0] == info.unit
    degree = DISPLAY_UNITS["deg"][1]
    assert degree * math.pi == pytest.approx(180.0, rel=1e-15)
