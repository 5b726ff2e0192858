"""The electromechanical drive of a leg: servo motor, gearing and ball screw, frozen and validated.

A platform carries one :class:`Drive` for its six identical legs (``Platform.drive``), or none.
In the platform file it is the optional ``[drive]`` table; without it nothing about the platform
changes. What the drive's numbers mean along a trajectory (motor speed, torque, current, power)
is computed by :mod:`hexamodel.dynamics.drives`.

Units are SI: the lead in metres per screw revolution, speeds in rad/s, torques in N m,
currents in A, resistances in ohm, inertias in kg m².
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from hexamodel.model.parameter_table import NON_NEGATIVE, POSITIVE, ParameterInfo, check_fields

#: An efficiency's bounds: (0, 1].
EFFICIENCY = {**POSITIVE, "maximum": 1.0,
              "reason": "an efficiency is a fraction of the power passed on"}

#: The drive's parameters as the ``[drive]`` table of a platform file names them, in file order.
DRIVE_PARAMETERS: tuple[ParameterInfo, ...] = (
    ParameterInfo("drive.lead", "m", "ball-screw lead: leg travel per screw revolution",
                  **POSITIVE),
    ParameterInfo("drive.screw_efficiency", "1", "ball-screw efficiency, 0 < eta <= 1",
                  **EFFICIENCY),
    ParameterInfo("drive.motor_efficiency", "1",
                  "motor and gearing efficiency without the copper loss, 0 < eta <= 1",
                  **EFFICIENCY),
    ParameterInfo("drive.gear_ratio", "1", "motor revolutions per screw revolution", **POSITIVE),
    ParameterInfo("drive.motor_inertia", "kg.m2", "motor rotor (and gear) inertia, motor shaft",
                  **NON_NEGATIVE),
    ParameterInfo("drive.screw_inertia", "kg.m2", "screw (and pulley) inertia, screw shaft",
                  **NON_NEGATIVE),
    ParameterInfo("drive.torque_constant", "N.m/A", "motor torque per ampere", **POSITIVE),
    ParameterInfo("drive.winding_resistance", "ohm",
                  "R with copper loss R i^2 at the current i the torque constant refers to",
                  **NON_NEGATIVE),
    ParameterInfo("drive.continuous_torque", "N.m", "motor's continuous (RMS) torque rating",
                  **POSITIVE),
    ParameterInfo("drive.peak_torque", "N.m", "motor's peak torque rating", **POSITIVE),
    ParameterInfo("drive.max_speed", "rad/s", "motor's maximum speed", **POSITIVE),
    ParameterInfo("drive.max_current", "A", "servo amplifier's (and motor's) peak current",
                  **POSITIVE),
)

#: The fields a ``[drive]`` table must give (the others default to an ideal drive).
REQUIRED = ("lead", "torque_constant", "continuous_torque", "peak_torque", "max_speed",
            "max_current")


@dataclass(frozen=True)
class Drive:
    """A leg's servo motor, gearing and ball screw (the six legs are identical).

    The motor turns the screw through a gear (or belt) of ratio ``gear_ratio``; the screw's nut
    drives the piston ``lead`` metres per screw revolution. So the motor speed is
    ``omega = k l'`` with ``k = 2 pi gear_ratio / lead`` [rad/m].

    Parameters
    ----------
    lead : float
        Leg travel per screw revolution [m], > 0.
    screw_efficiency, motor_efficiency : float
        In (0, 1]. ``motor_efficiency`` is the motor's and the gearing's mechanical efficiency
        (bearings, gear mesh, iron losses taken as a torque) without the copper loss, which
        comes from ``winding_resistance``. Default 1 (lossless).
    gear_ratio : float
        Motor revolutions per screw revolution, > 0. Default 1 (direct drive).
    motor_inertia : float
        Rotor (with the motor-side gear or pulley) about the motor shaft [kg m²], >= 0.
    screw_inertia : float
        Screw (with the screw-side pulley) about its axis [kg m²], >= 0; reflected to the motor
        divided by ``gear_ratio²``.
    torque_constant : float
        Motor torque per ampere [N m/A], > 0.
    winding_resistance : float
        [ohm], >= 0: the copper loss is ``winding_resistance * i²`` at the motor current ``i``
        the torque constant refers to (for a three-phase motor with ``k_t`` per RMS phase
        current, three times the phase resistance). Default 0.
    continuous_torque : float
        Continuous (RMS) torque rating of the motor [N m], > 0.
    peak_torque : float
        Peak torque rating [N m], >= ``continuous_torque``.
    max_speed : float
        Maximum motor speed [rad/s], > 0.
    max_current : float
        Largest motor current the amplifier delivers [A], > 0.

    Raises
    ------
    ValueError
        Naming ``drive.<name>`` and why, for any value that no drive can have.

    Notes
    -----
    A bare ``Drive(...)`` with only the ratings is lossless and without inertia;
    :meth:`electric_1500kg` is an example for the default 1.5 t platform.
    """

    lead: float
    torque_constant: float
    continuous_torque: float
    peak_torque: float
    max_speed: float
    max_current: float
    screw_efficiency: float = 1.0
    motor_efficiency: float = 1.0
    gear_ratio: float = 1.0
    motor_inertia: float = 0.0
    screw_inertia: float = 0.0
    winding_resistance: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self, DRIVE_PARAMETERS, "drive")
        if self.peak_torque < self.continuous_torque:
            raise ValueError(
                f"drive.peak_torque = {self.peak_torque} N m is below drive.continuous_torque "
                f"= {self.continuous_torque} N m: the peak rating is never the smaller"
            )

    # -- construction ---------------------------------------------------------------------

    @classmethod
    def electric_1500kg(cls) -> Drive:
        """An example drive for the default 1.5 t platform's 20 kN legs.

        Engineering estimates, not a datasheet: a 20 mm lead ball screw (about 40 mm
        diameter, 1.2 m long: ``pi rho L r^4 / 2 = 2.4e-3 kg m²``) driven 1:1 by a servo motor
        of the 20 N m continuous class (rotor 3e-3 kg m², 60 N m peak, 3000 rpm), torque
        constant 1.6 N m/A, 0.5 ohm; screw efficiency 0.9, motor and belt 0.95; the amplifier
        gives 40 A. Give your drive's figures in the platform file.
        """
        return cls(lead=0.02, torque_constant=1.6, continuous_torque=20.0, peak_torque=60.0,
                   max_speed=314.0, max_current=40.0, screw_efficiency=0.9,
                   motor_efficiency=0.95, gear_ratio=1.0, motor_inertia=3e-3,
                   screw_inertia=2.4e-3, winding_resistance=0.5)

    @classmethod
    def from_parameters(cls, values: dict[str, Any], base: Drive | None = None) -> Drive:
        """A drive from the ``[drive]`` table's names without the prefix (``{"lead": 0.02}``);
        missing names keep ``base``'s values, or, without a base, must be the optional ones.

        Raises
        ------
        ValueError
            For an unknown name, a missing required one (:data:`REQUIRED`) or a bad value.
        """
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown parameter(s): {', '.join('drive.' + k for k in unknown)}")
        if base is None:
            missing = [name for name in REQUIRED if name not in values]
            if missing:
                raise ValueError(
                    f"[drive]: {', '.join('drive.' + name for name in missing)} missing; a "
                    f"drive table gives at least {', '.join(REQUIRED)}"
                )
            return cls(**values)
        current = {f.name: getattr(base, f.name) for f in fields(cls)}
        return cls(**{**current, **values})

    def parameters(self) -> dict[str, float]:
        """The drive as dotted names (``"drive.lead"``) in :data:`DRIVE_PARAMETERS` order."""
        return {info.name: float(getattr(self, info.name.split(".", 1)[1]))
                for info in DRIVE_PARAMETERS}

    # -- derived quantities -----------------------------------------------------------------

    @property
    def ratio(self) -> float:
        """``k = 2 pi gear_ratio / lead``: motor speed per leg speed [rad/m]."""
        return 2.0 * math.pi * self.gear_ratio / self.lead

    @property
    def efficiency(self) -> float:
        """``screw_efficiency * motor_efficiency``, the transmission's overall efficiency."""
        return self.screw_efficiency * self.motor_efficiency

    @property
    def rotor_inertia(self) -> float:
        """Rotating inertia at the motor shaft, ``motor_inertia + screw_inertia /
        gear_ratio²`` [kg m²]."""
        return self.motor_inertia + self.screw_inertia / self.gear_ratio**2

    @property
    def reflected_mass(self) -> float:
        """The rotating inertia as a mass on the leg, ``rotor_inertia * k²`` [kg]."""
        return self.rotor_inertia * self.ratio**2
