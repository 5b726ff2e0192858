"""``hexamodel cue``: motion cueing of a flight (CSV or JSBSim), legs against their limits."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.cli.progress import ProgressBar

#: A JSBSim flight's defaults: its time [s] and sampling step [s].
DURATION, STEP = 60.0, 0.01


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "cue", help="motion cueing (classical washout or MPC) of a flight model's motion, legs "
        "against their limits",
        description="Run motion cueing (the classical washout, or model-predictive cueing), "
        "the safety layer and the pilot's cues on an "
        "aircraft's motion (a CSV file t, f_x, f_y, f_z, p, q, r: specific force at the pilot "
        "[m/s2] and body rates [rad/s], aircraft body axes, evenly sampled; or a JSBSim "
        "script), then the platform's legs along the commanded motion; print peaks and "
        "margins and how often the safety layer acted. The washout's parameters come from "
        "the [washout] table of --config.",
    )
    add_config_argument(parser)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--motion", type=Path, metavar="FILE.csv", help="aircraft motion CSV")
    source.add_argument("--jsbsim", metavar="SCRIPT[:VARIANT]",
                        help="fly a JSBSim script (e.g. ah1s_flight_test) instead; "
                        "SCRIPT:VARIANT as tune and gui take it is SCRIPT --variant VARIANT")
    parser.add_argument("--variant", type=int, metavar="N",
                        help="with --jsbsim: simulation/test-variant (AH-1S: 1 fast flight, "
                        "2 trimmed, 3 autorotation, 4 hover ceiling; they fly alike for "
                        "their first 120 s: give a --duration beyond; default: the "
                        "script's own, 1 for the AH-1S)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help=f"with --jsbsim: flight time [s] (default: {DURATION:g})")
    parser.add_argument("--step", type=float, metavar="H",
                        help=f"with --jsbsim: sampling step [s] (default: {STEP:g})")
    parser.add_argument("--algorithm", choices=("classical", "mpc"), default="classical",
                        help="classical: the linear washout with tilt coordination (default); "
                        "mpc: model-predictive cueing (needs casadi: pip install "
                        "'hexamodel[mpc]'; the first run for a platform compiles its solver, "
                        "about a minute, cached in ~/.cache/hexamodel), with the classical "
                        "washout as fallback for a solve that fails or overruns")
    parser.add_argument("--budget", type=float, metavar="S",
                        help="mpc: wall time [s] a solve may take before its sample falls back "
                        "(default: 0.009; 0 = always fall back)")
    common.add_mpc_mode_arguments(parser)
    common.add_mpc_file_argument(parser)
    parser.add_argument("--out", type=Path, metavar="FILE.csv",
                        help="results CSV: simulate's columns (t, leg.length[i], "
                        "leg.velocity[i], leg.force[i], jacobian.condition, limits.ok, "
                        "limits.violations), then aircraft.*, command.*, cue.*, "
                        "cueing.limited")
    parser.add_argument("--plot", type=Path, metavar="FILE.png",
                        help="plot flight model vs cues and the legs (needs matplotlib)")
    parser.add_argument("--score", action="store_true",
                        help="score the cues with the perception model (otoliths, canals, "
                        "thresholds): RMS error, correlation, delay and false-cue time per "
                        "axis and a total (lower is better; see docs/omct.md)")
    parser.add_argument("--json", action="store_true",
                        help="with --score: print only one JSON object {score, "
                        "limited_fraction (the safety layer's share of the samples), "
                        "fallback_fraction (the MPC's fallbacks'; 0 for the classical "
                        "washout)}")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from hexamodel.model.washout_parameters import WashoutParameters

    check_arguments(args)
    platform = load_config(args)
    parameters = (WashoutParameters() if args.config is None
                  else WashoutParameters.from_file(args.config))
    outputs = common.Outputs()
    out = outputs.file(args.out, "--out", suffixes=(".csv",))
    plot = outputs.plot(args.plot, "--plot")
    if args.jsbsim is not None:  # everything checked: the work begins
        note = common.variant_note(f"--variant {args.variant} (--duration {args.duration:g})",
                                   args.jsbsim, args.variant, args.duration)
        if note is not None:
            print(f"hexamodel cue: {note}", file=sys.stderr)
    with outputs:
        code = cue(args, platform, parameters, out, plot)
    for kind, path in (("results", args.out), ("plot", args.plot)):
        if path is not None and code == 0:
            print(f"{kind}: {path}")
    return code


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse what cannot run, and name the extra a missing package is in, before any
    work."""
    if args.json and not args.score:
        raise ValueError("--json needs --score")
    if args.json and (args.out or args.plot):
        raise ValueError("--json prints the score alone: give --out and --plot without it")
    if args.motion is not None:
        common.check_input_file("--motion", args.motion)
        for option in ("variant", "duration", "step"):  # a file's motion is as it is
            if getattr(args, option) is not None:
                raise ValueError(f"--{option}: only with --jsbsim")
    else:
        script, colon, variant = args.jsbsim.partition(":")
        if colon:  # NAME:VARIANT, as tune --jsbsim and gui --aircraft jsbsim: take it
            if args.variant is not None:
                raise ValueError(f"--jsbsim {args.jsbsim} and --variant {args.variant}: give "
                                 "the variant once")
            try:
                args.jsbsim, args.variant = script, int(variant)
            except ValueError:
                raise ValueError(f"--jsbsim {args.jsbsim!r}: the variant must be an "
                                 "integer") from None
        for option, default in (("duration", DURATION), ("step", STEP)):
            if getattr(args, option) is None:
                setattr(args, option, default)
            value = getattr(args, option)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"--{option} must be finite and positive, got {value:g}")
        common.require("cosim", "jsbsim", purpose="--jsbsim")
        common.check_jsbsim("--jsbsim", args.jsbsim, args.variant, "--variant")
    common.check_mpc_mode(args, ("budget", "mpc"))
    common.check_budget(args)
    if args.algorithm == "mpc":
        from hexamodel.cueing.mpc_parameters import MpcParameters

        args.mpc_parameters = common.read_mpc_file(args, MpcParameters(compiled=True))
    if args.plot is not None:
        common.require("fmu", "matplotlib", purpose="--plot")


def cue(args: argparse.Namespace, platform, parameters, out: Path | None,
        plot: Path | None) -> int:
    """The command's work, its outputs written to ``out`` and ``plot`` (staged)."""
    from hexamodel.analysis.simulation import simulate
    from hexamodel.cueing.pipeline import MotionCueing
    from hexamodel.io.aircraft_files import read_aircraft_motion
    from hexamodel.io.results import write_results
    from hexamodel.trajectories.trajectory import Trajectory

    if args.motion is not None:
        motion, name = read_aircraft_motion(args.motion), args.motion.stem
    else:
        from hexamodel.io.jsbsim import VARIANT_PROPERTY, fly

        properties = {} if args.variant is None else {VARIANT_PROPERTY: args.variant}
        with ProgressBar(f"fly {args.jsbsim} {args.duration:g} s") as bar:
            motion = fly(args.jsbsim, args.duration, args.step, properties,
                         progress=bar).motion
        name = args.jsbsim + ("" if args.variant is None else f" variant {args.variant}")
    if args.algorithm == "mpc":
        import dataclasses

        from hexamodel.cueing.mpc import MpcCueing

        chosen = {name: getattr(args, name) for name in ("budget", "prediction", "tracking")
                  if getattr(args, name) is not None}
        mpc = dataclasses.replace(args.mpc_parameters, **chosen)
        cueing = MpcCueing(platform, parameters, dt=motion.step, mpc=mpc)
    else:
        cueing = MotionCueing(platform, parameters, dt=motion.step)
    if args.algorithm == "mpc":
        with ProgressBar("mpc cueing", eta=True) as bar:
            result = cueing.run(motion.specific_force, motion.angular_rate,
                                progress=lambda done, total: bar(done / max(total, 1)))
    else:
        result = cueing.run(motion.specific_force, motion.angular_rate)
    perceived = None
    if args.score:
        from hexamodel.cueing.perception import perceive, score_cues

        perceived = (perceive(motion.specific_force, motion.angular_rate, motion.step,
                              platform.gravity),
                     perceive(result.cue_specific_force, result.cue_angular_rate, motion.step,
                              platform.gravity))
        score = score_cues(*perceived, motion.step)
        if args.json:
            import json

            fallback = getattr(result, "fallback", None)  # the MPC's; the washout has none
            print(json.dumps({"score": score.to_dict(),
                              "limited_fraction": float(result.limited.mean()),
                              "fallback_fraction": 0.0 if fallback is None
                              else float(fallback.mean())}))
            return 0
    trajectory = Trajectory.from_relative(motion.time, result.pose, result.velocity,
                                          result.acceleration, platform.neutral_pose, name)
    with ProgressBar(f"legs {motion.time.size} samples") as bar:
        legs = simulate(platform, trajectory, progress=bar)
    algorithm = ("classical washout" if args.algorithm == "classical"
                 else "mpc cueing (fallback: the classical washout)")
    washout = (f"washout parameters from {args.config}" if args.config
               else "default washout parameters")
    print(f"{name}: {motion.time.size} samples over {motion.time[-1] - motion.time[0]:g} s, "
          f"{algorithm}, {washout}")
    print(legs.summary().to_text())
    print(f"safety layer acting: {100 * result.limited.mean():.1f} % of the samples")
    if args.algorithm == "mpc":
        solve = result.solve_time[result.solve_time > 0] * 1e3
        if solve.size:
            print(f"mpc solves: median {np.median(solve):.2f} ms, 99th percentile "
                  f"{np.percentile(solve, 99):.2f} ms, max {solve.max():.2f} ms")
        print(f"mpc fallback (previous plan, then blended into the classical washout): "
              f"{int(result.fallback.sum())} of "
              f"{result.fallback.size} samples")
    if args.score:
        print(f"perceived cueing score (total, lower is better): {score.total:.3f}")
        print("axis   rms          correlation  delay [s]  false cue [s]")
        for axis_name, axis in score.axes.items():
            unit = "m/s2 " if axis_name.startswith("f") else "rad/s"
            # not defined (NaN): no signal, or for the delay nothing felt
            correlation, delay = ("n/a" if math.isnan(value) else f"{value:.{digits}f}"
                                  for value, digits in ((axis.correlation, 3),
                                                        (axis.delay_s, 2)))
            print(f"{axis_name:<5}  {axis.rms:9.4f} {unit}  {correlation:>10}  "
                  f"{delay:>9}  {axis.false_cue_s:13.2f}")
    if out is not None:
        write_results(legs, out, cueing=result, motion=motion)
    if plot is not None:
        from hexamodel.plotting.cueing import plot_cueing

        plot_cueing(plot, motion.time, motion.specific_force, motion.angular_rate,
                    result.cue_specific_force, result.cue_angular_rate, legs.forces,
                    legs.lengths, result.limited, platform, title=name, perceived=perceived)
    return 0

