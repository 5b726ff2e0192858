"""The compiled batch core (hexa_batch.c through hexamodel._compiled.batch) computes what the
numpy core computes, sample for sample, and fails where and as numpy fails.

numpy is the reference. Each quantity is held to 1e-12 of its sample's largest magnitude
(forces also 1e-9 N) on seeded random batches that include products of inertia, joint limits
with tilted mounting axes, near-singular poses (condition up to 1e3; beyond, any two stable
solvers differ by about eps times the condition, which is what is held there), unreachable
leg lengths (FK failures), NaN and infinite inputs. Whether the compiled path is there at all
(no compiler, HEXAMODEL_NO_NATIVE) is checked in fresh processes.
"""

from __future__ import annotations

import ctypes
import dataclasses
import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from fmu_support import require_compiler

from hexamodel import Platform, dynamics, kinematics, simulate
from hexamodel._compiled import batch as _batch
from hexamodel.analysis import simulation, singularities
from hexamodel.analysis.workspace import leg_clearances, reachability
from hexamodel.cueing.perception import perceive
from hexamodel.dynamics.control import PDGravity
from hexamodel.kinematics.platform_motion import leg_accelerations
from hexamodel.model.parts import JointLimits
from hexamodel.step import contract
from hexamodel.trajectories import manoeuvre
from hexamodel.trajectories.trajectory import Trajectory

SPAN = np.array([0.25, 0.25, 0.2, 0.3, 0.3, 0.6])


@pytest.fixture(scope="module", autouse=True)
def compiled():
    require_compiler()   # optional for users (numpy runs), never on CI
    assert _batch.library(True) is not None


def platforms():
    default = Platform.default()
    tilted = np.array(default.base_joint_axes) + [0.05, -0.03, 0.0]
    return {
        "default": default,
        "seed model": default.seed_model(),
        "products of inertia, joint limits": dataclasses.replace(default.replace(**{
            "payload.Ixy": 40.0, "payload.Ixz": -25.0, "payload.Iyz": 15.0,
            "payload.com_x": 0.12, "payload.com_z": 0.3}), joint_limits=JointLimits(
                base_max_angle=0.5, platform_max_angle=0.6, base_axes=tilted)),
    }


def states(platform, n=800, seed=7):
    """Random poses (some far out: near-singular or unreachable), rates, accelerations; the
    last rows NaN or infinite in one entry."""
    rng = np.random.default_rng(seed)
    pose = platform.neutral_pose + rng.uniform(-1, 1, (n, 6)) * SPAN
    pose[: n // 4, 5] = rng.uniform(-np.pi, np.pi, n // 4)     # large yaw: near-singular
    pose[n // 4: n // 4 + 41, 5] = np.linspace(-0.03, 0.03, 41) + np.pi / 2   # singular at 90°
    rate, acceleration = rng.normal(0, 0.4, (n, 6)), rng.normal(0, 3.0, (n, 6))
    for row, (array, column, value) in enumerate([(pose, 3, np.nan), (rate, 1, np.nan),
                                                  (acceleration, 5, np.inf), (rate, 0, np.inf)]):
        array[n - 1 - row, column] = value
    return pose, rate, acceleration


def assert_agrees(got, want, absolute=0.0, condition=None):
    """Same NaN and infinity pattern; elsewhere within 1e-12 of each sample's largest |value|
    (times condition / 1e3 where the condition number exceeds 1e3), plus ``absolute``."""
    got, want = np.asarray(got, float), np.asarray(want, float)
    assert got.shape == want.shape
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    np.testing.assert_array_equal(np.isposinf(got), np.isposinf(want))
    finite = np.isfinite(want)
    rows = want.reshape(want.shape[0], -1) if want.ndim > 1 else want[:, None]
    scale = np.max(np.where(np.isfinite(rows), np.abs(rows), 0.0), axis=-1)
    if condition is not None:
        scale = scale * np.maximum(1.0, np.nan_to_num(condition, nan=1.0) / 1e3)
    scale = scale.reshape((-1,) + (1,) * (want.ndim - 1))
    with np.errstate(invalid="ignore"):
        error = np.where(finite, np.abs(got - want), 0.0)
    assert np.all(error <= 1e-12 * scale + absolute), float(np.max(error - 1e-12 * scale))


# The states' last rows are NaN or infinite on purpose: numpy's reference says so as it
# computes them (RuntimeWarning: invalid value), which is not news for this test.
@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("name", list(platforms()))
def test_kinematics_and_dynamics_agree_with_numpy(name):
    platform = platforms()[name]
    pose, rate, acceleration = states(platform)
    condition = kinematics.condition_number(platform, pose[:-1], compiled=False)
    assert np.nanmax(condition) > 1e3 and np.sum((condition > 100) & (condition < 1e3)) >= 3
    condition = np.append(condition, np.nan)
    for function in (kinematics.inverse_kinematics, kinematics.jacobian,
                     kinematics.twist_jacobian):
        assert_agrees(function(platform, pose), function(platform, pose, compiled=False))
    assert_agrees(kinematics.leg_velocities(platform, pose, rate),
                  kinematics.leg_velocities(platform, pose, rate, compiled=False))
    assert_agrees(leg_accelerations(platform, pose, rate, acceleration),
                  leg_accelerations(platform, pose, rate, acceleration, compiled=False))
    for got, want in zip(kinematics.joint_angles(platform, pose),
                         kinematics.joint_angles(platform, pose, compiled=False), strict=True):
        assert_agrees(got, want)
    assert_agrees(kinematics.condition_number(platform, pose[:-1]), condition[:-1],
                  condition=condition[:-1])
    for legs, friction in ((True, True), (True, False), (False, True), (False, False)):
        want = dynamics.inverse_dynamics(platform, pose, rate, acceleration, legs=legs,
                                         friction=friction, compiled=False)
        assert_agrees(dynamics.inverse_dynamics(platform, pose, rate, acceleration, legs=legs,
                                                friction=friction), want, 1e-9, condition)
    assert_agrees(dynamics.payload_inverse_dynamics(platform, pose, rate, acceleration),
                  dynamics.payload_inverse_dynamics(platform, pose, rate, acceleration,
                                                    compiled=False), 1e-9, condition)
    forces = dynamics.inverse_dynamics(platform, pose, rate, acceleration, compiled=False)
    for legs in (True, False):
        want = dynamics.pose_accelerations(platform, pose, rate, forces, legs=legs,
                                           compiled=False)
        assert_agrees(dynamics.pose_accelerations(platform, pose, rate, forces, legs=legs),
                      want, 0.0, condition)


def test_leading_shapes_and_broadcasting_are_numpy_s():
    platform = Platform.default()
    pose, rate, acceleration = (a[:24].reshape(2, 3, 4, 6) for a in states(platform))
    got = dynamics.inverse_dynamics(platform, pose, rate[0, 0, 0], acceleration)
    assert got.shape == (2, 3, 4, 6)
    assert_agrees(got.reshape(-1, 6), dynamics.inverse_dynamics(
        platform, pose, rate[0, 0, 0], acceleration, compiled=False).reshape(-1, 6), 1e-9)
    assert kinematics.jacobian(platform, platform.neutral_pose).shape == (6, 6)
    assert kinematics.condition_number(platform, pose).shape == (2, 3, 4)


@pytest.mark.parametrize("name", list(platforms()))
def test_forward_kinematics_iterates_as_numpy(name):
    """Same poses, convergence, iteration counts and residuals, with continuation, damping
    and failures: unreachable lengths, NaN and infinite lengths."""
    platform = platforms()[name]
    pose, _, _ = states(platform, 300, seed=11)
    lengths = kinematics.inverse_kinematics(platform, pose[:-4], compiled=False)
    rng = np.random.default_rng(5)
    lengths = np.concatenate([lengths, rng.uniform(0.5, 4.0, (20, 6)),   # mostly unreachable
                              [[np.nan] * 6, [np.inf] + [2.0] * 5]])
    for options in ({}, {"max_angle_step": np.inf}, {"continuation": False},
                    {"tolerance": 1e-6, "max_iterations": 3}):
        got = kinematics.solve_forward_kinematics(platform, lengths, **options)
        want = kinematics.solve_forward_kinematics(platform, lengths, compiled=False, **options)
        assert not want.success and want.converged.sum() > 100
        np.testing.assert_array_equal(got.converged, want.converged)
        np.testing.assert_array_equal(got.iterations, want.iterations)
        assert_agrees(got.pose, want.pose)
        # Converged: the same residual. Failed: the iterates of an unreachable target wander
        # (rounding grows over the iterations), so only the verdict is the same.
        ok = want.converged
        assert_agrees(got.residual[ok, None], want.residual[ok, None], 1e-15)
        np.testing.assert_array_equal(np.isnan(got.residual), np.isnan(want.residual))
        assert np.all(~(got.residual[~ok] <= options.get("tolerance", 1e-11)))


def test_simulate_agrees_and_a_non_finite_pose_has_no_condition_number(monkeypatch):
    platform = platforms()["products of inertia, joint limits"]
    trajectory = manoeuvre("hover_sequence", platform, sample_rate=50.0)
    got, want = simulate(platform, trajectory), simulate(platform, trajectory, compiled=False)
    monkeypatch.setattr(simulation, "THREADED", 64)      # the two halves on two threads
    seen = []
    halves = simulate(platform, trajectory, progress=seen.append)
    assert len(trajectory) > 64 and seen == [pytest.approx(0.5, abs=0.01), 1.0]
    for field in ("lengths", "velocities", "forces", "condition", "platform_joint_angles"):
        np.testing.assert_array_equal(getattr(halves, field), getattr(got, field))
    for field in ("lengths", "velocities", "accelerations"):
        assert_agrees(getattr(got, field), getattr(want, field))
    for field in ("base_joint_angles", "platform_joint_angles"):   # from unit vectors: to
        assert_agrees(getattr(got, field), getattr(want, field), 1e-15)   # 1e-15 rad
    assert_agrees(got.forces, want.forces, 1e-9)
    assert_agrees(got.condition[:, None], want.condition[:, None])
    for field in ("within_stroke", "within_speed", "within_force", "within_joint", "singular"):
        np.testing.assert_array_equal(getattr(got, field), getattr(want, field))
    pose = trajectory.pose[:20].copy()
    pose[7, 4] = np.nan              # a trajectory refuses it; the condition number is NaN
    for compiled in (None, False):   # there (numpy's SVD raised LinAlgError for the batch)
        condition = kinematics.condition_number(platform, pose, compiled=compiled)
        assert np.isnan(condition[7]) and np.isfinite(np.delete(condition, 7)).all()
        np.testing.assert_allclose(np.delete(condition, 7), kinematics.condition_number(
            platform, np.delete(pose, 7, axis=0), compiled=compiled), rtol=1e-12)


def test_the_c_pass_checks_the_limit_rule_as_within_limits():
    """simulate's C pass checks within_limits' rule on its own outputs: limits set to values
    some samples reach exactly (so each <= and >= is decided by equality somewhere), NaN and
    infinite rows, near-singular poses, joints limited on both sides."""
    lib = _batch.library(True)
    start = platforms()["products of inertia, joint limits"]
    pose, rate, acceleration = states(start, n=400)
    n = len(pose)

    def run(platform, threshold=None):
        outs = [np.empty((n, 6)) for _ in range(4)] + [np.empty(n)] + [
            np.empty((n, 6)) for _ in range(4)]
        flags = [np.empty((n, 6), dtype=bool) for _ in range(4)] + [np.empty(n, dtype=bool)]
        limits = None if threshold is None else np.array([
            *contract.limit_values(platform, threshold),
            *platform.joint_limits.cosine_limits()])
        with pytest.raises(_batch.Refused):       # the NaN rows' condition numbers
            _batch.simulate(lib, platform, pose, rate, acceleration,
                            platform.geometry.platform_scale, outs, limits, flags)
        return outs, flags

    (lengths, speeds, _, forces, condition, base, top, *_), _ = run(start)

    def reached(values, share):   # a finite value of the batch, as computed
        finite = np.sort(np.abs(values[np.isfinite(values)]))
        return float(finite[int(share * (len(finite) - 1))])

    threshold = reached(condition, 0.6)
    platform = start.replace(**{
        "actuator.min_length": reached(lengths, 0.3), "actuator.max_length": reached(
            lengths, 0.7), "actuator.max_velocity": reached(speeds, 0.5),
        "actuator.max_force": reached(forces, 0.5),
        "joint.base_max_angle": reached(base, 0.5),
        "joint.platform_max_angle": reached(top, 0.5)})
    (lengths, speeds, _, forces, condition, _, _, base_cosine, top_cosine), flags = run(
        platform, threshold)
    low, high, speed, force, _ = contract.limit_values(platform, threshold)
    for values, limit in ((lengths, low), (lengths, high), (np.abs(speeds), speed),
                          (np.abs(forces), force), (condition, threshold)):
        assert np.any(values == limit)
    want = contract.within_limits(platform, lengths, speeds, forces, condition, threshold,
                                  joint_cosines=(base_cosine, top_cosine))
    for flag, name in zip(flags, ("stroke", "speed", "force", "joint", "singular"),
                          strict=True):
        assert flag.dtype == bool and 0 < np.mean(flag) < 1, name
        np.testing.assert_array_equal(flag, want[name], err_msg=name)


def gram_condition():
    """The step library's condition number of a 6x6 matrix given by its rows (hexa_eigen.h:
    the Gram matrix's extreme eigenvalues, as the step and the batch core compute it)."""
    function = _batch.library(True).hexastep_condition_of_rows
    function.restype, function.argtypes = ctypes.c_double, [ctypes.c_void_p]
    return lambda rows: function(np.ascontiguousarray(rows, dtype=float).ctypes.data)


def with_singular_values(rng, values):
    """A random 6x6 matrix U diag(values) V^T (U, V random orthogonal)."""
    u, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    v, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    return u @ np.diag(values) @ v.T


def test_the_gram_condition_number_is_the_svd_s():
    """Against numpy.linalg.cond (LAPACK's SVD, an independent method) on random matrices and
    on singular values in equal or nearly equal pairs and triples at either end, as a
    symmetric platform has them: an iteration that settled on the second smallest or the
    second largest eigenvalue, or swapped them, would be off by far more than 1e-12."""
    condition_of = gram_condition()
    rng = np.random.default_rng(3)
    spectra = [np.sort(rng.uniform(0.2, 3.0, 6))[::-1] for _ in range(200)]
    for split in (0.0, 1e-13, 1e-10, 1e-7, 1e-4, 1e-2):
        for _ in range(20):
            values = np.sort(rng.uniform(0.3, 3.0, 6))[::-1]
            values[-2] = values[-1] * (1 + split)           # a pair at the bottom
            spectra.append(values.copy())
            values[1] = values[0] * (1 - split)             # and at the top
            spectra.append(values.copy())
            values[-3] = values[-1] * (1 + 2 * split)       # a triple at the bottom
            spectra.append(values)
    spectra += [np.ones(6), np.array([2.0, 1, 1, 1, 1, 1]), np.array([1.0, 1, 1, 1, 1, 0.5]),
                np.array([29.0, 20, 9, 5, 1.5, 1.0])]
    for values in spectra:
        matrix = with_singular_values(rng, values)
        want = np.linalg.cond(matrix)
        # The Gram matrix loses about eps * condition^2 relatively; below 30 that is < 1e-12.
        assert condition_of(matrix) == pytest.approx(want, rel=1e-12), values
    # The platform's own Jacobians: at rest (exactly paired singular values), within 1e-10 to
    # 1e-3 of it (pairs split by about as much), far out.
    platform = Platform.default()
    poses = [platform.neutral_pose, *(platform.neutral_pose + 10.0**-digits * SPAN
                                      * rng.uniform(-1, 1, (20, 6)) for digits in range(3, 11)),
             *(platform.neutral_pose + rng.uniform(-1, 1, (50, 6)) * SPAN)]
    for pose in np.vstack(poses):
        jacobian = kinematics.twist_jacobian(platform, pose, compiled=False)
        jacobian[:, 3:] /= platform.geometry.platform_scale
        want = np.linalg.cond(jacobian)
        assert condition_of(jacobian) == pytest.approx(want, rel=1e-13 * max(1.0, want**2))


def test_the_batch_takes_condition_numbers_in_pairs_as_one_at_a_time():
    """The batch core finds two samples' condition numbers together (their searches
    interleaved): each is the one it has alone, bit for bit, with any neighbour and for an odd
    batch's last sample, near rest (paired singular values), far out and near-singular (where
    Jacobi takes over)."""
    platform = Platform.default()
    pose, _, _ = states(platform, n=61)
    pose = np.vstack([platform.neutral_pose, platform.neutral_pose + 1e-9 * SPAN, pose])
    batch = kinematics.condition_number(platform, pose[:-1])   # odd: 62 samples
    alone = [kinematics.condition_number(platform, row) for row in pose[:-1]]
    np.testing.assert_array_equal(batch, alone)
    shifted = kinematics.condition_number(platform, pose[1:-1])  # other neighbours
    np.testing.assert_array_equal(shifted, batch[1:])


def test_the_gram_condition_number_near_and_at_the_singular_limit():
    condition_of = gram_condition()
    rng = np.random.default_rng(8)
    for smallest in (1e-1, 1e-2, 1e-3, 1e-4):
        matrix = with_singular_values(rng, [1.0, 0.9, 0.7, 0.5, 0.3, smallest])
        want = np.linalg.cond(matrix)
        assert condition_of(matrix) == pytest.approx(want, rel=4e-16 * want**2)
    singular = with_singular_values(rng, [1.0, 0.9, 0.7, 0.5, 0.3, 0.0])
    assert condition_of(singular) > 1e7           # rounding noise of the squared matrix: huge
    assert condition_of(np.zeros((6, 6))) == np.inf or np.isnan(condition_of(np.zeros((6, 6))))
    rows = with_singular_values(rng, np.ones(6))
    rows[2, 4] = np.nan
    assert np.isnan(condition_of(rows))
    rows[2, 4] = np.inf
    assert np.isnan(condition_of(rows))


@pytest.mark.parametrize("name", list(platforms()))
def test_jacobian_determinants_and_singularity_crossings_agree_with_numpy(name):
    """det J against numpy's (LAPACK's LU) on the random states, singular ones included; and
    the crossings of det J = 0 found along a yaw sweep through the singular 90 degrees, where
    a wrong sign (or a determinant of the pose Jacobian instead) would move or lose them."""
    platform = platforms()[name]
    pose = states(platform)[0][:-1]    # (a NaN pose sends the whole batch to numpy)
    want = singularities.jacobian_determinants(platform, pose, compiled=False)
    got = singularities.jacobian_determinants(platform, pose)
    # det is a sum of products of six rows' entries: held to 1e-12 of the product of the
    # rows' norms (Hadamard's bound on |det|)
    jacobian = kinematics.twist_jacobian(platform, pose, compiled=False)
    bound = np.prod(np.linalg.norm(jacobian, axis=-1), axis=-1)
    assert np.all(np.abs(got - want) <= 1e-12 * bound)
    assert np.min(np.abs(want) / bound) < 1e-3 and np.all(np.sign(got) == np.sign(want))
    with np.errstate(invalid="ignore"):   # numpy's det of a NaN matrix says so
        assert np.isnan(singularities.jacobian_determinants(platform, states(platform)[0])[-1])
    yaw = np.linspace(0.0, 3.0, 301)
    sweep = np.tile(platform.neutral_pose, (len(yaw), 1))
    sweep[:, 5] = yaw
    trajectory = Trajectory(yaw / 3.0, sweep, np.zeros_like(sweep), np.zeros_like(sweep),
                            platform.neutral_pose)
    got = singularities.singularity_crossings(platform, trajectory)
    want = singularities.singularity_crossings(platform, trajectory, compiled=False)
    assert len(want) >= 1 and np.any(np.abs(want * 3.0 - np.pi / 2) < 0.05)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_the_workspace_checks_agree_with_numpy():
    """Leg clearances (closest points inside and at the ends of the leg axes) and the
    reachability verdicts, where the stroke, the joint angles and the interference each
    decide for some poses."""
    platform = platforms()["products of inertia, joint limits"]
    pose = states(platform)[0]
    want = leg_clearances(platform, pose, compiled=False)
    assert np.sum(want < 0.9 * np.nanmedian(want)) > 100   # not only the base joints' gap
    assert_agrees(leg_clearances(platform, pose)[:, None], want[:, None])
    wide = dataclasses.replace(
        platform.replace(**{"actuator.min_length": 0.5, "actuator.max_length": 4.0}),
        joint_limits=dataclasses.replace(platform.joint_limits, base_max_angle=1.3,
                                         platform_max_angle=1.4))
    verdicts = {}
    for interference in (True, False):
        got = reachability(wide, pose, interference)
        want = reachability(wide, pose, interference, compiled=False)
        for g, w in zip(got, want, strict=True):
            np.testing.assert_array_equal(g, w)
        verdicts[interference] = want
    stroke, joints = verdicts[False]
    _, clear = verdicts[True]
    assert 0 < np.sum(~stroke) and 0 < np.sum(stroke & ~joints) and 0 < np.sum(joints & ~clear)


def test_perception_filters_agree_with_numpy():
    rng = np.random.default_rng(2)
    force = rng.normal(0, 1, (3000, 3)) + [0.0, 0.0, -9.80665]
    rate = rng.normal(0, 0.1, (3000, 3))
    rate[1700, 1] = np.nan
    got = perceive(force, rate, 0.01, 9.80665)
    want = perceive(force, rate, 0.01, 9.80665, compiled=False)
    assert_agrees(got.specific_force, want.specific_force)
    assert_agrees(got.angular_rate, want.angular_rate)
    assert np.isnan(got.angular_rate[1700:, 1]).all() and np.isfinite(got.angular_rate[:1700]).all()


def test_the_servo_step_is_pd_gravity_with_rk4():
    """One compiled step of N runs under the leg servo against PDGravity and
    dynamics.forward.step (numpy), RK4 and semi-implicit Euler."""
    platform = Platform.default()
    rng = np.random.default_rng(4)
    n, dt = 16, 0.005
    pose = platform.neutral_pose + rng.uniform(-1, 1, (n, 6)) * SPAN * 0.5
    rate = rng.normal(0, 0.2, (n, 6))
    reference_pose = pose + rng.normal(0, 0.002, (3, n, 6))
    reference_rate = rate + rng.normal(0, 0.01, (3, n, 6))

    def reference(t):
        stage = int(round(2.0 * t / dt))
        return reference_pose[stage], reference_rate[stage], None

    servo = PDGravity(platform, reference, stiffness=2e6, damping=6e4)
    for method, name in ((0, "rk4"), (1, "semi_implicit_euler")):
        q, qd, tau = pose.copy(), rate.copy(), np.empty((n, 6))
        wanted = kinematics.platform_motion(platform, reference_pose, reference_rate,
                                            np.zeros_like(reference_rate))   # numpy
        lengths = np.ascontiguousarray(wanted.legs.lengths)
        speeds = np.ascontiguousarray(wanted.leg_velocities)
        _batch.servo_step(_batch.library(True), platform, lengths, speeds,
                          (2e6, 6e4, True), True, True, dt, method, q, qd, tau)
        want_q, want_qd = dynamics.step(platform, servo, 0.0, pose, rate, dt, method=name,
                                        compiled=False)
        assert_agrees(tau, servo(0.0, pose, rate), 1e-9)
        assert_agrees(q - pose, want_q - pose, 1e-15)
        assert_agrees(qd, want_qd, 1e-13)


def test_compiled_false_and_the_environment_choose_numpy(monkeypatch):
    assert _batch.library(False) is None
    monkeypatch.setenv("HEXAMODEL_NO_NATIVE_CORE", "1")
    assert _batch.library() is None
    with pytest.raises(OSError, match="turns the compiled core off"):
        kinematics.inverse_kinematics(Platform.default(), Platform.default().neutral_pose,
                                      compiled=True)


SCRIPT = """
import json, os, sys, warnings
from pathlib import Path
cache = Path(os.environ["XDG_CACHE_HOME"])
import hexamodel
from hexamodel._compiled import batch as _batch
before = sorted(str(p) for p in cache.rglob("*"))
import numpy as np
from hexamodel import Platform, simulate, manoeuvre
from hexamodel.cueing.perception import perceive
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    p = Platform.default()
    q = p.neutral_pose + np.full((5, 6), 0.01)
    same = [np.array_equal(p.inverse_kinematics(q), p.inverse_kinematics(q, compiled=False)),
            np.array_equal(p.inverse_dynamics(q, q * 0, q * 0),
                           p.inverse_dynamics(q, q * 0, q * 0, compiled=False)),
            np.array_equal(p.forward_kinematics(p.inverse_kinematics(q)),
                           p.forward_kinematics(p.inverse_kinematics(q), compiled=False))]
    simulate(p, manoeuvre("hover_sequence", p, sample_rate=20.0))
    perceive(np.zeros((10, 3)), np.zeros((10, 3)), 0.01, 9.81)
try:
    p.inverse_kinematics(q, compiled=True)
    refused = ""
except OSError as error:
    refused = str(error)
print(json.dumps({"before": before, "after": sorted(str(p) for p in cache.rglob("*.so")),
                  "warnings": [str(w.message) for w in caught
                               if w.category is _batch.CompiledCoreWarning],
                  "same": same, "refused": refused}))
"""


def run_fresh(tmp_path, **environment):
    cache = tmp_path / "cache"
    cache.mkdir()
    env = {key: value for key, value in os.environ.items()
           if key not in ("HEXAMODEL_NO_NATIVE", "HEXAMODEL_NO_NATIVE_CORE")}
    env.update(XDG_CACHE_HOME=str(cache), **environment)
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True,
                          text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_without_a_compiler_numpy_runs_with_one_warning(tmp_path):
    report = run_fresh(tmp_path, CC=str(tmp_path / "no-such-cc"))
    assert report["before"] == [] and report["after"] == []
    assert len(report["warnings"]) == 1 and "numpy core runs" in report["warnings"][0]
    assert all(report["same"])
    assert "cannot be built or loaded" in report["refused"]


def test_import_compiles_nothing_and_the_first_use_builds_once(tmp_path):
    report = run_fresh(tmp_path)
    assert report["before"] == []            # import hexamodel: nothing in the cache
    assert len(report["after"]) == 1 and not report["warnings"] and not report["refused"]


def test_no_native_turns_it_off_without_a_warning(tmp_path):
    report = run_fresh(tmp_path, HEXAMODEL_NO_NATIVE="1")
    assert report["after"] == [] and not report["warnings"] and all(report["same"])
    assert "turns the compiled core off" in report["refused"]


def test_the_warning_is_not_raised_where_the_library_builds():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        kinematics.inverse_kinematics(Platform.default(), Platform.default().neutral_pose)
