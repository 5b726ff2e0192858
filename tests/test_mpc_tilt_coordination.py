"""The MPC's tilt coordination (``weight_tilt_coordination``, ``tilt_coordination_time``):
its tilt gives the force it is computed for, its low-pass is the analytic one, its cost term is
the quadratic it states, and on a held surge or sway step it stops the tilt's overshoot (the
stroke-to-tilt handover swings the tilt beyond what the force needs without it)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("casadi")
pytest.importorskip("daqp")

from hexamodel.cueing.cues import pilot_cues  # noqa: E402
from hexamodel.cueing.mpc import MpcCueing, MpcParameters  # noqa: E402
from hexamodel.cueing.mpc_tilt_coordination import (  # noqa: E402
    TiltCoordination,
    tilt_cost,
    tilt_of,
)

G = 9.80665
DT = 0.01
OFFLINE = MpcParameters(budget=None, compiled=True)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("mpc-cache")


def test_the_coordinated_tilt_gives_the_force_through_gravity(platform):
    # The core's own cue model (not the MPC's CasADi one): the cab at rest, tilted by
    # tilt_of(f), must give f beyond rest in surge and sway.
    rng = np.random.default_rng(11)
    force = rng.uniform(-3.0, 3.0, size=(50, 2))
    angles = tilt_of(force, G, limit=1.0)
    pose = np.zeros((50, 6))
    pose[:, 3:5] = angles
    cue, _ = pilot_cues(platform, pose, np.zeros_like(pose), np.zeros_like(pose),
                        np.zeros(3))
    np.testing.assert_allclose(cue[:, :2], force, atol=1e-9)
    # a push forward (f_x > 0) is a nose-down pitch, a push right a roll to the left
    assert np.all(np.sign(angles[:, 1]) == -np.sign(force[:, 0]))
    assert np.all(np.sign(angles[:, 0]) == -np.sign(force[:, 1]))
    # clipped to the limit
    assert np.all(np.abs(tilt_of(np.array([[9.0, -9.0]]), G, 0.2)) == 0.2)
    # beyond the limit in surge (an F-16's takeoff: 13 m/s²), the roll is the sway force's at
    # the pitch held, not a roll toward 90 degrees from the pitch the force would need
    limit = 0.15
    roll, pitch = tilt_of(np.array([13.0, 0.2]), G, limit)
    assert pitch == -limit
    assert roll == pytest.approx(-math.asin(0.2 / (G * math.cos(limit))), rel=1e-12)


def test_the_low_pass_is_the_first_order_one_sample_by_sample_and_ahead():
    T, x = 2.0, np.array([0.8, -0.5])
    coordination = TiltCoordination(T, DT, G, limit=1.0)
    for _ in range(150):
        coordination.update(x)
    np.testing.assert_allclose(coordination.force, x * (1 - math.exp(-1.5 / T)), rtol=1e-12)
    held = coordination.force.copy()
    tau = np.array([0.05, 0.2, 0.35, 0.5])
    angles = coordination.targets(np.tile(x, (4, 1)), tau)
    expected = x + (held - x) * np.exp(-tau / T)[:, None]
    np.testing.assert_allclose(angles, tilt_of(expected, G, 1.0), rtol=1e-12)
    np.testing.assert_array_equal(coordination.force, held)  # ahead leaves the state alone
    coordination.reset()
    np.testing.assert_array_equal(coordination.force, np.zeros(2))


def test_the_cost_term_is_the_quadratic_it_states():
    rng = np.random.default_rng(5)
    n, r = 7, 4
    M = rng.normal(size=(n, n))
    H, g = M @ M.T, rng.normal(size=n)
    S, offset, targets = rng.normal(size=(r, n)), rng.normal(size=r), rng.normal(size=r)
    weights = rng.uniform(1.0, 10.0, size=r)
    H2, g2 = tilt_cost(H, g, S, offset, targets, weights)
    U = rng.normal(size=n)
    stated = (0.5 * U @ H @ U + g @ U
              + 0.5 * np.sum(weights * (S @ U + offset - targets) ** 2))
    constant = 0.5 * np.sum(weights * (offset - targets) ** 2)
    assert 0.5 * U @ H2 @ U + g2 @ U + constant == pytest.approx(stated, rel=1e-12)


def held_step(platform, cache, axis, **changes):
    """The largest tilt about the step's axis over the need, and the force's error at the end:
    1 m/s² more push along ``axis`` (0 surge, 1 sway) from 0.5 s on, held 14.5 s."""
    n = 1500
    force = np.tile([0.0, 0.0, -G], (n, 1))
    force[50:, axis] = 1.0
    mpc = dataclasses.replace(OFFLINE, **changes)
    result = MpcCueing(platform, dt=DT, mpc=mpc, cache_dir=cache).run(force, np.zeros((n, 3)))
    assert not result.fallback.any() and not np.asarray(result.limited).any()
    angle = 4 if axis == 0 else 3
    need = math.asin(1.0 / G)
    return (float(np.max(np.abs(result.pose[:, angle]))) / need,
            float(result.cue_specific_force[-1, axis] - 1.0))


@pytest.mark.parametrize("axis", [0, 1])
def test_a_held_step_is_tilted_for_once_not_beyond_the_force(platform, cache, axis):
    # Without it, the tracker hands the force between the stroke and the tilt and tilts
    # beyond the need (1.18 times, docs/mpc.md); weighted, the tilt goes once to what the
    # force needs, and the force is still given at the end. The design rule of docs/mpc.md
    # (the washout's tilt delay, the smallest power of ten within 1.05) gives 10 000.
    overshoots = {}
    for weight in (0.0, 1000.0, 10000.0):
        overshoots[weight], error = held_step(platform, cache, axis,
                                              weight_tilt_coordination=weight)
        assert abs(error) < 0.05
    assert overshoots[0.0] > 1.1
    assert overshoots[1000.0] > 1.05 > overshoots[10000.0]


def test_the_low_pass_defaults_to_the_washouts_tilt_delay(platform, cache):
    # one source of truth: 2 zeta / omega of the washout's tilt low-pass (0.67 s by default)
    from hexamodel import WashoutParameters

    washout = WashoutParameters(tilt_break=2.0, tilt_damping=1.5)
    cueing = MpcCueing(platform, washout, dt=DT, mpc=OFFLINE, cache_dir=cache)
    assert cueing._coordination.time_constant == pytest.approx(1.5)
    chosen = dataclasses.replace(OFFLINE, tilt_coordination_time=4.0)
    cueing = MpcCueing(platform, washout, dt=DT, mpc=chosen, cache_dir=cache)
    assert cueing._coordination.time_constant == 4.0


def test_bad_parameters_are_refused_by_name():
    with pytest.raises(ValueError, match="weight_tilt_coordination"):
        MpcParameters(weight_tilt_coordination=-1.0)
    with pytest.raises(ValueError, match="tilt_coordination_time"):
        MpcParameters(tilt_coordination_time=0.0)
