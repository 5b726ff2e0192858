"""The flights and the judging shared by the MPC benchmarks (``mpc_scores.py``,
``mpc_choose_defaults.py``): AH-1S windows flown once and cached, cueing runs scored by the
perception model, with the legs' usage and the safety layer's activity.

A scored window is judged as ``hexamodel tune`` judges a flight (:func:`window`): cued and
perceived from ``RUN_IN`` (30 s) before the window (at most from 0 s, where the aircraft
stands on the ground), scored and counted against the limits only inside it, so its first
seconds are not a start from rest the flight never makes.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from hexamodel import Platform, simulate  # noqa: E402
from hexamodel.analysis.tuning.flights import RUN_IN, Flight, fly_window  # noqa: E402
from hexamodel.cueing.perception import PerceptionParameters, perceive, score_cues  # noqa: E402
from hexamodel.trajectories.trajectory import Trajectory  # noqa: E402

#: (name, variant, start [s], duration [s]): the windows the MPC's defaults were chosen on
#: (those the classical tuning of docs/tuning.md trains on) and the held-out ones.
TRAINING = (("variant 1, 110-170 s", 1, 110.0, 60.0), ("variant 2, 110-170 s", 2, 110.0, 60.0))
HELD_OUT = (("variant 3, 110-170 s", 3, 110.0, 60.0), ("variant 4, 110-170 s", 4, 110.0, 60.0),
            ("lift-off, 0-60 s", 3, 0.0, 60.0))
#: Held out too: other aircraft, four of JSBSim's own scripts (chosen by their names before
#: any was cued: three manoeuvres in trimmed flight and a takeoff run from standstill), each
#: from its start for its whole run, at most 60 s, perceived from the steady state of its
#: first sample as ``hexamodel cue --score`` perceives a flight.
OTHER_AIRCRAFT = (("737, rudder kick, 0-20 s", "rudder_kick", 0.0, 20.0),
                  ("737, steady turn, 0-60 s", "737_cruise_steady_turn", 0.0, 60.0),
                  ("C172, elevator doublet, 0-40 s", "c172_elevator_doublet", 0.0, 40.0),
                  ("C172, takeoff run, 0-60 s", "c1723", 0.0, 60.0))
#: A second set of other aircraft, held out too, chosen by a rule written before any was cued
#: (docs/mpc.md, "A second set of other aircraft"): the JSBSim scripts that name a flight or
#: test of a piloted airplane not used above (B747_script1, c3101, f16_test, L410, T37, T38,
#: p51d_tail_wind), each from 10 to 70 s (several start untrimmed: a free fall and 7-8 g in
#: their first second), left out only if JSBSim does not fly it to 70 s (L410 ends at 10 s,
#: p51d_tail_wind at 30 s) or the window's specific force passes 3 g (none does).
FRESH_AIRCRAFT = (("747, script 1, 10-70 s", "B747_script1", 10.0, 60.0),
                  ("Cessna 310, c3101, 10-70 s", "c3101", 10.0, 60.0),
                  ("F-16, test, 10-70 s", "f16_test", 10.0, 60.0),
                  ("T-37, 10-70 s", "T37", 10.0, 60.0),
                  ("T-38, 10-70 s", "T38", 10.0, 60.0))
STEP = 0.01


def add_window_options(parser) -> None:
    """The options of a benchmark that compares with the tuned washout on these windows:
    ``--tuned`` (the classical tuning's folder) and ``--cache`` (the flown windows)."""
    parser.add_argument("--tuned", type=Path, required=True,
                        help="the classical tuning's directory (tuned first if empty)")
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")


def add_variant_option(parser) -> None:
    """``--variant LABEL [FIELD=VALUE ...]`` (repeatable): one more MPC row each
    (:func:`variants_of` reads them)."""
    parser.add_argument("--variant", nargs="+", action="append", default=[],
                        metavar="LABEL [FIELD=VALUE]", help="one more MPC row, 'MPC, LABEL', "
                        "with these MpcParameters fields (repeatable)")


def variants_of(items: list[list[str]]) -> dict[str, dict]:
    """``--variant``'s rows: ``{"MPC, LABEL": {field: value}}``, values as Python literals."""
    import ast

    return {f"MPC, {label}": {key: ast.literal_eval(value) for key, value in
                              (item.split("=", 1) for item in fields)}
            for label, *fields in items}


def flight(variant: int, start: float, duration: float, cache: Path | None = None):
    """The AH-1S flight test's motion in ``[start, start + duration)`` at 100 Hz (flown once
    and kept in ``cache``): an AircraftMotion."""
    from hexamodel import AircraftMotion
    from hexamodel.io.jsbsim import SAMPLING_VERSION

    path = None if cache is None else cache / (f"ah1s_{variant}_{start:g}_{duration:g}"
                                               f"-r{SAMPLING_VERSION}.npz")
    if path is not None and path.exists():
        data = np.load(path)
        return AircraftMotion(data["time"], data["force"], data["rate"])
    from hexamodel.io.jsbsim import fly

    motion = fly("ah1s_flight_test", start + duration, STEP,
                 {"simulation/test-variant": variant}).motion
    keep = (motion.time >= start - 1e-9) & (motion.time < start + duration - 1e-9)
    motion = AircraftMotion(motion.time[keep] - motion.time[keep][0],
                            motion.specific_force[keep], motion.angular_rate[keep])
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, time=motion.time, force=motion.specific_force, rate=motion.angular_rate)
    return motion


def window(variant: int | str, start: float, duration: float,
           cache: Path | None = None) -> Flight:
    """The window ``[start, start + duration)`` of the AH-1S flight test's variant (or, for a
    string, of that JSBSim script: :data:`OTHER_AIRCRAFT`) with its run-in (:data:`RUN_IN`
    before it, at most from 0 s), as ``hexamodel tune`` cuts it
    (``hexamodel.analysis.tuning.fly_window``; the whole flight flown once and kept in
    ``cache``)."""
    spec = variant if isinstance(variant, str) else f"ah1s_flight_test:{variant}"
    label = variant if isinstance(variant, str) else f"variant {variant}"
    motion = fly_window(spec, start, duration, STEP, cache, RUN_IN)
    return Flight(f"{label}, {start:g}-{start + duration:g} s", motion, start=start)


def perception_score(platform: Platform, flight: Flight, force: np.ndarray,
                     rate: np.ndarray):
    """The perception score (a ``CueScore``) of the cue ``force``, ``rate`` ((T, 3) each, the
    whole ``flight.motion``'s samples) over the window: perceived from the run-in's start,
    scored from the window's (``flight.first``)."""
    motion, k = flight.motion, flight.first
    perception = PerceptionParameters()
    aircraft = perceive(motion.specific_force, motion.angular_rate, motion.step,
                        platform.gravity, perception).window(k)
    cue = perceive(force, rate, motion.step, platform.gravity, perception).window(k)
    return score_cues(aircraft, cue, motion.step, perception)


def shown(value: float | None, form: str) -> str:
    """``value`` as ``form`` formats it, ``n/a`` where it is not defined (None, NaN: the
    correlation of an axis without signal, which ``judge`` keeps as None, JSON's null)."""
    return "n/a" if value is None or math.isnan(value) else format(value, form)


def judge(platform: Platform, flight: Flight, result, legs: bool = True) -> dict:
    """Perception score (total, per-axis normalised errors, correlations: None where not
    defined, see :func:`shown`), safety-layer activity, fallbacks and the legs' largest
    stroke, speed and force usage (1 = limit) of ``result``, the cueing of the whole
    ``flight.motion``, over the window (from ``flight.first``): perceived from the run-in's
    start, scored from the window's, as ``hexamodel tune`` scores a flight."""
    motion, k = flight.motion, flight.first
    score = perception_score(platform, flight, result.cue_specific_force, result.cue_angular_rate)
    row = {"total": score.total,
           "axes": dict(score.normalised),
           "correlation": {axis: axis_score["correlation"]
                           for axis, axis_score in score.to_dict()["axes"].items()},
           "limited_fraction": float(np.mean(np.asarray(result.limited)[k:])),
           "fallback": int(np.sum(getattr(result, "fallback", np.zeros(motion.time.size))[k:]))}
    if legs:
        trajectory = Trajectory.from_relative(motion.time[k:], result.pose[k:],
                                              result.velocity[k:], result.acceleration[k:],
                                              platform.neutral_pose, "cue")
        simulated = simulate(platform, trajectory)
        row["usage"] = simulated.peak_usage()
        row["legs_within_limits"] = bool(simulated.feasible)
    return row
