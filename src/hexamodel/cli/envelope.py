"""``hexamodel envelope``: the motion envelope of the platform (the spec-sheet table)."""

from __future__ import annotations

import argparse
import json

from hexamodel.cli.common import add_config_argument, load_config


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "envelope", help="single-DOF excursions, velocities and accelerations",
        description="Print the motion envelope: for surge, sway, heave, roll, pitch and yaw "
        "the excursions from neutral (the other axes at neutral; stroke, joint-angle limits and "
        "leg interference), the largest rate the actuator speed allows at neutral and the "
        "largest acceleration "
        "from rest at neutral the actuator force allows.",
    )
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true",
                        help="print JSON keyed surge ... yaw, each with max, min (negative), "
                        "velocity and acceleration figures, SI units (m, rad)")
    parser.add_argument("--no-interference", action="store_true",
                        help="ignore leg interference (limit by the stroke and the joint-angle "
                        "limits only)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from hexamodel.analysis.envelope import motion_envelope

    platform = load_config(args)
    envelope = motion_envelope(platform, interference=not args.no_interference)
    if args.json:
        print(json.dumps(envelope.to_dict(), indent=2))
    else:
        print(envelope.to_text())
    return 0
