"""HexaPlatform's motion-cueing mode (input_mode 1), exercised on the slave class directly."""

from __future__ import annotations

import numpy as np
import pytest

from hexamodel import MotionCueing, Platform, WashoutParameters

pytest.importorskip("pythonfmu")
from pythonfmu.enums import Fmi2Status  # noqa: E402

AIRCRAFT = ("f_x", "f_y", "f_z", "p", "q", "r")
AXES = ("x", "y", "z", "roll", "pitch", "yaw")


def make(slave_class, **parameters):
    slave = slave_class(instance_name="test")
    by_name = {v.name: v for v in slave.vars.values()}
    for name, value in parameters.items():
        by_name[name].setter(value)
    return slave, by_name


def errors(slave):
    return [m.msg for m in slave.log_queue if m.status == Fmi2Status.error]


def test_aircraft_mode_is_the_library_s_cueing(slave_class):
    slave, by_name = make(slave_class, input_mode=1, **{"washout.gain_x": 0.8,
                                                        "washout.tilt_limit": 0.2})
    slave.exit_initialization_mode()
    platform = Platform.default()
    assert [by_name[f"command.{a}"].getter() for a in AXES] == [0.0] * 6
    assert by_name["cue.f_z"].getter() == pytest.approx(-platform.gravity)
    parameters = WashoutParameters(gain_x=0.8, tilt_limit=0.2)
    rng = np.random.default_rng(4)
    n, h = 60, 0.02
    inputs = np.column_stack([rng.normal(0, 2, (n, 3)) + [0, 0, -9.8],
                              rng.normal(0, 0.2, (n, 3))])
    library = MotionCueing(platform, parameters, dt=h).run(inputs[:, :3], inputs[:, 3:])
    for k in range(n):
        for name, value in zip(AIRCRAFT, inputs[k], strict=True):
            by_name[f"aircraft.{name}"].setter(float(value))
        assert slave.do_step(k * h, h) is True
        np.testing.assert_allclose([by_name[f"command.{a}"].getter() for a in AXES],
                                   library.pose[k], atol=1e-13)
        np.testing.assert_allclose([by_name[f"cue.{n}"].getter() for n in AIRCRAFT],
                                   np.hstack([library.cue_specific_force[k],
                                              library.cue_angular_rate[k]]), atol=1e-12)
        assert by_name["cueing.limited"].getter() == bool(library.limited[k])
    assert errors(slave) == []


def test_a_bad_input_mode_or_washout_parameter_fails_initialisation(slave_class):
    for parameters, expected in (({"input_mode": 2}, "input_mode"),
                                 ({"input_mode": 1, "washout.tilt_damping": 0.5},
                                  "washout.tilt_damping")):
        slave, _ = make(slave_class, **parameters)
        slave.exit_initialization_mode()
        assert any(expected in message for message in errors(slave))
        assert slave.do_step(0.0, 0.01) is False


def test_a_nan_aircraft_input_fails_the_step_naming_it(slave_class):
    slave, by_name = make(slave_class, input_mode=1)
    slave.exit_initialization_mode()
    by_name["aircraft.q"].setter(float("nan"))
    assert slave.do_step(0.0, 0.01) is False
    assert any("aircraft.q = nan" in m and "t = 0.0 s" in m for m in errors(slave))


def test_washout_parameters_are_fixed_after_initialisation(slave_class):
    slave, by_name = make(slave_class, input_mode=1)
    slave.exit_initialization_mode()
    by_name["washout.gain_x"].setter(0.9)
    assert by_name["washout.gain_x"].getter() == WashoutParameters().gain_x
    assert slave.do_step(0.0, 0.01) is False
