"""What the searches share (``hexamodel design``, ``hexamodel tune``): their bounds files and
their Dask cluster.

- :func:`read_bounds`: a TOML file of one table per varied parameter, ``["base.radius"]``
  with ``min = ...`` and ``max = ...``, each checked by the caller's own variable class
  (with :func:`finite_bound` and :func:`check_order`);
- :func:`local_cluster` and :func:`open_client`: a ``dask.distributed`` client on a new local
  cluster of worker processes (one thread each), or on a running scheduler;
- :func:`map_in_order`: one task per item on that client, the shared problem scattered to
  every worker once, the results back in order, a callback as each arrives;
- :class:`BoundedProblem`: a problem's variables' names and bounds and its starting point;
- :class:`SerialEvaluator` and :class:`DaskEvaluator`: a problem's ``evaluate(x)`` over the
  rows of ``X``, in this process or one task per row on a cluster;
- :func:`write_report`: a result folder's report of the start against the result,
  ``comparison.json`` and ``comparison.txt``.

Dask (``distributed``) is imported only inside the functions that use it.
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
from collections.abc import Callable, Iterator, Sequence
from os import PathLike
from pathlib import Path
from typing import Any, Protocol, TypeVar

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

V = TypeVar("V")
E = TypeVar("E", covariant=True)


class Problem(Protocol[E]):
    """What the evaluators need of a problem: ``evaluate(x)`` for one point ``x`` (n,)."""

    def evaluate(self, x: np.ndarray) -> E: ...


def read_bounds(path: str | PathLike, make: Callable[[str, Any, Any], V],
                what: str = "variables") -> tuple[V, ...]:
    """Variables from a TOML file of tables ``["name"]`` with ``min = ...`` and ``max = ...``.

    Parameters
    ----------
    path : path-like
    make : callable
        ``make(name, min, max)`` builds (and validates) one variable; a ``ValueError`` it
        raises is reported with the file's name.
    what : str
        What the variables are, for the message of an empty file.

    Raises
    ------
    ValueError
        Naming the file and the table: not valid TOML, a key that is not a table, a missing
        or unknown key, a bad value, no table at all.
    """
    path = Path(path)
    try:
        document = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{path}: not valid TOML: {error}") from None
    variables = []
    for name, table in document.items():
        if not isinstance(table, dict):
            raise ValueError(f'{path}: {name!r} must be a table ["{name}"] with min and max')
        extra = sorted(set(table) - {"min", "max"})
        missing = [key for key in ("min", "max") if key not in table]
        if extra or missing:
            problem = (f"unknown key(s) {', '.join(extra)}" if extra
                       else f"missing {', '.join(missing)}")
            raise ValueError(f'{path}: ["{name}"]: {problem}; give min and max')
        try:
            variables.append(make(name, table["min"], table["max"]))
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None
    if not variables:
        raise ValueError(f"{path}: no {what}")
    return tuple(variables)


def finite_bound(name: str, bound: str, value: Any) -> float:
    """``value`` as a float, or ``ValueError`` naming the variable ``name`` and ``bound``
    (``"low"``, reported as ``min``, or ``"high"``, as ``max``) when it is not a finite
    number."""
    if isinstance(value, bool | str) or not math.isfinite(float(value)):
        raise ValueError(f"[{name!r}] {'min' if bound == 'low' else 'max'} must be a finite "
                         f"number, got {value!r}")
    return float(value)


def check_order(name: str, low: float, high: float) -> None:
    """``ValueError`` naming the variable ``name`` unless ``low < high``."""
    if not high > low:
        raise ValueError(f"[{name!r}]: max ({high}) must be greater than min ({low})")


def local_cluster(workers: int, dashboard: str | None = None) -> Any:
    """A ``dask.distributed`` client on a new local cluster of ``workers`` processes, one
    thread each (numpy runs single-threaded in Dask's workers).

    No dashboard unless ``dashboard`` gives its address (``":8787"``; it needs bokeh).
    Without one, the scheduler's plain HTTP server (health, metrics) listens on a free
    loopback port, not on the dashboard's 8787: clusters side by side neither compete for
    that port nor warn about it.
    """
    import logging

    from distributed import Client, LocalCluster

    if int(workers) < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    quiet = {} if dashboard is not None else {"dashboard_address": "127.0.0.1:0"}
    # Logs only what is critical: a task's error reaches the caller as its exception, a dead
    # worker as KilledWorker; the rest (a heartbeat lost while the cluster closes on a loaded
    # machine) would print tracebacks after a run that went well.
    cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                           dashboard_address=dashboard, scheduler_kwargs=quiet,
                           silence_logs=logging.CRITICAL)
    return Client(cluster)


#: How long [s] :func:`open_client` waits for a running scheduler to answer.
SCHEDULER_TIMEOUT = 30.0


@contextlib.contextmanager
def open_client(scheduler: str | None = None, workers: int = 2,
                dashboard: str | None = None) -> Iterator[Any]:
    """A client on the running scheduler ``scheduler`` (``tcp://HOST:PORT``), or else on a
    new local cluster of ``workers`` processes (with a dashboard at ``dashboard``, if
    given); closed (the local cluster too) on exit. ``ConnectionError`` if no scheduler
    answers at ``scheduler`` within :data:`SCHEDULER_TIMEOUT`."""
    if scheduler is not None:
        from distributed import Client

        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except OSError as error:  # distributed's own words name neither the cause nor a cure
            raise ConnectionError(f"no Dask scheduler answered at {scheduler} within "
                                  f"{SCHEDULER_TIMEOUT:g} s (is it running, and reachable "
                                  f"from here?)") from error
    else:
        client = local_cluster(workers, dashboard)
    try:
        yield client
    finally:
        cluster = getattr(client, "cluster", None)
        client.close()
        if scheduler is None and cluster is not None:
            cluster.close()


def map_in_order(client: Any, function: Callable[..., V], items: Sequence[Any],
                 done: Callable[[], None] | None = None, **shared: Any) -> list[V]:
    """``[function(item, **shared) for item in items]`` on the cluster, one task per item.

    ``shared`` values should be futures from ``client.scatter(..., broadcast=True)`` (sent to
    every worker once); ``done()`` is called as each result arrives.
    """
    from distributed import as_completed

    futures = client.map(function, list(items), pure=False, **shared)
    order = {future.key: k for k, future in enumerate(futures)}
    results: list[Any] = [None] * len(futures)
    for future in as_completed(futures):
        results[order[future.key]] = future.result()
        if done is not None:
            done()
    return results


class BoundedProblem:
    """What a search problem derives from its ``variables`` (each with ``name``, ``low`` and
    ``high``) and its ``start`` (with ``parameters()``, a dict by dotted name)."""

    @property
    def names(self) -> tuple[str, ...]:
        """The variables' names."""
        return tuple(v.name for v in self.variables)  # type: ignore[attr-defined]

    @property
    def bounds(self) -> np.ndarray:
        """``[[low, high], ...]`` per variable, shape (n, 2)."""
        return np.array([[v.low, v.high] for v in self.variables])  # type: ignore[attr-defined]

    @property
    def start_x(self) -> np.ndarray:
        """The starting point's variables, shape (n,)."""
        values = self.start.parameters()  # type: ignore[attr-defined]
        return np.array([float(values[name]) for name in self.names])


def prepared(problem: Problem[E]) -> Problem[E]:
    """The problem as evaluators hold it: ``problem.prepare()`` where it has one (a tuning
    problem perceives its flights once there, before it is sent to any worker), else itself."""
    prepare = getattr(problem, "prepare", None)
    return problem if prepare is None else prepare()


def evaluate(x: np.ndarray, problem: Problem[E]) -> E:
    """``problem.evaluate(x)`` as a plain function (what a Dask worker runs)."""
    return problem.evaluate(x)


class SerialEvaluator:
    """Evaluate a problem's points one after the other in this process.

    Parameters
    ----------
    problem
        Anything with ``evaluate(x)``, :func:`prepared` first.
    """

    def __init__(self, problem: Problem[Any]):
        self.problem = prepared(problem)

    def __call__(self, X: np.ndarray, done: Callable[[], None] | None = None) -> list[Any]:
        """Evaluations of the points ``X`` (N, n), in order; ``done()`` after each."""
        results = []
        for x in X:
            results.append(self.problem.evaluate(x))
            if done is not None:
                done()
        return results


class DaskEvaluator:
    """Evaluate a problem's points on a ``dask.distributed`` cluster, one task per point.

    Parameters
    ----------
    client : distributed.Client
    problem
        Anything picklable with ``evaluate(x)``; :func:`prepared`, then sent to every worker
        once (a tuning problem with its flights perceived: no worker flies or reads one).
    """

    def __init__(self, client: Any, problem: Problem[Any]):
        self.client = client
        self.problem = problem = prepared(problem)
        # A key of its own (hash=False): with the content hash as key, two evaluators of the
        # same problem share one, and the first one's release (e.g. an interrupted run's)
        # drops the data under the second's running tasks ("lost dependencies").
        self._problem = client.scatter(problem, broadcast=True, hash=False)

    def __call__(self, X: np.ndarray, done: Callable[[], None] | None = None) -> list[Any]:
        """Evaluations of the points ``X`` (N, n), in order; ``done()`` as each arrives."""
        return map_in_order(self.client, evaluate, list(np.asarray(X, dtype=float)), done,
                            problem=self._problem)


def client_mapper(client: Any) -> Callable[[Callable[[Any], V], Sequence[Any],
                                            Callable[[], None] | None], list[V]]:
    """``mapper(function, items, done)``: :func:`map_in_order` on ``client``, one task per
    item (the form :func:`hexamodel.cueing.omct.run_omct` takes for its batches)."""
    def mapper(function: Callable[[Any], V], items: Sequence[Any],
               done: Callable[[], None] | None = None) -> list[V]:
        return map_in_order(client, function, items, done)

    return mapper


#: The report files of every search's result folder: the start against the result, as data
#: and as a table.
REPORT_JSON, REPORT_TEXT = "comparison.json", "comparison.txt"


def write_report(out: Path, data: dict[str, Any], text: str) -> dict[str, Path]:
    """Write a search's report into its result folder ``out`` (made if missing):
    :data:`REPORT_JSON` (``data``, indented) and :data:`REPORT_TEXT` (``text``); returns their
    paths, ``{"json": ..., "text": ...}``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"json": out / REPORT_JSON, "text": out / REPORT_TEXT}
    paths["json"].write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    paths["text"].write_text(text + "\n", encoding="utf-8")
    return paths
