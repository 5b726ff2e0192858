"""HexaPlatform: the hexamodel motion platform as an FMI 2.0 co-simulation slave (pythonfmu).

A thin adapter: it maps the FMI variables of ``hexamodel.fmi.variables.VARIABLES`` to the
``hexamodel`` core and holds one instance's state; the physics is all in the core
(``hexamodel.step`` for the step and the derivative estimate, ``hexamodel.cueing`` for the
washout of ``input_mode`` 1).

Where the FMU bundles the compiled step library for this host and it agrees with the core
(the pose kernel checked by ``step_model``, the motion cueing by
``hexamodel.cueing.pipeline.compiled_agrees``), each ``doStep`` is one call of the C
library's ``hexa_model_step`` (``hexamodel.step.compiled.CompiledModel``: estimator, washout,
safety layer, cues and legs in C), in both input modes; otherwise the Python path.

Timing: ``doStep(t, h)`` evaluates the platform for the inputs set before the call, i.e. at
time ``t``; the outputs read after it belong to those inputs (a host that labels them
``t + h``, as FMPy does, shows them one step late). After initialisation the outputs are those
of the initial inputs. In ``input_mode`` 1 the communication points are the washout's
samples (the first one follows the rest state by one step, each is ``h`` after the one
before): after initialisation the platform is at neutral with the cues of an aircraft at rest,
and ``doStep(t, h)`` feeds the washout the ``aircraft.*`` inputs at ``t``. FMI's calling rules
hold as in the standalone FMUs (``hexamodel.step.contract.communication_problem``): ``h > 0``
and finite, ``t`` the previous step's end (the start time at the first step).

Errors never leave the slave as exceptions (pythonfmu turns an escaping exception into
fmi2Fatal and then releases the Python object twice). Every entry point catches, logs with
status error (and the traceback, for unexpected ones) and reports failure the only way
pythonfmu lets a slave do so: ``doStep`` returns false (fmi2Discard). So:

- a NaN or infinite input (of the active mode): that ``doStep`` fails, naming the input and
  the time;
- a communication point that breaks FMI's rules (``h <= 0``, a jump of ``t``): that
  ``doStep`` fails, naming the times;
- parameters describing an impossible platform, an ``input_mode`` other than 0 or 1, a bad
  washout parameter (in either mode), or a non-finite input of the mode at initialisation:
  ``exitInitializationMode`` logs the parameter or input and why, and every ``doStep``
  fails;
- setting a parameter after initialisation: the value is kept, the refusal is logged and the
  next ``doStep`` fails.
"""

from __future__ import annotations

import math
import traceback
import warnings
from pathlib import Path

from pythonfmu import (
    Boolean,
    DefaultExperiment,
    Fmi2Causality,
    Fmi2Slave,
    Fmi2Variability,
    Integer,
    Real,
)
from pythonfmu.enums import Fmi2Status

from hexamodel import PARAMETERS, MotionCueing, Platform, WashoutParameters
from hexamodel.cueing.pipeline import compiled_agrees
from hexamodel.fmi.variables import VARIABLES, complete_description
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS
from hexamodel.step.compiled import CompiledCueing, CompiledModel
from hexamodel.step.contract import communication_problem
from hexamodel.step.estimation import PoseDerivativeEstimator
from hexamodel.step.native import NativeStepModel, kernel_filename, load_kernel
from hexamodel.step.reference import CoreStepFallbackWarning, CoreStepModel, step_model

_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}
_INPUT_NAMES = tuple(v.name for v in VARIABLES if v.group == "input")
_AIRCRAFT_NAMES = tuple(v.name for v in VARIABLES if v.group == "aircraft")
#: The largest value of an FMI Integer: limits.violations shows its count saturated there.
_INTEGER_MAX = 2**31 - 1


class HexaPlatform(Fmi2Slave):
    author = "hexamodel"
    description = ("Stewart-Gough motion platform of a helicopter flight simulator: leg lengths, "
                   "speeds and actuator forces for commanded poses (hexamodel)")

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0,
                                                    step_size=1e-3)
        self._parameters = [v.start for v in VARIABLES if v.group == "parameter"]
        self._flags = [v.start for v in VARIABLES if v.group == "flag"]
        self._inputs = [0.0] * 18
        self._outputs = [0.0] * 19
        self._status = [True, 0]  # limits.ok, limits.violations
        self._mode = [v.start for v in VARIABLES if v.group == "mode"]
        self._washout = [v.start for v in VARIABLES if v.group == "washout"]
        self._aircraft = [v.start for v in VARIABLES if v.group == "aircraft"]
        self._cueing = [0.0] * 12       # command.*, cue.*
        self._cueing_status = [False]   # cueing.limited
        self._motion_cueing = None
        self._time = 0.0          # where the next step starts (the start time, then t + h)
        self._violations = 0      # steps with the limits broken (limits.violations saturates)
        self._initialised = False
        self._failure = ""        # why the instance cannot step (set at initialisation)
        self._pending = ""        # an error to report at the next doStep
        self._model = None
        self._estimator = None
        self._compiled = None   # CompiledModel: the whole step in C
        self._real_cells = {}   # value reference -> (store, slot), every Real
        self._input_cells = {}  # the same for the Real inputs (plain setters)
        for variable in VARIABLES:
            self._register(variable)

    # -- registration from the table --------------------------------------------------------

    def _register(self, variable) -> None:
        slot = variable.slot
        if variable.group == "parameter":
            store = self._parameters
            setter = self._parameter_setter(variable.name, store, slot, float)
        elif variable.group == "flag":
            store = self._flags
            setter = self._parameter_setter(variable.name, store, slot, bool)
        elif variable.group == "mode":
            store = self._mode
            setter = self._parameter_setter(variable.name, store, slot, int)
        elif variable.group == "washout":
            store = self._washout
            setter = self._parameter_setter(variable.name, store, slot, float)
        elif variable.group in ("input", "aircraft"):
            store = self._inputs if variable.group == "input" else self._aircraft
            setter = self._input_setter(store, slot)
        else:
            store = {"output": self._outputs, "status": self._status, "cueing": self._cueing,
                     "cueing_status": self._cueing_status}[variable.group]
            setter = None
        causality = Fmi2Causality[variable.causality]
        variability = Fmi2Variability[variable.variability]
        scalar = _TYPES[variable.type](
            variable.name, causality=causality, variability=variability,
            description=variable.description, start=variable.start,
            getter=lambda: store[slot], setter=setter,
        )
        self.register_variable(scalar, nested=False)
        if variable.type == "Real":
            self._real_cells[scalar.value_reference] = (store, slot)
            if variable.group in ("input", "aircraft"):
                self._input_cells[scalar.value_reference] = (store, slot)

    def _parameter_setter(self, name, store, slot, convert):
        def set_parameter(value):
            try:
                if self._initialised:
                    message = (f"parameter {name} is fixed: setting it to {value!r} after "
                               f"initialisation is refused (it stays {store[slot]!r})")
                    self._pending = message
                    self.log(message, Fmi2Status.error)
                else:
                    store[slot] = convert(value)
            except Exception:  # noqa: BLE001 - nothing may escape to pythonfmu
                self._log_exception(f"setting {name}")
        return set_parameter

    @staticmethod
    def _input_setter(store, slot):
        def set_input(value):
            store[slot] = value
        return set_input

    # -- bulk access: pythonfmu's get_real/set_real call one Python function per variable;
    # these read and write the slots directly (same values, same errors via the base class).

    def get_real(self, vrs):
        try:
            return [float(store[slot]) for store, slot in map(self._real_cells.__getitem__, vrs)]
        except KeyError:  # not a Real: the base class raises its TypeError
            return super().get_real(vrs)

    def set_real(self, vrs, values):
        cells = self._input_cells
        try:
            for vr, value in zip(vrs, values, strict=False):  # as the base class
                store, slot = cells[vr]
                store[slot] = value
        except KeyError:  # a parameter (checked setter) or not a Real: the general way
            super().set_real(vrs, values)

    def to_xml(self, model_options=None):
        root = super().to_xml(model_options or {})
        return complete_description(root)

    # -- FMI life cycle ---------------------------------------------------------------------

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._time = float(start_time)

    def exit_initialization_mode(self):
        try:
            self._initialised = True
            values = {info.name: value for info, value in zip(PARAMETERS, self._parameters,
                                                              strict=True)}
            try:
                platform = Platform.from_parameters(values)
            except ValueError as error:
                self._failure = f"initialisation failed: impossible platform: {error}"
                self.log(self._failure, Fmi2Status.error)
                return
            kernel = self._load_kernel()
            with warnings.catch_warnings():  # said in the FMU's log below instead
                warnings.simplefilter("ignore", CoreStepFallbackWarning)
                self._model = step_model(platform, kernel=kernel)
            if isinstance(self._model, CoreStepModel):
                self.log("these parameters use physics the fast step path lacks: stepping "
                         "with the batched core (correct, about 50 times slower)",
                         Fmi2Status.warning)
            self._estimator = PoseDerivativeEstimator()
            if not self._start_cueing(platform) or not self._inputs_finite():
                return
            if isinstance(self._model, NativeStepModel):
                if self._start_compiled(platform, kernel):
                    return
                self.log(f"stepping with the compiled step {self._model.kernel.path.name}")
            inputs = self._inputs
            if self._mode[0] == 1:
                self._evaluate([0.0] * 6, [0.0] * 6, [0.0] * 6)  # at rest at neutral
                self._cueing[:] = (0.0,) * 6 + (0.0, 0.0, -platform.gravity, 0.0, 0.0, 0.0)
            elif self._flags[0]:
                self._evaluate(inputs[:6], inputs[6:12], inputs[12:18])
            else:
                self._evaluate(inputs[:6], [0.0] * 6, [0.0] * 6)
        except Exception:  # noqa: BLE001
            self._failure = "initialisation failed: internal error"
            self._log_exception("exitInitializationMode")

    def _inputs_finite(self) -> bool:
        """The inputs this mode uses are finite (as a step checks them); else the failure."""
        if self._mode[0] == 1:
            names, used = _AIRCRAFT_NAMES, self._aircraft
        else:
            names, used = _INPUT_NAMES, self._inputs if self._flags[0] else self._inputs[:6]
        bad = _not_finite(names, used)
        if bad:
            self._failure = f"initialisation failed: input not finite: {bad}"
            self.log(self._failure, Fmi2Status.error)
        return not bad

    def _start_compiled(self, platform, kernel) -> bool:
        """Set up the whole step in C (CompiledModel) if the kernel has it and its motion
        cueing agrees with numpy here; True if it runs from now on."""
        if not kernel.complete:
            return False
        washout = list(self._washout)
        if self._mode[0] == 1:
            problem = compiled_agrees(platform, self._motion_cueing.parameters, 0.01,
                                      CompiledCueing(list(self._parameters), washout, kernel))
            if problem:
                self.log(f"the compiled motion cueing disagrees with numpy ({problem}): "
                         f"cueing in Python", Fmi2Status.warning)
                return False
        model = CompiledModel(kernel)
        model.inputs.pose_inputs[:] = [float(v) for v in self._inputs]
        model.inputs.aircraft[:] = [float(v) for v in self._aircraft]
        ok, message = model.init(list(self._parameters), washout, self._mode[0],
                                 bool(self._flags[0]))
        if not ok:  # the core accepted these parameters: keep to the core's path
            self.log(f"the compiled step refuses what the core accepts ({message}): "
                     f"stepping in Python", Fmi2Status.warning)
            return False
        self._compiled = model
        self._copy_outputs(model.outputs)
        self.log(f"stepping with the compiled step {kernel.path.name} (the whole step in C: "
                 f"{'motion cueing and legs' if self._mode[0] == 1 else 'legs'})")
        return True

    def _copy_outputs(self, outputs) -> None:
        self._outputs[:] = outputs.legs
        self._cueing[:] = outputs.cueing
        status = self._status
        status[0] = outputs.limits_ok != 0
        status[1] = outputs.violations
        self._cueing_status[0] = outputs.limited != 0

    def _step_compiled(self, current_time, step_size) -> bool:
        model = self._compiled
        inputs = model.inputs
        if self._mode[0] == 1:
            inputs.aircraft[:] = self._aircraft
        else:
            inputs.pose_inputs[:] = self._inputs
        ok, message = model.step(current_time, step_size)
        if not ok:
            self.log(message, Fmi2Status.error)
            return False
        self._copy_outputs(model.outputs)
        return True

    def _load_kernel(self):
        """The compiled step bundled in this FMU's resources (hexamodel.step.native), or None.

        Looked up in the resources, not beside the imported ``hexamodel``: in a Python host
        that has imported another copy of the package, that copy is the one the slave runs.
        """
        if not self.resources:  # instantiated outside an FMU (no resources folder)
            return None
        try:
            return load_kernel(Path(self.resources) / "hexamodel" / kernel_filename())
        except OSError as error:  # none for this host: the Python step, a few times slower
            self.log(f"stepping in Python: {error}")
            return None

    def do_step(self, current_time, step_size):
        try:
            problem = communication_problem(self._time, current_time, step_size)
            if problem:
                self.log(f"doStep at t = {current_time} s refused: {problem}", Fmi2Status.error)
                return False
            if self._failure or self._pending:
                return self._refuse_step(current_time)
            if self._compiled is not None:
                done = self._step_compiled(current_time, step_size)
            elif self._mode[0] == 1:
                done = self._step_cueing(current_time, step_size)
            else:
                done = self._step_pose(current_time)
            if done:
                self._time = current_time + step_size
            return done
        except Exception:  # noqa: BLE001
            self._log_exception(f"doStep at t = {current_time} s")
            return False

    def _step_pose(self, current_time) -> bool:
        inputs = self._inputs
        exact = self._flags[0]
        pose = inputs[:6]
        used = inputs if exact else pose
        total = sum(used)
        if total - total != 0.0 and not all(map(math.isfinite, used)):
            return self._refuse_inputs(current_time, used)
        if exact:
            ok = self._model.evaluate_relative_into(self._outputs, pose, inputs[6:12],
                                                    inputs[12:18])
        else:
            ok = self._model.evaluate_relative_into(
                self._outputs, pose, *self._estimator.update(current_time, pose))
        self._status[0] = ok
        self._count(ok)
        return True

    def _count(self, ok) -> None:
        """Count a step with the limits broken; the FMI Integer shows the count saturated."""
        if not ok:
            self._violations += 1
            self._status[1] = min(self._violations, _INTEGER_MAX)

    def _refuse_step(self, current_time) -> bool:
        if self._failure:
            self.log(f"doStep at t = {current_time} s refused: {self._failure}",
                     Fmi2Status.error)
        else:
            message, self._pending = self._pending, ""
            self.log(f"doStep at t = {current_time} s failed: {message}", Fmi2Status.error)
        return False

    # -- motion cueing (input_mode 1): hexamodel.cueing.MotionCueing ---------------------------

    def _start_cueing(self, platform) -> bool:
        mode = self._mode[0]
        if mode not in (0, 1):
            self._failure = (f"initialisation failed: input_mode = {mode} (0 = pose inputs, "
                             f"1 = aircraft motion)")
            self.log(self._failure, Fmi2Status.error)
            return False
        values = {info.name: value for info, value in zip(WASHOUT_PARAMETERS, self._washout,
                                                          strict=True)}
        try:  # every parameter is checked, in pose mode too
            # numpy here: the compiled cueing is the bundled library's (_start_compiled),
            # never one built into the user's cache from inside an FMU.
            cueing = MotionCueing(platform, WashoutParameters.from_parameters(values),
                                  compiled=False)
        except ValueError as error:
            self._failure = f"initialisation failed: bad washout parameter: {error}"
            self.log(self._failure, Fmi2Status.error)
            return False
        self._motion_cueing = cueing if mode == 1 else None
        return True

    def _step_cueing(self, current_time, step_size) -> bool:
        aircraft = self._aircraft
        total = sum(aircraft)
        if total - total != 0.0 and not all(map(math.isfinite, aircraft)):
            self.log(f"doStep at t = {current_time} s failed: input not finite: "
                     f"{_not_finite(_AIRCRAFT_NAMES, aircraft)}", Fmi2Status.error)
            return False
        # The washout's sample spacing: the communication step the host passes.
        result = self._motion_cueing.step(aircraft[:3], aircraft[3:], step_size)
        pose = result.pose.tolist()
        ok = self._evaluate(pose, result.velocity.tolist(), result.acceleration.tolist())
        self._cueing[:] = (*pose, *result.cue_specific_force.tolist(),
                           *result.cue_angular_rate.tolist())
        self._cueing_status[0] = bool(result.limited)
        self._count(ok)
        return True

    def _evaluate(self, relative_pose, rate, acceleration) -> bool:
        ok = self._model.evaluate_relative_into(self._outputs, relative_pose, rate, acceleration)
        self._status[0] = ok
        return ok

    def _refuse_inputs(self, current_time, used) -> bool:
        self.log(f"doStep at t = {current_time} s failed: input not finite: "
                 f"{_not_finite(_INPUT_NAMES, used)}", Fmi2Status.error)
        return False

    def _log_exception(self, where) -> None:
        try:
            self.log(f"{where} failed: internal error:\n{traceback.format_exc()}",
                     Fmi2Status.error)
        except Exception:  # noqa: BLE001, S110 - logging itself failed; nothing else to do
            pass


def _not_finite(names, values) -> str:
    """``"name = value, ..."`` of the values that are not finite (the C step's wording)."""
    return ", ".join(f"{name} = {value!r}" for name, value in zip(names, values, strict=False)
                     if not math.isfinite(value))
