"""``hexamodel demo``: fly the default helicopter manoeuvre through the FMU with FMPy.

Builds the standalone C FMU ``HexaPlatformC.fmu`` (FMI 2.0) in the output folder if it is
missing or older than the package (where it cannot be built, no C compiler, the pythonfmu
``HexaPlatform.fmu``; an FMU given with ``--fmu`` is used as it is), says which it runs,
co-simulates the manoeuvre at 1 ms (poses
in, the FMU estimating rates and accelerations), prints the peak leg lengths, speeds and
forces against the actuator limits (the library's simulation summary of the FMU's outputs),
and writes the results (CSV) and a plot (PNG) into the output folder.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.model.platform import PARAMETERS, Platform
from hexamodel.trajectories.manoeuvres import DEFAULT_MANOEUVRE, manoeuvre
from hexamodel.trajectories.trajectory import Trajectory

SAMPLE_RATE = 1000.0
RESULTS_CSV = "demo_results.csv"
PLOT_PNG = "demo_plot.png"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "demo", help="co-simulate the default manoeuvre through the FMU (FMPy) and report",
        description="Build the FMU in the output folder if it is missing or older than the "
        "installed package (the standalone C FMU HexaPlatformC.fmu, or without a C compiler "
        "the pythonfmu HexaPlatform.fmu), co-simulate "
        "the default helicopter manoeuvre through it with FMPy at 1 ms, print the peak leg "
        "lengths, speeds and forces against the limits, and write the results (CSV) and a "
        "plot (PNG).",
    )
    add_config_argument(parser)
    parser.add_argument("--output", type=Path, default=Path("hexamodel-demo"), metavar="DIR",
                        help="folder for the FMU, the results CSV and the plot "
                             "(default: %(default)s)")
    parser.add_argument("--fmu", type=Path, metavar="FILE.fmu",
                        help="the FMU to run, used as it is (default: DIR/HexaPlatformC.fmu, "
                             "or DIR/HexaPlatform.fmu without a C compiler, built if missing "
                             "or older than the package)")
    parser.add_argument("--no-plot", action="store_true", help="skip the PNG")
    parser.set_defaults(run=run)


def demo_trajectory(platform: Platform) -> Trajectory:
    """The demo's motion: the default helicopter manoeuvre at 1 kHz about ``platform``'s
    neutral pose."""
    return manoeuvre(DEFAULT_MANOEUVRE, platform, sample_rate=SAMPLE_RATE)


def _start_values(args: argparse.Namespace, platform: Platform) -> dict[str, float]:
    """The FMU's parameters for ``--config`` (none for the default platform)."""
    if getattr(args, "config", None) is None:
        return {}
    values = platform.parameters()
    missing = [info.name for info in PARAMETERS if info.name not in values]
    if missing:
        raise ValueError(f"--config: the FMU needs the seed-layout parameters; this platform "
                         f"does not give {', '.join(missing)} (explicit joints?)")
    return {info.name: float(values[info.name]) for info in PARAMETERS}


def _demo_fmu(args: argparse.Namespace, ensure_fmu, fmu_name: str) -> tuple[Path, bool, str]:
    """The FMU to run, whether it was built now, and what it is: the one given with
    ``--fmu``; else the standalone C FMU (FMI 2.0) in the output folder, built if missing or
    stale; else, where that cannot be built, the pythonfmu one."""
    from hexamodel.fmi.standalone import FMI2_IDENTIFIER
    from hexamodel.fmi.standalone import ensure_fmu as ensure_standalone

    if args.fmu is not None:
        fmu, built = ensure_fmu(args.fmu, default=None)
        return fmu, built, "the FMU given with --fmu"
    try:
        fmu, built = ensure_standalone(args.output / f"{FMI2_IDENTIFIER}.fmu")
        return fmu, built, "the standalone C FMU, FMI 2.0: no Python in its step"
    except OSError as error:
        print(f"hexamodel demo: the standalone C FMU cannot be built ({error}): running the "
              f"pythonfmu FMU")
    fmu, built = ensure_fmu(None, default=args.output / fmu_name)
    return fmu, built, "the pythonfmu FMU, FMI 2.0"


def run(args: argparse.Namespace) -> int:
    common.require("fmu", "fmpy", purpose="the demo")
    if not args.no_plot:
        common.require("fmu", "matplotlib", purpose="the demo's plot (or give --no-plot)")
    if args.fmu is not None:  # before any work, in the option's name
        import zipfile

        common.check_input_file("--fmu", args.fmu)
        if not zipfile.is_zipfile(args.fmu):
            raise ValueError(f"--fmu: not an FMU (not a zip archive): {args.fmu}")
    outputs = common.Outputs()
    results = outputs.folder(args.output, "--output", merge=True)
    platform = load_config(args)
    start_values = _start_values(args, platform)
    with outputs:
        return demo(args, platform, start_values, results)


def demo(args: argparse.Namespace, platform: Platform, start_values: dict[str, float],
         results: Path) -> int:
    """The demo's work, its CSV and plot written into ``results`` (staged); the FMU is
    built into the output folder itself, where the next demo finds it."""
    from hexamodel.analysis.simulation import simulate
    from hexamodel.fmi.build import FMU_NAME, ensure_fmu
    from hexamodel.fmi.host import co_simulate

    trajectory = demo_trajectory(platform)
    if args.fmu is None:
        args.output.mkdir(exist_ok=True)
    fmu, built, kind = _demo_fmu(args, ensure_fmu, FMU_NAME)
    print(f"hexamodel demo: {'built' if built else 'using'} {fmu} ({kind})")
    print(f"co-simulating '{trajectory.name}' ({trajectory.duration:g} s, "
          f"{len(trajectory)} steps of 1 ms) through FMPy ...")
    run_ = co_simulate(fmu, trajectory, start_values)  # a refused step raises FmuStepError
    for _, _, message in run_.messages:  # which step the FMU runs (compiled, Python, core)
        if message.startswith("stepping") or "fast step path" in message:
            print(f"the FMU says: {message}")
    shown = dataclasses.replace(trajectory, name=f"{trajectory.name} through {fmu.name}")
    result = run_.to_simulation_result(shown, platform)
    print(result.summary().to_text())
    actuator = platform.actuator
    print(f"limits: stroke [{actuator.min_length:g}, {actuator.max_length:g}] m, "
          f"speed {actuator.max_velocity:g} m/s, force {actuator.max_force:g} N; "
          f"the FMU counted {int(run_.violations[-1])} steps outside them")
    exact = simulate(platform, trajectory).forces
    error = float(np.max(np.abs(result.forces - exact)[trajectory.time >= 0.1]))
    print(f"forces from the FMU's estimated rates vs the exact ones: within {error:.2f} N "
          f"({error / np.max(np.abs(exact)):.1e} of the peak) after the first 0.1 s")
    result.to_csv(results / RESULTS_CSV)
    print(f"wrote {args.output / RESULTS_CSV}")
    if not args.no_plot:
        result.plot(results / PLOT_PNG)
        print(f"wrote {args.output / PLOT_PNG}")
    return 0
