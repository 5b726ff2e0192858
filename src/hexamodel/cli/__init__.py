"""The ``hexamodel`` command: parse the arguments, call the core, report.

Each sub-command is a module of this package with ``add_parser(subparsers)``
that registers its parser and sets ``run=function(args) -> int``. Bad input ends in a one-line
message on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from hexamodel import __version__
from hexamodel.cli.common import MissingExtra, extra_of, missing_message
from hexamodel.errors import ConvergenceError, FmuStepError

#: Sub-command modules, in the order ``--help`` lists them.
COMMAND_MODULES = ("demo", "info", "simulate", "cue", "omct", "envelope", "workspace",
                   "manoeuvres", "design", "tune", "build_fmu", "gui")
#: Each command's name and its module.
COMMANDS = {module.replace("_", "-"): module for module in COMMAND_MODULES}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: with every command, or with ``command``'s alone (the
    parser of a command line naming it, which then imports no other command's module)."""
    parser = argparse.ArgumentParser(
        prog="hexamodel",
        description="Kinematics, dynamics and co-simulation of Stewart-Gough motion platforms. "
        "With no command, prints the platform's neutral state and limits (as 'info', which "
        "takes --config).",
    )
    parser.add_argument("--version", action="version", version=f"hexamodel {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in (COMMANDS[command],) if command in COMMANDS else COMMAND_MODULES:
        importlib.import_module(f"hexamodel.cli.{name}").add_parser(subparsers)
    parser.set_defaults(command_parsers=subparsers.choices)
    return parser


def parse(argv: list[str]) -> argparse.Namespace:
    """``argv`` parsed; an argument the command does not take is refused by the command's own
    parser (its usage and ``hexamodel CMD: error: ...``), not by the top-level one."""
    args, unknown = build_parser(argv[0]).parse_known_args(argv)
    if unknown:
        args.command_parsers[args.command].error(
            f"unrecognized arguments: {' '.join(unknown)}")
    return args


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or (argv[0].startswith("-") and argv[0] not in ("-h", "--help", "--version")):
        argv = ["info", *argv]  # no command: 'info', with its options (hexamodel --config X)
    args = parse(argv)
    try:
        return int(args.run(args) or 0)
    except BrokenPipeError:  # stdout closed early (hexamodel manoeuvres | head -1): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no flush error at exit
        return 141  # as a shell reports a command ended by SIGPIPE
    except (ValueError, OSError, ConvergenceError, FmuStepError) as error:
        print(f"hexamodel {args.command}: error: {error}", file=sys.stderr)
        return 2
    except MissingExtra as error:
        print(f"hexamodel {args.command}: error: {error}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as error:  # one a command did not check for with require()
        package = (error.name or "").split(".")[0]
        extra = extra_of(package, args.command)
        if extra is None:
            raise  # not an optional dependency: a real bug, keep the traceback
        print(f"hexamodel {args.command}: error: {missing_message(package, extra)}",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hexamodel {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
