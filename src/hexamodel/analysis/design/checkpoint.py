"""The run's checkpoint as plain data, written after every generation and read back for
``--resume`` (JSON and an ``.npz`` loaded with ``allow_pickle=False``: no pickle)."""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel.analysis.design.problem import DesignEvaluation
from hexamodel.errors import CheckpointMismatch

if TYPE_CHECKING:
    from hexamodel.analysis.design.problem import DesignProblem


#: The checkpoint's head (JSON: the run's fingerprint, its objectives' names, generation
#: sizes and the evaluations' array file, ``checkpoint-GGGG.npz``, with its SHA-256); plain
#: data, no pickle, so resuming a folder someone else sent runs no code of theirs.
CHECKPOINT = "checkpoint.json"
CHECKPOINT_FORMAT = "hexamodel design checkpoint 1"


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_checkpoint(path: Path, fingerprint: list[Any], sizes: Sequence[int],
                     start: DesignEvaluation, archive: Sequence[DesignEvaluation],
                     objectives: Sequence[str]) -> None:
    """Write the evaluations (an ``.npz``) and then the head naming it (JSON), each by a
    rename, so a run stopped at any moment leaves a whole pair; older array files go.
    ``objectives`` (the problem's names) are in the head, so that a resume with others is
    refused naming them (the fingerprint, a hash, cannot say what differs)."""
    arrays_name = f"checkpoint-{len(sizes):04d}.npz"
    arrays = path.with_name(arrays_name)
    partial = path.with_name(f".{arrays_name}.tmp")
    n = start.x.size
    with open(partial, "wb") as stream:
        np.savez(stream,
                 x=np.array([e.x for e in archive], dtype=float).reshape(-1, n),
                 objectives=np.array([e.objectives for e in archive], dtype=float)
                 .reshape(len(archive), start.objectives.size),
                 constraints=np.array([e.constraints for e in archive], dtype=float)
                 .reshape(len(archive), start.constraints.size),
                 feasible=np.array([e.feasible for e in archive], dtype=bool),
                 start_x=start.x.astype(float), start_objectives=start.objectives.astype(float),
                 start_constraints=start.constraints.astype(float))
    os.replace(partial, arrays)
    head = {"format": CHECKPOINT_FORMAT, "fingerprint": fingerprint,
            "objectives": [str(name) for name in objectives],
            "generation_sizes": [int(size) for size in sizes], "arrays": arrays_name,
            "arrays_sha256": _sha256(arrays), "errors": [e.error for e in archive],
            "start": {"feasible": start.feasible, "error": start.error}}
    partial = path.with_name(f".{path.name}.tmp")
    partial.write_text(json.dumps(head, indent=1) + "\n", encoding="utf-8")
    os.replace(partial, path)
    for old in path.parent.glob("checkpoint-*.npz"):
        if old.name != arrays_name:
            old.unlink()


def _check_run(path: Path, saved: list[Any], given: list[Any]) -> None:
    """Refuse a checkpoint whose run fingerprint ``[problem, population, seed]`` is not the
    one given (:class:`~hexamodel.errors.CheckpointMismatch`): for the same problem naming
    the population, the seed or both, whichever differ, with both values; else "problem,
    population or seed" (a problem's fingerprint is a hash, which cannot say what differs)."""
    if saved == given:
        return
    if len(saved) == len(given) == 3 and saved[0] == given[0]:
        raise CheckpointMismatch.of_options(path, ("population", "seed"), saved[1:], given[1:],
                                            "problem, population or seed")
    raise CheckpointMismatch(path, "problem, population or seed")


def read_checkpoint(path: Path, problem: DesignProblem, fingerprint: list[Any] | None = None
                    ) -> tuple[list[Any], list[int], DesignEvaluation, list[DesignEvaluation]]:
    """The fingerprint, generation sizes, start and evaluations a checkpoint holds, read as
    data only (JSON, and an ``.npz`` loaded with ``allow_pickle=False``); ``ValueError``
    naming the file and what is wrong for anything else, and
    :class:`~hexamodel.errors.CheckpointMismatch`, before its arrays are read, for a run of
    other objectives than ``problem``'s (``differs`` ``"objectives"``, the saved and the given
    names; a checkpoint written before the head named them: their shapes are checked) or,
    with ``fingerprint`` (``[problem, population, seed]``), of another run
    (:func:`_check_run`)."""
    def refuse(file: Path, why: str) -> ValueError:
        return ValueError(f"resume: {file} is not a design checkpoint: {why}")

    try:
        head = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise refuse(path, f"it does not parse as JSON ({error})") from None
    keys = {"format": str, "fingerprint": list, "generation_sizes": list, "arrays": str,
            "arrays_sha256": str, "errors": list, "start": dict}
    if not isinstance(head, dict):
        raise refuse(path, "not a JSON object")
    for key, kind in keys.items():
        if not isinstance(head.get(key), kind):
            raise refuse(path, f"{key!r} is missing or not a {kind.__name__}")
    if head["format"] != CHECKPOINT_FORMAT:
        raise refuse(path, f"format {head['format']!r}, expected {CHECKPOINT_FORMAT!r}")
    if "objectives" in head:
        saved = head["objectives"]
        if not (isinstance(saved, list) and all(isinstance(name, str) for name in saved)):
            raise refuse(path, "'objectives' must be a list of names")
        if tuple(saved) != tuple(problem.objectives):
            raise CheckpointMismatch(path, "objectives", tuple(saved), tuple(problem.objectives))
    if fingerprint is not None:
        _check_run(path, head["fingerprint"], fingerprint)
    sizes, errors, start_head = head["generation_sizes"], head["errors"], head["start"]
    if not all(type(size) is int and size > 0 for size in sizes):
        raise refuse(path, "'generation_sizes' must be positive integers")
    if not all(isinstance(error, str) for error in errors) or len(errors) != sum(sizes):
        raise refuse(path, f"'errors' must be {sum(sizes)} strings, one per evaluation")
    if not (isinstance(start_head.get("feasible"), bool)
            and isinstance(start_head.get("error"), str)):
        raise refuse(path, "'start' must hold 'feasible' (true/false) and 'error' (a string)")
    name = head["arrays"]
    if Path(name).name != name or not name.endswith(".npz"):
        raise refuse(path, f"'arrays' must name an .npz file beside it, got {name!r}")
    arrays_path = path.with_name(name)
    if not arrays_path.is_file():
        raise refuse(path, f"its arrays file {arrays_path} is missing")
    if _sha256(arrays_path) != head["arrays_sha256"]:
        raise refuse(arrays_path, f"its SHA-256 is not the one {path.name} records")
    count, n = sum(sizes), len(problem.variables)
    m, k = len(problem.objectives), len(problem.constraint_names)
    shapes = {"x": (float, (count, n)), "objectives": (float, (count, m)),
              "constraints": (float, (count, k)), "feasible": (bool, (count,)),
              "start_x": (float, (n,)), "start_objectives": (float, (m,)),
              "start_constraints": (float, (k,))}
    try:  # a pickle is refused by allow_pickle=False, an object array when it is read
        loaded = np.load(arrays_path, allow_pickle=False)
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise ValueError("a single array, not an .npz archive")
        with loaded as npz:
            arrays = {key: npz[key] for key in npz.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        why = ("it holds pickled data or an object array, which is never loaded"
               if "pickle" in str(error) else f"it is not an .npz of plain arrays ({error})")
        raise refuse(arrays_path, why) from None
    if set(arrays) != set(shapes):
        raise refuse(arrays_path, f"it holds {sorted(arrays)}, expected {sorted(shapes)}")
    for key, (kind, shape) in shapes.items():
        if arrays[key].dtype != np.dtype(kind) or arrays[key].shape != shape:
            raise refuse(arrays_path, f"{key!r} is {arrays[key].dtype} {arrays[key].shape}, "
                                      f"expected {np.dtype(kind)} {shape}")
    start = DesignEvaluation(arrays["start_x"], arrays["start_objectives"],
                             arrays["start_constraints"], start_head["feasible"],
                             start_head["error"])
    archive = [DesignEvaluation(x, f, g, bool(ok), error) for x, f, g, ok, error in zip(
        arrays["x"], arrays["objectives"], arrays["constraints"], arrays["feasible"], errors,
        strict=True)]
    return head["fingerprint"], sizes, start, archive
