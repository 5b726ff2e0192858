"""One real Dask cluster for the tests that evaluate on a cluster but do not test starting one.

A ``LocalCluster`` costs a few CPU-seconds to start (a scheduler, worker processes that
import numpy, scipy and hexamodel); the suite started some twenty. :func:`dask_client` starts
one per test process (each pytest-xdist worker), at the first test that asks for it, made as
``hexamodel.analysis.cluster.local_cluster(2)`` makes the commands' clusters: two worker
processes of one thread. Tests in this process use the client; a command in a subprocess (a
docs example) reaches the same cluster with ``--scheduler`` and the client's
:func:`scheduler_address`.

What starting and closing a local cluster does (``--workers``, ``open_client``, the
dashboard, an interrupted run) stays tested on clusters of their own (test_cli_outputs).
"""

from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture(scope="session")
def dask_client() -> Any:
    """A client on this test process's shared cluster of two worker processes."""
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
