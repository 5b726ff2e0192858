"""The design variables: platform parameters a design may vary, each between bounds, from a
file or about a seed layout."""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from typing import TYPE_CHECKING

from hexamodel.analysis.cluster import check_order, finite_bound, read_bounds

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


#: Parameters a design may vary (as the platform file spells them).
DESIGN_PARAMETERS = (
    "base.radius", "base.pair_offset", "base.joint_height",
    "platform.radius", "platform.pair_offset", "platform.joint_depth",
    "neutral_height", "actuator.min_length", "actuator.max_length",
    "drive.lead", "drive.gear_ratio",
)


@dataclass(frozen=True)
class DesignVariable:
    """One platform parameter the design may change, between bounds.

    Parameters
    ----------
    name : str
        A dotted name of :data:`DESIGN_PARAMETERS` (``"base.radius"``).
    low, high : float
        Bounds, ``low < high``, in the parameter's unit.
    """

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        if self.name not in DESIGN_PARAMETERS:
            raise ValueError(f"{self.name!r} is not a design parameter; known: "
                             f"{', '.join(DESIGN_PARAMETERS)}")
        for bound in ("low", "high"):
            object.__setattr__(self, bound, finite_bound(self.name, bound, getattr(self, bound)))
        check_order(self.name, self.low, self.high)


def read_variables(path: str | PathLike) -> tuple[DesignVariable, ...]:
    """Design variables from a TOML file: one table per parameter, ``["base.radius"]`` with
    ``min = ...`` and ``max = ...``; ``ValueError`` naming the file and the table
    (:func:`hexamodel.analysis.cluster.read_bounds`)."""
    return read_bounds(path, DesignVariable, "design variables")


def default_variables(platform: Platform) -> tuple[DesignVariable, ...]:
    """The default design variables about a starting platform (a seed layout).

    The radii and the base pair offset within ±15 % of the start, the platform pair offset
    within ±50 % (it is small), the neutral height and both stroke ends within ±0.1 m, and,
    with a drive, its lead within ±50 %.
    """
    values = platform.parameters()
    if "base.radius" not in values:
        raise ValueError("the default design variables need a seed layout (base.radius ...); "
                         "give --variables for a platform with explicit joints")

    def around(name: str, low: float, high: float) -> DesignVariable:
        a, b = sorted((low, high))
        return DesignVariable(name, a, b)

    variables = [
        around("base.radius", 0.85 * values["base.radius"], 1.15 * values["base.radius"]),
        around("base.pair_offset", 0.85 * values["base.pair_offset"],
               1.15 * values["base.pair_offset"]),
        around("platform.radius", 0.85 * values["platform.radius"],
               1.15 * values["platform.radius"]),
        around("platform.pair_offset", 0.5 * values["platform.pair_offset"],
               1.5 * values["platform.pair_offset"]),
        around("neutral_height", values["neutral_height"] - 0.1, values["neutral_height"] + 0.1),
        around("actuator.min_length", values["actuator.min_length"] - 0.1,
               values["actuator.min_length"] + 0.1),
        around("actuator.max_length", values["actuator.max_length"] - 0.1,
               values["actuator.max_length"] + 0.1),
    ]
    if platform.drive is not None:
        variables.append(around("drive.lead", 0.5 * platform.drive.lead,
                                1.5 * platform.drive.lead))
    return tuple(variables)
