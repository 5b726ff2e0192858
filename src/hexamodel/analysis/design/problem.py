"""What to design (:class:`DesignProblem`: variables, objectives, manoeuvres about a starting
platform) and one design's evaluation over the whole manoeuvre set."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from hexamodel.analysis.cluster import BoundedProblem
from hexamodel.analysis.design.motions import Motion
from hexamodel.analysis.design.objectives import CONSTRAINTS, OBJECTIVES, DesignRun
from hexamodel.analysis.design.variables import DesignVariable
from hexamodel.analysis.envelope import excursions
from hexamodel.analysis.simulation import simulate
from hexamodel.analysis.workspace import constant_orientation_workspace
from hexamodel.kinematics.conditioning import SINGULARITY_THRESHOLD
from hexamodel.trajectories.trajectory import Trajectory

if TYPE_CHECKING:
    from hexamodel.model.platform import Platform


#: A feasible design holds every constraint by at least this much (a fraction of the limit).
MARGIN = 1e-6

#: Objective and constraint value given to pymoo for a design that could not be evaluated.
PENALTY = 1e6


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
        run = DesignRun(self.singularity_threshold, platform, result, slices)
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
