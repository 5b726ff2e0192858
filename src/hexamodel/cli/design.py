"""``hexamodel design``: Pareto-optimal geometry, stroke and drive over a manoeuvre set."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.cli.progress import ProgressBar

DEFAULT_OBJECTIVES = "peak_force,workspace_volume"
#: The parameters a refused ``--resume`` can name (CheckpointMismatch.differences) as options.
RESUME_OPTIONS = {"objectives": "--objectives", "population": "--population",
                  "seed": "--seed"}
#: The options that make the problem a checkpoint holds as one hash (a refused --resume).
RESUME_PROBLEM = "--config, --variables, --manoeuvres or --sample-rate"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "design", help="optimise the geometry, stroke and drive (NSGA-II on Dask)",
        description="Search the platform's design variables (bounds from --variables, or the "
        "default set about the --config platform) for the Pareto front of the chosen "
        "objectives over a manoeuvre set, every design holding the stroke, speed, force, "
        "singularity and leg-clearance limits (and the drive's ratings with a [drive]) over "
        "every sample. NSGA-II (pymoo); the designs are evaluated on a local Dask cluster "
        "(--workers) or a running scheduler (--scheduler). Writes DIR/pareto.csv, "
        "DIR/design-NNN.toml, DIR/pareto.png, DIR/comparison.json and .txt, and "
        "DIR/checkpoint.json and .npz after each generation (--resume continues it). Needs the "
        "'design' extra.",
    )
    add_config_argument(parser)
    parser.add_argument("--variables", type=Path, metavar="FILE",
                        help='design variables (TOML: ["base.radius"] min = ..., max = ...); '
                        "default: radii and pair offsets, neutral height and stroke ends "
                        "about the starting platform (and drive.lead with a drive)")
    parser.add_argument("--objectives", default=DEFAULT_OBJECTIVES, metavar="A,B",
                        help="objectives, comma-separated: peak_force, rms_torque (with a "
                        "drive), workspace_volume, envelope, condition (default: "
                        f"{DEFAULT_OBJECTIVES})")
    parser.add_argument("--manoeuvres", metavar="NAME|FILE.csv,...",
                        help="the manoeuvre set: built-in manoeuvres and trajectory CSV "
                        "files, comma-separated (default: every built-in manoeuvre)")
    parser.add_argument("--sample-rate", type=float, default=100.0, metavar="HZ",
                        help="sample rate of the built-in manoeuvres (default: 100, as "
                        "'hexamodel simulate')")
    parser.add_argument("--generations", type=int, default=20, metavar="N",
                        help="generations in all, the first the initial designs (default: 20)")
    parser.add_argument("--population", type=int, default=24, metavar="N",
                        help="designs per generation (default: 24)")
    common.add_cluster_arguments(parser)
    parser.add_argument("--seed", type=int, default=1, metavar="S",
                        help="seed of the initial designs and the algorithm (default: 1)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="directory for the results and the checkpoint (a new folder; "
                        "DIR.partial while the run is on)")
    common.add_output_arguments(parser, resume="continue the run checkpointed in DIR, or "
                                "in DIR.partial when it was interrupted (same options)")
    parser.add_argument("--no-plot", action="store_true", help="do not draw DIR/pareto.png")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    common.require("design")
    from hexamodel.analysis import cluster, design
    from hexamodel.trajectories.manoeuvres import list_manoeuvres

    if not (math.isfinite(args.sample_rate) and args.sample_rate > 0):
        raise ValueError(f"--sample-rate must be finite and positive, got {args.sample_rate}")
    common.check_input_file("--variables", args.variables)
    common.check_at_least("--generations", args.generations, 1)
    common.check_at_least("--population", args.population, design.MIN_POPULATION)
    common.check_at_least("--seed", args.seed, 0)
    common.check_workers(args)
    if not args.no_plot:
        common.require("fmu", "matplotlib", purpose="pareto.png (or give --no-plot)")
    outputs = common.Outputs("design")
    stage = outputs.folder(args.out, "--out", overwrite=args.overwrite, resume=args.resume,
                           checkpoint=design.CHECKPOINT)
    platform = load_config(args)
    variables = (design.default_variables(platform) if args.variables is None
                 else design.read_variables(args.variables))
    objectives = tuple(name.strip() for name in args.objectives.split(",") if name.strip())
    specs = (list_manoeuvres() if args.manoeuvres is None
             else [spec.strip() for spec in args.manoeuvres.split(",") if spec.strip()])
    with common.naming("--manoeuvres", *common.UNKNOWN_TRAJECTORY):
        motions = design.load_motions(specs, args.sample_rate)
    with common.naming("--objectives", "unknown objective", "needs a [drive] table"):
        problem = design.DesignProblem(platform, variables, objectives, motions)
    done = 0
    if args.resume:  # a checkpoint of another run is refused before the header
        saved = stage if (stage / design.CHECKPOINT).is_file() else args.out  # or finished
        with common.resume_in_options_words(args.out, RESUME_OPTIONS, RESUME_PROBLEM):
            done = design.check_resume(problem, args.population, args.seed, saved)
    finished = args.resume and done >= args.generations
    if finished:  # evaluates none, starts no cluster
        plan = ": " + common.nothing_left(args.out, done, "generation", "--generations",
                                          args.generations)
    else:
        plan = (f" x {common.plural(args.generations, 'generation')}"
                f"{f' ({done} done)' if args.resume else ''} on "
                f"{common.cluster_description(args)}")
    print(f"design: {common.plural(len(variables), 'variable')} ({', '.join(problem.names)}), "
          f"objectives {', '.join(objectives)}, {common.plural(len(specs), 'manoeuvre')}, "
          f"{common.plural(args.population, 'design')}{plan}")
    # The cluster starts with the first evaluation: a checkpoint that does not fit is refused
    # before it, and a finished run resumed with nothing left to do starts none.
    evaluator = common.LazyEvaluator(args, lambda client: cluster.DaskEvaluator(client, problem))
    # the bar names the run's generations: those it will hold (a resume with fewer asked
    # than done holds what was done)
    label = f"design {args.population} x {max(done, args.generations)}"
    with outputs, evaluator, ProgressBar(label) as bar, \
            common.resume_in_options_words(args.out, RESUME_OPTIONS, RESUME_PROBLEM):
        result = design.optimise(problem, evaluator, generations=args.generations,
                                 population=args.population, seed=args.seed,
                                 checkpoint=stage, resume=args.resume,
                                 progress=lambda fraction: bar(
                                     fraction, "nothing left to do" if finished else ""))
        paths = result.save(stage, plot=not args.no_plot)
    print(result.to_text())
    for kind, path in paths.items():
        print(f"{kind}: {args.out / path.relative_to(stage)}")
    return 0
