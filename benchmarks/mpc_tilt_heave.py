"""How much of each cueing's heave error its attitude alone makes: the tilt's gravity.

``PYTHONPATH=src python benchmarks/mpc_tilt_heave.py --tuned DIR [--cache DIR] [--docs
PAGE.md]`` cues the AH-1S windows of ``mpc_scores.py`` (training and held out, judged after
their run-in) with the default and the tuned classical washout and the MPC (defaults and
preview; compiled, every solve used) and scores, per window, the perceived vertical force
``f_z`` three ways:

- **no cue**: the cab at rest (``(0, 0, -g)``, no rotation);
- **the cue** as flown, the normalised error of ``mpc_scores.py``;
- **its attitude alone**: the same cab's roll and pitch, nothing else (no translation, no
  yaw, no rates: the specific force is gravity in the tilted cab, ``R^T (0, 0, g)``). A
  tilt of ``theta`` takes ``g (1 - cos theta)`` from the vertical force, however it is held,
  and the stroke cannot give a sustained force back.

Also the sway and surge errors the tilt buys (``f_y``, ``f_x``) and the cab's largest tilt
``acos(cos roll cos pitch)`` in the window. ``--docs PAGE.md`` writes the table between the
page's ``<!-- begin: mpc_tilt_heave -->`` and ``<!-- end: mpc_tilt_heave -->`` lines; the
numbers do not depend on the machine's load. Needs what ``mpc_scores.py`` needs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import (  # noqa: E402
    HELD_OUT,
    TRAINING,
    add_window_options,
    perception_score,
    window,
)
from mpc_scores import cued, tune  # noqa: E402

from hexamodel import Platform  # noqa: E402
from hexamodel.cueing.cues import pilot_cues  # noqa: E402

CUEINGS = ("classical, default", "classical, tuned", "MPC, defaults (decay, perceived)",
           "MPC, preview")
BLOCK = "mpc_tilt_heave"


def errors(platform: Platform, flight, force: np.ndarray, rate: np.ndarray) -> dict:
    """Normalised errors (``f_x``, ``f_y``, ``f_z``) of a cue over ``flight``'s window,
    perceived from the run-in's start, as ``mpc_flights.judge`` scores it."""
    return dict(perception_score(platform, flight, force, rate).normalised)


def attitude_alone(platform: Platform, result) -> tuple[np.ndarray, np.ndarray]:
    """The cue of ``result``'s roll and pitch alone: (T, 3) specific force, (T, 3) rates
    (zero)."""
    pose = np.zeros_like(result.pose)
    pose[:, 3:5] = result.pose[:, 3:5]
    still = np.zeros_like(pose)
    force, rate = pilot_cues(platform, pose, still, still, np.zeros(3))
    return force, rate


def rows_of(scored, tuned: str, cache: Path) -> list[str]:
    """The table's rows of one window: no cue, then each cueing."""
    name, variant, start, duration = scored
    platform = Platform.default()
    flight = window(variant, start, duration, cache)
    motion, k = flight.motion, flight.first
    label = f"{name}{' (held out)' if scored in HELD_OUT else ''}"
    rest = np.tile([0.0, 0.0, -platform.gravity], (motion.time.size, 1))
    none = errors(platform, flight, rest, np.zeros_like(rest))
    rows = [f"| {label} | no cue | | | {none['f_z']:.3f} | | |"]
    for cueing in CUEINGS:
        result = cued(cueing, platform, motion, tuned)
        cue = errors(platform, flight, result.cue_specific_force, result.cue_angular_rate)
        tilted = errors(platform, flight, *attitude_alone(platform, result))
        roll, pitch = result.pose[k:, 3], result.pose[k:, 4]
        tilt = np.degrees(np.max(np.arccos(np.clip(np.cos(roll) * np.cos(pitch), -1, 1))))
        rows.append(f"| {label} | {cueing} | {cue['f_x']:.3f} | {cue['f_y']:.3f} | "
                    f"{cue['f_z']:.3f} | {tilted['f_z']:.3f} | {tilt:.2f} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_window_options(parser)
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    tuned = str(tune(args.tuned))
    lines = ["| window | cueing | f_x | f_y | f_z | f_z of its attitude alone | "
             "largest tilt [°] |", "|---|---|---:|---:|---:|---:|---:|"]
    for scored in TRAINING + HELD_OUT:
        lines += rows_of(scored, tuned, args.cache)
        print(f"{scored[0]}: done", flush=True)
    text = "\n".join(lines) + ("\n\nPer-axis normalised errors (lower is better), perceived "
                               "from the run-in's start, scored over the window.")
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
