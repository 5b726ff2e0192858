"""Builds the test session needs once, shared by pytest-xdist's workers.

Each worker has its own session, so a session-scoped fixture would build once per worker.
:func:`build_once` builds into the run's common temporary folder (the parent of the workers'
own) under a file lock: the first worker builds, the others wait for it and reuse the result.
Without xdist it is a plain build into the session's temporary folder.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any


def run_folder(tmp_path_factory) -> Path:
    """The temporary folder of the whole run: shared by the workers under xdist."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def build_once(tmp_path_factory, name: str, build: Callable[[Path], Any]) -> Any:
    """``build(folder)`` run once per test run, its result (a path, or a dict of paths by
    name) returned to every worker.

    A build that raises is not recorded: the next worker tries again (and reports its own
    error)."""
    root = run_folder(tmp_path_factory)
    folder = root / f"shared-{name}"
    record = root / f"shared-{name}.json"
    with open(root / f"shared-{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if record.is_file():
            return _decode(json.loads(record.read_text()))
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir()
        result = build(folder)
        record.write_text(json.dumps(_encode(result)))
        return result


def _encode(value: Any) -> Any:
    if isinstance(value, Path):
        return {"path": str(value)}
    if isinstance(value, dict):
        return {"dict": {key: _encode(item) for key, item in value.items()}}
    raise TypeError(f"build_once: a path or a dict of paths, not {type(value).__name__}")


def _decode(value: dict) -> Any:
    if "path" in value:
        return Path(value["path"])
    return {key: _decode(item) for key, item in value["dict"].items()}
