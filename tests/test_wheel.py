"""The wheel carries the FMUs' own sources (``fmu_src/``, mapped into the package as
``hexamodel/fmu_src``): installed from it, not editable, ``hexamodel build-fmu`` builds all
three FMUs outside the checkout."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmu_support import ROOT, require_compiler

#: What a wheel build must not see of a working checkout.
_NOT_SOURCES = shutil.ignore_patterns(".git", "build", "dist", "site", "out", "*.egg-info",
                                      "__pycache__", ".pytest_cache", ".hypothesis",
                                      ".ruff_cache", ".venv", "hexamodel-demo", "*.fmu",
                                      "_hexastep-*")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel of a copy of this checkout (``pip wheel --no-deps``; setuptools isolated)."""
    tree = tmp_path_factory.mktemp("tree") / "hexamodel"
    shutil.copytree(ROOT, tree, ignore=_NOT_SOURCES)
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(out),
                    str(tree)], check=True, timeout=600, capture_output=True,
                   env={**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    (built,) = out.glob("hexamodel-*.whl")
    return built


def test_the_wheel_holds_the_fmu_sources(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"hexamodel/fmu_src/{path.name}" for path in (ROOT / "fmu_src").iterdir()
                if path.suffix in (".c", ".h", ".py")}
    assert {"hexamodel/fmu_src/HexaPlatform.py", "hexamodel/fmu_src/fmi2.c",
            "hexamodel/fmu_src/fmi3.c", "hexamodel/fmu_src/hexa_fmu.c",
            "hexamodel/fmu_src/hexa_fmu.h"} <= expected <= names
    assert "hexamodel/step/csrc/hexa_model.c" in names  # the physics stays in the package
    assert "hexamodel/fmi/sources.py" in names
    assert not any(name.startswith("fmu_src/") for name in names)  # no top-level package


def test_build_fmu_from_the_installed_wheel(wheel, tmp_path):
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    require_compiler()
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                    str(target), str(wheel)], check=True, timeout=300, capture_output=True,
                   env={**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": str(target)}  # the wheel's package, not the checkout
    script = ("import sys, hexamodel.fmi.sources as s; from hexamodel.cli import main; "
              "print(s.FMU_SOURCE_DIR); sys.exit(main(sys.argv[1:]))")
    completed = subprocess.run([sys.executable, "-c", script, "build-fmu", "--out", "fmus",
                                "--platform", "linux64"], cwd=work, env=env,
                               capture_output=True, text=True, timeout=600)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.splitlines()[0] == str(target / "hexamodel" / "fmu_src")
    for name, member in (("HexaPlatform.fmu", "resources/HexaPlatform.py"),
                         ("HexaPlatformC.fmu", "sources/fmi2.c"),
                         ("HexaPlatformC3.fmu", "sources/fmi3.c")):
        names = zipfile.ZipFile(work / "fmus" / name).namelist()
        assert member in names, name
    bundled = zipfile.ZipFile(work / "fmus" / "HexaPlatform.fmu").namelist()
    assert not any("/fmu_src/" in name for name in bundled)  # the slave once, at the top
