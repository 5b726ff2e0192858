"""The perception model against its transfer functions, and the score on known signals."""

from __future__ import annotations

import numpy as np
import pytest

from hexamodel.cueing import omct
from hexamodel.cueing.perception import (
    AXES,
    PerceptionParameters,
    perceive,
    score_cues,
)

G = 9.80665


@pytest.mark.parametrize("omega", [0.05, 0.3, 2.0, 10.0])
def test_filters_follow_their_transfer_functions(omega):
    p = PerceptionParameters()
    dt, periods = 0.005, 2
    period = 2 * np.pi / omega
    t = np.arange(int(round((400.0 + periods * period) / dt))) * dt
    u = np.sin(omega * t)
    force = np.column_stack([u, 0 * u, -G + 0 * u])
    rate = np.column_stack([0 * u, u, 0 * u])
    out = perceive(force, rate, dt, G, p)
    window = t >= t[-1] - periods * period + dt / 2
    s = 1j * omega
    canal = (p.canal_time_constant * s / (p.canal_time_constant * s + 1)
             * p.canal_adaptation * s / (p.canal_adaptation * s + 1))
    otolith = (p.otolith_lead * s + 1) / ((p.otolith_long * s + 1) * (p.otolith_short * s + 1))
    tw = t[window] - t[window][0]
    for signal, expected in ((out.specific_force[window, 0], otolith),
                             (out.angular_rate[window, 1], canal)):
        measured, _ = omct.fundamental(signal, t[window], omega)
        reference, _ = omct.fundamental(u[window], t[window], omega)
        assert tw.size > 10
        # the hold's error grows with omega dt
        np.testing.assert_allclose(measured / reference, expected, rtol=5e-3)
    assert np.allclose(out.specific_force[:, 1:], 0.0, atol=1e-12)


def test_rest_is_perceived_as_nothing():
    force = np.tile([0.0, 0.0, -G], (100, 1))
    out = perceive(force, np.zeros((100, 3)), 0.01, G)
    assert np.allclose(out.stacked(), 0.0)


def test_score_of_perfect_absent_delayed_and_false_cues():
    rng = np.random.default_rng(7)
    dt, n = 0.01, 6000
    t = np.arange(n) * dt
    smooth = rng.normal(size=(n, 6))
    smooth = np.apply_along_axis(lambda x: np.convolve(x, np.ones(50) / 50, "same"), 0, smooth)
    smooth -= smooth.mean(axis=0)
    smooth *= 2.0 / smooth.std(axis=0)       # well above every threshold
    from hexamodel.cueing.perception import Perceived

    aircraft = Perceived(smooth[:, :3], smooth[:, 3:])
    perfect = score_cues(aircraft, aircraft, dt)
    assert perfect.total == 0.0
    assert all(perfect.axes[a].correlation == pytest.approx(1.0) for a in AXES)
    assert all(perfect.axes[a].delay_s == 0.0 and perfect.axes[a].false_cue_s == 0.0
               for a in AXES)
    none = score_cues(aircraft, Perceived(0 * smooth[:, :3], 0 * smooth[:, 3:]), dt)
    assert none.total == pytest.approx(1.0)
    shift = 23                                # 0.23 s late
    late = np.vstack([np.repeat(smooth[:1], shift, axis=0), smooth[:-shift]])
    delayed = score_cues(aircraft, Perceived(late[:, :3], late[:, 3:]), dt)
    assert all(delayed.axes[a].delay_s == pytest.approx(0.23) for a in AXES)
    flipped = score_cues(aircraft, Perceived(-smooth[:, :3], -smooth[:, 3:]), dt)
    felt = np.abs(smooth) > PerceptionParameters().thresholds
    for i, a in enumerate(AXES):
        assert flipped.axes[a].false_cue_s == pytest.approx(np.count_nonzero(felt[:, i]) * dt)
        assert flipped.axes[a].correlation == pytest.approx(-1.0)
    assert set(perfect.to_dict()["axes"]["q"]) == {"rms", "correlation", "delay_s",
                                                   "false_cue_s"}
    assert t.size == n


def test_parameters_refuse_bad_values():
    with pytest.raises(ValueError, match="perception.threshold_r"):
        PerceptionParameters(threshold_r=0.0)


def test_normalised_errors_are_rms_over_the_larger_of_rms_and_threshold():
    # A cue of half the aircraft's signal misses by half its RMS: 0.5 on an axis whose RMS is
    # above its threshold. An aircraft signal a tenth of the threshold, not cued, misses by
    # its own RMS, judged against the threshold: 0.1.
    from hexamodel.cueing.perception import Perceived

    thresholds = PerceptionParameters().thresholds
    rng = np.random.default_rng(11)
    signal = rng.normal(size=(2000, 6))
    signal /= np.sqrt(np.mean(signal**2, axis=0))          # RMS 1 on every axis
    scale = np.where(np.arange(6) % 2 == 0, 10.0 * thresholds, 0.1 * thresholds)
    a = signal * scale
    cue = np.where(np.arange(6) % 2 == 0, 0.5, 0.0) * a
    score = score_cues(Perceived(a[:, :3], a[:, 3:]), Perceived(cue[:, :3], cue[:, 3:]), 0.01)
    expected = {axis: (0.5 if i % 2 == 0 else 0.1) for i, axis in enumerate(AXES)}
    for axis in AXES:
        assert score.normalised[axis] == pytest.approx(expected[axis], rel=1e-12)
        # a plain float, also where the threshold is the larger (it was np.float64 there,
        # which the tuning's comparison.csv wrote as "np.float64(...)")
        assert type(score.normalised[axis]) is float, axis
    assert score.total == pytest.approx(np.mean(list(expected.values())), rel=1e-12)


@pytest.mark.parametrize("level", [0.0, 0.1, -0.3])
def test_the_delay_of_an_axis_without_signal_is_not_defined(level):
    """A constant (no signal) on one side: no lag matches better than another. The mean
    subtracted left round-off of 1e-17, whose correlation's maximum the search found at its
    bound (+-1.00 s); the moving axes still have theirs."""
    from hexamodel.cueing.perception import Perceived

    dt, n = 0.01, 1000
    t = np.arange(n) * dt
    moving = np.sin(t)[:, None] * np.ones(3)
    still = np.full((n, 3), level)
    aircraft = Perceived(still, moving)           # forces constant, rates moving
    cue = Perceived(np.sin(t - 0.1)[:, None] * np.ones(3), moving)
    score = score_cues(aircraft, cue, dt)
    for axis in ("f_x", "f_y", "f_z"):
        assert np.isnan(score.axes[axis].delay_s)
        assert score.to_dict()["axes"][axis]["delay_s"] is None  # JSON's null
    for axis in ("p", "q", "r"):
        assert score.axes[axis].delay_s == 0.0
    flat = score_cues(Perceived(moving, moving), Perceived(still, moving), dt)  # no cue
    assert all(np.isnan(flat.axes[axis].delay_s) for axis in ("f_x", "f_y", "f_z"))


def test_the_delay_of_an_axis_the_pilot_cannot_feel_is_not_defined():
    """A moving aircraft signal that never exceeds its threshold (as the AH-1S lift-off's yaw
    rate, 0-8 s, whose delay the table showed as -1.00 s, the search's bound): nothing felt to
    be late for, NaN; the same motion, the same cue 0.23 s late, a little above the
    threshold: its delay is found."""
    from hexamodel.cueing.perception import Perceived

    thresholds = PerceptionParameters().thresholds
    dt, n, shift = 0.01, 3000, 23
    t = np.arange(n) * dt
    shape = np.sin(0.7 * t) + 0.4 * np.sin(2.9 * t)             # peak below 1.4
    for scale, defined in ((0.99 / np.max(np.abs(shape)), False),
                           (1.01 / np.max(np.abs(shape)), True)):
        a = scale * shape[:, None] * thresholds
        c = np.vstack([np.repeat(a[:1], shift, axis=0), a[:-shift]])
        score = score_cues(Perceived(a[:, :3], a[:, 3:]), Perceived(c[:, :3], c[:, 3:]), dt)
        for axis in AXES:
            if defined:
                assert score.axes[axis].delay_s == pytest.approx(0.23)
            else:
                assert np.isnan(score.axes[axis].delay_s)
                assert score.to_dict()["axes"][axis]["delay_s"] is None


@pytest.mark.parametrize("level", [0.0, 0.1, -0.3])
def test_the_correlation_of_an_axis_without_signal_is_not_defined(level):
    """A constant on either side has no correlation with anything: NaN, not 0.0 (what an
    exact zero's standard deviation gave) nor 2e-17 (what the round-off a constant of 0.1 or
    -0.3 leaves, its mean subtracted, gave); the moving axes keep theirs."""
    from hexamodel.cueing.perception import Perceived

    dt, n = 0.01, 1000
    t = np.arange(n) * dt
    moving = np.sin(t)[:, None] * np.ones(3)
    still = np.full((n, 3), level)
    for aircraft, cue in ((Perceived(still, moving), Perceived(moving, moving)),
                          (Perceived(moving, moving), Perceived(still, moving))):
        score = score_cues(aircraft, cue, dt)
        for axis in ("f_x", "f_y", "f_z"):
            assert np.isnan(score.axes[axis].correlation)
            assert score.to_dict()["axes"][axis]["correlation"] is None  # JSON's null
        for axis in ("p", "q", "r"):
            assert score.axes[axis].correlation == pytest.approx(1.0)
