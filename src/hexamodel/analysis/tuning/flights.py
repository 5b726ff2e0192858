"""The flights a tuning is judged on: aircraft motion at the pilot, from JSBSim (flown once,
cached) or a CSV file, each with its run-in and scored window."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

import numpy as np

from hexamodel.cueing.aircraft import AircraftMotion

#: Seconds of a JSBSim flight cued before its window by default (:func:`load_flights`).
#: Measured on the AH-1S flight test (window 110-170 s, against a run-in from 0 s, where the
#: aircraft stands on the ground at rest): with 30 s every leg usage and the perception total
#: agree to 2e-4 (relative) even for the slowest filters of the default bounds, and to 3e-5
#: with the default washout; a window cued from rest overstated the speed usage 17 times.
RUN_IN = 30.0


@dataclass(frozen=True)
class Flight:
    """One flight of the set: the aircraft's motion at the pilot, its window and its weight.

    Parameters
    ----------
    name : str
    motion : AircraftMotion
        Evenly sampled, at least 2 samples: specific force [m/s²] and body rates [rad/s],
        aircraft body axes; the run-in, then the window.
    weight : float
        Its weight in the objective, >= 0.
    start : float, optional
        Time [s] of the window's first sample; the samples before it are the run-in, cued
        and perceived (so the window starts from the state the cueing, the legs and the
        perception have at that time in the flight) but neither scored nor counted against
        the limits. Default: the first sample (no run-in: cued from rest).
    """

    name: str
    motion: AircraftMotion = field(repr=False)
    weight: float = 1.0
    start: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.motion, AircraftMotion):
            raise ValueError(f"flight {self.name!r}: motion must be an AircraftMotion")
        if self.motion.time.size < 2:
            raise ValueError(f"flight {self.name!r}: needs at least 2 samples")
        self.motion.step  # noqa: B018 (refuses uneven samples, naming the first)
        weight = self.weight
        if isinstance(weight, bool | str) or not (math.isfinite(float(weight))
                                                  and float(weight) >= 0):
            raise ValueError(f"flight {self.name!r}: weight must be a finite number >= 0, got "
                             f"{weight!r}")
        object.__setattr__(self, "weight", float(weight))
        if self.start is not None:
            start = self.start
            if isinstance(start, bool | str) or not math.isfinite(float(start)):
                raise ValueError(f"flight {self.name!r}: start must be a finite time, got "
                                 f"{start!r}")
            object.__setattr__(self, "start", float(start))
            if self.motion.time.size - self.first < 2:
                raise ValueError(f"flight {self.name!r}: start {start:g} s leaves fewer than "
                                 f"2 samples (the flight ends at {self.motion.time[-1]:g} s)")

    @property
    def first(self) -> int:
        """Index of the window's first sample (the run-in's length in samples)."""
        if self.start is None:
            return 0
        time = self.motion.time
        return int(np.searchsorted(time, self.start - 0.5 * self.motion.step))

    @property
    def window(self) -> AircraftMotion:
        """The scored samples (times unchanged)."""
        k, m = self.first, self.motion
        return AircraftMotion(m.time[k:], m.specific_force[k:], m.angular_rate[k:])


def parse_jsbsim(spec: str) -> tuple[str, int | None]:
    """``"NAME[:VARIANT]"`` as ``(script, variant or None)``; ``ValueError`` naming it."""
    script, _, variant = str(spec).partition(":")
    if not script:
        raise ValueError(f"--jsbsim {spec!r}: give NAME[:VARIANT]")
    if not variant:
        return script, None
    try:
        return script, int(variant)
    except ValueError:
        raise ValueError(f"--jsbsim {spec!r}: the variant must be an integer") from None


def _cache_name(script: str, variant: int | None, end: float, step: float) -> str:
    """The cached flight's file name: script, variant, end, step and the sampling's version
    (a flight kept by an earlier version is flown again)."""
    from hexamodel.io.jsbsim import SAMPLING_VERSION

    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", Path(script).stem)
    part = "" if variant is None else f"-v{variant}"
    return f"{stem}{part}-0-{end:g}s-{step:g}-r{SAMPLING_VERSION}.csv"


def fly_window(spec: str, start: float = 0.0, duration: float = 60.0, step: float = 0.01,
               cache: str | PathLike | None = None, run_in: float = 0.0) -> AircraftMotion:
    """A JSBSim script (``"NAME[:VARIANT]"``) flown from 0 to ``start + duration`` [s],
    kept from ``start - run_in`` on (at most from 0; times unchanged).

    A flight is flown once: with ``cache`` the whole flight (from 0) is written there as an
    aircraft-motion CSV and always read back from that file (its numbers round-trip
    exactly), so a cached and a fresh flight are the same, whatever window is cut from it.
    """
    from hexamodel.io.aircraft_files import read_aircraft_motion, write_aircraft_motion

    script, variant = parse_jsbsim(spec)
    for label, value, low in (("start", start, 0.0), ("duration", duration, None),
                              ("step", step, None), ("run_in", run_in, 0.0)):
        if not math.isfinite(value) or (value < low if low is not None else value <= 0):
            raise ValueError(f"{label} must be finite and {'>= 0' if low is not None else '> 0'}"
                             f", got {value}")
    path = None if cache is None else Path(cache) / _cache_name(script, variant,
                                                                 start + duration, step)
    if path is not None and path.is_file():
        motion = read_aircraft_motion(path)
    else:
        from hexamodel.io.jsbsim import VARIANT_PROPERTY, fly

        properties = {} if variant is None else {VARIANT_PROPERTY: variant}
        motion = fly(script, start + duration, step, properties).motion
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_aircraft_motion(path, motion)
            motion = read_aircraft_motion(path)
    if np.count_nonzero(motion.time >= start - 0.5 * step) < 2:
        raise ValueError(f"{spec}: the flight ended at {motion.time[-1]:g} s, before "
                         f"{start:g} s")
    keep = motion.time >= start - run_in - 0.5 * step
    return AircraftMotion(motion.time[keep], motion.specific_force[keep],
                          motion.angular_rate[keep])


def load_flights(jsbsim: Sequence[str] = (), motions: Sequence[str | PathLike] = (),
                 start: float = 0.0, duration: float = 60.0, step: float = 0.01,
                 cache: str | PathLike | None = None,
                 weights: dict[str, float] | None = None,
                 run_in: float = RUN_IN) -> tuple[Flight, ...]:
    """The flight set: JSBSim scripts ``"NAME[:VARIANT]"`` (:func:`fly_window`, named as
    given; scored from ``start`` for ``duration`` after a run-in of ``run_in`` seconds, at
    most from 0) and aircraft-motion CSV files (named by their stem; scored whole, cued from
    rest at their first sample); ``weights`` by name (default 1; an unknown name is an
    error)."""
    from hexamodel.io.aircraft_files import read_aircraft_motion

    named: list[tuple[str, AircraftMotion, float | None]] = []
    for spec in jsbsim:
        named.append((str(spec), fly_window(spec, start, duration, step, cache, run_in),
                      start))
    for path in motions:
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"--motion: no such file: {path}")
        named.append((path.stem, read_aircraft_motion(path), None))
    names = [name for name, _, _ in named]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValueError(f"flights repeat: {', '.join(repeated)}")
    weights = dict(weights or {})
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise ValueError(f"weights for unknown flights: {', '.join(unknown)} (flights: "
                         f"{', '.join(names)})")
    return tuple(Flight(name, motion, weights.get(name, 1.0), window)
                 for name, motion, window in named)
