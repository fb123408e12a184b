"""Many goals in a row through one sim node: does a goal cost the node more after hundreds?

GOALS jumps (l = 1 cm, no landing, nothing published) from one client, then FRESH more from a
new client to the same node. For each goal, the round trip less the run's own wall time is
what the action machinery costs; the first and the last 50 of the first client, and the new
client's, are compared in the same run.
"""

import statistics
import subprocess
import time

import common  # noqa: F401  (domain and discovery range)
from jump_msgs_defs.msg import SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_stack_pkg.client import StackClient
from jump_sim_pkg.ros.stack import Stack

GOALS = 300
FRESH = 50
REQUEST = ComputeDesign.Request(jump_rate=0.92, leg_length=0.01, mass_rate=1.9)
SETTINGS = SimSettings(landing_mode=SimSettings.LANDING_NONE)


def overheads(client: StackClient, goals: int) -> list[float]:
    design = client.design(REQUEST).design
    spent = []
    for _ in range(goals):
        t0 = time.perf_counter()
        result = client.simulate(design, SETTINGS)
        spent.append(time.perf_counter() - t0 - result.result.wall_time)
        assert result.success, result.message
    return spent


def median_ms(seconds: list[float]) -> float:
    return 1e3 * statistics.median(seconds)


def main() -> None:
    with Stack(params={"sim_node": {"publish_rate": 0.0}}, log_file=subprocess.DEVNULL):
        with StackClient("bench_goals_a") as client:
            assert client.stack_ready(30.0)
            first = overheads(client, GOALS)
        with StackClient("bench_goals_b") as client:
            assert client.stack_ready(30.0)
            fresh = overheads(client, FRESH)
    print(f"action overhead beyond the run, median: goals 1-50 {median_ms(first[:50]):.2f} ms, "
          f"goals {GOALS - 49}-{GOALS} {median_ms(first[-50:]):.2f} ms (ratio "
          f"{statistics.median(first[-50:]) / statistics.median(first[:50]):.2f}); a new client "
          f"after them {median_ms(fresh):.2f} ms")


if __name__ == "__main__":
    main()
