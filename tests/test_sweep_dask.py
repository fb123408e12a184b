"""The sweep on a real Dask cluster: a `dask scheduler` and two `dask worker` processes on
localhost, as a user starts them on several machines; one worker killed (SIGKILL) mid-sweep."""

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

from jump_sim_pkg.core import sweep
from jump_sim_pkg.core.jump import Landing, SimConfig

FAST = sweep.SweepSettings(config=SimConfig(sample_period=0.0, landing=Landing.NONE))
START_WAIT = 60.0  # [s] for the scheduler file and both workers to appear
DASK = str(pathlib.Path(sys.executable).with_name("dask"))


def without_wall_time(row: dict) -> dict:
    return {**row, "sim": {k: v for k, v in row["sim"].items() if k != "wall_time"}}


def _wait_for(predicate, timeout: float, what: str) -> None:
    assert wait_until(predicate, timeout), f"{what} within {timeout:g} s"


@pytest.fixture
def cluster(tmp_path):
    """(scheduler address, {worker name: its Popen}); every process killed at teardown."""
    scheduler_file = tmp_path / "scheduler.json"
    processes = [subprocess.Popen(
        [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(scheduler_file)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    workers = {}
    try:
        _wait_for(lambda: scheduler_file.exists() and scheduler_file.stat().st_size > 0,
                  START_WAIT, "no scheduler file")
        address = json.loads(scheduler_file.read_text())["address"]
        for name in ("w0", "w1"):
            # no nanny: a killed worker stays dead, as a machine that is switched off does
            workers[name] = subprocess.Popen(
                [DASK, "worker", address, "--name", name, "--nthreads", "1", "--no-nanny",
                 "--no-dashboard", "--host", "127.0.0.1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=dict(os.environ))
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
