"""The electromechanical drive: its parameters, the platform file, and its duty along a motion.

Checked against the power balance (electrical = leg + rotor kinetic + copper + transmission
loss, the loss computed here from the efficiency's definition), an analytic case of constant
acceleration, the static hover, and the summary's and the command's sizing verdict.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from hexamodel import Drive, Platform, manoeuvre, simulate
from hexamodel.dynamics.drives import drive_response, drive_sizing
from hexamodel.model.drive import DRIVE_PARAMETERS

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "drive.toml"


def drive_platform() -> Platform:
    return dataclasses.replace(Platform.default(), drive=Drive.electric_1500kg())


# -- parameters and the platform file ------------------------------------------------------


def test_default_platform_has_no_drive_and_its_parameters_are_unchanged():
    platform = Platform.default()
    assert platform.drive is None
    assert not any(key.startswith("drive.") for key in platform.parameters())


def test_platform_file_round_trip_is_exact(tmp_path):
    platform = drive_platform().replace(**{"drive.lead": 0.0123456789, "drive.gear_ratio": 2.5})
    path = tmp_path / "p.toml"
    platform.to_file(path)
    assert "[drive]" in path.read_text()
    loaded = Platform.from_file(path)
    assert loaded == platform
    assert loaded.drive.lead == 0.0123456789


def test_example_file_is_the_documented_estimate():
    assert Platform.from_file(EXAMPLE).drive == Drive.electric_1500kg()


def test_parameter_table_names_every_field():
    names = {info.name.split(".", 1)[1] for info in DRIVE_PARAMETERS}
    assert names == {field.name for field in dataclasses.fields(Drive)}


@pytest.mark.parametrize(("name", "value", "why"), [
    ("lead", 0.0, "positive"),
    ("lead", float("nan"), "finite"),
    ("screw_efficiency", 1.2, r"\(0, 1\]"),
    ("motor_efficiency", 0.0, r"\(0, 1\]"),
    ("gear_ratio", -1.0, "positive"),
    ("motor_inertia", -1e-3, "negative"),
    ("screw_inertia", "big", "number"),
    ("torque_constant", 0.0, "positive"),
    ("winding_resistance", -0.1, "negative"),
    ("continuous_torque", 0.0, "positive"),
    ("peak_torque", 10.0, "below drive.continuous_torque"),
    ("max_speed", -5.0, "positive"),
    ("max_current", True, "number"),
])
def test_bad_values_are_refused_by_name(name, value, why):
    values = dataclasses.asdict(Drive.electric_1500kg())
    values[name] = value
    with pytest.raises(ValueError, match=rf"drive\.{name}.*{why}"):
        Drive(**values)


def test_file_refusals_name_the_file_and_the_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[drive]\nlead = 0.02\n")
    with pytest.raises(ValueError, match=r"bad\.toml.*drive\.torque_constant.*missing"):
        Platform.from_file(path)
    path.write_text(EXAMPLE.read_text() + "colour = 1\n")
    with pytest.raises(ValueError, match=r"unknown parameter.*drive\.colour"):
        Platform.from_file(path)
    path.write_text(EXAMPLE.read_text().replace("lead = 0.02", "lead = -0.02"))
    with pytest.raises(ValueError, match=r"bad\.toml: drive\.lead must be positive"):
        Platform.from_file(path)


# -- along a motion ------------------------------------------------------------------------


@pytest.mark.parametrize("gear_ratio", [1.0, 2.5])
def test_constant_acceleration_analytic(gear_ratio):
    """A leg pushing a constant force F while accelerating at a from rest: every quantity in
    closed form. A gear ratio N other than 1 tells apart where N and N^2 belong (the speed
    scales with N, the screw's inertia seen by the motor with 1 / N^2)."""
    drive = dataclasses.replace(Drive.electric_1500kg(), gear_ratio=gear_ratio,
                                screw_inertia=2.0e-3)
    a, force, duration = 2.0, 5000.0, 0.5
    t = np.linspace(0.0, duration, 501)
    v = np.broadcast_to((a * t)[:, None], (t.size, 6))
    response = drive_response(drive, np.full((t.size, 6), force), v, np.full((t.size, 6), a))
    k = 2 * np.pi * drive.gear_ratio / drive.lead
    eta = drive.screw_efficiency * drive.motor_efficiency
    inertia = drive.motor_inertia + drive.screw_inertia / drive.gear_ratio**2
    torque = inertia * k * a + force / (k * eta)
    current = torque / drive.torque_constant
    np.testing.assert_allclose(response.speed, k * v, rtol=1e-14)
    np.testing.assert_allclose(response.torque, torque, rtol=1e-14)
    np.testing.assert_allclose(response.current, current, rtol=1e-14)
    np.testing.assert_allclose(response.electrical_power,
                               torque * k * v + drive.winding_resistance * current**2, rtol=1e-13)
    sizing = drive_sizing(drive, t, response)
    np.testing.assert_allclose(sizing.rms_torque, torque, rtol=1e-13)
    np.testing.assert_allclose(sizing.peak_speed, k * a * duration, rtol=1e-14)
    # Energy: the work on the leg, the rotor's kinetic energy, the losses (six legs).
    energy = 6 * (torque * k * a * duration**2 / 2
                  + drive.winding_resistance * current**2 * duration)
    np.testing.assert_allclose(sizing.electrical_energy, energy, rtol=1e-12)
    kinetic = 0.5 * inertia * (k * a * duration) ** 2
    work = force * a * duration**2 / 2
    np.testing.assert_allclose(
        sizing.electrical_energy,
        6 * (work + kinetic + work * (1 / eta - 1)
             + drive.winding_resistance * current**2 * duration), rtol=1e-12)


def test_generating_multiplies_by_the_efficiency():
    drive = Drive.electric_1500kg()
    k, eta = drive.ratio, drive.efficiency
    force = np.array([[3000.0, 3000.0, -3000.0, -3000.0, 3000.0, 0.0]])
    velocity = np.array([[0.2, -0.2, 0.2, -0.2, 0.0, 0.3]])
    response = drive_response(drive, force, velocity, np.zeros((1, 6)))
    expected = np.array([3000 / (k * eta), 3000 * eta / k, -3000 * eta / k,
                         -3000 / (k * eta), 3000 / (k * eta), 0.0])
    np.testing.assert_allclose(response.torque[0], expected, rtol=1e-14)
    assert np.all(response.efficiency_loss >= 0.0)
    # Back-driven legs (2 and 3) feed power back when the copper loss is smaller.
    assert np.all(response.regenerated_power[0, [1, 2]] > 0.0)
    assert np.all(response.regenerated_power[0, [0, 3, 4, 5]] == 0.0)


def test_power_balance_along_a_manoeuvre():
    """P_el = F l' + d/dt(J w²/2) + P_eta + R i², each term computed independently; and the
    energies over the whole manoeuvre."""
    platform = drive_platform()
    drive = platform.drive
    result = simulate(platform, manoeuvre("hover_sequence", platform, sample_rate=200.0))
    response = drive_response(drive, result.forces, result.velocities, result.accelerations)
    k, eta, inertia = drive.ratio, drive.efficiency, drive.rotor_inertia
    leg = result.forces * result.velocities
    loss = np.where(leg >= 0, leg * (1 / eta - 1), -leg * (1 - eta))
    copper = drive.winding_resistance * (response.torque / drive.torque_constant) ** 2
    kinetic_rate = inertia * (k * result.velocities) * (k * result.accelerations)
    np.testing.assert_allclose(response.electrical_power, leg + kinetic_rate + loss + copper,
                               rtol=1e-9, atol=1e-9)
    # Over the manoeuvre (starting and ending at rest), the rotor's kinetic energy returns.
    kinetic = 0.5 * inertia * (k * result.velocities) ** 2
    np.testing.assert_allclose(kinetic[[0, -1]], 0.0, atol=1e-9)
    sizing = drive_sizing(drive, result.time, response)

    def integral(values):
        return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(result.time)[:, None]))

    total = integral(leg) + sizing.efficiency_energy + sizing.copper_energy
    np.testing.assert_allclose(sizing.electrical_energy, total, rtol=1e-3)


def test_static_hover_torque():
    platform = drive_platform()
    drive = platform.drive
    forces = platform.static_leg_forces()
    response = drive_response(drive, forces, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(response.torque, forces / (drive.ratio * drive.efficiency),
                               rtol=1e-14)
    np.testing.assert_allclose(response.electrical_power,
                               drive.winding_resistance * response.current**2, rtol=1e-14)


def test_summary_carries_the_verdict():
    platform = drive_platform()
    trajectory = manoeuvre("cyclic_roll_doublet", platform)
    summary = simulate(platform, trajectory).summary()
    assert summary.drive is not None and summary.drive.sized
    assert "drive sized" in summary.to_text()
    assert simulate(Platform.default(), trajectory).summary().drive is None
    small = platform.replace(**{"drive.continuous_torque": 5.0, "drive.peak_torque": 5.0})
    weak = simulate(small, trajectory).summary()
    assert weak.feasible and not weak.drive.sized
    assert "RMS torque > continuous_torque" in weak.drive.to_text()
    assert "peak torque > peak_torque" in weak.drive.to_text()


def test_simulate_command_prints_the_drive_and_strict_fails_an_undersized_one(tmp_path,
                                                                              capsys):
    """The command by main() in this process (the subprocess it ran in had no PATH, hence no
    compiler: the numpy core, 8 s instead of 1 s a run)."""
    from hexamodel.cli import main

    def run(config):
        status = main(["simulate", "--config", str(config), "--trajectory", "pedal_turn",
                       "--strict"])
        return status, capsys.readouterr()

    status, good = run(EXAMPLE)
    assert status == 0, good.err
    assert "drive sized" in good.out
    weak = tmp_path / "weak.toml"
    weak.write_text(EXAMPLE.read_text().replace("max_current = 40.0", "max_current = 1.0"))
    status, bad = run(weak)
    assert status == 1
    assert "drive NOT sized: current > max_current" in bad.out
