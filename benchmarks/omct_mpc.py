"""The OMCT of the MPC against the classical washout's (commanded chain): cost and Bode plot.

    PYTHONPATH=src python3 benchmarks/omct_mpc.py --dir /tmp/omct_mpc [--frequencies K ...]
        [--tests N ...] [--workers 2] [--scale 1] [--png docs/omct_mpc.png]

Runs :func:`hexamodel.cueing.omct.run_omct` with ``algorithm="mpc"`` (compiled, no time
budget) one frequency at a time, in ``--workers`` processes, and keeps each frequency's
result in ``DIR/mpc_K.json`` with its wall time as it finishes (a run that is stopped keeps
what it finished; one that is started again skips the frequencies already there). Then the
classical washout's OMCT at the same frequencies (seconds), a table of the wall times, and,
with ``--png``, both overlaid (:func:`hexamodel.plotting.omct.omct_comparison_figure`).
``--plot-only`` redraws from ``DIR``.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from hexamodel import Platform, WashoutParameters  # noqa: E402
from hexamodel.cueing import omct  # noqa: E402


def one(k: int, scale: float, tests: tuple[int, ...] | None = None
        ) -> tuple[int, dict, float]:
    options = omct.OmctOptions(chain="commanded", algorithm="mpc")
    start = time.perf_counter()
    result = omct.run_omct(Platform.default(), WashoutParameters(),
                           omct.read_amplitudes() * scale, options, workers=1,
                           frequencies=(k,), tests=tests)
    return k, result.to_dict(), time.perf_counter() - start


def merge(parts: list[dict]) -> omct.OmctResult:
    """One OmctResult from per-frequency results' dictionaries (NaN where none ran)."""
    shape = (len(omct.TESTS), len(omct.FREQUENCIES))
    gain, phase, distortion, amplitude = (np.full(shape, np.nan) for _ in range(4))
    limits = [[() for _ in omct.FREQUENCIES] for _ in omct.TESTS]
    for part in parts:
        for i, entry in enumerate(part["tests"]):
            for k in range(len(omct.FREQUENCIES)):
                if entry["gain"][k] is None:
                    continue
                gain[i, k], phase[i, k] = entry["gain"][k], entry["phase_deg"][k]
                distortion[i, k], amplitude[i, k] = entry["distortion"][k], entry["amplitude"][k]
                limits[i][k] = tuple(entry["limits"][k])
    return omct.OmctResult(np.array(omct.FREQUENCIES), "commanded", omct.TESTS, amplitude,
                           gain, phase, distortion, tuple(tuple(r) for r in limits), "mpc")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, required=True)
    parser.add_argument("--frequencies", type=int, nargs="+", default=list(range(12)))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--tests", type=int, nargs="+", help="only these tests (1-10)")
    parser.add_argument("--png", type=Path)
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    args.dir.mkdir(parents=True, exist_ok=True)
    tag = "" if args.scale == 1.0 else f"_x{args.scale:g}"
    todo = [k for k in args.frequencies if not (args.dir / f"mpc{tag}_{k}.json").is_file()]
    options = omct.OmctOptions(chain="commanded")
    if todo and not args.plot_only:
        # Longest runs first, as run_omct orders them.
        todo.sort(key=lambda k: -options.timing(omct.FREQUENCIES[k])[3])
        print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
              f"{args.workers} workers", flush=True)
        start = time.perf_counter()
        with concurrent.futures.ProcessPoolExecutor(args.workers) as pool:
            tests = None if args.tests is None else tuple(args.tests)
            futures = [pool.submit(one, k, args.scale, tests) for k in todo]
            for future in concurrent.futures.as_completed(futures):
                k, data, seconds = future.result()
                data["wall_time_s"] = seconds
                (args.dir / f"mpc{tag}_{k}.json").write_text(json.dumps(data),
                                                              encoding="utf-8")
                runs = 10 if args.tests is None else len(args.tests)
                samples = runs * (options.timing(omct.FREQUENCIES[k])[3] + 2)
                print(f"k={k:2d} ({omct.FREQUENCIES[k]:.3g} rad/s): {seconds:7.1f} s for "
                      f"{samples} samples ({1e3 * seconds / samples:.2f} ms/sample); "
                      f"{time.perf_counter() - start:.0f} s so far", flush=True)
    parts = [json.loads(path.read_text(encoding="utf-8"))
             for path in sorted(args.dir.glob(f"mpc{tag}_*.json"))]
    ran = sorted({k for p in parts for t in p["tests"] for k, g in enumerate(t["gain"])
                  if g is not None})
    total = sum(p["wall_time_s"] for p in parts)
    runs = 10 if args.tests is None else len(args.tests)
    samples = sum(runs * (options.timing(omct.FREQUENCIES[k])[3] + 2) for k in ran)
    print(f"MPC OMCT: frequencies {ran}, {samples} samples, {total:.0f} s of worker time "
          f"({1e3 * total / max(samples, 1):.2f} ms/sample)")
    mpc = merge(parts)
    start = time.perf_counter()
    classical = omct.run_omct(Platform.default(), WashoutParameters(),
                              omct.read_amplitudes() * args.scale, options,
                              frequencies=tuple(ran),
                              tests=None if args.tests is None else tuple(args.tests))
    print(f"classical OMCT at the same frequencies: {time.perf_counter() - start:.1f} s")
    for i, test in enumerate(omct.TESTS):
        if np.all(np.isnan(mpc.gain[i])):
            continue
        print(f"{test.number:2d} {test.input:>5}->{test.output:<5} "
              + " ".join(f"{classical.gain[i, k]:.3g}/{mpc.gain[i, k]:.3g}"
                         f"{'*' if mpc.limited[i, k] else ''}" for k in ran))
    if args.png is not None:
        from hexamodel.plotting.omct import omct_comparison_figure

        title = (f"OMCT, commanded chain, default platform and washout: classical washout vs "
                 f"MPC (amplitudes x {args.scale:g} of the shipped table)")
        omct_comparison_figure({"classical washout": classical, "MPC": mpc},
                               title=title).savefig(args.png, dpi=70)
        print(f"plot: {args.png}")


if __name__ == "__main__":
    main()
