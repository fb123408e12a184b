"""The Dask cluster a sweep runs on: a local one started for it, or one already up that it
is pointed at (checked once at connect); and Dask's logs kept to one line an error. The
sweep's own work (batches, rows) is in sweep.py."""

from __future__ import annotations

import contextlib
import logging
import os
from typing import Optional

from jump_design_pkg.errors import Refused

# Most local workers a sweep starts: each is a process of its own (a cluster of your own,
# --scheduler, for more).
MAX_WORKERS = 64  # [-]


class _OneLineDaskErrors(logging.Filter):
    """A cluster closing under a sweep (a scheduler killed, a goal cancelled) makes Dask log
    each broken connection with its traceback, tens of lines apiece, where one line says it:
    the failure goes into the message and the traceback is dropped. The sweep itself reports
    the rows it lost, each with its reason."""

    def filter(self, record: logging.LogRecord) -> bool:
        if record.exc_info and record.exc_info[1] is not None:
            error = record.exc_info[1]
            said = record.getMessage().strip()
            record.msg = f"{said + ': ' if said else ''}{type(error).__name__}: {error}"
            record.args = ()
            record.exc_info = record.exc_text = None
        return True


def _quiet_dask_logs() -> None:
    """_OneLineDaskErrors on each of Dask's loggers (a logger's filter sees its records before
    any handler, Dask's own or the application's), once."""
    names = [name for name in list(logging.root.manager.loggerDict)
             if name == "distributed" or name.startswith("distributed.")]
    for name in names:
        logger = logging.getLogger(name)
        if not any(isinstance(f, _OneLineDaskErrors) for f in logger.filters):
            logger.addFilter(_OneLineDaskErrors())


@contextlib.contextmanager
def dask_client(workers: Optional[int], scheduler: Optional[str]):
    """A distributed Client: of the scheduler given, or of a local cluster made for the sweep."""
    from distributed import Client, LocalCluster
    _quiet_dask_logs()
    if scheduler is not None:
        with Client(scheduler, timeout="10s") as client:
            check_cluster(client, scheduler)
            yield client
        return
    n = workers or len(os.sched_getaffinity(0)) or 1
    if n > MAX_WORKERS:
        raise Refused("workers", f"{n}; at most {MAX_WORKERS} local workers")
    # Processes, one thread each: MuJoCo's steps hold the GIL between C calls, so threads of
    # one process would take turns. No dashboard: nobody is asked to open it.
    # Its workers say only errors: a sweep stopped early cancels their batches, and each
    # would warn of it.
    with _without_sigint():
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
    with cluster, Client(cluster) as client:
        yield client


@contextlib.contextmanager
def _without_sigint():
    """SIGINT ignored while open, in the main thread (elsewhere nothing changes): processes
    started meanwhile (a local cluster's workers) inherit that and keep it, so a terminal's
    Ctrl-C, which reaches the whole process group, stops the sweep through its caller alone,
    instead of killing each worker with a traceback and losing its rows."""
    import signal
    import threading
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


# What a cluster's scheduler (it unpickles the task graph) and each worker (it runs the rows)
# must import; a cluster started without the workspace's environment cannot.
CLUSTER_NEEDS = "jump_sim_pkg.core.sweep"


def check_cluster(client, address: str) -> None:
    """Refused("scheduler") where the cluster's scheduler or a worker of it cannot import the
    sweep: asked once at connect, instead of every row failing with Dask's "deserialization of
    the task graph" error. importlib's own function goes over, so the question needs nothing
    of this workspace on the other side."""
    import importlib.util

    def lacks(answer) -> bool:
        return answer is None or isinstance(answer, Exception)

    try:
        missing = ["its scheduler"] if lacks(client.run_on_scheduler(
            importlib.util.find_spec, CLUSTER_NEEDS)) else []
    except Exception:  # noqa: BLE001 - the parent package missing there raises there
        missing = ["its scheduler"]
    answers = client.run(importlib.util.find_spec, CLUSTER_NEEDS, on_error="return")
    workers = sorted(name for name, answer in answers.items() if lacks(answer))
    if workers:
        missing.append(f"{len(workers)} of its {len(answers)} workers "
                       f"({', '.join(workers[:3])}{', ...' if len(workers) > 3 else ''})")
    if missing:
        raise Refused("scheduler", f"{address}: {' and '.join(missing)} cannot import "
                                   f"{CLUSTER_NEEDS}: start the cluster's processes in the "
                                   "workspace's environment (`source scripts/env.sh`, then "
                                   "`dask scheduler` and `dask worker`)")
