"""``hexamodel gui``: the desktop GUI (the ``hexamodel_gui`` package, extra ``gui``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config

#: The flight time of --aircraft jsbsim:SCRIPT without --duration [s].
DURATION = 60.0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "gui", help="the desktop GUI: edit the platform, play trajectories in 3D, plot limits",
        description="Open the desktop GUI (it needs a display: without one, run it under "
        "Xvfb). With --screenshot it loads, plays the trajectory once, saves the window as PNG "
        "and exits, also without a display. With --aircraft it cues an aircraft's motion "
        "through the washout (the [washout] table of --config) instead of a trajectory.",
    )
    add_config_argument(parser)
    parser.add_argument(
        "--trajectory", metavar="NAME|FILE.csv",
        help="a built-in trajectory's name or a trajectory CSV (default: the default one)",
    )
    parser.add_argument(
        "--aircraft", metavar="FILE.csv|jsbsim:SCRIPT[:VARIANT]",
        help="aircraft motion to cue: a flight CSV (t, f_x, f_y, f_z, p, q, r) or a JSBSim "
        "script, jsbsim:SCRIPT[:VARIANT] (e.g. jsbsim:ah1s_flight_test:3)",
    )
    parser.add_argument(
        "--duration", type=float, metavar="S",
        help=f"with --aircraft jsbsim:SCRIPT: the flight time [s] (default: {DURATION:g})",
    )
    parser.add_argument(
        "--algorithm", choices=("classical", "mpc"), default="classical",
        help="the cueing the Motion cues tab plays: the classical washout (default) or "
        "model-predictive cueing (needs casadi: pip install 'hexamodel[mpc]'; computed in "
        "the background, the classical washout plays meanwhile)",
    )
    common.add_mpc_mode_arguments(parser)
    common.add_mpc_file_argument(parser)
    parser.add_argument(
        "--screenshot", type=Path, metavar="FILE.png",
        help="save the window to FILE.png after playing the trajectory once, then exit "
        "(works without a display; for the window itself, run under X, e.g. Xvfb)",
    )
    parser.add_argument(
        "--tab", metavar="NAME",
        help="bring this tab to the front (e.g. 'Motion cues', OMCT, Design, 'Workspace "
        "slice'; a unique start of its title is enough); with --screenshot, the picture "
        "shows it",
    )
    parser.add_argument(
        "--design", type=Path, metavar="DIR",
        help="show the Pareto front of a 'hexamodel design --out' folder in the Design tab "
        "(brought to the front unless --tab says otherwise)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    check_arguments(args)
    try:
        from hexamodel_gui.app import run as run_gui
    except ImportError as error:  # the packages are there (checked): a system library is not
        raise ValueError(f"the GUI cannot start: {error}; the system libraries it needs are "
                         f"listed in docs/gui.md (Install and start)") from None
    outputs = common.Outputs()
    screenshot = outputs.file(args.screenshot, "--screenshot", suffixes=(".png",))
    options = window_options(args)
    note = variant_note(args)  # everything checked: the window comes
    if note is not None:
        print(f"hexamodel gui: {note}", file=sys.stderr)
    with outputs:
        code = run_gui(screenshot=screenshot, **options)
        if code != 0:
            outputs.discard()
    return code


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse what cannot run, and name the extra a missing package is in, before any window
    opens."""
    if args.trajectory is not None and args.aircraft is not None:
        raise ValueError("--trajectory and --aircraft: give one of them")
    if args.trajectory is not None:
        from hexamodel.io.trajectory_files import check_trajectory_spec

        with common.naming("--trajectory", *common.UNKNOWN_TRAJECTORY):
            check_trajectory_spec(args.trajectory)
    if args.duration is not None:
        if not (args.aircraft or "").startswith("jsbsim:"):  # a file's flight is as it is
            raise ValueError("--duration: only with --aircraft jsbsim:SCRIPT")
        if not args.duration > 0:
            raise ValueError(f"--duration must be positive, got {args.duration:g}")
    common.require("gui")
    common.check_mpc_mode(args, ("mpc",))
    args.mpc_parameters = None
    if args.algorithm == "mpc" and args.mpc is not None:
        from hexamodel.cueing.mpc_parameters import MpcParameters

        args.mpc_parameters = common.read_mpc_file(args, MpcParameters())
    if args.aircraft is not None and args.aircraft.startswith("jsbsim:"):
        from hexamodel.analysis.tuning import parse_jsbsim

        common.require("cosim", "jsbsim", purpose="--aircraft jsbsim:SCRIPT")
        try:
            script, variant = parse_jsbsim(args.aircraft.removeprefix("jsbsim:"))
        except ValueError as error:
            raise ValueError(str(error).replace("--jsbsim", "--aircraft", 1)) from None
        common.check_jsbsim("--aircraft", script, variant, prefix="jsbsim:")
    elif args.aircraft is not None:
        common.check_input_file("--aircraft", Path(args.aircraft))
    if args.design is not None and not args.design.is_dir():
        raise ValueError(f"--design: no such directory: {args.design}")


def variant_note(args: argparse.Namespace) -> str | None:
    """The note for an AH-1S variant of ``--aircraft jsbsim:SCRIPT:VARIANT`` flown only where
    the variants fly alike (:func:`hexamodel.cli.common.variant_note`), else None."""
    if args.aircraft is None or not args.aircraft.startswith("jsbsim:"):
        return None
    from hexamodel.analysis.tuning import parse_jsbsim

    script, variant = parse_jsbsim(args.aircraft.removeprefix("jsbsim:"))
    duration = DURATION if args.duration is None else args.duration
    return common.variant_note(f"--aircraft {args.aircraft} (--duration {duration:g})",
                               script, variant, duration)


def window_options(args: argparse.Namespace) -> dict:
    """The keyword arguments of ``hexamodel_gui.app.build_window`` (and of its ``run``,
    besides ``screenshot``) that the command's arguments give."""
    from hexamodel.model.washout_parameters import WashoutParameters

    return {
        "platform": load_config(args),
        "trajectory": args.trajectory,
        "aircraft": args.aircraft,
        "washout": None if args.config is None else WashoutParameters.from_file(args.config),
        "duration": DURATION if args.duration is None else args.duration,
        "tab": args.tab,
        "design": args.design,
        "algorithm": args.algorithm,
        "prediction": args.prediction,
        "tracking": args.tracking,
        "mpc": getattr(args, "mpc_parameters", None),
    }
