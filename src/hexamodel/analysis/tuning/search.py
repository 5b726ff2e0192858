"""The search: optuna's TPE over the free parameters in seeded batches on an evaluator,
recorded trial by trial in ``DIR/study.db`` so that a run resumes where it stopped."""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from collections.abc import Callable, Sequence
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from hexamodel.analysis.tuning.evaluation import TuningEvaluation
from hexamodel.analysis.tuning.options import SearchOptions
from hexamodel.analysis.tuning.problem import CONSTRAINTS, TuningProblem
from hexamodel.analysis.tuning.results import TuningResult
from hexamodel.errors import CheckpointMismatch

#: ``progress(done, total, best)``: evaluations done and to do in this call, and the best
#: feasible objective known (the start's from the beginning; ``nan`` while none is).
Progress = Callable[[int, int, float], None]

#: The study's name in ``study.db`` and the file's name.
STUDY = "tune"
STUDY_FILE = "study.db"


def _trial_seed(seed: int, number: int) -> int:
    return int(np.random.SeedSequence([seed & 0xFFFFFFFF, number]).generate_state(1)[0])


def _constraints(trial: Any) -> Sequence[float]:
    return trial.user_attrs["constraints"]


def _sampler(options: SearchOptions, number: int, named: bool) -> Any:
    """The sampler of trial ``number``: seeded by (seed, number) alone, so a resumed run
    asks what the uninterrupted one asked (TPE keeps no other state)."""
    import optuna

    by_func = {} if named else {"constraints_func": _constraints}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return optuna.samplers.TPESampler(
            seed=_trial_seed(options.seed, number), n_startup_trials=options.startup,
            multivariate=True, constant_liar=True, **by_func)


def _record(trial: Any, evaluation: TuningEvaluation, named: bool) -> None:
    values = [float(v) if math.isfinite(v) else 1e6 for v in evaluation.constraints]
    trial.set_user_attr("constraints", values)
    if named:
        for name, value in zip(CONSTRAINTS, values, strict=True):
            trial.set_constraint(name, value)
    trial.set_user_attr("evaluation", evaluation.to_dict())


#: The search options a run is resumed with as it was run (all but ``trials``: a run may be
#: resumed to more trials), in the order its fingerprint holds them.
RUN_OPTIONS = tuple(field.name for field in dataclasses.fields(SearchOptions))[1:]


def _fingerprint(problem: TuningProblem, options: SearchOptions) -> list[Any]:
    return [problem.fingerprint(), [getattr(options, name) for name in RUN_OPTIONS]]


def _setup(problem: TuningProblem, options: SearchOptions, origin: Any) -> list[Any]:
    """What a study is checked against before its flights are had: the problem without the
    flights' samples, the run's options and the flights' ``origin``."""
    return json.loads(json.dumps([problem.fingerprint(samples=False),
                                  [getattr(options, name) for name in RUN_OPTIONS], origin]))


def _refuse(path: Path, saved: Any, expected: list[Any]) -> None:
    """Refuse a study whose ``saved`` [problem, options, ...] is not ``expected``: for the
    same problem naming every search option that differs, with both values."""
    if (isinstance(saved, list) and len(saved) >= 2 and saved[0] == expected[0]
            and isinstance(saved[1], list) and len(saved[1]) == len(expected[1])
            and saved[1] != expected[1]):
        raise CheckpointMismatch.of_options(path, RUN_OPTIONS, saved[1], expected[1],
                                            "problem, seed or batch")
    raise CheckpointMismatch(path, "problem, seed or batch")


def check_resume(problem: TuningProblem, options: SearchOptions,
                 storage: str | PathLike, *, samples: bool = True, origin: Any = None) -> Any:
    """The optuna study in ``storage`` (``DIR/study.db``) if it is a run of ``problem`` with
    ``options`` (all but ``trials``), so that :func:`optimise` can resume it; else a
    :class:`~hexamodel.errors.CheckpointMismatch` (for the same problem with another seed,
    batch or startup its ``differences`` names every option that differs, with the saved and
    the given value)
    or a ``ValueError`` without a study.
    Reads the problem's flights, evaluates nothing.

    With ``samples=False`` it checks all but the flights' samples and windows, so the
    problem's flights may be stand-ins of the same names and weights (no flight need be had
    yet): a study of another problem or options is refused at no cost, and the one that
    passes is checked again with the flights. ``origin``, JSON-able, says where the flights
    come from (the command gives their window): a study written with another is refused
    (where both give one). A study that holds no such record (written before it was kept)
    is checked with the samples alone."""
    import optuna

    path = Path(storage) / STUDY_FILE
    if not path.is_file():
        raise ValueError(f"resume: no study {path} to resume")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name=STUDY, storage=f"sqlite:///{path.resolve()}")
    setup = _setup(problem, options, origin)
    saved = study.user_attrs.get("setup")  # none in a study written before it was kept
    if saved is not None and (saved[:2] != setup[:2] or (
            saved[2:] != [None] and origin is not None and saved[2:] != setup[2:])):
        _refuse(path, saved, setup)
    if not samples:
        return study
    expected = json.loads(json.dumps(_fingerprint(problem, options)))
    saved = study.user_attrs.get("fingerprint")
    if saved != expected:
        _refuse(path, saved, expected)
    return study


def trials_done(study: Any) -> int:
    """The trials of an optuna ``study`` (:func:`check_resume`'s) that are told, complete or
    failed: those :func:`optimise` does not evaluate again. A study holding
    ``options.trials`` or more has nothing left to do."""
    import optuna

    states = optuna.trial.TrialState
    return sum(t.state in (states.COMPLETE, states.FAIL) for t in study.get_trials(deepcopy=False))


def optimise(problem: TuningProblem, evaluator: Callable[..., list[TuningEvaluation]],
             options: SearchOptions | None = None, storage: str | PathLike | None = None,
             resume: bool = False, progress: Progress | None = None,
             origin: Any = None) -> TuningResult:
    """Tune: optuna's TPE over the free parameters, seeded and resumable.

    Parameters
    ----------
    problem : TuningProblem
    evaluator : callable
        ``evaluator(X, done) -> list of TuningEvaluation`` for sets ``X`` (N, n):
        :class:`SerialEvaluator` or :class:`DaskEvaluator`.
    options : SearchOptions, optional
    storage : path-like, optional
        A directory for ``study.db`` (SQLite), written as trials are asked and told; without
        it the study lives in memory.
    resume : bool
        Continue the study in ``storage`` (same problem and options) up to
        ``options.trials``: trials asked but not told are evaluated again (the same sets),
        so the run ends where an uninterrupted one would. Without it, a study there is
        replaced.
    progress : callable, optional
        ``progress(done, total, best)`` after each evaluation of this call, and again when
        a batch has been told (``best`` counts a batch's sets from then on).
    origin : JSON-able, optional
        Where the flights come from (the command gives their window), kept in the study
        beside the problem without its flights' samples, so that :func:`check_resume` with
        ``samples=False`` refuses a study of another problem before any flight is had.

    Notes
    -----
    The first trial is the starting point (when it lies within the bounds), so the tuned set
    is never worse than it on the flights. Each trial's sampler is seeded by the seed and the
    trial's number alone, and every batch is asked in full before it is evaluated and told in
    trial order: what is asked depends only on what the study holds, which a resumed run
    rebuilds.
    """
    import optuna

    # optuna >= 5 reads the constraints a trial was given (Trial.set_constraint); before
    # that, the sampler's constraints_func reads them from the trial's user attributes.
    named = hasattr(optuna.trial.Trial, "set_constraint")
    options = SearchOptions() if options is None else options
    if storage is None:
        if resume:
            raise ValueError("resume: give the directory of the study to resume")
        store: Any = optuna.storages.InMemoryStorage()
    else:
        path = Path(storage) / STUDY_FILE
        if not resume:
            if path.exists():
                path.unlink()
            path.parent.mkdir(parents=True, exist_ok=True)
        store = f"sqlite:///{path.resolve()}"
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if resume:  # before the start is evaluated: a study that does not fit costs nothing
        study = check_resume(problem, options, storage, origin=origin)
    problem.prepare()
    if not resume:
        study = optuna.create_study(study_name=STUDY, storage=store, direction="minimize")
        study.set_user_attr("fingerprint", _fingerprint(problem, options))
        bounds = problem.bounds
        if np.all((problem.start_x >= bounds[:, 0]) & (problem.start_x <= bounds[:, 1])):
            study.enqueue_trial(dict(zip(problem.names, map(float, problem.start_x),
                                         strict=True)))
    if not resume or "setup" not in study.user_attrs:  # (an older study: kept from now on)
        study.set_user_attr("setup", _setup(problem, options, origin))
    distributions = {v.name: optuna.distributions.FloatDistribution(v.low, v.high, log=v.log)
                     for v in problem.variables}
    states = optuna.trial.TrialState

    def asked() -> int:
        return sum(t.state != states.WAITING for t in study.get_trials(deepcopy=False))

    total = max(options.trials - trials_done(study), 0)
    done = [0]
    records = {t.number: TuningEvaluation.from_dict(t.user_attrs["evaluation"])
               for t in study.get_trials(deepcopy=False) if "evaluation" in t.user_attrs
               and t.state in (states.COMPLETE, states.FAIL)}

    known = [problem.start_evaluation, *records.values()]

    def best() -> float:
        values = [e.objective for e in known if e.feasible]
        return min(values) if values else math.nan

    def one_done() -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], total, best())

    while True:
        # Ask the rest of the current batch (a resumed run may find it partly asked) ...
        number = asked()
        if any(t.state == states.RUNNING for t in study.get_trials(deepcopy=False)):
            end = -(-number // options.batch) * options.batch     # the batch begun
        else:
            end = (number // options.batch + 1) * options.batch   # the next batch
        end = min(options.trials, end)
        while number < end:
            study.sampler = _sampler(options, number, named)
            study.ask(distributions)
            number += 1
        # ... then evaluate every set asked and not told, and tell them in trial order.
        pending = sorted((t for t in study.get_trials(deepcopy=False)
                          if t.state == states.RUNNING), key=lambda t: t.number)
        if not pending:
            break
        X = np.array([[t.params[name] for name in problem.names] for t in pending])
        evaluations = evaluator(X, one_done)
        for frozen, evaluation in zip(pending, evaluations, strict=True):
            study.sampler = _sampler(options, frozen.number, named)
            trial = optuna.Trial(study, frozen._trial_id)
            _record(trial, evaluation, named)
            if math.isfinite(evaluation.objective):
                study.tell(trial, evaluation.objective)
            else:
                study.tell(trial, state=states.FAIL)
            records[frozen.number] = evaluation
            known.append(evaluation)
        if progress is not None:  # the batch told: its sets count in the best known
            progress(done[0], total, best())
    if progress is not None and not total:  # a finished study resumed: nothing left to do
        progress(0, 0, best())
    history = tuple(records[k] for k in sorted(records))
    if not history:
        raise ValueError("no trial was evaluated")
    start_x = problem.start_x
    start = next((e for e in history if np.array_equal(e.x, start_x)), None)
    if start is None:
        start = problem.evaluate(start_x)
    feasible = [e for e in history if e.feasible]
    best_set = min(feasible, key=lambda e: e.objective) if feasible else start
    if start.feasible and start.objective <= best_set.objective:
        best_set = start
    return TuningResult(problem, options, start, best_set, history)
