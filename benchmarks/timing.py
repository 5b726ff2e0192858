"""Timing shared by the benchmark scripts (run them from the repository root)."""

from __future__ import annotations

import contextlib
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

#: A Python loop that keeps one core busy until the process that started it is gone (a
#: killed benchmark leaves no loop spinning: its child would spoil the next measurement).
BUSY = ("import os\n"
        "parent = os.getppid()\n"
        "while os.getppid() == parent:\n"
        "    pass\n")


@contextlib.contextmanager
def busy_core(active: bool = True, settle: float = 0.0) -> Iterator[None]:
    """Keep one core busy with :data:`BUSY` inside the block (``active``; ``settle`` [s]
    waited after starting it), and stop it at the block's end."""
    if not active:
        yield
        return
    busy = subprocess.Popen([sys.executable, "-c", BUSY])
    try:
        time.sleep(settle)
        yield
    finally:
        busy.kill()
        busy.wait()


def cpu_ticks() -> tuple[int, int] | None:
    """The machine's CPU time so far, all cores, in clock ticks: ``(stolen, total)``, where
    ``stolen`` is the time a hypervisor ran something else while this VM had work (the
    ``steal`` field of ``/proc/stat``); None where there is no ``/proc/stat`` (not Linux).
    Two readings' difference is the share of a span that was stolen: stalls no code causes."""
    try:
        with open("/proc/stat", encoding="ascii") as stat:
            fields = [int(value) for value in stat.readline().split()[1:]]
    except OSError:
        return None
    # user nice system idle iowait irq softirq steal [guest guest_nice: inside user/nice]
    return fields[7], sum(fields[:8])


def stolen_share(before: tuple[int, int] | None, after: tuple[int, int] | None) -> float:
    """Share of the machine's CPU time stolen between two :func:`cpu_ticks` readings (NaN
    where either is None or no time passed)."""
    if before is None or after is None or after[1] <= before[1]:
        return float("nan")
    return (after[0] - before[0]) / (after[1] - before[1])


def best_time(function: Callable[[], object], repeats: int = 3) -> float:
    """Best wall time of ``repeats`` calls of ``function`` [s]: the least disturbed run."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def rate(evaluator: Callable[[Any], object], X: Any) -> float:
    """Rows of ``X`` evaluated per second by one call of ``evaluator(X)``."""
    start = time.perf_counter()
    evaluator(X)
    return len(X) / (time.perf_counter() - start)


def best_rates(make_evaluator: Callable[[Any], Callable[[Any], object]], X: Any,
               repeats: int) -> dict[int, float]:
    """Best rate (:func:`rate`) of an evaluator on a local Dask cluster of 1 and of 2 worker
    processes, both clusters in this process: ``make_evaluator(client)`` builds it, each warms
    up on its first rows, then their batches alternate ``repeats`` times; both closed after."""
    import logging

    from hexamodel.analysis.cluster import local_cluster

    clients = {workers: local_cluster(workers) for workers in (1, 2)}
    logging.getLogger("distributed").setLevel(logging.ERROR)  # no INFO lines at shutdown
    try:
        evaluators = {n: make_evaluator(c) for n, c in clients.items()}
        for n, evaluator in evaluators.items():
            evaluator(X[:n])  # warm up: workers import hexamodel, receive the problem
        # Alternate the two cluster sizes, so that a change of the machine's load (it may be
        # shared) hits both alike; keep each one's best.
        best = {1: 0.0, 2: 0.0}
        for _ in range(repeats):
            for n, evaluator in evaluators.items():
                best[n] = max(best[n], rate(evaluator, X))
    finally:
        for client in clients.values():
            cluster = client.cluster
            client.close()
            cluster.close()
    return best


def compiled_and_numpy_rates(evaluate: Callable[[Any], object], X: Any,
                             repeats: int) -> dict[str, float]:
    """Rows of ``X`` evaluated per second by ``evaluate(x)`` row by row in this process (what
    one worker does), with the compiled batch core and with numpy
    (``HEXAMODEL_NO_NATIVE_CORE=1``: the core's ``compiled=False``), alternating ``repeats``
    times after a warm-up row each; the best rate of each."""
    import os

    variable = "HEXAMODEL_NO_NATIVE_CORE"
    before = os.environ.get(variable)
    modes = {"compiled": None, "numpy": "1"}

    def use(value: str | None) -> None:
        if value is None:
            os.environ.pop(variable, None)
        else:
            os.environ[variable] = value

    best = dict.fromkeys(modes, 0.0)
    try:
        for value in modes.values():
            use(value)
            evaluate(X[0])   # warm up: the library, the caches
        for _ in range(repeats):
            for mode, value in modes.items():
                use(value)
                best[mode] = max(best[mode], rate(lambda rows: [evaluate(x) for x in rows], X))
    finally:
        use(before)
    return best
