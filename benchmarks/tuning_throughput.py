"""Parameter sets evaluated per second: per worker with the compiled core and with numpy,
and by the tuning's Dask evaluator on 1 and 2 workers.

    PYTHONPATH=src python benchmarks/tuning_throughput.py [--sets 16] [--repeats 4]
    PYTHONPATH=src python benchmarks/tuning_throughput.py --algorithm mpc --duration 5 \\
        --run-in 5 --sets 4 --repeats 1

One set is the algorithm's default free parameters drawn at random (seeded) inside their
bounds, cued, perceived, scored and its legs simulated over two AH-1S flights (variants 1 and
2, a window from 110 s, by default 60 s of it after a 30 s run-in: 9,000 samples each at
100 Hz, 6,000 scored): one task on a LocalCluster of worker processes with one thread each.
Both clusters run in the same process, on the same sets, their batches alternating; the best
rate of each, their ratio and the load average are printed.

Per worker, first: the sets evaluated one after the other in this process with the
compiled batch core and with numpy (``HEXAMODEL_NO_NATIVE_CORE=1``, the core's
``compiled=False``; the compiled washout cueing runs in both), alternating; the best rate
of each and their ratio (the target: 3x).
"""

from __future__ import annotations

import argparse
import os
import tempfile

import numpy as np
from timing import best_rates, compiled_and_numpy_rates

from hexamodel import Platform, WashoutParameters
from hexamodel.analysis import cluster, tuning


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=4)
    parser.add_argument("--algorithm", choices=tuning.ALGORITHMS, default="classical")
    parser.add_argument("--duration", type=float, default=60.0, help="window [s]")
    parser.add_argument("--run-in", type=float, default=tuning.RUN_IN, help="[s]")
    args = parser.parse_args()
    tuning.require(args.algorithm)
    with tempfile.TemporaryDirectory() as cache:
        flights = tuning.load_flights(("ah1s_flight_test:1", "ah1s_flight_test:2"),
                                      start=110.0, duration=args.duration, step=0.01,
                                      cache=cache, run_in=args.run_in)
    start = WashoutParameters()
    problem = tuning.TuningProblem(Platform.default(), start,
                                   tuning.default_variables(start, args.algorithm), flights,
                                   algorithm=args.algorithm).prepare()
    bounds = problem.bounds
    X = bounds[:, 0] + np.random.default_rng(1).random((args.sets, len(bounds))) * (
        bounds[:, 1] - bounds[:, 0])
    samples = sum(f.motion.time.size for f in flights)
    scored = sum(f.window.time.size for f in flights)
    print(f"{args.algorithm}: {args.sets} parameter sets, each over {len(flights)} flights "
          f"({samples} samples cued, {scored} scored); {args.repeats} alternating repeats, "
          f"best of each; load average {os.getloadavg()[0]:.1f} at the start")
    per_worker = compiled_and_numpy_rates(problem.evaluate, X, args.repeats)
    for mode, value in per_worker.items():
        print(f"one worker, {mode} core: {value:.2f} sets/s")
    print(f"ratio compiled / numpy: {per_worker['compiled'] / per_worker['numpy']:.1f}")
    best = best_rates(lambda client: cluster.DaskEvaluator(client, problem), X, args.repeats)
    for n, value in best.items():
        print(f"{n} worker(s): {value:.3g} sets/s")
    print(f"ratio 2 workers / 1 worker: {best[2] / best[1]:.2f}; load average "
          f"{os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
