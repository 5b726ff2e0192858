"""The classical washout: analytic responses, frequency response, exactness, step = batch."""

import dataclasses
import math

import numpy as np
import pytest

from hexamodel import MotionCueing, WashoutFilter, WashoutParameters
from hexamodel.cueing.discretisation import expm, first_order_hold

G = 9.80665
REST = np.array([0.0, 0.0, -G])
DEFAULT = WashoutParameters()


def constant_input(n, force=REST, rate=(0.0, 0.0, 0.0)):
    return np.tile(np.asarray(force, float), (n, 1)), np.tile(np.asarray(rate, float), (n, 1))


def test_zero_input_keeps_the_platform_at_neutral(platform):
    force, rate = constant_input(500)
    result = MotionCueing(platform, dt=0.01).run(force, rate)
    for array in (result.pose, result.velocity, result.acceleration):
        assert np.all(array == 0.0)
    assert not result.limited.any()
    np.testing.assert_allclose(result.cue_specific_force, np.tile(REST, (500, 1)), atol=1e-12)
    np.testing.assert_allclose(result.cue_angular_rate, 0, atol=1e-15)


@pytest.mark.parametrize("surge", [3.0, -2.0])
def test_sustained_longitudinal_force_becomes_tilt_at_the_rate_limit(platform, surge):
    dt, n = 0.01, 4000
    force, rate = constant_input(n, REST + [surge, 0, 0])
    result = MotionCueing(platform, dt=dt).run(force, rate)
    pitch = result.pose[:, 4]
    expected = math.asin(DEFAULT.gain_x * abs(surge) / G)
    # Forward specific force (pushed back into the seat): nose up, which is platform pitch < 0,
    # so that gravity pulls the pilot back; braking: nose down.
    aero_pitch = -pitch
    assert np.sign(aero_pitch[-1]) == np.sign(surge)
    assert abs(aero_pitch[-1]) == pytest.approx(expected, rel=1e-6)
    # Never faster than the rate limit; so it takes at least angle / limit to get there.
    rate_limit = DEFAULT.tilt_rate_limit
    assert np.max(np.abs(result.velocity[:, 4])) <= rate_limit * (1 + 1e-9)
    assert np.max(np.abs(np.diff(pitch))) <= rate_limit * dt * (1 + 1e-9)
    reached = np.argmax(np.abs(aero_pitch) >= 0.99 * expected) * dt
    assert reached >= 0.99 * expected / rate_limit
    # Surge moved the sustained-force way first, then washed back to neutral.
    assert np.sign(result.pose[np.argmax(np.abs(result.pose[:, 0])), 0]) == np.sign(surge)
    assert abs(result.pose[-1, 0]) < 1e-4 and abs(result.velocity[-1, 0]) < 1e-4
    # The pilot ends up feeling the scaled force, from gravity alone.
    np.testing.assert_allclose(result.cue_specific_force[-1, 0],
                               DEFAULT.gain_x * surge, rtol=1e-4)


def test_sustained_lateral_force_rolls_so_gravity_pushes_the_same_way(platform):
    # Specific force toward the right wing (accelerating to the right): the seat must push
    # the pilot right, so gravity must pull toward the left wing: left wing down, which is a
    # negative roll in both conventions (roll is not negated).
    force, rate = constant_input(4000, REST + [0, 2.0, 0])
    result = MotionCueing(platform, dt=0.01).run(force, rate)
    assert result.pose[-1, 3] < 0
    assert -math.sin(result.pose[-1, 3]) == pytest.approx(DEFAULT.gain_y * 2.0 / G, rel=1e-6)
    np.testing.assert_allclose(result.cue_specific_force[-1, 1], DEFAULT.gain_y * 2.0,
                               rtol=1e-4)
    assert abs(result.pose[-1, 1]) < 1e-4


def test_tilt_stops_at_the_tilt_limit(platform):
    force, rate = constant_input(8000, REST + [8.0, 0, 0])  # asks for 24 deg of tilt
    result = MotionCueing(platform, dt=0.01).run(force, rate)
    assert -result.pose[-1, 4] == pytest.approx(DEFAULT.tilt_limit, rel=1e-9)


UNIT_GAINS = dataclasses.replace(DEFAULT, gain_x=1.0, gain_y=1.0, gain_z=1.0)


def _felt_horizontal(roll, pitch):
    """The specific force a cab at rest at ``roll, pitch`` (yaw 0) feels from gravity alone,
    x and y in aircraft body axes: ``R^T (0, 0, g)`` with ``R = Ry(pitch) Rx(roll)`` in the
    platform frame (Z up, Y left), then y negated (written out, independent of the library)."""
    platform_x = -G * math.sin(pitch)
    platform_y = G * math.sin(roll) * math.cos(pitch)
    return np.array([platform_x, -platform_y])


def _steady_tilt(aircraft_force, parameters=UNIT_GAINS):
    force, rate = constant_input(6000, REST + [*aircraft_force, 0.0])  # 60 s at 100 Hz
    out = WashoutFilter(parameters, dt=0.01, gravity=G).run(force, rate)
    roll, pitch = out.pose[-1, 3], out.pose[-1, 4]
    assert np.all(np.abs(out.velocity[-100:, 3:5]) < 1e-12)  # settled
    return roll, pitch


def test_the_tilt_limit_bounds_the_combined_tilt_keeping_its_direction():
    # (5, 5) m/s^2 asks for asin(5 sqrt(2) / g) = 46 deg of combined tilt, 10 deg allowed: the
    # cab tilts by exactly the limit, diagonally (a per-axis clip would give 10 deg of roll
    # and 10 deg of pitch, 14.1 deg combined).
    roll, pitch = _steady_tilt([5.0, 5.0])
    combined = math.acos(math.cos(roll) * math.cos(pitch))
    assert combined == pytest.approx(UNIT_GAINS.tilt_limit, rel=1e-12)
    felt = _felt_horizontal(roll, pitch)
    assert math.degrees(math.atan2(felt[1], felt[0])) == pytest.approx(45.0, abs=1e-9)
    assert math.hypot(*felt) == pytest.approx(G * math.sin(UNIT_GAINS.tilt_limit), rel=1e-12)


@pytest.mark.parametrize("aircraft_force", [[1.0, -0.7], [-0.4, 1.2], [1.6, 0.3]])
def test_a_force_within_the_tilt_limit_is_reproduced_in_both_axes(aircraft_force):
    # inside g sin(10 deg) = 1.70 m/s^2: felt = scaled aircraft force (gains 1), to 1e-9
    assert math.hypot(*aircraft_force) < G * math.sin(UNIT_GAINS.tilt_limit)
    felt = _felt_horizontal(*_steady_tilt(aircraft_force))
    np.testing.assert_allclose(felt, aircraft_force, rtol=0, atol=1e-9)


def test_no_gravity_gives_no_tilt():
    force, rate = constant_input(200, [5.0, 5.0, 0.0])
    out = WashoutFilter(UNIT_GAINS, dt=0.01, gravity=0.0).run(force, rate)
    assert np.all(out.pose[:, 3:5] == 0.0)


def test_yaw_rate_step_gives_a_yaw_that_washes_out(platform):
    dt, n, r = 0.01, 3000, 0.3
    force, rate = constant_input(n, rate=(0, 0, r))  # nose right
    rate[0] = 0.0  # at rest at t = 0, the rate ramps to r over the first step
    result = MotionCueing(platform, dt=dt).run(force, rate)
    yaw = result.pose[:, 5]
    # Platform yaw is the negative of the aircraft's: the nose swings right first ...
    peak = np.argmax(np.abs(yaw))
    assert yaw[peak] < 0 and peak * dt < 5
    # ... then the yaw washes out while the rate input stays on (2nd-order high-pass).
    assert abs(yaw[-1]) < 1e-3 * abs(yaw[peak])
    assert result.cue_angular_rate[1, 2] == pytest.approx(DEFAULT.gain_yaw * r, rel=0.05)
    # Analytic: a critically damped 2nd-order high-pass then an integrator answers a step
    # with -K r t exp(-w t); the ramp over [0, dt] averages that over one step.
    w = DEFAULT.break_yaw
    t = np.arange(n) * dt

    def primitive(s):  # integral of s exp(-w s) from 0
        s = np.maximum(s, 0.0)
        return (1 - np.exp(-w * s) * (w * s + 1)) / w**2

    expected = -DEFAULT.gain_yaw * r * (primitive(t) - primitive(t - dt)) / dt
    np.testing.assert_allclose(yaw, expected, atol=1e-12)


def sinusoid_response(parameters, omega, dt, inject, read, settle=30.0):
    """Complex gain of the filter between an input channel and an output, measured; of each
    output column where ``read`` gives several (one run for every output of one input)."""
    periods = max(2 * 2 * np.pi / omega, 3.0)
    n = int(round((settle + periods) / dt))
    t = np.arange(n) * dt
    force, rate = constant_input(n)
    inject(force, rate, np.sin(omega * t))
    output = read(WashoutFilter(parameters, dt=dt).run(force, rate))
    window = t >= settle
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones(n)])[window]
    (b, a, _), *_ = np.linalg.lstsq(basis, output[window], rcond=None)
    return b + 1j * a


def hp2(s, w, zeta):
    return s**2 / (s**2 + 2 * zeta * w * s + w**2)


def lp2(s, w, zeta):
    return w**2 / (s**2 + 2 * zeta * w * s + w**2)


DT = 0.01  # a 100 Hz motion-control rate
OMEGAS = np.geomspace(0.3, np.pi / (2 * DT), 9)  # up to half the Nyquist frequency


@pytest.mark.parametrize("omega", OMEGAS)
def test_frequency_response_of_the_high_passes_within_one_percent(omega):
    p = DEFAULT
    s = 1j * omega

    def inject_forces(force, rate, signal):
        force[:, 0] += signal
        force[:, 1] += 0.5 * signal
        force[:, 2] += signal

    def inject_rates(force, rate, signal):
        rate[:, 0] += signal
        rate[:, 2] += signal

    # Specific force to platform acceleration: K s^2/(s^2+2 zeta w s+w^2) s/(s+w_r); aircraft
    # x is platform x, aircraft y and z are the negatives of the platform's. One run drives
    # the three force channels, each axis read from it.
    accelerations = sinusoid_response(p, omega, DT, inject_forces,
                                      lambda out: out.acceleration[:, :3])
    for axis, sign, amplitude in ((0, 1, 1.0), (1, -1, 0.5), (2, -1, 1.0)):
        name = "xyz"[axis]
        w, zeta, wr = (getattr(p, f"{k}_{name}") for k in ("break", "damping", "return"))
        expected = sign * amplitude * getattr(p, f"gain_{name}") * hp2(s, w, zeta) * s / (s + wr)
        measured = accelerations[axis]
        assert abs(measured - expected) <= 0.01 * abs(expected), name
    # Body rate to platform Euler rate: K s^2/(s^2+2 zeta w s+w^2), sign as above.
    rates = sinusoid_response(p, omega, DT, inject_rates, lambda out: out.velocity[:, 3:])
    for axis, sign in ((3, 1), (5, -1)):
        name = ("roll", "pitch", "yaw")[axis - 3]
        w, zeta = getattr(p, f"break_{name}"), getattr(p, f"damping_{name}")
        expected = sign * getattr(p, f"gain_{name}") * hp2(s, w, zeta)
        measured = rates[axis - 3]
        assert abs(measured - expected) <= 0.01 * abs(expected), name


@pytest.mark.parametrize("omega", OMEGAS)
def test_frequency_response_of_the_tilt_low_pass_within_one_percent(omega):
    # Small input (asin is linear) and no active rate limit: the tilt channel is the low-pass
    # of -K f_x / g; a low-pass's error is measured against its steady-state gain.
    p = dataclasses.replace(DEFAULT, tilt_rate_limit=100.0)
    amplitude = 0.01

    def inject(force, rate, signal):
        force[:, 0] += amplitude * signal

    measured = sinusoid_response(p, omega, DT, inject, lambda out: out.pose[:, 4])
    gain = -p.gain_x * amplitude / G
    expected = gain * lp2(1j * omega, p.tilt_break, p.tilt_damping)
    assert abs(measured - expected) <= 0.01 * abs(gain)


def test_discretisation_is_exact_for_inputs_linear_between_samples():
    # The state at a coarse sample equals a fine run's on the linearly interpolated input:
    # the first-order hold is exact, so the step size does not matter (linear channels).
    rng = np.random.default_rng(11)
    coarse, ratio, n = 0.1, 50, 60
    force = REST + rng.normal(0, 1.5, (n, 3))
    rate = rng.normal(0, 0.2, (n, 3))
    force[0], rate[0] = REST, 0.0  # the filter starts at rest one step before its first sample
    parameters = dataclasses.replace(DEFAULT, gain_x=0.0, gain_y=0.0)  # tilt off
    slow = WashoutFilter(parameters, dt=coarse).run(force, rate)
    t, fine_t = np.arange(n) * coarse, np.arange((n - 1) * ratio + 1) * coarse / ratio

    def interpolate(a):
        return np.column_stack([np.interp(fine_t, t, a[:, i]) for i in range(3)])

    fast = WashoutFilter(parameters, dt=coarse / ratio).run(interpolate(force),
                                                            interpolate(rate))
    np.testing.assert_allclose(fast.pose[::ratio], slow.pose, atol=1e-10)
    np.testing.assert_allclose(fast.velocity[::ratio], slow.velocity, atol=1e-10)
    np.testing.assert_allclose(fast.acceleration[::ratio, :3], slow.acceleration[:, :3],
                               atol=1e-9)


@pytest.mark.parametrize("dt", [1e-4, 0.05, 0.5, 5.0, 60.0])
def test_stable_and_right_at_any_step(dt):
    n = max(200, int(600 / dt)) if dt >= 0.05 else 2000
    force, rate = constant_input(n, REST + [2.0, -1.0, 1.5], (0.2, -0.1, 0.3))
    out = WashoutFilter(dt=dt).run(force, rate)
    assert np.all(np.isfinite(out.pose)) and np.all(np.abs(out.pose) < 1.0)
    if dt >= 0.05:  # long enough to settle: translation and rotation back at neutral
        np.testing.assert_allclose(out.pose[-1, [0, 1, 2, 5]], 0, atol=1e-6)
        assert -out.pose[-1, 4] == pytest.approx(math.asin(0.5 * 2.0 / G), rel=1e-6)


def test_step_by_step_equals_batch_also_when_the_step_changes(platform):
    rng = np.random.default_rng(5)
    n = 400
    t = np.arange(n) * 0.01
    force = REST + np.column_stack([3 * np.sin(1.3 * t), 2 * np.sin(0.7 * t + 1),
                                    4 * np.sin(2.1 * t)]) + rng.normal(0, 0.3, (n, 3))
    rate = np.column_stack([0.4 * np.sin(0.9 * t), 0.3 * np.cos(1.7 * t), 0.5 * np.sin(t)])
    batch = MotionCueing(platform, dt=0.01).run(force, rate)
    stepper = MotionCueing(platform, dt=0.01)
    steps = [stepper.step(force[k], rate[k]) for k in range(n)]
    for name in ("pose", "velocity", "acceleration", "scale", "cue_specific_force",
                 "cue_angular_rate"):
        np.testing.assert_allclose(np.array([getattr(s, name) for s in steps]),
                                   getattr(batch, name), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal([s.limited for s in steps], batch.limited)
    # Changing the step mid-way: two batches equal stepping with the new dt.
    a = WashoutFilter(dt=0.01)
    first, second = a.run(force[:200], rate[:200]), None
    a.dt = 0.02
    second = a.run(force[200:], rate[200:])
    b = WashoutFilter(dt=0.01)
    out = [b.step(force[k], rate[k], dt=0.01 if k < 200 else 0.02) for k in range(n)]
    np.testing.assert_allclose(np.array([o.pose for o in out]),
                               np.vstack([first.pose, second.pose]), rtol=1e-12, atol=1e-14)


def test_matrix_exponential_and_hold_against_closed_forms():
    rng = np.random.default_rng(2)
    for scale in (0.01, 1.0, 30.0):
        M = rng.normal(size=(7, 7)) * scale / 3 - np.eye(7) * scale  # stable, as the washout's
        values, vectors = np.linalg.eig(M)  # diagonalisable (distinct eigenvalues)
        expected = (vectors * np.exp(values)) @ np.linalg.inv(vectors)
        np.testing.assert_allclose(expm(M), expected.real, rtol=1e-9, atol=1e-13)
    # A critically damped second-order system: exp(A t) = e^{-w t} [[1 + w t, t],
    # [-w^2 t, 1 - w t]] (a repeated eigenvalue, which no eigendecomposition covers).
    w, h = 2.0, 0.3
    A = np.array([[0.0, 1.0], [-w * w, -2 * w]])
    B = np.array([[0.0], [w * w]])
    Phi, Gamma0, Gamma1 = first_order_hold(A, B, h)
    closed = np.exp(-w * h) * np.array([[1 + w * h, h], [-w * w * h, 1 - w * h]])
    np.testing.assert_allclose(Phi, closed, rtol=1e-12)
    # Gamma0 = A^-1 (Phi - I) B and Gamma1 = A^-1 (Gamma0 / h - B) for invertible A.
    np.testing.assert_allclose(Gamma0, np.linalg.solve(A, (Phi - np.eye(2)) @ B), rtol=1e-12)
    np.testing.assert_allclose(Gamma1, np.linalg.solve(A, Gamma0 / h - B), rtol=1e-12)


@pytest.mark.parametrize(
    "change, message",
    [({"break_x": 0.0}, "washout.break_x"), ({"gain_yaw": -1}, "washout.gain_yaw"),
     ({"tilt_damping": 0.7}, "washout.tilt_damping"), ({"tilt_limit": 2.0}, "tilt_limit"),
     ({"pilot_z": float("nan")}, "washout.pilot_z"), ({"surge_gain": 1}, "unknown")],
)
def test_bad_parameters_are_refused_by_name(change, message):
    with pytest.raises(ValueError, match=message):
        WashoutParameters.from_parameters(change)


def test_parameters_round_trip_by_name():
    p = WashoutParameters.from_parameters({"washout.gain_x": 0.7, "tilt_limit": 0.1})
    assert p.gain_x == 0.7 and p.tilt_limit == 0.1
    assert WashoutParameters.from_parameters(p.parameters()) == p
    assert set(p.parameters()) == set(WashoutParameters.names())


def test_washout_table_in_a_platform_file(tmp_path, platform):
    path = tmp_path / "sim.toml"
    p = dataclasses.replace(DEFAULT, gain_z=0.3, tilt_limit=0.15)
    platform.to_file(path)
    path.write_text(path.read_text() + "\n" + p.to_toml())
    assert WashoutParameters.from_file(path) == p
    assert type(platform).from_file(path) == platform
    path.write_text(path.read_text().replace("gain_z", "gain_w"))
    with pytest.raises(ValueError, match="washout.gain_w"):
        type(platform).from_file(path)


def test_every_parameter_has_a_unit_and_a_description():
    from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS

    assert tuple(info.name for info in WASHOUT_PARAMETERS) == WashoutParameters.names()
    assert all(info.unit and info.description for info in WASHOUT_PARAMETERS)
