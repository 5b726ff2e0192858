"""Designs evaluated per second: per worker with the compiled core and with numpy, and by
the design optimisation's Dask evaluator on 1 and 2 workers.

    PYTHONPATH=src python benchmarks/design_throughput.py [--designs 24] [--repeats 4]

One design is the default platform's variables drawn at random inside the default bounds,
flown over every built-in manoeuvre at 100 Hz (objectives peak_force and workspace_volume,
all constraints). Per worker: the designs evaluated one after the other in this process,
with the compiled batch core and with numpy (``HEXAMODEL_NO_NATIVE_CORE=1``, the core's
``compiled=False``), alternating; the best rate of each and their ratio (the target: 4x).
On Dask: one task on a LocalCluster of worker processes with one thread each; both clusters
run in the same process, on the same designs, their batches alternating; the best rate of
each and their ratio are printed.
"""

from __future__ import annotations

import argparse
import os

from timing import best_rates, compiled_and_numpy_rates

from hexamodel import Platform, list_manoeuvres
from hexamodel.analysis import cluster, design


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=24)
    parser.add_argument("--repeats", type=int, default=4)
    args = parser.parse_args()
    platform = Platform.default()
    problem = design.DesignProblem(platform, design.default_variables(platform),
                                   ("peak_force", "workspace_volume"),
                                   design.load_motions(list_manoeuvres(), 100.0))
    X = design.latin_hypercube(problem, args.designs, seed=1)
    samples = sum(m.time.size for m in problem.motions)
    print(f"{args.designs} designs, each over {len(problem.motions)} manoeuvres "
          f"({samples} samples); {args.repeats} alternating repeats, best of each; load "
          f"average {os.getloadavg()[0]:.1f} at the start")
    per_worker = compiled_and_numpy_rates(problem.evaluate, X, args.repeats)
    for mode, value in per_worker.items():
        print(f"one worker, {mode} core: {value:.2f} designs/s")
    print(f"ratio compiled / numpy: {per_worker['compiled'] / per_worker['numpy']:.1f}")
    best = best_rates(lambda client: cluster.DaskEvaluator(client, problem), X, args.repeats)
    for n, value in best.items():
        print(f"{n} worker(s): {value:.2f} designs/s")
    print(f"ratio 2 workers / 1 worker: {best[2] / best[1]:.2f}; load average "
          f"{os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
