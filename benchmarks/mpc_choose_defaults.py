"""How the MPC's default parameters were chosen: a coordinate search on the training flights.

``PYTHONPATH=src python benchmarks/mpc_choose_defaults.py --cache DIR [--rounds 2]
[--axis-penalty 3] [--heave-gain 0.3 --heave-penalty 3] [--steps-weight 1]
[--start key=value ...] [--fields ...] [--tolerance 0.001] [--log FILE]`` cues the AH-1S
flight test's training windows (:data:`mpc_flights.TRAINING`: variants 1 and 2, 110-170 s,
the windows the classical tuning of ``docs/tuning.md`` trains on; variants 3 and 4 and the
lift-off are never looked at here) with :class:`~hexamodel.cueing.mpc.MpcCueing`
(compiled, ``budget=None``) and minimises

- the sum of their perception-score totals,
- plus ``--axis-penalty`` times each axis's excess over the default classical washout's
  normalised error on the same window,
- plus ``--heave-penalty`` times the shortfall of the OMCT's heave gain (test 6, ``f_z`` to
  ``f_z``, commanded chain, the shipped amplitudes) below ``--heave-gain`` at each of the
  frequencies 1-6.3 rad/s (a requirement of the design, not a flight: 0 leaves it out),
- plus ``--steps-weight`` times the perception totals of the made-up steps of surge and sway
  force of ``mpc_tilt_rate_rule.py`` (1 and 2 m/s², from rest, held here
  :data:`STEP_SECONDS`; inputs of the design, not flights: 0, the default, leaves them out),

by changing one :class:`MpcParameters` field (or one component of a per-axis field) at a time
by the factors below, keeping a change only if it lowers the objective (by more than
``--tolerance``, default 0) with no safety-layer activity, no fallback and every leg within
its limits. Two trials run at once, on a local Dask cluster. Prints each trial (objective,
the windows' totals and heave errors ``f_z``, the heave gains) and the best parameters (a
Python dict) and, with ``--log``, appends them to a file. The windows are judged after their
run-in, as ``mpc_scores.py`` judges them.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mpc_flights import TRAINING, judge, window  # noqa: E402
from mpc_tilt_rate_rule import DT, step_totals  # noqa: E402

from hexamodel.analysis.cluster import open_client  # noqa: E402

#: The fields searched (``name`` scales all components alike, ``name.i`` one of them) and the
#: factors tried on each.
SEARCH = {
    **{f"weight_force.{i}": (0.3, 3.0) for i in range(3)},
    **{f"weight_rate.{i}": (0.3, 3.0) for i in range(3)},
    **{f"prediction_time_force.{i}": (0.3, 3.0) for i in range(3)},
    **{f"prediction_time_rate.{i}": (0.3, 3.0) for i in range(3)},
    # prediction="extrapolate" only: how long the rate is carried on, heave and pitch first
    **{f"extrapolation_time_force.{i}": (0.3, 3.0) for i in (2, 0, 1)},
    **{f"extrapolation_time_rate.{i}": (0.3, 3.0) for i in (1, 0, 2)},
    "extrapolation_filter_time": (0.5, 2.0),
    "onset_time_force.2": (0.5, 2.0),
    "weight_position": (0.3, 3.0), "weight_velocity": (0.3, 3.0),
    "weight_attitude.2": (0.3, 3.0), "weight_angular_velocity": (0.3, 3.0),
    "weight_jerk": (0.3, 3.0), "physical_share": (0.5, 2.0),
    "weight_tilt_coordination": (0.3, 3.0), "tilt_coordination_time": (0.3, 3.0),
}
#: The OMCT's heave frequencies judged (indices of ``omct.FREQUENCIES``: 1 to 6.3 rad/s).
HEAVE_FREQUENCIES = (5, 6, 7, 8, 9)
#: How long the made-up steps are held [s] (from ``mpc_tilt_rate_rule.ONSET``): long
#: enough to be sustained.
STEP_SECONDS = 20.0


def classical_axes(cache: str) -> list[dict]:
    """The default classical washout's per-axis errors on the training windows."""
    from hexamodel import MotionCueing, Platform

    platform, rows = Platform.default(), []
    for _, variant, start, length in TRAINING:
        flown = window(variant, start, length, Path(cache))
        motion = flown.motion
        result = MotionCueing(platform, dt=motion.step).run(motion.specific_force,
                                                            motion.angular_rate)
        rows.append(judge(platform, flown, result, legs=False)["axes"])
    return rows


def flights(overrides: dict, cache: str) -> tuple[bool, list]:
    """The training windows cued with ``overrides``: (feasible, rows of ``judge``)."""
    from hexamodel import Platform
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    mpc = MpcParameters(**dict(overrides, compiled=True, budget=None))
    cueing = MpcCueing(platform, dt=0.01, mpc=mpc)
    rows = []
    for _, variant, start, length in TRAINING:
        flown = window(variant, start, length, Path(cache))
        cueing.reset()
        result = cueing.run(flown.motion.specific_force, flown.motion.angular_rate)
        rows.append(judge(platform, flown, result))
    ok = all(r["limited_fraction"] == 0.0 and r["fallback"] == 0 and r["legs_within_limits"]
             for r in rows)
    return ok, rows


def heave_gains(overrides: dict) -> list[float]:
    """The OMCT's heave gains (test 6) at :data:`HEAVE_FREQUENCIES` with ``overrides``."""
    from hexamodel import Platform, WashoutParameters
    from hexamodel.cueing import omct
    from hexamodel.cueing.mpc import MpcParameters

    mpc = MpcParameters(**dict(overrides, compiled=True, budget=None))
    options = omct.OmctOptions(chain="commanded", algorithm="mpc", mpc=mpc)
    result = omct.run_omct(Platform.default(), WashoutParameters(), options=options,
                           workers=1, tests=(6,), frequencies=HEAVE_FREQUENCIES)
    row = [i for i, test in enumerate(omct.TESTS) if test.number == 6][0]
    return [float(result.gain[row, k]) for k in HEAVE_FREQUENCIES]


def made_up_steps(overrides: dict) -> tuple[bool, list[float]]:
    """The steps of ``mpc_tilt_rate_rule.STEPS`` cued with ``overrides``, each from rest and
    perceived from rest: (no fallback and no safety layer, their perception totals)."""
    from hexamodel import Platform
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    mpc = MpcParameters(**dict(overrides, compiled=True, budget=None))
    return step_totals(MpcCueing(Platform.default(), dt=DT, mpc=mpc), STEP_SECONDS)


def objective_of(rows: list[dict], reference: list[dict] | None, penalty: float,
                 gains: list[float] | None, target: float, heave_penalty: float,
                 steps: list[float] | None = None, steps_weight: float = 0.0) -> float:
    """The sum of the totals, plus the axis and heave penalties and the weighted made-up
    steps' totals (module docstring)."""
    value = sum(r["total"] for r in rows)
    if steps is not None:
        value += steps_weight * sum(steps)
    if reference is not None:
        value += penalty * sum(max(0.0, r["axes"][a] - ref[a])
                               for r, ref in zip(rows, reference, strict=True) for a in ref)
    if gains is not None:
        value += heave_penalty * sum(max(0.0, target - g) for g in gains)
    return value


def changed(best: dict, defaults, key: str, factor: float) -> dict:
    """``best`` with field ``key`` (``name`` or ``name.i``, one element of a tuple) scaled."""
    name, _, index = key.partition(".")
    value = best.get(name, getattr(defaults, name))
    if value is None:  # a default taken from elsewhere (the washout's): nothing to scale
        raise ValueError(f"{name} has no value of its own to scale: give one with --start")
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
    parser.add_argument("--heave-gain", type=float, default=0.0,
                        help="the OMCT heave gain asked for at 1-6.3 rad/s (0: not judged)")
    parser.add_argument("--heave-penalty", type=float, default=3.0,
                        help="times the heave gain's shortfall, added to the objective")
    parser.add_argument("--steps-weight", type=float, default=0.0,
                        help="add this times the made-up surge and sway steps' perception "
                        "totals to the objective (0: not judged)")
    parser.add_argument("--tolerance", type=float, default=0.0,
                        help="keep a change only if it lowers the objective by more than "
                        "this (0: any decrease; a larger one leaves the directions the "
                        "training flights cannot tell apart at their defaults)")
    parser.add_argument("--fields", nargs="*", help="search only these (default: all)")
    parser.add_argument("--start", nargs="*", default=[], metavar="KEY=VALUE",
                        help="starting values (Python literals) instead of the defaults")
    parser.add_argument("--log", type=Path, help="append the trials and the best set here")
    args = parser.parse_args()
    if not args.tolerance >= 0:  # NaN too
        parser.error(f"--tolerance must be at least 0, got {args.tolerance}")
    if not args.steps_weight >= 0:  # NaN too
        parser.error(f"--steps-weight must be at least 0, got {args.steps_weight}")
    from hexamodel.cueing.mpc import MpcParameters

    def say(text: str) -> None:
        print(text, flush=True)
        if args.log is not None:
            with args.log.open("a", encoding="utf-8") as log:
                log.write(text + "\n")

    best = {key: ast.literal_eval(value) for key, value in
            (item.split("=", 1) for item in args.start)}
    defaults = MpcParameters()
    for _, variant, start, length in TRAINING:
        window(variant, start, length, args.cache)
    reference = classical_axes(str(args.cache)) if args.axis_penalty > 0 else None
    judged = args.heave_gain > 0
    cache = str(args.cache)

    stepped = args.steps_weight > 0

    def submit(pool, trial):
        return (pool.submit(flights, trial, cache),
                pool.submit(heave_gains, trial) if judged else None,
                pool.submit(made_up_steps, trial) if stepped else None)

    def outcome(futures):
        ok, rows = futures[0].result()
        gains = futures[1].result() if futures[1] is not None else None
        steps = None
        if futures[2] is not None:
            steps_ok, steps = futures[2].result()
            ok &= steps_ok
        value = objective_of(rows, reference, args.axis_penalty, gains, args.heave_gain,
                             args.heave_penalty, steps, args.steps_weight)
        totals = " + ".join(f"{r['total']:.4f}" for r in rows)
        vertical = " f_z " + " ".join(f"{r['axes']['f_z']:.3f}" for r in rows)
        heave = "" if gains is None else " heave " + " ".join(f"{g:.2f}" for g in gains)
        made_up = "" if steps is None else " steps " + " ".join(f"{s:.4f}" for s in steps)
        return value, ok, f"{totals}{vertical}{heave}{made_up}"

    with open_client(workers=2) as pool:  # a local Dask cluster
        objective, ok, detail = outcome(submit(pool, best))
        say(f"start: {objective:.4f} ({'ok' if ok else 'limits'}; {detail}) {best}")
        for round_ in range(args.rounds):
            for field, factors in SEARCH.items():
                if args.fields and field not in args.fields:
                    continue
                if field == "physical_share" and best.get(
                        "tracking", defaults.tracking) != "perceived":
                    continue  # only perceived tracking has it
                if field.startswith("extrapolation_") and best.get(
                        "prediction", defaults.prediction) != "extrapolate":
                    continue  # only the extrapolating prediction has them
                trials = []
                for factor in factors:
                    trial = changed(best, defaults, field, factor)
                    try:
                        dataclasses.replace(defaults, **trial)
                    except ValueError:
                        continue
                    trials.append((trial, submit(pool, trial)))
                begin = time.perf_counter()
                for trial, futures in trials:
                    value, ok, detail = outcome(futures)
                    mark = ""
                    if ok and value < objective - args.tolerance:
                        objective, best, mark = value, trial, "  <- kept"
                    name = field.partition(".")[0]
                    say(f"round {round_ + 1} {name}={trial[name]!r}: {value:.4f}"
                        f"{'' if ok else ' (limits)'} ({detail}){mark}")
                say(f"  ({time.perf_counter() - begin:.0f} s)")
    say(f"\nbest: {objective:.4f}\n{best!r}")


if __name__ == "__main__":
    main()
