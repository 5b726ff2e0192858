"""The platform's scalar parameters as files, the FMU and the GUI name them: one table.

Each row also states the bounds its validation enforces (the FMUs declare them as ``min`` and
``max``, the GUI's fields stop at them) and, for angles and angular rates, the unit they are
best read in (:data:`DISPLAY_UNITS`: the FMUs' ``displayUnit``, the GUI's degrees). The values
stay in SI everywhere; only their display changes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from hexamodel import _validate

#: Display units: name -> (the SI unit it shows, factor: displayed = factor * value).
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "deg": ("rad", math.degrees(1.0)),
    "deg/s": ("rad/s", math.degrees(1.0)),
    "deg/s2": ("rad/s2", math.degrees(1.0)),
}


@dataclass(frozen=True)
class ParameterInfo:
    """One scalar parameter of the platform, as files, the FMU and the GUI name it.

    Attributes
    ----------
    name, unit, description : str
        Dotted name, SI unit (``"1"``: dimensionless) and meaning.
    minimum, maximum : float or None
        The bounds the parameter's validation enforces (None: no bound on that side but
        finiteness); a bound is refused itself where ``open_minimum`` / ``open_maximum``.
        Rules between parameters (the stroke's ends, the neutral pose, the inertia tensor)
        are the validation's alone.
    display_unit : str
        A key of :data:`DISPLAY_UNITS` to show the value in ("": its unit).
    maximum_text : str
        How a refusal names the upper bound (default: its number).
    reason : str
        Why the bounds hold, said after a refusal (default: nothing).
    """

    name: str
    unit: str
    description: str
    minimum: float | None = None
    maximum: float | None = None
    open_minimum: bool = False
    open_maximum: bool = False
    display_unit: str = ""
    maximum_text: str = ""
    reason: str = ""

    def __post_init__(self) -> None:
        if self.display_unit and DISPLAY_UNITS[self.display_unit][0] != self.unit:
            raise ValueError(f"{self.name}: display unit {self.display_unit} does not show "
                             f"{self.unit}")

    def admits(self, value: float) -> bool:
        """Whether ``value`` is finite and within the bounds (not the rules between
        parameters)."""
        low, high = self.minimum, self.maximum
        return (math.isfinite(value)
                and (low is None or (value > low if self.open_minimum else value >= low))
                and (high is None or (value < high if self.open_maximum else value <= high)))

    def check(self, value: Any) -> float:
        """``value`` as a float if it is a finite number within the bounds (:meth:`admits`);
        else ``ValueError`` naming the parameter, the rule it breaks and the value."""
        number = _validate.finite(self.name, value)
        if self.admits(number):
            return number
        low, high = self.minimum, self.maximum
        if low is not None and high is not None and not self.maximum_text:
            rule = (f"must be in {'(' if self.open_minimum else '['}{low:g}, {high:g}"
                    f"{')' if self.open_maximum else ']'}")
        elif low is not None and (number <= low if self.open_minimum else number < low):
            rule = (("must be positive" if self.open_minimum else "must not be negative")
                    if low == 0.0 else f"must be {'>' if self.open_minimum else '>='} {low:g}")
        else:  # above a bound named in words (a joint's pi/2: no limit), or the only bound
            limit = self.maximum_text or f"{high:g}"
            rule = f"must be {'below' if self.open_maximum else 'at most'} {limit}"
        raise ValueError(f"{self.name} {rule}, got {number}"
                         + (f": {self.reason}" if self.reason else ""))


def check_fields(instance: Any, table: Iterable[ParameterInfo], section: str) -> None:
    """Check and store, as floats, the fields of a frozen dataclass that the rows of ``table``
    in ``section`` name (``"actuator"``: the rows ``actuator.<field>``), each by its row's
    bounds (:meth:`ParameterInfo.check`), in the table's order. The one place the parameter
    dataclasses' single-value rules are applied; rules between parameters stay theirs."""
    for info in table:
        prefix, _, field = info.name.partition(".")
        if prefix == section:
            object.__setattr__(instance, field, info.check(getattr(instance, field)))


#: Bounds of the rows: finite and > 0, finite and >= 0.
POSITIVE = {"minimum": 0.0, "open_minimum": True}
NON_NEGATIVE = {"minimum": 0.0}
#: An angle of a joint's swing: (0, pi/2], where pi/2 means no limit (shown in degrees).
JOINT_ANGLE = {**POSITIVE, "maximum": math.pi / 2, "display_unit": "deg",
               "maximum_text": "pi/2 rad (90 deg, no limit)"}

#: The scalar parameters of a platform with the seed's layout, in file and FMU order.
PARAMETERS: tuple[ParameterInfo, ...] = (
    ParameterInfo("base.radius", "m",
                  "R_B: distance of the base joint pairs' centre line from O", **POSITIVE),
    ParameterInfo("base.pair_offset", "m", "e_B: half the spacing of a base joint pair"),
    ParameterInfo("base.joint_height", "m", "d_B: height of the base joints above O"),
    ParameterInfo("platform.radius", "m",
                  "r_p: distance of the platform joint pairs from o", **POSITIVE),
    ParameterInfo("platform.pair_offset", "m", "e_p: half the spacing of a platform joint pair"),
    ParameterInfo("platform.joint_depth", "m", "d_p: depth of the platform joints below o"),
    ParameterInfo("neutral_height", "m", "z of the platform frame at the neutral pose", **POSITIVE),
    ParameterInfo("payload.mass", "kg", "mass of platform plus cab", **POSITIVE),
    ParameterInfo("payload.Ixx", "kg.m2",
                  "moment of inertia about x through the centre of mass", **POSITIVE),
    ParameterInfo("payload.Iyy", "kg.m2",
                  "moment of inertia about y through the centre of mass", **POSITIVE),
    ParameterInfo("payload.Izz", "kg.m2",
                  "moment of inertia about z through the centre of mass", **POSITIVE),
    ParameterInfo("payload.Ixy", "kg.m2",
                  "product of inertia, integral of x y dm (tensor entry -Ixy)"),
    ParameterInfo("payload.Ixz", "kg.m2",
                  "product of inertia, integral of x z dm (tensor entry -Ixz)"),
    ParameterInfo("payload.Iyz", "kg.m2",
                  "product of inertia, integral of y z dm (tensor entry -Iyz)"),
    ParameterInfo("payload.com_x", "m", "centre of mass, x in the platform frame"),
    ParameterInfo("payload.com_y", "m", "centre of mass, y in the platform frame"),
    ParameterInfo("payload.com_z", "m", "centre of mass, z in the platform frame"),
    ParameterInfo("actuator.min_length", "m",
                  "leg length at the short end of the stroke", **POSITIVE),
    ParameterInfo("actuator.max_length", "m",
                  "leg length at the long end of the stroke", **POSITIVE),
    ParameterInfo("actuator.max_velocity", "m/s", "largest leg speed", **POSITIVE),
    ParameterInfo("actuator.max_force", "N", "largest axial actuator force", **POSITIVE),
    ParameterInfo("actuator.diameter", "m",
                  "outer leg diameter, for the collision check", **NON_NEGATIVE),
    ParameterInfo("actuator.viscous_friction", "N.s/m",
                  "viscous friction coefficient of a leg", **NON_NEGATIVE),
    ParameterInfo("actuator.coulomb_friction", "N",
                  "Coulomb (dry) friction force of a leg", **NON_NEGATIVE),
    ParameterInfo("actuator.coulomb_smoothing_velocity", "m/s",
                  "leg speed over which the Coulomb force is smoothed through zero (tanh)",
                  **POSITIVE),
    ParameterInfo("leg.cylinder_mass", "kg",
                  "mass of a leg's cylinder (hinged at the base)", **NON_NEGATIVE),
    ParameterInfo("leg.cylinder_com", "m",
                  "cylinder's centre of mass, distance from base joint", **NON_NEGATIVE),
    ParameterInfo("leg.cylinder_inertia", "kg.m2",
                  "cylinder's transverse moment of inertia about its centre of mass",
                  **NON_NEGATIVE),
    ParameterInfo("leg.piston_mass", "kg",
                  "mass of a leg's piston (hinged at the platform)", **NON_NEGATIVE),
    ParameterInfo("leg.piston_com", "m",
                  "piston's centre of mass, distance from the platform joint", **NON_NEGATIVE),
    ParameterInfo("leg.piston_inertia", "kg.m2",
                  "piston's transverse moment of inertia about its centre of mass", **NON_NEGATIVE),
    ParameterInfo("joint.base_max_angle", "rad",
                  "largest angle between a leg and its base (universal) joint's axis; "
                  "pi/2 = no limit", **JOINT_ANGLE),
    ParameterInfo("joint.platform_max_angle", "rad",
                  "largest angle between a leg and its platform (spherical) joint's axis; "
                  "pi/2 = no limit", **JOINT_ANGLE),
    ParameterInfo("gravity", "m/s2", "gravitational acceleration, acting along -Z", **NON_NEGATIVE),
)
