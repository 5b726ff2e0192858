"""Wall time of one OMCT (120 runs) per chain, on a local Dask cluster of 2 workers.

    PYTHONPATH=src python3 benchmarks/omct.py [--chain commanded|platform|both] [--workers N]
                                              [--numpy]

The cluster is started (and each worker has built or found the compiled library) before the
clock starts; ``--numpy`` runs the platform chain's servo and RK4 steps in numpy
(``OmctOptions(compiled=False)``) as well, in the same run, for the ratio.

Besides the wall time it prints the CPU time each worker spent on the run: on a loaded
machine the wall time stretches with the load, the CPU time much less, so the largest
worker's CPU time (plus the caller's) is what the wall time comes to on a quiet machine.

Targets: 10 s for the commanded chain, 3 s for the platform chain, on a quiet 2-core machine.
The commanded chain's cost is MotionCueing.run (the washout's loop, compiled); the platform
chain adds the RK4 integration of the servo and the platform's forward dynamics over the
measured periods plus ``lead_time``: all frequencies in lanes of one batch per worker at the
common step (hexamodel.cueing.omct.lanes.run_lanes), about 1 700 steps of a batch of 70, each
step one call of the compiled servo step (hexa_batch_servo_step).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from hexamodel import Platform, WashoutParameters
from hexamodel.analysis.cluster import client_mapper, open_client
from hexamodel.cueing.omct import FREQUENCIES, OmctOptions, run_omct


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--chain", choices=("commanded", "platform", "both"), default="both")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--numpy", action="store_true")
    args = parser.parse_args()
    platform = Platform.default()
    chains = ("commanded", "platform") if args.chain == "both" else (args.chain,)
    with open_client(workers=args.workers) as client:
        client.run(_warm)   # each worker builds (or finds) the library once, before the clock
        for chain in chains:
            _one(platform, chain, args, client, compiled=None)
            if args.numpy and chain == "platform":
                _one(platform, chain, args, client, compiled=False)


def _warm() -> bool:
    from hexamodel._compiled import batch

    return batch.library() is not None


def _one(platform, chain, args, client, compiled) -> None:
    options = OmctOptions(chain=chain, compiled=compiled)
    samples = sum(options.timing(w)[3] for w in FREQUENCIES) * 10
    load = os.getloadavg()[0]
    workers = client.run(_cpu)
    start = time.perf_counter()
    own = _cpu()
    result = run_omct(platform, WashoutParameters(), None, options, workers=args.workers,
                      mapper=client_mapper(client))
    elapsed = time.perf_counter() - start
    own = _cpu() - own
    spent = sorted((client.run(_cpu)[w] - workers[w] for w in workers), reverse=True)
    assert np.all(np.isfinite(result.gain))
    steps = "numpy" if compiled is False else "compiled"
    print(f"{chain:>9} ({steps} steps): {elapsed:6.1f} s wall for 120 runs ({samples} washout "
          f"samples), {args.workers} workers; CPU per worker "
          f"{', '.join(f'{s:.2f}' for s in spent)} s, the caller {own:.2f} s; load average "
          f"{load:.1f} before, {os.getloadavg()[0]:.1f} after, on {os.cpu_count()} cores")


def _cpu() -> float:
    """CPU time [s] of this process so far."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


if __name__ == "__main__":
    main()
