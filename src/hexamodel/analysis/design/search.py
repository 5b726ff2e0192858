"""The search: NSGA-II (pymoo) over the designs, seeded, checkpointed after every generation
and resumable."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from hexamodel.analysis.design.checkpoint import CHECKPOINT, read_checkpoint, write_checkpoint
from hexamodel.analysis.design.problem import DesignEvaluation, DesignProblem
from hexamodel.analysis.design.results import DesignResult, pareto_front

Progress = Callable[[float], None]

#: The smallest population :func:`optimise` runs (NSGA-II's tournament needs four).
MIN_POPULATION = 4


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


def check_resume(problem: DesignProblem, population: int, seed: int,
                 checkpoint: str | PathLike) -> int:
    """The generations saved in ``checkpoint`` (a directory), if :func:`optimise` can resume
    them with these arguments (one asked for no more has nothing left to do). Refuse, before
    any evaluation, to resume the run saved there
    with another problem, population or seed (:class:`~hexamodel.errors.CheckpointMismatch`;
    for other objectives, or another population or seed of the same problem, its
    ``differences`` names ``"objectives"``, or ``"population"``, ``"seed"`` or both, with the
    saved and the given values), or a checkpoint that is missing or does not parse
    (``ValueError`` naming the file), as :func:`optimise` with ``resume`` would. Reads the
    checkpoint, evaluates nothing."""
    sizes, _, _ = _read_resumable(problem, [problem.fingerprint(), int(population), int(seed)],
                                  Path(checkpoint) / CHECKPOINT)
    return len(sizes)


def _read_resumable(problem: DesignProblem, fingerprint: list[Any], path: Path | None):
    """What the checkpoint at ``path`` holds (:func:`read_checkpoint`), if it is a run of
    ``fingerprint``'s."""
    if path is None or not path.is_file():
        raise ValueError(f"resume: no checkpoint {path} to resume from")
    _, *rest = read_checkpoint(path, problem, fingerprint)
    return rest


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
        A directory: every evaluation so far is saved there after each generation, as data
        (:data:`CHECKPOINT` and the ``.npz`` it names).
    resume : bool
        Continue the run saved in ``checkpoint`` (same problem, population and seed) up to
        ``generations``; a resumed run ends where an uninterrupted one would (the seeded
        algorithm is told the saved evaluations again, no design is evaluated twice). A
        checkpoint that does not parse, has other keys or shapes, or does not replay is
        refused (``ValueError`` naming the file and what is wrong).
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
    bounds = problem.bounds
    algorithm = NSGA2(pop_size=population, sampling=latin_hypercube(problem, population,
                                                                    int(seed)),
                      eliminate_duplicates=True)
    algorithm.setup(Problem(n_var=len(problem.variables), n_obj=len(problem.objectives),
                            n_ieq_constr=len(problem.constraint_names),
                            xl=bounds[:, 0], xu=bounds[:, 1]),
                    seed=int(seed), termination=("n_gen", 10**9))

    def tell(offspring: Any, evaluations: Sequence[DesignEvaluation]) -> None:
        F, G = (np.array(columns) for columns in zip(*map(problem.minimised, evaluations),
                                                     strict=True))
        Evaluator().eval(StaticProblem(algorithm.problem, F=F, G=G), offspring)
        algorithm.tell(infills=offspring)

    sizes: list[int] = []
    archive: list[DesignEvaluation] = []
    start = None
    if resume:
        saved_sizes, start, saved_archive = _read_resumable(problem, fingerprint, path)
        # The algorithm's state is not saved: the seeded algorithm is told the saved
        # evaluations again, generation by generation, and must ask for the same designs.
        for generation, size in enumerate(saved_sizes):
            offspring = algorithm.ask()
            X = offspring.get("X")
            rows = saved_archive[len(archive):len(archive) + size]
            if X.shape[0] != size or not np.array_equal(X, [e.x for e in rows]):
                raise ValueError(f"resume: {path} does not replay: generation {generation + 1}"
                                 f"'s designs are not the ones the seeded algorithm asks for "
                                 f"(an altered file, or another pymoo)")
            tell(offspring, rows)
            archive.extend(rows)
            sizes.append(size)
    if start is None:
        start = problem.evaluate(problem.start_x)
    total = population * max(generations - len(sizes), 0)
    done = [0]

    def one_done() -> None:
        done[0] += 1
        if progress is not None and total:
            progress(min(done[0] / total, 1.0))

    while len(sizes) < generations:
        offspring = algorithm.ask()
        evaluations = evaluator(offspring.get("X"), one_done)
        tell(offspring, evaluations)
        archive.extend(evaluations)
        sizes.append(len(evaluations))
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_checkpoint(path, fingerprint, sizes, start, archive, problem.objectives)
    if progress is not None:
        progress(1.0)
    return DesignResult(problem, start, tuple(archive), pareto_front(problem, archive), len(sizes))
