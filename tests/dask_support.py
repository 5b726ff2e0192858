"""One real Dask cluster per test module for the tests that evaluate on a cluster but do not
test starting one.

A ``LocalCluster`` costs a couple of CPU-seconds to start (a scheduler, worker processes that
import numpy, scipy and hexamodel) and, idle, about 9 CPU-seconds a minute (its processes'
event loops and monitors): :func:`dask_client` starts one per module that asks (its tests
then run on one pytest-xdist worker, tests/conftest.py), made as
``hexamodel.analysis.cluster.local_cluster(2)`` makes the commands' clusters, two worker
processes of one thread, and closes it when the module's tests are done. Tests use the
client; a command reaches the same cluster with ``--scheduler`` and :func:`scheduler_address`.

What starting and closing a local cluster does (``--workers``, ``open_client``, the
dashboard, an interrupted run) stays tested on clusters of their own (test_cli_outputs).
"""

from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture(scope="module")
def dask_client() -> Any:
    """A client on the module's cluster of two worker processes."""
    pytest.importorskip("distributed")
    from hexamodel.analysis.cluster import local_cluster

    client = local_cluster(2)
    yield client
    cluster = client.cluster
    client.close()
    cluster.close()


def scheduler_address(client: Any) -> str:
    """The ``tcp://HOST:PORT`` address of ``client``'s scheduler, for ``--scheduler``."""
    return client.scheduler.address
