"""Is the MPC real time at 100 Hz, quiet and with one core kept busy? One command, one table.

``PYTHONPATH=src python benchmarks/mpc_realtime.py [--duration 60] [--solvers daqp proxqp
piqp] [--repeats 3] [--table FILE.md] [--docs docs/mpc.md]`` flies JSBSim's AH-1S flight
test (variant 3, the autorotation, the most demanding of the four, from 110 s) and cues it
with :class:`~hexamodel.cueing.mpc.MpcCueing` (compiled, default parameters and budget, each
QP solver in turn), first as the machine is, then while a process this script starts keeps
one core busy (a Python busy loop; killed afterwards), each solver ``--repeats`` times in a
row (a VM's stalls differ from run to run: one run is not the machine). Per solver and
condition, pooled over its runs: the median, 99th and 99.9th percentile and the largest of
the per-sample solve time (linearisation and QP, the time the budget limits), the mean wall
time of a whole sample (``run`` divided by the samples: classical washout, reference,
linearisation, QP, safety layer, cues, perception), the samples over the budget, the
fallback fraction and the worst run's, the highest load average at a run's start, and the
largest share of the machine's CPU time a hypervisor stole during a run (``/proc/stat``'s
``steal``: the VM's stalls, which no code on it can prevent; n/a off Linux); and the CPU
time of a whole sample (``time.process_time``: what it costs whatever the load). The
MPC's own BLAS calls run on one thread (``MpcCueing.run`` limits it). ``--docs PAGE.md``
writes the table between the page's ``<!-- begin: mpc_realtime -->`` and
``<!-- end: mpc_realtime -->`` lines.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import flight  # noqa: E402
from timing import busy_core, cpu_ticks, stolen_share  # noqa: E402

from hexamodel import Platform  # noqa: E402
from hexamodel.cueing.mpc import MpcCueing, MpcParameters  # noqa: E402

BLOCK = "mpc_realtime"


def measure(platform, motion, solver: str) -> dict:
    """One run of the whole flight: its per-sample solve times [ms], fallbacks and costs."""
    cueing = MpcCueing(platform, dt=motion.step, mpc=MpcParameters(compiled=True,
                                                                   solver=solver))
    cueing.run(motion.specific_force[:200], motion.angular_rate[:200])  # warm caches
    cueing.reset()
    load = os.getloadavg()[0]
    ticks, begin, cpu = cpu_ticks(), time.perf_counter(), time.process_time()
    result = cueing.run(motion.specific_force, motion.angular_rate)
    wall = (time.perf_counter() - begin) / motion.time.size
    cpu = (time.process_time() - cpu) / motion.time.size
    return {"load": load, "stolen": stolen_share(ticks, cpu_ticks()),
            "solve": result.solve_time * 1e3, "sample": wall * 1e3,
            "cpu": cpu * 1e3, "fallback": np.asarray(result.fallback, dtype=bool),
            "budget": cueing.mpc.budget * 1e3}


def pooled(solver: str, runs: list[dict]) -> dict:
    """The runs of one solver and condition as one row: percentiles over all their samples,
    samples over the budget and fallbacks summed, the worst run's fallback fraction."""
    solve = np.concatenate([run["solve"] for run in runs])
    fallback = np.concatenate([run["fallback"] for run in runs])
    budget = runs[0]["budget"]
    return {"solver": solver, "runs": len(runs), "load": max(run["load"] for run in runs),
            "samples": solve.size, "median": float(np.median(solve)),
            "p99": float(np.percentile(solve, 99)), "p999": float(np.percentile(solve, 99.9)),
            "max": float(solve.max()), "sample": float(np.mean([r["sample"] for r in runs])),
            "cpu": float(np.mean([r["cpu"] for r in runs])),
            "over": int(np.sum(solve > budget)), "fallback": float(np.mean(fallback)),
            "worst": max(float(np.mean(run["fallback"])) for run in runs),
            "stolen": float(np.max([run["stolen"] for run in runs]))}  # NaN: unknown


def percent(share: float) -> str:
    """A share as a percentage with one decimal, n/a where unknown (NaN)."""
    return "n/a" if np.isnan(share) else f"{100 * share:.1f} %"


def table(rows) -> str:
    lines = ["| condition | solver | runs | load average | samples | median [ms] | 99th [ms] | "
             "99.9th [ms] | max [ms] | whole sample, mean [ms] | whole sample, CPU [ms] | "
             "over budget | fallback | fallback, worst run | CPU time stolen, worst run |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        lines.append(f"| {row['condition']} | {row['solver']} | {row['runs']} | "
                     f"{row['load']:.1f} | "
                     f"{row['samples']} | {row['median']:.2f} | {row['p99']:.2f} | "
                     f"{row['p999']:.2f} | {row['max']:.2f} | {row['sample']:.2f} | "
                     f"{row['cpu']:.2f} | "
                     f"{row['over']} | {100 * row['fallback']:.2f} % | "
                     f"{100 * row['worst']:.2f} % | {percent(row['stolen'])} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--solvers", nargs="+", default=["daqp", "proxqp", "piqp"])
    parser.add_argument("--repeats", type=int, default=3,
                        help="runs of the flight per solver and condition (>= 1)")
    parser.add_argument("--cache", type=Path, help="keep the flown flight here")
    parser.add_argument("--table", type=Path, help="write the markdown table here")
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats must be at least 1, got {args.repeats}")
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    platform = Platform.default()
    motion = flight(3, 110.0, args.duration, args.cache)
    MpcCueing(platform, dt=motion.step, mpc=MpcParameters(compiled=True))  # compile once
    rows = []
    for condition in ("as the machine is", "one core kept busy"):
        with busy_core(condition == "one core kept busy", settle=1.0):
            for solver in args.solvers:
                runs = []
                for _ in range(args.repeats):
                    runs.append(measure(platform, motion, solver))
                    print(f"{condition}, {solver}, run {len(runs)}: 99.9th "
                          f"{np.percentile(runs[-1]['solve'], 99.9):.2f} ms, fallback "
                          f"{100 * np.mean(runs[-1]['fallback']):.2f} %", flush=True)
                rows.append(dict(pooled(solver, runs), condition=condition))
    text = table(rows)
    print("\n" + text)
    if args.table is not None:
        args.table.write_text(text + "\n", encoding="utf-8")
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
