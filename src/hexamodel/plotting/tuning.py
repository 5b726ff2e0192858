"""The convergence figure of a tuning run (:mod:`hexamodel.analysis.tuning`)."""

from __future__ import annotations

from os import PathLike

import numpy as np

from hexamodel.plotting.base import new_figure


def plot_convergence(objective: np.ndarray, feasible: np.ndarray, best: np.ndarray,
                     start: float, path: str | PathLike | None = None,
                     title: str = "Washout tuning: convergence"):
    """Each trial's objective, the best feasible one so far and the starting point's.

    Parameters
    ----------
    objective : (N,)
        Per trial, in trial order (``nan`` where not evaluated); lower is better.
    feasible : (N,) bool
        The trial held every constraint.
    best : (N,)
        The best feasible objective after each trial.
    start : float
        The starting point's objective.
    path : path-like, optional
        Saved there if given.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    objective = np.asarray(objective, dtype=float)
    feasible = np.asarray(feasible, dtype=bool)
    trials = np.arange(1, objective.size + 1)
    figure = new_figure(figsize=(7.0, 4.2), layout="constrained")
    from matplotlib.ticker import MaxNLocator
    axis = figure.subplots()
    axis.scatter(trials[feasible], objective[feasible], s=14, color="#1f77b4",
                 label="trial (feasible)")
    if np.any(~feasible):
        axis.scatter(trials[~feasible], objective[~feasible], s=18, marker="x",
                     color="#d62728", label="trial (a limit broken)")
    axis.step(trials, best, where="post", color="k", linewidth=1.5, label="best so far")
    axis.axhline(start, color="0.5", linestyle="--", linewidth=1.0, label="default (start)")
    axis.set_xlabel("trial")
    axis.xaxis.set_major_locator(MaxNLocator(integer=True))  # trials are counted
    axis.set_ylabel("objective: weighted perception score (lower is better)")
    axis.set_title(title)
    axis.grid(True, alpha=0.3)
    # Above the axes, not on them: inside, it hid the trials in its corner (a 2-trial run's
    # second trial, the worse one, was under it).
    figure.legend(loc="outside upper center", ncols=4, fontsize="small")
    if path is not None:
        figure.savefig(path, dpi=110)
    return figure
