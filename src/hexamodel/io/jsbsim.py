"""Fly a JSBSim script and read the motion at the pilot's station, in SI aerospace axes.

JSBSim (``pip install jsbsim``; imported only when used) ships aircraft and scripts, among them
the AH-1S Cobra (``ah1s``) and its flight test ``ah1s_flight_test`` (rotor spin-up, lift-off,
hover, then a variant chosen by ``simulation/test-variant``: 1 fast forward flight, 2 trimmed
flight, 3 autorotation, 4 hover ceiling).

What is read (JSBSim's FGAuxiliary; its body axes are the aerospace ones, x forward, y right,
z down):

- ``accelerations/a-pilot-{x,y,z}-ft_sec2``: the acceleration at the eyepoint that the pilot
  senses, ``F/m + omega_dot x r + omega x (omega x r)`` with ``F`` every force but gravity
  (aerodynamics, rotors, ground) and ``r`` the CG-to-eyepoint arm. That is the specific force
  ``f = a - g``: an aircraft at rest reads ``(0, 0, -g)`` (ft/s², converted here to m/s²).
- ``velocities/{p,q,r}-rad_sec``: body rates [rad/s].
- ``position/h-agl-ft`` and ``attitude/{phi,theta,psi}-rad`` for context.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from hexamodel.cueing.aircraft import AircraftMotion

FOOT = 0.3048  #: [m]

SPECIFIC_FORCE = tuple(f"accelerations/a-pilot-{axis}-ft_sec2" for axis in "xyz")
BODY_RATES = tuple(f"velocities/{axis}-rad_sec" for axis in "pqr")
ATTITUDE = ("attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad")
ALTITUDE = "position/h-agl-ft"

#: The version of :func:`fly`'s sampling; a cache of flown flights names it, so a flight
#: kept by an earlier version is flown again (2: the sample at 0 s is taken after JSBSim's
#: first step).
SAMPLING_VERSION = 2

#: The property a script reads its variant from (only the AH-1S flight test, of JSBSim's
#: scripts, reads one).
VARIANT_PROPERTY = "simulation/test-variant"
#: The AH-1S flight test script shipped with JSBSim, and its variants
#: (``simulation/test-variant``; the script's own default is 1).
AH1S_SCRIPT = "ah1s_flight_test"
AH1S_VARIANTS = {1: "fast forward flight at 5000 ft", 2: "trimmed flight", 3: "autorotation",
                 4: "hover ceiling"}
#: [s] The variants fly alike until then (rotor run-up, lift-off, hover) and part at the
#: fly-off: a flight of a variant that ends by then is the same as every other's.
AH1S_VARIANTS_PART = 120.0
#: Samples between two progress reports of :func:`fly`.
PROGRESS_EVERY = 100


def _quiet_logger(jsbsim: Any) -> Any:
    """A JSBSim logger that keeps errors (for messages) and drops the console chatter."""

    class Collect(jsbsim.FGLogger):
        def __init__(self) -> None:
            super().__init__()
            self.level = None
            self.errors: list[str] = []

        def set_level(self, level):
            self.level = level

        def file_location(self, filename, line):
            pass

        def message(self, message):
            if self.level in (jsbsim.LogLevel.ERROR, jsbsim.LogLevel.FATAL):
                self.errors.append(message.strip())

        def format(self, format):
            pass

        def flush(self):
            pass

    return Collect()


def script_path(script: str, root: str | None = None) -> str:
    """The XML file of a script: a path to an existing file, or a name in ``root/scripts``."""
    import jsbsim

    if os.path.isfile(script):
        return os.path.abspath(script)
    root = jsbsim.get_default_root_dir() if root is None else root
    name = script if script.endswith(".xml") else script + ".xml"
    path = os.path.join(root, "scripts", name)
    if not os.path.isfile(path):
        raise ValueError(f"script: no JSBSim script {script!r} (looked for {path})")
    return path


class FlightSession:
    """One JSBSim instance flying a script (or an aircraft at an initial condition).

    Parameters
    ----------
    script : str
        Script name (in JSBSim's ``scripts/``) or path; ``""`` flies ``aircraft`` from the
        initial condition ``initial`` with no script (controls through :meth:`set`).
    aircraft, initial : str
        Used when ``script`` is empty.
    properties : dict, optional
        Property values set after loading and before initialisation, e.g.
        ``{"simulation/test-variant": 3}``.
    root : str, optional
        JSBSim's root (aircraft/, engine/, scripts/); default: the package's own data.

    Notes
    -----
    Replaces the thread's JSBSim logger by one that keeps only errors (JSBSim loggers are per
    thread), so nothing is printed.
    """

    def __init__(self, script: str = "ah1s_flight_test", aircraft: str = "ah1s",
                 initial: str = "reset00", properties: dict[str, float] | None = None,
                 root: str | None = None) -> None:
        import jsbsim

        self._logger = _quiet_logger(jsbsim)
        jsbsim.set_logger(self._logger)
        self.fdm = jsbsim.FGFDMExec(root)
        self.fdm.set_debug_level(0)
        # A script's or an aircraft's <output> elements write files (c1723: JSBout172B.csv),
        # by default into the working directory, at load time: into a scratch folder of this
        # session instead (removed with it), and not written to at all.
        self._scratch = tempfile.TemporaryDirectory(prefix="hexamodel-jsbsim-")
        self.fdm.set_output_path(self._scratch.name)
        if script:
            if not self.fdm.load_script(script_path(script, root)):
                raise ValueError(f"script: JSBSim could not load {script!r}: {self._errors()}")
        else:
            if not self.fdm.load_model(aircraft):
                raise ValueError(f"aircraft: JSBSim could not load {aircraft!r}: "
                                 f"{self._errors()}")
            if not self.fdm.load_ic(initial, True):
                raise ValueError(f"initial: JSBSim could not load {initial!r}: {self._errors()}")
        self.fdm.disable_output()
        for name, value in (properties or {}).items():
            self.fdm[name] = float(value)
        if not self.fdm.run_ic():
            raise ValueError(f"JSBSim could not initialise: {self._errors()}")
        self.finished = False

    def _errors(self) -> str:
        return "; ".join(self._logger.errors[-3:]) or "no message"

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.fdm.get_sim_time())

    @property
    def dt(self) -> float:
        """JSBSim's own integration step [s]."""
        return float(self.fdm.get_delta_t())

    def set(self, name: str, value: float) -> None:
        """Set a JSBSim property (e.g. ``fcs/elevator-cmd-norm``)."""
        self.fdm[name] = float(value)

    def advance_to(self, time: float) -> bool:
        """Run JSBSim steps until its time reaches ``time`` (to within half a step).

        Returns False, and stays put, once the script has ended.
        """
        while not self.finished and self.time < time - 0.5 * self.dt:
            if not self.fdm.run():
                self.finished = True
        return not self.finished

    def run_initial_events(self) -> bool:
        """Take JSBSim's first step if none has been taken: a script's events at 0 s (a
        trim, say) run in it, so the state of the initial conditions alone is not yet the
        flight's. Returns False once the script has ended."""
        if self.time > 0.0:
            return not self.finished
        return self.advance_to(self.dt)

    def motion(self) -> tuple[np.ndarray, np.ndarray]:
        """Specific force at the pilot [m/s²] and body rates [rad/s], aerospace body axes.

        Before the first step this is the initial conditions' state alone
        (:meth:`run_initial_events`)."""
        force = np.array([self.fdm[name] for name in SPECIFIC_FORCE]) * FOOT
        rate = np.array([self.fdm[name] for name in BODY_RATES])
        return force, rate

    def attitude(self) -> np.ndarray:
        """``[phi, theta, psi]`` [rad]."""
        return np.array([self.fdm[name] for name in ATTITUDE])

    def altitude(self) -> float:
        """Height above ground [m]."""
        return float(self.fdm[ALTITUDE]) * FOOT


@dataclass(frozen=True)
class JSBSimRun:
    """A flight read from JSBSim.

    Attributes
    ----------
    motion : AircraftMotion
        Time [s], specific force at the pilot [m/s²] and body rates [rad/s].
    attitude : (T, 3)
        ``phi, theta, psi`` [rad].
    altitude : (T,)
        Height above ground [m].
    """

    motion: AircraftMotion
    attitude: np.ndarray
    altitude: np.ndarray


def fly(script: str = "ah1s_flight_test", duration: float = 60.0, step: float = 0.01,
        properties: dict[str, float] | None = None, root: str | None = None,
        progress: Callable[[float], None] | None = None) -> JSBSimRun:
    """Fly a JSBSim script for ``duration`` seconds and sample it every ``step`` seconds.

    Samples are taken at ``0, step, 2 step, ...`` as the JSBSim state nearest in time from
    below (JSBSim's own step, 7.5 ms for the AH-1S script, should be no coarser than
    ``step``); the run stops early if the script ends. The sample at 0 s is the state after
    JSBSim's first step: a script's events at 0 s (a trim among them) run in that step, and
    the state of the initial conditions alone is not the flight's (the 737's
    ``rudder_kick`` reads a vertical specific force of 0.29 g there, untrimmed, and 0.99 g
    after the step). ``progress(fraction)``, if given, is
    called with the fraction of ``duration`` flown every :data:`PROGRESS_EVERY` samples and
    at the end; an exception it raises ends the flight (how a GUI cancels one).

    Returns
    -------
    JSBSimRun
    """
    if not duration > 0 or not step > 0:
        raise ValueError(f"duration and step must be positive, got {duration} and {step}")
    session = FlightSession(script, properties=properties, root=root)
    session.run_initial_events()
    times, forces, rates, attitudes, altitudes = [], [], [], [], []
    for k, t in enumerate(np.arange(int(np.floor(duration / step + 1e-9)) + 1) * step):
        if progress is not None and k % PROGRESS_EVERY == 0:
            progress(min(1.0, t / duration))
        if not session.advance_to(t):
            break
        force, rate = session.motion()
        times.append(t)
        forces.append(force)
        rates.append(rate)
        attitudes.append(session.attitude())
        altitudes.append(session.altitude())
    if progress is not None:
        progress(1.0)
    motion = AircraftMotion(np.array(times), np.array(forces), np.array(rates))
    return JSBSimRun(motion, np.array(attitudes), np.array(altitudes))
