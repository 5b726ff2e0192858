"""What the MPC's onset filter (``MpcParameters.onset_time_force``) gives and costs in heave.

``PYTHONPATH=src python benchmarks/mpc_onset.py [--times 0 2]`` cues two made-up inputs (not
flights) on the default platform with the default ``MpcParameters`` (compiled, no budget)
and the vertical onset time constant of each ``--times`` value:

- *held*: 1 m/s² more upward push from 0.5 s on, held 8.5 s (more than any stroke gives):
  the onset (largest cue in the push's sign in its first second) and the largest cue of the
  other sign (the braking at the stroke's end);
- *pulse*: a collective pull, 1.5 m/s² for 1.5 s, then a forward push of 0.8 m/s² held, with
  4 °/s of nose-down pitch while it builds: the perception score's normalised ``f_z`` error
  (1 = no cue), its correlation and the total.

Prints a table. The classical washout's pulse row is for comparison.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from hexamodel import MotionCueing, Platform  # noqa: E402
from hexamodel.cueing.perception import PerceptionParameters, perceive, score_cues  # noqa: E402

DT = 0.01


def smooth_step(t: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(t / 0.15))


def held(gravity: float) -> tuple[np.ndarray, np.ndarray]:
    force = np.tile([0.0, 0.0, -gravity], (900, 1))
    force[50:, 2] -= 1.0
    return force, np.zeros((900, 3))


def pulse(gravity: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(3000) * DT
    force = np.tile([0.0, 0.0, -gravity], (t.size, 1))
    force[:, 2] -= 1.5 * (smooth_step(t - 2.0) - smooth_step(t - 3.5))
    force[:, 0] += 0.8 * smooth_step(t - 8.0)
    rate = np.zeros((t.size, 3))
    rate[:, 1] = np.radians(4.0) * (smooth_step(t - 7.5) - smooth_step(t - 9.0))
    return force, rate


def pulse_scores(platform: Platform, result, force, rate) -> tuple[float, str, float]:
    """Normalised f_z error, f_z correlation (as the table shows it: ``n/a`` where not
    defined, a cue without signal) and total of the perception score."""
    g = platform.gravity
    aircraft = perceive(force, rate, DT, g)
    cue = perceive(result.cue_specific_force, result.cue_angular_rate, DT, g)
    score = score_cues(aircraft, cue, DT)
    scale = max(float(np.sqrt(np.mean(aircraft.stacked()[:, 2] ** 2))),
                PerceptionParameters().threshold_z)
    correlation = score.axes["f_z"].correlation
    return (score.axes["f_z"].rms / scale,
            "n/a" if math.isnan(correlation) else f"{correlation:.2f}", score.total)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--times", type=float, nargs="+", default=[0.0, 2.0],
                        help="vertical onset time constants [s] (0: no filter)")
    args = parser.parse_args()
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    platform = Platform.default()
    g = platform.gravity
    rows = ["| cueing | held: onset [m/s²] | held: other sign [m/s²] | pulse: f_z error | "
            "pulse: f_z correlation | pulse: total |", "|---|---:|---:|---:|---:|---:|"]
    force, rate = pulse(g)
    classical = MotionCueing(platform, dt=DT).run(force, rate)
    error, correlation, total = pulse_scores(platform, classical, force, rate)
    rows.append(f"| classical washout | | | {error:.3f} | {correlation} | {total:.4f} |")
    for time in args.times:
        mpc = MpcParameters(compiled=True, budget=None, onset_time_force=(0.0, 0.0, time))
        cueing = MpcCueing(platform, dt=DT, mpc=mpc)
        hf, hr = held(g)
        deviation = cueing.run(hf, hr).cue_specific_force[:, 2] + g
        cueing.reset()
        error, correlation, total = pulse_scores(platform, cueing.run(force, rate), force, rate)
        rows.append(f"| MPC, onset_time_force z = {time:g} s | {-deviation[50:150].min():.3f} | "
                    f"{deviation.max():.3f} | {error:.3f} | {correlation} | {total:.4f} |")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
