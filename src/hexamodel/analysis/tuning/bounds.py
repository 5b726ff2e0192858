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
#: the one table to extend: the MPC's own weights, prediction time constants and reference
#: scales, a decade or so either side of the defaults. The surge force's weight stays as it
#: is (scaling every weight alike changes nothing: the others are relative to it); the
#: attitude's roll and pitch weights stay 0 (the cab free to tilt).
MPC_BOUNDS: dict[str, tuple[float, float]] = {
    "mpc.weight_force[1]": (1.0, 100.0),
    "mpc.weight_force[2]": (0.1, 10.0),
    "mpc.weight_rate[0]": (20.0, 2000.0),
    "mpc.weight_rate[1]": (2.0, 200.0),
    "mpc.weight_rate[2]": (180.0, 18000.0),
    "mpc.weight_position": (0.06, 6.0),
    "mpc.weight_velocity": (0.015, 1.5),
    "mpc.weight_attitude[2]": (0.06, 6.0),
    "mpc.weight_angular_velocity": (0.015, 1.5),
    "mpc.weight_jerk": (0.01, 1.0),
    "mpc.prediction_time_force": (0.15, 60.0),
    "mpc.prediction_time_rate": (0.5, 30.0),
    "mpc.onset_time_force[2]": (0.25, 8.0),
    "mpc.scale_force": (0.5, 1.0),
    "mpc.scale_rate": (0.5, 1.0),
}
