"""The /jump/sweep action against the library sweep, side by side in one run (run by hand after
`source scripts/env.sh`: `python bench_sweep_action.py [--repeats 3]`).

The same grid of 200 designs (l 1 cm-2 m, J^ 0.05-3, m^ 0.2-20, no landing), in-process on both sides
(workers 1): the library's run_sweep in this process, and a goal to a sweep node in its own
process (a monitor beside it judging every row it publishes), timed from sending the goal to
its result. Interleaved repeats; prints the ratio of each pair and their median.
"""

from __future__ import annotations

import argparse
import statistics
import time

import common  # noqa: F401 - the domain and discovery range of the benchmarks
from bench_sweep import NO_LANDING

from jump_msgs_defs.action import SimulateSweep
from jump_msgs_defs.msg import SimSettings
from jump_sim_pkg.core import sweep
from jump_stack_pkg.client import StackClient
from jump_sim_pkg.ros.stack import Stack


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-monitor", action="store_true",
                        help="no monitor judging the rows the sweep node publishes")
    args = parser.parse_args()
    # A grid (the action takes value lists): leg lengths x jump rates x mass rates.
    legs = sweep.grid_values("0.01:2:10:log")
    jumps = sweep.grid_values("0.05:3:5:log")
    masses = sweep.grid_values("0.2:20:4:log")
    grid = sweep.Grid(leg_length=legs, jump_rate=jumps, mass_rate=masses)
    points = grid.points()
    goal = SimulateSweep.Goal(leg_length=legs, jump_rate=jumps, mass_rate=masses, workers=1)
    goal.settings.landing_mode = SimSettings.LANDING_NONE
    settings = sweep.SweepSettings(config=NO_LANDING)
    ratios = []
    nodes = ("sweep_node",) if args.no_monitor else ("sweep_node", "monitor_node")
    with Stack(nodes=nodes), StackClient("bench_sweep_action") as client:
        for _ in range(args.repeats):
            start = time.perf_counter()
            rows = sweep.run_sweep(points, settings, workers=1)
            library = time.perf_counter() - start
            start = time.perf_counter()
            result = client.sweep(goal, timeout_sec=600.0)
            action = time.perf_counter() - start
            assert result is not None and result.rows_done == len(rows), result
            ratios.append(action / library)
            print(f"{len(rows)} designs: library {library:.2f} s, action {action:.2f} s, "
                  f"ratio {action / library:.3f}", flush=True)
    print(f"/jump/sweep action / library sweep, {len(points)} designs, in-process both, "
          f"{'no monitor' if args.no_monitor else 'a monitor judging every row'}: "
          f"median {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
