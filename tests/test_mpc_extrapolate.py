"""The MPC's ``prediction="extrapolate"``: the causal rate estimate (:class:`RateFilter`), the
prediction it gives (:func:`predict`), and the controller wired to them.

The filter and the prediction are numpy only; the controller's tests need CasADi and DAQP and
run without a time budget (deterministic).
"""

import math

import numpy as np
import pytest

from hexamodel.cueing.mpc_parameters import MpcParameters
from hexamodel.cueing.mpc_reference import PREDICTIONS, RateFilter, predict

G = 9.80665
REST6 = np.array([0.0, 0.0, -G, 0.0, 0.0, 0.0])
DT = 0.01


def test_the_rate_of_a_ramp_settles_on_its_slope_as_a_first_order_lag():
    # x = c t from the first sample: y_k = c (1 - a^k), a = exp(-dt / T_d), per axis
    T_d = 0.2
    slope = np.array([1.0, -2.0, 0.5, 0.1, 0.0, -0.3])
    rates = RateFilter(T_d, DT)
    a = math.exp(-DT / T_d)
    for k in range(300):
        rate = rates.update(slope * k * DT + [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        np.testing.assert_allclose(rate, slope * (1.0 - a ** k), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(rate, slope, rtol=1e-6)   # 15 time constants on
    assert rate.shape == (6,)


def test_rate_filter_is_the_exact_filtered_derivative_of_an_input_linear_between_samples():
    signal = pytest.importorskip("scipy.signal")
    T_d = 0.3
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.normal(size=(400, 6)), axis=0) * 0.05 + 0.4  # not at rest at first
    rates = RateFilter(T_d, DT)
    y = np.array([rates.update(v) for v in x])
    np.testing.assert_array_equal(y[0], 0.0)  # steady state: a deviation there is no change
    # independently: scipy's first-order-hold discretisation of s / (T_d s + 1)
    b, a, _ = signal.cont2discrete(([1.0, 0.0], [T_d, 1.0]), DT, method="foh")
    for axis in range(6):
        expected = signal.lfilter(np.squeeze(b), a, x[:, axis] - x[0, axis])
        np.testing.assert_allclose(y[:, axis], expected, atol=1e-10)
    rates.reset()
    np.testing.assert_array_equal(rates.update(x[5]), 0.0)


def test_extrapolation_of_a_ramp_is_the_ramp_ahead_then_fades_as_the_formula_says():
    tau = np.array([0.0, 0.05, 0.3, 1.0, 2.0, 40.0])
    slope = np.array([1.0, -2.0, 0.5, 0.1, 0.0, -0.3])
    now = REST6 + [0.2, 0.1, -0.4, 0.0, 0.05, 0.0]
    # no decay, the rate carried on for ever: the ramp continued, r(tau) = r(0) + c tau
    forever = np.full(6, 1e12)
    ahead = predict("extrapolate", now, REST6, tau, forever, DT, rate=slope,
                    extrapolation_time=forever)
    np.testing.assert_allclose(ahead, now + np.outer(tau, slope), rtol=1e-9, atol=1e-9)
    # the change fading over T_e, the whole returning to rest over T:
    # r(tau) = rest + (d + c T_e (1 - exp(-tau / T_e))) exp(-tau / T)
    T = np.array([16.2, 18.0, 0.5, 6.0, 6.0, 6.0])
    T_e = np.array([1.0, 2.0, 0.3, 0.5, 1.0, 0.0])
    got = predict("extrapolate", now, REST6, tau, T, DT, rate=slope, extrapolation_time=T_e)
    assert got.shape == (tau.size, 6)
    for i, t in enumerate(tau):
        for axis in range(6):
            carried = 0.0 if T_e[axis] == 0 else T_e[axis] * (1.0 - math.exp(-t / T_e[axis]))
            expected = REST6[axis] + ((now - REST6)[axis] + slope[axis] * carried) \
                * math.exp(-t / T[axis])
            assert got[i, axis] == pytest.approx(expected, rel=1e-12, abs=1e-14)
    # no decay: at most c T_e more, reached after several T_e
    capped = predict("extrapolate", now, REST6, tau, forever, DT, rate=slope,
                     extrapolation_time=T_e)
    np.testing.assert_allclose(capped[-1], now + slope * T_e, atol=1e-7)  # exp(-20) left


def test_extrapolation_without_a_rate_or_time_is_decay():
    tau = np.array([0.0, 0.07, 0.5, 1.8])
    now = REST6 + [1.0, -2.0, 0.5, 0.1, 0.0, -0.2]
    T = np.array([0.5, 0.5, 0.5, 0.25, 0.25, 0.25])
    decay = predict("decay", now, REST6, tau, T, DT)
    still = predict("extrapolate", now, REST6, tau, T, DT, rate=np.zeros(6),
                    extrapolation_time=np.full(6, 1.0))
    np.testing.assert_array_equal(still, decay)
    # a rate, but T_e = 0 on the force axes: those decay, the rate axes do not
    rate = np.full(6, 3.0)
    mixed = predict("extrapolate", now, REST6, tau, T, DT, rate=rate,
                    extrapolation_time=np.array([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]))
    np.testing.assert_array_equal(mixed[:, :3], decay[:, :3])
    assert np.all(mixed[1:, 3:] > decay[1:, 3:])
    with pytest.raises(ValueError, match="extrapolate"):
        predict("extrapolate", now, REST6, tau, T, DT)
    assert "extrapolate" in PREDICTIONS


def test_a_samples_prediction_does_not_depend_on_later_samples():
    rng = np.random.default_rng(11)
    first = REST6 + np.cumsum(rng.normal(size=(200, 6)), axis=0) * 0.02
    second = first.copy()
    second[120:] += rng.normal(size=(80, 6))  # only the later samples differ
    tau = np.linspace(0.0, 1.8, 13)
    T, T_e = np.full(6, 2.0), np.full(6, 1.0)

    def predictions(series):
        rates = RateFilter(0.2, DT)
        return np.array([predict("extrapolate", x, REST6, tau, T, DT,
                                 rate=rates.update(x - REST6), extrapolation_time=T_e)
                         for x in series])

    one, two = predictions(first), predictions(second)
    np.testing.assert_array_equal(one[:120], two[:120])
    assert np.abs(one[120:] - two[120:]).max() > 0.1  # and it does depend on its own


@pytest.mark.parametrize(("field", "value", "message"), [
    ("extrapolation_time_force", -0.1, "mpc.extrapolation_time_force"),
    ("extrapolation_time_force", (1.0, 2.0), "mpc.extrapolation_time_force"),
    ("extrapolation_time_rate", float("nan"), "mpc.extrapolation_time_rate"),
    ("extrapolation_filter_time", 0.0, "mpc.extrapolation_filter_time"),
    ("prediction", "extrapolated", "mpc.prediction"),
])
def test_extrapolation_parameters_are_validated_by_name(field, value, message):
    with pytest.raises(ValueError, match=message):
        MpcParameters(**{field: value})


def test_extrapolation_parameters_take_a_number_or_three():
    p = MpcParameters(prediction="extrapolate", extrapolation_time_force=2,
                      extrapolation_time_rate=(0, 1, 2), extrapolation_filter_time=0.5)
    assert p.extrapolation_time_force == (2.0, 2.0, 2.0)
    assert p.extrapolation_time_rate == (0.0, 1.0, 2.0)


# -- the controller ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    pytest.importorskip("casadi")
    pytest.importorskip("daqp")
    return tmp_path_factory.mktemp("mpc-cache")


def make(platform, cache, **changes):
    from hexamodel.cueing.mpc import MpcCueing

    mpc = MpcParameters(**dict(dict(budget=None, compiled=True, tracking="physical"),
                               **changes))
    return MpcCueing(platform, dt=DT, mpc=mpc, cache_dir=cache)


def surge_ramp(n=120, start=20, slope=4.0):
    """At rest, then a surge force growing at ``slope`` m/s^3 from sample ``start``."""
    force = np.tile([0.0, 0.0, -G], (n, 1))
    force[start:, 0] = slope * DT * np.arange(n - start)
    return force, np.zeros((n, 3))


def test_the_controller_extrapolates_a_ramp_causally_and_as_decay_without_times(platform,
                                                                                cache):
    force, rate = surge_ramp()
    decay = make(platform, cache, prediction="decay").run(force, rate)
    cueing = make(platform, cache, prediction="extrapolate",
                  extrapolation_time_force=(1.0, 1.0, 1.0))
    ahead = cueing.run(force, rate)
    assert not ahead.fallback.any() and not decay.fallback.any()
    # at rest, nothing to extrapolate; on the ramp the surge force ahead is larger than
    # today's, and a sustained surge force is given by tilt: the cab pitches (nose up,
    # negative) sooner and further than when today's force is expected to decay
    np.testing.assert_array_equal(ahead.pose[:21], decay.pose[:21])
    assert np.all(ahead.pose[22:, 4] < decay.pose[22:, 4])
    # reset restarts the rate estimate too: the same run again
    cueing.reset()
    np.testing.assert_array_equal(cueing.run(force, rate).pose, ahead.pose)
    # causal: changing the samples after 70 changes nothing before
    changed = force.copy()
    changed[70:, 0] = 0.0
    cueing.reset()
    early = cueing.run(changed, rate)
    np.testing.assert_array_equal(early.pose[:71], ahead.pose[:71])
    assert np.abs(early.pose[71:] - ahead.pose[71:]).max() > 1e-4
    # no extrapolation time: "decay", sample for sample
    none = make(platform, cache, prediction="extrapolate", extrapolation_time_force=0.0,
                extrapolation_time_rate=0.0).run(force, rate)
    np.testing.assert_array_equal(none.pose, decay.pose)
    np.testing.assert_array_equal(none.cue_specific_force, decay.cue_specific_force)


def test_the_reference_hook_is_extrapolated_too(platform, cache):
    from hexamodel.cueing.mpc import MpcCueing

    force, rate = surge_ramp(60, start=0)
    calls = []

    def doubled(f, w):
        calls.append(f.copy())
        return np.array([2.0 * f[0], f[1], f[2]]), w

    mpc = MpcParameters(budget=None, compiled=True, prediction="extrapolate")
    cueing = MpcCueing(platform, dt=DT, mpc=mpc, reference=doubled, cache_dir=cache)
    cueing.run(force, rate)
    assert len(calls) == 60
    # the rate estimated is that of what the hook returns: twice the ramp's 4 m/s^3, settling
    a = math.exp(-DT / mpc.extrapolation_filter_time)
    np.testing.assert_allclose(cueing._rate.rate[0], 8.0 * (1.0 - a ** 59), rtol=1e-9)


def test_extrapolate_follows_a_change_of_step(platform, cache):
    cueing = make(platform, cache, prediction="extrapolate")
    force, rate = surge_ramp(40, start=0)
    for k in range(20):
        cueing.step(force[k], rate[k])
    # the ramp (4 m/s^3) goes on, but the next sample comes two steps later: the filter,
    # discretised at the new step, stays on the same lag, 4 (1 - a^21) after 21 steps' time
    cueing.step(force[21], rate[21], dt=2 * DT)
    a = math.exp(-DT / cueing.mpc.extrapolation_filter_time)
    assert cueing._rate.rate[0] == pytest.approx(4.0 * (1.0 - a ** 21), rel=1e-9)
