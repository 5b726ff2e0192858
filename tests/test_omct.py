"""The OMCT against independent references.

- ``commanded`` chain at small amplitude: the washout's transfer functions, built here from
  the filters its module docstring documents (not from its state-space code), to 1 % and 1°;
- ``platform`` chain: the commanded chain times the servo's own closed-loop response, from the
  platform's mass matrix and Jacobian at neutral (friction off, so the plant is linear);
- signal construction, the DFT, the data files and the JSON shape.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hexamodel import MotionCueing, Platform, WashoutParameters
from hexamodel.cueing import omct
from hexamodel.cueing.omct import lanes as batched_chain
from hexamodel.cueing.omct import servo_chain

PLATFORM = Platform.default()
PARAMETERS = WashoutParameters()
G = PLATFORM.gravity


def _small():
    return np.array([[1e-3 if t.rotational else 1e-2] * 12 for t in omct.TESTS])


def washout_response(p: WashoutParameters, omega: float, number: int, h: float) -> complex:
    """Linearised OMCT response of the documented washout (aircraft axes, head at
    ``(0, 0, pilot_z)``): translation ``K W3(s)``, tilt ``K LP(s) f / g``, rotation
    ``K HP2(s)``; the cue adds the tilted gravity and ``alpha x r``. The rotational channels'
    angular acceleration uses the input's backward difference ``(1 - exp(-s h)) / h``
    instead of ``s`` (as documented), which matters in ``alpha x r`` (tests 7, 8)."""
    s = 1j * omega
    back = (1.0 - np.exp(-s * h)) / h

    def hp3(a):
        w, z, wr = (getattr(p, f"{k}_{a}") for k in ("break", "damping", "return"))
        return s**2 / (s**2 + 2 * z * w * s + w * w) * s / (s + wr)

    def hp2(a):
        w, z = getattr(p, f"break_{a}"), getattr(p, f"damping_{a}")
        return s**2 / (s**2 + 2 * z * w * s + w * w)

    wt, zt = p.tilt_break, p.tilt_damping
    lp = wt**2 / (s**2 + 2 * zt * wt * s + wt**2)
    rz = p.pilot_z
    if number in (1, 2, 7, 8):
        rot, k_rot = ("pitch", p.gain_pitch) if number in (1, 7) else ("roll", p.gain_roll)
        k_tilt = p.gain_x if number in (1, 7) else p.gain_y
        angle = k_rot * hp2(rot) + k_tilt * lp            # simulator angle / aircraft angle
        if number in (1, 2):
            return angle
        # angular acceleration of the simulator: exact s^2 except the rate channel's du/dt
        acceleration = s**2 * angle - k_rot * (s - back) * s
        if number == 7:   # f_x = K_x W3 (g theta) + g theta_s - r_z theta_s''
            return p.gain_x * hp3("x") * G + G * angle - rz * acceleration
        return -p.gain_y * hp3("y") * G - G * angle + rz * acceleration
    if number == 3:
        return p.gain_yaw * hp2("yaw")
    if number in (4, 5):
        k, axis = (p.gain_x, "x") if number == 4 else (p.gain_y, "y")
        return k * hp3(axis) + k * lp * (1 - rz * s**2 / G)
    if number == 6:
        return p.gain_z * hp3("z")
    if number == 9:
        return p.gain_x * lp / G
    return -p.gain_y * lp / G


def _phase_error(measured_deg, reference):
    return (measured_deg - np.degrees(np.angle(reference)) + 180.0) % 360.0 - 180.0


@pytest.fixture(scope="module")
def commanded():
    return omct.run_omct(PLATFORM, PARAMETERS, _small(), omct.OmctOptions(chain="commanded"))


def test_frequencies_are_the_listed_twelve():
    listed = [0.1, 0.158, 0.251, 0.398, 0.631, 1.0, 1.585, 2.512, 3.981, 6.31, 10.0, 15.849]
    assert np.allclose(omct.FREQUENCIES, listed, rtol=0, atol=6e-4)   # listed to 3 decimals
    assert [(t.input, t.output) for t in omct.TESTS][6:] == [
        ("theta", "f_x"), ("phi", "f_y"), ("f_x", "theta"), ("f_y", "phi")]


def test_commanded_chain_equals_the_washout_transfer_functions(commanded):
    options = omct.OmctOptions(chain="commanded")
    for i, test in enumerate(omct.TESTS):
        reference = np.array([washout_response(PARAMETERS, w, test.number,
                                               options.timing(w)[0])
                              for w in omct.FREQUENCIES])
        assert not commanded.limited[i].any()
        np.testing.assert_allclose(commanded.gain[i], np.abs(reference), rtol=0.01,
                                   err_msg=f"test {test.number}")
        assert np.all(np.abs(_phase_error(commanded.phase_deg[i], reference)) < 1.0), test
        assert np.all(commanded.distortion[i] < 0.01)


def test_tilt_rate_limit_is_reported_and_distorts():
    # 1 m/s^2 of sway at 6.3 rad/s asks for a tilt rate of 0.5 * 1 * 6.3 / g = 18°/s > 3°/s.
    amplitudes = _small()
    amplitudes[4] = 1.0
    result = omct.run_omct(PLATFORM, PARAMETERS, amplitudes,
                           omct.OmctOptions(chain="commanded"), workers=1, tests=(5,),
                           frequencies=(9,))
    assert "tilt_rate" in result.limits[4][9]
    assert result.limited[4, 9] and not result.limited[4, 0]


def test_input_signals_are_consistent():
    test = omct.TESTS[0]                               # pitch
    motion = omct.omct_input(test, 1.0, 0.1, 0.001, 20000, 5000, G)
    q = motion.angular_rate[:, 1]
    np.testing.assert_allclose(np.gradient(motion.angle[:, 1], 0.001)[1:-1], q[1:-1],
                               atol=2e-6)
    np.testing.assert_allclose(np.gradient(q, 0.001)[1:-1], motion.acceleration[1:-1, 1],
                               atol=2e-5)
    # gravity's share: |f| = g, pointing along -z of a body pitched by theta
    np.testing.assert_allclose(np.linalg.norm(motion.specific_force, axis=1), G)
    np.testing.assert_allclose(motion.specific_force[:, 0], G * np.sin(motion.angle[:, 1]))
    assert motion.signal[0] == 0.0 and abs(motion.signal[:5000]).max() < 0.1
    sway = omct.omct_input(omct.TESTS[4], 1.0, 0.5, 0.01, 3000, 800, G)
    assert np.all(sway.angular_rate == 0) and np.all(sway.specific_force[:, 2] == -G)


def test_fundamental_recovers_gain_phase_and_distortion():
    omega, n = 2.0, 400
    t = np.arange(n) * (2 * np.pi / omega) / n * 3           # three whole periods
    y = 5.0 + 2.0 * np.sin(omega * t + 0.3) + 0.1 * np.sin(3 * omega * t)
    coefficient, distortion = omct.fundamental(y, t, omega)
    assert abs(abs(coefficient) - 2.0) < 1e-12
    assert abs(np.angle(coefficient) - (0.3 - np.pi / 2)) < 1e-12
    assert abs(distortion - 0.05) < 1e-12


def _servo_response(platform, omega, stiffness, damping):
    """The leg servo's closed loop, linearised at neutral: M e'' = -J^T (k J e + d J e'), so
    q = (M s^2 + d J^T J s + k J^T J)^-1 (d J^T J s + k J^T J) q_ref (gravity compensated
    exactly, friction off)."""
    neutral = platform.neutral_pose
    J = platform.jacobian(neutral)
    M = platform.mass_matrix(neutral, legs=True)
    JJ = J.T @ J
    s = 1j * omega
    return np.linalg.solve(M * s**2 + damping * JJ * s + stiffness * JJ,
                           damping * JJ * s + stiffness * JJ)


def test_platform_chain_is_the_commanded_chain_through_the_servo():
    options = omct.OmctOptions(chain="platform", friction=False)
    ks = (5, 9, 11)
    result = omct.run_omct(PLATFORM, PARAMETERS, _small(), options, workers=2,
                           tests=(1, 2, 3, 6), frequencies=ks)
    for k in ks:
        omega = omct.FREQUENCIES[k]
        step, fade, start, end = options.timing(omega)
        H = _servo_response(PLATFORM, omega, options.servo_stiffness, options.servo_damping)
        for number, axis in ((1, 4), (2, 3), (3, 5), (6, 2)):
            test = omct.TESTS[number - 1]
            motion = omct.omct_input(test, omega, _small()[number - 1, k], step, end, fade, G)
            command = MotionCueing(PLATFORM, PARAMETERS, dt=step).run(
                motion.specific_force, motion.angular_rate)
            window = slice(start, end)
            u, _ = omct.fundamental(motion.signal[window], motion.time[window], omega)
            pose, _ = omct.fundamental(command.pose[window], motion.time[window], omega)
            simulated = (H @ pose)[axis] / pose[axis]     # the servo's effect on the axis
            if number == 6:   # f_z = -z'' - g: the same ratio to the command as z
                cue, _ = omct.fundamental(command.cue_specific_force[window, 2],
                                          motion.time[window], omega)
                expected = cue / u * simulated
            else:             # aerospace pitch and yaw are the platform's negated
                expected = (-1.0 if axis in (4, 5) else 1.0) * pose[axis] / u * simulated
            measured = result.gain[number - 1, k] * np.exp(
                1j * np.radians(result.phase_deg[number - 1, k]))
            # within 1 %, where the servo itself changes the response by up to 25 %
            assert abs(measured / expected - 1) < 0.01, (number, k, measured, expected)


def test_batched_platform_chain_equals_the_per_frequency_integration():
    """run_omct integrates the platform chain of all frequencies as one batch at the common
    step dt, the runs cut into pieces that follow one another in lanes, and interpolates
    back to each frequency's own samples (omct.lanes.run_lanes); omct.servo_chain.run_frequency
    integrates each frequency's run whole on its own grid (the former way). Here with the shipped
    amplitudes (limits acting), pieces of 2.5 s (three a run, each led in by lead_time), of
    two frequencies, a piece of each sharing a lane: within 3e-4 in gain and 0.1° in phase
    (measured: 1.8e-4 and 0.06°, the phase at 15.8 rad/s, test 6), well inside the RK4 error
    of the per-frequency way itself (halving its step moves the 15.8 rad/s points by up to
    5e-4 and 0.33°)."""
    options = omct.OmctOptions(chain="platform")
    amplitudes = omct.read_amplitudes()
    ks = (9, 11)
    lanes = batched_chain.packs_of(options, ks, 1, piece_time=2.5)[0]
    assert len(lanes) < sum(len(batched_chain.pieces_of(options, k, 2.5)) for k in ks) and all(
        len(batched_chain.pieces_of(options, k, 2.5)) >= 3 for k in ks)
    batched = batched_chain.run_lanes(PLATFORM, PARAMETERS, options, lanes, omct.TESTS,
                              {k: tuple(amplitudes[:, k]) for k in ks})
    for k in ks:
        own = servo_chain.run_frequency(PLATFORM, PARAMETERS, options, k, omct.TESTS,
                                  tuple(amplitudes[:, k]))
        for test, a, b in zip(omct.TESTS, own, batched[k], strict=True):
            where = (test.number, k)
            assert abs(b.gain / a.gain - 1) < 3e-4, where
            assert abs(b.phase_deg - a.phase_deg) < 0.1, where
            # the distortion is a small residual (0.1 % to 12 % here): 5 % of it
            assert abs(b.distortion - a.distortion) < 0.05 * a.distortion + 1e-4, where
            assert a.limits == b.limits, where


def test_packs_hold_every_sample_once_and_no_lane_longer_than_the_longest_piece():
    options = omct.OmctOptions()
    packs = batched_chain.packs_of(options, range(12), 2)
    lanes = [lane for pack in packs for lane in pack]
    pieces = [p for lane in lanes for p in lane]
    longest = max(p.nodes for p in pieces)
    assert all(batched_chain.lane_length(lane) <= longest for lane in lanes)
    lead = {k: int(np.ceil(options.lead_time / options.timing(w)[0] - 1e-9))
            for k, w in enumerate(omct.FREQUENCIES)}
    for k, omega in enumerate(omct.FREQUENCIES):
        # each frequency in one batch, its samples covered once, each piece led in
        assert sum(any(p.k == k for lane in pack for p in lane) for pack in packs) == 1
        mine = sorted((p for p in pieces if p.k == k), key=lambda p: p.lo)
        step, _, start, end = options.timing(omega)
        assert mine[0].lo == mine[0].begin == start - lead[k] and mine[-1].hi == end + 2
        pairs = zip(mine[:-1], mine[1:], strict=True)
        assert all(a.hi == b.lo == b.begin + lead[k] for a, b in pairs)
    assert len(packs) == 2 and all(6 <= len(pack) <= 7 for pack in packs)


def test_platform_chain_progress_and_cancel():
    class Stop(Exception):
        pass

    seen = []
    options = omct.OmctOptions(chain="platform", measure_time=1.0, settle_time=0.0,
                               fade_time=1.0)
    result = omct.run_omct(PLATFORM, PARAMETERS, _small(), options, workers=2, tests=(1,),
                           frequencies=(10, 11), progress=seen.append)
    assert np.all(np.isfinite(result.gain[0, 10:]))
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen) and len(seen) > 3

    def stop(fraction):
        if fraction > 0.1:
            raise Stop

    for workers in (1, 2):
        with pytest.raises(Stop):
            omct.run_omct(PLATFORM, PARAMETERS, _small(), options, workers=workers,
                          tests=(1,), frequencies=(10, 11), progress=stop)


def test_data_files(tmp_path):
    table = omct.read_amplitudes()
    assert table.shape == (10, 12) and np.all(table > 0)
    regions = omct.read_regions()
    assert not regions.defined()                    # none published numbers were available
    path = tmp_path / "a.csv"
    path.write_text("# mine\ntest,k,omega_rad_s,amplitude\n1,0,0.1,-1\n")
    with pytest.raises(ValueError, match="amplitude must be positive"):
        omct.read_amplitudes(path)
    path.write_text("test,k,omega_rad_s,amplitude\n1,0,0.1,0.01\n")
    with pytest.raises(ValueError, match="no amplitude for test 1 at frequency index 1"):
        omct.read_amplitudes(path)
    path.write_text("# source: made up for a test\ntest,k,gain_min,gain_max,phase_min_deg,"
                    "phase_max_deg\n1,3,0.2,,-40,\n")
    regions = omct.read_regions(path)
    assert regions.gain_min[0, 3] == 0.2 and np.isnan(regions.gain_max[0, 3])
    assert regions.source == "made up for a test"


def test_the_shipped_amplitudes_are_the_rule_on_the_default_platform():
    """The shipped table says it is derive_amplitudes' rule (8 halvings) for Platform.default()
    and WashoutParameters(): so is what --derive-amplitudes writes there (it bisected 10
    times, and four amplitudes at 15.8 rad/s came out one digit higher than the file's)."""
    from hexamodel.cueing.omct.files import AMPLITUDE_RULE

    assert "8 halvings of the ratio" in AMPLITUDE_RULE
    derived = omct.derive_amplitudes(PLATFORM, PARAMETERS)
    np.testing.assert_allclose(derived, omct.read_amplitudes(), rtol=1e-12, atol=0)


@pytest.mark.parametrize(("reader", "text", "message"), [
    # a misspelt bound was read as an empty cell: the region silently not drawn
    ("read_regions", "# mine\ntest,k,gain_mn,gain_max\n1,3,0.2,2\n",
     "f.csv: header (line 2): unknown column 'gain_mn'; known: test, k, gain_min, gain_max, "
     "phase_min_deg, phase_max_deg"),
    # another file's header: it said 'row 1: 'test' and 'k' must be integers'
    ("read_regions", "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n",
     "f.csv: header (line 1): unknown column 't'"),
    ("read_amplitudes", "test,k,amplitde\n1,0,0.1\n",
     "f.csv: header (line 1): unknown column 'amplitde'"),
    ("read_amplitudes", "test,k,omega_rad_s\n1,0,0.1\n",
     "f.csv: header (line 1): missing column 'amplitude' (the header needs test, k, "
     "amplitude)"),
    ("read_amplitudes", "test,k,k,amplitude\n1,0,0,0.1\n",
     "f.csv: header (line 1): column 'k' appears twice"),
    ("read_regions", "# only a comment\n", "f.csv: no header"),
])
def test_data_files_with_a_wrong_header_are_refused_naming_the_column(tmp_path, monkeypatch,
                                                                      reader, text, message):
    monkeypatch.chdir(tmp_path)
    Path("f.csv").write_text(text)
    with pytest.raises(ValueError) as error:
        getattr(omct, reader)(Path("f.csv"))
    assert str(error.value).startswith(message)


def test_json_shape(commanded):
    data = json.loads(json.dumps(commanded.to_dict()))
    assert data["chain"] == "commanded" and len(data["frequencies"]) == 12
    assert [t["test"] for t in data["tests"]] == list(range(1, 11))
    for entry in data["tests"]:
        for key in ("amplitude", "gain", "phase_deg", "distortion", "limited"):
            assert len(entry[key]) == 12
        assert all(-180 < p <= 180 for p in entry["phase_deg"])


def test_options_refuse_bad_input():
    with pytest.raises(ValueError, match="chain"):
        omct.OmctOptions(chain="ideal")
    with pytest.raises(ValueError, match="dt"):
        omct.OmctOptions(dt=0)
    with pytest.raises(ValueError, match="shape"):
        omct.run_omct(PLATFORM, PARAMETERS, np.ones((10, 11)))


def test_command_line_json_and_report(tmp_path, capsys):
    """The command's JSON and report files, run here at the two highest frequencies
    (``--workers 1``: the report's writing, not the cluster, is under test; the Dask path is
    test_batches_on_a_dask_cluster_... and docs/cli.md's first OMCT line); a bad ``--scale``
    is refused before any work."""
    pytest.importorskip("matplotlib")
    from hexamodel.cli import main

    code = main(["omct", "--chain", "commanded", "--scale", "0.01", "--workers", "1", "--json",
                 "--frequencies", "10", "11", "--out", str(tmp_path / "report")])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    data = json.loads(captured.out)
    assert data["chain"] == "commanded" and len(data["tests"]) == 10
    amplitudes = omct.read_amplitudes()
    for k in (0, 11):   # every frequency's scaled amplitude, measured or not
        assert data["tests"][3]["amplitude"][k] == pytest.approx(0.01 * amplitudes[3, k])
    gain = np.array([entry["gain"] for entry in data["tests"]], dtype=float)  # null: nan
    assert np.all(np.isnan(gain[:, :10])) and np.all(gain[:, 10:] > 0)
    for name in ("omct.json", "omct.csv", "omct.png", "omct.html"):
        assert (tmp_path / "report" / name).stat().st_size > 0
    assert "omct.png" in (tmp_path / "report" / "omct.html").read_text(encoding="utf-8")
    assert main(["omct", "--scale", "0", "--out", str(tmp_path / "refused")]) == 2
    captured = capsys.readouterr()
    assert "--scale" in captured.err and captured.out == ""
    assert not (tmp_path / "refused").exists()


WITHOUT_DASK = """
import sys
sys.modules["distributed"] = sys.modules["dask"] = None   # as if Dask were not installed
from hexamodel.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_the_command_runs_here_with_one_worker_and_names_the_dask_extra_it_needs():
    """``--workers 1`` runs in this process, without Dask; more workers (the default) or a
    scheduler without Dask: one line naming the extra, exit status 2, nothing run."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    command = [sys.executable, "-c", WITHOUT_DASK, "omct", "--chain", "commanded",
               "--frequencies", "11", "--json"]
    here = subprocess.run([*command, "--workers", "1"], env=env, capture_output=True,
                          text=True, timeout=300)
    assert here.returncode == 0, here.stderr
    gain = np.array([t["gain"] for t in json.loads(here.stdout)["tests"]], dtype=float)
    assert np.all(np.isfinite(gain[:, 11])) and np.all(np.isnan(gain[:, :11]))
    for extra in ([], ["--scheduler", "tcp://127.0.0.1:1"]):
        refused = subprocess.run([*command, *extra], env=env, capture_output=True, text=True,
                                 timeout=300)
        assert refused.returncode == 2 and refused.stdout == ""
        assert refused.stderr.strip().count("\n") == 0, refused.stderr
        assert "pip install 'hexamodel[dask]'" in refused.stderr


def test_batches_on_a_dask_cluster_are_the_serial_batches_and_compiled_is_numpy(dask_client):
    """The platform chain's two batches on a Dask cluster of two workers (the session's; the
    helpers of design and tuning) give the numbers of the same batches run here; the compiled
    servo and RK4 steps give numpy's to rounding."""
    from hexamodel.analysis.cluster import client_mapper

    options = omct.OmctOptions(chain="platform", measure_time=1.0, settle_time=0.0,
                               fade_time=1.0)
    run = {"tests": (1, 4), "frequencies": (9, 10, 11), "workers": 2}
    here = omct.run_omct(PLATFORM, PARAMETERS, _small(), options, **run)
    seen = []
    there = omct.run_omct(PLATFORM, PARAMETERS, _small(), options, progress=seen.append,
                          mapper=client_mapper(dask_client), **run)
    np.testing.assert_array_equal(there.gain, here.gain)
    np.testing.assert_array_equal(there.phase_deg, here.phase_deg)
    assert there.limits == here.limits and seen[0] == 0.0 and seen[-1] == 1.0
    numpy = omct.run_omct(PLATFORM, PARAMETERS, _small(), omct.OmctOptions(
        chain="platform", measure_time=1.0, settle_time=0.0, fade_time=1.0, compiled=False),
        **run)
    finite = np.isfinite(here.gain)
    assert finite.sum() == 6
    np.testing.assert_allclose(here.gain[finite], numpy.gain[finite], rtol=1e-10)
    np.testing.assert_allclose(here.phase_deg[finite], numpy.phase_deg[finite], atol=1e-8)
