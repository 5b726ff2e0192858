"""``hexamodel build-fmu``: build the HexaPlatform FMUs from the installed package.

Three FMUs, the same variables: ``HexaPlatform.fmu`` (FMI 2.0, pythonfmu: the Python slave
with a copy of the package and, where a C compiler is found, the compiled step) and the
standalone C FMUs ``HexaPlatformC.fmu`` (FMI 2.0) and ``HexaPlatformC3.fmu`` (FMI 3.0), which
need no Python on the host (:mod:`hexamodel.fmi.standalone`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from hexamodel.cli import common


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "build-fmu", help="build HexaPlatform.fmu (pythonfmu) and the standalone C FMUs "
        "HexaPlatformC.fmu (FMI 2.0) and HexaPlatformC3.fmu (FMI 3.0)",
        description="Build the HexaPlatform FMUs from the installed hexamodel package: "
        "HexaPlatform.fmu (FMI 2.0, the pythonfmu slave with a copy of the package and, where "
        "a C compiler is found, the compiled step) and the standalone C FMUs "
        "HexaPlatformC.fmu (FMI 2.0) and HexaPlatformC3.fmu (FMI 3.0), for linux64 and, "
        "where x86_64-w64-mingw32-gcc is found, win64.",
    )
    parser.add_argument("--out", type=Path, default=Path("dist"), metavar="DIR",
                        help="folder to write the FMUs into; they replace their namesakes "
                        "there, the folder's other files stay (default: %(default)s)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--native", action="store_true", default=None,
                       help="require the compiled step in HexaPlatform.fmu (fail without a "
                            "C compiler)")
    group.add_argument("--no-native", dest="native", action="store_false",
                       help="leave the compiled step out of HexaPlatform.fmu (it steps in "
                            "Python)")
    parser.add_argument("--no-pythonfmu", dest="pythonfmu", action="store_false",
                        help="skip HexaPlatform.fmu (pythonfmu)")
    parser.add_argument("--no-standalone", dest="standalone", action="store_false",
                        help="skip the standalone C FMUs")
    parser.add_argument("--platform", action="extend", nargs="+", choices=("linux64", "win64"),
                        help="standalone FMUs: platforms to build (one or more, repeatable; "
                             "default: every one whose compiler is found)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not (args.pythonfmu or args.standalone):
        raise ValueError("--no-pythonfmu and --no-standalone: nothing to build")
    if args.pythonfmu:
        common.require("fmu", "pythonfmu", purpose="HexaPlatform.fmu (or give --no-pythonfmu)")
    if args.standalone:
        common.require("fmu", "fmpy", purpose="building the standalone C FMUs (FMPy brings "
                       "their FMI headers; or give --no-standalone)")
    outputs = common.Outputs()
    stage = outputs.folder(args.out, "--out", merge=True)
    lines = []
    with outputs:
        if args.pythonfmu:
            from hexamodel.fmi.build import FMU_NAME, build_fmu, bundled_kernel

            path = build_fmu(stage / FMU_NAME, native=args.native)
            kernel = bundled_kernel(path)
            lines.append(f"built {args.out / path.name} (FMI 2.0, pythonfmu)")
            lines.append(f"  compiled step: {kernel.rsplit('/', 1)[1]}" if kernel else
                         "  compiled step: none (no working C compiler, or --no-native): the "
                         "FMU steps in Python")
        if args.standalone:
            from hexamodel.fmi.standalone import build_fmus, platforms_of

            try:
                built = build_fmus(stage, args.platform)
            except (OSError, ImportError) as error:
                raise ValueError(f"the standalone C FMUs cannot be built: {error}") from error
            for version, path in built.items():
                lines.append(f"built {args.out / path.name} (FMI {version}, standalone C; "
                             f"binaries: {', '.join(platforms_of(path))})")
    print("\n".join(lines))
    return 0
