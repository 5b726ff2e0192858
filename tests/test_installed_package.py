"""``pip install .`` (not editable) is enough: the FMU builds and the demo runs outside the
checkout, from the installed package alone (the slave ships as package data). The wheel
carries the FMUs' own sources (``fmu_src/``, mapped into the package as
``hexamodel/fmu_src``). One wheel is built, looked into, and installed into one venv that
every test here uses (a wheel build and an install are the slow part)."""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmu_support import require_compiler

ROOT = Path(__file__).resolve().parents[1]


#: What a build of the package reads from the checkout (pyproject.toml and setup.py, the
#: packages and fmu_src/ mapped into them, the readme and licence); the rest (tests, docs,
#: caches, a venv) stays out of the copy.
BUILD_INPUTS = ("pyproject.toml", "setup.py", "README.md", "LICENSE", "src", "gui", "fmu_src")


def outer_site_packages() -> list[str]:
    """The site-packages of the interpreter running the tests: a venv's own (and, with
    --system-site-packages, the base's after it), or the system's."""
    return [path for path in site.getsitepackages() if Path(path).is_dir()]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel of a copy of this checkout's build inputs (``pip wheel --no-deps``;
    setuptools isolated): the copy keeps the build's build/ and egg-info out of the checkout
    and shows that nothing else is read."""
    base = tmp_path_factory.mktemp("wheel")
    source = base / "source"
    source.mkdir()
    for name in BUILD_INPUTS:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, source / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.egg-info", "_hexastep-*"))
        else:
            shutil.copy2(ROOT / name, source / name)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w",
                    str(base / "dist"), str(source)], check=True, timeout=600,
                   capture_output=True,
                   env={**without_pythonpath(), "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    (built,) = (base / "dist").glob("hexamodel-*.whl")
    return built


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A venv holding hexamodel installed, not editable, from :func:`wheel`; its
    dependencies are those of the interpreter running the tests.

    The venv sees them through a ``.pth`` file naming that interpreter's site-packages: from
    inside a venv, ``--system-site-packages`` would give the *base* interpreter's instead,
    which need not have them. Its own site-packages come first, so ``hexamodel`` is the
    installed copy, never the checkout's editable install (whose ``.pth`` hooks are in the
    named folders but not run: only a site folder's own ``.pth`` files are)."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    venv = tmp_path_factory.mktemp("installed") / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    own = subprocess.run([str(python), "-c", "import site; print(site.getsitepackages()[0])"],
                         capture_output=True, text=True, check=True).stdout.strip()
    (Path(own) / "outer-site-packages.pth").write_text(
        "".join(f"{path}\n" for path in outer_site_packages()), encoding="utf-8")
    # The dependencies are the machine's.
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)],
                   check=True, timeout=600,
                   env={**without_pythonpath(), "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    return venv


def without_pythonpath() -> dict[str, str]:
    """The environment less ``PYTHONPATH`` (which would put a checkout first)."""
    return {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}


def run(venv: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(venv / "bin" / "hexamodel"), *args], cwd=cwd,
                          env=without_pythonpath(), capture_output=True, text=True, timeout=600)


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


def test_the_installed_package_is_not_the_checkout(installed, tmp_path):
    out = subprocess.run([str(installed / "bin" / "python"), "-c",
                          "import hexamodel, hexamodel.fmi.sources as s; "
                          "print(hexamodel.__file__); print(s.FMU_SOURCE_DIR)"], cwd=tmp_path,
                         env=without_pythonpath(), capture_output=True, text=True,
                         check=True).stdout.splitlines()
    package, fmu_sources = map(Path, out)
    assert package.is_relative_to(installed) and not package.is_relative_to(ROOT)
    assert fmu_sources == package.parent / "fmu_src"  # the FMUs' sources: the package's own


def test_build_fmu_and_the_demo_from_the_installed_package(installed, tmp_path):
    """``hexamodel build-fmu`` builds the FMUs from the installed package's sources, and
    ``hexamodel demo`` runs the standalone C FMU it built (in the demo's folder and newer
    than the package: not built twice; the demo's build when one is missing or stale is
    tests/test_demo.py's, from the same builder)."""
    require_compiler()
    # linux64 only: a win64 build compiles the same package sources with mingw (tested from
    # the checkout, tests/test_standalone_hosts.py), about 8 CPU-s more here; the pythonfmu
    # FMU without the compiled step (--no-native: what is checked is what it bundles, the
    # step's C sources are the wheel's, test_the_wheel_holds_the_fmu_sources), 7 CPU-s less
    completed = run(installed, tmp_path, "build-fmu", "--out", "fmus", "--platform", "linux64",
                    "--no-native")
    assert completed.returncode == 0, completed.stderr
    fmu = tmp_path / "fmus" / "HexaPlatform.fmu"
    names = zipfile.ZipFile(fmu).namelist()
    assert "resources/HexaPlatform.py" in names
    assert "resources/hexamodel/step/contract.py" in names
    assert not any("/fmu_src/" in name for name in names)  # the slave once, at the top
    for name, own in (("HexaPlatformC.fmu", "fmi2.c"), ("HexaPlatformC3.fmu", "fmi3.c")):
        sources = [n for n in zipfile.ZipFile(tmp_path / "fmus" / name).namelist()
                   if n.startswith("sources/")]  # the standalone C FMUs too
        assert {"sources/hexa_model.c", "sources/hexa_fmu.c", f"sources/{own}"} <= set(
            sources), name

    built = (tmp_path / "fmus" / "HexaPlatformC.fmu").stat().st_mtime_ns
    completed = run(installed, tmp_path, "demo", "--output", "fmus")
    assert completed.returncode == 0, completed.stderr
    assert "peak" in completed.stdout.lower()
    assert "HexaPlatformC.fmu (the standalone C FMU" in completed.stdout
    assert (tmp_path / "fmus" / "HexaPlatformC.fmu").stat().st_mtime_ns == built
    for name in ("demo_results.csv", "demo_plot.png"):
        assert (tmp_path / "fmus" / name).is_file(), name


def test_the_installed_gui_carries_its_tuned_washout(installed, tmp_path):
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    code = ("from hexamodel_gui import tuned; from hexamodel import Platform; "
            "s = tuned.shipped(); print(tuned.SHIPPED); "
            "assert s.differences(Platform.default()) == []")
    done = subprocess.run([str(installed / "bin" / "python"), "-c", code], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()).is_relative_to(installed)


def test_the_installed_omct_package_reads_its_shipped_tables(installed, tmp_path):
    """The OMCT is a package (hexamodel.cueing.omct) whose data stay in hexamodel/cueing/data:
    the installed copy finds both of its shipped tables there."""
    code = ("import hexamodel.cueing.omct as omct, numpy as np; "
            "a = omct.read_amplitudes(); r = omct.read_regions(); "
            "assert a.shape == (10, 12) and np.all(a > 0) and r.source; "
            "print(omct.__file__); print(omct.files.__file__)")
    done = subprocess.run([str(installed / "bin" / "python"), "-c", code], cwd=tmp_path,
                          env=without_pythonpath(), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert all(Path(line).is_relative_to(installed) for line in done.stdout.split())
