"""The figure of a design optimisation's Pareto front (:mod:`hexamodel.analysis.design`)."""

from __future__ import annotations

from itertools import combinations
from os import PathLike
from typing import Any

import numpy as np

from hexamodel.plotting.base import new_figure


def plot_pareto(objectives: list[Any], front: np.ndarray, start: np.ndarray,
                feasible: np.ndarray | None = None, path: str | PathLike | None = None):
    """The Pareto front, pair of objectives by pair of objectives, with the starting design.

    The key sits below the panels, outside their data (inside an axis it covered points).

    Parameters
    ----------
    objectives : list
        Each with ``name``, ``unit`` and ``maximise`` (:class:`hexamodel.analysis.design.
        Objective`), m of them.
    front : (P, m)
        The Pareto designs' objectives, in their own sense and units.
    start : (m,)
        The starting design's.
    feasible : (N, m), optional
        Every feasible design evaluated (drawn faintly behind the front).
    path : path-like, optional
        Saved there if given.

    Returns
    -------
    matplotlib.figure.Figure
    """
    pairs = list(combinations(range(len(objectives)), 2)) or [(0, 0)]
    figure = new_figure(figsize=(5.2 * len(pairs), 4.4), layout="constrained")
    axes = np.atleast_1d(figure.subplots(1, len(pairs)))
    front = np.asarray(front, dtype=float).reshape(-1, len(objectives))

    def label(objective: Any) -> str:
        sense = "maximised" if objective.maximise else "minimised"
        return f"{objective.name} [{objective.unit}] ({sense})"

    for axis, (i, j) in zip(axes, pairs, strict=True):
        if feasible is not None and len(feasible):
            axis.scatter(feasible[:, i], feasible[:, j], s=8, color="0.75",
                         label="feasible designs evaluated")
        order = np.argsort(front[:, i])
        axis.plot(front[order, i], front[order, j], "o-", color="#1f77b4", markersize=5,
                  label="Pareto front")
        axis.plot(start[i], start[j], "*", color="#d62728", markersize=14,
                  label="starting design")
        axis.set_xlabel(label(objectives[i]))
        axis.set_ylabel(label(objectives[j]))
        axis.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncols=len(handles), fontsize=8)
    figure.suptitle("Design optimisation: Pareto front (NSGA-II)")
    if path is not None:
        figure.savefig(path, dpi=110)
    return figure
