"""The batch core's compiled path: ctypes bindings of the C step library's ``hexa_batch_*``.

The numpy core (:mod:`hexamodel.kinematics`, :mod:`hexamodel.dynamics`, the perception
filters) is the reference; each public function there takes ``compiled`` (None: the compiled
path where the library builds, else numpy; True: the compiled path or :class:`KernelError`;
False: numpy) and hands its validated, broadcast arrays to the functions here, which loop over
the batch in C (``step/csrc/hexa_batch.c``: one call per batch, the same arithmetic as numpy's
in the same order). The library is compiled on first use into the per-user cache
(:mod:`hexamodel._compiled.build`); ``import hexamodel`` compiles nothing. Where it cannot be built
(no C compiler), numpy runs, with one :class:`CompiledCoreWarning` per process.
``HEXAMODEL_NO_NATIVE=1`` turns every compiled path off; ``HEXAMODEL_NO_NATIVE_CORE=1`` only
the batch core's (the single-sample step and :class:`~hexamodel.cueing.MotionCueing` keep
theirs), e.g. to measure what the compiled core buys.

Where numpy's answer for a sample depends on the rest of the batch or on LAPACK's handling of
an exactly singular matrix or a non-finite SVD, the C functions report it and the caller
redoes the call in numpy (:class:`Refused`), so that both paths fail the same way.
"""

from __future__ import annotations

import ctypes
import os
import threading
import warnings
import weakref

import numpy as np

from hexamodel._compiled.build import KernelError, native_disabled, shared_library_path

#: Set to 1 to run the batch core in numpy (the single-sample step keeps its compiled path).
NO_NATIVE_CORE_ENV = "HEXAMODEL_NO_NATIVE_CORE"
#: Entries of :func:`platform_constants` (``HB_CONSTANTS`` of ``hexa_batch.h``).
CONSTANT_COUNT = 98


class CompiledCoreWarning(UserWarning):
    """The compiled batch core cannot be built here: the numpy core runs (warned once)."""


class Refused(Exception):
    """The C path met a sample whose numpy semantics it does not reproduce: run numpy."""


_DOUBLE = ctypes.c_double
_SIZE = ctypes.c_size_t
_POINTER = ctypes.c_void_p
_SIGNATURES = (
    ("hexa_batch_constants", ctypes.c_int, []),
    ("hexa_batch_legs", None, [_POINTER, _SIZE] + [_POINTER] * 6),
    ("hexa_batch_jacobian", None, [_POINTER, _SIZE, _POINTER, ctypes.c_int, _POINTER]),
    ("hexa_batch_joint_angles", None, [_POINTER, _SIZE] + [_POINTER] * 5),
    ("hexa_batch_condition", _SIZE, [_POINTER, _SIZE, _POINTER, _DOUBLE, _POINTER]),
    ("hexa_batch_determinant", _SIZE, [_POINTER, _SIZE, _POINTER, _POINTER]),
    ("hexa_batch_inverse_dynamics", _SIZE, [_POINTER, _SIZE] + [_POINTER] * 3
     + [ctypes.c_int] * 2 + [_POINTER]),
    ("hexa_batch_simulate", _SIZE, [_POINTER, _SIZE] + [_POINTER] * 3 + [_DOUBLE]
     + [_POINTER] * 15),
    ("hexa_batch_pose_accelerations", _SIZE, [_POINTER, _SIZE] + [_POINTER] * 3
     + [ctypes.c_int] * 2 + [_POINTER]),
    ("hexa_batch_forward_kinematics", _SIZE, [_POINTER, _SIZE, _POINTER, _POINTER, _DOUBLE,
                                              ctypes.c_int, _DOUBLE, ctypes.c_int]
     + [_POINTER] * 4),
    ("hexa_batch_servo_step", _SIZE, [_POINTER, _SIZE] + [_POINTER] * 3 + [ctypes.c_int] * 2
     + [_DOUBLE, ctypes.c_int] + [_POINTER] * 3),
    ("hexa_batch_filter", None, [_POINTER] * 4 + [_DOUBLE, _POINTER, _SIZE, _POINTER,
                                                  _POINTER]),
    ("hexa_batch_clearance", None, [_POINTER, _SIZE, _POINTER, ctypes.c_int, _POINTER,
                                    _POINTER]),
    ("hexa_batch_reachability", None, [_POINTER, _SIZE, _POINTER, _POINTER, ctypes.c_int]
     + [_POINTER] * 3),
)

_lock = threading.Lock()
_loaded: dict[str, ctypes.CDLL | None] = {}
_by_environment: dict[tuple, ctypes.CDLL | None] = {}
_warned = False


def _load() -> ctypes.CDLL | None:
    # Finding the build hashes the sources (about a millisecond): once per process for each
    # environment that chooses the compiler and the cache.
    environment = tuple(os.environ.get(name) for name in ("CC", "PATH", "XDG_CACHE_HOME"))
    if environment not in _by_environment:
        _by_environment[environment] = _find()
    return _by_environment[environment]


def _find() -> ctypes.CDLL | None:
    path = shared_library_path()
    if path is None:
        return None
    key = str(path)
    with _lock:
        if key not in _loaded:
            try:
                library = ctypes.CDLL(key)
                for name, restype, argtypes in _SIGNATURES:
                    function = getattr(library, name)
                    function.restype, function.argtypes = restype, argtypes
                if library.hexa_batch_constants() != CONSTANT_COUNT:
                    raise AttributeError("another constants layout")
            except (OSError, AttributeError):
                library = None
            _loaded[key] = library
        return _loaded[key]


def disabled() -> bool:
    """True when the environment turns the batch core's compiled path off."""
    return native_disabled() or os.environ.get(NO_NATIVE_CORE_ENV, "").strip() not in ("", "0")


def library(compiled: bool | None = None) -> ctypes.CDLL | None:
    """The loaded library for a call with this ``compiled`` argument, or None for numpy.

    Raises
    ------
    KernelError
        If ``compiled`` is True and the library is not available.
    """
    global _warned
    if compiled is False:
        return None
    if disabled():
        if compiled:
            raise KernelError("compiled=True, but HEXAMODEL_NO_NATIVE or "
                              "HEXAMODEL_NO_NATIVE_CORE turns the compiled core off")
        return None
    loaded = _load()
    if loaded is None:
        if compiled:
            raise KernelError("compiled=True: the C step library cannot be built or loaded "
                              "here (no C compiler, or the build failed)")
        if not _warned:
            _warned = True
            warnings.warn("the compiled core cannot be built here (no C compiler, or the "
                          "build failed): the numpy core runs instead", CompiledCoreWarning,
                          stacklevel=3)
    return loaded


_constants: dict[int, tuple[weakref.ref, np.ndarray]] = {}


def platform_constants(platform) -> np.ndarray:
    """The platform packed for ``hexa_batch_*`` (the ``HB_*`` layout of ``hexa_batch.h``),
    cached per platform object."""
    entry = _constants.get(id(platform))
    if entry is not None and entry[0]() is platform:
        return entry[1]
    payload, legs, actuator = platform.payload, platform.legs, platform.actuator
    packed = np.concatenate([
        np.ravel(platform.base_joints), np.ravel(platform.platform_joints),
        [payload.mass], np.ravel(payload.inertia_tensor),
        [1.0 if np.any(payload.products) else 0.0], platform.payload_com, [platform.gravity],
        [legs.cylinder_mass, legs.cylinder_com, legs.cylinder_inertia, legs.piston_mass,
         legs.piston_com, legs.piston_inertia], [1.0 if legs.is_massless else 0.0],
        [actuator.viscous_friction, actuator.coulomb_friction,
         actuator.coulomb_smoothing_velocity],
        np.ravel(platform.base_joint_axes), np.ravel(platform.platform_joint_axes),
        [platform.geometry.platform_scale]]).astype(float)
    if packed.shape != (CONSTANT_COUNT,):
        raise ValueError(f"packed {packed.size} constants, the library takes {CONSTANT_COUNT}")
    packed.setflags(write=False)
    if len(_constants) > 64:
        _constants.clear()
    _constants[id(platform)] = (weakref.ref(platform), packed)
    return packed


def _flat(*arrays: np.ndarray) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """Broadcast (..., 6) arrays to one shape: the leading shape and C-contiguous (n, 6)."""
    arrays = np.broadcast_arrays(*arrays)
    shape = arrays[0].shape[:-1]
    return shape, [np.ascontiguousarray(a, dtype=float).reshape(-1, 6) for a in arrays]


def _address(array: np.ndarray | None) -> int | None:
    return None if array is None else array.ctypes.data


def legs(lib, platform, pose, rate=None, acceleration=None, *, lengths=True, speeds=False,
         accelerations=False) -> list[np.ndarray]:
    """Leg lengths, speeds and accelerations wanted, each (..., 6)."""
    given = [a for a in (pose, rate, acceleration) if a is not None]
    shape, flat = _flat(*given)
    pose = flat[0]
    rate = flat[1] if rate is not None else None
    acceleration = flat[-1] if acceleration is not None else None
    n = pose.shape[0]
    outs = [np.empty((n, 6)) if wanted else None
            for wanted in (lengths, speeds, accelerations)]
    lib.hexa_batch_legs(platform_constants(platform).ctypes.data, n, pose.ctypes.data,
                        _address(rate), _address(acceleration), *map(_address, outs))
    return [out.reshape(shape + (6,)) for out in outs if out is not None]


def jacobian(lib, platform, pose, twist: bool) -> np.ndarray:
    """The pose or twist Jacobian, (..., 6, 6)."""
    shape, (pose,) = _flat(pose)
    out = np.empty((pose.shape[0], 6, 6))
    lib.hexa_batch_jacobian(platform_constants(platform).ctypes.data, pose.shape[0],
                            pose.ctypes.data, int(twist), out.ctypes.data)
    return out.reshape(shape + (6, 6))


def joint_angles(lib, platform, pose) -> list[np.ndarray]:
    """Base and platform joint angles and their cosines, (..., 6) each."""
    shape, (pose,) = _flat(pose)
    outs = [np.empty((pose.shape[0], 6)) for _ in range(4)]
    lib.hexa_batch_joint_angles(platform_constants(platform).ctypes.data, pose.shape[0],
                                pose.ctypes.data, *map(_address, outs))
    return [out.reshape(shape + (6,)) for out in outs]


def condition(lib, platform, pose, scale: float) -> np.ndarray:
    """Condition numbers (...,); :class:`Refused` for a non-finite Jacobian."""
    shape, (pose,) = _flat(pose)
    out = np.empty(pose.shape[0])
    if lib.hexa_batch_condition(platform_constants(platform).ctypes.data, pose.shape[0],
                                pose.ctypes.data, float(scale), out.ctypes.data):
        raise Refused
    return out.reshape(shape)


def determinant(lib, platform, pose) -> np.ndarray:
    """``det`` of the twist Jacobian (...,); :class:`Refused` for a non-finite Jacobian."""
    shape, (pose,) = _flat(pose)
    out = np.empty(pose.shape[0])
    if lib.hexa_batch_determinant(platform_constants(platform).ctypes.data, pose.shape[0],
                                  pose.ctypes.data, out.ctypes.data):
        raise Refused
    return out.reshape(shape)


def inverse_dynamics(lib, platform, pose, rate, acceleration, legs: bool,
                     friction: bool) -> np.ndarray:
    """Actuator forces (..., 6); :class:`Refused` for an exactly singular Jacobian."""
    shape, (pose, rate, acceleration) = _flat(pose, rate, acceleration)
    out = np.empty_like(pose)
    if lib.hexa_batch_inverse_dynamics(platform_constants(platform).ctypes.data,
                                       pose.shape[0], pose.ctypes.data, rate.ctypes.data,
                                       acceleration.ctypes.data, int(legs), int(friction),
                                       out.ctypes.data):
        raise Refused
    return out.reshape(shape + (6,))


def simulate(lib, platform, pose, rate, acceleration, scale: float,
             outs: list[np.ndarray], limits: np.ndarray | None = None,
             flags: list[np.ndarray] | None = None) -> None:
    """Into ``outs`` (C-contiguous, T rows each): lengths, speeds, accelerations, forces
    (T, 6), condition (T,), joint angles and cosines (T, 6; the cosines may be None: not
    written) of a trajectory's (T, 6) poses and derivatives; with ``limits`` (7 floats: min
    and max length, max speed, max force, max condition, the joints' cosine limits), the
    limit rule into ``flags`` (bool, C-contiguous: stroke, speed, force, joint (T, 6),
    singular (T,)), as :func:`hexamodel.step.contract.within_limits`; :class:`Refused` as
    inverse_dynamics and condition."""
    _, (pose, rate, acceleration) = _flat(pose, rate, acceleration)
    checks = [None] * 5 if limits is None else flags
    if lib.hexa_batch_simulate(platform_constants(platform).ctypes.data, pose.shape[0],
                               pose.ctypes.data, rate.ctypes.data, acceleration.ctypes.data,
                               float(scale), *map(_address, outs), _address(limits),
                               *map(_address, checks)):
        raise Refused


def pose_accelerations(lib, platform, pose, rate, forces, legs: bool,
                       friction: bool) -> np.ndarray:
    """``q''`` (..., 6); :class:`Refused` for an exactly singular mass matrix."""
    shape, (pose, rate, forces) = _flat(pose, rate, forces)
    out = np.empty_like(pose)
    if lib.hexa_batch_pose_accelerations(platform_constants(platform).ctypes.data,
                                         pose.shape[0], pose.ctypes.data, rate.ctypes.data,
                                         forces.ctypes.data, int(legs), int(friction),
                                         out.ctypes.data):
        raise Refused
    return out.reshape(shape + (6,))


def forward_kinematics(lib, platform, lengths, guess, tolerance: float, max_iterations: int,
                       max_angle_step: float, continuation: bool):
    """Flat (n, 6) lengths and guesses: pose, converged, iterations, residual (flat);
    :class:`Refused` where a Newton step met an exactly singular Jacobian."""
    lengths = np.ascontiguousarray(lengths, dtype=float)
    guess = np.ascontiguousarray(guess, dtype=float)
    n = lengths.shape[0]
    pose = np.empty((n, 6))
    converged = np.empty(n, dtype=np.intc)
    iterations = np.empty(n, dtype=f"i{ctypes.sizeof(ctypes.c_long)}")   # C long
    residual = np.empty(n)
    if lib.hexa_batch_forward_kinematics(platform_constants(platform).ctypes.data, n,
                                         lengths.ctypes.data, guess.ctypes.data,
                                         float(tolerance), int(max_iterations),
                                         float(max_angle_step), int(bool(continuation)),
                                         pose.ctypes.data, converged.ctypes.data,
                                         iterations.ctypes.data, residual.ctypes.data):
        raise Refused
    return pose, converged.astype(bool), iterations.astype(int), residual


def servo_step(lib, platform, reference_lengths: np.ndarray, reference_speeds: np.ndarray,
               servo: tuple[float, float, bool], legs: bool, friction: bool, dt: float,
               method: int, pose: np.ndarray, rate: np.ndarray, forces: np.ndarray) -> None:
    """One step of N runs under the leg servo, in place on C-contiguous (N, 6) ``pose``,
    ``rate`` and ``forces`` (the servo's forces at the start); the reference's leg lengths and
    speeds at t, t + dt/2, t + dt: (3, N, 6), C-contiguous (:func:`legs` of the reference's
    poses and rates). :class:`Refused` for an exactly singular matrix."""
    gains = np.array([servo[0], servo[1], 1.0 if servo[2] else 0.0])
    if lib.hexa_batch_servo_step(platform_constants(platform).ctypes.data, pose.shape[0],
                                 reference_lengths.ctypes.data, reference_speeds.ctypes.data,
                                 gains.ctypes.data, int(legs), int(friction), float(dt),
                                 int(method), pose.ctypes.data, rate.ctypes.data,
                                 forces.ctypes.data):
        raise Refused


def _pairs(pairs) -> np.ndarray:
    return np.ascontiguousarray(pairs, dtype=np.intc).reshape(-1, 2)


def clearance(lib, platform, pose: np.ndarray, pairs) -> np.ndarray:
    """The smallest distance between the axes of the leg ``pairs`` (k, 2) at each of the
    (N, 6) poses: (N,) [m]."""
    pose = np.ascontiguousarray(pose, dtype=float).reshape(-1, 6)
    pairs = _pairs(pairs)
    out = np.empty(pose.shape[0])
    lib.hexa_batch_clearance(platform_constants(platform).ctypes.data, pose.shape[0],
                             pose.ctypes.data, pairs.shape[0], pairs.ctypes.data,
                             out.ctypes.data)
    return out


def reachability(lib, platform, pose: np.ndarray, limits, pairs) -> tuple[np.ndarray,
                                                                         np.ndarray]:
    """Within stroke and reachable, (N,) bool each, of (N, 6) poses; ``limits``: low, high,
    the joints' cosine limits (base, platform), joints and interference checked (0/1),
    diameter (``hexa_batch_reachability``)."""
    pose = np.ascontiguousarray(pose, dtype=float).reshape(-1, 6)
    pairs = _pairs(pairs)
    limits = np.ascontiguousarray(limits, dtype=float)
    stroke, reachable = (np.empty(pose.shape[0], dtype=np.uint8) for _ in range(2))
    lib.hexa_batch_reachability(platform_constants(platform).ctypes.data, pose.shape[0],
                                pose.ctypes.data, limits.ctypes.data, pairs.shape[0],
                                pairs.ctypes.data, stroke.ctypes.data, reachable.ctypes.data)
    return stroke.view(bool), reachable.view(bool)


def second_order_filter(lib, phi, gamma0, gamma1, output, direct: float, state,
                        u: np.ndarray) -> np.ndarray:
    """The perception filters' loop over (T, 3) inputs from ``state`` (2, 3): (T, 3)."""
    arrays = [np.ascontiguousarray(a, dtype=float) for a in (phi, gamma0, gamma1, output,
                                                            state, u)]
    y = np.empty_like(arrays[-1])
    lib.hexa_batch_filter(arrays[0].ctypes.data, arrays[1].ctypes.data, arrays[2].ctypes.data,
                          arrays[3].ctypes.data, float(direct), arrays[4].ctypes.data,
                          arrays[5].shape[0], arrays[5].ctypes.data, y.ctypes.data)
    return y
