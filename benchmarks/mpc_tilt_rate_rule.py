"""The design rule that chooses the MPC's tilt-rate weight: steps of surge and sway force.

``PYTHONPATH=src python benchmarks/mpc_tilt_rate_rule.py [--weights 0 1e3 1e4 1e5 1e6]
[--docs docs/mpc.md]`` cues steps of 1 and 2 m/s² of surge and of sway specific force (from
rest, at 0.5 s, held 5.5 s; made-up inputs, not a flight) with the MPC's defaults and each
``weight_tilt_rate``, and gives the largest roll or pitch rate of the cue against the
tilt-rate limit, the largest tilt and the force cued at the end. The rule (``docs/mpc.md``,
"The tilt-rate limit"): the default weight is the smallest power of ten that keeps every step
within 1.25 times the limit. The numbers do not depend on the machine's load.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402

from hexamodel import Platform, WashoutParameters  # noqa: E402

#: The steps of the rule: (axis name, axis index, amplitude [m/s²]).
STEPS = (("surge", 0, 1.0), ("surge", 0, 2.0), ("sway", 1, 1.0), ("sway", 1, 2.0))
#: How far over the limit a step's rate may go under the rule.
ALLOWED = 1.25
SAMPLES, ONSET, DT = 600, 50, 0.01
BLOCK = "mpc_tilt_rate_rule"


def step_input(axis: int, amplitude: float, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """One made-up step: ``samples`` of specific force at rest, ``amplitude`` [m/s²] added
    on ``axis`` from :data:`ONSET` on, and no rotation ((samples, 3) each)."""
    force = np.tile([0.0, 0.0, -Platform.default().gravity], (samples, 1))
    force[ONSET:, axis] = amplitude
    return force, np.zeros((samples, 3))


def step_response(weight: float, axis: int, amplitude: float) -> dict:
    """The cue of one step with ``weight_tilt_rate = weight``."""
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    cueing = MpcCueing(Platform.default(), dt=DT,
                       mpc=MpcParameters(compiled=True, budget=None, weight_tilt_rate=weight))
    result = cueing.run(*step_input(axis, amplitude, SAMPLES))
    return {"rate": float(np.max(np.abs(result.cue_angular_rate[:, :2]))),
            "tilt": float(np.max(np.abs(result.pose[:, 3:5]))),
            "end": float(result.cue_specific_force[-1, axis]),
            "clean": not result.fallback.any() and not np.asarray(result.limited).any()}


def step_totals(cueing, seconds: float) -> tuple[bool, list[float]]:
    """The perception totals of :data:`STEPS` cued by ``cueing`` (``run``, ``reset``; at
    :data:`DT`), each held ``seconds`` from :data:`ONSET`, from rest and perceived from rest:
    (no fallback and no safety layer in any, the totals in :data:`STEPS` order)."""
    from hexamodel.cueing.perception import perceive, score_cues

    gravity = Platform.default().gravity
    samples = ONSET + round(seconds / DT)
    ok, totals = True, []
    for _, axis, amplitude in STEPS:
        force, rate = step_input(axis, amplitude, samples)
        cueing.reset()
        result = cueing.run(force, rate)
        ok &= (not np.asarray(getattr(result, "fallback", False)).any()
               and not np.asarray(result.limited).any())
        cue = perceive(result.cue_specific_force, result.cue_angular_rate, DT, gravity)
        totals.append(score_cues(perceive(force, rate, DT, gravity), cue, DT).total)
    return bool(ok), totals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--weights", type=float, nargs="+",
                        default=[0.0, 1e3, 1e4, 1e5, 1e6])
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)  # before any work
    limit = WashoutParameters().tilt_rate_limit
    lines = ["| `weight_tilt_rate` | " + " | ".join(
                 f"{name} {amplitude:g} m/s²: rate [°/s] / limit, tilt [°], force at the end"
                 for name, _, amplitude in STEPS) + " | every step within "
             f"{ALLOWED:g} × the limit |",
             "|---:|" + "---|" * len(STEPS) + "---|"]
    chosen = None
    for weight in args.weights:
        cells, within = [], True
        for _, axis, amplitude in STEPS:
            row = step_response(weight, axis, amplitude)
            ratio = row["rate"] / limit
            within &= ratio <= ALLOWED and row["clean"]
            cells.append(f"{math.degrees(row['rate']):.2f} / {ratio:.2f}, "
                         f"{math.degrees(row['tilt']):.1f}, {row['end']:.2f}"
                         + ("" if row["clean"] else " (fallback or safety layer)"))
        if within and chosen is None and weight > 0:
            chosen = weight
        lines.append(f"| {weight:g} | " + " | ".join(cells) + f" | {'yes' if within else 'no'} |")
    lines += ["", f"The tilt-rate limit: {math.degrees(limit):g} °/s (the washout's). "
              f"The smallest weight tried with every step within {ALLOWED:g} × the limit: "
              f"{'none' if chosen is None else f'{chosen:g}'}."]
    print("\n".join(lines))
    write_blocks(args.docs, {BLOCK: "\n".join(lines)})


if __name__ == "__main__":
    main()
