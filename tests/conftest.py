"""Shared fixtures and strategies."""

from __future__ import annotations

import gc
import os

import numpy as np
import pytest
from dask_support import dask_client  # noqa: F401 - a module's Dask cluster
from fmu_support import built_fmu, python_step_fmu, slave_class  # noqa: F401 - FMU fixtures (tests/fmu_support.py)
from hypothesis import strategies as st
from shared_builds import build_once
from standalone_support import standalone_fmus  # noqa: F401 - the standalone C FMUs, built once

from hexamodel import Platform


def pytest_configure(config):
    """With ``PYTHONDONTWRITEBYTECODE`` set (some sandboxes and CI images set it), every
    process the suite starts (the xdist workers, each ``python -m hexamodel``, each Dask
    worker) would compile this checkout's modules from source again, about 0.1 s of CPU each.
    The processes the run starts write and reuse bytecode as Python does by default instead
    (``__pycache__`` folders beside the sources, ignored by git and by the FMU and wheel
    builds). A ``PYTHONPYCACHEPREFIX`` folder would not do: bytecode is then read from that
    folder alone, so every installed package would be compiled again into it."""
    if not hasattr(config, "workerinput"):
        os.environ.pop("PYTHONDONTWRITEBYTECODE", None)


def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist (``--dist loadgroup``, pyproject.toml), the tests of a module that
    share a module-scoped fixture (a Dask cluster, flights, a build) run on one worker, so
    the fixture is made once, not once per worker. Session-scoped builds are shared across
    the workers by tests/shared_builds.py."""
    for item in items:
        definitions = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
        if any(defs and defs[-1].scope == "module" for defs in definitions.values()):
            item.add_marker(pytest.mark.xdist_group(f"module:{item.module.__name__}"))
    # A module's Dask cluster (dask_support.py) lives from the first test that asks for it
    # to the module's end: those tests run last in their module, so that the cluster does
    # not idle through the module's other tests (an idle cluster burns CPU).
    first = {}
    for number, item in enumerate(items):
        first.setdefault(getattr(item, "module", None), number)
    order = {id(item): number for number, item in enumerate(items)}
    items.sort(key=lambda item: (first[getattr(item, "module", None)],
                                 "dask_client" in getattr(item, "fixturenames", ()),
                                 order[id(item)]))
    # xdist hands out the groups first (largest first), then single tests in this order: the
    # docs pages' runs, the longest single tests (10-60 s each), go first, so that neither
    # worker starts one when the other has nothing left.
    items.sort(key=lambda item: not item.nodeid.startswith(PAGE_RUNS))


def pytest_collection_finish(session):
    """What the collection imported and made (modules, classes, functions, the tests: none
    of it garbage) is moved out of the garbage collector's sight (``gc.freeze``): every full
    collection, Python's own now and then and the GUI tests' one per window, then looks
    only at what was made since (45 to 90 ms less each in these processes)."""
    gc.collect()
    gc.freeze()


#: The docs examples' page runs (tests/test_docs_examples.py), ordered first.
PAGE_RUNS = "tests/test_docs_examples.py::test_the_examples_of_the_page_run["


@pytest.fixture(scope="session")
def step_library(tmp_path_factory):
    """The C step library compiled from this checkout's sources (``native.compile_kernel``)
    once per test run, shared by the xdist workers (tests/shared_builds.py): the modules
    that test the compiled step load it (each its own ``StepKernel``) instead of compiling
    it again each. A missing compiler skips, or fails on CI."""
    from fmu_support import require_compiler

    from hexamodel.step import native

    require_compiler()
    return build_once(tmp_path_factory, "step-library", native.compile_kernel)


@pytest.fixture(scope="session")
def platform() -> Platform:
    """The default platform in the seed's model (massless legs, no friction)."""
    return Platform.default().seed_model()


@pytest.fixture(scope="session")
def offset_platform() -> Platform:
    """The seed-model default platform with its centre of mass off every axis."""
    return Platform.default().seed_model().replace(
        **{"payload.com_x": 0.15, "payload.com_y": -0.1, "payload.com_z": 0.9,
           "payload.Ixx": 1200.0, "payload.Iyy": 1700.0, "payload.Izz": 2100.0}
    )


#: The principal frame of :func:`tilted_platform`'s payload: Rz(25°) Ry(-15°) Rx(10°) of the
#: platform axes, and its principal moments (kg m²) along those axes.
TILT_ANGLES = np.radians([10.0, -15.0, 25.0])
PRINCIPAL_MOMENTS = np.array([1200.0, 1700.0, 2100.0])


def payload_tensor(payload) -> np.ndarray:
    """The inertia tensor of the engineering convention, written out for the tests:
    ``[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]``, ``Ixy = ∫ x y dm``."""
    p = payload
    return np.array([[p.Ixx, -p.Ixy, -p.Ixz], [-p.Ixy, p.Iyy, -p.Iyz],
                     [-p.Ixz, -p.Iyz, p.Izz]])


def tilted_inertia(principal, angles) -> dict[str, float]:
    """Moments and products (dotted names) of ``diag(principal)`` in axes rotated by
    ``zyx_rotation(angles)``: ``I = Q diag Q^T``, ``Ixy = -I[0, 1]`` and so on."""
    Q = zyx_rotation(angles)
    tensor = Q @ np.diag(principal) @ Q.T
    return {"payload.Ixx": tensor[0, 0], "payload.Iyy": tensor[1, 1],
            "payload.Izz": tensor[2, 2], "payload.Ixy": -tensor[0, 1],
            "payload.Ixz": -tensor[0, 2], "payload.Iyz": -tensor[1, 2]}


@pytest.fixture(scope="session")
def tilted_platform() -> Platform:
    """The offset platform with its payload's principal axes tilted from the platform's
    (products of inertia of a few hundred kg m²)."""
    return Platform.default().seed_model().replace(
        **{"payload.com_x": 0.15, "payload.com_y": -0.1, "payload.com_z": 0.9,
           **tilted_inertia(PRINCIPAL_MOMENTS, TILT_ANGLES)})


def relative_poses(translation: float = 0.2, rotation: float = 0.25):
    """Hypothesis strategy: poses relative to neutral well inside the default workspace."""
    bound = [translation] * 3 + [rotation] * 3
    return st.tuples(*[st.floats(-b, b, allow_nan=False) for b in bound]).map(np.array)


def random_states(rng: np.random.Generator, n: int, platform: Platform):
    """Poses, rates and accelerations of a batch of random states, each (n, 6)."""
    pose = platform.neutral_pose + rng.uniform(-1, 1, (n, 6)) * [0.2, 0.2, 0.15, 0.2, 0.2, 0.3]
    rate = rng.normal(0, 1, (n, 6)) * [0.4, 0.4, 0.3, 0.5, 0.5, 0.5]
    acceleration = rng.normal(0, 1, (n, 6)) * [3, 3, 3, 4, 4, 4]
    return pose, rate, acceleration


def elementary_rotation(axis: int, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about axis 0 (x), 1 (y) or 2 (z), written out for the tests."""
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i] = R[j, j] = c
    R[i, j], R[j, i] = -s, s
    return R


def zyx_rotation(angles) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` from elementary rotations, independent of the library."""
    return (elementary_rotation(2, angles[2]) @ elementary_rotation(1, angles[1])
            @ elementary_rotation(0, angles[0]))
