"""Build dist/HexaPlatform.fmu from this checkout: ``python build_fmu.py [--dest FILE.fmu]``.

A thin script over :func:`hexamodel.fmu_build.build_fmu` (which ``hexamodel demo`` also uses).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, metavar="FILE.fmu",
                        help="where to write the FMU (default: dist/HexaPlatform.fmu)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--native", action="store_true", default=None,
                       help="require the compiled step (fail without a C compiler)")
    group.add_argument("--no-native", dest="native", action="store_false",
                       help="leave the compiled step out (the FMU steps in Python)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT / "src"))  # this checkout's package, not another install
    from hexamodel.fmu_build import build_fmu, bundled_kernel
    from hexamodel.native_step import KernelError

    try:
        path = build_fmu(args.dest, root=ROOT, native=args.native)
    except KernelError as error:  # --native without a working compiler
        print(f"build_fmu.py: error: {error}", file=sys.stderr)
        return 2
    kernel = bundled_kernel(path)
    print(f"built {path}")
    print(f"compiled step: {kernel.rsplit('/', 1)[1]}" if kernel else
          "compiled step: none (no working C compiler, or --no-native): the FMU steps in Python")
    return 0


if __name__ == "__main__":
    sys.exit(main())
