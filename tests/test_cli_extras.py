"""A missing optional package is one line naming the extra that installs it, exit status 2,
and nothing written: for every command and every extra it needs, with the package hidden for
real in the command's process and in every process it would start (tests/cli_support.py)."""

from __future__ import annotations

import contextlib
import re
import sys
from importlib.metadata import PackageNotFoundError, distribution, packages_distributions, requires

import numpy as np
import pytest
from cli_support import ROOT, error_line, hexamodel_forked

from hexamodel import AircraftMotion
from hexamodel.cli.common import EXTRAS
from hexamodel.io.aircraft_files import write_aircraft_motion

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: (command line, hidden package, the extra the message must name). The inputs are in the
#: test's folder: flight.csv, an aircraft motion.
CASES = [
    (["demo", "--output", "demo"], "fmpy", "fmu"),
    (["demo", "--output", "demo"], "matplotlib", "fmu"),
    (["simulate", "--trajectory", "hover_sequence", "--plot", "p.png"], "matplotlib", "fmu"),
    (["cue", "--jsbsim", "ah1s_flight_test", "--out", "c.csv"], "jsbsim", "cosim"),
    (["cue", "--motion", "flight.csv", "--algorithm", "mpc", "--out", "c.csv"], "casadi",
     "mpc"),
    (["cue", "--motion", "flight.csv", "--plot", "c.png"], "matplotlib", "fmu"),
    (["omct", "--algorithm", "mpc", "--frequencies", "11", "--workers", "2"], "casadi", "mpc"),
    (["omct", "--chain", "commanded", "--frequencies", "0", "--out", "report"], "matplotlib",
     "fmu"),
    (["omct", "--chain", "commanded", "--frequencies", "11"], "distributed", "dask"),
    (["omct", "--chain", "commanded", "--frequencies", "11", "--dashboard"], "bokeh",
     "dashboard"),
    (["workspace", "--points", "5", "--out", "w.png"], "matplotlib", "fmu"),
    (["design", "--out", "run"], "pymoo", "design"),
    (["design", "--out", "run"], "distributed", "design"),
    (["design", "--out", "run"], "dask", "design"),
    (["design", "--out", "run"], "matplotlib", "fmu"),
    (["design", "--out", "run", "--dashboard"], "bokeh", "dashboard"),
    (["tune", "--motion", "flight.csv", "--out", "run"], "optuna", "tune"),
    (["tune", "--motion", "flight.csv", "--out", "run"], "distributed", "tune"),
    (["tune", "--motion", "flight.csv", "--out", "run"], "dask", "tune"),
    (["tune", "--motion", "flight.csv", "--out", "run"], "matplotlib", "fmu"),
    (["tune", "--jsbsim", "ah1s_flight_test:1", "--out", "run"], "jsbsim", "cosim"),
    (["tune", "--motion", "flight.csv", "--out", "run", "--dashboard"], "bokeh", "dashboard"),
    (["build-fmu", "--out", "dist"], "pythonfmu", "fmu"),
    (["build-fmu", "--out", "dist", "--no-pythonfmu"], "fmpy", "fmu"),
    (["gui", "--screenshot", "g.png"], "PySide6", "gui"),
    (["gui", "--screenshot", "g.png"], "pyqtgraph", "gui"),
    (["gui", "--screenshot", "g.png"], "OpenGL", "gui"),
    (["gui", "--aircraft", "jsbsim:ah1s_flight_test", "--screenshot", "g.png"], "jsbsim",
     "cosim"),
]


def case_id(case) -> str:
    args, package, _ = case
    return f"{args[0]}-{package}" + ("-dashboard" if "--dashboard" in args else "")


def write_flight(folder) -> None:
    t = np.arange(200) * 0.01
    write_aircraft_motion(folder / "flight.csv", AircraftMotion(
        t, np.column_stack([np.sin(t), 0 * t, -9.80665 + 0 * t]), np.zeros((t.size, 3))))


@pytest.fixture(scope="module")
def refusals(tmp_path_factory):
    """Each case's command run in a folder of its own holding flight.csv (forked from one
    interpreter, tests/cli_support.py): the run and what its folder held before it."""
    assert len({case_id(case) for case in CASES}) == len(CASES)
    folders, before = [], []
    for case in CASES:
        folder = tmp_path_factory.mktemp(case_id(case))
        write_flight(folder)
        folders.append(folder)
        before.append(set(folder.iterdir()))
    runs = hexamodel_forked([(args, folder, (package,))
                             for (args, package, _), folder in zip(CASES, folders, strict=True)])
    return {case_id(case): (run, folder, files) for case, run, folder, files
            in zip(CASES, runs, folders, before, strict=True)}


@pytest.mark.parametrize("case", CASES, ids=[case_id(case) for case in CASES])
def test_a_missing_extra_is_one_line_naming_it(case, refusals):
    args, package, extra = case
    run, folder, before = refusals[case_id(case)]
    line = error_line(run)
    assert line.startswith(f"hexamodel {args[0]}: error: ")
    assert f"needs {package}, which is not installed: pip install 'hexamodel[{extra}]'" in line
    assert set(folder.iterdir()) - before == {folder / "hide-site"}  # nothing written


def test_omct_without_dask_says_that_one_worker_needs_none(refusals):
    """The OMCT runs in this process with --workers 1: the line for the default's missing
    Dask says so, and says what needs it (it read as if --workers 1 did too)."""
    line = error_line(refusals["omct-distributed"][0])
    assert line == ("hexamodel omct: error: a local cluster of 2 workers (--workers; "
                    "--workers 1 runs the OMCT in this process, without Dask) needs "
                    "distributed, which is not installed: pip install 'hexamodel[dask]'")


def test_omct_refuses_a_dashboard_in_this_process_before_asking_for_bokeh(tmp_path):
    """--dashboard with --workers 1 cannot run, bokeh or not: that is the line, not one
    asking for bokeh (installing it would only lead to this one)."""
    (run,) = hexamodel_forked([(["omct", "--workers", "1", "--dashboard"], tmp_path,
                                ("bokeh",))])
    assert error_line(run) == ("hexamodel omct: error: --dashboard: only with a local "
                               "cluster of 2 or more workers (--workers 1 runs in this "
                               "process)")
    assert run.returncode == 2


def test_every_case_hides_a_package_of_the_extra_it_names():
    for args, package, extra in CASES:
        assert package in EXTRAS[extra], (args, package, extra)
    # every command that needs an extra is here, with each package it imports
    commands = {args[0] for args, _, _ in CASES}
    assert commands == {"demo", "simulate", "cue", "omct", "workspace", "design", "tune",
                        "build-fmu", "gui"}


def _normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _installed_by(requirement: str) -> set[str]:
    """The distributions a requirement installs by name: its own, and those its extras add
    (``dask[distributed]``: dask and distributed)."""
    match = re.match(r"([A-Za-z0-9_.-]+)(?:\[([^\]]+)\])?", requirement)
    name, extras = match.group(1), (match.group(2) or "").split(",")
    names = {_normalise(name)}
    for line in requires(name) or []:
        for extra in filter(None, extras):
            if re.search(rf"extra == [\"']{re.escape(extra.strip())}[\"']", line):
                names.add(_normalise(re.match(r"[A-Za-z0-9_.-]+", line).group(0)))
    return names


def test_the_extras_table_is_pyprojects():
    """cli.common.EXTRAS (import names) and pyproject.toml's extras (distributions) agree:
    the same extras, each package of an extra installed by one of its requirements, and
    each requirement giving one of the packages."""
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    runtime = {name: reqs for name, reqs in extras.items() if name not in ("all", "test", "docs")}

    def expanded(requirements: list[str]) -> list[str]:  # hexamodel[dask] -> dask's own
        out = []
        for requirement in requirements:
            inner = re.fullmatch(r"hexamodel\[(.*)\]", requirement)
            out += expanded(extras[inner.group(1)]) if inner else [requirement]
        return out

    assert set(runtime) == set(EXTRAS)
    (everything,) = extras["all"]
    assert set(re.fullmatch(r"hexamodel\[(.*)\]", everything).group(1).split(",")) == set(runtime)
    installed = packages_distributions()
    # A package installed outside site-packages' top level (proxsuite: a cmeel prefix reached
    # through a .pth) is not in that map: its distribution has the package's own name.
    for package in {p for packages in EXTRAS.values() for p in packages} - set(installed):
        with contextlib.suppress(PackageNotFoundError):
            installed[package] = [distribution(package).metadata["Name"]]
    for extra, requirements in runtime.items():
        requirements = expanded(requirements)
        for package in EXTRAS[extra]:
            if package not in installed:
                pytest.fail(f"{package} (extra {extra}) is not installed here")
        given = {_normalise(d) for package in EXTRAS[extra] for d in installed[package]}
        for requirement in requirements:
            assert _installed_by(requirement) & given, (extra, requirement)
        for package in EXTRAS[extra]:
            assert ({_normalise(d) for d in installed[package]}
                    & set().union(*map(_installed_by, requirements))), (extra, package)
