"""What pyproject.toml cannot say: the packages, with ``fmu_src/`` (the FMUs' own sources, at
the repository root) mapped into the package as ``hexamodel.fmu_src``, so that a wheel carries
them (:mod:`hexamodel.fmi.sources` finds them in either place). Everything else is in
pyproject.toml."""

from setuptools import find_packages, setup

FOLDERS = {package: f"{root}/{package.replace('.', '/')}"
           for root in ("src", "gui") for package in find_packages(root)}
FOLDERS["hexamodel.fmu_src"] = "fmu_src"

setup(packages=list(FOLDERS), package_dir=FOLDERS)
