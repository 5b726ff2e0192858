"""How well the MPC's causal predictions foresee the flights: the reference's own error.

``PYTHONPATH=src python benchmarks/mpc_prediction_error.py [--cache DIR] [--docs
docs/mpc.md]`` takes the AH-1S windows of ``mpc_scores.py`` (training and held out, with their
run-in) and, at every sample of each window, predicts the aircraft's motion ``tau`` ahead as
:func:`hexamodel.cueing.mpc_reference.predict` does for the MPC (the rate of
``"extrapolate"`` from :class:`~hexamodel.cueing.mpc_reference.RateFilter`, run from the
run-in's start), and compares it with what the flight then does: the RMS over the window of
``predicted - flown`` per axis at ``tau`` = 0.9 s and 1.8 s (the horizon's middle and end).
No MPC is run: this is the prediction alone, not what the MPC makes of it. The predictions:
``"hold"``, ``"decay"`` (the defaults), ``"extrapolate"`` with the parameters given by
``--extrapolate FIELD=VALUE ...`` over its defaults (chosen in docs/mpc.md), and the same
without the decay (``prediction_time_*`` = 1e9 s, the rate alone). numpy only; seconds.
``--docs PAGE.md`` writes the table between the page's ``<!-- begin: mpc_prediction_error
-->`` and ``<!-- end: mpc_prediction_error -->`` lines.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import HELD_OUT, TRAINING, window  # noqa: E402

from hexamodel.cueing.mpc_parameters import MpcParameters  # noqa: E402
from hexamodel.cueing.mpc_reference import RateFilter, predict  # noqa: E402

BLOCK = "mpc_prediction_error"
TAU = (0.9, 1.8)


def predictions(extrapolate: dict) -> dict[str, MpcParameters]:
    """The predictions compared, by label."""
    chosen = MpcParameters(prediction="extrapolate", **extrapolate)
    return {"hold": MpcParameters(prediction="hold"),
            "decay (defaults)": MpcParameters(),
            "extrapolate": chosen,
            "extrapolate, no decay": dataclasses.replace(chosen, prediction_time_force=1e9,
                                                         prediction_time_rate=1e9)}


def errors(flown, mpc: MpcParameters, gravity: float) -> np.ndarray:
    """(len(TAU), 6): RMS of predicted - flown over the window at each ``tau``."""
    motion, first = flown.motion, flown.first
    x = np.hstack([motion.specific_force, motion.angular_rate])
    rest = np.array([0.0, 0.0, -gravity, 0.0, 0.0, 0.0])
    tau = np.array(TAU)
    lag = np.round(tau / motion.step).astype(int)
    decay = np.array(mpc.prediction_time_force + mpc.prediction_time_rate)
    extrapolation = np.array(mpc.extrapolation_time_force + mpc.extrapolation_time_rate)
    rates = RateFilter(mpc.extrapolation_filter_time, motion.step)
    squares, count = np.zeros((tau.size, 6)), 0
    for k in range(x.shape[0]):
        rate = rates.update(x[k] - rest)
        if k < first or k + lag[-1] >= x.shape[0]:
            continue
        ahead = predict(mpc.prediction, x[k], rest, tau, decay, motion.step, None, rate,
                        extrapolation)
        squares += (ahead - x[k + lag]) ** 2
        count += 1
    return np.sqrt(squares / count)


def table(cache: Path, extrapolate: dict) -> str:
    from hexamodel import Platform

    gravity = Platform.default().gravity
    header = " | ".join(f"{axis} {tau:g} s" for axis in ("f_x", "f_y", "f_z")
                        for tau in TAU) + " | " + " | ".join(
        f"{axis} {tau:g} s" for axis in ("p", "q", "r") for tau in TAU)
    lines = [f"| window | prediction | {header} |", "|---|---" + "|---:" * 12 + "|"]
    for name, number, start, duration in TRAINING + HELD_OUT:
        flown = window(number, start, duration, cache)
        held = " (held out)" if (name, number, start, duration) in HELD_OUT else ""
        for label, mpc in predictions(extrapolate).items():
            rms = errors(flown, mpc, gravity)
            force = " | ".join(f"{rms[t, a]:.3f}" for a in range(3) for t in range(len(TAU)))
            rate = " | ".join(f"{math.degrees(rms[t, a]):.3f}" for a in range(3, 6)
                              for t in range(len(TAU)))
            lines.append(f"| {name}{held} | {label} | {force} | {rate} |")
    lines += ["", "RMS over the window of the predicted minus the flown motion, `tau` ahead: "
              "specific force [m/s²], angular rate [°/s]."]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")
    parser.add_argument("--extrapolate", nargs="*", metavar="FIELD=VALUE",
                        help="the extrapolation's MpcParameters fields (Python literals; "
                        "default: MpcParameters' defaults)")
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    extrapolate = {key: ast.literal_eval(value) for key, value in
                   (item.split("=", 1) for item in args.extrapolate or [])}
    text = table(args.cache, extrapolate)
    print(text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
