"""Cost of a motion-cueing step when the host's step size drifts in its last bits.

The washout discretises exactly (first-order hold: eight matrix exponentials per step size)
and keeps the discretisations of four step sizes. A host whose step changes in its last bits
at every step (here up to 8 units in the last place either way, 17 values) makes a cache keyed
on the exact step (``HEXA_FOH_TOLERANCE=0``, as before) recompute them nearly every step; keyed
within 1e-9 of the step (the default) they are computed once. (A host that passes the
differences ``t_{k+1} - t_k`` of its clock ``t_k = k h`` changes the step only every few
hundred steps: the four slots hold those already.)
Both builds of the C step library run in this one process (``benchmarks/cueing_drift_loop.c``,
a C loop over ``hexa_model_step`` in ``input_mode`` 1, 200 000 steps, best of 5 interleaved
rounds), and the table gives microseconds a step.

Usage: ``python benchmarks/cueing_drift.py``
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from hexamodel.step import native  # noqa: E402

BUILDS = {"exact step key (before)": ["-DHEXA_FOH_TOLERANCE=0"],
          "key within 1e-9 of the step (now)": []}


def main() -> int:
    compiler = native.find_compiler()
    if compiler is None:
        print("no C compiler", file=sys.stderr)
        return 1
    flags = [flag for flag in native.CFLAGS if flag not in ("-shared", "-fPIC")]
    rows = []
    with tempfile.TemporaryDirectory() as temp:
        programs = {}
        for name, extra in BUILDS.items():
            program = Path(temp) / f"loop{len(programs)}"
            subprocess.run([*compiler, *flags, *extra, f"-I{native.SOURCE_DIR}", "-o",
                            str(program), str(ROOT / "benchmarks" / "cueing_drift_loop.c"),
                            *map(str, native.sources()), "-lm"], check=True)
            programs[name] = program
        for name, program in programs.items():
            constant, drifting, distinct = subprocess.run(
                [str(program)], capture_output=True, text=True, check=True).stdout.split()
            rows.append((name, float(constant), float(drifting), int(distinct)))
    print("| cache | constant h [µs/step] | drifting h [µs/step] | drifting / constant |")
    print("|---|---:|---:|---:|")
    for name, constant, drifting, _ in rows:
        print(f"| {name} | {constant:.2f} | {drifting:.2f} | {drifting / constant:.2f} |")
    print(f"\n(drifting h: {rows[0][3]} distinct step sizes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
