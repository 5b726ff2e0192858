"""A tuning run's outcome: the best set against the start, held-out flights, and the result
folder (``tuned.toml``, ``comparison.json`` and ``.txt``, ``convergence.png``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexamodel.analysis.cluster import write_report
from hexamodel.analysis.tuning.evaluation import TITLES, TuningEvaluation
from hexamodel.analysis.tuning.flights import Flight
from hexamodel.analysis.tuning.parameters import mpc_toml
from hexamodel.analysis.tuning.problem import CONSTRAINTS, LIMITS, TuningProblem
from hexamodel.cueing.perception import (
    AXES,
)
from hexamodel.model import files
from hexamodel.model.washout_parameters import WashoutParameters

if TYPE_CHECKING:
    from hexamodel.analysis.tuning.options import SearchOptions
    from hexamodel.cueing.mpc import MpcParameters


@dataclass(frozen=True)
class TuningResult:
    """A tuning run's outcome (from :func:`optimise`).

    Attributes
    ----------
    problem : TuningProblem
    options : SearchOptions
    start : TuningEvaluation
        The starting point.
    best : TuningEvaluation
        The best feasible set evaluated (the start if none beat it).
    history : tuple of TuningEvaluation
        Every set evaluated, in trial order.
    """

    problem: TuningProblem
    options: SearchOptions
    start: TuningEvaluation
    best: TuningEvaluation
    history: tuple[TuningEvaluation, ...]

    @property
    def tuned(self) -> WashoutParameters:
        """The best set's washout parameters."""
        return self.problem.washout(self.best.x)

    @property
    def tuned_mpc(self) -> MpcParameters | None:
        """The best set's MPC parameters (None for the classical washout)."""
        return self.problem.mpc_parameters(self.best.x)

    @property
    def improvement(self) -> float:
        """``1 - tuned / start`` of the objective (0.2 = 20 % better)."""
        return 1.0 - self.best.objective / self.start.objective

    def best_so_far(self) -> np.ndarray:
        """The best feasible objective after each trial, shape (N,) (``nan`` before the
        first feasible one)."""
        best, out = math.inf, []
        for evaluation in self.history:
            if evaluation.feasible:
                best = min(best, evaluation.objective)
            out.append(best if math.isfinite(best) else math.nan)
        return np.array(out)

    def comparison(self, held_out: HeldOut | None = None) -> dict[str, Any]:
        """Start against tuned as plain data (for ``comparison.json``)."""
        problem = self.problem

        def describe(problem: TuningProblem, evaluation: TuningEvaluation) -> dict[str, Any]:
            return {
                "total": float(evaluation.objective),
                "flights": {s.name: s.total for s in evaluation.flights},
                "axes": {s.name: dict(s.axes) for s in evaluation.flights},
                "limited": {s.name: s.limited for s in evaluation.flights},
                "usage": {s.name: dict(s.usage) for s in evaluation.flights},
                "constraints": dict(zip(CONSTRAINTS, map(float, evaluation.constraints),
                                        strict=True)),
                "feasible": evaluation.feasible,
            }

        data = {
            "algorithm": problem.algorithm,
            "default": describe(problem, self.start),
            "tuned": describe(problem, self.best),
            "improvement": self.improvement,
            "variables": [{"name": v.name, "min": v.low, "max": v.high,
                           "default": float(x0), "tuned": float(x1)}
                          for v, x0, x1 in zip(problem.variables, self.start.x, self.best.x,
                                               strict=True)],
            "axis_weights": dict(problem.axis_weights),
            "flight_weights": {f.name: f.weight for f in problem.flights},
            "trials": len(self.history),
            "feasible_trials": sum(e.feasible for e in self.history),
            "seed": self.options.seed,
            "batch": self.options.batch,
        }
        if held_out is not None:
            data["held_out"] = {"default": describe(held_out.problem, held_out.start),
                                "tuned": describe(held_out.problem, held_out.tuned)}
        return data

    def table(self, held_out: HeldOut | None = None) -> list[dict[str, Any]]:
        """Rows ``{"set", "flight", "quantity", "default", "tuned", "change"}``: per flight the
        six axes' normalised errors and the total, then the safety layer's fraction and the
        leg limits' usage (for ``comparison.csv`` and ``comparison.txt``)."""
        rows = []
        sets = [("training", self.start, self.best)]
        if held_out is not None:
            sets.append(("held-out", held_out.start, held_out.tuned))
        for label, start, best in sets:
            for s0, s1 in zip(start.flights, best.flights, strict=True):
                quantities = [(axis, s0.axes[axis], s1.axes[axis]) for axis in AXES]
                quantities += [("total", s0.total, s1.total), ("limited", s0.limited,
                                                              s1.limited)]
                if self.problem.algorithm == "mpc":
                    quantities.append(("fallback", s0.fallback, s1.fallback))
                quantities += [(f"{name}_usage", s0.usage[name], s1.usage[name])
                               for name in LIMITS]
                for quantity, a, b in quantities:
                    change = b / a - 1.0 if a else math.nan
                    rows.append({"set": label, "flight": s0.name, "quantity": quantity,
                                 "default": a, "tuned": b, "change": change})
            rows.append({"set": label, "flight": "(objective)", "quantity": "total",
                         "default": start.objective, "tuned": best.objective,
                         "change": best.objective / start.objective - 1.0})
        return rows

    def to_text(self, held_out: HeldOut | None = None) -> str:
        """The comparison as a text table (for printing)."""
        rows = self.table(held_out)
        width = max(14, *(len(r["flight"]) for r in rows))
        lines = [f"{'set':<9} {'flight':<{width}} {'quantity':<13} {'default':>10} "
                 f"{'tuned':>10} {'change':>8}"]
        for r in rows:
            change = "" if not math.isfinite(r["change"]) else f"{100 * r['change']:+.1f}%"
            lines.append(f"{r['set']:<9} {r['flight']:<{width}} {r['quantity']:<13} "
                         f"{r['default']:>10.4f} {r['tuned']:>10.4f} {change:>8}")
        feasible = sum(e.feasible for e in self.history)
        lines.append(f"{len(self.history)} trials ({feasible} feasible), seed "
                     f"{self.options.seed}: objective {self.start.objective:.4f} -> "
                     f"{self.best.objective:.4f} ({100 * self.improvement:.1f} % better)")
        return "\n".join(lines)

    def save(self, out: str | PathLike, held_out: HeldOut | None = None,
             plot: bool = True) -> dict[str, Path]:
        """Write ``tuned.toml`` (the platform with its tuned ``[washout]``), for the MPC
        ``mpc.toml`` (its tuned ``[mpc]`` table, :func:`read_mpc_parameters`),
        ``comparison.json``, ``comparison.txt``, ``comparison.csv`` and (with matplotlib)
        ``convergence.png`` into ``out``; returns the paths by kind."""
        out = Path(out)
        paths = {"tuned": out / "tuned.toml",
                 **write_report(out, self.comparison(held_out), self.to_text(held_out)),
                 "csv": out / "comparison.csv"}
        files.write_file(paths["tuned"], {**self.problem.platform.parameters(),
                                          **self.tuned.parameters()})
        tuned_mpc = self.tuned_mpc
        if tuned_mpc is not None:
            paths["mpc"] = out / "mpc.toml"
            paths["mpc"].write_text(mpc_toml(tuned_mpc), encoding="utf-8")
        lines = ["set,flight,quantity,default,tuned,change"]
        lines += [f"{r['set']},{r['flight']},{r['quantity']},{r['default']!r},{r['tuned']!r},"
                  f"{r['change']!r}" for r in self.table(held_out)]
        paths["csv"].write_text("\n".join(lines) + "\n", encoding="utf-8")
        if plot:
            from hexamodel.plotting.tuning import plot_convergence

            paths["plot"] = out / "convergence.png"
            plot_convergence(np.array([e.objective for e in self.history]),
                             np.array([e.feasible for e in self.history], dtype=bool),
                             self.best_so_far(), self.start.objective, paths["plot"],
                             title=f"{TITLES[self.problem.algorithm]} tuning: convergence")
        return paths


@dataclass(frozen=True)
class HeldOut:
    """The starting and the tuned parameters on flights the tuning did not see."""

    problem: TuningProblem
    start: TuningEvaluation
    tuned: TuningEvaluation


def held_out(result: TuningResult, flights: Sequence[Flight]) -> HeldOut:
    """Evaluate the start and the tuned set on other flights (same weights and limits: the
    safety layer allowed what the start needs on each of them)."""
    problem = result.problem.with_flights(flights).prepare()
    return HeldOut(problem, problem.evaluate(result.start.x), problem.evaluate(result.best.x))
