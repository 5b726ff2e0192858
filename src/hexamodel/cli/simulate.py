"""``hexamodel simulate``: fly a trajectory, write the results and report peaks and margins."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.cli.progress import ProgressBar
from hexamodel.errors import AircraftMotionGiven


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate", help="leg lengths, speeds and forces along a trajectory",
        description="Run the platform along a built-in manoeuvre or a trajectory CSV file "
        "(t, x, y, z, roll, pitch, yaw relative to neutral; optional vx ... vyaw, "
        "ax ... ayaw), print per leg the peaks, when they happen and the margins to the "
        "limits, and write the results (CSV: t, leg.length[i], leg.velocity[i], "
        "leg.force[i], jacobian.condition, limits.ok, limits.violations).",
    )
    add_config_argument(parser)
    parser.add_argument("--trajectory", required=True, metavar="NAME|FILE.csv",
                        help="a built-in manoeuvre (see 'hexamodel manoeuvres') or a CSV file")
    parser.add_argument("--out", type=Path, metavar="FILE.csv", help="results CSV to write")
    parser.add_argument("--plot", type=Path, metavar="FILE.png",
                        help="also plot the results (needs matplotlib)")
    parser.add_argument("--sample-rate", type=float, default=100.0, metavar="HZ",
                        help="sample rate of a built-in manoeuvre (default: 100)")
    parser.add_argument("--strict", action="store_true",
                        help="exit with status 1 if any limit is exceeded (with a [drive], "
                        "also if a drive rating is)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from hexamodel.analysis.simulation import simulate
    from hexamodel.io.trajectory_files import load_trajectory

    if not (math.isfinite(args.sample_rate) and args.sample_rate > 0):
        raise ValueError(f"--sample-rate must be finite and positive, got {args.sample_rate}")
    if args.plot is not None:
        common.require("fmu", "matplotlib", purpose="--plot")
    outputs = common.Outputs()
    out = outputs.file(args.out, "--out", suffixes=(".csv",))
    plot = outputs.plot(args.plot, "--plot")
    platform = load_config(args)
    try:
        with common.naming("--trajectory", *common.UNKNOWN_TRAJECTORY):
            trajectory = load_trajectory(args.trajectory, platform,
                                         sample_rate=args.sample_rate)
    except AircraftMotionGiven as error:
        raise ValueError(f"--trajectory: {error.where}: expected the columns "
                         f"{error.expected}, got {', '.join(error.columns)}: this looks like "
                         f"aircraft motion: use hexamodel cue --motion {args.trajectory}"
                         ) from None
    with outputs:
        with ProgressBar(f"simulate {len(trajectory)} samples") as bar:
            result = simulate(platform, trajectory, progress=bar)
        print(f"{trajectory.name}: {len(trajectory)} samples over {trajectory.duration:g} s")
        summary = result.summary()
        print(summary.to_text())  # with the drive's sizing when the platform has a [drive]
        if out is not None:
            result.to_csv(out)
        if plot is not None:
            result.plot(plot)
    if args.out is not None:
        print(f"results: {args.out}")
    if args.plot is not None:
        print(f"plot: {args.plot}")
    drive_ok = summary.drive is None or summary.drive.sized
    return 1 if args.strict and not (result.feasible and drive_ok) else 0
