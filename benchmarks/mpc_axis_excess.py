"""Where the MPC's error on an axis exceeds the default classical washout's: by how much, in
the axis's own unit, against the pilot's threshold.

``PYTHONPATH=src python benchmarks/mpc_axis_excess.py [--cache DIR] [--docs PAGE.md]`` cues
the AH-1S windows of ``mpc_scores.py`` (training and held out, judged after their run-in)
with the default classical washout and the MPC (defaults and preview; compiled, every solve
used) and lists, for every window and axis on which an MPC's normalised error is the larger
(the "no axis worse" target of ``mpc_scores.py``):

- both normalised errors, ``rms(c - a) / max(RMS(a), threshold)``;
- both RMS errors of the perceived cue in the axis's unit (m/s², °/s) and the axis's
  perception threshold (:class:`~hexamodel.cueing.perception.PerceptionParameters`), so an
  RMS error below the threshold is one whose typical size the pilot cannot feel;
- both false-cue times: how long the perceived cue is above its threshold while the
  aircraft's is below (``AxisScore.false_cue_s``).

``--docs PAGE.md`` writes the table between the page's ``<!-- begin: mpc_axis_excess -->``
and ``<!-- end: mpc_axis_excess -->`` lines; the numbers do not depend on the machine's load.
Needs what ``mpc_scores.py`` needs (not the tuned washout).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import HELD_OUT, TRAINING, perception_score, window  # noqa: E402
from mpc_scores import cued  # noqa: E402

from hexamodel import Platform  # noqa: E402
from hexamodel.cueing.perception import AXES, PerceptionParameters  # noqa: E402

REFERENCE = "classical, default"
MPCS = ("MPC, defaults (decay, perceived)", "MPC, preview")
BLOCK = "mpc_axis_excess"


def score_of(platform: Platform, flight, result):
    """The perception score of a cueing ``result`` over ``flight``'s window."""
    return perception_score(platform, flight, result.cue_specific_force, result.cue_angular_rate)


def unit_of(axis: str) -> tuple[float, str]:
    """(factor from SI, unit) in which an axis is shown."""
    return (1.0, "m/s²") if axis.startswith("f_") else (180.0 / math.pi, "°/s")


def percent(ratio: float) -> str:
    """``ratio`` in per cent, two significant digits (whole per cents from 10 %)."""
    value = 100.0 * ratio
    return f"{value:.0f} %" if value >= 10 else f"{value:.2g} %"


def rows_of(scored, cache: Path) -> list[str]:
    """The table's rows of one window: each axis on which an MPC is worse."""
    name, variant, start, duration = scored
    platform = Platform.default()
    flight = window(variant, start, duration, cache)
    label = f"{name}{' (held out)' if scored in HELD_OUT else ''}"
    thresholds = dict(zip(AXES, PerceptionParameters().thresholds, strict=True))
    reference = score_of(platform, flight, cued(REFERENCE, platform, flight.motion, ""))
    rows = []
    for cueing in MPCS:
        score = score_of(platform, flight, cued(cueing, platform, flight.motion, ""))
        for axis in AXES:
            if score.normalised[axis] <= reference.normalised[axis] + 1e-9:
                continue
            factor, unit = unit_of(axis)
            mine, theirs = score.axes[axis], reference.axes[axis]
            rows.append(
                f"| {label} | {cueing} | {axis} | {score.normalised[axis]:.4f} | "
                f"{reference.normalised[axis]:.4f} | {mine.rms * factor:.4f} | "
                f"{theirs.rms * factor:.4f} | {thresholds[axis] * factor:.3g} {unit} | "
                f"{percent(mine.rms / thresholds[axis])} | {mine.false_cue_s:.2f} | "
                f"{theirs.false_cue_s:.2f} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", type=Path, default=Path("mpc-flights"),
                        help="the flown windows are kept here")
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    lines = ["| window | cueing | axis | normalised error | default washout's | RMS error | "
             "default washout's | threshold | RMS error / threshold | false cue [s] | "
             "default washout's |", "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for scored in TRAINING + HELD_OUT:
        lines += rows_of(scored, args.cache)
        print(f"{scored[0]}: done", flush=True)
    text = "\n".join(lines) + (
        "\n\nEvery window and axis on which the MPC's normalised error is larger than the "
        "default classical washout's; RMS errors of the perceived cue in m/s² and °/s.")
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
