"""FMU test support: the slave class without building, the FMU built once per session, and
subprocess helpers (the fixtures are imported by conftest.py)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from shared_builds import build_once

ROOT = Path(__file__).resolve().parents[1]
#: On CI (CI=true) every tool the tests need is installed: a missing one fails the test.
ON_CI = os.environ.get("CI") == "true"


def skip_or_fail(reason: str) -> None:
    """Skip the test for a missing tool (a C compiler, valgrind, wine), or fail it on CI."""
    if ON_CI:
        pytest.fail(f"CI=true, but {reason}")
    pytest.skip(reason)


def require_compiler() -> list[str]:
    """The C compiler command (:func:`hexamodel.step.native.find_compiler`), else skip or
    fail (:func:`skip_or_fail`)."""
    from hexamodel.step.native import find_compiler

    compiler = find_compiler()
    if compiler is None:
        skip_or_fail("no C compiler (set CC, or install cc, gcc or clang)")
    return compiler


def checkout_env() -> dict[str, str]:
    """Environment for subprocesses: this checkout's src first on PYTHONPATH."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT / "src"), *filter(None, [env.get("PYTHONPATH")])]
    )
    return env


def run_script(path: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run a Python script in a fresh interpreter (an FMU crash cannot take pytest down)."""
    return subprocess.run([sys.executable, str(path), *args], env=checkout_env(),
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def slave_class():
    pytest.importorskip("pythonfmu")
    from hexamodel.fmi.build import SLAVE

    spec = importlib.util.spec_from_file_location("HexaPlatform", SLAVE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.HexaPlatform


@pytest.fixture(scope="session")
def built_fmu(tmp_path_factory) -> Path:
    """HexaPlatform.fmu built from this checkout into a temporary folder (once per run:
    tests/shared_builds.py). A test that changes it works on a copy."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from hexamodel.fmi.build import build_fmu

    return build_once(tmp_path_factory, "fmu",
                      lambda folder: build_fmu(folder / "HexaPlatform.fmu"))


@pytest.fixture(scope="session")
def python_step_fmu(tmp_path_factory) -> Path:
    """HexaPlatform.fmu built without the compiled step: it steps in Python on any host."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from hexamodel.fmi.build import build_fmu

    return build_once(tmp_path_factory, "fmu_python",
                      lambda folder: build_fmu(folder / "HexaPlatform.fmu", native=False))
