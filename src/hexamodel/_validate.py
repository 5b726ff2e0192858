"""Small checks shared by the parameter dataclasses; each names the parameter it refuses.
A data file's header checked against the columns it may have (:func:`header_columns`), for
every CSV reader of the core. And the reports' counts with their nouns (:func:`plural`) and
lists in words (:func:`and_list`, :func:`each_with_both`)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name`` if it is not finite.

    Text and Booleans are refused rather than converted (a ``mass = "1500"`` or ``true`` in a
    file is a mistake, not a number).
    """
    if isinstance(value, bool | np.bool_ | str | bytes):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {number}")
    return number


def positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` if it is not finite and > 0."""
    number = finite(name, value)
    if number <= 0.0:
        raise ValueError(f"{name} must be positive, got {number}")
    return number


def non_negative(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` if it is not finite and >= 0."""
    number = finite(name, value)
    if number < 0.0:
        raise ValueError(f"{name} must not be negative, got {number}")
    return number


def store_floats(instance: Any, names: dict[str, str]) -> None:
    """Check and store fields of a frozen dataclass as finite floats.

    Parameters
    ----------
    instance : dataclass instance
    names : dict
        Field name -> the parameter's public (dotted) name used in error messages.
    """
    for field, public in names.items():
        object.__setattr__(instance, field, finite(public, getattr(instance, field)))


def plural(count: int, word: str, many: str | None = None) -> str:
    """``1 flight``, ``2 flights`` (``many``: the plural where it is not ``word + 's'``): the
    reports' counts (the command line's too)."""
    return f"{count} {word if count == 1 else (many or word + 's')}"


def and_list(items: list[str]) -> str:
    """``"a"``, ``"a and b"``, ``"a, b and c"``."""
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


def each_with_both(values: dict[str, tuple[str, str]]) -> str:
    """Parameters with their saved and given values, in words: ``"seed 5, not 6"``;
    ``"population 6, not 8, and seed 5, not 6"`` (each value's comma stays its own)."""
    parts = [f"{name} {old}, not {new}" for name, (old, new) in values.items()]
    return parts[0] if len(parts) == 1 else f"{', '.join(parts[:-1])}, and {parts[-1]}"


def header_columns(where: str, columns: list[str], known, required,
                   known_text: str | None = None) -> None:
    """``ValueError`` starting with ``where`` (``FILE: header (line L)``) unless every one
    of ``columns`` is one of ``known``, none appears twice, and all of ``required`` are
    there; ``known_text`` is how the message lists the known columns (default: all)."""
    listed = known_text or ", ".join(known)
    for column in columns:
        if column not in known:
            raise ValueError(f"{where}: unknown column {column!r}; known: {listed}")
        if columns.count(column) > 1:
            raise ValueError(f"{where}: column {column!r} appears twice")
    for column in required:
        if column not in columns:
            raise ValueError(f"{where}: missing column {column!r} (the header needs "
                             f"{', '.join(required)})")
