"""JSBSimFlightModel: a flight-model FMU (FMI 2.0 co-simulation, pythonfmu) wrapping JSBSim.

It flies a JSBSim script (default: the AH-1S Cobra's flight test) or an aircraft from an
initial condition under pilot inputs, and outputs the specific force at the pilot's station and
the body rates in SI units and aerospace body axes (x forward, y right, z down), named as the
HexaPlatform FMU's aircraft inputs. The reading lives in ``hexamodel.io.jsbsim`` (bundled):
this file is only the variable table. ``doStep(t, h)`` runs JSBSim to ``t + h``; the outputs
are JSBSim's state at that time. The host needs ``numpy`` and ``jsbsim``.
"""

from __future__ import annotations

from xml.etree.ElementTree import SubElement

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability
from pythonfmu.enums import Fmi2Status
from pythonfmu.variables import Boolean, Integer, Real, String

from hexamodel.io.jsbsim import VARIANT_PROPERTY, FlightSession

_UNITS = {"m": {"m": 1}, "m/s2": {"m": 1, "s": -2}, "rad": {"rad": 1},
          "rad/s": {"rad": 1, "s": -1}}

#: (name, unit, description) of the Real outputs, and how to read each from the session.
_OUTPUTS = (
    [(f"aircraft.f_{a}", "m/s2", f"specific force f = a - g at the pilot, body {a} "
      f"(x forward, y right, z down) [m/s2]; (0, 0, -g) at rest") for a in "xyz"]
    + [(f"aircraft.{a}", "rad/s", f"body rate {a} (roll, pitch, yaw) [rad/s]") for a in "pqr"]
    + [(f"aircraft.{a}", "rad", f"Euler angle {a} [rad]") for a in ("phi", "theta", "psi")]
    + [("aircraft.altitude", "m", "height above ground [m]")]
)
_PILOT = (("elevator", "fcs/elevator-cmd-norm"), ("aileron", "fcs/aileron-cmd-norm"),
          ("rudder", "fcs/rudder-cmd-norm"), ("collective", "fcs/collective-cmd-norm"))


class JSBSimFlightModel(Fmi2Slave):
    author = "hexamodel"
    description = "JSBSim flight model: specific force at the pilot and body rates, SI"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.script = "ah1s_flight_test"
        self.aircraft = "ah1s"
        self.initial = "reset00"
        self.test_variant = -1
        self.pilot_inputs = False
        self.pilot = {name: 0.0 for name, _ in _PILOT}
        self.values = {name: 0.0 for name, _, _ in _OUTPUTS}
        self.session = None
        self.units = {}
        fixed = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
        for name, kind, text in (
            ("script", String, "JSBSim script name (in its scripts/) or path; empty: fly "
             "'aircraft' from 'initial' under the pilot.* inputs"),
            ("aircraft", String, "aircraft when no script is given"),
            ("initial", String, "initial-condition file of the aircraft when no script"),
            ("test_variant", Integer, "simulation/test-variant of the script (AH-1S: 1 fast "
             "flight, 2 trimmed, 3 autorotation, 4 hover ceiling); -1 keeps the script's"),
            ("pilot_inputs", Boolean, "true: apply the pilot.* inputs to JSBSim every step"),
        ):
            self.register_variable(kind(
                name, description=text, **fixed, getter=lambda n=name: getattr(self, n),
                setter=lambda v, n=name: self._set_parameter(n, v)))
        for name, prop in _PILOT:
            self.register_variable(Real(
                f"pilot.{name}", causality=Fmi2Causality.input,
                description=f"pilot control {prop} (normalised), used if pilot_inputs",
                getter=lambda n=name: self.pilot[n],
                setter=lambda v, n=name: self.pilot.__setitem__(n, float(v))))
        for name, unit, text in _OUTPUTS:
            self.units[name] = unit
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, description=text,
                getter=lambda n=name: self.values[n]))

    def _set_parameter(self, name, value):
        if self.session is not None:
            raise RuntimeError(f"{name} is a fixed parameter: set it before initialisation")
        setattr(self, name, value)

    def to_xml(self, model_options=None):
        root = super().to_xml(model_options or {})
        definitions = SubElement(root, "UnitDefinitions")
        for unit, exponents in _UNITS.items():
            SubElement(SubElement(definitions, "Unit", name=unit), "BaseUnit",
                       {k: str(v) for k, v in exponents.items()})
        # The schema wants UnitDefinitions right after CoSimulation.
        root.remove(definitions)
        names = [child.tag for child in root]
        root.insert(names.index("CoSimulation") + 1, definitions)
        outputs = []
        for index, variable in enumerate(root.find("ModelVariables"), start=1):
            unit = self.units.get(variable.get("name"))
            if unit is not None:
                variable.find("Real").set("unit", unit)
            if variable.get("causality") == "output":
                outputs.append(index)
        initial = SubElement(root.find("ModelStructure"), "InitialUnknowns")
        for index in outputs:
            SubElement(initial, "Unknown", index=str(index))
        return root

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.start_time = float(start_time)

    def exit_initialization_mode(self):
        properties = {}
        if int(self.test_variant) >= 0:
            properties[VARIANT_PROPERTY] = int(self.test_variant)
        self.session = FlightSession(self.script, self.aircraft, self.initial, properties)
        # the script's events at 0 s (a trim) run in JSBSim's first step: the outputs at the
        # start are the flight's, as hexamodel.io.jsbsim.fly samples it
        self.session.run_initial_events()
        self.session.advance_to(getattr(self, "start_time", 0.0))
        self._read()

    def _read(self):
        force, rate = self.session.motion()
        values = list(force) + list(rate) + list(self.session.attitude())
        values.append(self.session.altitude())
        for (name, _, _), value in zip(_OUTPUTS, values, strict=True):
            self.values[name] = float(value)

    def do_step(self, current_time, step_size):
        try:
            if self.pilot_inputs:
                for name, prop in _PILOT:
                    self.session.set(prop, self.pilot[name])
            if not self.session.advance_to(current_time + step_size):
                self.log(f"JSBSim script ended before t = {current_time + step_size} s",
                         Fmi2Status.error)
                return False
            self._read()
            return True
        except Exception as error:  # never let an exception reach the FMI wrapper
            self.log(f"doStep at t = {current_time} s failed: {error!r}", Fmi2Status.error)
            return False
