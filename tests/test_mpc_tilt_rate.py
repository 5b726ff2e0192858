"""The MPC's soft tilt-rate limit (``weight_tilt_rate``, ``tilt_rate_limit``): its slack QP
minimises the cost it states, it leaves rates inside the limit alone and a rotation the cue
only falls short of, it makes a surge step's tilt slower, and its default weight is the one
its design rule gives."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("casadi")
pytest.importorskip("daqp")

from hexamodel.cueing import mpc_tilt_rate  # noqa: E402
from hexamodel.cueing.mpc import MpcCueing, MpcParameters  # noqa: E402

G = 9.80665
DT = 0.01
OFFLINE = MpcParameters(budget=None, compiled=True)
LIMIT = math.radians(3.0)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("mpc-cache")


def make(platform, cache, **changes):
    return MpcCueing(platform, dt=DT, mpc=dataclasses.replace(OFFLINE, **changes),
                     cache_dir=cache)


def surge_step(n=400):
    """2 m/s² more forward push from 0.5 s on, held: a force the MPC gives by pitching."""
    force = np.tile([0.0, 0.0, -G], (n, 1))
    force[50:, 0] = 2.0
    return force, np.zeros((n, 3))


def excess(result, rate):
    """The mean square of the roll- and pitch-rate errors' excess over LIMIT."""
    error = np.abs(result.cue_angular_rate[:, :2] - rate[:, :2])
    return float(np.mean(np.maximum(error - LIMIT, 0.0) ** 2))


def test_the_slack_qp_minimises_the_stated_cost():
    # min 1/2 U'HU + g'U + 1/2 sum_k w_k excess_k(U)^2, excess outside [min(0, a) - L,
    # max(0, a) + L] of c(U) = cue + J (U - plan): a convex, once differentiable cost. The
    # extended QP's U must make its gradient vanish (no other constraint binds), and its
    # slacks must be the excesses there.
    import daqp

    rng = np.random.default_rng(3)
    n, r = 8, 6
    M = rng.normal(size=(n, n))
    H, g = M @ M.T + 0.1 * np.eye(n), rng.normal(size=n)
    J = rng.normal(scale=0.01, size=(r, n))  # c(U) stays near cue: some rates inside
    plan = rng.normal(size=n)
    cue = rng.normal(scale=3 * LIMIT, size=r)
    flown = rng.normal(scale=3 * LIMIT, size=r)
    weights = rng.uniform(50.0, 500.0, size=r)
    wide = np.full(n, 1e3)
    A, low_rows, high_rows = np.zeros((0, n)), np.zeros(0), np.zeros(0)
    H2, g2, A2, lba, uba, lbx, ubx = mpc_tilt_rate.with_tilt_rate_slacks(
        H, g, A, low_rows, high_rows, -wide, wide, cue, J, plan, flown, LIMIT, weights)
    x, _, flag, _ = daqp.solve(H2, g2, A2, np.concatenate([ubx, uba]),
                               np.concatenate([lbx, lba]),
                               np.zeros(n + r + 2 * r, dtype=np.int32), primal_tol=1e-12)
    assert flag >= 1
    U, slack = np.asarray(x[:n]), np.asarray(x[n:])
    c = cue + J @ (U - plan)
    low, high = np.minimum(flown, 0) - LIMIT, np.maximum(flown, 0) + LIMIT
    signed = np.maximum(c - high, 0.0) - np.maximum(low - c, 0.0)  # d excess^2/2 / dc
    gradient = H @ U + g + J.T @ (weights * signed)
    assert np.abs(gradient).max() < 1e-6 * (1 + np.abs(g).max())
    np.testing.assert_allclose(slack, mpc_tilt_rate.excess(c, flown, LIMIT), atol=1e-8)
    assert 0 < np.count_nonzero(slack > 1e-6) < r  # some rates beyond the span, some inside


def test_rate_errors_inside_the_limit_cost_nothing_more(platform, cache):
    force, rate = surge_step(200)
    plain = make(platform, cache, weight_tilt_rate=0.0).run(force, rate)
    limited = make(platform, cache, weight_tilt_rate=1e3, tilt_rate_limit=10.0).run(force, rate)
    # the same optimum: equal to the solver's tolerance (the QP has slacks, not zero ones)
    np.testing.assert_allclose(limited.pose, plain.pose, atol=1e-6)


def test_a_rotation_the_cue_falls_short_of_is_not_chased(platform, cache):
    # The aircraft pitches at 10 deg/s for a second; the cue gives a fraction of it. That
    # error is weight_rate's: the tilt-rate limit (tilt that is not the aircraft's) must not
    # make the MPC chase the rotation (a two-sided excess did: 3.1 deg/s against 0.8, and
    # 9 cm more surge).
    n = 300
    force = np.tile([0.0, 0.0, -G], (n, 1))
    rate = np.zeros((n, 3))
    rate[50:150, 1] = math.radians(10.0)
    plain = make(platform, cache, weight_tilt_rate=0.0).run(force, rate)
    limited = make(platform, cache, weight_tilt_rate=1e3, tilt_rate_limit=LIMIT).run(force,
                                                                                     rate)
    assert np.max(plain.cue_angular_rate[:, 1]) < LIMIT  # short of the aircraft's rate
    assert np.max(limited.cue_angular_rate[:, 1]) == pytest.approx(
        np.max(plain.cue_angular_rate[:, 1]), rel=0.05)
    assert np.max(np.abs(limited.pose - plain.pose)) < 0.01


def test_a_surge_step_is_tilted_for_more_slowly_the_more_the_excess_weighs(platform, cache):
    force, rate = surge_step()
    results = [make(platform, cache, weight_tilt_rate=weight, tilt_rate_limit=LIMIT)
               .run(force, rate) for weight in (0.0, 1e3, 1e4, 1e5)]
    excesses = [excess(result, rate) for result in results]
    assert excesses[0] > 0.0  # without it the step is tilted for beyond the limit
    assert np.all(np.diff(excesses) < 0.0)
    # weighed heavily, the limit is nearly a hard one
    largest = np.max(np.abs(results[-1].cue_angular_rate[:, :2] - rate[:, :2]))
    assert largest < 1.25 * LIMIT < 0.25 * np.max(np.abs(results[0].cue_angular_rate[:, 1]))
    for result in results:
        # the tilt still comes: at the end the pitch gives most of the push, as without
        assert G * math.sin(-result.pose[-1, 4]) == pytest.approx(2.0, rel=0.3)
        assert not result.fallback.any() and not np.asarray(result.limited).any()


def step_rate(platform, cache, axis, amplitude, **changes):
    """The largest roll or pitch rate [rad/s] of the cue for a step of ``amplitude`` m/s² of
    specific force along ``axis`` (0 surge, 1 sway) from 0.5 s on, held 5.5 s."""
    force = np.tile([0.0, 0.0, -G], (600, 1))
    force[50:, axis] = amplitude
    result = make(platform, cache, **changes).run(force, np.zeros((600, 3)))
    assert not result.fallback.any() and not np.asarray(result.limited).any()
    return float(np.max(np.abs(result.cue_angular_rate[:, :2])))


def test_the_default_weight_is_the_design_rules(platform, cache):
    # The rule (docs/mpc.md): the smallest power of ten that keeps steps of 1 and 2 m/s² of
    # surge and of sway within 1.25 times the limit. The training flights never reach it, so
    # they cannot choose it; this requirement of the design does.
    weight = MpcParameters().weight_tilt_rate
    assert math.log10(weight) == round(math.log10(weight))
    for axis in (0, 1):
        for amplitude in (1.0, 2.0):
            assert step_rate(platform, cache, axis, amplitude,
                             weight_tilt_rate=weight) <= 1.25 * LIMIT
    assert step_rate(platform, cache, 0, 2.0, weight_tilt_rate=weight / 10) \
        > 1.25 * LIMIT


def test_the_limit_adds_a_slack_per_interval_and_axis_and_two_rows_each(platform, cache):
    plain = make(platform, cache, weight_tilt_rate=0.0).qp_size
    limited = make(platform, cache).qp_size
    horizon = OFFLINE.horizon
    assert plain[0] == 6 * horizon  # the accelerations only
    assert (limited[0] - plain[0], limited[1] - plain[1]) == (2 * horizon, 4 * horizon)
