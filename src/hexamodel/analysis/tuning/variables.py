"""The free parameters of a tuning: each between bounds, from a file or the defaults."""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from typing import TYPE_CHECKING

from hexamodel.analysis.cluster import check_order, finite_bound, read_bounds
from hexamodel.analysis.tuning.bounds import DEFAULT_BOUNDS, MPC_BOUNDS
from hexamodel.analysis.tuning.parameters import (
    ALGORITHMS,
    TUNABLE,
    log_scale,
    mpc_class,
    mpc_parameters,
    mpc_tunable,
    mpc_values,
)
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters


@dataclass(frozen=True)
class TuningVariable:
    """One parameter the tuning may change, between bounds.

    Parameters
    ----------
    name : str
        A washout parameter of :data:`TUNABLE` (``"washout.gain_x"``; the ``washout.``
        prefix may be left out) or an MPC parameter of :func:`mpc_tunable`
        (``"mpc.weight_rate"``, ``"mpc.weight_attitude[2]"``; for ``algorithm="mpc"``).
    low, high : float
        Bounds, ``low < high``, in the parameter's unit; both must be valid values of the
        parameter (e.g. ``washout.tilt_damping >= 1``).

    Attributes
    ----------
    log : bool
        Searched on a log scale (the filters' break frequencies, the MPC's weights and
        prediction time constants).
    """

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        name = str(self.name)
        if not name.startswith(("washout.", "mpc.")):
            name = f"washout.{name}"
        if name.startswith("mpc."):
            known = mpc_tunable()
            if name not in known:
                raise ValueError(f"{self.name!r} is not an MPC parameter that can be tuned; "
                                 f"known: {', '.join(known)}")
        elif name not in TUNABLE:
            raise ValueError(f"{self.name!r} is not a washout parameter that can be tuned; "
                             f"known: {', '.join(TUNABLE)}")
        object.__setattr__(self, "name", name)
        for bound in ("low", "high"):
            value = finite_bound(name, bound, getattr(self, bound))
            object.__setattr__(self, bound, value)
            try:
                if name.startswith("mpc."):
                    mpc_parameters({name: value}, mpc_class()())
                else:
                    WashoutParameters.from_parameters({name: value})
            except ValueError as error:
                raise ValueError(f"[{name!r}] {'min' if bound == 'low' else 'max'}: "
                                 f"{error}") from None
        check_order(name, self.low, self.high)

    @property
    def log(self) -> bool:
        return log_scale(self.name) and self.low > 0

    @property
    def algorithm(self) -> str:
        """``"mpc"`` for an MPC parameter, ``"classical"`` for a washout parameter (which the
        MPC reads too: its reference's gains, tilt limit and fallback)."""
        return "mpc" if self.name.startswith("mpc.") else "classical"


def read_variables(path: str | PathLike) -> tuple[TuningVariable, ...]:
    """Free parameters from a TOML file: ``["washout.gain_x"]`` (or ``["mpc.weight_rate"]``)
    with ``min = ...`` and ``max = ...`` per parameter; ``ValueError`` naming the file and the
    table."""
    return read_bounds(path, TuningVariable, "parameters to tune")


def default_variables(start: WashoutParameters | None = None, algorithm: str = "classical",
                      mpc: MpcParameters | None = None) -> tuple[TuningVariable, ...]:
    """The default free parameters of ``algorithm``, each widened to hold the start's value.

    ``"classical"``: :data:`DEFAULT_BOUNDS`, the six gains in [0.1, 1], the translational
    breaks in [0.5, 6] rad/s, the rotational ones in [0.1, 3] rad/s and the tilt rate limit in
    [1.5, 6] °/s. ``"mpc"``: :data:`MPC_BOUNDS` about ``mpc`` (default ``MpcParameters()``);
    a per-axis field the table names whole whose start has unequal components is tuned by
    component instead (``mpc.weight_rate[0]`` ... ``[2]``, each with the field's bounds).
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                         f"{algorithm!r}")
    values = (WashoutParameters() if start is None else start).parameters()
    table = dict(DEFAULT_BOUNDS)
    if algorithm == "mpc":
        mpc = mpc_class()() if mpc is None else mpc
        table = {}
        for name, bounds in MPC_BOUNDS.items():
            value = getattr(mpc, name[4:], None) if name.startswith("mpc.") else None
            if isinstance(value, tuple) and len(set(value)) > 1:
                table.update({f"{name}[{k}]": bounds for k in range(len(value))})
            else:
                table[name] = bounds
        values.update(mpc_values(mpc, [name for name in table if name.startswith("mpc.")]))
    return tuple(TuningVariable(name, min(low, values[name]), max(high, values[name]))
                 for name, (low, high) in table.items())
