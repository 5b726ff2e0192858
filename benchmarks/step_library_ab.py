"""The batch core of this checkout against another's, in one run: ``simulate``'s C pass and the
condition number alone, on the same samples, the two libraries alternating.

A library whose pass does not check the limit rule (before it was done in C; its flags are
left unwritten) has numpy's ``within_limits`` on its outputs added to its pass, so that both
rows time the same work.

Run: ``PYTHONPATH=src python benchmarks/step_library_ab.py OTHER [REPEATS]``, where OTHER is
another checkout of the repository (e.g. ``git worktree add /tmp/before main``). Both step
libraries are compiled here with the library's flags (``hexamodel._compiled.build.CFLAGS``)
and called through ctypes on 60 s of six-axis multisine at 1 kHz (60 001 samples, as
``benchmarks/core_throughput.py``), one thread. Prints each one's best CPU time of REPEATS
(default 10) calls, the ratios, and how far the two libraries' condition numbers differ.
"""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hexamodel import Platform
from hexamodel._compiled import batch as _batch
from hexamodel._compiled.build import CFLAGS, find_compiler
from hexamodel.step.contract import limit_values, within_limits
from hexamodel.trajectories import multisine

HERE = Path(__file__).resolve().parents[1]
SOURCES = Path("src/hexamodel/step/csrc")


def build(checkout: Path, target: Path) -> ctypes.CDLL:
    """The step library of ``checkout``, compiled to ``target`` and bound as the core binds
    it."""
    folder = checkout / SOURCES
    if not folder.is_dir():
        raise SystemExit(f"{checkout}: no {SOURCES} (not a checkout of the repository)")
    subprocess.run([*find_compiler(), *CFLAGS, f"-I{folder}", "-o", str(target),
                    *map(str, sorted(folder.glob("*.c"))), "-lm"], check=True)
    library = ctypes.CDLL(str(target))
    for name, restype, argtypes in _batch._SIGNATURES:
        function = getattr(library, name)
        function.restype, function.argtypes = restype, argtypes
    return library


def main(other: str, repeats: int = 10) -> None:
    platform = Platform.default()
    trajectory = multisine(platform.neutral_pose, [0.05, 0.05, 0.04, 0.03, 0.03, 0.05],
                           60.0, 1000.0)
    n = len(trajectory)
    constants = _batch.platform_constants(platform)
    pose, rate, acceleration = (np.ascontiguousarray(a) for a in (
        trajectory.pose, trajectory.velocity, trajectory.acceleration))
    scale = platform.geometry.platform_scale
    with tempfile.TemporaryDirectory() as folder:
        libraries = {"this checkout": build(HERE, Path(folder) / "this.so"),
                     str(other): build(Path(other).resolve(), Path(folder) / "other.so")}
        outs = {name: [np.empty((n, 6)) for _ in range(4)] + [np.empty(n)]
                + [np.empty((n, 6)) for _ in range(4)] for name in libraries}
        limits = np.array([*limit_values(platform), *platform.joint_limits.cosine_limits()])
        flags = {name: [np.full((n, 6), 2, dtype=np.uint8) for _ in range(4)]
                 + [np.full(n, 2, dtype=np.uint8)] for name in libraries}
        conditions = {name: np.empty(n) for name in libraries}
        best = {name: [np.inf, np.inf] for name in libraries}
        for _ in range(repeats):
            for name, library in libraries.items():
                start = time.process_time()
                library.hexa_batch_simulate(constants.ctypes.data, n, pose.ctypes.data,
                                            rate.ctypes.data, acceleration.ctypes.data, scale,
                                            *(out.ctypes.data for out in outs[name]),
                                            limits.ctypes.data,
                                            *(flag.ctypes.data for flag in flags[name]))
                if np.any(flags[name][-1] == 2):    # no limit rule in C: numpy's
                    lengths, speeds, _, forces, condition, _, _, base, top = outs[name]
                    within_limits(platform, lengths, speeds, forces, condition,
                                  joint_cosines=(base, top))
                middle = time.process_time()
                library.hexa_batch_condition(constants.ctypes.data, n, pose.ctypes.data,
                                             scale, conditions[name].ctypes.data)
                end = time.process_time()
                best[name][0] = min(best[name][0], middle - start)
                best[name][1] = min(best[name][1], end - middle)
    this, that = libraries
    print(f"{n} samples, one thread, best CPU time of {repeats}, load average "
          f"{os.getloadavg()[0]:.1f}")
    print()
    print("| library | simulate's C pass with the limit rule [ms] | condition number alone [ms] |")
    print("|---|---:|---:|")
    for name, (simulate_time, condition_time) in best.items():
        print(f"| {name} | {simulate_time * 1e3:.1f} | {condition_time * 1e3:.1f} |")
    print(f"| {that} / this | {best[that][0] / best[this][0]:.2f} | "
          f"{best[that][1] / best[this][1]:.2f} |")
    print()
    print("largest relative difference of the condition numbers: "
          f"{np.max(np.abs(conditions[this] / conditions[that] - 1)):.1e}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 10)
