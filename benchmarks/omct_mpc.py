"""The OMCT of the MPC against the classical washout's (commanded chain): cost and Bode plot.

    PYTHONPATH=src python3 benchmarks/omct_mpc.py --dir /tmp/omct_mpc [--frequencies K ...]
        [--tests N ...] [--workers 2] [--scale 1] [--png docs/omct_mpc.png]
        [--docs docs/mpc.md]

Runs :func:`hexamodel.cueing.omct.run_omct` with ``algorithm="mpc"`` (the default
``MpcParameters``, compiled, no time budget) one frequency at a time, on ``--workers``
workers of a local Dask cluster, and keeps each frequency's result in ``DIR/mpc_K.json``
with its wall and CPU time (``time.process_time`` of the worker: what the run costs whatever
the machine's load) as it
finishes (a run that is stopped keeps what it finished; one that is started again skips the
frequencies already there). Then the classical washout's OMCT at the same frequencies
(seconds), the cost (samples, CPU per sample, and the wall time two workers of a quiet
machine would take: the frequencies' CPU times scheduled longest first on two cores, as
``run_omct`` orders them; and the same for the whole OMCT, every frequency and test, at this
run's CPU per sample), the gains of both, and with ``--png`` both overlaid
(:func:`hexamodel.plotting.omct.omct_comparison_figure`); ``--docs PAGE.md`` writes the
tables between the page's ``<!-- begin: omct_mpc -->`` and ``<!-- end: omct_mpc -->`` lines.
``--plot-only`` redraws from ``DIR``.
"""

from __future__ import annotations

import argparse
import heapq
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402

from hexamodel import Platform, WashoutParameters  # noqa: E402
from hexamodel.cueing import omct  # noqa: E402

BLOCK = "omct_mpc"


def one(k: int, scale: float, tests: tuple[int, ...] | None = None
        ) -> tuple[int, dict, float, float]:
    options = omct.OmctOptions(chain="commanded", algorithm="mpc")
    start, cpu = time.perf_counter(), time.process_time()
    result = omct.run_omct(Platform.default(), WashoutParameters(),
                           omct.read_amplitudes() * scale, options, workers=1,
                           frequencies=(k,), tests=tests)
    return k, result.to_dict(), time.perf_counter() - start, time.process_time() - cpu


def merge(parts: list[dict]) -> omct.OmctResult:
    """One OmctResult from per-frequency results' dictionaries (NaN where none ran)."""
    shape = (len(omct.TESTS), len(omct.FREQUENCIES))
    gain, phase, distortion, amplitude = (np.full(shape, np.nan) for _ in range(4))
    limits = [[() for _ in omct.FREQUENCIES] for _ in omct.TESTS]
    for part in parts:
        for i, entry in enumerate(part["tests"]):
            for k in range(len(omct.FREQUENCIES)):
                if entry["gain"][k] is None:
                    continue
                gain[i, k], phase[i, k] = entry["gain"][k], entry["phase_deg"][k]
                distortion[i, k], amplitude[i, k] = entry["distortion"][k], entry["amplitude"][k]
                limits[i][k] = tuple(entry["limits"][k])
    return omct.OmctResult(np.array(omct.FREQUENCIES), "commanded", omct.TESTS, amplitude,
                           gain, phase, distortion, tuple(tuple(r) for r in limits), "mpc")


def makespan(seconds: list[float], workers: int) -> float:
    """Wall time of jobs of these durations on ``workers`` cores, longest first, each to
    the core that is free first."""
    cores = [0.0] * workers
    for duration in sorted(seconds, reverse=True):
        heapq.heappush(cores, heapq.heappop(cores) + duration)
    return max(cores)


def samples_of(options: omct.OmctOptions, k: int, runs: int) -> int:
    return runs * (options.timing(omct.FREQUENCIES[k])[3] + 2)


def tables(parts: list[dict], classical: omct.OmctResult, mpc: omct.OmctResult,
           ran: list[int], runs: int, load: float | None) -> str:
    options = omct.OmctOptions(chain="commanded")
    samples = sum(samples_of(options, k, runs) for k in ran)
    cpu = [p.get("cpu_time_s", float("nan")) for p in parts]
    wall = sum(p["wall_time_s"] for p in parts)
    lines = ["| frequencies | tests | samples | CPU [s] | CPU per sample [ms] | "
             "wall, 2 workers, projected [s] | wall of the workers, this run [s] | "
             "load average |", "|---|---:|---:|---:|---:|---:|---:|---:|",
             f"| {len(ran)} | {runs} | {samples} | {sum(cpu):.0f} | "
             f"{1e3 * sum(cpu) / max(samples, 1):.2f} | {makespan(cpu, 2):.0f} | {wall:.0f} | "
             f"{'' if load is None else f'{load:.1f}'} |"]
    # The whole OMCT (every frequency, every test) at this run's CPU per sample: each
    # frequency's runs one job, longest first on two workers (as run_omct orders them).
    per_sample = sum(cpu) / max(samples, 1)
    every = range(len(omct.FREQUENCIES))
    whole = [samples_of(options, k, len(omct.TESTS)) * per_sample for k in every]
    lines += [f"| all {len(omct.FREQUENCIES)} (projected) | {len(omct.TESTS)} | "
              f"{sum(samples_of(options, k, len(omct.TESTS)) for k in every)} | "
              f"{sum(whole):.0f} | {1e3 * per_sample:.2f} | {makespan(whole, 2):.0f} | | |",
              ""]
    omegas = " | ".join(f"{omct.FREQUENCIES[k]:.3g}" for k in ran)
    lines += [f"| test | cueing | {omegas} |", "|---|---|" + "---:|" * len(ran)]
    for i, test in enumerate(omct.TESTS):
        if np.all(np.isnan(mpc.gain[i])):
            continue
        for name, result in (("classical", classical), ("MPC", mpc)):
            cells = " | ".join(f"{result.gain[i, k]:.3g}{'*' if result.limited[i, k] else ''}"
                               for k in ran)
            lines.append(f"| {test.number} {test.input} → {test.output} | {name} | {cells} |")
    lines.append("")
    lines.append("Gains (output/input amplitude at the input's frequency [rad/s]); `*`: a limit "
                 "acted (classical: safety layer or tilt limits; MPC: safety layer, fallback "
                 "or one of its own bounds reached).")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, required=True)
    parser.add_argument("--frequencies", type=int, nargs="+", default=list(range(12)))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--tests", type=int, nargs="+", help="only these tests (1-10)")
    parser.add_argument("--png", type=Path)
    parser.add_argument("--docs", type=Path, help="write the tables into this page's block")
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    if args.png is not None and not args.png.parent.is_dir():
        raise SystemExit(f"--png: no such directory: {args.png.parent}")
    args.dir.mkdir(parents=True, exist_ok=True)
    tag = "" if args.scale == 1.0 else f"_x{args.scale:g}"
    todo = [k for k in args.frequencies if not (args.dir / f"mpc{tag}_{k}.json").is_file()]
    options = omct.OmctOptions(chain="commanded")
    runs = 10 if args.tests is None else len(args.tests)
    load = None
    if todo and not args.plot_only:
        # Longest runs first, as run_omct orders them.
        todo.sort(key=lambda k: -options.timing(omct.FREQUENCIES[k])[3])
        load = os.getloadavg()[0]
        print(f"load average {load:.1f} on {os.cpu_count()} cores; {args.workers} workers",
              flush=True)
        start = time.perf_counter()
        from distributed import as_completed

        from hexamodel.analysis.cluster import open_client

        with open_client(workers=args.workers) as client:  # a local Dask cluster
            tests = None if args.tests is None else tuple(args.tests)
            futures = [client.submit(one, k, args.scale, tests, pure=False) for k in todo]
            for future in as_completed(futures):
                k, data, seconds, cpu = future.result()
                data["wall_time_s"], data["cpu_time_s"] = seconds, cpu
                (args.dir / f"mpc{tag}_{k}.json").write_text(json.dumps(data),
                                                              encoding="utf-8")
                samples = samples_of(options, k, runs)
                print(f"k={k:2d} ({omct.FREQUENCIES[k]:.3g} rad/s): {seconds:7.1f} s wall, "
                      f"{cpu:7.1f} s CPU for {samples} samples "
                      f"({1e3 * cpu / samples:.2f} ms CPU/sample); "
                      f"{time.perf_counter() - start:.0f} s so far", flush=True)
    parts = [json.loads(path.read_text(encoding="utf-8"))
             for path in sorted(args.dir.glob(f"mpc{tag}_*.json"))]
    ran = sorted({k for p in parts for t in p["tests"] for k, g in enumerate(t["gain"])
                  if g is not None})
    mpc = merge(parts)
    classical = omct.run_omct(Platform.default(), WashoutParameters(),
                              omct.read_amplitudes() * args.scale, options,
                              frequencies=tuple(ran),
                              tests=None if args.tests is None else tuple(args.tests))
    text = tables(parts, classical, mpc, ran, runs, load)
    print(text)
    write_blocks(args.docs, {BLOCK: text})
    if args.png is not None:
        from hexamodel.plotting.omct import omct_comparison_figure

        title = f"OMCT, commanded chain: classical washout vs MPC (amplitudes x {args.scale:g})"
        omct_comparison_figure({"classical washout": classical, "MPC": mpc},
                               title=title).savefig(args.png, dpi=70)
        print(f"plot: {args.png}")


if __name__ == "__main__":
    main()
