"""``hexamodel tune``: tune the washout over a set of flights (optuna's TPE on Dask)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.cli.progress import ProgressBar


def _pairs(items: list[str] | None, option: str) -> dict[str, float]:
    pairs: dict[str, float] = {}
    for item in items or ():
        name, equals, value = item.rpartition("=")
        if not equals or not name:
            raise ValueError(f"{option} {item!r}: give NAME=WEIGHT")
        try:
            pairs[name] = float(value)
        except ValueError:
            raise ValueError(f"{option} {item!r}: the weight must be a number") from None
        if not (math.isfinite(pairs[name]) and pairs[name] >= 0):
            raise ValueError(f"{option} {item!r}: the weight must be a finite number >= 0")
    return pairs


#: The JSBSim flights' window, as the options' defaults (--run-in's: tuning.RUN_IN, later).
WINDOW = {"start": 0.0, "duration": 60.0, "step": 0.01, "run_in": None}
#: The search options a refused ``--resume`` can name (CheckpointMismatch.differences).
RESUME_OPTIONS = {"seed": "--seed", "batch": "--batch"}
#: The options that make the problem a study holds as one hash (a refused --resume).
RESUME_PROBLEM = ("--config, --variables, --algorithm, --budget, the training flights and "
                  "their window, --weight, --axis-weight or --max-limited")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "tune", help="tune the washout or the MPC over a set of flights (perception score; "
        "optuna on Dask)",
        description="Tune the classical washout's parameters (the [washout] table of --config "
        "is the start; free parameters and bounds from --variables, or the default set), or "
        "with --algorithm mpc the MPC's weights, prediction times and scales, so "
        "that the perceived cues over a set of flights (JSBSim scripts and aircraft-motion "
        "CSV files) score best, with no more safety-layer activity than the start and every "
        "leg inside its stroke, speed and force limits. optuna's TPE, seeded; each parameter "
        "set is evaluated on a local Dask cluster (--workers) or a running scheduler "
        "(--scheduler). Writes DIR/tuned.toml, DIR/comparison.json, .txt and .csv, "
        "DIR/convergence.png, DIR/flights/*.csv (the JSBSim flights, flown once) and DIR/study.db "
        "(every trial; --resume continues it). Needs the 'tune' extra.",
    )
    add_config_argument(parser)
    parser.add_argument("--variables", type=Path, metavar="FILE",
                        help='free parameters (TOML: ["washout.gain_x"] min = ..., max = ...);'
                        " default: the six gains, the six high-pass breaks and the tilt rate "
                        "limit (docs/tuning.md)")
    parser.add_argument("--algorithm", choices=("classical", "mpc"), default="classical",
                        help="the cueing tuned: classical (the washout's parameters) or mpc "
                        "(the MPC's weights, prediction times and reference scales, "
                        "mpc.<field> in --variables; needs casadi: pip install "
                        "'hexamodel[mpc]'; writes DIR/mpc.toml) (default: classical)")
    parser.add_argument("--budget", type=float, metavar="S",
                        help="mpc: wall time [s] a solve may take before its sample falls back "
                        "(default: none, every solve used: deterministic)")
    parser.add_argument("--run-in", type=float, metavar="S",
                        help="JSBSim flights: seconds before --start cued but not scored, so "
                        "each window starts from the state the cueing has at that time in "
                        "the flight (default: 30; from 0 s at the earliest)")
    parser.add_argument("--jsbsim", action="extend", nargs="+", default=[],
                        metavar="NAME[:VARIANT]",
                        help="training flights: JSBSim scripts, e.g. ah1s_flight_test:2 "
                        "(simulation/test-variant 2)")
    parser.add_argument("--motion", action="extend", nargs="+", default=[], type=Path,
                        metavar="FILE.csv",
                        help="training flights: aircraft-motion CSV files (t, f_x, f_y, f_z, "
                        "p, q, r)")
    parser.add_argument("--held-out", action="extend", nargs="+", default=[],
                        metavar="NAME[:VARIANT]",
                        help="JSBSim flights not tuned on, on which default and tuned are "
                        "compared afterwards")
    parser.add_argument("--held-out-motion", action="extend", nargs="+", default=[],
                        type=Path, metavar="FILE.csv",
                        help="aircraft-motion CSV files not tuned on, compared afterwards")
    parser.add_argument("--start", type=float, metavar="S",
                        help="JSBSim flights: score them from this time [s] on, cued from "
                        f"--run-in seconds before (default: {WINDOW['start']:g})")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="JSBSim flights: seconds scored from --start (default: "
                        f"{WINDOW['duration']:g})")
    parser.add_argument("--step", type=float, metavar="H",
                        help=f"JSBSim flights: sampling step [s] (default: {WINDOW['step']:g})")
    # one or more after the option, and the option repeatable (docs/cli.md: FLIGHT=W ...)
    parser.add_argument("--weight", action="extend", nargs="+", metavar="FLIGHT=W",
                        help="weight of a flight in the objective (default 1 each); the "
                        "flight as named: NAME[:VARIANT] or the CSV file's stem")
    parser.add_argument("--axis-weight", action="extend", nargs="+", metavar="AXIS=W",
                        help="weight of an axis, f_x, f_y, f_z, p, q or r (default 1 each), "
                        "e.g. --axis-weight p=3 q=2")
    parser.add_argument("--max-limited", type=float, metavar="FRACTION",
                        help="fraction of each flight's samples with limit activity allowed "
                        "(the safety layer acts or the MPC falls back; default: the start's "
                        "on that flight)")
    parser.add_argument("--trials", type=int, default=40, metavar="N",
                        help="parameter sets evaluated in all, the start first: at least 2 "
                        "(default: 40)")
    parser.add_argument("--batch", type=int, default=4, metavar="N",
                        help="sets asked, then evaluated in parallel, per round; the run "
                        "depends on it, not on --workers (default: 4)")
    common.add_cluster_arguments(parser)
    parser.add_argument("--seed", type=int, default=1, metavar="S",
                        help="seed of the sampler (default: 1)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="directory for the results, the flights and the study (a new "
                        "folder; DIR.partial while the run is on)")
    common.add_output_arguments(parser, resume="continue the study in DIR/study.db, or in "
                                "DIR.partial/study.db when it was interrupted (same options)")
    parser.add_argument("--no-plot", action="store_true",
                        help="do not draw DIR/convergence.png")
    parser.set_defaults(run=run)


def check_flights(args: argparse.Namespace) -> None:
    """Refuse a flight that cannot be had (a script JSBSim does not ship, a variant the AH-1S
    has not, a missing file) or a window that holds none, before anything is flown."""
    if not (args.jsbsim or args.motion):
        raise ValueError("give at least one training flight: --jsbsim NAME[:VARIANT] or "
                         "--motion FILE.csv")
    for option, default in WINDOW.items():
        if getattr(args, option) is None:
            setattr(args, option, default)
        elif not (args.jsbsim or args.held_out):  # a file's flight is scored whole
            raise ValueError(f"--{option.replace('_', '-')}: only with JSBSim flights "
                             "(--jsbsim, --held-out); a --motion file is scored whole")
    if not (math.isfinite(args.start) and args.start >= 0):
        raise ValueError(f"--start must be finite and at least 0, got {args.start:g}")
    for option in ("duration", "step"):
        value = getattr(args, option)
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"--{option} must be finite and positive, got {value:g}")
    specs = {"--jsbsim": args.jsbsim, "--held-out": args.held_out}
    if args.jsbsim or args.held_out:
        common.require("cosim", "jsbsim", purpose="a JSBSim flight")
    from hexamodel.analysis.tuning import parse_jsbsim

    for option, given in specs.items():
        for spec in given:
            try:
                script, variant = parse_jsbsim(spec)
            except ValueError as error:
                raise ValueError(str(error).replace("--jsbsim", option, 1)) from None
            common.check_jsbsim(option, script, variant)
    for option, paths in (("--motion", args.motion), ("--held-out-motion",
                                                      args.held_out_motion)):
        for path in paths:
            common.check_input_file(option, path)


def check_problem(args: argparse.Namespace, platform, start, variables,
                  weights: dict[str, float], axis_weights: dict[str, float],
                  mpc=None):
    """The tuning problem's own checks (free parameters, weights, axes, --max-limited) on
    stand-in flights of the names given, so a mistake is refused before anything is
    flown; returns that problem (its study can be checked with it: ``samples=False``)."""
    import numpy as np

    from hexamodel.analysis import tuning
    from hexamodel.cueing.aircraft import AircraftMotion
    from hexamodel.cueing.perception import AXES

    names = [*map(str, args.jsbsim), *(Path(path).stem for path in args.motion)]
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise ValueError(f"--weight: no flight {', '.join(unknown)} (flights: "
                         f"{', '.join(names)})")
    held = [*map(str, args.held_out), *(Path(path).stem for path in args.held_out_motion)]
    for options, given in (("--jsbsim, --motion", names), ("--held-out, --held-out-motion",
                                                            held)):
        repeated = sorted({name for name in given if given.count(name) > 1})
        if repeated:  # (the problem's own check named neither the options nor the flight once)
            raise ValueError(f"{options}: {', '.join(repeated)} given more than once (a flight "
                             "is named NAME[:VARIANT], or by its CSV file's stem)")
    both = sorted(set(held) & set(names))
    if both:
        raise ValueError(f"{', '.join(both)}: both a training and a held-out flight (the "
                         "held-out ones are compared afterwards, not tuned on)")
    unknown = sorted(set(axis_weights) - set(AXES))
    if unknown:
        raise ValueError(f"--axis-weight: no axis {', '.join(unknown)} (axes: "
                         f"{', '.join(AXES)})")
    if args.max_limited is not None and not 0 <= args.max_limited <= 1:
        raise ValueError(f"--max-limited must be a fraction in [0, 1], got {args.max_limited:g}")
    still = AircraftMotion(np.array([0.0, args.step]), np.zeros((2, 3)), np.zeros((2, 3)))
    stand_ins = tuple(tuning.Flight(name, still, weights.get(name, 1.0)) for name in names)
    return tuning.TuningProblem(platform, start, variables, stand_ins,
                                axis_weights=axis_weights, max_limited=args.max_limited,
                                algorithm=args.algorithm, mpc=mpc)


def run(args: argparse.Namespace) -> int:
    common.require("tune")
    from hexamodel.analysis import cluster, tuning
    from hexamodel.model.washout_parameters import WashoutParameters

    check_flights(args)
    common.check_input_file("--variables", args.variables)
    common.check_at_least("--trials", args.trials, 2)  # the start and one more
    common.check_at_least("--batch", args.batch, 1)
    common.check_workers(args)
    _check_algorithm(args, tuning)
    if not args.no_plot:
        common.require("fmu", "matplotlib", purpose="convergence.png (or give --no-plot)")
    options = tuning.SearchOptions(trials=args.trials, seed=args.seed, batch=args.batch)
    outputs = common.Outputs("tune")
    stage = outputs.folder(args.out, "--out", overwrite=args.overwrite, resume=args.resume,
                           checkpoint=tuning.STUDY_FILE, resumed="study")
    platform = load_config(args)
    start = (WashoutParameters() if args.config is None
             else WashoutParameters.from_file(args.config))
    mpc = _start_mpc(args)
    variables = (tuning.default_variables(start, args.algorithm, mpc) if args.variables is None
                 else tuning.read_variables(args.variables))
    weights = _pairs(args.weight, "--weight")
    axis_weights = _pairs(args.axis_weight, "--axis-weight")
    named = check_problem(args, platform, start, variables, weights, axis_weights, mpc)
    with outputs:
        cache = stage / "flights"
        window = {"start": args.start, "duration": args.duration, "step": args.step,
                  "run_in": tuning.RUN_IN if args.run_in is None else args.run_in}
        # where the JSBSim flights come from, kept in the study (the files' flights are
        # known by their names, and then by their samples)
        origin = {"jsbsim window": dict(window)} if args.jsbsim else None
        if args.resume:  # a study of another problem or options: refused before any flight
            with common.resume_in_options_words(args.out, RESUME_OPTIONS, RESUME_PROBLEM):
                tuning.check_resume(named, options, stage, samples=False, origin=origin)
        window["cache"] = cache
        flights = tuning.load_flights(args.jsbsim, args.motion, weights=weights, **window)
        held = (tuning.load_flights(args.held_out, args.held_out_motion, **window)
                if args.held_out or args.held_out_motion else ())
        problem = tuning.TuningProblem(platform, start, variables, flights,
                                       axis_weights=axis_weights, max_limited=args.max_limited,
                                       algorithm=args.algorithm, mpc=mpc)
        done = 0
        if args.resume:  # a study of another run is refused before the start's evaluation
            with common.resume_in_options_words(args.out, RESUME_OPTIONS, RESUME_PROBLEM):
                done = tuning.trials_done(tuning.check_resume(problem, options, stage,
                                                              origin=origin))
        # everything checked (a study of another run is one line, nothing before it): the
        # work begins
        _note_variants(args)
        if args.resume and done >= options.trials:  # no trial run, no cluster started
            plan = f"seed {options.seed}: " + common.nothing_left(
                args.out, done, "trial", "--trials", options.trials)
        else:
            plan = (f"{common.plural(options.trials, 'trial')}"
                    f"{f' ({done} done)' if args.resume else ''} in batches of "
                    f"{options.batch} on {common.cluster_description(args)}, seed "
                    f"{options.seed}")
        print(f"tune: {common.plural(len(variables), 'parameter')} "
              f"({', '.join(problem.names)}), {common.plural(len(flights), 'flight')} "
              f"({', '.join(f.name for f in flights)}), {plan}")
        print(f"tune: evaluating the start ({args.algorithm}) on "
              f"{common.plural(len(flights), 'flight')}")
        problem.prepare()
        # The cluster starts with the first evaluation: a study that does not fit is refused
        # before it, and a finished run resumed with nothing left to do starts none.
        evaluator = common.LazyEvaluator(args, lambda client: cluster.DaskEvaluator(client,
                                                                                   problem))
        with evaluator, ProgressBar(f"tune {common.plural(options.trials, 'trial')}",
                                    eta=True) as bar:
            def progress(done: int, total: int, best: float) -> None:
                known = f"best {best:.4f}" if math.isfinite(best) else "none feasible yet"
                bar(done / total if total else 1.0,
                    f"{done}/{total} sets, {known}" if total else f"nothing left to do, {known}")

            with common.resume_in_options_words(args.out, RESUME_OPTIONS, RESUME_PROBLEM):
                result = tuning.optimise(problem, evaluator, options, storage=stage,
                                         resume=args.resume, progress=progress,
                                         origin=origin)
        validation = tuning.held_out(result, held) if held else None
        paths = result.save(stage, validation, plot=not args.no_plot)
        if cache.is_dir():  # JSBSim flights flown (aircraft-motion files are only read)
            paths["flights"] = cache
        paths["study"] = stage / tuning.STUDY_FILE
    print(result.to_text(validation))
    for kind, path in paths.items():
        print(f"{kind}: {args.out / path.relative_to(stage)}")
    return 0


def _note_variants(args: argparse.Namespace) -> None:
    """On stderr, a note for each AH-1S variant flown only where the variants fly alike."""
    from hexamodel.analysis.tuning import parse_jsbsim

    for option, given in (("--jsbsim", args.jsbsim), ("--held-out", args.held_out)):
        for spec in given:
            script, variant = parse_jsbsim(spec)
            note = common.variant_note(f"{option} {spec} (--start {args.start:g} --duration "
                                       f"{args.duration:g})", script, variant,
                                       args.start + args.duration)
            if note is not None:
                print(f"hexamodel tune: {note}", file=sys.stderr)


def _check_algorithm(args: argparse.Namespace, tuning) -> None:
    """--algorithm, --budget and --run-in, before any work; a missing CasADi is one line."""
    if args.budget is not None and args.algorithm != "mpc":
        raise ValueError("--budget: only with --algorithm mpc")
    common.check_budget(args)
    if args.run_in is not None and not (math.isfinite(args.run_in) and args.run_in >= 0):
        raise ValueError(f"--run-in must be a finite number of seconds >= 0, got {args.run_in}")
    try:
        tuning.require(args.algorithm)
    except ModuleNotFoundError as error:
        raise ValueError(str(error)) from None


def _start_mpc(args: argparse.Namespace):
    """The MPC's starting parameters (no budget unless --budget), or None."""
    if args.algorithm != "mpc":
        return None
    from hexamodel.cueing.mpc import MpcParameters

    return MpcParameters(budget=args.budget)
