"""``hexamodel workspace``: the constant-orientation (or constant-position) workspace."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hexamodel.cli import common
from hexamodel.cli.common import add_config_argument, load_config
from hexamodel.cli.progress import ProgressBar


def _triple(text: str, option: str) -> np.ndarray:
    parts = text.split(",")
    try:
        values = np.array([float(part) for part in parts])
    except ValueError:
        raise ValueError(f"{option}: expected three numbers a,b,c, got {text!r}") from None
    if values.shape != (3,) or not np.all(np.isfinite(values)):
        raise ValueError(f"{option}: expected three finite numbers a,b,c, got {text!r}")
    return values


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "workspace", help="reachable positions at a fixed orientation (or the reverse)",
        description="Compute the constant-orientation workspace (positions where every leg "
        "is inside its stroke and joint-angle limits and clear of the others) on a grid, "
        "print its volume, and write the reachable points (CSV: x, y, z relative to neutral "
        "[m] and the condition number) or "
        "a picture of three slices through neutral coloured by condition number (PNG). With "
        "--position, the orientation workspace at that position instead (CSV: roll, pitch, "
        "yaw [rad]).",
    )
    add_config_argument(parser)
    parser.add_argument("--orientation", metavar="ROLL,PITCH,YAW", default="0,0,0",
                        help="orientation relative to neutral, degrees (default 0,0,0)")
    parser.add_argument("--position", metavar="X,Y,Z",
                        help="compute the orientation workspace at this position relative to "
                        "neutral, metres")
    parser.add_argument("--points", type=int, default=41, metavar="N",
                        help="grid points per axis (default 41)")
    parser.add_argument("--no-interference", action="store_true",
                        help="do not check leg interference (only the stroke and the "
                        "joint-angle limits)")
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.csv|FILE.png",
                        help="reachable points (.csv) or slices (.png, needs matplotlib)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    suffix = args.out.suffix.lower()
    outputs = common.Outputs()
    out = outputs.file(args.out, "--out", suffixes=(".csv", ".png"))
    if suffix == ".png":
        common.require("fmu", "matplotlib", purpose="a .png --out")
    if not 2 <= args.points <= 400:
        raise ValueError(f"--points must be between 2 and 400, got {args.points}")
    platform = load_config(args)
    interference = not args.no_interference
    orientation = np.radians(_triple(args.orientation, "--orientation"))
    position = None
    if args.position is not None:
        if np.any(orientation != 0):
            raise ValueError("give --orientation or --position, not both")
        position = _triple(args.position, "--position")
    with outputs:
        write_workspace(args, platform, orientation, position, interference, out)
    # the house's words: cue's results (a CSV) and plot (a picture)
    print(f"{'results' if suffix == '.csv' else 'plot'}: {args.out}")
    return 0


def write_workspace(args: argparse.Namespace, platform, orientation: np.ndarray,
                    position: np.ndarray | None, interference: bool, out: Path) -> None:
    """Compute the workspace, print its volume, write the points or the slices to ``out``
    (staged)."""
    from hexamodel.analysis import workspace as ws

    suffix = out.suffix.lower()
    if position is not None:
        with ProgressBar(f"orientation workspace {args.points}^3") as bar:
            space = ws.orientation_workspace(platform, position, args.points,
                                             interference=interference, condition=True,
                                             progress=bar)
        what = f"orientation workspace at position {args.position} m"
        unit = "rad^3"
    else:
        with ProgressBar(f"workspace {args.points}^3") as bar:
            space = ws.constant_orientation_workspace(platform, orientation, args.points,
                                                      interference=interference,
                                                      condition=True, progress=bar)
        what = f"constant-orientation workspace at roll,pitch,yaw = {args.orientation} deg"
        unit = "m^3"
    print(f"{what}: volume {space.volume:.4g} {unit} "
          f"({np.count_nonzero(space.reachable)} of {space.reachable.size} grid points)")
    if space.touches_bounds:
        print("warning: the workspace reaches the grid's bounds; the volume is a lower bound")
    if suffix == ".csv":
        points = space.points()
        header = ",".join([*space.axes, "condition"])
        np.savetxt(out, np.column_stack([points, space.condition[space.reachable]]),
                   delimiter=",", header=header, comments="", fmt="%.9g")
    else:
        from hexamodel.plotting.workspace import plot_workspace

        # Slices through exactly the neutral value of the third coordinate (a plane of the
        # 3-D grid would be a cell centre next to it), over the 3-D grid's span.
        if args.position is None:
            slices = [ws.workspace_slice(platform, plane, 0.0, orientation, points=161,
                                         interference=interference)
                      for plane in ("xy", "xz", "yz")]
        else:
            box = space.bounds
            slices = [ws.orientation_slice(platform, plane, 0.0, position, points=161,
                                           bounds=box[[space.axes.index(a) for a in plane]],
                                           interference=interference)
                      for plane in ws.ORIENTATION_PLANES]
        plot_workspace(slices, title=f"{what}: volume {space.volume:.3g} {unit}", path=out)
