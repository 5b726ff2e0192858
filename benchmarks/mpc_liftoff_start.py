"""What the lift-off window's heave score measures: the flight's first sample, or the cues.

``PYTHONPATH=src python benchmarks/mpc_liftoff_start.py --tuned DIR [--cache DIR]
[--docs docs/mpc.md]`` cues the AH-1S flight test's first 60 s (the lift-off, common to all
variants: :data:`mpc_flights.HELD_OUT`) with the default and the tuned classical washout
(``DIR/tuned.toml``, as ``mpc_scores.py`` makes it) and the MPC (defaults, and the
``"preview"`` prediction), and judges each three ways:

- **as scored** (``mpc_scores.py``, the issue's flight test): the aircraft and the cue
  perceived from the steady state of their first sample, scored over 0-60 s;
- **perceived from rest**: one sample at rest (1 g, no rate) before the first, so both
  perceptions start where a pilot sitting in a cab at rest starts; scored over 0-60 s;
- **scored from 10 s**: perceived as scored, the first 10 s left out of the score.

A second table (``--docs`` writes it between ``<!-- begin: mpc_liftoff_pitch -->`` and
``<!-- end: mpc_liftoff_pitch -->``) splits each cueing's pitch-rate error, as scored, over
spans of the window: each span's share of the error's mean square (the squares of the
normalised error summed over the span, divided by the window's samples: the shares add up to
``q`` squared), and the command's largest pitch rate in the span.

JSBSim's first sample of the flight is its initial condition settling: a vertical specific
force 0.64 m/s² short of 1 g that is gone within 0.2 s. Perceived from its steady state, it
makes the aircraft's perceived ``f_z`` fall from +0.6 to -0.6 m/s² in 2 s and return over
about 15 s, a motion the pilot never had. The table shows how much of each cueing's heave
error and ``f_z`` correlation that start is. ``--docs PAGE.md`` writes the table between the
page's ``<!-- begin: mpc_liftoff_start -->`` and ``<!-- end: mpc_liftoff_start -->`` lines.
The numbers do not depend on the machine's load. ``--variant LABEL FIELD=VALUE ...``
(repeatable, as ``mpc_scores.py``'s) adds an MPC row ``MPC, LABEL`` with those
``MpcParameters`` fields over the defaults.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import numpy as np  # noqa: E402
from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import (  # noqa: E402
    HELD_OUT,
    add_variant_option,
    add_window_options,
    shown,
    variants_of,
    window,
)
from mpc_scores import CUEINGS, cued, tune  # noqa: E402

from hexamodel import Platform  # noqa: E402
from hexamodel.cueing.perception import PerceptionParameters, perceive, score_cues  # noqa: E402

BLOCK = "mpc_liftoff_start"
PITCH_BLOCK = "mpc_liftoff_pitch"
#: Seconds left out of the score by the third judging.
SKIPPED = 10.0
#: The spans of the window [s] the pitch-rate error is split over.
SPANS = ((0.0, 1.0), (1.0, 20.0), (20.0, 30.0), (30.0, 60.0))


def perceived(force: np.ndarray, rate: np.ndarray, step: float, gravity: float,
              from_rest: bool):
    """Perceived signals of the samples (T, 3) each; ``from_rest`` starts the filters at rest
    (one sample at rest before the first, whose steady state is the zero state)."""
    if from_rest:
        force = np.vstack([[0.0, 0.0, -gravity], force])
        rate = np.vstack([np.zeros(3), rate])
    result = perceive(force, rate, step, gravity, PerceptionParameters())
    return result.window(1) if from_rest else result


def judged(aircraft, cue, step: float) -> tuple[float, float, float, float]:
    """(total, f_z normalised error, q normalised error, f_z correlation)."""
    score = score_cues(aircraft, cue, step, PerceptionParameters())
    return (score.total, score.normalised["f_z"], score.normalised["q"],
            score.axes["f_z"].correlation)


def cueings(tuned: Path, cache: Path, variants: dict | None = None):
    """The platform, the lift-off's motion and ``(name, result)`` of both washouts, the MPC's
    defaults and its preview, and the MPC with each of ``variants`` (name: fields)."""
    platform = Platform.default()
    _, number, start, length = HELD_OUT[-1]
    motion = window(number, start, length, cache).motion
    variants = variants or {}
    return platform, motion, [(name, cued(name, platform, motion, str(tuned), None, None,
                                          variants.get(name)))
                              for name in (*CUEINGS[:4], *variants)]


def rows(platform, motion, results) -> list[str]:
    skip = int(round(SKIPPED / motion.step))
    lines = []
    for name, result in results:
        cells = []
        for from_rest, first in ((False, 0), (True, 0), (False, skip)):
            aircraft = perceived(motion.specific_force, motion.angular_rate, motion.step,
                                 platform.gravity, from_rest).window(first)
            cue = perceived(result.cue_specific_force, result.cue_angular_rate, motion.step,
                            platform.gravity, from_rest).window(first)
            total, heave, pitch, correlation = judged(aircraft, cue, motion.step)
            cells.append(f"{total:.4f} | {heave:.3f} | {pitch:.3f} | {shown(correlation, '+.2f')}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def table(platform, motion, results) -> str:
    judgings = ("as scored", "perceived from rest", f"scored from {SKIPPED:g} s")
    head = " | ".join(f"{j}: total | f_z | q | corr f_z" for j in judgings)
    return "\n".join(
        [f"| cueing | {head} |", "|---|" + "---:|" * 12, *rows(platform, motion, results),
         "",
         "The lift-off, 0-60 s of the AH-1S flight test; per-axis normalised errors "
         "(lower is better) and the perceived-`f_z` correlation (higher is better)."])


def pitch_table(platform, motion, results) -> str:
    """Each cueing's pitch-rate error, as scored, split over :data:`SPANS`."""
    perception = PerceptionParameters()
    aircraft = perceived(motion.specific_force, motion.angular_rate, motion.step,
                         platform.gravity, False)
    time = motion.time - motion.time[0]
    spans = [(time >= low) & (time < high) for low, high in SPANS]
    spans[-1] |= time >= SPANS[-1][1]   # the window's last sample
    lines = []
    for name, result in results:
        cue = perceived(result.cue_specific_force, result.cue_angular_rate, motion.step,
                        platform.gravity, False)
        score = score_cues(aircraft, cue, motion.step, perception)
        scale = score.axes["q"].rms / score.normalised["q"]  # max(RMS(a), threshold)
        error = (cue.angular_rate[:, 1] - aircraft.angular_rate[:, 1]) / scale
        pitch_rate = np.degrees(np.abs(result.velocity[:, 4]))
        cells = [f"{np.sum(error[span] ** 2) / len(time):.4f} | {np.max(pitch_rate[span]):.2f}"
                 for span in spans]
        lines.append(f"| {name} | {score.normalised['q']:.3f} | " + " | ".join(cells) + " |")
    head = " | ".join(f"{low:g}-{high:g} s: share | rate" for low, high in SPANS)
    return "\n".join(
        [f"| cueing | q | {head} |", "|---|---:|" + "---:|" * 2 * len(SPANS), *lines, "",
         "The lift-off as scored: the pitch rate's normalised error `q`, each span's share "
         "of its mean square (the shares add up to `q` squared) and the command's largest "
         "pitch rate there [°/s]."])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_window_options(parser)
    parser.add_argument("--docs", type=Path, help="write the table into this page")
    add_variant_option(parser)
    args = parser.parse_args()
    variants = variants_of(args.variant)
    if args.docs is not None:
        check_block(args.docs, BLOCK)
        check_block(args.docs, PITCH_BLOCK)
    tuned = tune(args.tuned)
    with tempfile.TemporaryDirectory() as scratch:
        cued_ = cueings(tuned, args.cache or Path(scratch), variants)
    text, pitch = table(*cued_), pitch_table(*cued_)
    print(text + "\n\n" + pitch)
    write_blocks(args.docs, {BLOCK: text, PITCH_BLOCK: pitch})


if __name__ == "__main__":
    main()
