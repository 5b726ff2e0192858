"""Reading JSBSim's AH-1S: units, axes and gravity checked against the aircraft's own attitude."""

import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("jsbsim")

from hexamodel.io.jsbsim import FlightSession, fly, script_path  # noqa: E402

G = 9.80665


@pytest.fixture(scope="module")
def hover_flight():
    return fly("ah1s_flight_test", duration=100.0, step=0.02)


def test_on_the_ground_the_pilot_feels_gravity_through_the_attitude(hover_flight):
    # Rotor spinning up, skids on the ground (t = 3..9 s): at rest, so f = R^T (0, 0, -g)
    # with R from JSBSim's Euler angles. That checks feet -> metres, body axes and that the
    # pilot acceleration is a specific force (gravity's reaction included).
    run = hover_flight
    t = run.motion.time
    still = (t >= 3) & (t <= 9)
    phi, theta = run.attitude[still, 0], run.attitude[still, 1]
    expected = np.column_stack([G * np.sin(theta), -G * np.cos(theta) * np.sin(phi),
                                -G * np.cos(theta) * np.cos(phi)])
    np.testing.assert_allclose(run.motion.specific_force[still], expected, atol=0.05)
    assert np.abs(run.motion.angular_rate[still]).max() < 0.01


def test_in_hover_the_rotor_carries_the_weight(hover_flight):
    run = hover_flight
    hovering = (run.motion.time >= 60) & (run.motion.time <= 100)
    assert run.altitude[hovering].min() > 5.0  # off the ground: 75 ft hover
    mean = run.motion.specific_force[hovering].mean(axis=0)
    assert mean[2] == pytest.approx(-G, rel=0.02)
    assert np.hypot(mean[0], mean[1]) < 0.1 * G


def test_the_sampling_is_even_and_the_script_choice_is_checked():
    run = fly(duration=1.0, step=0.05)
    np.testing.assert_allclose(np.diff(run.motion.time), 0.05)
    assert run.motion.step == pytest.approx(0.05)
    with pytest.raises(ValueError, match="script"):
        script_path("no_such_script")
    session = FlightSession(properties={"simulation/test-variant": 3})
    assert session.fdm["simulation/test-variant"] == 3


def test_the_first_sample_is_the_flight_after_the_scripts_events_at_0_s():
    # rudder_kick trims at 0 s, in JSBSim's first step; the initial conditions' own state
    # reads 0.29 g of vertical force and a surge force of the wrong sign. The flight it
    # begins is trimmed, straight and level: its first sample must be that flight's.
    run = fly("rudder_kick", duration=0.05, step=0.01)
    force = run.motion.specific_force
    assert np.abs(force[0] - force[1]).max() < 0.01
    assert force[0, 2] == pytest.approx(-G, rel=0.02) and force[0, 0] > 0.0
    session = FlightSession("rudder_kick")  # what the sample was before
    assert session.motion()[0][2] > -0.5 * G


def test_the_ah1s_variants_fly_alike_until_they_part():
    """What the command line's note on a short variant flight says: the variants' flights are
    the same until AH1S_VARIANTS_PART, and not after it."""
    from hexamodel.io.jsbsim import AH1S_VARIANTS_PART

    end = AH1S_VARIANTS_PART + 2.0
    first, third = (fly("ah1s_flight_test", end, 0.02, {"simulation/test-variant": v}).motion
                    for v in (1, 3))
    alike = first.time <= AH1S_VARIANTS_PART
    np.testing.assert_array_equal(first.specific_force[alike], third.specific_force[alike])
    np.testing.assert_array_equal(first.angular_rate[alike], third.angular_rate[alike])
    assert np.abs(first.specific_force[~alike] - third.specific_force[~alike]).max() > 0.1


def test_import_hexamodel_does_not_import_jsbsim():
    code = ("import sys, hexamodel, hexamodel.io.jsbsim\n"
            "assert 'jsbsim' not in sys.modules, 'jsbsim imported'\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_progress_is_reported_and_an_exception_from_it_stops_the_flight():
    seen = []
    run = fly(duration=3.0, step=0.01, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0
    assert np.all(np.diff(seen) >= 0) and len(seen) >= 3
    np.testing.assert_array_equal(run.motion.specific_force,
                                  fly(duration=3.0, step=0.01).motion.specific_force)

    class Stop(Exception):
        pass

    def stop_halfway(fraction):
        if fraction > 0.5:
            raise Stop

    with pytest.raises(Stop):
        fly(duration=3.0, step=0.01, progress=stop_halfway)


def test_a_script_with_outputs_writes_no_file(tmp_path, monkeypatch):
    # c1723 (a C172 takeoff run) has an <output> element that writes JSBout172B.csv into the
    # working directory; flying it gives the motion and leaves the directory as it was
    monkeypatch.chdir(tmp_path)
    motion = fly("c1723", 1.0, 0.01).motion
    assert motion.time[-1] == pytest.approx(1.0)
    assert list(tmp_path.iterdir()) == []
