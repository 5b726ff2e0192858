"""Kinematics: closed-form IK, the Jacobian, leg rates, forward kinematics, conditioning."""

import numpy as np
import pytest
from conftest import random_states, relative_poses
from hypothesis import given, settings

from hexamodel import ConvergenceError, JointGeometry, Platform
from hexamodel.kinematics import legs as kin


def test_default_joints_lie_where_conventions_put_them(platform):
    # Base joints on a 1.6 m circle at +-50 deg about 0, 120, -120; platform on 1.1 m at +-10.
    base_angles = np.degrees(np.arctan2(platform.base_joints[:, 1], platform.base_joints[:, 0]))
    top_angles = np.degrees(
        np.arctan2(platform.platform_joints[:, 1], platform.platform_joints[:, 0])
    )
    np.testing.assert_allclose(np.hypot(*platform.base_joints[:, :2].T), 1.6)
    np.testing.assert_allclose(np.hypot(*platform.platform_joints[:, :2].T), 1.1)
    np.testing.assert_allclose(base_angles, [-50, 50, 70, 170, -170, -70], atol=1e-12)
    np.testing.assert_allclose(top_angles, [-10, 10, 110, 130, -130, -110], atol=1e-12)


#: The seed paper's pair angles by leg number (its notation list: lambda_1 = lambda_2 = 0,
#: lambda_3 = lambda_4 = 120, lambda_5 = lambda_6 = -120 degrees; delta_i the same).
SEED_LAMBDA = {1: 0.0, 2: 0.0, 3: 120.0, 4: 120.0, 5: -120.0, 6: -120.0}
SEED_DELTA = {1: 0.0, 2: 0.0, 3: 120.0, 4: 120.0, 5: -120.0, 6: -120.0}


def _about_z(degrees, point):
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.asarray(point)


@pytest.mark.parametrize("leg", range(1, 7))
def test_each_legs_joints_follow_the_seed_layout_by_number(leg):
    # Seed eqs. 5-7: e_Bi = (-1)^i e_B; B_i = Rz(lambda_i) (R_B, e_Bi, d_B). Eqs. 8-9:
    # e_pi = (-1)^(i-1) e_p; A_i = Rz(delta_i) (r_p, e_pi, -d_p). Parameters that are all
    # different and non-zero, so that a swapped sign, pair or leg shows.
    from hexamodel import SeedGeometry

    R_B, e_B, d_B, r_p, e_p, d_p = 1.05, 0.31, 0.07, 0.83, -0.12, 0.05  # e_p, e_B: opposite
    geometry = SeedGeometry(base_radius=R_B, base_pair_offset=e_B, base_joint_height=d_B,
                            platform_radius=r_p, platform_pair_offset=e_p,
                            platform_joint_depth=d_p)
    base = _about_z(SEED_LAMBDA[leg], [R_B, (-1) ** leg * e_B, d_B])
    top = _about_z(SEED_DELTA[leg], [r_p, (-1) ** (leg - 1) * e_p, -d_p])
    np.testing.assert_allclose(geometry.base_joints[leg - 1], base, rtol=0, atol=1e-15)
    np.testing.assert_allclose(geometry.platform_joints[leg - 1], top, rtol=0, atol=1e-15)
    # and the platform built on it numbers its legs the same way
    platform = Platform.default().replace(**{
        "base.radius": R_B, "base.pair_offset": e_B, "base.joint_height": d_B,
        "platform.radius": r_p, "platform.pair_offset": e_p, "platform.joint_depth": d_p,
        "neutral_height": 1.3, "actuator.min_length": 0.9, "actuator.max_length": 1.8})
    np.testing.assert_allclose(platform.base_joints[leg - 1], base, rtol=0, atol=1e-15)
    np.testing.assert_allclose(platform.platform_joints[leg - 1], top, rtol=0, atol=1e-15)
    # the pair partner (legs 1-2, 3-4, 5-6) mirrors this leg about the pair's centre line
    partner = leg + 1 if leg % 2 else leg - 1
    mirror = _about_z(SEED_LAMBDA[leg], [R_B, -((-1) ** leg) * e_B, d_B])
    np.testing.assert_allclose(geometry.base_joints[partner - 1], mirror, rtol=0, atol=1e-15)


def test_neutral_legs_have_the_length_of_conventions(platform):
    # Horizontal reach between a base joint at -50 deg (r 1.6) and its platform joint at -10 deg
    # (r 1.1), by the law of cosines; height 1.6 m.
    reach2 = 1.6**2 + 1.1**2 - 2 * 1.6 * 1.1 * np.cos(np.radians(40))
    expected = np.sqrt(reach2 + 1.6**2)
    np.testing.assert_allclose(platform.inverse_kinematics(platform.neutral_pose), expected)
    assert abs(expected - 1.906) < 5e-4


def test_pure_heave_changes_only_the_height(platform):
    reach2 = 1.6**2 + 1.1**2 - 2 * 1.6 * 1.1 * np.cos(np.radians(40))
    heights = np.array([1.4, 1.6, 1.8])
    poses = np.zeros((3, 6))
    poses[:, 2] = heights
    expected = np.sqrt(reach2 + heights**2)[:, None] * np.ones(6)
    np.testing.assert_allclose(platform.inverse_kinematics(poses), expected)


@settings(max_examples=200, deadline=None)
@given(relative_poses())
def test_forward_kinematics_inverts_inverse_kinematics(relative):
    platform = Platform.default()
    pose = platform.absolute_pose(relative)
    result = platform.solve_forward_kinematics(platform.inverse_kinematics(pose))
    assert result.success
    np.testing.assert_allclose(result.pose, pose, atol=1e-9)
    assert result.residual <= 1e-10


def test_forward_kinematics_batch_and_warm_start(platform):
    rng = np.random.default_rng(7)
    poses = platform.neutral_pose + rng.uniform(-1, 1, (500, 6)) * [0.2, 0.2, 0.15, 0.2, 0.2, 0.3]
    lengths = platform.inverse_kinematics(poses)
    np.testing.assert_allclose(platform.forward_kinematics(lengths), poses, atol=1e-9)
    # A good guess (the answer slightly off) converges in fewer iterations.
    cold = platform.solve_forward_kinematics(lengths)
    warm = platform.solve_forward_kinematics(lengths, guess=poses + 1e-4)
    assert warm.success and np.mean(warm.iterations) < np.mean(cold.iterations)


def test_forward_kinematics_reports_failure_and_never_returns_a_guess(platform):
    lengths = np.array([platform.inverse_kinematics(platform.neutral_pose)] * 3)
    lengths[1] = [0.1, 5.0, 0.1, 5.0, 0.1, 5.0]  # no pose has these legs
    result = platform.solve_forward_kinematics(lengths, max_iterations=20)
    assert list(result.converged) == [True, False, True]
    assert np.all(np.isnan(result.pose[1]))
    with pytest.raises(ConvergenceError, match="1 of 3") as caught:
        platform.forward_kinematics(lengths)
    assert list(caught.value.failed) == [1]


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_forward_kinematics_of_non_finite_lengths_does_not_converge(platform, bad):
    lengths = np.array([platform.inverse_kinematics(platform.neutral_pose)] * 3)
    lengths[1, 2] = bad
    result = platform.solve_forward_kinematics(lengths)
    assert list(result.converged) == [True, False, True]  # continuation cannot rescue it
    assert np.all(np.isnan(result.pose[1])) and np.all(np.isfinite(result.pose[[0, 2]]))
    assert not result.success and list(result.failed) == [1]
    single = platform.solve_forward_kinematics(lengths[1])
    assert not single.converged and np.all(np.isnan(single.pose))
    with pytest.raises(ConvergenceError, match="1 of 3") as caught:
        platform.forward_kinematics(lengths)
    assert list(caught.value.failed) == [1]
    with pytest.raises(ConvergenceError):
        platform.forward_kinematics(np.full(6, bad))


def test_continuation_rescues_samples_a_cold_start_cannot_reach(platform):
    # A path from neutral to a far pose, with too few iterations to get there from neutral:
    # the retry from the nearest earlier converged sample walks along it.
    poses = platform.neutral_pose + np.linspace(0, 1, 25)[:, None] * [0.25, -0.2, 0.15, 0.3,
                                                                      -0.3, 0.9]
    lengths = platform.inverse_kinematics(poses)
    cold = platform.solve_forward_kinematics(lengths, max_iterations=4, continuation=False)
    assert cold.converged[:5].all() and not cold.converged[-5:].any()
    assert np.all(np.isnan(cold.pose[~cold.converged]))
    warm = platform.solve_forward_kinematics(lengths, max_iterations=4)
    assert warm.success
    np.testing.assert_allclose(warm.pose, poses, rtol=0, atol=1e-9)
    rescued = ~cold.converged
    assert np.all(warm.iterations[rescued] > 4)  # the failed attempt and the retry


@pytest.mark.parametrize(("relative", "offset", "plain_newton"), [
    # plain Newton does not converge in 30 iterations
    ([-0.027, 0.068, -0.023, 0.08, 0.28, 0.183], [0.112, 0.226, -0.062, -0.022, 0.114, -1.138],
     "fails"),
    # plain Newton converges, onto another branch of poses with the same leg lengths
    ([0.161, 0.147, 0.088, -0.268, 0.286, 0.115], [0.156, -0.077, 0.268, -0.769, -0.826, 0.638],
     "other branch"),
])
def test_step_damping_keeps_a_poor_guess_on_its_branch(relative, offset, plain_newton):
    platform = Platform.default()
    pose = platform.absolute_pose(np.array(relative))
    guess = platform.neutral_pose + offset
    lengths = platform.inverse_kinematics(pose)
    plain = platform.solve_forward_kinematics(lengths, guess, max_angle_step=np.inf)
    if plain_newton == "fails":
        assert not plain.converged
    else:
        assert plain.converged and np.max(np.abs(plain.pose - pose)) > 1.0
        np.testing.assert_allclose(platform.inverse_kinematics(plain.pose), lengths, atol=1e-10)
    damped = platform.solve_forward_kinematics(lengths, guess)  # default: 0.5 rad per step
    assert damped.converged and damped.iterations <= 10
    np.testing.assert_allclose(damped.pose, pose, rtol=0, atol=1e-9)


def test_forward_kinematics_rejects_bad_options(platform):
    lengths = platform.inverse_kinematics(platform.neutral_pose)
    with pytest.raises(ValueError, match="tolerance"):
        platform.solve_forward_kinematics(lengths, tolerance=0)
    with pytest.raises(ValueError, match="max_angle_step"):
        platform.solve_forward_kinematics(lengths, max_angle_step=0.0)
    with pytest.raises(ValueError, match="lengths"):
        platform.forward_kinematics(lengths[:5])


def test_jacobian_matches_central_differences(offset_platform):
    rng = np.random.default_rng(3)
    poses, _, _ = random_states(rng, 50, offset_platform)
    h = 1e-6
    numeric = np.empty((50, 6, 6))
    for k in range(6):
        step = np.zeros(6)
        step[k] = h
        numeric[..., k] = (
            offset_platform.inverse_kinematics(poses + step)
            - offset_platform.inverse_kinematics(poses - step)
        ) / (2 * h)
    np.testing.assert_allclose(offset_platform.jacobian(poses), numeric, atol=1e-8)


def test_leg_velocities_and_accelerations_match_differentiated_lengths(platform):
    # Along q(t) = q0 + a sin(w t): differentiate l(q(t)) numerically in time.
    q0 = platform.neutral_pose + [0.05, -0.03, 0.02, 0.1, -0.05, 0.08]
    amplitude = np.array([0.1, 0.08, 0.05, 0.1, 0.12, 0.15])
    omega = np.array([1.3, 2.1, 0.7, 1.7, 2.9, 1.1])

    def state(t):
        return (q0 + amplitude * np.sin(omega * t), amplitude * omega * np.cos(omega * t),
                -amplitude * omega**2 * np.sin(omega * t))

    t, h = np.linspace(0, 3, 40)[:, None], 1e-4
    lengths = [platform.inverse_kinematics(state(t + k * h)[0]) for k in (-1, 0, 1)]
    speed = (lengths[2] - lengths[0]) / (2 * h)
    acceleration = (lengths[2] - 2 * lengths[1] + lengths[0]) / h**2
    q, qd, qdd = state(t)
    np.testing.assert_allclose(platform.leg_velocities(q, qd), speed, atol=1e-8)
    np.testing.assert_allclose(platform.leg_accelerations(q, qd, qdd), acceleration, atol=2e-5)


def test_batch_equals_per_sample(offset_platform):
    rng = np.random.default_rng(11)
    q, qd, qdd = random_states(rng, 20, offset_platform)
    p = offset_platform
    batch = [p.inverse_kinematics(q), p.jacobian(q), p.leg_accelerations(q, qd, qdd),
             p.condition_number(q)]
    for i in range(20):
        single = [p.inverse_kinematics(q[i]), p.jacobian(q[i]),
                  p.leg_accelerations(q[i], qd[i], qdd[i]), p.condition_number(q[i])]
        for b, s in zip(batch, single, strict=True):
            np.testing.assert_allclose(b[i], s, rtol=1e-13, atol=1e-13)
    # Any leading shape is kept.
    assert p.inverse_kinematics(q.reshape(4, 5, 6)).shape == (4, 5, 6)
    assert p.jacobian(q.reshape(4, 5, 6)).shape == (4, 5, 6, 6)


@pytest.mark.parametrize("compiled", [None, False])
def test_a_failed_forward_kinematics_sample_has_no_condition_number(platform, compiled):
    """Forward kinematics gives NaN for a sample it cannot solve; the condition number of
    its poses is NaN there and the others' as alone (numpy's SVD refused the whole batch:
    LinAlgError, SVD did not converge)."""
    from hexamodel.kinematics import condition_number

    lengths = np.array([platform.inverse_kinematics(platform.neutral_pose), np.full(6, 0.1),
                        platform.inverse_kinematics(platform.neutral_pose + [0.1, 0, 0, 0, 0,
                                                                             0.2])])
    poses = platform.solve_forward_kinematics(lengths).pose
    assert np.isnan(poses[1]).all() and np.isfinite(poses[[0, 2]]).all()
    kappa = condition_number(platform, poses, compiled=compiled)
    assert np.isnan(kappa[1])
    for k in (0, 2):
        assert kappa[k] == pytest.approx(condition_number(platform, poses[k],
                                                          compiled=compiled), rel=1e-12)
    assert np.isnan(condition_number(platform, poses[1], compiled=compiled))


def test_condition_number_is_scale_free_and_flags_a_singular_layout(platform):
    kappa = platform.condition_number(platform.neutral_pose)
    assert 1.0 <= kappa < 10.0
    assert not platform.is_singular(platform.neutral_pose)
    # Scaling the whole machine (joints and height) leaves the scaled condition number alone.
    big = JointGeometry(2 * platform.base_joints, 2 * platform.platform_joints)
    scaled = Platform(big, platform.payload,
                      platform.actuator.__class__(2 * platform.actuator.min_length,
                                                  2 * platform.actuator.max_length, 1.0, 1e4),
                      neutral_height=2 * platform.neutral_height)
    np.testing.assert_allclose(scaled.condition_number(scaled.neutral_pose), kappa, rtol=1e-12)
    # Yaw of the platform towards 90 deg lines the legs up with the joint circles: the
    # condition number climbs steeply (the classic torsional singularity of the 6-6 layout).
    yaws = np.radians([0.0, 30.0, 60.0, 80.0])
    poses = np.tile(platform.neutral_pose, (4, 1))
    poses[:, 5] = yaws
    kappas = platform.condition_number(poses)
    assert np.all(np.diff(kappas) > 0)


def test_twist_jacobian_maps_twists_to_leg_rates(platform):
    # Independent: leg rate = u . (v + omega x R a).
    rng = np.random.default_rng(5)
    q, _, _ = random_states(rng, 10, platform)
    v, w = rng.normal(size=(2, 10, 3))
    legs = kin.leg_geometry(platform, q)
    expected = np.einsum("nij,nij->ni", legs.directions, v[:, None] + np.cross(w[:, None],
                                                                               legs.arms))
    got = np.einsum("nij,nj->ni", kin.twist_jacobian(platform, q), np.concatenate([v, w], -1))
    np.testing.assert_allclose(got, expected, atol=1e-13)
