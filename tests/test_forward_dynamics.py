"""Forward dynamics and the example controllers: conservation, reproduction, convergence."""

import numpy as np
import pytest

from hexamodel import Platform
from hexamodel.dynamics import legs as leg_dynamics
from hexamodel.dynamics.control import ComputedTorque, PDGravity, tracking_error
from hexamodel.dynamics.forward import integrate, pose_accelerations
from hexamodel.dynamics.friction import friction_power

DEFAULT = Platform.default()


def total_energy(platform, pose, rate):
    return (leg_dynamics.kinetic_energy(platform, pose, rate)
            + leg_dynamics.potential_energy(platform, pose))


def sine_reference(amplitude, omega, phase):
    amplitude, omega, phase = (np.asarray(x, dtype=float) for x in (amplitude, omega, phase))

    def reference(t):
        angle = omega * t + phase
        return (DEFAULT.neutral_pose + amplitude * np.sin(angle),
                amplitude * omega * np.cos(angle), -amplitude * omega**2 * np.sin(angle))

    return reference


def test_pose_accelerations_invert_the_inverse_dynamics():
    rng = np.random.default_rng(10)
    q = DEFAULT.neutral_pose + rng.uniform(-0.1, 0.1, (40, 6))
    qd, qdd = rng.uniform(-0.5, 0.5, (40, 6)), rng.uniform(-5, 5, (40, 6))
    tau = DEFAULT.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(pose_accelerations(DEFAULT, q, qd, tau), qdd, rtol=0, atol=1e-9)


def test_zero_force_without_friction_conserves_energy():
    """With tau = 0 the platform falls with its legs; T + V (all 13 bodies) stays constant."""
    rng = np.random.default_rng(11)
    q0 = DEFAULT.neutral_pose + rng.uniform(-0.05, 0.05, (3, 6))
    qd0 = rng.uniform(-0.3, 0.3, (3, 6))
    result = integrate(DEFAULT, lambda t, q, qd: np.zeros_like(q), q0, qd0, 0.3, 1e-3,
                      friction=False)
    assert result.finite
    energy = total_energy(DEFAULT, result.pose, result.pose_rate)
    kinetic = leg_dynamics.kinetic_energy(DEFAULT, result.pose, result.pose_rate)
    assert np.all(np.ptp(kinetic, axis=0) > 1e3)  # energy really moved between T and V
    np.testing.assert_allclose(energy - energy[0], 0.0, rtol=0, atol=1e-6)


def test_friction_dissipates_exactly_its_power():
    """Legs as linear springs (a conservative force law) with friction on: the loss of
    T + V + spring energy equals the time integral of sum f_i l'_i."""
    stiffness = 3e5
    rest = DEFAULT.inverse_kinematics(DEFAULT.neutral_pose)
    preload = DEFAULT.static_leg_forces()

    def springs(t, q, qd):
        return preload - stiffness * (DEFAULT.inverse_kinematics(q) - rest)

    def spring_energy(q):
        stretch = DEFAULT.inverse_kinematics(q) - rest
        return np.sum(-preload * stretch + 0.5 * stiffness * stretch**2, axis=-1)

    q0 = DEFAULT.neutral_pose + np.array([0.03, -0.02, 0.04, 0.02, -0.03, 0.05])
    dt = 1e-3
    result = integrate(DEFAULT, springs, q0, np.zeros(6), 1.0, dt)
    assert result.finite
    energy = total_energy(DEFAULT, result.pose, result.pose_rate) + spring_energy(result.pose)
    power = friction_power(DEFAULT.actuator,
                           DEFAULT.leg_velocities(result.pose, result.pose_rate))
    # composite Simpson rule over pairs of steps
    pairs = (power[:-2:2] + 4 * power[1:-1:2] + power[2::2]) * dt / 3
    dissipated = np.concatenate([[0.0], np.cumsum(pairs)])
    lost = energy[0] - energy[::2]
    assert lost[-1] > 1e3
    np.testing.assert_allclose(lost, dissipated, rtol=0, atol=1e-5 * lost[-1])


def test_inverse_dynamics_forces_reproduce_their_trajectory():
    """Open loop: drive the plant with the forces the full model says a trajectory needs."""
    reference = sine_reference([[0.1, 0.08, 0.07, 0.1, 0.08, 0.12],
                                [0.05, -0.1, 0.05, -0.06, 0.1, 0.05]],
                               [[3.0, 2.3, 4.1, 2.7, 3.3, 1.9], [1.5, 2.0, 3.0, 4.0, 2.5, 3.5]],
                               [[0.1, 0.5, 0.9, 1.3, 1.7, 2.1], [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]])

    def forces(t, q, qd):
        return DEFAULT.inverse_dynamics(*reference(t))

    q0, qd0, _ = reference(0.0)
    result = integrate(DEFAULT, forces, q0, qd0, 1.0, 1e-3)
    errors = tracking_error(result.time, result.pose, reference)
    assert np.all(errors.max_position < 1e-8) and np.all(errors.max_angle < 1e-8)


def test_open_loop_with_the_seed_model_drifts():
    """Leg mass and friction matter: forces of the massless model do not reproduce it."""
    reference = sine_reference([0.1, 0.08, 0.07, 0.1, 0.08, 0.12],
                               [3.0, 2.3, 4.1, 2.7, 3.3, 1.9], [0.1, 0.5, 0.9, 1.3, 1.7, 2.1])

    def forces(t, q, qd):
        return DEFAULT.inverse_dynamics(*reference(t), legs=False, friction=False)

    q0, qd0, _ = reference(0.0)
    result = integrate(DEFAULT, forces, q0, qd0, 0.5, 1e-3)
    assert tracking_error(result.time, result.pose, reference).max_position > 1e-3


def test_computed_torque_error_follows_the_designed_second_order_response():
    """With the exact model, e'' + 2 w e' + w^2 e = 0: e(t) = e0 (1 + w t) exp(-w t)."""
    reference = sine_reference([0.1, 0.08, 0.07, 0.1, 0.08, 0.12],
                               [3.0, 2.3, 4.1, 2.7, 3.3, 1.9], [0.1, 0.5, 0.9, 1.3, 1.7, 2.1])
    controller = ComputedTorque(DEFAULT, reference, bandwidth=15.0, damping=1.0)
    offset = np.array([0.01, -0.01, 0.005, 0.01, -0.005, 0.01])
    q0, qd0, _ = reference(0.0)
    result = integrate(DEFAULT, controller, q0 + offset, qd0, 1.0, 1e-3)
    error = tracking_error(result.time, result.pose, reference).error
    t = result.time[:, None]
    expected = offset * (1 + 15.0 * t) * np.exp(-15.0 * t)
    np.testing.assert_allclose(error, expected, rtol=0, atol=1e-8)


def test_pd_with_gravity_compensation_settles_on_a_static_target():
    target = DEFAULT.neutral_pose + np.array([0.05, 0.0, -0.05, 0.0, 0.03, 0.0])

    def reference(t):
        return target, np.zeros(6), np.zeros(6)

    controller = PDGravity(DEFAULT, reference)
    # 1 s at 2 ms: settled to 6e-11 m and 3e-9 m/s (1.5 s at 1 ms: 2e-15, 4e-14); without the
    # gravity compensation the pose would stay off by the weight over the stiffness.
    result = integrate(DEFAULT, controller, DEFAULT.neutral_pose, np.zeros(6), 1.0, 2e-3)
    final = result.pose[-1] - target
    assert np.max(np.abs(final)) < 1e-6
    assert np.max(np.abs(result.pose_rate[-1])) < 1e-5


def test_batch_of_runs_equals_separate_runs():
    rng = np.random.default_rng(12)
    q0 = DEFAULT.neutral_pose + rng.uniform(-0.05, 0.05, (3, 6))
    qd0 = rng.uniform(-0.2, 0.2, (3, 6))

    def forces(t, q, qd):
        return DEFAULT.static_leg_forces(q) * (1 + 0.1 * np.sin(5 * t))

    batch = integrate(DEFAULT, forces, q0, qd0, 0.2, 2e-3)
    for k in range(3):
        single = integrate(DEFAULT, forces, q0[k], qd0[k], 0.2, 2e-3)
        np.testing.assert_allclose(batch.pose[:, k], single.pose, rtol=0, atol=1e-12)


def test_simulate_refuses_bad_steps():
    with pytest.raises(ValueError, match="dt"):
        integrate(DEFAULT, lambda t, q, qd: q * 0, DEFAULT.neutral_pose, np.zeros(6), 1.0, 0.0)
    with pytest.raises(ValueError, match="bandwidth"):
        ComputedTorque(DEFAULT, lambda t: None, bandwidth=-1.0)


@pytest.mark.parametrize(("method", "order"), [("rk4", 4), ("semi_implicit_euler", 1)])
def test_methods_converge_at_their_order(method, order):
    """Halving dt divides the error of reproducing a trajectory by about 2**order."""
    reference = sine_reference([0.1, 0.08, 0.07, 0.1, 0.08, 0.12],
                               [6.0, 4.6, 8.2, 5.4, 6.6, 3.8], [0.1, 0.5, 0.9, 1.3, 1.7, 2.1])

    def forces(t, q, qd):
        return DEFAULT.inverse_dynamics(*reference(t))

    q0, qd0, _ = reference(0.0)
    errors = []
    for dt in (0.02, 0.01):
        result = integrate(DEFAULT, forces, q0, qd0, 0.4, dt, method=method)
        errors.append(np.max(np.abs(result.pose[-1] - reference(0.4)[0])))
    ratio = errors[0] / errors[1]
    assert 2**order * 0.7 < ratio < 2**order * 1.4, ratio


def test_semi_implicit_euler_keeps_the_energy_of_a_conservative_system_bounded():
    stiffness = 3e5
    rest = DEFAULT.inverse_kinematics(DEFAULT.neutral_pose)
    preload = DEFAULT.static_leg_forces()

    def springs(t, q, qd):
        return preload - stiffness * (DEFAULT.inverse_kinematics(q) - rest)

    def energy(q, qd):
        stretch = DEFAULT.inverse_kinematics(q) - rest
        return total_energy(DEFAULT, q, qd) + np.sum(
            -preload * stretch + 0.5 * stiffness * stretch**2, axis=-1)

    q0 = DEFAULT.neutral_pose + np.array([0.03, -0.02, 0.04, 0.02, -0.03, 0.05])
    result = integrate(DEFAULT, springs, q0, np.zeros(6), 3.0, 1e-3, friction=False,
                      method="semi_implicit_euler")
    e = energy(result.pose, result.pose_rate)
    swing = np.ptp(leg_dynamics.kinetic_energy(DEFAULT, result.pose, result.pose_rate))
    first, last = np.ptp(e[:1000]), np.ptp(e[-1000:])
    assert np.ptp(e) < 0.05 * swing  # a small oscillation (O(dt) for a first-order method)
    assert last < 1.5 * first  # that does not grow
    assert abs(np.mean(e[-1000:]) - np.mean(e[:1000])) < 0.2 * first  # nor drift
