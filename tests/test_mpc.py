"""Model-predictive motion cueing: constraints and recursive feasibility, the reference's
prediction modes, perceived-cue tracking, the no-jump fallback, the watchdog, step = run.

The stage linearisations are compiled once per test session into a temporary cache (seconds),
except where the virtual machine's path is the point; no time budget (``budget=None``), so
every result is deterministic. Timing is measured by ``benchmarks/mpc_realtime.py``.
"""

import dataclasses

import numpy as np
import pytest

pytest.importorskip("casadi")
pytest.importorskip("daqp")

from hexamodel import MotionCueing, WashoutParameters  # noqa: E402
from hexamodel.cueing.mpc import MpcCueing, MpcParameters, MpcResult  # noqa: E402
from hexamodel.cueing.mpc_reference import OnsetFilter, predict  # noqa: E402
from hexamodel.cueing.perception import perceive  # noqa: E402

G = 9.80665
REST = np.array([0.0, 0.0, -G])
REST6 = np.array([0.0, 0.0, -G, 0.0, 0.0, 0.0])
DT = 0.01
OFFLINE = MpcParameters(budget=None, compiled=True)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("mpc-cache")


def make(platform, cache, washout=None, **changes):
    return MpcCueing(platform, washout, dt=DT, mpc=dataclasses.replace(OFFLINE, **changes),
                     cache_dir=cache)


def constant_input(n, force=REST, rate=(0.0, 0.0, 0.0)):
    return np.tile(np.asarray(force, float), (n, 1)), np.tile(np.asarray(rate, float), (n, 1))


def aggressive_input(n=250):
    # 0.6 g surge, 0.5 g sway, 0.4 g heave and 30-40 deg/s of rotation, held for 1.5 s, then
    # released, all of it to be reproduced: far more than 0.6 m of stroke can give.
    force, rate = constant_input(n, REST + [6.0, -5.0, 4.0], (0.6, -0.5, 0.7))
    force[150:], rate[150:] = REST, 0.0
    return force, rate


FULL = WashoutParameters(**{f"gain_{axis}": 1.0 for axis in
                            ("x", "y", "z", "roll", "pitch", "yaw")})


def constraint_excess(platform, cueing, state):
    """How far the core's legs and tilt at ``state`` (..., 12) are beyond the MPC's bounds
    (<= 0 inside): leg length [m], leg speed [m/s], combined tilt [rad]."""
    b = cueing._bounds
    absolute = platform.absolute_pose(state[..., :6])
    lengths = platform.inverse_kinematics(absolute)
    speeds = platform.leg_velocities(absolute, state[..., 6:])
    # the tilt's octagon, computed here: roll, pitch and their diagonals
    roll, pitch = absolute[..., 3], absolute[..., 4]
    rows = np.stack([roll, pitch, (roll + pitch) / np.sqrt(2), (roll - pitch) / np.sqrt(2)])
    return np.array([max(np.max(b.low - lengths), np.max(lengths - b.high)),
                     np.max(np.abs(speeds) - b.speed),
                     np.max(np.abs(rows) - b.tilt)])


def test_aggressive_input_every_solve_feasible_and_the_shifted_plan_feasible_next(platform,
                                                                                 cache):
    force, rate = aggressive_input()
    cueing = make(platform, cache, FULL)
    m = cueing.mpc
    worst_nodes, worst_braking, results = np.full(3, -np.inf), np.full(3, -np.inf), []
    for k in range(force.shape[0]):
        results.append(cueing.step(force[k], rate[k]))
        assert not results[-1].fallback, f"sample {k}: no feasible solution"
        # The shifted plan the next sample starts from satisfies that sample's constraints:
        # at its nodes, and on the terminal condition's braking segment from its last node.
        plan = cueing.plan()
        q, v = plan.state[-1, :6], plan.state[-1, 6:]
        braking = np.array([np.concatenate([q + s * 0.5 * m.braking_time * v, v])
                            for s in (0.5, 1.0)])
        worst_nodes = np.maximum(worst_nodes,
                                 constraint_excess(platform, cueing, plan.state[1:]))
        worst_braking = np.maximum(worst_braking, constraint_excess(platform, cueing, braking))
        assert np.all(np.abs(plan.control) <= np.tile(cueing._u_max, (m.horizon, 1)) * 1.000001)
    # Up to the error of the linearisation the last QP was solved on (real-time iteration:
    # at most sqp_iterations Gauss-Newton steps a sample). Here, with the whole stroke and
    # the legs' speed in use, within 1 cm, 10 cm/s and 1 degree (see docs/mpc.md); the
    # commands sent are checked below.
    assert np.all(worst_nodes <= [0.01, 0.1, np.radians(1.0)])
    assert np.all(worst_braking <= [0.01, 0.05, np.radians(1.0)])
    pose = np.array([r.pose for r in results])
    velocity = np.array([r.velocity for r in results])
    acceleration = np.array([r.acceleration for r in results])
    # The safety layer: where the classical washout's acts on most of the samples, scaling
    # its command to 40 %, the MPC's command needs it on a few, by a fraction of a percent
    # (the linearisation's error where the whole stroke is in use).
    classical = MotionCueing(platform, FULL, dt=DT).run(force, rate)
    limited = np.array([r.limited for r in results])
    assert classical.limited.sum() > 150 and classical.scale.min() < 0.5
    assert limited.sum() <= 0.1 * classical.limited.sum()
    assert min(float(r.scale) for r in results) > 0.99
    absolute = platform.absolute_pose(pose)
    lengths = platform.inverse_kinematics(absolute)
    speeds = platform.leg_velocities(absolute, velocity)
    margin = WashoutParameters().stroke_margin
    assert lengths.min() >= platform.actuator.min_length + margin - 1e-9
    assert lengths.max() <= platform.actuator.max_length - margin + 1e-9
    assert np.abs(speeds).max() <= platform.actuator.max_velocity + 1e-9
    # The constraints were active (else this test would prove nothing).
    room = np.minimum(lengths - platform.actuator.min_length,
                      platform.actuator.max_length - lengths)
    assert room.min() < margin + m.backoff + 1e-3
    # The command is the double integrator of its acceleration, sample to sample (where the
    # safety layer left the next one as it was).
    kept = ~limited[1:]
    np.testing.assert_allclose(pose[1:][kept], (pose[:-1] + DT * velocity[:-1]
                                                + 0.5 * DT**2 * acceleration[:-1])[kept],
                               atol=1e-12)
    np.testing.assert_allclose(velocity[1:][kept],
                               (velocity[:-1] + DT * acceleration[:-1])[kept], atol=1e-12)


def stroke_end_input(n=300):
    # Smooth (no step for the command to answer): a heave of 0.4 g back and forth, far beyond
    # the stroke, with surge, sway, roll, pitch and yaw, all to be reproduced.
    t = np.arange(n) * DT
    s = np.clip(t / 0.5, 0.0, 1.0)
    ramp = s * s * (3.0 - 2.0 * s)
    force = REST + np.column_stack([3.0 * ramp * np.sin(2.0 * t), 2.0 * ramp**2 * np.cos(1.3 * t),
                                    -4.0 * ramp * np.tanh(3.0 * np.sin(1.2 * t + 0.3))])
    rate = np.column_stack([0.2 * ramp * np.sin(1.7 * t), 0.3 * ramp * np.sin(2.5 * t),
                            0.3 * ramp])
    return force, rate


def test_a_high_heave_weight_at_the_stroke_ends_neither_chatters_nor_needs_the_safety_layer(
        platform, cache):
    # Ten times the default heave weight on an input that drives the legs onto their stroke
    # ends. Before the change of acceleration was costed at the plan's grid points too, the
    # plan alternated from interval to interval there (the cues at the intervals' middles do
    # not see that) and the command flipped at every grid point (up to 40 m/s^2 and 40
    # rad/s^2 from one sample to the next); and before the constraints were checked at
    # points fixed in time only, the next sample's state, all but fixed by the current one,
    # asked for any acceleration and still needed the safety layer.
    force, rate = stroke_end_input()
    heave = OFFLINE.weight_force[:2] + (10.0 * OFFLINE.weight_force[2],)
    result = make(platform, cache, FULL, weight_force=heave).run(force, rate)
    assert not result.fallback.any()
    classical = MotionCueing(platform, FULL, dt=DT).run(force, rate)
    assert classical.limited.sum() > 10          # the input is beyond the platform
    assert not result.limited.any()              # the MPC's command kept the stroke itself
    absolute = platform.absolute_pose(result.pose)
    lengths = platform.inverse_kinematics(absolute)
    room = np.minimum(lengths - platform.actuator.min_length,
                      platform.actuator.max_length - lengths)
    margin = FULL.stroke_margin + OFFLINE.backoff
    assert room.min() > FULL.stroke_margin and room.min() < margin + 1e-3   # at the ends
    # No chatter: from one sample to the next the acceleration changes by a small part of
    # its bound (the input has no step to answer).
    change = np.abs(np.diff(result.acceleration, axis=0)).max(axis=0)
    bound = np.array(OFFLINE.max_acceleration + OFFLINE.max_angular_acceleration)
    assert np.all(change <= 0.1 * bound), change


def test_sustained_small_force_is_given_by_tilt_at_the_scaled_level(platform, cache):
    # 0.5 m/s^2 forward (body x), half of it to be reproduced, held: a platform of finite
    # stroke can only give it by pitching the cab (gravity through R^T).
    n = 2000
    force, rate = constant_input(n, REST + [0.5, 0.0, 0.0])
    result = make(platform, cache, prediction="hold", tracking="physical",
                  scale_force=0.5).run(force, rate)
    target = 0.25
    tail = slice(n - 100, n)
    np.testing.assert_allclose(result.cue_specific_force[tail, 0], target, atol=0.01 * target)
    np.testing.assert_allclose(result.cue_specific_force[tail, 1], 0.0, atol=1e-6)
    assert np.abs(result.velocity[tail]).max() < 1e-3
    assert np.abs(result.pose[tail, :3]).max() < 0.01
    pitch = -np.arcsin(target / G)  # platform pitch is negative nose up
    np.testing.assert_allclose(result.pose[tail, 4], pitch, atol=0.02 * abs(pitch))


def test_predictions_hold_decay_and_preview_are_what_they_say():
    now = REST6 + [1.0, -2.0, 0.5, 0.1, 0.0, -0.2]
    tau = np.array([0.0, 0.05, 0.2, 1.0, 3.0])
    constant = np.array([0.5, 0.5, 0.5, 0.25, 0.25, 0.25])
    np.testing.assert_array_equal(predict("hold", now, REST6, tau, constant, DT),
                                  np.tile(now, (5, 1)))
    decay = predict("decay", now, REST6, tau, constant, DT)
    for i, t in enumerate(tau):  # r(t) = rest + (r(0) - rest) exp(-t / T), per axis
        np.testing.assert_allclose(decay[i], REST6 + (now - REST6) * np.exp(-t / constant),
                                   rtol=1e-14)
    future = REST6 + np.outer(np.arange(1, 11), [1.0, 0, 0, 0, 0, 0.01])  # a ramp
    preview = predict("preview", now, REST6, np.array([0.0, 0.025, 0.05, 0.5]), constant,
                      DT, future)
    np.testing.assert_allclose(preview[1], 0.5 * (future[1] + future[2]))  # between samples
    np.testing.assert_allclose(preview[2], future[4])
    np.testing.assert_allclose(preview[3], future[-1])  # held past its end
    np.testing.assert_array_equal(preview[0], now)
    with pytest.raises(ValueError, match="preview"):
        predict("preview", now, REST6, tau, constant, DT)


def test_onset_filter_is_the_exact_high_pass_of_an_input_linear_between_samples():
    signal = pytest.importorskip("scipy.signal")
    T = np.array([0.0, 1.3, 0.4])
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.normal(size=(400, 3)), axis=0) * 0.05 + 0.7  # not at rest at first
    onset = OnsetFilter(T, DT)
    y = np.array([onset.update(v) for v in x])
    assert np.all(y[0] == [x[0, 0], 0.0, 0.0])  # steady state: what is there is no onset
    np.testing.assert_array_equal(y[:, 0], x[:, 0])  # T = 0: as flown
    for axis in (1, 2):  # independently: scipy's first-order-hold discretisation of Ts/(Ts+1)
        b, a, _ = signal.cont2discrete(([T[axis], 0.0], [T[axis], 1.0]), DT, method="foh")
        expected = signal.lfilter(np.squeeze(b), a, x[:, axis] - x[0, axis])
        np.testing.assert_allclose(y[:, axis], expected, atol=1e-12)
    again = OnsetFilter(T, DT)
    for v in x[:200]:
        again.update(v)
    ahead = again.ahead(x[200:380])  # what the preview sees: the same filter, run on
    np.testing.assert_allclose(ahead, y[200:380], atol=1e-12)
    np.testing.assert_allclose(again.update(x[200]), y[200], atol=1e-15)  # state unchanged


def test_a_held_vertical_force_is_cued_at_its_onset_without_the_braking_cue_of_chasing_it(
        platform, cache):
    # 1 m/s^2 more upward push from 0.5 s on, held for 8.5 s: no stroke can give it. Chased
    # (no onset filter), the platform climbs until it must brake, a cue of the other sign;
    # high-passed, the onset is the same and the braking cue far smaller.
    n = 900
    force, rate = constant_input(n)
    force[50:, 2] -= 1.0
    cue = {}
    for T in (0.0, 2.0):  # physical tracking: the error of the cue itself, as flown
        result = make(platform, cache, onset_time_force=(0.0, 0.0, T), tracking="physical",
                      weight_force=(3.0, 0.9, 1.0)).run(force, rate)
        assert not result.fallback.any() and not result.limited.any()
        cue[T] = result.cue_specific_force[:, 2] + G
    onset = {T: -c[50:150].min() for T, c in cue.items()}
    assert onset[0.0] > 0.3 and onset[2.0] > 0.9 * onset[0.0]  # m/s^2, in the step's sign
    other = {T: c.max() for T, c in cue.items()}
    assert other[0.0] > 0.15 and other[2.0] < 0.7 * other[0.0]
    assert np.abs(cue[2.0][-100:]).max() < 0.05  # washed out (exp(-8.5 / 2) of the step)


def test_preview_of_a_step_gives_an_onset_before_the_step(platform, cache):
    # A surge step at sample 100: only the preview knows it is coming.
    n = 140
    force, rate = constant_input(n)
    force[100:, 0] = 2.0
    early = {}
    for prediction in ("hold", "decay", "preview"):
        result = make(platform, cache, prediction=prediction).run(force, rate)
        early[prediction] = np.abs(result.cue_specific_force[:100, 0]).max()
        assert not result.fallback.any()
    assert early["hold"] == 0.0 and early["decay"] == 0.0  # nothing to cue before the step
    assert early["preview"] > 0.05  # m/s^2: the platform moves before the step


def test_preview_in_step_is_the_same_as_run(platform, cache):
    t = np.arange(60) * DT
    force = REST + np.column_stack([np.sin(3 * t), 0.5 * np.sin(2 * t), 0 * t])
    rate = np.column_stack([0.1 * np.sin(2 * t), 0 * t, 0.2 * np.sin(t)])
    cueing = make(platform, cache, prediction="preview")
    run = cueing.run(force, rate)
    cueing.reset()
    motion = np.hstack([force, rate])
    steps = [cueing.step(force[k], rate[k], preview=motion[k + 1:]) for k in range(t.size)]
    np.testing.assert_array_equal(np.array([s.pose for s in steps]), run.pose)
    with pytest.raises(ValueError, match="preview"):
        cueing.step(force[0], rate[0])


def test_perceived_tracking_keeps_the_pilots_perception_as_perceive_has_it(platform, cache):
    # The cue-side filter states the MPC plans from are perceive() applied to the cues so far,
    # the aircraft side perceive() of the (scaled) aircraft motion, at every sample.
    t = np.arange(120) * DT
    force = REST + np.column_stack([2 * np.sin(3 * t), np.sin(2 * t), np.sin(5 * t)])
    rate = np.column_stack([0.2 * np.sin(2 * t), 0.1 * np.cos(3 * t), 0.3 * np.sin(t)])
    cueing = make(platform, cache, tracking="perceived", scale_force=0.8)
    cues, aircraft = [], []
    for k in range(t.size):
        result = cueing.step(force[k], rate[k])
        cues.append(np.concatenate([result.cue_specific_force, result.cue_angular_rate]))
        ref_force, ref_rate = cueing.scaled_reference(force[k], rate[k])
        aircraft.append(np.concatenate([ref_force, ref_rate]))
        cue_now, aircraft_now = cueing.perceived()
        if k in (0, 1, 57, t.size - 1):
            c, a = np.array(cues), np.array(aircraft)
            expected_cue = perceive(c[:, :3], c[:, 3:], DT, G).stacked()[-1]
            expected_aircraft = perceive(a[:, :3], a[:, 3:], DT, G).stacked()[-1]
            np.testing.assert_allclose(cue_now, expected_cue, rtol=1e-10, atol=1e-12)
            np.testing.assert_allclose(aircraft_now, expected_aircraft, rtol=1e-10,
                                       atol=1e-12)


def test_the_perceived_error_model_predicts_the_canals_and_otoliths(cache):
    # The horizon's perceived errors (the error filter's map from its state and the cue
    # errors) against an independent fine integration of the same linear models.
    from hexamodel.cueing.mpc_problem import Condensing, Weights
    from hexamodel.cueing.mpc_reference import PerceptionState

    state = PerceptionState(DT)
    model = (state._A, state._B, state._C, state._D)
    N = 6
    c = Condensing(0.07, 0.15, N, Weights(np.ones(6), np.ones(12), np.ones(6), np.ones(6),
                                          0.0), model, physical_share=0.0)
    rng = np.random.default_rng(3)
    errors, z0 = rng.normal(size=(N, 6)), rng.normal(size=(6, 2))
    got = (c.M_z @ z0.reshape(-1) + c.M_e @ errors.reshape(-1))[:6 * N].reshape(N, 6)
    expected = np.zeros((N, 6))
    A, B, C, D = model
    z = z0.copy()  # the six axes' models side by side
    for k, h in enumerate(c.steps):
        substeps = 4000
        dt = h / substeps
        total = np.zeros(6)
        drive = B * errors[k][:, None]
        for _ in range(substeps):  # midpoint rule, the input held over the interval
            half = z + 0.5 * dt * (np.einsum("aij,aj->ai", A, z) + drive)
            total += (np.einsum("ai,ai->a", C, half) + D * errors[k]) * dt
            z = z + dt * (np.einsum("aij,aj->ai", A, half) + drive)
        expected[k] = total / h
    # The model takes each interval's mean as the mean of its ends' (trapezoid): 1 % here.
    np.testing.assert_allclose(got, expected, atol=0.01 * np.abs(expected).max())


def test_a_fallback_continues_the_plan_and_blends_instead_of_jumping(platform, cache):
    # Smooth motion growing from rest, and an iteration cap the active-set solver meets at
    # rest but not once the motion is under way: solves fail for real, after a valid plan,
    # and the fallback must take over without a jump in the command.
    n = 300
    t = np.arange(n) * DT
    ramp = np.clip((t - 0.5) / 0.5, 0.0, 1.0)
    force = REST + np.column_stack([4 * ramp * np.sin(2 * t), 3 * ramp * np.sin(1.5 * t + 1),
                                    2 * ramp * np.sin(3 * t)])
    rate = np.column_stack([0.3 * ramp * np.sin(2 * t), 0.2 * ramp * np.sin(t),
                            0.4 * ramp * np.sin(1.3 * t)])

    def jumps(result):
        """Largest finite-difference acceleration of the commanded velocity [m/s², rad/s²]."""
        return np.abs(np.diff(result.velocity, axis=0) / DT).max(axis=0)

    capped = {"max_iterations": 16, "fallback_hold": 0.03}
    blended = make(platform, cache, FULL, fallback_blend=0.2, **capped).run(force, rate)
    switched = make(platform, cache, FULL, **dict(capped, fallback_hold=0.0),
                    fallback_blend=0.0).run(force, rate)
    classical = MotionCueing(platform, FULL, dt=DT).run(force, rate)
    # fresh solutions first, then every part of the fallback: the plan held, the blend, the
    # classical command
    assert not blended.fallback[:50].any() and blended.fallback.sum() > 100
    starts = np.flatnonzero(blended.fallback[1:] & ~blended.fallback[:-1]) + 1
    assert starts.size > 0
    for start in starts:  # each fallback: 3 samples (0.03 s) on the plan, then the blend
        length = np.argmin(np.append(blended.fallback[start:start + 8], False))
        np.testing.assert_allclose(blended.blend[start:start + length],
                                   [0, 0, 0, 0.05, 0.1, 0.15, 0.2, 0.25][:length], atol=1e-12)
    assert (blended.blend == 1.0).any()
    assert np.all(blended.blend[~blended.fallback] == 0.0)
    # No faster than the commands themselves move: the MPC's bounds or the classical's own.
    bound = np.maximum(np.array(OFFLINE.max_acceleration + OFFLINE.max_angular_acceleration),
                       jumps(classical))
    assert np.all(jumps(blended) <= bound)
    assert np.any(jumps(switched) > 1.5 * bound)  # where switching at once jumps


def test_budget_zero_falls_back_on_every_sample_to_the_classical_washout(platform, cache):
    rng = np.random.default_rng(1)
    n = 300
    force = REST + rng.normal(0.0, 1.0, (n, 3)).cumsum(axis=0) * 0.05
    rate = rng.normal(0.0, 0.02, (n, 3)).cumsum(axis=0) * 0.1
    mpc = make(platform, cache, budget=0.0).run(force, rate)
    classical = MotionCueing(platform, dt=DT).run(force, rate)
    assert mpc.fallback.all() and np.all(mpc.blend == 1.0)
    assert np.all(mpc.solve_time == 0.0)
    for name in ("pose", "velocity", "acceleration", "scale", "limited",
                 "cue_specific_force", "cue_angular_rate"):
        np.testing.assert_array_equal(getattr(mpc, name), getattr(classical, name))
    np.testing.assert_array_equal(mpc.demand.pose, classical.demand.pose)


def test_step_equals_run_and_reset_starts_again_and_progress_is_told(platform, cache):
    t = np.arange(150) * DT
    force = REST + np.column_stack([2 * np.sin(3 * t), np.sin(2 * t), np.sin(5 * t)])
    rate = np.column_stack([0.2 * np.sin(2 * t), 0.1 * np.cos(3 * t), 0.3 * np.sin(t)])
    cueing = make(platform, cache)
    told = []
    run = cueing.run(force, rate, progress=lambda done, total: told.append((done, total)))
    assert told[-1] == (t.size, t.size) and len(told) > 10
    assert all(b[0] > a[0] and b[1] == t.size for a, b in zip(told, told[1:], strict=False))
    cueing.reset()
    steps = [cueing.step(force[k], rate[k]) for k in range(t.size)]
    assert isinstance(run, MpcResult)
    assert steps[0].pose.shape == (6,) and steps[0].fallback.shape == ()
    for name in ("pose", "velocity", "acceleration", "cue_specific_force", "fallback",
                 "iterations", "blend"):
        np.testing.assert_array_equal(np.array([getattr(s, name) for s in steps]),
                                      getattr(run, name))
    assert run.solve_time.shape == (t.size,) and np.all(run.solve_time > 0)
    assert not run.fallback.any()
    cueing.reset()
    again = cueing.run(force, rate)
    np.testing.assert_array_equal(again.pose, run.pose)


def test_compiled_linearisation_equals_casadis_virtual_machine(platform, cache):
    compiled = make(platform, cache)
    interpreted = make(platform, cache, compiled=False)
    rng = np.random.default_rng(7)
    N = OFFLINE.horizon
    XM = rng.normal(0.0, 0.05, (N, 12))
    U = rng.normal(0.0, 1.0, (N, 6))
    # the nodes and the first intervals' middles
    XN = rng.normal(0.0, 0.05, (N + OFFLINE.checked_middles, 12))
    for a, b in zip(compiled._linearise(XM, U, XN), interpreted._linearise(XM, U, XN),
                    strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    # and the cue at a point is pilot_cues' (the core's, independently written)
    from hexamodel.cueing.cues import pilot_cues

    force, rate = pilot_cues(platform, XM[:, :6], XM[:, 6:], U,
                             WashoutParameters().pilot_station)
    y = compiled._linearise(XM, U, XN)[0]
    np.testing.assert_allclose(y, np.hstack([force, rate]), rtol=1e-12, atol=1e-12)


def test_reference_hook_chooses_what_is_tracked(platform, cache):
    # A "perception model" that perceives nothing: the MPC's best answer is to stay at rest.
    calls = []

    def nothing(force, rate):
        calls.append((force.copy(), rate.copy()))
        return REST, np.zeros(3)

    cueing = MpcCueing(platform, dt=DT, mpc=dataclasses.replace(OFFLINE, scale_force=0.5,
                                                                 scale_rate=0.5),
                       reference=nothing, cache_dir=cache)
    force, rate = constant_input(20, REST + [3.0, 0.0, 0.0], (0.0, 0.0, 0.3))
    result = cueing.run(force, rate)
    assert len(calls) == 20
    np.testing.assert_allclose(calls[0][0], REST + [1.5, 0.0, 0.0])  # the MPC's own scale
    np.testing.assert_allclose(calls[0][1], [0.0, 0.0, 0.15])
    assert np.abs(result.pose).max() < 1e-6
    with pytest.raises(ValueError, match="reference"):
        MpcCueing(platform, dt=DT, mpc=dataclasses.replace(OFFLINE, prediction="preview"),
                  reference=nothing, cache_dir=cache)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("horizon", 1, "mpc.horizon"),
    ("step", 0.0, "mpc.step"),
    ("weight_force", -1.0, "mpc.weight_force"),
    ("weight_rate", (1.0, 2.0), "mpc.weight_rate"),
    ("scale_force", -0.1, "mpc.scale_force"),
    ("max_acceleration", 0.0, "mpc.max_acceleration"),
    ("braking_time", 0.0, "mpc.braking_time"),
    ("prediction", "guess", "mpc.prediction"),
    ("prediction_time_force", 0.0, "mpc.prediction_time_force"),
    ("onset_time_force", -0.5, "mpc.onset_time_force"),
    ("onset_time_force", (1.0, 2.0), "mpc.onset_time_force"),
    ("tracking", "felt", "mpc.tracking"),
    ("physical_share", 1.5, "mpc.physical_share"),
    ("tilt_limit", 2.0, "mpc.tilt_limit"),
    ("speed_backoff", 1.0, "mpc.speed_backoff"),
    ("solver", "snopt", "mpc.solver"),
    ("max_iterations", 0, "mpc.max_iterations"),
    ("checked_middles", -1, "mpc.checked_middles"),
    ("checked_middles", 13, "mpc.checked_middles must be at most mpc.horizon"),
    ("budget", -0.001, "mpc.budget"),
    ("fallback_blend", -1.0, "mpc.fallback_blend"),
    ("weight_tilt_rate", -1.0, "mpc.weight_tilt_rate"),
    ("tilt_rate_limit", 0.0, "mpc.tilt_rate_limit"),
    ("compiled", 1, "mpc.compiled"),
])
def test_parameters_are_validated_by_name(field, value, message):
    with pytest.raises(ValueError, match=message):
        MpcParameters(**{field: value})


def test_braking_time_shorter_than_an_interval_is_refused(platform, cache):
    # refused when the cueing is made, before its problem is built (then at no cost)
    with pytest.raises(ValueError, match="mpc.braking_time"):
        make(platform, cache, braking_time=0.1, step=0.15)
    # and when a new step makes one interval longer than the braking time
    cueing = make(platform, cache, braking_time=0.15, step=0.15)
    with pytest.raises(ValueError, match="mpc.braking_time"):
        cueing.step(REST, np.zeros(3), dt=0.02)   # intervals of 8 samples: 0.16 s


def test_weights_take_a_number_or_three():
    p = MpcParameters(weight_force=2, weight_rate=(1, 2, 3))
    assert p.weight_force == (2.0, 2.0, 2.0) and p.weight_rate == (1.0, 2.0, 3.0)


def test_importing_hexamodel_does_not_import_casadi():
    import subprocess
    import sys

    code = ("import sys, hexamodel, hexamodel.cueing, hexamodel.cueing.mpc, hexamodel.cli; "
            "assert 'casadi' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_omct_drives_the_mpc_and_its_defaults_give_a_heave_onset_cue(platform, cache,
                                                                      monkeypatch):
    from hexamodel.cueing import omct

    monkeypatch.setenv("HEXAMODEL_CACHE", str(cache))
    # The heave test (6, f_z to f_z) at 2.51 rad/s, short fade and settling (the gain agrees
    # with the full run's to 1e-2 there). The defaults are meant to give a heave onset cue:
    # gain above 0.3 at 1-6 rad/s (benchmarks/omct_mpc.py has them all); the earlier
    # defaults (heave weight 0.3, the vertical force expected to last 6 s) gave 0.1.
    options = omct.OmctOptions(chain="commanded", algorithm="mpc", mpc=OFFLINE,
                               fade_time=1.0, settle_time=1.0, measure_time=0.1)
    k = 7
    result = omct.run_omct(platform, options=options, workers=1, tests=(6,),
                           frequencies=(k,))
    row = [i for i, test in enumerate(omct.TESTS) if test.number == 6][0]
    assert result.algorithm == "mpc" and result.to_dict()["algorithm"] == "mpc"
    assert 0.3 < result.gain[row, k] < 1.0
    assert np.isfinite(result.phase_deg[row, k]) and np.isfinite(result.distortion[row, k])
    measured = np.zeros(result.gain.shape, bool)
    measured[row, k] = True
    assert np.isnan(result.gain[~measured]).all()
    assert set(result.limits[row][k]) <= {"safety", "fallback", "mpc_bound"}
    with pytest.raises(ValueError, match="algorithm"):
        omct.OmctOptions(algorithm="optimal")


def motion_file(path):
    """A 1.2 s aircraft-motion CSV of sines on every axis, for the command line: ``path``."""
    from hexamodel import AircraftMotion
    from hexamodel.io.aircraft_files import write_aircraft_motion

    t = np.arange(120) * DT
    force = REST + np.column_stack([2 * np.sin(3 * t), np.sin(2 * t), np.sin(5 * t)])
    rate = np.column_stack([0.2 * np.sin(2 * t), 0.1 * np.cos(3 * t), 0.3 * np.sin(t)])
    write_aircraft_motion(path, AircraftMotion(t, force, rate))
    return path


def test_cue_score_json_of_the_mpc_has_the_classical_shape(tmp_path, monkeypatch, capsys,
                                                           cache):
    import json

    from hexamodel.cli import main

    monkeypatch.setenv("HEXAMODEL_CACHE", str(cache.parent))
    motion_file(tmp_path / "m.csv")

    def shape(value):
        return ({key: shape(item) for key, item in value.items()} if isinstance(value, dict)
                else type(value).__name__)

    shapes = []
    for algorithm, extra in (("classical", []), ("mpc", ["--prediction", "preview",
                                                          "--tracking", "physical"])):
        assert main(["cue", "--motion", str(tmp_path / "m.csv"), "--algorithm", algorithm,
                     "--score", "--json", *extra]) == 0
        data = json.loads(capsys.readouterr().out)
        assert data["score"]["total"] > 0 and 0 <= data["limited_fraction"] <= 1
        # the washout never falls back; the MPC may, under load (its 9 ms budget)
        assert (data["fallback_fraction"] == 0.0 if algorithm == "classical"
                else 0.0 <= data["fallback_fraction"] <= 1.0)
        shapes.append(shape(data))
    assert shapes[0] == shapes[1]
    assert main(["cue", "--motion", str(tmp_path / "m.csv"), "--prediction", "hold"]) == 2
    assert "--prediction: only with --algorithm mpc" in capsys.readouterr().err


def test_cue_and_omct_take_the_mpcs_parameters_from_a_file(tmp_path, monkeypatch, capsys,
                                                           cache):
    import json

    from hexamodel.cli import main

    monkeypatch.setenv("HEXAMODEL_CACHE", str(cache.parent))
    flight = motion_file(tmp_path / "m.csv")
    (tmp_path / "never.toml").write_text("[mpc]\nbudget = 0.0\n")  # fall back every sample

    def total(*options):
        assert main(["cue", "--motion", str(flight), "--score", "--json", *options]) == 0
        return json.loads(capsys.readouterr().out)["score"]["total"]

    classical = total()
    # the file's budget of 0 is used: every sample is the classical washout's, exactly, and
    # every one a fallback
    assert total("--algorithm", "mpc", "--mpc", str(tmp_path / "never.toml")) == classical
    assert main(["cue", "--motion", str(flight), "--score", "--json", "--algorithm", "mpc",
                 "--mpc", str(tmp_path / "never.toml")]) == 0
    assert json.loads(capsys.readouterr().out)["fallback_fraction"] == 1.0
    # and an option given on the command line goes over the file
    assert total("--algorithm", "mpc", "--mpc", str(tmp_path / "never.toml"),
                 "--budget", "10") != classical
    (tmp_path / "typo.toml").write_text("[mpc]\nweight_jerks = 1.0\n")
    for options, message in (
            (["--mpc", str(tmp_path / "never.toml")], "--mpc: only with --algorithm mpc"),
            (["--algorithm", "mpc", "--mpc", str(tmp_path / "absent.toml")],
             "--mpc: no such file"),
            (["--algorithm", "mpc", "--mpc", str(tmp_path / "typo.toml")],
             "--mpc: " + str(tmp_path / "typo.toml") + ": unknown key(s) weight_jerks")):
        assert main(["cue", "--motion", str(flight), *options]) == 2
        assert message in capsys.readouterr().err
    assert main(["omct", "--workers", "1", "--mpc", str(tmp_path / "never.toml")]) == 2
    assert "--mpc: only with --algorithm mpc" in capsys.readouterr().err

    def heave_gain(*options):  # test 6 at 3.98 rad/s, as the OMCT's table prints it
        assert main(["omct", "--workers", "1", "--chain", "commanded", "--tests", "6",
                     "--frequencies", "8", *options]) == 0
        row = [line for line in capsys.readouterr().out.splitlines()
               if line.split()[:2] == ["6", "f_z->f_z"]]
        return float(row[0].split()[2])

    # the OMCT takes every solve whatever the file's budget: the MPC's response, not the
    # classical washout's
    assert heave_gain("--algorithm", "mpc", "--mpc", str(tmp_path / "never.toml")) \
        != pytest.approx(heave_gain(), abs=0.01)


def test_the_omct_json_says_what_it_was_run_with(tmp_path, capsys):
    """omct --json (and omct.json) holds the run's inputs: the files given and the
    parameters as used, so that two runs with different --mpc files are told apart."""
    import json

    from hexamodel.cli import main

    (tmp_path / "jerk.toml").write_text("[mpc]\nweight_jerk = 1.5\nbudget = 0.0\n")

    def inputs(*options):
        assert main(["omct", "--workers", "1", "--chain", "commanded", "--tests", "6",
                     "--frequencies", "8", "--json", *options]) == 0
        return json.loads(capsys.readouterr().out)["inputs"]

    classical = inputs()
    assert (classical["config"], classical["mpc_file"], classical["mpc"]) == (None, None, None)
    assert (classical["tests"], classical["frequencies"], classical["scale"]) == ([6], [8], 1.0)
    assert classical["washout"]["gain_x"] == WashoutParameters().gain_x
    mpc = inputs("--algorithm", "mpc", "--mpc", str(tmp_path / "jerk.toml"))
    assert mpc["mpc_file"] == str(tmp_path / "jerk.toml")
    assert mpc["mpc"]["weight_jerk"] == 1.5  # from the file
    assert mpc["mpc"]["budget"] is None  # as run: the OMCT takes every solve
    assert mpc["mpc"]["compiled"] is True
    assert mpc["mpc"]["weight_force"] == list(MpcParameters().weight_force)  # a default
