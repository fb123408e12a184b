"""The sweep on a real Dask cluster: a `dask scheduler` and two `dask worker` processes on
localhost, as a user starts them on several machines; one worker killed (SIGKILL) mid-sweep."""

import contextlib
import dataclasses
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading

import pytest

from conftest import wait_until

from jump_design_pkg.errors import Refused
from jump_sim_pkg.core import dask_cluster, sweep
from jump_sim_pkg.core.jump import Landing, SimConfig

FAST = sweep.SweepSettings(config=SimConfig(sample_period=0.0, landing=Landing.NONE))
START_WAIT = 60.0  # [s] for the scheduler file and both workers to appear
DASK = str(pathlib.Path(sys.executable).with_name("dask"))


def without_wall_time(row: dict) -> dict:
    return {**row, "sim": {k: v for k, v in row["sim"].items() if k != "wall_time"}}


def _wait_for(predicate, timeout: float, what: str) -> None:
    assert wait_until(predicate, timeout), f"{what} within {timeout:g} s"


@contextlib.contextmanager
def _cluster(folder: pathlib.Path, env: dict):
    """A `dask scheduler` and two `dask worker` processes (started in `folder`, with `env`):
    (scheduler address, {"scheduler" or a worker's name: its Popen}); every process killed at
    the end."""
    scheduler_file = folder / "scheduler.json"
    processes = [subprocess.Popen(
        [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(scheduler_file)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=folder)]
    workers = {"scheduler": processes[0]}
    try:
        _wait_for(lambda: scheduler_file.exists() and scheduler_file.stat().st_size > 0,
                  START_WAIT, "no scheduler file")
        address = json.loads(scheduler_file.read_text())["address"]
        for name in ("w0", "w1"):
            # no nanny: a killed worker stays dead, as a machine that is switched off does
            workers[name] = subprocess.Popen(
                [DASK, "worker", address, "--name", name, "--nthreads", "1", "--no-nanny",
                 "--no-dashboard", "--host", "127.0.0.1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=folder)
            processes.append(workers[name])
        from distributed import Client
        with Client(address, timeout="20s") as client:
            client.wait_for_workers(2, timeout=START_WAIT)
        yield address, workers
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
            process.wait(timeout=10)


@pytest.fixture
def cluster(tmp_path):
    with _cluster(tmp_path, dict(os.environ)) as started:
        yield started


def test_a_cluster_started_outside_the_workspace_is_refused_once_at_connect(tmp_path):
    """Dask's own executable, but not the workspace's environment (no `source scripts/env.sh`:
    the stack's packages are not on its path): one refusal naming the fix, no row run."""
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    with _cluster(tmp_path, env) as (address, _):
        rows = []
        with pytest.raises(Refused) as refused:
            sweep.run_sweep(sweep.Grid(leg_length=[0.01, 0.02], jump_rate=[0.92],
                                       mass_rate=[1.9]).points(), FAST, scheduler=address,
                            on_row=rows.append)
    assert refused.value.field == "scheduler" and not rows
    assert "its scheduler and 2 of its 2 workers (tcp://127.0.0.1:" in str(refused.value)
    assert f"cannot import {dask_cluster.CLUSTER_NEEDS}" in str(refused.value)
    assert "source scripts/env.sh" in str(refused.value)


def test_a_worker_killed_mid_sweep_loses_no_row_and_duplicates_none(cluster):
    address, workers = cluster
    points = sweep.Grid(leg_length=sweep.grid_values("0.01:0.3:15:log"), jump_rate=[0.5, 2.0],
                        mass_rate=[1.9]).points()
    seen, killed = [], threading.Event()

    def on_row(row):
        seen.append(row["index"])
        if len(seen) == 4 and not killed.is_set():  # both workers are busy with batches now
            workers["w1"].send_signal(signal.SIGKILL)
            killed.set()

    rows = sweep.run_sweep(points, FAST, scheduler=address, on_row=on_row)
    assert killed.is_set() and workers["w1"].wait(timeout=10) == -signal.SIGKILL
    assert sorted(seen) == list(range(len(points)))  # each row reported once
    assert [row["index"] for row in rows] == list(range(len(points)))
    alone = sweep.run_sweep(points, FAST, workers=1)
    assert [without_wall_time(r) for r in rows] == [without_wall_time(r) for r in alone]


def test_a_scheduler_killed_mid_sweep_leaves_rows_with_reasons_and_no_tracebacks(cluster):
    address, processes = cluster
    points = sweep.Grid(leg_length=[0.01] * 60, jump_rate=[0.92], mass_rate=[1.9]).points()
    done = []

    def on_row(row):
        done.append(row)
        if len(done) == 3:
            processes["scheduler"].kill()

    rows = sweep.run_sweep(points, FAST, scheduler=address, on_row=on_row)
    assert len(done) == len(points) and all(row is not None for row in rows)
    lost = [row for row in rows if row["sim"]["status"] == sweep.ERROR_STATUS]
    assert lost and all("the sweep's task failed" in row["sim"]["message"] for row in lost)
    # and what Dask says of a broken connection is one line, its error in it: the filter on
    # its loggers, asked directly (under pytest, Dask's records go to pytest's own capture,
    # not to the stderr a user sees)
    import logging
    logger = logging.getLogger("distributed.client")
    try:
        raise ConnectionRefusedError(111, "Connection refused")
    except ConnectionRefusedError:
        record = logger.makeRecord(logger.name, logging.ERROR, __file__, 0, "", (),
                                   sys.exc_info())
    assert logger.filter(record)
    said = logging.Formatter().format(record)
    assert "\n" not in said and said == "ConnectionRefusedError: [Errno 111] Connection refused"


def test_the_same_sweep_on_the_cluster_and_in_process_gives_the_same_rows(cluster):
    address, _ = cluster
    points = sweep.Grid(leg_length=[0.01, 0.05], jump_rate=[0.92],
                        mass_rate=[0.0, 1.9, 40.0]).points()  # 40: refused (k_act)
    settings = dataclasses.replace(FAST, id_prefix="c-")
    on_cluster = sweep.run_sweep(points, settings, scheduler=address)
    here = sweep.run_sweep(points, settings, workers=1)
    assert [without_wall_time(r) for r in on_cluster] == [without_wall_time(r) for r in here]
    assert [row["sim"]["status"] for row in here].count(1) == 2  # the refused rows are rows


def test_cancelling_a_cluster_sweep_returns_the_rows_done(cluster):
    address, _ = cluster
    points = sweep.Grid(leg_length=[0.01] * 40, jump_rate=[0.92], mass_rate=[1.9]).points()
    done = []
    rows = sweep.run_sweep(points, FAST, scheduler=address, on_row=done.append,
                           should_stop=lambda: len(done) >= 3)
    kept = [row for row in rows if row is not None]
    assert 3 <= len(kept) < len(points)
    assert {row["index"] for row in kept} == {row["index"] for row in done}


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2,
                    reason="one core: the default never chooses a cluster")
def test_a_default_sweep_that_chooses_a_local_cluster_gives_the_rows_of_one_process(
        monkeypatch):
    # A cluster that started in no time would be sooner for any sweep: the default goes there
    # after its probe rows, and the rows are those of a sweep in one process.
    monkeypatch.setattr(sweep, "LOCAL_CLUSTER_START", 0.0)
    points = sweep.Grid(leg_length=[0.01, 0.02, 0.03, 0.04], jump_rate=[0.92],
                        mass_rate=[1.9, 4.0]).points()
    said, done = [], []
    rows = sweep.run_sweep(points, FAST, on_row=done.append, on_choice=said.append)
    assert len(said) == 1 and said[0].startswith("on a local cluster of"), said
    assert sorted(row["index"] for row in done) == list(range(len(points)))
    alone = sweep.run_sweep(points, FAST, workers=1)
    assert [without_wall_time(r) for r in rows] == [without_wall_time(r) for r in alone]
