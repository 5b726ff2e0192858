"""``pip install .`` (not editable) is enough: the FMU builds and the demo runs outside the
checkout, from the installed package alone (the slave ships as package data)."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A venv holding hexamodel installed from this checkout, not editable (its dependencies
    from the machine's site-packages)."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    venv = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    python = venv / "bin" / "python"
    # The build runs isolated (pyproject's setuptools), the dependencies are the machine's.
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(ROOT)],
                   check=True, timeout=600,
                   env={**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    return venv


def run(venv: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    return subprocess.run([str(venv / "bin" / "hexamodel"), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def test_the_installed_package_is_not_the_checkout(installed, tmp_path):
    out = subprocess.run([str(installed / "bin" / "python"), "-c",
                          "import hexamodel; print(hexamodel.__file__)"], cwd=tmp_path,
                         capture_output=True, text=True, check=True).stdout.strip()
    assert Path(out).is_relative_to(installed) and not Path(out).is_relative_to(ROOT)


def test_build_fmu_from_the_installed_package(installed, tmp_path):
    completed = run(installed, tmp_path, "build-fmu", "--out", "fmus")
    assert completed.returncode == 0, completed.stderr
    fmu = tmp_path / "fmus" / "HexaPlatform.fmu"
    names = zipfile.ZipFile(fmu).namelist()
    assert "resources/HexaPlatform.py" in names
    assert "resources/hexamodel/step/contract.py" in names
    assert not any("/fmu_src/" in name for name in names)  # the slave once, at the top
    for name in ("HexaPlatformC.fmu", "HexaPlatformC3.fmu"):  # the standalone C FMUs too
        sources = [n for n in zipfile.ZipFile(tmp_path / "fmus" / name).namelist()
                   if n.startswith("sources/")]
        assert "sources/hexa_model.c" in sources and "sources/hexa_fmu.c" in sources


def test_demo_from_the_installed_package(installed, tmp_path):
    completed = run(installed, tmp_path, "demo", "--output", "demo")
    assert completed.returncode == 0, completed.stderr
    assert "peak" in completed.stdout.lower()
    assert "HexaPlatformC.fmu (the standalone C FMU" in completed.stdout
    for name in ("HexaPlatformC.fmu", "demo_results.csv", "demo_plot.png"):
        assert (tmp_path / "demo" / name).is_file(), name


def test_the_installed_gui_carries_its_tuned_washout(installed, tmp_path):
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    code = ("from hexamodel_gui import tuned; from hexamodel import Platform; "
            "s = tuned.shipped(); print(tuned.SHIPPED); "
            "assert s.differences(Platform.default()) == []")
    done = subprocess.run([str(installed / "bin" / "python"), "-c", code], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()).is_relative_to(installed)
