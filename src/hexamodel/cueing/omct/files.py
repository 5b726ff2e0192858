"""The OMCT's data files: input amplitudes and fidelity regions per test and frequency (CSV,
the shipped ones in ``hexamodel/cueing/data``), read and written."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources
from os import PathLike

import numpy as np

from hexamodel import _validate
from hexamodel.cueing.omct.definition import FREQUENCIES, TESTS


def _data(name: str):
    return resources.files("hexamodel.cueing").joinpath("data", name)


def _rows(path, known: tuple[str, ...],
          required: tuple[str, ...]) -> tuple[str, list[dict[str, str]]]:
    """The rows of ``path`` by column, its header checked as the trajectory and flight files'
    are (``FILE: header (line L): ...``): columns from ``known``, each once, all of
    ``required`` (a misspelt column was read as empty: a region or amplitude silently
    dropped)."""
    if path is None:
        raise ValueError("no file")
    try:
        text = path.read_text(encoding="utf-8") if hasattr(path, "read_text") else open(
            path, encoding="utf-8").read()
    except OSError as error:
        raise OSError(f"{path}: {error.strerror or error}") from None
    numbered = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
                if line.strip() and not line.startswith("#")]
    if not numbered:
        raise ValueError(f"{path}: no header (the header needs {', '.join(required)})")
    header_line, first = numbered[0]
    columns = [column.strip() for column in next(csv.reader([first]))]
    _validate.header_columns(f"{path}: header (line {header_line})", columns, known, required)
    return str(path), list(csv.DictReader([line for _, line in numbered]))


def _index(name: str, row: dict[str, str], number: int) -> tuple[int, int]:
    try:
        test, k = int(row["test"]), int(row["k"])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{name}: row {number}: 'test' and 'k' must be integers") from None
    if not 1 <= test <= len(TESTS) or not 0 <= k < len(FREQUENCIES):
        raise ValueError(f"{name}: row {number}: no test {test} at frequency index {k}")
    return test - 1, k


def _number(name: str, row: dict[str, str], column: str, number: int) -> float:
    try:
        return _validate.finite(column, float(row[column]))
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{name}: row {number}: column {column!r} must be a number, got "
                         f"{row.get(column)!r}") from None


def read_amplitudes(path: str | PathLike | None = None) -> np.ndarray:
    """Input amplitudes (10, 12) from a CSV ``test, k, omega_rad_s, amplitude[, unit]``
    (``#`` lines are comments; every test and frequency once; rad or m/s²). Default: the
    shipped table (``hexamodel/cueing/data/omct_amplitudes.csv``, see its header)."""
    name, rows = _rows(_data("omct_amplitudes.csv") if path is None else path,
                       known=("test", "k", "omega_rad_s", "amplitude", "unit"),
                       required=("test", "k", "amplitude"))
    table = np.full((len(TESTS), len(FREQUENCIES)), np.nan)
    for number, row in enumerate(rows, start=1):
        i, k = _index(name, row, number)
        value = _number(name, row, "amplitude", number)
        if value <= 0:
            raise ValueError(f"{name}: row {number}: amplitude must be positive, got {value}")
        table[i, k] = value
    missing = np.argwhere(np.isnan(table))
    if missing.size:
        i, k = missing[0]
        raise ValueError(f"{name}: no amplitude for test {i + 1} at frequency index {k}")
    return table


@dataclass(frozen=True)
class OmctRegions:
    """Fidelity regions per test and frequency (NaN where none is given).

    Attributes
    ----------
    gain_min, gain_max, phase_min_deg, phase_max_deg : (10, 12)
    source : str
        Where the numbers come from (the file's ``# source:`` line).
    """

    gain_min: np.ndarray
    gain_max: np.ndarray
    phase_min_deg: np.ndarray
    phase_max_deg: np.ndarray
    source: str = ""

    def defined(self) -> bool:
        return bool(np.any(np.isfinite(self.gain_min) | np.isfinite(self.gain_max)
                           | np.isfinite(self.phase_min_deg) | np.isfinite(self.phase_max_deg)))


def read_regions(path: str | PathLike | None = None) -> OmctRegions:
    """Fidelity regions from a CSV ``test, k, gain_min, gain_max, phase_min_deg,
    phase_max_deg`` (empty cells: no bound). Default: the shipped file, which holds none
    (no published numbers could be obtained; see its header)."""
    columns = ("gain_min", "gain_max", "phase_min_deg", "phase_max_deg")
    name, rows = _rows(_data("omct_regions.csv") if path is None else path,
                       known=("test", "k", *columns), required=("test", "k"))
    source_path = _data("omct_regions.csv") if path is None else path
    text = (source_path.read_text(encoding="utf-8") if hasattr(source_path, "read_text")
            else open(source_path, encoding="utf-8").read())
    source = " ".join(line.split(":", 1)[1].strip() for line in text.splitlines()
                      if line.lower().startswith("# source:"))
    tables = {c: np.full((len(TESTS), len(FREQUENCIES)), np.nan) for c in columns}
    for number, row in enumerate(rows, start=1):
        i, k = _index(name, row, number)
        for column in columns:
            if (row.get(column) or "").strip():
                tables[column][i, k] = _number(name, row, column, number)
    return OmctRegions(*(tables[c] for c in columns), source=source)


#: The header of an amplitude file written by :func:`write_amplitudes` (before its notes).
AMPLITUDE_RULE = """\
# OMCT input amplitudes per test and frequency index k (omega = 10**(0.2 k - 1) rad/s):
# rad for the angle inputs (tests 1-3, 7, 8), m/s^2 for the specific-force inputs (4-6, 9, 10).
#
# source: NOT the ICAO table. ICAO Doc 9625 ed. 4 Attachment F (and Hosman & Advani,
# Aeronautical Journal 2016) give the standard's amplitudes; this project could not obtain
# them (docs/omct.md, "Where the data came from"). These numbers follow hexamodel's own rule,
# computed by hexamodel.cueing.omct.derive_amplitudes:
#   largest amplitude, at most 10 deg (angles) or 2 m/s^2 (forces), at which the safety layer
#   does not act in the commanded chain (log bisection, 8 halvings of the ratio), times 0.5,
#   rounded down to two significant digits.
# The tilt coordination's own limits (angle, rate) are not part of the rule: where they act,
# the OMCT reports the point as limited and its distortion.
"""


def write_amplitudes(path: str | PathLike, table: np.ndarray, note: str = "") -> None:
    """Write an amplitude table (10, 12) as :func:`read_amplitudes` reads it, with
    :data:`AMPLITUDE_RULE` and ``note`` (comment lines) as its header."""
    table = np.asarray(table, dtype=float)
    if table.shape != (len(TESTS), len(FREQUENCIES)):
        raise ValueError(f"table must have shape (10, 12), got {table.shape}")
    lines = [AMPLITUDE_RULE.rstrip("\n")]
    lines += [f"# {line}" for line in note.splitlines()]
    lines.append("test,k,omega_rad_s,amplitude,unit")
    for i, test in enumerate(TESTS):
        for k, omega in enumerate(FREQUENCIES):
            lines.append(f"{test.number},{k},{omega:.4f},{table[i, k]:.6g},{test.input_unit}")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")
