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
    "prediction_time_force": (0.3, 3.0), "prediction_time_rate": (0.3, 3.0),
    "weight_rate.2": (0.3, 3.0), "weight_rate.0": (0.3, 3.0), "weight_force.1": (0.3, 3.0),
    "weight_force.0": (0.3, 3.0), "weight_force.2": (0.3, 3.0), "weight_rate.1": (0.3, 3.0),
    "weight_position": (0.3, 3.0), "weight_velocity": (0.3, 3.0),
    "weight_attitude.2": (0.3, 3.0), "weight_angular_velocity": (0.3, 3.0),
    "weight_jerk": (0.1, 10.0), "braking_time": (0.6, 1.6),
}


def classical_axes(cache: str, duration: float) -> list[dict]:
    """The default classical washout's per-axis errors on the training windows."""
    from hexamodel import MotionCueing, Platform

    platform, rows = Platform.default(), []
    for _, variant, start, length in TRAINING:
        motion = flight(variant, start, min(duration, length), Path(cache))
        result = MotionCueing(platform, dt=motion.step).run(motion.specific_force,
                                                            motion.angular_rate)
        rows.append(judge(platform, motion, result, legs=False)["axes"])
    return rows


def objective_of(rows: list[dict], reference: list[dict] | None, penalty: float) -> float:
    """The sum of the totals, plus ``penalty`` times every axis's excess over ``reference``."""
    value = sum(r["total"] for r in rows)
    if reference is not None:
        value += penalty * sum(max(0.0, r["axes"][a] - ref[a])
                               for r, ref in zip(rows, reference, strict=True) for a in ref)
    return value


def evaluate(overrides: dict, cache: str, duration: float = 60.0) -> tuple[float, bool, list]:
    from hexamodel import Platform
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    mpc = MpcParameters(**dict(overrides, compiled=True, budget=None))
    cueing = MpcCueing(platform, dt=0.01, mpc=mpc)
    rows = []
    for _, variant, start, length in TRAINING:
        motion = flight(variant, start, min(duration, length), Path(cache))
        cueing.reset()
        result = cueing.run(motion.specific_force, motion.angular_rate)
        rows.append(judge(platform, motion, result))
    ok = all(r["limited_fraction"] == 0.0 and r["legs_within_limits"] for r in rows)
    return sum(r["total"] for r in rows), ok, rows


def changed(best: dict, defaults, key: str, factor: float) -> dict:
    """``best`` with field ``key`` (``name`` or ``name.i``, one element of a tuple) scaled."""
    name, _, index = key.partition(".")
    value = best.get(name, getattr(defaults, name))
    if index:
        value = list(value)
        value[int(index)] *= factor
        value = tuple(value)
    elif isinstance(value, tuple):
        value = tuple(v * factor for v in value)
    else:
        value = value * factor
    return dict(best, **{name: value})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, required=True, help="flights are kept here")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--axis-penalty", type=float, default=0.0,
                        help="add this times each axis's excess over the default classical "
                        "washout's error (same windows) to the objective")
    parser.add_argument("--fields", nargs="*", help="search only these (default: all)")
    parser.add_argument("--duration", type=float, default=60.0,
                        help="seconds of each training window used (from its start)")
    parser.add_argument("--start", nargs="*", default=[], metavar="KEY=VALUE",
                        help="starting values (Python literals) instead of the defaults")
    args = parser.parse_args()
    from hexamodel.cueing.mpc import MpcParameters

    best = {key: ast.literal_eval(value) for key, value in
            (item.split("=", 1) for item in args.start)}
    defaults = MpcParameters()
    for _, variant, start, length in TRAINING:
        flight(variant, start, min(args.duration, length), args.cache)
    reference = (classical_axes(str(args.cache), args.duration) if args.axis_penalty > 0
                 else None)
    _, ok, rows = evaluate(best, str(args.cache), args.duration)
    objective = objective_of(rows, reference, args.axis_penalty)
    print(f"start: {objective:.4f} ({'ok' if ok else 'limits'}) {best}", flush=True)
    with ProcessPoolExecutor(max_workers=2) as pool:
        for round_ in range(args.rounds):
            for field, factors in SEARCH.items():
                if args.fields and field not in args.fields:
                    continue
                trials = []
                for factor in factors:
                    trial = changed(best, defaults, field, factor)
                    try:
                        dataclasses.replace(defaults, **trial)
                    except ValueError:
                        continue
                    trials.append((trial, pool.submit(evaluate, trial, str(args.cache),
                                                      args.duration)))
                begin = time.perf_counter()
                for trial, future in trials:
                    _, ok, rows = future.result()
                    value = objective_of(rows, reference, args.axis_penalty)
                    mark = ""
                    if ok and value < objective:
                        objective, best, mark = value, trial, "  <- kept"
                    name = field.partition(".")[0]
                    print(f"round {round_ + 1} {name}={trial[name]!r}: {value:.4f}"
                          f"{'' if ok else ' (limits)'}{mark}", flush=True)
                print(f"  ({time.perf_counter() - begin:.0f} s)", flush=True)
    print(f"\nbest: {objective:.4f}\n{best!r}")


if __name__ == "__main__":
    main()
