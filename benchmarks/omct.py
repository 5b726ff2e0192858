"""Wall time of one OMCT (120 runs) per chain, on a local Dask cluster of 2 workers.

    PYTHONPATH=src python3 benchmarks/omct.py [--chain commanded|platform] [--workers N]
                                              [--numpy]

The cluster is started (and its workers warmed up) before the clock starts; ``--numpy`` runs
the platform chain's servo and RK4 steps in numpy (``OmctOptions(compiled=False)``).

Targets: 10 s for the commanded chain and 60 s for the platform chain on a 2-core machine.
The commanded chain's cost is MotionCueing.run (the washout's loop); the platform chain adds
the RK4 integration of the servo and the platform's forward dynamics over the measured
periods plus ``lead_time``: all frequencies in lanes of one batch per worker at the common
step (hexamodel.cueing.omct._run_lanes), about 6 400 steps of a batch of 20.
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
            _one(platform, chain, args, client)


def _warm() -> bool:
    from hexamodel._compiled import batch

    return batch.library() is not None


def _one(platform, chain, args, client) -> None:
    options = OmctOptions(chain=chain, compiled=False if args.numpy else None)
    samples = sum(options.timing(w)[3] for w in FREQUENCIES) * 10
    load = os.getloadavg()[0]
    start = time.perf_counter()
    cpu = _cpu()
    result = run_omct(platform, WashoutParameters(), None, options, workers=args.workers,
                      mapper=client_mapper(client))
    elapsed = time.perf_counter() - start
    cpu = _cpu() - cpu
    assert np.all(np.isfinite(result.gain))
    print(f"{chain:>9}: {elapsed:6.1f} s for 120 runs ({samples} washout samples, "
          f"{samples / elapsed:,.0f} samples/s overall), {args.workers} workers, "
          f"load average before {load:.1f} on {os.cpu_count()} cores; CPU {cpu:.1f} s "
          f"in all (on a loaded machine the wall time is longer than CPU / workers)")


def _cpu() -> float:
    """CPU time [s] of this process and its finished children (not the cluster's workers,
    which outlive the run: this counts the caller's share only)."""
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                        resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


if __name__ == "__main__":
    main()
