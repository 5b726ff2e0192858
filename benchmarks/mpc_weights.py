"""Does raising any weight destabilise the MPC? Each weight times 10 and 100, on the autorotation.

``PYTHONPATH=src python benchmarks/mpc_weights.py [--cache DIR] [--factors 10 100]
[--docs docs/mpc.md]`` cues JSBSim's AH-1S flight test, variant 3 from 110 s for 60 s (the
autorotation, whose vertical force drives the legs onto the ends of their stroke) with the
default :class:`~hexamodel.cueing.mpc.MpcParameters` (compiled, ``budget=None``) and then
with each weight (each component of a per-axis weight) multiplied by each factor, two runs at
a time on a local Dask cluster. Per run: the perception score's total, the safety layer's
activity, the fallbacks, the largest change of the commanded acceleration from one sample
to the next (translational [m/s²] and rotational [rad/s²]; the flight has no step to
answer, so a large one is the loop's own), the rate chatter (RMS of the cue's angular rate
less its 0.1 s moving average [°/s]), and the legs' largest speed (1 = the actuator's
limit). ``--docs PAGE.md`` writes the table
between the page's ``<!-- begin: mpc_weights -->`` and ``<!-- end: mpc_weights -->`` lines.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import judge, window  # noqa: E402

from hexamodel.analysis.cluster import open_client  # noqa: E402

#: The weights scaled: a field, or one component of a per-axis field (``name.i``).
WEIGHTS = ("weight_force.0", "weight_force.1", "weight_force.2", "weight_rate.0",
           "weight_rate.1", "weight_rate.2", "weight_position", "weight_velocity",
           "weight_attitude.2", "weight_angular_velocity", "weight_acceleration",
           "weight_angular_acceleration", "weight_terminal", "weight_jerk")
WINDOW = (3, 110.0, 60.0)
BLOCK = "mpc_weights"


def scaled(mpc, key: str, factor: float):
    name, _, index = key.partition(".")
    value = getattr(mpc, name)
    if index:
        value = tuple(v * factor if i == int(index) else v for i, v in enumerate(value))
    elif isinstance(value, tuple):
        value = tuple(v * factor for v in value)
    else:
        value = value * factor
    return dataclasses.replace(mpc, **{name: value})


def run(job: tuple[str, float, str]) -> dict:
    key, factor, cache = job
    from hexamodel import Platform
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    flown = window(*WINDOW, Path(cache))
    motion, k = flown.motion, flown.first
    mpc = MpcParameters(compiled=True, budget=None)
    if key:
        mpc = scaled(mpc, key, factor)
    result = MpcCueing(platform, dt=motion.step, mpc=mpc).run(motion.specific_force,
                                                              motion.angular_rate)
    row = judge(platform, flown, result)
    change = np.abs(np.diff(result.acceleration[k:], axis=0)).max(axis=0)
    rate = result.cue_angular_rate[k:]
    width = 10
    smooth = np.array([np.convolve(rate[:, i], np.ones(width) / width, mode="same")
                       for i in range(3)]).T
    chatter = np.degrees(np.sqrt(np.mean((rate - smooth)[width:-width] ** 2)))
    return {"key": key, "factor": factor, "total": row["total"],
            "limited": row["limited_fraction"], "fallback": row["fallback"],
            "translational": float(change[:3].max()), "rotational": float(change[3:].max()),
            "chatter": float(chatter), "speed": row["usage"]["speed"]}


def table(rows: list[dict]) -> str:
    lines = ["| weight | factor | total | safety layer | fallback | largest change of "
             "acceleration per sample [m/s², rad/s²] | rate chatter [°/s] | leg speed |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        field, _, index = r["key"].partition(".")
        name = (f"`{field}[{index}]`" if index else f"`{field}`") if field else "(defaults)"
        factor = f"{r['factor']:g}" if r["key"] else ""
        lines.append(f"| {name} | {factor} | "
                     f"{r['total']:.4f} | {100 * r['limited']:.2f} % | {r['fallback']} | "
                     f"{r['translational']:.2f}, {r['rotational']:.2f} | {r['chatter']:.3f} | "
                     f"{r['speed']:.2f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown window is kept here")
    parser.add_argument("--factors", type=float, nargs="+", default=[10.0, 100.0])
    parser.add_argument("--weights", nargs="+", default=list(WEIGHTS), choices=WEIGHTS)
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    window(*WINDOW, args.cache)
    jobs = [("", 1.0, str(args.cache))] + [(key, factor, str(args.cache))
                                           for key in args.weights for factor in args.factors]
    rows = []
    with open_client(workers=2) as pool:  # a local Dask cluster
        for future in pool.map(run, jobs, pure=False):  # in order
            row = future.result()
            rows.append(row)
            print(f"{row['key'] or 'defaults'} x{row['factor']:g}: total {row['total']:.4f}, "
                  f"safety {100 * row['limited']:.2f} %, change {row['translational']:.2f} "
                  f"{row['rotational']:.2f}, chatter {row['chatter']:.3f} deg/s", flush=True)
    text = table(rows)
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
