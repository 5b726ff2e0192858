"""Exceptions raised by hexamodel."""

from __future__ import annotations

import numpy as np

from hexamodel._validate import and_list, each_with_both


class ConvergenceError(RuntimeError):
    """An iterative solver did not converge for some samples.

    Attributes
    ----------
    failed : numpy.ndarray of int
        Flat indices (into the batch's leading shape, C order) of the samples that failed.
    result : object
        The solver's full result object (for example a :class:`ForwardKinematicsResult`),
        so that a caller can still use the samples that did converge.
    """

    def __init__(self, message: str, failed: np.ndarray, result: object = None):
        super().__init__(message)
        self.failed = np.asarray(failed)
        self.result = result


class UnknownTrajectory(ValueError):
    """A trajectory named neither a built-in manoeuvre nor an existing CSV file.

    Attributes
    ----------
    spec : str
        The name or path as given.
    """

    def __init__(self, spec: str, message: str):
        super().__init__(message)
        self.spec = spec


class AircraftMotionGiven(ValueError):
    """A trajectory file whose header holds aircraft motion's columns (``t, f_x, f_y, f_z, p,
    q, r``: what the washout reads), not a platform trajectory's.

    Attributes
    ----------
    where : str
        The file and its header's line, ``FILE: header (line L)``.
    columns : tuple of str
        The header's columns.
    expected : str
        The columns a trajectory has, in words.
    """

    def __init__(self, where: str, columns, expected: str):
        self.where = where
        self.columns = tuple(columns)
        self.expected = expected
        super().__init__(f"{where}: expected the columns {expected}, got "
                         f"{', '.join(self.columns)}: aircraft motion (read by "
                         f"hexamodel.io.aircraft_files.read_aircraft_motion)")


class CheckpointMismatch(ValueError):
    """A search asked to resume a checkpoint that another run wrote.

    Attributes
    ----------
    path : pathlib.Path
        The checkpoint (a tuning's study, a design's checkpoint file).
    differs : str
        What may differ, in the search's words (``"problem, seed or batch"``), or the
        parameters known to differ (``"objectives"``, ``"seed"``, ``"population and seed"``)
        where ``differences`` says how.
    differences : dict of str to (tuple, tuple)
        Each parameter known to differ, in the search's order: the checkpoint's value and the
        one given (empty where the checkpoint records only a fingerprint).
    saved, given : tuple or None
        Where one parameter is known to differ, its value in the checkpoint and the one given;
        else None (none known, or several: ``differences`` holds them).
    """

    def __init__(self, path, differs: str, saved: tuple | None = None,
                 given: tuple | None = None, *,
                 differences: dict[str, tuple[tuple, tuple]] | None = None):
        from pathlib import Path

        self.path = Path(path)
        if differences is None:
            differences = {} if saved is None else {differs: (tuple(saved), tuple(given))}
        self.differences = {name: (tuple(old), tuple(new))
                            for name, (old, new) in differences.items()}
        self.differs = and_list(list(self.differences)) if self.differences else differs
        if len(self.differences) == 1:
            ((self.saved, self.given),) = self.differences.values()
        else:
            self.saved = self.given = None
        if not self.differences:
            super().__init__(f"resume: {self.path} is of another {differs}")
        else:
            super().__init__(f"resume: {self.path} is of a run with " + each_with_both(
                {name: (str(old), str(new)) for name, (old, new) in self.differences.items()}))

    @classmethod
    def of_options(cls, path, names, saved, given, otherwise: str) -> CheckpointMismatch:
        """The refusal of a run of the same problem with other options: every one of
        ``names`` whose ``saved`` and ``given`` values differ, with both (``otherwise`` as
        ``differs`` where they are all the same)."""
        differences = {name: ((old,), (new,))
                       for name, old, new in zip(names, saved, given, strict=True) if old != new}
        return cls(path, otherwise, differences=differences)


class FmuStepError(RuntimeError):
    """An FMU refused a communication step (``doStep`` returned discard, error or fatal).

    The message names the time and gives what the FMU logged during the step (the first line
    of each error message and, for a traceback, its last line, so that it stays one line; the
    full text is in ``messages``).

    Attributes
    ----------
    time : float
        The step's communication point ``t`` [s].
    status : int
        The FMI status ``doStep`` returned (2 discard, 3 error, 4 fatal).
    messages : list of (status, category, message)
        Everything the FMU logged in the session, up to and including the failed step.

    Parameters
    ----------
    errors : list of str
        The logged messages the exception's text quotes (those of the failed step).
    """

    def __init__(self, time: float, status: int, messages: list, errors: list[str]):
        self.time = float(time)
        self.status = int(status)
        self.messages = list(messages)
        names = {1: "warning", 2: "discard", 3: "error", 4: "fatal"}
        detail = "; ".join(_one_line(message) for message in errors
                           if message.strip()) or "the FMU logged no error message"
        super().__init__(f"the FMU refused the step at t = {self.time:g} s "
                         f"(status {names.get(self.status, self.status)}): {detail}")


def _one_line(message: str) -> str:
    """A logged message's first line, and its last (a traceback's exception) if it has more."""
    lines = [line.strip() for line in message.strip().splitlines() if line.strip()]
    return lines[0] if len(lines) == 1 else f"{lines[0]} ... {lines[-1]}"
