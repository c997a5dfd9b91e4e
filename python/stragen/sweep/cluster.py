"""The Dask backend: cells as tasks on Dask distributed (the ``sweep``
extra: ``pip install "stragen[sweep]"``).

Two ways to get workers, the same code after that:

* :func:`local_cluster`: a ``LocalCluster`` on this machine, one worker
  process per core by default, one thread each, with ``RAYON_NUM_THREADS=1``
  in each worker's environment (the core's parallel loops use one thread,
  so N workers keep N cores busy rather than N times all of them);
* :func:`connect`: an existing cluster's scheduler (``tcp://HOST:PORT``).
  Its workers need stragen installed (the wheel) and nothing else; a worker
  plugin sets ``RAYON_NUM_THREADS=1`` in every worker that has not set it
  (it takes effect in a process that has not yet run a parallel loop: start
  workers with the variable set to be sure).

What travels: a task carries a few cells (:class:`~stragen.sweep.cells.Cell`,
a few hundred bytes each; :func:`chunks` says how many, so that the
scheduler's cost per task, a few milliseconds of a core the workers share
on one machine, is paid once for several cells). Each worker builds the
generated datasets it needs once (:func:`stragen.sweep.data.dataset_for`);
dataset *files* are read here and scattered to every worker once.

Failures: a cell whose own code fails comes back as a row with
``status = "error"`` (:func:`stragen.sweep.measure.run_cell`). A task whose
worker dies is run again on another worker by the scheduler, so a lost
worker costs only its running task's cells; a task that takes down several workers
(the scheduler's ``allowed-failures``, 3 by default) comes back as
``status = "lost"`` for each of its cells, which run again when the sweep is resumed. ``retries``
reruns a task that fails outside the cell's code (arguments that cannot be
unpickled on the worker, say).
"""

from __future__ import annotations

import os
import urllib.parse
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from stragen.exceptions import InvalidParameterError, SchedulerError
from stragen.sweep.cells import Cell
from stragen.sweep.measure import MEASURES, TIMINGS, run_cell

__all__ = [
    "check_address",
    "chunks",
    "connect",
    "local_cluster",
    "run",
    "RayonThreads",
    "IgnoreInterrupt",
    "SCHEMES",
    "require_dask",
]

SCHEMES = ("tcp", "tls", "ws", "wss", "inproc", "ucx")
"""Address schemes of Dask's communication layers."""

GUIDED = 4
"""A task takes ``1 / (GUIDED * workers)`` of the cells not yet given out
(guided self-scheduling): large tasks first, while there are many cells,
single cells at the end, where a large task would leave the other workers
idle."""

MAX_CHUNK = 16
"""Most cells in one task (a lost worker costs at most this many)."""


def chunks(cells: Sequence[Cell], workers: int) -> list[list[Cell]]:
    """``cells`` split into tasks, in order: each takes
    ``ceil(remaining / (GUIDED * workers))`` cells, between 1 and
    :data:`MAX_CHUNK`."""
    out, start, share = [], 0, GUIDED * max(workers, 1)
    while start < len(cells):
        size = max(1, min(MAX_CHUNK, -(-(len(cells) - start) // share)))
        out.append(list(cells[start : start + size]))
        start += size
    return out


def run_cells(cells: list[Cell], data: list[Any]) -> list[dict[str, Any]]:
    """One task: :func:`~stragen.sweep.measure.run_cell` for each cell, in order."""
    return [run_cell(cell, d) for cell, d in zip(cells, data, strict=True)]


def require_dask() -> Any:
    """``distributed``, or an ``ImportError`` saying how to install it."""
    try:
        import distributed
    except ImportError:
        raise ImportError(
            'a sweep on Dask needs Dask distributed: pip install "stragen[sweep]" '
            "(or run it serially: no --scheduler, no --workers)"
        ) from None
    return distributed


def check_address(address: Any) -> str:
    """A scheduler address of the form ``SCHEME://HOST:PORT`` (``HOST:PORT``
    is read as ``tcp://HOST:PORT``, as Dask reads it).

    Raises
    ------
    InvalidParameterError
        Not a string of that form.
    """
    if not isinstance(address, str):
        raise InvalidParameterError(f"invalid scheduler address {address!r}: expected a string tcp://HOST:PORT")
    given = address
    if "://" not in address:
        address = "tcp://" + address
    parts = urllib.parse.urlsplit(address)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in SCHEMES or not parts.hostname or port is None or parts.path not in ("", "/"):
        raise InvalidParameterError(
            f"invalid scheduler address {given!r}: expected SCHEME://HOST:PORT (tcp://10.0.0.5:8786), "
            f"SCHEME one of {', '.join(SCHEMES)}"
        )
    return address


class RayonThreads:
    """A Dask worker plugin: ``RAYON_NUM_THREADS=1`` in the worker's
    environment unless it is set (one task per worker thread, each
    single-threaded in the core)."""

    name = "stragen-rayon-threads"

    def setup(self, worker: Any) -> None:
        os.environ.setdefault("RAYON_NUM_THREADS", "1")


class IgnoreInterrupt:
    """A Dask worker plugin for a LocalCluster's workers: they ignore
    SIGINT, so Ctrl-C in the terminal stops the sweep (which closes the
    cluster) instead of printing every worker's traceback. Not for the
    workers of an existing cluster: Ctrl-C is how their owner stops them."""

    name = "stragen-ignore-interrupt"

    def setup(self, worker: Any) -> None:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)


def _plugin(kind: type) -> Any:
    """A plugin class made a real ``WorkerPlugin`` (the base class comes
    from distributed, imported only when a cluster is used)."""
    from distributed import WorkerPlugin

    return type(f"Stragen{kind.__name__}", (kind, WorkerPlugin), {})()


def local_cluster(workers: int, *, quiet: bool = True) -> Any:
    """A ``LocalCluster`` on the loopback interface: ``workers`` processes,
    one thread each, ``RAYON_NUM_THREADS=1``, its HTTP server (and
    dashboard, with bokeh) on a free port."""
    distributed = require_dask()
    import logging

    return distributed.LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        # Not the fixed 8787: two sweeps (or a notebook's cluster) on one machine.
        dashboard_address="127.0.0.1:0",
        env={"RAYON_NUM_THREADS": "1"},
        silence_logs=logging.ERROR if quiet else logging.WARNING,
    )


def connect(address: str, timeout: float, *, local: bool = False) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address`` (``local``:
    of a LocalCluster this process started, whose workers then ignore
    SIGINT).

    Raises
    ------
    SchedulerError
        No scheduler answers there within ``timeout`` seconds.
    """
    distributed = require_dask()
    address = check_address(address)
    try:
        client = distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(f"no Dask scheduler answers at {address} within {timeout:g} s ({type(exc).__name__})") from None
    try:
        client.register_plugin(_plugin(RayonThreads), name=RayonThreads.name)
        if local:
            client.register_plugin(_plugin(IgnoreInterrupt), name=IgnoreInterrupt.name)
    except Exception:
        client.close()
        raise
    return client


def _lost_row(cell: Cell, exc: BaseException) -> dict[str, Any]:
    row: dict[str, Any] = {"cell_id": cell.id, "status": "lost", "error": f"{type(exc).__name__}: {exc}".splitlines()[0]}
    row.update(dict.fromkeys(MEASURES))
    row.update(dict.fromkeys(TIMINGS))
    return row


def run(
    client: Any,
    cells: Iterable[Cell],
    files: dict[str, Any],
    on_row: Callable[[dict[str, Any]], None],
    *,
    retries: int = 2,
) -> None:
    """Run ``cells`` on ``client``'s cluster, a few a task (:func:`chunks`), calling ``on_row``
    with each row as it comes back (in the order they finish).

    ``files`` maps a dataset name to its loaded dataset (the file
    datasets), scattered to every worker once. On ``KeyboardInterrupt`` the
    tasks still queued are cancelled before it propagates.
    """
    distributed = require_dask()
    cells = list(cells)
    scattered = {name: client.scatter(data, broadcast=True, hash=False) for name, data in files.items()}
    tasks = chunks(cells, len(client.scheduler_info().get("workers", {})))
    # One graph for every task (one message to the scheduler, not one a task).
    futures = client.map(
        run_cells,
        tasks,
        [[scattered.get(cell.dataset.name) for cell in task] for task in tasks],
        key=[f"stragen-cells-{task[0].id}-{len(task)}" for task in tasks],
        retries=retries,
        pure=False,
    )
    pending = {fut.key: (fut, task) for fut, task in zip(futures, tasks)}
    del futures
    try:
        # Results fetched a batch at a time: one round trip for all the tasks finished meanwhile.
        for batch in distributed.as_completed(list(f for f, _ in pending.values()), loop=client.loop).batches():
            done = [f for f in batch if f.status == "finished"]
            rows = dict(zip((f.key for f in done), client.gather(done))) if done else {}
            for fut in batch:
                _, chunk = pending.pop(fut.key)
                if fut.key in rows:
                    chunk_rows = rows[fut.key]
                else:  # a task the cluster could not finish (KilledWorker...)
                    error = fut.exception()
                    chunk_rows = [_lost_row(cell, error) for cell in chunk]
                fut.release()
                for row in chunk_rows:
                    on_row(row)
    finally:
        if pending:
            client.cancel([f for f, _ in pending.values()])
