"""What the sub-commands of the ``hexamodel`` command line share (see :mod:`hexamodel.cli`):
``--config``, the optional extras, the output files and folders, the Dask cluster options.

A command checks everything before it starts any work: its arguments, the extras it will
need (:func:`require`) and every output path (:class:`Outputs`). Its outputs are written
under temporary names beside their targets and put in place only when the whole command has
succeeded, so an error leaves no half-written output.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import math
import os
import re
import secrets
import shutil
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hexamodel._validate import (
    each_with_both,
    plural,  # noqa: F401 (the commands' plural: common.plural)
)
from hexamodel.errors import CheckpointMismatch, UnknownTrajectory

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform

#: The packages of each optional extra, as imported (``[project.optional-dependencies]`` of
#: pyproject.toml names their distributions; a test keeps the two in step).
EXTRAS = {
    "fmu": ("pythonfmu", "fmpy", "matplotlib"),
    "cosim": ("libcosimpy", "jsbsim"),
    "mpc": ("casadi", "daqp", "proxsuite", "piqp", "threadpoolctl"),
    "gui": ("PySide6", "pyqtgraph", "OpenGL"),
    "dask": ("dask", "distributed"),
    "design": ("pymoo", "dask", "distributed"),
    "tune": ("optuna", "dask", "distributed"),
    "dashboard": ("bokeh",),
}


class MissingExtra(Exception):
    """An optional package a command needs is not installed (the message names the extra
    that installs it); the command line reports it in one line, exit status 2."""


def install_hint(extra: str) -> str:
    """``pip install 'hexamodel[extra]'``."""
    return f"pip install 'hexamodel[{extra}]'"


def missing_message(package: str, extra: str, purpose: str | None = None) -> str:
    """The one line for a missing ``package`` of ``extra``."""
    what = f"{purpose} needs" if purpose else "this needs"
    return f"{what} {package}, which is not installed: {install_hint(extra)}"


def require(extra: str, *packages: str, purpose: str | None = None) -> None:
    """Import the ``packages`` of ``extra`` (default: all of them) now, before any work, so a
    missing one is a :class:`MissingExtra` naming the extra and not a traceback halfway
    through the command (or from its worker processes).

    ``purpose`` says what needs them, e.g. ``"--plot"``.
    """
    for package in packages or EXTRAS[extra]:
        try:
            importlib.import_module(package)
        except ModuleNotFoundError as error:
            if (error.name or "").split(".")[0] != package:
                raise  # the package is there but one of its own imports is not: a real bug
            raise MissingExtra(missing_message(package, extra, purpose)) from None


def extra_of(package: str, command: str | None = None) -> str | None:
    """The extra that installs ``package``: the command's own extra when it is one of
    several (``dask`` is in ``design`` and ``tune``), else the first; None if none does."""
    extras = [name for name, packages in EXTRAS.items() if package in packages]
    if command in extras:
        return command
    return extras[0] if extras else None


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--config FILE`` option every command reads."""
    parser.add_argument(
        "--config", type=Path, metavar="FILE",
        help="platform configuration (TOML); default: the built-in default platform",
    )


def load_config(args: argparse.Namespace) -> Platform:
    """The platform named by ``--config``, or the default one."""
    from hexamodel.model.platform import Platform

    if getattr(args, "config", None) is None:
        return Platform.default()
    if not args.config.is_file():
        raise ValueError(f"--config: no such file: {args.config}")
    return Platform.from_file(args.config)


def check_at_least(option: str, value: float, low: float) -> None:
    """``ValueError`` naming ``option`` (``--generations``) unless ``value >= low``."""
    if not value >= low:
        raise ValueError(f"{option} must be at least {low:g}, got {value:g}")


@contextlib.contextmanager
def naming(option: str, *kinds: type[ValueError] | str) -> Iterator[None]:
    """A ``ValueError`` of one of ``kinds`` (an exception class, such as
    :class:`~hexamodel.errors.UnknownTrajectory`, or words its message holds: ``unknown
    objective``) re-raised naming ``option`` first (``--trajectory: 'x' is neither ...``);
    others as they are (a file's own errors name the file)."""
    try:
        yield
    except ValueError as error:
        if not any(isinstance(error, kind) if isinstance(kind, type) else kind in str(error)
                   for kind in kinds):
            raise
        raise ValueError(f"{option}: {error}") from None


#: What the trajectory and manoeuvre lookups raise for a name or file they do not find.
UNKNOWN_TRAJECTORY = (UnknownTrajectory,)


def check_input_file(option: str, path: Path | None) -> None:
    """``ValueError`` naming ``option`` when ``path`` is given and is not a file."""
    if path is not None and not Path(path).is_file():
        raise ValueError(f"{option}: no such file: {path}")


def check_jsbsim(option: str, script: str, variant: int | None,
                 variant_option: str | None = None, prefix: str = "") -> None:
    """``ValueError`` naming ``option`` unless JSBSim has ``script`` and, for the AH-1S flight
    test, ``variant`` is one of its variants (:data:`hexamodel.io.jsbsim.AH1S_VARIANTS`);
    ``variant_option`` names the variant's own option, if it has one (``--variant``);
    ``prefix`` is what the option's value has before the script's name (``jsbsim:``), so that
    the message quotes the value as it was written. Needs the ``cosim`` extra (:func:`require`
    it first)."""
    from hexamodel.io.jsbsim import AH1S_SCRIPT, AH1S_VARIANTS, VARIANT_PROPERTY, script_path

    spec = prefix + (script if variant is None or variant_option else f"{script}:{variant}")
    try:
        path = script_path(script)
    except ValueError as error:  # the option in the place of the library's parameter name
        raise ValueError(f"{option} {spec}: {str(error).removeprefix('script: ')}") from None
    where = f"{variant_option} {variant}" if variant_option else f"{option} {spec}"
    if variant is not None and VARIANT_PROPERTY not in Path(path).read_text(errors="replace"):
        # the property would be set and never read: the script's one flight, named a variant
        raise ValueError(f"{where}: the JSBSim script {script} has no variants (it does not "
                         f"read {VARIANT_PROPERTY})")
    if variant is not None and Path(script).stem == AH1S_SCRIPT and variant not in AH1S_VARIANTS:
        listed = ", ".join(f"{k} {name}" for k, name in AH1S_VARIANTS.items())
        raise ValueError(f"{where}: the AH-1S flight test has variants {min(AH1S_VARIANTS)} to "
                         f"{max(AH1S_VARIANTS)} ({listed})")


def variant_note(spec: str, script: str, variant: int | None, end: float) -> str | None:
    """A note for a flight of an AH-1S variant ``spec`` that ends (at ``end`` [s]) before the
    variants part (:data:`hexamodel.io.jsbsim.AH1S_VARIANTS_PART`): it is every variant's
    flight, none of the variant's own; else None."""
    from hexamodel.io.jsbsim import AH1S_SCRIPT, AH1S_VARIANTS_PART

    if variant is None or Path(script).stem != AH1S_SCRIPT or end > AH1S_VARIANTS_PART:
        return None
    return (f"note: {spec} ends at {end:g} s: the AH-1S flight test's variants fly alike "
            f"until {AH1S_VARIANTS_PART:g} s (run-up, lift-off, hover), so this is every "
            f"variant's flight; fly past {AH1S_VARIANTS_PART:g} s for the variant's own")


def add_mpc_mode_arguments(parser: argparse.ArgumentParser) -> None:
    """``--prediction`` and ``--tracking``, the MPC's mode (choices and defaults: the core's
    :class:`~hexamodel.cueing.mpc.MpcParameters`); :func:`check_mpc_mode` checks them."""
    from hexamodel.cueing.mpc import TRACKINGS, MpcParameters
    from hexamodel.cueing.mpc_reference import PREDICTIONS

    default = MpcParameters()
    parser.add_argument("--prediction", choices=PREDICTIONS,
                        help="mpc: the aircraft's motion over the horizon: held, decaying "
                        "toward rest (what a piloted flight allows), extrapolated by its "
                        "rate of change and decaying, or the recorded "
                        f"flight's known future (default: {default.prediction})")
    parser.add_argument("--tracking", choices=TRACKINGS,
                        help="mpc: track the cues, or the cues as the otoliths and canals "
                        f"perceive them (default: {default.tracking})")


def add_mpc_file_argument(parser: argparse.ArgumentParser) -> None:
    """``--mpc FILE.toml``: the MPC's parameters from a file (:func:`read_mpc_file`)."""
    parser.add_argument("--mpc", type=Path, metavar="FILE.toml",
                        help="mpc: MpcParameters from the [mpc] table of FILE.toml (the "
                        "mpc.toml of a 'hexamodel tune --algorithm mpc' run, or your own: "
                        "fields left out keep their defaults)")


def read_mpc_file(args: argparse.Namespace, base):
    """``base`` (an ``MpcParameters``) with ``--mpc``'s ``[mpc]`` table over it, or ``base``
    without ``--mpc``; ``ValueError`` naming ``--mpc`` for a missing or bad file."""
    if getattr(args, "mpc", None) is None:
        return base
    check_input_file("--mpc", args.mpc)
    from hexamodel.analysis.tuning.parameters import read_mpc_parameters

    try:
        return read_mpc_parameters(args.mpc, base)
    except ValueError as error:
        raise ValueError(f"--mpc: {error}") from None


def check_budget(args: argparse.Namespace) -> None:
    """``ValueError`` when ``--budget`` is given but not a finite number of seconds >= 0."""
    if args.budget is not None and not (math.isfinite(args.budget) and args.budget >= 0):
        raise ValueError(f"--budget must be a finite number of seconds >= 0, got {args.budget}")


def check_mpc_mode(args: argparse.Namespace, options: tuple[str, ...] = ()) -> None:
    """``ValueError`` when ``--prediction``, ``--tracking`` (or another of ``options``) is
    given without ``--algorithm mpc``; :class:`MissingExtra` when a package of the ``mpc``
    extra is missing with it."""
    if args.algorithm == "mpc":
        require("mpc", purpose="--algorithm mpc")
        return
    for option in (*options, "prediction", "tracking"):
        if getattr(args, option) is not None:
            raise ValueError(f"--{option}: only with --algorithm mpc")


# --- Output files and folders ----------------------------------------------------------------


class _Target:
    """One output: its final path, the temporary one written meanwhile, how it is kept."""

    def __init__(self, option: str, path: Path, stage: Path, folder: bool = False,
                 merge: bool = False, checkpoint: str | None = None, resume: bool = False,
                 previous: Path | None = None):
        self.option = option
        self.path = path
        self.stage = stage
        self.folder = folder
        self.merge = merge            # the folder's other files stay
        self.checkpoint = checkpoint  # a resumable folder: what makes it worth keeping
        self.resume = resume
        self.previous = previous      # a finished folder a resumed run starts from
        self.copied: int | None = None  # the copied checkpoint's mtime: unchanged, no news

    def worth_keeping(self) -> bool:
        """After an error: the folder holds a checkpoint that the folder at ``path`` does not
        have (a fresh run's, or one that went on after the copy of a finished run)."""
        if self.checkpoint is None or not (self.stage / self.checkpoint).is_file():
            return False
        return self.copied is None or (self.stage / self.checkpoint).stat().st_mtime_ns \
            != self.copied


class Outputs:
    """Every file and folder a command writes: checked when declared, before any work, and
    put in place together at the end.

    Declare each output with :meth:`file` or :meth:`folder` (they raise ``ValueError``
    naming the option for a path that cannot be written), then do the work inside
    ``with outputs:``, writing to the paths those methods return. When the block ends without
    an error every output is renamed into place (a file replaces an existing one; a folder
    replaces its old self only with ``overwrite``); on an error none is left behind, except a
    resumable folder's checkpoint, which a run given ``resume`` continues.
    """

    def __init__(self, command: str | None = None) -> None:
        self._targets: list[_Target] = []
        self._discarded = False
        self._prefix = "hexamodel" if command is None else f"hexamodel {command}"  # its lines

    def discard(self) -> None:
        """Leave every output out at the end, as after an error (the command failed without
        raising, e.g. returned a non-zero exit status)."""
        self._discarded = True

    def _claim(self, option: str, path: Path) -> Path:
        path = Path(path)
        resolved = path.resolve()
        for target in self._targets:
            if target.path.resolve() == resolved:
                raise ValueError(f"{option} and {target.option} name the same path: {path}")
        parent = path.parent
        if not parent.is_dir():
            raise ValueError(f"{option}: no such directory: {parent}")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise ValueError(f"{option}: cannot write into {parent}")
        return path

    def file(self, path: Path | None, option: str, suffixes: tuple[str, ...] = ()
             ) -> Path | None:
        """A file to write (``None`` stays ``None``): returns the temporary path to write it
        to, beside ``path`` and with its suffix (a plot's format follows it). An existing
        file is replaced at the end."""
        if path is None:
            return None
        path = self._claim(option, path)
        if suffixes and path.suffix.lower() not in suffixes:
            raise ValueError(f"{option}: give a {' or '.join(suffixes)} file, got {path}")
        if path.is_dir():
            raise ValueError(f"{option}: {path} is a directory; give a file")
        stage = path.with_name(f".{path.stem}.partial-{secrets.token_hex(4)}{path.suffix}")
        self._targets.append(_Target(option, path, stage))
        return stage

    def plot(self, path: Path | None, option: str) -> Path | None:
        """A figure to write, as :meth:`file`, whose suffix must be a format matplotlib
        writes (the suffix chooses the format; matplotlib must be installed: :func:`require`
        it first), so that ``--plot results`` or ``--plot results.txt`` is refused before
        the work and not by matplotlib after it."""
        if path is None:
            return None
        from hexamodel.plotting.base import picture_formats

        stage = self.file(path, option)  # first what every file is checked for
        if Path(path).suffix.lower().removeprefix(".") not in picture_formats():
            raise ValueError(f"{option}: {path} has no suffix of a picture format "
                             f"matplotlib writes (.png, .svg, .pdf, .jpg, ...)")
        return stage

    def folder(self, path: Path, option: str, overwrite: bool = False, resume: bool = False,
               checkpoint: str | None = None, merge: bool = False,
               resumed: str = "checkpoint") -> Path:
        """A result folder: returns the folder to write it in, beside ``path``.

        An existing, non-empty ``path`` is refused unless ``overwrite`` (it is replaced at the
        end, not before) or ``resume``. With ``checkpoint`` (a file name) the folder is
        resumable: it is written in ``PATH.partial``, kept after an error or an interrupt
        when it holds the checkpoint, and ``resume`` continues it, or a finished ``path``
        (copied there first). With ``merge`` the folder may hold other files (``dist``): the
        new files replace their namesakes in it at the end, and the others stay. ``resumed``
        is the command's word for what its checkpoint holds (tune's ``study``), in the
        refusal of a ``resume`` that finds none.
        """
        path = self._claim(option, path)
        if path.exists() and not path.is_dir():
            raise ValueError(f"{option}: {path} is a file; give a directory")
        if overwrite and resume:
            raise ValueError("--overwrite and --resume: give one of them")
        held = path.is_dir() and any(path.iterdir())
        if checkpoint is None:
            if resume:
                raise ValueError("--resume: this command has nothing to resume")
            if held and not (overwrite or merge):
                raise ValueError(f"{option}: {path} exists and is not empty: give --overwrite "
                                 f"to replace it, or another folder")
            stage = path.with_name(f".{path.name}.partial-{secrets.token_hex(4)}")
            self._targets.append(_Target(option, path, stage, folder=True, merge=merge))
            return stage
        stage = path.with_name(path.name + ".partial")
        interrupted = (stage / checkpoint).is_file()
        previous = None
        if resume and not interrupted:
            if not (path / checkpoint).is_file():
                raise ValueError(f"--resume: no {resumed} to continue: neither "
                                 f"{path / checkpoint} nor {stage / checkpoint} exists")
            previous = path
        if not (resume or overwrite):
            if interrupted:
                raise ValueError(f"{option}: an interrupted run is in {stage}: give --resume "
                                 f"to continue it or --overwrite to start afresh")
            if held and (path / checkpoint).is_file():
                raise ValueError(f"{option}: {path} holds a run already: give --resume to "
                                 f"continue it or --overwrite to replace it")
            if held:  # no run's checkpoint in it: --resume would have nothing to continue
                raise ValueError(f"{option}: {path} exists and is not empty (and holds no "
                                 f"run to resume): give --overwrite to replace it, or "
                                 f"another folder")
        self._targets.append(_Target(option, path, stage, folder=True, checkpoint=checkpoint,
                                     resume=resume, previous=previous))
        return stage

    def __enter__(self) -> Outputs:
        for target in self._targets:
            if not target.folder or (target.resume and target.previous is None):
                continue  # a file is written when its time comes; an interrupted run goes on
            _remove(target.stage)  # stale, or given --overwrite
            if target.previous is not None:
                shutil.copytree(target.previous, target.stage)
                target.copied = (target.stage / target.checkpoint).stat().st_mtime_ns
            target.stage.mkdir(exist_ok=True)
        return self

    def __exit__(self, kind: object, error: object, trace: object) -> None:
        if kind is None and not self._discarded:
            self._commit()
            return
        for target in self._targets:
            if target.worth_keeping():
                print(f"{self._prefix}: the run so far is kept in {target.stage}: give "
                      f"--resume to continue it", file=sys.stderr)
            else:
                _remove(target.stage)

    def _commit(self) -> None:
        for target in self._targets:
            if not target.stage.exists():  # a bug of the command: then nothing is moved
                raise RuntimeError(f"{target.option}: {target.stage} was not written")
        for target in self._targets:
            if not target.folder:
                os.replace(target.stage, target.path)
            elif target.merge:
                target.path.mkdir(exist_ok=True)
                for item in target.stage.iterdir():
                    _remove(target.path / item.name)
                    os.replace(item, target.path / item.name)
                target.stage.rmdir()
            else:
                old = None
                if target.path.exists():
                    old = target.path.with_name(f".{target.path.name}.old-"
                                                f"{secrets.token_hex(4)}")
                    os.replace(target.path, old)
                os.replace(target.stage, target.path)
                if old is not None:
                    shutil.rmtree(old)


def _remove(path: Path) -> None:
    if path.is_dir():
        shutil.rmtree(path, ignore_errors=True)
    elif path.exists():
        path.unlink()


def add_output_arguments(parser: argparse.ArgumentParser, resume: str | None = None) -> None:
    """``--overwrite`` (replace an existing result folder) and, with ``resume`` (its help),
    ``--resume``; one or the other."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--overwrite", action="store_true",
                       help="replace the results in --out if it holds some (at the end: "
                       "until the run succeeds, they stay)")
    if resume is not None:
        group.add_argument("--resume", action="store_true", help=resume)


# --- Dask clusters ---------------------------------------------------------------------------


@contextlib.contextmanager
def resume_in_options_words(out: Path, options: dict[str, str] | None = None,
                            problem: str | None = None) -> Iterator[None]:
    """A search's refusal to resume a checkpoint of another run
    (:class:`~hexamodel.errors.CheckpointMismatch`: the library's parameter and its staging
    path) in the command's words:
    ``--resume: DIR holds a run of another problem, ...``, the problem's options in
    parentheses where ``problem`` names them (the checkpoint holds one hash of the problem,
    so the command can say only which options make it); where the refusal knows the
    parameters that differ and ``options`` maps each to the command's option (``{"objectives":
    "--objectives"}``), every one of those options with the run's values and the ones given,
    comma-separated as the option takes them, in one line."""
    try:
        yield
    except CheckpointMismatch as error:
        named = {(options or {}).get(name): tuple(",".join(map(str, values)) for values in both)
                 for name, both in error.differences.items()}
        if named and None not in named:
            again = " ".join(f"{option} {saved}" for option, (saved, _) in named.items())
            raise ValueError(f"--resume: {out} holds a run with {each_with_both(named)}: "
                             f"resume it with {again}") from None
        differs = error.differs
        if problem is not None and differs.startswith("problem"):
            differs = f"problem ({problem}){differs[len('problem'):]}"
        raise ValueError(f"--resume: {out} holds a run of another {differs}: resume it "
                         f"with the options it was run with") from None


def add_cluster_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``--workers N`` / ``--scheduler tcp://HOST:PORT`` options of the commands that
    evaluate on Dask (one or the other), and ``--dashboard``."""
    cluster = parser.add_mutually_exclusive_group()
    cluster.add_argument("--workers", type=int, default=2, metavar="N",
                         help="worker processes of a local Dask cluster (default: 2)")
    cluster.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                         help="use a running Dask scheduler instead of a local cluster")
    parser.add_argument("--dashboard", nargs="?", const=":8787", metavar="ADDRESS",
                        help="start the local cluster's Dask dashboard (default address "
                        "%(const)s; needs bokeh: pip install 'hexamodel[dashboard]'); "
                        "none without it")


def check_workers(args: argparse.Namespace) -> None:
    """``ValueError`` when ``--workers`` is less than 1 (or ``--dashboard`` is given with
    ``--scheduler``); :class:`MissingExtra` when ``--dashboard`` lacks bokeh."""
    check_at_least("--workers", args.workers, 1)
    if args.scheduler is not None:
        check_scheduler(args.scheduler)
    if getattr(args, "dashboard", None) is not None:
        if args.scheduler is not None:
            raise ValueError("--dashboard: only for a local cluster, not with --scheduler "
                             "(a running scheduler has its own)")
        require("dashboard", purpose="--dashboard")


#: A Dask scheduler's address as the command line takes it: ``[PROTOCOL://]HOST:PORT``.
SCHEDULER_ADDRESS = re.compile(r"(?:(?:tcp|tls|ucx|ws|wss)://)?(?:\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+)"
                               r":(?P<port>[0-9]{1,5})")


def check_scheduler(address: str) -> None:
    """``ValueError`` naming ``--scheduler`` unless ``address`` is a scheduler's address,
    ``tcp://HOST:PORT`` (or ``HOST:PORT``, or another of Dask's protocols): checked before any
    work, where Dask would refuse it only when the search first evaluates."""
    match = SCHEDULER_ADDRESS.fullmatch(address)
    if match is None or not 0 < int(match.group("port")) < 65536:
        raise ValueError(f"--scheduler: expected an address tcp://HOST:PORT, got {address!r}")


def nothing_left(out: Path, done: int, unit: str, option: str, asked: int) -> str:
    """The header's words for a ``--resume`` whose checkpoint in ``out`` already holds
    ``done`` of the ``asked`` units (``unit``; ``option`` asks for them): no trial or
    generation is run (tune still evaluates its start, in process)."""
    return (f"nothing left to do, {out} holds {plural(done, unit)} ({option} {asked}); the "
            "results are written again from them")


def cluster_description(args: argparse.Namespace) -> str:
    """Where the evaluations run, for the command's first line: the scheduler's address or
    ``a local cluster of N workers``."""
    return (args.scheduler if args.scheduler is not None
            else f"a local cluster of {plural(args.workers, 'worker')}")


@contextlib.contextmanager
def open_cluster(args: argparse.Namespace) -> Iterator[Any]:
    """A Dask client on ``--scheduler`` or a local cluster of ``--workers`` processes
    (:func:`hexamodel.analysis.cluster.open_client`), closed on exit; with ``--dashboard``
    the local cluster's dashboard, whose address it prints."""
    from hexamodel.analysis.cluster import open_client

    dashboard = getattr(args, "dashboard", None)
    with contextlib.ExitStack() as stack:
        try:
            client = stack.enter_context(open_client(args.scheduler, args.workers,
                                                     dashboard=dashboard))
        except ConnectionError as error:
            raise ConnectionError(f"--scheduler: {error}") from None
        if dashboard is not None:
            print(f"dashboard: {client.dashboard_link}")
        yield client


class LazyEvaluator:
    """An evaluator that opens the cluster (:func:`open_cluster`) and makes the real one,
    ``make(client)``, at its first call: what the search checks before it evaluates anything
    (a checkpoint that does not fit, a finished run) is refused before a cluster starts, and
    a run with nothing left to do starts none. ``announce()`` is called as it opens. Use it
    as a context manager: the cluster closes on exit."""

    def __init__(self, args: argparse.Namespace, make: Callable[[Any], Callable[..., Any]],
                 announce: Callable[[], None] | None = None):
        self._args = args
        self._make = make
        self._announce = announce
        self._stack = contextlib.ExitStack()
        self._evaluator: Callable[..., Any] | None = None

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if self._evaluator is None:
            if self._announce is not None:
                self._announce()
            client = self._stack.enter_context(open_cluster(self._args))
            self._evaluator = self._make(client)
        return self._evaluator(*args, **kwargs)

    def __enter__(self) -> LazyEvaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self._stack.close()
