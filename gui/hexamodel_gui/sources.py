"""Where the GUI's trajectories come from: the core's built-in manoeuvres, a CSV file, or an
aircraft's motion (a flight CSV or a JSBSim run) cued onto the platform.

A source rebuilds its trajectory for a given platform and washout with ``make(platform,
washout)``, so that editing the platform (its neutral height, its stroke) re-anchors the motion
the way the core defines it. A :class:`TrajectorySource` ignores the washout; an
:class:`AircraftSource` runs the core's :func:`hexamodel.cueing.cue` (washout, safety layer,
pilot cues) and plays the commanded motion.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from hexamodel import Platform, Trajectory, WashoutParameters
from hexamodel.cueing.aircraft import AircraftMotion
from hexamodel.cueing.pipeline import CueingResult, cue
from hexamodel.io.aircraft_files import read_aircraft_motion
from hexamodel.io.trajectory_files import read_trajectory
from hexamodel.trajectories import manoeuvres

#: Prefix of ``--aircraft`` for a JSBSim flight: ``jsbsim:SCRIPT`` or ``jsbsim:SCRIPT:VARIANT``.
JSBSIM_PREFIX = "jsbsim:"
#: Sampling step of the JSBSim flights the GUI flies [s].
JSBSIM_STEP = 0.01

#: Sample rate of the built-in trajectories the GUI plays [Hz].
SAMPLE_RATE = 100.0


def builtin_names() -> list[str]:
    """Names of the core's built-in manoeuvres."""
    return manoeuvres.list_manoeuvres()


def default_name() -> str:
    """The built-in manoeuvre the GUI opens with."""
    return manoeuvres.DEFAULT_MANOEUVRE


@dataclass(frozen=True)
class TrajectorySource:
    """A named recipe for a trajectory: ``build(platform)`` gives it for that platform.

    ``build`` reads only the platform's neutral pose (a manoeuvre's or a file's motion is
    about it), so the last trajectory built is kept and given again while the neutral pose
    is the same: an edit of the payload, the legs or a limit does not rebuild it.
    """

    label: str
    build: Callable[[Platform], Trajectory]
    _last: list = field(default_factory=list, init=False, compare=False, repr=False)

    def make(self, platform: Platform,
             washout: WashoutParameters) -> tuple[Trajectory, CueingResult | None]:
        """The trajectory for ``platform`` (no cueing: ``washout`` is not used)."""
        neutral = platform.neutral_pose.tobytes()
        if not self._last or self._last[0] != neutral:
            self._last[:] = [neutral, self.build(platform)]
        return self._last[1], None


@dataclass(frozen=True)
class AircraftSource:
    """An aircraft's motion at the pilot (specific force and body rates, aircraft axes),
    played through the core's motion cueing."""

    label: str
    motion: AircraftMotion

    def make(self, platform: Platform,
             washout: WashoutParameters) -> tuple[Trajectory, CueingResult]:
        """The commanded motion for ``platform`` with ``washout``, and the cueing result;
        ``ValueError`` (the core's) if the cueing refuses them."""
        result = cue(platform, self.motion, washout)
        trajectory = Trajectory.from_relative(self.motion.time, result.pose, result.velocity,
                                              result.acceleration, platform.neutral_pose,
                                              self.label)
        return trajectory, result


def aircraft_csv(path: str | Path) -> AircraftSource:
    """Read a flight CSV (``t, f_x, f_y, f_z, p, q, r``) now; ``ValueError`` (the core's,
    naming the file, row and column) if it is bad, including samples that are not evenly
    spaced, which the washout needs."""
    path = Path(path)
    return AircraftSource(path.name, read_aircraft_motion(path))


def jsbsim_label(script: str, variant: int | None) -> str:
    """How a JSBSim flight is named in the GUI."""
    return f"JSBSim {Path(script).stem}" + ("" if variant is None else f" variant {variant}")


def jsbsim_flight(script: str, variant: int | None, duration: float,
                  progress: Callable[[float], None] | None = None,
                  step: float = JSBSIM_STEP) -> AircraftSource:
    """Fly a JSBSim script with the core's :func:`hexamodel.io.jsbsim.fly` (slow: run it
    on a worker); ``variant`` sets ``simulation/test-variant``."""
    from hexamodel.io.jsbsim import fly

    properties = {} if variant is None else {"simulation/test-variant": variant}
    run = fly(script, duration, step, properties, progress=progress)
    if run.motion.time.size < 2:
        raise ValueError(f"{script}: the JSBSim script ended before its first step")
    return AircraftSource(jsbsim_label(script, variant), run.motion)


def parse_jsbsim(spec: str) -> tuple[str, int | None]:
    """``jsbsim:SCRIPT[:VARIANT]`` as ``(script, variant)``; ``ValueError`` if malformed."""
    body = spec[len(JSBSIM_PREFIX):]
    script, _, variant = body.partition(":")
    if not script:
        raise ValueError(f"--aircraft: no script in {spec!r} (e.g. jsbsim:ah1s_flight_test)")
    if not variant:
        return script, None
    try:
        return script, int(variant)
    except ValueError:
        raise ValueError(f"--aircraft: the variant must be an integer, got {variant!r}") from None


def builtin(name: str) -> TrajectorySource:
    """A built-in trajectory by name; ``ValueError`` names the known ones if it is unknown."""
    names = builtin_names()
    if name not in names:
        raise ValueError(f"unknown trajectory {name!r}; built-in: {', '.join(names)}")
    return TrajectorySource(name, lambda platform: manoeuvres.manoeuvre(name, platform,
                                                                        SAMPLE_RATE))


def from_csv(path: str | Path, platform: Platform) -> TrajectorySource:
    """Read a trajectory CSV (poses relative to neutral) now; ``ValueError`` if it is bad.

    The file is read once; the source re-anchors its relative motion on whichever platform
    it is built for.
    """
    path = Path(path)
    loaded = read_trajectory(path, platform.neutral_pose)

    def build(target: Platform) -> Trajectory:
        return Trajectory.from_relative(
            loaded.time, loaded.relative_pose, loaded.velocity, loaded.acceleration,
            target.neutral_pose, loaded.name)

    return TrajectorySource(path.name, build)


def from_spec(spec: str | None, platform: Platform) -> TrajectorySource:
    """``--trajectory NAME|FILE.csv`` as a source (``None``: the default built-in)."""
    if spec is None:
        return builtin(default_name())
    if spec.lower().endswith(".csv"):
        if not Path(spec).is_file():
            raise ValueError(f"--trajectory: no such file: {spec}")
        return from_csv(spec, platform)
    return builtin(spec)
