"""What checking the constraints between grid points only near now saves: A against B, one run.

``PYTHONPATH=src python benchmarks/mpc_checked_middles.py [--middles 12 3] [--rounds 3]
[--duration 60] [--busy] [--docs docs/mpc.md]`` cues JSBSim's AH-1S flight test (variant 3,
the autorotation, from 110 s) with :class:`~hexamodel.cueing.mpc.MpcCueing` (compiled,
default parameters and budget, DAQP) for each value of ``mpc.checked_middles`` in turn,
alternating, ``--rounds`` times (so that the machine's load falls on every variant alike),
with one core kept busy by a process this script starts if ``--busy``. Per variant, summed
over the rounds: the QP's rows, the CPU time of a whole sample (``time.process_time``), the
QP iterations a sample, the median and 99.9th percentile of the solve time, the fallback
fraction, and the CPU time's ratio to the first variant's. Then, once per variant (no
budget, so the load changes nothing): the legs' largest stroke and speed as simulated
(1 = the limit), the safety layer's activity, the QPs that failed, and the perception total
of the window (``mpc_flights.judge``). ``--docs PAGE.md`` writes the table
between the page's ``<!-- begin: mpc_checked_middles -->`` and ``<!-- end: ... -->`` lines.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import flight, judge  # noqa: E402
from timing import busy_core  # noqa: E402

from hexamodel import Platform  # noqa: E402
from hexamodel.analysis.tuning.flights import Flight  # noqa: E402
from hexamodel.cueing.mpc import MpcCueing, MpcParameters  # noqa: E402

BLOCK = "mpc_checked_middles"


def timed(platform, motion, mpc: MpcParameters) -> dict:
    cueing = MpcCueing(platform, dt=motion.step, mpc=mpc)
    cueing.run(motion.specific_force[:200], motion.angular_rate[:200])  # warm caches
    cueing.reset()
    cpu = time.process_time()
    result = cueing.run(motion.specific_force, motion.angular_rate)
    return {"cpu": time.process_time() - cpu, "samples": motion.time.size,
            "solve": result.solve_time * 1e3, "fallback": result.fallback,
            "iterations": result.iterations}


def quality(platform, motion, mpc: MpcParameters) -> dict:
    cueing = MpcCueing(platform, dt=motion.step, mpc=dataclasses.replace(mpc, budget=None))
    row = judge(platform, Flight("variant 3 from rest", motion), cueing.run(
        motion.specific_force, motion.angular_rate))
    return {"total": row["total"], "stroke": row["usage"]["stroke"],
            "speed": row["usage"]["speed"], "limited": row["limited_fraction"],
            "qp_failed": row["fallback"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--middles", type=int, nargs="+", default=[12, 3])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--busy", action="store_true", help="keep one core busy meanwhile")
    parser.add_argument("--cache", type=Path, help="keep the flown flight here")
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    variants = [MpcParameters(compiled=True, checked_middles=m) for m in args.middles]
    platform = Platform.default()
    motion = flight(3, 110.0, args.duration, args.cache)
    qp_rows = [MpcCueing(platform, dt=motion.step, mpc=mpc).qp_size[1]  # compile once
               for mpc in variants]
    runs: list[list[dict]] = [[] for _ in variants]
    with busy_core(args.busy):
        for round_ in range(args.rounds):
            for index, mpc in enumerate(variants):
                run = timed(platform, motion, mpc)
                runs[index].append(run)
                print(f"round {round_ + 1}, checked_middles {mpc.checked_middles}: "
                      f"{1e3 * run['cpu'] / run['samples']:.2f} ms CPU a sample, "
                      f"fallback {100 * np.mean(run['fallback']):.2f} %", flush=True)
    rows = []
    for mpc, variant, qp in zip(variants, runs, qp_rows, strict=True):
        cpu = sum(r["cpu"] for r in variant) / sum(r["samples"] for r in variant) * 1e3
        solve = np.concatenate([r["solve"] for r in variant])
        rows.append({"middles": mpc.checked_middles,
                     "rows": qp,
                     "cpu": cpu, "iterations": float(np.mean(np.concatenate(
                         [r["iterations"] for r in variant]))),
                     "median": float(np.median(solve)),
                     "p999": float(np.percentile(solve, 99.9)),
                     "fallback": float(np.mean(np.concatenate([r["fallback"]
                                                               for r in variant]))),
                     **quality(platform, motion, mpc)})
    lines = [f"{args.rounds} alternating rounds of {args.duration:g} s"
             f"{', one core kept busy' if args.busy else ''}:", "",
             "| checked middles | QP rows | CPU a sample [ms] | ratio | QP iterations a sample "
             "| solve median [ms] | solve 99.9th [ms] | fallback | leg stroke | leg speed | "
             "safety layer | QP failed (no budget) | perception total |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        lines.append(f"| {row['middles']} | {row['rows']} | {row['cpu']:.2f} | "
                     f"{row['cpu'] / rows[0]['cpu']:.2f} | {row['iterations']:.2f} | "
                     f"{row['median']:.2f} | {row['p999']:.2f} | "
                     f"{100 * row['fallback']:.2f} % | {row['stroke']:.3f} | "
                     f"{row['speed']:.3f} | {100 * row['limited']:.2f} % | {row['qp_failed']} | "
                     f"{row['total']:.4f} |")
    text = "\n".join(lines)
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
