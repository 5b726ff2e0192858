"""The made-up steps of surge and sway force, judged by the perception score.

``PYTHONPATH=src python benchmarks/mpc_steps.py [--seconds 20] [--variant LABEL FIELD=VALUE
...] [--docs PAGE.md]`` cues the steps of ``mpc_tilt_rate_rule.py`` (1 and 2 m/s² of surge
and of sway specific force, from rest; made-up inputs, not flights), each held
``--seconds``, with the default classical washout, the MPC's defaults and, with
``--variant`` (repeatable), the MPC with those fields, and prints each step's perception
total (from rest, as ``mpc_choose_defaults.py --steps-weight`` judges them), the sum, and
the largest tilt of the 1 m/s² steps against the tilt whose gravity alone gives that force.
``--docs PAGE.md`` writes the table between the page's ``<!-- begin: mpc_steps -->`` and
``<!-- end: mpc_steps -->`` lines. The numbers do not depend on the machine's load.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import add_variant_option, variants_of  # noqa: E402
from mpc_tilt_rate_rule import DT, ONSET, STEPS, step_input, step_totals  # noqa: E402

from hexamodel import MotionCueing, Platform  # noqa: E402

BLOCK = "mpc_steps"


def largest_tilt(cueing, axis: int, amplitude: float, seconds: float) -> float:
    """The cab's largest tilt [°] (pitch for surge, roll for sway) on one step."""
    cueing.reset()
    pose = cueing.run(*step_input(axis, amplitude, ONSET + round(seconds / DT))).pose
    return math.degrees(float(np.max(np.abs(pose[:, 4 - axis]))))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0,
                        help="how long each step is held [s], > 0")
    add_variant_option(parser)
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if not args.seconds > 0:
        parser.error(f"--seconds must be above 0, got {args.seconds:g}")
    variants = variants_of(args.variant)
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    cueings = {"classical, default": MotionCueing(platform, dt=DT),
               "MPC, defaults": MpcCueing(platform, dt=DT, mpc=MpcParameters(
                   compiled=True, budget=None))}
    for label, fields in variants.items():
        cueings[label] = MpcCueing(platform, dt=DT, mpc=MpcParameters(
            **dict(fields, compiled=True, budget=None)))
    ones = [(name, axis, amplitude) for name, axis, amplitude in STEPS if amplitude == 1.0]
    needed = math.degrees(math.asin(1.0 / platform.gravity))
    lines = ["| cueing | " + " | ".join(f"{name} {amplitude:g} m/s²" for name, _, amplitude
                                        in STEPS) + " | sum | "
             + " | ".join(f"largest tilt, {name} 1 m/s² [°]" for name, _, _ in ones) + " |",
             "|---|" + "---:|" * (len(STEPS) + 1 + len(ones))]
    for label, cueing in cueings.items():
        ok, totals = step_totals(cueing, args.seconds)
        tilts = [largest_tilt(cueing, axis, amplitude, args.seconds)
                 for _, axis, amplitude in ones]
        lines.append(f"| {label}{'' if ok else ' (fallback or safety layer)'} | "
                     + " | ".join(f"{x:.4f}" for x in totals) + f" | **{sum(totals):.4f}** | "
                     + " | ".join(f"{x:.1f}" for x in tilts) + " |")
        print(lines[-1], flush=True)
    lines += ["", f"Perception totals of each step held {args.seconds:g} s (lower is better). "
              f"The tilt whose gravity alone gives 1 m/s²: {needed:.1f}°."]
    text = "\n".join(lines)
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
