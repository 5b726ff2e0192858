"""The default bounds of the free parameters, one table per algorithm (the one place to
extend them)."""

from __future__ import annotations

import math

#: The classical washout's default free parameters: name and bounds (widened to hold the
#: starting value).
DEFAULT_BOUNDS: dict[str, tuple[float, float]] = {
    **{f"washout.gain_{axis}": (0.1, 1.0) for axis in ("x", "y", "z", "roll", "pitch", "yaw")},
    **{f"washout.break_{axis}": (0.5, 6.0) for axis in ("x", "y", "z")},
    **{f"washout.break_{axis}": (0.1, 3.0) for axis in ("roll", "pitch", "yaw")},
    "washout.tilt_rate_limit": (math.radians(1.5), math.radians(6.0)),
}

#: The MPC's default free parameters: name and bounds (widened to hold the starting value),
#: the one table to extend. The weights are relative to the specific force's (which stays
#: 1: scaling every weight alike changes nothing), a decade either side of the defaults; the
#: attitude's roll and pitch weights stay 0 (the cab free to tilt). The washout's gains are
#: the scales of the MPC's reference (the aircraft's motion times ``washout.gain_*``).
MPC_BOUNDS: dict[str, tuple[float, float]] = {
    "mpc.weight_rate": (2.0, 200.0),
    "mpc.weight_position": (0.02, 2.0),
    "mpc.weight_velocity": (0.005, 0.5),
    "mpc.weight_attitude[2]": (0.2, 20.0),
    "mpc.weight_angular_velocity": (0.005, 0.5),
    "mpc.weight_terminal": (0.1, 10.0),
    **{f"washout.gain_{axis}": (0.1, 1.0) for axis in ("x", "y", "z", "roll", "pitch", "yaw")},
}
