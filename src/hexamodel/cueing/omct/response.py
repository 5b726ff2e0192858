"""The measurement: the fundamental and distortion of a signal over whole periods (a
single-bin DFT), and a run's gain, phase and distortion from the simulator's motion."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.cueing.aircraft import attitude_to_platform
from hexamodel.cueing.omct.definition import OmctTest

if TYPE_CHECKING:
    from hexamodel.cueing.omct.commanded import Commands


def fundamental(signal: np.ndarray, time: np.ndarray, omega: float) -> tuple[complex, float]:
    """Fundamental and distortion of ``signal`` over whole periods (time first).

    Parameters
    ----------
    signal : (N, ...)
        Samples over whole periods of ``omega`` (evenly spaced, none repeated).
    time : (N,)
        [s].
    omega : float
        [rad/s].

    Returns
    -------
    coefficient : complex array (...)
        ``Y`` with ``signal ≈ mean + Re(Y exp(i omega t))``.
    distortion : array (...)
        RMS of the rest over the fundamental's RMS (``inf`` for a zero fundamental).
    """
    signal = np.asarray(signal, dtype=float)
    rotor = np.exp(-1j * omega * time).reshape((-1,) + (1,) * (signal.ndim - 1))
    coefficient = 2.0 * np.mean(signal * rotor, axis=0)
    rest = signal - signal.mean(axis=0) - np.real(coefficient * np.conj(rotor))
    with np.errstate(divide="ignore", invalid="ignore"):
        distortion = np.sqrt(np.mean(rest**2, axis=0)) / (np.abs(coefficient) / np.sqrt(2.0))
    return coefficient, distortion


def _output_signal(test: OmctTest, pose: np.ndarray, force: np.ndarray) -> np.ndarray:
    """The test's output from the simulator's relative pose (..., 6) and cue force (..., 3)."""
    if test.output in ("phi", "theta", "psi"):
        return attitude_to_platform(pose[..., 3:])[..., ("phi", "theta", "psi").index(
            test.output)]
    return force[..., ("f_x", "f_y", "f_z").index(test.output)]

@dataclass(frozen=True)
class OmctPoint:
    """One run's result: its gain, phase [deg], distortion and the limits that acted."""

    gain: float
    phase_deg: float
    distortion: float
    limits: tuple[str, ...]


def measured_points(commands: Commands, tests, poses, forces) -> list[OmctPoint]:
    """Gain, phase and distortion per test from the simulator's relative poses (T, N, 6) and
    cue forces (T, N, 3) on the frequency's own sample grid (rows before the platform
    simulation's start may be NaN)."""
    window = slice(commands.start, commands.end)
    time = commands.inputs[0].time[window]
    omega = commands.omega
    points = []
    for i, test in enumerate(tests):
        u, _ = fundamental(commands.inputs[i].signal[window], time, omega)
        y, distortion = fundamental(_output_signal(test, poses[window, i], forces[window, i]),
                                    time, omega)
        ratio = y / u
        phase = float(np.degrees(np.angle(ratio)))
        if phase <= -180.0:
            phase += 360.0
        points.append(OmctPoint(float(abs(ratio)), phase, float(distortion),
                                tuple(commands.limits[i])))
    return points
