"""The MPC against the default and the tuned classical washout on other aircraft.

``PYTHONPATH=src python benchmarks/mpc_other_aircraft.py --tuned DIR [--cache DIR]
[--fresh] [--variant LABEL FIELD=VALUE ...] [--docs PAGE.md]`` cues the held-out flights of
other aircraft (:data:`mpc_flights.OTHER_AIRCRAFT`: four of JSBSim's own scripts, a Boeing
737 and a Cessna 172; with ``--fresh`` the second set, :data:`mpc_flights.FRESH_AIRCRAFT`,
five more chosen by a rule, written into the block ``mpc_fresh_aircraft``) on the default
platform with the cueings of ``mpc_scores.py`` (the classical washout, default and tuned on
the AH-1S training windows; the MPC with its defaults, with the preview and with physical
tracking; compiled, every solve used; with ``--variant``, repeatable, one more MPC row each,
as ``mpc_scores.py`` has them) and judges them as ``mpc_scores.py`` judges a window: per
flight and cueing the perception score's total and per-axis normalised errors, the
perceived-``f_z`` correlation, the safety layer, the fallbacks and the legs' usage, then the
sums and the targets of ``docs/mpc.md``. ``--docs PAGE.md`` writes them between the page's
``<!-- begin: BLOCK -->`` and ``<!-- end: BLOCK -->`` lines (``mpc_other_aircraft``, or
``mpc_fresh_aircraft`` with ``--fresh``); the numbers do not depend on the machine's load.
Needs what ``mpc_scores.py`` needs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import (  # noqa: E402
    FRESH_AIRCRAFT,
    OTHER_AIRCRAFT,
    add_variant_option,
    add_window_options,
    variants_of,
    window,
)
from mpc_scores import CUEINGS, cue_window, table, targets, tune  # noqa: E402

from hexamodel.analysis.cluster import open_client  # noqa: E402

BLOCK = "mpc_other_aircraft"
FRESH_BLOCK = "mpc_fresh_aircraft"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_window_options(parser)
    add_variant_option(parser)
    parser.add_argument("--fresh", action="store_true",
                        help="the second set of other aircraft (FRESH_AIRCRAFT)")
    parser.add_argument("--docs", type=Path, help="write the tables into this page's block")
    args = parser.parse_args()
    variants = variants_of(args.variant)
    flights, block = ((FRESH_AIRCRAFT, FRESH_BLOCK) if args.fresh
                      else (OTHER_AIRCRAFT, BLOCK))
    if args.docs is not None:
        check_block(args.docs, block)
    tuned = tune(args.tuned)
    for _, script, start, duration in flights:
        window(script, start, duration, args.cache)
    with open_client(workers=2) as pool:  # a local Dask cluster
        futures = [pool.submit(cue_window, flight, str(tuned), str(args.cache), None, None,
                               CUEINGS + tuple(variants), variants)
                   for flight in flights]
        rows = []
        for flight, future in zip(flights, futures, strict=True):
            mine = [dict(row, held_out=True) for row in future.result()]
            rows += mine
            print(f"{flight[0]}: " + ", ".join(f"{r['cueing']} {r['total']:.4f}"
                                               for r in mine), flush=True)
    text = table(rows) + "\n\n" + targets(rows)
    print("\n" + text)
    write_blocks(args.docs, {block: text})


if __name__ == "__main__":
    main()
