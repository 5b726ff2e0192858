"""FMU test support: the slave class without building, the FMU built once per session, and
subprocess helpers (the fixtures are imported by conftest.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FMU_SRC = ROOT / "fmu_src"


def checkout_env() -> dict[str, str]:
    """Environment for subprocesses: this checkout's src first on PYTHONPATH."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT / "src"), str(FMU_SRC), *filter(None, [env.get("PYTHONPATH")])]
    )
    return env


def run_script(path: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run a Python script in a fresh interpreter (an FMU crash cannot take pytest down)."""
    return subprocess.run([sys.executable, str(path), *args], env=checkout_env(),
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def slave_class():
    pytest.importorskip("pythonfmu")
    if str(FMU_SRC) not in sys.path:
        sys.path.insert(0, str(FMU_SRC))
    from HexaPlatform import HexaPlatform

    return HexaPlatform


@pytest.fixture(scope="session")
def built_fmu(tmp_path_factory) -> Path:
    """HexaPlatform.fmu built from this checkout into a temporary folder."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from hexamodel.fmu_build import build_fmu

    return build_fmu(tmp_path_factory.mktemp("fmu") / "HexaPlatform.fmu", root=ROOT)


@pytest.fixture(scope="session")
def python_step_fmu(tmp_path_factory) -> Path:
    """HexaPlatform.fmu built without the compiled step: it steps in Python on any host."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from hexamodel.fmu_build import build_fmu

    return build_fmu(tmp_path_factory.mktemp("fmu_python") / "HexaPlatform.fmu", root=ROOT,
                     native=False)
