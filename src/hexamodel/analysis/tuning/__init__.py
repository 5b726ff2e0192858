"""Tune a cueing algorithm over a set of flights: better perceived cues within the limits.

Two algorithms can be tuned (:data:`ALGORITHMS`): the classical washout
(:class:`hexamodel.cueing.pipeline.MotionCueing`, its :class:`WashoutParameters`) and the
model-predictive cueing (:class:`hexamodel.cueing.mpc.MpcCueing`, its ``MpcParameters``,
named ``mpc.<field>``, and the washout parameters it reads). A :class:`TuningProblem` names
the parameters that are free (:class:`TuningVariable`, each between bounds;
:func:`default_variables` without a file), the flights (:class:`Flight`: aircraft motion at
the pilot, from JSBSim or a CSV file, :func:`load_flights`) and the weights of the score.
:meth:`TuningProblem.evaluate` cues every flight with one parameter set, scores what the
pilot would perceive (:func:`hexamodel.cueing.perception.score_cues`) and flies the legs
along the command (:func:`hexamodel.analysis.simulation.simulate`).

**Windows.** A flight may begin with a run-in (:attr:`Flight.start`): samples that are cued
and perceived but neither scored nor counted against the limits, so the scored window starts
from the state the cueing, the legs and the perception have at that time in the flight, not
from rest (a window cut from a flight and cued from rest judges its own start-up transient).
:func:`load_flights` keeps :data:`RUN_IN` seconds before the window of a JSBSim flight.

**Objective** (minimised): ``sum_f w_f * sum_a w_a e_fa / sum_a w_a`` over the flights ``f``
and the six axes ``a`` (``f_x, f_y, f_z, p, q, r``), where ``e_fa`` is the perception
score's normalised error of that axis over the window, ``rms(c - a) / max(RMS(a),
threshold)``. With unit weights it is the sum over the flights of the score's ``total``.

**Constraints** (:data:`CONSTRAINTS`, each ``<= 0`` when held):

- ``limited``: the fraction of a flight's samples with limit activity (the safety layer
  scaled the command; for the MPC also: the sample fell back to the classical washout),
  minus what is allowed (by default the starting parameters' fraction on that flight: no more
  limit activity than the start), the worst flight;
- ``stroke``, ``speed``, ``force``: the largest usage over every leg, sample and flight
  (``|L - L_mid| / (stroke / 2)``, ``|v| / max_velocity``, ``|F| / max_force``) minus one.

:func:`optimise` searches with optuna's TPE sampler (seeded, constraint-aware), the
evaluations in batches on an evaluator (:class:`hexamodel.analysis.cluster.SerialEvaluator`
here, or :class:`hexamodel.analysis.cluster.DaskEvaluator` on a ``dask.distributed`` cluster;
either prepares the problem first, :meth:`TuningProblem.prepare`). With a storage directory every
trial is recorded in ``DIR/study.db`` (SQLite) as it is asked and told, so an interrupted run
resumes where it stopped and ends where the uninterrupted one would.

optuna and Dask are imported only inside the functions that use them (``pip install
'hexamodel[tune]'``), :class:`~hexamodel.cueing.mpc.MpcCueing` (CasADi, ``pip install
'hexamodel[mpc]'``) only when an MPC set is cued; ``import hexamodel`` loads none of them.

The package's modules: :mod:`~hexamodel.analysis.tuning.parameters` (the tunable names, the
MPC's parameters by name), :mod:`~hexamodel.analysis.tuning.bounds` (the default bounds),
:mod:`~hexamodel.analysis.tuning.variables` (the free parameters),
:mod:`~hexamodel.analysis.tuning.flights`, :mod:`~hexamodel.analysis.tuning.evaluation` (one
set's scores, the cueing per algorithm), :mod:`~hexamodel.analysis.tuning.problem`,
:mod:`~hexamodel.analysis.tuning.search` (:func:`optimise`),
:mod:`~hexamodel.analysis.tuning.options` and
:mod:`~hexamodel.analysis.tuning.results` (the result folder). What the command, the GUI and
the docs use is importable from here.
"""

from hexamodel.analysis.tuning.bounds import DEFAULT_BOUNDS, MPC_BOUNDS
from hexamodel.analysis.tuning.flights import RUN_IN, Flight, load_flights, parse_jsbsim
from hexamodel.analysis.tuning.options import SearchOptions
from hexamodel.analysis.tuning.parameters import (
    ALGORITHMS,
    MPC_FIXED,
    TUNABLE,
    read_mpc_parameters,
    require,
)
from hexamodel.analysis.tuning.problem import TuningProblem
from hexamodel.analysis.tuning.results import held_out
from hexamodel.analysis.tuning.search import STUDY_FILE, check_resume, optimise, trials_done
from hexamodel.analysis.tuning.variables import default_variables, read_variables

__all__ = [
    "ALGORITHMS", "DEFAULT_BOUNDS", "MPC_BOUNDS", "MPC_FIXED", "RUN_IN", "STUDY_FILE",
    "TUNABLE", "Flight", "SearchOptions", "TuningProblem", "check_resume", "default_variables",
    "held_out", "load_flights", "optimise", "parse_jsbsim", "read_mpc_parameters",
    "read_variables", "require", "trials_done",
]
