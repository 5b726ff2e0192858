"""The single-sample step in compiled code: the C step library, built with the host's C compiler.

The library is every C file of ``hexamodel/step/csrc/`` compiled into one shared object:
``hexastep.c`` (one sample of the legs), and the whole FMU step over it: validation of the
parameters, the causal derivative estimator, the motion cueing (washout, tilt coordination,
safety layer, cues) and ``hexa_model`` (``hexa_model.h``, what the standalone FMUs and the
pythonfmu slave call). :mod:`hexamodel.step.compiled` binds the cueing and model functions.

:class:`hexamodel.step.StepModel` does one sample in plain Python floats, about 20 µs of
interpreter work; the same mathematics in C takes about 1 µs, and calling it through
:mod:`ctypes` about as much again. The library is a plain shared object with a C interface (no
Python C API), so one build serves every Python version on the machine it was built for.

Nothing here is needed: without a C compiler, or where the library was built for another
machine, :func:`hexamodel.step.reference.step_model` uses the Python path, and it uses the
compiled one only after checking it against the batched core. Library users get the compiled
library without doing anything: :func:`shared_kernel` compiles it once into a per-user cache
and loads it (``HEXAMODEL_NO_NATIVE=1`` turns that off). The FMU build compiles the library
into the FMU's copy of this package (:func:`hexamodel.fmi.build.build_fmu`), where
:func:`load_kernel` finds it.
"""

from __future__ import annotations

import ctypes
import os
import threading
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexamodel._compiled.build import (  # the build machinery, shared with the batch core
    CFLAGS,
    NO_NATIVE_ENV,
    SOURCE_DIR,
    KernelError,
    build_key,
    build_request,
    cache_dir,
    cached_build,
    compile_kernel,
    find_compiler,
    kernel_filename,
    sources,
)
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD
from hexamodel.step.contract import (
    CONSTANT_COUNT,
    INPUTS,
    LAYOUT,
    OUTPUTS,
    StepResult,
    pack_constants,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hexamodel.model.platform import Platform

__all__ = ["CFLAGS", "KERNEL_SOURCE", "NO_NATIVE_ENV", "SOURCE_DIR", "KernelError",
           "NativeStepModel", "StepKernel", "build_key", "cache_dir", "compile_kernel",
           "default_kernel_path", "find_compiler", "kernel_filename", "load_kernel",
           "shared_kernel", "sources"]

#: The one-sample kernel's C source (``hexastep_evaluate``).
KERNEL_SOURCE = SOURCE_DIR / "hexastep.c"


def default_kernel_path() -> Path:
    """Where :func:`load_kernel` looks by default: beside this module."""
    return Path(__file__).with_name(kernel_filename())


class StepKernel:
    """A loaded ``hexastep`` library (see :func:`load_kernel`).

    Attributes
    ----------
    path : Path
        The library file.
    library : ctypes.CDLL
        The loaded library.
    complete : bool
        Whether it has the whole step (``hexa_model_*``, ``hexa_cueing_*``), which
        :mod:`hexamodel.step.compiled` needs, besides ``hexastep_evaluate``.
    """

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)
        try:
            self._library = ctypes.CDLL(str(self.path))
            evaluate = self._library.hexastep_evaluate
            constants, layout = self._library.hexastep_constants, self._library.hexastep_layout
        except (OSError, AttributeError) as error:
            raise KernelError(f"cannot load the compiled step {self.path}: {error}") from error
        constants.restype = layout.restype = ctypes.c_int
        constants.argtypes = layout.argtypes = []
        if (constants(), layout()) != (CONSTANT_COUNT, LAYOUT):
            raise KernelError(f"the compiled step {self.path} has another layout "
                              f"({constants()} constants, layout {layout()}; expected "
                              f"{CONSTANT_COUNT}, {LAYOUT}): rebuild it")
        evaluate.restype = ctypes.c_int
        evaluate.argtypes = [ctypes.c_void_p] * 3
        #: ``evaluate(constants, state, out)`` on addresses of float64 buffers.
        self.evaluate = evaluate
        self.library = self._library
        self.complete = all(hasattr(self._library, name) for name in (
            "hexa_model_size", "hexa_model_init", "hexa_model_step", "hexa_cueing_setup",
            "hexa_cueing_run"))


def load_kernel(path: str | os.PathLike | None = None) -> StepKernel:
    """Load the compiled step from ``path`` (default: :func:`default_kernel_path`).

    Raises
    ------
    KernelError
        If the file is missing, is not a library for this machine, or has another layout.
    """
    path = default_kernel_path() if path is None else Path(path)
    if not path.is_file():
        raise KernelError(f"no compiled step at {path}")
    return StepKernel(path)


_shared_lock = threading.Lock()
_shared: dict[str, StepKernel | None] = {}


def shared_kernel() -> StepKernel | None:
    """The complete compiled step library for this process, built once per user and machine.

    The first call compiles the library into :func:`cache_dir` (unless a build of the same
    sources and flags is there already) and loads it; later calls return the same object.
    Parallel processes do not race: each compiles into a file of its own and renames it into
    place (atomic), so a reader sees a whole library or none.

    Returns
    -------
    StepKernel or None
        None, never an exception, where there is no C compiler, the build or the load fails,
        or the environment variable ``HEXAMODEL_NO_NATIVE`` is 1: callers then use numpy or
        plain Python.
    """
    request = build_request()
    if request is None:
        return None
    key, compiler = request
    with _shared_lock:
        if key not in _shared:
            _shared[key] = _build_shared(key, compiler)
        return _shared[key]


def _build_shared(key: str, compiler: list[str]) -> StepKernel | None:
    try:
        target = cached_build(key, compiler)
        try:
            kernel = StepKernel(target)
            if kernel.complete:
                return kernel
        except KernelError:
            pass  # damaged: built again below, then renamed over it
        kernel = StepKernel(cached_build(key, compiler, fresh=True))
        return kernel if kernel.complete else None
    except (OSError, ValueError):
        return None


class NativeStepModel:
    """:class:`hexamodel.step.python_kernel.StepModel`, evaluated by the compiled kernel.

    Parameters
    ----------
    platform : Platform
    kernel : StepKernel
    singularity_threshold : float
        Condition number above which ``limits_ok`` is false.

    Notes
    -----
    Same interface and results as :class:`~hexamodel.step.StepModel` (the tests compare both
    with the core to 1e-12); holds its own buffers, so it serves one caller at a time.
    """

    def __init__(self, platform: Platform, kernel: StepKernel,
                 singularity_threshold: float = SINGULARITY_THRESHOLD) -> None:
        self.platform = platform
        self.kernel = kernel
        self._constants = np.array(pack_constants(platform, singularity_threshold))
        if self._constants.shape != (CONSTANT_COUNT,):
            raise ValueError(f"packed constants have shape {self._constants.shape}, the kernel "
                             f"takes {CONSTANT_COUNT}")
        # The state's last entry is the height added to z: the neutral height for a pose
        # relative to neutral, 0 for an absolute pose.
        self._relative_state = np.zeros(len(INPUTS) + 1)
        self._relative_state[18] = platform.neutral_pose[2]
        self._absolute_state = np.zeros(len(INPUTS) + 1)
        self._out = np.zeros(len(OUTPUTS))
        self._addresses = tuple(buffer.ctypes.data for buffer in (
            self._constants, self._relative_state, self._absolute_state, self._out))

    def evaluate_relative(self, relative_pose: Sequence[float], rate: Sequence[float],
                          acceleration: Sequence[float]) -> StepResult:
        """See :meth:`hexamodel.step.python_kernel.StepModel.evaluate_relative`."""
        out = [0.0] * len(OUTPUTS)
        ok = self.evaluate_relative_into(out, relative_pose, rate, acceleration)
        return StepResult.from_slots(out, ok)

    def evaluate(self, pose: Sequence[float], rate: Sequence[float],
                 acceleration: Sequence[float]) -> StepResult:
        """See :meth:`hexamodel.step.python_kernel.StepModel.evaluate`."""
        constants, _, state, out = self._addresses
        _check_lengths(pose, rate, acceleration)
        self._absolute_state[:18] = (*pose, *rate, *acceleration)
        ok = self.kernel.evaluate(constants, state, out) == 1
        return StepResult.from_slots(self._out.tolist(), ok)

    def evaluate_relative_into(self, out: list, relative_pose: Sequence[float],
                               rate: Sequence[float], acceleration: Sequence[float]) -> bool:
        """See :meth:`hexamodel.step.python_kernel.StepModel.evaluate_relative_into`."""
        constants, state, _, result = self._addresses
        if not len(relative_pose) == len(rate) == len(acceleration) == 6:
            _check_lengths(relative_pose, rate, acceleration)
        self._relative_state[:18] = (*relative_pose, *rate, *acceleration)
        ok = self.kernel.evaluate(constants, state, result) == 1
        out[0:len(OUTPUTS)] = self._out.tolist()
        return ok


def _check_lengths(pose, rate, acceleration) -> None:
    for name, values in (("pose", pose), ("rate", rate), ("acceleration", acceleration)):
        if len(values) != 6:
            raise ValueError(f"{name} must have 6 components, got {len(values)}")
