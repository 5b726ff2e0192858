"""The one table of HexaPlatform's FMI variables, and the model-description parts pythonfmu lacks.

Registration in the slave, the units, display units, bounds, exact start values and
``InitialUnknowns`` of ``modelDescription.xml`` (all three FMUs) and the variable table of the
docs' FMU page are all generated from :data:`VARIABLES`. The platform and washout parameters
come from :data:`hexamodel.PARAMETERS` and
:data:`hexamodel.model.washout_parameters.WASHOUT_PARAMETERS` (names, units, descriptions, the
bounds their validation enforces, display units), their start values from
``Platform.default()`` and ``WashoutParameters()``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from xml.etree.ElementTree import Element, SubElement

from hexamodel import PARAMETERS, Platform, WashoutParameters
from hexamodel.constants import AXES
from hexamodel.model.parameter_table import DISPLAY_UNITS
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS
from hexamodel.step import contract

_LINEAR = {"x", "y", "z"}
#: The display unit of an input's or output's SI unit: every angle, angular rate and angular
#: acceleration among them (the parameters say theirs in their tables: a filter's break
#: frequency in rad/s is no angular rate).
_ANGULAR = {unit: name for name, (unit, _) in DISPLAY_UNITS.items()}


@dataclass(frozen=True)
class Variable:
    """One FMI variable.

    ``slot`` indexes the slave's storage of that group: ``parameter`` (platform parameters,
    in :data:`hexamodel.PARAMETERS` order), ``flag`` (Boolean parameters), ``input`` (18 Reals),
    ``output`` (19 Reals), ``status`` (``limits.ok``, ``limits.violations``); for motion
    cueing ``mode`` (``input_mode``), ``washout`` (its Real parameters, in
    :data:`hexamodel.model.washout_parameters.WASHOUT_PARAMETERS` order), ``aircraft`` (6 Real
    inputs), ``cueing`` (12 Real outputs: ``command.*`` then ``cue.*``) and ``cueing_status``
    (``cueing.limited``).

    ``minimum`` and ``maximum`` are the bounds the validation enforces (the description's
    ``min``/``max``, closed as FMI has them: an open bound such as "positive" is declared at 0,
    which the validation refuses); ``display_unit`` a key of
    :data:`hexamodel.model.parameter_table.DISPLAY_UNITS`.
    """

    name: str
    type: str          # "Real", "Integer" or "Boolean"
    causality: str     # "parameter", "input" or "output"
    variability: str   # "fixed" (parameters), "continuous" (Reals), "discrete" (the others)
    group: str
    slot: int
    unit: str
    description: str
    start: float | bool | int | None = None
    minimum: float | int | None = None
    maximum: float | int | None = None
    display_unit: str = ""
    open_bounds: tuple[bool, bool] = (False, False)  # the validation refuses min, max itself


def _inputs() -> list[Variable]:
    rows = []
    for block, (linear, angular, what) in enumerate((
        ("m", "rad", "pose relative to neutral"),
        ("m/s", "rad/s", "rate of the pose (used when derivatives_from_inputs is true)"),
        ("m/s2", "rad/s2", "acceleration of the pose (used when derivatives_from_inputs is true)"),
    )):
        for k, axis in enumerate(AXES):
            slot = 6 * block + k
            unit = linear if axis in _LINEAR else angular
            rows.append(Variable(contract.INPUTS[slot], "Real", "input", "continuous", "input",
                                 slot, unit, f"{axis}: {what}", 0.0,
                                 display_unit=_ANGULAR.get(unit, "")))
    return rows


def _outputs() -> list[Variable]:
    rows = []
    for block, (unit, what) in enumerate((
        ("m", "joint-to-joint length"),
        ("m/s", "extension speed"),
        ("N", "axial actuator force, + = pushing"),
    )):
        for leg in range(6):
            slot = 6 * block + leg
            rows.append(Variable(contract.OUTPUTS[slot], "Real", "output", "continuous",
                                 "output", slot, unit, f"leg {leg + 1}: {what}"))
    slot = contract.SLOTS["condition"]
    rows.append(Variable(contract.OUTPUTS[slot], "Real", "output", "continuous", "output", slot,
                         "1", "condition number of the twist Jacobian scaled by the platform "
                         "radius (dimensionless)"))
    ok, violations = contract.STATUS
    rows.append(Variable(ok, "Boolean", "output", "discrete", "status", 0, "",
                         "every leg within stroke, speed, force and joint-angle limits and "
                         "the pose not near-singular, at this step"))
    rows.append(Variable(violations, "Integer", "output", "discrete", "status", 1, "",
                         f"number of steps so far with {ok} false"))
    return rows


def _parameters() -> list[Variable]:
    defaults = Platform.default().parameters()
    rows = [_parameter(info, "parameter", slot, info.description, defaults[info.name])
            for slot, info in enumerate(PARAMETERS)]
    rows.append(Variable("derivatives_from_inputs", "Boolean", "parameter", "fixed", "flag", 0,
                         "",
                         "true: use the vel.* and acc.* inputs; false: estimate them causally "
                         "from the pose samples", False))
    return rows


def _parameter(info, group: str, slot: int, description: str, start: float) -> Variable:
    """A Real parameter from its row of a parameter table."""
    return Variable(info.name, "Real", "parameter", "fixed", group, slot, info.unit, description,
                    float(start), info.minimum, info.maximum, info.display_unit,
                    (info.open_minimum, info.open_maximum))


def _cueing_parameters() -> list[Variable]:
    defaults = WashoutParameters().parameters()
    rows = [Variable("input_mode", "Integer", "parameter", "fixed", "mode", 0, "",
                     "0: pose inputs pose.*, vel.*, acc.*; 1: aircraft motion aircraft.* "
                     "through the washout (classical, after Reid & Nahon)", 0, 0, 1)]
    rows += [_parameter(info, "washout", slot, f"{info.description} (input_mode 1)",
                        defaults[info.name])
             for slot, info in enumerate(WASHOUT_PARAMETERS)]
    return rows


_AIRCRAFT = (("f_x", "m/s2", "specific force f = a - g at the pilot, body x (forward)"),
             ("f_y", "m/s2", "specific force at the pilot, body y (right wing)"),
             ("f_z", "m/s2", "specific force at the pilot, body z (down; -g at rest)"),
             ("p", "rad/s", "body roll rate (right wing down +)"),
             ("q", "rad/s", "body pitch rate (nose up +)"),
             ("r", "rad/s", "body yaw rate (nose right +)"))


def _cueing_inputs() -> list[Variable]:
    starts = {"f_z": -Platform.default().gravity}  # an aircraft at rest, level
    return [Variable(variable, "Real", "input", "continuous", "aircraft", slot, unit,
                     f"{text}, aircraft body axes (input_mode 1)", starts.get(name, 0.0),
                     display_unit=_ANGULAR.get(unit, ""))
            for slot, (variable, (name, unit, text)) in enumerate(
                zip(contract.AIRCRAFT_INPUTS, _AIRCRAFT, strict=True))]


def _cueing_outputs() -> list[Variable]:
    names = contract.CUEING_OUTPUTS
    rows = [Variable(names[k], "Real", "output", "continuous", "cueing", k,
                     "m" if axis in _LINEAR else "rad",
                     f"{axis}: commanded pose relative to neutral (input_mode 1: the "
                     f"washout's after the safety layer; 0 in input_mode 0)",
                     display_unit="" if axis in _LINEAR else "deg")
            for k, axis in enumerate(AXES)]
    felt = ("specific force x", "specific force y", "specific force z", "roll rate p",
            "pitch rate q", "yaw rate r")
    rows += [Variable(names[6 + k], "Real", "output", "continuous", "cueing", 6 + k, unit,
                      f"{what} felt at the pilot's head (washout.pilot_*), aircraft body "
                      f"axes (input_mode 1; 0 otherwise)", display_unit=_ANGULAR.get(unit, ""))
             for k, ((_, unit, _), what) in enumerate(zip(_AIRCRAFT, felt, strict=True))]
    rows.append(Variable(contract.CUEING_STATUS, "Boolean", "output", "discrete",
                         "cueing_status", 0, "", "the safety layer scaled the washout's "
                         "command toward neutral at this step (input_mode 1)"))
    return rows


#: Every variable, in value-reference order: parameters, inputs, outputs (each group's
#: motion-cueing variables after the pose ones).
VARIABLES: tuple[Variable, ...] = tuple(
    _parameters() + _cueing_parameters() + _inputs() + _cueing_inputs() + _outputs()
    + _cueing_outputs())

# -- modelDescription.xml additions ---------------------------------------------------------

_BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_SYMBOLS = {
    "kg": {"kg": 1}, "m": {"m": 1}, "s": {"s": 1}, "rad": {"rad": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "1": {},
}
_FACTOR = re.compile(r"^([A-Za-z]+|1)(-?\d+)?$")


def base_units(unit: str) -> dict[str, int]:
    """SI base-unit exponents of a unit written like ``"kg.m2"``, ``"m/s2"`` or ``"N.s/m"``."""
    exponents: dict[str, int] = {}
    numerator, _, denominator = unit.partition("/")
    for sign, part in ((1, numerator), (-1, denominator)):
        for factor in filter(None, part.split(".")):
            match = _FACTOR.match(factor)
            if match is None or match.group(1) not in _SYMBOLS:
                raise ValueError(f"unit {unit!r}: cannot read {factor!r}")
            power = sign * int(match.group(2) or 1)
            for base, exponent in _SYMBOLS[match.group(1)].items():
                exponents[base] = exponents.get(base, 0) + power * exponent
    return {base: exponents[base] for base in _BASE_UNITS if exponents.get(base)}


def number(value: float) -> str:
    """A Real as the description writes it: the shortest text that reads back as the same
    double (Python's ``repr``; every start value and bound round-trips)."""
    if not math.isfinite(value):
        raise ValueError(f"{value!r} is not finite")
    return repr(float(value))


def attributes(variable: Variable) -> dict[str, str]:
    """The type element's attributes of ``variable`` (FMI 2.0 ``<Real>`` and the like, FMI
    3.0's ``<Float64>`` and the like alike): start, unit, displayUnit, min, max."""
    text = {}
    kind = variable.type
    if variable.start is not None:
        text["start"] = (("true" if variable.start else "false") if kind == "Boolean"
                         else str(int(variable.start)) if kind == "Integer"
                         else number(variable.start))
    if variable.unit:
        text["unit"] = variable.unit
    if variable.display_unit:
        text["displayUnit"] = variable.display_unit
    for key, bound in (("min", variable.minimum), ("max", variable.maximum)):
        if bound is not None:
            text[key] = str(int(bound)) if kind == "Integer" else number(bound)
    return text


def unit_definitions(extra: tuple[str, ...] = ()) -> Element:
    """``UnitDefinitions`` of every unit the table uses (and ``extra``), each with its SI base
    units and the display units the table's variables ask for."""
    definitions = Element("UnitDefinitions")
    used = list(dict.fromkeys([v.unit for v in VARIABLES if v.unit] + list(extra)))
    shown = {v.display_unit for v in VARIABLES if v.display_unit}
    for unit in used:
        element = SubElement(definitions, "Unit", name=unit)
        SubElement(element, "BaseUnit",
                   {base: str(power) for base, power in base_units(unit).items()})
        for name in sorted(shown):
            of, factor = DISPLAY_UNITS[name]
            if of == unit:
                SubElement(element, "DisplayUnit", name=name, factor=number(factor))
    return definitions


def complete_description(root: Element) -> Element:
    """Extend pythonfmu's model description: ``UnitDefinitions`` with their display units,
    each variable's attributes from :func:`attributes` (start values written to round-trip,
    where pythonfmu writes 16 digits; units, display units, bounds), and
    ``ModelStructure/InitialUnknowns`` (the outputs, which are ``calculated``)."""
    by_name = {v.name: v for v in VARIABLES}
    outputs: list[int] = []
    for index, scalar in enumerate(root.find("ModelVariables"), start=1):
        variable = by_name[scalar.get("name")]
        if scalar.get("causality") == "output":
            outputs.append(index)
        element = scalar.find(variable.type)
        for key, value in attributes(variable).items():
            element.set(key, value)
    # Schema order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, ...
    position = list(root).index(root.find("CoSimulation")) + 1
    root.insert(position, unit_definitions())
    structure = root.find("ModelStructure")
    initial = SubElement(structure, "InitialUnknowns")
    for index in outputs:
        SubElement(initial, "Unknown", index=str(index))
    return root


def _range(v: Variable) -> str:
    """The bounds as the docs write them: ``> 0``, ``>= 1``, ``(0, 1.5708]``."""
    low, high = v.minimum, v.maximum
    open_low, open_high = v.open_bounds
    if low is not None and high is not None:
        return f"{'(' if open_low else '['}{low:.6g}, {high:.6g}{')' if open_high else ']'}"
    if low is not None:
        return f"{'>' if open_low else '>='} {low:.6g}"
    if high is not None:
        return f"{'<' if open_high else '<='} {high:.6g}"
    return ""


def markdown_table() -> str:
    """The variable table of the docs' FMU page (Markdown)."""
    lines = ["| name | causality | variability | type | unit (display) | start | bounds | "
             "description |",
             "|---|---|---|---|---|---|---|---|"]
    for v in VARIABLES:
        start = "" if v.start is None else (str(v.start).lower() if isinstance(v.start, bool)
                                            else f"{v.start:.6g}")
        unit = f"{v.unit} ({v.display_unit})" if v.display_unit else v.unit
        lines.append(f"| `{v.name}` | {v.causality} | {v.variability} | {v.type} | {unit} | "
                     f"{start} | {_range(v)} | {v.description} |")
    return "\n".join(lines) + "\n"
