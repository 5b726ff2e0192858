"""Building and caching the C step library, for every layer that calls it.

The library is every C file of ``hexamodel/step/csrc/`` compiled into one plain shared
object (no Python C API): the single-sample step (:mod:`hexamodel.step.native` binds it)
and the batch entry points of the core (:mod:`hexamodel._compiled.batch`). This module holds
what both need: the compiler, the flags, the per-user cache. It imports nothing of the core, so the
lowest layers (kinematics, dynamics) may use it; it compiles nothing until called.
"""

from __future__ import annotations

import hashlib
import os
import platform as host_platform
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

#: The C step library's folder (package data): every ``*.c`` there goes into the library.
SOURCE_DIR = Path(__file__).resolve().parent.parent / "step" / "csrc"
#: Set to 1 to keep every compiled path from compiling or loading anything.
NO_NATIVE_ENV = "HEXAMODEL_NO_NATIVE"
#: Compiler flags: optimised and position independent, with IEEE arithmetic enforced after
#: whatever ``$CC`` carries: no fast-math (the limit check relies on NaN comparing false) and
#: no fused multiply-adds (results as the Python step's and numpy's, on any machine).
CFLAGS = ("-O3", "-std=c99", "-fPIC", "-shared", "-fno-fast-math", "-ffp-contract=off")


class KernelError(OSError):
    """The compiled step cannot be built or loaded (the message says why)."""


def kernel_filename() -> str:
    """The library's file name for this machine, e.g. ``_hexastep-linux-x86_64.so``."""
    suffix = {"win32": ".dll", "darwin": ".dylib"}.get(sys.platform, ".so")
    return f"_hexastep-{sys.platform}-{host_platform.machine().lower()}{suffix}"


def find_compiler() -> list[str] | None:
    """The C compiler command: ``$CC`` if set, else the first of cc, gcc, clang on the PATH."""
    configured = os.environ.get("CC", "").strip()
    if configured:
        return shlex.split(configured)
    for name in ("cc", "gcc", "clang"):
        found = shutil.which(name)
        if found:
            return [found]
    return None


def sources() -> list[Path]:
    """The C files compiled into the library (every ``*.c`` of :data:`SOURCE_DIR`)."""
    return sorted(SOURCE_DIR.glob("*.c"))


def compile_kernel(dest_dir: str | os.PathLike, compiler: Sequence[str] | None = None,
                   filename: str | None = None) -> Path:
    """Compile the C step library (:func:`sources`) into ``dest_dir`` as :func:`kernel_filename`.

    Parameters
    ----------
    dest_dir : path
        An existing folder.
    compiler : sequence of str, optional
        The compiler command (default: :func:`find_compiler`).
    filename : str, optional
        The library's file name (default: :func:`kernel_filename`).

    Returns
    -------
    Path
        The library written.

    Raises
    ------
    KernelError
        If there is no compiler or it fails (the message holds its output).
    """
    command = list(compiler) if compiler is not None else find_compiler()
    if not command:
        raise KernelError("no C compiler found (set CC, or install cc, gcc or clang)")
    target = Path(dest_dir) / (filename or kernel_filename())
    try:
        done = subprocess.run([*command, *CFLAGS, f"-I{SOURCE_DIR}", "-o", str(target),
                               *map(str, sources()), "-lm"],
                              capture_output=True, text=True, timeout=300, check=False)
    except (OSError, subprocess.SubprocessError) as error:
        raise KernelError(f"cannot run the C compiler {command[0]}: {error}") from error
    if done.returncode != 0 or not target.is_file():
        raise KernelError(f"compiling the C step library failed (exit {done.returncode}): "
                          f"{(done.stderr or done.stdout).strip()}")
    return target


def cache_dir() -> Path:
    """Where the shared builds are kept: ``$XDG_CACHE_HOME/hexamodel`` (default
    ``~/.cache/hexamodel``), one sub-folder per build (a hash of the sources and flags)."""
    base = os.environ.get("XDG_CACHE_HOME", "").strip()
    return (Path(base) if base else Path.home() / ".cache") / "hexamodel"


def build_key(compiler: Sequence[str]) -> str:
    """A hash of everything the library depends on: the sources and headers, the compiler
    command and flags, the machine."""
    digest = hashlib.sha256()
    for path in sorted([*SOURCE_DIR.glob("*.c"), *SOURCE_DIR.glob("*.h")]):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update(repr((list(compiler), CFLAGS, kernel_filename())).encode())
    return digest.hexdigest()[:20]


def native_disabled() -> bool:
    """True when ``HEXAMODEL_NO_NATIVE`` is set (to anything but 0)."""
    return os.environ.get(NO_NATIVE_ENV, "").strip() not in ("", "0")


def cached_build(key: str, compiler: list[str], fresh: bool = False) -> Path:
    """The library of build ``key`` in :func:`cache_dir`, compiled there if it is missing
    (or ``fresh``: compiled again and renamed over a damaged one).

    Parallel processes do not race: each compiles into a file of its own and renames it into
    place (atomic), so a reader sees a whole library or none.

    Raises
    ------
    KernelError, OSError
        If it cannot be built.
    """
    folder = cache_dir() / key
    target = folder / kernel_filename()
    if target.is_file() and not fresh:
        return target
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="build-", dir=folder) as temp:
        built = compile_kernel(temp, compiler)
        os.replace(built, target)
    return target


_lock = threading.Lock()
_paths: dict[str, Path | None] = {}


def build_request() -> tuple[str, list[str]] | None:
    """The library's cache key and the compiler to build it with, or None where
    ``HEXAMODEL_NO_NATIVE`` is set, there is no C compiler or the sources cannot be read:
    what both the step kernel and the batch core check before they build."""
    if native_disabled():
        return None
    compiler = find_compiler()
    if not compiler:
        return None
    try:
        return build_key(compiler), compiler
    except OSError:
        return None


def shared_library_path() -> Path | None:
    """The cached library for this process (built once per user and machine), or None where
    ``HEXAMODEL_NO_NATIVE`` is set, there is no C compiler or the build fails."""
    request = build_request()
    if request is None:
        return None
    key, compiler = request
    with _lock:
        if key not in _paths:
            try:
                _paths[key] = cached_build(key, compiler)
            except (OSError, ValueError):
                _paths[key] = None
        return _paths[key]
