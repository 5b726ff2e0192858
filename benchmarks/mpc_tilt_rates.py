"""How fast the MPC tilts the cab on the other aircraft's flights, with and without the limit.

``PYTHONPATH=src python benchmarks/mpc_tilt_rates.py [--cache DIR] [--trace N [--until S]]``
cues the flights of :data:`mpc_flights.OTHER_AIRCRAFT` with the MPC's defaults and with
``weight_tilt_rate=0`` (compiled, no budget) and prints, per flight, the cab's largest roll
and pitch rates [°/s] and its largest tilt [°]. With ``--trace N`` it prints instead the
first ``--until`` seconds (default 15) of flight ``N`` (0-3, in that order) every 0.5 s: the
aircraft's surge force, and for the default classical washout and the MPC's defaults the
cab's pitch, pitch rate and surge force at the head, the part of that force its tilt's
gravity gives, and (MPC) the cab's surge position. The numbers do not depend on the load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mpc_flights import OTHER_AIRCRAFT, window  # noqa: E402

from hexamodel import Platform  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")
    parser.add_argument("--trace", type=int, choices=range(len(OTHER_AIRCRAFT)),
                        metavar="N", help="trace flight N (0-3) instead")
    parser.add_argument("--until", type=float, default=15.0, help="the trace's end [s], > 0")
    args = parser.parse_args()
    if not args.until > 0:
        parser.error(f"--until must be above 0 s, got {args.until:g}")
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    if args.trace is not None:
        trace(platform, OTHER_AIRCRAFT[args.trace], args.cache, args.until)
        return
    print("| flight | tilt-rate limit | largest roll rate [°/s] | largest pitch rate [°/s] "
          "| largest tilt [°] |\n|---|---|---:|---:|---:|")
    for name, script, start, duration in OTHER_AIRCRAFT:
        motion = window(script, start, duration, args.cache).motion
        for label, weight in (("on (default)", MpcParameters().weight_tilt_rate), ("off", 0.0)):
            mpc = MpcParameters(compiled=True, budget=None, weight_tilt_rate=weight)
            result = MpcCueing(platform, dt=motion.step, mpc=mpc).run(motion.specific_force,
                                                                      motion.angular_rate)
            rates = np.degrees(np.abs(result.velocity[:, 3:5])).max(axis=0)
            tilt = np.degrees(np.abs(result.pose[:, 3:5])).max()
            print(f"| {name} | {label} | {rates[0]:.1f} | {rates[1]:.1f} | {tilt:.1f} |",
                  flush=True)


def trace(platform: Platform, flight, cache: Path, until: float) -> None:
    """The first ``until`` seconds of ``flight``, every 0.5 s (module docstring)."""
    from hexamodel import MotionCueing
    from hexamodel.cueing.cues import pilot_cues
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    name, script, start, duration = flight
    motion = window(script, start, duration, cache).motion
    force, rate = motion.specific_force, motion.angular_rate
    runs = {"classical": MotionCueing(platform, dt=motion.step).run(force, rate),
            "MPC": MpcCueing(platform, dt=motion.step, mpc=MpcParameters(
                compiled=True, budget=None)).run(force, rate)}
    still = np.zeros_like(runs["MPC"].pose)
    # the tilt's part: the head's force with the cab held still at the same pose
    tilt = {label: pilot_cues(platform, run.pose, still, still, np.zeros(3))[0][:, 0]
            for label, run in runs.items()}
    print(f"{name}: surge force f_x [m/s²]; pitch [°], pitch rate [°/s]\n\n"
          "| t [s] | aircraft f_x | classical: pitch | rate | f_x | of it tilt | "
          "MPC: pitch | rate | f_x | of it tilt | surge [m] |\n|" + "---:|" * 11)
    every = round(0.5 / motion.step)
    for k in range(0, motion.time.size, every):
        if motion.time[k] > until + 1e-9:
            break
        cells = [f"{motion.time[k]:.1f}", f"{force[k, 0]:.2f}"]
        for label, run in runs.items():
            cells += [f"{np.degrees(run.pose[k, 4]):.2f}",
                      f"{np.degrees(run.velocity[k, 4]):.2f}",
                      f"{run.cue_specific_force[k, 0]:.2f}", f"{tilt[label][k]:.2f}"]
        cells.append(f"{runs['MPC'].pose[k, 0]:.3f}")
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
