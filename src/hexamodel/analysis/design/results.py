"""An optimisation's outcome: the Pareto designs against the start, and the result folder
(``pareto.csv``, ``design-NNN.toml``, ``comparison.json`` and ``.txt``, ``pareto.png``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from hexamodel._validate import plural
from hexamodel.analysis.cluster import write_report
from hexamodel.analysis.design.objectives import OBJECTIVES
from hexamodel.analysis.design.problem import MARGIN, DesignEvaluation, DesignProblem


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


def pareto_front(problem: DesignProblem, archive: Sequence[DesignEvaluation]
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
        lines.append(f"{plural(len(self.pareto), 'Pareto design')} from "
                     f"{plural(len(self.archive), 'evaluation')} over "
                     f"{plural(self.generations, 'generation')}; {count} "
                     f"{'dominates' if count == 1 else 'dominate'} the start")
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
        paths = {"pareto": out / "pareto.csv",
                 **write_report(out, self.comparison(), self.to_text())}
        paths["pareto"].write_text("\n".join(rows) + "\n", encoding="utf-8")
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
