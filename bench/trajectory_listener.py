"""A Python subscriber of the sim node's trajectories, as a user's script would be: it takes
every JumpTrajectory that comes for SECONDS (or until COUNT have come) and prints one JSON
line: for each design id, its number of samples and the largest gap between two of them [s].

    python trajectory_listener.py SECONDS COUNT
"""

import copy
import json
import sys
import time

import common  # noqa: F401  (domain and discovery range)
import rclpy
from jump_stack_pkg import wire
from jump_msgs_defs.msg import JumpTrajectory
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy


def main() -> None:
    seconds, count = float(sys.argv[1]), int(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("bench_trajectory_listener")
    got: dict[str, dict] = {}

    def on_trajectory(msg: JumpTrajectory) -> None:
        times = msg.time
        got[msg.design_id] = {"samples": len(times),
                              "largest_gap": max((b - a for a, b in zip(times, times[1:])),
                                                 default=0.0)}

    # volatile: the trajectories of the runs from before it subscribed are not counted
    qos = copy.copy(wire.TRAJECTORY_QOS)
    qos.durability = DurabilityPolicy.VOLATILE
    node.create_subscription(JumpTrajectory, wire.TRAJECTORY_TOPIC, on_trajectory, qos)
    print("subscribed", flush=True)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + seconds
    while len(got) < count and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
    print(json.dumps(got), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
