"""Why a heave cue at 1 rad/s costs heave error on slow flights: the OMCT's heave response
(test 6, ``f_z`` to ``f_z``, commanded chain) below and around 1 rad/s, gain and phase.

``PYTHONPATH=src python benchmarks/mpc_heave_phase.py [--docs docs/mpc.md]`` runs test 6 of
the OMCT at 0.25-1.58 rad/s for the classical washout (default parameters) and the MPC
(default ``MpcParameters``, compiled, no budget) on the default platform. Besides gain ``G``
and phase ``phi`` it prints ``G cos(phi)``: for a vertical force that is a slow sinusoid,
the cue's error relative to giving no cue at all is ``|1 - G e^{i phi}|``, which is
``1 - G cos(phi)`` to first order in ``G``. A negative ``G cos(phi)`` is a cue worse than
none; near ``phi = +-90 deg`` a cue costs only ``G^2 / 2``. ``--docs PAGE.md`` writes the
table between the page's ``<!-- begin: mpc_heave_phase -->`` and
``<!-- end: mpc_heave_phase -->`` lines. The numbers do not depend on the machine's load.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402

from hexamodel import Platform, WashoutParameters  # noqa: E402
from hexamodel.cueing import omct  # noqa: E402

#: Indices of ``omct.FREQUENCIES`` judged: 0.251 to 1.58 rad/s.
FREQUENCIES = (2, 3, 4, 5, 6)
BLOCK = "mpc_heave_phase"


def response(algorithm: str) -> list[tuple[float, float]]:
    """(gain, phase [deg]) of test 6 at :data:`FREQUENCIES`."""
    mpc = None
    if algorithm == "mpc":
        from hexamodel.cueing.mpc import MpcParameters

        mpc = MpcParameters(compiled=True, budget=None)
    options = omct.OmctOptions(chain="commanded", algorithm=algorithm, mpc=mpc)
    result = omct.run_omct(Platform.default(), WashoutParameters(), options=options,
                           workers=1, tests=(6,), frequencies=FREQUENCIES)
    row = [i for i, test in enumerate(omct.TESTS) if test.number == 6][0]
    return [(float(result.gain[row, k]), float(result.phase_deg[row, k])) for k in FREQUENCIES]


def table() -> str:
    header = " | ".join(f"{omct.FREQUENCIES[k]:.3g}" for k in FREQUENCIES)
    lines = [f"| cueing | quantity | {header} |",
             "|---|---|" + "---:|" * len(FREQUENCIES)]
    for label, algorithm in (("classical, default", "classical"), ("MPC, defaults", "mpc")):
        points = response(algorithm)
        lines.append(f"| {label} | gain | " + " | ".join(f"{g:.3g}" for g, _ in points) + " |")
        lines.append(f"| {label} | phase [°] | "
                     + " | ".join(f"{p:.0f}" for _, p in points) + " |")
        lines.append(f"| {label} | G cos(phi) | " + " | ".join(
            f"{g * math.cos(math.radians(p)):+.4f}" for g, p in points) + " |")
    return "\n".join(lines) + "\n\nFrequencies in rad/s; test 6 of the OMCT, commanded chain."


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs", type=Path, help="write the table into this page's block")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    text = table()
    print(text)
    write_blocks(args.docs, {BLOCK: text})


if __name__ == "__main__":
    main()
