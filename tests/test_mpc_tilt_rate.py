"""The MPC's soft tilt-rate limit (``weight_tilt_rate``, ``tilt_rate_limit``): its
Gauss-Newton terms are those of the cost it states, it leaves rate errors inside the limit
alone and a rotation the cue only falls short of, and it makes a surge step's tilt slower."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("casadi")
pytest.importorskip("daqp")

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


def test_the_terms_are_the_gauss_newton_model_of_the_stated_cost():
    # cost(U) = 1/2 sum_k w h_k (e_k(U) - L sign(e_k(flat)))^2 over the roll and pitch rates
    # whose linearisation's error is beyond L and whose cue is not between zero and the
    # aircraft's rate, e(U) = error + J (U - flat): the quadratic model's differences must
    # be the cost's, for any U.
    rng = np.random.default_rng(3)
    N, weight = 4, 50.0
    steps = np.array([0.05, 0.15, 0.15, 0.15])
    J = rng.normal(size=(6 * N, 6 * N))
    error = rng.normal(scale=2 * LIMIT, size=6 * N)
    flat = rng.normal(size=6 * N)
    flown = rng.normal(scale=4 * LIMIT, size=6 * N)
    owner = SimpleNamespace(_tilt_rate_limit=LIMIT, mpc=SimpleNamespace(weight_tilt_rate=weight))
    H, g = MpcCueing._tilt_rate_terms(owner, SimpleNamespace(steps=steps), J, error, flown,
                                      flat, np.zeros((6 * N, 6 * N)), np.zeros(6 * N))
    rows = [6 * k + a for k in range(N) for a in (3, 4)]
    cue = error + flown

    def short(r):  # the cue turns the aircraft's way, only less
        return 0.0 <= cue[r] / flown[r] < 1.0

    beyond = [r for r in rows if abs(error[r]) > LIMIT and not short(r)]
    assert 0 < len(beyond) < 2 * N  # some rate errors beyond the limit, some inside it
    assert any(abs(error[r]) > LIMIT and short(r) for r in rows)  # and some only short

    def cost(U):
        e = error + J @ (U - flat)
        return sum(0.5 * weight * steps[r // 6] * (e[r] - LIMIT * np.sign(error[r])) ** 2
                   for r in beyond)

    def model(U):
        return 0.5 * U @ H @ U + g @ U

    for _ in range(5):
        a, b = rng.normal(size=(2, 6 * N))
        assert model(a) - model(b) == pytest.approx(cost(a) - cost(b), rel=1e-9, abs=1e-9)


def test_rate_errors_inside_the_limit_cost_nothing_more(platform, cache):
    force, rate = surge_step(200)
    plain = make(platform, cache).run(force, rate)
    limited = make(platform, cache, weight_tilt_rate=1e3, tilt_rate_limit=10.0).run(force, rate)
    np.testing.assert_array_equal(limited.pose, plain.pose)


def test_a_rotation_the_cue_falls_short_of_is_not_chased(platform, cache):
    # The aircraft pitches at 10 deg/s for a second; the cue gives a fraction of it. That
    # error is weight_rate's: the tilt-rate limit (tilt that is not the aircraft's) must not
    # make the MPC chase the rotation (a two-sided excess did: 3.1 deg/s against 0.8, and
    # 9 cm more surge).
    n = 300
    force = np.tile([0.0, 0.0, -G], (n, 1))
    rate = np.zeros((n, 3))
    rate[50:150, 1] = math.radians(10.0)
    plain = make(platform, cache).run(force, rate)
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
