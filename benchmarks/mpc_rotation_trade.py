"""What the MPC's rotational cues cost and buy: the directions that trade tilt against rotation.

``PYTHONPATH=src python benchmarks/mpc_rotation_trade.py --tuned DIR [--cache DIR]
[--variant LABEL FIELD=VALUE ...] [--docs PAGE.md]`` cues every window of ``mpc_flights``
(the training windows, the AH-1S held-out ones and the other aircraft's) with the default and
the tuned classical washout and with the MPC's defaults changed in one direction at a time
(:data:`TRADES`: heavier roll- and pitch-rate weights, a lower tilt-rate limit, lighter surge
and sway weights, surge and sway scaled by half as the washout scales them, the tilt
coordination; with
``--variant``, repeatable, one more row each) and prints, per cueing, the sum of the totals
on each set of windows (against the tuned washout's on the held-out sets), the other
aircraft's roll- and pitch-rate errors summed over their flights, the lift-off's
perceived-``f_z`` correlation, and how many (window, axis) pairs are worse than the default
washout's. The held-out flights are cued here, so nothing on this table may choose the
defaults (issue #20 allows AH-1S variants 1 and 2 only): it shows what the targets not met
would cost. One job per window on a local Dask cluster of two workers; ``--docs PAGE.md``
writes the table between the page's ``<!-- begin: mpc_rotation_trade -->`` and
``<!-- end: mpc_rotation_trade -->`` lines. The numbers do not depend on the load.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import (  # noqa: E402
    HELD_OUT,
    OTHER_AIRCRAFT,
    TRAINING,
    add_variant_option,
    add_window_options,
    shown,
    variants_of,
    window,
)
from mpc_scores import cue_window, tune  # noqa: E402

from hexamodel.analysis.cluster import open_client  # noqa: E402
from hexamodel.cueing.mpc import MpcParameters  # noqa: E402
from hexamodel.cueing.perception import AXES  # noqa: E402

BLOCK = "mpc_rotation_trade"
CLASSICAL = ("classical, default", "classical, tuned")


def _scaled(name: str, factors: tuple[float, float, float]) -> tuple[float, float, float]:
    """The default of the per-axis field ``name`` times ``factors``, component by component."""
    return tuple(d * f for d, f in zip(getattr(MpcParameters(), name), factors, strict=True))


#: "MPC, label": the fields changed from the defaults, one direction at a time.
TRADES = {
    "MPC, defaults": {},
    **{f"MPC, roll and pitch rate weights × {k:g}": {"weight_rate": _scaled(
        "weight_rate", (k, k, 1.0))} for k in (3.0, 10.0, 30.0)},
    **{f"MPC, tilt-rate limit {rate:g} °/s": {"tilt_rate_limit": math.radians(rate)}
       for rate in (2.0, 1.5, 1.0)},
    "MPC, surge and sway weights × 0.3": {"weight_force": _scaled("weight_force",
                                                                  (0.3, 0.3, 1.0))},
    "MPC, surge and sway scaled by 0.5": {"scale_force": (0.5, 0.5, 1.0)},
    # the structure's handover, not a weight: the tilt pulled toward the force's, low-passed
    **{f"MPC, tilt coordination {weight:g}, {time:g} s": {
        "weight_tilt_coordination": weight, "tilt_coordination_time": time}
       for weight, time in ((3000.0, 2.0), (3000.0, 6.0))},
}
SETS = (("training", TRAINING), ("AH-1S held out", HELD_OUT),
        ("other aircraft", OTHER_AIRCRAFT))


LIFT_OFF = HELD_OUT[2][0]


def summary(rows: list[dict], trades: dict[str, dict]) -> str:
    """The table: per cueing, the sets' totals, the other aircraft's p and q, the lift-off's
    perceived-``f_z`` correlation, the pairs worse than the default washout's."""
    def of(cueing: str, windows) -> list[dict]:
        names = [w[0] for w in windows]
        return sorted((r for r in rows if r["cueing"] == cueing and r["window"] in names),
                      key=lambda r: names.index(r["window"]))

    lines = ["| cueing | training | AH-1S held out (against tuned) | other aircraft "
             "(against tuned) | other aircraft p | other aircraft q | lift-off corr. f_z | "
             "pairs worse than the default washout: AH-1S held out, other aircraft |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    tuned = {label: sum(r["total"] for r in of("classical, tuned", windows))
             for label, windows in SETS[1:]}
    for cueing in CLASSICAL + tuple(trades):
        cells = []
        for label, windows in SETS:
            total = sum(r["total"] for r in of(cueing, windows))
            change = "" if label == "training" else f" ({100 * (total / tuned[label] - 1):+.1f} %)"
            cells.append(f"{total:.4f}{change}")
        other = of(cueing, OTHER_AIRCRAFT)
        cells += [f"{sum(r['axes'][a] for r in other):.3f}" for a in ("p", "q")]
        lift_off = [r for r in rows if r["cueing"] == cueing and r["window"] == LIFT_OFF]
        cells.append(shown(lift_off[0]["correlation"]["f_z"], ".2f"))
        worse = [sum(r["axes"][a] > d["axes"][a] + 1e-9
                     for r, d in zip(of(cueing, windows), of("classical, default", windows),
                                     strict=True) for a in AXES)
                 for _, windows in SETS[1:]]
        cells.append(f"{worse[0]} of {6 * len(HELD_OUT)}, {worse[1]} of {6 * len(OTHER_AIRCRAFT)}")
        lines.append(f"| {cueing} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + (
        "\n\nTotals: sums over each set's windows of the perception score's total (lower is "
        "better), judged after the run-in. p, q: the normalised errors summed over the other "
        "aircraft's four flights. Cued on held-out flights: not for choosing the defaults.")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_window_options(parser)
    add_variant_option(parser)
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    trades = dict(TRADES, **variants_of(args.variant))
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    tuned = tune(args.tuned)
    windows = [w for _, group in SETS for w in group]
    for _, variant, start, duration in windows:
        window(variant, start, duration, args.cache)
    with open_client(workers=2) as pool:  # a local Dask cluster
        futures = [pool.submit(cue_window, scored, str(tuned), str(args.cache), None, None,
                               CLASSICAL + tuple(trades), trades) for scored in windows]
        rows = []
        for scored, future in zip(windows, futures, strict=True):
            rows += future.result()
            print(f"{scored[0]}: done", flush=True)
    text = summary(rows, trades)
    print("\n" + text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
