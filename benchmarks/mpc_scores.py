"""The MPC against the default and the tuned classical washout, by the perception score.

``PYTHONPATH=src python benchmarks/mpc_scores.py --tuned DIR [--cache DIR] [--table FILE.md]
[--json FILE] [--png FILE.png]`` cues JSBSim's AH-1S flight test windows
(:data:`mpc_flights.TRAINING`, the windows the MPC's defaults were chosen on and the
classical washout is tuned on, and :data:`mpc_flights.HELD_OUT`, seen by neither) on the
default platform with

- the classical washout with its default parameters;
- the classical washout tuned by ``hexamodel tune`` on the training windows (40 trials,
  seed 1, 2 workers: ``DIR/tuned.toml``; run first, into ``DIR``, when it is not there);
- the MPC with its default parameters (``prediction="decay"``: what a piloted flight allows;
  ``tracking="perceived"``), compiled, ``budget=None`` (every solve used, so the numbers do
  not depend on the load);
- the MPC with ``prediction="preview"``: the recorded flight's future known, the upper bound;
- both again with ``tracking="physical"``: the physical cue tracked instead of the perceived
  one, every other parameter the same (like for like), with ``--physical FIELD=VALUE ...``
  on top of the rest;
- with ``--variant LABEL FIELD=VALUE ...`` (repeatable), one more MPC row each, ``MPC,
  LABEL``: those fields over the defaults (and ``--mpc``), its prediction and tracking among
  them (e.g. ``--variant extrapolate "prediction='extrapolate'"``); ``--cueings NAME ...``
  keeps only those of the rows above (the two classical ones always), to save time.

Per window and cueing: the perception score's total and per-axis normalised errors, the
perceived-``f_z`` correlation, the safety layer's activity, the fallbacks and the legs' largest
stroke, speed and force usage along the commanded motion (``hexamodel.simulate``; 1 = at the
limit). Then the held-out sums and the targets of ``docs/mpc.md``; ``--docs PAGE.md`` writes
them between the page's ``<!-- begin: mpc_scores -->`` and ``<!-- end: mpc_scores -->``
lines. Needs jsbsim, casadi, daqp, gcc, optuna and Dask (for the tuning) and matplotlib
(``--png``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from docs_block import check_block, write_blocks  # noqa: E402
from mpc_flights import (  # noqa: E402
    HELD_OUT,
    TRAINING,
    add_variant_option,
    add_window_options,
    judge,
    shown,
    variants_of,
    window,
)

from hexamodel.analysis.cluster import open_client  # noqa: E402
from hexamodel.cueing.perception import AXES  # noqa: E402

CUEINGS = ("classical, default", "classical, tuned", "MPC, defaults (decay, perceived)",
           "MPC, preview", "MPC, decay, physical tracking", "MPC, preview, physical tracking")
MPCS = CUEINGS[2:]
BLOCK = "mpc_scores"


def tune(directory: Path) -> Path:
    """``DIR/tuned.toml``, running the documented tuning first when it is missing."""
    tuned = directory / "tuned.toml"
    if not tuned.exists():
        command = [sys.executable, "-c",
                   "import sys; from hexamodel.cli import main; sys.exit(main(sys.argv[1:]))",
                   "tune", "--jsbsim",
                   "ah1s_flight_test:1", "ah1s_flight_test:2", "--start", "110",
                   "--duration", "60", "--trials", "40", "--workers", "2", "--seed", "1",
                   "--out", str(directory), "--no-plot"]
        print("tuning the classical washout: hexamodel", " ".join(command[3:]), flush=True)
        subprocess.run(command, check=True)
    return tuned


def cue_window(scored, tuned: str, cache: str, overrides: dict | None = None,
               physical: dict | None = None, cueings: tuple[str, ...] = CUEINGS,
               variants: dict | None = None) -> list[dict]:
    """The cueings ``cueings`` of one window (run-in and window cued, the window judged): rows
    of :func:`mpc_flights.judge`; a name not in :data:`CUEINGS` is the MPC with the fields
    ``variants[name]``."""
    from hexamodel import Platform

    name, number, start, duration = scored
    platform = Platform.default()
    flown = window(number, start, duration, Path(cache))
    return [dict(judge(platform, flown, cued(cueing, platform, flown.motion, tuned, overrides,
                                             physical, (variants or {}).get(cueing))),
                 window=name, cueing=cueing, held_out=scored in HELD_OUT)
            for cueing in cueings]


def cued(cueing: str, platform, motion, tuned: str, overrides: dict | None = None,
         physical: dict | None = None, variant: dict | None = None):
    """The cueing named ``cueing`` (one of :data:`CUEINGS`, or a variant's) of the whole
    ``motion``: the default or tuned (``tuned``, a file) washout, or the MPC (compiled, every
    solve used) with its prediction and tracking, ``overrides`` (and, for physical tracking,
    ``physical``; for a name not in :data:`CUEINGS`, ``variant``) over its defaults."""
    from hexamodel import MotionCueing, WashoutParameters
    from hexamodel.cueing.mpc import MpcCueing, MpcParameters

    force, rate = motion.specific_force, motion.angular_rate
    if cueing.startswith("classical"):
        washout = (WashoutParameters() if cueing.endswith("default")
                   else WashoutParameters.from_file(tuned))
        return MotionCueing(platform, washout, dt=motion.step).run(force, rate)
    if cueing not in CUEINGS:
        mpc = MpcParameters(**dict(overrides or {}, **(variant or {}), compiled=True,
                                   budget=None))
        return MpcCueing(platform, dt=motion.step, mpc=mpc).run(force, rate)
    prediction = "preview" if "preview" in cueing else "decay"
    fields = dict(overrides or {})
    if cueing.endswith("physical tracking"):
        fields.update(physical or {}, tracking="physical")
    mpc = MpcParameters(**dict(fields, compiled=True, budget=None, prediction=prediction))
    return MpcCueing(platform, dt=motion.step, mpc=mpc).run(force, rate)


HEADER = ("| total | f_x | f_y | f_z | p | q | r | corr. f_z | safety layer | fallback | "
          "stroke | speed | force |")
RULE = "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"


def _names(rows: list[dict]) -> list[str]:
    """The cueings of ``rows``, in their order."""
    return list(dict.fromkeys(r["cueing"] for r in rows))


def table(rows: list[dict]) -> str:
    """The sums over the training and over the held-out windows (usage and safety layer:
    the largest), then every window."""
    lines = ["| windows | cueing " + HEADER, "|---|---" + RULE]
    for held in (False, True):
        if not any(r["held_out"] == held for r in rows):
            continue  # (mpc_other_aircraft.py: held-out windows only)
        tuned = sum(r["total"] for r in rows
                    if r["cueing"] == "classical, tuned" and r["held_out"] == held)
        for cueing in _names(rows):
            mine = [r for r in rows if r["cueing"] == cueing and r["held_out"] == held]
            total = sum(r["total"] for r in mine)
            axes = " | ".join(f"{sum(r['axes'][a] for r in mine):.3f}" for a in AXES)
            usage = [max(r["usage"][k] for r in mine) for k in ("stroke", "speed", "force")]
            limited = 100 * max(r["limited_fraction"] for r in mine)
            change = "" if cueing.startswith("classical") else \
                f" ({100 * (total / tuned - 1):+.1f} %)"
            lines.append(f"| {'held out' if held else 'training'} | {cueing} | "
                         f"**{total:.4f}**{change} | {axes} | | {limited:.2f} % | "
                         f"{sum(r['fallback'] for r in mine)} | "
                         + " | ".join(f"{x:.2f}" for x in usage) + " |")
    lines += ["", "| window | cueing " + HEADER, "|---|---" + RULE]
    for row in rows:
        u = row["usage"]
        axes = " | ".join(f"{row['axes'][a]:.3f}" for a in AXES)
        lines.append(f"| {row['window']}{' (held out)' if row['held_out'] else ''} | "
                     f"{row['cueing']} | **{row['total']:.4f}** | {axes} | "
                     f"{shown(row['correlation']['f_z'], '.2f')} | "
                     f"{100 * row['limited_fraction']:.2f} % "
                     f"| {row['fallback']} | {u['stroke']:.2f} | {u['speed']:.2f} | "
                     f"{u['force']:.2f} |")
    return "\n".join(lines)


def _error(value: float) -> str:
    """A normalised error as the targets print it: three decimals, or two significant digits
    below 0.01 (where three decimals would print 0.000 > 0.000)."""
    return f"{value:.3f}" if value >= 0.01 else f"{value:.2g}"


def targets(rows: list[dict]) -> str:
    """The targets of docs/mpc.md on the held-out windows, met or not, with the numbers."""
    held = [r for r in rows if r["held_out"]]

    def of(cueing):
        return [r for r in held if r["cueing"] == cueing]

    lines = []
    tuned = sum(r["total"] for r in of("classical, tuned"))
    for cueing in [c for c in _names(rows) if not c.startswith("classical")]:
        mpc = of(cueing)
        total = sum(r["total"] for r in mpc)
        change = 100 * (total / tuned - 1)
        lines.append(f"- {cueing}: held-out total {total:.4f} against the tuned classical's "
                     f"{tuned:.4f} ({change:+.1f} %; target -15 %): "
                     f"{'met' if change <= -15 else 'NOT met'}")
        worse = [f"{r['window']} {a} {_error(r['axes'][a])} > {_error(d['axes'][a])}"
                 for r, d in zip(mpc, of("classical, default"), strict=True) for a in AXES
                 if r["axes"][a] > d["axes"][a] + 1e-9]
        lines.append(f"  - no axis worse than the default classical's: "
                     f"{'met' if not worse else 'NOT met: ' + '; '.join(worse)}")
        correlation = ", ".join(shown(r["correlation"]["f_z"], ".2f") for r in mpc)
        lines.append(f"  - perceived f_z correlation: {correlation} (target > 0.5)")
        more = [r["window"] for r, c in zip(mpc, of("classical, default"), strict=True)
                if r["limited_fraction"] > c["limited_fraction"] or not r["legs_within_limits"]]
        lines.append(f"  - no more safety-layer activity, legs within limits: "
                     f"{'met' if not more else 'NOT met: ' + ', '.join(more)}")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_window_options(parser)
    parser.add_argument("--mpc", nargs="*", default=[], metavar="FIELD=VALUE",
                        help="MpcParameters fields (Python literals) instead of the defaults")
    parser.add_argument("--physical", nargs="*", default=[], metavar="FIELD=VALUE",
                        help="more MpcParameters fields for the physical-tracking rows")
    add_variant_option(parser)
    parser.add_argument("--cueings", nargs="+", choices=MPCS, metavar="NAME",
                        help=f"only these of the MPC rows {MPCS} (default: all)")
    parser.add_argument("--table", type=Path)
    parser.add_argument("--docs", type=Path, help="write the tables into this page's block")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--png", type=Path, help="perceived signals of the first held-out "
                        "window")
    args = parser.parse_args()
    if args.docs is not None:
        check_block(args.docs, BLOCK)
    tuned = tune(args.tuned)
    windows = TRAINING + HELD_OUT
    for _, variant, start, duration in windows:
        window(variant, start, duration, args.cache)
    import ast

    overrides = {key: ast.literal_eval(value) for key, value in
                 (item.split("=", 1) for item in args.mpc)}
    physical = {key: ast.literal_eval(value) for key, value in
                (item.split("=", 1) for item in args.physical)}
    names = CUEINGS[:2] + tuple(c for c in MPCS if args.cueings is None or c in args.cueings)
    variants = variants_of(args.variant)
    names += tuple(variants)
    with open_client(workers=2) as pool:  # a local Dask cluster
        futures = [pool.submit(cue_window, w, str(tuned), str(args.cache), overrides,
                               physical, names, variants) for w in windows]
        rows = []
        for scored, future in zip(windows, futures, strict=True):
            rows += future.result()
            print(f"{scored[0]}: " + ", ".join(f"{r['cueing']} {r['total']:.4f}"
                                               for r in rows[-len(names):]), flush=True)
    text = table(rows) + "\n\n" + targets(rows)
    print("\n" + text)
    if args.table is not None:
        args.table.write_text(text + "\n", encoding="utf-8")
    write_blocks(args.docs, {BLOCK: text})
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1), encoding="utf-8")
    if args.png is not None:
        figure(HELD_OUT[0], str(tuned), args.cache).savefig(args.png, dpi=80)
        print(f"plot: {args.png}")


def figure(scored, tuned: str, cache: Path):
    """Perceived signals of window ``scored``: aircraft, classical default and tuned, MPC
    (cued from the run-in on, shown over the window)."""
    import numpy as np

    from hexamodel import Platform
    from hexamodel.cueing.perception import perceive
    from hexamodel.plotting.base import new_figure

    name, variant, start, duration = scored
    platform = Platform.default()
    flown = window(variant, start, duration, cache)
    motion, k = flown.motion, flown.first
    force, rate = motion.specific_force, motion.angular_rate
    series = {"aircraft": perceive(force, rate, motion.step, platform.gravity).stacked()[k:]}
    for label, cueing in zip(("classical, default", "classical, tuned", "MPC, defaults"),
                             CUEINGS[:3], strict=True):
        result = cued(cueing, platform, motion, tuned)
        series[label] = perceive(result.cue_specific_force, result.cue_angular_rate,
                                 motion.step, platform.gravity).stacked()[k:]
    fig = new_figure(figsize=(11, 7.5))
    axes = fig.subplots(3, 2, sharex=True)
    labels = ("f_x [m/s²]", "f_y [m/s²]", "f_z + g [m/s²]", "p [°/s]", "q [°/s]", "r [°/s]")
    for i, ax in enumerate(axes.T.reshape(-1)):
        scale = 1.0 if i < 3 else np.degrees(1.0)
        for label, values in series.items():
            ax.plot(motion.time[k:], scale * values[:, i], "k--" if label == "aircraft" else "-",
                    lw=1.0, label=label)
        ax.set_ylabel("perceived " + labels[i], fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"AH-1S flight test, {name} (held out): perceived motion, aircraft axes")
    fig.tight_layout()
    return fig


if __name__ == "__main__":
    main()
