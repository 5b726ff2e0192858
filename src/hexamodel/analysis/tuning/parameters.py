"""The parameters a tuning can free, by name: the washout's (:data:`TUNABLE`) and the MPC's
(``mpc.<field>``, ``mpc.<field>[k]``), read from and written to TOML, and the algorithms."""

from __future__ import annotations

import dataclasses
import importlib.util
import re
import sys
from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hexamodel.model import files
from hexamodel.model.washout_parameters import WashoutParameters

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

if TYPE_CHECKING:
    from hexamodel.cueing.mpc import MpcParameters


#: The cueing algorithms that can be tuned.
ALGORITHMS = ("classical", "mpc")

#: Washout parameters that may be tuned (the pilot's station and the safety layer's stroke
#: margin are properties of the simulator, not of the cueing, and stay the start's).
TUNABLE = tuple(name for name in WashoutParameters.names()
                if not name.startswith("washout.pilot_") and name != "washout.stroke_margin")


def log_scale(name: str) -> bool:
    """Frequencies (breaks, returns), the MPC's weights and its prediction time constants are
    searched on a log scale, the rest linearly."""
    return bool(re.match(r"washout\.(break_|return_|tilt_break$)|mpc\.(weight_|prediction_time_)",
                         name))


# -- the MPC's parameters by name ----------------------------------------------------------

#: ``MpcParameters`` fields that are not tuned: solver settings and the margins kept for the
#: solver's tolerance, not choices of the cueing.
MPC_FIXED = ("tolerance", "budget", "backoff", "speed_backoff")

_COMPONENT = re.compile(r"^mpc\.([a-z_0-9]+)(?:\[([0-2])\])?$")


def mpc_class() -> type[MpcParameters]:
    from hexamodel.cueing.mpc import MpcParameters

    return MpcParameters


def mpc_tunable() -> tuple[str, ...]:
    """The MPC parameters that may be tuned: ``mpc.<field>`` for every ``MpcParameters``
    field that is a number (and not in :data:`MPC_FIXED`), and for the per-axis fields (three
    numbers) also each component ``mpc.<field>[0]`` ... ``[2]`` (``mpc.<field>`` sets the
    three alike)."""
    names = []
    defaults = mpc_class()()
    for item in dataclasses.fields(defaults):
        value = getattr(defaults, item.name)
        if item.name in MPC_FIXED or isinstance(value, bool):
            continue
        if isinstance(value, float):
            names.append(f"mpc.{item.name}")
        elif isinstance(value, tuple) and len(value) == 3:
            names += [f"mpc.{item.name}"] + [f"mpc.{item.name}[{k}]" for k in range(3)]
    return tuple(names)


def mpc_values(mpc: MpcParameters, names: Sequence[str]) -> dict[str, float]:
    """The values of ``mpc``'s parameters ``names`` (of :func:`mpc_tunable`); a per-axis field
    named whole must have its three components alike (``ValueError`` otherwise)."""
    values = {}
    for name in names:
        field_name, component = _COMPONENT.match(name).groups()   # type: ignore[union-attr]
        value = getattr(mpc, field_name)
        if isinstance(value, tuple):
            if component is not None:
                value = value[int(component)]
            elif len(set(value)) != 1:
                raise ValueError(f"{name}: the start's three components differ ({value}); "
                                 f"tune them as {name}[0], [1] and [2]")
            else:
                value = value[0]
        values[name] = float(value)
    return values


def mpc_parameters(values: dict[str, float], base: MpcParameters) -> MpcParameters:
    """``base`` with the parameters ``values`` (``{"mpc.weight_rate": 10.0, ...}``, names of
    :func:`mpc_tunable`) changed; ``ValueError`` naming a bad one."""
    changes: dict[str, Any] = {}
    for name, value in values.items():
        match = _COMPONENT.match(name)
        if match is None:
            raise ValueError(f"{name!r} is not an MPC parameter (mpc.<field> or "
                             f"mpc.<field>[i])")
        field_name, component = match.groups()
        current = changes.get(field_name, getattr(base, field_name))
        if component is not None:
            parts = list(current)
            parts[int(component)] = float(value)
            changes[field_name] = tuple(parts)
        else:
            changes[field_name] = float(value)
    return dataclasses.replace(base, **changes)


def read_mpc_parameters(path: str | PathLike, base: MpcParameters | None = None
                        ) -> MpcParameters:
    """The ``[mpc]`` table of a TOML file (``mpc.toml`` of a tuning run) as ``MpcParameters``
    (``base``'s, default the defaults, where absent); ``ValueError`` naming the file and the
    bad or unknown key."""
    MpcParameters = mpc_class()
    path = Path(path)
    try:
        document = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{path}: not valid TOML: {error}") from None
    table = document.get("mpc", {})
    known = {item.name for item in dataclasses.fields(MpcParameters)}
    unknown = sorted(set(table) - known) + sorted(set(document) - {"mpc"})
    if unknown or not isinstance(table, dict):
        raise ValueError(f"{path}: unknown key(s) {', '.join(unknown)}; give an [mpc] table "
                         f"of MpcParameters fields")
    values = {key: tuple(value) if isinstance(value, list) else value
              for key, value in table.items()}
    try:
        return dataclasses.replace(MpcParameters() if base is None else base, **values)
    except (ValueError, TypeError) as error:
        raise ValueError(f"{path}: {error}") from None


#: ``MpcParameters`` fields that say how the MPC runs, not what it does: left out of a
#: tuning's ``mpc.toml``, so that the reader's own choice holds (``cue`` and ``omct`` run it
#: compiled; the tuning's evaluations do not compile, each set being a new problem).
MPC_HOW = ("compiled",)


def mpc_toml(mpc: MpcParameters) -> str:
    """``mpc`` as an ``[mpc]`` TOML table (:func:`read_mpc_parameters` reads it back); a
    field that is ``None`` (no budget: deterministic) is left out, so it reads back as the
    default, and so are :data:`MPC_HOW`'s, which keep the reader's ``base``."""
    values = {f"mpc.{item.name}": getattr(mpc, item.name) for item in dataclasses.fields(mpc)
              if getattr(mpc, item.name) is not None and item.name not in MPC_HOW}
    return ("# hexamodel MPC cueing parameters (hexamodel.cueing.mpc.MpcParameters)\n"
            + files.dumps(values))


def require(algorithm: str) -> None:
    """Refuse an unknown algorithm (``ValueError``) or one whose extra is missing
    (``ModuleNotFoundError`` naming it: the MPC needs CasADi, ``hexamodel[mpc]``)."""
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got "
                         f"{algorithm!r}")
    if algorithm == "mpc" and importlib.util.find_spec("casadi") is None:
        raise ModuleNotFoundError("the MPC cueing needs CasADi, which is not installed: "
                                  "pip install 'hexamodel[mpc]'", name="casadi")
