"""How fast the MPC tilts the cab on the other aircraft's flights, with and without the limit.

``PYTHONPATH=src python benchmarks/mpc_tilt_rates.py [--cache DIR]`` cues the flights of
:data:`mpc_flights.OTHER_AIRCRAFT` with the MPC's defaults and with ``weight_tilt_rate=0``
(compiled, no budget) and prints, per flight, the cab's largest roll and pitch rates
[°/s] and its largest tilt [°]. The numbers do not depend on the machine's load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mpc_flights import OTHER_AIRCRAFT, window  # noqa: E402

from hexamodel import Platform  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")
    args = parser.parse_args()
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    print("| flight | tilt-rate limit | largest roll rate [°/s] | largest pitch rate [°/s] "
          "| largest tilt [°] |\n|---|---|---:|---:|---:|")
    for name, script, start, duration in OTHER_AIRCRAFT:
        motion = window(script, start, duration, args.cache).motion
        for label, weight in (("on (default)", MpcParameters().weight_tilt_rate), ("off", 0.0)):
            mpc = MpcParameters(compiled=True, budget=None, weight_tilt_rate=weight)
            result = MpcCueing(platform, dt=motion.step, mpc=mpc).run(motion.specific_force,
                                                                      motion.angular_rate)
            rates = np.degrees(np.abs(result.velocity[:, 3:5])).max(axis=0)
            tilt = np.degrees(np.abs(result.pose[:, 3:5])).max()
            print(f"| {name} | {label} | {rates[0]:.1f} | {rates[1]:.1f} | {tilt:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
