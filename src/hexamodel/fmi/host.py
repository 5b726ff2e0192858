"""Drive HexaPlatform.fmu through FMPy along a trajectory, one communication step per sample.

Used by ``hexamodel demo`` and the tests. FMPy is imported only when a run starts (it is the
``fmu`` extra), so ``import hexamodel`` never loads it.

Each row of the result belongs to one trajectory sample: its pose (and, with
``exact_derivatives``, its rate and acceleration) is set at time ``t_k``, ``doStep(t_k, h)``
runs, and the outputs read then are stored under ``t_k`` (FMPy's own ``simulate_fmu`` would
label them ``t_k + h``).

A step the FMU refuses raises :class:`~hexamodel.errors.FmuStepError`, naming the time and
quoting what the FMU logged (logging is switched on for every category, so the slave's
messages reach the host).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.errors import FmuStepError
from hexamodel.step.contract import INPUTS, OUTPUTS, SLOTS, STATUS

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform
    from hexamodel.trajectories.trajectory import Trajectory



@dataclass
class FmuRun:
    """What a co-simulation of the FMU returned (time first).

    Attributes
    ----------
    time : (T,)
        Input sample times [s] (every sample: a refused step raises).
    lengths, velocities, forces : (T, 6)
        Leg outputs [m, m/s, N].
    condition : (T,)
    limits_ok : (T,) bool
    violations : (T,) int
    messages : list of (status, category, message)
        What the FMU logged.
    """

    time: np.ndarray
    lengths: np.ndarray
    velocities: np.ndarray
    forces: np.ndarray
    condition: np.ndarray
    limits_ok: np.ndarray
    violations: np.ndarray
    messages: list = field(default_factory=list)

    def to_simulation_result(self, trajectory: Trajectory, platform: Platform):
        """The run as a :class:`~hexamodel.analysis.simulation.SimulationResult` of ``trajectory``
        (leg accelerations, which the FMU does not output, are NaN), for the summary, CSV and
        plot the library makes of its own simulations."""
        from hexamodel.analysis.simulation import SimulationResult

        if len(self.time) != len(trajectory):
            raise ValueError(f"the run has {len(self.time)} samples, the trajectory "
                             f"{len(trajectory)}")
        return SimulationResult.from_legs(platform, trajectory, self.lengths, self.velocities,
                                          np.full_like(self.lengths, np.nan), self.forces,
                                          self.condition)


class FmuSession:
    """One initialised HexaPlatform instance in this process, through FMPy's ``FMU2Slave``.

    Parameters
    ----------
    fmu : path
        The ``.fmu`` file.
    start_values : dict, optional
        Parameter name -> value, set before initialisation.
    instance_name : str
    start_time : float
        [s]: the first ``doStep`` must start here (FMI's calling rules; the FMUs refuse
        another).

    Notes
    -----
    Logging is on (``loggingOn`` at instantiation, and every category through
    ``setDebugLogging``): what the FMU logs is collected in ``messages`` as
    ``(status, category, message)``.
    """

    def __init__(self, fmu: str | Path, start_values: dict | None = None,
                 instance_name: str = "platform", start_time: float = 0.0) -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (
            FMU2Slave,
            defaultCallbacks,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )

        self.messages: list[tuple[int, str, str]] = []
        self.model_description = read_model_description(str(fmu))
        self._unzipped = extract(str(fmu))
        self.references = {v.name: v.valueReference
                           for v in self.model_description.modelVariables}
        types = {v.name: v.type for v in self.model_description.modelVariables}

        def log(environment, instance, status, category, message):
            # A slave may pass NULL for the category (or the message): ctypes gives None.
            self.messages.append((int(status), (category or b"").decode(errors="replace"),
                                  (message or b"").decode(errors="replace")))

        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = fmi2CallbackLoggerTYPE(log)
        self._callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self._callbacks.freeMemory = defaultCallbacks.freeMemory
        self.fmu = FMU2Slave(guid=self.model_description.guid, unzipDirectory=self._unzipped,
                             modelIdentifier=self.model_description.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        unknown = sorted(set(start_values or {}) - set(self.references))
        if unknown:
            raise ValueError(f"the FMU has no variable(s) {', '.join(unknown)}")
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=True)
        try:
            self.fmu.setDebugLogging(True, [])  # no categories named: all of them
            self.fmu.setupExperiment(startTime=float(start_time))
            self.fmu.enterInitializationMode()
            for name, value in (start_values or {}).items():
                if types[name] == "Boolean":
                    self.fmu.setBoolean([self.references[name]], [bool(value)])
                elif types[name] == "Integer":
                    self.fmu.setInteger([self.references[name]], [int(value)])
                else:
                    self.fmu.setReal([self.references[name]], [float(value)])
            self.fmu.exitInitializationMode()
        except Exception:
            self.fmu.freeInstance()
            shutil.rmtree(self._unzipped, ignore_errors=True)
            raise

    def refs(self, names) -> list[int]:
        """Value references of ``names``."""
        return [self.references[name] for name in names]

    def do_step(self, t: float, h: float) -> None:
        """``doStep(t, h)``; a refused step raises :class:`~hexamodel.errors.FmuStepError`
        with the time and the messages the FMU logged during it."""
        from fmpy.fmi1 import FMICallException

        logged = len(self.messages)
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException as error:
            new = [message for status, _, message in self.messages[logged:] if status >= 2]
            earlier = [message for status, _, message in self.messages[:logged] if status >= 3]
            raise FmuStepError(t, error.status, self.messages, new or earlier) from error

    def close(self) -> None:
        """Terminate and free the instance and delete its unpacked files."""
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()
            shutil.rmtree(self._unzipped, ignore_errors=True)


def co_simulate(fmu: str | Path, trajectory: Trajectory, start_values: dict | None = None,
                exact_derivatives: bool = False) -> FmuRun:
    """Step the FMU once per trajectory sample (see the module docstring for the timing).

    Parameters
    ----------
    fmu : path
    trajectory : Trajectory
        Poses relative to its neutral pose are the inputs (the FMU's neutral pose comes from
        its parameters: keep them consistent).
    start_values : dict, optional
        Parameters set before initialisation.
    exact_derivatives : bool
        Send the trajectory's rate and acceleration too (``derivatives_from_inputs`` true)
        instead of letting the FMU estimate them.

    Raises
    ------
    FmuStepError
        The FMU refused a step: the exception names its time and quotes the FMU's error
        message (all messages are in its ``messages``).
    """
    values = dict(start_values or {})
    values["derivatives_from_inputs"] = bool(exact_derivatives)
    session = FmuSession(fmu, values, start_time=float(trajectory.time[0]))
    try:
        names = list(INPUTS[:6])
        signals = [trajectory.relative_pose]
        if exact_derivatives:
            names += INPUTS[6:]
            signals += [trajectory.velocity, trajectory.acceleration]
        inputs = np.hstack(signals).tolist()
        input_refs = session.refs(names)
        real_refs = session.refs(OUTPUTS)
        ok_ref, count_ref = session.refs(STATUS[:1]), session.refs(STATUS[1:])
        time = trajectory.time.tolist()
        steps = np.diff(trajectory.time).tolist()
        steps.append(steps[-1])
        rows, oks, counts = [], [], []
        fmu = session.fmu
        for t, h, row in zip(time, steps, inputs, strict=True):
            fmu.setReal(input_refs, row)
            session.do_step(t, h)
            rows.append(fmu.getReal(real_refs))
            oks.append(fmu.getBoolean(ok_ref)[0])
            counts.append(fmu.getInteger(count_ref)[0])
    finally:
        session.close()
    reals = np.array(rows, dtype=float).reshape(-1, len(OUTPUTS))
    return FmuRun(
        time=np.array(time), lengths=reals[:, SLOTS["lengths"]],
        velocities=reals[:, SLOTS["velocities"]], forces=reals[:, SLOTS["forces"]],
        condition=reals[:, SLOTS["condition"]], limits_ok=np.array(oks, dtype=bool),
        violations=np.array(counts, dtype=int), messages=session.messages,
    )
