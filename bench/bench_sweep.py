"""The sweep's speed, side by side in one run (run by hand: `make bench`, or
`python bench_sweep.py [--designs 1000]` after `source scripts/env.sh`).

Designs drawn log-uniformly over l 1e-2..2 m, J^ 0.05..3, m^ 0.2..20 (seeded). Prints:
1. the sweep's cost per design in this process against a bare loop of run_jump over the same
   designs (designed beforehand): the sweep adds the design, the verdict and the row;
2. designs per second on a local Dask cluster of 2 workers against 1 (clusters started before
   the clock starts, so only the work and its scheduling are timed);
3. N designs with the default sweep (where it chooses, a cluster's start included), with
   no landing and with the braked landing;
4. MuJoCo steps per design by phase (the phase a step was taken in) and microseconds per step;
5. a local cluster's start: the cluster up, and its workers' imports up to their first design;
6. where the default runs 10, 40, 200 and 1000 designs, its wall time against --workers 1 and
   --workers 2 run the same way, each from cold (a cluster's start included): the median of 3
   interleaved runs (1000: one).
`--where` runs 5 and 6 alone.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from jump_design_pkg import model
from jump_sim_pkg.core import sweep
from jump_sim_pkg.core.jump import Landing, Phase, SimConfig, Status, run_jump
from jump_sim_pkg.core.robot import RobotSpec

NO_LANDING = SimConfig(sample_period=0.0, landing=Landing.NONE)
BRAKED = SimConfig(sample_period=0.0, landing=Landing.BRAKE)


def random_points(count: int, seed: int = 5) -> list[sweep.DesignPoint]:
    rng = np.random.default_rng(seed)

    def log_uniform(low, high):
        return float(math.exp(rng.uniform(math.log(low), math.log(high))))

    return [sweep.DesignPoint(leg_length=log_uniform(1e-2, 2.0), jump_rate=log_uniform(0.05, 3.0),
                              mass_rate=log_uniform(0.2, 20.0)) for _ in range(count)]


def bare_loop(points, config) -> tuple[float, list]:
    designs = [model.solve_design(p.leg_length, jump_rate=p.jump_rate, mass_rate=p.mass_rate)[0]
               for p in points]
    robots = [RobotSpec.of_design(design) for design in designs]
    start = time.perf_counter()
    outcomes = [run_jump(robot, config) for robot in robots]
    return time.perf_counter() - start, outcomes


def timed_sweep(points, config, **where) -> tuple[float, list]:
    start = time.perf_counter()
    rows = sweep.run_sweep(points, sweep.SweepSettings(config=config), **where)
    return time.perf_counter() - start, rows


def overhead(points, config, repeats: int) -> None:
    ratios = []
    for _ in range(repeats):  # interleaved, so a noisy spell hits both
        bare, _ = bare_loop(points, config)
        swept, _ = timed_sweep(points, config, workers=1)
        ratios.append(swept / bare)
    print(f"1. sweep in this process / bare run_jump loop, {len(points)} designs, "
          f"{repeats} interleaved repeats: median {statistics.median(ratios):.3f} "
          f"(all: {', '.join(f'{r:.3f}' for r in ratios)}); bare {1e3 * bare / len(points):.1f} "
          f"ms a design")


def scaling(points, config) -> None:
    from distributed import LocalCluster
    rates = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster:
            timed_sweep(points[:8], config, scheduler=cluster.scheduler_address)  # warm up
            seconds, rows = timed_sweep(points, config, scheduler=cluster.scheduler_address)
            rates[workers] = len(rows) / seconds
    print(f"2. Dask LocalCluster, {len(points)} designs: 1 worker {rates[1]:.1f} designs/s, "
          f"2 workers {rates[2]:.1f} designs/s: {rates[2] / rates[1]:.2f}x")


def at_scale(points, label: str, config) -> list:
    seconds, rows = timed_sweep(points, config)
    statuses = {}
    for row in rows:
        name = Status(row["sim"]["status"]).name if row["sim"]["status"] >= 0 else "ERROR"
        statuses[name] = statuses.get(name, 0) + 1
    print(f"3. {len(points)} designs, {label}, default sweep (where it chose, cluster start "
          f"included): "
          f"{seconds:.1f} s wall; statuses {statuses}")
    return rows


def steps_by_phase(points, config, label: str) -> None:
    _, outcomes = bare_loop(points, config)
    ok = [out for out in outcomes if out.status == Status.OK]
    phases = sorted({name for out in ok for name in out.steps_by_phase},
                    key=lambda name: Phase[name])
    cells = []
    for name in phases:
        counts = [out.steps_by_phase.get(name, 0) for out in ok]
        cells.append(f"{name.lower()} {statistics.mean(counts):.0f} / {max(counts)}")
    total = [out.steps for out in ok]
    per_step = [1e6 * out.wall_time / out.steps for out in ok]
    print(f"4. steps per design by phase, {label}, {len(ok)} of {len(outcomes)} jumps that ran "
          f"(mean / max): {', '.join(cells)}; all {statistics.mean(total):.0f} / {max(total)}, "
          f"of which RK4 in flight {statistics.mean(out.flight_steps for out in ok):.0f}; "
          f"{statistics.median(per_step):.2f} us a step (median of the runs' wall time over "
          f"their steps)")


def cluster_start() -> None:
    import subprocess
    import sys
    from distributed import Client, LocalCluster
    start = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        up = time.perf_counter() - start
        client.run(lambda: __import__("jump_sim_pkg.core.sweep"))  # what a batch task needs
        ready = time.perf_counter() - start
    probe = [sys.executable, "-c", "import time; t = time.perf_counter(); "
             "import jump_sim_pkg.core.sweep; print(time.perf_counter() - t)"]
    imports = float(subprocess.run(probe, capture_output=True, text=True, check=True).stdout)
    print(f"5. local cluster of 2 workers: up in {up:.2f} s, its workers ready for a first "
          f"design (jump_sim_pkg.core.sweep imported) at {ready:.2f} s; that import alone in a "
          f"fresh process {imports:.2f} s (sweep.LOCAL_CLUSTER_START = "
          f"{sweep.LOCAL_CLUSTER_START:g} s)")


def _until_workers_gone(timeout: float = 30.0) -> None:
    """Until the last cluster's worker processes have exited: one still closing takes a core
    from the next run in this process (the in-process run right after a cluster's ran 1.1-1.15
    times as long as the same run after another in-process one)."""
    import multiprocessing
    deadline = time.monotonic() + timeout
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.05)


def where(points, config) -> None:
    timed_sweep(points[:3], config, workers=1)  # the process's first model builds, for no one
    for count in (10, 40, 200, 1000):
        repeats = 3 if count < 1000 else 1
        times = {"default": [], "1": [], "2": []}
        chosen = []
        for _ in range(repeats):  # interleaved, so that a noisy spell hits all three
            times["default"].append(timed_sweep(points[:count], config,
                                                on_choice=chosen.append)[0])
            times["1"].append(timed_sweep(points[:count], config, workers=1)[0])
            times["2"].append(timed_sweep(points[:count], config, workers=2)[0])
            _until_workers_gone()
        default, alone, pair = (statistics.median(times[k]) for k in ("default", "1", "2"))
        print(f"6. {count} designs, median of {repeats}: default {default:.2f} s, --workers 1 "
              f"{alone:.2f} s, --workers 2 {pair:.2f} s: default / faster "
              f"{default / min(alone, pair):.2f}; it ran {chosen[-1]}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--where", action="store_true", help="sections 5 and 6 alone")
    args = parser.parse_args()
    points = random_points(max(args.designs, 1000 if args.where else 0))
    if args.where:
        cluster_start()
        where(points, NO_LANDING)
        return
    overhead(points[:80], NO_LANDING, repeats=3)
    scaling(points[:200], NO_LANDING)
    at_scale(points, "no landing", NO_LANDING)
    at_scale(points, "braked landing", BRAKED)
    steps_by_phase(points[:80], NO_LANDING, "no landing")
    steps_by_phase(points[:80], BRAKED, "braked landing")


if __name__ == "__main__":
    main()
