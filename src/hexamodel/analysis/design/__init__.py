"""Design a platform: its geometry, stroke and drive chosen for a set of manoeuvres, Pareto-optimal.

A :class:`DesignProblem` names the design variables (platform parameters, each between bounds),
the objectives (from :data:`OBJECTIVES`, at least one; two or more give a Pareto front) and the
manoeuvre set (relative motions, :class:`Motion`). :meth:`DesignProblem.evaluate` flies one
design over the whole set at once (the manoeuvres' samples in one batch through
:func:`hexamodel.analysis.simulation.simulate`) and returns its objectives and constraints;
:func:`optimise` runs NSGA-II (pymoo) over many designs, the evaluations done by an evaluator:
:class:`hexamodel.analysis.cluster.SerialEvaluator` in this process, or
:class:`hexamodel.analysis.cluster.DaskEvaluator` on a ``dask.distributed`` cluster. The run
is seeded and checkpointed after every generation, so it can be resumed.

pymoo and Dask are imported only inside the functions that use them (``pip install
'hexamodel[design]'``); ``import hexamodel`` does not load them.

Constraints (:data:`CONSTRAINTS`) are values that are <= 0 when held, each a usage minus one:
the stroke, speed and force limits of every leg, the singularity threshold, the legs'
clearance and the joints' angle limits over every sample of every manoeuvre, and with a
``[drive]`` its ratings. A design is
feasible when each is at most ``-MARGIN`` (so a re-check by ``hexamodel simulate`` agrees even
after the file's round trip). A design the platform refuses (say, legs that cross at neutral)
is infeasible, its reason kept.

The package's modules: :mod:`~hexamodel.analysis.design.variables`,
:mod:`~hexamodel.analysis.design.objectives` (objectives and constraints),
:mod:`~hexamodel.analysis.design.motions` (the manoeuvre set),
:mod:`~hexamodel.analysis.design.problem` (one design's evaluation),
:mod:`~hexamodel.analysis.design.search` (:func:`optimise`),
:mod:`~hexamodel.analysis.design.checkpoint` and :mod:`~hexamodel.analysis.design.results`
(the result folder). What the command, the GUI and the docs use is importable from here.
"""

from hexamodel.analysis.design.checkpoint import CHECKPOINT
from hexamodel.analysis.design.motions import Motion, cued_motion, load_motions
from hexamodel.analysis.design.objectives import CONSTRAINTS, OBJECTIVES
from hexamodel.analysis.design.problem import MARGIN, DesignProblem
from hexamodel.analysis.design.results import DesignResult
from hexamodel.analysis.design.search import (
    MIN_POPULATION,
    check_resume,
    latin_hypercube,
    optimise,
)
from hexamodel.analysis.design.variables import default_variables, read_variables

__all__ = [
    "CHECKPOINT", "CONSTRAINTS", "MARGIN", "MIN_POPULATION", "OBJECTIVES", "DesignProblem",
    "DesignResult", "Motion", "check_resume", "cued_motion", "default_variables", "latin_hypercube",
    "load_motions", "optimise", "read_variables",
]
