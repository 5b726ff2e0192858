"""Design a platform: its geometry, stroke and drive chosen for a set of manoeuvres, Pareto-optimal.

A :class:`DesignProblem` names the design variables (platform parameters, each between bounds),
the objectives (from :data:`OBJECTIVES`, at least one; two or more give a Pareto front) and the
manoeuvre set (relative motions, :class:`Motion`). :meth:`DesignProblem.evaluate` flies one
design over the whole set at once (the manoeuvres' samples in one batch through
:func:`hexamodel.analysis.simulation.simulate`) and returns its objectives and constraints;
:func:`optimise` runs NSGA-II (pymoo) over many designs, the evaluations done by an evaluator:
:class:`SerialEvaluator` in this process, or :class:`DaskEvaluator` on a ``dask.distributed``
cluster. The run is seeded and checkpointed after every generation, so it can be resumed.

pymoo and Dask are imported only inside the functions that use them (``pip install
'hexamodel[design]'``); ``import hexamodel`` does not load them.

Constraints (:data:`CONSTRAINTS`) are values that are <= 0 when held, each a usage minus one:
the stroke, speed and force limits of every leg, the singularity threshold, the legs'
clearance and the joints' angle limits over every sample of every manoeuvre, and with a
``[drive]`` its ratings. A design is
feasible when each is at most ``-MARGIN`` (so a re-check by ``hexamodel simulate`` agrees even
after the file's round trip). A design the platform refuses (say, legs that cross at neutral)
is infeasible, its reason kept.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import pickle
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

# local_cluster and the evaluators are also this module's (design.local_cluster,
# design.SerialEvaluator, ...), as before they moved to the cluster module.
from hexamodel.analysis.cluster import (  # noqa: F401
    BoundedProblem,
    DaskEvaluator,
    SerialEvaluator,
    check_order,
    finite_bound,
    local_cluster,
    read_bounds,
)
from hexamodel.analysis.cluster import evaluate as evaluate_design  # noqa: F401
from hexamodel.analysis.envelope import excursions
from hexamodel.analysis.simulation import simulate
from hexamodel.analysis.workspace import constant_orientation_workspace, leg_clearances
from hexamodel.dynamics.drives import DriveSizing, drive_response, drive_sizing
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD
from hexamodel.trajectories.trajectory import Trajectory, sample_times

if TYPE_CHECKING:
    from hexamodel.analysis.simulation import SimulationResult
    from hexamodel.model.platform import Platform

Progress = Callable[[float], None]

#: A feasible design holds every constraint by at least this much (a fraction of the limit).
MARGIN = 1e-6

#: Objective and constraint value given to pymoo for a design that could not be evaluated.
PENALTY = 1e6

#: Parameters a design may vary (as the platform file spells them).
DESIGN_PARAMETERS = (
    "base.radius", "base.pair_offset", "base.joint_height",
    "platform.radius", "platform.pair_offset", "platform.joint_depth",
    "neutral_height", "actuator.min_length", "actuator.max_length",
    "drive.lead", "drive.gear_ratio",
)


# -- design variables ----------------------------------------------------------------------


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


# -- objectives and constraints ------------------------------------------------------------


@dataclass(frozen=True)
class Objective:
    """An objective a design can be judged by.

    Attributes
    ----------
    name, unit, description : str
    maximise : bool
        True for the objectives to be made large (pymoo is given their negatives).
    needs_drive : bool
    """

    name: str
    unit: str
    description: str
    maximise: bool = False
    needs_drive: bool = False


#: The objectives, by name.
OBJECTIVES: dict[str, Objective] = {objective.name: objective for objective in (
    Objective("peak_force", "N", "largest |leg force| over the manoeuvre set"),
    Objective("rms_torque", "N m", "largest RMS motor torque of a leg over a manoeuvre",
              needs_drive=True),
    Objective("workspace_volume", "m3", "constant-orientation workspace volume at zero "
              "rotation", maximise=True),
    Objective("envelope", "1", "smallest single-DOF excursion (12: six DOFs, both signs) as "
              "a fraction of the starting design's", maximise=True),
    Objective("condition", "1", "largest condition number over the manoeuvre set"),
)}


class DesignRun:
    """One design flown over the manoeuvre set (what constraints and objectives read).

    Attributes
    ----------
    platform : Platform
    result : SimulationResult
        The whole set as one trajectory, (T, 6) arrays.
    slices : tuple of slice
        Each manoeuvre's samples in ``result``.
    """

    def __init__(self, problem: DesignProblem, platform: Platform, result: SimulationResult,
                 slices: tuple[slice, ...]):
        self.problem = problem
        self.platform = platform
        self.result = result
        self.slices = slices

    @cached_property
    def clearance(self) -> np.ndarray:
        """Smallest distance between two legs' axes per sample, (T,) [m]."""
        return leg_clearances(self.platform, self.result.trajectory.pose)

    @cached_property
    def drive(self) -> tuple[DriveSizing, ...]:
        """The drive's duty over each manoeuvre (empty without a drive)."""
        drive = self.platform.drive
        if drive is None:
            return ()
        result = self.result
        response = drive_response(drive, result.forces, result.velocities,
                                  result.accelerations)
        sizings = []
        for part in self.slices:
            one = type(response)(**{name: getattr(response, name)[part]
                                    for name in response.__dataclass_fields__})
            sizings.append(drive_sizing(drive, result.time[part], one))
        return tuple(sizings)


def _drive_usage(run: DesignRun, duty: str, rating: str) -> float:
    value = max(float(np.max(getattr(sizing, duty))) for sizing in run.drive)
    return value / getattr(run.platform.drive, rating) - 1.0


@dataclass(frozen=True)
class Constraint:
    """A constraint on a design: ``value(run) <= 0`` when held (a usage minus one)."""

    name: str
    description: str
    value: Callable[[DesignRun], float]
    needs_drive: bool = False


def _stroke(run: DesignRun) -> float:
    actuator = run.platform.actuator
    lengths = run.result.lengths
    beyond = max(float(np.max(actuator.min_length - lengths)),
                 float(np.max(lengths - actuator.max_length)))
    return beyond / actuator.stroke


def _joint_angle(run: DesignRun) -> float:
    """The largest joint angle over the run as a fraction of its side's limit, minus one
    (the sides without a limit count against ``pi/2``, which no leg of a platform reaches)."""
    limits, result = run.platform.joint_limits, run.result
    return max(float(np.max(result.base_joint_angles)) / limits.base_max_angle,
               float(np.max(result.platform_joint_angles)) / limits.platform_max_angle) - 1.0


#: Every constraint, in the order reported.
CONSTRAINTS: tuple[Constraint, ...] = (
    Constraint("stroke", "leg length beyond a stroke end, as a fraction of the stroke",
               _stroke),
    Constraint("speed", "|leg speed| / actuator.max_velocity - 1",
               lambda run: float(np.max(np.abs(run.result.velocities)))
               / run.platform.actuator.max_velocity - 1.0),
    Constraint("force", "|leg force| / actuator.max_force - 1",
               lambda run: float(np.max(np.abs(run.result.forces)))
               / run.platform.actuator.max_force - 1.0),
    Constraint("singularity", "condition number / singularity threshold - 1",
               lambda run: float(np.max(run.result.condition))
               / run.problem.singularity_threshold - 1.0),
    Constraint("clearance", "1 - smallest distance between two legs / actuator.diameter",
               lambda run: 1.0 - float(np.min(run.clearance))
               / max(run.platform.actuator.diameter, 1e-9)),
    Constraint("joint_angle", "largest joint angle / joint.*_max_angle - 1", _joint_angle),
    Constraint("drive.rms_torque", "RMS motor torque / drive.continuous_torque - 1",
               lambda run: _drive_usage(run, "rms_torque", "continuous_torque"), True),
    Constraint("drive.peak_torque", "|motor torque| / drive.peak_torque - 1",
               lambda run: _drive_usage(run, "peak_torque", "peak_torque"), True),
    Constraint("drive.speed", "|motor speed| / drive.max_speed - 1",
               lambda run: _drive_usage(run, "peak_speed", "max_speed"), True),
    Constraint("drive.current", "|motor current| / drive.max_current - 1",
               lambda run: _drive_usage(run, "peak_current", "max_current"), True),
)


# -- the manoeuvre set ---------------------------------------------------------------------


@dataclass(frozen=True)
class Motion:
    """A manoeuvre relative to neutral, to be flown about each design's neutral pose.

    Attributes
    ----------
    name : str
    time : (T,)
        [s].
    relative_pose, velocity, acceleration : (T, 6)
        Pose relative to neutral [m, rad] and its derivatives.
    """

    name: str
    time: np.ndarray = field(repr=False)
    relative_pose: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    acceleration: np.ndarray = field(repr=False)

    def trajectory(self, platform: Platform, offset: float = 0.0) -> Trajectory:
        """The motion about ``platform``'s neutral pose, times shifted by ``offset`` [s]; the
        poses exactly those :func:`hexamodel.io.load_trajectory` gives for the platform."""
        return Trajectory.from_relative(self.time + offset, self.relative_pose, self.velocity,
                                        self.acceleration, platform.neutral_pose, self.name)


def load_motions(specs: Sequence[str], sample_rate: float = 100.0) -> tuple[Motion, ...]:
    """The manoeuvre set: built-in manoeuvre names or trajectory CSV files (as
    ``hexamodel simulate --trajectory`` takes them), sampled at ``sample_rate`` [Hz]."""
    from hexamodel.io.trajectory_files import read_trajectory
    from hexamodel.trajectories.manoeuvres import MANOEUVRES

    motions = []
    for spec in specs:
        if spec in MANOEUVRES:
            manoeuvre = MANOEUVRES[spec]
            t = sample_times(manoeuvre.duration, sample_rate)
            pose, velocity, acceleration = manoeuvre.motion(t)
            # As hexamodel.trajectories.manoeuvre does (scale 1), so the poses agree exactly.
            motions.append(Motion(spec, t, 1.0 * pose, 1.0 * velocity, 1.0 * acceleration))
        elif spec.lower().endswith(".csv") or Path(spec).exists():
            if not Path(spec).is_file():
                raise ValueError(f"no such trajectory file: {spec}")
            trajectory = read_trajectory(spec, np.zeros(6))
            motions.append(Motion(spec, trajectory.time, trajectory.pose, trajectory.velocity,
                                  trajectory.acceleration))
        else:
            raise ValueError(f"{spec!r} is neither a built-in manoeuvre "
                             f"({', '.join(MANOEUVRES)}) nor a .csv file")
    if not motions:
        raise ValueError("give at least one manoeuvre")
    return tuple(motions)


def cued_motion(name: str, trajectory: Trajectory) -> Motion:
    """A motion from a trajectory about any neutral pose, e.g. the cueing of a JSBSim flight
    (``hexamodel.cueing.cue`` of ``hexamodel.io.jsbsim.fly``)."""
    return Motion(name, np.asarray(trajectory.time), trajectory.relative_pose,
                  np.asarray(trajectory.velocity), np.asarray(trajectory.acceleration))


# -- one design ----------------------------------------------------------------------------


@dataclass(frozen=True)
class DesignEvaluation:
    """One design's objectives and constraints (from :meth:`DesignProblem.evaluate`).

    Attributes
    ----------
    x : (n,)
        The design variables' values, in the problem's order.
    objectives : (m,)
        In the objectives' own sense and units (NaN if not evaluated).
    constraints : (k,)
        Each <= 0 when held (NaN if not evaluated), in the problem's constraint order.
    feasible : bool
        Evaluated and every constraint <= ``-MARGIN``.
    error : str
        Why the design could not be evaluated (empty if it was).
    """

    x: np.ndarray
    objectives: np.ndarray
    constraints: np.ndarray
    feasible: bool
    error: str = ""


@dataclass(frozen=True)
class DesignProblem(BoundedProblem):
    """What to design: variables, objectives and the manoeuvre set, about a starting platform.

    Parameters
    ----------
    start : Platform
        The starting design; variables not varied keep its values.
    variables : sequence of DesignVariable
    objectives : sequence of str
        Names from :data:`OBJECTIVES`.
    motions : sequence of Motion
        The manoeuvre set (:func:`load_motions`).
    workspace_points : int
        Grid points per axis of the ``workspace_volume`` objective.
    singularity_threshold : float
    """

    start: Platform
    variables: tuple[DesignVariable, ...]
    objectives: tuple[str, ...]
    motions: tuple[Motion, ...]
    workspace_points: int = 21
    singularity_threshold: float = SINGULARITY_THRESHOLD

    def __post_init__(self) -> None:
        object.__setattr__(self, "variables", tuple(self.variables))
        object.__setattr__(self, "objectives", tuple(self.objectives))
        object.__setattr__(self, "motions", tuple(self.motions))
        if not self.variables:
            raise ValueError("give at least one design variable")
        names = [variable.name for variable in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"design variables repeat: {', '.join(names)}")
        if not self.objectives:
            raise ValueError(f"give at least one objective: {', '.join(OBJECTIVES)}")
        for name in self.objectives:
            if name not in OBJECTIVES:
                raise ValueError(f"unknown objective {name!r}; known: {', '.join(OBJECTIVES)}")
            if OBJECTIVES[name].needs_drive and self.start.drive is None:
                raise ValueError(f"objective {name!r} needs a [drive] table in the platform")
        if len(set(self.objectives)) != len(self.objectives):
            raise ValueError(f"objectives repeat: {', '.join(self.objectives)}")
        if self.start.drive is None and any(n.startswith("drive.") for n in names):
            raise ValueError("drive.* design variables need a [drive] table in the platform")
        if not self.motions:
            raise ValueError("give at least one manoeuvre")
        if int(self.workspace_points) < 3:
            raise ValueError(f"workspace_points must be at least 3, got {self.workspace_points}")

    @property
    def constraint_names(self) -> tuple[str, ...]:
        """The constraints that apply (the drive's only with a drive)."""
        has_drive = self.start.drive is not None
        return tuple(c.name for c in CONSTRAINTS if has_drive or not c.needs_drive)

    @cached_property
    def reference_excursions(self) -> np.ndarray:
        """The starting design's single-DOF excursions, ``[high, -low]``, shape (12,)."""
        high, low = excursions(self.start, tolerance=1e-5)
        return np.concatenate([high, -low])

    def platform(self, x: np.ndarray) -> Platform:
        """The design ``x`` (n,) as a platform; ``ValueError`` if it cannot exist."""
        return self.start.replace(**{name: float(value)
                                     for name, value in zip(self.names, x, strict=True)})

    def fingerprint(self) -> str:
        """A hash of everything that defines the problem (to check a checkpoint against)."""
        motions = [(m.name, m.time.size, hashlib.sha256(np.ascontiguousarray(
            np.hstack([m.time[:, None], m.relative_pose, m.velocity, m.acceleration]))
            .tobytes()).hexdigest()) for m in self.motions]
        text = json.dumps([self.start.parameters(), [dataclasses.astuple(v)
                           for v in self.variables], list(self.objectives), motions,
                           int(self.workspace_points), float(self.singularity_threshold)])
        return hashlib.sha256(text.encode()).hexdigest()

    def evaluate(self, x: np.ndarray) -> DesignEvaluation:
        """Fly design ``x`` (n,) over the whole manoeuvre set at once: its objectives and
        constraints."""
        x = np.asarray(x, dtype=float)
        nan_objectives = np.full(len(self.objectives), np.nan)
        nan_constraints = np.full(len(self.constraint_names), np.nan)
        try:
            platform = self.platform(x)
        except ValueError as error:
            return DesignEvaluation(x, nan_objectives, nan_constraints, False, str(error))
        trajectories, offset = [], 0.0
        for motion in self.motions:
            trajectories.append(motion.trajectory(platform, offset))
            offset += float(motion.time[-1] - motion.time[0]) + 1.0
        lengths = np.cumsum([0] + [len(t) for t in trajectories])
        slices = tuple(slice(int(a), int(b)) for a, b in zip(lengths[:-1], lengths[1:],
                                                              strict=True))
        whole = Trajectory(np.concatenate([t.time for t in trajectories]),
                           np.concatenate([t.pose for t in trajectories]),
                           np.concatenate([t.velocity for t in trajectories]),
                           np.concatenate([t.acceleration for t in trajectories]),
                           platform.neutral_pose, "manoeuvre set")
        result = simulate(platform, whole, self.singularity_threshold)
        run = DesignRun(self, platform, result, slices)
        by_name = {c.name: c for c in CONSTRAINTS}
        constraints = np.array([by_name[name].value(run) for name in self.constraint_names])
        constraints = np.where(np.isfinite(constraints), constraints, PENALTY)
        try:
            objectives = np.array([self._objective(name, run) for name in self.objectives])
        except ValueError as error:  # e.g. a workspace with no reachable grid point
            return DesignEvaluation(x, nan_objectives, constraints, False, str(error))
        feasible = bool(np.all(constraints <= -MARGIN) and np.all(np.isfinite(objectives)))
        return DesignEvaluation(x, objectives, constraints, feasible)

    def _objective(self, name: str, run: DesignRun) -> float:
        if name == "peak_force":
            return float(np.max(np.abs(run.result.forces)))
        if name == "rms_torque":
            return max(float(np.max(sizing.rms_torque)) for sizing in run.drive)
        if name == "condition":
            return float(np.max(run.result.condition))
        if name == "workspace_volume":
            return float(constant_orientation_workspace(
                run.platform, points=int(self.workspace_points)).volume)
        if name == "envelope":
            high, low = excursions(run.platform, tolerance=1e-5)
            return float(np.min(np.concatenate([high, -low]) / self.reference_excursions))
        raise ValueError(f"unknown objective {name!r}")  # pragma: no cover

    def minimised(self, evaluation: DesignEvaluation) -> tuple[np.ndarray, np.ndarray]:
        """pymoo's ``F`` (every objective to be minimised) and ``G`` (<= 0 feasible, the
        margin included) of an evaluation; a design not evaluated gets :data:`PENALTY`."""
        signs = np.array([-1.0 if OBJECTIVES[n].maximise else 1.0 for n in self.objectives])
        F = signs * evaluation.objectives
        F = np.where(np.isfinite(F), F, PENALTY)
        G = evaluation.constraints + MARGIN
        G = np.where(np.isfinite(G), G, PENALTY)
        return F, G


# -- the optimisation ----------------------------------------------------------------------


def latin_hypercube(problem: DesignProblem, size: int, seed: int) -> np.ndarray:
    """``size`` designs spread over the bounds (seeded), the starting design first when it
    lies inside them; shape (size, n)."""
    rng = np.random.default_rng(seed)
    n = len(problem.variables)
    unit = (rng.permuted(np.tile(np.arange(size), (n, 1)), axis=1).T
            + rng.random((size, n))) / size
    bounds = problem.bounds
    X = bounds[:, 0] + unit * (bounds[:, 1] - bounds[:, 0])
    start = problem.start_x
    if np.all((start >= bounds[:, 0]) & (start <= bounds[:, 1])):
        X[0] = start
    return X


def dominates(a: np.ndarray, b: np.ndarray) -> bool:
    """True when objectives ``a`` dominate ``b`` (both to be minimised, shape (m,))."""
    return bool(np.all(a <= b) and np.any(a < b))


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Indices of the rows of ``F`` (N, m), all minimised, that no other row dominates."""
    keep = []
    for i in range(F.shape[0]):
        others = np.delete(F, i, axis=0)
        beaten = np.any(np.all(others <= F[i], axis=1) & np.any(others < F[i], axis=1))
        if not beaten:
            keep.append(i)
    return np.array(keep, dtype=int)


@dataclass(frozen=True)
class DesignResult:
    """An optimisation's outcome (from :func:`optimise`).

    Attributes
    ----------
    problem : DesignProblem
    start : DesignEvaluation
        The starting design.
    archive : tuple of DesignEvaluation
        Every design evaluated, in order.
    pareto : tuple of DesignEvaluation
        The feasible designs of the archive that no other feasible one dominates (duplicates
        removed), sorted by the first objective.
    generations : int
    """

    problem: DesignProblem
    start: DesignEvaluation
    archive: tuple[DesignEvaluation, ...]
    pareto: tuple[DesignEvaluation, ...]
    generations: int

    @property
    def dominating(self) -> np.ndarray:
        """Per Pareto design, True when it dominates the starting design; shape (P,)."""
        start, _ = self.problem.minimised(self.start)
        return np.array([dominates(self.problem.minimised(e)[0], start) for e in self.pareto],
                        dtype=bool)

    def comparison(self) -> dict[str, Any]:
        """The Pareto designs against the starting design, as plain data (for JSON)."""
        problem = self.problem

        def describe(evaluation: DesignEvaluation) -> dict[str, Any]:
            return {
                "variables": dict(zip(problem.names, map(float, evaluation.x), strict=True)),
                "objectives": dict(zip(problem.objectives, map(float, evaluation.objectives),
                                       strict=True)),
                "constraints": dict(zip(problem.constraint_names,
                                        map(float, evaluation.constraints), strict=True)),
                "feasible": evaluation.feasible,
            }

        designs = []
        for k, (evaluation, better) in enumerate(zip(self.pareto, self.dominating,
                                                     strict=True), start=1):
            entry = {"file": design_file(k), **describe(evaluation),
                     "dominates_start": bool(better)}
            with np.errstate(divide="ignore", invalid="ignore"):
                change = evaluation.objectives / self.start.objectives - 1.0
            entry["change"] = dict(zip(problem.objectives, map(float, change), strict=True))
            designs.append(entry)
        return {
            "objectives": [{"name": n, "unit": OBJECTIVES[n].unit,
                            "sense": "max" if OBJECTIVES[n].maximise else "min"}
                           for n in problem.objectives],
            "variables": [{"name": v.name, "min": v.low, "max": v.high}
                          for v in problem.variables],
            "manoeuvres": [m.name for m in problem.motions],
            "generations": self.generations,
            "evaluations": len(self.archive),
            "start": {**describe(self.start), "error": self.start.error},
            "designs": designs,
            "dominating": [d["file"] for d in designs if d["dominates_start"]],
        }

    def to_text(self) -> str:
        """The Pareto designs against the start, a table (for printing)."""
        problem = self.problem
        heads = [f"{n} [{OBJECTIVES[n].unit}] ({'max' if OBJECTIVES[n].maximise else 'min'})"
                 for n in problem.objectives]
        width = max(14, *(len(h) for h in heads))
        lines = [f"{'design':<16}" + "".join(f"{h:>{width + 2}}" for h in heads)
                 + "  dominates start"]

        def row(label: str, evaluation: DesignEvaluation, flag: str) -> str:
            cells = "".join(f"{value:>{width + 2}.5g}" for value in evaluation.objectives)
            return f"{label:<16}{cells}  {flag}"

        start_flag = "feasible" if self.start.feasible else (
            "NOT feasible " + (self.start.error or self._violated(self.start)))
        lines.append(row("start", self.start, start_flag))
        for k, (evaluation, better) in enumerate(zip(self.pareto, self.dominating,
                                                     strict=True), start=1):
            lines.append(row(design_file(k), evaluation, "yes" if better else "no"))
        count = int(np.sum(self.dominating))
        lines.append(f"{len(self.pareto)} Pareto designs from {len(self.archive)} evaluations "
                     f"over {self.generations} generations; {count} dominate the start")
        return "\n".join(lines)

    def _violated(self, evaluation: DesignEvaluation) -> str:
        names = [n for n, g in zip(self.problem.constraint_names, evaluation.constraints,
                                   strict=True) if not g <= -MARGIN]
        return "(" + ", ".join(names) + ")"

    def save(self, out: str | PathLike, plot: bool = True) -> dict[str, Path]:
        """Write ``pareto.csv``, ``design-NNN.toml`` per Pareto design, ``comparison.json``,
        ``comparison.txt`` and (with matplotlib) ``pareto.png`` into ``out``; returns the
        paths by kind."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        for old in out.glob("design-*.toml"):
            old.unlink()
        problem = self.problem
        header = ["design", *problem.names, *problem.objectives, "dominates_start"]
        rows = [",".join(header)]
        for k, (evaluation, better) in enumerate(zip(self.pareto, self.dominating,
                                                     strict=True), start=1):
            rows.append(",".join([design_file(k), *(repr(float(v)) for v in evaluation.x),
                                  *(repr(float(v)) for v in evaluation.objectives),
                                  str(bool(better)).lower()]))
            problem.platform(evaluation.x).to_file(out / design_file(k))
        paths = {"pareto": out / "pareto.csv", "json": out / "comparison.json",
                 "text": out / "comparison.txt"}
        paths["pareto"].write_text("\n".join(rows) + "\n", encoding="utf-8")
        paths["json"].write_text(json.dumps(self.comparison(), indent=2) + "\n",
                                 encoding="utf-8")
        paths["text"].write_text(self.to_text() + "\n", encoding="utf-8")
        if plot:
            from hexamodel.plotting.design import plot_pareto

            paths["plot"] = out / "pareto.png"
            front = (np.array([e.objectives for e in self.pareto]) if self.pareto
                     else np.empty((0, len(problem.objectives))))
            feasible = [e.objectives for e in self.archive if e.feasible]
            plot_pareto([OBJECTIVES[n] for n in problem.objectives], front,
                        self.start.objectives,
                        np.array(feasible) if feasible else None, paths["plot"])
        return paths


def design_file(k: int) -> str:
    """The file name of the ``k``-th Pareto design (1-based): ``design-001.toml``."""
    return f"design-{k:03d}.toml"


CHECKPOINT = "checkpoint.pkl"
#: The smallest population :func:`optimise` runs (NSGA-II's tournament needs four).
MIN_POPULATION = 4


def _write_checkpoint(path: Path, state: dict[str, Any]) -> None:
    partial = path.with_suffix(".tmp")
    with open(partial, "wb") as stream:
        pickle.dump(state, stream, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(partial, path)


def _pareto(problem: DesignProblem, archive: Sequence[DesignEvaluation]
            ) -> tuple[DesignEvaluation, ...]:
    feasible = [e for e in archive if e.feasible]
    unique: dict[bytes, DesignEvaluation] = {}
    for evaluation in feasible:
        unique.setdefault(evaluation.x.tobytes(), evaluation)
    candidates = list(unique.values())
    if not candidates:
        return ()
    F = np.array([problem.minimised(e)[0] for e in candidates])
    front = [candidates[i] for i in non_dominated(F)]
    return tuple(sorted(front, key=lambda e: problem.minimised(e)[0][0]))


def optimise(problem: DesignProblem, evaluator: Callable[..., list[DesignEvaluation]],
             generations: int = 20, population: int = 24, seed: int = 1,
             checkpoint: str | PathLike | None = None, resume: bool = False,
             progress: Progress | None = None) -> DesignResult:
    """NSGA-II (pymoo) over the problem's designs, seeded and resumable.

    Parameters
    ----------
    problem : DesignProblem
    evaluator : callable
        ``evaluator(X, done) -> list of DesignEvaluation`` for designs ``X`` (N, n):
        :class:`SerialEvaluator` or :class:`DaskEvaluator`.
    generations : int
        Generations in all (the first is the initial population), >= 1.
    population : int
        Designs per generation, >= :data:`MIN_POPULATION`.
    seed : int
        Seeds the initial designs and the algorithm: the same seed gives the same run.
    checkpoint : path-like, optional
        A directory: the algorithm's state and every evaluation so far are saved there
        (``checkpoint.pkl``) after each generation.
    resume : bool
        Continue the run saved in ``checkpoint`` (same problem, population and seed) up to
        ``generations``; a resumed run ends where an uninterrupted one would.
    progress : callable, optional
        Called with the fraction of the evaluations done, 0 to 1.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.problems.static import StaticProblem

    generations, population = int(generations), int(population)
    if generations < 1:
        raise ValueError(f"generations must be at least 1, got {generations}")
    if population < MIN_POPULATION:
        raise ValueError(f"population must be at least {MIN_POPULATION}, got {population}")
    fingerprint = [problem.fingerprint(), population, int(seed)]
    path = None if checkpoint is None else Path(checkpoint) / CHECKPOINT
    state: dict[str, Any]
    if resume:
        if path is None or not path.is_file():
            raise ValueError(f"resume: no checkpoint {path} to resume from")
        with open(path, "rb") as stream:
            state = pickle.load(stream)
        if state.get("fingerprint") != fingerprint:
            raise ValueError(f"resume: {path} is of another problem, population or seed")
    else:
        bounds = problem.bounds
        algorithm = NSGA2(pop_size=population,
                          sampling=latin_hypercube(problem, population, int(seed)),
                          eliminate_duplicates=True)
        algorithm.setup(Problem(n_var=len(problem.variables), n_obj=len(problem.objectives),
                                n_ieq_constr=len(problem.constraint_names),
                                xl=bounds[:, 0], xu=bounds[:, 1]),
                        seed=int(seed), termination=("n_gen", 10**9))
        state = {"fingerprint": fingerprint, "algorithm": algorithm, "archive": [],
                 "generation": 0, "start": None}
    if state["start"] is None:
        state["start"] = problem.evaluate(problem.start_x)
    total = population * max(generations - state["generation"], 0)
    done = [0]

    def one_done() -> None:
        done[0] += 1
        if progress is not None and total:
            progress(min(done[0] / total, 1.0))

    algorithm = state["algorithm"]
    while state["generation"] < generations:
        offspring = algorithm.ask()
        X = offspring.get("X")
        evaluations = evaluator(X, one_done)
        F, G = (np.array(columns) for columns in zip(*map(problem.minimised, evaluations),
                                                     strict=True))
        Evaluator().eval(StaticProblem(algorithm.problem, F=F, G=G), offspring)
        algorithm.tell(infills=offspring)
        state["archive"].extend(evaluations)
        state["generation"] += 1
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            _write_checkpoint(path, state)
    if progress is not None:
        progress(1.0)
    archive = tuple(state["archive"])
    return DesignResult(problem, state["start"], archive, _pareto(problem, archive),
                        state["generation"])
