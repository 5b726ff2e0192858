"""What the flights the MPC's defaults may be chosen on contain, axis by axis.

``PYTHONPATH=src python benchmarks/mpc_training_content.py [--cache DIR] [--end 470]
[--docs PAGE.md]`` cuts AH-1S variants 1 and 2 (the only flights issue #20 lets the defaults
be chosen on) into 60-s windows from 110 s to ``--end`` (the first is the training window
of ``mpc_flights.TRAINING``; before 120 s the variants fly the same lift-off and hover as
variant 3, whose lift-off is held out), perceives each as ``mpc_flights`` judges a window
(from its run-in, scored inside it) and prints, per window and axis, the RMS of the
aircraft's perceived signal divided by the axis's perception threshold (the score's
normaliser is the larger of the two, so below 1 an axis is judged against its threshold).
The held-out flights (``mpc_flights.HELD_OUT`` and ``OTHER_AIRCRAFT``) follow for
comparison: their inputs only, no cueing, so nothing is chosen on them. ``--docs PAGE.md``
writes the table between the page's ``<!-- begin: mpc_training_content -->`` and
``<!-- end: mpc_training_content -->`` lines.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import HELD_OUT, OTHER_AIRCRAFT, STEP, window  # noqa: E402

from hexamodel import AircraftMotion, Platform  # noqa: E402
from hexamodel.analysis.tuning.flights import RUN_IN, Flight, fly_window  # noqa: E402
from hexamodel.cueing.perception import AXES, PerceptionParameters, perceive  # noqa: E402

BLOCK = "mpc_training_content"
LENGTH = 60.0


def cut(whole: AircraftMotion, name: str, start: float, duration: float) -> Flight:
    """The window ``[start, start + duration]`` of a flight flown from 0, with its run-in,
    as :func:`mpc_flights.window` cuts it from a flight flown to the window's end (the
    same samples: JSBSim's flight does not depend on how long it goes on)."""
    half = 0.5 * STEP
    keep = ((whole.time >= start - RUN_IN - half)
            & (whole.time <= start + duration + half))
    return Flight(name, AircraftMotion(whole.time[keep], whole.specific_force[keep],
                                       whole.angular_rate[keep]), start=start)


def content(platform: Platform, flown: Flight):
    """Per axis: RMS of the aircraft's perceived signal over the window / the threshold."""
    motion = flown.motion
    perception = PerceptionParameters()
    perceived = perceive(motion.specific_force, motion.angular_rate, motion.step,
                         platform.gravity, perception).window(flown.first).stacked()
    return np.sqrt(np.mean(perceived**2, axis=0)) / perception.thresholds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")
    parser.add_argument("--end", type=float, default=470.0,
                        help="the last window ends here [s], > 170")
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if not args.end >= 110.0 + LENGTH:
        parser.error(f"--end must be at least {110.0 + LENGTH:g} s, got {args.end:g}")
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    platform = Platform.default()
    windows = [(f"variant {variant}, {start:g}-{start + LENGTH:g} s", variant, start, LENGTH,
                "allowed" + (" (the training window)" if start == 110.0 else ""))
               for variant in (1, 2)
               for start in np.arange(110.0, args.end - LENGTH + 1e-9, LENGTH)]
    windows += [(*flight, "held out") for flight in HELD_OUT + OTHER_AIRCRAFT]
    lines = ["| window | may choose the defaults | " + " | ".join(AXES) + " |",
             "|---|---|" + "---:|" * len(AXES)]
    # each allowed variant flown once, to --end, and cut (not once per window's end)
    whole = {variant: fly_window(f"ah1s_flight_test:{variant}", 0.0, args.end, STEP,
                                 args.cache) for variant in (1, 2)}
    for name, variant, start, duration, use in windows:
        flown = (cut(whole[variant], name, float(start), duration) if use != "held out"
                 else window(variant, start, duration, args.cache))
        ratio = content(platform, flown)
        lines.append(f"| {name} | {use} | " + " | ".join(f"{x:.2f}" for x in ratio) + " |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + ("\n\nRMS of the aircraft's perceived signal over the window, "
                               "divided by the axis's perception threshold.")
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
