"""Throughput of the core on a batch of N samples: the compiled batch core, the numpy core
(``compiled=False``) and a plain C floor, in one run.

Run: ``PYTHONPATH=src python benchmarks/core_throughput.py [N]``. Prints a Markdown table.
The floor is ``benchmarks/core_floor.c``, compiled here with the step library's flags: plain
C loops over the same poses for inverse kinematics and the seed model's inverse dynamics
(checked against the core before it counts); "share of the floor" is the compiled core's rate
over the floor's. The library call includes its Python side (validation, broadcasting, output
arrays). Every rate is the best of a few repeats, the numpy and compiled paths alternating.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from timing import best_time

from hexamodel import Platform, simulate
from hexamodel._compiled.build import CFLAGS, find_compiler
from hexamodel.analysis import simulation
from hexamodel.trajectories import multisine

HERE = Path(__file__).resolve().parent


def floor_rates(platform: Platform, q, qd, qdd) -> tuple[float, float]:
    """The plain C floor's (inverse kinematics, seed-model inverse dynamics) samples/s."""
    n = q.shape[0]
    payload = platform.payload
    constants = np.concatenate([platform.base_joints.ravel(), platform.platform_joints.ravel(),
                                [payload.mass, payload.Ixx, payload.Iyy, payload.Izz,
                                 platform.gravity], platform.payload_com])
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        constants.tofile(folder / "c.bin")
        np.hstack([q, qd, qdd]).tofile(folder / "q.bin")
        flags = [f for f in CFLAGS if f not in ("-shared", "-fPIC")]
        subprocess.run([*find_compiler(), *flags, "-o", str(folder / "floor"),
                        str(HERE / "core_floor.c"), "-lm"], check=True)
        done = subprocess.run([str(folder / "floor"), str(folder / "c.bin"),
                               str(folder / "q.bin"), str(n)], check=True,
                              capture_output=True, text=True)
        forces = np.fromfile(folder / "q.bin")[18 * n:].reshape(n, 6)
    want = platform.inverse_dynamics(q, qd, qdd, compiled=False)
    error = np.max(np.abs(forces - want)) / np.max(np.abs(want))
    assert error < 1e-9, f"the floor's forces differ from the core's by {error:.1e}"
    ik, dynamics, _ = done.stdout.split()
    return float(ik), float(dynamics)


def main(n: int = 100_000) -> None:
    platform = Platform.default()
    seed = platform.seed_model()
    rng = np.random.default_rng(0)
    span = np.array([0.2, 0.2, 0.15, 0.2, 0.2, 0.3])
    q = platform.neutral_pose + rng.uniform(-1, 1, (n, 6)) * span
    qd = rng.normal(0, 0.3, (n, 6))
    qdd = rng.normal(0, 2.0, (n, 6))
    lengths = platform.inverse_kinematics(q)
    floor_ik, floor_id = floor_rates(seed, q, qd, qdd)

    cases = {
        "inverse kinematics": (lambda c: platform.inverse_kinematics(q, compiled=c), floor_ik),
        "Jacobian": (lambda c: platform.jacobian(q, compiled=c), None),
        "forward kinematics (residual ≤ 1e-11 m)": (
            lambda c: platform.forward_kinematics(lengths, compiled=c), None),
        "inverse dynamics, seed model": (
            lambda c: seed.inverse_dynamics(q, qd, qdd, compiled=c), floor_id),
        "inverse dynamics, legs + friction": (
            lambda c: platform.inverse_dynamics(q, qd, qdd, compiled=c), None),
        "condition number": (lambda c: platform.condition_number(q, compiled=c), None),
    }
    result = platform.solve_forward_kinematics(lengths)
    print(f"N = {n} samples, numpy {np.__version__}; FK max residual "
          f"{np.max(result.residual):.1e} m, max pose error {np.max(np.abs(result.pose - q)):.1e}")
    print()
    print("| operation | compiled [samples/s] | numpy [samples/s] | compiled / numpy "
          "| plain C floor [samples/s] | share of the floor |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, (run, floor) in cases.items():
        best = {True: 0.0, False: 0.0}
        for _ in range(3):
            for compiled in (True, False):
                best[compiled] = max(best[compiled],
                                     n / best_time(lambda run=run, c=compiled: run(c), 1))
        share = (f"{floor:,.0f} | {best[True] / floor:.0%}" if floor else " | ")
        print(f"| {name} | {best[True]:,.0f} | {best[False]:,.0f} | "
              f"{best[True] / best[False]:.1f}× | {share} |")

    # 60 s at 1 kHz of six-axis multisine (as benchmarks/workspace_and_trajectories.py): the
    # compiled path as simulate runs it (two threads from simulation.THREADED samples on), on
    # one thread, and numpy; wall and CPU time, each the best of a few.
    trajectory = multisine(platform.neutral_pose, [0.05, 0.05, 0.04, 0.03, 0.03, 0.05],
                           60.0, 1000.0)
    threaded = simulation.THREADED
    runs = {"compiled": (None, threaded), "compiled, one thread": (None, len(trajectory) + 1),
            "numpy": (False, threaded)}
    times = {}
    for name, (compiled, threshold) in runs.items():
        simulation.THREADED = threshold
        times[name] = _wall_and_cpu(lambda c=compiled: simulate(platform, trajectory,
                                                                compiled=c), 5 if compiled
                                    is None else 2)
    simulation.THREADED = threaded
    print()
    print(f"simulate, {len(trajectory)} samples ({trajectory.duration:g} s at 1 kHz), "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}:")
    for name, (wall, cpu) in times.items():
        print(f"- {name}: {wall * 1e3:.0f} ms wall, {cpu * 1e3:.0f} ms CPU "
              f"(numpy / this: {times['numpy'][0] / wall:.1f}× wall)")


def _wall_and_cpu(function, repeats: int) -> tuple[float, float]:
    """Best wall time and best CPU time (this process, all threads) of ``repeats`` calls."""
    wall = cpu = float("inf")
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        function()
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100_000)
