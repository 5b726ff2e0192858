"""How the MPC's default parameters were chosen: a coordinate search on the training flights.

``PYTHONPATH=src python benchmarks/mpc_choose_defaults.py --cache DIR [--rounds 2]
[--start key=value ...]`` cues the AH-1S flight test's training windows
(:data:`mpc_flights.TRAINING`: variants 1 and 2, 110-170 s, the windows the classical tuning
of ``docs/tuning.md`` trains on; variants 3 and 4 are never looked at here) with
:class:`~hexamodel.cueing.mpc.MpcCueing` (compiled, ``budget=None``) and minimises the sum of
their perception-score totals by changing one :class:`MpcParameters` field at a time by the
factors below, keeping a change only if it lowers the objective with no safety-layer activity
and every leg within its limits. Prints each trial and the best parameters (a Python dict).
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mpc_flights import TRAINING, flight, judge  # noqa: E402

#: The fields searched and the factors tried on each (multiplicative; tuples scale alike).
SEARCH = {
    "weight_force": (0.5, 2.0), "weight_rate": (0.5, 2.0), "weight_position": (0.5, 2.0),
    "weight_velocity": (0.5, 2.0), "weight_angular_velocity": (0.5, 2.0),
    "weight_jerk": (0.1, 10.0), "prediction_time_force": (0.5, 2.0),
    "prediction_time_rate": (0.5, 2.0), "physical_share": (0.5, 2.0),
    "braking_time": (0.7, 1.5),
}


def evaluate(overrides: dict, cache: str) -> tuple[float, bool, list]:
    from hexamodel import Platform
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    mpc = MpcParameters(**dict(overrides, compiled=True, budget=None))
    cueing = MpcCueing(platform, dt=0.01, mpc=mpc)
    rows = []
    for _, variant, start, duration in TRAINING:
        motion = flight(variant, start, duration, Path(cache))
        cueing.reset()
        result = cueing.run(motion.specific_force, motion.angular_rate)
        rows.append(judge(platform, motion, result))
    ok = all(r["limited_fraction"] == 0.0 and r["legs_within_limits"] for r in rows)
    return sum(r["total"] for r in rows), ok, rows


def scaled(value, factor):
    if isinstance(value, tuple):
        return tuple(v * factor for v in value)
    return value * factor


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, required=True, help="flights are kept here")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--start", nargs="*", default=[], metavar="KEY=VALUE",
                        help="starting values (Python literals) instead of the defaults")
    args = parser.parse_args()
    from hexamodel.cueing.mpc import MpcParameters

    best = {key: ast.literal_eval(value) for key, value in
            (item.split("=", 1) for item in args.start)}
    defaults = MpcParameters()
    for _, variant, start, duration in TRAINING:
        flight(variant, start, duration, args.cache)
    objective, ok, _ = evaluate(best, str(args.cache))
    print(f"start: {objective:.4f} ({'ok' if ok else 'limits'}) {best}", flush=True)
    with ProcessPoolExecutor(max_workers=2) as pool:
        for round_ in range(args.rounds):
            for field, factors in SEARCH.items():
                base = best.get(field, getattr(defaults, field))
                trials = []
                for factor in factors:
                    value = scaled(base, factor)
                    if field == "physical_share":
                        value = min(value, 1.0)
                    trial = dict(best, **{field: value})
                    try:
                        dataclasses.replace(defaults, **trial)
                    except ValueError:
                        continue
                    trials.append((trial, pool.submit(evaluate, trial, str(args.cache))))
                begin = time.perf_counter()
                for trial, future in trials:
                    value, ok, _ = future.result()
                    mark = ""
                    if ok and value < objective:
                        objective, best, mark = value, trial, "  <- kept"
                    print(f"round {round_ + 1} {field}={trial[field]!r}: {value:.4f}"
                          f"{'' if ok else ' (limits)'}{mark}", flush=True)
                print(f"  ({time.perf_counter() - begin:.0f} s)", flush=True)
    print(f"\nbest: {objective:.4f}\n{best!r}")


if __name__ == "__main__":
    main()
