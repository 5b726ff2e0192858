"""Reading and checking the numeric CSV files of :mod:`hexamodel.io` (trajectories, aircraft
motion), with their errors in one style.

Every refusal names the file, then where: ``FILE: header (line L): reason`` for the header,
``FILE: row N (line L), column 'C': reason`` for a cell (data rows count from 1; lines count
from 1 with the header and skipped lines included), ``FILE: reason`` for the file as a whole.
Blank lines and lines starting with ``#`` are skipped; a byte-order mark is ignored.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hexamodel import _validate


@dataclass(frozen=True)
class Table:
    """A file's header, its data as numbers (one row per data row) and their line numbers."""

    path: Path
    columns: list[str]
    values: np.ndarray
    lines: list[int]

    def column(self, name: str) -> np.ndarray:
        return self.values[:, self.columns.index(name)]

    def where(self, row: int, column: str | None = None) -> str:
        """``FILE: row N (line L)[, column 'C']`` of data row ``row`` (from 1)."""
        place = f"{self.path}: row {row} (line {self.lines[row - 1]})"
        return place if column is None else f"{place}, column {column!r}"


def read_table(path: Path, known: Sequence[str], required: Sequence[str],
               groups: Sequence[Sequence[str]] = (), known_text: str | None = None) -> Table:
    """Read ``path``: a header of columns from ``known`` (each once, all of ``required``, each
    of ``groups`` complete or absent), then rows of finite numbers, one per header column.

    ``known_text`` is how a message lists the known columns (default: all of them).
    """
    header_line, columns, rows, lines = _read_cells(path, required)
    header = f"{path}: header (line {header_line})"
    _validate.header_columns(header, columns, known, required, known_text)
    for group in groups:
        present = [column for column in group if column in columns]
        if present and len(present) < len(group):
            missing = next(column for column in group if column not in columns)
            raise ValueError(f"{header}: missing column {missing!r}: give all of "
                             f"{', '.join(group)} or none")
    table = Table(path, columns, np.empty((0, len(columns))), lines)
    for row, cells in enumerate(rows, start=1):
        if len(cells) != len(columns):
            first = (f"first missing: {columns[len(cells)]!r}" if len(cells) < len(columns)
                     else "too many")
            raise ValueError(f"{table.where(row)}: {len(cells)} values for {len(columns)} "
                             f"columns ({first})")
    return Table(path, columns, _to_numbers(table, rows), lines)


def read_header(path: Path) -> tuple[int, list[str]]:
    """The header's line number and its columns (stripped), as :func:`read_table` reads them
    (``ValueError`` for a file that is not text or is empty)."""
    line, columns, _, _ = _read_cells(path, ())
    return line, columns


def _read_cells(path: Path, required: Sequence[str]):
    try:
        # utf-8-sig: a byte-order mark (as spreadsheet programs write) is not part of 't'.
        with path.open(newline="", encoding="utf-8-sig") as handle:
            numbered = [(number, line) for number, line in enumerate(handle, start=1)
                        if line.strip() and not line.lstrip().startswith("#")]
    except UnicodeDecodeError as error:
        raise ValueError(f"{path}: not UTF-8 text (byte {error.start}: {error.reason})"
                         ) from None
    if not numbered:
        raise ValueError(f"{path}: empty file: need a header row {', '.join(required)}")
    records = list(csv.reader(line for _, line in numbered))
    columns = [cell.strip() for cell in records[0]]
    return numbered[0][0], columns, records[1:], [number for number, _ in numbered[1:]]


def _to_numbers(table: Table, rows: list[list[str]]) -> np.ndarray:
    columns = table.columns
    try:
        values = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    except ValueError:
        values = None
    if values is None or not np.all(np.isfinite(values)):
        for row, cells in enumerate(rows, start=1):  # only to name the bad cell
            for column, cell in zip(columns, cells, strict=True):
                try:
                    number = float(cell)
                except ValueError:
                    raise ValueError(f"{table.where(row, column)}: {cell.strip()!r} is not a "
                                     f"number") from None
                if not math.isfinite(number):
                    raise ValueError(f"{table.where(row, column)}: {cell.strip()!r} is not "
                                     f"finite")
    return values


def check_time(table: Table, column: str = "t", minimum_rows: int = 2) -> np.ndarray:
    """The time column, refused unless it has ``minimum_rows`` rows and increases."""
    time = table.column(column)
    steps = np.diff(time)
    if np.any(~(steps > 0)):
        row = int(np.flatnonzero(~(steps > 0))[0]) + 2
        raise ValueError(f"{table.where(row, column)}: time {time[row - 1]:g} s does not "
                         f"increase (previous {time[row - 2]:g} s)")
    if time.size < minimum_rows:
        raise ValueError(f"{table.path}: need at least {minimum_rows} "
                         f"row{'s' if minimum_rows != 1 else ''} of data, got {time.size}")
    return time
