"""The parameters of the classical washout, frozen and validated, with their file names.

Each field is also a dotted name ``washout.<field>`` (TOML table ``[washout]``, FMU parameter
of the same name). Axes: ``x, y, z`` are the specific-force channels and ``roll, pitch, yaw``
the angular-rate channels; the gains act on the aircraft's motion, the filters on the platform's
(the two frames share their axes up to the half turn of :mod:`hexamodel.cueing.aircraft`).

The defaults suit a helicopter on the default platform (±0.5 m surge, ±0.48 m sway, ±0.35 m
heave, ±19° roll and pitch, ±25° yaw, 0.8 m/s legs): half of the flight model's specific force
and angular rate is reproduced; the second-order high-passes break at 2.5 rad/s (surge, sway)
and 3 rad/s (heave), critically damped, followed by a first-order washout at 0.5 rad/s that
brings the platform back to neutral within a few seconds, so that a sustained 0.3 g step gives
at most 0.14 m of surge before it returns; the angular-rate high-passes break at 1 rad/s (roll,
pitch) and 0.7 rad/s (yaw); tilt coordination is limited to 10° at 3°/s (below the pilot's
rotation threshold) and smoothed by a critically damped low-pass at 3 rad/s.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from os import PathLike
from typing import Any

from hexamodel import _validate
from hexamodel.model import files
from hexamodel.model.parameter_table import NON_NEGATIVE, POSITIVE, ParameterInfo

_AXES = ("x", "y", "z")
_ROTATIONS = ("roll", "pitch", "yaw")


def _info() -> tuple[ParameterInfo, ...]:
    rows = []
    for axis in _AXES:
        rows += [
            ParameterInfo(f"washout.gain_{axis}", "1", f"scale of the specific force {axis} "
                          f"(beyond gravity) reproduced", **NON_NEGATIVE),
            ParameterInfo(f"washout.break_{axis}", "rad/s", f"{axis}: natural frequency of "
                          f"the 2nd-order high-pass", **POSITIVE),
            ParameterInfo(f"washout.damping_{axis}", "1", f"{axis}: damping ratio of the "
                          f"2nd-order high-pass", **POSITIVE),
            ParameterInfo(f"washout.return_{axis}", "rad/s", f"{axis}: break of the 1st-order "
                          f"high-pass returning the position to neutral", **POSITIVE),
        ]
    for axis in _ROTATIONS:
        rows += [
            ParameterInfo(f"washout.gain_{axis}", "1", f"scale of the {axis} rate reproduced",
                          **NON_NEGATIVE),
            ParameterInfo(f"washout.break_{axis}", "rad/s", f"{axis}: natural frequency of "
                          f"the 2nd-order high-pass on the rate", **POSITIVE),
            ParameterInfo(f"washout.damping_{axis}", "1", f"{axis}: damping ratio of that "
                          f"high-pass", **POSITIVE),
        ]
    rows += [
        ParameterInfo("washout.tilt_break", "rad/s", "natural frequency of the tilt low-pass",
                      **POSITIVE),
        ParameterInfo("washout.tilt_damping", "1", "damping ratio of the tilt low-pass, >= 1",
                      minimum=1.0),
        ParameterInfo("washout.tilt_rate_limit", "rad/s", "largest tilt-coordination rate",
                      **POSITIVE, display_unit="deg/s"),
        ParameterInfo("washout.tilt_limit", "rad", "largest combined tilt-coordination angle "
                      "(cab z axis from vertical; the direction is kept)", **POSITIVE,
                      maximum=math.pi / 2, open_maximum=True, display_unit="deg"),
        ParameterInfo("washout.pilot_x", "m", "pilot's head, x in the platform frame"),
        ParameterInfo("washout.pilot_y", "m", "pilot's head, y in the platform frame"),
        ParameterInfo("washout.pilot_z", "m", "pilot's head, z in the platform frame"),
        ParameterInfo("washout.stroke_margin", "m", "distance the safety layer keeps from "
                      "the stroke ends", **NON_NEGATIVE),
    ]
    return tuple(rows)


@dataclass(frozen=True)
class WashoutParameters:
    """Gains, filter breaks, tilt limits, the pilot's station and the safety margin.

    Parameters
    ----------
    gain_x, gain_y, gain_z : float
        Scale of the aircraft's specific force (beyond gravity) reproduced, [1], >= 0.
    break_x, break_y, break_z : float
        Natural frequency of the second-order high-pass of each translational channel
        [rad/s], > 0.
    damping_x, damping_y, damping_z : float
        Its damping ratio [1], > 0.
    return_x, return_y, return_z : float
        Break of the further first-order high-pass that washes the position back to
        neutral [rad/s], > 0.
    gain_roll, gain_pitch, gain_yaw : float
        Scale of the body rates reproduced [1], >= 0.
    break_roll, break_pitch, break_yaw : float
        Natural frequency of the second-order high-pass of each rotational channel [rad/s].
    damping_roll, damping_pitch, damping_yaw : float
        Its damping ratio [1], > 0.
    tilt_break : float
        Natural frequency of the tilt-coordination low-pass [rad/s], > 0.
    tilt_damping : float
        Its damping ratio, >= 1: a low-pass without overshoot never moves faster than its
        rate-limited input, so the tilt rate stays within ``tilt_rate_limit``.
    tilt_rate_limit : float
        Largest tilt rate [rad/s], > 0 (default 3°/s).
    tilt_limit : float
        Largest combined tilt [rad], in (0, pi/2): the angle between the cab's z axis and the
        vertical that tilt coordination may reach. The horizontal specific force it stands in
        for is shortened to ``g sin(tilt_limit)`` in its own direction, so roll and pitch
        are limited together, not each on its own.
    pilot_x, pilot_y, pilot_z : float
        The pilot's head (where the cues are felt) in the platform frame [m].
    stroke_margin : float
        Distance the safety layer keeps from either end of the stroke [m], >= 0.
    """

    gain_x: float = 0.5
    gain_y: float = 0.5
    gain_z: float = 0.5
    break_x: float = 2.5
    break_y: float = 2.5
    break_z: float = 3.0
    damping_x: float = 1.0
    damping_y: float = 1.0
    damping_z: float = 1.0
    return_x: float = 0.5
    return_y: float = 0.5
    return_z: float = 0.5
    gain_roll: float = 0.5
    gain_pitch: float = 0.5
    gain_yaw: float = 0.5
    break_roll: float = 1.0
    break_pitch: float = 1.0
    break_yaw: float = 0.7
    damping_roll: float = 1.0
    damping_pitch: float = 1.0
    damping_yaw: float = 1.0
    tilt_break: float = 3.0
    tilt_damping: float = 1.0
    tilt_rate_limit: float = math.radians(3.0)
    tilt_limit: float = math.radians(10.0)
    pilot_x: float = 0.0
    pilot_y: float = 0.0
    pilot_z: float = 1.2
    stroke_margin: float = 0.01

    def __post_init__(self) -> None:
        for name in (f"gain_{a}" for a in _AXES + _ROTATIONS):
            self._set(name, _validate.non_negative(f"washout.{name}", getattr(self, name)))
        positive = [f"{kind}_{a}" for kind in ("break", "damping", "return") for a in _AXES]
        positive += [f"{kind}_{a}" for kind in ("break", "damping") for a in _ROTATIONS]
        positive += ["tilt_break", "tilt_rate_limit", "tilt_limit"]
        for name in positive:
            self._set(name, _validate.positive(f"washout.{name}", getattr(self, name)))
        damping = _validate.positive("washout.tilt_damping", self.tilt_damping)
        if damping < 1.0:
            raise ValueError(
                f"washout.tilt_damping must be at least 1 (no overshoot, so the tilt rate "
                f"stays within washout.tilt_rate_limit), got {damping}"
            )
        self._set("tilt_damping", damping)
        if self.tilt_limit >= math.pi / 2:
            raise ValueError(f"washout.tilt_limit must be below pi/2 rad, got {self.tilt_limit}")
        for name in ("pilot_x", "pilot_y", "pilot_z"):
            self._set(name, _validate.finite(f"washout.{name}", getattr(self, name)))
        self._set("stroke_margin",
                  _validate.non_negative("washout.stroke_margin", self.stroke_margin))

    def _set(self, name: str, value: float) -> None:
        object.__setattr__(self, name, value)

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The dotted names ``washout.<field>``, in field order."""
        return tuple(f"washout.{item.name}" for item in dataclasses.fields(cls))

    def parameters(self) -> dict[str, float]:
        """The parameters as ``{"washout.gain_x": 0.5, ...}``."""
        return {f"washout.{item.name}": getattr(self, item.name)
                for item in dataclasses.fields(self)}

    @classmethod
    def from_parameters(cls, values: dict[str, Any],
                        base: WashoutParameters | None = None) -> WashoutParameters:
        """Parameters from dotted names (``washout.`` prefix optional); others keep ``base``.

        Raises
        ------
        ValueError
            For an unknown name or a bad value, naming it.
        """
        base = cls() if base is None else base
        fields = {item.name for item in dataclasses.fields(cls)}
        changes = {}
        for key, value in values.items():
            name = key[len("washout."):] if key.startswith("washout.") else key
            if name not in fields:
                raise ValueError(f"unknown washout parameter: {key}")
            changes[name] = value
        return dataclasses.replace(base, **changes)

    @classmethod
    def from_file(cls, path: str | PathLike) -> WashoutParameters:
        """The ``[washout]`` table of a TOML configuration (defaults where absent);
        ``ValueError`` names the file and the bad or unknown key."""
        try:
            return cls.from_parameters(files.read_tables(path)[1])
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None

    def to_toml(self) -> str:
        """This as a ``[washout]`` TOML table, to append to a platform file."""
        return files.dumps(self.parameters())

    @property
    def pilot_station(self) -> tuple[float, float, float]:
        """``(pilot_x, pilot_y, pilot_z)`` in the platform frame [m]."""
        return (self.pilot_x, self.pilot_y, self.pilot_z)


#: Name, unit and meaning of every washout parameter (files, FMU, GUI), in field order.
WASHOUT_PARAMETERS: tuple[ParameterInfo, ...] = tuple(
    sorted(_info(), key=lambda info: WashoutParameters.names().index(info.name)))
