"""Benchmark tasks on a Dask cluster (``mrrt bench --scheduler ADDRESS``).

``dask[distributed]`` is needed only here and imported on first use. Each task is shipped to
a worker as it is (a frozen dataclass) with the function that runs it (the runner passes
:func:`mrrt.bench.runner.run_task`, shipped by name); the workers need mrrt installed (and
OMPL, for the OMPL planners). Start a cluster with, e.g.::

    dask scheduler                      # prints tcp://HOST:8786
    dask worker tcp://HOST:8786 --nthreads 2
    mrrt bench --scheduler tcp://HOST:8786
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Callable

from .. import api

INSTALL_HINT = 'pip install "dask[distributed]"'


def _client(address: str) -> Any:
    try:
        from dask.distributed import Client
    except ImportError as e:
        raise api.ParameterError(
            f"--scheduler: dask.distributed is not installed ({e}); {INSTALL_HINT}"
        ) from None
    try:
        return Client(address, timeout=30, set_as_default=False)
    except (OSError, TimeoutError) as e:
        raise api.ParameterError(
            f"--scheduler: cannot reach the Dask scheduler at {address!r} ({e})"
        ) from None


def run_tasks(
    tasks: Sequence[Any],
    run_task: Callable[[Any], list[dict[str, Any]]],
    address: str,
    on_done: Callable[[Any], None] | None = None,
) -> list[list[dict[str, Any]]]:
    """The records of every task (``run_task(task)``), in task order, computed on the cluster
    at ``address``."""
    from dask.distributed import as_completed

    client = _client(address)
    try:
        futures = [client.submit(run_task, t, pure=False) for t in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        out: list[list[dict[str, Any]]] = [[] for _ in tasks]
        for fut in as_completed(futures, loop=client.loop):
            i = index[fut.key]
            out[i] = fut.result()
            if on_done is not None:
                on_done(tasks[i])
        return out
    finally:
        client.close()
